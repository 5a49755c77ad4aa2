// A tapered segment's profiles and its change of variables (MATH.md §12).
#include "hyperarm/taper.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace hyperarm {

const FieldTable<Taper>& Taper::fields() {
  using S = Taper;
  static const FieldTable<S> table = {
      field("law", &S::law, Range::finite(), "", "how the profiles are given: uniform, cone or polynomial"),
      field("radius_ratio", &S::radius_ratio, radius_ratio_rule, "",
            "cone: tip radius / base radius (EI, I_rho ~ r^4, c1 ~ r^2, each of mean 1)"),
      field("stiffness", &S::stiffness, Range::finite(), "",
            "polynomial: EI / EI_ref in powers of s/l, constant first (empty = 1)"),
      field("inertia", &S::inertia, Range::finite(), "",
            "polynomial: I_rho / I_ref in powers of s/l, constant first (empty = 1)"),
      field("foundation", &S::foundation, Range::finite(), "",
            "polynomial: c1 / c1_ref in powers of s/l, constant first (empty = 1)"),
  };
  return table;
}

void Taper::validate(const std::string& prefix) const { check_fields(*this, fields(), prefix); }

namespace {
double horner(const std::vector<double>& c, double x) {
  if (c.empty()) return 1.0;
  double v = 0.0;
  for (auto it = c.rbegin(); it != c.rend(); ++it) v = v * x + *it;
  return v;
}
bool is_one(const std::vector<double>& c) {
  if (c.empty()) return true;
  if (c[0] != 1.0) return false;
  return std::all_of(c.begin() + 1, c.end(), [](double v) { return v == 0.0; });
}
// The mean of r^k over [0, 1] for r = 1 - (1 - rho) x.
double cone_mean(double rho, int k) {
  if (std::abs(1.0 - rho) < 1e-12) return 1.0;
  return (1.0 - std::pow(rho, k + 1)) / ((k + 1) * (1.0 - rho));
}
double cone(double rho, int k, double s, double l) {
  return std::pow(1.0 - (1.0 - rho) * s / l, k) / cone_mean(rho, k);
}
}  // namespace

bool Taper::is_uniform() const {
  if (stiffness_fn || inertia_fn || foundation_fn) return false;
  switch (law) {
    case TaperLaw::uniform: return true;
    case TaperLaw::cone: return radius_ratio == 1.0;
    case TaperLaw::polynomial: return is_one(stiffness) && is_one(inertia) && is_one(foundation);
  }
  return true;
}

double Taper::e(double s, double l) const {
  if (stiffness_fn) return stiffness_fn(s);
  if (law == TaperLaw::cone) return cone(radius_ratio, 4, s, l);
  if (law == TaperLaw::polynomial) return horner(stiffness, s / l);
  return 1.0;
}
double Taper::i(double s, double l) const {
  if (inertia_fn) return inertia_fn(s);
  if (law == TaperLaw::cone) return cone(radius_ratio, 4, s, l);
  if (law == TaperLaw::polynomial) return horner(inertia, s / l);
  return 1.0;
}
double Taper::r(double s, double l) const {
  if (foundation_fn) return foundation_fn(s);
  if (law == TaperLaw::cone) return cone(radius_ratio, 2, s, l);
  if (law == TaperLaw::polynomial) return horner(foundation, s / l);
  return 1.0;
}

namespace {

using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

std::vector<double> from_vector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }
Eigen::VectorXd to_vector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

// A profile's values at the nodes, each positive and finite, or a FieldError naming it and the point.
Eigen::VectorXd sample(const Taper& t, char which, const std::vector<double>& s, double l) {
  static const char* names[] = {"stiffness", "inertia", "foundation"};
  const int k = which == 'e' ? 0 : which == 'i' ? 1 : 2;
  Eigen::VectorXd v(static_cast<Eigen::Index>(s.size()));
  for (std::size_t j = 0; j < s.size(); ++j) {
    const double x = which == 'e' ? t.e(s[j], l) : which == 'i' ? t.i(s[j], l) : t.r(s[j], l);
    const bool bad = which == 'r' ? !std::isfinite(x) : !(x > 0.0 && std::isfinite(x));
    if (bad)
      throw FieldError(std::string("taper.") + names[k],
                       std::string(which == 'r' ? "must be finite" : "must be > 0 and finite") +
                           " on [0, l]; at s = " + format_number(s[j]) + " it is " + format_number(x));
    v(static_cast<Eigen::Index>(j)) = x;
  }
  return v;
}

BarycentricInterpolant interpolant(const std::vector<double>& nodes, const Eigen::VectorXd& v,
                                   const std::vector<double>& w) {
  return BarycentricInterpolant(nodes, std::vector<double>(v.data(), v.data() + v.size()), w);
}

// The steady shape by collocation: a D diag(e) D phi + c r phi = 0 inside, phi(0) = 1, phi'(0) = 0.
Eigen::VectorXd steady_shape_values(const Mat& D, const Eigen::VectorXd& e, const Eigen::VectorXd& r,
                                    double a, double c) {
  const Eigen::Index n = e.size() - 1;
  Mat A = a * D * e.asDiagonal() * D;
  A.diagonal() += c * r;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + 1);
  A.row(0).setZero();
  A(0, 0) = 1.0;
  rhs(0) = 1.0;
  A.row(n) = D.row(0);
  return Eigen::PartialPivLU<Mat>(A).solve(rhs);
}

