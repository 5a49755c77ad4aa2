#include "hyperarm/integrate.hpp"

#include <Eigen/KLUSupport>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hyperarm {

std::string to_string(TimeScheme s) { return s == TimeScheme::crank_nicolson ? "crank_nicolson" : "rk4"; }

TimeScheme parse_time_scheme(const std::string& s) {
  if (s == "crank_nicolson" || s == "implicit") return TimeScheme::crank_nicolson;
  if (s == "rk4" || s == "explicit") return TimeScheme::rk4;
  throw std::invalid_argument("simulation.scheme must be crank_nicolson or rk4, got '" + s + "'");
}

struct CrankNicolson::Impl {
  SparseMatrix Aplus;   // I + dt/2 M
  SparseMatrix Aminus;  // I - dt/2 M; kept alive with its factor
  Eigen::KLU<SparseMatrix> lu;
  mutable Eigen::VectorXd rhs;  // work vector of step()
};

CrankNicolson::CrankNicolson(const SparseMatrix& M, double dt) : dt_(dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw std::invalid_argument("simulation.dt must be > 0 and finite");
  impl_ = std::make_shared<Impl>();
  SparseMatrix I(M.rows(), M.cols());
  I.setIdentity();
  impl_->Aplus = I + (0.5 * dt) * M;
  impl_->Aminus = I - (0.5 * dt) * M;
  impl_->Aminus.makeCompressed();
  impl_->lu.compute(impl_->Aminus);
  if (impl_->lu.info() != Eigen::Success) {
    message_ = "Crank-Nicolson: KLU could not factor I - dt/2 M";
    return;
  }
  // Check the factorisation once on a probe vector (relative residual of one solve).
  Eigen::VectorXd probe(M.rows());
  for (Eigen::Index i = 0; i < probe.size(); ++i) probe(i) = 1.0 + 0.5 * std::sin(0.37 * double(i));
  const Eigen::VectorXd z = impl_->lu.solve(probe);
  const double res = (impl_->Aminus * z - probe).norm() / probe.norm();
  if (!(res < 1e-8)) {
    message_ = "Crank-Nicolson: the factorisation of I - dt/2 M is inaccurate (relative residual " +
               std::to_string(res) + ")";
    return;
  }
  lu_nnz_ = impl_->Aminus.nonZeros();
  ok_ = true;
}

void CrankNicolson::step(Eigen::VectorXd& x, const Eigen::VectorXd& f0, const Eigen::VectorXd& f1) const {
  Eigen::VectorXd& rhs = impl_->rhs;
  rhs.noalias() = impl_->Aplus * x;
  rhs.noalias() += (0.5 * dt_) * (f0 + f1);
  x = impl_->lu.solve(rhs);
}

double rk4_step_limit(const SparseMatrix& M) {
  // Power iteration on M (complex dominant pairs make it oscillate; track the max growth factor
  // over the last iterations, a robust estimate of rho for normal-like matrices).
  const Eigen::Index n = M.rows();
  Eigen::VectorXd v = Eigen::VectorXd::Ones(n);
  for (Eigen::Index i = 0; i < n; ++i) v(i) += 0.01 * std::sin(1.7 * i);
  v.normalize();
  double rho = 0.0;
  for (int k = 0; k < 200; ++k) {
    Eigen::VectorXd w = M * (M * v);  // M^2: both members of a conjugate pair grow alike
    const double g = std::sqrt(w.norm());
    if (k > 150) rho = std::max(rho, g);
    const double nw = w.norm();
    if (nw == 0.0) break;
    v = w / nw;
  }
  if (rho == 0.0) return INFINITY;
  return 0.9 * 2.0 * std::sqrt(2.0) / rho;
}

Rk4::Rk4(const SparseMatrix& M, double dt) : M_(M), dt_(dt), limit_(rk4_step_limit(M)) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw std::invalid_argument("simulation.dt must be > 0 and finite");
  if (dt > limit_) {
    std::ostringstream os;
    os.precision(4);
    os << "simulation.dt = " << dt << " exceeds the explicit (RK4) stability limit " << limit_
       << " (0.9 * 2 sqrt(2) / spectral radius); use a smaller step or simulation.scheme = crank_nicolson";
    throw std::invalid_argument(os.str());
  }
}

void Rk4::step(Eigen::VectorXd& x, const Eigen::VectorXd& f0, const Eigen::VectorXd& fh, const Eigen::VectorXd& f1) const {
  const Eigen::VectorXd k1 = M_ * x + f0;
  const Eigen::VectorXd k2 = M_ * (x + 0.5 * dt_ * k1) + fh;
  const Eigen::VectorXd k3 = M_ * (x + 0.5 * dt_ * k2) + fh;
  const Eigen::VectorXd k4 = M_ * (x + dt_ * k3) + f1;
  x += (dt_ / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace hyperarm
