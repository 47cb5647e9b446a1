// RenderScene from evaluated models, without a display: the arrays match the ShellMesh
// (vertices, kept faces, face ids, alphas), normals are the surface's and agree with the
// winding, curves are chained into polylines, and the (u,v) mesh has no face across a seam.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "analysis_overlay.h"
#include "camera.h"
#include "colors.h"
#include "model/analysis.h"
#include "mesh/facet_shell.h"
#include "mesh/shell_mesh.h"
#include "model/document.h"
#include "model/model.h"
#include "render_scene.h"

using shellforge::Evaluation;
using shellforge::LineKind;
using shellforge::RenderScene;
using shellforge::RenderSurface;

namespace {

Evaluation evaluateText(const std::string& json) {
    return shellforge::evaluateModel(shellforge::parseModel(json, "test.json"));
}

const char* kCylinder = R"({
  "shellforge": 1,
  "surfaces": {
    "main": {"type": "cylinder", "center": [0, 0, -2], "axis": [0, 0, 1], "radius": 1,
             "height": 4, "segments": [12, 4]}
  }
})";

glm::dvec3 position(const RenderSurface& s, std::size_t v) {
    return {s.positions[3 * v], s.positions[3 * v + 1], s.positions[3 * v + 2]};
}

glm::dvec3 normal(const RenderSurface& s, std::size_t v) {
    return {s.normals[3 * v], s.normals[3 * v + 1], s.normals[3 * v + 2]};
}

}  // namespace

TEST(RenderScene, CylinderArraysMatchTheMesh) {
    const Evaluation evaluation = evaluateText(kCylinder);
    const RenderScene scene = shellforge::buildRenderScene(evaluation);
    ASSERT_EQ(scene.surfaces.size(), 1u);
    const RenderSurface& s = scene.surfaces[0];
    const shellforge::ShellMesh& mesh = evaluation.surfaces[0].mesh;
    EXPECT_EQ(s.name, "main");
    EXPECT_EQ(s.vertexCount(), mesh.mesh().n_vertices());
    EXPECT_EQ(s.triangleCount(), mesh.mesh().n_faces());
    EXPECT_EQ(s.normals.size(), s.positions.size());
    EXPECT_EQ(s.uvs.size(), 2 * s.vertexCount());
    ASSERT_EQ(s.faceIds.size(), s.triangleCount());
    ASSERT_EQ(s.faceAlphas.size(), s.triangleCount());
    ASSERT_EQ(s.faceRegions.size(), s.triangleCount());
    EXPECT_EQ(s.regionCount, 1);
    for (std::size_t t = 0; t < s.triangleCount(); ++t) {
        const auto f = mesh.mesh().face_handle(int(s.faceIds[t]));
        EXPECT_NEAR(s.faceAlphas[t], mesh.faceAlpha(f), 1e-6);
        EXPECT_EQ(s.faceRegions[t], mesh.faceRegion(f));
        // The triangle's vertices are the face's.
        std::set<std::uint32_t> expected,
            actual(s.indices.begin() + 3 * long(t), s.indices.begin() + 3 * long(t) + 3);
        for (auto v : mesh.mesh().fv_range(f)) expected.insert(std::uint32_t(v.idx()));
        EXPECT_EQ(actual, expected);
    }
    // Box of a radius-1 cylinder from z = -2 to 2 (the polygon touches the circle at u = 0).
    EXPECT_NEAR(s.boxMax.x, 1.0, 1e-6);
    EXPECT_NEAR(s.boxMin.z, -2.0, 1e-6);
    EXPECT_NEAR(s.boxMax.z, 2.0, 1e-6);
    EXPECT_EQ(scene.boxMin, s.boxMin);
    EXPECT_EQ(scene.boxMax, s.boxMax);
}

TEST(RenderScene, NormalsAreTheSurfacesAndAgreeWithTheWinding) {
    const RenderScene scene = shellforge::buildRenderScene(evaluateText(kCylinder));
    const RenderSurface& s = scene.surfaces[0];
    for (std::size_t v = 0; v < s.vertexCount(); ++v) {
        const glm::dvec3 p = position(s, v), n = normal(s, v);
        EXPECT_NEAR(glm::length(n), 1.0, 1e-6);
        // Exact: radial, not the average of the facets (which would still be radial here, but
        // not unit before normalization, and differ at the rims).
        const glm::dvec3 radial = glm::normalize(glm::dvec3(p.x, p.y, 0.0));
        EXPECT_NEAR(glm::dot(n, radial), 1.0, 1e-6) << "vertex " << v;
    }
    for (std::size_t t = 0; t < s.triangleCount(); ++t) {
        const glm::dvec3 a = position(s, s.indices[3 * t]), b = position(s, s.indices[3 * t + 1]),
                         c = position(s, s.indices[3 * t + 2]);
        const glm::dvec3 faceNormal = glm::cross(b - a, c - a);
        EXPECT_GT(glm::dot(faceNormal, normal(s, s.indices[3 * t])), 0.0) << "triangle " << t;
    }
}

