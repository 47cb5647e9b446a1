// imprintMeshes: the first stage of the faceted Booleans (seeds/002: imprint and glue).
//
//   1. Validate, and give both meshes one point table: b's points exactly equal to a point of a
//      take that point's index (exact comparison, no tolerance).
//   2. Candidate pairs: a packed R-tree of b's triangle boxes (only those meeting the overlap
//      of the two meshes' boxes) queried with each such triangle of a.
//   3. Each pair is intersected exactly (boolean_pair.h). Every intersection point gets a
//      symbolic key from the smallest features of both meshes that hold it (a vertex; an edge of
//      a and an edge of b; an edge of one and a face of the other), so the same point found
//      from different pairs, on either side, is one index. Its coordinates are constructed once.
//   4. Points on triangle edges are kept per edge (shared by the triangles on both sides of the
//      edge), points inside a triangle and the segments through it per triangle.
//   5. Each split triangle is re-triangulated in its own plane (projection dropping the
//      dominant normal coordinate) by triangulateDomain, its boundary split at the edge points
//      and the segments as constraints.
#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <boost/iterator/function_output_iterator.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <future>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "geometry/predicates.h"
#include "geometry/stopwatch.h"
#include "mesh/constrained_triangulation.h"
#include "ops/internal/boolean_pair.h"
#include "ops/internal/boolean_stages.h"
#include "ops/mesh_boolean.h"

