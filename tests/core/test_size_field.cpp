#include <gtest/gtest.h>

#include <array>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Eigenvalues>

#include "geometry/curve.h"
#include "mesh/metric.h"
#include "mesh/size_field.h"

using namespace shellforge;

namespace {

constexpr double kPi = 3.14159265358979323846;

// The size m asks for along `direction` (exact where direction is an eigenvector of m).
double sizeAlong(const Metric3& m, const Vec3& direction) { return 1.0 / metricLength(m, direction.normalized()); }
double sizeAlong(const Metric2& m, const Vec2& direction) { return 1.0 / metricLength(m, direction.normalized()); }

// Relative Frobenius distance.
template <class M>
double relativeDifference(const M& a, const M& b) {
    return (a - b).norm() / std::max(a.norm(), b.norm());
}

// The smallest eigenvalue of a symmetric matrix (>= -tol means positive semi-definite).
template <class M>
double smallestEigenvalue(const M& m) {
    return Eigen::SelfAdjointEigenSolver<M>(m).eigenvalues().minCoeff();
}

Metric2 randomMetric2(std::mt19937& rng) {
    std::uniform_real_distribution<double> size(0.1, 10.0), angle(0.0, kPi);
    const double a = angle(rng);
    Eigen::Matrix2d r;
    r << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
    const double h1 = size(rng), h2 = size(rng);
    return r * Eigen::Vector2d(1 / (h1 * h1), 1 / (h2 * h2)).asDiagonal() * r.transpose();
}

Metric3 randomMetric3(std::mt19937& rng) {
    std::uniform_real_distribution<double> size(0.1, 10.0), coord(-1.0, 1.0);
    const Eigen::Matrix3d q = Eigen::Matrix3d::NullaryExpr([&] { return coord(rng); }).householderQr().householderQ();
    const Eigen::Vector3d h(size(rng), size(rng), size(rng));
    return q * h.cwiseProduct(h).cwiseInverse().asDiagonal() * q.transpose();
}

SizeField uniformField(double h) {
    SizeFieldSpec spec;
    spec.defaultSize = h;
    return SizeField(spec, {});
}

// The field's metric rebuilt from the combination rule with the distances given analytically.
Metric3 referenceMetric(const SizeFieldSpec& spec, const Vec3& p) {
    Metric3 m = isotropicMetric3(spec.defaultSize);
    for (const AnisotropicZone& z : spec.anisotropic)
        if (!z.region || ((p.array() >= z.region->min.array()).all() && (p.array() <= z.region->max.array()).all())) {
            m = anisotropicMetric3(z.direction, z.size, z.across);
            break;
        }
    for (const PointAttractor& a : spec.points) {
        const double d = (p - a.point).norm();
        m = intersectMetrics(m, isotropicMetric3(d <= a.radius ? a.size : a.size + (spec.growth - 1) * (d - a.radius)));
    }
    if (spec.min || spec.max) m = clampSizes(m, spec.min.value_or(0.0), spec.max.value_or(1e300));
    return m;
}

}  // namespace

// ---- mesh/metric.h --------------------------------------------------------------------------

// A strip of triangles along x with one tiny size at x = 0: the H-correction bounds the growth
// along the strip to the factor per unit metric length, and a field already within the bound is
// left alone (0 vertices changed).
TEST(Metric, LimitMetricGrowthBoundsTheSizeGrowthAlongEdges) {
    std::vector<Vec3> points;
    std::vector<std::array<int, 3>> triangles;
    const int n = 60;
    for (int i = 0; i <= n; ++i) {
        points.emplace_back(0.05 * i, 0.0, 0.0);
        points.emplace_back(0.05 * i, 0.05, 0.0);
    }
    for (int i = 0; i < n; ++i) {
        triangles.push_back({2 * i, 2 * i + 2, 2 * i + 1});
        triangles.push_back({2 * i + 1, 2 * i + 2, 2 * i + 3});
    }
    std::vector<Metric3> metrics(points.size(), isotropicMetric3(1.0));
    metrics[0] = isotropicMetric3(0.01);
    const double growth = 1.3;
    const std::size_t changed = limitMetricGrowth(metrics, points, triangles, growth);
    EXPECT_GT(changed, 10u);
    auto sizeOf = [](const Metric3& m) { return 1.0 / std::sqrt(m(0, 0)); };
    for (const auto& t : triangles)
        for (int k = 0; k < 3; ++k) {
            const auto a = std::size_t(t[std::size_t(k)]), b = std::size_t(t[std::size_t((k + 1) % 3)]);
            const double l = metricLength(metrics[a], Vec3(points[b] - points[a]));
            EXPECT_LE(sizeOf(metrics[b]), sizeOf(metrics[a]) * std::pow(growth, l) * (1 + 1e-6));
        }
    EXPECT_NEAR(sizeOf(metrics[0]), 0.01, 1e-12);
    EXPECT_LT(sizeOf(metrics[2]), 0.05);  // pulled down next to the tiny size
    EXPECT_GT(sizeOf(metrics[2 * n]), 0.8);  // far away: nearly the field again
    // Already within the bound: nothing changes.
    std::vector<Metric3> again = metrics;
    EXPECT_EQ(limitMetricGrowth(again, points, triangles, growth), 0u);
}

TEST(Metric, IsotropicAndAnisotropicSizes) {
    EXPECT_TRUE(isotropicMetric3(0.5).isApprox(Metric3::Identity() * 4.0, 1e-15));
    const Metric3 m = anisotropicMetric3(Vec3(1, 1, 0), 0.2, 3.0);
    EXPECT_NEAR(sizeAlong(m, Vec3(1, 1, 0)), 0.2, 1e-14);
    EXPECT_NEAR(sizeAlong(m, Vec3(1, -1, 0)), 3.0, 1e-13);
    EXPECT_NEAR(sizeAlong(m, Vec3(0, 0, 1)), 3.0, 1e-13);
}

