// Stage 1 of findIntersectionCurves: the points where the edges of each mesh cross the faces
// of the other, merged into canonical points keyed by the simplices they lie on (stage 1 of
// Coelho, Gattass and de Figueiredo's intersection of parametric meshes; see README References).
//
// Design notes (why it is built this way):
// - Every decision about topology is made on simplices (vertex / edge / face of each mesh), not
//   on distances between points: a point is classified once, with one tolerance in model units,
//   and points found twice (from both meshes, from several candidate faces, at a vertex from
//   every edge around it) merge when their simplices are incident. That is what makes a curve
//   through a mesh vertex or along a mesh edge give one point, not zero or two.
// - Roots are not taken on trust: an edge may cross the other surface twice within one face
//   (its curve bulging across, or a straight edge through a curved face), and a Newton from one
//   start finds only one root. Each half of the edge is solved from its own start, a solve that
//   lands outside its half is retried from the half's far points, and a grazing crossing (or a
//   root just beyond the edge's end) triggers a search for its partner. An inner edge crossed
//   twice with a real excursion in between is refused as too coarse; a shallow one (the curve
//   running nearly along the edge, which happens at any resolution) is accepted.
// - Culling is linear in the edges and cheap per edge: consecutive edge indices are grouped
//   into chunks of 32 (meshes are built and edited in spatially coherent order, so chunks are
//   compact). One pass over the edges gives the chunk boxes; a coarse occupancy grid of the
//   other mesh's chunk boxes over the region where both meshes are rejects most chunks with a
//   few memory reads; a surviving chunk makes one R-tree query with the union of its edges'
//   boxes, and its edges are tested against the faces returned (precomputed boxes), instead of
//   one R-tree query per edge.
// - Cost: the pass over the edges of both meshes is memory bound (about 10 ms per million faces
//   on the machine the benchmarks were first run on); the rest is proportional to the edges near
//   the other mesh.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <future>
#include <limits>
#include <optional>
#include <unordered_map>

#include "geometry/format.h"
#include "ops/internal/intersection_common.h"
#include "ops/surface_newton.h"

