/// @file
/// hyperarm/modal.hpp — the nominal closed loop in closed form: its costs without a time step and
/// without a spatial grid (MATH.md §10).
///
/// When the plant is the model, the sensing continuous and noise-free, the torque unsaturated and
/// the law backstepping without a damper, the two transformations turn the loop into its targets:
///   observer error  w~ = (I - K) q~:        w~_tt = a w~_ss + b w~_t + cbar w~,     Neumann at 0, l
///   controller      w  = (I - K_kappa) e:    w_tt  = a w_ss  + b w_t  + cbar_c w,   w_s(0) = 0,
///                                            w_s(l) = -F[q~]  (output feedback; 0 for state feedback)
/// with e = q - q^r and F[g] = kappa(l,l) g(l) + int kappa_s(l,z) g(z) dz the law's functional. The
/// observer target is a sum of cosine modes alpha_m(t) phi_m(s), each alpha_m a pair of exponentials
/// e^{lambda_m± t}; mapped back, q~ = sum alpha_m psi_m with psi_m = (I - K)^{-1} phi_m (one Fredholm
/// factorisation on Gauss–Legendre nodes). Each observer mode drives the controller target through
/// its boundary; that response is in closed form: alpha_m(t) Z_m(s), Z_m = cosh(p_m s) / (p_m sinh(p_m l)),
/// and mapped back (I + L_kappa) Z_m = Z_m(0) cosh(r_m s) — the Volterra transform carries a solution
/// of the target's ODE to the plant's with the same value at s = 0. What is left of the controller
/// target has homogeneous Neumann conditions: cosine modes beta_n(t), mapped back to
/// chi_n(s) = phi_n(0) cos(k_n s), k_n^2 = (n pi / l)^2 + (c - cbar_c) / a. So
///   e(t, s) = sum_m alpha_m(t) y_m(s) + sum_n beta_n(t) chi_n(s),     tau - tau_r = e_s(t, l) / d,
/// and every cost is a quadratic form in the modes' exponentials, integrated over [0, T] in closed
/// form; the Gram matrices of cos/cosh are closed forms too, except that of psi_m (quadrature).
///
/// The observer side needs one factorisation of I - K (Gauss–Legendre, max(16, gram_modes + 12)
/// nodes): the smooth parts ((I - K) q~0, and the coupling F[psi_m] = kappa(l,l) phi_m(l) + <g, phi_m>
/// with g the solution of one adjoint Fredholm equation) interpolated from its nodes, and the Gram
/// matrix of the psi_m, I + E with E the matrix of a continuous kernel, on its first gram_modes modes.
///
/// Only the truncation to N_o observer and N_c controller modes is left. The data need not be
/// compatible with the boundary conditions (a kink travels): the coefficients then fall like n^-2 and
/// the truncated costs converge like N^-3, with a regular expansion (verification/: observed 3.03-3.12).
/// So the costs are taken at (N_o, N_c), (N_o/2, N_c/2), (N_o/4, N_c/4) and extrapolated (Richardson:
/// N^-3, then N^-4). The error estimate is the change of the once-extrapolated value from N/2 to N:
/// conservative (over random designs never below the error, typically 10-1000 times above it). On
/// the command line's default objective at N_o = 32, N_c = 64 the error is within 1e-6 and inside the
/// estimate (tests/test_modal.cpp checks it; verification/ measures it; bench_tuning's
/// BM_DefaultObjective times an evaluation).
///
/// A closed form divides by the gap between two exponents: a mode at critical damping, or an observer
/// eigenvalue equal to a controller eigenvalue (cbar - cbar_c = a (m^2 - k^2) (pi/l)^2). Such loops
/// (to 1e-8 relative, and 1e-6 / l^2 in p_m^2) are refused as not_applicable; so is what the
/// targets do not describe.
///
/// Example (examples/headers/modal.cpp, compiled and run by the tests):
/// @code
///   hyperarm::SegmentSpec spec;  // the default segment under output feedback
///   spec.initial_shape = [](double s) { return 0.1 + 0.2 * s * s; };
///   hyperarm::ClosedLoop loop(spec);                        // the designs (its grid is not used)
///   hyperarm::ModalCosts m = hyperarm::modal_costs(loop, 10.0);
///   if (!m.ok()) throw std::runtime_error(m.message);      // e.g. not_applicable: why
///   double ise = m.ise, bound = m.ise_error;                // int ||q - q^r||^2 dt and its error
/// @endcode
#pragma once

