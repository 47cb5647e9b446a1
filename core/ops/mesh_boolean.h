#pragma once
// Booleans of triangle meshes (faceted solids and shells), in named stages the model layer uses
// both for Booleans and for picking regions after an intersection:
//   imprintMeshes  -> two conforming meshes, the intersection curves edges of both
//   findRegions    -> per imprinted mesh, triangles grouped between curves
//   classifyRegions-> each region inside / outside / on the other mesh
//   booleanMeshes  -> the three stages plus selection and merging into one mesh
// Every topological decision (which triangles meet, where a point lies on a triangle, which
// side of a plane) is taken by the exact predicates of geometry/predicates.h on the input
// coordinates. Only the new points (an edge crossing a face, two edges crossing) are
// constructed in floating point, once per point, and shared by index by both meshes.
//
// Robustness rules (internal/boolean_pair.h, internal/boolean_imprint.cpp):
// - A point of b exactly equal to a point of a is that point (same index); no tolerance.
// - A pair of triangles is decided by the orient3d signs of each one's corners against the
//   other's plane: all of one strict sign -> apart; all zero -> coplanar; else transversal.
// - Transversal: the ends of the common segment are the corners on the other plane (located in
//   the other triangle by exact 2D orientation in the projection dropping its dominant normal
//   coordinate) and the edges crossing it (located by three orient3d of the edge against the
//   other's edges). Each end is named by the smallest features of both triangles holding it:
//   a vertex, edge x edge, edge x face. The name is the point's identity on both sides.
// - Coplanar: corners of each in the other, proper edge crossings, and the pieces of each
//   one's edges inside the other, all by exact 2D orientation; the sub-triangles with all
//   corners in the overlap are marked coincident (Same or Opposite normal, exact sign).
// - Shared edges and faces, a vertex on a face, edge or vertex of the other: special cases of
//   the above (a feature of dimension 0 or 1 instead of an interior crossing).
// - Exactly degenerate input triangles (collinear corners) are never split.
// Known limit: surfaces nearly coincident to about 1e-13 relative (e.g. a sphere and itself
// turned by 1e-14 rad) can give rounded new points that cross inside one triangle; the split
// triangle then fails to re-triangulate and a BooleanError says which (no broken output).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "geometry/error.h"
#include "mesh/facet_mesh.h"
#include "ops/boolean_operation.h"
#include "ops/planar_patch_remesh.h"

