#include "hyperarm/verification.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>

#include "hyperarm/closed_loop.hpp"
#include "hyperarm/fredholm.hpp"
#include "hyperarm/goursat.hpp"
#include "hyperarm/manufactured.hpp"
#include "hyperarm/modal.hpp"
#include "hyperarm/observer.hpp"
#include "hyperarm/spectrum.hpp"
#include "hyperarm/tapered.hpp"
#include "hyperarm/tuning.hpp"

namespace hyperarm {
namespace {

VerificationStudy algebraic(std::string id, ConvergenceStudy st, double p) {
  VerificationStudy v;
  v.id = std::move(id);
  v.expected_order = p;
  const auto o = st.observed_orders();
  v.pass = !o.empty() && o.back() >= p - 0.1;
  char buf[96];
  std::snprintf(buf, sizeof buf, "observed order of the finest pair >= %.1f", p - 0.1);
  v.criterion = buf;
  v.study = std::move(st);
  return v;
}

VerificationStudy spectral(std::string id, ConvergenceStudy st, double threshold) {
  VerificationStudy v;
  v.id = std::move(id);
  v.threshold = threshold;
  const auto rows = st.rows();
  v.pass = !rows.empty() && rows.back().error <= threshold;
  char buf[96];
  std::snprintf(buf, sizeof buf, "error at the finest level <= %.0e", threshold);
  v.criterion = buf;
  v.study = std::move(st);
  return v;
}

GoursatProblem bessel(double lam, EdgeCondition edge) {
  GoursatProblem p;
  p.L = 1.0;
  p.edge = edge;
  p.lambda = Field2::constant(lam);
  p.h = Field1::affine(edge == EdgeCondition::neumann ? 0.5 : 0.0, -0.5 * lam);
  return p;
}

std::vector<int> levels(bool quick, std::vector<int> full, std::size_t keep) {
  if (quick && full.size() > keep) full.resize(keep);
  return full;
}

// The four kernel methods on manufactured solutions and on the Bessel closed form, both edges.
void goursat_studies(bool quick, std::vector<VerificationStudy>& out) {
  for (auto edge : {EdgeCondition::neumann, EdgeCondition::dirichlet}) {
    const std::string e = to_string(edge);
    const auto m = manufactured_goursat(edge);
    ConvergenceStudy mv("marching, manufactured (variable lambda, forcing, edge data), " + e +
                        ": max error of K");
    ConvergenceStudy md("marching, manufactured, " + e + ": max error of K_x, K_y");
    for (int M : levels(quick, {16, 32, 64, 128, 256, 512}, 3)) {
      auto s =
          solve_goursat(m.problem, {.method = GoursatMethod::marching, .grid = M, .estimate_error = false});
      double de = 0;
      mv.add(m.problem.L / M, M, max_error(s, m.exact, m.problem.L, 40, &de));
      md.add(m.problem.L / M, M, de);
    }
    out.push_back(algebraic("marching_manufactured_" + e, mv, 2));
    out.push_back(algebraic("marching_derivatives_" + e, md, 2));
    ConvergenceStudy sp("sparse (UMFPACK), manufactured, " + e + ": max error of K");
    for (int M : levels(quick, {16, 32, 64, 128, 256}, 3)) {
      auto s =
          solve_goursat(m.problem, {.method = GoursatMethod::sparse, .grid = M, .estimate_error = false});
      sp.add(m.problem.L / M, M, max_error(s, m.exact, m.problem.L));
    }
    out.push_back(algebraic("sparse_manufactured_" + e, sp, 2));
    const auto m3 = manufactured_goursat(edge, 1.3, 3.0);
    ConvergenceStudy ho("high_order, manufactured (3 lambda), " + e + ": N = degree n");
    for (int n : levels(quick, {4, 6, 8, 10, 12, 14, 16}, 5)) {
      auto s = solve_goursat(m3.problem, {.method = GoursatMethod::high_order, .degree = n});
      ho.add(1.0 / n, n, std::max(max_error(s, m3.exact, m3.problem.L), 1e-300));
    }
    out.push_back(spectral("high_order_manufactured_" + e, ho, 1e-12));
    for (double lam : {-10.0, 10.0}) {
      const auto p = bessel(lam, edge);
      auto ex = [&p](double x, double y) { return closed_form(p, x, y); };
      char id[64];
      ConvergenceStudy hb("high_order, Bessel closed form lambda = " + std::to_string(int(lam)) + ", " + e);
      for (int n : levels(quick, {6, 10, 14, 18}, 4)) {
        auto s = solve_goursat(p, {.method = GoursatMethod::high_order, .degree = n});
        hb.add(1.0 / n, n, std::max(max_error(s, ex, 1.0), 1e-300));
      }
      std::snprintf(id, sizeof id, "high_order_bessel_%s_lambda%+d", e.c_str(), int(lam));
      out.push_back(spectral(id, hb, 1e-12));
      if (quick) continue;
      ConvergenceStudy mb("marching, Bessel closed form lambda = " + std::to_string(int(lam)) + ", " + e);
      for (int M : {25, 50, 100, 200, 400}) {
        auto s = solve_goursat(p, {.method = GoursatMethod::marching, .grid = M, .estimate_error = false});
        mb.add(1.0 / M, M, max_error(s, ex, 1.0));
      }
      std::snprintf(id, sizeof id, "marching_bessel_%s_lambda%+d", e.c_str(), int(lam));
      out.push_back(algebraic(id, mb, 2));
    }
  }
}

// The exact method's closed form checked against its PDE by fourth-order differences.
void exact_residual_study(bool /*quick*/, std::vector<VerificationStudy>& out) {
  ConvergenceStudy ex(
      "exact (closed form, lambda = -10): PDE residual under 4th-order differences of step h");
  for (double d : {0.04, 0.02, 0.01, 0.005}) {
    double r = 0;
    for (auto [x, y] : {std::pair{0.6, 0.2}, std::pair{0.9, 0.5}, std::pair{0.8, 0.05}}) {
      auto K = [&](double a, double b) { return closed_form_Q(-10.0, a, b).K; };
      auto d2 = [&](double dx, double dy) {
        return (-K(x + 2 * dx, y + 2 * dy) + 16 * K(x + dx, y + dy) - 30 * K(x, y) + 16 * K(x - dx, y - dy) -
                K(x - 2 * dx, y - 2 * dy)) /
               (12 * d * d);
      };
      r = std::max(r, std::abs(d2(d, 0) - d2(0, d) + 10.0 * K(x, y)));
    }
    ex.add(d, 0, r);
  }
  out.push_back(algebraic("exact_pde_residual", ex, 4));
}

// The Fredholm rules on a manufactured equation whose kernel jumps on the diagonal.
void fredholm_studies(bool quick, std::vector<VerificationStudy>& out) {
  for (auto rule : {FredholmRule::gauss_legendre, FredholmRule::clenshaw_curtis, FredholmRule::trapezoid,
                    FredholmRule::naive}) {
    const bool spec = rule == FredholmRule::gauss_legendre || rule == FredholmRule::clenshaw_curtis;
    ConvergenceStudy st("Fredholm, manufactured with a diagonal jump, rule " + to_string(rule) +
                        ": max nodal error");
    const std::vector<int> ns = spec ? levels(quick, {4, 8, 12, 16, 24, 32, 48, 64}, 4)
                                     : levels(quick, {16, 32, 64, 128, 256, 512}, 4);
    for (int n : ns) {
      const ManufacturedFredholm mf;
      FredholmOperator op([&](double s, double z) { return mf.lower(s, z); },
                          [&](double s, double z) { return mf.upper(s, z); }, mf.l,
                          {.rule = rule, .nodes = n});
      auto g = op.solve([&](double s) { return mf.rhs(s); });
      double e = 0;
      for (std::size_t i = 0; i < g.nodes.size(); ++i)
        e = std::max(e, std::abs(g.values[i] - mf.solution(g.nodes[i])));
      st.add(mf.l / n, n, std::max(e, 1e-300));
    }
    if (spec)
      out.push_back(spectral("fredholm_" + to_string(rule), st, 1e-12));
    else
      out.push_back(algebraic("fredholm_" + to_string(rule), st, rule == FredholmRule::trapezoid ? 2 : 1));
  }
}

// An observer design's error spectrum against its target, both discretisations.
void spectrum_studies(bool quick, std::vector<VerificationStudy>& out) {
  PlantCoefficients p{.a = 2.5, .b = -0.3, .c = -1.0, .d = 0.7, .l = 1.7};
  ObserverTarget t{.cbar = -1.5, .theta = 0.2, .C0 = 0.4, .C1 = -0.3};
  const auto d = design_observer(p, t);
  const auto target = slowest_modes(target_spectrum(p.a, p.b, t.cbar, p.l, 40), 5);
  auto five = [&](const SpectrumResult& s) {
    const auto ev = slowest_modes(s.eigenvalues, 5);
    double e = 0;
    for (int k = 0; k < 5; ++k) e = std::max(e, std::abs(ev[k] - target[k]) / std::abs(target[k]));
    return e;
  };
  ConvergenceStudy fd("observer error spectrum vs target (5 slowest modes), finite differences");
  for (int N : levels(quick, {50, 100, 200, 400}, 3))
    fd.add(p.l / N, N, five(error_system_spectrum(d, {.N = N})));
  out.push_back(algebraic("spectrum_finite_difference", fd, 2));
  ConvergenceStudy co("observer error spectrum vs target (5 slowest modes), collocation: N = degree");
  for (int N : {8, 12, 16, 24}) {
    co.add(1.0 / N, N,
           std::max(five(error_system_spectrum(d, {.discretisation = Discretisation::collocation, .N = N})),
                    1e-300));
  }
  out.push_back(spectral("spectrum_collocation", co, 1e-10));
}

// The plant integrator on a manufactured solution, in space and in time.
void plant_studies(bool quick, std::vector<VerificationStudy>& out) {
  const ManufacturedPlant m;
  auto err = [&](int N, double dt) {
    auto run = simulate_plant(
        m.plant, N, 1.0, dt, [&](double s) { return m.q(0, s); }, [&](double s) { return m.qt(0, s); },
        [&](double t) { return m.torque(t); }, [&](double t, double s) { return m.source(t, s); });
    double e = 0;
    for (int j = 0; j <= N; ++j) e = std::max(e, std::abs(run.q[j] - m.q(1.0, j * m.plant.l / N)));
    return e;
  };
  ConvergenceStudy sp("plant, manufactured, Crank-Nicolson: space (dt = 1e-4)");
  for (int N : levels(quick, {8, 16, 32, 64, 128}, 3)) sp.add(m.plant.l / N, N, err(N, quick ? 2e-4 : 1e-4));
  out.push_back(algebraic("plant_space", sp, 2));
  ConvergenceStudy tm("plant, manufactured, Crank-Nicolson: time (N = 512), h = dt");
  for (double dt : {0.04, 0.02, 0.01}) tm.add(dt, 0, err(512, dt));
  out.push_back(algebraic("plant_time", tm, 2));
}

// The tuning objective (tracking ISE + effort + observer ISE at the default weights; the default
// design, initial shape 0.1 + 0.2 s^2, tip reference 0.2, 10 s). In time: Crank–Nicolson against
// the exact scheme on the same space (order 2). In space, exact in time, by self-convergence
// |J_N - J_2N|: the data are not compatible with the boundary conditions at t = 0 (the observer
// starts at zero, the torque does not), so both spaces converge algebraically (order 2 for finite
// differences, about 3 for the spectral loop), not exponentially.
void objective_studies(bool quick, std::vector<VerificationStudy>& out) {
  auto J = [](SpaceScheme space, int N, TimeScheme scheme, double dt) {
    TuningSpec ts;
    ts.base = default_scenario();
    ts.base.space = space;
    ts.N = N;
    ts.simulation.scheme = scheme;
    ts.simulation.dt = dt;
    return evaluate_design(ts, ts.base).objective;
  };
  const double exact = J(SpaceScheme::spectral, 12, TimeScheme::exact, 0.02);
  ConvergenceStudy tm("tuning objective, spectral degree 12: Crank-Nicolson against exact in time, h = dt");
  for (double dt : quick ? std::vector<double>{0.04, 0.02, 0.01} : std::vector<double>{0.04, 0.02, 0.01, 0.005})
    tm.add(dt, 0, std::abs(J(SpaceScheme::spectral, 12, TimeScheme::crank_nicolson, dt) - exact));
  out.push_back(algebraic("objective_time", tm, 2));
  for (SpaceScheme space : {SpaceScheme::finite_difference, SpaceScheme::spectral}) {
    const std::vector<int> Ns = space == SpaceScheme::spectral ? levels(quick, {8, 16, 32, 64}, 3)
                                                               : levels(quick, {16, 32, 64, 128}, 3);
    ConvergenceStudy st("tuning objective, exact in time, " + to_string(space) + ": |J_N - J_2N|, h = 1/N");
    double prev = J(space, Ns[0], TimeScheme::exact, 0.02);
    for (std::size_t k = 1; k < Ns.size(); ++k) {
      const double next = J(space, Ns[k], TimeScheme::exact, 0.02);
      st.add(1.0 / Ns[k - 1], Ns[k - 1], std::abs(next - prev));
      prev = next;
    }
    out.push_back(algebraic("objective_space_" + to_string(space), st, 2));
  }
  // The modal costs (modal.hpp): the truncated sums by self-convergence (order 3: the incompatible
  // data's coefficients fall like n^-2), the extrapolated value (Richardson over N, N/2, N/4)
  // against the most resolved one, and the spectral loop, exact in time, converging to it.
  auto Jm = [](int no, bool extrapolate) {
    SegmentSpec s = default_scenario();
    const ModalCosts m = modal_costs(ClosedLoop(s), 10.0,
                                     {.observer_modes = no, .controller_modes = 2 * no, .estimate_error = extrapolate});
    const TuningWeights w;
    return w.tracking * m.ise + w.effort * m.effort + w.observer * m.observer_ise;
  };
  const std::vector<int> modes = levels(quick, {8, 16, 32, 64, 128}, 4);
  ConvergenceStudy ms("tuning objective, modal (no extrapolation): |J_N - J_2N|, N_o = N, N_c = 2N, h = 1/N");
  double prev = Jm(modes[0], false);
  for (std::size_t k = 1; k < modes.size(); ++k) {
    const double next = Jm(modes[k], false);
    ms.add(1.0 / modes[k - 1], modes[k - 1], std::abs(next - prev));
    prev = next;
  }
  out.push_back(algebraic("objective_modal", ms, 3));
  const double best = Jm(128, true);
  ConvergenceStudy me("tuning objective, modal, extrapolated: |J_N - J(N_o = 128, extrapolated)|, h = 1/N");
  for (int no : levels(quick, {8, 16, 24, 32}, 4)) me.add(1.0 / no, no, std::abs(Jm(no, true) - best));
  out.push_back(spectral("objective_modal_extrapolated", me, 1e-6 * best));
  ConvergenceStudy mv("tuning objective, spectral loop exact in time against the modal value: |J_N - J_modal|");
  for (int N : levels(quick, {8, 16, 32, 64}, 3)) mv.add(1.0 / N, N, std::abs(J(SpaceScheme::spectral, N, TimeScheme::exact, 0.02) - best));
  out.push_back(algebraic("objective_spectral_to_modal", mv, 2.5));
  // Finite differences, exact in time: second order for the tracking and observer costs; the
  // torque's (a trace of a travelling kink) converges more slowly (1.9, 1.9, 1.7 measured from
  // N = 32 to 256), so the sum is checked at 1.8.
  ConvergenceStudy mf("tuning objective, finite differences exact in time against the modal value: |J_N - J_modal|");
  for (int N : levels(quick, {16, 32, 64, 128}, 3))
    mf.add(1.0 / N, N, std::abs(J(SpaceScheme::finite_difference, N, TimeScheme::exact, 0.02) - best));
  out.push_back(algebraic("objective_finite_difference_to_modal", mf, 1.8));
}

// The largest distance of a target's slow modes (|lambda| <= 10) from the nearest computed eigenvalue.
double slow_mode_error(const std::vector<std::complex<double>>& computed,
                       const std::vector<std::complex<double>>& target) {
  double worst = 0.0;
  for (const auto& t : target) {
    if (std::abs(t) > 10.0) continue;
    double best = INFINITY;
    for (const auto& c : computed) best = std::min(best, std::abs(c - t));
    worst = std::max(worst, best);
  }
  return worst;
}

// Tapered segments (MATH.md §12): the Robin-edge Goursat problem, the tapered plant on a manufactured
// solution, and the proof of the cone's design (radius ratio 0.5) on both discretisations.
void tapered_studies(bool quick, std::vector<VerificationStudy>& out) {
  const ManufacturedGoursat mg = manufactured_goursat(EdgeCondition::neumann, 1.3, 1.0, -1.7);
  ConvergenceStudy rm("Goursat, Robin edge (beta = -1.7), manufactured: marching");
  for (int M : levels(quick, {16, 32, 64, 128}, 3))
    rm.add(mg.problem.L / M, M,
           max_error(solve_goursat(mg.problem, {.method = GoursatMethod::marching, .grid = M}), mg.exact,
                     mg.problem.L));
  out.push_back(algebraic("tapered_robin_marching", rm, 2));
  ConvergenceStudy rh("Goursat, Robin edge (beta = -1.7), manufactured: high_order, h = 1/degree");
  for (int n : {6, 10, 14, 18})
    rh.add(1.0 / n, n,
           std::max(max_error(solve_goursat(mg.problem, {.degree = n}), mg.exact, mg.problem.L), 1e-300));
  out.push_back(spectral("tapered_robin_high_order", rh, 1e-12));
  const ManufacturedTaperedPlant m;
  const PlantCoefficients& p = m.base.plant;
  auto err = [&m](int N, double dt) { return m.error(N, dt); };
  ConvergenceStudy sp("tapered plant, manufactured, conservative finite differences: space (dt = 1e-4)");
  for (int N : levels(quick, {8, 16, 32, 64, 128}, 3)) sp.add(p.l / N, N, err(N, quick ? 2e-4 : 1e-4));
  out.push_back(algebraic("tapered_plant_space", sp, 2));
  ConvergenceStudy tm("tapered plant, manufactured, Crank-Nicolson: time (N = 512), h = dt");
  for (double dt : {0.04, 0.02, 0.01}) tm.add(dt, 0, err(512, dt));
  out.push_back(algebraic("tapered_plant_time", tm, 2));
  auto spec = [](SpaceScheme space, int N) {
    SegmentSpec s = default_scenario();
    s.taper = Taper{};
    s.taper.law = TaperLaw::cone;
    s.taper.radius_ratio = 0.5;
    s.space = space;
    s.N = N;
    return s;
  };
  const auto target = closed_loop_target(spec(SpaceScheme::spectral, 8), 8);
  auto loop_error = [&](SpaceScheme space, int N) {
    const ClosedLoop loop(spec(space, N));
    return loop.ok() ? slow_mode_error(closed_loop_spectrum(loop, {.modes = 0}).eigenvalues, target)
                     : INFINITY;
  };
  ConvergenceStudy fd("tapered cone (0.5): closed-loop slow modes vs the targets, finite differences");
  for (int N : levels(quick, {32, 64, 128}, 3))
    fd.add(1.0 / N, N, loop_error(SpaceScheme::finite_difference, N));
  out.push_back(algebraic("tapered_spectrum_finite_difference", fd, 2));
  ConvergenceStudy sg("tapered cone (0.5): closed-loop slow modes vs the targets, spectral loop: N = degree");
  for (int N : {8, 12, 16, 24}) sg.add(1.0 / N, N, std::max(loop_error(SpaceScheme::spectral, N), 1e-300));
  out.push_back(spectral("tapered_spectrum_spectral", sg, 1e-10));
  // A table of samples of smooth profiles: the least-squares fits, and the travel time with them,
  // converge spectrally in the number of samples.
  const auto e = [](double x) { return std::exp(0.7 * x); };
  const auto i = [](double x) { return 1.0 / (1.0 + 0.3 * x); };
  Taper smooth;
  smooth.stiffness_fn = [&](double s) { return e(s / p.l); };  // the functions take s, the table s / l
  smooth.inertia_fn = [&](double s) { return i(s / p.l); };
  const double L = liouville_map(p, smooth).L;
  ConvergenceStudy tb(
      "tapered table of n equispaced samples of exp(0.7 x), 1/(1 + 0.3 x): |sigma(l) - exact|, h = 1/n");
  for (int n : {5, 9, 17, 33}) {
    const LiouvilleMap map = liouville_map(p, sampled_taper(n, e, i));
    tb.add(1.0 / n, n, map.ok() ? std::max(std::abs(map.L - L), 1e-300) : INFINITY);
  }
  out.push_back(spectral("tapered_table_samples", tb, 1e-12));
}

}  // namespace

std::vector<VerificationStudy> run_verification(bool quick) {
  std::vector<VerificationStudy> out;
  goursat_studies(quick, out);
  exact_residual_study(quick, out);
  fredholm_studies(quick, out);
  spectrum_studies(quick, out);
  plant_studies(quick, out);
  objective_studies(quick, out);
  tapered_studies(quick, out);
  return out;
}

}  // namespace hyperarm
