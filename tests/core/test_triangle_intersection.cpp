#include <gtest/gtest.h>

#include <array>
#include <random>

#include "geometry/predicates.h"
#include "geometry/triangle_intersection.h"

namespace shellforge {
namespace {

using Tri = std::array<Vec3, 3>;

bool meet(const Tri& a, const Tri& b) {
    return trianglesIntersect(a[0], a[1], a[2], b[0], b[1], b[2]);
}

const Tri kBase{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};

TEST(TrianglesIntersect, CrossingAndSeparated) {
    EXPECT_TRUE(meet(kBase, {Vec3(0.2, 0.2, -1), Vec3(0.3, 0.2, 1), Vec3(0.2, 0.3, 1)}));
    EXPECT_FALSE(meet(kBase, {Vec3(0.2, 0.2, 0.1), Vec3(0.3, 0.2, 1), Vec3(0.2, 0.3, 1)}));
    // Through the plane but beside the triangle.
    EXPECT_FALSE(meet(kBase, {Vec3(2, 2, -1), Vec3(3, 2, 1), Vec3(2, 3, 1)}));
}

// A triangle lying within 1e-12 of the base's plane: whether it crosses is decided exactly.
TEST(TrianglesIntersect, NearlyCoplanarDecidedExactly) {
    const Tri crossing{Vec3(0.2, 0.2, 1e-12), Vec3(0.7, 0.1, -1e-12), Vec3(0.1, 0.7, 1e-12)};
    EXPECT_TRUE(meet(kBase, crossing));
    const Tri above{Vec3(0.2, 0.2, 1e-12), Vec3(0.7, 0.1, 1e-300), Vec3(0.1, 0.7, 1e-12)};
    EXPECT_FALSE(meet(kBase, above));
    // Touching with one corner exactly on the base counts (closed triangles).
    const Tri touching{Vec3(0.2, 0.2, 1e-12), Vec3(0.7, 0.1, 0.0), Vec3(0.1, 0.7, 1e-12)};
    EXPECT_TRUE(meet(kBase, touching));
    // The same corner just outside the base's edge x + y = 1 touches nothing.
    const Tri besideEdge{Vec3(0.2, 0.2, 1e-12), Vec3(0.5, 0.5 + 1e-15, 0.0), Vec3(0.1, 0.7, 1e-12)};
    EXPECT_FALSE(meet(kBase, besideEdge));
}

TEST(TrianglesIntersect, CoplanarOverlapTouchAndGap) {
    EXPECT_TRUE(meet(kBase, {Vec3(0.5, 0.5, 0), Vec3(-1, 0.2, 0), Vec3(0.2, -1, 0)}));  // overlap
    EXPECT_TRUE(
        meet(kBase, {Vec3(0.5, 0.5, 0), Vec3(1, 1, 0), Vec3(0.5, 2, 0)}));  // corner on edge
    EXPECT_FALSE(meet(kBase, {Vec3(0.51, 0.5, 0), Vec3(1, 1, 0), Vec3(0.5, 2, 0)}));      // gap
    EXPECT_TRUE(meet(kBase, {Vec3(0.1, 0.1, 0), Vec3(0.2, 0.1, 0), Vec3(0.1, 0.2, 0)}));  // inside
    // Star of David: no corner inside the other, only edge crossings.
    const Tri up{Vec3(0, 0, 5), Vec3(2, 0, 5), Vec3(1, 1.7, 5)};
    const Tri down{Vec3(0, 1.1, 5), Vec3(1, -0.6, 5), Vec3(2, 1.1, 5)};
    EXPECT_TRUE(meet(up, down));
}

TEST(TrianglesIntersect, SharedVertexAndEdgeVariants) {
    const Vec3 v(0, 0, 0), a1(1, 0, 0), a2(0, 1, 0);
    // The opposite edge dips through the base by 1e-12: a crossing.
    EXPECT_TRUE(
        trianglesIntersectBesidesVertex(v, a1, a2, Vec3(0.3, 0.2, -1e-12), Vec3(0.2, 0.3, 1e-12)));
    // Above the base, touching it only at v.
    EXPECT_FALSE(
        trianglesIntersectBesidesVertex(v, a1, a2, Vec3(0.3, 0.2, 1e-12), Vec3(0.2, 0.3, 1e-12)));
    // Coplanar, on the other side of v: only v in common.
    EXPECT_FALSE(trianglesIntersectBesidesVertex(v, a1, a2, Vec3(-1, 0, 0), Vec3(0, -1, 0)));
    // Coplanar, overlapping sectors.
    EXPECT_TRUE(trianglesIntersectBesidesVertex(v, a1, a2, Vec3(1, 1, 0), Vec3(2, 0.5, 0)));
    // Shared edge v a1: folded flat onto the base, folded by 1e-12, opened flat.
    EXPECT_TRUE(trianglesIntersectBesidesEdge(v, a1, a2, Vec3(0.5, 0.3, 0)));
    EXPECT_FALSE(trianglesIntersectBesidesEdge(v, a1, a2, Vec3(0.5, 0.3, 1e-12)));
    EXPECT_FALSE(trianglesIntersectBesidesEdge(v, a1, a2, Vec3(0.5, -0.3, 0)));
}

bool cross(const Tri& a, const Tri& b) {
    return trianglesCross(a[0], a[1], a[2], b[0], b[1], b[2]);
}

TEST(TrianglesCross, CrossingTouchingAndOverlapping) {
    EXPECT_TRUE(cross(kBase, {Vec3(0.2, 0.2, -1), Vec3(0.3, 0.2, 1), Vec3(0.2, 0.3, 1)}));
    // Nearly coplanar crossing.
    EXPECT_TRUE(
        cross(kBase, {Vec3(0.2, 0.2, 1e-12), Vec3(0.7, 0.1, -1e-12), Vec3(0.1, 0.7, 1e-12)}));
    // A corner on the base's interior, on its edge, on its corner: touching only.
    EXPECT_FALSE(cross(kBase, {Vec3(0.2, 0.2, 0), Vec3(0.3, 0.2, 1), Vec3(0.2, 0.3, 1)}));
    EXPECT_FALSE(cross(kBase, {Vec3(0.5, 0, 0), Vec3(0.3, 0.2, 1), Vec3(0.2, 0.3, 1)}));
    EXPECT_FALSE(cross(kBase, {Vec3(1, 0, 0), Vec3(0.3, 0.2, 1), Vec3(0.2, 0.3, 1)}));
    // An edge lying in the base's interior, the face standing up from it: touching.
    EXPECT_FALSE(cross(kBase, {Vec3(0.1, 0.1, 0), Vec3(0.3, 0.2, 0), Vec3(0.2, 0.2, 1)}));
    // ...but hanging through it: crossing.
    EXPECT_TRUE(cross(kBase, {Vec3(0.1, 0.1, 0.5), Vec3(0.3, 0.2, 0.5), Vec3(0.2, 0.2, -1)}));
    // Coplanar: overlapping, identical, sharing an edge on opposite sides, corner to corner.
    EXPECT_TRUE(cross(kBase, {Vec3(0.5, 0.5, 0), Vec3(-1, 0.2, 0), Vec3(0.2, -1, 0)}));
    EXPECT_TRUE(cross(kBase, kBase));
    EXPECT_FALSE(cross(kBase, {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0)}));
    EXPECT_FALSE(cross(kBase, {Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(2, 1, 0)}));
    // Sharing an edge: folded flat onto each other crosses, at an angle does not.
    EXPECT_TRUE(cross(kBase, {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 0.3, 0)}));
    EXPECT_FALSE(cross(kBase, {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 0.3, 1e-12)}));
    // Two triangles whose cuts coincide (both from z = -1 to 1 on the z axis), each ending on the
    // other's boundary: no end is inside the other, yet the interiors cross.
    const Tri xz{Vec3(0, -1, -1), Vec3(0, 1, -1), Vec3(0, 0, 1)};
    const Tri yz{Vec3(-1, 0, 1), Vec3(1, 0, 1), Vec3(0, 0, -1)};
    EXPECT_TRUE(meet(xz, yz));
    EXPECT_TRUE(cross(xz, yz));
}

