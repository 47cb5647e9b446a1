#include "mesh/facet_shell.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_set>

namespace shellforge {

using namespace mesh_handles;

namespace {

std::uint64_t edgeKey(int a, int b) {
    if (a > b) std::swap(a, b);
    return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
}

void checkTriangles(const FacetMesh& facets) {
    const int n = int(facets.points.size());
    for (std::size_t t = 0; t < facets.triangles.size(); ++t) {
        const auto& tri = facets.triangles[t];
        for (int i : tri)
            if (i < 0 || i >= n)
                throw std::invalid_argument("buildFacetShell: triangle " + std::to_string(t) + " has index " +
                                            std::to_string(i) + " (" + std::to_string(n) + " points)");
        if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2])
            throw std::invalid_argument("buildFacetShell: triangle " + std::to_string(t) + " repeats a corner");
    }
}

// Adds the triangles in order. A triangle OpenMesh refuses (it would make an edge with more than
// two faces, or a vertex with two separate fans glued wrongly) gets fresh copies of its corners:
// it stays in the mesh, attached to nothing, so no face is lost.
// What OpenMesh's add_face would refuse (and complain about on its error stream): an edge that
// has a face on the side the new face needs, or a corner with faces all round it.
bool attachable(const TriMesh& m, const std::array<VH, 3>& v) {
    for (int i = 0; i < 3; ++i) {
        if (!m.is_boundary(v[std::size_t(i)])) return false;  // isolated vertices are boundary
        const HH h = m.find_halfedge(v[std::size_t(i)], v[std::size_t((i + 1) % 3)]);
        if (h.is_valid() && !m.is_boundary(h)) return false;
    }
    return true;
}

std::size_t addTriangles(const FacetMesh& facets, const std::vector<int>& vertexOf, TriMesh& m) {
    std::size_t duplicated = 0;
    for (const auto& tri : facets.triangles) {
        std::array<VH, 3> v{VH(vertexOf[std::size_t(tri[0])]), VH(vertexOf[std::size_t(tri[1])]),
                            VH(vertexOf[std::size_t(tri[2])])};
        FH f = attachable(m, v) ? m.add_face(v[0], v[1], v[2]) : FH();
        if (!f.is_valid()) {
            for (auto& vh : v) {
                // A copy: add_vertex may reallocate the point array m.point refers into.
                const TriMesh::Point p = m.point(vh);
                vh = m.add_vertex(p);
            }
            duplicated += 3;
            f = m.add_face(v[0], v[1], v[2]);
        }
        if (!f.is_valid()) throw std::logic_error("buildFacetShell: a detached triangle was refused");
    }
    return duplicated;
}

// Per corner half-edge h = 3 t + k (from[h] to to[h]: vertex k to k + 1 of triangle t, in mesh
// vertex ids): the half-edge running the same edge the other way in another triangle, -1 on a
// border edge.
// Empty when some edge has more than two triangles or two in the same direction, or a vertex
// has more than one border gap (the cases where addTriangles duplicates corners or OpenMesh
// would need several tries). Linear: corners bucketed by their smaller vertex.
std::vector<int> orientedMates(const std::vector<int>& from, const std::vector<int>& to, std::size_t vertices) {
    const std::size_t halfEdges = from.size();
    std::vector<int> first(vertices + 1, 0);
    for (std::size_t h = 0; h < halfEdges; ++h) ++first[std::size_t(std::min(from[h], to[h])) + 1];
    for (std::size_t v = 1; v <= vertices; ++v) first[v] += first[v - 1];
    // Per bucket entry: the larger vertex and the half-edge.
    std::vector<std::pair<int, int>> bucket(halfEdges);
    std::vector<int> fill(first.begin(), first.end() - 1);
    for (std::size_t h = 0; h < halfEdges; ++h)
        bucket[std::size_t(fill[std::size_t(std::min(from[h], to[h]))]++)] = {std::max(from[h], to[h]), int(h)};
    std::vector<int> mate(halfEdges, -1);
    std::vector<std::uint8_t> borderOut(vertices, 0);  // border half-edges leaving each vertex
    for (std::size_t v = 0; v < vertices; ++v) {
        const auto begin = bucket.begin() + first[v], end = bucket.begin() + first[v + 1];
        std::sort(begin, end);
        for (auto it = begin; it != end;) {
            auto next = it + 1;
            while (next != end && next->first == it->first) ++next;
            const auto h = std::size_t(it->second);
            if (next - it == 2) {
                const auto g = std::size_t((it + 1)->second);
                if (from[g] == from[h]) return {};  // two triangles running the edge one way
                mate[h] = int(g);
                mate[g] = int(h);
            } else if (next - it == 1) {
                if (borderOut[std::size_t(to[h])]++) return {};  // two border gaps at a vertex
            } else {
                return {};  // three or more triangles at the edge
            }
            it = next;
        }
    }
    return mate;
}

