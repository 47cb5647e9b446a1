#include "model/work_plane.h"

#include <cmath>
#include <sstream>

#include "geometry/format.h"

namespace shellforge {

Vec3 WorkPlane::u() const {
    if (frame) return frame->u;
    switch (orientation) {
        case WorkPlaneOrientation::XY:
            return Vec3::UnitX();
        case WorkPlaneOrientation::YZ:
            return Vec3::UnitY();
        case WorkPlaneOrientation::ZX:
            return Vec3::UnitZ();
    }
    return Vec3::UnitX();
}

Vec3 WorkPlane::v() const { return normal().cross(u()); }

Vec3 WorkPlane::normal() const {
    if (frame) return frame->normal;
    switch (orientation) {
        case WorkPlaneOrientation::XY:
            return Vec3::UnitZ();
        case WorkPlaneOrientation::YZ:
            return Vec3::UnitX();
        case WorkPlaneOrientation::ZX:
            return Vec3::UnitY();
    }
    return Vec3::UnitZ();
}

std::optional<Vec3> WorkPlane::intersect(const Vec3& rayOrigin, const Vec3& direction) const {
    const double length = direction.norm();
    if (!(length > 0.0) || !std::isfinite(length)) return std::nullopt;
    const double along = direction.dot(normal());
    if (!(std::abs(along) > 1e-9 * length)) return std::nullopt;  // relative: a unitless cosine
    const double t = (origin() - rayOrigin).dot(normal()) / along;
    if (!(t > 0.0)) return std::nullopt;
    return rayOrigin + t * direction;
}

Vec3 WorkPlane::snapToGrid(const Vec3& p) const {
    const Vec3 d = p - origin();
    const double a = std::round(d.dot(u()) / spacing) * spacing;
    const double b = std::round(d.dot(v()) / spacing) * spacing;
    return at(a, b);
}

std::vector<std::pair<Vec3, Vec3>> WorkPlane::gridLines(const Vec3& centre, int halfCells) const {
    const Vec3 c = snapToGrid(centre) - origin();
    const double a0 = c.dot(u()), b0 = c.dot(v());
    const double half = halfCells * spacing;
    std::vector<std::pair<Vec3, Vec3>> lines;
    for (int i = -halfCells; i <= halfCells; ++i) {
        const double s = i * spacing;
        lines.emplace_back(at(a0 + s, b0 - half), at(a0 + s, b0 + half));
        lines.emplace_back(at(a0 - half, b0 + s), at(a0 + half, b0 + s));
    }
    return lines;
}

WorkPlane workPlaneThroughPoints(const Vec3& a, const Vec3& b, const Vec3& c, double spacing,
                                 double tolerance) {
    const auto where = [](const Vec3& p) { return formatPoint(p); };
    if (!a.allFinite() || !b.allFinite() || !c.allFinite())
        throw GeometryError("work plane through " + where(a) + ", " + where(b) + ", " + where(c) +
                            ": a point is not finite");
    const Vec3 ab = b - a;
    const double length = ab.norm();
    if (!(length > tolerance))
        throw GeometryError("work plane through three points: the second point " + where(b) +
                            " is the first " + where(a) +
                            " (pick a second point away from the first: it gives the u axis)");
    const Vec3 u = ab / length;
    const Vec3 ac = c - a;
    // c's distance from the line a-b: zero for collinear points.
    const Vec3 across = ac - ac.dot(u) * u;
    if (!(across.norm() > tolerance))
        throw GeometryError("work plane through three points: " + where(a) + ", " + where(b) +
                            " and " + where(c) +
                            " lie on one line (pick a third point off the line through the first "
                            "two)");
    WorkPlane plane;
    plane.spacing = spacing;
    plane.frame = WorkPlaneFrame{a, u, u.cross(across).normalized()};
    return plane;
}

std::vector<Vec3> curveSnapPoints(const Model& model) {
    std::vector<Vec3> points;
    for (const CurveSpec& c : model.curves) {
        points.insert(points.end(), c.points.begin(), c.points.end());
        points.insert(points.end(), c.control.begin(), c.control.end());
        if (c.kind == CurveKind::Arc) points.insert(points.end(), {c.center, c.start, c.end});
    }
    return points;
}

std::optional<Vec3> parsePoint(const std::string& text) {
    std::string spaced = text;
    for (char& ch : spaced)
        if (ch == ',' || ch == ';') ch = ' ';
    std::istringstream in(spaced);
    Vec3 p;
    if (!(in >> p.x() >> p.y() >> p.z())) return std::nullopt;
    std::string rest;
    if (in >> rest) return std::nullopt;
    if (!p.allFinite()) return std::nullopt;
    return p;
}

}  // namespace shellforge
