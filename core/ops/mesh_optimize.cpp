// The optimizer of a zone towards a unit mesh (the mesh optimization of the sketch-based mesh
// extrusion paper; see README References): splits, collapses and swaps driven by the shape
// factor h(e) = 6 l_e / (sum of the edge lengths of e's two triangles) and the minimum-angle
// criterion, then tangential smoothing.
//
// Implementation notes:
// - Lengths are measured against the target: split above sqrt(2) (max-heap), collapse below
//   1/sqrt(2), or below 1 when h(e) < 1/2 (the short edge of a needle; min-heap), never into an
//   edge longer than sqrt(2); swap where the smaller alpha of the two triangles grows (min-heap
//   on alpha(e)/alpha(e')). Heaps hold edge handles and are re-keyed lazily when popped.
// - Features: flagged edges, mesh boundary edges, and creases (faceted edges whose faces meet
//   at more than 45 degrees, such as the top rim of an extruded wall). They are split (both
//   halves keep the flags), never swapped; a feature vertex never moves and is collapsed only
//   onto a neighbour along its feature when it has exactly two feature edges, of the same
//   flags, turning by less than 25 degrees (corners stay).
// - New points: on the exact surface when both ends have finite (u,v) ((u,v) midpoint in a
//   seam-continuous chart, wrapped when stored; a pole's arbitrary parameter taken from the
//   other end); else the local sphere through the edge and its dual edge where it is tangent to
//   the surface at the edge's ends and agrees with the cubic through the ends' normals, else
//   that cubic's midpoint, else the chord midpoint. Faceted feature edges are split straight.
// - Refused: a triangle that would turn against the surface normal (all corners on the
//   surface) or more than 30 degrees from its previous normal (a corner off the surface), a
//   nearly flat triangle, a collapse that breaks the link condition or leaves a triangle below
//   alpha 0.2 where there was none.
// - Smoothing: uniform tangential Laplacian; on the surface projected back with
//   projectOntoSurface, off it lifted onto the least-squares quadric through the one-ring.
//   Refused if a face turns, or if the worst alpha around the vertex drops - unless the sum of
//   the alphas there grows and the worst stays at least min(its old value, 0.7): refusing
//   every such move leaves structured meshes (a swept wall after its collapses) stuck at a
//   mean of 0.85 instead of 0.95. Then a half step is tried. Moves under 1% of the target are
//   not made; a vertex whose move was refused is not retried until its neighbourhood changes.
// - Rounds: split, collapse, swap, smoothingPasses smoothing passes, at most maxSweeps rounds
//   (until nothing changes), then a last swap pass. Each heap pass pops a bounded number of
//   entries. Where the rim's edges are far from the target (a rim edge of 2.5 targets) no
//   triangle on them can meet the unit range: the result is the best the rim allows.
// - The zone's faces are taken out of the R-tree at the start and the live ones put back at
//   the end (faces outside the zone never change).
#include "ops/mesh_optimize.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "geometry/chart.h"
#include "geometry/stopwatch.h"
#include "mesh/quality.h"
#include "ops/surface_newton.h"

namespace shellforge {

namespace {

using namespace mesh_handles;

constexpr double kSqrt2 = std::numbers::sqrt2;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

// Faces with a vertex off the exact surface have no reference normal: an operation may turn
// such a face by at most 30 degrees from its previous normal (a flip, or a fold of the facets).
constexpr double kFacetTurnCos = 0.8660254037844386;
// Faceted edges whose faces meet at more than 45 degrees are creases (the top rim of an
// extruded wall): treated as features, so that no swap, collapse or smoothing rounds them off.
constexpr double kCreaseCos = 0.7071067811865476;
// A feature vertex collapses along its feature only where the feature turns by less than
// 25 degrees: corners stay.
constexpr double kFeatureStraightCos = 0.90630778703665;
// The local sphere fits the surface only if its normals at the four points agree with the
// mesh's vertex normals to 15 degrees; a sphere through points of a long, thin quad on a
// cylinder (both ends of a generator) is a fit to the wrong surface and would bulge outwards.
constexpr double kSphereNormalCos = 0.96592582628906831;
// A collapse may not leave a triangle worse than this unless the neighbourhood already had one.
constexpr double kCollapseMinAlpha = 0.2;
// Smoothing may lower the worst alpha around a vertex only to improve the sum there, and never
// below this (nor below what it was). Refusing every move that lowers the worst alpha leaves
// meshes stuck in structured local optima: a swept wall whose collapsed rings score 0.85 goes
// to 0.99 with this allowance.
constexpr double kSmoothingFloorAlpha = 0.7;
// Smoothing moves shorter than this (times the target) are not made.
constexpr double kSmoothingMinMove = 0.01;
// No operation may make a triangle this flat.
constexpr double kDegenerateAlpha = 1e-3;

// A vertex of a hypothetical triangle: a mesh vertex or a new point.
struct Corner {
    Vec3 p;
    Vec2 uv;
    bool onSurface;
};

// The centre of the sphere through four points; nullopt where they are (nearly) coplanar.
std::optional<Vec3> sphereCentre(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    const Vec3 r1 = b - a, r2 = c - a, r3 = d - a;
    const double scale = std::max({r1.norm(), r2.norm(), r3.norm()});
    const double det = r1.dot(r2.cross(r3));
    if (!(std::abs(det) > 1e-8 * scale * scale * scale)) return std::nullopt;
    Eigen::Matrix3d A;
    A.row(0) = r1.transpose();
    A.row(1) = r2.transpose();
    A.row(2) = r3.transpose();
    const Vec3 rhs(0.5 * r1.squaredNorm(), 0.5 * r2.squaredNorm(), 0.5 * r3.squaredNorm());
    return Vec3(a + A.inverse() * rhs);
}

struct Placement {
    Vec3 point;
    Vec2 uv;  // NaN: off the exact surface
};

// Per-element data of the zone, indexed by handle index, in pages allocated on first write:
// memory and first-touch cost follow the zone, not the mesh (a 100k-face mesh would otherwise
// pay for megabytes of zeroed arrays, and page faults are dear on a virtual machine).
template <class T>
class SparseArray {
public:
    T get(int i) const {
        const std::size_t page = std::size_t(i) >> kShift;
        if (page >= m_pages.size() || !m_pages[page]) return T{};
        return (*m_pages[page])[std::size_t(i) & kMask];
    }
    T& operator[](int i) {
        const std::size_t page = std::size_t(i) >> kShift;
        if (page >= m_pages.size()) m_pages.resize(page + 1);
        if (!m_pages[page]) m_pages[page] = std::make_unique<std::array<T, kPage>>();
        return (*m_pages[page])[std::size_t(i) & kMask];
    }
    void reset(int i) {
        const std::size_t page = std::size_t(i) >> kShift;
        if (page < m_pages.size() && m_pages[page]) (*m_pages[page])[std::size_t(i) & kMask] = T{};
    }

private:
    static constexpr std::size_t kShift = 9, kPage = std::size_t(1) << kShift, kMask = kPage - 1;
    std::vector<std::unique_ptr<std::array<T, kPage>>> m_pages;
};

struct CachedNormal {
    Vec3 normal = Vec3::Zero();
    bool valid = false;
};

class Optimizer {
public:
    Optimizer(ShellMesh& shell, const Surface* surface, const OptimizeOptions& options)
        : m_shell(shell),
          m_mesh(shell.mesh()),
          m_surface(surface),
          m_options(options),
          m_target(options.targetLength),
          m_hi(kSqrt2 * options.targetLength),
          m_lo(options.targetLength / kSqrt2) {}