TEST(RenderScene, BoundaryCirclesAreClosedPolylines) {
    const RenderScene scene = shellforge::buildRenderScene(evaluateText(kCylinder));
    const RenderSurface& s = scene.surfaces[0];
    EXPECT_EQ(s.trimming.polylineCount(), 0u);
    ASSERT_EQ(s.boundary.polylineCount(), 2u);
    for (std::size_t k = 0; k < 2; ++k) {
        const std::uint32_t first = s.boundary.starts[k], end = s.boundary.starts[k + 1];
        EXPECT_EQ(end - first, 13u);  // 12 segments, the start repeated at the end
        EXPECT_EQ(s.boundary.vertexIds[first], s.boundary.vertexIds[end - 1]);
        const float z = s.boundary.positions[3 * first + 2];
        EXPECT_TRUE(std::abs(z - 2.0f) < 1e-6f || std::abs(z + 2.0f) < 1e-6f);
        for (std::uint32_t i = first; i < end; ++i) {
            EXPECT_FLOAT_EQ(s.boundary.positions[3 * i + 2], z);
        }
        // (u, v) continuous along the loop: one full turn in u.
        const float du = s.boundary.uvs[2 * (end - 1)] - s.boundary.uvs[2 * first];
        EXPECT_NEAR(std::abs(du), 1.0f, 1e-6f);
    }
}

TEST(RenderScene, ParameterMeshHasNoTriangleAcrossTheSeam) {
    const RenderScene scene = shellforge::buildRenderScene(evaluateText(kCylinder));
    const RenderSurface& s = scene.surfaces[0];
    ASSERT_EQ(s.uvIndices.size(), s.indices.size());
    EXPECT_GT(s.uvPoints.size(), 2 * s.vertexCount());  // seam copies were added
    for (std::size_t t = 0; t < s.triangleCount(); ++t) {
        float lo = 1e9f, hi = -1e9f;
        for (int k = 0; k < 3; ++k) {
            const float u = s.uvPoints[2 * s.uvIndices[3 * t + std::size_t(k)]];
            lo = std::min(lo, u);
            hi = std::max(hi, u);
        }
        EXPECT_LT(hi - lo, 0.2f) << "triangle " << t;
    }
    EXPECT_NEAR(s.uvMin.x, 0.0, 1e-6);
    EXPECT_NEAR(s.uvMax.x, 1.0, 1e-6);
    EXPECT_NEAR(s.uvMin.y, 0.0, 1e-6);
    EXPECT_NEAR(s.uvMax.y, 1.0, 1e-6);
}

TEST(RenderScene, RemovedRegionsAreLeftOut) {
    const Evaluation evaluation = evaluateText(R"({
      "shellforge": 1,
      "surfaces": {
        "kept": {"type": "plane", "origin": [0, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0],
                 "segments": [3, 3]},
        "gone": {"type": "plane", "origin": [5, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0],
                 "segments": [3, 3]}
      },
      "operations": [{"op": "remove_region", "surface": "gone", "near": [5.5, 0.5, 0]}]
    })");
    const RenderScene scene = shellforge::buildRenderScene(evaluation);
    ASSERT_EQ(scene.surfaces.size(), 2u);
    EXPECT_EQ(scene.surfaces[0].triangleCount(), 18u);
    EXPECT_EQ(scene.surfaces[1].triangleCount(), 0u);
    EXPECT_EQ(scene.surfaces[1].boundary.polylineCount(), 0u);
    EXPECT_EQ(scene.surfaces[1].vertexCount(), 16u);  // vertices stay, numbering unchanged
    // The removed surface adds nothing to the box.
    EXPECT_NEAR(scene.boxMax.x, 1.0, 1e-9);
    // A plane's boundary: one closed loop of 12 edges.
    ASSERT_EQ(scene.surfaces[0].boundary.polylineCount(), 1u);
    EXPECT_EQ(scene.surfaces[0].boundary.pointCount(), 13u);
}

