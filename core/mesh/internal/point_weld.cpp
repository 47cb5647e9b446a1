#include "mesh/internal/point_weld.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "mesh/internal/id_hash_table.h"

namespace shellforge::internal {
namespace {

std::uint64_t bitsOf(double x) {
    x += 0.0;  // -0.0 becomes +0.0, so that equal coordinates hash alike
    std::uint64_t b = 0;
    std::memcpy(&b, &x, sizeof b);
    return b;
}

std::uint64_t pointHash(const Vec3& p) {
    return bitsOf(p.x()) ^ mixBits(bitsOf(p.y()) ^ mixBits(bitsOf(p.z())));
}

using Cell = std::array<std::int64_t, 3>;

std::int64_t cellCoordinate(double x, double width) {
    constexpr double limit = 0x1p62;  // far cells share an index: slower, never wrong
    return static_cast<std::int64_t>(std::clamp(std::floor(x / width), -limit, limit));
}

std::uint64_t cellHash(const Cell& c) {
    return static_cast<std::uint64_t>(c[0]) ^
           mixBits(static_cast<std::uint64_t>(c[1]) ^ mixBits(static_cast<std::uint64_t>(c[2])));
}

// Welds the exactly distinct points (exactRep[i] == i) within the tolerance.
void weldDistinct(const std::vector<Vec3>& points, double tolerance, std::vector<int>& rep) {
    const double width = 2.0 * tolerance, tol2 = tolerance * tolerance;
    const std::size_t n = points.size();
    auto cellOf = [&](const Vec3& p) {
        return Cell{cellCoordinate(p.x(), width), cellCoordinate(p.y(), width),
                    cellCoordinate(p.z(), width)};
    };
    IdHashTable cells(n);          // one representative per occupied cell: the list's head
    std::vector<int> next(n, -1);  // the cell's other representatives, a linked list
    for (std::size_t i = 0; i < n; ++i) {
        if (rep[i] != int(i)) continue;
        const Vec3& p = points[i];
        Cell lo, hi;
        for (int k = 0; k < 3; ++k) {
            lo[k] = cellCoordinate(p[k] - tolerance, width);
            hi[k] = cellCoordinate(p[k] + tolerance, width);
        }
        int best = -1;
        double bestDistance = 0.0;
        Cell c;
        for (c[0] = lo[0]; c[0] <= hi[0]; ++c[0])
            for (c[1] = lo[1]; c[1] <= hi[1]; ++c[1])
                for (c[2] = lo[2]; c[2] <= hi[2]; ++c[2]) {
                    const int head =
                        cells.find(cellHash(c), [&](int r) { return cellOf(points[r]) == c; });
                    for (int r = head; r >= 0; r = next[r]) {
                        const double d = (points[r] - p).squaredNorm();
                        if (d > tol2) continue;
                        if (best < 0 || d < bestDistance || (d == bestDistance && r < best)) {
                            best = r, bestDistance = d;
                        }
                    }
                }
        if (best >= 0) {
            rep[i] = best;
            continue;
        }
        const Cell own = cellOf(p);
        const int head = cells.findOrInsert(cellHash(own), int(i),
                                            [&](int r) { return cellOf(points[r]) == own; });
        if (head != int(i)) next[i] = next[head], next[head] = int(i);
    }
}

}  // namespace

std::vector<int> weldPoints(const std::vector<Vec3>& points, double tolerance) {
    const std::size_t n = points.size();
    std::vector<int> rep(n);
    {
        // The copies of a point in an STL-like soup come from faces near each other in the file:
        // a small direct-mapped cache of recent first copies answers most lookups without
        // touching the large table (whose accesses are all cache misses).
        IdHashTable exact(n);
        std::vector<int> recent(1 << 14, -1);
        for (std::size_t i = 0; i < n; ++i) {
            const Vec3& p = points[i];
            const std::uint64_t hash = pointHash(p);
            int& cached = recent[std::size_t(mixBits(hash) >> 50)];
            if (cached >= 0 && points[std::size_t(cached)] == p) {
                rep[i] = cached;
                continue;
            }
            rep[i] = exact.findOrInsert(hash, int(i),
                                        [&](int r) { return points[std::size_t(r)] == p; });
            cached = rep[i];
        }
    }
    if (tolerance > 0.0) {
        weldDistinct(points, tolerance, rep);
        for (std::size_t i = 0; i < n; ++i) rep[i] = rep[rep[i]];  // duplicates follow their first
    }
    return rep;
}

}  // namespace shellforge::internal
