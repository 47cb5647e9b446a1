#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "geometry/curve.h"
#include "geometry/surface.h"
#include "mesh/frontal_surface.h"
#include "mesh/internal/frontal_surface_geometry.h"

namespace shellforge {
namespace {

constexpr double kTol = 1e-6;
constexpr double kPi = std::numbers::pi;

SizeField uniformSize(double h) {
    SizeFieldSpec spec;
    spec.defaultSize = h;
    return SizeField(spec, {});
}

// A curve that stays at one point: a Coons side collapsed to an apex.
class PointCurve final : public Curve {
public:
    explicit PointCurve(const Vec3& p) : m_p(p) {}
    Vec3 point(double) const override { return m_p; }
    Vec3 derivative(double) const override { return Vec3::Zero(); }

private:
    Vec3 m_p;
};

std::unique_ptr<Curve> circle(const Vec3& centre, double r) {
    const Vec3 start = centre + Vec3(r, 0, 0);
    return makeArc(centre, start, start, Vec3(0, 0, 1), 360.0, kTol);
}

struct Counts {
    int euler = 0, boundaryLoops = 0, boundaryEdges = 0;
};

// The invariants every frontal mesh has: manifold, faces counter-clockwise about S_u x S_v,
// every vertex on the surface at its (u,v), no face without area (alpha above `minAlpha`),
// edges flagged EdgeOnBoundary exactly where the mesh has a boundary, one region.
Counts expectInvariants(const ShellMesh& shell, const Surface& surface, double minAlpha = 0.05) {
    const TriMesh& m = shell.mesh();
    EXPECT_GT(shell.faceCount(), 0u);
    int nonManifold = 0, offSurface = 0, misoriented = 0, degenerate = 0, badFlags = 0;
    for (auto v : m.vertices()) {
        nonManifold += !m.is_manifold(v);
        const Vec2 uv = shell.uv(v);
        offSurface += (surface.point(uv.x(), uv.y()) - shell.position(v)).norm() > kTol;
    }
    for (auto f : m.faces()) {
        degenerate += !(shell.faceArea(f) > 0.0) || shell.faceAlpha(f) < minAlpha;
        // The surface's normal at the corners where it has one (a pole's or an apex's (u,v) says
        // nothing about the face's direction around it).
        Vec3 normal = Vec3::Zero();
        for (auto v : m.fv_range(f)) {
            const Vec2 uv = shell.uv(v);
            Vec3 su, sv;
            surface.derivatives(uv.x(), uv.y(), su, sv);
            if (su.cross(sv).norm() > 1e-9 * (su.squaredNorm() + sv.squaredNorm())) normal += su.cross(sv).normalized();
        }
        auto fv = m.cfv_iter(f);
        const Vec3 a = shell.position(*fv), b = shell.position(*++fv), d = shell.position(*++fv);
        misoriented += (b - a).cross(d - a).dot(normal) <= 0.0;
    }
    Counts counts;
    for (auto e : m.edges()) {
        const bool boundary = m.is_boundary(e);
        badFlags += boundary != ((shell.edgeFlags(e) & EdgeOnBoundary) != 0);
        counts.boundaryEdges += boundary;
    }
    EXPECT_EQ(nonManifold, 0);
    EXPECT_EQ(offSurface, 0);
    EXPECT_EQ(misoriented, 0);
    EXPECT_EQ(degenerate, 0);
    EXPECT_EQ(badFlags, 0);
    EXPECT_EQ(shell.regions().size(), 1u);
    EXPECT_EQ(shell.faceIndex().size(), shell.faceCount());
    counts.euler = int(shell.vertexCount()) - int(shell.edgeCount()) + int(shell.faceCount());
    std::vector<bool> seen(m.n_halfedges(), false);
    for (auto h : m.halfedges()) {
        if (!m.is_boundary(h) || seen[std::size_t(h.idx())]) continue;
        ++counts.boundaryLoops;
        for (auto g = h; !seen[std::size_t(g.idx())]; g = m.next_halfedge_handle(g)) seen[std::size_t(g.idx())] = true;
    }
    return counts;
}

std::vector<Vec3> boundaryPoints(const ShellMesh& shell) {
    std::vector<Vec3> out;
    for (auto v : shell.mesh().vertices())
        if (shell.mesh().is_boundary(v)) out.push_back(shell.position(v));
    return out;
}

// Each point of `a` within the tolerance of a point of `b`.
int unmatched(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
    int missing = 0;
    for (const Vec3& p : a) {
        bool found = false;
        for (const Vec3& q : b) found = found || (p - q).norm() <= kTol;
        missing += !found;
    }
    return missing;
}

// The points of a curve's nodes (the closing node of a closed curve once).
std::vector<Vec3> nodePoints(const FrontalCurve& c) {
    std::vector<Vec3> out;
    for (double t : c.nodes) out.push_back(c.curve->point(t));
    if ((out.front() - out.back()).norm() <= kTol) out.pop_back();
    return out;
}

FrontalCurve withNodes(const std::string& name, const Curve* curve, const Surface& surface, const SizeField& size) {
    FrontalCurve c{name, curve, {}};
    c.nodes = metricCurveNodes(c, {CurveUser{&surface, &size}}, kTol);
    return c;
}

int verticesNear(const ShellMesh& shell, const Vec3& p) {
    int n = 0;
    for (auto v : shell.mesh().vertices()) n += (shell.position(v) - p).norm() <= kTol;
    return n;
}

TEST(FrontalSurface, UnitSquareHasItsSidesAtUnitMetricLength) {
    const auto plane = makePlane(Vec3::Zero(), Vec3(1, 0, 0), Vec3(0, 1, 0), kTol);
    const SizeField size = uniformSize(0.1);
    FrontalSurfaceInput in;
    in.surface = plane.get();
    in.size = &size;
    in.tolerance = kTol;
    FrontalSurfaceReport report;
    const ShellMesh mesh = meshFrontalSurface(in, &report);
    const Counts c = expectInvariants(mesh, *plane);
    EXPECT_EQ(c.euler, 1);
    EXPECT_EQ(c.boundaryLoops, 1);
    EXPECT_EQ(c.boundaryEdges, 40);  // 10 unit-length segments a side
    for (auto v : mesh.mesh().vertices()) {
        if (!mesh.mesh().is_boundary(v)) continue;
        const Vec2 uv = mesh.uv(v);
        EXPECT_TRUE(uv.x() == 0.0 || uv.x() == 1.0 || uv.y() == 0.0 || uv.y() == 1.0) << uv.transpose();
        // Sides at equal spacing: boundary nodes on multiples of 0.1.
        const double along = (uv.x() == 0.0 || uv.x() == 1.0) ? uv.y() : uv.x();
        EXPECT_NEAR(along * 10.0, std::round(along * 10.0), 1e-9);
    }
    EXPECT_EQ(report.elements, mesh.faceCount());
    EXPECT_EQ(report.times.passes.size(), 1u);  // a uniform field needs no adaptive pass: converged at once
    EXPECT_EQ(report.quality.alpha.count, mesh.faceCount());
    EXPECT_EQ(report.quality.edges, mesh.edgeCount());
    EXPECT_GT(report.quality.alpha.min, 0.3);
    EXPECT_GT(report.quality.metricAlphaMin, 0.3);
    // alpha~ of an isotropic metric is the plain alpha.
    EXPECT_NEAR(report.quality.metricAlphaMean, report.quality.alpha.mean, 1e-9);
}

TEST(FrontalSurface, FixedSidesAreKept) {
    const auto plane = makePlane(Vec3::Zero(), Vec3(1, 0, 0), Vec3(0, 1, 0), kTol);
    const SizeField size = uniformSize(0.2);
    FrontalSurfaceInput in;
    in.surface = plane.get();
    in.size = &size;
    in.tolerance = kTol;
    in.sides[0] = std::vector<double>{0.0, 0.1, 0.15, 0.5, 1.0};
    const ShellMesh mesh = meshFrontalSurface(in);
    expectInvariants(mesh, *plane);
    std::vector<double> bottom;
    for (auto v : mesh.mesh().vertices())
        if (mesh.uv(v).y() == 0.0) bottom.push_back(mesh.uv(v).x());
    std::sort(bottom.begin(), bottom.end());
    EXPECT_EQ(bottom, *in.sides[0]);
}

TEST(FrontalSurface, PlaneWithTwoHolesAndACrackHasASlit) {
    const auto plane = makePlane(Vec3::Zero(), Vec3(2, 0, 0), Vec3(0, 1, 0), kTol);
    const SizeField size = uniformSize(0.08);
    const auto hole1 = circle(Vec3(0.5, 0.5, 0), 0.2), hole2 = circle(Vec3(1.5, 0.5, 0), 0.2);
    const auto crack = makeLine(Vec3(0.9, 0.3, 0), Vec3(1.1, 0.7, 0), kTol);
    FrontalSurfaceInput in;
    in.surface = plane.get();
    in.size = &size;
    in.tolerance = kTol;
    in.holes = {{withNodes("hole a", hole1.get(), *plane, size)}, {withNodes("hole b", hole2.get(), *plane, size)}};
    in.cracks = {withNodes("crack", crack.get(), *plane, size)};
    const ShellMesh mesh = meshFrontalSurface(in);
    const Counts c = expectInvariants(mesh, *plane);
    EXPECT_EQ(c.euler, -2);  // a disk (1) less two holes less a slit
    EXPECT_EQ(c.boundaryLoops, 4);
    const std::size_t crackSegments = in.cracks[0].nodes.size() - 1;
    ASSERT_GE(crackSegments, 3u);
    const std::size_t holeSegments = in.holes[0][0].nodes.size() - 1 + in.holes[1][0].nodes.size() - 1;
    EXPECT_EQ(std::size_t(c.boundaryEdges), 2 * 25 + 2 * 13 + holeSegments + 2 * crackSegments);
    // The crack's inner nodes are doubled, its tips not.
    for (std::size_t k = 0; k < in.cracks[0].nodes.size(); ++k) {
        const bool tip = k == 0 || k + 1 == in.cracks[0].nodes.size();
        EXPECT_EQ(verticesNear(mesh, crack->point(in.cracks[0].nodes[k])), tip ? 1 : 2) << "crack node " << k;
    }
    // Hole boundaries are exactly the curves' nodes.
    std::vector<Vec3> expected = nodePoints(in.holes[0][0]), b = nodePoints(in.holes[1][0]);
    expected.insert(expected.end(), b.begin(), b.end());
    std::vector<Vec3> holeBoundary;
    for (const Vec3& p : boundaryPoints(mesh))
        if ((p - Vec3(0.5, 0.5, 0)).norm() < 0.3 || (p - Vec3(1.5, 0.5, 0)).norm() < 0.3) holeBoundary.push_back(p);
    EXPECT_EQ(holeBoundary.size(), expected.size());
    EXPECT_EQ(unmatched(holeBoundary, expected), 0);
}

TEST(FrontalSurface, UntrimmedCylinderIsWeldedAtItsSeam) {
    const auto cyl = makeCylinder(Vec3::Zero(), Vec3(0, 0, 1), 1.0, 2.0, std::nullopt, kTol);
    const SizeField size = uniformSize(0.3);
    FrontalSurfaceInput in;
    in.surface = cyl.get();
    in.size = &size;
    in.tolerance = kTol;
    const ShellMesh mesh = meshFrontalSurface(in);
    const Counts c = expectInvariants(mesh, *cyl);
    EXPECT_EQ(c.euler, 0);
    EXPECT_EQ(c.boundaryLoops, 2);
    EXPECT_EQ(mesh.periodU(), 1.0);
    EXPECT_EQ(mesh.periodV(), 0.0);
    // Boundary only at the two ends; the ends' circles at unit metric length (2 pi / 0.3 -> 21).
    int ends = 0;
    for (const Vec3& p : boundaryPoints(mesh)) {
        EXPECT_TRUE(std::abs(p.z()) <= kTol || std::abs(p.z() - 2.0) <= kTol) << p.transpose();
        ++ends;
    }
    EXPECT_EQ(ends, 2 * 21);
    EXPECT_EQ(c.boundaryEdges, 2 * 21);
}

TEST(FrontalSurface, CylinderTrimmedByALoopAcrossItsSeam) {
    const auto cyl = makeCylinder(Vec3::Zero(), Vec3(0, 0, 1), 1.0, 2.0, std::nullopt, kTol);
    const SizeField size = uniformSize(0.15);
    const double a = kPi / 4;
    const Vec3 p0(std::cos(-a), std::sin(-a), 0.5), p1(std::cos(a), std::sin(a), 0.5);
    const Vec3 up(0, 0, 1);
    const auto bottom = makeArc(Vec3(0, 0, 0.5), p0, p1, std::nullopt, std::nullopt, kTol);
    const auto right = makeLine(p1, p1 + up, kTol);
    const auto top = makeArc(Vec3(0, 0, 1.5), p0 + up, p1 + up, std::nullopt, std::nullopt, kTol);  // reversed
    const auto left = makeLine(p0, p0 + up, kTol);                                                     // reversed
    FrontalSurfaceInput in;
    in.surface = cyl.get();
    in.size = &size;
    in.tolerance = kTol;
    in.outer = {withNodes("bottom", bottom.get(), *cyl, size), withNodes("right", right.get(), *cyl, size),
                withNodes("top", top.get(), *cyl, size), withNodes("left", left.get(), *cyl, size)};
    const ShellMesh mesh = meshFrontalSurface(in);
    const Counts c = expectInvariants(mesh, *cyl);
    EXPECT_EQ(c.euler, 1);
    EXPECT_EQ(c.boundaryLoops, 1);
    std::vector<Vec3> expected;
    for (const FrontalCurve& fc : in.outer) {
        auto pts = nodePoints(fc);
        expected.insert(expected.end(), pts.begin(), pts.end());
    }
    const std::vector<Vec3> got = boundaryPoints(mesh);
    EXPECT_EQ(unmatched(got, expected), 0);
    EXPECT_EQ(unmatched(expected, got), 0);
    EXPECT_EQ(std::size_t(c.boundaryEdges), expected.size() - 4);  // corners counted twice in `expected`
    // Vertices on both sides of the seam u = 0, each with its (u,v) wrapped into [0, 1).
    int below = 0, above = 0;
    for (auto v : mesh.mesh().vertices()) {
        const double u = mesh.uv(v).x();
        EXPECT_GE(u, 0.0);
        EXPECT_LT(u, 1.0);
        below += u < 0.2;
        above += u > 0.8;
    }
    EXPECT_GT(below, 0);
    EXPECT_GT(above, 0);
}

TEST(FrontalSurface, CylinderTrimmedByTwoRingsIsABand) {
    // The outer loop and a hole each wind once round the axis (a band between two rings): meshed
    // in an annulus chart. Either ring may be the one given as the outer loop.
    const auto cyl = makeCylinder(Vec3::Zero(), Vec3(0, 0, 1), 1.0, 2.0, std::nullopt, kTol);
    const SizeField size = uniformSize(0.12);
    const auto low = circle(Vec3(0, 0, 0.4), 1.0);
    const auto high = circle(Vec3(0, 0, 1.5), 1.0);
    for (bool lowOuter : {true, false}) {
        SCOPED_TRACE(lowOuter ? "low ring outer" : "high ring outer");
        FrontalSurfaceInput in;
        in.surface = cyl.get();
        in.size = &size;
        in.tolerance = kTol;
        const FrontalCurve a = withNodes("low", low.get(), *cyl, size), b = withNodes("high", high.get(), *cyl, size);
        in.outer = {lowOuter ? a : b};
        in.holes = {{lowOuter ? b : a}};
        FrontalSurfaceReport report;
        const ShellMesh mesh = meshFrontalSurface(in, &report);
        const Counts c = expectInvariants(mesh, *cyl, 0.5);
        EXPECT_EQ(c.euler, 0);  // an annulus
        EXPECT_EQ(c.boundaryLoops, 2);
        std::vector<Vec3> expected = nodePoints(a), hb = nodePoints(b);
        expected.insert(expected.end(), hb.begin(), hb.end());
        EXPECT_EQ(unmatched(boundaryPoints(mesh), expected), 0);
        EXPECT_EQ(boundaryPoints(mesh).size(), expected.size());
        for (auto v : mesh.mesh().vertices()) {
            const Vec3 p = mesh.position(v);
            EXPECT_NEAR(std::hypot(p.x(), p.y()), 1.0, 1e-9 * 0.12);
            EXPECT_GE(p.z(), 0.4 - kTol);
            EXPECT_LE(p.z(), 1.5 + kTol);
        }
        // As many elements as the band's area asks for, of the quality.
        const double unitTriangles = 2.0 * kPi * 1.1 / (0.12 * 0.12) / (std::sqrt(3.0) / 4.0);
        EXPECT_NEAR(double(mesh.faceCount()), unitTriangles, 0.1 * unitTriangles);
        EXPECT_GE(report.quality.alpha.min, 0.6);
        EXPECT_GE(report.quality.alpha.mean, 0.95);
        std::printf("band between two rings: %zu faces (area / unit triangle %.0f), alpha min %.3f mean %.3f\n",
                    mesh.faceCount(), unitTriangles, report.quality.alpha.min, report.quality.alpha.mean);
    }
    // A size far too fine: refused at once, the estimate (about 1.8e8 nodes) right within a
    // factor 1.5 though the chart's density varies by e^2.2 across the band.
    const SizeField tiny = uniformSize(2e-4);
    FrontalSurfaceInput in;
    in.surface = cyl.get();
    in.size = &tiny;
    in.tolerance = kTol;
    in.outer = {withNodes("low", low.get(), *cyl, tiny)};
    in.holes = {{withNodes("high", high.get(), *cyl, tiny)}};
    try {
        meshFrontalSurface(in);
        ADD_FAILURE() << "no error";
    } catch (const MeshingError& e) {
        const std::string what = e.what();
        const std::string prefix = "the size field asks for about ";
        ASSERT_EQ(what.rfind(prefix, 0), 0u) << what;
        const double nodes = std::stod(what.substr(prefix.size()));
        const double expected = 2.0 * kPi * 1.1 / (2e-4 * 2e-4) / (std::sqrt(3.0) / 4.0) / 2.0;
        EXPECT_GT(nodes, expected / 1.5) << what;
        EXPECT_LT(nodes, expected * 1.5) << what;
    }
}

TEST(FrontalSurface, SphereIsClosedWithBothPolesRegular) {
    const auto sphere = makeSphere(Vec3(1, 2, 3), Vec3(0, 0, 1), 1.5, kTol);
    const SizeField size = uniformSize(0.3);
    FrontalSurfaceInput in;
    in.surface = sphere.get();
    in.size = &size;
    in.tolerance = kTol;
    FrontalSurfaceReport report;
    const ShellMesh mesh = meshFrontalSurface(in, &report);
    const Counts c = expectInvariants(mesh, *sphere, 0.2);
    EXPECT_EQ(c.euler, 2);
    EXPECT_EQ(c.boundaryLoops, 0);
    for (auto v : mesh.mesh().vertices()) EXPECT_NEAR((mesh.position(v) - Vec3(1, 2, 3)).norm(), 1.5, kTol);
    // The poles are vertices (the polar charts' centres), once each.
    EXPECT_EQ(verticesNear(mesh, Vec3(1, 2, 1.5)), 1);
    EXPECT_EQ(verticesNear(mesh, Vec3(1, 2, 4.5)), 1);
    EXPECT_GT(report.quality.alpha.min, 0.2);
}

TEST(FrontalSurface, ConeApexIsOneRegularVertex) {
    const auto cone = makeCone(Vec3::Zero(), Vec3(0, 0, 1), 1.0, 0.0, 1.5, kTol);
    const SizeField size = uniformSize(0.25);
    FrontalSurfaceInput in;
    in.surface = cone.get();
    in.size = &size;
    in.tolerance = kTol;
    const ShellMesh mesh = meshFrontalSurface(in);
    const Counts c = expectInvariants(mesh, *cone, 0.2);
    EXPECT_EQ(c.euler, 1);
    EXPECT_EQ(c.boundaryLoops, 1);
    EXPECT_EQ(verticesNear(mesh, Vec3(0, 0, 1.5)), 1);
    for (const Vec3& p : boundaryPoints(mesh)) EXPECT_NEAR(p.z(), 0.0, kTol);
}

// The pole's fan: as many triangles as 60 degree steps fit in the surface's angle round the pole
// (its developed angle: 2 pi R / slant on a cone, 2 pi on a sphere), each nearly equilateral. Left
// to the front, a hopper's apex closed with six triangles of alpha 0.7 to 0.8.
TEST(FrontalSurface, PoleFanHasTheValenceOfTheDevelopedAngle) {
    struct Case {
        std::unique_ptr<Surface> surface;
        Vec3 pole;
        double size;
        int valence;
    };
    std::vector<Case> cases;
    // Developed angles 360 / 1.80 = 200 deg (3 triangles), 360 / 1.044 = 345 deg (6), 360 (6).
    cases.push_back({makeCone(Vec3::Zero(), Vec3(0, 0, 1), 1.0, 0.0, 1.5, kTol), Vec3(0, 0, 1.5), 0.1, 3});
    cases.push_back({makeCone(Vec3::Zero(), Vec3(0, 0, 1), 1.0, 0.0, 0.3, kTol), Vec3(0, 0, 0.3), 0.1, 6});
    cases.push_back({makeSphere(Vec3::Zero(), Vec3(0, 0, 1), 1.0, kTol), Vec3(0, 0, 1), 0.1, 6});
    for (const Case& c : cases) {
        const SizeField size = uniformSize(c.size);
        FrontalSurfaceInput in;
        in.surface = c.surface.get();
        in.size = &size;
        in.tolerance = kTol;
        FrontalSurfaceReport report;
        const ShellMesh mesh = meshFrontalSurface(in, &report);
        expectInvariants(mesh, *c.surface, 0.2);
        ASSERT_EQ(verticesNear(mesh, c.pole), 1);
        for (auto v : mesh.mesh().vertices()) {
            if ((mesh.position(v) - c.pole).norm() > kTol) continue;
            EXPECT_EQ(int(mesh.mesh().valence(v)), c.valence) << "pole at " << c.pole.transpose();
            for (auto f : mesh.mesh().vf_range(v)) EXPECT_GT(mesh.faceAlpha(f), 0.9);
            for (auto w : mesh.mesh().vv_range(v)) EXPECT_NEAR((mesh.position(w) - c.pole).norm(), c.size, 0.05 * c.size);
        }
        EXPECT_GE(report.quality.alpha.min, 0.75) << "pole at " << c.pole.transpose();
    }
}

TEST(FrontalSurface, TorusIsClosedWithBothSeamsWelded) {
    const auto torus = makeTorus(Vec3::Zero(), Vec3(0, 0, 1), 2.0, 0.6, kTol);
    const SizeField size = uniformSize(0.35);
    FrontalSurfaceInput in;
    in.surface = torus.get();
    in.size = &size;
    in.tolerance = kTol;
    const ShellMesh mesh = meshFrontalSurface(in);
    const Counts c = expectInvariants(mesh, *torus);
    EXPECT_EQ(c.euler, 0);
    EXPECT_EQ(c.boundaryLoops, 0);
    EXPECT_EQ(mesh.periodU(), 1.0);
    EXPECT_EQ(mesh.periodV(), 1.0);
}

TEST(FrontalSurface, CoonsPatchWithACollapsedSideIsASector) {
    const Vec3 apex(0, 0, 0), a(1, 0, 0), b(0, 1, 0);
    const PointCurve point(apex);
    const auto right = makeLine(apex, a, kTol);
    const auto arc = makeArc(apex, a, b, std::nullopt, std::nullopt, kTol);
    const auto left = makeLine(b, apex, kTol);
    const auto coons = makeCoons({&point, right.get(), arc.get(), left.get()}, {"apex", "r", "arc", "l"}, kTol);
    const SizeField size = uniformSize(0.1);
    FrontalSurfaceInput in;
    in.surface = coons.get();
    in.size = &size;
    in.tolerance = kTol;
    const ShellMesh mesh = meshFrontalSurface(in);
    const Counts c = expectInvariants(mesh, *coons, 0.2);
    EXPECT_EQ(c.euler, 1);
    EXPECT_EQ(c.boundaryLoops, 1);
    EXPECT_EQ(verticesNear(mesh, apex), 1);
    // The two straight sides (length 1) and the quarter circle (pi/2) at unit metric length.
    EXPECT_EQ(c.boundaryEdges, 10 + 10 + 16);
}

TEST(FrontalSurface, SphereWithHolesBesideAndAroundAPole) {
    const auto sphere = makeSphere(Vec3::Zero(), Vec3(0, 0, 1), 1.0, kTol);
    const SizeField size = uniformSize(0.15);
    // A circle of the sphere about the unit axis n at distance d from the centre.
    const auto ring = [](const Vec3& n, double d, const Vec3& across) {
        return makeArc(d * n, d * n + std::sqrt(1 - d * d) * across, d * n + std::sqrt(1 - d * d) * across, n, 360.0,
                       kTol);
    };
    const auto beside = ring(Vec3(1, 0, -1).normalized(), 0.9, Vec3(0, 1, 0));
    const auto aroundPole = ring(Vec3(0, 0, 1), 0.9, Vec3(1, 0, 0));
    FrontalSurfaceInput in;
    in.surface = sphere.get();
    in.size = &size;
    in.tolerance = kTol;
    in.holes = {{withNodes("beside", beside.get(), *sphere, size)}, {withNodes("cap", aroundPole.get(), *sphere, size)}};
    const ShellMesh mesh = meshFrontalSurface(in);
    const Counts c = expectInvariants(mesh, *sphere);
    EXPECT_EQ(c.euler, 0);  // a sphere less two disks
    EXPECT_EQ(c.boundaryLoops, 2);
    EXPECT_EQ(verticesNear(mesh, Vec3(0, 0, -1)), 1);  // the south pole is a vertex
    EXPECT_EQ(verticesNear(mesh, Vec3(0, 0, 1)), 0);   // the north one is in the cap's hole
    std::vector<Vec3> expected = nodePoints(in.holes[0][0]), b = nodePoints(in.holes[1][0]);
    expected.insert(expected.end(), b.begin(), b.end());
    EXPECT_EQ(unmatched(boundaryPoints(mesh), expected), 0);
    EXPECT_EQ(boundaryPoints(mesh).size(), expected.size());
}

TEST(FrontalSurface, CurveOffTheSurfaceIsAnErrorNamingIt) {
    const auto plane = makePlane(Vec3::Zero(), Vec3(1, 0, 0), Vec3(0, 1, 0), kTol);
    const SizeField size = uniformSize(0.1);
    const auto hole = circle(Vec3(0.5, 0.5, 0.01), 0.2);
    FrontalSurfaceInput in;
    in.surface = plane.get();
    in.size = &size;
    in.tolerance = kTol;
    in.holes = {{FrontalCurve{"floating ring", hole.get(), {}}}};
    try {
        meshFrontalSurface(in);
        FAIL() << "no error";
    } catch (const MeshingError& e) {
        EXPECT_NE(std::string(e.what()).find("\"floating ring\""), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("off"), std::string::npos) << e.what();
    }
}

TEST(FrontalSurface, CrossingLoopsAreAnError) {
    const auto plane = makePlane(Vec3::Zero(), Vec3(1, 0, 0), Vec3(0, 1, 0), kTol);
    const SizeField size = uniformSize(0.1);
    const auto a = circle(Vec3(0.4, 0.5, 0), 0.2), b = circle(Vec3(0.6, 0.5, 0), 0.2);
    FrontalSurfaceInput in;
    in.surface = plane.get();
    in.size = &size;
    in.tolerance = kTol;
    in.holes = {{FrontalCurve{"ring a", a.get(), {}}}, {FrontalCurve{"ring b", b.get(), {}}}};
    try {
        meshFrontalSurface(in);
        FAIL() << "no error";
    } catch (const MeshingError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("\"ring a\""), std::string::npos) << m;
        EXPECT_NE(m.find("\"ring b\""), std::string::npos) << m;
        EXPECT_NE(m.find("cross"), std::string::npos) << m;
    }
}

TEST(FrontalSurface, HoleOutsideTheOuterLoopIsAnError) {
    const auto plane = makePlane(Vec3::Zero(), Vec3(1, 0, 0), Vec3(0, 1, 0), kTol);
    const SizeField size = uniformSize(0.05);
    const Vec3 p[4] = {{0.1, 0.1, 0}, {0.4, 0.1, 0}, {0.4, 0.4, 0}, {0.1, 0.4, 0}};
    std::vector<std::unique_ptr<Curve>> sides;
    for (int k = 0; k < 4; ++k) sides.push_back(makeLine(p[k], p[(k + 1) % 4], kTol));
    const auto hole = circle(Vec3(0.7, 0.7, 0), 0.1);
    FrontalSurfaceInput in;
    in.surface = plane.get();
    in.size = &size;
    in.tolerance = kTol;
    for (int k = 0; k < 4; ++k) in.outer.push_back({"side " + std::to_string(k), sides[std::size_t(k)].get(), {}});
    in.holes = {{FrontalCurve{"stray ring", hole.get(), {}}}};
    try {
        meshFrontalSurface(in);
        FAIL() << "no error";
    } catch (const MeshingError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("\"stray ring\""), std::string::npos) << m;
        EXPECT_NE(m.find("outside"), std::string::npos) << m;
    }
    // Without the hole the trimmed square meshes, its boundary the sides' nodes.
    in.holes.clear();
    const ShellMesh mesh = meshFrontalSurface(in);
    const Counts c = expectInvariants(mesh, *plane);
    EXPECT_EQ(c.euler, 1);
    EXPECT_EQ(c.boundaryEdges, 4 * 6);
}