    void run(const std::vector<FH>& zone, OptimizeResult& result);

private:
    // ---- queries ----
    Vec3 pos(VH v) const { return toVec3(m_mesh.point(v)); }
    bool onSurface(VH v) const {
        if (!m_surface) return false;
        const Vec2 uv = m_shell.uv(v);
        return std::isfinite(uv.x()) && std::isfinite(uv.y());
    }
    Corner corner(VH v) const { return {pos(v), m_shell.uv(v), onSurface(v)}; }
    bool inZone(FH f) const {
        return f.is_valid() && m_inZone.get(f.idx()) && !m_mesh.status(f).deleted();
    }
    // A vertex with a face outside the zone never moves and is never removed.
    bool isFixed(VH v) const {
        for (auto f : m_mesh.vf_range(v))
            if (!inZone(f)) return true;
        return false;
    }
    // The parameter that does not move the surface point at v (degenerateAxis: 0 at a pole
    // where u is arbitrary, 1 where v is, -1 for none); -1 for a vertex off the surface.
    int degenerateAxisAt(VH v) const {
        return onSurface(v) ? degenerateAxis(*m_surface, m_shell.uv(v)) : -1;
    }
    bool isCrease(EH e) const;
    bool isFeature(EH e) const {
        return m_shell.edgeFlags(e) != 0 || m_mesh.is_boundary(e) || isCrease(e);
    }
    // Outgoing half-edges of v on features (at most `out.size()` stored), and their count.
    int featureHalfedges(VH v, std::array<HH, 3>& out) const;
    bool isMovable(VH v) const;
    // Both faces (one on a boundary) in the zone: the edge may change. Rim edges may not.
    bool isWorkable(EH e) const;
    double length(EH e) const { return m_mesh.calc_edge_length(e); }
    double shapeFactor(EH e) const;
    Vec3 faceNormal(FH f) const;  // unit; cached until touch() of one of its vertices
    Vec3 computeFaceNormal(FH f) const;
    // Geometry or topology changed around v: its faces' cached normals are stale.
    void touch(VH v);
    Vec3 vertexNormal(VH v) const;  // unit
    // v's normal for curvature estimates: its vertex normal, or `fallback` where v is on a
    // crease or boundary (its vertex normal mixes two sheets there).
    Vec3 sheetNormal(VH v, const Vec3& fallback) const;
    // Would this triangle be acceptable? previousNormal: the unit normal of the face it
    // replaces (used when a corner is off the exact surface).
    // surfaceNormal: the surface normal to test against when all corners are on the surface
    // (else it is evaluated at the triangle's (u,v) centre); one evaluation serves all the
    // triangles around a moved point, which lie within a target length of it.
    bool triangleOk(const Corner& a, const Corner& b, const Corner& c, const Vec3& previousNormal,
                    double minAlpha, const Vec3* surfaceNormal = nullptr) const;

    // ---- placement of new points ----
    std::optional<Placement> midpoint(HH h) const;

    // ---- operations ----
    bool splitCriterion(EH e, double& key) const;
    bool collapseCriterion(EH e, double& key) const;
    bool swapCriterion(EH e, double& key) const;
    bool trySplit(EH e);
    bool tryCollapse(EH e);
    bool tryCollapseHalfedge(HH h);
    bool mayRemove(HH h, bool& onFeature) const;
    bool collapseAcceptable(HH h, const Corner& pc, bool moves);
    void collapseOnto(HH h, const Placement& place);
    bool trySwap(EH e);
    bool smoothVertex(VH v, double& moved);
    // The one-ring's least-squares quadric z(x, y) in the frame (t1, t2, n) at a vertex.
    struct RingQuadric {
        Vec3 t1, t2;
        Eigen::Matrix<double, 5, 1> c;  // of x^2, xy, y^2, x, y
    };
    std::optional<RingQuadric> ringQuadric(VH v, const Vec3& p, const Vec3& n, int count) const;
    bool smoothingMoveOk(VH v, const Corner& q, const Vec3* surfaceNormal, double oldMin,
                         double oldSum) const;

    int splitPass();
    int collapsePass();
    int swapPass();
    // One heap-driven pass over the zone's edges: those that meet `Criterion` (which also
    // gives their key) are popped in `Compare` order, re-keyed when stale, and `apply(e,
    // consider)` is tried on each; it hands the edges its operation changed to `consider`.
    using HeapEntry = std::pair<double, int>;  // (key, edge index)
    template <class Compare, bool (Optimizer::*Criterion)(EH, double&) const, class Apply>
    int heapPass(Apply apply);
    // Hands the edges of v's faces (where an operation at v made new candidates) to `consider`.
    template <class Consider>
    void considerAround(VH v, const Consider& consider) const {
        for (auto f : m_mesh.vf_range(v))
            for (auto e : m_mesh.fe_range(f)) consider(e);
    }
    int smoothPass(double& maxMove);

