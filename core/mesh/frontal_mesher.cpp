#include "mesh/frontal_mesher.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "geometry/format.h"
#include "geometry/stopwatch.h"
#include "mesh/constrained_triangulation.h"
#include "mesh/internal/frontal_enhancement.h"
#include "mesh/internal/frontal_triangulation.h"

namespace shellforge {
namespace {

using frontal::MetricFrame;
using frontal::SymMetric;
using frontal::Triangulation;

constexpr double kSqrt3 = 1.7320508075688772;
// A triangle whose metric circumradius is below this many times the ideal 1/sqrt(3) is
// accepted: small enough that no oversized triangle is left behind the front, large enough that
// the front does not stop to refine triangles that are merely a little big (tuned).
constexpr double kAcceptedRatio = 1.5;
// A new node nearer than this (metric length) to a vertex of its cavity is not inserted.
constexpr double kMinDistance = 0.6;
// The walk to a new node is local (about one triangle); far longer means something is wrong.
constexpr int kWalkLimit = 4096;
// Triangles below this alpha~ after the enhancement cycles get the targeted last step.


std::string formatPoint2(const Vec2& p) {
    return "(" + formatNumber(p.x(), 10) + ", " + formatNumber(p.y(), 10) + ")";
}

SymMetric checkedMetric(const MetricField2& field, const Vec2& p) {
    const Metric2 m = field.at(p);
    const SymMetric s{m(0, 0), 0.5 * (m(0, 1) + m(1, 0)), m(1, 1)};
    if (!std::isfinite(s.a) || !std::isfinite(s.b) || !std::isfinite(s.c) || !(s.a > 0.0) ||
        !(s.determinant() > 0.0)) {
        throw MeshingError("the metric at " + formatPoint2(p) +
                           " is not finite and positive definite: [[" + formatNumber(m(0, 0), 6) +
                           ", " + formatNumber(m(0, 1), 6) + "], [" + formatNumber(m(1, 0), 6) +
                           ", " + formatNumber(m(1, 1), 6) + "]]");
    }
    return s;
}

SymMetric triangleMetric(const Triangulation& tr, int t) {
    const SymMetric &m0 = tr.metric(tr.vertex(t, 0)), &m1 = tr.metric(tr.vertex(t, 1)),
                    &m2 = tr.metric(tr.vertex(t, 2));
    constexpr double kThird = 1.0 / 3.0;
    return {kThird * (m0.a + m1.a + m2.a), kThird * (m0.b + m1.b + m2.b),
            kThird * (m0.c + m1.c + m2.c)};
}

// The square of the metric circumradius over the ideal 1/sqrt(3) (1 for the unit equilateral
// triangle), in the mean of the vertices' metrics: R = l0 l1 l2 / (4 area), area in the metric.
// Squared, so no square root: it only orders the front and is compared with kAcceptedRatio^2.
double squaredSizeRatio(const Triangulation& tr, int t) {
    const Vec2 &p0 = tr.point(tr.vertex(t, 0)), &p1 = tr.point(tr.vertex(t, 1)),
               &p2 = tr.point(tr.vertex(t, 2));
    const SymMetric m = triangleMetric(tr, t);
    const Vec2 e0 = p2 - p1, e1 = p0 - p2, e2 = p1 - p0;
    const double area2 = e2.x() * (-e1.y()) - e2.y() * (-e1.x());
    const double determinant = m.determinant();
    if (!(area2 > 0.0) || !(determinant > 0.0)) return 1e300;
    const double product = m.squaredLength(e0.x(), e0.y()) * m.squaredLength(e1.x(), e1.y()) *
                           m.squaredLength(e2.x(), e2.y());
    return 3.0 * product / (4.0 * determinant * area2 * area2);
}

// The advancing front (Rebay): the active triangle most oversized is replaced by the node
// that makes an equilateral unit triangle on its front edge.
class Front {
public:
    Front(Triangulation& tr, const MetricField2& field, std::size_t maxNodes)
        : m_tr(tr), m_field(field), m_maxNodes(maxNodes) {}

