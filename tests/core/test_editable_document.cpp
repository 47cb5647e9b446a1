#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <fstream>

#include "model/editable_document.h"

using namespace shellforge;
namespace fs = std::filesystem;

namespace {

Model example(const std::string& name) {
    return readModelFile(
        (fs::path(SHELLFORGE_SOURCE_DIR) / "resources/examples" / (name + ".json")).string());
}

const std::vector<std::string> kExamples = {"cylinder", "torus", "coons_arcs", "primitives",
                                            "deck_plates"};

// A deck with a post through it (intersected, the inside removed) and, away from them, two
// lids lying in one plane, which an intersection refuses ("coincide"): an operation built to fail.
const char* kLids = R"({"shellforge": 1, "surfaces": {
    "deck": {"type": "plane", "origin": [-2, -2, 0], "u": [4, 0, 0], "v": [0, 4, 0], "segments": [12, 12]},
    "post": {"type": "cylinder", "center": [0.1, 0.1, -1], "axis": [0, 0, 1], "radius": 0.5, "height": 2, "segments": [24, 6]},
    "lid_a": {"type": "plane", "origin": [5, 0, 0], "u": [2, 0, 0], "v": [0, 2, 0], "segments": [4, 4]},
    "lid_b": {"type": "plane", "origin": [5.5, 0.5, 0], "u": [2, 0, 0], "v": [0, 2, 0], "segments": [5, 5]}},
  "operations": [{"op": "intersect", "surfaces": ["deck", "post"]},
                 {"op": "remove_region", "surface": "deck", "near": [0.1, 0.1, 0]}]})";

// Same surfaces, same vertex positions (exactly), same faces and regions.
void expectSameEvaluation(const Evaluation& a, const Evaluation& b) {
    ASSERT_EQ(a.surfaces.size(), b.surfaces.size());
    for (std::size_t i = 0; i < a.surfaces.size(); ++i) {
        const auto& sa = a.surfaces[i];
        const auto& sb = b.surfaces[i];
        SCOPED_TRACE(sa.name);
        ASSERT_EQ(sa.name, sb.name);
        const TriMesh& ma = sa.mesh.mesh();
        const TriMesh& mb = sb.mesh.mesh();
        ASSERT_EQ(ma.n_vertices(), mb.n_vertices());
        ASSERT_EQ(ma.n_faces(), mb.n_faces());
        for (auto v : ma.vertices()) {
            const auto w = mb.vertex_handle(unsigned(v.idx()));
            ASSERT_EQ(sa.mesh.position(v), sb.mesh.position(w)) << "vertex " << v.idx();
            // Off the surface (an extruded wall) uv is NaN on both sides.
            const Vec2 ua = sa.mesh.uv(v), ub = sb.mesh.uv(w);
            if (ua.allFinite() || ub.allFinite()) {
                ASSERT_EQ(ua, ub) << "vertex " << v.idx();
            }
        }
        for (auto f : ma.faces()) {
            const auto g = mb.face_handle(unsigned(f.idx()));
            ASSERT_EQ(sa.mesh.faceRegion(f), sb.mesh.faceRegion(g));
            auto va = ma.fv_range(f).begin();
            auto vb = mb.fv_range(g).begin();
            for (int k = 0; k < 3; ++k, ++va, ++vb) ASSERT_EQ(va->idx(), vb->idx());
        }
        ASSERT_EQ(sa.mesh.regions().size(), sb.mesh.regions().size());
        for (std::size_t r = 0; r < sa.mesh.regions().size(); ++r) {
            EXPECT_EQ(sa.mesh.regions()[r].removed, sb.mesh.regions()[r].removed);
            EXPECT_EQ(sa.mesh.regions()[r].attributes, sb.mesh.regions()[r].attributes);
        }
    }
    ASSERT_EQ(a.operations.size(), b.operations.size());
    for (std::size_t i = 0; i < a.operations.size(); ++i) {
        EXPECT_EQ(a.operations[i].intersect.has_value(), b.operations[i].intersect.has_value());
        EXPECT_EQ(a.operations[i].extrude.has_value(), b.operations[i].extrude.has_value());
    }
    EXPECT_EQ(a.curves.size(), b.curves.size());
}

void expectMatchesFresh(EditableDocument& doc) {
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    expectSameEvaluation(*doc.evaluation(), evaluateModel(doc.model(), doc.options()));
}

const Handle& findHandle(const std::vector<Handle>& handles, const std::string& name,
                         HandleKind kind, int index = 0) {
    for (const auto& h : handles)
        if (h.name == name && h.kind == kind && h.index == index) return h;
    throw std::runtime_error("no handle " + name);
}

}  // namespace

TEST(EditableDocument, EvaluationEqualsEvaluateModelForEveryExample) {
    for (const auto& name : kExamples) {
        SCOPED_TRACE(name);
        EditableDocument doc(example(name));
        EXPECT_FALSE(doc.isEvaluated());
        expectMatchesFresh(doc);
        EXPECT_EQ(doc.lastStats().surfacesMeshed, int(doc.model().surfaces.size()));
        EXPECT_TRUE(doc.isEvaluated());
        // Nothing changed: nothing recomputed.
        ASSERT_TRUE(doc.evaluate());
        EXPECT_EQ(doc.lastStats().surfacesMeshed, 0);
    }
}

TEST(EditableDocument, RawPointEditTearingALoopReportsTheGap) {
    EditableDocument doc(example("deck_plates"));
    ASSERT_TRUE(doc.evaluate());
    // setCurvePoint moves that one field only (handles move the curves meeting it too).
    doc.setCurvePoint("deck_middle", "points", 0, Vec3(37, 19.5, 12.5));
    EXPECT_FALSE(doc.isEvaluated());
    EXPECT_FALSE(doc.evaluate());
    EXPECT_NE(doc.error().find("do not meet"), std::string::npos) << doc.error();
}

