// The facet repair: soup -> welded, triangulated, deduplicated, oriented triangles, and the report
// (the steps are listed in the header). Each step is a function below; the topological ones live
// in mesh/internal (point_weld, polygon_split, facet_topology, self_intersections).
#include "mesh/facet_repair.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>

#include "geometry/format.h"
#include "geometry/predicates.h"
#include "geometry/stopwatch.h"
#include "mesh/internal/facet_topology.h"
#include "mesh/internal/point_weld.h"
#include "mesh/internal/polygon_split.h"
#include "mesh/internal/self_intersections.h"

namespace shellforge {
namespace {

using internal::Triangle;

// Marks a polygon that did not give triangles, until the degenerate faces are counted.
constexpr Triangle kDroppedPolygon{-1, -1, -1};

std::string placeSuffix(long place, bool bytes) {
    if (place < 0) return "";
    return std::string(bytes ? " (byte " : " (line ") + std::to_string(place) + ")";
}

std::string polygonText(const PolygonSoup& soup, std::size_t k) {
    const long place = k < soup.polygonPlace.size() ? soup.polygonPlace[k] : -1;
    return "polygon " + std::to_string(k) + placeSuffix(place, soup.placesAreBytes);
}

void checkSoup(const PolygonSoup& soup, double tolerance) {
    if (!std::isfinite(tolerance) || tolerance < 0.0) {
        throw FacetRepairError("the weld tolerance must be a finite distance of 0 or more, not " +
                               formatNumber(tolerance));
    }
    for (std::size_t i = 0; i < soup.points.size(); ++i) {
        if (!soup.points[i].allFinite()) {
            const std::string what = soup.format.empty() ? "soup" : soup.format + " data";
            throw FacetRepairError("point " + std::to_string(i) + " of the " + what +
                                   " has a non-finite coordinate " + formatPoint(soup.points[i]));
        }
    }
    if (soup.offsets.empty() || soup.offsets.front() != 0 ||
        std::size_t(soup.offsets.back()) != soup.corners.size()) {
        throw FacetRepairError("the polygon offsets do not start at 0 and end at the " +
                               std::to_string(soup.corners.size()) + " corners");
    }
    const long n = long(soup.points.size());
    for (std::size_t k = 0; k + 1 < soup.offsets.size(); ++k) {
        if (soup.offsets[k + 1] < soup.offsets[k]) {
            throw FacetRepairError("the polygon offsets decrease at " + polygonText(soup, k));
        }
        for (int c = soup.offsets[k]; c < soup.offsets[k + 1]; ++c) {
            const int v = soup.corners[std::size_t(c)];
            if (v < 0 || v >= n) {
                throw FacetRepairError(polygonText(soup, k) + " refers to point " +
                                       std::to_string(v) + ", but there are " + std::to_string(n) +
                                       " points");
            }
        }
    }
}

struct Work {
    const PolygonSoup& soup;
    FacetImportReport& report;
    std::vector<int> weld;            // per soup point, its representative
    std::vector<Triangle> triangles;  // soup point indices until compacted
    std::vector<int> source;          // per triangle, its polygon

