#pragma once
// A faceted surface as the model holds it: a ShellMesh (so that regions, removal, attributes,
// picking, extrusion and the exports work on it as on a patch) built from plain triangles.
// Its vertices have no (u,v): every one is NaN, which the mesh operations read as "off any
// exact surface" (new points stay on the facets).
#include <array>
#include <cstddef>
#include <vector>

#include "mesh/facet_mesh.h"
#include "mesh/shell_mesh.h"

namespace shellforge {

struct FacetShellOptions {
    // Edges (point index pairs of the input, either order) to flag EdgeOnTrimming: the curves
    // an intersection or a Boolean imprinted. They separate regions.
    const std::vector<std::array<int, 2>>* trimmingEdges = nullptr;
    // Region id per triangle (ids 0..n-1); unset: regions found from the edge flags.
    const std::vector<int>* triangleRegion = nullptr;
    // Oriented-manifold triangles (every edge with one triangle, or two in opposite directions;
    // each vertex's triangles one fan) are linked directly, in linear time, into the half-edge
    // mesh OpenMesh's add_face would build from them one by one (the same numbering of edges
    // and half-edges, the same next/previous links and vertex half-edges; test_facet_shell
    // checks it). False: add_face always (for that comparison). Other triangles take add_face.
    bool directLinking = true;
};

struct FacetShell {
    ShellMesh mesh;
    // Face handle index per input triangle (the triangle order is kept: face k is triangle k).
    // Vertices duplicated so that the half-edge mesh could hold a triangle at a non-manifold
    // edge or vertex (the triangle is then attached by its other edges only).
    std::size_t verticesDuplicated = 0;
};

// Every triangle becomes face k (same order); the points the triangles use become the vertices,
// in point order (points no triangle uses are left out; duplicates appended after). Edges with one face are flagged EdgeOnBoundary (the open borders of a shell),
// those in options.trimmingEdges EdgeOnTrimming; regions from options or findRegions(); the face
// index is deferred (ShellMesh::deferFaceIndex: built when first needed). Triangles must be valid (indices in range, three distinct corners): repaired
// input (mesh/facet_repair) is. Throws std::invalid_argument otherwise. O(n log n).
FacetShell buildFacetShell(const FacetMesh& facets, const FacetShellOptions& options = {});

// A faceted mesh `before` imprinted with curves, rebuilt from its imprinted triangles:
// `trimming` (indices into imprinted.points) become trimming edges, and each new region takes
// the attributes and removed flag of the region of `before` its triangles came from
// (source[t]: the triangle of keptFacets(before) that triangle t of `imprinted` is a piece
// of; sourceRegion[s]: that triangle's region). O(triangles).
ShellMesh reimprintedFacetShell(const ShellMesh& before, const FacetMesh& imprinted, const std::vector<int>& source,
                                const std::vector<int>& sourceRegion,
                                const std::vector<std::array<int, 2>>& trimming);

// The kept faces (regions not removed) of a ShellMesh as plain triangles, with their region per
// triangle when `triangleRegion` is given; vertices renumbered densely. O(n).
// With `includeRemoved`, every live face (for edits that keep removed regions as they are).
FacetMesh keptFacets(const ShellMesh& mesh, std::vector<int>* triangleRegion = nullptr,
                     bool includeRemoved = false);

}  // namespace shellforge
