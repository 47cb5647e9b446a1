// Frontal meshes in models: the examples evaluated (quality floors of the issue, conformity of a
// curve shared by three plates), the remesh operation after an intersection, errors with the
// model's paths, and EditableDocument's surface-by-surface evaluation telling the same truth as
// evaluateModel.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "mesh/frontal_remesh.h"
#include "mesh/quality.h"
#include "mesh/size_field.h"
#include "model/document.h"
#include "model/editable_document.h"
#include "model/model.h"
#include "model/report.h"

using namespace shellforge;
namespace fs = std::filesystem;

namespace {

const fs::path kExamples = fs::path(SHELLFORGE_SOURCE_DIR) / "resources/examples";

Evaluation evaluateExample(const std::string& name) {
    EvaluateOptions o;
    o.fileName = (kExamples / name).string();
    return evaluateModel(readModelFile(o.fileName), o);
}

EvaluateOptions options(const std::string& file) {
    EvaluateOptions o;
    o.fileName = file;
    return o;
}

std::string errorOf(const std::string& text) {
    try {
        evaluateModel(parseModel(text, "m.json"), options("m.json"));
    } catch (const ModelError& e) {
        return e.what();
    }
    return "(no error)";
}

// Every vertex of the mesh within `distance` of the segment a-b, as points.
std::vector<Vec3> verticesOnSegment(const ShellMesh& mesh, const Vec3& a, const Vec3& b, double distance) {
    std::vector<Vec3> points;
    for (auto v : mesh.mesh().vertices()) {
        const Vec3 p = mesh.position(v);
        const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
        if ((a + t * (b - a) - p).norm() < distance) points.push_back(p);
    }
    std::sort(points.begin(), points.end(), [](const Vec3& p, const Vec3& q) { return p.y() < q.y(); });
    return points;
}

// Manifold, consistently oriented (every interior edge used once each way): what every frontal
// mesh must be.
void expectManifoldAndOriented(const ShellMesh& mesh) {
    const TriMesh& m = mesh.mesh();
    for (auto e : m.edges()) {
        if (m.status(e).deleted()) continue;
        EXPECT_FALSE(m.is_boundary(m.halfedge_handle(e, 0)) && m.is_boundary(m.halfedge_handle(e, 1)));
    }
    for (auto v : m.vertices()) {
        if (!m.status(v).deleted()) {
            EXPECT_TRUE(m.is_manifold(v));
        }
    }
    for (auto f : m.faces()) {
        if (!m.status(f).deleted()) {
            EXPECT_GT(mesh.faceArea(f), 0.0);
        }
    }
}

}  // namespace

TEST(FrontalModel, DeckWithColumnHolesIsGradedAndGood) {
    const Evaluation ev = evaluateExample("frontal_deck.json");
    const EvaluatedSurface& deck = ev.surfaces.at(0);
    ASSERT_TRUE(deck.frontal);
    expectManifoldAndOriented(deck.mesh);
    const QualityStats q = surfaceQuality(deck.mesh);
    EXPECT_EQ(q.count, deck.frontal->elements);
    // The stiffener's attractor is anisotropic (0.5 along, 0.12 across): shape is judged in the
    // size field's metric, where its elements are equilateral.
    EXPECT_GE(deck.frontal->quality.metricAlphaMean, 0.95);
    EXPECT_GE(deck.frontal->quality.metricAlphaMin, 0.6);
    EXPECT_GE(deck.frontal->quality.edgesNearUnit, 0.95);
    // Graded: the edges at the holes are about 0.15, those far from them about 0.8.
    double nearHole = 0.0, far = 0.0;
    int nNear = 0, nFar = 0;
    for (auto e : deck.mesh.mesh().edges()) {
        const auto h = deck.mesh.mesh().halfedge_handle(e, 0);
        const Vec3 a = deck.mesh.position(deck.mesh.mesh().from_vertex_handle(h));
        const Vec3 b = deck.mesh.position(deck.mesh.mesh().to_vertex_handle(h));
        const Vec3 mid = 0.5 * (a + b);
        const double toHole = std::min((mid - Vec3(5, 6, 0)).norm(), (mid - Vec3(15, 6, 0)).norm()) - 1.5;
        if (toHole < 0.1) nearHole += (b - a).norm(), ++nNear;
        if (toHole > 3.5 && std::abs(mid.y() - 10.0) > 2.5) far += (b - a).norm(), ++nFar;
    }
    ASSERT_GT(nNear, 0);
    ASSERT_GT(nFar, 0);
    EXPECT_NEAR(nearHole / nNear, 0.15, 0.05);
    EXPECT_NEAR(far / nFar, 0.8, 0.2);
    // The holes' boundary nodes lie on the circles.
    for (auto v : deck.mesh.mesh().vertices()) {
        const Vec3 p = deck.mesh.position(v);
        for (const Vec3& c : {Vec3(5, 6, 0), Vec3(15, 6, 0)}) EXPECT_GE((p - c).norm(), 1.5 - 1e-9);
    }
}