namespace shellforge::internal::intersection {

namespace {

constexpr int kChunk = 32;  // consecutive edges per culling box
constexpr int kSagSamples = 512;
constexpr int kMaxContacts = 256;
// A crossing at an angle whose sine is below this may have a second crossing of the same edge
// close by (the curve nearly tangent to the edge): it is looked for explicitly.
constexpr double kNearTangent = 0.25;

// ---------------------------------------------------------------------------------------------
// Closest points (the quick facet test that seeds each Newton solve)

// Closest points of segments p0p1 and q0q1: parameters s (on p) and t (on q); the distance.
double segmentSegment(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1, double& s,
                      double& t) {
    const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
    const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
    if (a <= 0.0 && e <= 0.0) {
        s = t = 0.0;
    } else if (a <= 0.0) {
        s = 0.0;
        t = std::clamp(f / e, 0.0, 1.0);
    } else {
        const double c = d1.dot(r);
        if (e <= 0.0) {
            t = 0.0;
            s = std::clamp(-c / a, 0.0, 1.0);
        } else {
            const double b = d1.dot(d2), denom = a * e - b * b;
            s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
            t = (b * s + f) / e;
            if (t < 0.0) {
                t = 0.0;
                s = std::clamp(-c / a, 0.0, 1.0);
            } else if (t > 1.0) {
                t = 1.0;
                s = std::clamp((b - c) / a, 0.0, 1.0);
            }
        }
    }
    return ((p0 + s * d1) - (q0 + t * d2)).norm();
}

// Distance between segment pq and triangle abc, with the segment parameter and the triangle's
// barycentric coordinates of the closest pair (or of the crossing).
double segmentTriangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c,
                       double& s, Vec3& bary) {
    const Vec3 n = (b - a).cross(c - a);
    const double dp = n.dot(p - a), dq = n.dot(q - a);
    if (n.squaredNorm() > 0.0 && ((dp <= 0.0 && dq >= 0.0) || (dp >= 0.0 && dq <= 0.0)) &&
        dp != dq) {
        const double s0 = dp / (dp - dq);
        const Vec3 x = p + s0 * (q - p);
        Vec3 bx;
        const Vec3 cx = closestPointOnTriangle(x, a, b, c, &bx);
        // Inside up to round-off (which grows for slivers: the Voronoi tests cancel).
        if ((cx - x).norm() <= 1e-9 * ((b - a).norm() + (c - a).norm())) {
            s = s0;
            bary = bx;
            return 0.0;
        }
    }
    double best = std::numeric_limits<double>::infinity();
    Vec3 bb;
    const Vec3 cp = closestPointOnTriangle(p, a, b, c, &bb);
    best = (cp - p).norm();
    s = 0.0;
    bary = bb;
    const Vec3 cq = closestPointOnTriangle(q, a, b, c, &bb);
    if ((cq - q).norm() < best) {
        best = (cq - q).norm();
        s = 1.0;
        bary = bb;
    }
    const Vec3* corner[3] = {&a, &b, &c};
    for (int k = 0; k < 3; ++k) {
        double ss, tt;
        const double d = segmentSegment(p, q, *corner[k], *corner[(k + 1) % 3], ss, tt);
        if (d < best) {
            best = d;
            s = ss;
            bary = Vec3::Zero();
            bary[k] = 1.0 - tt;
            bary[(k + 1) % 3] = tt;
        }
    }
    return best;
}

// ---------------------------------------------------------------------------------------------
// Point location and simplices

struct Location {
    int face = -1;
    FaceFrame frame;
    std::array<double, 3> d{};
};

// The face containing the point with parameters uv, walking from face f across the edge the
// point lies beyond. False if the walk leaves the mesh or does not settle.
bool locate(const Side& s, int f, const Vec2& uv, double tol, Location& out) {
    const TriMesh& m = *s.mesh;
    int previous = -1;
    for (int step = 0; step < 24; ++step) {
        const FH fh = m.face_handle(f);
        out.frame = faceFrame(s, fh, uv);
        if (!faceDistances(out.frame, uv, out.d)) return false;
        int worst = 0;
        for (int k = 1; k < 3; ++k)
            if (out.d[std::size_t(k)] < out.d[std::size_t(worst)]) worst = k;
        if (out.d[std::size_t(worst)] >= -tol) {
            out.face = f;
            return true;
        }
        const HH across = m.opposite_halfedge_handle(out.frame.h[std::size_t((worst + 1) % 3)]);
        const FH g = m.face_handle(across);
        if (!g.is_valid() || m.status(g).deleted() || g.idx() == previous) return false;
        previous = f;
        f = g.idx();
    }
    return false;
}

// The lowest simplex of the located face the point is on, with tolerance tol.
Simplex classify(const Side& s, const Location& loc, double tol) {
    const TriMesh& m = *s.mesh;
    int zeros = 0, zero[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k)
        if (loc.d[std::size_t(k)] <= tol) zero[zeros++] = k;
    if (zeros == 0) return {2, loc.face};
    if (zeros == 1) return {1, m.edge_handle(loc.frame.h[std::size_t((zero[0] + 1) % 3)]).idx()};
    if (zeros == 2) {
        const int k = 3 - zero[0] - zero[1];
        return {0, loc.frame.v[std::size_t(k)].idx()};
    }
    int k = 0;
    for (int j = 1; j < 3; ++j)
        if (loc.d[std::size_t(j)] > loc.d[std::size_t(k)]) k = j;
    return {0, loc.frame.v[std::size_t(k)].idx()};
}

int simplexVertices(const Side& s, const Simplex& x, std::array<int, 3>& v) {
    const TriMesh& m = *s.mesh;
    if (x.dim == 0) {
        v[0] = x.idx;
        return 1;
    }
    if (x.dim == 1) {
        const HH h = m.halfedge_handle(m.edge_handle(x.idx), 0);
        v[0] = m.from_vertex_handle(h).idx();
        v[1] = m.to_vertex_handle(h).idx();
        return 2;
    }
    HH h = m.halfedge_handle(m.face_handle(x.idx));
    for (int k = 0; k < 3; ++k, h = m.next_halfedge_handle(h))
        v[std::size_t(k)] = m.from_vertex_handle(h).idx();
    return 3;
}

// The simplex spanned by the vertices two simplices share (their meet), if any.
std::optional<Simplex> meet(const Side& s, const Simplex& a, const Simplex& b) {
    if (a == b) return a;
    std::array<int, 3> va{}, vb{};
    const int na = simplexVertices(s, a, va), nb = simplexVertices(s, b, vb);
    int common[3], n = 0;
    for (int i = 0; i < na; ++i)
        for (int j = 0; j < nb; ++j)
            if (va[std::size_t(i)] == vb[std::size_t(j)]) common[n++] = va[std::size_t(i)];
    if (n == na) return a;
    if (n == nb) return b;
    if (n == 0) return std::nullopt;
    if (n == 1) return Simplex{0, common[0]};
    const TriMesh& m = *s.mesh;
    const HH h = m.find_halfedge(m.vertex_handle(common[0]), m.vertex_handle(common[1]));
    if (!h.is_valid()) return std::nullopt;
    return Simplex{1, m.edge_handle(h).idx()};
}

// ---------------------------------------------------------------------------------------------
// Culling chunks and sag bounds

// Culling chunks [c0, c1) of a mesh, in one pass over their edges. This is the one part that
// is linear in the whole mesh, so it reads the half-edge and point arrays directly.
void buildChunks(Side& s, std::size_t c0, std::size_t c1) {
    const TriMesh& m = *s.mesh;
    const std::size_t edges = m.n_edges();
    const auto* points = m.points();
    for (std::size_t c = c0; c < c1; ++c) {
        Eigen::Array3d lo = Eigen::Array3d::Constant(std::numeric_limits<double>::infinity()),
                       hi = -lo;
        double maxLen2 = 0.0;
        const std::size_t end = std::min(edges, (c + 1) * kChunk);
        for (std::size_t e = c * kChunk; e < end; ++e) {
            if (m.status(EH(int(e))).deleted()) continue;
            const auto& a =
                points[m.to_vertex_handle(HH(int(2 * e + 1))).idx()];  // from-vertex of h0
            const auto& b = points[m.to_vertex_handle(HH(int(2 * e))).idx()];
            const Eigen::Array3d pa(a[0], a[1], a[2]), pb(b[0], b[1], b[2]);
            lo = lo.min(pa).min(pb);
            hi = hi.max(pa).max(pb);
            maxLen2 = std::max(maxLen2, (pb - pa).matrix().squaredNorm());
        }
        if (!(lo.x() <= hi.x())) continue;
        s.chunkBox[c] = Box3{lo.matrix(), hi.matrix()};
        // An edge's curve bulges off its chord by its sag, below half its length for any arc
        // up to a half turn; 0.75 leaves room for the 1.5 x sag used per edge below.
        s.chunkReach[c] = 0.75 * std::sqrt(maxLen2);
    }
}

// The mesh box, widest reach and mean chunk size, from the chunks.
void summarizeChunks(Side& s) {
    double diagonalSum = 0.0;
    std::size_t live = 0;
    for (std::size_t c = 0; c < s.chunkBox.size(); ++c) {
        if (isEmpty(s.chunkBox[c])) continue;
        s.maxReach = std::max(s.maxReach, s.chunkReach[c]);
        diagonalSum += (s.chunkBox[c].max - s.chunkBox[c].min).norm();
        ++live;
        expand(s.box, s.chunkBox[c]);
    }
    s.meanChunkDiagonal = live > 0 ? diagonalSum / double(live) : 0.0;
}

// Chunks of both meshes, the work split evenly between this thread and a second one when the
// meshes are large (the pass is bound by memory traffic, one thread per mesh would leave the
// smaller mesh's thread idle).
void buildAllChunks(std::array<Side, 2>& sides, bool parallel) {
    std::size_t counts[2];
    for (int k = 0; k < 2; ++k) {
        counts[k] = (sides[std::size_t(k)].mesh->n_edges() + kChunk - 1) / kChunk;
        sides[std::size_t(k)].chunkBox.assign(counts[k], emptyBox());
        sides[std::size_t(k)].chunkReach.assign(counts[k], 0.0);
    }
    // Global chunk g: side 0's chunks first, then side 1's.
    const auto run = [&](std::size_t g0, std::size_t g1) {
        if (g0 < counts[0]) buildChunks(sides[0], g0, std::min(g1, counts[0]));
        if (g1 > counts[0])
            buildChunks(sides[1], std::max(g0, counts[0]) - counts[0], g1 - counts[0]);
    };
    const std::size_t total = counts[0] + counts[1], half = total / 2;
    auto other = std::async(parallel ? std::launch::async : std::launch::deferred,
                            [&] { run(half, total); });
    run(0, half);
    other.get();
    for (Side& s : sides) summarizeChunks(s);
}

// Distance between a face's surface patch and its facet, estimated at the parametric centroid
// and the edge midpoints. The largest deviation of a smooth patch is within a small factor of
// this (4/3 for a quadratic one); callers multiply by 1.5.
double faceSag(const Side& s, int f) {
    const TriMesh& m = *s.mesh;
    const FH fh = m.face_handle(f);
    if (m.status(fh).deleted()) return 0.0;
    const FaceFrame fr = faceFrame(s, fh, s.shell->uv(m.to_vertex_handle(m.halfedge_handle(fh))));
    const Vec2 cuv = (fr.uv[0] + fr.uv[1] + fr.uv[2]) / 3.0;
    double d = (s.surface->point(cuv.x(), cuv.y()) - (fr.p[0] + fr.p[1] + fr.p[2]) / 3.0).norm();
    for (int k = 0; k < 3; ++k) {
        const Vec2 muv = 0.5 * (fr.uv[std::size_t(k)] + fr.uv[std::size_t((k + 1) % 3)]);
        const Vec3 mp = 0.5 * (fr.p[std::size_t(k)] + fr.p[std::size_t((k + 1) % 3)]);
        d = std::max(d, (s.surface->point(muv.x(), muv.y()) - mp).norm());
    }
    return std::isfinite(d) ? d : 0.0;
}

// The largest facet-to-surface deviation over a sample of faces (centroid and edge midpoints),
// doubled: the B-side bulge that the edge boxes and facet tests must allow for.
double estimateSagBound(const Side& s) {
    const std::size_t faces = s.mesh->n_faces();
    if (faces == 0) return 0.0;
    const std::size_t stride = std::max<std::size_t>(1, faces / kSagSamples);
    double worst = 0.0;
    for (std::size_t i = 0; i < faces; i += stride) worst = std::max(worst, faceSag(s, int(i)));
    return 2.0 * worst;
}

// ---------------------------------------------------------------------------------------------
// Stage 1: raw intersection points

struct Hit {
    Vec3 p;
    Vec2 uv[2];    // on A, on B
    Simplex s[2];  // simplex of A, of B
};

// Where the surfaces touch with parallel normals (not a transversal crossing).
struct Contact {
    Vec3 p;
    int edge = -1;  // edge of the side whose edges were solved
    Vec2 uvOther;   // on the other surface
};

// Two roots on one inner edge: the curve leaves a face across that edge and comes back.
struct DoubleCrossing {
    Vec3 p, q;
    Vec2 uvP[2], uvQ[2];  // on A, on B
    Vec3 edgeMid;         // the edge's point half-way between the two roots
    double edgeLength = 0.0;
    int edge = -1;
};

struct DirectionResult {
    std::vector<Hit> hits;
    std::vector<Contact> contacts;
    std::vector<DoubleCrossing> doubles;
    long candidates = 0;
    int singular = 0;
    bool coincident = false;
    Vec3 coincidentAt = Vec3::Zero();
};

std::vector<Box3> faceBoxes(const Side& s, const std::vector<int>& faces) {
    std::vector<Box3> boxes(faces.size());
    const TriMesh& m = *s.mesh;
    for (std::size_t i = 0; i < faces.size(); ++i) {
        const FH f = m.face_handle(faces[i]);
        Box3 b = emptyBox();
        if (!m.status(f).deleted()) {
            HH h = m.halfedge_handle(f);
            for (int k = 0; k < 3; ++k, h = m.next_halfedge_handle(h))
                expand(b, toVec3(m.point(m.to_vertex_handle(h))));
        }
        boxes[i] = b;
    }
    return boxes;
}

Box3 intersection(const Box3& a, const Box3& b) {
    return Box3{a.min.cwiseMax(b.min), a.max.cwiseMin(b.max)};
}

// Which cells of a uniform grid over `region` the chunk boxes of one mesh touch. A chunk of the
// other mesh whose box touches no occupied cell cannot meet this mesh and needs no R-tree query.
// Cells are about one chunk wide, so the test costs a few cell reads per chunk.
class Occupancy {
public:
    Occupancy(const Side& Y, const Box3& region, double cell) : region_(region) {
        const Vec3 extent = region.max - region.min;
        // At most ~2M cells (2 MB): coarser cells only make the test less selective.
        const double volume =
            std::max(extent.x(), cell) * std::max(extent.y(), cell) * std::max(extent.z(), cell);
        cell = std::max(cell, std::cbrt(volume / double(1 << 21)));
        inv_ = 1.0 / cell;
        for (int k = 0; k < 3; ++k)
            n_[std::size_t(k)] = std::max(1, int(std::ceil(extent[k] * inv_)) + 1);
        cells_.assign(std::size_t(n_[0]) * std::size_t(n_[1]) * std::size_t(n_[2]), 0);
        const std::size_t budget = cells_.size() / 8 + 64;
        for (const Box3& b : Y.chunkBox) {
            if (isEmpty(b) || !overlap(b, region_)) continue;
            std::array<int, 3> lo{}, hi{};
            range(b, lo, hi);
            const std::size_t count = std::size_t(hi[0] - lo[0] + 1) *
                                      std::size_t(hi[1] - lo[1] + 1) *
                                      std::size_t(hi[2] - lo[2] + 1);
            if (count > budget) {  // a chunk spread over the whole region (incoherent edge order)
                std::fill(cells_.begin(), cells_.end(), std::uint8_t(1));
                return;
            }
            for (int z = lo[2]; z <= hi[2]; ++z)
                for (int y = lo[1]; y <= hi[1]; ++y)
                    for (int x = lo[0]; x <= hi[0]; ++x) cells_[index(x, y, z)] = 1;
        }
    }
    bool touches(const Box3& b) const {
        if (!overlap(b, region_)) return false;
        std::array<int, 3> lo{}, hi{};
        range(b, lo, hi);
        for (int z = lo[2]; z <= hi[2]; ++z)
            for (int y = lo[1]; y <= hi[1]; ++y)
                for (int x = lo[0]; x <= hi[0]; ++x)
                    if (cells_[index(x, y, z)]) return true;
        return false;
    }

private:
    void range(const Box3& b, std::array<int, 3>& lo, std::array<int, 3>& hi) const {
        for (int k = 0; k < 3; ++k) {
            const double a = (std::max(b.min[k], region_.min[k]) - region_.min[k]) * inv_;
            const double c = (std::min(b.max[k], region_.max[k]) - region_.min[k]) * inv_;
            lo[std::size_t(k)] = std::clamp(int(std::floor(a)), 0, n_[std::size_t(k)] - 1);
            hi[std::size_t(k)] = std::clamp(int(std::floor(c)), 0, n_[std::size_t(k)] - 1);
        }
    }
    std::size_t index(int x, int y, int z) const {
        return (std::size_t(z) * std::size_t(n_[1]) + std::size_t(y)) * std::size_t(n_[0]) +
               std::size_t(x);
    }
    Box3 region_;
    double inv_ = 1.0;
    std::array<int, 3> n_{1, 1, 1};
    std::vector<std::uint8_t> cells_;
};

// Chunks of X that may meet Y.
std::vector<int> cullChunks(const Side& X, const Side& Y, double margin) {
    std::vector<int> work;
    if (isEmpty(X.box) || isEmpty(Y.box)) return work;
    // Only where X (with its widest reach) and Y overlap can anything happen.
    const Box3 region = intersection(inflated(X.box, X.maxReach + margin), Y.box);
    if (isEmpty(region)) return work;
    const Occupancy occupied(Y, region, std::max(Y.meanChunkDiagonal, X.meanChunkDiagonal));
    for (std::size_t c = 0; c < X.chunkBox.size(); ++c) {
        if (isEmpty(X.chunkBox[c])) continue;
        if (occupied.touches(inflated(X.chunkBox[c], X.chunkReach[c] + margin)))
            work.push_back(int(c));
    }
    return work;
}

// Does face f of X lie on surface Y (a 2D patch of overlap)? Its vertices and the surface point
// at its parametric centroid are projected onto Y.
bool faceOnSurface(const Side& X, int f, const Surface& Y, const Vec2& uvStart,
                   const Tolerances& tol) {
    const FaceFrame fr = faceFrame(
        X, X.mesh->face_handle(f),
        X.shell->uv(X.mesh->to_vertex_handle(X.mesh->halfedge_handle(X.mesh->face_handle(f)))));
    const Vec2 c = (fr.uv[0] + fr.uv[1] + fr.uv[2]) / 3.0;
    const Vec3 probes[4] = {fr.p[0], fr.p[1], fr.p[2], X.surface->point(c.x(), c.y())};
    Vec2 start = uvStart;
    for (const Vec3& p : probes) {
        const SurfaceProjection pr = projectOntoSurface(Y, p, start, 0.1 * tol.tol);
        if (pr.status != SolveStatus::Converged || (pr.point - p).norm() > tol.coincident)
            return false;
        start = pr.uv;
    }
    return true;
}

// Do the surfaces overlap at one of the contacts from `first` on? A face of X beside the
// contact's edge that lies on Y says so: sets out.coincident and where (the first such contact).
void checkContacts(const Side& X, const Side& Y, const Tolerances& tol, std::size_t first,
                   DirectionResult& out) {
    const TriMesh& m = *X.mesh;
    for (std::size_t k = first; k < out.contacts.size() && !out.coincident; ++k) {
        const Contact& c = out.contacts[k];
        const EH ce = m.edge_handle(c.edge);
        for (int side = 0; side < 2 && !out.coincident; ++side) {
            const FH f = m.face_handle(m.halfedge_handle(ce, side));
            if (!f.is_valid() || m.status(f).deleted()) continue;
            if (faceOnSurface(X, f.idx(), *Y.surface, c.uvOther, tol)) {
                out.coincident = true;
                out.coincidentAt = c.p;
            }
        }
    }
}

bool inHalf(int half, double t) { return half == 0 ? t <= 0.5 : t >= 0.5; }

// The edges of one mesh (X) against the faces of the other (Y), chunk by chunk: the crossings
// (hits), tangential contacts and double crossings of X's edges.
class EdgeCrossings {
public:
    EdgeCrossings(const std::array<Side, 2>& sides, int x, const Tolerances& tol)
        : m_x(x),
          m_X(sides[std::size_t(x)]),
          m_Y(sides[std::size_t(1 - x)]),
          m_tol(tol),
          m_marginY(m_Y.sagBound + tol.tol) {
        m_edges.reserve(kChunk);
        m_reachOfFace.reserve(4096);
    }

