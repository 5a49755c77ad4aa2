#include <cmath>
#include <cstdio>
#include <limits>

#include "command.hpp"
#include "commands.hpp"
#include "json.hpp"
#include "output.hpp"

namespace hyperarm::cli {

namespace {

// Max |k - k_exact| over a 41 x 41 sample of the kernel's triangle; NaN without a closed form.
double max_error_vs_exact(const TriangleKernel& k) {
  if (!has_closed_form(k.problem())) return std::numeric_limits<double>::quiet_NaN();
  const double l = k.l();
  double e = 0.0;
  const int n = 40;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const double s = l * i / n, z = l * j / n;
      if (!k.contains(s, z)) continue;
      e = std::max(e, std::abs(k(s, z) - k.exact(s, z).k));
    }
  return e;
}

nlohmann::json kernel_json(const TriangleKernel& k, std::string& text) {
  const auto& sum = k.solution().summary();
  nlohmann::json j = members_json(sum, {"method", "status", "grid", "nodes", "wall_time_s", "setup_time_s"});
  j["error_estimate"] =
      sum.error_estimate >= 0 ? nlohmann::json(sum.error_estimate) : nlohmann::json(nullptr);
  if (!k.ok()) {
    j["message"] = sum.message;
    j["max_error_vs_exact"] = nullptr;
    j["corners"] = nlohmann::json::array();
    text += "  " + to_string(k.kind()) + ": FAILED (" + to_string(sum.status) + "): " + sum.message + "\n";
    return j;
  }
  const double err = max_error_vs_exact(k);
  if (!std::isnan(err)) j["max_error_vs_exact"] = err;  // absent without a closed form (a tapered segment's)
  const double l = k.l();
  std::vector<std::pair<double, double>> corners =
      k.kind() == KernelKind::observer_k1 ? std::vector<std::pair<double, double>>{{0, 0}, {0, l}, {l, l}}
                                          : std::vector<std::pair<double, double>>{{0, 0}, {l, 0}, {l, l}};
  nlohmann::json cj = nlohmann::json::array();
  char buf[256];
  char errbuf[32];
  std::snprintf(errbuf, sizeof errbuf, "%.3e", err);
  std::snprintf(buf, sizeof buf, "  %-6s %-10s nodes %-7lld time %.3e s  max|error vs exact| %s\n",
                to_string(k.kind()).c_str(), to_string(sum.method).c_str(), sum.nodes, sum.wall_time_s,
                std::isnan(err) ? "n/a" : errbuf);
  text += buf;
  for (auto [s, z] : corners) {
    const double v = k(s, z);
    cj.push_back({{"s", s}, {"z", z}, {"value", v}});
    std::snprintf(buf, sizeof buf, "         %s(%g, %g) = %.15g\n", to_string(k.kind()).c_str(), s, z, v);
    text += buf;
  }
  j["corners"] = cj;
  return j;
}

// A tapered segment's kernels: those of the transformed problem, in the travel-time coordinate
// (MATH.md §12), with the boundary gains on the arm.
CommandResult run_tapered_kernel(const Scenario& sc, CommandResult& r) {
  const TaperedDesign d = design_tapered(sc.segment, true);
  r.text = "hyperarm kernel: tapered segment; kernels k0, k1, kappa of the transformed problem (sigma in [0, " +
           fmt_g(d.map.L) + "])\n";
  r.json["tapered"] = tapered_json(d, sc.segment.taper);
  r.json["k0"] = kernel_json(d.observer.kernels.k0, r.text);
  r.json["k1"] = kernel_json(d.observer.kernels.k1, r.text);
  r.json["kappa"] = kernel_json(d.kappa, r.text);
  r.json["k00"] = d.ok() ? nlohmann::json(d.k00) : nlohmann::json(nullptr);
  r.json["k01"] = d.ok() ? nlohmann::json(d.k01) : nlohmann::json(nullptr);
  if (!d.ok()) {
    r.json["message"] = d.message;
    r.text += "  FAILED (" + to_string(d.status) + "): " + d.message + "\n";
    r.exit_code = kExitNumericalFailure;
    return r;
  }
  char buf[200];
  std::snprintf(buf, sizeof buf, "  on the arm: k00 = %.15g\n              k01 = %.15g\n", d.k00, d.k01);
  r.text += buf;
  return r;
}

}  // namespace

