#include "mesh/internal/frontal_surface_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <sstream>

#include <Eigen/Dense>

#include "mesh/structured_mesh.h"  // MeshingError

namespace shellforge::frontal_surface {

namespace {

// Below this radius (the chart's radius is the parameter distance, at most 1) the polar chart's
// Jacobian is taken at this radius: S is smooth there, so the limit differs by O(radius).
constexpr double kCentreRadius = 1e-7;
constexpr double kPi = std::numbers::pi;
// The largest log of a log-polar chart's radius ratio across a band (e^12: 1.6e5).
constexpr double kMaxLogPolarExponent = 12.0;

bool periodicIn(const Surface& surface, int axis) { return axis == 0 ? surface.periodicU() : surface.periodicV(); }

// uv with its non-periodic parameters clamped to [lo, 1 - lo].
Vec2 inside(const Surface& surface, Vec2 uv, double lo) {
    for (int k = 0; k < 2; ++k)
        if (!periodicIn(surface, k)) uv[k] = std::clamp(uv[k], lo, 1.0 - lo);
    return uv;
}

}  // namespace

Chart Chart::polarAt(int side, bool periodic, double angle) {
    Chart c;
    c.polar = true;
    c.alongAxis = (side == 0 || side == 2) ? 0 : 1;
    c.atOne = side == 1 || side == 2;
    c.periodic = periodic;
    c.angle = angle;
    // det d(r,theta)/d(u,v) > 0 keeps (u,v)'s orientation (polar (r,theta) -> (x,y) has det r).
    c.sigma = (side == 0 || side == 1) ? -1.0 : 1.0;
    c.theta0 = periodic ? 0.0 : -c.sigma * angle / 2.0;
    return c;
}

Chart Chart::logPolarBand(const Surface& surface, int along, bool atOne, const std::vector<Vec2>& samples) {
    const int side = along == 0 ? (atOne ? 2 : 0) : (atOne ? 1 : 3);
    Chart c = polarAt(side, true, 2.0 * kPi);
    const int radial = 1 - along;
    double alongLength = 0.0, radialLength = 0.0, lo = 1e300, hi = -1e300;
    for (const Vec2& uv : samples) {
        Vec3 su, sv;
        surface.derivatives(uv.x(), uv.y(), su, sv);
        alongLength += (along == 0 ? su : sv).norm();
        radialLength += (along == 0 ? sv : su).norm();
        const double q = atOne ? 1.0 - uv[radial] : uv[radial];
        lo = std::min(lo, q), hi = std::max(hi, q);
    }
    // Conformal on average: chart lengths 2 pi r ds and logScale r dq against |S_s| ds, |S_q| dq.
    c.logScale = alongLength > 0.0 && radialLength > 0.0 ? 2.0 * kPi * radialLength / alongLength : 1.0;
    // A long band (a brace many radii long) would span radii too far apart for the mesher's
    // floating point (e^40 gave alpha 0.29): the exponent across the band is capped, the chart
    // then stretched by a constant factor along the band, which the metric takes as it is.
    if (hi > lo) c.logScale = std::min(c.logScale, kMaxLogPolarExponent / (hi - lo));
    c.logOrigin = samples.empty() ? 0.5 : 0.5 * (lo + hi);
    return c;
}

Vec2 Chart::toChart(const Vec2& uv) const {
    if (!polar) return uv;
    const int radial = 1 - alongAxis;
    const double q = atOne ? 1.0 - uv[radial] : uv[radial];
    const double rho = logScale > 0.0 ? std::exp(logScale * (q - logOrigin)) : q;
    const double theta = theta0 + sigma * angle * uv[alongAxis];
    return Vec2(rho * std::cos(theta), rho * std::sin(theta));
}

Vec2 Chart::toParam(const Vec2& xy) const {
    if (!polar) return xy;
    const int radial = 1 - alongAxis;
    const double rho = xy.norm();
    double s = 0.0;
    if (rho > 0.0) {
        s = (std::atan2(xy.y(), xy.x()) - theta0) / (sigma * angle);
        if (periodic)
            s -= std::floor(s);
        else
            s = std::clamp(s, 0.0, 1.0);
        if (s >= 1.0 && periodic) s = 0.0;
    }
    Vec2 uv;
    uv[alongAxis] = s;
    const double q = logScale > 0.0 ? logOrigin + std::log(rho) / logScale : rho;
    uv[radial] = atOne ? 1.0 - q : q;
    return uv;
}

Eigen::Matrix2d Chart::paramJacobian(const Vec2& xy, Vec2* uvAt) const {
    if (!polar) {
        if (uvAt) *uvAt = xy;
        return Eigen::Matrix2d::Identity();
    }
    Vec2 p = xy;
    const double rho0 = p.norm();
    if (rho0 < kCentreRadius) {
        const double theta = rho0 > 0.0 ? std::atan2(p.y(), p.x()) : theta0 + sigma * angle * 0.5;
        p = kCentreRadius * Vec2(std::cos(theta), std::sin(theta));
    }
    const double rho = p.norm();
    const double c = p.x() / rho, s = p.y() / rho;
    const int radial = 1 - alongAxis;
    // dq/d(chart radius): 1, or 1 / (logScale r) for log-polar.
    const double radialRate = (atOne ? -1.0 : 1.0) / (logScale > 0.0 ? logScale * rho : 1.0);
    Eigen::Matrix2d j;
    j(alongAxis, 0) = -s / (rho * sigma * angle);
    j(alongAxis, 1) = c / (rho * sigma * angle);
    j(radial, 0) = radialRate * c;
    j(radial, 1) = radialRate * s;
    if (uvAt) *uvAt = toParam(p);
    return j;
}

void chartDerivatives(const Surface& surface, const Chart& chart, const Vec2& xy, Vec3& sx, Vec3& sy) {
    Vec2 uv;
    const Eigen::Matrix2d j = chart.paramJacobian(xy, &uv);
    Vec3 su, sv;
    surface.derivatives(uv.x(), uv.y(), su, sv);
    sx = su * j(0, 0) + sv * j(1, 0);
    sy = su * j(0, 1) + sv * j(1, 1);
}

double maxCurvature(const Surface& surface, Vec2 uv) {
    // Away from open sides by more than the difference step, so every sample is in the domain.
    constexpr double kInset = 1e-3, kStep = 1e-5;
    uv = inside(surface, uv, kInset);
    Vec3 su, sv, a, b, c, d;
    surface.derivatives(uv.x(), uv.y(), su, sv);
    surface.derivatives(uv.x() + kStep, uv.y(), a, b);
    surface.derivatives(uv.x() - kStep, uv.y(), c, d);
    const Vec3 suu = (a - c) / (2 * kStep), suv1 = (b - d) / (2 * kStep);
    surface.derivatives(uv.x(), uv.y() + kStep, a, b);
    surface.derivatives(uv.x(), uv.y() - kStep, c, d);
    const Vec3 svv = (b - d) / (2 * kStep), suv2 = (a - c) / (2 * kStep);
    const Vec3 suv = 0.5 * (suv1 + suv2);
    const Vec3 n = su.cross(sv);
    const double nn = n.norm();
    const double e = su.dot(su), f = su.dot(sv), g = sv.dot(sv);
    const double det = e * g - f * f;
    if (!(nn > 0.0) || !(det > 1e-30 * (e * g))) return 0.0;
    const Vec3 unit = n / nn;
    const double l = suu.dot(unit), m = suv.dot(unit), nv = svv.dot(unit);
    const double gauss = (l * nv - m * m) / det;
    const double mean = (e * nv - 2 * f * m + g * l) / (2 * det);
    const double k = std::abs(mean) + std::sqrt(std::max(0.0, mean * mean - gauss));
    return std::isfinite(k) ? k : 0.0;
}

Projection projectFrom(const Surface& surface, const Vec3& p, const Vec2& start, double tolerance) {
    Vec2 uv = inside(surface, start, 0.0);
    Vec3 s = surface.point(uv.x(), uv.y());
    double dist = (p - s).norm();
    double lambda = -1.0;
    // Converged when a step moves the point by far less than the tolerance.
    const double stepTolerance = 1e-6 * tolerance;
    for (int iter = 0; iter < 60 && dist > 0.0; ++iter) {
        Vec3 su, sv;
        surface.derivatives(uv.x(), uv.y(), su, sv);
        Eigen::Matrix<double, 3, 2> j;
        j.col(0) = su;
        j.col(1) = sv;
        const Eigen::Matrix2d jtj = j.transpose() * j;
        const Vec2 g = j.transpose() * (p - s);
        if (lambda < 0.0) lambda = 1e-9 * std::max(jtj.trace(), 1e-300);
        bool improved = false;
        for (int tries = 0; tries < 12 && !improved; ++tries) {
            Eigen::Matrix2d a = jtj;
            a(0, 0) += lambda + 1e-14 * jtj.trace();
            a(1, 1) += lambda + 1e-14 * jtj.trace();
            const Vec2 step = a.ldlt().solve(g);
            if (!step.allFinite()) break;
            const Vec2 trial = inside(surface, uv + step, 0.0);
            const Vec3 ts = surface.point(trial.x(), trial.y());
            const double td = (p - ts).norm();
            if (td < dist) {
                const double moved = (ts - s).norm();
                uv = trial;
                s = ts;
                dist = td;
                lambda = std::max(lambda * 0.1, 1e-15 * jtj.trace());
                improved = true;
                if (moved < stepTolerance) return {uv, dist};
            } else {
                lambda *= 10.0;
            }
        }
        if (!improved) break;
    }
    return {uv, dist};
}

Projection projectGlobal(const Surface& surface, const Vec3& p, double tolerance) {
    constexpr int kGrid = 32;
    Vec2 best(0.5, 0.5);
    double bestDistance = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= kGrid; ++i)
        for (int j = 0; j <= kGrid; ++j) {
            const Vec2 uv(double(i) / kGrid, double(j) / kGrid);
            const double d = (surface.point(uv.x(), uv.y()) - p).squaredNorm();
            if (d < bestDistance) bestDistance = d, best = uv;
        }
    return projectFrom(surface, p, best, tolerance);
}