    // Stops early, with what it has, when `abort` is set (by the other direction having found
    // the surfaces coincident); sets it when this direction finds them so.
    DirectionResult run(std::atomic<bool>& abort) {
        const std::vector<int> work = cullChunks(m_X, m_Y, m_marginY);
        for (const int chunk : work) {
            if (abort.load(std::memory_order_relaxed)) break;
            if (!solveChunk(chunk)) {
                abort.store(true, std::memory_order_relaxed);
                return std::move(m_out);
            }
        }
        checkContacts(m_X, m_Y, m_tol, m_checkedContacts, m_out);  // the last few contacts
        return std::move(m_out);
    }

private:
    // A distinct crossing of the current edge (interior of the edge only).
    struct Root {
        double t;
        double crossing;  // sine of the crossing angle
        int face;         // of Y, where it was located
        Hit hit;
    };
    // One edge of the chunk: its ends, (u,v) and box (chord and midpoint on the surface,
    // inflated by the sag and Y's bulge).
    struct EdgeWork {
        int edge;
        VH v0, v1;
        Vec3 p0, p1, mid;
        Vec2 uv0, uv1;
        double len, reach;  // reach: bound of the edge's bulge off its two half-chords, + tol
        Box3 box;           // chord and midpoint, inflated by reach
    };
    // The faces of Y a chunk may meet, their boxes and (computed when first needed) their bulge.
    struct ChunkFaces {
        std::vector<int> faces;
        std::vector<Box3> boxes;
        std::vector<double> reach;  // -1: not known yet
    };
    // The roots solved against one facet, by their edge parameter (a few at most).
    struct SolvedRoots {
        double t[8];
        int count = 0;
    };

