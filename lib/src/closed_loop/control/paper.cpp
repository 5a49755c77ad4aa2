// The paper's law (4.14): tau = -(1/d) k01 (y_l - q^d(l)), static feedback of the measured tip
// (erratum E5: it does not stabilise an unstable segment).
#include "hyperarm/control.hpp"

namespace hyperarm {

Feedback build_paper_law(const LawContext& c) {
  Feedback f;
  f.Kx = Eigen::RowVectorXd::Zero(c.layout.size());
  const double k01 = c.observer.k01, d = c.model.d;
  f.Ky(1) = -k01 / d;
  f.tau0 = k01 * (c.tracking ? c.reference(c.layout.n - 1) : 0.0) / d;
  return f;
}

}  // namespace hyperarm
