#include "hyperarm/robustness.hpp"

#include <sstream>

#include "hyperarm/parallel.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <stdexcept>
#include "core/timer.hpp"

namespace hyperarm {
namespace {


SegmentSpec on_grid(SegmentSpec s, int N, SpaceScheme space) {
  s.N = N;
  s.space = space;
  s.true_plant.reset();
  return s;
}

}  // namespace

PlantCoefficients scaled_plant(const PlantCoefficients& model, const PlantScale& k) {
  PlantCoefficients p = model;
  p.a *= k[0];
  p.b *= k[1];
  p.c *= k[2];
  p.d *= k[3];
  return p;
}

void RobustnessOptions::validate(const std::string& prefix) const {
  const std::string p = field_name(prefix, "parameters");
  if (parameters.empty()) throw FieldError(p, "must name at least one of a, b, c, d");
  for (std::size_t i = 0; i < parameters.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (parameters[i] == parameters[j]) throw FieldError(p, "names " + to_string(parameters[i]) + " twice");
  check_fields(*this, fields(), prefix);
  if (space == SpaceScheme::spectral)
    SpaceGrid::degree_range.check(field_name(prefix, "N"), N, "(the spectral degree)");
}

RobustnessAnalysis::RobustnessAnalysis(const SegmentSpec& design, const RobustnessOptions& options)
    : options_((options.validate(), options)), loop_(on_grid(design, options.N, options.space)) {}

RobustnessAnalysis::RobustnessAnalysis(const SegmentSpec& design, const RobustnessOptions& options,
                                       PlantMeasure measure)
    : RobustnessAnalysis(design, options) {
  measure_ = std::move(measure);
}

double RobustnessAnalysis::abscissa(const PlantScale& scale) const {
  ++evaluations_;
  return uncounted_abscissa(scale);
}

std::vector<double> RobustnessAnalysis::abscissae(const std::vector<PlantScale>& scales) const {
  const std::vector<std::string> bytes = distributed_map(
      scales.size(), options_.threads, options_.processes,
      [&](std::size_t i) { return pack_double(uncounted_abscissa(scales[i])); });
  std::vector<double> a(scales.size());
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = unpack_double(bytes[i]);
  evaluations_ += static_cast<long long>(scales.size());
  return a;
}

double RobustnessAnalysis::uncounted_abscissa(const PlantScale& scale) const {
  if (measure_) {
    const double a = measure_(loop_.with_truth(scaled_plant(loop_.spec().plant, scale)));
    return std::isfinite(a) ? a : std::numeric_limits<double>::infinity();
  }
  const Eigen::MatrixXd M(loop_.matrix_for(scaled_plant(loop_.spec().plant, scale)));
  const Eigen::EigenSolver<Eigen::MatrixXd> es(M, false);
  if (es.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  const double a = es.eigenvalues().real().maxCoeff();
  return std::isfinite(a) ? a : std::numeric_limits<double>::infinity();
}

WorstPlant RobustnessAnalysis::worst_plant(double r, bool full) const {
  const auto& P = options_.parameters;
  const int k = static_cast<int>(P.size());
  auto scale_of = [&](const std::vector<double>& u) {
    PlantScale s{1, 1, 1, 1};
    for (int i = 0; i < k; ++i) s[static_cast<int>(P[i])] = 1.0 + r * u[i];
    return s;
  };
  WorstPlant worst{.scale = {1, 1, 1, 1}, .abscissa = -std::numeric_limits<double>::infinity()};
  std::vector<double> best_u(k, 0.0);
  auto consider = [&](const std::vector<double>& u) {
    const PlantScale s = scale_of(u);
    const double a = abscissa(s);
    if (a > worst.abscissa) {
      worst = {s, a};
      best_u = u;
    }
    return a;
  };
  std::vector<std::vector<double>> corners(1u << k, std::vector<double>(k));
  std::vector<PlantScale> corner_scales;
  for (int mask = 0; mask < (1 << k); ++mask) {  // the corners, in parallel; the worst in mask order
    for (int i = 0; i < k; ++i) corners[mask][i] = (mask >> i & 1) ? 1.0 : -1.0;
    corner_scales.push_back(scale_of(corners[mask]));
  }
  const std::vector<double> at = abscissae(corner_scales);
  for (std::size_t c = 0; c < at.size(); ++c)
    if (at[c] > worst.abscissa) {
      worst = {corner_scales[c], at[c]};
      best_u = corners[c];
    }
  if (!full || fails(worst.abscissa)) return worst;
  auto search = [&](nlopt::algorithm alg, int evaluations, std::vector<double> start) {
    if (evaluations <= 0) return;
    nlopt::opt opt(alg, static_cast<unsigned>(k));
    opt.set_lower_bounds(std::vector<double>(k, -1.0));
    opt.set_upper_bounds(std::vector<double>(k, 1.0));
    opt.set_maxeval(evaluations);
    const double stop = -options_.required_decay;
    opt.set_stopval(stop);  // a failing plant ends the search
    auto f = [](const std::vector<double>& u, std::vector<double>&, void* data) {
      auto& c = *static_cast<decltype(consider)*>(data);
      const double a = c(u);
      return std::isfinite(a) ? a : 1e300;
    };
    opt.set_max_objective(f, &consider);
    if (alg == nlopt::LN_BOBYQA) opt.set_initial_step(std::vector<double>(k, 0.25));
    double value = 0;
    try {
      (void)opt.optimize(start, value);
    } catch (const std::exception&) {
      // NLopt's roundoff or a forced stop: what was evaluated stands in `worst`.
    }
  };
  if (options_.global_evaluations > 0) search(nlopt::GN_DIRECT_L, options_.global_evaluations, best_u);
  // Start inside the box: BOBYQA needs room for its interpolation points.
  std::vector<double> start = best_u;
  for (double& u : start) u = std::clamp(u, -0.999, 0.999);
  if (!fails(worst.abscissa)) search(nlopt::LN_BOBYQA, options_.local_evaluations, start);
  return worst;
}

RobustRadius RobustnessAnalysis::radius() const {
  const auto t0 = detail::Clock::now();
  const long long e0 = evaluations_;
  RobustRadius R;
  if (!ok()) {
    R.status = Status::failed;
    R.message = "the design could not be built: " + message();
    return R;
  }
  auto finish = [&](Status s, std::string msg) {
    R.status = s;
    R.message = std::move(msg);
    R.worst_plant = scaled_plant(loop_.spec().plant, R.worst.scale);
    R.evaluations = evaluations_ - e0;
    R.wall_time_s = detail::seconds_since(t0);
    return R;
  };
  R.nominal_abscissa = abscissa({1, 1, 1, 1});
  if (!std::isfinite(R.nominal_abscissa))
    return finish(Status::failed, "eigenvalues of the model's closed loop failed");
  if (fails(R.nominal_abscissa)) {
    R.worst = {{1, 1, 1, 1}, R.nominal_abscissa};
    return finish(Status::success, "the model itself fails: radius 0");
  }
  const double sigma = options_.required_decay;
  // g(r) = worst corner abscissa + sigma: < 0 inside, >= 0 once a corner fails.
  double lo = 0.0, g_lo = R.nominal_abscissa + sigma, hi = options_.r_max;
  WorstPlant w_hi = worst_plant(hi, false);
  if (!fails(w_hi.abscissa)) {
    w_hi = worst_plant(hi, true);
    if (!fails(w_hi.abscissa)) {
      R.radius = hi;
      R.at_least = true;
      R.worst = w_hi;
      return finish(Status::success, "no failing plant up to r_max");
    }
  }
  for (int round = 0; round < 50; ++round) {
    // Narrow [lo, hi] on the corners (Illinois: regula falsi with the stale end halved).
    double g_hi = std::min(w_hi.abscissa + sigma, 1e3);
    int side = 0;  // which end moved last (+1: hi, -1: lo)
    for (int it = 0; it < 200 && hi - lo > options_.tolerance; ++it) {
      double r = (lo * g_hi - hi * g_lo) / (g_hi - g_lo);
      if (!(r > lo && r < hi)) r = 0.5 * (lo + hi);
      const WorstPlant w = worst_plant(r, false);
      const double g = std::min(w.abscissa + sigma, 1e3);
      if (fails(w.abscissa)) {
        hi = r;
        g_hi = g;
        w_hi = w;
        if (side == +1) g_lo *= 0.5;
        side = +1;
      } else {
        lo = r;
        g_lo = g;
        if (side == -1) g_hi *= 0.5;
        side = -1;
      }
    }
    // The box at lo in full: a failing plant inside it moves hi down to that plant's half-width.
    const WorstPlant w = worst_plant(lo, true);
    if (!fails(w.abscissa)) break;
    double width = 0.0;
    for (double s : w.scale) width = std::max(width, std::abs(s - 1.0));
    hi = std::min(width, lo);
    w_hi = w;
    lo = 0.0;
    g_lo = R.nominal_abscissa + sigma;
    // Re-bracket below the found plant on the corners: start the next round from [0, hi].
    if (hi <= options_.tolerance) break;
  }
  R.radius = lo;
  R.worst = w_hi;
  return finish(Status::success, "");
}

double RobustnessAnalysis::first_failure(int index, double direction, double t_max) const {
  auto fails_at = [&](double t) {
    PlantScale s{1, 1, 1, 1};
    s[index] = 1.0 + direction * t;
    return fails(abscissa(s));
  };
  const int steps = 40;
  double prev = 0.0;
  for (int i = 1; i <= steps; ++i) {
    const double t = t_max * i / steps;
    if (fails_at(t)) {
      double lo = prev, hi = t;
      // Ends at the tolerance, or where no double lies between lo and hi (a tolerance below one
      // step of the floating-point grid), and within 200 halvings whatever the tolerance.
      for (int it = 0; it < 200 && hi - lo > options_.tolerance; ++it) {
        const double mid = 0.5 * (lo + hi);
        if (!(mid > lo && mid < hi)) break;
        (fails_at(mid) ? hi : lo) = mid;
      }
      return lo;
    }
    prev = t;
  }
  return std::numeric_limits<double>::infinity();
}

Margins RobustnessAnalysis::margins() const {
  const auto t0 = detail::Clock::now();
  const long long e0 = evaluations_;
  Margins M;
  if (!ok()) {
    M.status = Status::failed;
    M.message = "the design could not be built: " + message();
    return M;
  }
  const double fall_max = 0.99;
  for (Uncertain p : options_.parameters) {
    Margin m;
    m.parameter = p;
    const int i = static_cast<int>(p);
    m.rise = first_failure(i, +1.0, options_.margin_rise);
    m.fall = first_failure(i, -1.0, fall_max);
    m.rise_at_least = std::isinf(m.rise);
    m.fall_at_least = std::isinf(m.fall);
    if (m.rise_at_least) m.rise = options_.margin_rise;
    if (m.fall_at_least) m.fall = fall_max;
    M.margins.push_back(m);
  }
  M.status = Status::success;
  M.evaluations = evaluations_ - e0;
  M.wall_time_s = detail::seconds_since(t0);
  return M;
}

void MapOptions::validate(const std::string& prefix) const {
  check_fields(*this, fields(), prefix);
  if (x == y) throw FieldError(field_name(prefix, "y"), "must differ from x, both are " + to_string(x));
}

StabilityMap RobustnessAnalysis::map(Uncertain x, Uncertain y, double span, int nx, int ny) const {
  if (x == y) throw FieldError("y", "must differ from x, both are " + to_string(x));
  Range::open(0, 1).check("span", span);
  Range::count(2, 1000).check("nx", nx);
  Range::count(2, 1000).check("ny", ny);
  const auto t0 = detail::Clock::now();
  const long long e0 = evaluations_;
  StabilityMap m;
  m.x = x;
  m.y = y;
  if (!ok()) {
    m.status = Status::failed;
    m.message = "the design could not be built: " + message();
    return m;
  }
  for (int i = 0; i < nx; ++i) m.x_scales.push_back(1.0 - span + 2.0 * span * i / (nx - 1));
  for (int j = 0; j < ny; ++j) m.y_scales.push_back(1.0 - span + 2.0 * span * j / (ny - 1));
  std::vector<PlantScale> scales;
  for (double sx : m.x_scales)
    for (double sy : m.y_scales) {
      PlantScale s{1, 1, 1, 1};
      s[static_cast<int>(x)] = sx;
      s[static_cast<int>(y)] = sy;
      scales.push_back(s);
    }
  m.abscissa = abscissae(scales);
  m.status = Status::success;
  m.evaluations = evaluations_ - e0;
  m.wall_time_s = detail::seconds_since(t0);
  return m;
}

}  // namespace hyperarm
