#include "hyperarm/closed_loop.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include "hyperarm/plant.hpp"

namespace hyperarm {

std::string to_string(ControllerType t) {
  switch (t) {
    case ControllerType::none: return "none";
    case ControllerType::paper: return "paper";
    case ControllerType::state_feedback: return "state_feedback";
    case ControllerType::output_feedback: return "output_feedback";
  }
  return "unknown";
}

ControllerType parse_controller_type(const std::string& s) {
  if (s == "none") return ControllerType::none;
  if (s == "paper") return ControllerType::paper;
  if (s == "state_feedback") return ControllerType::state_feedback;
  if (s == "output_feedback") return ControllerType::output_feedback;
  throw std::invalid_argument("controller.type must be one of none, paper, state_feedback, output_feedback; got '" + s + "'");
}

void ControllerSpec::validate(const std::string& prefix) const {
  require_finite(prefix + ".cbar", cbar);
  require_nonnegative(prefix + ".damping", damping);
}

void SegmentSpec::validate() const {
  plant.validate("plant");
  observer.validate("observer");
  controller.validate("controller");
  if (plant.b >= 0.0)
    throw std::invalid_argument("plant.b must be < 0 for a decaying observer target (w_tt = a w_ss + b w_t + cbar w), got " +
                                std::to_string(plant.b));
  if (observer.cbar >= 0.0)
    throw std::invalid_argument("observer.cbar must be < 0 for a decaying observer target, got " + std::to_string(observer.cbar));
  const bool backstepping = controller.type == ControllerType::state_feedback || controller.type == ControllerType::output_feedback;
  if (backstepping && controller.cbar >= 0.0)
    throw std::invalid_argument("controller.cbar must be < 0 for a decaying controller target, got " +
                                std::to_string(controller.cbar));
  if (!(tau_max > 0.0)) throw std::invalid_argument("actuator.tau_max must be > 0, got " + std::to_string(tau_max));
  require_nonnegative("sensors.noise", sensors.noise);
  require_nonnegative("sensors.sample_period", sensors.sample_period);
  require_nonnegative("simulation.viscosity", viscosity);
  if (N < 4 || N > 100000) throw std::invalid_argument("simulation.N must be in [4, 100000], got " + std::to_string(N));
  if (reference.active) require_finite("reference.tip_angle", reference.tip_angle);
  if (true_plant) {
    true_plant->validate("true_plant");
    if (true_plant->l != plant.l) throw std::invalid_argument("true_plant.l must equal plant.l");
  }
}

namespace {
using Trip = Eigen::Triplet<double>;
}

ClosedLoop::ClosedLoop(const SegmentSpec& spec) : spec_(spec) {
  spec_.validate();
  const PlantCoefficients& p = spec_.plant;
  const int N = spec_.N, n = N + 1, S = 4 * n;
  const double h = p.l / N, a = p.a;
  s_.resize(n);
  w_.assign(n, h);
  for (int j = 0; j < n; ++j) s_[j] = j * h;
  s_.back() = p.l;
  w_.front() = w_.back() = 0.5 * h;

  // Designs: observer (always simulated, its error is reported) and controller kernel.
  observer_ = design_observer(p, spec_.observer, spec_.observer_options);
  if (!observer_.ok()) {
    message_ = "observer design failed: " + observer_.message;
    return;
  }
  const bool backstepping = spec_.controller.type == ControllerType::state_feedback ||
                            spec_.controller.type == ControllerType::output_feedback;
  if (backstepping) {
    GoursatOptions ko = spec_.observer_options.kernel;
    if (spec_.observer_options.closed_form_kernels) ko.method = GoursatMethod::exact;
    kappa_ = solve_controller_kernel(p, spec_.controller.cbar, ko);
    if (!kappa_.ok()) {
      message_ = "controller kernel failed: " + kappa_.solution().summary().message;
      return;
    }
  }

  // Reference: the reachable steady state through the desired tip angle.
  qr_ = Eigen::VectorXd::Zero(n);
  if (spec_.reference.active) {
    const double tip = spec_.reference.curve ? spec_.reference.curve(p.l) : spec_.reference.tip_angle;
    const ReachableReference ref = reachable_reference(p, tip);
    if (!ref.ok) {
      message_ = "reference: " + ref.message;
      return;
    }
    tau_r_ = ref.torque;
    for (int j = 0; j < n; ++j) qr_(j) = ref.amplitude * steady_shape(p, s_[j]);
    if (spec_.reference.curve) {
      double e2 = 0.0;
      for (int j = 0; j < n; ++j) e2 += w_[j] * std::pow(spec_.reference.curve(s_[j]) - qr_(j), 2);
      projection_error_ = std::sqrt(e2);
    }
  }

  // Blocks.
  const int Q = 0, QH = n, V = 2 * n, VH = 3 * n;
  std::vector<Trip> t;
  const double r = a / (h * h);
  auto laplace = [&](int row0, int col0, double scale) {  // scale * a * L_N (Neumann ghosts) + ...
    for (int j = 0; j < n; ++j) {
      double left = r, right = r;
      if (j == 0) right = 2 * r;
      if (j == N) left = 2 * r;
      t.emplace_back(row0 + j, col0 + j, -2 * r * scale);
      if (j > 0) t.emplace_back(row0 + j, col0 + j - 1, left * scale);
      if (j < N) t.emplace_back(row0 + j, col0 + j + 1, right * scale);
    }
  };
  const PlantCoefficients& tp = spec_.true_plant ? *spec_.true_plant : p;  // simulated plant
  for (int j = 0; j < n; ++j) {
    t.emplace_back(Q + j, V + j, 1.0);
    t.emplace_back(QH + j, VH + j, 1.0);
    t.emplace_back(V + j, Q + j, tp.c);
    t.emplace_back(VH + j, QH + j, p.c);
    t.emplace_back(V + j, V + j, tp.b);
    t.emplace_back(VH + j, VH + j, p.b);
  }
  laplace(V, Q, tp.a / a);
  laplace(VH, QH, 1.0);
  if (spec_.viscosity > 0.0) {  // eta sqrt(a) h^2 Delta_h q_t, Delta_h = L_N (without a)
    const double sc = spec_.viscosity * std::sqrt(a) * h * h / a;
    laplace(V, V, sc);
    laplace(VH, VH, sc);
  }
  // Observer injection: G (y - C q^), G = [g0, gN].
  Eigen::VectorXd g0(n), gN(n);
  for (int j = 0; j < n; ++j) {
    g0(j) = observer_.k10(s_[j]);
    gN(j) = observer_.k11(s_[j]);
  }
  g0(0) -= 2 * a * observer_.k00 / h;
  gN(N) += 2 * a * observer_.k01 / h;
  By_ = Eigen::MatrixXd::Zero(S, 2);
  for (int j = 0; j < n; ++j) {
    t.emplace_back(VH + j, QH + 0, -g0(j));
    t.emplace_back(VH + j, QH + N, -gN(j));
    By_(VH + j, 0) = g0(j);
    By_(VH + j, 1) = gN(j);
  }
  Btau_ = Eigen::VectorXd::Zero(S);
  Btau_(V + N) = 2 * tp.a * tp.d / h;
  Btau_(VH + N) = 2 * a * p.d / h;
  Mopen_.resize(S, S);
  Mopen_.setFromTriplets(t.begin(), t.end());

  // The law.
  Kx_ = Eigen::RowVectorXd::Zero(S);
  switch (spec_.controller.type) {
    case ControllerType::none: break;
    case ControllerType::paper:
      Ky_(1) = -observer_.k01 / p.d;
      tau0_ = observer_.k01 * (spec_.reference.active ? qr_(N) : 0.0) / p.d;
      break;
    case ControllerType::state_feedback:
    case ControllerType::output_feedback: {
      const int qb = spec_.controller.type == ControllerType::state_feedback ? Q : QH;
      const int vb = spec_.controller.type == ControllerType::state_feedback ? V : VH;
      const double kll = kappa_(p.l, p.l), cd = spec_.controller.damping;
      for (int j = 0; j < n; ++j) {
        const KernelDerivatives kd = kappa_.at(p.l, s_[j]);
        Kx_(qb + j) += w_[j] * kd.ks / p.d;
        if (cd > 0) Kx_(vb + j) += cd * w_[j] * kd.k / p.d;
      }
      Kx_(qb + N) += kll / p.d;
      if (cd > 0) Kx_(vb + N) -= cd / p.d;
      // Track q^r: tau = tau_r + K_x (x - x^r).
      double kxr = 0.0;
      for (int j = 0; j < n; ++j) kxr += Kx_(qb + j) * qr_(j);
      tau0_ = tau_r_ - kxr;
      break;
    }
  }
  // Linear closed loop: M = M_open + B_y C + B_tau (K_x + K_y C); f = B_tau tau_0.
  std::vector<Trip> tl = t;
  for (int j = 0; j < n; ++j) {
    tl.emplace_back(VH + j, Q + 0, g0(j));
    tl.emplace_back(VH + j, Q + N, gN(j));
  }
  Eigen::RowVectorXd K = Kx_;
  K(Q + 0) += Ky_(0);
  K(Q + N) += Ky_(1);
  for (int col = 0; col < S; ++col) {
    if (K(col) == 0.0) continue;
    tl.emplace_back(V + N, col, Btau_(V + N) * K(col));
    tl.emplace_back(VH + N, col, Btau_(VH + N) * K(col));
  }
  M_.resize(S, S);
  M_.setFromTriplets(tl.begin(), tl.end());
  M_.makeCompressed();
  Mopen_.makeCompressed();
  f_ = Btau_ * tau0_;
  ok_ = true;
}

Eigen::VectorXd ClosedLoop::initial_state() const {
  const int n = nodes();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(size());
  for (int j = 0; j < n; ++j) {
    x(j) = spec_.initial_shape ? spec_.initial_shape(s_[j]) : 0.0;
    x(n + j) = spec_.initial_guess ? spec_.initial_guess(s_[j]) : 0.0;
  }
  return x;
}

double ClosedLoop::norm(const Eigen::Ref<const Eigen::VectorXd>& v) const {
  double s = 0.0;
  for (int j = 0; j < nodes(); ++j) s += w_[j] * v(j) * v(j);
  return std::sqrt(s);
}

SpectrumResult closed_loop_spectrum(const ClosedLoop& loop) {
  if (!loop.ok()) throw std::invalid_argument("closed_loop_spectrum: " + loop.message());
  const auto t0 = std::chrono::steady_clock::now();
  SpectrumResult r;
  r.discretisation = Discretisation::finite_difference;
  r.N = loop.spec().N;
  const Eigen::MatrixXd M = Eigen::MatrixXd(loop.matrix());
  Eigen::EigenSolver<Eigen::MatrixXd> es(M, false);
  if (es.info() != Eigen::Success) {
    r.message = "eigenvalue iteration did not converge";
    return r;
  }
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) r.eigenvalues.push_back(es.eigenvalues()(i));
  r.eigenvalues = slowest_modes(r.eigenvalues, -1);
  r.spectral_abscissa = spectral_abscissa(r.eigenvalues);
  r.ok = true;
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

std::vector<std::complex<double>> closed_loop_target(const SegmentSpec& spec, int modes) {
  const auto& p = spec.plant;
  auto v = target_spectrum(p.a, p.b, spec.observer.cbar, p.l, modes);
  auto c = target_spectrum(p.a, p.b, spec.controller.cbar, p.l, modes);
  v.insert(v.end(), c.begin(), c.end());
  return slowest_modes(v, -1);
}

void SimulationOptions::validate() const {
  if (!(t_end > 0.0) || !std::isfinite(t_end))
    throw std::invalid_argument("simulation.t_end must be > 0 (a non-empty time span), got " + std::to_string(t_end));
  if (!(dt > 0.0) || !std::isfinite(dt)) throw std::invalid_argument("simulation.dt must be > 0, got " + std::to_string(dt));
  if (dt > t_end) throw std::invalid_argument("simulation.dt must be <= simulation.t_end");
  if (!(output_interval > 0.0)) throw std::invalid_argument("simulation.output_interval must be > 0");
  for (double ts : shape_times)
    if (!(ts >= 0.0 && ts <= t_end)) throw std::invalid_argument("simulation.shape_times must lie in [0, t_end]");
}

SimulationResult simulate(const ClosedLoop& loop, const SimulationOptions& o) {
  o.validate();
  if (!loop.ok()) throw std::invalid_argument("simulate: " + loop.message());
  const auto t0 = std::chrono::steady_clock::now();
  SimulationResult res;
  const SegmentSpec& sp = loop.spec();
  const int n = loop.nodes(), N = n - 1;
  const long long steps = std::max<long long>(1, std::llround(o.t_end / o.dt));
  const double dt = o.t_end / steps;
  const int every = std::max(1, static_cast<int>(std::llround(o.output_interval / dt)));
  const bool held = sp.sensors.sample_period > 0.0 || std::isfinite(sp.tau_max);
  const SparseMatrix& M = held ? loop.open_matrix() : loop.matrix();
  std::unique_ptr<CrankNicolson> cn;
  std::unique_ptr<Rk4> rk;
  if (o.scheme == TimeScheme::crank_nicolson) {
    cn = std::make_unique<CrankNicolson>(M, dt);
    if (!cn->ok()) {
      res.message = cn->message();
      return res;
    }
  } else {
    rk = std::make_unique<Rk4>(M, dt);  // throws with the limit when dt is too large
  }
  std::mt19937_64 rng(sp.sensors.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  auto noise = [&]() { return sp.sensors.noise > 0 ? sp.sensors.noise * gauss(rng) : 0.0; };

  Eigen::VectorXd x = loop.initial_state();
  const Eigen::VectorXd& qr = loop.reference();
  std::vector<double> shape_times = o.shape_times;
  std::sort(shape_times.begin(), shape_times.end());
  std::size_t next_shape = 0;
  std::vector<double> tl, lo;  // for the decay fit
  double tau_held = 0.0, y0_held = 0.0, yl_held = 0.0, next_sample = 0.0;
  auto torque_now = [&](double y0, double yl) {
    double tau = loop.law_x().dot(x) + loop.law_y()(0) * y0 + loop.law_y()(1) * yl + loop.law_offset();
    return std::clamp(tau, -sp.tau_max, sp.tau_max);
  };
  // Trapezoid norms ||q - q^r|| and ||q - q^|| without temporaries (called every step).
  auto track_norm = [&]() {
    double acc = 0.0;
    for (int j = 0; j < n; ++j) acc += loop.weights()[j] * (x(j) - qr(j)) * (x(j) - qr(j));
    return std::sqrt(acc);
  };
  auto obs_norm = [&]() {
    double acc = 0.0;
    for (int j = 0; j < n; ++j) acc += loop.weights()[j] * (x(j) - x(n + j)) * (x(j) - x(n + j));
    return std::sqrt(acc);
  };
  auto record = [&](double t, double tau) {
    TimeSample ts;
    ts.t = t;
    ts.q0 = x(0);
    ts.ql = x(N);
    ts.qh0 = x(n);
    ts.qhl = x(n + N);
    ts.tau = tau;
    ts.observer_error = obs_norm();
    ts.tracking_error = track_norm();
    res.series.push_back(ts);
    while (next_shape < shape_times.size() && shape_times[next_shape] <= t + 0.5 * dt) {
      res.shapes.emplace_back(t, std::vector<double>(x.data(), x.data() + n));
      ++next_shape;
    }
  };
  const double tip_err0 = x(N) - qr(N);
  double max_tip = std::abs(tip_err0), ise = 0.0, effort = 0.0, oise = 0.0;
  double err_prev = track_norm();
  double oerr_prev = obs_norm();
  Eigen::VectorXd f0 = loop.forcing(), f1 = loop.forcing();
  Eigen::VectorXd fh = loop.forcing();
  double tau_rec = 0.0;
  // Linear mode: tau is a function of the state; computed for the record.
  auto tau_linear = [&](double n0, double nl) { return torque_now(x(0) + n0, x(N) + nl); };
  double n0 = noise(), nl = noise();
  tau_rec = held ? 0.0 : tau_linear(n0, nl);
  if (held) {
    y0_held = x(0) + n0;
    yl_held = x(N) + nl;
    tau_held = torque_now(y0_held, yl_held);
    tau_rec = tau_held;
    next_sample = sp.sensors.sample_period;
  }
  record(0.0, tau_rec);
  res.max_abs_tau = std::abs(tau_rec);
  double tau_prev = tau_rec;
  const Eigen::VectorXd noise_map = loop.input_y().col(0);  // observer injection of y0
  const Eigen::VectorXd noise_map_l = loop.input_y().col(1) + loop.input_tau() * loop.law_y()(1);
  const Eigen::VectorXd noise_map_0 = noise_map + loop.input_tau() * loop.law_y()(0);
  for (long long k = 0; k < steps; ++k) {
    const double t = k * dt;
    if (held) {
      if (sp.sensors.sample_period == 0.0 || t + 1e-12 * dt >= next_sample || k == 0) {
        if (k > 0) {
          y0_held = x(0) + noise();
          yl_held = x(N) + noise();
          tau_held = torque_now(y0_held, yl_held);
          if (sp.sensors.sample_period > 0.0)
            while (next_sample <= t + 1e-12 * dt) next_sample += sp.sensors.sample_period;
        }
      }
      f0 = loop.input_y().col(0) * y0_held + loop.input_y().col(1) * yl_held + loop.input_tau() * tau_held;
      f1 = f0;
      fh = f0;
      tau_rec = tau_held;
    } else if (sp.sensors.noise > 0.0) {
      // Noise held over the step, entering the observer (and the paper law) linearly.
      n0 = noise();
      nl = noise();
      f0 = loop.forcing() + noise_map_0 * n0 + noise_map_l * nl;
      f1 = f0;
      fh = f0;
    }
    if (cn) cn->step(x, f0, f1);
    else rk->step(x, f0, fh, f1);
    if (!x.allFinite()) {
      res.message = "simulation diverged (non-finite state) at t = " + std::to_string(t + dt);
      return res;
    }
    if (!held) tau_rec = tau_linear(sp.sensors.noise > 0 ? n0 : 0.0, sp.sensors.noise > 0 ? nl : 0.0);
    res.max_abs_tau = std::max(res.max_abs_tau, std::abs(tau_rec));
    const double err = track_norm();
    ise += 0.5 * dt * (err * err + err_prev * err_prev);
    err_prev = err;
    const double oerr = obs_norm();
    oise += 0.5 * dt * (oerr * oerr + oerr_prev * oerr_prev);
    oerr_prev = oerr;
    effort += 0.5 * dt * (tau_rec * tau_rec + tau_prev * tau_prev);
    tau_prev = tau_rec;
    const double tip = x(N) - qr(N);
    max_tip = std::max(max_tip, std::abs(tip));
    const double tn = (k + 1) * dt;
    if ((k + 1) % every == 0 || k + 1 == steps) record(tn, tau_rec);
  }
  res.steps = steps;
  res.ise = ise;
  res.effort = effort;
  res.observer_ise = oise;
  res.final_error = res.series.back().tracking_error;
  // Settling (2 % of the largest tip error) and overshoot.
  const double band = 0.02 * max_tip;
  res.settling_time = 0.0;
  double over = 0.0;
  for (const auto& s : res.series) {
    const double e = s.ql - qr(N);
    if (std::abs(e) > band) res.settling_time = s.t;
    if (tip_err0 != 0.0) over = std::max(over, -e * (tip_err0 > 0 ? 1.0 : -1.0));
  }
  res.overshoot = tip_err0 != 0.0 ? over / std::abs(tip_err0) : 0.0;
  // Observer decay: least squares of log ||q~|| over [t_end/4, t_end] above the round-off floor.
  const double e0 = res.series.front().observer_error;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int cnt = 0;
  for (const auto& s : res.series) {
    if (s.t < 0.25 * o.t_end || !(s.observer_error > 1e-11 * std::max(e0, 1e-300))) continue;
    const double y = std::log(s.observer_error);
    sx += s.t;
    sy += y;
    sxx += s.t * s.t;
    sxy += s.t * y;
    ++cnt;
  }
  res.observer_decay_rate = cnt >= 3 ? -(cnt * sxy - sx * sy) / (cnt * sxx - sx * sx) : 0.0;
  res.predicted_decay_rate = loop.observer().predicted_decay_rate;
  res.ok = true;
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

PlantRun simulate_plant(const PlantCoefficients& p, int N, double t_end, double dt,
                        const std::function<double(double)>& q0, const std::function<double(double)>& v0,
                        const std::function<double(double)>& torque, const std::function<double(double, double)>& source,
                        bool record_energy, TimeScheme scheme) {
  p.validate();
  if (N < 4) throw std::invalid_argument("simulation.N must be >= 4, got " + std::to_string(N));
  SimulationOptions so{.t_end = t_end, .dt = dt};
  so.validate();
  const int n = N + 1;
  const double h = p.l / N, r = p.a / (h * h);
  std::vector<Trip> t;
  for (int j = 0; j < n; ++j) {
    t.emplace_back(j, n + j, 1.0);
    t.emplace_back(n + j, j, -2 * r + p.c);
    t.emplace_back(n + j, n + j, p.b);
    if (j > 0) t.emplace_back(n + j, j - 1, j == N ? 2 * r : r);
    if (j < N) t.emplace_back(n + j, j + 1, j == 0 ? 2 * r : r);
  }
  SparseMatrix M(2 * n, 2 * n);
  M.setFromTriplets(t.begin(), t.end());
  M.makeCompressed();
  const long long steps = std::max<long long>(1, std::llround(t_end / dt));
  const double k = t_end / steps;
  auto forcing = [&](double time) {
    Eigen::VectorXd f = Eigen::VectorXd::Zero(2 * n);
    if (source)
      for (int j = 0; j < n; ++j) f(n + j) = source(time, j * h);
    if (torque) f(n + N) += 2 * p.a * p.d / h * torque(time);
    return f;
  };
  Eigen::VectorXd x(2 * n);
  for (int j = 0; j < n; ++j) {
    x(j) = q0 ? q0(j * h) : 0.0;
    x(n + j) = v0 ? v0(j * h) : 0.0;
  }
  std::vector<double> w(n, h);
  w.front() = w.back() = 0.5 * h;
  auto energy = [&]() {
    double e = 0.0;
    for (int j = 0; j < n; ++j) e += 0.5 * w[j] * (x(n + j) * x(n + j) - p.c * x(j) * x(j));
    for (int j = 0; j < N; ++j) e += 0.5 * p.a * std::pow(x(j + 1) - x(j), 2) / h;
    return e;
  };
  PlantRun run;
  run.dt = k;
  run.steps = steps;
  if (record_energy) run.energy.push_back(energy());
  std::unique_ptr<CrankNicolson> cn;
  std::unique_ptr<Rk4> rk;
  if (scheme == TimeScheme::crank_nicolson) {
    cn = std::make_unique<CrankNicolson>(M, k);
    if (!cn->ok()) throw std::runtime_error(cn->message());
  } else {
    rk = std::make_unique<Rk4>(M, k);
  }
  Eigen::VectorXd f0 = forcing(0.0);
  for (long long s = 0; s < steps; ++s) {
    const Eigen::VectorXd f1 = forcing((s + 1) * k);
    if (cn) cn->step(x, f0, f1);
    else rk->step(x, f0, forcing((s + 0.5) * k), f1);
    f0 = f1;
    if (record_energy) run.energy.push_back(energy());
  }
  run.q.assign(x.data(), x.data() + n);
  run.v.assign(x.data() + n, x.data() + 2 * n);
  return run;
}

std::vector<std::pair<double, double>> backbone(const std::vector<std::vector<double>>& profiles,
                                                const std::vector<double>& lengths) {
  if (profiles.size() != lengths.size()) throw std::invalid_argument("backbone: one length per segment");
  std::vector<std::pair<double, double>> pts{{0.0, 0.0}};
  double base = 0.0, X = 0.0, Y = 0.0;
  for (std::size_t i = 0; i < profiles.size(); ++i) {
    const auto& q = profiles[i];
    if (q.size() < 2) throw std::invalid_argument("backbone: a profile needs at least two nodes");
    const double h = lengths[i] / (q.size() - 1);
    for (std::size_t j = 1; j < q.size(); ++j) {
      const double th0 = base + q[j - 1], th1 = base + q[j];
      X += 0.5 * h * (std::cos(th0) + std::cos(th1));
      Y += 0.5 * h * (std::sin(th0) + std::sin(th1));
      pts.emplace_back(X, Y);
    }
    base += q.back();
  }
  return pts;
}

}  // namespace hyperarm