Projection projectNear(const Surface& surface, const Vec3& p, const Vec2& previous, double tolerance) {
    Projection near = projectFrom(surface, p, previous, tolerance);
    if (near.distance > tolerance) {
        const Projection global = projectGlobal(surface, p, tolerance);
        if (global.distance < near.distance) near = global;
    }
    const ChartPeriods periods{surface.periodicU() ? 1.0 : 0.0, surface.periodicV() ? 1.0 : 0.0};
    near.uv = unwrapNear(near.uv, previous, periods);
    return near;
}

double metricEdgeLength3(const Metric3& ma, const Metric3& mb, const Vec3& d) {
    const double la = metricLength(ma, d), lb = metricLength(mb, d);
    if (!(la > 0.0) || !(lb > 0.0)) return 0.5 * (la + lb);
    const double r = la / lb;
    if (std::abs(r - 1.0) < 1e-6) return 0.5 * (la + lb);
    return (la - lb) / std::log(r);
}

std::vector<double> unitMetricNodes(const MetricPath& path, bool closed, std::size_t maxNodes,
                                    const std::string& what) {
    struct Sample {
        double t = 0.0;
        Vec3 p = Vec3::Zero();
        Metric3 m = Metric3::Zero();
    };
    const auto sample = [&](double t) {
        Sample s;
        s.t = t;
        path(t, s.p, s.m);
        if (!s.p.allFinite() || !s.m.allFinite())
            throw MeshingError(what + ": the size field is not finite at " + [&] {
                std::ostringstream o;
                o << "(" << s.p.x() << ", " << s.p.y() << ", " << s.p.z() << ")";
                return o.str();
            }());
        return s;
    };
    constexpr int kInitial = 16;
    std::vector<Sample> coarse;
    for (int k = 0; k <= kInitial; ++k) coarse.push_back(sample(double(k) / kInitial));
    double rough = 0.0;
    for (int k = 0; k < kInitial; ++k)
        rough += metricEdgeLength3(coarse[k].m, coarse[k + 1].m, coarse[k + 1].p - coarse[k].p);
    if (!(rough <= double(maxNodes)))
        throw MeshingError(what + ": about " + std::to_string(rough) + " nodes would exceed the limit of " +
                           std::to_string(maxNodes));

    // Bisection until each piece is short in the metric and its chord agrees with its halves.
    std::vector<double> ts{0.0}, lengths{0.0};
    const std::function<void(const Sample&, const Sample&, double, int)> refine =
        [&](const Sample& a, const Sample& b, double lab, int depth) {
            const Sample m = sample(0.5 * (a.t + b.t));
            const double lam = metricEdgeLength3(a.m, m.m, m.p - a.p);
            const double lmb = metricEdgeLength3(m.m, b.m, b.p - m.p);
            if (depth < 24 && (lab > 0.25 || std::abs(lam + lmb - lab) > 1e-3 * std::max(lab, 1e-3))) {
                refine(a, m, lam, depth + 1);
                refine(m, b, lmb, depth + 1);
                return;
            }
            ts.push_back(m.t);
            lengths.push_back(lengths.back() + lam);
            ts.push_back(b.t);
            lengths.push_back(lengths.back() + lmb);
        };
    for (int k = 0; k < kInitial; ++k)
        refine(coarse[k], coarse[k + 1],
               metricEdgeLength3(coarse[k].m, coarse[k + 1].m, coarse[k + 1].p - coarse[k].p), 0);
    const double total = lengths.back();
    long n = std::max(1L, std::lround(total));
    if (closed) n = std::max(3L, n);
    if (std::size_t(n) > maxNodes)
        throw MeshingError(what + ": " + std::to_string(n) + " nodes would exceed the limit of " +
                           std::to_string(maxNodes));
    std::vector<double> nodes{0.0};
    std::size_t piece = 1;
    for (long k = 1; k < n; ++k) {
        if (!(total > 0.0)) {
            nodes.push_back(double(k) / double(n));
            continue;
        }
        const double target = total * double(k) / double(n);
        while (piece + 1 < lengths.size() && lengths[piece] < target) ++piece;
        const double l0 = lengths[piece - 1], l1 = lengths[piece];
        const double w = l1 > l0 ? std::clamp((target - l0) / (l1 - l0), 0.0, 1.0) : 0.0;
        const double t = ts[piece - 1] + w * (ts[piece] - ts[piece - 1]);
        if (t > nodes.back() && t < 1.0) nodes.push_back(t);
    }
    nodes.push_back(1.0);
    return nodes;
}


