#pragma once
// Inserting trimming curves into one surface's mesh: stage 3 of the intersection of parametric
// meshes (Coelho, Gattass and de Figueiredo; see README References). Around each curve a band
// of faces is taken out and re-triangulated in a planar chart of the surface, with the curve's
// nodes and segments as constraints, then improved by edge swaps and smoothed on the surface.
// Nothing outside the band and its one-ring changes.
#include <array>
#include <limits>
#include <string>
#include <vector>

#include "geometry/error.h"
#include "geometry/surface.h"
#include "mesh/mesh_checkpoint.h"
#include "mesh/shell_mesh.h"

namespace shellforge {

// A curve as one mesh sees it.
struct TrimCurve {
    std::vector<Vec3> positions;  // the nodes, shared with the other mesh
    std::vector<Vec2> uv;         // on this surface, continuous along the curve (unwrapped)
    bool closed = false;
    // Open curves: the edge of this mesh each end lies on (boundary or earlier trimming edge),
    // -1 where the end is inside this mesh (it lies on the other mesh's boundary).
    std::array<int, 2> endEdge{-1, -1};
};

struct TrimOptions {
    double tolerance = 1e-9;  // model units: of the projections onto the surface when smoothing
    bool smooth = true;       // smooth the band's free vertices (else swaps only)
    bool findRegions = true;  // recompute the regions at the end
    // Steiner points at off-centres for needles on a fixed short edge (see trim_remesh.cpp,
    // poorTriangleCentre): intersectSurfaces asks for them with curve ends graded.
    bool offCentres = false;
    // The surface as the model names it, for the advice in TrimError messages ("use more
    // segments on surface "deck" there"); empty: "this surface".
    std::string surfaceName;
};

struct TrimResult {
    // Per curve, the mesh vertex of each node (closed curves: no repeated first node).
    std::vector<std::vector<TriMesh::VertexHandle>> curveVertices;
    int facesChanged = 0;  // faces created or moved
    // Faces created (a later curve may have deleted some of them again): their region is a
    // placeholder until the regions are found (ShellMesh::updateRegions).
    std::vector<TriMesh::FaceHandle> createdFaces;
    std::vector<double> alphaBefore;  // of the re-triangulated band before smoothing
    std::vector<double> alphaAfter;   // of every face created or moved, after smoothing
    // Of the faces the bands took out and those beyond them that the smoothing may move (the
    // faces of alphaAfter that existed), as they were.
    std::vector<double> alphaInput;
    // The worst of them: where it is, its longest edge and the curve's node spacing there;
    // nodeToKept: the distance from a curve node of that face to one of its vertices that
    // existed before the edit and is fixed (on the boundary or an earlier trimming curve), or
    // to its boundary or trimming edge, or from a curve node next to one of its corners to a
    // fixed vertex next to that node, over its longest edge (infinity without such a pair):
    // small when the face is thin because the curve passes by what no band may move.
    struct Worst {
        double alpha = 1.0;
        Vec3 centroid = Vec3::Zero();
        double longestEdge = 0.0, nodeSpacing = 0.0;
        double nodeToKept = std::numeric_limits<double>::infinity();
    } worst;
    // Pieces of the surface's boundary that the bands split for their triangles' shape (at
    // their (u,v) midpoints, on the boundary), and where the first was: a surface that shares
    // that boundary no longer meets this mesh node to node there.
    int boundarySplits = 0;
    Vec3 firstBoundarySplit = Vec3::Zero();
    double remeshSeconds = 0.0;  // band, chart, triangulation, swaps
    double smoothSeconds = 0.0;
    double regionsSeconds = 0.0;  // set by callers that find the regions themselves
};

class TrimError : public Error {
public:
    using Error::Error;
};

// refuseFoldedBand's refusal, with where the folded face is (its centroid), so that a caller
// can refine the mesh there and try again (intersectSurfaces does).
class FoldedBandError : public TrimError {
public:
    FoldedBandError(const std::string& what, const Vec3& where) : TrimError(what), at(where) {}
    Vec3 at;
};

// Inserts the curves into `mesh`, one after the other.
// Preconditions: `mesh` is a mesh of `surface` (its (u,v) are the surface's); each curve has at
// least 2 nodes, as many (u,v) as positions, and its nodes lie on the mesh (on the surface, in
// practice: intersection curves); a checkpoint, if given, was opened on this mesh.
// On success: every node is a mesh vertex (TrimResult::curveVertices, in curve order), every
// segment a mesh edge flagged EdgeOnTrimming, a node on a boundary or trimming edge splits it
// (the halves keep its flags); the face R-tree is updated; the regions are found again unless
// options.findRegions is false (then the created faces carry a placeholder region).
// Throws TrimError, its message saying what and near which point, when a curve has fewer than
// 2 nodes, a node is not on the mesh or the curve leaves it between two nodes, a node falls on
// an inner edge of the band's rim, two curves come too close, or the band cannot be charted
// (not connected, no area, holding two poles and beyond a hemisphere, not finite) or
// re-triangulated; a curve whose band winds around both closed directions of a torus, or
// whose segment crosses a boundary rim edge in a wrapping chart, is first inserted in two
// open pieces, each split again so up to 4 times (16 pieces), and refused as such only when
// the pieces are too; and past the bounds that keep any input
// from growing without end: the walks along a curve visit at most 4 x the mesh's faces + 2 x
// its segments + 16 faces in all, a pinched band grows by at most 32 rings, and a band whose
// triangulation folds in space across an inner rim edge grows across it at most 16 times. A failure leaves the mesh half-edited: with a checkpoint,
// every existing vertex whose star an insertion changes is handed to it first, so restoring
// it undoes the whole call; without one the mesh is to be discarded.
// Complexity: per curve, one nearest-face query, then work proportional to the band (the
// faces within about an edge length of the curve, times an R-tree update each), done again
// for each level of pieces a curve is split into (at most 5 times); finding the regions is
// linear in the mesh.
TrimResult trimAndRemesh(ShellMesh& mesh, const Surface& surface,
                         const std::vector<TrimCurve>& curves, const TrimOptions& options,
                         MeshCheckpoint* checkpoint = nullptr);

// A face of the re-meshed band (or one next to it, whose vertex smoothing moved) turned against
// the surface normal: the band folds over itself, which happens where the mesh is far coarser
// than the curve (a tube of four segments). Refused, never returned as a mesh. The normal
// tested is the sum of the surface's unit normals at the face's vertices, leaving out a
// singular vertex (a pole or an apex, where su x sv vanishes). O(band).
// Throws FoldedBandError (a TrimError) naming `name` (intersected with `other`) and the place;
// reads only.
void refuseFoldedBand(const ShellMesh& mesh, const Surface& surface, const TrimResult& result,
                      const std::string& name, const std::string& other);

}  // namespace shellforge
