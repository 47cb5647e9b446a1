// TEMPORARY STAND-INS, to be deleted when the real SizeField (mesh/size_field.cpp) and
// meshFrontal / BackgroundMetric (mesh/frontal_mesher.cpp) are merged: just enough for
// test_frontal_surface to build and check meshFrontalSurface's charts, seams, poles, trimming
// and welding. Not a mesher: a grid of interior points at the metric's finest spacing, kept
// away from the boundary, triangulated with triangulateDomain. Tests of strict quality floors
// skip themselves while kStandInMesher is true.
#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "mesh/constrained_triangulation.h"
#include "mesh/frontal_mesher.h"
#include "mesh/size_field.h"

namespace shellforge {

extern const bool kStandInMesher;
const bool kStandInMesher = true;

// ---- meshFrontal: interior grid points plus triangulateDomain ----
FrontalResult meshFrontal(const FrontalDomain& domain, const MetricField2& metric, const FrontalOptions& options) {
    const auto& pts = domain.points;
    Vec2 lo = pts[0], hi = pts[0];
    for (const Vec2& p : pts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    double hx = hi.x() - lo.x(), hy = hi.y() - lo.y();
    std::vector<Vec2> probes = pts;
    probes.push_back(0.5 * (lo + hi));
    for (const Vec2& p : probes) {
        const Metric2 m = metric.at(p);
        hx = std::min(hx, 1.0 / std::sqrt(m(0, 0)));
        hy = std::min(hy, 1.0 / std::sqrt(m(1, 1)));
    }
    const auto scaled = [&](const Vec2& p) { return Vec2(p.x() / hx, p.y() / hy); };
    const auto segmentDistance = [](const Vec2& p, const Vec2& a, const Vec2& b) {
        const Vec2 d = b - a;
        const double t = d.squaredNorm() > 0.0 ? std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
        return (p - (a + t * d)).norm();
    };
    FrontalResult result;
    result.points = pts;
    const int nx = int((hi.x() - lo.x()) / hx), ny = int((hi.y() - lo.y()) / hy);
    if (double(nx) * double(ny) > double(options.maxNodes)) throw MeshingError("stand-in: too many nodes");
    for (int i = 1; i < nx; ++i)
        for (int j = 1; j < ny; ++j) {
            const Vec2 p(lo.x() + i * hx + ((j % 2) ? 0.5 * hx : 0.0), lo.y() + j * hy);
            int winding = 0;
            bool farEnough = true;
            for (const auto& e : domain.boundary) {
                const Vec2 &a = pts[std::size_t(e[0])], &b = pts[std::size_t(e[1])];
                if (a.y() <= p.y()) {
                    if (b.y() > p.y() && orientation(a, b, p) > 0) ++winding;
                } else if (b.y() <= p.y() && orientation(a, b, p) < 0) {
                    --winding;
                }
                if (segmentDistance(scaled(p), scaled(a), scaled(b)) < 0.6) farEnough = false;
            }
            for (const auto& e : domain.constraints)
                if (segmentDistance(scaled(p), scaled(pts[std::size_t(e[0])]), scaled(pts[std::size_t(e[1])])) < 0.6)
                    farEnough = false;
            for (const Vec2& q : pts)
                if ((scaled(p) - scaled(q)).norm() < 0.6) farEnough = false;
            if (winding > 0 && farEnough) result.points.push_back(p);
        }
    PlanarDomain planar{result.points, domain.boundary, domain.constraints};
    result.triangles = triangulateDomain(planar);
    return result;
}

// ---- BackgroundMetric: the nearest vertex's metric ----
struct BackgroundMetric::Impl {
    std::vector<Vec2> points;
    std::vector<Metric2> metrics;
};
BackgroundMetric::BackgroundMetric(const FrontalResult& mesh, std::vector<Metric2> vertexMetrics)
    : m_impl(std::make_unique<Impl>()) {
    m_impl->points = mesh.points;
    m_impl->metrics = std::move(vertexMetrics);
}
BackgroundMetric::~BackgroundMetric() = default;
void BackgroundMetric::limitGrowth(double) {}
Metric2 BackgroundMetric::at(const Vec2& p) const {
    std::size_t best = 0;
    for (std::size_t k = 1; k < m_impl->points.size(); ++k)
        if ((m_impl->points[k] - p).squaredNorm() < (m_impl->points[best] - p).squaredNorm()) best = k;
    return m_impl->metrics[best];
}
const std::vector<Metric2>& BackgroundMetric::vertexMetrics() const { return m_impl->metrics; }

}  // namespace shellforge
