// The analyses the command line reports, as library calls (studies.hpp).
#include "hyperarm/studies.hpp"

#include "core/timer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hyperarm {

// The metrics are PointMetrics' own described members (radius last), in their order.
std::vector<std::string> PointMetrics::names(bool radius) {
  std::vector<std::string> m;
  std::apply([&](const auto&... d) { (m.emplace_back(d.name), ...); }, members());
  if (!radius) m.pop_back();
  return m;
}

std::vector<double> PointMetrics::values(bool with_radius) const {
  std::vector<double> v;
  std::apply([&](const auto&... d) { (v.push_back(this->*(d.member)), ...); }, members());
  if (!with_radius) v.pop_back();
  return v;
}

namespace {

PointMetrics metrics_of(const SegmentSpec& spec, const PointOptions& o) {
  PointMetrics m;
  const ClosedLoop loop(spec);
  if (!loop.ok()) {
    m.status = Status::failed;
    m.message = loop.message();
    return m;
  }
  const SpectrumResult cl = closed_loop_spectrum(loop);
  const SpectrumResult ob = error_system_spectrum(loop.observer(), o.spectrum);
  const Evaluation e = evaluate_design(o.tuning, spec);
  const SimulationResult sim = simulate(loop, o.simulation);
  if (!sim.ok()) {
    m.status = Status::failed;
    m.message = "simulation: " + sim.message;
    return m;
  }
  const auto term = [&e](const char* name) {
    for (const auto& [k, v] : e.terms)
      if (k == name) return v;
    return PointMetrics::nan;
  };
  m.abscissa = cl.ok() ? cl.spectral_abscissa : PointMetrics::nan;
  m.observer_abscissa = ob.ok() ? ob.spectral_abscissa : PointMetrics::nan;
  m.objective = e.objective;
  m.tracking_ise = term("tracking_ise");
  m.effort = term("effort");
  m.observer_ise = term("observer_ise");
  m.gain_norms = term("gain_norms");
  m.final_error = sim.final_error;
  m.max_abs_tau = sim.max_abs_tau;
  m.message = e.reason;
  if (o.radius) {
    const RobustRadius r = RobustnessAnalysis(spec, *o.radius).radius();
    m.radius = r.ok() ? r.radius : PointMetrics::nan;
    if (!r.ok()) m.message = "radius: " + r.message;
  }
  m.status = Status::success;
  return m;
}

}  // namespace

PointMetrics point_metrics(const SegmentSpec& spec, const PointOptions& o) {
  return detail::timed([&] { return metrics_of(spec, o); });
}

double sampled_radius_at(const ClosedLoop& loop, ExportOptions o, double T) {
  o.sample_period = T;
  const DiscreteController c = export_controller(loop, o);
  return c.ok() ? sampled_radius(loop, c) : INFINITY;
}

namespace {

// The largest period in (0, hi] (doubling from T up to hi, then bisection to 1 %) at which `good`
// holds, given that it holds at T (else the search goes down; 0 when nothing holds).
template <class Good>
double largest_period(double T, double hi, const Good& good) {
  double lo = T, up = T;
  if (good(T)) {
    while (up < hi && good(std::min(2.0 * up, hi))) up = std::min(2.0 * up, hi);
    if (up >= hi) return hi;
    lo = up;
    up = std::min(2.0 * up, hi);
  } else {
    lo = T;
    for (int k = 0; k < 40 && !good(lo); ++k) lo *= 0.5;
    if (!good(lo)) return 0.0;
    up = 2.0 * lo;
  }
  while (up - lo > 0.01 * lo) {
    const double mid = 0.5 * (lo + up);
    (good(mid) ? lo : up) = mid;
  }
  return lo;
}

}  // namespace

double largest_sample_period(const ClosedLoop& loop, const ExportOptions& o, double decay, double hi) {
  Range::nonnegative().check("decay", decay);
  Range::positive().check("hi", hi);
  if (decay == 0.0)
    return largest_period(o.sample_period, hi, [&](double T) { return sampled_radius_at(loop, o, T) < 1.0; });
  const auto decays = [&](double T) { return std::log(sampled_radius_at(loop, o, T)) / T <= -decay; };
  return decays(o.sample_period) ? largest_period(o.sample_period, hi, decays) : 0.0;
}

DiscreteController rounded_to_float(DiscreteController c) {
  for (Eigen::MatrixXd* M : {&c.A, &c.B}) *M = M->cast<float>().cast<double>();
  c.C = c.C.cast<float>().cast<double>();
  c.D = c.D.cast<float>().cast<double>();
  return c;
}

