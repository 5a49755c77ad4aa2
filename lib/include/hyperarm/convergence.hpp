/// @file
/// hyperarm/convergence.hpp — observed orders of accuracy from (h, error) pairs.
///
/// Example (examples/headers/convergence.cpp, compiled and run by the tests):
/// @code
///   hyperarm::ConvergenceStudy study("marching, manufactured Neumann");
///   for (int N : {16, 32, 64}) study.add(1.0 / N, N, max_error(N));
///   double p = study.observed_orders().back();  // -> 2 for a second-order scheme
/// @endcode
///
/// The study only stores and computes; printing a table is the caller's business
/// (solvers/ and verification/ format the rows()).
#pragma once

#include <string>
#include <vector>

namespace hyperarm {

/// Errors on a sequence of grids and the orders they show.
class ConvergenceStudy {
 public:
  /// One level of the study.
  struct Row {
    double h = 0.0;      ///< mesh width (or 1/n for spectral studies)
    long long size = 0;  ///< grid parameter N (or polynomial degree n)
    double error = 0.0;  ///< error norm at this level
    double order = 0.0;  ///< log(e_{i-1}/e_i)/log(h_{i-1}/h_i); NaN on the first row
  };

  /// An empty study named `name`.
  explicit ConvergenceStudy(std::string name = {}) : name_(std::move(name)) {}
  /// h > 0 and error >= 0, both finite; throws std::invalid_argument otherwise.
  void add(double h, long long size, double error);

  [[nodiscard]] const std::string& name() const { return name_; }  ///< the study's name
  [[nodiscard]] std::vector<Row> rows() const;  ///< the levels in the order added, with their orders
  /// Orders between consecutive levels (size = levels - 1).
  [[nodiscard]] std::vector<double> observed_orders() const;
  /// Least-squares slope of log(error) against log(h) over all levels.
  [[nodiscard]] double fitted_order() const;
  /// Plain-text table "N  h  error  order", one row per level.
  [[nodiscard]] std::string table() const;

 private:
  std::string name_;
  std::vector<Row> rows_;
};

}  // namespace hyperarm
