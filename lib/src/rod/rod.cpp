// The planar Cosserat rod (rod.hpp, MATH.md §13): staggered nodes and element angles, the strains
// per element, the curvature at the nodes between them, and the discrete-gradient midpoint step
// solved by Newton with a banded Jacobian (differences of the residual, columns coloured by the
// stencil's width).
#include "hyperarm/rod.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <string>

#include "banded.hpp"
#include "rod_sections.hpp"

namespace hyperarm {

namespace {

using Eigen::VectorXd;

constexpr int kHalfBand = 4;  // an element couples x_e .. y_{e+1} (5 entries); a curvature, 2 angles 3 apart

// sin(x) / x, by its series near 0.
template <class T>
T sinc(T x) {
  using std::sin;
  if (std::abs(x) < 1e-4) return 1.0 - x * x / 6.0;
  return sin(x) / x;
}

}  // namespace

namespace {
// A profile's value at s: 1 when empty; a FieldError naming it where it is not positive and finite.
double profile(const std::function<double(double)>& f, const char* name, double s) {
  if (!f) return 1.0;
  const double v = f(s);
  if (!(v > 0.0) || !std::isfinite(v))
    throw FieldError(std::string("rod.") + name, "must be positive and finite along the rod, got " +
                                                     format_number(v) + " at s = " + format_number(s));
  return v;
}
}  // namespace

Rod::Rod(const RodParameters& p) : p_(p) {
  p_.validate("rod");
  const int N = p_.elements;
  const double h = this->h(), l = p_.l;
  auto sec = std::make_shared<detail::RodSections>();
  mass_ = VectorXd::Zero(size());
  sec->damping = VectorXd::Zero(size());
  sec->dead = VectorXd::Zero(size());
  sec->EA.resize(N), sec->GA.resize(N), sec->EI.resize(N + 1);
  const Eigen::Vector2d g(p_.gravity * std::cos(p_.gravity_angle), p_.gravity * std::sin(p_.gravity_angle));
  for (int i = 0; i <= N; ++i) {  // node i's cell: [s_i - h/2, s_i + h/2] within [0, l], valued at its middle
    const bool end = i == 0 || i == N;
    const double share = end ? 0.5 * h : h, at = i == 0 ? 0.25 * h : i == N ? l - 0.25 * h : i * h;
    const double m = p_.rho_A * profile(p_.mass_profile, "mass_profile", at) * share;
    mass_(x_index(i)) = mass_(x_index(i) + 1) = m;
    sec->damping(x_index(i)) = sec->damping(x_index(i) + 1) = p_.c_t / p_.rho_A * m;
    Eigen::Vector2d f = m * g;
    if (p_.distributed_load) {
      const Eigen::Vector2d w = p_.distributed_load(at);
      if (!w.allFinite())
        throw FieldError("rod.distributed_load", "must be finite along the rod, not at s = " + format_number(at));
      f += share * w;
    }
    if (i == N) f += Eigen::Vector2d(p_.tip_force_x, p_.tip_force_y);
    sec->dead.segment<2>(x_index(i)) = f;
    sec->EI(i) = p_.EI * profile(p_.stiffness_profile, "stiffness_profile", at);
  }
  for (int e = 0; e < N; ++e) {
    const double at = (e + 0.5) * h, k = profile(p_.stiffness_profile, "stiffness_profile", at);
    mass_(angle_index(e)) = p_.I_rho * profile(p_.inertia_profile, "inertia_profile", at) * h;
    sec->damping(angle_index(e)) = p_.b1 / p_.I_rho * mass_(angle_index(e));
    sec->EA(e) = p_.EA * k, sec->GA(e) = p_.GA * k;
  }
  for (std::size_t k = 0; k < p_.joints.size(); ++k) sec->anchors.push_back(joint_node(static_cast<int>(k)) - 1);
  sec->anchors.push_back(N - 1);
  sec->loaded = sec->dead.cwiseAbs().maxCoeff() > 0.0;
  sec->stiffest = std::max({sec->EA.maxCoeff(), sec->GA.maxCoeff(), sec->EI.maxCoeff() / h});
  sec->softest_axial = std::min(sec->EA.minCoeff(), sec->GA.minCoeff());
  sec->softest_bending = sec->EI.minCoeff();
  sections_ = std::move(sec);
}

int Rod::joint_node(int k) const {
  if (k < 0 || k >= static_cast<int>(p_.joints.size()))
    throw std::invalid_argument("Rod::joint_node: no joint " + std::to_string(k) + " (the rod has " +
                                std::to_string(p_.joints.size()) + ")");
  return static_cast<int>(std::lround(p_.joints[static_cast<std::size_t>(k)] / h()));
}

RodState Rod::straight(double angle) const {
  return from_angles([angle](double) { return angle; });
}

RodState Rod::from_angles(const std::function<double(double)>& theta) const {
  RodState x;
  x.u = VectorXd::Zero(size());
  x.v = VectorXd::Zero(size());
  const double h = this->h();
  for (int e = 0; e < p_.elements; ++e) {
    const double a = theta((e + 0.5) * h);
    x.u(angle_index(e)) = a;
    x.u.segment<2>(x_index(e + 1)) =
        x.u.segment<2>(x_index(e)) + h * Eigen::Vector2d(std::cos(a), std::sin(a));
  }
  return x;
}

namespace {

template <class T>
using Vec = Eigen::Matrix<T, Eigen::Dynamic, 1>;

// cos and sin of half of each element's angle in u (the step's start, computed once a step).
Eigen::ArrayXXd half_angles(const VectorXd& u, int elements) {
  Eigen::ArrayXXd h(elements, 2);
  for (int e = 0; e < elements; ++e) {
    const double a = 0.5 * u(Rod::angle_index(e));
    h(e, 0) = std::cos(a), h(e, 1) = std::sin(a);
  }
  return h;
}

// The cables' tension through element e: the pairs of every segment whose anchor is at or beyond it.
double cable_tension(const detail::RodSections& sec, const RodInput& in, int e) {
  double t = in.cable_a + in.cable_b;
  for (std::size_t k = 0; k < in.joints.size(); ++k)
    if (e <= sec.anchors[k]) t += in.joints[k].cable_a + in.joints[k].cable_b;
  return t;
}

// The discrete gradient of the potential between u0 and u1 (the gradient when they are equal),
// minus the loads' forces (the dead loads times dead_scale); for T = std::complex<double> as well
// (the Jacobian by complex steps). The trigonometric values come from the half angles (one sincos
// an element and a call, with `half0` the start's, cos and sin of theta0 / 2, when u0 is fixed):
// with (ca, sa), (cb, sb) those of theta0 / 2 and theta1 / 2, cos theta1 = cb^2 - sb^2,
// cos theta_m = ca cb - sa sb, and so on.
template <class T>
void potential_gradient(const RodParameters& p, const detail::RodSections& sec, const Vec<T>& u0,
                        const Vec<T>& u1, const RodInput& in, const Eigen::ArrayXXd* half0, double dead_scale,
                        Vec<T>& g) {
  using std::cos, std::sin;
  const int N = p.elements;
  const double h = p.l / N;
  g.setZero(u1.size());
  for (int e = 0; e < N; ++e) {  // shear and extension
    const Eigen::Index a = Rod::angle_index(e), i = Rod::x_index(e), j = Rod::x_index(e + 1);
    const T t0 = u0(a), t1 = u1(a);
    const T ca = half0 ? T((*half0)(e, 0)) : T(cos(0.5 * t0)),
            sa = half0 ? T((*half0)(e, 1)) : T(sin(0.5 * t0));
    const T cbh = cos(0.5 * t1), sbh = sin(0.5 * t1);
    const T c0 = ca * ca - sa * sa, s0 = 2.0 * sa * ca, c1 = cbh * cbh - sbh * sbh, s1 = 2.0 * sbh * cbh;
    const T cm = ca * cbh - sa * sbh, sm = sa * cbh + ca * sbh;
    const T half_step = 0.5 * (t1 - t0);
    const T S = std::abs(half_step) < 1e-4 ? sinc(half_step) : T((sbh * ca - cbh * sa) / half_step);
    const T cb = 0.5 * (c0 + c1), sb = 0.5 * (s0 + s1);
    const T dx0 = (u0(j) - u0(i)) / h, dy0 = (u0(j + 1) - u0(i + 1)) / h;
    const T dx1 = (u1(j) - u1(i)) / h, dy1 = (u1(j + 1) - u1(i + 1)) / h;
    const T dxb = 0.5 * (dx0 + dx1), dyb = 0.5 * (dy0 + dy1);
    const T nu1 = 0.5 * ((c0 * dx0 + s0 * dy0) + (c1 * dx1 + s1 * dy1)) - 1.0;
    const T nu2 = 0.5 * ((-s0 * dx0 + c0 * dy0) + (-s1 * dx1 + c1 * dy1));
    const T f1 = h * (sec.EA(e) * nu1 + cable_tension(sec, in, e)), f2 = h * sec.GA(e) * nu2;  // the cables compress
    const T fx = (f1 * cb - f2 * sb) / h, fy = (f1 * sb + f2 * cb) / h;
    g(j) += fx, g(j + 1) += fy;
    g(i) -= fx, g(i + 1) -= fy;
    g(a) += S * (f1 * (-dxb * sm + dyb * cm) + f2 * (-dxb * cm - dyb * sm));
  }
  const auto mid = [&](Eigen::Index k) { return T(0.5) * (u0(k) + u1(k)); };
  for (int i = 1; i < N; ++i) {  // bending at the nodes between elements (Voronoi length h)
    const T M = sec.EI(i) * (mid(Rod::angle_index(i)) - mid(Rod::angle_index(i - 1))) / h;
    g(Rod::angle_index(i)) += M;
    g(Rod::angle_index(i - 1)) -= M;
  }
  if (p.base == RodBase::clamped)
    g(Rod::angle_index(0)) += sec.EI(0) * (mid(Rod::angle_index(0)) - p.base_angle) / (0.5 * h);
  if (sec.loaded)
    for (int i = 0; i <= N; ++i) {
      g(Rod::x_index(i)) -= dead_scale * sec.dead(Rod::x_index(i));
      g(Rod::x_index(i) + 1) -= dead_scale * sec.dead(Rod::x_index(i) + 1);
    }
  // Each segment's couple and cables' r_c (a - b) at its tip: at a joint on the angle there, the mean
  // of the two elements beside it (half the couple on each: a moment that jumps at the joint, exact);
  // at the rod's tip on the last element. The cables' reaction is on the eyelets at the base, fixed
  // in the world (at base_angle), not on the rod.
  for (std::size_t k = 0; k < in.joints.size(); ++k) {
    const double half = 0.5 * (in.joints[k].couple + p.cable_offset * (in.joints[k].cable_a - in.joints[k].cable_b));
    g(Rod::angle_index(sec.anchors[k])) -= half;
    g(Rod::angle_index(sec.anchors[k] + 1)) -= half;
  }
  g(Rod::angle_index(N - 1)) -= in.tip_couple + p.cable_offset * (in.cable_a - in.cable_b);
  if (in.load.size() > 0) g -= in.load.cast<T>();
}

// The step's residual (rod.hpp's step_residual), dt = 0 for the statics.
template <class T>
Vec<T> residual(const RodParameters& p, const detail::RodSections& sec, const VectorXd& mass, const Vec<T>& u0,
                const VectorXd& v0, const Vec<T>& u1, double dt, const RodInput& in,
                const Eigen::ArrayXXd* half0 = nullptr, double dead_scale = 1.0) {
  Vec<T> R;
  potential_gradient<T>(p, sec, u0, u1, in, half0, dead_scale, R);
  if (dt > 0.0) {
    for (Eigen::Index k = 0; k < R.size(); ++k) {  // M (v1 - v0) / dt + C vmid, v1 = 2 vmid - v0
      const T vmid = (u1(k) - u0(k)) / dt;
      R(k) += mass(k) * (2.0 * (vmid - v0(k))) / dt + sec.damping(k) * vmid;
    }
  }
  for (Eigen::Index k = 0; k < 2; ++k) R(k) = u1(k) - u0(k);  // the base node stays where it is
  return R;
}

// The size of the step's forces, the residual's scale in its report.
double force_scale(const RodParameters& p, const detail::RodSections& sec, const RodInput& in) {
  const double h = p.l / p.elements;
  double couples = std::abs(in.tip_couple) + p.cable_offset * (in.cable_a + in.cable_b);
  for (const JointDrive& d : in.joints)
    couples = std::max(couples, std::abs(d.couple) + p.cable_offset * (d.cable_a + d.cable_b));
  const double load = in.load.size() > 0 ? in.load.cwiseAbs().maxCoeff() / h : 0.0;
  // (the dead loads include the tip load, at the last node)
  return std::max({sec.stiffest, couples / h, cable_tension(sec, in, 0), sec.dead.cwiseAbs().maxCoeff() / h, load});
}

void check_tensions(double a, double b, const std::string& whose) {
  if (!(a >= 0.0) || !(b >= 0.0) || !std::isfinite(a + b))
    throw std::invalid_argument(whose + " cables' tensions must be >= 0 and finite (cables only pull), got " +
                                format_number(a) + " and " + format_number(b));
}

void check_input(const RodInput& in, const RodParameters& p, Eigen::Index size) {
  if (in.load.size() != 0 && (in.load.size() != size || !in.load.allFinite()))
    throw std::invalid_argument("the rod's load must hold " + std::to_string(size) +
                                " finite generalised forces (one per entry of u), got " +
                                std::to_string(in.load.size()) + (in.load.allFinite() ? "" : " not all finite"));
  if (!std::isfinite(in.tip_couple)) throw std::invalid_argument("the rod's tip couple is not finite");
  check_tensions(in.cable_a, in.cable_b, "the tip's");
  if (!in.joints.empty() && in.joints.size() != p.joints.size())
    throw std::invalid_argument("the rod's input drives " + std::to_string(in.joints.size()) +
                                " joints; the rod has " + std::to_string(p.joints.size()) + " (rod.joints)");
  for (std::size_t k = 0; k < in.joints.size(); ++k) {
    if (!std::isfinite(in.joints[k].couple))
      throw std::invalid_argument("joint " + std::to_string(k) + "'s couple is not finite");
    check_tensions(in.joints[k].cable_a, in.joints[k].cable_b, "joint " + std::to_string(k) + "'s");
  }
}

}  // namespace

VectorXd Rod::step_residual(const VectorXd& u0, const VectorXd& v0, const VectorXd& u1, double dt,
                            const RodInput& input) const {
  return residual<double>(p_, *sections_, mass_, u0, v0, u1, dt, input);
}

void RodParameters::validate(const std::string& prefix) const {
  check_fields(*this, fields(), prefix);
  if (!(cable_max_tension >= cable_pretension))
    throw FieldError(field_name(prefix, "cable_max_tension"),
                     "must be >= " + field_name(prefix, "cable_pretension") + " = " +
                         format_number(cable_pretension) + ", got " + format_number(cable_max_tension));
  const double h = l / elements;
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const double s = joints[k], nodes = s / h;
    const std::string name = field_name(prefix, "joints") + "[" + std::to_string(k) + "]";
    if (!(s > (k == 0 ? 0.0 : joints[k - 1])) || !(s < l))
      throw FieldError(name, "must increase within (0, " + format_number(l) + "), got " + format_number(s));
    if (std::abs(nodes - std::round(nodes)) > 1e-9 * std::max(1.0, nodes))
      throw FieldError(name, "= " + format_number(s) + " must be at a node: a multiple of l / elements = " +
                                 format_number(h));
  }
}

