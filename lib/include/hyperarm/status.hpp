/// @file
/// hyperarm/status.hpp — the one status vocabulary of every result in hyperarm.
///
/// Every result struct (a simulation, a spectrum, a design, a radius, ...) is an Outcome: a
/// `Status status`, a `std::string message`, the call's wall-clock time, and `ok()` as
/// `status == Status::success`; the result classes (Goursat solutions, Fredholm operators, closed
/// loops, time steppers) have the accessors status(), message(), ok(). Misuse (invalid input) is
/// not a status: it throws std::invalid_argument naming the field and the rule.
///
///   auto sim = hyperarm::simulate(loop, options);
///   if (!sim.ok()) std::cerr << hyperarm::to_string(sim.status) << ": " << sim.message << "\n";
#pragma once

#include <string>
#include <tuple>
#include <type_traits>

#include "hyperarm/members.hpp"
#include "hyperarm/names.hpp"

namespace hyperarm {

/// The outcome of every computation that can fail numerically (results carry it with a message).
enum class Status {
  not_computed,      ///< nothing was attempted; outputs are empty
  success,           ///< outputs hold the result; error estimates, residuals are meaningful
  singular,          ///< a linear system was singular to working precision; no outputs
  ill_conditioned,   ///< a condition estimate exceeded its limit; no outputs
  not_finite,        ///< NaN or Inf appeared in data or in the result; no outputs
  kernel_failed,     ///< a kernel solve inside a design failed (message says which and why)
  transform_failed,  ///< the Fredholm transform I - K could not be factored; no gains, ever
  diverged,          ///< a time integration produced a non-finite state (message says when)
  no_solution,       ///< the problem has no solution (e.g. no reachable reference through a tip angle)
  inaccurate,        ///< the solver's own error estimate exceeds the tolerance asked for (message: by how much)
  not_applicable,    ///< the method does not describe this problem (message says why); another one does
  failed,            ///< any other numerical failure (message says why)
  unverified,        ///< a tolerance was asked for but the result's error could not be estimated (message: why, what to change); outputs kept, not vouched for
};

/// The names of Status's values.
template <>
struct EnumNames<Status> {
  /// (value, name) pairs.
  static constexpr std::array table{
      std::pair{Status::not_computed, "not_computed"},
      std::pair{Status::success, "success"},
      std::pair{Status::singular, "singular"},
      std::pair{Status::ill_conditioned, "ill_conditioned"},
      std::pair{Status::not_finite, "not_finite"},
      std::pair{Status::kernel_failed, "kernel_failed"},
      std::pair{Status::transform_failed, "transform_failed"},
      std::pair{Status::diverged, "diverged"},
      std::pair{Status::no_solution, "no_solution"},
      std::pair{Status::inaccurate, "inaccurate"},
      std::pair{Status::not_applicable, "not_applicable"},
      std::pair{Status::failed, "failed"},
      std::pair{Status::unverified, "unverified"},
  };
};

/// The shared part of every result struct: how the computation went, why not, how long it took.
struct Outcome {
  Status status = Status::not_computed;
  std::string message;
  double wall_time_s = 0.0;
  [[nodiscard]] bool ok() const { return status == Status::success; }  ///< status == success
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    return std::tuple{member("status", &Outcome::status, "", "success, or what went wrong (the result's comment says which)"),
                      member("message", &Outcome::message, "", "why, when not ok; may hold a warning on success"),
                      member("wall_time_s", &Outcome::wall_time_s, "s", "the call's wall-clock time")};
  }
};

/// Calls f(m) for each described member m of R: an Outcome's status, message and wall time first,
/// then R's own (R::members()); nothing for a type that describes none.
template <class R, class F>
void for_each_member(F&& f) {
  const auto each = [&](const auto& tuple) { std::apply([&](const auto&... m) { (f(m), ...); }, tuple); };
  if constexpr (std::is_base_of_v<Outcome, R> && !std::is_same_v<R, Outcome>) {
    each(Outcome::members());
    if constexpr (!std::is_same_v<decltype(R::members()), decltype(Outcome::members())>) each(R::members());
  } else if constexpr (DescribedResult<R>) {
    each(R::members());
  }
}

}  // namespace hyperarm
