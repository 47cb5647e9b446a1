#include "mesh/internal/polygon_split.h"

#include <cmath>

#include "geometry/predicates.h"

namespace shellforge::internal {
namespace {

// Newell's normal: exact for a planar polygon, a best-fit normal for a warped one.
Vec3 newellNormal(const std::vector<Vec3>& points, const int* corners, int n) {
    Vec3 normal = Vec3::Zero();
    const Vec3& origin = points[corners[0]];  // differences keep the sum precise far from 0
    for (int i = 0; i < n; ++i) {
        const Vec3 a = points[corners[i]] - origin, b = points[corners[(i + 1) % n]] - origin;
        normal += Vec3((a.y() - b.y()) * (a.z() + b.z()), (a.z() - b.z()) * (a.x() + b.x()),
                       (a.x() - b.x()) * (a.y() + b.y()));
    }
    return normal;
}

// A strictly convex polygon, counter-clockwise, wound once: every turn is to the left, and every
// corner after the second is strictly left of the first edge and of the fan's previous ray (a
// polygon winding twice around would have to leave that half-plane).
bool strictlyConvex(const std::vector<Vec2>& q) {
    const int n = int(q.size());
    for (int i = 0; i < n; ++i) {
        if (orientation(q[i], q[(i + 1) % n], q[(i + 2) % n]) <= 0) return false;
    }
    for (int i = 2; i < n; ++i) {
        if (orientation(q[0], q[1], q[i]) <= 0 || orientation(q[0], q[i - 1], q[i]) <= 0)
            return false;
    }
    return true;
}

}  // namespace

bool splitPolygon(const std::vector<Vec3>& points, const int* corners, int n,
                  std::vector<std::array<int, 3>>& out, PolygonSplitScratch& scratch) {
    const Vec3 normal = newellNormal(points, corners, n);
    int axis = 0;
    for (int k = 1; k < 3; ++k) {
        if (std::fabs(normal[k]) > std::fabs(normal[axis])) axis = k;
    }
    if (normal[axis] == 0.0) return false;
    const bool reversed = normal[axis] < 0.0;  // clockwise in the projection
    auto& q = scratch.projected;
    q.clear();
    for (int i = 0; i < n; ++i) {
        const int k = reversed ? n - 1 - i : i;  // counter-clockwise order
        const Vec3& p = points[corners[k]];
        q.emplace_back(p[(axis + 1) % 3], p[(axis + 2) % 3]);
    }
    auto emit = [&](int i, int j, int k) {  // indices into q, counter-clockwise
        auto corner = [&](int m) { return corners[reversed ? n - 1 - m : m]; };
        if (reversed)
            out.push_back({corner(i), corner(k), corner(j)});
        else
            out.push_back({corner(i), corner(j), corner(k)});
    };
    if (strictlyConvex(q)) {
        for (int i = 1; i + 1 < n; ++i) emit(0, i, i + 1);
        return true;
    }
    PlanarDomain& domain = scratch.domain;
    domain.points = q;
    domain.boundary.clear();
    domain.constraints.clear();
    for (int i = 0; i < n; ++i) domain.boundary.push_back({i, (i + 1) % n});
    try {
        for (const auto& t : triangulateDomain(domain)) emit(t[0], t[1], t[2]);
    } catch (const TriangulationError&) {
        return false;  // crosses itself, repeats a point, or winds the wrong way
    }
    return true;
}

}  // namespace shellforge::internal
