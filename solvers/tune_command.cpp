#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <unistd.h>

#include "campaign.hpp"
#include "cluster.hpp"
#include "command.hpp"
#include "commands.hpp"
#include "hyperarm/parallel.hpp"
#include "json.hpp"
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
  nlohmann::json j = members_json(e, {"feasible", "reason"});
  j["objective"] = std::isfinite(e.objective) ? nlohmann::json(e.objective) : nlohmann::json(nullptr);
  j["params"] = params_json(ps, e.x);
  nlohmann::json t = nlohmann::json::object();  // {term: value}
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

// history.gp: the objective of every evaluation (feasible, infeasible) and the best feasible so far.
std::string history_script() {
  return "set terminal pngcairo size 800,480 font ',10'\nset output 'history.png'\n"
         "set datafile separator ','\nset datafile columnheaders\nset grid\n"
         "set title 'Tuning: the objective of each evaluation' noenhanced\n"
         "set xlabel 'evaluation'\nset ylabel 'objective'\nset key top right\nbest = 1e300\n"
         "plot 'history.csv' using \"evaluation\":((column(\"feasible\") == 1 && column(\"objective\") < "
         "best) ? "
         "(best = column(\"objective\")) : (best < 1e300 ? best : NaN)) with steps lw 2 title 'best feasible "
         "so far', "
         "'' using \"evaluation\":(column(\"feasible\") == 1 ? column(\"objective\") : NaN) with points pt 7 "
         "ps 0.7 title 'feasible', "
         "'' using \"evaluation\":(column(\"feasible\") == 1 ? NaN : column(\"objective\")) with points pt 6 "
         "lc rgb 'red' title 'infeasible'\n";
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
  if (sc.tuning.objective == TuningObjective::cost) {  // how each evaluation's runs were integrated
    SegmentSpec best = r.best_spec;
    best.N = sc.tuning.N;
    if (sc.tuning.robust != RobustMode::nominal && !sc.tuning.perturbations.empty()) {
      PlantCoefficients p = best.plant;  // a robust cost's runs are on the perturbed plants
      const auto& f = sc.tuning.perturbations.front();
      p.a *= f[0], p.b *= f[1], p.c *= f[2];
      best.true_plant = p;
    }
    const ClosedLoop loop(best);
    const SchemeChoice c = loop.ok() ? choose_cost_scheme(loop, sc.tuning.simulation.scheme)
                                     : SchemeChoice{sc.tuning.simulation.scheme, ""};
    j["simulation_scheme"] = to_string(c.scheme);
    j["simulation_scheme_reason"] = c.reason;
  }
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
  if (j.contains("simulation_scheme")) {
    const bool modal = j["simulation_scheme"] == to_string(TimeScheme::modal);
    t << "  costs: " << j["simulation_scheme"].get<std::string>() << " ("
      << j["simulation_scheme_reason"].get<std::string>() << "), "
      << (modal ? "N_o = " + std::to_string(sc.tuning.modal.observer_modes) +
                      ", N_c = " + std::to_string(sc.tuning.modal.controller_modes)
                : "N = " + std::to_string(sc.tuning.N))
      << "\n";
  }
  t << "  wrote " << out_dir << "/{history.csv,best.toml,summary.json}\n";
  return t.str();
}

void check_tunable(const Scenario& sc) {
  if (sc.tuning.parameters.empty()) {
    std::string names;
    for (const auto& n : tunable_parameters()) names += (names.empty() ? "" : ", ") + n;
    throw ConfigError(
        "tuning: no free parameter; give at least one tuning.bounds.<name> = [lower, upper] (names: " +
        names + "); examples/tune.toml is a complete example: hyperarm tune examples/tune.toml --out DIR");
  }
  sc.optimizer.validate();
  sc.tuning.validate();
}

// ---- multistart (tuning.starts > 1): one row per start in DIR/starts.csv, over threads and ranks,
// resumable; each start's history in DIR/starts/history_<k>.csv.

std::string starts_header(const std::vector<Parameter>& ps) {
  std::string h = "start";
  for (const auto& p : ps) h += ",start." + p.name;
  for (const auto& p : ps) h += ",best." + p.name;
  return h + ",objective,feasible,status,evaluations,reason\n";
}

std::string start_row(const Scenario& sc, const std::filesystem::path& dir, std::size_t k) {
  const TuningSpec inner = sc.tuning.on_this_process(1);  // the starts are the parallel part
  const TuningResult r = tune_from(inner, sc.optimizer, static_cast<int>(k));
  write_atomic(dir / "starts", "history_" + std::to_string(k) + ".csv",
               history_csv(sc.tuning.parameters, r.optimization.history));
  std::ostringstream row;
  row << k;
  for (double v : r.start.x) row << ',' << fmt_exact(v);
  for (double v : r.best_x) row << ',' << fmt_exact(v);
  std::string reason = r.best.reason;
  for (char& c : reason)
    if (c == ',' || c == '\n') c = ';';
  row << ',' << fmt_exact(r.best.objective) << ',' << (r.best.feasible ? 1 : 0) << ','
      << to_string(r.optimization.status) << ',' << r.optimization.history.size() << ',' << reason << '\n';
  return row.str();
}