TEST(RenderScene, PlatformExampleBuildsEverySurface) {
    const Evaluation evaluation = shellforge::evaluateModel(
        shellforge::readModelFile(SHELLFORGE_SOURCE_DIR "/resources/examples/platform.json"));
    const RenderScene scene = shellforge::buildRenderScene(evaluation);
    ASSERT_EQ(scene.surfaces.size(), evaluation.surfaces.size());
    std::size_t triangles = 0;
    for (std::size_t i = 0; i < scene.surfaces.size(); ++i) {
        const RenderSurface& s = scene.surfaces[i];
        EXPECT_EQ(s.name, evaluation.surfaces[i].name);
        EXPECT_GT(s.triangleCount(), 0u);
        // Outlined: the braces and columns keep no mesh boundary, only trimming curves.
        EXPECT_GT(s.boundary.polylineCount() + s.trimming.polylineCount(), 0u);
        triangles += s.triangleCount();
        for (int k = 0; k < 3; ++k) {
            EXPECT_LE(scene.boxMin[k], s.boxMin[k]);
            EXPECT_GE(scene.boxMax[k], s.boxMax[k]);
        }
    }
    EXPECT_EQ(scene.triangleCount(), triangles);
    EXPECT_FALSE(scene.empty());
}

TEST(RenderScene, NearestLineFindsTheBoundaryUnderTheCursor) {
    const RenderScene scene = shellforge::buildRenderScene(evaluateText(kCylinder));
    shellforge::Camera camera;
    camera.setViewport(640, 480);
    camera.setStandardView(shellforge::StandardView::Front);
    camera.fit(scene.boxMin, scene.boxMax);
    // The top rim's point facing the camera, at (0, -1, 2).
    const shellforge::ScreenPoint rim = camera.project({0.0, -1.0, 2.0});
    const auto hit = shellforge::nearestLine(camera, rim.pixel + glm::dvec2(0.0, 2.0), scene, 6.0);
    ASSERT_TRUE(hit.has_value());
    EXPECT_EQ(hit->surface, 0);
    EXPECT_EQ(hit->kind, LineKind::Boundary);
    EXPECT_LE(hit->distancePx, 2.5);
    EXPECT_NEAR(hit->world.z, 2.0, 1e-6);
    EXPECT_FALSE(shellforge::nearestLine(camera, {320.0, 240.0}, scene, 6.0).has_value());
}

// An extruded boss on a plane: its wall vertices are off the surface (NaN uv), so their
// normals come from their faces, not from the plane (which would give every one of them +z
// and shade the wall flat and dark).
TEST(RenderScene, VerticesOffTheSurfaceTakeTheirFacesNormals) {
    const RenderScene scene = shellforge::buildRenderScene(evaluateText(R"({
  "shellforge": 1,
  "surfaces": {"deck": {"type": "plane", "origin": [-2, -2, 0], "u": [4, 0, 0], "v": [0, 4, 0],
                        "segments": [24, 24]}},
  "operations": [{"op": "extrude", "surface": "deck",
    "base": [[1, 0, 0], [0.7071, 0.7071, 0], [0, 1, 0], [-0.7071, 0.7071, 0], [-1, 0, 0],
             [-0.7071, -0.7071, 0], [0, -1, 0], [0.7071, -0.7071, 0]],
    "profile": {"points": [[-1, 0, 0], [-1, 0, 1], [1, 0, 1], [1, 0, 0]]}}]
})"));
    const RenderSurface& s = scene.surfaces[0];
    // Only vertices of drawn triangles: the optimizer's collapses leave deleted vertices in
    // the numbering.
    std::set<std::size_t> used(s.indices.begin(), s.indices.end());
    int wall = 0;
    for (std::size_t v : used) {
        const glm::dvec3 p = position(s, v), n = normal(s, v);
        if (p.z < 0.1 || p.z > 0.9) continue;  // the deck, the rims and the top
        ++wall;
        EXPECT_NEAR(glm::length(n), 1.0, 1e-6);
        // Roughly radial, outwards.
        EXPECT_GT(glm::dot(n, glm::normalize(glm::dvec3(p.x, p.y, 0.0))), 0.8) << "vertex " << v;
    }
    EXPECT_GT(wall, 8);
}

// The analysis overlay matches a picture's faces to the scene's kept triangles by face index,
// scales pressures by the largest, and spans the water plane over the scene's box.
TEST(AnalysisOverlay, PressuresLandOnTheTrianglesOfTheirFaces) {
    const Evaluation ev = evaluateText(kCylinder);
    const RenderScene scene = shellforge::buildRenderScene(ev);
    const RenderSurface& surface = scene.surfaces.at(0);
    ASSERT_GT(surface.triangleCount(), 3u);
    shellforge::AnalysisPicture picture;
    picture.supportPoints = {{shellforge::Vec3(1, 0, -2), shellforge::Vec3(0, 1, -2)}, {shellforge::Vec3(1, 0, 2)}};
    const int faceA = int(surface.faceIds[1]), faceB = int(surface.faceIds[2]);
    picture.pressures = {{0, faceA, 50.0}, {0, faceB, -200.0}, {0, 1 << 30, 7.0}, {3, 0, 1.0}};
    picture.waterLevels = {0.5};
    const shellforge::AnalysisOverlay overlay = shellforge::buildAnalysisOverlay(picture, scene);
    EXPECT_EQ(overlay.supportPoints.size(), 3u);
    EXPECT_EQ(overlay.maxPressure, 200.0);
    ASSERT_EQ(overlay.pressures.size(), 1u);
    ASSERT_EQ(overlay.pressures[0].size(), surface.triangleCount());
    EXPECT_FLOAT_EQ(overlay.pressures[0][1], 0.25f);
    EXPECT_FLOAT_EQ(overlay.pressures[0][2], -1.0f);
    EXPECT_EQ(overlay.pressedTriangles(0), 2u);  // a face the scene lacks, a surface it lacks: skipped
    ASSERT_EQ(overlay.waterPlanes.size(), 1u);
    for (const glm::dvec3& corner : overlay.waterPlanes[0]) {
        EXPECT_EQ(corner.z, 0.5);
        EXPECT_GT(std::abs(corner.x), 1.0);  // beyond the cylinder's radius
    }
    EXPECT_TRUE(shellforge::buildAnalysisOverlay(shellforge::AnalysisPicture{}, scene).empty());
}

