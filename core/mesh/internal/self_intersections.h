#pragma once
// Pairs of faces of a triangle mesh that meet other than at the vertices or edge they share, for
// the facet repair and the faceted Booleans.
#include <functional>
#include <vector>

#include "mesh/internal/facet_topology.h"

namespace shellforge::internal {

// Calls onPair(f, g, point) for each such pair (f < g, in order of f then g), with a point of
// their intersection (approximate, for messages), and returns their number. Candidates are the
// pairs whose boxes touch, from a hashed uniform grid of face boxes (cells as wide as the mean
// box; faces covering more than 64 cells go through a packed R-tree instead). The test is exact
// (geometry/triangle_intersection.h): faces with no common vertex count when they have any
// common point (crossing or touching), faces with one common vertex when they have another
// common point, faces with a common edge when they fold onto each other (coplanar, same side).
// O(n) expected for ordinary meshes plus the touching pairs. Triangles must not be degenerate.
int findSelfIntersections(const std::vector<Vec3>& points, const std::vector<Triangle>& triangles,
                          const std::function<void(int, int, const Vec3&)>& onPair);

// The exact test above for one pair of faces of the mesh.
bool facesIntersect(const std::vector<Vec3>& points, const Triangle& a, const Triangle& b);

}  // namespace shellforge::internal
