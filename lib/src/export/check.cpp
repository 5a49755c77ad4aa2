// The exported controller in closed loop (export.hpp, run_controller): a plant discretised exactly
// at the sample period, driven by the controller's step, beside the continuous design on that plant.
#include <Eigen/Sparse>
#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <atomic>
#include <future>
#include <cstdio>
#include <cmath>
#include <stdexcept>

#include "hyperarm/arm.hpp"
#include "hyperarm/export.hpp"
#include "core/memory.hpp"
#include "core/timer.hpp"
#include "internal.hpp"

namespace hyperarm {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using namespace export_detail;

// Linear interpolation of the plant's nodal values (its grid `from`) at the nodes `to`: two entries
// a row (sparse: applied at every sample of a run).
Eigen::SparseMatrix<double, Eigen::RowMajor> interpolation(const std::vector<double>& from,
                                                           const std::vector<double>& to) {
  std::vector<Eigen::Triplet<double>> entries;
  for (std::size_t i = 0; i < to.size(); ++i) {
    const auto hi = std::upper_bound(from.begin(), from.end(), to[i]);
    const std::size_t k =
        std::min<std::size_t>(std::max<std::ptrdiff_t>(hi - from.begin(), 1), from.size() - 1);
    const double w = (to[i] - from[k - 1]) / (from[k] - from[k - 1]);
    entries.emplace_back(static_cast<int>(i), static_cast<int>(k - 1), 1.0 - w);
    entries.emplace_back(static_cast<int>(i), static_cast<int>(k), w);
  }
  Eigen::SparseMatrix<double, Eigen::RowMajor> I(static_cast<Eigen::Index>(to.size()),
                                                 static_cast<Eigen::Index>(from.size()));
  I.setFromTriplets(entries.begin(), entries.end());
  return I;
}

// The continuous design on the plant: z = (plant, observer), z' = Mc z + f, discretised exactly
// at T with the constant forcing as a last state held at 1: (z, 1)_{k+1} = X (z, 1)_k, X the
// augmented matrix's exponential (its last row e_last, since Mc's is zero).
struct DesignLoop {
  MatrixXd X;
  Eigen::RowVectorXd tau_row;  // tau = tau_row z + tau0
  double tau0 = 0.0;
};

DesignLoop design_loop(const ClosedLoop& loop, const MatrixXd& Mpp, const MatrixXd& bp, const MatrixXd& Cp,
                       double T, int inputs) {
  const StateLayout L = loop.layout();
  const std::vector<int> o = block_indices(L, true), p = block_indices(L, false);
  const MatrixXd Mopen = MatrixXd(loop.open_matrix());
  const MatrixXd Bc = observer_inputs(loop, Mopen, o, p, inputs == 3);
  const int np = static_cast<int>(Mpp.rows()), no = static_cast<int>(o.size()), m = inputs;
  Eigen::RowVectorXd K(no), D = Eigen::RowVectorXd::Zero(m);
  for (int i = 0; i < no; ++i) K(i) = loop.law_x()(o[i]);
  D(0) = loop.law_y()(0);
  D(1) = loop.law_y()(1);
  DesignLoop d;
  d.tau0 = loop.law_offset();
  d.tau_row.resize(np + no);
  d.tau_row << D * Cp, K;
  const MatrixXd Bu = Bc.leftCols(m), btau = Bc.col(m);
  MatrixXd Mc = MatrixXd::Zero(np + no + 1, np + no + 1);  // the last column: the constant forcing
  Mc.topLeftCorner(np, np) = Mpp;
  Mc.block(np, 0, no, np) = Bu * Cp;
  Mc.block(np, np, no, no) = submatrix(Mopen, o, o);
  MatrixXd b(np + no, 1);
  b << bp, btau;
  Mc.topLeftCorner(np + no, np + no) += b * d.tau_row;
  Mc.topRightCorner(np + no, 1) = b * d.tau0;
  for (int i = 0; i < no; ++i) Mc(np + i, np + no) += loop.bias()(o[i]);  // a linearised design's load
  d.X = (Mc * T).exp();  // the caller checks that it is finite
  return d;
}

// x_{k+1} = Phi x_k + Gamma u_k read through O, kB samples at a time: the outputs at sample
// k0 + j are O Phi^j x_{k0} + sum_{i<j} O Phi^{j-1-i} Gamma u_{k0+i}, and the state is stepped by
// Phi^kB once a block, so that a sample costs one product with O Phi^j (O's rows) instead of one
// with Phi (all of the state's). Gamma may have no column (no input).
class BlockedSeries {
 public:
  static constexpr int kB = 16;  // a power of two: Phi^kB by squaring
  BlockedSeries(const MatrixXd& Phi, const MatrixXd& Gamma, const MatrixXd& O, VectorXd x0)
      : x_(std::move(x0)), P_(kB), H_(kB), G_(kB), u_(kB, 0.0) {
    P_[0] = O;
    for (int j = 1; j < kB; ++j) P_[j] = P_[j - 1] * Phi;
    if (Gamma.cols() > 0) {
      G_[0] = Gamma.col(0);
      for (int l = 1; l < kB; ++l) G_[l] = Phi * G_[l - 1];
      for (int l = 0; l < kB; ++l) H_[l] = O * G_[l];
    }
    PB_ = Phi;
    for (int p = 1; p < kB; p *= 2) PB_ = PB_ * PB_;
  }
  // The outputs at the current sample.
  const VectorXd& outputs() {
    y_.noalias() = P_[j_] * x_;
    if (!H_[0].size()) return y_;
    for (int i = 0; i < j_; ++i) y_ += H_[j_ - 1 - i] * u_[i];
    return y_;
  }
  // The input held from the current sample to the next; then the next sample is current.
  void advance(double u) {
    u_[j_] = u;
    if (++j_ < kB) return;
    VectorXd x = PB_ * x_;
    if (G_[0].size())
      for (int i = 0; i < kB; ++i) x += G_[kB - 1 - i] * u_[i];
    x_ = std::move(x);
    j_ = 0;
  }

