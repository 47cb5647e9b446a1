#pragma once
// How far a mesh's edges are from the lengths a size field asks for: per face the worst
// |log2 l| over its three edges, l the edge's metric length (1 is the wanted size, 2 twice as
// long, 0.5 half as long). The quality view colours frontal surfaces by it.
#include <vector>

#include "geometry/surface.h"
#include "mesh/shell_mesh.h"
#include "mesh/size_field.h"

namespace shellforge {

// One value per face of the mesh (ShellMesh face numbering, deleted faces included, at 0): the
// largest |log2 l| of the face's edges, where l is the 3D edge vector's length in the size
// field's metrics at its two ends (combined as frontalQuality combines them, the curvature size
// taken at the vertices' (u,v), 0 where a vertex has no finite (u,v), e.g. off the surface after
// an extrusion). A degenerate edge (l = 0) gives +infinity. Never throws; O(V + E) metric
// evaluations.
std::vector<float> metricEdgeLengthDeviation(const ShellMesh& mesh, const Surface& surface, const SizeField& size);

}  // namespace shellforge
