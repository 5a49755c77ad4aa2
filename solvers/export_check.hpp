// `hyperarm export --check` (export_check.cpp).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "hyperarm/export.hpp"

namespace hyperarm::cli {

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