 private:
  VectorXd x_, y_;
  MatrixXd PB_;
  std::vector<MatrixXd> P_;
  std::vector<VectorXd> H_, G_;
  std::vector<double> u_;
  int j_ = 0;
};

// The continuous design's series (tip, torque, observer error at every sample) from
// (z, 1)_{k+1} = X (z, 1)_k, which no input drives.
struct DesignRun {
  std::vector<double> tip, tau, observer_error;
  double tau_ref = 0.0;
};
DesignRun design_series(const DesignLoop& d, const ClosedLoop& loop,
                        const Eigen::SparseMatrix<double, Eigen::RowMajor>& Iq, int tip, int np, int n,
                        const VectorXd& z0, long long samples, const std::atomic<bool>& cancel) {
  const Eigen::Index size = d.X.rows() - 1;
  MatrixXd O = MatrixXd::Zero(2 + n, size + 1);
  O(0, tip) = 1.0;
  O.block(1, 0, 1, size) = d.tau_row;
  O.block(2, 0, n, Iq.cols()) = MatrixXd(Iq);
  O.block(2, np, n, n) -= MatrixXd::Identity(n, n);
  VectorXd x0(size + 1);
  x0 << z0, 1.0;
  BlockedSeries series(d.X, MatrixXd(size + 1, 0), O, std::move(x0));
  DesignRun r;
  for (long long k = 0; k < samples && !cancel; ++k) {
    const VectorXd& y = series.outputs();
    r.tip.push_back(y(0));
    r.tau.push_back(y(1) + d.tau0);
    r.observer_error.push_back(loop.norm(y.tail(n)));
    series.advance(0.0);
  }
  return r;
}

// The differences of the two loops' series (ControllerRun's fields).
void summarise(ControllerRun& r, double tip_ref, double tau_ref) {
  const std::size_t n = r.t.size();
  double tau_sq = 0.0, gap_sq = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    r.tip_error = std::max(r.tip_error, std::abs(r.tip[k] - r.design_tip[k]));
    r.tip_scale = std::max(r.tip_scale, std::abs(r.design_tip[k] - tip_ref));
    r.tau_scale = std::max(r.tau_scale, std::abs(r.design_tau[k] - tau_ref));
    if (k + 1 < n) {  // the torque held over a period against the design's mean over it (trapezoid)
      const double e = std::abs(r.tau[k] - 0.5 * (r.design_tau[k] + r.design_tau[k + 1]));
      r.tau_error = std::max(r.tau_error, e);
      tau_sq += e * e;
    }
    const double gap = std::abs(r.observer_error[k] - r.design_observer_error[k]);
    r.observer_error_gap = std::max(r.observer_error_gap, gap);
    r.observer_error_scale = std::max(r.observer_error_scale, r.design_observer_error[k]);
    gap_sq += gap * gap;
  }
  r.tau_rms_error = std::sqrt(tau_sq / static_cast<double>(std::max<std::size_t>(n - 1, 1)));
  r.observer_error_rms_gap = std::sqrt(gap_sq / static_cast<double>(n));
}

