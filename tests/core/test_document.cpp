#include <gtest/gtest.h>

#include <filesystem>
#include <algorithm>
#include <set>

#include "mesh_invariants.h"
#include "model/document.h"
#include "model/model.h"

using namespace shellforge;
namespace fs = std::filesystem;

namespace {

Model example(const std::string& name) {
    return readModelFile((fs::path(SHELLFORGE_SOURCE_DIR) / "resources/examples" / (name + ".json")).string());
}

std::string evaluationError(const std::string& text, double maxFaces = 50e6) {
    try {
        EvaluateOptions o;
        o.fileName = "m.json";
        o.maxFaces = maxFaces;
        evaluateModel(parseModel(text, "m.json"), o);
    } catch (const ModelError& e) {
        return e.what();
    }
    return "(no error)";
}

const char* kSquare = R"({"shellforge": 1, "curves": {
    "c1": {"type": "line", "points": [[0,0,0],[4,0,0]], "segments": 8},
    "c2": {"type": "line", "points": [[4,0,0],[4,4,0]], "segments": 6},
    "c3": {"type": "line", "points": [[4,4,0],[0,4,0]], "segments": SEG3},
    "c4": {"type": "line", "points": [[0,4,0],[0,GAP,0]], "segments": 6}},
  "surfaces": {"deck": {"type": "coons", "boundary": ["c1","c2","c3","c4"]}}})";

std::string square(const std::string& seg3, const std::string& gap) {
    std::string s = kSquare;
    s.replace(s.find("SEG3"), 4, seg3);
    s.replace(s.find("GAP"), 3, gap);
    return s;
}

}  // namespace

TEST(Document, EveryExampleGivesValidMeshes) {
    // Topology per surface type: V - E + F and the number of boundary loops.
    const std::map<SurfaceKind, std::pair<int, int>> topology = {
        {SurfaceKind::Plane, {1, 1}}, {SurfaceKind::Coons, {1, 1}}, {SurfaceKind::Nurbs, {1, 1}},
        {SurfaceKind::Cylinder, {0, 2}}, {SurfaceKind::Cone, {0, 2}}, {SurfaceKind::Sphere, {2, 0}},
        {SurfaceKind::Torus, {0, 0}}};
    for (const auto& name : {"cylinder", "torus", "coons_arcs", "primitives", "deck_plates"}) {
        SCOPED_TRACE(name);
        const Model m = example(name);
        const Evaluation ev = evaluateModel(m);
        ASSERT_EQ(ev.surfaces.size(), m.surfaces.size());
        for (std::size_t i = 0; i < m.surfaces.size(); ++i) {
            SCOPED_TRACE(m.surfaces[i].name);
            auto [euler, loops] = topology.at(m.surfaces[i].kind);
            // A partial cylinder is a disc topologically.
            if (m.surfaces[i].anglesDeg && (*m.surfaces[i].anglesDeg)[1] - (*m.surfaces[i].anglesDeg)[0] < 360) euler = 1, loops = 1;
            shellforge::testing::expectValidMesh(ev.surfaces[i].mesh, ev.surfaces[i].surface.get(), euler, loops);
        }
    }
}

