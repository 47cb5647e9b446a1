#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>

#include "geometry/surface.h"
#include "mesh/quality.h"
#include "mesh/structured_mesh.h"
#include "mesh_invariants.h"
#include "mesh/mesh_checkpoint.h"
#include "ops/trim_remesh.h"

using namespace shellforge;
using shellforge::testing::expectValidMesh;

namespace {

constexpr double kTol = 1e-9;
constexpr double kPi = std::numbers::pi;

double meanAlpha(const ShellMesh& m) {
    double sum = 0;
    int n = 0;
    for (auto f : m.mesh().faces()) sum += m.faceAlpha(f), ++n;
    return sum / n;
}

// Every node is a vertex at its position, consecutive nodes share an edge flagged trimming.
void expectCurveInMesh(const ShellMesh& m, const TrimCurve& curve, const std::vector<TriMesh::VertexHandle>& vertices) {
    ASSERT_EQ(vertices.size(), curve.positions.size());
    for (std::size_t i = 0; i < vertices.size(); ++i) {
        EXPECT_LT((m.position(vertices[i]) - curve.positions[i]).norm(), 1e-12);
        const std::size_t j = (i + 1) % vertices.size();
        if (j == 0 && !curve.closed) break;
        const auto h = m.mesh().find_halfedge(vertices[i], vertices[j]);
        ASSERT_TRUE(h.is_valid()) << "no edge between nodes " << i << " and " << j;
        EXPECT_TRUE(m.edgeFlags(m.mesh().edge_handle(h)) & EdgeOnTrimming);
    }
}

// Faces whose vertices are all farther than `distance` from every node keep their vertices
// and positions: the re-meshing is local.
void expectUnchangedFarAway(const ShellMesh& before, const ShellMesh& after, const TrimCurve& curve, double distance) {
    std::set<std::array<double, 9>> afterFaces;
    for (auto f : after.mesh().faces()) {
        std::array<double, 9> key{};
        int k = 0;
        for (auto v : after.mesh().fv_range(f)) {
            const Vec3 p = after.position(v);
            key[std::size_t(k++)] = p.x(), key[std::size_t(k++)] = p.y(), key[std::size_t(k++)] = p.z();
        }
        afterFaces.insert(key);
    }
    int checked = 0;
    for (auto f : before.mesh().faces()) {
        bool far = true;
        std::array<double, 9> key{};
        int k = 0;
        for (auto v : before.mesh().fv_range(f)) {
            const Vec3 p = before.position(v);
            for (const auto& q : curve.positions) far = far && (p - q).norm() > distance;
            key[std::size_t(k++)] = p.x(), key[std::size_t(k++)] = p.y(), key[std::size_t(k++)] = p.z();
        }
        if (!far) continue;
        ++checked;
        EXPECT_TRUE(afterFaces.count(key)) << "a face far from the curve changed";
    }
    EXPECT_GT(checked, 0);
}

void expectBandQuality(const TrimResult& r, double originalMean) {
    const QualityStats after = qualityStats(r.alphaAfter);
    EXPECT_GE(after.min, 0.4);
    EXPECT_GE(after.mean, originalMean - 0.02);
}

}  // namespace

TEST(TrimRemesh, ClosedCircleOnAPlane) {
    auto plane = makePlane(Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(0, 4, 0), kTol);
    const ShellMesh original = meshStructured(*plane, SideParameters::uniform(16, 16), kTol);
    ShellMesh m = original;
    TrimCurve circle;
    circle.closed = true;
    const int n = 25;
    for (int i = 0; i < n; ++i) {
        const double a = 2 * kPi * i / n;
        const Vec3 p(2 + std::cos(a), 2 + std::sin(a), 0);
        circle.positions.push_back(p);
        circle.uv.emplace_back(p.x() / 4, p.y() / 4);
    }
    const TrimResult r = trimAndRemesh(m, *plane, {circle}, TrimOptions{});
    expectValidMesh(m, plane.get(), 1, 1);
    ASSERT_EQ(r.curveVertices.size(), 1u);
    expectCurveInMesh(m, circle, r.curveVertices[0]);
    EXPECT_EQ(m.regions().size(), 2u);
    // The inner region has the polygon's area.
    double inner = 0;
    const int innerRegion = m.faceRegion(m.nearestFace(Vec3(2, 2, 0)));
    for (auto f : m.mesh().faces())
        if (m.faceRegion(f) == innerRegion) inner += m.faceArea(f);
    EXPECT_NEAR(inner, 0.5 * n * std::sin(2 * kPi / n), 1e-12);
    expectUnchangedFarAway(original, m, circle, 3 * 0.25);
    expectBandQuality(r, meanAlpha(original));
    // The R-tree knows the new faces and forgot the old ones.
    EXPECT_EQ(m.faceIndex().size(), std::size_t(std::distance(m.mesh().faces().begin(), m.mesh().faces().end())));
}

