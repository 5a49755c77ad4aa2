// A banded matrix and its LU factorisation with partial pivoting (internal; LAPACK's dgbtf2
// layout): the rod's Newton systems, whose half-bandwidth is fixed by the discretisation's
// stencil, not by the number of elements.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

namespace hyperarm::detail {

class BandedLU {
 public:
  BandedLU(Eigen::Index n, int kl, int ku)
      : n_(n),
        kl_(kl),
        KU_(ku + kl),
        ld_(KU_ + kl + 1),
        ab_(static_cast<std::size_t>(ld_ * n), 0.0),
        piv_(n) {}
  void zero() { std::fill(ab_.begin(), ab_.end(), 0.0); }
  // A(i, j) for j - ku <= i <= j + kl (before the factorisation).
  double& at(Eigen::Index i, Eigen::Index j) { return ab_[static_cast<std::size_t>(KU_ + i - j + j * ld_)]; }
  [[nodiscard]] double at(Eigen::Index i, Eigen::Index j) const {
    return ab_[static_cast<std::size_t>(KU_ + i - j + j * ld_)];
  }
  // In place; false when a pivot is zero or not finite (the matrix singular to working precision).
  bool factor() {
    for (Eigen::Index j = 0; j < n_; ++j) {
      const Eigen::Index last = std::min(n_ - 1, j + kl_), right = std::min(n_ - 1, j + KU_);
      Eigen::Index p = j;
      for (Eigen::Index i = j + 1; i <= last; ++i)
        if (std::abs(at(i, j)) > std::abs(at(p, j))) p = i;
      piv_[j] = p;
      if (!(std::abs(at(p, j)) > 0.0) || !std::isfinite(at(p, j))) return false;
      if (p != j)
        for (Eigen::Index c = j; c <= right; ++c) std::swap(at(p, c), at(j, c));
      const double inv = 1.0 / at(j, j);
      for (Eigen::Index i = j + 1; i <= last; ++i) {
        const double l = at(i, j) *= inv;
        if (l == 0.0) continue;
        for (Eigen::Index c = j + 1; c <= right; ++c) at(i, c) -= l * at(j, c);
      }
    }
    return true;
  }
  // b <- A^{-1} b with the factors.
  void solve(Eigen::VectorXd& b) const {
    for (Eigen::Index j = 0; j < n_; ++j) {
      std::swap(b(j), b(piv_[j]));
      const Eigen::Index last = std::min(n_ - 1, j + kl_);
      for (Eigen::Index i = j + 1; i <= last; ++i) b(i) -= at(i, j) * b(j);
    }
    for (Eigen::Index j = n_ - 1; j >= 0; --j) {
      b(j) /= at(j, j);
      for (Eigen::Index i = std::max<Eigen::Index>(0, j - KU_); i < j; ++i) b(i) -= at(i, j) * b(j);
    }
  }

 private:
  Eigen::Index n_;
  int kl_, KU_, ld_;
  std::vector<double> ab_;
  std::vector<Eigen::Index> piv_;
};

}  // namespace hyperarm::detail