TEST(Metric, SurfaceMetricIsTheFirstFundamentalFormInTheSpaceMetric) {
    const Metric2 m = surfaceMetric(isotropicMetric3(0.5), Vec3(2, 0, 0), Vec3(0, 3, 0));
    EXPECT_NEAR(m(0, 0), 16.0, 1e-14);
    EXPECT_NEAR(m(1, 1), 36.0, 1e-14);
    EXPECT_EQ(m(0, 1), 0.0);
    // A chart vector's metric length is its image's length in the space metric.
    const Metric3 m3 = anisotropicMetric3(Vec3(1, 2, 3), 0.3, 1.7);
    const Vec3 su(1, 0.5, -0.2), sv(-0.3, 1, 0.4);
    const Metric2 ms = surfaceMetric(m3, su, sv);
    const Vec2 d(0.7, -1.1);
    EXPECT_NEAR(metricLength(ms, d), metricLength(m3, Vec3(d.x() * su + d.y() * sv)), 1e-13);
    EXPECT_EQ(ms(0, 1), ms(1, 0));
}

TEST(Metric, IntersectionOfCoaxialMetricsKeepsTheSmallerSizeInEachDirection) {
    // a: 2 along x, 1 along y; b: 1 along x, 3 along y -> 1 and 1.
    Metric2 a = Metric2::Zero(), b = Metric2::Zero();
    a.diagonal() << 1 / 4.0, 1.0;
    b.diagonal() << 1.0, 1 / 9.0;
    const Metric2 c = intersectMetrics(a, b);
    EXPECT_NEAR(sizeAlong(c, Vec2(1, 0)), 1.0, 1e-14);
    EXPECT_NEAR(sizeAlong(c, Vec2(0, 1)), 1.0, 1e-14);
    EXPECT_NEAR(c(0, 1), 0.0, 1e-15);
    // 3D: sizes (2, 0.5, 4) and (1, 1, 1) -> (1, 0.5, 1).
    const Metric3 a3 = Eigen::Vector3d(1 / 4.0, 4.0, 1 / 16.0).asDiagonal();
    const Metric3 c3 = intersectMetrics(a3, isotropicMetric3(1.0));
    EXPECT_NEAR(sizeAlong(c3, Vec3(1, 0, 0)), 1.0, 1e-14);
    EXPECT_NEAR(sizeAlong(c3, Vec3(0, 1, 0)), 0.5, 1e-14);
    EXPECT_NEAR(sizeAlong(c3, Vec3(0, 0, 1)), 1.0, 1e-14);
}

TEST(Metric, IntersectionIsSymmetricAndContainedInBothUnitBalls) {
    std::mt19937 rng(7);
    for (int i = 0; i < 200; ++i) {
        const Metric2 a = randomMetric2(rng), b = randomMetric2(rng);
        const Metric2 ab = intersectMetrics(a, b), ba = intersectMetrics(b, a);
        EXPECT_LT(relativeDifference(ab, ba), 1e-12);
        // Unit ball inside both: ab - a and ab - b positive semi-definite.
        EXPECT_GT(smallestEigenvalue(Metric2(ab - a)), -1e-12 * ab.norm());
        EXPECT_GT(smallestEigenvalue(Metric2(ab - b)), -1e-12 * ab.norm());
        // ... and no larger than needed: in the reduction's basis it equals one of them, so
        // its determinant is at most det a * det b / det(common) -- check the weaker bound
        // that it is smaller than the sum.
        EXPECT_GT(smallestEigenvalue(Metric2(a + b - ab)), -1e-12 * ab.norm());

        const Metric3 a3 = randomMetric3(rng), b3 = randomMetric3(rng);
        const Metric3 ab3 = intersectMetrics(a3, b3), ba3 = intersectMetrics(b3, a3);
        EXPECT_LT(relativeDifference(ab3, ba3), 1e-12);
        EXPECT_GT(smallestEigenvalue(Metric3(ab3 - a3)), -1e-12 * ab3.norm());
        EXPECT_GT(smallestEigenvalue(Metric3(ab3 - b3)), -1e-12 * ab3.norm());
        EXPECT_GT(smallestEigenvalue(Metric3(a3 + b3 - ab3)), -1e-12 * ab3.norm());
    }
}

TEST(Metric, IntersectionWithAMetricThatAsksForNothingSmallerIsExactlyTheOther) {
    std::mt19937 rng(11);
    for (int i = 0; i < 50; ++i) {
        const Metric3 a = randomMetric3(rng);
        const Metric3 coarse = isotropicMetric3(20.0);  // larger than every size of a
        EXPECT_EQ(intersectMetrics(a, coarse), a);
        EXPECT_EQ(intersectMetrics(coarse, a), a);
        EXPECT_EQ(intersectMetrics(a, a), a);
    }
}

TEST(Metric, ClampSizesBoundsEverySizeAndKeepsTheDirections) {
    // Sizes 0.1, 1, 10 along a rotated frame, clamped to [0.5, 2].
    const Eigen::Matrix3d q = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
    const Metric3 m = q * Eigen::Vector3d(100.0, 1.0, 0.01).asDiagonal() * q.transpose();
    const Metric3 c = clampSizes(m, 0.5, 2.0);
    EXPECT_NEAR(sizeAlong(c, q.col(0)), 0.5, 1e-13);
    EXPECT_NEAR(sizeAlong(c, q.col(1)), 1.0, 1e-13);
    EXPECT_NEAR(sizeAlong(c, q.col(2)), 2.0, 1e-13);
    // Open bounds change nothing.
    EXPECT_LT(relativeDifference(clampSizes(m, 0.0, std::numeric_limits<double>::infinity()), m), 1e-14);
    Metric2 m2 = Metric2::Zero();
    m2.diagonal() << 1 / 9.0, 1 / 0.04;
    const Metric2 c2 = clampSizes(m2, 0.5, 2.0);
    EXPECT_NEAR(sizeAlong(c2, Vec2(1, 0)), 2.0, 1e-13);
    EXPECT_NEAR(sizeAlong(c2, Vec2(0, 1)), 0.5, 1e-13);
}

