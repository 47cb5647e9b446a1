// Faceted surfaces in models: import through the model file (relative path, transform, repair
// report), Booleans and their results in later operations and exports, intersections of two
// faceted surfaces with region picking, and the same in EditableDocument's incremental runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "io/fe_writers.h"
#include "model/analysis.h"
#include "model/document.h"
#include "model/editable_document.h"
#include "model/model.h"
#include "model/report.h"

using namespace shellforge;
namespace fs = std::filesystem;

namespace {

const fs::path kExamples = fs::path(SHELLFORGE_SOURCE_DIR) / "resources/examples";

// The example's pipe: 48 sides of radius 0.4, so its section is 24 r^2 sin(2 pi / 48).
const double kPipeSection = 24.0 * 0.16 * std::sin(2.0 * M_PI / 48.0);

fs::path scratch(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("shellforge_faceted_" + name);
    fs::remove_all(dir);
    fs::create_directories(dir / "meshes");
    fs::copy(kExamples / "meshes/deck_module.obj", dir / "meshes/deck_module.obj");
    fs::copy(kExamples / "meshes/pipe.stl", dir / "meshes/pipe.stl");
    return dir;
}

Evaluation evaluate(const std::string& text, const fs::path& file) {
    std::ofstream(file) << text;
    EvaluateOptions o;
    o.fileName = file.string();
    return evaluateModel(readModelFile(file.string()), o);
}

const std::string kSurfaces = R"("surfaces": {
    "module": {"type": "mesh", "file": "meshes/deck_module.obj"},
    "pipe": {"type": "mesh", "file": "meshes/pipe.stl"}})";

std::string model(const std::string& operations) {
    return R"({"shellforge": 1, )" + kSurfaces + R"(, "operations": [)" + operations + "]}";
}

}  // namespace

TEST(FacetedModel, ImportRepairsAndReportsWhatItDid) {
    const fs::path dir = scratch("import");
    const Evaluation ev = evaluate(model(""), dir / "m.json");
    ASSERT_EQ(ev.surfaces.size(), 2u);
    const EvaluatedSurface& module = ev.surfaces[0];
    EXPECT_FALSE(module.surface);
    ASSERT_TRUE(module.import);
    EXPECT_EQ(module.import->format, "OBJ");
    EXPECT_EQ(module.import->polygonsTriangulated, 6);
    EXPECT_EQ(module.mesh.faceCount(), 12u);
    EXPECT_EQ(module.mesh.vertexCount(), 8u);
    EXPECT_TRUE(module.import->closed);
    EXPECT_NEAR(module.import->volume.value_or(0.0), 8.0, 1e-12);

    const EvaluatedSurface& pipe = ev.surfaces[1];
    ASSERT_TRUE(pipe.import);
    EXPECT_EQ(pipe.import->format, "STL binary");  // its header starts with "solid"
    EXPECT_EQ(pipe.import->pointsRead, 3 * 192);
    EXPECT_EQ(pipe.import->verticesWelded, 3 * 192 - (2 * 48 + 2));
    EXPECT_EQ(pipe.import->facesFlipped, 1);
    EXPECT_TRUE(pipe.import->closed);
    EXPECT_NEAR(pipe.import->volume.value_or(0.0), 2.0 * kPipeSection, 1e-6);  // float coordinates
    EXPECT_EQ(pipe.mesh.faceCount(), 192u);
    // The repair is in the report and among the warnings the CLI prints.
    const std::string report = reportJson(readModelFile((dir / "m.json").string()), ev, {}, 0.0, {});
    EXPECT_NE(report.find("\"faces_flipped\": 1"), std::string::npos);
    bool flipWarned = false;
    for (const std::string& w : importWarnings(ev)) flipWarned = flipWarned || w.rfind("surfaces.pipe: ", 0) == 0;
    EXPECT_TRUE(flipWarned);
}