TEST(EditableDocument, EditsRunOnlyTheInvalidStages) {
    EditableDocument doc2(example("deck_plates"));
    ASSERT_TRUE(doc2.evaluate());
    const auto versions = doc2.surfaceVersions();
    ASSERT_EQ(versions.size(), 7u);
    doc2.setCurveSegments("deck_south_edge", 30);
    doc2.setCurveSegments("deck_middle", 30);
    doc2.setCurveSegments("deck_north_edge", 30);
    expectMatchesFresh(doc2);
    EXPECT_EQ(doc2.lastStats().curvesBuilt, 3);
    EXPECT_EQ(doc2.lastStats().surfacesMeshed, 2);  // deck_south, deck_north
    EXPECT_EQ(doc2.lastStats().operationsRun, 2);   // operations 5 and 6
    // Only the decks (the last two surfaces) changed for a viewer.
    for (std::size_t i = 0; i < 7; ++i)
        EXPECT_EQ(doc2.surfaceVersions()[i] != versions[i], i >= 5) << i;
    // A surface edit: only that surface and the operations from its first one.
    doc2.setSurfaceParameter("column", "radius", 6.5);
    expectMatchesFresh(doc2);
    EXPECT_EQ(doc2.lastStats().curvesBuilt, 0);
    EXPECT_EQ(doc2.lastStats().surfacesMeshed, 1);
    EXPECT_EQ(doc2.lastStats().operationsRun, 7);  // column's operation is the first
    doc2.setSurfaceSegments("pontoon_top", 20, 10);
    expectMatchesFresh(doc2);
    EXPECT_EQ(doc2.lastStats().surfacesMeshed, 1);
    EXPECT_EQ(doc2.lastStats().operationsRun, 4);  // operations 3..6
}

TEST(EditableDocument, EveryHandleMovedAndBackRestoresTheModelExactly) {
    for (const auto& name : kExamples) {
        SCOPED_TRACE(name);
        const Model original = example(name);
        EditableDocument doc(original);
        ASSERT_TRUE(doc.evaluate());
        const auto handles = doc.handles();
        ASSERT_FALSE(handles.empty());
        for (const auto& h : handles) {
            SCOPED_TRACE(h.name + " " + handleKindName(h.kind) + " " + std::to_string(h.index));
            // Handles sit where the model says.
            h.apply(h.position + Vec3(0.37, -0.21, 0.13));
            EXPECT_FALSE(doc.model() == original) << "the handle did not move anything";
            doc.evaluate();  // may fail (e.g. a curve end torn off a Coons loop): that is fine
            h.apply(h.position);
            EXPECT_TRUE(doc.model() == original);
        }
        // Back at the original model, the cached re-evaluation equals a fresh one.
        expectMatchesFresh(doc);
    }
}

TEST(EditableDocument, DraggedCurveEndTakesTheCurvesMeetingItAlong) {
    EditableDocument doc(example("deck_plates"));
    ASSERT_TRUE(doc.evaluate());
    const auto handles = doc.handles();
    // deck_middle runs from [37,18.5,12] to [0,18.5,12]; its first point is also the end of
    // deck_east_south and deck_east_north.
    const Handle& h = findHandle(handles, "deck_middle", HandleKind::LineEnd, 0);
    ASSERT_EQ(h.position, Vec3(37, 18.5, 12));
    for (double dy : {0.5, 1.0, 1.5, -2.0}) {
        h.apply(h.position + Vec3(0.0, dy, 0.3));
        expectMatchesFresh(doc);  // the decks stay closed loops: evaluation succeeds
    }
    EXPECT_EQ(doc.model().findCurve("deck_east_south")->points[1], Vec3(37, 16.5, 12.3));
    EXPECT_EQ(doc.model().findCurve("deck_east_north")->points[1], Vec3(37, 16.5, 12.3));
    EXPECT_EQ(doc.lastStats().surfacesMeshed, 2);
    EXPECT_EQ(doc.lastStats().operationsRun, 2);
}

TEST(EditableDocument, ArcHandlesKeepTheArcCircular) {
    EditableDocument doc(example("deck_plates"));
    ASSERT_TRUE(doc.evaluate());
    const auto handles = doc.handles();
    const Handle& centre = findHandle(handles, "deck_north_edge", HandleKind::ArcCenter);
    centre.apply(centre.position + Vec3(1.0, 2.0, 0.0));
    const CurveSpec* arc = doc.model().findCurve("deck_north_edge");
    EXPECT_NEAR((arc->start - arc->center).norm(), (arc->end - arc->center).norm(), 1e-9);
    EXPECT_NE(arc->center, Vec3(18.5, 18.5, 12));
    expectMatchesFresh(doc);

    const auto again = doc.handles();
    const Handle& start = findHandle(again, "deck_north_edge", HandleKind::ArcStart);
    start.apply(start.position + Vec3(-0.5, 1.0, 0.0));
    arc = doc.model().findCurve("deck_north_edge");
    EXPECT_NEAR((arc->start - arc->center).norm(), (arc->end - arc->center).norm(), 1e-9);
    // deck_west_north ended at the arc's start and went along.
    EXPECT_EQ(doc.model().findCurve("deck_west_north")->points[1], arc->start);
    expectMatchesFresh(doc);
}