struct StartRow {
  std::vector<double> start, best;
  double objective = NAN;
  bool feasible = false;
  std::string status;
  long long evaluations = 0;
};

std::vector<StartRow> read_starts(const std::filesystem::path& file, std::size_t n_params) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<StartRow> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = split_fields(line);
    StartRow r;
    for (std::size_t i = 0; i < n_params; ++i) {
      r.start.push_back(std::strtod(f[1 + i].c_str(), nullptr));
      r.best.push_back(std::strtod(f[1 + n_params + i].c_str(), nullptr));
    }
    const std::size_t o = 1 + 2 * n_params;
    r.objective = std::strtod(f[o].c_str(), nullptr);
    r.feasible = f[o + 1] == "1";
    r.status = f[o + 2];
    r.evaluations = std::stoll(f[o + 3]);
    rows.push_back(std::move(r));
  }
  return rows;
}

// The best start of the rows (best_start), and the evaluations of them all.
int best_of(const std::vector<StartRow>& rows, long long& evaluations) {
  std::vector<double> f;
  std::vector<bool> ok;
  evaluations = 0;
  for (const auto& r : rows) {
    f.push_back(r.objective);
    ok.push_back(r.feasible);
    evaluations += r.evaluations;
  }
  return best_start(f, ok);
}

CommandResult run_multistart(const Scenario& sc, const std::string& out_dir, bool quiet, bool resume) {
  const auto& ps = sc.tuning.parameters;
  const std::filesystem::path dir = output_directory(out_dir);
  std::filesystem::create_directories(dir / "starts");
  nlohmann::json man = {{"starts", sc.tuning_input.starts}, {"config", to_json(sc.resolved)}};
  const std::string head = starts_header(ps);
  const std::size_t first = start_campaign(
      dir, {"tune.json", man, "starts.csv", head, 2 * ps.size() + 6, resume, {"summary.json", "best.toml"}});
  install_interrupt_handlers();
  const CampaignOutcome c =
      run_campaign(static_cast<std::size_t>(sc.tuning_input.starts), first,
                   [sc, dir](std::size_t k) { return start_row(sc, dir, k); },  // copies: see run_campaign
                   dir / "starts.csv", {.threads = sc.tuning.threads, .progress = !quiet, .what = "starts"});
  CommandResult out;
  out.exit_code = c.interrupted ? kExitInterrupted : kExitOk;
  if (Cluster::rank() != 0) return out;
  const std::vector<StartRow> rows = read_starts(dir / "starts.csv", ps.size());
  long long evaluations = 0;
  const int best = best_of(rows, evaluations);
  nlohmann::json j;
  j["algorithm"] = sc.optimizer.algorithm;
  j["objective"] = to_string(sc.tuning.objective);
  j["starts"] = sc.tuning_input.starts;
  j["done"] = rows.size();
  j["resumed_from"] = first;
  j["status"] = c.interrupted ? "interrupted" : best >= 0 ? "success" : "no_feasible_point";
  j["best_start"] = best;
  j["evaluations"] = evaluations;
  j["wall_time_s"] = c.wall_time_s;
  j["threads"] = sc.tuning.threads == 0 ? hardware_threads() : sc.tuning.threads;
  j["ranks"] = Cluster::size();
  const Objective objective = tuning_objective(sc.tuning.on_this_process(sc.tuning.threads));  // rank 0 alone
  Evaluation e0 = objective(rows.empty() ? multistart_point(ps, sc.optimizer.seed, 0) : rows[0].start);
  e0.x = rows.empty() ? multistart_point(ps, sc.optimizer.seed, 0) : rows[0].start;
  j["start"] = eval_json(ps, e0);
  std::ostringstream t;
  t << "hyperarm tune: " << sc.optimizer.algorithm << ", " << rows.size() << " of " << sc.tuning_input.starts
    << " starts, " << evaluations << " evaluations, " << num(c.wall_time_s) << " s on "
    << j["threads"].get<int>() << " thread(s) x " << Cluster::size() << " rank(s)\n";
  if (best >= 0) {
    Evaluation eb = objective(rows[best].best);
    eb.x = rows[best].best;
    j["best"] = eval_json(ps, eb);
    j["improvement"] = std::isfinite(e0.objective) && e0.objective != 0
                           ? nlohmann::json((e0.objective - eb.objective) / std::abs(e0.objective))
                           : nlohmann::json(nullptr);
    auto values = sc.resolved;
    for (std::size_t i = 0; i < ps.size(); ++i) values[ps[i].name] = rows[best].best[i];
    write_atomic(dir, "best.toml",
                 "# hyperarm: tuned design (" + sc.optimizer.algorithm + ", start " + std::to_string(best) +
                     " of " + std::to_string(sc.tuning_input.starts) + ")\n" + to_toml(values));
    std::ifstream hist(dir / "starts" / ("history_" + std::to_string(best) + ".csv"));
    write_atomic(dir, "history.csv", std::string(std::istreambuf_iterator<char>(hist), {}));
    t << "  start objective " << num(e0.objective) << "  ->  best " << num(eb.objective) << " (start " << best
      << ")\n";
    for (std::size_t i = 0; i < ps.size(); ++i)
      t << "  " << ps[i].name << ": " << num(e0.x[i]) << " -> " << num(rows[best].best[i]) << "\n";
  } else if (!c.interrupted) {
    out.exit_code = kExitNumericalFailure;
    t << "  no start reached a feasible design\n";
  }
  if (c.interrupted)
    t << "  interrupted: " << sc.tuning_input.starts - rows.size()
      << " starts left; continue with the same command and --resume\n";
  j["files"] = best >= 0
                   ? nlohmann::json{"starts.csv", "tune.json", "best.toml", "history.csv"}
                   : nlohmann::json{"starts.csv", "tune.json"};  // as every summary lists its run's files
  write_atomic(dir, "summary.json", summary_json_text(j));
  t << "  wrote " << out_dir << "/{starts.csv,tune.json,summary.json"
    << (best >= 0 ? ",best.toml,history.csv" : "") << "}\n";
  out.json = j;
  out.text = t.str();
  return out;
}
}  // namespace

