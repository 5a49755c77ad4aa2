// `hyperarm run`: the main job. Designs the corrected observer and the output-feedback controller
// for the scenario, simulates every control law of control_laws() beside it (each with the observer
// it is compared with), and hands the results to the report module (report.cpp).
#include <algorithm>
#include <chrono>
#include <unistd.h>

#include "command.hpp"
#include "hyperarm/studies.hpp"
#include "commands.hpp"
#include "json.hpp"
#include "output.hpp"
#include "report.hpp"

namespace hyperarm::cli {
namespace {

// The profile is stored at 61 times for the figures and the animation.
SimulationOptions with_shape_times(SimulationOptions so) {
  so.shape_times.clear();
  for (int k = 0; k <= 60; ++k) so.shape_times.push_back(so.t_end * k / 60.0);
  return so;
}

// The realistic law on every segment of the arm. Identical segments (simulation.segments, no
// [[segment]] tables) share the run of the top-level segment.
std::vector<SegmentRun> run_arm(const Scenario& sc, const LawRun& main) {
  const bool identical = first_segment_key(sc).empty();
  std::vector<SegmentRun> arm;
  for (std::size_t i = 0; i < sc.arm.size(); ++i) {
    SegmentRun r{.spec = sc.arm[i], .sim = {}};
    r.spec.controller.type = main.law;
    r.spec.observer_options.variant = main.observer;
    if (identical) {
      r.sim = main.simulation;
    } else {
      const ClosedLoop loop = segment_loop(sc, static_cast<int>(i), r.spec);
      if (!loop.ok()) throw std::runtime_error("segment " + std::to_string(i + 1) + ": " + loop.message());
      r.sim = simulate(loop, with_shape_times(sc.simulation));
      if (!r.sim.ok()) throw std::runtime_error("segment " + std::to_string(i + 1) + ": " + r.sim.message);
    }
    arm.push_back(std::move(r));
  }
  return arm;
}

// The robustness section: the radius of each law, the maps of the design and of the robust design
// of robustness.compare, and the two on the plant a' = 1.1 a.
RobustnessSection run_robustness_section(const Scenario& sc) {
  RobustnessSection R;
  RobustnessOptions o = sc.robustness;
  for (const ControlLaw& law : control_laws()) {
    SegmentSpec s = sc.segment;
    s.controller.type = law.type;
    s.observer_options.variant = law.compared_with;
    R.radii.emplace_back(&law, RobustnessAnalysis(s, o).radius());
  }
  MapOptions map = sc.robustness_input.map;
  map.points = std::min(map.points, 21);
  R.map = RobustnessAnalysis(sc.segment, o).map(map);
  auto perturbed_run = [&](SegmentSpec s) {
    s.true_plant = scaled_plant(s.plant, {R.perturbation, 1, 1, 1});
    const ClosedLoop loop(s);
    return loop.ok() ? simulate(loop, sc.simulation) : SimulationResult{};
  };
  R.perturbed = perturbed_run(sc.segment);
  if (!sc.robustness_input.compare.empty()) {
    const Scenario other = load_scenario(sc.robustness_input.compare, {});
    R.robust_source = std::filesystem::path(sc.robustness_input.compare).filename().string();
    R.robust = other.segment;
    // The robust design is judged as its file states its radius (robustness.space, robustness.N):
    // a design with the tip-rate damper is resolved by the spectral loop long before finite
    // differences reach it (docs/ROBUSTNESS.md).
    R.robust_options = other.robustness;
    R.robust_options.threads = o.threads;
    R.robust_options.processes = o.processes;
    const RobustnessAnalysis A(R.robust, R.robust_options);
    R.robust_radius = A.radius();
    R.robust_map = A.map(map);
    R.robust_perturbed = perturbed_run(R.robust);
  }
  return R;
}

nlohmann::json per_segment_json(const std::vector<SegmentRun>& arm) {
  nlohmann::json seg = nlohmann::json::array();
  for (std::size_t i = 0; i < arm.size(); ++i) {
    const SimulationResult& s = arm[i].sim;
    nlohmann::json one = members_json(s, {"final_error", "max_abs_tau", "settling_time", "settled",
                                          "observer_decay_rate", "predicted_decay_rate"});
    if (!s.settled) one.erase("settling_time");  // none: the record ends before the tip settles
    one["segment"] = i + 1;
    one["l"] = arm[i].spec.plant.l;
    seg.push_back(one);
  }
  return seg;
}

CommandResult summary(const ReportInput& in, const std::filesystem::path& dir, bool figures, double wall) {
  const PlantCoefficients& p = in.sc.plant();
  const double rate = in.design.predicted_decay_rate;
  CommandResult r;
  std::ostringstream t;
  t << "hyperarm run: " << (p.c > 0 ? "unstable" : "stable") << " segment a = " << fmt_g(p.a)
    << ", b = " << fmt_g(p.b) << ", c = " << fmt_g(p.c) << ", l = " << fmt_g(p.l)
    << (in.tapered ? ", tapered (" + to_string(in.sc.segment.taper.law) + ", travel time " +
                         fmt_g(in.tapered->map.L) + ")"
                   : std::string())
    << "\n"
    << "  observer" << (in.tapered ? " (on the arm)" : "")
    << ": k00 = " << fmt_g(in.tapered ? in.tapered->k00 : in.design.k00)
    << ", k01 = " << fmt_g(in.tapered ? in.tapered->k01 : in.design.k01) << ", decay predicted "
    << fmt_g(rate, 4) << ", measured " << fmt_g(in.laws[0].simulation.observer_decay_rate, 4) << "\n";
  nlohmann::json lj = nlohmann::json::object();
  for (const auto& L : in.laws) {
    const std::string abscissa = L.spectrum.ok() ? fmt_g(L.spectrum.spectral_abscissa, 4) : "n/a";
    t << "  " << to_string(L.law) << ": "
      << (L.ok() ? "final error " + fmt_g(L.simulation.final_error, 3) + ", max |tau| " +
                       fmt_g(L.simulation.max_abs_tau, 4) + ", abscissa " + abscissa
                 : "failed: " + L.message)
      << "\n";
    lj[to_string(L.law)] = {
        {"ok", L.ok()},
        {"final_error", L.ok() ? nlohmann::json(L.simulation.final_error) : nlohmann::json(nullptr)},
        {"spectral_abscissa",
         L.spectrum.ok() ? nlohmann::json(L.spectrum.spectral_abscissa) : nlohmann::json(nullptr)}};
  }
  const ExportSection& E = in.exported;
  if (E.ok())
    t << "  exported: " << E.controller.order()
      << " states at T = " << fmt_g(E.controller.options.sample_period) << " s, tip angle "
      << fmt_g(E.run.relative_tip_error(), 3) << " of the step off the continuous design, "
      << (E.latency_ns > 0 ? fmt_g(E.latency_ns, 3) + " ns per step" : "not compiled")
      << ", stable up to T = " << fmt_g(E.periods.largest_stable_period, 3) << " s (on " << E.periods.plant
      << ")\n";
  const SimulationResult& rod = in.rod.run;
  t << "  on the rod (rod.*): "
    << (rod.ok()              ? "held, tip angle " + fmt_g(rod.series.back().ql, 4) + " at t_end"
        : rod.message.empty() ? "not run"
                              : "lost: " + rod.message)
    << "\n";
  r.json["rod"] = members_json(rod, {"status", "message", "final_error", "max_abs_tau"});
  r.json["rod"]["largest_angle"] = rod.rod.largest_angle;
  r.json["rod"]["slack_samples"] = rod.rod.slack_samples;
  r.json["rod"]["saturated_samples"] = rod.rod.saturated_samples;
  t << "  verification: spectral proof " << (in.proof_ok ? "pass" : "FAIL") << ", decay "
    << (in.decay_ok ? "pass" : "FAIL") << "\n"
    << "  wrote " << dir.string() << "/report.md " << (figures ? "with figures" : "(no figures)") << " in "
    << fmt_g(wall, 3) << " s\n";
  r.text = t.str();
  r.json["report"] = (dir / "report.md").string();
  r.json["figures"] = figures;
  r.json["proof_max_relative_error"] = in.proof_error;
  r.json["observer_decay_rate"] = in.laws[0].simulation.observer_decay_rate;
  r.json["predicted_decay_rate"] = rate;
  r.json["wall_time_s"] = wall;
  r.json["laws"] = lj;
  r.json["per_segment"] = per_segment_json(in.arm);
  nlohmann::json rob = nlohmann::json::object();
  for (const auto& [law, x] : in.robustness.radii) rob[to_string(law->type)] = x.radius;
  if (in.robustness.has_robust()) rob["robust_design"] = in.robustness.robust_radius.radius;
  r.json["robust_radius"] = rob;
  r.json["exported"] = E.ok() ? nlohmann::json{{"order", E.controller.order()},
                                               {"sample_period", E.controller.options.sample_period},
                                               {"relative_tip_error", E.run.relative_tip_error()},
                                               {"spectral_radius", E.spectral_radius},
                                               {"largest_stable_period", E.periods.largest_stable_period},
                                               {"stability_plant", E.periods.plant},
                                               {"compiled", E.latency_ns > 0},
                                               {"code_error", E.run.code_error},
                                               {"latency_ns", E.latency_ns}}
                              : nlohmann::json{{"message", E.note}};
  if (!in.proof_ok) r.exit_code = kExitNumericalFailure;
  return r;
}

// A tapered segment's designs in its travel-time coordinate (MATH.md §12), corrected (with the
// controller kernel) and printed; two empty designs for a uniform segment.
std::pair<TaperedDesign, TaperedDesign> tapered_designs(const Scenario& sc, const ObserverDesignOptions& oc,
                                                        const ObserverDesignOptions& op) {
  if (!designed_with_profiles(sc.segment)) return {};
  SegmentSpec corrected = sc.segment, printed = sc.segment;
  corrected.observer_options = oc;
  printed.observer_options = op;
  std::pair<TaperedDesign, TaperedDesign> d{design_tapered(corrected, true), design_tapered(printed, false)};
  if (!d.first.ok()) throw std::runtime_error("tapered design failed: " + d.first.message);
  return d;
}

}  // namespace

CommandResult run_main(const Scenario& sc, const std::string& out_dir) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::filesystem::path dir = output_directory(out_dir.empty() ? "hyperarm-out" : out_dir);
  const int steps = static_cast<int>(control_laws().size()) + 3;
  int step = 0;
  progress_bar(true, step, steps, "observer designs (corrected, printed)");
  ObserverDesignOptions oc = sc.observer_options(), op = oc;
  oc.variant = ObserverVariant::corrected;
  op.variant = ObserverVariant::paper;
  const bool tapered = designed_with_profiles(sc.segment);
  const auto [td, tp] = tapered_designs(sc, oc, op);
  const ObserverDesign design = tapered ? td.observer : design_observer(sc.plant(), sc.observer(), oc);
  if (!design.ok()) throw std::runtime_error("observer design failed: " + design.message);
  const TriangleKernel kappa =
      tapered ? td.kappa : solve_controller_kernel(sc.plant(), sc.segment.controller.cbar);
  if (!kappa.ok())
    throw std::runtime_error("controller kernel failed: " + kappa.solution().summary().message);
  const SpectrumOptions colloc{.discretisation = Discretisation::collocation, .N = 32};
  // With the tip-rate injection the error has no exact target (MATH.md §9): its own spectrum on
  // finite differences is the proof.
  const bool damped = sc.observer().damping > 0;
  const SpectrumOptions proof_options =
      damped ? SpectrumOptions{.discretisation = Discretisation::finite_difference, .N = 200} : colloc;
  const SpectrumResult proof = error_system_spectrum(design, proof_options);
  const ObserverDesign paper_design = tapered ? tp.observer : design_observer(sc.plant(), sc.observer(), op);
  const SpectrumResult paper_proof =
      paper_design.ok() ? error_system_spectrum(paper_design, proof_options) : SpectrumResult{};
  std::vector<LawRun> laws;
  for (const ControlLaw& law : control_laws()) {
    progress_bar(true, ++step, steps, "closed loop: " + to_string(law.type));
    laws.push_back(run_law(sc.segment, law.type, with_shape_times(sc.simulation)));  // studies.hpp
  }
  if (!laws[0].ok())
    throw std::runtime_error(to_string(laws[0].law) + " simulation failed: " + laws[0].message);
  if (sc.arm.size() > 1) progress_bar(true, step, steps, "the arm, segment by segment");
  const std::vector<SegmentRun> arm = run_arm(sc, laws[0]);
  progress_bar(true, step, steps, "robustness");
  const RobustnessSection robustness = run_robustness_section(sc);
  progress_bar(true, step, steps, "the exported controller");
  const ExportSection exported = run_export_section(sc);
  progress_bar(true, step, steps, "the segment as a rod");
  const RodSection rod = run_rod_section(sc, laws[0], with_shape_times(sc.simulation));
  ReportInput in{.sc = sc,
                 .design = design,
                 .paper_design = paper_design,
                 .kappa = kappa,
                 .proof = proof,
                 .paper_proof = paper_proof,
                 .laws = laws,
                 .arm = arm,
                 .robustness = robustness,
                 .exported = exported,
                 .rod = rod,
                 .tapered = tapered ? &td : nullptr,
                 .paper_tapered = tapered && tp.ok() ? &tp : nullptr};
  in.proof_is_target = !damped;
  in.proof_error =
      damped ? proof.spectral_abscissa : max_mode_error(proof.eigenvalues, observer_target(design, 5), 5);
  in.proof_ok = damped ? proof.ok() && proof.spectral_abscissa < 0 : in.proof_error <= 1e-8;
  in.decay_ok = std::abs(laws[0].simulation.observer_decay_rate / design.predicted_decay_rate - 1) <= 0.05;
  progress_bar(true, ++step, steps, "data and figures");
  write_report_data(dir, in);
  write_rod_data(dir, in);
  write_atomic(dir, "figures.gp", figures_script(in));
  const std::string note = draw_figures(dir);
  if (!note.empty() && note.rfind("gnuplot was not found", 0) == 0)
    std::fprintf(stderr, "hyperarm run: %s\n", note.c_str());
  progress_bar(true, ++step, steps, "report");
  write_atomic(dir, "report.md", report_markdown(in, note));
  progress_bar(true, steps, steps, "done");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CommandResult r = summary(in, dir, note.empty(), wall);
  if (!note.empty() && note.rfind("gnuplot was not found", 0) != 0) {  // figures asked for and not drawn
    r.exit_code = kExitNumericalFailure;
    r.text += "  FAILED: " + note + "\n";
  }
  return r;
}

Command run_command() {
  auto out_dir = std::make_shared<std::string>("hyperarm-out");
  Command c;
  c.name = "run";
  c.arm = true;
  c.help = "The main job: design, simulate beside the paper's design, write a report with figures";
  c.options = [out_dir](CLI::App& app, CommonOptions&) {
    app.add_option("--out", *out_dir, "Output directory (default ./hyperarm-out)");
  };
  c.run = [out_dir](const Scenario& sc, const CommonOptions&) { return run_main(sc, *out_dir); };
  c.work = [](const Scenario& sc, int) {
    std::vector<WorkEstimate> w{gains_work(sc)};
    for (WorkEstimate& e : simulation_work(sc, "run", 5)) w.push_back(std::move(e));  // four laws, the rod
    Scenario first = sc;  // the export section: the first segment's controller over at most 10 s
    first.run.segments = 1;
    for (WorkEstimate& e : export_work(first, false, std::min(sc.simulation.t_end, 10.0)))
      w.push_back(std::move(e));
    return w;
  };
  return c;
}

}  // namespace hyperarm::cli
