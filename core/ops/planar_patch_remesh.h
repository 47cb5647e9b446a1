#pragma once
// The quality pass after a faceted Boolean or imprint: the new triangles (split input triangles,
// whose constrained triangulation without Steiner points leaves slivers) are re-meshed in their
// planes without changing the shape.
//   1. Planar patches: maximal edge-connected sets of triangles that are coplanar with the same
//      facing, grown from the new triangles: exactly (orient3d, geometry/predicates.h), or to
//      rounding (options.planeToleranceUlps), since the points the imprint constructs are off
//      their plane by rounding and an exact test alone splits a drilled plate's top face.
//      An edge stays (bounds a patch) when it is a kept edge (an intersection curve), lies
//      between triangles of different groups (sides of a Boolean, regions), has other than two
//      triangles running it in opposite directions, or its two triangles are not coplanar.
//      Old triangles (isNew == 0) join only within options.oldRings edge steps of a new one, so
//      a patch is the new triangles and a margin, not a whole face that a chain of Booleans
//      keeps growing; a patch whose mesh keeps an unforced triangle below the floor is grown
//      again with 4 times the margin, then with none (patchesWidened).
//   2. A patch with a new triangle below options.remeshBelow and below its input triangle's
//      alpha is meshed anew (the others: nothing to do, patchesGood) in a 2D frame of its plane
//      by the frontal mesher (mesh/frontal_mesher.h), with an isotropic size field graded from
//      the lengths of its boundary edges (a k-d tree over the boundary points: O(log b) a
//      query). The Steiner points per patch are bounded by options.steinerPerElement per
//      boundary point and triangle of the patch; a patch that would need more keeps its
//      triangles (patchesOverBudget). Boundary points and edges are kept
//      exactly, so neighbours stay conforming and a closed manifold mesh stays one; interior
//      points are dropped, Steiner points are mapped back into the plane by their barycentric
//      coordinates in the old triangle holding them (off the plane by rounding only).
//      Before the frontal mesher, a patch bounded by one loop (no constraint, at most 64 points)
//      is triangulated anew on its boundary points alone with the diagonals that maximize its
//      worst alpha (O(b^3)); that mesh is taken when nothing unforced stays below the floor.
//      Otherwise a few Steiner points are inserted into it (ops/internal/small_patch_mesher.h:
//      options.smallPatchSteinerPoints, then twice as many), taken on the same condition; the
//      frontal mesher runs only when that fails too, and the best of the three is kept.
//   3. The new patch mesh replaces the old one only when it is valid (every triangle facing
//      the patch's way), conforms (its open edges exactly the patch's boundary edges, no inner
//      edge doubling one outside: checked on the patch, so a closed manifold mesh stays one
//      with no check over the whole mesh) and its worst triangle is better; otherwise the
//      patch stays as it was.
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "mesh/facet_mesh.h"

