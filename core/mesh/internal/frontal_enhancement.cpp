#include "mesh/internal/frontal_enhancement.h"

#include "geometry/predicates.h"

namespace shellforge::frontal {
namespace {

double triangleAlpha(const Triangulation& mesh, int a, int b, int c) {
    return metricAlpha(mesh.point(a), mesh.point(b), mesh.point(c), mesh.metric(a), mesh.metric(b),
                       mesh.metric(c), mesh.rootDeterminant(a), mesh.rootDeterminant(b),
                       mesh.rootDeterminant(c));
}

double slotAlpha(const Triangulation& mesh, int t) {
    return triangleAlpha(mesh, mesh.vertex(t, 0), mesh.vertex(t, 1), mesh.vertex(t, 2));
}

// The ring of a free vertex: the triangles round it counter-clockwise and, for each, the edge
// (a, b) opposite the vertex. False when the ring is not closed (a vertex on the boundary).
struct Ring {
    std::vector<int> triangles, first, second;
    std::vector<double> trial;  // alpha~ of each ring triangle at the last point tried
    bool collect(const Triangulation& mesh, int v) {
        triangles.clear();
        first.clear();
        second.clear();
        const int start = mesh.vertexTriangle(v);
        if (start < 0) return false;
        int t = start;
        do {
            const int i = mesh.indexIn(t, v);
            triangles.push_back(t);
            first.push_back(mesh.vertex(t, (i + 1) % 3));
            second.push_back(mesh.vertex(t, (i + 2) % 3));
            t = mesh.neighbour(t, (i + 1) % 3);
            if (t < 0 || first.size() > 64) return false;
        } while (t != start);
        trial.resize(triangles.size());
        return true;
    }
    // Smallest cached alpha~ of the ring's triangles: the vertex where it is.
    double currentWorst(const TriangleQualities& q) const {
        double worst = 1.0;
        for (const int t : triangles) worst = std::min(worst, q.alpha[t]);
        return worst;
    }
    // Smallest alpha~ of the ring's triangles with the vertex at p (metric m, sqrt(det) root),
    // floating point, each kept in `trial`. A caller keeping the point checks valid() first.
    double trialWorst(const Triangulation& mesh, const Vec2& p, const SymMetric& m, double root) {
        double worst = 1.0;
        for (std::size_t k = 0; k < first.size(); ++k) {
            const int a = first[k], b = second[k];
            trial[k] = metricAlpha(p, mesh.point(a), mesh.point(b), m, mesh.metric(a),
                                   mesh.metric(b), root, mesh.rootDeterminant(a),
                                   mesh.rootDeterminant(b));
            worst = std::min(worst, trial[k]);
        }
        return worst;
    }
    // Every ring triangle strictly counter-clockwise with the vertex at p (exact orientation):
    // asked only of a point about to be kept, so rejected trials cost no exact predicate.
    bool valid(const Triangulation& mesh, const Vec2& p) const {
        for (std::size_t k = 0; k < first.size(); ++k)
            if (orientationFiltered(p, mesh.point(first[k]), mesh.point(second[k])) <= 0) return false;
        return true;
    }
    // Moves v to p (the point trialWorst saw last) and records the ring's new alphas.
    void commit(Triangulation& mesh, TriangleQualities& q, int v, const Vec2& p,
                const SymMetric& m) const {
        mesh.movePoint(v, p, m);
        for (std::size_t k = 0; k < triangles.size(); ++k) q.alpha[triangles[k]] = trial[k];
    }
};

double rootOf(const SymMetric& m) { return std::sqrt(std::max(0.0, m.determinant())); }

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

// The flip of edge i of t when it raises the smaller alpha~ of the two triangles by a relative
// margin (so two equally good diagonals do not flip back and forth). On a flip, t and the
// neighbour returned in `other` hold the new triangles, their alphas recorded.
bool flipIfBetter(Triangulation& mesh, TriangleQualities& q, int t, int i, int& other) {
    const int n0 = mesh.neighbour(t, i);
    if (n0 < 0 || mesh.constrained(t, i)) return false;
    const int p = mesh.vertex(t, i), q1 = mesh.vertex(t, (i + 1) % 3),
              r = mesh.vertex(t, (i + 2) % 3);
    int j = 0;
    while (mesh.neighbour(n0, j) != t) ++j;
    const int s = mesh.vertex(n0, j);
    const double before = std::min(q.alpha[t], q.alpha[n0]);
    const double needed = before * (1.0 + 1e-9) + 1e-12;
    const double first = triangleAlpha(mesh, p, q1, s);
    if (!(first > needed)) return false;
    const double second = triangleAlpha(mesh, p, s, r);
    if (!(second > needed)) return false;
    int n, jj;
    if (!mesh.canFlip(t, i, n, jj)) return false;
    mesh.flip(t, i, n, jj);  // t = (p, q, s), n = (p, s, r)
    q.alpha[t] = first;
    q.alpha[n] = second;
    other = n;
    return true;
}

}  // namespace

void TriangleQualities::compute(const Triangulation& mesh) {
    alpha.assign(mesh.slotCount(), 1.0);
    for (int t = 0; t < mesh.slotCount(); ++t)
        if (mesh.alive(t)) alpha[t] = slotAlpha(mesh, t);
}

int swapDiagonals(Triangulation& mesh, TriangleQualities& qualities, int maxPasses,
                  const std::vector<char>& active, std::vector<char>& changedVertices) {
    const int slots = mesh.slotCount();
    // A pass looks only at edges of triangles that changed in the pass before.
    std::vector<char> dirty(slots, 0), changed(slots, 0);
    for (int t = 0; t < slots; ++t) {
        if (!mesh.alive(t)) continue;
        const int a = mesh.vertex(t, 0), b = mesh.vertex(t, 1), c = mesh.vertex(t, 2);
        dirty[t] = active[a] | active[b] | active[c] | changedVertices[a] | changedVertices[b] |
                   changedVertices[c];
    }
    int total = 0;
    for (int pass = 0; pass < maxPasses; ++pass) {
        int flips = 0;
        for (int t = 0; t < slots; ++t) {
            if (!mesh.alive(t)) continue;
            for (int i = 0; i < 3; ++i) {
                const int n0 = mesh.neighbour(t, i);
                if (n0 < t || !(dirty[t] || dirty[n0])) continue;
                int n;
                if (!flipIfBetter(mesh, qualities, t, i, n)) continue;
                changed[t] = changed[n] = 1;
                // t = (p, q, s), n = (p, s, r) now: the quad's four vertices.
                for (int k = 0; k < 3; ++k) changedVertices[mesh.vertex(t, k)] = 1;
                changedVertices[mesh.vertex(n, 2)] = 1;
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

int smoothMetricLength(Triangulation& mesh, TriangleQualities& qualities, int fixedCount,
                       MetricAt metricAt, const void* context, const std::vector<char>& active,
                       std::vector<char>& changed) {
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
        const double now = ring.currentWorst(qualities);
        const double then = ring.trialWorst(mesh, target, mt, rootOf(mt));
        // Lengths, not shape, drive this stage; the bound only stops it spoiling a good node.
        if (then > 0.0 && then >= std::min(now, 0.8 * now + 0.1) && ring.valid(mesh, target)) {
            noteMove(mesh, ring, v, p, target, changed);
            ring.commit(mesh, qualities, v, target, mt);
            ++moves;
        }
    }
    return moves;
}

namespace {
constexpr double kHeight = 0.8660254037844386;  // sqrt(3) / 2

// The mean of the apexes making each ring triangle equilateral in its edge's metric M, on the
// vertex's side: a + e/2 + h U^-1 R U e with U^T U = M and R the quarter turn, and
// U^-1 R U = adj(M) R / sqrt(det M), so one square root per edge and no factorization.
Vec2 idealPoint(const Triangulation& mesh, const Ring& ring) {
    Vec2 sum(0.0, 0.0);
    for (std::size_t k = 0; k < ring.first.size(); ++k) {
        const int a = ring.first[k], b = ring.second[k];
        const SymMetric m = mean(mesh.metric(a), mesh.metric(b));
        const Vec2& pa = mesh.point(a);
        const Vec2 e = mesh.point(b) - pa;
        const double scale = kHeight / std::sqrt(m.determinant());
        sum += pa + 0.5 * e +
               scale * Vec2(-(m.c * e.y() + m.b * e.x()), m.b * e.y() + m.a * e.x());
    }
    return sum / static_cast<double>(ring.first.size());
}
}  // namespace

int smoothQuality(Triangulation& mesh, TriangleQualities& qualities, int fixedCount,
                  MetricAt metricAt, const void* context, const std::vector<char>& active,
                  std::vector<char>& changed) {
    Ring ring;
    int moves = 0;
    for (int v = fixedCount; v < mesh.vertexCount(); ++v) {
        if (!(active[v] || changed[v]) || !ring.collect(mesh, v)) continue;
        const Vec2 p = mesh.point(v);
        const Vec2 ideal = idealPoint(mesh, ring);
        const double now = ring.currentWorst(qualities);
        for (const double step : {1.0, 0.5}) {
            const Vec2 target = p + step * (ideal - p);
            const SymMetric mt = metricAt(context, target);
            if (ring.trialWorst(mesh, target, mt, rootOf(mt)) > now && ring.valid(mesh, target)) {
                noteMove(mesh, ring, v, p, target, changed);
                ring.commit(mesh, qualities, v, target, mt);
                ++moves;
                break;
            }
        }
    }
    return moves;
}

namespace {

// The point of v maximizing the worst alpha~ of its ring, from where it is: the quality
// smoothing's ideal point at shrinking steps, then a compass search in v's metric (eight
// directions, the step halved when none improves). True when v moved.
bool optimizeVertex(Triangulation& mesh, TriangleQualities& qualities, Ring& ring, int v,
                    MetricAt metricAt, const void* context) {
    if (!ring.collect(mesh, v)) return false;
    Vec2 best = mesh.point(v);
    double bestWorst = ring.currentWorst(qualities);
    SymMetric bestMetric = mesh.metric(v);
    std::vector<double> bestTrial;
    auto tryPoint = [&](const Vec2& target) {
        const SymMetric mt = metricAt(context, target);
        const double worst = ring.trialWorst(mesh, target, mt, rootOf(mt));
        if (!(worst > bestWorst * (1.0 + 1e-9)) || !ring.valid(mesh, target)) return false;
        best = target;
        bestWorst = worst;
        bestMetric = mt;
        bestTrial = ring.trial;
        return true;
    };
    const Vec2 start = best;
    const Vec2 ideal = idealPoint(mesh, ring);
    for (const double step : {1.0, 0.5, 0.25})
        if (tryPoint(start + step * (ideal - start))) break;
    const MetricFrame frame(mesh.metric(v));
    constexpr double kDiagonal = 0.7071067811865476;
    const Vec2 directions[8] = {{1, 0},  {kDiagonal, kDiagonal},   {0, 1},  {-kDiagonal, kDiagonal},
                                {-1, 0}, {-kDiagonal, -kDiagonal}, {0, -1}, {kDiagonal, -kDiagonal}};
    // Metric lengths: a tenth of a unit edge down to a few thousandths. At most kMaxSteps
    // steps: a vertex whose metric is far finer than its ring (a graded size field next to
    // edges near rounding) would otherwise crawl across the ring a tenth of its unit at a time.
    constexpr int kMaxSteps = 64;
    int steps = 0;
    for (double step = 0.1; step > 0.004 && steps < kMaxSteps; ++steps) {
        const Vec2 centre = best;
        bool improved = false;
        for (const Vec2& d : directions) improved |= tryPoint(centre + frame.fromUnit(step * d));
        if (!improved) step *= 0.5;
    }
    if (bestTrial.empty()) return false;
    ring.trial = bestTrial;
    ring.commit(mesh, qualities, v, best, bestMetric);
    return true;
}

}  // namespace

int improveWorst(Triangulation& mesh, TriangleQualities& qualities, int fixedCount,
                 MetricAt metricAt, const void* context, double threshold, int rounds) {
    std::vector<int> bad;
    for (int t = 0; t < mesh.slotCount(); ++t)
        if (mesh.alive(t) && qualities.alpha[t] < threshold) bad.push_back(t);
    Ring ring;
    std::vector<int> vertices;
    int changes = 0;
    for (int round = 0; round < rounds && !bad.empty(); ++round) {
        int roundChanges = 0;
        for (const int t : bad) {
            if (!(qualities.alpha[t] < threshold)) continue;
            for (int i = 0; i < 3; ++i) {
                int n;
                if (flipIfBetter(mesh, qualities, t, i, n)) {
                    ++roundChanges;
                    break;
                }
            }
        }
        // The free vertices of the triangles still bad, each once, in order.
        vertices.clear();
        for (const int t : bad)
            if (qualities.alpha[t] < threshold)
                for (int i = 0; i < 3; ++i)
                    if (mesh.vertex(t, i) >= fixedCount) vertices.push_back(mesh.vertex(t, i));
        std::sort(vertices.begin(), vertices.end());
        vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
        for (const int v : vertices)
            roundChanges += optimizeVertex(mesh, qualities, ring, v, metricAt, context);
        changes += roundChanges;
        if (roundChanges == 0) break;
        // A flip or move may have made a neighbour the worst: look again round the changes.
        bad.clear();
        for (int t = 0; t < mesh.slotCount(); ++t)
            if (mesh.alive(t) && qualities.alpha[t] < threshold) bad.push_back(t);
    }
    return changes;
}

}  // namespace shellforge::frontal
