// Planar re-meshing of the triangles a faceted Boolean or imprint made (see the header).
#include "ops/planar_patch_remesh.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <exception>
#include <limits>
#include <numeric>
#include <unordered_map>
#include <unordered_set>

#include "geometry/predicates.h"
#include "geometry/stopwatch.h"
#include "mesh/frontal_mesher.h"
#include "mesh/quality.h"

namespace shellforge {
namespace {

std::uint64_t undirectedKey(int u, int v) {
    if (u > v) std::swap(u, v);
    return (std::uint64_t(std::uint32_t(u)) << 32) | std::uint32_t(v);
}

// The triangles at each point, compressed rows.
struct PointFaces {
    std::vector<int> offset, faces;
    explicit PointFaces(const FacetMesh& m) : offset(m.points.size() + 1, 0) {
        for (const auto& t : m.triangles)
            for (int v : t) ++offset[std::size_t(v) + 1];
        std::partial_sum(offset.begin(), offset.end(), offset.begin());
        faces.resize(std::size_t(offset.back()));
        std::vector<int> fill(offset.begin(), offset.end() - 1);
        for (std::size_t t = 0; t < m.triangles.size(); ++t)
            for (int v : m.triangles[t]) faces[std::size_t(fill[std::size_t(v)]++)] = int(t);
    }
};

// Exactly collinear corners: collinear in all three coordinate projections.
bool collinear(const Vec3& a, const Vec3& b, const Vec3& c) {
    return orientation(Vec2(a.x(), a.y()), Vec2(b.x(), b.y()), Vec2(c.x(), c.y())) == 0 &&
           orientation(Vec2(a.y(), a.z()), Vec2(b.y(), b.z()), Vec2(c.y(), c.z())) == 0 &&
           orientation(Vec2(a.z(), a.x()), Vec2(b.z(), b.x()), Vec2(c.z(), c.x())) == 0;
}

// Isotropic size graded from the boundary: min over boundary points b of h_b + g |p - b|.
// A k-d tree over the boundary points, each node holding its box and its smallest h_b, so that
// a query prunes every node whose h_min + g * dist(p, box) cannot beat the best size found:
// O(log b) per query for b boundary points, however unequal the boundary sizes (a plate's long
// outer edges beside a drilled hole's short ones).
class BoundaryGradedSize final : public MetricField2 {
public:
    BoundaryGradedSize(const std::vector<Vec2>& points, const std::vector<double>& sizes, double growth)
        : m_growth(growth) {
        std::vector<int> order(points.size());
        std::iota(order.begin(), order.end(), 0);
        m_nodes.reserve(2 * points.size() / kLeafSize + 2);
        build(order, 0, int(order.size()), points, sizes);
    }
    Metric2 at(const Vec2& p) const override {
        double h = std::numeric_limits<double>::infinity();
        search(0, p, h);
        return Metric2::Identity() / (h * h);
    }

private:
    static constexpr int kLeafSize = 8;
    struct Node {
        Vec2 lo = Vec2::Zero(), hi = Vec2::Zero();
        double minSize = 0.0;
        int begin = 0, end = 0;     // range in m_points
        int left = -1, right = -1;  // children, -1 for a leaf
    };
    int build(std::vector<int>& order, int begin, int end, const std::vector<Vec2>& points,
              const std::vector<double>& sizes) {
        const int id = int(m_nodes.size());
        m_nodes.push_back({});
        Vec2 lo = points[std::size_t(order[std::size_t(begin)])], hi = lo;
        double minSize = std::numeric_limits<double>::infinity();
        for (int i = begin; i < end; ++i) {
            const Vec2& q = points[std::size_t(order[std::size_t(i)])];
            lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
            minSize = std::min(minSize, sizes[std::size_t(order[std::size_t(i)])]);
        }
        Node node{lo, hi, minSize, int(m_points.size()), 0};
        if (end - begin <= kLeafSize) {
            for (int i = begin; i < end; ++i) {
                m_points.push_back(points[std::size_t(order[std::size_t(i)])]);
                m_sizes.push_back(sizes[std::size_t(order[std::size_t(i)])]);
            }
        } else {
            const int axis = (hi - lo).x() >= (hi - lo).y() ? 0 : 1;
            const int mid = begin + (end - begin) / 2;
            std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end, [&](int a, int b) {
                return points[std::size_t(a)][axis] < points[std::size_t(b)][axis];
            });
            node.left = build(order, begin, mid, points, sizes);
            node.right = build(order, mid, end, points, sizes);
        }
        node.end = int(m_points.size());
        m_nodes[std::size_t(id)] = node;
        return id;
    }
    double bound(const Node& node, const Vec2& p) const {
        const Vec2 d = (node.lo - p).cwiseMax(p - node.hi).cwiseMax(0.0);
        return node.minSize + m_growth * d.norm();
    }
    void search(int id, const Vec2& p, double& h) const {
        const Node& node = m_nodes[std::size_t(id)];
        if (bound(node, p) >= h) return;
        if (node.left < 0) {
            for (int i = node.begin; i < node.end; ++i)
                h = std::min(h, m_sizes[std::size_t(i)] + m_growth * (p - m_points[std::size_t(i)]).norm());
            return;
        }
        const bool leftFirst = bound(m_nodes[std::size_t(node.left)], p) <= bound(m_nodes[std::size_t(node.right)], p);
        search(leftFirst ? node.left : node.right, p, h);
        search(leftFirst ? node.right : node.left, p, h);
    }

