#pragma once
// An undo point for a local edit of a ShellMesh that does not copy the mesh. Before the edit
// changes anything around a vertex it hands the vertex over (keepStar); restore() then puts
// back exactly what was there (same handles, same storage order, same flags, regions and
// R-tree contents) and drops every element added since. It costs O(elements kept), where a
// copy of the mesh to fall back on cost O(mesh): on a million faces that copy was most of an
// intersection's time.
//
// What keepStar(v) covers: v itself (position, (u,v), outgoing half-edge, status), every edge
// at v (both half-edges: face, vertex, next, prev; status, flags) and every face at v (its
// half-edge, status, region). OpenMesh's add_face, delete_face, delete_vertex and flip change
// only the elements of the stars of the vertices they work on, so an edit that hands over
// every existing vertex it deletes, moves or connects to is undone exactly.
#include <vector>

#include "mesh/shell_mesh.h"

namespace shellforge {

class MeshCheckpoint {
public:
    explicit MeshCheckpoint(ShellMesh& mesh);
    MeshCheckpoint(const MeshCheckpoint&) = delete;
    MeshCheckpoint& operator=(const MeshCheckpoint&) = delete;
    // Restores unless commit() or restore() was called: an exception thrown through the edit
    // leaves the mesh as it was.
    ~MeshCheckpoint();

    void keepStar(TriMesh::VertexHandle v);
    // Faces an edit moved to another region (ShellMesh::updateRegions lists them), with the
    // region each had: a relabelling reaches beyond the stars.
    void keepRegions(const std::vector<std::pair<TriMesh::FaceHandle, int>>& previous);
    void commit();   // keep the edit; the checkpoint is spent
    void restore();  // undo the edit; the checkpoint is spent

private:
    struct VertexState {
        TriMesh::VertexHandle handle;
        TriMesh::Vertex item;
        OpenMesh::Attributes::StatusInfo status;
        TriMesh::Point point;
        Vec2 uv;
    };
    struct EdgeState {
        TriMesh::EdgeHandle handle;
        TriMesh::Edge item;
        OpenMesh::Attributes::StatusInfo status;
        std::uint8_t flags;
    };
    struct FaceState {
        TriMesh::FaceHandle handle;
        TriMesh::Face item;
        OpenMesh::Attributes::StatusInfo status;
        int region;
    };

    ShellMesh& m_shell;
    std::size_t m_vertices, m_edges, m_faces;  // array sizes (deleted elements included)
    std::vector<Region> m_regions;
    std::vector<VertexState> m_keptVertices;
    std::vector<EdgeState> m_keptEdges;
    std::vector<FaceState> m_keptFaces;
    std::vector<std::pair<TriMesh::FaceHandle, int>> m_keptRegions;
    bool m_open = true;
};

}  // namespace shellforge