TEST(FacetedModel, TransformPlacesTheFileAndErrorsNameTheSurface) {
    const fs::path dir = scratch("transform");
    const std::string moved = R"({"shellforge": 1, "surfaces": {"module": {"type": "mesh",
        "file": "meshes/deck_module.obj", "transform": {"scale": 0.5, "translate": [10, 0, 0],
        "rotate": {"axis": [0, 0, 1], "angle_deg": 90}}}}})";
    const Evaluation ev = evaluate(moved, dir / "m.json");
    // (4, 2, 1) scaled to (2, 1, 0.5), turned a quarter about z to (-1, 2, 0.5), moved by 10 in x.
    bool found = false;
    for (auto v : ev.surfaces[0].mesh.mesh().vertices())
        found = found || (ev.surfaces[0].mesh.position(v) - Vec3(9, 2, 0.5)).norm() < 1e-12;
    EXPECT_TRUE(found);
    EXPECT_NEAR(ev.surfaces[0].import->volume.value_or(0.0), 1.0, 1e-12);

    const std::string missing = R"({"shellforge": 1, "surfaces": {"hull": {"type": "mesh", "file": "nowhere.stl"}}})";
    try {
        evaluate(missing, dir / "bad.json");
        FAIL() << "a missing file was accepted";
    } catch (const ModelError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("bad.json: surfaces.hull: "), std::string::npos) << what;
        EXPECT_NE(what.find("nowhere.stl"), std::string::npos) << what;
    }
}

TEST(FacetedModel, BooleanResultIsASurfaceOfLaterOperationsAndExports) {
    const fs::path dir = scratch("boolean");
    const std::string text = R"({"shellforge": 1, )" + kSurfaces + R"(,
      "materials": {"S355": {"E": 2.1e11, "nu": 0.3, "rho": 7850}},
      "operations": [
        {"op": "boolean", "operation": "difference", "surfaces": ["module", "pipe"], "result": "cut"},
        {"op": "set_attributes", "surface": "cut", "near": [0, 1, 1], "attributes": {"material": "S355", "thickness": 0.01}}],
      "export": [{"path": "cut.inp", "surfaces": ["cut"], "elements": "tri6"}]})";
    const Evaluation ev = evaluate(text, dir / "m.json");
    ASSERT_EQ(ev.surfaces.size(), 3u);
    const EvaluatedSurface* cut = ev.findSurface("cut");
    ASSERT_TRUE(cut);
    ASSERT_TRUE(ev.operations[0].boolean);
    const BooleanResult& b = *ev.operations[0].boolean;
    EXPECT_TRUE(b.closed);
    EXPECT_EQ(b.components, 1);
    EXPECT_NEAR(b.volume, 8.0 - kPipeSection, 1e-6);
    EXPECT_EQ(std::size_t(b.triangles), cut->mesh.faceCount());
    // The curves where the pipe left its wall separate the module's faces from the bore's.
    EXPECT_EQ(cut->mesh.regions().size(), 2u);
    // set_attributes found the outer region.
    const FaceCounts counts = faceCounts(cut->mesh);
    EXPECT_EQ(counts.kept, cut->mesh.faceCount());
    int withMaterial = 0;
    for (const Region& r : cut->mesh.regions()) withMaterial += r.attributes.material ? 1 : 0;
    EXPECT_EQ(withMaterial, 1);
    // The deck writer takes faceted surfaces: mid-side nodes on the facets.
    const Model m = readModelFile((dir / "m.json").string());
    writeExport(m, ev, m.exports[0], (dir / "cut.inp").string(), "m.json");
    EXPECT_TRUE(fs::exists(dir / "cut.inp"));
}