TEST(Metric, EdgeLengthIsExactForAGeometricallyVaryingSize) {
    const Vec2 d(1.5, 0.0);
    const Metric2 ma = Metric2::Identity(), mb = Metric2::Identity() / 16.0;  // sizes 1 and 4
    // Size h(s) = 4^s along the edge: length integral of 1.5 / 4^s ds = 1.5 (1 - 1/4) / ln 4.
    const double exact = 1.5 * 0.75 / std::log(4.0);
    EXPECT_NEAR(metricEdgeLength(ma, mb, d), exact, 1e-14);
    EXPECT_NEAR(metricEdgeLength(mb, ma, d), exact, 1e-14);
    // Equal metrics: the plain metric length.
    EXPECT_NEAR(metricEdgeLength(ma, ma, d), 1.5, 1e-15);
    // Nearly equal: continuous with the mean.
    const Metric2 close = Metric2::Identity() * (1 + 1e-9);
    EXPECT_NEAR(metricEdgeLength(ma, close, d), 1.5 * (1 + 0.5 * (std::sqrt(1 + 1e-9) - 1)), 1e-14);
    EXPECT_EQ(metricEdgeLength(ma, mb, Vec2(0, 0)), 0.0);
}

TEST(Metric, AlphaIsOneForATriangleEquilateralInTheMetric) {
    const std::array<Metric2, 3> identity{Metric2::Identity(), Metric2::Identity(), Metric2::Identity()};
    const double s3 = std::sqrt(3.0);
    EXPECT_NEAR(metricAlpha({Vec2(0, 0), Vec2(1, 0), Vec2(0.5, s3 / 2)}, identity), 1.0, 1e-14);
    EXPECT_NEAR(metricAlpha({Vec2(0, 0), Vec2(1, 0), Vec2(0, 1)}, identity), s3 / 2, 1e-14);
    EXPECT_NEAR(metricAlpha({Vec2(0, 0), Vec2(0.5, s3 / 2), Vec2(1, 0)}, identity), -1.0, 1e-14);  // clockwise
    EXPECT_EQ(metricAlpha({Vec2(0, 0), Vec2(1, 0), Vec2(2, 0)}, identity), 0.0);
    EXPECT_EQ(metricAlpha({Vec2(1, 1), Vec2(1, 1), Vec2(1, 1)}, identity), 0.0);
    // Size 0.5 along u: the chart triangle squeezed by 2 in u is equilateral in the metric.
    Metric2 stretched = Metric2::Zero();
    stretched.diagonal() << 4.0, 1.0;
    const std::array<Metric2, 3> m{stretched, stretched, stretched};
    EXPECT_NEAR(metricAlpha({Vec2(0, 0), Vec2(0.5, 0), Vec2(0.25, s3 / 2)}, m), 1.0, 1e-14);
    EXPECT_NEAR(metricAlpha({Vec2(0, 0), Vec2(1, 0), Vec2(0.5, s3 / 2)}, m), 0.8, 1e-14);  // lengths^2 4, 1.75, 1.75; sqrt det 2
    // The worst vertex decides.
    const std::array<Metric2, 3> mixed{Metric2::Identity(), stretched, Metric2::Identity()};
    EXPECT_NEAR(metricAlpha({Vec2(0, 0), Vec2(1, 0), Vec2(0.5, s3 / 2)}, mixed), 0.8, 1e-14);
}

// ---- the size field -------------------------------------------------------------------------

TEST(SizeField, UniformFieldIsIdentityOverSizeSquared) {
    const SizeField field = uniformField(0.25);
    EXPECT_TRUE(field.spec().isUniform());
    for (const Vec3& p : {Vec3(0, 0, 0), Vec3(1e3, -7, 3), Vec3(-1, 2, -3)}) {
        EXPECT_EQ(field.metric(p), Metric3::Identity() * 16.0);
        EXPECT_EQ(field.metric(p, 5.0), Metric3::Identity() * 16.0);  // no chord: curvature ignored
    }
    EXPECT_EQ(field.smallestSize(), 0.25);
}

