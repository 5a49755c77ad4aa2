// The exported controller (export.hpp): its recursion against the stepped arm's observer, the
// discretisation for held inputs, the lifted loop's radius against the continuous loop's abscissa,
// the reduction, the generated C compiled and run, and the refusals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hyperarm/arm.hpp"
#include "hyperarm/export.hpp"
#include "hyperarm/spectrum.hpp"

using namespace hyperarm;

namespace {

constexpr Discretization zoh = Discretization::zoh;

SegmentSpec segment(int N, double damping = 0.0) {
  SegmentSpec s = default_scenario();
  s.N = N;
  s.controller.type = ControllerType::output_feedback;
  s.observer.damping = damping;
  return s;
}

// The controller's recursion evaluated here (x, then tau = sat(C x + D du + tau_r)), from its matrices.
struct Recursion {
  const DiscreteController& c;
  Eigen::VectorXd x = c.x0;
  bool started = false;
  double step(const Eigen::VectorXd& u) {
    const Eigen::VectorXd du = u - c.u_ref;
    if (!started) x -= c.x0_input * du;  // foh: the first readings' share of the first state
    started = true;
    const double tau = std::clamp((c.C * x)(0) + (c.D * du)(0) + c.tau_ref, -c.tau_max, c.tau_max);
    Eigen::VectorXd in(du.size() + 1);
    in << du, tau - c.tau_ref;
    x = c.A * x + c.B * in;
    return tau;
  }
};

Eigen::VectorXd readings(const ArmSimulation& arm, int inputs) {
  const SegmentReading& y = arm.sensors()[0];
  Eigen::VectorXd u(inputs);
  u(0) = y.y0, u(1) = y.yl;
  if (inputs == 3) u(2) = y.yl_rate;
  return u;
}

}  // namespace

// Tustin at full order is the stepped arm's observer (Crank–Nicolson, one step per period, the
// readings and the torque held): the arm run under the exported controller's torques gives the
// built-in law's torques to rounding.
TEST(Export, TustinIsTheSteppedObserver) {
  const double T = 0.01;
  SegmentSpec spec = segment(32);
  spec.sensors.sample_period = T;
  const ClosedLoop loop(spec);
  ASSERT_TRUE(loop.ok()) << loop.message();
  const DiscreteController c =
      export_controller(loop, {.sample_period = T, .degree = 0, .method = Discretization::tustin});
  ASSERT_TRUE(c.ok()) << c.message;
  EXPECT_EQ(c.order(), 2 * 33);
  ArmSimulation arm({spec}, {.sample_period = T});
  arm.reset(1);
  Recursion r{c};
  double worst = 0.0, scale = 0.0;
  for (int k = 0; k < 300; ++k) {
    const double builtin = arm.builtin_torques()[0];
    const double exported = r.step(readings(arm, c.inputs()));
    worst = std::max(worst, std::abs(exported - builtin));
    scale = std::max(scale, std::abs(builtin));
    arm.step({exported});
  }
  EXPECT_LE(worst, 1e-11 * scale) << worst << " of " << scale;
}

// ZOH at full order is exact for held inputs: the arm's observer stepped finely (dt = T / 64,
// second order) converges to it.
TEST(Export, ZeroOrderHoldIsExactForHeldInputs) {
  const double T = 0.01;
  for (double damping : {0.0, 0.5}) {
    SegmentSpec spec = segment(16, damping);
    const ClosedLoop loop(spec);
    const DiscreteController c =
        export_controller(loop, {.sample_period = T, .degree = 0, .method = Discretization::zoh});
    ASSERT_TRUE(c.ok()) << c.message;
    EXPECT_EQ(c.inputs(), damping > 0.0 ? 3 : 2);
    std::vector<double> err;
    for (int sub : {16, 32}) {
      ArmSimulation arm({spec}, {.sample_period = T, .dt = T / sub});
      arm.reset(1);
      Recursion r{c};
      double worst = 0.0;
      for (int k = 0; k < 100; ++k) {
        // The stepped observer's torque on the arm's own trajectory; the exported one on the same
        // readings, fed the same applied torque.
        const double builtin = arm.builtin_torques()[0];
        Eigen::VectorXd u = readings(arm, c.inputs());
        const double exported = r.step(u);
        worst = std::max(worst, std::abs(exported - builtin));
        r.x += c.B.col(c.inputs()) * (builtin - exported);  // the arm applied the built-in torque
        arm.step({builtin});
      }
      err.push_back(worst);
    }
    // With the tip rate the arm's observer reads q_t(l) continuously, the export its sample held:
    // the two differ by O(T), not by the fine step.
    if (damping == 0.0)
      EXPECT_GT(err[0] / err[1], 3.5)
          << err[0] << " " << err[1];  // second order in dt: the gap is the fine step's
    EXPECT_LE(err[1], damping == 0.0 ? 1e-4 : 0.5) << damping;
  }
}

