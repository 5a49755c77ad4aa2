#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "command.hpp"
#include "commands.hpp"
#include "json.hpp"
#include "output.hpp"

namespace hyperarm::cli {

namespace {
std::string fmt(double v) { return fmt_g(v, 10); }

// The failure of segment i (from 0): exit 3, the message named by the segment.
CommandResult failed(int i, const std::string& message) {
  CommandResult r;
  r.exit_code = kExitNumericalFailure;
  r.json["status"] = "failed";
  r.json["message"] = "segment " + std::to_string(i + 1) + ": " + message;
  r.text = "hyperarm simulate: FAILED: " + r.json["message"].get<std::string>() + "\n";
  return r;
}

// timeseries.csv: one row per recorded time, the columns of each segment suffixed by its number.
std::string timeseries_csv(const std::vector<SimulationResult>& sims) {
  std::ostringstream ts;
  ts << "t";
  for (std::size_t i = 1; i <= sims.size(); ++i)
    ts << ",q0_" << i << ",ql_" << i << ",qhat0_" << i << ",qhatl_" << i << ",tau_" << i << ",observer_error_"
       << i << ",tracking_error_" << i;
  ts << "\n";
  for (std::size_t k = 0; k < sims[0].series.size(); ++k) {
    ts << fmt(sims[0].series[k].t);
    for (const auto& s : sims) {
      const TimeSample& x = s.series[k];
      ts << ',' << fmt(x.q0) << ',' << fmt(x.ql) << ',' << fmt(x.qh0) << ',' << fmt(x.qhl) << ','
         << fmt(x.tau) << ',' << fmt(x.observer_error) << ',' << fmt(x.tracking_error);
    }
    ts << "\n";
  }
  return ts.str();
}

// Whether a segment ran on the rod (plant.model = rod).
bool on_rod(const std::vector<SimulationResult>& sims) {
  return std::any_of(sims.begin(), sims.end(),
                     [](const SimulationResult& s) { return !s.rod.energy.empty(); });
}

// rod.csv (on the rod): each segment's energy and cable tensions at the recorded times.
std::string rod_csv(const std::vector<SimulationResult>& sims) {
  std::ostringstream os;
  os << "t";
  for (std::size_t i = 1; i <= sims.size(); ++i)
    os << ",energy_" << i << ",tension_a_" << i << ",tension_b_" << i;
  os << "\n";
  for (std::size_t k = 0; k < sims[0].series.size(); ++k) {
    os << fmt(sims[0].series[k].t);
    for (const auto& s : sims)
      if (s.rod.energy.empty())  // a segment on the linear model
        os << ",nan,nan,nan";
      else
        os << ',' << fmt(s.rod.energy[k]) << ',' << fmt(s.rod.tension_a[k]) << ',' << fmt(s.rod.tension_b[k]);
    os << "\n";
  }
  return os.str();
}

// shapes.csv: the backbone of the whole arm at the recorded times, S summed over the segments.
std::string shapes_csv(const Scenario& sc, const std::vector<SimulationResult>& sims) {
  std::ostringstream sh;
  sh << "t,segment,S,x,y\n";
  for (std::size_t m = 0; m < sims[0].shapes.size(); ++m) {
    std::vector<std::vector<double>> profiles;
    std::vector<double> lengths;
    for (const auto& s : sims) {
      profiles.push_back(s.shapes[m].second);
      lengths.push_back(sc.arm[profiles.size() - 1].plant.l);
    }
    const auto pts = backbone(profiles, lengths);
    const std::string t = fmt(sims[0].shapes[m].first);
    std::size_t idx = 0;
    sh << t << ",1,0,0,0\n";
    double base_S = 0.0;
    for (int i = 0; i < sc.run.segments; ++i) {
      const int N = static_cast<int>(profiles[i].size()) - 1;
      for (int j = 1; j <= N; ++j) {
        ++idx;
        const double S = base_S + lengths[i] * j / N;
        sh << t << ',' << (i + 1) << ',' << fmt(S) << ',' << fmt(pts[idx].first) << ','
           << fmt(pts[idx].second) << "\n";
      }
      base_S += lengths[i];
    }
  }
  return sh.str();
}

// summary.json: the arm's metrics (the worst segment's, ISE summed) and each segment's.
nlohmann::json summary_json(const Scenario& sc, const std::vector<ClosedLoop>& loops,
                            const std::vector<SimulationResult>& sims, double wall) {
  nlohmann::json seg = nlohmann::json::array();
  bool settled = true;
  double settle = 0, over = 0, fin = 0, ise = 0, mtau = 0, odr = INFINITY, pdr = INFINITY;
  for (std::size_t i = 0; i < sims.size(); ++i) {
    const auto& s = sims[i];
    nlohmann::json one = members_json(s, {"settling_time", "settled", "overshoot", "final_error", "ise",
                                          "max_abs_tau", "observer_decay_rate", "predicted_decay_rate",
                                          "steps", "scheme", "scheme_reason", "wall_time_s"});
    if (!s.settled) one.erase("settling_time");  // none: the record ends before the tip settles
    one["segment"] = i + 1;
    seg.push_back(one);
    settled = settled && s.settled;
    if (s.settled) settle = std::max(settle, s.settling_time);
    over = std::max(over, s.overshoot);
    fin = std::max(fin, s.final_error);
    ise += s.ise;
    mtau = std::max(mtau, s.max_abs_tau);
    odr = std::min(odr, s.observer_decay_rate);
    pdr = std::min(pdr, s.predicted_decay_rate);
  }
  nlohmann::json j;
  j["status"] = "success";
  j["controller"] = to_string(sc.segment.controller.type);
  j["segments"] = sc.run.segments;
  j["scheme"] = to_string(sims[0].scheme);  // the first segment's; each segment's in per_segment
  j["settled"] = settled;
  if (settled) j["settling_time"] = settle;
  j["overshoot"] = over;
  j["final_error"] = fin;
  j["ise"] = ise;
  j["max_abs_tau"] = mtau;
  j["observer_decay_rate"] = odr;
  j["predicted_decay_rate"] = pdr;
  j["wall_time_s"] = wall;
  j["per_segment"] = seg;
  j["reference_torque"] = loops[0].reference_torque();
  if (sc.segment.reference.curve) j["projection_error"] = loops[0].projection_error();  // only for a curve
  j["warnings"] = loops[0].observer().warnings;
  if (on_rod(sims)) {  // the rod's record, each segment's
    nlohmann::json rods = nlohmann::json::array();
    for (const auto& s : sims)
      rods.push_back(members_json(
          s.rod, {"slack_samples", "saturated_samples", "first_slack", "first_saturated", "largest_angle"}));
    j["rod"] = rods;
  }
  j["config"] = to_json(sc.resolved);
  return j;
}

}  // namespace

CommandResult run_simulate(const Scenario& sc, const std::string& out_dir) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<ClosedLoop> loops;
  std::vector<SimulationResult> sims;
  for (int i = 0; i < sc.run.segments; ++i) {
    loops.push_back(segment_loop(sc, i, sc.arm[i]));
    if (!loops.back().ok()) return failed(i, loops.back().message());
    sims.push_back(simulate(loops.back(), sc.simulation));
    if (!sims.back().ok()) return failed(i, sims.back().message);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const nlohmann::json j = summary_json(sc, loops, sims, wall);
  const std::filesystem::path dir = output_directory(out_dir);
  std::vector<std::pair<std::string, std::string>> files = {{"timeseries.csv", timeseries_csv(sims)},
                                                            {"shapes.csv", shapes_csv(sc, sims)}};
  if (on_rod(sims)) files.emplace_back("rod.csv", rod_csv(sims));
  write_set(dir, files, j);
  CommandResult r;
  r.json = j;
  const SimulationResult& s0 = sims[0];
  const std::string how =
      (s0.scheme == TimeScheme::exact ? std::string("exact in time")
                                      : std::to_string(s0.steps) + " steps (" + to_string(s0.scheme) + ")") +
      (s0.scheme_reason.empty() ? "" : "; " + s0.scheme_reason);
  const std::string settling =
      j["settled"].get<bool>()
          ? "settling time " + fmt_g(j["settling_time"].get<double>(), 4) + " s"
          : std::string("not settled by t_end (the tip is outside 2 % of its largest error)");
  char buf[700];
  std::snprintf(buf, sizeof buf,
                "hyperarm simulate: %d segment(s), controller %s, %s\n"
                "  %s, overshoot %.3g %% of the step, final error %.3e, ISE %.3e, max |tau| %.4g\n"
                "  observer decay rate %.4f (predicted %.4f), wall time %.3f s\n  wrote "
                "%s/{timeseries.csv,shapes.csv,%ssummary.json}\n",
                sc.run.segments, to_string(sc.segment.controller.type).c_str(), how.c_str(), settling.c_str(),
                j["overshoot"].get<double>(), j["final_error"].get<double>(), j["ise"].get<double>(),
                j["max_abs_tau"].get<double>(), j["observer_decay_rate"].get<double>(),
                j["predicted_decay_rate"].get<double>(), wall, out_dir.c_str(), on_rod(sims) ? "rod.csv," : "");
  r.text = buf;
  return r;
}

Command simulate_command() {
  auto out_dir = std::make_shared<std::string>();
  Command c;
  c.name = "simulate";
  c.arm = true;
  c.help = "Simulate the closed loop (plant + observer + law) in time";
  c.options = [out_dir](CLI::App& app, CommonOptions&) {
    app.add_option("--out", *out_dir, "Output directory (timeseries.csv, shapes.csv, summary.json)")
        ->required();
  };
  c.run = [out_dir](const Scenario& sc, const CommonOptions&) { return run_simulate(sc, *out_dir); };
  c.work = [](const Scenario& sc, int) { return simulation_work(sc, "simulate", 1); };
  return c;
}

}  // namespace hyperarm::cli
