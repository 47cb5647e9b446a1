#include "mesh/frontal_remesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "geometry/format.h"
#include "geometry/stopwatch.h"
#include "mesh/internal/frontal_surface_geometry.h"
#include "mesh/quality.h"

namespace shellforge {

namespace {

using namespace mesh_handles;

bool crossable(const ShellMesh& mesh, EH e) { return mesh.edgeFlags(e) == 0 && !mesh.mesh().is_boundary(e); }

[[noreturn]] void refuse(const std::string& what, const Vec3& where) {
    throw MeshingError("cannot remesh the region: " + what + " (near " + formatPoint(where) + ")");
}

// The region's faces (connected across unflagged interior edges from the seed) and an unwrapped
// (u,v) for each of their vertices, propagated face to face; a vertex reached with copies a period
// apart means the region wraps around that periodic direction (a band round a cylinder). Pole and
// apex vertices (`singular`: S_u x S_v vanishes) take no part: their along parameter means nothing.
struct RegionChart {
    std::vector<FH> faces;
    std::unordered_map<int, Vec2> uv;  // vertex index -> unwrapped (u,v)
    std::array<bool, 2> wraps{};       // wraps around periodic direction k (0: u, 1: v)
    Vec3 wrapPlace = Vec3::Zero();     // a vertex where it was found to wrap
    std::unordered_set<int> singular;  // its pole and apex vertices
};

RegionChart regionChart(const ShellMesh& shell, FH seed, const Surface& surface) {
    const TriMesh& m = shell.mesh();
    const ChartPeriods periods = shell.periods();
    RegionChart chart;
    std::unordered_set<int>& singular = chart.singular;
    std::unordered_set<int> tested;
    auto test = [&](FH f) {
        for (VH v : m.fv_range(f)) {
            if (!tested.insert(v.idx()).second) continue;
            const Vec2 uv = shell.uv(v);
            Vec3 su, sv;
            surface.derivatives(uv.x(), uv.y(), su, sv);
            if (!(su.cross(sv).norm() > 1e-12 * std::max(su.squaredNorm(), sv.squaredNorm()))) singular.insert(v.idx());
        }
    };
    test(seed);
    std::unordered_set<int> seen{seed.idx()};
    std::vector<FH> stack{seed};
    for (VH v : m.fv_range(seed))
        if (!singular.count(v.idx())) {
            chart.uv[v.idx()] = shell.uv(v);
            break;
        }
    while (!stack.empty()) {
        const FH f = stack.back();
        stack.pop_back();
        chart.faces.push_back(f);
        test(f);
        // A reference already in the chart, then every corner near it.
        Vec2 reference = Vec2::Zero();
        bool found = false;
        for (VH v : m.fv_range(f))
            if (auto it = chart.uv.find(v.idx()); it != chart.uv.end() && !found && !singular.count(v.idx()))
                reference = it->second, found = true;
        for (VH v : m.fv_range(f)) {
            const Vec2 uv = unwrapNear(shell.uv(v), reference, periods);
            auto [it, inserted] = chart.uv.emplace(v.idx(), uv);
            if (inserted || singular.count(v.idx())) continue;
            for (int k = 0; k < 2; ++k)
                if (std::abs(it->second[k] - uv[k]) > 0.25 && !chart.wraps[std::size_t(k)])
                    chart.wraps[std::size_t(k)] = true, chart.wrapPlace = shell.position(v);
        }
        for (HH h : m.fh_range(f)) {
            const EH e = m.edge_handle(h);
            const HH o = m.opposite_halfedge_handle(h);
            if (!crossable(shell, e) || m.is_boundary(o)) continue;
            const FH g = m.face_handle(o);
            if (seen.insert(g.idx()).second) stack.push_back(g);
        }
    }
    return chart;
}

// The chart the region is meshed in. (u,v) unwrapped when it neither wraps nor touches a pole;
// a band wrapping around periodic direction k: an annulus, the angle 2 pi times that parameter,
// the radius exponential in the other (log-polar, conformal on average: the surface metric stays
// near isotropic in it, as the frontal mesher meshes best); a region touching one pole (apex) of
// a surface periodic along it: the polar disk centred there, as the frontal surface meshes it.
// The radial parameter of `chart`'s (u,v) is unwrapped; the angle is periodic in the chart anyway.
// A region wrapping both ways has been cut open along one direction first (SeamCut).
frontal_surface::Chart chooseChart(const ShellMesh& shell, const Surface& surface, const RegionChart& chart) {
    const TriMesh& m = shell.mesh();
    const ChartPeriods periods = shell.periods();
    constexpr double kTwoPi = 2.0 * std::numbers::pi;
    // The collapsed sides the region touches (0 bottom v=0, 1 right u=1, 2 top v=1, 3 left u=0).
    std::set<int> poleSides;
    Vec3 polePlace = Vec3::Zero();
    for (int vi : chart.singular) {
        const auto it = chart.uv.find(vi);
        if (it == chart.uv.end()) continue;
        const Vec2 uv = it->second;
        Vec3 su, sv;
        surface.derivatives(uv.x(), uv.y(), su, sv);
        // The collapsed side runs along the parameter whose derivative vanishes.
        const bool alongU = su.squaredNorm() <= sv.squaredNorm();
        const double across = alongU ? uv.y() : uv.x();
        poleSides.insert(alongU ? (across < 0.5 ? 0 : 2) : (across < 0.5 ? 3 : 1));
        polePlace = shell.position(m.vertex_handle(vi));
    }
    for (int k = 0; k < 2; ++k)
        if (chart.wraps[std::size_t(k)] && periods[k] != 1.0)
            refuse("it wraps around a periodic direction whose period is not 1", chart.wrapPlace);
    if (!poleSides.empty()) {
        const int side = *poleSides.begin();
        const int along = (side == 0 || side == 2) ? 0 : 1;
        if (poleSides.size() > 1)
            refuse("it touches two poles or apexes of the surface, which no one chart holds", polePlace);
        if (periods[along] != 1.0 || chart.wraps[std::size_t(1 - along)])
            refuse("it touches a pole or an apex of the surface and is not a disk round it in a polar chart", polePlace);
        return frontal_surface::Chart::polarAt(side, true, kTwoPi);
    }
    if (chart.wraps[0] && chart.wraps[1])
        refuse("it wraps around both periodic directions of the surface (one planar chart cannot hold it)", chart.wrapPlace);
    if (!chart.wraps[0] && !chart.wraps[1]) return frontal_surface::Chart{};
    std::vector<Vec2> samples;
    for (const auto& [vi, uv] : chart.uv)
        if (!chart.singular.count(vi)) samples.push_back(uv);
    return frontal_surface::Chart::logPolarBand(surface, chart.wraps[0] ? 0 : 1, false, samples);
}

// The region's boundary as directed chart edges (domain on the left, as its faces are
// counter-clockwise about S_u x S_v), with the mesh vertex of every point.
struct RegionDomain {
    FrontalDomain domain;
    std::vector<VH> vertexOfPoint;
    std::map<std::pair<int, int>, std::uint8_t> edgeFlags;  // by vertex indices, lower first
};

RegionDomain regionDomain(const ShellMesh& shell, const RegionChart& chart, const std::unordered_map<int, Vec2>& xy) {
    const TriMesh& m = shell.mesh();
    std::unordered_set<int> inRegion;
    for (FH f : chart.faces) inRegion.insert(f.idx());
    RegionDomain d;
    std::unordered_map<int, int> pointOf;
    auto point = [&](VH v) {
        auto [it, inserted] = pointOf.emplace(v.idx(), int(d.domain.points.size()));
        if (inserted) {
            d.domain.points.push_back(xy.at(v.idx()));
            d.vertexOfPoint.push_back(v);
        }
        return it->second;
    };
    for (FH f : chart.faces)
        for (HH h : m.fh_range(f)) {
            const HH o = m.opposite_halfedge_handle(h);
            const VH a = m.from_vertex_handle(h), b = m.to_vertex_handle(h);
            const std::uint8_t flags = shell.edgeFlags(m.edge_handle(h));
            if (!m.is_boundary(o) && inRegion.count(m.face_handle(o).idx())) {
                // A flagged edge with the region on both sides (a trimming curve ending inside
                // it) stays an edge of the new mesh.
                if (flags != 0 && h.idx() < o.idx()) {
                    d.domain.constraints.push_back({point(a), point(b)});
                    d.edgeFlags[{std::min(a.idx(), b.idx()), std::max(a.idx(), b.idx())}] = flags;
                }
                continue;
            }
            d.domain.boundary.push_back({point(a), point(b)});
            d.edgeFlags[{std::min(a.idx(), b.idx()), std::max(a.idx(), b.idx())}] = flags;
        }
    // A pole or an apex inside the region stays a node (an isolated fixed point of the domain):
    // a cone's tip is no smooth point for triangles to cut across.
    for (int vi : chart.singular) point(m.vertex_handle(vi));
    return d;
}

// A region that wraps around both periodic directions (a torus less a hole) fits no planar chart:
// it is cut open along the parameter line `radial` = at, which then bounds the band on both
// sides with the same new nodes (at unit metric length on the exact surface, `along` their
// other parameter); the band wraps around the other direction only, an annulus in log-polar.
struct SeamCut {
    int radial = 1;
    double at = 0.0;
    std::vector<double> along;  // node parameters in [0, 1), increasing
};

// The line is chosen in the widest gap between the region's kept nodes and edges (their radial
// parameter intervals); of the two directions, the one leaving the shorter band (the smaller
// log-polar scale) when both keep a size from every kept node, else the one keeping farther;
// refused when the nearest kept node would be within half a size of it (poor elements there).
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
    const int along = 1 - best.radial;
    const frontal_surface::MetricPath path = [&](double t, Vec3& point, Metric3& metric) {
        Vec2 uv;
        uv[along] = t;
        uv[best.radial] = best.at;
        point = surface.point(uv.x(), uv.y());
        metric = size.metric(point, curvature ? frontal_surface::maxCurvature(surface, uv) : 0.0);
    };
    std::vector<double> t = frontal_surface::unitMetricNodes(path, true, options.maxNodes, "the region's cut line");
    t.pop_back();  // closed: t = 1 is t = 0
    best.along = std::move(t);
    return best;
}

// A size far too fine: refused at once from an estimate (a sample of the region's faces'
// chart areas times sqrt(det M) at their centroids), not after inserting the limit's nodes.
template <class FaceChart>
void refuseTooFineSize(const std::vector<FH>& faces, const FaceChart& faceChart,
                       const frontal_surface::ChartMetric& metric, const FrontalOptions& options) {
    // Each sampled face's metric area (a log-polar chart's area and density vary by orders of
    // magnitude across it, so their means would not do).
    double metricArea = 0.0;
    const std::size_t step = std::max<std::size_t>(1, faces.size() / 256);
    std::size_t samples = 0;
    for (std::size_t k = 0; k < faces.size(); k += step, ++samples) {
        const std::array<Vec2, 3> t = faceChart(faces[k]);
        metricArea += 0.5 * std::abs(cross2(t[1] - t[0], t[2] - t[0])) *
                      std::sqrt(std::max(0.0, metric.at((t[0] + t[1] + t[2]) / 3.0).determinant()));
    }
    metricArea *= double(faces.size()) / double(std::max<std::size_t>(1, samples));
    const double nodes = metricArea / (std::sqrt(3.0) / 4.0) / 2.0;
    if (nodes > double(options.maxNodes))
        throw MeshingError("cannot remesh the region: the size field asks for about " + formatNumber(nodes, 3) +
                           " nodes, more than the limit of " + std::to_string(options.maxNodes) + ": give a larger size");
}

// The boundary is kept as it is: say where its spacing is far from the size field's.
void warnAboutBoundarySpacing(const ShellMesh& shell, const RegionDomain& d, const frontal_surface::ChartMetric& metric,
                              RegionRemeshResult& result) {
    double longest = 0.0, shortest = 1e300;
    Vec3 atLongest = Vec3::Zero(), atShortest = Vec3::Zero();
    for (const auto& e : d.domain.boundary) {
        const Vec2 a = d.domain.points[std::size_t(e[0])], b = d.domain.points[std::size_t(e[1])];
        const double l = metricEdgeLength(metric.at(a), metric.at(b), b - a);
        const Vec3 mid = 0.5 * (shell.position(d.vertexOfPoint[std::size_t(e[0])]) + shell.position(d.vertexOfPoint[std::size_t(e[1])]));
        if (l > longest) longest = l, atLongest = mid;
        if (l < shortest) shortest = l, atShortest = mid;
    }
    if (longest > 2.0)
        addPlacedWarning(result.warnings, result.warningPlaces,
                         "the region's boundary edges are up to " + formatNumber(longest, 3) +
                             " times longer than the size asks (near " + formatPoint(atLongest, 6) +
                             "): the boundary nodes are kept, so the elements there cannot be good; ask for a larger size there",
                         atLongest);
    if (shortest < 0.5)
        addPlacedWarning(result.warnings, result.warningPlaces,
                         "the region's boundary edges are down to " + formatNumber(shortest, 3) +
                             " of the size asked (near " + formatPoint(atShortest, 6) +
                             "): the boundary nodes are kept, so the elements there cannot be good; ask for a smaller size there",
                         atShortest);
}

// The new faces' quality, as a frontal surface reports it: a copy of them alone (the cut's two
// rings of chart points are one set of vertices there).
FrontalQuality newFacesQuality(const ShellMesh& shell, const std::vector<VH>& vertexOf, const FrontalResult& mesh,
                               const frontal_surface::Chart& frame, const Surface& surface, const SizeField& size) {
    const TriMesh& m = shell.mesh();
    ShellMesh region_only;
    {
        TriMesh& r = region_only.mesh();
        std::vector<VH> copy(vertexOf.size());
        std::unordered_map<int, VH> copyOf;  // the cut's two rings are one set of vertices
        for (std::size_t i = 0; i < vertexOf.size(); ++i) {
            auto [it, inserted] = copyOf.emplace(vertexOf[i].idx(), VH());
            if (inserted) {
                it->second = r.add_vertex(m.point(vertexOf[i]));
                region_only.setUv(it->second, shell.wrapUv(frame.toParam(mesh.points[i])));
            }
            copy[i] = it->second;
        }
        for (const auto& t : mesh.triangles) {
            const FH f = r.add_face(copy[std::size_t(t[0])], copy[std::size_t(t[1])], copy[std::size_t(t[2])]);
            if (f.is_valid()) region_only.setFaceRegion(f, 0);
        }
        region_only.regions().push_back(Region{});
    }
    return frontalQuality(region_only, surface, size);
}

}  // namespace

