// The scheduled design exported as one controller (schedule.hpp, MATH.md §15): at a design's point it
// is that design's exported controller (another realisation of it), its generated C runs its
// recursion, and on the sine-Gordon plant along the ramp it follows the continuous scheduled loop.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "hyperarm/closed_loop.hpp"
#include "hyperarm/export.hpp"
#include "hyperarm/schedule.hpp"
#include "schedule_testing.hpp"

using namespace hyperarm;
using hyperarm::testing::ramp;
using hyperarm::testing::soft_segment;

namespace {

// Readings that move about u_ref: the sensors of a loop in motion, not at rest.
Eigen::VectorXd readings(const Eigen::VectorXd& u_ref, int k) {
  Eigen::VectorXd u = u_ref;
  u(0) += 0.05 * std::sin(0.013 * k);
  u(1) += 0.08 * std::cos(0.007 * k) - 0.08;
  if (u.size() == 3) u(2) += 0.1 * std::sin(0.02 * k);
  return u;
}

}  // namespace

// At a design's point the scheduled controller, in the observer's own states, gives the torques of
// that design's exported controller in its modes (export_controller): the same input-output map.
TEST(ScheduledExport, AtADesignsPointIsThatDesignsController) {
  const SegmentSpec s = soft_segment(16);
  const ScheduleSpec path = ramp(4, 0.01, 0.05);
  for (Discretization method : {Discretization::foh, Discretization::zoh}) {
    for (int delay : {0, 1}) {
      const ExportOptions o{.sample_period = 1e-3, .method = method, .delay_samples = delay};
      const ScheduledController c = export_schedule(s, path, o);
      ASSERT_TRUE(c.ok()) << c.message;
      for (std::size_t i : {std::size_t{1}, std::size_t{4}}) {
        SegmentSpec at = s;
        at.reference.active = true;
        at.reference.tip_angle = path.tips[i];
        at.controller.linearise = Linearisation::equilibrium;
        const DiscreteController d = export_controller(ClosedLoop(at), o);
        ASSERT_TRUE(d.ok()) << d.message;
        ControllerState one(d);
        ScheduledControllerState all(c);
        double worst = 0.0, scale = 0.0;
        for (int k = 0; k < 3000; ++k) {
          const Eigen::VectorXd u = readings(d.u_ref, k);
          const double want = one.step(u.data()), got = all.step(u.data(), path.tips[i]);
          worst = std::max(worst, std::abs(got - want));
          scale = std::max(scale, std::abs(want - d.tau_ref));
        }
        EXPECT_LE(worst, 1e-9 * scale) << to_string(method) << " delay " << delay << " at " << path.tips[i];
      }
    }
  }
}

// Between two points the torque is the blend of the two designs' torques from the same state (their
// recursions are blended, not the gains of one), and p is clamped to the path.
TEST(ScheduledExport, BlendsTheNeighbouringDesignsAndClampsThePath) {
  const ScheduleSpec path = ramp(2, 0.01, 0.05);
  const ScheduledController c = export_schedule(soft_segment(12), path, {.sample_period = 1e-3});
  ASSERT_TRUE(c.ok()) << c.message;
  ASSERT_EQ(c.spectral_radii.size(), 3U);
  for (std::size_t i = 0; i < 3; ++i) {  // each design's own sampled loop, frozen at its point
    SegmentSpec at = soft_segment(12);
    at.reference.active = true;
    at.reference.tip_angle = path.tips[i];
    at.controller.linearise = Linearisation::equilibrium;
    const ClosedLoop loop(at);
    EXPECT_NEAR(c.spectral_radii[i], sampled_radius(loop, export_controller(loop, {.sample_period = 1e-3})),
                1e-9);
    EXPECT_LT(c.spectral_radii[i], 1.0);
  }
  const Eigen::VectorXd u = readings(c.designs[0].u_ref, 5), v = readings(c.designs[0].u_ref, 90);
  const auto second = [&](double p) {  // the first sample at p = 0: the same state for every p
    ScheduledControllerState state(c);
    (void)state.step(u.data(), 0.0);
    return state.step(v.data(), p);
  };
  EXPECT_NEAR(second(0.125), 0.75 * second(0.0) + 0.25 * second(0.5), 1e-12 * std::abs(second(0.0)) + 1e-14);
  const auto first = [&](double p) { return ScheduledControllerState(c).step(u.data(), p); };
  EXPECT_EQ(first(-1.0), first(0.0));
  EXPECT_EQ(first(7.0), first(1.0));
  ScheduledControllerState state(c);
  const double held = state.step(u.data(), 0.2), nan = std::nan("");
  EXPECT_EQ(state.step(u.data(), nan), held);
  EXPECT_EQ(state.rejected(), 1);
  EXPECT_THROW((void)export_schedule(soft_segment(12), path, {.order = 6}), FieldError);
}

