#pragma once
// A few Steiner points inside a small polygon's triangulation, each where it best lifts the worst
// triangles: the planar quality pass's mesher for small patches (ops/planar_patch_remesh.h).
// A cut quad of a faceted sphere whose best Steiner-free triangulation keeps a sliver (a curve
// point near a corner or an edge) needs a handful of points, not a frontal mesh of dozens at a
// hundred times the cost.
#include <array>
#include <vector>

#include "geometry/types.h"

namespace shellforge::boolean_internal {

struct SmallPatchOptions {
    int maxSteinerPoints = 8;  // at most this many points inserted
    double targetAlpha = 0.15;  // stop when every triangle reaches this alpha
    // Triangles below targetAlpha tried per step, worst first, before giving up: the worst may
    // be forced by the boundary (a sharp corner) while the next one can still be lifted.
    int triedPerStep = 2;
    // When the refinement leaves a triangle below this alpha it is run again with each
    // candidate's point smoothed in its star before candidates are compared (twice the cost; a
    // few more patches reach the floor), and the better mesh is kept.
    double smoothedBelow = 0.05;
};

struct SmallPatchMesh {
    std::vector<Vec2> points;  // the polygon's corners, unchanged and in order, then the inserted
    std::vector<std::array<int, 3>> triangles;  // counter-clockwise, indices into points
};

// Refines `triangles` (counter-clockwise, covering the simple counter-clockwise polygon
// `polygon` with no other corner, e.g. maxMinPolygonTriangulation's) by inserting up to
// options.maxSteinerPoints points strictly inside it. A step takes the triangles below
// options.targetAlpha worst first (options.triedPerStep of them), and for each tries its
// circumcentre, its centroid, the equilateral apex over each of its edges and points along each
// corner's bisector at geometrically growing distances: a candidate strictly inside a triangle
// (exact orientation tests) splits it in three, then interior edges are swapped while a swap
// raises the worse alpha of its two triangles (max-min local swaps; polygon edges are never
// swapped, so the boundary stays exactly the polygon's edges). The best candidate is kept when
// it makes the mesh better in the leximin order of alphas (the sorted alphas compared worst
// first); then the inserted points are smoothed (moved only where their star's worst alpha
// rises and no triangle turns over, so they stay strictly inside). Refinement stops when every
// triangle reaches options.targetAlpha, no tried candidate helps, or the budget is spent; below
// options.smoothedBelow it is run again with every candidate smoothed, the better mesh kept.
// Alpha is measured on the 2D points. The worst alpha is never below the input's. Never throws
// (but std::bad_alloc). Time O(s c t k) for s points, c (about 20) candidates, t tried
// triangles per step and k triangles: meant for tens of corners.
SmallPatchMesh refineSmallPatch(const std::vector<Vec2>& polygon, const std::vector<std::array<int, 3>>& triangles,
                                const SmallPatchOptions& options = {});

}  // namespace shellforge::boolean_internal
