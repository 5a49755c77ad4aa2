#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "goursat_detail.hpp"
#include "hyperarm/plant.hpp"

namespace hyperarm {

Field2 Field2::constant(double v) {
  Field2 f;
  f.c_ = v;
  return f;
}
Field2 Field2::function(Fn fn) {
  if (!fn) throw std::invalid_argument("Field2::function: the function must not be empty");
  Field2 f;
  f.kind_ = Kind::function;
  f.fn_ = std::move(fn);
  return f;
}
Field2 Field2::one_variable(Kind kind, Fn1 fn, Batch1 batch, const char* name) {
  if (!fn) throw std::invalid_argument(std::string("Field2::") + name + ": the function must not be empty");
  Field2 f;
  f.kind_ = kind;
  f.fn1_ = std::move(fn);
  f.batch1_ = std::move(batch);
  return f;
}
Field2 Field2::of_x(Fn1 fn) { return one_variable(Kind::of_x, std::move(fn), {}, "of_x"); }
Field2 Field2::of_y(Fn1 fn) { return one_variable(Kind::of_y, std::move(fn), {}, "of_y"); }
Field2 Field2::of_x(Fn1 fn, Batch1 batch) { return one_variable(Kind::of_x, std::move(fn), std::move(batch), "of_x"); }
Field2 Field2::of_y(Fn1 fn, Batch1 batch) { return one_variable(Kind::of_y, std::move(fn), std::move(batch), "of_y"); }
Field2 Field2::function(Fn fn, Batch batch) {
  Field2 f = function(std::move(fn));
  f.batch_ = std::move(batch);
  return f;
}
void Field2::evaluate(const double* x, const double* y, double* out, std::size_t n) const {
  if (n == 0) return;
  switch (kind_) {
    case Kind::constant: std::fill(out, out + n, c_); return;
    case Kind::function:
      if (batch_) return batch_(x, y, out, n);
      for (std::size_t i = 0; i < n; ++i) out[i] = fn_(x[i], y[i]);
      return;
    case Kind::of_x: return evaluate_one_variable(x, out, n);
    case Kind::of_y: return evaluate_one_variable(y, out, n);
  }
}
void Field2::evaluate_one_variable(const double* t, double* out, std::size_t n) const {
  if (n == 0) return;
  if (batch1_) return batch1_(t, out, n);
  for (std::size_t i = 0; i < n; ++i) out[i] = fn1_(t[i]);
}
Field1 Field1::function(Fn fn, Field2::Batch1 batch) {
  Field1 f = function(std::move(fn));
  f.batch_ = std::move(batch);
  return f;
}
void Field1::evaluate(const double* x, double* out, std::size_t n) const {
  if (n == 0) return;
  if (batch_) return batch_(x, out, n);
  for (std::size_t i = 0; i < n; ++i) out[i] = (*this)(x[i]);
}

UniformSamples::UniformSamples(std::vector<double> values, double lo, double hi)
    : v_(std::move(values)), lo_(lo), hi_(hi) {
  if (v_.size() < 4)
    throw std::invalid_argument("samples: at least 4 values are needed, got " + std::to_string(v_.size()));
  if (!(std::isfinite(lo) && std::isfinite(hi) && lo < hi))
    throw std::invalid_argument("samples: the interval must be finite with lo < hi");
  for (std::size_t i = 0; i < v_.size(); ++i)
    if (!std::isfinite(v_[i]))
      throw std::invalid_argument("samples: value " + std::to_string(i) + " is not finite");
  step_ = (hi - lo) / static_cast<double>(v_.size() - 1);
}

double UniformSamples::operator()(double t) const {
  const double slack = 1e-12 * (hi_ - lo_);
  if (!(t >= lo_ - slack && t <= hi_ + slack)) {
    std::ostringstream m;
    m.precision(17);
    m << "samples: t = " << t << " is outside [" << lo_ << ", " << hi_ << "]";
    throw std::invalid_argument(m.str());
  }
  const int n = static_cast<int>(v_.size());
  const double u = (std::clamp(t, lo_, hi_) - lo_) / step_;
  // The four samples j0 .. j0 + 3 around u (shifted inwards at the ends).
  const int j0 = std::clamp(static_cast<int>(std::floor(u)) - 1, 0, n - 4);
  const double r = u - j0;  // in [0, 3]
  const double w0 = -(r - 1) * (r - 2) * (r - 3) / 6.0, w1 = r * (r - 2) * (r - 3) / 2.0,
               w2 = -r * (r - 1) * (r - 3) / 2.0, w3 = r * (r - 1) * (r - 2) / 6.0;
  return w0 * v_[j0] + w1 * v_[j0 + 1] + w2 * v_[j0 + 2] + w3 * v_[j0 + 3];
}
Field1 Field1::affine(double alpha, double beta) {
  Field1 f;
  f.alpha_ = alpha;
  f.beta_ = beta;
  return f;
}
Field1 Field1::function(Fn fn) {
  if (!fn) throw std::invalid_argument("Field1::function: the function must not be empty");
  Field1 f;
  f.fn_ = std::move(fn);
  return f;
}

void GoursatProblem::validate(const std::string& prefix) const {
  require_positive(prefix + ".L", L);
  if (lambda.is_constant()) require_finite(prefix + ".lambda", lambda.constant_value());
  if (f.is_constant()) require_finite(prefix + ".f", f.constant_value());
  if (h.is_affine()) {
    require_finite(prefix + ".h.alpha", h.alpha());
    require_finite(prefix + ".h.beta", h.beta());
  }
  if (g.is_affine()) {
    require_finite(prefix + ".g.alpha", g.alpha());
    require_finite(prefix + ".g.beta", g.beta());
  }
  require_finite(prefix + ".robin", robin);
  if (edge == EdgeCondition::dirichlet && robin != 0.0)
    throw std::invalid_argument(prefix + ".robin: a Robin coefficient needs the Neumann edge, got " +
                                format_number(robin) + " with the Dirichlet edge");
  if (edge == EdgeCondition::dirichlet) {
    const double h0 = h(0.0), g0 = g(0.0);
    if (!(std::abs(h0 - g0) <= 1e-12 * (1.0 + std::abs(h0)))) {
      std::ostringstream os;
      os.precision(17);
      os << prefix << ": Dirichlet edge needs h(0) = g(0) (corner compatibility), got h(0) = " << h0
         << ", g(0) = " << g0;
      throw std::invalid_argument(os.str());
    }
  }
}

bool has_closed_form(const GoursatProblem& p) {
  if (!p.lambda.is_constant() || !p.f.is_zero() || !p.g.is_zero() || !p.h.is_affine() || p.robin != 0.0)
    return false;
  if (p.edge == EdgeCondition::dirichlet && p.h.alpha() != 0.0) return false;
  return true;
}

// ---------------------------------------------------------------- closed forms
namespace {

// The advice when a closed-form kernel is out of double range (the fields that set rho).
std::string too_large() {
  const std::string a = member_name<PlantCoefficients>("a"), c = member_name<PlantCoefficients>("c");
  return member_name<PlantCoefficients>("l") + ", or |" + c + " - cbar| / " + a + ", smaller)";
}

constexpr int kSeriesTerms = 40;
struct SeriesTable {
  std::array<std::array<double, kSeriesTerms + 1>, 3> c{};  // c[m][k] = 1 / (k (k + m))
  std::array<double, 3> first{1.0, 1.0, 0.5};               // 1/m!
  SeriesTable() {
    for (int m = 0; m < 3; ++m)
      for (int k = 1; k <= kSeriesTerms; ++k) c[m][k] = 1.0 / (static_cast<double>(k) * (k + m));
  }
};
const SeriesTable& table() {
  static const SeriesTable t;
  return t;
}

}  // namespace

double bessel_series(int m, double w) {
  if (m < 0 || m > 2) throw std::invalid_argument("bessel_series: m must be 0, 1 or 2");
  if (std::abs(w) <= 16.0) {
    const auto& t = table();
    double term = t.first[m], sum = term;
    for (int k = 1; k <= kSeriesTerms; ++k) {
      term *= w * t.c[m][k];
      sum += term;
      if (std::abs(term) <= 1e-17 * std::abs(sum) && k > 2) break;
    }
    return sum;
  }
  const double rho = 2.0 * std::sqrt(std::abs(w));
  // I_m(rho) passes the largest double near rho = 713: the kernel itself is not representable.
  constexpr double kOverflowRho = 700.0;
  if (w > 0 && !(rho <= kOverflowRho))
    throw std::range_error("the closed-form kernel overflows: rho = sqrt(|lambda| (x^2 - y^2)) reaches " +
                           format_number(rho) + " > 700, where I_m(rho) exceeds the largest double (make " +
                           too_large());
  const double scale = std::pow(2.0 / rho, m);
  try {
    return w > 0 ? std::cyl_bessel_i(static_cast<double>(m), rho) * scale
                 : std::cyl_bessel_j(static_cast<double>(m), rho) * scale;
  } catch (const std::exception&) {  // the standard library's own wording names none of our fields
    throw std::range_error("the closed-form kernel cannot be evaluated at rho = " + format_number(rho) +
                           " (make " + too_large());
  }
}

KernelValue closed_form_P(double lambda, double x, double y) {
  const double w = 0.25 * lambda * (x * x - y * y);
  const double s1 = bessel_series(1, w);
  return {bessel_series(0, w), s1 * 0.5 * lambda * x, -s1 * 0.5 * lambda * y};
}

KernelValue closed_form_Q(double lambda, double x, double y) {
  const double w = 0.25 * lambda * (x * x - y * y);
  const double s1 = bessel_series(1, w), s2 = bessel_series(2, w);
  return {x * s1, s1 + x * s2 * 0.5 * lambda * x, -x * s2 * 0.5 * lambda * y};
}

KernelValue closed_form_D(double lambda, double x, double y) {
  const double w = 0.25 * lambda * (x * x - y * y);
  const double s1 = bessel_series(1, w), s2 = bessel_series(2, w);
  return {y * s1, y * s2 * 0.5 * lambda * x, s1 - y * s2 * 0.5 * lambda * y};
}

KernelValue closed_form(const GoursatProblem& p, double x, double y) {
  if (!has_closed_form(p)) {
    throw std::invalid_argument(
        "closed_form: the exact method needs constant lambda, f = 0, g = 0, robin = 0 and affine h "
        "(with h(0) = 0 for the Dirichlet edge)");
  }
  const double lam = p.lambda.constant_value();
  if (p.edge == EdgeCondition::dirichlet) {
    KernelValue d = closed_form_D(lam, x, y);
    return {p.h.beta() * d.K, p.h.beta() * d.Kx, p.h.beta() * d.Ky};
  }
  KernelValue v{0, 0, 0};
  if (p.h.alpha() != 0.0) {
    const KernelValue a = closed_form_P(lam, x, y);
    v.K += p.h.alpha() * a.K;
    v.Kx += p.h.alpha() * a.Kx;
    v.Ky += p.h.alpha() * a.Ky;
  }
  if (p.h.beta() != 0.0) {
    const KernelValue b = closed_form_Q(lam, x, y);
    v.K += p.h.beta() * b.K;
    v.Kx += p.h.beta() * b.Kx;
    v.Ky += p.h.beta() * b.Ky;
  }
  return v;
}

double closed_form_value(const GoursatProblem& p, double x, double y) {
  if (!has_closed_form(p)) return closed_form(p, x, y).K;  // throws with the reason
  return detail::closed_form_value_unchecked(p, x, y);
}

// K alone, for a problem known to have the closed form (an exact solution checked it once).
double detail::closed_form_value_unchecked(const GoursatProblem& p, double x, double y) {
  const double lam = p.lambda.constant_value();
  const double w = 0.25 * lam * (x * x - y * y);
  // Same association of products as closed_form(), so both give identical bits.
  if (p.edge == EdgeCondition::dirichlet) return p.h.beta() * (y * bessel_series(1, w));
  double v = 0.0;
  if (p.h.alpha() != 0.0) v += p.h.alpha() * bessel_series(0, w);
  if (p.h.beta() != 0.0) v += p.h.beta() * (x * bessel_series(1, w));
  return v;
}

// ---------------------------------------------------------------- solution object
namespace detail {

void clamp_to_triangle(double L, double& x, double& y) {
  const double tol = 1e-12 * L;
  if (!std::isfinite(x) || !std::isfinite(y) || y < -tol || y > x + tol || x > L + tol) {
    std::ostringstream os;
    os.precision(17);
    os << "kernel evaluation: (x, y) = (" << x << ", " << y
       << ") is outside the triangle 0 <= y <= x <= " << L;
    throw std::invalid_argument(os.str());
  }
  x = std::min(x, L);
  y = std::clamp(y, 0.0, x);
}

std::vector<GridPoint> ExactRepresentation::grid() const {
  Lattice lat{grid_, p_.L, p_.L / grid_};
  std::vector<GridPoint> pts;
  pts.reserve(lat.size());
  for (int q = 0; q <= lat.M; ++q)
    for (int pp = q; pp <= 2 * lat.M - q; ++pp) {
      const double x = lat.x(pp, q), y = lat.y(pp, q);
      pts.push_back({x, y, closed_form(p_, x, y).K});
    }
  return pts;
}

}  // namespace detail

GoursatSolution::GoursatSolution(std::shared_ptr<const detail::KernelRepresentation> rep,
                                 GoursatSummary summary)
    : rep_(std::move(rep)), summary_(std::move(summary)) {}

double GoursatSolution::L() const { return rep_ ? rep_->L() : 0.0; }

double GoursatSolution::operator()(double x, double y) const {
  if (!ok() || !rep_)
    throw std::logic_error("GoursatSolution: no kernel (status " + to_string(summary_.status) + ")");
  detail::clamp_to_triangle(rep_->L(), x, y);
  return rep_->value(x, y);
}

KernelValue GoursatSolution::evaluate(double x, double y) const {
  if (!ok() || !rep_)
    throw std::logic_error("GoursatSolution: no kernel (status " + to_string(summary_.status) + ")");
  detail::clamp_to_triangle(rep_->L(), x, y);
  return rep_->evaluate(x, y);
}

std::vector<GridPoint> GoursatSolution::grid() const {
  if (!rep_) return {};
  return rep_->grid();
}

namespace {
GoursatSolution solve_once(const GoursatProblem& p, const GoursatOptions& o) {
  switch (o.method) {
    case GoursatMethod::exact: {
      if (!has_closed_form(p)) {
        throw std::invalid_argument(
            "solve_goursat: method 'exact' needs constant lambda, f = 0, g = 0, robin = 0 and affine h "
            "(h(0) = 0 for the Dirichlet edge); use marching, high_order or sparse");
      }
      if (o.grid < 1)
        throw std::invalid_argument("solve_goursat: options.grid must be >= 1, got " +
                                    std::to_string(o.grid));
      const auto t0 = detail::Clock::now();
      GoursatSummary s;
      s.status = Status::success;
      s.method = GoursatMethod::exact;
      s.grid = o.grid;
      s.nodes = 0;
      s.error_estimate = 0.0;
      auto rep = std::make_shared<detail::ExactRepresentation>(p, o.grid);
      s.wall_time_s = detail::seconds_since(t0);
      return {rep, s};
    }
    case GoursatMethod::marching: return detail::solve_marching(p, o);
    case GoursatMethod::sparse: return detail::solve_sparse(p, o);
    case GoursatMethod::high_order: return detail::solve_high_order(p, o);
  }
  throw std::invalid_argument("solve_goursat: unknown method");
}

// The allowed error of a solution: tolerance * max(1, max |K| on its grid).
double allowed_error(const GoursatSolution& s, double tolerance) {
  double m = 1.0;
  for (const GridPoint& g : s.grid()) m = std::max(m, std::abs(g.K));
  return tolerance * m;
}
}  // namespace

GoursatSolution GoursatSolution::with_status(Status status, std::string message) const {
  GoursatSolution s = *this;
  s.summary_.status = status;
  s.summary_.message = std::move(message);
  return s;
}

void GoursatOptions::validate(const std::string& prefix) const {
  check_fields(*this, fields(), prefix);
  if (quadrature_points == 1)
    throw FieldError(field_name(prefix, "quadrature_points"), "must be 0 or in [2, 200], got 1");
}

GoursatSolution solve_goursat(const GoursatProblem& p, const GoursatOptions& o) {
  p.validate();
  o.validate();
  GoursatSolution s = solve_once(p, o);
  if (!(o.tolerance > 0) || !s.ok()) return s;
  // A tolerance asked for and no estimate to hold it against: not a success.
  if (s.summary().error_estimate < 0)
    return s.with_status(
        Status::unverified,
        to_string(o.method) + ": no error estimate on grid " + std::to_string(s.summary().grid) +
            " to hold against " + member_name<GoursatOptions>("tolerance") + " (" +
            (o.estimate_error
                 ? std::string(
                       "the estimate could not be made on this grid; odd lattices above 2047 have none")
                 : member_name<GoursatOptions>("estimate_error") + " is off") +
            ")");
  // An estimate of 0 (the closed forms) meets any tolerance: no need for max|K| over the grid.
  if (s.summary().error_estimate == 0) return s;
  // high_order: double the degree up to 32 (its dense fallback grows as degree^6) while the tail
  // keeps falling at least tenfold per doubling; past that the kernel is not resolvable this way.
  constexpr int kGrowTo = 32;
  GoursatOptions q = o;
  while (o.method == GoursatMethod::high_order && s.summary().error_estimate > allowed_error(s, o.tolerance) &&
         q.degree < kGrowTo) {
    q.degree = std::min(2 * q.degree, kGrowTo);
    GoursatSolution next = solve_once(p, q);
    if (!next.ok()) return next;
    const bool falling = next.summary().error_estimate < 0.1 * s.summary().error_estimate;
    s = std::move(next);
    if (!falling) break;
  }
  const double allowed = allowed_error(s, o.tolerance);
  if (!(s.summary().error_estimate <= allowed)) {
    const bool ho = o.method == GoursatMethod::high_order;
    return s.with_status(
        Status::inaccurate,
        to_string(o.method) + ": error estimate " + format_number(s.summary().error_estimate) + " above " +
            member_name<GoursatOptions>("tolerance") + " x max(1, max|K|) = " + format_number(allowed) +
            (ho ? " at degree " + std::to_string(s.summary().grid) + " (raised from " +
                      std::to_string(o.degree) + "; not resolved)"
                : " on grid " + std::to_string(s.summary().grid) + "; raise " +
                      member_name<GoursatOptions>("grid")));
  }
  return s;
}

}  // namespace hyperarm
