// mesh/mesh_centre.h: the point a new attractor is placed at is on the mesh, also when the
// middle of the surface's parameter square is in a hole.
#include <gtest/gtest.h>

#include <cmath>

#include "mesh/mesh_centre.h"
#include "model/document.h"

using namespace shellforge;

namespace {

// A unit plate with a square hole [0.4, 0.6]^2 at its middle, and one without.
const char* kPlates = R"({"shellforge": 1,
  "curves": {"hole": {"type": "polyline", "points": [[0.4, 0.4, 0], [0.6, 0.4, 0], [0.6, 0.6, 0], [0.4, 0.6, 0], [0.4, 0.4, 0]]}},
  "surfaces": {
    "holed": {"type": "plane", "origin": [0, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0],
              "mesh": {"type": "frontal", "size": 0.1}, "trim": {"holes": [["hole"]]}},
    "plain": {"type": "plane", "origin": [2, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0], "segments": [7, 5]}}})";

bool isVertexOf(const ShellMesh& mesh, const Vec3& p) {
    for (auto v : mesh.mesh().vertices())
        if (mesh.position(v) == p) return true;
    return false;
}

}  // namespace

TEST(MeshCentre, APlateWithAHoleAtItsMiddleGetsAPointOnTheHolesRim) {
    const Evaluation ev = evaluateModel(parseModel(kPlates, "plates.json"));
    const EvaluatedSurface& holed = *ev.findSurface("holed");
    // The middle of the parameter square is in the hole: no face there.
    double distance = 0.0;
    holed.mesh.nearestFace(holed.surface->point(0.5, 0.5), &distance);
    EXPECT_GT(distance, 0.09);

    const auto centroid = areaCentroid(holed.mesh);
    ASSERT_TRUE(centroid);
    // The domain is symmetric about (0.5, 0.5); the mesh covers it exactly (straight edges).
    EXPECT_NEAR((*centroid - Vec3(0.5, 0.5, 0)).norm(), 0.0, 1e-12);
    const auto p = vertexNearestAreaCentroid(holed.mesh);
    ASSERT_TRUE(p);
    EXPECT_TRUE(isVertexOf(holed.mesh, *p));
    // On the rim: at least the hole's half width from the middle, at most its half diagonal.
    const Vec3 d = *p - Vec3(0.5, 0.5, 0);
    EXPECT_GE(std::max(std::abs(d.x()), std::abs(d.y())), 0.1 - 1e-12);
    EXPECT_LE(d.norm(), 0.1 * std::sqrt(2.0) + 1e-12);
    EXPECT_EQ(p->z(), 0.0);
    holed.mesh.nearestFace(*p, &distance);
    EXPECT_LE(distance, 1e-12);
}

TEST(MeshCentre, APlainPlateGetsTheVertexNearestItsMiddle) {
    const Evaluation ev = evaluateModel(parseModel(kPlates, "plates.json"));
    const ShellMesh& mesh = ev.findSurface("plain")->mesh;
    const auto centroid = areaCentroid(mesh);
    ASSERT_TRUE(centroid);
    EXPECT_NEAR((*centroid - Vec3(2.5, 0.5, 0)).norm(), 0.0, 1e-12);
    // A 7 x 5 grid: the middle is the centre of cell (3, 2); its four corners are equally near,
    // the first (lowest index) wins, and it is one of them.
    const auto p = vertexNearestAreaCentroid(mesh);
    ASSERT_TRUE(p);
    EXPECT_TRUE(isVertexOf(mesh, *p));
    EXPECT_NEAR((*p - Vec3(2.5, 0.5, 0)).norm(), std::hypot(0.5 / 7, 0.5 / 5), 1e-12);
}

TEST(MeshCentre, AMeshWithNoKeptFaceHasNoCentre) {
    const ShellMesh empty;
    EXPECT_FALSE(areaCentroid(empty));
    EXPECT_FALSE(vertexNearestAreaCentroid(empty));
    // Every region removed: nothing to stand on either.
    Evaluation ev = evaluateModel(parseModel(kPlates, "plates.json"));
    ShellMesh mesh = ev.findSurface("plain")->mesh;
    for (auto& r : mesh.regions()) r.removed = true;
    EXPECT_FALSE(vertexNearestAreaCentroid(mesh));
}