TEST(FrontalModel, ShapesMeetTheQualityFloors) {
    const Evaluation ev = evaluateExample("frontal_shapes.json");
    ASSERT_EQ(ev.surfaces.size(), 4u);
    for (const auto& s : ev.surfaces) {
        SCOPED_TRACE(s.name);
        ASSERT_TRUE(s.frontal);
        expectManifoldAndOriented(s.mesh);
        // The issue's isotropic floors: mean alpha 0.98, min 0.7 (0.6 on a sphere with both
        // poles), 97% of edges within [0.7, 1.3]; a cone's apex (its 200 degrees around cannot be
        // split into equilateral triangles) a little below.
        const QualityStats q = surfaceQuality(s.mesh);
        const bool apex = s.name == "hopper";
        EXPECT_GE(q.mean, apex ? 0.97 : 0.98);
        EXPECT_GE(q.min, s.name == "buoy" || apex ? 0.6 : 0.7);
        EXPECT_GE(s.frontal->quality.edgesNearUnit, apex ? 0.95 : 0.97);
        // Every vertex on its exact surface.
        for (auto v : s.mesh.mesh().vertices()) {
            const Vec2 uv = s.mesh.uv(v);
            EXPECT_LT((s.surface->point(uv.x(), uv.y()) - s.mesh.position(v)).norm(), 1e-9);
        }
    }
}

TEST(FrontalModel, ThreePlatesShareTheJunctionsNodes) {
    const Evaluation ev = evaluateExample("branch_plates.json");
    ASSERT_EQ(ev.surfaces.size(), 3u);
    // The finest plate (size 0.1) decides: the 2 m junction gets 20 segments on all three.
    std::vector<std::vector<Vec3>> on;
    for (const auto& s : ev.surfaces) on.push_back(verticesOnSegment(s.mesh, Vec3(0, 0, 0), Vec3(0, 2, 0), 1e-9));
    ASSERT_EQ(on[0].size(), 21u);
    for (std::size_t k = 1; k < 3; ++k) {
        ASSERT_EQ(on[k].size(), on[0].size());
        for (std::size_t i = 0; i < on[0].size(); ++i) EXPECT_LT((on[k][i] - on[0][i]).norm(), 1e-12);
    }
    // One conforming mesh: the export writes the junction's nodes once.
    const IndexedMesh flat = flattenSurfaces(ev, {}, 1e-9);
    std::size_t faces = 0, vertices = 0;
    for (const auto& s : ev.surfaces) faces += s.mesh.faceCount(), vertices += s.mesh.vertexCount();
    EXPECT_EQ(flat.triangles.size(), faces);
    EXPECT_EQ(flat.nodes.size(), vertices - 2 * 21);
}

TEST(FrontalModel, ThreePlatesOfOneSizeMeetTheIsotropicFloors) {
    Model model = readModelFile((kExamples / "branch_plates.json").string());
    for (auto& s : model.surfaces) {
        s.mesh.size = SizeFieldSpec();
        s.mesh.size.defaultSize = 0.1;
    }
    model.exports.clear();
    const Evaluation ev = evaluateModel(model, options("branch.json"));
    for (const auto& s : ev.surfaces) {
        SCOPED_TRACE(s.name);
        const QualityStats q = surfaceQuality(s.mesh);
        EXPECT_GE(q.mean, 0.98);
        EXPECT_GE(q.min, 0.7);
        EXPECT_GE(s.frontal->quality.edgesNearUnit, 0.97);
        EXPECT_EQ(verticesOnSegment(s.mesh, Vec3(0, 0, 0), Vec3(0, 2, 0), 1e-9).size(), 21u);
    }
}

TEST(FrontalModel, EditableDocumentGivesTheSameMeshes) {
    for (const char* name : {"branch_plates.json", "frontal_deck.json"}) {
        SCOPED_TRACE(name);
        const Evaluation whole = evaluateExample(name);
        EvaluateOptions o;
        o.fileName = (kExamples / name).string();
        EditableDocument doc(readModelFile(o.fileName), o);
        ASSERT_TRUE(doc.evaluate()) << doc.error();
        ASSERT_EQ(doc.evaluation()->surfaces.size(), whole.surfaces.size());
        for (std::size_t i = 0; i < whole.surfaces.size(); ++i) {
            EXPECT_EQ(doc.evaluation()->surfaces[i].mesh.faceCount(), whole.surfaces[i].mesh.faceCount());
            EXPECT_EQ(doc.evaluation()->surfaces[i].mesh.vertexCount(), whole.surfaces[i].mesh.vertexCount());
        }
    }
}

