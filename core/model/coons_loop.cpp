#include "model/coons_loop.h"

#include <limits>

#include "geometry/format.h"
#include "model/document.h"

namespace shellforge {

namespace {

// The nearest end (start or end) of an unused curve to p.
struct NearestEnd {
    int curve = -1;
    bool atEnd = false;  // the curve's end is the one near p: it runs backwards from there
    double distance = std::numeric_limits<double>::infinity();
};

NearestEnd nearestEnd(const std::array<CoonsLoopCurve, 4>& curves, const std::array<bool, 4>& used,
                      const Vec3& p) {
    NearestEnd best;
    for (int k = 0; k < 4; ++k) {
        if (used[std::size_t(k)]) continue;
        const CoonsLoopCurve& c = curves[std::size_t(k)];
        for (const bool atEnd : {false, true}) {
            const double d = ((atEnd ? c.end : c.start) - p).norm();
            if (d < best.distance) best = {k, atEnd, d};
        }
    }
    return best;
}

}  // namespace

CoonsLoop orderCoonsLoop(const std::array<CoonsLoopCurve, 4>& curves, double tolerance,
                         const std::string& where) {
    auto fail = [&](const std::string& what) { throw ModelError(where + ": " + what); };
    for (std::size_t i = 0; i < 4; ++i)
        for (std::size_t j = i + 1; j < 4; ++j)
            if (curves[i].name == curves[j].name)
                fail("curve \"" + curves[i].name +
                     "\" is picked twice: a Coons patch takes 4 different curves");

    CoonsLoop loop;
    std::array<bool, 4> used{true, false, false, false};
    std::array<int, 4> order{0, -1, -1, -1};
    loop.curves[0] = curves[0].name;
    Vec3 at = curves[0].end;
    for (std::size_t side = 1; side < 4; ++side) {
        const NearestEnd next = nearestEnd(curves, used, at);
        const std::string& previous = loop.curves[side - 1];
        if (!(next.distance <= tolerance)) {
            fail("the curves do not close a loop: the end of \"" + previous + "\" at " +
                 formatPoint(at, 6) + " meets no other picked curve (nearest: an end of \"" +
                 curves[std::size_t(next.curve)].name + "\", " + formatNumber(next.distance, 6) +
                 " away; the model tolerance is " + formatNumber(tolerance, 6) +
                 "). Move the ends together or pick the curves that meet there");
        }
        const CoonsLoopCurve& c = curves[std::size_t(next.curve)];
        used[std::size_t(next.curve)] = true;
        order[side] = next.curve;
        loop.curves[side] = c.name;
        loop.reversed[side] = next.atEnd;
        at = next.atEnd ? c.start : c.end;
    }
    const double gap = (at - curves[0].start).norm();
    if (!(gap <= tolerance)) {
        fail("the curves do not close a loop: \"" + loop.curves[3] + "\" ends at " +
             formatPoint(at, 6) + ", \"" + loop.curves[0] + "\" starts at " +
             formatPoint(curves[0].start, 6) + " (gap " + formatNumber(gap, 6) +
             ", the model tolerance is " + formatNumber(tolerance, 6) + ")");
    }
    for (std::size_t k = 0; k < 2; ++k) {
        const CoonsLoopCurve& a = curves[std::size_t(order[k])];
        const CoonsLoopCurve& b = curves[std::size_t(order[k + 2])];
        if (a.segments != b.segments) {
            fail("opposite curves \"" + a.name + "\" (" + std::to_string(a.segments) +
                 " segments) and \"" + b.name + "\" (" + std::to_string(b.segments) +
                 " segments) must have equal segment counts: the patch's mesh is a grid, so give "
                 "both the same "
                 "segments (or mesh the patch with the frontal mesher)");
        }
    }
    return loop;
}

CoonsLoop orderCoonsLoop(const Model& model, const std::array<std::string, 4>& names,
                         const std::string& fileName, const std::string& surfaceName) {
    const std::string where = fileName + ": surfaces." + surfaceName + ".boundary";
    Model sub;
    sub.tolerance = modelTolerance(model);
    for (std::size_t k = 0; k < 4; ++k) {
        const CurveSpec* c = model.findCurve(names[k]);
        if (!c)
            throw ModelError(where + "[" + std::to_string(k) + "]: curve \"" + names[k] +
                             "\" is not defined");
        bool seen = false;
        for (const auto& s : sub.curves) seen = seen || s.name == c->name;
        if (!seen) sub.curves.push_back(*c);
    }
    EvaluateOptions options;
    options.fileName = fileName;
    const Evaluation built = evaluateModel(sub, options);  // curves only: the reader's messages
    std::array<CoonsLoopCurve, 4> curves;
    for (std::size_t k = 0; k < 4; ++k) {
        curves[k].name = names[k];
        curves[k].segments = curveSegmentCount(*model.findCurve(names[k]));
        for (const auto& [name, curve] : built.curves)
            if (name == names[k]) {
                curves[k].start = curve->point(0.0);
                curves[k].end = curve->point(1.0);
            }
    }
    return orderCoonsLoop(curves, *sub.tolerance, where);
}

}  // namespace shellforge
