// The exported controller on the planar rod (export.hpp, run_controller_on_rod).
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/timer.hpp"
#include "hyperarm/export.hpp"

namespace hyperarm {

RodControllerRun run_controller_on_rod(const DiscreteController& c, const Rod& rod, RodState x, double t_end,
                                       int substeps, double angle_limit) {
  if (!c.ok())
    throw std::invalid_argument("run_controller_on_rod: the controller was not exported: " + c.message);
  if (!(t_end > 0.0) || !std::isfinite(t_end))
    throw std::invalid_argument("run_controller_on_rod: t_end must be positive and finite, got " +
                                format_number(t_end));
  if (substeps < 1) throw std::invalid_argument("run_controller_on_rod: substeps must be >= 1");
  if (x.u.size() != rod.size() || x.v.size() != rod.size())
    throw std::invalid_argument("run_controller_on_rod: the state is not this rod's (size " +
                                std::to_string(x.u.size()) + ", the rod's " + std::to_string(rod.size()) +
                                ")");
  return detail::timed([&] {
    RodControllerRun r;
    r.tip_reference = c.u_ref(1);
    ControllerState law(c);
    RodStepper stepper(rod);
    const double T = c.options.sample_period, dt = T / substeps;
    const long long samples = static_cast<long long>(std::floor(t_end / T + 1e-9)) + 1;
    double held = 0.0, previous_tip = NAN;
    for (long long k = 0; k < samples; ++k) {
      const double tip = rod.tip_angle(x, held), base = rod.base_angle(x);
      const double u[3] = {base, tip, std::isnan(previous_tip) ? 0.0 : (tip - previous_tip) / T};
      previous_tip = tip;
      r.t.push_back(x.t);
      r.tip.push_back(tip);
      r.base.push_back(base);
      r.largest_angle = std::max({r.largest_angle, std::abs(tip), std::abs(base)});
      if (!(std::abs(tip) <= angle_limit) || !(std::abs(base) <= angle_limit)) {
        r.status = Status::diverged;
        r.message =
            "the rod's end angle passed " + format_number(angle_limit) + " rad at t = " + format_number(x.t);
        r.tau.push_back(held);
        return r;
      }
      held = law.step(u);
      r.tau.push_back(held);
      if (k + 1 == samples) break;
      for (int i = 0; i < substeps; ++i) {
        const RodStepResult s = stepper.step(x, dt, held);
        if (!s.ok()) {
          r.status = Status::diverged;
          r.message = "at t = " + format_number(x.t) + ": " + s.message;
          return r;
        }
      }
    }
    r.final_tip_error = std::abs(r.tip.back() - r.tip_reference);
    r.status = Status::success;
    return r;
  });
}

}  // namespace hyperarm
