// The design as a discrete-time controller (export.hpp): the observer block of the loop's
// matrices, discretised for held inputs, its equilibrium at the reference, the modal reduction, and
// the sampled closed loop's spectral radius.
#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "hyperarm/export.hpp"

namespace hyperarm {

const FieldTable<ExportOptions>& ExportOptions::fields() {
  using S = ExportOptions;
  static const FieldTable<S> table = {
      field("sample_period", &S::sample_period, sample_period_rule, "s", "T: the controller's sample period"),
      field("order", &S::order, order_rule, "",
            "controller states kept (its slowest modes); 0 = all of the observer's"),
      field("method", &S::method, Range::finite(), "", "the discretisation for held inputs: zoh or tustin"),
      field("delay_samples", &S::delay_samples, delay_samples_rule, "",
            "1: the torque computed at a sample is applied at the next"),
      field("precision", &S::precision, Range::finite(), "",
            "the generated code's arithmetic: double or float"),
  };
  return table;
}

void ExportOptions::validate(const std::string& prefix) const { check_fields(*this, fields(), prefix); }

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Rows and columns of the observer's (q^, q^_t) and the plant's (q, q_t) in the loop's state.
std::vector<int> block_indices(const StateLayout& L, bool observer) {
  std::vector<int> idx;
  for (int j = 0; j < L.n; ++j) idx.push_back((observer ? L.q_hat() : L.q()) + j);
  for (int j = 0; j < L.n; ++j) idx.push_back((observer ? L.v_hat() : L.v()) + j);
  return idx;
}

MatrixXd submatrix(const MatrixXd& M, const std::vector<int>& rows, const std::vector<int>& cols) {
  MatrixXd S(rows.size(), cols.size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = 0; j < cols.size(); ++j) S(i, j) = M(rows[i], cols[j]);
  return S;
}

// x' = M x + G u with u held over T: x_{k+1} = Phi x_k + Gamma u_k.
void discretise(const MatrixXd& M, const MatrixXd& G, double T, Discretization method, MatrixXd& Phi,
                MatrixXd& Gamma) {
  const Eigen::Index n = M.rows(), m = G.cols();
  if (method == Discretization::zoh) {  // exp([[M, G], [0, 0]] T) = [[Phi, Gamma], [0, I]]
    MatrixXd Z = MatrixXd::Zero(n + m, n + m);
    Z.topLeftCorner(n, n) = M * T;
    Z.topRightCorner(n, m) = G * T;
    const MatrixXd E = Z.exp();
    Phi = E.topLeftCorner(n, n);
    Gamma = E.topRightCorner(n, m);
  } else {  // (I - T/2 M) x_{k+1} = (I + T/2 M) x_k + T G u_k
    const MatrixXd I = MatrixXd::Identity(n, n);
    const Eigen::PartialPivLU<MatrixXd> lu(I - 0.5 * T * M);
    Phi = lu.solve(I + 0.5 * T * M);
    Gamma = lu.solve(T * G);
  }
}

// The modes of Phi kept (the slowest: |log z| / T, the continuous rate |s|, smallest; a complex
// pair kept whole or not at all; the observer's modes share one decay, so |z| alone does not rank
// them) as a
// real realisation: A block diagonal, B = W^T Gamma, C = K V, x0 = W^T x0 (V the eigenvectors, W^T
// the rows of V^{-1}).
void reduce(DiscreteController& c, const MatrixXd& Phi, const MatrixXd& Gamma, const Eigen::RowVectorXd& K,
            const VectorXd& x0, int order) {
  const Eigen::EigenSolver<MatrixXd> es(Phi);
  const Eigen::VectorXcd z = es.eigenvalues();
  const Eigen::MatrixXcd V = es.eigenvectors();
  const Eigen::MatrixXcd W = V.inverse();
  std::vector<int> idx(static_cast<std::size_t>(z.size()));
  std::iota(idx.begin(), idx.end(), 0);
  const auto rate = [&](int i) { return std::abs(std::log(z(i))); };
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return rate(a) < rate(b); });
  std::vector<int> kept;  // real eigenvalues, and the member with Im > 0 of each pair
  int states = 0;
  double dropped = 0.0;
  for (int i : idx) {
    if (z(i).imag() < 0.0) continue;  // its partner stands for the pair
    const int size = z(i).imag() > 0.0 ? 2 : 1;
    if (states + size <= order) {
      kept.push_back(i);
      states += size;
    } else {
      if (dropped == 0.0) dropped = rate(i) / c.options.sample_period;
    }
  }
  c.A = MatrixXd::Zero(states, states);
  c.B = MatrixXd::Zero(states, Gamma.cols());
  c.C = Eigen::RowVectorXd::Zero(states);
  c.x0 = VectorXd::Zero(states);
  int r = 0;
  for (int i : kept) {
    const std::complex<double> lambda = z(i);
    const Eigen::RowVectorXcd b = W.row(i) * Gamma;
    const std::complex<double> k = (K * V.col(i))(0), w0 = (W.row(i) * x0)(0);
    if (lambda.imag() == 0.0) {
      c.A(r, r) = lambda.real();
      c.B.row(r) = b.real();
      c.C(r) = k.real();
      c.x0(r) = w0.real();
      r += 1;
    } else {  // zeta = w^T x, xi = (Re zeta, Im zeta); the pair's share of tau is 2 Re(k zeta)
      c.A(r, r) = c.A(r + 1, r + 1) = lambda.real();
      c.A(r, r + 1) = -lambda.imag();
      c.A(r + 1, r) = lambda.imag();
      c.B.row(r) = b.real();
      c.B.row(r + 1) = b.imag();
      c.C(r) = 2.0 * k.real();
      c.C(r + 1) = -2.0 * k.imag();
      c.x0(r) = w0.real();
      c.x0(r + 1) = w0.imag();
      r += 2;
    }
  }
  c.dropped = dropped;
}

