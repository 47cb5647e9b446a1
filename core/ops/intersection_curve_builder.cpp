// Stage 2 of findIntersectionCurves: the curves through the canonical points - segments per
// face pair, chains, cubic splines (Foley-Nielson knots), nodes resampled with spacing
// proportional to the local edge length and relaxed onto both exact surfaces (stage 2 of
// Coelho, Gattass and de Figueiredo's intersection of parametric meshes; see README References).
//
// Design note: the curve inside one face pair (fA, fB) is one arc; its two ends are the
// canonical points that belong to both faces. A segment is made only after checking that the
// curve point half-way between them (relaxed onto both surfaces) lies in both faces: this
// rejects the pairs that merely touch the curve at a shared vertex, and detects a curve that
// leaves and re-enters a face pair (a mesh too coarse for the curve).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <future>
#include <memory>
#include <unordered_map>
#include <unordered_set>

#include "geometry/curve.h"
#include "geometry/format.h"
#include "ops/internal/intersection_common.h"
#include "ops/surface_newton.h"

namespace shellforge::internal::intersection {

namespace {

// At most this many nodes per stretch between two raw points (see placeNodes): the default
// spacing gives about one, a spacing of 1e-3 about a thousand.
constexpr double kMaxNodesPerStretch = 4096;

// ---------------------------------------------------------------------------------------------
// Mesh queries of the builder

// The live faces around a simplex (the face itself, an edge's two, a vertex's star).
void facesOf(const Side& s, const Simplex& x, std::vector<int>& out) {
    out.clear();
    const TriMesh& m = *s.mesh;
    if (x.dim == 2) {
        out.push_back(x.idx);
    } else if (x.dim == 1) {
        const EH e = m.edge_handle(x.idx);
        for (int k = 0; k < 2; ++k) {
            const FH f = m.face_handle(m.halfedge_handle(e, k));
            if (f.is_valid() && !m.status(f).deleted()) out.push_back(f.idx());
        }
    } else {
        for (const FH f : m.vf_range(m.vertex_handle(x.idx)))
            if (!m.status(f).deleted()) out.push_back(f.idx());
    }
}

// A boundary or trimming edge the simplex lies on (the edge itself, or one around the vertex).
int flaggedEdgeOf(const Side& s, const Simplex& x) {
    if (x.dim == 1) return flaggedEdge(s, x.idx) ? x.idx : -1;
    if (x.dim == 0) {
        for (const EH e : s.mesh->ve_range(s.mesh->vertex_handle(x.idx)))
            if (!s.mesh->status(e).deleted() && flaggedEdge(s, e.idx())) return e.idx();
    }
    return -1;
}

double meanEdgeLength(const Side& s, int f) {
    const TriMesh& m = *s.mesh;
    HH h = m.halfedge_handle(m.face_handle(f));
    double sum = 0.0;
    for (int k = 0; k < 3; ++k, h = m.next_halfedge_handle(h))
        sum += (m.point(m.to_vertex_handle(h)) - m.point(m.from_vertex_handle(h))).norm();
    return sum / 3.0;
}

// ---------------------------------------------------------------------------------------------
// Segments, chains and splines

struct Segment {
    int a = -1, b = -1;
    std::vector<std::pair<int, int>> pairs;  // the face pairs (fA, fB) it crosses
};

struct Chain {
    std::vector<int> points;
    std::vector<int> segments;  // segments[i] joins points[i] and points[i+1] (closing one last)
    bool closed = false;
};

// Foley-Nielson knots as makeSpline computes them (core/geometry/curves.cpp), so the spline
// parameter of each interpolated point is known; verified against the spline below.
std::vector<double> splineKnots(const std::vector<Vec3>& p) {
    const std::size_t m = p.size() - 1;
    std::vector<double> d(m);
    for (std::size_t i = 0; i < m; ++i) d[i] = (p[i + 1] - p[i]).norm();
    std::vector<double> turn(p.size(), 0.0);
    for (std::size_t i = 1; i < m; ++i) {
        const Vec3 a = (p[i] - p[i - 1]) / d[i - 1], b = (p[i + 1] - p[i]) / d[i];
        turn[i] = std::min(std::atan2(a.cross(b).norm(), a.dot(b)), std::acos(-1.0) / 2.0);
    }
    std::vector<double> u(p.size(), 0.0);
    for (std::size_t i = 0; i < m; ++i) {
        double factor = 1.0;
        if (i > 0) factor += 1.5 * turn[i] * d[i - 1] / (d[i - 1] + d[i]);
        if (i + 1 < m) factor += 1.5 * turn[i + 1] * d[i + 1] / (d[i] + d[i + 1]);
        u[i + 1] = u[i] + d[i] * factor;
    }
    for (double& x : u) x /= u.back();
    u.back() = 1.0;
    return u;
}

// The parameter where the curve passes closest to p, from a guess (Newton on (C - p) . C').
double refineParameter(const Curve& c, const Vec3& p, double t, double lo, double hi) {
    for (int it = 0; it < 30; ++it) {
        const Vec3 r = c.point(t) - p, d = c.derivative(t);
        const double h = 1e-7;
        const Vec3 d2 =
            (c.derivative(std::min(1.0, t + h)) - c.derivative(std::max(0.0, t - h))) / (2 * h);
        const double g = r.dot(d), gp = d.squaredNorm() + r.dot(d2);
        if (!(gp > 0.0)) break;
        const double nt = std::clamp(t - g / gp, lo, hi);
        if (std::abs(nt - t) < 1e-15) return nt;
        t = nt;
    }
    return t;
}

// Parameter in [a, b] where the arc length from a reaches s (Newton on length, bracketed).
double parameterAtLengthIn(const Curve& c, double a, double b, double s, double total) {
    if (total <= 0.0) return a;
    double t = a + (b - a) * std::clamp(s / total, 0.0, 1.0), lo = a, hi = b;
    for (int it = 0; it < 20; ++it) {
        const double f = c.length(a, t) - s;
        if (std::abs(f) <= 1e-13 * total) break;
        if (f > 0.0)
            hi = t;
        else
            lo = t;
        const double speed = c.derivative(t).norm();
        double nt = speed > 0.0 ? t - f / speed : 0.5 * (lo + hi);
        if (!(nt > lo && nt < hi)) nt = 0.5 * (lo + hi);
        t = nt;
    }
    return t;
}

// Length of the spline through a curve's nodes (closed: wrapped by three nodes on each side,
// so that the natural end conditions fall outside the loop). The polyline's if no spline fits.
double splineLength(const IntersectionCurve& c) {
    const std::size_t n = c.nodes.size();
    if (n < 2 || (c.closed && n < 3)) return c.length;
    std::vector<Vec3> p;
    const std::size_t wrap = c.closed ? 3 : 0;
    for (std::size_t j = 0; j < wrap; ++j)
        p.push_back(c.nodes[(n * wrap + n - wrap + j) % n].position);
    for (const CurveNode& node : c.nodes) p.push_back(node.position);
    if (c.closed)
        for (std::size_t j = 0; j <= wrap; ++j) p.push_back(c.nodes[j % n].position);
    try {
        const std::unique_ptr<Curve> spline = makeSpline(p, 1e-300);
        std::vector<double> knots = splineKnots(p);
        for (std::size_t i : {wrap, wrap + (c.closed ? n : n - 1)})
            if ((spline->point(knots[i]) - p[i]).norm() > 1e-9 * (1.0 + p[i].norm()))
                knots[i] = refineParameter(*spline, p[i], knots[i], i > 0 ? knots[i - 1] : 0.0,
                                           i + 1 < p.size() ? knots[i + 1] : 1.0);
        const double l = spline->length(knots[wrap], knots[wrap + (c.closed ? n : n - 1)]);
        return std::isfinite(l) && l > 0.0 ? l : c.length;
    } catch (const GeometryError&) {
        return c.length;
    }
}

// The key of an ordered pair of indices (a face pair, or the two points of a segment).
std::uint64_t pairKey(int fA, int fB) {
    return (std::uint64_t(std::uint32_t(fA)) << 32) | std::uint32_t(fB);
}

// The curves through the canonical points: segments (makeSegments), chains of them (link),
// then per chain a spline and its resampled, relaxed nodes (sample).
class Builder {
public:
    Builder(const std::array<Side, 2>& sides, const Tolerances& tol,
            const IntersectionOptions& options, std::vector<std::string>& warnings,
            std::vector<WarningPlace>& places)
        : sides_(sides), tol_(tol), options_(options), warnings_(warnings), places_(places) {}

