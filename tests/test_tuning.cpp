#include <gtest/gtest.h>

#include <cmath>

#include "hyperarm/spectrum.hpp"
#include "hyperarm/tuning.hpp"

using namespace hyperarm;

namespace {
// The slowest target mode's frequency as a function of cbar (MATH.md §5): omega_0 = sqrt(-cbar - b^2/4).
// J(cbar, theta) = (Im lambda_0(cbar) - w*)^2 + (theta - 0.3)^2 has its minimiser in closed form:
// cbar* = -(w*^2 + b^2/4), theta* = 0.3.
constexpr double a = 1.0, b = -0.5, l = 1.0, wstar = 1.7;
const double cbar_star = -(wstar * wstar + b * b / 4);
Evaluation spectral_objective(const std::vector<double>& x) {
  Evaluation e;
  const auto lam = target_spectrum(a, b, x[0], l, 1);
  e.objective = std::pow(std::abs(lam[0].imag()) - wstar, 2) + std::pow(x[1] - 0.3, 2);
  e.constraints = {x[1] - 0.9};  // inactive at the optimum
  e.feasible = true;
  return e;
}
std::vector<Parameter> params() {
  return {{"observer.cbar", -6.0, -1.0, -1.5}, {"observer.theta", 0.0, 1.0, 0.8}};
}
}  // namespace

TEST(Tuning, LocalAlgorithmsFindTheClosedFormOptimum) {
  for (const char* alg : {"LN_BOBYQA", "LN_COBYLA", "LN_SBPLX", "LN_NELDERMEAD"}) {
    OptimizerOptions o{.algorithm = alg, .max_evaluations = 800, .ftol_rel = 1e-14, .xtol_rel = 1e-10};
    auto r = optimize(params(), spectral_objective, 1, o);
    ASSERT_TRUE(is_success(r.status)) << alg << ": " << r.message;
    ASSERT_GE(r.best_index, 0);
    const auto& x = r.history[r.best_index].x;
    EXPECT_NEAR(x[0], cbar_star, 1e-4) << alg;
    EXPECT_NEAR(x[1], 0.3, 1e-4) << alg;
  }
}

TEST(Tuning, GlobalAlgorithmsGetClose) {
  for (const char* alg : {"GN_DIRECT_L", "GN_CRS2_LM", "GN_ISRES", "G_MLSL_LDS"}) {
    OptimizerOptions o{.algorithm = alg, .max_evaluations = 3000, .ftol_rel = 0, .xtol_rel = 1e-8};
    auto r = optimize(params(), spectral_objective, 1, o);
    ASSERT_GE(r.best_index, 0) << alg << ": " << r.message;
    const auto& x = r.history[r.best_index].x;
    EXPECT_NEAR(x[0], cbar_star, 2e-2) << alg;
    EXPECT_NEAR(x[1], 0.3, 2e-2) << alg;
  }
}

TEST(Tuning, ConstraintsNativeAndByPenalty) {
  // theta <= 0.2 becomes active: the optimum moves to theta = 0.2.
  auto f = [](const std::vector<double>& x) {
    Evaluation e = spectral_objective(x);
    e.constraints = {x[1] - 0.2};
    return e;
  };
  // COBYLA natively; SBPLX through the exact (non-smooth) penalty. (BOBYQA's quadratic models
  // stall at the penalty's kink: use COBYLA for constrained runs.)
  for (const char* alg : {"LN_COBYLA", "LN_SBPLX"}) {
    auto r = optimize(params(), f, 1,
                      {.algorithm = alg, .max_evaluations = 2000, .ftol_rel = 1e-14, .xtol_rel = 1e-10});
    ASSERT_GE(r.best_index, 0) << alg;
    EXPECT_NEAR(r.history[r.best_index].x[1], 0.2, 1e-3) << alg;
    EXPECT_NEAR(r.history[r.best_index].x[0], cbar_star, 1e-3) << alg;
  }
}

TEST(Tuning, RefusedDesignsAreInfeasibleAndTheRunGoesOn) {
  auto f = [](const std::vector<double>& x) {
    if (x[0] > -1.3) {  // e.g. a transform the observer design refuses
      Evaluation e;
      e.objective = NAN;
      e.reason = "refused";
      return e;
    }
    return spectral_objective(x);
  };
  auto r = optimize(params(), f, 1, {.algorithm = "GN_DIRECT_L", .max_evaluations = 1500, .ftol_rel = 0});
  ASSERT_GE(r.best_index, 0);
  bool some_refused = false;
  for (const auto& e : r.history) some_refused |= (!e.feasible && e.reason == "refused");
  EXPECT_TRUE(some_refused);
  EXPECT_NEAR(r.history[r.best_index].x[0], cbar_star, 2e-2);
}

