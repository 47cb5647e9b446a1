#pragma once
// Welding of points within a distance, for the facet repair (mesh/facet_repair.h).
#include <vector>

#include "geometry/types.h"

namespace shellforge::internal {

// For each point, the index of the point it is welded to (itself for a representative). Points
// are taken in index order; each joins the nearest representative within `tolerance` (ties: the
// lowest index) or becomes one. Representatives are never welded to each other, so a cluster is
// within `tolerance` of its first point: a chain of points each close to the next does not weld
// far beyond the tolerance (the price: two points closer than the tolerance can stay apart when
// each is nearer another representative). tolerance 0 welds exactly coincident points only
// (0.0 and -0.0 coincide). Deterministic; O(n) expected: exact duplicates by one hash table,
// then the distinct points in a hashed uniform grid of cells 2 * tolerance wide, where a point
// needs to look at 2 cells per axis (8, not the 27 of cells as wide as the tolerance). Points
// must be finite (the caller checks).
std::vector<int> weldPoints(const std::vector<Vec3>& points, double tolerance);

}  // namespace shellforge::internal