namespace shellforge {

struct PlanarRemeshOptions {
    // A patch is re-meshed when one of its new triangles has alpha below this and below the
    // alpha of the input triangle it lies in (when given); otherwise there is nothing to do.
    double remeshBelow = 0.05;
    double floor = 0.05;       // the alpha a triangle is counted against (issue 14's floor)
    double growth = 0.5;       // size grading: size = boundary size + growth * distance
    // Coplanar: exactly (orient3d), or every corner within this many ulps of the coordinates'
    // largest magnitude from the patch's plane (imprint points are rounded off their plane).
    double planeToleranceUlps = 1024.0;
    // Boundary edges shorter than this fraction of the patch's extent (curve points apart by
    // little more than rounding) are not graded from; the slivers on them count as forced.
    double resolvableFraction = 1e-5;
    // Old triangles (not new) join a patch only this many edge steps from a new one, so that a
    // patch is the new triangles and a margin round them, not a whole face grown over a chain
    // of Booleans.
    int oldRings = 2;
    // Per patch: give up (keep the patch as it is, counted in patchesOverBudget) rather than
    // insert more Steiner points than steinerPerElement per boundary point and old triangle of
    // the patch (plus 64), nor more than maxSteinerPoints.
    double steinerPerElement = 16.0;
    int maxSteinerPoints = 200'000;
    int enhancementCycles = 6;  // the frontal mesher's swap and smoothing cycles
    // The frontal mesher's last step works on the triangles below this alpha (FrontalOptions::
    // worstAlpha): 95% of a patch's meshing time at the mesher's default 0.75. The pass aims at
    // slivers (its floor is 0.05), so 0.3: half the pass's time on spheres, the same sphere
    // figures, the deck cut's mean alpha up (0.625 to 0.633); at 0.2 the chain of 20 drilled
    // holes falls to 0.040.
    double worstAlpha = 0.3;
    // A patch mesh still below the floor is meshed again this many times (at most 4), the growth
    // times 0.6, 1.5, 0.36, 2; the best mesh is kept.
    int retries = 4;
    // A patch bounded by one loop whose Steiner-free mesh keeps an unforced triangle below the
    // floor gets at most this many Steiner points from the small-patch mesher (ops/internal/
    // small_patch_mesher.h) before the frontal mesher is tried; 0: none. It stops when every
    // triangle reaches smallPatchTargetAlpha, and tries the smallPatchTried worst ones a step.
    int smallPatchSteinerPoints = 8;
    double smallPatchTargetAlpha = 0.15;
    int smallPatchTried = 1;
};

struct PlanarRemeshStats {
    int patches = 0;          // patches holding a new triangle
    int patchesRemeshed = 0;  // replaced by a better mesh
    int patchesKept = 0;      // re-meshing failed (refused, invalid mesh): left as they were
    int patchesGood = 0;      // nothing to do: every new triangle good enough (remeshBelow)
    int patchesOverBudget = 0;  // left as they were: their mesh would pass the Steiner budget
    int patchesWidened = 0;     // grown again with a wider margin of old triangles (times)
    // Left as they were: the pieces of one input facet with no coplanar neighbour (a facet of a
    // curved faceted surface, such as a sphere's): the input's own tessellation, not a plane to
    // re-mesh, and the bulk of the pass's cost there (thousands of tiny patches).
    int patchesSingleFacet = 0;
    // Of patchesRemeshed: triangulated anew on their boundary points alone (no Steiner point),
    // the diagonals chosen to maximize the worst alpha, which reached the floor or beat the
    // frontal mesh.
    int patchesSteinerFree = 0;
    // Of patchesRemeshed: the Steiner-free mesh with a few Steiner points (small-patch mesher)
    // that reached the floor or beat the frontal mesh.
    int patchesSmallMesh = 0;
    int trianglesBefore = 0, trianglesAfter = 0;  // in the patches re-meshed
    int steinerPoints = 0;
    // Triangles of the patches holding new triangles with alpha below options.floor after the
    // pass, and those of them forced by the patch boundary: a corner at a boundary point whose
    // angle inside the patch is so small that no triangle in that corner reaches the floor, or
    // a boundary edge shorter than the resolvable size (options.resolvableFraction).
    int belowFloor = 0, forcedBelowFloor = 0;
    double minAlphaBefore = 1.0, minAlphaAfter = 1.0;  // over the triangles of those patches
    double seconds = 0.0;
};

// What the pass reads per triangle, asked only for the triangles of the patches it grows (so a
// caller need not build arrays over the whole mesh): which triangles are new, the alpha of the
// input triangle a new one lies in, the input triangle each lies in (any number unique per
// input triangle) and its corners, the group (sides of a Boolean, regions).
class PatchRemeshInput {
public:
    virtual ~PatchRemeshInput() = default;
    // The new triangles (split input triangles), ascending.
    virtual const std::vector<int>& newTriangles() const = 0;
    virtual bool isNew(int t) const = 0;
    // Of the input triangle new triangle t lies in; 1 when not known (a new triangle below
    // remeshBelow is then bad).
    virtual double inputAlpha(int t) const = 0;
    // False: no input facets known (planes are the triangles' own, no patchesSingleFacet).
    virtual bool hasInputFacets() const = 0;
    virtual int inputFacet(int t) const = 0;
    virtual std::array<Vec3, 3> facetCorners(int facet) const = 0;
    virtual int group(int t) const = 0;
};

// What the pass changed: the triangles replaced (ascending), the triangles added in their place
// and, per added triangle, the replaced triangle it lies in (its centroid's), so the caller
// carries per-triangle data over. New points are appended to mesh.points; the interior points
// of re-meshed patches stay in the array unused.
struct PatchReplacement {
    std::vector<int> replaced;
    std::vector<std::array<int, 3>> added;
    std::vector<int> addedParent;
};

namespace boolean_internal {
struct EdgeMates;
}

// Re-meshes the planar patches of `mesh` that hold a new triangle, as above, reading only the
// patches' triangles and their neighbours: `mates` is the mesh's edge adjacency
// (ops/internal/mesh_adjacency.h, built by the caller, which reads it for other work too).
// Planes are those of the input facets when given (a piece the imprint cut a few rounding units
// wide near a facet's edge is not taken for coplanar with the facet across it), and a patch of
// new triangles all from one input facet is left as it is (patchesSingleFacet). `keptEdges`
// (undirected point pairs) say which edges must stay besides the geometric ones and the group
// boundaries. Exactly degenerate triangles (three collinear points) are never part of a patch.
// `mesh.triangles` is left as it was: the changes are returned in `out` (see PatchReplacement).
// Precondition: every index < mesh.points.size(), `mates` built from this mesh. Never throws
// otherwise: a patch the mesher refuses (MeshingError, TriangulationError, e.g. a boundary
// that rounding makes cross itself in the 2D frame) is kept as it was and counted in
// patchesKept.
// Cost: O(p) for the p points (their largest coordinate), then per patch O(k log k) for its k
// triangles and the Steiner points (bounded by options.steinerPerElement * k), times at most 5
// gradings and 3 margins; a patch's margin is bounded by options.oldRings until its mesh misses
// the floor. Nothing outside the patches is scanned per patch, and no array over the triangles
// is built.
PlanarRemeshStats remeshPlanarPatches(FacetMesh& mesh, const PatchRemeshInput& input,
                                      const boolean_internal::EdgeMates& mates,
                                      const std::vector<std::array<int, 2>>& keptEdges,
                                      PatchReplacement& out, const PlanarRemeshOptions& options = {});

// The largest alpha of a triangle that fits in a corner of `angle` radians (its corner there no
// wider): for angles up to pi/3 the isosceles triangle with that apex angle,
// sqrt(3) sin(angle) / (1 + 2 sin^2(angle / 2)); 1 above (an equilateral one fits). O(1), never
// throws.
double bestAlphaWithAngle(double angle);

}  // namespace shellforge
