#include "mesh/internal/frontal_enhancement.h"

#include "geometry/predicates.h"

namespace shellforge::frontal {
namespace {

double triangleAlpha(const Triangulation& mesh, int a, int b, int c) {
    return metricAlpha(mesh.point(a), mesh.point(b), mesh.point(c), mesh.metric(a), mesh.metric(b), mesh.metric(c));
}

// The ring of a free vertex: the triangles round it counter-clockwise and, for each, the edge
// (a, b) opposite the vertex. False when the ring is not closed (a vertex on the boundary).
struct Ring {
    std::vector<int> first, second;
    bool collect(const Triangulation& mesh, int v) {
        first.clear();
        second.clear();
        const int start = mesh.vertexTriangle(v);
        if (start < 0) return false;
        int t = start;
        do {
            const int i = mesh.indexIn(t, v);
            first.push_back(mesh.vertex(t, (i + 1) % 3));
            second.push_back(mesh.vertex(t, (i + 2) % 3));
            t = mesh.neighbour(t, (i + 1) % 3);
            if (t < 0 || first.size() > 64) return false;
        } while (t != start);
        return true;
    }
    // Smallest alpha~ of the ring's triangles with the vertex at p (metric m); <= 0 when one is
    // not strictly counter-clockwise (exact orientation).
    double worstAlpha(const Triangulation& mesh, const Vec2& p, const SymMetric& m, bool exact) const {
        double worst = 1.0;
        for (std::size_t k = 0; k < first.size(); ++k) {
            const int a = first[k], b = second[k];
            if (exact && orientation(p, mesh.point(a), mesh.point(b)) <= 0) return 0.0;
            worst = std::min(worst, metricAlpha(p, mesh.point(a), mesh.point(b), m, mesh.metric(a), mesh.metric(b)));
        }
        return worst;
    }
};

}  // namespace

int swapDiagonals(Triangulation& mesh, int maxPasses) {
    int total = 0;
    for (int pass = 0; pass < maxPasses; ++pass) {
        int flips = 0;
        for (int t = 0; t < mesh.slotCount(); ++t) {
            if (!mesh.alive(t)) continue;
            for (int i = 0; i < 3; ++i) {
                const int n0 = mesh.neighbour(t, i);
                if (n0 < t || mesh.constrained(t, i)) continue;
                const int p = mesh.vertex(t, i), q = mesh.vertex(t, (i + 1) % 3), r = mesh.vertex(t, (i + 2) % 3);
                int j = 0;
                while (mesh.neighbour(n0, j) != t) ++j;
                const int s = mesh.vertex(n0, j);
                const double before = std::min(triangleAlpha(mesh, p, q, r), triangleAlpha(mesh, s, r, q));
                const double after = std::min(triangleAlpha(mesh, p, q, s), triangleAlpha(mesh, p, s, r));
                // A relative margin so two equally good diagonals do not flip back and forth.
                if (!(after > before * (1.0 + 1e-9) + 1e-12)) continue;
                int n, jj;
                if (!mesh.canFlip(t, i, n, jj)) continue;
                mesh.flip(t, i, n, jj);
                ++flips;
                break;  // t changed: its edges are looked at again next pass
            }
        }
        total += flips;
        if (flips == 0) break;
    }
    return total;
}

int smoothMetricLength(Triangulation& mesh, int fixedCount, MetricAt metricAt, const void* context) {
    Ring ring;
    int moves = 0;
    for (int v = fixedCount; v < mesh.vertexCount(); ++v) {
        if (!ring.collect(mesh, v)) continue;
        const Vec2 p = mesh.point(v);
        const SymMetric& mv = mesh.metric(v);
        Vec2 sum(0.0, 0.0);
        double weights = 0.0;
        for (const int q : ring.first) {
            const Vec2 d = mesh.point(q) - p;
            const double w = std::sqrt(mean(mv, mesh.metric(q)).squaredLength(d.x(), d.y()));
            sum += w * mesh.point(q);
            weights += w;
        }
        if (!(weights > 0.0)) continue;
        const Vec2 target = sum / weights;
        const SymMetric mt = metricAt(context, target);
        const double now = ring.worstAlpha(mesh, p, mv, false);
        const double then = ring.worstAlpha(mesh, target, mt, true);
        // Lengths, not shape, drive this stage; the bound only stops it spoiling a good node.
        if (then > 0.0 && then >= std::min(now, 0.8 * now + 0.1)) {
            mesh.movePoint(v, target, mt);
            ++moves;
        }
    }
    return moves;
}

int smoothQuality(Triangulation& mesh, int fixedCount, MetricAt metricAt, const void* context) {
    Ring ring;
    int moves = 0;
    constexpr double kHeight = 0.8660254037844386;  // sqrt(3) / 2
    for (int v = fixedCount; v < mesh.vertexCount(); ++v) {
        if (!ring.collect(mesh, v)) continue;
        const Vec2 p = mesh.point(v);
        const SymMetric& mv = mesh.metric(v);
        Vec2 sum(0.0, 0.0);
        for (std::size_t k = 0; k < ring.first.size(); ++k) {
            const int a = ring.first[k], b = ring.second[k];
            // The apex of the triangle on (a, b) equilateral in the edge's metric, on p's side.
            const MetricFrame frame(mean(mesh.metric(a), mesh.metric(b)));
            const Vec2 e = frame.toUnit(mesh.point(b) - mesh.point(a));
            const Vec2 apex = 0.5 * e + kHeight * Vec2(-e.y(), e.x());
            sum += mesh.point(a) + frame.fromUnit(apex);
        }
        const Vec2 ideal = sum / static_cast<double>(ring.first.size());
        const double now = ring.worstAlpha(mesh, p, mv, false);
        for (const double step : {1.0, 0.5}) {
            const Vec2 target = p + step * (ideal - p);
            const SymMetric mt = metricAt(context, target);
            if (ring.worstAlpha(mesh, target, mt, true) > now) {
                mesh.movePoint(v, target, mt);
                ++moves;
                break;
            }
        }
    }
    return moves;
}

}  // namespace shellforge::frontal
