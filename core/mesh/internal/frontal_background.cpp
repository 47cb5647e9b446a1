// BackgroundMetric (mesh/frontal_mesher.h): the metric carried by a previous mesh.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <deque>
#include <string>

#include "geometry/format.h"
#include "geometry/predicates.h"
#include "mesh/frontal_mesher.h"
#include "mesh/internal/frontal_triangulation.h"

namespace shellforge {
namespace {

template <typename F>
Metric2 applyToEigenvalues(const Metric2& m, F f) {
    Eigen::SelfAdjointEigenSolver<Metric2> solver(m);
    const Eigen::Vector2d lambda = solver.eigenvalues().unaryExpr(f);
    const Metric2 out =
        solver.eigenvectors() * lambda.asDiagonal() * solver.eigenvectors().transpose();
    return 0.5 * (out + out.transpose());
}

Metric2 logarithm(const Metric2& m) {
    return applyToEigenvalues(m, [](double x) { return std::log(x); });
}
Metric2 exponential(const Metric2& m) {
    return applyToEigenvalues(m, [](double x) { return std::exp(x); });
}

bool isFiniteSpd(const Metric2& m) {
    return m.allFinite() && m(0, 0) > 0.0 && m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0) > 0.0;
}

// The largest lambda with det(a - lambda b) = 0: how many times a exceeds b in its worst
// direction (a <= b as quadratic forms iff it is at most 1).
double largestGeneralizedEigenvalue(const Metric2& a, const Metric2& b) {
    const double detB = b.determinant(), detA = a.determinant();
    const double mid = a(0, 0) * b(1, 1) + a(1, 1) * b(0, 0) - 2.0 * a(0, 1) * b(0, 1);
    const double disc = std::max(0.0, mid * mid - 4.0 * detA * detB);
    return (mid + std::sqrt(disc)) / (2.0 * detB);
}

}  // namespace

struct BackgroundMetric::Impl {
    frontal::Triangulation mesh;
    std::vector<Metric2> metrics, logs;
    mutable int last = 0;
    mutable std::uint32_t seed = 2463534242u;
    // A bucket grid of the triangles (each in every cell its box meets): where a walk is blocked
    // by a hole or a concave border, the triangle holding the point is found in its cell.
    Vec2 lo = Vec2::Zero();
    double cell = 1.0;
    int nx = 1, ny = 1;
    std::vector<int> cellStart, cellTriangles;

    void buildGrid();
    int cellOf(const Vec2& p) const {
        const int i = std::clamp(int((p.x() - lo.x()) / cell), 0, nx - 1);
        const int j = std::clamp(int((p.y() - lo.y()) / cell), 0, ny - 1);
        return j * nx + i;
    }
    bool contains(int t, const Vec2& p) const {
        for (int i = 0; i < 3; ++i)
            if (orientation(mesh.point(mesh.vertex(t, (i + 1) % 3)), mesh.point(mesh.vertex(t, (i + 2) % 3)), p) < 0)
                return false;
        return true;
    }
    Metric2 interpolate(int t, const Vec2& p) const;
};

