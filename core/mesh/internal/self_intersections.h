#pragma once
// Pairs of faces of a triangle mesh that meet other than at the vertices or edge they share, for
// the facet repair and the faceted Booleans.
#include <functional>
#include <vector>

#include "mesh/internal/facet_topology.h"

namespace shellforge::internal {

// Calls onPair(f, g, point, crosses) for each such pair (f < g, in order of f then g), with a
// point of their intersection (approximate, for messages) and whether they cross (their relative
// interiors meet: trianglesCross) or only touch (a corner on the other face, a T-junction, a
// fold along part of an edge). Candidates are the pairs whose boxes touch, from a hashed uniform
// grid of face boxes (cells as wide as the median box; faces covering more than 64 cells go
// through a packed R-tree instead). The tests are exact (geometry/triangle_intersection.h): faces
// with no common vertex meet when they have any common point, faces with one common vertex when
// they have another, faces with a common edge when they fold onto each other (coplanar, same
// side). O(n) expected for ordinary meshes plus the touching pairs. Triangles must not be
// degenerate.
struct SelfIntersectionCounts {
    int crossing = 0, touching = 0;
};
SelfIntersectionCounts findSelfIntersections(
    const std::vector<Vec3>& points, const std::vector<Triangle>& triangles,
    const std::function<void(int, int, const Vec3&, bool)>& onPair);

// The exact tests above for one pair of faces of the mesh: they meet other than at what they
// share, and (facesCross) their relative interiors meet.
bool facesIntersect(const std::vector<Vec3>& points, const Triangle& a, const Triangle& b);
bool facesCross(const std::vector<Vec3>& points, const Triangle& a, const Triangle& b);

}  // namespace shellforge::internal
