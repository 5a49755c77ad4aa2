// Convergence of the Fredholm solver on a manufactured problem with a diagonal jump, per rule,
// and of the observer gains against a fine reference. Tables to OUTDIR (default
// verification-results) and stdout.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "hyperarm/convergence.hpp"
#include "hyperarm/fredholm.hpp"
#include "hyperarm/observer.hpp"
#include "hyperarm/spectrum.hpp"

using namespace hyperarm;

namespace {
constexpr double al = 0.6, be = -0.4, ga = 0.35, de = 0.5, ka = 0.7, L = 1.3;
double lower(double s, double z) { return al * std::exp(be * (s - z)); }
double upper(double s, double z) { return ga * std::exp(de * (s + z)); }
double gstar(double s) { return std::exp(ka * s); }
double fstar(double s) {
  const double Kl = al * std::exp(be * s) * (std::exp((ka - be) * s) - 1.0) / (ka - be);
  const double Ku = ga * std::exp(de * s) * (std::exp((de + ka) * L) - std::exp((de + ka) * s)) / (de + ka);
  return gstar(s) - Kl - Ku;
}
std::string outdir = "verification-results";
void emit(const std::string& file, const std::string& text) {
  std::cout << text << "\n";
  std::ofstream(std::filesystem::path(outdir) / file) << text;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc > 1) outdir = argv[1];
  std::filesystem::create_directories(outdir);
  int failures = 0;
  struct R {
    FredholmRule rule;
    std::vector<int> ns;
    double expect;
  };
  for (const R& r : std::vector<R>{{FredholmRule::gauss_legendre, {4, 8, 12, 16, 24, 32, 48, 64}, 0},
                                   {FredholmRule::clenshaw_curtis, {4, 8, 12, 16, 24, 32, 48, 64}, 0},
                                   {FredholmRule::trapezoid, {8, 16, 32, 64, 128, 256, 512}, 2},
                                   {FredholmRule::naive, {8, 16, 32, 64, 128, 256, 512}, 1}}) {
    ConvergenceStudy st("Fredholm, manufactured with a diagonal jump (L = 1.3), rule " + to_string(r.rule) +
                        ": max error at the nodes");
    for (int n : r.ns) {
      FredholmOperator op(lower, upper, L, {.rule = r.rule, .nodes = n});
      auto g = op.solve(fstar);
      double e = 0;
      for (std::size_t i = 0; i < g.nodes.size(); ++i) e = std::max(e, std::abs(g.values[i] - gstar(g.nodes[i])));
      st.add(L / n, n, std::max(e, 1e-300));
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "# fitted order: %.3f\n", st.fitted_order());
    emit("fredholm_" + to_string(r.rule) + ".txt", "# " + st.name() + "\n" + st.table() + buf);
    const auto rows = st.rows();
    if (r.expect == 0 && rows.back().error > 1e-12) {
      std::cerr << "FAILED: " << to_string(r.rule) << " does not reach 1e-12 with 64 nodes\n";
      ++failures;
    }
    if (r.expect > 0 && std::abs(st.observed_orders().back() - r.expect) > 0.15) {
      std::cerr << "FAILED: " << to_string(r.rule) << " order " << st.observed_orders().back() << " != " << r.expect << "\n";
      ++failures;
    }
  }
  // Observer gains of the default scenario against a 64-node reference.
  {
    PlantCoefficients p{.a = 1.0, .b = -0.5, .c = 3.0, .d = 1.0, .l = 1.0};
    ObserverTarget t{.cbar = -2.0, .theta = 0.5, .C0 = 0.3, .C1 = -0.2};
    ObserverDesignOptions ro;
    ro.fredholm.nodes = 64;
    const auto ref = design_observer(p, t, ro);
    std::string text = "# observer gains k10, k11 (a = 1, b = -0.5, c = 3, cbar = -2, theta = 1/2, C0 = 0.3, C1 = -0.2):\n"
                       "# max |gain - reference(64 nodes)| over 101 points, Gauss-Legendre split rule\n"
                       "   nodes   max error    cond(I-K)\n";
    for (int n : {6, 8, 10, 12, 14, 16, 20, 24}) {
      ObserverDesignOptions o;
      o.fredholm.nodes = n;
      const auto d = design_observer(p, t, o);
      double e = 0;
      for (int i = 0; i <= 100; ++i) {
        const double s = i / 100.0;
        e = std::max({e, std::abs(d.k10(s) - ref.k10(s)), std::abs(d.k11(s) - ref.k11(s))});
      }
      char buf[96];
      std::snprintf(buf, sizeof buf, "%8d  %10.3e  %10.4f\n", n, e, d.condition_number);
      text += buf;
    }
    emit("observer_gains.txt", text);
  }
  // Spectral proof: five slowest modes vs target under refinement.
  {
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
    ConvergenceStudy fd("error-system spectrum, finite differences: max relative error of the 5 slowest modes "
                        "(a = 2.5, b = -0.3, c = -1, l = 1.7, cbar = -1.5, theta = 0.2, C0 = 0.4, C1 = -0.3)");
    for (int N : {50, 100, 200, 400, 800}) fd.add(p.l / N, N, five(error_system_spectrum(d, {.N = N})));
    ConvergenceStudy co("error-system spectrum, Chebyshev collocation, same design: N = degree");
    for (int N : {8, 12, 16, 24, 32}) {
      co.add(1.0 / N, N, std::max(five(error_system_spectrum(d, {.discretisation = Discretisation::collocation, .N = N})), 1e-300));
    }
    emit("spectrum_finite_difference.txt", "# " + fd.name() + "\n" + fd.table());
    emit("spectrum_collocation.txt", "# " + co.name() + "\n" + co.table());
    if (std::abs(fd.observed_orders().back() - 2.0) > 0.1) ++failures;
  }
  if (failures) std::cerr << failures << " verification check(s) failed\n";
  return failures ? 1 : 0;
}
