// `hyperarm sweep`: its points against the commands that compute one of them, identical rows for
// any number of threads and MPI ranks, resuming after an interruption, bad input.
#include <gtest/gtest.h>

#include <csignal>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "cli_run.hpp"

namespace {

namespace fs = std::filesystem;

// Short runs: every point simulates 2 s on N = 16.
const std::string kFast = " --quiet --set simulation.t_end=2 --set simulation.N=16";

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / (std::to_string(::getpid()) + "_sweep_" + name);
  fs::remove_all(d);
  return d;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) out.push_back(l);
  return out;
}

std::vector<std::string> fields(const std::string& line) {  // an empty last field counts
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ',')
      out.emplace_back();
    else
      out.back() += c;
  }
  return out;
}

}  // namespace

// Each row's abscissa is the one `spectrum --system closed_loop` gives at that point; truth.a
// moves the simulated plant (a x 1.1 is unstable for the default design, a x 0.9 is not).
TEST(Sweep, PointsAreTheSingleRunsAtThosePoints) {
  const fs::path d = scratch("points");
  CliRun r = run("sweep --json --over truth.a=0.9:1.1:3 --out " + d.string() + kFast);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "complete");
  EXPECT_EQ(j["points"], 3);
  EXPECT_EQ(j["unstable"], 1);
  const auto rows = lines(slurp((d / "points.csv").string()));
  ASSERT_EQ(rows.size(), 4u);
  const auto head = fields(rows[0]);
  ASSERT_EQ(head[1], "truth.a");
  ASSERT_EQ(head[3], "abscissa");
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto f = fields(rows[i]);
    EXPECT_EQ(f[0], std::to_string(i - 1));
    EXPECT_EQ(f[2], "success");
    CliRun s = run("spectrum --json --system closed_loop --set simulation.N=16 --set spectrum.tolerance=0 --set truth.a=" + f[1]);
    ASSERT_EQ(s.code, 0) << s.err;
    EXPECT_NEAR(std::stod(f[3]), nlohmann::json::parse(s.out)["spectral_abscissa"].get<double>(), 1e-10);
  }
  EXPECT_GT(std::stod(fields(rows[3])[3]), 0.0);
  EXPECT_LT(std::stod(fields(rows[1])[3]), 0.0);
  fs::remove_all(d);
}

TEST(Sweep, SameRowsForOneAndTwoThreads) {
  const fs::path a = scratch("t1"), b = scratch("t2");
  const std::string over = " --over plant.c=2:4:4 --over plant.a=0.8:1.2:3";
  ASSERT_EQ(run("sweep --threads 1 --out " + a.string() + over + kFast).code, 0);
  ASSERT_EQ(run("sweep --threads 2 --out " + b.string() + over + kFast).code, 0);
  const std::string pa = slurp((a / "points.csv").string());
  EXPECT_EQ(lines(pa).size(), 13u);
  EXPECT_EQ(pa, slurp((b / "points.csv").string()));
  // Two keys on a grid: the heat-map data, one block of 3 per value of the first key.
  EXPECT_EQ(lines(slurp((a / "points.dat").string())).size(), 1u + 12u + 4u);
  fs::remove_all(a);
  fs::remove_all(b);
}

#ifdef HYPERARM_MPIEXEC
TEST(Sweep, SameRowsForOneAndTwoRanks) {
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);  // CI runs as root
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  const fs::path a = scratch("r1"), b = scratch("r2");
  const std::string over = " --threads 1 --over plant.c=2:4:5 --over controller.cbar=-6:-3:2";
  CliRun one = run("sweep --out " + a.string() + over + kFast);
  ASSERT_EQ(one.code, 0) << one.err;
  CliRun two = run("sweep --json --out " + b.string() + over + kFast,
                   std::string(HYPERARM_MPIEXEC) + " -np 2 --oversubscribe");
  ASSERT_EQ(two.code, 0) << two.err;
  EXPECT_EQ(nlohmann::json::parse(two.out)["ranks"], 2);
  EXPECT_EQ(slurp((a / "points.csv").string()), slurp((b / "points.csv").string()));
  fs::remove_all(a);
  fs::remove_all(b);
}
#endif

