#include "hyperarm/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace hyperarm {

double settling_time(const std::vector<double>& t, const std::vector<double>& e, double fraction) {
  if (t.size() != e.size()) throw std::invalid_argument("settling_time: t and e must have the same length");
  double peak = 0.0;
  for (double v : e) peak = std::max(peak, std::abs(v));
  const double band = fraction * peak;
  double ts = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (std::abs(e[k]) > band) ts = t[k];
  if (!e.empty() && std::abs(e.back()) > band) return std::numeric_limits<double>::quiet_NaN();
  return ts;
}

double overshoot(const std::vector<double>& e) {
  if (e.empty() || !(std::abs(e.front()) > kAtReference)) return 0.0;
  const double side = e.front() > 0 ? 1.0 : -1.0;
  double over = 0.0;
  for (double v : e) over = std::max(over, -v * side);
  return 100.0 * over / std::abs(e.front());
}

double decay_rate(const std::vector<double>& t, const std::vector<double>& v, double t_from, double floor) {
  if (t.size() != v.size()) throw std::invalid_argument("decay_rate: t and v must have the same length");
  if (v.empty()) return 0.0;
  const double v0 = std::max(v.front(), 1e-300);
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int cnt = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < t_from || !(v[k] > floor * v0)) continue;
    const double y = std::log(v[k]);
    sx += t[k];
    sy += y;
    sxx += t[k] * t[k];
    sxy += t[k] * y;
    ++cnt;
  }
  return cnt >= 3 ? -(cnt * sxy - sx * sy) / (cnt * sxx - sx * sx) : 0.0;
}

}  // namespace hyperarm
