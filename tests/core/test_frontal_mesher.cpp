#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <functional>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "geometry/predicates.h"
#include "mesh/constrained_triangulation.h"
#include "mesh/frontal_mesher.h"
#include "mesh/metric.h"
#include "mesh/quality.h"

using namespace shellforge;

namespace {

class FunctionMetric final : public MetricField2 {
public:
    explicit FunctionMetric(std::function<Metric2(const Vec2&)> f) : m_f(std::move(f)) {}
    Metric2 at(const Vec2& p) const override { return m_f(p); }

private:
    std::function<Metric2(const Vec2&)> m_f;
};

class UniformMetric final : public MetricField2 {
public:
    explicit UniformMetric(const Metric2& m) : m_m(m) {}
    Metric2 at(const Vec2&) const override { return m_m; }

private:
    Metric2 m_m;
};

Metric2 isotropic(double h) { return Metric2::Identity() / (h * h); }

// Appends a closed loop through `corners` (in order), each side split into pieces of about
// `spacing(p)` (marched along the side), as boundary edges.
void addLoop(FrontalDomain& d, const std::vector<Vec2>& corners,
             const std::function<double(const Vec2&)>& spacing) {
    const int first = static_cast<int>(d.points.size());
    for (std::size_t k = 0; k < corners.size(); ++k) {
        const Vec2 a = corners[k], b = corners[(k + 1) % corners.size()];
        const double length = (b - a).norm();
        std::vector<double> ts{0.0};
        for (double t = 0.0;;) {
            t += spacing(a + t * (b - a)) / length;
            if (t >= 1.0) break;
            ts.push_back(t);
        }
        // Even out the last piece over the side.
        const double scale = 1.0 / (ts.back() + spacing(b) / length);
        for (const double t : ts) d.points.push_back(a + t * scale * (b - a));
    }
    const int last = static_cast<int>(d.points.size());
    for (int i = first; i < last; ++i) d.boundary.push_back({i, i + 1 == last ? first : i + 1});
}

void addSquare(FrontalDomain& d, double x0, double y0, double x1, double y1, double h,
               bool hole = false) {
    std::vector<Vec2> corners{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    if (hole) std::reverse(corners.begin(), corners.end());
    addLoop(d, corners, [h](const Vec2&) { return h; });
}

void addCircle(FrontalDomain& d, const Vec2& c, double r, double h, bool hole) {
    const int n = static_cast<int>(std::ceil(2.0 * std::numbers::pi * r / h));
    const int first = static_cast<int>(d.points.size());
    for (int k = 0; k < n; ++k) {
        const double a = (hole ? -1.0 : 1.0) * 2.0 * std::numbers::pi * k / n;
        d.points.push_back(c + r * Vec2(std::cos(a), std::sin(a)));
    }
    for (int k = 0; k < n; ++k) d.boundary.push_back({first + k, first + (k + 1) % n});
}

std::uint64_t key(int a, int b) {
    return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
}

// Every invariant of the result: input points first and unchanged, every triangle strictly
// counter-clockwise, every directed boundary edge in exactly one triangle, every other edge in
// exactly two (opposite ways), constraints present, every point used.
void expectValidMesh(const FrontalDomain& d, const FrontalResult& r) {
    ASSERT_GE(r.points.size(), d.points.size());
    for (std::size_t i = 0; i < d.points.size(); ++i)
        ASSERT_EQ(r.points[i], d.points[i]) << "input point " << i;
    std::map<std::uint64_t, int> directed;
    std::vector<char> used(r.points.size(), 0);
    for (const auto& t : r.triangles) {
        for (const int v : t) {
            ASSERT_GE(v, 0);
            ASSERT_LT(v, static_cast<int>(r.points.size()));
            used[v] = 1;
        }
        ASSERT_GT(orientation(r.points[t[0]], r.points[t[1]], r.points[t[2]]), 0)
            << "triangle " << t[0] << " " << t[1] << " " << t[2];
        for (int i = 0; i < 3; ++i)
            ASSERT_EQ(++directed[key(t[i], t[(i + 1) % 3])], 1) << "a directed edge twice";
    }
    for (std::size_t v = 0; v < used.size(); ++v)
        ASSERT_TRUE(used[v]) << "point " << v << " unused";
    std::map<std::uint64_t, char> isBoundary;
    for (const auto& e : d.boundary) {
        ASSERT_TRUE(directed.count(key(e[0], e[1])))
            << "boundary edge " << e[0] << " " << e[1] << " missing";
        ASSERT_FALSE(directed.count(key(e[1], e[0])))
            << "boundary edge " << e[0] << " " << e[1] << " inside";
        isBoundary[key(e[0], e[1])] = 1;
    }
    for (const auto& e : d.constraints) {
        EXPECT_TRUE(directed.count(key(e[0], e[1])) && directed.count(key(e[1], e[0])))
            << "constraint edge " << e[0] << " " << e[1] << " missing";
    }
    for (const auto& [k, count] : directed) {
        const int a = static_cast<int>(k >> 32), b = static_cast<int>(k & 0xffffffffu);
        if (!isBoundary.count(k)) {
            ASSERT_TRUE(directed.count(key(b, a))) << "edge " << a << " " << b << " has one side";
        }
    }
}

struct Figures {
    double meanAlpha = 0.0, minAlpha = 1.0, edgesInRange = 0.0;
    std::size_t edges = 0;
};

// Quality in the metric (alpha~ with the vertices' metrics; the Lau-Lo alpha when the metric is
// isotropic and uniform) and the share of edges of metric length in [0.7, 1.3].
Figures measure(const FrontalResult& r, const MetricField2& metric, bool euclidean) {
    Figures f;
    std::vector<Metric2> m;
    for (const Vec2& p : r.points) m.push_back(metric.at(p));
    std::vector<double> alphas;
    std::map<std::uint64_t, char> seen;
    std::size_t inRange = 0;
    for (const auto& t : r.triangles) {
        const std::array<Vec2, 3> p{r.points[t[0]], r.points[t[1]], r.points[t[2]]};
        alphas.push_back(euclidean ? triangleAlpha(Vec3(p[0].x(), p[0].y(), 0),
                                                   Vec3(p[1].x(), p[1].y(), 0),
                                                   Vec3(p[2].x(), p[2].y(), 0))
                                   : metricAlpha(p, {m[t[0]], m[t[1]], m[t[2]]}));
        for (int i = 0; i < 3; ++i) {
            const int a = std::min(t[i], t[(i + 1) % 3]), b = std::max(t[i], t[(i + 1) % 3]);
            if (!seen.emplace(key(a, b), 1).second) continue;
            const double l = metricEdgeLength(m[a], m[b], r.points[b] - r.points[a]);
            inRange += l >= 0.7 && l <= 1.3;
        }
    }
    const QualityStats s = qualityStats(alphas);
    f.meanAlpha = s.mean;
    f.minAlpha = s.min;
    f.edges = seen.size();
    f.edgesInRange = double(inRange) / double(seen.size());
    return f;
}

void report(const char* name, const FrontalResult& r, const Figures& f) {
    std::printf(
        "[ figures  ] %s: %zu nodes, %zu triangles, mean alpha %.4f, min alpha %.4f, edges in "
        "[0.7, 1.3] %.2f%%, "
        "front %.3f s, enhancement %.3f s\n",
        name, r.points.size(), r.triangles.size(), f.meanAlpha, f.minAlpha, 100.0 * f.edgesInRange,
        r.times.front, r.times.enhancement);
}

void expectSameMesh(const FrontalResult& a, const FrontalResult& b) {
    ASSERT_EQ(a.points.size(), b.points.size());
    ASSERT_EQ(a.triangles, b.triangles);
    for (std::size_t i = 0; i < a.points.size(); ++i) ASSERT_EQ(a.points[i], b.points[i]);
}

}  // namespace

TEST(FrontalMesher, AUniformMetricOnTheUnitSquareGivesNearlyEquilateralUnitTriangles) {
    const double h = 0.02;
    FrontalDomain d;
    addSquare(d, 0, 0, 1, 1, h);
    const UniformMetric metric(isotropic(h));
    const FrontalResult r = meshFrontal(d, metric);
    expectValidMesh(d, r);
    const Figures f = measure(r, metric, true);
    report("unit square h=0.02", r, f);
    EXPECT_GE(f.meanAlpha, 0.98);
    EXPECT_GE(f.minAlpha, 0.8);  // the last step lifts the worst triangles
    EXPECT_GE(f.edgesInRange, 0.97);
    const double expected = 1.0 / (h * h * std::sqrt(3.0) / 4.0);
    EXPECT_NEAR(double(r.triangles.size()), expected, 0.1 * expected);
    expectSameMesh(r, meshFrontal(d, metric));
}

TEST(FrontalMesher, ASquareWithACircularHoleMeshesAroundIt) {
    const double h = 0.05;
    FrontalDomain d;
    addSquare(d, 0, 0, 2, 2, h);
    addCircle(d, {1.0, 1.0}, 0.4, h, true);
    const UniformMetric metric(isotropic(h));
    const FrontalResult r = meshFrontal(d, metric);
    expectValidMesh(d, r);
    const Figures f = measure(r, metric, true);
    report("square with hole h=0.05", r, f);
    EXPECT_GE(f.meanAlpha, 0.98);
    EXPECT_GE(f.minAlpha, 0.8);
    expectSameMesh(r, meshFrontal(d, metric));
}

TEST(FrontalMesher, ACrackAndSeveralHolesAreEdgesOfTheMesh) {
    const double h = 0.04;
    FrontalDomain d;
    addSquare(d, 0, 0, 2, 1, h);
    addSquare(d, 0.2, 0.2, 0.5, 0.5, h, true);
    addCircle(d, {1.5, 0.5}, 0.2, h, true);
    addCircle(d, {1.0, 0.75}, 0.1, h, true);
    // A crack: a polyline from the bottom boundary's point nearest (0.8, 0) up into the domain.
    int bottom = 0;
    for (int i = 0; i < static_cast<int>(d.points.size()); ++i)
        if (d.points[i].y() == 0.0 &&
            std::abs(d.points[i].x() - 0.8) < std::abs(d.points[bottom].x() - 0.8))
            bottom = i;
    int previous = bottom;
    for (int k = 1; k <= 10; ++k) {
        d.points.push_back(d.points[bottom] + Vec2(0.01 * k, h * k));
        const int v = static_cast<int>(d.points.size()) - 1;
        d.constraints.push_back({previous, v});
        previous = v;
    }
    const UniformMetric metric(isotropic(h));
    const FrontalResult r = meshFrontal(d, metric);
    expectValidMesh(d, r);
    const Figures f = measure(r, metric, true);
    report("crack and holes h=0.04", r, f);
    EXPECT_GE(f.meanAlpha, 0.95);
    EXPECT_GE(f.minAlpha, 0.75);
    expectSameMesh(r, meshFrontal(d, metric));
}

namespace {
double gradedSize(const Vec2& p) {
    return std::min(0.1, 0.005 + 0.2 * (p - Vec2(0.3, 0.4)).norm());
}
}  // namespace

TEST(FrontalMesher, AGradedMetricIsFollowed) {
    FrontalDomain d;
    addLoop(d, {{0, 0}, {1, 0}, {1, 1}, {0, 1}}, gradedSize);
    const FunctionMetric metric([](const Vec2& p) { return isotropic(gradedSize(p)); });
    const FrontalResult r = meshFrontal(d, metric);
    expectValidMesh(d, r);
    const Figures f = measure(r, metric, false);
    report("graded 0.005..0.1", r, f);
    EXPECT_GE(f.minAlpha, 0.6);
    EXPECT_GE(f.meanAlpha, 0.9);
    EXPECT_GE(f.edgesInRange, 0.9);
    expectSameMesh(r, meshFrontal(d, metric));
}

TEST(FrontalMesher, AnAnisotropicMetricGivesTrianglesEquilateralInIt) {
    FrontalDomain d;
    const Metric2 m = Eigen::Vector2d(1.0 / (0.1 * 0.1), 1.0 / (0.02 * 0.02)).asDiagonal();
    // Sides along x in pieces of 0.1, along y in pieces of 0.02: unit length in the metric.
    const std::vector<Vec2> corners{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    for (int side = 0; side < 4; ++side) {
        const Vec2 a = corners[side], b = corners[(side + 1) % 4];
        const int n = side % 2 == 0 ? 10 : 50;
        for (int k = 0; k < n; ++k) d.points.push_back(a + (b - a) * (double(k) / n));
    }
    for (int i = 0; i < static_cast<int>(d.points.size()); ++i)
        d.boundary.push_back({i, (i + 1) % static_cast<int>(d.points.size())});
    const UniformMetric metric(m);
    const FrontalResult r = meshFrontal(d, metric);
    expectValidMesh(d, r);
    const Figures f = measure(r, metric, false);
    report("anisotropic 0.1 x 0.02", r, f);
    EXPECT_GE(f.meanAlpha, 0.9);
    EXPECT_GE(f.edgesInRange, 0.95);
    expectSameMesh(r, meshFrontal(d, metric));
}

TEST(FrontalMesher, TooFineAMetricIsRefusedWithTheNodeCountItAsksFor) {
    FrontalDomain d;
    addSquare(d, 0, 0, 1, 1, 0.1);
    const UniformMetric metric(isotropic(0.001));
    FrontalOptions options;
    options.maxNodes = 1000;
    try {
        meshFrontal(d, metric, options);
        FAIL() << "no MeshingError";
    } catch (const MeshingError& e) {
        const std::string what = e.what();
        std::printf("[ message  ] %s\n", what.c_str());
        EXPECT_NE(what.find("asks for about"), std::string::npos) << what;
        EXPECT_NE(what.find("1000"), std::string::npos) << what;
    }
}

TEST(FrontalMesher, MoreBoundaryNodesThanTheLimitAreRefused) {
    FrontalDomain d;
    addSquare(d, 0, 0, 1, 1, 0.1);
    FrontalOptions options;
    options.maxNodes = 10;
    EXPECT_THROW(meshFrontal(d, UniformMetric(isotropic(0.1)), options), MeshingError);
}

TEST(FrontalMesher, AMetricThatIsNotPositiveDefiniteIsRefusedNamingThePoint) {
    FrontalDomain d;
    addSquare(d, 0, 0, 1, 1, 0.1);
    const FunctionMetric metric([](const Vec2& p) {
        return p.x() > 0.5 && p.y() > 0.25 ? Metric2(Eigen::Vector2d(100.0, -1.0).asDiagonal())
                                           : isotropic(0.1);
    });
    try {
        meshFrontal(d, metric);
        FAIL() << "no MeshingError";
    } catch (const MeshingError& e) {
        EXPECT_NE(std::string(e.what()).find("not finite and positive definite"), std::string::npos)
            << e.what();
    }
    const UniformMetric nan(Metric2::Constant(std::nan("")));
    EXPECT_THROW(meshFrontal(d, nan), MeshingError);
}

TEST(FrontalMesher, ABadDomainIsATriangulationError) {
    FrontalDomain d;
    addSquare(d, 0, 0, 1, 1, 0.1);
    d.boundary.pop_back();
    EXPECT_THROW(meshFrontal(d, UniformMetric(isotropic(0.1))), TriangulationError);
}

TEST(FrontalMesher, WithoutEnhancementTheMeshIsValidToo) {
    FrontalDomain d;
    addSquare(d, 0, 0, 1, 1, 0.05);
    addCircle(d, {0.5, 0.5}, 0.2, 0.05, true);
    FrontalOptions options;
    options.enhancementCycles = 0;
    const UniformMetric metric(isotropic(0.05));
    const FrontalResult r = meshFrontal(d, metric, options);
    expectValidMesh(d, r);
    report("no enhancement h=0.05", r, measure(r, metric, true));
}

// Rate on a larger case (printed, not asserted: no timing assertions in tests).
TEST(FrontalMesher, PrintsTheRateOnAboutAHundredThousandTriangles) {
    const double h = 0.0045;
    FrontalDomain d;
    addSquare(d, 0, 0, 1, 1, h);
    const UniformMetric metric(isotropic(h));
    const std::clock_t cpu = std::clock();
    const FrontalResult r = meshFrontal(d, metric);
    const double cpuSeconds = double(std::clock() - cpu) / CLOCKS_PER_SEC;
    const Figures f = measure(r, metric, true);
    report("unit square h=0.0045", r, f);
    std::printf("[ rate     ] %.0f triangles/s wall, %.0f per CPU second\n",
                r.triangles.size() / (r.times.front + r.times.enhancement),
                r.triangles.size() / cpuSeconds);
    EXPECT_GE(f.meanAlpha, 0.98);
    EXPECT_GE(f.minAlpha, 0.75);
}

TEST(FrontalMesher, DISABLED_PrintsTheRateOnAboutAMillionTriangles) {
    const double h = 0.00142;
    FrontalDomain d;
    addSquare(d, 0, 0, 1, 1, h);
    const UniformMetric metric(isotropic(h));
    const std::clock_t cpu = std::clock();
    const FrontalResult r = meshFrontal(d, metric);
    const double cpuSeconds = double(std::clock() - cpu) / CLOCKS_PER_SEC;
    const Figures f = measure(r, metric, true);
    report("unit square h=0.00142", r, f);
    std::printf("[ rate     ] %.0f triangles/s wall, %.0f per CPU second\n",
                r.triangles.size() / (r.times.front + r.times.enhancement),
                r.triangles.size() / cpuSeconds);
}

// ---------------------------------------------------------------------------------------------
// BackgroundMetric

namespace {
FrontalResult backgroundSquare() {
    FrontalDomain d;
    addSquare(d, 0, 0, 1, 1, 0.1);
    return meshFrontal(d, UniformMetric(isotropic(0.1)));
}

Metric2 rotatedMetric(double angle, double h1, double h2) {
    Eigen::Matrix2d r;
    r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
    return r * Eigen::Vector2d(1 / (h1 * h1), 1 / (h2 * h2)).asDiagonal() * r.transpose();
}

double largestGeneralizedEigenvalue(const Metric2& a, const Metric2& b) {
    Eigen::GeneralizedSelfAdjointEigenSolver<Metric2> s(a, b);
    return s.eigenvalues().maxCoeff();
}
}  // namespace

TEST(BackgroundMetric, ReproducesTheVertexMetricsAtTheVerticesAndIsPositiveDefiniteInside) {
    const FrontalResult mesh = backgroundSquare();
    std::vector<Metric2> metrics;
    for (const Vec2& p : mesh.points)
        metrics.push_back(rotatedMetric(3.0 * p.x(), 0.01 + 0.1 * p.y(), 0.05));
    const BackgroundMetric background(mesh, metrics);
    for (std::size_t v = 0; v < mesh.points.size(); ++v) {
        const Metric2 m = background.at(mesh.points[v]);
        EXPECT_LT((m - metrics[v]).norm(), 1e-9 * metrics[v].norm()) << "vertex " << v;
    }
    for (int i = 0; i <= 37; ++i)
        for (int j = 0; j <= 37; ++j) {
            const Vec2 p(i / 37.0, j / 37.0);
            const Metric2 m = background.at(p);
            ASSERT_TRUE(m.allFinite());
            Eigen::SelfAdjointEigenSolver<Metric2> s(m);
            ASSERT_GT(s.eigenvalues().minCoeff(), 0.0);
            // Log-Euclidean: between the smallest and largest vertex sizes.
            EXPECT_LT(s.eigenvalues().maxCoeff(), 1.0 / (0.01 * 0.01) * (1 + 1e-9));
            EXPECT_GT(s.eigenvalues().minCoeff(), 1.0 / (0.11 * 0.11) * (1 - 1e-9));
        }
    // Outside: the nearest vertex's metric of the triangle where the walk stops.
    EXPECT_TRUE(background.at({2.0, 0.5}).allFinite());
}

// A walk from one side of a hole to the other is blocked by the hole: the point must still be
// located (a metric from the wrong place would refine the whole next pass, as it once did).
TEST(BackgroundMetric, FindsPointsAcrossAHole) {
    FrontalDomain d;
    addSquare(d, 0, 0, 1, 1, 0.05);
    addCircle(d, {0.5, 0.5}, 0.35, 0.05, true);
    const FrontalResult mesh = meshFrontal(d, UniformMetric(isotropic(0.05)));
    std::vector<Metric2> metrics;
    for (const Vec2& p : mesh.points) metrics.push_back(isotropic(0.02 + 0.1 * p.x()));
    const BackgroundMetric background(mesh, metrics);
    // Alternate between the left and the right of the hole.
    for (int k = 0; k < 40; ++k) {
        const Vec2 p(k % 2 ? 0.93 : 0.07, 0.1 + 0.02 * k);
        const double size = 1.0 / std::sqrt(background.at(p)(0, 0));
        EXPECT_NEAR(size, 0.02 + 0.1 * p.x(), 0.1 * 0.05) << "at " << p.transpose();
    }
}

TEST(BackgroundMetric, LimitGrowthBoundsTheSizeRatioAlongEveryEdge) {
    const FrontalResult mesh = backgroundSquare();
    std::vector<Metric2> metrics;
    for (const Vec2& p : mesh.points)
        metrics.push_back(isotropic((p - Vec2(0.5, 0.5)).norm() < 0.15 ? 0.001 : 0.2));
    BackgroundMetric background(mesh, metrics);
    const double growth = 1.5;
    background.limitGrowth(growth);
    const std::vector<Metric2>& limited = background.vertexMetrics();
    for (const auto& t : mesh.triangles)
        for (int k = 0; k < 3; ++k) {
            const int i = t[k], j = t[(k + 1) % 3];
            for (const auto& [a, b] : {std::pair{i, j}, std::pair{j, i}}) {
                const double l = metricLength(limited[a], mesh.points[b] - mesh.points[a]);
                const Metric2 bound = limited[a] * std::pow(growth, -2.0 * l);
                EXPECT_LE(largestGeneralizedEigenvalue(bound, limited[b]), 1.0 + 1e-6)
                    << a << " -> " << b;
            }
        }
    // Only shrinking: no size grew.
    for (std::size_t v = 0; v < metrics.size(); ++v)
        EXPECT_LE(largestGeneralizedEigenvalue(metrics[v], limited[v]), 1.0 + 1e-9);
    EXPECT_THROW(background.limitGrowth(1.0), MeshingError);
}

TEST(BackgroundMetric, RefusesAMetricPerVertexThatDoesNotMatch) {
    const FrontalResult mesh = backgroundSquare();
    EXPECT_THROW(BackgroundMetric(mesh, std::vector<Metric2>(3, isotropic(1.0))), MeshingError);
    std::vector<Metric2> bad(mesh.points.size(), isotropic(1.0));
    bad[5] = -bad[5];
    EXPECT_THROW(BackgroundMetric(mesh, bad), MeshingError);
}

TEST(BackgroundMetric, DrivesASecondPass) {
    const FrontalResult mesh = backgroundSquare();
    std::vector<Metric2> metrics;
    for (const Vec2& p : mesh.points) metrics.push_back(isotropic(0.02 + 0.05 * p.x()));
    BackgroundMetric background(mesh, metrics);
    background.limitGrowth(1.3);
    FrontalDomain d;
    addLoop(d, {{0, 0}, {1, 0}, {1, 1}, {0, 1}},
            [&](const Vec2& p) { return 1.0 / std::sqrt(background.at(p)(0, 0)); });
    const FrontalResult r = meshFrontal(d, background);
    expectValidMesh(d, r);
    const Figures f = measure(r, background, false);
    report("background pass", r, f);
    EXPECT_GE(f.meanAlpha, 0.9);
    EXPECT_GE(f.edgesInRange, 0.9);
}

// ---------------------------------------------------------------------------------------------
// Awkward inputs: valid meshes (every invariant), whatever the quality the input allows.

TEST(FrontalMesher, AwkwardDomainsAndMetricsGiveValidMeshes) {
    struct Case {
        const char* name;
        FrontalDomain domain;
        std::function<Metric2(const Vec2&)> metric;
        double meanAlpha = 0.0;  // floor, where the input allows good triangles
        double minAlpha = 0.0;   // floor of the worst triangle (exclusive)
    };
    std::vector<Case> cases;
    {
        // A thin wedge: a 5 degree corner.
        FrontalDomain d;
        const double a = 5.0 * std::numbers::pi / 180.0;
        addLoop(d, {{0, 0}, {1, 0}, {std::cos(a), std::sin(a)}}, [](const Vec2&) { return 0.02; });
        cases.push_back({"wedge", d, [](const Vec2&) { return isotropic(0.02); }});
    }
    {
        // Boundary nodes far coarser than the metric, and far finer.
        FrontalDomain d;
        addSquare(d, 0, 0, 1, 1, 0.25);
        cases.push_back({"coarse boundary", d, [](const Vec2&) { return isotropic(0.02); }});
        FrontalDomain e;
        addSquare(e, 0, 0, 1, 1, 0.005);
        cases.push_back({"fine boundary", e, [](const Vec2&) { return isotropic(0.1); }});
    }
    {
        // Two separate squares, one with a square hole touching nothing.
        FrontalDomain d;
        addSquare(d, 0, 0, 1, 1, 0.05);
        addSquare(d, 2, 0, 3, 1, 0.05);
        addSquare(d, 2.3, 0.3, 2.7, 0.7, 0.05, true);
        cases.push_back({"two parts", d, [](const Vec2&) { return isotropic(0.05); }, 0.98});
    }
    {
        // An anisotropic metric whose direction turns across the square (aspect 1:5).
        FrontalDomain d;
        addSquare(d, 0, 0, 1, 1, 0.02);
        cases.push_back({"turning anisotropy", d, [](const Vec2& p) {
                             return rotatedMetric(0.8 * p.x() + 0.3, 0.1, 0.02);
                         }});
        // The same with the boundary split at unit metric length.
        FrontalDomain e;
        addLoop(e, {{0, 0}, {1, 0}, {1, 1}, {0, 1}}, [](const Vec2& p) {
            const Metric2 m = rotatedMetric(0.8 * p.x() + 0.3, 0.1, 0.02);
            const bool horizontal = p.y() < 1e-12 || p.y() > 1.0 - 1e-12;
            return 1.0 / std::sqrt(horizontal ? m(0, 0) : m(1, 1));
        });
        cases.push_back({"turning anisotropy, boundary in the metric", e,
                         [](const Vec2& p) { return rotatedMetric(0.8 * p.x() + 0.3, 0.1, 0.02); },
                         0.9});
    }
    {
        // Cracks from a boundary point and floating in the middle, meeting at a point.
        FrontalDomain d;
        addSquare(d, 0, 0, 1, 1, 0.05);
        const int centre = static_cast<int>(d.points.size());
        d.points.push_back({0.5, 0.5});
        d.points.push_back({0.7, 0.52});
        d.points.push_back({0.3, 0.3});
        d.points.push_back({0.5, 0.8});
        d.constraints = {
            {centre, centre + 1}, {centre, centre + 2}, {centre, centre + 3}, {centre + 3, 50}};
        d.points.push_back({0.8, 0.2});   // a lone fixed node
        d.points.push_back({0.81, 0.2});  // and one very near it
        cases.push_back(
            {"star of cracks", d, [](const Vec2& p) { return isotropic(0.01 + 0.05 * p.y()); },
             0.9,
             // The two fixed nodes 0.01 apart force poor triangles round them; the last step on
             // the worst triangles (meshFrontal) lifts them from below 0.2 to above 0.3.
             0.3});
    }
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        const FunctionMetric metric(c.metric);
        const FrontalResult r = meshFrontal(c.domain, metric);
        expectValidMesh(c.domain, r);
        const Figures f = measure(r, metric, false);
        report(c.name, r, f);
        EXPECT_GT(f.minAlpha, c.minAlpha);
        EXPECT_GE(f.meanAlpha, c.meanAlpha);
        expectSameMesh(r, meshFrontal(c.domain, metric));
    }
}

TEST(FrontalMesher, DISABLED_PrintsTheRateOnAHoledSquareAndAGradedMetric) {
    {
        const double h = 0.008;
        FrontalDomain d;
        addSquare(d, 0, 0, 2, 2, h);
        addCircle(d, {1.0, 1.0}, 0.4, h, true);
        const UniformMetric metric(isotropic(h));
        const FrontalResult r = meshFrontal(d, metric);
        report("square with hole h=0.008", r, measure(r, metric, true));
        std::printf("[ rate     ] %.0f triangles/s wall\n", r.triangles.size() / (r.times.front + r.times.enhancement));
    }
    {
        auto size = [](const Vec2& p) { return std::min(0.02, 0.0005 + 0.2 * (p - Vec2(0.3, 0.4)).norm()); };
        FrontalDomain d;
        addLoop(d, {{0, 0}, {1, 0}, {1, 1}, {0, 1}}, size);
        const FunctionMetric metric([&](const Vec2& p) { return isotropic(size(p)); });
        const FrontalResult r = meshFrontal(d, metric);
        report("graded 0.0005..0.02", r, measure(r, metric, false));
        std::printf("[ rate     ] %.0f triangles/s wall\n", r.triangles.size() / (r.times.front + r.times.enhancement));
    }
}
