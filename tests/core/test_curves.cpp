// Tests of the parametric curves, their lengths and their discretization.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "geometry/curve.h"
#include "geometry/nurbs_basis.h"

using namespace shellforge;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTol = 1e-9;

// Central differences at many parameters, including near the ends (one-sided there).
void expectDerivativeMatches(const Curve& c, double relTol = 1e-6) {
    const double h = 1e-6;
    double scale = 0.0;
    for (int i = 0; i <= 50; ++i) scale = std::max(scale, c.derivative(i / 50.0).norm());
    const std::vector<double> breaks = c.breakPoints();
    for (int i = 0; i <= 200; ++i) {
        const double t = i / 200.0;
        const double a = std::max(0.0, t - h), b = std::min(1.0, t + h);
        // Across a break point the derivative jumps; difference quotients mean nothing there.
        if (std::any_of(breaks.begin(), breaks.end(), [&](double k) { return k > a && k < b; })) {
            continue;
        }
        const Vec3 fd = (c.point(b) - c.point(a)) / (b - a);
        const Vec3 d = c.derivative(std::clamp(0.5 * (a + b), 0.0, 1.0));
        EXPECT_LT((fd - d).norm(), relTol * scale) << "t = " << t;
    }
}

// Runs f and expects a GeometryError whose message contains `part`.
void expectGeometryError(const std::function<void()>& f, const std::string& part) {
    try {
        f();
        ADD_FAILURE() << "expected GeometryError containing '" << part << "'";
    } catch (const GeometryError& e) {
        EXPECT_NE(std::string(e.what()).find(part), std::string::npos)
            << "message: " << e.what() << "\nexpected to contain: " << part;
    }
}

std::unique_ptr<Curve> quarterCircleNurbs() {
    const double w = std::sqrt(2.0) / 2.0;
    return makeNurbsCurve(2, {Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)}, {1.0, w, 1.0},
                          {0, 0, 0, 1, 1, 1}, kTol);
}

std::vector<Vec3> circlePoints(int n, double sweepDeg) {
    std::vector<Vec3> p;
    for (int i = 0; i < n; ++i) {
        const double a = sweepDeg * kPi / 180.0 * i / (n - 1);
        p.emplace_back(std::cos(a), std::sin(a), 0.0);
    }
    return p;
}

}  // namespace

// --- Lines ------------------------------------------------------------------------------------

TEST(LineCurve, PointDerivativeLength) {
    auto c = makeLine(Vec3(1, 2, 3), Vec3(4, 6, 3), kTol);
    EXPECT_EQ(c->point(0), Vec3(1, 2, 3));
    EXPECT_EQ(c->point(1), Vec3(4, 6, 3));
    EXPECT_NEAR((c->point(0.5) - Vec3(2.5, 4, 3)).norm(), 0.0, 1e-15);
    EXPECT_NEAR(c->length(), 5.0, 1e-14);
    EXPECT_NEAR(c->length(0.2, 0.6), 2.0, 1e-14);
    EXPECT_EQ(c->point(-3.0), Vec3(1, 2, 3));  // clamped
    EXPECT_EQ(c->point(7.0), Vec3(4, 6, 3));
    expectDerivativeMatches(*c);
}

TEST(LineCurve, CoincidentEndsRejected) {
    expectGeometryError([] { makeLine(Vec3(1, 1, 1), Vec3(1, 1, 1 + 1e-12), kTol); }, "coincide");
}

// --- Arcs -------------------------------------------------------------------------------------

TEST(ArcCurve, ShortArcInPlaneOfPoints) {
    auto c = makeArc(Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 2, 0), std::nullopt, std::nullopt, kTol);
    EXPECT_NEAR(c->length(), kPi, 1e-12);
    EXPECT_NEAR((c->point(0.5) - Vec3(std::sqrt(2.0), std::sqrt(2.0), 0)).norm(), 0.0, 1e-14);
    EXPECT_NEAR((c->point(1) - Vec3(0, 2, 0)).norm(), 0.0, 1e-14);
    expectDerivativeMatches(*c);
    for (int i = 0; i <= 20; ++i) EXPECT_NEAR(c->point(i / 20.0).norm(), 2.0, 1e-14);
}

TEST(ArcCurve, NormalChoosesDirection) {
    // Clockwise seen from +z is counter-clockwise about -z: the long way, 270 degrees.
    auto c =
        makeArc(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, -1), std::nullopt, kTol);
    EXPECT_NEAR(c->length(), 1.5 * kPi, 1e-12);
    EXPECT_NEAR((c->point(1.0 / 3.0) - Vec3(0, -1, 0)).norm(), 0.0, 1e-14);
    expectDerivativeMatches(*c);
}

