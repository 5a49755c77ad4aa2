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
  // the sampled loop is stable just below T and not at twice it (or T is the search's cap, 1 s).
  const bool same = m.ok() && m.abscissa == hyperarm::closed_loop_spectrum(loop).spectral_abscissa && m.abscissa < 0;
  const bool below = hyperarm::sampled_radius_at(loop, hyperarm::ExportOptions{}, 0.99 * T) < 1.0;
  const bool beyond = T == 1.0 || !(hyperarm::sampled_radius_at(loop, hyperarm::ExportOptions{}, 2.0 * T) < 1.0);
  return same && below && beyond && std::isfinite(m.objective) ? 0 : 1;
}
