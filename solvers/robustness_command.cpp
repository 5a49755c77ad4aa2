// `hyperarm robustness --out DIR`: how far the simulated plant may be from the model. The robust
// radius and the worst plant of the design, its one-sided margins, a stability map over two
// coefficients, and the radius of the same design with state feedback (no observer) and with a
// boundary damper, so that the part limiting the radius shows (robustness.hpp, MATH.md §9).
#include <cmath>
#include <sstream>

#include "cluster.hpp"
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

// Everything the command computes: the design's radius, margins and map, the comparisons, and the
// radius on twice the grid.
struct Study {
  RobustRadius radius, state, damper, fine;
  // The radius reported: on N alone, or with the refinement the converged value's estimate
  // (reported_radius below); `method` says which.
  RobustRadius reported;
  std::string method = "N";
  Margins margins;
  StabilityMap map;
  double damping = 0;  // the damper's c_d
  int fine_N = 0;
  bool refined = false;
  // The reported radius's error, estimated from the two grids: |r_2N - r_N| / 3 for finite
  // differences (the Richardson estimate of r_2N's error, second order), |r_2N - r_N| for the
  // spectral loop. It is resolved when that is within the search's tolerance (or was not refined).
  double tolerance = 0;
  bool second_order = true;
  [[nodiscard]] double error_estimate() const {
    return std::abs(fine.radius - radius.radius) / (second_order ? 3.0 : 1.0);
  }
  [[nodiscard]] bool resolved() const { return !refined || error_estimate() <= tolerance; }
  [[nodiscard]] long long evaluations() const {
    return radius.evaluations + margins.evaluations + map.evaluations + state.evaluations +
           damper.evaluations + fine.evaluations;
  }
  [[nodiscard]] double wall_time_s() const {
    return radius.wall_time_s + margins.wall_time_s + map.wall_time_s + state.wall_time_s +
           damper.wall_time_s + fine.wall_time_s;
  }
};

Study run_study(const Scenario& sc, const RobustnessAnalysis& analysis) {
  const RobustnessOptions& o = sc.robustness;
  Study st;
  st.radius = analysis.radius();
  st.margins = analysis.margins();
  st.map = analysis.map(sc.map_x, sc.map_y, sc.map_span, sc.map_points, sc.map_points);
  // The same design without the observer (state feedback) and with a boundary damper.
  SegmentSpec state = sc.segment, damper = sc.segment;
  state.controller.type = ControllerType::state_feedback;
  damper.controller.damping = std::max(sc.segment.controller.damping, 2.0);
  st.damping = damper.controller.damping;
  st.state = RobustnessAnalysis(state, o).radius();
  st.damper = RobustnessAnalysis(damper, o).radius();
  RobustnessOptions fine = o;
  fine.N = 2 * o.N;
  st.fine_N = fine.N;
  st.refined = sc.refine != 0;
  st.tolerance = o.tolerance;
  st.second_order = o.space == SpaceScheme::finite_difference;
  st.reported = st.radius;
  if (st.refined) {
    st.fine = RobustnessAnalysis(sc.segment, fine).radius();
    // An over-estimated radius is the unsafe direction: report the smallest of the two grids'
    // radii and, for finite differences (second order in N), their Richardson extrapolation
    // r_2N + (r_2N - r_N) / 3. The worst plant is the one found on 2N.
    double r = std::min(st.radius.radius, st.fine.radius);
    st.method = "the smaller of N and 2N";
    if (o.space == SpaceScheme::finite_difference && !st.fine.at_least) {
      const double extrapolated = st.fine.radius + (st.fine.radius - st.radius.radius) / 3.0;
      if (extrapolated < r) {
        r = std::max(extrapolated, 0.0);
        st.method = "Richardson extrapolation of N and 2N";
      }
    }
    st.reported = st.fine;
    st.reported.radius = r;
    st.reported.at_least = st.radius.at_least && st.fine.at_least;
  }
  return st;
}

