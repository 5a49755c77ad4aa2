#include "hyperarm/integrate.hpp"

#include <klu.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "hyperarm/rules.hpp"

namespace hyperarm {

TimeStepper::TimeStepper(double dt) : dt_(dt) { Range::positive().check("dt", dt); }

// The factors of I - dt/2 M, as KLU computes them (BTF, AMD, partial pivoting, row scaling),
// stored in plain compressed columns: R \ A(P, Q) = L U + F (R the scale factors of the rows P),
// L unit lower and U upper triangular on the diagonal blocks, F the entries above them. KLU's own
// solve writes into its factorisation's workspace; this one reads the factors only, so that the
// copies of a stepper (the arms of a VectorArmEnv) share one factorisation across threads.
struct SparseLU {
  int n = 0;
  std::vector<int> Lp, Li, Up, Ui, Fp, Fi, P, Q, R;
  std::vector<double> Lx, Ux, Fx, Rs, diag;  // Rs and diag: their reciprocals once factored

  // Factors A; false when KLU fails (singular, out of memory).
  bool factor(SparseMatrix& A) {
    n = static_cast<int>(A.rows());
    klu_common common;
    klu_defaults(&common);
    klu_symbolic* sym = klu_analyze(n, A.outerIndexPtr(), A.innerIndexPtr(), &common);
    if (sym == nullptr) return false;
    klu_numeric* num = klu_factor(A.outerIndexPtr(), A.innerIndexPtr(), A.valuePtr(), sym, &common);
    bool ok = num != nullptr;
    if (ok) {
      Lp.resize(n + 1), Up.resize(n + 1), Fp.resize(n + 1), P.resize(n), Q.resize(n), Rs.resize(n);
      R.resize(sym->nblocks + 1);
      Li.resize(num->lnz), Lx.resize(num->lnz), Ui.resize(num->unz), Ux.resize(num->unz);
      Fi.resize(std::max(num->nzoff, 1)), Fx.resize(std::max(num->nzoff, 1));
      ok = klu_extract(num, sym, Lp.data(), Li.data(), Lx.data(), Up.data(), Ui.data(), Ux.data(), Fp.data(),
                       Fi.data(), Fx.data(), P.data(), Q.data(), Rs.data(), R.data(), &common) == 1;
      klu_free_numeric(&num, &common);
    }
    klu_free_symbolic(&sym, &common);
    if (!ok) return false;
    // The diagonals taken out of the columns (L's is 1, U's divides), so that the solves' loops
    // run over the entries off the diagonal only.
    diag.assign(n, 0.0);
    drop_diagonal(Lp, Li, Lx, nullptr);
    drop_diagonal(Up, Ui, Ux, &diag);
    if (!std::all_of(diag.begin(), diag.end(), [](double d) { return d != 0.0 && std::isfinite(d); }))
      return false;
    for (double& d : diag) d = 1.0 / d;  // the solve multiplies
    for (double& r : Rs) r = 1.0 / r;    // (klu_extract gives Rs in the order of P)
    return true;
  }

  // Removes the diagonal entries of the compressed columns (p, i, x), keeping them in *d if given.
  void drop_diagonal(std::vector<int>& p, std::vector<int>& i, std::vector<double>& x,
                     std::vector<double>* d) {
    int out = 0;
    for (int j = 0; j < n; ++j) {
      const int begin = p[j];
      p[j] = out;
      for (int k = begin; k < p[j + 1]; ++k) {
        if (i[k] == j) {
          if (d) (*d)[j] = x[k];
          continue;
        }
        i[out] = i[k];
        x[out++] = x[k];
      }
    }
    p[n] = out;
  }