    long filePlace(int polygon) const {
        return std::size_t(polygon) < soup.polygonPlace.size()
                   ? soup.polygonPlace[std::size_t(polygon)]
                   : -1;
    }
    void addPlace(std::vector<FacetDefect>& places, const Vec3& point, int polygon) const {
        if (places.size() < FacetImportReport::kMaxPlaces)
            places.push_back({point, filePlace(polygon)});
    }
};

Vec3 meanOf(const std::vector<Vec3>& points, const int* corners, int n) {
    Vec3 sum = Vec3::Zero();
    for (int i = 0; i < n; ++i) sum += points[std::size_t(corners[i])];
    return n ? Vec3(sum / n) : Vec3::Zero();
}

// Step 3: welded corners, consecutive repeats removed, polygons split into triangles.
void splitPolygons(Work& w) {
    const PolygonSoup& soup = w.soup;
    std::vector<int> corners;
    internal::PolygonSplitScratch scratch;
    w.triangles.reserve(soup.corners.size() / 3 + soup.polygonCount());
    w.source.reserve(w.triangles.capacity());
    for (std::size_t k = 0; k < soup.polygonCount(); ++k) {
        corners.clear();
        for (int c = soup.offsets[k]; c < soup.offsets[k + 1]; ++c) {
            const int v = w.weld[std::size_t(soup.corners[std::size_t(c)])];
            if (corners.empty() || corners.back() != v) corners.push_back(v);
        }
        while (corners.size() > 1 && corners.back() == corners.front()) corners.pop_back();
        const int n = int(corners.size());
        bool ok = n >= 3;
        if (n == 3) {
            w.triangles.push_back({corners[0], corners[1], corners[2]});
        } else if (ok) {
            ok = internal::splitPolygon(soup.points, corners.data(), n, w.triangles, scratch);
            if (ok) ++w.report.polygonsTriangulated;
        }
        if (!ok) w.triangles.push_back(kDroppedPolygon);  // counted in file order with the rest
        w.source.resize(w.triangles.size(), int(k));
    }
}

// Three distinct points, exactly collinear iff collinear in all three axis projections.
bool zeroArea(const Vec3& a, const Vec3& b, const Vec3& c) {
    for (int axis = 0; axis < 3; ++axis) {
        const int i = (axis + 1) % 3, j = (axis + 2) % 3;
        if (orientation(Vec2(a[i], a[j]), Vec2(b[i], b[j]), Vec2(c[i], c[j])) != 0) return false;
    }
    return true;
}

// Step 4a: degenerate triangles removed in place (order kept).
void dropDegenerate(Work& w) {
    const std::vector<Vec3>& pts = w.soup.points;
    std::size_t kept = 0;
    for (std::size_t f = 0; f < w.triangles.size(); ++f) {
        const Triangle t = w.triangles[f];
        if (t == kDroppedPolygon) {
            const PolygonSoup& soup = w.soup;
            const std::size_t k = std::size_t(w.source[f]);
            const int* corners = soup.corners.data() + soup.offsets[k];
            ++w.report.degenerateFacesDropped;
            w.addPlace(w.report.degenerateFacePlaces,
                       meanOf(soup.points, corners, soup.offsets[k + 1] - soup.offsets[k]), int(k));
            continue;
        }
        const Vec3 &a = pts[std::size_t(t[0])], &b = pts[std::size_t(t[1])],
                   &c = pts[std::size_t(t[2])];
        if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || zeroArea(a, b, c)) {
            ++w.report.degenerateFacesDropped;
            w.addPlace(w.report.degenerateFacePlaces, (a + b + c) / 3.0, w.source[f]);
            continue;
        }
        w.triangles[kept] = t;
        w.source[kept] = w.source[f];
        ++kept;
    }
    w.triangles.resize(kept);
    w.source.resize(kept);
}

// Step 4b, on compacted vertex indices: duplicates share their lowest vertex, so faces are
// bucketed by it (a counting sort, which keeps file order within a bucket and touches memory
// in the mesh's own order, unlike a hash table) and each bucket sorted by the vertex triple.
void dropDuplicates(Work& w, const std::vector<Vec3>& points) {
    const std::size_t n = w.triangles.size();
    std::vector<int> offsets(points.size() + 1, 0);
    auto sortedOf = [&](std::size_t f) {
        Triangle key = w.triangles[f];
        std::sort(key.begin(), key.end());
        return key;
    };
    for (std::size_t f = 0; f < n; ++f) ++offsets[std::size_t(sortedOf(f)[0]) + 1];
    for (std::size_t v = 0; v < points.size(); ++v) offsets[v + 1] += offsets[v];
    std::vector<std::pair<Triangle, int>> bucketed(n);
    {
        std::vector<int> fill(offsets.begin(), offsets.end() - 1);
        for (std::size_t f = 0; f < n; ++f) {
            const Triangle key = sortedOf(f);
            bucketed[std::size_t(fill[std::size_t(key[0])]++)] = {key, int(f)};
        }
    }
    std::vector<std::uint8_t> duplicate(n, 0);
    for (std::size_t v = 0; v < points.size(); ++v) {
        const auto begin = bucketed.begin() + offsets[v], end = bucketed.begin() + offsets[v + 1];
        if (end - begin < 2) continue;
        std::sort(begin, end);  // by triple, then by face: the first of equal triples is kept
        for (auto it = begin + 1; it != end; ++it)
            if (it->first == (it - 1)->first) duplicate[std::size_t(it->second)] = 1;
    }
    std::size_t kept = 0;
    for (std::size_t f = 0; f < n; ++f) {
        if (duplicate[f]) {
            const Triangle& t = w.triangles[f];
            ++w.report.duplicateFacesDropped;
            w.addPlace(w.report.duplicateFacePlaces,
                       (points[std::size_t(t[0])] + points[std::size_t(t[1])] +
                        points[std::size_t(t[2])]) /
                           3.0,
                       w.source[f]);
            continue;
        }
        w.triangles[kept] = w.triangles[f];
        w.source[kept] = w.source[f];
        ++kept;
    }
    w.triangles.resize(kept);
    w.source.resize(kept);
}

// Step 5 prelude: the points the triangles use, renumbered in the soup's order.
std::vector<Vec3> compactPoints(Work& w) {
    std::vector<int> index(w.soup.points.size(), -1);
    for (const Triangle& t : w.triangles)
        for (int v : t) index[std::size_t(v)] = 0;
    std::vector<Vec3> points;
    for (std::size_t i = 0; i < index.size(); ++i) {
        if (index[i] == 0) index[i] = int(points.size()), points.push_back(w.soup.points[i]);
    }
    for (Triangle& t : w.triangles)
        for (int& v : t) v = index[std::size_t(v)];
    return points;
}

void countUnreferenced(const PolygonSoup& soup, FacetImportReport& report) {
    std::vector<std::uint8_t> used(soup.points.size(), 0);
    for (int v : soup.corners) used[std::size_t(v)] = 1;
    report.pointsUnreferenced = int(std::count(used.begin(), used.end(), 0));
}

// Steps 5 to 7 but the self-intersections (whose index needs memory: the topology goes first).
void analyseTopology(Work& w, FacetMesh& mesh) {
    FacetImportReport& r = w.report;
    const std::vector<Vec3>& pts = mesh.points;
    std::vector<Triangle>& tris = mesh.triangles;
    internal::FacetTopology topo = internal::buildTopology(tris, int(pts.size()));
    r.nonManifoldEdges = int(topo.nonManifoldEdges.size());
    for (const auto& e : topo.nonManifoldEdges) {
        w.addPlace(r.nonManifoldEdgePlaces, 0.5 * (pts[std::size_t(e.a)] + pts[std::size_t(e.b)]),
                   w.source[std::size_t(e.face)]);
    }
    Vec3 lo = pts.empty() ? Vec3::Zero() : pts[0], hi = lo;
    for (const Vec3& p : pts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    const internal::OrientationSummary o =
        internal::orientComponents(tris, topo, pts, 0.5 * (lo + hi));
    r.components = o.components;
    r.facesFlipped = o.facesFlipped;
    r.nonOrientableComponents = o.nonOrientableComponents;
    r.nonManifoldVertices = internal::findNonManifoldVertices(tris, topo, [&](int v, int f) {
        w.addPlace(r.nonManifoldVertexPlaces, pts[std::size_t(v)], w.source[std::size_t(f)]);
    });
    const internal::BoundarySummary b = internal::findBoundaryLoops(tris, topo, int(pts.size()));
    r.boundaryEdges = b.edges;
    r.boundaryLoops = b.loops;
    for (const Triangle& tri : tris) {
        const Vec3& a = pts[std::size_t(tri[0])];
        r.area += 0.5 * (pts[std::size_t(tri[1])] - a).cross(pts[std::size_t(tri[2])] - a).norm();
    }
    const bool orientable = o.nonOrientableComponents == 0;
    r.closed = !tris.empty() && b.edges == 0 && r.nonManifoldEdges == 0 && orientable;
    if (!tris.empty() && o.openComponents == 0 && orientable) r.volume = o.closedVolume;
}

std::string firstAt(const std::vector<FacetDefect>& places, bool bytes) {
    if (places.empty()) return "";
    return ", the first at " + formatPoint(places[0].point, 6) +
           placeSuffix(places[0].filePlace, bytes);
}

std::string count(int n, const char* one, const char* many) {
    return std::to_string(n) + " " + (n == 1 ? one : many);
}

void writeWarnings(FacetImportReport& r, int movedWelds, double tolerance, bool empty) {
    auto& out = r.warnings;
    const bool by = r.placesAreBytes;
    // The warning about to be written is at the first of `places` (kept beside its text).
    const auto placeNext = [&r](const std::vector<FacetDefect>& places) {
        if (!places.empty()) r.warningPlaces.push_back(WarningPlace{r.warnings.size(), places.front().point, {}});
    };
    if (movedWelds > 0)
        out.push_back(count(movedWelds, "point was", "points were") +
                      " merged with a point less than " + formatNumber(tolerance, 6) +
                      " away (the weld tolerance).");
    if (r.pointsUnreferenced > 0)
        out.push_back(count(r.pointsUnreferenced, "point is", "points are") +
                      " used by no polygon and left out.");
    if (r.degenerateFacesDropped > 0) {
        placeNext(r.degenerateFacePlaces);
        out.push_back(
            count(r.degenerateFacesDropped, "degenerate face was", "degenerate faces were") +
            " dropped (corners repeated after welding, zero area, or a polygon crossing "
            "itself)" +
            firstAt(r.degenerateFacePlaces, by) + ".");
    }
    if (r.duplicateFacesDropped > 0) {
        placeNext(r.duplicateFacePlaces);
        out.push_back(count(r.duplicateFacesDropped, "face repeats", "faces repeat") +
                      " the corners of an earlier face and " +
                      (r.duplicateFacesDropped == 1 ? "was" : "were") + " dropped" +
                      firstAt(r.duplicateFacePlaces, by) + ".");
    }
    if (r.facesFlipped > 0)
        out.push_back(count(r.facesFlipped, "face was", "faces were") +
                      " turned over to make the orientation consistent (outward where the surface "
                      "is closed).");
    if (r.nonOrientableComponents > 0)
        out.push_back(count(r.nonOrientableComponents, "part", "parts") +
                      " of the surface cannot be oriented consistently (like a Moebius strip): "
                      "some neighbouring faces keep opposite orientations.");
    if (r.nonManifoldEdges > 0) {
        placeNext(r.nonManifoldEdgePlaces);
        out.push_back(count(r.nonManifoldEdges, "edge is", "edges are") +
                      " shared by more than two faces" + firstAt(r.nonManifoldEdgePlaces, by) +
                      ".");
    }
    if (r.nonManifoldVertices > 0) {
        placeNext(r.nonManifoldVertexPlaces);
        out.push_back(count(r.nonManifoldVertices, "vertex joins", "vertices join") +
                      " faces that are not otherwise connected around it" +
                      firstAt(r.nonManifoldVertexPlaces, by) + ".");
    }
    if (r.boundaryLoops > 0)
        out.push_back(
            "The surface is open: " + count(r.boundaryLoops, "boundary loop", "boundary loops") +
            " (holes or borders) of " + count(r.boundaryEdges, "edge", "edges") + " in all.");
    if (r.selfIntersections > 0) {
        placeNext(r.selfIntersectionPlaces);
        out.push_back(count(r.selfIntersections, "pair", "pairs") + " of faces intersect" +
                      firstAt(r.selfIntersectionPlaces, by) + ".");
    }
    if (r.touchingFaces > 0) {
        placeNext(r.touchingFacePlaces);
        out.push_back(count(r.touchingFaces, "pair", "pairs") +
                      " of faces touch without sharing a vertex or edge there (a vertex on "
                      "another face, a T-junction)" +
                      firstAt(r.touchingFacePlaces, by) + ".");
    }
    if (empty)
        out.push_back(r.degenerateFacesDropped > 0
                          ? "No face left after removing " + count(r.degenerateFacesDropped,
                                                                   "degenerate face.",
                                                                   "degenerate faces.")
                          : std::string("The file has no faces."));
}

}  // namespace

RepairedFacets repairFacets(const PolygonSoup& soup, double weldTolerance,
                            FacetRepairTimings* timings) {
    FacetRepairTimings t;
    const auto start = SteadyClock::now();
    auto lap = [&, last = start](double& into) mutable {
        const auto now = SteadyClock::now();
        into = std::chrono::duration<double>(now - last).count();
        last = now;
    };
    checkSoup(soup, weldTolerance);
    RepairedFacets out;
    FacetImportReport& r = out.report;
    r.format = soup.format;
    r.placesAreBytes = soup.placesAreBytes;
    r.pointsRead = int(soup.points.size());
    r.polygonsRead = int(soup.polygonCount());
    countUnreferenced(soup, r);
    lap(t.check);
    Work w{soup, r, internal::weldPoints(soup.points, weldTolerance), {}, {}};
    int movedWelds = 0;
    for (std::size_t i = 0; i < w.weld.size(); ++i) {
        if (w.weld[i] == int(i)) continue;
        ++r.verticesWelded;
        movedWelds += soup.points[i] != soup.points[std::size_t(w.weld[i])];
    }
    lap(t.weld);
    splitPolygons(w);
    std::vector<int>().swap(w.weld);  // no longer needed: its memory goes to the later steps
    lap(t.split);
    dropDegenerate(w);
    out.mesh.points = compactPoints(w);
    dropDuplicates(w, out.mesh.points);
    out.mesh.triangles = std::move(w.triangles);
    lap(t.clean);
    analyseTopology(w, out.mesh);
    lap(t.topology);
    const internal::SelfIntersectionCounts contacts = internal::findSelfIntersections(
        out.mesh.points, out.mesh.triangles, [&](int f, int, const Vec3& at, bool crosses) {
            w.addPlace(crosses ? r.selfIntersectionPlaces : r.touchingFacePlaces, at,
                       w.source[std::size_t(f)]);
        });
    r.selfIntersections = contacts.crossing;
    r.touchingFaces = contacts.touching;
    lap(t.selfIntersections);
    out.triangleSource = std::move(w.source);
    r.pointsMovedByWeld = movedWelds;
    r.weldTolerance = weldTolerance;
    writeWarnings(r, movedWelds, weldTolerance, out.mesh.triangles.empty());
    t.total = secondsSince(start);
    if (timings) *timings = t;
    return out;
}

FacetImportReport placedFacetReport(const FacetImportReport& own, const Eigen::Matrix3d& linear,
                                    const Vec3& translation, double scale, bool empty) {
    FacetImportReport r = own;
    for (auto* places : {&r.degenerateFacePlaces, &r.duplicateFacePlaces, &r.nonManifoldEdgePlaces,
                         &r.nonManifoldVertexPlaces, &r.selfIntersectionPlaces, &r.touchingFacePlaces})
        for (FacetDefect& d : *places) d.point = linear * d.point + translation;
    r.area = own.area * scale * scale;
    if (own.volume) r.volume = *own.volume * scale * scale * scale;
    r.weldTolerance = own.weldTolerance * scale;
    r.warnings.clear();
    r.warningPlaces.clear();
    writeWarnings(r, r.pointsMovedByWeld, r.weldTolerance, empty);
    return r;
}

}  // namespace shellforge
