// The opening example of hyperarm/modal.hpp, compiled and run by the tests.
#include <stdexcept>
#include "hyperarm/modal.hpp"

int main() {
  // example begin
  hyperarm::SegmentSpec spec;  // the default segment under output feedback
  spec.initial_shape = [](double s) { return 0.1 + 0.2 * s * s; };
  hyperarm::ClosedLoop loop(spec);                        // the designs (its grid is not used)
  hyperarm::ModalCosts m = hyperarm::modal_costs(loop, 10.0);
  if (!m.ok()) throw std::runtime_error(m.message);      // e.g. not_applicable: why
  double ise = m.ise, bound = m.ise_error;                // int ||q - q^r||^2 dt and its error
  // example end
  return ise > 0 && bound >= 0 && bound < 1e-6 * ise ? 0 : 1;
}
