// The arm's loop (coupled.hpp, MATH.md §16): each segment's observer and law closed around the
// coupled plant with its own sensors and couple, the joints' moments cancelled by the coupled design.
#include <algorithm>
#include <memory>
#include <optional>

#include "closed_loop/coupled_detail.hpp"
#include "core/timer.hpp"
#include "hyperarm/coupled.hpp"
#include "internal.hpp"

namespace hyperarm {

using Eigen::MatrixXd;
using namespace export_detail;
using coupled_detail::SegmentLaw;

Eigen::VectorXcd export_detail::eigenvalues_by_real_part(const MatrixXd& M, const std::string& what) {
  const Eigen::EigenSolver<MatrixXd> es(M, false);
  if (es.info() != Eigen::Success) throw std::runtime_error(what + ": the eigenvalues did not converge");
  Eigen::VectorXcd z = es.eigenvalues();
  std::sort(z.data(), z.data() + z.size(), [](const std::complex<double>& a, const std::complex<double>& b) {
    return a.real() != b.real() ? a.real() > b.real() : a.imag() > b.imag();
  });
  return z;
}

SegmentLaw coupled_detail::seed_law(const ClosedLoop& loop) {
  const StateLayout L = loop.layout();
  const std::vector<int> o = block_indices(L, true), p = block_indices(L, false);
  for (int j : p)
    if (loop.law_x()(j) != 0.0)
      throw std::invalid_argument(
          "the law reads the true state (state feedback), which the arm's sensors do not give");
  const MatrixXd Mopen(loop.open_matrix());
  SegmentLaw s;
  const bool rate = loop.spec().observer.damping > 0.0;
  s.inputs = rate ? 3 : 2;
  s.M = submatrix(Mopen, o, o);
  const MatrixXd G = observer_inputs(loop, Mopen, o, p, rate);
  s.G = G.leftCols(s.inputs);
  s.g = G.col(s.inputs);
  const auto n = static_cast<Eigen::Index>(o.size());
  s.K.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) s.K(i) = loop.law_x()(o[static_cast<std::size_t>(i)]);
  s.D = Eigen::RowVectorXd::Zero(s.inputs);
  s.D(0) = loop.law_y()(0), s.D(1) = loop.law_y()(1);
  s.Kb = Eigen::RowVectorXd::Zero(n), s.Db = Eigen::RowVectorXd::Zero(s.inputs);
  return s;
}

MatrixXd coupled_detail::arm_loop_matrix(const CoupledPlant& plant, const std::vector<SegmentLaw>& laws,
                                         bool cancel) {
  // (x, x^_1, ..., x^_m): y_i = C_i x, U_i = K_i x^_i + D_i y_i, tau_i = U_i - m^_{i+1}.
  const int n = plant.unknowns, np = 2 * n, m = static_cast<int>(laws.size());
  std::vector<int> at(m + 1, np);
  std::vector<MatrixXd> C(m);
  for (int i = 0; i < m; ++i) {
    at[i + 1] = at[i] + static_cast<int>(laws[i].M.rows());
    C[i] = MatrixXd::Zero(laws[i].inputs, np);
    C[i].topRows(2) = plant.C.middleRows(2 * i, 2);
    if (laws[i].inputs == 3) C[i](2, n + plant.unknown(plant.first[i + 1])) = 1.0;  // the tip's rate
  }
  MatrixXd F = MatrixXd::Zero(at[m], at[m]);
  F.topLeftCorner(np, np) = MatrixXd(plant.A);
  for (int i = 0; i < m; ++i) {
    const SegmentLaw& s = laws[i];
    const int no = static_cast<int>(s.M.rows());
    // The couple enters at the tip's velocity row alone: B's one entry, 1 / mass_J.
    const int J = plant.unknown(plant.first[i + 1]), row = n + J;
    const double bJ = plant.B(row, i);
    const Eigen::RowVectorXd U_x = s.D * C[i];  // U_i's row on x, and on x^_i: K_i
    F.row(row).head(np) += bJ * U_x;
    F.row(row).segment(at[i], no) += bJ * s.K;
    if (cancel && i + 1 < m) {
      const SegmentLaw& up = laws[i + 1];
      F.row(row).head(np) -= bJ * (up.Db * C[i + 1]);
      F.row(row).segment(at[i + 1], at[i + 2] - at[i + 1]) -= bJ * up.Kb;
      // The joint's rate and acceleration: tau_i holds base_mass theta_J'', which the joint's row
      // (mass_J theta_J'' = ... + tau_i) moves to its left-hand side.
      F(row, n + J) -= bJ * up.base_rate;
      F.row(row) *= plant.mass(plant.first[i + 1]) / (plant.mass(plant.first[i + 1]) - up.base_mass);
    }
    F.block(at[i], 0, no, np) = s.G * C[i] + s.g * U_x;
    F.block(at[i], at[i], no, no) = s.M + s.g * s.K;
  }
  return F;
}