#include <string>

#include "hyperarm/closed_loop.hpp"

namespace hyperarm {

/// The modal tuning costs' truncations, projections and error estimate (MATH.md §10).
struct ModalOptions {
  int observer_modes = 32;    ///< cosine modes of the observer target
  int controller_modes = 64;  ///< free cosine modes of the controller target
  /// The Gram matrix of the mapped-back observer modes psi_m is I + E with E the matrix of a
  /// continuous kernel: its first gram_modes x gram_modes entries (from a Fredholm solve on
  /// max(16, gram_modes + 12) nodes) carry it to ~1e-10, the identity the rest.
  int gram_modes = 12;
  /// The defaults N_o + 16 and N_c + 8 resolve the highest mode to machine precision.
  int observer_nodes = 0;
  int controller_nodes = 0;
  /// The costs also on N/2 and N/4 modes: extrapolated, with the change of the once-extrapolated
  /// value as the estimate. false: the plain truncated sums at (N_o, N_c), no estimate (errors -1).
  bool estimate_error = true;
  double tau_interval = 0.05;  ///< as the recorded rows of simulate()

  /// The fields (fields.hpp) and the type's name.
  static const FieldTable<ModalOptions>& fields() {
    using S = ModalOptions;
    static const FieldTable<S> table = {
        field("observer_modes", &S::observer_modes, Range::count(2, 4096), "",
              "modal costs: observer target modes N_o (with N_o/2, N_o/4 for the extrapolation)"),
        field("controller_modes", &S::controller_modes, Range::count(2, 4096), "",
              "modal costs: free controller target modes N_c"),
        field("gram_modes", &S::gram_modes, Range::count(1, 256), "", "modes of the Gram matrix's continuous part E")
            .library(),
        field("observer_nodes", &S::observer_nodes, Range::count(0, 8192), "",
              "Gauss-Legendre nodes of the observer's projections (0 = N_o + 16)")
            .library(),
        field("controller_nodes", &S::controller_nodes, Range::count(0, 8192), "",
              "Gauss-Legendre nodes of the controller's projections (0 = N_c + 8)")
            .library(),
        field("estimate_error", &S::estimate_error, "", "extrapolate over N/2, N/4 and estimate the error")
            .library(),
        field("tau_interval", &S::tau_interval, Range::positive(), "s",
              "spacing of the samples of tau for max |tau|")
            .library(),
    };
    return table;
  }
  static constexpr const char* type_name = "ModalOptions";  ///< as messages name the type
  /// Throws FieldError naming "<prefix>.<field>" ("modal.observer_modes must be ...").
  void validate(const std::string& prefix = "modal") const;
};

/// The weights of the closed-loop cost's terms.
struct TuningWeights {
  double tracking = 1.0;  ///< of int ||q - q^r||^2 dt
  double effort = 0.01;   ///< of r int tau^2 dt
  double observer = 0.1;  ///< of int ||q~||^2 dt
  double noise = 0.0;     ///< of ||k10||_2 + ||k11||_2 + |kappa(l,l)| + ||kappa_s(l,.)||_2

