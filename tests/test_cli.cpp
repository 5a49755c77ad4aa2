// The command line as a user meets it: outputs, exit codes and error messages.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <functional>
#include <algorithm>
#include <chrono>
#include <csignal>
#include <random>
#include <thread>
#include <vector>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_run.hpp"
#include "hyperarm/rules.hpp"
#include "hyperarm/studies.hpp"
#include "hyperarm/version.hpp"

TEST(Cli, KernelJsonContract) {
  CliRun r = run("kernel --json");
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"k0", "k1", "kappa"}) {
    ASSERT_TRUE(j.contains(k)) << k;
    for (const char* f : {"method", "nodes", "max_error_vs_exact", "corners", "wall_time_s"})
      EXPECT_TRUE(j[k].contains(f)) << k << "." << f;
    EXPECT_EQ(j[k]["method"], "high_order");
    EXPECT_EQ(j[k]["corners"].size(), 3u);
    EXPECT_LE(j[k]["max_error_vs_exact"].get<double>(), 1e-12);
  }
  // Default scenario: a = 1, c = 3, cbar = -2, theta = 1/2, C0 = C1 = 0 -> mu = 5.
  EXPECT_NEAR(j["k00"].get<double>(), -1.25, 1e-13);
  EXPECT_NEAR(j["k01"].get<double>(), 1.25, 1e-13);
  EXPECT_EQ(j["scenario"]["plant.c"], 3.0);
  // Integer keys are JSON integers, numbers stay numbers; the output says its version.
  EXPECT_TRUE(j["scenario"]["kernel.grid"].is_number_integer()) << j["scenario"]["kernel.grid"];
  EXPECT_TRUE(j["scenario"]["simulation.N"].is_number_integer());
  EXPECT_TRUE(j["scenario"]["plant.c"].is_number_float());
  EXPECT_EQ(j["version"], hyperarm::version());
}

// One version: CMake's project() version, as the library, the command line and every summary say.
TEST(Cli, VersionIsTheProjectVersion) {
  CliRun r = run("--version");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, std::string("hyperarm ") + HYPERARM_PROJECT_VERSION + "\n");
  EXPECT_STREQ(hyperarm::version(), HYPERARM_PROJECT_VERSION);
}

TEST(Cli, MethodsAndOverrides) {
  CliRun m = run("kernel --json --method marching --grid 64 --set observer.theta=0.25 --set plant.l=1.5");
  ASSERT_EQ(m.code, 0) << m.err;
  auto j = nlohmann::json::parse(m.out);
  EXPECT_EQ(j["k1"]["method"], "marching");
  EXPECT_EQ(j["k1"]["nodes"], 65 * 65);
  EXPECT_LT(j["k1"]["max_error_vs_exact"].get<double>(), 1e-3);
  EXPECT_EQ(j["scenario"]["observer.theta"], 0.25);
  // k01 = C1 + theta mu l / 2 - C0 with mu = 5, l = 1.5, theta = 1/4
  EXPECT_NEAR(j["k01"].get<double>(), 0.25 * 5.0 * 1.5 / 2.0, 1e-13);
  CliRun s = run("kernel --json --method sparse --grid 32");
  ASSERT_EQ(s.code, 0) << s.err;
  CliRun e = run("kernel --json --method exact");
  ASSERT_EQ(e.code, 0) << e.err;
  EXPECT_EQ(nlohmann::json::parse(e.out)["k0"]["max_error_vs_exact"].get<double>(), 0.0);
  CliRun text = run("kernel");
  EXPECT_EQ(text.code, 0);
  EXPECT_NE(text.out.find("k01"), std::string::npos);
}

TEST(Cli, BadInputIsAClearErrorAndNonZeroExit) {
  struct Bad {
    std::string args, needle;
  };
  const std::string malformed = write_temp("bad.toml", "[plant\na = 1\n");
  const std::string unknown = write_temp("unknown.toml", "[plant]\nfoo = 1\n");
  const std::string wrongtype = write_temp("wrongtype.toml", "[plant]\na = \"one\"\n");
  const std::string mixed = write_temp("mixed.toml", "[plant]\na = 1.0\nEI = 2.0\n");
  for (const Bad& b : std::vector<Bad>{
           {"kernel --set plant.a=-1", "plant.a must be > 0, got -1"},
           {"kernel --set plant.l=0", "plant.l must be > 0"},
           {"kernel --set plant.c=nan", "plant.c must be finite"},
           {"kernel --set plant.b=inf", "plant.b must be finite"},
           {"kernel --set observer.theta=1.5", "observer.theta must be in [0, 1]"},
           {"kernel --set nosuch.key=1", "unknown config key 'nosuch.key'"},
           {"kernel --set plant.a", "--set expects key=value"},
           {"kernel --method spectral", "method must be one of"},
           {"kernel --method marching --grid 1", "kernel.grid must be in [2, 32768]"},
           {"kernel --degree 2", "kernel.degree must be in [4, 60]"},
           // An option is its key: the same rule, the same message, no value meaning "unset".
           {"kernel --method marching --grid 0", "kernel.grid must be in [2, 32768], got 0"},
           {"kernel --degree 0", "kernel.degree must be in [4, 60], got 0"},
           {"kernel --method marching --grid 30 --set kernel.extrapolation=2",
            "kernel.grid must be a multiple of 4 and >= 16, got 30"},
           {"kernel --set kernel.extrapolation=5", "kernel.extrapolation must be in [0, 4]"},
           {"run --set simulation.scheme=modal --out " + write_temp("modal_run_out", "") + "_dir",
            "simulation.scheme = modal gives the tuning costs only"},
           {"tune --set tuning.modal_observer_modes=1 --set tuning.bounds.observer.theta=0,1 --out x",
            "tuning.modal_observer_modes must be in [2, 4096]"},
           {"kernel " + malformed, "malformed TOML"},
           {"kernel " + unknown, "unknown config key 'plant.foo'"},
           {"kernel " + wrongtype, "plant.a must be a number"},
           {"kernel " + mixed, "either coefficients"},
           {"kernel /nonexistent/config.toml", "File does not exist"},
           {"gains --set taper.law=table --set taper.positions=0,0.5,0.4,1", "taper.positions must increase"},
           {"gains --set taper.law=table --set taper.positions=0,0.5,1 --set taper.stiffness=1,2",
            "taper.stiffness has 2 samples; taper.positions has 3"},
           {"frobnicate", ""},
       }) {
    CliRun r = run(b.args);
    EXPECT_NE(r.code, 0) << b.args;
    EXPECT_EQ(r.code, 2) << b.args << "\n" << r.err;
    EXPECT_NE(r.err.find(b.needle), std::string::npos) << b.args << "\nstderr: " << r.err;
    EXPECT_TRUE(r.out.empty()) << b.args << ": no partial output on stdout, got " << r.out;
  }
}

// A table of samples of polynomial profiles designs what the polynomials give directly: the fit is
// exact (degree min(n - 1, 2 sqrt n) = 5 for 7 samples) and reported.
TEST(Cli, ATableOfSamplesDesignsAsItsProfiles) {
  const std::string poly = write_temp(
      "poly.toml", "[taper]\nlaw = \"polynomial\"\nstiffness = [1.2, -0.6, 0.2]\ninertia = [0.8, 0.4]\n");
  std::string table = "[taper]\nlaw = \"table\"\npositions = [0, 0.1, 0.3, 0.5, 0.6, 0.8, 1]\n", e, i;
  for (double x : {0.0, 0.1, 0.3, 0.5, 0.6, 0.8, 1.0}) {
    e += (e.empty() ? "" : ", ") + hyperarm::format_number(1.2 - 0.6 * x + 0.2 * x * x);
    i += (i.empty() ? "" : ", ") + hyperarm::format_number(0.8 + 0.4 * x);
  }
  table += "stiffness = [" + e + "]\ninertia = [" + i + "]\n";
  CliRun a = run("gains --json " + poly), b = run("gains --json " + write_temp("table.toml", table));
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(jb["tapered"]["law"], "table");
  EXPECT_EQ(jb["tapered"]["fit_degree"].get<int>(), 5);
  EXPECT_LE(jb["tapered"]["fit_residual"].get<double>(), 1e-14);
  for (const char* k : {"k00", "k01"}) EXPECT_NEAR(jb[k].get<double>(), ja[k].get<double>(), 1e-10) << k;
}

TEST(Cli, ConfigFileAndPhysicalParameters) {
  const std::string phys =
      write_temp("phys.toml", "[plant]\nEI = 2.0\nI_rho = 0.5\nb1 = 0.25\nc1 = -1.0\nl = 1.0\n");
  CliRun r = run("kernel --json " + phys);
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["scenario"]["plant.a"], 4.0);
  EXPECT_EQ(j["scenario"]["plant.b"], -0.5);
  EXPECT_EQ(j["scenario"]["plant.c"], 2.0);
  EXPECT_EQ(j["scenario"]["plant.d"], 0.5);
  CliRun ex = run(std::string("kernel --json ") + HYPERARM_EXAMPLES + "/default.toml");
  EXPECT_EQ(ex.code, 0) << ex.err;
}

