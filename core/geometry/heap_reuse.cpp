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
    // One arena for every thread: a worker thread (a Boolean's second side) then reuses what
    // the main thread freed (an import's buffers) instead of faulting in an arena of its own.
    // Small allocations stay per thread (glibc's thread caches), so the lock is rarely taken.
    mallopt(M_ARENA_MAX, 1);
#endif
}

}  // namespace shellforge