void BackgroundMetric::Impl::buildGrid() {
    Vec2 hi = mesh.point(0);
    lo = hi;
    for (int v = 0; v < mesh.vertexCount(); ++v) lo = lo.cwiseMin(mesh.point(v)), hi = hi.cwiseMax(mesh.point(v));
    const Vec2 extent = (hi - lo).cwiseMax(Vec2::Constant(1e-300));
    const double cells = std::max(1.0, 0.5 * double(mesh.slotCount()));
    cell = std::sqrt(extent.x() * extent.y() / cells);
    if (!(cell > 0.0)) cell = std::max(extent.x(), extent.y());
    nx = std::clamp(int(extent.x() / cell) + 1, 1, 4096);
    ny = std::clamp(int(extent.y() / cell) + 1, 1, 4096);
    cell = std::max(extent.x() / (nx - 0.5), extent.y() / (ny - 0.5));
    std::vector<int> count(std::size_t(nx) * std::size_t(ny) + 1, 0);
    auto cellsOf = [&](int t, auto&& visit) {
        Vec2 a = mesh.point(mesh.vertex(t, 0)), b = a;
        for (int i = 1; i < 3; ++i) a = a.cwiseMin(mesh.point(mesh.vertex(t, i))), b = b.cwiseMax(mesh.point(mesh.vertex(t, i)));
        const int c0 = cellOf(a), c1 = cellOf(b);
        for (int j = c0 / nx; j <= c1 / nx; ++j)
            for (int i = c0 % nx; i <= c1 % nx; ++i) visit(j * nx + i);
    };
    for (int t = 0; t < mesh.slotCount(); ++t) cellsOf(t, [&](int c) { ++count[std::size_t(c) + 1]; });
    for (std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
    cellStart = count;
    cellTriangles.resize(std::size_t(count.back()));
    for (int t = 0; t < mesh.slotCount(); ++t) cellsOf(t, [&](int c) { cellTriangles[std::size_t(count[std::size_t(c)]++)] = t; });
}

Metric2 BackgroundMetric::Impl::interpolate(int t, const Vec2& p) const {
    // Barycentric weights (areas), clamped against rounding on the edges.
    const Vec2 &a = mesh.point(mesh.vertex(t, 0)), &b = mesh.point(mesh.vertex(t, 1)), &c = mesh.point(mesh.vertex(t, 2));
    auto cross = [](const Vec2& u, const Vec2& v) { return u.x() * v.y() - u.y() * v.x(); };
    double w0 = std::max(0.0, cross(b - p, c - p)), w1 = std::max(0.0, cross(c - p, a - p)),
           w2 = std::max(0.0, cross(a - p, b - p));
    const double sum = w0 + w1 + w2;
    if (!(sum > 0.0))
        w0 = w1 = w2 = 1.0 / 3.0;
    else
        w0 /= sum, w1 /= sum, w2 /= sum;
    return exponential(w0 * logs[mesh.vertex(t, 0)] + w1 * logs[mesh.vertex(t, 1)] + w2 * logs[mesh.vertex(t, 2)]);
}

BackgroundMetric::BackgroundMetric(const FrontalResult& result, std::vector<Metric2> vertexMetrics)
    : m_impl(std::make_unique<Impl>()) {
    if (vertexMetrics.size() != result.points.size()) {
        throw MeshingError("the background mesh has " + std::to_string(result.points.size()) +
                           " vertices but " + std::to_string(vertexMetrics.size()) + " metrics");
    }
    if (result.triangles.empty()) throw MeshingError("the background mesh has no triangles");
    for (std::size_t v = 0; v < vertexMetrics.size(); ++v) {
        Metric2& m = vertexMetrics[v];
        m(0, 1) = m(1, 0) = 0.5 * (m(0, 1) + m(1, 0));
        if (!isFiniteSpd(m)) {
            throw MeshingError("the background metric at vertex " + std::to_string(v) + " (" +
                               formatNumber(result.points[v].x()) + ", " +
                               formatNumber(result.points[v].y()) +
                               ") is not finite and positive definite");
        }
    }
    for (const auto& t : result.triangles)
        for (const int v : t)
            if (v < 0 || static_cast<std::size_t>(v) >= result.points.size())
                throw MeshingError("a background triangle refers to vertex " + std::to_string(v) +
                                   ", not one of the " + std::to_string(result.points.size()) +
                                   " vertices");
    m_impl->mesh.build(result.points, std::vector<frontal::SymMetric>(result.points.size()),
                       result.triangles, {});
    m_impl->metrics = std::move(vertexMetrics);
    m_impl->logs.reserve(m_impl->metrics.size());
    for (const Metric2& m : m_impl->metrics) m_impl->logs.push_back(logarithm(m));
    m_impl->buildGrid();
}

BackgroundMetric::~BackgroundMetric() = default;

const std::vector<Metric2>& BackgroundMetric::vertexMetrics() const { return m_impl->metrics; }

std::size_t BackgroundMetric::limitGrowth(double growth) {
    if (!(growth > 1.0) || !std::isfinite(growth)) {
        throw MeshingError("the metric growth limit must be a finite number above 1, not " +
                           formatNumber(growth, 6));
    }
    const frontal::Triangulation& mesh = m_impl->mesh;
    std::vector<Metric2>& metrics = m_impl->metrics;
    const int n = mesh.vertexCount();
    // Vertex adjacency (compressed rows), each edge seen from both ends.
    std::vector<int> offsets(n + 1, 0), neighbours;
    for (int t = 0; t < mesh.slotCount(); ++t)
        for (int i = 0; i < 3; ++i) ++offsets[mesh.vertex(t, i) + 1];
    for (int v = 0; v < n; ++v) offsets[v + 1] += offsets[v];
    neighbours.resize(2 * offsets[n]);
    std::vector<int> fill(offsets.begin(), offsets.end() - 1);
    for (int v = 0; v < n; ++v) fill[v] *= 2;
    for (int& o : offsets) o *= 2;
    for (int t = 0; t < mesh.slotCount(); ++t)
        for (int i = 0; i < 3; ++i) {
            const int v = mesh.vertex(t, i);
            neighbours[fill[v]++] = mesh.vertex(t, (i + 1) % 3);
            neighbours[fill[v]++] = mesh.vertex(t, (i + 2) % 3);
        }
    const double logGrowth = std::log(growth);
    // A relative slack on the bound, so rounding in the intersection cannot re-queue forever.
    constexpr double kSlack = 1e-9;
    const std::vector<Metric2> before = metrics;
    std::deque<int> queue;
    std::vector<char> queued(n, 1);
    for (int v = 0; v < n; ++v) queue.push_back(v);
    while (!queue.empty()) {
        const int i = queue.front();
        queue.pop_front();
        queued[i] = 0;
        for (int k = offsets[i]; k < offsets[i + 1]; ++k) {
            const int j = neighbours[k];
            const double length = metricLength(metrics[i], mesh.point(j) - mesh.point(i));
            // The smallest metric j may have: i's sizes grown by growth^length.
            const Metric2 bound = metrics[i] * std::exp(-2.0 * logGrowth * length);
            if (largestGeneralizedEigenvalue(bound, metrics[j]) <= 1.0 + kSlack) continue;
            metrics[j] = intersectMetrics(metrics[j], bound * (1.0 + 2.0 * kSlack));
            if (!queued[j]) {
                queued[j] = 1;
                queue.push_back(j);
            }
        }
    }
    std::size_t changed = 0;
    for (std::size_t v = 0; v < metrics.size(); ++v) {
        m_impl->logs[v] = logarithm(metrics[v]);
        // Sizes 1% smaller: the metric 1.0201 times larger in that direction.
        changed += largestGeneralizedEigenvalue(metrics[v], before[v]) > 1.0201;
    }
    return changed;
}

Metric2 BackgroundMetric::at(const Vec2& p) const {
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) {
        throw MeshingError(
            "the background metric was asked at a point with a non-finite coordinate");
    }
    const Impl& impl = *m_impl;
    const frontal::Triangulation& mesh = impl.mesh;
    int t = impl.last;
    const int limit = mesh.slotCount() + 8;
    for (int step = 0; step < limit; ++step) {
        impl.seed = impl.seed * 1664525u + 1013904223u;
        const int first = static_cast<int>((impl.seed >> 16) % 3u);
        int exit = -1;
        for (int k = 0; k < 3 && exit < 0; ++k) {
            const int i = (first + k) % 3;
            if (orientation(mesh.point(mesh.vertex(t, (i + 1) % 3)),
                            mesh.point(mesh.vertex(t, (i + 2) % 3)), p) < 0)
                exit = i;
        }
        if (exit < 0) {
            impl.last = t;
            return impl.interpolate(t, p);
        }
        const int next = mesh.neighbour(t, exit);
        if (next < 0) break;
        t = next;
    }
    // Blocked by a hole or a concave border (or p is outside): the triangles of p's cell.
    const int c = impl.cellOf(p);
    int nearest = mesh.vertex(t, 0);
    for (int k = impl.cellStart[std::size_t(c)]; k < impl.cellStart[std::size_t(c) + 1]; ++k) {
        const int u = impl.cellTriangles[std::size_t(k)];
        if (impl.contains(u, p)) {
            impl.last = u;
            return impl.interpolate(u, p);
        }
        for (int i = 0; i < 3; ++i)
            if ((mesh.point(mesh.vertex(u, i)) - p).squaredNorm() < (mesh.point(nearest) - p).squaredNorm())
                nearest = mesh.vertex(u, i);
    }
    for (int i = 0; i < 3; ++i)
        if ((mesh.point(mesh.vertex(t, i)) - p).squaredNorm() < (mesh.point(nearest) - p).squaredNorm())
            nearest = mesh.vertex(t, i);
    impl.last = t;
    return impl.metrics[std::size_t(nearest)];
}

}  // namespace shellforge
