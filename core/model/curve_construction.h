#pragma once
// Model curves made from the points the GUI's creation tools gather: an arc through three
// points, and the knots of a NURBS curve through its control points. Plain geometry, no Qt.
#include <vector>

#include "geometry/types.h"
#include "model/model.h"

namespace shellforge {

// The arc from a through m to b (the creation tools' three-point arc) as a model curve: its
// centre the circumcentre, its normal (m - a) x (b - m) so that it turns counter-clockwise from
// a through m, its sweep given explicitly (it may exceed 180 deg). `name`, segments and grading
// are left to the caller. Throws GeometryError naming the points when two of them are closer
// than `tolerance` or the three lie on one line (within tolerance). O(1).
CurveSpec arcThroughThreePoints(const Vec3& a, const Vec3& m, const Vec3& b, double tolerance);

// The clamped uniform knot vector of a NURBS curve of `degree` over `controlCount` control
// points: degree + 1 zeros, the inner knots 1/(n - degree), 2/(n - degree), ..., degree + 1 ones
// (controlCount + degree + 1 knots), so the curve starts and ends at its end control points.
// Throws GeometryError when degree < 1 or controlCount <= degree. O(controlCount).
std::vector<double> clampedUniformKnots(int controlCount, int degree);

}  // namespace shellforge
