#pragma once
// RenderScene: the plain arrays the renderer uploads, built once from an Evaluation (and per
// surface again after an edit). No GL and no OpenMesh here, so the ui can hold a RenderScene,
// and tests can build one by hand.
#include <cstdint>
#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <vector>

#include "camera.h"

namespace shellforge {

struct Evaluation;
struct EvaluatedSurface;

enum class LineKind : std::uint8_t {
    Boundary,  // edges flagged EdgeOnBoundary (and not EdgeOnTrimming)
    Trimming,  // edges flagged EdgeOnTrimming
};

// Polylines chained from flagged mesh edges of one surface: polyline k has the points
// [starts[k], starts[k+1]) (starts has polylineCount() + 1 entries, starts[0] = 0). A closed
// loop repeats its first point at the end.
struct LineSet {
    std::vector<float> positions;          // xyz per point
    std::vector<float> uvs;                // (u, v) per point, continuous across seams
    std::vector<std::uint32_t> vertexIds;  // the ShellMesh vertex index of each point
    std::vector<std::uint32_t> starts{0};
    std::size_t polylineCount() const { return starts.empty() ? 0 : starts.size() - 1; }
    std::size_t pointCount() const { return vertexIds.size(); }
};

// A faceted surface (no exact surface) is drawn flat where neighbouring faces meet at more
// than this angle: its sharp edges, which also get lines.
inline constexpr double kSharpEdgeAngleDeg = 30.0;

struct RenderSurface {
    std::string name;
    // Per vertex of the ShellMesh, in its vertex numbering (all vertices, also those only used
    // by removed faces, so vertex indices need no remapping). A faceted surface's vertices on
    // sharp edges get one copy per fan of faces between sharp edges beyond the first, appended
    // after the ShellMesh's vertices (so vertexCount() may exceed the mesh's), each with the
    // normal of its fan: the faces are flat-shaded across sharp edges, smooth elsewhere.
    std::vector<float> positions;  // xyz
    std::vector<float> normals;    // xyz, unit; the surface's exact normal at the vertex's
                                   // (u,v), turned to agree with the faces' winding; the
                                   // area-weighted face normal where there is no surface
    std::vector<float> uvs;        // (u, v) per vertex
    // Kept (not removed) faces only: triangle k is indices[3k..3k+2], counter-clockwise seen
    // from the side its normal points to.
    std::vector<std::uint32_t> indices;
    std::vector<std::uint32_t> faceIds;     // ShellMesh face index of triangle k
    std::vector<std::int32_t> faceRegions;  // region id of triangle k
    std::vector<float> faceAlphas;          // Lau-Lo alpha of triangle k in [0,1]
    // A frontal surface's (one with a size field): the worst |log2| of the metric lengths of
    // triangle k's edges (metricEdgeLengthDeviation); empty for other surfaces.
    std::vector<float> faceMetricDeviations;
    // The (u,v) mesh for the parameter-space view: point j is (uvPoints[2j], uvPoints[2j+1]);
    // triangle k is uvIndices[3k..3k+2], the same triangle as indices[3k..]. The first
    // vertexCount() points are the vertices' (u,v); faces across a periodic seam get extra
    // points shifted by the period so no triangle spans the whole domain.
    std::vector<float> uvPoints;
    std::vector<std::uint32_t> uvIndices;
    LineSet boundary;
    LineSet trimming;
    // A faceted surface's sharp edges (kSharpEdgeAngleDeg) that are not boundary or trimming
    // edges, next to a kept face; empty for exact surfaces.
    LineSet sharp;
    int regionCount = 0;
    // Bounds of the kept faces' vertices (min > max when there are none).
    glm::dvec3 boxMin{1.0};
    glm::dvec3 boxMax{-1.0};
    // Bounds of uvPoints used by kept faces.
    glm::dvec2 uvMin{1.0};
    glm::dvec2 uvMax{-1.0};

    std::size_t vertexCount() const { return positions.size() / 3; }
    std::size_t triangleCount() const { return indices.size() / 3; }
};

struct RenderScene {
    std::vector<RenderSurface> surfaces;  // in model order: index = surface index everywhere
    glm::dvec3 boxMin{1.0};               // union of the surfaces' boxes
    glm::dvec3 boxMax{-1.0};
    bool empty() const { return !(boxMin.x <= boxMax.x); }
    std::size_t triangleCount() const;
};

// Builds the arrays for every surface of an evaluation. Linear in the mesh size and
// multi-threaded over the vertices (exact normals are the costly part): about 0.3 s for two
// million triangles on two cores. Never throws for a well-formed evaluation; an empty surface
// gives an empty RenderSurface.
RenderScene buildRenderScene(const Evaluation& evaluation);
// One surface, for updating a scene after an edit touched only some surfaces.
RenderSurface buildRenderSurface(const EvaluatedSurface& surface);
// Recomputes a scene's box from its surfaces (after replacing one).
void updateSceneBounds(RenderScene& scene);

// The boundary or trimming polyline nearest to a pixel on screen (ignoring occlusion: compare
// the hit's depth with renderPick() when that matters).
struct LineHit {
    int surface = -1;
    LineKind kind = LineKind::Boundary;
    int polyline = -1;        // index into that LineSet's polylines
    int segment = -1;         // the segment [p_i, p_i+1] of that polyline, i relative to start
    double distancePx = 0.0;  // from the pixel to the segment on screen
    glm::dvec3 world{0.0};    // the segment's point nearest to the pixel
};
// Surfaces whose index is in `skipSurfaces` (hidden ones) are left out.
std::optional<LineHit> nearestLine(const Camera& camera, const glm::dvec2& pixel,
                                   const RenderScene& scene, double radiusPx,
                                   const std::vector<int>& skipSurfaces = {});

}  // namespace shellforge
