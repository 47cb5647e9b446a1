#include "ops/internal/boolean_pair.h"

#include <cmath>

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

Vec3 edgePlanePoint(const Vec3& p, const Vec3& q, const std::array<Vec3, 3>& t) {
    using L = long double;
    auto det = [&](const Vec3& x) {
        const L ax = L(t[1].x()) - t[0].x(), ay = L(t[1].y()) - t[0].y(),
                az = L(t[1].z()) - t[0].z();
        const L bx = L(t[2].x()) - t[0].x(), by = L(t[2].y()) - t[0].y(),
                bz = L(t[2].z()) - t[0].z();
        const L cx = L(x.x()) - t[0].x(), cy = L(x.y()) - t[0].y(), cz = L(x.z()) - t[0].z();
        return ax * (by * cz - bz * cy) + ay * (bz * cx - bx * cz) + az * (bx * cy - by * cx);
    };
    const L dp = det(p), dq = det(q);
    const L s = dp / (dp - dq);
    Vec3 out;
    for (int k = 0; k < 3; ++k) out[k] = double(L(p[k]) + s * (L(q[k]) - L(p[k])));
    return out;
}

Vec3 edgeEdgePoint(const Vec3& p, const Vec3& q, const Vec3& r, const Vec3& s) {
    using L = long double;
    L d1[3], d2[3], w[3];
    for (int k = 0; k < 3; ++k) {
        d1[k] = L(q[k]) - L(p[k]);
        d2[k] = L(s[k]) - L(r[k]);
        w[k] = L(r[k]) - L(p[k]);
    }
    auto cross = [](const L* x, const L* y, L* z) {
        z[0] = x[1] * y[2] - x[2] * y[1];
        z[1] = x[2] * y[0] - x[0] * y[2];
        z[2] = x[0] * y[1] - x[1] * y[0];
    };
    L n[3], wd2[3];
    cross(d1, d2, n);
    cross(w, d2, wd2);
    const L nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    const L t = (wd2[0] * n[0] + wd2[1] * n[1] + wd2[2] * n[2]) / nn;
    Vec3 out;
    for (int k = 0; k < 3; ++k) out[k] = double(L(p[k]) + t * d1[k]);
    return out;
}

}  // namespace shellforge::boolean_internal