TEST(Cli, KernelSystemShowsErratumE2) {
  CliRun p = run("kernel-system --json --grids 16,32,64");
  ASSERT_EQ(p.code, 0) << p.err;
  auto j = nlohmann::json::parse(p.out);
  ASSERT_EQ(j["levels"].size(), 3u);
  const double first = j["levels"][0]["residual"].get<double>(),
               last = j["levels"][2]["residual"].get<double>();
  EXPECT_GT(last, 0.1);
  EXPECT_GT(last, 0.8 * first);
  CliRun c = run("kernel-system --json --variant corrected --grids 16,32,64");
  ASSERT_EQ(c.code, 0) << c.err;
  const auto cj = nlohmann::json::parse(c.out);
  for (const auto& lv : cj["levels"]) EXPECT_LE(lv["residual"].get<double>(), 1e-12);
  CliRun bad = run("kernel-system --variant printed");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--variant must be paper or corrected"), std::string::npos);
  EXPECT_EQ(run("kernel-system --grids 1").code, 2);
}

TEST(Cli, GainsJsonContract) {
  CliRun r = run("gains --json");
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"variant", "k00", "k01", "s", "k10", "k11", "condition_number", "residual", "nodes",
                        "wall_time_s", "warnings"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["variant"], "corrected");
  ASSERT_EQ(j["s"].size(), 11u);
  EXPECT_EQ(j["s"][0], 0.0);
  EXPECT_EQ(j["s"][10], 1.0);
  EXPECT_LE(j["residual"].get<double>(), 1e-13);
  EXPECT_TRUE(j["warnings"].empty());
  // theta = 1/2, C0 = C1 = 0: the design is symmetric, k10(s) = k11(l - s).
  for (int i = 0; i <= 10; ++i) EXPECT_NEAR(j["k10"][i].get<double>(), j["k11"][10 - i].get<double>(), 1e-12);
  CliRun w = run("gains --json --samples 3 --set observer.cbar=0");
  ASSERT_EQ(w.code, 0) << w.err;
  auto jw = nlohmann::json::parse(w.out);
  EXPECT_EQ(jw["s"].size(), 3u);
  ASSERT_EQ(jw["warnings"].size(), 1u);
  EXPECT_NE(jw["warnings"][0].get<std::string>().find("observer.cbar"), std::string::npos);
  EXPECT_EQ(run("gains --samples 1").code, 2);
  EXPECT_EQ(run("gains --set observer.variant=printed").code, 2);
  EXPECT_EQ(run("gains --set gains.rule=simpson").code, 2);
}

TEST(Cli, SpectrumShowsTargetAndErratumE3) {
  CliRun r = run("spectrum --json --modes 5 --set spectrum.discretisation=collocation --set spectrum.N=32");
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"eigenvalues", "target", "spectral_abscissa", "N", "discretisation"})
    EXPECT_TRUE(j.contains(k)) << k;
  ASSERT_EQ(j["eigenvalues"].size(), 5u);
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(j["eigenvalues"][k][0].get<double>(), j["target"][k][0].get<double>(), 1e-9);
    EXPECT_NEAR(j["eigenvalues"][k][1].get<double>(), j["target"][k][1].get<double>(), 1e-9);
  }
  EXPECT_NEAR(j["spectral_abscissa"].get<double>(), -0.25, 1e-9);
  CliRun p = run("spectrum --json --set observer.variant=paper");
  ASSERT_EQ(p.code, 0) << p.err;
  EXPECT_GT(nlohmann::json::parse(p.out)["spectral_abscissa"].get<double>(), 1.3);
  CliRun bad = run("spectrum --system closed");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--system must be"), std::string::npos);
  EXPECT_EQ(run("spectrum --set spectrum.N=2").code, 2);
}

TEST(Cli, SimulateWritesItsFilesAtomically) {
  const auto dir = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_simout");
  std::filesystem::remove_all(dir);
  CliRun r = run("simulate --json --out " + dir.string() +
                 " --set simulation.t_end=20 --set simulation.N=64 --set reference.tip_angle=0.2 --set "
                 "simulation.segments=2");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"timeseries.csv", "shapes.csv", "summary.json"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos)
        << "temporary left behind: " << e.path();
  auto j = nlohmann::json::parse(slurp((dir / "summary.json").string()));
  EXPECT_EQ(j["version"], hyperarm::version());
  for (const char* k : {"settling_time", "overshoot", "final_error", "ise", "max_abs_tau",
                        "observer_decay_rate", "predicted_decay_rate", "wall_time_s", "config"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["segments"], 2);
  EXPECT_EQ(j["config"]["reference.tip_angle"], 0.2);
  EXPECT_NEAR(j["predicted_decay_rate"].get<double>(), 0.25, 1e-12);
  const std::string ts = slurp((dir / "timeseries.csv").string());
  EXPECT_EQ(
      ts.substr(0, ts.find('\n')),
      "t,q0_1,ql_1,qhat0_1,qhatl_1,tau_1,observer_error_1,tracking_error_1,q0_2,ql_2,qhat0_2,qhatl_2,tau_2,"
      "observer_error_2,tracking_error_2");
  const std::string sh = slurp((dir / "shapes.csv").string());
  EXPECT_EQ(sh.substr(0, sh.find('\n')), "t,segment,S,x,y");
  EXPECT_NE(sh.find("\n20,2,2,"), std::string::npos) << "backbone tip of segment 2 at t = 20";
  // A bad input leaves the previous files untouched and writes nothing new.
  const auto before = std::filesystem::last_write_time(dir / "summary.json");
  CliRun bad = run("simulate --out " + dir.string() + " --set actuator.tau_max=0");
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(std::filesystem::last_write_time(dir / "summary.json"), before);
  std::filesystem::remove_all(dir);
}

// An output directory in use by a live process is refused, naming it; a lock left by a process
// that is gone (a killed run) is taken over; the lock is gone when the run ends.
TEST(Cli, AnOutputDirectoryInUseIsRefused) {
  const auto dir = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_locked");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto lock = dir / ".hyperarm.lock";
  std::ofstream(lock) << ::getpid() << "\n";  // this test process: alive, and not the command's
  const std::string args =
      "simulate --out " + dir.string() + " --set simulation.t_end=1 --set simulation.N=16";
  CliRun busy = run(args);
  EXPECT_EQ(busy.code, 2) << busy.err;
  EXPECT_NE(busy.err.find("is in use by process " + std::to_string(::getpid())), std::string::npos)
      << busy.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "summary.json"));
  const pid_t gone = ::fork();
  if (gone == 0) ::_exit(0);
  ::waitpid(gone, nullptr, 0);  // a pid whose process has ended
  std::ofstream(lock) << gone << "\n";
  CliRun taken = run(args);
  EXPECT_EQ(taken.code, 0) << taken.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "summary.json"));
  EXPECT_FALSE(std::filesystem::exists(lock));
  std::filesystem::remove_all(dir);
}

TEST(Cli, SimulateBadInput) {
  const std::string out =
      (std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_bad")).string();
  struct Bad {
    std::string set, needle;
  };
  for (const Bad& b : std::vector<Bad>{
           {"--set observer.cbar=1", "observer.cbar must be < 0"},
           {"--set plant.b=0.1", "plant.b must be < 0"},
           {"--set actuator.tau_max=0", "actuator.tau_max must be > 0"},
           {"--set sensors.noise=-0.1", "sensors.noise must be >= 0"},
           {"--set simulation.t_end=0", "simulation.t_end must be > 0"},
           {"--set controller.type=pid", "controller.type must be one of"},
           {"--set simulation.scheme=rk4 --set simulation.dt=0.01",
            "exceeds the explicit (RK4) stability limit"},
       }) {
    CliRun r = run("simulate --out " + out + " " + b.set);
    EXPECT_EQ(r.code, 2) << b.set << "\n" << r.err;
    EXPECT_NE(r.err.find(b.needle), std::string::npos) << b.set << "\nstderr: " << r.err;
  }
  EXPECT_NE(run("simulate").code, 0);  // --out is required
  std::filesystem::remove_all(out);
}

TEST(Cli, ClosedLoopSpectrum) {
  CliRun r = run("spectrum --json --system closed_loop --modes 6 --set simulation.N=64");
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["spectral_abscissa"].get<double>(), -0.25, 1e-8);
  for (int k = 0; k < 6; ++k)
    EXPECT_NEAR(j["eigenvalues"][k][1].get<double>(), j["target"][k][1].get<double>(), 1e-3);
  CliRun p =
      run("spectrum --json --system closed_loop --set simulation.N=64 --set controller.type=paper --set "
          "plant.c=2 "
          "--set observer.cbar=-4");
  ASSERT_EQ(p.code, 0) << p.err;
  EXPECT_GT(nlohmann::json::parse(p.out)["spectral_abscissa"].get<double>(), 0.7);
}