void check_arguments(const ClosedLoop& loop, const DiscreteController& c, const ClosedLoop& plant,
                     double t_end) {
  if (!c.ok()) throw std::invalid_argument("run_controller: the controller was not exported: " + c.message);
  if (!plant.ok()) throw std::invalid_argument("run_controller: the plant's loop failed: " + plant.message());
  if (!(t_end > 0.0) || !std::isfinite(t_end))
    throw std::invalid_argument("run_controller: t_end must be positive and finite, got " +
                                format_number(t_end));
  if (plant.spec().plant.l != loop.spec().plant.l)
    throw std::invalid_argument("run_controller: the plant's length differs from the design's");
  // The seven recorded series, before they are grown into more than half of the machine's memory.
  const double samples = std::floor(t_end / c.options.sample_period) + 1.0,
               budget = detail::memory_budget_bytes();
  if (budget > 0.0 && 7.0 * 8.0 * samples > budget)
    throw FieldError("t_end", "= " + format_number(t_end) + " s is " + format_number(samples) +
                                  " samples at T = " + format_number(c.options.sample_period) +
                                  " s, whose series need about " +
                                  format_number(std::round(56.0 * samples / 1e8) / 10.0) +
                                  " GB: above half of this machine's memory (" +
                                  format_number(std::round(budget / 1e8) / 10.0) + " GB)");
}

}  // namespace