TEST(ArcCurve, SweepDegNinetyAndTwoSeventy) {
    auto a90 = makeArc(Vec3(1, 1, 1), Vec3(2, 1, 1), Vec3(1, 2, 1), Vec3(0, 0, 1), 90.0, kTol);
    EXPECT_NEAR(a90->length(), 0.5 * kPi, 1e-12);
    auto a270 = makeArc(Vec3(1, 1, 1), Vec3(2, 1, 1), Vec3(1, 0, 1), Vec3(0, 0, 1), 270.0, kTol);
    EXPECT_NEAR(a270->length(), 1.5 * kPi, 1e-12);
    EXPECT_NEAR((a270->point(1.0 / 3.0) - Vec3(1, 2, 1)).norm(), 0.0, 1e-14);
    EXPECT_NEAR((a270->point(1.0) - Vec3(1, 0, 1)).norm(), 0.0, 1e-14);
    // Without a normal, sweep 270 picks the long way round in the points' plane.
    auto longWay = makeArc(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), std::nullopt, 270.0, kTol);
    EXPECT_NEAR(longWay->length(), 1.5 * kPi, 1e-12);
    EXPECT_NEAR((longWay->point(0.5) - Vec3(-std::sqrt(0.5), -std::sqrt(0.5), 0)).norm(), 0.0,
                1e-14);
    // Base-class quadrature agrees with the exact override.
    EXPECT_NEAR(a270->Curve::length(0.0, 1.0), 1.5 * kPi, 1e-12);
    expectDerivativeMatches(*a270);
}

TEST(ArcCurve, HalfAndFullCircleNeedNormal) {
    auto half = makeArc(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 0, 1), 180.0, kTol);
    EXPECT_NEAR((half->point(0.5) - Vec3(0, 1, 0)).norm(), 0.0, 1e-14);
    EXPECT_NEAR(half->length(), kPi, 1e-12);
    auto full = makeArc(Vec3(0, 0, 0), Vec3(0, 3, 0), Vec3(0, 3, 0), Vec3(1, 0, 0), 360.0, kTol);
    EXPECT_NEAR(full->length(), 6.0 * kPi, 1e-12);
    EXPECT_NEAR((full->point(0.25) - Vec3(0, 0, 3)).norm(), 0.0, 1e-14);
    EXPECT_NEAR((full->point(1.0) - Vec3(0, 3, 0)).norm(), 0.0, 1e-14);
    // start == end with a normal but no sweep is a full circle too.
    auto full2 =
        makeArc(Vec3(0, 0, 0), Vec3(0, 3, 0), Vec3(0, 3, 0), Vec3(1, 0, 0), std::nullopt, kTol);
    EXPECT_NEAR(full2->length(), 6.0 * kPi, 1e-12);
    EXPECT_NEAR(full2->Curve::length(0.0, 1.0), 6.0 * kPi, 1e-11);
    expectDerivativeMatches(*full);
}

TEST(ArcCurve, Errors) {
    expectGeometryError(
        [] { makeArc(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1.2, 0), std::nullopt, {}, kTol); },
        "end point is at distance 1.2 from center but start is at 1");
    expectGeometryError(
        [] { makeArc(Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(0, 0, 0), std::nullopt, {}, kTol); },
        "coincides with the center");
    expectGeometryError(
        [] { makeArc(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(-1, 0, 0), std::nullopt, {}, kTol); },
        "`normal` and `sweep_deg`");
    expectGeometryError(
        [] { makeArc(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 0, 0), std::nullopt, {}, kTol); },
        "full circle");
    expectGeometryError(
        [] { makeArc(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 0), {}, kTol); },
        "non-zero");
    expectGeometryError(
        [] { makeArc(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 0, 1), {}, kTol); },
        "not perpendicular");
    expectGeometryError(
        [] { makeArc(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), 0.0, kTol); },
        "sweep_deg must be in (0, 360]");
    expectGeometryError(
        [] { makeArc(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), 400.0, kTol); },
        "sweep_deg must be in (0, 360]");
    // Sweep inconsistent with the end point: the message names where the arc would end.
    expectGeometryError(
        [] { makeArc(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), 180.0, kTol); },
        "with sweep_deg 180 the arc ends at (-1,");
}

// --- Polylines --------------------------------------------------------------------------------

