#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "mesh/frontal_surface.h"
#include "mesh/internal/add_triangles.h"

namespace shellforge {
namespace {

using mesh_handles::EH;
using mesh_handles::FH;
using mesh_handles::HH;
using mesh_handles::VH;

TriMesh withVertices(std::size_t count) {
    TriMesh mesh;
    for (std::size_t v = 0; v < count; ++v) mesh.add_vertex(TriMesh::Point(double(v), 0.0, 0.0));
    return mesh;
}

// The faces added one add_face call each, stopping at the first refused: its index, or the count.
std::size_t addOneByOne(TriMesh& mesh, const std::vector<std::array<int, 3>>& faces) {
    for (std::size_t k = 0; k < faces.size(); ++k)
        if (!mesh.add_face(VH(faces[k][0]), VH(faces[k][1]), VH(faces[k][2])).is_valid()) return k;
    return faces.size();
}

// Every handle the kernel stores, compared.
void expectSameConnectivity(const TriMesh& a, const TriMesh& b) {
    ASSERT_EQ(a.n_vertices(), b.n_vertices());
    ASSERT_EQ(a.n_edges(), b.n_edges());
    ASSERT_EQ(a.n_faces(), b.n_faces());
    for (std::size_t v = 0; v < a.n_vertices(); ++v)
        ASSERT_EQ(a.halfedge_handle(VH(int(v))), b.halfedge_handle(VH(int(v)))) << "vertex " << v;
    for (std::size_t f = 0; f < a.n_faces(); ++f)
        ASSERT_EQ(a.halfedge_handle(FH(int(f))), b.halfedge_handle(FH(int(f)))) << "face " << f;
    for (std::size_t h = 0; h < a.n_halfedges(); ++h) {
        const HH hh{int(h)};
        ASSERT_EQ(a.to_vertex_handle(hh), b.to_vertex_handle(hh)) << "halfedge " << h;
        ASSERT_EQ(a.face_handle(hh), b.face_handle(hh)) << "halfedge " << h;
        ASSERT_EQ(a.next_halfedge_handle(hh), b.next_halfedge_handle(hh)) << "halfedge " << h;
        ASSERT_EQ(a.prev_halfedge_handle(hh), b.prev_halfedge_handle(hh)) << "halfedge " << h;
    }
}

void expectLikeAddFace(std::size_t vertexCount, const std::vector<std::array<int, 3>>& faces) {
    TriMesh expected = withVertices(vertexCount), actual = withVertices(vertexCount);
    const std::size_t added = addOneByOne(expected, faces);
    ASSERT_EQ(added, faces.size());
    ASSERT_EQ(internal::addTriangles(actual, faces), faces.size());
    expectSameConnectivity(expected, actual);
}

std::vector<std::array<int, 3>> facesOf(const ShellMesh& shell) {
    std::vector<std::array<int, 3>> faces;
    for (auto f : shell.mesh().faces()) {
        std::array<int, 3> v{};
        std::size_t i = 0;
        for (auto fv : shell.mesh().fv_range(f)) v[i++] = fv.idx();
        faces.push_back(v);
    }
    return faces;
}

// An n x n grid of quads split into triangles, vertices row by row.
std::vector<std::array<int, 3>> gridFaces(int n) {
    std::vector<std::array<int, 3>> faces;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const int a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
            faces.push_back({a, b, c});
            faces.push_back({a, c, d});
        }
    return faces;
}

TEST(AddTriangles, FrontalMeshesAsAddFaceBuildsThem) {
    SizeFieldSpec spec;
    spec.defaultSize = 0.12;
    const SizeField size(spec, {});
    const auto plane = makePlane(Vec3::Zero(), Vec3(1, 0, 0), Vec3(0, 1, 0), 1e-9);
    const auto sphere = makeSphere(Vec3::Zero(), Vec3(0, 0, 1), 1.0, 1e-9);  // poles and a seam
    const auto cylinder = makeCylinder(Vec3::Zero(), Vec3(0, 0, 1), 0.5, 1.0, std::nullopt, 1e-9);
    for (const Surface* surface : {plane.get(), sphere.get(), cylinder.get()}) {
        FrontalSurfaceInput in;
        in.surface = surface;
        in.size = &size;
        in.tolerance = 1e-9;
        const ShellMesh shell = meshFrontalSurface(in);
        expectLikeAddFace(shell.mesh().n_vertices(), facesOf(shell));
    }
}

// Shuffled faces meet old edges in every configuration: patches to re-link, both sides new at
// a vertex that has faces, vertices whose outgoing halfedge must be adjusted.
TEST(AddTriangles, ShuffledGridAsAddFaceBuildsIt) {
    std::vector<std::array<int, 3>> faces = gridFaces(12);
    std::mt19937 random(7);
    int complete = 0;
    for (int round = 0; round < 20; ++round) {
        std::shuffle(faces.begin(), faces.end(), random);
        // Skip orders add_face refuses part-way (a vertex closed off by two fans): compare only
        // complete builds, and the refused index for the others.
        TriMesh expected = withVertices(13 * 13), actual = withVertices(13 * 13);
        const std::size_t added = addOneByOne(expected, faces);
        const std::size_t ours = internal::addTriangles(actual, faces);
        EXPECT_EQ(ours, added) << "round " << round;
        if (added != faces.size()) continue;
        ++complete;
        expectSameConnectivity(expected, actual);
    }
    EXPECT_GE(complete, 10);
}

TEST(AddTriangles, RefusesANonManifoldEdge) {
    // Three triangles on the edge 0-1.
    const std::vector<std::array<int, 3>> faces{{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
    TriMesh mesh = withVertices(5);
    EXPECT_EQ(internal::addTriangles(mesh, faces), 2u);
    TriMesh reference = withVertices(5);
    EXPECT_EQ(addOneByOne(reference, faces), 2u);
}

TEST(AddTriangles, RefusesAClosedVertex) {
    // A closed fan round vertex 0, then one more face at it.
    const std::vector<std::array<int, 3>> faces{{0, 1, 2}, {0, 2, 3}, {0, 3, 1}, {0, 4, 5}};
    TriMesh mesh = withVertices(6);
    EXPECT_EQ(internal::addTriangles(mesh, faces), 3u);
}

}  // namespace
}  // namespace shellforge
