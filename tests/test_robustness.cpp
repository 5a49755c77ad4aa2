// The robust radius, margins and maps (robustness.hpp) against closed forms and their definitions.
#include <gtest/gtest.h>

#include <cmath>
#include <condition_variable>
#include <mutex>
#include <random>
#include <thread>

#include "hyperarm/robustness.hpp"

namespace hyperarm {
namespace {

// State feedback on a plant where only b is off: the law does not use b, the discrete plant in
// closed loop is q'' = A_cl q + b' q' with A_cl independent of b', so each of its eigenvalues is
// b'/2 +- sqrt(b'^2/4 + mu) and, with the target's modes underdamped, its abscissa is b'/2
// exactly. The observer runs beside it (block-triangular: it does not act on the plant), its
// error modes at b/2. So the abscissa is max(b'/2, b/2), and requiring a decay sigma < |b|/2:
// b (1 - r) / 2 = -sigma, r* = 1 - 2 sigma / |b|.
TEST(Robustness, StateFeedbackRadiusInBAloneIsAnalytic) {
  SegmentSpec d;
  d.controller.type = ControllerType::state_feedback;
  const double sigma = 0.2, b = d.plant.b;
  RobustnessAnalysis A(d, {.parameters = {Uncertain::b}, .N = 16, .required_decay = sigma});
  ASSERT_TRUE(A.ok()) << A.message();
  EXPECT_NEAR(A.abscissa({1, 0.7, 1, 1}), 0.7 * b / 2, 1e-9);
  EXPECT_NEAR(A.abscissa({1, 1.3, 1, 1}), b / 2, 1e-9);
  const RobustRadius r = A.radius();
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_FALSE(r.at_least);
  EXPECT_NEAR(r.radius, 1.0 - 2.0 * sigma / std::abs(b), 1e-4);
  EXPECT_NEAR(r.nominal_abscissa, b / 2, 1e-9);
  // The margins of b: it may fall by that much, and rise without limit.
  const Margins m = A.margins();
  ASSERT_TRUE(m.ok());
  ASSERT_EQ(m.margins.size(), 1u);
  EXPECT_NEAR(m.margins[0].fall, 1.0 - 2.0 * sigma / std::abs(b), 1e-4);
  EXPECT_TRUE(m.margins[0].rise_at_least);
}

// The definition: the worst plant reported fails and lies within (1 + eps) r*; plants sampled
// inside the box of half-width r* (and its corners) do not fail.
TEST(Robustness, WorstPlantFailsAndTheBoxInsideIsStable) {
  SegmentSpec d;  // output feedback, the default segment
  RobustnessAnalysis A(d, {.N = 16});
  const RobustRadius r = A.radius();
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_FALSE(r.at_least);
  EXPECT_GT(r.radius, 0.01);
  EXPECT_LT(r.radius, 0.05);  // MATH.md §9: the observer-based design is fragile
  EXPECT_GT(r.worst.abscissa, 0.0);
  double width = 0;
  for (double s : r.worst.scale) width = std::max(width, std::abs(s - 1));
  EXPECT_LE(width, 1.01 * r.radius);
  EXPECT_GT(A.abscissa(r.worst.scale), 0.0);
  // The reported plant is the model scaled.
  EXPECT_DOUBLE_EQ(r.worst_plant.a, r.worst.scale[0] * d.plant.a);
  EXPECT_DOUBLE_EQ(r.worst_plant.c, r.worst.scale[2] * d.plant.c);
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 40; ++k) {
    PlantScale s;
    for (double& x : s) x = 1.0 + r.radius * u(gen);
    EXPECT_LT(A.abscissa(s), 0.0) << "a sampled plant inside r* fails";
  }
}

// Output feedback is limited by the observer: the state-feedback law (no observer) and the
// boundary damper each raise the radius (MATH.md §9's ordering).
TEST(Robustness, StateFeedbackAndTheDamperAreMoreRobust) {
  SegmentSpec out, state, damper;
  state.controller.type = ControllerType::state_feedback;
  damper.controller.damping = 2.0;
  const double r_out = RobustnessAnalysis(out, {.N = 16}).radius().radius;
  const double r_damper = RobustnessAnalysis(damper, {.N = 16}).radius().radius;
  const double r_state = RobustnessAnalysis(state, {.N = 16}).radius().radius;
  EXPECT_LT(r_out, r_damper);
  EXPECT_LT(r_damper, r_state);
}

TEST(Robustness, TheRadiusDoesNotMoveWhenTheGridDoubles) {
  SegmentSpec d;
  const double r16 = RobustnessAnalysis(d, {.N = 16}).radius().radius;
  const double r32 = RobustnessAnalysis(d, {.N = 32}).radius().radius;
  EXPECT_NEAR(r16, r32, 1e-3);  // (measured: 0.02178 and 0.02184; README: 24 and 48 as well)
}

TEST(Robustness, MapIsTheAbscissaOnItsGrid) {
  SegmentSpec d;
  RobustnessAnalysis A(d, {.N = 12});
  const StabilityMap m = A.map(Uncertain::a, Uncertain::c, 0.1, 3, 5);
  ASSERT_TRUE(m.ok());
  ASSERT_EQ(m.x_scales.size(), 3u);
  ASSERT_EQ(m.y_scales.size(), 5u);
  ASSERT_EQ(m.abscissa.size(), 15u);
  EXPECT_DOUBLE_EQ(m.x_scales.front(), 0.9);
  EXPECT_DOUBLE_EQ(m.y_scales.back(), 1.1);
  // The middle point is the model.
  EXPECT_NEAR(m.abscissa[1 * 5 + 2], A.abscissa({1, 1, 1, 1}), 1e-12);
  EXPECT_NEAR(m.abscissa[2 * 5 + 0], A.abscissa({1.1, 1, 0.9, 1}), 1e-12);
}

// The corners of each box and the map's points run on a thread pool; the radius, the worst plant
// and the map are the same bit for bit on one thread and on three.
TEST(Robustness, ThreadsDoNotChangeTheResults) {
  SegmentSpec d;
  const RobustnessAnalysis one(d, {.N = 12, .threads = 1}), three(d, {.N = 12, .threads = 3});
  const RobustRadius r1 = one.radius(), r3 = three.radius();
  ASSERT_TRUE(r1.ok() && r3.ok());
  EXPECT_EQ(r1.radius, r3.radius);
  EXPECT_EQ(r1.worst.abscissa, r3.worst.abscissa);
  EXPECT_EQ(r1.worst.scale, r3.worst.scale);
  EXPECT_EQ(r1.evaluations, r3.evaluations);
  EXPECT_EQ(one.map(Uncertain::a, Uncertain::b, 0.2, 4, 3).abscissa,
            three.map(Uncertain::a, Uncertain::b, 0.2, 4, 3).abscissa);
}

// A tolerance below one floating-point step of the margin ends the bisection there (it once
// looped for ever): the margin is the one a reachable tolerance gives, to that tolerance.
TEST(Robustness, ToleranceBelowTheFloatingPointStepEnds) {
  SegmentSpec d;
  RobustnessOptions fine{.parameters = {Uncertain::a}, .N = 12, .tolerance = 1e-17, .threads = 1};
  RobustnessOptions coarse = fine;
  coarse.tolerance = 1e-10;
  const Margins m = RobustnessAnalysis(d, fine).margins();
  const Margins c = RobustnessAnalysis(d, coarse).margins();
  ASSERT_TRUE(m.ok()) << m.message;
  ASSERT_TRUE(c.ok()) << c.message;
  ASSERT_EQ(m.margins.size(), 1u);
  EXPECT_NEAR(m.margins[0].fall, c.margins[0].fall, 1e-9);
  EXPECT_NEAR(m.margins[0].rise, c.margins[0].rise, 1e-9);
  EXPECT_LT(m.evaluations, c.evaluations + 2 * 200);  // at most 200 more halvings per search
}

TEST(Robustness, BadInputNamesTheField) {
  SegmentSpec d;
  auto message = [&](RobustnessOptions o) {
    try {
      RobustnessAnalysis A(d, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message({.r_max = 0.0}).find("robustness.r_max must be in (0, 1)"), std::string::npos);
  EXPECT_NE(message({.r_max = 1.0}).find("robustness.r_max must be in (0, 1)"), std::string::npos);
  EXPECT_NE(message({.parameters = {}}).find("robustness.parameters"), std::string::npos);
  EXPECT_NE(message({.N = 2}).find("robustness.N"), std::string::npos);
  RobustnessAnalysis A(d, {.N = 8});
  EXPECT_THROW((void)A.map(Uncertain::a, Uncertain::a, 0.1, 3, 3), std::invalid_argument);
  EXPECT_THROW((void)A.map(Uncertain::a, Uncertain::b, 0.1, 0, 3), std::invalid_argument);
  EXPECT_THROW((void)A.map(Uncertain::a, Uncertain::b, 1.0, 3, 3), std::invalid_argument);
  EXPECT_THROW((void)parse_enum<Uncertain>("e", "robustness.map_x"), std::invalid_argument);
}

}  // namespace
}  // namespace hyperarm

namespace hyperarm {
namespace {

// The tip-rate injection (observer.damping, MATH.md §9): on the model the loop separates, so every
// eigenvalue of the error system (spectrum.cpp's assembly) is one of the closed loop's
// (closed_loop.cpp's assembly) on the same grid; the slow error modes decay faster than b/2.
TEST(ObserverDamping, ErrorSpectrumIsPartOfTheClosedLoopSpectrum) {
  SegmentSpec s;
  s.N = 40;
  s.observer.damping = 1.0;
  const ClosedLoop loop(s);
  ASSERT_TRUE(loop.ok()) << loop.message();
  const SpectrumResult cl = closed_loop_spectrum(loop);
  const SpectrumResult err =
      error_system_spectrum(loop.observer(), {.discretisation = Discretisation::finite_difference, .N = 40});
  ASSERT_TRUE(cl.ok());
  ASSERT_TRUE(err.ok());
  ASSERT_EQ(err.eigenvalues.size(), 2u * 41u);
  for (const auto& z : err.eigenvalues) {
    double d = INFINITY;
    for (const auto& w : cl.eigenvalues) d = std::min(d, std::abs(z - w));
    EXPECT_LT(d, 1e-7 * std::max(1.0, std::abs(z))) << z;
  }
  EXPECT_LT(slowest_modes(err.eigenvalues, 2)[0].real(), -0.4);  // -0.25 without the injection
  EXPECT_THROW(
      (void)error_system_spectrum(loop.observer(), {.discretisation = Discretisation::collocation, .N = 16}),
      std::invalid_argument);
  SegmentSpec bad;
  bad.observer.damping = -1;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace hyperarm

namespace hyperarm {
namespace {
// Two "processes" as two threads: share() deposits each one's entries, waits for the other, and
// hands back the union (the contract of ProcessGroup::share, without MPI).
class TwoProcessExchange {
 public:
  ProcessGroup group(int rank) {
    return {.rank = rank, .size = 2, .share = [this, rank](std::vector<std::string>& v) { share(rank, v); }};
  }

 private:
  void share(int rank, std::vector<std::string>& v) {
    std::unique_lock<std::mutex> lock(m_);
    const long long round = round_;
    if (pool_.size() < v.size()) pool_.resize(v.size());
    for (std::size_t i = static_cast<std::size_t>(rank); i < v.size(); i += 2) pool_[i] = v[i];
    if (++arrived_ == 2) {
      result_ = pool_;
      pool_.clear();
      arrived_ = 0;
      ++round_;
      cv_.notify_all();
    } else {
      cv_.wait(lock, [&] { return round_ != round; });
    }
    v = result_;
  }
  std::mutex m_;
  std::condition_variable cv_;
  std::vector<std::string> pool_, result_;
  int arrived_ = 0;
  long long round_ = 0;
};
}  // namespace

// The radius over a group of two processes (each computing half of every batch of corners) is
// the one-process radius bit for bit, on both; a task that throws on one process throws the
// same message on both, so that neither waits for the other.
TEST(Robustness, RadiusOverTwoProcessesIsTheSameOnBoth) {
  SegmentSpec d;
  RobustnessOptions o{.N = 8, .threads = 1};
  const RobustRadius serial = RobustnessAnalysis(d, o).radius();
  ASSERT_TRUE(serial.ok()) << serial.message;
  TwoProcessExchange ex;
  RobustRadius r[2];
  long long evals[2] = {0, 0};
  std::vector<std::thread> ps;
  for (int k = 0; k < 2; ++k)
    ps.emplace_back([&, k] {
      RobustnessOptions ok = o;
      ok.processes = ex.group(k);
      const RobustnessAnalysis A(d, ok);
      r[k] = A.radius();
      evals[k] = A.evaluations();
    });
  for (auto& t : ps) t.join();
  for (int k = 0; k < 2; ++k) {
    ASSERT_TRUE(r[k].ok()) << r[k].message;
    EXPECT_EQ(r[k].radius, serial.radius);
    EXPECT_EQ(r[k].worst.scale, serial.worst.scale);
    EXPECT_EQ(r[k].worst.abscissa, serial.worst.abscissa);
  }
  EXPECT_EQ(evals[0], evals[1]);

  std::string what[2];
  std::vector<std::thread> qs;
  for (int k = 0; k < 2; ++k)
    qs.emplace_back([&, k] {
      try {
        (void)distributed_map(5, 1, ex.group(k), [](std::size_t i) -> std::string {
          if (i == 3) throw std::runtime_error("task 3 failed");
          return pack_double(static_cast<double>(i));
        });
      } catch (const std::runtime_error& e) {
        what[k] = e.what();
      }
    });
  for (auto& t : qs) t.join();
  EXPECT_EQ(what[0], "task 3 failed");
  EXPECT_EQ(what[1], "task 3 failed");
}

}  // namespace hyperarm