TEST(TrianglesIntersect, SegmentThroughTriangle) {
    EXPECT_TRUE(segmentIntersectsTriangle(Vec3(0.2, 0.2, -1), Vec3(0.2, 0.2, 1), kBase[0], kBase[1],
                                          kBase[2]));
    EXPECT_TRUE(segmentIntersectsTriangle(Vec3(0.5, 0.5, -1), Vec3(0.5, 0.5, 1), kBase[0], kBase[1],
                                          kBase[2]));
    EXPECT_FALSE(segmentIntersectsTriangle(Vec3(0.5, 0.5 + 1e-15, -1), Vec3(0.5, 0.5 + 1e-15, 1),
                                           kBase[0], kBase[1], kBase[2]));
    EXPECT_FALSE(segmentIntersectsTriangle(Vec3(0.2, 0.2, 1e-300), Vec3(0.2, 0.2, 1), kBase[0],
                                           kBase[1], kBase[2]));
    // In the plane, crossing an edge.
    EXPECT_TRUE(
        segmentIntersectsTriangle(Vec3(-1, 0.5, 0), Vec3(2, 0.5, 0), kBase[0], kBase[1], kBase[2]));
}

// The answer does not depend on which triangle comes first, on the order of corners or on
// their orientation, over random triangles on a small integer grid (many coplanar, touching
// and collinear configurations).
TEST(TrianglesIntersect, IndependentOfOrderOnDegenerateConfigurations) {
    std::mt19937 rng(11);
    std::uniform_int_distribution<int> pick(0, 3);
    auto point = [&] { return Vec3(pick(rng), pick(rng), pick(rng) * 0.5); };
    int hits = 0, tested = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        const Tri a{point(), point(), point()}, b{point(), point(), point()};
        if ((a[1] - a[0]).cross(a[2] - a[0]).squaredNorm() == 0.0) continue;
        if ((b[1] - b[0]).cross(b[2] - b[0]).squaredNorm() == 0.0) continue;
        const bool expected = meet(a, b);
        ++tested;
        hits += expected;
        ASSERT_EQ(meet(b, a), expected) << trial;
        ASSERT_EQ(meet({a[1], a[2], a[0]}, {b[2], b[1], b[0]}), expected) << trial;
        ASSERT_EQ(meet({a[0], a[2], a[1]}, {b[1], b[0], b[2]}), expected) << trial;
        const bool crosses = cross(a, b);
        ASSERT_TRUE(!crosses || expected) << trial;  // crossing is a kind of meeting
        ASSERT_EQ(cross(b, a), crosses) << trial;
        ASSERT_EQ(cross({a[2], a[0], a[1]}, {b[0], b[2], b[1]}), crosses) << trial;
        const auto at = triangleIntersectionPoint(a[0], a[1], a[2], b[0], b[1], b[2]);
        ASSERT_EQ(at.has_value(), expected);
    }
    EXPECT_GT(hits, tested / 10);
    EXPECT_LT(hits, tested);
}

