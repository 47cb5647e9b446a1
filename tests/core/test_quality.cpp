#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "geometry/surface.h"
#include "mesh/quality.h"
#include "mesh/structured_mesh.h"

using namespace shellforge;

TEST(Quality, AlphaOfKnownTriangles) {
    EXPECT_NEAR(triangleAlpha(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, std::sqrt(3.0) / 2, 0)), 1.0, 1e-14);
    EXPECT_NEAR(triangleAlpha(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)), std::sqrt(3.0) / 2, 1e-14);
    EXPECT_EQ(triangleAlpha(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)), 0.0);
    EXPECT_EQ(triangleAlpha(Vec3(1, 1, 1), Vec3(1, 1, 1), Vec3(1, 1, 1)), 0.0);
    // Scale invariant.
    EXPECT_NEAR(triangleAlpha(Vec3(0, 0, 0), Vec3(100, 0, 0), Vec3(0, 100, 0)), std::sqrt(3.0) / 2, 1e-14);
}

TEST(Quality, PlanarAlphaIsSignedByTurnAndMatchesTheSpatialOne) {
    const Vec2 a(0.3, -1.2), b(2.0, 0.1), c(0.7, 1.9);
    const double spatial = triangleAlpha(Vec3(a.x(), a.y(), 0), Vec3(b.x(), b.y(), 0), Vec3(c.x(), c.y(), 0));
    EXPECT_NEAR(triangleAlpha2d(a, b, c), spatial, 1e-15);   // counter-clockwise
    EXPECT_NEAR(triangleAlpha2d(a, c, b), -spatial, 1e-15);  // clockwise: inverted
    EXPECT_NEAR(triangleAlpha2d(Vec2(0, 0), Vec2(1, 0), Vec2(0.5, std::sqrt(3.0) / 2)), 1.0, 1e-14);
    EXPECT_EQ(triangleAlpha2d(Vec2(0, 0), Vec2(1, 1), Vec2(2, 2)), 0.0);
    EXPECT_EQ(triangleAlpha2d(Vec2(1, 1), Vec2(1, 1), Vec2(1, 1)), 0.0);
}

TEST(Quality, StatisticsAndHistogram) {
    const QualityStats s = qualityStats({0.05, 0.5, 0.5, 1.0});
    EXPECT_EQ(s.count, 4u);
    EXPECT_DOUBLE_EQ(s.mean, 0.5125);
    EXPECT_DOUBLE_EQ(s.min, 0.05);
    EXPECT_DOUBLE_EQ(s.max, 1.0);
    EXPECT_NEAR(s.stddev, std::sqrt((0.4625 * 0.4625 + 2 * 0.0125 * 0.0125 + 0.4875 * 0.4875) / 4), 1e-15);
    EXPECT_EQ(s.histogram[0], 1u);
    EXPECT_EQ(s.histogram[5], 2u);
    EXPECT_EQ(s.histogram[9], 1u);  // alpha = 1 falls in the last bin
    const QualityStats empty = qualityStats({});
    EXPECT_EQ(empty.count, 0u);
    EXPECT_EQ(empty.mean, 0.0);
}

namespace {

// Every face's alpha of a plane patch meshed m x n over a skewed parallelogram, so the faces
// differ from patch to patch.
std::vector<double> patchAlphas(const Vec3& u, const Vec3& v, int m, int n) {
    auto plane = makePlane(Vec3(0, 0, 0), u, v, 1e-9);
    const ShellMesh mesh = meshStructured(*plane, SideParameters::uniform(m, n), 1e-9);
    std::vector<double> alphas;
    for (auto f : mesh.mesh().faces()) alphas.push_back(mesh.faceAlpha(f));
    return alphas;
}

void expectSameStats(const QualityStats& pooled, const QualityStats& direct) {
    EXPECT_EQ(pooled.count, direct.count);
    EXPECT_EQ(pooled.histogram, direct.histogram);
    EXPECT_EQ(pooled.min, direct.min);
    EXPECT_EQ(pooled.max, direct.max);
    EXPECT_NEAR(pooled.mean, direct.mean, 1e-14);
    EXPECT_NEAR(pooled.stddev, direct.stddev, 1e-9);
}

}  // namespace

// The whole model's histogram is pooled from the surfaces' statistics: it must be what the
// statistics of all the faces together are. Parts of different sizes and means, so a mean or
// variance weighted by parts instead of by faces (or a sample variance) would show.
TEST(Quality, CombinedStatisticsAreThoseOfTheUnionOfTheFaces) {
    const std::vector<std::vector<double>> parts = {
        patchAlphas(Vec3(4, 0, 0), Vec3(0, 1, 0), 12, 3),    // stretched: low alphas
        patchAlphas(Vec3(1, 0, 0), Vec3(0.5, 0.9, 0), 4, 4),  // nearly equilateral
        patchAlphas(Vec3(2, 0, 0), Vec3(1.5, 1, 0), 7, 2),    // sheared
        {},                                                   // a surface with no kept face
        {0.999}};
    std::vector<QualityStats> stats;
    std::vector<double> all;
    for (const auto& part : parts) {
        stats.push_back(qualityStats(part));
        all.insert(all.end(), part.begin(), part.end());
    }
    const QualityStats direct = qualityStats(all);
    ASSERT_GT(direct.max - direct.min, 0.3);  // the parts really differ
    expectSameStats(combineQuality(stats), direct);
    // Order does not matter; an empty part at the front does not become the min or max.
    std::reverse(stats.begin(), stats.end());
    stats.insert(stats.begin(), QualityStats{});
    expectSameStats(combineQuality(stats), direct);
}

TEST(Quality, CombiningNothingOrOnePartChangesNothing) {
    const QualityStats none = combineQuality({});
    EXPECT_EQ(none.count, 0u);
    EXPECT_EQ(none.mean, 0.0);
    EXPECT_EQ(none.stddev, 0.0);
    EXPECT_EQ(combineQuality({QualityStats{}, QualityStats{}}).count, 0u);
    const QualityStats one = qualityStats({0.2, 0.4, 0.9});
    expectSameStats(combineQuality({one}), one);
    // Equal values: E[x^2] - mean^2 rounds to -5.6e-17 for 0.61, which must give stddev 0,
    // not NaN.
    const QualityStats equal = combineQuality({qualityStats({0.61, 0.61}), qualityStats({0.61})});
    EXPECT_EQ(equal.stddev, 0.0);
    EXPECT_EQ(equal.mean, 0.61);
}

TEST(Quality, MeanEdgeLengthOfAStructuredGridCountsEachEdgeOnce) {
    auto plane = makePlane(Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 1, 0), 1e-9);
    ShellMesh m = meshStructured(*plane, SideParameters::uniform(8, 4), 1e-9);
    // 9 x 5 nodes: 40 + 36 edges of 0.25 and 32 diagonals of 0.25 sqrt(2).
    const double expected = (76 * 0.25 + 32 * 0.25 * std::sqrt(2.0)) / 108.0;
    EXPECT_NEAR(meanEdgeLength(m), expected, 1e-12);
    // A removed region's edges do not count: nothing left.
    m.regions()[0].removed = true;
    EXPECT_EQ(meanEdgeLength(m), 0.0);
}