    void run() {
        const int slots = m_tr.slotCount();
        m_ratio.resize(slots);
        m_accepted.resize(slots);
        m_heapPosition.assign(slots, -1);
        for (int t = 0; t < slots; ++t) {
            m_ratio[t] = squaredSizeRatio(m_tr, t);
            m_accepted[t] = m_ratio[t] < kAcceptedRatio * kAcceptedRatio;
        }
        for (int t = 0; t < slots; ++t) pushIfActive(t);
        while (!m_heap.empty()) {
            const int t = m_heap.front().triangle;
            removeFromHeap(t);
            advance(t);
        }
    }

private:
    // The active triangles in a binary max-heap on the size ratio (ties: the lower slot first),
    // indexed by slot so a triangle that is destroyed or accepted leaves it at once: the heap
    // stays the size of the front, not of every triangle ever queued.
    struct HeapEntry {
        double ratio;  // squared size ratio, kept here, not looked up per slot: the sifts touch only the heap
        int triangle;
    };
    static bool before(const HeapEntry& s, const HeapEntry& t) {
        return s.ratio != t.ratio ? s.ratio > t.ratio : s.triangle < t.triangle;
    }
    void place(std::size_t k, const HeapEntry& e) {
        m_heap[k] = e;
        m_heapPosition[e.triangle] = static_cast<int>(k);
    }
    void siftUp(std::size_t k) {
        const HeapEntry e = m_heap[k];
        while (k > 0) {
            const std::size_t parent = (k - 1) / 2;
            if (!before(e, m_heap[parent])) break;
            place(k, m_heap[parent]);
            k = parent;
        }
        place(k, e);
    }
    void siftDown(std::size_t k) {
        const HeapEntry e = m_heap[k];
        for (;;) {
            std::size_t child = 2 * k + 1;
            if (child >= m_heap.size()) break;
            if (child + 1 < m_heap.size() && before(m_heap[child + 1], m_heap[child])) ++child;
            if (!before(m_heap[child], e)) break;
            place(k, m_heap[child]);
            k = child;
        }
        place(k, e);
    }
    void removeFromHeap(int t) {
        const int k = m_heapPosition[t];
        if (k < 0) return;
        m_heapPosition[t] = -1;
        const HeapEntry last = m_heap.back();
        m_heap.pop_back();
        if (last.triangle == t) return;
        place(static_cast<std::size_t>(k), last);
        siftUp(static_cast<std::size_t>(k));
        siftDown(static_cast<std::size_t>(m_heapPosition[last.triangle]));
    }

    bool isFrontEdge(int t, int i) const {
        if (m_tr.constrained(t, i)) return true;
        const int n = m_tr.neighbour(t, i);
        return n >= 0 && m_accepted[n];
    }

    void pushIfActive(int t) {
        if (m_accepted[t] || m_heapPosition[t] >= 0) return;
        if (!isFrontEdge(t, 0) && !isFrontEdge(t, 1) && !isFrontEdge(t, 2)) return;
        m_heap.push_back({m_ratio[t], t});
        siftUp(m_heap.size() - 1);
    }

    void accept(int t) {
        m_accepted[t] = 1;
        removeFromHeap(t);
        for (int i = 0; i < 3; ++i) {
            const int n = m_tr.neighbour(t, i);
            if (n >= 0 && !m_tr.constrained(t, i)) pushIfActive(n);
        }
    }

    // The new node on the front edge i of t: on the edge's perpendicular bisector in the
    // edge's metric, at the height giving a triangle of circumradius max(ideal, half the
    // edge), and no farther than the far side of t's circumcircle (so t is in the cavity).
    Vec2 frontPoint(int t, int i) const {
        const int a = m_tr.vertex(t, (i + 1) % 3), b = m_tr.vertex(t, (i + 2) % 3),
                  c = m_tr.vertex(t, i);
        const MetricFrame frame(frontal::mean(m_tr.metric(a), m_tr.metric(b)));
        const Vec2 pa = m_tr.point(a);
        const Vec2 ub = frame.toUnit(m_tr.point(b) - pa), uc = frame.toUnit(m_tr.point(c) - pa);
        const double length = ub.norm(), half = 0.5 * length;
        const Vec2 mid = 0.5 * ub, normal = Vec2(-ub.y(), ub.x()) / length;
        // Circumcentre of (0, ub, uc).
        const double d = 2.0 * (ub.x() * uc.y() - ub.y() * uc.x());
        const double bb = ub.squaredNorm(), cc = uc.squaredNorm();
        const Vec2 centre((uc.y() * bb - ub.y() * cc) / d, (ub.x() * cc - uc.x() * bb) / d);
        const double q = (centre - mid).dot(normal), radius = centre.norm();
        double rho = std::max(1.0 / kSqrt3, half);
        if (q > 0.0) rho = std::min(rho, (half * half + q * q) / (2.0 * q));
        double height = rho + std::sqrt(std::max(0.0, rho * rho - half * half));
        height = std::min(height, 0.999 * (q + radius));
        return pa + frame.fromUnit(mid + height * normal);
    }

