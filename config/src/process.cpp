#include "hyperarm/config/process.hpp"

#include <cstdlib>  // defines __GLIBC__ under glibc
#ifdef __GLIBC__
#include <malloc.h>
#endif

namespace hyperarm::config {

void use_allocator_thresholds() {
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
}

}  // namespace hyperarm::config