// An oracle with no floating-point shortcut: every sign from the exact predicates, the plain
// algorithm (six edge-triangle tests, or 2D tests when coplanar).
namespace oracle {

Vec2 drop(const Vec3& p, int axis) { return Vec2(p[(axis + 1) % 3], p[(axis + 2) % 3]); }

int axisOf(const Tri& t) {
    for (int axis = 0; axis < 3; ++axis)
        if (orientation(drop(t[0], axis), drop(t[1], axis), drop(t[2], axis)) != 0) return axis;
    return -1;
}

bool onSegment(const Vec2& p, const Vec2& q, const Vec2& r) {
    return std::min(p.x(), q.x()) <= r.x() && r.x() <= std::max(p.x(), q.x()) &&
           std::min(p.y(), q.y()) <= r.y() && r.y() <= std::max(p.y(), q.y());
}

bool segments2d(const Vec2& p1, const Vec2& p2, const Vec2& q1, const Vec2& q2) {
    const int d1 = orientation(p1, p2, q1), d2 = orientation(p1, p2, q2);
    const int d3 = orientation(q1, q2, p1), d4 = orientation(q1, q2, p2);
    if (d1 * d2 < 0 && d3 * d4 < 0) return true;
    return (d1 == 0 && onSegment(p1, p2, q1)) || (d2 == 0 && onSegment(p1, p2, q2)) ||
           (d3 == 0 && onSegment(q1, q2, p1)) || (d4 == 0 && onSegment(q1, q2, p2));
}

bool inside2d(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c) {
    const int s1 = orientation(a, b, p), s2 = orientation(b, c, p), s3 = orientation(c, a, p);
    return !((s1 > 0 || s2 > 0 || s3 > 0) && (s1 < 0 || s2 < 0 || s3 < 0));
}

bool segment(const Vec3& p, const Vec3& q, const Tri& t) {
    const int sp = orient3d(t[0], t[1], t[2], p), sq = orient3d(t[0], t[1], t[2], q);
    if (sp * sq > 0) return false;
    if (sp == 0 && sq == 0) {
        const int axis = axisOf(t);
        const Vec2 a = drop(t[0], axis), b = drop(t[1], axis), c = drop(t[2], axis);
        const Vec2 p2 = drop(p, axis), q2 = drop(q, axis);
        return inside2d(p2, a, b, c) || inside2d(q2, a, b, c) || segments2d(p2, q2, a, b) ||
               segments2d(p2, q2, b, c) || segments2d(p2, q2, c, a);
    }
    const int s1 = orient3d(p, q, t[0], t[1]), s2 = orient3d(p, q, t[1], t[2]),
              s3 = orient3d(p, q, t[2], t[0]);
    return !((s1 > 0 || s2 > 0 || s3 > 0) && (s1 < 0 || s2 < 0 || s3 < 0));
}

bool triangles(const Tri& a, const Tri& b) {
    for (int i = 0; i < 3; ++i)
        if (segment(a[i], a[(i + 1) % 3], b) || segment(b[i], b[(i + 1) % 3], a)) return true;
    return false;  // coplanar containment is seen by the edge tests (their 2D point tests)
}

}  // namespace oracle