ExportMargins export_margins(const SegmentSpec& spec, const ClosedLoop& loop, const DiscreteController& c,
                             const RobustnessOptions& robustness) {
  const auto t0 = detail::Clock::now();
  ExportMargins out;
  if (!c.ok()) {
    out.status = c.status;
    out.message = c.message;
    return out;
  }
  const auto robust = [&](const DiscreteController& d) { return sampled_robustness(spec, d, robustness).radius(); };
  out.continuous_robust_radius = RobustnessAnalysis(spec, robustness).radius().radius;
  out.robust_radius = robust(c).radius;
  out.robust_radius_ratio =
      out.continuous_robust_radius > 0.0 ? out.robust_radius / out.continuous_robust_radius : 0.0;
  ExportOptions other = c.options;
  other.delay_samples = 1 - other.delay_samples;
  const auto variant = [&](const DiscreteController& d, const ExportOptions& o, bool search) {
    const auto t1 = detail::Clock::now();
    ExportVariant v;
    v.status = d.status;
    v.message = d.message;
    if (!d.ok()) return v;
    v.delay_samples = o.delay_samples;
    v.spectral_radius = sampled_radius(loop, d);
    if (v.spectral_radius < 1.0) {
      if (search) v.largest_stable_period = largest_sample_period(loop, o);
      v.robust_radius = robust(d).radius;
    }
    v.wall_time_s = detail::seconds_since(t1);
    return v;
  };
  out.other_delay = variant(export_controller(loop, other), other, true);
  out.other_precision = variant(rounded_to_float(c), c.options, false);
  out.status = Status::success;
  out.wall_time_s = detail::seconds_since(t0);
  return out;
}

LawRun run_law(const SegmentSpec& design, ControllerType type, const SimulationOptions& options, int spectrum_N) {
  const ControlLaw& law = control_law(type);
  const auto t0 = detail::Clock::now();
  LawRun L;
  L.law = law.type;
  L.observer = law.compared_with;
  SegmentSpec spec = design;
  spec.controller.type = law.type;
  spec.observer_options.variant = law.compared_with;
  try {
    const ClosedLoop loop(spec);
    if (!loop.ok()) throw std::runtime_error(loop.message());
    L.simulation = simulate(loop, options);
    SegmentSpec coarse = spec;
    coarse.N = std::min(spec.N, spectrum_N);
    L.spectrum = closed_loop_spectrum(ClosedLoop(coarse));
    L.status = L.simulation.status;
    L.message = L.simulation.message;
  } catch (const std::exception& e) {  // this law refuses the design; a comparison goes on
    L.status = Status::failed;
    L.message = e.what();
  }
  L.wall_time_s = detail::seconds_since(t0);
  return L;
}

std::vector<LawRun> compare_laws(const SegmentSpec& design, const SimulationOptions& options, int spectrum_N) {
  std::vector<LawRun> out;
  for (const ControlLaw& law : control_laws()) out.push_back(run_law(design, law.type, options, spectrum_N));
  return out;
}

RobustnessStudy robustness_study(const SegmentSpec& design, const RobustnessOptions& o, const MapOptions& map,
                                 bool refine) {
  o.validate("options");
  map.validate("map");
  const auto t0 = detail::Clock::now();
  RobustnessStudy st;
  const RobustnessAnalysis analysis(design, o);
  if (!analysis.ok()) {
    st.status = Status::failed;
    st.message = analysis.message();
    st.wall_time_s = detail::seconds_since(t0);
    return st;
  }
  st.radius = analysis.radius();
  st.margins = analysis.margins();
  st.map = analysis.map(map);
  SegmentSpec state = design, damper = design;
  state.controller.type = ControllerType::state_feedback;
  damper.controller.damping = std::max(design.controller.damping, 2.0);
  st.damping = damper.controller.damping;
  st.state = RobustnessAnalysis(state, o).radius();
  st.damper = RobustnessAnalysis(damper, o).radius();
  RobustnessOptions fine = o;
  fine.N = 2 * o.N;
  st.fine_N = fine.N;
  st.refined = refine;
  st.reported = st.radius;
  const bool second_order = o.space == SpaceScheme::finite_difference;
  if (st.refined) {
    st.fine = RobustnessAnalysis(design, fine).radius();
    double r = std::min(st.radius.radius, st.fine.radius);
    st.method = "the smaller of N and 2N";
    if (second_order && !st.fine.at_least) {
      const double extrapolated = st.fine.radius + (st.fine.radius - st.radius.radius) / 3.0;
      if (extrapolated < r) {
        r = std::max(extrapolated, 0.0);
        st.method = "Richardson extrapolation of N and 2N";
      }
    }
    st.reported = st.fine;
    st.reported.radius = r;
    st.reported.at_least = st.radius.at_least && st.fine.at_least;
  }
  st.error_estimate = std::abs(st.fine.radius - st.radius.radius) / (second_order ? 3.0 : 1.0);
  st.resolved = !st.refined || st.error_estimate <= o.tolerance;
  st.evaluations = st.radius.evaluations + st.margins.evaluations + st.map.evaluations + st.state.evaluations +
                   st.damper.evaluations + st.fine.evaluations;
  st.status = st.radius.status;
  st.message = st.radius.message;
  st.wall_time_s = detail::seconds_since(t0);
  return st;
}

}  // namespace hyperarm