TEST(EditableDocument, PrimitiveHandles) {
    EditableDocument doc(example("deck_plates"));
    ASSERT_TRUE(doc.evaluate());
    const auto handles = doc.handles();
    const Handle& radius = findHandle(handles, "column", HandleKind::RadiusPoint);
    EXPECT_EQ(radius.position, Vec3(37, 30, -20));
    radius.apply(Vec3(38, 30, 5));
    EXPECT_DOUBLE_EQ(doc.model().findSurface("column")->radius, 8.0);
    const Handle& axis = findHandle(handles, "column", HandleKind::AxisEnd);
    EXPECT_EQ(axis.position, Vec3(30, 30, 12));
    axis.apply(Vec3(30, 30, 20));
    EXPECT_DOUBLE_EQ(doc.model().findSurface("column")->height, 40.0);
    EXPECT_DOUBLE_EQ(doc.model().findSurface("column")->radius, 7.0);  // from the original spec
    expectMatchesFresh(doc);
}

TEST(EditableDocument, FailedEvaluationKeepsTheLastGoodResultAndTheEdit) {
    EditableDocument doc(example("deck_plates"));
    ASSERT_TRUE(doc.evaluate());
    const std::size_t faces = doc.evaluation()->findSurface("deck_north")->mesh.mesh().n_faces();
    const Evaluation* before = doc.evaluation();
    // The arc's end off its circle.
    doc.setCurvePoint("deck_north_edge", "end", 0, Vec3(38, 38, 12));
    EXPECT_FALSE(doc.evaluate());
    EXPECT_NE(doc.error().find("model: curves.deck_north_edge: end point is at distance"),
              std::string::npos)
        << doc.error();
    EXPECT_EQ(doc.model().findCurve("deck_north_edge")->end, Vec3(38, 38, 12));
    ASSERT_EQ(doc.evaluation(), before);
    EXPECT_EQ(doc.evaluation()->findSurface("deck_north")->mesh.mesh().n_faces(), faces);
    EXPECT_EQ(doc.evaluation()->surfaces.size(), 7u);
    // Same message again without recomputing.
    EXPECT_FALSE(doc.evaluate());
    // The same message a fresh evaluation gives.
    try {
        evaluateModel(doc.model(), doc.options());
        FAIL() << "evaluateModel accepted the broken arc";
    } catch (const ModelError& e) {
        EXPECT_EQ(doc.error(), e.what());
    }
    doc.setCurvePoint("deck_north_edge", "end", 0, Vec3(37, 37, 12));
    expectMatchesFresh(doc);
    EXPECT_TRUE(doc.error().empty());
}

TEST(EditableDocument, AFailingOperationKeepsTheLastGoodResultAndRemovingItRecovers) {
    EditableDocument doc(parseModel(kLids, "lids.json"));
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    const Evaluation* good = doc.evaluation();
    doc.addOperation(IntersectSpec{{"lid_a", "lid_b"}, {}, {}});
    EXPECT_FALSE(doc.evaluate());
    EXPECT_NE(doc.error().find("model: operations[2]: surfaces \"lid_a\" and \"lid_b\" coincide"), std::string::npos)
        << doc.error();
    // The last good result kept: the two operations before, not the failing one.
    EXPECT_EQ(doc.evaluation(), good);
    EXPECT_EQ(doc.displayEvaluation(), good);
    EXPECT_EQ(doc.evaluation()->operations.size(), 2u);
    EXPECT_EQ(doc.lastStats().surfacesMeshed, 0);
    EXPECT_EQ(doc.lastStats().operationsRun, 0);
    // Untouched meshes are moved into a new evaluation, not copied: a failure must give them
    // back, so the last good result is exactly the model's without the failing operation.
    Model without = doc.model();
    without.operations.pop_back();
    expectSameEvaluation(*doc.evaluation(), evaluateModel(without));
    doc.removeOperation(2);
    expectMatchesFresh(doc);
    EXPECT_EQ(doc.lastStats().surfacesMeshed, 0);
    EXPECT_EQ(doc.lastStats().operationsRun, 0);
}

TEST(EditableDocument, FirstEvaluationFailingGivesAPartialResult) {
    Model m = parseModel(kLids, "lids.json");
    m.operations.push_back(IntersectSpec{{"lid_a", "lid_b"}, {}, {}});
    m.operations.push_back(RemoveRegionSpec{"deck", Vec3(0, 0, 0)});
    EditableDocument doc(m);
    EXPECT_EQ(doc.displayEvaluation(), nullptr);
    EXPECT_FALSE(doc.evaluate());
    EXPECT_NE(doc.error().find("operations[2]"), std::string::npos) << doc.error();
    EXPECT_EQ(doc.evaluation(), nullptr);
    // What was computed before the failing operation: every surface meshed, the two
    // operations before it run (the post trimmed out of the deck), none after it.
    const Evaluation* partial = doc.displayEvaluation();
    ASSERT_NE(partial, nullptr);
    EXPECT_EQ(partial->surfaces.size(), 4u);
    ASSERT_EQ(partial->operations.size(), 2u);
    EXPECT_TRUE(partial->operations[0].intersect.has_value());
    EXPECT_GT(partial->findSurface("deck")->mesh.regions().size(), 1u);
    // A good evaluation replaces it.
    doc.removeOperation(2);
    expectMatchesFresh(doc);
    EXPECT_EQ(doc.displayEvaluation(), doc.evaluation());
    EXPECT_EQ(doc.evaluation()->operations.size(), 3u);
}

