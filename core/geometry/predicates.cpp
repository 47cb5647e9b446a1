// Exact geometric predicates: floating point with a proven error bound first, exact integer
// arithmetic on the doubles when the bound does not decide the sign.
#include "geometry/predicates.h"

#include <array>
#include <boost/multiprecision/cpp_int.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace shellforge {
namespace {

using BigInt = boost::multiprecision::cpp_int;

// Filter: evaluate the determinant in double precision together with a bound on its rounding
// error that is proportional to the "permanent" (the same expression with every term replaced
// by its absolute value). With u = 2^-53 and no underflow or overflow:
//   orientation: each difference is off by at most u relative, each product by 3u, the final
//     subtraction adds u of the result, so |error| <= (4u + O(u^2)) * permanent.
//   inCircle:    lifts are off by 4u, 2x2 minors by 4u of their permanent, the products with
//     the lifts by 9u, the two final additions by 2u: |error| <= (11u + O(u^2)) * permanent.
// The permanent itself is computed with rounding (a few u relative). The constants below keep a
// comfortable margin over both effects; a larger constant only sends a few more cases to the
// exact path, a smaller one than the truth would be a bug.
constexpr double kUnitRoundoff = 0x1p-53;
constexpr double kOrientationBound = 6.0 * kUnitRoundoff;
constexpr double kInCircleBound = 16.0 * kUnitRoundoff;
// orient3d: differences u, 2x2 minors 3u of their permanent, the products with the third
// column 5u, the two final additions 2u: |error| <= (7u + O(u^2)) * permanent.
constexpr double kOrient3dBound = 10.0 * kUnitRoundoff;

// The relative error model above fails when a product underflows (subnormal results lose
// relative precision) or overflows. Products are of degree 2 (orientation), 3 (orient3d) or 4
// (inCircle) in the coordinate differences, so keeping every nonzero difference within
// [2^-500, 2^500] (resp. [2^-300, 2^300], [2^-250, 2^250]) keeps every intermediate a normal
// double. Zero differences are
// harmless: they give exact zeros. Anything else (including NaN) goes to the exact path.
inline bool safeDifference(double d, double lo, double hi) {
    d = std::fabs(d);
    return d == 0.0 || (d >= lo && d <= hi);
}

// Converts doubles to integers sharing one power-of-two scale: x[i] = out[i] * 2^e for a common
// e. Integer arithmetic on the results is then exact arithmetic on the doubles, for any finite
// inputs (the integers grow with the exponent range, which only costs time in absurd cases).
template <std::size_t N>
std::array<BigInt, N> toCommonScale(const std::array<double, N>& x) {
    std::array<std::int64_t, N> mantissa{};
    std::array<int, N> exponent{};
    int minExponent = std::numeric_limits<int>::max();
    for (std::size_t i = 0; i < N; ++i) {
        if (!std::isfinite(x[i])) {
            throw std::domain_error("exact predicate called with a non-finite coordinate");
        }
        if (x[i] == 0.0) continue;
        int e = 0;
        const double fraction = std::frexp(x[i], &e);  // |fraction| in [0.5, 1)
        mantissa[i] = static_cast<std::int64_t>(std::ldexp(fraction, 53));  // exact: 53 bits
        exponent[i] = e - 53;
        minExponent = std::min(minExponent, exponent[i]);
    }
    std::array<BigInt, N> out;
    for (std::size_t i = 0; i < N; ++i) {
        if (mantissa[i] == 0) continue;
        BigInt m = mantissa[i] < 0 ? -mantissa[i] : mantissa[i];
        m <<= static_cast<unsigned>(exponent[i] - minExponent);
        out[i] = mantissa[i] < 0 ? BigInt(-m) : m;
    }
    return out;
}

inline int signOf(const BigInt& x) { return x.sign(); }

int orientationExact(const Vec2& a, const Vec2& b, const Vec2& c) {
    const auto v = toCommonScale<6>({a.x(), a.y(), b.x(), b.y(), c.x(), c.y()});
    const BigInt acx = v[0] - v[4], acy = v[1] - v[5];
    const BigInt bcx = v[2] - v[4], bcy = v[3] - v[5];
    return signOf(BigInt(acx * bcy - acy * bcx));
}

int inCircleExact(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
    const auto v = toCommonScale<8>({a.x(), a.y(), b.x(), b.y(), c.x(), c.y(), d.x(), d.y()});
    const BigInt adx = v[0] - v[6], ady = v[1] - v[7];
    const BigInt bdx = v[2] - v[6], bdy = v[3] - v[7];
    const BigInt cdx = v[4] - v[6], cdy = v[5] - v[7];
    const BigInt alift = adx * adx + ady * ady;
    const BigInt blift = bdx * bdx + bdy * bdy;
    const BigInt clift = cdx * cdx + cdy * cdy;
    const BigInt det = alift * (bdx * cdy - cdx * bdy) + blift * (cdx * ady - adx * cdy) +
                       clift * (adx * bdy - bdx * ady);
    return signOf(det);
}

int orient3dExact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    const auto v = toCommonScale<12>(
        {a.x(), a.y(), a.z(), b.x(), b.y(), b.z(), c.x(), c.y(), c.z(), d.x(), d.y(), d.z()});
    const BigInt bx = v[3] - v[0], by = v[4] - v[1], bz = v[5] - v[2];
    const BigInt cx = v[6] - v[0], cy = v[7] - v[1], cz = v[8] - v[2];
    const BigInt dx = v[9] - v[0], dy = v[10] - v[1], dz = v[11] - v[2];
    const BigInt det = bx * (cy * dz - cz * dy) + by * (cz * dx - cx * dz) + bz * (cx * dy - cy * dx);
    return signOf(det);
}

}  // namespace

