#pragma once
// The mutable triangulation behind meshFrontal (mesh/frontal_mesher.h): flat arrays of
// triangles with neighbour links and per-edge constrained flags, freed slots reused, and the
// metric cached per vertex. Topology decisions use the exact orientation predicate; metric
// in-circle tests are floating point (the metric itself is an approximation), and a cavity they
// produce is trimmed with exact orientation until it is star-shaped from the new point.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "geometry/predicates.h"
#include "geometry/types.h"

namespace shellforge::frontal {

// orientation(a, b, c) of geometry/predicates.h (exact sign), its floating-point filter inlined:
// the hot loops of the mesher call it millions of times and almost never need the exact
// fallback. The filter decides only where neither product can have under- or overflowed, with
// the same 6u relative error bound as predicates.cpp. O(1).
inline int orientationFiltered(const Vec2& a, const Vec2& b, const Vec2& c) {
    const double acx = a.x() - c.x(), bcx = b.x() - c.x();
    const double acy = a.y() - c.y(), bcy = b.y() - c.y();
    const double left = acx * bcy, right = acy * bcx;
    const double det = left - right;
    const double magnitude = std::fabs(left) + std::fabs(right);
    if (magnitude > 0x1p-900 && magnitude < 0x1p900) {
        const double bound = 6.6613381477509392e-16 * magnitude;  // 6 * 2^-53
        if (det > bound) return 1;
        if (-det > bound) return -1;
    }
    return orientation(a, b, c);
}

// A symmetric 2x2 metric [[a, b], [b, c]]: three doubles instead of Eigen's four.
struct SymMetric {
    double a = 1.0, b = 0.0, c = 1.0;
    double squaredLength(double dx, double dy) const {
        return a * dx * dx + 2.0 * b * dx * dy + c * dy * dy;
    }
    double determinant() const { return a * c - b * b; }
};

inline SymMetric mean(const SymMetric& p, const SymMetric& q) {
    return {0.5 * (p.a + q.a), 0.5 * (p.b + q.b), 0.5 * (p.c + q.c)};
}

// The upper-triangular factor U with U^T U = m, so |U d| is the metric length of d: chart
// vectors mapped by U are measured with the Euclidean norm. Requires m SPD.
struct MetricFrame {
    double u00 = 1.0, u01 = 0.0, u11 = 1.0;
    explicit MetricFrame(const SymMetric& m) {
        u00 = std::sqrt(m.a);
        u01 = m.b / u00;
        u11 = std::sqrt(std::max(0.0, m.c - u01 * u01));
    }
    Vec2 toUnit(const Vec2& d) const { return {u00 * d.x() + u01 * d.y(), u11 * d.y()}; }
    Vec2 fromUnit(const Vec2& y) const {
        const double dy = y.y() / u11;
        return {(y.x() - u01 * dy) / u00, dy};
    }
};

// The Lau-Lo shape measure in the metric, alpha~ (mesh/metric.h metricAlpha), on cached
// metrics: the smallest over the vertices of 2 sqrt(3) sqrt(det m_i) det[p1-p0, p2-p0] / sum l^2,
// at most 1; <= 0 for a triangle not counter-clockwise (floating point). O(1).
double metricAlpha(const Vec2& p0, const Vec2& p1, const Vec2& p2, const SymMetric& m0,
                   const SymMetric& m1, const SymMetric& m2);
// The same with the metrics' sqrt(det) given (r_i, cached per vertex): no square root.
inline double metricAlpha(const Vec2& p0, const Vec2& p1, const Vec2& p2, const SymMetric& m0,
                   const SymMetric& m1, const SymMetric& m2, double r0, double r1, double r2) {
    const double e01x = p1.x() - p0.x(), e01y = p1.y() - p0.y();
    const double e12x = p2.x() - p1.x(), e12y = p2.y() - p1.y();
    const double e20x = p0.x() - p2.x(), e20y = p0.y() - p2.y();
    const double area2 = e01x * (-e20y) - e01y * (-e20x);
    constexpr double kTwoSqrt3 = 3.4641016151377546;
    // Sum of the squared edge lengths in m = a Sxx + 2b Sxy + c Syy: the edges' moments once,
    // three products per metric.
    const double sxx = e01x * e01x + e12x * e12x + e20x * e20x;
    const double sxy = 2.0 * (e01x * e01y + e12x * e12y + e20x * e20y);
    const double syy = e01y * e01y + e12y * e12y + e20y * e20y;
    auto sum = [&](const SymMetric& m) { return m.a * sxx + m.b * sxy + m.c * syy; };
    const double s0 = sum(m0);
    if (!(s0 > 0.0)) return 0.0;
    // One metric for all three vertices (a uniform field): one evaluation, the same value.
    const bool same = m0.a == m1.a && m0.b == m1.b && m0.c == m1.c && m0.a == m2.a &&
                      m0.b == m2.b && m0.c == m2.c;
    if (same) return std::min(1.0, kTwoSqrt3 * r0 * area2 / s0);
    const double s1 = sum(m1), s2 = sum(m2);
    if (!(s1 > 0.0) || !(s2 > 0.0)) return 0.0;
    if (!(area2 > 0.0)) {
        return std::min({1.0, kTwoSqrt3 * r0 * area2 / s0, kTwoSqrt3 * r1 * area2 / s1,
                         kTwoSqrt3 * r2 * area2 / s2});
    }
    // The smallest r_i / s_i by cross-multiplication (all positive): one division.
    double r = r0, s = s0;
    if (r1 * s < r * s1) r = r1, s = s1;
    if (r2 * s < r * s2) r = r2, s = s2;
    return std::min(1.0, kTwoSqrt3 * r * area2 / s);
}

class Triangulation {
public:
    // Triangles (counter-clockwise) over `points`; `constrainedEdges` are undirected edges
    // (boundary and constraints) that are never crossed or flipped. O(n log n).
    void build(std::vector<Vec2> points, std::vector<SymMetric> metrics,
               const std::vector<std::array<int, 3>>& triangles,
               std::vector<std::array<int, 2>> constrainedEdges);

