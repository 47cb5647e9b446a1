#include "ops/intersect.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <future>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include "geometry/format.h"
#include "geometry/lines.h"
#include "geometry/stopwatch.h"
#include "mesh/local_refinement.h"
#include "mesh/quality.h"
#include "ops/intersection_curves.h"
#include "ops/surface_newton.h"
#include "ops/trim_remesh.h"

namespace shellforge {

namespace {

using namespace mesh_handles;

// The floor for any triangle of a finished mesh.
constexpr double kSliverAlpha = 0.05;

// Where one attempt found a mesh too coarse: per mesh (0: A, 1: B), the edges to bisect and
// the faces to refine (indices into the meshes as that attempt left them before trimming).
// A later attempt starts from the restored meshes and replays every request in order, which
// gives the same meshes again, so the indices keep their meaning.
struct RefinementRequest {
    std::array<std::vector<int>, 2> edges, faces;
};

// One request applied to one mesh; the counts summed.
void refineAsRequested(ShellMesh& mesh, const Surface& surface, const RefinementRequest& request,
                       int side, MeshCheckpoint& undo, LocalRefinement& total) {
    std::vector<char> touched;
    const LocalRefinement byEdges =
        splitEdges(mesh, surface, request.edges[std::size_t(side)], undo, touched);
    const LocalRefinement byFaces =
        refineFaces(mesh, surface, request.faces[std::size_t(side)], undo, touched);
    for (const LocalRefinement& r : {byEdges, byFaces}) {
        if (r.nearFixed > 0 && total.nearFixed == 0) total.firstNearFixed = r.firstNearFixed;
        total.faceSplits += r.faceSplits;
        total.edgeSplits += r.edgeSplits;
        total.nearFixed += r.nearFixed;
    }
}

// The faces a curve passes through on one mesh (its band seeds) with where each is, taken
// before the trim removes them: a folded band asks for those near the fold refined.
struct SeedFace {
    int face = -1;
    Vec3 centroid = Vec3::Zero();
    double longestEdge = 0.0;
};
std::vector<SeedFace> seedFaces(const IntersectionCurves& found, int side, const ShellMesh& mesh) {
    const TriMesh& m = mesh.mesh();
    std::vector<SeedFace> out;
    for (const IntersectionCurve& c : found.curves)
        for (const int f : side == 0 ? c.facesA : c.facesB) {
            const TriMesh::FaceHandle fh = m.face_handle(f);
            if (m.status(fh).deleted()) continue;
            std::array<Vec3, 3> p;
            int k = 0;
            for (const auto v : m.fv_range(fh)) p[std::size_t(k++)] = mesh.position(v);
            out.push_back(
                {f, (p[0] + p[1] + p[2]) / 3.0,
                 std::max({(p[1] - p[0]).norm(), (p[2] - p[1]).norm(), (p[0] - p[2]).norm()})});
        }
    return out;
}

// The seed faces near a folded face's centroid: those whose centroid is within two of their
// own longest edges of it (the faces whose band the fold is in, and their neighbours along
// the curve), so that the band there is re-meshed from faces half as large.
std::vector<int> seedFacesNear(const std::vector<SeedFace>& seeds, const Vec3& at) {
    std::vector<int> faces;
    for (const SeedFace& f : seeds)
        if ((f.centroid - at).norm() <= 2.0 * f.longestEdge) faces.push_back(f.face);
    std::sort(faces.begin(), faces.end());
    faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
    return faces;
}

void warnIfRefinedNearFixed(const LocalRefinement& r, const std::string& name,
                            std::vector<std::string>& warnings, std::vector<WarningPlace>& places) {
    if (r.nearFixed == 0) return;
    addPlacedWarning(warnings, places,
                     "surface \"" + name + "\": the mesh was refined for the curve next to " +
                         "its boundary or an earlier trimming curve near " +
                         formatPoint(r.firstNearFixed, 6) + " (" + std::to_string(r.nearFixed) +
                         " edge splits there)",
                     r.firstNearFixed, name);
}

std::vector<TrimCurve> trimCurvesFor(const IntersectionCurves& found, int side) {
    std::vector<TrimCurve> curves;
    for (const auto& c : found.curves) {
        TrimCurve t;
        t.closed = c.closed;
        for (const auto& node : c.nodes) {
            t.positions.push_back(node.position);
            t.uv.push_back(side == 0 ? node.uvA : node.uvB);
        }
        if (!c.closed)
            for (int k = 0; k < 2; ++k)
                if (c.ends[std::size_t(k)].mesh == side)
                    t.endEdge[std::size_t(k)] = c.ends[std::size_t(k)].edge;
        curves.push_back(std::move(t));
    }
    return curves;
}
// One mesh trimmed along the curves behind its checkpoint, then its regions found again at
// once, on this mesh's thread; the faces they relabel go to the checkpoint, so a failure of
// the other mesh's edit still restores this one exactly. A TrimError names both surfaces.
TrimResult trimWithRegions(ShellMesh& mesh, const Surface& s, const std::vector<TrimCurve>& curves,
                           const TrimOptions& trim, MeshCheckpoint& undo, const std::string& name,
                           const std::string& other) {
    try {
        TrimOptions named = trim;
        named.surfaceName = name;  // the advice of its messages names the surface
        TrimResult r = trimAndRemesh(mesh, s, curves, named, &undo);
        const auto regionsStart = SteadyClock::now();
        std::vector<std::pair<TriMesh::FaceHandle, int>> relabelled;
        mesh.updateRegions(r.createdFaces, &relabelled);
        undo.keepRegions(relabelled);
        r.regionsSeconds = secondsSince(regionsStart);
        return r;
    } catch (const TrimError& e) {
        throw TrimError("surface \"" + name + "\" (intersected with \"" + other +
                        "\"): " + e.what());
    }
}

// A band can only be as good as the mesh it joins: faces far larger than the curve's node
// spacing (rim edges cannot be split, they are shared) leave slivers. Said, not hidden.
void warnIfSlivers(const TrimResult& r, const std::string& name,
                   std::vector<std::string>& warnings, std::vector<WarningPlace>& places) {
    if (!(r.worst.alpha < kSliverAlpha)) return;
    const double factor = std::ceil(r.worst.longestEdge / std::max(r.worst.nodeSpacing, 1e-300));
    addPlacedWarning(warnings, places,
                     "surface \"" + name + "\": the mesh is too coarse for the curve near " +
                       formatPoint(r.worst.centroid, 6) + ": a re-meshed triangle has alpha " +
                       formatNumber(r.worst.alpha, 3) + " (its edges up to " +
                       formatNumber(r.worst.longestEdge, 4) + " against curve nodes " +
                       formatNumber(r.worst.nodeSpacing, 4) + " apart); use about " +
                       std::to_string(int(std::min(1e6, std::max(2.0, factor)))) +
                       " times more segments there",
                     r.worst.centroid, name);
}

// A curve as it stands in the two trimmed meshes.
IntersectOutcome::Curve outcomeCurve(const IntersectionCurve& found, const std::vector<VH>& va,
                                     const Surface& a, const ShellMesh& meshA,
                                     const std::vector<VH>& vb, const Surface& b,
                                     const ShellMesh& meshB) {
    IntersectOutcome::Curve curve;
    curve.closed = found.closed;
    curve.length = found.arcLength;  // of the spline, not the node polyline
    for (std::size_t i = 0; i < va.size(); ++i) {
        const Vec2 uvA = meshA.uv(va[i]), uvB = meshB.uv(vb[i]);
        curve.points.push_back(meshA.position(va[i]));
        curve.uvA.push_back(uvA);
        curve.uvB.push_back(uvB);
        curve.maxGap =
            std::max(curve.maxGap, (a.point(uvA.x(), uvA.y()) - b.point(uvB.x(), uvB.y())).norm());
    }
    return curve;
}

// The two sides of the operation, as intersectSurfaces was given them, and their face counts
// then (the refinement's bound).
struct Sides {
    const std::string &nameA, &nameB;
    const Surface &a, &b;
    ShellMesh &meshA, &meshB;
    const IntersectParameters& parameters;
    std::size_t facesA = 0, facesB = 0;
    mutable int roundCap = -1;  // found at the first refinement (an O(vertices) pass)
};

// The rounds allowed (IntersectParameters::maxRefinementRounds, or derived from the input).
int refinementRounds(const Sides& s) {
    if (s.roundCap >= 0) return s.roundCap;
    if (s.parameters.maxRefinementRounds >= 0) return s.roundCap = s.parameters.maxRefinementRounds;
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const ShellMesh* mesh : {&s.meshA, &s.meshB})
        for (const auto v : mesh->mesh().vertices()) {
            lo = lo.cwiseMin(mesh->position(v));
            hi = hi.cwiseMax(mesh->position(v));
        }
    const double ratio =
        (hi - lo).norm() / std::max(s.parameters.tolerance, std::numeric_limits<double>::min());
    s.roundCap = ratio > 1.0 && std::isfinite(ratio) ? int(std::ceil(std::log2(ratio))) + 1 : 1;
    return s.roundCap;
}

// Is the refinement bound passed (refinementRounds requests, or more face bisections in a mesh
// than it had faces, at least 256)?
bool refinementExhausted(const Sides& s, std::size_t requests, const LocalRefinement& refinedA,
                         const LocalRefinement& refinedB) {
    return requests >= std::size_t(refinementRounds(s)) ||
           refinedA.faceSplits > int(std::max<std::size_t>(256, s.facesA)) ||
           refinedB.faceSplits > int(std::max<std::size_t>(256, s.facesB));
}

// The bands split the surface's boundary (TrimResult::boundarySplits): said, since a surface
// sharing that boundary no longer meets this one node to node there.
void warnIfBoundarySplit(const TrimResult& r, const std::string& name,
                         std::vector<std::string>& warnings, std::vector<WarningPlace>& places) {
    if (r.boundarySplits == 0) return;
    addPlacedWarning(warnings, places,
                     "surface \"" + name + "\": its boundary was split at " +
                         std::to_string(r.boundarySplits) +
                         " point(s) next to the curve, the first near " +
                         formatPoint(r.firstBoundarySplit, 6) +
                         ", so that the re-meshed triangles keep their shape (a surface sharing "
                         "that boundary no longer meets this one node to node there)",
                     r.firstBoundarySplit, name);
}

// Both meshes trimmed along the curves behind their checkpoints, their bands tested for folds
// (FoldedBandError, with `foldedSide` set to the mesh that folded), and the outcome filled.
void trimBoth(const Sides& s, const IntersectionCurves& found, MeshCheckpoint& undoA,
              MeshCheckpoint& undoB, IntersectOutcome& out, int& foldedSide, bool gradedEnds) {
    TrimOptions trim;
    trim.tolerance = s.parameters.tolerance;
    trim.offCentres = gradedEnds;  // the needles on the short fixed pieces graded too
    trim.smooth = s.parameters.smooth;
    trim.findRegions = false;  // found locally below, undoably
    // The two meshes' edits share nothing but the curves (read only) and the surfaces (const),
    // so on large meshes they run side by side, one per core. Errors are reported A first, as
    // when they ran in sequence.
    const bool large = s.meshA.mesh().n_faces() + s.meshB.mesh().n_faces() > 40000;
    const std::vector<TrimCurve> curvesA = trimCurvesFor(found, 0),
                                 curvesB = trimCurvesFor(found, 1);
    const auto trimStart = SteadyClock::now();
    // If A throws, the future's destructor waits for B's edit to end before the caller's
    // checkpoint restores it (a deferred B never runs).
    auto futureB = std::async(large ? std::launch::async : std::launch::deferred, [&] {
        return trimWithRegions(s.meshB, s.b, curvesB, trim, undoB, s.nameB, s.nameA);
    });
    const TrimResult resultA =
        trimWithRegions(s.meshA, s.a, curvesA, trim, undoA, s.nameA, s.nameB);
    const TrimResult resultB = futureB.get();
    out.trimSeconds = secondsSince(trimStart);
    out.regionsSeconds = resultA.regionsSeconds + resultB.regionsSeconds;
    foldedSide = 0;
    refuseFoldedBand(s.meshA, s.a, resultA, s.nameA, s.nameB);
    foldedSide = 1;
    refuseFoldedBand(s.meshB, s.b, resultB, s.nameB, s.nameA);
    foldedSide = -1;
    warnIfSlivers(resultA, s.nameA, out.warnings, out.warningPlaces);
    warnIfSlivers(resultB, s.nameB, out.warnings, out.warningPlaces);
    warnIfBoundarySplit(resultA, s.nameA, out.warnings, out.warningPlaces);
    warnIfBoundarySplit(resultB, s.nameB, out.warnings, out.warningPlaces);
    out.remeshSeconds = resultA.remeshSeconds + resultB.remeshSeconds;
    out.smoothSeconds = resultA.smoothSeconds + resultB.smoothSeconds;
    out.facesChangedA = resultA.facesChanged;
    out.facesChangedB = resultB.facesChanged;
    std::vector<double> before = resultA.alphaBefore, after = resultA.alphaAfter;
    before.insert(before.end(), resultB.alphaBefore.begin(), resultB.alphaBefore.end());
    after.insert(after.end(), resultB.alphaAfter.begin(), resultB.alphaAfter.end());
    out.bandBefore = qualityStats(before);
    out.bandAfter = qualityStats(after);
    std::vector<double> input = resultA.alphaInput;
    input.insert(input.end(), resultB.alphaInput.begin(), resultB.alphaInput.end());
    out.bandInput = qualityStats(input);
    out.bandWorstNodeToKept =
        (resultA.worst.alpha <= resultB.worst.alpha ? resultA : resultB).worst.nodeToKept;
    for (std::size_t c = 0; c < found.curves.size(); ++c)
        out.curves.push_back(outcomeCurve(found.curves[c], resultA.curveVertices[c], s.a, s.meshA,
                                          resultB.curveVertices[c], s.b, s.meshB));
}

// Nodes on the curve from `from` towards `to`, each `increments[k]` beyond the last (in space),
// found by marching: the step taken along the curve's tangent at the last node (the two
// surfaces' normals crossed), then relaxed onto both exact surfaces in the plane normal to it.
// A chord from `from` to `to` is a poor guess where the curve bends within one segment (a
// plane through a thin torus): its points relaxed a third of a step away and the grading
// gave up. Stops (returning what it has) at a node that did not converge near its guess
// (within a quarter of its step), did not go on along the tangent, or came within
// `stopShort` times its next increment of `to`. O(increments) solves.
std::vector<CurveNode> marchAlongCurve(const CurveNode& from, const CurveNode& to,
                                       const std::vector<double>& increments, const Sides& s,
                                       double tolerance, double stopShort) {
    std::vector<CurveNode> placed;
    CurveNode last = from;
    for (std::size_t k = 0; k < increments.size(); ++k) {
        const double step = increments[k];
        const Vec3 towards = to.position - last.position;
        const double remaining = towards.norm();
        if (!(remaining > step)) break;
        const Vec2 wa = s.meshA.wrapUv(last.uvA), wb = s.meshB.wrapUv(last.uvB);
        Vec3 tangent = s.a.normal(wa.x(), wa.y()).cross(s.b.normal(wb.x(), wb.y()));
        if (!(tangent.norm() > 1e-9) || !tangent.allFinite()) tangent = towards;
        tangent.normalize();
        if (tangent.dot(towards) < 0) tangent = -tangent;
        const Vec3 p = last.position + step * tangent;
        const double f = step / remaining;
        const Vec2 uvA = last.uvA + f * (unwrapNear(to.uvA, last.uvA, s.meshA.periods()) - last.uvA),
                   uvB = last.uvB + f * (unwrapNear(to.uvB, last.uvB, s.meshB.periods()) - last.uvB);
        const SurfaceSurfacePoint r = relaxOntoBoth(s.a, uvA, s.b, uvB, p, tangent, tolerance);
        if (r.status != SolveStatus::Converged || !((r.point - p).norm() < 0.25 * step)) break;
        if (!((r.point - last.position).dot(tangent) > 0.5 * step)) break;
        const double next = k + 1 < increments.size() ? increments[k + 1] : step;
        if (!((to.position - r.point).norm() > stopShort * next)) break;
        last = {r.point, unwrapNear(r.uvA, uvA, s.meshA.periods()), unwrapNear(r.uvB, uvB, s.meshB.periods())};
        placed.push_back(last);
    }
    return placed;
}

// A curve ending on a boundary or trimming edge B1-B2 of one mesh at C, a short s = |C-B1|
// from B1 (both fixed), leaves between the fixed pieces C-B1 and C-B2 two wedges around its
// first segment C-N1 (angle theta at C from C-B1, and 180 - theta). Every triangle at C lies in
// one of them, and a fan of angle phi bridges only a bounded ratio of spoke lengths at a given
// quality (about 24 in 45 degrees at alpha 0.2): s against l = |C-N1| in theta is too much for
// most such ends. So the curve is graded there: nodes between C and N1 at distances from C
// growing by 2 from l1 = s (h / s)^(e theta / 180) (h = |B1-B2|; at e = 1 the wedges' fans
// bridge equal ratios per degree; a smaller e starts finer, which suits ends whose fixed
// neighbours' long edges take the apexes of the fans' points), each placed on both exact
// surfaces by marching along the curve (marchAlongCurve). Both meshes get them (the curve is
// shared).
// O(nodes added), at most log2(h / s) per end.
// Graded where the better fan of the two wedges, as they stand, would be below this.
constexpr double kGradeEndBelow = 0.7;
// A grading: the exponent e, and whether the curves are also graded where they pass a fixed
// vertex (gradeSegmentPassingFixedVertex); those tried, in order (intersectSurfaces keeps the
// best band). The ends alone first: grading the passes as well helps some bands and not others.
struct Grading {
    double exponent = 1.0;
    bool passes = false;
};
constexpr std::array<Grading, 5> kGradings = {
    {{1.0, false}, {0.6, false}, {0.3, false}, {1.0, true}, {0.6, true}}};

// The most triangles in a fan at a curve end, as the trim's fans make them (fanFixedCorners).
constexpr int kFanTriangles = 6;

// Nodes between the end C of curve c (k: 0 first, 1 last) and its neighbour N1, at increments
// from C of `first`, 2 first, 4 first, ... while they leave room before N1, placed by marching
// along the curve: false if none could be placed. A first node closer to the end than the trim
// tells points apart (1e-7 of a band's size) would merge with it: such an end is left as found.
bool insertGradedEnd(IntersectionCurve& c, int k, double first, const Sides& s, double tolerance) {
    const CurveNode C = c.nodes[k == 0 ? 0 : c.nodes.size() - 1], N = c.nodes[k == 0 ? 1 : c.nodes.size() - 2];
    const double l = (N.position - C.position).norm();
    if (!(first < 0.5 * l && first > 1e-6 * l && first > 100.0 * tolerance)) return false;
    std::vector<double> increments;
    for (double x = first, step = first; l - x > 0.6 * step; step *= 2.0, x += step) increments.push_back(step);
    const std::vector<CurveNode> added = marchAlongCurve(C, N, increments, s, tolerance, 0.6);  // from C outwards
    if (added.empty()) return false;
    if (k == 0) c.nodes.insert(c.nodes.begin() + 1, added.begin(), added.end());
    else c.nodes.insert(c.nodes.end() - 1, added.rbegin(), added.rend());
    return true;
}

// The end C of curve c (k: 0 first, 1 last) graded towards its first neighbour N1 as above,
// given the fixed point next to it (`nearEnd`, a short s = |C - nearEnd| away) and the span h
// of the fixed edge it lies on: false if the fans would do without, or nothing could be added.
bool gradeEndTowards(IntersectionCurve& c, int k, const Sides& s, double tolerance, double exponent,
                     const Vec3& nearEnd, double shortPiece, double span) {
    const std::size_t iC = k == 0 ? 0 : c.nodes.size() - 1, iN = k == 0 ? 1 : c.nodes.size() - 2;
    const CurveNode C = c.nodes[iC], N = c.nodes[iN];
    const double longPiece = std::max(span - shortPiece, shortPiece);
    const Vec3 chord = N.position - C.position;
    const double l = chord.norm();
    if (!(shortPiece > 0 && l > 0)) return false;
    const double cosTheta = std::clamp(chord.dot(nearEnd - C.position) / (l * shortPiece), -1.0, 1.0);
    const double angle = std::acos(cosTheta), theta = angle / std::numbers::pi;  // in half turns
    const auto ratio = [](double a, double b) { return std::min(a, b) / std::max(a, b); };
    if (std::min(bestFan(ratio(shortPiece, l), angle, kFanTriangles).alpha,
                 bestFan(ratio(l, longPiece), std::numbers::pi - angle, kFanTriangles).alpha) >=
        kGradeEndBelow)
        return false;
    const double first = shortPiece * std::pow((shortPiece + longPiece) / shortPiece, theta * exponent);
    return insertGradedEnd(c, k, first, s, tolerance);
}

// An end on a boundary or trimming edge B1-B2 of its mesh, graded towards the nearer of B1, B2.
bool gradeEndNearFixedVertex(IntersectionCurve& c, int k, const Sides& s, double tolerance,
                             double exponent) {
    const CurveEnd& end = c.ends[std::size_t(k)];
    if (end.mesh < 0 || end.edge < 0 || c.nodes.size() < 2) return false;
    const ShellMesh& mesh = end.mesh == 0 ? s.meshA : s.meshB;
    const TriMesh& m = mesh.mesh();
    if (std::size_t(end.edge) >= m.n_edges()) return false;
    const auto h0 = m.halfedge_handle(m.edge_handle(end.edge), 0);
    const Vec3 b1 = mesh.position(m.from_vertex_handle(h0)),
               b2 = mesh.position(m.to_vertex_handle(h0));
    const Vec3 C = c.nodes[k == 0 ? 0 : c.nodes.size() - 1].position;
    const double s1 = (C - b1).norm(), s2 = (C - b2).norm();
    return gradeEndTowards(c, k, s, tolerance, exponent, s1 <= s2 ? b1 : b2, std::min(s1, s2),
                           (b1 - b2).norm());
}

// An end on an edge of one mesh lies inside the other, where a fixed edge of that mesh (its
// boundary or an earlier trimming curve) may pass a short d from it: the band there joins
// pieces of size d to the curve's first segment, a ratio no fan bridges above the floor when
// that segment is long (cone x coons 1184: d = 2e-4 against 0.033, a band of 0.13). So the end
// is graded towards its first neighbour with nodes from the end at distances d (times
// `exponent`, then growing by 2), placed by marching along the curve; the boundary pieces are
// split next to them by the band's refinement. Graded where d is under this fraction of the
// first segment.
constexpr double kGradeEndInsideBelow = 0.25;

bool gradeEndInsideNearFixedEdge(IntersectionCurve& c, int k, const Sides& s, double tolerance,
                                 double exponent) {
    const CurveEnd& end = c.ends[std::size_t(k)];
    if (end.mesh < 0 || c.nodes.size() < 2) return false;
    const ShellMesh& mesh = end.mesh == 0 ? s.meshB : s.meshA;  // the mesh the end is inside
    const TriMesh& m = mesh.mesh();
    const CurveNode C = c.nodes[k == 0 ? 0 : c.nodes.size() - 1], N = c.nodes[k == 0 ? 1 : c.nodes.size() - 2];
    const double l = (N.position - C.position).norm();
    const TriMesh::FaceHandle f = mesh.nearestFace(C.position);
    if (!f.is_valid() || !(l > 0)) return false;
    // The fixed edges around the face's corners: a fixed edge that close to the end is one.
    double d = kGradeEndInsideBelow * l;
    for (auto corner : m.fv_range(f))
        for (auto e : m.ve_range(corner)) {
            if (!(m.is_boundary(e) || (mesh.edgeFlags(e) & (EdgeOnBoundary | EdgeOnTrimming)))) continue;
            const auto h = m.halfedge_handle(e, 0);
            d = std::min(d, segmentDistance(C.position, mesh.position(m.from_vertex_handle(h)),
                                            mesh.position(m.to_vertex_handle(h))));
        }
    if (!(d < kGradeEndInsideBelow * l)) return false;
    return insertGradedEnd(c, k, exponent * d, s, tolerance);
}

// A curve passing a fixed vertex V of either mesh (on its boundary or an earlier trimming
// curve) at a distance d below the length l of the segment that passes it leaves V a triangle
// with that segment (or with the node next to V and its long neighbour segment) thin in d / l,
// whatever the band does. So the segment gets nodes about V's foot on it (at a node: about
// that node): one at the foot, then outwards at spacings growing by 2 from d (times
// `exponent`), each placed by marching along the curve as gradeEndTowards does. Candidates: the
// corners of the faces nearest the segment's nodes and their neighbours; a vertex at the node
// itself (a trimmed mesh, for the probe's question) is not one. A closed curve's closing
// segment (its last node to its first) is graded as the others are. At most about
// 2 log2(l / spacing) < 40 nodes per segment.
// Passing closer than this fraction of the segment: graded (0.15, 0.3, 0.5: 157, 154, 153
// bands below the floor on 1000 random pairs, seed 1000; 159 without).
constexpr double kGradePassingBelow = 0.5;

bool gradeSegmentPassingFixedVertex(IntersectionCurve& c, std::size_t i, const Sides& s,
                                    double tolerance, double exponent) {
    const CurveNode P = c.nodes[i], Q = c.nodes[(i + 1) % c.nodes.size()];
    const Vec3 chord = Q.position - P.position;
    const double l = chord.norm();
    if (!(l > 0)) return false;
    double nearest = kGradePassingBelow * l, foot = 0.0;
    for (const ShellMesh* mesh : {&s.meshA, &s.meshB}) {
        const TriMesh& m = mesh->mesh();
        const auto consider = [&](TriMesh::VertexHandle v) {
            const Vec3 x = mesh->position(v);
            const double t = (x - P.position).dot(chord) / (l * l);
            // Past the segment: the next one's; the node itself (a trimmed mesh): not fixed.
            if (!(t >= 0.0 && t <= 1.0) || (x - P.position).norm() < 1e-9 * l ||
                (x - Q.position).norm() < 1e-9 * l)
                return;
            const double d = (x - (P.position + t * chord)).norm();
            if (!(d < nearest)) return;
            bool fixed = m.is_boundary(v);
            for (auto e : m.ve_range(v))
                fixed = fixed || (mesh->edgeFlags(e) & (EdgeOnBoundary | EdgeOnTrimming));
            if (fixed) nearest = d, foot = t * l;
        };
        for (const Vec3& at : {P.position, Q.position}) {
            const TriMesh::FaceHandle f = mesh->nearestFace(at);
            if (!f.is_valid()) continue;
            for (auto corner : m.fv_range(f)) {
                consider(corner);
                for (auto w : m.vv_range(corner)) consider(w);
            }
        }
    }
    if (!(nearest < kGradePassingBelow * l)) return false;
    const double spacing = exponent * nearest;
    if (!(spacing > 1e-6 * l && spacing > 100.0 * tolerance)) return false;
    std::vector<double> at = {foot};  // distances along the chord from P
    for (double offset = spacing, step = spacing; foot + offset < l - 0.6 * step;
         step *= 2.0, offset += step)
        at.push_back(foot + offset);
    for (double offset = spacing, step = spacing; foot - offset > 0.6 * step;
         step *= 2.0, offset += step)
        at.push_back(foot - offset);
    // None nearer the segment's own nodes than half the spacing (a foot at a node: that node).
    std::erase_if(at, [&](double x) { return x < 0.5 * spacing || x > l - 0.5 * spacing; });
    if (at.empty()) return false;
    std::sort(at.begin(), at.end());
    std::vector<double> increments;
    for (std::size_t k = 0; k < at.size(); ++k) increments.push_back(at[k] - (k ? at[k - 1] : 0.0));
    const std::vector<CurveNode> added = marchAlongCurve(P, Q, increments, s, tolerance, 0.5);
    if (added.size() != at.size()) return false;
    c.nodes.insert(c.nodes.begin() + std::ptrdiff_t(i) + 1, added.begin(), added.end());
    return true;
}

// Every open curve's ends graded where they need it, and with `how.passes` every curve where it
// passes a fixed vertex; true if any was (with passes: if any pass was, else the same as
// without).
bool gradeCurveEnds(IntersectionCurves& found, const Sides& s, double tolerance, Grading how) {
    bool gradedPasses = false, gradedEnds = false;
    for (IntersectionCurve& c : found.curves) {
        // From the last segment back, so that the nodes added leave the rest's indices.
        for (std::size_t i = c.nodes.size() - (c.closed ? 0 : 1); how.passes && i-- > 0;)
            gradedPasses =
                gradeSegmentPassingFixedVertex(c, i, s, tolerance, how.exponent) || gradedPasses;
        if (c.closed) continue;
        for (int k = 0; k < 2; ++k) {
            gradedEnds = gradeEndNearFixedVertex(c, k, s, tolerance, how.exponent) || gradedEnds;
            gradedEnds = gradeEndInsideNearFixedEdge(c, k, s, tolerance, how.exponent) || gradedEnds;
        }
    }
    // Grading the passes too changes nothing more than the ends alone where there are none.
    return how.passes ? gradedPasses : gradedEnds;
}

// The band floor that the issue counts as a success (test_intersect_property): below it, a
// curve end next to a fixed vertex is graded (gradeCurveEnds) and the better band kept.
constexpr double kBandFloor = 0.2;

// How an attempt treats curve ends next to a fixed vertex: Probe trims the curves as found and
// keeps the result unless its band is below kBandFloor and grading (any of kGradings)
// would change a curve; Graded grades them (with the exponent given) and keeps the result
// only if its band is no worse than `keepAtLeast`; Plain trims the curves as found and keeps
// the result.
enum class EndGrading { Probe, Graded, Plain };
struct Attempt {
    std::optional<RefinementRequest> fold;  // set: refine as asked and try again
    bool kept = true;        // false: both meshes restored, the outcome not taken
    double bandMin = 1.0;    // of the attempt's band (kept or not)
    // A probe not kept: the curves it found (ungraded), for the graded attempts to reuse.
    std::optional<IntersectionCurves> curves;
};

// One attempt from the meshes as given: the earlier attempts' requests replayed, then the
// curves found, refining where a mesh is too coarse for their topology (each such refinement
// appended to `requests`), their ends graded as `grading` asks, then both meshes trimmed.
// Fills `out` and commits both meshes (kept); or restores both and says it did not keep them
// (`grading`'s rule, with the band's min alpha); or, for a folded band while the bound allows,
// restores both meshes and returns the request that refines the faces the curves pass through
// near the fold; or throws (meshes restored). With `reuse` (a probe's curves, found on the
// meshes the same requests make again) the curves are not searched for again: a graded
// attempt costs the replayed refinement and the trims, both local to the curves.
Attempt attemptIntersect(const Sides& s, std::vector<RefinementRequest>& requests,
                         IntersectOutcome& out, EndGrading grading, double keepAtLeast,
                         Grading how = {}, const IntersectionCurves* reuse = nullptr) {
    IntersectionOptions options;
    options.tolerance = s.parameters.tolerance;
    options.spacing = s.parameters.spacing;
    // Opened only where refinement is needed, so that meshes fine enough go through exactly as
    // before; declared before anything that may throw while they hold edits.
    std::optional<MeshCheckpoint> undoA, undoB;
    LocalRefinement refinedA, refinedB;
    const auto refine = [&](const RefinementRequest& r) {
        if (!undoA) undoA.emplace(s.meshA);
        if (!undoB) undoB.emplace(s.meshB);
        refineAsRequested(s.meshA, s.a, r, 0, *undoA, refinedA);
        refineAsRequested(s.meshB, s.b, r, 1, *undoB, refinedB);
    };
    for (const RefinementRequest& r : requests) refine(r);
    IntersectionCurves found;
    if (reuse) found = *reuse;
    while (!reuse) {
        try {
            found = findIntersectionCurves({s.nameA, &s.a, &s.meshA}, {s.nameB, &s.b, &s.meshB},
                                           options);
            break;
        } catch (const CoarseMeshError& e) {
            // Past the bound: the refusal as it stands (the checkpoints restore both meshes).
            if (refinementExhausted(s, requests.size(), refinedA, refinedB)) throw;
            const int before = refinedA.faceSplits + refinedB.faceSplits;
            requests.push_back({e.edges, e.faces});
            refine(requests.back());
            if (refinedA.faceSplits + refinedB.faceSplits == before) throw;  // nothing to split
        }
    }
    out = IntersectOutcome{};
    out.pointsSeconds = found.pointsSeconds;
    out.curvesSeconds = found.curvesSeconds;
    out.warnings = found.warnings;
    out.warningPlaces = found.warningPlaces;
    if (found.curves.empty()) {  // any refinement is undone as the checkpoints close
        out.regionsA = int(s.meshA.regions().size());
        out.regionsB = int(s.meshB.regions().size());
        return {};
    }
    // Both meshes are edited in place, each behind a checkpoint: if either edit fails, both
    // are restored exactly (no copy of either mesh is made, which on a million faces cost more
    // than the edit).
    if (!undoA) undoA.emplace(s.meshA);
    if (!undoB) undoB.emplace(s.meshB);
    const bool graded =
        grading == EndGrading::Graded && gradeCurveEnds(found, s, s.parameters.tolerance, how);
    if (grading == EndGrading::Graded && !graded) return {std::nullopt, false, 0.0, std::nullopt};
    // Where the curves' faces are, for a fold's request: the trim takes them out.
    const std::array<std::vector<SeedFace>, 2> seeds = {seedFaces(found, 0, s.meshA),
                                                        seedFaces(found, 1, s.meshB)};
    int foldedSide = -1;
    try {
        trimBoth(s, found, *undoA, *undoB, out, foldedSide, graded);
    } catch (const FoldedBandError& e) {
        if (foldedSide < 0 || refinementExhausted(s, requests.size(), refinedA, refinedB)) throw;
        RefinementRequest r;
        r.faces[std::size_t(foldedSide)] = seedFacesNear(seeds[std::size_t(foldedSide)], e.at);
        if (r.faces[std::size_t(foldedSide)].empty()) throw;
        return {r, false, 0.0, std::nullopt};  // the checkpoints restore both meshes as they close
    }
    const double bandMin = out.bandAfter.min;
    if (grading == EndGrading::Probe && bandMin < kBandFloor) {
        for (const Grading& e : kGradings) {
            IntersectionCurves copy = found;
            if (gradeCurveEnds(copy, s, s.parameters.tolerance, e))
                return {std::nullopt, false, bandMin, std::move(found)};
        }
    }
    if (grading == EndGrading::Graded && !(bandMin >= keepAtLeast)) return {std::nullopt, false, bandMin, std::nullopt};
    undoA->commit();
    undoB->commit();
    out.refinedA = refinedA.faceSplits;
    out.refinedB = refinedB.faceSplits;
    warnIfRefinedNearFixed(refinedA, s.nameA, out.warnings, out.warningPlaces);
    warnIfRefinedNearFixed(refinedB, s.nameB, out.warnings, out.warningPlaces);
    out.regionsA = int(s.meshA.regions().size());
    out.regionsB = int(s.meshB.regions().size());
    return {std::nullopt, true, bandMin, std::nullopt};
}

}  // namespace

