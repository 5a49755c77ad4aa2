// The command line on the rod: `simulate --set plant.model=rod` writes the rod's record, a lost
// rod is a numerical failure naming the key and the time, bad rod keys are refused by name.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "cli_run.hpp"
#include "hyperarm/coupled.hpp"

namespace {

const std::string kSmall =
    " --set plant.model=rod --set reference.tip_angle=0.02 --set initial.offset=0.01 --set initial.bend=0.02"
    " --set simulation.t_end=20 --set rod.elements=20";

TEST(CliRod, SimulateOnTheRodWritesItsRecord) {
  const auto dir = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_rodsim");
  std::filesystem::remove_all(dir);
  CliRun r = run("simulate --json --out " + dir.string() + kSmall +
                 " --set rod.actuator=cables --set rod.cable_pretension=50 --set rod.cable_offset=0.02");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp((dir / "summary.json").string()));
  ASSERT_TRUE(j.contains("rod")) << j.dump();
  EXPECT_EQ(j["rod"][0]["slack_samples"], 0);
  const double largest = j["rod"][0]["largest_angle"].get<double>();  // 0.33 rad in the transient
  EXPECT_GT(largest, 0.02);
  EXPECT_LT(largest, 1.0);
  // ||q - q^r|| at 20 s: 2.0e-3 through the cables (whose 100 N compress the backbone), 8.4e-4 with
  // the couple, 7.3e-4 on the linear model (measured).
  EXPECT_LT(j["final_error"].get<double>(), 0.2 * 0.02);
  EXPECT_EQ(j["config"]["plant.model"], "rod");
  const std::string csv = slurp((dir / "rod.csv").string());
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t,energy_1,tension_a_1,tension_b_1");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 20 / 0.05 + 1);  // every output_interval
  std::filesystem::remove_all(dir);
}

TEST(CliRod, ATaperedSegmentRunsOnItsTaperedRod) {
  // examples/tapered.toml at a tenth of its set point on the rod: its profiles reach the rod (the
  // run settles at the set point the tapered design holds).
  const auto dir = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_rodtaper");
  std::filesystem::remove_all(dir);
  CliRun r = run("simulate " + std::string(HYPERARM_EXAMPLES) + "/tapered.toml --json --out " + dir.string() +
                 " --set plant.model=rod --set reference.tip_angle=0.02 --set initial.offset=0.01"
                 " --set initial.bend=0.02 --set simulation.t_end=30");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp((dir / "summary.json").string()));
  EXPECT_EQ(j["config"]["taper.law"], "cone");
  ASSERT_TRUE(j.contains("rod")) << j.dump();
  EXPECT_LT(j["final_error"].get<double>(), 0.05 * 0.02);  // 1.5e-4 at 30 s (measured)
  std::filesystem::remove_all(dir);
}