  // x = A^{-1} b with the work vector w[n] (none of them aliasing; the factors are only read, so
  // that threads may share them). Local restrict pointers: the stores into w cannot change the
  // factors, so the loops need not reload them.
  void solve(const double* b, double* x, double* __restrict w) const {
    const int *__restrict lp = Lp.data(), *__restrict li = Li.data(), *__restrict up = Up.data(),
                          *__restrict ui = Ui.data(), *__restrict p_ = P.data(), *__restrict q = Q.data();
    const double *__restrict lx = Lx.data(), *__restrict ux = Ux.data(), *__restrict d = diag.data(),
                             *__restrict rs = Rs.data();
    for (int k = 0; k < n; ++k) w[k] = b[p_[k]] * rs[k];  // 1 / Rs, in the order of P
    for (int blk = static_cast<int>(R.size()) - 2; blk >= 0; --blk) {
      const int k1 = R[blk], k2 = R[blk + 1];
      for (int j = k1; j < k2; ++j) {  // L (unit diagonal)
        const double cj = w[j];
        for (int p = lp[j]; p < lp[j + 1]; ++p) w[li[p]] -= lx[p] * cj;
      }
      for (int j = k2 - 1; j >= k1; --j) {  // U (the diagonal kept apart)
        const double cj = w[j] * d[j];
        w[j] = cj;
        for (int p = up[j]; p < up[j + 1]; ++p) w[ui[p]] -= ux[p] * cj;
      }
      for (int j = k1; j < k2; ++j)  // F: the earlier blocks' right-hand side
        for (int p = Fp[j]; p < Fp[j + 1]; ++p) w[Fi[p]] -= Fx[p] * w[j];
    }
    for (int k = 0; k < n; ++k) x[q[k]] = w[k];
  }

  // The same solve for m right-hand sides at once, in place and interleaved: w[k * m + j] is entry
  // k of the j-th, already permuted by P and scaled by Rs (and left in the order of Q). Each entry of
  // the factors is read once for all m, and the operations on each right-hand side are those of
  // solve(), in the same order: the results are the same bit for bit.
  void solve_interleaved(double* w, int m) const {
    const auto row = [w, m](int k) { return w + static_cast<std::ptrdiff_t>(k) * m; };
    for (int blk = static_cast<int>(R.size()) - 2; blk >= 0; --blk) {
      const int k1 = R[blk], k2 = R[blk + 1];
      for (int j = k1; j < k2; ++j)
        for (int p = Lp[j]; p < Lp[j + 1]; ++p) subtract_multiple(row(Li[p]), row(j), Lx[p], m);
      for (int j = k2 - 1; j >= k1; --j) {
        double* cj = row(j);
        for (int r = 0; r < m; ++r) cj[r] = cj[r] * diag[j];
        for (int p = Up[j]; p < Up[j + 1]; ++p) subtract_multiple(row(Ui[p]), cj, Ux[p], m);
      }
      for (int j = k1; j < k2; ++j)
        for (int p = Fp[j]; p < Fp[j + 1]; ++p) subtract_multiple(row(Fi[p]), row(j), Fx[p], m);
    }
  }