// The observer's inputs (y0, yl[, dyl/dt], tau): B_y's and B_tau's observer rows, and the tip
// rate's column of the open matrix where it is injected (the only way the observer reads the plant).
MatrixXd observer_inputs(const ClosedLoop& loop, const MatrixXd& Mopen, const std::vector<int>& o,
                         const std::vector<int>& p, bool rate) {
  const StateLayout L = loop.layout();
  const int tip_rate = L.v() + L.n - 1, m = rate ? 3 : 2;
  const MatrixXd coupling = submatrix(Mopen, o, p);
  for (Eigen::Index j = 0; j < coupling.cols(); ++j)
    if (!(rate && p[j] == tip_rate) && coupling.col(j).cwiseAbs().maxCoeff() > 0.0)
      throw std::logic_error("export_controller: the observer reads the plant's state " +
                             std::to_string(p[j]));
  MatrixXd Bc(o.size(), m + 1);
  for (std::size_t i = 0; i < o.size(); ++i) {
    Bc(i, 0) = loop.input_y()(o[i], 0);
    Bc(i, 1) = loop.input_y()(o[i], 1);
    if (rate) Bc(i, 2) = Mopen(o[i], tip_rate);
    Bc(i, m) = loop.input_tau()(o[i]);
  }
  return Bc;
}

}  // namespace

