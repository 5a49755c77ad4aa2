#include "report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "output.hpp"

namespace hyperarm::cli {
namespace {

const std::string kNaN = "nan";  // a missing value in the CSV files (gnuplot skips it)

// "label [unit]" with the unit of `key` as the registry states it ("label" when it has none).
std::string with_unit(const std::string& label, const std::string& key) {
  const config::Key* k = config::find_key(key);
  return k == nullptr || k->unit.empty() ? label : label + " [" + k->unit + "]";
}
// The units of the metrics (SimulationResult): times in s, the L2 norm over s of an angle, a torque.
const std::string kTimeUnit = " [s]", kNormUnit = " [rad m^1/2]", kTorqueUnit = " [N m]",
                  kRateUnit = " [1/s]";

std::string timeseries_csv(const ReportInput& in) {
  const LawRun& main = in.laws[0];
  std::ostringstream ts;
  ts << "t";
  for (const auto& L : in.laws) ts << ",tip_" << to_string(L.law) << ",obs_err_" << to_string(L.law) << ",tau_" << to_string(L.law);
  ts << ",reference\n";
  const ClosedLoop ref_loop(in.sc.segment);
  const double qref = ref_loop.reference()(in.sc.segment.N);
  for (std::size_t k = 0; k < main.simulation.series.size(); ++k) {
    ts << fmt_g(main.simulation.series[k].t, 8);
    for (const auto& L : in.laws) {
      if (!L.ok() || k >= L.simulation.series.size()) {
        ts << ",nan,nan,nan";
        continue;
      }
      const auto& x = L.simulation.series[k];
      const bool finite = std::abs(x.ql) < 1e6;
      ts << ',' << (finite ? fmt_g(x.ql, 8) : kNaN) << ',' << fmt_g(x.observer_error, 8) << ','
         << (finite ? fmt_g(x.tau, 8) : kNaN);
    }
    ts << ',' << fmt_g(qref, 8) << "\n";
  }
  return ts.str();
}

// A kernel on a regular (s, z) grid, NaN outside its triangle (gnuplot pm3d input).
std::string kernel_dat(const TriangleKernel& k, double l) {
  std::ostringstream os;
  const int n = 60;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      const double s = l * i / n, z = l * j / n;
      os << fmt_g(s) << ' ' << fmt_g(z) << ' ' << (k.contains(s, z) ? fmt_g(k(s, z), 8) : "NaN") << "\n";
    }
    os << "\n";
  }
  return os.str();
}

std::string gains_csv(const ReportInput& in) {
  std::ostringstream os;
  os << "s,k10,k11,k10_paper,k11_paper\n";
  const double l = in.sc.plant().l;
  const bool paper = in.paper_design.ok();
  for (int i = 0; i <= 200; ++i) {
    const double s = l * i / 200;
    const auto k10 = [&](bool printed) {
      const TaperedDesign* t = printed ? in.paper_tapered : in.tapered;
      return t ? t->k10(s) : (printed ? in.paper_design : in.design).k10(s);
    };
    const auto k11 = [&](bool printed) {
      const TaperedDesign* t = printed ? in.paper_tapered : in.tapered;
      return t ? t->k11(s) : (printed ? in.paper_design : in.design).k11(s);
    };
    os << fmt_g(s) << ',' << fmt_g(k10(false), 10) << ',' << fmt_g(k11(false), 10) << ','
       << (paper ? fmt_g(k10(true), 10) : kNaN) << ',' << (paper ? fmt_g(k11(true), 10) : kNaN) << "\n";
  }
  return os.str();
}

std::string eigenvalues_csv(const ReportInput& in) {
  std::ostringstream os;
  os << "re,im,set\n";
  for (const auto& L : in.laws)
    if (L.ok() && L.spectrum.ok() && L.law != ControllerType::none)
      for (const auto& z : slowest_modes(L.spectrum.eigenvalues, 40))
        os << fmt_g(z.real()) << ',' << fmt_g(z.imag()) << ',' << to_string(L.law) << "\n";
  for (const auto& z : slowest_modes(closed_loop_target(in.sc.segment, 20), 40))
    os << fmt_g(z.real()) << ',' << fmt_g(z.imag()) << ",target\n";
  return os.str();
}

