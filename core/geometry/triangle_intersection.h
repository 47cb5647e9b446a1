#pragma once
// Exact intersection tests of triangles and segments in space, for the self-intersection check
// of faceted import and the faceted Booleans. Every decision is the sign of orient3d() or, for
// coplanar configurations, of orientation() in an axis projection in which the triangle is not
// degenerate (checked exactly), so the answers never depend on rounding.
//
// All triangles and segments are closed: a common boundary point (touching) counts as an
// intersection. Preconditions: triangles are not degenerate (their three corners are not
// collinear; the facet repair drops such faces first); for a degenerate triangle the answer is
// unspecified, but the call neither crashes nor loops. Non-finite coordinates make the
// predicates throw std::domain_error. Each call is O(1). Signs that floating point certifies
// (with a proven error bound) are used first, so the exact path of orient3d() (which allocates)
// runs only for nearly degenerate configurations that no certain sign decides.
#include <optional>

#include "geometry/types.h"

namespace shellforge {

// The closed segment pq and the closed triangle abc have a common point.
bool segmentIntersectsTriangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b,
                               const Vec3& c);

// The closed triangles a0 a1 a2 and b0 b1 b2 have a common point.
bool trianglesIntersect(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0,
                        const Vec3& b1, const Vec3& b2);

// Triangles v a1 a2 and v b1 b2 that share the corner v (and no other): they have a common point
// other than v (they cross, overlap, or touch elsewhere).
bool trianglesIntersectBesidesVertex(const Vec3& v, const Vec3& a1, const Vec3& a2, const Vec3& b1,
                                     const Vec3& b2);

// Triangles u w p and u w q that share the edge u w: they have a common point off that edge,
// which happens only when they are coplanar with p and q on the same side of u w (they fold onto
// each other). Two triangles that share an edge and are not coplanar meet only along it.
bool trianglesIntersectBesidesEdge(const Vec3& u, const Vec3& w, const Vec3& p, const Vec3& q);

// The relative interiors of the two triangles have a common point: they cross (or, coplanar,
// overlap in area), rather than only touch. Shared corners or edges never make a crossing by
// themselves; a corner of one lying on the other, or two faces meeting along part of an edge
// (a T-junction), touch but do not cross. Non-degenerate triangles.
bool trianglesCross(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0, const Vec3& b1,
                    const Vec3& b2);

// A point of the intersection of two closed triangles, for messages: the mean of the points
// where the edges of one meet the other (computed in floating point, so approximate; for
// coplanar triangles the corners inside the other and the edge crossings). std::nullopt when
// they do not intersect (decided exactly, as trianglesIntersect).
std::optional<Vec3> triangleIntersectionPoint(const Vec3& a0, const Vec3& a1, const Vec3& a2,
                                              const Vec3& b0, const Vec3& b1, const Vec3& b2);

}  // namespace shellforge