TEST(Tuning, DeterministicHistory) {
  for (const char* alg : {"GN_CRS2_LM", "GN_ISRES"}) {
    OptimizerOptions o{.algorithm = alg, .max_evaluations = 200, .seed = 7};
    auto r1 = optimize(params(), spectral_objective, 1, o);
    auto r2 = optimize(params(), spectral_objective, 1, o);
    ASSERT_EQ(r1.history.size(), r2.history.size());
    for (std::size_t i = 0; i < r1.history.size(); ++i) {
      EXPECT_EQ(r1.history[i].x, r2.history[i].x);
      EXPECT_EQ(r1.history[i].objective, r2.history[i].objective);
    }
    o.seed = 8;
    auto r3 = optimize(params(), spectral_objective, 1, o);
    EXPECT_NE(r3.history[5].x, r1.history[5].x);
  }
}

TEST(Tuning, DefaultScenarioImprovesAndStillPassesTheSpectralProof) {
  TuningSpec ts;
  ts.base = default_scenario();
  ts.base.N = 32;
  // The paper's hand-picked start: theta = 1/2, C0 = C1 = 0, with cbar = -1.
  ts.parameters = {{"observer.cbar", -8, -0.2, -1},
                   {"observer.theta", 0, 1, 0.5},
                   {"observer.C0", -2, 2, 0},
                   {"observer.C1", -2, 2, 0}};
  auto r = tune(ts, {.algorithm = "LN_BOBYQA", .max_evaluations = 60});
  ASSERT_TRUE(r.best.feasible) << r.best.reason;
  EXPECT_LT(r.best.objective, r.start.objective);
  // The tuned observer still has exactly the target spectrum.
  auto d = design_observer(r.best_spec.plant, r.best_spec.observer);
  ASSERT_TRUE(d.ok());
  auto s = error_system_spectrum(d, {.discretisation = Discretisation::collocation, .N = 32});
  const auto target = slowest_modes(target_spectrum(d.plant.a, d.plant.b, d.target.cbar, d.plant.l, 40), 5);
  const auto got = slowest_modes(s.eigenvalues, 5);
  for (int k = 0; k < 5; ++k) EXPECT_LE(std::abs(got[k] - target[k]) / std::abs(target[k]), 1e-9);
}

TEST(Tuning, RobustObjectiveUsesThePerturbedPlants) {
  TuningSpec ts;
  ts.base.N = 24;
  ts.base.initial_shape = [](double s) { return 0.1 + 0.2 * s * s; };
  ts.parameters = {{"controller.cbar", -8, -0.5, -4}};
  const auto nominal = tuning_objective(ts)({-4.0});
  ts.robust = RobustMode::mean;
  ts.perturbations = {{1.0, 1.0, 1.3}};
  const auto perturbed = tuning_objective(ts)({-4.0});
  ts.perturbations = {{1.0, 1.0, 1.0}, {1.0, 1.0, 1.3}};
  const auto mean = tuning_objective(ts)({-4.0});
  ts.robust = RobustMode::worst;
  const auto worst = tuning_objective(ts)({-4.0});
  ASSERT_TRUE(nominal.feasible && perturbed.feasible && mean.feasible && worst.feasible);
  EXPECT_GT(std::abs(perturbed.objective - nominal.objective),
            1e-6 * nominal.objective);  // the true plant is used
  EXPECT_NEAR(mean.objective, 0.5 * (nominal.objective + perturbed.objective), 1e-12 * mean.objective);
  EXPECT_EQ(worst.objective, std::max(nominal.objective, perturbed.objective));
}

