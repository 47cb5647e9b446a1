#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "geometry/stroke.h"

using namespace shellforge;

namespace {
// A circle of radius r drawn counter-clockwise from angle 0 to `sweep` in n steps.
std::vector<Vec2> arc(double r, double sweep, int n) {
    std::vector<Vec2> points;
    for (int i = 0; i <= n; ++i) {
        const double a = sweep * i / n;
        points.emplace_back(300 + r * std::cos(a), 200 + r * std::sin(a));
    }
    return points;
}
}  // namespace

TEST(Stroke, ClosureMeasuresTheGapAndTheLength) {
    const StrokeClosure square = strokeClosure({{0, 0}, {100, 0}, {100, 100}, {0, 100}, {0, 3}});
    EXPECT_DOUBLE_EQ(square.length, 397.0);
    EXPECT_DOUBLE_EQ(square.gap, 3.0);
    EXPECT_TRUE(square.closed);
    const StrokeClosure open = strokeClosure({{0, 0}, {30, 40}});
    EXPECT_DOUBLE_EQ(open.length, 50.0);
    EXPECT_DOUBLE_EQ(open.gap, 50.0);
    EXPECT_FALSE(open.closed);
}

// A hand-drawn ring closes within 15 pixels or a tenth of its length, whichever is larger.
TEST(Stroke, ARingIsClosedWithinFifteenPixelsOrATenthOfItsLength) {
    const double full = 2 * std::numbers::pi;
    EXPECT_TRUE(strokeClosure(arc(100, full, 64)).closed);
    // Small ring (length ~ 60 px): the 15 px floor decides.
    const StrokeClosure small = strokeClosure(arc(10, 0.8 * full, 32));  // gap ~ 11.8 px
    EXPECT_LT(small.gap, 15.0);
    EXPECT_TRUE(small.closed);
    EXPECT_FALSE(strokeClosure(arc(10, 0.6 * full, 32)).closed);  // gap ~ 19 px
    // Large ring (length ~ 1900 px): a tenth of the length, 190 px, decides.
    const StrokeClosure large = strokeClosure(arc(300, 0.92 * full, 128));
    EXPECT_GT(large.gap, 15.0);
    EXPECT_LT(large.gap, 0.1 * large.length);
    EXPECT_TRUE(large.closed);
    const StrokeClosure tooOpen = strokeClosure(arc(300, 0.85 * full, 128));
    EXPECT_GT(tooOpen.gap, 0.1 * tooOpen.length);
    EXPECT_FALSE(tooOpen.closed);
    // The limits are parameters.
    EXPECT_FALSE(strokeClosure(arc(10, 0.8 * full, 32), 5.0, 0.1).closed);
    EXPECT_TRUE(strokeClosure(arc(300, 0.85 * full, 128), 15.0, 0.3).closed);
}

TEST(Stroke, DroppingClosingPointsKeepsTheRingOpen) {
    std::vector<Vec3> ring = {{0, 0, 0}, {1, 0, 0},    {1, 1, 0},
                              {0, 1, 0}, {1e-5, 0, 0}, {0, 1e-6, 0}};
    dropClosingPoints(ring);
    ASSERT_EQ(ring.size(), 4u);
    EXPECT_EQ(ring.back(), Vec3(0, 1, 0));
    // A point 2e-3 of the first segment away from the start is a point of the ring.
    std::vector<Vec3> near = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 2e-3, 0}};
    dropClosingPoints(near);
    EXPECT_EQ(near.size(), 5u);
    // Never fewer than three points.
    std::vector<Vec3> tiny = {{0, 0, 0}, {1, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    dropClosingPoints(tiny);
    EXPECT_EQ(tiny.size(), 3u);
}

// --- conditioning -------------------------------------------------------------------------------

namespace {
constexpr double kPi = std::numbers::pi;

std::vector<Vec3> ring3(double r, int n, double start = 0.0, double sweep = 2.0 * kPi) {
    std::vector<Vec3> points;
    for (int i = 0; i < n; ++i) {
        const double a = start + sweep * i / n;
        points.emplace_back(r * std::cos(a), r * std::sin(a), 0.0);
    }
    return points;
}

// Whether the closed polyline crosses itself (proper crossings of non-adjacent segments).
bool selfCrossing(const std::vector<Vec3>& p) {
    const std::size_t n = p.size();
    auto cross = [](const Vec3& a, const Vec3& b, const Vec3& c) {
        return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    };
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 2; j < n; ++j) {
            if ((j + 1) % n == i) continue;
            const Vec3 &a = p[i], &b = p[(i + 1) % n], &c = p[j], &d = p[(j + 1) % n];
            if (cross(a, b, c) * cross(a, b, d) < 0 && cross(c, d, a) * cross(c, d, b) < 0)
                return true;
        }
    return false;
}

double maxRadiusError(const std::vector<Vec3>& p, double r) {
    double e = 0.0;
    for (const Vec3& q : p) e = std::max(e, std::abs(q.norm() - r));
    return e;
}
}  // namespace