TEST(FrontalSurface, OuterLoopThatDoesNotCloseIsAnErrorNamingTheCurves) {
    const auto plane = makePlane(Vec3::Zero(), Vec3(1, 0, 0), Vec3(0, 1, 0), kTol);
    const SizeField size = uniformSize(0.1);
    const auto a = makeLine(Vec3(0.1, 0.1, 0), Vec3(0.9, 0.1, 0), kTol);
    const auto b = makeLine(Vec3(0.9, 0.1, 0), Vec3(0.5, 0.9, 0), kTol);
    const auto c = makeLine(Vec3(0.5, 0.8, 0), Vec3(0.1, 0.1, 0), kTol);
    FrontalSurfaceInput in;
    in.surface = plane.get();
    in.size = &size;
    in.tolerance = kTol;
    in.outer = {{"a", a.get(), {}}, {"b", b.get(), {}}, {"c", c.get(), {}}};
    try {
        meshFrontalSurface(in);
        FAIL() << "no error";
    } catch (const MeshingError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("\"b\" and \"c\" do not meet"), std::string::npos) << m;
    }
}

TEST(FrontalSurface, MetricCurveNodesTakeTheFinerUser) {
    const auto p1 = makePlane(Vec3::Zero(), Vec3(1, 0, 0), Vec3(0, 1, 0), kTol);
    const auto p2 = makePlane(Vec3::Zero(), Vec3(1, 0, 0), Vec3(0, 0, 1), kTol);
    const SizeField coarse = uniformSize(0.1), fine = uniformSize(0.05);
    const auto line = makeLine(Vec3(0, 0, 0), Vec3(1, 0, 0), kTol);
    const FrontalCurve c{"edge", line.get(), {}};
    const auto one = metricCurveNodes(c, {CurveUser{p1.get(), &coarse}}, kTol);
    const auto both = metricCurveNodes(c, {CurveUser{p1.get(), &coarse}, CurveUser{p2.get(), &fine}}, kTol);
    ASSERT_EQ(one.size(), 11u);
    ASSERT_EQ(both.size(), 21u);
    for (std::size_t k = 0; k < both.size(); ++k) EXPECT_NEAR(both[k], double(k) / 20.0, 1e-9);
    // A closed curve gets at least 3 segments, however coarse the size.
    const auto ring = circle(Vec3(0.5, 0.5, 0), 0.01);
    EXPECT_EQ(metricCurveNodes({"ring", ring.get(), {}}, {CurveUser{p1.get(), &coarse}}, kTol).size(), 4u);
    // A curve off a user's surface is an error naming it.
    const auto off = makeLine(Vec3(0, 0.5, 0.2), Vec3(1, 0.5, 0.2), kTol);
    EXPECT_THROW(metricCurveNodes({"off", off.get(), {}}, {CurveUser{p1.get(), &coarse}}, kTol), MeshingError);
}

