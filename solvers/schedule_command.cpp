// `hyperarm schedule --out DIR`: the segment ramped along a path of set points (schedule.*) by
// designs about the equilibria at its points, interpolated between them (schedule.hpp, MATH.md §15):
// the largest tip lag, the slow-variation rule's rate, the gains' interpolation error; schedule.csv
// (t, set point, tip, torque; by the base angle, that too) and summary.json. A ramp faster than the rule runs and is written, its
// status unverified (exit 3).
#include <memory>
#include <sstream>

#include "command.hpp"
#include "commands.hpp"
#include "hyperarm/schedule.hpp"
#include "json.hpp"
#include "output.hpp"

namespace hyperarm::cli {
namespace {

// By the base angle the path's parameter is a column of its own.
std::string run_csv(const ScheduledRun& r, bool by_base) {
  std::ostringstream os;
  os << (by_base ? "t,base_angle,set_point,tip,tau\n" : "t,set_point,tip,tau\n");
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    os << fmt_exact(r.t[k]) << ',';
    if (by_base) os << fmt_exact(r.parameter[k]) << ',';
    os << fmt_exact(r.set_point[k]) << ',' << fmt_exact(r.tip[k]) << ',' << fmt_exact(r.tau[k]) << "\n";
  }
  return os.str();
}

CommandResult run_schedule_command(const Scenario& sc, const std::string& out_dir) {
  const ScheduledRun r = run_schedule(sc.segment, sc.schedule, sc.simulation);
  nlohmann::json j;
  j["status"] = to_string(r.status);
  if (!r.message.empty()) j["message"] = r.message;
  j["schedule"] = members_json(r, {"rule_rate", "sensitivity", "interpolation_error", "max_lag", "final_tip_error",
                                   "ramp_time", "wall_time_s"});
  j["config"] = to_json(sc.resolved);
  const bool ran = r.ok() || r.status == Status::unverified;
  std::ostringstream t;
  const std::vector<double>& points = sc.schedule.points();
  const bool by_base = sc.schedule.by_base_angle();
  t << "hyperarm schedule: " << points.size() << " designs from " << (by_base ? "the base angle " : "")
    << fmt_g(points.front()) << " to " << fmt_g(points.back()) << " rad at " << fmt_g(sc.schedule.rate)
    << " rad/s (plant " << to_string(sc.segment.rod.model) << ")\n";
  if (by_base && !r.set_point.empty())
    t << "  the tip's set point from " << fmt_g(r.set_point.front(), 4) << " to "
      << fmt_g(r.set_point.back(), 4) << " rad\n";
  if (ran)
    t << "  largest tip lag " << fmt_g(r.max_lag, 3) << " rad (allowed " << fmt_g(sc.schedule.lag) << "), final tip error "
      << fmt_g(r.final_tip_error, 2) << " rad; the rule's rate " << fmt_g(r.rule_rate, 3) << " rad/s (sensitivity "
      << fmt_g(r.sensitivity, 3) << "), the gains' interpolation error " << fmt_g(r.interpolation_error, 2) << "\n";
  if (ran && sc.simulation.t_end < r.ramp_time)
    t << "  note: the ramp takes " << fmt_g(r.ramp_time, 4) << " s; the run ends at simulation.t_end = "
      << fmt_g(sc.simulation.t_end) << " s, before the last set point\n";
  if (!r.ok()) t << "  " << to_string(r.status) << ": " << r.message << "\n";
  if (ran) {
    write_set(output_directory(out_dir), {{"schedule.csv", run_csv(r, by_base)}}, j);
    t << "  wrote " << out_dir << "/{summary.json,schedule.csv}\n";
  }
  CommandResult c;
  c.exit_code = r.ok() ? kExitOk : kExitNumericalFailure;
  c.json = j;
  c.text = t.str();
  return c;
}

}  // namespace

Command schedule_command() {
  auto out_dir = std::make_shared<std::string>();
  Command c;
  c.name = "schedule";
  c.help = "The segment ramped along a path of set points by designs about their equilibria (schedule.*)";
  c.options = [out_dir](CLI::App& app, CommonOptions&) {
    app.add_option("--out", *out_dir, "Output directory (summary.json, schedule.csv)")->required();
  };
  c.run = [out_dir](const Scenario& sc, const CommonOptions&) { return run_schedule_command(sc, *out_dir); };
  return c;
}

}  // namespace hyperarm::cli