// Re-running an intersection of a surface extruded by an earlier, cached operation: refused
// as a fresh evaluation refuses it (the cached mesh keeps its "extruded by" mark).
TEST(EditableDocument, CachedExtrusionStillRefusesALaterIntersection) {
    const Model model =
        readModelFile((fs::path(SHELLFORGE_SOURCE_DIR) / "tests/cli/bad/extrude_then_intersect.json").string());
    EditableDocument doc(model);
    EXPECT_FALSE(doc.evaluate());
    const std::string refusal = doc.error();
    EXPECT_NE(refusal.find("was extruded by operations[0]"), std::string::npos) << refusal;
    doc.setSurfaceParameter("tube", "radius", 0.35);  // re-runs the intersection only
    EXPECT_FALSE(doc.evaluate());
    EXPECT_EQ(doc.error(), refusal);
    EXPECT_EQ(doc.lastStats().operationsRun, 0);
}

// Operations built in code (the GUI's tools) are checked by the model reader.
TEST(EditableDocument, AddedOperationsGetTheReadersMessages) {
    EditableDocument doc(example("deck_plates"));
    doc.setFileName("deck_plates.json");
    const Model original = doc.model();
    auto refusal = [&](const OperationSpec& op) {
        try {
            doc.addOperation(op, 2);
        } catch (const ModelError& e) {
            return std::string(e.what());
        }
        return std::string("(accepted)");
    };
    EXPECT_EQ(refusal(IntersectSpec{{"column", "deck_north"}, 0.0, {}}),
              "deck_plates.json: operations[2].spacing: must be > 0, got 0");
    EXPECT_EQ(refusal(IntersectSpec{{"column", "nothere"}, {}, {}}),
              "deck_plates.json: operations[2].surfaces[1]: surface \"nothere\" is not defined");
    EXPECT_EQ(refusal(SetAttributesSpec{"column", Vec3::Zero(), {"S355", 0.0}}),
              "deck_plates.json: operations[2].attributes.thickness: must be > 0, got 0");
    ExtrudeSpec extrude;
    extrude.surface = "deck_south";
    extrude.base = {Vec3(5, 5, 12), Vec3(6, 5, 12), Vec3(6, 6, 12)};
    EXPECT_EQ(refusal(extrude),
              "deck_plates.json: operations[2].profile: expected either \"stroke\" (screen points, with \"camera\") or "
              "\"points\" (the profile in 3D)");
    EXPECT_TRUE(doc.model() == original);
    extrude.profilePoints = {Vec3(5, 5, 12), Vec3(6, 6, 12)};
    EXPECT_EQ(refusal(extrude), "(accepted)");
    EXPECT_TRUE(doc.model().operations[2] == OperationSpec(extrude));
}

TEST(EditableDocument, ReplaceModelKeepsUnchangedStages) {
    const Model original = example("deck_plates");
    EditableDocument doc(original);
    ASSERT_TRUE(doc.evaluate());
    doc.setSurfaceParameter("column", "height", 30);
    ASSERT_TRUE(doc.evaluate());
    const Model edited = doc.model();
    doc.replaceModel(original);  // undo
    expectMatchesFresh(doc);
    EXPECT_EQ(doc.lastStats().surfacesMeshed, 1);
    doc.replaceModel(edited);  // redo
    expectMatchesFresh(doc);
    EXPECT_EQ(doc.lastStats().surfacesMeshed, 1);
    EXPECT_TRUE(doc.model() == edited);
}

TEST(EditableDocument, BadEditsThrowAndChangeNothing) {
    const Model original = example("deck_plates");
    EditableDocument doc(original);
    const auto revision = doc.revision();
    EXPECT_THROW(doc.setSurfaceParameter("column", "radius", -1), ModelError);
    EXPECT_THROW(doc.setSurfaceParameter("column", "radius", std::nan("")), ModelError);
    EXPECT_THROW(doc.setSurfaceParameter("column", "major_radius", 3), ModelError);
    EXPECT_THROW(doc.setSurfaceParameter("nothere", "radius", 3), ModelError);
    EXPECT_THROW(doc.setCurvePoint("deck_middle", "points", 2, Vec3(0, 0, 0)), ModelError);
    EXPECT_THROW(doc.setCurvePoint("deck_middle", "control", 0, Vec3(0, 0, 0)), ModelError);
    EXPECT_THROW(doc.setCurveSegments("deck_middle", 0), ModelError);
    EXPECT_THROW(doc.setSurfaceSegments("deck_south", 3, 3), ModelError);
    EXPECT_THROW(doc.removeOperation(7), ModelError);
    EXPECT_THROW(doc.setSurfaceParameter("pontoon_top", "radius", 3), ModelError);
    EXPECT_THROW(doc.setSurfaceVector("column", "u", Vec3(1, 0, 0)), ModelError);
    EXPECT_THROW(doc.addOperation(IntersectSpec{{"column", "nothere"}, {}, {}}), ModelError);
    // The messages are the model reader's, with the document's file name.
    auto message = [&](const std::function<void()>& edit) {
        try {
            edit();
        } catch (const ModelError& e) {
            return std::string(e.what());
        }
        return std::string("(accepted)");
    };
    EXPECT_EQ(message([&] { doc.setSurfaceParameter("column", "radius", 0); }),
              "model: surfaces.column.radius: must be > 0, got 0");
    EXPECT_EQ(message([&] { doc.setSurfaceParameter("column", "radius", std::nan("")); }),
              "model: surfaces.column.radius: expected a finite number, got nan");
    EXPECT_EQ(message([&] { doc.setCurveSegments("deck_middle", 0); }),
              "model: curves.deck_middle.segments: must be >= 1, got 0");
    EXPECT_EQ(message([&] { doc.setSurfaceSegments("column", 0, 4); }),
              "model: surfaces.column.segments[0]: must be >= 1, got 0");
    EXPECT_EQ(message([&] { doc.setCurvePoint("deck_middle", "points", 0, Vec3(0, INFINITY, 0)); }),
              "model: curves.deck_middle.points[0][1]: expected a finite number, got inf");
    EXPECT_EQ(message([&] { doc.setCurvePoint("deck_middle", "control", 0, Vec3(0, 0, 0)); }),
              "model: curves.deck_middle.control: a line curve has no point field \"control\"");
    EXPECT_TRUE(doc.model() == original);
    EXPECT_EQ(doc.revision(), revision);
}

