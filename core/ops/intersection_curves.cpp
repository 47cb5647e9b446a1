// findIntersectionCurves: the two stages in order - the points (intersection_points.cpp), then
// the curves through them (intersection_curve_builder.cpp) - and what the result says when the
// surfaces do not meet, only touch, or touch beside their curves.
#include "ops/intersection_curves.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "geometry/format.h"
#include "geometry/stopwatch.h"
#include "ops/internal/intersection_common.h"

namespace shellforge {

namespace {

using namespace internal::intersection;

Side makeSide(const SurfaceMeshRef& ref) {
    Side s;
    s.name = ref.name;
    s.surface = ref.surface;
    s.shell = ref.mesh;
    s.mesh = &ref.mesh->mesh();
    s.periods.u =
        ref.mesh->periodU() > 0.0 ? ref.mesh->periodU() : (ref.surface->periodicU() ? 1.0 : 0.0);
    s.periods.v =
        ref.mesh->periodV() > 0.0 ? ref.mesh->periodV() : (ref.surface->periodicV() ? 1.0 : 0.0);
    return s;
}

// The tolerances from the asked one and the size of the meshes (their boxes from prepareSides).
Tolerances tolerancesFor(const IntersectionOptions& options, const std::array<Side, 2>& sides) {
    Tolerances tol;
    tol.tol =
        options.tolerance > 0.0 && std::isfinite(options.tolerance) ? options.tolerance : 1e-9;
    tol.snap = tol.tol;
    tol.merge = 4.0 * tol.tol;
    Box3 all = sides[0].box;
    if (!isEmpty(sides[1].box)) expand(all, sides[1].box);
    const double size = isEmpty(all) ? 1.0 : std::max((all.max - all.min).norm(), tol.tol);
    // A tangency converged to a residual `tol` leaves the normals about sqrt(tol / size) apart.
    tol.parallel = std::max(1e-6, 16.0 * std::sqrt(tol.tol / size));
    // Likewise an edge tangent to the curve (a double root of the edge against the surface)
    // converges to roots about sqrt(tol / size) off the touching point, at that angle.
    tol.edgeTangent = tol.parallel;
    tol.coincident = 10.0 * tol.tol;
    return tol;
}

}  // namespace

IntersectionCurves findIntersectionCurves(const SurfaceMeshRef& a, const SurfaceMeshRef& b,
                                          const IntersectionOptions& options) {
    const auto start = SteadyClock::now();
    IntersectionCurves result;
    if (!a.surface || !a.mesh || !b.surface || !b.mesh)
        throw IntersectionError("intersection of surfaces \"" + a.name + "\" and \"" + b.name +
                                "\": a surface or its mesh is missing");
    std::array<Side, 2> sides = {makeSide(a), makeSide(b)};
    // Large meshes: the passes over both meshes' edges run on two threads.
    const bool large = a.mesh->mesh().n_edges() + b.mesh->mesh().n_edges() > 60000;
    prepareSides(sides, large);
    const Tolerances tol = tolerancesFor(options, sides);
    IntersectionOptions opts = options;
    if (!(opts.spacing > 0.0) || !std::isfinite(opts.spacing)) opts.spacing = 1.0;

    const RawIntersection raw = findIntersectionPoints(sides, tol, large);
    result.candidatePairs = int(std::min<long>(raw.candidates, std::numeric_limits<int>::max()));
    result.intersectionPoints = int(raw.points.size());
    result.pointsSeconds = secondsSince(start);
    const auto curvesStart = SteadyClock::now();
    const std::string both = "surfaces \"" + a.name + "\" and \"" + b.name + "\"";
    const auto tangent = [&](const Vec3& at) {
        return IntersectionError(both + " are tangent near " + formatPoint(at, 6) +
                                 " (parallel normals) with no transversal intersection; move one surface so they cross "
                                 "there (or keep apart)");
    };
    if (raw.points.empty()) {
        if (raw.firstContact) throw tangent(*raw.firstContact);
        result.warnings.push_back(both + " do not meet: no intersection curve");
        result.curvesSeconds = secondsSince(curvesStart);
        return result;
    }
    result.curves = buildCurves(sides, tol, opts, raw.points, result.warnings, result.warningPlaces);
    if (result.curves.empty()) {
        if (raw.firstContact) throw tangent(*raw.firstContact);
        addPlacedWarning(result.warnings, result.warningPlaces,
                         both + " only touch at isolated points (" +
                             formatPoint(raw.points.front().p, 6) + "): no intersection curve",
                         raw.points.front().p);
    } else if (raw.firstContact) {
        addPlacedWarning(result.warnings, result.warningPlaces,
                         both + " also touch tangentially near " + formatPoint(*raw.firstContact, 6) +
                             "; no curve is made there",
                         *raw.firstContact);
    }
    result.curvesSeconds = secondsSince(curvesStart);
    return result;
}

}  // namespace shellforge
