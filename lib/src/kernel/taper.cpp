// A tapered segment's profiles and its change of variables (MATH.md §12).
#include "hyperarm/taper.hpp"
#include "core/timer.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <deque>
#include <numbers>

namespace hyperarm {

namespace {

// A table's least-squares fit in x = s / l on [0, 1], and its largest miss of a sample.
struct TableFit {
  ChebyshevSeries series;
  double residual = 0.0;  // max |fit - sample| / max |sample|
  std::size_t worst = 0;  // the sample missed by most
};

int table_degree(const Taper& t) {
  const int n = static_cast<int>(t.positions.size());
  if (t.fit_degree != 0) return t.fit_degree;
  return std::max(1, std::min({n - 1, 48, static_cast<int>(std::floor(2.0 * std::sqrt(n)))}));
}

const char* const kProfiles[] = {"stiffness", "inertia", "foundation"};

// The table's structure (positions from 0 to 1, one sample a position, enough samples for the
// degree): the fit below needs it, so it is checked before any fit.
void check_table(const Taper& t, const std::string& prefix) {
  const std::vector<double>& x = t.positions;
  const std::string pos = field_name(prefix, "positions");
  if (x.size() < 2)
    throw FieldError(pos, "needs at least 2 samples for law = table; it has " + std::to_string(x.size()));
  if (x.front() != 0.0 || x.back() != 1.0)
    throw FieldError(pos, "must run from 0 to 1 (s/l); it runs from " + format_number(x.front()) + " to " +
                              format_number(x.back()));
  for (std::size_t k = 1; k < x.size(); ++k)
    if (!(x[k] > x[k - 1]))
      throw FieldError(pos, "must increase; entry " + std::to_string(k) + " (" + format_number(x[k]) +
                                ") follows " + format_number(x[k - 1]));
  const std::vector<double>* profiles[] = {&t.stiffness, &t.inertia, &t.foundation};
  for (int k = 0; k < 3; ++k)
    if (!profiles[k]->empty() && profiles[k]->size() != x.size())
      throw FieldError(field_name(prefix, kProfiles[k]), "has " + std::to_string(profiles[k]->size()) +
                                                             " samples; " + pos + " has " +
                                                             std::to_string(x.size()));
  if (t.fit_degree > static_cast<int>(x.size()) - 1)
    throw FieldError(field_name(prefix, "fit_degree"), "= " + std::to_string(t.fit_degree) +
                                                           " needs at least " +
                                                           std::to_string(t.fit_degree + 1) + " samples; " +
                                                           pos + " has " + std::to_string(x.size()));
}

// Least squares in the Chebyshev basis T_j(2x - 1) by Householder QR: well conditioned for degrees
// up to about 2 sqrt(n) on equispaced samples.
TableFit fit_samples(const std::vector<double>& x, const std::vector<double>& y, int degree) {
  const auto n = static_cast<Eigen::Index>(x.size());
  Eigen::MatrixXd A(n, degree + 1);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double u = 2.0 * x[static_cast<std::size_t>(k)] - 1.0;
    A(k, 0) = 1.0;
    if (degree >= 1) A(k, 1) = u;
    for (int j = 2; j <= degree; ++j) A(k, j) = 2.0 * u * A(k, j - 1) - A(k, j - 2);
  }
  const Eigen::Map<const Eigen::VectorXd> b(y.data(), n);
  const Eigen::VectorXd c = A.householderQr().solve(b);
  TableFit f;
  f.series = ChebyshevSeries(0.0, 1.0, std::vector<double>(c.data(), c.data() + c.size()));
  const Eigen::VectorXd miss = (A * c - b).cwiseAbs();
  const double largest = std::max(b.cwiseAbs().maxCoeff(), 1e-300);
  Eigen::Index worst = 0;
  f.residual = miss.maxCoeff(&worst) / largest;
  f.worst = static_cast<std::size_t>(worst);
  return f;
}

// The fit of one profile, kept per thread for the last few tables (the profiles are read point by
// point, by the map, the loops and the report): refitted only when the table changes.
const TableFit& table_fit_of(const Taper& t, const std::vector<double>& samples) {
  struct Entry {
    std::vector<double> x, y;
    int degree;
    TableFit fit;
  };
  thread_local std::deque<Entry> cache;
  const int degree = table_degree(t);
  for (const Entry& e : cache)
    if (e.degree == degree && e.y == samples && e.x == t.positions) return e.fit;
  check_table(t, "taper");
  if (cache.size() >= 8) cache.pop_back();
  cache.push_front({t.positions, samples, degree, fit_samples(t.positions, samples, degree)});
  return cache.front().fit;
}

double table_value(const Taper& t, const std::vector<double>& samples, double x) {
  return samples.empty() ? 1.0 : table_fit_of(t, samples).series(x);
}

// A field the law does not read, given other than its default: refused, naming the law and what
// it reads (a cone's stiffness list, a polynomial's positions, a table's radius_ratio).
void refuse_unread(const Taper& t, const std::string& prefix) {
  const Taper d;
  const bool cone = t.law == TaperLaw::cone, poly = t.law == TaperLaw::polynomial, table = t.law == TaperLaw::table;
  const std::pair<const char*, bool> given[] = {
      {"radius_ratio", !cone && t.radius_ratio != d.radius_ratio},
      {"stiffness", !poly && !table && !t.stiffness.empty()},
      {"inertia", !poly && !table && !t.inertia.empty()},
      {"foundation", !poly && !table && !t.foundation.empty()},
      {"positions", !table && !t.positions.empty()},
      {"fit_degree", !table && t.fit_degree != d.fit_degree},
      {"fit_tolerance", !table && t.fit_tolerance != d.fit_tolerance}};
  const char* reads = cone ? "radius_ratio" : poly ? "stiffness, inertia and foundation"
                                                   : table ? "stiffness, inertia, foundation, positions and fit_*"
                                                           : "no other taper key";
  for (const auto& [name, unread] : given)
    if (unread)
      throw FieldError(field_name(prefix, name), "is not read by " + field_name(prefix, "law") + " = " +
                                                     to_string(t.law) + " (it reads " + reads +
                                                     "): remove it, or choose the law that reads it");
}

}  // namespace

