#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "geometry/predicates.h"

namespace shellforge {
namespace {

TEST(Orient3d, SignFollowsTheRightHandNormal) {
    const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
    EXPECT_EQ(orient3d(a, b, c, Vec3(0.2, 0.3, 1.0)), 1);
    EXPECT_EQ(orient3d(a, b, c, Vec3(0.2, 0.3, -1e-300)), -1);
    EXPECT_EQ(orient3d(a, b, c, Vec3(5.0, -7.0, 0.0)), 0);
    // Swapping two points flips the sign.
    EXPECT_EQ(orient3d(b, a, c, Vec3(0.2, 0.3, 1.0)), -1);
}

// Points on the plane x + y + z = 1 with dyadic coordinates are exactly coplanar, while their
// floating-point determinant is a rounding residue; the next double off the plane must get the
// sign of the side it moved to, in every one of many random configurations.
TEST(Orient3d, ExactOnCoplanarPointsAndTheirNeighbours) {
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> pick(-(1 << 20), 1 << 20);
    auto onPlane = [&] {
        const double x = std::ldexp(pick(rng), -10), y = std::ldexp(pick(rng), -12);
        return Vec3(x, y, 1.0 - x - y);  // exact: all three fit in 53 bits
    };
    int wrongByFloat = 0;
    for (int i = 0; i < 2000; ++i) {
        const Vec3 a = onPlane(), b = onPlane(), c = onPlane(), d = onPlane();
        ASSERT_EQ(orient3d(a, b, c, d), 0) << i;
        const Vec3 n = (b - a).cross(c - a);
        if (n.z() == 0.0) continue;
        Vec3 up = d;
        up.z() = std::nextafter(d.z(), n.z() > 0 ? 1e300 : -1e300);  // towards the normal's side
        EXPECT_EQ(orient3d(a, b, c, up), 1) << i;
        Vec3 down = d;
        down.z() = std::nextafter(d.z(), n.z() > 0 ? -1e300 : 1e300);
        EXPECT_EQ(orient3d(a, b, c, down), -1) << i;
        const double naive = n.dot(up - a);
        if (!(naive > 0)) ++wrongByFloat;
    }
    // The test is only worth something if plain floating point gets many of them wrong.
    EXPECT_GT(wrongByFloat, 100);
}

TEST(Orient3d, HugeAndTinyCoordinatesGoToTheExactPath) {
    const Vec3 a(0, 0, 0), b(1e-310, 0, 0), c(0, 1e-310, 0);
    EXPECT_EQ(orient3d(a, b, c, Vec3(0, 0, 1e-310)), 1);
    EXPECT_EQ(orient3d(a, b, c, Vec3(0, 0, -1e-320)), -1);
    const Vec3 big(1e300, 0, 0);
    EXPECT_EQ(orient3d(a, big, Vec3(0, 1e300, 0), Vec3(0, 0, 1e300)), 1);
    EXPECT_THROW(orient3d(a, b, c, Vec3(0, 0, std::numeric_limits<double>::quiet_NaN())),
                 std::domain_error);
}

TEST(Orientation2d, CollinearDyadicPoints) {
    EXPECT_EQ(orientation(Vec2(0.5, 0.25), Vec2(1.5, 1.25), Vec2(3.0, 2.75)), 0);
    EXPECT_EQ(orientation(Vec2(0.5, 0.25), Vec2(1.5, 1.25), Vec2(3.0, std::nextafter(2.75, 9.0))), 1);
}

}  // namespace
}  // namespace shellforge
