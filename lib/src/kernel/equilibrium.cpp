// The nonlinear equilibrium of a set point (equilibrium.hpp, MATH.md §14): shooting on the base
// angle, the initial-value problem by fourth-order Runge–Kutta with a Richardson estimate, the
// branches and the principal branch's folds from a scan of the base angle.
#include "hyperarm/equilibrium.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hyperarm/quadrature.hpp"

namespace hyperarm {

void EquilibriumOptions::validate(const std::string& prefix) const { check_fields(*this, fields(), prefix); }

double SegmentWeight::beyond(double s, double l, const Taper& taper) const {
  if (per_inertia == 0.0 || s >= l) return 0.0;
  if (taper.is_uniform()) return per_inertia * (l - s);
  static const QuadratureRule rule = gauss_legendre(32, 0.0, 1.0);
  double sum = 0.0;
  for (std::size_t k = 0; k < rule.nodes.size(); ++k)
    sum += rule.weights[k] * taper.i(s + (l - s) * rule.nodes[k], l);
  return per_inertia * (l - s) * sum;
}

namespace {

struct Shot {
  double tip = 0.0;  // q(l)
  double w = 0.0;    // e(l) q'(l)
};

// q' = w / e, w' = -(c r sin q + G(s) sin(phi - q)) / a from q(0) = q0, w(0) = 0.
class Pendulum {
 public:
  Pendulum(const PlantCoefficients& p, const Taper& t, const SegmentWeight& g)
      : p_(p), t_(t), g_(g), uniform_(t.is_uniform()), k_(p.c / p.a) {}

  // The shot over n steps; with `out`, (s, q, q') at every `every`-th step.
  Shot shoot(double q0, int n, NonlinearEquilibrium* out = nullptr, int every = 1) const {
    return g_.active() ? shoot_with<true>(q0, n, out, every) : shoot_with<false>(q0, n, out, every);
  }
  // The tip's Richardson estimate at n steps (the n and 2n shots differ by 15 times the error of
  // the finer at fourth order).
  double estimate(double q0, int n) const { return std::abs(shoot(q0, n).tip - shoot(q0, 2 * n).tip) / 15.0; }

 private:
  template <bool Weighted>
  Shot shoot_with(double q0, int n, NonlinearEquilibrium* out, int every) const {
    const double l = p_.l, h = l / n, k = k_, a = p_.a, phi = g_.angle;
    double q = q0, w = 0.0;
    const auto f = [&](double s, double qq, double ww, double& dq, double& dw) {
      dq = ww / e(s);
      dw = -k * r(s) * std::sin(qq);
      if constexpr (Weighted) dw -= g_.beyond(s, l, t_) / a * std::sin(phi - qq);
    };
    if (out) out->s = {0.0}, out->q = {q}, out->q_s = {0.0};
    for (int i = 0; i < n; ++i) {
      const double s = i * h;
      double k1q, k1w, k2q, k2w, k3q, k3w, k4q, k4w;
      f(s, q, w, k1q, k1w);
      f(s + 0.5 * h, q + 0.5 * h * k1q, w + 0.5 * h * k1w, k2q, k2w);
      f(s + 0.5 * h, q + 0.5 * h * k2q, w + 0.5 * h * k2w, k3q, k3w);
      f(s + h, q + h * k3q, w + h * k3w, k4q, k4w);
      q += h / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
      w += h / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w);
      if (out && (i + 1) % every == 0) {
        out->s.push_back((i + 1) * h);
        out->q.push_back(q);
        out->q_s.push_back(w / e((i + 1) * h));
      }
    }
    return {q, w};
  }
  double e(double s) const { return uniform_ ? 1.0 : t_.e(s, p_.l); }
  double r(double s) const { return uniform_ ? 1.0 : t_.r(s, p_.l); }
  const PlantCoefficients& p_;
  const Taper& t_;
  const SegmentWeight& g_;
  bool uniform_;
  double k_;
};

// The root of g in [lo, hi] (g(lo) g(hi) <= 0) by the Illinois variant of regula falsi.
template <class G>
double root(const G& g, double lo, double hi, double glo, double ghi) {
  int side = 0;
  for (int it = 0; it < 200 && hi - lo > 4e-16 * std::max(1.0, std::abs(lo)); ++it) {
    if (glo == 0.0) return lo;
    if (ghi == 0.0) return hi;
    const double x = std::clamp((lo * ghi - hi * glo) / (ghi - glo), lo, hi), gx = g(x);
    if ((gx > 0.0) == (ghi > 0.0)) {
      hi = x, ghi = gx;
      if (side == -1) glo *= 0.5;
      side = -1;
    } else {
      lo = x, glo = gx;
      if (side == 1) ghi *= 0.5;
      side = 1;
    }
    if (gx == 0.0) return x;
  }
  return std::abs(glo) < std::abs(ghi) ? lo : hi;
}

// The extreme of the tip over [lo, hi] (a fold inside), by golden sections; `sign` +1 for a maximum:
// (its base angle, the tip there).
template <class T>
std::pair<double, double> extreme(const T& tip, double lo, double hi, double sign) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double a = hi - g * (hi - lo), b = lo + g * (hi - lo), fa = sign * tip(a), fb = sign * tip(b);
  for (int it = 0; it < 40; ++it) {  // the cell shrunk to 1e-8 of itself: the extreme, flat there, to rounding
    if (fa > fb) {
      hi = b, b = a, fb = fa, a = hi - g * (hi - lo), fa = sign * tip(a);
    } else {
      lo = a, a = b, fa = fb, b = lo + g * (hi - lo), fb = sign * tip(b);
    }
  }
  return fa > fb ? std::pair{a, sign * fa} : std::pair{b, sign * fb};
}