void Taper::validate(const std::string& prefix) const {
  check_fields(*this, fields(), prefix);
  refuse_unread(*this, prefix);
  if (law != TaperLaw::table) return;
  check_table(*this, prefix);
  const std::vector<double>* profiles[] = {&stiffness, &inertia, &foundation};
  for (int k = 0; k < 3; ++k) {
    const std::vector<double>& y = *profiles[k];
    if (y.empty()) continue;
    const std::string name = field_name(prefix, kProfiles[k]);
    for (std::size_t j = 0; j < y.size(); ++j)
      if (k < 2 && !(y[j] > 0.0))
        throw FieldError(name, "must be > 0; the sample at s/l = " + format_number(positions[j]) + " is " +
                                   format_number(y[j]));
    const TableFit& f = table_fit_of(*this, y);
    if (!(f.residual <= fit_tolerance))
      throw FieldError(
          name, "is too rough for a smooth profile: its degree-" + std::to_string(table_degree(*this)) +
                    " least-squares fit misses the sample at s/l = " + format_number(positions[f.worst]) +
                    " by " + format_number(f.residual) + " of the largest sample (" +
                    field_name(prefix, "fit_tolerance") + " = " + format_number(fit_tolerance) +
                    "); give more samples or a higher " + field_name(prefix, "fit_degree"));
  }
}

Taper::Fit Taper::table_fit() const {
  Fit f;
  if (law != TaperLaw::table) return f;
  f.degree = table_degree(*this);
  for (const std::vector<double>* y : {&stiffness, &inertia, &foundation})
    if (!y->empty()) f.residual = std::max(f.residual, table_fit_of(*this, *y).residual);
  return f;
}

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
  if (stiffness_fn || inertia_fn || foundation_fn || reaction_fn) return false;
  switch (law) {
    case TaperLaw::uniform: return true;
    case TaperLaw::cone: return radius_ratio == 1.0;
    case TaperLaw::polynomial: return is_one(stiffness) && is_one(inertia) && is_one(foundation);
    case TaperLaw::table: {
      auto ones = [](const std::vector<double>& y) {
        return std::all_of(y.begin(), y.end(), [](double v) { return v == 1.0; });
      };
      return ones(stiffness) && ones(inertia) && ones(foundation);
    }
  }
  return true;
}

namespace {
// One profile at s: its function when set, else the law's form of it (a cone's radius ratio to
// `power`, a polynomial's coefficients or a table's samples in s/l; 1 when uniform).
double profile(const Taper& t, const std::function<double(double)>& fn, const std::vector<double>& data, int power,
               double s, double l) {
  if (fn) return fn(s);
  switch (t.law) {
    case TaperLaw::cone: return cone(t.radius_ratio, power, s, l);
    case TaperLaw::polynomial: return horner(data, s / l);
    case TaperLaw::table: return table_value(t, data, s / l);
    default: return 1.0;
  }
}
}  // namespace

double Taper::e(double s, double l) const { return profile(*this, stiffness_fn, stiffness, 4, s, l); }
double Taper::i(double s, double l) const { return profile(*this, inertia_fn, inertia, 4, s, l); }
double Taper::r(double s, double l) const { return profile(*this, foundation_fn, foundation, 2, s, l); }
double Taper::reaction(double c, double s, double l) const {
  return c * r(s, l) + (reaction_fn ? reaction_fn(s) : 0.0);
}

