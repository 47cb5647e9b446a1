#include <gtest/gtest.h>

#include <array>
#include <random>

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
        const auto at = triangleIntersectionPoint(a[0], a[1], a[2], b[0], b[1], b[2]);
        ASSERT_EQ(at.has_value(), expected);
    }
    EXPECT_GT(hits, tested / 10);
    EXPECT_LT(hits, tested);
}

}  // namespace
}  // namespace shellforge
