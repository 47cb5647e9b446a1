// Dragging an operand of a Boolean of two faceted surfaces through the EditableDocument (issue
// 14 item 6): the files are read and repaired once (model/evaluation_cache.h), the Boolean
// re-runs through a LiveBoolean, and every step gives what a fresh evaluateModel() of the same
// model gives.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "facet_files.h"
#include "facet_shapes.h"
#include "geometry/format.h"
#include "mesh/facet_shell.h"
#include "model/document.h"
#include "model/editable_document.h"
#include "model/evaluation_cache.h"
#include "model/model.h"

using namespace shellforge;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("shellforge_boolean_drag_" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

// Two overlapping icospheres in OFF files and a model with their Boolean `c`; b placed by a
// transform (turned and moved) so that the placement is not the identity from the start.
fs::path writeModel(const fs::path& dir, const std::string& operation) {
    shellforge::testing::writeOff((dir / "a.off").string(),
                                  shellforge::testing::icosphere(Vec3(0, 0, 0), 1.0, 3));
    shellforge::testing::writeOff((dir / "b.off").string(),
                                  shellforge::testing::icosphere(Vec3(0, 0, 0), 0.7, 3));
    const fs::path file = dir / "m.json";
    std::ofstream(file) << R"({"shellforge": 1, "surfaces": {
        "a": {"type": "mesh", "file": "a.off"},
        "b": {"type": "mesh", "file": "b.off", "transform": {"translate": [0.83, 0.11, 0.07],
              "rotate": {"axis": [1, 2, 3], "angle_deg": 17}}}},
      "operations": [{"op": "boolean", "operation": ")"
                        << operation << R"(", "surfaces": ["a", "b"], "result": "c"}]})";
    return file;
}

Handle placementHandle(const EditableDocument& doc, const std::string& surface) {
    for (const Handle& h : doc.handles())
        if (h.name == surface && h.kind == HandleKind::Placement) return h;
    ADD_FAILURE() << "no placement handle for " << surface;
    return {};
}

// The Boolean `c` of `ev` as the report states it, compared with a fresh evaluation's.
void expectSameBoolean(const Evaluation& ev, const Evaluation& fresh, const std::string& where) {
    ASSERT_EQ(ev.operations.size(), 1u) << where;
    ASSERT_TRUE(ev.operations[0].boolean && fresh.operations[0].boolean) << where;
    const BooleanResult& r = *ev.operations[0].boolean;
    const BooleanResult& f = *fresh.operations[0].boolean;
    EXPECT_EQ(r.triangles, f.triangles) << where;
    EXPECT_EQ(r.curves, f.curves) << where;
    EXPECT_EQ(r.regionsA, f.regionsA) << where;
    EXPECT_EQ(r.regionsB, f.regionsB) << where;
    EXPECT_EQ(r.keptRegionsA, f.keptRegionsA) << where;
    EXPECT_EQ(r.keptRegionsB, f.keptRegionsB) << where;
    EXPECT_EQ(r.components, f.components) << where;
    EXPECT_TRUE(r.closed) << where;
    EXPECT_EQ(r.closed, f.closed) << where;
    EXPECT_NEAR(r.volume, f.volume, 1e-12 * std::abs(f.volume)) << where;
    EXPECT_NEAR(r.area, f.area, 1e-12 * f.area) << where;
    EXPECT_EQ(r.warnings.size(), f.warnings.size()) << where;
    const EvaluatedSurface* c = ev.findSurface("c");
    const EvaluatedSurface* fc = fresh.findSurface("c");
    ASSERT_TRUE(c && fc) << where;
    EXPECT_EQ(faceCounts(c->mesh).kept, faceCounts(fc->mesh).kept) << where;
    EXPECT_EQ(c->mesh.mesh().n_vertices(), fc->mesh.mesh().n_vertices()) << where;
    EXPECT_EQ(c->mesh.regions().size(), fc->mesh.regions().size()) << where;
    // The operands are their placed files, as a fresh evaluation places them.
    for (const char* name : {"a", "b"}) {
        const EvaluatedSurface* s = ev.findSurface(name);
        const EvaluatedSurface* fs = fresh.findSurface(name);
        ASSERT_TRUE(s && fs && s->import && fs->import) << where;
        EXPECT_EQ(keptFacets(s->mesh).points, keptFacets(fs->mesh).points) << where << " " << name;
        EXPECT_EQ(s->import->volume, fs->import->volume) << where << " " << name;
    }
}

