#include "mesh/internal/region_cut.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "geometry/format.h"
#include "mesh/internal/frontal_surface_geometry.h"

namespace shellforge::region_cut {

using namespace mesh_handles;

namespace {

// The nodes of the cut line radial = at: parameters along it in [0, 1) at unit metric length (closed).
std::vector<double> cutLineNodes(const Surface& surface, const SizeField& size, int radial, double at,
                                 const FrontalOptions& options) {
    const bool curvature = size.spec().chord.has_value();
    const frontal_surface::MetricPath path = [&](double t, Vec3& point, Metric3& metric) {
        Vec2 uv;
        uv[1 - radial] = t;
        uv[radial] = at;
        point = surface.point(uv.x(), uv.y());
        metric = size.metric(point, curvature ? frontal_surface::maxCurvature(surface, uv) : 0.0);
    };
    std::vector<double> t = frontal_surface::unitMetricNodes(path, true, options.maxNodes, "the region's cut line");
    t.pop_back();  // closed: t = 1 is t = 0
    return t;
}

}  // namespace

void refuse(const std::string& what, const Vec3& where) {
    throw MeshingError("cannot remesh the region: " + what + " (near " + formatPoint(where) + ")");
}

SeamCut chooseCut(const ShellMesh& shell, const Surface& surface, const SizeField& size, const RegionDomain& d,
                  const FrontalOptions& options) {
    const bool curvature = size.spec().chord.has_value();
    SeamCut best;
    double bestClearance = -1.0, bestScale = 0.0;
    Vec3 nearest = Vec3::Zero();
    for (int radial = 0; radial < 2; ++radial) {
        // Covered radial intervals (wrapped into [0,1)), merged on the circle.
        std::vector<std::pair<double, double>> covered;
        auto cover = [&](VH a, VH b) {
            double ra = shell.uv(a)[radial], rb = shell.uv(b)[radial];
            rb += std::round(ra - rb);
            const double lo = std::min(ra, rb), hi = std::max(ra, rb);
            const double shift = std::floor(lo);
            covered.emplace_back(lo - shift, hi - shift);
        };
        for (const auto& e : d.domain.boundary) cover(d.vertexOfPoint[std::size_t(e[0])], d.vertexOfPoint[std::size_t(e[1])]);
        for (const auto& e : d.domain.constraints) cover(d.vertexOfPoint[std::size_t(e[0])], d.vertexOfPoint[std::size_t(e[1])]);
        if (covered.empty()) {  // no kept nodes (a whole torus): any line
            best.radial = radial, best.at = 0.5, bestClearance = 1e300;
            break;
        }
        std::sort(covered.begin(), covered.end());
        // The widest uncovered gap (the circle's wrap-around gap included).
        double end = covered.front().second, gapLo = 0.0, gapHi = 0.0;
        for (std::size_t k = 1; k < covered.size(); ++k) {
            if (covered[k].first > end && covered[k].first - end > gapHi - gapLo) gapLo = end, gapHi = covered[k].first;
            end = std::max(end, covered[k].second);
        }
        if (covered.front().first + 1.0 - end > gapHi - gapLo) gapLo = end, gapHi = covered.front().first + 1.0;
        if (!(gapHi > gapLo)) continue;
        const double at = 0.5 * (gapLo + gapHi);
        // Clearance: the smallest metric distance from a kept node to the line (across it).
        double clearance = 1e300;
        Vec3 where = Vec3::Zero();
        for (VH v : d.vertexOfPoint) {
            const Vec2 uv = shell.uv(v);
            double delta = uv[radial] - at;
            delta -= std::round(delta);
            Vec3 su, sv;
            surface.derivatives(uv.x(), uv.y(), su, sv);
            const Vec3 step = (radial == 0 ? su : sv) * delta;
            const Vec3 p = shell.position(v);
            const Metric3 mp = size.metric(p, curvature ? frontal_surface::maxCurvature(surface, uv) : 0.0);
            const double l = std::sqrt(std::max(0.0, step.dot(mp * step)));
            if (l < clearance) clearance = l, where = p;
        }
        // The band left wraps around the other direction; its log-polar scale (the chart's
        // radius ratio is exp of it) the smaller the better: a cut that leaves a short band.
        double alongLength = 0.0, radialLength = 0.0;
        for (VH v : d.vertexOfPoint) {
            Vec3 su, sv;
            surface.derivatives(shell.uv(v).x(), shell.uv(v).y(), su, sv);
            alongLength += (radial == 0 ? sv : su).norm(), radialLength += (radial == 0 ? su : sv).norm();
        }
        const double scale = radialLength / std::max(alongLength, 1e-300);
        const bool clear = clearance >= 1.0, bestClear = bestClearance >= 1.0;
        const bool better = clear == bestClear ? (clear ? scale < bestScale : clearance > bestClearance) : clear;
        if (bestClearance < 0.0 || better) {
            bestClearance = clearance, nearest = where, bestScale = scale;
            best.radial = radial;
            best.at = at - std::floor(at);
        }
    }
    if (bestClearance < 0.5)
        refuse("it wraps around both periodic directions of the surface, and no parameter line to cut it open along "
               "keeps half a size from its boundary nodes",
               bestClearance < 0.0 ? shell.position(d.vertexOfPoint.front()) : nearest);
    best.along = cutLineNodes(surface, size, best.radial, best.at, options);
    return best;
}

SeamCut chooseLatitudeCut(const ShellMesh& shell, const Surface& surface, const SizeField& size, const RegionDomain& d,
                          int radial, const FrontalOptions& options) {
    const bool curvature = size.spec().chord.has_value();
    const char* name = radial == 0 ? "u" : "v";
    std::vector<std::pair<double, double>> covered;
    const auto radialOf = [&](int p) { return d.domain.points[std::size_t(p)][radial]; };
    for (const auto* edges : {&d.domain.boundary, &d.domain.constraints})
        for (const auto& e : *edges)
            covered.emplace_back(std::min(radialOf(e[0]), radialOf(e[1])), std::max(radialOf(e[0]), radialOf(e[1])));
    for (std::size_t p = 0; p < d.domain.points.size(); ++p) covered.emplace_back(radialOf(int(p)), radialOf(int(p)));
    std::sort(covered.begin(), covered.end());
    double end = covered.front().second, gapLo = 0.0, gapHi = 0.0;
    for (std::size_t k = 1; k < covered.size(); ++k) {
        if (covered[k].first - end > gapHi - gapLo) gapLo = end, gapHi = covered[k].first;
        end = std::max(end, covered[k].second);
    }
    if (!(gapHi > gapLo))
        refuse(std::string("it touches both poles (apexes) of the surface and its kept edges cover every line ") + name +
                   " = const between them, so no such line cuts it into two disks",
               shell.position(d.vertexOfPoint.front()));
    // The line's clearance: the smallest metric length across it from a kept node.
    const auto clearance = [&](double at, Vec3& where) {
        double c = 1e300;
        for (std::size_t p = 0; p < d.domain.points.size(); ++p) {
            const Vec2 uv = d.domain.points[p];
            Vec3 su, sv;
            surface.derivatives(uv.x(), uv.y(), su, sv);
            const Vec3 step = (radial == 0 ? su : sv) * (uv[radial] - at);
            const Vec3 x = shell.position(d.vertexOfPoint[p]);
            const Metric3 mx = size.metric(x, curvature ? frontal_surface::maxCurvature(surface, uv) : 0.0);
            const double l = std::sqrt(std::max(0.0, step.dot(mx * step)));
            if (l < c) c = l, where = x;
        }
        return c;
    };
    // Candidates in the gap, best first: those a size clear, nearest the middle; then the others
    // by their clearance.
    constexpr int kSamples = 64;
    struct Candidate {
        double at = 0.0, clearance = 0.0;
        Vec3 nearest = Vec3::Zero();
    };
    std::vector<Candidate> candidates;
    for (int k = 1; k < kSamples; ++k) {
        Candidate c;
        c.at = gapLo + (gapHi - gapLo) * double(k) / kSamples;
        c.clearance = clearance(c.at, c.nearest);
        candidates.push_back(c);
    }
    std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
        const bool aClear = a.clearance >= 1.0, bClear = b.clearance >= 1.0;
        if (aClear != bClear) return aClear;
        return aClear ? std::abs(a.at - 0.5) < std::abs(b.at - 0.5) : a.clearance > b.clearance;
    });
    if (candidates.front().clearance < 0.5)
        refuse(std::string("it touches both poles (apexes) of the surface, and no line ") + name +
                   " = const to cut it into two disks along keeps half a size from its kept nodes (the widest gap, " +
                   name + " in [" + formatNumber(gapLo, 4) + ", " + formatNumber(gapHi, 4) + "], keeps at most " +
                   formatNumber(candidates.front().clearance, 3) + " of a size from the nearest)",
               candidates.front().nearest);
    // The kept points' largest chart radius on each side (their parameter distance from the pole).
    for (const Candidate& c : candidates) {
        if (c.clearance < 0.5) break;
        std::array<double, 2> keptRadius{0.0, 0.0};
        for (const Vec2& uv : d.domain.points) {
            if (uv[radial] < c.at) keptRadius[0] = std::max(keptRadius[0], uv[radial]);
            else keptRadius[1] = std::max(keptRadius[1], 1.0 - uv[radial]);
        }
        std::vector<double> along = cutLineNodes(surface, size, radial, c.at, options);
        double widest = along.front() + 1.0 - along.back();
        for (std::size_t k = 1; k < along.size(); ++k) widest = std::max(widest, along[k] - along[k - 1]);
        // In each polar chart the line is a polygon whose chords pass inside its circle by
        // r (1 - cos(half the widest angle)): at most half the way to the nearest kept point.
        const double sag = 1.0 - std::cos(std::numbers::pi * widest);
        const std::array<double, 2> ringRadius{c.at, 1.0 - c.at};
        bool fits = true;
        for (std::size_t k = 0; k < 2; ++k) fits = fits && ringRadius[k] * sag <= 0.5 * (ringRadius[k] - keptRadius[k]);
        if (!fits) continue;
        SeamCut cut;
        cut.radial = radial;
        cut.at = c.at;
        cut.along = std::move(along);
        return cut;
    }
    // Where: the kept node at the gap's edge off the pole (the one the line's polygon would cut near).
    const double edge = gapLo > 0.0 ? gapLo : gapHi;
    std::size_t atEdge = 0;
    for (std::size_t p = 0; p < d.domain.points.size(); ++p)
        if (std::abs(d.domain.points[p][radial] - edge) < std::abs(d.domain.points[atEdge][radial] - edge)) atEdge = p;
    refuse(std::string("it touches both poles (apexes) of the surface, and the lines ") + name +
               " = const clear of its kept nodes (" + name + " in [" + formatNumber(gapLo, 4) + ", " +
               formatNumber(gapHi, 4) + "]) are too short: their few nodes, a polygon in the polar charts, would cut "
               "across the kept nodes",
           shell.position(d.vertexOfPoint[atEdge]));
}

}  // namespace shellforge::region_cut
