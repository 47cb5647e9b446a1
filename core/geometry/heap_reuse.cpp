#include "geometry/heap_reuse.h"

#include <cstdlib>  // defines __GLIBC__ (features.h) where the C library is glibc

#ifdef __GLIBC__
#include <malloc.h>
#endif

namespace shellforge {

void keepFreedMemoryForReuse() noexcept {
#ifdef __GLIBC__
    // Fixed values also turn off glibc's dynamic thresholds, which start at 128 KB.
    mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
    mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);
    mallopt(M_TOP_PAD, 64 * 1024 * 1024);  // grow the heap in 64 MB steps, not page by page
    // Arenas stay one per thread: with a single arena a worker thread reused what the main
    // thread freed (a Boolean's first run after an import: 650-930 -> 430-550 ms at 1M), but
    // two threads trimming meshes side by side then waited on its lock (the trims' re-mesh
    // at 1M 27-29 -> 54-65 ms in bench_intersect).

#endif
}

}  // namespace shellforge