TEST(CliRod, ALostRodIsANumericalFailureAndBadKeysAreRefused) {
  const auto dir = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_rodlost");
  CliRun lost = run("simulate --out " + dir.string() + " --set plant.model=rod --set rod.angle_limit=1");
  EXPECT_EQ(lost.code, 3) << lost.err;
  EXPECT_NE((lost.out + lost.err).find("rod.angle_limit = 1 rad at t = "), std::string::npos) << lost.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "summary.json"));
  struct Bad {
    std::string set, needle;
  };
  for (const Bad& b :
       std::vector<Bad>{{"--set plant.model=cosserat", "plant.model must be one of"},
                        {"--set rod.mass_ratio=0", "rod.mass_ratio must be > 0"},
                        {"--set rod.elements=1", "rod.elements must be"},
                        {"--set rod.cable_pretension=5 --set rod.cable_max_tension=1",
                         "rod.cable_max_tension must be >= rod.cable_pretension"},
                        {"--set plant.model=rod --set simulation.scheme=exact",
                         "simulation.scheme = exact needs the linear plant"},
                        {"--set plant.model=rod --set rod.substeps=0", "rod.substeps must be"}}) {
    CliRun r = run("simulate --out " + dir.string() + " " + b.set);
    EXPECT_EQ(r.code, 2) << b.set << "\n" << r.err;
    EXPECT_NE(r.err.find(b.needle), std::string::npos) << b.set << "\nstderr: " << r.err;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace

namespace {

TEST(CliRod, RodValidityWritesItsSweepsAndSummary) {
  const auto dir = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_rodval");
  std::filesystem::remove_all(dir);
  CliRun r = run("rod-validity --json --out " + dir.string() +
                 " --set validity.amplitudes=[0.01,0.2] --set validity.mass_ratios=[0.001] --set "
                 "validity.gravities=[0,0.3] --set validity.dt=0.004 --set validity.elements=40 --compare " +
                 std::string(HYPERARM_EXAMPLES) + "/robust_tip_rate.toml");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["designs"].contains("default scenario")) << r.out;
  ASSERT_TRUE(j["designs"].contains("robust_tip_rate.toml")) << r.out;
  const auto& d = j["designs"]["default scenario"];
  EXPECT_EQ(d["amplitude_kept"], 0.01);
  EXPECT_EQ(d["amplitude_lost"], 0.2);
  EXPECT_EQ(d["amplitude"].size(), 2u);
  const std::string csv = slurp((dir / "validity_amplitude.csv").string());
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "value,keeps_1,tip_error_1,largest_angle_1,held_1,keeps_2,tip_error_2,largest_angle_2,held_2");
  for (const char* f : {"validity_mass_ratio.csv", "validity_gravity.csv", "validity.gp", "summary.json"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  CliRun bad = run("rod-validity --out " + dir.string() + " --set validity.amplitudes=[]");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("validity.amplitudes must list at least one value"), std::string::npos) << bad.err;
  std::filesystem::remove_all(dir);
}

}  // namespace

namespace {

TEST(CliEquilibrium, TheSetPointsEquilibriumBesideTheLinearReference) {
  // The default segment at 0.05 rad: three branches, the principal one's base angle and torque
  // against the pendulum's first integral (q'^2 / 2 - (c / a) cos q constant along the shape; at the
  // tip q' = d tau), the shape written; the default 0.2 rad beyond the principal branch's folds.
  const auto dir = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_equilibrium");
  std::filesystem::remove_all(dir);
  CliRun r = run("equilibrium --json --set reference.tip_angle=0.05 --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& e = j["equilibrium"];
  EXPECT_TRUE(e["principal"].get<bool>());
  EXPECT_EQ(e["branches"].size(), 3U);
  const double base = e["base_angle"].get<double>(), tau = e["torque"].get<double>();
  EXPECT_NEAR(0.5 * tau * tau - 3.0 * std::cos(0.05), -3.0 * std::cos(base), 1e-9);
  EXPECT_LT(e["reachable_high"].get<double>(), 0.2);
  EXPECT_TRUE(j.contains("linear_reference"));
  const std::string csv = slurp((dir / "equilibrium.csv").string());
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "s,q,q_s,q_linear");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 129);
  // A tapered segment: the linear reference's shape (from the taper's map) ends at the set point,
  // as the nonlinear shape does.
  CliRun tapered = run("equilibrium " + std::string(HYPERARM_EXAMPLES) +
                       "/tapered.toml --set reference.tip_angle=0.05 --out " + dir.string());
  ASSERT_EQ(tapered.code, 0) << tapered.err;
  const std::string rows = slurp((dir / "equilibrium.csv").string());
  const std::string last = rows.substr(rows.rfind('\n', rows.size() - 2) + 1);
  const std::vector<double> cells = [&] {
    std::vector<double> v;
    std::stringstream ss(last);
    for (std::string c; std::getline(ss, c, ',');) v.push_back(std::stod(c));
    return v;
  }();
  ASSERT_EQ(cells.size(), 4U) << last;
  EXPECT_NEAR(cells[1], 0.05, 1e-10);
  EXPECT_NEAR(cells[3], 0.05, 1e-10);
  CliRun beyond = run("equilibrium");
  ASSERT_EQ(beyond.code, 0) << beyond.err;
  EXPECT_NE(beyond.out.find("beyond the principal one's folds"), std::string::npos) << beyond.out;
  std::filesystem::remove_all(dir);
}