namespace {

using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

std::vector<double> from_vector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }
Eigen::VectorXd to_vector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

// A profile's values at the nodes ('e', 'i' positive and finite; 'r' and the additive reaction 'w'
// finite; 'w' is 0 without one), or a FieldError naming it and the point.
Eigen::VectorXd sample(const Taper& t, char which, const std::vector<double>& s, double l) {
  static const char* names[] = {"stiffness", "inertia", "foundation", "reaction_fn"};
  const int k = which == 'e' ? 0 : which == 'i' ? 1 : which == 'r' ? 2 : 3;
  const bool signed_profile = which == 'r' || which == 'w';
  Eigen::VectorXd v(static_cast<Eigen::Index>(s.size()));
  for (std::size_t j = 0; j < s.size(); ++j) {
    const double x = which == 'e'   ? t.e(s[j], l)
                     : which == 'i' ? t.i(s[j], l)
                     : which == 'r' ? t.r(s[j], l)
                                    : (t.reaction_fn ? t.reaction_fn(s[j]) : 0.0);
    const bool bad = signed_profile ? !std::isfinite(x) : !(x > 0.0 && std::isfinite(x));
    if (bad)
      throw FieldError(std::string("taper.") + names[k],
                       std::string(signed_profile ? "must be finite" : "must be > 0 and finite") +
                           " on [0, l]; at s = " + format_number(s[j]) + " it is " + format_number(x));
    v(static_cast<Eigen::Index>(j)) = x;
  }
  return v;
}

BarycentricInterpolant interpolant(const std::vector<double>& nodes, const Eigen::VectorXd& v,
                                   const std::vector<double>& w) {
  return BarycentricInterpolant(nodes, std::vector<double>(v.data(), v.data() + v.size()), w);
}

// The steady shape by collocation: a D diag(e) D phi + (c r + w) phi = 0 inside, phi(0) = 1, phi'(0) = 0.
Eigen::VectorXd steady_shape_values(const Mat& D, const Eigen::VectorXd& e, const Eigen::VectorXd& cr,
                                    double a) {
  const Eigen::Index n = e.size() - 1;
  Mat A = a * D * e.asDiagonal() * D;
  A.diagonal() += cr;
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
  const Eigen::VectorXd e = sample(t, 'e', s, p.l), i = sample(t, 'i', s, p.l);
  const Eigen::VectorXd cr = p.c * sample(t, 'r', s, p.l) + sample(t, 'w', s, p.l);  // the reaction c r + w
  const std::vector<double> d = differentiation_matrix(s, w);
  const Mat D = Eigen::Map<const Mat>(d.data(), n + 1, n + 1);
  const Eigen::VectorXd rate = (i.array() / (p.a * e.array())).sqrt().matrix();
  const Eigen::VectorXd gauge = (e.array() * i.array()).pow(0.25).matrix();
  const Eigen::VectorXd g = (D * gauge).cwiseQuotient(rate);                  // m_sigma
  const Eigen::VectorXd Q = (D * g).cwiseQuotient(rate.cwiseProduct(gauge));  // m_sigma_sigma / m
  const Eigen::VectorXd reaction = cr.cwiseQuotient(i) - Q;
  const Eigen::VectorXd sigma = to_vector(chebyshev_cumulative_integral(from_vector(rate), 0.5 * p.l));
  m.L = sigma(n);
  m.alpha0 = g(0) / gauge(0);
  m.alphaL = g(n) / gauge(n);
  m.sigma_ = interpolant(s, sigma, w);
  m.rate_ = interpolant(s, rate, w);
  m.gauge_ = interpolant(s, gauge, w);
  m.reaction_s_ = interpolant(s, reaction, w);
  m.phi_ = interpolant(s, steady_shape_values(D, e, cr, p.a), w);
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

namespace {

LiouvilleMap map_within(const PlantCoefficients& plant, const Taper& taper, int degree, double tolerance) {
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

ReachableReference reference_through(const PlantCoefficients& p, const LiouvilleMap& map, const Taper& taper,
                                     double tip_angle) {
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

}  // namespace

LiouvilleMap liouville_map(const PlantCoefficients& plant, const Taper& taper, int degree, double tolerance) {
  plant.validate("plant");
  taper.validate("taper");
  if (degree != 0) Range::count(4, 256).check("degree", degree);
  return detail::timed([&] { return map_within(plant, taper, degree, tolerance); });
}

ReachableReference reachable_reference(const PlantCoefficients& p, const LiouvilleMap& map,
                                       const Taper& taper, double tip_angle) {
  require_finite("reference.tip_angle", tip_angle);
  return detail::timed([&] { return reference_through(p, map, taper, tip_angle); });
}

}  // namespace hyperarm
