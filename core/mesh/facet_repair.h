#pragma once
// The repair of a faceted file as read (io/polygon_soup.h) into a clean triangle mesh
// (mesh/facet_mesh.h) and a report in which every defect is counted once, with places, never
// repaired silently.
//
// Steps, in order (each defect is counted by the first step that meets it):
//   1. check the soup: finite coordinates, corner indices in range, well-formed offsets
//      (FacetRepairError otherwise: the readers should have refused such a file);
//   2. weld points within the tolerance (mesh/internal/point_weld.h: deterministic, each point
//      joins the nearest earlier representative within the tolerance, no chain welding);
//   3. drop corners repeated consecutively after welding; polygons left with fewer than 3
//      corners, of zero area, or crossing themselves are degenerate; polygons with more than 3
//      corners are triangulated in their best-fit plane (fan if strictly convex, else
//      constrained Delaunay);
//   4. drop degenerate triangles (a repeated vertex, or three exactly collinear points: all
//      three axis projections collinear by the exact orientation()), then duplicates (the same
//      three vertices in any order, either orientation; the first in the file is kept);
//   5. edges: an edge of exactly two faces is manifold, of one a boundary, of more non-manifold;
//      components are the faces connected through manifold edges;
//   6. orientation per component by a breadth-first walk from its lowest face (neighbours made
//      consistent); a closed component (each of its edges used by exactly two of its faces) is
//      then turned outward (positive signed volume), an open one keeps the orientation of the
//      majority of its faces; a component that cannot be oriented (Moebius) is warned about;
//   7. non-manifold vertices (faces around the vertex fall into more than one group connected
//      through edges at the vertex; the ends of a non-manifold edge are not counted again),
//      boundary loops, area, volume (when every component is closed and orientable: two cubes
//      sharing an edge have a volume, though the mesh is not `closed`), and pairs of faces with
//      a common point other than the vertices or edge they share, candidates from a uniform grid
//      of face boxes, decided exactly (geometry/triangle_intersection.h): self-intersections
//      where they cross (their interiors meet), touching faces where they only touch (a vertex
//      on another face that was not welded to it, a T-junction).
//
// Throws FacetRepairError (what and where: point or polygon index, file line or byte) for a
// non-finite coordinate, an index out of range, malformed offsets or a negative or non-finite
// tolerance; nothing else for any soup (an empty result is an empty mesh and a warning).
// Deterministic: the result depends only on the soup and the tolerance (no hash or thread
// order). O(n) expected for n corners of an ordinary mesh (hash tables, counting sorts, a
// uniform grid), plus the pairs of faces whose boxes touch, plus O(k log k) for each polygon of
// k corners that is not convex. Memory: a few hundred bytes per face, no allocation per face.
// `soup` is only read. Measured (tests/bench/bench_facet_repair, STL-like sphere, one core of
// the shared 2-core development machine): 100k triangles 0.2 s, 1M triangles about 2 s, of which
// the self-intersection pass is 70% (some 9 candidate pairs per face, each an exact test).
#include <optional>
#include <string>
#include <vector>

#include "geometry/error.h"
#include "geometry/types.h"
#include "io/polygon_soup.h"
#include "mesh/facet_mesh.h"
#include "geometry/warning_place.h"

namespace shellforge {

class FacetRepairError : public Error {
public:
    using Error::Error;
};

// Where a defect is: a point in model space and the soup's place of the polygon it belongs to
// (file line, or byte offset when the report's placesAreBytes; -1 when the soup has none).
struct FacetDefect {
    Vec3 point = Vec3::Zero();
    long filePlace = -1;
};

struct FacetImportReport {
    static constexpr std::size_t kMaxPlaces = 10;  // places kept per kind of defect

    std::string format;  // the soup's
    bool placesAreBytes = false;
    int pointsRead = 0, polygonsRead = 0;
    int verticesWelded = 0;          // points merged into another within the tolerance
    int pointsMovedByWeld = 0;       // of those, points not exactly equal to their representative
    double weldTolerance = 0.0;      // the tolerance the repair welded with
    int pointsUnreferenced = 0;      // points no polygon uses (not in the mesh)
    int polygonsTriangulated = 0;    // polygons with more than 3 corners split into triangles
    int degenerateFacesDropped = 0;  // repeated corners, zero area, or a self-crossing polygon
    std::vector<FacetDefect> degenerateFacePlaces;
    int duplicateFacesDropped = 0;  // the same three vertices as an earlier face
    std::vector<FacetDefect> duplicateFacePlaces;
    int facesFlipped = 0;  // turned over for a consistent (and, where closed, outward) orientation
    int nonOrientableComponents = 0;                 // Moebius-like: some faces stay inconsistent
    int nonManifoldEdges = 0;                        // edges of more than two faces
    std::vector<FacetDefect> nonManifoldEdgePlaces;  // edge midpoints
    int nonManifoldVertices = 0;                     // vertices whose faces form more than one fan
    std::vector<FacetDefect> nonManifoldVertexPlaces;
    int boundaryLoops = 0;  // holes and open borders (closed chains of boundary edges)
    int boundaryEdges = 0;
    int selfIntersections = 0;  // pairs of faces that cross (their interiors meet)
    std::vector<FacetDefect> selfIntersectionPlaces;  // a point of each crossing
    // Pairs that touch away from their shared vertices and edges without crossing: a vertex on
    // another face, a T-junction, faces folded onto part of an edge.
    int touchingFaces = 0;
    std::vector<FacetDefect> touchingFacePlaces;
    int components = 0;            // faces connected through manifold edges
    bool closed = false;           // non-empty, every edge of exactly two faces, orientable
    std::optional<double> volume;  // when every component is closed and orientable
    double area = 0.0;
    std::vector<std::string> warnings;  // one sentence per kind of defect, in model terms
    std::vector<WarningPlace> warningPlaces;  // the first place of each kind that has places
};

struct RepairedFacets {
    FacetMesh mesh;  // only the points its triangles use, in the order of the soup's points
    FacetImportReport report;
    std::vector<int> triangleSource;  // per triangle, the index of its polygon in the soup
};

// Wall-clock seconds of the steps, for benchmarks (not part of the deterministic result).
struct FacetRepairTimings {
    double check = 0, weld = 0, split = 0, clean = 0, topology = 0, selfIntersections = 0,
           total = 0;
};

// The repaired mesh and its report (see the steps above). weldTolerance is a distance in model
// units (0: only exactly coincident points weld; negative or non-finite: FacetRepairError).
// `timings`, when given, receives the time each step took.
RepairedFacets repairFacets(const PolygonSoup& soup, double weldTolerance,
                            FacetRepairTimings* timings = nullptr);

// The report of a repair done in a file's own frame, restated for the facets placed by
// p -> linear p + translation, where linear is `scale` times a rotation (scale > 0): places
// moved, area times scale^2, volume times scale^3, the weld tolerance times scale, and the
// warnings written again from the moved places. Counts, components and closedness are those of
// the placed facets (welding within tolerance t in the file frame is welding within scale t
// after it). `empty`: the repaired mesh has no triangle. Never throws. O(places + warnings).
FacetImportReport placedFacetReport(const FacetImportReport& own, const Eigen::Matrix3d& linear,
                                    const Vec3& translation, double scale, bool empty);

}  // namespace shellforge