TEST(FrontalSurface, CrackCrossingAHoleIsAnError) {
    const auto plane = makePlane(Vec3::Zero(), Vec3(1, 0, 0), Vec3(0, 1, 0), kTol);
    const SizeField size = uniformSize(0.1);
    const auto hole = circle(Vec3(0.5, 0.5, 0), 0.2);
    const auto crack = makeLine(Vec3(0.2, 0.2, 0), Vec3(0.5, 0.5, 0), kTol);
    FrontalSurfaceInput in;
    in.surface = plane.get();
    in.size = &size;
    in.tolerance = kTol;
    in.holes = {{FrontalCurve{"ring", hole.get(), {}}}};
    in.cracks = {FrontalCurve{"slit", crack.get(), {}}};
    try {
        meshFrontalSurface(in);
        FAIL() << "no error";
    } catch (const MeshingError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("\"slit\""), std::string::npos) << m;
        EXPECT_NE(m.find("\"ring\""), std::string::npos) << m;
    }
}

// The polar chart: (u,v) -> (x,y) -> (u,v) round trip, the Jacobian d(u,v)/d(x,y) against
// differences, and the orientation it keeps.
TEST(FrontalSurfaceGeometry, PolarChartsRoundTripAndKeepTheOrientation) {
    using frontal_surface::Chart;
    for (int side = 0; side < 4; ++side) {
        for (bool periodic : {true, false}) {
            const Chart chart = Chart::polarAt(side, periodic, periodic ? 2 * kPi : 1.2);
            for (const Vec2& uv : {Vec2(0.3, 0.4), Vec2(0.7, 0.2), Vec2(0.55, 0.9)}) {
                const Vec2 xy = chart.toChart(uv);
                EXPECT_LT((chart.toParam(xy) - uv).norm(), 1e-12) << side;
                const Eigen::Matrix2d j = chart.paramJacobian(xy, nullptr);
                const double h = 1e-6;
                for (int k = 0; k < 2; ++k) {
                    Vec2 d = Vec2::Zero();
                    d[k] = h;
                    const Vec2 diff = (chart.toParam(xy + d) - chart.toParam(xy - d)) / (2 * h);
                    EXPECT_LT((diff - j.col(k)).norm(), 1e-5) << side << " " << k;
                }
                EXPECT_GT(j.determinant(), 0.0) << "side " << side;
            }
        }
    }
}

