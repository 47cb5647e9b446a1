#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "model/model.h"

using namespace shellforge;
namespace fs = std::filesystem;

namespace {

std::vector<fs::path> examples() {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(fs::path(SHELLFORGE_SOURCE_DIR) / "resources/examples")) {
        const std::string name = e.path().filename().string();
        if (e.path().extension() == ".json" && name.find(".expected.") == std::string::npos) files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    return files;
}

std::string errorOf(const std::string& text) {
    try {
        parseModel(text, "m.json");
    } catch (const ModelError& e) {
        return e.what();
    }
    return "(no error)";
}

const char* kMinimal = R"({"shellforge": 1, "surfaces": {"p": {"type": "plane", "origin": [0,0,0],
    "u": [1,0,0], "v": [0,1,0], "segments": [2,2]}}})";

RegionAttributes thinnerThanNothing() {
    RegionAttributes a;
    a.thickness = -2.0;
    return a;
}

}  // namespace

TEST(ModelReader, EveryExampleRoundTrips) {
    const auto files = examples();
    ASSERT_GE(files.size(), 4u);
    for (const auto& file : files) {
        SCOPED_TRACE(file.string());
        const Model first = readModelFile(file.string());
        const std::string written = writeModelJson(first);
        const Model second = parseModel(written, "written.json");
        EXPECT_EQ(writeModelJson(second), written);
        // Every field of every curve, surface, operation and export.
        EXPECT_TRUE(second == first);
    }
}

TEST(ModelReader, EveryKindNameMapsBothWays) {
    for (const auto& [kind, name] : KindNames<CurveKind>::table) {
        EXPECT_EQ(kindName(kind), name);
        EXPECT_EQ(kindFromName<CurveKind>(name), kind);
    }
    for (const auto& [kind, name] : KindNames<SurfaceKind>::table) {
        EXPECT_EQ(kindName(kind), name);
        EXPECT_EQ(kindFromName<SurfaceKind>(name), kind);
    }
    EXPECT_EQ(kindName(ExtrudeDirection::In), "in");
    EXPECT_EQ(kindFromName<ExtrudeDirection>("out"), ExtrudeDirection::Out);
    EXPECT_FALSE(kindFromName<CurveKind>("helix"));
    EXPECT_EQ(kindNameList<SurfaceKind>(), "coons, plane, cylinder, cone, sphere, torus, nurbs, mesh");
    EXPECT_EQ(operationNameList(), "intersect, remove_region, keep_region, set_attributes, extrude, boolean, remesh");
    EXPECT_EQ(operationName(OperationSpec(SetAttributesSpec{})), "set_attributes");
}

