// Issue 10 item 1: where a mesh is too coarse for the intersection curve's topology, the
// intersection refines it locally (mesh/local_refinement.h) and goes on instead of refusing.
// Each coarse pair below is refused with refinement off, and succeeds with it, holding the
// property test's invariants (tests/core/intersect_pair_generator.h).
#include <gtest/gtest.h>

#include <string>

#include "intersect_pair_generator.h"
#include "mesh/local_refinement.h"
#include "ops/intersect.h"
#include "ops/intersection_curves.h"
#include "ops/trim_remesh.h"

using namespace shellforge;
using namespace shellforge::property;

namespace {

struct Pair {
    Evaluation ev;
    double size = 1.0;
};

Pair evaluatePair(const std::string& surfaces) {
    Pair p;
    const Model model = parseModel("{\"shellforge\": 1, \"surfaces\": {" + surfaces + "}}", "pair.json");
    p.ev = evaluateModel(model);
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    for (const auto& s : p.ev.surfaces)
        for (auto v : s.mesh.mesh().vertices()) {
            lo = lo.cwiseMin(s.mesh.position(v));
            hi = hi.cwiseMax(s.mesh.position(v));
        }
    p.size = (hi - lo).norm();
    return p;
}

IntersectOutcome intersect(Pair& p, int rounds) {
    IntersectParameters parameters;
    parameters.tolerance = p.ev.tolerance;
    parameters.maxRefinementRounds = rounds;
    EvaluatedSurface& a = p.ev.surfaces[0];
    EvaluatedSurface& b = p.ev.surfaces[1];
    return intersectSurfaces(a.name, *a.surface, a.mesh, b.name, *b.surface, b.mesh, parameters);
}

// Same elements in the same order, positions, (u,v), flags and regions bit for bit.
bool sameMesh(const ShellMesh& x, const ShellMesh& y) {
    const TriMesh &m = x.mesh(), &n = y.mesh();
    if (m.n_vertices() != n.n_vertices() || m.n_faces() != n.n_faces() || m.n_edges() != n.n_edges())
        return false;
    for (auto v : m.vertices())
        if (m.point(v) != n.point(n.vertex_handle(v.idx())) ||
            x.uv(v) != y.uv(n.vertex_handle(v.idx())))
            return false;
    for (auto e : m.edges())
        if (x.edgeFlags(e) != y.edgeFlags(n.edge_handle(e.idx()))) return false;
    for (auto f : m.faces()) {
        if (x.faceRegion(f) != y.faceRegion(n.face_handle(f.idx()))) return false;
        auto fx = m.cfv_iter(f);
        auto fy = n.cfv_iter(n.face_handle(f.idx()));
        for (int k = 0; k < 3; ++k, ++fx, ++fy)
            if (fx->idx() != fy->idx()) return false;
    }
    return x.regions().size() == y.regions().size();
}

// Refused (a Refusal saying `refusal`: too coarse by default) with refinement off, meshes
// untouched; then trimmed with `rounds` of refinement (-1: the bound derived from the input):
// both meshes valid, the curve nodes on both exact surfaces, and at least one mesh refined.
template <class Refusal = CoarseMeshError>
IntersectOutcome expectRefinedInsteadOfRefused(const std::string& surfaces,
                                               const std::string& refusal, int rounds = 8) {
    Pair refused = evaluatePair(surfaces);
    const ShellMesh a0 = refused.ev.surfaces[0].mesh, b0 = refused.ev.surfaces[1].mesh;
    try {
        intersect(refused, 0);
        ADD_FAILURE() << "not refused without refinement";
    } catch (const Refusal& e) {
        EXPECT_NE(std::string(e.what()).find(refusal), std::string::npos) << e.what();
    }
    EXPECT_TRUE(sameMesh(a0, refused.ev.surfaces[0].mesh));
    EXPECT_TRUE(sameMesh(b0, refused.ev.surfaces[1].mesh));

    Pair p = evaluatePair(surfaces);
    const IntersectOutcome x = intersect(p, rounds);
    EXPECT_GE(x.curves.size(), 1u);
    EXPECT_GT(x.refinedA + x.refinedB, 0);
    for (int side = 0; side < 2; ++side) {
        const auto violations = detail::meshViolations(
            side == 0 ? "a" : "b", side == 0 ? a0 : b0, p.ev.surfaces[std::size_t(side)].mesh,
            *p.ev.surfaces[std::size_t(side)].surface, x.curves, side == 0, p.size);
        for (const auto& v : violations) ADD_FAILURE() << v;
    }
    for (const auto& c : x.curves) EXPECT_LE(c.maxGap, 1e-9 * p.size);
    return x;
}

}  // namespace