    int vertex(int t, int i) const { return m_triangles[t].vertices[i]; }
    // The triangle across the edge opposite vertex i, -1 on the domain's boundary.
    int neighbour(int t, int i) const { return m_triangles[t].neighbours[i]; }
    bool constrained(int t, int i) const { return (m_triangles[t].flags >> i) & 1u; }
    bool alive(int t) const { return m_triangles[t].flags & kAlive; }
    int slotCount() const { return static_cast<int>(m_triangles.size()); }
    // Changes each time slot t is given to a new triangle (modulo 2^16: enough to tell whether
    // one insertion reused the slot).
    std::uint32_t generation(int t) const { return m_triangles[t].generation; }

    const std::vector<Vec2>& points() const { return m_points; }
    const std::vector<SymMetric>& metrics() const { return m_metrics; }
    const Vec2& point(int v) const { return m_points[v]; }
    const SymMetric& metric(int v) const { return m_metrics[v]; }
    // sqrt(det metric(v)), cached: alpha~ needs it per vertex.
    double rootDeterminant(int v) const { return m_rootDeterminants[v]; }
    int vertexCount() const { return static_cast<int>(m_points.size()); }

    enum class Located { Inside, Outside, Degenerate };
    // Walks from triangle `start` to the one containing p (visibility walk, exact orientation,
    // deterministic rotation of the first edge tried). Inside: `triangle` holds p, strictly
    // inside (`second` = -1) or on its edge shared with `second`, an unconstrained edge.
    // Outside when the walk would cross a constrained edge or leave the triangulation;
    // Degenerate when p is on a vertex or a constrained edge, or the walk takes more than
    // `stepLimit` steps.
    Located locate(int start, const Vec2& p, int& triangle, int& second, int stepLimit);

