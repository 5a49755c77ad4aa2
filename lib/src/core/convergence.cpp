#include "hyperarm/convergence.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace hyperarm {

void ConvergenceStudy::add(double h, long long size, double error) {
  if (!std::isfinite(h) || !(h > 0))
    throw std::invalid_argument("ConvergenceStudy::add: h must be > 0 and finite");
  if (!std::isfinite(error) || error < 0) {
    throw std::invalid_argument("ConvergenceStudy::add: error must be >= 0 and finite");
  }
  rows_.push_back({h, size, error, std::numeric_limits<double>::quiet_NaN()});
}

std::vector<double> ConvergenceStudy::observed_orders() const {
  std::vector<double> p;
  for (std::size_t i = 1; i < rows_.size(); ++i) {
    p.push_back(std::log(rows_[i - 1].error / rows_[i].error) / std::log(rows_[i - 1].h / rows_[i].h));
  }
  return p;
}

std::vector<ConvergenceStudy::Row> ConvergenceStudy::rows() const {
  std::vector<Row> r = rows_;
  const auto p = observed_orders();
  for (std::size_t i = 1; i < r.size(); ++i) r[i].order = p[i - 1];
  return r;
}

double ConvergenceStudy::fitted_order() const {
  const std::size_t n = rows_.size();
  if (n < 2) return std::numeric_limits<double>::quiet_NaN();
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& r : rows_) {
    const double x = std::log(r.h), y = std::log(r.error);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

std::string ConvergenceStudy::table() const {
  std::string out;
  char buf[160];
  std::snprintf(buf, sizeof buf, "%8s  %12s  %12s  %7s\n", "N", "h", "error", "order");
  out += buf;
  for (const auto& r : rows()) {
    if (std::isnan(r.order)) {
      std::snprintf(buf, sizeof buf, "%8lld  %12.5e  %12.5e  %7s\n", r.size, r.h, r.error, "-");
    } else {
      std::snprintf(buf, sizeof buf, "%8lld  %12.5e  %12.5e  %7.3f\n", r.size, r.h, r.error, r.order);
    }
    out += buf;
  }
  return out;
}

}  // namespace hyperarm