// Specs built in code are checked by the reader itself: the messages a model file gets.
TEST(ModelReader, CheckedSpecsGetTheReadersMessages) {
    const Model m = parseModel(kMinimal, "m.json");
    auto errorOfOperation = [&](const OperationSpec& op) {
        try {
            checkedOperation(op, m, 2, "m.json");
        } catch (const ModelError& e) {
            return std::string(e.what());
        }
        return std::string("(no error)");
    };
    EXPECT_EQ(errorOfOperation(IntersectSpec{{"p", "p"}, {}, {}}),
              "m.json: operations[2].surfaces: a surface cannot be intersected with itself");
    EXPECT_EQ(errorOfOperation(IntersectSpec{{"p", "q"}, {}, {}}), "m.json: operations[2].surfaces[1]: surface \"q\" is not defined");
    EXPECT_EQ(errorOfOperation(RemoveRegionSpec{"p", Vec3(0, std::nan(""), 0)}),
              "m.json: operations[2].near[1]: expected a finite number, got nan");
    EXPECT_EQ(errorOfOperation(SetAttributesSpec{"p", Vec3::Zero(), {}}),
              "m.json: operations[2].attributes: expected at least one of: material, thickness, offset, wetted");
    EXPECT_EQ(errorOfOperation(SetAttributesSpec{"p", Vec3::Zero(), thinnerThanNothing()}),
              "m.json: operations[2].attributes.thickness: must be > 0, got -2");
    ExtrudeSpec extrude;
    extrude.surface = "p";
    extrude.base = {Vec3(0.2, 0.2, 0), Vec3(0.8, 0.2, 0), Vec3(0.5, 0.8, 0)};
    extrude.profilePoints = {Vec3(0.2, 0.2, 0), Vec3(0.8, 0.2, 0)};
    EXPECT_EQ(errorOfOperation(extrude), "(no error)");
    extrude.profileStroke = {Vec2(1, 2), Vec2(3, 4)};
    EXPECT_EQ(errorOfOperation(extrude),
              "m.json: operations[2].profile: expected either \"stroke\" (screen points, with \"camera\") or \"points\" (the profile in 3D)");
    extrude.profilePoints.clear();
    EXPECT_EQ(errorOfOperation(extrude), "m.json: operations[2].profile: missing required key \"camera\"");
    extrude.profileCamera = ScreenCamera{};
    EXPECT_EQ(errorOfOperation(extrude), "m.json: operations[2].profile.camera.viewport[0]: must be > 0, got 0");
    // A valid spec comes back as it went in.
    extrude.profileCamera->viewport = {640, 480};
    EXPECT_TRUE(checkedOperation(extrude, m, 0, "m.json") == OperationSpec(extrude));

    CurveSpec line;
    line.name = "c";
    line.points = {Vec3::Zero(), Vec3(1, 0, 0)};
    line.segments = 0;
    try {
        checkedCurve(line, "m.json");
        FAIL() << "no error";
    } catch (const ModelError& e) {
        EXPECT_STREQ(e.what(), "m.json: curves.c.segments: must be >= 1, got 0");
    }
    SurfaceSpec torus = m.surfaces[0];
    torus.kind = SurfaceKind::Torus;
    torus.majorRadius = 1;
    torus.minorRadius = 2;
    try {
        checkedSurface(torus, m, "m.json");
        FAIL() << "no error";
    } catch (const ModelError& e) {
        EXPECT_STREQ(e.what(), "m.json: surfaces.p.minor_radius: must be smaller than major_radius (1)");
    }
}

TEST(ModelReader, KeepsFileOrderAndDefaults) {
    const Model m = parseModel(R"({"shellforge": 1, "surfaces": {
        "z": {"type": "sphere", "center": [0,0,0], "radius": 2, "segments": [8,4]},
        "a": {"type": "plane", "origin": [0,0,0], "u": [1,0,0], "v": [0,1,0], "segments": [2,2]}}})", "m.json");
    ASSERT_EQ(m.surfaces.size(), 2u);
    EXPECT_EQ(m.surfaces[0].name, "z");
    EXPECT_EQ(m.surfaces[1].name, "a");
    EXPECT_EQ(m.units, "m");
    EXPECT_EQ(m.surfaces[0].axis, Vec3(0, 0, 1));
    // Default tolerance: 1e-9 x bounding-box diagonal of (-2,-2,-2)..(2,2,2).
    EXPECT_NEAR(modelTolerance(m), 1e-9 * std::sqrt(48.0), 1e-20);
    EXPECT_EQ(estimatedFaceCount(m), 2.0 * 8 * 4 + 2.0 * 2 * 2);
}