// Steps: doubled until the tip's estimate at the range's ends and middle is below the tolerance.
int steps_for(const Pendulum& pendulum, double B, double tolerance) {
  int n = 16;
  const auto worst = [&](int m) {
    return std::max({pendulum.estimate(B, m), pendulum.estimate(0.5 * B, m), pendulum.estimate(-B, m)});
  };
  while (worst(n) > tolerance && n < (1 << 16)) n *= 2;
  return n;
}

// The steps were chosen at three base angles; where the branch used needs more, they are doubled
// and its base angle polished by Newton's rule on the tip (its slope there is not 0: no fold).
void polish(const Pendulum& pendulum, const PlantCoefficients& plant, double tolerance, double slope,
            NonlinearEquilibrium& out) {
  while (!(out.error <= tolerance) && out.steps < (1 << 16) && slope != 0.0) {
    const int n = out.steps *= 2;
    for (int k = 0; k < 3; ++k) out.base_angle -= (pendulum.shoot(out.base_angle, n).tip - out.tip_angle) / slope;
    out.torque = pendulum.shoot(out.base_angle, n).w / plant.d;
    out.error = pendulum.estimate(out.base_angle, n);
  }
}

// Newton's rule on g (the tip's miss) from `from`, its slope by central differences: the base angle
// where |g| <= tolerance, or NaN when it does not get there.
template <class G>
double newton_root(const G& g, double from, double tolerance) {
  double x = from;
  for (int it = 0; it < 50 && std::isfinite(x); ++it) {
    const double gx = g(x);
    if (std::abs(gx) <= tolerance) return x;
    const double d = 1e-6, slope = (g(x + d) - g(x - d)) / (2.0 * d);
    if (!(std::abs(slope) > 0.0)) break;
    x -= gx / slope;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

void validate_weight(const SegmentWeight& w) {
  if (!(w.per_inertia >= 0.0) || !std::isfinite(w.per_inertia))
    throw FieldError("rod.gravity",
                     "must give a finite weight >= 0, got rho_A g / I_rho = " + format_number(w.per_inertia));
  require_finite("rod.gravity_angle", w.angle);
}

// The outcome: inaccurate above the tolerance, else success (saying when beyond the principal branch).
void conclude(NonlinearEquilibrium& out, double tolerance, const std::optional<double>& near) {
  if (!(out.error <= tolerance)) {
    out.status = Status::inaccurate;
    out.message = "the equilibrium's tip error estimate " + format_number(out.error) +
                  " is above equilibrium.tolerance = " + format_number(tolerance) + " at " +
                  std::to_string(out.steps) + " steps";
    return;
  }
  out.status = Status::success;
  if (!out.principal)
    out.message = "reference.tip_angle = " + format_number(out.tip_angle) +
                  " is beyond the principal branch's folds [" + format_number(out.reachable_low) + ", " +
                  format_number(out.reachable_high) + "]: " +
                  (near ? "the branch nearest the base angle " + format_number(*near) + " is used"
                        : std::string("the least-torque branch is used"));
}

// The branch through the base angle x: its holding torque and the tip's slope there (n steps).
EquilibriumBranch branch_at(const Pendulum& pendulum, const PlantCoefficients& plant, int n, double x,
                            bool principal) {
  EquilibriumBranch b;
  b.base_angle = x;
  b.torque = pendulum.shoot(x, n).w / plant.d;
  const double d = 1e-6;
  b.tip_slope = (pendulum.shoot(x + d, n).tip - pendulum.shoot(x - d, n).tip) / (2.0 * d);
  b.principal = principal;
  return b;
}

// The branch used: the one nearest `near` when given, else the principal one, else the least-torque one.
EquilibriumBranch chosen_branch(const std::vector<EquilibriumBranch>& branches,
                                const std::optional<double>& near) {
  if (near)
    return *std::min_element(branches.begin(), branches.end(), [&near](const auto& a, const auto& b) {
      return std::abs(a.base_angle - *near) < std::abs(b.base_angle - *near);
    });
  const auto principal =
      std::find_if(branches.begin(), branches.end(), [](const EquilibriumBranch& b) { return b.principal; });
  if (principal != branches.end()) return *principal;
  return *std::min_element(branches.begin(), branches.end(), [](const auto& a, const auto& b) {
    return std::abs(a.torque) < std::abs(b.torque);
  });
}

}  // namespace

double NonlinearEquilibrium::shape(double at) const {
  if (s.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  const auto hi = std::upper_bound(s.begin(), s.end(), at);
  const std::size_t j = std::clamp<std::size_t>(static_cast<std::size_t>(hi - s.begin()), 1, s.size() - 1);
  const double h = s[j] - s[j - 1], t = (at - s[j - 1]) / h, t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * q[j - 1] + (t3 - 2 * t2 + t) * h * q_s[j - 1] + (-2 * t3 + 3 * t2) * q[j] +
         (t3 - t2) * h * q_s[j];
}

NonlinearEquilibrium nonlinear_equilibrium(const PlantCoefficients& plant, double tip_angle,
                                           const Taper& taper, const EquilibriumOptions& o,
                                           const SegmentWeight& weight) {
  plant.validate("plant");
  taper.validate("taper");
  o.validate("equilibrium");
  require_finite("reference.tip_angle", tip_angle);
  validate_weight(weight);
  NonlinearEquilibrium out;
  out.tip_angle = tip_angle;
  const Pendulum pendulum(plant, taper, weight);
  const double B = o.max_base_angle;
  const int n = out.steps = steps_for(pendulum, B, o.tolerance);
  const auto tip = [&](double q0) { return pendulum.shoot(q0, n).tip; };
  // The scan: q0_j = -B + 2 B j / scan (q0 = 0 among them for an even scan), at a quarter of the
  // steps (an error 256 times the tolerance: enough to see where the tip crosses the set point and
  // turns; the roots and the folds are then refined at the full steps).
  const int m = o.scan + (o.scan % 2), coarse = std::max(8, n / 4);
  std::vector<double> base(m + 1), tips(m + 1);
  for (int j = 0; j <= m; ++j)
    base[j] = j == m / 2 ? 0.0 : -B + 2.0 * B * j / m, tips[j] = pendulum.shoot(base[j], coarse).tip;
  // The principal branch: from q0 = 0 while the tip keeps moving the way it does there.
  const double slope0 = tips[m / 2 + 1] - tips[m / 2 - 1];
  int left = m / 2, right = m / 2;
  while (left > 0 && (tips[left] - tips[left - 1]) * slope0 > 0.0) --left;
  while (right < m && (tips[right + 1] - tips[right]) * slope0 > 0.0) ++right;
  const double up = slope0 > 0.0 ? 1.0 : -1.0;  // a fold at the right end is a maximum when the tip rises
  // The folds: (base angle, tip) at the principal stretch's ends.
  const auto fold_left =
      left > 0 ? extreme(tip, base[left - 1], base[std::min(left + 1, m)], -up) : std::pair{base[0], tips[0]};
  const auto fold_right = right < m ? extreme(tip, base[std::max(right - 1, 0)], base[right + 1], up)
                                    : std::pair{base[m], tips[m]};
  out.reachable_low = std::min(fold_left.second, fold_right.second);
  out.reachable_high = std::max(fold_left.second, fold_right.second);
  // A branch is principal when its base angle lies between the folds'.
  const auto principal = [&](double x) { return x >= fold_left.first && x <= fold_right.first; };
  // Every branch: a sign change of tip - target between scanned angles, refined.
  const auto g = [&](double q0) { return tip(q0) - tip_angle; };
  for (int j = 0; j < m; ++j) {
    if (!((tips[j] - tip_angle) * (tips[j + 1] - tip_angle) <= 0.0) || (tips[j + 1] == tip_angle && j + 1 < m))
      continue;
    const double ga = g(base[j]), gb = g(base[j + 1]);
    if (!(ga * gb <= 0.0)) continue;  // a crossing the coarse scan saw and the full steps do not
    const double x = root(g, base[j], base[j + 1], ga, gb);
    out.branches.push_back(branch_at(pendulum, plant, n, x, principal(x)));
  }
  if (o.near_base) {  // the branch at the given base angle, which the scan may not resolve (near a fold)
    const double x = newton_root(g, *o.near_base, 0.1 * o.tolerance);
    const bool known = std::any_of(out.branches.begin(), out.branches.end(), [x](const EquilibriumBranch& b) {
      return std::abs(b.base_angle - x) < 1e-9;
    });
    if (std::isfinite(x) && !known) {
      out.branches.push_back(branch_at(pendulum, plant, n, x, principal(x)));
      std::sort(out.branches.begin(), out.branches.end(),
                [](const auto& a, const auto& c) { return a.base_angle < c.base_angle; });
    }
  }
  if (out.branches.empty()) {
    out.status = Status::no_solution;
    out.message = "reference.tip_angle = " + format_number(tip_angle) + " has no equilibrium with a base angle in [-" +
                  format_number(B) + ", " + format_number(B) + "]; the principal branch reaches [" +
                  format_number(out.reachable_low) + ", " + format_number(out.reachable_high) + "]";
    return out;
  }
  const EquilibriumBranch used = chosen_branch(out.branches, o.near_base);
  out.base_angle = used.base_angle;
  out.torque = used.torque;
  out.principal = used.principal;
  out.error = pendulum.estimate(used.base_angle, n);
  polish(pendulum, plant, o.tolerance, used.tip_slope, out);
  // The shape at `samples` points: the steps raised to a multiple of the intervals.
  const int intervals = o.samples - 1, every = std::max(1, (out.steps + intervals - 1) / intervals);
  pendulum.shoot(out.base_angle, every * intervals, &out, every);
  conclude(out, o.tolerance, o.near_base);
  return out;
}

NonlinearEquilibrium equilibrium_at_base(const PlantCoefficients& plant, double base_angle,
                                         const Taper& taper, EquilibriumOptions options,
                                         const SegmentWeight& weight) {
  plant.validate("plant");
  taper.validate("taper");
  options.validate("equilibrium");
  if (!(std::abs(base_angle) < 10.0))
    throw FieldError("equilibrium.base_angle", "must be in (-10, 10) rad (the branches' search range), got " +
                                                   format_number(base_angle));
  validate_weight(weight);
  // The tip shot at the steps nonlinear_equilibrium takes, so that its Newton's rule starts at a root.
  const Pendulum pendulum(plant, taper, weight);
  options.max_base_angle = std::max(options.max_base_angle, std::abs(base_angle));
  const int n = steps_for(pendulum, options.max_base_angle, options.tolerance);
  options.near_base = base_angle;
  return nonlinear_equilibrium(plant, pendulum.shoot(base_angle, n).tip, taper, options, weight);
}

}  // namespace hyperarm