    enum class Inserted { Yes, TooClose, Rejected };
    // Inserts p (metric m) into the triangulation by a Bowyer-Watson cavity grown from
    // `containing` and `second` (as locate() found them) across unconstrained edges, in m; the
    // cavity is trimmed until every boundary edge sees p strictly counter-clockwise. TooClose
    // when a cavity vertex is nearer than `minDistance` in m, Rejected when the cavity would
    // swallow a vertex. On success newTriangles() lists the fan. O(cavity size).
    Inserted insert(const Vec2& p, const SymMetric& m, int containing, int second,
                    double minDistance);
    const std::vector<int>& newTriangles() const { return m_newTriangles; }

    // Flips the edge opposite vertex i of t when the two triangles form a strictly convex
    // quad (exact orientation). Returns false (nothing changed) otherwise.
    bool canFlip(int t, int i, int& n, int& j) const;
    void flip(int t, int i, int n, int j);

    void movePoint(int v, const Vec2& p, const SymMetric& m) {
        m_points[v] = p;
        m_metrics[v] = m;
        m_rootDeterminants[v] = std::sqrt(std::max(0.0, m.determinant()));
    }
    // Room for this many vertices (and their triangles) in total, so the insertions do not
    // copy the arrays as they grow; untouched room costs no memory pages.
    void reserve(std::size_t vertices);
    // One triangle holding each vertex (kept current by flips), for walking round vertices.
    void buildVertexTriangles();
    int vertexTriangle(int v) const { return m_vertexTriangle[v]; }
    // Index of v in triangle t (t must hold v).
    int indexIn(int t, int v) const {
        return m_triangles[t].vertices[0] == v ? 0 : (m_triangles[t].vertices[1] == v ? 1 : 2);
    }

    // Renumbers the vertices from fixedCount on in Z-order of their positions (neighbours near
    // each other in memory); the first fixedCount keep their numbers. O(n log n).
    void renumberVertices(int fixedCount);
    // Drops freed slots and renumbers the triangles for memory locality (generations restart).
    // O(n).
    void compact();
    std::vector<std::array<int, 3>> triangles() const;
    std::vector<Vec2> takePoints() { return std::move(m_points); }

private:
    static constexpr std::uint8_t kAlive = 8;
    void setEdge(int t, int i, int n, bool isConstrained);
    int newSlot();
    bool inMetricCircle(int t, const Vec2& p, const MetricFrame& frame) const;

    std::vector<Vec2> m_points;
    std::vector<SymMetric> m_metrics;
    std::vector<double> m_rootDeterminants;
    // One record per slot, 32 bytes aligned: an insertion's cavity search reads a neighbour's
    // stamp, vertices, links and flags together, one cache line per triangle, not four.
    struct alignas(32) TriangleRecord {
        int vertices[3] = {0, 0, 0};
        int neighbours[3] = {-1, -1, -1};
        std::uint32_t mark = 0;  // cavity stamp of insert()
        std::uint16_t generation = 0;
        std::uint8_t flags = 0;  // bits 0-2: edge i constrained; bit 3: alive
    };
    static_assert(sizeof(TriangleRecord) == 32);
    std::vector<TriangleRecord> m_triangles;
    std::vector<int> m_freeSlots;
    std::vector<int> m_vertexTriangle;

    // Scratch of insert(), reused so an insertion allocates nothing in the steady state.
    std::uint32_t m_stamp = 0;
    std::vector<int> m_cavity, m_newTriangles, m_fanByStart;
    struct BoundaryEdge {
        int a, b, outside, outsideEdge;
        bool isConstrained;
    };
    std::vector<BoundaryEdge> m_boundary;
    std::uint32_t m_walkSeed = 12345u;
};

}  // namespace shellforge::frontal