// A band below the floor next to a gradable curve end (the probe's, `plainBandMin`, not kept):
// each grading of kGradings tried in turn, the first to reach the floor kept, else the
// best of them all and the plain one made again (at most 1 + kGradings.size() attempts
// more). A graded attempt that fails or folds counts as worse: the plain one did neither.
void keepBestGrading(const Sides& sides, std::vector<RefinementRequest>& requests,
                     IntersectOutcome& out, double plainBandMin, const IntersectionCurves& curves) {
    double best = plainBandMin;
    int bestGrading = -1;  // -1: plain
    for (std::size_t i = 0; i < kGradings.size(); ++i) {
        const bool last = i + 1 == kGradings.size();
        Attempt graded{std::nullopt, false, -1.0, std::nullopt};
        try {
            graded =
                attemptIntersect(sides, requests, out, EndGrading::Graded,
                                 last ? best : std::max(best, kBandFloor), kGradings[i], &curves);
        } catch (const Error&) {
            // Grading made it fail: the curves as found did not (meshes restored).
        }
        if (graded.fold) graded.bandMin = -1.0;
        if (graded.kept && !graded.fold) return;
        if (graded.bandMin > best) best = graded.bandMin, bestGrading = int(i);
    }
    if (bestGrading < 0) {
        attemptIntersect(sides, requests, out, EndGrading::Plain, 0.0, {}, &curves);
        return;
    }
    // The same inputs give the same meshes: this attempt is kept.
    attemptIntersect(sides, requests, out, EndGrading::Graded, -1.0,
                     kGradings[std::size_t(bestGrading)], &curves);
}

IntersectOutcome intersectSurfaces(const std::string& nameA, const Surface& a, ShellMesh& meshA,
                                   const std::string& nameB, const Surface& b, ShellMesh& meshB,
                                   const IntersectParameters& parameters) {
    const auto start = SteadyClock::now();
    Sides sides{nameA, nameB, a, b, meshA, meshB, parameters};
    sides.facesA = meshA.mesh().n_faces();
    sides.facesB = meshB.mesh().n_faces();
    std::vector<RefinementRequest> requests;
    IntersectOutcome out;
    // Each fold adds a request and so counts against the same bound as the coarse rounds:
    // attemptIntersect throws once it is passed.
    for (;;) {
        Attempt probe = attemptIntersect(sides, requests, out, EndGrading::Probe, 0.0);
        if (probe.fold) {
            requests.push_back(std::move(*probe.fold));
            continue;
        }
        if (!probe.kept) keepBestGrading(sides, requests, out, probe.bandMin, *probe.curves);
        break;
    }
    out.totalSeconds = secondsSince(start);
    return out;
}

}  // namespace shellforge
