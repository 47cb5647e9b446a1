#pragma once
// Many triangles added to an OpenMesh mesh at once, exactly as successive TriMesh::add_face
// calls would add them (same edge, halfedge and face numbering, same next/prev links, same
// outgoing halfedge of every vertex), at a fraction of the cost: the edges are numbered in one
// pass over the faces instead of searched around each vertex, the kernel's arrays and
// properties are resized once instead of per element, and nothing goes through the library's
// checked, out-of-line accessors.
#include <array>
#include <cstddef>
#include <vector>

#include "mesh/shell_mesh.h"

namespace shellforge::internal {

// Adds faces[k] (vertex indices of `mesh`, which must have no edges or faces yet) as face k,
// for k in order, as mesh.add_face(v0, v1, v2) each would. Returns faces.size() when every
// face was added, else the index of the first face add_face would refuse (a complex vertex or
// edge: the faces would not form a manifold mesh); the mesh is then unusable (its arrays are
// sized for all the faces) and the caller discards it. Faces must be non-degenerate (three
// distinct vertices). O(F + V) time and memory.
std::size_t addTriangles(TriMesh& mesh, const std::vector<std::array<int, 3>>& faces);

}  // namespace shellforge::internal
