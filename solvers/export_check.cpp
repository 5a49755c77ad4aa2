// `hyperarm export --check`: the generated C compiled by the system's compiler, loaded, and run in
// closed loop (run_controller) with a finite-difference plant finer than the design's grid, beside
// the continuous design on that plant.
#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "export_check.hpp"
#include "output.hpp"

namespace hyperarm::cli {

LoadedController::LoadedController(const GeneratedCode& code, const std::string& name) {
  const char* cc = std::getenv("CC");
  const std::string compiler = cc && *cc ? cc : "cc";
  dir_ =
      std::filesystem::temp_directory_path() / ("hyperarm_check_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::create_directories(dir_);
  std::ofstream(dir_ / (name + ".h")) << code.header;
  std::ofstream(dir_ / (name + ".c")) << code.source;
  const std::string so = (dir_ / (name + ".so")).string(), log = (dir_ / "cc.log").string();
  const std::string cmd = compiler + " -std=c99 -O2 -Wall -Wextra -Werror -pedantic -shared -fPIC -o '" + so +
                          "' '" + (dir_ / (name + ".c")).string() + "' > '" + log + "' 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    throw std::runtime_error(
        "export --check: " + compiler + " could not compile " + name + ".c" +
        (text.str().empty() ? std::string(" (is a C compiler installed? set CC)") : ":\n" + text.str()));
  }
  handle_ = dlopen(so.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle_) throw std::runtime_error(std::string("export --check: ") + dlerror());
  init_ = dlsym(handle_, (name + "_init").c_str());
  step_ = dlsym(handle_, (name + "_step").c_str());
  if (!init_ || !step_) throw std::runtime_error("export --check: " + name + "_init or _step not found");
}

LoadedController::~LoadedController() {
  if (handle_) dlclose(handle_);
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

ControllerStep LoadedController::step(int order, int inputs, bool single) {
  state_.assign(static_cast<std::size_t>(order + 4), 0.0);  // x[order], pending, started: in doubles
  reinterpret_cast<void (*)(void*)>(init_)(state_.data());
  if (!single)
    return [this](const double* u) {
      double tau = 0.0;
      reinterpret_cast<void (*)(void*, const double*, double*)>(step_)(state_.data(), u, &tau);
      return tau;
    };
  return [this, inputs](const double* u) {
    float v[3] = {0.0f, 0.0f, 0.0f}, tau = 0.0f;
    for (int i = 0; i < inputs; ++i) v[i] = static_cast<float>(u[i]);
    reinterpret_cast<void (*)(void*, const float*, float*)>(step_)(state_.data(), v, &tau);
    return static_cast<double>(tau);
  };
}

double LoadedController::latency_ns(const DiscreteController& c, int steps) {
  const ControllerStep f = step(c.order(), c.inputs(), c.options.precision == Precision::float32);
  std::vector<double> times;
  double u[3] = {c.u_ref(0), c.u_ref(1), 0.0}, sink = 0.0;
  for (int rep = 0; rep < 5; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < steps; ++k) {
      sink += f(u);
      u[0] = c.u_ref(0) + 1e-12 * sink;  // each reading depends on the last torque, as in a loop
    }
    times.push_back(std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() /
                    steps);
  }
  std::sort(times.begin(), times.end());
  return times[2];
}

ControllerCheck check_compiled(const ClosedLoop& loop, const DiscreteController& c, const GeneratedCode& code,
                               const std::string& name, double t_end) {
  LoadedController compiled(code, name);
  const bool single = c.options.precision == Precision::float32;
  ControllerCheck k;
  try {
    k = check_controller(loop, c, t_end, compiled.step(c.order(), c.inputs(), single),
                         [] { return interrupt_requested(); });
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("export --check: ") + e.what());
  }
  if (!k.ok() && interrupt_requested()) throw Interrupted("export --check: " + k.message + " (nothing written)");
  if (!k.ok()) throw std::runtime_error("export --check: " + k.message);
  return k;
}

}  // namespace hyperarm::cli