TEST(Document, EveryIntersectionExampleMeetsItsFloors) {
    int examples = 0;
    for (const auto& entry : fs::directory_iterator(fs::path(SHELLFORGE_SOURCE_DIR) / "resources/examples")) {
        const std::string file = entry.path().string();
        if (entry.path().extension() != ".json" || file.find(".expected.") != std::string::npos) continue;
        const Model m = readModelFile(file);
        if (std::none_of(m.operations.begin(), m.operations.end(), [](const auto& o) { return std::holds_alternative<IntersectSpec>(o); }))
            continue;
        SCOPED_TRACE(file);
        ++examples;
        Model untrimmed = m;
        untrimmed.operations.clear();
        const Evaluation original = evaluateModel(untrimmed);
        const Evaluation ev = evaluateModel(m);
        for (const auto& s : ev.surfaces) {
            SCOPED_TRACE(s.name);
            shellforge::testing::expectValidMesh(s.mesh, s.surface.get(), shellforge::testing::kAnyTopology,
                                                 shellforge::testing::kAnyTopology);
            // Every face not removed is at least as good as the floor of the issue.
            for (auto f : s.mesh.mesh().faces()) EXPECT_GE(s.mesh.faceAlpha(f), 0.05);
            // The regions found locally after each intersection are the mesh's components.
            shellforge::testing::expectRegionsAreTheComponents(s.mesh);
        }
        double size = 0;
        for (const auto& s : ev.surfaces) {
            for (auto v : s.mesh.mesh().vertices()) size = std::max(size, s.mesh.position(v).norm());
        }
        for (std::size_t i = 0; i < m.operations.size(); ++i) {
            const auto* op = std::get_if<IntersectSpec>(&m.operations[i]);
            if (!op) continue;
            const IntersectOutcome& x = *ev.operations[i].intersect;
            const double meanA = surfaceQuality(original.findSurface(op->surfaces[0])->mesh).mean;
            const double meanB = surfaceQuality(original.findSurface(op->surfaces[1])->mesh).mean;
            EXPECT_GE(x.bandAfter.min, 0.4) << "operation " << i;
            EXPECT_GE(x.bandAfter.mean, std::min(meanA, meanB) - 0.02) << "operation " << i;
            EXPECT_FALSE(x.curves.empty());
            for (const auto& c : x.curves) EXPECT_LE(c.maxGap, 1e-9 * size);
        }
    }
    EXPECT_GE(examples, 1);
}

// The sketch-and-extrude examples: valid meshes, and the optimized zone of every extrusion at
// the issue's floors (mean alpha >= 0.85, min >= 0.3).
TEST(Document, EveryExtrudeExampleMeetsItsFloors) {
    int examples = 0;
    for (const auto& entry : fs::directory_iterator(fs::path(SHELLFORGE_SOURCE_DIR) / "resources/examples")) {
        const std::string file = entry.path().string();
        if (entry.path().extension() != ".json" || file.find(".expected.") != std::string::npos) continue;
        const Model m = readModelFile(file);
        if (std::none_of(m.operations.begin(), m.operations.end(), [](const auto& o) { return std::holds_alternative<ExtrudeSpec>(o); }))
            continue;
        SCOPED_TRACE(file);
        ++examples;
        const Evaluation ev = evaluateModel(m);
        for (const auto& s : ev.surfaces) {
            SCOPED_TRACE(s.name);
            shellforge::testing::expectValidMesh(s.mesh, s.surface.get(), shellforge::testing::kAnyTopology,
                                                 shellforge::testing::kAnyTopology);
        }
        for (std::size_t i = 0; i < m.operations.size(); ++i) {
            if (!std::holds_alternative<ExtrudeSpec>(m.operations[i])) continue;
            ASSERT_TRUE(ev.operations[i].extrude) << "operation " << i;
            const ExtrudeResult& x = *ev.operations[i].extrude;
            EXPECT_GT(x.facesAdded, 0) << "operation " << i;
            EXPECT_GE(x.quality.mean, 0.85) << "operation " << i;
            EXPECT_GE(x.quality.min, 0.3) << "operation " << i;
        }
    }
    EXPECT_GE(examples, 2);
}

TEST(Document, DeckPlatesExportIsConforming) {
    const Evaluation ev = evaluateModel(example("deck_plates"));
    const IndexedMesh all = flattenSurfaces(ev, {}, 1e-9);
    std::size_t vertices = 0, faces = 0;
    for (const auto& s : ev.surfaces) vertices += s.mesh.mesh().n_vertices(), faces += s.mesh.mesh().n_faces();
    EXPECT_EQ(all.triangles.size(), faces);
    // Pontoon plates share 4 edges of 31 nodes; the two deck patches share a curve of 25 nodes.
    EXPECT_EQ(all.nodes.size(), vertices - 4 * 31 - 25);
    // Every edge of the composite mesh is used by one or two triangles: no T-junction, no crack.
    std::map<std::pair<int, int>, int> edgeUse;
    for (const auto& t : all.triangles)
        for (int k = 0; k < 3; ++k) ++edgeUse[std::minmax(t[std::size_t(k)], t[std::size_t((k + 1) % 3)])];
    int interiorOnSharedCurves = 0;
    for (const auto& [edge, count] : edgeUse) {
        EXPECT_LE(count, 2);
        interiorOnSharedCurves += count == 2 ? 1 : 0;
    }
    EXPECT_GT(interiorOnSharedCurves, 0);
    // One group per surface region, named after it.
    std::set<std::string> groups;
    for (const auto& g : all.groups) groups.insert(g.name);
    EXPECT_TRUE(groups.count("deck_north_r0"));
    EXPECT_EQ(all.groups.size(), ev.surfaces.size());
}

