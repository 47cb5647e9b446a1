#pragma once
// Closest points of two lines in space (a pick ray and an axis, for instance), and the
// distance from a point to a segment.
#include <algorithm>

#include "geometry/types.h"

namespace shellforge {

// Parameters of the closest points p + s u and q + t v of two lines.
struct LineClosestPoints {
    double s = 0.0;  // along the first line, in units of u
    double t = 0.0;  // along the second line, in units of v
    // The lines are parallel within `minSine` (or a direction is zero): every point of one is
    // then as near the other as any, and s = 0 with t the foot of p on the second line
    // (t = 0 too if v is zero).
    bool parallel = false;
};

// The closest points of the lines p + s u and q + t v (u, v need not be unit). The lines count
// as parallel when the sine of the angle between u and v is below `minSine`, i.e.
// |u x v|^2 < minSine^2 |u|^2 |v|^2; the default 1e-3 (about 0.06 degrees) is where the
// solution's conditioning starts to amplify rounding by more than a thousand. Inputs must be
// finite; never throws; O(1).
LineClosestPoints closestPointsOfLines(const Vec3& p, const Vec3& u, const Vec3& q, const Vec3& v,
                                       double minSine = 1e-3);

// The distance from p to the segment a-b (to a where a = b), in space (Vec3) or in a plane
// (Vec2). O(1).
template <typename V>
double segmentDistance(const V& p, const V& a, const V& b) {
    const V ab = b - a;
    const double l2 = ab.squaredNorm();
    const double t = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
    return (p - (a + t * ab)).norm();
}

}  // namespace shellforge
