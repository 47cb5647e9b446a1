#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "geometry/curve.h"
#include "geometry/surface.h"
#include "mesh/structured_mesh.h"
#include "mesh_invariants.h"

using namespace shellforge;
using shellforge::testing::expectValidMesh;

namespace {
constexpr double kTol = 1e-9;
}

TEST(StructuredMesh, PlaneCountsAndBoundary) {
    auto plane = makePlane(Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(0, 2, 0), kTol);
    const ShellMesh m = meshStructured(*plane, SideParameters::uniform(8, 4), kTol);
    EXPECT_EQ(m.mesh().n_vertices(), 9u * 5u);
    EXPECT_EQ(m.mesh().n_faces(), 64u);
    expectValidMesh(m, plane.get(), 1, 1);
    int boundary = 0;
    for (auto e : m.mesh().edges()) boundary += (m.edgeFlags(e) & EdgeOnBoundary) ? 1 : 0;
    EXPECT_EQ(boundary, 2 * 8 + 2 * 4);
    ASSERT_EQ(m.regions().size(), 1u);
    EXPECT_EQ(m.faceIndex().size(), 64u);
}

TEST(StructuredMesh, CylinderSeamIsWelded) {
    auto cyl = makeCylinder(Vec3(0, 0, -2), Vec3(0, 0, 1), 1.0, 4.0, std::nullopt, kTol);
    const ShellMesh m = meshStructured(*cyl, SideParameters::uniform(48, 24), kTol);
    // One column of vertices on the seam, not two.
    EXPECT_EQ(m.mesh().n_vertices(), 48u * 25u);
    EXPECT_EQ(m.mesh().n_faces(), 2u * 48u * 24u);
    expectValidMesh(m, cyl.get(), 0, 2);
    for (auto v : m.mesh().vertices()) {
        const Vec3 p = m.position(v);
        EXPECT_NEAR(std::hypot(p.x(), p.y()), 1.0, 1e-14);
    }
    // Seam edges are interior, not boundary.
    int boundary = 0;
    for (auto e : m.mesh().edges()) boundary += (m.edgeFlags(e) & EdgeOnBoundary) ? 1 : 0;
    EXPECT_EQ(boundary, 2 * 48);
    // Faces across the seam see continuous (u,v).
    for (auto f : m.mesh().faces()) {
        const auto uv = m.faceUv(f);
        for (int k = 1; k < 3; ++k) EXPECT_LT(std::abs(uv[k].x() - uv[0].x()), 0.5 / 48 * 2 + 1e-12);
    }
}

TEST(StructuredMesh, PartialCylinderIsOpen) {
    auto cyl = makeCylinder(Vec3(0, 0, 0), Vec3(0, 0, 1), 1.0, 1.0, std::array<double, 2>{0.0, 90.0}, kTol);
    const ShellMesh m = meshStructured(*cyl, SideParameters::uniform(8, 4), kTol);
    EXPECT_EQ(m.mesh().n_vertices(), 9u * 5u);
    expectValidMesh(m, cyl.get(), 1, 1);
}

TEST(StructuredMesh, SpherePolesHaveNoDegenerateTriangles) {
    auto ball = makeSphere(Vec3(1, 2, 3), Vec3(0, 0, 1), 2.0, kTol);
    const ShellMesh m = meshStructured(*ball, SideParameters::uniform(32, 16), kTol);
    // 32 x 15 interior ring vertices plus two poles.
    EXPECT_EQ(m.mesh().n_vertices(), 32u * 15u + 2u);
    // Quads touching a pole become single triangles.
    EXPECT_EQ(m.mesh().n_faces(), 2u * 32u * 14u + 2u * 32u);
    expectValidMesh(m, ball.get(), 2, 0, 0.2);
}

TEST(StructuredMesh, TorusIsClosedBothWays) {
    auto ring = makeTorus(Vec3(0, 0, 0), Vec3(0, 0, 1), 3.0, 0.5, kTol);
    const ShellMesh m = meshStructured(*ring, SideParameters::uniform(48, 16), kTol);
    EXPECT_EQ(m.mesh().n_vertices(), 48u * 16u);
    expectValidMesh(m, ring.get(), 0, 0);
}