TEST(TrimRemesh, OpenCurveSplitsTheBoundary) {
    auto plane = makePlane(Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(0, 4, 0), kTol);
    const ShellMesh original = meshStructured(*plane, SideParameters::uniform(16, 16), kTol);
    ShellMesh m = original;
    TrimCurve line;
    for (int i = 0; i <= 16; ++i) {
        // The ends sit mid-way between boundary nodes (a boundary node never moves, so an end right
        // next to one leaves a sliver no smoothing can mend).
        const Vec3 p(4.0 * i / 16, 1.375 + 0.2 * std::sin(i * 0.4) - 0.2 * std::sin(16 * 0.4) * i / 16, 0);
        line.positions.push_back(p);
        line.uv.emplace_back(p.x() / 4, p.y() / 4);
    }
    const TrimResult r = trimAndRemesh(m, *plane, {line}, TrimOptions{});
    expectValidMesh(m, plane.get(), 1, 1);
    expectCurveInMesh(m, line, r.curveVertices[0]);
    EXPECT_EQ(m.regions().size(), 2u);
    int boundaryEdges = 0;
    for (auto e : m.mesh().edges()) boundaryEdges += (m.edgeFlags(e) & EdgeOnBoundary) ? 1 : 0;
    EXPECT_EQ(boundaryEdges, 4 * 16 + 2);  // both ends split a boundary edge
    expectBandQuality(r, meanAlpha(original));
}

TEST(TrimRemesh, CurveAroundACylinderCrossesTheSeam) {
    auto cylinder = makeCylinder(Vec3(0, 0, 0), Vec3(0, 0, 1), 1.0, 4.0, std::nullopt, kTol);
    const ShellMesh original = meshStructured(*cylinder, SideParameters::uniform(48, 32), kTol);
    ShellMesh m = original;
    TrimCurve ring;
    ring.closed = true;
    const int n = 48;
    for (int i = 0; i < n; ++i) {
        const double u = (i + 0.3) / n;
        const double v = 0.4 + 0.05 * std::sin(2 * kPi * u);
        ring.uv.emplace_back(u, v);
        ring.positions.push_back(cylinder->point(u - std::floor(u), v));
    }
    const TrimResult r = trimAndRemesh(m, *cylinder, {ring}, TrimOptions{});
    expectValidMesh(m, cylinder.get(), 0, 2);
    expectCurveInMesh(m, ring, r.curveVertices[0]);
    EXPECT_EQ(m.regions().size(), 2u);
    for (auto v : m.mesh().vertices()) {
        const Vec3 p = m.position(v);
        EXPECT_NEAR(std::hypot(p.x(), p.y()), 1.0, 1e-9);
    }
    expectUnchangedFarAway(original, m, ring, 3 * 2 * kPi / 48);
    expectBandQuality(r, meanAlpha(original));
}

