#pragma once
// A point of a mesh standing for its middle: where a new attractor or zone box is placed. The
// middle of a surface's parameter square can lie in a hole or outside a trimmed domain; the
// mesh vertex nearest to the centroid of the mesh's area is always on what is meshed.
#include <optional>

#include "geometry/types.h"
#include "mesh/shell_mesh.h"

namespace shellforge {

// The centroid of the area of the live faces of regions not removed (each face's centroid
// weighted by its area; the plain mean of the face centroids when every face has zero area).
// nullopt when there is no such face. Never throws; O(faces).
std::optional<Vec3> areaCentroid(const ShellMesh& mesh);

// The vertex of those faces nearest to areaCentroid(mesh) (of vertices at the same distance,
// the lowest index wins). nullopt when there is no such face. Never throws; O(faces + vertices).
std::optional<Vec3> vertexNearestAreaCentroid(const ShellMesh& mesh);

}  // namespace shellforge
