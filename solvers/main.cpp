// hyperarm — command line for the hyperarm library.
//
//   hyperarm kernel [CONFIG] [--set key=value ...] [--method M] [--json]
//   hyperarm kernel-system [CONFIG] [--set ...] [--variant paper|corrected] [--grids 16,32,...] [--json]
//   hyperarm gains [CONFIG] [--set ...] [--samples M] [--json]
//   hyperarm spectrum [CONFIG] [--set ...] [--system error] [--modes M] [--json]
//   hyperarm simulate [CONFIG] [--set ...] --out DIR [--json]
//   hyperarm tune [CONFIG] [--set ...] --out DIR [--json] [--quiet]
//   hyperarm robustness [CONFIG] [--set ...] --out DIR [--json]
//   hyperarm sweep [CONFIG] [--set ...] --over KEY=lo:hi:n ... --out DIR [--samples M] [--threads T] [--resume]
//   hyperarm export [CONFIG] [--set ...] --out DIR [--json]     the design as C99 at export.sample_period
//   hyperarm run [CONFIG] [--set ...] [--out DIR] [--json]      the main job
//   hyperarm verify [--quick] [--out DIR]                       the verification report
//   hyperarm keys [--toml]              list the configuration keys (or their defaults as TOML)
#include <CLI/CLI.hpp>
#include <toml++/toml.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <unistd.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "cluster.hpp"
#include "commands.hpp"
#include "output.hpp"
#include "config.hpp"
#include "limits.hpp"
#include "hyperarm/version.hpp"

