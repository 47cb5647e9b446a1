// Bounded Steiner refinement of a small polygon's triangulation (see the header).
#include "ops/internal/small_patch_mesher.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <optional>
#include <utility>

#include "geometry/predicates.h"
#include "mesh/quality.h"

namespace shellforge::boolean_internal {
namespace {

using Triangle = std::array<int, 3>;

// Sorted alphas compared worst first. Differences below kTie are rounding, not a gain: without
// the margin a candidate that only re-rounds the same triangles would count as one.
constexpr double kTie = 1e-9;
bool leximinBetter(const std::vector<double>& a, const std::vector<double>& b) {
    const std::size_t n = std::min(a.size(), b.size());
    for (std::size_t i = 0; i < n; ++i) {
        if (a[i] > b[i] + kTie) return true;
        if (a[i] < b[i] - kTie) return false;
    }
    return false;
}

// The triangulation being refined, with each triangle's neighbour across each edge (edge k runs
// from corner k to corner k + 1; -1 across the polygon's boundary).
struct Mesh {
    std::vector<Vec2> points;
    std::vector<Triangle> triangles;
    std::vector<Triangle> neighbours;
    std::vector<double> alpha;  // per triangle, kept up to date

    Mesh(std::vector<Vec2> p, std::vector<Triangle> t) : points(std::move(p)), triangles(std::move(t)) {
        for (const Triangle& c : triangles) alpha.push_back(alphaOf(c));
        neighbours.assign(triangles.size(), {-1, -1, -1});
        for (std::size_t i = 0; i < triangles.size(); ++i)
            for (int k = 0; k < 3; ++k)
                for (std::size_t j = 0; j < triangles.size(); ++j) {
                    const int m = edgeIn(int(j), triangles[i][std::size_t((k + 1) % 3)], triangles[i][std::size_t(k)]);
                    if (m >= 0) neighbours[i][std::size_t(k)] = int(j);
                }
    }
    double alphaOf(const Triangle& t) const {
        return triangleAlpha2d(points[std::size_t(t[0])], points[std::size_t(t[1])], points[std::size_t(t[2])]);
    }
    void alphasInto(std::vector<double>& q) const { q.assign(alpha.begin(), alpha.end()); }
    std::vector<double> sortedAlphas() const {
        std::vector<double> q;
        alphasInto(q);
        std::sort(q.begin(), q.end());
        return q;
    }
    // The position of edge u -> v in triangle t, -1 when t has no such edge.
    int edgeIn(int t, int u, int v) const {
        const Triangle& c = triangles[std::size_t(t)];
        for (int k = 0; k < 3; ++k)
            if (c[std::size_t(k)] == u && c[std::size_t((k + 1) % 3)] == v) return k;
        return -1;
    }
    void relink(int t, int from, int to) {
        if (t < 0) return;
        for (int& n : neighbours[std::size_t(t)])
            if (n == from) n = to;
    }
    struct Edge {
        int triangle, u, v;
    };
    // Swaps the edges on the stack (and those a swap exposes) while a swap raises the worse alpha
    // of the two triangles. An edge with one triangle (the polygon's boundary) never swaps.
    void swapFrom(std::initializer_list<Edge> edges) {
        thread_local std::vector<Edge> stack;  // scratch, reused
        stack.assign(edges.begin(), edges.end());
        swapStack(stack);
    }
    void swapStack(std::vector<Edge>& stack) {
        std::size_t budget = 16 * triangles.size() + 64;  // each swap raises a pair's minimum
        while (!stack.empty() && budget > 0) {
            const auto [i, u, v] = stack.back();
            stack.pop_back();
            const int ki = edgeIn(i, u, v);
            if (ki < 0) continue;  // swapped away since
            const int j = neighbours[std::size_t(i)][std::size_t(ki)];
            if (j < 0) continue;
            const int kj = edgeIn(j, v, u);
            const int w = triangles[std::size_t(i)][std::size_t((ki + 2) % 3)];
            const int x = triangles[std::size_t(j)][std::size_t((kj + 2) % 3)];
            const Vec2 &pu = points[std::size_t(u)], &pv = points[std::size_t(v)];
            const Vec2 &pw = points[std::size_t(w)], &px = points[std::size_t(x)];
            const double before = std::min(alpha[std::size_t(i)], alpha[std::size_t(j)]);
            const double alphaI = triangleAlpha2d(pu, px, pw), alphaJ = triangleAlpha2d(px, pv, pw);
            if (!(std::min(alphaI, alphaJ) > before + kTie)) continue;
            if (orientation(pu, px, pw) <= 0 || orientation(px, pv, pw) <= 0) continue;  // not convex, exactly
            // Outer neighbours: across u x and x v (j's), v w and w u (i's).
            const int ux = neighbours[std::size_t(j)][std::size_t((kj + 1) % 3)];
            const int xv = neighbours[std::size_t(j)][std::size_t((kj + 2) % 3)];
            const int vw = neighbours[std::size_t(i)][std::size_t((ki + 1) % 3)];
            const int wu = neighbours[std::size_t(i)][std::size_t((ki + 2) % 3)];
            triangles[std::size_t(i)] = {u, x, w}, neighbours[std::size_t(i)] = {ux, j, wu}, alpha[std::size_t(i)] = alphaI;
            triangles[std::size_t(j)] = {x, v, w}, neighbours[std::size_t(j)] = {xv, vw, i}, alpha[std::size_t(j)] = alphaJ;
            relink(ux, j, i), relink(vw, i, j);
            --budget;
            stack.push_back({i, u, x}), stack.push_back({j, x, v}), stack.push_back({j, v, w}), stack.push_back({i, w, u});
        }
    }
    // Moves point s (a Steiner point) to where its star's worst alpha is best among: the
    // centroid of its ring, the equilateral apex over each ring edge and their mean; kept only
    // when that worst alpha rises and no star triangle turns over (so s stays strictly inside
    // the polygon). Then swaps round it. Returns whether s moved.
    bool smoothPoint(int s) {
        thread_local std::vector<int> star;  // scratch, reused
        thread_local std::vector<Edge> ring;
        thread_local std::vector<Vec2> tries;
        star.clear(), ring.clear(), tries.clear();
        for (std::size_t i = 0; i < triangles.size(); ++i)
            if (std::find(triangles[i].begin(), triangles[i].end(), s) != triangles[i].end()) star.push_back(int(i));
        if (star.size() < 3) return false;
        // ring: the opposite edges u -> v, s on their left
        for (int i : star) {
            const Triangle& t = triangles[std::size_t(i)];
            const int k = int(std::find(t.begin(), t.end(), s) - t.begin());
            ring.push_back({i, t[std::size_t((k + 1) % 3)], t[std::size_t((k + 2) % 3)]});
        }
        auto starMin = [&](const Vec2& at) {  // signed: <= 0 when a triangle turns over
            double q = 1.0;
            for (const auto& [t, u, v] : ring) q = std::min(q, triangleAlpha2d(points[std::size_t(u)], points[std::size_t(v)], at));
            return q;
        };
        Vec2 centroid = Vec2::Zero(), apexMean = Vec2::Zero();
        for (const auto& [t, u, v] : ring) {
            const Vec2 &pu = points[std::size_t(u)], &pv = points[std::size_t(v)];
            const Vec2 e = pv - pu;
            tries.push_back(0.5 * (pu + pv) + 0.5 * std::sqrt(3.0) * Vec2(-e.y(), e.x()));
            centroid += pu, apexMean += tries.back();
        }
        tries.push_back(centroid / double(ring.size()));
        tries.push_back(apexMean / double(ring.size()));
        const Vec2 from = points[std::size_t(s)];
        double best = starMin(from);
        Vec2 bestAt = from;
        for (const Vec2& at : tries)
            for (const double w : {1.0, 0.5}) {  // the full move, or half of it
                const Vec2 candidate = from + w * (at - from);
                const double q = starMin(candidate);
                if (q > best + kTie) best = q, bestAt = candidate;
            }
        if (bestAt == from) return false;
        for (const auto& [t, u, v] : ring)  // the move keeps every star triangle counter-clockwise, exactly
            if (orientation(points[std::size_t(u)], points[std::size_t(v)], bestAt) <= 0) return false;
        points[std::size_t(s)] = bestAt;
        for (int i : star) alpha[std::size_t(i)] = alphaOf(triangles[std::size_t(i)]);
        swapStack(ring);
        return true;
    }
    // Inserts p when it lies strictly inside a triangle (split in three, then swaps round it).
    bool insert(const Vec2& p) {
        for (std::size_t i = 0; i < triangles.size(); ++i) {
            const Triangle t = triangles[i];
            const Vec2 &a = points[std::size_t(t[0])], &b = points[std::size_t(t[1])], &c = points[std::size_t(t[2])];
            auto side = [](const Vec2& p, const Vec2& q, const Vec2& r) {  // a quick filter
                return (q - p).x() * (r - p).y() - (q - p).y() * (r - p).x();
            };
            if (side(a, b, p) <= 0.0 || side(b, c, p) <= 0.0 || side(c, a, p) <= 0.0) continue;
            if (orientation(a, b, p) <= 0 || orientation(b, c, p) <= 0 || orientation(c, a, p) <= 0) continue;
            const int n = int(points.size()), self = int(i), j = int(triangles.size()), l = j + 1;
            const Triangle around = neighbours[i];
            points.push_back(p);
            triangles[i] = {t[0], t[1], n}, neighbours[i] = {around[0], j, l};
            triangles.push_back({t[1], t[2], n}), neighbours.push_back({around[1], l, self});
            triangles.push_back({t[2], t[0], n}), neighbours.push_back({around[2], self, j});
            alpha[i] = alphaOf(triangles[i]);
            alpha.push_back(alphaOf(triangles[std::size_t(j)])), alpha.push_back(alphaOf(triangles[std::size_t(l)]));
            relink(around[1], self, j), relink(around[2], self, l);
            swapFrom({{self, t[0], t[1]}, {j, t[1], t[2]}, {l, t[2], t[0]}});
            return true;
        }
        return false;
    }
};

// Where a point may lift triangle abc (counter-clockwise): its circumcentre, its centroid, the
// apex of the equilateral triangle over each edge on the triangle's side, and points on the way
// from its shortest edge's midpoint to the opposite corner at heights growing geometrically from
// the equilateral one: a short boundary edge beside long ones needs a graded fan of points, and
// the height that suits the next step is not known beforehand.
std::vector<Vec2> candidatesOf(const Vec2& a, const Vec2& b, const Vec2& c) {
    std::vector<Vec2> out;
    const Vec2 ab = b - a, ac = c - a;
    const double d = 2.0 * (ab.x() * ac.y() - ab.y() * ac.x());
    if (d > 0.0) {
        const double ab2 = ab.squaredNorm(), ac2 = ac.squaredNorm();
        out.push_back(a + Vec2(ac.y() * ab2 - ab.y() * ac2, ab.x() * ac2 - ac.x() * ab2) / d);
    }
    out.push_back((a + b + c) / 3.0);
    const Vec2* corners[3] = {&a, &b, &c};
    for (int k = 0; k < 3; ++k) {
        const Vec2 &p = *corners[k], &q = *corners[(k + 1) % 3];
        const Vec2 e = q - p;
        out.push_back(0.5 * (p + q) + 0.5 * std::sqrt(3.0) * Vec2(-e.y(), e.x()));
    }
    // Along each corner's bisector (past the triangle: a thin one's bisector is short), from
    // half the shorter side's length to the longer side's.
    for (int k = 0; k < 3; ++k) {
        const Vec2 &v = *corners[k], &p = *corners[(k + 1) % 3], &q = *corners[(k + 2) % 3];
        const double lp = (p - v).norm(), lq = (q - v).norm();
        const Vec2 direction = ((p - v) / lp + (q - v) / lq).normalized();
        const double first = 0.5 * std::min(lp, lq), last = std::max(lp, lq);
        if (!(last > 2.0 * first) || !direction.allFinite()) continue;
        constexpr int kSteps = 5;
        const double ratio = std::pow(last / first, 1.0 / (kSteps - 1));
        double h = first;
        for (int step = 0; step < kSteps; ++step, h *= ratio) out.push_back(v + direction * h);
    }
    return out;
}

// One refinement (see the header); `smoothTrials`: each candidate's point smoothed in its star
// before the candidates are compared (twice the cost, and a few more patches reach the floor).
Mesh refine(const std::vector<Vec2>& polygon, const std::vector<std::array<int, 3>>& triangles,
            const SmallPatchOptions& options, bool smoothTrials) {
    Mesh mesh{polygon, triangles};
    std::vector<double> current = mesh.sortedAlphas();
    Mesh trial = mesh, best = mesh;  // scratch: candidates are tried in them
    std::vector<double> alphas, bestAlphas;
    for (int inserted = 0; inserted < options.maxSteinerPoints; ++inserted) {
        if (current.empty() || current.front() >= options.targetAlpha) break;
        std::vector<std::pair<double, int>> worst;
        for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
            const double q = mesh.alpha[i];
            if (q < options.targetAlpha) worst.push_back({q, int(i)});
        }
        std::sort(worst.begin(), worst.end());
        if (int(worst.size()) > options.triedPerStep) worst.resize(std::size_t(options.triedPerStep));
        bool improved = false;
        for (const auto& [q, i] : worst) {
            const Triangle t = mesh.triangles[std::size_t(i)];
            bool found = false;
            bestAlphas = current;
            for (const Vec2& p : candidatesOf(mesh.points[std::size_t(t[0])], mesh.points[std::size_t(t[1])],
                                              mesh.points[std::size_t(t[2])])) {
                trial = mesh;  // reuses trial's storage
                if (!trial.insert(p)) continue;
                if (smoothTrials) trial.smoothPoint(int(trial.points.size()) - 1);
                trial.alphasInto(alphas);
                if (*std::min_element(alphas.begin(), alphas.end()) < bestAlphas.front() - kTie) continue;
                std::sort(alphas.begin(), alphas.end());
                if (leximinBetter(alphas, bestAlphas)) std::swap(trial, best), std::swap(alphas, bestAlphas), found = true;
            }
            if (!found) continue;
            std::swap(mesh, best), improved = true;
            for (int pass = 0; pass < 2; ++pass)
                for (int v = int(polygon.size()); v < int(mesh.points.size()); ++v) mesh.smoothPoint(v);
            current = mesh.sortedAlphas();
            break;
        }
        if (!improved) break;
    }
    return mesh;
}

}  // namespace

SmallPatchMesh refineSmallPatch(const std::vector<Vec2>& polygon, const std::vector<std::array<int, 3>>& triangles,
                                const SmallPatchOptions& options) {
    Mesh mesh = refine(polygon, triangles, options, false);
    std::vector<double> alphas = mesh.sortedAlphas();
    if (!alphas.empty() && alphas.front() < options.smoothedBelow) {
        Mesh smoothed = refine(polygon, triangles, options, true);
        if (leximinBetter(smoothed.sortedAlphas(), alphas)) mesh = std::move(smoothed);
    }
    return {std::move(mesh.points), std::move(mesh.triangles)};
}

}  // namespace shellforge::boolean_internal