// The perturbed plants of a robust cost run in parallel and are summed in their order: the same
// evaluation, bit for bit, on one thread and on three.
TEST(Tuning, RobustCostDoesNotDependOnTheThreads) {
  TuningSpec ts;
  ts.base.N = 16;
  ts.base.initial_shape = [](double s) { return 0.1 + 0.2 * s * s; };
  ts.simulation.t_end = 2.0;
  ts.parameters = {{"controller.cbar", -8, -0.5, -4}};
  ts.robust = RobustMode::mean;
  ts.perturbations = {{1.0, 1.0, 1.0}, {1.02, 1.0, 1.02}, {0.98, 1.02, 0.98}, {1.0, 0.98, 1.02}};
  ts.constraints.sigma_min = 0.0;  // a x 1.02 decays more slowly than the model
  ts.threads = 1;
  const Evaluation a = tuning_objective(ts)({-4.0});
  ts.threads = 3;
  const Evaluation b = tuning_objective(ts)({-4.0});
  ASSERT_TRUE(a.feasible) << a.reason;
  EXPECT_EQ(a.objective, b.objective);
  EXPECT_EQ(a.terms, b.terms);
  EXPECT_EQ(a.constraints, b.constraints);
}

TEST(Tuning, BadInput) {
  EXPECT_THROW(optimize(params(), spectral_objective, 1, {.algorithm = "LD_LBFGS"}), std::invalid_argument);
  EXPECT_THROW(optimize({{"x", 1.0, 0.0, 0.5}}, spectral_objective, 1, {}), std::invalid_argument);
  EXPECT_THROW(optimize({{"x", 0.0, 1.0, 2.0}}, spectral_objective, 1, {}), std::invalid_argument);
  TuningSpec ts;
  ts.parameters = {{"plant.c", 0, 1, 0.5}};
  EXPECT_THROW(tuning_objective(ts), std::invalid_argument);
  ts.parameters = {{"observer.cbar", -3, -1, -2}};
  ts.robust = RobustMode::mean;
  EXPECT_THROW(tuning_objective(ts), std::invalid_argument);
  // MLSL's local optimiser must be a local algorithm: every global one (itself too) is refused
  // before the run, naming the field; every local one is accepted.
  for (const std::string& a : supported_algorithms()) {
    const OptimizerOptions o{.algorithm = "G_MLSL_LDS", .local_algorithm = a};
    if (a.rfind("LN_", 0) == 0) {
      EXPECT_NO_THROW(o.validate()) << a;
    } else {
      try {
        o.validate();
        ADD_FAILURE() << a << " accepted as the local optimiser";
      } catch (const FieldError& e) {
        EXPECT_EQ(e.field, "options.local_algorithm") << a;
      }
    }
  }
}

// Multistart: start 0 is the configured start, the others are drawn in the bounds from (seed, k)
// alone; the runs on one thread and on three are the same; the best is the lowest feasible one.
TEST(Tuning, MultistartIsDeterministicAndPicksTheBest) {
  TuningSpec ts;
  ts.base.N = 16;
  ts.base.initial_shape = [](double s) { return 0.1 + 0.2 * s * s; };
  ts.simulation.t_end = 2.0;
  ts.parameters = {{"controller.cbar", -8, -1, -4}, {"observer.theta", 0, 1, 0.5}};
  const OptimizerOptions o{.algorithm = "LN_SBPLX", .max_evaluations = 10};
  EXPECT_EQ(multistart_point(ts.parameters, o.seed, 0), (std::vector<double>{-4, 0.5}));
  const auto x3 = multistart_point(ts.parameters, o.seed, 3);
  EXPECT_EQ(x3, multistart_point(ts.parameters, o.seed, 3));
  EXPECT_NE(x3, multistart_point(ts.parameters, o.seed, 2));
  EXPECT_TRUE(x3[0] >= -8 && x3[0] <= -1 && x3[1] >= 0 && x3[1] <= 1);
  ts.threads = 1;
  const MultistartResult one = tune_multistart(ts, o, 4);
  ts.threads = 3;
  const MultistartResult three = tune_multistart(ts, o, 4);
  ASSERT_EQ(one.starts.size(), 4u);
  ASSERT_GE(one.best, 0);
  EXPECT_EQ(one.best, three.best);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(one.starts[k].best_x, three.starts[k].best_x);
    EXPECT_EQ(one.starts[k].best.objective, three.starts[k].best.objective);
    if (one.starts[k].best.feasible)
      EXPECT_LE(one.starts[one.best].best.objective, one.starts[k].best.objective);
  }
  EXPECT_EQ(one.starts[0].start.x, (std::vector<double>{-4, 0.5}));
  EXPECT_EQ(one.starts[0].best_x, tune(ts, o).best_x);  // start 0 is the single run
}
