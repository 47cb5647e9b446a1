// Trimming curves inserted into a mesh (stage 3 of Coelho, Gattass and de Figueiredo's
// intersection of parametric meshes; see README References), one curve at a time by
// CurveInserter, in seven stages listed above the class.
//
// Implementation notes:
// - The chart is affine (the surface metric at the first node, so that Delaunay in the chart
//   is Delaunay on the surface there), an exponential map for a closed curve that winds around
//   a closed direction (conformal on a cylinder), or the band's mean tangent plane when the band
//   holds a pole, where (u,v) is degenerate.
// - Swaps: the curvature criterion (the smaller chord-to-surface sector wins), Delaunay as the
//   tie-break; then smoothing, the paper's 3 passes in (u,v) and 2 in space projected onto the
//   surface, a quality-only swap pass for the worst triangles and one more pass of each; then
//   quality-driven moves of the free vertices of poor stars (towards their faces' equilateral
//   apexes) and a last quality-only swap pass.
// - Where fine curve nodes meet a coarse mesh, circumcentres of the poor triangles are added as
//   Steiner points, a few rounds (refineWithSteinerPoints); a thin triangle in the wedge
//   between two fixed edges of very unequal length (a curve ending on the boundary next to a
//   boundary vertex) gets a graded fan of Steiner points there (fanFixedCorners).
// - Hashed containers that are iterated (the band's faces and vertices, among others) are built
//   in one fixed order, since their order decides the triangulation: keep it when changing them.
#include "ops/trim_remesh.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "geometry/chart.h"
#include "geometry/format.h"
#include "geometry/lines.h"
#include "geometry/predicates.h"
#include "geometry/stopwatch.h"
#include "mesh/constrained_triangulation.h"
#include "mesh/quality.h"
#include "ops/surface_newton.h"

namespace shellforge {

namespace {

using namespace mesh_handles;

// The face's (u,v), continuous across seams, with a degenerate (pole) vertex moved under its
// neighbours so that point location near a pole works. A pole spans a whole side of the
// parameter square, so the faces of its fan cover the strip [u_k, u_k+1] x [0, h] each: the pole
// is put at the reference's parameter along that side, clamped into the face's span. The fan
// then tiles the strip for every reference, with no gap between neighbouring faces (placed
// under the opposite edge's middle, the fan left saw-tooth gaps next to the pole in which a
// node near it lay in no face and a walk along the curve found no way on).
std::array<Vec2, 3> locationUv(const ShellMesh& m, const Surface& s, FH f, const Vec2& reference) {
    std::array<VH, 3> v;
    int k = 0;
    for (auto vh : m.mesh().fv_range(f)) v[std::size_t(k++)] = vh;
    // One copy of the face: its first regular corner (a pole's u is arbitrary) unwrapped near
    // the reference, the others near that corner. Each corner near the reference on its own
    // split a face half a period from it into two copies, one face spanning a whole period,
    // which then held points on the other side of the pole and sent the walk round in cycles.
    std::array<int, 3> axisOf;
    int anchor = 0;
    for (int i = 2; i >= 0; --i) {
        axisOf[std::size_t(i)] = degenerateAxis(s, m.uv(v[std::size_t(i)]));
        if (axisOf[std::size_t(i)] < 0) anchor = i;
    }
    std::array<Vec2, 3> uv;
    const Vec2 anchorUv = unwrapNear(m.uv(v[std::size_t(anchor)]), reference, m.periods());
    for (int i = 0; i < 3; ++i)
        uv[std::size_t(i)] = unwrapNear(m.uv(v[std::size_t(i)]), anchorUv, m.periods());
    for (int i = 0; i < 3; ++i) {
        const int axis = axisOf[std::size_t(i)];
        if (axis < 0) continue;
        const Vec2& a = uv[std::size_t((i + 1) % 3)];
        const Vec2& b = uv[std::size_t((i + 2) % 3)];
        uv[std::size_t(i)][axis] = std::clamp(reference[axis], std::min(a[axis], b[axis]),
                                              std::max(a[axis], b[axis]));
    }
    return uv;
}

// Straight-line walk in (u,v) from a face towards a target (u,v); calls visit(face) for every
// face passed, the start and the end included. Returns the face holding the target or an
// invalid handle if the walk leaves the mesh or runs out of `budget` (faces it may visit,
// decreased by those it did: left at 0 when the walk was cut short).
template <class Visit>
FH walkTo(const ShellMesh& m, const Surface& s, FH start, const Vec2& from, const Vec2& target,
          double eps, std::size_t& budget, Visit&& visit) {
    const TriMesh& mesh = m.mesh();
    FH f = start;
    FH previous;
    // The segment's direction, fixed once: the shortest way from `from` to `target`. Unwrapped
    // face by face instead, a segment of nearly half a period (a closed curve round a cone's
    // apex with few nodes) turned back part way, as the nearer copy of one end changed.
    const Vec2 step = unwrapNear(target, from, m.periods()) - from;
    for (; budget > 0 && f.is_valid(); --budget) {
        visit(f);
        const auto uv = locationUv(m, s, f, target);
        const std::optional<Vec3> b = barycentric(uv, target);
        if (b && b->minCoeff() >= -eps) return f;
        // Exit through the edge whose line the segment crosses first, leaving the triangle.
        const Vec2 q = unwrapNear(target, uv[0], m.periods());
        const Vec2 p = q - step;
        const Vec2 d = step;
        HH exit;
        double best = std::numeric_limits<double>::infinity();
        std::array<VH, 3> corner;
        int k = 0;
        for (auto vh : mesh.fv_range(f)) corner[std::size_t(k++)] = vh;
        for (auto h : mesh.fh_range(f)) {
            const VH a = mesh.from_vertex_handle(h), c = mesh.to_vertex_handle(h);
            const auto ia =
                std::size_t(std::find(corner.begin(), corner.end(), a) - corner.begin());
            const auto ic =
                std::size_t(std::find(corner.begin(), corner.end(), c) - corner.begin());
            const Vec2 edge = uv[ic] - uv[ia];
            const Vec2 outward(edge.y(), -edge.x());  // right of a->c is outside a CCW face
            const double towards = outward.dot(d);
            if (!(towards > 0)) continue;
            const double t = outward.dot(uv[ia] - p) / towards;
            const FH g = mesh.opposite_face_handle(h);
            if (t < best && g != previous) {
                best = t;
                exit = h;
            }
        }
        if (!exit.is_valid()) return FH();
        previous = f;
        f = mesh.opposite_face_handle(exit);
    }
    return FH();
}

double edgeLength(const ShellMesh& m, EH e) {
    const HH h = m.mesh().halfedge_handle(e, 0);
    return (m.position(m.mesh().to_vertex_handle(h)) - m.position(m.mesh().from_vertex_handle(h)))
        .norm();
}

double meanEdgeLength(const ShellMesh& m, VH v) {
    double sum = 0;
    int n = 0;
    for (auto e : m.mesh().ve_range(v)) sum += edgeLength(m, e), ++n;
    return n ? sum / n : 0.0;
}


bool isFixedVertex(const ShellMesh& m, VH v) {
    if (m.mesh().is_boundary(v)) return true;
    for (auto e : m.mesh().ve_range(v))
        if (m.edgeFlags(e) & (EdgeOnBoundary | EdgeOnTrimming)) return true;
    return false;
}

// The sum of the surface's unit normals at a face's corners (wrapped (u,v)), those where the
// normal is defined (not at a pole or an apex): what a face is held against, by the swaps and
// by refuseFoldedBand alike, so that no swap makes a face that the check refuses.
Vec3 unitNormalOrZero(const Surface& s, const Vec2& uv) {
    Vec3 su, sv;
    s.derivatives(uv.x(), uv.y(), su, sv);
    const Vec3 x = su.cross(sv);
    const double scale = (su.norm() + sv.norm()) * (su.norm() + sv.norm());
    return x.allFinite() && x.norm() > 1e-9 * scale ? Vec3(x.normalized()) : Vec3::Zero();
}
Vec3 cornerNormalSum(const Surface& s, const std::array<Vec2, 3>& uv) {
    return unitNormalOrZero(s, uv[0]) + unitNormalOrZero(s, uv[1]) + unitNormalOrZero(s, uv[2]);
}

// A local planar chart of the surface around the band, oriented like (u,v).
struct Chart {
    enum class Kind { Affine, WrapU, WrapV, Tangent, Polar, Stereographic } kind = Kind::Affine;
    Vec2 ref = Vec2::Zero();
    Eigen::Matrix2d lt = Eigen::Matrix2d::Identity();  // affine: x = lt * (uv - ref)
    double scaleAlong = 1.0, circumference = 1.0;      // wrap: metric scales at ref
    // Wrap: +1 or -1, so that a boundary the band touches is the chart's inner circle. Its rim
    // edges are chords of that circle, which then bulge into the hole, not into the band (with
    // the boundary outside, the chords cut off the curve nodes next to it).
    double alongSign = 1.0;
    // Polar, around a pole (a sphere's, a cone's apex): the angle is the parameter that does
    // not move the pole (angleAxis), the radius the other one's distance from the pole's,
    // raised to 1 / coneRatio so that a cone (whose developed angle is coneRatio turns)
    // opens to a whole turn and the chart stays conformal at the pole.
    int angleAxis = 0;
    double poleRadial = 0.0, anglePeriod = 1.0, coneRatio = 1.0;
    Vec3 origin = Vec3::Zero(), e1 = Vec3::UnitX(), e2 = Vec3::UnitY();  // tangent plane
    // Stereographic, for a band too large for a tangent plane (both poles of a sphere): the
    // point's direction from `origin` (the band's centre of curvature) projected from the
    // direction `away`, which the band does not reach, onto the plane (e1, e2) normal to it.
    // Conformal on a sphere (Delaunay in the chart is Delaunay on it) and one-to-one on any
    // band that is star-shaped from the origin and misses `away`. Its inverse needs the surface
    // (a projection onto it): `surface`, `radius` (the band's mean distance from the origin)
    // and `tolerance` (the model's).
    Vec3 away = Vec3::UnitZ();
    const Surface* surface = nullptr;
    double radius = 1.0, tolerance = 0.0;
    double mirror = 1.0;

    Vec2 map(const Vec2& uv, const Vec3& p) const {
        Vec2 x;
        switch (kind) {
            case Kind::Affine:
                x = lt * (uv - ref);
                break;
            case Kind::WrapU:
                x = exponentialMap(uv.x(), uv.y() - ref.y());
                break;
            case Kind::WrapV:
                x = exponentialMap(uv.y(), uv.x() - ref.x());
                x = Vec2(x.y(), x.x());
                break;
            case Kind::Tangent:
                x = Vec2((p - origin).dot(e1), (p - origin).dot(e2));
                break;
            case Kind::Stereographic: {
                const Vec3 q = (p - origin).normalized();
                x = Vec2(q.dot(e1), q.dot(e2)) / (1.0 - q.dot(away));
                break;
            }
            case Kind::Polar: {
                const double r = std::pow(std::abs(uv[1 - angleAxis] - poleRadial), 1.0 / coneRatio);
                const double theta = 2.0 * std::numbers::pi * uv[angleAxis] / anglePeriod;
                x = Vec2(r * std::cos(theta), r * std::sin(theta));
                break;
            }
        }
        x.y() *= mirror;
        return x;
    }

    // The (u,v) of chart point x, for the charts that are maps of (u,v) and not affine: the
    // inverse of map(), its angle unwrapped near `interpolated` (x's (u,v) interpolated in its
    // triangle, which is what affine and tangent charts keep: exact for the affine, the best
    // guess for the tangent plane). Interpolated (u,v) put points of a polar or wrapping
    // chart elsewhere than the triangulation had them, folding the faces around them.
    // nullopt when the stereographic chart's projection onto the surface does not converge.
    std::optional<Vec2> uvOf(const Vec2& x, const Vec2& interpolated) const {
        const Vec2 y(x.x(), x.y() * mirror);
        const double turn = std::atan2(y.y(), y.x()) / (2.0 * std::numbers::pi);
        const double r = y.norm();
        const auto near = [](double value, double period, double reference) {
            return value + period * std::round((reference - value) / period);
        };
        Vec2 uv = interpolated;
        switch (kind) {
            case Kind::Polar: {
                if (!(r > 0)) return interpolated;
                const double out = std::pow(r, coneRatio);
                uv[angleAxis] = near(turn * anglePeriod, anglePeriod, interpolated[angleAxis]);
                uv[1 - angleAxis] = poleRadial < 0.5 ? poleRadial + out : poleRadial - out;
                return uv;
            }
            case Kind::WrapU:
            case Kind::WrapV: {
                if (!(r > 0)) return interpolated;
                const Vec2 z = kind == Kind::WrapU ? y : Vec2(y.y(), y.x());
                const double angle = std::atan2(z.y(), z.x()) / (2.0 * std::numbers::pi);
                const double along = std::log(z.norm()) * circumference /
                                     (2.0 * std::numbers::pi * alongSign * scaleAlong);
                const int a = kind == Kind::WrapU ? 0 : 1;
                uv[a] = near(angle, 1.0, interpolated[a]);
                uv[1 - a] = ref[1 - a] + along;
                return uv;
            }
            case Kind::Stereographic: {
                // The direction back from the plane, at the band's radius, projected onto the
                // surface from the interpolated (u,v) (exact on a sphere, where the point is on
                // the ray; elsewhere the nearest surface point, near the ray).
                const double s2 = y.squaredNorm();
                const Vec3 q = (2.0 * y.x() * e1 + 2.0 * y.y() * e2 + (s2 - 1.0) * away) / (s2 + 1.0);
                if (!surface || !q.allFinite()) return std::nullopt;
                const SurfaceProjection projected =
                    projectOntoSurface(*surface, origin + radius * q, interpolated, tolerance);
                if (projected.status != SolveStatus::Converged || !projected.uv.allFinite())
                    return std::nullopt;
                return projected.uv;
            }
            default:
                return interpolated;
        }
    }

    // Chart length per unit of length on the surface at chart point x: 2 pi |x| / circumference
    // on the (conformal) wrapping charts, whose scale grows with the distance from their centre
    // over orders of magnitude; 1 on the others (metric at the reference for the affine chart,
    // near it for the planes, parameter units for the polar chart, as before).
    double lengthScale(const Vec2& x) const {
        if (kind == Kind::WrapU || kind == Kind::WrapV)
            return 2.0 * std::numbers::pi * x.norm() / circumference;
        return 1.0;
    }

