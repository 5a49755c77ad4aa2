// `hyperarm export --out DIR`: every segment's observer and law as a discrete-time controller in C99
// (DIR/hyperarm_controller.h and .c; for an arm, hyperarm_controller_<i> per segment), its
// matrices in DIR/controller.json, the sampled loop's spectral radius and sample-period margins.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>

#include "command.hpp"
#include "commands.hpp"
#include "export_check.hpp"
#include "hyperarm/export.hpp"
#include "hyperarm/studies.hpp"
#include "hyperarm/version.hpp"
#include "json.hpp"
#include "output.hpp"

namespace hyperarm::cli {

namespace {

// The margins of the exported controller against the continuous design's (export_margins): the
// robust radius of the sampled loop (robustness.*), and the spectral radius, largest stable
// period and robust radius with the other delay and in the other precision.
nlohmann::json margins(const Scenario& sc, int i, const ClosedLoop& loop, const DiscreteController& c,
                       std::ostringstream& text, const std::string& seg) {
  const ExportMargins m = export_margins(sc.arm[i], loop, c, sc.robustness);
  const auto variant = [](const ExportVariant& v, bool period) {
    if (!v.ok()) return members_json(v, {"status", "message"});
    nlohmann::json j = members_json(v, {"delay_samples", "spectral_radius", "robust_radius"});
    if (period) j["largest_stable_period"] = v.largest_stable_period;
    return j;
  };
  const nlohmann::json with_delay = variant(m.other_delay, true),
                       in_float = variant(m.other_precision, false);
  const bool delayed = c.options.delay_samples == 0;  // the other variant has the delay
  text << "  " << seg << "robust radius " << fmt_g(m.robust_radius, 4) << " (the continuous design's "
       << fmt_g(m.continuous_robust_radius, 4) << ": " << fmt_g(100.0 * m.robust_radius_ratio, 3) << " %); "
       << (delayed ? "with" : "without") << " one sample of delay "
       << (with_delay.contains("robust_radius") ? fmt_g(with_delay["robust_radius"].get<double>(), 4) : "-")
       << ", in float " << fmt_g(in_float["robust_radius"].get<double>(), 4) << "\n";
  nlohmann::json j = members_json(m, {"continuous_robust_radius", "robust_radius", "robust_radius_ratio"});
  j["parameters"] = sc.robustness.parameters.size();
  j[delayed ? "with_delay" : "without_delay"] = with_delay;
  j[c.options.precision == Precision::float32 ? "in_double" : "in_float"] = in_float;
  return j;
}

// The compiled controller's check (check_controller), its summary returned and its line written;
// a shortfall is added to `missed`.
nlohmann::json check_segment(const Scenario& sc, const ClosedLoop& loop, const DiscreteController& c,
                             const GeneratedCode& code, const std::string& name, const std::string& seg,
                             std::ostringstream& text, std::string& missed) {
  const ControllerCheck k = check_compiled(loop, c, code, name, sc.simulation.t_end);
  if (!k.passed) missed += seg + k.shortfall + "; ";
  nlohmann::json checked =
      members_json(k, {"passed", "plant", "t_end", "samples", "tolerance", "tip_error", "tip_step",
                       "relative_tip_error", "torque_error", "torque_rms_error", "torque_excursion",
                       "relative_torque_error", "observer_error_gap", "observer_error_rms_gap",
                       "relative_observer_error_gap", "code_error", "saturated"});
  if (!k.nonlinear_plant.empty())
    checked.update(
        members_json(k, {"nonlinear_plant", "nonlinear_final_tip", "linear_final_tip", "nonlinear_tip_error",
                         "relative_nonlinear_end_gap", "nonlinear_departure", "nonlinear_largest_angle"}));
  text << "  " << seg << "check (compiled; the plant by " << k.plant << ", " << fmt_g(sc.simulation.t_end)
       << " s): tip angle " << fmt_g(k.relative_tip_error, 3)
       << " of the step off the continuous design, torque " << fmt_g(k.relative_torque_error, 3)
       << " (rms), observer error " << fmt_g(k.relative_observer_error_gap, 3) << " (rms), the code's torque "
       << fmt_g(k.code_error, 3) << " off the matrices' (" << (k.passed ? "passed" : "FAILED: " + k.shortfall)
       << ")\n";
  if (!k.nonlinear_plant.empty())
    text << "  " << seg << "on the nonlinear plant (" << k.nonlinear_plant << "): the tip ends at "
         << fmt_g(k.nonlinear_final_tip, 6) << " rad, " << fmt_g(k.nonlinear_tip_error, 3)
         << " off the set point (" << fmt_g(k.relative_nonlinear_end_gap, 3)
         << " of the step off the linearised plant's " << fmt_g(k.linear_final_tip, 6)
         << "), the largest departure " << fmt_g(k.nonlinear_departure, 3) << " of the step, angles to "
         << fmt_g(k.nonlinear_largest_angle, 3) << " rad\n";
  return checked;
}

// Segment i exported: its files added to `files`, its summary returned (its failure thrown as the
// command's result through `failure`).
nlohmann::json export_segment(const Scenario& sc, int i, bool check,
                              std::vector<std::pair<std::string, std::string>>& files,
                              std::ostringstream& text, std::optional<CommandResult>& failure,
                              std::string& missed) {
  const ExportOptions& o = sc.export_options;
  const double decay = sc.robustness.required_decay;
  const std::string seg = sc.run.segments > 1 ? "segment " + std::to_string(i + 1) + ": " : "";
  const ClosedLoop loop = segment_loop(sc, i, sc.arm[i]);
  const DiscreteController c = export_controller(loop, o);
  if (!c.ok()) {
    failure = CommandResult{};
    failure->exit_code = kExitNumericalFailure;
    failure->json = {{"status", to_string(c.status)}, {"message", seg + c.message}};
    failure->text = "hyperarm export: FAILED: " + seg + c.message + "\n";
    return {};
  }
  const double rho = sampled_radius(loop, c);
  const PeriodScan periods = scan_sample_periods(loop, o, decay);
  if (!periods.ok()) throw std::runtime_error(seg + "the period scan failed: " + periods.message);
  const double stable_up_to = periods.largest_stable_period, decaying_up_to = periods.largest_decaying_period;
  if (!(rho < 1.0)) {
    throw ConfigError(
        seg + "export.sample_period = " + fmt_g(o.sample_period) + " s: the sampled loop " +
        (std::isnan(rho) ? std::string("has no spectral radius (its matrices are not finite: the "
                                       "plant grows past double's range over one period)")
                         : "is unstable (spectral radius " + fmt_g(rho, 8) + ")") +
        "; " +
        (stable_up_to > 0.0 ? "the first stable interval of periods ends at " + fmt_g(stable_up_to, 3) +
                                  " s (on the plant " + periods.plant + ")"
                            : "no stable period was found"));
  }
  const std::string name =
      sc.run.segments > 1 ? "hyperarm_controller_" + std::to_string(i + 1) : "hyperarm_controller";
  const GeneratedCode code = generate_c(c, "The configuration and the matrices: controller.json.", name);
  files.emplace_back(name + ".h", code.header);
  files.emplace_back(name + ".c", code.source);
  const double bytes = c.options.precision == Precision::float32 ? 4.0 : 8.0;
  const int kept = c.order() - (c.options.method == Discretization::foh ? c.inputs() : 0);
  text << "  " << seg << name << ".{h,c}: order " << c.order() << " (the observer's " << kept << " of "
       << c.full_order << " states" << (kept < c.order() ? ", the last readings" : "") << "), inputs "
       << c.inputs() << ", spectral radius " << fmt_g(rho, 8)
       << " (stable up to T = " << fmt_g(stable_up_to, 3) << " s; decay >= " << fmt_g(decay)
       << " up to T = " << fmt_g(decaying_up_to, 3) << " s; on the plant " << periods.plant << ")\n";
  nlohmann::json checked;
  if (check) checked = check_segment(sc, loop, c, code, name, seg, text, missed);
  const nlohmann::json margin = margins(sc, i, loop, c, text, seg);
  nlohmann::json j =
      members_json(c, {"full_order", "A", "B", "C", "D", "u_ref", "tau_ref", "tau_max", "x0", "x0_input"});
  if (!std::isfinite(c.tau_max)) j.erase("tau_max");  // absent: no saturation (actuator.tau_max unset)
  j["name"] = name;
  j["check"] = checked;
  j["margins"] = margin;
  j["order"] = c.order();
  j["inputs"] = c.inputs() == 3 ? std::vector<std::string>{"y0", "yl", "yl_rate"}
                                : std::vector<std::string>{"y0", "yl"};
  j["slowest_mode_left_out"] = c.dropped;
  j["spectral_radius"] = rho;
  j["largest_stable_period"] = stable_up_to;
  j["largest_period_meeting_decay"] = decaying_up_to;
  j["stability_plant"] = periods.plant;
  j["state_bytes"] = bytes * (std::max(c.order(), 1) + 1);
  j["constant_bytes"] = bytes * static_cast<double>(c.constants());
  return j;
}

}  // namespace

CommandResult run_export(const Scenario& sc, const std::string& out_dir, bool check) {
  const ExportOptions& o = sc.export_options;
  std::vector<std::pair<std::string, std::string>> files;
  nlohmann::json segments = nlohmann::json::array();
  std::ostringstream text;
  std::string missed;  // what --check found off the design
  text << "hyperarm export: " << sc.run.segments << " segment(s) at T = " << fmt_g(o.sample_period) << " s ("
       << to_string(o.method) << ", " << to_string(o.precision)
       << (o.delay_samples ? ", one sample of delay" : "") << ")\n";
  for (int i = 0; i < sc.run.segments; ++i) {
    std::optional<CommandResult> failure;
    segments.push_back(export_segment(sc, i, check, files, text, failure, missed));
    if (failure) return *failure;
    if (segments.back()["check"].is_null()) segments.back().erase("check");
  }
  const nlohmann::json controller = {{"sample_period", o.sample_period},
                                     {"method", to_string(o.method)},
                                     {"delay_samples", o.delay_samples},
                                     {"precision", to_string(o.precision)},
                                     {"form",
                                      "x[k+1] = A x[k] + B [u[k] - u_ref; tau[k] - tau_ref], "
                                      "tau[k] = sat(C x[k] + D (u[k] - u_ref) + tau_ref)"},
                                     {"segments", segments},
                                     {"version", version()},
                                     {"config", to_json(sc.resolved)}};
  files.emplace_back("controller.json", controller.dump(1) + "\n");
  for (auto& s : segments)
    for (const char* k : {"A", "B", "C", "D", "x0", "u_ref"}) s.erase(k);
  nlohmann::json j = {{"status", missed.empty() ? "success" : "failed"},
                      {"sample_period", o.sample_period},
                      {"per_segment", segments}};
  if (!missed.empty()) j["message"] = "export --check: " + missed.substr(0, missed.size() - 2);
  write_set(output_directory(out_dir), files, j);
  CommandResult r;
  r.json = j;
  if (!missed.empty()) r.exit_code = kExitNumericalFailure;
  text << "  wrote " << out_dir << "/{"
       << (sc.run.segments > 1 ? "hyperarm_controller_<i>" : "hyperarm_controller")
       << ".h,.c,controller.json,summary.json}\n";
  r.text = text.str();
  return r;
}

Command export_command() {
  struct Own {
    std::string out_dir;
    bool check = false;
    bool schedule = false;
  };
  auto own = std::make_shared<Own>();
  Command c;
  c.name = "export";
  c.arm = true;
  c.help = "The design as a discrete-time controller in C99 at export.sample_period (export.*)";
  c.options = [own](CLI::App& app, CommonOptions&) {
    app.add_option("--out", own->out_dir,
                   "Output directory (hyperarm_controller.h, .c, controller.json, summary.json)")
        ->required();
    app.add_flag(
        "--check", own->check,
        "Compile the generated C (cc, or $CC) and run it in closed loop with a fine plant beside the "
        "continuous design (summary.json: check)");
    app.add_flag("--schedule", own->schedule,
                 "Export the design scheduled along schedule.* as one controller whose step takes the path's "
                 "parameter (hyperarm_scheduled.h, .c); --check runs it along the schedule's ramp beside the "
                 "continuous scheduled loop");
  };
  c.run = [own](const Scenario& sc, const CommonOptions&) {
    return own->schedule ? run_export_schedule(sc, own->out_dir, own->check)
                         : run_export(sc, own->out_dir, own->check);
  };
  c.work = [own](const Scenario& sc, int) { return export_work(sc, own->check); };
  return c;
}

}  // namespace hyperarm::cli
