// The arm's loop in time (coupled.hpp, MATH.md §16): the linear loop stepped exactly, e^{F dt}.
#include <cmath>
#include <numbers>
#include <unsupported/Eigen/MatrixFunctions>

#include "closed_loop/coupled_detail.hpp"
#include "core/timer.hpp"
#include "export/internal.hpp"
#include "hyperarm/fields.hpp"
#include "hyperarm/robustness.hpp"

namespace hyperarm {

CoupledLoopResponse coupled_loop_response(const std::vector<SegmentSpec>& segments, ArmBase base,
                                          ArmDesign design, double T, int samples,
                                          const std::function<double(double)>& initial) {
  const auto t0 = detail::Clock::now();
  if (!(std::isfinite(T) && T > 0.0)) throw FieldError("T", "must be > 0 and finite");
  if (samples < 1 || samples > 100000) throw FieldError("samples", "must be in [1, 100000]");
  CoupledLoopSpectrum s;
  CoupledLoopResponse r;
  r.design = design;
  const std::optional<coupled_detail::ArmLoop> loop =
      coupled_detail::arm_loop(segments, base, design, s, false);
  if (!loop) {
    r.status = s.status, r.message = s.message;
    return r;
  }
  const CoupledPlant& p = loop->plant;
  const int n = p.unknowns, off = base == ArmBase::clamped ? 1 : 0, m = p.segments();
  const double L = p.S.back();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(loop->F.rows());
  for (int J = off; J < static_cast<int>(p.S.size()); ++J)
    x(J - off) = initial    ? initial(p.S[J])
                 : off == 0 ? 0.1 * std::cos(0.5 * std::numbers::pi * p.S[J] / L)
                            : 0.1 * std::sin(0.5 * std::numbers::pi * p.S[J] / L);
  const double dt = T / samples;
  const Eigen::MatrixXd Phi = (loop->F * dt).exp();
  // The norm: the plant's mass-weighted (theta, theta_t), and the observers' states' squares over
  // the node count (their layouts differ between the designs).
  auto norm = [&](const Eigen::VectorXd& z) {
    double acc = 0.0;
    for (int k = 0; k < n; ++k) acc += p.mass(k + off) * (z(k) * z(k) + z(n + k) * z(n + k));
    return std::sqrt(acc + z.tail(z.size() - 2 * n).squaredNorm() / static_cast<double>(p.S.size()));
  };
  r.tip.assign(m, {});
  for (int k = 0; k <= samples; ++k) {
    if (k > 0) x = Phi * x;
    if (!x.allFinite()) {
      r.status = Status::diverged;
      r.message = "the state stopped being finite at t = " + std::to_string(k * dt) + " s";
      return r;
    }
    r.t.push_back(k * dt);
    for (int i = 0; i < m; ++i) r.tip[i].push_back(x(p.unknown(p.first[i + 1])));
    r.norm.push_back(norm(x));
  }
  // -d ln(norm)/dt by least squares over the second half.
  double st = 0, sy = 0, stt = 0, sty = 0, c = 0;
  for (int k = samples / 2; k <= samples; ++k) {
    if (!(r.norm[k] > 0.0)) continue;
    const double y = std::log(r.norm[k]);
    st += r.t[k], sy += y, stt += r.t[k] * r.t[k], sty += r.t[k] * y, c += 1.0;
  }
  if (c < 2.0) {
    r.status = Status::not_applicable;
    r.message = "the response is zero (a zero initial shape): no decay to measure";
    return r;
  }
  r.decay_rate = -(c * sty - st * sy) / (c * stt - st * st);
  r.status = Status::success;
  r.wall_time_s = detail::seconds_since(t0);
  return r;
}

namespace {

// The largest abscissa over the box's corners at r (and the corner), every segment scaled alike.
std::pair<double, PlantScale> worst_corner(const coupled_detail::ArmLoop& loop,
                                           const std::vector<SegmentSpec>& segments, ArmBase base,
                                           bool cancel, double r, int& plants) {
  std::pair<double, PlantScale> worst{-INFINITY, {1, 1, 1, 1}};
  for (int corner = 0; corner < 16; ++corner) {
    PlantScale scale;
    for (int p = 0; p < 4; ++p) scale[p] = (corner >> p & 1) ? 1.0 + r : 1.0 - r;
    std::vector<PlantCoefficients> c;
    for (const SegmentSpec& s : segments) c.push_back(scaled_plant(s.true_plant.value_or(s.plant), scale));
    const CoupledPlant plant = coupled_plant(c, segments[0].space, segments[0].N, base);
    const double a = export_detail::eigenvalues_by_real_part(
                         coupled_detail::arm_loop_matrix(plant, loop.laws, cancel), "coupled_loop_radius")(0)
                         .real();
    ++plants;
    if (a > worst.first) worst = {a, scale};
  }
  return worst;
}

}  // namespace

CoupledLoopRadius coupled_loop_radius(const std::vector<SegmentSpec>& segments, ArmBase base,
                                      ArmDesign design, double r_max, double tolerance) {
  const auto t0 = detail::Clock::now();
  if (!(r_max > 0.0 && r_max < 1.0)) throw FieldError("r_max", "must be in (0, 1)");
  if (!(tolerance > 0.0 && tolerance < r_max)) throw FieldError("tolerance", "must be in (0, r_max)");
  CoupledLoopSpectrum s;
  CoupledLoopRadius r;
  r.design = design;
  const std::optional<coupled_detail::ArmLoop> loop =
      coupled_detail::arm_loop(segments, base, design, s, false);
  if (!loop) {
    r.status = s.status, r.message = s.message;
    return r;
  }
  const bool cancel = design == ArmDesign::coupled;
  r.nominal_abscissa = export_detail::eigenvalues_by_real_part(loop->F, "coupled_loop_radius")(0).real();
  r.plants = 1;
  r.status = Status::success;
  if (r.nominal_abscissa >= 0.0) {
    r.message =
        "the nominal loop is unstable (abscissa " + export_detail::three_digits(r.nominal_abscissa) + ")";
    r.wall_time_s = detail::seconds_since(t0);
    return r;
  }
  double lo = 0.0, hi = r_max;
  const auto top = worst_corner(*loop, segments, base, cancel, hi, r.plants);
  if (top.first < 0.0) {
    r.radius = r_max, r.message = "stable on every corner up to r_max";
  } else {
    r.worst_scale = top.second;
    while (hi - lo > tolerance) {
      const double mid = 0.5 * (lo + hi);
      const auto w = worst_corner(*loop, segments, base, cancel, mid, r.plants);
      if (w.first < 0.0)
        lo = mid;
      else
        hi = mid, r.worst_scale = w.second;
    }
    r.radius = lo;
  }
  r.wall_time_s = detail::seconds_since(t0);
  return r;
}

}  // namespace hyperarm