    // Exponential map of a chart that wraps around (the angle, in periods) and runs along the
    // closed direction: conformal on a cylinder, so Delaunay there is Delaunay on it.
    Vec2 exponentialMap(double around, double along) const {
        const double rho =
            std::exp(2.0 * std::numbers::pi * alongSign * along * scaleAlong / circumference);
        const double theta = 2.0 * std::numbers::pi * around;
        return Vec2(rho * std::cos(theta), rho * std::sin(theta));
    }
};

// std::minmax returns references: a key built from temporaries must be copied at once.
std::pair<int, int> edgeKey(int a, int b) {
    return a < b ? std::pair<int, int>(a, b) : std::pair<int, int>(b, a);
}

struct PairHash {
    std::size_t operator()(const std::pair<int, int>& p) const {
        return std::hash<long long>()((long long)p.first << 32 ^ (unsigned)p.second);
    }
};

// The alpha of a triangle in the chart, whichever way it turns.
double chartAlpha(const Vec2& a, const Vec2& b, const Vec2& c) { return std::abs(triangleAlpha2d(a, b, c)); }

using EdgeKeySet = std::unordered_set<std::pair<int, int>, PairHash>;
// The (at most two) triangles of each edge, by vertex pair; looked up only (never iterated).
using TrianglesOfEdge = std::unordered_map<std::pair<int, int>, std::array<int, 2>, PairHash>;

TrianglesOfEdge trianglesOfEdges(const std::vector<std::array<int, 3>>& triangles) {
    TrianglesOfEdge trianglesOfEdge;
    trianglesOfEdge.reserve(2 * triangles.size());
    for (std::size_t t = 0; t < triangles.size(); ++t)
        for (int k = 0; k < 3; ++k) {
            auto [it, inserted] = trianglesOfEdge.try_emplace(
                edgeKey(triangles[t][std::size_t(k)], triangles[t][std::size_t((k + 1) % 3)]),
                std::array<int, 2>{int(t), -1});
            if (!inserted) it->second[1] = int(t);
        }
    return trianglesOfEdge;
}

// Where a poor triangle (chart alpha below 0.6) gets a Steiner point, and the triangle's
// shortest edge; nullopt for a good or a flat triangle. The circumcentre; with `offCentres`,
// for a needle (below kNeedleAlpha) whose shortest edge is fixed and whose circumcentre lies
// farther from that edge than the apex of the equilateral triangle on it, that apex instead
// (an off-centre): the circumcentre of a needle on a short piece that may not be split (a
// curve end next to a boundary vertex) lands on its long edge or beyond, where no point may
// go, and the off-centre grades the band from the short piece outwards, a step per round.
constexpr double kNeedleAlpha = 0.3;  // an off-centre only for a triangle below this
constexpr double kOffCentreClearance = 0.1;  // of the short edge, from the holder's edges
struct SteinerCandidate {
    Vec2 centre;
    double shortest;
    bool offCentre = false;
};
std::optional<SteinerCandidate> poorTriangleCentre(const PlanarDomain& domain,
                                                   const std::array<int, 3>& tri,
                                                   const EdgeKeySet& fixedEdges, bool offCentres) {
    const Vec2 a = domain.points[std::size_t(tri[0])], b = domain.points[std::size_t(tri[1])],
               c = domain.points[std::size_t(tri[2])];
    if (chartAlpha(a, b, c) >= 0.6) return std::nullopt;
    const Vec2 ab = b - a, ac = c - a;
    const double d = 2.0 * cross2(ab, ac);
    if (!(std::abs(d) > 0)) return std::nullopt;
    const Vec2 centre = a + Vec2(ac.y() * ab.squaredNorm() - ab.y() * ac.squaredNorm(),
                                 ab.x() * ac.squaredNorm() - ac.x() * ab.squaredNorm()) /
                                d;
    // The shortest edge p-q, and r the corner across it.
    const std::array<Vec2, 3> v{a, b, c};
    int k = 0;
    for (int i = 1; i < 3; ++i)
        if ((v[std::size_t((i + 1) % 3)] - v[std::size_t(i)]).squaredNorm() <
            (v[std::size_t((k + 1) % 3)] - v[std::size_t(k)]).squaredNorm())
            k = i;
    const Vec2 p = v[std::size_t(k)], q = v[std::size_t((k + 1) % 3)], r = v[std::size_t((k + 2) % 3)];
    const double shortest = (q - p).norm();
    const Vec2 middle = 0.5 * (p + q);
    Vec2 inward(-(q - p).y(), (q - p).x());
    inward /= shortest;
    if (inward.dot(r - middle) < 0) inward = -inward;
    const double apex = 0.5 * std::sqrt(3.0) * shortest;
    if (offCentres && chartAlpha(a, b, c) < kNeedleAlpha && (centre - middle).dot(inward) > apex &&
        fixedEdges.count(edgeKey(tri[std::size_t(k)], tri[std::size_t((k + 1) % 3)])))
        return SteinerCandidate{middle + apex * inward, shortest, true};
    return SteinerCandidate{centre, shortest};
}

// The triangle holding x well inside (every edge farther from x than `clearance`), with x's
// coordinates in it: found by walking from
// triangle t towards x across free edges only (a fixed edge between t and x: -1, x is not seen
// from t, as Ruppert's rule has it, and a point beyond a curve or the rim may not go there).
// At most one step per triangle.
int holdingTriangle(const PlanarDomain& domain, const std::vector<std::array<int, 3>>& triangles,
                    int t, const Vec2& x, const EdgeKeySet& fixedEdges,
                    const TrianglesOfEdge& trianglesOfEdge, Vec3& weights, double clearance,
                    std::pair<int, int>* blockedBy = nullptr) {
    int previous = -1;
    for (std::size_t step = 0; step <= triangles.size() && t >= 0; ++step) {
        const auto& q = triangles[std::size_t(t)];
        const std::array<Vec2, 3> corners{domain.points[std::size_t(q[0])],
                                          domain.points[std::size_t(q[1])],
                                          domain.points[std::size_t(q[2])]};
        const std::optional<Vec3> w = barycentric(corners, x);
        if (!w) return -1;
        if (w->minCoeff() > 0) {
            // Well inside by distance: each weight times the height over its opposite edge.
            const double area2 = std::abs(cross2(corners[1] - corners[0], corners[2] - corners[0]));
            bool inside = true;
            for (int k = 0; k < 3; ++k)
                inside = inside && (*w)[k] * area2 / (corners[std::size_t((k + 1) % 3)] - corners[std::size_t((k + 2) % 3)]).norm() > clearance;
            if (!inside) return -1;
            weights = *w;
            return t;
        }
        // Across the edge facing the most negative weight; not back where the walk came from.
        int next = -1;
        double most = 0.0;
        for (int k = 0; k < 3; ++k) {
            if (!((*w)[k] < most)) continue;
            const auto key = edgeKey(q[std::size_t((k + 1) % 3)], q[std::size_t((k + 2) % 3)]);
            if (fixedEdges.count(key)) {
                if (blockedBy) *blockedBy = key;
                return -1;
            }
            const auto it = trianglesOfEdge.find(key);
            if (it == trianglesOfEdge.end()) continue;
            const int u = it->second[0] == t ? it->second[1] : it->second[0];
            if (u < 0 || u == previous) continue;
            most = (*w)[k];
            next = u;
        }
        previous = t;
        t = next;
    }
    return -1;
}

// May a point go at x in triangle q? Not within `spacing` of a corner, nor where it sees one
// of q's constrained edges at more than 120 degrees.
bool steinerPointFits(const PlanarDomain& domain, const std::array<int, 3>& q, const Vec2& x,
                      double spacing, const EdgeKeySet& fixedEdges) {
    for (int k = 0; k < 3; ++k) {
        const int i = q[std::size_t(k)], j = q[std::size_t((k + 1) % 3)];
        const Vec2 pi = domain.points[std::size_t(i)], pj = domain.points[std::size_t(j)];
        if (!((pi - x).norm() > spacing)) return false;
        if (!fixedEdges.count(edgeKey(i, j))) continue;
        // A point that sees a fixed edge wider than 120 degrees would make the triangle on it
        // poor. (Not Ruppert's diametral circle: these edges may not be split, and on a long
        // rim edge next to fine curve nodes that circle held most of the band, so that no
        // point went in and the needles stayed.)
        const Vec2 a = pi - x, b = pj - x;
        if (!(a.dot(b) > -0.5 * a.norm() * b.norm())) return false;
    }
    return true;
}


// The minimum alpha in space of `triangles` (corners at `position`), and of those with a
// corner in `at`.
std::pair<double, double> minAlphas(const std::vector<Vec3>& position,
                                    const std::vector<std::array<int, 3>>& triangles,
                                    const std::vector<int>& at) {
    double all = 1.0, local = 1.0;
    for (const auto& t : triangles) {
        const double a = triangleAlpha(position[std::size_t(t[0])], position[std::size_t(t[1])],
                                       position[std::size_t(t[2])]);
        all = std::min(all, a);
        for (int p : at)
            if (t[0] == p || t[1] == p || t[2] == p) local = std::min(local, a);
    }
    return {all, local};
}

// A poor triangle whose corner c lies between two fixed edges (curve segments, rim pieces), one
// far shorter than the other: a curve ending on the boundary next to a boundary vertex, or a
// short curve segment by a long one. Neither edge may be split, so every triangle on the
// short one is thin unless the corner's wedge is fanned: Steiner points at c + r_j (rotated
// j / m of the wedge), the radii shrinking geometrically from the long edge's length to the
// short one's, m chosen for the best fan triangle (bestFan, mesh/quality.h). Each fan is kept only if its
// triangles at c beat the poor one and the band's worst triangle is no worse; returns how many
// were. O(poor corners x triangulation).
int fanFixedCorners(const ShellMesh& mesh, const Surface& surface, const Chart& chart,
                    PlanarDomain& domain,
                    std::vector<Vec2>& pointUv, std::vector<std::array<int, 3>>& triangles) {
    constexpr double kPoorFan = 0.3;
    constexpr int kMaxFans = 8, kMaxFanTriangles = 6;
    EdgeKeySet fixedEdges;
    for (const auto& e : domain.boundary) fixedEdges.insert(edgeKey(e[0], e[1]));
    for (const auto& e : domain.constraints) fixedEdges.insert(edgeKey(e[0], e[1]));
    std::vector<std::array<int, 3>> corners;  // (c, far end, near end) of each poor wedge
    for (const auto& t : triangles) {
        const auto P = [&](int i) { return domain.points[std::size_t(i)]; };
        if (!(chartAlpha(P(t[0]), P(t[1]), P(t[2])) < kPoorFan)) continue;
        for (int k = 0; k < 3 && corners.size() < std::size_t(kMaxFans); ++k) {
            const int c = t[std::size_t(k)], a = t[std::size_t((k + 1) % 3)], b = t[std::size_t((k + 2) % 3)];
            if (!fixedEdges.count(edgeKey(c, a)) || !fixedEdges.count(edgeKey(c, b))) continue;
            const bool aFar = (P(a) - P(c)).norm() > (P(b) - P(c)).norm();
            corners.push_back({c, aFar ? a : b, aFar ? b : a});
        }
    }
    if (corners.empty()) return 0;
    int fans = 0;
    // Judged in space, where the band is measured: the chart's metric is the surface's at one
    // point only.
    std::vector<Vec3> position;
    position.reserve(pointUv.size() + std::size_t(kMaxFans * kMaxFanTriangles));
    for (const Vec2& uv : pointUv) position.push_back(surface.point(uv.x(), uv.y()));
    for (const auto& [c, far, near] : corners) {
        const Vec2 x = domain.points[std::size_t(c)], uFar = domain.points[std::size_t(far)] - x,
                   uNear = domain.points[std::size_t(near)] - x;
        const double L = uFar.norm(), sNear = uNear.norm();
        const double phi = std::atan2(std::abs(cross2(uFar, uNear)), uFar.dot(uNear));
        if (!(L > 0 && sNear > 0 && phi > 0)) continue;
        const int m = bestFan(sNear / L, phi, kMaxFanTriangles).triangles;
        if (m == 1) continue;
        const double turn = cross2(uFar, uNear) > 0 ? 1.0 : -1.0, q = std::pow(sNear / L, 1.0 / m);
        const auto [allBefore, localBefore] = minAlphas(position, triangles, {c});
        PlanarDomain fanned = domain;
        std::vector<Vec2> fannedUv = pointUv;
        std::vector<int> at{c};
        for (int j = 1; j < m; ++j) {
            const double angle = turn * phi * j / m, r = L * std::pow(q, j);
            const Vec2 dir = uFar.normalized();
            const Vec2 y = x + r * Vec2(std::cos(angle) * dir.x() - std::sin(angle) * dir.y(),
                                        std::sin(angle) * dir.x() + std::cos(angle) * dir.y());
            // In the domain (a triangle holds it) and off the other points: its (u,v) from there.
            std::optional<Vec2> uv;
            for (const auto& q3 : triangles) {
                const std::array<Vec2, 3> t3{domain.points[std::size_t(q3[0])], domain.points[std::size_t(q3[1])],
                                             domain.points[std::size_t(q3[2])]};
                const std::optional<Vec3> w = barycentric(t3, y);
                if (!w || !(w->minCoeff() > 0.0)) continue;
                const Vec2 uv0 = pointUv[std::size_t(q3[0])];
                const Vec2 interpolated = (*w)[0] * uv0 +
                                          (*w)[1] * unwrapNear(pointUv[std::size_t(q3[1])], uv0, mesh.periods()) +
                                          (*w)[2] * unwrapNear(pointUv[std::size_t(q3[2])], uv0, mesh.periods());
                bool clear = true;
                for (const Vec2& corner : t3) clear = clear && (corner - y).norm() > 0.25 * r;
                if (clear) uv = chart.uvOf(y, interpolated);
                if (uv) uv = unwrapNear(*uv, interpolated, mesh.periods());
                break;
            }
            if (!uv) break;
            at.push_back(int(fanned.points.size()));
            fanned.points.push_back(y);
            fannedUv.push_back(*uv);
        }
        if (at.size() != std::size_t(m)) continue;
        std::vector<std::array<int, 3>> fannedTriangles;
        try {
            fannedTriangles = triangulateDomain(fanned);
        } catch (const TriangulationError&) {
            continue;
        }
        std::vector<Vec3> fannedPosition = position;
        for (std::size_t i = position.size(); i < fannedUv.size(); ++i)
            fannedPosition.push_back(surface.point(fannedUv[i].x(), fannedUv[i].y()));
        const auto [allAfter, localAfter] = minAlphas(fannedPosition, fannedTriangles, at);
        if (!(localAfter > localBefore && allAfter >= allBefore)) continue;
        position = std::move(fannedPosition);
        domain = std::move(fanned);
        pointUv = std::move(fannedUv);
        triangles = std::move(fannedTriangles);
        ++fans;
    }
    return fans;
}

// A boundary piece is split only with a curve node nearer to it than this fraction of its
// length (0.05, 0.1, 0.15, 0.2 and no bound: 26, 16, 15, 15 and 15 bands below 0.2 on the
// property test's 280 pairs; a pin through a plate of 2 triangles, 0.2 of the edge from it,
// is warned about as before rather than re-meshed up to its far boundary).
constexpr double kSplitNear = 0.15;

// The band's rim pieces that lie on the surface's boundary (not on a trimming curve, which the
// other mesh shares) along an iso-parameter line: those a Steiner point may split, at the
// (u,v) midpoint, so the new vertex is on the boundary exactly. By segment, its rim edge; and
// each split rim edge's chain of points (BandDomain::splitChains), kept up to date.
struct SplittableBoundary {
    // By segment: its rim edge, and the curve node's point nearest to it.
    struct Piece {
        int rimEdge = -1;
        int node = -1;
    };
    std::unordered_map<std::pair<int, int>, Piece, PairHash> rimOfSegment;
    std::map<int, std::vector<int>>* chains = nullptr;
    const std::vector<std::array<int, 2>>* rimEdges = nullptr;
    int splits = 0;
    Vec2 firstUv = Vec2::Zero();  // of the first split point
};

// Where the band joins fine curve nodes to a coarse mesh (or the reverse) the triangulation of
// the given points alone has poor triangles. Their circumcentres (or off-centres) are added as
// free points, a few rounds, unless one would crowd a vertex or encroach on a constrained edge
// (curve and rim edges are shared with other meshes and may not be split); as Ruppert's rule
// has it, a point that would encroach on a piece of the surface's boundary (or lies beyond
// one) splits that piece instead (`boundary`). Steiner points get (u,v) by linear
// interpolation in the triangle holding them.
void refineWithSteinerPoints(const ShellMesh& mesh, const Surface& surface, const Chart& chart,
                             PlanarDomain& domain, std::vector<Vec2>& pointUv,
                             std::vector<std::array<int, 3>>& triangles, bool offCentres,
                             SplittableBoundary& boundary) {
    EdgeKeySet fixedEdges;
    fixedEdges.reserve(2 * (domain.boundary.size() + domain.constraints.size()));
    for (const auto& e : domain.boundary) fixedEdges.insert(edgeKey(e[0], e[1]));
    for (const auto& e : domain.constraints) fixedEdges.insert(edgeKey(e[0], e[1]));
    // Rounds: 4, 8, 12 and 16 left 45, 15, 14 and 14 bands below 0.2 on the property test's
    // 280 pairs (with the boundary splits; 45, 38 without), each a pass over the band.
    constexpr int kRounds = 8;
    for (int round = 0; round < kRounds; ++round) {
        const TrianglesOfEdge trianglesOfEdge = trianglesOfEdges(triangles);
        std::vector<Vec2> added, addedUv;
        std::vector<std::pair<int, int>> splits;
        const auto splitLater = [&](const std::pair<int, int>& key, double shortest) {
            const auto it = boundary.rimOfSegment.find(key);
            if (it == boundary.rimOfSegment.end()) return false;
            const Vec2 a = domain.points[std::size_t(key.first)], b = domain.points[std::size_t(key.second)];
            const double length = (a - b).norm();
            // Only next to the curve: a piece with a curve node nearer than kSplitNear of its
            // length, whose triangle would be thin with that node as its apex. The halves
            // are split again while it is so, which grades the boundary towards the node and
            // stops there; and no piece shorter than the poor triangle's shortest edge is
            // halved for it.
            if (!(segmentDistance(domain.points[std::size_t(it->second.node)], a, b) < kSplitNear * length))
                return false;
            if (!(length > shortest)) return false;
            if (std::find(splits.begin(), splits.end(), key) == splits.end()) splits.push_back(key);
            return true;
        };
        for (std::size_t t = 0; t < triangles.size(); ++t) {
            const std::optional<SteinerCandidate> candidate =
                poorTriangleCentre(domain, triangles[t], fixedEdges, offCentres);
            if (!candidate) continue;
            const Vec2& centre = candidate->centre;
            Vec3 weights;
            std::pair<int, int> blockedBy{-1, -1};
            // Held by distance (0.05 of the short edge from every edge, 0.1 for an off-centre:
            // a quarter left most of the off-centres in a leaning needle out, 17 -> 14 bands
            // below 0.2 left to the meshing on 1000 random pairs, seed 1000, and 18 -> 14 on
            // seed 4000): inside a long needle a weight towards a far corner is small by nature.
            const int holder = holdingTriangle(domain, triangles, int(t), centre, fixedEdges,
                                               trianglesOfEdge, weights,
                                               (candidate->offCentre ? kOffCentreClearance : 0.05) * candidate->shortest,
                                               &blockedBy);
            if (holder < 0) {
                if (blockedBy.first >= 0) splitLater(blockedBy, candidate->shortest);
                continue;
            }
            const auto& q = triangles[std::size_t(holder)];
            bool encroachesBoundary = false;
            for (int k = 0; k < 3; ++k) {
                const int i = q[std::size_t(k)], j = q[std::size_t((k + 1) % 3)];
                const Vec2 pi = domain.points[std::size_t(i)], pj = domain.points[std::size_t(j)];
                if (fixedEdges.count(edgeKey(i, j)) &&
                    !((centre - 0.5 * (pi + pj)).norm() > 0.5 * (pi - pj).norm()))
                    encroachesBoundary = splitLater(edgeKey(i, j), candidate->shortest) || encroachesBoundary;
            }
            if (encroachesBoundary) continue;
            const double spacing = 0.5 * candidate->shortest;
            bool ok = steinerPointFits(domain, q, centre, spacing, fixedEdges);
            for (const Vec2& other : added) ok = ok && (other - centre).norm() > spacing;
            if (!ok) continue;
            // Corners unwrapped near the first: a wrapping band's copy may jump by a period.
            const Vec2 uv0 = pointUv[std::size_t(q[0])];
            const Vec2 interpolated =
                weights[0] * uv0 +
                weights[1] * unwrapNear(pointUv[std::size_t(q[1])], uv0, mesh.periods()) +
                weights[2] * unwrapNear(pointUv[std::size_t(q[2])], uv0, mesh.periods());
            // A point whose surface point the chart cannot find is left out: put at a guess,
            // its faces would not be where the triangulation had them.
            const std::optional<Vec2> uv = chart.uvOf(centre, interpolated);
            if (!uv) continue;
            added.push_back(centre);
            addedUv.push_back(unwrapNear(*uv, interpolated, mesh.periods()));
        }
        if (added.empty() && splits.empty()) return;
        PlanarDomain refined = domain;
        // Edited in place; a triangulation that fails leaves the band as the last round had
        // it (fixedEdges is this call's own).
        const std::size_t uvBefore = pointUv.size();
        std::optional<std::pair<SplittableBoundary, std::map<int, std::vector<int>>>> saved;
        if (!splits.empty()) saved.emplace(boundary, *boundary.chains);
        for (const auto& key : splits) {
            const SplittableBoundary::Piece piece = boundary.rimOfSegment.at(key);
            const Vec2 uvA = pointUv[std::size_t(key.first)];
            const Vec2 uv = 0.5 * (uvA + unwrapNear(pointUv[std::size_t(key.second)], uvA, mesh.periods()));
            const Vec2 wrapped = mesh.wrapUv(uv);
            const Vec2 x = chart.map(uv, surface.point(wrapped.x(), wrapped.y()));
            if (!x.allFinite()) continue;
            const int m = int(refined.points.size());
            refined.points.push_back(x);
            pointUv.push_back(uv);
            for (auto& b : refined.boundary)
                if (edgeKey(b[0], b[1]) == key) {
                    const int to = b[1];
                    b[1] = m;
                    refined.boundary.push_back({m, to});
                    break;
                }
            const auto& rim = (*boundary.rimEdges)[std::size_t(piece.rimEdge)];
            std::vector<int>& chain =
                boundary.chains->try_emplace(piece.rimEdge, std::vector<int>{rim[0], rim[1]}).first->second;
            for (std::size_t k = 0; k + 1 < chain.size(); ++k)
                if (edgeKey(chain[k], chain[k + 1]) == key) {
                    chain.insert(chain.begin() + std::ptrdiff_t(k + 1), m);
                    break;
                }
            if (boundary.splits++ == 0) boundary.firstUv = uv;
            boundary.rimOfSegment.erase(key);
            boundary.rimOfSegment[edgeKey(key.first, m)] = piece;
            boundary.rimOfSegment[edgeKey(m, key.second)] = piece;
            fixedEdges.erase(key);
            fixedEdges.insert(edgeKey(key.first, m));
            fixedEdges.insert(edgeKey(m, key.second));
        }
        refined.points.insert(refined.points.end(), added.begin(), added.end());
        pointUv.insert(pointUv.end(), addedUv.begin(), addedUv.end());
        try {
            triangles = triangulateDomain(refined);
        } catch (const TriangulationError&) {
            pointUv.resize(uvBefore);
            if (saved) {
                *boundary.chains = std::move(saved->second);
                boundary = std::move(saved->first);
            }
            return;  // keep the last valid triangulation
        }
        domain = std::move(refined);
    }
}

// ---------------------------------------------------------------------------------------------
// Inserting one curve, stage by stage. Each stage takes what the earlier ones found and hands
// its result on in a struct of its own:
//   1. locateCurve   the faces the curve's nodes and segments lie in         -> CurveFaces
//   2. takeBand      those faces, grown around vertices too near the curve   -> Band
//   3. chooseChart   a planar chart of the band; unwrapBand: its (u,v)        -> Chart, uv
//   4. buildDomain   rim, kept vertices, curve nodes, constraints; triangles  -> BandDomain
//   5. replaceBand   the band's faces swapped for the triangles                -> NewFaces
//   6. swapEdges     curvature-driven edge swaps among the new faces
//   7. BandSmoother  smoothing of the new free vertices; then the R-tree and quality records

constexpr double kLocateEps = 1e-9;  // barycentric slack of point location in (u,v)

std::size_t segmentCount(const TrimCurve& curve) {
    return curve.closed ? curve.positions.size() : curve.positions.size() - 1;
}

// Stage 1: where the curve lies on the mesh.
struct CurveFaces {
    std::vector<FH> nodeFace;       // the face holding each node
    std::unordered_set<int> faces;  // every face a node or segment lies in: the band's core
    // The segments through each of those faces (a node on a face's edge or vertex counts for
    // the faces around it), for the distances of stage 2.
    std::unordered_map<int, std::vector<int>> segmentsOfFace;
};

// Stage 2: the faces to re-mesh.
struct Band {
    std::unordered_set<int> faces;
    std::unordered_set<int> dropped;   // inner vertices too near the curve: deleted
    std::unordered_set<int> vertices;  // of the faces, the dropped ones included
};

// Stage 4: the planar domain to triangulate, with what stands behind each of its points.
struct BandDomain {
    PlanarDomain domain;
    std::unordered_map<int, int> pointOfVertex;  // band vertex -> point
    std::vector<VH> vertexOfPoint;  // the mesh vertex of each point (invalid until it exists)
    std::vector<Vec2> pointUv;      // unwrapped (u,v) of every point
    std::vector<std::array<int, 2>> rimEdges;  // the band's boundary, as points
    std::vector<HH> rimHalfedges;              // the same, as half-edges of band faces
    std::vector<int> nodePoint;                // per curve node, its point
    std::vector<VH> nodeVertex;                // per curve node, its mesh vertex (once it has one)
    // rim edge -> the (node, point) on it, in the order they were found (both ends of a short
    // open curve may lie on one boundary edge)
    std::map<int, std::vector<std::pair<int, int>>> splitRimEdges;
    std::map<int, std::vector<int>> splitChains;  // split rim edge -> its points in order
    double scale = 0.0;                                // the longest rim edge
    std::vector<std::array<int, 3>> triangles;
    // Set instead of triangles when a curve segment crosses an inner rim edge in the chart:
    // the face beyond that edge, which the band must take (see triangulate()).
    FH crossedRimFace;
    std::size_t firstSteiner = 0;  // points from here on are Steiner points
    int boundarySplits = 0;        // of those, the points splitting the surface's boundary
    Vec3 firstBoundarySplit = Vec3::Zero();

