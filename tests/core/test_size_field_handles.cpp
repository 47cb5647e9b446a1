// The size fields' handles (model/handles.h): a frontal surface's anisotropic zone box corners,
// and a remesh operation's point attractors and zone corners (HandleEntity::Operation).
#include <gtest/gtest.h>

#include <stdexcept>

#include "model/editable_document.h"

using namespace shellforge;

namespace {

// A frontal plane with three zones (the first without a box, so the boxed ones are zones 1 and
// 2) and a structured plate re-meshed twice: operation 0 with an attractor and a zone box,
// operation 1 with an attractor.
const char* kZones = R"({"shellforge": 1,
  "surfaces": {
    "deck": {"type": "plane", "origin": [0, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0],
             "mesh": {"type": "frontal", "passes": 0, "size": {"default": 0.1, "anisotropic": [
               {"direction": [1, 0, 0], "size": 0.1, "across": 0.08},
               {"direction": [1, 0, 0], "size": 0.1, "across": 0.03, "region": {"box": [[0.2, 0.3, -0.5], [0.6, 0.5, 0.5]]}},
               {"direction": [0, 1, 0], "size": 0.1, "across": 0.05, "region": {"box": [[0.7, 0.6, -0.5], [0.9, 0.9, 0.5]]}}]}}},
    "plate": {"type": "plane", "origin": [2, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0], "segments": [10, 10]}},
  "operations": [
    {"op": "remesh", "surface": "plate", "near": [2.5, 0.5, 0], "passes": 0,
     "size": {"default": 0.1, "attractors": [{"point": [2.5, 0.5, 0], "size": 0.04, "radius": 0.1}],
              "anisotropic": [{"direction": [1, 1, 0], "size": 0.1, "across": 0.04, "region": {"box": [[2.1, 0.1, -1], [2.4, 0.4, 1]]}}]}},
    {"op": "remesh", "surface": "plate", "near": [2.5, 0.5, 0], "passes": 0,
     "size": {"default": 0.1, "attractors": [{"point": [2.8, 0.8, 0], "size": 0.05, "radius": 0.1}]}}]})";

const Handle& findHandle(const std::vector<Handle>& handles, HandleEntity entity, HandleKind kind,
                         int index, int operation = -1) {
    for (const auto& h : handles)
        if (h.entity == entity && h.kind == kind && h.index == index && h.operation == operation)
            return h;
    throw std::runtime_error("no such handle");
}

const SizeFieldSpec& deckSize(const EditableDocument& doc) {
    return doc.model().findSurface("deck")->mesh.size;
}
const RemeshSpec& remesh(const EditableDocument& doc, std::size_t i) {
    return std::get<RemeshSpec>(doc.model().operations.at(i));
}

// The model survives writing and reading (the reader's rules, box[0] <= box[1] among them).
void expectReadable(const Model& model) {
    EXPECT_NO_THROW(parseModel(writeModelJson(model), "written.json"));
}

}  // namespace

TEST(SizeFieldHandles, ZoneBoxCornersAreHandlesAndDragOnlyTheirCorner) {
    EditableDocument doc(parseModel(kZones, "zones.json"));
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    const Model original = doc.model();
    const auto handles = doc.handles();
    int corners = 0;
    for (const auto& h : handles)
        corners += h.entity == HandleEntity::Surface &&
                   (h.kind == HandleKind::ZoneBoxMin || h.kind == HandleKind::ZoneBoxMax);
    EXPECT_EQ(corners, 4);  // zones 1 and 2; zone 0 has no box
    EXPECT_THROW(findHandle(handles, HandleEntity::Surface, HandleKind::ZoneBoxMin, 0),
                 std::runtime_error);
    const Handle& min1 = findHandle(handles, HandleEntity::Surface, HandleKind::ZoneBoxMin, 1);
    const Handle& max2 = findHandle(handles, HandleEntity::Surface, HandleKind::ZoneBoxMax, 2);
    EXPECT_EQ(min1.name, "deck");
    EXPECT_EQ(min1.key, "anisotropic");
    EXPECT_EQ(min1.position, Vec3(0.2, 0.3, -0.5));
    EXPECT_EQ(max2.position, Vec3(0.9, 0.9, 0.5));
    EXPECT_STREQ(handleKindName(min1.kind), "zone box corner 1");

    // Dragging box[0] of zone 1: that corner alone moves.
    min1.apply(Vec3(0.1, 0.25, -0.4));
    SizeFieldSpec expected = original.findSurface("deck")->mesh.size;
    expected.anisotropic[1].region->min = Vec3(0.1, 0.25, -0.4);
    EXPECT_TRUE(deckSize(doc) == expected);
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    EXPECT_EQ(doc.lastStats().surfacesMeshed, 1);
    EXPECT_EQ(doc.lastStats().operationsRun, 0);  // the remeshes are of the plate
    expectReadable(doc.model());

    // Past the other corner in x and z: clamped to it there (a flat box), y as asked.
    min1.apply(Vec3(0.8, 0.35, 0.7));
    expected.anisotropic[1].region->min = Vec3(0.6, 0.35, 0.5);
    EXPECT_TRUE(deckSize(doc) == expected);
    expectReadable(doc.model());
    // Clamped in x; each handle starts from the model it was made from (one drag, one handle),
    // so zone 1's corner is as the file has it again.
    max2.apply(Vec3(0.5, 0.95, 0.6));
    expected = original.findSurface("deck")->mesh.size;
    expected.anisotropic[2].region->max = Vec3(0.7, 0.95, 0.6);
    EXPECT_TRUE(deckSize(doc) == expected);
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    expectReadable(doc.model());

    // Back where they were: the model exactly, the mesh of a fresh evaluation.
    min1.apply(min1.position);
    max2.apply(max2.position);
    EXPECT_TRUE(doc.model() == original);
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    const Evaluation fresh = evaluateModel(doc.model(), doc.options());
    EXPECT_EQ(doc.evaluation()->findSurface("deck")->mesh.faceCount(),
              fresh.findSurface("deck")->mesh.faceCount());
}

