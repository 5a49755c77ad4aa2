// `hyperarm run`: the main job. Designs the corrected observer and the output-feedback controller
// for the scenario, simulates the closed loop beside the paper's printed design and static law,
// and writes a report with figures (gnuplot) that a researcher reads top to bottom.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "commands.hpp"

namespace hyperarm::cli {

void write_atomic(const std::filesystem::path& dir, const std::string& name, const std::string& text);

namespace {

std::string g(double v, int prec = 6) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
  return b;
}

struct LawRun {
  std::string name, label;
  SegmentSpec spec;
  SimulationResult sim;
  SpectrumResult spectrum;
  bool ok = false;
  std::string message;
};

void progress(bool tty, int done, int total, const std::string& what) {
  if (!tty) return;
  const int width = 30, fill = total ? width * done / total : width;
  std::fprintf(stderr, "\r  [%.*s%*s] %d/%d %-40s", fill, "==============================", width - fill, "", done,
               total, what.c_str());
  if (done == total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

bool have_gnuplot() { return std::system("gnuplot --version >/dev/null 2>&1") == 0; }

}  // namespace

CommandResult run_main(const Scenario& sc, const std::string& out_dir) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool tty = ::isatty(2);
  const std::filesystem::path dir(out_dir.empty() ? "hyperarm-out" : out_dir);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) throw ConfigError("--out: cannot create directory '" + dir.string() + "'");
  const PlantCoefficients& p = sc.plant();
  const int steps_total = 7;
  int step = 0;

  // 1. Designs.
  progress(tty, step, steps_total, "observer design (corrected)");
  ObserverDesignOptions oc = sc.observer_options();
  oc.variant = ObserverVariant::corrected;
  const ObserverDesign design = design_observer(p, sc.observer(), oc);
  if (!design.ok()) throw std::runtime_error("observer design failed: " + design.message);
  const TriangleKernel kappa = solve_controller_kernel(p, sc.segment.controller.cbar);
  if (!kappa.ok()) throw std::runtime_error("controller kernel failed: " + kappa.solution().summary().message);
  const SpectrumResult proof = error_system_spectrum(design, {.discretisation = Discretisation::collocation, .N = 32});
  progress(tty, ++step, steps_total, "observer design (paper, printed (4.23)-(4.24))");
  ObserverDesignOptions op = oc;
  op.variant = ObserverVariant::paper;
  const ObserverDesign paper_design = design_observer(p, sc.observer(), op);
  const SpectrumResult paper_proof =
      paper_design.ok() ? error_system_spectrum(paper_design, {.discretisation = Discretisation::collocation, .N = 32})
                        : SpectrumResult{};

  // 2. The laws, simulated from the same perturbed shape towards the same reference.
  std::vector<LawRun> laws;
  auto add = [&](const std::string& name, const std::string& label, ControllerType type, ObserverVariant var) {
    LawRun L;
    L.name = name;
    L.label = label;
    L.spec = sc.segment;
    L.spec.controller.type = type;
    L.spec.observer_options.variant = var;
    laws.push_back(std::move(L));
  };
  add("output_feedback", "backstepping output feedback (corrected observer)", ControllerType::output_feedback,
      ObserverVariant::corrected);
  add("state_feedback", "backstepping state feedback (ideal, full state)", ControllerType::state_feedback,
      ObserverVariant::corrected);
  add("paper", "paper: static law (4.14) + printed observer", ControllerType::paper, ObserverVariant::paper);
  add("none", "no control", ControllerType::none, ObserverVariant::corrected);
  for (auto& L : laws) {
    progress(tty, ++step, steps_total, "closed loop: " + L.name);
    try {
      const ClosedLoop loop(L.spec);
      if (!loop.ok()) throw std::runtime_error(loop.message());
      // The profile at 61 times (figures, animation) is recorded in the same run.
      SimulationOptions so = sc.simulation;
      so.shape_times.clear();
      for (int k = 0; k <= 60; ++k) so.shape_times.push_back(so.t_end * k / 60.0);
      L.sim = simulate(loop, so);
      SegmentSpec coarse = L.spec;
      coarse.N = std::min(L.spec.N, 64);
      L.spectrum = closed_loop_spectrum(ClosedLoop(coarse));
      L.ok = L.sim.ok();
      L.message = L.sim.message;
    } catch (const std::exception& e) {
      L.ok = false;
      L.message = e.what();
    }
  }
  const LawRun& main = laws[0];
  if (!main.ok) throw std::runtime_error("output-feedback simulation failed: " + main.message);

