// Primitives placed by clicks on the work plane: the clicked points give the entry a file or
// the typed dialog gives, and that entry passes the reader's checks and meshes.
#include <gtest/gtest.h>

#include <cmath>

#include "model/editable_document.h"
#include "model/primitive_placement.h"
#include "geometry/format.h"
#include "model/work_plane.h"

using namespace shellforge;

namespace {

// A point's distance from the surface's defining shape, per kind (0 on the surface).
double onCylinder(const SurfaceSpec& s, const Vec3& p) {
    const Vec3 d = p - s.center;
    return std::abs((d - d.dot(s.axis) * s.axis).norm() - s.radius);
}

}  // namespace

TEST(PrimitivePlacement, ACylinderIsItsCentreARimPointAndAHeightAlongTheNormal) {
    const WorkPlane plane{WorkPlaneOrientation::XY, 1.0, 0.5, std::nullopt};  // z = 1
    EXPECT_EQ(placementPointCount(SurfaceKind::Cylinder), 3);
    EXPECT_FALSE(placementPointIsHeight(SurfaceKind::Cylinder, 1));
    EXPECT_TRUE(placementPointIsHeight(SurfaceKind::Cylinder, 2));
    EXPECT_FALSE(placementPointIsHeight(SurfaceKind::Sphere, 2));
    // The height: a ray from the side at z = 7 nearest to the axis through (2, 3, 1).
    const Vec3 height = nearestOnLineToRay({2, 3, 1}, plane.normal(), {20, 3.5, 7}, {-1, 0, 0});
    EXPECT_TRUE(height.isApprox(Vec3(2, 3, 7))) << formatPoint(height);
    const SurfaceSpec s =
        placedPrimitive(SurfaceKind::Cylinder, plane, {{2, 3, 1}, {3.5, 5, 1}, height}, "column");
    EXPECT_EQ(s.kind, SurfaceKind::Cylinder);
    EXPECT_TRUE(s.center.isApprox(Vec3(2, 3, 1)));
    EXPECT_TRUE(s.axis.isApprox(Vec3::UnitZ()));
    EXPECT_NEAR(s.radius, 2.5, 1e-12);
    EXPECT_NEAR(s.height, 6.0, 1e-12);
    EXPECT_NEAR(onCylinder(s, {3.5, 5, 1}), 0.0, 1e-12);
    // Clicked below the plane: the axis turns, the height stays positive.
    const SurfaceSpec down =
        placedPrimitive(SurfaceKind::Cylinder, plane, {{2, 3, 1}, {3.5, 5, 1}, {2, 3, -3}}, "c");
    EXPECT_TRUE(down.axis.isApprox(-Vec3::UnitZ()));
    EXPECT_NEAR(down.height, 4.0, 1e-12);
    // A preview with the centre and rim only: height two radii.
    EXPECT_NEAR(placedPrimitive(SurfaceKind::Cylinder, plane, {{2, 3, 1}, {3.5, 5, 1}}, "c").height,
                5.0, 1e-12);
    // The placed entry is an ordinary surface: added as a file's would be, it meshes.
    EditableDocument doc{Model{}};
    doc.addSurface(s);
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    EXPECT_EQ(doc.evaluation()->surfaces[0].mesh.mesh().n_vertices(), std::size_t(32 * 11));
}

TEST(PrimitivePlacement, ConeSphereTorusAndPlaneTakeTheirSizesFromTheClicks) {
    const WorkPlane plane = workPlaneThroughPoints({0, 0, 0}, {0, 1, 0}, {0, 0, 1}, 1.0, 1e-9);
    ASSERT_TRUE(plane.normal().isApprox(Vec3::UnitX()));  // u = +y, v = +z
    const SurfaceSpec cone = placedPrimitive(SurfaceKind::Cone, plane,
                                             {{0, 0, 0}, {0, 2, 0}, {3, 0, 0}, {3, 0.5, 0}}, "cone");
    EXPECT_NEAR(cone.coneRadius[0], 2.0, 1e-12);
    EXPECT_NEAR(cone.coneRadius[1], 0.5, 1e-12);
    EXPECT_NEAR(cone.height, 3.0, 1e-12);
    EXPECT_TRUE(cone.axis.isApprox(Vec3::UnitX()));

    const SurfaceSpec sphere = placedPrimitive(SurfaceKind::Sphere, plane, {{0, 1, 1}, {0, 4, 5}}, "s");
    EXPECT_NEAR(sphere.radius, 5.0, 1e-12);

    // Torus: major radius 3 (the second click), minor 1 (the third, 1 beyond the circle).
    const SurfaceSpec torus =
        placedPrimitive(SurfaceKind::Torus, plane, {{0, 0, 0}, {0, 3, 0}, {0, 0, 4}}, "t");
    EXPECT_NEAR(torus.majorRadius, 3.0, 1e-12);
    EXPECT_NEAR(torus.minorRadius, 1.0, 1e-12);

    // Plane: two corners given in any order; the origin at the lowest corner, u x v along the
    // work plane's normal.
    const SurfaceSpec rect = placedPrimitive(SurfaceKind::Plane, plane, {{0, 4, 1}, {0, 1, 3}}, "p");
    EXPECT_TRUE(rect.origin.isApprox(Vec3(0, 1, 1))) << formatPoint(rect.origin);
    EXPECT_TRUE(rect.u.isApprox(Vec3(0, 3, 0)));
    EXPECT_TRUE(rect.v.isApprox(Vec3(0, 0, 2)));
    EXPECT_GT(rect.u.cross(rect.v).dot(plane.normal()), 0.0);

    EditableDocument doc{Model{}};
    for (const SurfaceSpec& s : {cone, sphere, torus, rect}) doc.addSurface(s);
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    EXPECT_EQ(doc.evaluation()->surfaces.size(), 4u);
    for (const SurfaceSpec& s : {cone, sphere, torus, rect})
        EXPECT_FALSE(primitiveOutline(s).empty()) << s.name;
}

TEST(PrimitivePlacement, ARimOnTheCentreIsRefusedByTheReadersCheckAndWrongCountsThrow) {
    const WorkPlane plane;
    const SurfaceSpec flat = placedPrimitive(SurfaceKind::Cylinder, plane, {{1, 1, 0}, {1, 1, 0}, {1, 1, 2}}, "c");
    EXPECT_EQ(flat.radius, 0.0);
    EditableDocument doc{Model{}};
    try {
        doc.addSurface(flat);
        FAIL() << "a radius 0 was accepted";
    } catch (const std::exception& e) {
        EXPECT_NE(std::string(e.what()).find("radius"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(doc.model().surfaces.empty());
    EXPECT_THROW(placedPrimitive(SurfaceKind::Sphere, plane, {}, "s"), GeometryError);
    EXPECT_THROW(placedPrimitive(SurfaceKind::Sphere, plane, {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, "s"),
                 GeometryError);
    EXPECT_THROW(placedPrimitive(SurfaceKind::Coons, plane, {{0, 0, 0}}, "s"), GeometryError);
}
