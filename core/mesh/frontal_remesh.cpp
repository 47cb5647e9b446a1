#include "mesh/frontal_remesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "geometry/format.h"
#include "geometry/stopwatch.h"
#include "mesh/internal/frontal_surface_geometry.h"
#include "mesh/internal/region_cut.h"
#include "mesh/quality.h"

namespace shellforge {

namespace {

using namespace mesh_handles;

bool crossable(const ShellMesh& mesh, EH e) { return mesh.edgeFlags(e) == 0 && !mesh.mesh().is_boundary(e); }

using region_cut::refuse;
using region_cut::RegionDomain;
using region_cut::SeamCut;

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

// The collapsed sides (poles, apexes) the region touches (0 bottom v=0, 1 right u=1, 2 top v=1,
// 3 left u=0), and a place at one of them.
std::set<int> collapsedSidesOf(const ShellMesh& shell, const Surface& surface, const RegionChart& chart, Vec3& place) {
    std::set<int> sides;
    for (int vi : chart.singular) {
        const auto it = chart.uv.find(vi);
        if (it == chart.uv.end()) continue;
        const Vec2 uv = it->second;
        Vec3 su, sv;
        surface.derivatives(uv.x(), uv.y(), su, sv);
        // The collapsed side runs along the parameter whose derivative vanishes.
        const bool alongU = su.squaredNorm() <= sv.squaredNorm();
        const double across = alongU ? uv.y() : uv.x();
        sides.insert(alongU ? (across < 0.5 ? 0 : 2) : (across < 0.5 ? 3 : 1));
        place = shell.position(shell.mesh().vertex_handle(vi));
    }
    return sides;
}

// The chart the region is meshed in. (u,v) unwrapped when it neither wraps nor touches a pole;
// a band wrapping around periodic direction k: an annulus, the angle 2 pi times that parameter,
// the radius exponential in the other (log-polar, conformal on average: the surface metric stays
// near isotropic in it, as the frontal mesher meshes best); a region touching one pole (apex) of
// a surface periodic along it: the polar disk centred there, as the frontal surface meshes it.
// The radial parameter of `chart`'s (u,v) is unwrapped; the angle is periodic in the chart anyway.
// A region wrapping both ways has been cut open along one direction first (SeamCut).
frontal_surface::Chart chooseChart(const ShellMesh& shell, const Surface& surface, const RegionChart& chart) {
    const ChartPeriods periods = shell.periods();
    constexpr double kTwoPi = 2.0 * std::numbers::pi;
    Vec3 polePlace = Vec3::Zero();
    const std::set<int> poleSides = collapsedSidesOf(shell, surface, chart, polePlace);
    for (int k = 0; k < 2; ++k)
        if (chart.wraps[std::size_t(k)] && periods[k] != 1.0)
            refuse("it wraps around a periodic direction whose period is not 1", chart.wrapPlace);
    if (!poleSides.empty()) {
        const int side = *poleSides.begin();
        const int along = (side == 0 || side == 2) ? 0 : 1;
        if (poleSides.size() > 1)
            refuse("it touches two poles or apexes of the surface that are not the two ends of a direction it is periodic "
                   "along (no polar chart holds either half)",
                   polePlace);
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

// One planar domain of the region in its chart, meshed on the side: the whole region, or one
// side of the line it is cut along.
struct RegionPiece {
    frontal_surface::Chart frame;
    RegionDomain d;
    std::vector<int> seamNode;  // per domain point: the cut node it is, or -1
    std::vector<FH> faces;      // the old faces it covers (for the size estimate)
    FrontalResult mesh;
    std::vector<VH> vertexOf;   // per mesh point, set by the weld
};

// The cut line's nodes as a loop of `piece`'s domain (the parameter line radial = at + offset
// in its chart): counter-clockwise when `outer` (the domain inside it), else clockwise.
void addCutRing(RegionPiece& piece, const SeamCut& cut, double offset, bool outer) {
    FrontalDomain& domain = piece.d.domain;
    const std::size_t n = cut.along.size(), base = domain.points.size();
    for (std::size_t k = 0; k < n; ++k) {
        Vec2 uv;
        uv[1 - cut.radial] = cut.along[k];
        uv[cut.radial] = cut.at + offset;
        domain.points.push_back(piece.frame.toChart(uv));
        piece.d.vertexOfPoint.push_back(VH());
        piece.seamNode.push_back(int(k));
    }
    double area = 0.0;
    for (std::size_t k = 0; k < n; ++k) area += cross2(domain.points[base + k], domain.points[base + (k + 1) % n]);
    const bool forward = (area > 0.0) == outer;
    for (std::size_t k = 0; k < n; ++k) {
        const int a = int(base + k), b = int(base + (k + 1) % n);
        domain.boundary.push_back(forward ? std::array<int, 2>{a, b} : std::array<int, 2>{b, a});
    }
}

// The part of `full` (in (u,v)) below (`low`) or above the cut line, its points in `frame`; no
// kept edge crosses the line (it lies in a gap of their intervals).
RegionDomain sideOfCut(const RegionDomain& full, const SeamCut& cut, bool low, const frontal_surface::Chart& frame) {
    RegionDomain d;
    std::vector<int> index(full.domain.points.size(), -1);
    for (std::size_t p = 0; p < full.domain.points.size(); ++p) {
        if ((full.domain.points[p][cut.radial] < cut.at) != low) continue;
        index[p] = int(d.domain.points.size());
        d.domain.points.push_back(frame.toChart(full.domain.points[p]));
        d.vertexOfPoint.push_back(full.vertexOfPoint[p]);
    }
    const auto mapped = [&](const std::array<int, 2>& e) {
        return std::array<int, 2>{index[std::size_t(e[0])], index[std::size_t(e[1])]};
    };
    for (const auto& e : full.domain.boundary)
        if (index[std::size_t(e[0])] >= 0) d.domain.boundary.push_back(mapped(e));
    for (const auto& e : full.domain.constraints)
        if (index[std::size_t(e[0])] >= 0) d.domain.constraints.push_back(mapped(e));
    if (low) d.edgeFlags = full.edgeFlags;  // restored once, by vertex indices
    return d;
}

// The two collapsed sides of a region that touches both ends of a direction the surface is
// periodic along and does not wrap the other way (a sphere's region round both poles): the one
// at radial parameter 0 first. Nothing otherwise.
std::optional<std::array<int, 2>> oppositePoles(const ShellMesh& shell, const Surface& surface, const RegionChart& chart) {
    Vec3 place = Vec3::Zero();
    const std::set<int> sides = collapsedSidesOf(shell, surface, chart, place);
    if (sides.size() != 2 || *sides.rbegin() != *sides.begin() + 2) return std::nullopt;  // {0, 2} or {1, 3}
    const int along = *sides.begin() == 0 ? 0 : 1;
    if (shell.periods()[along] != 1.0 || shell.periods()[1 - along] != 0.0 || chart.wraps[std::size_t(1 - along)])
        return std::nullopt;
    return along == 0 ? std::array<int, 2>{0, 2} : std::array<int, 2>{3, 1};
}

// The region cut along a latitude into two disks, each in the polar chart of its pole, the
// cut's nodes shared (one ring each).
std::vector<RegionPiece> twoPolePieces(const ShellMesh& shell, const Surface& surface, const SizeField& size,
                                       const RegionChart& chart, const std::array<int, 2>& poles,
                                       const FrontalOptions& options, std::optional<SeamCut>& cut) {
    const TriMesh& m = shell.mesh();
    const int radial = poles[0] == 0 ? 1 : 0;
    const RegionDomain full = regionDomain(shell, chart, chart.uv);
    cut = chooseLatitudeCut(shell, surface, size, full, radial, options);
    std::vector<RegionPiece> pieces(2);
    for (std::size_t k = 0; k < 2; ++k) {
        RegionPiece& piece = pieces[k];
        piece.frame = frontal_surface::Chart::polarAt(poles[k], true, 2.0 * std::numbers::pi);
        piece.d = sideOfCut(full, *cut, k == 0, piece.frame);
        piece.seamNode.assign(piece.d.domain.points.size(), -1);
        addCutRing(piece, *cut, 0.0, true);
    }
    for (FH f : chart.faces) {
        double mean = 0.0;
        for (VH v : m.fv_range(f)) mean += chart.uv.at(v.idx())[radial] / 3.0;
        pieces[mean < cut->at ? 0 : 1].faces.push_back(f);
    }
    return pieces;
}

// The region as planar pieces in their charts (SeamCut, twoPolePieces, chooseChart), with the
// cut's nodes when it is cut open.
std::vector<RegionPiece> regionPieces(const ShellMesh& shell, const Surface& surface, const SizeField& size,
                                      RegionChart& chart, const FrontalOptions& options, std::optional<SeamCut>& cut) {
    const ChartPeriods periods = shell.periods();
    if (chart.wraps[0] && chart.wraps[1] && chart.singular.empty() && periods.u == 1.0 && periods.v == 1.0) {
        // Cut open along a parameter line: the radial parameter unwrapped into (at, at + 1).
        cut = chooseCut(shell, surface, size, regionDomain(shell, chart, chart.uv), options);
        for (auto& [vi, uv] : chart.uv) {
            const double above = uv[cut->radial] - cut->at;
            uv[cut->radial] = cut->at + (above - std::floor(above));
        }
        chart.wraps[std::size_t(cut->radial)] = false;
    } else if (const std::optional<std::array<int, 2>> poles = oppositePoles(shell, surface, chart)) {
        return twoPolePieces(shell, surface, size, chart, *poles, options, cut);
    }
    std::vector<RegionPiece> pieces(1);
    RegionPiece& piece = pieces[0];
    piece.frame = chooseChart(shell, surface, chart);
    std::unordered_map<int, Vec2> xy;
    for (const auto& [vi, uv] : chart.uv) xy[vi] = piece.frame.toChart(uv);
    piece.d = regionDomain(shell, chart, xy);
    piece.seamNode.assign(piece.d.domain.points.size(), -1);
    piece.faces = chart.faces;
    if (cut) {
        // A ring at each side of the band, the same nodes: the outer (side 1, the larger
        // radius) counter-clockwise, the inner clockwise.
        addCutRing(piece, *cut, 0.0, false);
        addCutRing(piece, *cut, 1.0, true);
    }
    return pieces;
}

// The nodes a piece's size field asks for, estimated from a sample of its faces' chart areas
// times sqrt(det M) at their centroids (a size far too fine is refused at once, not after
// inserting the limit's nodes).
double estimatedNodes(const ShellMesh& shell, const RegionChart& chart, const RegionPiece& piece,
                      const frontal_surface::ChartMetric& metric) {
    const TriMesh& m = shell.mesh();
    const ChartPeriods periods = shell.periods();
    // A face's chart corners from (u,v) unwrapped next to its first corner's (a face across a
    // cut line would otherwise span the annulus).
    auto faceChart = [&](FH f) {
        std::array<Vec2, 3> t;
        int i = 0;
        Vec2 first = Vec2::Zero();
        for (VH v : m.fv_range(f)) {
            const Vec2 uv = i == 0 ? chart.uv.at(v.idx()) : unwrapNear(chart.uv.at(v.idx()), first, periods);
            if (i == 0) first = uv;
            t[std::size_t(i++)] = piece.frame.toChart(uv);
        }
        return t;
    };
    // Each sampled face's metric area (a log-polar chart's area and density vary by orders of
    // magnitude across it, so their means would not do).
    const std::vector<FH>& faces = piece.faces;
    double metricArea = 0.0;
    const std::size_t step = std::max<std::size_t>(1, faces.size() / 256);
    std::size_t samples = 0;
    for (std::size_t k = 0; k < faces.size(); k += step, ++samples) {
        const std::array<Vec2, 3> t = faceChart(faces[k]);
        metricArea += 0.5 * std::abs(cross2(t[1] - t[0], t[2] - t[0])) *
                      std::sqrt(std::max(0.0, metric.at((t[0] + t[1] + t[2]) / 3.0).determinant()));
    }
    metricArea *= double(faces.size()) / double(std::max<std::size_t>(1, samples));
    return metricArea / (std::sqrt(3.0) / 4.0) / 2.0;
}

// The boundary is kept as it is: say where its spacing is far from the size field's (the cut's
// new edges are at unit length: not looked at).
void warnAboutBoundarySpacing(const ShellMesh& shell, const RegionDomain& d, const frontal_surface::ChartMetric& metric,
                              RegionRemeshResult& result) {
    double longest = 0.0, shortest = 1e300;
    Vec3 atLongest = Vec3::Zero(), atShortest = Vec3::Zero();
    for (const auto& e : d.domain.boundary) {
        const VH va = d.vertexOfPoint[std::size_t(e[0])], vb = d.vertexOfPoint[std::size_t(e[1])];
        if (!va.is_valid() || !vb.is_valid()) continue;
        const Vec2 a = d.domain.points[std::size_t(e[0])], b = d.domain.points[std::size_t(e[1])];
        const double l = metricEdgeLength(metric.at(a), metric.at(b), b - a);
        const Vec3 mid = 0.5 * (shell.position(va) + shell.position(vb));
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

// The piece meshed in its chart: the first pass in the size field's metric, then up to `passes`
// adaptive passes; each pass's times added to `times` (both pieces of a cut region in one entry).
void meshPiece(RegionPiece& piece, const Surface& surface, const SizeField& size, int passes,
               const FrontalOptions& options, std::vector<FrontalTimes>& times) {
    const auto record = [&times](std::size_t pass, const FrontalTimes& t) {
        if (times.size() <= pass) times.resize(pass + 1);
        times[pass].front += t.front;
        times[pass].enhancement += t.enhancement;
    };
    const frontal_surface::ChartMetric metric(surface, size, piece.frame);
    piece.mesh = meshFrontal(piece.d.domain, metric, options);
    record(0, piece.mesh.times);
    for (int pass = 0; pass < passes; ++pass) {
        std::optional<BackgroundMetric> background =
            frontal_surface::gradedBackground(piece.frame, piece.d.domain.boundary, piece.mesh, size, surface);
        if (!background) break;  // converged
        piece.mesh = meshFrontal(piece.d.domain, *background, options);
        record(std::size_t(pass) + 1, piece.mesh.times);
    }
}

// The region's old faces and inner vertices replaced by the pieces' meshes: the kept nodes are
// the same vertices, the cut's nodes one new vertex each (shared by the pieces or the band's two
// rings), the new faces in `region`, the kept edges' flags restored. Returns the new faces' count.
std::size_t weldPieces(ShellMesh& shell, const Surface& surface, const RegionChart& chart,
                       const std::optional<SeamCut>& cut, std::vector<RegionPiece>& pieces, int region) {
    TriMesh& m = shell.mesh();
    std::size_t newNodes = cut ? cut->along.size() : 0, newFaces = 0;
    std::unordered_set<int> keep;
    for (const RegionPiece& piece : pieces) {
        newNodes += piece.mesh.points.size() - piece.d.domain.points.size();
        newFaces += piece.mesh.triangles.size();
        for (VH v : piece.d.vertexOfPoint)
            if (v.is_valid()) keep.insert(v.idx());
    }
    shell.reserveRoom(newNodes, 3 * newFaces, newFaces);
    std::unordered_set<int> dropped;
    for (FH f : chart.faces) {
        for (VH v : m.fv_range(f))
            if (!keep.count(v.idx())) dropped.insert(v.idx());
        shell.faceIndex().remove(f.idx(), shell.faceBox(f));
        m.delete_face(f, false);
    }
    for (int vi : dropped) m.delete_vertex(m.vertex_handle(vi), false);
    std::vector<VH> seamVertex(cut ? cut->along.size() : 0);
    for (std::size_t k = 0; k < seamVertex.size(); ++k) {
        Vec2 uv;
        uv[1 - cut->radial] = cut->along[k];
        uv[cut->radial] = cut->at;
        seamVertex[k] = m.add_vertex(toOm(surface.point(uv.x(), uv.y())));
        shell.setUv(seamVertex[k], shell.wrapUv(uv));
    }
    std::vector<std::pair<int, Box3>> indexed;
    for (RegionPiece& piece : pieces) {
        const std::size_t fixed = piece.d.domain.points.size();
        piece.vertexOf = piece.d.vertexOfPoint;
        for (std::size_t i = 0; i < fixed; ++i)
            if (piece.seamNode[i] >= 0) piece.vertexOf[i] = seamVertex[std::size_t(piece.seamNode[i])];
        for (std::size_t i = fixed; i < piece.mesh.points.size(); ++i) {
            const Vec2 uv = piece.frame.toParam(piece.mesh.points[i]);
            const VH v = m.add_vertex(toOm(surface.point(uv.x(), uv.y())));
            shell.setUv(v, shell.wrapUv(uv));
            piece.vertexOf.push_back(v);
        }
        for (const auto& t : piece.mesh.triangles) {
            const FH f = m.add_face(piece.vertexOf[std::size_t(t[0])], piece.vertexOf[std::size_t(t[1])],
                                    piece.vertexOf[std::size_t(t[2])]);
            if (!f.is_valid()) throw std::logic_error("remeshRegion: a new face does not fit the mesh");
            shell.setFaceRegion(f, region);
            shell.setStructuredCell(f, 0);
            indexed.emplace_back(f.idx(), shell.faceBox(f));
        }
        for (const auto& [pair, flags] : piece.d.edgeFlags) {
            const HH h = m.find_halfedge(m.vertex_handle(pair.first), m.vertex_handle(pair.second));
            if (h.is_valid()) shell.setEdgeFlags(m.edge_handle(h), flags);
        }
    }
    shell.faceIndex().insert(indexed);
    return newFaces;
}

// The new faces' quality, as a frontal surface reports it: a copy of them alone (the pieces'
// shared cut nodes, and a band's two rings, one set of vertices there).
FrontalQuality newFacesQuality(const ShellMesh& shell, const std::vector<RegionPiece>& pieces, const Surface& surface,
                               const SizeField& size) {
    const TriMesh& m = shell.mesh();
    ShellMesh region_only;
    TriMesh& r = region_only.mesh();
    std::unordered_map<int, VH> copyOf;
    for (const RegionPiece& piece : pieces) {
        std::vector<VH> copy(piece.vertexOf.size());
        for (std::size_t i = 0; i < copy.size(); ++i) {
            const VH v = piece.vertexOf[i];
            auto [it, inserted] = copyOf.emplace(v.idx(), VH());
            if (inserted) {
                it->second = r.add_vertex(m.point(v));
                region_only.setUv(it->second, shell.uv(v));
            }
            copy[i] = it->second;
        }
        for (const auto& t : piece.mesh.triangles) {
            const FH f = r.add_face(copy[std::size_t(t[0])], copy[std::size_t(t[1])], copy[std::size_t(t[2])]);
            if (f.is_valid()) region_only.setFaceRegion(f, 0);
        }
    }
    region_only.regions().push_back(Region{});
    return frontalQuality(region_only, surface, size);
}

}  // namespace

RegionRemeshResult remeshRegion(ShellMesh& shell, FH seed, const Surface& surface, const SizeField& size, int passes,
                                const FrontalOptions& options) {
    const auto start = SteadyClock::now();
    RegionChart chart = regionChart(shell, seed, surface);
    std::optional<SeamCut> cut;
    std::vector<RegionPiece> pieces = regionPieces(shell, surface, size, chart, options, cut);

    // Mesh on the side; the mesh is changed only once every piece and pass has succeeded.
    RegionRemeshResult result;
    double nodes = 0.0;
    for (const RegionPiece& piece : pieces) {
        const frontal_surface::ChartMetric metric(surface, size, piece.frame);
        nodes += estimatedNodes(shell, chart, piece, metric);
        warnAboutBoundarySpacing(shell, piece.d, metric, result);
    }
    if (nodes > double(options.maxNodes))
        throw MeshingError("cannot remesh the region: the size field asks for about " + formatNumber(nodes, 3) +
                           " nodes, more than the limit of " + std::to_string(options.maxNodes) + ": give a larger size");
    for (RegionPiece& piece : pieces) meshPiece(piece, surface, size, passes, options, result.passes);

    result.facesRemoved = chart.faces.size();
    result.facesAdded = weldPieces(shell, surface, chart, cut, pieces, shell.faceRegion(seed));
    result.quality = newFacesQuality(shell, pieces, surface, size);
    result.seconds = secondsSince(start);
    return result;
}

}  // namespace shellforge
