// The rod section of `hyperarm run`'s report (report.hpp): the realistic law on the planar rod
// whose design model is the scenario's plant (rod.* keys, MATH.md §13) beside the same law on the
// linear model: the two backbones, the tip angles, the rod's energy and the cables' tensions.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "output.hpp"
#include "report.hpp"

namespace hyperarm::cli {

namespace {
// The recorded shapes the figure draws: at most five, spread over the run.
std::vector<std::size_t> drawn(std::size_t shapes) {
  std::vector<std::size_t> k;
  if (shapes == 0) return k;
  for (std::size_t m : {0, 1, 2, 3, 4}) k.push_back(std::min(shapes - 1, m * (shapes - 1) / 4));
  k.erase(std::unique(k.begin(), k.end()), k.end());
  return k;
}
}  // namespace

RodSection run_rod_section(const Scenario& sc, const LawRun& main, const SimulationOptions& so) {
  RodSection R;
  SegmentSpec s = sc.segment;
  s.controller.type = main.law;
  s.observer_options.variant = main.observer;
  s.rod.model = PlantModel::rod;
  R.spec = s;
  const ClosedLoop loop(s);
  if (!loop.ok()) {
    R.run.status = loop.status();
    R.run.message = loop.message();
    return R;
  }
  R.run = simulate(loop, so);  // a lost rod is a result: its record up to the loss is kept
  return R;
}

void write_rod_data(const std::filesystem::path& dir, const ReportInput& in) {
  const SimulationResult &rod = in.rod.run, &linear = in.laws[0].simulation;
  if (rod.series.empty()) return;
  std::ostringstream os;
  os << "t,tip_linear,tip_rod,tau_rod,energy,tension_a,tension_b\n";
  for (std::size_t k = 0; k < rod.series.size(); ++k)
    os << fmt_g(rod.series[k].t, 8) << ','
       << (k < linear.series.size() ? fmt_g(linear.series[k].ql, 10) : "nan") << ','
       << fmt_g(rod.series[k].ql, 10) << ',' << fmt_g(rod.series[k].tau, 10) << ','
       << fmt_g(rod.rod.energy[k], 10) << ',' << fmt_g(rod.rod.tension_a[k], 10) << ','
       << fmt_g(rod.rod.tension_b[k], 10) << "\n";
  write_atomic(dir, "rod.csv", os.str());
  // rod_backbone.dat: per drawn time two blocks, the rod's nodes and the linear model's backbone.
  std::ostringstream bb;
  for (std::size_t m : drawn(rod.rod.backbones.size())) {
    const auto& [t, nodes] = rod.rod.backbones[m];
    bb << "# rod, t = " << fmt_g(t) << "\n";
    for (std::size_t i = 0; i + 1 < nodes.size(); i += 2)
      bb << fmt_g(nodes[i], 8) << ' ' << fmt_g(nodes[i + 1], 8) << "\n";
    bb << "\n\n# linear model, t = " << fmt_g(t) << "\n";
    if (m < linear.shapes.size())
      for (const auto& [x, y] : backbone({linear.shapes[m].second}, {in.sc.segment.plant.l}))
        bb << fmt_g(x, 8) << ' ' << fmt_g(y, 8) << "\n";
    bb << "\n\n";
  }
  write_atomic(dir, "rod_backbone.dat", bb.str());
}

std::string rod_figures(const ReportInput& in) {
  const SimulationResult& rod = in.rod.run;
  if (rod.series.empty()) return "";
  std::ostringstream gp;
  gp << "  set output 'rod.'.fmt\n  set multiplot layout 1,2 title 'The segment as a rod (rod.*) beside the "
        "linear model, the same law'\n"
     << "  set datafile separator whitespace\n  set datafile nocolumnheaders\n  set size ratio -1\n"
     << "  set xlabel 'x [m]'\n  set ylabel 'y [m]'\n  set title 'Backbones: rod (solid), linear model "
        "(dashed)'\n"
     << "  plot ";
  const auto times = drawn(rod.rod.backbones.size());
  for (std::size_t j = 0; j < times.size(); ++j)
    gp << (j ? ", " : "") << "'rod_backbone.dat' index " << 2 * j << " with lines lw 2 lc " << j + 1
       << " title 't = " << fmt_g(rod.rod.backbones[times[j]].first, 3) << "', '' index " << 2 * j + 1
       << " with lines dt 2 lw 1 lc " << j + 1 << " notitle";
  gp << "\n  set size noratio\n  set datafile separator ','\n  set datafile columnheaders\n"
     << "  set xlabel 't [s]'\n  set ylabel 'q(t,l) [rad]'\n  set title 'Tip angle'\n"
     << "  plot 'rod.csv' using 't':'tip_linear' with lines lw 2 title 'linear model', '' using "
        "'t':'tip_rod' with "
        "lines lw 2 title 'rod'\n  unset multiplot\n"
     << "  set output 'rod_energy.'.fmt\n  set multiplot layout 1,2 title 'The rod: energy and cables'\n"
     << "  set ylabel 'E [J]'\n  set title 'Energy (kinetic, strain, loads)'\n"
     << "  plot 'rod.csv' using 't':'energy' with lines lw 2 notitle\n"
     << "  set ylabel 'tension [N]'\n  set title '"
     << (in.rod.spec.rod.actuator == RodActuator::cables
             ? "Cable tensions"
             : "Cable tensions (none: the torque is a tip couple)")
     << "'\n  plot 'rod.csv' using 't':'tension_a' with steps lw 2 title 'cable a', '' using 't':'tension_b' "
        "with steps lw 2 title 'cable b'\n  unset multiplot\n";
  return gp.str();
}

void rod_section(std::ostringstream& md, const ReportInput& in) {
  const RodSection& R = in.rod;
  const SimulationResult &rod = R.run, &linear = in.laws[0].simulation;
  const RodModel& m = R.spec.rod;
  md << "## The segment as a rod\n\n"
     << "The same design and law (" << to_string(in.laws[0].law)
     << ") on the planar geometrically exact rod whose design model is the scenario's plant (MATH.md §13, "
        "`rod.*`): mass ratio rho_A l^2 / I_rho = "
     << fmt_g(m.mass_ratio) << ", shear and extension stiffness GA l^2 / EI = " << fmt_g(m.stiffness) << ", "
     << m.elements << " elements, gravity " << fmt_g(m.gravity) << " m/s^2, the torque "
     << (m.actuator == RodActuator::cables ? "through two cables at r_c = " + fmt_g(m.cable_offset) + " m"
                                           : "as a tip couple")
     << ".\n\n";
  if (rod.series.empty()) {
    md << "Not run: " << rod.message << "\n\n";
    return;
  }
  const double ref = in.laws[0].simulation.series.empty() ? 0.0 : in.sc.segment.reference.tip_angle;
  md << "| quantity | linear model | rod |\n|---|---|---|\n"
     << "| outcome | held | " << (rod.ok() ? std::string("held") : "lost: " + rod.message) << " |\n"
     << "| tip angle at the end of the record | " << fmt_g(linear.series.back().ql, 4) << " | "
     << fmt_g(rod.series.back().ql, 4) << " (at t = " << fmt_g(rod.series.back().t, 4) << ") |\n"
     << "| reference tip angle | " << fmt_g(ref, 4) << " | " << fmt_g(ref, 4) << " |\n"
     << "| largest angle of the rod | | " << fmt_g(rod.rod.largest_angle, 4) << " rad |\n"
     << "| samples with a slack / saturated cable | | " << rod.rod.slack_samples << " / "
     << rod.rod.saturated_samples << " |\n\n"
     << "![rod](rod.png)\n\n![rod energy](rod_energy.png)\n\n"
     << "Where the design keeps its promise on the rod, against amplitude, mass ratio and gravity: "
        "`hyperarm rod-validity`.\n\n";
}

}  // namespace hyperarm::cli
