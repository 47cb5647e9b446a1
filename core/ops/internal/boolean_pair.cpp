#include "ops/internal/boolean_pair.h"

#include <algorithm>
#include <boost/multiprecision/cpp_int.hpp>
#include <cmath>
#include <cstdint>
#include <limits>

#include "geometry/predicates.h"

namespace shellforge::boolean_internal {

Projection chooseProjection(const std::array<Vec3, 3>& t) {
    const Vec3 n = (t[1] - t[0]).cross(t[2] - t[0]);
    int order[3] = {0, 1, 2};
    // Dominant axis first: largest projected area, so the best conditioned 2D coordinates.
    for (int i = 0; i < 3; ++i)
        for (int j = i + 1; j < 3; ++j)
            if (std::fabs(n[order[j]]) > std::fabs(n[order[i]])) std::swap(order[i], order[j]);
    for (int axis : order) {
        Projection proj{axis, false};
        const int o = orientation(proj(t[0]), proj(t[1]), proj(t[2]));
        if (o != 0) return Projection{axis, o < 0};
    }
    return Projection{};
}

namespace {

// Feature from the signs of the three edge tests (edge k: corners k, k+1); `sign` flips them so
// that "inside" is positive.
Feature featureFromEdgeSigns(const int s[3]) {
    int zeros = 0, positive = 0, negative = 0;
    for (int k = 0; k < 3; ++k) {
        if (s[k] == 0)
            ++zeros;
        else if (s[k] > 0)
            ++positive;
        else
            ++negative;
    }
    if (positive > 0 && negative > 0) return Feature{};
    if (zeros == 0) return Feature{Feature::Face, 0};
    if (zeros == 1) {
        for (int k = 0; k < 3; ++k)
            if (s[k] == 0) return Feature{Feature::Edge, std::int8_t(k)};
    }
    if (zeros == 2) {
        // Edges k and k+1 meet at corner k+1.
        for (int k = 0; k < 3; ++k)
            if (s[k] == 0 && s[(k + 1) % 3] == 0)
                return Feature{Feature::Vertex, std::int8_t((k + 1) % 3)};
    }
    return Feature{};  // three zeros: degenerate, treated as not meeting
}

}  // namespace

Feature locateInPlane(const std::array<Vec3, 3>& t, const Projection& proj, const Vec3& q) {
    const Vec2 a = proj(t[0]), b = proj(t[1]), c = proj(t[2]), p = proj(q);
    const int orient = orientation(a, b, c);  // +1 for the triangle proj was chosen for
    int s[3] = {orientation(a, b, p) * orient, orientation(b, c, p) * orient,
                orientation(c, a, p) * orient};
    return featureFromEdgeSigns(s);
}

Feature locateCrossing(const std::array<Vec3, 3>& t, const Vec3& p, const Vec3& q) {
    int s[3] = {orient3d(p, q, t[0], t[1]), orient3d(p, q, t[1], t[2]), orient3d(p, q, t[2], t[0])};
    return featureFromEdgeSigns(s);
}

namespace {

// The features of triangle t (signs `s` of its corners against the other plane) on that plane:
// corners with sign zero and edges whose ends have strictly opposite signs.
int clipFeatures(const std::array<int, 3>& s, Feature out[3]) {
    int n = 0;
    for (int i = 0; i < 3; ++i)
        if (s[i] == 0) out[n++] = Feature{Feature::Vertex, std::int8_t(i)};
    for (int i = 0; i < 3; ++i)
        if (s[i] * s[(i + 1) % 3] < 0 && n < 3) out[n++] = Feature{Feature::Edge, std::int8_t(i)};
    return n;
}

// Location on `other` of a clip feature f of t.
Feature locateClip(const std::array<Vec3, 3>& t, Feature f, const std::array<Vec3, 3>& other,
                   const Projection& otherProj) {
    if (f.kind == Feature::Vertex) return locateInPlane(other, otherProj, t[std::size_t(f.index)]);
    return locateCrossing(other, t[std::size_t(f.index)], t[std::size_t((f.index + 1) % 3)]);
}

}  // namespace

PairIntersection intersectTransversal(const std::array<Vec3, 3>& a, const std::array<Vec3, 3>& b,
                                      const std::array<int, 3>& sa, const std::array<int, 3>& sb) {
    PairIntersection out;
    Feature clipA[3], clipB[3];
    const int na = clipFeatures(sa, clipA), nb = clipFeatures(sb, clipB);
    // The segments a-on-plane(b) and b-on-plane(a) lie on one line; their common part is
    // bounded by the ends of either that lie in the other triangle.
    const bool needProjB = (sa[0] == 0 || sa[1] == 0 || sa[2] == 0);
    const bool needProjA = (sb[0] == 0 || sb[1] == 0 || sb[2] == 0);
    const Projection projB = needProjB ? chooseProjection(b) : Projection{};
    const Projection projA = needProjA ? chooseProjection(a) : Projection{};
    for (int i = 0; i < na; ++i) {
        if (clipA[i].kind == Feature::Vertex && projB.axis < 0) continue;
        const Feature onB = locateClip(a, clipA[i], b, projB);
        if (onB.kind != Feature::Outside)
            out.points[std::size_t(out.count++)] = PairPoint{clipA[i], onB};
    }
    for (int i = 0; i < nb; ++i) {
        if (clipB[i].kind == Feature::Vertex && projA.axis < 0) continue;
        const Feature onA = locateClip(b, clipB[i], a, projA);
        if (onA.kind != Feature::Outside)
            out.points[std::size_t(out.count++)] = PairPoint{onA, clipB[i]};
    }
    return out;
}

namespace {

using BigInt = boost::multiprecision::cpp_int;

// Integers sharing one power-of-two scale: x[i] = out[i] * 2^exponent exactly.
template <std::size_t N>
std::array<BigInt, N> commonScale(const std::array<double, N>& x, int& exponent) {
    std::array<std::int64_t, N> mantissa{};
    std::array<int, N> e{};
    exponent = std::numeric_limits<int>::max();
    for (std::size_t i = 0; i < N; ++i) {
        if (x[i] == 0.0) continue;
        int k = 0;
        mantissa[i] = static_cast<std::int64_t>(std::ldexp(std::frexp(x[i], &k), 53));
        e[i] = k - 53;
        exponent = std::min(exponent, e[i]);
    }
    if (exponent == std::numeric_limits<int>::max()) exponent = 0;
    std::array<BigInt, N> out;
    for (std::size_t i = 0; i < N; ++i) {
        if (mantissa[i] == 0) continue;
        BigInt m = mantissa[i] < 0 ? -mantissa[i] : mantissa[i];
        m <<= static_cast<unsigned>(e[i] - exponent);
        out[i] = mantissa[i] < 0 ? BigInt(-m) : m;
    }
    return out;
}

// Cancellation beyond this fraction of the permanent sends a value to exact arithmetic, so a
// returned value is within about 1e-12 relative of the true determinant.
constexpr long double kCancellation = 1e-6L;

}  // namespace

long double orient3dValue(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    using L = long double;
    const L bx = L(b.x()) - a.x(), by = L(b.y()) - a.y(), bz = L(b.z()) - a.z();
    const L cx = L(c.x()) - a.x(), cy = L(c.y()) - a.y(), cz = L(c.z()) - a.z();
    const L dx = L(d.x()) - a.x(), dy = L(d.y()) - a.y(), dz = L(d.z()) - a.z();
    const L m1 = cy * dz - cz * dy, m2 = cz * dx - cx * dz, m3 = cx * dy - cy * dx;
    const L det = bx * m1 + by * m2 + bz * m3;
    const L permanent = std::fabs(bx) * (std::fabs(cy * dz) + std::fabs(cz * dy)) +
                        std::fabs(by) * (std::fabs(cz * dx) + std::fabs(cx * dz)) +
                        std::fabs(bz) * (std::fabs(cx * dy) + std::fabs(cy * dx));
    if (std::fabs(det) > kCancellation * permanent) return det;
    int e = 0;
    const auto v = commonScale<12>(
        {a.x(), a.y(), a.z(), b.x(), b.y(), b.z(), c.x(), c.y(), c.z(), d.x(), d.y(), d.z()}, e);
    const BigInt ex = v[3] - v[0], ey = v[4] - v[1], ez = v[5] - v[2];
    const BigInt fx = v[6] - v[0], fy = v[7] - v[1], fz = v[8] - v[2];
    const BigInt gx = v[9] - v[0], gy = v[10] - v[1], gz = v[11] - v[2];
    const BigInt exact =
        ex * (fy * gz - fz * gy) + ey * (fz * gx - fx * gz) + ez * (fx * gy - fy * gx);
    return std::ldexp(exact.convert_to<long double>(), 3 * e);
}

long double orientationValue(const Vec2& a, const Vec2& b, const Vec2& c) {
    using L = long double;
    const L bx = L(b.x()) - a.x(), by = L(b.y()) - a.y();
    const L cx = L(c.x()) - a.x(), cy = L(c.y()) - a.y();
    const L det = bx * cy - by * cx;
    if (std::fabs(det) > kCancellation * (std::fabs(bx * cy) + std::fabs(by * cx))) return det;
    int e = 0;
    const auto v = commonScale<6>({a.x(), a.y(), b.x(), b.y(), c.x(), c.y()}, e);
    const BigInt exact = (v[2] - v[0]) * (v[5] - v[1]) - (v[3] - v[1]) * (v[4] - v[0]);
    return std::ldexp(exact.convert_to<long double>(), 2 * e);
}

namespace {
PrecisePoint along(const Vec3& p, const Vec3& q, long double dp, long double dq) {
    using L = long double;
    const L s = dp / (dp - dq);
    PrecisePoint out;
    for (int k = 0; k < 3; ++k) out[std::size_t(k)] = L(p[k]) + s * (L(q[k]) - L(p[k]));
    return out;
}
}  // namespace

PrecisePoint edgePlanePoint(const Vec3& p, const Vec3& q, const std::array<Vec3, 3>& t) {
    return along(p, q, orient3dValue(t[0], t[1], t[2], p), orient3dValue(t[0], t[1], t[2], q));
}

PrecisePoint edgeEdgePoint(const Vec3& p, const Vec3& q, const Vec3& r, const Vec3& s,
                           const std::array<Vec3, 3>& a, const std::array<Vec3, 3>& b) {
    // Through a plane the edge strictly crosses, else (coplanar) in a's projection.
    const int sp = orient3d(b[0], b[1], b[2], p), sq = orient3d(b[0], b[1], b[2], q);
    if (sp * sq < 0) return edgePlanePoint(p, q, b);
    const int sr = orient3d(a[0], a[1], a[2], r), ss = orient3d(a[0], a[1], a[2], s);
    if (sr * ss < 0) return edgePlanePoint(r, s, a);
    const Projection proj = chooseProjection(a);
    return along(p, q, orientationValue(proj(r), proj(s), proj(p)),
                 orientationValue(proj(r), proj(s), proj(q)));
}

}  // namespace shellforge::boolean_internal
