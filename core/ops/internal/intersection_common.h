#pragma once
// What the two stages of findIntersectionCurves share (private to core/ops): each mesh as the
// intersection sees it (Side), the simplices points are classified on, the canonical points the
// points stage hands to the curve builder, the tolerances, and the face geometry in (u,v) both
// stages measure with.
//   stage 1, intersection_points.cpp:        prepareSides, findIntersectionPoints
//   stage 2, intersection_curve_builder.cpp:  buildCurves
//   the driver, intersection_curves.cpp:      findIntersectionCurves
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "geometry/chart.h"
#include "geometry/surface.h"
#include "geometry/warning_place.h"
#include "mesh/shell_mesh.h"
#include "ops/intersection_curves.h"

namespace shellforge::internal::intersection {

using namespace mesh_handles;

// A curve that crosses an edge twice but strays beyond it by less than this fraction of the
// distance between the crossings is accepted (it runs nearly along the edge): only a deeper
// excursion makes the mesh too coarse.
constexpr double kShallow = 0.05;

// ---- boxes ----

inline Box3 emptyBox() {
    Box3 b;
    b.min = Vec3::Constant(std::numeric_limits<double>::infinity());
    b.max = -b.min;
    return b;
}
inline bool isEmpty(const Box3& b) { return !(b.min.array() <= b.max.array()).all(); }
inline void expand(Box3& b, const Vec3& p) {
    b.min = b.min.cwiseMin(p);
    b.max = b.max.cwiseMax(p);
}
inline void expand(Box3& b, const Box3& o) {
    b.min = b.min.cwiseMin(o.min);
    b.max = b.max.cwiseMax(o.max);
}
inline Box3 inflated(const Box3& b, double m) {
    return Box3{b.min - Vec3::Constant(m), b.max + Vec3::Constant(m)};
}
inline bool overlap(const Box3& a, const Box3& b) {
    return (a.min.array() <= b.max.array()).all() && (b.min.array() <= a.max.array()).all();
}

// ---- one mesh and what the intersection needs of it ----

struct Simplex {
    int dim = -1;  // 0 vertex, 1 edge, 2 face
    int idx = -1;
    bool operator==(const Simplex&) const = default;
};

struct Side {
    std::string name;
    const Surface* surface = nullptr;
    const ShellMesh* shell = nullptr;
    const TriMesh* mesh = nullptr;
    ChartPeriods periods;   // the mesh's, or 1 where only the surface says it is periodic
    double sagBound = 0.0;  // estimated largest distance between a facet and its surface patch
    // Culling (prepareSides): consecutive edges in chunks, each with a box and a reach.
    Box3 box = emptyBox();
    std::vector<Box3> chunkBox;      // of the live edges [k * kChunk, (k+1) * kChunk)
    std::vector<double> chunkReach;  // bound of the bulge of those edges off their chords
    double maxReach = 0.0;
    double meanChunkDiagonal = 0.0;
};

struct Tolerances {
    double tol = 1e-9;       // Newton residual
    double snap = 1e-9;      // a point this close to a vertex/edge is on it
    double merge = 4e-9;     // two hits this close (and on incident simplices) are one point
    double parallel = 1e-6;  // |nA x nB| below this: the surfaces touch, no transversal crossing
    double edgeTangent =
        1e-6;  // |R' . nB| / |R'| below this: the edge runs along (touches) the curve
    double coincident = 1e-8;  // a face this close to the other surface lies on it
};

// A canonical intersection point: found once however many edges and faces it was found from.
struct Point {
    Vec3 p;
    Vec2 uv[2];    // on A, on B
    Simplex s[2];  // the lowest simplex of A, of B, it lies on
};

// fixPoles (geometry/chart.h) on a side's surface.
inline void fixPoles(const Side& s, Vec2& a, Vec2& b) { fixPoles(*s.surface, a, b); }

struct FaceFrame {
    std::array<VH, 3> v;
    std::array<HH, 3> h;  // h[k] runs from v[k] to v[(k+1) % 3]
    std::array<Vec2, 3> uv;
    std::array<Vec3, 3> p;
};

// The face's vertices, half-edges, positions and (u,v) in the chart of `ref` (unwrapped across
// seams; at a pole the degenerate parameter follows ref within the face's range, because the
// patch of a pole triangle covers that whole range).
inline FaceFrame faceFrame(const Side& s, FH f, const Vec2& ref) {
    FaceFrame fr;
    const TriMesh& m = *s.mesh;
    fr.h[0] = m.halfedge_handle(f);
    fr.h[1] = m.next_halfedge_handle(fr.h[0]);
    fr.h[2] = m.next_halfedge_handle(fr.h[1]);
    std::array<bool, 3> pole{};
    int anchor = -1;
    for (int k = 0; k < 3; ++k) {
        fr.v[std::size_t(k)] = m.from_vertex_handle(fr.h[std::size_t(k)]);
        fr.p[std::size_t(k)] = toVec3(m.point(fr.v[std::size_t(k)]));
        const Vec2 stored = s.shell->uv(fr.v[std::size_t(k)]);
        pole[std::size_t(k)] = degenerateAxis(*s.surface, stored) >= 0;
        if (!pole[std::size_t(k)] && anchor < 0) anchor = k;
    }
    // The chart: one ordinary vertex nearest to ref, the others nearest to it. (Relative to ref
    // alone, a face half a period from ref - or relative to a pole's arbitrary u - could come
    // out split across the period.)
    if (anchor < 0) anchor = 0;
    const Vec2 base = s.shell->uvNear(fr.v[std::size_t(anchor)], ref);
    for (int k = 0; k < 3; ++k)
        fr.uv[std::size_t(k)] = k == anchor ? base : s.shell->uvNear(fr.v[std::size_t(k)], base);
    for (int k = 0; k < 3; ++k) {
        if (!pole[std::size_t(k)]) continue;
        const int d = degenerateAxis(*s.surface, fr.uv[std::size_t(k)]);
        if (d < 0) continue;
        const double a = fr.uv[std::size_t((k + 1) % 3)][d], b = fr.uv[std::size_t((k + 2) % 3)][d];
        fr.uv[std::size_t(k)][d] = std::clamp(ref[d], std::min(a, b), std::max(a, b));
    }
    return fr;
}

// Signed distances (model units, approximately) of the point with parameters uv from the three
// edges of the face: d[k] is the distance from the edge opposite vertex k, positive inside.
// False where the face has no area in (u,v) or a distance is not finite.
inline bool faceDistances(const FaceFrame& fr, const Vec2& uv, std::array<double, 3>& d) {
    const Vec2 e1 = fr.uv[1] - fr.uv[0], e2 = fr.uv[2] - fr.uv[0], q = uv - fr.uv[0];
    const double det = e1.x() * e2.y() - e1.y() * e2.x();
    if (!(std::abs(det) > 0.0)) return false;
    const double l1 = (q.x() * e2.y() - q.y() * e2.x()) / det;
    const double l2 = (e1.x() * q.y() - e1.y() * q.x()) / det;
    const std::array<double, 3> lambda = {1.0 - l1 - l2, l1, l2};
    const double area2 = (fr.p[1] - fr.p[0]).cross(fr.p[2] - fr.p[0]).norm();
    for (int k = 0; k < 3; ++k) {
        const double opposite =
            (fr.p[std::size_t((k + 2) % 3)] - fr.p[std::size_t((k + 1) % 3)]).norm();
        const double height = opposite > 0.0 ? area2 / opposite : 0.0;
        d[std::size_t(k)] = lambda[std::size_t(k)] * height;
    }
    return std::isfinite(d[0]) && std::isfinite(d[1]) && std::isfinite(d[2]);
}

// Is edge e a boundary or trimming edge (one a curve may end on and cross any number of times)?
inline bool flaggedEdge(const Side& s, int e) {
    return (s.shell->edgeFlags(s.mesh->edge_handle(e)) & (EdgeOnBoundary | EdgeOnTrimming)) != 0;
}

// ---- stage 1 (intersection_points.cpp) ----

// Culling chunks and boxes of both meshes (one pass over their edges; on a second thread too
// when `parallel`), and each mesh's sag bound. O(edges + a sample of faces).
void prepareSides(std::array<Side, 2>& sides, bool parallel);

struct RawIntersection {
    std::vector<Point> points;  // canonical points, in the order found
    long candidates = 0;        // edge-face pairs tested
    // Where the surfaces touch with parallel normals: the first contact of A's edges, else of
    // B's, if any.
    std::optional<Vec3> firstContact;
};

// The canonical intersection points of the edges of each mesh with the faces of the other
// (both directions side by side when `parallel`). Throws IntersectionError (naming both
// surfaces, `where`) when the surfaces coincide over an area, or when an inner edge is crossed
// twice with a real excursion in between (a mesh too coarse for the curve).
RawIntersection findIntersectionPoints(const std::array<Side, 2>& sides, const Tolerances& tol,
                                       bool parallel);

// ---- stage 2 (intersection_curve_builder.cpp) ----

// The curves through the canonical points: segments per face pair, chains, splines, nodes
// resampled and relaxed onto both surfaces. Adds warnings for nodes left out (and their points
// to `places`, geometry/warning_place.h). Throws
// IntersectionError for meshes too coarse for the curves, touching or branching curves, and
// curves that stop inside both meshes or cannot be resampled.
std::vector<IntersectionCurve> buildCurves(const std::array<Side, 2>& sides, const Tolerances& tol,
                                           const IntersectionOptions& options,
                                           const std::vector<Point>& points,
                                           std::vector<std::string>& warnings,
                                           std::vector<WarningPlace>& places);

}  // namespace shellforge::internal::intersection
