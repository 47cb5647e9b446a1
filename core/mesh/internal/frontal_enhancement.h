#pragma once
// The enhancement stage of meshFrontal (Lee's metric surface meshing, mesh/frontal_mesher.h):
// diagonal swaps raising the smaller alpha~ of the two triangles, metric-length smoothing and
// quality smoothing of the free nodes. Each stage keeps every triangle strictly counter-clockwise
// (exact orientation) and never moves a vertex below `fixedCount` nor flips a constrained edge.
#include "mesh/internal/frontal_triangulation.h"

namespace shellforge::frontal {

// The metric at a chart point, checked (finite SPD) by the caller's function.
using MetricAt = SymMetric (*)(const void* context, const Vec2& p);

// alpha~ of every live triangle by slot, kept current by the stages below (a flip reuses its
// two slots, a move rewrites its ring's), so no stage recomputes a triangle that did not change.
struct TriangleQualities {
    std::vector<double> alpha;
    // Computes every live triangle's. O(triangles).
    void compute(const Triangulation& mesh);
};

// The stages look only at what changed: `changed` (one flag per vertex) holds the vertices
// near a flip or a significant move; a stage looks at the vertices in it or in `active` (the
// previous cycle's changes) and adds to it. `qualities` must be current on entry and is on exit.

// Flips every unconstrained edge of a triangle with a changed vertex whose flip raises min
// alpha~ of its two triangles, pass after pass until none does (at most `maxPasses`). Returns
// the number of flips. O(edges x passes).
int swapDiagonals(Triangulation& mesh, TriangleQualities& qualities, int maxPasses,
                  const std::vector<char>& active, std::vector<char>& changed);

// Moves each free vertex to the metric-length-weighted centroid of its neighbours (the edges'
// metric lengths balance there), when no triangle turns over and the worst alpha~ round it does
// not drop far. Returns the number of moves. O(vertices).
int smoothMetricLength(Triangulation& mesh, TriangleQualities& qualities, int fixedCount,
                       MetricAt metricAt, const void* context, const std::vector<char>& active,
                       std::vector<char>& changed);

// Moves each free vertex toward the mean of the points that would make each surrounding
// triangle equilateral in the metric, when the worst alpha~ round it rises and none turns over.
// Returns the number of moves. O(vertices).
int smoothQuality(Triangulation& mesh, TriangleQualities& qualities, int fixedCount,
                  MetricAt metricAt, const void* context, const std::vector<char>& active,
                  std::vector<char>& changed);

// The last step, for the few triangles with alpha~ below `threshold`: flips of their edges and
// a local search for each free vertex of theirs (the point maximizing the worst alpha~ of its
// ring), `rounds` times. A change is kept only when the worst alpha~ of the triangles it
// touches rises and none turns over (exact orientation). Returns the number of changes.
// O(triangles) to find them, then O(1) per bad triangle and round.
int improveWorst(Triangulation& mesh, TriangleQualities& qualities, int fixedCount,
                 MetricAt metricAt, const void* context, double threshold, int rounds);

}  // namespace shellforge::frontal