TEST(FrontalSurfaceGeometry, LogPolarBandChartsRoundTripKeepTheOrientationAndAreConformal) {
    using frontal_surface::Chart;
    // A cylinder 2 radii long: the chart's scale 2 (the exponent across it under the cap).
    const auto cyl = makeCylinder(Vec3::Zero(), Vec3(0, 0, 1), 1.0, 2.0, std::nullopt, kTol);
    const std::vector<Vec2> samples{Vec2(0.1, 0.2), Vec2(0.6, 0.8)};
    for (bool atOne : {false, true}) {
        const Chart chart = Chart::logPolarBand(*cyl, 0, atOne, samples);
        EXPECT_NEAR(chart.logScale, 2.0, 1e-9);
        for (const Vec2& uv : {Vec2(0.3, 0.4), Vec2(0.95, 0.2), Vec2(0.05, 0.9)}) {
            const Vec2 xy = chart.toChart(uv);
            EXPECT_LT((chart.toParam(xy) - uv).norm(), 1e-12);
            const Eigen::Matrix2d j = chart.paramJacobian(xy, nullptr);
            const double h = 1e-7;
            for (int k = 0; k < 2; ++k) {
                Vec2 d = Vec2::Zero();
                d[k] = h;
                const Vec2 diff = (chart.toParam(xy + d) - chart.toParam(xy - d)) / (2 * h);
                EXPECT_LT((diff - j.col(k)).norm(), 1e-5 * j.norm()) << k;
            }
            EXPECT_GT(j.determinant(), 0.0);
            // Conformal: S_x and S_y orthogonal and of one length.
            Vec3 sx, sy;
            frontal_surface::chartDerivatives(*cyl, chart, xy, sx, sy);
            EXPECT_NEAR(sx.dot(sy), 0.0, 1e-9 * sx.squaredNorm());
            EXPECT_NEAR(sx.norm(), sy.norm(), 1e-9 * sx.norm());
        }
    }
}