TEST(Cli, TuneWritesHistoryBestAndSummary) {
  const auto dir = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_tune");
  std::filesystem::remove_all(dir);
  const std::string args =
      "tune --quiet --json --out " + dir.string() +
      " --set tuning.bounds.observer.cbar=-8,-0.2 --set tuning.bounds.observer.theta=0,1"
      " --set observer.cbar=-1 --set reference.tip_angle=0.2 --set tuning.max_evaluations=30";
  CliRun r = run(args);
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"algorithm", "evaluations", "status", "start", "best", "improvement", "wall_time_s"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_LE(j["best"]["objective"].get<double>(), j["start"]["objective"].get<double>());
  EXPECT_EQ(j["start"]["params"]["observer.cbar"], -1.0);
  // The nominal loop's costs come from its modal solution, and the summary says so.
  EXPECT_EQ(j["simulation_scheme"], "modal");
  EXPECT_NE(j["simulation_scheme_reason"].get<std::string>().find("modal solution"), std::string::npos);
  const std::string hist = slurp((dir / "history.csv").string());
  EXPECT_EQ(hist.substr(0, hist.find('\n')),
            "evaluation,observer.cbar,observer.theta,objective,g_tau,g_condition,g_abscissa,feasible,time_s,"
            "reason");
  // Deterministic: the same run gives the same history (up to the timing column).
  auto strip_time = [](const std::string& csv) {
    std::string out, line;
    std::istringstream in(csv);
    while (std::getline(in, line)) {
      std::vector<std::string> f;
      std::string cell;
      std::istringstream ls(line);
      while (std::getline(ls, cell, ',')) f.push_back(cell);
      if (f.size() > 8) f[8].clear();
      for (auto& c : f) out += c + ",";
      out += "\n";
    }
    return out;
  };
  CliRun again = run(args);
  ASSERT_EQ(again.code, 0);
  EXPECT_EQ(strip_time(slurp((dir / "history.csv").string())), strip_time(hist));
  // The history's figure is one of the run's files (gnuplot is installed by scripts/install-deps.sh).
  const auto files = nlohmann::json::parse(slurp((dir / "summary.json").string()))["files"];
  EXPECT_TRUE(std::filesystem::exists(dir / "history.png"));
  EXPECT_NE(std::find(files.begin(), files.end(), "history.png"), files.end()) << files.dump();
  // Without gnuplot the data files are complete, the figure is gone (not the previous run's) and
  // the summary does not list it.
  CliRun bare = run(args, "env PATH=/nonexistent");
  ASSERT_EQ(bare.code, 0) << bare.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "history.png"));
  EXPECT_FALSE(nlohmann::json::parse(bare.out)["figure"].get<bool>());
  EXPECT_TRUE(j["figure"].get<bool>());
  const auto bare_files = nlohmann::json::parse(slurp((dir / "summary.json").string()))["files"];
  EXPECT_EQ(std::find(bare_files.begin(), bare_files.end(), "history.png"), bare_files.end());
  // best.toml is a config that simulate accepts and that holds the tuned values.
  CliRun sim = run("simulate --json " + (dir / "best.toml").string() + " --out " + (dir / "sim").string());
  ASSERT_EQ(sim.code, 0) << sim.err;
  auto sj = nlohmann::json::parse(sim.out);
  EXPECT_NEAR(sj["config"]["observer.cbar"].get<double>(), j["best"]["params"]["observer.cbar"].get<double>(),
              1e-12);
  std::filesystem::remove_all(dir);
}