ChartMetric::ChartMetric(const Surface& surface, const SizeField& size, const Chart& chart)
    : m_surface(surface), m_size(size), m_chart(chart), m_curvature(size.spec().chord.has_value()) {}

Metric2 ChartMetric::at(const Vec2& p) const {
    Vec2 uv;
    const Eigen::Matrix2d j = m_chart.paramJacobian(p, &uv);
    Vec3 point, su, sv;
    m_surface.evaluate(uv.x(), uv.y(), point, su, sv);
    const Vec3 sx = su * j(0, 0) + sv * j(1, 0), sy = su * j(0, 1) + sv * j(1, 1);
    return surfaceMetric(m_size.metric(point, m_curvature ? maxCurvature(m_surface, uv) : 0.0), sx, sy);
}

std::vector<Vec2> poleSeeds(const MetricField2& metric, double nearest) {
    if (!(nearest > 0.0) || !std::isfinite(nearest)) return {};
    constexpr int kSamples = 64;
    const double probe = 1e-3 * nearest;
    // Per direction: the radial and tangential metric rates near the pole; the developed angle
    // grows by (tangential / radial) d theta.
    std::vector<double> developed(kSamples + 1, 0.0), radial(kSamples);
    const auto rates = [&](double theta, double rho, double& along, double& across) {
        const Vec2 r(std::cos(theta), std::sin(theta)), t(-r.y(), r.x());
        const Metric2 m = metric.at(rho * r);
        along = std::sqrt(std::max(0.0, r.dot(m * r)));
        across = std::sqrt(std::max(0.0, t.dot(m * t)));
    };
    for (int j = 0; j < kSamples; ++j) {
        double along = 0.0, across = 0.0;
        rates(2.0 * kPi * j / kSamples, probe, along, across);
        if (!(along > 0.0) || !std::isfinite(across)) return {};
        radial[std::size_t(j)] = along;
        developed[std::size_t(j + 1)] = developed[std::size_t(j)] + across / along * (2.0 * kPi / kSamples);
    }
    const double total = developed.back();
    const int count = std::max(3, int(std::lround(total / (kPi / 3.0))));
    std::vector<Vec2> seeds;
    for (int i = 0; i < count; ++i) {
        const double target = (i + 0.5) * total / count;
        const auto it = std::upper_bound(developed.begin(), developed.end(), target);
        const int j = std::clamp(int(it - developed.begin()) - 1, 0, kSamples - 1);
        const double f = (target - developed[std::size_t(j)]) /
                         std::max(1e-300, developed[std::size_t(j + 1)] - developed[std::size_t(j)]);
        const double theta = 2.0 * kPi * (j + f) / kSamples;
        // Unit metric distance along the ray: the midpoint rule on the radial rate, twice.
        double rho = 1.0 / radial[std::size_t(j)];
        for (int k = 0; k < 2 && rho < nearest; ++k) {
            double along = 0.0, across = 0.0;
            rates(theta, 0.5 * rho, along, across);
            if (!(along > 0.0)) return {};
            rho = 1.0 / along;
        }
        if (!(3.0 * rho <= nearest)) return {};
        seeds.push_back(rho * Vec2(std::cos(theta), std::sin(theta)));
    }
    return seeds;
}

