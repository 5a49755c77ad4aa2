// `hyperarm export --check` (export_check.cpp).
#pragma once

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hyperarm/export.hpp"

namespace hyperarm::cli {

/// The generated code compiled by $CC (default cc) into a shared library and loaded; removed with
/// its directory when destroyed. Throws std::runtime_error when it does not compile or load.
class LoadedController {
 public:
  LoadedController(const GeneratedCode& code, const std::string& name);
  ~LoadedController();
  LoadedController(const LoadedController&) = delete;
  LoadedController& operator=(const LoadedController&) = delete;
  /// The step on a fresh state of `order` values (init called), in the code's arithmetic.
  ControllerStep step(int order, int inputs, bool single);
  /// The median over 5 timings of `steps` steps on fixed readings [ns per step].
  double latency_ns(const DiscreteController& c, int steps = 200000);

 private:
  std::filesystem::path dir_;
  void* handle_ = nullptr;
  void* init_ = nullptr;
  void* step_ = nullptr;
  std::vector<double> state_;
};

/// The check's tolerance: on the tip angle's largest difference (relative to the step); on the
/// torque's and the observer error's root-mean-square differences over the run (relative to the
/// torque's excursion, to the observer error's largest value). Their largest differences, reported
/// too, sit in the first periods, where from an initial guess the design's torque moves by tens of
/// per cent within a few periods.
inline constexpr double check_tolerance = 1e-3;

/// The generated `code` (named `name`) compiled by $CC (default cc), loaded and run at its period
/// in closed loop with a finite-difference plant of max(256, 2 N) intervals over [0, t_end],
/// beside the continuous design on that plant: the summary's "check" object. `failure` says what
/// missed the tolerance (empty when it passed). Throws std::runtime_error when the code does not
/// compile or load, or the run is stopped.
nlohmann::json check_controller(const ClosedLoop& loop, const DiscreteController& c, const GeneratedCode& code,
                                const std::string& name, double t_end, std::string& failure);

}  // namespace hyperarm::cli
