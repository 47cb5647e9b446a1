#pragma once
// An undo point for a local edit of a ShellMesh that does not copy the mesh. Before the edit
// changes anything around a vertex it hands the vertex over (keepStar); restore() then puts
// back exactly what was there and drops every element added since.
//
// "Exactly": the same element arrays (deleted entries included, so every handle means what it
// meant), connectivity, status, positions, (u,v), edge flags, face regions and structured
// cells, the region list and the face R-tree's contents (the tree's shape may differ; what a
// query finds does not). An R-tree that was empty when the checkpoint was opened (built by the
// edit) is empty again.
//
// What keepStar(v) covers: v itself (position, (u,v), outgoing half-edge, status), every edge
// at v (both half-edges: face, vertex, next, prev; status, flags) and every face at v (its
// half-edge, status, region, structured cell). OpenMesh's add_face, delete_face,
// delete_vertex, collapse and flip change only the elements of the stars of the vertices they
// work on (for a collapse of v0 onto v1: the vertices of the faces at v0), so an edit that
// hands over every existing vertex it deletes, moves or connects to, before it does, is undone
// exactly. A test counts as an edit too: is_collapse_ok tags the one-rings of both ends of the
// edge (the TAGGED status bit, left set). Handing a vertex over again, after the edit changed
// it, is harmless: the first state kept is the one restored.
// Faces the edit relabels beyond the stars (finding regions again) go to keepRegions.
//
// Preconditions: one open checkpoint per mesh at a time (it records the R-tree's edits); the
// mesh carries no properties beyond a ShellMesh's own (else the constructor throws
// std::logic_error: they could not be restored).
//
// Cost: O(elements kept) in time and memory, where a copy of the mesh to fall back on costs
// O(mesh); restore() is O(elements kept + R-tree edits).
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

    // Hands over v's star (see above). Vertices added since the checkpoint are ignored: they
    // are dropped on restore.
    void keepStar(TriMesh::VertexHandle v);
    // keepStar for each vertex, each once however often it is listed.
    void keepStars(std::vector<TriMesh::VertexHandle> vertices);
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
        int cell;  // structuredCell
    };

    ShellMesh& m_shell;
    std::size_t m_vertices, m_edges, m_faces;  // array sizes (deleted elements included)
    std::vector<Region> m_regions;
    bool m_indexWasEmpty;
    std::vector<VertexState> m_keptVertices;
    std::vector<EdgeState> m_keptEdges;
    std::vector<FaceState> m_keptFaces;
    std::vector<std::pair<TriMesh::FaceHandle, int>> m_keptRegions;
    bool m_open = true;
};

}  // namespace shellforge
