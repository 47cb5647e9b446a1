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
    for (auto f : m.faces()) {
        const int region = shell.faceRegion(f);
        if (!includeRemoved && shell.regions()[std::size_t(region)].removed) continue;
        std::array<int, 3> tri{};
        int k = 0;
        for (auto v : m.fv_range(f)) {
            int& i = index[std::size_t(v.idx())];
            if (i < 0) {
                i = int(out.points.size());
                out.points.push_back(shell.position(v));
            }
            tri[std::size_t(k++)] = i;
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