// The arm's backbone (the realistic law, each segment its own run) at the recorded times.
std::string backbone_dat(const ReportInput& in) {
  std::ostringstream os;
  std::vector<double> lengths;
  for (const auto& s : in.arm) lengths.push_back(s.spec.plant.l);
  const auto& times = in.arm.front().sim.shapes;
  for (std::size_t m = 0; m < times.size(); ++m) {
    std::vector<std::vector<double>> prof;
    for (const auto& s : in.arm) prof.push_back(s.sim.shapes[m].second);
    os << "# t = " << fmt_g(times[m].first) << "\n";
    for (const auto& [x, y] : backbone(prof, lengths)) os << fmt_g(x, 8) << ' ' << fmt_g(y, 8) << "\n";
    os << "\n\n";
  }
  return os.str();
}

std::string col(const std::string& name) { return "\"" + name + "\""; }
// Each law's colour in every figure, far apart (the printed law red, state feedback blue).
std::string colour(ControllerType law) {
  switch (law) {
    case ControllerType::none: return "#7f7f7f";
    case ControllerType::paper: return "#d62728";
    case ControllerType::state_feedback: return "#1f77b4";
    case ControllerType::output_feedback: return "#2ca02c";
  }
  return "#000000";
}
// A law's name as a figure title (gnuplot reads '_' as a subscript).
std::string title(std::string name) {
  for (char& c : name)
    if (c == '_') c = ' ';
  return name;
}

// A tapered segment's profiles and its travel time along the arm.
std::string profile_csv(const ReportInput& in) {
  std::ostringstream os;
  os << "s,stiffness,inertia,foundation,sigma,gauge\n";
  const Taper& t = in.sc.segment.taper;
  const double l = in.sc.plant().l;
  for (int i = 0; i <= 200; ++i) {
    const double s = l * i / 200;
    os << fmt_g(s) << ',' << fmt_g(t.e(s, l), 10) << ',' << fmt_g(t.i(s, l), 10) << ','
       << fmt_g(t.r(s, l), 10) << ',' << fmt_g(in.tapered->map.sigma(s), 10) << ','
       << fmt_g(in.tapered->map.gauge(s), 10) << "\n";
  }
  return os.str();
}

}  // namespace

namespace {
// Whether the tip error is smaller over the last quarter of the run than before it.
bool stays(const SimulationResult& run, double reference) {
  if (!run.ok() || run.series.size() < 4) return false;
  const std::size_t quarter = run.series.size() * 3 / 4;
  double before = 0.0, after = 0.0;
  for (std::size_t k = 0; k < run.series.size(); ++k) {
    double& side = k < quarter ? before : after;
    side = std::max(side, std::abs(run.series[k].ql - reference));
  }
  return std::isfinite(after) && after < before;
}
}  // namespace

TipRange tip_range(const std::vector<const SimulationResult*>& runs, double reference) {
  TipRange r{false, reference, reference};
  for (const SimulationResult* run : runs)
    if (stays(*run, reference)) {
      r.bounded = true;
      for (const auto& x : run->series) {
        r.lo = std::min(r.lo, x.ql);
        r.hi = std::max(r.hi, x.ql);
      }
    }
  const double pad = 0.05 * std::max(r.hi - r.lo, 1e-3);
  r.lo -= pad;
  r.hi += pad;
  return r;
}

std::string TipRange::gnuplot() const { return bounded ? fmt_g(lo, 6) + ":" + fmt_g(hi, 6) : "*:*"; }

bool TipRange::left_by(const SimulationResult& run) const {
  if (!bounded) return false;
  for (const auto& x : run.series)
    if (!(x.ql >= lo && x.ql <= hi)) return true;
  return false;
}