TEST(CliEquilibrium, TheWeightOfTheSineGordonPlantBendsTheEquilibrium) {
  // rod.gravity on the sine-Gordon plant (rho_A g / I_rho = mass_ratio g / l^2 = 0.3 across the
  // segment): the written shape balances the moments about the pin, a q'(l) = -c int sin q -
  // w int (l - s) sin(phi - q) ds (Simpson's rule on the 129 rows), and the weightless one does not.
  const auto dir =
      std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_equilibrium_weight");
  std::filesystem::remove_all(dir);
  CliRun r =
      run("equilibrium --json --set plant.model=sine_gordon --set rod.gravity=300 "
          "--set reference.tip_angle=0.05 --out " +
          dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const double w = j["weight"]["per_inertia"].get<double>(), phi = j["weight"]["angle"].get<double>();
  EXPECT_NEAR(w, 0.3, 1e-15);
  std::stringstream csv(slurp((dir / "equilibrium.csv").string()));
  std::string line;
  std::getline(csv, line);
  std::vector<double> s, q, qs;
  for (double a, b, c, d;
       std::getline(csv, line) && std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &a, &b, &c, &d) == 4;)
    s.push_back(a), q.push_back(b), qs.push_back(c);
  ASSERT_EQ(s.size(), 129U);
  const auto simpson = [&](const auto& f) {
    double sum = f(0) + f(128);
    for (int k = 1; k < 128; ++k) sum += (k % 2 ? 4.0 : 2.0) * f(k);
    return sum * (s[1] - s[0]) / 3.0;
  };
  const auto balance = [&](double weight) {
    return qs.back() + 3.0 * simpson([&](int k) { return std::sin(q[k]); }) +
           weight * simpson([&](int k) { return (1.0 - s[k]) * std::sin(phi - q[k]); });
  };
  EXPECT_NEAR(balance(w), 0.0, 1e-8);
  EXPECT_GT(std::abs(balance(0.0)), 1e-3);
  CliRun text =
      run("equilibrium --set plant.model=sine_gordon --set rod.gravity=300 --set reference.tip_angle=0.05");
  EXPECT_NE(text.out.find("and gravity's moment"), std::string::npos) << text.out;
  std::filesystem::remove_all(dir);
}

TEST(CliEquilibrium, AnUnreachableSetPointAndBadKeysAreRefused) {
  const auto dir = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_equilibrium_bad");
  std::filesystem::remove_all(dir);
  CliRun r = run("equilibrium --set plant.c=0 --set reference.tip_angle=4 --out " + dir.string());
  EXPECT_EQ(r.code, 3);
  EXPECT_NE((r.out + r.err).find("reference.tip_angle = 4 has no equilibrium"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "summary.json"));
  // controller.branch picks the branch a design would use (the elliptic closed form's tip from it
  // is checked in tests/test_equilibrium.cpp); without linearise = equilibrium it is refused.
  CliRun branch =
      run("equilibrium --json --set controller.linearise=equilibrium --set reference.tip_angle=0.05"
          " --set controller.branch=1.3");
  ASSERT_EQ(branch.code, 0) << branch.err;
  const auto chosen = nlohmann::json::parse(branch.out)["equilibrium"];
  EXPECT_FALSE(chosen["principal"].get<bool>());
  for (const auto& b : chosen["branches"])  // the nearest of the branches through 0.05 rad
    EXPECT_LE(std::abs(chosen["base_angle"].get<double>() - 1.3),
              std::abs(b["base_angle"].get<double>() - 1.3));
  CliRun alone = run("equilibrium --set controller.branch=1.3");
  EXPECT_EQ(alone.code, 2);
  EXPECT_NE(alone.err.find("controller.branch"), std::string::npos) << alone.err;
  CliRun bad = run("equilibrium --set equilibrium.scan=2");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("equilibrium.scan must be"), std::string::npos) << bad.err;
  std::filesystem::remove_all(dir);
}

