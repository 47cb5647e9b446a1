#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "facet_shapes.h"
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

namespace shellforge {
namespace {

// Every handle of the two half-edge meshes: the direct linking must give add_face's mesh.
void expectSameConnectivity(const FacetMesh& facets, const std::string& what) {
    FacetShellOptions slow;
    slow.directLinking = false;
    const FacetShell a = buildFacetShell(facets), b = buildFacetShell(facets, slow);
    const TriMesh &ma = a.mesh.mesh(), &mb = b.mesh.mesh();
    ASSERT_EQ(ma.n_vertices(), mb.n_vertices()) << what;
    ASSERT_EQ(ma.n_edges(), mb.n_edges()) << what;
    ASSERT_EQ(ma.n_faces(), mb.n_faces()) << what;
    EXPECT_EQ(a.verticesDuplicated, b.verticesDuplicated) << what;
    int differences = 0;
    for (auto h : mb.halfedges()) {
        differences += ma.to_vertex_handle(h) != mb.to_vertex_handle(h);
        differences += ma.next_halfedge_handle(h) != mb.next_halfedge_handle(h);
        differences += ma.prev_halfedge_handle(h) != mb.prev_halfedge_handle(h);
        differences += ma.face_handle(h) != mb.face_handle(h);
    }
    for (auto v : mb.vertices()) {
        differences += ma.halfedge_handle(v) != mb.halfedge_handle(v);
        differences += ma.point(v) != mb.point(v);
    }
    for (auto f : mb.faces()) {
        differences += ma.halfedge_handle(f) != mb.halfedge_handle(f);
        differences += a.mesh.faceRegion(f) != b.mesh.faceRegion(f);
    }
    for (auto e : mb.edges()) differences += a.mesh.edgeFlags(e) != b.mesh.edgeFlags(e);
    EXPECT_EQ(differences, 0) << what;
    EXPECT_EQ(a.mesh.regions().size(), b.mesh.regions().size()) << what;
}

// The triangles in a scrambled order (a fixed permutation), so that add_face meets open fans
// that join later.
FacetMesh scrambled(FacetMesh m) {
    std::vector<std::array<int, 3>> t;
    const std::size_t n = m.triangles.size();
    for (std::size_t i = 0; i < n; ++i) t.push_back(m.triangles[(i * 7919 + 13) % n]);
    if (std::gcd(n, std::size_t(7919)) == 1) m.triangles = t;
    return m;
}

TEST(FacetShell, DirectLinkingGivesAddFacesMesh) {
    expectSameConnectivity(unitCube(), "cube");
    const FacetMesh sphere = testing::icosphere(Vec3(0, 0, 0), 1.0, 3);
    expectSameConnectivity(sphere, "icosphere");
    expectSameConnectivity(scrambled(sphere), "icosphere scrambled");
    expectSameConnectivity(testing::torus(Vec3(0, 0, 0), 2.0, 0.5, 24, 12), "torus");
    // Open: a sphere with holes (border loops), in order and scrambled.
    FacetMesh holed = sphere;
    for (std::size_t t = holed.triangles.size(); t-- > 0;)
        if (t % 37 == 0 || t % 53 == 1) holed.triangles.erase(holed.triangles.begin() + long(t));
    expectSameConnectivity(holed, "holed sphere");
    expectSameConnectivity(scrambled(holed), "holed sphere scrambled");
    // Two cubes sharing a corner (a vertex with two fans) and a fin (an edge of three
    // triangles): not linked directly, add_face's mesh with its duplicated corners.
    FacetMesh two = unitCube();
    const FacetMesh other = testing::box(Vec3(1, 1, 1), Vec3(2, 2, 2));
    for (const auto& p : other.points) two.points.push_back(p);
    for (auto t : other.triangles) {
        for (int& v : t) v += 8;
        two.triangles.push_back(t);
    }
    // Weld the shared corner (1, 1, 1): point 7 of the first cube.
    for (auto& t : two.triangles)
        for (int& v : t)
            if (v >= 8 && two.points[std::size_t(v)] == Vec3(1, 1, 1)) v = 7;
    expectSameConnectivity(two, "cubes touching at a corner");
    FacetMesh fin = unitCube();
    fin.points.emplace_back(0.5, -1.0, 0.0);
    fin.triangles.push_back({0, 1, 8});
    expectSameConnectivity(fin, "a fin on an edge");
    const FacetShell fast = buildFacetShell(fin);
    EXPECT_GT(fast.verticesDuplicated, 0u);
}

}  // namespace
}  // namespace shellforge