  // 3. Data files.
  progress(tty, ++step, steps_total, "data and figures");
  {
    std::ostringstream ts;
    ts << "t";
    for (const auto& L : laws) ts << ",tip_" << L.name << ",obs_err_" << L.name << ",tau_" << L.name;
    ts << ",reference\n";
    const ClosedLoop ref_loop(sc.segment);
    const double qref = ref_loop.reference()(sc.segment.N);
    for (std::size_t k = 0; k < main.sim.series.size(); ++k) {
      ts << g(main.sim.series[k].t, 8);
      for (const auto& L : laws) {
        if (L.ok && k < L.sim.series.size()) {
          const auto& x = L.sim.series[k];
          const bool finite = std::abs(x.ql) < 1e6;
          ts << ',' << (finite ? g(x.ql, 8) : "nan") << ',' << g(x.observer_error, 8) << ','
             << (finite ? g(x.tau, 8) : "nan");
        } else {
          ts << ",nan,nan,nan";
        }
      }
      ts << ',' << g(qref, 8) << "\n";
    }
    write_atomic(dir, "timeseries.csv", ts.str());
  }
  {
    // Kernels on their triangles: a regular (s, z) grid, NaN outside the triangle.
    std::ostringstream k0, k1;
    const int n = 60;
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; j <= n; ++j) {
        const double s = p.l * i / n, z = p.l * j / n;
        k0 << g(s) << ' ' << g(z) << ' ' << (design.kernels.k0.contains(s, z) ? g(design.kernels.k0(s, z), 8) : "NaN") << "\n";
        k1 << g(s) << ' ' << g(z) << ' ' << (design.kernels.k1.contains(s, z) ? g(design.kernels.k1(s, z), 8) : "NaN") << "\n";
      }
      k0 << "\n";
      k1 << "\n";
    }
    write_atomic(dir, "kernel_k0.dat", k0.str());
    write_atomic(dir, "kernel_k1.dat", k1.str());
    std::ostringstream gains;
    gains << "s,k10,k11,k10_paper,k11_paper\n";
    for (int i = 0; i <= 200; ++i) {
      const double s = p.l * i / 200;
      gains << g(s) << ',' << g(design.k10(s), 10) << ',' << g(design.k11(s), 10) << ','
            << (paper_design.ok() ? g(paper_design.k10(s), 10) : "nan") << ','
            << (paper_design.ok() ? g(paper_design.k11(s), 10) : "nan") << "\n";
    }
    write_atomic(dir, "gains.csv", gains.str());
    std::ostringstream ev;
    ev << "re,im,set\n";
    for (const auto& z : slowest_modes(laws[0].spectrum.eigenvalues, 40)) ev << g(z.real()) << ',' << g(z.imag()) << ",output_feedback\n";
    if (laws[2].spectrum.ok())
      for (const auto& z : slowest_modes(laws[2].spectrum.eigenvalues, 40)) ev << g(z.real()) << ',' << g(z.imag()) << ",paper\n";
    for (const auto& z : slowest_modes(closed_loop_target(sc.segment, 20), 40)) ev << g(z.real()) << ',' << g(z.imag()) << ",target\n";
    write_atomic(dir, "eigenvalues.csv", ev.str());
    // Backbone of the arm (output feedback) at 60 times for the figure and the animation.
    // The segments are identical copies with their own loops: one run serves them all.
    std::ostringstream bb;
    const auto& shapes = main.sim.shapes;
    for (std::size_t m = 0; m < shapes.size(); ++m) {
      const std::vector<std::vector<double>> prof(sc.segments, shapes[m].second);
      const std::vector<double> len(sc.segments, p.l);
      bb << "# t = " << g(shapes[m].first) << "\n";
      for (const auto& [x, y] : backbone(prof, len)) bb << g(x, 8) << ' ' << g(y, 8) << "\n";
      bb << "\n\n";
    }
    write_atomic(dir, "backbone.dat", bb.str());
  }

  // 4. Figures.
  const double rate = design.predicted_decay_rate;
  const double e0 = main.sim.series.front().observer_error;
  const std::string tau_lim = std::isfinite(sc.segment.tau_max) ? g(sc.segment.tau_max) : "";
  std::ostringstream gp;
  gp << "set datafile separator ','\nset key outside below\nset grid\n"
     << "do for [fmt in 'png svg'] {\n"
     << "  if (fmt eq 'png') { set terminal pngcairo size 900,520 font ',10' } else { set terminal svg size 900,520 font ',10' }\n"
     << "  set output 'tip_angle.'.fmt\n  set title 'Tip angle q(t,l) and reference'\n  set xlabel 't'\n  set ylabel 'q(t,l)'\n"
     << "  set yrange [-1:1.5]\n"
     << "  plot 'timeseries.csv' every ::1 using 1:2 with lines lw 2 title 'output feedback', '' every ::1 using 1:5 with lines title 'state feedback', "
        "'' every ::1 using 1:8 with lines title 'paper (4.14)', '' every ::1 using 1:14 with lines dt 2 lw 2 title 'reference'\n"
     << "  set yrange [*:*]\n"
     << "  set output 'observer_error.'.fmt\n  set title 'Observer error norm and the predicted rate'\n  set logscale y\n  set format y '10^{%L}'\n  set ylabel '||q - q^||'\n"
     << "  plot 'timeseries.csv' every ::1 using 1:3 with lines lw 2 title 'corrected observer', '' every ::1 using 1:9 with lines title 'printed observer (paper)', "
     << g(e0, 8) << "*exp(-" << g(rate, 8) << "*x) with lines dt 2 lw 2 title 'predicted exp(-" << g(rate, 4) << " t)'\n"
     << "  unset logscale y\n  set format y '%g'\n"
     << "  set output 'torque.'.fmt\n  set title 'Boundary torque tau(t)'\n  set ylabel 'tau'\n"
     << (tau_lim.empty() ? "" : "  set arrow 1 from graph 0, first " + tau_lim + " to graph 1, first " + tau_lim + " nohead dt 2\n  set arrow 2 from graph 0, first -" + tau_lim + " to graph 1, first -" + tau_lim + " nohead dt 2\n")
     << "  plot 'timeseries.csv' every ::1 using 1:4 with lines lw 2 title 'output feedback', '' every ::1 using 1:7 with lines title 'state feedback'\n"
     << "  unset arrow\n"
     << "  set output 'gains.'.fmt\n  set title 'Observer gains'\n  set xlabel 's'\n  set ylabel 'gain'\n"
     << "  plot 'gains.csv' every ::1 using 1:2 with lines lw 2 title 'k10 (corrected)', '' every ::1 using 1:3 with lines lw 2 title 'k11 (corrected)', "
        "'' every ::1 using 1:4 with lines dt 2 title 'k10 (printed)', '' every ::1 using 1:5 with lines dt 2 title 'k11 (printed)'\n"
     << "  set output 'eigenvalues.'.fmt\n  set title 'Closed-loop eigenvalues and the target'\n  set xlabel 'Re'\n  set ylabel 'Im'\n"
     << "  plot '< grep output_feedback eigenvalues.csv' using 1:2 with points pt 7 ps 1.2 title 'output feedback', "
        "'< grep paper eigenvalues.csv' using 1:2 with points pt 5 title 'paper (4.14)', "
        "'< grep target eigenvalues.csv' using 1:2 with points pt 6 ps 2 title 'target (observer + controller)'\n"
     << "  set datafile separator whitespace\n"
     << "  set output 'kernels.'.fmt\n  set multiplot layout 1,2 title 'Observer kernels on their triangles'\n"
     << "  set view map\n  set xlabel 'z'\n  set ylabel 's'\n  set size ratio -1\n"
     << "  set title 'k0(s,z), z <= s'\n  splot 'kernel_k0.dat' using 2:1:3 with pm3d notitle\n"
     << "  set title 'k1(s,z), z >= s'\n  splot 'kernel_k1.dat' using 2:1:3 with pm3d notitle\n"
     << "  unset multiplot\n  set size noratio\n  unset view\n"
     << "  set output 'backbone.'.fmt\n  set title 'Arm backbone r(S) (output feedback)'\n  set xlabel 'x'\n  set ylabel 'y'\n  set size ratio -1\n"
     << "  plot for [k in '0 10 20 30 60'] 'backbone.dat' index (k+0) with lines lw 2 title 't = '.sprintf('%.3g', " << g(sc.simulation.t_end) << "*k/60.0)\n"
     << "  set size noratio\n"
     << "  set datafile separator ','\n"
     << "}\n"
     << "set datafile separator whitespace\nset terminal gif animate delay 8 size 480,420\nset output 'arm.gif'\nset size ratio -1\n"
     << "stats 'backbone.dat' using 1:2 nooutput\nset xrange [STATS_min_x-0.1:STATS_max_x+0.1]\nset yrange [STATS_min_y-0.1:STATS_max_y+0.1]\n"
     << "do for [k=0:60] { set title sprintf('t = %.2f', " << g(sc.simulation.t_end) << "*k/60.0); plot 'backbone.dat' index k with lines lw 3 notitle }\n";
  write_atomic(dir, "figures.gp", gp.str());
  std::string figures_note;
  bool figures = false;
  if (have_gnuplot()) {
    const std::string cmd = "cd '" + dir.string() + "' && gnuplot figures.gp > gnuplot.log 2>&1";
    figures = std::system(cmd.c_str()) == 0;
    if (!figures) figures_note = "gnuplot failed; see gnuplot.log. The CSV files are complete.";
  } else {
    figures_note = "gnuplot was not found: no figures were drawn (install it: scripts/install-deps.sh); the CSV "
                   "files and figures.gp are complete.";
    std::fprintf(stderr, "hyperarm run: %s\n", figures_note.c_str());
  }

  // 5. Report.
  progress(tty, ++step, steps_total, "report");
  const auto target5 = slowest_modes(target_spectrum(p.a, p.b, sc.observer().cbar, p.l, 20), 5);
  const auto got5 = slowest_modes(proof.eigenvalues, 5);
  double proof_err = 0;
  for (int k = 0; k < 5; ++k) proof_err = std::max(proof_err, std::abs(got5[k] - target5[k]) / std::abs(target5[k]));
  const bool proof_ok = proof_err <= 1e-8;
  const bool decay_ok = std::abs(main.sim.observer_decay_rate / rate - 1) <= 0.05;
  std::ostringstream md;
  md << "# hyperarm run: boundary observer and control of one arm segment\n\n"
     << "## Scenario\n\n"
     << "Plant q_tt = a q_ss + b q_t + c q on (0, l), q_s(t,0) = 0, q_s(t,l) = d tau, sensors q(t,0), q(t,l).\n\n"
     << "| a | b | c | d | l | open loop |\n|---|---|---|---|---|---|\n"
     << "| " << g(p.a) << " | " << g(p.b) << " | " << g(p.c) << " | " << g(p.d) << " | " << g(p.l) << " | "
     << (p.c > 0 ? "unstable (c > 0)" : "stable") << " |\n\n"
     << "Initial shape q(0,s) = " << g(std::get<double>(sc.resolved.at("initial.offset"))) << " + "
     << g(std::get<double>(sc.resolved.at("initial.bend"))) << " (s/l)^2, observer starts from q^ = "
     << g(std::get<double>(sc.resolved.at("initial.guess"))) << "; reference: tip angle "
     << (sc.segment.reference.active ? g(sc.segment.reference.tip_angle) : std::string("0 (regulation)"))
     << " (the reachable steady state through it). Simulated " << g(sc.simulation.t_end) << " s, dt = "
     << g(sc.simulation.dt) << ", N = " << sc.segment.N << ", " << to_string(sc.simulation.scheme) << ".\n\n"
     << "## Design\n\n"
     << "| parameter | value |\n|---|---|\n"
     << "| observer target cbar, theta, C0, C1 | " << g(sc.observer().cbar) << ", " << g(sc.observer().theta) << ", "
     << g(sc.observer().C0) << ", " << g(sc.observer().C1) << " |\n"
     << "| controller target cbar_c, damping c_d | " << g(sc.segment.controller.cbar) << ", " << g(sc.segment.controller.damping) << " |\n"
     << "| k00, k01 | " << g(design.k00, 10) << ", " << g(design.k01, 10) << " |\n"
     << "| kappa(l,l) | " << g(kappa(p.l, p.l), 10) << " |\n"
     << "| cond(I - K), gain residual | " << g(design.condition_number, 4) << ", " << g(design.residual, 3) << " |\n"
     << "| design time (kernels + gains) | " << g(1e6 * design.wall_time_s, 4) << " us |\n\n"
     << "Observer decay: predicted min_n -Re lambda_n = **" << g(rate, 5) << "**, measured (fit of log ‖q − q̂‖) **"
     << g(main.sim.observer_decay_rate, 5) << "**.\n\n"
     << "![gains](gains.png)\n\n![kernels](kernels.png)\n\n"
     << "## The laws compared\n\n"
     << "| law | settling time | overshoot | final error ‖q − q^r‖ | max abs tau | closed-loop abscissa | stable |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const auto& L : laws) {
    if (!L.ok) {
      md << "| " << L.label << " | failed: " << L.message << " | | | | | |\n";
      continue;
    }
    const bool stable = L.spectrum.ok() && L.spectrum.spectral_abscissa < 0;
    md << "| " << L.label << " | " << g(L.sim.settling_time, 4) << " | " << g(L.sim.overshoot, 3) << " | "
       << g(L.sim.final_error, 3) << " | " << g(L.sim.max_abs_tau, 4) << " | "
       << (L.spectrum.ok() ? g(L.spectrum.spectral_abscissa, 4) : "n/a") << " | " << (stable ? "yes" : "**no**") << " |\n";
  }
  md << "\n![tip angle](tip_angle.png)\n\n![observer error](observer_error.png)\n\n![torque](torque.png)\n\n"
     << "![eigenvalues](eigenvalues.png)\n\n![backbone](backbone.png)\n\n![arm](arm.gif)\n\n"
     << "## Verification status\n\n"
     << "| check | result | status |\n|---|---|---|\n"
     << "| observer error spectrum = target (collocation N = 32, 5 slowest modes, max rel. error) | " << g(proof_err, 3)
     << " | " << (proof_ok ? "pass" : "**fail**") << " |\n"
     << "| printed observer (4.23)-(4.24): error-system abscissa | "
     << (paper_proof.ok() ? g(paper_proof.spectral_abscissa, 5) : "n/a") << " | "
     << (paper_proof.ok() && paper_proof.spectral_abscissa > 0 ? "unstable, as erratum E3 says" : "stable here") << " |\n"
     << "| measured observer decay within 5 % of the prediction | " << g(main.sim.observer_decay_rate, 5) << " vs "
     << g(rate, 5) << " | " << (decay_ok ? "pass" : "**fail** (see README: unresolved grid modes under Crank-Nicolson)") << " |\n"
     << "| gain equations (4.23)-(4.24), discrete residual | " << g(design.residual, 3) << " | "
     << (design.residual < 1e-12 ? "pass" : "**fail**") << " |\n\n"
     << "The full convergence studies: `hyperarm verify` (tables per solver with observed orders).\n";
  if (!figures_note.empty()) md << "\n> " << figures_note << "\n";
  for (const auto& w : design.warnings) md << "\n> warning: " << w << "\n";
  write_atomic(dir, "report.md", md.str());
  progress(tty, steps_total, steps_total, "done");

  CommandResult r;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::ostringstream t;
  t << "hyperarm run: " << (p.c > 0 ? "unstable" : "stable") << " segment a = " << g(p.a) << ", b = " << g(p.b)
    << ", c = " << g(p.c) << ", l = " << g(p.l) << "\n"
    << "  observer: k00 = " << g(design.k00) << ", k01 = " << g(design.k01) << ", decay predicted " << g(rate, 4)
    << ", measured " << g(main.sim.observer_decay_rate, 4) << "\n";
  for (const auto& L : laws)
    t << "  " << L.name << ": "
      << (L.ok ? "final error " + g(L.sim.final_error, 3) + ", max |tau| " + g(L.sim.max_abs_tau, 4) + ", abscissa " +
                     (L.spectrum.ok() ? g(L.spectrum.spectral_abscissa, 4) : "n/a")
               : "failed: " + L.message)
      << "\n";
  t << "  verification: spectral proof " << (proof_ok ? "pass" : "FAIL") << ", decay " << (decay_ok ? "pass" : "FAIL") << "\n"
    << "  wrote " << dir.string() << "/report.md " << (figures ? "with figures" : "(no figures)") << " in " << g(wall, 3)
    << " s\n";
  r.text = t.str();
  r.json["report"] = (dir / "report.md").string();
  r.json["figures"] = figures;
  r.json["proof_max_relative_error"] = proof_err;
  r.json["observer_decay_rate"] = main.sim.observer_decay_rate;
  r.json["predicted_decay_rate"] = rate;
  r.json["wall_time_s"] = wall;
  nlohmann::json lj = nlohmann::json::object();
  for (const auto& L : laws)
    lj[L.name] = {{"ok", L.ok},
                  {"final_error", L.ok ? nlohmann::json(L.sim.final_error) : nlohmann::json(nullptr)},
                  {"spectral_abscissa", L.spectrum.ok() ? nlohmann::json(L.spectrum.spectral_abscissa) : nlohmann::json(nullptr)}};
  r.json["laws"] = lj;
  if (!proof_ok) r.exit_code = kExitNumericalFailure;
  return r;
}

}  // namespace hyperarm::cli