// The generated C, compiled with every warning an error, runs the scheduled recursion to rounding
// along a moving parameter, across the designs and past the path's ends.
TEST(ScheduledExport, GeneratedCodeRunsTheRecursion) {
  if (std::system("cc --version > /dev/null 2>&1") != 0) GTEST_SKIP() << "no C compiler (cc)";
  const auto dir =
      std::filesystem::temp_directory_path() / ("hyperarm_scheduled_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  for (int delay : {0, 1}) {
    ScheduledController c = export_schedule(soft_segment(12), ramp(3, 0.01, 0.05),
                                            {.sample_period = 1e-3, .delay_samples = delay});
    ASSERT_TRUE(c.ok()) << c.message;
    c.tau_max = 0.9;  // the saturation exercised
    const GeneratedCode code = generate_c(c, "test");
    EXPECT_EQ(code.source.find("#include <"), std::string::npos);  // no library
    std::ofstream(dir / "hyperarm_scheduled.h") << code.header;
    std::ofstream(dir / "hyperarm_scheduled.c") << code.source;
    std::ofstream(dir / "main.c")
        << "#include <stdio.h>\n#include \"hyperarm_scheduled.h\"\n"
           "int main(void) { hyperarm_scheduled c; hyperarm_scheduled_real u[3], tau; int k;\n"
           "  hyperarm_scheduled_init(&c);\n"
           "  for (k = 0; k < 400; ++k) { u[0] = 0.01 * (k % 7); u[1] = 0.002 * k; u[2] = (k % 3) - 1.0;\n"
           "    hyperarm_scheduled_step(&c, u, -0.1 + 0.003 * k, &tau); printf(\"%.17g\\n\", (double)tau); "
           "}\n"
           "  return 0; }\n";
    const std::string exe = (dir / "controller").string();
    const std::string cmd = "cc -std=c99 -Wall -Wextra -Werror -pedantic -o " + exe + " " +
                            (dir / "main.c").string() + " " + (dir / "hyperarm_scheduled.c").string() +
                            " && " + exe + " > " + (dir / "out.txt").string();
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    std::ifstream in(dir / "out.txt");
    ScheduledControllerState state(c);
    double worst = 0.0, scale = 0.0;
    for (int k = 0; k < 400; ++k) {
      const double u[3] = {0.01 * (k % 7), 0.002 * k, (k % 3) - 1.0};
      const double want = state.step(u, -0.1 + 0.003 * k);
      double got = NAN;
      in >> got;
      worst = std::max(worst, std::abs(got - want));
      scale = std::max(scale, std::abs(want));
    }
    EXPECT_LE(worst, 1e-12 * scale) << "delay " << delay;
  }
  std::filesystem::remove_all(dir);
}

// On the sine-Gordon plant, at the slow-variation rule's rate from 0 to 1 rad, the scheduled
// controller sampled at 1 ms follows the continuous scheduled loop within 1e-3 of the path's travel
// and ends at the last set point.
TEST(ScheduledExport, FollowsTheContinuousScheduleAlongTheRamp) {
  const SegmentSpec s = soft_segment(16);
  ScheduleSpec path = ramp(8, 1.0, 0.05);
  path.rate = run_schedule(s, path, {.t_end = 0.1, .dt = 0.05}).rule_rate;
  const ScheduledController c = export_schedule(s, path, {.sample_period = 1e-3, .degree = 0});
  ASSERT_TRUE(c.ok()) << c.message;
  const ScheduleCheck k =
      check_schedule(s, path, c, {.t_end = 1.0 / path.rate + 40.0, .dt = 0.01, .output_interval = 0.5});
  ASSERT_TRUE(k.ok()) << k.message;
  EXPECT_TRUE(k.passed) << k.shortfall;
  EXPECT_LE(k.relative_tip_error, 1e-3);
  EXPECT_LE(k.max_lag, path.lag);
  EXPECT_NEAR(k.tip_travel, 1.0, 1e-12);
}
