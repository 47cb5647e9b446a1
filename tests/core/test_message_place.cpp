// Places of warnings and errors (model/message_place.h): kept at the source for warnings, read
// from the core's own text for errors, and framed by a sphere a viewer can show.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "model/document.h"
#include "model/message_place.h"
#include "model/model.h"

namespace shellforge {
namespace {

// A pin through a one-face plate, 1e-4 from its edge: the re-meshed band leaves a sliver on the
// plate there, which the intersection warns about with a point.
const char* kCoarsePlate = R"({"shellforge": 1, "surfaces": {
      "plate": {"type": "plane", "origin": [-2,-2,0], "u": [4,0,0], "v": [0,4,0], "segments": [1, 1]},
      "pin": {"type": "cylinder", "center": [1.7999,-1,-1], "axis": [0,0,1], "radius": 0.2, "height": 2, "segments": [32, 48]}},
     "operations": [{"op": "remove_region", "surface": "pin", "near": [1.7999, -1, 5]},
                    {"op": "intersect", "surfaces": ["plate", "pin"]}]})";

TEST(MessagePlace, LocatedWarningsAreTheCliLinesWithTheirPoints) {
    const Model model = parseModel(kCoarsePlate, "pin.json");
    const Evaluation ev = evaluateModel(model);
    const std::vector<std::string> texts = operationWarnings(ev);
    const std::vector<LocatedWarning> located = locatedOperationWarnings(model, ev);
    ASSERT_EQ(located.size(), texts.size());
    ASSERT_FALSE(located.empty());
    for (std::size_t i = 0; i < texts.size(); ++i) EXPECT_EQ(located[i].text, texts[i]);
    // The sliver warning: on the plate, its point (a re-meshed triangle's centroid) on the plate.
    const LocatedWarning& w = located[0];
    ASSERT_TRUE(w.place.point.has_value()) << w.text;
    ASSERT_EQ(w.place.surfaces.size(), 1u);
    EXPECT_EQ(w.place.surfaces[0], w.text.find("surface \"plate\"") != std::string::npos ? "plate" : "pin");
    const Vec3 p = *w.place.point;
    EXPECT_NEAR(p.z(), 0.0, 1e-9);
    EXPECT_LE(p.cwiseAbs().maxCoeff(), 2.0);
    // Its point is the one the text states, to the text's 6 digits.
    EXPECT_EQ(placeOfMessage(w.text, model).point.value_or(Vec3::Constant(1e9)).isApprox(p, 1e-5), true);
    EXPECT_TRUE(locatedOperationWarnings(model, ev, ev.operations.size()).empty());
}

TEST(MessagePlace, AWarningFramesASphereOfAFewLocalEdgesAroundItsPoint) {
    const Model model = parseModel(kCoarsePlate, "pin.json");
    const Evaluation ev = evaluateModel(model);
    const std::vector<LocatedWarning> located = locatedOperationWarnings(model, ev);
    ASSERT_FALSE(located.empty());
    const auto frame = frameOfPlace(located[0].place, ev);
    ASSERT_TRUE(frame.has_value());
    EXPECT_EQ(frame->center, *located[0].place.point);
    // A few of the plate's local edges (the sliver is in a coarse mesh): less than the model.
    EXPECT_GT(frame->radius, 0.01);
    EXPECT_LT(frame->radius, 0.5 * std::sqrt(32.0));
}

TEST(MessagePlace, AnErrorsPlaceIsReadFromItsPointAndSurfaces) {
    const Model model = parseModel(kCoarsePlate, "pin.json");
    const MessagePlace place = placeOfMessage(
        "pin.json: operations[1]: surface \"plate\" (intersected with \"pin\"): the re-meshed band "
        "folds over near (0.5, -1.25, 0) (a face turned against the surface normal)",
        model);
    ASSERT_TRUE(place.point.has_value());
    EXPECT_EQ(*place.point, Vec3(0.5, -1.25, 0));
    EXPECT_EQ(place.surfaces, (std::vector<std::string>{"plate", "pin"}));
    EXPECT_TRUE(placeOfMessage("something with no place", model).empty());
    // A path alone names the operation's surfaces.
    EXPECT_EQ(placeOfMessage("pin.json: operations[0]: no region there", model).surfaces,
              (std::vector<std::string>{"pin"}));
}

TEST(MessagePlace, APlaceWithoutAPointFramesItsSurface) {
    const Model model = parseModel(kCoarsePlate, "pin.json");
    const Evaluation ev = evaluateModel(model);
    const auto frame = frameOfPlace(MessagePlace{std::nullopt, {"plate"}}, ev);
    ASSERT_TRUE(frame.has_value());
    EXPECT_NEAR(frame->center.x(), 0.0, 1e-9);
    EXPECT_NEAR(frame->center.y(), 0.0, 1e-9);
    EXPECT_NEAR(frame->radius, 0.5 * std::sqrt(32.0), 1e-9);
    EXPECT_FALSE(frameOfPlace(MessagePlace{std::nullopt, {"nothing"}}, ev).has_value());
}

// Two squares of two triangles each, the second square sharing the first's diagonal edge with a
// third face: an edge of three faces, whose warning keeps its place (the edge's midpoint).
TEST(MessagePlace, AnImportWarningKeepsThePlaceOfItsDefect) {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / "shellforge_message_place";
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "fin.obj") << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 1 1 1\n"
                                      "f 1 2 3\nf 1 3 4\nf 1 3 5\n";
    std::ofstream(dir / "fin.json") << R"({"shellforge": 1, "surfaces": {"fin": {"type": "mesh", "file": "fin.obj"}}})";
    EvaluateOptions options;
    options.fileName = (dir / "fin.json").string();
    const Evaluation ev = evaluateModel(readModelFile(options.fileName), options);
    const std::vector<std::string> texts = importWarnings(ev);
    const std::vector<LocatedWarning> located = locatedImportWarnings(ev);
    ASSERT_EQ(located.size(), texts.size());
    bool found = false;
    for (std::size_t i = 0; i < texts.size(); ++i) {
        EXPECT_EQ(located[i].text, texts[i]);
        EXPECT_EQ(located[i].place.surfaces, std::vector<std::string>{"fin"});
        if (texts[i].find("shared by more than two faces") == std::string::npos) continue;
        found = true;
        ASSERT_TRUE(located[i].place.point.has_value()) << texts[i];
        EXPECT_TRUE(located[i].place.point->isApprox(Vec3(0.5, 0.5, 0))) << located[i].place.point->transpose();
    }
    EXPECT_TRUE(found) << "no non-manifold edge warning";
    std::filesystem::remove_all(dir);
}

TEST(MessagePlace, TheBoundsOfACurveOnlyModelAreItsCurves) {
    const Model model = parseModel(R"({"shellforge": 1, "curves": {
          "a": {"type": "line", "points": [[0,0,0], [2,0,0]], "segments": 4},
          "b": {"type": "line", "points": [[0,0,0], [0,3,1]], "segments": 4}}})", "curves.json");
    const Evaluation ev = evaluateModel(model);
    Vec3 lo, hi;
    ASSERT_TRUE(evaluationBounds(ev, lo, hi));
    EXPECT_TRUE(lo.isApprox(Vec3(0, 0, 0)));
    EXPECT_TRUE(hi.isApprox(Vec3(2, 3, 1)));
    EXPECT_FALSE(evaluationBounds(Evaluation{}, lo, hi));
}

}  // namespace
}  // namespace shellforge
