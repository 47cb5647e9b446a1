#include "mesh/metric.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

namespace shellforge {

Metric3 isotropicMetric3(double h) { return Metric3::Identity() / (h * h); }

Metric3 anisotropicMetric3(const Vec3& direction, double hAlong, double hAcross) {
    const Vec3 t = direction.normalized();
    const Metric3 along = t * t.transpose();
    return along / (hAlong * hAlong) + (Metric3::Identity() - along) / (hAcross * hAcross);
}

Metric2 surfaceMetric(const Metric3& m, const Vec3& su, const Vec3& sv) {
    Eigen::Matrix<double, 3, 2> j;
    j.col(0) = su;
    j.col(1) = sv;
    Metric2 out = j.transpose() * m * j;
    out(0, 1) = out(1, 0) = 0.5 * (out(0, 1) + out(1, 0));
    return out;
}

namespace {

// Simultaneous reduction: V^T a V = I, V^T b V = diag(lambda); the intersection keeps, along each
// of V's columns, the larger of the two metrics' values.
template <int N>
Eigen::Matrix<double, N, N> intersect(const Eigen::Matrix<double, N, N>& a, const Eigen::Matrix<double, N, N>& b) {
    using Matrix = Eigen::Matrix<double, N, N>;
    Eigen::GeneralizedSelfAdjointEigenSolver<Matrix> solver(b, a);
    if (solver.info() != Eigen::Success) return a.trace() >= b.trace() ? a : b;
    // One unit ball inside the other: that metric, exactly (not rebuilt from the reduction with
    // its rounding), so intersecting with a metric that asks for nothing smaller is a no-op.
    const double roundoff = 16.0 * std::numeric_limits<double>::epsilon();
    if (solver.eigenvalues().maxCoeff() <= 1.0 + roundoff) return a;
    if (solver.eigenvalues().minCoeff() >= 1.0 - roundoff) return b;
    const Matrix inverse = solver.eigenvectors().inverse();
    Eigen::Matrix<double, N, 1> lambda = solver.eigenvalues().cwiseMax(1.0);
    Matrix out = inverse.transpose() * lambda.asDiagonal() * inverse;
    return 0.5 * (out + out.transpose());
}

template <int N>
Eigen::Matrix<double, N, N> clamp(const Eigen::Matrix<double, N, N>& m, double hMin, double hMax) {
    using Matrix = Eigen::Matrix<double, N, N>;
    Eigen::SelfAdjointEigenSolver<Matrix> solver(m);
    Eigen::Matrix<double, N, 1> lambda =
        solver.eigenvalues().cwiseMax(1.0 / (hMax * hMax)).cwiseMin(1.0 / (hMin * hMin));
    Matrix out = solver.eigenvectors() * lambda.asDiagonal() * solver.eigenvectors().transpose();
    return 0.5 * (out + out.transpose());
}

}  // namespace

Metric2 intersectMetrics(const Metric2& a, const Metric2& b) { return intersect<2>(a, b); }
Metric3 intersectMetrics(const Metric3& a, const Metric3& b) { return intersect<3>(a, b); }
Metric2 clampSizes(const Metric2& m, double hMin, double hMax) { return clamp<2>(m, hMin, hMax); }
Metric3 clampSizes(const Metric3& m, double hMin, double hMax) { return clamp<3>(m, hMin, hMax); }

namespace {

// c when m is c I (a uniform or isotropic field's metrics), else 0.
double isotropicValue(const Metric3& m) {
    const double c = m(0, 0);
    return m(1, 1) == c && m(2, 2) == c && m(0, 1) == 0.0 && m(0, 2) == 0.0 && m(1, 2) == 0.0 ? c : 0.0;
}

// The largest lambda with a v = lambda b v: how many times a exceeds b in its worst direction.
double largestRatio(const Metric3& a, const Metric3& b) {
    const double ca = isotropicValue(a), cb = isotropicValue(b);
    if (ca > 0.0 && cb > 0.0) return ca / cb;  // the common case, without an eigen-solve
    Eigen::GeneralizedSelfAdjointEigenSolver<Metric3> solver(a, b, Eigen::EigenvaluesOnly);
    return solver.info() == Eigen::Success ? solver.eigenvalues().maxCoeff() : 1.0;
}

}  // namespace

std::size_t limitMetricGrowth(std::vector<Metric3>& metrics, const std::vector<Vec3>& points,
                              const std::vector<std::array<int, 3>>& triangles, double growth) {
    const std::size_t n = metrics.size();
    // Vertex adjacency in compressed rows (each edge seen from both ends, twice inside).
    std::vector<int> offsets(n + 1, 0), neighbours(6 * triangles.size());
    for (const auto& t : triangles)
        for (int v : t) offsets[std::size_t(v) + 1] += 2;
    for (std::size_t v = 0; v < n; ++v) offsets[v + 1] += offsets[v];
    {
        std::vector<int> fill(offsets.begin(), offsets.end() - 1);
        for (const auto& t : triangles)
            for (std::size_t i = 0; i < 3; ++i) {
                const auto v = std::size_t(t[i]);
                neighbours[std::size_t(fill[v]++)] = t[(i + 1) % 3];
                neighbours[std::size_t(fill[v]++)] = t[(i + 2) % 3];
            }
    }
    const std::vector<Metric3> before = metrics;
    const double logGrowth = std::log(growth);
    constexpr double kSlack = 1e-9;  // so that rounding in the intersection cannot re-queue forever
    std::vector<int> queue(n);
    for (std::size_t v = 0; v < n; ++v) queue[v] = int(v);
    std::vector<char> queued(n, 1);
    std::size_t head = 0;
    while (head < queue.size()) {
        const auto i = std::size_t(queue[head++]);
        queued[i] = 0;
        for (int k = offsets[i]; k < offsets[i + 1]; ++k) {
            const auto j = std::size_t(neighbours[std::size_t(k)]);
            const double length = metricLength(metrics[i], Vec3(points[j] - points[i]));
            const Metric3 bound = metrics[i] * std::exp(-2.0 * logGrowth * length);
            if (largestRatio(bound, metrics[j]) <= 1.0 + kSlack) continue;
            metrics[j] = intersectMetrics(metrics[j], Metric3(bound * (1.0 + 2.0 * kSlack)));
            if (!queued[j]) {
                queued[j] = 1;
                queue.push_back(int(j));
            }
        }
        if (head > n && head * 2 > queue.size()) {  // keep the queue's storage bounded
            queue.erase(queue.begin(), queue.begin() + long(head));
            head = 0;
        }
    }
    std::size_t changed = 0;
    for (std::size_t v = 0; v < n; ++v) changed += metrics[v] != before[v] && largestRatio(metrics[v], before[v]) > 1.0201;
    return changed;
}

double metricEdgeLength(const Metric2& ma, const Metric2& mb, const Vec2& d) {
    const double la = metricLength(ma, d), lb = metricLength(mb, d);
    if (!(la > 0.0) || !(lb > 0.0)) return 0.5 * (la + lb);
    const double r = la / lb;
    if (std::abs(r - 1.0) < 1e-6) return 0.5 * (la + lb);
    return (la - lb) / std::log(r);
}

double metricAlpha(const std::array<Vec2, 3>& p, const std::array<Metric2, 3>& m) {
    const Vec2 e01 = p[1] - p[0], e12 = p[2] - p[1], e20 = p[0] - p[2];
    const double area2 = e01.x() * (-e20.y()) - e01.y() * (-e20.x());  // det[p1 - p0, p2 - p0]
    double best = 1.0;
    for (const Metric2& mi : m) {
        const double sum = e01.dot(mi * e01) + e12.dot(mi * e12) + e20.dot(mi * e20);
        if (!(sum > 0.0)) return 0.0;
        const double det = std::max(0.0, mi.determinant());
        best = std::min(best, 2.0 * std::sqrt(3.0) * std::sqrt(det) * area2 / sum);
    }
    return best;
}

}  // namespace shellforge
