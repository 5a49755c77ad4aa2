#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "commands.hpp"
#include "output.hpp"

namespace hyperarm::cli {

namespace {
std::string num(double v) { return fmt_g(v, 12); }
nlohmann::json params_json(const std::vector<Parameter>& ps, const std::vector<double>& x) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < ps.size(); ++i) j[ps[i].name] = x[i];
  return j;
}
nlohmann::json eval_json(const std::vector<Parameter>& ps, const Evaluation& e) {
  nlohmann::json j;
  j["objective"] = std::isfinite(e.objective) ? nlohmann::json(e.objective) : nlohmann::json(nullptr);
  j["params"] = params_json(ps, e.x);
  j["feasible"] = e.feasible;
  j["reason"] = e.reason;
  nlohmann::json t = nlohmann::json::object();
  for (const auto& [k, v] : e.terms) t[k] = v;
  j["terms"] = t;
  return j;
}

// history.csv: one row per evaluation, the parameters, the objective, the constraints g_i.
std::string history_csv(const std::vector<Parameter>& ps, const std::vector<Evaluation>& h) {
  std::ostringstream csv;
  csv << "evaluation";
  for (const auto& p : ps) csv << ',' << p.name;
  csv << ",objective,g_tau,g_condition,g_abscissa,feasible,time_s,reason\n";
  for (std::size_t i = 0; i < h.size(); ++i) {
    csv << i + 1;
    for (double v : h[i].x) csv << ',' << num(v);
    csv << ',' << (std::isfinite(h[i].objective) ? num(h[i].objective) : "nan");
    for (std::size_t k = 0; k < 3; ++k)
      csv << ',' << (k < h[i].constraints.size() ? num(h[i].constraints[k]) : "nan");
    std::string reason = h[i].reason;
    for (char& c : reason)
      if (c == ',' || c == '\n') c = ';';
    csv << ',' << (h[i].feasible ? 1 : 0) << ',' << num(h[i].time_s) << ',' << reason << "\n";
  }
  return csv.str();
}

nlohmann::json summary_json(const Scenario& sc, const TuningResult& r) {
  const auto& ps = sc.tuning.parameters;
  const auto& h = r.optimization.history;
  nlohmann::json j;
  j["algorithm"] = sc.optimizer.algorithm;
  j["evaluations"] = h.size();
  j["status"] = to_string(r.optimization.status);
  j["message"] = r.optimization.message;
  j["start"] = eval_json(ps, r.start);
  j["best"] = eval_json(ps, r.best);
  j["improvement"] =
      (std::isfinite(r.start.objective) && std::isfinite(r.best.objective) && r.start.objective != 0)
          ? nlohmann::json((r.start.objective - r.best.objective) / std::abs(r.start.objective))
          : nlohmann::json(nullptr);
  j["robust"] = to_string(sc.tuning.robust);
  j["objective"] = to_string(sc.tuning.objective);
  j["wall_time_s"] = r.optimization.wall_time_s;
  j["mean_evaluation_time_s"] = h.empty() ? 0.0 : r.optimization.wall_time_s / h.size();
  return j;
}

std::string summary_text(const Scenario& sc, const TuningResult& r, const nlohmann::json& j,
                         const std::string& out_dir) {
  const auto& ps = sc.tuning.parameters;
  std::ostringstream t;
  t << "hyperarm tune: " << sc.optimizer.algorithm << ", " << r.optimization.history.size()
    << " evaluations, status " << to_string(r.optimization.status) << ", " << num(r.optimization.wall_time_s)
    << " s\n";
  t << "  start objective " << num(r.start.objective) << "  ->  best " << num(r.best.objective);
  if (j["improvement"].is_number()) t << "  (" << num(100.0 * j["improvement"].get<double>()) << " % better)";
  t << "\n";
  auto term = [](const Evaluation& e, const std::string& name) {
    for (const auto& [k, v] : e.terms)
      if (k == name) return v;
    return std::nan("");
  };
  if (sc.tuning.objective == TuningObjective::radius)
    t << "  robust radius " << num(term(r.start, "radius")) << " -> " << num(term(r.best, "radius"))
      << " (robustness.N = " << sc.robustness.N << "; check: hyperarm robustness best.toml)\n";
  for (std::size_t i = 0; i < ps.size(); ++i)
    t << "  " << ps[i].name << ": " << num(r.start.x[i]) << " -> " << num(r.best_x[i]) << "\n";
  t << "  wrote " << out_dir << "/{history.csv,best.toml,summary.json}\n";
  return t.str();
}

void check_tunable(const Scenario& sc) {
  if (sc.tuning.parameters.empty()) {
    std::string names;
    for (const auto& n : tunable_parameters()) names += (names.empty() ? "" : ", ") + n;
    throw ConfigError(
        "tuning: no free parameter; give at least one tuning.bounds.<name> = [lower, upper] (names: " +
        names + ")");
  }
  sc.optimizer.validate();
  sc.tuning.validate();
}

}  // namespace

CommandResult run_tune(const Scenario& sc, const std::string& out_dir, bool quiet) {
  if (out_dir.empty()) throw ConfigError("--out DIR is required");
  check_tunable(sc);
  const bool tty = !quiet && ::isatty(2);
  Progress progress;
  if (tty) {
    progress = [&](int k, double best, double elapsed) {
      std::fprintf(stderr, "\r  tuning: %d/%d evaluations, best %.6g, %.1f s   ", k,
                   sc.optimizer.max_evaluations, best, elapsed);
      std::fflush(stderr);
    };
  }
  const TuningResult r = tune(sc.tuning, sc.optimizer, progress);
  if (tty) std::fprintf(stderr, "\n");
  const auto& ps = sc.tuning.parameters;
  // best.toml: the resolved config with the tuned values; `hyperarm simulate best.toml` reproduces it.
  auto values = sc.resolved;
  for (std::size_t i = 0; i < ps.size(); ++i) values[ps[i].name] = r.best_x[i];
  const std::string best_toml = "# hyperarm: tuned design (" + sc.optimizer.algorithm + ", " +
                                std::to_string(r.optimization.history.size()) + " evaluations)\n" +
                                to_toml(values);
  const nlohmann::json j = summary_json(sc, r);
  const std::filesystem::path dir = output_directory(out_dir);
  write_atomic(dir, "history.csv", history_csv(ps, r.optimization.history));
  write_atomic(dir, "best.toml", best_toml);
  write_atomic(dir, "summary.json", j.dump(2) + "\n");
  CommandResult out;
  out.json = j;
  out.text = summary_text(sc, r, j, out_dir);
  if (!is_success(r.optimization.status) || !r.best.feasible) {
    out.exit_code = kExitNumericalFailure;
    out.text += "  no feasible improvement: " + r.optimization.message + "\n";
  }
  return out;
}

}  // namespace hyperarm::cli