namespace {

// Refuses, naming the field, what the coupled plant or the coupled design does not take.
void check_arm_spec(const SegmentSpec& s, const std::string& seg, ArmDesign design) {
  if (!s.taper.is_uniform())
    throw FieldError(seg + ".taper.law",
                     "the coupled plant is of uniform segments (a tapered one is designed alone)");
  if (design != ArmDesign::coupled) return;
  if (s.controller.type != ControllerType::output_feedback)
    throw FieldError(seg + ".controller.type", "the coupled design closes the arm by output feedback, got '" +
                                                   std::string(to_string(s.controller.type)) + "'");
  if (s.controller.linearise != Linearisation::none)
    throw FieldError(seg + ".controller.linearise", "the coupled design is about the straight arm (none)");
}

// The laws of the segments under `design`, with each one's abscissa alone; a failed design or a
// law that reads the true state is r's status.
std::vector<SegmentLaw> laws_of(const std::vector<SegmentSpec>& segments, ArmBase base, ArmDesign design,
                                CoupledLoopSpectrum& r, bool alone) {
  std::vector<SegmentLaw> laws;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const std::string seg = "segment " + std::to_string(i + 1) + ": ";
    const bool joint = design == ArmDesign::coupled && (i > 0 || base == ArmBase::clamped);
    if (joint) {
      const SegmentSpec& s = segments[i];
      laws.push_back(coupled_detail::joint_law(s, segments[0].space, segments[0].N,
                                               "segment[" + std::to_string(i + 1) + "]"));
      if (!alone) continue;
      // Alone: the segment with its base held (a clamped arm of one), closed by its own law.
      const CoupledPlant one = coupled_plant({s.plant}, segments[0].space, segments[0].N, ArmBase::clamped);
      r.design_abscissa.push_back(
          eigenvalues_by_real_part(coupled_detail::arm_loop_matrix(one, {laws.back()}, false),
                                   seg + "its loop")(0)
              .real());
      continue;
    }
    const ClosedLoop loop(segments[i]);
    if (!loop.ok()) {
      r.status = loop.status(), r.message = seg + loop.message();
      return {};
    }
    try {
      laws.push_back(coupled_detail::seed_law(loop));
    } catch (const std::invalid_argument& e) {
      r.status = Status::not_applicable, r.message = seg + e.what();
      return {};
    }
    if (alone)
      r.design_abscissa.push_back(
          eigenvalues_by_real_part(MatrixXd(loop.matrix()), seg + "its loop")(0).real());
  }
  return laws;
}

}  // namespace

// The coupled design's loop in the cascade's coordinates (MATH.md §16): z = (e_m, ..., e_1, p_1, ...,
// p_m), p_i the plant's states on segment i's nodes (its base's node the first segment's alone),
// e_i = p_i - x^_i. There the loop is block lower triangular: its eigenvalues are its diagonal
// blocks', each computed alone (the whole matrix's eigenproblem is too ill conditioned for the
// cascade's couplings); `residual` is the largest block above the diagonal relative to |F|.
Eigen::VectorXcd cascade_spectrum(const MatrixXd& F, const CoupledPlant& plant, int segments, int off,
                                  double& residual) {
  const int n = plant.unknowns, np = 2 * n, S = static_cast<int>(F.rows());
  std::vector<std::vector<int>> nodes(segments);
  for (int i = 0; i < segments; ++i)
    for (int J = (i == 0 ? off : plant.first[i] + 1); J <= plant.first[i + 1]; ++J)
      nodes[i].push_back(J - off);
  // z_r = x_{px[r]} - err[r] x_{ox[r]}: x = T^{-1} z has x_p = z_p (plant rows), x^ = z_p - z_e.
  std::vector<int> px(S), ox(S);
  std::vector<double> err(S);
  std::vector<int> start;  // the blocks' first rows in z
  int at = np, row = 0;
  std::vector<int> obs(segments);
  for (int i = 0; i < segments; ++i) obs[i] = at, at += 2 * static_cast<int>(nodes[i].size());
  auto place = [&](int i, bool error) {
    start.push_back(row);
    const int k = static_cast<int>(nodes[i].size());
    for (int q = 0; q < 2 * k; ++q, ++row) {
      const int x = q < k ? nodes[i][q] : n + nodes[i][q - k], xo = obs[i] + q;
      px[row] = x, ox[row] = xo, err[row] = error ? 1.0 : 0.0;
    }
  };
  for (int i = segments - 1; i >= 0; --i) place(i, true);
  for (int i = 0; i < segments; ++i) place(i, false);
  start.push_back(S);
  // G = T F T^{-1} entry by entry (no S x S temporaries): column c of T^{-1} is e_{px} + e_{ox} for a
  // plant's state, -e_{ox} for an error.
  auto G = [&](int r, int c) {
    auto Tf = [&](int col) { return F(px[r], col) - err[r] * F(ox[r], col); };
    return err[c] != 0.0 ? -Tf(ox[c]) : Tf(px[c]) + Tf(ox[c]);
  };
  residual = 0.0;
  double largest = 0.0;
  std::vector<std::complex<double>> z;
  for (std::size_t b = 0; b + 1 < start.size(); ++b) {
    const int r0 = start[b], size = start[b + 1] - r0;
    MatrixXd D(size, size);
    for (int c = 0; c < S; ++c)
      for (int r = r0; r < r0 + size; ++r) {
        const double g = G(r, c);
        largest = std::max(largest, std::abs(g));
        if (c >= r0 + size)
          residual = std::max(residual, std::abs(g));
        else if (c >= r0)
          D(r - r0, c - r0) = g;
      }
    const Eigen::VectorXcd e = eigenvalues_by_real_part(D, "coupled_loop_spectrum");
    z.insert(z.end(), e.data(), e.data() + e.size());
  }
  residual /= largest;
  Eigen::VectorXcd out = Eigen::Map<Eigen::VectorXcd>(z.data(), static_cast<Eigen::Index>(z.size()));
  std::sort(out.data(), out.data() + out.size(),
            [](const std::complex<double>& a, const std::complex<double>& b) {
              return a.real() != b.real() ? a.real() > b.real() : a.imag() > b.imag();
            });
  return out;
}