TEST(SizeField, AZoneIsAnisotropicInsideItsBoxAndTheDefaultHoldsOutside) {
    SizeFieldSpec spec;
    spec.defaultSize = 2.0;
    spec.anisotropic.push_back({Vec3(1, 1, 0), 0.2, 1.0, Box3{Vec3(0, 0, 0), Vec3(1, 1, 1)}});
    spec.anisotropic.push_back({Vec3(0, 0, 1), 0.05, 0.5, Box3{Vec3(0.5, 0.5, 0.5), Vec3(3, 3, 3)}});
    const SizeField field(spec, {});
    const Metric3 inside = field.metric(Vec3(0.7, 0.7, 0.7));  // in both boxes: the first wins
    EXPECT_NEAR(sizeAlong(inside, Vec3(1, 1, 0)), 0.2, 1e-13);
    EXPECT_NEAR(sizeAlong(inside, Vec3(1, -1, 0)), 1.0, 1e-13);
    EXPECT_NEAR(sizeAlong(inside, Vec3(0, 0, 1)), 1.0, 1e-13);
    const Metric3 second = field.metric(Vec3(2, 2, 2));
    EXPECT_NEAR(sizeAlong(second, Vec3(0, 0, 1)), 0.05, 1e-14);
    EXPECT_NEAR(sizeAlong(second, Vec3(1, 0, 0)), 0.5, 1e-14);
    EXPECT_EQ(field.metric(Vec3(-0.1, 0.5, 0.5)), isotropicMetric3(2.0));
    EXPECT_EQ(field.metric(Vec3(4, 4, 4)), isotropicMetric3(2.0));
    // The box is closed.
    EXPECT_EQ(field.metric(Vec3(0, 0, 0)), anisotropicMetric3(Vec3(1, 1, 0), 0.2, 1.0));
    EXPECT_EQ(field.smallestSize(), 0.05);

    // A zone without a box holds every point.
    spec.anisotropic.assign({{Vec3(0, 1, 0), 0.3, 0.6, std::nullopt}});
    const SizeField everywhere(spec, {});
    EXPECT_EQ(everywhere.metric(Vec3(1e4, -1e4, 3)), anisotropicMetric3(Vec3(0, 1, 0), 0.3, 0.6));
}

TEST(SizeField, PointAttractorGrowsLinearlyFromItsRadius) {
    SizeFieldSpec spec;
    spec.defaultSize = 1.0;
    spec.growth = 1.3;
    spec.points.push_back({Vec3(1, 2, 3), 0.1, 0.5});
    const SizeField field(spec, {});
    const Vec3 dir = Vec3(2, -1, 2).normalized();
    const auto sizeAt = [&](double d) { return sizeAlong(field.metric(Vec3(1, 2, 3) + d * dir), Vec3(1, 0, 0)); };
    EXPECT_NEAR(sizeAt(0.0), 0.1, 1e-14);
    EXPECT_NEAR(sizeAt(0.5), 0.1, 1e-14);   // d = radius
    EXPECT_NEAR(sizeAt(1.5), 0.4, 1e-14);   // d = radius + 1: size + growth - 1
    EXPECT_NEAR(sizeAt(2.5), 0.7, 1e-14);
    EXPECT_NEAR(sizeAt(3.5), 1.0, 1e-13);   // where it meets the default
    EXPECT_EQ(field.metric(Vec3(1, 2, 3) + 10.0 * dir), isotropicMetric3(1.0));  // far away: the default
    // Isotropic everywhere.
    const Metric3 m = field.metric(Vec3(1, 2, 3) + 1.5 * dir);
    EXPECT_LT(relativeDifference(m, isotropicMetric3(0.4)), 1e-14);
    EXPECT_EQ(field.smallestSize(), 0.1);
}

TEST(SizeField, AttractorAndBaseIntersectToTheSmallerSizeInEachDirection) {
    SizeFieldSpec spec;
    spec.defaultSize = 2.0;
    spec.growth = 1.5;
    spec.anisotropic.push_back({Vec3(1, 0, 0), 0.2, 2.0, Box3{Vec3(-5, -5, -5), Vec3(5, 5, 0)}});
    spec.points.push_back({Vec3(0, 0, 0), 0.3, 1.0});
    const SizeField field(spec, {});
    // d = 2 inside the zone: attractor size 0.8; along x the zone's 0.2 wins.
    const Metric3 m = field.metric(Vec3(0, 0, -2));
    EXPECT_NEAR(sizeAlong(m, Vec3(1, 0, 0)), 0.2, 1e-13);
    EXPECT_NEAR(sizeAlong(m, Vec3(0, 1, 0)), 0.8, 1e-13);
    EXPECT_NEAR(sizeAlong(m, Vec3(0, 0, 1)), 0.8, 1e-13);
    // d = 2 outside the zone: the attractor's 0.8 beats the default 2 in every direction.
    EXPECT_LT(relativeDifference(field.metric(Vec3(0, 0, 2)), isotropicMetric3(0.8)), 1e-14);
    // Two attractors: the nearer (smaller) one wins.
    spec.points.push_back({Vec3(0, 0, 3), 0.1, 0.0});
    const SizeField two(spec, {});
    EXPECT_LT(relativeDifference(two.metric(Vec3(0, 0, 2)), isotropicMetric3(0.6)), 1e-14);
    EXPECT_LT(relativeDifference(two.metric(Vec3(0, 0, 0.9)), isotropicMetric3(0.3)), 1e-14);
}

// The cut-off that skips far attractors must not change a single bit.
TEST(SizeField, SkippingFarAttractorsGivesTheFullEvaluation) {
    SizeFieldSpec spec;
    spec.defaultSize = 1.0;
    spec.growth = 1.25;
    spec.max = 0.97;
    spec.anisotropic.push_back({Vec3(1, 2, 0), 0.1, 0.7, Box3{Vec3(-1, -1, -1), Vec3(1, 1, 1)}});
    spec.points.push_back({Vec3(0.5, 0, 0), 0.05, 0.2});
    spec.points.push_back({Vec3(-2, 1, 0), 0.2, 0.0});
    spec.points.push_back({Vec3(0, 0, 3), 2.0, 0.0});  // never smaller than the base
    const SizeField field(spec, {});
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> coord(-4.0, 4.0);
    for (int i = 0; i < 2000; ++i) {
        const Vec3 p(coord(rng), coord(rng), coord(rng));
        EXPECT_EQ(field.metric(p), referenceMetric(spec, p)) << p.transpose();
    }
}