LiouvilleMap map_at_degree(const PlantCoefficients& p, const Taper& t, int n) {
  LiouvilleMap m;
  m.l = p.l;
  m.degree = n;
  const std::vector<double> s = chebyshev_lobatto_nodes(n, 0.0, p.l), w = chebyshev_lobatto_weights(n);
  const Eigen::VectorXd e = sample(t, 'e', s, p.l), i = sample(t, 'i', s, p.l), r = sample(t, 'r', s, p.l);
  const std::vector<double> d = differentiation_matrix(s, w);
  const Mat D = Eigen::Map<const Mat>(d.data(), n + 1, n + 1);
  const Eigen::VectorXd rate = (i.array() / (p.a * e.array())).sqrt().matrix();
  const Eigen::VectorXd gauge = (e.array() * i.array()).pow(0.25).matrix();
  const Eigen::VectorXd g = (D * gauge).cwiseQuotient(rate);                  // m_sigma
  const Eigen::VectorXd Q = (D * g).cwiseQuotient(rate.cwiseProduct(gauge));  // m_sigma_sigma / m
  const Eigen::VectorXd reaction = (p.c * r.cwiseQuotient(i) - Q);
  const Eigen::VectorXd sigma = to_vector(chebyshev_cumulative_integral(from_vector(rate), 0.5 * p.l));
  m.L = sigma(n);
  m.alpha0 = g(0) / gauge(0);
  m.alphaL = g(n) / gauge(n);
  m.sigma_ = interpolant(s, sigma, w);
  m.rate_ = interpolant(s, rate, w);
  m.gauge_ = interpolant(s, gauge, w);
  m.reaction_s_ = interpolant(s, reaction, w);
  m.phi_ = interpolant(s, steady_shape_values(D, e, r, p.a, p.c), w);
  const std::vector<double> coef = chebyshev_coefficients(from_vector(reaction));
  const double scale = reaction.lpNorm<Eigen::Infinity>() + std::pow(std::numbers::pi / m.L, 2);
  m.roughness = (std::abs(coef[n]) + std::abs(coef[n - 1])) / scale;
  // The reaction tabulated in sigma as well, with its antiderivative (the kernels' diagonal data).
  const std::vector<double> sg = chebyshev_lobatto_nodes(n, 0.0, m.L);
  Eigen::VectorXd rs(n + 1);
  for (int k = 0; k <= n; ++k) rs(k) = m.reaction_s_(m.s_of(sg[k]));
  m.reaction_ = interpolant(sg, rs, w);
  m.reaction_integral_ =
      interpolant(sg, to_vector(chebyshev_cumulative_integral(from_vector(rs), 0.5 * m.L)), w);
  m.transformed =
      PlantCoefficients{.a = 1.0, .b = p.b, .c = 0.0, .d = std::sqrt(p.a) * p.d / gauge(n), .l = m.L};
  return m;
}

}  // namespace

double LiouvilleMap::sigma(double s) const { return sigma_(s); }
double LiouvilleMap::sigma_rate(double s) const { return rate_(s); }
double LiouvilleMap::gauge(double s) const { return gauge_(s); }
double LiouvilleMap::steady_shape(double s) const { return phi_(s); }
double LiouvilleMap::steady_shape_derivative(double s) const { return phi_.derivative(s); }

double LiouvilleMap::s_of(double target) const {
  double s = std::clamp(l * target / L, 0.0, l);
  for (int it = 0; it < 50; ++it) {
    const double step = (sigma_(s) - target) / rate_(s);
    const double next = std::clamp(s - step, 0.0, l);
    if (std::abs(next - s) <= 1e-15 * l) return next;
    s = next;
  }
  return s;
}

double LiouvilleMap::reaction(double sig) const { return reaction_(sig); }
double LiouvilleMap::reaction_integral(double sig) const { return reaction_integral_(sig); }

LiouvilleMap liouville_map(const PlantCoefficients& plant, const Taper& taper, int degree, double tolerance) {
  plant.validate("plant");
  taper.validate("taper");
  if (degree != 0) Range::count(4, 256).check("degree", degree);
  LiouvilleMap m;
  for (int n = degree != 0 ? degree : 16; n <= 256; n *= 2) {
    m = map_at_degree(plant, taper, n);
    if (m.roughness <= tolerance || degree != 0) break;
  }
  if (!(m.roughness <= tolerance) || !std::isfinite(m.L)) {
    m.status = Status::inaccurate;
    m.message =
        "taper: the profiles are too rough for the design: the transformed reaction's Chebyshev tail is " +
        format_number(m.roughness) + " of its size at degree " + std::to_string(m.degree) + " (allowed " +
        format_number(tolerance) +
        "); its second derivative (m_sigma_sigma / m, m = (EI I_rho)^(1/4)) must be smooth";
    return m;
  }
  m.status = Status::success;
  return m;
}

ReachableReference reachable_reference(const PlantCoefficients& p, const LiouvilleMap& map,
                                       const Taper& taper, double tip_angle) {
  require_finite("reference.tip_angle", tip_angle);
  ReachableReference r;
  const double phil = map.steady_shape(p.l);
  if (std::abs(phil) <= 1e-12) {
    r.status = Status::no_solution;
    r.message =
        "no steady state through the tip angle: the tapered segment's steady shape phi vanishes at s = l";
    return r;
  }
  r.status = Status::success;
  r.amplitude = tip_angle / phil;
  r.tip_angle = tip_angle;
  r.torque = r.amplitude * taper.e(p.l, p.l) * map.steady_shape_derivative(p.l) / p.d;
  return r;
}

}  // namespace hyperarm
