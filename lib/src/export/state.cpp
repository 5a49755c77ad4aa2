// The exported controller's recursion as the generated C runs it (export.hpp, ControllerState).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hyperarm/export.hpp"

namespace hyperarm {

ControllerState::ControllerState(const DiscreteController& c) : c_(c) {
  if (!c.ok()) throw std::invalid_argument("ControllerState: the controller was not exported: " + c.message);
  reset();
}

void ControllerState::reset() {
  x_ = c_.x0;
  pending_ = last_ = saturate(c_.tau_ref);
  started_ = false;
  rejected_ = 0;
}

double ControllerState::step(const double* u) {
  const int m = c_.inputs();
  for (int i = 0; i < m; ++i)
    if (!std::isfinite(u[i])) {  // the torque held, the state kept
      ++rejected_;
      return last_;
    }
  Eigen::VectorXd in(m + 1);
  for (int i = 0; i < m; ++i) in(i) = u[i] - c_.u_ref(i);
  const Eigen::VectorXd du = in.head(m);
  if (!started_ && c_.x0_input.size() > 0) x_ -= c_.x0_input * du;
  started_ = true;
  computed_ = saturate((c_.C * x_)(0) + (c_.D * du)(0) + c_.tau_ref);
  const double applied = c_.options.delay_samples ? pending_ : computed_;
  pending_ = computed_;
  in(m) = applied - c_.tau_ref;
  x_ = c_.A * x_ + c_.B * in;
  return last_ = applied;
}

double ControllerState::saturate(double tau) const { return std::clamp(tau, -c_.tau_max, c_.tau_max); }

}  // namespace hyperarm
