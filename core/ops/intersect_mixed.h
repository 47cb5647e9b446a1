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
// The curve: each facet corner within reach of S is put on one side of S (sign of its offset
// along S's normal at its projection); a facet edge with corners on opposite sides is crossed
// once, at the root of S(u,v) = P0 + t (P1 - P0) (Newton, with a regula-falsi search along the
// edge as fallback); a facet with corners on both sides holds the curve between its two
// crossings, with nodes on S and in the facet's plane every ~parameters.spacing x the exact
// mesh's mean edge length. Where a crossing lies on S's continuation beyond a non-periodic
// bound, the curve ends inside that facet where S's border meets the facet's plane. So every
// node lies on S and on its facet to rounding; curves are closed loops, or open chains ending
// on the facets' open border or on S's border. The exact mesh's imprint with the facets
// (imprintMeshes) checks that no place where they meet is missed.
// The faceted mesh is rebuilt with the curve as trimming edges (each cut facet constrained-
// Delaunay re-triangulated in its plane; other faces, earlier trimming edges, regions'
// attributes and removed flags kept); the exact mesh gets the curve through trimAndRemesh (band
// re-meshed in (u,v) and smoothed on S). Regions are found on both and classified against the
// other mesh.
// Surfaces that do not meet: no curve, both meshes untouched, a warning "do not intersect".
// Throws IntersectionError (naming both surfaces and a point) where a node cannot be solved
// (tangency), a node falls outside its facet, the curve branches or stops inside the facets,
// the exact mesh meets the facets where no facet edge is crossed (a loop inside one large facet:
// "not supported yet"), or a cut facet cannot be re-triangulated (the curve through a facet
// corner, crossings that coincide); TrimError (naming the surfaces) from the exact side's band.
// On any failure both meshes are left exactly as they were (the faceted one is only replaced
// at the end, the exact one edited behind a MeshCheckpoint).
// Known limit: facets far coarser than S's curvature (an edge crossed twice by S) are cut as
// their corners' sides say (marching-triangles topology), not as S would.
// Complexity: imprintMeshes of the two meshes (O((n + m) log(n + m)) plus the pairs met), a
// projection onto S per facet corner within reach, a bounded number of Newton steps per node,
// the cut facets' triangulation, a rebuild of the faceted mesh (O(n log n)) and the exact side's
// band; classification O(regions x faces).
MixedIntersectOutcome intersectFacetedWithExact(const std::string& facetedName, ShellMesh& faceted,
                                                const std::string& exactName, const Surface& exact,
                                                ShellMesh& exactMesh,
                                                const IntersectParameters& parameters);

}  // namespace shellforge