TEST(EditableDocument, NearestCurve) {
    EditableDocument doc(example("deck_plates"));
    EXPECT_FALSE(doc.nearestCurve(Vec3(10, 0, 12), 1.0));  // nothing evaluated yet
    ASSERT_TRUE(doc.evaluate());
    EXPECT_EQ(doc.nearestCurve(Vec3(10, 0.2, 12), 1.0), "deck_south_edge");
    EXPECT_EQ(doc.nearestCurve(Vec3(18.5, 18.5 + 26.16, 12.1), 1.0), "deck_north_edge");
    EXPECT_FALSE(doc.nearestCurve(Vec3(10, 5, 12), 1.0));
}

TEST(EditableDocument, SaveAndOpenRoundTrip) {
    const fs::path dir = fs::temp_directory_path() / "shellforge_editable_document";
    fs::create_directories(dir);
    const std::string path = (dir / "edited.json").string();
    EditableDocument doc(example("deck_plates"));
    doc.setCurvePoint("deck_north_edge", "center", 0, Vec3(18.5, 18.25, 12));
    doc.setSurfaceSegments("column", 48, 24);
    doc.save(path);
    EditableDocument reopened;
    reopened.open(path);
    EXPECT_TRUE(reopened.model() == doc.model());
    EXPECT_EQ(reopened.options().fileName, "edited.json");
    // A failed open leaves the document as it was.
    std::ofstream(dir / "broken.json") << "{\"shellforge\": 1, \"curves\": ";
    EXPECT_THROW(reopened.open((dir / "broken.json").string()), ModelError);
    EXPECT_TRUE(reopened.model() == doc.model());
    fs::remove_all(dir);
}

// Removing an operation (or going back to a model without it, as undo does) must not reuse
// the last good evaluation's mesh of its surface, which still carries the operation's result.
TEST(EditableDocument, RemovedOperationsLeaveNoTraceInTheirSurfaces) {
    Model model = example("coons_domes");
    ASSERT_FALSE(model.operations.empty());
    const Model without = [&] {
        Model m = model;
        m.operations.clear();
        return m;
    }();
    {
        EditableDocument doc(model);
        expectMatchesFresh(doc);
        for (std::size_t i = model.operations.size(); i-- > 0;) doc.removeOperation(i);
        expectMatchesFresh(doc);
    }
    {
        EditableDocument doc(model);
        expectMatchesFresh(doc);
        doc.replaceModel(without);
        expectMatchesFresh(doc);
        doc.replaceModel(model);
        expectMatchesFresh(doc);
    }
    {
        // The extrude example: a boss and a cavity dug into one deck.
        EditableDocument doc(example("deck_boss"));
        expectMatchesFresh(doc);
        doc.replaceModel([&] {
            Model m = doc.model();
            m.operations.pop_back();
            return m;
        }());
        expectMatchesFresh(doc);
    }
}

TEST(EditableDocument, MaterialEditsAreCheckedAsTheFileIs) {
    EditableDocument doc(example("pressurised_cylinder"));
    doc.setFileName("vessel.json");
    const Model before = doc.model();
    MaterialSpec bad{"S355", 2.1e11, 0.7, 7850.0, std::nullopt};
    try {
        doc.setMaterial(bad);
        FAIL() << "nu = 0.7 accepted";
    } catch (const ModelError& e) {
        EXPECT_STREQ(e.what(), "vessel.json: materials.S355.nu: must be in (-1, 0.5), got 0.7");
    }
    EXPECT_EQ(doc.model(), before);
    // Used by the set_attributes operation: refused, with the operation named.
    EXPECT_THROW(doc.removeMaterial("S355"), ModelError);
    EXPECT_EQ(doc.model(), before);

    doc.setMaterial({"AL6082", 7e10, 0.33, 2700.0, 2.6e8});
    ASSERT_EQ(doc.model().materials.size(), 2u);
    EXPECT_EQ(doc.model().materials[1].poissonRatio, 0.33);
    doc.setMaterial({"AL6082", 7e10, 0.34, std::nullopt, std::nullopt});  // replaced in place
    ASSERT_EQ(doc.model().materials.size(), 2u);
    EXPECT_FALSE(doc.model().materials[1].density);
    // What the document holds reads back from its file to the same model.
    EXPECT_EQ(parseModel(writeModelJson(doc.model()), "x.json"), doc.model());
    doc.removeMaterial("AL6082");
    EXPECT_EQ(doc.model(), before);
}

