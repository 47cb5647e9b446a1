#pragma once
// The four curves of a Coons patch picked in any order and direction, put in loop order: the
// GUI's Coons tool picks curves, this finds how they close. Geometry only (curve ends compared
// within the model tolerance); the patch itself is built by makeCoons (geometry/surface.h),
// which orients each side again from the same ends.
#include <array>
#include <string>

#include "geometry/types.h"
#include "model/model.h"

namespace shellforge {

// One picked curve as the loop sees it: its ends and the segments its mesh will have.
struct CoonsLoopCurve {
    std::string name;
    Vec3 start = Vec3::Zero();
    Vec3 end = Vec3::Zero();
    int segments = 1;
};

// The curves in loop order, curves[0] first and run forwards; reversed[k]: side k runs from the
// curve's end to its start. Sides 0 and 2 are opposite, and so are 1 and 3.
struct CoonsLoop {
    std::array<std::string, 4> curves;
    std::array<bool, 4> reversed{};
};

// Orders four curves into a closed loop: starting from curves[0] run forwards, each next side
// is the unused curve with an end within `tolerance` of the current end (the nearest when
// several are). Throws ModelError, its message starting with `where` (e.g.
// "model: surfaces.patch.boundary"), when a curve is picked twice, when an end meets no other
// picked curve's end (naming the curve, the point, the nearest other end and its distance),
// when the loop does not close, or when opposite sides have different segment counts (naming
// both curves and both counts: a structured patch is a grid). O(1).
CoonsLoop orderCoonsLoop(const std::array<CoonsLoopCurve, 4>& curves, double tolerance,
                         const std::string& where);

// The same for four curves of `model`, their ends from the curves as the model builds them
// (an arc's end from its sweep, ...), segments from curveSegmentCount, the tolerance
// modelTolerance(model); `where` is "<fileName>: surfaces.<surfaceName>.boundary". Also throws
// the ModelError of the model reader or of evaluation for a curve that is not defined or does
// not build. O(1) curve builds.
CoonsLoop orderCoonsLoop(const Model& model, const std::array<std::string, 4>& names,
                         const std::string& fileName, const std::string& surfaceName);

}  // namespace shellforge