    // "<what> near (x, y, z)", then what the user can change (`advice`, in model terms).
    [[noreturn]] void fail(const std::string& what, const Vec3& where, const std::string& advice = {}) const {
        throw IntersectionError("intersection of surfaces \"" + sides_[0].name + "\" and \"" +
                                sides_[1].name + "\": " + what + " near " + formatPoint(where, 6) +
                                (advice.empty() ? "" : ": " + advice));
    }

    std::vector<IntersectionCurve> build(const std::vector<Point>& points) {
        points_ = &points;
        makeSegments();
        const std::vector<Chain> chains = link();
        std::vector<IntersectionCurve> curves;
        for (const Chain& c : chains) curves.push_back(sample(c));
        return curves;
    }

private:
    enum class Arc { Inside, Shallow, Outside };

    // The points in each face pair (fA, fB) holding two or more, by pair in increasing key
    // order, each list ordered along the curve's local direction.
    struct FacePairs {
        std::vector<std::uint64_t> keys;
        std::vector<std::vector<int>> lists;
    };
    // A shallow join between two points of a face pair, made a segment only if needed.
    struct Bridge {
        int a, b, fA, fB;
    };
    // A chain's points in order, (u,v) unwrapped along it, and the local mesh size per stretch.
    struct ChainPoints {
        std::vector<Vec3> P;
        std::vector<Vec2> UA, UB;
        std::vector<double> H;
    };
    // The points the spline goes through (indices into ChainPoints) and the size of the
    // stretch from each to the next.
    struct KeptPoints {
        std::vector<std::size_t> keep;
        std::vector<double> keepH;
    };
    // The spline through the kept points (a closed curve wrapped by three points on each side)
    // with their (u,v) and spline parameters; the curve's own points start at `first`.
    struct ChainSpline {
        std::vector<Vec3> sp;
        std::vector<Vec2> su, sv;
        std::size_t first = 0;
        std::unique_ptr<Curve> spline;
        std::vector<double> knots;
    };