    // A new point at chart position x; v: its mesh vertex, if it has one yet.
    int addPoint(const Vec2& x, const Vec2& uv, VH v) {
        const int id = int(domain.points.size());
        domain.points.push_back(x);
        pointUv.push_back(uv);
        vertexOfPoint.push_back(v);
        return id;
    }
};

// Stage 5: the faces that replaced the band.
struct NewFaces {
    std::vector<FH> faces;
    std::unordered_set<int> indices;
};

// The band's points and rim edges by cells as large as the longest rim edge, so that each
// curve node meets only its neighbours (every node against every point was most of building
// the domain on a fine band). The cell is measured in the chart, where the points are: a cell
// taken from the edges' length in space was, on the exponential chart of a band that runs far
// along a thin tube (radii over five orders of magnitude), 1e5 times smaller than the rim edges
// in the chart, and listing each edge in every cell of its box ran out of memory. With the
// chart's longest rim edge as the cell, an edge's widened box meets at most 3 x 3 cells:
// memory and time linear in the rim.
class RimGrid {
public:
    // The cell for d's points: its longest rim edge in the chart, and no less than `minimum`
    // (the distance at which nodes merge with points, which the 3 x 3 search must cover).
    // d's points must be finite.
    static double cellFor(const BandDomain& d, double minimum) {
        double longest = 0;
        for (const auto& e : d.rimEdges)
            longest = std::max(longest, (d.domain.points[std::size_t(e[1])] -
                                         d.domain.points[std::size_t(e[0])])
                                            .norm());
        return std::max({longest, minimum, 1e-300});
    }

    RimGrid(const BandDomain& d, double cell) : m_cell(cell) {
        for (const auto& [vi, pid] : d.pointOfVertex) {
            const auto [i, j] = cellOf(d.domain.points[std::size_t(pid)]);
            m_points[key(i, j)].push_back(pid);
        }
        for (std::size_t e = 0; e < d.rimEdges.size(); ++e) {
            const Vec2 a = d.domain.points[std::size_t(d.rimEdges[e][0])],
                       b = d.domain.points[std::size_t(d.rimEdges[e][1])];
            const Vec2 slack = Vec2::Constant(1e-6 * cell);
            const auto [i0, j0] = cellOf(a.cwiseMin(b) - slack);
            const auto [i1, j1] = cellOf(a.cwiseMax(b) + slack);
            for (long long i = i0; i <= i1; ++i)
                for (long long j = j0; j <= j1; ++j) m_edges[key(i, j)].push_back(int(e));
        }
    }
    double cell() const { return m_cell; }
    std::pair<long long, long long> cellOf(const Vec2& x) const {
        return {(long long)std::floor(x.x() / m_cell), (long long)std::floor(x.y() / m_cell)};
    }
    // The points of cell (i, j), or nullptr.
    const std::vector<int>* points(long long i, long long j) const { return find(m_points, i, j); }
    // The rim edges whose box (slightly widened) meets cell (i, j), or nullptr.
    const std::vector<int>* edges(long long i, long long j) const { return find(m_edges, i, j); }

private:
    using Cells = std::unordered_map<std::uint64_t, std::vector<int>>;
    static std::uint64_t key(long long i, long long j) {
        return (std::uint64_t(i) * 0x9E3779B97F4A7C15ull) ^ std::uint64_t(j);
    }
    static const std::vector<int>* find(const Cells& cells, long long i, long long j) {
        const auto it = cells.find(key(i, j));
        return it == cells.end() ? nullptr : &it->second;
    }
    double m_cell;
    Cells m_points, m_edges;
};

using EdgeFlagsByVertices = std::unordered_map<std::pair<int, int>, std::uint8_t, PairHash>;

// The band around the whole curve has no chart, though shorter pieces of the curve would:
// - it goes round both closed directions of a torus: no periodic (u,v) chart holds the
//   annulus (the curve winds both ways) or the band that meets itself across both seams (a
//   contractible curve passing by itself closer than a face) (chooseChart);
// - in a wrapping chart a curve segment crosses a boundary rim edge (triangulate()): the
//   exponential map bends the rim's and the curve's straight (u,v) segments unlike, and a curve
//   running along the rim closer than the chords' sag crosses a chord. Pieces whose bands do
//   not wrap get the affine chart, where rim and segments are straight, as the mesh has them.
// Thrown before the mesh changes; CurveInserter::insertInPieces then inserts the curve in two
// pieces. Its message is the refusal for a curve that cannot be split further.
class BandNeedsPieces : public TrimError {
public:
    using TrimError::TrimError;
};

class CurveInserter {
public:
    CurveInserter(ShellMesh& mesh, const Surface& surface, const TrimOptions& options,
                  MeshCheckpoint* checkpoint)
        : m_shell(mesh),
          m_mesh(mesh.mesh()),
          m_surface(surface),
          m_options(options),
          m_checkpoint(checkpoint) {}

    // Inserts one curve; returns the mesh vertex of each node. Adds to result's records.
    std::vector<VH> insert(const TrimCurve& curve, TrimResult& result);
    // insert(), but a curve whose band has no chart that shorter pieces would have
    // (BandNeedsPieces: round both closed directions, or across a boundary rim edge in a
    // wrapping chart) is inserted as two open pieces, one after the other, each split again
    // the same way up to `depth` times: the second piece's band holds the first's trimming
    // edges as constraints and its end nodes as kept vertices, so the result is the whole
    // curve's. Throws what insert() throws (BandNeedsPieces past `depth`).
    std::vector<VH> insertInPieces(const TrimCurve& curve, TrimResult& result, int depth);

private:
    ShellMesh& m_shell;
    TriMesh& m_mesh;
    const Surface& m_surface;
    TrimOptions m_options;
    MeshCheckpoint* m_checkpoint;

    FH locate(const Vec3& p, const Vec2& uv, double eps) const;
    // "<what> near (x, y, z)", then what the user can change (`advice`, in model terms).
    [[noreturn]] void fail(const std::string& what, const Vec3& where, const std::string& advice = {}) const {
        throw TrimError(what + " near " + formatPoint(where, 6) + (advice.empty() ? "" : ": " + advice));
    }
    // The surface being trimmed as the advice names it.
    std::string named() const {
        return m_options.surfaceName.empty() ? std::string("this surface") : "surface \"" + m_options.surfaceName + "\"";
    }
    std::string moreSegments() const { return "use more segments on " + named() + " there"; }