TEST(StrokeConditioning, ResampleEvenlyGivesEqualPiecesAndKeepsOpenEnds) {
    const std::vector<Vec2> uneven{{0, 0}, {0.1, 0}, {0.15, 0}, {1, 0}, {1, 2}};
    const std::vector<Vec2> even = resampleEvenly(uneven, false, 0.25);
    ASSERT_EQ(even.size(), 13u);  // length 3 in 12 pieces
    EXPECT_EQ(even.front(), uneven.front());
    EXPECT_EQ(even.back(), uneven.back());
    for (std::size_t i = 0; i + 1 < even.size(); ++i)
        EXPECT_NEAR((even[i + 1] - even[i]).norm(), 0.25, 1e-12) << i;  // no corner on the way
    const std::vector<Vec3> ring = resampleEvenly(ring3(1.0, 7), true, 0.1);
    EXPECT_EQ(ring.size(), std::size_t(std::lround(7 * 2 * std::sin(kPi / 7) / 0.1)));
}

TEST(StrokeConditioning, AScriptedRingPassesUnchanged) {
    const std::vector<Vec3> ring = ring3(0.6, 48);
    EXPECT_TRUE(isEvenAndSmooth(ring));
    const ConditionedStroke c = conditionClosedStroke(ring, 0.1, 1e-9);
    EXPECT_FALSE(c.trimmedClose);
    EXPECT_FALSE(c.resampled);
    ASSERT_EQ(c.points.size(), ring.size());
    for (std::size_t i = 0; i < ring.size(); ++i) EXPECT_EQ(c.points[i], ring[i]);
}

TEST(StrokeConditioning, JitterAndUnevenSpacingAreSmoothedToTheSpacing) {
    std::vector<Vec3> hand;
    unsigned state = 7;
    auto noise = [&] {  // a small LCG: reproducible, in [-1, 1]
        state = state * 1103515245u + 12345u;
        return double((state >> 8) % 2001) / 1000.0 - 1.0;
    };
    for (double a = 0.0; a < 2.0 * kPi; a += 0.01 + 0.05 * (1.0 + noise()))
        hand.emplace_back(std::cos(a) + 0.02 * noise(), std::sin(a) + 0.02 * noise(), 0.0);
    EXPECT_FALSE(isEvenAndSmooth(hand));
    const ConditionedStroke c = conditionClosedStroke(hand, 0.1, 1e-9);
    EXPECT_TRUE(c.resampled);
    const std::vector<Vec3>& p = c.points;
    ASSERT_GE(p.size(), 60u);
    double shortest = 1e300, longest = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double l = (p[(i + 1) % p.size()] - p[i]).norm();
        shortest = std::min(shortest, l), longest = std::max(longest, l);
    }
    EXPECT_GT(shortest, 0.08);
    EXPECT_LT(longest, 0.12);
    EXPECT_LT(maxRadiusError(p, 1.0), 0.02);  // the jitter's own size, not more
}