  // y[r] -= a x[r] for r < m (y and x distinct rows).
  static void subtract_multiple(double* __restrict y, const double* __restrict x, double a, int m) {
    for (int r = 0; r < m; ++r) y[r] -= a * x[r];
  }
};

struct CrankNicolson::Impl {
  SparseMatrix Aminus;  // I - dt/2 M
  SparseLU lu;
};

CrankNicolson::CrankNicolson(const SparseMatrix& M, double dt) : TimeStepper(dt) {
  auto impl = std::make_shared<Impl>();
  SparseMatrix I(M.rows(), M.cols());
  I.setIdentity();
  impl->Aminus = I - (0.5 * dt) * M;
  impl->Aminus.makeCompressed();
  impl_ = impl;
  rhs_.resize(M.rows());
  z_.resize(M.rows());
  work_.resize(M.rows());
  status_ = Status::singular;
  if (!impl->lu.factor(impl->Aminus)) {
    message_ = "Crank-Nicolson: KLU could not factor I - dt/2 M";
    return;
  }
  // Check the factorisation once on a probe vector (relative residual of one solve).
  Eigen::VectorXd probe(M.rows()), z(M.rows());
  for (Eigen::Index i = 0; i < probe.size(); ++i) probe(i) = 1.0 + 0.5 * std::sin(0.37 * double(i));
  impl->lu.solve(probe.data(), z.data(), work_.data());
  const double res = (impl->Aminus * z - probe).norm() / probe.norm();
  if (!(res < 1e-8)) {
    message_ = "Crank-Nicolson: the factorisation of I - dt/2 M is inaccurate (relative residual " +
               format_number(res) +
               "): the system is too stiff for double precision; use fewer state variables or a smaller dt";
    return;
  }
  status_ = Status::success;
}

void TimeStepper::step_held(std::span<Eigen::VectorXd* const> xs,
                            std::span<const Eigen::VectorXd* const> fs) {
  if (xs.size() != fs.size()) throw std::invalid_argument("step_held: as many forcings as states");
  for (std::size_t k = 0; k < xs.size(); ++k)
    step(0.0, *xs[k], [f = fs[k]](double) -> const Eigen::VectorXd& { return *f; });
}

std::unique_ptr<TimeStepper> CrankNicolson::clone() const { return std::make_unique<CrankNicolson>(*this); }

// With A = I - dt/2 M, I + dt/2 M = 2I - A: x1 = A^{-1} ((2I - A) x0 + dt/2 (f0 + f1)) is
// 2 A^{-1} (x0 + dt/4 (f0 + f1)) - x0, one solve and no product with the matrix.
void CrankNicolson::step(double t, Eigen::VectorXd& x, const Forcing& forcing) {
  rhs_.noalias() = x + (0.25 * dt_) * forcing(t);
  rhs_.noalias() += (0.25 * dt_) * forcing(t + dt_);
  impl_->lu.solve(rhs_.data(), z_.data(), work_.data());
  x = 2.0 * z_ - x;
}

bool CrankNicolson::same_system(const TimeStepper& other) const {
  const auto* o = dynamic_cast<const CrankNicolson*>(&other);
  return o != nullptr && o->impl_ == impl_;
}

// step() on each state, with the right-hand sides interleaved (w[k * m + j], entry k of state j) so
// that one pass over the factors solves a block of states.
void CrankNicolson::step_held(std::span<Eigen::VectorXd* const> xs,
                              std::span<const Eigen::VectorXd* const> fs) {
  if (xs.size() != fs.size()) throw std::invalid_argument("step_held: as many forcings as states");
  const SparseLU& lu = impl_->lu;
  const int n = lu.n;
  constexpr std::size_t block = 32;  // 32 states of the arm at N = 32 fill a 32 KiB first-level cache
  batch_.resize(static_cast<std::size_t>(n) * block);
  const double c = 0.25 * dt_;
  for (std::size_t first = 0; first < xs.size(); first += block) {
    const int m = static_cast<int>(std::min(block, xs.size() - first));
    double* w = batch_.data();
    for (int j = 0; j < m; ++j) {
      const double* x = xs[first + j]->data();
      const double* f = fs[first + j]->data();
      for (int k = 0; k < n; ++k) {
        const int i = lu.P[k];
        double b = x[i] + c * f[i];  // as step(): rhs = x + dt/4 f(t), then += dt/4 f(t + dt)
        b += c * f[i];
        w[static_cast<std::ptrdiff_t>(k) * m + j] = b * lu.Rs[k];
      }
    }
    lu.solve_interleaved(w, m);
    for (int j = 0; j < m; ++j) {
      double* x = xs[first + j]->data();
      for (int k = 0; k < n; ++k) {
        const int i = lu.Q[k];
        x[i] = 2.0 * w[static_cast<std::ptrdiff_t>(k) * m + j] - x[i];
      }
    }
  }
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

std::unique_ptr<TimeStepper> Rk4::clone() const { return std::make_unique<Rk4>(*this); }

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
