#include <cmath>
#include <cstdio>

#include "command.hpp"
#include "hyperarm/coupled.hpp"
#include "commands.hpp"
#include "json.hpp"
#include "output.hpp"

namespace hyperarm::cli {
namespace {

// The status, the m slowest eigenvalues beside their target, the abscissa; false on failure.
bool spectrum_output(CommandResult& r, const SpectrumResult& s,
                     const std::vector<std::complex<double>>& all_target, int modes,
                     const std::string& target_label, const std::string& scheme) {
  r.json.update(members_json(s, {"N", "status"}));
  r.json["discretisation"] = scheme;
  r.json["error_estimate"] = s.error_estimate >= 0 ? nlohmann::json(s.error_estimate) : nlohmann::json(nullptr);
  if (!s.ok()) {
    r.json["message"] = s.message;
    r.text += "  FAILED (" + to_string(s.status) + "): " + s.message + "\n";
    r.exit_code = kExitNumericalFailure;
    return false;
  }
  const auto ev = slowest_modes(s.eigenvalues, modes);
  const auto target = slowest_modes(all_target, modes);
  r.json["eigenvalues"] = json_of(ev);
  r.json["target"] = json_of(target);
  r.json.update(members_json(s, {"spectral_abscissa", "wall_time_s"}));
  char buf[200];
  std::snprintf(buf, sizeof buf, "  %s, N = %d, spectral abscissa %.6g, estimated error %.2g (against N = %d)\n",
                scheme.c_str(), s.N, s.spectral_abscissa, s.error_estimate, s.N / 2);
  if (s.error_estimate < 0)
    std::snprintf(buf, sizeof buf, "  %s, N = %d, spectral abscissa %.6g\n", scheme.c_str(), s.N,
                  s.spectral_abscissa);
  r.text += buf;
  r.text += "      eigenvalue                        " + target_label + "\n";
  for (std::size_t k = 0; k < ev.size(); ++k) {
    std::snprintf(buf, sizeof buf, "  %12.6f %+12.6fi     %12.6f %+12.6fi\n", ev[k].real(), ev[k].imag(),
                  k < target.size() ? target[k].real() : NAN, k < target.size() ? target[k].imag() : NAN);
    r.text += buf;
  }
  return true;
}
}  // namespace

CommandResult run_gains(const Scenario& sc, int samples) {
  if (samples < 2 || samples > 100000)
    throw ConfigError("--samples must be in [2, 100000], got " + std::to_string(samples));
  CommandResult r;
  const bool tapered = designed_with_profiles(sc.segment);
  const TaperedDesign td = tapered ? design_tapered(sc.segment, false) : TaperedDesign{};
  const ObserverDesign d = tapered ? td.observer : design_observer(sc.plant(), sc.observer(), sc.observer_options());
  r.json["scenario"] = to_json(sc.resolved);
  if (tapered) r.json["tapered"] = tapered_json(td, sc.segment.taper);
  r.json.update(members_json(d, {"variant", "warnings", "predicted_decay_rate"}));
  // a tapered design's outcome carries its observer's, and its time the map's too
  r.json.update(tapered ? members_json(td, {"status", "wall_time_s"}) : members_json(d, {"status", "wall_time_s"}));
  r.json.update(fields_json(sc.observer_options().fredholm, {"nodes", "rule"}));
  r.json["condition_number"] =
      d.condition_number >= 0 ? nlohmann::json(d.condition_number) : nlohmann::json(nullptr);
  r.text = "hyperarm gains: observer design, variant " + to_string(d.variant) + "\n";
  if (tapered)
    r.text += std::string("  ") +
              (sc.segment.taper.is_uniform() ? "linearised about the set point's equilibrium (reaction c cos q_r(s))"
                                             : "tapered segment") +
              ": designed in the travel-time coordinate (sigma(l) = " + fmt_g(td.map.L) +
              "), the gains below on the arm, in s\n";
  for (const auto& w : d.warnings) r.text += "  warning: " + w + "\n";
  const Status status = tapered ? td.status : d.status;  // a tapered design's carries its observer's
  if (status != Status::success) {
    const std::string& message = tapered ? td.message : d.message;
    r.json["message"] = message;
    for (const char* k : {"k00", "k01", "residual", "equation_residual"}) r.json[k] = nullptr;
    r.json["s"] = r.json["k10"] = r.json["k11"] = nlohmann::json::array();
    r.text += "  FAILED (" + to_string(status) + "): " + message + "\n";
    r.exit_code = kExitNumericalFailure;
    return r;
  }
  const double k00 = tapered ? td.k00 : d.k00, k01 = tapered ? td.k01 : d.k01;
  r.json["k00"] = k00;
  r.json["k01"] = k01;
  r.json.update(members_json(d, {"residual", "equation_residual"}));
  std::vector<double> s(samples), g10(samples), g11(samples);
  for (int i = 0; i < samples; ++i) {
    s[i] = sc.plant().l * i / (samples - 1);
    if (i == samples - 1) s[i] = sc.plant().l;
    g10[i] = tapered ? td.k10(s[i]) : d.k10(s[i]);
    g11[i] = tapered ? td.k11(s[i]) : d.k11(s[i]);
  }
  r.json["s"] = s;
  r.json["k10"] = g10;
  r.json["k11"] = g11;
  char buf[200];
  std::snprintf(
      buf, sizeof buf,
      "  k00 = %.15g   k01 = %.15g\n  cond(I - K) = %.3e   residual = %.2e   nodes = %d   time = %.1f us\n",
      k00, k01, d.condition_number, d.residual, sc.observer_options().fredholm.nodes,
      1e6 * (tapered ? td.wall_time_s : d.wall_time_s));
  r.text += buf;
  r.text += "         s              k10(s)              k11(s)\n";
  for (int i = 0; i < samples; ++i) {
    std::snprintf(buf, sizeof buf, "  %8.4f  %18.12g  %18.12g\n", s[i], g10[i], g11[i]);
    r.text += buf;
  }
  return r;
}

// One design's lines and JSON in `spectrum --system arm`.
nlohmann::json arm_design_json(const CoupledLoopSpectrum& s, int modes, std::string& text) {
  nlohmann::json j =
      members_json(s, {"design", "abscissa", "design_abscissa", "design_decay", "wall_time_s"});
  if (s.design == ArmDesign::coupled) j["cascade_residual"] = s.cascade_residual;
  j["status"] = to_string(s.status);
  nlohmann::json slowest = nlohmann::json::array();
  for (Eigen::Index k = 0; k < std::min<Eigen::Index>(modes, s.eigenvalues.size()); ++k)
    slowest.push_back({s.eigenvalues(k).real(), s.eigenvalues(k).imag()});
  j["slowest"] = slowest;
  text += "  " + std::string(to_string(s.design)) + " design";
  if (!s.message.empty()) j["message"] = s.message;
  if (s.eigenvalues.size() == 0) return text += ": FAILED: " + s.message + "\n", j;
  std::string designs;
  for (double a : s.design_abscissa) designs += (designs.empty() ? "" : ", ") + fmt_g(a, 4);
  text += (s.design == ArmDesign::coupled ? " (the joints' moments cancelled, MATH.md §16)"
                                          : " (each segment's own, the joints left out)");
  text += "\n    each design alone: abscissa " + designs + "\n    on the arm: abscissa " +
          fmt_g(s.abscissa, 4) +
          (s.abscissa < 0.0
               ? " (stable, " + fmt_g(100.0 * -s.abscissa / s.design_decay, 3) + " % of the designs' decay)"
               : " (UNSTABLE)") +
          (s.ok() ? "" : "\n    FAILED: " + s.message) + "\n    slowest eigenvalues:\n";
  for (const auto& z : slowest)
    text += "      " + fmt_g(z[0].get<double>(), 6) + (z[1].get<double>() < 0 ? " - " : " + ") +
            fmt_g(std::abs(z[1].get<double>()), 6) + "i\n";
  return j;
}

// `--system arm`: the segments' independent designs and the coupled design closed around the
// coupled plant (MATH.md §16), side by side.
CommandResult run_arm_spectrum(const Scenario& sc, int modes) {
  CommandResult r;
  r.json["scenario"] = to_json(sc.resolved);
  r.json["system"] = "arm";
  r.json["base"] = to_string(sc.run.base);
  r.text = "hyperarm spectrum --system arm: " + std::to_string(sc.run.segments) + " segment(s) in series (" +
           to_string(sc.run.base) + " base), on " + to_string(sc.arm[0].space) +
           " N = " + std::to_string(sc.arm[0].N) + "\n";
  bool ok = true;
  for (ArmDesign d : {ArmDesign::independent, ArmDesign::coupled}) {
    const CoupledLoopSpectrum s = coupled_loop_spectrum(sc.arm, sc.run.base, d);
    r.json[to_string(d)] = arm_design_json(s, modes, r.text);
    // The independent designs' instability on the arm is their measurement; the coupled design's
    // miss is a failure.
    if (!s.ok() && (d == ArmDesign::coupled || s.eigenvalues.size() == 0)) ok = false;
  }
  r.json["status"] = ok ? "success" : "failed";
  if (!ok) r.exit_code = kExitNumericalFailure;
  return r;
}

CommandResult run_spectrum(const Scenario& sc, const std::string& system, int modes) {
  if (system != "error" && system != "closed_loop" && system != "arm")
    throw ConfigError("--system must be 'error' (observer error system), 'closed_loop' or 'arm', got '" +
                      system + "'");
  if (modes < 1 || modes > 10000)
    throw ConfigError("--modes must be in [1, 10000], got " + std::to_string(modes));
  if (system == "arm") return run_arm_spectrum(sc, modes);
  if (const std::string key = first_segment_key(sc); sc.run.segments > 1 || !key.empty())
    throw ConfigError(
        "spectrum --system " + system + " designs the top-level segment alone, and the scenario describes " +
        (sc.run.segments > 1 ? std::to_string(sc.run.segments) + " segments" : "segment keys (" + key + ")") +
        ": --system arm takes the arm");
  CommandResult r;
  SpectrumOptions options = sc.spectrum_options;
  options.check.modes = modes;
  const SpectrumCheck check = options.check;
  if (system == "closed_loop") {
    // Plant + observer + law on the simulation grid (simulation.N, simulation.space).
    const ClosedLoop loop(sc.segment);
    r.json["scenario"] = to_json(sc.resolved);
    r.json["system"] = system;
    r.json["controller"] = to_string(sc.segment.controller.type);
    r.text =
        "hyperarm spectrum --system closed_loop: controller " + to_string(sc.segment.controller.type) + "\n";
    if (!loop.ok()) {
      r.json["status"] = "failed";
      r.json["message"] = loop.message();
      r.exit_code = kExitNumericalFailure;
      return r;
    }
    spectrum_output(r, closed_loop_spectrum(loop, check), closed_loop_target(sc.segment, modes + 2), modes,
                    "target (observer and controller targets)", to_string(sc.segment.space));
    return r;
  }
  const bool tapered = designed_with_profiles(sc.segment);
  const TaperedDesign td = tapered ? design_tapered(sc.segment, false) : TaperedDesign{};
  const ObserverDesign d = tapered ? td.observer : design_observer(sc.plant(), sc.observer(), sc.observer_options());
  r.json["scenario"] = to_json(sc.resolved);
  r.json["system"] = system;
  r.json["variant"] = to_string(d.variant);
  r.json["warnings"] = d.warnings;
  r.text = "hyperarm spectrum --system error: variant " + to_string(d.variant) + "\n";
  if (tapered) {
    r.json["tapered"] = tapered_json(td, sc.segment.taper);
    r.text += "  tapered segment: the error system of the transformed problem, in sigma in [0, " +
              fmt_g(td.map.L) + "] (MATH.md §12)\n";
  }
  if (!d.ok() || (tapered && !td.ok())) {
    r.json["status"] = to_string(tapered ? td.status : d.status);
    r.json["message"] = tapered ? td.message : d.message;
    r.text += "  FAILED: " + (tapered ? td.message : d.message) + "\n";
    r.exit_code = kExitNumericalFailure;
    return r;
  }
  const SpectrumResult s = error_system_spectrum(d, options);
  if (!spectrum_output(r, s, observer_target(d, modes), modes, "target", to_string(s.discretisation)))
    return r;
  r.json["predicted_decay_rate"] = d.predicted_decay_rate;
  r.json["wall_time_s"] = s.wall_time_s + d.wall_time_s;
  return r;
}

Command gains_command() {
  auto samples = std::make_shared<int>(11);
  Command c;
  c.name = "gains";
  c.help = "Design the observer: k00, k01 and the gains k10(s), k11(s)";
  c.options = [samples](CLI::App& app, CommonOptions&) {
    app.add_option("--samples", *samples, "Uniform sample points on [0, l], endpoints included (default 11)");
  };
  c.run = [samples](const Scenario& sc, const CommonOptions&) { return run_gains(sc, *samples); };
  c.work = [](const Scenario& sc, int) { return std::vector<WorkEstimate>{gains_work(sc)}; };
  return c;
}

Command spectrum_command() {
  struct Own {
    std::string system = "error";
    int modes = 10;
  };
  auto own = std::make_shared<Own>();
  Command c;
  c.name = "spectrum";
  c.arm = true;  // --system arm reads it; error and closed_loop refuse an arm themselves
  c.help = "Eigenvalues of the semi-discrete observer error system vs the target";
  c.options = [own](CLI::App& app, CommonOptions&) {
    app.add_option(
        "--system", own->system,
        "error (observer error system) | closed_loop (plant + observer + law) | arm (the segments in "
        "series, each with its own design)");
    app.add_option("--modes", own->modes, "Number of slowest eigenvalues to print (default 10)");
  };
  c.run = [own](const Scenario& sc, const CommonOptions&) { return run_spectrum(sc, own->system, own->modes); };
  c.work = [own](const Scenario& sc, int) { return std::vector<WorkEstimate>{spectrum_work(sc, own->system)}; };
  return c;
}

}  // namespace hyperarm::cli
