// The table of the command line's commands (command.hpp), in the order --help lists them.
#include "command.hpp"

namespace hyperarm::cli {

const std::vector<Command>& commands() {
  static const std::vector<Command> table = {
      kernel_command(),  kernel_system_command(), gains_command(),  spectrum_command(),
      simulate_command(), tune_command(),         robustness_command(), sweep_command(),
      export_command(),  run_command(),           verify_command(), keys_command(),
  };
  return table;
}

}  // namespace hyperarm::cli
