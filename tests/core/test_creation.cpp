// The core of the GUI's creation tools: the Coons loop found from four picked curves, the work
// plane, typed points, and curves added to a document with the CLI's validation.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>

#include "model/coons_loop.h"
#include "model/curve_construction.h"
#include "model/document.h"
#include "model/editable_document.h"
#include "model/work_plane.h"

using namespace shellforge;

namespace {

CurveSpec line(const std::string& name, const Vec3& a, const Vec3& b, int segments) {
    CurveSpec c;
    c.name = name;
    c.kind = CurveKind::Line;
    c.points = {a, b};
    c.segments = segments;
    return c;
}

// A 4 x 3 rectangle: bottom (4 seg), right (3), top (4), left (3), each as given.
Model rectangle(int topSegments = 4, double gap = 0.0) {
    Model m;
    m.curves = {line("bottom", {0, 0, 0}, {4, 0, 0}, 4), line("right", {4, 0, 0}, {4, 3, 0}, 3),
                line("top", {4, 3, 0}, {0, 3, 0}, topSegments),
                line("left", {0, 3, 0}, {0, gap, 0}, 3)};
    return m;
}

std::string messageOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const ModelError& e) {
        return e.what();
    }
    return "(no error)";
}

// The loop closes: consecutive sides meet end to end, taking `reversed` into account.
void expectClosedLoop(const Model& m, const CoonsLoop& loop) {
    auto ends = [&](std::size_t k) {
        const CurveSpec* c = m.findCurve(loop.curves[k]);
        return loop.reversed[k] ? std::make_pair(c->points[1], c->points[0])
                                : std::make_pair(c->points[0], c->points[1]);
    };
    for (std::size_t k = 0; k < 4; ++k)
        EXPECT_TRUE(ends(k).second.isApprox(ends((k + 1) % 4).first)) << k;
}

}  // namespace

TEST(CoonsLoop, ShuffledAndReversedCurvesAreOrderedIntoALoop) {
    Model m = rectangle();
    // "right" and "left" reversed in the model, picked in the order top, left, right, bottom.
    std::swap(m.curves[1].points[0], m.curves[1].points[1]);
    std::swap(m.curves[3].points[0], m.curves[3].points[1]);
    const CoonsLoop loop = orderCoonsLoop(m, {"top", "left", "right", "bottom"}, "m.json", "deck");
    EXPECT_EQ(loop.curves[0], "top");
    EXPECT_FALSE(loop.reversed[0]);
    // top ends at (0,3,0): "left", which (reversed in the model) starts at (0,0,0), runs backwards.
    EXPECT_EQ(loop.curves[1], "left");
    EXPECT_TRUE(loop.reversed[1]);
    EXPECT_EQ(loop.curves[2], "bottom");
    EXPECT_FALSE(loop.reversed[2]);
    EXPECT_EQ(loop.curves[3], "right");
    EXPECT_TRUE(loop.reversed[3]);  // reversed in the model too: runs (4,0,0) -> (4,3,0)
    expectClosedLoop(m, loop);
    // Every order of the four curves gives a closed loop with opposite sides opposite.
    std::array<std::string, 4> names{"bottom", "left", "right", "top"};
    int orders = 0;
    do {
        const CoonsLoop l = orderCoonsLoop(m, names, "m.json", "deck");
        expectClosedLoop(m, l);
        const bool bottomTopOpposite = (l.curves[0] == "bottom" && l.curves[2] == "top") ||
                                       (l.curves[0] == "top" && l.curves[2] == "bottom") ||
                                       (l.curves[1] == "bottom" && l.curves[3] == "top") ||
                                       (l.curves[1] == "top" && l.curves[3] == "bottom");
        EXPECT_TRUE(bottomTopOpposite);
        ++orders;
    } while (std::next_permutation(names.begin(), names.end()));
    EXPECT_EQ(orders, 24);
}

TEST(CoonsLoop, TheOrderedLoopMeshesAsTheCliMeshesIt) {
    Model m = rectangle();
    const CoonsLoop loop = orderCoonsLoop(m, {"left", "top", "bottom", "right"}, "m.json", "deck");
    SurfaceSpec s;
    s.name = "deck";
    s.kind = SurfaceKind::Coons;
    s.boundary = loop.curves;
    m.surfaces.push_back(checkedSurface(s, m, "m.json"));
    const Evaluation ev = evaluateModel(parseModel(writeModelJson(m), "m.json"));
    ASSERT_EQ(ev.surfaces.size(), 1u);
    EXPECT_EQ(ev.surfaces[0].mesh.mesh().n_vertices(), 5u * 4u);  // (4 + 1) x (3 + 1) grid nodes
}

