#pragma once
// How the process's heap treats freed memory. Mesh operations on a million faces allocate and
// free arrays of 1 to 100 MB one after another (adjacency, point tables, regions). glibc's
// default gives each large freed block back to the kernel at once (munmap, or trimming the heap
// top beyond 128 KB), so the next array of that size is page-faulted in again, a zeroed page at a
// time: in a 1M-face Boolean that was 400k page faults, more than half of the operation's time.
// Called once at the start of main by the programs (CLI, GUI, benchmarks).

namespace shellforge {

// Keeps freed memory in the process for reuse: blocks up to 32 MB (glibc's largest mmap
// threshold) come from the heap, and the heap is not trimmed below 1 GB of free memory at its
// top. The resident size then stays near the largest operation's peak instead of falling back
// after each one. No effect where the C library is not glibc. Never throws.
void keepFreedMemoryForReuse() noexcept;

}  // namespace shellforge
