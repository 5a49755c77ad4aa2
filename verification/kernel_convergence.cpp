// Convergence studies of the four Goursat methods. Writes one table per method and problem
// (grid, h, max error, observed order) to OUTDIR (default: verification-results) and stdout.
//
//   kernel_convergence [OUTDIR]
//
// Problems: the manufactured solution (variable lambda, forcing, nonzero edge data; both edge
// conditions) and the Bessel closed forms (constant lambda of both signs). The exact method is
// verified by the residual of its PDE under fourth-order differences (order 4 -> its truncation).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "hyperarm/convergence.hpp"
#include "hyperarm/goursat.hpp"
#include "hyperarm/kernels.hpp"
#include "hyperarm/manufactured.hpp"

using namespace hyperarm;

namespace {
std::string outdir = "verification-results";

void emit(const std::string& file, const ConvergenceStudy& s, const std::string& note = {}) {
  std::string text = "# " + s.name() + "\n";
  if (!note.empty()) text += "# " + note + "\n";
  text += s.table();
  char buf[96];
  std::snprintf(buf, sizeof buf, "# fitted order: %.3f\n", s.fitted_order());
  text += buf;
  std::cout << text << "\n";
  std::ofstream(std::filesystem::path(outdir) / file) << text;
}

GoursatProblem bessel(double lam, EdgeCondition edge) {
  GoursatProblem p;
  p.L = 1.0;
  p.edge = edge;
  p.lambda = Field2::constant(lam);
  p.h = Field1::affine(edge == EdgeCondition::neumann ? 0.5 : 0.0, -0.5 * lam);
  return p;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc > 1) outdir = argv[1];
  std::filesystem::create_directories(outdir);
  int failures = 0;
  auto expect_order = [&](const ConvergenceStudy& s, double p) {
    const auto o = s.observed_orders();
    if (o.empty() || o.back() < p - 0.1) {
      std::cerr << "FAILED: " << s.name() << ": last observed order " << (o.empty() ? NAN : o.back()) << " < "
                << p - 0.1 << "\n";
      ++failures;
    }
  };

  for (auto edge : {EdgeCondition::neumann, EdgeCondition::dirichlet}) {
    const std::string e = to_string(edge);
    auto m = manufactured_goursat(edge);
    ConvergenceStudy march("marching, manufactured (variable lambda, forcing), " + e + " edge, L = 1.3");
    ConvergenceStudy marchd("marching derivatives K_x, K_y, manufactured, " + e + " edge");
    for (int M : {16, 32, 64, 128, 256, 512}) {
      auto s = solve_goursat(m.problem, {.method = GoursatMethod::marching, .grid = M, .estimate_error = false});
      double de = 0;
      march.add(m.problem.L / M, M, max_error(s, m.exact, m.problem.L, 40, &de));
      marchd.add(m.problem.L / M, M, de);
    }
    emit("marching_manufactured_" + e + ".txt", march);
    emit("marching_derivatives_manufactured_" + e + ".txt", marchd);
    expect_order(march, 2.0);
    expect_order(marchd, 2.0);

    ConvergenceStudy sparse("sparse (UMFPACK), manufactured, " + e + " edge, L = 1.3");
    for (int M : {16, 32, 64, 128, 256}) {
      auto s = solve_goursat(m.problem, {.method = GoursatMethod::sparse, .grid = M, .estimate_error = false});
      sparse.add(m.problem.L / M, M, max_error(s, m.exact, m.problem.L));
    }
    emit("sparse_manufactured_" + e + ".txt", sparse);
    expect_order(sparse, 2.0);

    auto m3 = manufactured_goursat(edge, 1.3, 3.0);
    ConvergenceStudy high("high_order, manufactured (lambda x3), " + e + " edge: N = degree n, h = 1/n");
    for (int n : {4, 6, 8, 10, 12, 14, 16, 20}) {
      auto s = solve_goursat(m3.problem, {.method = GoursatMethod::high_order, .degree = n});
      high.add(1.0 / n, n, std::max(max_error(s, m3.exact, m3.problem.L), 1e-300));
    }
    emit("high_order_manufactured_" + e + ".txt", high,
         "spectral: the 'order' column grows with n (faster than any power) until round-off");
    if (high.rows().back().error > 1e-12) {
      std::cerr << "FAILED: " << high.name() << ": error at n = 20 above 1e-12\n";
      ++failures;
    }

    for (double lam : {-10.0, 10.0}) {
      auto p = bessel(lam, edge);
      auto exact = [&p](double x, double y) { return closed_form(p, x, y); };
      char name[160];
      std::snprintf(name, sizeof name, "marching, Bessel closed form, lambda = %g, %s edge", lam, e.c_str());
      ConvergenceStudy mb(name);
      for (int M : {25, 50, 100, 200, 400}) {
        auto s = solve_goursat(p, {.method = GoursatMethod::marching, .grid = M, .estimate_error = false});
        mb.add(1.0 / M, M, max_error(s, exact, 1.0));
      }
      std::snprintf(name, sizeof name, "marching_bessel_%s_lambda%+g.txt", e.c_str(), lam);
      emit(name, mb);
      expect_order(mb, 2.0);
      std::snprintf(name, sizeof name, "high_order, Bessel closed form, lambda = %g, %s edge: N = n", lam, e.c_str());
      ConvergenceStudy hb(name);
      for (int n : {6, 8, 10, 12, 14, 16, 18}) {
        auto s = solve_goursat(p, {.method = GoursatMethod::high_order, .degree = n});
        hb.add(1.0 / n, n, std::max(max_error(s, exact, 1.0), 1e-300));
      }
      std::snprintf(name, sizeof name, "high_order_bessel_%s_lambda%+g.txt", e.c_str(), lam);
      emit(name, hb);
      if (hb.rows().back().error > 1e-12) {
        std::cerr << "FAILED: " << hb.name() << ": error at n = 18 above 1e-12\n";
        ++failures;
      }
    }
  }

