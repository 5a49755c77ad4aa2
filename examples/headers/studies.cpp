// The opening example of hyperarm/studies.hpp, compiled and run by the tests.
#include <cmath>
#include "hyperarm/studies.hpp"

int main() {
  // example begin
  hyperarm::SegmentSpec spec;                          // the default segment
  spec.N = 24;
  hyperarm::PointOptions o;
  o.simulation.t_end = 5.0;
  const hyperarm::PointMetrics m = hyperarm::point_metrics(spec, o);
  // m.abscissa < 0: the closed loop is stable; m.objective: the tuning cost of the design
  const hyperarm::ClosedLoop loop(spec);
  const double T = hyperarm::largest_sample_period(loop, hyperarm::ExportOptions{});
  // the exported controller keeps the loop stable at every period up to about T
  // example end
  // The metrics are the single calls': the closed loop's abscissa is closed_loop_spectrum's, and
  // the sampled loop is stable at half T and just below it, and lost within 1 % above it (or T is
  // the search's cap, 1 s).
  const bool same = m.ok() && m.abscissa == hyperarm::closed_loop_spectrum(loop).spectral_abscissa && m.abscissa < 0;
  const auto stable = [&](double t) { return hyperarm::sampled_radius_at(loop, hyperarm::ExportOptions{}, t) < 1.0; };
  const bool below = stable(0.5 * T) && stable(0.99 * T);
  bool beyond = T == 1.0;
  for (int k = 1; k <= 20 && !beyond; ++k) beyond = !stable(T * (1.0 + 0.0005 * k));
  return same && below && beyond && std::isfinite(m.objective) ? 0 : 1;
}