TEST(CoonsLoop, AGapIsRefusedNamingTheCurveAndTheDistance) {
    const Model m = rectangle(4, 0.5);  // "left" stops 0.5 short of "bottom"'s start
    const std::string why = messageOf([&] {
        orderCoonsLoop(m, {"right", "bottom", "top", "left"}, "m.json", "deck");
    });
    EXPECT_NE(why.find("m.json: surfaces.deck.boundary: the curves do not close a loop"),
              std::string::npos)
        << why;
    EXPECT_NE(why.find("0.5"), std::string::npos) << why;
    EXPECT_NE(why.find("\"left\""), std::string::npos) << why;
}

TEST(CoonsLoop, MismatchedOppositeCountsAreExplainedWithBothCurvesAndCounts) {
    const Model m = rectangle(6);
    const std::string why = messageOf([&] {
        orderCoonsLoop(m, {"left", "top", "right", "bottom"}, "m.json", "deck");
    });
    EXPECT_NE(why.find("\"top\" (6 segments)"), std::string::npos) << why;
    EXPECT_NE(why.find("\"bottom\" (4 segments)"), std::string::npos) << why;
    EXPECT_NE(why.find("equal segment counts"), std::string::npos) << why;
}

TEST(CoonsLoop, ACurvePickedTwiceOrUndefinedIsRefused) {
    const Model m = rectangle();
    EXPECT_NE(messageOf([&] {
                  orderCoonsLoop(m, {"left", "top", "left", "bottom"}, "m.json", "deck");
              }).find("picked twice"),
              std::string::npos);
    EXPECT_EQ(messageOf([&] {
                  orderCoonsLoop(m, {"left", "top", "nope", "bottom"}, "m.json", "deck");
              }),
              "m.json: surfaces.deck.boundary[2]: curve \"nope\" is not defined");
}

TEST(CoonsLoop, EndsWithinTheToleranceMeet) {
    std::array<CoonsLoopCurve, 4> c{CoonsLoopCurve{"a", {0, 0, 0}, {1, 0, 0}, 2},
                                    CoonsLoopCurve{"c", {1, 1, 0}, {0, 1, 0}, 2},
                                    CoonsLoopCurve{"b", {1, 1e-7, 0}, {1, 1, 0}, 3},
                                    CoonsLoopCurve{"d", {0, 1, 0}, {0, 0, 0}, 3}};
    const CoonsLoop loop = orderCoonsLoop(c, 1e-6, "here");
    EXPECT_EQ(loop.curves, (std::array<std::string, 4>{"a", "b", "c", "d"}));
    EXPECT_NE(messageOf([&] {
                  orderCoonsLoop(c, 1e-8, "here");
              }).find("here: the curves do not close a loop"),
              std::string::npos);
}

TEST(AddCurve, ALineOfTwoEqualPointsIsRefusedWithTheClisMessageAndNothingChanges) {
    EditableDocument doc(rectangle());
    doc.setFileName("m.json");
    const Model before = doc.model();
    const std::string why = messageOf([&] { doc.addCurve(line("bad", {1, 1, 1}, {1, 1, 1}, 4)); });
    // The CLI's message for the same curve in a file.
    Model withBad = before;
    withBad.curves.push_back(line("bad", {1, 1, 1}, {1, 1, 1}, 4));
    EvaluateOptions options;
    options.fileName = "m.json";
    const std::string cli = messageOf([&] { evaluateModel(withBad, options); });
    EXPECT_EQ(why, cli);
    EXPECT_EQ(why.rfind("m.json: curves.bad: ", 0), 0u) << why;
    EXPECT_EQ(doc.model(), before);
    // A value the reader refuses, and a name in use.
    EXPECT_NE(messageOf([&] {
                  doc.addCurve(line("zero", {0, 0, 0}, {1, 0, 0}, 0));
              }).find("curves.zero.segments"),
              std::string::npos);
    EXPECT_NE(messageOf([&] {
                  doc.addCurve(line("top", {0, 0, 0}, {1, 0, 0}, 1));
              }).find("exists already"),
              std::string::npos);
    EXPECT_EQ(doc.model(), before);
    doc.addCurve(line("ok", {0, 0, 0}, {0, 0, 5}, 5));
    EXPECT_EQ(doc.model().curves.size(), before.curves.size() + 1);
    EXPECT_TRUE(doc.evaluate()) << doc.error();
    EXPECT_EQ(doc.evaluation()->curves.back().first, "ok");
}