    void advance(int t) {
        int front = -1;
        double shortest = 0.0;
        for (int i = 0; i < 3; ++i) {
            if (!isFrontEdge(t, i)) continue;
            const int a = m_tr.vertex(t, (i + 1) % 3), b = m_tr.vertex(t, (i + 2) % 3);
            const Vec2 d = m_tr.point(b) - m_tr.point(a);
            const double l =
                frontal::mean(m_tr.metric(a), m_tr.metric(b)).squaredLength(d.x(), d.y());
            if (front < 0 || l < shortest) front = i, shortest = l;
        }
        // Its accepted neighbour was swallowed by a cavity since t was queued: no longer on
        // the front; it is queued again when a neighbour is accepted.
        if (front < 0) return;
        const Vec2 p = frontPoint(t, front);
        int containing = -1, second = -1;
        if (!std::isfinite(p.x()) || !std::isfinite(p.y()) ||
            m_tr.locate(t, p, containing, second, kWalkLimit) != Triangulation::Located::Inside) {
            accept(t);
            return;
        }
        const SymMetric m = checkedMetric(m_field, p);
        if (static_cast<std::size_t>(m_tr.vertexCount()) + 1 > m_maxNodes) throwTooManyNodes();
        const std::uint32_t generation = m_tr.generation(t);
        if (m_tr.insert(p, m, containing, second, kMinDistance) != Triangulation::Inserted::Yes) {
            accept(t);
            return;
        }
        const std::size_t slots = static_cast<std::size_t>(m_tr.slotCount());
        m_accepted.resize(slots, 0);
        m_ratio.resize(slots, 0.0);
        m_heapPosition.resize(slots, -1);
        const std::vector<int>& fan = m_tr.newTriangles();
        for (const int n : fan) {
            removeFromHeap(n);  // the slot held a cavity triangle
            m_ratio[n] = squaredSizeRatio(m_tr, n);
            m_accepted[n] = m_ratio[n] < kAcceptedRatio * kAcceptedRatio;
        }
        for (const int n : fan) {
            pushIfActive(n);
            const int outside = m_tr.neighbour(n, 2);
            if (m_accepted[n] && outside >= 0 && !m_tr.constrained(n, 2)) pushIfActive(outside);
        }
        // t outside the cavity (its circumcircle in the new node's metric missed the node):
        // accepted as it is, so the front cannot stall on it.
        if (m_tr.alive(t) && m_tr.generation(t) == generation && !m_accepted[t]) accept(t);
    }

    [[noreturn]] void throwTooManyNodes() const {
        // What the metric asks for: the nodes so far plus half a node per unit equilateral
        // triangle's worth of metric area still to be meshed.
        double area = 0.0;
        for (int t = 0; t < m_tr.slotCount(); ++t) {
            if (!m_tr.alive(t) || m_accepted[t]) continue;
            const Vec2 &p0 = m_tr.point(m_tr.vertex(t, 0)), &p1 = m_tr.point(m_tr.vertex(t, 1)),
                       &p2 = m_tr.point(m_tr.vertex(t, 2));
            const Vec2 e1 = p1 - p0, e2 = p2 - p0;
            area += 0.5 * (e1.x() * e2.y() - e1.y() * e2.x()) *
                    std::sqrt(triangleMetric(m_tr, t).determinant());
        }
        const double wanted = m_tr.vertexCount() + area / (kSqrt3 / 4.0) / 2.0;
        throw MeshingError("the metric asks for about " + formatNumber(wanted, 3) +
                           " nodes, more than the limit of " + std::to_string(m_maxNodes) +
                           " (FrontalOptions::maxNodes)");
    }