TEST(PolylineCurve, ArcLengthParametrization) {
    auto c = makePolyline({Vec3(0, 0, 0), Vec3(3, 0, 0), Vec3(3, 4, 0), Vec3(3, 4, 1)}, kTol);
    EXPECT_NEAR(c->length(), 8.0, 1e-14);
    EXPECT_NEAR(c->Curve::length(0.0, 1.0), 8.0, 1e-12);  // quadrature split at corners
    const std::vector<double> breaks = c->breakPoints();
    ASSERT_EQ(breaks.size(), 2u);
    EXPECT_NEAR(breaks[0], 3.0 / 8.0, 1e-15);
    EXPECT_NEAR(breaks[1], 7.0 / 8.0, 1e-15);
    EXPECT_EQ(c->point(3.0 / 8.0), Vec3(3, 0, 0));
    EXPECT_NEAR((c->point(0.5) - Vec3(3, 1, 0)).norm(), 0.0, 1e-14);
    EXPECT_EQ(c->point(1.0), Vec3(3, 4, 1));
    for (int i = 0; i < 100; ++i) EXPECT_NEAR(c->derivative(i / 100.0 + 0.003).norm(), 8.0, 1e-12);
    EXPECT_NEAR(parameterAtLength(*c, 5.0), 5.0 / 8.0, 1e-12);
    expectDerivativeMatches(*c);
}

TEST(PolylineCurve, Errors) {
    expectGeometryError([] { makePolyline({Vec3(0, 0, 0)}, kTol); }, "at least 2 points");
    expectGeometryError(
        [] {
            makePolyline({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 0, 0)}, kTol);
        },
        "polyline points 1 and 2 coincide");
}

// --- Splines ----------------------------------------------------------------------------------

TEST(SplineCurve, TwoPointsIsALine) {
    auto c = makeSpline({Vec3(0, 0, 0), Vec3(2, 2, 1)}, kTol);
    EXPECT_NEAR((c->point(0.5) - Vec3(1, 1, 0.5)).norm(), 0.0, 1e-15);
    EXPECT_NEAR(c->length(), 3.0, 1e-13);
}

TEST(SplineCurve, InterpolatesPointsAndIsSmooth) {
    const std::vector<Vec3> p = {Vec3(0, 0, 0), Vec3(1, 2, 0), Vec3(1.5, 2.2, 0.5),
                                 Vec3(4, 0, 1), Vec3(6, 1, 1), Vec3(6.5, 3, 0)};
    auto c = makeSpline(p, kTol);
    // The points are hit in order: find each one on a fine sweep of t.
    double lastT = -1.0;
    for (const Vec3& q : p) {
        double best = 1e300, bestT = 0.0;
        for (int i = 0; i <= 20000; ++i) {
            const double d = (c->point(i / 20000.0) - q).norm();
            if (d < best) best = d, bestT = i / 20000.0;
        }
        EXPECT_LT(best, 1e-3);
        EXPECT_GT(bestT, lastT);
        lastT = bestT;
    }
    EXPECT_NEAR((c->point(0) - p.front()).norm(), 0.0, 1e-14);
    EXPECT_NEAR((c->point(1) - p.back()).norm(), 0.0, 1e-14);
    expectDerivativeMatches(*c);
    // C1 and C2 everywhere: second differences of the derivative stay bounded.
    for (int i = 1; i < 1000; ++i) {
        const double t = i / 1000.0, h = 1e-7;
        EXPECT_LT((c->derivative(t + h) - c->derivative(t - h)).norm(), 1e-4) << t;
    }
    // Natural end conditions: zero second derivative at both ends.
    const double h = 1e-5;
    EXPECT_LT((c->derivative(h) - c->derivative(0)).norm() / h, 1e-2 * c->derivative(0).norm());
    EXPECT_LT((c->derivative(1) - c->derivative(1 - h)).norm() / h, 1e-2 * c->derivative(1).norm());
}

// Foley-Nielson knots, written out independently of the implementation: chord lengths d_i
// stretched by 3/2 of the (capped) turning angles at both ends of each interval, each weighted
// by the neighbouring chord's share.
std::vector<double> expectedFoleyNielsonKnots(const std::vector<Vec3>& p) {
    const size_t m = p.size() - 1;
    auto d = [&](size_t i) { return (p[i + 1] - p[i]).norm(); };
    auto turn = [&](size_t i) {
        const Vec3 a = (p[i] - p[i - 1]).normalized(), b = (p[i + 1] - p[i]).normalized();
        return std::min(std::acos(std::clamp(a.dot(b), -1.0, 1.0)), kPi / 2);
    };
    std::vector<double> u{0.0};
    for (size_t i = 0; i < m; ++i) {
        double f = 1.0;
        if (i > 0) f += 1.5 * turn(i) * d(i - 1) / (d(i - 1) + d(i));
        if (i + 1 < m) f += 1.5 * turn(i + 1) * d(i + 1) / (d(i) + d(i + 1));
        u.push_back(u.back() + d(i) * f);
    }
    for (double& x : u) x /= u.back();
    return u;
}

