#include "ops/intersect.h"

#include <algorithm>
#include <future>
#include <optional>

#include "geometry/format.h"
#include "geometry/stopwatch.h"
#include "mesh/local_refinement.h"
#include "ops/intersection_curves.h"
#include "ops/trim_remesh.h"

namespace shellforge {

namespace {

using namespace mesh_handles;

// The floor for any triangle of a finished mesh.
constexpr double kSliverAlpha = 0.05;

// Refinement of one mesh where a CoarseMeshError says it is too coarse; the counts summed.
void refineWhereCoarse(ShellMesh& mesh, const Surface& surface, const CoarseMeshError& e,
                       int side, MeshCheckpoint& undo, LocalRefinement& total) {
    std::vector<char> touched;
    const LocalRefinement byEdges =
        splitEdges(mesh, surface, e.edges[std::size_t(side)], undo, touched);
    const LocalRefinement byFaces =
        refineFaces(mesh, surface, e.faces[std::size_t(side)], undo, touched);
    for (const LocalRefinement& r : {byEdges, byFaces}) {
        if (r.nearFixed > 0 && total.nearFixed == 0) total.firstNearFixed = r.firstNearFixed;
        total.faceSplits += r.faceSplits;
        total.edgeSplits += r.edgeSplits;
        total.nearFixed += r.nearFixed;
    }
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

}  // namespace

IntersectOutcome intersectSurfaces(const std::string& nameA, const Surface& a, ShellMesh& meshA,
                                   const std::string& nameB, const Surface& b, ShellMesh& meshB,
                                   const IntersectParameters& parameters) {
    const auto start = SteadyClock::now();
    IntersectOutcome out;
    IntersectionOptions options;
    options.tolerance = parameters.tolerance;
    options.spacing = parameters.spacing;
    // Opened only where refinement is needed, so that meshes fine enough go through exactly as
    // before; declared before anything that may throw while they hold edits.
    std::optional<MeshCheckpoint> undoA, undoB;
    LocalRefinement refinedA, refinedB;
    const std::size_t facesA = meshA.mesh().n_faces(), facesB = meshB.mesh().n_faces();
    IntersectionCurves found;
    for (int round = 0;; ++round) {
        try {
            found = findIntersectionCurves({nameA, &a, &meshA}, {nameB, &b, &meshB}, options);
            break;
        } catch (const CoarseMeshError& e) {
            // Past the bound: the refusal as it stands (the checkpoints restore both meshes).
            if (round >= parameters.maxRefinementRounds ||
                refinedA.faceSplits > int(std::max<std::size_t>(256, facesA)) ||
                refinedB.faceSplits > int(std::max<std::size_t>(256, facesB)))
                throw;
            if (!undoA) undoA.emplace(meshA);
            if (!undoB) undoB.emplace(meshB);
            const int before = refinedA.faceSplits + refinedB.faceSplits;
            refineWhereCoarse(meshA, a, e, 0, *undoA, refinedA);
            refineWhereCoarse(meshB, b, e, 1, *undoB, refinedB);
            if (refinedA.faceSplits + refinedB.faceSplits == before) throw;  // nothing to split
        }
    }
    out.pointsSeconds = found.pointsSeconds;
    out.curvesSeconds = found.curvesSeconds;
    out.warnings = found.warnings;
    out.warningPlaces = found.warningPlaces;
    if (found.curves.empty()) {  // any refinement is undone as the checkpoints close
        out.regionsA = int(meshA.regions().size());
        out.regionsB = int(meshB.regions().size());
        out.totalSeconds = secondsSince(start);
        return out;
    }

    // Both meshes are edited in place, each behind a checkpoint: if either edit fails, both
    // are restored exactly (no copy of either mesh is made, which on a million faces cost more
    // than the edit).
    if (!undoA) undoA.emplace(meshA);
    if (!undoB) undoB.emplace(meshB);
    TrimOptions trim;
    trim.tolerance = parameters.tolerance;
    trim.smooth = parameters.smooth;
    trim.findRegions = false;  // found locally below, undoably
    // The two meshes' edits share nothing but the curves (read only) and the surfaces (const),
    // so on large meshes they run side by side, one per core. Errors are reported A first, as
    // when they ran in sequence.
    const bool large = meshA.mesh().n_faces() + meshB.mesh().n_faces() > 40000;
    const std::vector<TrimCurve> curvesA = trimCurvesFor(found, 0),
                                 curvesB = trimCurvesFor(found, 1);
    const auto trimStart = SteadyClock::now();
    // Declared after the checkpoints: if A throws, the future's destructor waits for B's edit
    // to end before B's checkpoint restores it (a deferred B never runs).
    auto futureB = std::async(large ? std::launch::async : std::launch::deferred, [&] {
        return trimWithRegions(meshB, b, curvesB, trim, *undoB, nameB, nameA);
    });
    const TrimResult resultA = trimWithRegions(meshA, a, curvesA, trim, *undoA, nameA, nameB);
    const TrimResult resultB = futureB.get();
    out.trimSeconds = secondsSince(trimStart);
    out.regionsSeconds = resultA.regionsSeconds + resultB.regionsSeconds;
    refuseFoldedBand(meshA, a, resultA, nameA, nameB);
    refuseFoldedBand(meshB, b, resultB, nameB, nameA);
    undoA->commit();
    undoB->commit();
    out.refinedA = refinedA.faceSplits;
    out.refinedB = refinedB.faceSplits;
    warnIfRefinedNearFixed(refinedA, nameA, out.warnings, out.warningPlaces);
    warnIfRefinedNearFixed(refinedB, nameB, out.warnings, out.warningPlaces);
    warnIfSlivers(resultA, nameA, out.warnings, out.warningPlaces);
    warnIfSlivers(resultB, nameB, out.warnings, out.warningPlaces);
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
    out.bandWorstNodeToKept = (resultA.worst.alpha <= resultB.worst.alpha ? resultA : resultB).worst.nodeToKept;

    for (std::size_t c = 0; c < found.curves.size(); ++c)
        out.curves.push_back(outcomeCurve(found.curves[c], resultA.curveVertices[c], a, meshA,
                                          resultB.curveVertices[c], b, meshB));
    out.regionsA = int(meshA.regions().size());
    out.regionsB = int(meshB.regions().size());
    out.totalSeconds = secondsSince(start);
    return out;
}

}  // namespace shellforge
