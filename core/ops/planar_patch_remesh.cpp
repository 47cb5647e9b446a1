// Planar re-meshing of the triangles a faceted Boolean or imprint made (see the header).
#include "ops/planar_patch_remesh.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <exception>
#include <limits>
#include <numeric>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include "geometry/predicates.h"
#include "geometry/stopwatch.h"
#include "mesh/frontal_mesher.h"
#include "mesh/quality.h"
#include "ops/internal/max_min_polygon_triangulation.h"
#include "ops/internal/mesh_adjacency.h"
#include "ops/internal/small_patch_mesher.h"

namespace shellforge {
namespace {

std::uint64_t undirectedKey(int u, int v) {
    if (u > v) std::swap(u, v);
    return (std::uint64_t(std::uint32_t(u)) << 32) | std::uint32_t(v);
}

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
    bool anyBelow = false;  // the corner angles are needed only then
    for (const auto& t : tris) {
        const double q = triangleAlpha(at(t[0]), at(t[1]), at(t[2]));
        stats.minAlphaAfter = std::min(stats.minAlphaAfter, q);
        anyBelow = anyBelow || q < floor;
    }
    if (!anyBelow) return;
    for (const auto& t : tris)
        for (int k = 0; k < 3; ++k)
            if (boundaryPoints.count(t[std::size_t(k)])) cornerAngle[t[std::size_t(k)]] += angleAt(t, k);
    for (const auto& t : tris) {
        const double q = triangleAlpha(at(t[0]), at(t[1]), at(t[2]));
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

namespace {

// The patches of one mesh, re-meshed one after another (the steps of the header, one method
// each). State shared by the patches: which patch holds a triangle, its ring, what replaced it.
class PatchRemesher {
public:
    PatchRemesher(FacetMesh& mesh, const PatchRemeshInput& input, const boolean_internal::EdgeMates& mates,
                  const std::vector<std::array<int, 2>>& keptEdges, const PlanarRemeshOptions& options)
        : m_mesh(mesh), P(mesh.points), m_in(input), m_mates(mates), m_options(options) {
        m_kept.reserve(keptEdges.size() * 2);
        for (const auto& e : keptEdges) m_kept.insert(undirectedKey(e[0], e[1]));
        // Points the imprint constructs lie in their triangle's plane only to rounding, so a
        // plane holds a patch to a few thousand ulps of the coordinates' magnitude (a dihedral
        // angle that small is no shape); measured against the plane of the patch's seed, the
        // largest new triangle not yet in a patch, so that no chain of nearly flat joints can drift.
        double magnitude = 0.0;
        for (const Vec3& p : P) magnitude = std::max(magnitude, p.cwiseAbs().maxCoeff());
        m_planeTolerance = options.planeToleranceUlps * std::numeric_limits<double>::epsilon() * magnitude;
    }

    // Every patch, largest seed first; then what replaced what, into `out`.
    PlanarRemeshStats run(PatchReplacement& out) {
        // Largest first, ties in index order (the seeds come ascending).
        std::vector<std::pair<double, int>> seeds;
        seeds.reserve(m_in.newTriangles().size());
        for (int t : m_in.newTriangles()) seeds.push_back({normalOf(t).squaredNorm(), t});
        std::stable_sort(seeds.begin(), seeds.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
        int patchCount = 0;
        for (const auto& [area2, seed] : seeds) {
            if (patchOf(seed) >= 0 || isDegenerate(seed)) continue;
            const int id = patchCount++;
            const Plane plane = seedPlane(seed);
            // A patch whose best mesh still has a triangle below the floor that its boundary does
            // not force is grown again with a wider margin of old triangles (the margin's corners
            // and edge lengths can be what holds it back): oldRings, then 4 times as many, then
            // no limit.
            const int wider = m_options.oldRings * 4;
            if (!meshPatch(seed, id, plane, m_options.oldRings, false) && !meshPatch(seed, id, plane, wider, false))
                meshPatch(seed, id, plane, std::numeric_limits<int>::max() - 1, true);
        }
        for (const auto& [t, state] : m_state)
            if (state.replaced) out.replaced.push_back(t);
        std::sort(out.replaced.begin(), out.replaced.end());
        out.added = std::move(m_added);
        out.addedParent = std::move(m_addedParent);
        return m_stats;
    }

private:
    struct Plane {
        Vec3 normal, point;
    };
    // A grown patch: its triangles, boundary (directed as in its triangles) and what the floor
    // counts need.
    struct Patch {
        int id = -1;
        std::vector<int> faces;
        bool limited = false;  // an old triangle was left out for the margin: widening adds it
        std::vector<std::array<int, 2>> boundary;
        std::unordered_set<int> boundaryPoints;
        std::unordered_set<std::uint64_t> boundaryEdges;
        double resolvable = 0.0;
        std::vector<std::array<int, 3>> oldTris;
        double minBefore = 1.0;
    };
    // The patch in a 2D frame of its plane, for the frontal mesher.
    struct Domain {
        FrontalDomain domain;
        std::vector<int> globalOf;  // local point -> mesh point
        std::vector<double> sizes;  // per local point: its shortest boundary edge
        Vec3 normal = Vec3::Zero();
        std::vector<std::array<Vec2, 3>> old2d;
        double oldArea = 0.0;
    };
    // The best mesh of the gradings tried.
    struct Attempts {
        FrontalResult result;
        std::vector<Vec3> point3;
        double minAfter = 0.0;
        int belowAfter = std::numeric_limits<int>::max();
        int unforcedAfter = 0;
        bool failed = false, found = false, overBudget = false;
    };

    bool isBadNew(int t) const {
        const double q = alphaOf(P, m_mesh.triangles[std::size_t(t)]);
        return q < m_options.remeshBelow && q < m_in.inputAlpha(t);
    }
    int patchOf(int t) const {
        const auto it = m_state.find(t);
        return it == m_state.end() ? -1 : it->second.patch;
    }
    bool isReplaced(int t) const {
        const auto it = m_state.find(t);
        return it != m_state.end() && it->second.replaced;
    }
    // The triangles at point v: corners(v)[i].corner / 3.
    std::pair<const boolean_internal::PointCorners::Corner*, const boolean_internal::PointCorners::Corner*> cornersAt(int v) const {
        const auto& pc = m_mates.pointCorners;
        return {pc.corners.data() + pc.offset[std::size_t(v)], pc.corners.data() + pc.offset[std::size_t(v) + 1]};
    }
    int corner(int t, int k) const { return m_mesh.triangles[std::size_t(t)][std::size_t(k % 3)]; }
    Vec3 normalOf(int t) const {
        const Vec3& a = P[std::size_t(corner(t, 0))];
        return Vec3((P[std::size_t(corner(t, 1))] - a).cross(P[std::size_t(corner(t, 2))] - a));
    }
    bool isDegenerate(int t) {
        std::int8_t& d = m_state[t].degenerate;
        if (d < 0)
            d = collinear(P[std::size_t(corner(t, 0))], P[std::size_t(corner(t, 1))], P[std::size_t(corner(t, 2))]);
        return d == 1;
    }
    // The corners a triangle's plane is tested by: its input facet's when known (a sliver the
    // imprint cut near a facet's edge has its corners within rounding of the facet across that
    // edge, though it lies in its own facet's plane).
    std::array<Vec3, 3> cornersOf(int g) const {
        if (m_in.hasInputFacets()) return m_in.facetCorners(m_in.inputFacet(g));
        return {P[std::size_t(corner(g, 0))], P[std::size_t(corner(g, 1))], P[std::size_t(corner(g, 2))]};
    }
    Plane seedPlane(int seed) const {
        const std::array<Vec3, 3> c = cornersOf(seed);
        Vec3 normal = (c[1] - c[0]).cross(c[2] - c[0]).normalized();
        if (normal.dot(normalOf(seed)) < 0.0) normal = -normal;  // a piece turned over (b - a)
        return {normal, c[0]};
    }
    // Within a patch's growth (one plane) the corner test is asked once per input facet: the
    // pieces of one facet share its corners (m_facetInPlane, cleared per patch). An old triangle
    // is its input facet (the same corners: the imprint keeps input points exactly), so its own
    // corners are read, not the input's (no second mesh to load from).
    bool inPlane(const Plane& plane, int g) {
        auto cornersInPlane = [&](const std::array<Vec3, 3>& c) {
            for (const Vec3& q : c)
                if (std::abs(plane.normal.dot(q - plane.point)) > m_planeTolerance) return false;
            return true;
        };
        auto ownCorners = [&] {
            return std::array<Vec3, 3>{P[std::size_t(corner(g, 0))], P[std::size_t(corner(g, 1))], P[std::size_t(corner(g, 2))]};
        };
        bool corners;
        if (m_in.hasInputFacets() && !m_in.isNew(g)) {
            corners = cornersInPlane(ownCorners());
        } else if (m_in.hasInputFacets()) {
            const auto [it, inserted] = m_facetInPlane.try_emplace(m_in.inputFacet(g), false);
            if (inserted) it->second = cornersInPlane(cornersOf(g));
            corners = it->second;
        } else {
            corners = cornersInPlane(ownCorners());
        }
        return corners && normalOf(g).dot(plane.normal) > 0.0;
    }
    // The triangle across edge k of f when it joins f's patch, -1 when the edge bounds it.
    int mateOf(const Plane& plane, int f, int k) {
        const int u = corner(f, k), v = corner(f, k + 1), w = corner(f, k + 2);
        // Exactly two triangles on the edge, running it in opposite directions.
        const std::size_t half = 3 * std::size_t(f) + std::size_t(k);
        const int mate = m_mates.mate[half];
        if (mate < 0 || !m_mates.opposite[half] || m_in.group(f) != m_in.group(mate) ||
            m_kept.count(undirectedKey(u, v)) || isDegenerate(mate))
            return -1;
        int mateApex = -1;
        for (int m = 0; m < 3; ++m)
            if (corner(mate, m) != u && corner(mate, m) != v) mateApex = corner(mate, m);
        // Exactly coplanar: the same facing; otherwise in the seed's plane. When both tests agree
        // the answer needs no orient3d (whose exact fallback is slow for the nearly coplanar
        // pieces of one facet, most of what is asked here).
        const bool facing = normalOf(f).dot(normalOf(mate)) > 0.0, planar = inPlane(plane, mate);
        const bool join =
            facing == planar
                ? facing
                : (orient3d(P[std::size_t(u)], P[std::size_t(v)], P[std::size_t(w)], P[std::size_t(mateApex)]) == 0 ? facing
                                                                                                                     : planar);
        return join ? mate : -1;
    }

    // 1. Grow the patch: through new triangles freely, through old ones (not split, so already
    // as good as the input made them) only oldRings edge steps from a new one, so that the
    // patch, and the work, stays proportional to what the Boolean split (a plate drilled twenty
    // times is not re-meshed whole each time). 0-1 breadth-first: ring[f] is the fewest old
    // triangles on a path from a new one.
    Patch growPatch(int seed, int id, const Plane& plane, int oldRings) {
        // Each face's mates, asked once (the boundary walk asks again): a map, since a patch is a
        // few faces of a large mesh.
        std::unordered_map<int, std::array<int, 3>> mates;
        m_facetInPlane.clear();
        auto cachedMate = [&](int f, int k) {
            auto [it, inserted] = mates.try_emplace(f);
            if (inserted)
                for (int j = 0; j < 3; ++j) it->second[std::size_t(j)] = mateOf(plane, f, j);
            return it->second[std::size_t(k)];
        };
        Patch patch;
        patch.id = id;
        patch.faces = {seed};
        std::deque<int> queue{seed};
        m_state[seed].patch = id;
        m_state[seed].ring = 0;
        while (!queue.empty()) {
            const int f = queue.front();
            queue.pop_front();
            for (int k = 0; k < 3; ++k) {
                const int mate = cachedMate(f, k);
                if (mate < 0) continue;
                TriangleState& to = m_state[mate];
                if (to.patch >= 0 && to.patch != id) continue;
                const bool old = !m_in.isNew(mate);
                const int r = old ? m_state[f].ring + 1 : 0;
                if (r > oldRings) patch.limited = true;
                if (r > oldRings || (to.patch == id && to.ring <= r)) continue;
                if (to.patch < 0) patch.faces.push_back(mate);
                to.patch = id;
                to.ring = r;
                if (old) queue.push_back(mate);
                else queue.push_front(mate);
            }
        }
        for (const int f : patch.faces)
            for (int k = 0; k < 3; ++k) {
                const int mate = cachedMate(f, k);
                if (mate < 0 || patchOf(mate) != id)
                    patch.boundary.push_back({corner(f, k), corner(f, k + 1)});
            }
        for (int f : patch.faces) patch.minBefore = std::min(patch.minBefore, alphaOf(P, m_mesh.triangles[std::size_t(f)]));
        Vec3 lo3 = P[std::size_t(patch.boundary[0][0])], hi3 = lo3;
        for (const auto& e : patch.boundary) {
            patch.boundaryPoints.insert(e[0]), patch.boundaryPoints.insert(e[1]);
            patch.boundaryEdges.insert(undirectedKey(e[0], e[1]));
            lo3 = lo3.cwiseMin(P[std::size_t(e[0])]), hi3 = hi3.cwiseMax(P[std::size_t(e[0])]);
        }
        patch.resolvable = m_options.resolvableFraction * (hi3 - lo3).norm();
        for (int f : patch.faces) patch.oldTris.push_back(m_mesh.triangles[std::size_t(f)]);
        return patch;
    }

    template <class Position>
    void countFloorOf(const Patch& patch, const Position& at, const std::vector<std::array<int, 3>>& tris,
                      PlanarRemeshStats& stats) const {
        countFloor(at, tris, patch.boundaryPoints, patch.boundaryEdges, patch.resolvable, m_options.floor, stats);
    }
    void countPatch(const Patch& patch) {
        ++m_stats.patches;
        m_stats.minAlphaBefore = std::min(m_stats.minAlphaBefore, patch.minBefore);
    }
    // The patch left as it was (failed: the mesher or a check refused it).
    void keepPatch(const Patch& patch, bool failed) {
        countPatch(patch);
        m_stats.patchesKept += failed;
        countFloorOf(patch, [&](int v) -> const Vec3& { return P[std::size_t(v)]; }, patch.oldTris, m_stats);
    }

    // Nothing to do: one input facet alone (no coplanar neighbour joined, new or old: a curved
    // faceted surface's own tessellation, patchesSingleFacet), or every new triangle good
    // enough (at or above remeshBelow, or no worse than the input triangle it lies in), or
    // every triangle below the floor forced there by the boundary (a corner too sharp, an edge
    // below the resolvable size: no mesh of this boundary lifts them). Counted.
    bool needsNothing(const Patch& patch) {
        const std::vector<int>& faces = patch.faces;
        if (m_in.hasInputFacets() && std::all_of(faces.begin(), faces.end(), [&](int f) {
                return m_in.isNew(f) && m_in.inputFacet(f) == m_in.inputFacet(faces[0]);
            })) {
            ++m_stats.patchesSingleFacet;
            return true;
        }
        const bool good = std::none_of(faces.begin(), faces.end(), [&](int f) { return m_in.isNew(f) && isBadNew(f); });
        PlanarRemeshStats probe;
        if (!good) countFloorOf(patch, [&](int v) -> const Vec3& { return P[std::size_t(v)]; }, patch.oldTris, probe);
        if (good || probe.belowFloor == probe.forcedBelowFloor) {
            ++m_stats.patchesGood;
            return true;
        }
        return false;
    }

    // 2. The domain in a 2D frame of the plane, or nothing when the patch is no planar domain:
    // an interior point that a triangle outside the patch uses, a repeated (non-manifold)
    // boundary edge, a triangle turned over in the frame (nearly coincident sheets folded onto
    // each other).
    std::optional<Domain> buildDomain(const Patch& patch) {
        bool removable = true;
        for (int f : patch.faces)
            for (int v : m_mesh.triangles[std::size_t(f)]) {
                if (patch.boundaryPoints.count(v)) continue;
                for (auto [c, end] = cornersAt(v); c != end; ++c)
                    removable = removable && patchOf(c->corner / 3) == patch.id;
            }
        // An edge bounding the patch on both sides (a kept edge inside it) is a constraint.
        std::unordered_map<std::uint64_t, int> directed;
        for (std::size_t i = 0; i < patch.boundary.size(); ++i) {
            const auto& e = patch.boundary[i];
            const std::uint64_t key = (std::uint64_t(std::uint32_t(e[0])) << 32) | std::uint32_t(e[1]);
            removable = removable && directed.emplace(key, int(i)).second;  // a repeated edge: non-manifold
        }
        if (!removable) return std::nullopt;
        Domain d;
        std::unordered_map<int, int> localOf;  // mesh point -> local point
        localOf.reserve(2 * patch.boundary.size());
        auto local = [&](int v) {
            const auto [it, inserted] = localOf.try_emplace(v, int(d.globalOf.size()));
            if (inserted) d.globalOf.push_back(v);
            return it->second;
        };
        for (const auto& e : patch.boundary) {
            const std::uint64_t reverse = (std::uint64_t(std::uint32_t(e[1])) << 32) | std::uint32_t(e[0]);
            if (directed.count(reverse)) {
                if (e[0] < e[1]) d.domain.constraints.push_back({local(e[0]), local(e[1])});
            } else {
                d.domain.boundary.push_back({local(e[0]), local(e[1])});
            }
        }
        // The frame: the normal of the largest triangle, e1 x e2 = normal so the patch's
        // counter-clockwise triangles stay counter-clockwise in 2D.
        int largest = patch.faces[0];
        for (int f : patch.faces)
            if (normalOf(f).squaredNorm() > normalOf(largest).squaredNorm()) largest = f;
        d.normal = normalOf(largest).normalized();
        const Vec3 axis = std::abs(d.normal.x()) < 0.6 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
        const Vec3 e1 = d.normal.cross(axis).normalized(), e2 = d.normal.cross(e1);
        const Vec3 origin = P[std::size_t(d.globalOf[0])];
        auto to2d = [&](const Vec3& p) { return Vec2((p - origin).dot(e1), (p - origin).dot(e2)); };
        d.sizes.assign(d.globalOf.size(), std::numeric_limits<double>::infinity());
        for (const auto& es : {d.domain.boundary, d.domain.constraints})
            for (const auto& e : es) {
                const double l = (P[std::size_t(d.globalOf[std::size_t(e[0])])] - P[std::size_t(d.globalOf[std::size_t(e[1])])]).norm();
                d.sizes[std::size_t(e[0])] = std::min(d.sizes[std::size_t(e[0])], l);
                d.sizes[std::size_t(e[1])] = std::min(d.sizes[std::size_t(e[1])], l);
            }
        for (int v : d.globalOf) d.domain.points.push_back(to2d(P[std::size_t(v)]));
        // Boundary edges shorter than the resolvable size (a fraction of the patch's extent:
        // curve points apart by rounding) are not graded from: their triangles stay slivers.
        for (double& h : d.sizes) h = std::max(h, patch.resolvable);
        bool flat = true;
        for (const auto& t : patch.oldTris) {
            d.old2d.push_back({to2d(P[std::size_t(t[0])]), to2d(P[std::size_t(t[1])]), to2d(P[std::size_t(t[2])])});
            const auto& q = d.old2d.back();
            flat = flat && orientation(q[0], q[1], q[2]) > 0;
            d.oldArea += 0.5 * (q[1] - q[0]).x() * (q[2] - q[0]).y() - 0.5 * (q[1] - q[0]).y() * (q[2] - q[0]).x();
        }
        if (!flat) return std::nullopt;
        return d;
    }

    // The work bound, from the patch itself: at most options.steinerPerElement Steiner points
    // per boundary point and old triangle.
    std::size_t budgetOf(const Patch& patch, const Domain& d) const {
        return std::min<std::size_t>(
            std::size_t(m_options.maxSteinerPoints),
            std::size_t(m_options.steinerPerElement * double(d.globalOf.size() + patch.oldTris.size())) + 64);
    }
    // Past the budget (tiny curve edges far inside a large triangle grade the size down to
    // rounding) the patch keeps its imprint triangles. The estimate (one equilateral triangle of
    // the size at each old centroid, two triangles per node) skips the mesher; the mesher's node
    // cap catches what it underestimates.
    bool estimateOverBudget(const Domain& d, std::size_t budget) const {
        const BoundaryGradedSize size(d.domain.points, d.sizes, m_options.growth);
        double estimate = 0.0;
        for (const auto& t : d.old2d) {
            const double area = 0.5 * std::abs((t[1] - t[0]).x() * (t[2] - t[0]).y() - (t[1] - t[0]).y() * (t[2] - t[0]).x());
            const double h2 = 1.0 / size.at((t[0] + t[1] + t[2]) / 3.0)(0, 0);
            estimate += area / (0.5 * std::sqrt(3.0) * h2);  // 2 area / (equilateral area)
        }
        return estimate > double(budget);
    }

    // Local point l of a mesh of d in mesh numbering (new points from firstNew on).
    static int globalIndex(const Domain& d, int firstNew, int l) {
        return std::size_t(l) < d.globalOf.size() ? d.globalOf[std::size_t(l)] : firstNew + l - int(d.globalOf.size());
    }
    std::vector<std::array<int, 3>> globalTriangles(const Domain& d, int firstNew, const FrontalResult& r) const {
        std::vector<std::array<int, 3>> tris;
        for (const auto& t : r.triangles)
            tris.push_back({globalIndex(d, firstNew, t[0]), globalIndex(d, firstNew, t[1]), globalIndex(d, firstNew, t[2])});
        return tris;
    }
    // How many of a mesh's triangles below the floor the boundary does not force: what another
    // grading or a wider margin could still fix.
    int unforcedBelow(const Patch& patch, const Domain& d, const FrontalResult& r, const std::vector<Vec3>& r3) const {
        const int firstNew = int(m_mesh.points.size());
        auto at = [&](int v) -> const Vec3& {
            return v < firstNew ? P[std::size_t(v)] : r3[d.globalOf.size() + std::size_t(v - firstNew)];
        };
        PlanarRemeshStats probe;
        countFloorOf(patch, at, globalTriangles(d, firstNew, r), probe);
        return probe.belowFloor - probe.forcedBelowFloor;
    }

    // A patch mesh covers the patch's domain and faces its way: the areas agree to rounding (a
    // boundary read wrongly would not) and every triangle's normal points along the patch's.
    // Sets its worst alpha and its count below the floor.
    bool checkMesh(const Patch& patch, const Domain& d, const FrontalResult& r, const std::vector<Vec3>& r3,
                   double& minQ, int& below) const {
        double newArea = 0.0;
        for (const auto& t : r.triangles) {
            const Vec2 &a = r.points[std::size_t(t[0])], &b = r.points[std::size_t(t[1])], &c = r.points[std::size_t(t[2])];
            newArea += 0.5 * ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
        }
        bool valid = std::abs(newArea - d.oldArea) <= 1e3 * std::numeric_limits<double>::epsilon() *
                                                          double(r.triangles.size() + patch.oldTris.size()) * d.oldArea;
        minQ = 1.0, below = 0;
        for (const auto& t : r.triangles) {
            const Vec3 &a = r3[std::size_t(t[0])], &b = r3[std::size_t(t[1])], &c = r3[std::size_t(t[2])];
            valid = valid && (b - a).cross(c - a).dot(d.normal) > 0.0;
            const double q = triangleAlpha(a, b, c);
            minQ = std::min(minQ, q);
            below += q < m_options.floor;
        }
        return valid;
    }

    // 2b. The first try, no Steiner point: a patch bounded by one loop and no constraint, of at
    // most kMaxPolygon points, triangulated anew with the diagonals that maximize its worst
    // alpha (ops/internal/max_min_polygon_triangulation.h). A cut quad of a faceted sphere or a
    // sliver beside a facet's diagonal needs no more; O(b^3) for b boundary points, against a
    // frontal mesh's thousands of point moves. Nothing when the patch does not qualify or the
    // triangulation fails the checks. `loop` is set to the boundary's local points in order
    // when the patch is one loop (the small-patch mesher's input).
    std::optional<Attempts> steinerFree(const Patch& patch, const Domain& d, std::vector<int>& loop) const {
        loop = singleLoop(d);
        if (loop.empty()) return std::nullopt;
        std::vector<Vec2> polygon;
        polygon.reserve(loop.size());
        for (int v : loop) polygon.push_back(d.domain.points[std::size_t(v)]);
        auto at = [&](int i) -> const Vec3& { return P[std::size_t(d.globalOf[std::size_t(loop[std::size_t(i)])])]; };
        const std::vector<std::array<int, 3>> tris = boolean_internal::maxMinPolygonTriangulation(
            polygon, [&](int i, int j, int k) { return triangleAlpha(at(i), at(j), at(k)); });
        if (tris.empty()) return std::nullopt;
        Attempts a;
        a.result.points = d.domain.points;
        for (const auto& t : tris)
            a.result.triangles.push_back({loop[std::size_t(t[0])], loop[std::size_t(t[1])], loop[std::size_t(t[2])]});
        for (int v : d.globalOf) a.point3.push_back(P[std::size_t(v)]);
        if (!checkMesh(patch, d, a.result, a.point3, a.minAfter, a.belowAfter)) return std::nullopt;
        a.found = true;
        a.unforcedAfter = a.belowAfter == 0 ? 0 : unforcedBelow(patch, d, a.result, a.point3);
        return a;
    }
    // The boundary's local points in loop order when the patch is bounded by one loop of at most
    // kMaxPolygon points and has no constraint; empty otherwise. O(b).
    static std::vector<int> singleLoop(const Domain& d) {
        static constexpr std::size_t kMaxPolygon = 64;
        const std::size_t n = d.globalOf.size();
        if (!d.domain.constraints.empty() || n > kMaxPolygon || d.domain.boundary.size() != n) return {};
        std::vector<int> next(n, -1);
        for (const auto& e : d.domain.boundary) {
            if (next[std::size_t(e[0])] >= 0) return {};
            next[std::size_t(e[0])] = e[1];
        }
        std::vector<int> loop{0};
        for (int v = next[0]; v != 0; v = next[std::size_t(v)]) {
            if (v < 0 || loop.size() >= n) return {};  // several loops
            loop.push_back(v);
        }
        if (loop.size() != n) return {};
        return loop;
    }

    // 2c. The second try, for the same small patches: the Steiner-free mesh with a few Steiner
    // points where they best lift its worst triangles (ops/internal/small_patch_mesher.h), at a
    // small fraction of a frontal mesh's cost. Steiner points are mapped back like the frontal
    // mesher's. Nothing when the refinement inserts nothing or its mesh fails the checks.
    std::optional<Attempts> smallPatch(const Patch& patch, const Domain& d, const TriangleLocator& locator,
                                       const std::vector<int>& loop, const Attempts& flipped, bool harder) const {
        const std::size_t n = loop.size();
        std::vector<int> position(n, -1);  // local point -> its place in the loop
        for (std::size_t i = 0; i < n; ++i) position[std::size_t(loop[i])] = int(i);
        std::vector<Vec2> polygon;
        for (int v : loop) polygon.push_back(d.domain.points[std::size_t(v)]);
        std::vector<std::array<int, 3>> tris;
        for (const auto& t : flipped.result.triangles)
            tris.push_back({position[std::size_t(t[0])], position[std::size_t(t[1])], position[std::size_t(t[2])]});
        boolean_internal::SmallPatchOptions so;
        so.maxSteinerPoints = m_options.smallPatchSteinerPoints * (harder ? 2 : 1);
        so.targetAlpha = m_options.smallPatchTargetAlpha;
        so.triedPerStep = m_options.smallPatchTried * (harder ? 2 : 1);
        if (harder) so.smoothedBelow = 1.0;  // every candidate smoothed
        const boolean_internal::SmallPatchMesh refined = boolean_internal::refineSmallPatch(polygon, tris, so);
        if (refined.points.size() == n) return std::nullopt;
        Attempts a;
        a.result.points = d.domain.points;
        a.result.points.insert(a.result.points.end(), refined.points.begin() + std::ptrdiff_t(n), refined.points.end());
        auto local = [&](int i) { return std::size_t(i) < n ? loop[std::size_t(i)] : i; };
        for (const auto& t : refined.triangles) a.result.triangles.push_back({local(t[0]), local(t[1]), local(t[2])});
        a.point3 = lifted(patch, d, locator, a.result);
        if (!checkMesh(patch, d, a.result, a.point3, a.minAfter, a.belowAfter)) return std::nullopt;
        a.found = true;
        a.unforcedAfter = a.belowAfter == 0 ? 0 : unforcedBelow(patch, d, a.result, a.point3);
        return a;
    }
    // The 3D points of a mesh of d: the patch's own, then the Steiner points mapped into the old
    // triangle holding them by their barycentric coordinates (off the plane by rounding only).
    std::vector<Vec3> lifted(const Patch& patch, const Domain& d, const TriangleLocator& locator,
                             const FrontalResult& r) const {
        std::vector<Vec3> r3(r.points.size());
        for (std::size_t i = 0; i < r.points.size(); ++i) {
            if (i < d.globalOf.size()) {
                r3[i] = P[std::size_t(d.globalOf[i])];
                continue;
            }
            const auto [t, l] = locator.locate(r.points[i]);
            const auto& o = patch.oldTris[std::size_t(t)];
            r3[i] = l[0] * P[std::size_t(o[0])] + l[1] * P[std::size_t(o[1])] + l[2] * P[std::size_t(o[2])];
        }
        return r3;
    }

    // A mesh that replaces a patch keeps its boundary: every directed edge once, the unpaired
    // ones exactly the patch's boundary edges (constraints come in both directions), and no new
    // inner edge joins two boundary points that an edge outside the patch already joins. So a
    // closed manifold mesh stays one, checked on the patch alone. O(k) for k triangles.
    bool conforms(const Patch& patch, const std::vector<std::array<int, 3>>& tris) const {
        auto directedKey = [](int u, int v) { return (std::uint64_t(std::uint32_t(u)) << 32) | std::uint32_t(v); };
        std::unordered_set<std::uint64_t> edges, boundary;
        edges.reserve(3 * tris.size()), boundary.reserve(patch.boundary.size());
        for (const auto& t : tris)
            for (int k = 0; k < 3; ++k)
                if (!edges.insert(directedKey(t[std::size_t(k)], t[std::size_t((k + 1) % 3)])).second) return false;
        for (const auto& e : patch.boundary) boundary.insert(directedKey(e[0], e[1]));
        std::size_t open = 0, expected = 0;
        for (const auto& e : patch.boundary) expected += !boundary.count(directedKey(e[1], e[0]));
        for (const std::uint64_t e : edges) {
            const int u = int(e >> 32), v = int(e & 0xffffffffu);
            const bool reversePresent = edges.count(directedKey(v, u)) != 0;
            if (!reversePresent) {
                if (!boundary.count(e) || boundary.count(directedKey(v, u))) return false;
                ++open;
            } else if (u < v && !patch.boundaryEdges.count(undirectedKey(u, v)) && patch.boundaryPoints.count(u) &&
                       patch.boundaryPoints.count(v) && joinedOutside(patch, u, v)) {
                return false;
            }
        }
        return open == expected;
    }
    // Some triangle outside the patch (and not replaced by another) has corners u and v.
    bool joinedOutside(const Patch& patch, int u, int v) const {
        for (auto [c, end] = cornersAt(u); c != end; ++c) {
            const int g = c->corner / 3;
            if (patchOf(g) == patch.id || isReplaced(g)) continue;
            const auto& t = m_mesh.triangles[std::size_t(g)];
            if (t[0] == v || t[1] == v || t[2] == v) return true;
        }
        return false;
    }

    // 3. Mesh and map back, keeping the best valid mesh; a mesh still holding triangles below
    // the floor is tried again with another grading (options.retries).
    Attempts meshGradings(const Patch& patch, const Domain& d, const TriangleLocator& locator, std::size_t budget) const {
        Attempts best;
        for (int attempt = 0; attempt <= m_options.retries; ++attempt) {
            // Gentler, then steeper grading: which one a boundary suits is not known beforehand.
            static constexpr double kGrowthFactor[] = {1.0, 0.6, 1.5, 0.36, 2.0};
            const double growth = m_options.growth * kGrowthFactor[std::min(attempt, 4)];
            FrontalResult candidate;
            try {
                FrontalOptions fo;
                fo.maxNodes = d.domain.points.size() + budget;
                fo.enhancementCycles = m_options.enhancementCycles;
                fo.worstAlpha = m_options.worstAlpha;
                candidate = meshFrontal(d.domain, BoundaryGradedSize(d.domain.points, d.sizes, growth), fo);
            } catch (const MeshingError&) {  // past the budget: keep the best mesh so far, if any
                best.overBudget = !best.found;
                break;
            } catch (const std::exception&) {  // refused domain (rounding made it cross)
                best.failed = true;
                break;
            }
            std::vector<Vec3> candidate3 = lifted(patch, d, locator, candidate);
            double minQ = 1.0;
            int below = 0;
            if (!checkMesh(patch, d, candidate, candidate3, minQ, below)) {
                best.failed = true;
                break;
            }
            if (below < best.belowAfter) {
                best.result = std::move(candidate), best.point3 = std::move(candidate3);
                best.minAfter = minQ, best.belowAfter = below, best.found = true;
                best.unforcedAfter = below == 0 ? 0 : unforcedBelow(patch, d, best.result, best.point3);
            } else {
                if (below == best.belowAfter && minQ > best.minAfter)
                    best.result = std::move(candidate), best.point3 = std::move(candidate3), best.minAfter = minQ;
                break;  // another grading gained nothing below the floor: the next will not either
            }
            if (best.unforcedAfter == 0) break;  // only forced slivers left: no grading helps
        }
        return best;
    }

    // Accept: new points appended, the old triangles replaced (applied by run()).
    // Returns false (the patch kept, counted failed) when the mesh would not conform.
    bool accept(const Patch& patch, const Domain& d, const TriangleLocator& locator, const Attempts& best) {
        const std::vector<std::array<int, 3>> newTris = globalTriangles(d, int(m_mesh.points.size()), best.result);
        if (!conforms(patch, newTris)) {
            keepPatch(patch, true);
            return false;
        }
        countPatch(patch);
        for (std::size_t i = d.globalOf.size(); i < best.point3.size(); ++i) m_mesh.points.push_back(best.point3[i]);
        for (const auto& t : best.result.triangles) {
            const Vec2 centroid = (best.result.points[std::size_t(t[0])] + best.result.points[std::size_t(t[1])] +
                                   best.result.points[std::size_t(t[2])]) / 3.0;
            m_addedParent.push_back(patch.faces[std::size_t(locator.locate(centroid).first)]);
        }
        for (int f : patch.faces) m_state[f].replaced = 1;
        ++m_stats.patchesRemeshed;
        m_stats.trianglesBefore += int(patch.faces.size());
        m_stats.trianglesAfter += int(newTris.size());
        m_stats.steinerPoints += int(best.point3.size() - d.globalOf.size());
        countFloorOf(patch, [&](int v) -> const Vec3& { return P[std::size_t(v)]; }, newTris, m_stats);
        m_added.insert(m_added.end(), newTris.begin(), newTris.end());
        return true;
    }

    // One patch grown with the margin oldRings and re-meshed if that gains. Returns false to be
    // called again with a wider margin (the patch's faces released).
    bool meshPatch(int seed, int id, const Plane& plane, int oldRings, bool last) {
        const Patch patch = growPatch(seed, id, plane, oldRings);
        if (needsNothing(patch)) {
            keepPatch(patch, false);
            return true;
        }
        const std::optional<Domain> d = buildDomain(patch);
        if (!d) {
            keepPatch(patch, true);
            return true;
        }
        int belowBefore = 0;
        for (const auto& t : patch.oldTris) belowBefore += alphaOf(P, t) < m_options.floor;
        const TriangleLocator locator(d->old2d);
        // Better: fewer triangles below the floor, or as many and a better worst one (a sliver
        // forced by a tiny boundary edge may stay the worst while the rest improves).
        auto better = [&](const Attempts& a) {
            return a.found && !a.failed &&
                   (a.belowAfter < belowBefore || (a.belowAfter == belowBefore && a.minAfter > patch.minBefore));
        };
        // The cheap meshes first: Steiner-free, then a few Steiner points (small patches only).
        std::vector<int> loop;
        // Then, while an unforced triangle stays below the floor, harder (twice the points and
        // the triangles tried, every candidate smoothed): a frontal mesh costs far more.
        std::optional<Attempts> flipped = steinerFree(patch, *d, loop);
        const std::optional<Attempts> steinerFreeMesh = flipped;
        for (const bool harder : {false, true}) {
            if (!flipped || flipped->unforcedAfter == 0 || m_options.smallPatchSteinerPoints <= 0) break;
            std::optional<Attempts> refined = smallPatch(patch, *d, locator, loop, *steinerFreeMesh, harder);
            if (refined && (refined->belowAfter < flipped->belowAfter ||
                            (refined->belowAfter == flipped->belowAfter && refined->minAfter > flipped->minAfter)))
                flipped = std::move(refined);
        }
        auto acceptCheap = [&] {
            const bool small = flipped->point3.size() > d->globalOf.size();
            const bool done = accept(patch, *d, locator, *flipped);
            (small ? m_stats.patchesSmallMesh : m_stats.patchesSteinerFree) += done;
            return true;
        };
        if (flipped && flipped->unforcedAfter == 0 && better(*flipped)) return acceptCheap();
        const std::size_t budget = budgetOf(patch, *d);
        if (estimateOverBudget(*d, budget)) {
            if (flipped && better(*flipped)) return acceptCheap();
            ++m_stats.patchesOverBudget;
            keepPatch(patch, false);
            return true;
        }
        const Attempts best = meshGradings(patch, *d, locator, budget);
        // Still an unforced triangle below the floor: try a wider margin.
        if (!last && patch.limited && best.found && !best.failed && !best.overBudget && best.unforcedAfter > 0) {
            for (int f : patch.faces) m_state[f].patch = -1;
            ++m_stats.patchesWidened;
            return false;
        }
        const bool frontalBetter = !best.overBudget && better(best);
        // The Steiner-free mesh when the frontal one is no better (fewer below the floor, or as
        // many and a better worst one), or failed.
        if (flipped && better(*flipped) &&
            (!frontalBetter || flipped->belowAfter < best.belowAfter ||
             (flipped->belowAfter == best.belowAfter && flipped->minAfter >= best.minAfter)))
            return acceptCheap();
        if (best.overBudget) {
            ++m_stats.patchesOverBudget;
            keepPatch(patch, false);
            return true;
        }
        if (!frontalBetter) {
            keepPatch(patch, best.failed);
            return true;
        }
        accept(patch, *d, locator, best);
        return true;
    }

    FacetMesh& m_mesh;
    const std::vector<Vec3>& P;  // m_mesh.points (grows only in accept, after a patch's use)
    const PatchRemeshInput& m_in;
    const boolean_internal::EdgeMates& m_mates;
    const PlanarRemeshOptions& m_options;
    std::unordered_set<std::uint64_t> m_kept;
    double m_planeTolerance = 0.0;
    // Per triangle the pass has looked at (a few thousand of a large mesh: a map, not arrays).
    struct TriangleState {
        int patch = -1, ring = 0;
        std::int8_t degenerate = -1;  // -1: not decided yet
        std::uint8_t replaced = 0;
    };
    std::unordered_map<int, TriangleState> m_state;
    std::unordered_map<int, bool> m_facetInPlane;  // per input facet, for the patch being grown
    std::vector<std::array<int, 3>> m_added;
    std::vector<int> m_addedParent;
    PlanarRemeshStats m_stats;
};

}  // namespace

PlanarRemeshStats remeshPlanarPatches(FacetMesh& mesh, const PatchRemeshInput& input,
                                      const boolean_internal::EdgeMates& mates,
                                      const std::vector<std::array<int, 2>>& keptEdges, PatchReplacement& out,
                                      const PlanarRemeshOptions& options) {
    const auto start = SteadyClock::now();
    out = {};
    if (input.newTriangles().empty()) return {};
    PlanarRemeshStats stats = PatchRemesher(mesh, input, mates, keptEdges, options).run(out);
    stats.seconds = secondsSince(start);
    return stats;
}

}  // namespace shellforge