TEST(SplineCurve, PassesThroughPointsAtFoleyNielsonKnots) {
    const std::vector<Vec3> p = {Vec3(0, 0, 0), Vec3(1, 2, 0),     Vec3(1.5, 2.2, 0.5),
                                 Vec3(4, 0, 1), Vec3(4.2, 0.1, 1), Vec3(6.5, 3, 0)};
    auto c = makeSpline(p, kTol);
    const auto u = expectedFoleyNielsonKnots(p);
    for (size_t i = 0; i < p.size(); ++i) {
        EXPECT_NEAR((c->point(u[i]) - p[i]).norm(), 0.0, 1e-12) << i;
    }
    // Sharp turn at a short interval: the knots differ markedly from chord length there.
    EXPECT_GT(std::abs(u[4] - u[3]) / ((p[4] - p[3]).norm() / 8.0), 1.2);
}

TEST(SplineCurve, FoleyNielsonKnotsFollowCircle) {
    // Unevenly spaced points on a unit circle (gaps up to 25 deg): the spline hugs the circle.
    std::vector<Vec3> p;
    for (double deg :
         {0.0, 10.0, 25.0, 45.0, 60.0, 80.0, 95.0, 120.0, 130.0, 150.0, 170.0, 180.0}) {
        p.emplace_back(std::cos(deg * kPi / 180), std::sin(deg * kPi / 180), 0.0);
    }
    auto c = makeSpline(p, kTol);
    double worst = 0.0;
    for (int i = 0; i <= 1000; ++i) {
        worst = std::max(worst, std::abs(c->point(i / 1000.0).norm() - 1));
    }
    EXPECT_LT(worst, 0.01);
    EXPECT_NEAR(c->length(), kPi, 0.01);
    // Equally spaced points: deviation far below the chord sagitta 1 - cos(11.25 deg) = 0.019.
    auto s = makeSpline(circlePoints(9, 180.0), kTol);
    worst = 0.0;
    for (int i = 0; i <= 1000; ++i) {
        worst = std::max(worst, std::abs(s->point(i / 1000.0).norm() - 1));
    }
    EXPECT_LT(worst, 0.012);
}

TEST(SplineCurve, CoincidentPointsRejected) {
    expectGeometryError(
        [] {
            makeSpline({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 0, 0), Vec3(2, 1, 0)}, kTol);
        },
        "spline points 1 and 2 coincide");
    expectGeometryError([] { makeSpline({Vec3(0, 0, 0)}, kTol); }, "at least 2 points");
}

// --- Bezier -----------------------------------------------------------------------------------

TEST(BezierCurve, EndsAndEndDerivatives) {
    const std::vector<Vec3> P = {Vec3(0, 0, 0), Vec3(1, 2, 0), Vec3(3, 3, 1), Vec3(4, 0, 2),
                                 Vec3(5, 1, 0)};
    auto c = makeBezier(P, kTol);
    const double n = 4.0;
    EXPECT_NEAR((c->point(0) - P[0]).norm(), 0.0, 1e-15);
    EXPECT_NEAR((c->point(1) - P[4]).norm(), 0.0, 1e-15);
    EXPECT_NEAR((c->derivative(0) - n * (P[1] - P[0])).norm(), 0.0, 1e-13);
    EXPECT_NEAR((c->derivative(1) - n * (P[4] - P[3])).norm(), 0.0, 1e-13);
    // Bernstein form at t = 0.3.
    const double t = 0.3, u = 0.7;
    const Vec3 bern = u * u * u * u * P[0] + 4 * u * u * u * t * P[1] + 6 * u * u * t * t * P[2] +
                      4 * u * t * t * t * P[3] + t * t * t * t * P[4];
    EXPECT_NEAR((c->point(t) - bern).norm(), 0.0, 1e-14);
    expectDerivativeMatches(*c);
    // Degree 1 is a line.
    auto line = makeBezier({Vec3(0, 0, 0), Vec3(0, 0, 2)}, kTol);
    EXPECT_NEAR(line->length(), 2.0, 1e-13);
}

