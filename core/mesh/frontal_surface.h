#pragma once
// Frontal (metric advancing-front) meshing of a whole surface: the chart, the boundary and the
// trimming curves discretized at unit metric length, the planar frontal mesher
// (mesh/frontal_mesher.h) in the chart with the surface metric J^T M3 J, adaptive passes, and the
// result welded into a ShellMesh (seams, poles and apexes one vertex each, cracks with their
// nodes doubled). Charts: (u,v) itself; a collapsed side (a sphere's pole, a cone's apex, a
// collapsed Coons side) is the centre of a polar chart, regular there, so no triangle degenerates;
// a surface with two collapsed sides is meshed in two such charts that share the curve between
// them.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "geometry/curve.h"
#include "geometry/surface.h"
#include "mesh/frontal_mesher.h"
#include "mesh/quality.h"
#include "mesh/shell_mesh.h"
#include "mesh/size_field.h"

namespace shellforge {

// A model curve that bounds or trims a surface, with its nodes: curve parameters, increasing from
// 0 to 1, decided once for every surface that uses the curve (metricCurveNodes) so that the
// surfaces' meshes share them.
struct FrontalCurve {
    std::string name;             // for messages
    const Curve* curve = nullptr;  // not owned
    std::vector<double> nodes;
};

struct FrontalSurfaceInput {
    const Surface* surface = nullptr;  // not owned
    const SizeField* size = nullptr;   // not owned
    double tolerance = 0.0;            // the model tolerance: two points closer are one
    // The node parameters of the four sides of the unit square where the caller fixes them (a
    // Coons side whose curve other surfaces share), as SideParameters: bottom and top are u
    // values along v = 0 and v = 1, left and right v values along u = 0 and u = 1, increasing
    // from 0 to 1. A side left unset is discretized here at unit metric length. Ignored for a
    // trimmed surface (`outer` given) and for seams and collapsed sides.
    std::array<std::optional<std::vector<double>>, 4> sides;  // bottom, right, top, left
    // Trimming: the outer loop's curves in loop order (each in either direction: found from the
    // ends); empty: the surface's natural boundary. Holes: loops of curves inside it. Cracks:
    // curves inside the domain the mesh follows with their nodes doubled. Each curve's points
    // are projected onto the surface by Newton; a curve farther from the surface than the
    // tolerance is an error naming it.
    std::vector<FrontalCurve> outer;
    std::vector<std::vector<FrontalCurve>> holes;
    std::vector<FrontalCurve> cracks;
    // At most this many passes after the first, each on the previous mesh as background with the
    // metric's growth bounded; they stop when the bound corrects nothing (converged).
    int adaptivePasses = 2;
    FrontalOptions mesher;
};

struct FrontalStageTimes {
    double boundary = 0.0;  // seconds: chart, projection and discretization of the curves
    std::vector<FrontalTimes> passes;  // the first pass, then each adaptive pass
    double weld = 0.0;      // building the ShellMesh
};

// What the report states of a frontal mesh.
struct FrontalQuality {
    QualityStats alpha;            // Lau-Lo alpha of the 3D triangles (mesh/quality.h)
    double metricAlphaMean = 0.0;  // alpha~ in the size field's metric (mesh/metric.h)
    double metricAlphaMin = 0.0;
    std::size_t edges = 0;
    double edgesNearUnit = 0.0;    // share of edges with metric length in [0.7, 1.3]
    double edgesWithinSqrt2 = 0.0; // share in [1/sqrt(2), sqrt(2)]
};

struct FrontalSurfaceReport {
    std::size_t elements = 0;
    FrontalStageTimes times;
    FrontalQuality quality;
};

// The surface's frontal mesh: boundary edges (natural boundary, trimming loops, crack sides)
// flagged EdgeOnBoundary, one region, periods as the surface's, face R-tree built, faces
// counter-clockwise about S_u x S_v. Throws MeshingError naming the curve or side and what is
// wrong: a curve off the surface, loops that do not close or cross themselves or each other, a
// hole outside the outer loop, a crack crossing a loop, more nodes than options.maxNodes; nothing
// is built then.
//
// Charts and their limits: an untrimmed surface is meshed in (u,v) (seams as two boundary sides
// with the same nodes, welded after), in a polar chart centred on a collapsed side (a disk when
// the direction along it is periodic, the pole then an isolated fixed node of the domain;
// otherwise a sector of the apex angle), or, with two opposite collapsed sides, in two polar
// charts meeting at the middle parameter line. A trimmed surface (`outer` given) is meshed in
// (u,v) unwrapped along the outer loop, which must keep off collapsed sides; an outer loop that
// winds once around one closed direction (a cylinder trimmed by two rings, the other a hole)
// bounds a band, meshed in its log-polar chart (an annulus; the winding holes' rings inside it).
// A loop winding around both directions or more than once is a MeshingError. Holes and cracks
// of an untrimmed surface must not cross its seams or the line between two polar charts
// (MeshingError naming the curve);
// cracks lie strictly inside the domain, their tips single vertices. Curves without nodes get
// them from metricCurveNodes on this surface alone. Boundary vertices are S at the curve nodes'
// projections (within the tolerance of the curve points). Cost: the planar mesher's per chart
// and pass, plus the crossing checks of the b boundary and crack edges (a sweep in x: about
// O(b log b) for loops of even edges, O(b^2) at worst).
ShellMesh meshFrontalSurface(const FrontalSurfaceInput& input, FrontalSurfaceReport* report = nullptr);

// A surface that uses a curve, with its size field: the curve's nodes are spaced at unit length
// in the finest of its users' metrics.
struct CurveUser {
    const Surface* surface = nullptr;
    const SizeField* size = nullptr;
};
// Node parameters of `curve` (0 = t_0 < ... < t_n = 1) at unit metric length in the finest of
// the users' metrics at each point (curvature sizes taken from each surface at the curve's
// projection onto it), n = max(1, round(metric length)) and at least 3 for a closed curve.
// Throws MeshingError naming the curve when it is off a user's surface by more than the tolerance,
// has no geometry or no user, or would need more than 50,000,000 nodes. The length is integrated
// on adaptively bisected samples (each piece short in the metric and agreeing with its halves).
std::vector<double> metricCurveNodes(const FrontalCurve& curve, const std::vector<CurveUser>& users, double tolerance);

// The quality of a mesh against a size field, as FrontalSurfaceReport states it; faces of
// removed regions are skipped. For a remeshed region too. Measured in 3D: an edge's metric
// length from the size field's metrics at its two ends (curvature taken at the vertices' (u,v)),
// alpha~ with the metrics restricted to the triangle's plane. Never throws; O(V + F) metric
// evaluations.
FrontalQuality frontalQuality(const ShellMesh& mesh, const Surface& surface, const SizeField& size);

}  // namespace shellforge
