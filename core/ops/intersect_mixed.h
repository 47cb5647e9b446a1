#pragma once
// The intersect operation between a faceted surface (a triangle mesh with no (u,v), e.g. an
// imported hull) and an exact one (a surface with its mesh): the curve is computed on the exact
// surface and on the facets (Newton to rounding), imprinted on the facets by re-triangulating
// each cut facet in its plane, and inserted into the exact side's mesh by its trimming band
// (trim_remesh.h), so that both meshes share the curve nodes.
#include <string>
#include <vector>

#include "geometry/surface.h"
#include "ops/intersect.h"
#include "ops/mesh_boolean.h"

namespace shellforge {

struct MixedIntersectOutcome {
    // Curves as they stand in both meshes, A the faceted side and B the exact one: uvB on the
    // exact surface, uvA empty (facets have no (u,v)); facesChangedA the facets split,
    // regionsA/B the regions after. Band quality (bandBefore/After) is the exact side's band.
    IntersectOutcome intersect;
    // Per region after the operation: where it lies with respect to the other mesh (generalized
    // winding number: meaningful where the other mesh is closed).
    std::vector<RegionSide> sideFaceted, sideExact;
    int splitFacets = 0;  // facets re-triangulated along the curve
    QualityStats facetQuality;  // alpha of the triangles they were split into (no smoothing: facets stay flat)
    // Measured over every curve node: its distance to the exact surface (|S(u,v) - node|) and to
    // the plane of the facet (or facets, for a node on a facet edge) holding it.
    double maxDistanceToSurface = 0.0, maxDistanceToFacetPlane = 0.0;
    double imprintSeconds = 0.0;  // the seed imprint of the exact side's mesh with the facets
    double newtonSeconds = 0.0;   // exact nodes
    double facetSeconds = 0.0;    // facet re-triangulation and rebuild
};

// Intersects the faceted mesh `faceted` (no surface; its live faces, removed regions included)
// with the exact surface `exact` meshed by `exactMesh`.
// The curve: where S crosses an edge of the facets, the node solves S(u,v) = P0 + t (P1 - P0)
// (Newton from the crossing of the exact side's mesh with the facets, found by imprintMeshes);
// inside a facet, nodes on S and the facet's plane, spaced at about parameters.spacing x the
// exact side's mean edge length. Every node lies on S and on its facet to rounding.
// The faceted mesh is rebuilt with the curve as trimming edges (each cut facet constrained-
// Delaunay re-triangulated in its plane; other faces, regions' attributes and removed flags
// kept); the exact mesh gets the curve through trimAndRemesh (band re-meshed and smoothed on S).
// Regions are found on both and classified against the other mesh.
// Surfaces that do not meet: no curve, both meshes untouched, a warning "do not intersect".
// Throws IntersectionError (naming both surfaces and a point) where a node cannot be solved
// (tangency, the curve through a facet vertex or along a facet edge, a node outside its facet),
// for curves that branch, and where the curve crosses the exact mesh's boundary (open curves
// ending on the exact side are not supported yet); TrimError from the exact side's band;
// TriangulationError wrapped in IntersectionError for a facet that cannot be re-triangulated.
// On any failure both meshes are left exactly as they were (the faceted one is only replaced
// at the end, the exact one edited behind a MeshCheckpoint).
// Complexity: imprintMeshes of the two meshes (O((n + m) log(n + m)) plus the pairs met), a
// constant number of Newton solves per node, the cut facets' triangulation, a rebuild of the
// faceted mesh (O(n log n)) and the exact side's band; classification O(regions x faces).
MixedIntersectOutcome intersectFacetedWithExact(const std::string& facetedName, ShellMesh& faceted,
                                                const std::string& exactName, const Surface& exact,
                                                ShellMesh& exactMesh,
                                                const IntersectParameters& parameters);

}  // namespace shellforge