TEST(FrontalSurfaceGeometry, MaxCurvatureOfSphereCylinderAndPlane) {
    const auto sphere = makeSphere(Vec3::Zero(), Vec3(0, 0, 1), 1.5, kTol);
    const auto cyl = makeCylinder(Vec3::Zero(), Vec3(0, 0, 1), 0.5, 2.0, std::nullopt, kTol);
    const auto plane = makePlane(Vec3::Zero(), Vec3(1, 0, 0), Vec3(0, 1, 0), kTol);
    for (const Vec2& uv : {Vec2(0.3, 0.4), Vec2(0.0, 0.0), Vec2(0.9, 1.0)}) {
        EXPECT_NEAR(frontal_surface::maxCurvature(*sphere, uv), 1 / 1.5, 1e-4);
        EXPECT_NEAR(frontal_surface::maxCurvature(*cyl, uv), 2.0, 1e-4);
        EXPECT_NEAR(frontal_surface::maxCurvature(*plane, uv), 0.0, 1e-6);
    }
}

TEST(FrontalSurfaceGeometry, ProjectionFindsThePointAcrossTheSeam) {
    const auto cyl = makeCylinder(Vec3::Zero(), Vec3(0, 0, 1), 1.0, 2.0, std::nullopt, kTol);
    const Vec3 p(std::cos(-0.1), std::sin(-0.1), 1.0);
    const auto pr = frontal_surface::projectNear(*cyl, p, Vec2(0.01, 0.5), kTol);
    EXPECT_LT(pr.distance, 1e-9);
    EXPECT_NEAR(pr.uv.x(), -0.1 / (2 * kPi), 1e-9);  // unwrapped next to the start
    EXPECT_NEAR(pr.uv.y(), 0.5, 1e-9);
}

