// The analyses the command line reports, as library calls (studies.hpp).
#include "hyperarm/studies.hpp"

#include "core/timer.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>

#include "../export/internal.hpp"
#include "hyperarm/parallel.hpp"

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

// The scan's evaluations: the design exported from its observer's loop (built once) at T, closed
// on `plant`'s plant; kept by period, so that the stability and the decay scans share them. The
// plant is discretised from its modal form (decomposed once) where that is well conditioned.
class PeriodProbe {
 public:
  PeriodProbe(const ClosedLoop& plant, const ClosedLoop& design, const ExportOptions& o)
      : plant_(plant), design_(design), options_(o), modal_(export_detail::modal_plant(plant)) {}
  [[nodiscard]] double radius(double T) {
    evaluate({T});
    return at_[T];
  }
  // The radii at every period of `Ts` not yet known, on the machine's threads.
  void evaluate(const std::vector<double>& Ts) {
    std::vector<double> todo;
    for (double T : Ts)
      if (!at_.contains(T)) todo.push_back(T);
    std::vector<double> rho(todo.size());
    parallel_for(todo.size(), 0, [&](std::size_t i) {
      ExportOptions o = options_;
      o.sample_period = todo[i];
      const DiscreteController c = export_controller(design_, o);
      if (!c.ok())
        rho[i] = INFINITY;
      else
        rho[i] = modal_ ? export_detail::sampled_radius(*modal_, c) : sampled_radius(design_, c, &plant_);
    });
    for (std::size_t i = 0; i < todo.size(); ++i) at_[todo[i]] = rho[i];
  }
  [[nodiscard]] int evaluations() const { return static_cast<int>(at_.size()); }

 private:
  const ClosedLoop& plant_;
  const ClosedLoop& design_;
  ExportOptions options_;
  std::optional<export_detail::ModalPlant> modal_;
  std::map<double, double> at_;
};

// How far period T misses a criterion: > 0 (or NaN) where it fails.
using Excess = std::function<double(double T, double rho)>;

// The largest period of [lo, up] (lo good, up not) where excess <= 0, to 1 % of lo.
double bisect(PeriodProbe& p, const Excess& excess, double lo, double up) {
  while (up - lo > 0.01 * lo) {
    const double mid = 0.5 * (lo + up);
    (excess(mid, p.radius(mid)) <= 0.0 ? lo : up) = mid;
  }
  return lo;
}

// The largest excess on [a, b] by golden-section search (PeriodScan::refinements steps): its period.
double peak(PeriodProbe& p, const Excess& excess, double a, double b) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - g * (b - a), d = a + g * (b - a);
  for (int k = 0; k < PeriodScan::refinements; ++k) {
    const double ec = excess(c, p.radius(c)), ed = excess(d, p.radius(d));
    if (!(ec <= 0.0)) return c;
    if (!(ed <= 0.0)) return d;
    if (ec > ed) {
      b = d, d = c, c = b - g * (b - a);
    } else {
      a = c, c = d, d = a + g * (b - a);
    }
  }
  return excess(c, p.radius(c)) > excess(d, p.radius(d)) ? c : d;
}

// From T0 (where excess <= 0) up by PeriodScan::ratio to hi, in batches of the machine's threads:
// the end of the first interval where the criterion holds. A sampled excess that peaks between its
// neighbours is searched for a failure between them (a window narrower than the scan's step).
double first_interval(PeriodProbe& p, const Excess& excess, double T0, double hi) {
  const int batch = std::max(1, hardware_threads());
  double before = NAN, T = T0, e_before = NAN, e = excess(T0, p.radius(T0));
  while (T < hi) {
    std::vector<double> next;
    for (double t = T; static_cast<int>(next.size()) < batch && t < hi;)
      next.push_back(t = std::min(hi, t * PeriodScan::ratio));
    p.evaluate(next);
    for (double t : next) {
      const double en = excess(t, p.radius(t));
      if (!(en <= 0.0)) return bisect(p, excess, T, t);
      if (!std::isnan(before) && e > e_before && e >= en) {  // a peak at T
        const double q = peak(p, excess, before, t);
        if (!(excess(q, p.radius(q)) <= 0.0)) return bisect(p, excess, q < T ? before : T, q);
      }
      before = T, e_before = e, T = t, e = en;
    }
  }
  return hi;
}