RegionRemeshResult remeshRegion(ShellMesh& shell, FH seed, const Surface& surface, const SizeField& size, int passes,
                                const FrontalOptions& options) {
    const auto start = SteadyClock::now();
    TriMesh& m = shell.mesh();
    RegionChart chart = regionChart(shell, seed, surface);
    std::optional<SeamCut> cut;
    if (chart.wraps[0] && chart.wraps[1] && chart.singular.empty() && shell.periods().u == 1.0 && shell.periods().v == 1.0) {
        // Cut open along a parameter line: the radial parameter unwrapped into (at, at + 1).
        std::unordered_map<int, Vec2> none;
        for (const auto& [vi, uv] : chart.uv) none[vi] = uv;
        cut = chooseCut(shell, surface, size, regionDomain(shell, chart, none), options);
        for (auto& [vi, uv] : chart.uv) {
            const double above = uv[cut->radial] - cut->at;
            uv[cut->radial] = cut->at + (above - std::floor(above));
        }
        chart.wraps[std::size_t(cut->radial)] = false;
    }
    const frontal_surface::Chart frame = chooseChart(shell, surface, chart);
    std::unordered_map<int, Vec2> xy;
    for (const auto& [vi, uv] : chart.uv) xy[vi] = frame.toChart(uv);
    RegionDomain d = regionDomain(shell, chart, xy);
    // A face's chart corners from (u,v) unwrapped next to its first corner's (a face across the
    // cut line would otherwise span the annulus).
    const ChartPeriods periods = shell.periods();
    auto faceChart = [&](FH f) {
        std::array<Vec2, 3> t;
        int i = 0;
        Vec2 first = Vec2::Zero();
        for (VH v : m.fv_range(f)) {
            const Vec2 uv = i == 0 ? chart.uv.at(v.idx()) : unwrapNear(chart.uv.at(v.idx()), first, periods);
            if (i == 0) first = uv;
            t[std::size_t(i++)] = cut ? frame.toChart(uv) : xy.at(v.idx());
        }
        return t;
    };

    // Mesh on the side; the mesh is changed only once every pass has succeeded.
    RegionRemeshResult result;
    const frontal_surface::ChartMetric metric(surface, size, frame);
    refuseTooFineSize(chart.faces, faceChart, metric, options);
    warnAboutBoundarySpacing(shell, d, metric, result);
    // The cut line's nodes: a ring at each side of the band, the same nodes (seamNode).
    std::vector<int> seamNode(d.domain.points.size(), -1);
    if (cut) {
        const int along = 1 - cut->radial;
        const std::size_t n = cut->along.size();
        for (double side : {0.0, 1.0}) {
            const int base = int(d.domain.points.size());
            double area = 0.0;
            for (std::size_t k = 0; k < n; ++k) {
                Vec2 uv;
                uv[along] = cut->along[k];
                uv[cut->radial] = cut->at + side;
                d.domain.points.push_back(frame.toChart(uv));
                d.vertexOfPoint.push_back(VH());
                seamNode.push_back(int(k));
            }
            for (std::size_t k = 0; k < n; ++k)
                area += cross2(d.domain.points[std::size_t(base) + k], d.domain.points[std::size_t(base) + (k + 1) % n]);
            // The outer ring (side 1: the larger radius) counter-clockwise, the inner one clockwise.
            const bool forward = (area > 0.0) == (side == 1.0);
            for (std::size_t k = 0; k < n; ++k) {
                const int a = base + int(k), b = base + int((k + 1) % n);
                d.domain.boundary.push_back(forward ? std::array<int, 2>{a, b} : std::array<int, 2>{b, a});
            }
        }
    }
    FrontalResult mesh = meshFrontal(d.domain, metric, options);
    result.passes.push_back(mesh.times);
    for (int pass = 0; pass < passes; ++pass) {
        std::optional<BackgroundMetric> background =
            frontal_surface::gradedBackground(frame, d.domain.boundary, mesh, size, surface);
        if (!background) break;  // converged
        mesh = meshFrontal(d.domain, *background, options);
        result.passes.push_back(mesh.times);
    }

    const std::size_t fixed = d.domain.points.size();
    shell.reserveRoom(mesh.points.size() - fixed + (cut ? cut->along.size() : 0), 3 * mesh.triangles.size(),
                      mesh.triangles.size());
    const int region = shell.faceRegion(seed);
    std::unordered_set<int> keep;
    for (VH v : d.vertexOfPoint) keep.insert(v.idx());
    std::unordered_set<int> dropped;
    for (FH f : chart.faces) {
        for (VH v : m.fv_range(f))
            if (!keep.count(v.idx())) dropped.insert(v.idx());
        shell.faceIndex().remove(f.idx(), shell.faceBox(f));
        m.delete_face(f, false);
    }
    for (int vi : dropped) m.delete_vertex(m.vertex_handle(vi), false);
    result.facesRemoved = chart.faces.size();
    std::vector<VH> vertexOf = d.vertexOfPoint;
    if (cut) {
        std::vector<VH> seamVertex(cut->along.size());
        for (std::size_t k = 0; k < seamVertex.size(); ++k) {
            Vec2 uv;
            uv[1 - cut->radial] = cut->along[k];
            uv[cut->radial] = cut->at;
            seamVertex[k] = m.add_vertex(toOm(surface.point(uv.x(), uv.y())));
            shell.setUv(seamVertex[k], shell.wrapUv(uv));
        }
        for (std::size_t i = 0; i < fixed; ++i)
            if (seamNode[i] >= 0) vertexOf[i] = seamVertex[std::size_t(seamNode[i])];
    }
    for (std::size_t i = fixed; i < mesh.points.size(); ++i) {
        const Vec2 uv = frame.toParam(mesh.points[i]);
        const VH v = m.add_vertex(toOm(surface.point(uv.x(), uv.y())));
        shell.setUv(v, shell.wrapUv(uv));
        vertexOf.push_back(v);
    }
    std::vector<std::pair<int, Box3>> indexed;
    std::vector<double> alphas;
    for (const auto& t : mesh.triangles) {
        const FH f = m.add_face(vertexOf[std::size_t(t[0])], vertexOf[std::size_t(t[1])], vertexOf[std::size_t(t[2])]);
        if (!f.is_valid()) throw std::logic_error("remeshRegion: a new face does not fit the mesh");
        shell.setFaceRegion(f, region);
        shell.setStructuredCell(f, 0);
        indexed.emplace_back(f.idx(), shell.faceBox(f));
    }
    for (const auto& [pair, flags] : d.edgeFlags) {
        const HH h = m.find_halfedge(m.vertex_handle(pair.first), m.vertex_handle(pair.second));
        if (h.is_valid()) shell.setEdgeFlags(m.edge_handle(h), flags);
    }
    shell.faceIndex().insert(indexed);
    result.facesAdded = mesh.triangles.size();

    result.quality = newFacesQuality(shell, vertexOf, mesh, frame, surface, size);
    result.seconds = secondsSince(start);
    return result;
}

}  // namespace shellforge