namespace {

ControllerRun not_finite(double T) {
  ControllerRun r;
  r.status = Status::not_finite;
  r.message = "the plant's discretisation over T = " + format_number(T) +
              " s is not finite (it grows past double's range over one period)";
  return r;
}

// The plant's readings (Cp's rows) and q at the observer's nodes (Iq), as BlockedSeries' outputs.
MatrixXd plant_outputs(const MatrixXd& Cp, const Eigen::SparseMatrix<double, Eigen::RowMajor>& Iq) {
  MatrixXd O = MatrixXd::Zero(Cp.rows() + Iq.rows(), Cp.cols());
  O.topRows(Cp.rows()) = Cp;
  O.block(Cp.rows(), 0, Iq.rows(), Iq.cols()) = MatrixXd(Iq);
  return O;
}

// The run with the continuous design's series beside it, summarised.
ControllerRun with_design(ControllerRun r, DesignRun d, double tip_ref, double T) {
  for (std::size_t k = 0; k < d.tip.size(); ++k)
    if (!std::isfinite(d.tip[k]) || !std::isfinite(d.tau[k]) || !std::isfinite(d.observer_error[k])) {
      r.status = Status::diverged;
      r.message =
          "the continuous design's loop is not finite at t = " + format_number(static_cast<double>(k) * T);
      return r;
    }
  r.design_tip = std::move(d.tip);
  r.design_tau = std::move(d.tau);
  r.design_observer_error = std::move(d.observer_error);
  summarise(r, tip_ref, d.tau_ref);
  r.status = Status::success;
  return r;
}

// The plant's block (plant_block), its sensors and its initial state. A nonlinear plant's
// linearisation about its reference x_r is affine, x' = M x + b tau + load(x_r) (MATH.md §15: M
// carries the load's slope there), its constant carried by a last state held at 1.
struct CheckedPlant {
  MatrixXd M, b, C;
  VectorXd x0;
};
CheckedPlant checked_plant(const ClosedLoop& plant, const std::vector<int>& p, int inputs) {
  auto [M, b] = plant_block(plant);
  MatrixXd C = sensor_rows(plant.layout(), inputs);
  const VectorXd init = plant.initial_state();
  const Eigen::Index np = static_cast<Eigen::Index>(p.size());
  VectorXd x0(np);
  for (Eigen::Index i = 0; i < np; ++i) x0(i) = init(p[i]);
  if (!plant.nonlinear()) return {std::move(M), std::move(b), std::move(C), std::move(x0)};
  VectorXd xr = VectorXd::Zero(plant.size());
  xr.segment(plant.layout().q(), plant.nodes()) = plant.reference();
  const VectorXd load = plant.load(xr);
  CheckedPlant a{MatrixXd::Zero(np + 1, np + 1), MatrixXd::Zero(np + 1, 1), MatrixXd::Zero(C.rows(), np + 1),
                 VectorXd(np + 1)};
  a.M.topLeftCorner(np, np) = M;
  for (Eigen::Index i = 0; i < np; ++i) a.M(i, np) = load(p[i]);
  a.b.topRows(np) = b;
  a.C.leftCols(np) = C;
  a.x0 << x0, 1.0;
  return a;
}

ControllerRun run_untimed(const ClosedLoop& configured, const DiscreteController& c, const ClosedLoop& plant,
                          double t_end, const ControllerStep& step, const std::function<bool()>& stop) {
  std::optional<ClosedLoop> own;
  const ClosedLoop& loop = exported_loop(configured, c.options, own);
  check_arguments(loop, c, plant, t_end);
  const double T = c.options.sample_period;
  const int m = c.inputs();
  const StateLayout Lp = plant.layout();
  const std::vector<int> p = block_indices(Lp, false), o = block_indices(loop.layout(), true);
  const CheckedPlant P = checked_plant(plant, p, m);
  const MatrixXd &Mpp = P.M, &bp = P.b, &Cp = P.C;
  const VectorXd& xp = P.x0;
  const int np = static_cast<int>(xp.size()), no = c.full_order, n = loop.nodes();
  const auto Iq = interpolation(plant.grid(), loop.grid());  // q at the observer's nodes
  const VectorXd design_init = loop.initial_state();
  VectorXd z(np + no);
  z.head(np) = xp;
  for (int i = 0; i < no; ++i) z(np + i) = design_init(o[i]);
  const long long samples = static_cast<long long>(std::floor(t_end / T + 1e-9)) + 1;
  // The continuous design's series on a thread of its own (no input drives it), beside the plant's
  // loop with the controller on this one (where `step` and `stop` are called).
  std::atomic<bool> cancel = false;
  auto design = std::async(std::launch::async, [&]() -> std::optional<DesignRun> {
    const DesignLoop d = design_loop(loop, Mpp, bp, Cp, T, m);
    if (!d.X.allFinite()) return std::nullopt;
    DesignRun run = design_series(d, loop, Iq, Lp.n - 1, np, n, z, samples, cancel);
    run.tau_ref = loop.reference_torque();
    return run;
  });
  const auto stop_design = [&](ControllerRun r) {
    cancel = true;
    design.wait();
    return r;
  };
  MatrixXd Phi, Gamma;
  if (!discretise(Mpp, bp, T, Discretization::zoh, Phi, Gamma)) return stop_design(not_finite(T));
  BlockedSeries series(Phi, Gamma, plant_outputs(Cp, Iq), xp);
  ControllerRun r;
  double pending = std::clamp(c.tau_ref, -c.tau_max, c.tau_max);  // computed at the previous sample (a delay)
  VectorXd xc, in(m + 1);
  for (long long k = 0; k < samples; ++k) {
    if (stop && k % 256 == 0 && stop()) {
      r.status = Status::failed;
      r.message = "stopped at t = " + format_number(k * T) + " of " + format_number(t_end);
      return stop_design(r);
    }
    const VectorXd& y = series.outputs();
    const VectorXd u = y.head(m), du = u - c.u_ref;
    if (k == 0) xc = c.x0 - c.x0_input * du;
    // The recursion (the exported matrices), fed the torque the arm receives.
    const double raw = (c.C * xc)(0) + (c.D * du)(0) + c.tau_ref;
    const double computed = std::clamp(raw, -c.tau_max, c.tau_max);
    r.saturated = r.saturated || computed != raw;
    double applied = c.options.delay_samples ? pending : computed;
    pending = computed;
    if (step) {
      const double coded = step(u.data());
      r.code_error = std::max(r.code_error, std::abs(coded - applied));
      applied = coded;
    }
    const VectorXd qhat = c.observer_map * xc + c.observer_input * du + c.observer_equilibrium;
    r.t.push_back(k * T);
    r.tip.push_back(y(1));  // yl = q(l)
    r.tau.push_back(applied);
    r.observer_error.push_back(loop.norm(y.tail(n) - qhat.head(n)));
    if (!std::isfinite(applied) || !y.allFinite()) {
      r.status = Status::diverged;
      r.message = "the loop is not finite at t = " + format_number(k * T);
      return stop_design(r);
    }
    in << du, applied - c.tau_ref;
    xc = c.A * xc + c.B * in;
    series.advance(applied);
  }
  std::optional<DesignRun> d = design.get();
  if (!d) return not_finite(T);
  return with_design(std::move(r), std::move(*d), loop.reference()(n - 1), T);
}

}  // namespace