TEST(EditableDocument, AnalysisEditsWriteEntriesTheReaderReadsBack) {
    EditableDocument doc(example("pressurised_cylinder"));
    doc.setFileName("vessel.json");
    const std::uint64_t revision = doc.revision();
    SupportSpec pinned;
    pinned.kind = SupportKind::Pinned;
    pinned.dofs = {true, true, true, false, false, false};
    pinned.surface = "shell";
    pinned.near = Vec3(1, 0, 4);
    doc.addSupport(pinned);
    EXPECT_GT(doc.revision(), revision);
    ASSERT_EQ(doc.model().analysis->supports.size(), 2u);
    EXPECT_EQ(doc.model().analysis->supports[1], pinned);

    LoadSpec gravity;
    gravity.kind = LoadKind::Gravity;
    doc.addLoad("LOAD1", gravity);  // the existing case
    ASSERT_EQ(doc.model().analysis->cases.size(), 1u);
    EXPECT_FALSE(doc.model().analysis->namedCases);
    EXPECT_EQ(doc.model().analysis->cases[0].loads.size(), 2u);
    doc.addLoad("STORM", gravity);  // a second case: the file needs named cases now
    ASSERT_EQ(doc.model().analysis->cases.size(), 2u);
    EXPECT_TRUE(doc.model().analysis->namedCases);
    EXPECT_EQ(parseModel(writeModelJson(doc.model()), "x.json"), doc.model());

    // A surface the model does not have: the reader's message, nothing changed.
    const Model before = doc.model();
    LoadSpec pressure;
    pressure.surface = "hull";
    pressure.value = 1.0;
    try {
        doc.addLoad("STORM", pressure);
        FAIL() << "unknown surface accepted";
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find("vessel.json: analysis.cases.STORM[1].surface"), std::string::npos) << e.what();
    }
    EXPECT_EQ(doc.model(), before);
    EXPECT_THROW(doc.addLoad("", gravity), ModelError);
    EXPECT_THROW(doc.removeSupport(7), ModelError);

    // In place: the index and the case stay; a symmetry plane off the axes is the reader's
    // error, nothing changed.
    SupportSpec symmetry;
    symmetry.kind = SupportKind::Symmetry;
    symmetry.onPlane = true;
    symmetry.planeNormal = Vec3(0, 2, 0);
    doc.replaceSupport(1, symmetry);
    ASSERT_EQ(doc.model().analysis->supports.size(), 2u);
    EXPECT_EQ(doc.model().analysis->supports[1].kind, SupportKind::Symmetry);
    EXPECT_EQ(doc.model().analysis->supports[1].dofs, (std::array<bool, 6>{false, true, false, true, false, true}));
    const Model withSymmetry = doc.model();
    symmetry.planeNormal = Vec3(0, 1, 1);
    try {
        doc.replaceSupport(1, symmetry);
        FAIL() << "an oblique symmetry plane accepted";
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find("analysis.supports[1].plane.normal: a symmetry plane's normal must be along x, y or z"),
                  std::string::npos) << e.what();
    }
    EXPECT_EQ(doc.model(), withSymmetry);
    EXPECT_THROW(doc.replaceSupport(2, pinned), ModelError);
    doc.replaceSupport(1, pinned);
    gravity.acceleration = Vec3(0, 0, -1);
    doc.replaceLoad(1, 0, gravity);
    EXPECT_EQ(doc.model().analysis->cases[1].name, "STORM");
    EXPECT_EQ(doc.model().analysis->cases[1].loads.at(0).acceleration, Vec3(0, 0, -1));
    EXPECT_THROW(doc.replaceLoad(1, 1, gravity), ModelError);

    doc.removeLoad(1, 0);  // STORM's only load: the case goes with it
    ASSERT_EQ(doc.model().analysis->cases.size(), 1u);
    EXPECT_FALSE(doc.model().analysis->namedCases);
    doc.removeSupport(1);
    doc.removeLoad(0, 1);
    EXPECT_EQ(doc.model(), example("pressurised_cylinder"));
    doc.removeSupport(0);
    doc.removeLoad(0, 0);
    EXPECT_FALSE(doc.model().analysis);  // nothing left: no section
}

// --- the mesher of a surface (structured or frontal), as the Properties panel switches it ----

namespace {

// A structured plate and tube, a frontal deck with two point attractors, a frontal plate with a
// hole (trimmed) and a faceted surface (never evaluated here: its file does not exist).
const char* kMeshers = R"({"shellforge": 1,
  "curves": {"hole": {"type": "polyline", "points": [[0.8, 4.4, 0], [1.2, 4.4, 0], [1.2, 4.6, 0], [0.8, 4.6, 0], [0.8, 4.4, 0]]}},
  "surfaces": {
    "plate": {"type": "plane", "origin": [0, 0, 0], "u": [2, 0, 0], "v": [0, 1, 0], "segments": [8, 4]},
    "tube": {"type": "cylinder", "center": [5, 0, 0], "axis": [0, 0, 1], "radius": 0.1, "height": 10, "segments": [12, 20]},
    "deck": {"type": "plane", "origin": [0, 2, 0], "u": [2, 0, 0], "v": [0, 1, 0],
             "mesh": {"type": "frontal", "passes": 1,
                      "size": {"default": 0.25, "attractors": [{"point": [0.5, 2.5, 0], "size": 0.1, "radius": 0.2},
                                                               {"point": [1.5, 2.5, 0], "size": 0.1}]}}},
    "holed": {"type": "plane", "origin": [0, 4, 0], "u": [2, 0, 0], "v": [0, 1, 0],
              "mesh": {"type": "frontal", "size": 0.2, "passes": 0}, "trim": {"holes": [["hole"]]}}}})";

const char* kFaceted = R"({"shellforge": 1, "surfaces": {"scan": {"type": "mesh", "file": "scan.stl"}}})";

std::string editMessage(const std::function<void()>& edit) {
    try {
        edit();
    } catch (const ModelError& e) {
        return e.what();
    }
    return "(accepted)";
}

}  // namespace