    bool solveChunk(int chunk);
    void gatherEdges(int chunk);
    void solveEdge(const EdgeWork& ew, ChunkFaces& chunk);
    void solveNearFacet(const EdgeWork& ew, int face, double margin);
    void solveHalf(const EdgeWork& ew, int half, int face, double tGuess, const Vec2& uvGuess,
                   SolvedRoots& solved);
    bool accept(const EdgeWork& ew, const EdgeSurfaceHit& hit, int startFace);
    void findPartners(const EdgeWork& ew);
    void recordDoubleCrossings(const EdgeWork& ew);

    const int m_x;
    const Side& m_X;
    const Side& m_Y;
    const Tolerances& m_tol;
    const double m_marginY;
    DirectionResult m_out;
    std::size_t m_checkedContacts = 0;
    std::vector<Root> m_roots, m_seeds;  // seeds: grazing roots whose partners are looked for
    std::vector<EdgeWork> m_edges;
    std::unordered_map<int, double> m_reachOfFace;  // face of Y -> 1.5 x its sag
};

// False if the surfaces were found to coincide.
bool EdgeCrossings::solveChunk(int chunk) {
    m_edges.clear();
    // The faces the chunk may meet, from its conservative box (no surface evaluation yet:
    // most chunks that pass the occupancy test meet nothing).
    ChunkFaces faces;
    faces.faces = m_Y.shell->faceIndex().query(
        inflated(m_X.chunkBox[std::size_t(chunk)], m_X.chunkReach[std::size_t(chunk)] + m_marginY));
    if (faces.faces.empty()) return true;
    faces.boxes = faceBoxes(m_Y, faces.faces);
    gatherEdges(chunk);
    // Each face's own bulge off its facet, computed when first needed (the sampled bound
    // only widens the queries).
    faces.reach.assign(faces.faces.size(), -1.0);
    for (const EdgeWork& ew : m_edges) {
        solveEdge(ew, faces);
        // Overlap check as soon as a few contacts are in: coincident meshes would otherwise
        // make every edge a (slow, useless) candidate.
        const std::size_t contacts = m_out.contacts.size();
        if (contacts >= m_checkedContacts + 8 ||
            (contacts > m_checkedContacts && contacts >= std::size_t(kMaxContacts))) {
            checkContacts(m_X, m_Y, m_tol, m_checkedContacts, m_out);
            m_checkedContacts = m_out.contacts.size();
            if (m_out.coincident) return false;
        }
    }
    return true;
}

void EdgeCrossings::gatherEdges(int chunk) {
    const TriMesh& m = *m_X.mesh;
    const std::size_t e0 = std::size_t(chunk) * kChunk;
    const std::size_t e1 = std::min(m.n_edges(), e0 + kChunk);
    for (std::size_t ei = e0; ei < e1; ++ei) {
        const EH eh = m.edge_handle(int(ei));
        if (m.status(eh).deleted()) continue;
        EdgeWork ew;
        ew.edge = int(ei);
        const HH h0 = m.halfedge_handle(eh, 0);
        ew.v0 = m.from_vertex_handle(h0);
        ew.v1 = m.to_vertex_handle(h0);
        ew.p0 = toVec3(m.point(ew.v0));
        ew.p1 = toVec3(m.point(ew.v1));
        ew.len = (ew.p1 - ew.p0).norm();
        if (!(ew.len > m_tol.tol)) continue;
        ew.uv0 = m_X.shell->uv(ew.v0);
        ew.uv1 = m_X.shell->uvNear(ew.v1, ew.uv0);
        fixPoles(m_X, ew.uv0, ew.uv1);
        const Vec2 uvm = 0.5 * (ew.uv0 + ew.uv1);
        ew.mid = m_X.surface->point(uvm.x(), uvm.y());
        if (!ew.mid.allFinite()) continue;
        const double sag = (ew.mid - 0.5 * (ew.p0 + ew.p1)).norm();
        ew.reach = 1.5 * sag + m_tol.tol;
        Box3 box = emptyBox();
        expand(box, ew.p0);
        expand(box, ew.p1);
        expand(box, ew.mid);
        ew.box = inflated(box, ew.reach);
        m_edges.push_back(ew);
    }
}

// One edge against the chunk's faces whose boxes (with both bulges) meet its box.
void EdgeCrossings::solveEdge(const EdgeWork& ew, ChunkFaces& chunk) {
    const TriMesh& my = *m_Y.mesh;
    m_roots.clear();
    m_seeds.clear();
    const Box3 wide = inflated(ew.box, m_Y.sagBound);
    for (std::size_t i = 0; i < chunk.faces.size(); ++i) {
        if (!overlap(wide, chunk.boxes[i])) continue;
        if (chunk.reach[i] < 0.0) {
            // Neighbouring chunks meet the same faces: their bulge is computed once.
            auto [it, fresh] = m_reachOfFace.try_emplace(chunk.faces[i], 0.0);
            if (fresh) it->second = 1.5 * faceSag(m_Y, chunk.faces[i]);
            chunk.reach[i] = it->second;
        }
        if (!overlap(ew.box, inflated(chunk.boxes[i], chunk.reach[i]))) continue;
        if (my.status(my.face_handle(chunk.faces[i])).deleted()) continue;
        ++m_out.candidates;
        solveNearFacet(ew, chunk.faces[i], ew.reach + chunk.reach[i]);
    }
    findPartners(ew);
    recordDoubleCrossings(ew);
}

// The edge as two chords through its midpoint against the flat facet of `face`; one solve per
// half that comes within `margin`, the nearer first: an edge whose curve bulges across the
// other surface crosses it twice within one face, once on each half, and the second root must
// not be lost.
void EdgeCrossings::solveNearFacet(const EdgeWork& ew, int face, double margin) {
    const TriMesh& my = *m_Y.mesh;
    const FH fh = my.face_handle(face);
    const FaceFrame fr =
        faceFrame(m_Y, fh, m_Y.shell->uv(my.from_vertex_handle(my.halfedge_handle(fh))));
    double s0, s1;
    Vec3 b0, b1;
    const double d0 = segmentTriangle(ew.p0, ew.mid, fr.p[0], fr.p[1], fr.p[2], s0, b0);
    const double d1 = segmentTriangle(ew.mid, ew.p1, fr.p[0], fr.p[1], fr.p[2], s1, b1);
    if (std::min(d0, d1) > margin) return;
    const int firstHalf = d0 <= d1 ? 0 : 1;
    SolvedRoots solved;
    for (int pass = 0; pass < 2; ++pass) {
        const int half = pass == 0 ? firstHalf : 1 - firstHalf;
        if ((half == 0 ? d0 : d1) > margin) continue;
        bool covered = false;
        for (int k = 0; k < solved.count; ++k) covered |= inHalf(half, solved.t[k]);
        if (covered) continue;
        const double tGuess = half == 0 ? 0.5 * s0 : 0.5 + 0.5 * s1;
        const Vec3& bg = half == 0 ? b0 : b1;
        const Vec2 uvGuess = bg[0] * fr.uv[0] + bg[1] * fr.uv[1] + bg[2] * fr.uv[2];
        solveHalf(ew, half, face, tGuess, uvGuess, solved);
    }
}

// A solve from the guess; one that lands outside its half (in the other half or beyond the
// edge) went to the wrong one of two roots: the half is tried again from its far points,
// projected onto Y.
void EdgeCrossings::solveHalf(const EdgeWork& ew, int half, int face, double tGuess,
                              const Vec2& uvGuess, SolvedRoots& solved) {
    const Surface& X = *m_X.surface;
    const Surface& Y = *m_Y.surface;
    EdgeSurfaceHit hit = solveEdgeSurface(X, ew.uv0, ew.uv1, Y, uvGuess, tGuess, m_tol.tol);
    for (int retry = 0;; ++retry) {
        if (hit.status == SolveStatus::Converged) {
            if (solved.count < 8) solved.t[solved.count++] = hit.t;
            accept(ew, hit, face);
            if (inHalf(half, hit.t)) break;
        } else if (hit.status == SolveStatus::Singular) {
            ++m_out.singular;
        }
        if (retry == 2) break;
        const double tStart = half == 0 ? (retry == 0 ? 0.0 : 0.25) : (retry == 0 ? 1.0 : 0.75);
        const Vec2 uvs = ew.uv0 + tStart * (ew.uv1 - ew.uv0);
        const SurfaceProjection pr =
            projectOntoSurface(Y, X.point(uvs.x(), uvs.y()), uvGuess, m_tol.tol);
        hit = solveEdgeSurface(X, ew.uv0, ew.uv1, Y, pr.uv, tStart, m_tol.tol);
        bool known = false;
        for (int k = 0; k < solved.count; ++k)
            known |= std::abs(solved.t[k] - hit.t) * ew.len <= m_tol.merge;
        if (known && hit.status == SolveStatus::Converged) break;
    }
}

// A converged solve: on the edge, located in Y, classified; false if it is not a crossing
// (beyond the edge's ends, outside Y's mesh, tangential).
bool EdgeCrossings::accept(const EdgeWork& ew, const EdgeSurfaceHit& hit, int startFace) {
    const double len = ew.len;
    const double tTol = m_tol.snap / len;
    if (hit.t < -tTol || hit.t > 1.0 + tTol) {
        // A root just beyond the edge's end, found from a face this edge passes close to: the
        // curve crosses the edge's extension there and may well cross the edge itself close by
        // (the solve went to the wrong one of the two).
        bool seen = false;
        for (const Root& r : m_seeds) seen |= std::abs(r.t - hit.t) * len <= m_tol.merge;
        if (!seen && hit.t > -1.0 && hit.t < 2.0 && m_seeds.size() < 4) {
            Root seed{hit.t, 0.0, startFace, Hit{}};
            seed.hit.p = hit.point;
            seed.hit.uv[1 - m_x] = hit.uvB;
            m_seeds.push_back(seed);
        }
        return false;
    }
    Location loc;
    if (!locate(m_Y, startFace, hit.uvB, m_tol.snap, loc)) return false;
    const double t = std::clamp(hit.t, 0.0, 1.0);
    const Vec2 uvX = ew.uv0 + t * (ew.uv1 - ew.uv0);
    const Vec3 nX = m_X.surface->normal(uvX.x(), uvX.y());
    const Vec3 nY = m_Y.surface->normal(hit.uvB.x(), hit.uvB.y());
    if (nX.cross(nY).norm() < m_tol.parallel) {
        if (m_out.contacts.size() < std::size_t(kMaxContacts))
            m_out.contacts.push_back({hit.point, ew.edge, hit.uvB});
        return false;
    }
    Simplex sx;
    if (t * len <= m_tol.snap)
        sx = {0, ew.v0.idx()};
    else if ((1.0 - t) * len <= m_tol.snap)
        sx = {0, ew.v1.idx()};
    else
        sx = {1, ew.edge};
    double crossing = 1.0;  // sine of the angle between the edge and Y
    if (sx.dim == 1) {
        Vec3 su, sv;
        m_X.surface->derivatives(uvX.x(), uvX.y(), su, sv);
        const Vec3 tangent = su * (ew.uv1 - ew.uv0).x() + sv * (ew.uv1 - ew.uv0).y();
        const double tn = tangent.norm();
        // The edge runs along the curve (lies in the other surface) or touches it (tangent, a
        // double root): it is not crossed here. The curve's points there are the other mesh's
        // crossings and this edge's end vertices.
        if (!(tn > 0.0) || std::abs(tangent.dot(nY)) < m_tol.edgeTangent * tn) return false;
        crossing = std::abs(tangent.dot(nY)) / tn;
    }
    Hit rec;
    rec.p = hit.point;
    rec.uv[m_x] = uvX;
    rec.uv[1 - m_x] = hit.uvB;
    rec.s[m_x] = sx;
    rec.s[1 - m_x] = classify(m_Y, loc, m_tol.snap);
    m_out.hits.push_back(rec);
    if (sx.dim == 1) {
        bool known = false;
        for (const Root& r : m_roots) known |= std::abs(r.t - t) * len <= m_tol.merge;
        if (!known) m_roots.push_back({t, crossing, loc.face, rec});
    }
    return true;
}

// A crossing at a small angle means the curve runs nearly along the edge and may cross it
// again close by, on the same side of the facet, where every start above converges to the
// first root. Look for that partner from starts on both sides: each start is projected onto Y
// so that the solve is a Newton on the edge's distance to Y, which from beyond the partner
// converges to the partner.
void EdgeCrossings::findPartners(const EdgeWork& ew) {
    for (const Root& r : m_roots)
        if (r.crossing <= kNearTangent) m_seeds.push_back(r);
    for (std::size_t k = 0; k < m_seeds.size(); ++k) {
        const Root seed = m_seeds[k];  // a copy: accept() may add seeds
        // Starts at fractions of the way to each end of the edge, the end itself included.
        for (const double f : {0.15, 0.5, 1.0, -0.15, -0.5, -1.0}) {
            const double tg = f > 0.0 ? seed.t + f * (1.0 - seed.t) : seed.t + f * seed.t;
            if (tg < 0.0 || tg > 1.0) continue;
            const Vec2 uvg = ew.uv0 + tg * (ew.uv1 - ew.uv0);
            const SurfaceProjection pr =
                projectOntoSurface(*m_Y.surface, m_X.surface->point(uvg.x(), uvg.y()),
                                   seed.hit.uv[1 - m_x], m_tol.tol);
            const EdgeSurfaceHit hit =
                solveEdgeSurface(*m_X.surface, ew.uv0, ew.uv1, *m_Y.surface, pr.uv, tg, m_tol.tol);
            if (hit.status != SolveStatus::Converged) continue;
            bool known = false;
            for (const Root& r : m_roots) known |= std::abs(r.t - hit.t) * ew.len <= m_tol.merge;
            if (!known) accept(ew, hit, seed.face);
        }
    }
}

// Twice across an inner edge: judged later by how far the curve goes beyond the edge between
// two consecutive crossings. A boundary or trimming edge may be crossed any number of times
// (it is split at each crossing).
void EdgeCrossings::recordDoubleCrossings(const EdgeWork& ew) {
    if (m_roots.size() <= 1 || flaggedEdge(m_X, ew.edge)) return;
    std::sort(m_roots.begin(), m_roots.end(),
              [](const Root& a, const Root& b) { return a.t < b.t; });
    for (std::size_t k = 0; k + 1 < m_roots.size(); ++k) {
        const double tm = 0.5 * (m_roots[k].t + m_roots[k + 1].t);
        const Vec2 uvm = ew.uv0 + tm * (ew.uv1 - ew.uv0);
        DoubleCrossing d;
        d.p = m_roots[k].hit.p;
        d.q = m_roots[k + 1].hit.p;
        for (int side = 0; side < 2; ++side) {
            d.uvP[side] = m_roots[k].hit.uv[side];
            d.uvQ[side] = m_roots[k + 1].hit.uv[side];
        }
        d.edgeMid = m_X.surface->point(uvm.x(), uvm.y());
        d.edgeLength = ew.len;
        d.edge = ew.edge;
        m_out.doubles.push_back(d);
    }
}

// ---------------------------------------------------------------------------------------------
// Canonical points

struct CellKey {
    std::int64_t x, y, z;
    bool operator==(const CellKey&) const = default;
};
struct CellHash {
    std::size_t operator()(const CellKey& k) const {
        return std::size_t(k.x * 73856093LL ^ k.y * 19349663LL ^ k.z * 83492791LL);
    }
};

std::vector<Point> mergeHits(const std::array<Side, 2>& sides, const std::vector<Hit>& hits,
                             const Tolerances& tol) {
    std::vector<Point> points;
    std::unordered_map<CellKey, std::vector<int>, CellHash> grid;
    const double cell = 2.0 * tol.merge;
    const auto keyOf = [&](const Vec3& p) {
        return CellKey{std::int64_t(std::floor(p.x() / cell)),
                       std::int64_t(std::floor(p.y() / cell)),
                       std::int64_t(std::floor(p.z() / cell))};
    };
    for (const Hit& h : hits) {
        const CellKey k = keyOf(h.p);
        int found = -1;
        Simplex merged[2];
        for (std::int64_t dx = -1; dx <= 1 && found < 0; ++dx)
            for (std::int64_t dy = -1; dy <= 1 && found < 0; ++dy)
                for (std::int64_t dz = -1; dz <= 1 && found < 0; ++dz) {
                    const auto it = grid.find(CellKey{k.x + dx, k.y + dy, k.z + dz});
                    if (it == grid.end()) continue;
                    for (int id : it->second) {
                        const Point& q = points[std::size_t(id)];
                        if ((q.p - h.p).norm() > tol.merge) continue;
                        const auto ma = meet(sides[0], q.s[0], h.s[0]);
                        const auto mb = meet(sides[1], q.s[1], h.s[1]);
                        if (!ma || !mb) continue;
                        merged[0] = *ma;
                        merged[1] = *mb;
                        found = id;
                        break;
                    }
                }
        if (found >= 0) {
            points[std::size_t(found)].s[0] = merged[0];
            points[std::size_t(found)].s[1] = merged[1];
            continue;
        }
        Point p;
        p.p = h.p;
        p.uv[0] = h.uv[0];
        p.uv[1] = h.uv[1];
        p.s[0] = h.s[0];
        p.s[1] = h.s[1];
        grid[k].push_back(int(points.size()));
        points.push_back(p);
    }
    return points;
}

// Too coarse: an edge crossed twice by the curve, which goes a real way beyond the edge in
// between (the curve point half-way between the crossings, relaxed onto both surfaces, is far
// from the edge). A shallow excursion - the curve running nearly along the edge, which happens
// at any resolution where the curve is tangent to an edge direction - is fine: the face pairs
// join it as one run.
void findDeepDoubleCrossings(const std::array<Side, 2>& sides, const Tolerances& tol,
                             const DirectionResult& d, int side, const std::string& both,
                             std::array<std::vector<int>, 2>& edges, std::string& firstMessage) {
    const Surface& a = *sides[0].surface;
    const Surface& b = *sides[1].surface;
    for (const DoubleCrossing& c : d.doubles) {
        const double gap = (c.q - c.p).norm();
        const SurfaceSurfacePoint mid =
            relaxOntoBoth(a, 0.5 * (c.uvP[0] + unwrapNear(c.uvQ[0], c.uvP[0], sides[0].periods)), b,
                          0.5 * (c.uvP[1] + unwrapNear(c.uvQ[1], c.uvP[1], sides[1].periods)),
                          0.5 * (c.p + c.q), c.q - c.p, tol.tol);
        const double depth =
            mid.status == SolveStatus::Converged ? (mid.point - c.edgeMid).norm() : gap;
        if (depth <= kShallow * gap + 4.0 * tol.snap) continue;
        edges[std::size_t(side)].push_back(c.edge);
        if (!firstMessage.empty()) continue;
        const Side& s = sides[std::size_t(side)];
        const int factor =
            int(std::ceil(std::min(1e6, 2.0 * c.edgeLength / std::max(gap, tol.tol))));
        firstMessage = both + ": the mesh of \"" + s.name +
                       "\" is too coarse for the curve: one of its edges (length " +
                       formatNumber(c.edgeLength, 3) + ") is crossed twice, " +
                       formatNumber(gap, 3) + " apart, near " + formatPoint(c.p, 6) +
                       "; use about " + std::to_string(std::max(2, factor)) +
                       " times more segments there";
    }
}

}  // namespace