void write_report_data(const std::filesystem::path& dir, const ReportInput& in) {
  // The kernels live on [0, l], a tapered segment's on [0, sigma(l)] (the travel-time coordinate).
  const double l = in.tapered ? in.tapered->map.L : in.sc.plant().l;
  if (in.tapered) write_atomic(dir, "profile.csv", profile_csv(in));
  write_atomic(dir, "timeseries.csv", timeseries_csv(in));
  write_atomic(dir, "kernel_k0.dat", kernel_dat(in.design.kernels.k0, l));
  write_atomic(dir, "kernel_k1.dat", kernel_dat(in.design.kernels.k1, l));
  write_atomic(dir, "gains.csv", gains_csv(in));
  write_atomic(dir, "eigenvalues.csv", eigenvalues_csv(in));
  write_atomic(dir, "backbone.dat", backbone_dat(in));
  write_robustness_data(dir, in);
  write_export_data(dir, in);
}

namespace {
// The plot of the closed-loop eigenvalues: hollow markers of decreasing size, so that a law whose
// eigenvalues coincide with another's (the backstepping laws share the target's) stays visible
// around it; the target on top, small and filled.
std::string eigenvalue_plot(const ReportInput& in) {
  const int marker[] = {4, 8, 12, 1};
  const double size[] = {2.2, 1.7, 1.2, 0.9};
  std::ostringstream gp;
  int drawn = 0;
  // Each set by its column (strcol(3)): every row of eigenvalues.csv under its header is drawn.
  const auto set = [](const std::string& name) {
    return "'eigenvalues.csv' using 1:(strcol(3) eq '" + name + "' ? $2 : NaN)";
  };
  for (const auto& L : in.laws)
    if (L.law != ControllerType::none && L.ok() && L.spectrum.ok()) {
      gp << set(to_string(L.law)) << " with points pt " << marker[drawn % 4] << " ps " << size[drawn % 4]
         << " lw 1.5 lc rgb '" << colour(L.law) << "' title '" << title(to_string(L.law)) << "', ";
      ++drawn;
    }
  gp << set("target") << " with points pt 7 ps 0.6 lc rgb 'black' title 'target (observer + controller)'\n";
  return gp.str();
}

// The curves of timeseries.csv's columns prefix + <law> of the laws `keep` takes, each law in its
// colour; against a tip range, a law that leaves it says so in its title.
template <class Keep>
std::string law_curves(const ReportInput& in, const std::string& prefix, Keep keep, const TipRange* range) {
  std::string p;
  for (const auto& L : in.laws) {
    if (!keep(L)) continue;
    const bool off = range != nullptr && range->left_by(L.simulation);
    p += std::string(p.empty() ? "'timeseries.csv'" : ", ''") + " using " + col("t") + ":" +
         col(prefix + to_string(L.law)) + " with lines" + (p.empty() ? " lw 2" : "") + " lc rgb '" + colour(L.law) +
         "' title '" + title(to_string(L.law)) + (off ? " (leaves the plot: diverges)" : "") + "'";
  }
  return p;
}
}  // namespace