CableTensions allocate_cables(const RodParameters& p, double couple) {
  p.validate("rod");
  if (!std::isfinite(couple)) throw std::invalid_argument("allocate_cables: the couple is not finite");
  CableTensions t;
  const double half = 0.5 * couple / p.cable_offset;
  const auto held = [&](double want, double& got) {
    got = std::clamp(want, 0.0, p.cable_max_tension);
    t.slack = t.slack || want < 0.0;
    t.saturated = t.saturated || want > p.cable_max_tension;
  };
  held(p.cable_pretension + half, t.a);
  held(p.cable_pretension - half, t.b);
  t.couple = p.cable_offset * (t.a - t.b);
  return t;
}

Eigen::Vector2d Rod::cable_lengths(const RodState& x, int segment) const {
  if (segment < -1 || segment >= segments())
    throw std::invalid_argument("Rod::cable_lengths: no segment " + std::to_string(segment));
  const int anchor = sections_->anchors[static_cast<std::size_t>(segment < 0 ? segments() - 1 : segment)];
  const double h = this->h();
  double stretched = 0.0;
  for (int e = 0; e <= anchor; ++e) {
    const double t = x.u(angle_index(e));
    const Eigen::Vector2d d = (node(x, e + 1) - node(x, e)) / h;
    stretched += h * (std::cos(t) * d.x() + std::sin(t) * d.y());
  }
  const bool joint = segment >= 0 && segment < segments() - 1;  // turned by the angle at the joint
  const double at = joint ? 0.5 * (x.u(angle_index(anchor)) + x.u(angle_index(anchor + 1))) : x.u(angle_index(anchor));
  const double turn = p_.cable_offset * (at - p_.base_angle);
  return {stretched - turn, stretched + turn};
}