TEST(SizeField, CurvatureSizeOnASphereIsSqrtOfEightChordRadius) {
    SizeFieldSpec spec;
    spec.defaultSize = 1.0;
    spec.chord = 0.01;
    const SizeField field(spec, {});
    for (double radius : {2.0, 5.0, 10.0}) {
        const double expected = std::sqrt(8.0 * 0.01 * radius);
        const Metric3 m = field.metric(Vec3(radius, 0, 0), 1.0 / radius);
        EXPECT_NEAR(sizeAlong(m, Vec3(0, 1, 0)), expected, 1e-13 * expected);
        EXPECT_LT(relativeDifference(m, isotropicMetric3(expected)), 1e-14);
        // The chord of that size on a circle of the radius deviates from it by about `chord`.
        const double sagitta = radius - std::sqrt(radius * radius - expected * expected / 4);
        EXPECT_NEAR(sagitta, 0.01, 0.01 * expected / radius);
    }
    // The sign of the curvature does not matter; a plane asks for nothing.
    EXPECT_EQ(field.metric(Vec3(0, 0, 0), -0.5), field.metric(Vec3(0, 0, 0), 0.5));
    EXPECT_EQ(field.metric(Vec3(0, 0, 0), 0.0), isotropicMetric3(1.0));
    // Curvature so small that its size exceeds the default: the default.
    EXPECT_EQ(field.metric(Vec3(0, 0, 0), 1e-4), isotropicMetric3(1.0));
    // A chord beyond half the radius: the size stops at the diameter.
    spec.chord = 5.0;
    spec.defaultSize = 100.0;
    const SizeField coarse(spec, {});
    EXPECT_NEAR(sizeAlong(coarse.metric(Vec3(0, 0, 0), 0.5), Vec3(1, 0, 0)), 4.0, 1e-13);
}

TEST(SizeField, MinAndMaxClampEverySize) {
    SizeFieldSpec spec;
    spec.defaultSize = 10.0;
    spec.max = 3.0;
    spec.min = 0.1;
    spec.growth = 2.0;
    spec.points.push_back({Vec3(0, 0, 0), 0.01, 0.5});
    spec.anisotropic.push_back({Vec3(0, 0, 1), 0.05, 20.0, Box3{Vec3(50, 50, 50), Vec3(51, 51, 51)}});
    const SizeField field(spec, {});
    EXPECT_LT(relativeDifference(field.metric(Vec3(100, 0, 0)), isotropicMetric3(3.0)), 1e-14);
    EXPECT_LT(relativeDifference(field.metric(Vec3(0, 0, 0)), isotropicMetric3(0.1)), 1e-14);
    const Metric3 zone = field.metric(Vec3(50.5, 50.5, 50.5));
    EXPECT_NEAR(sizeAlong(zone, Vec3(0, 0, 1)), 0.1, 1e-14);
    EXPECT_NEAR(sizeAlong(zone, Vec3(1, 0, 0)), 3.0, 1e-13);
    EXPECT_EQ(field.smallestSize(), 0.1);
    // Only max: the smallest size is the smallest asked for, clamped by max.
    spec.min.reset();
    EXPECT_EQ(SizeField(spec, {}).smallestSize(), 0.01);
    spec.points.clear();
    spec.anisotropic.clear();
    EXPECT_EQ(SizeField(spec, {}).smallestSize(), 3.0);
}

TEST(SizeField, CurveAttractorOnALineMeasuresTheExactDistanceAndTangent) {
    const auto line = makeLine(Vec3(0, 0, 0), Vec3(10, 0, 0), 1e-9);
    SizeFieldSpec spec;
    spec.defaultSize = 10.0;
    spec.growth = 1.2;
    spec.curves.push_back({"keel", 0.5, 1.0, 0.3});
    const SizeField field(spec, {line.get()});
    // d = 4 from (3, 0, 0): across 0.5 + 0.2 * 3 = 1.1, along 0.3 + 0.6 = 0.9.
    const Metric3 m = field.metric(Vec3(3, 4, 0));
    EXPECT_NEAR(sizeAlong(m, Vec3(0, 1, 0)), 1.1, 1e-12);
    EXPECT_NEAR(sizeAlong(m, Vec3(0, 0, 1)), 1.1, 1e-12);
    EXPECT_NEAR(sizeAlong(m, Vec3(1, 0, 0)), 0.9, 1e-12);
    EXPECT_NEAR(m(0, 1), 0.0, 1e-13);
    // Within the radius: the attractor's sizes.
    const Metric3 near = field.metric(Vec3(7, 0.3, -0.4));
    EXPECT_NEAR(sizeAlong(near, Vec3(1, 0, 0)), 0.3, 1e-13);
    EXPECT_NEAR(sizeAlong(near, Vec3(0, 3, -4)), 0.5, 1e-13);
    // Beyond the end: the distance to the end point, sqrt(4 + 9) (tangent still x).
    const double d = std::sqrt(13.0);
    const Metric3 beyond = field.metric(Vec3(12, 3, 0));
    EXPECT_NEAR(sizeAlong(beyond, Vec3(0, 1, 0)), 0.5 + 0.2 * (d - 1), 1e-12);
    EXPECT_NEAR(sizeAlong(beyond, Vec3(1, 0, 0)), 0.3 + 0.2 * (d - 1), 1e-12);
    // Without `along`: isotropic.
    spec.curves[0].along.reset();
    const SizeField iso(spec, {line.get()});
    EXPECT_LT(relativeDifference(iso.metric(Vec3(3, 4, 0)), isotropicMetric3(1.1)), 1e-12);
    EXPECT_EQ(iso.smallestSize(), 0.5);
    EXPECT_EQ(field.smallestSize(), 0.3);
}

