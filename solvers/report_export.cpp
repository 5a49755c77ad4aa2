// The export section of `hyperarm run`'s report (report.hpp): the exported controller at
// export.sample_period, its generated code compiled and run in closed loop beside the continuous
// design on the scenario's plant, its latency and its sample-period margin.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "export_check.hpp"
#include "hyperarm/studies.hpp"
#include "output.hpp"
#include "report.hpp"

namespace hyperarm::cli {

ExportSection run_export_section(const Scenario& sc) {
  ExportSection E;
  const ClosedLoop loop(sc.segment);
  E.controller = export_controller(loop, sc.export_options);
  if (!E.controller.ok()) {
    E.note = E.controller.message;
    return E;
  }
  E.spectral_radius = sampled_radius(loop, E.controller);
  if (E.spectral_radius < 1.0) E.periods = scan_sample_periods(loop, sc.export_options);
  const double t_end = std::min(sc.simulation.t_end, 10.0);
  const auto stop = [] { return interrupt_requested(); };
  try {
    const GeneratedCode code = generate_c(E.controller, "hyperarm run", "hyperarm_controller");
    LoadedController compiled(code, "hyperarm_controller");
    E.latency_ns = compiled.latency_ns(E.controller);
    E.run = run_controller(loop, E.controller, loop, t_end,
                           compiled.step(E.controller.order(), E.controller.inputs(),
                                         E.controller.options.precision == Precision::float32),
                           stop);
  } catch (const std::runtime_error& e) {  // no compiler: the matrices' recursion in its place
    E.note = e.what();
    E.run = run_controller(loop, E.controller, loop, t_end, {}, stop);
  }
  if (!E.run.ok() && interrupt_requested())
    throw Interrupted("interrupted in the export section; nothing written");
  return E;
}

void write_export_data(const std::filesystem::path& dir, const ReportInput& in) {
  const ControllerRun& r = in.exported.run;
  std::ostringstream os;
  os << "t,tip_exported,tip_design,tau_exported,tau_design\n";
  const std::size_t every = std::max<std::size_t>(1, r.t.size() / 2000);
  for (std::size_t k = 0; k < r.t.size(); k += every)
    os << fmt_g(r.t[k], 8) << ',' << fmt_g(r.tip[k], 10) << ',' << fmt_g(r.design_tip[k], 10) << ','
       << fmt_g(r.tau[k], 10) << ',' << fmt_g(r.design_tau[k], 10) << "\n";
  write_atomic(dir, "exported.csv", os.str());
}

std::string export_figures(const ReportInput& in) {
  if (!in.exported.ok()) return "";
  std::ostringstream gp;
  gp << "  set datafile separator ','\n  set datafile columnheaders\n  set output 'exported.'.fmt\n  set "
        "multiplot layout 1,2 title 'The exported controller at T = "
     << fmt_g(in.exported.controller.options.sample_period) << " s beside the continuous design'\n"
     << "  set xlabel 't [s]'\n  set ylabel 'q(t,l) [rad]'\n  set title 'Tip angle'\n"
     << "  plot 'exported.csv' using 't':'tip_design' with lines lw 3 title 'continuous design', '' using "
        "'t':'tip_exported' with lines lw 1 title 'exported (sampled)'\n"
     << "  set ylabel 'tau [N m]'\n  set title 'Torque'\n"
     << "  plot 'exported.csv' using 't':'tau_design' with lines lw 3 title 'continuous design', '' using "
        "'t':'tau_exported' with steps lw 1 title 'exported (held)'\n"
     << "  unset multiplot\n  set datafile separator whitespace\n  set datafile nocolumnheaders\n";
  return gp.str();
}

void export_section(std::ostringstream& md, const ReportInput& in) {
  const ExportSection& E = in.exported;
  md << "## The controller for the real arm (hyperarm export)\n\n";
  if (!E.controller.ok()) {
    md << "Not exported: " << E.note << "\n\n";
    return;
  }
  const DiscreteController& c = E.controller;
  const ControllerRun& r = E.run;
  md << "The design exported at T = " << fmt_g(c.options.sample_period)
     << " s (`export.*`: " << to_string(c.options.method) << ", " << c.order() << " states, "
     << to_string(c.options.precision) << (c.options.delay_samples ? ", one sample of delay" : "") << "), "
     << (E.latency_ns > 0 ? "its generated C compiled and" : "the matrices' recursion (" + E.note + ")")
     << " run in closed loop with the scenario's plant (its grid, sampled and held exactly) beside the "
        "continuous design on the same plant, over "
     << fmt_g(r.t.empty() ? 0.0 : r.t.back()) << " s.\n\n| quantity | value |\n|---|---|\n"
     << "| tip angle: largest difference / step | " << fmt_g(r.relative_tip_error(), 3) << " |\n"
     << "| torque: rms difference / excursion | "
     << fmt_g(r.tau_scale > 0 ? r.tau_rms_error / r.tau_scale : 0.0, 3) << " |\n"
     << "| sampled loop's spectral radius | " << fmt_g(E.spectral_radius, 8) << " |\n"
     << "| largest stable sample period (the first stable interval; on the plant " << E.periods.plant << ") | "
     << fmt_g(E.periods.largest_stable_period, 3) << " s |\n"
     << "| step latency (this machine, median of 5) | "
     << (E.latency_ns > 0 ? fmt_g(E.latency_ns, 3) + " ns" : "n/a (no C compiler)") << " |\n\n";
  if (E.ok()) md << "![exported](exported.png)\n\n";
  md << "The files for the arm: `hyperarm export --out DIR` (and `--check` against a finer plant).\n\n";
}

}  // namespace hyperarm::cli
