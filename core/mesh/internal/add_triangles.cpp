#include "mesh/internal/add_triangles.h"

#include <algorithm>
#include <cassert>

namespace shellforge::internal {

namespace {

using mesh_handles::FH;
using mesh_handles::HH;
using mesh_handles::VH;

// Each face side's edge (sides k = 0, 1, 2 from faces[t][k] to faces[t][k+1] at 3t+k), numbered
// in order of first use as add_face creates them, and whether that side is the edge's first
// use; the edge count. Edges are bucketed by their lower vertex (a bucket holds about half a
// vertex's degree).
struct SideEdges {
    std::vector<int> edge;      // by side
    std::vector<char> created;  // by side: the edge's first use (add_face makes it there)
    std::size_t count = 0;
};

SideEdges sideEdges(std::size_t vertexCount, const std::vector<std::array<int, 3>>& faces) {
    std::vector<int> start(vertexCount + 1, 0);
    for (const auto& f : faces)
        for (std::size_t k = 0; k < 3; ++k)
            ++start[std::size_t(std::min(f[k], f[(k + 1) % 3])) + 1];
    for (std::size_t v = 0; v < vertexCount; ++v) start[v + 1] += start[v];
    std::vector<int> end(start.begin(), start.end() - 1);
    std::vector<std::pair<int, int>> bucket(3 * faces.size());  // (higher vertex, edge)
    SideEdges out;
    out.edge.resize(3 * faces.size());
    out.created.resize(3 * faces.size());
    for (std::size_t t = 0; t < faces.size(); ++t)
        for (std::size_t k = 0; k < 3; ++k) {
            const int a = faces[t][k], b = faces[t][(k + 1) % 3];
            const std::size_t low = std::size_t(std::min(a, b));
            const int high = std::max(a, b);
            const auto first = bucket.begin() + start[low], last = bucket.begin() + end[low];
            const auto found =
                std::find_if(first, last, [&](const auto& e) { return e.first == high; });
            const std::size_t side = 3 * t + k;
            if (found != last) {
                out.edge[side] = found->second;
                continue;
            }
            bucket[std::size_t(end[low]++)] = {high, int(out.count)};
            out.edge[side] = int(out.count++);
            out.created[side] = 1;
        }
    return out;
}

// add_face(v0, v1, v2) as OpenMesh's PolyConnectivity does it, with the halfedges of the sides
// known (h[i] from v[i] to v[i+1], invalid where the side creates its edge, then edge `edge[i]`).
class TriangleAdder {
public:
    explicit TriangleAdder(TriMesh& mesh) : m_mesh(mesh) {}