TEST(AnalysisOverlay, PressureColoursDiverge) {
    const shellforge::Rgb zero = shellforge::pressureColor(0.0f), high = shellforge::pressureColor(1.0f);
    const shellforge::Rgb low = shellforge::pressureColor(-1.0f), half = shellforge::pressureColor(0.5f);
    EXPECT_EQ(zero.r, shellforge::kPressureZero.r);
    EXPECT_EQ(high.r, shellforge::kPressurePositive.r);
    EXPECT_EQ(low.b, shellforge::kPressureNegative.b);
    EXPECT_FLOAT_EQ(half.g, 0.5f * (shellforge::kPressureZero.g + shellforge::kPressurePositive.g));
    EXPECT_EQ(shellforge::pressureColor(4.0f).r, high.r);  // clamped
}

namespace {

// The unit cube as 12 outward triangles over its 8 corners, a faceted surface's evaluation.
shellforge::EvaluatedSurface facetedCube() {
    shellforge::FacetMesh cube;
    for (int i = 0; i < 8; ++i) cube.points.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
    cube.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                      {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    shellforge::EvaluatedSurface s;
    s.name = "cube";
    s.mesh = shellforge::buildFacetShell(cube).mesh;
    return s;
}

}  // namespace

TEST(RenderScene, FacetedCubeIsFlatShadedWithTwelveSharpEdges) {
    const RenderSurface s = shellforge::buildRenderSurface(facetedCube());
    ASSERT_EQ(s.triangleCount(), 12u);
    // Every corner of a cube is on three faces of different planes: three drawn vertices.
    EXPECT_EQ(s.vertexCount(), 24u);
    EXPECT_EQ(s.normals.size(), s.positions.size());
    EXPECT_EQ(s.uvs.size(), 2 * s.vertexCount());
    for (std::size_t t = 0; t < s.triangleCount(); ++t) {
        const glm::dvec3 a = position(s, s.indices[3 * t]), b = position(s, s.indices[3 * t + 1]),
                         c = position(s, s.indices[3 * t + 2]);
        const glm::dvec3 face = glm::normalize(glm::cross(b - a, c - a));
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(glm::dot(normal(s, s.indices[3 * t + std::size_t(k)]), face), 1.0, 1e-6) << "triangle " << t;
    }
    // The twelve cube edges, each one mesh edge; the face diagonals are not sharp.
    EXPECT_EQ(s.sharp.polylineCount(), 12u);
    EXPECT_EQ(s.sharp.pointCount(), 24u);
    EXPECT_EQ(s.boundary.polylineCount(), 0u);
}

TEST(RenderScene, ShallowFoldOfAFacetedSurfaceStaysSmooth) {
    // Two triangles meeting at 10 degrees: under the sharp angle, one shared normal.
    shellforge::FacetMesh fold;
    const double z = std::tan(10.0 * M_PI / 180.0);
    fold.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, z}};
    fold.triangles = {{0, 1, 2}, {1, 3, 2}};
    shellforge::EvaluatedSurface surface;
    surface.mesh = shellforge::buildFacetShell(fold).mesh;
    const RenderSurface s = shellforge::buildRenderSurface(surface);
    EXPECT_EQ(s.vertexCount(), 4u);
    EXPECT_EQ(s.sharp.polylineCount(), 0u);
    EXPECT_EQ(s.boundary.polylineCount(), 1u);  // the open border, drawn as a boundary
}

TEST(RenderScene, ExactSurfacesHaveNoSharpEdges) {
    const RenderScene scene = shellforge::buildRenderScene(evaluateText(kCylinder));
    EXPECT_EQ(scene.surfaces[0].sharp.polylineCount(), 0u);
    EXPECT_EQ(scene.surfaces[0].vertexCount(), scene.surfaces[0].positions.size() / 3);
}