namespace shellforge {
namespace {

using namespace boolean_internal;
namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using BgPoint = bg::model::point<double, 3, bg::cs::cartesian>;
using BgBox = bg::model::box<BgPoint>;
using Entry = std::pair<BgBox, int>;

std::string describePoint(const Vec3& p) {
    std::ostringstream s;
    s.precision(17);
    s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
    return s.str();
}

void validate(const FacetMesh& m, const char* name) {
    for (std::size_t i = 0; i < m.points.size(); ++i)
        if (!m.points[i].allFinite())
            throw BooleanError(std::string("mesh ") + name + ": point " + std::to_string(i) +
                               " has a non-finite coordinate " + describePoint(m.points[i]));
    const long long n = static_cast<long long>(m.points.size());
    for (std::size_t t = 0; t < m.triangles.size(); ++t)
        for (int v : m.triangles[t])
            if (v < 0 || v >= n)
                throw BooleanError(std::string("mesh ") + name + ": triangle " + std::to_string(t) +
                                   " uses point " + std::to_string(v) +
                                   ", out of range (the mesh has " + std::to_string(n) +
                                   " points)");
}

struct Box {
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
    Vec3 hi = Vec3::Constant(-std::numeric_limits<double>::infinity());
    void add(const Vec3& p) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    bool meets(const Box& o) const {
        return (lo.array() <= o.hi.array()).all() && (o.lo.array() <= hi.array()).all();
    }
};

Box triangleBox(const std::vector<Vec3>& pts, const std::array<int, 3>& t) {
    Box b;
    for (int v : t) b.add(pts[std::size_t(v)]);
    return b;
}

std::uint64_t edgeKey(int u, int v) {
    if (u > v) std::swap(u, v);
    return (std::uint64_t(std::uint32_t(u)) << 32) | std::uint32_t(v);
}

enum KeyKind : std::int32_t { kVertex, kEdgeAFaceB, kEdgeBFaceA, kEdgeEdge };
struct PointKey {
    std::int32_t w[5];
    bool operator==(const PointKey& o) const { return std::memcmp(w, o.w, sizeof w) == 0; }
};
struct PointKeyHash {
    std::size_t operator()(const PointKey& k) const {
        std::uint64_t h = 1469598103934665603ull;
        for (std::int32_t x : k.w) h = (h ^ std::uint32_t(x)) * 1099511628211ull;
        return std::size_t(h ^ (h >> 29));
    }
};
struct CoordKey {
    double x, y, z;
    bool operator==(const CoordKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct CoordKeyHash {
    std::size_t operator()(const CoordKey& k) const {
        std::uint64_t a, b, c;
        std::memcpy(&a, &k.x, 8);
        std::memcpy(&b, &k.y, 8);
        std::memcpy(&c, &k.z, 8);
        std::uint64_t h =
            a * 0x9E3779B97F4A7C15ull ^ (b + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full ^ c;
        return std::size_t(h ^ (h >> 31));
    }
};

// A triangle of one side: its global point ids and coordinates.
struct Tri {
    std::array<int, 3> id;
    std::array<Vec3, 3> p;
};

// Points of b and a that lie in one closed coplanar triangle of the other side, for telling
// which sub-triangles are coincident with it (all three corners in the set).
struct CoplanarRecord {
    std::vector<int> points;  // sorted
    bool same = false;
};

struct TriangleWork {
    std::vector<int> interior;
    std::vector<std::array<int, 2>> constraints;
    std::vector<int> coplanar;  // CoplanarRecord indices
};

class Imprinter {
public:
    Imprinter(const FacetMesh& a, const FacetMesh& b) : m_mesh{&a, &b} {}
    // `given`: candidate pairs found by the caller (null: found here).
    ImprintedPair run(const std::vector<std::pair<int, int>>* given = nullptr,
                      std::vector<int>* weldB = nullptr);

private:
    Tri tri(int side, int t) const {
        const auto& src = m_mesh[side]->triangles[std::size_t(t)];
        Tri out;
        for (int k = 0; k < 3; ++k) {
            out.id[std::size_t(k)] = globalId(side, src[std::size_t(k)]);
            out.p[std::size_t(k)] = m_points[std::size_t(out.id[std::size_t(k)])];
        }
        return out;
    }
    int globalId(int side, int v) const { return side == 0 ? v : m_idB[std::size_t(v)]; }
    void buildPointTable(const std::vector<std::pair<int, int>>& pairs);
    std::vector<std::pair<int, int>> candidatePairs(const Box& boxA, const Box& boxB);
    void processPair(int ta, int tb);
    void coplanarPair(int ta, const Tri& A, int tb, const Tri& B);
    int pointId(int ta, const Tri& A, int tb, const Tri& B, const PairPoint& pp);
    TriangleWork& work(int side, int t);
    void registerPoint(int side, int t, const Tri& T, Feature f, int id);
    void addSegment(int side, int t, int p, Feature fp, int q, Feature fq);
    void sortEdgePoints();
    void retriangulate(int side, int t, const TriangleWork& w, std::vector<std::array<int, 3>>& out,
                       std::vector<int>& source, std::vector<Coincidence>& coincident) const;
    // Const: the two sides are assembled side by side (run()).
    void assemble(int side, FacetMesh& out, std::vector<int>& source,
                  std::vector<Coincidence>& coincident) const;
    int countCurves() const;

    const FacetMesh* m_mesh[2];
    std::vector<Vec3> m_points;
    std::vector<int> m_idB;
    std::unordered_map<PointKey, int, PointKeyHash> m_keys;
    std::unordered_map<std::uint64_t, std::vector<int>> m_edgePoints;
    std::vector<int> m_workIndex[2];  // per input triangle: index into m_work, or -1
    std::vector<TriangleWork> m_work[2];
    std::vector<std::array<int, 2>> m_curve;
    std::vector<CoplanarRecord> m_records;
    long long m_intersecting = 0;
};

void Imprinter::buildPointTable(const std::vector<std::pair<int, int>>& pairs) {
    const auto& pa = m_mesh[0]->points;
    const auto& pb = m_mesh[1]->points;
    m_points.reserve(pa.size() + pb.size() + 1024);
    m_points = pa;
    m_points.insert(m_points.end(), pb.begin(), pb.end());
    m_idB.resize(pb.size());
    std::iota(m_idB.begin(), m_idB.end(), int(pa.size()));
    // Only corners of candidate pairs can coincide (their boxes meet). +0.0 turns -0 into +0.
    // Marks, not a sort: each corner once and in increasing order, in time linear in the pairs.
    std::vector<std::uint8_t> markA(pa.size(), 0), markB(pb.size(), 0);
    for (const auto& [ta, tb] : pairs) {
        for (int v : m_mesh[0]->triangles[std::size_t(ta)]) markA[std::size_t(v)] = 1;
        for (int v : m_mesh[1]->triangles[std::size_t(tb)]) markB[std::size_t(v)] = 1;
    }
    std::vector<int> cornersA, cornersB;
    for (std::size_t i = 0; i < markA.size(); ++i)
        if (markA[i]) cornersA.push_back(int(i));
    for (std::size_t j = 0; j < markB.size(); ++j)
        if (markB[j]) cornersB.push_back(int(j));
    std::unordered_map<CoordKey, int, CoordKeyHash> index;
    index.reserve(cornersA.size());
    for (int i : cornersA) {
        const Vec3& p = pa[std::size_t(i)];
        index.emplace(CoordKey{p.x() + 0.0, p.y() + 0.0, p.z() + 0.0}, i);
    }
    for (int j : cornersB) {
        const Vec3& p = pb[std::size_t(j)];
        auto it = index.find(CoordKey{p.x() + 0.0, p.y() + 0.0, p.z() + 0.0});
        if (it != index.end()) m_idB[std::size_t(j)] = it->second;
    }
}

// A coarse occupancy grid over the overlap of the two boxes: a triangle of one mesh can only
// meet the other mesh if its box covers a cell that a box of the other covers. Cells are found
// by the same monotone rounding on both sides, so two boxes that meet share a cell.
class OccupancyGrid {
public:
    OccupancyGrid(const Box& region, std::size_t faces) : m_lo(region.lo) {
        const Vec3 extent = (region.hi - region.lo).cwiseMax(Vec3::Constant(1e-300));
        const double target = std::clamp(std::cbrt(double(faces)), 4.0, 160.0);
        m_cell = extent.maxCoeff() / target;
        for (int k = 0; k < 3; ++k)
            m_n[k] = std::max(1, std::min(int(target) + 1, int(extent[k] / m_cell) + 1));
        m_bits.assign(std::size_t(m_n[0]) * std::size_t(m_n[1]) * std::size_t(m_n[2]), 0);
    }
    // Cell range of box b clamped to the grid; false when b misses the region.
    bool range(const Box& b, const Box& region, std::array<int, 3>& lo,
               std::array<int, 3>& hi) const {
        if (!b.meets(region)) return false;
        for (int k = 0; k < 3; ++k) {
            lo[std::size_t(k)] = cellOf(std::max(b.lo[k], region.lo[k]), k);
            hi[std::size_t(k)] = cellOf(std::min(b.hi[k], region.hi[k]), k);
        }
        return true;
    }
    template <class F>
    bool forCells(const std::array<int, 3>& lo, const std::array<int, 3>& hi, F&& f) {
        for (int z = lo[2]; z <= hi[2]; ++z)
            for (int y = lo[1]; y <= hi[1]; ++y)
                for (int x = lo[0]; x <= hi[0]; ++x)
                    if (f(m_bits[(std::size_t(z) * std::size_t(m_n[1]) + std::size_t(y)) *
                                     std::size_t(m_n[0]) +
                                 std::size_t(x)]))
                        return true;
        return false;
    }

private:
    int cellOf(double x, int k) const {
        return std::clamp(int(std::floor((x - m_lo[k]) / m_cell)), 0, m_n[k] - 1);
    }
    Vec3 m_lo;
    double m_cell = 1.0;
    int m_n[3] = {1, 1, 1};
    std::vector<std::uint8_t> m_bits;
};

std::vector<std::pair<int, int>> Imprinter::candidatePairs(const Box& boxA, const Box& boxB) {
    std::vector<std::pair<int, int>> pairs;
    if (!boxA.meets(boxB)) return pairs;
    Box overlap;
    overlap.lo = boxA.lo.cwiseMax(boxB.lo);
    overlap.hi = boxA.hi.cwiseMin(boxB.hi);
    const auto& ta = m_mesh[0]->triangles;
    const auto& tb = m_mesh[1]->triangles;
    // Cells covered by b, then a's triangles on such cells (marking theirs), then b's triangles
    // on cells of those: only triangles near the other surface reach the R-tree.
    OccupancyGrid gridB(overlap, ta.size() + tb.size()), gridA(overlap, ta.size() + tb.size());
    std::array<int, 3> lo, hi;
    for (const auto& t : tb)
        if (gridB.range(triangleBox(m_mesh[1]->points, t), overlap, lo, hi))
            gridB.forCells(lo, hi, [](std::uint8_t& c) {
                c = 1;
                return false;
            });
    std::vector<int> nearA;
    std::vector<Box> boxesA;
    for (std::size_t t = 0; t < ta.size(); ++t) {
        const Box b = triangleBox(m_mesh[0]->points, ta[t]);
        if (!gridB.range(b, overlap, lo, hi) ||
            !gridB.forCells(lo, hi, [](std::uint8_t& c) { return c != 0; }))
            continue;
        gridA.forCells(lo, hi, [](std::uint8_t& c) {
            c = 1;
            return false;
        });
        nearA.push_back(int(t));
        boxesA.push_back(b);
    }
    auto bgBox = [](const Box& b) {
        return BgBox(BgPoint(b.lo.x(), b.lo.y(), b.lo.z()), BgPoint(b.hi.x(), b.hi.y(), b.hi.z()));
    };
    std::vector<Entry> entries;
    for (std::size_t t = 0; t < tb.size(); ++t) {
        const Box b = triangleBox(m_mesh[1]->points, tb[t]);
        if (!gridA.range(b, overlap, lo, hi) ||
            !gridA.forCells(lo, hi, [](std::uint8_t& c) { return c != 0; }))
            continue;
        entries.emplace_back(bgBox(b), int(t));
    }
    if (entries.empty()) return pairs;
    const bgi::rtree<Entry, bgi::rstar<16, 4>> tree(entries.begin(), entries.end());  // packing
    for (std::size_t i = 0; i < nearA.size(); ++i) {
        const int t = nearA[i];
        tree.query(bgi::intersects(bgBox(boxesA[i])),
                   boost::make_function_output_iterator(
                       [&](const Entry& e) { pairs.emplace_back(t, e.second); }));
    }
    return pairs;
}

TriangleWork& Imprinter::work(int side, int t) {
    int& slot = m_workIndex[side][std::size_t(t)];
    if (slot < 0) {
        slot = int(m_work[side].size());
        m_work[side].emplace_back();
    }
    return m_work[side][std::size_t(slot)];
}

void Imprinter::registerPoint(int side, int t, const Tri& T, Feature f, int id) {
    if (f.kind == Feature::Edge) {
        const int k = f.index;
        m_edgePoints[edgeKey(T.id[std::size_t(k)], T.id[std::size_t((k + 1) % 3)])].push_back(id);
        work(side, t);
    } else if (f.kind == Feature::Face) {
        work(side, t).interior.push_back(id);
    }
}

void Imprinter::addSegment(int side, int t, int p, Feature fp, int q, Feature fq) {
    if (p == q || onCommonEdge(fp, fq))
        return;  // on the triangle's boundary: split, not constrained
    work(side, t).constraints.push_back({std::min(p, q), std::max(p, q)});
}

int Imprinter::pointId(int ta, const Tri& A, int tb, const Tri& B, const PairPoint& pp) {
    const Feature fa = pp.onA, fb = pp.onB;
    if (fa.kind == Feature::Vertex) return A.id[std::size_t(fa.index)];
    if (fb.kind == Feature::Vertex) return B.id[std::size_t(fb.index)];
    PointKey key{};
    auto edgeEnds = [](const Tri& T, int k, int& u, int& v) {
        u = T.id[std::size_t(k)];
        v = T.id[std::size_t((k + 1) % 3)];
        if (u > v) std::swap(u, v);
    };
    int au = 0, av = 0, bu = 0, bv = 0;
    if (fa.kind == Feature::Edge) edgeEnds(A, fa.index, au, av);
    if (fb.kind == Feature::Edge) edgeEnds(B, fb.index, bu, bv);
    if (fa.kind == Feature::Edge && fb.kind == Feature::Edge)
        key = PointKey{{kEdgeEdge, au, av, bu, bv}};
    else if (fa.kind == Feature::Edge && fb.kind == Feature::Face)
        key = PointKey{{kEdgeAFaceB, au, av, tb, 0}};
    else if (fb.kind == Feature::Edge && fa.kind == Feature::Face)
        key = PointKey{{kEdgeBFaceA, bu, bv, ta, 0}};
    else
        throw std::logic_error("mesh boolean: an intersection point inside both triangles");
    auto [it, inserted] = m_keys.emplace(key, int(m_points.size()));
    if (inserted) {
        const Vec3& pau = m_points[std::size_t(au)];
        const Vec3& pav = m_points[std::size_t(av)];
        const Vec3& pbu = m_points[std::size_t(bu)];
        const Vec3& pbv = m_points[std::size_t(bv)];
        const PrecisePoint precise = key.w[0] == kEdgeEdge
                                         ? edgeEdgePoint(pau, pav, pbu, pbv, A.p, B.p)
                                     : key.w[0] == kEdgeAFaceB ? edgePlanePoint(pau, pav, B.p)
                                                               : edgePlanePoint(pbu, pbv, A.p);
        m_points.push_back(rounded(precise));
    }
    return it->second;
}

bool allStrict(const std::array<int, 3>& s) {
    return (s[0] > 0 && s[1] > 0 && s[2] > 0) || (s[0] < 0 && s[1] < 0 && s[2] < 0);
}

void Imprinter::processPair(int ta, int tb) {
    const Tri A = tri(0, ta), B = tri(1, tb);
    std::array<int, 3> sa, sb;
    for (int i = 0; i < 3; ++i)
        sa[std::size_t(i)] = orient3d(B.p[0], B.p[1], B.p[2], A.p[std::size_t(i)]);
    if (allStrict(sa)) return;
    for (int i = 0; i < 3; ++i)
        sb[std::size_t(i)] = orient3d(A.p[0], A.p[1], A.p[2], B.p[std::size_t(i)]);
    if (allStrict(sb)) return;
    if (sa[0] == 0 && sa[1] == 0 && sa[2] == 0) return coplanarPair(ta, A, tb, B);
    if (sb[0] == 0 && sb[1] == 0 && sb[2] == 0) return;  // a is degenerate: never split
    const PairIntersection x = intersectTransversal(A.p, B.p, sa, sb);
    int ids[4];
    PairPoint feats[4];
    int n = 0;
    for (int i = 0; i < x.count; ++i) {
        const int id = pointId(ta, A, tb, B, x.points[std::size_t(i)]);
        if (std::find(ids, ids + n, id) != ids + n) continue;
        ids[n] = id;
        feats[n++] = x.points[std::size_t(i)];
    }
    if (n == 0) return;
    if (n > 2)
        throw std::logic_error("mesh boolean: more than two intersection points of two triangles");
    ++m_intersecting;
    for (int i = 0; i < n; ++i) {
        registerPoint(0, ta, A, feats[i].onA, ids[i]);
        registerPoint(1, tb, B, feats[i].onB, ids[i]);
    }
    if (n == 2) {
        addSegment(0, ta, ids[0], feats[0].onA, ids[1], feats[1].onA);
        addSegment(1, tb, ids[0], feats[0].onB, ids[1], feats[1].onB);
        m_curve.push_back({std::min(ids[0], ids[1]), std::max(ids[0], ids[1])});
    }
}

// Two triangles in one plane: the corners of each inside the other, the proper crossings of
// their edges, and the pieces of each one's edges inside the other (constraints there).
void Imprinter::coplanarPair(int ta, const Tri& A, int tb, const Tri& B) {
    const Projection proj = chooseProjection(A.p);
    if (proj.axis < 0 || chooseProjection(B.p).axis < 0) return;  // degenerate: never split
    std::array<Vec2, 3> a2, b2;
    for (int k = 0; k < 3; ++k) {
        a2[std::size_t(k)] = proj(A.p[std::size_t(k)]);
        b2[std::size_t(k)] = proj(B.p[std::size_t(k)]);
    }
    struct Cand {
        PairPoint f;
        int id;
    };
    Cand cand[15];
    int n = 0;
    auto add = [&](Feature fa, Feature fb) {
        const PairPoint pp{fa, fb};
        const int id = pointId(ta, A, tb, B, pp);
        for (int i = 0; i < n; ++i)
            if (cand[i].id == id) return;
        cand[n++] = Cand{pp, id};
    };
    for (int i = 0; i < 3; ++i) {
        const Feature fb = locateInPlane(B.p, proj, A.p[std::size_t(i)]);
        if (fb.kind != Feature::Outside) add(Feature{Feature::Vertex, std::int8_t(i)}, fb);
    }
    for (int k = 0; k < 3; ++k) {
        const Feature fa = locateInPlane(A.p, proj, B.p[std::size_t(k)]);
        if (fa.kind != Feature::Outside) add(fa, Feature{Feature::Vertex, std::int8_t(k)});
    }
    for (int i = 0; i < 3; ++i) {
        const Vec2 &p = a2[std::size_t(i)], &q = a2[std::size_t((i + 1) % 3)];
        for (int k = 0; k < 3; ++k) {
            const Vec2 &r = b2[std::size_t(k)], &s = b2[std::size_t((k + 1) % 3)];
            if (orientation(p, q, r) * orientation(p, q, s) < 0 &&
                orientation(r, s, p) * orientation(r, s, q) < 0)
                add(Feature{Feature::Edge, std::int8_t(i)}, Feature{Feature::Edge, std::int8_t(k)});
        }
    }
    if (n == 0) return;
    ++m_intersecting;
    for (int i = 0; i < n; ++i) {
        registerPoint(0, ta, A, cand[i].f.onA, cand[i].id);
        registerPoint(1, tb, B, cand[i].f.onB, cand[i].id);
    }
    // Pieces of each edge of either triangle inside the other: consecutive points along it.
    for (int side = 0; side < 2; ++side) {
        const Tri& T = side == 0 ? A : B;
        for (int e = 0; e < 3; ++e) {
            const Vec3 o = T.p[std::size_t(e)], d = T.p[std::size_t((e + 1) % 3)] - o;
            std::pair<double, int> on[16];  // at most 15 used
            int m = 0;
            for (int i = 0; i < n; ++i) {
                const Feature f = side == 0 ? cand[i].f.onA : cand[i].f.onB;
                if (onClosedEdge(f, e))
                    on[m++] = {(m_points[std::size_t(cand[i].id)] - o).dot(d), i};
            }
            std::sort(on, on + m);
            for (int j = 0; j + 1 < m; ++j) {
                const Cand &p = cand[on[j].second], &q = cand[on[j + 1].second];
                addSegment(0, ta, p.id, p.f.onA, q.id, q.f.onA);
                addSegment(1, tb, p.id, p.f.onB, q.id, q.f.onB);
                m_curve.push_back({std::min(p.id, q.id), std::max(p.id, q.id)});
            }
        }
    }
    if (n >= 3) {
        CoplanarRecord r;
        for (int i = 0; i < n; ++i) r.points.push_back(cand[i].id);
        std::sort(r.points.begin(), r.points.end());
        r.same = orientation(b2[0], b2[1], b2[2]) > 0;
        m_records.push_back(std::move(r));
        work(0, ta).coplanar.push_back(int(m_records.size()) - 1);
        work(1, tb).coplanar.push_back(int(m_records.size()) - 1);
    }
}

void Imprinter::sortEdgePoints() {
    for (auto& [key, list] : m_edgePoints) {
        std::sort(list.begin(), list.end());
        list.erase(std::unique(list.begin(), list.end()), list.end());
        const Vec3& o = m_points[std::size_t(key >> 32)];
        const Vec3 d = m_points[std::size_t(key & 0xffffffffu)] - o;
        std::sort(list.begin(), list.end(), [&](int x, int y) {
            return (m_points[std::size_t(x)] - o).dot(d) < (m_points[std::size_t(y)] - o).dot(d);
        });
    }
}

void Imprinter::retriangulate(int side, int t, const TriangleWork& w,
                              std::vector<std::array<int, 3>>& out, std::vector<int>& source,
                              std::vector<Coincidence>& coincident) const {
    const Tri T = tri(side, t);
    const Projection proj = chooseProjection(T.p);
    if (proj.axis < 0) {  // exactly degenerate: kept as it is
        out.push_back(T.id);
        source.push_back(t);
        coincident.push_back(Coincidence::None);
        return;
    }
    PlanarDomain domain;
    std::vector<int> ids;  // local -> global
    for (int k = 0; k < 3; ++k) {
        ids.push_back(T.id[std::size_t(k)]);
        const int u = T.id[std::size_t(k)], v = T.id[std::size_t((k + 1) % 3)];
        auto it = m_edgePoints.find(edgeKey(u, v));
        if (it == m_edgePoints.end()) continue;
        if (u < v)
            ids.insert(ids.end(), it->second.begin(), it->second.end());
        else
            ids.insert(ids.end(), it->second.rbegin(), it->second.rend());
    }
    const int boundaryCount = int(ids.size());
    for (int i = 0; i < boundaryCount; ++i) domain.boundary.push_back({i, (i + 1) % boundaryCount});
    std::vector<int> interior = w.interior;
    std::sort(interior.begin(), interior.end());
    interior.erase(std::unique(interior.begin(), interior.end()), interior.end());
    ids.insert(ids.end(), interior.begin(), interior.end());
    std::vector<std::pair<int, int>> lookup;  // (global, local), sorted
    for (std::size_t i = 0; i < ids.size(); ++i) lookup.emplace_back(ids[i], int(i));
    std::sort(lookup.begin(), lookup.end());
    auto local = [&](int g) {
        auto it = std::lower_bound(lookup.begin(), lookup.end(), std::make_pair(g, -1));
        if (it == lookup.end() || it->first != g)
            throw std::logic_error("mesh boolean: a constraint end is not a point of its triangle");
        return it->second;
    };
    std::vector<std::array<int, 2>> constraints = w.constraints;
    std::sort(constraints.begin(), constraints.end());
    constraints.erase(std::unique(constraints.begin(), constraints.end()), constraints.end());
    for (const auto& c : constraints) domain.constraints.push_back({local(c[0]), local(c[1])});
    for (int g : ids) domain.points.push_back(proj(m_points[std::size_t(g)]));
    std::vector<std::array<int, 3>> tris;
    try {
        tris = triangulateDomain(domain);
    } catch (const TriangulationError& e) {
        // New points closer to a line than the doubles can resolve (surfaces nearly
        // coincident): no embedding in doubles without a fold exists, so no retry can help.
        throw BooleanError(
            std::string("mesh boolean: triangle ") + std::to_string(t) + " of mesh " +
            (side == 0 ? "a" : "b") + " could not be re-triangulated along the intersection (" +
            std::to_string(ids.size()) + " points, " + std::to_string(constraints.size()) +
            " segments; nearly degenerate input): " + e.what());
    }
    auto contains = [&](const CoplanarRecord& r, int g) {
        return std::binary_search(r.points.begin(), r.points.end(), g);
    };
    for (const auto& lt : tris) {
        const std::array<int, 3> g{ids[std::size_t(lt[0])], ids[std::size_t(lt[1])],
                                   ids[std::size_t(lt[2])]};
        Coincidence c = Coincidence::None;
        for (int r : w.coplanar) {
            const CoplanarRecord& rec = m_records[std::size_t(r)];
            if (contains(rec, g[0]) && contains(rec, g[1]) && contains(rec, g[2])) {
                c = rec.same ? Coincidence::Same : Coincidence::Opposite;
                break;
            }
        }
        out.push_back(g);
        source.push_back(t);
        coincident.push_back(c);
    }
}

void Imprinter::assemble(int side, FacetMesh& out, std::vector<int>& source,
                         std::vector<Coincidence>& coincident) const {
    const auto& tris = m_mesh[side]->triangles;
    out.triangles.reserve(tris.size() + 8 * m_work[side].size());
    source.reserve(out.triangles.capacity());
    coincident.reserve(out.triangles.capacity());
    for (std::size_t t = 0; t < tris.size(); ++t) {
        const int slot = m_workIndex[side][t];
        if (slot >= 0) {
            retriangulate(side, int(t), m_work[side][std::size_t(slot)], out.triangles, source,
                          coincident);
            continue;
        }
        const auto& src = tris[t];
        out.triangles.push_back(
            {globalId(side, src[0]), globalId(side, src[1]), globalId(side, src[2])});
        source.push_back(int(t));
        coincident.push_back(Coincidence::None);
    }
}

int Imprinter::countCurves() const {
    std::unordered_map<int, int> parent;
    std::function<int(int)> find = [&](int x) {
        auto it = parent.find(x);
        if (it == parent.end()) {
            parent.emplace(x, x);
            return x;
        }
        if (it->second == x) return x;
        const int r = find(it->second);
        parent[x] = r;
        return r;
    };
    for (const auto& e : m_curve) {
        const int a = find(e[0]), b = find(e[1]);
        if (a != b) parent[a] = b;
    }
    int roots = 0;
    for (const auto& [x, p] : parent)
        if (x == p) ++roots;
    return roots;
}

ImprintedPair Imprinter::run(const std::vector<std::pair<int, int>>* given,
                             std::vector<int>* weldB) {
    ImprintedPair result;
    auto start = SteadyClock::now();
    Box boxA, boxB;
    for (const Vec3& p : m_mesh[0]->points) boxA.add(p);
    for (const Vec3& p : m_mesh[1]->points) boxB.add(p);
    m_workIndex[0].assign(m_mesh[0]->triangles.size(), -1);
    m_workIndex[1].assign(m_mesh[1]->triangles.size(), -1);
    const auto pairs = given ? *given : candidatePairs(boxA, boxB);
    buildPointTable(pairs);
    if (weldB) *weldB = m_idB;
    result.candidatePairs = static_cast<long long>(pairs.size());
    result.times.index = secondsSince(start);

    start = SteadyClock::now();
    for (const auto& [ta, tb] : pairs) processPair(ta, tb);
    sortEdgePoints();
    std::sort(m_curve.begin(), m_curve.end());
    m_curve.erase(std::unique(m_curve.begin(), m_curve.end()), m_curve.end());
    result.intersectingPairs = m_intersecting;
    result.curveCount = countCurves();
    result.times.intersect = secondsSince(start);

    start = SteadyClock::now();
    // The sides share only what assemble reads (const), so on large meshes b is assembled on a
    // second thread, with its copy of the point table. If a throws, the future's destructor
    // waits for b; b's error is reported only when a's assembly succeeded, as in sequence.
    const bool large = m_mesh[0]->triangles.size() + m_mesh[1]->triangles.size() > kParallelFaces;
    auto sideB = std::async(large ? std::launch::async : std::launch::deferred, [&] {
        assemble(1, result.b, result.sourceB, result.coincidentB);
        result.b.points = m_points;
    });
    assemble(0, result.a, result.sourceA, result.coincidentA);
    sideB.get();
    result.a.points = std::move(m_points);
    result.splitTrianglesA = int(m_work[0].size());
    result.splitTrianglesB = int(m_work[1].size());
    result.curveEdges = std::move(m_curve);
    result.times.retriangulate = secondsSince(start);
    return result;
}

}  // namespace

ImprintedPair imprintMeshes(const FacetMesh& a, const FacetMesh& b) {
    validate(a, "a");
    validate(b, "b");
    return Imprinter(a, b).run();
}

ImprintedPair boolean_internal::imprintMeshesWithPairs(
    const FacetMesh& a, const FacetMesh& b, const std::vector<std::pair<int, int>>& pairs,
    std::vector<int>* weldB) {
    validate(a, "a");
    validate(b, "b");
    return Imprinter(a, b).run(&pairs, weldB);
}

}  // namespace shellforge