TEST(IntersectRefine, ACoarseCylinderThroughACoarseSphere) {
    const IntersectOutcome x = expectRefinedInsteadOfRefused(R"(
        "a": {"type": "sphere", "center": [0, 0, 0], "radius": 1, "axis": [0, 0, 1], "segments": [8, 4]},
        "b": {"type": "cylinder", "center": [0.35, 0.1, -2], "axis": [0, 0.05, 1], "radius": 0.3, "height": 4, "segments": [8, 1]})",
        "too coarse");
    EXPECT_EQ(x.curves.size(), 2u);  // in at the bottom, out at the top
    EXPECT_GT(x.refinedA, 0);
    EXPECT_GT(x.refinedB, 0);
    // The cylinder has one segment along its height: every split edge ends on its rim.
    bool warned = false;
    for (const auto& w : x.warnings) warned |= w.find("\"b\": the mesh was refined") != std::string::npos;
    EXPECT_TRUE(warned);
}

TEST(IntersectRefine, TwoCoarseTori) {
    const IntersectOutcome x = expectRefinedInsteadOfRefused(R"(
        "a": {"type": "torus", "center": [0, 0, 0], "axis": [0, 0, 1], "major_radius": 1, "minor_radius": 0.3, "segments": [8, 4]},
        "b": {"type": "torus", "center": [1, 0.05, 0], "axis": [0, 1, 0.1], "major_radius": 0.45, "minor_radius": 0.25, "segments": [8, 3]})",
        "crossed twice");
    EXPECT_EQ(x.refinedA, 0);
    EXPECT_GT(x.refinedB, 0);
    EXPECT_EQ(x.curves.size(), 2u);  // b's tube passes through a's twice
}

TEST(IntersectRefine, ASmallCylinderThroughAPlaneOfTwoByTwoFaces) {
    const IntersectOutcome x = expectRefinedInsteadOfRefused(R"(
        "a": {"type": "plane", "origin": [-1, -1, 0], "u": [2, 0, 0], "v": [0, 2, 0], "segments": [2, 2]},
        "b": {"type": "cylinder", "center": [0.5, 0.45, -0.5], "axis": [0, 0, 1], "radius": 0.2, "height": 1, "segments": [8, 1]})",
        "crossed twice");
    EXPECT_EQ(x.curves.size(), 1u);
    EXPECT_TRUE(x.curves[0].closed);
    EXPECT_GT(x.refinedA, 0);
}

// A mesh fine enough is not refined: the same meshes as with refinement off, bit for bit.
TEST(IntersectRefine, AFineEnoughMeshIsNotRefined) {
    const std::string surfaces = R"(
        "a": {"type": "plane", "origin": [-1, -1, 0], "u": [2, 0, 0], "v": [0, 2, 0], "segments": [20, 20]},
        "b": {"type": "cylinder", "center": [0.1, 0.05, -0.5], "axis": [0, 0, 1], "radius": 0.4, "height": 1, "segments": [24, 4]})";
    Pair off = evaluatePair(surfaces), on = evaluatePair(surfaces);
    const IntersectOutcome xOff = intersect(off, 0), xOn = intersect(on, 8);
    EXPECT_EQ(xOn.refinedA, 0);
    EXPECT_EQ(xOn.refinedB, 0);
    EXPECT_TRUE(sameMesh(off.ev.surfaces[0].mesh, on.ev.surfaces[0].mesh));
    EXPECT_TRUE(sameMesh(off.ev.surfaces[1].mesh, on.ev.surfaces[1].mesh));
    EXPECT_EQ(xOff.warnings, xOn.warnings);
}

// Past the bound the refusal stands and every split made on the way is undone.
TEST(IntersectRefine, PastTheBoundTheRefusalStandsAndTheMeshesAreRestored) {
    Pair p = evaluatePair(R"(
        "a": {"type": "plane", "origin": [-1, -1, 0], "u": [2, 0, 0], "v": [0, 2, 0], "segments": [1, 1]},
        "b": {"type": "cylinder", "center": [0.1, 0.05, -0.5], "axis": [0, 0, 1], "radius": 0.05, "height": 1, "segments": [8, 1]})");
    const ShellMesh a0 = p.ev.surfaces[0].mesh, b0 = p.ev.surfaces[1].mesh;
    EXPECT_THROW(intersect(p, 1), CoarseMeshError);
    EXPECT_TRUE(sameMesh(a0, p.ev.surfaces[0].mesh));
    EXPECT_TRUE(sameMesh(b0, p.ev.surfaces[1].mesh));
}