// Strict floors: for the real frontal mesher only (skipped with the test stand-in).
TEST(FrontalSurfaceStrict, PlaneQuality) {
    const auto plane = makePlane(Vec3::Zero(), Vec3(1, 0, 0), Vec3(0, 1, 0), kTol);
    const SizeField size = uniformSize(0.05);
    FrontalSurfaceInput in;
    in.surface = plane.get();
    in.size = &size;
    in.tolerance = kTol;
    FrontalSurfaceReport report;
    meshFrontalSurface(in, &report);
    EXPECT_GE(report.quality.metricAlphaMean, 0.98);
    EXPECT_GE(report.quality.alpha.min, 0.7);
    EXPECT_GE(report.quality.edgesNearUnit, 0.97);
}

TEST(FrontalSurfaceStrict, SphereQuality) {
    const auto sphere = makeSphere(Vec3::Zero(), Vec3(0, 0, 1), 1.0, kTol);
    const SizeField size = uniformSize(0.1);
    FrontalSurfaceInput in;
    in.surface = sphere.get();
    in.size = &size;
    in.tolerance = kTol;
    FrontalSurfaceReport report;
    meshFrontalSurface(in, &report);
    EXPECT_GE(report.quality.metricAlphaMean, 0.98);
    EXPECT_GE(report.quality.alpha.min, 0.6);
    EXPECT_GE(report.quality.edgesNearUnit, 0.97);
}

}  // namespace
}  // namespace shellforge