namespace {

// An arc attractor's sizes at p checked against the analytic distance and tangent: size and
// along equal, grown with rate 1 from a zero radius, so the sizes are the distance plus
// `size` and `along`.
void expectArcSizes(const SizeField& field, const Vec3& center, double radius, double sweep, const Vec3& p) {
    const Vec3 q = p - center;
    double phi = std::atan2(q.y(), q.x());
    if (phi < 0) phi += 2 * kPi;
    double distance, tangentAngle;
    if (phi <= sweep) {
        const double r = std::hypot(q.x(), q.y());
        distance = std::hypot(r - radius, q.z());
        tangentAngle = phi;
    } else {
        const Vec3 start = center + Vec3(radius, 0, 0);
        const Vec3 end = center + radius * Vec3(std::cos(sweep), std::sin(sweep), 0);
        const double ds = (p - start).norm(), de = (p - end).norm();
        distance = std::min(ds, de);
        tangentAngle = ds < de ? 0.0 : sweep;
    }
    const Metric3 m = field.metric(p);
    const Vec3 tangent(-std::sin(tangentAngle), std::cos(tangentAngle), 0);
    // Sizes: across 0.2 + d, along 0.1 + d (growth 2, radius 0).
    const double across = sizeAlong(m, Vec3(0, 0, 1).cross(tangent)), along = sizeAlong(m, tangent);
    EXPECT_NEAR(across - 0.2, distance, 1e-9 * distance + 1e-13) << p.transpose();
    EXPECT_NEAR(along - 0.1, distance, 1e-9 * distance + 1e-13) << p.transpose();
    EXPECT_NEAR(sizeAlong(m, Vec3(0, 0, 1)), 0.2 + distance, 1e-9 * distance + 1e-13) << p.transpose();
}

}  // namespace

TEST(SizeField, CurveAttractorOnAnArcMeasuresTheExactDistanceAndTangent) {
    const Vec3 center(1, -2, 0.5);
    const double radius = 5.0;
    SizeFieldSpec spec;
    spec.defaultSize = 1e6;
    spec.growth = 2.0;
    spec.curves.push_back({"arc", 0.2, 0.0, 0.1});
    // A quarter (a short polyline, scanned), 300 degrees and a full circle (an R-tree of chords).
    for (double sweepDeg : {90.0, 300.0, 360.0}) {
        const double sweep = sweepDeg * kPi / 180;
        const auto arc = makeArc(center, center + Vec3(radius, 0, 0),
                                 center + radius * Vec3(std::cos(sweep), std::sin(sweep), 0), Vec3(0, 0, 1),
                                 sweepDeg, 1e-9);
        const SizeField field(spec, {arc.get()});
        std::mt19937 rng(5);
        std::uniform_real_distribution<double> coord(-12.0, 12.0), near(-0.3, 0.3);
        for (int i = 0; i < 500; ++i)
            expectArcSizes(field, center, radius, sweep, center + Vec3(coord(rng), coord(rng), coord(rng)));
        // Close to the arc (within a few per cent of the radius) and on it.
        std::uniform_real_distribution<double> angle(0.0, sweep);
        for (int i = 0; i < 500; ++i) {
            const double a = angle(rng);
            const Vec3 onArc = center + radius * Vec3(std::cos(a), std::sin(a), 0);
            expectArcSizes(field, center, radius, sweep, onArc + Vec3(near(rng), near(rng), near(rng)));
        }
        const Metric3 on = field.metric(center + radius * Vec3(std::cos(0.5), std::sin(0.5), 0));
        EXPECT_NEAR(sizeAlong(on, Vec3(-std::sin(0.5), std::cos(0.5), 0)), 0.1, 1e-12);
    }
}

// A wiggly spline (an R-tree of many pieces): the distance is the global minimum, no more than
// the distance to any of 200000 dense samples and at most their spacing's sagitta below it.
TEST(SizeField, CurveAttractorOnASplineFindsTheGlobalMinimum) {
    std::vector<Vec3> knots;
    for (int i = 0; i < 40; ++i) knots.emplace_back(i * 0.5, std::sin(i * 0.7), 0.3 * std::cos(i * 0.3));
    const auto spline = makeSpline(knots, 1e-9);
    SizeFieldSpec spec;
    spec.defaultSize = 1e6;
    spec.growth = 2.0;
    spec.curves.push_back({"spline", 0.5, 0.0, std::nullopt});
    const SizeField field(spec, {spline.get()});
    std::vector<Vec3> dense;
    for (int i = 0; i <= 200000; ++i) dense.push_back(spline->point(i / 200000.0));
    double spacing = 0.0;
    for (std::size_t i = 1; i < dense.size(); ++i) spacing = std::max(spacing, (dense[i] - dense[i - 1]).norm());
    std::mt19937 rng(13);
    std::uniform_real_distribution<double> x(-3.0, 23.0), yz(-2.5, 2.5);
    for (int i = 0; i < 300; ++i) {
        const Vec3 p(x(rng), yz(rng), yz(rng));
        double bruteForce = std::numeric_limits<double>::infinity();
        for (const Vec3& q : dense) bruteForce = std::min(bruteForce, (q - p).squaredNorm());
        bruteForce = std::sqrt(bruteForce);
        const double distance = sizeAlong(field.metric(p), Vec3(1, 0, 0)) - 0.5;
        EXPECT_LE(distance, bruteForce + 1e-12) << p.transpose();
        EXPECT_GE(distance, bruteForce - spacing * spacing) << p.transpose();
    }
}