TEST(WorkPlane, ClicksMeetThePlaneAndSnapToTheGrid) {
    WorkPlane plane{WorkPlaneOrientation::ZX, 2.0, 0.5, std::nullopt};
    EXPECT_TRUE(plane.normal().isApprox(Vec3::UnitY()));
    EXPECT_NEAR(plane.u().cross(plane.v()).dot(plane.normal()), 1.0, 1e-15);
    const auto hit = plane.intersect({0.3, -5, 0.8}, {0, 1, 0});
    ASSERT_TRUE(hit);
    EXPECT_TRUE(hit->isApprox(Vec3(0.3, 2, 0.8)));
    EXPECT_TRUE(plane.snapToGrid(*hit).isApprox(Vec3(0.5, 2, 1.0)));
    EXPECT_FALSE(plane.intersect({0, -5, 0}, {1, 0, 0}));   // parallel
    EXPECT_FALSE(plane.intersect({0, -5, 0}, {0, -1, 0}));  // away from it
    const auto lines = plane.gridLines({0.2, 7, 0.1}, 3);
    EXPECT_EQ(lines.size(), 14u);
    for (const auto& [a, b] : lines) {
        EXPECT_NEAR(a.y(), 2.0, 1e-12);
        EXPECT_NEAR((b - a).norm(), 3.0, 1e-12);
    }
}

TEST(WorkPlane, ThroughThreePointsHasItsOriginAtTheFirstAndUTowardTheSecond) {
    // A tilted plane: a = (1, 2, 3), b along (1, 1, 0), c above the line a-b.
    const Vec3 a(1, 2, 3), b(3, 4, 3), c(1, 2, 5);
    const WorkPlane plane = workPlaneThroughPoints(a, b, c, 0.25, 1e-9);
    ASSERT_TRUE(plane.frame);
    EXPECT_TRUE(plane.origin().isApprox(a));
    EXPECT_TRUE(plane.u().isApprox(Vec3(1, 1, 0).normalized()));
    EXPECT_NEAR(plane.u().cross(plane.v()).dot(plane.normal()), 1.0, 1e-15);
    // The normal is that of (b - a) x (c - a); the three points lie on the plane, c on its +v side.
    EXPECT_TRUE(plane.normal().isApprox((b - a).cross(c - a).normalized()));
    for (const Vec3& p : {a, b, c}) EXPECT_NEAR((p - plane.origin()).dot(plane.normal()), 0.0, 1e-12);
    EXPECT_GT((c - a).dot(plane.v()), 0.0);
    // Grid nodes are counted from the first point: a point near a + 2 spacing u + 1 spacing v
    // snaps to it, and a ray through a node meets the plane there.
    const Vec3 node = plane.at(0.5, 0.25);
    EXPECT_TRUE(node.isApprox(a + 0.5 * plane.u() + 0.25 * plane.v()));
    const Vec3 near = node + 0.06 * plane.u() - 0.05 * plane.v() + 0.3 * plane.normal();
    EXPECT_TRUE(plane.snapToGrid(near).isApprox(node));
    const auto hit = plane.intersect(node + 4.0 * plane.normal(), -plane.normal() + 0.1 * plane.u());
    ASSERT_TRUE(hit);
    EXPECT_NEAR((*hit - plane.origin()).dot(plane.normal()), 0.0, 1e-12);
    EXPECT_TRUE(hit->isApprox(node + 0.4 * plane.u()));
    for (const auto& [p, q] : plane.gridLines(node, 2)) {
        EXPECT_NEAR((p - a).dot(plane.normal()), 0.0, 1e-12);
        EXPECT_NEAR((q - a).dot(plane.normal()), 0.0, 1e-12);
    }
}

