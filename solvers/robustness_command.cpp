// `hyperarm robustness --out DIR`: how far the simulated plant may be from the model. The robust
// radius and the worst plant of the design, its one-sided margins, a stability map over two
// coefficients, and the radius of the same design with state feedback (no observer) and with a
// boundary damper, so that the part limiting the radius shows (robustness.hpp, MATH.md §9).
#include <cmath>
#include <sstream>

#include "cluster.hpp"
#include "hyperarm/studies.hpp"
#include "command.hpp"
#include "commands.hpp"
#include "json.hpp"
#include "output.hpp"

namespace hyperarm::cli {
namespace {

nlohmann::json plant_json(const PlantCoefficients& p) { return fields_json(p, {"a", "b", "c", "d"}); }

// The radius without its status and message (the summary's own), the worst plant's coefficients
// and its scale factors and abscissa beside them.
nlohmann::json radius_json(const RobustRadius& r) {
  nlohmann::json j = members_json(r, {"radius", "at_least", "nominal_abscissa", "evaluations", "wall_time_s"});
  j["worst_plant"] = plant_json(r.worst_plant);
  j["worst_scale"] = json_of(r.worst.scale);
  j["worst_abscissa"] = r.worst.abscissa;
  return j;
}

// A heat map of the abscissa, the stability boundary (abscissa = 0) as a contour, the model at
// (1, 1) and the box of the radius.
std::string map_script(const StabilityMap& m, double radius) {
  const std::string x = to_string(m.x), y = to_string(m.y), lo = fmt_g(1 - radius, 8),
                    hi = fmt_g(1 + radius, 8);
  std::ostringstream gp;
  gp << "set table 'map_boundary.dat'\nset contour base\nset cntrparam levels discrete 0\nunset surface\n"
     << "splot 'map.dat' using 1:2:3 with lines\nunset table\nunset contour\nset surface\n"
     << "set terminal pngcairo size 760,640 font ',10'\nset output 'map.png'\n"
     << "set title 'Closed-loop spectral abscissa over the true " << x << " and " << y
     << " (model at 1, 1; box: the robust radius)'\nset xlabel '" << x << " / model'\nset ylabel '" << y
     << " / model'\nset view map\nset size ratio -1\nset key outside below\n"
     << "set xrange [" << fmt_g(m.x_scales.front(), 8) << ":" << fmt_g(m.x_scales.back(), 8) << "]\n"
     << "set yrange [" << fmt_g(m.y_scales.front(), 8) << ":" << fmt_g(m.y_scales.back(), 8) << "]\n"
     << "set palette defined (-1 'blue', 0 'white', 1 'red')\nset cbrange [-0.5:0.5]\n"
     << "set cblabel 'abscissa (> 0: unstable)'\n"
     << "set object 1 rect from " << lo << "," << lo << " to " << hi << "," << hi
     << " front fillstyle empty border lc rgb 'black' dt 2\n"
     << "set label 10 'model' at 1,1,0 point pt 7 ps 1.5 lc rgb 'black' offset 1,1 front\n"
     << "splot 'map.dat' using 1:2:3 with pm3d notitle, "
     << "'map_boundary.dat' using 1:2:(0) with lines lw 2 lc rgb 'black' title 'abscissa = 0'\n";
  return gp.str();
}

// The study is the library's (studies.hpp: robustness_study).
using Study = RobustnessStudy;

std::string unresolved_warning(const Scenario& sc, const Study& st) {
  return "the radius moves by " + fmt_g(st.fine.radius - st.radius.radius, 3) +
         " from N = " + std::to_string(sc.robustness.N) + " to " + std::to_string(st.fine_N) +
         " (estimated error " + fmt_g(st.error_estimate, 3) +
         ", above robustness.tolerance = " + fmt_g(sc.robustness.tolerance) +
         "): not resolved; raise robustness.N";
}

nlohmann::json summary_json(const Scenario& sc, const Study& st) {
  const RobustnessOptions& o = sc.robustness;
  nlohmann::json j = radius_json(st.reported);
  j["status"] = "success";
  j["controller"] = to_string(sc.segment.controller.type);
  j["model"] = plant_json(sc.segment.plant);
  j["parameters"] = sc.robustness_input.parameters;
  j["required_decay"] = o.required_decay;
  j["discretisation"] = {{"method", to_string(o.space)}, {"N", o.N}};
  if (sc.robustness_input.refine)
    j["refinement"] = {{"N", st.fine_N},
                       {"radius", st.fine.radius},
                       {"radius_N", st.radius.radius},
                       {"change", st.fine.radius - st.radius.radius},
                       {"error_estimate", st.error_estimate},
                       {"resolved", st.resolved},
                       {"reported", st.method}};
  nlohmann::json mj = nlohmann::json::object();
  for (const Margin& g : st.margins.margins)
    mj[to_string(g.parameter)] = members_json(g, {"rise", "fall", "rise_at_least", "fall_at_least"});
  j["margins"] = mj;
  j["compare"]["state_feedback"] = radius_json(st.state);
  j["compare"]["damper"] = radius_json(st.damper);
  j["compare"]["damper"]["damping"] = st.damping;
  j["map"] = fields_json(sc.robustness_input.map);
  j["map"]["evaluations"] = st.map.evaluations;
  j["evaluations"] = st.evaluations;
  j["wall_time_s"] = st.wall_time_s;
  j["radius_evaluations"] = st.radius.evaluations;
  j["radius_wall_time_s"] = st.radius.wall_time_s;
  j["warnings"] = nlohmann::json::array();
  if (!st.resolved) j["warnings"].push_back(unresolved_warning(sc, st));
  j["config"] = to_json(sc.resolved);
  return j;
}

std::string summary_text(const Scenario& sc, const Study& st, const std::string& out_dir,
                         const std::string& note) {
  const RobustRadius& r = st.reported;
  std::ostringstream t;
  auto radius_text = [](const RobustRadius& x) { return (x.at_least ? ">= " : "") + fmt_g(x.radius, 4); };
  t << "hyperarm robustness: " << to_string(sc.segment.controller.type) << ", " << sc.robustness_input.parameters
    << " each within 1 +- r of the model (" << to_string(sc.robustness.space) << ", N = " << sc.robustness.N
    << ")\n"
    << "  robust radius r* = " << radius_text(r) << " (nominal abscissa " << fmt_g(r.nominal_abscissa, 4)
    << ")";
  if (sc.robustness_input.refine)
    t << "; " << st.method << " (N = " << sc.robustness.N << ": " << radius_text(st.radius)
      << ", N = " << st.fine_N << ": " << radius_text(st.fine) << ")";
  t << "\n";
  if (!st.resolved) t << "  warning: " << unresolved_warning(sc, st) << "\n";
  if (!r.at_least)
    t << "  worst plant: a = " << fmt_g(r.worst_plant.a, 6) << ", b = " << fmt_g(r.worst_plant.b, 6)
      << ", c = " << fmt_g(r.worst_plant.c, 6) << ", d = " << fmt_g(r.worst_plant.d, 6) << " (abscissa "
      << fmt_g(r.worst.abscissa, 3) << ")\n";
  t << "  margins (one at a time, up / down):";
  for (const Margin& g : st.margins.margins)
    t << "  " << to_string(g.parameter) << " +" << (g.rise_at_least ? ">=" : "") << fmt_g(g.rise, 3) << " -"
      << (g.fall_at_least ? ">=" : "") << fmt_g(g.fall, 3);
  t << "\n  the same design with state feedback: r* = " << radius_text(st.state)
    << "; with the damper c_d = " << fmt_g(st.damping) << ": r* = " << radius_text(st.damper) << "\n"
    << "  " << st.evaluations << " closed-loop spectra in " << fmt_g(st.wall_time_s, 3)
    << " s (radius: " << r.evaluations << " in " << fmt_g(r.wall_time_s, 3) << " s)\n"
    << "  wrote " << out_dir << "/{summary.json,map.csv,map.gp" << (note.empty() ? ",map.png" : "") << "}\n";
  if (!note.empty()) t << "  " << note << "\n";
  return t.str();
}

CommandResult failed(const std::string& message) {
  CommandResult out;
  out.exit_code = kExitNumericalFailure;
  out.json = {{"status", "failed"}, {"message", message}};
  out.text = "hyperarm robustness: FAILED: " + message + "\n";
  return out;
}

}  // namespace

// An arm (simulation.segments > 1 or [[segment]] tables): the radius of a model error its segments
// share, for the independent designs and the coupled design side by side (coupled.hpp, MATH.md §16).
CommandResult run_arm_robustness(const Scenario& sc, const std::string& out_dir) {
  nlohmann::json j;
  j["scenario"] = to_json(sc.resolved);
  j["system"] = "arm";
  j["base"] = to_string(sc.run.base);
  std::string text = "hyperarm robustness: " + std::to_string(sc.run.segments) + " segment(s) in series (" +
                     to_string(sc.run.base) + " base), every segment's (a, b, c, d) scaled alike, on " +
                     to_string(sc.arm[0].space) + " N = " + std::to_string(sc.arm[0].N) + "\n";
  for (ArmDesign d : {ArmDesign::independent, ArmDesign::coupled}) {
    const CoupledLoopRadius r = coupled_loop_radius(sc.arm, sc.run.base, d);
    if (!r.ok()) return failed(std::string(to_string(d)) + " design: " + r.message);
    j[to_string(d)] =
        members_json(r, {"design", "radius", "worst_scale", "nominal_abscissa", "plants", "wall_time_s"});
    if (!r.message.empty()) j[to_string(d)]["message"] = r.message;
    text += "  " + std::string(to_string(d)) + " design: nominal abscissa " + fmt_g(r.nominal_abscissa, 4) +
            ", radius " + fmt_g(r.radius, 3) + (r.message.empty() ? "" : " (" + r.message + ")") + ", " +
            std::to_string(r.plants) + " plants\n";
  }
  if (Cluster::rank() == 0) write_set(output_directory(out_dir), {}, j);
  CommandResult out;
  out.json = j;
  out.text = text + "  written: " + out_dir + "/summary.json\n";
  return out;
}

CommandResult run_robustness(const Scenario& sc, const std::string& out_dir) {
  if (out_dir.empty()) throw ConfigError("--out DIR is required");
  if (sc.run.segments > 1 || !first_segment_key(sc).empty()) return run_arm_robustness(sc, out_dir);
  const Study st = robustness_study(sc.segment, sc.robustness, sc.robustness_input.map, sc.robustness_input.refine != 0);
  if (!st.ok()) return failed(st.message);
  for (const RobustRadius* x : {&st.state, &st.damper})
    if (!x->ok()) return failed(x->message);
  nlohmann::json j = summary_json(sc, st);
  std::string note;
  if (Cluster::rank() == 0) {  // every rank holds the whole study (robustness.hpp); rank 0 writes it
    const std::filesystem::path dir = output_directory(out_dir);
    write_set(dir,
              {{"map.csv", map_csv(st.map)},
               {"map.dat", map_dat(st.map)},
               {"map.gp", map_script(st.map, st.reported.radius)}},
              j);
    note = run_gnuplot(dir, "map.gp");
  }
  j["figure"] = note.empty();
  CommandResult out;
  out.json = j;
  out.text = summary_text(sc, st, out_dir, note);
  return out;
}

Command robustness_command() {
  auto out_dir = std::make_shared<std::string>();
  Command c;
  c.name = "robustness";
  c.help = "Robust radius, margins and stability map of the design against plant uncertainty";
  c.options = [out_dir](CLI::App& app, CommonOptions&) {
    app.add_option("--out", *out_dir, "Output directory (summary.json, map.csv, map.png)")->required();
  };
  c.run = [out_dir](const Scenario& sc, const CommonOptions&) { return run_robustness(sc, *out_dir); };
  c.work = [](const Scenario& sc, int workers) { return std::vector<WorkEstimate>{robustness_work(sc, workers)}; };
  c.threads = [](const Scenario& sc) { return sc.robustness.threads; };
  c.over_ranks = true;
  c.arm = true;
  return c;
}

}  // namespace hyperarm::cli
