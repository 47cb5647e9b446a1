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