TEST(BezierCurve, Errors) {
    expectGeometryError([] { makeBezier({Vec3(1, 1, 1)}, kTol); }, "at least 2 control points");
    expectGeometryError([] { makeBezier({Vec3(1, 1, 1), Vec3(1, 1, 1)}, kTol); }, "coincide");
}

// --- NURBS ------------------------------------------------------------------------------------

TEST(NurbsCurve, RationalQuarterCircleIsExact) {
    auto c = quarterCircleNurbs();
    for (int i = 0; i <= 100; ++i) EXPECT_NEAR(c->point(i / 100.0).norm(), 1.0, 1e-15);
    EXPECT_NEAR((c->point(0) - Vec3(1, 0, 0)).norm(), 0.0, 1e-15);
    EXPECT_NEAR((c->point(1) - Vec3(0, 1, 0)).norm(), 0.0, 1e-15);
    EXPECT_NEAR(c->length(), kPi / 2.0, 1e-9);
    EXPECT_NEAR(c->length(), kPi / 2.0, 1e-13);
    expectDerivativeMatches(*c);
    // The tangent is perpendicular to the radius everywhere.
    for (int i = 0; i <= 20; ++i) {
        const double t = i / 20.0;
        EXPECT_NEAR(c->point(t).dot(c->derivative(t)), 0.0, 1e-13);
    }
}

TEST(NurbsCurve, CubicWithInteriorKnotsAndScaledRange) {
    // Knot range [2, 6] maps onto [0, 1]; the curve is C2 at simple knots.
    const std::vector<Vec3> P = {Vec3(0, 0, 0), Vec3(1, 2, 0), Vec3(2, -1, 1),
                                 Vec3(3, 3, 0), Vec3(4, 0, 2), Vec3(5, 1, 0)};
    const std::vector<double> w = {1.0, 0.5, 2.0, 1.0, 0.8, 1.0};
    auto c = makeNurbsCurve(3, P, w, {2, 2, 2, 2, 3, 4.5, 6, 6, 6, 6}, kTol);
    EXPECT_NEAR((c->point(0) - P.front()).norm(), 0.0, 1e-14);
    EXPECT_NEAR((c->point(1) - P.back()).norm(), 0.0, 1e-14);
    EXPECT_TRUE(c->breakPoints().empty());
    expectDerivativeMatches(*c);
    // Length by quadrature agrees with a fine chord sum.
    double chords = 0.0;
    const int m = 200000;
    for (int i = 0; i < m; ++i)
        chords += (c->point((i + 1.0) / m) - c->point(double(i) / m)).norm();
    EXPECT_NEAR(c->length(), chords, 1e-8 * chords);
}

TEST(NurbsCurve, DegreeOneWithFullMultiplicityBreaks) {
    // Degree 1 is a polyline; its interior knots are break points.
    auto c = makeNurbsCurve(1, {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0)}, {1, 1, 1},
                            {0, 0, 0.25, 1, 1}, kTol);
    ASSERT_EQ(c->breakPoints().size(), 1u);
    EXPECT_DOUBLE_EQ(c->breakPoints()[0], 0.25);
    EXPECT_NEAR(c->length(), 2.0, 1e-13);
    EXPECT_NEAR((c->point(0.25) - Vec3(1, 0, 0)).norm(), 0.0, 1e-15);
    // A quadratic with a double knot is C0 there.
    auto q = makeNurbsCurve(
        2, {Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(2, 0, 0), Vec3(3, 1, 0), Vec3(4, 0, 0)},
        {1, 1, 1, 1, 1}, {0, 0, 0, 0.5, 0.5, 1, 1, 1}, kTol);
    ASSERT_EQ(q->breakPoints().size(), 1u);
    EXPECT_NEAR((q->point(0.5) - Vec3(2, 0, 0)).norm(), 0.0, 1e-15);
    expectDerivativeMatches(*q, 1e-5);
}