Evaluation freshEvaluation(const EditableDocument& doc) {
    EvaluateOptions options;
    options.fileName = doc.options().fileName;
    options.modelFolder = doc.modelFolder();
    return evaluateModel(doc.model(), options);
}

struct DragCase {
    std::string operation;
    std::string moved;  // the operand dragged
    bool live;          // expected to run through a LiveBoolean
};

class BooleanDrag : public ::testing::TestWithParam<DragCase> {};

}  // namespace

TEST_P(BooleanDrag, EveryStepEqualsAFreshEvaluationAndReadsTheFilesOnce) {
    const DragCase& param = GetParam();
    const fs::path dir = scratch(param.operation + "_" + param.moved);
    EditableDocument doc;
    doc.open(writeModel(dir, param.operation).string());
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    expectSameBoolean(*doc.evaluation(), freshEvaluation(doc), "first evaluation");

    const Handle start = placementHandle(doc, param.moved);
    for (int step = 1; step <= 6; ++step) {
        // Handles are made from the model: take the current one, as the GUI does at each drag.
        const Handle h = placementHandle(doc, param.moved);
        h.apply(start.position + step * Vec3(0.031, -0.017, 0.023));
        ASSERT_TRUE(doc.evaluate()) << doc.error();
        expectSameBoolean(*doc.evaluation(), freshEvaluation(doc), "step " + std::to_string(step));
    }
    const EvaluationCache::Stats& stats = doc.cache().stats();
    EXPECT_EQ(stats.fileRepairs, 2);  // each file once, however many steps
    EXPECT_EQ(stats.fileHits, 6);     // the dragged file at every step
    EXPECT_EQ(stats.liveBuilds, param.live ? 1 : 0);
    EXPECT_EQ(stats.liveSteps, param.live ? 6 : 0);
    EXPECT_EQ(stats.freshBooleans, param.live ? 1 : 7);
}

// The document's drag mode (EditableDocument::beginDrag): the steps are previews, Booleans
// without their quality pass, yet closed and manifold with the fresh result's volume; after
// endDrag() the next evaluate() gives exactly what a fresh evaluation gives.
TEST_P(BooleanDrag, StepsArePreviewsAndTheEndOfTheDragIsTheFreshResult) {
    const DragCase& param = GetParam();
    const fs::path dir = scratch("preview_" + param.operation + "_" + param.moved);
    EditableDocument doc;
    doc.open(writeModel(dir, param.operation).string());
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    const Handle start = placementHandle(doc, param.moved);
    doc.beginDrag();
    ASSERT_TRUE(doc.isDragging());
    for (int step = 1; step <= 3; ++step) {
        const std::string where = "preview step " + std::to_string(step);
        placementHandle(doc, param.moved).apply(start.position + step * Vec3(0.031, -0.017, 0.023));
        ASSERT_TRUE(doc.evaluate()) << doc.error();
        const Evaluation fresh = freshEvaluation(doc);
        const BooleanResult& r = *doc.evaluation()->operations[0].boolean;
        const BooleanResult& f = *fresh.operations[0].boolean;
        ASSERT_GT(f.quality.patches, 0) << where;  // the pass has work: skipping it shows
        EXPECT_EQ(r.quality.patches, 0) << where;  // ... and it was skipped
        EXPECT_TRUE(r.closed) << where;
        EXPECT_EQ(r.components, f.components) << where;
        EXPECT_EQ(r.curves, f.curves) << where;
        EXPECT_NEAR(r.volume, f.volume, 1e-9 * std::abs(f.volume)) << where;
        EXPECT_NEAR(r.area, f.area, 1e-9 * f.area) << where;
        // Manifold as a ShellMesh: no boundary edge, no corner duplicated to attach a face.
        const ShellMesh& c = doc.evaluation()->findSurface("c")->mesh;
        int boundary = 0;
        for (auto e : c.mesh().edges()) boundary += c.mesh().is_boundary(e);
        EXPECT_EQ(boundary, 0) << where;
        EXPECT_EQ(c.mesh().n_faces(), std::size_t(r.triangles)) << where;
        EXPECT_EQ(c.mesh().n_vertices() + c.mesh().n_faces(), c.mesh().n_edges() + 2u * std::size_t(r.components))
            << where << ": Euler characteristic of spheres";
        EXPECT_EQ(doc.cache().stats().previews, step) << where;
    }
    EXPECT_TRUE(doc.endDrag());  // previews to re-run
    EXPECT_FALSE(doc.isDragging());
    EXPECT_FALSE(doc.isEvaluated());
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    const Evaluation fresh = freshEvaluation(doc);
    expectSameBoolean(*doc.evaluation(), fresh, "after endDrag");
    EXPECT_EQ(doc.evaluation()->operations[0].boolean->quality.patches, fresh.operations[0].boolean->quality.patches);
    EXPECT_EQ(doc.evaluation()->operations[0].boolean->quality.patchesRemeshed,
              fresh.operations[0].boolean->quality.patchesRemeshed);
    EXPECT_EQ(doc.cache().stats().previews, 3);
    EXPECT_FALSE(doc.endDrag());  // nothing previewed any more
}

