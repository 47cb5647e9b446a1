// The interactive faceted Boolean (ops/live_boolean.h): every apply() must give what
// booleanMeshes gives from scratch for the moved operand: the same triangles by source (which
// input triangle of which operand each came from), regions, curves, closedness, components and
// volume within 1e-12 relative, over random rigid motions, a drag in small steps, shared faces
// (welded points), an open shell, a non-manifold operand and failing motions.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <tuple>

#include "facet_shapes.h"
#include "ops/live_boolean.h"

namespace shellforge {
namespace {

using testing::box;
using testing::icosphere;
using testing::torus;
using testing::uvSphere;

RigidMotion motion(double angle, const Vec3& axis, const Vec3& shift) {
    RigidMotion m;
    m.rotation = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
    m.translation = shift;
    return m;
}

// Each directed edge once and its reverse once.
bool closedManifold(const FacetMesh& m) {
    std::map<std::pair<int, int>, int> directed;
    for (const auto& t : m.triangles)
        for (int k = 0; k < 3; ++k) ++directed[{t[std::size_t(k)], t[std::size_t((k + 1) % 3)]}];
    for (const auto& [e, n] : directed) {
        auto rev = directed.find({e.second, e.first});
        if (n != 1 || rev == directed.end() || rev->second != 1) return false;
    }
    return !m.triangles.empty();
}

std::map<std::pair<MeshSource, int>, int> bySource(const BooleanResult& r) {
    std::map<std::pair<MeshSource, int>, int> count;
    for (std::size_t t = 0; t < r.source.size(); ++t) ++count[{r.source[t], r.sourceTriangle[t]}];
    return count;
}

void expectSameAsFresh(LiveBoolean& live, BooleanOperation op, const RigidMotion& m) {
    const BooleanResult got = live.apply(op, m);
    const BooleanResult want = booleanMeshes(live.a(), movedMesh(live.b(), m), op);
    EXPECT_EQ(got.triangles, want.triangles);
    EXPECT_EQ(got.curves, want.curves);
    EXPECT_EQ(got.regionsA, want.regionsA);
    EXPECT_EQ(got.regionsB, want.regionsB);
    EXPECT_EQ(got.keptRegionsA, want.keptRegionsA);
    EXPECT_EQ(got.keptRegionsB, want.keptRegionsB);
    EXPECT_EQ(got.components, want.components);
    EXPECT_EQ(got.closed, want.closed);
    EXPECT_EQ(got.warnings, want.warnings);
    EXPECT_EQ(bySource(got), bySource(want));
    const double scale = std::max(std::abs(want.volume), want.area);
    EXPECT_LE(std::abs(got.volume - want.volume), 1e-12 * scale) << got.volume << " " << want.volume;
    EXPECT_LE(std::abs(got.area - want.area), 1e-12 * want.area);
    if (want.closed) {
        EXPECT_TRUE(closedManifold(got.mesh));
    }
}

TEST(LiveBoolean, RandomRigidMotionsGiveTheFreshResultForAllThreeOperations) {
    LiveBoolean live(icosphere(Vec3::Zero(), 1.0, 3), torus(Vec3::Zero(), 0.9, 0.3, 40, 16));
    std::mt19937 rng(14);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    int intersecting = 0;
    for (int step = 0; step < 8; ++step) {
        const RigidMotion m = motion(0.5 * unit(rng), Vec3(unit(rng), unit(rng), 1.0),
                                     0.3 * Vec3(unit(rng), unit(rng), unit(rng)));
        for (BooleanOperation op : {BooleanOperation::Union, BooleanOperation::Intersection,
                                    BooleanOperation::Difference}) {
            SCOPED_TRACE(step);
            expectSameAsFresh(live, op, m);
        }
        intersecting += live.apply(BooleanOperation::Union, m).curves > 0;
    }
    EXPECT_EQ(intersecting, 8);  // every placement cuts: the comparisons are not of trivial cases
}

TEST(LiveBoolean, ADragInSmallStepsGivesTheFreshUnionAtEveryStep) {
    const FacetMesh a = uvSphere(Vec3::Zero(), 1.0, 64, 32);
    LiveBoolean live(a, movedMesh(a, motion(0.5, Vec3(1, 2, 3), 0.3 * Vec3(1, 1, 1).normalized())));
    for (int k = 0; k <= 5; ++k) {
        SCOPED_TRACE(k);
        expectSameAsFresh(live, BooleanOperation::Union, motion(0.0, Vec3::UnitZ(), Vec3(1e-3 * k, 0, 0)));
    }
    const BooleanResult r = live.apply(BooleanOperation::Union, RigidMotion{});
    EXPECT_TRUE(r.closed);
    EXPECT_EQ(r.curves, 1);
}

TEST(LiveBoolean, CubesMovedOntoSharedFacesAndCoplanarCapsGiveTheFreshResult) {
    LiveBoolean live(box(Vec3::Zero(), Vec3::Ones()), box(Vec3::Zero(), Vec3::Ones()));
    // Face to face (b's points welded to a's), half over (coplanar caps), a corner on a face.
    for (const Vec3& shift : {Vec3(1, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0.25, 0.125),
                              Vec3(0, 0, 0), Vec3(1, 1, 0)}) {
        for (BooleanOperation op : {BooleanOperation::Union, BooleanOperation::Intersection,
                                    BooleanOperation::Difference}) {
            SCOPED_TRACE(shift.transpose());
            expectSameAsFresh(live, op, motion(0.0, Vec3::UnitZ(), shift));
        }
    }
    const BooleanResult faceToFace =
        live.apply(BooleanOperation::Union, motion(0.0, Vec3::UnitZ(), Vec3(1, 0, 0)));
    EXPECT_TRUE(faceToFace.closed);
    EXPECT_NEAR(faceToFace.volume, 2.0, 1e-14);
    EXPECT_EQ(faceToFace.components, 1);
}

TEST(LiveBoolean, AnOpenPlateMovedThroughASphereGivesTheFreshResult) {
    FacetMesh plate;
    plate.points = {{-2, -2, 0}, {2, -2, 0}, {2, 2, 0}, {-2, 2, 0}};
    plate.triangles = {{0, 1, 2}, {0, 2, 3}};
    LiveBoolean live(icosphere(Vec3::Zero(), 1.0, 3), plate);
    for (double z : {-0.5, 0.0, 0.3, 0.9}) {
        SCOPED_TRACE(z);
        for (BooleanOperation op : {BooleanOperation::Union, BooleanOperation::Intersection,
                                    BooleanOperation::Difference})
            expectSameAsFresh(live, op, motion(0.2, Vec3(1, 0, 0), Vec3(0, 0, z)));
    }
    const BooleanResult r =
        live.apply(BooleanOperation::Intersection, motion(0.0, Vec3::UnitZ(), Vec3(0, 0, 0.3)));
    EXPECT_EQ(r.regionsB, 2);  // the disk and the frame
    EXPECT_EQ(r.keptRegionsB, 1);
}

TEST(LiveBoolean, ANonManifoldOperandGivesTheFreshResult) {
    // Two cubes sharing an edge, welded into one mesh: that edge has four triangles.
    FacetMesh twin = box(Vec3::Zero(), Vec3::Ones());
    const FacetMesh second = box(Vec3(1, 1, 0), Vec3(2, 2, 1));
    std::map<std::tuple<double, double, double>, int> index;
    for (std::size_t i = 0; i < twin.points.size(); ++i)
        index[{twin.points[i].x(), twin.points[i].y(), twin.points[i].z()}] = int(i);
    std::vector<int> remap;
    for (const Vec3& p : second.points) {
        auto [it, added] = index.emplace(std::make_tuple(p.x(), p.y(), p.z()), int(twin.points.size()));
        if (added) twin.points.push_back(p);
        remap.push_back(it->second);
    }
    for (const auto& t : second.triangles)
        twin.triangles.push_back({remap[std::size_t(t[0])], remap[std::size_t(t[1])],
                                  remap[std::size_t(t[2])]});
    ASSERT_EQ(twin.points.size(), 14u);  // the shared edge's two points once
    LiveBoolean live(icosphere(Vec3(1, 1, 0.5), 0.6, 2), twin);
    for (const Vec3& shift : {Vec3(0, 0, 0), Vec3(0.1, -0.2, 0.05)})
        for (BooleanOperation op : {BooleanOperation::Union, BooleanOperation::Difference}) {
            SCOPED_TRACE(shift.transpose());
            expectSameAsFresh(live, op, motion(0.1, Vec3(1, 1, 1), shift));
        }
}

TEST(LiveBoolean, BadInputAndNonFiniteMotionsThrowAndLeaveItUsable) {
    FacetMesh bad = box(Vec3::Zero(), Vec3::Ones());
    bad.triangles[3][1] = 8;
    try {
        LiveBoolean live(box(Vec3::Zero(), Vec3::Ones()), bad, {"deck", "hull"});
        FAIL() << "no error";
    } catch (const BooleanError& e) {
        EXPECT_STREQ(e.what(), "mesh hull: triangle 3 uses point 8, out of range (the mesh has 8 points)");
    }
    FacetMesh nan = box(Vec3::Zero(), Vec3::Ones());
    nan.points[5].y() = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(LiveBoolean(nan, box(Vec3::Zero(), Vec3::Ones())), BooleanError);

    LiveBoolean live(icosphere(Vec3::Zero(), 1.0, 2), icosphere(Vec3::Zero(), 1.0, 2));
    RigidMotion broken = motion(0.0, Vec3::UnitZ(), Vec3(0.5, 0, 0));
    broken.translation.x() = std::numeric_limits<double>::infinity();
    EXPECT_THROW(live.apply(BooleanOperation::Union, broken), BooleanError);
    expectSameAsFresh(live, BooleanOperation::Union, motion(0.3, Vec3(0, 1, 0), Vec3(0.5, 0, 0)));
}

}  // namespace
}  // namespace shellforge
