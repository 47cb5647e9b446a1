#pragma once
// Mesh invariants checked after every structured mesh and every example: manifold, oriented
// with the surface normal, no duplicate vertices, no degenerate face, expected topology.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <tuple>

#include "geometry/surface.h"
#include "mesh/shell_mesh.h"

namespace shellforge::testing {

inline int boundaryLoops(const TriMesh& m) {
    std::vector<bool> seen(m.n_halfedges(), false);
    int loops = 0;
    for (auto h : m.halfedges()) {
        if (m.status(m.edge_handle(h)).deleted()) continue;
        if (!m.is_boundary(h) || seen[std::size_t(h.idx())]) continue;
        ++loops;
        auto g = h;
        do {
            seen[std::size_t(g.idx())] = true;
            g = m.next_halfedge_handle(g);
        } while (g != h);
    }
    return loops;
}

inline constexpr int kAnyTopology = -1000;

// eulerCharacteristic V - E + F and boundaryLoopCount identify the topology (kAnyTopology:
// not checked, for trimmed meshes whose topology depends on the example).
inline void expectValidMesh(const ShellMesh& shell, const Surface* surface, int eulerCharacteristic,
                            int boundaryLoopCount, double minAlpha = 0.05) {
    const TriMesh& m = shell.mesh();
    ASSERT_GT(shell.faceCount(), 0u);
    for (auto v : m.vertices()) EXPECT_TRUE(m.is_manifold(v)) << "vertex " << v.idx();
    if (eulerCharacteristic != kAnyTopology) {
        EXPECT_EQ(int(shell.vertexCount()) - int(shell.edgeCount()) + int(shell.faceCount()), eulerCharacteristic);
    }
    if (boundaryLoopCount != kAnyTopology) {
        EXPECT_EQ(boundaryLoops(m), boundaryLoopCount);
    }
    std::map<std::tuple<double, double, double>, int> positions;
    for (auto v : m.vertices()) {
        const Vec3 p = shell.position(v);
        const bool unique = positions.emplace(std::make_tuple(p.x(), p.y(), p.z()), v.idx()).second;
        EXPECT_TRUE(unique) << "duplicate vertex at " << p.transpose();
    }
    int misoriented = 0, degenerate = 0;
    for (auto f : m.faces()) {
        if (shell.faceAlpha(f) < minAlpha) ++degenerate;
        if (!surface) continue;
        const auto uv = shell.faceUv(f);
        // Faces off the surface (an extruded wall: NaN uv) have no surface normal to agree with.
        if (!uv[0].allFinite() || !uv[1].allFinite() || !uv[2].allFinite()) continue;
        const Vec2 c = (uv[0] + uv[1] + uv[2]) / 3.0;
        auto fv = m.cfv_iter(f);
        const Vec3 a = shell.position(*fv), b = shell.position(*++fv), d = shell.position(*++fv);
        const Vec3 faceNormal = (b - a).cross(d - a).normalized();
        if (faceNormal.dot(surface->normal(c.x(), c.y())) <= 0.0) ++misoriented;
    }
    EXPECT_EQ(misoriented, 0);
    EXPECT_EQ(degenerate, 0);
}

// The two meshes are the same to the last bit and handle: element arrays (deleted entries
// included), connectivity, status, positions, (u,v), flags, regions and what the R-tree finds.
inline void expectIdenticalMesh(const ShellMesh& a, const ShellMesh& b) {
    const TriMesh& x = a.mesh();
    const TriMesh& y = b.mesh();
    ASSERT_EQ(x.n_vertices(), y.n_vertices());
    ASSERT_EQ(x.n_edges(), y.n_edges());
    ASSERT_EQ(x.n_faces(), y.n_faces());
    int differences = 0;
    auto differ = [&](bool different, const char* what, int idx) {
        if (different && ++differences <= 10) ADD_FAILURE() << what << " " << idx << " differs";
    };
    for (std::size_t i = 0; i < x.n_vertices(); ++i) {
        const auto v = x.vertex_handle(unsigned(i));
        differ(x.halfedge_handle(v) != y.halfedge_handle(v), "outgoing half-edge of vertex", v.idx());
        differ(x.status(v).bits() != y.status(v).bits(), "status of vertex", v.idx());
        differ(x.point(v) != y.point(v), "position of vertex", v.idx());
        differ(a.uv(v) != b.uv(v), "(u,v) of vertex", v.idx());
    }
    for (std::size_t i = 0; i < x.n_halfedges(); ++i) {
        const auto h = x.halfedge_handle(int(i));
        differ(x.face_handle(h) != y.face_handle(h) || x.to_vertex_handle(h) != y.to_vertex_handle(h) ||
                   x.next_halfedge_handle(h) != y.next_halfedge_handle(h) ||
                   x.prev_halfedge_handle(h) != y.prev_halfedge_handle(h),
               "half-edge", h.idx());
    }
    for (std::size_t i = 0; i < x.n_edges(); ++i) {
        const auto e = x.edge_handle(unsigned(i));
        differ(x.status(e).bits() != y.status(e).bits(), "status of edge", e.idx());
        differ(a.edgeFlags(e) != b.edgeFlags(e), "flags of edge", e.idx());
    }
    for (std::size_t i = 0; i < x.n_faces(); ++i) {
        const auto f = x.face_handle(unsigned(i));
        differ(x.halfedge_handle(f) != y.halfedge_handle(f), "half-edge of face", f.idx());
        differ(x.status(f).bits() != y.status(f).bits(), "status of face", f.idx());
        differ(a.faceRegion(f) != b.faceRegion(f), "region of face", f.idx());
        differ(a.structuredCell(f) != b.structuredCell(f), "structured cell of face", f.idx());
    }
    // Broken connectivity could send the face circulators below round forever.
    ASSERT_EQ(differences, 0);
    ASSERT_EQ(a.regions().size(), b.regions().size());
    for (std::size_t r = 0; r < a.regions().size(); ++r) {
        EXPECT_EQ(a.regions()[r].removed, b.regions()[r].removed);
        EXPECT_EQ(a.regions()[r].attributes, b.regions()[r].attributes);
    }
    EXPECT_EQ(a.faceIndex().size(), b.faceIndex().size());
    for (auto f : x.faces()) {
        // Each face's own box finds the same faces in both indexes.
        auto qa = a.faceIndex().query(a.faceBox(f)), qb = b.faceIndex().query(b.faceBox(f));
        std::sort(qa.begin(), qa.end());
        std::sort(qb.begin(), qb.end());
        if (qa != qb && ++differences <= 10) ADD_FAILURE() << "R-tree query around face " << f.idx() << " differs";
    }
}

// The mesh's regions are the components findRegions() finds (ids may differ): a one-to-one
// map between the two numberings over the live faces, and no region without faces.
inline void expectRegionsAreTheComponents(const ShellMesh& mesh) {
    ShellMesh full = mesh;
    full.findRegions();
    EXPECT_EQ(mesh.regions().size(), full.regions().size());
    std::map<int, int> forward, backward;
    int mismatches = 0;
    for (auto f : mesh.mesh().faces()) {
        const int a = mesh.faceRegion(f), b = full.faceRegion(f);
        if (a < 0 || a >= int(mesh.regions().size())) {
            ++mismatches;
            continue;
        }
        mismatches += forward.emplace(a, b).first->second != b;
        mismatches += backward.emplace(b, a).first->second != a;
    }
    EXPECT_EQ(mismatches, 0);
    EXPECT_EQ(forward.size(), mesh.regions().size());
}

}  // namespace shellforge::testing
