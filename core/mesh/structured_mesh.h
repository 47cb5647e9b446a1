#pragma once
// Structured (transfinite) meshing of a surface from the discretizations of its four sides.
#include <array>
#include <string>
#include <vector>

#include "geometry/error.h"
#include "geometry/surface.h"
#include "mesh/shell_mesh.h"

namespace shellforge {

// Node parameters of the four sides, each increasing from 0 to 1: `bottom` and `top` are u
// values along v = 0 and v = 1 (same count, nu + 1), `left` and `right` are v values along
// u = 0 and u = 1 (same count, nv + 1).
struct SideParameters {
    std::vector<double> bottom, top, left, right;
    // Uniform nu x nv parameters (primitives).
    static SideParameters uniform(int nu, int nv);
};

class MeshingError : public Error {
public:
    using Error::Error;
};

// Meshes `surface` with the transfinite interpolation of the side parameters: node (i,j) sits
// at the (u,v) where the line from bottom[i] to top[i] crosses the line from left[j] to
// right[j], so the boundary nodes are exactly the sides' discretizations. Each quad is split
// into two triangles by its shorter 3D diagonal. Closed directions are welded (a periodic
// surface's u = 1 column is its u = 0 column) and sides that collapse to a point (a sphere's
// pole, a cone's apex; within `tolerance`) become one vertex, their quads single triangles, so
// the mesh is manifold with no degenerate face. Edges on the open boundary are flagged
// EdgeOnBoundary; one region; the two faces of each split quad carry its cell
// (ShellMesh::structuredCell); the face R-tree is built. The mesh's periods are 1 in the
// surface's periodic directions.
//
// Throws MeshingError, naming the side or the nodes, when a side has no segment, does not run
// from 0 to 1 or does not increase, opposite sides have different counts, a closed direction
// has fewer than 3 segments, all four sides collapse (no area), or the nodes of a seam are
// farther apart than `tolerance`; nothing is built then. A surface folded onto itself within
// `tolerance` gives a mesh without the faces OpenMesh refused (non-manifold), not an error.
// O(nu nv log(nu nv)); `surface` is evaluated (nu + 1)(nv + 1) times, on the calling thread
// only, and the R-tree is built on a second thread when the mesh has 20,000 faces or more.
ShellMesh meshStructured(const Surface& surface, const SideParameters& sides, double tolerance);

// Segment counts [nu, nv] of a structured mesh whose elements are about `size` long: the 3D
// lengths of the iso-lines v = 0.5 (along u) and u = 0.5 (along v), each measured on a polyline
// of 256 pieces, divided by `size` and rounded; at least 1, at least 3 in a periodic
// direction, at most 1,000,000. For a surface switching from the frontal to the structured
// mesher. Throws MeshingError when size is not a finite number > 0. O(1) surface evaluations
// (514).
std::array<int, 2> structuredSegmentsForSize(const Surface& surface, double size);

}  // namespace shellforge