ControllerRun run_controller(const ClosedLoop& configured, const DiscreteController& c,
                             const ClosedLoop& plant, double t_end, const ControllerStep& step,
                             const std::function<bool()>& stop) {
  return detail::timed([&] { return run_untimed(configured, c, plant, t_end, step, stop); });
}

namespace {

// The exported controller (its matrices) on the nonlinear plant of `fine`, from the same initial
// state as the check's linear run: the tip at every sample, or the time at which it diverged.
struct NonlinearRun {
  std::vector<double> tip;
  double largest = 0.0;
  std::string failure;  // empty when the run reached t_end
  bool stopped = false;  // by the caller's stop()
};
NonlinearRun on_nonlinear_plant(SegmentSpec fine, const DiscreteController& c, long long samples,
                                const std::function<bool()>& stop) {
  fine.sensors.noise = 0.0;  // the linear run reads the sensors without noise
  fine.sensors.sample_period = 0.0;
  const double T = c.options.sample_period;
  const double steps = std::max(1.0, std::ceil(T / 0.01 - 1e-9));
  ArmSimulation arm({fine}, {.sample_period = T, .dt = T / steps});
  if (!arm.ok()) throw std::runtime_error("the nonlinear plant failed: " + arm.message());
  arm.reset(1);
  ControllerState law(c);
  NonlinearRun run;
  for (long long k = 0; k < samples; ++k) {
    if (stop && k % 256 == 0 && stop()) {
      run.failure = "stopped at t = " + format_number(static_cast<double>(k) * T);
      run.stopped = true;
      return run;
    }
    const SegmentReading& y = arm.sensors()[0];
    run.tip.push_back(y.yl);
    run.largest = std::max({run.largest, std::abs(y.y0), std::abs(y.yl)});
    if (k + 1 == samples) break;
    const double u[3] = {y.y0, y.yl, y.yl_rate};
    arm.step({law.step(u)});
    if (!arm.ok()) {
      run.failure = "diverged at t = " + format_number(static_cast<double>(k + 1) * T) + ": " + arm.message();
      return run;
    }
  }
  return run;
}

using export_detail::three_digits;

// The nonlinear run beside the linear one (ControllerCheck's nonlinear_* members), and its clause.
void nonlinear_check(ControllerCheck& k, const ControllerRun& linear, const NonlinearRun& run,
                     double set_point, std::string& why) {
  const std::string name = "the sine-Gordon plant";
  k.nonlinear_plant = "sine_gordon " + k.plant;
  k.nonlinear_largest_angle = run.largest;
  if (run.stopped) {
    k.status = Status::failed;
    k.message = "on " + name + ": " + run.failure;
    return;
  }
  if (!run.failure.empty()) {
    why += "on " + name + " the loop " + run.failure + "; ";
    k.relative_nonlinear_end_gap = k.nonlinear_departure = k.nonlinear_tip_error = NAN;
    return;
  }
  const double step = k.tip_step > 0.0 ? k.tip_step : 1.0;
  for (std::size_t i = 0; i < run.tip.size(); ++i)
    k.nonlinear_departure = std::max(k.nonlinear_departure, std::abs(run.tip[i] - linear.tip[i]) / step);
  k.nonlinear_final_tip = run.tip.back();
  k.linear_final_tip = linear.tip.back();
  k.nonlinear_tip_error = k.nonlinear_final_tip - set_point;
  k.relative_nonlinear_end_gap = std::abs(k.nonlinear_final_tip - k.linear_final_tip) / step;
  if (!(k.relative_nonlinear_end_gap <= k.tolerance))
    why += "on " + name + " the tip ends at " + three_digits(k.nonlinear_final_tip) + " rad, " +
           three_digits(k.relative_nonlinear_end_gap) + " of the step off the linearised plant's " +
           three_digits(k.linear_final_tip) + "; ";
  if (!(std::abs(k.nonlinear_tip_error) <= k.tolerance * step))
    why += "on " + name + " the tip ends " + three_digits(k.nonlinear_tip_error) + " rad off the set point " +
           three_digits(set_point) + " (more than " + three_digits(k.tolerance) + " of the step); ";
}
}  // namespace

