#include "mesh/internal/frontal_enhancement.h"

#include "geometry/predicates.h"

namespace shellforge::frontal {
namespace {

double triangleAlpha(const Triangulation& mesh, int a, int b, int c) {
    return metricAlpha(mesh.point(a), mesh.point(b), mesh.point(c), mesh.metric(a), mesh.metric(b),
                       mesh.metric(c));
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
    double worstAlpha(const Triangulation& mesh, const Vec2& p, const SymMetric& m,
                      bool exact) const {
        double worst = 1.0;
        for (std::size_t k = 0; k < first.size(); ++k) {
            const int a = first[k], b = second[k];
            if (exact && orientation(p, mesh.point(a), mesh.point(b)) <= 0) return 0.0;
            worst = std::min(worst, metricAlpha(p, mesh.point(a), mesh.point(b), m, mesh.metric(a),
                                                mesh.metric(b)));
        }
        return worst;
    }
};

// A move of more than this metric length is a change the vertex's neighbours should react to
// in the next cycle; smaller ones are the smoothing settling.
constexpr double kSignificantMove = 0.02;

void noteMove(const Triangulation& mesh, const Ring& ring, int v, const Vec2& from, const Vec2& to,
              std::vector<char>& changed) {
    const Vec2 d = to - from;
    if (mesh.metric(v).squaredLength(d.x(), d.y()) < kSignificantMove * kSignificantMove) return;
    changed[v] = 1;
    for (const int q : ring.first) changed[q] = 1;
}

}  // namespace

int swapDiagonals(Triangulation& mesh, int maxPasses, const std::vector<char>& active,
                  std::vector<char>& changedVertices) {
    const int slots = mesh.slotCount();
    std::vector<double> alpha(slots, 0.0);
    // A pass looks only at edges of triangles that changed in the pass before.
    std::vector<char> dirty(slots, 0), changed(slots, 0);
    for (int t = 0; t < slots; ++t) {
        if (!mesh.alive(t)) continue;
        const int a = mesh.vertex(t, 0), b = mesh.vertex(t, 1), c = mesh.vertex(t, 2);
        dirty[t] = active[a] | active[b] | active[c] | changedVertices[a] | changedVertices[b] |
                   changedVertices[c];
        if (dirty[t]) alpha[t] = triangleAlpha(mesh, a, b, c);
    }
    int total = 0;
    for (int pass = 0; pass < maxPasses; ++pass) {
        int flips = 0;
        for (int t = 0; t < slots; ++t) {
            if (!mesh.alive(t)) continue;
            for (int i = 0; i < 3; ++i) {
                const int n0 = mesh.neighbour(t, i);
                if (n0 < t || mesh.constrained(t, i) || !(dirty[t] || dirty[n0])) continue;
                // A clean neighbour's alpha has not been computed yet.
                if (!dirty[t] && !(alpha[t] > 0.0))
                    alpha[t] = triangleAlpha(mesh, mesh.vertex(t, 0), mesh.vertex(t, 1),
                                             mesh.vertex(t, 2));
                if (!dirty[n0] && !(alpha[n0] > 0.0))
                    alpha[n0] = triangleAlpha(mesh, mesh.vertex(n0, 0), mesh.vertex(n0, 1),
                                              mesh.vertex(n0, 2));
                const int p = mesh.vertex(t, i), q = mesh.vertex(t, (i + 1) % 3),
                          r = mesh.vertex(t, (i + 2) % 3);
                int j = 0;
                while (mesh.neighbour(n0, j) != t) ++j;
                const int s = mesh.vertex(n0, j);
                const double before = std::min(alpha[t], alpha[n0]);
                const double first = triangleAlpha(mesh, p, q, s);
                // A relative margin so two equally good diagonals do not flip back and forth.
                const double needed = before * (1.0 + 1e-9) + 1e-12;
                if (!(first > needed)) continue;
                const double second = triangleAlpha(mesh, p, s, r);
                if (!(second > needed)) continue;
                int n, jj;
                if (!mesh.canFlip(t, i, n, jj)) continue;
                mesh.flip(t, i, n, jj);  // t = (p, q, s), n = (p, s, r)
                alpha[t] = first;
                alpha[n] = second;
                changed[t] = changed[n] = 1;
                changedVertices[p] = changedVertices[q] = changedVertices[r] = changedVertices[s] =
                    1;
                ++flips;
                break;  // t changed: its edges are looked at again next pass
            }
        }
        total += flips;
        if (flips == 0) break;
        dirty.swap(changed);
        std::fill(changed.begin(), changed.end(), 0);
    }
    return total;
}

int smoothMetricLength(Triangulation& mesh, int fixedCount, MetricAt metricAt, const void* context,
                       const std::vector<char>& active, std::vector<char>& changed) {
    Ring ring;
    int moves = 0;
    for (int v = fixedCount; v < mesh.vertexCount(); ++v) {
        if (!(active[v] || changed[v]) || !ring.collect(mesh, v)) continue;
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
            noteMove(mesh, ring, v, p, target, changed);
            mesh.movePoint(v, target, mt);
            ++moves;
        }
    }
    return moves;
}

int smoothQuality(Triangulation& mesh, int fixedCount, MetricAt metricAt, const void* context,
                  const std::vector<char>& active, std::vector<char>& changed) {
    Ring ring;
    int moves = 0;
    constexpr double kHeight = 0.8660254037844386;  // sqrt(3) / 2
    for (int v = fixedCount; v < mesh.vertexCount(); ++v) {
        if (!(active[v] || changed[v]) || !ring.collect(mesh, v)) continue;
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
                noteMove(mesh, ring, v, p, target, changed);
                mesh.movePoint(v, target, mt);
                ++moves;
                break;
            }
        }
    }
    return moves;
}

}  // namespace shellforge::frontal
