#pragma once
// The exact intersection of two triangles, one of each mesh, in symbolic form: which features
// (vertex, edge, interior) of each triangle the intersection points lie on. Decided by
// orient3d and, for points in a triangle's plane, by orientation() on the projection that drops
// the dominant coordinate of the triangle's normal (an exact projection, so the signs are those
// of the plane). Nothing here rounds: the caller constructs the coordinates of new points.
#include <array>
#include <cstdint>

#include "geometry/types.h"

namespace shellforge::boolean_internal {

// Where a point lies on a triangle: a corner, the open edge from corner `index` to corner
// index+1 (mod 3), the open interior, or outside.
struct Feature {
    enum Kind : std::int8_t { Outside = -1, Vertex = 0, Edge = 1, Face = 2 };
    Kind kind = Outside;
    std::int8_t index = 0;
    bool operator==(const Feature&) const = default;
};

// True when the feature lies on the closed edge `edge` (its corners included).
inline bool onClosedEdge(Feature f, int edge) {
    if (f.kind == Feature::Edge) return f.index == edge;
    if (f.kind == Feature::Vertex) return f.index == edge || f.index == (edge + 1) % 3;
    return false;
}

// True when both features lie on one closed edge: a segment between them is on the boundary.
inline bool onCommonEdge(Feature p, Feature q) {
    for (int e = 0; e < 3; ++e)
        if (onClosedEdge(p, e) && onClosedEdge(q, e)) return true;
    return false;
}

// A 2D projection that keeps orientation signs: drop coordinate `axis`, and swap the other two
// when `flip`, so that the triangle the projection was chosen for is counter-clockwise.
struct Projection {
    int axis = -1;  // -1: the triangle is exactly degenerate (collinear corners)
    bool flip = false;
    Vec2 operator()(const Vec3& p) const {
        const double u = p[(axis + 1) % 3], v = p[(axis + 2) % 3];
        return flip ? Vec2(v, u) : Vec2(u, v);
    }
};

// The projection for triangle t: the dominant axis of its normal, or another one whose exact
// projected orientation is not zero; axis -1 if the triangle is exactly degenerate.
Projection chooseProjection(const std::array<Vec3, 3>& t);

// Location of q (exactly in the plane of t) on t, through projection `proj`.
Feature locateInPlane(const std::array<Vec3, 3>& t, const Projection& proj, const Vec3& q);

// Location on t of the point where segment pq, whose ends lie strictly on opposite sides of t's
// plane, crosses that plane (three orient3d signs).
Feature locateCrossing(const std::array<Vec3, 3>& t, const Vec3& p, const Vec3& q);

// One intersection point of a pair: its feature on triangle a and on triangle b.
struct PairPoint {
    Feature onA, onB;
};

// The intersection of two non-coplanar triangles: 0, 1 or 2 points (2: a segment), described by
// their features on both. `sa` are the orient3d signs of a's corners against b's plane and `sb`
// those of b's corners against a's plane (not all zero, not all one strict sign).
struct PairIntersection {
    std::array<PairPoint, 4> points;  // candidates; duplicates possible, the caller merges them
    int count = 0;
};
PairIntersection intersectTransversal(const std::array<Vec3, 3>& a, const std::array<Vec3, 3>& b,
                                      const std::array<int, 3>& sa, const std::array<int, 3>& sb);

// New points in extended precision (long double), rounded to Vec3 for the output.
using PrecisePoint = std::array<long double, 3>;
inline Vec3 rounded(const PrecisePoint& p) {
    return Vec3(double(p[0]), double(p[1]), double(p[2]));
}

// Determinant values (not only signs) of orient3d and orientation, within about 1e-12 relative:
// long double, or exact integers on the doubles when the long double cancels too much.
long double orient3dValue(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
long double orientationValue(const Vec2& a, const Vec2& b, const Vec2& c);

// The point where segment pq, whose ends are strictly on opposite sides of t's plane, crosses it.
PrecisePoint edgePlanePoint(const Vec3& p, const Vec3& q, const std::array<Vec3, 3>& t);
// The point where edge pq of triangle a and edge rs of triangle b cross (they do, exactly):
// through the plane of the other triangle that one edge strictly crosses, or in a's plane.
PrecisePoint edgeEdgePoint(const Vec3& p, const Vec3& q, const Vec3& r, const Vec3& s,
                           const std::array<Vec3, 3>& a, const std::array<Vec3, 3>& b);

}  // namespace shellforge::boolean_internal