TEST(FrontalModel, RemeshGradesTheRegionAroundAColumnHole) {
    // A structured deck cut by a column; its outer region meshed again, graded towards the hole.
    const std::string text = R"({"shellforge": 1,
      "surfaces": {
        "deck": {"type": "plane", "origin": [0, 0, 0], "u": [10, 0, 0], "v": [0, 10, 0], "segments": [20, 20]},
        "column": {"type": "cylinder", "center": [5, 5, -2], "axis": [0, 0, 1], "radius": 1.3, "height": 4,
                   "segments": [48, 8]}},
      "operations": [
        {"op": "intersect", "surfaces": ["deck", "column"]},
        {"op": "set_attributes", "surface": "deck", "near": [0.2, 0.2, 0], "attributes": {"thickness": 0.02}},
        {"op": "remesh", "surface": "deck", "near": [0.2, 0.2, 0],
         "size": {"default": 0.7, "attractors": [{"point": [5, 5, 0], "size": 0.35, "radius": 1.4}], "growth": 1.2}}]})";
    const Model model = parseModel(text, "m.json");
    Model before = model;
    before.operations.pop_back();
    const Evaluation a = evaluateModel(before, options("m.json"));
    const Evaluation b = evaluateModel(model, options("m.json"));
    const ShellMesh& deckA = a.findSurface("deck")->mesh;
    const ShellMesh& deckB = b.findSurface("deck")->mesh;
    ASSERT_TRUE(b.operations.back().remesh);
    const RegionRemeshResult& r = *b.operations.back().remesh;
    EXPECT_GT(r.facesAdded, 0u);
    EXPECT_GE(r.quality.alpha.mean, 0.9);
    EXPECT_GE(r.quality.alpha.min, 0.5);
    // Same regions, attributes kept; the hole's disk untouched.
    ASSERT_EQ(deckB.regions().size(), deckA.regions().size());
    const FaceCounts ca = faceCounts(deckA), cb = faceCounts(deckB);
    const auto outer = std::size_t(deckA.faceRegion(deckA.nearestFace(Vec3(0.2, 0.2, 0))));
    EXPECT_EQ(deckB.regions()[outer].attributes.thickness, 0.02);
    for (std::size_t i = 0; i < ca.regionFaces.size(); ++i) {
        if (i == outer) continue;
        EXPECT_EQ(cb.regionFaces[i], ca.regionFaces[i]);
    }
    EXPECT_NEAR(cb.regionArea[outer], ca.regionArea[outer], 1e-9 * ca.regionArea[outer]);
    // Every node on the trimming curve and the deck's border is kept.
    std::set<std::pair<long, long>> boundaryA, boundaryB;
    auto collect = [](const ShellMesh& m, std::set<std::pair<long, long>>& out) {
        for (auto e : m.mesh().edges()) {
            if (m.mesh().status(e).deleted() || m.edgeFlags(e) == 0) continue;
            const auto h = m.mesh().halfedge_handle(e, 0);
            const Vec3 p = m.position(m.mesh().from_vertex_handle(h));
            out.insert({std::lround(p.x() * 1e9), std::lround(p.y() * 1e9)});
        }
    };
    collect(deckA, boundaryA);
    collect(deckB, boundaryB);
    EXPECT_EQ(boundaryA, boundaryB);
    // Graded: small edges at the hole.
    double shortest = 1e9;
    for (auto e : deckB.mesh().edges()) {
        if (deckB.mesh().status(e).deleted()) continue;
        shortest = std::min(shortest, deckB.mesh().calc_edge_length(e));
    }
    EXPECT_LT(shortest, 0.45);
    expectManifoldAndOriented(deckB);
    EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
    // A size far finer than the kept boundary nodes: done, with a warning saying where.
    Model tooFine = model;
    std::get<RemeshSpec>(tooFine.operations.back()).size.points.at(0).size = 0.1;
    const Evaluation c = evaluateModel(tooFine, options("m.json"));
    const auto warnings = operationWarnings(c);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("operations[2]: the region's boundary edges are up to"), std::string::npos) << warnings[0];
    // A size far too fine: refused at once, the deck as it was before the operation.
    Model wayTooFine = model;
    std::get<RemeshSpec>(wayTooFine.operations.back()).size.defaultSize = 1e-5;
    std::get<RemeshSpec>(wayTooFine.operations.back()).size.points.clear();
    try {
        evaluateModel(wayTooFine, options("m.json"));
        ADD_FAILURE() << "no error";
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find("m.json: operations[2]: cannot remesh the region: the size field asks for about"),
                  std::string::npos) << e.what();
    }
    // The report names it.
    EXPECT_NE(reportJson(model, b, {}, 0.0).find("\"faces_added\""), std::string::npos);
}

