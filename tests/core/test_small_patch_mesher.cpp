#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "geometry/predicates.h"
#include "mesh/quality.h"
#include "ops/internal/max_min_polygon_triangulation.h"
#include "ops/internal/small_patch_mesher.h"

namespace shellforge {
namespace {

using boolean_internal::maxMinPolygonTriangulation;
using boolean_internal::refineSmallPatch;
using boolean_internal::SmallPatchMesh;
using boolean_internal::SmallPatchOptions;

Vec3 lift(const Vec2& p) { return Vec3(p.x(), p.y(), 0.0); }

double alphaOf(const std::vector<Vec2>& p, const std::array<int, 3>& t) {
    return triangleAlpha(lift(p[std::size_t(t[0])]), lift(p[std::size_t(t[1])]), lift(p[std::size_t(t[2])]));
}

double worstAlpha(const std::vector<Vec2>& p, const std::vector<std::array<int, 3>>& tris) {
    double q = 1.0;
    for (const auto& t : tris) q = std::min(q, alphaOf(p, t));
    return q;
}

std::vector<std::array<int, 3>> steinerFree(const std::vector<Vec2>& p) {
    return maxMinPolygonTriangulation(p, [&](int i, int j, int k) { return alphaOf(p, {i, j, k}); });
}

// Point-in-polygon by crossing count (the test points are never on the boundary).
bool insidePolygon(const std::vector<Vec2>& polygon, const Vec2& q) {
    bool inside = false;
    for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
        const Vec2 &a = polygon[i], &b = polygon[j];
        if ((a.y() > q.y()) != (b.y() > q.y()) && q.x() < (b.x() - a.x()) * (q.y() - a.y()) / (b.y() - a.y()) + a.x())
            inside = !inside;
    }
    return inside;
}

// The invariants of a refined patch: the polygon's corners first and unchanged, every triangle
// counter-clockwise (exactly), the polygon's edges exactly the open edges (each once, in the
// polygon's direction), every inner edge shared by two triangles in opposite directions, the
// areas summing to the polygon's, every inserted point strictly inside the polygon, and the
// worst alpha no worse than the Steiner-free triangulation's.
void expectValidRefinement(const std::vector<Vec2>& polygon, const std::vector<std::array<int, 3>>& start,
                           const SmallPatchMesh& m) {
    ASSERT_GE(m.points.size(), polygon.size());
    for (std::size_t i = 0; i < polygon.size(); ++i) EXPECT_EQ(m.points[i], polygon[i]) << "corner " << i;
    std::map<std::pair<int, int>, int> directed;
    double area = 0.0;
    for (const auto& t : m.triangles) {
        const Vec2 &a = m.points[std::size_t(t[0])], &b = m.points[std::size_t(t[1])], &c = m.points[std::size_t(t[2])];
        EXPECT_EQ(orientation(a, b, c), 1) << "triangle " << t[0] << " " << t[1] << " " << t[2];
        area += 0.5 * ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
        for (int k = 0; k < 3; ++k) ++directed[{t[std::size_t(k)], t[std::size_t((k + 1) % 3)]}];
    }
    const int n = int(polygon.size());
    std::set<std::pair<int, int>> boundary;
    double polygonArea = 0.0;
    for (int i = 0; i < n; ++i) {
        const int j = (i + 1) % n;
        boundary.insert({i, j});
        polygonArea += 0.5 * (polygon[std::size_t(i)].x() * polygon[std::size_t(j)].y() -
                              polygon[std::size_t(j)].x() * polygon[std::size_t(i)].y());
        EXPECT_EQ(directed.count({i, j}), 1u) << "boundary edge " << i << "-" << j << " missing";
    }
    for (const auto& [e, count] : directed) {
        EXPECT_EQ(count, 1) << "edge " << e.first << "-" << e.second << " used twice in one direction";
        if (!boundary.count(e)) {
            EXPECT_EQ(directed.count({e.second, e.first}), 1u) << "open inner edge";
        }
    }
    EXPECT_NEAR(area, polygonArea, 1e-12 * polygonArea);
    for (std::size_t i = polygon.size(); i < m.points.size(); ++i)
        EXPECT_TRUE(insidePolygon(polygon, m.points[i])) << "Steiner point " << i << " outside the polygon";
    EXPECT_GE(worstAlpha(m.points, m.triangles), worstAlpha(polygon, start));
}

// A cut quad of a faceted sphere (from the sphere union's pass, in its plane's 2D frame): a short
// boundary edge (points 1-2, 0.0026 long beside edges of 0.07) leaves the best Steiner-free
// triangulation a sliver (alpha 0.04); a handful of points lift it past the floor.
const std::vector<Vec2> kCutQuad{{0, 0},
                                 {-0.050619242745124152, -0.049955471894129938},
                                 {-0.05291627150347674, -0.051210732514550134},
                                 {0.016066741262597006, -0.060662438148871338},
                                 {0.02855432411722119, 0.020896015336357959},
                                 {0.022254342213331654, 0.021962520706960233},
                                 {0.0044830634077790664, 0.0044242769334687654}};

TEST(SmallPatchMesher, LiftsTheSliverOfACutQuadPastTheFloor) {
    const auto start = steinerFree(kCutQuad);
    ASSERT_EQ(start.size(), kCutQuad.size() - 2);
    EXPECT_LT(worstAlpha(kCutQuad, start), 0.05);
    SmallPatchOptions options;
    const SmallPatchMesh m = refineSmallPatch(kCutQuad, start, options);
    expectValidRefinement(kCutQuad, start, m);
    EXPECT_GT(m.points.size(), kCutQuad.size());
    EXPECT_LE(m.points.size(), kCutQuad.size() + std::size_t(options.maxSteinerPoints));
    EXPECT_GE(worstAlpha(m.points, m.triangles), 0.1);  // measured: 0.15 with the defaults
}

TEST(SmallPatchMesher, AGoodTriangulationIsLeftAsItIs) {
    // A square's two triangles (alpha 0.87) are above the target: nothing inserted.
    const std::vector<Vec2> square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    const auto start = steinerFree(square);
    const SmallPatchMesh m = refineSmallPatch(square, start);
    EXPECT_EQ(m.points.size(), square.size());
    EXPECT_EQ(m.triangles, start);
}

TEST(SmallPatchMesher, ABudgetOfZeroInsertsNothing) {
    const auto start = steinerFree(kCutQuad);
    SmallPatchOptions options;
    options.maxSteinerPoints = 0;
    const SmallPatchMesh m = refineSmallPatch(kCutQuad, start, options);
    EXPECT_EQ(m.points.size(), kCutQuad.size());
    EXPECT_EQ(m.triangles, start);
}

TEST(SmallPatchMesher, AThinNonConvexPolygonStaysValidAndNeverWorse) {
    // A notched strip: reflex corners and long boundary edges (4 long, 0.3 high: the triangle on
    // the bottom edge stays a sliver whatever is inserted, since boundary edges are never split),
    // where candidates often fall outside.
    const std::vector<Vec2> strip{{0, 0}, {4, 0}, {4, 0.3}, {2.1, 0.3}, {2, 0.05}, {1.9, 0.3}, {0, 0.3}};
    const auto start = steinerFree(strip);
    ASSERT_EQ(start.size(), strip.size() - 2);
    SmallPatchOptions options;
    options.maxSteinerPoints = 12;
    options.targetAlpha = 0.5;
    const SmallPatchMesh m = refineSmallPatch(strip, start, options);
    expectValidRefinement(strip, start, m);
}

TEST(SmallPatchMesher, CollinearBoundaryRunsKeepEveryBoundaryPoint) {
    // A rectangle with curve points on its long sides (straight corners), one close to a corner.
    const std::vector<Vec2> rect{{0, 0}, {0.02, 0}, {1, 0}, {2, 0}, {2, 0.5}, {1.5, 0.5}, {0, 0.5}};
    const auto start = steinerFree(rect);
    ASSERT_EQ(start.size(), rect.size() - 2);
    const SmallPatchMesh m = refineSmallPatch(rect, start);
    expectValidRefinement(rect, start, m);
    EXPECT_GE(worstAlpha(m.points, m.triangles), 0.05);
}

}  // namespace
}  // namespace shellforge