TEST(FacetedModel, IntersectingTwoFacetedSurfacesSplitsAndClassifiesTheirRegions) {
    const fs::path dir = scratch("intersect");
    const Evaluation ev = evaluate(model(R"({"op": "intersect", "surfaces": ["module", "pipe"]},
        {"op": "keep_region", "surface": "pipe", "near": [2, 0.6, 0.5]})"), dir / "m.json");
    ASSERT_TRUE(ev.operations[0].facetIntersect);
    const FacetIntersectOutcome& x = *ev.operations[0].facetIntersect;
    EXPECT_EQ(x.curves, 2);  // where the pipe goes in at the bottom and out at the top
    const ShellMesh& pipe = ev.surfaces[1].mesh;
    ASSERT_EQ(pipe.regions().size(), 3u);  // below, inside and above the module
    ASSERT_EQ(x.sideB.size(), 3u);
    int inside = 0;
    for (RegionSide s : x.sideB) inside += s == RegionSide::Inside ? 1 : 0;
    EXPECT_EQ(inside, 1);
    // keep_region kept the piece inside the module, which is the one classified inside.
    for (const Region& r : pipe.regions())
        EXPECT_EQ(r.removed, x.sideB[std::size_t(r.id)] != RegionSide::Inside) << r.id;
    // The module is cut into its outer skin and the two discs the pipe crosses.
    EXPECT_EQ(ev.surfaces[0].mesh.regions().size(), 3u);
}

TEST(FacetedModel, EditableDocumentKeepsBooleanResultsAcrossIncrementalRuns) {
    const fs::path dir = scratch("editable");
    const std::string text = R"({"shellforge": 1, )" + kSurfaces + R"(,
      "operations": [
        {"op": "boolean", "operation": "difference", "surfaces": ["module", "pipe"], "result": "cut"},
        {"op": "remove_region", "surface": "cut", "near": [2, 1.4, 0.5]}]})";
    std::ofstream(dir / "m.json") << text;
    EditableDocument doc;
    doc.open((dir / "m.json").string());
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    ASSERT_TRUE(doc.evaluation()->findSurface("cut"));
    const std::size_t boreFaces = faceCounts(doc.evaluation()->findSurface("cut")->mesh).removed;
    EXPECT_GT(boreFaces, 0u);
    // An operation appended after both: the Boolean is not re-run, its result is gathered.
    doc.addOperation(SetAttributesSpec{"cut", Vec3(0, 1, 1), RegionAttributes{std::nullopt, 0.02, std::nullopt, std::nullopt}});
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    EXPECT_EQ(doc.lastStats().operationsRun, 1);
    const EvaluatedSurface* cut = doc.evaluation()->findSurface("cut");
    ASSERT_TRUE(cut);
    EXPECT_EQ(faceCounts(cut->mesh).removed, boreFaces);
    // Moving the pipe re-runs everything after it, with the same bore removed (a pure translation
    // along its axis keeps it through the module): the same area; the count may differ, as the
    // quality pass re-meshes the module's faces around the moved holes.
    auto removedArea = [](const ShellMesh& mesh) {
        const FaceCounts counts = faceCounts(mesh);
        double area = 0.0;
        for (const auto& r : mesh.regions())
            if (r.removed) area += counts.regionArea[std::size_t(r.id)];
        return area;
    };
    const double boreArea = removedArea(cut->mesh);
    EXPECT_GT(boreArea, 0.0);
    doc.setSurfaceVector("pipe", "translate", Vec3(0, 0, 0.25));
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    EXPECT_EQ(doc.lastStats().operationsRun, 3);
    EXPECT_NEAR(removedArea(doc.evaluation()->findSurface("cut")->mesh), boreArea, 1e-9 * boreArea);
}

TEST(FacetedModel, SaveElsewhereRewritesRelativeFilesToNameTheSameFiles) {
    const fs::path dir = scratch("save");
    std::ofstream(dir / "m.json") << model("");
    EditableDocument doc;
    doc.open((dir / "m.json").string());
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    fs::create_directories(dir / "elsewhere/deeper");
    doc.save((dir / "elsewhere/deeper/copy.json").string());
    const Model saved = readModelFile((dir / "elsewhere/deeper/copy.json").string());
    EXPECT_EQ(saved.surfaces[0].file, "../../meshes/deck_module.obj");
    // The document in memory keeps its paths, and the copy finds the same files from its folder.
    EXPECT_EQ(doc.model().surfaces[0].file, "meshes/deck_module.obj");
    EvaluateOptions o;
    o.fileName = (dir / "elsewhere/deeper/copy.json").string();
    EXPECT_EQ(evaluateModel(saved, o).surfaces[0].mesh.faceCount(), 12u);
}

// A DXF written by another program (ezdxf: a polyface cube from z = 0.5 to 1.5 over the module's
// corner) imports and combines like any other faceted file.
TEST(FacetedModel, DxfWrittenByEzdxfCombinesLikeAnyOtherFile) {
    const fs::path dir = scratch("dxf");
    const fs::path script = dir / "cube.py";
    std::ofstream(script) << "import sys, ezdxf\n"
                             "doc = ezdxf.new('R2010')\n"
                             "mesh = doc.modelspace().add_polyface()\n"
                             "p = [(x, y, z + 0.5) for z in (0, 1) for y in (0, 1) for x in (0, 1)]\n"
                             "for f in [(0,2,3,1), (4,5,7,6), (0,1,5,4), (2,6,7,3), (0,4,6,2), (1,3,7,5)]:\n"
                             "    mesh.append_face([p[i] for i in f])\n"
                             "doc.saveas(sys.argv[1])\n";
    const std::string command = "/usr/bin/python3 " + script.string() + " " + (dir / "meshes/cube.dxf").string();
    ASSERT_EQ(std::system(command.c_str()), 0) << "ezdxf could not write the cube (scripts/setup installs python3-ezdxf)";
    const Evaluation ev = evaluate(R"({"shellforge": 1, "surfaces": {
        "module": {"type": "mesh", "file": "meshes/deck_module.obj"},
        "cube": {"type": "mesh", "file": "meshes/cube.dxf"}},
      "operations": [{"op": "boolean", "operation": "union", "surfaces": ["module", "cube"], "result": "both"}]})",
                                  dir / "m.json");
    ASSERT_TRUE(ev.surfaces[1].import);
    EXPECT_EQ(ev.surfaces[1].import->format, "DXF");
    EXPECT_TRUE(ev.surfaces[1].import->closed);
    EXPECT_NEAR(ev.surfaces[1].import->volume.value_or(0.0), 1.0, 1e-12);
    ASSERT_TRUE(ev.operations[0].boolean);
    EXPECT_TRUE(ev.operations[0].boolean->closed);
    EXPECT_NEAR(ev.operations[0].boolean->volume, 8.0 + 0.5, 1e-12);  // half the cube sticks out
}