namespace {

using namespace hyperarm::cli;

// Everything the command line can set, filled by CLI11.
struct Options {
  std::string config_path, method, variant = "paper", system = "error", out_dir, run_out = "hyperarm-out",
                                   verify_out = "hyperarm-verify";
  std::vector<std::string> sets;
  std::vector<int> grids{16, 32, 64, 128};
  std::string grid, degree;  // --grid, --degree: set as their keys, through the keys' rules
  int samples = 11, modes = 10;
  bool json = false, quiet = false, quick_verify = false, keys_toml = false, check = false;
  SweepOptions sweep;
};

// A command that reads a scenario: its CLI11 subcommand and what it does with the scenario.
struct ScenarioCommand {
  CLI::App* app;
  std::function<CommandResult(const Scenario&)> run;
  // Shares its work over MPI ranks (sweep; tune's starts or plants; robustness's plants); the
  // other commands run on rank 0 alone.
  bool over_ranks = false;
};

// A subcommand with the options every scenario command takes: CONFIG, --set, --json.
CLI::App* scenario_command(CLI::App& app, const std::string& name, const std::string& help, Options& o) {
  auto* c = app.add_subcommand(name, help);
  c->add_option("config", o.config_path, "TOML scenario file (default: the embedded scenario)")
      ->check(CLI::ExistingFile);
  c->add_option("--set", o.sets, "Override a config key: key=value (repeatable)");
  c->add_flag("--json", o.json, "Print the result as JSON");
  return c;
}

// The commands of the design: kernels, the kernel system, gains, spectra.
void design_commands(CLI::App& app, Options& o, std::vector<ScenarioCommand>& cs) {
  auto* kernel =
      scenario_command(app, "kernel", "Solve the observer kernels k0, k1 and the controller kernel kappa", o);
  kernel->add_option("--method", o.method, "Kernel method: exact | marching | high_order | sparse");
  kernel->add_option("--grid", o.grid, "Lattice intervals M (marching, sparse); same as --set kernel.grid=M");
  kernel->add_option("--degree", o.degree, "Chebyshev degree n (high_order); same as --set kernel.degree=n");
  cs.push_back({kernel, [](const Scenario& sc) { return run_kernel(sc); }});

  auto* ksys =
      scenario_command(app, "kernel-system",
                       "Least-squares residual of the k1 kernel system under refinement (erratum E2)", o);
  ksys->add_option("--variant", o.variant, "paper (with (4.19)) or corrected");
  ksys->add_option("--grids", o.grids, "Lattice sizes M to solve at")->delimiter(',');
  cs.push_back({ksys, [&o](const Scenario& sc) { return run_kernel_system(sc, o.variant, o.grids); }});

  auto* gains =
      scenario_command(app, "gains", "Design the observer: k00, k01 and the gains k10(s), k11(s)", o);
  gains->add_option("--samples", o.samples,
                    "Uniform sample points on [0, l], endpoints included (default 11)");
  cs.push_back({gains, [&o](const Scenario& sc) { return run_gains(sc, o.samples); }});

  auto* spectrum = scenario_command(
      app, "spectrum", "Eigenvalues of the semi-discrete observer error system vs the target", o);
  spectrum->add_option("--system", o.system,
                       "error (observer error system) | closed_loop (plant + observer + law)");
  spectrum->add_option("--modes", o.modes, "Number of slowest eigenvalues to print (default 10)");
  cs.push_back({spectrum, [&o](const Scenario& sc) { return run_spectrum(sc, o.system, o.modes); }});
}

// The commands that run the loop: simulate, tune, robustness, sweep, run.
void loop_commands(CLI::App& app, Options& o, std::vector<ScenarioCommand>& cs) {
  auto* sim =
      scenario_command(app, "simulate", "Simulate the closed loop (plant + observer + law) in time", o);
  sim->add_option("--out", o.out_dir, "Output directory (timeseries.csv, shapes.csv, summary.json)")
      ->required();
  cs.push_back({sim, [&o](const Scenario& sc) { return run_simulate(sc, o.out_dir); }});

  auto* tune = scenario_command(app, "tune",
                                "Tune the design parameters with NLopt against the closed-loop objective", o);
  tune->add_option("--out", o.out_dir, "Output directory (history.csv, best.toml, summary.json)")->required();
  tune->add_flag("--quiet", o.quiet, "No progress on stderr");
  tune->add_flag("--resume", o.sweep.resume,
                 "Continue the interrupted multistart run in --out (tuning.starts)");
  cs.push_back({tune, [&o](const Scenario& sc) { return run_tune(sc, o.out_dir, o.quiet, o.sweep.resume); }, true});

  auto* rob =
      scenario_command(app, "robustness",
                       "Robust radius, margins and stability map of the design against plant uncertainty", o);
  rob->add_option("--out", o.out_dir, "Output directory (summary.json, map.csv, map.png)")->required();
  cs.push_back({rob, [&o](const Scenario& sc) { return run_robustness(sc, o.out_dir); }, true});

  auto* sweep = scenario_command(
      app, "sweep", "Metrics of the design over a grid or a sample of config keys (threads, MPI, resumable)",
      o);
  sweep
      ->add_option("--over", o.sweep.over, "KEY=lo:hi:n: sweep KEY on n points (repeatable: the grid's axes)")
      ->required();
  sweep->add_option("--samples", o.sweep.samples, "Sample M points instead (each --over KEY=lo:hi)");
  sweep->add_option("--seed", o.sweep.seed, "Seed of the samples (default 1)");
  sweep->add_option("--distribution", o.sweep.distribution,
                    "uniform in [lo, hi], or normal: mean (lo+hi)/2, std (hi-lo)/4");
  sweep->add_flag("--radius", o.sweep.radius, "Also the robust radius at every point (robustness.*)");
  sweep->add_option("--metric", o.sweep.metric,
                    "Metric of the heat map (two keys on a grid; default abscissa)");
  sweep->add_option("--threads", o.sweep.threads, "Threads per rank (default 0: all cores)");
  sweep->add_flag("--resume", o.sweep.resume, "Continue the interrupted sweep in --out");
  sweep->add_flag("--quiet", o.quiet, "No progress on stderr");
  sweep->add_option("--out", o.sweep.out_dir, "Output directory (points.csv, sweep.json, summary.json)")
      ->required();
  cs.push_back({sweep, [&o](const Scenario& sc) {
                  SweepOptions so = o.sweep;
                  so.config_path = o.config_path;
                  so.sets = o.sets;
                  so.progress = !o.quiet;
                  return run_sweep(sc, so);
                },
                true});

  auto* exp = scenario_command(
      app, "export", "The design as a discrete-time controller in C99 at export.sample_period (export.*)", o);
  exp->add_option("--out", o.out_dir,
                  "Output directory (hyperarm_controller.h, .c, controller.json, summary.json)")
      ->required();
  exp->add_flag("--check", o.check,
                "Compile the generated C (cc, or $CC) and run it in closed loop with a fine plant beside the "
                "continuous design (summary.json: check)");
  cs.push_back({exp, [&o](const Scenario& sc) { return run_export(sc, o.out_dir, o.check); }});

  auto* run = scenario_command(
      app, "run", "The main job: design, simulate beside the paper's design, write a report with figures", o);
  run->add_option("--out", o.run_out, "Output directory (default ./hyperarm-out)");
  cs.push_back({run, [&o](const Scenario& sc) { return run_main(sc, o.run_out); }});
}

std::vector<ScenarioCommand> scenario_commands(CLI::App& app, Options& o) {
  std::vector<ScenarioCommand> cs;
  design_commands(app, o, cs);
  loop_commands(app, o, cs);
  return cs;
}

// Every key as the reference documentation reads it: key, kind, scope, rule, choices, unit,
// default (absent when none) and help.
nlohmann::json keys_as_json() {
  static constexpr const char* kinds[] = {"number", "integer", "text", "list"};
  const Scenario defaults;
  nlohmann::json all = nlohmann::json::array();
  for (const auto& k : registry()) {
    nlohmann::json j = {{"key", k.key},
                        {"kind", kinds[static_cast<int>(k.kind)]},
                        {"scope", k.scope == Scope::segment ? "segment" : "scenario"},
                        {"unit", k.unit},
                        {"help", k.help},
                        {"description", describe(k)}};
    if (k.kind == Kind::number || k.kind == Kind::integer) j["rule"] = k.rule.describe();
    if (!k.choices.empty()) j["choices"] = k.choices;
    if (const auto v = k.get(defaults, defaults.input)) {
      if (const double* d = std::get_if<double>(&*v))
        j["default"] = k.kind == Kind::integer && std::abs(*d) < 9e15
                           ? nlohmann::json(static_cast<long long>(*d))
                           : nlohmann::json(*d);
      else if (const auto* t = std::get_if<std::string>(&*v))
        j["default"] = *t;
      else
        j["default"] = std::get<std::vector<double>>(*v);
    }
    all.push_back(j);
  }
  return all;
}

// Prints the result (formed whole before anything is written: no half-written output); its exit code.
int report(const CommandResult& r, bool json) {
  if (Cluster::rank() != 0) return r.exit_code;  // rank 0 speaks for every rank
  if (r.exit_code == kExitInterrupted) std::cerr << "hyperarm: interrupted (the rows finished are kept)\n";
  if (json)
    std::cout << keyed_text(summary_json_text(r.json)) << std::flush;
  else
    std::cout << keyed_text(r.text) << std::flush;
  if (r.exit_code == kExitNumericalFailure) std::cerr << "hyperarm: numerical failure (see status/message)\n";
  return r.exit_code;
}

// Runs f, turning each kind of exception into its message and exit code.
int guarded(const std::function<int()>& f) {
  try {
    return f();
  } catch (const Interrupted& e) {
    std::cerr << "hyperarm: " << e.what() << "\n";
    return kExitInterrupted;
  } catch (const ConfigError& e) {
    std::cerr << "hyperarm: error: " << e.what() << "\n";
    return kExitInvalidInput;
  } catch (const hyperarm::FieldError& e) {  // a library's rule, its field named by the key
    std::cerr << "hyperarm: error: " << keyed_message(e) << "\n";
    return kExitInvalidInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "hyperarm: error: " << keyed_text(e.what()) << "\n";
    return kExitInvalidInput;
  } catch (const toml::parse_error& e) {
    std::cerr << "hyperarm: error: malformed TOML: " << e.description() << "\n";
    return kExitInvalidInput;
  } catch (const std::runtime_error& e) {
    std::cerr << "hyperarm: error: " << keyed_text(e.what()) << "\n";
    return kExitNumericalFailure;
  } catch (const std::bad_alloc&) {
    std::cerr << "hyperarm: error: out of memory: the sizes asked for (simulation.N, spectrum.N, kernel.grid, "
                 "gains.nodes) need more memory than this machine gives; lower them, or lower "
                 "limits.memory_gb so that such requests are refused before they start\n";
    return kExitNumericalFailure;
  } catch (const std::exception& e) {
    std::cerr << "hyperarm: internal error: " << keyed_text(e.what()) << "\n";
    return 1;
  }
}

// Suggestions for a mistyped command or option: within a third of its length (at least 2 edits).
std::string closest(const std::string& word, const std::vector<std::string>& names) {
  return closest_name(word, names, std::max<std::size_t>(2, word.size() / 3));
}

// An unknown command or an unknown --option of the command, with the closest known one (CLI11
// alone would say "A subcommand is required", or take the option's value for the config file).
std::string misspelt(const CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return "";
  std::vector<std::string> commands;
  const CLI::App* chosen = nullptr;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    commands.push_back(sub->get_name());
    if (sub->get_name() == argv[1]) chosen = sub;
  }
  if (!chosen) {
    const std::string c = closest(argv[1], commands);
    std::string list;
    for (const auto& n : commands) list += (list.empty() ? "" : ", ") + n;
    return "unknown command '" + std::string(argv[1]) + "'" + (c.empty() ? "" : "; did you mean '" + c + "'?") +
           " (commands: " + list + ")";
  }
  std::vector<std::string> flags{"--help"};
  for (const CLI::Option* opt : chosen->get_options())
    for (const auto& n : opt->get_lnames()) flags.push_back("--" + n);
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.size() < 3 || a.compare(0, 2, "--") != 0) continue;
    const std::string name = a.substr(0, a.find('='));
    if (std::find(flags.begin(), flags.end(), name) != flags.end()) continue;
    const std::string c = closest(name, flags);
    return "unknown option '" + name + "' for " + chosen->get_name() +
           (c.empty() ? "" : "; did you mean '" + c + "'?");
  }
  return "";
}