// An interrupted sweep leaves whole rows (and perhaps a torn one, from a killed process);
// --resume keeps the whole rows, computes the rest, and ends with the uninterrupted run's file.
TEST(Sweep, ResumeEndsWithTheUninterruptedFiles) {
  const fs::path full = scratch("full"), cut = scratch("cut");
  const std::string over = " --over plant.c=2:4:7";
  ASSERT_EQ(run("sweep --out " + full.string() + over + kFast).code, 0);
  const std::string whole = slurp((full / "points.csv").string());
  fs::create_directories(cut);
  fs::copy_file(full / "sweep.json", cut / "sweep.json");
  const auto rows = lines(whole);
  std::string partial;
  for (int i = 0; i < 4; ++i) partial += rows[i] + "\n";  // header + 3 rows
  partial += rows[4].substr(0, rows[4].size() / 2);       // a torn row
  std::ofstream(cut / "points.csv") << partial;
  CliRun r = run("sweep --json --resume --out " + cut.string() + over + kFast);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["resumed_from"], 3);
  EXPECT_EQ(j["done"], 7);
  EXPECT_EQ(slurp((cut / "points.csv").string()), whole);
  // A different configuration is refused, naming the setting.
  CliRun bad = run("sweep --resume --set plant.a=1.1 --out " + cut.string() + over + kFast);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("plant.a is 1.0 there, 1.1 here"), std::string::npos) << bad.err;
  CliRun other = run("sweep --resume --out " + cut.string() + " --over plant.c=2:4:8" + kFast);
  EXPECT_EQ(other.code, 2);
  EXPECT_NE(other.err.find("over is"), std::string::npos) << other.err;
  fs::remove_all(full);
  fs::remove_all(cut);
}

