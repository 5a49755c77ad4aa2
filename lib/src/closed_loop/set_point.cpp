// The closed loop's steady state on its plant and the set-point study (set_point.hpp, MATH.md §15).
#include "hyperarm/set_point.hpp"

#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/timer.hpp"
#include "hyperarm/rules.hpp"
#include "observer/spectrum_detail.hpp"
#include "plant_rows.hpp"

namespace hyperarm {
namespace {

// M + d load / dx at x: the load's slope on the plant's rate rows, in its q columns.
SparseMatrix jacobian(const ClosedLoop& loop, const Eigen::VectorXd& x) {
  SparseMatrix J = loop.matrix();
  if (!loop.nonlinear()) return J;
  const StateLayout L = loop.layout();
  const Eigen::VectorXd slope = loop.load_slope(x.head(L.n));
  std::vector<Eigen::Triplet<double>> t;
  for (int j = 0; j < L.n; ++j) t.emplace_back(L.v() + j, L.q() + j, slope(j));
  SparseMatrix D(J.rows(), J.cols());
  D.setFromTriplets(t.begin(), t.end());
  J += D;
  J.makeCompressed();
  return J;
}

// Newton's iteration for M x + f + load(x) = 0 from x; false when it does not converge.
bool newton(const ClosedLoop& loop, Eigen::VectorXd& x, LoopEquilibrium& e) {
  const double scale = std::max(1.0, loop.forcing().lpNorm<Eigen::Infinity>());
  for (e.iterations = 0; e.iterations < 40; ++e.iterations) {
    const Eigen::VectorXd F = loop.matrix() * x + loop.forcing() + loop.load(x);
    e.residual = F.lpNorm<Eigen::Infinity>() / scale;
    if (!std::isfinite(e.residual)) return false;
    if (e.residual <= 1e-12) return true;
    Eigen::SparseLU<SparseMatrix> lu(jacobian(loop, x));
    if (lu.info() != Eigen::Success) return false;
    x -= lu.solve(F);
    if (x.head(loop.nodes()).cwiseAbs().maxCoeff() > 20.0) return false;  // left every branch near q^r
  }
  return false;
}

}  // namespace

void SetPointOptions::validate(const std::string& prefix) const {
  check_fields(*this, fields(), prefix);
  if (tips.empty()) throw FieldError(field_name(prefix, "tips"), "must hold at least one set point");
}

LoopEquilibrium loop_equilibrium(const ClosedLoop& loop) {
  if (!loop.ok()) throw std::invalid_argument("loop_equilibrium: " + loop.message());
  const auto t0 = detail::Clock::now();
  LoopEquilibrium e;
  const StateLayout L = loop.layout();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(L.size());
  x.segment(L.q(), L.n) = loop.reference();
  x.segment(L.q_hat(), L.n) = loop.reference();
  if (!newton(loop, x, e)) {
    e.status = Status::failed;
    e.message = "no steady state of the loop near its reference: Newton's iteration stopped at residual " +
                format_number(e.residual) + " after " + std::to_string(e.iterations) + " iterations";
    e.wall_time_s = detail::seconds_since(t0);
    return e;
  }
  const int N = L.n - 1;
  e.q.assign(x.data(), x.data() + L.n);
  e.tip_angle = x(L.q() + N);
  e.tip_error = e.tip_angle - (loop.spec().reference.active ? loop.spec().reference.tip_angle : 0.0);
  e.torque = loop.law_torque(x, x(L.q()), x(L.q() + N));
  SpectrumResult r;
  Eigen::VectorXcd values;
  if (!detail::dense_eigenvalues(Eigen::MatrixXd(jacobian(loop, x)), r, values)) {
    e.status = Status::not_finite;
    e.message = "the eigenvalues of the loop linearised at its steady state: " + r.message;
    e.wall_time_s = detail::seconds_since(t0);
    return e;
  }
  e.decay_rate = -values.real().maxCoeff();
  e.status = Status::success;
  e.wall_time_s = detail::seconds_since(t0);
  return e;
}

SetPointStudy set_point_study(const SegmentSpec& spec, const std::vector<double>& tips,
                              const std::optional<SimulationOptions>& run) {
  const auto t0 = detail::Clock::now();
  spec.validate();
  if (run) run->validate("simulation");
  for (double tip : tips) require_finite("tips", tip);
  SetPointStudy study;
  study.target_decay = detail::target_decay(spec);
  for (double tip : tips)
    for (Linearisation design : {Linearisation::none, Linearisation::equilibrium}) {
      SegmentSpec s = spec;
      s.reference.active = true;
      s.reference.tip_angle = tip;
      s.controller.linearise = design;
      SetPointRow row;
      row.tip_angle = tip;
      row.design = design;
      const ClosedLoop loop(s);
      if (!loop.ok()) {
        row.status = loop.status();
        row.message = loop.message();
        study.rows.push_back(row);
        continue;
      }
      const LoopEquilibrium e = loop_equilibrium(loop);
      row.status = e.status;
      row.message = e.message;
      row.wall_time_s = e.wall_time_s;
      if (e.ok()) {
        row.base_angle = e.q.front();
        row.decay_rate = e.decay_rate;
        row.decay_kept = e.decay_rate / study.target_decay;
        row.tip_error = e.tip_error;
        row.torque = e.torque;
      }
      if (run) {
        const SimulationResult r = simulate(loop, *run);
        if (r.ok() && !r.series.empty()) row.run_tip_error = r.series.back().ql - tip;
      }
      study.rows.push_back(row);
    }
  study.status = Status::success;
  study.wall_time_s = detail::seconds_since(t0);
  return study;
}

}  // namespace hyperarm
