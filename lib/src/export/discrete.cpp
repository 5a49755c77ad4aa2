// The design as a discrete-time controller (export.hpp): the observer block of the loop's
// matrices, discretised for held inputs, its equilibrium at the reference, the modal reduction, and
// the sampled closed loop's spectral radius.
#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "hyperarm/export.hpp"
#include "core/timer.hpp"
#include "internal.hpp"

namespace hyperarm {

void ExportOptions::validate(const std::string& prefix) const {
  check_fields(*this, fields(), prefix);
  if (degree > 0 && degree < 4)
    throw FieldError(
        prefix.empty() ? "degree" : prefix + ".degree",
        "must be 0 (the loop's own grid) or a spectral degree of at least 4, got " + std::to_string(degree));
}

namespace export_detail {

using Eigen::MatrixXd;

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

MatrixXd ramp_response(const MatrixXd& M, const MatrixXd& G, double T) {
  const Eigen::Index n = M.rows(), m = G.cols();
  MatrixXd Z = MatrixXd::Zero(n + 2 * m, n + 2 * m);  // w3 = e, w2 = (t / T) e, w1' = M w1 + G w2
  Z.topLeftCorner(n, n) = M * T;
  Z.block(0, n, n, m) = G * T;
  Z.block(n, n + m, m, m) = MatrixXd::Identity(m, m);
  return Z.exp().topRightCorner(n, m);
}

bool discretise(const MatrixXd& M, const MatrixXd& G, double T, Discretization method, MatrixXd& Phi,
                MatrixXd& Gamma) {
  const Eigen::Index n = M.rows(), m = G.cols();
  if (method != Discretization::tustin) {  // exp([[M, G], [0, 0]] T) = [[Phi, Gamma], [0, I]]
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
  return Phi.allFinite() && Gamma.allFinite();
}

// The only way the observer reads the plant is the tip rate's column, where it is injected.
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

PlantBlock plant_block(const ClosedLoop& plant) {
  const std::vector<int> p = block_indices(plant.layout(), false);
  PlantBlock out{submatrix(MatrixXd(plant.open_matrix()), p, p),
                 MatrixXd(static_cast<Eigen::Index>(p.size()), 1)};
  for (std::size_t i = 0; i < p.size(); ++i) out.b(static_cast<Eigen::Index>(i), 0) = plant.input_tau()(p[i]);
  return out;
}

MatrixXd sensor_rows(const StateLayout& L, int inputs) {
  MatrixXd Cp = MatrixXd::Zero(inputs, 2 * L.n);  // y0 = q(0), yl = q(l), dyl/dt = q_t(l)
  Cp(0, 0) = 1.0;
  Cp(1, L.n - 1) = 1.0;
  if (inputs == 3) Cp(2, 2 * L.n - 1) = 1.0;
  return Cp;
}

}  // namespace export_detail

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using namespace export_detail;

// The modes of Phi kept (the slowest: |log z| / T, the continuous rate |s|, smallest; a complex
// pair kept whole or not at all; the observer's modes share one decay, so |z| alone does not rank
// them) as a
// real realisation: A block diagonal, B = W^T Gamma, C = K V, x0 = W^T x0 (V the eigenvectors, W^T
// the rows of V^{-1}).
bool reduce(DiscreteController& c, const MatrixXd& Phi, const MatrixXd& Gamma, const Eigen::RowVectorXd& K,
            const VectorXd& x0, int order) {
  const Eigen::EigenSolver<MatrixXd> es(Phi);
  const Eigen::VectorXcd z = es.eigenvalues();
  const Eigen::MatrixXcd V = es.eigenvectors();
  const Eigen::MatrixXcd W = V.inverse();
  const double condition = V.cwiseAbs().colwise().sum().maxCoeff() * W.cwiseAbs().colwise().sum().maxCoeff();
  if (order == Phi.rows() && !(condition < 1e8)) return false;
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
  c.observer_map = MatrixXd::Zero(Phi.rows(), states);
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
      c.observer_map.col(r) = V.col(i).real();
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
      c.observer_map.col(r) = 2.0 * V.col(i).real();  // x = 2 Re(v zeta)
      c.observer_map.col(r + 1) = -2.0 * V.col(i).imag();
      r += 2;
    }
  }
  c.dropped = dropped;
  return true;
}