    std::vector<Node> m_nodes;
    std::vector<Vec2> m_points;
    std::vector<double> m_sizes;
    double m_growth;
};

// Old patch triangles in the 2D frame, bucketed in a uniform grid, to find the one holding a
// point (the most inside one, by its smallest barycentric coordinate).
class TriangleLocator {
public:
    TriangleLocator(std::vector<std::array<Vec2, 3>> tris) : m_tris(std::move(tris)) {
        m_lo = Vec2(std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
        m_hi = -m_lo;
        for (const auto& t : m_tris)
            for (const Vec2& p : t) m_lo = m_lo.cwiseMin(p), m_hi = m_hi.cwiseMax(p);
        m_n = std::max(1, int(std::sqrt(double(m_tris.size()))));
        m_cells.assign(std::size_t(m_n * m_n), {});
        for (std::size_t i = 0; i < m_tris.size(); ++i) {
            Vec2 lo = m_tris[i][0], hi = m_tris[i][0];
            for (const Vec2& p : m_tris[i]) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
            const auto [x0, y0] = cell(lo);
            const auto [x1, y1] = cell(hi);
            for (int y = y0; y <= y1; ++y)
                for (int x = x0; x <= x1; ++x) m_cells[std::size_t(y * m_n + x)].push_back(int(i));
        }
    }
    // The triangle and barycentric coordinates (clamped to it) of p.
    std::pair<int, Vec3> locate(const Vec2& p) const {
        int best = -1;
        Vec3 bestBary = Vec3::Zero();
        double bestMin = -std::numeric_limits<double>::infinity();
        auto test = [&](int i) {
            const Vec3 l = barycentric(m_tris[std::size_t(i)], p);
            const double m = l.minCoeff();
            if (m > bestMin) bestMin = m, best = i, bestBary = l;
        };
        const auto [x, y] = cell(p);
        for (int i : m_cells[std::size_t(y * m_n + x)]) test(i);
        if (bestMin < 0.0)  // on a cell's edge by rounding, or outside every bucketed triangle
            for (int i = 0; i < int(m_tris.size()); ++i) test(i);
        bestBary = bestBary.cwiseMax(0.0);
        bestBary /= bestBary.sum();
        return {best, bestBary};
    }

private:
    static Vec3 barycentric(const std::array<Vec2, 3>& t, const Vec2& p) {
        const Vec2 e1 = t[1] - t[0], e2 = t[2] - t[0], d = p - t[0];
        const double det = e1.x() * e2.y() - e1.y() * e2.x();
        const double s = (d.x() * e2.y() - d.y() * e2.x()) / det;
        const double r = (e1.x() * d.y() - e1.y() * d.x()) / det;
        return Vec3(1.0 - s - r, s, r);
    }
    std::pair<int, int> cell(const Vec2& p) const {
        const Vec2 size = (m_hi - m_lo).cwiseMax(std::numeric_limits<double>::min());
        const int x = std::clamp(int((p.x() - m_lo.x()) / size.x() * m_n), 0, m_n - 1);
        const int y = std::clamp(int((p.y() - m_lo.y()) / size.y() * m_n), 0, m_n - 1);
        return {x, y};
    }
    std::vector<std::array<Vec2, 3>> m_tris;
    Vec2 m_lo, m_hi;
    int m_n = 1;
    std::vector<std::vector<int>> m_cells;
};

double alphaOf(const std::vector<Vec3>& p, const std::array<int, 3>& t) {
    return triangleAlpha(p[std::size_t(t[0])], p[std::size_t(t[1])], p[std::size_t(t[2])]);
}

// Below-floor and forced counts of one patch's final triangles (see PlanarRemeshStats).
// `at(v)` is the position of point v.
template <class Position>
void countFloor(const Position& at, const std::vector<std::array<int, 3>>& tris,
                const std::unordered_set<int>& boundaryPoints,
                const std::unordered_set<std::uint64_t>& boundaryEdges, double resolvable, double floor,
                PlanarRemeshStats& stats) {
    std::unordered_map<int, double> cornerAngle;  // boundary point -> angle inside the patch
    auto angleAt = [&](const std::array<int, 3>& t, int k) {
        const Vec3 p = at(t[std::size_t(k)]);
        const Vec3 a = at(t[std::size_t((k + 1) % 3)]) - p;
        const Vec3 b = at(t[std::size_t((k + 2) % 3)]) - p;
        return std::atan2(a.cross(b).norm(), a.dot(b));
    };
    for (const auto& t : tris)
        for (int k = 0; k < 3; ++k)
            if (boundaryPoints.count(t[std::size_t(k)])) cornerAngle[t[std::size_t(k)]] += angleAt(t, k);
    for (const auto& t : tris) {
        const double q = triangleAlpha(at(t[0]), at(t[1]), at(t[2]));
        stats.minAlphaAfter = std::min(stats.minAlphaAfter, q);
        if (q >= floor) continue;
        ++stats.belowFloor;
        bool forced = false;
        for (int k = 0; k < 3; ++k) {
            const int u = t[std::size_t(k)], v = t[std::size_t((k + 1) % 3)];
            const auto it = cornerAngle.find(u);
            forced = forced || (it != cornerAngle.end() && bestAlphaWithAngle(it->second) < floor) ||
                     (boundaryEdges.count(undirectedKey(u, v)) &&
                      (at(u) - at(v)).norm() < resolvable);
        }
        stats.forcedBelowFloor += forced;
    }
}

}  // namespace

double bestAlphaWithAngle(double angle) {
    if (!(angle > 0.0)) return 0.0;
    if (angle >= M_PI / 3.0) return 1.0;
    const double s = std::sin(0.5 * angle);
    return std::sqrt(3.0) * std::sin(angle) / (1.0 + 2.0 * s * s);
}

PlanarRemeshStats remeshPlanarPatches(FacetMesh& mesh, const std::vector<std::uint8_t>& isNew,
                                      const std::vector<double>& inputAlpha,
                                      const std::vector<int>& inputFacet,
                                      const std::function<std::array<Vec3, 3>(int)>& facetCorners,
                                      const std::vector<int>& group,
                                      const std::vector<std::array<int, 2>>& keptEdges,
                                      std::vector<int>& parent, const PlanarRemeshOptions& options) {
    const auto start = SteadyClock::now();
    PlanarRemeshStats stats;
    const std::size_t n = mesh.triangles.size();
    parent.resize(n);
    std::iota(parent.begin(), parent.end(), 0);
    if (std::none_of(isNew.begin(), isNew.end(), [](std::uint8_t b) { return b != 0; })) return stats;

    std::unordered_set<std::uint64_t> kept;
    kept.reserve(keptEdges.size() * 2);
    for (const auto& e : keptEdges) kept.insert(undirectedKey(e[0], e[1]));
    const PointFaces pointFaces(mesh);
    const std::vector<Vec3>& P = mesh.points;
    auto corner = [&](int t, int k) { return mesh.triangles[std::size_t(t)][std::size_t(k % 3)]; };
    auto normalOf = [&](int t) {
        const Vec3& a = P[std::size_t(corner(t, 0))];
        return Vec3((P[std::size_t(corner(t, 1))] - a).cross(P[std::size_t(corner(t, 2))] - a));
    };
    std::vector<std::int8_t> degenerate(n, -1);  // -1: not decided yet
    auto isDegenerate = [&](int t) {
        std::int8_t& d = degenerate[std::size_t(t)];
        if (d < 0)
            d = collinear(P[std::size_t(corner(t, 0))], P[std::size_t(corner(t, 1))], P[std::size_t(corner(t, 2))]);
        return d == 1;
    };

    std::vector<int> patchOf(n, -1);
    std::vector<int> ring(n, 0);
    std::vector<std::uint8_t> replaced(n, 0);
    std::vector<std::array<int, 3>> added;
    std::vector<int> addedParent;
    std::vector<int> localOf(P.size(), -1);
    int patchCount = 0;

    // Points the imprint constructs lie in their triangle's plane only to rounding, so a plane
    // holds a patch to a few thousand ulps of the coordinates' magnitude (a dihedral angle that
    // small is no shape); measured against the plane of the patch's seed, the largest new
    // triangle not yet in a patch, so that no chain of nearly flat joints can drift.
    double magnitude = 0.0;
    for (const Vec3& p : P) magnitude = std::max(magnitude, p.cwiseAbs().maxCoeff());
    const double planeTolerance = options.planeToleranceUlps * std::numeric_limits<double>::epsilon() * magnitude;
    std::vector<int> seeds;
    for (std::size_t t = 0; t < n; ++t)
        if (isNew[t]) seeds.push_back(int(t));
    std::vector<double> area2(n, 0.0);
    for (int t : seeds) area2[std::size_t(t)] = normalOf(t).squaredNorm();
    std::stable_sort(seeds.begin(), seeds.end(), [&](int a, int b) { return area2[std::size_t(a)] > area2[std::size_t(b)]; });

    for (const int seedIndex : seeds) {
        const std::size_t seed = std::size_t(seedIndex);
        if (patchOf[seed] >= 0 || isDegenerate(int(seed))) continue;
        const int id = patchCount++;
        // The plane and the corners tested against it: the input facets' when known (a sliver
        // the imprint cut near a facet's edge has its corners within rounding of the facet
        // across that edge, though it lies in its own facet's plane).
        const bool byFacet = !inputFacet.empty() && facetCorners;
        auto cornersOf = [&](int g) {
            if (byFacet) return facetCorners(inputFacet[std::size_t(g)]);
            return std::array<Vec3, 3>{P[std::size_t(corner(g, 0))], P[std::size_t(corner(g, 1))], P[std::size_t(corner(g, 2))]};
        };
        const std::array<Vec3, 3> seedCorners = cornersOf(int(seed));
        Vec3 seedNormal = (seedCorners[1] - seedCorners[0]).cross(seedCorners[2] - seedCorners[0]).normalized();
        if (seedNormal.dot(normalOf(int(seed))) < 0.0) seedNormal = -seedNormal;  // a piece turned over (b - a)
        const Vec3 seedPoint = seedCorners[0];
        auto inPlane = [&](int g) {
            const std::array<Vec3, 3> c = cornersOf(g);
            for (const Vec3& q : c)
                if (std::abs(seedNormal.dot(q - seedPoint)) > planeTolerance) return false;
            return normalOf(g).dot(seedNormal) > 0.0;
        };
        // A patch whose best mesh still has a triangle below the floor that its boundary does not
        // force is grown again with a wider margin of old triangles (the margin's corners and
        // edge lengths can be what holds it back): oldRings, then 4 times as many, then no limit.
        // Returns false to be called again with a wider margin (the patch's faces released).
        auto meshPatch = [&](int oldRings, bool last) -> bool {
        // 1. Grow the patch: through new triangles freely, through old ones (not split, so
        // already as good as the input made them) only options.oldRings edge steps from a new
        // one, so that the patch, and the work, stays proportional to what the Boolean split
        // (a plate drilled twenty times is not re-meshed whole each time). 0-1 breadth-first:
        // ring[f] is the fewest old triangles on a path from a new one.
        auto mateOf = [&](int f, int k) {  // the triangle across edge k of f, -1 when it bounds
            const int u = corner(f, k), v = corner(f, k + 1), w = corner(f, k + 2);
            int count = 0, mate = -1, mateApex = -1;
            bool opposite = false;
            for (int j = pointFaces.offset[std::size_t(u)]; j < pointFaces.offset[std::size_t(u) + 1]; ++j) {
                const int g = pointFaces.faces[std::size_t(j)];
                if (g == f) continue;
                for (int m = 0; m < 3; ++m) {
                    if (corner(g, m) != v) continue;
                    const bool uNext = corner(g, m + 1) == u, uPrev = corner(g, m + 2) == u;
                    if (!uNext && !uPrev) continue;
                    ++count, mate = g, opposite = uNext, mateApex = corner(g, uNext ? m + 2 : m + 1);
                }
            }
            const bool join =
                count == 1 && opposite && !kept.count(undirectedKey(u, v)) &&
                (group.empty() || group[std::size_t(f)] == group[std::size_t(mate)]) && !isDegenerate(mate) &&
                (orient3d(P[std::size_t(u)], P[std::size_t(v)], P[std::size_t(w)], P[std::size_t(mateApex)]) == 0
                     ? normalOf(f).dot(normalOf(mate)) > 0.0
                     : inPlane(mate));
            return join ? mate : -1;
        };
        std::vector<int> faces{int(seed)};
        std::deque<int> queue{int(seed)};
        bool limited = false;  // an old triangle was left out for the margin: widening adds it
        patchOf[seed] = id;
        ring[seed] = 0;
        while (!queue.empty()) {
            const int f = queue.front();
            queue.pop_front();
            for (int k = 0; k < 3; ++k) {
                const int mate = mateOf(f, k);
                if (mate < 0 || (patchOf[std::size_t(mate)] >= 0 && patchOf[std::size_t(mate)] != id)) continue;
                const bool old = !isNew[std::size_t(mate)];
                const int r = old ? ring[std::size_t(f)] + 1 : 0;
                if (r > oldRings) limited = true;
                if (r > oldRings || (patchOf[std::size_t(mate)] == id && ring[std::size_t(mate)] <= r)) continue;
                if (patchOf[std::size_t(mate)] < 0) faces.push_back(mate);
                patchOf[std::size_t(mate)] = id;
                ring[std::size_t(mate)] = r;
                if (old) queue.push_back(mate);
                else queue.push_front(mate);
            }
        }
        std::vector<std::array<int, 2>> boundary;  // directed as in the patch's triangles
        for (const int f : faces)
            for (int k = 0; k < 3; ++k) {
                const int mate = mateOf(f, k);
                if (mate < 0 || patchOf[std::size_t(mate)] != id) boundary.push_back({corner(f, k), corner(f, k + 1)});
            }
        double minBefore = 1.0;
        for (int f : faces) minBefore = std::min(minBefore, alphaOf(P, mesh.triangles[std::size_t(f)]));
        std::unordered_set<int> boundaryPoints;
        std::unordered_set<std::uint64_t> boundaryEdges;
        Vec3 lo3 = P[std::size_t(boundary[0][0])], hi3 = lo3;
        for (const auto& e : boundary) {
            boundaryPoints.insert(e[0]), boundaryPoints.insert(e[1]);
            boundaryEdges.insert(undirectedKey(e[0], e[1]));
            lo3 = lo3.cwiseMin(P[std::size_t(e[0])]), hi3 = hi3.cwiseMax(P[std::size_t(e[0])]);
        }
        const double resolvable = options.resolvableFraction * (hi3 - lo3).norm();
        std::vector<std::array<int, 3>> oldTris;
        for (int f : faces) oldTris.push_back(mesh.triangles[std::size_t(f)]);
        auto atP = [&](int v) -> const Vec3& { return P[std::size_t(v)]; };
        auto countPatch = [&] {
            ++stats.patches;
            stats.minAlphaBefore = std::min(stats.minAlphaBefore, minBefore);
        };
        auto keepPatch = [&](bool failed) {
            countPatch();
            stats.patchesKept += failed;
            countFloor(atP, oldTris, boundaryPoints, boundaryEdges, resolvable, options.floor, stats);
        };
        // One input facet alone (no coplanar neighbour joined, new or old): a curved faceted
        // surface's own tessellation, kept (see patchesSingleFacet).
        if (!inputFacet.empty() && std::all_of(faces.begin(), faces.end(), [&](int f) {
                return isNew[std::size_t(f)] && inputFacet[std::size_t(f)] == inputFacet[std::size_t(faces[0])];
            })) {
            ++stats.patchesSingleFacet;
            keepPatch(false);
            return true;
        }
        // Nothing to do when every new triangle is good enough: at or above remeshBelow, or
        // no worse than the input triangle it lies in (a sliver of the input stays one).
        const bool good = std::all_of(faces.begin(), faces.end(), [&](int f) {
            if (!isNew[std::size_t(f)]) return true;
            const double q = alphaOf(P, mesh.triangles[std::size_t(f)]);
            return q >= options.remeshBelow || (!inputAlpha.empty() && q >= inputAlpha[std::size_t(f)]);
        });
        // Nor when every triangle below the floor is forced there by the boundary (a corner too
        // sharp, an edge below the resolvable size): no mesh of this boundary lifts them.
        PlanarRemeshStats probe;
        if (!good) countFloor(atP, oldTris, boundaryPoints, boundaryEdges, resolvable, options.floor, probe);
        if (good || probe.belowFloor == probe.forcedBelowFloor) {
            ++stats.patchesGood;
            keepPatch(false);
            return true;
        }

        // 2. The domain. An interior point may go only when every triangle at it is in the patch.
        bool removable = true;
        for (int f : faces)
            for (int v : mesh.triangles[std::size_t(f)]) {
                if (boundaryPoints.count(v)) continue;
                for (int j = pointFaces.offset[std::size_t(v)]; j < pointFaces.offset[std::size_t(v) + 1]; ++j)
                    removable = removable && patchOf[std::size_t(pointFaces.faces[std::size_t(j)])] == id;
            }
        // An edge bounding the patch on both sides (a kept edge inside it) is a constraint.
        std::unordered_map<std::uint64_t, int> directed;
        for (std::size_t i = 0; i < boundary.size(); ++i) {
            const std::uint64_t key = (std::uint64_t(std::uint32_t(boundary[i][0])) << 32) | std::uint32_t(boundary[i][1]);
            removable = removable && directed.emplace(key, int(i)).second;  // a repeated edge: non-manifold
        }
        if (!removable) {
            keepPatch(true);
            return true;
        }
        FrontalDomain domain;
        std::vector<int> globalOf;
        auto local = [&](int v) {
            int& l = localOf[std::size_t(v)];
            if (l < 0) l = int(globalOf.size()), globalOf.push_back(v);
            return l;
        };
        for (const auto& e : boundary) {
            const std::uint64_t reverse = (std::uint64_t(std::uint32_t(e[1])) << 32) | std::uint32_t(e[0]);
            if (directed.count(reverse)) {
                if (e[0] < e[1]) domain.constraints.push_back({local(e[0]), local(e[1])});
            } else {
                domain.boundary.push_back({local(e[0]), local(e[1])});
            }
        }
        // The frame: the normal of the largest triangle, e1 x e2 = normal so the patch's
        // counter-clockwise triangles stay counter-clockwise in 2D.
        int largest = faces[0];
        for (int f : faces)
            if (normalOf(f).squaredNorm() > normalOf(largest).squaredNorm()) largest = f;
        const Vec3 normal = normalOf(largest).normalized();
        const Vec3 axis = std::abs(normal.x()) < 0.6 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
        const Vec3 e1 = normal.cross(axis).normalized(), e2 = normal.cross(e1);
        const Vec3 origin = P[std::size_t(globalOf[0])];
        auto to2d = [&](const Vec3& p) { return Vec2((p - origin).dot(e1), (p - origin).dot(e2)); };
        std::vector<double> sizes(globalOf.size(), std::numeric_limits<double>::infinity());
        for (const auto& es : {domain.boundary, domain.constraints})
            for (const auto& e : es) {
                const double l = (P[std::size_t(globalOf[std::size_t(e[0])])] - P[std::size_t(globalOf[std::size_t(e[1])])]).norm();
                sizes[std::size_t(e[0])] = std::min(sizes[std::size_t(e[0])], l);
                sizes[std::size_t(e[1])] = std::min(sizes[std::size_t(e[1])], l);
            }
        for (int v : globalOf) domain.points.push_back(to2d(P[std::size_t(v)]));
        for (int v : globalOf) localOf[std::size_t(v)] = -1;
        // Boundary edges shorter than the resolvable size (a fraction of the patch's extent:
        // curve points apart by rounding) are not graded from: their triangles stay slivers.
        for (double& h : sizes) h = std::max(h, resolvable);

        // 3. Mesh, map back, accept only a valid and better mesh. A mesh still holding
        // triangles below the floor is tried again with a gentler grading (options.retries).
        std::vector<std::array<Vec2, 3>> old2d;
        for (const auto& t : oldTris)
            old2d.push_back({to2d(P[std::size_t(t[0])]), to2d(P[std::size_t(t[1])]), to2d(P[std::size_t(t[2])])});
        // A patch that does not lie flat in the frame (a triangle turned over in it: nearly
        // coincident sheets folded onto each other) is no planar domain: keep it.
        double oldArea = 0.0;
        bool flat = true;
        for (const auto& t : old2d) {
            flat = flat && orientation(t[0], t[1], t[2]) > 0;
            oldArea += 0.5 * (t[1] - t[0]).x() * (t[2] - t[0]).y() - 0.5 * (t[1] - t[0]).y() * (t[2] - t[0]).x();
        }
        if (!flat) {
            keepPatch(true);
            return true;
        }
        // The work bound, from the patch itself: at most options.steinerPerElement Steiner points
        // per boundary point and old triangle. Past it (tiny curve edges far inside a large
        // triangle grade the size down to rounding) the patch keeps its imprint triangles. The
        // estimate (one equilateral triangle of the size at each old centroid, two triangles per
        // node) skips the mesher; the mesher's node cap catches what it underestimates.
        const std::size_t budget = std::min<std::size_t>(
            std::size_t(options.maxSteinerPoints),
            std::size_t(options.steinerPerElement * double(globalOf.size() + oldTris.size())) + 64);
        {
            const BoundaryGradedSize size(domain.points, sizes, options.growth);
            double estimate = 0.0;
            for (const auto& t : old2d) {
                const double area = 0.5 * std::abs((t[1] - t[0]).x() * (t[2] - t[0]).y() - (t[1] - t[0]).y() * (t[2] - t[0]).x());
                const double h2 = 1.0 / size.at((t[0] + t[1] + t[2]) / 3.0)(0, 0);
                estimate += area / (0.5 * std::sqrt(3.0) * h2);  // 2 area / (equilateral area)
            }
            if (estimate > double(budget)) {
                ++stats.patchesOverBudget;
                keepPatch(false);
                return true;
            }
        }
        const TriangleLocator locator(std::move(old2d));
        int belowBefore = 0;
        for (const auto& t : oldTris) belowBefore += alphaOf(P, t) < options.floor;
        FrontalResult result;
        std::vector<Vec3> point3;
        double minAfter = 0.0;
        int belowAfter = std::numeric_limits<int>::max();
        bool failed = false, found = false, overBudget = false;
        // A mesh in global indices (new points numbered from firstNew on), and how many of its
        // triangles below the floor the boundary does not force: what another grading or a wider
        // margin could still fix.
        const int firstNew = int(mesh.points.size());
        auto globalIndex = [&](int l) {
            return std::size_t(l) < globalOf.size() ? globalOf[std::size_t(l)] : firstNew + l - int(globalOf.size());
        };
        auto unforcedBelow = [&](const FrontalResult& r, const std::vector<Vec3>& r3) {
            std::vector<std::array<int, 3>> tris;
            for (const auto& t : r.triangles) tris.push_back({globalIndex(t[0]), globalIndex(t[1]), globalIndex(t[2])});
            auto at = [&](int v) -> const Vec3& {
                return v < firstNew ? P[std::size_t(v)] : r3[globalOf.size() + std::size_t(v - firstNew)];
            };
            PlanarRemeshStats probe;
            countFloor(at, tris, boundaryPoints, boundaryEdges, resolvable, options.floor, probe);
            return probe.belowFloor - probe.forcedBelowFloor;
        };
        int unforcedAfter = 0;
        for (int attempt = 0; attempt <= options.retries; ++attempt) {
            // Gentler, then steeper grading: which one a boundary suits is not known beforehand.
            static constexpr double kGrowthFactor[] = {1.0, 0.6, 1.5, 0.36, 2.0};
            const double growth = options.growth * kGrowthFactor[std::min(attempt, 4)];
            FrontalResult candidate;
            try {
                FrontalOptions fo;
                fo.maxNodes = domain.points.size() + budget;
                fo.enhancementCycles = options.enhancementCycles;
                candidate = meshFrontal(domain, BoundaryGradedSize(domain.points, sizes, growth), fo);
            } catch (const MeshingError&) {  // past the budget: keep the best mesh so far, if any
                overBudget = !found;
                break;
            } catch (const std::exception&) {  // refused domain (rounding made it cross)
                failed = true;
                break;
            }
            std::vector<Vec3> candidate3(candidate.points.size());
            for (std::size_t i = 0; i < candidate.points.size(); ++i) {
                if (i < globalOf.size()) {
                    candidate3[i] = P[std::size_t(globalOf[i])];
                    continue;
                }
                const auto [t, l] = locator.locate(candidate.points[i]);
                const auto& o = oldTris[std::size_t(t)];
                candidate3[i] = l[0] * P[std::size_t(o[0])] + l[1] * P[std::size_t(o[1])] + l[2] * P[std::size_t(o[2])];
            }
            double minQ = 1.0, newArea = 0.0;
            int below = 0;
            bool valid = true;
            for (const auto& t : candidate.triangles) {
                const Vec2 &a = candidate.points[std::size_t(t[0])], &b = candidate.points[std::size_t(t[1])],
                           &c = candidate.points[std::size_t(t[2])];
                newArea += 0.5 * ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
            }
            // The same domain: the areas agree to rounding (a boundary read wrongly would not).
            valid = std::abs(newArea - oldArea) <= 1e3 * std::numeric_limits<double>::epsilon() *
                                                        double(candidate.triangles.size() + oldTris.size()) * oldArea;
            for (const auto& t : candidate.triangles) {
                const Vec3 &a = candidate3[std::size_t(t[0])], &b = candidate3[std::size_t(t[1])], &c = candidate3[std::size_t(t[2])];
                valid = valid && (b - a).cross(c - a).dot(normal) > 0.0;
                const double q = triangleAlpha(a, b, c);
                minQ = std::min(minQ, q);
                below += q < options.floor;
            }
            if (!valid) {
                failed = true;
                break;
            }
            if (below < belowAfter) {
                result = std::move(candidate), point3 = std::move(candidate3);
                minAfter = minQ, belowAfter = below, found = true;
                unforcedAfter = below == 0 ? 0 : unforcedBelow(result, point3);
            } else {
                if (below == belowAfter && minQ > minAfter)
                    result = std::move(candidate), point3 = std::move(candidate3), minAfter = minQ;
                break;  // another grading gained nothing below the floor: the next will not either
            }
            if (unforcedAfter == 0) break;  // only forced slivers left: no grading helps
        }
        // Still an unforced triangle below the floor: try a wider margin.
        if (!last && limited && found && !failed && !overBudget && unforcedAfter > 0) {
            for (int f : faces) patchOf[std::size_t(f)] = -1;
            ++stats.patchesWidened;
            return false;
        }
        std::vector<std::array<int, 3>> newTris;
        for (const auto& t : result.triangles) newTris.push_back({globalIndex(t[0]), globalIndex(t[1]), globalIndex(t[2])});
        // Better: fewer triangles below the floor, or as many and a better worst one (a sliver
        // forced by a tiny boundary edge may stay the worst while the rest improves).
        if (overBudget) {
            ++stats.patchesOverBudget;
            keepPatch(false);
            return true;
        }
        if (failed || !found || belowAfter > belowBefore || (belowAfter == belowBefore && minAfter <= minBefore)) {
            keepPatch(failed);
            return true;
        }
        // Accept: new points appended, the old triangles replaced.
        countPatch();
        for (std::size_t i = globalOf.size(); i < point3.size(); ++i) mesh.points.push_back(point3[i]);
        for (const auto& t : result.triangles) {
            const Vec2 centroid = (result.points[std::size_t(t[0])] + result.points[std::size_t(t[1])] +
                                   result.points[std::size_t(t[2])]) / 3.0;
            addedParent.push_back(faces[std::size_t(locator.locate(centroid).first)]);
        }
        for (int f : faces) replaced[std::size_t(f)] = 1;
        ++stats.patchesRemeshed;
        stats.trianglesBefore += int(faces.size());
        stats.trianglesAfter += int(newTris.size());
        stats.steinerPoints += int(point3.size() - globalOf.size());
        countFloor(atP, newTris, boundaryPoints, boundaryEdges, resolvable, options.floor, stats);
        added.insert(added.end(), newTris.begin(), newTris.end());
        return true;
        };
        const int wider = options.oldRings * 4;
        if (!meshPatch(options.oldRings, false) && !meshPatch(wider, false))
            meshPatch(std::numeric_limits<int>::max() - 1, true);
    }

    if (!added.empty()) {
        std::vector<std::array<int, 3>> triangles;
        std::vector<int> parents;
        triangles.reserve(n - std::size_t(stats.trianglesBefore) + added.size());
        for (std::size_t t = 0; t < n; ++t)
            if (!replaced[t]) triangles.push_back(mesh.triangles[t]), parents.push_back(int(t));
        triangles.insert(triangles.end(), added.begin(), added.end());
        parents.insert(parents.end(), addedParent.begin(), addedParent.end());
        mesh.triangles = std::move(triangles);
        parent = std::move(parents);
    }
    stats.seconds = secondsSince(start);
    return stats;
}

}  // namespace shellforge
