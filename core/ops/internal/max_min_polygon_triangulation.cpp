// Max-min triangulation of a simple polygon by dynamic programming over its diagonals.
#include "ops/internal/max_min_polygon_triangulation.h"

#include <algorithm>
#include <cstdint>
#include <utility>

#include "geometry/predicates.h"

namespace shellforge::boolean_internal {
namespace {

// Closed segments ab and cd meet (crossing, touching or overlapping), exactly.
bool segmentsMeet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
    const int o1 = orientation(a, b, c), o2 = orientation(a, b, d);
    const int o3 = orientation(c, d, a), o4 = orientation(c, d, b);
    if (o1 * o2 < 0 && o3 * o4 < 0) return true;
    auto within = [](const Vec2& p, const Vec2& q, const Vec2& r) {  // r on line pq: inside the box
        return std::min(p.x(), q.x()) <= r.x() && r.x() <= std::max(p.x(), q.x()) &&
               std::min(p.y(), q.y()) <= r.y() && r.y() <= std::max(p.y(), q.y());
    };
    return (o1 == 0 && within(a, b, c)) || (o2 == 0 && within(a, b, d)) || (o3 == 0 && within(c, d, a)) ||
           (o4 == 0 && within(c, d, b));
}

// The diagonal from corner i to corner j leaves i into the polygon's interior (strictly).
bool inCone(const std::vector<Vec2>& p, int i, int j) {
    const int n = int(p.size());
    const Vec2 &prev = p[std::size_t((i + n - 1) % n)], &at = p[std::size_t(i)], &next = p[std::size_t((i + 1) % n)];
    const Vec2& to = p[std::size_t(j)];
    if (orientation(prev, at, next) >= 0)  // convex or straight corner
        return orientation(at, to, prev) > 0 && orientation(to, at, next) > 0;
    return !(orientation(at, to, next) >= 0 && orientation(to, at, prev) >= 0);
}

// i < j, not neighbours: the segment lies inside the polygon, touching its boundary at i, j only.
bool isDiagonal(const std::vector<Vec2>& p, int i, int j) {
    const int n = int(p.size());
    if (!inCone(p, i, j) || !inCone(p, j, i)) return false;
    for (int k = 0; k < n; ++k) {
        const int l = (k + 1) % n;
        if (k == i || l == i || k == j || l == j) continue;
        if (segmentsMeet(p[std::size_t(i)], p[std::size_t(j)], p[std::size_t(k)], p[std::size_t(l)])) return false;
    }
    return true;
}

}  // namespace

std::vector<std::array<int, 3>> maxMinPolygonTriangulation(
    const std::vector<Vec2>& polygon, const std::function<double(int, int, int)>& quality) {
    const int n = int(polygon.size());
    if (n < 3) return {};
    auto at = [n](int i, int j) { return std::size_t(i) * std::size_t(n) + std::size_t(j); };
    // usable[i, j]: a polygon edge or a diagonal. score[i, j]: the best (min, sum) of the
    // sub-polygon i..j closed by the chord ij; min < 0: none. split: its apex.
    std::vector<std::uint8_t> usable(std::size_t(n) * std::size_t(n), 0);
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j)
            usable[at(i, j)] = j == i + 1 || (i == 0 && j == n - 1) || isDiagonal(polygon, i, j);
    using Score = std::pair<double, double>;
    std::vector<Score> score(std::size_t(n) * std::size_t(n), Score(-1.0, 0.0));
    std::vector<int> split(std::size_t(n) * std::size_t(n), -1);
    for (int i = 0; i + 1 < n; ++i) score[at(i, i + 1)] = Score(1.0, 0.0);
    for (int length = 2; length < n; ++length)
        for (int i = 0; i + length < n; ++i) {
            const int j = i + length;
            if (!usable[at(i, j)]) continue;
            Score best(-1.0, 0.0);
            for (int k = i + 1; k < j; ++k) {
                const Score &left = score[at(i, k)], &right = score[at(k, j)];
                if (left.first < 0.0 || right.first < 0.0) continue;
                if (orientation(polygon[std::size_t(i)], polygon[std::size_t(k)], polygon[std::size_t(j)]) <= 0) continue;
                const double q = quality(i, k, j);
                if (!(q > 0.0)) continue;
                const Score s(std::min({q, left.first, right.first}), q + left.second + right.second);
                if (s > best) best = s, split[at(i, j)] = k;
            }
            score[at(i, j)] = best;
        }
    if (score[at(0, n - 1)].first <= 0.0) return {};
    std::vector<std::array<int, 3>> out;
    out.reserve(std::size_t(n - 2));
    std::vector<std::pair<int, int>> stack{{0, n - 1}};
    while (!stack.empty()) {
        const auto [i, j] = stack.back();
        stack.pop_back();
        if (j - i < 2) continue;
        const int k = split[at(i, j)];
        out.push_back({i, k, j});
        stack.push_back({i, k}), stack.push_back({k, j});
    }
    return out;
}

}  // namespace shellforge::boolean_internal