// The half-edge mesh of oriented-manifold triangles built directly, as addTriangles' add_face
// calls would build it (the same numbering: edges in order of first use, half-edge 0 of an
// edge in the direction of that use; a face's half-edge the one into its first corner; a
// vertex's half-edge its border one, else the one leaving it in its last face), without
// add_face's searches. False, the mesh untouched, when orientedMates refuses the triangles or a
// vertex's triangles are not one fan (two fans touching at a vertex): addTriangles then.
bool addOrientedManifold(const FacetMesh& facets, const std::vector<int>& vertexOf, TriMesh& m) {
    const std::size_t vertices = m.n_vertices(), halfEdges = 3 * facets.triangles.size();
    std::vector<int> from(halfEdges), to(halfEdges);
    for (std::size_t t = 0; t < facets.triangles.size(); ++t)
        for (std::size_t k = 0; k < 3; ++k) {
            from[3 * t + k] = vertexOf[std::size_t(facets.triangles[t][k])];
            to[3 * t + k] = vertexOf[std::size_t(facets.triangles[t][(k + 1) % 3])];
        }
    const std::vector<int> mate = orientedMates(from, to, vertices);
    if (mate.empty() && halfEdges > 0) return false;
    auto vertex = [&](std::size_t h, std::size_t k) { return VH(k == 0 ? from[h] : to[h]); };
    // Fans: per vertex its corners, and one walk around it must meet them all.
    std::vector<int> corners(vertices, 0);
    for (std::size_t h = 0; h < halfEdges; ++h) ++corners[std::size_t(vertex(h, 0).idx())];
    // All items at once (one resize of each property, not one per item); edges numbered in
    // order of first use, as add_face creates them.
    std::size_t edges = 0;
    for (std::size_t h = 0; h < halfEdges; ++h) edges += mate[h] < 0 || mate[h] > int(h);
    m.resize(vertices, edges, facets.triangles.size());
    std::vector<HH> halfedgeOf(halfEdges);
    int edge = 0;
    for (std::size_t h = 0; h < halfEdges; ++h) {
        if (halfedgeOf[h].is_valid()) continue;
        const EH e(edge++);
        const HH along = m.halfedge_handle(e, 0), back = m.halfedge_handle(e, 1);
        m.set_vertex_handle(along, vertex(h, 1));  // what new_edge(vertex 0, vertex 1) sets
        m.set_vertex_handle(back, vertex(h, 0));
        halfedgeOf[h] = along;
        if (mate[h] >= 0) halfedgeOf[std::size_t(mate[h])] = back;
    }
    for (std::size_t t = 0; t < facets.triangles.size(); ++t) {
        const FH f{int(t)};
        m.set_halfedge_handle(f, halfedgeOf[3 * t + 2]);
        for (std::size_t k = 0; k < 3; ++k) {
            m.set_face_handle(halfedgeOf[3 * t + k], f);
            m.set_next_halfedge_handle(halfedgeOf[3 * t + k], halfedgeOf[3 * t + (k + 1) % 3]);
            m.set_halfedge_handle(vertex(3 * t + k, 0), halfedgeOf[3 * t + k]);  // the last face's wins
        }
    }
    // Border half-edges: each vertex has at most one leaving (orientedMates), so the loops link
    // uniquely, and it is the vertex's half-edge.
    for (std::size_t h = 0; h < halfEdges; ++h) {
        if (mate[h] >= 0) continue;
        const HH border = m.opposite_halfedge_handle(halfedgeOf[h]);  // vertex 1 -> vertex 0
        m.set_halfedge_handle(vertex(h, 1), border);
    }
    for (std::size_t h = 0; h < halfEdges; ++h) {
        if (mate[h] >= 0) continue;
        const HH border = m.opposite_halfedge_handle(halfedgeOf[h]);
        m.set_next_halfedge_handle(border, m.halfedge_handle(vertex(h, 0)));
    }
    bool oneFan = true;
    for (std::size_t v = 0; v < vertices && oneFan; ++v) {
        const HH start = m.halfedge_handle(VH(int(v)));
        int met = 0;
        HH h = start;
        do {
            met += !m.is_boundary(h);
            h = m.next_halfedge_handle(m.opposite_halfedge_handle(h));
        } while (h != start && met <= corners[v]);
        oneFan = met == corners[v];
    }
    if (oneFan) return true;
    // Undo: the vertices as they were, nothing else.
    std::vector<TriMesh::Point> points;
    for (std::size_t v = 0; v < vertices; ++v) points.push_back(m.point(VH(int(v))));
    m.clean_keep_reservation();
    for (const auto& p : points) m.add_vertex(p);
    return false;
}

}  // namespace