// The lifted loop: log(rho) / T tends to the continuous closed loop's spectral abscissa as T -> 0.
TEST(Export, SampledRadiusTendsToTheContinuousAbscissa) {
  const SegmentSpec spec = segment(16);
  const ClosedLoop loop(spec);
  const double abscissa = closed_loop_spectrum(loop).spectral_abscissa;
  std::vector<double> gap;
  for (double T : {4e-3, 2e-3, 1e-3}) {
    const DiscreteController c = export_controller(loop, {.sample_period = T, .degree = 0, .method = zoh});
    const double rho = sampled_radius(loop, c);
    EXPECT_LT(rho, 1.0);
    gap.push_back(std::abs(std::log(rho) / T - abscissa));
  }
  EXPECT_LE(gap[2], 0.05 * std::abs(abscissa)) << gap[2] << " " << abscissa;
  for (int k = 0; k < 2; ++k) {  // first order in T
    EXPECT_GT(gap[k] / gap[k + 1], 1.8) << k;
    EXPECT_LT(gap[k] / gap[k + 1], 2.2) << k;
  }
  // A long period destabilises the sampled loop; a delay costs margin.
  const DiscreteController slow = export_controller(loop, {.sample_period = 0.5, .degree = 0, .method = zoh});
  EXPECT_GT(sampled_radius(loop, slow), 1.0);
  const DiscreteController prompt = export_controller(loop, {.sample_period = 0.02, .degree = 0, .method = zoh});
  const DiscreteController late =
      export_controller(loop, {.sample_period = 0.02, .degree = 0, .method = zoh, .delay_samples = 1});
  EXPECT_GT(sampled_radius(loop, late), sampled_radius(loop, prompt));
}

// The reduction keeps the slowest modes: its torques approach the full controller's as the order
// grows, and what it left out is faster than what it kept.
TEST(Export, ReductionConvergesToTheFullController) {
  const SegmentSpec spec = segment(32);
  const ClosedLoop loop(spec);
  const double T = 1e-3;
  const DiscreteController full = export_controller(loop, {.sample_period = T, .degree = 0, .method = zoh});
  std::vector<double> err;
  for (int order : {8, 16, 32}) {
    const DiscreteController c =
        export_controller(loop, {.sample_period = T, .degree = 0, .order = order, .method = zoh});
    ASSERT_TRUE(c.ok()) << c.message;
    EXPECT_LE(c.order(), order);
    EXPECT_GE(c.order(), order - 1);
    const Eigen::VectorXcd z = c.A.eigenvalues();
    double fastest = 0.0;  // of the kept modes, |s| = |log z| / T
    for (Eigen::Index i = 0; i < z.size(); ++i) fastest = std::max(fastest, std::abs(std::log(z(i))) / T);
    EXPECT_GE(c.dropped, fastest * (1 - 1e-9));
    EXPECT_NEAR(c.tau_ref, full.tau_ref, 1e-12 * std::abs(full.tau_ref));
    // The same readings (the full controller's loop on the arm) into both.
    ArmSimulation arm({spec}, {.sample_period = T});
    arm.reset(1);
    Recursion a{full}, b{c};
    double worst = 0.0;
    for (int k = 0; k < 2000; ++k) {
      const Eigen::VectorXd u = readings(arm, c.inputs());
      const double t = a.step(u);
      worst = std::max(worst, std::abs(b.step(u) - t));
      arm.step({t});
    }
    err.push_back(worst);
  }
  EXPECT_LT(err[1], err[0]);
  EXPECT_LT(err[2], err[1]);
}