std::string unresolved_warning(const Scenario& sc, const Study& st) {
  return "the radius moves by " + fmt_g(st.fine.radius - st.radius.radius, 3) +
         " from N = " + std::to_string(sc.robustness.N) + " to " + std::to_string(st.fine_N) +
         " (estimated error " + fmt_g(st.error_estimate(), 3) +
         ", above robustness.tolerance = " + fmt_g(sc.robustness.tolerance) +
         "): not resolved; raise robustness.N";
}

nlohmann::json summary_json(const Scenario& sc, const Study& st) {
  const RobustnessOptions& o = sc.robustness;
  nlohmann::json j = radius_json(st.reported);
  j["status"] = "success";
  j["controller"] = to_string(sc.segment.controller.type);
  j["model"] = plant_json(sc.segment.plant);
  j["parameters"] = sc.robustness_parameters;
  j["required_decay"] = o.required_decay;
  j["discretisation"] = {{"method", to_string(o.space)}, {"N", o.N}};
  if (sc.refine)
    j["refinement"] = {{"N", st.fine_N},
                       {"radius", st.fine.radius},
                       {"radius_N", st.radius.radius},
                       {"change", st.fine.radius - st.radius.radius},
                       {"error_estimate", st.error_estimate()},
                       {"resolved", st.resolved()},
                       {"reported", st.method}};
  nlohmann::json mj = nlohmann::json::object();
  for (const Margin& g : st.margins.margins)
    mj[to_string(g.parameter)] = members_json(g, {"rise", "fall", "rise_at_least", "fall_at_least"});
  j["margins"] = mj;
  j["compare"]["state_feedback"] = radius_json(st.state);
  j["compare"]["damper"] = radius_json(st.damper);
  j["compare"]["damper"]["damping"] = st.damping;
  j["map"] = {{"x", to_string(st.map.x)},
              {"y", to_string(st.map.y)},
              {"span", sc.map_span},
              {"points", sc.map_points},
              {"evaluations", st.map.evaluations}};
  j["evaluations"] = st.evaluations();
  j["wall_time_s"] = st.wall_time_s();
  j["radius_evaluations"] = st.radius.evaluations;
  j["radius_wall_time_s"] = st.radius.wall_time_s;
  j["warnings"] = nlohmann::json::array();
  if (!st.resolved()) j["warnings"].push_back(unresolved_warning(sc, st));
  j["config"] = to_json(sc.resolved);
  return j;
}

std::string summary_text(const Scenario& sc, const Study& st, const std::string& out_dir,
                         const std::string& note) {
  const RobustRadius& r = st.reported;
  std::ostringstream t;
  auto radius_text = [](const RobustRadius& x) { return (x.at_least ? ">= " : "") + fmt_g(x.radius, 4); };
  t << "hyperarm robustness: " << to_string(sc.segment.controller.type) << ", " << sc.robustness_parameters
    << " each within 1 +- r of the model (" << to_string(sc.robustness.space) << ", N = " << sc.robustness.N
    << ")\n"
    << "  robust radius r* = " << radius_text(r) << " (nominal abscissa " << fmt_g(r.nominal_abscissa, 4)
    << ")";
  if (sc.refine)
    t << "; " << st.method << " (N = " << sc.robustness.N << ": " << radius_text(st.radius)
      << ", N = " << st.fine_N << ": " << radius_text(st.fine) << ")";
  t << "\n";
  if (!st.resolved()) t << "  warning: " << unresolved_warning(sc, st) << "\n";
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
    << "  " << st.evaluations() << " closed-loop spectra in " << fmt_g(st.wall_time_s(), 3)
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

CommandResult run_robustness(const Scenario& sc, const std::string& out_dir) {
  if (out_dir.empty()) throw ConfigError("--out DIR is required");
  const RobustnessAnalysis analysis(sc.segment, sc.robustness);
  if (!analysis.ok()) return failed(analysis.message());
  const Study st = run_study(sc, analysis);
  for (const RobustRadius* x : {&st.radius, &st.state, &st.damper})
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
  return c;
}

}  // namespace hyperarm::cli