    const Point& pt(int i) const { return (*points_)[std::size_t(i)]; }
    bool inFace(int side, int f, const Vec2& uv, double tolerance) const;
    Arc arcInside(int pi, int qi, int fA, int fB) const;
    struct ArcEnd {
        Vec3 p;
        Vec2 uvA, uvB;
    };
    Arc arcBetween(const ArcEnd& P, const ArcEnd& Q, int fA, int fB, int depth) const;
    void addSegment(int a, int b, int fA, int fB);
    // Segments: the arcs between neighbouring points of each face pair that stay inside it.
    void makeSegments();
    FacePairs pointsByFacePair() const;
    std::vector<std::vector<Arc>> arcsOf(const FacePairs& pairs) const;
    void joinRuns(const FacePairs& pairs, const std::vector<std::vector<Arc>>& arcs);
    void addBridges();
    bool onBoundary(const Point& p) const {
        return flaggedEdgeOf(sides_[0], p.s[0]) >= 0 || flaggedEdgeOf(sides_[1], p.s[1]) >= 0;
    }
    std::vector<Chain> link();
    double segmentSize(int seg) const;
    CurveEnd endOf(const Point& p) const;
    IntersectionCurve sample(const Chain& chain);
    ChainPoints chainPoints(const Chain& chain) const;
    KeptPoints keepDistinct(const Chain& chain, const ChainPoints& raw) const;
    ChainSpline splineThrough(const Chain& chain, const ChainPoints& raw,
                              const KeptPoints& kept) const;
    void placeNodes(const Chain& chain, const KeptPoints& kept, const ChainSpline& s,
                    const Vec3& where, IntersectionCurve& curve);
    void normalizeNodeUv(IntersectionCurve& curve) const;
    void measure(IntersectionCurve& curve) const;