  // The exact method: residual of K_xx - K_yy - lambda K under 4th-order differences of step d.
  for (double lam : {-10.0, 10.0}) {
    char name[128];
    std::snprintf(name, sizeof name, "exact (closed form) PDE residual under 4th-order differences, lambda = %g", lam);
    ConvergenceStudy ex(name);
    for (double d : {0.04, 0.02, 0.01, 0.005}) {
      double r = 0;
      for (auto [x, y] : {std::pair{0.6, 0.2}, std::pair{0.9, 0.5}, std::pair{0.8, 0.05}}) {
        auto K = [&](double a, double b) { return closed_form_Q(lam, a, b).K; };
        auto d2 = [&](double dx, double dy) {
          return (-K(x + 2 * dx, y + 2 * dy) + 16 * K(x + dx, y + dy) - 30 * K(x, y) + 16 * K(x - dx, y - dy) -
                  K(x - 2 * dx, y - 2 * dy)) / (12 * d * d);
        };
        r = std::max(r, std::abs(d2(d, 0) - d2(0, d) - lam * K(x, y)));
      }
      ex.add(d, 0, r);
    }
    std::snprintf(name, sizeof name, "exact_pde_residual_lambda%+g.txt", lam);
    emit(name, ex, "N column unused; h = difference step");
    expect_order(ex, 4.0);
  }

  // Erratum E2: least-squares residual of the printed kernel system vs the corrected one.
  {
    PlantCoefficients plant{.a = 1.0, .b = -0.5, .c = 3.0, .d = 1.0, .l = 1.0};
    ObserverTarget t{.cbar = -2.0, .theta = 0.5};
    std::string text = "# Erratum E2: LS residual of the k1 system, a = 1, c = 3, cbar = -2, theta = 1/2, l = 1\n";
    text += "#        M    paper (4.17)+(4.19)+(4.20)     corrected ((4.20), k1(0,0) = C1)\n";
    for (int M : {16, 32, 64, 128, 256}) {
      auto r = paper_k1_system_residual(plant, t, M);
      auto c = corrected_k1_system_residual(plant, t, M);
      char buf[160];
      std::snprintf(buf, sizeof buf, "%10d    %24.6e     %24.6e\n", M, r.residual, c.residual);
      text += buf;
    }
    std::cout << text << "\n";
    std::ofstream(std::filesystem::path(outdir) / "erratum_E2_least_squares.txt") << text;
  }
  if (failures) std::cerr << failures << " verification check(s) failed\n";
  return failures ? 1 : 0;
}
