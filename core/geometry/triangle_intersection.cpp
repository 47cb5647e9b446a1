// Exact triangle and segment intersection tests built on orient3d (see the header).
//
// Two closed triangles that are not coplanar meet, if at all, along the line where their planes
// cross; each triangle cuts that line in a segment whose ends lie on the triangle's edges, and
// the two segments overlap exactly when an end of one lies in the other triangle. So they
// intersect iff some edge of one meets the other triangle: six segment-triangle tests, each a
// plane-side test and a line-through-triangle test (three orient3d on the line). Coplanar
// triangles are tested in 2D, in an axis projection where dropping a coordinate is exact.
#include "geometry/triangle_intersection.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "geometry/predicates.h"

namespace shellforge {
namespace {

// Projection dropping coordinate `axis`, keeping the other two in cyclic order (y z, z x, x y), so
// a triangle whose normal has a positive component along `axis` stays counter-clockwise.
Vec2 project(const Vec3& p, int axis) { return Vec2(p[(axis + 1) % 3], p[(axis + 2) % 3]); }

// The sign of orient3d(a, b, c, d) when floating point alone certifies it, else kUnknown. Meshes
// made of planar quads (any tessellated surface of revolution) give many nearly coplanar corner
// quadruples whose exact sign costs microseconds; the tests below look at the certain signs
// first and ask orient3d() (exact) only for the ones still needed.
//
// QuickPlane keeps the plane of a b c (n = (b - a) x (c - a) and the sums of the absolute
// products behind each component, N), so each point costs a dot product: det = n . (d - a) and
// the permanent of the determinant (the same whichever row it is expanded along) is
// P = N . |d - a|. Error analysis (u = 2^-53): without underflow or overflow the computed det is
// within 8u P of the true one (differences u, cross products 2u of their part of N, the dot
// product 3u); an underflowing product or difference adds at most 2^-1075 absolutely, which
// later products scale by at most |d - a| (the factors of n are differences, whose error is
// relative), so |error| <= 8u P + 2^-1071 (1 + |d - a|_1). Overflow or NaN anywhere makes P
// infinite or NaN: then nothing is certain. The bound below has margin on both terms.
constexpr int kUnknown = 2;

struct QuickPlane {
    Vec3 origin, u, v, n, absSums;
    QuickPlane(const Vec3& a, const Vec3& b, const Vec3& c) : origin(a), u(b - a), v(c - a) {
        n = u.cross(v);
        absSums = Vec3(std::fabs(u.y() * v.z()) + std::fabs(u.z() * v.y()),
                       std::fabs(u.z() * v.x()) + std::fabs(u.x() * v.z()),
                       std::fabs(u.x() * v.y()) + std::fabs(u.y() * v.x()));
    }
    int side(const Vec3& d) const {
        const Vec3 w = d - origin;
        const Vec3 absW = w.cwiseAbs();
        const double det = n.dot(w);
        const double permanent = absSums.dot(absW);
        if (!(permanent <= 0x1p1020)) return kUnknown;  // near overflow, inf or NaN
        const double bound = 12.0 * 0x1p-53 * permanent + 0x1p-1068 * (1.0 + absW.sum());
        if (det > bound) return 1;
        if (-det > bound) return -1;
        // Every product zero, and none by underflow (all nonzero differences large enough):
        // the determinant is exactly zero (a flat face of an axis-aligned model and its
        // coplanar neighbours).
        if (permanent == 0.0 && noTiny(u) && noTiny(v) && noTiny(w)) return 0;
        return kUnknown;
    }
    static bool noTiny(const Vec3& x) {
        for (int k = 0; k < 3; ++k) {
            const double m = std::fabs(x[k]);
            if (m != 0.0 && m < 0x1p-300) return false;
        }
        return true;
    }
};

int quickOrient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    return QuickPlane(a, b, c).side(d);
}

// Both signs known and equal, nonzero: the two points are strictly on one side.
bool surelyOneSide(int s1, int s2) { return s1 != kUnknown && s2 != kUnknown && s1 * s2 > 0; }

// An axis whose projection keeps triangle abc non-degenerate (exact test), trying the dominant
// component of the floating-point normal first; -1 when abc is degenerate.
int projectionAxis(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 n = (b - a).cross(c - a).cwiseAbs();
    const int first = n.x() >= n.y() ? (n.x() >= n.z() ? 0 : 2) : (n.y() >= n.z() ? 1 : 2);
    for (int axis : {first, (first + 1) % 3, (first + 2) % 3}) {
        if (orientation(project(a, axis), project(b, axis), project(c, axis)) != 0) return axis;
    }
    return -1;
}

bool mixedSigns(int s1, int s2, int s3) {
    return (s1 > 0 || s2 > 0 || s3 > 0) && (s1 < 0 || s2 < 0 || s3 < 0);
}

// r, collinear with p q, lies on the closed segment p q.
bool onCollinearSegment(const Vec2& p, const Vec2& q, const Vec2& r) {
    return std::min(p.x(), q.x()) <= r.x() && r.x() <= std::max(p.x(), q.x()) &&
           std::min(p.y(), q.y()) <= r.y() && r.y() <= std::max(p.y(), q.y());
}

bool segmentsIntersect2d(const Vec2& p1, const Vec2& p2, const Vec2& q1, const Vec2& q2) {
    const int d1 = orientation(p1, p2, q1), d2 = orientation(p1, p2, q2);
    const int d3 = orientation(q1, q2, p1), d4 = orientation(q1, q2, p2);
    if (d1 * d2 < 0 && d3 * d4 < 0) return true;
    return (d1 == 0 && onCollinearSegment(p1, p2, q1)) ||
           (d2 == 0 && onCollinearSegment(p1, p2, q2)) ||
           (d3 == 0 && onCollinearSegment(q1, q2, p1)) ||
           (d4 == 0 && onCollinearSegment(q1, q2, p2));
}

bool pointInTriangle2d(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c) {
    return !mixedSigns(orientation(a, b, p), orientation(b, c, p), orientation(c, a, p));
}

bool segmentIntersectsTriangle2d(const Vec2& p, const Vec2& q, const Vec2& a, const Vec2& b,
                                 const Vec2& c) {
    return pointInTriangle2d(p, a, b, c) || pointInTriangle2d(q, a, b, c) ||
           segmentsIntersect2d(p, q, a, b) || segmentsIntersect2d(p, q, b, c) ||
           segmentsIntersect2d(p, q, c, a);
}

// sp, sq: the sides of p and q of the plane of abc (orient3d signs), already known to callers.
bool segmentMeetsTriangle(const Vec3& p, const Vec3& q, int sp, int sq, const Vec3& a,
                          const Vec3& b, const Vec3& c) {
    if (sp * sq > 0) return false;
    if (sp == 0 && sq == 0) {
        const int axis = projectionAxis(a, b, c);
        if (axis < 0) return false;
        return segmentIntersectsTriangle2d(project(p, axis), project(q, axis), project(a, axis),
                                           project(b, axis), project(c, axis));
    }
    // The segment reaches the plane, at one point; it is in the closed triangle iff the line pq
    // passes through it: the three signs around the line are not strictly mixed.
    std::array<int, 3> s{quickOrient3d(p, q, a, b), quickOrient3d(p, q, b, c),
                         quickOrient3d(p, q, c, a)};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (s[i] != kUnknown && s[j] != kUnknown && s[i] * s[j] < 0) return false;
    const std::array<const Vec3*, 4> ring{&a, &b, &c, &a};
    for (int i = 0; i < 3; ++i)
        if (s[i] == kUnknown) s[i] = orient3d(p, q, *ring[i], *ring[i + 1]);
    return !mixedSigns(s[0], s[1], s[2]);
}

enum class Answer { No, Yes, Unsure };

// segmentMeetsTriangle from floating-point-certain signs only (sp, sq may be kUnknown): No and
// Yes are exact answers, Unsure leaves it to the exact test.
Answer quickSegmentMeetsTriangle(const Vec3& p, const Vec3& q, int sp, int sq, const Vec3& a,
                                 const Vec3& b, const Vec3& c) {
    if (surelyOneSide(sp, sq)) return Answer::No;
    if (sp == 0 && sq == 0) {  // coplanar: the 2D test is exact and cheap
        return segmentMeetsTriangle(p, q, 0, 0, a, b, c) ? Answer::Yes : Answer::No;
    }
    const std::array<int, 3> s{quickOrient3d(p, q, a, b), quickOrient3d(p, q, b, c),
                               quickOrient3d(p, q, c, a)};
    bool unknown = sp == kUnknown || sq == kUnknown;
    for (int i = 0; i < 3; ++i) {
        if (s[i] == kUnknown) {
            unknown = true;
            continue;
        }
        for (int j = 0; j < 3; ++j)
            if (s[j] != kUnknown && s[i] * s[j] < 0) return Answer::No;  // the line misses it
    }
    // The sides are known and not strictly one side, not both zero: the segment reaches the plane
    // once, and the line passes through the closed triangle.
    return unknown ? Answer::Unsure : Answer::Yes;
}

bool coplanarTrianglesIntersect(const std::array<Vec3, 3>& a, const std::array<Vec3, 3>& b) {
    int axis = projectionAxis(a[0], a[1], a[2]);
    if (axis < 0) axis = projectionAxis(b[0], b[1], b[2]);
    if (axis < 0) return false;
    std::array<Vec2, 3> p, q;
    for (int i = 0; i < 3; ++i) p[i] = project(a[i], axis), q[i] = project(b[i], axis);
    for (int i = 0; i < 3; ++i) {
        if (pointInTriangle2d(p[i], q[0], q[1], q[2]) || pointInTriangle2d(q[i], p[0], p[1], p[2]))
            return true;
        for (int j = 0; j < 3; ++j) {
            if (segmentsIntersect2d(p[i], p[(i + 1) % 3], q[j], q[(j + 1) % 3])) return true;
        }
    }
    return false;
}

bool allSameStrictSign(const std::array<int, 3>& s) {
    return (s[0] > 0 && s[1] > 0 && s[2] > 0) || (s[0] < 0 && s[1] < 0 && s[2] < 0);
}

}  // namespace