int run_command_line(int argc, char** argv) {
  CLI::App app{"hyperarm: boundary observers and boundary control of continuum arm segments"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("hyperarm ") + hyperarm::version(),
                       "Print the version and exit");
  Options o;
  const std::vector<ScenarioCommand> commands = scenario_commands(app, o);
  auto* verify =
      app.add_subcommand("verify", "Run every convergence study and spectral proof; tables and plots");
  verify->add_flag("--quick", o.quick_verify, "The subset CI runs");
  verify->add_option("--out", o.verify_out, "Output directory (default ./hyperarm-verify)");
  verify->add_flag("--json", o.json, "Print the summary as JSON");
  auto* keys = app.add_subcommand("keys", "List the configuration keys with their rules and defaults");
  keys->add_flag("--toml", o.keys_toml, "Print the defaults as a TOML scenario (examples/default.toml)");
  bool keys_json = false;
  keys->add_flag("--json", keys_json,
                 "Print every key with its kind, rule, choices, unit, default and help as JSON");
  if (const std::string why = misspelt(app, argc, argv); !why.empty()) {
    std::cerr << "hyperarm: error: " << why << "\n";
    return kExitInvalidInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << "hyperarm: error: " << e.what() << "\nRun with --help for more information.\n";
    return kExitInvalidInput;
  }
  if (keys->parsed()) {
    if (o.keys_toml)
      std::fputs(defaults_toml().c_str(), stdout);
    else if (keys_json)
      std::cout << keys_as_json().dump(2) << std::endl;
    else
      for (const auto& [k, help] : known_keys()) std::printf("%-30s %s\n", k.c_str(), help.c_str());
    return kExitOk;
  }
  return guarded([&] {
    if (verify->parsed()) return report(run_verify(o.quick_verify, o.verify_out), o.json);
    if (!o.method.empty()) o.sets.push_back("kernel.method=" + o.method);
    if (!o.grid.empty()) o.sets.push_back("kernel.grid=" + o.grid);
    if (!o.degree.empty()) o.sets.push_back("kernel.degree=" + o.degree);
    Scenario sc = load_scenario(o.config_path, o.sets);
    for (const auto& c : commands)
      if (c.app->parsed()) {
        if (!c.over_ranks && Cluster::rank() != 0) return static_cast<int>(kExitOk);
        const std::string name = c.app->get_name();
        const int threads = name == "tune"         ? sc.tuning.threads
                            : name == "robustness" ? sc.robustness.threads
                                                   : 1;
        const int workers =
            (threads == 0 ? hyperarm::hardware_threads() : threads) * (c.over_ranks ? Cluster::size() : 1);
        check_work(sc, {.command = name, .grids = o.grids, .system = o.system, .workers = workers});
        if (c.over_ranks) {
          const hyperarm::ProcessGroup ranks = Cluster::group();
          sc.robustness.processes = sc.tuning.processes = sc.tuning.robustness.processes = ranks;
        }
        return report(c.run(sc), o.json);
      }
    return static_cast<int>(kExitInvalidInput);
  });
}

}  // namespace

int main(int argc, char** argv) {
#ifdef __GLIBC__
  // glibc serves blocks above its mmap threshold (128 KiB until a larger one is freed) by mmap and
  // returns them at free: the design's tabulated kernels (129^2 values) and the dense matrices of
  // an evaluation are such blocks, so every tuning evaluation paid page faults for them (1.3 ms
  // against 0.44 ms with them kept; bench_tuning's BM_TuneCommand times this program). Keep blocks
  // up to 64 MiB in the heap and trim it only above 256 MiB.
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
  Cluster::init(argc, argv);
  install_cleanup_handlers();
  const int code = run_command_line(argc, argv);
  if (work_abandoned()) {  // threads still in a point that ignored the signal: do not join them
    std::fflush(stdout);
    std::fflush(stderr);
    std::cout.flush();
    release_output_lock();
    std::_Exit(code);
  }
  Cluster::finalize();
  return code;
}
