// The command line's view of the configuration library (hyperarm/config/): its names without
// qualification, and the command line's own interruption.
#pragma once

#include <stdexcept>

#include "hyperarm/config/registry.hpp"
#include "hyperarm/config/scenario.hpp"

namespace hyperarm::cli {

using namespace hyperarm::config;

// SIGINT/SIGTERM reached a child (gnuplot) or the command: exit 130, nothing half-written kept.
struct Interrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace hyperarm::cli
