#pragma once
// One region of a surface's mesh meshed again by the frontal mesher (the "remesh" operation):
// after an intersection, a deck's region around a column hole gets elements graded by a size
// field. Every node on the region's boundary (surface boundary, trimming curves, the edges it
// shares with other regions) is kept, with its handle, so the neighbours stay conforming; the
// region keeps its id and attributes, the boundary edges their flags.
#include <cstddef>

#include "geometry/surface.h"
#include "mesh/frontal_mesher.h"
#include "mesh/frontal_surface.h"
#include "mesh/shell_mesh.h"
#include "mesh/size_field.h"
#include "geometry/warning_place.h"

namespace shellforge {

struct RegionRemeshResult {
    std::size_t facesRemoved = 0, facesAdded = 0;
    std::vector<FrontalTimes> passes;  // the first pass, then each adaptive pass
    double seconds = 0.0;              // end to end
    FrontalQuality quality;            // of the new faces
    // Where the kept boundary nodes are spaced far from what the size field asks (the elements
    // along them cannot be good there): the worst ratio and where.
    std::vector<std::string> warnings;
    std::vector<WarningPlace> warningPlaces;  // their points (the surface is the operation's)
};

// Meshes again the region holding face `seed` (its faces connected across edges that are
// neither boundary nor trimming edges, found from the seed: the cost is the region's, not the
// mesh's) with the surface metric of `size`, with `passes` adaptive passes after the first, in one
// planar chart: (u,v) unwrapped; for a band that wraps around a periodic direction (a cylinder's
// region with a branch's hole) an annulus, angle 2 pi u (or v), radius exponential in the other
// parameter (log-polar, frontal_surface::Chart::logPolarBand); for a region round one pole or
// apex of a surface periodic along it, the polar disk centred there (the pole or apex kept as a
// node). A region wrapping around both directions (a torus less a hole) is first cut open along
// a parameter line at least half a size (metric length) from its kept nodes, with new nodes at
// unit metric length shared by both sides, then meshed as a band. A region round both poles of
// a surface periodic along them (a sphere less a nozzle's hole) is cut along a line of the
// parameter running from pole to pole (a latitude) in the widest gap of its kept nodes, new nodes
// at unit metric length shared by both sides, each side then meshed in the polar disk of its
// pole (the report covers both). Throws MeshingError when none of these holds the region: it
// touches two poles that are not the ends of one periodic direction, or a pole and wraps the
// other way, or both poles with no latitude half a size clear of its kept nodes (or only ones
// so near a pole that their few nodes would cut across kept nodes), or wraps both ways with no
// parameter line clear of its kept nodes; TriangulationError/MeshingError from the mesher. On a
// throw the mesh is unchanged. Cost: the region's faces, the mesher's O(n log n) per pass (per
// piece), the latitude's choice O(64 x the kept nodes) metric evaluations.
RegionRemeshResult remeshRegion(ShellMesh& mesh, TriMesh::FaceHandle seed, const Surface& surface,
                                const SizeField& size, int passes, const FrontalOptions& options = {});

}  // namespace shellforge