Rod::Jacobian::Jacobian() = default;
Rod::Jacobian::~Jacobian() = default;

double Rod::scaled_residual(const VectorXd& R) const {
  const double h = this->h(), position = h / sections_->softest_axial, angle = h / sections_->softest_bending;
  double worst = 0.0;
  for (Eigen::Index k = 0; k < R.size(); ++k)
    worst = std::max(worst, std::abs(R(k)) * (k % 3 == 2 ? angle : position));
  return worst;
}

VectorXd Rod::geometric_update(const VectorXd& u, const VectorXd& du) const {
  // With nu = R(theta)^T (r_{e+1} - r_e) / h, the correction's change of the strains to first order
  // is dnu = R^T d(r_{e+1} - r_e) / h + dtheta (nu_2, -nu_1); the element is then rebuilt as
  // h R(theta + dtheta) (nu + dnu): the same first-order change as u - du (Newton's convergence
  // kept), without the shear and extension a rotation by a finite dtheta of the chord would add.
  VectorXd out = u - du;
  const double h = this->h();
  for (int e = 0; e < p_.elements; ++e) {
    const Eigen::Index a = angle_index(e), i = x_index(e), j = x_index(e + 1);
    const double t = u(a), c = std::cos(t), s = std::sin(t);
    const Eigen::Vector2d d = (u.segment<2>(j) - u.segment<2>(i)) / h;
    const Eigen::Vector2d dd = -(du.segment<2>(j) - du.segment<2>(i)) / h;
    const Eigen::Vector2d nu(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
    const double dt = -du(a);
    const Eigen::Vector2d nu1 = nu + Eigen::Vector2d(c * dd.x() + s * dd.y(), -s * dd.x() + c * dd.y()) +
                                dt * Eigen::Vector2d(nu.y(), -nu.x());
    const double cn = std::cos(out(a)), sn = std::sin(out(a));
    out.segment<2>(j) = out.segment<2>(i) + h * Eigen::Vector2d(cn * nu1.x() - sn * nu1.y(), sn * nu1.x() + cn * nu1.y());
  }
  return out;
}

RodStepResult Rod::newton(const Residual& residual, const ComplexResidual& complex_residual, VectorXd& u,
                          double scale, const RodNewtonOptions& o, Jacobian& J, bool geometric) const {
  const Eigen::Index n = size();
  if (!J.lu) J.lu = std::make_unique<detail::BandedLU>(n, kHalfBand, kHalfBand);
  RodStepResult r;
  VectorXd R = residual(u);
  double previous = std::numeric_limits<double>::infinity();
  for (int it = 0;; ++it) {
    r.residual = R.cwiseAbs().maxCoeff() / scale;
    r.iterations = it;
    if (!std::isfinite(r.residual) || it == o.max_iterations) break;
    const bool fresh = !J.valid;
    if (fresh) {
      // By complex steps (exact to rounding, however stiff EA and GA are beside EI), the columns
      // j = c (mod 2 kHalfBand + 1) stepped together: no two of them reach a common row.
      constexpr double step = 1e-30;
      J.lu->zero();
      const int colours = 2 * kHalfBand + 1;
      for (int c = 0; c < colours; ++c) {
        Eigen::VectorXcd up = u.cast<std::complex<double>>();
        for (Eigen::Index j = c; j < n; j += colours) up(j) += std::complex<double>(0.0, step);
        const Eigen::VectorXcd Rp = complex_residual(up);
        for (Eigen::Index j = c; j < n; j += colours)
          for (Eigen::Index i = std::max<Eigen::Index>(0, j - kHalfBand); i <= std::min(n - 1, j + kHalfBand);
               ++i)
            J.lu->at(i, j) = Rp(i).imag() / step;
      }
      ++J.refreshed;
      J.valid = J.lu->factor();
      if (!J.valid) break;
    }
    VectorXd du = R;
    J.lu->solve(du);
    const double size_du = du.cwiseAbs().maxCoeff();
    if (!fresh && !(size_du <= 0.5 * previous)) {  // a stale Jacobian: rebuild it here, this step not taken
      J.valid = false;
      continue;
    }
    if (geometric)
      u = geometric_update(u, du);
    else
      u -= du;
    R = residual(u);
    if (!J.keep) J.valid = false;
    // Converged when the correction is below the tolerance: after a fresh Jacobian the error left
    // is of the order of its square. A stale Jacobian (built at an earlier iterate, where the
    // strains differed) can be wrong in the soft directions, bending beside stiff shear and
    // extension, and its correction small while the angles are not converged; its step counts only
    // with the residual small too, each row over the rod's softest stiffness of its kind (EI / h
    // for an angle, the softer of EA, GA over h for a position): an estimate of the error left,
    // on the safe side where the profiles vary.
    const double limit = o.tolerance * (1.0 + u.cwiseAbs().maxCoeff());
    if (size_du <= limit && R.allFinite() && (fresh || scaled_residual(R) <= limit)) {
      r.residual = R.cwiseAbs().maxCoeff() / scale;
      r.iterations = it + 1;
      r.status = Status::success;
      return r;
    }
    if (size_du <= limit && !fresh) J.valid = false;  // small, but the residual says not yet: rebuild
    previous = size_du;
  }
  J.valid = false;
  r.status = Status::failed;
  return r;
}

RodStepResult Rod::step(RodState& x, double dt, const RodInput& input, const RodNewtonOptions& o) const {
  Jacobian J;
  return step_with(x, dt, input, o, J);
}

RodStepResult RodStepper::step(RodState& x, double dt, const RodInput& input, const RodNewtonOptions& o) {
  if (dt != dt_) J_.valid = false;  // the inertia's share of the Jacobian is mass 2 / dt^2
  dt_ = dt;
  return rod_.step_with(x, dt, input, o, J_);
}

RodStepResult Rod::step_with(RodState& x, double dt, const RodInput& input, const RodNewtonOptions& o,
                             Jacobian& J) const {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw std::invalid_argument("Rod::step: dt must be positive, got " + format_number(dt));
  check_input(input, p_, size());
  const double scale = force_scale(p_, *sections_, input);
  VectorXd u1 = x.u + dt * x.v;  // the first guess: the state moved by its velocity
  const Eigen::ArrayXXd half0 = half_angles(x.u, p_.elements);
  const auto real = [&](const VectorXd& u) {
    return residual<double>(p_, *sections_, mass_, x.u, x.v, u, dt, input, &half0);
  };
  const auto complex = [&](const Eigen::VectorXcd& u) {
    const Eigen::VectorXcd u0 = x.u.cast<std::complex<double>>();
    return residual<std::complex<double>>(p_, *sections_, mass_, u0, x.v, u, dt, input, &half0);
  };
  RodStepResult r = newton(real, complex, u1, scale, o, J);
  if (!r.ok()) {
    r.message = "the rod's step from t = " + format_number(x.t) + " to " + format_number(x.t + dt) +
                " did not converge: residual " + format_number(r.residual) + " after " +
                std::to_string(r.iterations) + " Newton iterations (reduce dt)";
    return r;
  }
  x.v = 2.0 * (u1 - x.u) / dt - x.v;
  x.v.head(2).setZero();
  x.u = std::move(u1);
  x.t += dt;
  return r;
}

RodStepResult Rod::equilibrium(RodState& x, const RodInput& input, int load_steps,
                               const RodNewtonOptions& o) const {
  if (load_steps < 1) throw std::invalid_argument("Rod::equilibrium: load_steps must be >= 1");
  check_input(input, p_, size());
  RodStepResult r;
  VectorXd u = x.u;
  for (int k = 1; k <= load_steps; ++k) {
    const double lambda = static_cast<double>(k) / load_steps;
    RodInput tau(lambda * input.tip_couple, lambda * input.cable_a, lambda * input.cable_b);
    if (input.load.size() > 0) tau.load = lambda * input.load;
    for (const JointDrive& d : input.joints)
      tau.joints.push_back({lambda * d.couple, lambda * d.cable_a, lambda * d.cable_b});
    const VectorXd base = x.u;
    u = detail::prestressed(p_, *sections_, u, tau, lambda);
    const auto real = [&](const VectorXd& w) {
      VectorXd R = residual<double>(p_, *sections_, mass_, w, w, w, 0.0, tau, nullptr, lambda);
      R.head(2) = w.head(2) - base.head(2);
      return R;
    };
    const auto complex = [&](const Eigen::VectorXcd& w) {
      Eigen::VectorXcd R =
          residual<std::complex<double>>(p_, *sections_, mass_, w, x.v, w, 0.0, tau, nullptr, lambda);
      R.head(2) = w.head(2) - base.head(2).cast<std::complex<double>>();
      return R;
    };
    const double scale = force_scale(p_, *sections_, tau);
    Jacobian J;
    J.keep = false;  // far from the solution (a load step): Newton's method proper
    r = newton(real, complex, u, scale, o, J, /*geometric*/ true);
    if (!r.ok()) {
      r.message = "the rod's statics did not converge at " + std::to_string(k) + " of " +
                  std::to_string(load_steps) + " load steps: residual " + format_number(r.residual) +
                  " (raise the load steps)";
      return r;
    }
  }
  // A pinned rod's statics are the same under a turn of every angle (the residual holds the angles'
  // differences and their sines and cosines; the cables' and the couple's moments do not depend on
  // them), and Newton's first corrections from a guess far from the load can take whole turns:
  // the equilibrium is reported with its base element's angle nearest the guess's.
  if (p_.base == RodBase::pinned) {
    const double turn = 2.0 * std::numbers::pi;
    const double turns = std::round((u(angle_index(0)) - x.u(angle_index(0))) / turn);
    for (int e = 0; e < p_.elements; ++e) u(angle_index(e)) -= turns * turn;
  }
  x.u = std::move(u);
  x.v = VectorXd::Zero(size());
  return r;
}

double Rod::energy(const RodState& x) const {
  const int N = p_.elements;
  const double h = this->h();
  const detail::RodSections& sec = *sections_;
  double E = 0.5 * x.v.dot(mass_.cwiseProduct(x.v));
  for (int e = 0; e < N; ++e) {
    const double t = x.u(angle_index(e)), c = std::cos(t), s = std::sin(t);
    const Eigen::Vector2d d = (node(x, e + 1) - node(x, e)) / h;
    const double nu1 = c * d.x() + s * d.y() - 1.0, nu2 = -s * d.x() + c * d.y();
    E += 0.5 * h * (sec.EA(e) * nu1 * nu1 + sec.GA(e) * nu2 * nu2);
  }
  for (int i = 1; i < N; ++i) {
    const double k = (x.u(angle_index(i)) - x.u(angle_index(i - 1))) / h;
    E += 0.5 * h * sec.EI(i) * k * k;
  }
  if (p_.base == RodBase::clamped) {
    const double k = (x.u(angle_index(0)) - p_.base_angle) / (0.5 * h);
    E += 0.25 * h * sec.EI(0) * k * k;
  }
  return E - sec.dead.dot(x.u);  // the dead loads' potential (zero at the angles)
}

double Rod::base_angle(const RodState& x) const {
  return p_.base == RodBase::clamped ? p_.base_angle : x.u(angle_index(0));
}

double Rod::tip_angle(const RodState& x, const RodInput& input) const {
  const double moment = input.tip_couple + p_.cable_offset * (input.cable_a - input.cable_b);
  return x.u(angle_index(p_.elements - 1)) + 0.5 * h() * moment / sections_->EI(p_.elements);
}

double Rod::joint_angle(const RodState& x, int k, const RodInput& input) const {
  const int n = joint_node(k);
  const double below = x.u(angle_index(n - 1)), above = x.u(angle_index(n));
  double jump = 0.0;
  if (!input.joints.empty()) {
    const JointDrive& d = input.joints.at(static_cast<std::size_t>(k));
    jump = d.couple + p_.cable_offset * (d.cable_a - d.cable_b);
  }
  return below + 0.5 * (above - below) + 0.25 * h() * jump / sections_->EI(n);
}

std::pair<double, double> Rod::segment_angles(const RodState& x, int k, const RodInput& input) const {
  if (k < 0 || k >= segments())
    throw std::invalid_argument("Rod::segment_angles: no segment " + std::to_string(k));
  return {k == 0 ? base_angle(x) : joint_angle(x, k - 1, input),
          k == segments() - 1 ? tip_angle(x, input) : joint_angle(x, k, input)};
}

namespace {
// The signed area of (a, b, c), twice.
double orientation(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}
// Whether the closed segments pq and rs meet (proper crossings and touching alike).
bool segments_meet(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r,
                   const Eigen::Vector2d& s) {
  const double d1 = orientation(r, s, p), d2 = orientation(r, s, q), d3 = orientation(p, q, r),
               d4 = orientation(p, q, s);
  return ((d1 > 0) != (d2 > 0) || d1 == 0 || d2 == 0) && ((d3 > 0) != (d4 > 0) || d3 == 0 || d4 == 0) &&
         std::max(std::min(p.x(), q.x()), std::min(r.x(), s.x())) <=
             std::min(std::max(p.x(), q.x()), std::max(r.x(), s.x())) &&
         std::max(std::min(p.y(), q.y()), std::min(r.y(), s.y())) <=
             std::min(std::max(p.y(), q.y()), std::max(r.y(), s.y()));
}
}  // namespace

bool Rod::self_intersects(const RodState& x) const {
  const int N = p_.elements;
  for (int e = 0; e < N; ++e)
    for (int f = e + 2; f < N; ++f)
      if (segments_meet(node(x, e), node(x, e + 1), node(x, f), node(x, f + 1))) return true;
  return false;
}

}  // namespace hyperarm