TEST(ModelReader, ErrorsNameFileAndPath) {
    EXPECT_EQ(errorOf(R"({"shellforge": 1, "curves": {"c": {"type": "line", "points": [[0,0,0],[1,0,0]], "segmnts": 3}}})"),
              "m.json: curves.c.segmnts: unknown key (expected one of: type, segments, grading, points)");
    EXPECT_EQ(errorOf(R"({"shellforge": 1, "surfaces": {"deck": {"type": "coons", "boundary": ["a","b","topp","d"]}}})"),
              "m.json: surfaces.deck.boundary[0]: curve \"a\" is not defined");
    EXPECT_EQ(errorOf(R"({"shellforge": 1, "surfaces": {"c": {"type": "cylinder", "center": [0,0,0],
        "axis": [0,0,1], "radius": -1, "height": 1, "segments": [8,2]}}})"),
              "m.json: surfaces.c.radius: must be > 0, got -1");
    EXPECT_EQ(errorOf(R"({"shellforge": 1, "surfaces": {"c": {"type": "sphere", "center": [0,0,"x"],
        "radius": 1, "segments": [8,2]}}})"),
              "m.json: surfaces.c.center[2]: expected a number, got a string");
    EXPECT_EQ(errorOf(R"({"shellforge": 1, "surfaces": {"c": {"type": "sphere", "center": [0,0,0],
        "radius": 1e400, "segments": [8,2]}}})"),
              "m.json: not valid JSON: number 1e400 at line 2, column 19 is out of range (numbers must be finite)");
    EXPECT_EQ(errorOf(R"({"shellforge": 1, "surfaces": {"c": {"type": "sphere", "center": [0,0,0],
        "radius": 1, "segments": [8, 2.5]}}})"),
              "m.json: surfaces.c.segments[1]: expected an integer, got 2.5");
    EXPECT_EQ(errorOf(R"({"shellforge": 2})"),
              "m.json: shellforge: schema version 2 is not supported (this build reads version 1)");
    EXPECT_EQ(errorOf(R"({"surfaces": {}})"), "m.json: missing required key \"shellforge\"");
    EXPECT_NE(errorOf("{\"shellforge\": 1,\n \"name\": NaN}").find("m.json: not valid JSON: parse error at line 2, column"),
              std::string::npos);
    EXPECT_EQ(errorOf(std::string(kMinimal).replace(std::string(kMinimal).size() - 1, 1,
                                                    R"(, "export": [{"path": "x.xyz"}]})")),
              "m.json: export[0].path: unknown extension \".xyz\" (expected .obj, .stl, .vtk, .msh, .inp, .bdf or .fem)");
    EXPECT_EQ(errorOf(std::string(kMinimal).replace(std::string(kMinimal).size() - 1, 1,
                                                    R"(, "operations": [{"op": "remove_region", "surface": "q", "near": [0,0,0]}]})")),
              "m.json: operations[0].surface: surface \"q\" is not defined");
}

TEST(ModelReader, MissingFile) {
    try {
        readModelFile("/nonexistent/model.json");
        FAIL() << "no error";
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/model.json: cannot open model file"), std::string::npos);
    }
}

namespace {

// A plane with materials and an analysis section; `analysis` replaces the whole section.
std::string analysisModel(const std::string& analysis, const std::string& materials =
                              R"({"S355": {"E": 2.1e11, "nu": 0.3, "rho": 7850, "yield": 3.55e8}})") {
    return R"({"shellforge": 1,
      "surfaces": {"p": {"type": "plane", "origin": [0,0,0], "u": [1,0,0], "v": [0,1,0], "segments": [2,2]}},
      "materials": )" + materials + R"(,
      "operations": [{"op": "set_attributes", "surface": "p", "near": [0.5, 0.5, 0],
                      "attributes": {"material": "S355", "thickness": 0.01, "offset": 0.005, "wetted": "opposite"}}],
      "analysis": )" + analysis + R"(,
      "export": [{"path": "p.bdf", "elements": "quad8"}]})";
}

}  // namespace

TEST(ModelReader, MaterialsAnalysisAndElementShapesReadAndRoundTrip) {
    const Model m = parseModel(analysisModel(R"({
        "supports": [{"support": "fixed", "surface": "p", "near": [0, 0.5, 0]},
                     {"support": [1, 3, 5], "surface": "p", "near": [1, 0.5, 0]},
                     {"support": "symmetry", "plane": {"point": [0, 0, 0], "normal": [0, -2, 0]}},
                     {"support": "pinned", "plane": {"point": [0, 0, 0], "normal": [1, 1, 0]}}],
        "cases": {"operating": [{"load": "pressure", "surface": "p", "value": 1e5},
                                {"load": "gravity"}],
                  "storm": [{"load": "hydrostatic", "water_level": 3},
                            {"load": "force", "point": [1, 1, 0], "value": [0, 0, -10]}]}})"),
                               "m.json");
    ASSERT_EQ(m.materials.size(), 1u);
    EXPECT_EQ(m.materials[0].youngsModulus, 2.1e11);
    EXPECT_EQ(m.materials[0].density.value_or(0), 7850.0);
    EXPECT_EQ(m.materials[0].yieldStress.value_or(0), 3.55e8);
    const auto& attributes = std::get<SetAttributesSpec>(m.operations[0]).attributes;
    EXPECT_EQ(attributes.offset.value_or(0), 0.005);
    EXPECT_EQ(attributes.wetted, WettedSide::Opposite);
    ASSERT_TRUE(m.analysis);
    ASSERT_EQ(m.analysis->supports.size(), 4u);
    EXPECT_TRUE(m.analysis->supports[3].onPlane);
    EXPECT_EQ(m.analysis->supports[3].planeNormal, Vec3(1, 1, 0));
    EXPECT_EQ(m.analysis->supports[3].dofs, (std::array<bool, 6>{true, true, true, false, false, false}));
    EXPECT_EQ(m.analysis->supports[0].dofs, (std::array<bool, 6>{true, true, true, true, true, true}));
    EXPECT_EQ(m.analysis->supports[1].dofs, (std::array<bool, 6>{true, false, true, false, true, false}));
    // Symmetry about y = 0: no y translation, no rotation about x or z.
    EXPECT_EQ(m.analysis->supports[2].dofs, (std::array<bool, 6>{false, true, false, true, false, true}));
    ASSERT_EQ(m.analysis->cases.size(), 2u);
    EXPECT_EQ(m.analysis->cases[1].name, "storm");
    EXPECT_EQ(m.analysis->cases[1].loads[0].density, 1025.0);
    EXPECT_EQ(m.analysis->cases[0].loads[1].acceleration, Vec3(0, 0, -9.81));
    EXPECT_EQ(m.exports[0].elements, ElementShape::Quad8);
    const Model again = parseModel(writeModelJson(m), "m.json");
    EXPECT_TRUE(again == m);
    // One unnamed case is written back as "loads".
    const Model single = parseModel(analysisModel(R"({"loads": [{"load": "gravity", "acceleration": [0, 0, -1]}]})"), "m.json");
    EXPECT_EQ(single.analysis->cases[0].name, "LOAD1");
    EXPECT_TRUE(parseModel(writeModelJson(single), "m.json") == single);
}

