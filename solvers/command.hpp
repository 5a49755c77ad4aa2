// One command of the command line as the table (commands.cpp) lists it: its name, one line of help,
// its own options, the work it asks for and what it does. main.cpp knows no command by name: it
// builds each command's subcommand from its row, loads the scenario, checks the work against the
// limits and runs the one that was chosen.
//
// Adding a command: a file <name>_command.cpp with its run and a `Command <name>_command()` that
// fills this row, the row in commands.cpp, the file in solvers/CMakeLists.txt, its command-line
// tests (tests/test_cli.cpp) and its page in the command-line guide.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "limits.hpp"

namespace hyperarm::cli {

// The options every command that reads a scenario takes: CONFIG, --set key=value, --json.
struct CommonOptions {
  std::string config_path;
  std::vector<std::string> sets;  // in the order given; a command's own shorthands (--grid) follow
  bool json = false;
};

struct Command {
  std::string name;  // as typed: "tune"
  std::string help;  // one line, the subcommand's in --help
  // Adds the command's own options to its subcommand (CONFIG, --set and --json are added before
  // them for a command that reads a scenario); the options live in the command's closures.
  std::function<void(CLI::App&, CommonOptions&)> options = [](CLI::App&, CommonOptions&) {};
  // What the command does with the scenario. Empty for a command without one (standalone).
  std::function<CommandResult(const Scenario&, const CommonOptions&)> run;
  // A command that reads no scenario (verify, keys): it does its work and prints; its exit code.
  std::function<int(const CommonOptions&)> standalone;
  // The work the scenario asks of the command, before any is done (limits.hpp), shared by
  // `workers` workers (threads per rank times ranks).
  std::function<std::vector<WorkEstimate>(const Scenario&, int workers)> work =
      [](const Scenario&, int) { return std::vector<WorkEstimate>{}; };
  // The threads of one rank (0 = all cores): a campaign's own setting, 1 for the others.
  std::function<int(const Scenario&)> threads = [](const Scenario&) { return 1; };
  // Shares its work over MPI ranks (sweep; tune's starts or plants; robustness's plants); the
  // other commands run on rank 0 alone.
  bool over_ranks = false;
  // Reads the arm (simulation.segments, [[segment]] tables, segment[i] keys); the others design the
  // top-level segment alone and refuse a scenario that describes more.
  bool arm = false;
};

// The commands, in the order --help lists them.
const std::vector<Command>& commands();

// Each command's row, defined beside its run.
Command kernel_command();
Command kernel_system_command();
Command gains_command();
Command spectrum_command();
Command simulate_command();
Command tune_command();
Command robustness_command();
Command sweep_command();
Command export_command();
Command run_command();
Command rod_validity_command();
Command equilibrium_command();
Command set_points_command();
Command schedule_command();
Command verify_command();
Command keys_command();

// Prints a command's result on rank 0 (formed whole before anything is written: no half-written
// output), as JSON or as text; its exit code.
int report(const CommandResult& r, bool json);

}  // namespace hyperarm::cli
