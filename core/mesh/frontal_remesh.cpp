#include "mesh/frontal_remesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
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
// (u,v) for each of their vertices, propagated face to face so that the region is continuous in
// one chart; a vertex reached with two different copies means the region wraps around a period.
struct RegionChart {
    std::vector<FH> faces;
    std::unordered_map<int, Vec2> uv;  // vertex index -> unwrapped (u,v)
};

RegionChart regionChart(const ShellMesh& shell, FH seed) {
    const TriMesh& m = shell.mesh();
    const ChartPeriods periods = shell.periods();
    RegionChart chart;
    std::unordered_set<int> seen{seed.idx()};
    std::vector<FH> stack{seed};
    {
        const VH v0 = *m.cfv_iter(seed);
        chart.uv[v0.idx()] = shell.uv(v0);
    }
    while (!stack.empty()) {
        const FH f = stack.back();
        stack.pop_back();
        chart.faces.push_back(f);
        // A reference already in the chart, then every corner near it.
        Vec2 reference = Vec2::Zero();
        bool found = false;
        for (VH v : m.fv_range(f))
            if (auto it = chart.uv.find(v.idx()); it != chart.uv.end() && !found) reference = it->second, found = true;
        for (VH v : m.fv_range(f)) {
            const Vec2 uv = unwrapNear(shell.uv(v), reference, periods);
            auto [it, inserted] = chart.uv.emplace(v.idx(), uv);
            if (!inserted && (it->second - uv).cwiseAbs().maxCoeff() > 0.25)
                refuse("it wraps around the surface's periodic direction (one chart cannot hold it)", shell.position(v));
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


// The region's boundary as directed chart edges (domain on the left, as its faces are
// counter-clockwise about S_u x S_v), with the mesh vertex of every point.
struct RegionDomain {
    FrontalDomain domain;
    std::vector<VH> vertexOfPoint;
    std::map<std::pair<int, int>, std::uint8_t> edgeFlags;  // by vertex indices, lower first
};

RegionDomain regionDomain(const ShellMesh& shell, const RegionChart& chart) {
    const TriMesh& m = shell.mesh();
    std::unordered_set<int> inRegion;
    for (FH f : chart.faces) inRegion.insert(f.idx());
    RegionDomain d;
    std::unordered_map<int, int> pointOf;
    auto point = [&](VH v) {
        auto [it, inserted] = pointOf.emplace(v.idx(), int(d.domain.points.size()));
        if (inserted) {
            d.domain.points.push_back(chart.uv.at(v.idx()));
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
    return d;
}

}  // namespace

RegionRemeshResult remeshRegion(ShellMesh& shell, FH seed, const Surface& surface, const SizeField& size, int passes,
                                const FrontalOptions& options) {
    const auto start = SteadyClock::now();
    TriMesh& m = shell.mesh();
    const RegionChart chart = regionChart(shell, seed);
    // A pole or an apex: S_u x S_v vanishes there and (u,v) is no chart.
    for (const auto& [vi, uv] : chart.uv) {
        Vec3 su, sv;
        surface.derivatives(uv.x(), uv.y(), su, sv);
        if (!(su.cross(sv).norm() > 1e-12 * std::max(su.squaredNorm(), sv.squaredNorm())))
            refuse("it touches a pole or an apex of the surface, where (u,v) is no chart", shell.position(m.vertex_handle(vi)));
    }
    RegionDomain d = regionDomain(shell, chart);

    // Mesh on the side; the mesh is changed only once every pass has succeeded.
    RegionRemeshResult result;
    const frontal_surface::ChartMetric metric(surface, size, frontal_surface::Chart{});
    {
        // A size far too fine: refused at once from an estimate (the region's faces' chart area
        // times sqrt(det M) at a sample of their centroids), not after inserting the limit's nodes.
        double area = 0.0, density = 0.0;
        int samples = 0;
        const std::size_t step = std::max<std::size_t>(1, chart.faces.size() / 256);
        for (std::size_t k = 0; k < chart.faces.size(); ++k) {
            std::array<Vec2, 3> t;
            int i = 0;
            for (VH v : m.fv_range(chart.faces[k])) t[std::size_t(i++)] = chart.uv.at(v.idx());
            area += 0.5 * std::abs(cross2(t[1] - t[0], t[2] - t[0]));
            if (k % step == 0) density += std::sqrt(std::max(0.0, metric.at((t[0] + t[1] + t[2]) / 3.0).determinant())), ++samples;
        }
        const double nodes = area * density / std::max(1, samples) / (std::sqrt(3.0) / 4.0) / 2.0;
        if (nodes > double(options.maxNodes))
            throw MeshingError("cannot remesh the region: the size field asks for about " + formatNumber(nodes, 3) +
                               " nodes, more than the limit of " + std::to_string(options.maxNodes) + ": give a larger size");
    }
    {
        // The boundary is kept as it is: say where its spacing is far from the size field's.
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
    FrontalResult mesh = meshFrontal(d.domain, metric, options);
    result.passes.push_back(mesh.times);
    for (int pass = 0; pass < passes; ++pass) {
        std::optional<BackgroundMetric> background =
            frontal_surface::gradedBackground(frontal_surface::Chart{}, d.domain.boundary, mesh, size, surface);
        if (!background) break;  // converged
        mesh = meshFrontal(d.domain, *background, options);
        result.passes.push_back(mesh.times);
    }

    const std::size_t fixed = d.domain.points.size();
    shell.reserveRoom(mesh.points.size() - fixed, 3 * mesh.triangles.size(), mesh.triangles.size());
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
    for (std::size_t i = fixed; i < mesh.points.size(); ++i) {
        const Vec2 uv = mesh.points[i];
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

    // The new faces' quality, as a frontal surface reports it.
    ShellMesh region_only;
    {
        TriMesh& r = region_only.mesh();
        std::vector<VH> copy(vertexOf.size());
        for (std::size_t i = 0; i < vertexOf.size(); ++i) {
            copy[i] = r.add_vertex(m.point(vertexOf[i]));
            region_only.setUv(copy[i], mesh.points[i]);
        }
        for (const auto& t : mesh.triangles) {
            const FH f = r.add_face(copy[std::size_t(t[0])], copy[std::size_t(t[1])], copy[std::size_t(t[2])]);
            if (f.is_valid()) region_only.setFaceRegion(f, 0);
        }
        region_only.regions().push_back(Region{});
    }
    result.quality = frontalQuality(region_only, surface, size);
    result.seconds = secondsSince(start);
    return result;
}

}  // namespace shellforge
