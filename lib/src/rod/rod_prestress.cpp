// The statics' first guess: the backbone strained by the force statics puts in each element
// (rod_sections.hpp, MATH.md §13).
#include <cmath>

#include "rod_sections.hpp"

namespace hyperarm::detail {

Eigen::VectorXd prestressed(const RodParameters& p, const RodSections& sec, const Eigen::VectorXd& u,
                            const RodInput& input, double lambda) {
  const int N = p.elements;
  const double h = p.l / N;
  // The cables' tension at each element: a drive's pair compresses every element up to its anchor.
  Eigen::VectorXd compression = Eigen::VectorXd::Zero(N);
  const auto compress = [&](int anchor, double tension) { compression.head(anchor + 1).array() += tension; };
  compress(sec.anchors.back(), input.cable_a + input.cable_b);
  for (std::size_t k = 0; k < input.joints.size() && k + 1 < sec.anchors.size(); ++k)
    compress(sec.anchors[k], input.joints[k].cable_a + input.joints[k].cable_b);
  Eigen::VectorXd out = u;
  Eigen::Vector2d n = Eigen::Vector2d::Zero();  // the loads beyond element e, summed from the tip
  Eigen::MatrixX2d force(N, 2);
  for (int e = N - 1; e >= 0; --e) {
    const Eigen::Index i = Rod::x_index(e + 1);
    n += lambda * sec.dead.segment<2>(i);
    if (input.load.size() > 0) n += input.load.segment<2>(i);
    force.row(e) = n.transpose();
  }
  for (int e = 0; e < N; ++e) {
    const double t = u(Rod::angle_index(e)), c = std::cos(t), s = std::sin(t);
    const Eigen::Vector2d tangent(c, s), normal(-s, c),
        ne = force.row(e).transpose() - compression(e) * tangent;
    const double nu1 = 1.0 + tangent.dot(ne) / sec.EA(e), nu2 = normal.dot(ne) / sec.GA(e);
    out.segment<2>(Rod::x_index(e + 1)) =
        out.segment<2>(Rod::x_index(e)) + h * (nu1 * tangent + nu2 * normal);
  }
  return out;
}

}  // namespace hyperarm::detail