TEST(StructuredMesh, ConeApexIsOneVertex) {
    auto cone = makeCone(Vec3(0, 0, 0), Vec3(0, 0, 1), 1.0, 0.0, 2.0, kTol);
    const ShellMesh m = meshStructured(*cone, SideParameters::uniform(32, 8), kTol);
    EXPECT_EQ(m.mesh().n_vertices(), 32u * 8u + 1u);
    // Apex triangles are slender with 32 segments around (alpha ~0.076) but never degenerate.
    expectValidMesh(m, cone.get(), 1, 1, 0.05);
}

TEST(StructuredMesh, CoonsReproducesGradedBoundaryNodes) {
    // Bottom graded, top uniform: the boundary nodes must be exactly the curves' nodes.
    auto bottom = makeLine(Vec3(0, 0, 0), Vec3(4, 0, 0), kTol);
    auto right = makeArc(Vec3(4, 1, 0), Vec3(4, 0, 0), Vec3(4, 2, 0), Vec3(0, 0, 1), 180.0, kTol);
    auto top = makeLine(Vec3(4, 2, 0), Vec3(0, 2, 0), kTol);
    auto left = makeLine(Vec3(0, 2, 0), Vec3(0, 0, 0), kTol);
    std::array<CoonsSide, 4> sides;
    auto coons = makeCoons({bottom.get(), right.get(), top.get(), left.get()}, {"b", "r", "t", "l"}, kTol, &sides);
    SideParameters p;
    p.bottom = discretizeCurve(*bottom, 8, 3.0);
    p.top = discretizeCurve(*top, 8);
    p.right = discretizeCurve(*right, 6);
    p.left = discretizeCurve(*left, 6);
    auto flip = [](std::vector<double> t) {
        for (double& x : t) x = 1.0 - x;
        std::reverse(t.begin(), t.end());
        return t;
    };
    ASSERT_FALSE(sides[0].reversed);
    ASSERT_TRUE(sides[2].reversed);
    ASSERT_TRUE(sides[3].reversed);
    p.top = flip(p.top);
    p.left = flip(p.left);
    const ShellMesh m = meshStructured(*coons, p, kTol);
    expectValidMesh(m, coons.get(), 1, 1);
    // Every bottom curve node is a mesh vertex.
    for (double t : discretizeCurve(*bottom, 8, 3.0)) {
        double nearest = 1e9;
        for (auto v : m.mesh().vertices()) nearest = std::min(nearest, (m.position(v) - bottom->point(t)).norm());
        EXPECT_LT(nearest, 1e-12);
    }
    for (double t : discretizeCurve(*right, 6)) {
        double nearest = 1e9;
        for (auto v : m.mesh().vertices()) nearest = std::min(nearest, (m.position(v) - right->point(t)).norm());
        EXPECT_LT(nearest, 1e-12);
    }
    // Every vertex lies on the surface at its own (u,v).
    for (auto v : m.mesh().vertices()) EXPECT_LT((coons->point(m.uv(v).x(), m.uv(v).y()) - m.position(v)).norm(), 1e-12);
}

TEST(StructuredMesh, ShorterDiagonalSplitsQuads) {
    // A sheared plane: each quad's short diagonal joins (i+1,j) and (i,j+1).
    auto plane = makePlane(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.8, 0.5, 0), kTol);
    const ShellMesh m = meshStructured(*plane, SideParameters::uniform(1, 1), kTol);
    ASSERT_EQ(m.mesh().n_faces(), 2u);
    bool hasShort = false;
    for (auto e : m.mesh().edges()) {
        if (m.mesh().is_boundary(e)) continue;
        const auto h = m.mesh().halfedge_handle(e, 0);
        const double length = (m.position(m.mesh().to_vertex_handle(h)) - m.position(m.mesh().from_vertex_handle(h))).norm();
        hasShort = std::abs(length - (Vec3(0.8, 0.5, 0) - Vec3(1, 0, 0)).norm()) < 1e-12;
    }
    EXPECT_TRUE(hasShort);
}

