// The planar Cosserat rod (rod.hpp, MATH.md §13): staggered nodes and element angles, the strains
// per element, the curvature at the nodes between them, and the discrete-gradient midpoint step
// solved by Newton with a banded Jacobian (differences of the residual, columns coloured by the
// stencil's width).
#include "hyperarm/rod.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <string>

#include "banded.hpp"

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

Rod::Rod(const RodParameters& p) : p_(p) {
  p_.validate("rod");
  mass_ = VectorXd::Zero(size());
  const double h = this->h();
  for (int i = 0; i <= p_.elements; ++i) {
    const double share = (i == 0 || i == p_.elements) ? 0.5 * h : h;
    mass_(x_index(i)) = mass_(x_index(i) + 1) = p_.rho_A * share;
  }
  for (int e = 0; e < p_.elements; ++e) mass_(angle_index(e)) = p_.I_rho * h;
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

// The discrete gradient of the potential between u0 and u1 (the gradient when they are equal),
// minus the loads' forces; for T = std::complex<double> as well (the Jacobian by complex steps).
// The trigonometric values come from the half angles (one sincos an element and a call, with
// `half0` the start's, cos and sin of theta0 / 2, when u0 is fixed): with (ca, sa), (cb, sb) those
// of theta0 / 2 and theta1 / 2, cos theta1 = cb^2 - sb^2, cos theta_m = ca cb - sa sb, and so on.
template <class T>
void potential_gradient(const RodParameters& p, const VectorXd& mass, const Vec<T>& u0, const Vec<T>& u1,
                        const RodInput& in, const Eigen::ArrayXXd* half0, Vec<T>& g) {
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
    const T f1 = h * (p.EA * nu1 + (in.cable_a + in.cable_b)), f2 = h * p.GA * nu2;  // the cables compress
    const T fx = (f1 * cb - f2 * sb) / h, fy = (f1 * sb + f2 * cb) / h;
    g(j) += fx, g(j + 1) += fy;
    g(i) -= fx, g(i + 1) -= fy;
    g(a) += S * (f1 * (-dxb * sm + dyb * cm) + f2 * (-dxb * cm - dyb * sm));
  }
  const auto mid = [&](Eigen::Index k) { return T(0.5) * (u0(k) + u1(k)); };
  for (int i = 1; i < N; ++i) {  // bending at the nodes between elements (Voronoi length h)
    const T M = p.EI * (mid(Rod::angle_index(i)) - mid(Rod::angle_index(i - 1))) / h;
    g(Rod::angle_index(i)) += M;
    g(Rod::angle_index(i - 1)) -= M;
  }
  if (p.base == RodBase::clamped)
    g(Rod::angle_index(0)) += p.EI * (mid(Rod::angle_index(0)) - p.base_angle) / (0.5 * h);
  const double gx = p.gravity * std::cos(p.gravity_angle), gy = p.gravity * std::sin(p.gravity_angle);
  for (int i = 0; i <= N; ++i) {
    g(Rod::x_index(i)) -= mass(Rod::x_index(i)) * gx;
    g(Rod::x_index(i) + 1) -= mass(Rod::x_index(i)) * gy;
  }
  g(Rod::x_index(N)) -= p.tip_force_x;
  g(Rod::x_index(N) + 1) -= p.tip_force_y;
  // The couple, and the cables' r_c (a - b) at their anchor on the last element; their reaction
  // is on the eyelets at the base, fixed in the world (at base_angle), not on the rod.
  const double cables = p.cable_offset * (in.cable_a - in.cable_b);
  g(Rod::angle_index(N - 1)) -= in.tip_couple + cables;
  if (in.load.size() > 0) g -= in.load.cast<T>();
}

// The step's residual (rod.hpp's step_residual), dt = 0 for the statics.
template <class T>
Vec<T> residual(const RodParameters& p, const VectorXd& mass, const Vec<T>& u0, const VectorXd& v0,
                const Vec<T>& u1, double dt, const RodInput& in, const Eigen::ArrayXXd* half0 = nullptr) {
  Vec<T> R;
  potential_gradient<T>(p, mass, u0, u1, in, half0, R);
  if (dt > 0.0) {
    const Vec<T> vmid = (u1 - u0) / dt, v1 = 2.0 * vmid - v0.cast<T>();
    R += (mass.cast<T>().array() * (v1 - v0.cast<T>()).array() / dt).matrix();
    const double h = p.l / p.elements;
    for (int i = 0; i <= p.elements; ++i) {
      const double share = (i == 0 || i == p.elements) ? 0.5 * h : h;
      R.template segment<2>(Rod::x_index(i)) += p.c_t * share * vmid.template segment<2>(Rod::x_index(i));
    }
    for (int e = 0; e < p.elements; ++e) R(Rod::angle_index(e)) += p.b1 * h * vmid(Rod::angle_index(e));
  }
  for (Eigen::Index k = 0; k < 2; ++k) R(k) = u1(k) - u0(k);  // the base node stays where it is
  return R;
}

