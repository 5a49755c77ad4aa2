// No control: tau = 0.
#include "hyperarm/control.hpp"

namespace hyperarm {

Feedback build_no_control(const LawContext& c) {
  Feedback f;
  f.Kx = Eigen::RowVectorXd::Zero(c.layout.size());
  return f;
}

}  // namespace hyperarm