int orientation(const Vec2& a, const Vec2& b, const Vec2& c) {
    const double acx = a.x() - c.x(), bcx = b.x() - c.x();
    const double acy = a.y() - c.y(), bcy = b.y() - c.y();
    constexpr double lo = 0x1p-500, hi = 0x1p500;
    if (safeDifference(acx, lo, hi) && safeDifference(bcx, lo, hi) && safeDifference(acy, lo, hi) &&
        safeDifference(bcy, lo, hi)) {
        const double left = acx * bcy, right = acy * bcx;
        const double det = left - right;
        const double bound = kOrientationBound * (std::fabs(left) + std::fabs(right));
        if (det > bound) return 1;
        if (-det > bound) return -1;
        // Without underflow a product is zero only when a factor is exactly zero.
        if (left == 0.0 && right == 0.0) return 0;
    }
    return orientationExact(a, b, c);
}

int inCircle(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
    const double adx = a.x() - d.x(), ady = a.y() - d.y();
    const double bdx = b.x() - d.x(), bdy = b.y() - d.y();
    const double cdx = c.x() - d.x(), cdy = c.y() - d.y();
    constexpr double lo = 0x1p-250, hi = 0x1p250;
    if (safeDifference(adx, lo, hi) && safeDifference(ady, lo, hi) && safeDifference(bdx, lo, hi) &&
        safeDifference(bdy, lo, hi) && safeDifference(cdx, lo, hi) && safeDifference(cdy, lo, hi)) {
        const double bc1 = bdx * cdy, bc2 = cdx * bdy;
        const double ca1 = cdx * ady, ca2 = adx * cdy;
        const double ab1 = adx * bdy, ab2 = bdx * ady;
        const double alift = adx * adx + ady * ady;
        const double blift = bdx * bdx + bdy * bdy;
        const double clift = cdx * cdx + cdy * cdy;
        const double det = alift * (bc1 - bc2) + blift * (ca1 - ca2) + clift * (ab1 - ab2);
        const double permanent = alift * (std::fabs(bc1) + std::fabs(bc2)) +
                                 blift * (std::fabs(ca1) + std::fabs(ca2)) +
                                 clift * (std::fabs(ab1) + std::fabs(ab2));
        const double bound = kInCircleBound * permanent;
        if (det > bound) return 1;
        if (-det > bound) return -1;
        // Every term has an exactly zero factor, so the exact determinant is zero too.
        if (permanent == 0.0) return 0;
    }
    return inCircleExact(a, b, c, d);
}

int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    const double bx = b.x() - a.x(), by = b.y() - a.y(), bz = b.z() - a.z();
    const double cx = c.x() - a.x(), cy = c.y() - a.y(), cz = c.z() - a.z();
    const double dx = d.x() - a.x(), dy = d.y() - a.y(), dz = d.z() - a.z();
    constexpr double lo = 0x1p-300, hi = 0x1p300;
    if (safeDifference(bx, lo, hi) && safeDifference(by, lo, hi) && safeDifference(bz, lo, hi) &&
        safeDifference(cx, lo, hi) && safeDifference(cy, lo, hi) && safeDifference(cz, lo, hi) &&
        safeDifference(dx, lo, hi) && safeDifference(dy, lo, hi) && safeDifference(dz, lo, hi)) {
        const double m1a = cy * dz, m1b = cz * dy;
        const double m2a = cz * dx, m2b = cx * dz;
        const double m3a = cx * dy, m3b = cy * dx;
        const double det = bx * (m1a - m1b) + by * (m2a - m2b) + bz * (m3a - m3b);
        const double permanent = std::fabs(bx) * (std::fabs(m1a) + std::fabs(m1b)) +
                                 std::fabs(by) * (std::fabs(m2a) + std::fabs(m2b)) +
                                 std::fabs(bz) * (std::fabs(m3a) + std::fabs(m3b));
        const double bound = kOrient3dBound * permanent;
        if (det > bound) return 1;
        if (-det > bound) return -1;
        if (permanent == 0.0) return 0;
    }
    return orient3dExact(a, b, c, d);
}

}  // namespace shellforge