std::string figures_script(const ReportInput& in) {
  const auto& sc = in.sc;
  const double rate = in.design.predicted_decay_rate, e0 = in.laws[0].simulation.series.front().observer_error;
  const std::string t_end = fmt_g(sc.simulation.t_end);
  std::vector<const SimulationResult*> runs;
  for (const auto& L : in.laws)
    if (L.law != ControllerType::none && L.ok()) runs.push_back(&L.simulation);
  const TipRange range =
      tip_range(runs, sc.segment.reference.active ? sc.segment.reference.tip_angle : 0.0);
  const auto per_law = [&](const std::string& prefix, auto&& keep) {
    return law_curves(in, prefix, keep, prefix == "tip_" ? &range : nullptr);
  };
  auto controlled = [](const LawRun& L) { return L.law != ControllerType::none; };
  auto backstepping = [](const LawRun& L) { return control_law(L.law).uses_kernel; };
  std::ostringstream gp;
  gp << "set datafile separator ','\nset datafile columnheaders\nset key outside below\nset grid\n"
     << "do for [fmt in 'png svg'] {\n"
     << "  if (fmt eq 'png') { set terminal pngcairo size 900,520 font ',10' } else { set terminal svg size "
        "900,520 "
        "font ',10' }\n"
     << "  set output 'tip_angle.'.fmt\n  set title 'Tip angle q(t,l) and reference'\n  set xlabel 't [s]'\n"
     << "  set ylabel 'q(t,l) [rad]'\n  set yrange [" << range.gnuplot() << "]\n"
     << "  plot " << per_law("tip_", controlled) << ", '' using " << col("t") << ":" << col("reference")
     << " with lines dt 2 lw 2 title 'reference'\n  set yrange [*:*]\n"
     << "  set output 'observer_error.'.fmt\n  set title 'Observer error norm and the predicted rate'\n"
     << "  set logscale y\n  set format y '10^{%L}'\n  set ylabel '||q - q\u0302||" << kNormUnit << "' noenhanced\n"
     << "  plot " << per_law("obs_err_", controlled) << ", " << fmt_g(e0, 8) << "*exp(-" << fmt_g(rate, 8)
     << "*x) with lines dt 2 lw 2 title 'predicted exp(-" << fmt_g(rate, 4) << " t)'\n"
     << "  unset logscale y\n  set format y '%g'\n"
     << "  set output 'torque.'.fmt\n  set title 'Boundary torque tau(t)'\n  set ylabel 'tau" << kTorqueUnit << "'\n";
  if (std::isfinite(sc.segment.tau_max)) {
    const std::string lim = fmt_g(sc.segment.tau_max);
    gp << "  set arrow 1 from graph 0, first " << lim << " to graph 1, first " << lim << " nohead dt 2\n"
       << "  set arrow 2 from graph 0, first -" << lim << " to graph 1, first -" << lim << " nohead dt 2\n";
  }
  gp << "  plot " << per_law("tau_", backstepping) << "\n  unset arrow\n"
     << "  set output 'gains.'.fmt\n  set title 'Observer gains'\n  set xlabel 's [m]'\n  set ylabel 'gain [1/m]'\n"
     << "  plot 'gains.csv' using \"s\":\"k10\" with lines lw 2 title 'k10 (corrected)', '' using "
        "\"s\":\"k11\" "
        "with lines lw 2 title 'k11 (corrected)', '' using \"s\":\"k10_paper\" with lines dt 2 title 'k10 "
        "(printed)', "
        "'' using \"s\":\"k11_paper\" with lines dt 2 title 'k11 (printed)'\n"
     << "  set output 'eigenvalues.'.fmt\n  set title 'Closed-loop eigenvalues and the target'\n  set xlabel "
        "'Re [1/s]'\n"
     << "  set ylabel 'Im [1/s]'\n  plot " << eigenvalue_plot(in)
     << "  set datafile separator whitespace\n  set datafile nocolumnheaders\n"
     << "  set output 'kernels.'.fmt\n  set multiplot layout 1,2 title 'Observer kernels on their "
        "triangles'\n"
     << "  set view map\n  set xlabel 'z [m]'\n  set ylabel 's [m]'\n  set size ratio -1\n"
     << "  set title 'k0(s,z), z <= s'\n  splot 'kernel_k0.dat' using 2:1:3 with pm3d notitle\n"
     << "  set title 'k1(s,z), z >= s'\n  splot 'kernel_k1.dat' using 2:1:3 with pm3d notitle\n"
     << "  unset multiplot\n  set size noratio\n  unset view\n"
     << (in.tapered ? "  set datafile separator ','\n  set datafile columnheaders\n"
                      "  set output 'profile.'.fmt\n  set title 'Tapered segment: profiles along the arm'\n"
                      "  set xlabel 's [m]'\n  set ylabel 'relative to the reference'\n"
                      "  plot 'profile.csv' using \"s\":\"stiffness\" with lines lw 2 title 'EI / EI_{ref}', "
                      "'' using \"s\":\"inertia\" with lines lw 2 dt 2 title 'I_{rho} / I_{ref}', '' using "
                      "\"s\":\"foundation\" with lines lw 2 title 'c1 / c1_{ref}', '' using \"s\":\"sigma\" "
                      "with lines lw 2 title 'travel time sigma(s)'\n"
                    : "")
     << export_figures(in) << robustness_figures(in) << rod_figures(in)
     << "  set output 'backbone.'.fmt\n  set title 'Arm backbone r(S) (" << title(to_string(in.laws[0].law)) << ")'\n"
     << "  set xlabel 'x [m]'\n  set ylabel 'y [m]'\n  set size ratio -1\n"
     << "  plot for [k in '0 10 20 30 60'] 'backbone.dat' index (k+0) with lines lw 2 title 't = "
        "'.sprintf('%.3g', "
     << t_end
     << "*k/60.0)\n  set size noratio\n  set datafile separator ','\n  set datafile columnheaders\n}\n"
     << "set datafile separator whitespace\nset datafile nocolumnheaders\n"
     << "set terminal gif animate delay 8 size 480,420\nset output 'arm.gif'\nset size ratio -1\n"
     << "stats 'backbone.dat' using 1:2 nooutput\nset xrange [STATS_min_x-0.1:STATS_max_x+0.1]\n"
     << "set yrange [STATS_min_y-0.1:STATS_max_y+0.1]\n"
     << "do for [k=0:60] { set title sprintf('t = %.2f', " << t_end
     << "*k/60.0); plot 'backbone.dat' index k with lines lw 3 notitle }\n";
  return gp.str();
}

