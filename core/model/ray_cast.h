#pragma once
// Ray casting onto an evaluated model: which surface a ray meets first, and where. The GUI
// turns a pixel into a ray with its camera and asks here (the sketch tool's strokes).
#include <cstddef>
#include <optional>
#include <vector>

#include "geometry/types.h"
#include "mesh/shell_mesh.h"
#include "model/document.h"

namespace shellforge {

struct ModelRayHit {
    std::size_t surface = 0;  // index into Evaluation::surfaces
    ShellMesh::RayHit hit;    // face, t, point, barycentric
};

// The nearest hit of the ray origin + t direction, 0 < t <= maxT, over every surface's mesh
// (ShellMesh::rayCast on each). Faces of removed regions are passed through: the user does
// not see them, so a stroke drawn over a hole lands on what is behind it. On equal t the
// surface earlier in the model wins. nullopt on a miss, on maxT <= 0 and on a
// zero or non-finite direction. direction need not be unit (t is in its units). Never throws;
// O(S log F) for S surfaces plus the faces whose boxes the segment meets. Surfaces whose
// index is in `skipSurfaces` are passed through (the GUI's hidden ones).
std::optional<ModelRayHit> castRay(const Evaluation& evaluation, const Vec3& origin,
                                   const Vec3& direction, double maxT, const std::vector<int>& skipSurfaces = {});

}  // namespace shellforge