namespace {

// The positions of the vertices on flagged or boundary edges (the nodes remesh must keep), at 1e-9.
std::multiset<std::array<long, 3>> keptNodes(const ShellMesh& m) {
    std::set<int> seen;
    std::multiset<std::array<long, 3>> out;
    for (auto e : m.mesh().edges()) {
        if (m.mesh().status(e).deleted() || (m.edgeFlags(e) == 0 && !m.mesh().is_boundary(e))) continue;
        for (int k = 0; k < 2; ++k) {
            const auto v = k ? m.mesh().to_vertex_handle(m.mesh().halfedge_handle(e, 0))
                             : m.mesh().from_vertex_handle(m.mesh().halfedge_handle(e, 0));
            if (!seen.insert(v.idx()).second) continue;
            const Vec3 p = m.position(v);
            out.insert({std::lround(p.x() * 1e9), std::lround(p.y() * 1e9), std::lround(p.z() * 1e9)});
        }
    }
    return out;
}

// What a remesh must leave on a region that wraps or holds a pole: the kept nodes unchanged,
// one manifold mesh oriented like the surface, nodes on the exact surface, the issue's quality
// floors, and as many elements as the metric area asks.
void expectGoodRemesh(const Model& model, const std::string& surface, double sizeScale) {
    Model before = model;
    before.operations.pop_back();
    const Evaluation a = evaluateModel(before, options("m.json"));
    const Evaluation b = evaluateModel(model, options("m.json"));
    ASSERT_TRUE(b.operations.back().remesh);
    const RegionRemeshResult& r = *b.operations.back().remesh;
    const EvaluatedSurface& s = *b.findSurface(surface);
    const ShellMesh& mb = s.mesh;
    EXPECT_EQ(keptNodes(a.findSurface(surface)->mesh), keptNodes(mb));
    expectManifoldAndOriented(mb);
    const auto& spec = std::get<RemeshSpec>(model.operations.back());
    const SizeField size(spec.size, {});
    const int region = mb.faceRegion(mb.nearestFace(spec.near));
    double metricArea = 0.0;
    std::size_t faces = 0;
    for (auto f : mb.mesh().faces()) {
        if (mb.mesh().status(f).deleted() || mb.faceRegion(f) != region) continue;
        ++faces;
        std::array<Vec3, 3> p;
        int i = 0;
        for (auto v : mb.mesh().fv_range(f)) {
            p[std::size_t(i++)] = mb.position(v);
            EXPECT_LT((s.surface->point(mb.uv(v).x(), mb.uv(v).y()) - mb.position(v)).norm(), 1e-9 * sizeScale);
        }
        const Vec3 n = (p[1] - p[0]).cross(p[2] - p[0]);
        // Oriented like the surface (a face's normal against S_u x S_v at a corner off any pole).
        Vec3 su = Vec3::Zero(), sv = Vec3::Zero();
        for (auto v : mb.mesh().fv_range(f)) {
            s.surface->derivatives(mb.uv(v).x(), mb.uv(v).y(), su, sv);
            if (su.cross(sv).norm() > 1e-6 * su.norm() * sv.norm()) break;
        }
        EXPECT_GT(n.dot(su.cross(sv)), 0.0);
        const Vec3 c = (p[0] + p[1] + p[2]) / 3.0;
        metricArea += 0.5 * n.norm() * size.metric(c).trace() / 3.0;  // isotropic: area / h^2
    }
    EXPECT_EQ(faces, r.facesAdded);
    EXPECT_NEAR(double(faces), metricArea / (std::sqrt(3.0) / 4.0), 0.1 * double(faces));
    EXPECT_GE(r.quality.alpha.min, 0.6);
    EXPECT_GE(r.quality.alpha.mean, 0.9);
    std::printf("remesh of %s: %zu faces (metric area / (sqrt 3 / 4): %.0f), alpha min %.3f mean %.3f, %.3f s\n",
                surface.c_str(), faces, metricArea / (std::sqrt(3.0) / 4.0), r.quality.alpha.min, r.quality.alpha.mean,
                r.seconds);
}

}  // namespace

