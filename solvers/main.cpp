// hyperarm — command line for the hyperarm library.
//
//   hyperarm kernel [CONFIG] [--set key=value ...] [--method M] [--json]
//   hyperarm kernel-system [CONFIG] [--set ...] [--variant paper|corrected] [--grids 16,32,...] [--json]
//   hyperarm gains [CONFIG] [--set ...] [--samples M] [--json]
//   hyperarm spectrum [CONFIG] [--set ...] [--system error] [--modes M] [--json]
//   hyperarm simulate [CONFIG] [--set ...] --out DIR [--json]
//   hyperarm tune [CONFIG] [--set ...] --out DIR [--json] [--quiet]
//   hyperarm robustness [CONFIG] [--set ...] --out DIR [--json]
//   hyperarm run [CONFIG] [--set ...] [--out DIR] [--json]      the main job
//   hyperarm verify [--quick] [--out DIR]                       the verification report
//   hyperarm keys                       list the configuration keys
#include <CLI/CLI.hpp>
#include <toml++/toml.h>
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "config.hpp"

int main(int argc, char** argv) {
  using namespace hyperarm::cli;
  CLI::App app{"hyperarm: boundary observers and boundary control of continuum arm segments"};
  app.require_subcommand(1);

  std::string config_path;
  std::vector<std::string> sets;
  std::string method;
  int grid = 0, degree = 0;
  bool json = false;

  auto* kernel =
      app.add_subcommand("kernel", "Solve the observer kernels k0, k1 and the controller kernel kappa");
  kernel->add_option("config", config_path, "TOML scenario file (default: the embedded scenario)")
      ->check(CLI::ExistingFile);
  kernel->add_option("--set", sets, "Override a config key: key=value (repeatable)");
  kernel->add_option("--method", method, "Kernel method: exact | marching | high_order | sparse");
  kernel->add_option("--grid", grid, "Lattice intervals M (marching, sparse); same as --set kernel.grid=M");
  kernel->add_option("--degree", degree, "Chebyshev degree n (high_order); same as --set kernel.degree=n");
  kernel->add_flag("--json", json, "Print the result as JSON");

  auto* ksys = app.add_subcommand(
      "kernel-system", "Least-squares residual of the k1 kernel system under refinement (erratum E2)");
  std::string variant = "paper";
  std::vector<int> grids{16, 32, 64, 128};
  ksys->add_option("config", config_path, "TOML scenario file (default: the embedded scenario)")
      ->check(CLI::ExistingFile);
  ksys->add_option("--set", sets, "Override a config key: key=value (repeatable)");
  ksys->add_option("--variant", variant, "paper (with (4.19)) or corrected");
  ksys->add_option("--grids", grids, "Lattice sizes M to solve at")->delimiter(',');
  ksys->add_flag("--json", json, "Print the result as JSON");

  int samples = 11, modes = 10;
  std::string system = "error";
  auto* gains = app.add_subcommand("gains", "Design the observer: k00, k01 and the gains k10(s), k11(s)");
  gains->add_option("config", config_path, "TOML scenario file (default: the embedded scenario)")
      ->check(CLI::ExistingFile);
  gains->add_option("--set", sets, "Override a config key: key=value (repeatable)");
  gains->add_option("--samples", samples, "Uniform sample points on [0, l], endpoints included (default 11)");
  gains->add_flag("--json", json, "Print the result as JSON");

  auto* spectrum =
      app.add_subcommand("spectrum", "Eigenvalues of the semi-discrete observer error system vs the target");
  spectrum->add_option("config", config_path, "TOML scenario file (default: the embedded scenario)")
      ->check(CLI::ExistingFile);
  spectrum->add_option("--set", sets, "Override a config key: key=value (repeatable)");
  spectrum->add_option("--system", system,
                       "error (observer error system) | closed_loop (plant + observer + law)");
  spectrum->add_option("--modes", modes, "Number of slowest eigenvalues to print (default 10)");
  spectrum->add_flag("--json", json, "Print the result as JSON");

  std::string out_dir;
  auto* simcmd = app.add_subcommand("simulate", "Simulate the closed loop (plant + observer + law) in time");
  simcmd->add_option("config", config_path, "TOML scenario file (default: the embedded scenario)")
      ->check(CLI::ExistingFile);
  simcmd->add_option("--set", sets, "Override a config key: key=value (repeatable)");
  simcmd->add_option("--out", out_dir, "Output directory (timeseries.csv, shapes.csv, summary.json)")
      ->required();
  simcmd->add_flag("--json", json, "Print the summary as JSON");

  bool quiet = false;
  auto* tunecmd =
      app.add_subcommand("tune", "Tune the design parameters with NLopt against the closed-loop objective");
  tunecmd->add_option("config", config_path, "TOML scenario file (default: the embedded scenario)")
      ->check(CLI::ExistingFile);
  tunecmd->add_option("--set", sets, "Override a config key: key=value (repeatable)");
  tunecmd->add_option("--out", out_dir, "Output directory (history.csv, best.toml, summary.json)")
      ->required();
  tunecmd->add_flag("--json", json, "Print the summary as JSON");
  tunecmd->add_flag("--quiet", quiet, "No progress on stderr");

  auto* robcmd = app.add_subcommand(
      "robustness", "Robust radius, margins and stability map of the design against plant uncertainty");
  robcmd->add_option("config", config_path, "TOML scenario file (default: the embedded scenario)")
      ->check(CLI::ExistingFile);
  robcmd->add_option("--set", sets, "Override a config key: key=value (repeatable)");
  robcmd->add_option("--out", out_dir, "Output directory (summary.json, map.csv, map.png)")->required();
  robcmd->add_flag("--json", json, "Print the summary as JSON");

  std::string run_out = "hyperarm-out";
  auto* runcmd = app.add_subcommand(
      "run", "The main job: design, simulate beside the paper's design, write a report with figures");
  runcmd->add_option("config", config_path, "TOML scenario file (default: the embedded scenario)")
      ->check(CLI::ExistingFile);
  runcmd->add_option("--set", sets, "Override a config key: key=value (repeatable)");
  runcmd->add_option("--out", run_out, "Output directory (default ./hyperarm-out)");
  runcmd->add_flag("--json", json, "Print the summary as JSON");

  bool quick_verify = false;
  std::string verify_out = "hyperarm-verify";
  auto* verifycmd =
      app.add_subcommand("verify", "Run every convergence study and spectral proof; tables and plots");
  verifycmd->add_flag("--quick", quick_verify, "The subset CI runs");
  verifycmd->add_option("--out", verify_out, "Output directory (default ./hyperarm-verify)");
  verifycmd->add_flag("--json", json, "Print the summary as JSON");

  bool keys_toml = false;
  auto* keys = app.add_subcommand("keys", "List the configuration keys with their rules and defaults");
  keys->add_flag("--toml", keys_toml, "Print the defaults as a TOML scenario (examples/default.toml)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitInvalidInput;
  }

  if (keys->parsed()) {
    if (keys_toml)
      std::fputs(defaults_toml().c_str(), stdout);
    else
      for (const auto& [k, help] : known_keys()) std::printf("%-30s %s\n", k.c_str(), help.c_str());
    return kExitOk;
  }

  try {
    if (verifycmd->parsed()) {
      const CommandResult v = run_verify(quick_verify, verify_out);
      if (json)
        std::cout << v.json.dump(2) << std::endl;
      else
        std::cout << v.text << std::flush;
      return v.exit_code;
    }
    if (!method.empty()) sets.push_back("kernel.method=" + method);
    if (grid != 0) sets.push_back("kernel.grid=" + std::to_string(grid));
    if (degree != 0) sets.push_back("kernel.degree=" + std::to_string(degree));
    const Scenario sc = load_scenario(config_path, sets);
    CommandResult r;
    if (kernel->parsed())
      r = run_kernel(sc);
    else if (ksys->parsed())
      r = run_kernel_system(sc, variant, grids);
    else if (gains->parsed())
      r = run_gains(sc, samples);
    else if (spectrum->parsed())
      r = run_spectrum(sc, system, modes);
    else if (simcmd->parsed())
      r = run_simulate(sc, out_dir);
    else if (tunecmd->parsed())
      r = run_tune(sc, out_dir, quiet);
    else if (robcmd->parsed())
      r = run_robustness(sc, out_dir);
    else if (runcmd->parsed())
      r = run_main(sc, run_out);
    // The whole result is formed before anything is written: no half-written output.
    if (json)
      std::cout << r.json.dump(2) << std::endl;
    else
      std::cout << r.text << std::flush;
    if (r.exit_code == kExitNumericalFailure)
      std::cerr << "hyperarm: numerical failure (see status/message)\n";
    return r.exit_code;
  } catch (const ConfigError& e) {
    std::cerr << "hyperarm: error: " << e.what() << "\n";
    return kExitInvalidInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "hyperarm: error: " << e.what() << "\n";
    return kExitInvalidInput;
  } catch (const toml::parse_error& e) {
    std::cerr << "hyperarm: error: malformed TOML: " << e.description() << "\n";
    return kExitInvalidInput;
  } catch (const std::runtime_error& e) {
    std::cerr << "hyperarm: error: " << e.what() << "\n";
    return kExitNumericalFailure;
  } catch (const std::exception& e) {
    std::cerr << "hyperarm: internal error: " << e.what() << "\n";
    return 1;
  }
}