// An open shell with a hole (a plate, its hole inside the pipe) cutting a closed pipe: one curve
// round the hole, the plate's ring inside the pipe classified inside, the rest outside.
TEST(FacetedModel, PlateWithAHoleCutsThePipe) {
    const fs::path dir = scratch("plate");
    {
        // The plate [0, 4] x [0, 2] at z = 0.5 with the hole [1.8, 2.2] x [0.8, 1.2]: the outer
        // and the hole's corners joined by 8 quads.
        std::ofstream obj(dir / "meshes/plate.obj");
        const double outer[4][2] = {{0, 0}, {4, 0}, {4, 2}, {0, 2}};
        const double hole[4][2] = {{1.8, 0.8}, {2.2, 0.8}, {2.2, 1.2}, {1.8, 1.2}};
        for (const auto& p : outer) obj << "v " << p[0] << " " << p[1] << " 0.5\n";
        for (const auto& p : hole) obj << "v " << p[0] << " " << p[1] << " 0.5\n";
        for (int k = 0; k < 4; ++k) {
            const int a = k + 1, b = (k + 1) % 4 + 1;
            obj << "f " << a << " " << b << " " << b + 4 << " " << a + 4 << "\n";
        }
    }
    const Evaluation ev = evaluate(R"({"shellforge": 1, "surfaces": {
        "plate": {"type": "mesh", "file": "meshes/plate.obj"},
        "pipe": {"type": "mesh", "file": "meshes/pipe.stl"}},
      "operations": [{"op": "intersect", "surfaces": ["plate", "pipe"]}]})", dir / "m.json");
    ASSERT_TRUE(ev.surfaces[0].import);
    EXPECT_EQ(ev.surfaces[0].import->boundaryLoops, 2);
    EXPECT_FALSE(ev.surfaces[0].import->closed);
    ASSERT_TRUE(ev.operations[0].facetIntersect);
    const FacetIntersectOutcome& x = *ev.operations[0].facetIntersect;
    EXPECT_EQ(x.curves, 1);
    ASSERT_EQ(x.sideA.size(), 2u);  // the plate: outside the pipe, and the ring round the hole
    EXPECT_EQ(std::count(x.sideA.begin(), x.sideA.end(), RegionSide::Inside), 1);
    const ShellMesh& plate = ev.surfaces[0].mesh;
    const auto inner = plate.nearestFace(Vec3(2.3, 1.0, 0.5));
    EXPECT_EQ(x.sideA[std::size_t(plate.faceRegion(inner))], RegionSide::Inside);
    EXPECT_EQ(ev.surfaces[1].mesh.regions().size(), 2u);  // the pipe below and above the plate
}

TEST(FacetedModel, ABooleanWhoseResultIsUsedLaterCannotBeDeleted) {
    const fs::path dir = scratch("delete");
    std::ofstream(dir / "m.json") << model(R"({"op": "boolean", "operation": "union", "surfaces": ["module", "pipe"], "result": "c"},
        {"op": "keep_region", "surface": "c", "near": [0, 0, 0]})");
    EditableDocument doc;
    doc.open((dir / "m.json").string());
    try {
        doc.removeOperation(0);
        FAIL() << "the Boolean was deleted under the operation using its result";
    } catch (const ModelError& e) {
        EXPECT_EQ(std::string(e.what()), "m.json: operations[0]: cannot be deleted: without it, "
                                         "operations[1].surface: surface \"c\" is not defined");
    }
    EXPECT_EQ(doc.model().operations.size(), 2u);
    doc.removeOperation(1);
    doc.removeOperation(0);
    EXPECT_TRUE(doc.model().operations.empty());
}