TEST(FrontalModel, RemeshOfACylindersRegionThatWrapsAroundItsAxis) {
    // A T-joint: the main cylinder's region with the branch's hole wraps round its axis (an
    // annulus chart); meshed again graded towards the weld.
    const std::string text = R"({"shellforge": 1,
      "surfaces": {
        "main": {"type": "cylinder", "center": [0, 0, -2], "axis": [0, 0, 1], "radius": 1, "height": 4, "segments": [48, 24]},
        "branch": {"type": "cylinder", "center": [0, 0, 0], "axis": [1, 0, 0], "radius": 0.5, "height": 2, "segments": [32, 16]}},
      "operations": [
        {"op": "intersect", "surfaces": ["main", "branch"]},
        {"op": "remove_region", "surface": "branch", "near": [0.2, 0, 0.5]},
        {"op": "remove_region", "surface": "main", "near": [1, 0, 0]},
        {"op": "remesh", "surface": "main", "near": [-1, 0, 0],
         "size": {"default": 0.14, "attractors": [{"point": [1, 0, 0], "size": 0.09, "radius": 0.8}], "growth": 1.2}}]})";
    expectGoodRemesh(parseModel(text, "m.json"), "main", 0.1);
}

TEST(FrontalModel, RemeshOfASphereCapRoundItsPole) {
    // A sphere cut by a deck: the cap above holds the north pole (a polar disk chart).
    const std::string text = R"({"shellforge": 1,
      "surfaces": {
        "ball": {"type": "sphere", "center": [0, 0, 0], "radius": 1, "segments": [32, 16]},
        "deck": {"type": "plane", "origin": [-2, -2, 0.3], "u": [4, 0, 0], "v": [0, 4, 0], "segments": [16, 16]}},
      "operations": [
        {"op": "intersect", "surfaces": ["ball", "deck"]},
        {"op": "remesh", "surface": "ball", "near": [0, 0, 1], "size": {"default": 0.18}}]})";
    expectGoodRemesh(parseModel(text, "m.json"), "ball", 0.1);
}

TEST(FrontalModel, RemeshOfATorusRegionThatWrapsBothWays) {
    // A post through a torus's tube: the torus less the two holes wraps around both directions;
    // cut open along a small circle of the tube, then an annulus.
    const std::string text = R"({"shellforge": 1,
      "surfaces": {
        "ring": {"type": "torus", "center": [0, 0, 0], "axis": [0, 0, 1], "major_radius": 2, "minor_radius": 0.6,
                 "segments": [64, 24]},
        "post": {"type": "cylinder", "center": [2, 0, -1.5], "axis": [0, 0, 1], "radius": 0.3, "height": 3, "segments": [32, 12]}},
      "operations": [
        {"op": "intersect", "surfaces": ["ring", "post"]},
        {"op": "remesh", "surface": "ring", "near": [-2.6, 0, 0],
         "size": {"default": 0.16, "attractors": [{"point": [2, 0, 0.6], "size": 0.08, "radius": 0.6}], "growth": 1.2}}]})";
    expectGoodRemesh(parseModel(text, "m.json"), "ring", 0.1);
}

TEST(FrontalModel, RemeshOfALongBraceRegion) {
    // A brace forty radii long with a stub's hole: an annulus conformal to it would span radii a
    // factor e^40 apart; the chart's exponent is capped at 12 (and stretched along the brace).
    const std::string text = R"({"shellforge": 1,
      "surfaces": {
        "brace": {"type": "cylinder", "center": [-10, 0, 0], "axis": [1, 0, 0], "radius": 0.5, "height": 20, "segments": [32, 160]},
        "stub": {"type": "cylinder", "center": [1, 0, 0], "axis": [0, 0, 1], "radius": 0.25, "height": 1.5, "segments": [24, 8]}},
      "operations": [
        {"op": "intersect", "surfaces": ["brace", "stub"]},
        {"op": "remove_region", "surface": "brace", "near": [1, 0, 0.5]},
        {"op": "remesh", "surface": "brace", "near": [-3, 0, -0.5], "size": {"default": 0.1}}]})";
    expectGoodRemesh(parseModel(text, "m.json"), "brace", 0.1);
}