TEST(ModelReader, AnalysisErrorsNameThePath) {
    EXPECT_EQ(errorOf(analysisModel(R"({"supports": [{"support": "clamped", "surface": "p", "near": [0,0,0]}]})")),
              "m.json: analysis.supports[0].support: expected \"fixed\", \"pinned\", \"symmetry\" or a list of degrees of freedom 1-6, got \"clamped\"");
    EXPECT_EQ(errorOf(analysisModel(R"({"supports": [{"support": [1, 7], "surface": "p", "near": [0,0,0]}]})")),
              "m.json: analysis.supports[0].support[1]: must be a degree of freedom 1-6, got 7");
    EXPECT_EQ(errorOf(analysisModel(R"({"supports": [{"support": "symmetry", "plane": {"point": [0,0,0], "normal": [1,1,0]}}]})")),
              "m.json: analysis.supports[0].plane.normal: a symmetry plane's normal must be along x, y or z (got (1, 1, 0)); for another plane, hold the degrees of freedom by a list");
    EXPECT_EQ(errorOf(analysisModel(R"({"loads": [{"load": "pressure", "surface": "q", "value": 1}]})")),
              "m.json: analysis.loads[0].surface: surface \"q\" is not defined");
    EXPECT_EQ(errorOf(analysisModel(R"({"loads": [], "cases": {}})")),
              "m.json: analysis: give either \"loads\" (one load case) or \"cases\" (named load cases), not both");
    EXPECT_EQ(errorOf(analysisModel(R"({"cases": {"storm": []}})")),
              "m.json: analysis.cases.storm: a load case needs at least one load");
    EXPECT_EQ(errorOf(analysisModel(R"({})", R"({"S355": {"E": 2.1e11, "nu": 0.5}})")),
              "m.json: materials.S355.nu: must be in (-1, 0.5), got 0.5");
    EXPECT_EQ(errorOf(analysisModel(R"({})", R"({"S275": {"E": 2.1e11, "nu": 0.3}})")),
              "m.json: operations[0].attributes.material: material \"S355\" is not defined in \"materials\" (defined: S275); define it (Materials panel, or \"materials\" in the file) or name a defined one");
    std::string stl = analysisModel(R"({})");
    stl.replace(stl.find("p.bdf"), 5, "p.stl");
    EXPECT_EQ(errorOf(stl), "m.json: export[0].elements: applies to solver decks (.inp, .bdf, .fem) only; other formats hold 3-node triangles");
    std::string loads = analysisModel(R"({})");
    const std::string quad8 = "\"elements\": \"quad8\"";
    loads.replace(loads.find(quad8), quad8.size(), "\"loads\": \"lumped\"");
    EXPECT_EQ(errorOf(loads), "m.json: export[0].loads: expected one of element, nodal, got \"lumped\"");
    loads.replace(loads.find("lumped"), 6, "nodal");
    const Model nodal = parseModel(loads, "m.json");
    EXPECT_EQ(nodal.exports[0].loads, DeckLoads::Nodal);
    EXPECT_TRUE(parseModel(writeModelJson(nodal), "m.json") == nodal);
    loads.replace(loads.find("p.bdf"), 5, "p.msh");
    EXPECT_EQ(errorOf(loads), "m.json: export[0].loads: applies to solver decks (.inp, .bdf, .fem) only; other formats hold no loads");
}