TEST(TrimRemesh, CircleAroundASpherePole) {
    auto sphere = makeSphere(Vec3(0, 0, 0), Vec3(0, 0, 1), 1.0, kTol);
    const ShellMesh original = meshStructured(*sphere, SideParameters::uniform(32, 32), kTol);
    ShellMesh m = original;
    TrimCurve cap;
    cap.closed = true;
    const int n = 16;
    const double polar = std::acos(0.93);  // plane z = 0.93
    for (int i = 0; i < n; ++i) {
        const double u = double(i) / n;
        const double v = 1.0 - polar / kPi;
        cap.uv.emplace_back(u, v);
        cap.positions.push_back(sphere->point(u, v));
    }
    const TrimResult r = trimAndRemesh(m, *sphere, {cap}, TrimOptions{});
    expectValidMesh(m, sphere.get(), 2, 0, 0.2);
    expectCurveInMesh(m, cap, r.curveVertices[0]);
    EXPECT_EQ(m.regions().size(), 2u);
    for (auto v : m.mesh().vertices()) EXPECT_NEAR(m.position(v).norm(), 1.0, 1e-9);
}

// A checkpoint opened before trimAndRemesh undoes it exactly: same handles, connectivity,
// flags, regions and R-tree contents as the mesh had, on a plane (closed and open curves), a
// cylinder (across the seam) and a sphere (round the pole).
namespace {

TrimCurve circleOnPlane(double cx, double cy, double r, int n) {
    TrimCurve c;
    c.closed = true;
    for (int i = 0; i < n; ++i) {
        const double a = 2 * kPi * i / n;
        const Vec3 p(cx + r * std::cos(a), cy + r * std::sin(a), 0);
        c.positions.push_back(p);
        c.uv.emplace_back(p.x() / 4, p.y() / 4);
    }
    return c;
}

void expectUndoneExactly(const Surface& surface, const ShellMesh& original,
                         const std::vector<TrimCurve>& curves) {
    ShellMesh m = original;
    MeshCheckpoint checkpoint(m);
    TrimOptions options;
    options.findRegions = false;
    const TrimResult r = trimAndRemesh(m, surface, curves, options, &checkpoint);
    ASSERT_NE(m.mesh().n_faces(), original.mesh().n_faces()) << "the trim changed nothing";
    // Regions found locally, as intersect does, with the faces they relabel handed over too.
    std::vector<std::pair<TriMesh::FaceHandle, int>> relabelled;
    m.updateRegions(r.createdFaces, &relabelled);
    shellforge::testing::expectRegionsAreTheComponents(m);
    checkpoint.keepRegions(relabelled);
    checkpoint.restore();
    shellforge::testing::expectIdenticalMesh(m, original);
}

}  // namespace

TEST(TrimRemesh, CheckpointUndoesCurvesOnAPlane) {
    auto plane = makePlane(Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(0, 4, 0), kTol);
    ShellMesh original = meshStructured(*plane, SideParameters::uniform(16, 16), kTol);
    original.regions()[0].attributes.thickness = 0.02;
    TrimCurve line;
    for (int i = 0; i <= 16; ++i) {
        const Vec3 p(4.0 * i / 16, 3.375, 0);
        line.positions.push_back(p);
        line.uv.emplace_back(p.x() / 4, p.y() / 4);
    }
    expectUndoneExactly(*plane, original, {circleOnPlane(2, 2, 1, 25)});
    {
        // The circle cuts off old faces beyond its band: updateRegions reports them.
        ShellMesh m = original;
        TrimOptions options;
        options.findRegions = false;
        const TrimResult r = trimAndRemesh(m, *plane, {circleOnPlane(2, 2, 1, 25)}, options);
        std::vector<std::pair<TriMesh::FaceHandle, int>> relabelled;
        m.updateRegions(r.createdFaces, &relabelled);
        EXPECT_FALSE(relabelled.empty());
        for (const auto& [f, region] : relabelled) {
            EXPECT_LT(std::size_t(f.idx()), original.mesh().n_faces());
            EXPECT_EQ(region, original.faceRegion(f));
            EXPECT_NE(m.faceRegion(f), region);
        }
    }
    expectUndoneExactly(*plane, original, {line});
    // Two curves, the second inserted into the first one's band.
    expectUndoneExactly(*plane, original, {circleOnPlane(2, 2, 1, 25), circleOnPlane(2.2, 2, 0.5, 13)});
}