  /// The fields (fields.hpp) and the type's name.
  static const FieldTable<TuningWeights>& fields() {
    using S = TuningWeights;
    constexpr Range weight = Range::nonnegative();
    static const FieldTable<S> table = {
        field("tracking", &S::tracking, weight, "1/(rad^2 m s)", "weight of int ||q - q^r||^2"),
        field("effort", &S::effort, weight, "1/(N^2 m^2 s)", "weight r of int tau^2"),
        field("observer", &S::observer, weight, "1/(rad^2 m s)", "weight of int ||q~||^2"),
        field("noise", &S::noise, weight, "", "weight of the gain norms"),
    };
    return table;
  }
  static constexpr const char* type_name = "TuningWeights";  ///< as messages name the type
};

/// The tuning costs of a nominal loop from its targets' modes, with their error estimates.
/// Its outcome (status.hpp): success, not_applicable (the message says why) or failed; its time is the evaluation's.
struct ModalCosts : Outcome {
  double ise = 0;
  double effort = 0;
  double observer_ise = 0;
  double final_error = 0;
  /// A sum at one time converges like 1/N only (a kink reaches the tip), so where the largest |tau|
  /// is not at t = 0 this is the one result not to the costs' accuracy.
  double max_abs_tau = 0;
  /// Where the three truncations are not yet in the asymptotic range (their differences' ratio
  /// outside [5, 12]), the cost is the plain sum at (N_o, N_c) and this its change from (N_o/2, N_c/2).
  double ise_error = -1;
  double effort_error = -1;
  double observer_error = -1;
  double spectral_abscissa = 0;
  int observer_modes = 0;
  int controller_modes = 0;
  /// The members above, described (members.hpp).
  static constexpr auto members() {
    using R = ModalCosts;
    return std::tuple{
      member("ise", &R::ise, "", "int_0^T ||q - q^r||^2 dt"),
      member("effort", &R::effort, "", "int_0^T tau^2 dt"),
      member("observer_ise", &R::observer_ise, "", "int_0^T ||q~||^2 dt"),
      member("final_error", &R::final_error, "", "||q - q^r|| at T"),
      member("max_abs_tau", &R::max_abs_tau, "", "max |tau|: tau(0) from the initial state, then the modal sum sampled every tau_interval"),
      member("ise_error", &R::ise_error, "", "ise's error estimate: |R1(N) - R1(N/2)|, R1 the once-extrapolated value (estimate_error and N_o, N_c >= 8; else -1: the costs are then the plain sums)"),
      member("effort_error", &R::effort_error, "", "effort's error estimate (as ise_error)"),
      member("observer_error", &R::observer_error, "", "observer_ise's error estimate (as ise_error)"),
      member("spectral_abscissa", &R::spectral_abscissa, "1/s", "of the loop: max Re over both targets' spectra (exact)"),
      member("observer_modes", &R::observer_modes, "", "N_o used"),
      member("controller_modes", &R::controller_modes, "", "N_c used")};
  }
};

/// Why the modal solution does not describe this loop ("" when it does): a simulated plant other
/// than the model, noisy, sampled or saturated sensing and actuation, a law without the backstepping
/// target (paper, none) or with a damper, the observer's paper variant or its damper, numerical
/// viscosity (a property of the semi-discrete loop).
std::string modal_inapplicability(const SegmentSpec& spec);

/// The scheme of a tuning cost for `requested`: auto takes modal when it applies (saying so), else
/// what simulate() would choose (choose_scheme); modal stays modal (modal_costs then says why not).
SchemeChoice choose_cost_scheme(const ClosedLoop& loop, TimeScheme requested);

/// The costs of loop over [0, t_end] from its initial state (initial_shape, initial_guess, at rest),
/// from the modal solution. status not_applicable when modal_inapplicability is not empty, or when a
/// mode is (to 1e-8) critically damped or an observer mode resonates with a controller mode (the
/// closed forms divide by the gap); failed when a result is not finite. Throws std::invalid_argument
/// for bad options or t_end <= 0, std::logic_error when !loop.ok().
ModalCosts modal_costs(const ClosedLoop& loop, double t_end, const ModalOptions& options = {});

}  // namespace hyperarm