TEST(StructuredMesh, RejectsInconsistentSides) {
    auto plane = makePlane(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), kTol);
    SideParameters p = SideParameters::uniform(4, 4);
    p.top.pop_back();
    p.top.back() = 1.0;
    EXPECT_THROW(meshStructured(*plane, p, kTol), MeshingError);
    auto cyl = makeCylinder(Vec3(0, 0, 0), Vec3(0, 0, 1), 1.0, 1.0, std::nullopt, kTol);
    EXPECT_THROW(meshStructured(*cyl, SideParameters::uniform(2, 4), kTol), MeshingError);
}

// The FE export merges the two halves of a grid cell back into a quad: each split cell's two
// faces carry its index + 1 and share an edge; a pole's single triangles carry 0; a copy keeps
// the cells and a face added later has none.
TEST(StructuredMesh, FacesCarryTheirGridCell) {
    auto ball = makeSphere(Vec3(0, 0, 0), Vec3(0, 0, 1), 1.0, kTol);
    const int nu = 12, nv = 6;
    ShellMesh m = meshStructured(*ball, SideParameters::uniform(nu, nv), kTol);
    std::map<int, std::vector<TriMesh::FaceHandle>> byCell;
    int untagged = 0;
    for (auto f : m.mesh().faces()) {
        if (m.structuredCell(f) == 0)
            ++untagged;
        else
            byCell[m.structuredCell(f)].push_back(f);
    }
    EXPECT_EQ(untagged, 2 * nu);  // the pole rows
    EXPECT_EQ(byCell.size(), std::size_t(nu * (nv - 2)));
    for (const auto& [cell, faces] : byCell) {
        ASSERT_EQ(faces.size(), 2u);
        EXPECT_GT(cell, nu);  // row 0 is the bottom pole's
        EXPECT_LE(cell, nu * (nv - 1));
        bool adjacent = false;
        for (auto h : m.mesh().fh_range(faces[0])) adjacent |= m.mesh().opposite_face_handle(h) == faces[1];
        EXPECT_TRUE(adjacent) << "cell " << cell;
    }
    ShellMesh copy = m;
    for (auto f : m.mesh().faces()) ASSERT_EQ(copy.structuredCell(f), m.structuredCell(f));
    // A face added by an edit is no grid cell's.
    auto plane = makePlane(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), kTol);
    ShellMesh flat = meshStructured(*plane, SideParameters::uniform(2, 2), kTol);
    TriMesh& t = flat.mesh();
    TriMesh::HalfedgeHandle h;
    for (auto g : t.halfedges())
        if (t.is_boundary(g)) h = g;
    ASSERT_TRUE(h.is_valid());
    const auto f = t.add_face(t.from_vertex_handle(h), t.to_vertex_handle(h), t.add_vertex(toOm(Vec3(0.5, -1, 0))));
    ASSERT_TRUE(f.is_valid());
    EXPECT_EQ(flat.structuredCell(f), 0);
    EXPECT_NE(flat.structuredCell(t.face_handle(0)), 0);
}

TEST(StructuredMesh, SegmentsForASizeAreTheMiddleIsoLinesOverTheSize) {
    auto plane = makePlane(Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 1, 0), kTol);
    EXPECT_EQ(structuredSegmentsForSize(*plane, 0.25), (std::array<int, 2>{8, 4}));
    EXPECT_EQ(structuredSegmentsForSize(*plane, 0.3), (std::array<int, 2>{7, 3}));  // 6.67, 3.33 rounded
    // Larger than the surface: one segment; a closed direction keeps three.
    EXPECT_EQ(structuredSegmentsForSize(*plane, 10.0), (std::array<int, 2>{1, 1}));
    auto cylinder = makeCylinder(Vec3(0, 0, 0), Vec3(0, 0, 1), 0.1, 10.0, std::nullopt, kTol);
    EXPECT_EQ(structuredSegmentsForSize(*cylinder, 1.0), (std::array<int, 2>{3, 10}));
    // 2 pi r / size on the polyline of 256 pieces: 62.83 -> 63.
    EXPECT_EQ(structuredSegmentsForSize(*cylinder, 0.01)[0], 63);
    EXPECT_THROW(structuredSegmentsForSize(*plane, 0.0), MeshingError);
    EXPECT_THROW(structuredSegmentsForSize(*plane, std::nan("")), MeshingError);
}
