#include <gtest/gtest.h>

#include <cmath>

#include "mesh/facet_shell.h"

namespace shellforge {
namespace {

// A unit cube: 8 corners, 12 triangles counter-clockwise from outside.
FacetMesh unitCube() {
    FacetMesh c;
    for (int i = 0; i < 8; ++i) c.points.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
    c.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                   {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    return c;
}

int flaggedEdges(const ShellMesh& s, std::uint8_t flag) {
    int n = 0;
    for (auto e : s.mesh().edges()) n += (s.edgeFlags(e) & flag) ? 1 : 0;
    return n;
}

TEST(FacetShell, ClosedCubeIsOneRegionWithoutBoundaryAndNoParameters) {
    const FacetShell shell = buildFacetShell(unitCube());
    EXPECT_EQ(shell.mesh.faceCount(), 12u);
    EXPECT_EQ(shell.mesh.vertexCount(), 8u);
    EXPECT_EQ(shell.verticesDuplicated, 0u);
    EXPECT_EQ(flaggedEdges(shell.mesh, EdgeOnBoundary), 0);
    ASSERT_EQ(shell.mesh.regions().size(), 1u);
    for (auto v : shell.mesh.mesh().vertices()) EXPECT_TRUE(std::isnan(shell.mesh.uv(v).x()));
    // Faces keep the triangles' order and corners.
    const auto f = shell.mesh.mesh().face_handle(4);
    std::vector<int> corners;
    for (auto v : shell.mesh.mesh().fv_range(f)) corners.push_back(v.idx());
    EXPECT_EQ(corners, (std::vector<int>{0, 1, 4}));
    // The face index is live: the nearest face to a point above the top is a top triangle.
    const auto top = shell.mesh.nearestFace(Vec3(0.3, 0.3, 1.5));
    EXPECT_TRUE(top.idx() == 2 || top.idx() == 3);
}

TEST(FacetShell, TrimmingLoopSplitsRegionsAndOpenBordersAreBoundary) {
    FacetMesh cube = unitCube();
    // The loop round the top face (z = 1): top corners 4 5 7 6.
    const std::vector<std::array<int, 2>> loop = {{4, 5}, {5, 7}, {7, 6}, {6, 4}};
    FacetShellOptions options;
    options.trimmingEdges = &loop;
    const FacetShell trimmed = buildFacetShell(cube, options);
    EXPECT_EQ(flaggedEdges(trimmed.mesh, EdgeOnTrimming), 4);
    EXPECT_EQ(trimmed.mesh.regions().size(), 2u);
    EXPECT_NE(trimmed.mesh.faceRegion(trimmed.mesh.mesh().face_handle(2)),
              trimmed.mesh.faceRegion(trimmed.mesh.mesh().face_handle(0)));

    // An open box (top removed): the four top edges are the border.
    cube.triangles.erase(cube.triangles.begin() + 2, cube.triangles.begin() + 4);
    const FacetShell open = buildFacetShell(cube);
    EXPECT_EQ(flaggedEdges(open.mesh, EdgeOnBoundary), 4);
}

TEST(FacetShell, TriangleAtANonManifoldEdgeIsKeptDetached) {
    FacetMesh fin;
    fin.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
    fin.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};  // three faces on edge 0-1
    const FacetShell shell = buildFacetShell(fin);
    EXPECT_EQ(shell.mesh.faceCount(), 3u);
    EXPECT_EQ(shell.verticesDuplicated, 3u);
    const FacetMesh back = keptFacets(shell.mesh);
    EXPECT_EQ(back.triangles.size(), 3u);
}

TEST(FacetShell, GivenRegionsAndKeptFacetsSkipRemovedOnes) {
    const FacetMesh cube = unitCube();
    std::vector<int> region(12, 0);
    region[2] = region[3] = 1;
    FacetShellOptions options;
    options.triangleRegion = &region;
    FacetShell shell = buildFacetShell(cube, options);
    ASSERT_EQ(shell.mesh.regions().size(), 2u);
    shell.mesh.regions()[1].removed = true;
    std::vector<int> keptRegion;
    const FacetMesh kept = keptFacets(shell.mesh, &keptRegion);
    EXPECT_EQ(kept.triangles.size(), 10u);
    EXPECT_EQ(kept.points.size(), 8u);
    for (int r : keptRegion) EXPECT_EQ(r, 0);
    EXPECT_THROW(buildFacetShell(FacetMesh{{{0, 0, 0}, {1, 0, 0}}, {{0, 1, 1}}}), std::invalid_argument);
}

}  // namespace
}  // namespace shellforge
