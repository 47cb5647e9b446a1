#pragma once
// The triangulation of a simple polygon without new points that maximizes its worst triangle:
// the planar quality pass's first try (ops/planar_patch_remesh.h), since most patches a
// faceted Boolean leaves (a cut facet of a curved surface, a quad of two coplanar triangles)
// reach the floor by choosing other diagonals, at a tiny fraction of a frontal mesh's cost.
#include <array>
#include <functional>
#include <vector>

#include "geometry/types.h"

namespace shellforge::boolean_internal {

// `polygon`: the corners of a simple polygon, counter-clockwise, no point repeated (collinear
// runs are allowed: a triangle of three collinear corners is never chosen). `quality(i, j, k)`
// scores the triangle of corners i, j, k (any measure in [0, 1], e.g. alpha on the 3D points).
// Returns polygon.size() - 2 counter-clockwise triangles (corner indices) whose smallest
// quality is the largest over all triangulations with these corners only, ties broken by the
// larger sum; empty when there is none with every triangle of positive area and quality (a
// polygon that is not simple, fewer than 3 corners). Diagonals are tested with exact 2D
// orientation predicates on the given coordinates. Never throws (but std::bad_alloc).
// Time O(n^3), memory O(n^2), for n corners: meant for small polygons.
std::vector<std::array<int, 3>> maxMinPolygonTriangulation(
    const std::vector<Vec2>& polygon, const std::function<double(int, int, int)>& quality);

}  // namespace shellforge::boolean_internal