std::string draw_figures(const std::filesystem::path& dir) { return run_gnuplot(dir, "figures.gp"); }

namespace {

void scenario_section(std::ostringstream& md, const ReportInput& in) {
  const auto& sc = in.sc;
  const PlantCoefficients& p = sc.plant();
  const InitialShape& init = sc.input.initial;
  md << "## Scenario\n\n"
     << "Plant q_tt = a q_ss + b q_t + c q on (0, l), q_s(t,0) = 0, q_s(t,l) = d tau, sensors q(t,0), "
        "q(t,l).\n\n"
     << "| " << with_unit("a", "plant.a") << " | " << with_unit("b", "plant.b") << " | "
     << with_unit("c", "plant.c") << " | " << with_unit("d", "plant.d") << " | " << with_unit("l", "plant.l")
     << " | open loop |\n|---|---|---|---|---|---|\n"
     << "| " << fmt_g(p.a) << " | " << fmt_g(p.b) << " | " << fmt_g(p.c) << " | " << fmt_g(p.d) << " | "
     << fmt_g(p.l) << " | " << (p.c > 0 ? "unstable (c > 0)" : "stable") << " |\n\n"
     << "Initial shape q(0,s) = " << fmt_g(init.offset) << " + " << fmt_g(init.bend)
     << " (s/l)^2, observer starts from q^ = " << fmt_g(init.guess) << "; reference: tip angle "
     << (sc.segment.reference.active ? fmt_g(sc.segment.reference.tip_angle) : std::string("0 (regulation)"))
     << " (the reachable steady state through it). Simulated " << fmt_g(sc.simulation.t_end)
     << " s, dt = " << fmt_g(sc.simulation.dt) << ", N = " << sc.segment.N << ", "
     << to_string(sc.simulation.scheme) << ".\n\n";
}

// A tapered segment: its profiles, the change of variables, where the design was made.
void taper_section(std::ostringstream& md, const ReportInput& in) {
  const Taper& tp = in.sc.segment.taper;
  const LiouvilleMap& m = in.tapered->map;
  const double l = in.sc.plant().l;
  md << "## Tapered segment\n\nProfiles (`taper.law = " << to_string(tp.law)
     << "`) relative to the reference values above; the observer and the controller are designed in the "
        "travel-time coordinate sigma = int sqrt(I_rho / EI) ds with the gauge m = (EI I_rho)^(1/4) (MATH.md "
        "§12) and run on the arm with the gains mapped back.\n\n"
     << "| s | EI / EI_ref | I_rho / I_ref | c1 / c1_ref | sigma(s) |\n|---|---|---|---|---|\n";
  for (int i = 0; i <= 4; ++i) {
    const double s = l * i / 4;
    md << "| " << fmt_g(s) << " | " << fmt_g(tp.e(s, l), 5) << " | " << fmt_g(tp.i(s, l), 5) << " | "
       << fmt_g(tp.r(s, l), 5) << " | " << fmt_g(m.sigma(s), 6) << " |\n";
  }
  md << "\nTravel time sigma(l) = " << fmt_g(m.L, 8)
     << ", Robin coefficients of the transformed plant alpha_0 = " << fmt_g(m.alpha0, 6)
     << ", alpha_L = " << fmt_g(m.alphaL, 6) << " (tabulated at degree " << m.degree << "); design time "
     << fmt_g(1e3 * in.tapered->wall_time_s, 4) << " ms.\n\n";
  if (tp.law == TaperLaw::table) {
    const Taper::Fit f = tp.table_fit();
    md << "The profiles are least-squares Chebyshev fits of degree " << f.degree << " to "
       << tp.positions.size() << " samples; the largest miss of a sample is " << fmt_g(f.residual, 3)
       << " of the largest sample (`taper.fit_tolerance = " << fmt_g(tp.fit_tolerance) << "`).\n\n";
  }
  md << "![profile](profile.png)\n\n";
}

void design_section(std::ostringstream& md, const ReportInput& in) {
  const auto& sc = in.sc;
  const auto& d = in.design;
  const TaperedDesign* t = in.tapered;
  const double L = t ? t->map.L : sc.plant().l;
  if (t) taper_section(md, in);
  md << "## Design\n\n| parameter | value |\n|---|---|\n"
     << "| observer target cbar" << with_unit("", "observer.cbar") << ", theta, C0, C1 | "
     << fmt_g(sc.observer().cbar) << ", " << fmt_g(sc.observer().theta) << ", " << fmt_g(sc.observer().C0)
     << ", " << fmt_g(sc.observer().C1) << " |\n"
     << "| controller target cbar_c" << with_unit("", "controller.cbar") << ", damping c_d"
     << with_unit("", "controller.damping") << " | " << fmt_g(sc.segment.controller.cbar) << ", "
     << fmt_g(sc.segment.controller.damping) << " |\n"
     << "| k00, k01" << (t ? " (on the arm)" : "") << " | " << fmt_g(t ? t->k00 : d.k00, 10) << ", "
     << fmt_g(t ? t->k01 : d.k01, 10) << " |\n"
     << (t ? "| kappa(L,L), L = sigma(l) | " : "| kappa(l,l) | ") << fmt_g(in.kappa(L, L), 10) << " |\n"
     << "| cond(I - K), gain residual | " << fmt_g(d.condition_number, 4) << ", " << fmt_g(d.residual, 3)
     << " |\n"
     << "| design time (kernels + gains) | " << fmt_g(1e6 * d.wall_time_s, 4) << " us |\n\n"
     << "Observer decay: predicted min_n -Re lambda_n = **" << fmt_g(d.predicted_decay_rate, 5)
     << "**, measured (fit of log ‖q − q̂‖) **" << fmt_g(in.laws[0].simulation.observer_decay_rate, 5) << "**.\n\n"
     << "![gains](gains.png)\n\n![kernels](kernels.png)\n\n";
}

void laws_section(std::ostringstream& md, const ReportInput& in) {
  md << "## The laws compared\n\n"
     << "| law | settling time" << kTimeUnit
     << " | overshoot [% of the initial tip error] | final error ‖q − q^r‖" << kNormUnit << " | max abs tau"
     << kTorqueUnit << " | closed-loop abscissa" << kRateUnit << " | stable |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const auto& L : in.laws) {
    if (!L.ok()) {
      md << "| " << control_law(L.law).label << " | failed: " << L.message << " | | | | | |\n";
      continue;
    }
    const bool stable = L.spectrum.ok() && L.spectrum.spectral_abscissa < 0;
    md << "| " << control_law(L.law).label << " | "
       << (L.simulation.settled ? fmt_g(L.simulation.settling_time, 4) : std::string("not settled")) << " | "
       << fmt_g(L.simulation.overshoot, 3) << " | " << fmt_g(L.simulation.final_error, 3) << " | "
       << fmt_g(L.simulation.max_abs_tau, 4) << " | "
       << (L.spectrum.ok() ? fmt_g(L.spectrum.spectral_abscissa, 4) : "n/a") << " | "
       << (stable ? "yes" : "**no**") << " |\n";
  }
  md << "\n![tip angle](tip_angle.png)\n\n![observer error](observer_error.png)\n\n![torque](torque.png)\n\n"
     << "![eigenvalues](eigenvalues.png)\n\n![backbone](backbone.png)\n\n![arm](arm.gif)\n\n";
}