// A band that folds over (sphere x sphere 6146 of bench_intersect_property --seed 4000: the
// band of "b" folded next to a pole) is refused with refinement off, meshes untouched; with
// it, the faces the curve passes through at the fold are refined and the operation succeeds.
TEST(IntersectRefine, AFoldedBandIsRefinedAtTheFoldInsteadOfRefused) {
    const std::string surfaces = R"(
        "a": {"type": "sphere", "center": [0.50431244313805146, 0.35589991251558628, 0.21794778454077146], "radius": 0.95375909365032796, "axis": [-0.56968116617640685, 0.36990465295432406, 0.73391683222735127], "segments": [35, 17]},
        "b": {"type": "sphere", "center": [0.55488828650201771, 0.1659053821920401, 0.0067681132253524512], "radius": 0.93534790561889614, "axis": [0.90529075596058328, -0.30945465372744346, 0.2910093889529064], "segments": [41, 20]})";
    const IntersectOutcome x = expectRefinedInsteadOfRefused<FoldedBandError>(
        surfaces, "surface \"b\" (intersected with \"a\"): the re-meshed band folds over near",
        -1);  // the bound derived from the input
    ASSERT_EQ(x.curves.size(), 1u);
    EXPECT_EQ(x.refinedA, 0);
    EXPECT_GT(x.refinedB, 0);
}

// Splitting an edge of a structured mesh: both faces split (conforming), the node on the
// exact surface, a boundary edge's flag kept on both halves and the face R-tree current.
TEST(LocalRefinement, SplittingABoundaryEdgeKeepsItsFlagOnBothHalves) {
    Pair p = evaluatePair(R"(
        "a": {"type": "cylinder", "center": [0, 0, 0], "axis": [0, 0, 1], "radius": 1, "height": 1, "segments": [6, 2]},
        "b": {"type": "sphere", "center": [5, 0, 0], "radius": 1, "axis": [0, 0, 1], "segments": [6, 3]})");
    ShellMesh& shell = p.ev.surfaces[0].mesh;
    const Surface& surface = *p.ev.surfaces[0].surface;
    TriMesh& m = shell.mesh();
    int boundaryEdge = -1, boundaryCount = 0;
    for (auto e : m.edges())
        if (shell.edgeFlags(e) & EdgeOnBoundary) {
            ++boundaryCount;
            if (boundaryEdge < 0) boundaryEdge = e.idx();
        }
    ASSERT_GE(boundaryEdge, 0);
    const std::size_t faces = shell.faceCount(), vertices = shell.vertexCount();
    MeshCheckpoint undo(shell);
    std::vector<char> touched;
    const LocalRefinement r = splitEdges(shell, surface, {boundaryEdge, boundaryEdge}, undo, touched);
    EXPECT_EQ(r.edgeSplits, 1);
    EXPECT_EQ(r.faceSplits, 1);  // a boundary edge has one face
    EXPECT_EQ(r.nearFixed, 1);
    EXPECT_EQ(shell.faceCount(), faces + 1);
    EXPECT_EQ(shell.vertexCount(), vertices + 1);
    int boundaryAfter = 0;
    for (auto e : m.edges()) boundaryAfter += (shell.edgeFlags(e) & EdgeOnBoundary) ? 1 : 0;
    EXPECT_EQ(boundaryAfter, boundaryCount + 1);
    const TriMesh::VertexHandle v = m.vertex_handle(int(m.n_vertices()) - 1);
    const Vec2 uv = shell.uv(v);
    EXPECT_LE((surface.point(uv.x(), uv.y()) - shell.position(v)).norm(), 1e-12);
    EXPECT_NEAR(shell.position(v).head<2>().norm(), 1.0, 1e-12);  // on the cylinder, not the chord
    for (auto f : m.faces()) {
        // Every face is found through the R-tree at its own centroid.
        Vec3 c = Vec3::Zero();
        for (auto w : m.fv_range(f)) c += shell.position(w) / 3.0;
        double d = 1.0;
        shell.nearestFace(c, &d);
        EXPECT_LE(d, 1e-12);
    }
    // Longest-edge bisection of every face keeps the mesh manifold and every face turned
    // like the surface.
    std::vector<int> all;
    for (auto f : m.faces()) all.push_back(f.idx());
    std::vector<char> fresh;
    refineFaces(shell, surface, all, undo, fresh);
    for (auto f : m.faces()) {
        const auto fu = shell.faceUv(f);
        const Vec2 c = (fu[0] + fu[1] + fu[2]) / 3.0;
        auto fv = m.cfv_iter(f);
        const Vec3 a = shell.position(*fv), b = shell.position(*++fv), d = shell.position(*++fv);
        EXPECT_GT((b - a).cross(d - a).dot(surface.normal(c.x(), c.y())), 0.0);
    }
    undo.restore();
    EXPECT_EQ(shell.faceCount(), faces);
}

