// The designs of a path of set points (schedule.cpp) and the loop between two of them, shared with
// the scheduled controller's export (export/scheduled.cpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "hyperarm/schedule.hpp"

namespace hyperarm::schedule_detail {

// The design's spec at the path's parameter p: the set point p, or (by the base angle) the tip of
// the equilibrium at the base angle p, designed on its branch (controller.branch). An equilibrium
// that fails is `failed`'s status and message.
SegmentSpec design_at(SegmentSpec s, bool by_base, double p, Outcome* failed = nullptr);

// The interval [points[k], points[k + 1]] of p along a monotone path (clamped to its ends) and
// p's weight on the interval's right end.
inline std::pair<std::size_t, double> locate_on(const std::vector<double>& points, double p) {
  const double dir = points.back() > points.front() ? 1.0 : -1.0;
  std::size_t k = 0;
  while (k + 2 < points.size() && (p - points[k + 1]) * dir > 0.0) ++k;
  return {k, std::clamp((p - points[k]) / (points[k + 1] - points[k]), 0.0, 1.0)};
}

// The path's parameter at t: from the first point at path.rate to the last, then held there.
inline double ramp_parameter(const ScheduleSpec& path, double t) {
  const std::vector<double>& p = path.points();
  const double ramp_time = std::abs(p.back() - p.front()) / path.rate;
  return t >= ramp_time ? p.back() : p.front() + (p.back() > p.front() ? 1.0 : -1.0) * path.rate * t;
}

// The designs along the path and the loop between two of them, interpolated in the path's parameter.
class Path {
 public:
  Path(const SegmentSpec& spec, const ScheduleSpec& path);
  [[nodiscard]] const std::string& message() const { return message_; }
  [[nodiscard]] Status status() const { return status_; }
  [[nodiscard]] const ClosedLoop& loop(std::size_t i) const { return *loops_[i]; }
  [[nodiscard]] bool by_base() const { return by_base_; }
  [[nodiscard]] double tip(std::size_t i) const { return tips_[i]; }
  // The interval of the parameter and its weight on the interval's right end.
  [[nodiscard]] std::pair<std::size_t, double> locate(double sp) const { return locate_on(points_, sp); }
  // The tip's set point at the parameter (by the base angle, the designs' tips interpolated).
  [[nodiscard]] double set_point(double sp) const {
    if (!by_base_) return sp;
    const auto [k, w] = locate(sp);
    return (1.0 - w) * tips_[k] + w * tips_[k + 1];
  }
  [[nodiscard]] SparseMatrix matrix(double sp) const {
    const auto [k, w] = locate(sp);
    SparseMatrix M = (1.0 - w) * loops_[k]->matrix() + w * loops_[k + 1]->matrix();
    M.makeCompressed();
    return M;
  }
  // f + load(x) at the set point.
  [[nodiscard]] Eigen::VectorXd forcing(double sp, const Eigen::VectorXd& x) const {
    const auto [k, w] = locate(sp);
    const ClosedLoop &a = *loops_[k], &b = *loops_[k + 1];
    return (1.0 - w) * (a.forcing() + a.load(x)) + w * (b.forcing() + b.load(x));
  }
  [[nodiscard]] double torque(double sp, const Eigen::VectorXd& x) const {
    const auto [k, w] = locate(sp);
    const int N = loops_[k]->nodes() - 1;
    return (1.0 - w) * loops_[k]->law_torque(x, x(0), x(N)) + w * loops_[k + 1]->law_torque(x, x(0), x(N));
  }

 private:
  void fail(Status s, std::string m) { status_ = s, message_ = std::move(m); }
  bool by_base_;
  std::vector<double> points_, tips_;
  std::vector<std::unique_ptr<ClosedLoop>> loops_;
  Status status_ = Status::success;
  std::string message_;
};

}  // namespace hyperarm::schedule_detail
