// `hyperarm export --schedule --out DIR`: the design scheduled along schedule.* as one discrete-time
// controller in C99 (DIR/hyperarm_scheduled.h and .c: the step takes the path's parameter with the
// readings), its designs' matrices in DIR/controller.json; with --check the compiled code on the
// segment's plant along the schedule's ramp beside the continuous scheduled loop (check_schedule).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "commands.hpp"
#include "export_check.hpp"
#include "hyperarm/schedule.hpp"
#include "hyperarm/version.hpp"
#include "json.hpp"
#include "output.hpp"

namespace hyperarm::cli {

namespace {

constexpr const char* kName = "hyperarm_scheduled";

nlohmann::json designs_json(const ScheduledController& c) {
  nlohmann::json designs = nlohmann::json::array();
  for (std::size_t i = 0; i < c.designs.size(); ++i) {
    nlohmann::json d = members_json(c.designs[i], {"A", "B", "C", "D", "u_ref", "tau_ref", "x0", "x0_input"});
    d["point"] = c.points[i];
    d["tip"] = c.tips[i];
    d["equilibrium"] =
        std::vector<double>(c.equilibria[i].data(), c.equilibria[i].data() + c.equilibria[i].size());
    designs.push_back(d);
  }
  return designs;
}

// The compiled code's check, its line written.
nlohmann::json check_json(const Scenario& sc, const ScheduledController& c, const GeneratedCode& code,
                          std::ostringstream& text, std::string& missed) {
  LoadedController compiled(code, kName);
  const ScheduledStep step =
      compiled.scheduled_step(c.order(), c.inputs(), c.options.precision == Precision::float32);
  const ScheduleCheck k = check_schedule(sc.segment, sc.schedule, c, sc.simulation, step);
  if (!k.ok()) throw std::runtime_error("export --check: " + k.message);
  if (!k.passed) missed = k.shortfall;
  text << "  check (compiled; the plant " << to_string(sc.segment.rod.model) << ", N = " << sc.segment.N
       << ", " << fmt_g(sc.simulation.t_end) << " s): the tip " << fmt_g(k.relative_tip_error, 3)
       << " of the path's travel off the continuous schedule's, largest lag " << fmt_g(k.max_lag, 3)
       << " rad (" << fmt_g(k.continuous_max_lag, 3) << " continuous), ends " << fmt_g(k.final_tip_error, 2)
       << " rad off the last set point, the code's torque " << fmt_g(k.code_error, 3)
       << " off the recursion's (" << (k.passed ? "passed" : "FAILED: " + k.shortfall) << ")\n";
  return members_json(k, {"passed", "tolerance", "samples", "tip_travel", "tip_error", "relative_tip_error",
                          "max_lag", "continuous_max_lag", "final_tip_error", "code_error"});
}

}  // namespace

CommandResult run_export_schedule(const Scenario& sc, const std::string& out_dir, bool check) {
  if (sc.run.segments > 1)
    throw ConfigError("export --schedule: the path (schedule.*) is one segment's; simulation.segments = " +
                      std::to_string(sc.run.segments));
  const ExportOptions& o = sc.export_options;
  const ScheduleSpec& path = sc.schedule;
  std::ostringstream text;
  text << "hyperarm export --schedule: " << path.points().size() << " designs from "
       << (path.by_base_angle() ? "the base angle " : "") << fmt_g(path.points().front()) << " to "
       << fmt_g(path.points().back()) << " rad at T = " << fmt_g(o.sample_period) << " s ("
       << to_string(o.method) << ", " << to_string(o.precision)
       << (o.delay_samples ? ", one sample of delay" : "") << ")\n";
  const ScheduledController c = export_schedule(sc.segment, path, o);
  CommandResult r;
  if (!c.ok()) {
    r.exit_code = kExitNumericalFailure;
    r.json = {{"status", to_string(c.status)}, {"message", c.message}};
    r.text = text.str() + "  FAILED: " + c.message + "\n";
    return r;
  }
  for (std::size_t i = 0; i < c.points.size(); ++i)
    if (!(c.spectral_radii[i] < 1.0))
      throw ConfigError("export.sample_period = " + fmt_g(o.sample_period) +
                        " s: the sampled loop of the design at " +
                        std::string(path.by_base_angle() ? "schedule.base_angles[" : "schedule.tips[") +
                        std::to_string(i) + "] = " + fmt_g(c.points[i]) + " is " +
                        (std::isnan(c.spectral_radii[i])
                             ? std::string("without a spectral radius (not finite)")
                             : "unstable (spectral radius " + fmt_g(c.spectral_radii[i], 8) + ")") +
                        "; `hyperarm export` at that set point gives the stable periods");
  const GeneratedCode code = generate_c(c, "The configuration and the matrices: controller.json.", kName);
  const double bytes = o.precision == Precision::float32 ? 4.0 : 8.0;
  const auto constants = static_cast<double>(c.constants());
  text << "  the sampled loops frozen at the designs: spectral radius up to "
       << fmt_g(*std::max_element(c.spectral_radii.begin(), c.spectral_radii.end()), 8) << "\n";
  text << "  " << kName << ".{h,c}: order " << c.order() << ", inputs " << c.inputs()
       << ", its step takes the path's " << (path.by_base_angle() ? "base angle" : "set point")
       << " p with the readings; " << fmt_g(bytes * constants / 1024.0, 4) << " KiB of constants\n";
  std::string missed;
  nlohmann::json checked;
  if (check) checked = check_json(sc, c, code, text, missed);
  const nlohmann::json controller = {
      {"sample_period", o.sample_period},
      {"method", to_string(o.method)},
      {"delay_samples", o.delay_samples},
      {"precision", to_string(o.precision)},
      {"form",
       "between designs k and k + 1 at p = (1 - lambda) p_k + lambda p_{k+1}: tau = sat(sum over both of "
       "their "
       "weight times (C_i (w - equilibrium_i) + D_i (u - u_ref_i) + tau_ref_i)), w' = the same sum of "
       "(A_i (w - equilibrium_i) + B_i [u - u_ref_i; tau - tau_ref_i] + equilibrium_i)"},
      {"by", path.by_base_angle() ? "base_angle" : "set_point"},
      {"designs", designs_json(c)},
      {"version", version()},
      {"config", to_json(sc.resolved)}};
  nlohmann::json j = {{"status", missed.empty() ? "success" : "failed"},
                      {"sample_period", o.sample_period},
                      {"order", c.order()},
                      {"inputs", c.inputs()},
                      {"points", c.points},
                      {"tips", c.tips},
                      {"spectral_radii", c.spectral_radii},
                      {"constant_bytes", bytes * constants}};
  if (std::isfinite(c.tau_max)) j["tau_max"] = c.tau_max;
  if (check) j["check"] = checked;
  if (!missed.empty()) j["message"] = "export --check: " + missed;
  write_set(output_directory(out_dir),
            {{std::string(kName) + ".h", code.header},
             {std::string(kName) + ".c", code.source},
             {"controller.json", controller.dump(1) + "\n"}},
            j);
  text << "  wrote " << out_dir << "/{" << kName << ".h,.c,controller.json,summary.json}\n";
  r.json = j;
  r.text = text.str();
  if (!missed.empty()) r.exit_code = kExitNumericalFailure;
  return r;
}

}  // namespace hyperarm::cli