    bool add(FH face, const std::array<VH, 3>& v, std::array<HH, 3> h,
             const std::array<bool, 3>& isNew, const std::array<int, 3>& edge) {
        TriMesh& m = m_mesh;
        for (std::size_t i = 0; i < 3; ++i) {
            if (!m.is_boundary(v[i])) return false;               // a complex vertex
            if (!isNew[i] && !m.is_boundary(h[i])) return false;  // a complex edge
        }
        m_cache.clear();
        // Re-link the patches between two old sides that do not follow each other yet.
        for (std::size_t i = 0; i < 3; ++i) {
            const std::size_t ii = (i + 1) % 3;
            if (isNew[i] || isNew[ii]) continue;
            const HH innerPrev = h[i], innerNext = h[ii];
            if (m.next_halfedge_handle(innerPrev) == innerNext) continue;
            HH boundaryPrev = m.opposite_halfedge_handle(innerNext);
            do boundaryPrev = m.opposite_halfedge_handle(m.next_halfedge_handle(boundaryPrev));
            while (!m.is_boundary(boundaryPrev));
            const HH boundaryNext = m.next_halfedge_handle(boundaryPrev);
            if (boundaryPrev == innerPrev) return false;  // no free gap: re-linking fails
            const HH patchStart = m.next_halfedge_handle(innerPrev),
                     patchEnd = m.prev_halfedge_handle(innerNext);
            m_cache.push_back({boundaryPrev, patchStart});
            m_cache.push_back({patchEnd, boundaryNext});
            m_cache.push_back({innerPrev, innerNext});
        }
        for (std::size_t i = 0; i < 3; ++i) {
            if (!isNew[i]) continue;
            h[i] = m.halfedge_handle(m.edge_handle(edge[i]), 0);
            m.set_vertex_handle(h[i], v[(i + 1) % 3]);
            m.set_vertex_handle(m.opposite_halfedge_handle(h[i]), v[i]);
        }
        m.set_halfedge_handle(face, h[2]);
        std::array<bool, 3> needsAdjust{false, false, false};
        for (std::size_t i = 0; i < 3; ++i) linkCorner(face, v, h, isNew, i, needsAdjust);
        for (const auto& [from, to] : m_cache) m.set_next_halfedge_handle(from, to);
        for (std::size_t i = 0; i < 3; ++i)
            if (needsAdjust[i]) m.adjust_outgoing_halfedge(v[i]);
        return true;
    }

private:
    // The links at vertex v[i+1] between sides i and i+1, and side i's face.
    void linkCorner(FH face, const std::array<VH, 3>& v, const std::array<HH, 3>& h,
                    const std::array<bool, 3>& isNew, std::size_t i,
                    std::array<bool, 3>& needsAdjust) {
        TriMesh& m = m_mesh;
        const std::size_t ii = (i + 1) % 3;
        const VH vh = v[ii];
        const HH innerPrev = h[i], innerNext = h[ii];
        const int id = (isNew[i] ? 1 : 0) | (isNew[ii] ? 2 : 0);
        if (id) {
            const HH outerPrev = m.opposite_halfedge_handle(innerNext),
                     outerNext = m.opposite_halfedge_handle(innerPrev);
            if (id == 1) {  // side i new, side i+1 old
                m_cache.push_back({m.prev_halfedge_handle(innerNext), outerNext});
                m.set_halfedge_handle(vh, outerNext);
            } else if (id == 2) {  // side i old, side i+1 new
                const HH boundaryNext = m.next_halfedge_handle(innerPrev);
                m_cache.push_back({outerPrev, boundaryNext});
                m.set_halfedge_handle(vh, boundaryNext);
            } else if (!m.halfedge_handle(vh).is_valid()) {  // both new, vh isolated
                m.set_halfedge_handle(vh, outerNext);
                m_cache.push_back({outerPrev, outerNext});
            } else {  // both new at a vertex with faces
                const HH boundaryNext = m.halfedge_handle(vh),
                         boundaryPrev = m.prev_halfedge_handle(boundaryNext);
                m_cache.push_back({boundaryPrev, outerNext});
                m_cache.push_back({outerPrev, boundaryNext});
            }
            m_cache.push_back({innerPrev, innerNext});
        } else {
            needsAdjust[ii] = m.halfedge_handle(vh) == innerNext;
        }
        m.set_face_handle(h[i], face);
    }

    TriMesh& m_mesh;
    std::vector<std::pair<HH, HH>> m_cache;  // next links, set after the corners are read
};

}  // namespace

std::size_t addTriangles(TriMesh& mesh, const std::vector<std::array<int, 3>>& faces) {
    assert(mesh.n_edges() == 0 && mesh.n_faces() == 0 &&
           "addTriangles needs a mesh of vertices only");
    for ([[maybe_unused]] const auto& f : faces)
        assert(f[0] != f[1] && f[1] != f[2] && f[2] != f[0] && std::min({f[0], f[1], f[2]}) >= 0 &&
               std::size_t(std::max({f[0], f[1], f[2]})) < mesh.n_vertices() &&
               "addTriangles: a degenerate face");
    const SideEdges sides = sideEdges(mesh.n_vertices(), faces);
    mesh.resize(mesh.n_vertices(), sides.count, faces.size());
    TriangleAdder adder(mesh);
    for (std::size_t t = 0; t < faces.size(); ++t) {
        std::array<VH, 3> v;
        std::array<HH, 3> h;
        std::array<bool, 3> isNew{};
        std::array<int, 3> edge{};
        for (std::size_t k = 0; k < 3; ++k) {
            v[k] = VH(faces[t][k]);
            const std::size_t side = 3 * t + k;
            edge[k] = sides.edge[side];
            isNew[k] = sides.created[side] != 0;
            // An old edge's halfedge from v[k] to v[k+1]: 0 when it was made in this direction.
            if (!isNew[k]) {
                const HH h0 = mesh.halfedge_handle(mesh.edge_handle(edge[k]), 0);
                h[k] = mesh.to_vertex_handle(h0) == VH(faces[t][(k + 1) % 3])
                           ? h0
                           : mesh.opposite_halfedge_handle(h0);
            }
        }
        if (!adder.add(FH(int(t)), v, h, isNew, edge)) return t;
    }
    return faces.size();
}

}  // namespace shellforge::internal