bool segmentIntersectsTriangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b,
                               const Vec3& c) {
    return segmentMeetsTriangle(p, q, orient3d(a, b, c, p), orient3d(a, b, c, q), a, b, c);
}

bool trianglesIntersect(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0,
                        const Vec3& b1, const Vec3& b2) {
    const std::array<Vec3, 3> a{a0, a1, a2}, b{b0, b1, b2};
    std::array<int, 3> sb{}, sa{};  // sides of b's corners of a's plane, and of a's of b's
    const QuickPlane planeA(a0, a1, a2), planeB(b0, b1, b2);
    for (int i = 0; i < 3; ++i) sb[i] = planeA.side(b[i]);
    if (allSameStrictSign(sb) && sb[0] != kUnknown && sb[1] != kUnknown && sb[2] != kUnknown)
        return false;
    for (int i = 0; i < 3; ++i) sa[i] = planeB.side(a[i]);
    if (allSameStrictSign(sa) && sa[0] != kUnknown && sa[1] != kUnknown && sa[2] != kUnknown)
        return false;
    // The six edge tests on certain signs first; the exact ones only where those are unsure.
    std::array<Answer, 6> quick{};
    bool unsure = false;
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3;
        quick[i] = quickSegmentMeetsTriangle(a[i], a[j], sa[i], sa[j], b0, b1, b2);
        quick[3 + i] = quickSegmentMeetsTriangle(b[i], b[j], sb[i], sb[j], a0, a1, a2);
        if (quick[i] == Answer::Yes || quick[3 + i] == Answer::Yes) return true;
        unsure = unsure || quick[i] == Answer::Unsure || quick[3 + i] == Answer::Unsure;
    }
    if (!unsure) return false;
    for (int i = 0; i < 3; ++i) {
        if (sb[i] == kUnknown) sb[i] = orient3d(a0, a1, a2, b[i]);
        if (sa[i] == kUnknown) sa[i] = orient3d(b0, b1, b2, a[i]);
    }
    if (allSameStrictSign(sb) || allSameStrictSign(sa)) return false;
    if (sb[0] == 0 && sb[1] == 0 && sb[2] == 0) return coplanarTrianglesIntersect(a, b);
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3;
        if (quick[i] == Answer::Unsure &&
            segmentMeetsTriangle(a[i], a[j], sa[i], sa[j], b0, b1, b2))
            return true;
        if (quick[3 + i] == Answer::Unsure &&
            segmentMeetsTriangle(b[i], b[j], sb[i], sb[j], a0, a1, a2))
            return true;
    }
    return false;
}