DiscreteController export_controller(const ClosedLoop& loop, const ExportOptions& options) {
  options.validate("options");
  DiscreteController c;
  c.options = options;
  if (!loop.ok()) {
    c.status = loop.status();
    c.message = "the design failed: " + loop.message();
    return c;
  }
  const StateLayout L = loop.layout();
  const int n = L.n, N = n - 1;
  const std::vector<int> o = block_indices(L, true), p = block_indices(L, false);
  const int states = static_cast<int>(o.size());
  if (options.order > states)
    throw FieldError("options.order", "must be at most the observer's " + std::to_string(states) +
                                          " states (2 (N + 1) on this grid), got " +
                                          std::to_string(options.order));
  const Eigen::RowVectorXd& Kx = loop.law_x();
  double on_plant = 0.0;
  for (int i : p) on_plant = std::max(on_plant, std::abs(Kx(i)));
  if (on_plant > 0.0) {
    c.status = Status::not_applicable;
    c.message =
        "the law (controller.type = " + to_string(loop.spec().controller.type) +
        ") reads the true state, which no controller on the arm has: export an output-feedback design";
    return c;
  }
  const MatrixXd Mopen = MatrixXd(loop.open_matrix());
  const bool rate = loop.spec().observer.damping > 0.0;
  const int m = rate ? 3 : 2;
  const MatrixXd Bc = observer_inputs(loop, Mopen, o, p, rate);
  MatrixXd Phi, Gamma;
  discretise(submatrix(Mopen, o, o), Bc, options.sample_period, options.method, Phi, Gamma);
  if (!Phi.allFinite() || !Gamma.allFinite()) {
    c.status = Status::not_finite;
    c.message =
        "the discretisation of the observer is not finite at T = " + format_number(options.sample_period);
    return c;
  }
  Eigen::RowVectorXd K(states), D = Eigen::RowVectorXd::Zero(m);
  for (int i = 0; i < states; ++i) K(i) = Kx(o[i]);
  D(0) = loop.law_y()(0);
  D(1) = loop.law_y()(1);
  // The equilibrium at the reference's sensors: x = Phi x + Gamma_u u_r + Gamma_tau tau, tau = K x + D u_r + tau_0.
  c.u_ref = VectorXd::Zero(m);
  c.u_ref(0) = loop.reference()(0);
  c.u_ref(1) = loop.reference()(N);
  const VectorXd g_tau = Gamma.col(m);
  const double tau_u = (D * c.u_ref)(0) + loop.law_offset();
  const MatrixXd S = MatrixXd::Identity(states, states) - Phi - g_tau * K;
  const VectorXd xbar = S.partialPivLu().solve(Gamma.leftCols(m) * c.u_ref + g_tau * tau_u);
  c.tau_ref = (K * xbar)(0) + tau_u;
  c.tau_max = loop.spec().tau_max;
  c.D = D;
  const Eigen::VectorXd init = loop.initial_state();
  VectorXd x0(states);
  for (int i = 0; i < states; ++i) x0(i) = init(o[i]) - xbar(i);
  c.full_order = states;
  if (options.order == 0 || options.order == states) {
    c.A = Phi, c.B = Gamma, c.C = K, c.x0 = x0;
  } else {
    reduce(c, Phi, Gamma, K, x0, options.order);
  }
  if (!c.A.allFinite() || !c.B.allFinite() || !c.C.allFinite() || !std::isfinite(c.tau_ref)) {
    c.status = Status::not_finite;
    c.message = "the exported controller is not finite (the observer's modes could not be separated)";
    return c;
  }
  c.status = Status::success;
  return c;
}

double sampled_radius(const ClosedLoop& loop, const DiscreteController& c, const ClosedLoop* plant) {
  if (!c.ok()) throw std::invalid_argument("sampled_radius: the controller was not exported: " + c.message);
  const ClosedLoop& P = plant ? *plant : loop;
  if (!P.ok()) throw std::invalid_argument("sampled_radius: the plant's loop failed: " + P.message());
  const StateLayout L = P.layout();
  const int N = L.n - 1;
  const std::vector<int> p = block_indices(L, false);
  const int np = static_cast<int>(p.size()), nc = c.order(), m = c.inputs(), d = c.options.delay_samples;
  const MatrixXd Mopen = MatrixXd(P.open_matrix());
  MatrixXd bp(np, 1);
  for (int i = 0; i < np; ++i) bp(i, 0) = P.input_tau()(p[i]);
  MatrixXd Phi, Gamma;
  discretise(submatrix(Mopen, p, p), bp, c.options.sample_period, Discretization::zoh, Phi, Gamma);
  MatrixXd Cp = MatrixXd::Zero(m, np);  // y0 = q(0), yl = q(l), dyl/dt = q_t(l)
  Cp(0, 0) = 1.0;
  Cp(1, N) = 1.0;
  if (m == 3) Cp(2, L.n + N) = 1.0;
  // (plant, controller[, torque computed at the last sample]); tau = C x_c + D y, applied now or next.
  const int size = np + nc + d;
  MatrixXd F = MatrixXd::Zero(size, size);
  const MatrixXd Bu = c.B.leftCols(m), btau = c.B.col(m);
  const Eigen::RowVectorXd DCp = c.D * Cp;
  F.topLeftCorner(np, np) = Phi;
  F.block(np, 0, nc, np) = Bu * Cp;
  F.block(np, np, nc, nc) = c.A;
  if (d == 0) {
    F.topLeftCorner(np, np) += Gamma * DCp;
    F.block(0, np, np, nc) = Gamma * c.C;
    F.block(np, 0, nc, np) += btau * DCp;
    F.block(np, np, nc, nc) += btau * c.C;
  } else {
    F.block(0, np + nc, np, 1) = Gamma;
    F.block(np, np + nc, nc, 1) = btau;
    F.block(np + nc, 0, 1, np) = DCp;
    F.block(np + nc, np, 1, nc) = c.C;
  }
  const Eigen::VectorXcd z = F.eigenvalues();
  return z.cwiseAbs().maxCoeff();
}

}  // namespace hyperarm