TEST(ModelReader, FacetedSurfacesKeepRegionAndBooleansReadAndRoundTrip) {
    const std::string text = R"({"shellforge": 1,
      "surfaces": {
        "hull": {"type": "mesh", "file": "parts/hull.stl", "weld_tolerance": 1e-6,
                 "transform": {"translate": [1, 2, 3], "rotate": {"axis": [0, 0, 2], "angle_deg": 90, "center": [1, 0, 0]},
                               "scale": 2}},
        "block": {"type": "mesh", "file": "block.obj"}},
      "operations": [
        {"op": "boolean", "operation": "difference", "surfaces": ["hull", "block"], "result": "cut"},
        {"op": "keep_region", "surface": "cut", "near": [0, 0, 0]}],
      "export": [{"path": "cut.stl", "surfaces": ["cut"]}]})";
    const Model m = parseModel(text, "m.json");
    ASSERT_EQ(m.surfaces.size(), 2u);
    const SurfaceSpec& hull = m.surfaces[0];
    EXPECT_EQ(hull.kind, SurfaceKind::Mesh);
    EXPECT_EQ(hull.file, "parts/hull.stl");
    EXPECT_EQ(hull.weldTolerance, 1e-6);
    ASSERT_TRUE(hull.transform);
    EXPECT_EQ(hull.transform->scale, 2.0);
    // Scale, then the rotation about its centre, then the translation.
    const Vec3 p = hull.transform->apply(Vec3(1, 0, 0));  // scaled to (2, 0, 0), turned to (1, 1, 0)
    EXPECT_NEAR((p - Vec3(2, 3, 3)).norm(), 0.0, 1e-12);
    EXPECT_FALSE(m.surfaces[1].transform);
    ASSERT_EQ(m.operations.size(), 2u);
    const auto* boolean = std::get_if<BooleanSpec>(&m.operations[0]);
    ASSERT_TRUE(boolean);
    EXPECT_EQ(boolean->operation, BooleanOperation::Difference);
    EXPECT_EQ(boolean->result, "cut");
    EXPECT_TRUE(std::holds_alternative<KeepRegionSpec>(m.operations[1]));
    EXPECT_TRUE(modelHasSurface(m, "cut"));
    EXPECT_EQ(estimatedFaceCount(m), 0.0);
    const Model back = parseModel(writeModelJson(m), "w.json");
    EXPECT_TRUE(back == m);
}

TEST(ModelReader, FacetedSurfaceAndBooleanErrorsNameThePath) {
    auto withSurface = [](const std::string& hull) {
        return R"({"shellforge": 1, "surfaces": {"hull": )" + hull + "}}";
    };
    EXPECT_EQ(errorOf(withSurface(R"({"type": "mesh"})")), "m.json: surfaces.hull: missing required key \"file\"");
    EXPECT_EQ(errorOf(withSurface(R"({"type": "mesh", "file": "a.stl", "segments": [2, 2]})")),
              "m.json: surfaces.hull.segments: unknown key (expected one of: type, file, weld_tolerance, transform)");
    EXPECT_EQ(errorOf(withSurface(R"({"type": "mesh", "file": "a.stl", "weld_tolerance": -1})")),
              "m.json: surfaces.hull.weld_tolerance: must be >= 0, got -1");
    EXPECT_EQ(errorOf(withSurface(R"({"type": "mesh", "file": "a.stl", "transform": {"scale": 0}})")),
              "m.json: surfaces.hull.transform.scale: must be > 0, got 0");
    EXPECT_EQ(errorOf(withSurface(R"({"type": "mesh", "file": "a.stl", "transform": {"rotate": {"axis": [0, 0, 0], "angle_deg": 3}}})")),
              "m.json: surfaces.hull.transform.rotate.axis: must not be the zero vector");
    const std::string two = R"({"shellforge": 1, "surfaces": {"a": {"type": "mesh", "file": "a.stl"},
        "b": {"type": "mesh", "file": "b.stl"}}, "operations": [)";
    EXPECT_EQ(errorOf(two + R"({"op": "boolean", "operation": "xor", "surfaces": ["a", "b"], "result": "c"}]})"),
              "m.json: operations[0].operation: expected one of union, intersection, difference, got \"xor\"");
    EXPECT_EQ(errorOf(two + R"({"op": "boolean", "operation": "union", "surfaces": ["a", "b"], "result": "b"}]})"),
              "m.json: operations[0].result: surface \"b\" already exists: name a new surface");
    // A result is a surface only after its Boolean.
    EXPECT_EQ(errorOf(two + R"({"op": "keep_region", "surface": "c", "near": [0, 0, 0]},
        {"op": "boolean", "operation": "union", "surfaces": ["a", "b"], "result": "c"}]})"),
              "m.json: operations[0].surface: surface \"c\" is not defined");
}

