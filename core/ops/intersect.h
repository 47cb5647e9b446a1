#pragma once
// The intersect operation on two meshed surfaces: curves (intersection_curves.h), then both
// meshes trimmed and re-meshed along them (trim_remesh.h), sharing the curve nodes.
#include <limits>
#include <string>
#include <vector>

#include "geometry/surface.h"
#include "mesh/quality.h"
#include "mesh/shell_mesh.h"
#include "geometry/warning_place.h"

namespace shellforge {

struct IntersectParameters {
    double tolerance = 1e-9;
    double spacing = 1.0;
    bool smooth = true;
    // Rounds of local refinement where a mesh is too coarse for the curve's topology or its
    // band folds over (0: such a mesh is refused, as before refinement existed). -1: as many
    // as the input allows, log2(extent / tolerance) + 1 with `extent` the diagonal of both
    // meshes' box: each round halves the edges it splits, and an edge halved that often would
    // be shorter than the tolerance.
    int maxRefinementRounds = -1;
};

struct IntersectOutcome {
    struct Curve {
        bool closed = false;
        double length = 0.0, maxGap = 0.0;
        std::vector<Vec3> points;    // curve nodes as they stand in the final meshes
        std::vector<Vec2> uvA, uvB;  // their (u,v) on each surface
    };
    std::vector<Curve> curves;
    // remesh, smooth and regions are summed over the two meshes, whose edits run side by side
    // on large meshes; trimSeconds is the wall time of both edits with their regions.
    double pointsSeconds = 0, curvesSeconds = 0, remeshSeconds = 0, smoothSeconds = 0,
           regionsSeconds = 0, trimSeconds = 0, totalSeconds = 0;
    int facesChangedA = 0, facesChangedB = 0;
    // Face bisections made where a mesh was too coarse for the curve's topology (0: the
    // meshes were fine enough and are trimmed exactly as they came).
    int refinedA = 0, refinedB = 0;
    // bandBefore: the re-triangulated bands before smoothing; bandAfter: every face created or
    // moved, after; bandInput: the faces the bands took out and those beyond them that the
    // smoothing may move, as they were (what a band joins).
    QualityStats bandBefore, bandAfter, bandInput;
    // Of the worse mesh's worst band face: TrimResult::Worst::nodeToKept (trim_remesh.h).
    double bandWorstNodeToKept = std::numeric_limits<double>::infinity();
    int regionsA = 0, regionsB = 0;
    std::vector<std::string> warnings;
    std::vector<WarningPlace> warningPlaces;  // where those warnings that have a point are
};

// Intersects (a, meshA) with (b, meshB): the curves (findIntersectionCurves), then both meshes
// trimmed along them (trimAndRemesh) so that they share the curve nodes, and their regions
// found again. Preconditions: each mesh is a mesh of its surface; the two meshes are distinct.
// On success both meshes are edited in place; a band coarser than its curve gives a warning
// (with about how many more segments would do), not an error. Surfaces that do not meet: no
// curve, meshes untouched, a warning.
// A mesh too coarse for the curve's topology (an inner edge crossed twice, a face pair passed
// twice: CoarseMeshError) is refined there on its exact surface (splitEdges and refineFaces,
// mesh/local_refinement.h) and the curves are found again, at most
// parameters.maxRefinementRounds times (by default log2(extent / tolerance) + 1, see there),
// each halving the offending edges, with at most as many face bisections per mesh as the mesh
// had faces (at least 256); past that bound the last CoarseMeshError is thrown.
// IntersectOutcome::refinedA/B count the bisections; a refinement next to the boundary or an
// earlier trimming curve adds a warning saying where. Meshes fine enough are not refined: they are
// trimmed exactly as before. A re-meshed band that folds over (a face turned against the surface
// normal: a mesh far coarser than the curve) is undone, the faces the curve passes through near the
// fold are refined (refineFaces) and the whole operation tried again from the meshes as given, with
// the refinements so far replayed; each fold counts as a round against the same bound, past which
// the fold is refused with a FoldedBandError (a TrimError) saying where.
// A band whose min alpha is below 0.2 where an open curve ends on a boundary or trimming edge
// close to one of its fixed vertices is undone and the operation tried again with the curve
// graded next to those ends (nodes added between the end and its neighbour, on both exact
// surfaces, shared by both meshes; the needles on the short fixed piece get off-centre Steiner
// points), for up to three first-node sizes: the first whose band reaches 0.2 is kept, else
// the best of all, the curve as found included (made again), so no band ends worse than
// without grading. A graded try that fails or folds counts as worse.
// On failure (IntersectionError or TrimError, naming the surfaces and where) both meshes are
// left exactly as they were, handles included (MeshCheckpoint), refinement undone.
// Large meshes are edited side by side on two threads: no one may use them during the call.
// Complexity: that of findIntersectionCurves once per refinement round (plus O(log F) per
// split), then per mesh proportional to the bands, plus the regions around the created faces
// (all of them where the edit joins regions). Where ends are graded the curves are found once
// and the trims (with the refinement replayed) made up to 4 times more.
IntersectOutcome intersectSurfaces(const std::string& nameA, const Surface& a, ShellMesh& meshA,
                                   const std::string& nameB, const Surface& b, ShellMesh& meshB,
                                   const IntersectParameters& parameters);

}  // namespace shellforge