std::optional<coupled_detail::ArmLoop> coupled_detail::arm_loop(const std::vector<SegmentSpec>& segments,
                                                                ArmBase base, ArmDesign design,
                                                                CoupledLoopSpectrum& r, bool alone) {
  if (segments.empty()) throw FieldError("segments", "must hold at least one segment");
  std::vector<PlantCoefficients> coefficients;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    segments[i].validate("segment[" + std::to_string(i + 1) + "]");
    check_arm_spec(segments[i], "segment[" + std::to_string(i + 1) + "]", design);
    coefficients.push_back(segments[i].true_plant.value_or(segments[i].plant));
  }
  ArmLoop loop{coupled_plant(coefficients, segments[0].space, segments[0].N, base), {}, {}};
  r.design = design;
  loop.laws = laws_of(segments, base, design, r, alone);
  if (loop.laws.empty()) return std::nullopt;
  loop.F = arm_loop_matrix(loop.plant, loop.laws, design == ArmDesign::coupled);
  return loop;
}

CoupledLoopSpectrum coupled_loop_spectrum(const std::vector<SegmentSpec>& segments, ArmBase base,
                                          ArmDesign design, double tolerance) {
  const auto t0 = detail::Clock::now();
  if (!(tolerance > 0.0 && tolerance < 1.0)) throw FieldError("tolerance", "must be in (0, 1)");
  CoupledLoopSpectrum r;
  const std::optional<coupled_detail::ArmLoop> loop = coupled_detail::arm_loop(segments, base, design, r);
  if (!loop) return r;
  const MatrixXd& F = loop->F;
  const CoupledPlant& plant = loop->plant;
  // On the model the coupled loop is the cascade; on another plant (true_plant) it is not, and its
  // eigenvalues are the dense solve's, a measurement (as the independent designs').
  const bool model = std::all_of(segments.begin(), segments.end(), [](const SegmentSpec& s) {
    const PlantCoefficients& t = s.true_plant.value_or(s.plant);
    return t.a == s.plant.a && t.b == s.plant.b && t.c == s.plant.c && t.d == s.plant.d && t.l == s.plant.l;
  });
  if (design == ArmDesign::coupled && model) {
    r.eigenvalues = cascade_spectrum(F, plant, static_cast<int>(segments.size()),
                                     base == ArmBase::clamped ? 1 : 0, r.cascade_residual);
    if (!(r.cascade_residual <= 1e-10)) {
      r.status = Status::failed;
      r.message = "the coupled loop is not the cascade its design makes: a coupling of " +
                  three_digits(r.cascade_residual) + " of the loop's largest entry against the cascade";
      return r;
    }
  } else {
    r.eigenvalues = eigenvalues_by_real_part(F, "coupled_loop_spectrum");
  }
  r.abscissa = r.eigenvalues(0).real();
  r.design_decay = -*std::max_element(r.design_abscissa.begin(), r.design_abscissa.end());
  r.status = Status::success;
  if (design == ArmDesign::coupled && model &&
      (r.abscissa >= 0.0 || r.abscissa > -r.design_decay * (1.0 - tolerance))) {
    r.status = Status::failed;
    r.message = "the coupled loop's abscissa " + three_digits(r.abscissa) +
                (r.abscissa >= 0.0 ? " (unstable)" : "") + " misses the target decay: the designs' own " +
                three_digits(-r.design_decay) + " (relative tolerance " + three_digits(tolerance) + ")";
  }
  r.wall_time_s = detail::seconds_since(t0);
  return r;
}

}  // namespace hyperarm