    const std::array<Side, 2>& sides_;
    const Tolerances& tol_;
    const IntersectionOptions& options_;
    std::vector<std::string>& warnings_;
    std::vector<WarningPlace>& places_;
    const std::vector<Point>* points_ = nullptr;
    std::vector<Segment> segments_;
    std::unordered_map<std::uint64_t, int> segmentOf_;
    std::vector<Bridge> bridges_;
};

bool Builder::inFace(int side, int f, const Vec2& uv, double tolerance) const {
    const Side& s = sides_[std::size_t(side)];
    const FaceFrame fr = faceFrame(s, s.mesh->face_handle(f), uv);
    std::array<double, 3> d{};
    if (!faceDistances(fr, uv, d)) return false;
    return d[0] >= -tolerance && d[1] >= -tolerance && d[2] >= -tolerance;
}

// Is the curve between points P and Q inside faces fA and fB? Its point half-way (in the
// plane bisecting PQ) must lie in both: Inside up to round-off, Shallow if it strays out by a
// small fraction of PQ (the curve running nearly along an edge of the pair and crossing it
// twice), Outside otherwise.
Builder::Arc Builder::arcInside(int pi, int qi, int fA, int fB) const {
    const Point& P = pt(pi);
    const Point& Q = pt(qi);
    return arcBetween({P.p, P.uv[0], P.uv[1]},
                      {Q.p, unwrapNear(Q.uv[0], P.uv[0], sides_[0].periods),
                       unwrapNear(Q.uv[1], P.uv[1], sides_[1].periods)},
                      fA, fB, 0);
}

// arcInside between two curve points given by position and (u,v) (Q's unwrapped next to P's).
// The middle of an arc turning less than half a turn is within half its chord of the chord's
// middle; a middle farther off is either another stretch of curve or this one turning back
// (a tight bend of the curve inside one coarse face pair): it is told apart by halving the
// arc at that middle, when the middle lies in both faces, until each half turns less than
// half a turn (kArcHalvings levels: a curve turning more than that inside one face pair
// leaves the arc Outside, as before).
Builder::Arc Builder::arcBetween(const ArcEnd& P, const ArcEnd& Q, int fA, int fB,
                                 int depth) const {
    constexpr int kArcHalvings = 3;
    const double gap = (Q.p - P.p).norm();
    if (gap <= tol_.merge) return Arc::Inside;
    const Vec2 uvA = 0.5 * (P.uvA + Q.uvA);
    const Vec2 uvB = 0.5 * (P.uvB + Q.uvB);
    const SurfaceSurfacePoint r = relaxOntoBoth(*sides_[0].surface, uvA, *sides_[1].surface, uvB,
                                                0.5 * (P.p + Q.p), Q.p - P.p, tol_.tol);
    if (r.status != SolveStatus::Converged) return Arc::Outside;
    const bool turnsBack = (r.point - 0.5 * (P.p + Q.p)).norm() > 0.5 * gap;
    if (turnsBack && depth >= kArcHalvings) return Arc::Outside;
    const double strict = 4.0 * tol_.snap;
    // Twice as lenient as the edge crossings' test, since the distance outside a face is
    // measured in its parametrization's metric (off by a factor where (u,v) is not uniform):
    // an excursion that test accepted must pass here.
    const double shallow = strict + 2.0 * kShallow * gap;
    Arc middle = Arc::Outside;
    if (inFace(0, fA, r.uvA, strict) && inFace(1, fB, r.uvB, strict))
        middle = Arc::Inside;
    else if (inFace(0, fA, r.uvA, shallow) && inFace(1, fB, r.uvB, shallow))
        middle = Arc::Shallow;
    if (!turnsBack || middle == Arc::Outside) return middle;
    // The relaxed middle's (u,v) near the chord's middle in each chart: not a jump across a
    // period, so the halves' (u,v) stay continuous.
    const ArcEnd M{r.point, unwrapNear(r.uvA, uvA, sides_[0].periods),
                   unwrapNear(r.uvB, uvB, sides_[1].periods)};
    const Arc first = arcBetween(P, M, fA, fB, depth + 1);
    if (first == Arc::Outside) return Arc::Outside;
    const Arc second = arcBetween(M, Q, fA, fB, depth + 1);
    if (second == Arc::Outside) return Arc::Outside;
    return first == Arc::Inside && second == Arc::Inside && middle == Arc::Inside ? Arc::Inside
                                                                                  : Arc::Shallow;
}

void Builder::addSegment(int a, int b, int fA, int fB) {
    if (a > b) std::swap(a, b);
    auto [it, inserted] = segmentOf_.try_emplace(pairKey(a, b), int(segments_.size()));
    if (inserted) segments_.push_back(Segment{a, b, {}});
    segments_[std::size_t(it->second)].pairs.emplace_back(fA, fB);
}

void Builder::makeSegments() {
    const FacePairs pairs = pointsByFacePair();
    joinRuns(pairs, arcsOf(pairs));
    addBridges();
}

Builder::FacePairs Builder::pointsByFacePair() const {
    std::unordered_map<std::uint64_t, std::vector<int>> pairPoints;
    std::vector<int> fa, fb;
    for (std::size_t i = 0; i < points_->size(); ++i) {
        facesOf(sides_[0], pt(int(i)).s[0], fa);
        facesOf(sides_[1], pt(int(i)).s[1], fb);
        for (int a : fa)
            for (int b : fb) pairPoints[pairKey(a, b)].push_back(int(i));
    }
    // Deterministic order (the map's is not): by face pair.
    FacePairs pairs;
    for (const auto& [key, list] : pairPoints)
        if (list.size() >= 2) pairs.keys.push_back(key);
    std::sort(pairs.keys.begin(), pairs.keys.end());
    pairs.lists.reserve(pairs.keys.size());
    for (const std::uint64_t key : pairs.keys) {
        std::vector<int>& list = pairs.lists.emplace_back(std::move(pairPoints[key]));
        if (list.size() <= 2) continue;
        // Along the curve's local direction (the pair's two farthest points).
        std::size_t ia = 0, ib = 1;
        double far = -1.0;
        for (std::size_t i = 0; i < list.size(); ++i)
            for (std::size_t j = i + 1; j < list.size(); ++j) {
                const double d = (pt(list[i]).p - pt(list[j]).p).squaredNorm();
                if (d > far) far = d, ia = i, ib = j;
            }
        const Vec3 origin = pt(list[ia]).p, dir = pt(list[ib]).p - origin;
        std::sort(list.begin(), list.end(), [&](int a, int b) {
            return (pt(a).p - origin).dot(dir) < (pt(b).p - origin).dot(dir);
        });
    }
    return pairs;
}

// The arcs between neighbours (a relaxation onto both surfaces each: most of this stage) are
// independent: on long curves, half of them on a second thread.
std::vector<std::vector<Builder::Arc>> Builder::arcsOf(const FacePairs& pairs) const {
    std::vector<std::vector<Arc>> arcs(pairs.keys.size());
    auto computeArcs = [&](std::size_t k0, std::size_t k1) {
        for (std::size_t k = k0; k < k1; ++k) {
            const std::vector<int>& list = pairs.lists[k];
            const int fA = int(pairs.keys[k] >> 32), fB = int(pairs.keys[k] & 0xffffffffu);
            arcs[k].resize(list.size() - 1);
            for (std::size_t i = 0; i + 1 < list.size(); ++i)
                arcs[k][i] = arcInside(list[i], list[i + 1], fA, fB);
        }
    };
    const std::size_t count = pairs.keys.size(), half = count / 2;
    auto other = std::async(count > 256 ? std::launch::async : std::launch::deferred,
                            [&] { computeArcs(half, count); });
    computeArcs(0, half);
    other.get();
    return arcs;
}

// Within one face pair the curve is nearly straight, so the list's order is the order along
// the curve: neighbours whose arc stays inside the pair are joined. A point that only touches
// the pair (a vertex or edge it shares with faces the curve does cross) is never strictly
// between the two ends of an arc - it would then lie on the arc - so no point is ever skipped.
// The joined points must form one run: two runs mean the curve leaves the pair and comes back.
void Builder::joinRuns(const FacePairs& pairs, const std::vector<std::vector<Arc>>& arcs) {
    std::array<std::vector<int>, 2> faces;
    std::string message;
    for (std::size_t k = 0; k < pairs.keys.size(); ++k) {
        const std::vector<int>& list = pairs.lists[k];
        const int fA = int(pairs.keys[k] >> 32), fB = int(pairs.keys[k] & 0xffffffffu);
        int runs = 0;
        bool inRun = false;
        int first = -1;
        for (std::size_t i = 0; i + 1 < list.size(); ++i) {
            const Arc arc = arcs[k][i];
            if (arc == Arc::Outside) {
                inRun = false;
                continue;
            }
            if (!inRun) ++runs;
            inRun = true;
            if (first < 0) first = list[i];
            if (arc == Arc::Inside)
                addSegment(list[i], list[i + 1], fA, fB);
            else
                bridges_.push_back({list[i], list[i + 1], fA, fB});
        }
        if (runs > 1) {
            faces[0].push_back(fA);
            faces[1].push_back(fB);
            if (!message.empty()) continue;
            const double size =
                std::min(meanEdgeLength(sides_[0], fA), meanEdgeLength(sides_[1], fB));
            message = "intersection of surfaces \"" + sides_[0].name + "\" and \"" +
                      sides_[1].name + "\": the meshes are too coarse for the curve: it passes " +
                      std::to_string(runs) + " times through one pair of faces (edge length " +
                      formatNumber(size, 3) + "); refine both meshes about " +
                      std::to_string(2 * runs) + " times there near " + formatPoint(pt(first).p, 6);
        }
    }
    // Every such pair is listed, so that a caller refining there needs one round for all.
    if (!message.empty()) throw CoarseMeshError(message, {}, std::move(faces));
}

// A shallow excursion beyond an edge of the pair is represented in the face pair on the other
// side of that edge, with the points that lie on the excursion (where an edge of the other
// mesh crosses it). A shallow join is only a bridge for when it is not: it is made only
// between two points that still miss a neighbour.
void Builder::addBridges() {
    std::vector<int> degree(points_->size(), 0);
    for (const Segment& sg : segments_) {
        ++degree[std::size_t(sg.a)];
        ++degree[std::size_t(sg.b)];
    }
    for (const Bridge& br : bridges_) {
        const int a = std::min(br.a, br.b), b = std::max(br.a, br.b);
        const auto it = segmentOf_.find(pairKey(a, b));
        if (it != segmentOf_.end()) {
            segments_[std::size_t(it->second)].pairs.emplace_back(br.fA, br.fB);
            continue;
        }
        if (degree[std::size_t(a)] >= 2 || degree[std::size_t(b)] >= 2) continue;
        addSegment(a, b, br.fA, br.fB);
        ++degree[std::size_t(a)];
        ++degree[std::size_t(b)];
    }
}

// The segments linked into chains: open ones from their ends first, then the closed loops.
// Every point must join at most two segments, and an end must lie on a boundary.
std::vector<Chain> Builder::link() {
    const std::size_t n = points_->size();
    std::vector<std::vector<int>> incident(n);
    for (std::size_t s = 0; s < segments_.size(); ++s) {
        incident[std::size_t(segments_[s].a)].push_back(int(s));
        incident[std::size_t(segments_[s].b)].push_back(int(s));
    }
    for (std::size_t i = 0; i < n; ++i) {
        if (incident[i].size() > 2) {
            fail("intersection curves touch or branch (" + std::to_string(incident[i].size()) +
                     " branches meet at one point): the surfaces are tangent there or the "
                     "meshes are too coarse",
                 pt(int(i)).p,
                 "use more segments on \"" + sides_[0].name + "\" and \"" + sides_[1].name +
                     "\" there, or move one surface so they cross at an angle");
        }
        if (incident[i].size() == 1 && !onBoundary(pt(int(i)))) {
            fail(
                "the intersection curve stops inside both surfaces (not on a boundary): the "
                "meshes are "
                "too coarse there or the surfaces are tangent",
                pt(int(i)).p);
        }
    }
    std::vector<char> used(segments_.size(), 0);
    std::vector<Chain> chains;
    const auto walk = [&](int start, int firstSegment) {
        Chain c;
        c.points.push_back(start);
        int at = start, seg = firstSegment;
        while (seg >= 0 && !used[std::size_t(seg)]) {
            used[std::size_t(seg)] = 1;
            c.segments.push_back(seg);
            const Segment& s = segments_[std::size_t(seg)];
            const int next = s.a == at ? s.b : s.a;
            if (next == start) {
                c.closed = true;
                break;
            }
            c.points.push_back(next);
            at = next;
            seg = -1;
            for (int t : incident[std::size_t(at)])
                if (!used[std::size_t(t)]) seg = t;
        }
        return c;
    };
    for (std::size_t i = 0; i < n; ++i)
        if (incident[i].size() == 1 && !used[std::size_t(incident[i][0])])
            chains.push_back(walk(int(i), incident[i][0]));
    for (std::size_t s = 0; s < segments_.size(); ++s)
        if (!used[s]) chains.push_back(walk(segments_[s].a, int(s)));
    return chains;
}

// The local mesh size of a segment: the smaller of the two meshes' mean edge length over the
// face pairs it crosses.
double Builder::segmentSize(int seg) const {
    double a = 0.0, b = 0.0;
    const auto& pairs = segments_[std::size_t(seg)].pairs;
    for (const auto& [fA, fB] : pairs) {
        a += meanEdgeLength(sides_[0], fA);
        b += meanEdgeLength(sides_[1], fB);
    }
    return std::min(a, b) / double(pairs.size());
}

CurveEnd Builder::endOf(const Point& p) const {
    for (int side = 0; side < 2; ++side) {
        const Side& s = sides_[std::size_t(side)];
        const int e = flaggedEdgeOf(s, p.s[side]);
        if (e < 0) continue;
        CurveEnd end;
        end.mesh = side;
        end.edge = e;
        const HH h = s.mesh->halfedge_handle(s.mesh->edge_handle(e), 0);
        const VH v0 = s.mesh->from_vertex_handle(h), v1 = s.mesh->to_vertex_handle(h);
        if (p.s[side].dim == 0) {
            end.t = p.s[side].idx == v0.idx() ? 0.0 : 1.0;
        } else {
            // Along the edge in 3D (the edge is straight in (u,v), so this matches its
            // parametrization to the chord-vs-arc difference; exact at the end vertices).
            Vec2 a = s.shell->uvNear(v0, p.uv[side]), b = s.shell->uvNear(v1, p.uv[side]);
            fixPoles(s, a, b);
            const Vec2 d = b - a;
            end.t = d.squaredNorm() > 0.0
                        ? std::clamp((p.uv[side] - a).dot(d) / d.squaredNorm(), 0.0, 1.0)
                        : 0.0;
        }
        return end;
    }
    return {};
}

IntersectionCurve Builder::sample(const Chain& chain) {
    IntersectionCurve curve;
    curve.closed = chain.closed;
    // Faces of the band.
    std::unordered_set<int> seenA, seenB;
    for (int s : chain.segments)
        for (const auto& [fA, fB] : segments_[std::size_t(s)].pairs) {
            if (seenA.insert(fA).second) curve.facesA.push_back(fA);
            if (seenB.insert(fB).second) curve.facesB.push_back(fB);
        }
    const ChainPoints raw = chainPoints(chain);
    const KeptPoints kept = keepDistinct(chain, raw);
    const ChainSpline spline = splineThrough(chain, raw, kept);
    placeNodes(chain, kept, spline, raw.P[0], curve);
    normalizeNodeUv(curve);
    // Nodes that coincide (a node relaxed onto its neighbour) are dropped.
    std::vector<CurveNode> unique;
    for (const CurveNode& node : curve.nodes)
        if (unique.empty() || (node.position - unique.back().position).norm() > tol_.merge)
            unique.push_back(node);
    if (curve.closed && unique.size() > 1 &&
        (unique.back().position - unique.front().position).norm() <= tol_.merge)
        unique.pop_back();
    curve.nodes = std::move(unique);
    if ((curve.closed && curve.nodes.size() < 3) || curve.nodes.size() < 2)
        fail("the intersection curve could not be resampled onto both surfaces", raw.P[0],
             "use more segments on both there, or a smaller \"spacing\"");
    if (!chain.closed) {
        curve.ends[0] = endOf(pt(chain.points.front()));
        curve.ends[1] = endOf(pt(chain.points.back()));
    }
    measure(curve);
    return curve;
}

Builder::ChainPoints Builder::chainPoints(const Chain& chain) const {
    const std::size_t m = chain.points.size();
    ChainPoints raw;
    raw.P.resize(m);
    raw.UA.resize(m);
    raw.UB.resize(m);
    raw.H.resize(chain.segments.size());
    for (std::size_t i = 0; i < m; ++i) {
        const Point& p = pt(chain.points[i]);
        raw.P[i] = p.p;
        raw.UA[i] = i == 0 ? p.uv[0] : unwrapNear(p.uv[0], raw.UA[i - 1], sides_[0].periods);
        raw.UB[i] = i == 0 ? p.uv[1] : unwrapNear(p.uv[1], raw.UB[i - 1], sides_[1].periods);
    }
    for (std::size_t i = 0; i < chain.segments.size(); ++i)
        raw.H[i] = segmentSize(chain.segments[i]);
    return raw;
}

// Points much closer than the mesh size (a curve passing within a hair of a vertex) would only
// make the spline wiggle: the spline goes through the others. An open curve keeps its ends.
Builder::KeptPoints Builder::keepDistinct(const Chain& chain, const ChainPoints& raw) const {
    const std::vector<Vec3>& P = raw.P;
    const std::vector<double>& H = raw.H;
    const std::size_t m = chain.points.size();
    KeptPoints kept;
    std::vector<std::size_t>& keep = kept.keep;
    std::vector<double>& keepH = kept.keepH;
    for (std::size_t i = 0; i < m; ++i) {
        const double hIn = i > 0 ? H[i - 1] : H[0];
        const bool last = !chain.closed && i + 1 == m;
        if (!keep.empty() && (P[i] - P[keep.back()]).norm() <= 1e-3 * hIn) {
            keepH.back() = std::min(keepH.back(), i < H.size() ? H[i] : hIn);
            if (!last) continue;
            if (keep.size() > 1) {  // the open end wins over its neighbour
                keep.pop_back();
                keepH.pop_back();
            } else {
                continue;
            }
        }
        keep.push_back(i);
        keepH.push_back(i < H.size() ? H[i] : hIn);
    }
    if (chain.closed) {
        while (keep.size() > 3 &&
               (P[keep.back()] - P[keep.front()]).norm() <= 1e-3 * keepH.back()) {
            keepH[keepH.size() - 2] = std::min(keepH[keepH.size() - 2], keepH.back());
            keep.pop_back();
            keepH.pop_back();
        }
    } else {
        keepH.pop_back();  // n - 1 stretches
    }
    const std::size_t k = keep.size();
    if ((chain.closed && k < 3) || (!chain.closed && k < 2)) {
        fail(
            "an intersection curve is too small for the meshes (it crosses fewer than three "
            "mesh edges); "
            "refine the meshes there",
            P[0]);
    }
    return kept;
}

Builder::ChainSpline Builder::splineThrough(const Chain& chain, const ChainPoints& raw,
                                            const KeptPoints& kept) const {
    const std::vector<std::size_t>& keep = kept.keep;
    const std::size_t k = keep.size();
    ChainSpline s;
    const auto pushPoint = [&](std::size_t i, const Vec2& ua, const Vec2& ub) {
        s.sp.push_back(raw.P[keep[i]]);
        s.su.push_back(ua);
        s.sv.push_back(ub);
    };
    if (chain.closed) {
        const std::size_t wrap = 3;
        // Before: the last points, unwrapped to continue into the first.
        std::vector<std::size_t> before;
        for (std::size_t j = 0; j < wrap; ++j) before.push_back((k * wrap + k - wrap + j) % k);
        // Continuous (u,v) through the extended list.
        Vec2 ua = raw.UA[keep[0]], ub = raw.UB[keep[0]];
        std::vector<Vec2> ea, eb;
        for (std::size_t i = 0; i < k; ++i) {
            ea.push_back(unwrapNear(raw.UA[keep[i]], ua, sides_[0].periods));
            eb.push_back(unwrapNear(raw.UB[keep[i]], ub, sides_[1].periods));
            ua = ea.back();
            ub = eb.back();
        }
        // Period of the loop in (u,v): how far the chart moved after a full turn.
        const Vec2 closeA = unwrapNear(raw.UA[keep[0]], ea.back(), sides_[0].periods) - ea.front();
        const Vec2 closeB = unwrapNear(raw.UB[keep[0]], eb.back(), sides_[1].periods) - eb.front();
        for (std::size_t i : before) pushPoint(i, ea[i] - closeA, eb[i] - closeB);
        s.first = s.sp.size();
        for (std::size_t i = 0; i < k; ++i) pushPoint(i, ea[i], eb[i]);
        for (std::size_t j = 0; j <= wrap; ++j)
            pushPoint(j % k, ea[j % k] + closeA, eb[j % k] + closeB);
    } else {
        for (std::size_t i = 0; i < k; ++i) pushPoint(i, raw.UA[keep[i]], raw.UB[keep[i]]);
    }
    try {
        s.spline = makeSpline(s.sp, 1e-3 * tol_.merge);
    } catch (const GeometryError& e) {
        fail(std::string("cannot interpolate the intersection points (") + e.what() + ")",
             raw.P[0]);
    }
    s.knots = splineKnots(s.sp);
    for (std::size_t i = 0; i < s.sp.size(); ++i) {
        if ((s.spline->point(s.knots[i]) - s.sp[i]).norm() > 1e-9 * (1.0 + s.sp[i].norm())) {
            const double lo = i > 0 ? s.knots[i - 1] : 0.0,
                         hi = i + 1 < s.sp.size() ? s.knots[i + 1] : 1.0;
            s.knots[i] = refineParameter(*s.spline, s.sp[i], s.knots[i], lo, hi);
        }
    }
    return s;
}

// Node count from the local sizes; nodes evenly placed in "local size" units along the spline
// and relaxed onto both surfaces (open ends: exactly the raw end points). A node that cannot be
// relaxed near its spline point is left out, with a warning naming `where`.
void Builder::placeNodes(const Chain& chain, const KeptPoints& kept, const ChainSpline& s,
                         const Vec3& where, IntersectionCurve& curve) {
    const Side& A = sides_[0];
    const Side& B = sides_[1];
    const std::size_t k = kept.keep.size();
    const std::size_t stretches = chain.closed ? k : k - 1;
    std::vector<double> L(stretches), density(stretches), cumulative(stretches + 1, 0.0);
    for (std::size_t i = 0; i < stretches; ++i) {
        const double a = s.knots[s.first + i], b = s.knots[s.first + i + 1];
        L[i] = s.spline->length(a, b);
        const double h = std::max(options_.spacing * kept.keepH[i], 1e-300);
        density[i] = L[i] / h;
        cumulative[i + 1] = cumulative[i] + density[i];
    }
    const double total = cumulative.back();
    // The bound on the curve's size: each stretch lies between two raw points (edge crossings)
    // and so a few faces long, and at the default spacing holds about one node. A spacing so
    // small (or an edge so short) that a stretch would take more than kMaxNodesPerStretch
    // nodes is refused before anything is allocated, so that no input grows the curve, and
    // the band around it, without bound.
    if (!(total <= kMaxNodesPerStretch * double(stretches)))
        fail("the intersection curve would need " + formatNumber(total, 3) + " nodes, more than " +
                 formatNumber(kMaxNodesPerStretch, 6) + " for each of the " +
                 std::to_string(stretches) + " mesh edges it crosses (spacing " +
                 formatNumber(options_.spacing, 6) + "): use a larger spacing",
             where);
    const int minPieces = chain.closed ? 3 : 2;
    const int pieces = std::max(minPieces, int(std::lround(total)));
    const int nodes = chain.closed ? pieces : pieces + 1;
    curve.nodes.reserve(std::size_t(nodes));
    std::size_t stretch = 0;
    int dropped = 0;
    for (int j = 0; j < nodes; ++j) {
        if (!chain.closed && (j == 0 || j == nodes - 1)) {
            const std::size_t i = j == 0 ? 0 : k - 1;
            curve.nodes.push_back(CurveNode{s.sp[i], s.su[i], s.sv[i]});
            continue;
        }
        const double c = total * double(j) / double(pieces);
        while (stretch + 1 < stretches && cumulative[stretch + 1] < c) ++stretch;
        const double a = s.knots[s.first + stretch], b = s.knots[s.first + stretch + 1];
        const double frac = density[stretch] > 0.0
                                ? std::clamp((c - cumulative[stretch]) / density[stretch], 0.0, 1.0)
                                : 0.0;
        const double t = parameterAtLengthIn(*s.spline, a, b, frac * L[stretch], L[stretch]);
        const double f = b > a ? std::clamp((t - a) / (b - a), 0.0, 1.0) : 0.0;
        const Vec3 p = s.spline->point(t), d = s.spline->derivative(t);
        const std::size_t i0 = s.first + stretch, i1 = i0 + 1;
        const Vec2 ga = (1 - f) * s.su[i0] + f * s.su[i1], gb = (1 - f) * s.sv[i0] + f * s.sv[i1];
        const double reach = 0.5 * options_.spacing * kept.keepH[stretch] + 10.0 * tol_.tol;
        SurfaceSurfacePoint r = relaxOntoBoth(*A.surface, ga, *B.surface, gb, p, d, tol_.tol);
        if (r.status != SolveStatus::Converged || (r.point - p).norm() > reach) {
            const std::size_t near = f < 0.5 ? i0 : i1;
            r = relaxOntoBoth(*A.surface, s.su[near], *B.surface, s.sv[near], p, d, tol_.tol);
        }
        if (r.status != SolveStatus::Converged || (r.point - p).norm() > reach) {
            ++dropped;
            continue;
        }
        curve.nodes.push_back(CurveNode{r.point, r.uvA, r.uvB});
    }
    if (dropped > 0) {
        places_.push_back(WarningPlace{warnings_.size(), where, {}});
        warnings_.push_back("intersection of \"" + A.name + "\" and \"" + B.name +
                            "\": " + std::to_string(dropped) + " curve node(s) near " +
                            formatPoint(where, 6) +
                            " could not be placed on both surfaces and were left out");
    }
}

// Continuity across seams, node to node, then the first node's periodic parameters in [0,1).
void Builder::normalizeNodeUv(IntersectionCurve& curve) const {
    const Side& A = sides_[0];
    const Side& B = sides_[1];
    for (std::size_t j = 1; j < curve.nodes.size(); ++j) {
        curve.nodes[j].uvA = unwrapNear(curve.nodes[j].uvA, curve.nodes[j - 1].uvA, A.periods);
        curve.nodes[j].uvB = unwrapNear(curve.nodes[j].uvB, curve.nodes[j - 1].uvB, B.periods);
    }
    if (curve.nodes.empty()) return;
    Vec2 shiftA = Vec2::Zero(), shiftB = Vec2::Zero();
    for (int d = 0; d < 2; ++d) {
        if (A.periods[d] > 0.0)
            shiftA[d] = A.periods[d] * std::floor(curve.nodes[0].uvA[d] / A.periods[d]);
        if (B.periods[d] > 0.0)
            shiftB[d] = B.periods[d] * std::floor(curve.nodes[0].uvB[d] / B.periods[d]);
    }
    for (CurveNode& node : curve.nodes) {
        node.uvA -= shiftA;
        node.uvB -= shiftB;
    }
}

// The polyline's length, the spline's, and the largest gap between the surfaces at a node.
void Builder::measure(IntersectionCurve& curve) const {
    for (std::size_t j = 0; j < curve.nodes.size(); ++j) {
        const CurveNode& node = curve.nodes[j];
        if (j + 1 < curve.nodes.size())
            curve.length += (curve.nodes[j + 1].position - node.position).norm();
        const Vec3 pa = sides_[0].surface->point(node.uvA.x(), node.uvA.y());
        const Vec3 pb = sides_[1].surface->point(node.uvB.x(), node.uvB.y());
        curve.maxGap = std::max(curve.maxGap, (pa - pb).norm());
    }
    if (curve.closed)
        curve.length += (curve.nodes.front().position - curve.nodes.back().position).norm();
    curve.arcLength = splineLength(curve);
}

}  // namespace

std::vector<IntersectionCurve> buildCurves(const std::array<Side, 2>& sides, const Tolerances& tol,
                                           const IntersectionOptions& options,
                                           const std::vector<Point>& points,
                                           std::vector<std::string>& warnings,
                                           std::vector<WarningPlace>& places) {
    return Builder(sides, tol, options, warnings, places).build(points);
}

}  // namespace shellforge::internal::intersection