TEST(Document, SetAttributesAndRemoveRegion) {
    const Evaluation ev = evaluateModel(example("platform"));
    const auto& column = ev.findSurface("column_fp")->mesh.regions().at(0);
    EXPECT_EQ(column.attributes.material, std::optional<std::string>("S355"));
    EXPECT_EQ(column.attributes.thickness, std::optional<double>(0.030));
    const Evaluation prims = evaluateModel(example("primitives"));
    EXPECT_TRUE(prims.findSurface("cone")->mesh.regions().at(0).removed);
    EXPECT_FALSE(prims.findSurface("ball")->mesh.regions().at(0).removed);
    EXPECT_EQ(surfaceQuality(prims.findSurface("cone")->mesh).count, 0u);
    const IndexedMesh exported = flattenSurfaces(prims, {"cone", "ball"}, 1e-9);
    EXPECT_EQ(exported.triangles.size(), prims.findSurface("ball")->mesh.mesh().n_faces());
}

TEST(Document, CoonsErrors) {
    EXPECT_EQ(evaluationError(square("8", "0")), "(no error)");
    EXPECT_EQ(evaluationError(square("10", "0")),
              "m.json: surfaces.deck.boundary: opposite curves \"c1\" (8 segments) and \"c3\" (10 segments) must have equal segment counts");
    const std::string gap = evaluationError(square("8", "0.25"));
    EXPECT_NE(gap.find("m.json: surfaces.deck: curves \"c4\" and \"c1\" do not meet: gap 0.25"), std::string::npos) << gap;
}

TEST(Document, FaceLimitIsCheckedBeforeMeshing) {
    const std::string huge = R"({"shellforge": 1, "surfaces": {"c": {"type": "cylinder", "center": [0,0,0],
        "axis": [0,0,1], "radius": 1, "height": 1, "segments": [2000000000, 2000000000]}}})";
    const std::string message = evaluationError(huge);
    EXPECT_NE(message.find("more than the limit of 5e+07 (--max-faces)"), std::string::npos) << message;
    EXPECT_NE(evaluationError(square("8", "0"), 50).find("more than the limit of 50"), std::string::npos);
}

TEST(Document, IntersectingAPlateAndATubeTrimsBoth) {
    const std::string text = R"({"shellforge": 1, "surfaces": {
        "a": {"type": "plane", "origin": [-2,-2,0], "u": [4,0,0], "v": [0,4,0.3], "segments": [16,16]},
        "b": {"type": "cylinder", "center": [0.1,0.05,-1], "axis": [0,0,1], "radius": 0.6, "height": 2, "segments": [32,8]}},
        "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})";
    const Evaluation ev = evaluateModel(parseModel(text, "m.json"));
    ASSERT_EQ(ev.operations.size(), 1u);
    ASSERT_TRUE(ev.operations[0].intersect);
    const IntersectOutcome& x = *ev.operations[0].intersect;
    ASSERT_EQ(x.curves.size(), 1u);
    EXPECT_TRUE(x.curves[0].closed);
    EXPECT_LT(x.curves[0].maxGap, 1e-9);
    EXPECT_EQ(x.regionsA, 2);
    EXPECT_EQ(x.regionsB, 2);
    shellforge::testing::expectValidMesh(ev.surfaces[0].mesh, ev.surfaces[0].surface.get(), 1, 1);
    shellforge::testing::expectValidMesh(ev.surfaces[1].mesh, ev.surfaces[1].surface.get(), 0, 2);
}

