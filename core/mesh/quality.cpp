#include "mesh/quality.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "mesh/shell_mesh.h"

namespace shellforge {

double triangleAlpha(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 ab = b - a, ac = c - a, bc = c - b;
    const double denominator = ab.squaredNorm() + bc.squaredNorm() + ac.squaredNorm();
    if (!(denominator > 0.0)) return 0.0;
    return 2.0 * std::sqrt(3.0) * ab.cross(ac).norm() / denominator;
}

double triangleAlpha2d(const Vec2& a, const Vec2& b, const Vec2& c) {
    const Vec2 ab = b - a, ac = c - a, bc = c - b;
    const double denominator = ab.squaredNorm() + bc.squaredNorm() + ac.squaredNorm();
    if (!(denominator > 0.0)) return 0.0;
    return 2.0 * std::sqrt(3.0) * (ab.x() * ac.y() - ab.y() * ac.x()) / denominator;
}

FanChoice bestFan(double ratio, double angle, int maxTriangles) {
    FanChoice best;
    for (int m = 1; m <= maxTriangles; ++m) {
        // Each triangle has sides 1 and q at the angle phi.
        const double q = std::pow(ratio, 1.0 / m), phi = angle / m;
        const double alpha = std::sqrt(3.0) * q * std::sin(phi) / (1.0 + q * q - q * std::cos(phi));
        if (m == 1 || alpha > best.alpha) best = {m, alpha};
    }
    return best;
}

QualityStats qualityStats(const std::vector<double>& alphas) {
    QualityStats s;
    s.count = alphas.size();
    if (alphas.empty()) return s;
    s.min = alphas.front();
    s.max = alphas.front();
    double sum = 0.0;
    for (double a : alphas) {
        sum += a;
        s.min = std::min(s.min, a);
        s.max = std::max(s.max, a);
        const int bin = std::clamp(int(std::floor(a * 10.0)), 0, 9);
        ++s.histogram[std::size_t(bin)];
    }
    // Rounding can put the mean of equal values a few ulps outside [min, max].
    s.mean = std::clamp(sum / double(alphas.size()), s.min, s.max);
    double squares = 0.0;  // second pass: numerically safer than sum of squares
    for (double a : alphas) squares += (a - s.mean) * (a - s.mean);
    s.stddev = std::sqrt(squares / double(alphas.size()));
    return s;
}

QualityStats combineQuality(const std::vector<QualityStats>& parts) {
    QualityStats all;
    double sum = 0.0, squares = 0.0;
    for (const auto& p : parts) {
        if (p.count == 0) continue;
        all.min = all.count == 0 ? p.min : std::min(all.min, p.min);
        all.max = all.count == 0 ? p.max : std::max(all.max, p.max);
        all.count += p.count;
        sum += p.mean * double(p.count);
        squares += (p.stddev * p.stddev + p.mean * p.mean) * double(p.count);
        for (std::size_t b = 0; b < all.histogram.size(); ++b) all.histogram[b] += p.histogram[b];
    }
    if (all.count == 0) return all;
    const double n = double(all.count);
    all.mean = std::clamp(sum / n, all.min, all.max);
    // E[x^2] - mean^2 can come out a few ulps below zero for values that are all equal.
    all.stddev = std::sqrt(std::max(squares / n - all.mean * all.mean, 0.0));
    return all;
}

double meanEdgeLength(const ShellMesh& shell) {
    const TriMesh& mesh = shell.mesh();
    const auto kept = [&](TriMesh::FaceHandle f) {
        if (!f.is_valid() || mesh.status(f).deleted()) return false;
        const int r = shell.faceRegion(f);
        return !(r >= 0 && r < int(shell.regions().size()) && shell.regions()[std::size_t(r)].removed);
    };
    double sum = 0.0;
    std::size_t count = 0;
    for (auto e : mesh.edges()) {
        if (mesh.status(e).deleted()) continue;
        const auto h = mesh.halfedge_handle(e, 0);
        if (!kept(mesh.face_handle(h)) && !kept(mesh.face_handle(mesh.halfedge_handle(e, 1)))) continue;
        sum += (shell.position(mesh.to_vertex_handle(h)) - shell.position(mesh.from_vertex_handle(h))).norm();
        ++count;
    }
    return count ? sum / double(count) : 0.0;
}

}  // namespace shellforge