// The floating-point shortcuts never change an answer: random triangles built to be nearly
// degenerate (corners on a plane up to rounding, offsets of a few ulps, tiny and huge scales,
// shared corners and edges) against the oracle.
TEST(TrianglesIntersect, ShortcutsAgreeWithTheExactOracle) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    const double scales[] = {1.0, 1e-200, 1e200, 1e-300, 3e5};
    int hits = 0, trials = 0;
    for (int trial = 0; trial < 15000; ++trial) {
        const double scale = scales[trial % 5];
        const Vec3 origin = scale * Vec3(unit(rng), unit(rng), unit(rng)) * (trial % 3);
        const Vec3 e1 = Vec3(unit(rng), unit(rng), unit(rng)),
                   e2 = Vec3(unit(rng), unit(rng), unit(rng));
        const Vec3 normal = e1.cross(e2);
        auto onPlane = [&] {  // a point of the plane origin + span(e1, e2), rounded
            Vec3 p = origin + scale * (unit(rng) * e1 + unit(rng) * e2);
            const int mode = int(rng() % 4);
            if (mode == 1) p += scale * 1e-16 * unit(rng) * normal;
            if (mode == 2) p[int(rng() % 3)] = std::nextafter(p[int(rng() % 3)], 0.0);
            return p;
        };
        Tri a{onPlane(), onPlane(), onPlane()}, b{onPlane(), onPlane(), onPlane()};
        if (trial % 7 == 0) b[2] = origin + scale * unit(rng) * normal;  // off the plane
        if (oracle::axisOf(a) < 0 || oracle::axisOf(b) < 0) continue;
        ++trials;
        const int share = trial % 4;  // 0: none, 1: a corner, 2: an edge
        if (share == 1) b[0] = a[0];
        if (share == 2) b[0] = a[0], b[1] = a[1];
        if (oracle::axisOf(b) < 0) continue;
        const bool expected = oracle::triangles(a, b);
        hits += expected;
        ASSERT_EQ(meet(a, b), expected) << trial;
        if (share == 1) {
            const bool beyond = oracle::segment(a[1], a[2], b) || oracle::segment(b[1], b[2], a);
            ASSERT_EQ(trianglesIntersectBesidesVertex(a[0], a[1], a[2], b[1], b[2]), beyond)
                << trial;
        }
        if (share == 2) {
            const int axis = oracle::axisOf(a);
            const Vec2 u = oracle::drop(a[0], axis), w = oracle::drop(a[1], axis);
            const int sp = orientation(u, w, oracle::drop(a[2], axis));
            const bool fold = orient3d(a[0], a[1], a[2], b[2]) == 0 &&
                              sp == orientation(u, w, oracle::drop(b[2], axis));
            ASSERT_EQ(trianglesIntersectBesidesEdge(a[0], a[1], a[2], b[2]), fold) << trial;
        }
    }
    EXPECT_GT(hits, trials / 10);
    EXPECT_LT(hits, trials - trials / 10);
}

}  // namespace
}  // namespace shellforge