// Issue 10's runaway pair: two random tori (567 and 1488 quads) grew to 24 GB in 80 s. The
// second curve winds once round the thin tube of "a" over a long stretch of it: its band's
// exponential chart spans five orders of magnitude, and the rim grid, whose cell was the rim's
// longest edge in space, listed each rim edge in some 1e11 cells. Now both meshes are trimmed.
TEST(Document, TwoToriThatRanOutOfMemoryIntersect) {
    const std::string text = R"({"shellforge": 1, "surfaces": {
        "a": {"type": "torus", "center": [-0.45548854944535305, -0.33362252369961864, -0.5326643363860083],
              "axis": [0.4680186947983511, 0.8834044347448, 0.023560687436237977],
              "major_radius": 0.866801818608807, "minor_radius": 0.1474378247459618, "segments": [27, 21]},
        "b": {"type": "torus", "center": [-0.13110837116520685, 0.16661392494001848, -0.14020461434887432],
              "axis": [-0.7258772551817245, -0.25376334084837665, -0.6393014760277942],
              "major_radius": 1.1454997759969112, "minor_radius": 0.42641900269943, "segments": [62, 24]}},
        "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})";
    const Evaluation ev = evaluateModel(parseModel(text, "m.json"));
    const IntersectOutcome& x = *ev.operations.at(0).intersect;
    ASSERT_EQ(x.curves.size(), 2u);
    const Surface& a = *ev.surfaces[0].surface;
    const Surface& b = *ev.surfaces[1].surface;
    for (const auto& c : x.curves) {
        EXPECT_TRUE(c.closed);
        EXPECT_LT(c.maxGap, 1e-9);
        for (std::size_t i = 0; i < c.points.size(); ++i) {
            EXPECT_LT((a.point(c.uvA[i].x(), c.uvA[i].y()) - c.points[i]).norm(), 1e-9);
            EXPECT_LT((b.point(c.uvB[i].x(), c.uvB[i].y()) - c.points[i]).norm(), 1e-9);
        }
    }
    // Both curves go round the tube of "a" (two bands of it) and are contractible on "b".
    EXPECT_EQ(x.regionsA, 2);
    EXPECT_EQ(x.regionsB, 3);
    for (const auto& s : ev.surfaces)
        shellforge::testing::expectValidMesh(s.mesh, s.surface.get(), 0, 0);
}

// A spacing far below the edge length asked for some 1e8 curve nodes and ran out of memory;
// the curve's size is bounded by the edges it crosses, and the model is refused saying so.
TEST(Document, ASpacingThatWouldNeedMillionsOfNodesIsRefused) {
    const std::string text = R"({"shellforge": 1, "surfaces": {
        "a": {"type": "plane", "origin": [-2,-2,0], "u": [4,0,0], "v": [0,4,0.3], "segments": [16,16]},
        "b": {"type": "cylinder", "center": [0.1,0.05,-1], "axis": [0,0,1], "radius": 0.6, "height": 2, "segments": [32,8]}},
        "operations": [{"op": "intersect", "surfaces": ["a", "b"], "spacing": 1e-7}]})";
    const std::string message = evaluationError(text);
    EXPECT_NE(message.find("intersection of surfaces \"a\" and \"b\": the intersection curve would need"),
              std::string::npos) << message;
    EXPECT_NE(message.find("use a larger spacing near ("), std::string::npos) << message;
}

TEST(Document, FailedIntersectionLeavesTheMeshesAsTheyWere) {
    const std::string text = R"({"shellforge": 1, "surfaces": {
        "a": {"type": "plane", "origin": [0,0,0], "u": [2,0,0], "v": [0,2,0], "segments": [4,4]},
        "b": {"type": "plane", "origin": [0.5,0.5,0], "u": [2,0,0], "v": [0,2,0], "segments": [5,5]}},
        "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})";
    Model m = parseModel(text, "m.json");
    const auto message = evaluationError(text);
    EXPECT_NE(message.find("m.json: operations[0]: surfaces \"a\" and \"b\" coincide"), std::string::npos) << message;
    // Run the operation by hand on an evaluation without it: the meshes stay as they were.
    Model withoutOps = m;
    withoutOps.operations.clear();
    Evaluation ev = evaluateModel(withoutOps);
    const std::size_t faces = ev.surfaces[0].mesh.faceCount();
    const Vec3 first = ev.surfaces[0].mesh.position(ev.surfaces[0].mesh.mesh().vertex_handle(0));
    EXPECT_THROW(applyOperation(m, 0, ev, "m.json"), ModelError);
    EXPECT_EQ(ev.surfaces[0].mesh.faceCount(), faces);
    EXPECT_EQ(ev.surfaces[0].mesh.position(ev.surfaces[0].mesh.mesh().vertex_handle(0)), first);
    EXPECT_TRUE(ev.operations.empty());
}