TEST(FrontalModel, RemeshOfAHopperRegionRoundItsApex) {
    // A cone cut by a deck: the region below holds the apex, kept as a node.
    const std::string text = R"({"shellforge": 1,
      "surfaces": {
        "hopper": {"type": "cone", "center": [0, 0, 0], "axis": [0, 0, 1], "radius": [0, 1.5], "height": 2, "segments": [32, 12]},
        "deck": {"type": "plane", "origin": [-2, -2, 1.2], "u": [4, 0, 0], "v": [0, 4, 0], "segments": [16, 16]}},
      "operations": [
        {"op": "intersect", "surfaces": ["hopper", "deck"]},
        {"op": "remesh", "surface": "hopper", "near": [0, 0, 0.1], "size": {"default": 0.15}}]})";
    expectGoodRemesh(parseModel(text, "m.json"), "hopper", 0.1);
    const Evaluation ev = evaluateModel(parseModel(text, "m.json"), options("m.json"));
    int atApex = 0;
    for (auto v : ev.findSurface("hopper")->mesh.mesh().vertices())
        atApex += ev.findSurface("hopper")->mesh.position(v).norm() < 1e-12;
    EXPECT_EQ(atApex, 1);
}

namespace {

// A vessel head (a sphere) with a nozzle along x of radius `nozzle`: the nozzle's side of the
// head removed, the rest (round both poles) meshed again with `size`.
std::string vesselHead(double nozzle, const std::string& size) {
    return R"({"shellforge": 1,
      "surfaces": {
        "head": {"type": "sphere", "center": [0, 0, 0], "radius": 2, "axis": [0, 0, 1], "segments": [48, 24]},
        "nozzle": {"type": "cylinder", "center": [)" + std::string(nozzle > 1.0 ? "0" : "1.2") +
           R"(, 0, 0], "axis": [1, 0, 0], "radius": )" + std::to_string(nozzle) +
           R"(, "height": )" + std::string(nozzle > 1.0 ? "3" : "1.5") + R"(, "segments": [32, 8]}},
      "operations": [
        {"op": "intersect", "surfaces": ["head", "nozzle"]},
        {"op": "remove_region", "surface": "head", "near": [2, 0, 0]},
        {"op": "remesh", "surface": "head", "near": [0, 0, 2], "size": )" + size + "}]}";
}

}  // namespace

TEST(FrontalModel, RemeshOfAVesselHeadWithANozzleRoundBothPoles) {
    // The head's region holds both poles: cut along a latitude clear of the hole, each side a
    // polar disk, the cut's nodes shared. Graded towards the nozzle's weld.
    const std::string text =
        vesselHead(0.4, R"({"default": 0.2, "attractors": [{"point": [1.8, 0, 0], "size": 0.05, "radius": 0.5}]})");
    const Model model = parseModel(text, "m.json");
    expectGoodRemesh(model, "head", 2.0);
    Model before = model;
    before.operations.pop_back();
    const Evaluation a = evaluateModel(before, options("m.json"));
    const Evaluation b = evaluateModel(model, options("m.json"));
    const ShellMesh& ma = a.findSurface("head")->mesh;
    const ShellMesh& mb = b.findSurface("head")->mesh;
    // The region keeps its id; the others keep their faces.
    const int region = ma.faceRegion(ma.nearestFace(Vec3(0, 0, 2)));
    EXPECT_EQ(mb.faceRegion(mb.nearestFace(Vec3(0, 0, 2))), region);
    EXPECT_EQ(mb.faceRegion(mb.nearestFace(Vec3(0, 0, -2))), region);
    ASSERT_EQ(mb.regions().size(), ma.regions().size());
    const FaceCounts ca = faceCounts(ma), cb = faceCounts(mb);
    for (std::size_t i = 0; i < ca.regionFaces.size(); ++i) {
        if (int(i) == region) continue;
        EXPECT_EQ(cb.regionFaces[i], ca.regionFaces[i]);
    }
    EXPECT_NEAR(cb.regionArea[std::size_t(region)], ca.regionArea[std::size_t(region)],
                0.01 * ca.regionArea[std::size_t(region)]);
    // Each pole one vertex, its fan of good triangles (none degenerate).
    const TriMesh& m = mb.mesh();
    for (const double z : {2.0, -2.0}) {
        int atPole = 0;
        for (auto v : m.vertices()) {
            if (m.status(v).deleted() || (mb.position(v) - Vec3(0, 0, z)).norm() > 1e-9) continue;
            ++atPole;
            int fan = 0;
            for (auto f : m.vf_range(v)) {
                std::array<Vec3, 3> p;
                int i = 0;
                for (auto w : m.fv_range(f)) p[std::size_t(i++)] = mb.position(w);
                EXPECT_GE(triangleAlpha(p[0], p[1], p[2]), 0.6) << "at the pole z = " << z;
                ++fan;
            }
            EXPECT_GE(fan, 5);
        }
        EXPECT_EQ(atPole, 1) << "z = " << z;
    }
    // Graded: the faces near the attractor far smaller than those away from it.
    double nearArea = 0.0, farArea = 0.0;
    int nearCount = 0, farCount = 0;
    for (auto f : m.faces()) {
        if (m.status(f).deleted() || mb.faceRegion(f) != region) continue;
        std::array<Vec3, 3> p;
        int i = 0;
        for (auto w : m.fv_range(f)) p[std::size_t(i++)] = mb.position(w);
        const double area = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
        const double distance = ((p[0] + p[1] + p[2]) / 3.0 - Vec3(1.8, 0, 0)).norm();
        if (distance < 0.6) nearArea += area, ++nearCount;
        if (distance > 1.5) farArea += area, ++farCount;
    }
    ASSERT_GT(nearCount, 0);
    ASSERT_GT(farCount, 0);
    EXPECT_LT(nearArea / nearCount, 0.3 * farArea / farCount);
    EXPECT_GT(nearCount, 200);
}

