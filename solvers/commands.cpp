// The table of the command line's commands (command.hpp), in the order --help lists them.
#include <algorithm>

#include "command.hpp"

namespace hyperarm::cli {

std::string first_segment_key(const Scenario& sc) {
  const auto it = std::find_if(sc.resolved.begin(), sc.resolved.end(),
                               [](const auto& kv) { return kv.first.rfind("segment[", 0) == 0; });
  return it == sc.resolved.end() ? "" : it->first;
}

ClosedLoop segment_loop(const Scenario& sc, int i, const SegmentSpec& spec) {
  const bool arm = sc.run.segments > 1 || !first_segment_key(sc).empty();
  try {
    return ClosedLoop(spec);
  } catch (const FieldError& e) {
    if (!arm) throw;
    throw FieldError("segment[" + std::to_string(i + 1) + "]." + e.field, e.rest);
  }
}

const std::vector<Command>& commands() {
  static const std::vector<Command> table = {
      kernel_command(),   kernel_system_command(), gains_command(),        spectrum_command(),
      simulate_command(), tune_command(),          robustness_command(),   sweep_command(),
      export_command(),   run_command(),           rod_validity_command(), equilibrium_command(), set_points_command(), schedule_command(),
      verify_command(),   keys_command(),
  };
  return table;
}

}  // namespace hyperarm::cli
