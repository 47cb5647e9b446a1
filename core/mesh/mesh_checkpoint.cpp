#include "mesh/mesh_checkpoint.h"

#include <algorithm>
#include <stdexcept>

namespace shellforge {

MeshCheckpoint::MeshCheckpoint(ShellMesh& mesh)
    : m_shell(mesh),
      m_vertices(mesh.mesh().n_vertices()),
      m_edges(mesh.mesh().n_edges()),
      m_faces(mesh.mesh().n_faces()),
      m_regions(mesh.regions()),
      m_indexWasEmpty(mesh.faceIndex().empty()) {
    // The state kept per element is ShellMesh's properties and the kernel's items, points and
    // status: a mesh carrying more properties than a fresh ShellMesh could not be restored.
    static const ShellMesh fresh;
    const TriMesh& a = mesh.mesh();
    const TriMesh& b = fresh.mesh();
    if (a.n_vprops() != b.n_vprops() || a.n_eprops() != b.n_eprops() ||
        a.n_hprops() != b.n_hprops() || a.n_fprops() != b.n_fprops())
        throw std::logic_error(
            "MeshCheckpoint: the mesh has properties a checkpoint does not keep");
    mesh.faceIndex().startRecording();
}

MeshCheckpoint::~MeshCheckpoint() {
    if (m_open) restore();
}

void MeshCheckpoint::keepStar(TriMesh::VertexHandle v) {
    TriMesh& mesh = m_shell.mesh();
    if (std::size_t(v.idx()) >= m_vertices) return;  // added since: dropped on restore
    // An element may be kept more than once (stars overlap, a later edit hands it over again
    // after changing it): restore() goes newest first, so the first state kept is the one that
    // stays. Cheaper than looking each element up in a set.
    m_keptVertices.push_back({v, mesh.vertex(v), mesh.status(v), mesh.point(v), m_shell.uv(v)});
    for (auto h : mesh.voh_range(v)) {
        const auto e = mesh.edge_handle(h);
        if (std::size_t(e.idx()) < m_edges)
            m_keptEdges.push_back({e, mesh.edge(e), mesh.status(e), m_shell.edgeFlags(e)});
        const auto f = mesh.face_handle(h);
        if (f.is_valid() && std::size_t(f.idx()) < m_faces)
            m_keptFaces.push_back({f, mesh.face(f), mesh.status(f), m_shell.faceRegion(f),
                                    m_shell.structuredCell(f)});
    }
}

void MeshCheckpoint::keepStars(std::vector<TriMesh::VertexHandle> vertices) {
    std::sort(vertices.begin(), vertices.end());
    vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
    for (const auto v : vertices) keepStar(v);
}

void MeshCheckpoint::keepRegions(const std::vector<std::pair<TriMesh::FaceHandle, int>>& previous) {
    for (const auto& [f, region] : previous)
        if (std::size_t(f.idx()) < m_faces) m_keptRegions.emplace_back(f, region);
}

void MeshCheckpoint::commit() {
    if (!m_open) return;
    m_open = false;
    m_shell.faceIndex().stopRecording();
}

void MeshCheckpoint::restore() {
    if (!m_open) return;
    m_open = false;
    m_shell.faceIndex().undoRecorded();
    // An index the edit built is not part of the mesh as it was (the undo only reverts the
    // local edits recorded since).
    if (m_indexWasEmpty) m_shell.faceIndex().build({});
    TriMesh& mesh = m_shell.mesh();
    for (auto it = m_keptVertices.rbegin(); it != m_keptVertices.rend(); ++it) {
        const VertexState& s = *it;
        mesh.vertex(s.handle) = s.item;
        mesh.status(s.handle) = s.status;
        mesh.point(s.handle) = s.point;
        m_shell.setUv(s.handle, s.uv);
    }
    for (auto it = m_keptEdges.rbegin(); it != m_keptEdges.rend(); ++it) {
        const EdgeState& s = *it;
        mesh.edge(s.handle) = s.item;
        mesh.status(s.handle) = s.status;
        m_shell.setEdgeFlags(s.handle, s.flags);
    }
    for (auto it = m_keptFaces.rbegin(); it != m_keptFaces.rend(); ++it) {
        const FaceState& s = *it;
        mesh.face(s.handle) = s.item;
        mesh.status(s.handle) = s.status;
        m_shell.setFaceRegion(s.handle, s.region);
        m_shell.setStructuredCell(s.handle, s.cell);
    }
    // Faces outside the stars hold their region from before the edit; those in a star were
    // restored above with the same value.
    for (const auto& [f, region] : m_keptRegions) m_shell.setFaceRegion(f, region);
    mesh.resize(m_vertices, m_edges, m_faces);
    m_shell.regions() = m_regions;
}

}  // namespace shellforge