// The size of the step's forces, the residual's scale in its report.
double force_scale(const RodParameters& p, const RodInput& in) {
  const double h = p.l / p.elements;
  const double couple = std::abs(in.tip_couple) + p.cable_offset * (in.cable_a + in.cable_b);
  const double load = in.load.size() > 0 ? in.load.cwiseAbs().maxCoeff() / h : 0.0;
  return std::max({p.EA, p.GA, p.EI / h, couple / h, in.cable_a + in.cable_b,
                   std::hypot(p.tip_force_x, p.tip_force_y), p.rho_A * p.l * p.gravity, load});
}

void check_input(const RodInput& in, Eigen::Index size) {
  if (in.load.size() != 0 && (in.load.size() != size || !in.load.allFinite()))
    throw std::invalid_argument("the rod's load must hold " + std::to_string(size) +
                                " finite generalised forces (one per entry of u), got " +
                                std::to_string(in.load.size()) + (in.load.allFinite() ? "" : " not all finite"));
  if (!std::isfinite(in.tip_couple)) throw std::invalid_argument("the rod's tip couple is not finite");
  if (!(in.cable_a >= 0.0) || !(in.cable_b >= 0.0) || !std::isfinite(in.cable_a + in.cable_b))
    throw std::invalid_argument("a cable's tension must be >= 0 and finite (cables only pull), got " +
                                format_number(in.cable_a) + " and " + format_number(in.cable_b));
}

}  // namespace

VectorXd Rod::step_residual(const VectorXd& u0, const VectorXd& v0, const VectorXd& u1, double dt,
                            const RodInput& input) const {
  return residual<double>(p_, mass_, u0, v0, u1, dt, input);
}