// SIGINT: the rows finished stay, the summary says interrupted, the exit code is 130.
TEST(Sweep, InterruptStopsCleanly) {
  const fs::path d = scratch("sigint");
  const std::string cmd = std::string("\"") + HYPERARM_CLI +
                          "\" sweep --threads 1 --over plant.c=2:4:400 --out " + d.string() + kFast +
                          " >/dev/null 2>&1 & echo $!";
  FILE* p = ::popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  int pid = 0;
  ASSERT_EQ(std::fscanf(p, "%d", &pid), 1);
  ::pclose(p);
  for (int k = 0; k < 200 && lines(slurp((d / "points.csv").string())).size() < 3; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ::kill(pid, SIGINT);
  for (int k = 0; k < 200 && !fs::exists(d / "summary.json"); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(fs::exists(d / "summary.json"));
  const auto j = nlohmann::json::parse(slurp((d / "summary.json").string()));
  EXPECT_EQ(j["status"], "interrupted");
  const auto rows = lines(slurp((d / "points.csv").string()));
  EXPECT_EQ(j["done"].get<std::size_t>(), rows.size() - 1);
  EXPECT_LT(rows.size(), 401u);
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_EQ(fields(rows[i]).size(), fields(rows[0]).size());
  fs::remove_all(d);
}

TEST(Sweep, BadInputNamesTheProblem) {
  const std::string out = " --out " + scratch("bad").string();
  struct Case {
    std::string over, message;
  };
  for (const Case& c :
       {Case{"plant.q=1:2:3", "unknown key 'plant.q' (did you mean 'plant.a'?)"},
        Case{"controller.type=1:2:3", "controller.type is not a numeric key"},
        Case{"plant.a=2:1:3", "lo must be <= hi"}, Case{"plant.a=1:2:0", "n must be a whole number"},
        Case{"plant.a=1:x:3", "hi must be a finite number"}, Case{"plant.a", "expected KEY=lo:hi:n"}}) {
    CliRun r = run("sweep --over " + c.over + out);
    EXPECT_EQ(r.code, 2) << c.over;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.over << ": " << r.err;
  }
  CliRun r = run("sweep --resume --over plant.a=1:2:3" + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("nothing to resume"), std::string::npos) << r.err;
  // A point that the configuration refuses is a row with its status and message; the sweep goes on.
  const fs::path d = scratch("refused");
  CliRun g = run("sweep --json --over plant.a=-1:1:3 --out " + d.string() + kFast);
  ASSERT_EQ(g.code, 0) << g.err;
  EXPECT_EQ(nlohmann::json::parse(g.out)["statuses"]["refused"], 2);
  const auto rows = lines(slurp((d / "points.csv").string()));
  EXPECT_NE(rows[1].find("refused"), std::string::npos);
  EXPECT_NE(rows[1].find("plant.a must be > 0"), std::string::npos) << rows[1];
  fs::remove_all(d);
}

// Multistart tuning (tuning.starts) is a campaign too: one row per start, the same file for any
// number of threads and ranks, resumable; the best start's design is best.toml.
TEST(Multistart, SameStartsForThreadsAndRanksAndAfterResume) {
  const std::string tune =
      "tune --quiet --set tuning.bounds.controller.cbar=[-8,-1] --set tuning.bounds.observer.theta=[0,1]"
      " --set tuning.max_evaluations=12 --set tuning.t_end=2 --set tuning.starts=4";
  const fs::path a = scratch("ms1"), b = scratch("ms2"), c = scratch("ms3");
  CliRun one = run(tune + " --json --set tuning.threads=1 --out " + a.string());
  ASSERT_EQ(one.code, 0) << one.err;
  ASSERT_EQ(run(tune + " --set tuning.threads=2 --out " + b.string()).code, 0);
  const std::string rows = slurp((a / "starts.csv").string());
  EXPECT_EQ(lines(rows).size(), 5u);
  EXPECT_EQ(rows, slurp((b / "starts.csv").string()));
  // The summary's best is the lowest objective of the rows, and best.toml carries its parameters.
  const auto j = nlohmann::json::parse(one.out);
  const int best = j["best_start"];
  double lowest = INFINITY;
  int arg = -1;
  for (int k = 0; k < 4; ++k) {
    const auto f = fields(lines(rows)[k + 1]);
    if (f[6] == "1" && std::stod(f[5]) < lowest) lowest = std::stod(f[5]), arg = k;
  }
  EXPECT_EQ(best, arg);
  EXPECT_NEAR(j["best"]["objective"].get<double>(), lowest, 1e-12 * std::abs(lowest));
  // Its summary lists the run's files, as every summary does; each of them is there.
  const auto summary = nlohmann::json::parse(slurp((a / "summary.json").string()));
  ASSERT_TRUE(summary.contains("files"));
  for (const auto& f : summary["files"]) EXPECT_TRUE(fs::exists(a / f.get<std::string>())) << f;
  EXPECT_NE(std::find(summary["files"].begin(), summary["files"].end(), "best.toml"), summary["files"].end());
  // Start 0 starts at the configured design.
  EXPECT_EQ(fields(lines(rows)[1])[1], "0.5");
  EXPECT_EQ(fields(lines(rows)[1])[2], "-4");
  EXPECT_NE(slurp((a / "best.toml").string()).find("start " + std::to_string(best) + " of 4"),
            std::string::npos);
  // Resume from a torn second row.
  fs::create_directories(c / "starts");
  fs::copy_file(a / "tune.json", c / "tune.json");
  const auto ls = lines(rows);
  std::ofstream(c / "starts.csv") << ls[0] + "\n" + ls[1] + "\n" + ls[2].substr(0, 10);
  CliRun r = run(tune + " --json --resume --out " + c.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["resumed_from"], 1);
  EXPECT_EQ(slurp((c / "starts.csv").string()), rows);
#ifdef HYPERARM_MPIEXEC
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  const fs::path m = scratch("ms_mpi");
  CliRun two = run(tune + " --set tuning.threads=1 --out " + m.string(),
                   std::string(HYPERARM_MPIEXEC) + " -np 2 --oversubscribe");
  ASSERT_EQ(two.code, 0) << two.err;
  EXPECT_EQ(slurp((m / "starts.csv").string()), rows);
  fs::remove_all(m);
#endif
  for (const auto& d : {a, b, c}) fs::remove_all(d);
}

#ifdef HYPERARM_MPIEXEC
// robustness and a robust tune share their plants over the ranks: the same map, radius, worst
// plant and optimisation history on 2 ranks as on 1 (one thread each). A time limit under MPI is
// process 0's clock, so both ranks stop at the same evaluation and the run ends.
TEST(Ranks, RobustnessAndRobustTuneSameOnTwoRanks) {
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  const std::string mpi = std::string(HYPERARM_MPIEXEC) + " -np 2 --oversubscribe";
  const fs::path a = scratch("rob1"), b = scratch("rob2");
  const std::string rob = "robustness --json --set robustness.N=8 --set robustness.map_points=4"
                          " --set robustness.refine=0 --set robustness.threads=1 --out ";
  CliRun one = run(rob + a.string());
  ASSERT_EQ(one.code, 0) << one.err;
  CliRun two = run(rob + b.string(), mpi);
  ASSERT_EQ(two.code, 0) << two.err;
  auto j1 = nlohmann::json::parse(one.out), j2 = nlohmann::json::parse(two.out);
  for (auto* j : {&j1, &j2})  // the clock is the one thing that differs
    for (const char* law : {"damper", "state_feedback"}) (*j)["compare"][law].erase("wall_time_s");
  for (const char* k : {"radius", "worst_plant", "worst_abscissa", "margins", "evaluations", "compare"})
    EXPECT_EQ(j1[k], j2[k]) << k;
  EXPECT_EQ(slurp((a / "map.csv").string()), slurp((b / "map.csv").string()));

  const std::string tune =
      "tune --quiet --set tuning.bounds.controller.cbar=[-8,-1] --set tuning.max_evaluations=6"
      " --set tuning.t_end=2 --set tuning.threads=1 --set tuning.robust=mean"
      " --set tuning.scale_a=[1.01,0.99,1] --set tuning.scale_c=[1,1,1.01] --out ";
  const fs::path c = scratch("rt1"), d = scratch("rt2"), e = scratch("rt3");
  ASSERT_EQ(run(tune + c.string()).code, 0);
  CliRun t2 = run(tune + d.string(), mpi);
  ASSERT_EQ(t2.code, 0) << t2.err;
  auto without_times = [](const std::string& csv) {  // the column time_s is the clock
    std::string out;
    for (const std::string& l : lines(csv)) {
      auto f = fields(l);
      f.erase(f.begin() + 7);
      for (const auto& x : f) out += x + ",";
      out += "\n";
    }
    return out;
  };
  ASSERT_NE(lines(slurp((c / "history.csv").string()))[0].find(",feasible,time_s,"), std::string::npos);
  EXPECT_EQ(without_times(slurp((c / "history.csv").string())), without_times(slurp((d / "history.csv").string())));
  EXPECT_EQ(slurp((c / "best.toml").string()), slurp((d / "best.toml").string()));
  CliRun t3 = run(tune + e.string() + " --json --set tuning.max_evaluations=100000 --set tuning.max_time_s=0.2"
                 " --set tuning.ftol_rel=0 --set tuning.xtol_rel=0 --set tuning.algorithm=LN_SBPLX", mpi);
  ASSERT_NE(t3.out.find("maxtime_reached"), std::string::npos) << t3.out << t3.err;
  for (const auto& p : {a, b, c, d, e}) fs::remove_all(p);
}
#endif

// Grid points over a range whose width overflows a double are the evenly spaced finite values,
// not inf or nan (lo + (hi - lo) t formed without hi - lo).
TEST(Sweep, AGridOverTheWholeDoubleRangeHasFinitePoints) {
  const fs::path d = scratch("wide");
  CliRun r = run("sweep --over plant.c=-1.7e308:1.7e308:3 --out " + d.string() + kFast);
  const auto rows = lines(slurp((d / "points.csv").string()));
  ASSERT_EQ(rows.size(), 4u) << r.err;
  EXPECT_EQ(fields(rows[1])[1], "-1.7e+308");
  EXPECT_EQ(std::stod(fields(rows[2])[1]), 0.0);
  EXPECT_EQ(fields(rows[3])[1], "1.7e+308");
}
