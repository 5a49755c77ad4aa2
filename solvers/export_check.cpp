// `hyperarm export --check`: the generated C compiled by the system's compiler, loaded, and run in
// closed loop (run_controller) with a finite-difference plant finer than the design's grid, beside
// the continuous design on that plant.
#include <dlfcn.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <vector>

#include "export_check.hpp"
#include "output.hpp"

namespace hyperarm::cli {

namespace {

// Runs `args` (the program looked up on PATH, no shell between: any path is one argument) with its
// output into `log`; its exit status, or -1 with `error` when it could not be started.
int spawn(const std::vector<std::string>& args, const std::string& log, std::string& error) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&files, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int started = posix_spawnp(&pid, argv[0], &files, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  if (started != 0) {
    error = std::strerror(started);
    return -1;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

LoadedController::LoadedController(const GeneratedCode& code, const std::string& name) {
  const char* cc = std::getenv("CC");
  const std::string compiler = cc && *cc ? cc : "cc";
  dir_ =
      std::filesystem::temp_directory_path() / ("hyperarm_check_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::create_directories(dir_);
  std::ofstream(dir_ / (name + ".h")) << code.header;
  std::ofstream(dir_ / (name + ".c")) << code.source;
  const std::string so = (dir_ / (name + ".so")).string(), log = (dir_ / "cc.log").string();
  std::vector<std::string> args;  // $CC split at blanks, as make does ("ccache gcc" is two words)
  std::istringstream words(compiler);
  for (std::string w; words >> w;) args.push_back(w);
  if (args.empty()) args.push_back("cc");
  for (const char* flag : {"-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic", "-shared", "-fPIC", "-o"})
    args.emplace_back(flag);
  args.push_back(so);
  args.push_back((dir_ / (name + ".c")).string());
  std::string error;
  if (const int status = spawn(args, log, error); status != 0) {
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    throw std::runtime_error(
        "export --check: " + compiler + (status < 0 ? " could not be run (" + error + ")" : " could not compile " + name + ".c") +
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
  state_.assign(static_cast<std::size_t>(order + 6), 0.0);  // x[order], pending, last, rejected, started
  reinterpret_cast<void (*)(void*)>(init_)(state_.data());
  if (!single)
    return [this](const double* u) {
      double tau = 0.0;
      reinterpret_cast<int (*)(void*, const double*, double*)>(step_)(state_.data(), u, &tau);
      return tau;
    };
  return [this, inputs](const double* u) {
    float v[3] = {0.0f, 0.0f, 0.0f}, tau = 0.0f;
    for (int i = 0; i < inputs; ++i) v[i] = static_cast<float>(u[i]);
    reinterpret_cast<int (*)(void*, const float*, float*)>(step_)(state_.data(), v, &tau);
    return static_cast<double>(tau);
  };
}

ScheduledStep LoadedController::scheduled_step(int order, int inputs, bool single) {
  state_.assign(static_cast<std::size_t>(order + 6),
                0.0);  // as step()'s: x[order], pending, last, rejected, started
  reinterpret_cast<void (*)(void*)>(init_)(state_.data());
  if (!single)
    return [this](const double* u, double p) {
      double tau = 0.0;
      reinterpret_cast<int (*)(void*, const double*, double, double*)>(step_)(state_.data(), u, p, &tau);
      return tau;
    };
  return [this, inputs](const double* u, double p) {
    float v[3] = {0.0f, 0.0f, 0.0f}, tau = 0.0f;
    for (int i = 0; i < inputs; ++i) v[i] = static_cast<float>(u[i]);
    reinterpret_cast<int (*)(void*, const float*, float, float*)>(step_)(state_.data(), v,
                                                                         static_cast<float>(p), &tau);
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