TEST(CliSetPoints, TheFixedDesignBesideTheLinearisedOne) {
  // On the sine-Gordon plant (spectral, degree 24): at 0.05 rad the fixed design's steady tip misses
  // by millirad and the linearised one's does not; at 0.2 rad the fixed design's steady state is
  // unstable while the linearised one keeps the target decay b / 2. Both rows per set point, the CSV.
  const auto dir = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_set_points");
  std::filesystem::remove_all(dir);
  CliRun r =
      run("set-points --json --set simulation.space=spectral --set simulation.N=24"
          " --set set_points.tips=[0.05,0.2] --set set_points.check=steady_state --out " +
          dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["target_decay"].get<double>(), 0.25, 1e-12);
  const auto& rows = j["rows"];
  ASSERT_EQ(rows.size(), 4U);
  EXPECT_EQ(rows[0]["design"], "none");
  EXPECT_EQ(rows[1]["design"], "equilibrium");
  EXPECT_GT(std::abs(rows[0]["tip_error"].get<double>()), 1e-3);
  EXPECT_LT(std::abs(rows[1]["tip_error"].get<double>()), 1e-9);
  EXPECT_LT(rows[2]["decay_rate"].get<double>(), 0.0);
  EXPECT_NEAR(rows[3]["decay_kept"].get<double>(), 1.0, 1e-6);
  EXPECT_EQ(j["reach"]["none"].get<double>(), -1.0);
  EXPECT_EQ(j["reach"]["equilibrium"].get<double>(), 0.2);
  const std::string csv = slurp((dir / "set_points.csv").string());
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 4);
  // The same design from simulate: the sine-Gordon plant stepped to the set point, held by the
  // equilibrium's torque.
  CliRun sim =
      run("simulate --json --set plant.model=sine_gordon --set controller.linearise=equilibrium"
          " --set reference.tip_angle=0.05 --set simulation.t_end=60 --out " +
          dir.string());
  ASSERT_EQ(sim.code, 0) << sim.err;
  const auto s = nlohmann::json::parse(sim.out);
  EXPECT_LT(s["final_error"].get<double>(), 1e-5);
  CliRun eq = run("equilibrium --json --set reference.tip_angle=0.05");
  ASSERT_EQ(eq.code, 0) << eq.err;
  EXPECT_NEAR(s["reference_torque"].get<double>(),
              nlohmann::json::parse(eq.out)["equilibrium"]["torque"].get<double>(), 1e-14);
  std::filesystem::remove_all(dir);
}

