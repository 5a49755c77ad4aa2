// Today's designs on the coupled plant (coupled.hpp, MATH.md §16): each segment's observer block
// and law, as its own loop has them, closed around the coupled plant with its own sensors and couple.
#include <algorithm>
#include <memory>

#include "core/timer.hpp"
#include "hyperarm/coupled.hpp"
#include "internal.hpp"

namespace hyperarm {

namespace {

using Eigen::MatrixXd;
using namespace export_detail;

// Segment i's observer and law: x^' = M x^ + G [y; tau], tau = K x^ + D y (y0, yl[, dyl/dt]).
struct SegmentLaw {
  MatrixXd M, G;
  Eigen::RowVectorXd K, D;
  int inputs = 2;
};

SegmentLaw law_of(const ClosedLoop& loop) {
  const StateLayout L = loop.layout();
  const std::vector<int> o = block_indices(L, true), p = block_indices(L, false);
  const MatrixXd Mopen(loop.open_matrix());
  SegmentLaw s;
  const bool rate = loop.spec().observer.damping > 0.0;
  s.inputs = rate ? 3 : 2;
  s.M = submatrix(Mopen, o, o);
  s.G = observer_inputs(loop, Mopen, o, p, rate);
  s.K.resize(static_cast<Eigen::Index>(o.size()));
  for (std::size_t i = 0; i < o.size(); ++i) s.K(static_cast<Eigen::Index>(i)) = loop.law_x()(o[i]);
  s.D = Eigen::RowVectorXd::Zero(s.inputs);
  s.D(0) = loop.law_y()(0), s.D(1) = loop.law_y()(1);
  return s;
}

}  // namespace

Eigen::VectorXcd export_detail::eigenvalues_by_real_part(const MatrixXd& M, const std::string& what) {
  const Eigen::EigenSolver<MatrixXd> es(M, false);
  if (es.info() != Eigen::Success) throw std::runtime_error(what + ": the eigenvalues did not converge");
  Eigen::VectorXcd z = es.eigenvalues();
  std::sort(z.data(), z.data() + z.size(), [](const std::complex<double>& a, const std::complex<double>& b) {
    return a.real() != b.real() ? a.real() > b.real() : a.imag() > b.imag();
  });
  return z;
}

CoupledLoopSpectrum independent_designs_on_coupled_plant(const std::vector<SegmentSpec>& segments,
                                                         ArmBase base) {
  const auto t0 = detail::Clock::now();
  if (segments.empty()) throw FieldError("segments", "must hold at least one segment");
  std::vector<PlantCoefficients> coefficients;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    segments[i].validate("segment[" + std::to_string(i + 1) + "]");
    coefficients.push_back(segments[i].plant);
  }
  const CoupledPlant plant = coupled_plant(coefficients, segments[0].space, segments[0].N, base);
  CoupledLoopSpectrum r;
  std::vector<SegmentLaw> laws;
  int size = 2 * plant.unknowns;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const ClosedLoop loop(segments[i]);
    const std::string seg = "segment " + std::to_string(i + 1) + ": ";
    if (!loop.ok()) {
      r.status = loop.status(), r.message = seg + loop.message();
      return r;
    }
    laws.push_back(law_of(loop));
    const std::vector<int> p = block_indices(loop.layout(), false);
    for (int j : p)
      if (loop.law_x()(j) != 0.0) {
        r.status = Status::not_applicable;
        r.message =
            seg + "the law reads the true state (state feedback), which the arm's sensors do not give";
        return r;
      }
    r.design_abscissa.push_back(
        eigenvalues_by_real_part(MatrixXd(loop.matrix()), seg + "its loop")(0).real());
    size += static_cast<int>(laws.back().M.rows());
  }
  // (x, x^_1, ..., x^_m): y_i = C_i x, tau_i = K_i x^_i + D_i y_i.
  const int n = plant.unknowns, np = 2 * n;
  MatrixXd F = MatrixXd::Zero(size, size);
  F.topLeftCorner(np, np) = MatrixXd(plant.A);
  int at = np;
  for (std::size_t i = 0; i < laws.size(); ++i) {
    const SegmentLaw& s = laws[i];
    const int no = static_cast<int>(s.M.rows()), m = s.inputs;
    MatrixXd Ci = MatrixXd::Zero(m, np);
    Ci.topRows(2) = plant.C.middleRows(2 * static_cast<Eigen::Index>(i), 2);
    if (m == 3) Ci(2, n + plant.unknown(plant.first[i + 1])) = 1.0;  // the tip's rate
    const Eigen::RowVectorXd tau_x = s.D * Ci;                       // tau_i's row on x, and on x^_i: K_i
    const Eigen::VectorXd b = plant.B.col(static_cast<Eigen::Index>(i)), g = s.G.col(m);
    F.topLeftCorner(np, np) += b * tau_x;
    F.block(0, at, np, no) += b * s.K;
    F.block(at, 0, no, np) = s.G.leftCols(m) * Ci + g * tau_x;
    F.block(at, at, no, no) = s.M + g * s.K;
    at += no;
  }
  r.eigenvalues = eigenvalues_by_real_part(F, "independent_designs_on_coupled_plant");
  r.abscissa = r.eigenvalues(0).real();
  r.design_decay = -*std::max_element(r.design_abscissa.begin(), r.design_abscissa.end());
  r.status = Status::success;
  r.wall_time_s = detail::seconds_since(t0);
  return r;
}

}  // namespace hyperarm