TEST(EditableDocument, SwitchingToFrontalTakesTheMeanEdgeLengthAndBackTakesSegmentsFromTheSize) {
    EditableDocument doc(parseModel(kMeshers, "meshers.json"));
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    const Model before = doc.model();
    // 9 x 5 nodes: 76 edges of 0.25 and 32 diagonals of 0.25 sqrt(2).
    const double mean = (76 * 0.25 + 32 * 0.25 * std::sqrt(2.0)) / 108.0;
    EXPECT_NEAR(meanEdgeLength(doc.evaluation()->findSurface("plate")->mesh), mean, 1e-12);

    doc.setSurfaceMesher("plate", MesherKind::Frontal);
    const SurfaceSpec* plate = doc.model().findSurface("plate");
    EXPECT_EQ(plate->mesh.type, MesherKind::Frontal);
    EXPECT_NEAR(plate->mesh.size.defaultSize, mean, 1e-12);
    EXPECT_TRUE(plate->mesh.size.isUniform());
    EXPECT_EQ(plate->segments, (std::array<int, 2>{0, 0}));
    // What a file holds: written and read back, the same model.
    EXPECT_TRUE(parseModel(writeModelJson(doc.model()), "again.json") == doc.model());
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    const EvaluatedSurface* meshed = doc.evaluation()->findSurface("plate");
    ASSERT_TRUE(meshed->frontal.has_value());
    EXPECT_TRUE(meshed->sizeField);
    EXPECT_EQ(meshed->frontal->elements, faceCounts(meshed->mesh).kept);
    // Another switch to the same mesher changes nothing.
    const auto revision = doc.revision();
    doc.setSurfaceMesher("plate", MesherKind::Frontal);
    EXPECT_EQ(doc.revision(), revision);

    // Back: the lengths of the middle iso-lines over the size, 2 / 0.2807 and 1 / 0.2807.
    doc.setSurfaceMesher("plate", MesherKind::Structured);
    plate = doc.model().findSurface("plate");
    EXPECT_EQ(plate->segments, (std::array<int, 2>{7, 4}));
    EXPECT_TRUE(plate->mesh == SurfaceMeshSpec{});
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    EXPECT_EQ(faceCounts(doc.evaluation()->findSurface("plate")->mesh).kept, 2u * 7u * 4u);

    // A closed direction keeps at least 3 segments: the tube's circumference is 0.63 < 1.
    doc.setSurfaceMesher("tube", MesherKind::Frontal);
    SizeFieldSpec coarse;
    coarse.defaultSize = 1.0;
    doc.setFrontalSize("tube", coarse);
    doc.setSurfaceMesher("tube", MesherKind::Structured);
    EXPECT_EQ(doc.model().findSurface("tube")->segments, (std::array<int, 2>{3, 10}));

    // Undo is the model before: the document put back evaluates as a fresh one.
    doc.replaceModel(before);
    EXPECT_TRUE(doc.model() == before);
    expectMatchesFresh(doc);
}

TEST(EditableDocument, FrontalSizeAndPassesEditsRemeshAndUndo) {
    EditableDocument doc(parseModel(kMeshers, "meshers.json"));
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    const Model before = doc.model();
    const std::size_t faces = faceCounts(doc.evaluation()->findSurface("deck")->mesh).kept;
    SizeFieldSpec finer = before.findSurface("deck")->mesh.size;
    finer.defaultSize = 0.1;
    doc.setFrontalSize("deck", finer);
    EXPECT_EQ(doc.model().findSurface("deck")->mesh.size.defaultSize, 0.1);
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    EXPECT_GT(faceCounts(doc.evaluation()->findSurface("deck")->mesh).kept, faces);
    EXPECT_EQ(doc.lastStats().surfacesMeshed, 1);  // the deck alone
    doc.setFrontalPasses("deck", 0);
    EXPECT_EQ(doc.model().findSurface("deck")->mesh.passes, 0);
    expectMatchesFresh(doc);
    doc.replaceModel(before);
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    EXPECT_EQ(faceCounts(doc.evaluation()->findSurface("deck")->mesh).kept, faces);
}

TEST(EditableDocument, MesherEditsAFileCouldNotHoldAreRefusedWithTheReadersMessages) {
    EditableDocument doc(parseModel(kMeshers, "meshers.json"));
    const Model original = doc.model();
    const auto revision = doc.revision();
    // Nothing meshed yet: no edge length to take.
    EXPECT_EQ(editMessage([&] { doc.setSurfaceMesher("plate", MesherKind::Frontal); }),
              "model: surfaces.plate.mesh: has no mesh yet to take an element size from: evaluate the model first");
    EXPECT_EQ(editMessage([&] { doc.setSurfaceMesher("holed", MesherKind::Structured); }),
              "model: surfaces.holed.trim: a trimmed surface is meshed by the frontal mesher: add \"mesh\": "
              "{\"type\": \"frontal\", \"size\": ...}");
    SizeFieldSpec uniform;
    uniform.defaultSize = 0.1;
    EXPECT_EQ(editMessage([&] { doc.setFrontalSize("plate", uniform); }),
              "model: surfaces.plate.mesh.size: a structured mesh takes segments, not a size: make mesh.type frontal first");
    EXPECT_EQ(editMessage([&] { doc.setFrontalPasses("plate", 1); }),
              "model: surfaces.plate.mesh.passes: a structured mesh has no adaptive passes: make mesh.type frontal first");
    SizeFieldSpec size = original.findSurface("deck")->mesh.size;
    size.defaultSize = 0.0;
    EXPECT_EQ(editMessage([&] { doc.setFrontalSize("deck", size); }),
              "model: surfaces.deck.mesh.size.default: must be > 0, got 0");
    size.defaultSize = 0.25;
    size.growth = 1.0;
    EXPECT_EQ(editMessage([&] { doc.setFrontalSize("deck", size); }),
              "model: surfaces.deck.mesh.size.growth: must be > 1, got 1");
    EXPECT_EQ(editMessage([&] { doc.setFrontalPasses("deck", 11); }),
              "model: surfaces.deck.mesh.passes: at most 10 adaptive passes, got 11");
    EXPECT_EQ(editMessage([&] { doc.setSurfaceMesher("nothere", MesherKind::Frontal); }),
              "model: surfaces.nothere: no such surface");
    EXPECT_TRUE(doc.model() == original);
    EXPECT_EQ(doc.revision(), revision);

    // A faceted surface has the faces of its file, whichever mesher is asked for.
    EditableDocument faceted(parseModel(kFaceted, "scan.json"));
    const std::string refusal =
        "model: surfaces.scan.mesh: a faceted surface (type mesh) has the faces of its file: it is not meshed again";
    EXPECT_EQ(editMessage([&] { faceted.setSurfaceMesher("scan", MesherKind::Frontal); }), refusal);
    EXPECT_EQ(editMessage([&] { faceted.setSurfaceMesher("scan", MesherKind::Structured); }), refusal);
    EXPECT_EQ(editMessage([&] { faceted.setFrontalPasses("scan", 1); }), refusal);
}