TEST(SizeFieldHandles, ARemeshOperationsHandlesEditThatOperationAlone) {
    EditableDocument doc(parseModel(kZones, "zones.json"));
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    const Model original = doc.model();
    const auto handles = doc.handles();
    int ofOperations = 0;
    for (const auto& h : handles) ofOperations += h.entity == HandleEntity::Operation;
    EXPECT_EQ(ofOperations,
              4);  // operation 0: an attractor and two corners; operation 1: an attractor
    const Handle& point0 =
        findHandle(handles, HandleEntity::Operation, HandleKind::AttractorPoint, 0, 0);
    const Handle& corner0 =
        findHandle(handles, HandleEntity::Operation, HandleKind::ZoneBoxMax, 0, 0);
    const Handle& point1 =
        findHandle(handles, HandleEntity::Operation, HandleKind::AttractorPoint, 0, 1);
    EXPECT_EQ(point0.name, "plate");
    EXPECT_EQ(point0.key, "attractors");
    EXPECT_EQ(point0.position, Vec3(2.5, 0.5, 0));
    EXPECT_EQ(corner0.position, Vec3(2.4, 0.4, 1));
    EXPECT_EQ(point1.position, Vec3(2.8, 0.8, 0));
    const std::size_t faces = doc.evaluation()->findSurface("plate")->mesh.faceCount();

    // Operation 1's attractor: operation 1 alone changes, and runs again alone.
    point1.apply(Vec3(2.7, 0.3, 0));
    SizeFieldSpec expected1 = remesh(doc, 1).size;
    EXPECT_EQ(expected1.points[0].point, Vec3(2.7, 0.3, 0));
    expected1.points[0].point = Vec3(2.8, 0.8, 0);
    EXPECT_TRUE(expected1 == std::get<RemeshSpec>(original.operations[1]).size);  // nothing else
    EXPECT_TRUE(remesh(doc, 0) == std::get<RemeshSpec>(original.operations[0]));
    EXPECT_TRUE(doc.model().surfaces == original.surfaces);
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    EXPECT_EQ(doc.lastStats().operationsRun, 1);
    EXPECT_EQ(doc.lastStats().surfacesMeshed, 0);

    // Operation 0's zone corner, past box[0] in x: clamped; operation 1 keeps its edit.
    corner0.apply(Vec3(2.0, 0.45, 1));
    SizeFieldSpec expected0 = std::get<RemeshSpec>(original.operations[0]).size;
    expected0.anisotropic[0].region->max = Vec3(2.1, 0.45, 1);
    EXPECT_TRUE(remesh(doc, 0).size == expected0);
    EXPECT_EQ(remesh(doc, 1).size.points[0].point, Vec3(2.7, 0.3, 0));
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    EXPECT_EQ(doc.lastStats().operationsRun, 2);  // operation 0 and the one after it
    expectReadable(doc.model());
    point0.apply(Vec3(2.3, 0.7, 0));
    EXPECT_EQ(remesh(doc, 0).size.points[0].point, Vec3(2.3, 0.7, 0));
    EXPECT_EQ(remesh(doc, 0).size.anisotropic[0].region->max,
              Vec3(2.4, 0.4, 1));  // from the original
    expectReadable(doc.model());

    // Every handle back: the model exactly, the plate's mesh as a fresh evaluation has it.
    for (const Handle* h : {&point0, &corner0, &point1}) h->apply(h->position);
    EXPECT_TRUE(doc.model() == original);
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    EXPECT_EQ(doc.evaluation()->findSurface("plate")->mesh.faceCount(), faces);
    const Evaluation fresh = evaluateModel(doc.model(), doc.options());
    const ShellMesh& mesh = doc.evaluation()->findSurface("plate")->mesh;
    const ShellMesh& freshMesh = fresh.findSurface("plate")->mesh;
    ASSERT_EQ(mesh.mesh().n_vertices(), freshMesh.mesh().n_vertices());
    for (auto v : mesh.mesh().vertices())
        ASSERT_EQ(mesh.position(v),
                  freshMesh.position(freshMesh.mesh().vertex_handle(unsigned(v.idx()))));
}

TEST(SizeFieldHandles, AHandleOfAnOperationNoLongerThereChangesNothing) {
    EditableDocument doc(parseModel(kZones, "zones.json"));
    const auto handles = doc.handles();
    const Handle& point1 =
        findHandle(handles, HandleEntity::Operation, HandleKind::AttractorPoint, 0, 1);
    doc.removeOperation(1);
    const Model before = doc.model();
    const auto revision = doc.revision();
    point1.apply(Vec3(2.7, 0.3, 0));
    EXPECT_TRUE(doc.model() == before);
    EXPECT_EQ(doc.revision(), revision);
}

TEST(SizeFieldHandles, WithoutAReplaceRemeshSizeOperationsHaveNoHandles) {
    const Model model = parseModel(kZones, "zones.json");
    const auto handles = modelHandles(
        model, 1e-9, [](const CurveSpec&) {}, [](const SurfaceSpec&) {});
    for (const auto& h : handles) EXPECT_NE(h.entity, HandleEntity::Operation);
    EXPECT_EQ(handles.size(),
              std::size_t(3 + 4 + 3));  // the deck: origin, u and v ends, 4 corners; the plate: 3
}