namespace shellforge {

// Invalid input to a mesh Boolean (a non-finite coordinate, a triangle index out of range), or
// a split triangle the planar triangulator could not re-triangulate (rounded new points that
// cross: nearly degenerate input). what() names the mesh, the element and the coordinates.
class BooleanError : public Error {
public:
    using Error::Error;
};

// How an imprinted triangle lies on the other mesh: apart from it (the usual case) or inside
// a coplanar triangle of it, with the same or the opposite normal.
enum class Coincidence : std::uint8_t { None, Same, Opposite };

struct ImprintTimes {
    double index = 0.0;          // spatial index build and candidate-pair search, s
    double intersect = 0.0;      // exact pair tests and intersection points, s
    double retriangulate = 0.0;  // constrained triangulation of the split triangles, s
};

// Both input meshes re-triangulated along their intersection. a.points and b.points are the
// same array (input points of a, then those of b not exactly equal to a point of a, then the
// new intersection points), so a point index means the same point on both sides; unused
// points are kept so that indices stay stable.
struct ImprintedPair {
    FacetMesh a, b;
    std::vector<int> sourceA, sourceB;  // per output triangle: the input triangle it came from
    std::vector<Coincidence> coincidentA, coincidentB;  // per output triangle
    // Undirected edges (point indices, smaller first) on the intersection of the two surfaces,
    // edges of both a and b: transversal intersection segments and, where faces overlap in one
    // plane, the pieces of either mesh's edges inside the other's faces.
    std::vector<std::array<int, 2>> curveEdges;
    int curveCount = 0;  // connected chains of curveEdges
    int splitTrianglesA = 0, splitTrianglesB = 0;
    long long candidatePairs = 0, intersectingPairs = 0;
    ImprintTimes times;
};

// Imprints each mesh on the other. Input triangles may be open, closed, with holes or several
// components; each mesh must be free of self-intersections and welded (a shared edge uses the
// same two point indices), which the faceted import guarantees. Exactly degenerate input
// triangles (three collinear points) are kept as they are and never split.
// Throws BooleanError for a non-finite coordinate or an index out of range (before any work),
// or when a split triangle cannot be re-triangulated; the inputs are only read.
// Time: O((n + m) log(n + m)) for the index plus, per pair of intersecting triangles, constant
// work, plus the triangulation of the split triangles.
ImprintedPair imprintMeshes(const FacetMesh& a, const FacetMesh& b);

// Connected components of triangles joined across edges shared by exactly two triangles that
// are not curve edges: curves, the mesh boundary and non-manifold edges separate regions.
// Region ids are 0..regionCount-1 in order of their first triangle. O(n).
struct MeshRegions {
    std::vector<int> regionOfTriangle;
    int regionCount = 0;
    // The mesh is closed: every edge has exactly two triangles running it in opposite
    // directions (so its winding number is 0 or 1 off the surface).
    bool closed = false;
};
MeshRegions findRegions(const FacetMesh& mesh, const std::vector<std::array<int, 2>>& curveEdges);

enum class RegionSide : std::uint8_t { Outside, Inside, OnSame, OnOpposite };

// The generalized winding number of `mesh` at p: the sum of the signed solid angles of its
// triangles over 4 pi. 1 inside a closed outward-oriented mesh, 0 outside, fractional for open
// shells. O(triangles).
double windingNumber(const FacetMesh& mesh, const Vec3& p);

// Per region of `imprinted`: OnSame / OnOpposite when its triangles lie in coplanar triangles
// of the other mesh (decided by exact coplanarity at the imprint, see `coincident`), otherwise
// Inside when the winding number of `other` at the centroid of the region's largest triangle
// exceeds 0.5 (that triangle meets `other` at most on its edges, so the centroid is off it).
// O(regions * triangles of other).
std::vector<RegionSide> classifyRegions(const FacetMesh& imprinted, const MeshRegions& regions,
                                        const std::vector<Coincidence>& coincident,
                                        const FacetMesh& other);

struct BooleanTimes {
    double index = 0.0, intersect = 0.0, retriangulate = 0.0;
    double regions = 0.0, classify = 0.0, select = 0.0;
    double quality = 0.0;  // the planar re-mesh of the new triangles (ops/planar_patch_remesh.h)
    double total = 0.0;
};

enum class MeshSource : std::uint8_t { A, B };

struct BooleanResult {
    FacetMesh mesh;                   // compact: every point used
    std::vector<MeshSource> source;   // per triangle
    std::vector<int> sourceTriangle;  // per triangle: the input triangle (of a or b) it came from
    int triangles = 0, curves = 0;
    int regionsA = 0, regionsB = 0;          // regions found on each imprinted mesh
    int keptRegionsA = 0, keptRegionsB = 0;  // regions selected from each
    int components = 0;                      // connected by edges with exactly two triangles
    // Every edge has exactly two triangles that run it in opposite directions.
    bool closed = false;
    double volume = 0.0;  // signed: positive for a closed outward-oriented mesh
    double area = 0.0;
    BooleanTimes times;
    // The quality pass over the triangles the imprint split: patches re-meshed, triangles below
    // the alpha floor after it and how many of them the patch boundary forces.
    PlanarRemeshStats quality;
    std::vector<std::string> warnings;  // e.g. "the intersection of a and b is empty"
};

// a op b. Union keeps a outside b and b outside a (and faces the two share with the same
// normal once, from a); intersection keeps a inside b and b inside a (shared same-normal faces
// once); difference keeps a outside b and b inside a turned inside out (faces shared with
// opposite normals once, from a). The kept triangles are merged into one mesh by point index
// (curve points are shared by construction; no tolerance), so the result has no duplicate
// triangle and no T-junction along the curves. An empty result is an empty mesh with a
// warning, not an error. Throws BooleanError as imprintMeshes does; the inputs are only read.
// `names` are what the warnings call the operands (the model's surface names).
// The triangles of split input triangles are then re-meshed in their planes
// (remeshPlanarPatches: curves, the sides' seams and sharp edges kept, the shape unchanged up to
// rounding of the Steiner points in their planes); sourceTriangle of a re-meshed triangle is the
// input triangle holding its centroid. The pass works on the patches alone: its triangles take
// the replaced ones' slots and its points the dropped ones' (so the result's order is not the
// order of assembly where it re-meshed); its cost is that of the patches, not of the result.
BooleanResult booleanMeshes(const FacetMesh& a, const FacetMesh& b, BooleanOperation op,
                            const std::array<std::string, 2>& names = {"a", "b"});

// Signed volume (divergence theorem) and area of a triangle mesh. O(n).
double meshVolume(const FacetMesh& mesh);
double meshArea(const FacetMesh& mesh);

}  // namespace shellforge