TEST(FrontalModel, RemeshOfAVesselHeadRoundBothPolesWithAdaptivePasses) {
    // The hole's nodes finer than the size asks: the adaptive passes grade away from them, both
    // pieces in each pass.
    const Model model = parseModel(vesselHead(0.4, R"({"default": 0.3, "growth": 1.2})"), "m.json");
    expectGoodRemesh(model, "head", 2.0);
    const Evaluation b = evaluateModel(model, options("m.json"));
    ASSERT_TRUE(b.operations.back().remesh);
    EXPECT_GE(b.operations.back().remesh->passes.size(), 2u);
    EXPECT_TRUE(std::all_of(b.operations.back().remesh->passes.begin(), b.operations.back().remesh->passes.end(),
                            [](const FrontalTimes& t) { return t.front > 0.0; }));
}

TEST(FrontalModel, RemeshOfANurbsHeadRoundBothPoles) {
    // The same head as a rational NURBS sphere (rows of control points collapsed at both poles,
    // closed along u): the same cut and polar disks. The nozzle along y keeps off the seam at u = 0.
    const double s = std::sqrt(0.5);
    const std::array<std::array<double, 3>, 9> circle{{{1, 0, 1}, {1, 1, s}, {0, 1, 1}, {-1, 1, s}, {-1, 0, 1},
                                                       {-1, -1, s}, {0, -1, 1}, {1, -1, s}, {1, 0, 1}}};
    const std::array<std::array<double, 3>, 5> meridian{{{0, -1, 1}, {1, -1, s}, {1, 0, 1}, {1, 1, s}, {0, 1, 1}}};
    std::string control = "[", weights = "[";
    for (std::size_t i = 0; i < circle.size(); ++i) {
        control += i ? ", [" : "[";
        weights += i ? ", [" : "[";
        for (std::size_t j = 0; j < meridian.size(); ++j) {
            const double rho = 2.0 * meridian[j][0];
            char point[96];
            std::snprintf(point, sizeof point, "%s[%.17g, %.17g, %.17g]", j ? ", " : "", rho * circle[i][0],
                          rho * circle[i][1], 2.0 * meridian[j][1]);
            control += point;
            weights += (j ? ", " : "") + std::to_string(circle[i][2] * meridian[j][2]);
        }
        control += "]";
        weights += "]";
    }
    control += "]";
    weights += "]";
    const std::string text = R"({"shellforge": 1,
      "surfaces": {
        "head": {"type": "nurbs", "degree": [2, 2], "control": )" + control + R"(, "weights": )" + weights + R"(,
                 "knots_u": [0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1], "knots_v": [0, 0, 0, 0.5, 0.5, 1, 1, 1],
                 "segments": [48, 24]},
        "nozzle": {"type": "cylinder", "center": [0, 1.2, 0], "axis": [0, 1, 0], "radius": 0.4, "height": 1.5, "segments": [32, 8]}},
      "operations": [
        {"op": "intersect", "surfaces": ["head", "nozzle"]},
        {"op": "remove_region", "surface": "head", "near": [0, 2, 0]},
        {"op": "remesh", "surface": "head", "near": [0, 0, 2],
         "size": {"default": 0.2, "attractors": [{"point": [0, 1.8, 0], "size": 0.05, "radius": 0.5}]}}]})";
    expectGoodRemesh(parseModel(text, "m.json"), "head", 2.0);
}