// One row per segment of the arm (the realistic law), when the arm has more than one.
void arm_section(std::ostringstream& md, const ReportInput& in) {
  if (in.arm.size() < 2) return;
  md << "## The arm, segment by segment\n\n"
     << "The realistic law (" << control_law(in.laws[0].law).label << ") on each segment, from the base; the "
     << "backbone figure joins them.\n\n"
     << "| segment | " << with_unit("l", "plant.l") << " | " << with_unit("a", "plant.a") << " | "
     << with_unit("b", "plant.b") << " | " << with_unit("c", "plant.c") << " | "
     << with_unit("observer cbar", "observer.cbar") << " | "
     << with_unit("controller cbar", "controller.cbar") << " | final error" << kNormUnit << " | max abs tau"
     << kTorqueUnit << " | observer decay (measured / predicted)" << kRateUnit
     << " |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < in.arm.size(); ++i) {
    const SegmentSpec& s = in.arm[i].spec;
    const SimulationResult& r = in.arm[i].sim;
    md << "| " << i + 1 << " | " << fmt_g(s.plant.l) << " | " << fmt_g(s.plant.a) << " | " << fmt_g(s.plant.b)
       << " | " << fmt_g(s.plant.c) << " | " << fmt_g(s.observer.cbar) << " | " << fmt_g(s.controller.cbar)
       << " | " << fmt_g(r.final_error, 3) << " | " << fmt_g(r.max_abs_tau, 4) << " | "
       << fmt_g(r.observer_decay_rate, 4) << " / " << fmt_g(r.predicted_decay_rate, 4) << " |\n";
  }
  md << "\n";
}