TEST(WorkPlane, ThroughThreePointsRefusesCollinearOrCoincidentPointsNamingThem) {
    const auto message = [](const Vec3& a, const Vec3& b, const Vec3& c) {
        try {
            workPlaneThroughPoints(a, b, c, 1.0, 1e-6);
        } catch (const GeometryError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    const std::string collinear = message({0, 0, 0}, {2, 0, 0}, {5, 1e-7, 0});
    EXPECT_NE(collinear.find("lie on one line"), std::string::npos) << collinear;
    EXPECT_NE(collinear.find("(5, 1e-07, 0)"), std::string::npos) << collinear;
    const std::string same = message({1, 1, 1}, {1, 1, 1}, {0, 0, 1});
    EXPECT_NE(same.find("the second point (1, 1, 1) is the first"), std::string::npos) << same;
    EXPECT_NE(message({0, 0, 0}, {1, 0, 0}, {0, NAN, 0}).find("not finite"), std::string::npos);
    // Just off the line by more than the tolerance: a plane.
    EXPECT_EQ(message({0, 0, 0}, {2, 0, 0}, {5, 1e-5, 0}), "no error");
}

TEST(WorkPlane, TypedPointsParseWithCommasOrBlanks) {
    EXPECT_TRUE(parsePoint("1, 2.5, -3")->isApprox(Vec3(1, 2.5, -3)));
    EXPECT_TRUE(parsePoint(" 1 2 3 ")->isApprox(Vec3(1, 2, 3)));
    EXPECT_FALSE(parsePoint("1, 2"));
    EXPECT_FALSE(parsePoint("1, 2, 3, 4"));
    EXPECT_FALSE(parsePoint("1, x, 3"));
    EXPECT_FALSE(parsePoint("1, 2, inf"));
}

TEST(WorkPlane, AnArcThroughThreePointsPassesThroughThemAndBuildsAsTheCliBuildsIt) {
    // A half-circle plus: from (1,0,0) through (0,1,0) to (0,-1,0) about the origin (270 deg).
    const CurveSpec arc = arcThroughThreePoints({1, 0, 0}, {0, 1, 0}, {0, -1, 0}, 1e-9);
    EXPECT_LT(arc.center.norm(), 1e-12);
    EXPECT_NEAR(*arc.sweepDeg, 270.0, 1e-9);
    Model m;
    CurveSpec named = arc;
    named.name = "a";
    named.segments = 12;
    m.curves.push_back(checkedCurve(named, "m.json"));
    const Evaluation ev = evaluateModel(parseModel(writeModelJson(m), "m.json"));
    const Curve& c = *ev.curves.at(0).second;
    EXPECT_LT((c.point(0.0) - Vec3(1, 0, 0)).norm(), 1e-9);
    EXPECT_LT((c.point(1.0) - Vec3(0, -1, 0)).norm(), 1e-9);
    EXPECT_LT((c.point(1.0 / 3.0) - Vec3(0, 1, 0)).norm(), 1e-9);  // a third of 270 deg: 90 deg
    EXPECT_THROW(arcThroughThreePoints({0, 0, 0}, {1, 1, 1}, {2, 2, 2}, 1e-9), GeometryError);
    EXPECT_THROW(arcThroughThreePoints({0, 0, 0}, {0, 0, 0}, {2, 2, 2}, 1e-9), GeometryError);
}

TEST(CurveConstruction, ClampedUniformKnotsGiveANurbsCurveThroughItsEndControlPoints) {
    EXPECT_EQ(clampedUniformKnots(4, 3), (std::vector<double>{0, 0, 0, 0, 1, 1, 1, 1}));
    EXPECT_EQ(clampedUniformKnots(5, 2),
              (std::vector<double>{0, 0, 0, 1.0 / 3.0, 2.0 / 3.0, 1, 1, 1}));
    EXPECT_THROW(clampedUniformKnots(3, 3), GeometryError);
    EXPECT_THROW(clampedUniformKnots(3, 0), GeometryError);
    CurveSpec c;
    c.name = "n";
    c.kind = CurveKind::Nurbs;
    c.degree = 3;
    c.control = {{0, 0, 0}, {1, 2, 0}, {2, -1, 0}, {3, 1, 0}, {4, 0, 1}, {5, 0, 0}};
    c.knots = clampedUniformKnots(int(c.control.size()), c.degree);
    c.segments = 10;
    Model m;
    m.curves.push_back(checkedCurve(c, "m.json"));
    const Evaluation ev = evaluateModel(parseModel(writeModelJson(m), "m.json"));
    EXPECT_LT((ev.curves[0].second->point(0.0) - c.control.front()).norm(), 1e-12);
    EXPECT_LT((ev.curves[0].second->point(1.0) - c.control.back()).norm(), 1e-12);
}