    void compactZone();
    std::vector<EH> zoneEdges();
    std::vector<VH> zoneVertices();
    // The distinct elements (ofFace(f): a face's edges or vertices) of the zone's live faces,
    // in face order, each once (marked in `stamps`).
    template <class Handle, class Range>
    std::vector<Handle> zoneElements(SparseArray<std::uint32_t>& stamps, Range ofFace,
                                     std::size_t perFace);
    void markNewFace(FH f);

    ShellMesh& m_shell;
    TriMesh& m_mesh;
    const Surface* m_surface;
    OptimizeOptions m_options;
    double m_target, m_hi, m_lo;
    SparseArray<std::uint8_t> m_inZone;  // by face index
    std::vector<FH> m_zoneFaces;         // zone faces (deleted ones removed by compactZone)
    SparseArray<std::uint32_t> m_edgeStamp, m_vertexStamp;
    std::uint32_t m_stamp = 0;
    int m_splits = 0, m_collapses = 0, m_swaps = 0;
    VH m_lastSplitVertex;
    mutable SparseArray<CachedNormal> m_normals;  // face normal cache (see faceNormal)
    // 1: smoothing found nothing to do at this vertex and nothing around it changed since.
    SparseArray<std::uint8_t> m_settled;
    SparseArray<std::uint32_t> m_movable;  // (phase << 1) | movable
    std::uint32_t m_smoothingPhase = 0;
    void unsettle(VH v) { m_settled.reset(v.idx()); }
    void unsettleAround(VH v) {
        unsettle(v);
        for (auto w : m_mesh.vv_range(v)) unsettle(w);
    }
};

bool Optimizer::isCrease(EH e) const {
    const HH h0 = m_mesh.halfedge_handle(e, 0), h1 = m_mesh.halfedge_handle(e, 1);
    const FH f0 = m_mesh.face_handle(h0), f1 = m_mesh.face_handle(h1);
    if (!f0.is_valid() || !f1.is_valid()) return false;
    // Between faces on the exact surface the geometry is the surface's: no crease to keep.
    const VH a = m_mesh.from_vertex_handle(h0), b = m_mesh.to_vertex_handle(h0);
    const VH c = m_mesh.to_vertex_handle(m_mesh.next_halfedge_handle(h0));
    const VH d = m_mesh.to_vertex_handle(m_mesh.next_halfedge_handle(h1));
    if (onSurface(a) && onSurface(b) && onSurface(c) && onSurface(d)) return false;
    return faceNormal(f0).dot(faceNormal(f1)) < kCreaseCos;
}

int Optimizer::featureHalfedges(VH v, std::array<HH, 3>& out) const {
    int count = 0;
    for (auto h : m_mesh.voh_range(v)) {
        if (!isFeature(m_mesh.edge_handle(h))) continue;
        if (count < int(out.size())) out[std::size_t(count)] = h;
        ++count;
    }
    return count;
}

bool Optimizer::isMovable(VH v) const {
    if (isFixed(v) || m_mesh.is_boundary(v) || degenerateAxisAt(v) >= 0) return false;
    for (auto e : m_mesh.ve_range(v))
        if (isFeature(e)) return false;
    return true;
}

bool Optimizer::isWorkable(EH e) const {
    if (m_mesh.status(e).deleted()) return false;
    bool any = false;
    for (int i = 0; i < 2; ++i) {
        const FH f = m_mesh.face_handle(m_mesh.halfedge_handle(e, i));
        if (!f.is_valid()) continue;
        if (!inZone(f)) return false;
        any = true;
    }
    return any;
}

double Optimizer::shapeFactor(EH e) const {
    // h(e) = 6 l_e / (sum of the edge lengths of e's two triangles); 3 l_e / perimeter on a
    // boundary. 1 in a unit mesh; small for the short edge of a needle.
    double sum = 0.0;
    int faces = 0;
    for (int i = 0; i < 2; ++i) {
        const HH h = m_mesh.halfedge_handle(e, i);
        if (m_mesh.is_boundary(h)) continue;
        ++faces;
        for (auto g : m_mesh.fh_range(m_mesh.face_handle(h))) sum += length(m_mesh.edge_handle(g));
    }
    if (!(sum > 0.0)) return 1.0;
    return 3.0 * faces * length(e) / sum;
}

Vec3 Optimizer::faceNormal(FH f) const {
    CachedNormal& cached = m_normals[f.idx()];
    if (!cached.valid) {
        cached.normal = computeFaceNormal(f);
        cached.valid = true;
    }
    return cached.normal;
}

void Optimizer::touch(VH v) {
    for (auto f : m_mesh.vf_range(v)) m_normals.reset(f.idx());
}

Vec3 Optimizer::computeFaceNormal(FH f) const {
    auto fv = m_mesh.cfv_iter(f);
    const Vec3 a = pos(*fv), b = pos(*++fv), c = pos(*++fv);
    const Vec3 n = (b - a).cross(c - a);
    const double norm = n.norm();
    return norm > 0.0 ? Vec3(n / norm) : Vec3::Zero();
}

Vec3 Optimizer::vertexNormal(VH v) const {
    // The mean of the (cached) unit normals of v's faces.
    Vec3 sum = Vec3::Zero();
    for (auto f : m_mesh.vf_range(v)) sum += faceNormal(f);
    const double norm = sum.norm();
    return norm > 0.0 ? Vec3(sum / norm) : Vec3::Zero();
}

Vec3 Optimizer::sheetNormal(VH v, const Vec3& fallback) const {
    if (m_mesh.is_boundary(v)) return fallback;
    for (auto e : m_mesh.ve_range(v))
        if (isCrease(e)) return fallback;
    const Vec3 n = vertexNormal(v);
    return n.dot(fallback) > kFacetTurnCos ? n : fallback;
}

bool Optimizer::triangleOk(const Corner& a, const Corner& b, const Corner& c,
                           const Vec3& previousNormal, double minAlpha,
                           const Vec3* surfaceNormal) const {
    const double alpha = triangleAlpha(a.p, b.p, c.p);
    if (!(alpha >= std::max(minAlpha, kDegenerateAlpha))) return false;
    const Vec3 n = (b.p - a.p).cross(c.p - a.p).normalized();
    if (m_surface && a.onSurface && b.onSurface && c.onSurface) {
        if (surfaceNormal) return n.dot(*surfaceNormal) > 0.0;
        const Vec2 centre = (a.uv + unwrapNear(b.uv, a.uv, m_shell.periods()) +
                             unwrapNear(c.uv, a.uv, m_shell.periods())) /
                            3.0;
        const Vec2 w = m_shell.wrapUv(centre);
        return n.dot(m_surface->normal(w.x(), w.y())) > 0.0;
    }
    return n.dot(previousNormal) >= kFacetTurnCos;
}

std::optional<Placement> Optimizer::midpoint(HH h) const {
    const VH a = m_mesh.from_vertex_handle(h), b = m_mesh.to_vertex_handle(h);
    const Vec3 pa = pos(a), pb = pos(b), mid = 0.5 * (pa + pb);
    const double l = (pb - pa).norm();
    if (onSurface(a) && onSurface(b)) {
        // The (u,v) midpoint in a chart continuous across the seam; at a pole the arbitrary
        // parameter is taken from the other end.
        Vec2 ua = m_shell.uv(a), ub = m_shell.uvNear(b, ua);
        const int da = degenerateAxisAt(a), db = degenerateAxisAt(b);
        if (da >= 0) ua[da] = ub[da];
        if (db >= 0) ub[db] = ua[db];
        const Vec2 uvMid = 0.5 * (ua + ub);
        const Vec3 p = m_surface->point(uvMid.x(), uvMid.y());
        if ((p - mid).norm() <= 0.5 * l) return Placement{p, m_shell.wrapUv(uvMid)};
        // A chart that stretches badly between the ends: the surface point nearest the chord's.
        const SurfaceProjection proj =
            projectOntoSurface(*m_surface, mid, uvMid, m_options.tolerance);
        if (proj.status == SolveStatus::Converged && (proj.point - mid).norm() <= 0.5 * l)
            return Placement{proj.point, m_shell.wrapUv(proj.uv)};
        return std::nullopt;
    }
    const Placement straight{mid, Vec2(kNaN, kNaN)};
    const EH e = m_mesh.edge_handle(h);
    if (isFeature(e)) return straight;  // features are kept straight between their vertices

    // The local surface from the ends' normals: the midpoint of the cubic through a and b whose
    // tangents lie in the tangent planes at a and b (exact to second order on a smooth surface).
    const HH o = m_mesh.opposite_halfedge_handle(h);
    Vec3 n = faceNormal(m_mesh.face_handle(h)) + faceNormal(m_mesh.face_handle(o));
    if (!(n.norm() > 1e-12)) return straight;
    n.normalize();
    const Vec3 na = sheetNormal(a, n), nb = sheetNormal(b, n), ab = pb - pa;
    const Vec3 hermite = mid + (ab.dot(nb) * nb - ab.dot(na) * na) / 8.0;
    const bool hermiteOk = (hermite - mid).norm() <= 0.25 * l;

    // The paper's local sphere through the edge's and its dual edge's four vertices: the point
    // where the mean normal through the midpoint meets it. Four points fix a sphere, but not
    // always one that fits the surface: through a long thin quad on a cylinder it bulges out
    // along the generators, and through points already slightly off the surface it amplifies
    // their error at every split. So the sphere point is taken where the sphere is tangent to
    // the surface at the edge's ends and agrees with the curve through their normals.
    const VH c = m_mesh.to_vertex_handle(m_mesh.next_halfedge_handle(h));
    const VH d = m_mesh.to_vertex_handle(m_mesh.next_halfedge_handle(o));
    std::optional<Vec3> spherePoint;
    if (const std::optional<Vec3> sphere = sphereCentre(pa, pb, pos(c), pos(d))) {
        const Vec3& centre = *sphere;
        const double radius = (pa - centre).norm();
        const bool tangent = std::isfinite(radius) &&
                             std::abs(na.dot((pa - centre) / radius)) >= kSphereNormalCos &&
                             std::abs(nb.dot((pb - centre) / radius)) >= kSphereNormalCos;
        const Vec3 w = mid - centre;
        const double B = n.dot(w), disc = B * B - (w.squaredNorm() - radius * radius);
        if (tangent && disc >= 0.0) {
            const double t1 = -B + std::sqrt(disc), t2 = -B - std::sqrt(disc);
            const double t = std::abs(t1) < std::abs(t2) ? t1 : t2;
            if (std::abs(t) <= 0.25 * l) spherePoint = mid + t * n;
        }
    }
    if (spherePoint && hermiteOk &&
        (*spherePoint - hermite).norm() <= 0.25 * (hermite - mid).norm() + 1e-3 * m_target)
        return Placement{*spherePoint, Vec2(kNaN, kNaN)};
    if (hermiteOk) return Placement{hermite, Vec2(kNaN, kNaN)};
    return straight;
}

// ---- criteria (heap keys) ----

bool Optimizer::splitCriterion(EH e, double& key) const {
    if (!isWorkable(e)) return false;
    key = length(e) / m_target;
    return key > kSqrt2;
}

bool Optimizer::collapseCriterion(EH e, double& key) const {
    if (!isWorkable(e)) return false;
    key = length(e) / m_target;
    if (key < 1.0 / kSqrt2) return true;
    // The short edge of a needle (much shorter than the other edges of its triangles), as long
    // as the result stays below the unit length: the paper's relaxed lower bound on h(e).
    return key < 1.0 && shapeFactor(e) < 0.5;
}

bool Optimizer::swapCriterion(EH e, double& key) const {
    if (m_mesh.is_boundary(e) || !isWorkable(e) || m_shell.edgeFlags(e) != 0) return false;
    const HH h = m_mesh.halfedge_handle(e, 0), o = m_mesh.halfedge_handle(e, 1);
    const VH a = m_mesh.from_vertex_handle(h), b = m_mesh.to_vertex_handle(h);
    const VH c = m_mesh.to_vertex_handle(m_mesh.next_halfedge_handle(h));
    const VH d = m_mesh.to_vertex_handle(m_mesh.next_halfedge_handle(o));
    const Vec3 pa = pos(a), pb = pos(b), pc = pos(c), pd = pos(d);
    const double before = std::min(triangleAlpha(pa, pb, pc), triangleAlpha(pb, pa, pd));
    const double after = std::min(triangleAlpha(pa, pd, pc), triangleAlpha(pb, pc, pd));
    if (!(after > 0.0)) return false;
    key = before / after;
    return key < 1.0 - 1e-6;
}

// ---- split ----

void Optimizer::markNewFace(FH f) {
    if (!m_inZone.get(f.idx())) {
        m_inZone[f.idx()] = 1;
        m_zoneFaces.push_back(f);
    }
}

bool Optimizer::trySplit(EH e) {
    if (!isWorkable(e)) return false;
    HH h = m_mesh.halfedge_handle(e, 0);
    if (m_mesh.is_boundary(h)) h = m_mesh.opposite_halfedge_handle(h);
    const HH o = m_mesh.opposite_halfedge_handle(h);
    const VH a = m_mesh.from_vertex_handle(h), b = m_mesh.to_vertex_handle(h);
    const std::optional<Placement> place = midpoint(h);
    if (!place) return false;
    const Corner m{place->point, place->uv, std::isfinite(place->uv.x())};

    const FH f0 = m_mesh.face_handle(h), f1 = m_mesh.face_handle(o);
    const VH c = m_mesh.to_vertex_handle(m_mesh.next_halfedge_handle(h));
    {
        const Vec3 n0 = faceNormal(f0);
        if (!triangleOk(corner(a), m, corner(c), n0, 0.0) ||
            !triangleOk(m, corner(b), corner(c), n0, 0.0))
            return false;
    }
    VH d;
    if (f1.is_valid()) {
        d = m_mesh.to_vertex_handle(m_mesh.next_halfedge_handle(o));
        const Vec3 n1 = faceNormal(f1);
        if (!triangleOk(corner(b), m, corner(d), n1, 0.0) ||
            !triangleOk(m, corner(a), corner(d), n1, 0.0))
            return false;
    }
    const std::uint8_t flags = m_shell.edgeFlags(e);
    const int region0 = m_shell.faceRegion(f0);
    const int region1 = f1.is_valid() ? m_shell.faceRegion(f1) : region0;

    const VH vm = m_mesh.add_vertex(toOm(place->point));
    m_shell.setUv(vm, place->uv);
    m_mesh.split_edge(e, vm);
    m_lastSplitVertex = vm;
    touch(vm);
    // Both halves keep the edge's flags; the edges to the opposite vertices have none.
    for (auto g : m_mesh.voh_range(vm)) {
        const VH w = m_mesh.to_vertex_handle(g);
        m_shell.setEdgeFlags(m_mesh.edge_handle(g), (w == a || w == b) ? flags : std::uint8_t(0));
    }
    for (auto f : m_mesh.vf_range(vm)) {
        bool hasC = false;
        for (auto v : m_mesh.fv_range(f)) hasC = hasC || v == c;
        m_shell.setFaceRegion(f, hasC ? region0 : region1);
        m_shell.setStructuredCell(f, 0);  // the split kept two handles: no longer grid cells
        markNewFace(f);
    }
    unsettleAround(vm);
    ++m_splits;
    return true;
}

// ---- collapse ----

bool Optimizer::tryCollapse(EH e) {
    // Remove the less constrained end; an end off the exact surface goes before one on it so
    // that the kept point stays on the surface.
    HH h0 = m_mesh.halfedge_handle(e, 0), h1 = m_mesh.halfedge_handle(e, 1);
    const VH a = m_mesh.from_vertex_handle(h0), b = m_mesh.to_vertex_handle(h0);
    if (onSurface(a) && !onSurface(b)) std::swap(h0, h1);  // remove b first
    return tryCollapseHalfedge(h0) || tryCollapseHalfedge(h1);
}

// May v0, the from-vertex of h, go by collapsing h? Not if it is fixed or at a pole; a feature
// vertex only along its feature (one feature edge on each side, of the same flags, nearly
// straight) onto the neighbour on it; a vertex on the surface not onto one off it.
bool Optimizer::mayRemove(HH h, bool& onFeature) const {
    const EH e = m_mesh.edge_handle(h);
    const VH v0 = m_mesh.from_vertex_handle(h), v1 = m_mesh.to_vertex_handle(h);
    if (isFixed(v0) || degenerateAxisAt(v0) >= 0) return false;
    std::array<HH, 3> features;
    const int featureCount = featureHalfedges(v0, features);
    onFeature = featureCount > 0;
    if (onFeature) {
        if (featureCount != 2 || !isFeature(e)) return false;
        const HH other = features[0] == h ? features[1] : features[0];
        const EH eo = m_mesh.edge_handle(other);
        if (m_shell.edgeFlags(eo) != m_shell.edgeFlags(e) ||
            m_mesh.is_boundary(eo) != m_mesh.is_boundary(e))
            return false;
        const Vec3 pw = pos(m_mesh.to_vertex_handle(other));
        const Vec3 in = (pos(v0) - pw).normalized(), out = (pos(v1) - pos(v0)).normalized();
        if (!(in.dot(out) >= kFeatureStraightCos)) return false;
    }
    return !(onSurface(v0) && !onSurface(v1) && m_surface);  // would leave the surface
}

// Would collapsing h, with the kept vertex at pc (moved there if `moves`), keep every edge
// within a split's length, the link condition and every surviving triangle acceptable?
bool Optimizer::collapseAcceptable(HH h, const Corner& pc, bool moves) {
    const VH v0 = m_mesh.from_vertex_handle(h), v1 = m_mesh.to_vertex_handle(h);
    // No edge longer than a split would allow (else collapses and splits would undo each other).
    for (VH v : {v0, v1}) {
        if (v == v1 && !moves) break;
        const VH other = v == v0 ? v1 : v0;
        for (auto w : m_mesh.vv_range(v))
            if (w != other && (pos(w) - pc.p).squaredNorm() > m_hi * m_hi) return false;
    }
    // The link condition (topology) after the cheap length test, before the triangles.
    if (!m_mesh.is_collapse_ok(h)) return false;
    double oldMin = 1.0;
    for (VH v : {v0, v1})
        for (auto f : m_mesh.vf_range(v)) oldMin = std::min(oldMin, m_shell.faceAlpha(f));
    const double minAlpha = std::min(oldMin, kCollapseMinAlpha);
    // Every triangle that survives with a moved corner.
    Vec3 surfaceNormal = Vec3::Zero();
    if (pc.onSurface) {
        const Vec2 w = m_shell.wrapUv(pc.uv);
        surfaceNormal = m_surface->normal(w.x(), w.y());
    }
    for (VH v : {v0, v1}) {
        if (v == v1 && !moves) break;
        const VH other = v == v0 ? v1 : v0;
        for (auto f : m_mesh.vf_range(v)) {
            std::array<Corner, 3> t;
            int k = 0;
            bool skip = false;
            for (auto w : m_mesh.fv_range(f)) {
                if (w == other) skip = true;
                t[std::size_t(k++)] = w == v ? pc : corner(w);
            }
            if (skip) continue;
            if (!triangleOk(t[0], t[1], t[2], faceNormal(f), minAlpha,
                            pc.onSurface ? &surfaceNormal : nullptr))
                return false;
        }
    }
    return true;
}

// Collapses h and puts the kept vertex at `place`; the two triangles' other edges merge, and
// the merged edge keeps the flags of both.
void Optimizer::collapseOnto(HH h, const Placement& place) {
    const VH v1 = m_mesh.to_vertex_handle(h);
    std::array<std::pair<VH, std::uint8_t>, 2> loops;
    int loopCount = 0;
    for (HH g : {h, m_mesh.opposite_halfedge_handle(h)}) {
        if (m_mesh.is_boundary(g)) continue;
        const HH n = m_mesh.next_halfedge_handle(g), p = m_mesh.prev_halfedge_handle(g);
        loops[std::size_t(loopCount++)] = {m_mesh.to_vertex_handle(n),
                                           std::uint8_t(m_shell.edgeFlags(m_mesh.edge_handle(n)) |
                                                        m_shell.edgeFlags(m_mesh.edge_handle(p)))};
    }
    m_mesh.collapse(h);
    // The faces kept round v1 changed corners: no longer halves of grid cells.
    for (auto f : m_mesh.vf_range(v1)) m_shell.setStructuredCell(f, 0);
    m_mesh.set_point(v1, toOm(place.point));
    touch(v1);
    m_shell.setUv(v1, place.uv);
    for (int i = 0; i < loopCount; ++i) {
        const HH g = m_mesh.find_halfedge(v1, loops[std::size_t(i)].first);
        if (g.is_valid()) m_shell.setEdgeFlags(m_mesh.edge_handle(g), loops[std::size_t(i)].second);
    }
}

bool Optimizer::tryCollapseHalfedge(HH h) {
    if (!isWorkable(m_mesh.edge_handle(h))) return false;
    const VH v0 = m_mesh.from_vertex_handle(h), v1 = m_mesh.to_vertex_handle(h);
    bool v0Feature = false;
    if (!mayRemove(h, v0Feature)) return false;
    // Where the kept vertex goes: the edge's midpoint (on the surface or the local sphere) when
    // both ends are free and alike, else it stays.
    Placement place{pos(v1), m_shell.uv(v1)};
    bool moves = false;
    if (!v0Feature && isMovable(v1) && onSurface(v0) == onSurface(v1)) {
        if (const auto mid = midpoint(h)) place = *mid, moves = true;
    }
    if (!collapseAcceptable(h, Corner{place.point, place.uv, onSurface(v1)}, moves)) return false;
    collapseOnto(h, place);
    unsettleAround(v1);
    ++m_collapses;
    return true;
}

// ---- swap ----

bool Optimizer::trySwap(EH e) {
    double key = 1.0;
    if (!swapCriterion(e, key) || isFeature(e) || !m_mesh.is_flip_ok(e)) return false;
    const HH h = m_mesh.halfedge_handle(e, 0), o = m_mesh.halfedge_handle(e, 1);
    const FH f0 = m_mesh.face_handle(h), f1 = m_mesh.face_handle(o);
    if (m_shell.faceRegion(f0) != m_shell.faceRegion(f1)) return false;
    const VH a = m_mesh.from_vertex_handle(h), b = m_mesh.to_vertex_handle(h);
    const VH c = m_mesh.to_vertex_handle(m_mesh.next_halfedge_handle(h));
    const VH d = m_mesh.to_vertex_handle(m_mesh.next_halfedge_handle(o));
    const Corner ca = corner(a), cb = corner(b), cc = corner(c), cd = corner(d);
    const Vec3 n0 = faceNormal(f0), n1 = faceNormal(f1);
    for (const Vec3& n : {n0, n1})
        if (!triangleOk(ca, cd, cc, n, 0.0) || !triangleOk(cb, cc, cd, n, 0.0)) return false;
    if (!(ca.onSurface && cb.onSurface && cc.onSurface && cd.onSurface)) {
        // Faceted: the paper's test against the local sphere - the new edge's midpoint may not
        // lie much farther from it than the old one's (a swap must not cut into the shape).
        if (const std::optional<Vec3> sphere = sphereCentre(ca.p, cb.p, cc.p, cd.p)) {
            const Vec3& centre = *sphere;
            const double radius = (ca.p - centre).norm();
            const double gapOld = std::abs((0.5 * (ca.p + cb.p) - centre).norm() - radius);
            const double gapNew = std::abs((0.5 * (cc.p + cd.p) - centre).norm() - radius);
            if (std::isfinite(radius) && gapNew > kSqrt2 * gapOld + 1e-3 * (cc.p - cd.p).norm())
                return false;
        }
    }
    // Flipping a grid cell's diagonal leaves the cell's quad; any other flip makes faces that
    // span two cells.
    if (m_shell.structuredCell(f0) != m_shell.structuredCell(f1) || !m_shell.structuredCell(f0)) {
        m_shell.setStructuredCell(f0, 0);
        m_shell.setStructuredCell(f1, 0);
    }
    m_mesh.flip(e);
    touch(a);
    touch(b);
    for (VH v : {a, b, c, d}) unsettle(v);
    ++m_swaps;
    return true;
}

// ---- smoothing ----

// The least-squares quadric z = c0 x^2 + c1 xy + c2 y^2 (+ c3 x + c4 y, the normal's error,
// with six neighbours or more) through v's one-ring, in the frame (t1, t2, n) at p = pos(v);
// nullopt where the fit is ill-conditioned. `count`: v's valence.
std::optional<Optimizer::RingQuadric> Optimizer::ringQuadric(VH v, const Vec3& p, const Vec3& n,
                                                             int count) const {
    RingQuadric q{n.unitOrthogonal(), Vec3::Zero(), Eigen::Matrix<double, 5, 1>::Zero()};
    q.t2 = n.cross(q.t1);
    Eigen::Matrix<double, 5, 5> normal = Eigen::Matrix<double, 5, 5>::Zero();
    Eigen::Matrix<double, 5, 1> rhs = Eigen::Matrix<double, 5, 1>::Zero();
    const int unknowns = count >= 6 ? 5 : 3;  // x^2, xy, y^2 (+ x, y: the normal's error)
    double scale2 = 0.0;
    for (auto w : m_mesh.vv_range(v)) scale2 += (pos(w) - p).squaredNorm();
    scale2 /= count;
    for (auto w : m_mesh.vv_range(v)) {
        const Vec3 d = pos(w) - p;
        const double x = d.dot(q.t1), y = d.dot(q.t2), z = d.dot(n);
        Eigen::Matrix<double, 5, 1> row;
        // Scaled so that the system is well conditioned whatever the model's units.
        row << x * x / scale2, x * y / scale2, y * y / scale2, x / std::sqrt(scale2),
            y / std::sqrt(scale2);
        if (unknowns == 3) row.tail<2>().setZero();
        normal += row * row.transpose();
        rhs += row * z;
    }
    if (unknowns == 3) normal(3, 3) = normal(4, 4) = 1.0;
    const Eigen::LDLT<Eigen::Matrix<double, 5, 5>> ldlt(normal);
    const auto& pivots = ldlt.vectorD();
    if (!(ldlt.info() == Eigen::Success && pivots.minCoeff() > 1e-8 * pivots.maxCoeff()))
        return std::nullopt;
    q.c = ldlt.solve(rhs);
    if (!q.c.allFinite()) return std::nullopt;
    q.c.head<3>() /= scale2;
    q.c.tail<2>() /= std::sqrt(scale2);
    return q;
}

// Would v at q leave acceptable triangles around it? None may turn or fall below
// min(oldMin, kSmoothingFloorAlpha); the worst may drop only if the sum of the alphas grows.
bool Optimizer::smoothingMoveOk(VH v, const Corner& q, const Vec3* surfaceNormal, double oldMin,
                                double oldSum) const {
    const double required = std::min(oldMin, kSmoothingFloorAlpha);
    double newMin = 1.0, newSum = 0.0;
    for (auto f : m_mesh.vf_range(v)) {
        std::array<Corner, 3> t;
        int k = 0;
        for (auto w : m_mesh.fv_range(f)) t[std::size_t(k++)] = w == v ? q : corner(w);
        if (!triangleOk(t[0], t[1], t[2], faceNormal(f), required, surfaceNormal)) return false;
        const double a = triangleAlpha(t[0].p, t[1].p, t[2].p);
        newMin = std::min(newMin, a);
        newSum += a;
    }
    return !(newMin < oldMin && !(newSum > oldSum + 1e-9));
}

bool Optimizer::smoothVertex(VH v, double& moved) {
    moved = 0.0;
    // Whether v may move is settled once per smoothing phase (no topology changes meanwhile).
    std::uint32_t& movable = m_movable[v.idx()];
    if ((movable >> 1) != m_smoothingPhase)
        movable = (m_smoothingPhase << 1) | (isMovable(v) ? 1u : 0u);
    if (!(movable & 1u)) return false;
    const Vec3 p = pos(v);
    Vec3 sum = Vec3::Zero();
    int count = 0;
    for (auto w : m_mesh.vv_range(v)) sum += pos(w), ++count;
    if (count < 3) return false;
    const bool surf = onSurface(v);
    Vec3 n;
    if (surf) {
        const Vec2 uv = m_shell.uv(v);
        n = m_surface->normal(uv.x(), uv.y());
    } else {
        n = vertexNormal(v);
    }
    Vec3 delta = sum / count - p;
    delta -= n * n.dot(delta);  // tangential
    // Moves below a hundredth of the target are not worth their projection (and would keep a
    // long tail of passes busy).
    if (!(delta.norm() > kSmoothingMinMove * m_target)) return false;

    double oldMin = 1.0, oldSum = 0.0;
    for (auto f : m_mesh.vf_range(v)) {
        const double a = m_shell.faceAlpha(f);
        oldMin = std::min(oldMin, a);
        oldSum += a;
    }
    // Off the exact surface, the tangent plane cuts the curved surface: the moved point is lifted
    // onto the least-squares quadric through the one-ring instead (in the frame of v's normal).
    const std::optional<RingQuadric> lift = surf ? std::nullopt : ringQuadric(v, p, n, count);
    for (double step : {1.0, 0.5}) {
        Corner q{p + step * delta, Vec2(kNaN, kNaN), surf};
        if (lift) {
            const Eigen::Matrix<double, 5, 1>& c = lift->c;
            const double x = step * delta.dot(lift->t1), y = step * delta.dot(lift->t2);
            const double z = c(0) * x * x + c(1) * x * y + c(2) * y * y + c(3) * x + c(4) * y;
            if (std::abs(z) <= 0.5 * step * delta.norm())
                q.p = p + x * lift->t1 + y * lift->t2 + z * n;
        }
        if (surf) {
            const SurfaceProjection proj =
                projectOntoSurface(*m_surface, q.p, m_shell.uv(v), m_options.tolerance);
            if (proj.status != SolveStatus::Converged) continue;
            q.p = proj.point;
            q.uv = m_shell.wrapUv(proj.uv);
        }
        if (!smoothingMoveOk(v, q, surf ? &n : nullptr, oldMin, oldSum)) continue;
        m_mesh.set_point(v, toOm(q.p));
        touch(v);
        m_shell.setUv(v, q.uv);
        moved = (q.p - p).norm();
        return true;
    }
    return false;
}

// ---- passes ----

void Optimizer::compactZone() {
    std::size_t k = 0;
    for (FH f : m_zoneFaces)
        if (inZone(f)) m_zoneFaces[k++] = f;
    m_zoneFaces.resize(k);
}

template <class Handle, class Range>
std::vector<Handle> Optimizer::zoneElements(SparseArray<std::uint32_t>& stamps, Range ofFace,
                                            std::size_t perFace) {
    compactZone();
    ++m_stamp;
    std::vector<Handle> elements;
    elements.reserve(m_zoneFaces.size() * perFace);
    for (FH f : m_zoneFaces)
        for (auto x : ofFace(f))
            if (stamps.get(x.idx()) != m_stamp) {
                stamps[x.idx()] = m_stamp;
                elements.push_back(x);
            }
    return elements;
}

std::vector<EH> Optimizer::zoneEdges() {
    return zoneElements<EH>(
        m_edgeStamp, [this](FH f) { return m_mesh.fe_range(f); }, 2);
}

std::vector<VH> Optimizer::zoneVertices() {
    return zoneElements<VH>(
        m_vertexStamp, [this](FH f) { return m_mesh.fv_range(f); }, 1);
}

// A bound on the pops of one pass: every operation pushes a handful of edges.
std::size_t popLimit(std::size_t zoneFaces) { return 64 * zoneFaces + 1024; }

template <class Compare, bool (Optimizer::*Criterion)(EH, double&) const, class Apply>
int Optimizer::heapPass(Apply apply) {
    std::priority_queue<HeapEntry, std::vector<HeapEntry>, Compare> heap;
    double key = 0.0;
    const auto criterion = [this](EH e, double& k) { return (this->*Criterion)(e, k); };
    const auto consider = [&](EH e) {
        if (criterion(e, key)) heap.emplace(key, e.idx());
    };
    for (EH e : zoneEdges()) consider(e);
    int done = 0;
    const std::size_t limit = popLimit(m_zoneFaces.size());
    for (std::size_t pops = 0; !heap.empty() && pops < limit; ++pops) {
        const auto [stored, idx] = heap.top();
        heap.pop();
        const EH e = m_mesh.edge_handle(idx);
        if (!criterion(e, key)) continue;
        if (std::abs(key - stored) > 1e-12 * stored) {
            heap.emplace(key, idx);
            continue;
        }
        if (apply(e, consider)) ++done;
    }
    return done;
}

int Optimizer::splitPass() {
    // Max-heap on l/target, keyed by edge handle; stale entries are re-keyed when popped.
    return heapPass<std::less<HeapEntry>, &Optimizer::splitCriterion>(
        [this](EH e, const auto& consider) {
            if (!trySplit(e)) return false;
            considerAround(m_lastSplitVertex, consider);  // the new vertex's faces
            return true;
        });
}

int Optimizer::collapsePass() {
    return heapPass<std::greater<HeapEntry>, &Optimizer::collapseCriterion>(  // min-heap
        [this](EH e, const auto& consider) {
            const VH a = m_mesh.from_vertex_handle(m_mesh.halfedge_handle(e, 0));
            const VH b = m_mesh.to_vertex_handle(m_mesh.halfedge_handle(e, 0));
            if (!tryCollapse(e)) return false;
            considerAround(m_mesh.status(a).deleted() ? b : a, consider);  // the kept vertex's
            return true;
        });
}

int Optimizer::swapPass() {
    return heapPass<std::greater<HeapEntry>, &Optimizer::swapCriterion>(  // min-heap
        [this](EH e, const auto& consider) {
            if (!trySwap(e)) return false;
            for (int i = 0; i < 2; ++i)
                for (auto ee : m_mesh.fe_range(m_mesh.face_handle(m_mesh.halfedge_handle(e, i))))
                    if (ee != e) consider(ee);
            return true;
        });
}

int Optimizer::smoothPass(double& maxMove) {
    int moves = 0;
    for (VH v : zoneVertices()) {
        if (m_settled.get(v.idx())) continue;
        double moved = 0.0;
        if (smoothVertex(v, moved)) {
            ++moves;
            maxMove = std::max(maxMove, moved);
            unsettleAround(v);
        } else {
            m_settled[v.idx()] = 1;
        }
    }
    return moves;
}

void Optimizer::run(const std::vector<FH>& zone, OptimizeResult& result) {
    for (FH f : zone) {
        if (!f.is_valid() || std::size_t(f.idx()) >= m_mesh.n_faces() || m_mesh.status(f).deleted())
            continue;
        if (m_inZone.get(f.idx())) continue;
        m_inZone[f.idx()] = 1;
        m_zoneFaces.push_back(f);
    }
    if (m_zoneFaces.empty()) return;
    // Room for the faces that splits will add, reserved once: growing the property arrays of a
    // large mesh a doubling at a time copies all of them several times (the mesh is not local).
    double area = 0.0;
    for (FH f : m_zoneFaces) area += m_shell.faceArea(f);
    const double unitFaces = area / (0.25 * std::sqrt(3.0) * m_target * m_target);
    // (Splits beyond the balance: about one per two zone faces where the zone is badly graded.)
    const std::size_t extra =
        std::size_t(std::clamp(2.0 * (unitFaces - double(m_zoneFaces.size())), 0.0, 1e8)) +
        m_zoneFaces.size() + 64;
    m_shell.reserveRoom(extra / 2, 3 * extra / 2, extra);

    // The zone's faces leave the R-tree while they change and come back at the end: nothing
    // queries the tree meanwhile, and faces outside the zone never change (their vertices are
    // fixed), so this keeps the tree exact with one remove and one insert per face.
    for (FH f : m_zoneFaces) m_shell.faceIndex().remove(f.idx(), m_shell.faceBox(f));

    for (int sweep = 0; sweep < std::max(1, m_options.maxSweeps); ++sweep) {
        const int changes = splitPass() + collapsePass() + swapPass();
        ++m_smoothingPhase;
        double maxMove = 0.0;
        for (int pass = 0; pass < m_options.smoothingPasses; ++pass) {
            double passMove = 0.0;
            if (!smoothPass(passMove)) break;
            maxMove = std::max(maxMove, passMove);
        }
        if (changes == 0 && maxMove < 2 * kSmoothingMinMove * m_target) break;
    }
    swapPass();

    compactZone();
    for (FH f : m_zoneFaces) m_shell.faceIndex().insert(f.idx(), m_shell.faceBox(f));
    result.zone = m_zoneFaces;
    result.splits = m_splits;
    result.collapses = m_collapses;
    result.swaps = m_swaps;
}

}  // namespace

OptimizeResult optimizeMesh(ShellMesh& mesh, const Surface* surface,
                            const std::vector<TriMesh::FaceHandle>& zone,
                            const OptimizeOptions& options) {
    if (!(options.targetLength > 0.0) || !std::isfinite(options.targetLength)) {
        std::ostringstream message;
        message << "optimizeMesh: the target edge length must be positive and finite, got "
                << options.targetLength;
        throw std::invalid_argument(message.str());
    }
    const auto start = SteadyClock::now();
    OptimizeResult result;
    Optimizer optimizer(mesh, surface, options);
    optimizer.run(zone, result);
    result.seconds = secondsSince(start);
    return result;
}

}  // namespace shellforge