void verification_section(std::ostringstream& md, const ReportInput& in) {
  const auto& d = in.design;
  const double rate = d.predicted_decay_rate, measured = in.laws[0].simulation.observer_decay_rate;
  const bool paper_unstable = in.paper_proof.ok() && in.paper_proof.spectral_abscissa > 0;
  md << "## Verification status\n\n| check | result | status |\n|---|---|---|\n"
     << (in.proof_is_target
             ? "| observer error spectrum = target (collocation N = 32, 5 slowest modes, max rel. error) | "
             : "| observer error spectrum with the tip-rate injection (finite differences N = 200; no exact "
               "target, MATH.md §9): abscissa < 0 | ")
     << fmt_g(in.proof_error, 3) << " | " << (in.proof_ok ? "pass" : "**fail**") << " |\n"
     << "| printed observer (4.23)-(4.24): error-system abscissa | "
     << (in.paper_proof.ok() ? fmt_g(in.paper_proof.spectral_abscissa, 5) : "n/a") << " | "
     << (paper_unstable ? "unstable, as erratum E3 says" : "stable here") << " |\n"
     << "| measured observer decay within 5 % of the prediction | " << fmt_g(measured, 5) << " vs "
     << fmt_g(rate, 5) << " | "
     << (in.decay_ok ? "pass" : "**fail** (see README: unresolved grid modes under Crank-Nicolson)") << " |\n"
     << "| gain equations (4.23)-(4.24), discrete residual | " << fmt_g(d.residual, 3) << " | "
     << (d.residual < 1e-12 ? "pass" : "**fail**") << " |\n\n"
     << "The full convergence studies: `hyperarm verify` (tables per solver with observed orders).\n";
}

}  // namespace

std::string report_markdown(const ReportInput& in, const std::string& figures_note) {
  std::ostringstream md;
  md << "# hyperarm run: boundary observer and control of one arm segment\n\n";
  scenario_section(md, in);
  design_section(md, in);
  laws_section(md, in);
  arm_section(md, in);
  robustness_section(md, in);
  export_section(md, in);
  rod_section(md, in);
  verification_section(md, in);
  if (!figures_note.empty()) md << "\n> " << figures_note << "\n";
  for (const auto& w : in.design.warnings) md << "\n> warning: " << w << "\n";
  return md.str();
}

}  // namespace hyperarm::cli
