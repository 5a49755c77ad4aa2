// `hyperarm export --check` (export_check.cpp).
#pragma once

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hyperarm/export.hpp"
#include "hyperarm/schedule.hpp"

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
  /// The same for a scheduled controller's step (the readings and the path's parameter).
  ScheduledStep scheduled_step(int order, int inputs, bool single);
  /// The median over 5 timings of `steps` steps on fixed readings [ns per step].
  double latency_ns(const DiscreteController& c, int steps = 200000);

 private:
  std::filesystem::path dir_;
  void* handle_ = nullptr;
  void* init_ = nullptr;
  void* step_ = nullptr;
  std::vector<double> state_;
};

/// The generated `code` (named `name`) compiled by $CC (default cc), loaded and checked at its
/// period (hyperarm::check_controller) over [0, t_end]. Throws std::runtime_error when the code
/// does not compile or load, the fine plant fails or the run fails, Interrupted when it is stopped.
ControllerCheck check_compiled(const ClosedLoop& loop, const DiscreteController& c, const GeneratedCode& code,
                               const std::string& name, double t_end);

}  // namespace hyperarm::cli