// The cut-off of far curve attractors against the combination rule with the exact distance to
// a line: equal to rounding near the line, the base exactly far from it.
TEST(SizeField, SkippingFarCurveAttractorsGivesTheFullEvaluation) {
    const Vec3 a(-1, 0.5, 0), b(3, 1.5, 1);
    const auto line = makeLine(a, b, 1e-9);
    SizeFieldSpec spec;
    spec.defaultSize = 1.0;
    spec.growth = 1.3;
    spec.anisotropic.push_back({Vec3(0, 0, 1), 0.2, 0.8, Box3{Vec3(-1, -1, -1), Vec3(1, 1, 1)}});
    spec.curves.push_back({"line", 0.05, 0.3, 0.15});
    const SizeField field(spec, {line.get()});
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> coord(-5.0, 5.0);
    int skipped = 0;
    for (int i = 0; i < 2000; ++i) {
        const Vec3 p(coord(rng), coord(rng), coord(rng));
        Metric3 expected = isotropicMetric3(spec.defaultSize);
        const AnisotropicZone& z = spec.anisotropic[0];
        if ((p.array() >= z.region->min.array()).all() && (p.array() <= z.region->max.array()).all())
            expected = anisotropicMetric3(z.direction, z.size, z.across);
        const Metric3 base = expected;
        const double s = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
        const double d = (a + s * (b - a) - p).norm();
        const auto grown = [&](double h) { return d <= 0.3 ? h : h + 0.3 * (d - 0.3); };
        expected = intersectMetrics(expected, anisotropicMetric3(b - a, grown(0.15), grown(0.05)));
        const Metric3 m = field.metric(p);
        EXPECT_LT(relativeDifference(m, expected), 1e-10) << p.transpose();
        if (grown(0.05) >= 1.0) {
            EXPECT_EQ(m, base) << p.transpose();
            ++skipped;
        }
    }
    EXPECT_GT(skipped, 500);  // the far case is exercised
}

TEST(SizeField, CurveAttractorOnAPolylineFindsTheNearestPiece) {
    // An L whose corner is a break point; a long zigzag (R-tree).
    const auto ell = makePolyline({Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(4, 3, 0)}, 1e-9);
    std::vector<Vec3> zig;
    for (int i = 0; i <= 60; ++i) zig.emplace_back(i, (i % 2) * 1.0, 0.0);
    const auto zigzag = makePolyline(zig, 1e-9);
    SizeFieldSpec spec;
    spec.defaultSize = 1e6;
    spec.growth = 2.0;
    spec.curves.push_back({"ell", 0.5, 0.0, std::nullopt});
    spec.curves.push_back({"zigzag", 1e5, 0.0, std::nullopt});  // asks for nothing near the L
    const SizeField field(spec, {ell.get(), zigzag.get()});
    EXPECT_NEAR(sizeAlong(field.metric(Vec3(2, -1.5, 0)), Vec3(1, 0, 0)), 2.0, 1e-12);
    EXPECT_NEAR(sizeAlong(field.metric(Vec3(5, 1, 2)), Vec3(1, 0, 0)), 0.5 + std::sqrt(5.0), 1e-12);
    EXPECT_NEAR(sizeAlong(field.metric(Vec3(5, -1, 0)), Vec3(1, 0, 0)), 0.5 + std::sqrt(2.0), 1e-12);
    EXPECT_NEAR(sizeAlong(field.metric(Vec3(3, 1, 0)), Vec3(1, 0, 0)), 1.5, 1e-12);

    SizeFieldSpec zspec = spec;
    zspec.curves = {{"zigzag", 0.1, 0.0, std::nullopt}};
    const SizeField zfield(zspec, {zigzag.get()});
    // Above the apex (31, 1): distance 2; over the middle of a piece: to the line x - y = 30.
    EXPECT_NEAR(sizeAlong(zfield.metric(Vec3(31, 3, 0)), Vec3(1, 0, 0)), 2.1, 1e-12);
    EXPECT_NEAR(sizeAlong(zfield.metric(Vec3(30.5, 0.5, 4)), Vec3(1, 0, 0)), 4.1, 1e-12);
    const Vec3 p(40.2, 0.5, 0.0);  // near the piece (40, 0)-(41, 1)
    EXPECT_NEAR(sizeAlong(zfield.metric(p), Vec3(1, 0, 0)), 0.1 + std::abs(p.x() - p.y() - 40) / std::sqrt(2.0),
                1e-12);
}

TEST(SizeField, BadSpecsThrowNamingTheField) {
    const auto line = makeLine(Vec3(0, 0, 0), Vec3(1, 0, 0), 1e-9);
    const auto expectError = [&](const SizeFieldSpec& spec, std::vector<const Curve*> curves,
                                 const std::string& message) {
        try {
            SizeField field(spec, curves);
            ADD_FAILURE() << "no error for " << message;
        } catch (const GeometryError& e) {
            EXPECT_EQ(std::string(e.what()), message);
        }
    };
    SizeFieldSpec good;
    good.defaultSize = 1.0;
    good.points = {{Vec3(0, 0, 0), 0.1, 0.0}, {Vec3(1, 0, 0), 0.1, 1.0}};
    good.curves = {{"keel", 0.1, 0.5, 0.2}};
    good.anisotropic = {{Vec3(0, 0, 1), 0.1, 0.2, Box3{Vec3(0, 0, 0), Vec3(1, 1, 1)}}};
    EXPECT_NO_THROW(SizeField(good, {line.get()}));

    auto s = good;
    s.defaultSize = 0.0;
    expectError(s, {line.get()}, "size field: default must be > 0, got 0");
    s = good;
    s.defaultSize = std::nan("");
    expectError(s, {line.get()}, "size field: default must be > 0, got nan");
    s = good;
    s.min = -1.0;
    expectError(s, {line.get()}, "size field: min must be > 0, got -1");
    s = good;
    s.min = 2.0;
    s.max = 1.0;
    expectError(s, {line.get()}, "size field: min must be <= max (1), got 2");
    s = good;
    s.growth = 1.0;
    expectError(s, {line.get()}, "size field: growth must be > 1, got 1");
    s = good;
    s.chord = 0.0;
    expectError(s, {line.get()}, "size field: chord must be > 0, got 0");
    s = good;
    s.points[1].radius = -1.0;
    expectError(s, {line.get()}, "size field: points[1].radius must be >= 0, got -1");
    s = good;
    s.points[0].size = 0.0;
    expectError(s, {line.get()}, "size field: points[0].size must be > 0, got 0");
    s = good;
    s.points[1].point = Vec3(0, std::numeric_limits<double>::infinity(), 0);
    expectError(s, {line.get()}, "size field: points[1].point must be finite, got (0, inf, 0)");
    s = good;
    s.curves[0].along = -0.5;
    expectError(s, {line.get()}, "size field: curves[0] ('keel').along must be > 0, got -0.5");
    s = good;
    s.curves[0].radius = -2.0;
    expectError(s, {line.get()}, "size field: curves[0] ('keel').radius must be >= 0, got -2");
    s = good;
    s.anisotropic[0].direction = Vec3(0, 0, 0);
    expectError(s, {line.get()}, "size field: anisotropic[0].direction must be a non-zero vector, got (0, 0, 0)");
    s = good;
    s.anisotropic[0].across = 0.0;
    expectError(s, {line.get()}, "size field: anisotropic[0].across must be > 0, got 0");
    s = good;
    s.anisotropic[0].region->min = Vec3(0, 2, 0);
    expectError(s, {line.get()},
                "size field: anisotropic[0].region.min must be <= region.max (1, 1, 1) in every coordinate, got (0, 2, 0)");
    expectError(good, {}, "size field: 1 curve attractors but 0 curves given");
    expectError(good, {nullptr}, "size field: curves[0] ('keel') has no curve (null)");
}