TEST(FrontalModel, RemeshOfASphereRegionWithBothPolesAndTwoHoles) {
    // A nozzle through the sphere: two holes at the equator; the cut clears both.
    const std::string text = R"({"shellforge": 1,
      "surfaces": {
        "ball": {"type": "sphere", "center": [0, 0, 0], "radius": 1, "segments": [32, 16]},
        "nozzle": {"type": "cylinder", "center": [0, 0, 0], "axis": [1, 0, 0], "radius": 0.3, "height": 2, "segments": [24, 8]}},
      "operations": [
        {"op": "intersect", "surfaces": ["ball", "nozzle"]},
        {"op": "remesh", "surface": "ball", "near": [-1, 0, 0], "size": {"default": 0.2}}]})";
    expectGoodRemesh(parseModel(text, "m.json"), "ball", 1.0);
}

TEST(FrontalModel, RemeshOfASphereRegionWithNoClearLatitudeIsRefusedSayingWhere) {
    // A nozzle nearly as wide as the head: its hole reaches from near one pole to near the other,
    // so no latitude between them keeps half a size from the hole's nodes.
    const std::string text = vesselHead(1.97, R"({"default": 0.3})");
    const std::string error = errorOf(text);
    std::printf("refused: %s\n", error.c_str());
    EXPECT_NE(error.find("m.json: operations[2]: cannot remesh the region: it touches both poles (apexes) of the "
                         "surface, and "),
              std::string::npos)
        << error;
    EXPECT_NE(error.find("are too short: their few nodes, a polygon in the polar charts, would cut across the kept "
                         "nodes (near ("),
              std::string::npos)
        << error;
    // A coarser size: no latitude keeps even half a size from the hole's nodes or the poles.
    const std::string coarse = errorOf(vesselHead(1.97, R"({"default": 0.6})"));
    EXPECT_NE(coarse.find("m.json: operations[2]: cannot remesh the region: it touches both poles (apexes) of the "
                          "surface, and no line v = const to cut it into two disks along keeps half a size from its "
                          "kept nodes (the widest gap, v in ["),
              std::string::npos)
        << coarse;
    EXPECT_NE(coarse.find("(near ("), std::string::npos) << coarse;
    // The mesh as it was: remeshRegion itself, on the head before the operation.
    Model before = parseModel(text, "m.json");
    const auto spec = std::get<RemeshSpec>(before.operations.back());
    before.operations.pop_back();
    const Evaluation a = evaluateModel(before, options("m.json"));
    ShellMesh mesh = a.findSurface("head")->mesh;
    const auto snapshot = [](const ShellMesh& s) {
        std::vector<std::array<double, 3>> out;
        for (auto v : s.mesh().vertices())
            if (!s.mesh().status(v).deleted()) out.push_back({s.position(v).x(), s.position(v).y(), s.position(v).z()});
        std::vector<int> faces;
        for (auto f : s.mesh().faces())
            if (!s.mesh().status(f).deleted())
                for (auto v : s.mesh().fv_range(f)) faces.push_back(v.idx());
        return std::make_pair(out, faces);
    };
    const auto was = snapshot(mesh);
    const SizeField size(spec.size, {});
    EXPECT_THROW(remeshRegion(mesh, mesh.nearestFace(spec.near), *a.findSurface("head")->surface, size, 2), MeshingError);
    EXPECT_EQ(snapshot(mesh), was);
}

TEST(FrontalModel, ErrorsNameTheSurfaceAndTheCurve) {
    // A hole curve that is not on the plane.
    const std::string off = errorOf(R"({"shellforge": 1,
      "curves": {"hole": {"type": "arc", "center": [1,1,0.5], "start": [1.4,1,0.5], "end": [1.4,1,0.5],
                          "normal": [0,0,1], "sweep_deg": 360, "segments": 16}},
      "surfaces": {"deck": {"type": "plane", "origin": [0,0,0], "u": [2,0,0], "v": [0,2,0],
                            "mesh": {"type": "frontal", "size": 0.1}, "trim": {"holes": [["hole"]]}}}})");
    EXPECT_NE(off.find("m.json: "), std::string::npos) << off;
    EXPECT_NE(off.find("\"hole\""), std::string::npos) << off;
    // A metric far too fine for the limit: a message, not a machine out of memory.
    const std::string fine = [] {
        try {
            EvaluateOptions o = options("m.json");
            o.maxFaces = 1000;
            evaluateModel(parseModel(R"({"shellforge": 1, "surfaces": {"deck": {"type": "plane", "origin": [0,0,0],
                "u": [2,0,0], "v": [0,2,0], "mesh": {"type": "frontal", "size": 0.001}}}})", "m.json"), o);
        } catch (const ModelError& e) {
            return std::string(e.what());
        }
        return std::string("(no error)");
    }();
    EXPECT_NE(fine.find("m.json: surfaces.deck: "), std::string::npos) << fine;
}
