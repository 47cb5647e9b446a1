#include <gtest/gtest.h>

#include "geometry/predicates.h"
#include "mesh/quality.h"
#include "ops/internal/max_min_polygon_triangulation.h"

namespace shellforge {
namespace {

using boolean_internal::maxMinPolygonTriangulation;

std::vector<std::array<int, 3>> triangulate(const std::vector<Vec2>& p) {
    return maxMinPolygonTriangulation(p, [&](int i, int j, int k) {
        auto lift = [&](int v) { return Vec3(p[std::size_t(v)].x(), p[std::size_t(v)].y(), 0.0); };
        return triangleAlpha(lift(i), lift(j), lift(k));
    });
}

double area(const std::vector<Vec2>& p, const std::array<int, 3>& t) {
    const Vec2 a = p[std::size_t(t[0])], b = p[std::size_t(t[1])], c = p[std::size_t(t[2])];
    return 0.5 * ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
}

TEST(MaxMinPolygonTriangulation, PicksTheDiagonalThatAvoidsTheSliver) {
    // A kite: the short diagonal 1-3 makes two good triangles, the long one 0-2 two slivers.
    const std::vector<Vec2> p{{0, 0}, {1, -0.1}, {2, 0}, {1, 0.1}};
    const auto tris = triangulate(p);
    ASSERT_EQ(tris.size(), 2u);
    for (const auto& t : tris) {
        EXPECT_GT(area(p, t), 0.0);
        EXPECT_TRUE(std::find(t.begin(), t.end(), 1) != t.end() && std::find(t.begin(), t.end(), 3) != t.end());
    }
}

TEST(MaxMinPolygonTriangulation, NonConvexPolygonGetsOnlyInnerDiagonals) {
    // An L: every triangle counter-clockwise and the areas sum to the polygon's (3).
    const std::vector<Vec2> p{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
    const auto tris = triangulate(p);
    ASSERT_EQ(tris.size(), 4u);
    double sum = 0.0;
    for (const auto& t : tris) {
        EXPECT_EQ(orientation(p[std::size_t(t[0])], p[std::size_t(t[1])], p[std::size_t(t[2])]), 1);
        sum += area(p, t);
    }
    EXPECT_NEAR(sum, 3.0, 1e-12);
}

TEST(MaxMinPolygonTriangulation, CollinearCornersAreNeverATriangle) {
    // Three collinear points only: no triangulation of positive area.
    EXPECT_TRUE(triangulate({{0, 0}, {1, 0}, {2, 0}}).empty());
    EXPECT_TRUE(triangulate({{0, 0}, {1, 0}}).empty());
}

}  // namespace
}  // namespace shellforge