// `export --check` on the sine-Gordon plant: the linearised design's controller also runs on the
// nonlinear plant and ends at its set point (passed); the fixed design's ends millirad off it
// (exit 3, the clause naming the set point).
TEST(CliSetPoints, TheExportCheckRunsOnTheNonlinearPlant) {
  const auto dir = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_export_sg");
  const std::string base =
      "export --json --check --set plant.model=sine_gordon --set reference.tip_angle=0.05"
      " --set simulation.N=32 --out " +
      dir.string();
  for (const std::string how : {"equilibrium", "none"}) {
    std::filesystem::remove_all(dir);
    CliRun r = run(base + " --set controller.linearise=" + how);
    ASSERT_EQ(r.code, how == "none" ? 3 : 0) << r.err;
    const auto summary = nlohmann::json::parse(slurp((dir / "summary.json").string()));
    const auto& check = summary["per_segment"][0]["check"];
    EXPECT_EQ(check["nonlinear_plant"], "sine_gordon finite_difference N = 256");
    const double miss = std::abs(check["nonlinear_tip_error"].get<double>());
    if (how == "none") {
      EXPECT_GT(miss, 4e-3);
      EXPECT_NE(summary["message"].get<std::string>().find("off the set point 0.05"), std::string::npos);
    } else {
      EXPECT_LT(miss, 1e-3 * check["tip_step"].get<double>());
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(CliSetPoints, BadSetPointsAreRefusedByName) {
  CliRun empty = run("set-points --set set_points.tips=[]");
  EXPECT_EQ(empty.code, 2);
  EXPECT_NE(empty.err.find("set_points.tips"), std::string::npos) << empty.err;
  CliRun rod = run("set-points --set plant.model=rod");
  EXPECT_EQ(rod.code, 2);
  EXPECT_NE(rod.err.find("plant.model"), std::string::npos) << rod.err;
  CliRun far =
      run("simulate --set plant.model=sine_gordon --set controller.linearise=equilibrium"
          " --set reference.tip_angle=5 --out " +
          (std::filesystem::temp_directory_path() / "hyperarm_far").string());
  EXPECT_EQ(far.code, 3);
  EXPECT_NE((far.out + far.err).find("reference.tip_angle = 5 has no equilibrium"), std::string::npos)
      << far.err;
}

TEST(CliSchedule, ARampAlongThePathAndOneTooFast) {
  // A segment with c = 1 from 0 to 0.5 rad by three designs: at the rule's rate the tip ends at the
  // last set point within the lag allowed; 16 times faster the run is written, unverified (exit 3),
  // naming schedule.rate.
  const auto dir = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_schedule");
  std::filesystem::remove_all(dir);
  const std::string base =
      "schedule --json --set plant.model=sine_gordon --set plant.c=1 --set simulation.space=spectral"
      " --set simulation.N=16 --set simulation.dt=0.05 --set schedule.tips=[0,0.25,0.5]"
      " --set schedule.lag=0.05 --set initial.offset=0 --set initial.bend=0";
  CliRun probe = run(base + " --set simulation.t_end=0.1 --set schedule.rate=1 --out " + dir.string());
  ASSERT_EQ(probe.code, 3) << probe.err;
  const double rule = nlohmann::json::parse(probe.out)["schedule"]["rule_rate"].get<double>();
  ASSERT_GT(rule, 0.0);
  const double T = 0.5 / rule + 40.0;
  CliRun slow = run(base + " --set simulation.t_end=" + std::to_string(T) +
                    " --set schedule.rate=" + std::to_string(rule * 0.999) + " --out " + dir.string());
  ASSERT_EQ(slow.code, 0) << slow.err << slow.out.substr(0, 300);
  const auto j = nlohmann::json::parse(slow.out)["schedule"];
  EXPECT_LE(j["max_lag"].get<double>(), 0.05);
  EXPECT_LE(std::abs(j["final_tip_error"].get<double>()), 1e-3);
  const std::string csv = slurp((dir / "schedule.csv").string());
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t,set_point,tip,tau");
  CliRun fast = run(base + " --set simulation.t_end=60 --set schedule.rate=" + std::to_string(16 * rule) +
                    " --out " + dir.string());
  EXPECT_EQ(fast.code, 3);
  EXPECT_NE(fast.out.find("schedule.rate"), std::string::npos) << fast.out.substr(0, 300);
  CliRun past =
      run("schedule --set plant.model=sine_gordon --set schedule.tips=[0,0.1] --out " + dir.string());
  EXPECT_EQ(past.code, 3);
  EXPECT_NE((past.out + past.err).find("schedule.tips[1] = 0.1"), std::string::npos) << past.out;
  // By the base angle the default segment's path passes the fold the tips cannot: its CSV carries
  // the base angle, its text the tip's set points.
  CliRun by_base =
      run("schedule --json --set plant.model=sine_gordon --set simulation.space=spectral"
          " --set simulation.N=16 --set simulation.dt=0.05 --set simulation.t_end=1"
          " --set schedule.base_angles=[0,-0.5,-1] --out " +
          dir.string());
  ASSERT_EQ(by_base.code, 0) << by_base.err << by_base.out.substr(0, 300);
  const std::string base_csv = slurp((dir / "schedule.csv").string());
  EXPECT_EQ(base_csv.substr(0, base_csv.find('\n')), "t,base_angle,set_point,tip,tau");
  CliRun base_text =
      run("schedule --set plant.model=sine_gordon --set simulation.space=spectral --set simulation.N=16"
          " --set simulation.t_end=0.1 --set schedule.base_angles=[0,-0.5,-1] --out " +
          dir.string());
  EXPECT_NE(base_text.out.find("from the base angle 0 to -1 rad"), std::string::npos) << base_text.out;
  CliRun back = run("schedule --set schedule.tips=[0,0.05,0.02] --out " + dir.string());
  EXPECT_EQ(back.code, 2);
  EXPECT_NE(back.err.find("schedule.tips"), std::string::npos) << back.err;
  std::filesystem::remove_all(dir);
}

TEST(CliSchedule, ExportsTheScheduleAsOneControllerAndChecksItCompiled) {
  // The c = 1 segment's path from 0 to 1 rad by five designs at 0.006 rad/s (below the rule's rate):
  // the compiled controller, its step taking the set point, follows the continuous scheduled loop
  // on the sine-Gordon plant and ends at the last set point; what it cannot export is refused,
  // nothing written.
  if (std::system("cc --version > /dev/null 2>&1") != 0) GTEST_SKIP() << "no C compiler (cc)";
  const auto dir = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_export_schedule");
  std::filesystem::remove_all(dir);
  const std::string base =
      "export --schedule --json --set plant.model=sine_gordon --set plant.c=1 --set simulation.space=spectral"
      " --set simulation.N=16 --set schedule.tips=[0,0.25,0.5,0.75,1] --set schedule.lag=0.05"
      " --set schedule.rate=0.006 --set initial.offset=0 --set initial.bend=0";
  CliRun checked = run(base + " --check --set simulation.t_end=220 --out " + dir.string());
  ASSERT_EQ(checked.code, 0) << checked.err << checked.out.substr(0, 400);
  const auto j = nlohmann::json::parse(checked.out);
  EXPECT_TRUE(j["check"]["passed"].get<bool>());
  EXPECT_LE(j["check"]["relative_tip_error"].get<double>(), 1e-3);
  EXPECT_LE(std::abs(j["check"]["final_tip_error"].get<double>()), 1e-3);
  EXPECT_LE(j["check"]["code_error"].get<double>(), 1e-9);
  EXPECT_EQ(j["points"].size(), 5U);
  const std::string header = slurp((dir / "hyperarm_scheduled.h").string());
  EXPECT_NE(header.find("hyperarm_scheduled_step(hyperarm_scheduled* c, const hyperarm_scheduled_real u[], "
                        "hyperarm_scheduled_real p, hyperarm_scheduled_real* tau)"),
            std::string::npos)
      << header;
  const auto controller = nlohmann::json::parse(slurp((dir / "controller.json").string()));
  EXPECT_EQ(controller["designs"].size(), 5U);
  std::filesystem::remove_all(dir);
  CliRun reduced = run(base + " --set export.order=6 --out " + dir.string());
  EXPECT_EQ(reduced.code, 2);
  EXPECT_NE(reduced.err.find("export.order"), std::string::npos) << reduced.err;
  CliRun slow = run(base + " --set export.sample_period=2 --out " + dir.string());
  EXPECT_EQ(slow.code, 2);
  EXPECT_NE(slow.err.find("export.sample_period"), std::string::npos) << slow.err;
  CliRun arm = run(base + " --set simulation.segments=2 --out " + dir.string());
  EXPECT_EQ(arm.code, 2);
  EXPECT_NE(arm.err.find("simulation.segments"), std::string::npos) << arm.err;
  CliRun past = run("export --schedule --set schedule.tips=[0,0.05,0.1] --out " + dir.string());
  EXPECT_EQ(past.code, 3);
  EXPECT_NE((past.out + past.err).find("schedule.tips[2] = 0.1"), std::string::npos) << past.out;
  EXPECT_FALSE(std::filesystem::exists(dir));
}

TEST(CliSpectrum, TheArmsSegmentsInSeriesWithTheirOwnDesigns) {
  // Two default segments, each with its own design: the coupled loop's slowest pair is the one
  // the library computes (MATH.md §16), growing; one segment is its own loop; the other systems
  // refuse an arm, naming --system arm.
  const std::string base =
      "spectrum --system arm --json --set simulation.space=spectral --set simulation.N=16"
      " --set simulation.viscosity=0";
  CliRun two = run(base + " --set simulation.segments=2");
  ASSERT_EQ(two.code, 0) << two.err;
  const auto j = nlohmann::json::parse(two.out);
  hyperarm::SegmentSpec s = hyperarm::default_scenario();
  s.space = hyperarm::SpaceScheme::spectral;
  s.N = 16;
  s.viscosity = 0.0;
  const hyperarm::CoupledLoopSpectrum lib =
      hyperarm::coupled_loop_spectrum({s, s}, hyperarm::ArmBase::free, hyperarm::ArmDesign::independent);
  ASSERT_TRUE(lib.ok()) << lib.message;
  EXPECT_NEAR(j["independent"]["abscissa"].get<double>(), lib.abscissa, 1e-12);
  EXPECT_EQ(j["independent"]["design_abscissa"].size(), 2U);
  // The coupled design beside it: the designs' decay kept (b/2), clamped base as a key.
  EXPECT_NEAR(j["coupled"]["abscissa"].get<double>(), 0.5 * s.plant.b, 1e-9);
  EXPECT_EQ(j["coupled"]["status"], "success");
  CliRun clamped = run(base + " --set simulation.segments=2 --set simulation.base=clamped");
  ASSERT_EQ(clamped.code, 0) << clamped.err;
  const auto c = nlohmann::json::parse(clamped.out);
  EXPECT_EQ(c["base"], "clamped");
  EXPECT_NEAR(c["coupled"]["abscissa"].get<double>(), 0.5 * s.plant.b, 1e-9);
  EXPECT_NE(c["independent"]["abscissa"].get<double>(), j["independent"]["abscissa"].get<double>());
  CliRun bad = run(base + " --set simulation.base=hinged");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("simulation.base"), std::string::npos) << bad.err;
  CliRun one = run(base);
  ASSERT_EQ(one.code, 0) << one.err;
  const auto k = nlohmann::json::parse(one.out);
  EXPECT_NEAR(k["independent"]["abscissa"].get<double>(),
              k["independent"]["design_abscissa"][0].get<double>(), 1e-9);
  // The arm's radius for a shared model error, both designs (robustness with an arm).
  const std::string dir = (std::filesystem::temp_directory_path() / "hyperarm_arm_robustness").string();
  CliRun rob = run("robustness --json --out " + dir +
                   " --set simulation.space=spectral --set simulation.N=12 --set simulation.viscosity=0"
                   " --set simulation.segments=2 --set plant.c=-1");
  ASSERT_EQ(rob.code, 0) << rob.err;
  const auto rj = nlohmann::json::parse(rob.out);
  hyperarm::SegmentSpec t = s;
  t.N = 12;
  t.plant.c = -1.0;
  const hyperarm::CoupledLoopRadius lib_r =
      hyperarm::coupled_loop_radius({t, t}, hyperarm::ArmBase::free, hyperarm::ArmDesign::coupled);
  EXPECT_NEAR(rj["coupled"]["radius"].get<double>(), lib_r.radius, 1e-12);
  EXPECT_GT(rj["independent"]["radius"].get<double>(), 0.0);
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(dir) / "summary.json"));
  CliRun refused = run("spectrum --system error --set simulation.segments=2");
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.err.find("--system arm"), std::string::npos) << refused.err;
}

}  // namespace