TEST(BooleanDrag, AnUndoInMidDragReRunsWhatTheDragPreviewed) {
    // The GUI's undo in mid-drag: the drag ends (endDrag) and the document is replaced by a model
    // equal to the current one or to the one before: either way no preview stays.
    const fs::path dir = scratch("preview_dropped");
    EditableDocument doc;
    doc.open(writeModel(dir, "union").string());
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    const Model before = doc.model();
    doc.beginDrag();
    const Handle start = placementHandle(doc, "b");
    start.apply(start.position + Vec3(0.03, 0.01, 0));
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    EXPECT_EQ(doc.evaluation()->operations[0].boolean->quality.patches, 0);
    doc.endDrag();
    doc.replaceModel(doc.model());  // the same model: stages kept but for the preview
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    EXPECT_EQ(doc.lastStats().operationsRun, 1);
    expectSameBoolean(*doc.evaluation(), freshEvaluation(doc), "after the dropped drag");
    doc.replaceModel(before);
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    expectSameBoolean(*doc.evaluation(), freshEvaluation(doc), "back to the start");
}

INSTANTIATE_TEST_SUITE_P(
    Operations, BooleanDrag,
    ::testing::Values(DragCase{"union", "b", true}, DragCase{"difference", "b", true},
                      DragCase{"intersection", "b", true}, DragCase{"union", "a", true},
                      DragCase{"intersection", "a", true},
                      // The first operand of a difference: from scratch.
                      DragCase{"difference", "a", false}),
    [](const auto& info) { return info.param.operation + "_" + info.param.moved; });

TEST(BooleanDrag, AFileChangedOnDiskIsReadAgainAtTheNextStep) {
    const fs::path dir = scratch("changed");
    EditableDocument doc;
    doc.open(writeModel(dir, "union").string());
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    const Handle start = placementHandle(doc, "b");
    start.apply(start.position + Vec3(0.02, 0, 0));
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    // A finer b: another size, so the change is seen whatever the clock's resolution.
    shellforge::testing::writeOff((dir / "b.off").string(),
                                  shellforge::testing::icosphere(Vec3(0, 0, 0), 0.7, 4));
    placementHandle(doc, "b").apply(start.position + Vec3(0.04, 0, 0));
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    expectSameBoolean(*doc.evaluation(), freshEvaluation(doc), "after the change");
    EXPECT_EQ(doc.evaluation()->findSurface("b")->import->polygonsRead, 5120);
    EXPECT_EQ(doc.cache().stats().fileRepairs, 3);
}

TEST(BooleanDrag, AFailedStepKeepsTheLastResultAndTheDragGoesOn) {
    const fs::path dir = scratch("failed");
    EditableDocument doc;
    doc.open(writeModel(dir, "difference").string());
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    const Handle start = placementHandle(doc, "b");
    start.apply(start.position + Vec3(0.02, 0, 0));
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    const double volume = doc.evaluation()->operations[0].boolean->volume;

    // The file gone for one step: the step fails with the reader's message, the last good
    // result stays.
    fs::rename(dir / "b.off", dir / "b.off.away");
    placementHandle(doc, "b").apply(start.position + Vec3(0.04, 0, 0));
    EXPECT_FALSE(doc.evaluate());
    EXPECT_NE(doc.error().find("b.off"), std::string::npos) << doc.error();
    ASSERT_TRUE(doc.evaluation());
    EXPECT_EQ(doc.evaluation()->operations[0].boolean->volume, volume);

    fs::rename(dir / "b.off.away", dir / "b.off");
    placementHandle(doc, "b").apply(start.position + Vec3(0.06, 0, 0));
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    expectSameBoolean(*doc.evaluation(), freshEvaluation(doc), "after the failure");
    EXPECT_GE(doc.cache().stats().liveSteps, 2);
}

