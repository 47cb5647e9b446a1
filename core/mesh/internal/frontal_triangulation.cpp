#include "mesh/internal/frontal_triangulation.h"

#include <Eigen/Geometry>
#include <limits>
#include <stdexcept>

#include "geometry/predicates.h"

namespace shellforge::frontal {

double metricAlpha(const Vec2& p0, const Vec2& p1, const Vec2& p2, const SymMetric& m0,
                   const SymMetric& m1, const SymMetric& m2) {
    auto root = [](const SymMetric& m) { return std::sqrt(std::max(0.0, m.determinant())); };
    return metricAlpha(p0, p1, p2, m0, m1, m2, root(m0), root(m1), root(m2));
}

void Triangulation::build(std::vector<Vec2> points, std::vector<SymMetric> metrics,
                          const std::vector<std::array<int, 3>>& triangles,
                          std::vector<std::array<int, 2>> constrainedEdges) {
    m_points = std::move(points);
    m_metrics = std::move(metrics);
    m_rootDeterminants.resize(m_metrics.size());
    for (std::size_t v = 0; v < m_metrics.size(); ++v)
        m_rootDeterminants[v] = std::sqrt(std::max(0.0, m_metrics[v].determinant()));
    const std::size_t n = triangles.size();
    m_triangles.assign(n, TriangleRecord{});
    for (TriangleRecord& r : m_triangles) r.flags = kAlive;
    m_freeSlots.clear();
    for (std::size_t t = 0; t < n; ++t)
        for (int i = 0; i < 3; ++i) m_triangles[t].vertices[i] = triangles[t][i];
    for (auto& e : constrainedEdges)
        if (e[0] > e[1]) std::swap(e[0], e[1]);
    std::sort(constrainedEdges.begin(), constrainedEdges.end());

    // Half-edges sorted by their undirected key pair up the neighbours.
    struct HalfEdge {
        int lo, hi, slot;
        bool operator<(const HalfEdge& o) const {
            return lo != o.lo ? lo < o.lo : (hi != o.hi ? hi < o.hi : slot < o.slot);
        }
    };
    std::vector<HalfEdge> halfEdges;
    halfEdges.reserve(3 * n);
    for (std::size_t t = 0; t < n; ++t)
        for (int i = 0; i < 3; ++i) {
            const int a = m_triangles[t].vertices[(i + 1) % 3], b = m_triangles[t].vertices[(i + 2) % 3];
            halfEdges.push_back({std::min(a, b), std::max(a, b), static_cast<int>(3 * t + i)});
        }
    std::sort(halfEdges.begin(), halfEdges.end());
    for (std::size_t k = 0; k < halfEdges.size(); ++k) {
        const HalfEdge& h = halfEdges[k];
        if (k + 1 < halfEdges.size() && halfEdges[k + 1].lo == h.lo &&
            halfEdges[k + 1].hi == h.hi) {
            const int other = halfEdges[k + 1].slot;
            m_triangles[h.slot / 3].neighbours[h.slot % 3] = other / 3;
            m_triangles[other / 3].neighbours[other % 3] = h.slot / 3;
        }
        const bool isConstrained = std::binary_search(
            constrainedEdges.begin(), constrainedEdges.end(), std::array<int, 2>{h.lo, h.hi});
        if (isConstrained || m_triangles[h.slot / 3].neighbours[h.slot % 3] < 0)
            m_triangles[h.slot / 3].flags |= std::uint8_t(1u << (h.slot % 3));
    }
    m_fanByStart.assign(m_points.size(), -1);
}

Triangulation::Located Triangulation::locate(int start, const Vec2& p, int& triangle, int& second,
                                             int stepLimit) {
    int t = start;
    for (int step = 0; step < stepLimit; ++step) {
        m_walkSeed = m_walkSeed * 1664525u + 1013904223u;
        const int first = static_cast<int>((m_walkSeed >> 16) % 3u);
        bool moved = false;
        int zeroEdges = 0, zeroEdge = -1;
        for (int k = 0; k < 3; ++k) {
            const int i = (first + k) % 3;
            const int a = m_triangles[t].vertices[(i + 1) % 3], b = m_triangles[t].vertices[(i + 2) % 3];
            const int o = orientationFiltered(m_points[a], m_points[b], p);
            if (o < 0) {
                if (constrained(t, i)) return Located::Outside;
                t = m_triangles[t].neighbours[i];
                moved = true;
                break;
            }
            if (o == 0) ++zeroEdges, zeroEdge = i;
        }
        if (!moved) {
            triangle = t;
            second = -1;
            if (zeroEdges == 0) return Located::Inside;
            if (zeroEdges > 1 || constrained(t, zeroEdge)) return Located::Degenerate;
            second = m_triangles[t].neighbours[zeroEdge];
            return Located::Inside;
        }
    }
    return Located::Degenerate;
}

bool Triangulation::inMetricCircle(int t, const Vec2& p, const MetricFrame& frame) const {
    const Vec2 a = frame.toUnit(m_points[m_triangles[t].vertices[0]] - p);
    const Vec2 b = frame.toUnit(m_points[m_triangles[t].vertices[1]] - p);
    const Vec2 c = frame.toUnit(m_points[m_triangles[t].vertices[2]] - p);
    const double det = a.squaredNorm() * (b.x() * c.y() - c.x() * b.y()) +
                       b.squaredNorm() * (c.x() * a.y() - a.x() * c.y()) +
                       c.squaredNorm() * (a.x() * b.y() - b.x() * a.y());
    return det > 0.0;
}

int Triangulation::newSlot() {
    if (!m_freeSlots.empty()) {
        const int t = m_freeSlots.back();
        m_freeSlots.pop_back();
        return t;
    }
    const int t = slotCount();
    m_triangles.emplace_back();
    return t;
}

void Triangulation::setEdge(int t, int i, int n, bool isConstrained) {
    m_triangles[t].neighbours[i] = n;
    if (isConstrained)
        m_triangles[t].flags |= std::uint8_t(1u << i);
    else
        m_triangles[t].flags &= std::uint8_t(~(1u << i));
}

Triangulation::Inserted Triangulation::insert(const Vec2& p, const SymMetric& m, int containing,
                                              int second, double minDistance) {
    const MetricFrame frame(m);
    m_stamp += 2;
    const std::uint32_t in = m_stamp, out = m_stamp + 1;
    m_cavity.clear();
    m_cavity.push_back(containing);
    m_triangles[containing].mark = in;
    if (second >= 0) {
        m_cavity.push_back(second);
        m_triangles[second].mark = in;
    }
    for (std::size_t k = 0; k < m_cavity.size(); ++k) {
        const int t = m_cavity[k];
        for (int i = 0; i < 3; ++i) {
            if (constrained(t, i)) continue;
            const int n = m_triangles[t].neighbours[i];
            if (m_triangles[n].mark == in || m_triangles[n].mark == out) continue;
            if (inMetricCircle(n, p, frame)) {
                m_triangles[n].mark = in;
                m_cavity.push_back(n);
            } else {
                m_triangles[n].mark = out;
            }
        }
    }
    // Star-shape: drop any triangle whose cavity-boundary edge does not see p strictly
    // counter-clockwise. `containing` (with `second`) holds p strictly inside, so it stays.
    for (bool changed = true; changed;) {
        changed = false;
        std::size_t kept = 0;
        for (std::size_t k = 0; k < m_cavity.size(); ++k) {
            const int t = m_cavity[k];
            bool bad = false;
            for (int i = 0; i < 3 && !bad && t != containing && t != second; ++i) {
                const int n = m_triangles[t].neighbours[i];
                if (!constrained(t, i) && m_triangles[n].mark == in) continue;
                const int a = m_triangles[t].vertices[(i + 1) % 3], b = m_triangles[t].vertices[(i + 2) % 3];
                bad = orientationFiltered(m_points[a], m_points[b], p) <= 0;
            }
            if (bad) {
                m_triangles[t].mark = out;
                changed = true;
            } else {
                m_cavity[kept++] = t;
            }
        }
        m_cavity.resize(kept);
    }
    m_boundary.clear();
    const double minSquared = minDistance * minDistance;
    for (const int t : m_cavity)
        for (int i = 0; i < 3; ++i) {
            const int n = m_triangles[t].neighbours[i];
            const bool isConstrained = constrained(t, i);
            if (!isConstrained && m_triangles[n].mark == in) continue;
            const int a = m_triangles[t].vertices[(i + 1) % 3], b = m_triangles[t].vertices[(i + 2) % 3];
            const Vec2 d = m_points[a] - p;
            if (m.squaredLength(d.x(), d.y()) < minSquared) return Inserted::TooClose;
            int back = -1;
            if (n >= 0)
                for (int j = 0; j < 3; ++j)
                    if (m_triangles[n].neighbours[j] == t) back = j;
            m_boundary.push_back({a, b, n, back, isConstrained});
        }
    // A star-shaped cavity without holes has two more boundary edges than triangles; fewer
    // means a vertex inside it, which the fan would lose.
    if (m_boundary.size() != m_cavity.size() + 2) return Inserted::Rejected;

    const int v = vertexCount();
    m_points.push_back(p);
    m_metrics.push_back(m);
    m_rootDeterminants.push_back(std::sqrt(std::max(0.0, m.determinant())));
    m_fanByStart.push_back(-1);
    m_newTriangles.clear();
    for (std::size_t k = 0; k < m_boundary.size(); ++k) {
        int t;
        if (k < m_cavity.size()) {
            t = m_cavity[k];
        } else {
            t = newSlot();
        }
        ++m_triangles[t].generation;
        m_triangles[t].flags = kAlive;
        m_triangles[t].mark = 0;
        m_newTriangles.push_back(t);
        const BoundaryEdge& e = m_boundary[k];
        m_triangles[t].vertices[0] = e.a;
        m_triangles[t].vertices[1] = e.b;
        m_triangles[t].vertices[2] = v;
        setEdge(t, 2, e.outside, e.isConstrained);
        if (e.outside >= 0) m_triangles[e.outside].neighbours[e.outsideEdge] = t;
        m_fanByStart[e.a] = t;
    }
    for (const int t : m_newTriangles) {
        const int a = m_triangles[t].vertices[0], b = m_triangles[t].vertices[1];
        const int next = m_fanByStart[b];  // (b, c, v): shares (b, v), its edge 1
        m_triangles[t].neighbours[0] = next;
        m_triangles[next].neighbours[1] = t;
        (void)a;
    }
    for (const int t : m_newTriangles) m_fanByStart[m_triangles[t].vertices[0]] = -1;
    return Inserted::Yes;
}

bool Triangulation::canFlip(int t, int i, int& n, int& j) const {
    if (constrained(t, i)) return false;
    n = m_triangles[t].neighbours[i];
    if (n < 0) return false;
    j = -1;
    for (int k = 0; k < 3; ++k)
        if (m_triangles[n].neighbours[k] == t) j = k;
    const int p = m_triangles[t].vertices[i], q = m_triangles[t].vertices[(i + 1) % 3],
              r = m_triangles[t].vertices[(i + 2) % 3];
    const int s = m_triangles[n].vertices[j];
    return orientationFiltered(m_points[p], m_points[q], m_points[s]) > 0 &&
           orientationFiltered(m_points[p], m_points[s], m_points[r]) > 0;
}

void Triangulation::flip(int t, int i, int n, int j) {
    // t = (p, q, r) with the edge q r shared with n = (s, r, q).
    const int p = m_triangles[t].vertices[i], q = m_triangles[t].vertices[(i + 1) % 3],
              r = m_triangles[t].vertices[(i + 2) % 3];
    const int s = m_triangles[n].vertices[j];
    const int iq = (i + 1) % 3, ir = (i + 2) % 3;
    const int tq = m_triangles[t].neighbours[iq], tr = m_triangles[t].neighbours[ir];  // across r-p, p-q
    const bool cq = constrained(t, iq), cr = constrained(t, ir);
    // In n = (s, r, q) rotated from j: the vertex after s is r.
    const int jr = (j + 1) % 3, jq = (j + 2) % 3;
    const int nr = m_triangles[n].neighbours[jr], nq = m_triangles[n].neighbours[jq];  // across q-s, s-r
    const bool cnr = constrained(n, jr), cnq = constrained(n, jq);
    // New t = (p, q, s), new n = (p, s, r).
    m_triangles[t].vertices[0] = p, m_triangles[t].vertices[1] = q, m_triangles[t].vertices[2] = s;
    m_triangles[n].vertices[0] = p, m_triangles[n].vertices[1] = s, m_triangles[n].vertices[2] = r;
    m_triangles[t].flags = kAlive;
    m_triangles[n].flags = kAlive;
    setEdge(t, 0, nr, cnr);
    setEdge(t, 1, n, false);
    setEdge(t, 2, tr, cr);
    setEdge(n, 0, nq, cnq);
    setEdge(n, 1, tq, cq);
    setEdge(n, 2, t, false);
    if (nr >= 0)
        for (int k = 0; k < 3; ++k)
            if (m_triangles[nr].neighbours[k] == n) m_triangles[nr].neighbours[k] = t;
    if (tq >= 0)
        for (int k = 0; k < 3; ++k)
            if (m_triangles[tq].neighbours[k] == t) m_triangles[tq].neighbours[k] = n;
    if (!m_vertexTriangle.empty()) {
        m_vertexTriangle[p] = t;
        m_vertexTriangle[q] = t;
        m_vertexTriangle[s] = t;
        m_vertexTriangle[r] = n;
    }
}

void Triangulation::reserve(std::size_t vertices) {
    m_points.reserve(vertices);
    m_metrics.reserve(vertices);
    m_rootDeterminants.reserve(vertices);
    m_fanByStart.reserve(vertices);
    m_triangles.reserve(2 * vertices + 16);
}

void Triangulation::buildVertexTriangles() {
    m_vertexTriangle.assign(m_points.size(), -1);
    for (int t = 0; t < slotCount(); ++t)
        if (alive(t))
            for (int i = 0; i < 3; ++i) m_vertexTriangle[m_triangles[t].vertices[i]] = t;
}

namespace {
// Interleaves the bits of x and y (16 each): the Morton (Z-order) index of a grid cell.
std::uint32_t mortonIndex(std::uint32_t x, std::uint32_t y) {
    auto spread = [](std::uint32_t v) {
        v = (v | (v << 8)) & 0x00FF00FFu;
        v = (v | (v << 4)) & 0x0F0F0F0Fu;
        v = (v | (v << 2)) & 0x33333333u;
        v = (v | (v << 1)) & 0x55555555u;
        return v;
    };
    return spread(x) | (spread(y) << 1);
}
}  // namespace

void Triangulation::renumberVertices(int fixedCount) {
    const int n = vertexCount();
    if (n - fixedCount < 2) return;
    Eigen::AlignedBox2d box;
    for (int v = fixedCount; v < n; ++v) box.extend(m_points[v]);
    const Vec2 extent = box.sizes().cwiseMax(std::numeric_limits<double>::min());
    std::vector<std::pair<std::uint32_t, int>> keys;
    keys.reserve(n - fixedCount);
    for (int v = fixedCount; v < n; ++v) {
        const Vec2 f = (m_points[v] - box.min()).cwiseQuotient(extent) * 65535.0;
        keys.push_back(
            {mortonIndex(static_cast<std::uint32_t>(f.x()), static_cast<std::uint32_t>(f.y())), v});
    }
    std::sort(keys.begin(), keys.end());
    std::vector<int> renumbered(n);
    for (int v = 0; v < fixedCount; ++v) renumbered[v] = v;
    std::vector<Vec2> points(m_points.begin(), m_points.begin() + fixedCount);
    std::vector<SymMetric> metrics(m_metrics.begin(), m_metrics.begin() + fixedCount);
    std::vector<double> roots(m_rootDeterminants.begin(),
                              m_rootDeterminants.begin() + fixedCount);
    for (const auto& [key, v] : keys) {
        renumbered[v] = static_cast<int>(points.size());
        points.push_back(m_points[v]);
        metrics.push_back(m_metrics[v]);
        roots.push_back(m_rootDeterminants[v]);
    }
    m_points = std::move(points);
    m_metrics = std::move(metrics);
    m_rootDeterminants = std::move(roots);
    for (int t = 0; t < slotCount(); ++t)
        if (alive(t))
            for (int i = 0; i < 3; ++i) m_triangles[t].vertices[i] = renumbered[m_triangles[t].vertices[i]];
    m_vertexTriangle.clear();
}

void Triangulation::compact() {
    // Counting sort of the live triangles by their smallest vertex: the triangles round a vertex
    // then sit near each other in memory, as the vertices (numbered along the front) do.
    const int n = slotCount();
    std::vector<int> start(m_points.size() + 1, 0);
    for (int t = 0; t < n; ++t)
        if (alive(t)) ++start[std::min({vertex(t, 0), vertex(t, 1), vertex(t, 2)}) + 1];
    for (std::size_t v = 0; v + 1 < start.size(); ++v) start[v + 1] += start[v];
    const int live = start.back();
    std::vector<int> renumbered(n, -1);
    for (int t = 0; t < n; ++t)
        if (alive(t)) renumbered[t] = start[std::min({vertex(t, 0), vertex(t, 1), vertex(t, 2)})]++;
    std::vector<TriangleRecord> records(live);
    for (int t = 0; t < n; ++t) {
        const int u = renumbered[t];
        if (u < 0) continue;
        records[u].flags = m_triangles[t].flags;
        for (int i = 0; i < 3; ++i) {
            records[u].vertices[i] = m_triangles[t].vertices[i];
            const int nb = m_triangles[t].neighbours[i];
            records[u].neighbours[i] = nb < 0 ? -1 : renumbered[nb];
        }
    }
    m_triangles = std::move(records);
    m_freeSlots.clear();
    if (!m_vertexTriangle.empty()) buildVertexTriangles();
}

std::vector<std::array<int, 3>> Triangulation::triangles() const {
    std::vector<std::array<int, 3>> out;
    out.reserve(m_triangles.size());
    for (int t = 0; t < slotCount(); ++t)
        if (alive(t))
            out.push_back({vertex(t, 0), vertex(t, 1), vertex(t, 2)});
    return out;
}

}  // namespace shellforge::frontal