CommandResult run_tune(const Scenario& sc, const std::string& out_dir, bool quiet, bool resume) {
  if (out_dir.empty()) throw ConfigError("--out DIR is required");
  check_tunable(sc);
  if (sc.tuning_input.starts > 1 || resume) return run_multistart(sc, out_dir, quiet, resume);
  Progress progress;
  if (!quiet)
    progress = [&](int k, double best, double elapsed) {
      progress_bar(true, k, sc.optimizer.max_evaluations,
                   "evaluations, best " + fmt_g(best, 6) + ", " + fmt_g(elapsed, 3) + " s");
    };
  const TuningResult r = tune(sc.tuning, sc.optimizer, progress);
  if (!quiet && ::isatty(2)) std::fprintf(stderr, "\n");
  const auto& ps = sc.tuning.parameters;
  // best.toml: the resolved config with the tuned values; `hyperarm simulate best.toml` reproduces it.
  auto values = sc.resolved;
  for (std::size_t i = 0; i < ps.size(); ++i) values[ps[i].name] = r.best_x[i];
  const std::string best_toml = "# hyperarm: tuned design (" + sc.optimizer.algorithm + ", " +
                                std::to_string(r.optimization.history.size()) + " evaluations)\n" +
                                to_toml(values);
  nlohmann::json j = summary_json(sc, r);
  std::string note;
  if (Cluster::rank() == 0) {  // every rank ran the same optimisation; rank 0 writes it
    const std::filesystem::path dir = output_directory(out_dir);
    write_set(dir,
              {{"history.csv", history_csv(ps, r.optimization.history)},
               {"best.toml", best_toml},
               {"history.gp", history_script()}},
              j);
    note = run_gnuplot(dir, "history.gp");
    // The summary again, saying whether the figure is one of the run's files.
    j["figure"] = note.empty();
    j["files"] = nlohmann::json{"history.csv", "best.toml", "history.gp"};
    if (note.empty()) j["files"].push_back("history.png");
    write_atomic(dir, "summary.json", summary_json_text(j));
  }
  CommandResult out;
  out.json = j;
  out.text = summary_text(sc, r, j, out_dir);
  if (!note.empty()) out.text += "  " + note + "\n";
  if (!is_success(r.optimization.status) || !r.best.feasible) {
    out.exit_code = kExitNumericalFailure;
    out.text += "  no feasible improvement: " + r.optimization.message + "\n";
  }
  return out;
}

Command tune_command() {
  struct Own {
    std::string out_dir;
    bool quiet = false, resume = false;
  };
  auto own = std::make_shared<Own>();
  Command c;
  c.name = "tune";
  c.arm = true;  // it tunes the top-level segment and carries the arm's keys into best.toml
  c.help = "Tune the design parameters with NLopt against the closed-loop objective";
  c.options = [own](CLI::App& app, CommonOptions&) {
    app.add_option("--out", own->out_dir, "Output directory (history.csv, best.toml, summary.json)")->required();
    app.add_flag("--quiet", own->quiet, "No progress on stderr");
    app.add_flag("--resume", own->resume, "Continue the interrupted multistart run in --out (tuning.starts)");
  };
  c.run = [own](const Scenario& sc, const CommonOptions&) {
    return run_tune(sc, own->out_dir, own->quiet, own->resume);
  };
  c.work = [](const Scenario& sc, int workers) { return std::vector<WorkEstimate>{tune_work(sc, workers)}; };
  c.threads = [](const Scenario& sc) { return sc.tuning.threads; };
  c.over_ranks = true;
  return c;
}

}  // namespace hyperarm::cli
