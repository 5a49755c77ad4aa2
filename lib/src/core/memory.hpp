// The machine's memory, for refusals before an allocation that could not succeed (internal).
#pragma once

#include <unistd.h>

namespace hyperarm::detail {

/// Half of the machine's physical memory in bytes (0 when it cannot be read: no refusal).
inline double memory_budget_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? 0.5 * static_cast<double>(pages) * static_cast<double>(page) : 0.0;
}

}  // namespace hyperarm::detail