TEST(NurbsCurve, BezierKnotsReproduceBezierAnyDegree) {
    // Unit weights and knots 0^(p+1) 1^(p+1) give the Bezier curve of degree p; degree 17
    // exercises the heap fallback of both evaluators.
    for (int p : {1, 3, 5, 17}) {
        std::vector<Vec3> P;
        for (int i = 0; i <= p; ++i) P.emplace_back(i, std::sin(1.3 * i), 0.2 * i * i / (p + 1));
        std::vector<double> knots(size_t(p + 1), 0.0);
        knots.resize(size_t(2 * p + 2), 1.0);
        auto n = makeNurbsCurve(p, P, std::vector<double>(P.size(), 1.0), knots, kTol);
        auto b = makeBezier(P, kTol);
        for (int i = 0; i <= 50; ++i) {
            const double t = i / 50.0;
            EXPECT_NEAR((n->point(t) - b->point(t)).norm(), 0.0, 1e-12) << p << " " << t;
            EXPECT_NEAR((n->derivative(t) - b->derivative(t)).norm(), 0.0,
                        1e-10 * b->derivative(t).norm() + 1e-10)
                << p << " " << t;
        }
        EXPECT_NEAR(n->length(), b->length(), 1e-11 * b->length());
        expectDerivativeMatches(*n, 1e-5);
    }
}

TEST(NurbsCurve, Errors) {
    const std::vector<Vec3> P = {Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(2, 0, 0)};
    expectGeometryError(
        [&] {
            makeNurbsCurve(2, P, {1, 1, 1}, {0, 0, 0, 1, 1}, kTol);
        },
        "expected 6 knots");
    expectGeometryError(
        [&] {
            makeNurbsCurve(2, P, {1, 1, 1}, {0, 0, 1, 0.5, 1, 1}, kTol);
        },
        "knot 3 (0.5) is smaller than knot 2 (1)");
    expectGeometryError(
        [&] {
            makeNurbsCurve(2, P, {1, 1, 1}, {0, 0, 0, NAN, 1, 1}, kTol);
        },
        "not finite");
    expectGeometryError(
        [&] {
            makeNurbsCurve(2, P, {1, 1, 1}, {1, 1, 1, 1, 1, 1}, kTol);
        },
        "is empty");
    expectGeometryError(
        [&] {
            makeNurbsCurve(2, P, {1, 0, 1}, {0, 0, 0, 1, 1, 1}, kTol);
        },
        "weight 1 must be finite and > 0");
    expectGeometryError([&] { makeNurbsCurve(2, P, {1, 1}, {0, 0, 0, 1, 1, 1}, kTol); }, "weights");
    expectGeometryError(
        [&] {
            makeNurbsCurve(3, P, {1, 1, 1}, {0, 0, 0, 0, 1, 1, 1}, kTol);
        },
        "at least 4 control points");
    expectGeometryError(
        [&] {
            makeNurbsCurve(0, P, {1, 1, 1}, {0, 1, 2, 3}, kTol);
        },
        "degree must be at least 1");
}

// The textbook recursive definition of N_{i,p}(x) on [k_i, k_{i+1}) (0/0 taken as 0): the
// reference SpanBasis is checked against, written independently of it.
double coxDeBoor(int i, int p, const std::vector<double>& k, double x, int span) {
    if (p == 0) return i == span ? 1.0 : 0.0;
    double value = 0.0;
    if (k[i + p] > k[i]) value += (x - k[i]) / (k[i + p] - k[i]) * coxDeBoor(i, p - 1, k, x, span);
    if (k[i + p + 1] > k[i + 1])
        value += (k[i + p + 1] - x) / (k[i + p + 1] - k[i + 1]) * coxDeBoor(i + 1, p - 1, k, x, span);
    return value;
}

TEST(NurbsBasis, PartitionOfUnityAndDerivatives) {
    const std::vector<double> k = {0, 0, 0, 0, 0.2, 0.5, 0.5, 0.7, 1, 1, 1, 1};
    const int p = 3;  // 8 control points
    nurbs::validateKnots(p, 8, k, "test");
    const nurbs::SpanBasis basis(p, k);
    for (int i = 0; i <= 100; ++i) {
        const double x = i / 100.0;
        int span = -1;
        double N[4], dN[4];
        basis.evaluate(x, span, N, dN);
        ASSERT_EQ(span, nurbs::findSpan(p, k, x));
        ASSERT_LE(k[span], x);
        ASSERT_LT(k[span], k[span + 1]);
        if (x < 1.0) {
            ASSERT_LT(x, k[span + 1]);
        }
        double sum = 0.0, dsum = 0.0;
        for (int j = 0; j <= p; ++j) {
            EXPECT_GE(N[j], -1e-15);
            sum += N[j];
            dsum += dN[j];
        }
        EXPECT_NEAR(sum, 1.0, 1e-14);
        EXPECT_NEAR(dsum, 0.0, 1e-11);
        // Derivatives against central differences inside the span.
        const double h = 1e-6;
        const double a = std::max(k[span], x - h), b = std::min(k[span + 1], x + h);
        double Na[4], Nb[4];
        int spanA = span, spanB = span;
        basis.evaluate(a, spanA, Na, nullptr);
        basis.evaluate(b, spanB, Nb, nullptr);
        if (spanA != span || spanB != span) continue;  // at a knot: the neighbour span's pieces
        for (int j = 0; j <= p; ++j) EXPECT_NEAR((Nb[j] - Na[j]) / (b - a), dN[j], 2e-4);
    }
    EXPECT_EQ(nurbs::findSpan(p, k, 1.0), 7);
    EXPECT_EQ(nurbs::findSpan(p, k, 5.0), 7);
    EXPECT_EQ(nurbs::findSpan(p, k, -1.0), 3);
    EXPECT_EQ(nurbs::findSpan(p, k, 0.5), 6);
}