// The lowest period halving from `start` (at most PeriodScan::halvings times) where excess <= 0;
// NaN when there is none.
double lowest_good(PeriodProbe& p, const Excess& excess, double start) {
  double T = start;
  for (int k = 0; k <= PeriodScan::halvings; ++k, T *= 0.5)
    if (excess(T, p.radius(T)) <= 0.0) return T;
  return NAN;
}

// The fastest continuous rate of the exported observer (|lambda| of its block of the open matrix).
double observer_band(const ClosedLoop& design) {
  const std::vector<int> o = export_detail::block_indices(design.layout(), true);
  const Eigen::EigenSolver<Eigen::MatrixXd> es(export_detail::submatrix(Eigen::MatrixXd(design.open_matrix()), o, o),
                                               false);
  return es.info() == Eigen::Success ? es.eigenvalues().cwiseAbs().maxCoeff() : 0.0;
}

// The scan from s.start: the first stable interval, then the first meeting the decay.
void scan_from(PeriodScan& s, PeriodProbe& probe, double decay, double hi) {
  const Excess unstable = [](double, double rho) { return rho - 1.0; };
  const Excess slow = [decay](double T, double rho) { return std::log(rho) / T + decay; };
  s.status = Status::success;
  const double T0 = lowest_good(probe, unstable, s.start);
  if (std::isnan(T0)) {
    s.message = "no period from " + format_number(std::ldexp(s.start, -PeriodScan::halvings)) + " s to " +
                format_number(s.start) + " s is stable";
    return;
  }
  s.largest_stable_period = first_interval(probe, unstable, T0, hi);
  const double Td = lowest_good(probe, slow, T0);
  s.start = std::min(s.start, T0);
  if (std::isnan(Td)) {
    s.message = "no period down to " + format_number(std::ldexp(T0, -PeriodScan::halvings)) + " s meets the decay";
    return;
  }
  s.largest_decaying_period = decay == 0.0 ? s.largest_stable_period : first_interval(probe, slow, Td, hi);
  s.start = std::min(s.start, Td);
}

}  // namespace

PeriodScan scan_sample_periods(const ClosedLoop& loop, const ExportOptions& o, double decay, double hi) {
  o.validate("options");
  Range::nonnegative().check("decay", decay);
  Range::positive().check("hi", hi);
  return detail::timed([&] {
    PeriodScan s;
    if (!loop.ok()) {
      s.status = loop.status();
      s.message = "the design failed: " + loop.message();
      return s;
    }
    std::optional<ClosedLoop> own;
    const ClosedLoop& design = export_detail::exported_loop(loop, o, own);
    if (!design.ok()) {
      s.status = design.status();
      s.message = "the exported observer's design failed: " + design.message();
      return s;
    }
    const SegmentSpec& p = loop.spec();
    s.plant = to_string(p.space) + " N = " + std::to_string(p.N);
    const double band = observer_band(design);
    s.start = std::min(hi, band > 0.0 ? PeriodScan::start_fraction / band : o.sample_period);
    PeriodProbe probe(loop, design, o);
    scan_from(s, probe, decay, hi);
    s.evaluations = probe.evaluations();
    return s;
  });
}

double largest_sample_period(const ClosedLoop& loop, const ExportOptions& o, double decay, double hi) {
  const PeriodScan s = scan_sample_periods(loop, o, decay, hi);
  if (!s.ok()) throw std::invalid_argument("largest_sample_period: " + s.message);
  return decay == 0.0 ? s.largest_stable_period : s.largest_decaying_period;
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
    if (std::isnan(v.spectral_radius)) {
      v.status = Status::not_finite;
      v.message = "the sampled loop's matrices are not finite at T = " + format_number(o.sample_period);
      v.spectral_radius = 0.0;
      return v;
    }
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