TEST(Document, CoonsWithCoincidentSidesIsWeldedAcrossTheSeam) {
    // A tube as a Coons patch: two full circles joined by one seam line used twice.
    const std::string text = R"({"shellforge": 1, "curves": {
        "bottom": {"type": "arc", "center": [0,0,0], "start": [1,0,0], "end": [1,0,0], "normal": [0,0,1],
                   "sweep_deg": 360, "segments": 24},
        "top":    {"type": "arc", "center": [0,0,2], "start": [1,0,2], "end": [1,0,2], "normal": [0,0,1],
                   "sweep_deg": 360, "segments": 24},
        "seam":   {"type": "line", "points": [[1,0,0],[1,0,2]], "segments": 8}},
      "surfaces": {"tube": {"type": "coons", "boundary": ["bottom", "seam", "top", "seam"]}}})";
    const Evaluation ev = evaluateModel(parseModel(text, "tube.json"));
    const EvaluatedSurface& tube = ev.surfaces.at(0);
    EXPECT_TRUE(tube.surface->periodicU());
    EXPECT_EQ(tube.mesh.mesh().n_vertices(), 24u * 9u);
    shellforge::testing::expectValidMesh(tube.mesh, tube.surface.get(), 0, 2);
    for (auto v : tube.mesh.mesh().vertices()) {
        const Vec3 p = tube.mesh.position(v);
        EXPECT_NEAR(std::hypot(p.x(), p.y()), 1.0, 1e-12);
    }
}

TEST(Document, SurfacesThatDoNotMeetAreLeftAloneWithAWarning) {
    const std::string text = R"({"shellforge": 1, "surfaces": {
        "a": {"type": "cylinder", "center": [0,0,0], "axis": [0,0,1], "radius": 1, "height": 2, "segments": [24,8]},
        "b": {"type": "plane", "origin": [-2,-2,3], "u": [4,0,0], "v": [0,4,0], "segments": [8,8]}},
        "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})";
    Model m = parseModel(text, "m.json");
    const Evaluation ev = evaluateModel(m);
    Model untrimmed = m;
    untrimmed.operations.clear();
    const Evaluation original = evaluateModel(untrimmed);
    const IntersectOutcome& x = *ev.operations.at(0).intersect;
    EXPECT_TRUE(x.curves.empty());
    EXPECT_FALSE(x.warnings.empty());
    for (std::size_t s = 0; s < 2; ++s) {
        const ShellMesh& after = ev.surfaces[s].mesh;
        const ShellMesh& before = original.surfaces[s].mesh;
        ASSERT_EQ(after.faceCount(), before.faceCount());
        for (auto v : before.mesh().vertices()) EXPECT_EQ(after.position(v), before.position(v));
        EXPECT_EQ(after.regions().size(), 1u);
    }
}

TEST(Document, IntersectingTwoSpheresTrimsBoth) {
    // The curve on the smaller sphere passes near its poles: the chart there is the plane
    // normal to the band, not (u,v).
    for (const char* centre : {"[1.2,0.05,0.03]", "[1.2,0,0]", "[0.9,0.3,0.2]"}) {
        SCOPED_TRACE(centre);
        const std::string text = std::string(R"({"shellforge": 1, "surfaces": {
            "a": {"type": "sphere", "center": [0,0,0], "radius": 1, "segments": [32,16]},
            "b": {"type": "sphere", "center": )") + centre + R"(, "radius": 0.8, "segments": [32,16]}},
            "operations": [{"op": "intersect", "surfaces": ["a", "b"]}]})";
        const Evaluation ev = evaluateModel(parseModel(text, "m.json"));
        const IntersectOutcome& x = *ev.operations.at(0).intersect;
        ASSERT_EQ(x.curves.size(), 1u);
        EXPECT_TRUE(x.curves[0].closed);
        EXPECT_LT(x.curves[0].maxGap, 1e-9);
        EXPECT_EQ(x.regionsA, 2);
        EXPECT_EQ(x.regionsB, 2);
        // The band's one-ring holds pole triangles of the original meshes (alpha 0.3185): the
        // band is no worse than those.
        EXPECT_GE(x.bandAfter.min, 0.3185 - 1e-4);
        EXPECT_GE(x.bandAfter.mean, 0.8);
        for (const auto& s : ev.surfaces) shellforge::testing::expectValidMesh(s.mesh, s.surface.get(), 2, 0, 0.2);
    }
}

