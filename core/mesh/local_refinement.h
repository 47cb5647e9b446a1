#pragma once
// Local refinement of a ShellMesh on its exact surface: edges bisected at their (u,v)
// midpoint, the new node on the surface, both faces at the edge split with it (so the mesh
// stays conforming, with no propagation: an edge crossed twice by a curve must itself be
// split, and pre-refining its faces Rivara-style first was measured worse for the trimming
// after), and faces refined by longest-edge bisection along their longest-edge propagation
// path (Rivara's LEPP), which keeps the angles bounded away from 0 and the
// propagation short. Used where a mesh is too coarse for an intersection curve's topology.
//
// What an edit keeps: a split boundary or trimming edge keeps its flags on both halves (the
// node is at S of the (u,v) midpoint, so on an iso-parameter boundary it stays on it); the
// edges to the opposite vertices are inner edges (no flag); the faces keep their region and
// lose their structured cell; the face R-tree (when built) is updated face by face; every
// existing vertex whose star changes is handed to the checkpoint first, so restoring it
// undoes every split exactly.
#include <vector>

#include "geometry/surface.h"
#include "mesh/mesh_checkpoint.h"
#include "mesh/shell_mesh.h"

namespace shellforge {

struct LocalRefinement {
    int faceSplits = 0;   // face bisections (each edge split bisects one or two faces)
    int edgeSplits = 0;
    // Splits that touched the surface's boundary or an earlier trimming curve (the split edge
    // or one of its ends on such an edge), and where the first one was.
    int nearFixed = 0;
    Vec3 firstNearFixed = Vec3::Zero();
};

// Bisects each listed edge itself (indices into mesh.mesh(); deleted ones skipped), and with
// it the one or two faces at it, at the edge's (u,v) midpoint, unwrapped across the mesh's
// seams (a pole's undefined parameter taken from the other end). Edges listed twice, or already split by an earlier entry (their index now names
// a half), are split once: `touched` (face indices, may be shared between calls) records the
// faces split so far, and an edge at a touched face is skipped.
// Preconditions: `mesh` is a mesh of `surface`; `checkpoint` was opened on it.
// Throws only std::bad_alloc. Complexity: O(1) per edge plus an R-tree update (O(log F)).
LocalRefinement splitEdges(ShellMesh& mesh, const Surface& surface, const std::vector<int>& edges,
                           MeshCheckpoint& checkpoint, std::vector<char>& touched);

// Refines each listed face by longest-edge bisection: the longest edge of its longest-edge
// propagation path is split until the face's own longest edge is, so every neighbour split on
// the way stays conforming. Lengths are chords in space, ties broken by edge index (so a path
// always ends). A face already touched (see splitEdges) is skipped; the path is at most 64
// faces long and at most 64 splits are made per face (a bound the mesh's finite edge set
// reaches far sooner in practice).
// Preconditions, throws and the checkpoint: as splitEdges. Complexity: O(path) per split.
LocalRefinement refineFaces(ShellMesh& mesh, const Surface& surface, const std::vector<int>& faces,
                            MeshCheckpoint& checkpoint, std::vector<char>& touched);

}  // namespace shellforge