TEST(Cli, TuneBadInput) {
  const std::string out =
      (std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_tbad")).string();
  struct Bad {
    std::string set, needle;
  };
  for (const Bad& b : std::vector<Bad>{
           {"", "no free parameter"},
           {"--set tuning.bounds.observer.cbar=-1,-8", "lower < upper"},
           {"--set tuning.bounds.observer.cbar=-8,-3", "must lie within the bounds"},
           {"--set tuning.bounds.observer.cbar=-8,-1 --set tuning.algorithm=LD_LBFGS",
            "tuning.algorithm must be one of"},
           {"--set tuning.bounds.observer.cbar=-8,-1 --set tuning.robust=mean", "needs tuning.perturbations"},
           {"--set tuning.bounds.observer.cbar=-8,-1 --set tuning.scale_a=1,2 --set tuning.scale_c=1",
            "same length"},
           {"--set tuning.bounds.observer.cbar=-8,-1 --set tuning.samples=3 --set tuning.spread=2",
            "tuning.spread must be in"},
       }) {
    CliRun r = run("tune --quiet --out " + out + " " + b.set);
    EXPECT_EQ(r.code, 2) << b.set << "\n" << r.err;
    EXPECT_NE(r.err.find(b.needle), std::string::npos) << b.set << "\nstderr: " << r.err;
  }
  std::filesystem::remove_all(out);
}

namespace {
std::string fixed(double v, int digits, bool sign = false) {
  char b[64];
  std::snprintf(b, sizeof b, sign ? "%+.*f" : "%.*f", digits, v);
  return b;
}
}  // namespace

TEST(Papers, QuotedNumbersAreWhatTheCommandsPrint) {
  const std::string readme = slurp(std::string(HYPERARM_SOURCE) + "/papers/README.md");
  ASSERT_FALSE(readme.empty());
  auto quoted = [&](const std::string& s, const std::string& what) {
    // The README writes negative numbers with a typographic minus sign.
    std::string alt = s;
    if (auto k = alt.find('-'); k != std::string::npos) alt.replace(k, 1, "\u2212");
    EXPECT_TRUE(readme.find(s) != std::string::npos || readme.find(alt) != std::string::npos)
        << what << ": papers/README.md should quote " << s;
  };
  // E2
  auto e2 = nlohmann::json::parse(run("kernel-system --json --variant paper --grids 16,32,64,128,256").out);
  for (const auto& lv : e2["levels"])
    quoted("| " + fixed(lv["residual"].get<double>(), 4) + " |", "E2 residual");
  // E3
  auto e3 = nlohmann::json::parse(run("spectrum --json --set observer.variant=paper --set "
                                      "spectrum.discretisation=collocation --set spectrum.N=32")
                                      .out);
  quoted(fixed(e3["spectral_abscissa"].get<double>(), 4, true), "E3 abscissa");
  for (int c : {1, 2}) {
    auto j = nlohmann::json::parse(
        run("spectrum --json --set observer.variant=paper --set plant.c=" + std::to_string(c) +
            " --set spectrum.discretisation=collocation --set spectrum.N=32")
            .out);
    const double a = j["spectral_abscissa"].get<double>();
    quoted(a > 0 ? fixed(a, 4, true) : fixed(a, 2), "E3 at c = " + std::to_string(c));
  }
  // E4: the slowest eigenvalue with cbar = 0 (exactly 0 for the PDE).
  auto e4 = nlohmann::json::parse(run("spectrum --json --set observer.cbar=0 --modes 4").out);
  {
    char b[32];
    std::snprintf(b, sizeof b, "%.1e", e4["eigenvalues"][0][0].get<double>());
    quoted(b, "E4 zero mode");
  }
  // E1: measured observer decay rates.
  for (int N : {32, 64, 128}) {
    const auto d = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_e1");
    auto j = nlohmann::json::parse(run("simulate --json --out " + d.string() + " --set simulation.N=" +
                                       std::to_string(N) + " --set simulation.t_end=40")
                                       .out);
    quoted(fixed(j["observer_decay_rate"].get<double>(), 4) + " at N = " + std::to_string(N), "E1 decay");
    std::filesystem::remove_all(d);
  }
  // E5
  for (int c : {1, 2, 3}) {
    auto j = nlohmann::json::parse(
        run("spectrum --json --system closed_loop --set controller.type=paper --set observer.cbar=-4 "
            "--set simulation.N=100 --set plant.c=" +
            std::to_string(c))
            .out);
    quoted("**" + fixed(j["spectral_abscissa"].get<double>(), 4, true) + "**",
           "E5 at c = " + std::to_string(c));
  }
  // E6
  const auto dir = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_e6");
  auto j6 = nlohmann::json::parse(
      run("simulate --json --out " + dir.string() + " --set reference.curve=0,0.3 --set simulation.t_end=40")
          .out);
  quoted(fixed(j6["projection_error"].get<double>(), 3), "E6 projection error");
  quoted(fixed(j6["reference_torque"].get<double>(), 3), "E6 torque");
  std::filesystem::remove_all(dir);
}

TEST(Cli, RunWritesTheReport) {
  const auto dir = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_run");
  std::filesystem::remove_all(dir);
  CliRun r = run("run --json --out " + dir.string() + " --set simulation.t_end=20");
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_LE(j["proof_max_relative_error"].get<double>(), 1e-8);
  EXPECT_LT(j["laws"]["output_feedback"]["spectral_abscissa"].get<double>(), 0.0);
  EXPECT_GT(j["laws"]["paper"]["spectral_abscissa"].get<double>(), 0.0);
  const std::string md = slurp((dir / "report.md").string());
  for (const char* h : {"## Scenario", "## Design", "## The laws compared",
                        "## The controller for the real arm", "## Verification status"})
    EXPECT_NE(md.find(h), std::string::npos) << h;
  // The exported controller (1 kHz, foh) on the scenario's plant: the continuous design's tip angle
  // to 1e-3 of the step; compiled where a C compiler is, running the matrices' recursion.
  EXPECT_LE(j["exported"]["relative_tip_error"].get<double>(), 1e-3);
  EXPECT_LT(j["exported"]["spectral_radius"].get<double>(), 1.0);
  if (j["exported"]["compiled"].get<bool>()) EXPECT_LE(j["exported"]["code_error"].get<double>(), 1e-9);
  for (const char* f : {"timeseries.csv", "gains.csv", "eigenvalues.csv", "kernel_k0.dat", "backbone.dat",
                        "figures.gp", "exported.csv"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  if (std::system("gnuplot --version >/dev/null 2>&1") == 0) {
    for (const char* f : {"tip_angle.png", "observer_error.png", "torque.png", "kernels.png", "gains.png",
                          "eigenvalues.png", "backbone.png", "tip_angle.svg", "arm.gif", "exported.png"})
      EXPECT_GT(std::filesystem::file_size(dir / f), 1000u) << f;
  }
  // Without gnuplot on the PATH: a clear message, and the data still appear.
  std::filesystem::remove_all(dir);
  CliRun np = run("run --out " + dir.string() + " --set simulation.t_end=5");  // baseline with PATH
  ASSERT_EQ(np.code, 0);
  const std::string cmd = std::string("PATH=/nonexistent \"") + HYPERARM_CLI + "\" run --out " +
                          dir.string() + "/nogp --set simulation.t_end=5 >/dev/null 2>" + dir.string() +
                          "/err.txt";
  EXPECT_EQ(WEXITSTATUS(std::system(cmd.c_str())), 0);
  EXPECT_NE(slurp(dir.string() + "/err.txt").find("gnuplot was not found"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "nogp" / "timeseries.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir / "nogp" / "tip_angle.png"));
  std::filesystem::remove_all(dir);
}

TEST(Cli, VerifyQuick) {
  const auto dir = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_verify");
  CliRun r = run("verify --quick --json --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["failed"], 0);
  EXPECT_GE(j["studies"].size(), 20u);
  EXPECT_TRUE(std::filesystem::exists(dir / "summary.md"));
  EXPECT_TRUE(std::filesystem::exists(dir / "marching_manufactured_neumann.csv"));
  // A table opens with its header line; what the study is stands beside it in <id>.json.
  std::ifstream csv(dir / "marching_manufactured_neumann.csv");
  std::string head;
  std::getline(csv, head);
  EXPECT_EQ(head, "grid,h,error,observed_order,expected_order,pass");
  const auto about = nlohmann::json::parse(slurp((dir / "marching_manufactured_neumann.json").string()));
  EXPECT_EQ(about["table"], "marching_manufactured_neumann.csv");
  EXPECT_FALSE(about["criterion"].get<std::string>().empty());
  // One figure of every study, linked from the summary.
  EXPECT_TRUE(std::filesystem::exists(dir / "overview.png"));
  EXPECT_NE(slurp((dir / "summary.md").string()).find("(overview.png)"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(Cli, DefaultScenarioFileIsTheRegistryDefaults) {
  CliRun r = run("keys --toml");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, slurp(std::string(HYPERARM_EXAMPLES) + "/default.toml"))
      << "examples/default.toml must be the output of `hyperarm keys --toml`";
  CliRun keys = run("keys");
  EXPECT_NE(keys.out.find("gains.nodes"), std::string::npos);
  EXPECT_NE(keys.out.find("in [2, 2000]"), std::string::npos);
}

TEST(Cli, AnArmOfDifferentSegments) {
  const auto dir = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_arm");
  std::filesystem::remove_all(dir);
  const std::string cfg = write_temp("arm.toml",
                                     "[simulation]\nt_end = 10.0\nN = 48\n\n"
                                     "[[segment]]\nplant.l = 1.2\nplant.c = 2.0\n\n"
                                     "[[segment]]\n\n"
                                     "[[segment]]\nplant.l = 0.8\ncontroller.cbar = -6.0\n");
  CliRun r = run("simulate --json " + cfg + " --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["segments"], 3);
  ASSERT_EQ(j["per_segment"].size(), 3u);
  EXPECT_EQ(j["config"]["segment[1].plant.l"], 1.2);
  EXPECT_EQ(j["config"]["segment[3].controller.cbar"], -6.0);
  // Segments differ: their runs differ; the backbone ends at the total length's arc.
  EXPECT_NE(j["per_segment"][0]["final_error"], j["per_segment"][1]["final_error"]);
  const std::string sh = slurp((dir / "shapes.csv").string());
  EXPECT_NE(sh.find(",3,3,"), std::string::npos) << "arc length S = 1.2 + 1 + 0.8 at the tip of segment 3";
  // A segment with a bad value names the segment and the field.
  const std::string bad = write_temp("armbad.toml", "[[segment]]\n\n[[segment]]\nplant.a = -1.0\n");
  CliRun b = run("simulate " + bad + " --out " + dir.string());
  EXPECT_EQ(b.code, 2);
  EXPECT_NE(b.err.find("segment[2].plant.a must be > 0"), std::string::npos) << b.err;
  CliRun s =
      run("simulate --out " + dir.string() + " --set simulation.segments=2 --set segment[2].plant.a=-1");
  EXPECT_EQ(s.code, 2);
  EXPECT_NE(s.err.find("segment[2].plant.a must be > 0"), std::string::npos) << s.err;
  // An arm has at most 100 segments however they are given: 101 tables are refused like
  // simulation.segments = 101, and 100 are accepted, and refused by kernel, which designs the
  // top-level segment alone, for what it would not read.
  for (int n : {100, 101, 1000}) {
    std::string many;
    for (int i = 0; i < n; ++i) many += "[[segment]]\n";
    const std::string file = write_temp("many.toml", "[simulation]\nN = 4\n" + many);
    CliRun k = run("kernel " + file);
    EXPECT_EQ(k.code, 2) << n << ": " << k.err;
    if (n <= 100)
      EXPECT_NE(k.err.find("kernel designs the top-level segment alone, and the scenario describes 100 segments"),
                std::string::npos)
          << k.err;
    if (n > 100)
      EXPECT_NE(k.err.find("simulation.segments must be in [1, 100], got " + std::to_string(n)),
                std::string::npos)
          << k.err;
  }
  EXPECT_EQ(run("kernel --set simulation.segments=101").code, 2);
  CliRun k = run("simulate --out " + dir.string() + " --set segment[1].kernel.grid=8");
  EXPECT_EQ(k.code, 2);
  EXPECT_NE(k.err.find("not set per segment"), std::string::npos) << k.err;
  // `run` reports the same arm per segment, and its backbone is the arm's (each segment its own
  // run): the polyline through backbone.dat's first block (t = 0) is 1.2 + 1 + 0.8 long.
  const auto rdir = dir / "report";
  CliRun rr = run("run --json " + cfg + " --out " + rdir.string());
  ASSERT_EQ(rr.code, 0) << rr.err;
  auto rj = nlohmann::json::parse(rr.out);
  ASSERT_EQ(rj["per_segment"].size(), 3u);
  EXPECT_EQ(rj["per_segment"][2]["l"], 0.8);
  // The same runs as `simulate` (same grid, law and times).
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(rj["per_segment"][i]["final_error"].get<double>(),
                j["per_segment"][i]["final_error"].get<double>(),
                1e-9 * j["per_segment"][i]["final_error"].get<double>());
  const std::string md = slurp((rdir / "report.md").string());
  EXPECT_NE(md.find("## The arm, segment by segment"), std::string::npos);
  EXPECT_NE(md.find("| 3 | 0.8 |"), std::string::npos);
  std::istringstream bb(slurp((rdir / "backbone.dat").string()));
  double length = 0, px = 0, py = 0;
  int points = 0;
  for (std::string line; std::getline(bb, line);) {
    if (line.empty() || line[0] == '#') {
      if (points > 0 && line.empty()) break;  // end of the first block
      continue;
    }
    double x = 0, y = 0;
    std::istringstream(line) >> x >> y;
    if (points++ > 0) length += std::hypot(x - px, y - py);
    px = x;
    py = y;
  }
  EXPECT_EQ(points, 3 * 48 + 1);
  EXPECT_NEAR(length, 3.0, 1e-3);  // chords of a gently bent curve: O(h^2) short
  // The tip at t_end (the last point of the last block) is where `simulate` puts it (the last row
  // of shapes.csv): each segment's own profile, not the first one's repeated.
  const std::string bd = slurp((rdir / "backbone.dat").string());
  const auto tail = bd.find_last_not_of('\n');
  const auto line_start = bd.rfind('\n', tail) + 1;
  double bx = 0, by = 0;
  std::istringstream(bd.substr(line_start, tail - line_start + 1)) >> bx >> by;
  const auto sh_tail = sh.find_last_not_of('\n');
  std::string last = sh.substr(sh.rfind('\n', sh_tail) + 1);
  for (char& c : last)
    if (c == ',') c = ' ';
  double st = 0, seg = 0, S = 0, sx = 0, sy = 0;
  std::istringstream(last) >> st >> seg >> S >> sx >> sy;
  ASSERT_DOUBLE_EQ(st, 10.0);
  EXPECT_NEAR(bx, sx, 1e-6);
  EXPECT_NEAR(by, sy, 1e-6);
  std::filesystem::remove_all(dir);
}

TEST(Cli, TruthKeysSetThePlantSimulated) {
  CliRun r = run("spectrum --json --system closed_loop --set simulation.N=48 --set truth.a=1.05");
  ASSERT_EQ(r.code, 0) << r.err;
  // MATH.md section 9: the default design is unstable when a is 5 % above the model.
  EXPECT_GT(nlohmann::json::parse(r.out)["spectral_abscissa"].get<double>(), 0.05);
  // The physical form: EI 5 % up on the default model (EI = 1, I_rho = 1) is a and 1/d 5 % up.
  CliRun p = run("spectrum --json --system closed_loop --set simulation.N=24 --set spectrum.tolerance=0 --set truth.EI=1.05");
  CliRun q =
      run("spectrum --json --system closed_loop --set simulation.N=24 --set spectrum.tolerance=0 --set truth.a=1.05 --set truth.d=" +
          std::to_string(1.0 / 1.05));
  ASSERT_EQ(p.code, 0) << p.err;
  ASSERT_EQ(q.code, 0) << q.err;
  EXPECT_NEAR(nlohmann::json::parse(p.out)["spectral_abscissa"].get<double>(),
              nlohmann::json::parse(q.out)["spectral_abscissa"].get<double>(), 1e-6);
  // One source giving both forms is refused (a later source's form replaces an earlier one's).
  CliRun both = run("spectrum " + write_temp("truthboth.toml", "[truth]\na = 1.05\nEI = 1.05\n"));
  EXPECT_EQ(both.code, 2);
  EXPECT_NE(both.err.find("truth: give either coefficients"), std::string::npos) << both.err;
}

TEST(Cli, RobustnessRadiusMarginsAndMap) {
  const auto dir = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_robust");
  std::filesystem::remove_all(dir);
  CliRun r = run("robustness --json --out " + dir.string() +
                 " --set robustness.N=12 --set robustness.map_points=5 --set robustness.refine=0");
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"radius", "worst_plant", "worst_abscissa", "margins", "evaluations", "wall_time_s"})
    EXPECT_TRUE(j.contains(k)) << k;
  const double radius = j["radius"];
  EXPECT_GT(radius, 0.01);
  EXPECT_LT(radius, 0.05);
  EXPECT_GT(j["worst_abscissa"].get<double>(), 0.0);
  EXPECT_GT(j["compare"]["state_feedback"]["radius"].get<double>(), radius);
  EXPECT_GT(j["compare"]["damper"]["radius"].get<double>(), radius);
  for (const char* p : {"a", "b", "c", "d"}) EXPECT_TRUE(j["margins"].contains(p)) << p;
  // The claimed worst plant is checked by one closed-loop spectrum with the truth.* keys.
  const auto& w = j["worst_plant"];
  std::ostringstream truth;
  truth.precision(17);
  truth << " --set truth.a=" << w["a"].get<double>() << " --set truth.b=" << w["b"].get<double>()
        << " --set truth.c=" << w["c"].get<double>() << " --set truth.d=" << w["d"].get<double>();
  CliRun s = run("spectrum --json --system closed_loop --set simulation.N=12 --set spectrum.tolerance=0" + truth.str());
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_GT(nlohmann::json::parse(s.out)["spectral_abscissa"].get<double>(), 0.0);
  // The map: a header naming the two factors, 5 x 5 points; the summary on disk is the one printed.
  const std::string csv = slurp((dir / "map.csv").string());
  EXPECT_EQ(csv.rfind("a_scale,c_scale,abscissa\n", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 26);
  EXPECT_EQ(nlohmann::json::parse(slurp((dir / "summary.json").string()))["radius"], j["radius"]);
  std::filesystem::remove_all(dir);
}

// The radius on 2N beside the radius on N: a design whose radius's estimated error (a third of its
// change under doubling, finite differences being second order) exceeds robustness.tolerance is
// said to be unresolved (a warning, and refinement.resolved = false); the default design at N = 8
// is resolved. The radius reported is
// never above either grid's: the smaller, or below it their Richardson extrapolation.
TEST(Cli, RobustnessSaysWhetherTheRadiusIsResolved) {
  const auto dir = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_resolved");
  const std::string common = " --set robustness.N=8 --set robustness.map_points=2 --out ";
  CliRun d = run("robustness --json" + common + (dir / "default").string());
  ASSERT_EQ(d.code, 0) << d.err;
  auto dj = nlohmann::json::parse(d.out);
  EXPECT_TRUE(dj["refinement"]["resolved"].get<bool>());
  EXPECT_LE(dj["refinement"]["error_estimate"].get<double>(), 1e-4);  // robustness.tolerance
  EXPECT_NEAR(dj["refinement"]["error_estimate"].get<double>(),
              std::abs(dj["refinement"]["change"].get<double>()) / 3, 1e-15);  // finite differences
  EXPECT_TRUE(dj["warnings"].empty());
  {
    const auto& f = dj["refinement"];
    const double coarse = f["radius_N"], fine = f["radius"], reported = dj["radius"];
    EXPECT_LE(reported, std::min(coarse, fine));
    EXPECT_NEAR(reported, std::min({coarse, fine, fine + (fine - coarse) / 3}), 1e-15);
  }
  // An observer-damped design with steep kernels (C0 = -7.8): the coarse grid flatters it.
  const std::string damped =
      " --set observer.cbar=-1.82 --set observer.theta=0.167 --set observer.C0=-7.8 --set observer.C1=1.88"
      " --set observer.damping=2.48 --set controller.cbar=-9.24 --set controller.damping=0.6";
  CliRun u = run("robustness --json" + damped + common + (dir / "damped").string());
  ASSERT_EQ(u.code, 0) << u.err;
  auto uj = nlohmann::json::parse(u.out);
  EXPECT_FALSE(uj["refinement"]["resolved"].get<bool>());
  EXPECT_GT(std::abs(uj["refinement"]["change"].get<double>()), 1e-3);
  EXPECT_NEAR(uj["refinement"]["change"].get<double>(),
              uj["refinement"]["radius"].get<double>() - uj["refinement"]["radius_N"].get<double>(), 1e-15);
  EXPECT_LE(uj["radius"].get<double>(),
            std::min(uj["refinement"]["radius"].get<double>(), uj["refinement"]["radius_N"].get<double>()));
  ASSERT_EQ(uj["warnings"].size(), 1u);
  EXPECT_NE(uj["warnings"][0].get<std::string>().find("raise robustness.N"), std::string::npos);
  CliRun t = run("robustness" + damped + common + (dir / "damped_text").string());
  EXPECT_NE(t.out.find("not resolved"), std::string::npos) << t.out;
  std::filesystem::remove_all(dir);
}

TEST(Cli, RobustnessBadInput) {
  const std::string out =
      " --out " + (std::filesystem::temp_directory_path() / "hyperarm_robust_bad").string();
  struct Case {
    std::string set, message;
  };
  for (const Case& c : {Case{"robustness.r_max=0", "robustness.r_max must be in (0, 1)"},
                        Case{"robustness.r_max=1", "robustness.r_max must be in (0, 1)"},
                        Case{"robustness.map_x=e", "robustness.map_x"},
                        Case{"robustness.parameters=a,q", "robustness.parameters must be one of"},
                        Case{"robustness.map_points=0", "robustness.map_points"},
                        Case{"robustness.map_y=a", "robustness.map_x and robustness.map_y must differ"}}) {
    CliRun r = run("robustness --set " + c.set + out);
    EXPECT_EQ(r.code, 2) << c.set;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.set << ": " << r.err;
  }
}

TEST(Cli, RobustTuningAndTheShippedRobustDesign) {
  const auto dir = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_robust_tune");
  std::filesystem::remove_all(dir);
  CliRun t =
      run("tune --json --quiet --out " + dir.string() +
          " --set tuning.objective=radius --set robustness.N=8 --set tuning.bounds.controller.damping=[0,3]"
          " --set tuning.max_evaluations=6 --set tuning.algorithm=LN_SBPLX");
  ASSERT_EQ(t.code, 0) << t.err;
  auto tj = nlohmann::json::parse(t.out);
  EXPECT_EQ(tj["objective"], "radius");
  const double tuned = tj["best"]["terms"]["radius"];
  EXPECT_DOUBLE_EQ(tj["best"]["objective"].get<double>(), -tuned);
  EXPECT_GE(tuned, tj["start"]["terms"]["radius"].get<double>());
  // best.toml carries the parameters and the grid: `robustness best.toml` reproduces the radius.
  CliRun r = run("robustness --json " + (dir / "best.toml").string() + " --out " + (dir / "check").string() +
                 " --set robustness.refine=0 --set robustness.map_points=2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(r.out)["radius"].get<double>(), tuned, 1e-12);
  // The shipped robust design: its radius as examples/robust.toml states it (N = 24), far above
  // the default design's, with the nominal decay 0.25.
  CliRun s = run("robustness --json " + std::string(HYPERARM_EXAMPLES) + "/robust.toml --out " +
                 (dir / "shipped").string() + " --set robustness.refine=0 --set robustness.map_points=2");
  ASSERT_EQ(s.code, 0) << s.err;
  auto sj = nlohmann::json::parse(s.out);
  EXPECT_NEAR(sj["radius"].get<double>(), 0.1417, 1e-4);
  EXPECT_NEAR(sj["nominal_abscissa"].get<double>(), -0.25, 1e-6);
  // With the refinement (the default) the command reports the converged radius: 0.14050 by an
  // independent check (finite differences to N = 384 with Richardson, a Legendre Galerkin loop
  // and the lambda = 0 crossing, all agreeing), and says that N = 24 does not resolve it.
  CliRun sr = run("robustness --json " + std::string(HYPERARM_EXAMPLES) + "/robust.toml --out " +
                  (dir / "shipped_refined").string() + " --set robustness.map_points=2");
  ASSERT_EQ(sr.code, 0) << sr.err;
  auto srj = nlohmann::json::parse(sr.out);
  EXPECT_NEAR(srj["radius"].get<double>(), 0.14050, 2e-4);
  EXPECT_FALSE(srj["refinement"]["resolved"].get<bool>());
  EXPECT_EQ(srj["warnings"].size(), 1u);
  // Every command takes it (the spectrum's accuracy aside: its tip-rate loop needs N > 512 for 1e-3).
  for (const std::string cmd : {"kernel", "gains", "spectrum --system closed_loop", "kernel-system"}) {
    const std::string extra = cmd.rfind("spectrum", 0) == 0 ? " --set spectrum.tolerance=0.01" : "";
    EXPECT_EQ(run(cmd + " " + std::string(HYPERARM_EXAMPLES) + "/robust.toml" + extra).code, 0) << cmd;
    EXPECT_EQ(run(cmd + " " + std::string(HYPERARM_EXAMPLES) + "/robust_tip_rate.toml" + extra).code, 0) << cmd;
  }
  // The design with the tip rate: its radius as the file states it, on the spectral loop of degree 12,
  // resolved (degree 24 moves it by less than 1e-3), with the nominal decay above 0.2.
  CliRun tr = run("robustness --json " + std::string(HYPERARM_EXAMPLES) + "/robust_tip_rate.toml --out " +
                  (dir / "tip_rate").string() + " --set robustness.map_points=2");
  ASSERT_EQ(tr.code, 0) << tr.err;
  auto trj = nlohmann::json::parse(tr.out);
  EXPECT_NEAR(trj["radius"].get<double>(), 0.2019, 1e-4);
  EXPECT_GE(trj["radius"].get<double>(), 0.20);
  EXPECT_TRUE(trj["refinement"]["resolved"].get<bool>());
  EXPECT_EQ(trj["discretisation"]["method"], "spectral");
  EXPECT_LE(trj["nominal_abscissa"].get<double>(), -0.2);
  // The worst plant it reports is unstable: one closed-loop spectrum with the truth.* keys.
  const auto& w = trj["worst_plant"];
  std::ostringstream truth;
  truth.precision(17);
  truth << " --set truth.a=" << w["a"].get<double>() << " --set truth.b=" << w["b"].get<double>()
        << " --set truth.c=" << w["c"].get<double>() << " --set truth.d=" << w["d"].get<double>();
  CliRun ws =
      run("spectrum --json --system closed_loop " + std::string(HYPERARM_EXAMPLES) +
          "/robust_tip_rate.toml --set simulation.space=spectral --set simulation.N=12 --set spectrum.tolerance=0" +
          truth.str());  // the robustness analysis's own grid, whatever its accuracy
  ASSERT_EQ(ws.code, 0) << ws.err;
  EXPECT_GT(nlohmann::json::parse(ws.out)["spectral_abscissa"].get<double>(), 0.0);
  std::filesystem::remove_all(dir);
}

// Reliability: requests refused before any work, numbers that are not results, messages in the
// user's fields. Each case: the command, its exit code, a phrase of its message; no output files
// for a refused or failed run.
TEST(Cli, NoSuccessThatIsNotOne) {
  namespace fs = std::filesystem;
  const fs::path out = fs::temp_directory_path() / (std::to_string(::getpid()) + "_reliable");
  const std::string S = " --set simulation.N=32 --set simulation.t_end=2 --out " + out.string();
  struct Case {
    std::string args;
    int code;
    std::string needle;
  };
  for (const Case& c : std::vector<Case>{
           {"simulate" + S + " --set simulation.t_end=1e6 --set simulation.dt=1e-12", 2,
            "steps, above simulation.max_steps"},
           {"simulate" + S + " --set simulation.dt=1e-320", 2,
            "simulation.dt gives t_end / dt = 2 / 1e-320 = inf steps, above simulation.max_steps"},
           {"simulate" + S + " --set simulation.dt=1e-19", 2, "above simulation.max_steps"},
           {"simulate" + S + " --set sensors.noise=1e300", 3, "not finite"},
           // Known invalid before the run: a refusal (2), not a numerical failure (3).
           {"simulate" + S + " --set simulation.scheme=exact --set sensors.noise=1e-3", 2,
            "simulation.scheme = exact needs a linear loop"},
           {"gains --set plant.c=1e308", 3, "(not_finite): the observer gains are not finite"},
           {"kernel --method marching --grid 3", 3, "(inaccurate)"},
           {"kernel --method sparse --grid 2", 3, "(inaccurate)"},
           {"spectrum --set spectrum.N=5", 3, "(unverified)"},
           {"spectrum --system closed_loop --set simulation.N=4", 3, "(unverified)"},
           {"simulate" + S + " --set reference.curve=0,0.3 --set reference.tip_angle=0.5", 2,
            "reference.tip_angle or reference.curve, not both"},
           {"kernel --method exact --set plant.l=1e9", 3, "the closed-form kernel overflows"},
           {"kernel --set plant.l=100", 3, "above kernel.tolerance"},
           {"gains --set plant.a=1e-320", 2, "plant.a = 1e-320 is too small"},
           {"gains --set gains.rule=naive --set gains.nodes=16", 3, "raise gains.nodes"},
           {"spectrum --set spectrum.N=8", 3, "exceeds spectrum.tolerance = 0.001: raise spectrum.N"},
           {"spectrum --system closed_loop --set simulation.N=16", 3, "raise simulation.N"},
           {"kernel /dev/zero", 2, "is not a regular file"},
           {"kernel /nonexistent.toml", 2, "does not exist"},
           {"simulat --out x", 2, "unknown command 'simulat'; did you mean 'simulate'?"},
           {"gains --sampels 5", 2, "unknown option '--sampels' for gains; did you mean '--samples'?"},
           {"gains --set plant.lenght=2", 2, "unknown config key 'plant.lenght' (--set plant.lenght=2); did you mean 'plant.l'?"},
           {"kernel --method marching --grid 32768", 2, "GB, above limits.memory_gb = 16"},
           {"kernel-system --grids 4096", 2, "16785409 unknowns needs about"},
           {"spectrum --system closed_loop --set simulation.N=100000", 2, "order 400004 needs about"},
           {"spectrum --set spectrum.N=4000 --set limits.seconds=10", 2,
            "s on one core, above limits.seconds = 10"},
           {"kernel --method marching --grid 256 --set limits.memory_gb=1e-3", 2,
            "above limits.memory_gb = 0.001"},
           // Campaigns are estimated whole (points x cost / workers) before they start.
           {"sweep --over plant.c=3:3:1 --set limits.seconds=1e-300 --out " + out.string(), 2,
            "above limits.seconds = 1e-300"},
           {"sweep --threads 1 --over simulation.N=100:1600:2 --out " + out.string(), 2,
            "sweep: 2 points of about"},
           {"tune " + std::string(HYPERARM_EXAMPLES) + "/tune.toml --set limits.seconds=1e-300 --out " +
                out.string(),
            2, "evaluations of about"},
           {"robustness --set limits.seconds=1e-300 --out " + out.string(), 2,
            "above limits.seconds = 1e-300"},
           {"robustness --set robustness.map_points=1000 --out " + out.string(), 2, "closed-loop spectra"},
           {"robustness --set robustness.space=spectral --set robustness.N=400 --out " + out.string(), 2,
            "above limits.seconds = 600"},
           // The export's design at its degree, its period scans and margins, and --check's run.
           {"export --set export.degree=400 --set limits.seconds=20 --out " + out.string(), 2,
            "export.degree = 400, simulation.N = 128: the observer's design"},
           {"export --check --set simulation.t_end=1e5 --set limits.seconds=100 --out " + out.string(), 2,
            "export --check, simulation.t_end = 100000 s at export.sample_period = 0.001"},
           {"export --check --set export.sample_period=1e-8 --out " + out.string(), 2,
            "samples of a plant of 514 states needs about"},
       }) {
    fs::remove_all(out);
    CliRun r = run(c.args);
    EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.err;
    EXPECT_NE((r.out + r.err).find(c.needle), std::string::npos) << c.args << "\n" << r.out << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << c.args;
    EXPECT_FALSE(fs::exists(out / "summary.json")) << c.args;
  }
  // A huge output interval records the first and the last state, not every step; the temporary
  // file of a writer that was killed (pid 2^22 + 1 is above Linux's pid_max) is cleared away.
  fs::create_directories(out);
  std::ofstream(out / ".timeseries.csv.tmp.4194305") << "torn";
  ASSERT_EQ(run("simulate" + S + " --set simulation.output_interval=1e10").code, 0);
  EXPECT_FALSE(fs::exists(out / ".timeseries.csv.tmp.4194305"));
  // summary.json is the manifest, written last: it lists the files of its own run.
  EXPECT_EQ(nlohmann::json::parse(slurp((out / "summary.json").string()))["files"],
            nlohmann::json::array({"timeseries.csv", "shapes.csv"}));
  EXPECT_EQ(lines_of(slurp((out / "timeseries.csv").string())), 3u);
  // tuning.max_time_s holds inside an evaluation: one run of this horizon takes about 3 s here
  // (more under the sanitizers), the search stops at 1 s.
  CliRun slow = run("tune --json --quiet --set tuning.bounds.controller.cbar=[-8,-1] --set tuning.t_end=12000"
                    " --set tuning.max_time_s=1 --set simulation.scheme=crank_nicolson --out " + out.string());
  ASSERT_FALSE(slow.out.empty()) << slow.err;
  EXPECT_LT(nlohmann::json::parse(slow.out)["wall_time_s"].get<double>(), 2.0);
  // A tip that starts at its reference has nothing to overshoot (not 1e16).
  CliRun tip = run("simulate --json" + S + " --set reference.tip_angle=0.3");
  ASSERT_EQ(tip.code, 0) << tip.err;
  EXPECT_EQ(nlohmann::json::parse(tip.out)["overshoot"].get<double>(), 0.0);
  fs::remove_all(out);
}

namespace {
namespace fs = std::filesystem;

// Starts the command line in the background (stdout and stderr discarded) and returns its pid.
pid_t start(const std::string& args) {
  const std::string cmd = std::string("exec \"") + HYPERARM_CLI + "\" " + args + " >/dev/null 2>&1";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

int exit_code(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  // Killed by the signal (it came before the handlers were installed): 128 + signal, as a shell says.
  return WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
}

// Names in `dir` that an interrupted writer must not leave: temporaries and gnuplot's private directory.
std::vector<std::string> leftovers(const fs::path& dir) {
  std::vector<std::string> v;
  if (!fs::exists(dir)) return v;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.find(".tmp") != std::string::npos) v.push_back(n);
  }
  return v;
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}
}  // namespace

// SIGINT at any moment of `simulate --out`: exit 130 (or 0 when it had finished), no temporary
// left, and a summary.json only beside the complete files of its own run.
TEST(Cli, SimulateInterruptedAtAnyMoment) {
  const fs::path out = fs::temp_directory_path() / (std::to_string(::getpid()) + "_sigint_simulate");
  const std::string args = "simulate --set simulation.N=64 --set simulation.t_end=40 --set simulation.dt=0.002 "
                           "--set simulation.output_interval=0.002 --out " + out.string();
  fs::remove_all(out);
  ASSERT_EQ(run(args).code, 0);  // an earlier run's set is in the directory
  const std::string complete = slurp((out / "timeseries.csv").string());
  int interrupted = 0;
  for (int ms : {30, 150, 400, 700, 900, 1000, 1100, 1200, 1400}) {
    const pid_t pid = start(args);
    std::this_thread::sleep_for(std::chrono::milliseconds(ms));
    ::kill(pid, SIGINT);
    const int code = exit_code(pid);
    EXPECT_TRUE(code == 130 || code == 0) << ms << " ms: exit " << code;
    interrupted += code == 130;
    EXPECT_TRUE(leftovers(out).empty()) << ms << " ms: " << leftovers(out).front();
    if (fs::exists(out / "summary.json")) {
      const auto j = nlohmann::json::parse(slurp((out / "summary.json").string()));
      for (const auto& f : j["files"]) EXPECT_TRUE(fs::exists(out / f.get<std::string>())) << ms << " ms";
      EXPECT_EQ(slurp((out / "timeseries.csv").string()), complete) << ms << " ms";
    }
  }
  EXPECT_GE(interrupted, 3);
  fs::remove_all(out);
}

// Every long-running command stops within 2 s of SIGINT or SIGTERM, whatever it is inside (a
// lattice, a dense eigenproblem, time steps, an NLopt run, a sweep point, a robust radius, the
// report), at a random moment: exit 130, no temporary or lock left, and a campaign's summary says
// interrupted (its finished rows kept). Under the sanitizers too (CI runs the cli tests there).
TEST(Cli, EveryLongCommandStopsSoonAfterASignal) {
  const fs::path out = fs::temp_directory_path() / (std::to_string(::getpid()) + "_signals");
  const std::string big = " --set limits.seconds=1e9 --set limits.memory_gb=64";
  const std::string robust_cost =
      " --set tuning.robust=mean --set tuning.scale_a=0.9,1.1 --set tuning.N=2000";
  const std::string tune = "tune " + std::string(HYPERARM_EXAMPLES) + "/tune.toml --quiet" + robust_cost;
  struct Case {
    std::string args;
    bool campaign;
  };
  const std::vector<Case> cases = {
      {"kernel --method marching --grid 8192" + big, false},
      {"spectrum --set spectrum.N=3000" + big, false},
      {"simulate --set simulation.N=4000 --set simulation.t_end=2000 --out " + out.string() + big, false},
      {tune + " --out " + out.string() + big, false},
      {tune + " --set tuning.starts=4 --set tuning.threads=2 --out " + out.string() + big, true},
      {"robustness --set robustness.N=120 --out " + out.string() + big, false},
      {"sweep --set simulation.N=1600 --threads 1 --over plant.c=3:3:1 --out " + out.string() + big, true},
      {"run --set simulation.N=2000 --set simulation.t_end=200 --out " + out.string() + big, false},
  };
  // The bound scales for slow builds, as the probe's do (CI's sanitizer run sets
  // HYPERARM_TIME_FACTOR=10): a stop waits for the evaluation under way, ten times slower there.
  const char* factor = std::getenv("HYPERARM_TIME_FACTOR");
  const double slow = factor ? std::max(1.0, std::atof(factor)) : 1.0;
  std::mt19937 rng(20261218);
  int k = 0;
  for (const Case& c : cases) {
    fs::remove_all(out);
    const int ms = std::uniform_int_distribution<int>(300, 1500)(rng);
    const int sig = k++ % 2 ? SIGTERM : SIGINT;
    const pid_t pid = start(c.args);
    std::this_thread::sleep_for(std::chrono::milliseconds(ms));
    const auto t0 = std::chrono::steady_clock::now();
    ::kill(pid, sig);
    const int code = exit_code(pid);
    const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(code, 130) << c.args << " (signal " << sig << " after " << ms << " ms)";
    EXPECT_LE(waited, 2.0 * slow) << c.args;
    EXPECT_TRUE(leftovers(out).empty()) << c.args << ": " << leftovers(out).front();
    EXPECT_FALSE(fs::exists(out / ".hyperarm.lock")) << c.args;
    if (c.campaign) {
      ASSERT_TRUE(fs::exists(out / "summary.json")) << c.args;
      EXPECT_EQ(nlohmann::json::parse(slurp((out / "summary.json").string()))["status"], "interrupted")
          << c.args;
    }
  }
  fs::remove_all(out);
}

// SIGINT while `run` draws its figures: exit 130, gnuplot's private directory gone, and no figure
// under its final name that is not whole (PNG ends with its IEND chunk, SVG with </svg>, GIF with
// its trailer byte).
TEST(Cli, RunInterruptedDuringTheFigures) {
  const fs::path out = fs::temp_directory_path() / (std::to_string(::getpid()) + "_sigint_run");
  fs::remove_all(out);
  const pid_t pid = start("run --out " + out.string());
  bool drawing = false;
  for (int k = 0; k < 30000 && !drawing; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (fs::exists(out))
      for (const auto& e : fs::directory_iterator(out))
        drawing |= e.path().filename().string().rfind(".gnuplot.tmp", 0) == 0;
  }
  ASSERT_TRUE(drawing) << "the figures never started";
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ::kill(pid, SIGINT);
  EXPECT_EQ(exit_code(pid), 130);
  EXPECT_TRUE(leftovers(out).empty()) << leftovers(out).front();
  for (const auto& e : fs::directory_iterator(out)) {
    const std::string name = e.path().filename().string(), body = slurp(e.path().string());
    if (ends_with(name, ".png")) {
      ASSERT_GE(body.size(), 8u) << name;
      EXPECT_EQ(body.substr(body.size() - 8, 4), "IEND") << name;
    }
    if (ends_with(name, ".svg")) EXPECT_NE(body.rfind("</svg>"), std::string::npos) << name;
    if (ends_with(name, ".gif")) EXPECT_EQ(body.back(), '\x3b') << name;
  }
  fs::remove_all(out);
}

// `hyperarm export`: the C99 controller, its matrices and margins; the generated code compiles
// with every warning an error (gcc, and clang where installed); bad periods and orders refused.
TEST(Cli, ExportWritesACompilableController) {
  const auto dir = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_export");
  std::filesystem::remove_all(dir);
  CliRun r = run("export --json --check --out " + dir.string() +
                 " --set simulation.N=32 --set export.order=12 --set simulation.t_end=5");
  ASSERT_EQ(r.code, 3) << r.err;  // the check fails (below); every file is written
  for (const char* f : {"hyperarm_controller.h", "hyperarm_controller.c", "controller.json", "summary.json"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  const auto c = nlohmann::json::parse(slurp((dir / "controller.json").string()));
  const auto& s = c["segments"][0];
  EXPECT_EQ(s["order"], 12 + 2);  // foh: the observer's 12 states and the last two readings
  EXPECT_EQ(s["A"].size(), 14u);
  EXPECT_EQ(s["B"][0].size(), 3u);  // y0, yl and the applied torque
  EXPECT_EQ(c["config"]["simulation.N"], 32);
  const double rho = s["spectral_radius"].get<double>(), T = c["sample_period"].get<double>();
  EXPECT_LT(rho, 1.0);
  EXPECT_GT(s["largest_stable_period"].get<double>(), T);
  // --check: the compiled code ran the matrices' recursion; the reduced controller (12 of the
  // observer's 26 states) is off the continuous design by more than the tolerance: said, exit 3.
  const auto summary = nlohmann::json::parse(slurp((dir / "summary.json").string()));
  const auto& check = summary["per_segment"][0]["check"];
  EXPECT_LE(check["code_error"].get<double>(), 1e-9 * check["tip_step"].get<double>());
  EXPECT_EQ(check["samples"], 5001);
  EXPECT_FALSE(check["passed"].get<bool>());
  EXPECT_GT(check["relative_tip_error"].get<double>(), 1e-3);
  EXPECT_NE(summary["message"].get<std::string>().find("the tip angle is"), std::string::npos);
  CliRun full = run("export --check --out " + dir.string() + " --set simulation.t_end=5");
  EXPECT_EQ(full.code, 0) << full.err;
  EXPECT_NE(full.out.find("(passed)"), std::string::npos) << full.out;
  for (const char* compiler : {"cc", "clang"}) {
    if (std::system((std::string(compiler) + " --version > /dev/null 2>&1").c_str()) != 0) continue;
    const std::string cmd = std::string(compiler) + " -std=c99 -Wall -Wextra -Werror -pedantic -c -o " +
                            (dir / "c.o").string() + " " + (dir / "hyperarm_controller.c").string();
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  // Just above the first stable interval (the first unstable period of a fine scan from its end,
  // on the same design built here): refused, naming the interval's end.
  hyperarm::SegmentSpec spec;
  spec.N = 32;
  hyperarm::ExportOptions o;
  o.order = 12;
  const hyperarm::ClosedLoop loop(spec);
  double too_long = s["largest_stable_period"].get<double>();
  while (hyperarm::sampled_radius_at(loop, o, too_long) < 1.0) too_long *= 1.001;
  std::ostringstream period;
  period << std::setprecision(17) << too_long;
  CliRun bad = run("export --out " + dir.string() +
                   " --set simulation.N=32 --set export.order=12 --set export.sample_period=" + period.str());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("is unstable"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("the first stable interval of periods ends at"), std::string::npos) << bad.err;
  CliRun big = run("export --out " + dir.string() + " --set export.degree=0 --set simulation.N=32 --set export.order=67");
  EXPECT_EQ(big.code, 2);
  EXPECT_NE(big.err.find("export.order must be at most the observer's 66 states"), std::string::npos)
      << big.err;
  CliRun state =
      run("export --out " + dir.string() + " --set simulation.N=32 --set controller.type=state_feedback");
  EXPECT_EQ(state.code, 3);
  EXPECT_NE((state.out + state.err).find("true state"), std::string::npos) << state.out << state.err;
  EXPECT_EQ(nlohmann::json::parse(slurp((dir / "controller.json").string()))["segments"][0]["order"],
            28);  // the last export's (the default, --check above) kept
  std::filesystem::remove_all(dir);
}

// A table path thousands of levels deep (a 40 KB file, and a 400 KB one) is refused naming its
// line, before the parser's or the flattening's recursion could exhaust the stack; the deepest
// real key still loads.
TEST(Cli, ADeeplyNestedTableIsRefusedNotACrash) {
  const fs::path dir = fs::temp_directory_path() / ("hyperarm_deep_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (int levels : {17, 20000, 200000}) {
    std::string header = "[a";
    for (int k = 1; k < levels; ++k) header += ".a";
    std::ofstream(dir / "deep.toml") << "# deep\n" << header << "]\nx = 1\n";
    const CliRun r = run("gains " + (dir / "deep.toml").string());
    EXPECT_EQ(r.code, 2) << levels << ": " << r.err;
    EXPECT_NE(r.err.find("line 2: a key or table nested deeper than 16 levels"), std::string::npos) << r.err;
  }
  std::ofstream(dir / "ok.toml") << "[plant]\nc = 2.5\n[[segment]]\n[segment.plant]\nc = 2\n";
  const CliRun ok = run("simulate " + (dir / "ok.toml").string() + " --set simulation.t_end=0.01 --out " +
                        (dir / "out").string());
  EXPECT_EQ(ok.code, 0) << ok.err;
  fs::remove_all(dir);
}

// The default export (no torque limit) is a success with no null anywhere: tau_max is absent
// unless set, and controller.json carries foh's first-sample correction x0_input.
TEST(Cli, TheDefaultExportCarriesNoNull) {
  const fs::path dir = fs::temp_directory_path() / ("hyperarm_export_null_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const CliRun r = run("export --json --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::function<bool(const nlohmann::json&)> has_null = [&](const nlohmann::json& j) {
    if (j.is_null()) return true;
    if (j.is_structured())
      for (const auto& v : j) if (has_null(v)) return true;
    return false;
  };
  const nlohmann::json out = nlohmann::json::parse(r.out);
  const nlohmann::json controller = nlohmann::json::parse(slurp((dir / "controller.json").string()));
  EXPECT_FALSE(has_null(out));
  EXPECT_FALSE(has_null(controller));
  EXPECT_FALSE(has_null(nlohmann::json::parse(slurp((dir / "summary.json").string()))));
  EXPECT_FALSE(controller["segments"][0].contains("tau_max"));
  EXPECT_TRUE(controller["segments"][0].contains("x0_input"));
  fs::remove_all(dir);
}
