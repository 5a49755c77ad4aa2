// Time integration of the closed loop and of the plant alone: a stepper (integrate.hpp) applied to
// the operator of closed_loop.cpp, the sensor/actuator path, the record, and the metrics from it.
#include "hyperarm/closed_loop.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <random>
#include <stdexcept>

#include "hyperarm/metrics.hpp"
#include "hyperarm/rules.hpp"
#include "core/timer.hpp"
#include "plant_rows.hpp"
#include "record.hpp"

namespace hyperarm {
namespace {

using detail::all_finite;
using detail::plan_steps;
using detail::Recorder;
using detail::series_metrics;
using detail::StepPlan;

std::string exact_scheme() { return member_name<SimulationOptions>("scheme") + " = exact"; }

// The sensors and the actuator: noise on y, zero-order hold of y and tau over a sampling period,
// saturation. With continuous noise-free sensing and no saturation the loop is linear and its
// forcing is the constant f of the closed loop.
class InputPath {
 public:
  InputPath(const ClosedLoop& loop, double dt, UserLaw law = {})
      : loop_(loop),
        sp_(loop.spec()),
        dt_(dt),
        rng_(sp_.sensors.seed),
        f_(loop.forcing()),
        law_(std::move(law)) {
    held_ = sp_.sensors.sample_period > 0.0 || std::isfinite(sp_.tau_max) || static_cast<bool>(law_);
    noise_map_0_ = loop.input_y().col(0) + loop.input_tau() * loop.law_y()(0);
    noise_map_l_ = loop.input_y().col(1) + loop.input_tau() * loop.law_y()(1);
  }
  [[nodiscard]] bool held() const { return held_; }

  // The torque at t = 0 (draws the first noise sample).
  double start(const Eigen::VectorXd& x) {
    n0_ = noise();
    nl_ = noise();
    if (!held_) return torque(x, x(0) + n0_, x(N()) + nl_);
    t_ = 0.0;
    sample(x, n0_, nl_);
    next_sample_ = sp_.sensors.sample_period;
    samples_ = 1;
    return tau_held_;
  }

  // The forcing over the step k from t (inputs held or noise drawn at its start).
  const Eigen::VectorXd& forcing_for_step(long long k, double t, const Eigen::VectorXd& x) {
    const double eps = 1e-9 * dt_;  // the sample times k T, each rounded once, against k dt
    if (held_) {
      const double period = sp_.sensors.sample_period;
      if (k > 0 && (period == 0.0 || t + eps >= next_sample_)) {
        t_ = t;
        sample(x, noise(), noise());
        if (period > 0.0)
          while (next_sample_ <= t + eps) next_sample_ = static_cast<double>(++samples_) * period;
      }
      f_ = loop_.input_y().col(0) * y0_ + loop_.input_y().col(1) * yl_ + loop_.input_tau() * tau_held_ +
           loop_.bias();
    } else if (sp_.sensors.noise > 0.0) {
      n0_ = noise();
      nl_ = noise();
      f_ = loop_.forcing() + noise_map_0_ * n0_ + noise_map_l_ * nl_;
    }
    return f_;
  }

  // The torque recorded at the end of a step (the law on the new state, with the step's noise).
  double torque_after_step(const Eigen::VectorXd& x) const {
    if (held_) return tau_held_;
    return torque(x, x(0) + n0_, x(N()) + nl_);
  }

 private:
  int N() const { return loop_.nodes() - 1; }
  double noise() { return sp_.sensors.noise > 0 ? sp_.sensors.noise * gauss_(rng_) : 0.0; }
  double torque(const Eigen::VectorXd& x, double y0, double yl) const { return loop_.law_torque(x, y0, yl); }
  void sample(const Eigen::VectorXd& x, double n0, double nl) {
    y0_ = x(0) + n0;
    yl_ = x(N()) + nl;
    if (law_) {
      const StateLayout L = loop_.layout();
      const double tau = law_(LawReading::of(t_, {y0_, yl_, x(L.v() + N())}, x, loop_.nodes()));
      if (!std::isfinite(tau))
        throw std::invalid_argument("the law of one's own returned " + format_number(tau) +
                                    " at t = " + format_number(t_) + " (a torque must be finite)");
      tau_held_ = std::clamp(tau, -sp_.tau_max, sp_.tau_max);
    } else {
      tau_held_ = torque(x, y0_, yl_);
    }
  }