    // Stage 1.
    CurveFaces locateCurve(const TrimCurve& curve) const;
    void addFacesAroundNodesOnEdges(const TrimCurve& curve, CurveFaces& on) const;
    // Stage 2.
    std::unordered_set<int> verticesNearCurve(const TrimCurve& curve, const CurveFaces& on) const;
    void unpinch(const TrimCurve& curve, std::unordered_set<int>& band) const;
    Band takeBand(const TrimCurve& curve, const CurveFaces& on) const;
    std::vector<int> facesBeyondRimNearNodes(const TrimCurve& curve, const CurveFaces& on,
                                             const std::unordered_set<int>& band) const;
    // Stage 3.
    Chart chooseChart(const TrimCurve& curve, const Band& band,
                      const std::unordered_map<int, Vec2>& uvOf) const;
    std::array<bool, 2> bandWraps(const Band& band, const std::unordered_map<int, Vec2>& uvOf) const;
    double alongSignFor(const Band& band, int axis) const;
    bool chartHoldsBand(const Band& band, const std::unordered_map<int, Vec2>& uvOf,
                        const Chart& chart) const;
    bool makeTangentChart(const Band& band, VH pole, const std::unordered_map<int, Vec2>& uvOf,
                          Chart& chart) const;
    bool makeStereographicChart(const TrimCurve& curve, const Band& band,
                                const std::unordered_map<int, Vec2>& uvOf, Chart& chart) const;
    bool makePolarChart(const Band& band, VH pole, Chart& chart) const;
    std::unordered_map<int, Vec2> unwrapBand(const TrimCurve& curve, FH start,
                                             const Band& band) const;
    // Stage 4.
    BandDomain buildDomain(const TrimCurve& curve, const Band& band,
                           const std::unordered_map<int, Vec2>& uvOf, Chart& chart) const;
    void addBandPoints(const Band& band, const std::unordered_map<int, Vec2>& uvOf,
                       const Chart& chart, BandDomain& d) const;
    void orientChart(const Band& band, const std::unordered_map<int, Vec2>& uvOf, Chart& chart,
                     BandDomain& d) const;
    void addCurveNodes(const TrimCurve& curve, const Chart& chart, BandDomain& d) const;
    void splitRimAtNode(const TrimCurve& curve, std::size_t node, const RimGrid& grid,
                        BandDomain& d) const;
    bool splitRimAtEnd(const TrimCurve& curve, std::size_t node, BandDomain& d) const;
    std::vector<int> rimChain(const TrimCurve& curve, BandDomain& d, std::size_t e) const;
    void addRimAndConstraints(const TrimCurve& curve, const Band& band, BandDomain& d) const;
    void triangulate(const TrimCurve& curve, const Chart& chart, BandDomain& d) const;
    std::vector<FH> facesBeyondFoldedRim(const BandDomain& d, const Band& band) const;
    // Stage 5.
    NewFaces replaceBand(const TrimCurve& curve, const Band& band, BandDomain& d);
    EdgeFlagsByVertices rememberEdgeFlags(const Band& band, const BandDomain& d) const;
    void addNodeAndSteinerVertices(const TrimCurve& curve, BandDomain& d);
    void flagNewEdges(const BandDomain& d, EdgeFlagsByVertices& flagsOf) const;
    // Stage 6.
    void swapEdges(const NewFaces& created, double scale, bool qualityOnly);
    bool flipImproves(HH h, double scale, bool qualityOnly) const;
    double sectorArea(VH a, VH b) const;
    bool faceNormalOk(VH a, VH b, VH c) const;
    // Stage 7, after the smoothing.
    struct InsertedVertices {
        const std::vector<VH>& nodes;
        int firstNew;  // vertices from this index on were added by the insertion
    };
    void reindexAndRecord(const TrimCurve& curve, const NewFaces& created,
                          const std::unordered_map<int, Box3>& movedOutside,
                          const InsertedVertices& inserted, TrimResult& result);
    double nodeToKept(FH f, const InsertedVertices& inserted) const;
};

FH CurveInserter::locate(const Vec3& p, const Vec2& uv, double eps) const {
    double distance = 0;
    const FH start = m_shell.nearestFace(p, &distance);
    if (!start.is_valid()) return FH();
    const Vec2 from = m_shell.uvNear(*m_mesh.cfv_begin(start), uv);
    // From a vertex of the nearest facet towards the node's (u,v): a straight walk passes each
    // face at most once.
    std::size_t budget = m_mesh.n_faces() + 2;
    return walkTo(m_shell, m_surface, start, from, uv, eps, budget, [](FH) {});
}

// ---- stage 1: faces holding each node and crossed by each segment (straight in (u,v)) ----

CurveFaces CurveInserter::locateCurve(const TrimCurve& curve) const {
    // The first node through the R-tree, each next one where the walk along the segment to it
    // ends (a search per node cost more than the walks).
    const std::size_t n = curve.positions.size();
    CurveFaces on;
    on.nodeFace.resize(n);
    on.nodeFace[0] = locate(curve.positions[0], curve.uv[0], kLocateEps);
    if (!on.nodeFace[0].is_valid())
        fail("curve node is not on the mesh", curve.positions[0],
             "the curve is farther from " + named() + "'s mesh than its faces' sag allows; " + moreSegments());
    // Hashed containers that are only looked up (never iterated, so their bucket counts do not
    // change the result) are sized up front: rehashing was a good part of re-meshing a band.
    on.segmentsOfFace.reserve(8 * n);
    const std::size_t segments = segmentCount(curve);
    // The bound on the walks, and so on the face lists they fill: the curve, refused elsewhere
    // if it passes twice through one pair of faces, crosses each face a few times at most, and
    // each segment's walk starts and ends in a face of its own node.
    const std::size_t walkBudget = 4 * m_mesh.n_faces() + 2 * segments + 16;
    std::size_t budget = walkBudget;
    for (std::size_t i = 0; i < segments; ++i) {
        const std::size_t j = (i + 1) % n;
        const FH end = walkTo(m_shell, m_surface, on.nodeFace[i], curve.uv[i], curve.uv[j],
                              kLocateEps, budget, [&](FH f) {
                                  on.faces.insert(f.idx());
                                  on.segmentsOfFace[f.idx()].push_back(int(i));
                              });
        if (budget == 0)
            fail("the walk along the trimming curve passed " + std::to_string(walkBudget) +
                     " faces (4 times the mesh's " + std::to_string(m_mesh.n_faces()) +
                     ") without reaching its end: the curve's (u,v) do not follow the mesh",
                 curve.positions[i], moreSegments());
        if (!end.is_valid()) {
            if (!locate(curve.positions[j], curve.uv[j], kLocateEps).is_valid())
                fail("curve node is not on the mesh", curve.positions[j],
                     "the curve is farther from " + named() + "'s mesh than its faces' sag allows; " + moreSegments());
            fail("trimming curve leaves the mesh between two nodes", curve.positions[i],
                 "the curve runs off " + named() + " or along its edge there; move one surface so the "
                 "curve stays inside or crosses the edge clearly, or " + moreSegments());
        }
        if (j != 0) on.nodeFace[j] = end;
    }
    addFacesAroundNodesOnEdges(curve, on);
    return on;
}

// A node on a face's edge or vertex: the faces around it belong to the band too.
void CurveInserter::addFacesAroundNodesOnEdges(const TrimCurve& curve, CurveFaces& on) const {
    const std::size_t segments = segmentCount(curve);
    for (std::size_t i = 0; i < curve.positions.size(); ++i) {
        const auto uv = locationUv(m_shell, m_surface, on.nodeFace[i], curve.uv[i]);
        // No area: every corner counts as on the node (b = -1 everywhere).
        const Vec3 b = barycentric(uv, unwrapNear(curve.uv[i], uv[0], m_shell.periods()))
                           .value_or(Vec3(-1.0, -1.0, -1.0));
        int j = 0;
        for (auto v : m_mesh.fv_range(on.nodeFace[i])) {
            if (b[(j + 1) % 3] < 1e-6 || b[(j + 2) % 3] < 1e-6)
                for (auto f : m_mesh.vf_range(v))
                    on.faces.insert(f.idx()),
                        on.segmentsOfFace[f.idx()].push_back(int(std::min(i, segments - 1)));
            ++j;
        }
    }
}

// ---- stage 2: the band ----

// Free vertices of the core's faces too close to the curve, to be dropped (the paper's
// "trimming face"): nearer than 0.55 x their mean edge length to a segment through their faces.
std::unordered_set<int> CurveInserter::verticesNearCurve(const TrimCurve& curve,
                                                         const CurveFaces& on) const {
    const std::size_t n = curve.positions.size();
    std::unordered_set<int> dropped;
    for (int fi : on.faces) {
        for (auto v : m_mesh.fv_range(m_mesh.face_handle(fi))) {
            if (dropped.count(v.idx()) || isFixedVertex(m_shell, v)) continue;
            const Vec3 p = m_shell.position(v);
            double d = std::numeric_limits<double>::infinity();
            for (auto f : m_mesh.vf_range(v)) {
                auto it = on.segmentsOfFace.find(f.idx());
                if (it == on.segmentsOfFace.end()) continue;
                for (int s : it->second)
                    d = std::min(d, segmentDistance(p, curve.positions[std::size_t(s)],
                                                    curve.positions[(std::size_t(s) + 1) % n]));
            }
            if (d < 0.55 * meanEdgeLength(m_shell, v)) dropped.insert(v.idx());
        }
    }
    return dropped;
}

// No pinched band: a vertex where band faces meet only at a corner takes all its faces.
// Each pass grows the band by at most one ring; a pinch that is still there after
// kMaxUnpinchPasses rings is not a local fold of the band but a mesh that does not fit the
// curve, refused before the band (and the time of each pass over it) grows to the whole mesh.
void CurveInserter::unpinch(const TrimCurve& curve, std::unordered_set<int>& band) const {
    constexpr int kMaxUnpinchPasses = 32;
    int passes = 0;
    for (bool changed = true; changed;) {
        changed = false;
        std::vector<VH> pinched;
        std::unordered_set<int> seen;
        seen.reserve(2 * band.size());
        for (int fi : band)
            for (auto v : m_mesh.fv_range(m_mesh.face_handle(fi))) {
                if (!seen.insert(v.idx()).second || m_mesh.is_boundary(v)) continue;
                int transitions = 0;
                for (auto h : m_mesh.voh_range(v)) {
                    const FH a = m_mesh.face_handle(h), b = m_mesh.opposite_face_handle(h);
                    transitions += (a.is_valid() && band.count(a.idx())) !=
                                   (b.is_valid() && band.count(b.idx()));
                }
                if (transitions > 2) pinched.push_back(v);
            }
        for (VH v : pinched)
            for (auto f : m_mesh.vf_range(v)) changed |= band.insert(f.idx()).second;
        if (changed && ++passes > kMaxUnpinchPasses)
            fail("the band around the trimming curve is still pinched after growing it by " +
                     std::to_string(kMaxUnpinchPasses) + " rings of faces (" +
                     std::to_string(band.size()) + " faces)",
                 pinched.empty() ? curve.positions[0] : m_shell.position(pinched.front()), moreSegments());
    }
}

// The faces across the rim edges that a curve node passes closer to than kNearRimEdge of the
// edge's length: kept, such an edge and the node would make a sliver that neither swaps nor
// smoothing can mend (both ends are fixed). Taking the face beyond moves the rim outward by
// one face there, within the band's one-ring. Only the edges of each node's own faces are
// looked at (a node nearer to another face's edge lies on that face's edge: its faces are in
// the band); boundary and trimming edges stay (they cannot move). O(nodes).
std::vector<int> CurveInserter::facesBeyondRimNearNodes(const TrimCurve& curve,
                                                        const CurveFaces& on,
                                                        const std::unordered_set<int>& band) const {
    constexpr double kNearRimEdge = 0.25;
    std::vector<int> beyond;
    for (std::size_t i = 0; i < curve.positions.size(); ++i) {
        const Vec3& x = curve.positions[i];
        for (auto h : m_mesh.fh_range(on.nodeFace[i])) {
            const FH g = m_mesh.opposite_face_handle(h);
            const EH e = m_mesh.edge_handle(h);
            if (!g.is_valid() || band.count(g.idx()) || (m_shell.edgeFlags(e) & (EdgeOnBoundary | EdgeOnTrimming)))
                continue;
            const Vec3 a = m_shell.position(m_mesh.from_vertex_handle(h)),
                       b = m_shell.position(m_mesh.to_vertex_handle(h));
            // A node on the edge's end is that vertex, not a sliver.
            if (std::min((x - a).norm(), (x - b).norm()) <= m_options.tolerance) continue;
            if (segmentDistance(x, a, b) < kNearRimEdge * (b - a).norm()) beyond.push_back(g.idx());
        }
    }
    return beyond;
}

Band CurveInserter::takeBand(const TrimCurve& curve, const CurveFaces& on) const {
    Band band{on.faces, verticesNearCurve(curve, on), {}};
    for (int vi : band.dropped)
        for (auto f : m_mesh.vf_range(m_mesh.vertex_handle(vi))) band.faces.insert(f.idx());
    for (int fi : facesBeyondRimNearNodes(curve, on, band.faces)) band.faces.insert(fi);
    unpinch(curve, band.faces);
    for (int fi : band.faces)
        for (auto v : m_mesh.fv_range(m_mesh.face_handle(fi))) band.vertices.insert(v.idx());
    return band;
}

// ---- stage 3: the chart ----

// Whether the band goes around each closed direction: one unwrapped copy of it then cannot
// hold every face (the propagation meets itself a period away, and some face's corners lie in
// two copies). A curve that does not close round the tube may still have a band that does: the
// curve passes by itself there, less than an edge away.
std::array<bool, 2> CurveInserter::bandWraps(const Band& band,
                                              const std::unordered_map<int, Vec2>& uvOf) const {
    std::array<bool, 2> wraps{false, false};
    const std::array<double, 2> period{m_shell.periodU(), m_shell.periodV()};
    for (int fi : band.faces) {
        std::array<Vec2, 3> uv;
        int k = 0;
        for (auto v : m_mesh.fv_range(m_mesh.face_handle(fi))) uv[std::size_t(k++)] = uvOf.at(v.idx());
        for (int axis = 0; axis < 2; ++axis) {
            if (!(period[std::size_t(axis)] > 0)) continue;
            for (int i = 0; i < 3; ++i)
                if (std::abs(uv[std::size_t(i)][axis] - uv[std::size_t((i + 1) % 3)][axis]) >
                    0.5 * period[std::size_t(axis)])
                    wraps[std::size_t(axis)] = true;
        }
    }
    return wraps;
}

// The wrap chart's alongSign (Chart): -1 when the band touches the boundary at the upper end
// of the along parameter (`axis`) and not the one at its lower end.
double CurveInserter::alongSignFor(const Band& band, int axis) const {
    bool lower = false, upper = false;
    for (int vi : band.vertices) {
        const VH v = m_mesh.vertex_handle(vi);
        if (!m_mesh.is_boundary(v)) continue;
        (m_shell.wrapUv(m_shell.uv(v))[axis] > 0.5 ? upper : lower) = true;
    }
    return upper && !lower ? -1.0 : 1.0;
}

Chart CurveInserter::chooseChart(const TrimCurve& curve, const Band& band,
                                 const std::unordered_map<int, Vec2>& uvOf) const {
    Chart chart;
    // The chart works in the curve's unwrapped frame; derivatives at the wrapped point.
    chart.ref = curve.uv[0];
    const Vec2 ref = m_shell.wrapUv(curve.uv[0]);
    Vec3 su, sv;
    m_surface.derivatives(ref.x(), ref.y(), su, sv);
    // The curve's own (u,v) are continuous: a closed curve that winds around a closed direction
    // ends a whole period away from where it started.
    double windU = 0, windV = 0;
    if (curve.closed) {
        const Vec2 span = curve.uv.back() - curve.uv.front();
        if (m_shell.periodU() > 0) windU = std::round(span.x() / m_shell.periodU());
        if (m_shell.periodV() > 0) windV = std::round(span.y() / m_shell.periodV());
    }
    // A band that wraps needs a chart that does, whether or not its curve winds.
    const std::array<bool, 2> wraps = bandWraps(band, uvOf);
    if (wraps[0] && windU == 0) windU = 1;
    if (wraps[1] && windV == 0) windV = 1;
    VH pole;
    for (int vi : band.vertices)
        if (degenerateAxis(m_surface, m_shell.uv(m_mesh.vertex_handle(vi))) >= 0)
            pole = m_mesh.vertex_handle(vi);
    if (pole.is_valid() && makePolarChart(band, pole, chart)) {
    } else if (pole.is_valid()) {
        // Both poles, or a patch's collapsed side: the first chart that holds the band
        // one-to-one (a plane holds a band within a hemisphere, the stereographic chart one
        // that misses a direction from its centre of curvature: a ring through both poles).
        if (!makeTangentChart(band, pole, uvOf, chart) &&
            !makeStereographicChart(curve, band, uvOf, chart))
            fail("the band around the trimming curve near a pole does not fit in one chart",
                 curve.positions[0], "use more segments on " + named() + " around its pole");
    } else if (windU != 0 && windV != 0) {
        // Caught by insertInPieces, which inserts the curve in shorter pieces (the mesh is
        // unchanged so far); thrown on when the pieces cannot be split further.
        throw BandNeedsPieces(
            "the band around the trimming curve winds around both closed directions of " +
            named() + " and fits no chart near " + formatPoint(curve.positions[0], 6) +
            ": move the other surface so the curve goes around " + named() +
            " one way only, or model " + named() + " as two patches");
    } else if (windU != 0) {
        chart.kind = Chart::Kind::WrapU;
        chart.scaleAlong = sv.norm();
        chart.circumference = su.norm();
        chart.alongSign = alongSignFor(band, 1);
    } else if (windV != 0) {
        chart.kind = Chart::Kind::WrapV;
        chart.scaleAlong = su.norm();
        chart.circumference = sv.norm();
        chart.alongSign = alongSignFor(band, 0);
    } else {
        Eigen::Matrix2d metric;
        metric << su.dot(su), su.dot(sv), su.dot(sv), sv.dot(sv);
        Eigen::LLT<Eigen::Matrix2d> llt(metric);
        if (llt.info() != Eigen::Success)
            fail("the surface is degenerate at the trimming curve", curve.positions[0],
                 "the curve passes through a pole or an apex of " + named() +
                     " (no tangent plane there); move the other surface so the curve keeps off it");
        chart.lt = llt.matrixL().transpose();
    }
    return chart;
}

// (u,v) degenerate at a pole: a polar chart of (u,v) around it (Chart::Polar), which holds
// any band with that one pole whatever part of the surface it covers (projected on a tangent
// plane, a band reaching more than a hemisphere from the pole folded or was refused). False,
// with the chart unchanged, when the band holds another pole or the angle does not go round
// (a collapsed side of a patch): the tangent plane then.
bool CurveInserter::makePolarChart(const Band& band, VH pole, Chart& chart) const {
    const Vec2 at = m_shell.uv(pole);
    const int axis = degenerateAxis(m_surface, at);
    const double period = axis == 0 ? m_shell.periodU() : m_shell.periodV();
    if (axis < 0 || !(period > 0)) return false;
    const int radial = 1 - axis;
    for (int vi : band.vertices) {
        const Vec2 uv = m_shell.uv(m_mesh.vertex_handle(vi));
        if (degenerateAxis(m_surface, uv) >= 0 && uv[radial] != at[radial]) return false;
    }
    // The developed angle: circumferential over radial speed times the radius, next to the
    // pole (at a hundredth of the way to the nearest band vertex's ring, for the limit).
    double nearest = std::numeric_limits<double>::infinity();
    for (int vi : band.vertices) {
        const double d = std::abs(m_shell.uv(m_mesh.vertex_handle(vi))[radial] - at[radial]);
        if (d > 0) nearest = std::min(nearest, d);
    }
    double ratio = 1.0;
    if (std::isfinite(nearest)) {
        Vec2 near = at;
        const double step = 0.01 * nearest;
        near[radial] += at[radial] < 0.5 ? step : -step;
        Vec3 su, sv;
        m_surface.derivatives(near.x(), near.y(), su, sv);
        const double around = (axis == 0 ? su : sv).norm(), out = (axis == 0 ? sv : su).norm();
        if (out > 0 && std::isfinite(around / out))
            ratio = std::clamp(around * period / (2.0 * std::numbers::pi * out * step), 0.25, 1.0);
    }
    chart.kind = Chart::Kind::Polar;
    chart.angleAxis = axis;
    chart.poleRadial = at[radial];
    chart.anglePeriod = period;
    chart.coneRatio = ratio;
    return true;
}

// Whether every band face comes out with one orientation in the chart (exact predicate, no
// face flat): the chart then folds no face of the band. The sign itself is orientChart's.
bool CurveInserter::chartHoldsBand(const Band& band, const std::unordered_map<int, Vec2>& uvOf,
                                   const Chart& chart) const {
    int sign = 0;
    for (int fi : band.faces) {
        std::array<Vec2, 3> x;
        int k = 0;
        for (auto v : m_mesh.fv_range(m_mesh.face_handle(fi)))
            x[std::size_t(k++)] = chart.map(uvOf.at(v.idx()), m_shell.position(v));
        if (!x[0].allFinite() || !x[1].allFinite() || !x[2].allFinite()) return false;
        const int o = orientation(x[0], x[1], x[2]);
        if (o == 0 || (sign != 0 && o != sign)) return false;
        sign = o;
    }
    return sign != 0;
}

// (u,v) degenerate at a pole: project on the plane normal to the band's mean normal (the
// pole's normal when the band is a cap around it; a ring passing near the pole projects
// one-to-one too as long as the band stays within a hemisphere). False, with the chart's kind
// set but unused, when the projection folds a band face.
bool CurveInserter::makeTangentChart(const Band& band, VH pole,
                                     const std::unordered_map<int, Vec2>& uvOf, Chart& chart) const {
    Vec3 normal = Vec3::Zero();
    for (int fi : band.faces) {
        auto fv = m_mesh.cfv_iter(m_mesh.face_handle(fi));
        const Vec3 a = m_shell.position(*fv), b = m_shell.position(*++fv),
                   c = m_shell.position(*++fv);
        normal += (b - a).cross(c - a);
    }
    if (!(normal.norm() > 0)) return false;
    normal.normalize();
    Chart tangent = chart;
    tangent.kind = Chart::Kind::Tangent;
    tangent.origin = m_shell.position(pole);
    tangent.e1 =
        (std::abs(normal.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(normal).normalized();
    tangent.e2 = normal.cross(tangent.e1);
    if (!chartHoldsBand(band, uvOf, tangent)) return false;
    chart = tangent;
    return true;
}

// A band holding both poles of a sphere (a ring through them on a coarse mesh) is more than a
// hemisphere: no plane holds it. Stereographic chart (Chart::Stereographic): the origin is the
// point nearest (least squares) to the lines normal to the band's faces through their
// circumcentres, which all pass through a sphere's centre; `away` the candidate direction
// (minus the band's mean direction, the axes of its directions' second moment, both ways)
// farthest from every band vertex and curve node. False, with the chart unchanged, when the
// lines do not meet (a flat band) or the chart folds a band face. O(band).
bool CurveInserter::makeStereographicChart(const TrimCurve& curve, const Band& band,
                                           const std::unordered_map<int, Vec2>& uvOf,
                                           Chart& chart) const {
    Eigen::Matrix3d lhs = Eigen::Matrix3d::Zero();
    Vec3 rhs = Vec3::Zero();
    for (int fi : band.faces) {
        auto fv = m_mesh.cfv_iter(m_mesh.face_handle(fi));
        const Vec3 a = m_shell.position(*fv), b = m_shell.position(*++fv),
                   c = m_shell.position(*++fv);
        const Vec3 ab = b - a, ac = c - a, n = ab.cross(ac);
        const double n2 = n.squaredNorm();
        if (!(n2 > 0)) continue;
        const Vec3 circumcentre =
            a + (ac.squaredNorm() * n.cross(ab) + ab.squaredNorm() * ac.cross(n)) / (2.0 * n2);
        const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - n * n.transpose() / n2;
        lhs += across;
        rhs += across * circumcentre;
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> lines(lhs);
    if (lines.info() != Eigen::Success || !(lines.eigenvalues()[0] > 0)) return false;
    const Vec3 origin = lhs.ldlt().solve(rhs);
    if (!origin.allFinite()) return false;

    std::vector<Vec3> directions;
    directions.reserve(band.vertices.size() + curve.positions.size());
    double radius = 0;
    for (int vi : band.vertices) {
        const Vec3 r = m_shell.position(m_mesh.vertex_handle(vi)) - origin;
        if (!(r.norm() > 0)) return false;
        radius += r.norm();
        directions.push_back(r.normalized());
    }
    for (const Vec3& p : curve.positions)
        if ((p - origin).norm() > 0) directions.push_back((p - origin).normalized());
    radius /= double(band.vertices.size());
    Eigen::Matrix3d moment = Eigen::Matrix3d::Zero();
    Vec3 mean = Vec3::Zero();
    for (const Vec3& q : directions) moment += q * q.transpose(), mean += q;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> axes(moment);
    std::vector<Vec3> candidates;
    if (mean.norm() > 0) candidates.push_back(-mean.normalized());
    for (int k = 0; k < 3; ++k) {
        candidates.push_back(axes.eigenvectors().col(k).normalized());
        candidates.push_back(-axes.eigenvectors().col(k).normalized());
    }
    Vec3 away = Vec3::Zero();
    double best = std::numeric_limits<double>::infinity();
    for (const Vec3& candidate : candidates) {
        if (!candidate.allFinite()) continue;
        double nearest = -1.0;
        for (const Vec3& q : directions) nearest = std::max(nearest, q.dot(candidate));
        if (nearest < best) best = nearest, away = candidate;
    }
    if (!(best < 1.0)) return false;
    Chart stereographic = chart;
    stereographic.kind = Chart::Kind::Stereographic;
    stereographic.origin = origin;
    stereographic.away = away;
    stereographic.e1 =
        (std::abs(away.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(away).normalized();
    stereographic.e2 = away.cross(stereographic.e1);
    stereographic.surface = &m_surface;
    stereographic.radius = radius;
    stereographic.tolerance = m_options.tolerance;
    if (!chartHoldsBand(band, uvOf, stereographic)) return false;
    chart = stereographic;
    return true;
}

// Unwrapped (u,v) of the band's vertices by propagation from the first node's face (charts
// that do not wrap need one continuous copy of the band). Band vertices are so unwrapped near
// the first node, and the nodes need no shift.
std::unordered_map<int, Vec2> CurveInserter::unwrapBand(const TrimCurve& curve, FH start,
                                                        const Band& band) const {
    std::unordered_map<int, Vec2> uvOf;
    uvOf.reserve(band.vertices.size());
    std::vector<FH> stack{start};
    std::unordered_set<int> visited{start.idx()};
    visited.reserve(band.faces.size());
    for (auto v : m_mesh.fv_range(start)) uvOf[v.idx()] = m_shell.uvNear(v, curve.uv[0]);
    while (!stack.empty()) {
        const FH f = stack.back();
        stack.pop_back();
        Vec2 anchor = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
        for (auto v : m_mesh.fv_range(f))
            if (uvOf.count(v.idx())) anchor = uvOf[v.idx()];
        for (auto v : m_mesh.fv_range(f))
            if (!uvOf.count(v.idx())) uvOf[v.idx()] = m_shell.uvNear(v, anchor);
        for (auto h : m_mesh.fh_range(f)) {
            const FH g = m_mesh.opposite_face_handle(h);
            if (g.is_valid() && band.faces.count(g.idx()) && visited.insert(g.idx()).second)
                stack.push_back(g);
        }
    }
    if (visited.size() != band.faces.size())
        fail("the band around the trimming curve is not connected", curve.positions[0],
             moreSegments() + ", or move one surface so the curve keeps off " + named() + "'s edge");
    return uvOf;
}

// ---- stage 4: the planar domain (rim loops, kept inner vertices, curve nodes) ----

BandDomain CurveInserter::buildDomain(const TrimCurve& curve, const Band& band,
                                      const std::unordered_map<int, Vec2>& uvOf,
                                      Chart& chart) const {
    BandDomain d;
    addBandPoints(band, uvOf, chart, d);
    orientChart(band, uvOf, chart, d);
    for (HH h : d.rimHalfedges)
        d.scale = std::max(d.scale, edgeLength(m_shell, m_mesh.edge_handle(h)));
    addCurveNodes(curve, chart, d);
    addRimAndConstraints(curve, band, d);
    triangulate(curve, chart, d);
    return d;
}

// The rim's vertices (as rim edges) first, then the kept inner vertices.
void CurveInserter::addBandPoints(const Band& band, const std::unordered_map<int, Vec2>& uvOf,
                                  const Chart& chart, BandDomain& d) const {
    const auto add = [&](VH v) {
        if (auto it = d.pointOfVertex.find(v.idx()); it != d.pointOfVertex.end()) return it->second;
        const Vec2& uv = uvOf.at(v.idx());
        const int id = d.addPoint(chart.map(uv, m_shell.position(v)), uv, v);
        d.pointOfVertex[v.idx()] = id;
        return id;
    };
    for (int fi : band.faces)
        for (auto h : m_mesh.fh_range(m_mesh.face_handle(fi))) {
            const FH g = m_mesh.opposite_face_handle(h);
            if (g.is_valid() && band.faces.count(g.idx())) continue;
            d.rimHalfedges.push_back(h);
        }
    for (HH h : d.rimHalfedges)
        d.rimEdges.push_back({add(m_mesh.from_vertex_handle(h)), add(m_mesh.to_vertex_handle(h))});
    for (int vi : band.vertices)
        if (!band.dropped.count(vi)) add(m_mesh.vertex_handle(vi));
}

// The band's original faces must come out counter-clockwise in the chart: if they do not, the
// chart is mirrored (and the points already mapped with it).
void CurveInserter::orientChart(const Band& band, const std::unordered_map<int, Vec2>& uvOf,
                                Chart& chart, BandDomain& d) const {
    double area = 0;
    for (int fi : band.faces) {
        std::array<Vec2, 3> x;
        int k = 0;
        for (auto v : m_mesh.fv_range(m_mesh.face_handle(fi)))
            x[std::size_t(k++)] = chart.map(uvOf.at(v.idx()), m_shell.position(v));
        area += cross2(x[1] - x[0], x[2] - x[0]);
    }
    if (area < 0) {
        chart.mirror = -1.0;
        for (auto& p : d.domain.points) p.y() = -p.y();
    }
}

// Curve nodes; a node on a kept vertex (a boundary vertex) becomes that vertex, one on a rim
// edge splits it.
void CurveInserter::addCurveNodes(const TrimCurve& curve, const Chart& chart, BandDomain& d) const {
    const std::size_t n = curve.positions.size();
    const double mergeDistance = 1e-7 * d.scale;
    for (const Vec2& x : d.domain.points)
        if (!x.allFinite())
            fail("the chart of the band around the trimming curve is not finite (the band spans "
                 "too much of the surface)",
                 curve.positions[0], moreSegments());
    const RimGrid grid(d, RimGrid::cellFor(d, mergeDistance));
    d.nodePoint.assign(n, -1);
    d.nodeVertex.assign(n, VH());
    for (std::size_t i = 0; i < n; ++i) {
        const Vec2 x = chart.map(curve.uv[i], curve.positions[i]);
        if (!x.allFinite())
            fail("the chart of the band around the trimming curve is not finite (the band spans "
                 "too much of the surface)",
                 curve.positions[i], moreSegments());
        // The merge distance in space, as the chart scales it at x (no more than the 3 x 3 cells
        // searched): on a wrapping chart of a band far along a thin tube, points 1e-9 from its
        // centre were nodes' whole edge lengths apart in space, and merged.
        const double mergeHere = std::min(mergeDistance * chart.lengthScale(x), grid.cell());
        const auto [ci, cj] = grid.cellOf(x);
        for (long long di = -1; di <= 1 && d.nodePoint[i] < 0; ++di)
            for (long long dj = -1; dj <= 1; ++dj) {
                const std::vector<int>* points = grid.points(ci + di, cj + dj);
                if (!points) continue;
                for (int pid : *points)
                    if ((d.domain.points[std::size_t(pid)] - x).norm() <= mergeHere) {
                        d.nodePoint[i] = pid;
                        d.nodeVertex[i] = d.vertexOfPoint[std::size_t(pid)];
                    }
            }
        if (d.nodePoint[i] >= 0) continue;
        d.nodePoint[i] = d.addPoint(x, curve.uv[i], VH());
        const bool end = !curve.closed && ((i == 0 && curve.endEdge[0] >= 0) ||
                                           (i + 1 == n && curve.endEdge[1] >= 0));
        if (!end || !splitRimAtEnd(curve, i, d)) splitRimAtNode(curve, i, grid, d);
    }
}

// An open curve's end lies on a boundary or trimming edge by construction (TrimCurve::endEdge:
// the point where that edge meets the other surface), so it splits the rim there whatever the
// chart makes of it: in a wrapping chart a boundary edge is a chord of a circle and its node
// lies off the chord, and in any chart the node may be off the edge's line by rounding (the
// collinearity test found neither, and the edge passed through the node or the node was left
// between the edge and the band). The rim edge is the boundary or trimming edge nearest to
// the node in space: the end edge itself or, when an earlier curve split it, one of its
// pieces. False when the band's rim holds no boundary or trimming edge.
bool CurveInserter::splitRimAtEnd(const TrimCurve& curve, std::size_t node, BandDomain& d) const {
    int best = -1;
    double bestDistance = std::numeric_limits<double>::infinity();
    for (std::size_t e = 0; e < d.rimHalfedges.size(); ++e) {
        const HH h = d.rimHalfedges[e];
        const EH edge = m_mesh.edge_handle(h);
        if (!(m_shell.edgeFlags(edge) & (EdgeOnBoundary | EdgeOnTrimming)) && !m_mesh.is_boundary(edge))
            continue;
        const double distance =
            segmentDistance(curve.positions[node], m_shell.position(m_mesh.from_vertex_handle(h)),
                            m_shell.position(m_mesh.to_vertex_handle(h)));
        if (distance < bestDistance || (distance == bestDistance && edge.idx() == curve.endEdge[node ? 1 : 0])) {
            bestDistance = distance;
            best = int(e);
        }
    }
    if (best < 0) return false;
    d.splitRimEdges[best].emplace_back(int(node), d.nodePoint[node]);
    return true;
}

// A new node on a rim edge splits that edge (rim edges never go): only a boundary or
// trimming edge may be split, since the faces beyond any other one are not re-meshed.
void CurveInserter::splitRimAtNode(const TrimCurve& curve, std::size_t node, const RimGrid& grid,
                                   BandDomain& d) const {
    const Vec2 x = d.domain.points[std::size_t(d.nodePoint[node])];
    const auto [ci, cj] = grid.cellOf(x);
    const std::vector<int>* candidates = grid.edges(ci, cj);
    if (!candidates) return;
    std::vector<int> edgesHere = *candidates;
    std::sort(edgesHere.begin(), edgesHere.end());  // the last edge found wins, as before
    for (const int ei : edgesHere) {
        const auto e = std::size_t(ei);
        const Vec2 a = d.domain.points[std::size_t(d.rimEdges[e][0])],
                   b = d.domain.points[std::size_t(d.rimEdges[e][1])];
        const double length = (b - a).norm();
        if (length <= 0) continue;
        const double off = std::abs(cross2(b - a, x - a)) / length;
        const double along = (x - a).dot(b - a) / (length * length);
        if (off <= 1e-7 * length && along > 0 && along < 1) {
            const HH h = d.rimHalfedges[e];
            if (!(m_shell.edgeFlags(m_mesh.edge_handle(h)) & (EdgeOnBoundary | EdgeOnTrimming)) &&
                !m_mesh.is_boundary(m_mesh.edge_handle(h)))
                fail("curve node on the rim of the re-meshed band", curve.positions[node],
                     "the curve touches an edge of " + named() + "'s band of faces without crossing it; " +
                         moreSegments() + ", or move one surface a little so the curve crosses cleanly");
            d.splitRimEdges[int(e)].emplace_back(int(node), d.nodePoint[node]);
        }
    }
}

// Rim edge e as a chain of points: its ends, and between them the nodes that split it in their
// order along the edge in space (recorded in d.splitChains for split edges).
std::vector<int> CurveInserter::rimChain(const TrimCurve& curve, BandDomain& d, std::size_t e) const {
    const auto& rim = d.rimEdges[e];
    const auto it = d.splitRimEdges.find(int(e));
    if (it == d.splitRimEdges.end()) return {rim[0], rim[1]};
    const Vec3 a = m_shell.position(m_mesh.from_vertex_handle(d.rimHalfedges[e])),
               b = m_shell.position(m_mesh.to_vertex_handle(d.rimHalfedges[e]));
    std::vector<std::pair<double, int>> along;
    for (const auto& [node, point] : it->second)
        along.emplace_back((curve.positions[std::size_t(node)] - a).dot(b - a), point);
    std::sort(along.begin(), along.end());
    std::vector<int> chain{rim[0]};
    for (const auto& [t, point] : along)
        if (point != chain.back()) chain.push_back(point);
    chain.push_back(rim[1]);
    d.splitChains[int(e)] = chain;
    return chain;
}

// The rim (split where nodes lie on it) as the domain's boundary; the curve's segments and
// the earlier trimming edges inside the band as its constraints.
void CurveInserter::addRimAndConstraints(const TrimCurve& curve, const Band& band,
                                         BandDomain& d) const {
    for (std::size_t e = 0; e < d.rimEdges.size(); ++e) {
        const std::vector<int> chain = rimChain(curve, d, e);
        for (std::size_t k = 0; k + 1 < chain.size(); ++k)
            d.domain.boundary.push_back({chain[k], chain[k + 1]});
    }
    const std::size_t n = curve.positions.size(), segments = segmentCount(curve);
    for (std::size_t i = 0; i < segments; ++i) {
        const int a = d.nodePoint[i], b = d.nodePoint[(i + 1) % n];
        if (a != b) d.domain.constraints.push_back({a, b});
    }
    for (int fi : band.faces)
        for (auto h : m_mesh.fh_range(m_mesh.face_handle(fi))) {
            const EH e = m_mesh.edge_handle(h);
            const FH g = m_mesh.opposite_face_handle(h);
            if (!(m_shell.edgeFlags(e) & EdgeOnTrimming) || !g.is_valid() ||
                !band.faces.count(g.idx()))
                continue;
            const VH a = m_mesh.from_vertex_handle(h), b = m_mesh.to_vertex_handle(h);
            if (a.idx() > b.idx()) continue;
            if (band.dropped.count(a.idx()) || band.dropped.count(b.idx()))
                fail("trimming curves too close", m_shell.position(a),
                     "the new curve runs within a face of an earlier trimming curve of " + named() +
                         "; move the surfaces apart there, or " + moreSegments());
            d.domain.constraints.push_back(
                {d.pointOfVertex.at(a.idx()), d.pointOfVertex.at(b.idx())});
        }
}

void CurveInserter::triangulate(const TrimCurve& curve, const Chart& chart, BandDomain& d) const {
    try {
        d.triangles = triangulateDomain(d.domain);
    } catch (const TriangulationError& e) {
        // A curve segment across an inner rim edge (neither boundary nor trimming, so it may
        // go): on a mesh coarse against the curve a node lies beyond the edge's chord in the
        // chart, as it does in space when closer to the edge than its sag. The band takes the
        // face beyond and is charted again (the caller's rounds), as for a fold.
        if (e.points().size() == 4) {
            const std::array<int, 2> crossed{e.points()[2], e.points()[3]};
            for (std::size_t r = 0; r < d.rimEdges.size(); ++r) {
                const auto& rim = d.rimEdges[r];
                if (edgeKey(rim[0], rim[1]) != edgeKey(crossed[0], crossed[1]) || d.splitRimEdges.count(int(r)))
                    continue;
                const EH edge = m_mesh.edge_handle(d.rimHalfedges[r]);
                if ((m_shell.edgeFlags(edge) & (EdgeOnBoundary | EdgeOnTrimming)) || m_mesh.is_boundary(edge))
                    break;
                d.crossedRimFace = m_mesh.opposite_face_handle(d.rimHalfedges[r]);
                if (d.crossedRimFace.is_valid()) return;
                break;
            }
        }
        // Said at the points the triangulator names, in 3D; its indices mean nothing to a user.
        Vec3 where = Vec3::Zero();
        int known = 0;
        for (const int p : e.points()) {
            if (p < 0 || std::size_t(p) >= d.domain.points.size()) continue;
            if (std::size_t(p) < d.vertexOfPoint.size() && d.vertexOfPoint[std::size_t(p)].is_valid()) {
                where += m_shell.position(d.vertexOfPoint[std::size_t(p)]);
                ++known;
                continue;
            }
            for (std::size_t i = 0; i < d.nodePoint.size(); ++i)
                if (d.nodePoint[i] == p && i < curve.positions.size()) {
                    where += curve.positions[i];
                    ++known;
                    break;
                }
        }
        const Vec3 at = known > 0 ? Vec3(where / known) : curve.positions[0];
        const std::string what =
            "cannot re-triangulate around the trimming curve near " + formatPoint(at, 6) +
            ": the curve meets " + named() +
            "'s edge, an earlier trimming curve or a mesh node closer than its mesh resolves; " +
            moreSegments() + ", or move one surface a little so the curve crosses clearly";
        if (chart.kind == Chart::Kind::WrapU || chart.kind == Chart::Kind::WrapV)
            throw BandNeedsPieces(what);
        throw TrimError(what);
    }
    d.firstSteiner = d.domain.points.size();
    SplittableBoundary boundary;
    boundary.chains = &d.splitChains;
    boundary.rimEdges = &d.rimEdges;
    // The rim's pieces on the surface's boundary along iso-parameter lines (the (u,v) midpoint
    // stays on them), by rim edge; then, through the rim's grid (a piece is shorter than its
    // cell), the curve node nearest each piece within kSplitNear of its length.
    std::unordered_map<int, std::vector<std::array<int, 2>>> piecesOf;
    for (std::size_t e = 0; e < d.rimEdges.size(); ++e) {
        const EH edge = m_mesh.edge_handle(d.rimHalfedges[e]);
        const std::uint8_t flags = m_shell.edgeFlags(edge);
        if ((flags & EdgeOnTrimming) || !((flags & EdgeOnBoundary) || m_mesh.is_boundary(edge))) continue;
        const auto it = d.splitChains.find(int(e));
        const std::vector<int> chain = it != d.splitChains.end() ? it->second
                                                                 : std::vector<int>{d.rimEdges[e][0], d.rimEdges[e][1]};
        for (std::size_t k = 0; k + 1 < chain.size(); ++k) {
            const Vec2 a = d.pointUv[std::size_t(chain[k])],
                       b = unwrapNear(d.pointUv[std::size_t(chain[k + 1])], a, m_shell.periods());
            const Vec2 delta = (b - a).cwiseAbs();
            if (delta.minCoeff() <= 1e-12 * (1.0 + a.cwiseAbs().maxCoeff()) && delta.maxCoeff() > 0)
                piecesOf[int(e)].push_back({chain[k], chain[k + 1]});
        }
    }
    if (!piecesOf.empty()) {
        const RimGrid grid(d, RimGrid::cellFor(d, 0.0));
        std::unordered_map<std::pair<int, int>, double, PairHash> nearestDistance;
        for (const int node : d.nodePoint) {
            const Vec2 x = d.domain.points[std::size_t(node)];
            const auto [ci, cj] = grid.cellOf(x);
            for (long long di = -1; di <= 1; ++di)
                for (long long dj = -1; dj <= 1; ++dj) {
                    const std::vector<int>* edges = grid.edges(ci + di, cj + dj);
                    if (!edges) continue;
                    for (const int e : *edges) {
                        const auto it = piecesOf.find(e);
                        if (it == piecesOf.end()) continue;
                        for (const auto& [a, b] : it->second) {
                            if (node == a || node == b) continue;
                            const Vec2 p = d.domain.points[std::size_t(a)], q = d.domain.points[std::size_t(b)];
                            const double distance = segmentDistance(x, p, q);
                            if (!(distance < kSplitNear * (q - p).norm())) continue;
                            const auto key = edgeKey(a, b);
                            const auto [at, first] = nearestDistance.try_emplace(key, distance);
                            if (!first && !(distance < at->second)) continue;
                            at->second = distance;
                            boundary.rimOfSegment[key] = {e, node};
                        }
                    }
                }
        }
    }
    // Refined, fanned and, where a fan went in, refined again: the fans' small points next to
    // a fixed vertex leave that vertex's long edges poor triangles, which the second pass
    // mends (splitting the boundary there).
    refineWithSteinerPoints(m_shell, m_surface, chart, d.domain, d.pointUv, d.triangles,
                            m_options.offCentres, boundary);
    if (fanFixedCorners(m_shell, m_surface, chart, d.domain, d.pointUv, d.triangles) > 0)
        refineWithSteinerPoints(m_shell, m_surface, chart, d.domain, d.pointUv, d.triangles,
                                m_options.offCentres, boundary);
    d.boundarySplits = boundary.splits;
    if (boundary.splits > 0) {
        const Vec2 uv = m_shell.wrapUv(boundary.firstUv);
        d.firstBoundarySplit = m_surface.point(uv.x(), uv.y());
    }
}

// The faces beyond the band's inner rim edges (neither boundary nor trimming: they may go) of
// the triangles that would face against the surface: in space, from the points' positions
// (mesh vertices, nodes and Steiner points on the surface), against the surface's normals at
// their corners (not at a (u,v) centroid, meaningless next to a pole).
std::vector<FH> CurveInserter::facesBeyondFoldedRim(const BandDomain& d, const Band& band) const {
    std::vector<FH> beyond;
    const auto position = [&](int p) {
        // Steiner points (past vertexOfPoint's end) and nodes have no vertex yet.
        if (std::size_t(p) < d.vertexOfPoint.size() && d.vertexOfPoint[std::size_t(p)].is_valid())
            return m_shell.position(d.vertexOfPoint[std::size_t(p)]);
        const Vec2 uv = m_shell.wrapUv(d.pointUv[std::size_t(p)]);
        return m_surface.point(uv.x(), uv.y());
    };
    std::unordered_map<std::pair<int, int>, HH, PairHash> rimOf;
    for (std::size_t e = 0; e < d.rimEdges.size(); ++e)
        if (!d.splitRimEdges.count(int(e)))
            rimOf[edgeKey(d.rimEdges[e][0], d.rimEdges[e][1])] = d.rimHalfedges[e];
    std::unordered_set<int> added;
    for (const auto& t : d.triangles) {
        const Vec3 a = position(t[0]), b = position(t[1]), c = position(t[2]);
        Vec3 normal = Vec3::Zero();
        for (int p : t) {
            const Vec2 uv = m_shell.wrapUv(d.pointUv[std::size_t(p)]);
            Vec3 su, sv;
            m_surface.derivatives(uv.x(), uv.y(), su, sv);
            const Vec3 n = su.cross(sv);
            const double scale = (su.norm() + sv.norm()) * (su.norm() + sv.norm());
            if (n.allFinite() && n.norm() > 1e-9 * scale) normal += n.normalized();
        }
        if (!((b - a).cross(c - a).dot(normal) <= 0)) continue;
        for (int k = 0; k < 3; ++k) {
            const auto it = rimOf.find(edgeKey(t[std::size_t(k)], t[std::size_t((k + 1) % 3)]));
            if (it == rimOf.end()) continue;
            const EH e = m_mesh.edge_handle(it->second);
            if ((m_shell.edgeFlags(e) & (EdgeOnBoundary | EdgeOnTrimming)) || m_mesh.is_boundary(e))
                continue;
            const FH g = m_mesh.opposite_face_handle(it->second);
            if (g.is_valid() && !band.faces.count(g.idx()) && added.insert(g.idx()).second)
                beyond.push_back(g);
        }
    }
    return beyond;
}

// ---- stage 5: the band swapped for the triangles ----

NewFaces CurveInserter::replaceBand(const TrimCurve& curve, const Band& band, BandDomain& d) {
    EdgeFlagsByVertices flagsOf = rememberEdgeFlags(band, d);
    {
        const std::size_t added = curve.positions.size() + d.domain.points.size() - d.firstSteiner;
        m_shell.reserveRoom(added, 2 * d.triangles.size() + added, d.triangles.size());
    }
    // Every existing vertex the edit deletes, connects to or moves (smoothing moves only
    // vertices of the new faces) is a band vertex.
    if (m_checkpoint)
        for (int vi : band.vertices) m_checkpoint->keepStar(m_mesh.vertex_handle(vi));
    // The new faces' region until the regions are found again: the band's, if it had one.
    int bandRegion = m_shell.faceRegion(m_mesh.face_handle(*band.faces.begin()));
    for (int fi : band.faces)
        if (m_shell.faceRegion(m_mesh.face_handle(fi)) != bandRegion) bandRegion = -1;
    for (int fi : band.faces) {
        const FH f = m_mesh.face_handle(fi);
        m_shell.faceIndex().remove(fi, m_shell.faceBox(f));
        m_mesh.delete_face(f, false);
    }
    for (int vi : band.dropped) m_mesh.delete_vertex(m_mesh.vertex_handle(vi), false);
    addNodeAndSteinerVertices(curve, d);
    flagNewEdges(d, flagsOf);
    NewFaces created;
    for (const auto& t : d.triangles) {
        const FH f =
            m_mesh.add_face(d.vertexOfPoint[std::size_t(t[0])], d.vertexOfPoint[std::size_t(t[1])],
                            d.vertexOfPoint[std::size_t(t[2])]);
        if (!f.is_valid())
            fail("the re-triangulated band does not fit the mesh",
                 m_shell.position(d.vertexOfPoint[std::size_t(t[0])]), moreSegments());
        m_shell.setFaceRegion(f, bandRegion);
        created.faces.push_back(f);
    }
    created.indices.reserve(created.faces.size());
    for (FH f : created.faces) created.indices.insert(f.idx());
    for (FH f : created.faces)
        for (auto h : m_mesh.fh_range(f)) {
            const auto key =
                edgeKey(m_mesh.from_vertex_handle(h).idx(), m_mesh.to_vertex_handle(h).idx());
            auto it = flagsOf.find(key);
            m_shell.setEdgeFlags(m_mesh.edge_handle(h),
                                 it == flagsOf.end() ? std::uint8_t(0) : it->second);
        }
    return created;
}

// The flags of the band's edges by vertex pair (a mesh boundary edge flagged as one), to be
// given back to the edges that the new faces share with the rim.
EdgeFlagsByVertices CurveInserter::rememberEdgeFlags(const Band& band, const BandDomain& d) const {
    EdgeFlagsByVertices flagsOf;
    flagsOf.reserve(3 * band.faces.size() + 2 * d.triangles.size());
    for (int fi : band.faces)
        for (auto h : m_mesh.fh_range(m_mesh.face_handle(fi))) {
            const EH e = m_mesh.edge_handle(h);
            const auto key =
                edgeKey(m_mesh.from_vertex_handle(h).idx(), m_mesh.to_vertex_handle(h).idx());
            std::uint8_t flags = m_shell.edgeFlags(e);
            if (m_mesh.is_boundary(e)) flags |= EdgeOnBoundary;
            flagsOf[key] = flags;
        }
    return flagsOf;
}

// Vertices for the nodes not on a kept vertex (at the curve's points) and for the Steiner
// points (on the surface at their interpolated (u,v)).
void CurveInserter::addNodeAndSteinerVertices(const TrimCurve& curve, BandDomain& d) {
    for (std::size_t i = 0; i < curve.positions.size(); ++i) {
        if (d.nodeVertex[i].is_valid()) continue;
        const VH v = m_mesh.add_vertex(toOm(curve.positions[i]));
        m_shell.setUv(v, m_shell.wrapUv(curve.uv[i]));
        d.nodeVertex[i] = v;
        d.vertexOfPoint[std::size_t(d.nodePoint[i])] = v;
    }
    for (std::size_t p = d.firstSteiner; p < d.domain.points.size(); ++p) {
        const Vec2 uv = m_shell.wrapUv(d.pointUv[p]);
        const VH v = m_mesh.add_vertex(toOm(m_surface.point(uv.x(), uv.y())));
        m_shell.setUv(v, uv);
        d.vertexOfPoint.push_back(v);
    }
}

// The halves of a split rim edge keep its flags; the constraints are trimming edges.
void CurveInserter::flagNewEdges(const BandDomain& d, EdgeFlagsByVertices& flagsOf) const {
    const auto vertexIdx = [&](int point) { return d.vertexOfPoint[std::size_t(point)].idx(); };
    for (const auto& [e, chain] : d.splitChains) {
        const auto& rim = d.rimEdges[std::size_t(e)];
        const std::uint8_t flags = flagsOf[edgeKey(vertexIdx(rim[0]), vertexIdx(rim[1]))];
        for (std::size_t k = 0; k + 1 < chain.size(); ++k)
            flagsOf[edgeKey(vertexIdx(chain[k]), vertexIdx(chain[k + 1]))] = flags;
    }
    for (const auto& c : d.domain.constraints)
        flagsOf[edgeKey(vertexIdx(c[0]), vertexIdx(c[1]))] |= EdgeOnTrimming;
}

// ---- stage 6: swaps (curvature criterion: the smaller chord-to-surface sector wins;
// Delaunay as tie-break) ----

double CurveInserter::sectorArea(VH a, VH b) const {
    const Vec2 ua = m_shell.uv(a), ub = m_shell.uvNear(b, ua);
    const Vec2 mid = 0.5 * (ua + ub);
    const Vec3 chordMid = 0.5 * (m_shell.position(a) + m_shell.position(b));
    const double sag = (m_surface.point(mid.x(), mid.y()) - chordMid).norm();
    return 2.0 / 3.0 * sag * (m_shell.position(a) - m_shell.position(b)).norm();
}

bool CurveInserter::faceNormalOk(VH a, VH b, VH c) const {
    const Vec3 pa = m_shell.position(a), pb = m_shell.position(b), pc = m_shell.position(c);
    const Vec3 n3 = (pb - pa).cross(pc - pa);
    const Vec2 ua = m_shell.uv(a), ub = m_shell.uvNear(b, ua), uc = m_shell.uvNear(c, ua);
    const Vec2 centre = (ua + ub + uc) / 3.0;
    if (!(n3.dot(m_surface.normal(centre.x(), centre.y())) > 0 && triangleAlpha(pa, pb, pc) > 1e-3))
        return false;
    // Against the corners' normals too: next to an apex or on a coarse curved mesh the normal
    // at the (u,v) centroid and those at the corners disagree, and a face the centroid passes
    // was refused as folded.
    const std::array<Vec2, 3> corners{m_shell.uv(a), m_shell.uv(b), m_shell.uv(c)};
    const Vec3 n = cornerNormalSum(m_surface, corners);
    return !(n.allFinite() && n.norm() > 0.5) || n3.dot(n) > 0;
}

// Would flipping h's edge make the pair better? qualityOnly (after smoothing): only where the
// worse of the two triangles improves.
bool CurveInserter::flipImproves(HH h, double scale, bool qualityOnly) const {
    const VH a = m_mesh.from_vertex_handle(h), b = m_mesh.to_vertex_handle(h);
    const VH c = m_mesh.to_vertex_handle(m_mesh.next_halfedge_handle(h));
    const VH d =
        m_mesh.to_vertex_handle(m_mesh.next_halfedge_handle(m_mesh.opposite_halfedge_handle(h)));
    const Vec3 pa = m_shell.position(a), pb = m_shell.position(b), pc = m_shell.position(c),
               pd = m_shell.position(d);
    const double oldMin = std::min(triangleAlpha(pa, pb, pc), triangleAlpha(pb, pa, pd));
    const double newMin = std::min(triangleAlpha(pa, pd, pc), triangleAlpha(pb, pc, pd));
    bool flip;
    // The sectors (two surface evaluations) only where the curvature criterion decides.
    const double current = qualityOnly ? 0.0 : sectorArea(a, b),
                 swapped = qualityOnly ? 0.0 : sectorArea(c, d);
    if (qualityOnly) {
        flip = newMin > oldMin + 1e-3;
    } else if (std::abs(current - swapped) > 0.25 * std::max(current, swapped) &&
               std::max(current, swapped) > 1e-12 * scale * scale) {
        // The smaller sector wins, at up to half the quality, but never makes a triangle
        // poorer than kCurvatureFlipFloor that was not already (33 -> 31 bands below 0.2 on
        // 1000 random pairs, seed 1000; 0.25: 32).
        constexpr double kCurvatureFlipFloor = 0.35;
        flip = swapped < current && newMin > 0.5 * oldMin &&
               (newMin >= kCurvatureFlipFloor || newMin >= oldMin);
    } else {
        // Delaunay on the plane of the mean normal: opposite angles sum above pi.
        auto angle = [](const Vec3& apex, const Vec3& p, const Vec3& q) {
            return std::atan2((p - apex).cross(q - apex).norm(), (p - apex).dot(q - apex));
        };
        flip = angle(pc, pa, pb) + angle(pd, pa, pb) > std::numbers::pi + 1e-9 && newMin > oldMin;
    }
    // Checked last: it evaluates the surface's normal, and most edges stay.
    return flip && faceNormalOk(a, d, c) && faceNormalOk(b, c, d);
}

void CurveInserter::swapEdges(const NewFaces& created, double scale, bool qualityOnly) {
    // An edge's verdict depends only on its two faces (positions do not move here), so an
    // edge refused once is not examined again until one of its faces changes (a flip bumps
    // both faces' versions): later passes cost only what the flips touched.
    std::unordered_map<int, std::uint32_t> faceVersion;
    faceVersion.reserve(created.faces.size());
    // By edge: its two faces (lower index first) and their versions when it was refused.
    std::unordered_map<int, std::array<std::uint32_t, 4>> refusedAt;
    refusedAt.reserve(2 * created.faces.size());
    for (int pass = 0; pass < 8; ++pass) {
        int flips = 0;
        for (FH f : created.faces) {
            if (m_mesh.status(f).deleted()) continue;
            for (auto h : m_mesh.fh_range(f)) {
                const EH e = m_mesh.edge_handle(h);
                if (m_shell.edgeFlags(e) || m_mesh.is_boundary(e)) continue;
                const FH g = m_mesh.opposite_face_handle(h);
                if (!g.is_valid() || !created.indices.count(g.idx())) continue;
                const int lo = std::min(f.idx(), g.idx()), hi = std::max(f.idx(), g.idx());
                const std::array<std::uint32_t, 4> versions{std::uint32_t(lo), faceVersion[lo],
                                                            std::uint32_t(hi), faceVersion[hi]};
                if (auto it = refusedAt.find(e.idx());
                    it != refusedAt.end() && it->second == versions)
                    continue;
                if (!m_mesh.is_flip_ok(e)) continue;
                if (flipImproves(h, scale, qualityOnly)) {
                    m_mesh.flip(e);
                    ++faceVersion[f.idx()];
                    ++faceVersion[g.idx()];
                    ++flips;
                    break;  // this face's halfedges changed
                }
                refusedAt[e.idx()] = versions;
            }
        }
        if (!flips) break;
    }
}

// ---- stage 7: smoothing of the band's free vertices (not on curves or boundaries) ----

class BandSmoother {
public:
    BandSmoother(ShellMesh& shell, const Surface& surface, const NewFaces& created,
                 double tolerance)
        : m_shell(shell), m_mesh(shell.mesh()), m_surface(surface), m_tolerance(tolerance) {
        std::unordered_set<int> freeSet;
        freeSet.reserve(created.faces.size());
        for (FH f : created.faces)
            for (auto v : m_mesh.fv_range(f))
                if (!isFixedVertex(m_shell, v) && degenerateAxis(m_surface, m_shell.uv(v)) < 0 &&
                    freeSet.insert(v.idx()).second)
                    m_free.push_back(v);
        for (VH v : m_free)
            for (auto f : m_mesh.vf_range(v))
                if (!created.indices.count(f.idx()) && !m_movedOutside.count(f.idx()))
                    m_movedOutside[f.idx()] = m_shell.faceBox(f);
    }

    // Faces outside the band around the free vertices, by index, with their boxes from before
    // the smoothing (what the R-tree holds for them).
    const std::unordered_map<int, Box3>& movedOutside() const { return m_movedOutside; }

    // uvPasses Laplacian passes in (u,v), then spacePasses in space projected back onto the
    // surface; each move is kept only if acceptable().
    void smooth(int uvPasses, int spacePasses) {
        for (int pass = 0; pass < uvPasses; ++pass)
            for (VH v : m_free) {
                const Vec2 uv0 = m_shell.uv(v);
                Vec2 sum = Vec2::Zero();
                int count = 0;
                for (auto w : m_mesh.vv_range(v)) sum += m_shell.uvNear(w, uv0), ++count;
                if (!count) continue;
                const Vec2 uv = m_shell.wrapUv(sum / count);
                moveIfAcceptable(v, m_surface.point(uv.x(), uv.y()), uv);
            }
        for (int pass = 0; pass < spacePasses; ++pass)
            for (VH v : m_free) {
                Vec3 sum = Vec3::Zero();
                int count = 0;
                for (auto w : m_mesh.vv_range(v)) sum += m_shell.position(w), ++count;
                if (!count) continue;
                const SurfaceProjection proj =
                    projectOntoSurface(m_surface, sum / count, m_shell.uv(v), m_tolerance);
                if (proj.status != SolveStatus::Converged) continue;
                moveIfAcceptable(v, proj.point, m_shell.wrapUv(proj.uv));
            }
    }

    // Quality-driven passes for the free vertices whose star's worst alpha is below
    // kPoorStar: each moves towards the mean of the apexes that would make each face of its
    // star equilateral on its opposite edge (in the face's plane), projected onto the surface,
    // and keeps the move only if the worst alpha around it rises. Laplacian smoothing evens
    // the spacing but can leave a thin face whose free corner sits between two far
    // neighbours; this aims at the faces' shape. O(passes x poor stars).
    // Returns how many moves were kept.
    int smoothForQuality(int passes) {
        constexpr double kPoorStar = 0.5;
        const auto starWorst = [&](VH v) {
            double worst = 1.0;
            for (auto f : m_mesh.vf_range(v)) worst = std::min(worst, m_shell.faceAlpha(f));
            return worst;
        };
        // The poor stars once: a move never lowers its own star's worst face, and most bands
        // have none.
        std::vector<VH> poor;
        for (VH v : m_free)
            if (starWorst(v) < kPoorStar) poor.push_back(v);
        int moves = 0;
        for (int pass = 0; pass < passes && !poor.empty(); ++pass)
            for (VH v : poor) {
                const double worst = starWorst(v);
                const Vec3 p = m_shell.position(v);
                Vec3 sum = Vec3::Zero();
                int count = 0;
                for (auto h : m_mesh.voh_range(v)) {
                    if (!m_mesh.face_handle(h).is_valid()) continue;
                    const Vec3 a = m_shell.position(m_mesh.to_vertex_handle(h)),
                               b = m_shell.position(m_mesh.to_vertex_handle(m_mesh.next_halfedge_handle(h)));
                    const Vec3 n = (a - p).cross(b - p), side = n.cross(b - a);
                    if (!(side.norm() > 0)) continue;
                    sum += 0.5 * (a + b) + 0.5 * std::sqrt(3.0) * (b - a).norm() * side.normalized();
                    ++count;
                }
                if (!count) continue;
                const SurfaceProjection proj =
                    projectOntoSurface(m_surface, sum / count, m_shell.uv(v), m_tolerance);
                if (proj.status != SolveStatus::Converged) continue;
                moves += moveIfAcceptable(v, proj.point, m_shell.wrapUv(proj.uv), worst);
            }
        return moves;
    }

private:
    // Moves v to (p, uv) if the worst alpha around it does not drop (rises above `atLeast`,
    // when given) and no face folds, and says so; else leaves it where it was.
    bool moveIfAcceptable(VH v, const Vec3& p, const Vec2& uv, double atLeast = -1.0) {
        const Vec3 oldP = m_shell.position(v);
        const Vec2 oldUv = m_shell.uv(v);
        double before = 1.0;
        for (auto f : m_mesh.vf_range(v)) before = std::min(before, m_shell.faceAlpha(f));
        m_mesh.set_point(v, toOm(p));
        m_shell.setUv(v, uv);
        double after = 1.0;
        for (auto f : m_mesh.vf_range(v)) after = std::min(after, m_shell.faceAlpha(f));
        // No fold: every face around the moved vertex faces the way the surface does there.
        // One normal (a surface evaluation) at the vertex, only for a move the quality accepts;
        // a ring bending by a right angle would be far too coarse for the band anyway.
        bool ok = after >= before - 1e-12 && after > 1e-3 && after > atLeast;
        // Then against the sum of the corners' normals, as refuseFoldedBand holds the faces
        // (the corners' normals cached: only v's changes with the move).
        Vec3 moved = Vec3::Zero();
        if (ok) {
            const Vec3 normal = m_surface.normal(uv.x(), uv.y());
            moved = unitNormalAt(uv);
            for (auto f : m_mesh.vf_range(v)) {
                std::array<VH, 3> corner;
                int k = 0;
                for (auto w : m_mesh.fv_range(f)) corner[std::size_t(k++)] = w;
                const Vec3 a = m_shell.position(corner[0]), b = m_shell.position(corner[1]),
                           c = m_shell.position(corner[2]);
                const Vec3 n3 = (b - a).cross(c - a);
                Vec3 sum = Vec3::Zero();
                for (VH w : corner) sum += w == v ? moved : cachedUnitNormal(w);
                if (!(n3.dot(normal) > 0) || (sum.norm() > 0.5 && !(n3.dot(sum) > 0))) {
                    ok = false;
                    break;
                }
            }
        }
        if (ok) {
            m_unitNormal[v.idx()] = moved;
            return true;
        }
        m_mesh.set_point(v, toOm(oldP));
        m_shell.setUv(v, oldUv);
        return false;
    }

    // The surface's unit normal at uv, zero where it is not defined (a pole, an apex), as
    // cornerNormalSum adds them.
    Vec3 unitNormalAt(const Vec2& uv) const { return unitNormalOrZero(m_surface, uv); }
    const Vec3& cachedUnitNormal(VH w) {
        auto it = m_unitNormal.find(w.idx());
        if (it == m_unitNormal.end()) it = m_unitNormal.emplace(w.idx(), unitNormalAt(m_shell.uv(w))).first;
        return it->second;
    }

    ShellMesh& m_shell;
    TriMesh& m_mesh;
    const Surface& m_surface;
    double m_tolerance;
    std::unordered_map<int, Vec3> m_unitNormal;  // by vertex, at its current (u,v)
    std::vector<VH> m_free;
    std::unordered_map<int, Box3> m_movedOutside;
};

// TrimResult::Worst::nodeToKept for face f: the nearest of its curve nodes to one of its
// vertices (or edges between two of them) that existed before the insertion.
double CurveInserter::nodeToKept(FH f, const InsertedVertices& inserted) const {
    std::array<VH, 3> v;
    int k = 0;
    for (auto w : m_mesh.fv_range(f)) v[std::size_t(k++)] = w;
    const auto isNode = [&](VH w) {
        return std::find(inserted.nodes.begin(), inserted.nodes.end(), w) != inserted.nodes.end();
    };
    // Kept and fixed: an existing vertex on the boundary or an earlier trimming curve, which
    // neither the band nor the smoothing may move or take out.
    const auto isKept = [&](VH w) {
        return w.idx() < inserted.firstNew && !isNode(w) && isFixedVertex(m_shell, w);
    };
    const auto fixedEdge = [&](VH a, VH b) {
        const HH h = m_mesh.find_halfedge(a, b);
        return h.is_valid() && ((m_shell.edgeFlags(m_mesh.edge_handle(h)) & (EdgeOnBoundary | EdgeOnTrimming)) ||
                                m_mesh.is_boundary(m_mesh.edge_handle(h)));
    };
    double longest = 0, nearest = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < 3; ++i) {
        const Vec3 p = m_shell.position(v[i]), q = m_shell.position(v[(i + 1) % 3]),
                   r = m_shell.position(v[(i + 2) % 3]);
        longest = std::max(longest, (q - p).norm());
        if (!isNode(v[i])) continue;
        if (isKept(v[(i + 1) % 3])) nearest = std::min(nearest, (q - p).norm());
        if (isKept(v[(i + 2) % 3])) nearest = std::min(nearest, (r - p).norm());
        if (fixedEdge(v[(i + 1) % 3], v[(i + 2) % 3]))
            nearest = std::min(nearest, segmentDistance(p, q, r));
    }
    // A face of the fan at such a node (fanFixedCorners) has a Steiner corner instead: the
    // nodes among the corners' neighbours count too, with their fixed neighbours.
    for (VH w : v)
        for (auto e : m_mesh.vv_range(w)) {
            if (!isNode(e)) continue;
            for (auto b : m_mesh.vv_range(e))
                if (isKept(b)) nearest = std::min(nearest, (m_shell.position(b) - m_shell.position(e)).norm());
        }
    return longest > 0 ? nearest / longest : nearest;
}

// The changed faces back into the R-tree, and their quality into the result.
void CurveInserter::reindexAndRecord(const TrimCurve& curve, const NewFaces& created,
                                     const std::unordered_map<int, Box3>& movedOutside,
                                     const InsertedVertices& inserted, TrimResult& result) {
    const std::size_t n = curve.positions.size(), segments = segmentCount(curve);
    double curveLength = 0;
    for (std::size_t i = 0; i < segments; ++i)
        curveLength += (curve.positions[(i + 1) % n] - curve.positions[i]).norm();
    const auto record = [&](FH f) {
        const double alpha = m_shell.faceAlpha(f);
        result.alphaAfter.push_back(alpha);
        if (alpha >= result.worst.alpha) return;
        auto fv = m_mesh.cfv_iter(f);
        const Vec3 a = m_shell.position(*fv), b = m_shell.position(*++fv),
                   c = m_shell.position(*++fv);
        result.worst = {alpha, (a + b + c) / 3.0,
                        std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()}),
                        curveLength / double(std::max<std::size_t>(segments, 1)),
                        nodeToKept(f, inserted)};
    };
    std::vector<std::pair<int, Box3>> indexed;
    indexed.reserve(movedOutside.size() + created.faces.size());
    for (auto& [fi, box] : movedOutside) {
        const FH f = m_mesh.face_handle(fi);
        m_shell.faceIndex().remove(fi, box);
        indexed.emplace_back(fi, m_shell.faceBox(f));
        record(f);
    }
    for (FH f : created.faces) {
        indexed.emplace_back(f.idx(), m_shell.faceBox(f));
        record(f);
    }
    m_shell.faceIndex().insert(indexed);
    result.facesChanged += int(created.faces.size() + movedOutside.size());
    result.createdFaces.insert(result.createdFaces.end(), created.faces.begin(),
                               created.faces.end());
}

std::vector<VH> CurveInserter::insert(const TrimCurve& curve, TrimResult& result) {
    const auto start = SteadyClock::now();
    const std::size_t n = curve.positions.size();
    if (n < 2 || curve.uv.size() != n) throw TrimError("a trimming curve needs at least 2 nodes");
    const CurveFaces on = locateCurve(curve);
    Band band = takeBand(curve, on);
    std::unordered_map<int, Vec2> uvOf;
    Chart chart;
    BandDomain domain;
    // A triangle valid in the chart may be folded in space: a node closer to a rim edge than
    // the surface's sag over that edge lies beyond the edge's chord. The face across the edge
    // then joins the band (the edge goes) and the band is charted again; kMaxFoldRounds rounds
    // bound it, each growing the band by at least a face. So does the face beyond a rim edge
    // that a curve segment crosses in the chart (triangulate()).
    constexpr int kMaxFoldRounds = 16;
    for (int round = 0;; ++round) {
        uvOf = unwrapBand(curve, on.nodeFace[0], band);
        chart = chooseChart(curve, band, uvOf);
        domain = buildDomain(curve, band, uvOf, chart);
        const std::vector<FH> beyond = domain.crossedRimFace.is_valid()
                                           ? std::vector<FH>{domain.crossedRimFace}
                                           : facesBeyondFoldedRim(domain, band);
        if (beyond.empty()) break;
        if (round == kMaxFoldRounds)
            fail(std::string(domain.crossedRimFace.is_valid()
                                 ? "the trimming curve still crosses the rim of its band in the chart"
                                 : "the band around the trimming curve still folds in space") +
                     " after growing it " + std::to_string(kMaxFoldRounds) + " times",
                 curve.positions[0], moreSegments());
        for (FH f : beyond) {
            band.faces.insert(f.idx());
            for (auto v : m_mesh.fv_range(f)) band.vertices.insert(v.idx());
        }
    }
    for (int fi : band.faces) result.alphaInput.push_back(m_shell.faceAlpha(m_mesh.face_handle(fi)));
    if (domain.boundarySplits > 0 && result.boundarySplits == 0)
        result.firstBoundarySplit = domain.firstBoundarySplit;
    result.boundarySplits += domain.boundarySplits;
    const int firstNewVertex = int(m_mesh.n_vertices());
    const NewFaces created = replaceBand(curve, band, domain);
    swapEdges(created, domain.scale, false);
    for (FH f : created.faces) result.alphaBefore.push_back(m_shell.faceAlpha(f));
    result.remeshSeconds += secondsSince(start);

    const auto smoothStart = SteadyClock::now();
    BandSmoother smoother(m_shell, m_surface, created, m_options.tolerance);
    // The faces beyond the band around its free vertices are recorded after the smoothing
    // (reindexAndRecord) whether it moved them or not: as they were too, so that the input
    // and the result are the same faces (a cone's apex fan of 0.085 next to the band, 0.105
    // once smoothed, was a band worse than its input of 0.169).
    for (const auto& [fi, box] : smoother.movedOutside())
        result.alphaInput.push_back(m_shell.faceAlpha(m_mesh.face_handle(fi)));
    if (m_options.smooth) {
        // The paper's 3 passes in (u,v) and 2 in space, then swaps for the worst triangles and
        // one more pass of each; then moves aimed at the poor faces' shape, and their swaps.
        smoother.smooth(3, 2);
        swapEdges(created, domain.scale, true);
        smoother.smooth(1, 1);
        if (smoother.smoothForQuality(3) > 0) swapEdges(created, domain.scale, true);
    }
    reindexAndRecord(curve, created, smoother.movedOutside(), {domain.nodeVertex, firstNewVertex}, result);
    result.smoothSeconds += secondsSince(smoothStart);
    return domain.nodeVertex;
}

// The curve cut at its middle node into two open pieces whose ends inside (the cut) lie on
// no edge (endEdge -1); a closed curve's second piece ends at its first node again, its (u,v)
// continued from the last node's.
std::array<TrimCurve, 2> splitCurve(const TrimCurve& curve, const ChartPeriods& periods) {
    const std::size_t n = curve.positions.size(), middle = segmentCount(curve) / 2;
    std::array<TrimCurve, 2> pieces;
    pieces[0].positions.assign(curve.positions.begin(), curve.positions.begin() + long(middle) + 1);
    pieces[0].uv.assign(curve.uv.begin(), curve.uv.begin() + long(middle) + 1);
    pieces[1].positions.assign(curve.positions.begin() + long(middle), curve.positions.end());
    pieces[1].uv.assign(curve.uv.begin() + long(middle), curve.uv.end());
    if (curve.closed) {
        pieces[1].positions.push_back(curve.positions[0]);
        pieces[1].uv.push_back(unwrapNear(curve.uv[0], curve.uv[n - 1], periods));
    }
    pieces[0].endEdge = {curve.endEdge[0], -1};
    pieces[1].endEdge = {-1, curve.closed ? -1 : curve.endEdge[1]};
    return pieces;
}

std::vector<VH> CurveInserter::insertInPieces(const TrimCurve& curve, TrimResult& result,
                                              int depth) {
    try {
        return insert(curve, result);
    } catch (const BandNeedsPieces&) {
        if (depth == 0 || segmentCount(curve) < 2) throw;
    }
    const std::array<TrimCurve, 2> pieces = splitCurve(curve, m_shell.periods());
    std::vector<VH> vertices = insertInPieces(pieces[0], result, depth - 1);
    const std::vector<VH> second = insertInPieces(pieces[1], result, depth - 1);
    // The joint is in both pieces; a closed curve's first node ends the second piece again.
    vertices.insert(vertices.end(), second.begin() + 1, second.end() - (curve.closed ? 1 : 0));
    return vertices;
}

}  // namespace

TrimResult trimAndRemesh(ShellMesh& mesh, const Surface& surface,
                         const std::vector<TrimCurve>& curves, const TrimOptions& options,
                         MeshCheckpoint* checkpoint) {
    TrimResult result;
    CurveInserter inserter(mesh, surface, options, checkpoint);
    // Each split halves the curve: 4 levels, 16 pieces, hold a curve that passes by itself
    // across both seams of a torus several times.
    constexpr int kMaxSplitDepth = 4;
    for (const auto& c : curves)
        result.curveVertices.push_back(inserter.insertInPieces(c, result, kMaxSplitDepth));
    if (options.findRegions) mesh.findRegions();
    return result;
}

// Tests the band's faces and their neighbours against the surface normal (see the header).
void refuseFoldedBand(const ShellMesh& mesh, const Surface& s, const TrimResult& r,
                      const std::string& name, const std::string& other) {
    const TriMesh& m = mesh.mesh();
    std::vector<TriMesh::FaceHandle> faces;
    for (const TriMesh::FaceHandle f : r.createdFaces) {
        if (m.status(f).deleted()) continue;
        for (const TriMesh::VertexHandle v : m.fv_range(f))
            for (const TriMesh::FaceHandle g : m.vf_range(v)) faces.push_back(g);
    }
    std::sort(faces.begin(), faces.end());
    faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
    for (const TriMesh::FaceHandle f : faces) {
        const auto uv = mesh.faceUv(f);
        std::array<Vec3, 3> p;
        int k = 0;
        for (const TriMesh::VertexHandle v : m.fv_range(f)) p[std::size_t(k++)] = mesh.position(v);
        const Vec3 n = cornerNormalSum(s, uv);
        if (!(n.allFinite() && n.norm() > 0.5)) continue;
        if ((p[1] - p[0]).cross(p[2] - p[0]).dot(n) > 0.0) continue;
        const Vec3 centroid = (p[0] + p[1] + p[2]) / 3.0;
        throw FoldedBandError("surface \"" + name + "\" (intersected with \"" + other +
                                  "\"): the re-meshed band folds over near " +
                                  formatPoint(centroid, 6) +
                                  " (a face turned against the surface normal): the mesh is too "
                                  "coarse for the curve there; use more segments on surface \"" +
                                  name + "\"",
                              centroid);
    }
}

}  // namespace shellforge