// foh's torque: the design's at the middle of the period it is held over, tau(t_k + T/2), from the
// observer's state predicted there (the model, the readings extrapolated from the last two, the
// torque held) and the readings extrapolated there; second order in T where holding tau_k is first.
// The previous readings join the state: (xi, du_{k-1}), du_{-1} = du_0.
void predict_midpoint(DiscreteController& c, const MatrixXd& M, const MatrixXd& Bc,
                      const Eigen::RowVectorXd& K, const Eigen::RowVectorXd& D) {
  const int m = c.inputs(), n = c.order(), full = c.full_order;
  const double h = 0.5 * c.options.sample_period;
  MatrixXd Ph, Gh;
  (void)discretise(M, Bc, h, Discretization::zoh, Ph, Gh);  // finite when the full period's is: checked after
  const MatrixXd Rh = ramp_response(M, Bc.leftCols(m), h);  // slope (du_k - du_{k-1}) / T over h: Rh / 2
  const double solve = 1.0 - (K * Gh.col(m))(0);            // tau_k appears on both sides (held from t_k)
  const Eigen::RowVectorXd a = K * Ph / solve;
  const Eigen::RowVectorXd now = (K * Gh.leftCols(m) + 0.5 * K * Rh + 1.5 * D) / solve;
  const Eigen::RowVectorXd before = -(0.5 * K * Rh + 0.5 * D) / solve;
  // x_k = observer_map xi + observer_input du_k: tau_k = a x_k + now du_k + before du_{k-1}.
  MatrixXd A = MatrixXd::Zero(n + m, n + m), B = MatrixXd::Zero(n + m, m + 1),
           R = MatrixXd::Zero(full, n + m);
  A.topLeftCorner(n, n) = c.A;
  B.topRows(n) = c.B;
  B.bottomLeftCorner(m, m) = MatrixXd::Identity(m, m);
  R.leftCols(n) = c.observer_map;
  Eigen::RowVectorXd C(n + m);
  C << a * c.observer_map, before;
  VectorXd x0(n + m);
  x0 << c.x0, VectorXd::Zero(m);
  MatrixXd x0_input(n + m, m);
  x0_input << c.x0_input, -MatrixXd::Identity(m, m);  // du_{-1} = du_0
  c.D = a * c.observer_input + now;
  c.A = A, c.B = B, c.C = C, c.x0 = x0, c.x0_input = x0_input, c.observer_map = R;
}

// The controller's matrices from the observer's discretisation (Phi, Gamma; M, Bc continuous):
// foh's change of state and its midpoint torque, the modes' real form, the reduction.
void realise(DiscreteController& c, const MatrixXd& Phi, MatrixXd Gamma, const Eigen::RowVectorXd& K,
             const Eigen::RowVectorXd& D, const VectorXd& x0, const MatrixXd& M, const MatrixXd& Bc,
             bool nodal) {
  const ExportOptions& options = c.options;
  const int states = static_cast<int>(Phi.rows()), m = static_cast<int>(D.size());
  c.observer_input = MatrixXd::Zero(states, m);
  MatrixXd Gx = MatrixXd::Zero(states, m);      // the first state's share of du_0 (foh)
  if (options.method == Discretization::foh) {  // x_k = xi_k + G2 du_k (sensors linear between samples)
    const MatrixXd G2 = ramp_response(M, Bc.leftCols(m), options.sample_period);
    Gamma.leftCols(m) += Phi * G2 - G2;
    c.observer_input = G2;
    Gx = G2;
  }
  MatrixXd both(states, Gamma.cols() + m);
  both << Gamma, Gx;
  // The modes' real block-diagonal form (all of them at order 0), unless its eigenvectors are too
  // ill-conditioned to carry the full controller (or asked for the nodal states): the matrices as they are.
  if (nodal ||
      (!reduce(c, Phi, both, K, x0, options.order == 0 ? states : options.order) && options.order == 0)) {
    c.A = Phi, c.B = both, c.C = K, c.x0 = x0;
    c.observer_map = MatrixXd::Identity(states, states);
  }
  c.x0_input = c.B.rightCols(m);
  c.B = MatrixXd(c.B.leftCols(Gamma.cols()));
  if (options.method == Discretization::foh) predict_midpoint(c, M, Bc, K, D);
}