namespace shellforge {
namespace {

// The report's quality is measured on the weld's face arrays (and the R-tree built on a second
// thread for large meshes); it must be exactly frontalQuality() of the mesh built, for a uniform
// field and for a graded, curvature-sized one (vertex orders and edge directions as OpenMesh's,
// so even the rounding agrees).
void expectSameQuality(const FrontalQuality& a, const FrontalQuality& b) {
    EXPECT_EQ(a.alpha.count, b.alpha.count);
    EXPECT_EQ(a.alpha.mean, b.alpha.mean);
    EXPECT_EQ(a.alpha.min, b.alpha.min);
    EXPECT_EQ(a.metricAlphaMean, b.metricAlphaMean);
    EXPECT_EQ(a.metricAlphaMin, b.metricAlphaMin);
    EXPECT_EQ(a.edges, b.edges);
    EXPECT_EQ(a.edgesNearUnit, b.edgesNearUnit);
    EXPECT_EQ(a.edgesWithinSqrt2, b.edgesWithinSqrt2);
}

TEST(FrontalSurface, ReportedQualityIsTheMeshQuality) {
    const auto sphere = makeSphere(Vec3::Zero(), Vec3(0, 0, 1), 1.0, kTol);
    SizeFieldSpec graded;
    graded.defaultSize = 0.08;
    graded.chord = 0.002;
    graded.points.push_back({Vec3(1, 0, 0), 0.02, 0.2});
    const SizeField sizes[2] = {uniformSize(0.03), SizeField(graded, {})};
    for (const SizeField& size : sizes) {
        FrontalSurfaceInput in;
        in.surface = sphere.get();
        in.size = &size;
        in.tolerance = kTol;
        FrontalSurfaceReport report;
        const ShellMesh mesh = meshFrontalSurface(in, &report);
        EXPECT_GT(mesh.faceCount(), 2000u);  // large enough for the second thread
        expectSameQuality(report.quality, frontalQuality(mesh, *sphere, size));
        EXPECT_EQ(report.quality.edges, mesh.edgeCount());
        EXPECT_EQ(mesh.faceIndex().size(), mesh.faceCount());
    }
}

}  // namespace
}  // namespace shellforge
