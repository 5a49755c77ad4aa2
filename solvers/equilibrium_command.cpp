// `hyperarm equilibrium [--out DIR]`: the segment at rest with its tip at the set point under its
// nonlinear load c sin q (equilibrium.hpp, MATH.md §14): the base angle and holding torque of the
// branch used beside the linear model's reference, every branch, and the range of set points the
// principal branch reaches; with --out, the shape (equilibrium.csv) and summary.json.
#include <functional>
#include <memory>
#include <sstream>

#include "command.hpp"
#include "commands.hpp"
#include "hyperarm/equilibrium.hpp"
#include "json.hpp"
#include "output.hpp"

namespace hyperarm::cli {
namespace {

// The linear model's reference through the same set point (MATH.md §6, §12) and its steady shape
// phi (a tapered segment's from its map), built once.
struct LinearReference {
  ReachableReference reference;
  std::function<double(double)> phi;
};

LinearReference linear_reference(const SegmentSpec& s, double tip) {
  if (s.taper.is_uniform())
    return {reachable_reference(s.plant, tip), [p = s.plant](double at) { return steady_shape(p, at); }};
  auto map = std::make_shared<const LiouvilleMap>(liouville_map(s.plant, s.taper));
  return {reachable_reference(s.plant, *map, s.taper, tip), [map](double at) { return map->steady_shape(at); }};
}

std::string shape_csv(const NonlinearEquilibrium& e, const LinearReference& linear) {
  std::ostringstream os;
  os << "s,q,q_s,q_linear\n";
  for (std::size_t j = 0; j < e.s.size(); ++j)
    os << fmt_exact(e.s[j]) << ',' << fmt_exact(e.q[j]) << ',' << fmt_exact(e.q_s[j]) << ','
       << (linear.reference.ok() ? fmt_exact(linear.reference.amplitude * linear.phi(e.s[j])) : "nan") << "\n";
  return os.str();
}

std::string text(const NonlinearEquilibrium& e, const ReachableReference& linear, bool weighted, bool chosen,
                 const std::string& out) {
  std::ostringstream t;
  t << "hyperarm equilibrium: the tip at " << fmt_g(e.tip_angle) << " rad under the load c sin q"
    << (weighted ? " and gravity's moment" : "") << "\n";
  if (e.ok())
    t << "  "
      << (e.principal ? "principal branch"
          : chosen    ? "the branch nearest controller.branch (beyond the principal one's folds)"
                      : "least-torque branch (beyond the principal one's folds)")
      << ": base angle " << fmt_g(e.base_angle, 8) << " rad, torque " << fmt_g(e.torque, 8) << " (error "
      << fmt_g(e.error, 2) << " rad, " << e.steps << " steps)\n";
  else
    t << "  " << e.message << "\n";
  if (linear.ok())
    t << "  the linear model's reference: base angle " << fmt_g(linear.amplitude, 8) << " rad, torque "
      << fmt_g(linear.torque, 8) << "\n";
  if (e.ok())
    t << "  the principal branch reaches tip angles in [" << fmt_g(e.reachable_low, 6) << ", "
      << fmt_g(e.reachable_high, 6) << "] rad\n";
  t << "  " << e.branches.size() << " branch" << (e.branches.size() == 1 ? "" : "es") << " in the searched range:";
  for (const EquilibriumBranch& b : e.branches)
    t << " (base " << fmt_g(b.base_angle, 5) << ", torque " << fmt_g(b.torque, 5) << (b.principal ? ", principal" : "")
      << ")";
  t << "\n";
  if (!out.empty()) t << "  wrote " << out << "/{summary.json,equilibrium.csv}\n";
  return t.str();
}

CommandResult run_equilibrium(const Scenario& sc, const std::string& out_dir) {
  const SegmentSpec& s = sc.segment;
  const double tip = s.reference.active ? s.reference.tip_angle : 0.0;
  const SegmentWeight weight = segment_weight(s);
  EquilibriumOptions options = sc.equilibrium;
  options.near_base = s.controller.branch;  // the branch a design about it would use
  const NonlinearEquilibrium e = nonlinear_equilibrium(s.plant, tip, s.taper, options, weight);
  const LinearReference model = linear_reference(s, tip);
  const ReachableReference& linear = model.reference;
  nlohmann::json j;
  j["status"] = to_string(e.status);
  if (!e.message.empty()) j["message"] = e.message;
  j["equilibrium"] = members_json(e, {"tip_angle", "base_angle", "torque", "error", "principal", "reachable_low",
                                      "reachable_high", "steps", "branches"});
  if (linear.ok()) j["linear_reference"] = members_json(linear);
  if (weight.active()) j["weight"] = members_json(weight);
  j["config"] = to_json(sc.resolved);
  CommandResult r;
  r.exit_code = e.ok() ? kExitOk : kExitNumericalFailure;
  if (e.ok() && !out_dir.empty())
    write_set(output_directory(out_dir), {{"equilibrium.csv", shape_csv(e, model)}}, j);
  r.json = j;
  r.text = text(e, linear, weight.active(), options.near_base.has_value(), e.ok() ? out_dir : "");
  return r;
}

}  // namespace

Command equilibrium_command() {
  auto out_dir = std::make_shared<std::string>();
  Command c;
  c.name = "equilibrium";
  c.help =
      "The segment at rest at its set point under the load c sin q (and gravity's): base angle, torque, "
      "every branch";
  c.options = [out_dir](CLI::App& app, CommonOptions&) {
    app.add_option("--out", *out_dir, "Output directory (summary.json, equilibrium.csv: the shape)");
  };
  c.run = [out_dir](const Scenario& sc, const CommonOptions&) { return run_equilibrium(sc, *out_dir); };
  return c;
}

}  // namespace hyperarm::cli