// With v shared, the intersection (convex, containing v) has another point iff it has one on the
// edge opposite v of either triangle: along the planes' common line both triangles' sections
// start at v, and the shorter one ends on its triangle's opposite edge; in the coplanar case a
// vertex of the overlap other than v is a corner or an edge crossing, which the same two
// opposite-edge tests see (a crossing of the edges through v means they overlap and a corner of
// one lies on the other).
bool trianglesIntersectBesidesVertex(const Vec3& v, const Vec3& a1, const Vec3& a2, const Vec3& b1,
                                     const Vec3& b2) {
    const QuickPlane planeA(v, a1, a2);
    int sb1 = planeA.side(b1), sb2 = planeA.side(b2);
    if (surelyOneSide(sb1, sb2)) return false;  // b touches a's plane only at v
    const QuickPlane planeB(v, b1, b2);
    int sa1 = planeB.side(a1), sa2 = planeB.side(a2);
    if (surelyOneSide(sa1, sa2)) return false;
    const Answer qa = quickSegmentMeetsTriangle(a1, a2, sa1, sa2, v, b1, b2);
    const Answer qb = quickSegmentMeetsTriangle(b1, b2, sb1, sb2, v, a1, a2);
    if (qa == Answer::Yes || qb == Answer::Yes) return true;
    if (qa == Answer::No && qb == Answer::No) return false;
    if (sb1 == kUnknown) sb1 = orient3d(v, a1, a2, b1);
    if (sb2 == kUnknown) sb2 = orient3d(v, a1, a2, b2);
    if (sb1 * sb2 > 0) return false;
    if (sa1 == kUnknown) sa1 = orient3d(v, b1, b2, a1);
    if (sa2 == kUnknown) sa2 = orient3d(v, b1, b2, a2);
    if (sa1 * sa2 > 0) return false;
    return (qa == Answer::Unsure && segmentMeetsTriangle(a1, a2, sa1, sa2, v, b1, b2)) ||
           (qb == Answer::Unsure && segmentMeetsTriangle(b1, b2, sb1, sb2, v, a1, a2));
}