void RodParameters::validate(const std::string& prefix) const {
  check_fields(*this, fields(), prefix);
  if (!(cable_max_tension >= cable_pretension))
    throw FieldError(field_name(prefix, "cable_max_tension"),
                     "must be >= " + field_name(prefix, "cable_pretension") + " = " +
                         format_number(cable_pretension) + ", got " + format_number(cable_max_tension));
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

Eigen::Vector2d Rod::cable_lengths(const RodState& x) const {
  const int N = p_.elements;
  const double h = this->h();
  double stretched = 0.0;
  for (int e = 0; e < N; ++e) {
    const double t = x.u(angle_index(e));
    const Eigen::Vector2d d = (node(x, e + 1) - node(x, e)) / h;
    stretched += h * (std::cos(t) * d.x() + std::sin(t) * d.y());
  }
  const double turn = p_.cable_offset * (x.u(angle_index(N - 1)) - p_.base_angle);
  return {stretched - turn, stretched + turn};
}

Rod::Jacobian::Jacobian() = default;
Rod::Jacobian::~Jacobian() = default;

double Rod::scaled_residual(const VectorXd& R) const {
  const double h = this->h(), position = h / std::max(p_.EA, p_.GA), angle = h / p_.EI;
  double worst = 0.0;
  for (Eigen::Index k = 0; k < R.size(); ++k)
    worst = std::max(worst, std::abs(R(k)) * (k % 3 == 2 ? angle : position));
  return worst;
}

RodStepResult Rod::newton(const Residual& residual, const ComplexResidual& complex_residual, VectorXd& u,
                          double scale, const RodNewtonOptions& o, Jacobian& J) const {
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
    u -= du;
    R = residual(u);
    if (!J.keep) J.valid = false;
    // Converged when the correction is below the tolerance: after a fresh Jacobian the error left
    // is of the order of its square. A stale Jacobian (built at an earlier iterate, where the
    // strains differed) can be wrong in the soft directions, bending beside stiff shear and
    // extension, and its correction small while the angles are not converged; its step counts only
    // with the residual small too, each row over its own stiffness (EI / h for an angle, the
    // stiffer of EA, GA over h for a position): an estimate of the error left.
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
  check_input(input, size());
  const double scale = force_scale(p_, input);
  VectorXd u1 = x.u + dt * x.v;  // the first guess: the state moved by its velocity
  const Eigen::ArrayXXd half0 = half_angles(x.u, p_.elements);
  const auto real = [&](const VectorXd& u) {
    return residual<double>(p_, mass_, x.u, x.v, u, dt, input, &half0);
  };
  const auto complex = [&](const Eigen::VectorXcd& u) {
    const Eigen::VectorXcd u0 = x.u.cast<std::complex<double>>();
    return residual<std::complex<double>>(p_, mass_, u0, x.v, u, dt, input, &half0);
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
  check_input(input, size());
  RodStepResult r;
  VectorXd u = x.u;
  for (int k = 1; k <= load_steps; ++k) {
    const double lambda = static_cast<double>(k) / load_steps;
    RodParameters scaled = p_;
    scaled.gravity *= lambda;
    scaled.tip_force_x *= lambda;
    scaled.tip_force_y *= lambda;
    const Rod at(scaled);
    RodInput tau(lambda * input.tip_couple, lambda * input.cable_a, lambda * input.cable_b);
    if (input.load.size() > 0) tau.load = lambda * input.load;
    const VectorXd base = x.u;
    const auto real = [&](const VectorXd& w) {
      VectorXd R = at.step_residual(w, w, w, 0.0, tau);
      R.head(2) = w.head(2) - base.head(2);
      return R;
    };
    const auto complex = [&](const Eigen::VectorXcd& w) {
      Eigen::VectorXcd R = residual<std::complex<double>>(scaled, at.mass_, w, x.v, w, 0.0, tau);
      R.head(2) = w.head(2) - base.head(2).cast<std::complex<double>>();
      return R;
    };
    const double scale = force_scale(scaled, tau);
    Jacobian J;
    J.keep = false;  // far from the solution (a load step): Newton's method proper
    r = newton(real, complex, u, scale, o, J);
    if (!r.ok()) {
      r.message = "the rod's statics did not converge at " + std::to_string(k) + " of " +
                  std::to_string(load_steps) + " load steps: residual " + format_number(r.residual) +
                  " (raise the load steps)";
      return r;
    }
  }
  x.u = std::move(u);
  x.v = VectorXd::Zero(size());
  return r;
}

double Rod::energy(const RodState& x) const {
  const int N = p_.elements;
  const double h = this->h();
  double E = 0.5 * x.v.dot(mass_.cwiseProduct(x.v));
  for (int e = 0; e < N; ++e) {
    const double t = x.u(angle_index(e)), c = std::cos(t), s = std::sin(t);
    const Eigen::Vector2d d = (node(x, e + 1) - node(x, e)) / h;
    const double nu1 = c * d.x() + s * d.y() - 1.0, nu2 = -s * d.x() + c * d.y();
    E += 0.5 * h * (p_.EA * nu1 * nu1 + p_.GA * nu2 * nu2);
  }
  for (int i = 1; i < N; ++i) {
    const double k = (x.u(angle_index(i)) - x.u(angle_index(i - 1))) / h;
    E += 0.5 * h * p_.EI * k * k;
  }
  if (p_.base == RodBase::clamped) {
    const double k = (x.u(angle_index(0)) - p_.base_angle) / (0.5 * h);
    E += 0.25 * h * p_.EI * k * k;
  }
  const Eigen::Vector2d gvec(p_.gravity * std::cos(p_.gravity_angle),
                             p_.gravity * std::sin(p_.gravity_angle));
  for (int i = 0; i <= N; ++i) E -= mass_(x_index(i)) * gvec.dot(node(x, i));
  E -= Eigen::Vector2d(p_.tip_force_x, p_.tip_force_y).dot(node(x, N));
  return E;
}

double Rod::base_angle(const RodState& x) const {
  return p_.base == RodBase::clamped ? p_.base_angle : x.u(angle_index(0));
}

double Rod::tip_angle(const RodState& x, const RodInput& input) const {
  const double moment = input.tip_couple + p_.cable_offset * (input.cable_a - input.cable_b);
  return x.u(angle_index(p_.elements - 1)) + 0.5 * h() * moment / p_.EI;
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