DiscreteController export_from(const ClosedLoop& loop, const ExportOptions& options, bool nodal) {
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
                                          " states (2 (N + 1) for N = " + std::to_string(N) + "), got " +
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
  if (!discretise(submatrix(Mopen, o, o), Bc, options.sample_period, options.method, Phi, Gamma)) {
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
  // A linearised design's observer load (ClosedLoop::bias), constant: held exactly over a period.
  MatrixXd bias(states, 1), Phi_b, Gamma_b = MatrixXd::Zero(states, 1);
  for (int i = 0; i < states; ++i) bias(i, 0) = loop.bias()(o[i]);
  if (!bias.isZero(0.0) &&
      !discretise(submatrix(Mopen, o, o), bias, options.sample_period, Discretization::zoh, Phi_b, Gamma_b)) {
    c.status = Status::not_finite;
    c.message = "the discretisation of the observer's load is not finite at T = " +
                format_number(options.sample_period);
    return c;
  }
  const VectorXd xbar = S.partialPivLu().solve(Gamma.leftCols(m) * c.u_ref + g_tau * tau_u + Gamma_b.col(0));
  c.tau_ref = (K * xbar)(0) + tau_u;
  c.tau_max = loop.spec().tau_max;
  c.D = D;
  const Eigen::VectorXd init = loop.initial_state();
  VectorXd x0(states);
  for (int i = 0; i < states; ++i) x0(i) = init(o[i]) - xbar(i);
  c.full_order = states;
  c.observer_equilibrium = xbar;
  realise(c, Phi, Gamma, K, D, x0, submatrix(Mopen, o, o), Bc, nodal);
  if (!c.A.allFinite() || !c.B.allFinite() || !c.C.allFinite() || !c.D.allFinite() || !c.x0.allFinite() ||
      !c.x0_input.allFinite() || !std::isfinite(c.tau_ref)) {
    c.status = Status::not_finite;
    c.message = "the exported controller is not finite (the observer's modes could not be separated)";
    return c;
  }
  c.status = Status::success;
  return c;
}

}  // namespace

const ClosedLoop& export_detail::exported_loop(const ClosedLoop& loop, const ExportOptions& o,
                                               std::optional<ClosedLoop>& storage) {
  const SegmentSpec& s = loop.spec();
  if (o.degree == 0 || !loop.ok() || (s.space == SpaceScheme::spectral && s.N == o.degree)) return loop;
  SegmentSpec spectral = s;
  spectral.space = SpaceScheme::spectral;
  spectral.N = o.degree;
  storage.emplace(spectral);
  return *storage;
}

DiscreteController export_controller(const ClosedLoop& loop, const ExportOptions& options) {
  options.validate("options");
  return detail::timed([&] {
    std::optional<ClosedLoop> own;
    return export_from(export_detail::exported_loop(loop, options, own), options, false);
  });
}

DiscreteController export_detail::export_nodal(const ClosedLoop& loop, const ExportOptions& options) {
  std::optional<ClosedLoop> own;
  return export_from(exported_loop(loop, options, own), options, true);
}

double sampled_radius(const ClosedLoop& loop, const DiscreteController& c, const ClosedLoop* plant) {
  if (!c.ok()) throw std::invalid_argument("sampled_radius: the controller was not exported: " + c.message);
  const ClosedLoop& P = plant ? *plant : loop;
  if (!P.ok()) throw std::invalid_argument("sampled_radius: the plant's loop failed: " + P.message());
  const PlantBlock block = plant_block(P);
  MatrixXd Phi, Gamma;
  if (!discretise(block.M, block.b, c.options.sample_period, Discretization::zoh, Phi, Gamma))
    return std::numeric_limits<double>::quiet_NaN();  // the plant overflows over one period: no radius
  return export_detail::radius_of(Phi, Gamma, sensor_rows(P.layout(), c.inputs()), c);
}

double export_detail::radius_of(const MatrixXd& Phi, const MatrixXd& Gamma, const MatrixXd& Cp,
                                const DiscreteController& c) {
  const int np = static_cast<int>(Phi.rows()), nc = c.order(), m = c.inputs(), d = c.options.delay_samples;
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
  if (!F.allFinite()) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::EigenSolver<MatrixXd> es(F, false);
  if (es.info() != Eigen::Success || !es.eigenvalues().allFinite())
    return std::numeric_limits<double>::quiet_NaN();
  return es.eigenvalues().cwiseAbs().maxCoeff();
}

}  // namespace hyperarm

namespace hyperarm {

double sampled_abscissa(const DiscreteController& c, const ClosedLoop& plant) {
  return std::log(sampled_radius(plant, c, &plant)) / c.options.sample_period;
}

RobustnessAnalysis sampled_robustness(const SegmentSpec& design, const DiscreteController& c,
                                      const RobustnessOptions& options) {
  if (!c.ok())
    throw std::invalid_argument("sampled_robustness: the controller was not exported: " + c.message);
  return RobustnessAnalysis(design, options,
                            [c](const ClosedLoop& plant) { return sampled_abscissa(c, plant); });
}

}  // namespace hyperarm