// SpanBasis against the recursive definition, for degrees 1 to 5 with interior
// knots of multiplicity 1 to the degree, at random points and at the knots themselves; a
// point outside the range is clamped into the end span, as findSpan places it.
TEST(NurbsBasis, SpanBasisAgreesWithRecursiveDefinition) {
    std::mt19937 random(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int p = 1; p <= 5; ++p) {
        std::vector<double> k(std::size_t(p + 1), -0.5);
        for (const double interior : {0.1, 0.35, 0.6})
            for (int m = 0; m < std::min(p, int(interior * 10) % 3 + 1); ++m) k.push_back(interior);
        k.insert(k.end(), std::size_t(p + 1), 2.0);
        const int controls = int(k.size()) - p - 1;
        nurbs::validateKnots(p, controls, k, "test");
        const nurbs::SpanBasis basis(p, k);
        std::vector<double> xs{-0.5, 0.1, 0.35, 0.6, 2.0, 3.0, -1.0};
        for (int i = 0; i < 200; ++i) xs.push_back(-0.5 + 2.5 * unit(random));
        for (const double x : xs) {
            double P[6], dP[6];
            int span = -1;
            basis.evaluate(x, span, P, dP);
            ASSERT_EQ(span, nurbs::findSpan(p, k, x)) << "degree " << p << " x " << x;
            const double clamped = std::clamp(x, k[span], k[span + 1]);
            const double h = 1e-6 * (k[span + 1] - k[span]);
            for (int j = 0; j <= p; ++j) {
                const int i = span - p + j;
                EXPECT_NEAR(P[j], coxDeBoor(i, p, k, clamped, span), 1e-13) << "degree " << p << " x " << x;
                // The slope by a central difference of this span's piece of the recursion (the
                // span fixed, so no jump at a knot).
                const double slope = (coxDeBoor(i, p, k, clamped + h, span) - coxDeBoor(i, p, k, clamped - h, span)) / (2 * h);
                EXPECT_NEAR(dP[j], slope, 1e-5 * (1.0 + std::abs(slope))) << "degree " << p << " x " << x;
            }
            double only[6];
            basis.evaluate(x, span, only, nullptr);
            for (int j = 0; j <= p; ++j) EXPECT_EQ(only[j], P[j]);
        }
    }
}

// --- Length inversion and discretization ------------------------------------------------------

TEST(CurveLength, ParameterAtLengthInvertsLength) {
    auto c = makeBezier({Vec3(0, 0, 0), Vec3(1, 3, 0), Vec3(4, -1, 0), Vec3(5, 2, 1)}, kTol);
    const double L = c->length();
    for (int i = 0; i <= 10; ++i) {
        const double s = L * i / 10.0;
        const double t = parameterAtLength(*c, s);
        EXPECT_NEAR(c->length(0, t), s, 1e-11 * L);
    }
    EXPECT_EQ(parameterAtLength(*c, -1.0), 0.0);
    EXPECT_EQ(parameterAtLength(*c, 2 * L), 1.0);
}

TEST(DiscretizeCurve, EqualArcLengthOnArc) {
    auto c = makeArc(Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, -2, 0), Vec3(0, 0, 1), 270.0, kTol);
    const auto t = discretizeCurve(*c, 12);
    ASSERT_EQ(t.size(), 13u);
    EXPECT_EQ(t.front(), 0.0);
    EXPECT_EQ(t.back(), 1.0);
    const double chord0 = (c->point(t[1]) - c->point(t[0])).norm();
    for (size_t i = 1; i < t.size(); ++i) {
        EXPECT_GT(t[i], t[i - 1]);
        EXPECT_NEAR(c->length(t[i - 1], t[i]), c->length() / 12, 1e-10);
        EXPECT_NEAR((c->point(t[i]) - c->point(t[i - 1])).norm(), chord0, 1e-10);
    }
}