FacetShell buildFacetShell(const FacetMesh& facets, const FacetShellOptions& options) {
    checkTriangles(facets);
    if (options.triangleRegion && options.triangleRegion->size() != facets.triangles.size())
        throw std::invalid_argument("buildFacetShell: one region per triangle expected");
    FacetShell out;
    ShellMesh& shell = out.mesh;
    TriMesh& m = shell.mesh();
    m.reserve(facets.points.size(), facets.triangles.size() * 3 / 2 + 3, facets.triangles.size());
    const Vec2 noUv(std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN());
    std::vector<int> vertexOf(facets.points.size(), -1);
    for (const auto& tri : facets.triangles)
        for (int i : tri) vertexOf[std::size_t(i)] = 0;
    for (std::size_t i = 0; i < facets.points.size(); ++i)
        if (vertexOf[i] == 0) vertexOf[i] = m.add_vertex(toOm(facets.points[i])).idx();
    const int usedCount = int(m.n_vertices());
    if (!options.directLinking || !addOrientedManifold(facets, vertexOf, m))
        out.verticesDuplicated = addTriangles(facets, vertexOf, m);
    for (auto v : m.vertices()) shell.setUv(v, noUv);

    std::unordered_set<std::uint64_t> trimming;
    if (options.trimmingEdges)
        for (const auto& e : *options.trimmingEdges) {
            const auto in = [&](int i) { return i >= 0 && std::size_t(i) < vertexOf.size() && vertexOf[std::size_t(i)] >= 0; };
            if (in(e[0]) && in(e[1])) trimming.insert(edgeKey(vertexOf[std::size_t(e[0])], vertexOf[std::size_t(e[1])]));
        }
    for (auto e : m.edges()) {
        std::uint8_t flags = m.is_boundary(e) ? EdgeOnBoundary : 0;
        const int a = m.from_vertex_handle(m.halfedge_handle(e, 0)).idx();
        const int b = m.to_vertex_handle(m.halfedge_handle(e, 0)).idx();
        // Duplicated corners (index >= usedCount) lie on no imprinted curve by construction.
        if (a < usedCount && b < usedCount && trimming.count(edgeKey(a, b))) flags |= EdgeOnTrimming;
        shell.setEdgeFlags(e, flags);
    }
    if (options.triangleRegion) {
        int regions = 0;
        for (std::size_t t = 0; t < facets.triangles.size(); ++t) {
            const int r = (*options.triangleRegion)[t];
            if (r < 0) throw std::invalid_argument("buildFacetShell: negative region id");
            shell.setFaceRegion(FH(int(t)), r);
            regions = std::max(regions, r + 1);
        }
        shell.regions().clear();
        for (int r = 0; r < regions; ++r) shell.regions().push_back(Region{r, false, {}});
    } else {
        shell.findRegions();
    }
    // Built when first asked for: a Boolean's result at each step of a drag may never be.
    shell.deferFaceIndex();
    return out;
}

FacetMesh keptFacets(const ShellMesh& shell, std::vector<int>* triangleRegion, bool includeRemoved) {
    const TriMesh& m = shell.mesh();
    FacetMesh out;
    std::vector<int> index(m.n_vertices(), -1);
    if (triangleRegion) triangleRegion->clear();
    out.points.reserve(m.n_vertices());
    out.triangles.reserve(m.n_faces());
    for (auto f : m.faces()) {
        const int region = shell.faceRegion(f);
        if (!includeRemoved && shell.regions()[std::size_t(region)].removed) continue;
        std::array<int, 3> tri{};
        // The corners in fv_range's order (from the face's half-edge on), without the circulator.
        HH h = m.halfedge_handle(f);
        for (std::size_t k = 0; k < 3; ++k, h = m.next_halfedge_handle(h)) {
            const VH v = m.to_vertex_handle(h);
            int& i = index[std::size_t(v.idx())];
            if (i < 0) {
                i = int(out.points.size());
                out.points.push_back(shell.position(v));
            }
            tri[k] = i;
        }
        out.triangles.push_back(tri);
        if (triangleRegion) triangleRegion->push_back(region);
    }
    return out;
}

ShellMesh reimprintedFacetShell(const ShellMesh& before, const FacetMesh& imprinted, const std::vector<int>& source,
                                const std::vector<int>& sourceRegion,
                                const std::vector<std::array<int, 2>>& trimming) {
    FacetShellOptions options;
    options.trimmingEdges = &trimming;
    ShellMesh after = buildFacetShell(imprinted, options).mesh;
    std::vector<bool> set(after.regions().size(), false);
    for (std::size_t t = 0; t < imprinted.triangles.size(); ++t) {
        const auto r = std::size_t(after.faceRegion(after.mesh().face_handle(int(t))));
        if (set[r]) continue;
        const Region& old = before.regions()[std::size_t(sourceRegion[std::size_t(source[t])])];
        after.regions()[r].attributes = old.attributes;
        after.regions()[r].removed = old.removed;
        set[r] = true;
    }
    return after;
}

}  // namespace shellforge
