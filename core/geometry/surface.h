#pragma once
// Parametric surfaces S(u,v). Every surface is parametrized on the unit square [0,1]^2; a
// periodic direction has period 1 (u = 0 and u = 1 are the same points). Surfaces are
// immutable once made: every member is const and never throws, so one surface may be
// evaluated from several threads at once. Callers evaluate inside [0,1]^2 (a periodic
// parameter also beyond, by periodicity); outside, the result depends on the kind of surface.
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geometry/curve.h"
#include "geometry/types.h"

namespace shellforge {

struct Domain {
    double u0 = 0.0, u1 = 1.0, v0 = 0.0, v1 = 1.0;
};

class Surface {
public:
    virtual ~Surface() = default;
    virtual Vec3 point(double u, double v) const = 0;
    // First partial derivatives dS/du and dS/dv.
    virtual void derivatives(double u, double v, Vec3& su, Vec3& sv) const = 0;
    // The point and its derivatives at once (a NURBS surface computes the point on the way to its
    // derivatives: the mesher asks for both at every node).
    virtual void evaluate(double u, double v, Vec3& p, Vec3& su, Vec3& sv) const {
        p = point(u, v);
        derivatives(u, v, su, sv);
    }
    // Unit normal, oriented as su x sv. Where su x sv vanishes (a sphere's pole, a cone's
    // apex) the limit normal is returned, never NaN.
    virtual Vec3 normal(double u, double v) const;
    Domain domain() const { return {}; }
    virtual bool periodicU() const { return false; }
    virtual bool periodicV() const { return false; }
};

// Factories; throw GeometryError naming what is wrong (a zero radius or axis, parallel plane
// vectors, an angle range out of (0, 360], bad knots or weights, non-finite input, ...).
// `tolerance` is an absolute length below which two points count as one.
// Parallelogram origin + u*U + v*V.
std::unique_ptr<Surface> makePlane(const Vec3& origin, const Vec3& U, const Vec3& V,
                                   double tolerance);
// Open cylinder from the base circle at `center` to center + height*axis (axis normalized
// internally). u runs around the axis counter-clockwise (right hand about axis), starting at
// the reference direction referenceDirection(axis); v along the axis. With `angleRangeDeg`
// ([a0, a1], 0 < a1 - a0 <= 360) only that part, and periodic only if it is a full turn.
std::unique_ptr<Surface> makeCylinder(const Vec3& center, const Vec3& axis, double radius,
                                      double height, std::optional<std::array<double, 2>> angleRangeDeg,
                                      double tolerance);
// Cone frustum: radius baseRadius at center, topRadius at center + height*axis; one of the two
// may be 0 (an apex). Same u,v as the cylinder.
std::unique_ptr<Surface> makeCone(const Vec3& center, const Vec3& axis, double baseRadius,
                                  double topRadius, double height, double tolerance);
// Sphere: u around `axis` (as the cylinder), v from the pole at center - r*axis (v = 0) to
// center + r*axis (v = 1). Normal points outward.
std::unique_ptr<Surface> makeSphere(const Vec3& center, const Vec3& axis, double radius,
                                    double tolerance);
// Torus: u around `axis` (as the cylinder), v around the tube; both periodic; normal outward.
std::unique_ptr<Surface> makeTorus(const Vec3& center, const Vec3& axis, double majorRadius,
                                   double minorRadius, double tolerance);
// Tensor-product rational NURBS surface. control[i][j]: i along u (knotsU.size() - degreeU - 1
// rows), j along v. Knot ranges map linearly onto [0,1].
std::unique_ptr<Surface> makeNurbsSurface(int degreeU, int degreeV,
                                          const std::vector<std::vector<Vec3>>& control,
                                          const std::vector<std::vector<double>>& weights,
                                          const std::vector<double>& knotsU,
                                          const std::vector<double>& knotsV, double tolerance);

// Bilinearly blended Coons patch of four boundary curves given in loop order. Each curve may
// be given in either direction: it is reversed as needed so that consecutive curves meet end
// to end. Patch sides: curve 0 is v = 0 (u from 0 to 1), curve 1 is u = 1, curve 2 is v = 1,
// curve 3 is u = 0. If both u-sides coincide (within tolerance) the patch is periodic in u;
// likewise in v. Throws GeometryError "curves \"a\" and \"b\" do not meet: gap G" naming the
// two curves of a corner whose ends are farther apart than tolerance.
class CoonsSurface;
struct CoonsSide {
    const Curve* curve = nullptr;  // not owned: must outlive the surface
    bool reversed = false;         // side parameter s maps to curve t = reversed ? 1-s : s
};
std::unique_ptr<Surface> makeCoons(const std::array<const Curve*, 4>& curves,
                                   const std::array<std::string, 4>& names, double tolerance,
                                   std::array<CoonsSide, 4>* sides = nullptr);

// The unit vector perpendicular to `axis` at which a revolved surface has u = 0: world X
// projected off the axis, or world Y when the axis is within ~25 deg of X.
Vec3 referenceDirection(const Vec3& axis);

}  // namespace shellforge
