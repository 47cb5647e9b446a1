#pragma once
// A plain indexed triangle mesh: what faceted import produces and what the faceted Booleans take
// and give. Arrays, not a half-edge structure: a million faces must stay within a few hundred
// bytes each. ShellMesh is built from it where the model needs regions and local edits.
#include <array>
#include <vector>

#include "geometry/types.h"

namespace shellforge {

struct FacetMesh {
    std::vector<Vec3> points;
    // Indices into points; counter-clockwise seen from outside where the mesh is closed and
    // consistently oriented.
    std::vector<std::array<int, 3>> triangles;
};

}  // namespace shellforge