TEST(Document, ABandOnAPlateOfTwoTrianglesIsGradedAboveTheFloor) {
    // A thin pin through a plate meshed with 2 triangles: the whole circle lies inside one
    // face, whose rim edges are 20 times longer than the curve's node spacing. That was a
    // sliver (alpha 0.01, warned): the band's Steiner points could go nowhere, since the
    // diametral circles of the long rim edges held the whole band. They now go wherever they
    // see no fixed edge wider than 120 degrees, and grade the band from the curve to the rim.
    auto model = [](int plateSegments) {
        const std::string s = std::to_string(plateSegments);
        return std::string(R"({"shellforge": 1, "surfaces": {
          "plate": {"type": "plane", "origin": [-2,-2,0], "u": [4,0,0], "v": [0,4,0], "segments": [)") +
               s + "," + s + R"(]},
          "pin": {"type": "cylinder", "center": [1,-1,-1], "axis": [0,0,1], "radius": 0.2, "height": 2, "segments": [32, 48]}},
         "operations": [{"op": "intersect", "surfaces": ["plate", "pin"]}]})";
    };
    for (int segments : {1, 19}) {
        SCOPED_TRACE(segments);
        const Evaluation ev = evaluateModel(parseModel(model(segments), "pin.json"));
        EXPECT_TRUE(ev.operations.at(0).intersect->warnings.empty());
        EXPECT_GE(ev.operations.at(0).intersect->bandAfter.min, 0.2);
    }
}

TEST(Document, ABandNoBetterThanASliverIsReportedWithAHint) {
    // The same pin 1e-4 from the plate's edge: the edge is split towards the curve (said), but
    // no band on it is better than a sliver, and the report says where and what to do.
    const Evaluation ev = evaluateModel(parseModel(R"({"shellforge": 1, "surfaces": {
          "plate": {"type": "plane", "origin": [-2,-2,0], "u": [4,0,0], "v": [0,4,0], "segments": [1, 1]},
          "pin": {"type": "cylinder", "center": [1.7999,-1,-1], "axis": [0,0,1], "radius": 0.2, "height": 2, "segments": [32, 48]}},
         "operations": [{"op": "intersect", "surfaces": ["plate", "pin"]}]})", "pin.json"));
    const auto& x = *ev.operations.at(0).intersect;
    ASSERT_EQ(x.warnings.size(), 2u);
    EXPECT_NE(x.warnings[0].find("surface \"plate\": the mesh is too coarse for the curve"), std::string::npos) << x.warnings[0];
    EXPECT_NE(x.warnings[0].find("times more segments there"), std::string::npos) << x.warnings[0];
    EXPECT_NE(x.warnings[1].find("surface \"plate\": its boundary was split at"), std::string::npos) << x.warnings[1];
    EXPECT_LT(x.bandAfter.min, 0.05);
    ASSERT_EQ(x.warningPlaces.size(), 2u);
    EXPECT_LT(std::abs(x.warningPlaces[0].point.x() - 2.0), 0.05);
}