TEST(SizeField, EvaluationIsDeterministicAndThreadSafe) {
    std::vector<Vec3> knots;
    for (int i = 0; i < 40; ++i) knots.emplace_back(i * 0.5, std::sin(i * 0.7), 0.3 * std::cos(i * 0.3));
    const auto spline = makeSpline(knots, 1e-9);
    SizeFieldSpec spec;
    spec.defaultSize = 1.0;
    spec.chord = 0.01;
    spec.max = 0.9;
    spec.points = {{Vec3(3, 0, 0), 0.05, 0.5}, {Vec3(10, 1, 0), 0.1, 0.0}};
    spec.curves = {{"spline", 0.02, 0.1, 0.08}};
    spec.anisotropic = {{Vec3(1, 0, 1), 0.1, 0.5, Box3{Vec3(5, -2, -2), Vec3(8, 2, 2)}}};
    const SizeField a(spec, {spline.get()});
    SizeField b(spec, {spline.get()});
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> x(-2.0, 22.0), yz(-2.0, 2.0), k(0.0, 3.0);
    std::vector<Vec3> points;
    std::vector<double> curvatures;
    for (int i = 0; i < 4000; ++i) {
        points.emplace_back(x(rng), yz(rng), yz(rng));
        curvatures.push_back(k(rng));
    }
    std::vector<Metric3> serial;
    for (std::size_t i = 0; i < points.size(); ++i) {
        serial.push_back(a.metric(points[i], curvatures[i]));
        ASSERT_EQ(serial.back(), b.metric(points[i], curvatures[i]));
        ASSERT_TRUE(serial.back().allFinite());
        ASSERT_GT(smallestEigenvalue(serial.back()), 0.0);
    }
    std::vector<Metric3> threaded(points.size());
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
        threads.emplace_back([&, t] {
            for (std::size_t i = t; i < points.size(); i += 4) threaded[i] = a.metric(points[i], curvatures[i]);
        });
    for (std::thread& t : threads) t.join();
    for (std::size_t i = 0; i < points.size(); ++i) EXPECT_EQ(threaded[i], serial[i]) << i;
    // A moved field evaluates the same.
    SizeField moved = std::move(b);
    EXPECT_EQ(moved.metric(points[0], curvatures[0]), serial[0]);
}

// Not a timing assertion: prints evaluations per second for the report.
TEST(SizeField, MicroBenchmark) {
    std::vector<Vec3> knots;
    for (int i = 0; i < 40; ++i) knots.emplace_back(i * 0.5, std::sin(i * 0.7), 0.3 * std::cos(i * 0.3));
    const auto spline = makeSpline(knots, 1e-9);
    SizeFieldSpec plain;
    plain.defaultSize = 0.5;
    plain.chord = 0.01;
    SizeFieldSpec points = plain;
    points.points = {{Vec3(3, 0, 0), 0.05, 0.5}, {Vec3(10, 1, 0), 0.1, 0.0}};
    SizeFieldSpec curve = plain;
    curve.curves = {{"spline", 0.02, 0.1, 0.08}};
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> x(-2.0, 22.0), yz(-2.0, 2.0);
    std::vector<Vec3> samples;
    for (int i = 0; i < 100000; ++i) samples.emplace_back(x(rng), yz(rng), yz(rng));
    const auto run = [&](const char* name, const SizeField& field) {
        double sink = 0.0;
        // Processor time, not wall time: the machine is shared.
        const std::clock_t start = std::clock();
        for (const Vec3& p : samples) sink += field.metric(p, 2.0)(0, 0);  // curvature size 0.2: intersected every time
        const double seconds = double(std::clock() - start) / CLOCKS_PER_SEC;
        std::printf("[ bench    ] %-28s %10.0f metric()/s of CPU time (checksum %.6g)\n", name, samples.size() / seconds, sink);
        EXPECT_TRUE(std::isfinite(sink));
    };
    run("no attractor", SizeField(plain, {}));
    run("2 point attractors", SizeField(points, {}));
    run("1 curve attractor (spline)", SizeField(curve, {spline.get()}));
}
