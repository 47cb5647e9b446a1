#pragma once
// The work plane of the GUI's creation tools: a coordinate plane (XY, YZ or ZX) at an offset
// along its normal, or a plane through three points (workPlaneThroughPoints), with a square
// grid that clicked points snap to. Plain geometry, no Qt.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "geometry/types.h"
#include "model/model.h"

namespace shellforge {

enum class WorkPlaneOrientation { XY, YZ, ZX };

// A plane in any position: origin, unit u axis and unit normal (orthogonal to u).
struct WorkPlaneFrame {
    Vec3 origin = Vec3::Zero();
    Vec3 u = Vec3::UnitX();
    Vec3 normal = Vec3::UnitZ();
    bool operator==(const WorkPlaneFrame&) const = default;
};

struct WorkPlane {
    WorkPlaneOrientation orientation = WorkPlaneOrientation::XY;
    double offset = 0.0;   // along normal()
    double spacing = 1.0;  // grid step, > 0
    // Set (workPlaneThroughPoints): the plane is this frame; orientation and offset are unused.
    std::optional<WorkPlaneFrame> frame;

    // The plane's axes: XY: (x, y, +z), YZ: (y, z, +x), ZX: (z, x, +y) (right-handed); a
    // frame's u, normal x u and normal.
    Vec3 u() const;
    Vec3 v() const;
    Vec3 normal() const;
    Vec3 origin() const { return frame ? frame->origin : Vec3(offset * normal()); }
    // The point of the plane at plane coordinates (a, b).
    Vec3 at(double a, double b) const { return origin() + a * u() + b * v(); }

    // Where the ray origin + t direction (t > 0) meets the plane; nullopt when it runs parallel
    // to it (|cos| below 1e-9 relative: the point would be beyond any view) or away from it.
    // Never throws. O(1).
    std::optional<Vec3> intersect(const Vec3& rayOrigin, const Vec3& direction) const;
    // p projected onto the plane, then rounded to the nearest grid node (the grid's nodes are
    // origin() + i spacing u() + j spacing v()). O(1).
    Vec3 snapToGrid(const Vec3& p) const;
    // The grid lines (segment ends) of the square of `halfCells` cells each side of the plane
    // point nearest to `centre`, on grid lines. 4 (2 halfCells + 1) points; halfCells >= 1.
    std::vector<std::pair<Vec3, Vec3>> gridLines(const Vec3& centre, int halfCells) const;
};

// The work plane through three points: origin at a, u axis toward b, normal (b - a) x (c - a)
// normalised (so c lies on the side of +v), grid step `spacing`. Throws GeometryError naming
// the points when a point is not finite, when b is within `tolerance` of a, or when c is within
// `tolerance` of the line through a and b (collinear points span no plane). tolerance > 0: the
// model tolerance (modelTolerance). O(1).
WorkPlane workPlaneThroughPoints(const Vec3& a, const Vec3& b, const Vec3& c, double spacing,
                                 double tolerance);

// Points a click may snap to besides the grid: every curve's ends and defining points (line,
// polyline and spline points; an arc's centre, start and end; control points). O(points).
std::vector<Vec3> curveSnapPoints(const Model& model);

// Parses "x, y, z" (commas and/or blanks between three finite numbers); nullopt otherwise.
// A typed coordinate of the creation tools. O(length).
std::optional<Vec3> parsePoint(const std::string& text);

}  // namespace shellforge
