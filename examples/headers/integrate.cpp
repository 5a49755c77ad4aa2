// The opening example of hyperarm/integrate.hpp, compiled and run by the tests.
#include <cmath>
#include <stdexcept>
#include "hyperarm/integrate.hpp"

int main() {
  // example begin
  hyperarm::SparseMatrix M(2, 2);  // the operator: x' = M x + f, here an oscillator with x1' = x2 - 1
  M.insert(0, 1) = 1.0;
  M.insert(1, 0) = -1.0;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2), f = Eigen::VectorXd::Zero(2);
  f(0) = -1.0;
  auto stepper = hyperarm::make_stepper(hyperarm::Stepper::crank_nicolson, M, 0.01);
  if (!stepper->ok()) throw std::runtime_error(stepper->message());
  for (int k = 0; k < 100; ++k)
    stepper->step(0.01 * k, x, [&](double) -> const Eigen::VectorXd& { return f; });  // x <- x(t + 0.01)
  // example end
  // Exact at t = 1 from x = 0: x1 = -sin t, x2 = 1 - cos t; Crank–Nicolson errs by O(dt^2).
  double e = std::hypot(x(0) + std::sin(1.0), x(1) - (1.0 - std::cos(1.0)));
  return e < 1e-4 ? 0 : 1;
}
