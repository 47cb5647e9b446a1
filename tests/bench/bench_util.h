#pragma once
// What the benchmarks share: medians and the process's memory figures (Linux /proc).
#include <algorithm>
#include <cmath>
#include <optional>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>
#ifdef __GLIBC__
#include <malloc.h>
#endif

namespace shellforge::bench {

// A benchmark size: a count of at least 100, with an optional k or M suffix ("10k", "1M");
// -1 when it is not one.
inline long parseSize(const std::string& s) {
    char* end = nullptr;
    double v = std::strtod(s.c_str(), &end);
    if (end == s.c_str()) return -1;
    if (*end == 'k' || *end == 'K')
        v *= 1e3, ++end;
    else if (*end == 'm' || *end == 'M')
        v *= 1e6, ++end;
    if (*end != '\0' || !(v >= 100)) return -1;
    return long(std::llround(v));
}

// "10000,100k,1M" as sizes; nullopt when one of them is not a size.
inline std::optional<std::vector<long>> parseSizeList(const std::string& list) {
    std::vector<long> sizes;
    std::size_t start = 0;
    while (start <= list.size()) {
        const std::size_t comma = std::min(list.find(',', start), list.size());
        const long size = parseSize(list.substr(start, comma - start));
        if (size < 0) return std::nullopt;
        sizes.push_back(size);
        start = comma + 1;
    }
    return sizes;
}

inline double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// A "VmXXX:   1234 kB" field of /proc/self/status, in bytes; -1 if unavailable.
inline double statusBytes(const char* field) {
    std::ifstream in("/proc/self/status");
    std::string line;
    const std::string key = std::string(field) + ":";
    while (std::getline(in, line))
        if (line.rfind(key, 0) == 0) return std::atof(line.c_str() + key.size()) * 1024.0;
    return -1.0;
}

// Hands freed heap memory back to the kernel, so that a phase's RSS figures are its own and
// not hidden by free memory an earlier phase left in the allocator.
inline void trimHeap() {
#ifdef __GLIBC__
    malloc_trim(0);
#endif
}

// Resets VmHWM to the current RSS (Linux >= 4.0). Returns false where not permitted.
inline bool resetPeak() {
    std::ofstream out("/proc/self/clear_refs");
    out << "5";
    out.flush();
    return bool(out);
}

}  // namespace shellforge::bench