void prepareSides(std::array<Side, 2>& sides, bool parallel) {
    buildAllChunks(sides, parallel);
    for (Side& s : sides) s.sagBound = estimateSagBound(s);
}

RawIntersection findIntersectionPoints(const std::array<Side, 2>& sides, const Tolerances& tol,
                                       bool parallel) {
    std::atomic<bool> abort{false};
    DirectionResult ab, ba;
    {
        auto other = std::async(parallel ? std::launch::async : std::launch::deferred,
                                [&] { return EdgeCrossings(sides, 1, tol).run(abort); });
        ab = EdgeCrossings(sides, 0, tol).run(abort);
        ba = other.get();
    }
    RawIntersection raw;
    raw.candidates = ab.candidates + ba.candidates;
    const std::string both = "surfaces \"" + sides[0].name + "\" and \"" + sides[1].name + "\"";
    if (ab.coincident || ba.coincident) {
        throw IntersectionError(both + " coincide (overlap over an area, parallel normals) near " +
                                formatPoint(ab.coincident ? ab.coincidentAt : ba.coincidentAt, 6) +
                                ": they cannot be intersected; move one of them off the other, or "
                                "remove one (two sheets on one place are one plate)");
    }
    {
        std::array<std::vector<int>, 2> edges;
        std::string message;
        findDeepDoubleCrossings(sides, tol, ab, 0, both, edges, message);
        findDeepDoubleCrossings(sides, tol, ba, 1, both, edges, message);
        if (!message.empty()) throw CoarseMeshError(message, std::move(edges), {});
    }
    std::vector<Hit> hits = std::move(ab.hits);
    hits.insert(hits.end(), ba.hits.begin(), ba.hits.end());
    raw.points = mergeHits(sides, hits, tol);
    if (!ab.contacts.empty())
        raw.firstContact = ab.contacts.front().p;
    else if (!ba.contacts.empty())
        raw.firstContact = ba.contacts.front().p;
    return raw;
}

}  // namespace shellforge::internal::intersection
