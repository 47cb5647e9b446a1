#pragma once
// Small geometry of a surface's parameter plane (its chart), shared by every operation that
// works in (u,v): seams of periodic parameters, collapsed sides (poles, apexes) and planar
// triangles. One convention each, so that trimming, imprinting, optimizing and the
// intersection agree on what a seam, a pole and "inside a triangle" are.
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "geometry/surface.h"
#include "geometry/types.h"

namespace shellforge {

// Periods of a chart's two parameters; 0 means that parameter is not periodic. Surfaces
// (surface.h) have period 1 in a periodic direction.
struct ChartPeriods {
    double u = 0.0, v = 0.0;
    double operator[](int k) const { return k == 0 ? u : v; }
};

// z-component of the cross product of two plane vectors: > 0 when b turns counter-clockwise
// from a, twice the signed area of the triangle (0, a, b).
inline double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// uv moved by whole periods (periodic parameters only) to the copy nearest to `reference`:
// what makes a face or a walk that crosses a seam continuous in the chart.
inline Vec2 unwrapNear(Vec2 uv, const Vec2& reference, const ChartPeriods& periods) {
    for (int k = 0; k < 2; ++k)
        if (periods[k] > 0.0) uv[k] += periods[k] * std::round((reference[k] - uv[k]) / periods[k]);
    return uv;
}

// uv as a mesh stores it: periodic parameters reduced to [0, period) (a tiny negative value
// wraps to 0, not to the period), the others clamped to [0, 1] when `clampOthers`.
inline Vec2 wrapIntoDomain(Vec2 uv, const ChartPeriods& periods, bool clampOthers = true) {
    for (int k = 0; k < 2; ++k) {
        const double period = periods[k];
        if (period > 0.0) {
            uv[k] -= period * std::floor(uv[k] / period);
            if (uv[k] >= period) uv[k] = 0.0;
        } else if (clampOthers) {
            uv[k] = std::clamp(uv[k], 0.0, 1.0);
        }
    }
    return uv;
}

// Barycentric coordinates of p in the plane triangle t (they sum to 1; all >= 0 inside).
// nullopt when t has no area (then no point is inside it).
inline std::optional<Vec3> barycentric(const std::array<Vec2, 3>& t, const Vec2& p) {
    const double d = cross2(t[1] - t[0], t[2] - t[0]);
    if (!(std::abs(d) > 0.0)) return std::nullopt;
    const double l1 = cross2(p - t[0], t[2] - t[0]) / d;
    const double l2 = cross2(t[1] - t[0], p - t[0]) / d;
    return Vec3(1.0 - l1 - l2, l1, l2);
}

// The parameter that does not move the point at uv: 0 when dS/du vanishes there (u is
// arbitrary: a sphere's pole, a cone's apex), 1 when dS/dv does, -1 when neither. A
// collapsed side of [0,1]^2 lies on its border, so interior points are never degenerate
// (and cost no derivative). "Vanishes" is relative: |dS/du| <= 1e-9 (|dS/du| + |dS/dv|); a
// point where both vanish reports 0.
inline int degenerateAxis(const Surface& surface, const Vec2& uv) {
    if (uv.x() > 0.0 && uv.x() < 1.0 && uv.y() > 0.0 && uv.y() < 1.0) return -1;
    Vec3 su, sv;
    surface.derivatives(uv.x(), uv.y(), su, sv);
    const double scale = su.norm() + sv.norm();
    if (su.norm() <= 1e-9 * scale || scale == 0.0) return 0;
    if (sv.norm() <= 1e-9 * scale) return 1;
    return -1;
}

// The straight (u,v) edge between two vertices' parameters: where a parameter does not move the
// point (a pole, an apex: degenerateAxis) it is taken from the other end, so the edge is the
// meridian it is in 3D and not a detour through the pole's arbitrary u.
inline void fixPoles(const Surface& surface, Vec2& a, Vec2& b) {
    const int da = degenerateAxis(surface, a), db = degenerateAxis(surface, b);
    for (int k = 0; k < 2; ++k) {
        if (da == k)
            a[k] = b[k];
        else if (db == k)
            b[k] = a[k];
    }
}

}  // namespace shellforge
