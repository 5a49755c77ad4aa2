// The robustness section of `hyperarm run`'s report (report.hpp): data files, figures, markdown.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "output.hpp"
#include "report.hpp"

namespace hyperarm::cli {
namespace {

std::string radius_text(const RobustRadius& r) {
  if (!r.ok()) return "n/a (" + r.message + ")";
  return (r.at_least ? ">= " : "") + fmt_g(r.radius, 3);
}

std::string perturbed_csv(const RobustnessSection& R) {
  std::ostringstream os;
  os << "t,tip_design" << (R.has_robust() ? ",tip_robust" : "") << "\n";
  const auto& a = R.perturbed.series;
  for (std::size_t k = 0; k < a.size(); ++k) {
    os << fmt_g(a[k].t, 8) << ',' << (std::abs(a[k].ql) < 1e6 ? fmt_g(a[k].ql, 8) : "nan");
    if (R.has_robust()) {
      const auto& b = R.robust_perturbed.series;
      os << ',' << (k < b.size() && std::abs(b[k].ql) < 1e6 ? fmt_g(b[k].ql, 8) : "nan");
    }
    os << "\n";
  }
  return os.str();
}

// One heat map, white at abscissa 0 (the stability boundary), the model marked.
std::string map_plot(const std::string& data, const std::string& title, const StabilityMap& m) {
  std::ostringstream gp;
  gp << "  set title '" << title << "'\n  set xlabel '" << to_string(m.x) << " / model'\n  set ylabel '"
     << to_string(m.y) << " / model'\n";
  if (!m.x_scales.empty() && !m.y_scales.empty())  // the axes end where the map does
    gp << "  set xrange [" << fmt_g(m.x_scales.front(), 8) << ":" << fmt_g(m.x_scales.back(), 8) << "]\n"
       << "  set yrange [" << fmt_g(m.y_scales.front(), 8) << ":" << fmt_g(m.y_scales.back(), 8) << "]\n";
  gp << "  splot '" << data << "' using 1:2:3 with pm3d notitle\n";
  return gp.str();
}

}  // namespace

void write_robustness_data(const std::filesystem::path& dir, const ReportInput& in) {
  const RobustnessSection& R = in.robustness;
  write_atomic(dir, "map_design.dat", map_dat(R.map));
  if (R.has_robust()) write_atomic(dir, "map_robust.dat", map_dat(R.robust_map));
  write_atomic(dir, "perturbed.csv", perturbed_csv(R));
}

std::string robustness_figures(const ReportInput& in) {
  const RobustnessSection& R = in.robustness;
  std::vector<const SimulationResult*> runs{&R.perturbed};
  if (R.has_robust()) runs.push_back(&R.robust_perturbed);
  const auto& reference = in.sc.segment.reference;
  const TipRange range = tip_range(runs, reference.active ? reference.tip_angle : 0.0);
  std::ostringstream gp;
  gp << "  set output 'robustness_maps.'.fmt\n  set view map\n  set palette defined (-1 'blue', 0 'white', 1 "
        "'red')\n  set cbrange [-0.5:0.5]\n  set cblabel 'closed-loop abscissa'\n"
     << "  set label 10 '' at 1,1,0 point pt 7 ps 1.2 lc rgb 'black' front\n";
  if (R.has_robust())
    gp << "  set multiplot layout 1,2 title 'Stability maps (red: unstable; dot: the model)'\n";
  gp << map_plot("map_design.dat", "the scenario design (r* = " + radius_text(R.radii.front().second) + ")",
                 R.map);
  if (R.has_robust()) {
    gp << map_plot("map_robust.dat", "the robust design (r* = " + radius_text(R.robust_radius) + ")",
                   R.robust_map)
       << "  unset multiplot\n";
  }
  gp << "  unset view\n  unset label 10\n  set xrange [*:*]\n  set datafile separator ','\n  set datafile "
        "columnheaders\n"
     << "  set output 'perturbed.'.fmt\n  set title 'Tip angle on the plant a'' = " << fmt_g(R.perturbation)
     << " a (the designs use a)'\n  set xlabel 't [s]'\n  set ylabel 'q(t,l) [rad]'\n"
     << "  set yrange [" << range.gnuplot() << "]\n"
     << "  plot 'perturbed.csv' using \"t\":\"tip_design\" with lines lw 2 title 'scenario design"
     << (range.left_by(R.perturbed) ? " (leaves the plot: diverges)" : "") << "'";
  if (R.has_robust())
    gp << ", '' using \"t\":\"tip_robust\" with lines lw 2 title 'robust design"
       << (range.left_by(R.robust_perturbed) ? " (leaves the plot: diverges)" : "") << "'";
  gp << "\n  set yrange [*:*]\n  set datafile separator whitespace\n  set datafile nocolumnheaders\n";
  return gp.str();
}

void robustness_section(std::ostringstream& md, const ReportInput& in) {
  const RobustnessSection& R = in.robustness;
  const auto& o = in.sc.robustness;
  md << "## Robustness: a plant that is not the model\n\n"
     << "The robust radius r*: the largest r such that no plant with each of " << in.sc.robustness_input.parameters
     << " within [1 - r, 1 + r] x its model value was found unstable (corners, a local search, bisection; "
     << "`hyperarm robustness` for the margins and the check on 2N). A found radius is an upper bound: a "
     << "search, not a proof.\n\n"
     << "| law | closed loop | robust radius r* | worst plant found (a, b, c, d) |\n|---|---|---|---|\n";
  auto grid = [](const RobustnessOptions& opt) {
    return opt.space == SpaceScheme::spectral ? "spectral, degree " + std::to_string(opt.N)
                                              : "finite differences, N = " + std::to_string(opt.N);
  };
  auto row = [&](const std::string& name, const RobustRadius& r, const RobustnessOptions& opt) {
    md << "| " << name << " | " << grid(opt) << " | " << radius_text(r) << " | ";
    if (r.ok() && r.radius == 0)
      md << "the model itself (closed-loop abscissa " << fmt_g(r.nominal_abscissa, 3) << ")";
    else if (r.ok() && !r.at_least)
      md << fmt_g(r.worst_plant.a, 4) << ", " << fmt_g(r.worst_plant.b, 4) << ", "
         << fmt_g(r.worst_plant.c, 4) << ", " << fmt_g(r.worst_plant.d, 4);
    md << " |\n";
  };
  for (const auto& [law, r] : R.radii) row(law->label, r, o);
  if (R.has_robust()) row("robust design (" + R.robust_source + ")", R.robust_radius, R.robust_options);
  md << "\n![stability maps](robustness_maps.png)\n\n";
  md << "On the plant a' = " << fmt_g(R.perturbation) << " a (the designs keep a): the scenario design "
     << (R.perturbed.ok() && R.perturbed.final_error < 1e3
             ? "ends at ‖q − q^r‖ = " + fmt_g(R.perturbed.final_error, 3)
             : std::string("diverges"));
  if (R.has_robust())
    md << ", the robust design "
       << (R.robust_perturbed.ok() && R.robust_perturbed.final_error < 1e3
               ? "ends at ‖q − q^r‖ = " + fmt_g(R.robust_perturbed.final_error, 3)
               : std::string("diverges"));
  md << ".\n\n![perturbed plant](perturbed.png)\n\n";
}

}  // namespace hyperarm::cli