// The generated C, compiled by the system's compiler with every warning an error, runs the
// controller's recursion: double to rounding, float to single precision.
TEST(Export, GeneratedCodeRunsTheRecursion) {
  if (std::system("cc --version > /dev/null 2>&1") != 0) GTEST_SKIP() << "no C compiler (cc)";
  const ClosedLoop loop(segment(16, 0.5));
  const auto dir = std::filesystem::temp_directory_path() / ("hyperarm_export_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  for (Precision p : {Precision::float64, Precision::float32}) {
    for (int delay : {0, 1}) {
      // foh (its first sample's correction), modes left out (order 10) or all of them (banded A).
      ExportOptions o{.sample_period = 1e-3, .order = delay ? 0 : 10, .delay_samples = delay, .precision = p};
      DiscreteController c = export_controller(loop, o);
      ASSERT_TRUE(c.ok()) << c.message;
      c.tau_max = 0.5;  // the saturation exercised
      const GeneratedCode code = generate_c(c, "test");
      EXPECT_EQ(code.source.find("#include <"), std::string::npos);  // no library
      std::ofstream(dir / "hyperarm_controller.h") << code.header;
      std::ofstream(dir / "hyperarm_controller.c") << code.source;
      std::ofstream(dir / "main.c")
          << "#include <stdio.h>\n#include \"hyperarm_controller.h\"\n"
             "int main(void) { hyperarm_controller c; hyperarm_controller_real u[3], tau; int k;\n"
             "  hyperarm_controller_init(&c);\n"
             "  for (k = 0; k < 200; ++k) { u[0] = 0.3 * (k % 7); u[1] = 0.2 - 0.01 * k;"
             " u[2] = (k % 3) - 1.0;\n"
             "    hyperarm_controller_step(&c, u, &tau); printf(\"%.17g\\n\", (double)tau); }\n"
             "  return 0; }\n";
      const std::string exe = (dir / "controller").string();
      const std::string cmd = "cc -std=c99 -Wall -Wextra -Werror -pedantic -o " + exe + " " +
                              (dir / "main.c").string() + " " + (dir / "hyperarm_controller.c").string() +
                              " && " + exe + " > " + (dir / "out.txt").string();
      ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
      std::ifstream in(dir / "out.txt");
      Recursion r{c};
      double pending = std::clamp(c.tau_ref, -c.tau_max, c.tau_max), worst = 0.0;  // reset's, saturated
      for (int k = 0; k < 200; ++k) {
        Eigen::VectorXd u(3);
        u << 0.3 * (k % 7), 0.2 - 0.01 * k, (k % 3) - 1.0;
        double want;
        if (delay == 0) {
          want = r.step(u);
        } else {  // the torque computed at k applied at k + 1; the observer fed the applied one
          const Eigen::VectorXd du = u - c.u_ref;
          if (k == 0) r.x -= c.x0_input * du;
          const double t = std::clamp((c.C * r.x)(0) + (c.D * du)(0) + c.tau_ref, -c.tau_max, c.tau_max);
          Eigen::VectorXd all(4);
          all << du, pending - c.tau_ref;
          r.x = c.A * r.x + c.B * all;
          want = pending;
          pending = t;
        }
        double got = NAN;
        in >> got;
        worst = std::max(worst, std::abs(got - want));
      }
      EXPECT_LE(worst, p == Precision::float64 ? 1e-12 : 1e-4) << to_string(p) << " delay " << delay;
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(Export, BadInputIsRefused) {
  const ClosedLoop loop(segment(16));
  try {
    (void)export_controller(loop, {.sample_period = 1e-3, .order = 40});
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_NE(std::string(e.what()).find("options.order"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("26 states"), std::string::npos) << e.what();  // degree 12
  }
  try {
    (void)export_controller(loop, {.degree = 3});
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_NE(std::string(e.what()).find("options.degree"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)export_controller(loop, {.sample_period = 0.0}), FieldError);
  EXPECT_THROW((void)export_controller(loop, {.sample_period = -1e-3}), FieldError);
  EXPECT_THROW((void)export_controller(loop, {.delay_samples = 2}), FieldError);
  SegmentSpec state = segment(16);
  state.controller.type = ControllerType::state_feedback;
  const DiscreteController c = export_controller(ClosedLoop(state), {});
  EXPECT_EQ(c.status, Status::not_applicable);
  EXPECT_NE(c.message.find("true state"), std::string::npos) << c.message;
  EXPECT_THROW((void)generate_c(c), std::invalid_argument);
}

// foh is second order in T, zoh first: the exported controller in closed loop with a finer plant
// (discretised exactly at T) against the continuous design on that plant, the period halved.
TEST(Export, FirstOrderHoldIsSecondOrderInThePeriod) {
  const ClosedLoop loop(segment(32));
  SegmentSpec fine = segment(64);
  const ClosedLoop plant(fine);
  for (Discretization method : {Discretization::foh, zoh}) {
    std::vector<double> tip, tau, observer;
    for (double T : {4e-3, 2e-3, 1e-3}) {
      const DiscreteController c = export_controller(loop, {.sample_period = T, .method = method});
      ASSERT_TRUE(c.ok()) << c.message;
      const ControllerRun r = run_controller(loop, c, plant, 4.0);
      ASSERT_TRUE(r.ok()) << r.message;
      EXPECT_EQ(r.code_error, 0.0);
      tip.push_back(r.relative_tip_error());
      tau.push_back(r.tau_error / r.tau_scale);
      observer.push_back(r.observer_error_gap);
    }
    const double order = method == zoh ? 1.0 : 2.0, ratio = std::pow(2.0, order);
    for (int k = 0; k < 2; ++k) {
      EXPECT_NEAR(tip[k] / tip[k + 1], ratio, 0.15 * ratio) << to_string(method) << " " << k;
      if (method == zoh) continue;
      EXPECT_NEAR(observer[k] / observer[k + 1], ratio, 0.15 * ratio) << k;
      EXPECT_NEAR(tau[k] / tau[k + 1], ratio, 0.15 * ratio) << k;
    }
    if (method == Discretization::foh) EXPECT_LE(tip[2], 1e-3);  // 1 kHz: the design's tip to 1e-3 of its step
  }
}

// The check is the run on a plant of max(256, 2N) finite-difference intervals, measured against
// its tolerance: the same agreements as run_controller on that plant, and a verdict that flips
// where the tolerance crosses them; a step whose torque is off the matrices' is named.
TEST(Export, TheCheckIsTheRunMeasuredAgainstItsTolerance) {
  const ClosedLoop loop(segment(32));
  const DiscreteController c = export_controller(loop, {.sample_period = 1e-3});
  ASSERT_TRUE(c.ok()) << c.message;
  SegmentSpec fine = loop.spec();
  fine.N = 256;
  fine.space = SpaceScheme::finite_difference;
  const ControllerRun r = run_controller(loop, c, ClosedLoop(fine), 2.0);
  ASSERT_TRUE(r.ok()) << r.message;
  const ControllerCheck k = check_controller(loop, c, 2.0);
  ASSERT_TRUE(k.ok()) << k.message;
  EXPECT_EQ(k.plant, "finite_difference N = 256");
  EXPECT_EQ(k.samples, static_cast<int>(r.t.size()));
  EXPECT_EQ(k.relative_tip_error, r.relative_tip_error());
  EXPECT_EQ(k.relative_torque_error, r.tau_rms_error / r.tau_scale);
  EXPECT_EQ(k.relative_observer_error_gap, r.observer_error_rms_gap / r.observer_error_scale);
  const double worst = std::max({k.relative_tip_error, k.relative_torque_error, k.relative_observer_error_gap});
  EXPECT_TRUE(check_controller(loop, c, 2.0, {}, {}, 1.01 * worst).passed);
  const ControllerCheck strict = check_controller(loop, c, 2.0, {}, {}, 0.99 * k.relative_tip_error);
  EXPECT_FALSE(strict.passed);
  EXPECT_NE(strict.shortfall.find("the tip angle is"), std::string::npos) << strict.shortfall;
  const ControllerCheck off =
      check_controller(loop, c, 2.0, [](const double*) { return 1.0; }, {}, 1.0);
  EXPECT_FALSE(off.passed);
  EXPECT_NE(off.shortfall.find("the compiled code's torque"), std::string::npos) << off.shortfall;
}

// ControllerState is the recursion run_controller runs: fed the plant's readings of a run, it
// gives the run's torques (with and without the delay), and a reading that is not finite leaves
// its state and the held torque alone.
TEST(Export, TheControllerStateIsTheRunsRecursion) {
  const ClosedLoop loop(segment(16, 0.5));
  for (int delay : {0, 1}) {
    const DiscreteController c = export_controller(loop, ExportOptions{.sample_period = 1e-3, .delay_samples = delay});
    ASSERT_TRUE(c.ok()) << c.message;
    ControllerState state(c);
    double worst = 0.0;
    const ControllerRun r = run_controller(loop, c, loop, 0.2, [&](const double* u) {
      const double tau = state.step(u);
      const Eigen::VectorXd x = state.state();
      const double nan[2] = {NAN, u[1]};
      EXPECT_EQ(state.step(nan), tau);
      EXPECT_EQ((state.state() - x).norm(), 0.0);
      return tau;
    });
    ASSERT_TRUE(r.ok()) << r.message;
    worst = r.code_error;
    EXPECT_LE(worst, 1e-12 * std::max(1.0, r.tau_scale)) << delay;
    EXPECT_EQ(state.rejected(), static_cast<long long>(r.t.size()));
  }
}