TEST(StrokeConditioning, AnOvershootPastTheStartIsTrimmedNotRefused) {
    for (int steps = 1; steps <= 5; ++steps) {
        SCOPED_TRACE(steps);
        // One full turn and `steps` more, drawn just outside the start so the end crosses it.
        std::vector<Vec3> p = ring3(1.0, 64);
        for (int k = 0; k <= steps; ++k) {
            const double a = 2.0 * kPi * k / 64;
            p.emplace_back(1.01 * std::cos(a), 1.01 * std::sin(a) - 0.02, 0.0);
        }
        bool trimmed = false;
        const std::vector<Vec3> ring = trimClosingLoop(p, 0.5, 0.02, &trimmed);
        EXPECT_TRUE(trimmed);
        EXPECT_FALSE(selfCrossing(ring));
        EXPECT_LE(ring.size(), 66u);
        EXPECT_GE(ring.size(), 62u);
    }
}

TEST(StrokeConditioning, ASmallLoopAtTheCloseIsCutOff) {
    std::vector<Vec3> p = ring3(1.0, 64);
    // Back at the start, a curl of radius 0.05 outside the ring, crossing itself.
    for (int k = 0; k <= 12; ++k) {
        const double a = kPi + 2.4 * kPi * k / 12;
        p.emplace_back(1.05 + 0.05 * std::cos(a), 0.05 * std::sin(a) - 0.01, 0.0);
    }
    EXPECT_TRUE(selfCrossing(p));
    const ConditionedStroke c = conditionClosedStroke(p, 0.1, 1e-9);
    EXPECT_TRUE(c.trimmedClose);
    EXPECT_FALSE(selfCrossing(c.points));
    EXPECT_LT(maxRadiusError(c.points, 1.0), 0.03);
}

TEST(StrokeConditioning, OpenStrokeKeepsItsCornersAndStraightensStraightSides) {
    // A rectangle's silhouette drawn with jitter: up, across, down.
    std::vector<Vec2> hand;
    const std::vector<Vec2> corners{{0, 0}, {0, 1}, {2, 1}, {2, 0}};
    unsigned state = 3;
    auto noise = [&] {
        state = state * 1103515245u + 12345u;
        return double((state >> 8) % 2001) / 1000.0 - 1.0;
    };
    for (std::size_t k = 0; k + 1 < corners.size(); ++k)
        for (int i = 0; i < 30; ++i) {
            const double t = i / 30.0;
            hand.push_back(corners[k] * (1 - t) + corners[k + 1] * t +
                           (i == 0 ? Vec2(0, 0) : Vec2(0.01 * noise(), 0.01 * noise())));
        }
    hand.push_back(corners.back());
    std::vector<char> corner;
    bool smoothed = false;
    const std::vector<Vec2> out = conditionOpenStroke(hand, 0.1, 30.0, corner, &smoothed);
    EXPECT_TRUE(smoothed);
    // Three straight pieces: the ends and two corners, near where they were drawn.
    ASSERT_EQ(out.size(), 4u);
    EXPECT_EQ(corner, (std::vector<char>{0, 1, 1, 0}));
    for (std::size_t k = 0; k < 4; ++k) EXPECT_LT((out[k] - corners[k]).norm(), 0.05) << k;
    // A scripted profile (pieces of one segment) comes out as it went in.
    const std::vector<Vec2> scripted = conditionOpenStroke(corners, 0.1, 30.0, corner, &smoothed);
    EXPECT_FALSE(smoothed);
    EXPECT_EQ(scripted, corners);
}

TEST(Stroke, AnOvershootPastTheStartCountsAsClosed) {
    // A small ring (length ~380 px) that runs 60 px past its start: its end is 60 px away, more
    // than 15 px and a tenth of its length, but it passed through its start.
    const double full = 2.0 * std::numbers::pi;
    const StrokeClosure overshoot = strokeClosure(arc(60, full + 1.0, 70));
    EXPECT_TRUE(overshoot.closed);
    EXPECT_LT(overshoot.gap, 3.0);
    EXPECT_FALSE(strokeClosure(arc(60, 0.7 * full, 50)).closed);  // open: a gap of ~80 px
}