ControllerCheck check_controller(const ClosedLoop& loop, const DiscreteController& c, double t_end,
                                 const ControllerStep& step, const std::function<bool()>& stop,
                                 double tolerance) {
  SegmentSpec fine = loop.spec();
  fine.N = std::max(256, loop.spec().space == SpaceScheme::finite_difference ? 2 * loop.spec().N : 256);
  fine.space = SpaceScheme::finite_difference;
  const ClosedLoop plant(fine);
  if (!plant.ok()) throw std::runtime_error("the fine plant failed: " + plant.message());
  const ControllerRun r = run_controller(loop, c, plant, t_end, step, stop);
  ControllerCheck k;
  k.wall_time_s = r.wall_time_s;
  if (!r.ok()) {
    k.status = r.status;
    k.message = r.message;
    return k;
  }
  const auto relative = [](double e, double scale) { return scale > 0.0 ? e / scale : e; };
  k.status = Status::success;
  k.plant = "finite_difference N = " + std::to_string(fine.N);
  k.t_end = t_end;
  k.samples = static_cast<int>(r.t.size());
  k.tolerance = tolerance;
  k.tip_error = r.tip_error;
  k.tip_step = r.tip_scale;
  k.relative_tip_error = r.relative_tip_error();
  k.torque_error = r.tau_error;
  k.torque_rms_error = r.tau_rms_error;
  k.torque_excursion = r.tau_scale;
  k.relative_torque_error = relative(r.tau_rms_error, r.tau_scale);
  k.observer_error_gap = r.observer_error_gap;
  k.observer_error_rms_gap = r.observer_error_rms_gap;
  k.relative_observer_error_gap = relative(r.observer_error_rms_gap, r.observer_error_scale);
  k.code_error = r.code_error;
  k.saturated = r.saturated;
  const double code_relative = relative(r.code_error, r.tau_scale);
  const double code_tolerance = c.options.precision == Precision::float32 ? 1e-3 : 1e-9;
  std::string why;
  if (r.saturated) why += "the torque saturated (actuator.tau_max), the continuous design is linear; ";
  if (!(k.relative_tip_error <= tolerance))
    why += "the tip angle is " + three_digits(k.relative_tip_error) + " of the step off the design's; ";
  if (!(k.relative_torque_error <= tolerance))
    why += "the torque is " + three_digits(k.relative_torque_error) +
           " of its excursion off the design's (root mean square); ";
  if (!(k.relative_observer_error_gap <= tolerance))
    why += "the observer error is " + three_digits(k.relative_observer_error_gap) +
           " of its largest off the design's (root mean square); ";
  if (!(code_relative <= code_tolerance))
    why += "the compiled code's torque is " + three_digits(code_relative) + " off the exported matrices'; ";
  if (plant.nonlinear())
    nonlinear_check(k, r, on_nonlinear_plant(fine, c, static_cast<long long>(r.t.size()), stop),
                    loop.reference()(loop.nodes() - 1), why);
  if (!k.ok()) return k;
  k.passed = why.empty();
  if (!why.empty()) why.resize(why.size() - 2);
  k.shortfall = why;
  return k;
}

std::string export_detail::three_digits(double v) {
  char b[48];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

}  // namespace hyperarm