namespace {

// A deck with two circular holes meshed by the frontal mesher; `mesh` and `trim` replace its keys.
std::string frontalModel(const std::string& mesh, const std::string& trim = R"({"holes": [["hole"]]})") {
    return R"({"shellforge": 1,
      "curves": {"hole": {"type": "arc", "center": [1,1,0], "start": [1.4,1,0], "end": [1.4,1,0],
                          "normal": [0,0,1], "sweep_deg": 360, "segments": 16},
                 "weld": {"type": "line", "points": [[0,0.5,0],[2,0.5,0]], "segments": 4}},
      "surfaces": {"deck": {"type": "plane", "origin": [0,0,0], "u": [2,0,0], "v": [0,2,0],
                            "mesh": )" + mesh + (trim.empty() ? std::string() : R"(, "trim": )" + trim) + R"(}}})";
}

}  // namespace

TEST(ModelReader, FrontalMeshAndTrimRoundTrip) {
    const Model m = parseModel(frontalModel(R"({"type": "frontal", "size": {"default": 0.1, "min": 0.01, "max": 0.2,
        "growth": 1.3, "curvature": {"chord": 0.001},
        "attractors": [{"point": [1, 1, 0], "size": 0.02, "radius": 0.1},
                       {"curve": "weld", "size": 0.01, "radius": 0.05, "along": 0.05}],
        "anisotropic": [{"direction": [1, 0, 0], "size": 0.5, "across": 0.1,
                         "region": {"box": [[0, 0, -1], [2, 0.4, 1]]}}]}, "passes": 3})",
                                            R"({"holes": [["hole"]], "cracks": ["weld"]})"),
                                "m.json");
    const SurfaceSpec& deck = m.surfaces.at(0);
    EXPECT_EQ(deck.mesh.type, MesherKind::Frontal);
    EXPECT_EQ(deck.mesh.passes, 3);
    EXPECT_EQ(deck.segments, (std::array<int, 2>{0, 0}));
    const SizeFieldSpec& size = deck.mesh.size;
    EXPECT_EQ(size.defaultSize, 0.1);
    EXPECT_EQ(size.min, 0.01);
    EXPECT_EQ(size.max, 0.2);
    EXPECT_EQ(size.growth, 1.3);
    EXPECT_EQ(size.chord, 0.001);
    ASSERT_EQ(size.points.size(), 1u);
    EXPECT_EQ(size.points[0].radius, 0.1);
    ASSERT_EQ(size.curves.size(), 1u);
    EXPECT_EQ(size.curves[0].curve, "weld");
    EXPECT_EQ(size.curves[0].along, 0.05);
    ASSERT_EQ(size.anisotropic.size(), 1u);
    ASSERT_TRUE(size.anisotropic[0].region);
    EXPECT_EQ(size.anisotropic[0].region->max, Vec3(2, 0.4, 1));
    ASSERT_TRUE(deck.trim);
    EXPECT_TRUE(deck.trim->outer.empty());
    EXPECT_EQ(deck.trim->holes, (std::vector<std::vector<std::string>>{{"hole"}}));
    EXPECT_EQ(deck.trim->cracks, (std::vector<std::string>{"weld"}));
    EXPECT_EQ(curvesUsedBy(deck), (std::vector<std::string>{"hole", "weld"}));
    EXPECT_EQ(boundingCurves(deck), (std::vector<std::string>{"hole", "weld"}));
    const std::string written = writeModelJson(m);
    EXPECT_TRUE(parseModel(written, "w.json") == m);
    EXPECT_EQ(written.find("\"segments\": [0, 0]"), std::string::npos);

    // A uniform size is written back as a number, the default passes left out.
    const Model uniform = parseModel(frontalModel(R"({"type": "frontal", "size": 0.05})", ""), "m.json");
    EXPECT_TRUE(uniform.surfaces.at(0).mesh.size.isUniform());
    EXPECT_NE(writeModelJson(uniform).find("\"size\": 0.05"), std::string::npos);
    EXPECT_EQ(writeModelJson(uniform).find("passes"), std::string::npos);
    EXPECT_TRUE(parseModel(writeModelJson(uniform), "w.json") == uniform);
}