std::optional<BackgroundMetric> gradedBackground(const Chart& chart, const std::vector<std::array<int, 2>>& boundary,
                                                 const FrontalResult& previous, const SizeField& size,
                                                 const Surface& surface) {
    const bool curvature = size.spec().chord.has_value();
    const std::size_t n = previous.points.size();
    if (size.spec().isUniform()) {
        // One size everywhere: only a boundary clearly finer than it could change anything.
        const double h = size.spec().defaultSize;
        bool finer = false;
        for (const auto& e : boundary) {
            const Vec2 a = chart.toParam(previous.points[std::size_t(e[0])]);
            const Vec2 b = chart.toParam(previous.points[std::size_t(e[1])]);
            finer = finer || (surface.point(a.x(), a.y()) - surface.point(b.x(), b.y())).norm() < 0.8 * h;
        }
        if (!finer) return std::nullopt;
    }
    std::vector<Vec3> xyz(n), sx(n), sy(n);
    std::vector<Metric3> metrics(n);
    for (std::size_t k = 0; k < n; ++k) {
        Vec2 uv;
        const Eigen::Matrix2d j = chart.paramJacobian(previous.points[k], &uv);
        Vec3 su, sv;
        surface.evaluate(uv.x(), uv.y(), xyz[k], su, sv);
        sx[k] = su * j(0, 0) + sv * j(1, 0);
        sy[k] = su * j(0, 1) + sv * j(1, 1);
        metrics[k] = size.metric(xyz[k], curvature ? maxCurvature(surface, uv) : 0.0);
    }
    // Only a boundary clearly finer than the field (its edges under 0.8 of the size): the unit
    // spacing's rounding alone must not keep the passes from converging.
    for (const auto& e : boundary) {
        const auto a = std::size_t(e[0]), b = std::size_t(e[1]);
        const Vec3 d = xyz[b] - xyz[a];
        const double length = d.norm();
        if (!(length > 0.0) || std::max(metricLength(metrics[a], d), metricLength(metrics[b], d)) >= 0.8) continue;
        const Metric3 edge = isotropicMetric3(length);
        metrics[a] = intersectMetrics(metrics[a], edge);
        metrics[b] = intersectMetrics(metrics[b], edge);
    }
    if (limitMetricGrowth(metrics, xyz, previous.triangles, size.spec().growth) == 0) return std::nullopt;
    std::vector<Metric2> chartMetrics(n);
    for (std::size_t k = 0; k < n; ++k) chartMetrics[k] = surfaceMetric(metrics[k], sx[k], sy[k]);
    return std::optional<BackgroundMetric>(std::in_place, previous, std::move(chartMetrics));
}

}  // namespace shellforge::frontal_surface
