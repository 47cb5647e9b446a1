#include "model/curve_construction.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "geometry/format.h"

namespace shellforge {

CurveSpec arcThroughThreePoints(const Vec3& a, const Vec3& m, const Vec3& b, double tolerance) {
    const Vec3 ab = b - a, am = m - a;
    if (ab.norm() <= tolerance || am.norm() <= tolerance || (b - m).norm() <= tolerance)
        throw GeometryError("an arc through three points needs three different points, got " +
                            formatPoint(a, 6) + ", " + formatPoint(m, 6) + " and " +
                            formatPoint(b, 6));
    const Vec3 n = am.cross(b - m);
    // The distance of m from the chord a-b: zero when the points are on one line.
    if (n.norm() / ab.norm() <= tolerance)
        throw GeometryError("the points " + formatPoint(a, 6) + ", " + formatPoint(m, 6) + " and " +
                            formatPoint(b, 6) + " lie on one line: no arc passes through them");
    // Circumcentre of the triangle a m b.
    const Vec3 centre = a + (n.cross(am) * ab.squaredNorm() + ab.cross(n) * am.squaredNorm()) /
                                (2.0 * n.squaredNorm());
    const Vec3 axis = n.normalized();
    const Vec3 ra = a - centre, rb = b - centre;
    double sweep = std::atan2(ra.cross(rb).dot(axis), ra.dot(rb)) * 180.0 / M_PI;
    if (sweep <= 0.0) sweep += 360.0;
    CurveSpec c;
    c.kind = CurveKind::Arc;
    c.center = centre;
    c.start = a;
    c.end = b;
    c.normal = axis;
    c.sweepDeg = sweep;
    return c;
}

}  // namespace shellforge

namespace shellforge {

std::vector<double> clampedUniformKnots(int controlCount, int degree) {
    if (degree < 1 || controlCount <= degree)
        throw GeometryError("a NURBS curve of degree " + std::to_string(degree) +
                            " needs at least " + std::to_string(std::max(degree, 0) + 1) +
                            " control points, got " + std::to_string(controlCount));
    const int inner = controlCount - degree - 1;
    std::vector<double> knots(std::size_t(degree + 1), 0.0);
    for (int i = 1; i <= inner; ++i) knots.push_back(double(i) / double(inner + 1));
    knots.insert(knots.end(), std::size_t(degree + 1), 1.0);
    return knots;
}

}  // namespace shellforge
