#include "hyperarm/integrate.hpp"

#include <Eigen/KLUSupport>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "hyperarm/rules.hpp"

namespace hyperarm {

TimeStepper::TimeStepper(double dt) : dt_(dt) { Range::positive().check("dt", dt); }

struct CrankNicolson::Impl {
  SparseMatrix Aplus;   // I + dt/2 M
  SparseMatrix Aminus;  // I - dt/2 M; kept alive with its factor
  Eigen::KLU<SparseMatrix> lu;
  Eigen::VectorXd rhs;  // work vector of step()
};

CrankNicolson::CrankNicolson(const SparseMatrix& M, double dt) : TimeStepper(dt) {
  impl_ = std::make_shared<Impl>();
  SparseMatrix I(M.rows(), M.cols());
  I.setIdentity();
  impl_->Aplus = I + (0.5 * dt) * M;
  impl_->Aminus = I - (0.5 * dt) * M;
  impl_->Aminus.makeCompressed();
  impl_->lu.compute(impl_->Aminus);
  status_ = Status::singular;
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
               format_number(res) +
               "): the system is too stiff for double precision; use fewer state variables or a smaller dt";
    return;
  }
  status_ = Status::success;
}

void CrankNicolson::step(double t, Eigen::VectorXd& x, const Forcing& forcing) {
  Eigen::VectorXd& rhs = impl_->rhs;
  rhs.noalias() = impl_->Aplus * x;
  rhs.noalias() += (0.5 * dt_) * forcing(t);
  rhs.noalias() += (0.5 * dt_) * forcing(t + dt_);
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

Rk4::Rk4(const SparseMatrix& M, double dt) : TimeStepper(dt), M_(M), limit_(rk4_step_limit(M)) {
  if (dt > limit_) {
    std::ostringstream os;
    os.precision(4);
    os << "dt = " << dt << " exceeds the explicit (RK4) stability limit " << limit_
       << " (0.9 * 2 sqrt(2) / spectral radius); use a smaller step or the Crank-Nicolson stepper";
    throw std::invalid_argument(os.str());
  }
  status_ = Status::success;
}

void Rk4::step(double t, Eigen::VectorXd& x, const Forcing& forcing) {
  const double h = dt_;
  k1_.noalias() = M_ * x;
  k1_ += forcing(t);
  y_ = x + 0.5 * h * k1_;
  k2_.noalias() = M_ * y_;
  k2_ += forcing(t + 0.5 * h);
  y_ = x + 0.5 * h * k2_;
  k3_.noalias() = M_ * y_;
  k3_ += forcing(t + 0.5 * h);
  y_ = x + h * k3_;
  k4_.noalias() = M_ * y_;
  k4_ += forcing(t + h);
  x += (h / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
}

Stepper stepper_of(TimeScheme scheme) {
  switch (scheme) {
    case TimeScheme::crank_nicolson: return Stepper::crank_nicolson;
    case TimeScheme::rk4: return Stepper::rk4;
    case TimeScheme::exact:
    case TimeScheme::automatic:
    case TimeScheme::modal: break;
  }
  throw std::invalid_argument("scheme: " + to_string(scheme) + " is not a stepper");
}

std::unique_ptr<TimeStepper> make_stepper(Stepper kind, const SparseMatrix& M, double dt) {
  if (kind == Stepper::rk4) return std::make_unique<Rk4>(M, dt);
  return std::make_unique<CrankNicolson>(M, dt);
}

}  // namespace hyperarm
