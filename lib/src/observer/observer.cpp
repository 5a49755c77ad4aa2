#include "hyperarm/observer.hpp"

#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include "core/quadratic.hpp"
#include "core/timer.hpp"

namespace hyperarm {

std::vector<std::complex<double>> target_spectrum(double a, double b, double cbar, double l, int modes) {
  std::vector<std::complex<double>> r;
  for (int n = 0; n < modes; ++n) {
    const double w2 = a * std::pow(n * std::numbers::pi / l, 2) - cbar;
    const auto [plus, minus] = detail::quadratic_roots(b, -w2);
    r.push_back(plus);
    r.push_back(minus);
  }
  return r;
}

double predicted_decay_rate(double a, double b, double cbar, double l) {
  // Underdamped modes decay at -b/2; overdamped ones (omega_n^2 <= b^2/4) at -(b/2 + sqrt(b^2/4 - w2)),
  // which is slowest for the smallest omega_n^2, i.e. n = 0.
  double rate = -b / 2.0;
  const double w2 = -cbar;  // n = 0 has the smallest omega^2
  const auto [plus, minus] = detail::quadratic_roots(b, -w2);
  rate = std::min({rate, -plus.real(), -minus.real()});
  (void)a;
  (void)l;
  return rate;
}

namespace {
ObserverKernels kernels_for(const PlantCoefficients& plant, const ObserverTarget& target,
                            const ObserverDesignOptions& o, const ReactionProfile& c) {
  GoursatOptions ko = o.kernel;
  if (o.closed_form_kernels && !c) ko.method = GoursatMethod::exact;
  return solve_observer_kernels(plant, target, ko, c);
}

// What makes a target that does not decay: the design runs, with these warnings.
std::vector<std::string> design_warnings(const PlantCoefficients& plant, const ObserverTarget& target) {
  std::vector<std::string> w;
  if (plant.b >= 0.0)
    w.push_back(member_name<PlantCoefficients>("b") +
                " >= 0: the target w_tt = a w_ss + b w_t + cbar w has no damping and does not decay");
  if (target.cbar >= 0.0)
    w.push_back(member_name<ObserverTarget>("cbar") +
                " >= 0: the target's constant mode does not decay (eigenvalue >= 0); choose cbar < 0");
  return w;
}

// The design `d` ended with `status` and `message`, its time since t0.
ObserverDesign failed(ObserverDesign& d, Status status, std::string message, detail::Clock::time_point t0) {
  d.status = status;
  d.message = std::move(message);
  d.wall_time_s = detail::seconds_since(t0);
  return std::move(d);
}

// Every gain value (k00, k01 and the nodes' k10, k11) a finite number.
bool gains_finite(const ObserverDesign& d) {
  return std::isfinite(d.k00) && std::isfinite(d.k01) && all_finite(d.k10.values) && all_finite(d.k11.values);
}

std::string parameters(const ObserverTarget& t) {
  std::ostringstream os;
  os.precision(6);
  os << "the observer target cbar = " << t.cbar << ", theta = " << t.theta << ", C0 = " << t.C0
     << ", C1 = " << t.C1;
  return os.str();
}
}  // namespace

void ObserverDesignOptions::validate(const std::string& prefix) const {
  check_fields(*this, fields(), prefix);
  kernel.validate(field_name(prefix, "kernel"));
  fredholm.validate(field_name(prefix, "fredholm"));
}

ObserverDesign design_observer(const PlantCoefficients& plant, const ObserverTarget& target,
                               const ObserverDesignOptions& o, const ReactionProfile& c) {
  plant.validate("plant");
  target.validate("target");
  o.validate("options");
  const auto t0 = detail::Clock::now();
  ObserverDesign d;
  d.variant = o.variant;
  d.plant = plant;
  d.target = target;
  d.reaction = c;
  d.warnings = design_warnings(plant, target);
  d.predicted_decay_rate = predicted_decay_rate(plant.a, plant.b, target.cbar, plant.l);

  d.kernels = kernels_for(plant, target, o, c);
  const auto t1 = detail::Clock::now();
  d.kernel_time_s = std::chrono::duration<double>(t1 - t0).count();
  if (!d.kernels.ok()) {
    d.status = Status::kernel_failed;
    const auto& s1 = d.kernels.k1.solution().summary();
    const auto& s0 = d.kernels.k0.solution().summary();
    d.message = "kernel solve failed: " + (s1.status != Status::success ? s1.message : s0.message);
    d.wall_time_s = d.kernel_time_s;
    return d;
  }
  d.k00 = d.kernels.k00;
  d.k01 = d.kernels.k01;
  const TriangleKernel& k0 = d.kernels.k0;
  const TriangleKernel& k1 = d.kernels.k1;
  // The operator keeps its own (shared) copies of the kernels: it outlives this scope.
  auto op =
      std::make_shared<FredholmOperator>([k0](double s, double z) { return k0(s, z); },
                                         [k1](double s, double z) { return k1(s, z); }, plant.l, o.fredholm);
  d.condition_number = op->summary().condition_number;
  if (!op->ok())
    return failed(d, Status::transform_failed,
                  "the transformation I - K cannot be inverted (" + op->summary().message + ") for " +
                      parameters(target) + "; change the design parameters",
                  t0);
  const double a = plant.a, l = plant.l;
  const bool corrected = o.variant == ObserverVariant::corrected;
  const double k00 = corrected ? d.k00 : 0.0, k01 = corrected ? d.k01 : 0.0;
  const auto f10 = [&](double s) {
    const KernelDerivatives v = k0.at(s, 0.0);
    return -a * v.kz - a * k00 * v.k;
  };
  const auto f11 = [&](double s) {
    const KernelDerivatives v = k1.at(s, l);
    return a * v.kz + a * k01 * v.k;
  };
  d.k10 = op->solve(f10);
  d.k11 = op->solve(f11);
  d.residual = std::max(d.k10.residual, d.k11.residual);
  if (!gains_finite(d))  // no success with a gain that is not a number
    return failed(d, Status::not_finite,
                  "the observer gains are not finite (k00 = " + format_number(d.k00) +
                      ", k01 = " + format_number(d.k01) +
                      "): the plant's coefficients are out of double range for this design",
                  t0);
  if (o.gains_tolerance > 0) {  // 0 = no check: the residual (about half a design's time) is not computed
    const std::vector<double> eq = op->equation_residuals({&d.k10, &d.k11}, {f10, f11});
    d.equation_residual = std::max(eq[0], eq[1]);
  }
  if (o.gains_tolerance > 0 && !(d.equation_residual <= o.gains_tolerance)) {
    const std::string nodes = member_name<FredholmOptions>("nodes");
    return failed(d, Status::inaccurate,
                  "the gains solve their integral equations only to " + format_number(d.equation_residual) +
                      " (" + member_name<ObserverDesignOptions>("gains_tolerance") + " = " +
                      format_number(o.gains_tolerance) + ", " + nodes + " = " +
                      std::to_string(op->nodes().size()) + "); raise " + nodes,
                  t0);
  }
  d.transform = op;
  d.status = Status::success;
  const auto t2 = detail::Clock::now();
  d.gains_time_s = std::chrono::duration<double>(t2 - t1).count();
  d.wall_time_s = std::chrono::duration<double>(t2 - t0).count();
  return d;
}

}  // namespace hyperarm