TEST(Document, ALargeTJointIsTrimmedWithBothMeshesEditedSideBySide) {
    // Above 40,000 faces the two meshes' edits run on two threads: the same checks as on the
    // examples (valid meshes, regions = components, both meshes share the curve nodes).
    Model m = example("tjoint_coarse");
    m.surfaces[0].segments = {252, 128};  // ~64.5k + ~16k faces
    m.surfaces[1].segments = {126, 64};
    const Evaluation ev = evaluateModel(m);
    ASSERT_GT(ev.surfaces[0].mesh.faceCount() + ev.surfaces[1].mesh.faceCount(), 40000u);
    const IntersectOutcome& x = *ev.operations.at(0).intersect;
    ASSERT_EQ(x.curves.size(), 1u);
    EXPECT_TRUE(x.curves[0].closed);
    EXPECT_EQ(x.regionsA, 2);
    EXPECT_EQ(x.regionsB, 2);
    EXPECT_GE(x.bandAfter.min, 0.4);
    for (const auto& s : ev.surfaces) {
        shellforge::testing::expectValidMesh(s.mesh, s.surface.get(), shellforge::testing::kAnyTopology,
                                             shellforge::testing::kAnyTopology);
        shellforge::testing::expectRegionsAreTheComponents(s.mesh);
    }
    // Every curve node is a vertex of both meshes.
    for (const Vec3& p : x.curves[0].points)
        for (const auto& s : ev.surfaces) {
            double nearest = 1e300;
            const auto f = s.mesh.nearestFace(p);
            for (auto v : s.mesh.mesh().fv_range(f)) nearest = std::min(nearest, (s.mesh.position(v) - p).norm());
            EXPECT_LT(nearest, 1e-12);
        }
}

// The one count every view states: live faces (deleted ones left by local edits excluded),
// per region, and the kept total without removed regions. The T joint's main cylinder loses a
// region to remove_region and the deck_boss deck keeps deleted faces after its extrusions.
TEST(Document, FaceCountsExcludeDeletedFacesAndRemovedRegions) {
    for (const char* name : {"tjoint_coarse", "deck_boss"}) {
        SCOPED_TRACE(name);
        const Evaluation ev = evaluateModel(example(name));
        bool differs = false;
        for (const auto& s : ev.surfaces) {
            const FaceCounts counts = faceCounts(s.mesh);
            ASSERT_EQ(counts.regionFaces.size(), s.mesh.regions().size());
            std::size_t live = 0, kept = 0, removed = 0;
            double area = 0.0;
            std::vector<std::size_t> perRegion(s.mesh.regions().size(), 0);
            for (auto f : s.mesh.mesh().all_faces()) {
                if (s.mesh.mesh().status(f).deleted()) continue;
                ++live;
                const auto r = std::size_t(s.mesh.faceRegion(f));
                ++perRegion[r];
                if (s.mesh.regions()[r].removed) {
                    ++removed;
                } else {
                    ++kept;
                    area += s.mesh.faceArea(f);
                }
            }
            EXPECT_EQ(live, s.mesh.faceCount());
            EXPECT_EQ(counts.regionFaces, perRegion);
            EXPECT_EQ(counts.kept, kept);
            EXPECT_EQ(counts.removed, removed);
            EXPECT_EQ(counts.kept, surfaceQuality(s.mesh).count);
            EXPECT_NEAR(counts.keptArea, area, 1e-9 * std::max(1.0, area));
            differs |= counts.kept != s.mesh.mesh().n_faces();
        }
        EXPECT_TRUE(differs) << "the example no longer exercises deleted or removed faces";
    }
}

TEST(Document, OperationWarningsAreTheCliLines) {
    const Evaluation ev = evaluateModel(parseModel(R"({"shellforge": 1, "surfaces": {
          "plate": {"type": "plane", "origin": [-2,-2,0], "u": [4,0,0], "v": [0,4,0], "segments": [1, 1]},
          "pin": {"type": "cylinder", "center": [1.7999,-1,-1], "axis": [0,0,1], "radius": 0.2, "height": 2, "segments": [32, 48]}},
         "operations": [{"op": "remove_region", "surface": "pin", "near": [1.7999, -1, 5]},
                        {"op": "intersect", "surfaces": ["plate", "pin"]}]})", "pin.json"));
    const std::vector<std::string> warnings = operationWarnings(ev);
    ASSERT_EQ(warnings.size(), 2u);  // a sliver at the plate's edge, and the edge split
    EXPECT_EQ(warnings[0], "operations[1]: " + ev.operations[1].intersect->warnings.at(0));
    EXPECT_EQ(warnings[1], "operations[1]: " + ev.operations[1].intersect->warnings.at(1));
    EXPECT_EQ(operationWarnings(ev, 1), warnings);
    EXPECT_TRUE(operationWarnings(ev, 2).empty());
}