CommandResult run_kernel(const Scenario& sc) {
  CommandResult r;
  r.json["scenario"] = to_json(sc.resolved);
  if (designed_with_profiles(sc.segment)) return run_tapered_kernel(sc, r);
  const ObserverKernels obs = solve_observer_kernels(sc.plant(), sc.observer(), sc.observer_options().kernel);
  const TriangleKernel kappa =
      solve_controller_kernel(sc.plant(), sc.segment.controller.cbar, sc.observer_options().kernel);
  r.text = "hyperarm kernel: observer kernels k0, k1 and controller kernel kappa\n";
  r.json["k0"] = kernel_json(obs.k0, r.text);
  r.json["k1"] = kernel_json(obs.k1, r.text);
  r.json["kappa"] = kernel_json(kappa, r.text);
  if (obs.ok()) {
    r.json["k00"] = obs.k00;
    r.json["k01"] = obs.k01;
    char buf[160];
    std::snprintf(buf, sizeof buf, "  k00 = %.15g\n  k01 = %.15g\n", obs.k00, obs.k01);
    r.text += buf;
  } else {
    r.json["k00"] = nullptr;
    r.json["k01"] = nullptr;
  }
  if (!obs.ok() || !kappa.ok()) r.exit_code = kExitNumericalFailure;
  return r;
}

}  // namespace hyperarm::cli

namespace hyperarm::cli {

CommandResult run_kernel_system(const Scenario& sc, const std::string& variant,
                                const std::vector<int>& grids) {
  if (variant != "paper" && variant != "corrected")
    throw ConfigError("--variant must be paper or corrected, got '" + variant + "'");
  if (grids.empty()) throw ConfigError("--grids must list at least one grid");
  for (int M : grids)
    if (M < 2 || M > 4096)
      throw ConfigError("--grids entries must be in [2, 4096], got " + std::to_string(M));
  CommandResult r;
  r.json["variant"] = variant;
  r.json["scenario"] = to_json(sc.resolved);
  r.json["conditions"] =
      variant == "paper"
          ? "PDE (4.15), d/ds k1(s,s) = theta mu/2 (4.17), k1(0,z) = 0 (4.19), k1_s(0,z) = 0 (4.20)"
          : "PDE (4.15), k1(s,s) = C1 + theta mu s/2, k1_s(0,z) = 0 (4.20)";
  nlohmann::json rows = nlohmann::json::array();
  r.text =
      "hyperarm kernel-system --variant " + variant + ": least-squares residual of the k1 system (SPQR)\n";
  r.text += "         M        rows        cols        residual\n";
  for (int M : grids) {
    const LeastSquaresReport rep = variant == "paper"
                                       ? paper_k1_system_residual(sc.plant(), sc.observer(), M)
                                       : corrected_k1_system_residual(sc.plant(), sc.observer(), M);
    if (!rep.ok()) {
      r.exit_code = kExitNumericalFailure;
      rows.push_back({{"grid", M}, {"status", "failed"}, {"message", rep.message}});
      continue;
    }
    rows.push_back({{"grid", M},
                    {"rows", rep.rows},
                    {"cols", rep.cols},
                    {"residual", rep.residual},
                    {"wall_time_s", rep.wall_time_s}});
    char buf[160];
    std::snprintf(buf, sizeof buf, "%10d  %10lld  %10lld  %14.6e\n", M, rep.rows, rep.cols, rep.residual);
    r.text += buf;
  }
  r.json["levels"] = rows;
  return r;
}

Command kernel_command() {
  struct Own {
    std::string method, grid, degree;  // set as their keys, through the keys' rules
  };
  auto own = std::make_shared<Own>();
  Command c;
  c.name = "kernel";
  c.help = "Solve the observer kernels k0, k1 and the controller kernel kappa";
  c.options = [own](CLI::App& app, CommonOptions& common) {
    app.add_option("--method", own->method, "Kernel method: exact | marching | high_order | sparse");
    app.add_option("--grid", own->grid, "Lattice intervals M (marching, sparse); same as --set kernel.grid=M");
    app.add_option("--degree", own->degree, "Chebyshev degree n (high_order); same as --set kernel.degree=n");
    app.parse_complete_callback([own, &common] {  // after every --set
      if (!own->method.empty()) common.sets.push_back("kernel.method=" + own->method);
      if (!own->grid.empty()) common.sets.push_back("kernel.grid=" + own->grid);
      if (!own->degree.empty()) common.sets.push_back("kernel.degree=" + own->degree);
    });
  };
  c.run = [](const Scenario& sc, const CommonOptions&) { return run_kernel(sc); };
  c.work = [](const Scenario& sc, int) { return std::vector<WorkEstimate>{kernel_work(sc)}; };
  return c;
}

Command kernel_system_command() {
  struct Own {
    std::string variant = "paper";
    std::vector<int> grids{16, 32, 64, 128};
  };
  auto own = std::make_shared<Own>();
  Command c;
  c.name = "kernel-system";
  c.help = "Least-squares residual of the k1 kernel system under refinement (erratum E2)";
  c.options = [own](CLI::App& app, CommonOptions&) {
    app.add_option("--variant", own->variant, "paper (with (4.19)) or corrected");
    app.add_option("--grids", own->grids, "Lattice sizes M to solve at")->delimiter(',');
  };
  c.run = [own](const Scenario& sc, const CommonOptions&) { return run_kernel_system(sc, own->variant, own->grids); };
  c.work = [own](const Scenario&, int) { return kernel_system_work(own->grids); };
  return c;
}

}  // namespace hyperarm::cli
