// `hyperarm set-points [--out DIR]`: the fixed design (controller.linearise = none) beside the design
// linearised about each set point's nonlinear equilibrium, on the sine-Gordon plant (set_point.hpp,
// MATH.md §15): for each of set_points.tips, each design's steady state there (its decay kept, its
// tip error) and, with set_points.check = run, whether the run from the initial state reaches it; the largest
// set point up to which each design keeps 90 % of its decay and the tip within 1e-3 rad.
#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

#include "command.hpp"
#include "commands.hpp"
#include "hyperarm/set_point.hpp"
#include "json.hpp"
#include "output.hpp"

namespace hyperarm::cli {
namespace {

constexpr double kKept = 0.9, kTip = 1e-3;  // what "holds a set point" means in the summary

bool holds(const SetPointRow& r, bool run) {
  if (run) return std::abs(r.run_tip_error) <= kTip;  // false for NaN: no run
  return r.ok() && r.decay_kept >= kKept && std::abs(r.tip_error) <= kTip;
}

// The largest |tip| up to which every visited set point of that design holds (its steady state; with
// run, the run from the initial state ending there); -1: not even the least.
double reach(const SetPointStudy& st, Linearisation design, bool run = false) {
  std::vector<const SetPointRow*> rows;
  for (const SetPointRow& r : st.rows)
    if (r.design == design) rows.push_back(&r);
  std::sort(rows.begin(), rows.end(),
            [](const auto* a, const auto* b) { return std::abs(a->tip_angle) < std::abs(b->tip_angle); });
  double last = -1.0;
  for (const SetPointRow* r : rows) {
    if (!holds(*r, run)) break;
    last = std::abs(r->tip_angle);
  }
  return last;
}

std::string rows_csv(const SetPointStudy& st) {
  std::ostringstream os;
  os << "tip_angle,design,status,base_angle,decay_rate,decay_kept,tip_error,torque,run_tip_error\n";
  for (const SetPointRow& r : st.rows)
    os << fmt_exact(r.tip_angle) << ',' << to_string(r.design) << ',' << to_string(r.status) << ','
       << fmt_exact(r.base_angle) << ',' << fmt_exact(r.decay_rate) << ',' << fmt_exact(r.decay_kept) << ','
       << fmt_exact(r.tip_error) << ',' << fmt_exact(r.torque) << ',' << fmt_exact(r.run_tip_error) << "\n";
  return os.str();
}

std::string cell(const SetPointRow& r, bool run) {
  std::ostringstream c;
  if (!r.ok()) {
    c << to_string(r.status);
    return c.str();
  }
  c << "kept " << fmt_g(r.decay_kept, 3) << ", tip " << fmt_g(r.tip_error, 2);
  if (run) c << ", run " << (std::isnan(r.run_tip_error) ? std::string("failed") : fmt_g(r.run_tip_error, 2));
  return c.str();
}

std::string text(const SetPointStudy& st, bool run, const std::string& out) {
  std::ostringstream t;
  t << "hyperarm set-points: the fixed design beside the linearised one on the sine-Gordon plant (target decay "
    << fmt_g(st.target_decay, 4) << " 1/s)\n";
  for (std::size_t i = 0; i + 1 < st.rows.size(); i += 2) {
    const SetPointRow &fixed = st.rows[i], &lin = st.rows[i + 1];
    t << "  " << fmt_g(fixed.tip_angle, 4) << " rad: fixed " << cell(fixed, run) << " | linearised "
      << cell(lin, run);
    if (lin.ok()) t << " (base " << fmt_g(lin.base_angle, 4) << ")";
    t << "\n";
  }
  const auto said = [](double r) { return r < 0 ? std::string("none of the set points") : fmt_g(r, 4) + " rad"; };
  t << "  holding (decay kept >= " << fmt_g(kKept) << ", |tip error| <= " << fmt_g(kTip) << " rad): fixed up to "
    << said(reach(st, Linearisation::none)) << ", linearised up to " << said(reach(st, Linearisation::equilibrium))
    << "\n";
  if (run)
    t << "  reached from the initial state (|q(t_end, l) - q^d| <= " << fmt_g(kTip) << " rad): fixed up to "
      << said(reach(st, Linearisation::none, true)) << ", linearised up to "
      << said(reach(st, Linearisation::equilibrium, true)) << "\n";
  if (!out.empty()) t << "  wrote " << out << "/{summary.json,set_points.csv}\n";
  return t.str();
}

CommandResult run_set_points(const Scenario& sc, const std::string& out_dir) {
  sc.set_points.validate("set_points");
  SegmentSpec s = sc.segment;
  if (s.rod.model == PlantModel::rod)
    throw FieldError(member_name<RodModel>("model"),
                     "= rod: the set-point study runs on the sine-Gordon plant (the rod's: hyperarm rod-validity)");
  s.rod.model = PlantModel::sine_gordon;
  const std::optional<SimulationOptions> run =
      sc.set_points.check == SetPointCheck::run ? std::optional(sc.simulation) : std::nullopt;
  const SetPointStudy st = set_point_study(s, sc.set_points.tips, run);
  nlohmann::json j;
  j["status"] = to_string(st.status);
  j["target_decay"] = st.target_decay;
  j["rows"] = nlohmann::json::array();
  for (const SetPointRow& r : st.rows) j["rows"].push_back(members_json(r));
  j["reach"] = {{"none", reach(st, Linearisation::none)}, {"equilibrium", reach(st, Linearisation::equilibrium)}};
  if (sc.set_points.check == SetPointCheck::run)
    j["reach_run"] = {{"none", reach(st, Linearisation::none, true)},
                      {"equilibrium", reach(st, Linearisation::equilibrium, true)}};
  j["config"] = to_json(sc.resolved);
  CommandResult r;
  r.exit_code = st.ok() ? kExitOk : kExitNumericalFailure;
  if (st.ok() && !out_dir.empty()) write_set(output_directory(out_dir), {{"set_points.csv", rows_csv(st)}}, j);
  r.json = j;
  r.text = text(st, sc.set_points.check == SetPointCheck::run, st.ok() ? out_dir : "");
  return r;
}

}  // namespace

Command set_points_command() {
  auto out_dir = std::make_shared<std::string>();
  Command c;
  c.name = "set-points";
  c.help = "The fixed design beside the one linearised about each set point's equilibrium, on the sine-Gordon plant";
  c.options = [out_dir](CLI::App& app, CommonOptions&) {
    app.add_option("--out", *out_dir, "Output directory (summary.json, set_points.csv: a row per set point and design)");
  };
  c.run = [out_dir](const Scenario& sc, const CommonOptions&) { return run_set_points(sc, *out_dir); };
  return c;
}

}  // namespace hyperarm::cli
