// The rod and the design model (rod.hpp, MATH.md §13): the coefficients the rod reduces to, and
// the same fitted to the rod's own small motion.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "hyperarm/rod.hpp"

namespace hyperarm {

PlantCoefficients design_coefficients(const RodParameters& p) {
  p.validate("rod");
  // The seed's (3.1) with c1 = -P: the dead load's compression P = -tip_force_x.
  return PlantCoefficients::from_physical(
      {.EI = p.EI, .I_rho = p.I_rho, .b1 = p.b1, .c1 = p.tip_force_x, .l = p.l});
}

void RodModel::validate(const std::string& prefix) const {
  check_fields(*this, fields(), prefix);
  if (!(cable_max_tension >= cable_pretension))
    throw FieldError(field_name(prefix, "cable_max_tension"),
                     "must be >= " + field_name(prefix, "cable_pretension") + " = " +
                         format_number(cable_pretension) + ", got " + format_number(cable_max_tension));
}

RodParameters rod_parameters(const PlantCoefficients& plant, const RodModel& m, const std::string& prefix) {
  m.validate(prefix);
  if (!(plant.a > 0.0) || !(plant.d > 0.0))
    throw FieldError(field_name(prefix, "model"),
                     "= rod needs a plant with a > 0 and d > 0 (EI = 1 / d, I_rho = "
                     "EI / a), got a = " +
                         format_number(plant.a) + ", d = " + format_number(plant.d));
  const PhysicalParameters physical = plant.physical();  // c1 = -P: the dead load's compression
  RodParameters p;
  p.l = physical.l;
  p.EI = physical.EI;
  p.I_rho = physical.I_rho;
  p.b1 = physical.b1;
  p.tip_force_x = physical.c1;
  p.rho_A = m.mass_ratio * p.I_rho / (p.l * p.l);
  p.c_t = -plant.b * p.rho_A;
  p.GA = p.EA = m.stiffness * p.EI / (p.l * p.l);
  p.gravity = m.gravity;
  p.gravity_angle = m.gravity_angle;
  p.base = RodBase::pinned;
  p.elements = m.elements;
  p.cable_offset = m.cable_offset;
  p.cable_pretension = m.cable_pretension;
  p.cable_max_tension = m.cable_max_tension;
  p.validate(prefix);
  return p;
}

RodParameters rod_parameters(const PlantCoefficients& plant, const RodModel& m, const Taper& taper,
                             const std::string& prefix) {
  RodParameters p = rod_parameters(plant, m, prefix);
  if (taper.is_uniform()) return p;
  taper.validate("taper");
  const double l = p.l, P = -p.tip_force_x;  // the reference compression c I_ref
  const Taper t = taper;
  p.stiffness_profile = [t, l](double s) { return t.e(s, l); };
  p.inertia_profile = [t, l](double s) { return t.i(s, l); };
  p.mass_profile = p.inertia_profile;
  if (P != 0.0) {
    p.tip_force_x = -P * t.r(l, l);
    // P'(s) by central differences (one-sided at the ends), 1e-10 relative for smooth profiles.
    p.distributed_load = [t, l, P](double s) {
      const double d = 1e-5 * l, lo = std::max(0.0, s - d), hi = std::min(l, s + d);
      return Eigen::Vector2d(P * (t.r(hi, l) - t.r(lo, l)) / (hi - lo), 0.0);
    };
  }
  return p;
}

namespace {

// The element angles of a run, one row per step (the start included).
struct Run {
  std::vector<Eigen::VectorXd> theta;
  std::vector<double> tau;  // the couple held over each step
};

Eigen::VectorXd angles(const Rod& rod, const RodState& x) {
  Eigen::VectorXd t(rod.elements());
  for (int e = 0; e < rod.elements(); ++e) t(e) = x.u(Rod::angle_index(e));
  return t;
}

// q_s at s = l from the last three elements' angles: the quadratic through them (at the middles
// 0, -h, -2h from the last) differentiated half an element beyond the last middle.
double tip_slope(const Eigen::VectorXd& t, double h) {
  const Eigen::Index n = t.size();
  return (2.0 * t(n - 1) - 3.0 * t(n - 2) + t(n - 3)) / h;
}

}  // namespace

IdentifiedCoefficients identify_coefficients(const RodParameters& p, double amplitude, double duration,
                                             double dt) {
  const Rod rod(p);
  const PlantCoefficients model = design_coefficients(p);
  const double l = p.l,
               omega = std::sqrt(std::max(model.a * std::pow(std::numbers::pi / l, 2) - model.c, 1e-6));
  IdentifiedCoefficients out;
  std::vector<Run> runs(2);
  const int steps = static_cast<int>(std::lround(duration / dt));
  for (int k = 0; k < 2; ++k) {
    RodState x =
        k == 0 ? rod.from_angles([&](double s) { return amplitude * std::cos(std::numbers::pi * s / l); })
               : rod.straight();
    RodStepper stepper(rod);
    runs[k].theta.push_back(angles(rod, x));
    for (int i = 0; i < steps; ++i) {
      const double tau = k == 0 ? 0.0 : amplitude * p.EI / l * std::sin(omega * (x.t + 0.5 * dt));
      const RodStepResult r = stepper.step(x, dt, tau);
      if (!r.ok()) {
        out.status = Status::failed;
        out.message = "identify_coefficients: " + r.message;
        return out;
      }
      runs[k].theta.push_back(angles(rod, x));
      runs[k].tau.push_back(tau);
    }
  }
  // q_tt = a q_ss + b q_t + c q at the interior elements and steps, by central differences.
  const int N = rod.elements();
  const double h = rod.h();
  std::vector<double> rows;
  std::vector<double> rhs;
  std::vector<double> slope, couple;
  for (const Run& run : runs)
    for (std::size_t k = 1; k + 1 < run.theta.size(); ++k) {
      const Eigen::VectorXd &tm = run.theta[k - 1], &t0 = run.theta[k], &tp = run.theta[k + 1];
      for (int e = 1; e + 1 < N; ++e) {
        rows.push_back((t0(e + 1) - 2.0 * t0(e) + t0(e - 1)) / (h * h));
        rows.push_back((tp(e) - tm(e)) / (2.0 * dt));
        rows.push_back(t0(e));
        rhs.push_back((tp(e) - 2.0 * t0(e) + tm(e)) / (dt * dt));
      }
      if (!run.tau.empty() && run.tau[k] != 0.0) {  // the couple of the step from k, at its middle
        slope.push_back(0.5 * (tip_slope(t0, h) + tip_slope(tp, h)));
        couple.push_back(run.tau[k]);
      }
    }
  const Eigen::Index m = static_cast<Eigen::Index>(rhs.size());
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>> A(rows.data(), m, 3);
  const Eigen::Map<const Eigen::VectorXd> y(rhs.data(), m);
  const Eigen::Vector3d abc = A.colPivHouseholderQr().solve(y);
  out.plant = model;
  out.plant.a = abc(0);
  out.plant.b = abc(1);
  out.plant.c = abc(2);
  const Eigen::Map<const Eigen::VectorXd> qs(slope.data(), static_cast<Eigen::Index>(slope.size()));
  const Eigen::Map<const Eigen::VectorXd> tq(couple.data(), static_cast<Eigen::Index>(couple.size()));
  out.plant.d = qs.dot(tq) / tq.squaredNorm();
  out.residual = (A * abc - y).norm() / std::max(y.norm(), 1e-300);
  out.samples = static_cast<int>(m);
  out.status = Status::success;
  return out;
}

}  // namespace hyperarm
