#pragma once
// Exact geometric predicates: the sign of a determinant, never wrong by rounding. Floating point
// with an error bound first, exact integer arithmetic on the doubles when the bound does not
// decide (rare: near-degenerate input). Every topological decision of the triangulator, the
// imprint and the faceted Booleans goes through these. Each throws std::domain_error on a
// non-finite coordinate.
#include "geometry/types.h"

namespace shellforge {

// > 0 if c is left of a->b, < 0 if right, 0 when collinear.
int orientation(const Vec2& a, const Vec2& b, const Vec2& c);

// > 0 if d is inside the circle through counter-clockwise a, b, c; 0 when cocircular.
int inCircle(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d);

// Sign of (b - a) x (c - a) . (d - a): > 0 when d is on the side of the plane through a, b, c
// that the right-hand normal (b - a) x (c - a) points to (the tetrahedron a b c d has positive
// volume), < 0 on the other side, 0 when the four points are coplanar.
int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

}  // namespace shellforge
