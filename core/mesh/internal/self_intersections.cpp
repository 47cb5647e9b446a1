#include "mesh/internal/self_intersections.h"

#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <boost/iterator/function_output_iterator.hpp>

#include "geometry/triangle_intersection.h"

namespace shellforge::internal {
namespace {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using BgPoint = bg::model::point<double, 3, bg::cs::cartesian>;
using BgBox = bg::model::box<BgPoint>;
using Entry = std::pair<BgBox, int>;

BgBox faceBox(const std::vector<Vec3>& points, const Triangle& t) {
    const Vec3& a = points[std::size_t(t[0])];
    const Vec3 lo = a.cwiseMin(points[std::size_t(t[1])]).cwiseMin(points[std::size_t(t[2])]);
    const Vec3 hi = a.cwiseMax(points[std::size_t(t[1])]).cwiseMax(points[std::size_t(t[2])]);
    return BgBox(BgPoint(lo.x(), lo.y(), lo.z()), BgPoint(hi.x(), hi.y(), hi.z()));
}

}  // namespace

bool facesIntersect(const std::vector<Vec3>& points, const Triangle& a, const Triangle& b) {
    // Corners of a found in b: ia[k] is the position in a, ib[k] in b.
    int ia[3], ib[3], shared = 0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (a[i] == b[j]) ia[shared] = i, ib[shared] = j, ++shared;
    auto P = [&](int v) -> const Vec3& { return points[std::size_t(v)]; };
    if (shared == 0) {
        return trianglesIntersect(P(a[0]), P(a[1]), P(a[2]), P(b[0]), P(b[1]), P(b[2]));
    }
    if (shared == 1) {
        const int i = ia[0], j = ib[0];
        return trianglesIntersectBesidesVertex(P(a[i]), P(a[(i + 1) % 3]), P(a[(i + 2) % 3]),
                                               P(b[(j + 1) % 3]), P(b[(j + 2) % 3]));
    }
    if (shared == 2) {
        const int p = a[3 - ia[0] - ia[1]], q = b[3 - ib[0] - ib[1]];
        return trianglesIntersectBesidesEdge(P(a[ia[0]]), P(a[ia[1]]), P(p), P(q));
    }
    return false;  // the same three vertices: a duplicate, which the repair removed
}

int findSelfIntersections(const std::vector<Vec3>& points, const std::vector<Triangle>& triangles,
                          const std::function<void(int, int, const Vec3&)>& onPair) {
    std::vector<Entry> entries;
    entries.reserve(triangles.size());
    for (std::size_t f = 0; f < triangles.size(); ++f)
        entries.emplace_back(faceBox(points, triangles[f]), int(f));
    const bgi::rtree<Entry, bgi::rstar<16, 4>> tree(entries.begin(), entries.end());  // packing
    int count = 0;
    for (std::size_t f = 0; f < triangles.size(); ++f) {
        const Triangle& a = triangles[f];
        auto visit = [&](const Entry& e) {
            if (e.second <= int(f)) return;
            const Triangle& b = triangles[std::size_t(e.second)];
            if (!facesIntersect(points, a, b)) return;
            ++count;
            auto P = [&](const Triangle& t, int i) -> const Vec3& { return points[std::size_t(t[i])]; };
            const auto at = triangleIntersectionPoint(P(a, 0), P(a, 1), P(a, 2), P(b, 0), P(b, 1), P(b, 2));
            onPair(int(f), e.second, at.value_or(P(a, 0)));
        };
        tree.query(bgi::intersects(entries[f].first), boost::make_function_output_iterator(visit));
    }
    return count;
}

}  // namespace shellforge::internal
