// Where a design's promise holds on the rod (rod_validity.hpp, MATH.md §13).
#include "hyperarm/rod_validity.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/timer.hpp"
#include "hyperarm/metrics.hpp"
#include "hyperarm/parallel.hpp"

namespace hyperarm {

void RodValidityOptions::validate(const std::string& prefix) const {
  check_fields(*this, fields(), prefix);
  const auto each = [&](const char* name, const std::vector<double>& v, bool zero_allowed) {
    if (v.empty()) throw FieldError(field_name(prefix, name), "must list at least one value");
    for (double x : v)
      if (!std::isfinite(x) || x < 0.0 || (!zero_allowed && x == 0.0))
        throw FieldError(field_name(prefix, name), std::string("must hold ") +
                                                       (zero_allowed ? "values >= 0" : "values > 0") +
                                                       ", got " + format_number(x));
  };
  each("amplitudes", amplitudes, false);
  each("mass_ratios", mass_ratios, false);
  each("gravities", gravities, true);
}

namespace {

// -slope of log E(t) over [t_end/4, 3 t_end/4], E the envelope of |tip - tip(t_end)| (the file's
// comment in rod_validity.hpp).
double envelope_decay(const SimulationResult& r) {
  const std::size_t n = r.series.size();
  const double settled = r.series.back().ql, t_end = r.series.back().t;
  std::vector<double> envelope(n), t, e;
  double m = 0.0;
  for (std::size_t k = n; k-- > 0;) envelope[k] = m = std::max(m, std::abs(r.series[k].ql - settled));
  for (std::size_t k = 0; k < n && r.series[k].t <= 0.75 * t_end; ++k) {
    t.push_back(r.series[k].t);
    e.push_back(envelope[k]);
  }
  return decay_rate(t, e, 0.25 * t_end);
}

// The design scaled to the set point A (the reference, the initial shape and guess alike).
SegmentSpec scaled(const SegmentSpec& design, double A) {
  SegmentSpec s = design;
  const double k = A / design.reference.tip_angle;
  s.reference.tip_angle = A;
  if (design.initial_shape) s.initial_shape = [f = design.initial_shape, k](double x) { return k * f(x); };
  if (design.initial_guess) s.initial_guess = [f = design.initial_guess, k](double x) { return k * f(x); };
  return s;
}

SimulationOptions run_options(const RodValidityOptions& o) {
  SimulationOptions so;
  so.t_end = o.t_end;
  so.dt = o.dt;
  so.output_interval = std::max(o.dt, o.t_end / 1500.0);
  return so;
}

// One point: the design at set point A on the rod with the mass ratio and gravity number given.
RodValidityPoint run_point(const SegmentSpec& design, const RodValidityOptions& o, double A,
                           double mass_ratio, double gravity_number, double linear_rate) {
  SegmentSpec s = scaled(design, A);
  s.rod.model = PlantModel::rod;
  s.rod.elements = o.elements;
  s.rod.mass_ratio = mass_ratio;
  const RodParameters p = rod_parameters(s.true_plant.value_or(s.plant), s.rod);
  s.rod.gravity = gravity_number * p.EI / (p.rho_A * p.l * p.l * p.l);
  RodValidityPoint pt;
  const ClosedLoop loop(s);
  if (!loop.ok()) {
    pt.status = loop.status();
    pt.message = loop.message();
    return pt;
  }
  const SimulationResult r = simulate(loop, run_options(o));
  pt.status = r.status;
  pt.message = r.message;
  pt.wall_time_s = r.wall_time_s;
  pt.largest_angle = r.rod.largest_angle;
  pt.tip_error = r.ok() ? std::abs(r.series.back().ql - A) : std::numeric_limits<double>::quiet_NaN();
  pt.decay_rate = r.ok() ? envelope_decay(r) : 0.0;
  pt.keeps = pt.decay_rate / linear_rate;
  return pt;
}

// The largest value up to which every point (in increasing order of value) keeps `keep`; NaN when
// the first does not.
double kept_up_to(const std::vector<RodValidityPoint>& points, double keep) {
  std::vector<const RodValidityPoint*> sorted;
  for (const auto& p : points) sorted.push_back(&p);
  std::sort(sorted.begin(), sorted.end(), [](auto* a, auto* b) { return a->value < b->value; });
  double kept = std::numeric_limits<double>::quiet_NaN();
  for (const RodValidityPoint* p : sorted) {
    if (!(p->ok() && p->keeps >= keep)) break;
    kept = p->value;
  }
  return kept;
}

}  // namespace

RodValidity rod_validity(const SegmentSpec& design, const RodValidityOptions& o) {
  o.validate();
  design.validate();
  if (!design.reference.active || design.reference.tip_angle == 0.0)
    throw FieldError("reference.tip_angle", "must be set (not 0): the study scales the design's set point");
  return detail::timed([&] {
    RodValidity v;
    SegmentSpec linear = scaled(design, o.sweep_amplitude);
    linear.rod.model = PlantModel::linear;
    // A linearised design's targets are the fixed design's: its own decay is the fixed design's on
    // the linear plant (at the linear plant's set points the two coincide to O(A^2)).
    linear.controller.linearise = Linearisation::none;
    linear.sensors.sample_period = o.dt;  // held over dt, as the rod's loop holds them
    const ClosedLoop loop(linear);
    if (!loop.ok()) {
      v.status = loop.status();
      v.message = loop.message();
      return v;
    }
    const SimulationResult lin = simulate(loop, run_options(o));
    if (!lin.ok()) {
      v.status = lin.status;
      v.message = "the linear loop: " + lin.message;
      return v;
    }
    v.linear_decay_rate = envelope_decay(lin);
    struct Job {
      std::vector<RodValidityPoint>* into;
      double value, A, mass_ratio, gravity;
    };
    std::vector<Job> jobs;
    const double mu = design.rod.mass_ratio;
    const double G = 0.0;  // the amplitude and mass-ratio sweeps without gravity
    for (double A : o.amplitudes) jobs.push_back({&v.amplitude, A, A, mu, G});
    for (double m : o.mass_ratios) jobs.push_back({&v.mass_ratio, m, o.sweep_amplitude, m, G});
    for (double g : o.gravities) jobs.push_back({&v.gravity, g, o.sweep_amplitude, mu, g});
    for (auto* list : {&v.amplitude, &v.mass_ratio, &v.gravity}) list->resize(0);
    std::vector<RodValidityPoint> points(jobs.size());
    parallel_for(jobs.size(), o.threads, [&](std::size_t i) {
      points[i] = run_point(design, o, jobs[i].A, jobs[i].mass_ratio, jobs[i].gravity, v.linear_decay_rate);
      points[i].value = jobs[i].value;
    });
    for (std::size_t i = 0; i < jobs.size(); ++i) jobs[i].into->push_back(points[i]);
    v.amplitude_kept = kept_up_to(v.amplitude, o.keep);
    for (const auto& p : v.amplitude)
      if (!p.ok() && !(p.value >= v.amplitude_lost)) v.amplitude_lost = p.value;
    v.mass_ratio_kept = kept_up_to(v.mass_ratio, o.keep);
    v.gravity_kept = kept_up_to(v.gravity, o.keep);
    v.status = Status::success;
    return v;
  });
}

}  // namespace hyperarm