TEST(BooleanDrag, APlacementAfterTheRepairReportsInModelSpace) {
    // Scale 2: the weld tolerance, area, volume and defect places of the report are those of
    // the placed facets.
    const fs::path dir = scratch("scaled");
    FacetMesh cube = shellforge::testing::box(Vec3(0, 0, 0), Vec3(1, 1, 1));
    cube.triangles.push_back(cube.triangles[0]);  // a duplicate face, reported with its place
    shellforge::testing::writeOff((dir / "cube.off").string(), cube);
    std::ofstream(dir / "m.json") << R"({"shellforge": 1, "tolerance": 1e-6, "surfaces": {
        "cube": {"type": "mesh", "file": "cube.off", "transform": {"scale": 2, "translate": [10, 0, 0]}}}})";
    EditableDocument doc;
    doc.open((dir / "m.json").string());
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    const FacetImportReport& r = *doc.evaluation()->surfaces[0].import;
    EXPECT_EQ(r.duplicateFacesDropped, 1);
    ASSERT_EQ(r.duplicateFacePlaces.size(), 1u);
    EXPECT_GE(r.duplicateFacePlaces[0].point.x(), 10.0);
    EXPECT_NEAR(r.volume.value_or(0.0), 8.0, 1e-12);
    EXPECT_NEAR(r.area, 24.0, 1e-12);
    EXPECT_NEAR(r.weldTolerance, 1e-6, 1e-18);
    ASSERT_EQ(r.warningPlaces.size(), 1u);
    EXPECT_EQ(r.warningPlaces[0].point, r.duplicateFacePlaces[0].point);
    ASSERT_LT(r.warningPlaces[0].warning, r.warnings.size());
    const std::string& warning = r.warnings[r.warningPlaces[0].warning];
    EXPECT_NE(warning.find(formatPoint(r.duplicateFacePlaces[0].point, 6)), std::string::npos)
        << warning;
}

TEST(BooleanDrag, ACutterDraggedThroughABooleanResultRunsLive) {
    // c = a u b, then cut = c - d with d dragged: the fixed operand of the second Boolean is a
    // Boolean's result, not a file; the first Boolean does not re-run.
    const fs::path dir = scratch("chain");
    shellforge::testing::writeOff((dir / "a.off").string(),
                                  shellforge::testing::icosphere(Vec3(0, 0, 0), 1.0, 3));
    shellforge::testing::writeOff((dir / "b.off").string(),
                                  shellforge::testing::icosphere(Vec3(1.1, 0.1, 0), 0.8, 3));
    shellforge::testing::writeOff((dir / "d.off").string(),
                                  shellforge::testing::icosphere(Vec3(0, 0, 0), 0.5, 3));
    std::ofstream(dir / "m.json") << R"({"shellforge": 1, "surfaces": {
        "a": {"type": "mesh", "file": "a.off"}, "b": {"type": "mesh", "file": "b.off"},
        "d": {"type": "mesh", "file": "d.off", "transform": {"translate": [0.53, 0.61, 0.12]}}},
      "operations": [{"op": "boolean", "operation": "union", "surfaces": ["a", "b"], "result": "c"},
                     {"op": "boolean", "operation": "difference", "surfaces": ["c", "d"], "result": "cut"}]})";
    EditableDocument doc;
    doc.open((dir / "m.json").string());
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    const Handle start = placementHandle(doc, "d");
    for (int step = 1; step <= 4; ++step) {
        placementHandle(doc, "d").apply(start.position + step * Vec3(0.027, -0.019, 0.013));
        ASSERT_TRUE(doc.evaluate()) << doc.error();
        EXPECT_EQ(doc.lastStats().operationsRun, 1);
        const Evaluation fresh = freshEvaluation(doc);
        const BooleanResult& r = *doc.evaluation()->operations[1].boolean;
        const BooleanResult& f = *fresh.operations[1].boolean;
        EXPECT_EQ(r.triangles, f.triangles) << step;
        EXPECT_EQ(r.keptRegionsA, f.keptRegionsA) << step;
        EXPECT_EQ(r.keptRegionsB, f.keptRegionsB) << step;
        EXPECT_TRUE(r.closed) << step;
        EXPECT_NEAR(r.volume, f.volume, 1e-12 * std::abs(f.volume)) << step;
        EXPECT_EQ(faceCounts(doc.evaluation()->findSurface("cut")->mesh).kept,
                  faceCounts(fresh.findSurface("cut")->mesh).kept)
            << step;
    }
    EXPECT_EQ(doc.cache().stats().liveBuilds, 1);
    EXPECT_EQ(doc.cache().stats().liveSteps, 4);
    EXPECT_EQ(doc.cache().stats().freshBooleans, 2);  // both Booleans, at the first evaluation
}