    Triangulation& m_tr;
    const MetricField2& m_field;
    std::size_t m_maxNodes;
    std::vector<std::uint8_t> m_accepted;
    std::vector<double> m_ratio;
    std::vector<HeapEntry> m_heap;
    std::vector<int> m_heapPosition;
};

// The nodes the metric asks for, from the initial triangulation's metric area (a unit
// equilateral triangle per sqrt(3)/4 of it, a node per two triangles) and its vertices; at most
// maxNodes. Only sizes the arrays: a wrong guess costs a copy or unused room.
std::size_t expectedNodes(const Triangulation& tr, std::size_t maxNodes) {
    double area = 0.0;
    for (int t = 0; t < tr.slotCount(); ++t) {
        const Vec2 &p0 = tr.point(tr.vertex(t, 0)), &p1 = tr.point(tr.vertex(t, 1)), &p2 = tr.point(tr.vertex(t, 2));
        const Vec2 e1 = p1 - p0, e2 = p2 - p0;
        area += 0.5 * std::abs(e1.x() * e2.y() - e1.y() * e2.x()) * std::sqrt(std::max(0.0, triangleMetric(tr, t).determinant()));
    }
    const double nodes = 1.1 * (tr.vertexCount() + area / (kSqrt3 / 4.0) / 2.0) + 16.0;
    return std::isfinite(nodes) ? std::size_t(std::min(nodes, double(maxNodes))) : std::size_t(tr.vertexCount());
}

SymMetric metricThunk(const void* context, const Vec2& p) {
    return checkedMetric(*static_cast<const MetricField2*>(context), p);
}

}  // namespace

FrontalResult meshFrontal(const FrontalDomain& domain, const MetricField2& metric,
                          const FrontalOptions& options) {
    const auto start = SteadyClock::now();
    const PlanarDomain planar{domain.points, domain.boundary, domain.constraints};
    const std::vector<std::array<int, 3>> initial = triangulateDomain(planar);
    if (domain.points.size() > options.maxNodes) {
        throw MeshingError("the domain has " + std::to_string(domain.points.size()) +
                           " boundary and constraint nodes, more than the limit of " +
                           std::to_string(options.maxNodes) + " (FrontalOptions::maxNodes)");
    }
    std::vector<SymMetric> metrics;
    metrics.reserve(domain.points.size());
    for (const Vec2& p : domain.points) metrics.push_back(checkedMetric(metric, p));
    std::vector<std::array<int, 2>> constrained = domain.boundary;
    constrained.insert(constrained.end(), domain.constraints.begin(), domain.constraints.end());

    Triangulation tr;
    tr.build(domain.points, std::move(metrics), initial, std::move(constrained));
    tr.reserve(expectedNodes(tr, options.maxNodes));
    Front(tr, metric, options.maxNodes).run();
    FrontalResult result;
    result.times.front = secondsSince(start);

    const auto enhancementStart = SteadyClock::now();
    const int fixed = static_cast<int>(domain.points.size());
    tr.renumberVertices(fixed);
    tr.compact();
    tr.buildVertexTriangles();
    // Every vertex is looked at in the first cycle, then only those near a change.
    std::vector<char> active(tr.vertexCount(), 1), changed(tr.vertexCount(), 0);
    frontal::TriangleQualities qualities;
    qualities.compute(tr);
    for (int cycle = 0; cycle < options.enhancementCycles; ++cycle) {
        frontal::swapDiagonals(tr, qualities, 8, active, changed);
        frontal::smoothMetricLength(tr, qualities, fixed, metricThunk, &metric, active, changed);
        frontal::smoothQuality(tr, qualities, fixed, metricThunk, &metric, active, changed);
        active.swap(changed);
        std::fill(changed.begin(), changed.end(), 0);
    }
    if (options.enhancementCycles > 0) {
        frontal::swapDiagonals(tr, qualities, 8, active, changed);
        frontal::improveWorst(tr, qualities, fixed, metricThunk, &metric, options.worstAlpha, 4);
    }
    result.triangles = tr.triangles();
    result.points = tr.takePoints();
    result.times.enhancement = secondsSince(enhancementStart);
    return result;
}

}  // namespace shellforge
