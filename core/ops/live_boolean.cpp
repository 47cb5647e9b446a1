// LiveBoolean: booleanMeshes with its index and region stages replaced by ones that reuse
// per-operand data built once (see live_boolean.h).
#include "ops/live_boolean.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <future>
#include <limits>
#include <numeric>
#include <string>
#include <unordered_set>
#include <utility>

#include "geometry/stopwatch.h"
#include "ops/internal/boolean_stages.h"
#include "ops/internal/union_find.h"

namespace shellforge {
namespace {

using Hierarchy = LiveBoolean::Hierarchy;
using Adjacency = LiveBoolean::Adjacency;

constexpr int kLeafSize = 4;

bool boxesMeet(const Vec3& alo, const Vec3& ahi, const Vec3& blo, const Vec3& bhi) {
    return (alo.array() <= bhi.array()).all() && (blo.array() <= ahi.array()).all();
}

// Fills the triangle boxes (in `order`) from `points`, and the node boxes and areas
// bottom-up: children are stored after their parent, so a reverse pass sees them first.
void refit(Hierarchy& h, const FacetMesh& m) {
    std::vector<Vec3> triVector(h.order.size());
    std::vector<double> triArea(h.order.size());
    for (std::size_t i = 0; i < h.order.size(); ++i) {
        const auto& t = m.triangles[std::size_t(h.order[i])];
        const Vec3& p0 = m.points[std::size_t(t[0])];
        const Vec3& p1 = m.points[std::size_t(t[1])];
        const Vec3& p2 = m.points[std::size_t(t[2])];
        h.triLo[i] = p0.cwiseMin(p1).cwiseMin(p2);
        h.triHi[i] = p0.cwiseMax(p1).cwiseMax(p2);
        triVector[i] = 0.5 * (p1 - p0).cross(p2 - p0);
        triArea[i] = triVector[i].norm();
    }
    h.vectorArea.resize(h.nodes.size());
    h.area.resize(h.nodes.size());
    for (std::size_t n = h.nodes.size(); n-- > 0;) {
        Hierarchy::Node& node = h.nodes[n];
        if (node.count > 0) {
            node.lo = h.triLo[std::size_t(node.first)];
            node.hi = h.triHi[std::size_t(node.first)];
            h.vectorArea[n] = Vec3::Zero();
            h.area[n] = 0.0;
            for (int i = node.first; i < node.first + node.count; ++i) {
                node.lo = node.lo.cwiseMin(h.triLo[std::size_t(i)]);
                node.hi = node.hi.cwiseMax(h.triHi[std::size_t(i)]);
                h.vectorArea[n] += triVector[std::size_t(i)];
                h.area[n] += triArea[std::size_t(i)];
            }
        } else {
            const auto l = std::size_t(node.left), r = std::size_t(node.right);
            node.lo = h.nodes[l].lo.cwiseMin(h.nodes[r].lo);
            node.hi = h.nodes[l].hi.cwiseMax(h.nodes[r].hi);
            h.vectorArea[n] = h.vectorArea[l] + h.vectorArea[r];
            h.area[n] = h.area[l] + h.area[r];
        }
    }
}

// The winding number of `m` at p and a bound on its error, by descent of `h` (boxes and areas
// current). A node whose bounding ball (centre c, radius r, at distance d > r from p) is far
// enough counts as the dipole N.(c - p) / (4 pi d^3) of its vector area N: the integrand
// (x - p).n / |x - p|^3 of the solid angle has a gradient in x of norm at most 2 / |x - p|^3,
// so the dipole is off by at most 2 r A / (4 pi (d - r)^3) with A the node's area. Nodes are
// taken far when that is at most budget A / (total area), so the whole error stays below
// `budget`; leaves nearer are summed exactly (Van Oosterom and Strackee, as windingNumber).
double windingEstimate(const Hierarchy& h, const FacetMesh& m, const Vec3& p, double budget,
                       double& bound) {
    double solid = 0.0;  // twice the solid angle, as the atan2 terms
    bound = 0.0;
    if (h.nodes.empty()) return 0.0;
    const double totalArea = h.area[0];
    // Far when (d - r)^3 >= 2 r totalArea / (4 pi budget).
    const double farFactor = 2.0 * totalArea / (4.0 * M_PI * budget);
    std::vector<int> stack{0};
    while (!stack.empty()) {
        const int n = stack.back();
        stack.pop_back();
        const Hierarchy::Node& node = h.nodes[std::size_t(n)];
        const Vec3 centre = 0.5 * (node.lo + node.hi);
        const double r = 0.5 * (node.hi - node.lo).norm();
        const Vec3 toCentre = centre - p;
        const double d = toCentre.norm();
        const double gap = d - r;
        if (gap > 0.0 && gap * gap * gap >= farFactor * r) {
            solid += 2.0 * h.vectorArea[std::size_t(n)].dot(toCentre) / (d * d * d);
            bound += 2.0 * r * h.area[std::size_t(n)] / (4.0 * M_PI * gap * gap * gap);
            continue;
        }
        if (node.count == 0) {
            stack.push_back(node.left);
            stack.push_back(node.right);
            continue;
        }
        for (int i = node.first; i < node.first + node.count; ++i) {
            const auto& t = m.triangles[std::size_t(h.order[std::size_t(i)])];
            const Vec3 a = m.points[std::size_t(t[0])] - p, b = m.points[std::size_t(t[1])] - p,
                       c = m.points[std::size_t(t[2])] - p;
            const double la = a.norm(), lb = b.norm(), lc = c.norm();
            const double det = a.dot(b.cross(c));
            const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
            solid += 2.0 * std::atan2(det, den);
        }
    }
    return solid / (4.0 * M_PI);
}

// Per sample: whether windingNumber(m, sample) > 0.5, as booleanMeshes decides it. The
// estimate decides when it is farther from 0.5 than its bound plus the rounding of the exact
// sum (a few units in the last place per triangle); otherwise the exact sum does.
std::vector<bool> insideByWinding(const Hierarchy& h, const FacetMesh& m,
                                  const std::vector<Vec3>& samples) {
    constexpr double kBudget = 0.25;
    const double rounding =
        64.0 * std::numeric_limits<double>::epsilon() * double(m.triangles.size());
    std::vector<bool> inside(samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i) {
        double bound = 0.0;
        const double w = windingEstimate(h, m, samples[i], kBudget, bound);
        if (std::abs(w - 0.5) > bound + rounding)
            inside[i] = w > 0.5;
        else
            inside[i] = windingNumber(m, samples[i]) > 0.5;
    }
    return inside;
}

// Median split of the centroids along the longest axis of their box, down to kLeafSize.
Hierarchy buildHierarchy(const FacetMesh& m) {
    Hierarchy h;
    const std::size_t n = m.triangles.size();
    if (n == 0) return h;
    std::vector<Vec3> centroid(n);
    for (std::size_t t = 0; t < n; ++t) {
        const auto& f = m.triangles[t];
        centroid[t] = (m.points[std::size_t(f[0])] + m.points[std::size_t(f[1])] +
                       m.points[std::size_t(f[2])]) /
                      3.0;
    }
    h.order.resize(n);
    std::iota(h.order.begin(), h.order.end(), 0);
    h.nodes.reserve(2 * n / kLeafSize + 2);
    struct Job {
        int node, first, count;
    };
    std::vector<Job> stack{{0, 0, int(n)}};
    h.nodes.emplace_back();
    while (!stack.empty()) {
        const Job job = stack.back();
        stack.pop_back();
        if (job.count <= kLeafSize) {
            h.nodes[std::size_t(job.node)].first = job.first;
            h.nodes[std::size_t(job.node)].count = job.count;
            continue;
        }
        Vec3 lo = centroid[std::size_t(h.order[std::size_t(job.first)])], hi = lo;
        for (int i = job.first; i < job.first + job.count; ++i) {
            lo = lo.cwiseMin(centroid[std::size_t(h.order[std::size_t(i)])]);
            hi = hi.cwiseMax(centroid[std::size_t(h.order[std::size_t(i)])]);
        }
        int axis = 0;
        (hi - lo).maxCoeff(&axis);
        const int half = job.count / 2;
        auto begin = h.order.begin() + job.first;
        std::nth_element(begin, begin + half, begin + job.count, [&](int x, int y) {
            return centroid[std::size_t(x)][axis] < centroid[std::size_t(y)][axis];
        });
        const int left = int(h.nodes.size());
        h.nodes.emplace_back();
        h.nodes.emplace_back();
        h.nodes[std::size_t(job.node)].left = left;
        h.nodes[std::size_t(job.node)].right = left + 1;
        stack.push_back({left, job.first, half});
        stack.push_back({left + 1, job.first + half, job.count - half});
    }
    h.triLo.resize(n);
    h.triHi.resize(n);
    refit(h, m);
    return h;
}

// Every pair (triangle of a, triangle of b) whose closed boxes meet, sorted: the pairs
// booleanMeshes' grid and R-tree find, by a simultaneous descent of both hierarchies. Child
// boxes are tested before a pair is stacked, so each stacked pair meets.
std::vector<std::pair<int, int>> meetingPairs(const Hierarchy& ha, const Hierarchy& hb) {
    std::vector<std::pair<int, int>> pairs;
    if (ha.nodes.empty() || hb.nodes.empty()) return pairs;
    auto meet = [&](int ia, int ib) {
        const auto& na = ha.nodes[std::size_t(ia)];
        const auto& nb = hb.nodes[std::size_t(ib)];
        return boxesMeet(na.lo, na.hi, nb.lo, nb.hi);
    };
    std::vector<std::pair<int, int>> stack;
    if (meet(0, 0)) stack.emplace_back(0, 0);
    while (!stack.empty()) {
        const auto [ia, ib] = stack.back();
        stack.pop_back();
        const auto& na = ha.nodes[std::size_t(ia)];
        const auto& nb = hb.nodes[std::size_t(ib)];
        if (na.count > 0 && nb.count > 0) {
            for (int i = na.first; i < na.first + na.count; ++i)
                for (int j = nb.first; j < nb.first + nb.count; ++j)
                    if (boxesMeet(ha.triLo[std::size_t(i)], ha.triHi[std::size_t(i)],
                                  hb.triLo[std::size_t(j)], hb.triHi[std::size_t(j)]))
                        pairs.emplace_back(ha.order[std::size_t(i)], hb.order[std::size_t(j)]);
        } else if (na.count == 0 && nb.count == 0) {
            for (int ca : {na.left, na.right})
                for (int cb : {nb.left, nb.right})
                    if (meet(ca, cb)) stack.emplace_back(ca, cb);
        } else if (na.count == 0) {
            for (int ca : {na.left, na.right})
                if (meet(ca, ib)) stack.emplace_back(ca, ib);
        } else {
            for (int cb : {nb.left, nb.right})
                if (meet(ia, cb)) stack.emplace_back(ia, cb);
        }
    }
    std::sort(pairs.begin(), pairs.end());
    return pairs;
}

std::uint64_t undirectedKey(int u, int v) {
    if (u > v) std::swap(u, v);
    return (std::uint64_t(std::uint32_t(u)) << 32) | std::uint32_t(v);
}

Adjacency buildAdjacency(const FacetMesh& m) {
    Adjacency adj;
    const std::size_t halfEdges = 3 * m.triangles.size();
    adj.mateHalfEdge.assign(halfEdges, -1);
    std::vector<std::pair<std::uint64_t, int>> keyed(halfEdges);
    for (std::size_t h = 0; h < halfEdges; ++h) {
        const auto& f = m.triangles[h / 3];
        keyed[h] = {undirectedKey(f[h % 3], f[(h % 3 + 1) % 3]), int(h)};
    }
    std::sort(keyed.begin(), keyed.end());
    adj.closed = !m.triangles.empty();
    for (std::size_t i = 0; i < keyed.size();) {
        std::size_t j = i + 1;
        while (j < keyed.size() && keyed[j].first == keyed[i].first) ++j;
        if (j - i == 2) {
            const int h0 = keyed[i].second, h1 = keyed[i + 1].second;
            adj.mateHalfEdge[std::size_t(h0)] = h1;
            adj.mateHalfEdge[std::size_t(h1)] = h0;
            const auto& f0 = m.triangles[std::size_t(h0 / 3)];
            const auto& f1 = m.triangles[std::size_t(h1 / 3)];
            if (f0[std::size_t(h0 % 3)] == f1[std::size_t(h1 % 3)]) adj.closed = false;
        } else {
            adj.closed = false;
            if (j - i > 2) adj.nonManifold = true;
        }
        i = j;
    }
    return adj;
}

using boolean_internal::UnionFind;

// findRegions(out, curveEdges) for `out`, the imprint of `input` (whose adjacency is `adj`;
// `global` maps its point indices to the shared table), without matching every edge again:
// an edge between two triangles the imprint left as they were is the input's edge, with the
// same two triangles (a piece of a split triangle has an edge of two input points only if
// the split triangle had that edge). Only the pieces' edges and the untouched triangles'
// edges to split ones are matched, by sorting. Returns false (and leaves `result`) when the
// input shape does not allow the shortcut: non-manifold edges, two points of b welded to one
// point of a, or pieces not in input order.
template <class Global>
bool regionsByAdjacency(const FacetMesh& input, const Adjacency& adj, Global global,
                        const FacetMesh& out, const std::vector<int>& source,
                        const std::vector<std::array<int, 2>>& curveEdges, MeshRegions& result) {
    if (adj.nonManifold) return false;
    const std::size_t n = input.triangles.size();
    std::vector<int> outStart(n + 1, 0);
    for (std::size_t o = 0; o < source.size(); ++o) {
        if (o > 0 && source[o] < source[o - 1]) return false;
        ++outStart[std::size_t(source[o]) + 1];
    }
    std::partial_sum(outStart.begin(), outStart.end(), outStart.begin());
    auto mapped = [&](std::size_t t) {
        const auto& f = input.triangles[t];
        return std::array<int, 3>{global(f[0]), global(f[1]), global(f[2])};
    };
    std::vector<std::uint8_t> split(n, 0);
    for (std::size_t t = 0; t < n; ++t)
        split[t] = outStart[t + 1] - outStart[t] != 1 ||
                   out.triangles[std::size_t(outStart[t])] != mapped(t);

    std::unordered_set<std::uint64_t> cut;
    cut.reserve(curveEdges.size() * 2);
    std::vector<std::uint8_t> onCut(out.points.size(), 0);
    for (const auto& e : curveEdges) {
        cut.insert(undirectedKey(e[0], e[1]));
        onCut[std::size_t(e[0])] = onCut[std::size_t(e[1])] = 1;
    }
    auto isCut = [&](int u, int v) {
        return onCut[std::size_t(u)] && onCut[std::size_t(v)] && cut.count(undirectedKey(u, v));
    };

    UnionFind uf(out.triangles.size());
    // Directed edges (u, v) at pieces and at untouched triangles next to split ones.
    struct Local {
        std::uint64_t key;
        int triangle;
        int from;
        bool operator<(const Local& o) const { return key < o.key; }
    };
    std::vector<Local> local;
    for (std::size_t t = 0; t < n; ++t) {
        if (split[t]) continue;  // its pieces' edges are matched below
        const auto& f = out.triangles[std::size_t(outStart[t])];
        for (int k = 0; k < 3; ++k) {
            const int mh = adj.mateHalfEdge[3 * t + std::size_t(k)];
            if (mh < 0) continue;
            const std::size_t s = std::size_t(mh / 3);
            if (split[s]) {
                local.push_back({undirectedKey(f[std::size_t(k)], f[std::size_t((k + 1) % 3)]),
                                 outStart[t], f[std::size_t(k)]});
                continue;
            }
            if (s < t) continue;  // joined from the other side
            const int u = f[std::size_t(k)], v = f[std::size_t((k + 1) % 3)];
            if (!isCut(u, v)) uf.join(outStart[t], outStart[s]);
        }
    }
    for (std::size_t t = 0; t < n; ++t) {
        if (!split[t]) continue;
        for (int o = outStart[t]; o < outStart[t + 1]; ++o) {
            const auto& f = out.triangles[std::size_t(o)];
            for (int k = 0; k < 3; ++k)
                local.push_back({undirectedKey(f[std::size_t(k)], f[std::size_t((k + 1) % 3)]), o,
                                 f[std::size_t(k)]});
        }
    }
    std::sort(local.begin(), local.end());
    bool localClosed = true;
    for (std::size_t i = 0; i < local.size();) {
        std::size_t j = i + 1;
        while (j < local.size() && local[j].key == local[i].key) ++j;
        if (j - i == 2) {
            if (local[i].from == local[i + 1].from) localClosed = false;
            const int u = int(local[i].key >> 32), v = int(local[i].key & 0xffffffffu);
            if (!isCut(u, v)) uf.join(local[i].triangle, local[i + 1].triangle);
        } else {
            localClosed = false;
        }
        i = j;
    }
    result = MeshRegions{};
    result.regionOfTriangle.assign(out.triangles.size(), -1);
    std::vector<int> label(out.triangles.size(), -1);
    for (std::size_t o = 0; o < out.triangles.size(); ++o) {
        const int r = uf.find(int(o));
        if (label[std::size_t(r)] < 0) label[std::size_t(r)] = result.regionCount++;
        result.regionOfTriangle[o] = label[std::size_t(r)];
    }
    result.closed = adj.closed && localClosed && !out.triangles.empty();
    return true;
}

}  // namespace

FacetMesh movedMesh(const FacetMesh& mesh, const RigidMotion& motion) {
    FacetMesh out;
    out.triangles = mesh.triangles;
    out.points.reserve(mesh.points.size());
    for (const Vec3& p : mesh.points) out.points.push_back(motion(p));
    return out;
}

LiveBoolean::LiveBoolean(FacetMesh a, FacetMesh b, std::array<std::string, 2> names)
    : m_a(std::move(a)), m_b(std::move(b)), m_names(std::move(names)) {
    // What booleanMeshes checks, before any index is built.
    for (const auto* m : {&m_a, &m_b}) {
        const std::string& name = m_names[m == &m_a ? 0 : 1];
        for (std::size_t i = 0; i < m->points.size(); ++i)
            if (!m->points[i].allFinite())
                throw BooleanError("mesh " + name + ": point " + std::to_string(i) +
                                   " has a non-finite coordinate");
        const long long count = static_cast<long long>(m->points.size());
        for (std::size_t t = 0; t < m->triangles.size(); ++t)
            for (int v : m->triangles[t])
                if (v < 0 || v >= count)
                    throw BooleanError("mesh " + name + ": triangle " +
                                       std::to_string(t) + " uses point " + std::to_string(v) +
                                       ", out of range (the mesh has " + std::to_string(count) +
                                       " points)");
    }
    // The first step of a drag waits for this: b's index and adjacency are built on a second
    // thread on large meshes (the two share nothing).
    const bool large = m_a.triangles.size() + m_b.triangles.size() > boolean_internal::kParallelFaces;
    auto sideB = std::async(large ? std::launch::async : std::launch::deferred, [this] {
        m_treeB = buildHierarchy(m_b);
        m_adjB = buildAdjacency(m_b);
        m_movedB = m_b;
    });
    m_treeA = buildHierarchy(m_a);
    m_adjA = buildAdjacency(m_a);
    sideB.get();
}

BooleanResult LiveBoolean::apply(BooleanOperation op, const RigidMotion& motionB, Pass pass) {
    for (std::size_t i = 0; i < m_b.points.size(); ++i) m_movedB.points[i] = motionB(m_b.points[i]);
    for (std::size_t i = 0; i < m_movedB.points.size(); ++i)
        if (!m_movedB.points[i].allFinite())  // before the refit: no box of NaNs
            return booleanMeshes(m_a, m_movedB, op, m_names);  // throws, with its message
    boolean_internal::BooleanStages stages;
    stages.qualityPass = pass == Pass::Final;
    stages.imprint = [&] {
        const auto start = SteadyClock::now();
        refit(m_treeB, m_movedB);
        const auto pairs = meetingPairs(m_treeA, m_treeB);
        const double indexTime = secondsSince(start);
        ImprintedPair imprint =
            boolean_internal::imprintMeshesWithPairs(m_a, m_movedB, pairs, &m_weldB);
        imprint.times.index += indexTime;
        return imprint;
    };
    stages.regions = [&](int side, const ImprintedPair& imprint) {
        MeshRegions regions;
        bool done = false;
        if (side == 0) {
            done = regionsByAdjacency(m_a, m_adjA, [](int v) { return v; }, imprint.a,
                                      imprint.sourceA, imprint.curveEdges, regions);
        } else {
            // Two points of b welded to one of a would merge edges: not the input's adjacency.
            std::vector<std::uint8_t> taken(m_a.points.size(), 0);
            bool injective = true;
            for (int g : m_weldB)
                if (g < int(m_a.points.size()) && taken[std::size_t(g)]++) injective = false;
            if (injective)
                done = regionsByAdjacency(m_b, m_adjB,
                                          [&](int v) { return m_weldB[std::size_t(v)]; },
                                          imprint.b, imprint.sourceB, imprint.curveEdges, regions);
        }
        if (!done)
            regions = findRegions(side == 0 ? imprint.a : imprint.b, imprint.curveEdges);
        return regions;
    };
    stages.insideOther = [&](int side, const std::vector<Vec3>& samples) {
        // b's hierarchy was refitted to the moved points by the imprint stage, which runs first.
        return side == 0 ? insideByWinding(m_treeB, m_movedB, samples)
                         : insideByWinding(m_treeA, m_a, samples);
    };
    return boolean_internal::booleanMeshesWithStages(m_a, m_movedB, op, m_names, stages);
}

}  // namespace shellforge
