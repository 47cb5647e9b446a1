#pragma once
// The metric frontal mesher of a planar domain (a surface's chart): Lee's metric surface mesh
// generation (README References) with the front advanced Delaunay-style. Nodes are placed by an
// advancing front -- from the front edge of the worst-sized triangle next to the part already
// meshed, at the point that makes a triangle equilateral and of unit size in the metric -- and
// connected by a constrained Delaunay triangulation in the metric (Bowyer-Watson cavities in the
// metric of the inserted node). The triangulation is valid after every insertion, so the front
// never has to test new edges against crossing ones, and closing fronts never leave a gap.
// Then the paper's enhancement: diagonal swaps raising alpha~, metric-length smoothing and
// quality smoothing (a node moved only when the triangles around it get better and none turns
// over). Orientation and in-circle tests that decide topology are exact (geometry/predicates.h).
#include <array>
#include <cstddef>
#include <memory>
#include <vector>

#include "geometry/types.h"
#include "mesh/metric.h"
#include "mesh/structured_mesh.h"  // MeshingError

namespace shellforge {

// What the mesher meshes: the boundary and constraint nodes (fixed: never moved, never removed,
// every one used) and the edges between them.
struct FrontalDomain {
    std::vector<Vec2> points;
    // Directed edges (indices into points) with the domain on their left: outer loops counter-
    // clockwise, holes clockwise. Together they form closed loops.
    std::vector<std::array<int, 2>> boundary;
    // Undirected edges inside the domain that are edges of the result (a crack, a curve where
    // a branch meets); they may end on boundary points or on other constraints' points.
    std::vector<std::array<int, 2>> constraints;
};

// The metric wanted at a chart point (symmetric positive definite, finite). Called only from
// the thread running the mesher, possibly many times at the same point.
class MetricField2 {
public:
    virtual ~MetricField2() = default;
    virtual Metric2 at(const Vec2& p) const = 0;
};

struct FrontalOptions {
    int enhancementCycles = 3;  // each: swaps, metric-length smoothing, quality smoothing
    // Refuse (MeshingError) rather than insert more nodes than this: a metric far too fine for
    // the domain must end in a message, not in a machine out of memory.
    std::size_t maxNodes = 50'000'000;
    // The last enhancement step works on the triangles with alpha~ below this (flips and a local
    // search per free vertex, the bulk of the enhancement's time): a caller that only needs a
    // floor (the Boolean's planar quality pass) may lower it.
    double worstAlpha = 0.75;
};

struct FrontalTimes {
    double front = 0.0;        // seconds: initial triangulation and node insertion
    double enhancement = 0.0;  // seconds: swaps and smoothing
};

struct FrontalResult {
    // domain.points first, unchanged and in order, then the inserted nodes.
    std::vector<Vec2> points;
    // Counter-clockwise in the chart, covering the domain exactly; every boundary and constraint
    // edge is an edge of the result.
    std::vector<std::array<int, 3>> triangles;
    FrontalTimes times;
};

// Meshes the domain in the metric. Throws TriangulationError (mesh/constrained_triangulation.h)
// for a domain that is not one (loops that do not close, cross or run the wrong way, points
// outside, coincident points), MeshingError when options.maxNodes would be exceeded or the
// metric is not finite and positive definite at a node. Deterministic: the same input gives the
// same mesh. O(n log n) for n nodes. A new node is placed only strictly inside the domain and
// at least 0.6 (metric length) from the nodes round it, so boundary spacing far from the
// metric's gives poor triangles along that boundary, never an invalid mesh.
FrontalResult meshFrontal(const FrontalDomain& domain, const MetricField2& metric, const FrontalOptions& options = {});

// A metric carried by a triangulation, the previous adaptive pass: per-vertex metrics
// interpolated inside the triangle holding the point (log-Euclidean: exp of the barycentric mix
// of the logarithms, so the interpolated metric stays SPD and sizes vary geometrically), found by
// walking from the triangle found last. A point outside every triangle gets the metric of the
// nearest vertex of the triangle the walk ended at.
class BackgroundMetric final : public MetricField2 {
public:
    // Copies the mesh (counter-clockwise triangles, as meshFrontal makes them). Throws
    // MeshingError when there is not one metric per point, a metric is not finite and positive
    // definite (naming the vertex), a triangle names a missing point or there are no triangles.
    // O(n log n).
    BackgroundMetric(const FrontalResult& mesh, std::vector<Metric2> vertexMetrics);
    ~BackgroundMetric() override;
    // Bounds the metric's variation (H-correction, Borouchaki et al.): along every edge the size
    // in any direction grows by at most the factor `growth` (> 1) per unit of metric length,
    // shrinking the larger side, iterated until no edge changes. O(edges x iterations).
    // Throws MeshingError (nothing changed) unless growth is finite and > 1. Returns how many
    // vertices got a size more than 1% smaller in some direction: 0 means the metric already
    // grows within the bound, and another pass on it would mesh the same metric again.
    std::size_t limitGrowth(double growth);
    // Throws MeshingError for a non-finite p. O(1) for a point near the last one asked, O(sqrt n)
    // walking steps otherwise.
    Metric2 at(const Vec2& p) const override;
    const std::vector<Metric2>& vertexMetrics() const;

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

}  // namespace shellforge
