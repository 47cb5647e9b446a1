#pragma once
// Triangles of one planar (or nearly planar) polygon in space, for the facet repair.
#include <array>
#include <vector>

#include "geometry/types.h"
#include "mesh/constrained_triangulation.h"

namespace shellforge::internal {

// Reused buffers, so that splitting a million quads allocates nothing per polygon.
struct PolygonSplitScratch {
    std::vector<Vec2> projected;
    PlanarDomain domain;
};

// Appends to `out` triangles (indices taken from `corners`, oriented as the polygon) that cover
// the polygon with corners points[corners[0..n-1]] (n >= 3, no two consecutive corners equal).
// The polygon is projected on the axis plane most nearly parallel to it (the dominant component
// of its Newell normal; dropping a coordinate is exact, so orientation() decides exactly in the
// projection). Strictly convex polygons become a fan from the first corner; others go to
// triangulateDomain. Returns false and appends nothing when the polygon has no area (zero Newell
// normal) or cannot be triangulated (it crosses itself or repeats a corner in its projection).
bool splitPolygon(const std::vector<Vec3>& points, const int* corners, int n,
                  std::vector<std::array<int, 3>>& out, PolygonSplitScratch& scratch);

}  // namespace shellforge::internal