// The sides are taken first in a projection where u w p is not degenerate: for coplanar points
// they are the sides in the plane, and opposite sides (the usual case in a mesh) settle it
// without the orient3d of four nearly coplanar points (the corners of a flat quad), which would
// need the exact path.
bool trianglesIntersectBesidesEdge(const Vec3& u, const Vec3& w, const Vec3& p, const Vec3& q) {
    const int axis = projectionAxis(u, w, p);
    if (axis < 0) return false;
    const Vec2 pu = project(u, axis), pw = project(w, axis);
    const int sp = orientation(pu, pw, project(p, axis));
    const int sq = orientation(pu, pw, project(q, axis));
    return sp != 0 && sp == sq && orient3d(u, w, p, q) == 0;
}

namespace {

// The exact sign of orient3d(a, b, c, d), floating point first.
int exactSide(const QuickPlane& plane, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    const int s = plane.side(d);
    return s != kUnknown ? s : orient3d(a, b, c, d);
}

// Coplanar triangles overlap in area iff no edge line of either has the whole other triangle on
// its closed outer side (two convex polygons with disjoint interiors are separated by the line
// of one of their edges).
bool coplanarInteriorsOverlap(const std::array<Vec3, 3>& a, const std::array<Vec3, 3>& b) {
    int axis = projectionAxis(a[0], a[1], a[2]);
    if (axis < 0 || projectionAxis(b[0], b[1], b[2]) < 0) return false;
    std::array<Vec2, 3> p, q;
    for (int i = 0; i < 3; ++i) p[i] = project(a[i], axis), q[i] = project(b[i], axis);
    if (orientation(p[0], p[1], p[2]) < 0) std::swap(p[1], p[2]);  // counter-clockwise
    if (orientation(q[0], q[1], q[2]) < 0) std::swap(q[1], q[2]);
    auto separates = [](const std::array<Vec2, 3>& t, const std::array<Vec2, 3>& other) {
        for (int i = 0; i < 3; ++i) {
            const Vec2 &u = t[i], &w = t[(i + 1) % 3];
            if (orientation(u, w, other[0]) <= 0 && orientation(u, w, other[1]) <= 0 &&
                orientation(u, w, other[2]) <= 0)
                return true;
        }
        return false;
    };
    return !separates(p, q) && !separates(q, p);
}

// Where the plane of `other` cuts t (whose corners have the strictly mixed sides s), the two
// ends of the cut: a corner on the plane or a crossing edge. Counts the ends in the open and in
// the closed triangle `other`.
void cutEndsIn(const std::array<Vec3, 3>& t, const std::array<int, 3>& s,
               const std::array<Vec3, 3>& other, int& open, int& closed) {
    const int axis = projectionAxis(other[0], other[1], other[2]);
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3;
        std::array<int, 3> signs{};
        if (s[i] == 0 && axis >= 0) {
            const Vec2 x = project(t[i], axis);
            for (int k = 0; k < 3; ++k)
                signs[k] =
                    orientation(project(other[k], axis), project(other[(k + 1) % 3], axis), x);
        } else if (s[i] * s[j] < 0) {
            for (int k = 0; k < 3; ++k)
                signs[k] = orient3d(t[i], t[j], other[k], other[(k + 1) % 3]);
        } else {
            continue;
        }
        const bool mixed = mixedSigns(signs[0], signs[1], signs[2]);
        closed += !mixed;
        open += !mixed && signs[0] != 0 && signs[1] != 0 && signs[2] != 0;
    }
}