TEST(ModelReader, FrontalMeshErrorsNameThePath) {
    EXPECT_EQ(errorOf(frontalModel(R"({"type": "delaunay", "size": 0.1})")),
              "m.json: surfaces.deck.mesh.type: unknown mesher \"delaunay\" (expected one of: structured, frontal)");
    EXPECT_EQ(errorOf(frontalModel(R"({"type": "frontal"})")), "m.json: surfaces.deck.mesh: missing required key \"size\"");
    EXPECT_EQ(errorOf(frontalModel(R"({"type": "frontal", "size": -1})")), "m.json: surfaces.deck.mesh.size: must be > 0, got -1");
    EXPECT_EQ(errorOf(frontalModel(R"({"type": "frontal", "size": {"default": 0.1, "growth": 1}})")),
              "m.json: surfaces.deck.mesh.size.growth: must be > 1, got 1");
    EXPECT_EQ(errorOf(frontalModel(R"({"type": "frontal", "size": {"default": 0.1, "min": 0.3, "max": 0.2}})")),
              "m.json: surfaces.deck.mesh.size.min: must be <= max (0.2), got 0.3");
    EXPECT_EQ(errorOf(frontalModel(R"({"type": "frontal", "size": {"default": 0.1, "attractors": [{"size": 0.1}]}})")),
              "m.json: surfaces.deck.mesh.size.attractors[0]: an attractor takes either \"point\" or \"curve\"");
    EXPECT_EQ(errorOf(frontalModel(R"({"type": "frontal", "size": {"default": 0.1, "attractors": [{"curve": "stiffener", "size": 0.1}]}})")),
              "m.json: surfaces.deck.mesh.size.attractors[0].curve: curve \"stiffener\" is not defined");
    EXPECT_EQ(errorOf(frontalModel(R"({"type": "frontal", "size": {"default": 0.1, "anisotropic": [{"direction": [0,0,0], "size": 1, "across": 0.1}]}})")),
              "m.json: surfaces.deck.mesh.size.anisotropic[0].direction: must not be the zero vector");
    EXPECT_EQ(errorOf(frontalModel(R"({"type": "structured"})")),
              "m.json: surfaces.deck.trim: a trimmed surface is meshed by the frontal mesher: add \"mesh\": {\"type\": \"frontal\", \"size\": ...}");
    EXPECT_EQ(errorOf(frontalModel(R"({"type": "frontal", "size": 0.1})", R"({"holes": [["hole", "hole"]]})")),
              "m.json: surfaces.deck.trim.holes[0][1]: curve \"hole\" is used twice in the trim");
    EXPECT_EQ(errorOf(frontalModel(R"({"type": "frontal", "size": 0.1})", R"({"outer": []})")),
              "m.json: surfaces.deck.trim.outer: expected at least one curve");
    EXPECT_EQ(errorOf(R"({"shellforge": 1, "surfaces": {"p": {"type": "plane", "origin": [0,0,0], "u": [1,0,0],
        "v": [0,1,0], "segments": [2,2], "mesh": {"type": "frontal", "size": 0.1}}}})"),
              "m.json: surfaces.p.segments: a frontal mesh takes its element sizes from mesh.size, not segments");
    EXPECT_EQ(errorOf(R"({"shellforge": 1, "surfaces": {"h": {"type": "mesh", "file": "h.stl",
        "mesh": {"type": "frontal", "size": 0.1}}}})"),
              "m.json: surfaces.h.mesh: a faceted surface (type mesh) has the faces of its file: it is not meshed again");
}