TEST(TrimRemesh, CheckpointUndoesARingAcrossTheSeamAndACapRoundThePole) {
    auto cylinder = makeCylinder(Vec3(0, 0, 0), Vec3(0, 0, 1), 1.0, 4.0, std::nullopt, kTol);
    const ShellMesh tube = meshStructured(*cylinder, SideParameters::uniform(48, 32), kTol);
    TrimCurve ring;
    ring.closed = true;
    for (int i = 0; i < 48; ++i) {
        const double u = (i + 0.3) / 48;
        const double v = 0.4 + 0.05 * std::sin(2 * kPi * u);
        ring.uv.emplace_back(u, v);
        ring.positions.push_back(cylinder->point(u - std::floor(u), v));
    }
    expectUndoneExactly(*cylinder, tube, {ring});

    auto sphere = makeSphere(Vec3(0, 0, 0), Vec3(0, 0, 1), 1.0, kTol);
    const ShellMesh ball = meshStructured(*sphere, SideParameters::uniform(32, 32), kTol);
    TrimCurve cap;
    cap.closed = true;
    for (int i = 0; i < 16; ++i) {
        const double u = double(i) / 16, v = 1.0 - std::acos(0.93) / kPi;
        cap.uv.emplace_back(u, v);
        cap.positions.push_back(sphere->point(u, v));
    }
    expectUndoneExactly(*sphere, ball, {cap});
}

TEST(TrimRemesh, AFailureAfterAnInsertedCurveLeavesTheMeshAsItWas) {
    auto plane = makePlane(Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(0, 4, 0), kTol);
    const ShellMesh original = meshStructured(*plane, SideParameters::uniform(16, 16), kTol);
    ShellMesh m = original;
    TrimCurve offTheMesh = circleOnPlane(2, 2, 1, 25);
    offTheMesh.positions[3] = Vec3(9, 9, 0);  // the second curve fails after the first is in
    offTheMesh.uv[3] = Vec2(2.25, 2.25);
    bool threw = false;
    try {
        MeshCheckpoint checkpoint(m);
        trimAndRemesh(m, *plane, {circleOnPlane(2, 2, 1, 25), offTheMesh}, TrimOptions{}, &checkpoint);
        checkpoint.commit();
    } catch (const TrimError&) {
        threw = true;
    }
    EXPECT_TRUE(threw);
    shellforge::testing::expectIdenticalMesh(m, original);
}

// Two (1,1) curves on a torus, half a turn apart: each winds once round both closed
// directions, so no periodic chart holds its band (an annulus round the torus both ways); each
// is inserted in open pieces. The torus is cut into two annuli.
TEST(TrimRemesh, CurvesWindingRoundBothDirectionsOfATorusAreInsertedInPieces) {
    auto torus = makeTorus(Vec3(0, 0, 0), Vec3(0, 0, 1), 2.0, 0.5, kTol);
    const ShellMesh original = meshStructured(*torus, SideParameters::uniform(48, 16), kTol);
    ShellMesh m = original;
    std::vector<TrimCurve> curves(2);
    TrimCurve allNodes;
    const int n = 96;
    for (int c = 0; c < 2; ++c) {
        curves[std::size_t(c)].closed = true;
        for (int i = 0; i < n; ++i) {
            const double t = (i + 0.3) / n;
            const Vec2 uv(t, t + 0.5 * c + 0.013 + 0.01 * std::sin(2 * kPi * t));
            curves[std::size_t(c)].uv.push_back(uv);
            const Vec3 p = torus->point(uv.x() - std::floor(uv.x()), uv.y() - std::floor(uv.y()));
            curves[std::size_t(c)].positions.push_back(p);
            allNodes.positions.push_back(p);
        }
    }
    const TrimResult r = trimAndRemesh(m, *torus, curves, TrimOptions{});
    expectValidMesh(m, torus.get(), 0, 0);
    for (int c = 0; c < 2; ++c)
        expectCurveInMesh(m, curves[std::size_t(c)], r.curveVertices[std::size_t(c)]);
    EXPECT_EQ(m.regions().size(), 2u);
    expectUnchangedFarAway(original, m, allNodes, 0.6);
    // Measured: alpha min 0.58, mean 0.87 (the mesh's 0.82).
    expectBandQuality(r, meanAlpha(original));
}