TEST(DiscretizeCurve, EqualArcLengthOnSplineAndNurbs) {
    auto s = makeSpline({Vec3(0, 0, 0), Vec3(1, 3, 0), Vec3(2, 3.2, 1), Vec3(5, 0, 0)}, kTol);
    const double L = s->length();
    const auto t = discretizeCurve(*s, 37);
    ASSERT_EQ(t.size(), 38u);
    for (size_t i = 1; i < t.size(); ++i) {
        EXPECT_GT(t[i], t[i - 1]);
        EXPECT_NEAR(s->length(t[i - 1], t[i]), L / 37, 1e-10 * L);
    }
    auto q = quarterCircleNurbs();
    const auto u = discretizeCurve(*q, 9);
    for (size_t i = 1; i < u.size(); ++i) {
        const Vec3 a = q->point(u[i - 1]), b = q->point(u[i]);
        EXPECT_NEAR(std::acos(a.dot(b)), kPi / 18.0, 1e-9);
    }
}

TEST(DiscretizeCurve, GradingRatio) {
    auto c = makeSpline(circlePoints(7, 120.0), kTol);
    for (double grading : {0.2, 1.0 + 1e-9, 3.0, 40.0}) {
        const int n = 15;
        const auto t = discretizeCurve(*c, n, grading);
        ASSERT_EQ(t.size(), size_t(n + 1));
        EXPECT_EQ(t.front(), 0.0);
        EXPECT_EQ(t.back(), 1.0);
        std::vector<double> l;
        for (int i = 0; i < n; ++i) {
            ASSERT_LT(t[size_t(i)], t[size_t(i) + 1]);
            l.push_back(c->length(t[size_t(i)], t[size_t(i) + 1]));
        }
        EXPECT_NEAR(l.back() / l.front(), grading, 1e-6 * grading);
        const double q = std::pow(grading, 1.0 / (n - 1));
        for (int i = 1; i < n; ++i) EXPECT_NEAR(l[size_t(i)] / l[size_t(i) - 1], q, 1e-6);
    }
    // One segment ignores grading.
    EXPECT_EQ(discretizeCurve(*c, 1, 5.0), (std::vector<double>{0.0, 1.0}));
    // Two segments: lengths L/(1+g) and gL/(1+g).
    auto line = makeLine(Vec3(0, 0, 0), Vec3(4, 0, 0), kTol);
    EXPECT_NEAR(discretizeCurve(*line, 2, 3.0)[1], 0.25, 1e-12);
}

// Speed is bench_structured_mesh's business (no timed assertion here: a loaded or sanitized
// build is slower, not wrong); this checks the 10,000-segment result.
TEST(DiscretizeCurve, PolylineCornersAndManySegments) {
    auto c = makePolyline({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(3, 1, 0)}, kTol);
    const auto t = discretizeCurve(*c, 8);
    for (int i = 0; i <= 8; ++i) EXPECT_NEAR(t[size_t(i)], i / 8.0, 1e-12);

    std::vector<Vec3> p;
    for (int i = 0; i < 200; ++i) p.emplace_back(i, std::sin(0.3 * i), 0.1 * std::cos(0.7 * i));
    auto s = makeSpline(p, kTol);
    const auto u = discretizeCurve(*s, 10000, 2.0);
    ASSERT_EQ(u.size(), 10001u);
    for (size_t i = 1; i < u.size(); ++i) ASSERT_GT(u[i], u[i - 1]);
    const double first = s->length(u[0], u[1]), last = s->length(u[9999], u[10000]);
    EXPECT_NEAR(last / first, 2.0, 1e-6);
}

TEST(DiscretizeCurve, Errors) {
    auto c = makeLine(Vec3(0, 0, 0), Vec3(1, 0, 0), kTol);
    expectGeometryError([&] { discretizeCurve(*c, 0); }, "at least 1");
    expectGeometryError([&] { discretizeCurve(*c, 4, 0.0); }, "grading");
    expectGeometryError([&] { discretizeCurve(*c, 4, -2.0); }, "grading");
    expectGeometryError([&] { discretizeCurve(*c, 4, INFINITY); }, "grading");
    expectGeometryError([&] { discretizeCurve(*c, 4, NAN); }, "grading");
}
