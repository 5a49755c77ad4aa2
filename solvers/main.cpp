// hyperarm — the command line of the hyperarm library: one subcommand per row of the command table
// (command.hpp, commands.cpp); `hyperarm --help` lists them and `hyperarm COMMAND --help` their
// options.
#include <CLI/CLI.hpp>
#include <toml++/toml.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <unistd.h>

#include "cluster.hpp"
#include "command.hpp"
#include "output.hpp"
#include "config.hpp"
#include "limits.hpp"
#include "hyperarm/config/process.hpp"
#include "hyperarm/version.hpp"

namespace {

using namespace hyperarm::cli;

}  // namespace

int hyperarm::cli::report(const CommandResult& r, bool json) {
  if (Cluster::rank() != 0) return r.exit_code;  // rank 0 speaks for every rank
  if (r.exit_code == kExitInterrupted) std::cerr << "hyperarm: interrupted (the rows finished are kept)\n";
  if (json)
    std::cout << summary_json_text(r.json) << std::flush;
  else
    std::cout << r.text << std::flush;
  if (r.exit_code == kExitNumericalFailure) std::cerr << "hyperarm: numerical failure (see status/message)\n";
  return r.exit_code;
}

namespace {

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
    std::cerr << "hyperarm: error: " << e.what() << "\n";
    return kExitInvalidInput;
  } catch (const toml::parse_error& e) {
    std::cerr << "hyperarm: error: malformed TOML: " << e.description() << "\n";
    return kExitInvalidInput;
  } catch (const std::runtime_error& e) {
    std::cerr << "hyperarm: error: " << e.what() << "\n";
    return kExitNumericalFailure;
  } catch (const std::bad_alloc&) {
    std::cerr << "hyperarm: error: out of memory: the sizes asked for (simulation.N, spectrum.N, kernel.grid, "
                 "gains.nodes) need more memory than this machine gives; lower them, or lower "
                 "limits.memory_gb so that such requests are refused before they start\n";
    return kExitNumericalFailure;
  } catch (const std::exception& e) {
    std::cerr << "hyperarm: internal error: " << e.what() << "\n";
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

// The subcommand of each command: CONFIG, --set and --json for one that reads a scenario, then its own.
std::vector<CLI::App*> add_commands(CLI::App& app, CommonOptions& common) {
  std::vector<CLI::App*> apps;
  for (const Command& c : commands()) {
    CLI::App* sub = app.add_subcommand(c.name, c.help);
    if (c.run) {
      sub->add_option("config", common.config_path, "TOML scenario file (default: the embedded scenario)")
          ->check(CLI::ExistingFile);
      sub->add_option("--set", common.sets, "Override a config key: key=value (repeatable)");
      sub->add_flag("--json", common.json, "Print the result as JSON");
    }
    c.options(*sub, common);
    apps.push_back(sub);
  }
  return apps;
}

// A command that designs the top-level segment alone, given an arm: refused, naming what it would
// leave unread.
void refuse_segments(const Command& c, const Scenario& sc) {
  const std::string key = first_segment_key(sc);
  if (sc.run.segments == 1 && key.empty()) return;
  std::string readers;
  for (const Command& other : commands())
    if (other.arm) readers += (readers.empty() ? "" : ", ") + other.name;
  throw ConfigError(c.name + " designs the top-level segment alone, and the scenario describes " +
                    (sc.run.segments > 1 ? std::to_string(sc.run.segments) + " segments" : "segment keys") +
                    (key.empty() ? "" : " (" + key + ")") + ", which it would not read; " + readers +
                    " take an arm: give them the arm, or this command the segment at the top level");
}

// The chosen command on the scenario: its work checked against the limits first, over the
// workers it has (threads per rank, times the ranks when it shares them).
int run_scenario_command(const Command& c, const CommonOptions& common) {
  Scenario sc = load_scenario(common.config_path, common.sets);
  if (!c.arm) refuse_segments(c, sc);
  if (!c.over_ranks && Cluster::rank() != 0) return kExitOk;
  const int threads = c.threads(sc);
  const int workers = (threads == 0 ? hyperarm::hardware_threads() : threads) * (c.over_ranks ? Cluster::size() : 1);
  check_work(sc, c.work(sc, workers));
  if (c.over_ranks) {
    const hyperarm::ProcessGroup ranks = Cluster::group();
    sc.robustness.processes = sc.tuning.processes = sc.tuning.robustness.processes = ranks;
  }
  return report(c.run(sc, common), common.json);
}

int run_command_line(int argc, char** argv) {
  CLI::App app{"hyperarm: boundary observers and boundary control of continuum arm segments"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("hyperarm ") + hyperarm::version(),
                       "Print the version and exit");
  CommonOptions common;
  const std::vector<CLI::App*> apps = add_commands(app, common);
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
  for (std::size_t i = 0; i < apps.size(); ++i) {
    if (!apps[i]->parsed()) continue;
    const Command& c = commands()[i];
    return guarded([&] { return c.run ? run_scenario_command(c, common) : c.standalone(common); });
  }
  return kExitInvalidInput;
}

}  // namespace

int main(int argc, char** argv) {
  hyperarm::config::use_allocator_thresholds();  // as the Python module does at import
  Cluster::init(argc, argv);
  hyperarm::set_field_speller(&hyperarm::config::key_of_member);  // the library's messages name keys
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
