#include "model/primitive_placement.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace shellforge {

namespace {

// The segments the primitive dialog proposes (ui/primitive_dialog.cpp): the dialog shows them
// for correction after the clicks.
std::array<int, 2> defaultSegments(SurfaceKind kind) {
    switch (kind) {
        case SurfaceKind::Plane:
            return {10, 10};
        case SurfaceKind::Sphere:
        case SurfaceKind::Torus:
            return {32, 16};
        default:
            return {32, 10};
    }
}

// Distance of p from the line through `base` along unit `axis`.
double distanceFromAxis(const Vec3& p, const Vec3& base, const Vec3& axis) {
    const Vec3 d = p - base;
    return (d - d.dot(axis) * axis).norm();
}

std::vector<Vec3> circle(const Vec3& centre, const Vec3& a, const Vec3& b, double r, int n) {
    std::vector<Vec3> points;
    points.reserve(std::size_t(n) + 1);
    for (int i = 0; i <= n; ++i) {
        const double t = 2.0 * std::numbers::pi * i / n;
        points.push_back(centre + r * (std::cos(t) * a + std::sin(t) * b));
    }
    return points;
}

// Two unit vectors completing unit `axis` to a right-handed frame.
std::pair<Vec3, Vec3> across(const Vec3& axis) {
    const Vec3 helper = std::abs(axis.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    const Vec3 a = axis.cross(helper).normalized();
    return {a, axis.cross(a)};
}

}  // namespace

int placementPointCount(SurfaceKind kind) {
    switch (kind) {
        case SurfaceKind::Plane:
        case SurfaceKind::Sphere:
            return 2;
        case SurfaceKind::Cylinder:
        case SurfaceKind::Torus:
            return 3;
        case SurfaceKind::Cone:
            return 4;
        default:
            return 0;
    }
}

bool placementPointIsHeight(SurfaceKind kind, int given) {
    return (kind == SurfaceKind::Cylinder || kind == SurfaceKind::Cone) && given == 2;
}

Vec3 nearestOnLineToRay(const Vec3& base, const Vec3& axis, const Vec3& rayOrigin,
                        const Vec3& direction) {
    const Vec3 d = direction.normalized();
    const Vec3 w = base - rayOrigin;
    const double b = axis.dot(d);
    const double denominator = 1.0 - b * b;  // both unit: sin^2 of the angle between them
    if (!(denominator > 1e-12) || !d.allFinite()) return base + (rayOrigin - base).dot(axis) * axis;
    // Closest points of two lines: base + s axis and rayOrigin + t d.
    const double s = (b * d.dot(w) - axis.dot(w)) / denominator;
    return base + s * axis;
}

SurfaceSpec placedPrimitive(SurfaceKind kind, const WorkPlane& plane,
                            const std::vector<Vec3>& points, const std::string& name) {
    const int needed = placementPointCount(kind);
    if (needed == 0)
        throw GeometryError("surface \"" + name + "\": this kind of surface is not placed by clicks");
    if (points.empty() || int(points.size()) > needed)
        throw GeometryError("surface \"" + name + "\": " + std::to_string(points.size()) +
                            " points given for a primitive placed by " + std::to_string(needed));
    SurfaceSpec s;
    s.name = name;
    s.kind = kind;
    s.segments = defaultSegments(kind);
    const Vec3 n = plane.normal();
    const Vec3& c = points[0];
    const std::size_t given = points.size();
    const double fallback = 4.0 * plane.spacing;
    if (kind == SurfaceKind::Plane) {
        // The rectangle of the two corners in the plane's axes, its origin at the lowest corner so
        // that u x v is the plane's normal.
        const Vec3 far = given > 1 ? points[1] : Vec3(c + fallback * (plane.u() + plane.v()));
        const double du = (far - c).dot(plane.u()), dv = (far - c).dot(plane.v());
        s.origin = c + std::min(du, 0.0) * plane.u() + std::min(dv, 0.0) * plane.v();
        s.u = std::abs(du) * plane.u();
        s.v = std::abs(dv) * plane.v();
        return s;
    }
    s.center = c;
    s.axis = n;
    const double radius = given > 1 ? distanceFromAxis(points[1], c, n) : fallback;
    if (kind == SurfaceKind::Sphere) {
        s.radius = given > 1 ? (points[1] - c).norm() : fallback;
        return s;
    }
    if (kind == SurfaceKind::Torus) {
        s.majorRadius = radius;
        if (given > 2) {
            // Distance of the third point from the major circle (in the plane of the torus).
            const Vec3 d = points[2] - c;
            const double along = d.dot(n);
            const double out = (d - along * n).norm() - radius;
            s.minorRadius = std::hypot(out, along);
        } else {
            s.minorRadius = 0.25 * radius;
        }
        return s;
    }
    double height = given > 2 ? (points[2] - c).dot(n) : 2.0 * radius;
    if (height < 0.0) {
        s.axis = -n;
        height = -height;
    }
    s.height = height;
    if (kind == SurfaceKind::Cylinder) {
        s.radius = radius;
        return s;
    }
    const double top = given > 3 ? distanceFromAxis(points[3], c, n) : 0.5 * radius;
    s.coneRadius = {radius, top};
    return s;
}

std::vector<std::vector<Vec3>> primitiveOutline(const SurfaceSpec& s, int circleSegments) {
    std::vector<std::vector<Vec3>> lines;
    const int m = std::max(circleSegments, 3);
    switch (s.kind) {
        case SurfaceKind::Plane:
            lines.push_back({s.origin, s.origin + s.u, s.origin + s.u + s.v, s.origin + s.v, s.origin});
            break;
        case SurfaceKind::Cylinder:
        case SurfaceKind::Cone: {
            const Vec3 axis = s.axis.normalized();
            const auto [a, b] = across(axis);
            const double r0 = s.kind == SurfaceKind::Cone ? s.coneRadius[0] : s.radius;
            const double r1 = s.kind == SurfaceKind::Cone ? s.coneRadius[1] : s.radius;
            const Vec3 top = s.center + s.height * axis;
            lines.push_back(circle(s.center, a, b, r0, m));
            lines.push_back(circle(top, a, b, r1, m));
            for (int i = 0; i < 4; ++i) {
                const double t = 0.5 * std::numbers::pi * i;
                const Vec3 dir = std::cos(t) * a + std::sin(t) * b;
                lines.push_back({s.center + r0 * dir, top + r1 * dir});
            }
            break;
        }
        case SurfaceKind::Sphere: {
            const Vec3 axis = s.axis.normalized();
            const auto [a, b] = across(axis);
            lines.push_back(circle(s.center, a, b, s.radius, m));
            lines.push_back(circle(s.center, a, axis, s.radius, m));
            lines.push_back(circle(s.center, b, axis, s.radius, m));
            break;
        }
        case SurfaceKind::Torus: {
            const Vec3 axis = s.axis.normalized();
            const auto [a, b] = across(axis);
            lines.push_back(circle(s.center, a, b, s.majorRadius + s.minorRadius, m));
            lines.push_back(circle(s.center, a, b, s.majorRadius - s.minorRadius, m));
            for (int i = 0; i < 4; ++i) {
                const double t = 0.5 * std::numbers::pi * i;
                const Vec3 dir = std::cos(t) * a + std::sin(t) * b;
                lines.push_back(circle(s.center + s.majorRadius * dir, dir, axis, s.minorRadius, m / 2));
            }
            break;
        }
        default:
            break;
    }
    return lines;
}

}  // namespace shellforge