bool strictlyMixed(const std::array<int, 3>& s) {
    return (s[0] > 0 || s[1] > 0 || s[2] > 0) && (s[0] < 0 || s[1] < 0 || s[2] < 0);
}

}  // namespace

// Not coplanar: each triangle's interior meets the other's plane only if its corners are
// strictly on both sides, and then in the open part of a segment (the cut) on the planes' common
// line. The open cuts overlap iff an end of one cut is inside the other triangle (open), or the
// cuts coincide (both ends of one in the other, closed).
bool trianglesCross(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0, const Vec3& b1,
                    const Vec3& b2) {
    const std::array<Vec3, 3> a{a0, a1, a2}, b{b0, b1, b2};
    const QuickPlane planeA(a0, a1, a2), planeB(b0, b1, b2);
    std::array<int, 3> sa{}, sb{};
    for (int i = 0; i < 3; ++i) sb[i] = exactSide(planeA, a0, a1, a2, b[i]);
    if (sb[0] == 0 && sb[1] == 0 && sb[2] == 0) return coplanarInteriorsOverlap(a, b);
    if (!strictlyMixed(sb)) return false;
    for (int i = 0; i < 3; ++i) sa[i] = exactSide(planeB, b0, b1, b2, a[i]);
    if (!strictlyMixed(sa)) return false;
    int openA = 0, closedA = 0, openB = 0, closedB = 0;
    cutEndsIn(a, sa, b, openA, closedA);
    cutEndsIn(b, sb, a, openB, closedB);
    return openA > 0 || openB > 0 || closedA == 2 || closedB == 2;
}

