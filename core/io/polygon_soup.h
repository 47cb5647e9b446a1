#pragma once
// Faceted files read as they are written: points and polygons, nothing repaired. The repair
// (welding, orientation, degenerate and duplicate faces) is mesh/facet_repair's job, so that
// every defect is counted once, in one place, and reported.
#include <string>
#include <vector>

#include "geometry/types.h"

namespace shellforge {

struct PolygonSoup {
    std::vector<Vec3> points;
    // Polygon k has the corners corners[offsets[k]] .. corners[offsets[k+1] - 1], indices into
    // points, in the file's order (3 or more; orientation as written). offsets has one entry more
    // than there are polygons (compressed rows: one allocation for a million faces).
    std::vector<int> offsets{0};
    std::vector<int> corners;
    // Per polygon, where it starts in the file: the line (text formats, 1-based) or the byte
    // offset (binary formats), for messages about a defect the repair finds.
    std::vector<long> polygonPlace;
    bool placesAreBytes = false;
    std::string format;  // what was read, for the report: "STL binary", "OBJ", "VRML 2.0", ...

    std::size_t polygonCount() const { return offsets.size() - 1; }
};

}  // namespace shellforge