TEST(EditableDocument, RemeshSizeEditsReRunTheOperationAndAreCheckedByTheReader) {
    EditableDocument doc(parseModel(R"({"shellforge": 1,
      "surfaces": {"plate": {"type": "plane", "origin": [0, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0], "segments": [10, 10]}},
      "operations": [{"op": "set_attributes", "surface": "plate", "near": [0.5, 0.5, 0], "attributes": {"thickness": 0.01}},
                     {"op": "remesh", "surface": "plate", "near": [0.5, 0.5, 0], "passes": 0, "size": 0.1}]})",
                                    "remesh.json"));
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    const Model before = doc.model();
    const std::size_t added = doc.evaluation()->operations[1].remesh->facesAdded;
    SizeFieldSpec size = std::get<RemeshSpec>(before.operations[1]).size;
    size.points.push_back(PointAttractor{Vec3(0.5, 0.5, 0), 0.02, 0.1});
    doc.setRemeshSize(1, size, 1);
    const auto& op = std::get<RemeshSpec>(doc.model().operations[1]);
    EXPECT_TRUE(op.size == size);
    EXPECT_EQ(op.passes, 1);
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    EXPECT_GT(doc.evaluation()->operations[1].remesh->facesAdded, added);
    expectMatchesFresh(doc);
    // The same values again change nothing.
    const auto revision = doc.revision();
    doc.setRemeshSize(1, size, 1);
    EXPECT_EQ(doc.revision(), revision);

    const Model edited = doc.model();
    size.points[0].radius = -1.0;
    EXPECT_EQ(editMessage([&] { doc.setRemeshSize(1, size, 1); }),
              "model: operations[1].size.attractors[0].radius: must be >= 0, got -1");
    size.points[0].radius = 0.1;
    EXPECT_EQ(editMessage([&] { doc.setRemeshSize(1, size, 11); }),
              "model: operations[1].passes: at most 10 adaptive passes, got 11");
    EXPECT_EQ(editMessage([&] { doc.setRemeshSize(0, size, 1); }),
              "model: operations[0]: is not a remesh operation: it has no size field");
    EXPECT_EQ(editMessage([&] { doc.setRemeshSize(2, size, 1); }), "model: operations[2]: no such operation");
    EXPECT_TRUE(doc.model() == edited);
    doc.replaceModel(before);
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    EXPECT_EQ(doc.evaluation()->operations[1].remesh->facesAdded, added);
}

TEST(EditableDocument, PointAttractorsAreHandlesOfTheirFrontalSurface) {
    EditableDocument doc(parseModel(kMeshers, "meshers.json"));
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    const Model original = doc.model();
    const auto handles = doc.handles();
    int attractors = 0;
    for (const auto& h : handles) attractors += h.kind == HandleKind::AttractorPoint;
    EXPECT_EQ(attractors, 2);  // the deck's two; the structured surfaces have none
    const Handle& second = findHandle(handles, "deck", HandleKind::AttractorPoint, 1);
    EXPECT_EQ(second.entity, HandleEntity::Surface);
    EXPECT_EQ(second.position, Vec3(1.5, 2.5, 0));
    EXPECT_STREQ(handleKindName(second.kind), "attractor");

    const std::size_t faces = faceCounts(doc.evaluation()->findSurface("deck")->mesh).kept;
    second.apply(Vec3(1.5, 2.8, 0.0));
    const auto& points = doc.model().findSurface("deck")->mesh.size.points;
    EXPECT_EQ(points[1].point, Vec3(1.5, 2.8, 0.0));
    EXPECT_EQ(points[0].point, Vec3(0.5, 2.5, 0.0));  // the other stays
    EXPECT_EQ(points[1].size, 0.1);
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    EXPECT_EQ(doc.lastStats().surfacesMeshed, 1);  // re-meshed live, the deck alone
    EXPECT_TRUE(doc.evaluation()->findSurface("deck")->frontal.has_value());
    // Back where it was: the model exactly, and the mesh of a fresh evaluation.
    second.apply(second.position);
    EXPECT_TRUE(doc.model() == original);
    expectMatchesFresh(doc);
    EXPECT_EQ(faceCounts(doc.evaluation()->findSurface("deck")->mesh).kept, faces);
}