namespace {

// Floating-point point where segment pq (known to meet the plane of abc) crosses it.
Vec3 planeCrossing(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 n = (b - a).cross(c - a);
    const double dp = n.dot(p - a), dq = n.dot(q - a);
    const double t = dp == dq ? 0.5 : std::clamp(dp / (dp - dq), 0.0, 1.0);
    return p + t * (q - p);
}

// Coplanar case: corners of one inside the other and crossings of their edges (2D parameters).
Vec3 coplanarIntersectionPoint(const std::array<Vec3, 3>& a, const std::array<Vec3, 3>& b) {
    int axis = projectionAxis(a[0], a[1], a[2]);
    if (axis < 0) axis = std::max(projectionAxis(b[0], b[1], b[2]), 0);
    std::array<Vec2, 3> p, q;
    for (int i = 0; i < 3; ++i) p[i] = project(a[i], axis), q[i] = project(b[i], axis);
    Vec3 sum = Vec3::Zero();
    int count = 0;
    for (int i = 0; i < 3; ++i) {
        if (pointInTriangle2d(p[i], q[0], q[1], q[2])) sum += a[i], ++count;
        if (pointInTriangle2d(q[i], p[0], p[1], p[2])) sum += b[i], ++count;
        for (int j = 0; j < 3; ++j) {
            const int i2 = (i + 1) % 3, j2 = (j + 1) % 3;
            const Vec2 d1 = p[i2] - p[i], d2 = q[j2] - q[j], r = q[j] - p[i];
            const double den = d1.x() * d2.y() - d1.y() * d2.x();
            if (den == 0.0 || !segmentsIntersect2d(p[i], p[i2], q[j], q[j2])) continue;
            const double t = std::clamp((r.x() * d2.y() - r.y() * d2.x()) / den, 0.0, 1.0);
            sum += a[i] + t * (a[i2] - a[i]), ++count;
        }
    }
    return count ? Vec3(sum / count) : a[0];
}

}  // namespace

std::optional<Vec3> triangleIntersectionPoint(const Vec3& a0, const Vec3& a1, const Vec3& a2,
                                              const Vec3& b0, const Vec3& b1, const Vec3& b2) {
    if (!trianglesIntersect(a0, a1, a2, b0, b1, b2)) return std::nullopt;
    const std::array<Vec3, 3> a{a0, a1, a2}, b{b0, b1, b2};
    std::array<int, 3> sb{};
    for (int i = 0; i < 3; ++i) sb[i] = orient3d(a0, a1, a2, b[i]);
    if (sb[0] == 0 && sb[1] == 0 && sb[2] == 0) return coplanarIntersectionPoint(a, b);
    Vec3 sum = Vec3::Zero();
    int count = 0;
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3;
        if (segmentIntersectsTriangle(a[i], a[j], b0, b1, b2)) {
            sum += planeCrossing(a[i], a[j], b0, b1, b2), ++count;
        }
        if (segmentIntersectsTriangle(b[i], b[j], a0, a1, a2)) {
            sum += planeCrossing(b[i], b[j], a0, a1, a2), ++count;
        }
    }
    return count ? Vec3(sum / count) : a0;
}

}  // namespace shellforge
