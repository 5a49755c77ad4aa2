// Internal: the representations behind GoursatSolution and the method entry points.
#pragma once

#include <chrono>
#include <vector>

#include "core/timer.hpp"

#include "hyperarm/goursat.hpp"

namespace hyperarm::detail {

class KernelRepresentation {
 public:
  virtual ~KernelRepresentation() = default;
  [[nodiscard]] virtual double L() const = 0;
  [[nodiscard]] virtual KernelValue evaluate(double x, double y) const = 0;
  [[nodiscard]] virtual double value(double x, double y) const { return evaluate(x, y).K; }
  [[nodiscard]] virtual std::vector<GridPoint> grid() const = 0;
};

// Characteristic lattice of the marching and sparse methods: nodes (p, q), 0 <= q <= p,
// p + q <= 2M, at xi = p H, eta = q H (H = L / M), stored row by row in eta.
struct Lattice {
  int M = 0;
  double L = 0.0, H = 0.0;
  [[nodiscard]] long long size() const { return static_cast<long long>(M + 1) * (M + 1); }
  [[nodiscard]] long long offset(int q) const { return static_cast<long long>(q) * (2 * M + 2 - q); }
  [[nodiscard]] long long index(int p, int q) const { return offset(q) + (p - q); }
  [[nodiscard]] bool inside(int p, int q) const { return q >= 0 && q <= p && p + q <= 2 * M; }
  [[nodiscard]] double x(int p, int q) const { return 0.5 * (p + q) * H; }
  [[nodiscard]] double y(int p, int q) const { return 0.5 * (p - q) * H; }
};

class LatticeRepresentation final : public KernelRepresentation {
 public:
  // window > 0: values between the nodes by tensor Lagrange interpolation on window x window
  // nodes (degree window - 1; for extrapolated, high-order values); 0: the local cubic fit.
  LatticeRepresentation(Lattice lat, std::vector<double> values, int window = 0);
  [[nodiscard]] double L() const override { return lat_.L; }
  [[nodiscard]] KernelValue evaluate(double x, double y) const override;
  [[nodiscard]] std::vector<GridPoint> grid() const override;
  [[nodiscard]] const Lattice& lattice() const { return lat_; }
  [[nodiscard]] const std::vector<double>& values() const { return G_; }

 private:
  [[nodiscard]] KernelValue fit(double x, double y) const;
  [[nodiscard]] bool tensor(double x, double y, KernelValue& r) const;
  Lattice lat_;
  std::vector<double> G_;
  int window_ = 0;
};

// closed_form_value without has_closed_form's check, for a problem that passed it.
double closed_form_value_unchecked(const GoursatProblem& p, double x, double y);

class ExactRepresentation final : public KernelRepresentation {
 public:
  ExactRepresentation(GoursatProblem p, int grid) : p_(std::move(p)), grid_(grid) {}
  [[nodiscard]] double L() const override { return p_.L; }
  [[nodiscard]] KernelValue evaluate(double x, double y) const override { return closed_form(p_, x, y); }
  [[nodiscard]] double value(double x, double y) const override { return closed_form_value_unchecked(p_, x, y); }
  [[nodiscard]] std::vector<GridPoint> grid() const override;

 private:
  GoursatProblem p_;
  int grid_;
};

// Marching on the lattice. Returns false (and sets summary) on a singular step or non-finite output.
bool march(const GoursatProblem& p, const Lattice& lat, std::vector<double>& G, GoursatSummary& s);
GoursatSolution solve_marching(const GoursatProblem& p, const GoursatOptions& o);
GoursatSolution solve_sparse(const GoursatProblem& p, const GoursatOptions& o);
GoursatSolution solve_high_order(const GoursatProblem& p, const GoursatOptions& o);


// Maps (x, y) onto T, clamping points within 1e-12 L outside; throws std::invalid_argument beyond.
void clamp_to_triangle(double L, double& x, double& y);

}  // namespace hyperarm::detail
