#include "hyperarm/version.hpp"

namespace hyperarm {

// HYPERARM_VERSION is set for this file alone by lib/CMakeLists.txt from project(VERSION).
const char* version() { return HYPERARM_VERSION; }

}  // namespace hyperarm