  const ClosedLoop& loop_;
  const SegmentSpec& sp_;
  double dt_;
  bool held_ = false;
  std::mt19937_64 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
  Eigen::VectorXd f_, noise_map_0_, noise_map_l_;
  UserLaw law_;
  double n0_ = 0.0, nl_ = 0.0, y0_ = 0.0, yl_ = 0.0, tau_held_ = 0.0, next_sample_ = 0.0, t_ = 0.0;
  long long samples_ = 0;  // the samples taken since t = 0 (the next is due at samples_ T)
};

// ---- the exact path: x(t) = x* + V e^{Lambda t} c for the linear loop x' = M x + f, with
// x* = -M^{-1} f and c = V^{-1} (x(0) - x*); every cost an exact integral of a quadratic form.

using CVec = Eigen::VectorXcd;
using CMat = Eigen::MatrixXcd;

// phi(mu) = int_0^T e^{mu t} dt.
std::complex<double> phi(std::complex<double> mu, double T) {
  const std::complex<double> z = mu * T;
  if (std::abs(z) < 1e-4) return T * (1.0 + z / 2.0 + z * z / 6.0 + z * z * z / 24.0);
  return (std::exp(z) - 1.0) / mu;
}

// The time integrals of the modes over [0, T]: phi(lambda_k) and phi(lambda_j + lambda_k), computed
// once and shared by every cost.
struct ModeIntegrals {
  CVec single;
  CMat pair;
  double T = 0;
  ModeIntegrals(const CVec& lam, double t_end) : single(lam.size()), pair(lam.size(), lam.size()), T(t_end) {
    for (Eigen::Index k = 0; k < lam.size(); ++k) {
      single(k) = phi(lam(k), T);
      for (Eigen::Index j = 0; j <= k; ++j) pair(j, k) = pair(k, j) = phi(lam(j) + lam(k), T);
    }
  }
};

// int_0^T e(t)' W e(t) dt for e(t) = e* + H e^{Lambda t} 1 (H: m x n, one column a mode).
double quadratic_integral(const Eigen::VectorXd& estar, const CMat& H, const Eigen::VectorXd& W,
                          const ModeIntegrals& I) {
  const CVec cross = H.transpose() * (W.asDiagonal() * estar).cast<std::complex<double>>();
  const CMat gram = H.transpose() * W.asDiagonal() * H;
  const std::complex<double> acc = 2.0 * cross.cwiseProduct(I.single).sum() + gram.cwiseProduct(I.pair).sum();
  return I.T * estar.dot(W.asDiagonal() * estar) + acc.real();
}

// The linear loop's equilibrium x* and its eigen-decomposition, x(t) - x* = P e^{Lambda t} 1 (P =
// V diag(c), c the initial state's coordinates); false with res's status and message when the
// decomposition fails or its eigenvectors are too ill-conditioned to carry the initial state.
bool decompose(const ClosedLoop& loop, Eigen::VectorXd& xstar, CVec& lam, CMat& P, SimulationResult& res) {
  const Eigen::MatrixXd M(loop.matrix());
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(M);
  xstar = -lu.solve(loop.forcing());
  const Eigen::EigenSolver<Eigen::MatrixXd> es(M);
  if (es.info() != Eigen::Success || !xstar.allFinite()) {
    res.status = Status::singular;
    res.message = exact_scheme() + ": the eigen-decomposition of the closed loop failed";
    return false;
  }
  lam = es.eigenvalues();
  const CMat V = es.eigenvectors();
  const Eigen::PartialPivLU<CMat> vlu(V);
  const CVec c = vlu.solve((loop.initial_state() - xstar).cast<std::complex<double>>());
  const double residual = (V * c - (loop.initial_state() - xstar).cast<std::complex<double>>()).norm() /
                          std::max(1e-300, (loop.initial_state() - xstar).norm());
  if (!c.allFinite() || !(residual < 1e-8)) {
    res.status = Status::singular;
    res.message = exact_scheme() +
                  ": the eigenvectors of the closed loop are too ill-conditioned "
                  "(residual " +
                  format_number(residual) + "); use crank_nicolson";
    return false;
  }
  P = V * c.asDiagonal();
  return true;
}

SimulationResult simulate_exact(const ClosedLoop& loop, const SimulationOptions& o, const StepPlan& plan) {
  const auto t0 = detail::Clock::now();
  SimulationResult res;
  const SegmentSpec& sp = loop.spec();
  res.scheme = TimeScheme::exact;
  if (o.stop && o.stop()) {
    res.status = Status::failed;
    res.message = "stopped before the run (time limit)";
    return res;
  }
  check_scheme(sp, o);
  Eigen::VectorXd xstar;
  CVec lam;
  CMat P;  // x(t) - x* = P e^{Lambda t} 1
  if (!decompose(loop, xstar, lam, P, res)) return res;
  const int n = loop.nodes(), N = n - 1;
  const Eigen::VectorXd W = Eigen::Map<const Eigen::VectorXd>(loop.weights().data(), n);
  Eigen::RowVectorXd K = loop.law_x();  // tau = K x + tau0
  K(0) += loop.law_y()(0);
  K(N) += loop.law_y()(1);
  const ModeIntegrals I(lam, o.t_end);
  const CMat Hq = P.topRows(n), Ho = P.topRows(n) - P.middleRows(n, n);
  res.ise = quadratic_integral(xstar.head(n) - loop.reference(), Hq, W, I);
  res.observer_ise = quadratic_integral(xstar.head(n) - xstar.segment(n, n), Ho, W, I);
  const CMat Ht = K * P;
  const double taustar = K.dot(xstar) + loop.law_offset();
  res.effort = quadratic_integral(Eigen::VectorXd::Constant(1, taustar), Ht, Eigen::VectorXd::Ones(1), I);
  // The torque at every step time (its largest value), the state at the recording times.
  Recorder rec(loop, o, plan.dt, res);
  const CVec step = (lam * plan.dt).array().exp();
  CVec z = CVec::Ones(lam.size());
  auto state = [&](const CVec& zz) -> Eigen::VectorXd { return xstar + (P * zz).real(); };
  auto torque = [&](const CVec& zz) { return taustar + (Ht * zz)(0).real(); };
  rec.record(0.0, state(z), torque(z));
  res.max_abs_tau = std::abs(torque(z));
  for (long long k = 1; k <= plan.steps; ++k) {
    z = z.cwiseProduct(step);
    if (k % 64 == 0) z = (lam * (k * plan.dt)).array().exp();  // no drift of the recurrence
    res.max_abs_tau = std::max(res.max_abs_tau, std::abs(torque(z)));
    if (k % plan.every == 0 || k == plan.steps) rec.record(k * plan.dt, state(z), torque(z));
  }
  if (!std::isfinite(res.ise + res.effort + res.observer_ise + res.max_abs_tau)) {
    res.status = Status::diverged;
    res.message = exact_scheme() + ": the costs are not finite (the loop diverges)";
    return res;
  }
  res.steps = 0;
  series_metrics(loop, o.t_end, res);
  if (!all_finite(res)) {
    res.status = Status::diverged;
    res.message = exact_scheme() + ": the metrics are not finite (the loop diverges)";
    return res;
  }
  res.status = Status::success;
  res.wall_time_s = detail::seconds_since(t0);
  return res;
}

}  // namespace

// One Crank–Nicolson step of x' = M x + f + load(x) (the sine-Gordon plant, MATH.md §15): the load
// by the trapezoid rule, its value at the step's end found by fixed-point iteration, each sweep one
// solve with the factored matrix. A sweep contracts by about (dt/2)^2 max|load'|, so a handful reach
// rounding; false when 50 do not.
bool detail::trapezoid_step(TimeStepper& stepper, double t, const Eigen::VectorXd& start,
                            const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& end_forcing,
                            Eigen::VectorXd& x) {
  const Eigen::VectorXd x0 = x;
  Eigen::VectorXd end = end_forcing(x0);
  for (int sweep = 0; sweep < 50; ++sweep) {
    x = x0;
    stepper.step(t, x, [&](double at) -> const Eigen::VectorXd& { return at == t ? start : end; });
    Eigen::VectorXd next = end_forcing(x);
    const double change = (next - end).lpNorm<Eigen::Infinity>();
    end = std::move(next);
    if (!(change > 1e-13 * std::max(1.0, end.lpNorm<Eigen::Infinity>()))) return std::isfinite(change);
  }
  return false;
}

bool detail::load_step(TimeStepper& stepper, const ClosedLoop& loop, double t, const Eigen::VectorXd& f,
                       Eigen::VectorXd& x) {
  // The forcing is returned as a vector, not as an expression over the temporary load(y).
  const auto end_forcing = [&](const Eigen::VectorXd& y) -> Eigen::VectorXd { return f + loop.load(y); };
  return trapezoid_step(stepper, t, f + loop.load(x), end_forcing, x);
}

std::string nonlinearity(const SegmentSpec& sp) {
  if (sp.rod.model == PlantModel::sine_gordon)
    return "the plant is nonlinear (the sine-Gordon plant: its load c sin q)";
  if (sp.sensors.noise > 0) return "the sensors are noisy (" + member_name<SensorSpec>("noise") + " > 0)";
  if (sp.sensors.sample_period > 0)
    return "the sensors are sampled (" + member_name<SensorSpec>("sample_period") + " > 0)";
  if (std::isfinite(sp.tau_max)) return "the torque saturates (" + member_name<SegmentSpec>("tau_max") + ")";
  return "";
}

void check_scheme(const SegmentSpec& spec, const SimulationOptions& o) {
  if (o.scheme != TimeScheme::exact) return;
  if (const std::string why = nonlinearity(spec); !why.empty())
    throw FieldError(
        member_name<SimulationOptions>("scheme"),
        "= exact needs a linear loop (continuous noise-free sensing, no saturation), but " + why);
}

SchemeChoice choose_scheme(const ClosedLoop& loop, TimeScheme requested) {
  if (requested != TimeScheme::automatic) return {requested, ""};
  if (const std::string why = nonlinearity(loop.spec()); !why.empty())
    return {TimeScheme::crank_nicolson, "auto: " + why};
  const int n = static_cast<int>(loop.initial_state().size());
  if (n > exact_state_limit)
    return {TimeScheme::crank_nicolson, "auto: " + std::to_string(n) + " state variables (exact up to " +
                                            std::to_string(exact_state_limit) + ")"};
  return {TimeScheme::exact, "auto: the loop is linear"};
}

namespace {

// The loop on the rod (rod_loop.cpp), which is stepped.
SimulationResult on_rod(const ClosedLoop& loop, const SimulationOptions& o) {
  if (o.scheme != TimeScheme::automatic && o.scheme != TimeScheme::crank_nicolson)
    throw FieldError(
        member_name<SimulationOptions>("scheme"),
        "= " + to_string(o.scheme) + " needs the linear plant; on the rod the loop is stepped: use auto");
  return detail::simulate_on_rod(loop, o);
}

// The stepped run with res.scheme: the series, the integrals and the metrics into res (its status
// set on a failure, left not_computed on success).
void stepped(const ClosedLoop& loop, const SimulationOptions& o, const StepPlan& plan, SimulationResult& res) {
  InputPath inputs(loop, plan.dt, o.law);
  const auto stepper =
      make_stepper(stepper_of(res.scheme), inputs.held() ? loop.open_matrix() : loop.matrix(), plan.dt);
  if (!stepper->ok()) {
    res.status = stepper->status();
    res.message = stepper->message();
    return;
  }
  Recorder rec(loop, o, plan.dt, res);
  Eigen::VectorXd x = loop.initial_state();
  double tau = inputs.start(x);
  rec.record(0.0, x, tau);
  res.max_abs_tau = std::abs(tau);
  RunningIntegral ise(plan.dt, std::pow(rec.tracking_error(x), 2)),
      oise(plan.dt, std::pow(rec.observer_error(x), 2)), effort(plan.dt, tau * tau);
  for (long long k = 0; k < plan.steps; ++k) {
    const double t = k * plan.dt;
    if (o.stop && k % 64 == 0 && o.stop()) {
      res.status = Status::failed;
      res.message = "stopped at t = " + format_number(t) + " of " + format_number(o.t_end) + " (time limit)";
      return;
    }
    const Eigen::VectorXd& f = inputs.forcing_for_step(k, t, x);
    if (!loop.nonlinear()) {
      stepper->step(t, x, [&f](double) -> const Eigen::VectorXd& { return f; });
    } else if (!detail::load_step(*stepper, loop, t, f, x) && x.allFinite()) {
      res.status = Status::failed;
      res.message = "the sine-Gordon load's iteration did not converge at t = " + format_number(t) +
                    " (reduce simulation.dt)";
      return;
    }
    if (!x.allFinite()) {
      res.status = Status::diverged;
      res.message = "simulation diverged (non-finite state) at t = " + format_number(t + plan.dt);
      return;
    }
    tau = inputs.torque_after_step(x);
    res.max_abs_tau = std::max(res.max_abs_tau, std::abs(tau));
    ise.add(std::pow(rec.tracking_error(x), 2));
    oise.add(std::pow(rec.observer_error(x), 2));
    effort.add(tau * tau);
    if ((k + 1) % plan.every == 0 || k + 1 == plan.steps) rec.record((k + 1) * plan.dt, x, tau);
  }
  res.steps = plan.steps;
  res.ise = ise.value();
  res.effort = effort.value();
  res.observer_ise = oise.value();
  series_metrics(loop, o.t_end, res);
  if (!all_finite(res)) {
    res.status = Status::diverged;
    res.message = "simulation diverged: its costs or metrics are not finite (the state reached " +
                  format_number(x.cwiseAbs().maxCoeff()) + ")";
    return;
  }
}

}  // namespace

SimulationResult simulate(const ClosedLoop& loop, const SimulationOptions& o) {
  o.validate();
  if (!loop.ok()) throw std::invalid_argument("simulate: " + loop.message());
  if (o.scheme == TimeScheme::modal)
    throw std::invalid_argument(
        member_name<SimulationOptions>("scheme") +
        " = modal gives the tuning costs only (no time series): use auto or exact for a run");
  const auto t0 = detail::Clock::now();
  SimulationResult res;
  const StepPlan plan = plan_steps(o);
  if (o.law && o.scheme == TimeScheme::exact)
    throw FieldError(member_name<SimulationOptions>("scheme"),
                     "= exact needs a linear loop; a law of one's own (SimulationOptions::law) is stepped");
  if (loop.spec().rod.model == PlantModel::rod) return on_rod(loop, o);
  if (loop.nonlinear() && o.scheme == TimeScheme::rk4)
    throw FieldError(member_name<SimulationOptions>("scheme"),
                     "= rk4 steps a linear loop; the sine-Gordon plant is stepped by crank_nicolson (auto)");
  if (o.scheme == TimeScheme::exact) return simulate_exact(loop, o, plan);
  auto [scheme, reason] = choose_scheme(loop, o.scheme);
  if (o.law && scheme == TimeScheme::exact) {
    scheme = TimeScheme::crank_nicolson;
    reason = "auto: a law of one's own is held over each sample period (not a linear loop): Crank-Nicolson";
  }
  if (scheme == TimeScheme::exact) {
    SimulationResult e = simulate_exact(loop, o, plan);
    e.scheme_reason = reason;
    if (e.ok() || e.status == Status::diverged) return e;
    scheme = TimeScheme::crank_nicolson;
    reason = "auto: the exact scheme failed (" + e.message + ")";
  }
  res.scheme = scheme;
  res.scheme_reason = reason;
  stepped(loop, o, plan, res);
  if (res.status == Status::not_computed) res.status = Status::success;
  res.wall_time_s = detail::seconds_since(t0);
  return res;
}

namespace {

// The plant alone: x = [q, q_t], x' = M x + f(t).
SparseMatrix plant_matrix(const PlantCoefficients& p, const Taper& taper, const SpaceGrid& g) {
  const int n = g.N + 1;
  std::vector<Eigen::Triplet<double>> t;
  for (int j = 0; j < n; ++j) t.emplace_back(j, n + j, 1.0);
  detail::add_plant_rows(t, g, p, taper, n, 0, n);
  SparseMatrix M(2 * n, 2 * n);
  M.setFromTriplets(t.begin(), t.end());
  M.makeCompressed();
  return M;
}

// Discrete energy 1/2 v'W I v - 1/2 q'W c R q + 1/2 a sum e_{j+1/2} (q_{j+1} - q_j)^2 / h (I, R: the
// profiles i, r at the nodes; all 1 for the uniform segment), conserved by the conservative scheme.
double plant_energy(const PlantCoefficients& p, const Taper& taper, const SpaceGrid& g,
                    const Eigen::VectorXd& x) {
  const int n = g.N + 1;
  const double l = p.l;
  double e = 0.0;
  for (int j = 0; j < n; ++j) {
    const double s = g.s[j];
    e += 0.5 * g.w[j] * (taper.i(s, l) * x(n + j) * x(n + j) - taper.reaction(p.c, s, l) * x(j) * x(j));
  }
  for (int j = 0; j < g.N; ++j)
    e += 0.5 * p.a * taper.e(g.s[j] + 0.5 * g.h, l) * std::pow(x(j + 1) - x(j), 2) / g.h;
  return e;
}

}  // namespace

PlantRun simulate_plant(const PlantCoefficients& p, int N, double t_end, double dt,
                        const std::function<double(double)>& q0, const std::function<double(double)>& v0,
                        const std::function<double(double)>& torque,
                        const std::function<double(double, double)>& source, bool record_energy, Stepper kind,
                        const Taper& taper) {
  p.validate();
  taper.validate();
  if (N < 4) throw std::invalid_argument("simulation.N must be >= 4, got " + std::to_string(N));
  SimulationOptions so;
  so.t_end = t_end;
  so.dt = dt;
  so.output_interval = dt;
  so.validate();
  const SpaceGrid g = space_grid(SpaceScheme::finite_difference, p.l, N);
  const int n = N + 1;
  const StepPlan plan = plan_steps(so);
  const double torque_gain = detail::boundary_flux(g, p, taper, N) * p.d;  // the flux e q_s(l) = d tau
  // The forcing at the last two times asked for (Crank–Nicolson asks for t and t + dt; the next
  // step asks for t + dt again).
  struct Cached {
    double t = NAN;
    Eigen::VectorXd f;
  } cache[2];
  int slot = 0;
  const Forcing forcing = [&](double time) -> const Eigen::VectorXd& {
    for (auto& c : cache)
      if (c.t == time) return c.f;
    Cached& c = cache[slot];
    slot = 1 - slot;
    c.t = time;
    c.f = Eigen::VectorXd::Zero(2 * n);
    if (source)
      for (int j = 0; j < n; ++j) c.f(n + j) = source(time, g.s[j]);
    if (torque) c.f(n + N) += torque_gain * torque(time);
    return c.f;
  };
  Eigen::VectorXd x(2 * n);
  for (int j = 0; j < n; ++j) {
    x(j) = q0 ? q0(g.s[j]) : 0.0;
    x(n + j) = v0 ? v0(g.s[j]) : 0.0;
  }
  PlantRun run;
  run.dt = plan.dt;
  run.steps = plan.steps;
  if (record_energy) run.energy.push_back(plant_energy(p, taper, g, x));
  const auto stepper = make_stepper(kind, plant_matrix(p, taper, g), plan.dt);
  if (!stepper->ok()) throw std::runtime_error(stepper->message());
  for (long long k = 0; k < plan.steps; ++k) {
    stepper->step(k * plan.dt, x, forcing);
    if (record_energy) run.energy.push_back(plant_energy(p, taper, g, x));
  }
  run.q.assign(x.data(), x.data() + n);
  run.v.assign(x.data() + n, x.data() + 2 * n);
  return run;
}

}  // namespace hyperarm
