// hyperarm/integrate.hpp — time integrators for linear systems x' = M x + f(t), kept apart from
// the operators that define M (closed_loop.hpp) so that they are interchangeable.
//
//   hyperarm::CrankNicolson cn(M, dt);                  // (I - dt/2 M) factored once by KLU (SuiteSparse)
//   cn.step(t, x, f_now, f_next);                       // x <- x(t + dt), second order, A-stable
//
//   double limit = hyperarm::rk4_step_limit(M);         // explicit RK4: refuses dt above it
//   hyperarm::Rk4 rk(M, dt);                            // throws std::invalid_argument if dt > limit
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <memory>
#include <string>

namespace hyperarm {

using SparseMatrix = Eigen::SparseMatrix<double>;

enum class TimeScheme {
  crank_nicolson,  // implicit trapezoid on the first-order form; unconditionally stable, second order;
                   // for undamped conservative systems it conserves the quadratic energy exactly
  rk4,             // explicit Runge–Kutta 4; stable for dt <= rk4_step_limit(M)
};
std::string to_string(TimeScheme s);
TimeScheme parse_time_scheme(const std::string& s);  // throws std::invalid_argument

class CrankNicolson {
 public:
  // Factors I - dt/2 M with SuiteSparse's KLU and checks one solve's residual. Throws
  // std::invalid_argument for dt <= 0; a failed factorisation is reported by ok() / message().
  // (UMFPACK 5.7.9 with its default row scaling returned solves with relative residual ~1e82 on
  // the closed-loop matrices for N >= 128 — accurate with UMFPACK_SCALE_NONE — while KLU and
  // Eigen's SparseLU are accurate; see README.)
  CrankNicolson(const SparseMatrix& M, double dt);
  [[nodiscard]] bool ok() const { return ok_; }
  [[nodiscard]] const std::string& message() const { return message_; }
  [[nodiscard]] double dt() const { return dt_; }
  // Nonzeros of I - dt/2 M.
  [[nodiscard]] long long matrix_nonzeros() const { return lu_nnz_; }
  // x <- (I - dt/2 M)^{-1} [(I + dt/2 M) x + dt/2 (f0 + f1)]; f0, f1 the forcing at t and t + dt.
  void step(Eigen::VectorXd& x, const Eigen::VectorXd& f0, const Eigen::VectorXd& f1) const;

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
  double dt_ = 0.0;
  bool ok_ = false;
  std::string message_;
  long long lu_nnz_ = 0;
};

// Largest stable RK4 step for x' = M x: 2 sqrt(2) / rho, rho the spectral radius of M estimated
// by power iteration (times a 0.9 safety factor). Eigenvalues near the imaginary axis set it.
double rk4_step_limit(const SparseMatrix& M);

class Rk4 {
 public:
  // Throws std::invalid_argument("simulation.dt = ... exceeds the explicit (RK4) stability limit ...").
  Rk4(const SparseMatrix& M, double dt);
  [[nodiscard]] double limit() const { return limit_; }
  // Forcing at t, t + dt/2, t + dt.
  void step(Eigen::VectorXd& x, const Eigen::VectorXd& f0, const Eigen::VectorXd& fh, const Eigen::VectorXd& f1) const;

 private:
  SparseMatrix M_;
  double dt_, limit_;
};

}  // namespace hyperarm
