// Faceted Booleans (ops/mesh_boolean.h): the stages (imprint, regions, classify) and the three
// operations on cubes, spheres, tori and prisms, with degenerate contacts (shared faces, edges,
// corners, coplanar caps, nearly coplanar faces), volume identities over random placements, an
// open shell, and a chain of twenty Booleans.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>
#include <set>
#include <tuple>

#include "facet_shapes.h"
#include "ops/mesh_boolean.h"

namespace shellforge {
namespace {

using testing::box;
using testing::cylinder;
using testing::icosphere;
using testing::torus;
using testing::transformed;

FacetMesh unitCube(const Vec3& lo = Vec3::Zero()) { return box(lo, lo + Vec3::Ones()); }

Eigen::Matrix3d rotation(double angle, const Vec3& axis) {
    return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

double alpha(const FacetMesh& m, const std::array<int, 3>& t) {
    const Vec3 &a = m.points[std::size_t(t[0])], &b = m.points[std::size_t(t[1])],
               &c = m.points[std::size_t(t[2])];
    const double l = (b - a).squaredNorm() + (c - b).squaredNorm() + (a - c).squaredNorm();
    return l > 0 ? 2.0 * std::sqrt(3.0) * (b - a).cross(c - a).norm() / l : 0.0;
}

// The invariants of every result: each directed edge once and its reverse once (closed,
// manifold, consistently oriented), no triangle with repeated or collinear points (zero area
// in double), no two points with the same coordinates (the merge is by index, so a duplicate
// would mean an unwelded seam).
void expectClosedManifold(const BooleanResult& r) {
    EXPECT_TRUE(r.closed);
    std::map<std::pair<int, int>, int> directed;
    int degenerate = 0;
    for (const auto& t : r.mesh.triangles) {
        for (int k = 0; k < 3; ++k) ++directed[{t[std::size_t(k)], t[std::size_t((k + 1) % 3)]}];
        const Vec3 &a = r.mesh.points[std::size_t(t[0])], &b = r.mesh.points[std::size_t(t[1])],
                   &c = r.mesh.points[std::size_t(t[2])];
        if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] ||
            (b - a).cross(c - a).squaredNorm() == 0.0)
            ++degenerate;
    }
    int bad = 0;
    for (const auto& [e, n] : directed) {
        auto rev = directed.find({e.second, e.first});
        if (n != 1 || rev == directed.end() || rev->second != 1) {
            if (++bad <= 4)
                ADD_FAILURE() << "edge " << r.mesh.points[std::size_t(e.first)].transpose()
                              << " -> " << r.mesh.points[std::size_t(e.second)].transpose()
                              << " used " << n << " times, reverse "
                              << (rev == directed.end() ? 0 : rev->second);
        }
    }
    EXPECT_EQ(bad, 0) << "directed edges used other than once each way";
    EXPECT_EQ(degenerate, 0);
    std::set<std::tuple<double, double, double>> coords;
    for (const Vec3& p : r.mesh.points) coords.emplace(p.x(), p.y(), p.z());
    EXPECT_EQ(coords.size(), r.mesh.points.size()) << "points with equal coordinates";
}

void expectIdentities(const FacetMesh& a, const FacetMesh& b, double tolerance = 1e-9) {
    const double va = meshVolume(a), vb = meshVolume(b);
    const BooleanResult u = booleanMeshes(a, b, BooleanOperation::Union);
    const BooleanResult i = booleanMeshes(a, b, BooleanOperation::Intersection);
    const BooleanResult d = booleanMeshes(a, b, BooleanOperation::Difference);
    const double scale = std::max(va, vb);
    EXPECT_NEAR(u.volume + i.volume, va + vb, tolerance * scale);
    EXPECT_NEAR(d.volume, va - i.volume, tolerance * scale);
    const char* names[] = {"union", "intersection", "difference"};
    const BooleanResult* results[] = {&u, &i, &d};
    for (int k = 0; k < 3; ++k) {
        SCOPED_TRACE(names[k]);
        if (!results[k]->mesh.triangles.empty()) expectClosedManifold(*results[k]);
    }
}

TEST(MeshBoolean, CubesSharingAFaceUniteIntoOneClosedBoxOfVolumeTwo) {
    const BooleanResult r =
        booleanMeshes(unitCube(), unitCube(Vec3(1, 0, 0)), BooleanOperation::Union);
    EXPECT_NEAR(r.volume, 2.0, 1e-12);
    EXPECT_NEAR(r.area, 10.0, 1e-12);  // the shared face is gone from both
    EXPECT_EQ(r.components, 1);
    expectClosedManifold(r);
    const BooleanResult i =
        booleanMeshes(unitCube(), unitCube(Vec3(1, 0, 0)), BooleanOperation::Intersection);
    EXPECT_TRUE(i.mesh.triangles.empty());
    ASSERT_EQ(i.warnings.size(), 1u);
    EXPECT_EQ(i.warnings[0], "the intersection of a and b is empty");
}

// Sharing an edge: the union is one mesh (the edge's points are shared by index) whose shared
// edge has four triangles, so it is not closed in the strict sense (non-manifold edge); joined
// only across manifold edges it is two components.
TEST(MeshBoolean, CubesSharingOnlyAnEdgeGiveTwoComponentsMeetingAtANonManifoldEdge) {
    const BooleanResult r =
        booleanMeshes(unitCube(), unitCube(Vec3(1, 1, 0)), BooleanOperation::Union);
    EXPECT_NEAR(r.volume, 2.0, 1e-12);
    EXPECT_NEAR(r.area, 12.0, 1e-12);
    EXPECT_EQ(r.components, 2);
    EXPECT_FALSE(r.closed);
    EXPECT_EQ(r.mesh.points.size(), 14u);  // 8 + 8 - the 2 shared corners
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_NE(r.warnings[0].find("the result is not closed although a and b are: 4 triangle edges"),
              std::string::npos)
        << r.warnings[0];
}

// Sharing a corner: every edge still has two triangles (closed), the corner point is shared.
TEST(MeshBoolean, CubesSharingOnlyACornerGiveTwoComponentsSharingAPoint) {
    const BooleanResult r =
        booleanMeshes(unitCube(), unitCube(Vec3(1, 1, 1)), BooleanOperation::Union);
    EXPECT_NEAR(r.volume, 2.0, 1e-12);
    EXPECT_EQ(r.components, 2);
    EXPECT_TRUE(r.closed);
    EXPECT_EQ(r.mesh.points.size(), 15u);
}

TEST(MeshBoolean, AMeshWithItselfGivesItselfOrNothing) {
    const FacetMesh a = unitCube();
    const BooleanResult u = booleanMeshes(a, a, BooleanOperation::Union);
    EXPECT_NEAR(u.volume, 1.0, 1e-15);
    EXPECT_NEAR(u.area, 6.0, 1e-15);
    EXPECT_EQ(u.triangles, 12);
    expectClosedManifold(u);
    const BooleanResult i = booleanMeshes(a, a, BooleanOperation::Intersection);
    EXPECT_NEAR(i.volume, 1.0, 1e-15);
    EXPECT_EQ(i.triangles, 12);
    expectClosedManifold(i);
    const BooleanResult d = booleanMeshes(a, a, BooleanOperation::Difference);
    EXPECT_TRUE(d.mesh.triangles.empty());
    ASSERT_EQ(d.warnings.size(), 1u);
    EXPECT_EQ(d.warnings[0], "the difference a - b is empty");
    // A sphere too: every face coincides with itself.
    const FacetMesh s = icosphere(Vec3::Zero(), 1.0, 2);
    const BooleanResult su = booleanMeshes(s, s, BooleanOperation::Union);
    EXPECT_EQ(su.triangles, int(s.triangles.size()));
    EXPECT_NEAR(su.volume, meshVolume(s), 1e-14);
}

TEST(MeshBoolean, CubesWithCoplanarCapsGiveExactVolumes) {
    const FacetMesh a = unitCube(), b = unitCube(Vec3(0.5, 0, 0));
    const BooleanResult u = booleanMeshes(a, b, BooleanOperation::Union);
    const BooleanResult i = booleanMeshes(a, b, BooleanOperation::Intersection);
    const BooleanResult d = booleanMeshes(a, b, BooleanOperation::Difference);
    EXPECT_NEAR(u.volume, 1.5, 1e-14);
    EXPECT_NEAR(i.volume, 0.5, 1e-14);
    EXPECT_NEAR(d.volume, 0.5, 1e-14);
    EXPECT_NEAR(u.area, 8.0, 1e-14);
    EXPECT_NEAR(i.area, 4.0, 1e-14);
    for (const BooleanResult* r : {&u, &i, &d}) expectClosedManifold(*r);
    // Shifted in two directions: caps and sides overlap in part.
    expectIdentities(a, unitCube(Vec3(0.5, 0.25, 0)));
    const BooleanResult u2 =
        booleanMeshes(a, unitCube(Vec3(0.5, 0.25, 0)), BooleanOperation::Union);
    EXPECT_NEAR(u2.volume, 2.0 - 0.375, 1e-14);
}

// Axis-aligned offsets on a quarter grid: faces coplanar, edges through vertices, edges crossing
// face diagonals exactly, vertices on faces and edges: every degenerate contact of two cubes.
TEST(MeshBoolean, CubesOffsetOnAQuarterGridKeepExactVolumes) {
    const double steps[] = {0.0, 0.25, 0.5, 1.0};
    for (double x : steps)
        for (double y : steps)
            for (double z : steps) {
                SCOPED_TRACE(::testing::Message() << x << " " << y << " " << z);
                const FacetMesh b = unitCube(Vec3(x, y, z));
                const double overlap = (1 - x) * (1 - y) * (1 - z);
                const BooleanResult u = booleanMeshes(unitCube(), b, BooleanOperation::Union);
                const BooleanResult i =
                    booleanMeshes(unitCube(), b, BooleanOperation::Intersection);
                const BooleanResult d = booleanMeshes(unitCube(), b, BooleanOperation::Difference);
                EXPECT_NEAR(u.volume, 2.0 - overlap, 1e-14);
                EXPECT_NEAR(i.volume, overlap, 1e-14);
                EXPECT_NEAR(d.volume, 1.0 - overlap, 1e-14);
                const bool touching = x == 1.0 || y == 1.0 || z == 1.0;
                if (!touching) {  // touching along a face, edge or corner: checked above
                    expectClosedManifold(u);
                    expectClosedManifold(i);
                    if (overlap < 1.0) expectClosedManifold(d);
                }
            }
}

// A cube balanced on an edge or a corner against another: vertices exactly on faces and edges.
TEST(MeshBoolean, ACubeTouchingAFaceWithACornerOrAnEdgeKeepsTheIdentities) {
    const FacetMesh a = unitCube();
    // Exact 90 degree turns keep coordinates exact; a pyramid-like contact is made by a
    // tetrahedron whose apex is on a's top face, then pushed 0.25 into it.
    FacetMesh tet;
    tet.points = {{0.5, 0.5, 1.0}, {0.0, 0.0, 2.0}, {1.0, 0.0, 2.0}, {0.5, 1.0, 2.0}};
    tet.triangles = {{0, 2, 1}, {0, 3, 2}, {0, 1, 3}, {1, 2, 3}};
    ASSERT_GT(meshVolume(tet), 0.0);
    expectIdentities(a, tet);
    const BooleanResult u = booleanMeshes(a, tet, BooleanOperation::Union);
    EXPECT_NEAR(u.volume, 1.0 + meshVolume(tet), 1e-14);
    EXPECT_EQ(u.components, 2);  // they share one point only
    for (Vec3& p : tet.points) p.z() -= 0.25;
    expectIdentities(a, tet);
    // An edge lying in a's top face, crossing it: the edge from (-0.5, 0.5, 1) to (1.5, 0.5, 1).
    FacetMesh wedge;
    wedge.points = {{-0.5, 0.5, 1.0}, {1.5, 0.5, 1.0},  {-0.5, 0.0, 1.5},
                    {1.5, 0.0, 1.5},  {-0.5, 1.0, 1.5}, {1.5, 1.0, 1.5}};
    wedge.triangles = {{0, 1, 3}, {0, 3, 2}, {0, 4, 5}, {0, 5, 1},
                       {2, 3, 5}, {2, 5, 4}, {0, 2, 4}, {1, 5, 3}};
    ASSERT_GT(meshVolume(wedge), 0.0);
    // Touching along a segment: the union is non-manifold there (four triangles on each piece
    // of the segment), the volumes still add up; the intersection is empty.
    const BooleanResult touching = booleanMeshes(a, wedge, BooleanOperation::Union);
    EXPECT_NEAR(touching.volume, 1.0 + meshVolume(wedge), 1e-14);
    EXPECT_FALSE(touching.closed);
    EXPECT_EQ(touching.components, 2);
    EXPECT_TRUE(booleanMeshes(a, wedge, BooleanOperation::Intersection).mesh.triangles.empty());
    const BooleanResult cut = booleanMeshes(a, wedge, BooleanOperation::Difference);
    EXPECT_NEAR(cut.volume, 1.0, 1e-14);
    expectClosedManifold(cut);
    for (Vec3& p : wedge.points) p.z() -= 0.2;
    expectIdentities(a, wedge);
}

TEST(MeshBoolean, NearlyCoplanarFacesKeepTheVolumeIdentities) {
    const FacetMesh a = unitCube();
    const Vec3 centre(1.0, 0.5, 0.5);
    for (double angle : {1e-3, 1e-9, 1e-13}) {
        SCOPED_TRACE(angle);
        // Rotated about the vertical axis: the caps stay exactly coplanar, the sides nearly.
        expectIdentities(a, transformed(unitCube(Vec3(0.5, 0, 0)), rotation(angle, Vec3::UnitZ()),
                                        centre, Vec3::Zero()));
        // Tilted: the caps are nearly coplanar too.
        expectIdentities(a, transformed(unitCube(Vec3(0.5, 0, 0)), rotation(angle, Vec3(1, 1, 0)),
                                        centre, Vec3::Zero()));
    }
}

TEST(MeshBoolean, RandomRigidPlacementsKeepTheVolumeIdentities) {
    const FacetMesh sphere = icosphere(Vec3::Zero(), 1.0, 4);  // 5120 triangles
    const FacetMesh others[] = {icosphere(Vec3::Zero(), 0.8, 4),
                                torus(Vec3::Zero(), 0.8, 0.3, 48, 24),
                                box(Vec3(-0.6, -0.6, -0.6), Vec3(0.6, 0.6, 0.6))};
    std::mt19937 rng(20261217);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int placement = 0; placement < 20; ++placement) {
        SCOPED_TRACE(placement);
        const Vec3 axis(unit(rng), unit(rng), unit(rng));
        const double angle = 3.0 * unit(rng);
        const Vec3 shift = 0.7 * Vec3(unit(rng), unit(rng), unit(rng));
        const FacetMesh b =
            transformed(others[placement % 3], rotation(angle, axis), Vec3::Zero(), shift);
        expectIdentities(sphere, b);
    }
}

TEST(MeshBoolean, AnOpenPlateCuttingASphereSplitsItIntoTwoRegions) {
    FacetMesh plate;
    plate.points = {{-2, -2, 0.3}, {2, -2, 0.3}, {2, 2, 0.3}, {-2, 2, 0.3}};
    plate.triangles = {{0, 1, 2}, {0, 2, 3}};
    const FacetMesh sphere = icosphere(Vec3::Zero(), 1.0, 3);
    const ImprintedPair imprint = imprintMeshes(plate, sphere);
    EXPECT_EQ(imprint.curveCount, 1);
    EXPECT_GT(imprint.curveEdges.size(), 20u);
    const MeshRegions plateRegions = findRegions(imprint.a, imprint.curveEdges);
    const MeshRegions sphereRegions = findRegions(imprint.b, imprint.curveEdges);
    EXPECT_EQ(sphereRegions.regionCount, 2);
    ASSERT_EQ(plateRegions.regionCount, 2);  // the disk and the frame around it
    const auto sides = classifyRegions(imprint.a, plateRegions, imprint.coincidentA, sphere);
    std::multiset<RegionSide> got(sides.begin(), sides.end());
    EXPECT_EQ(got, (std::multiset<RegionSide>{RegionSide::Inside, RegionSide::Outside}));
    // The disk's area is that of the sphere's polygonal section: less than pi (1 - 0.3^2).
    double inside = 0.0;
    for (std::size_t t = 0; t < imprint.a.triangles.size(); ++t)
        if (sides[std::size_t(plateRegions.regionOfTriangle[t])] == RegionSide::Inside) {
            FacetMesh one{imprint.a.points, {imprint.a.triangles[t]}};
            inside += meshArea(one);
        }
    EXPECT_LT(inside, M_PI * (1 - 0.09));
    EXPECT_GT(inside, 0.95 * M_PI * (1 - 0.09));
    // The sphere's regions: the cap above the plate is smaller.
    std::vector<double> area(2, 0.0);
    for (std::size_t t = 0; t < imprint.b.triangles.size(); ++t) {
        FacetMesh one{imprint.b.points, {imprint.b.triangles[t]}};
        area[std::size_t(sphereRegions.regionOfTriangle[t])] += meshArea(one);
    }
    EXPECT_NEAR(std::min(area[0], area[1]) / (area[0] + area[1]), 0.35, 0.01);  // (1 - 0.3) / 2
    // Boolean with the open plate: the part of the plate inside the sphere.
    const BooleanResult r = booleanMeshes(plate, sphere, BooleanOperation::Intersection);
    EXPECT_GT(r.keptRegionsA, 0);
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_EQ(
        r.warnings[0],
        "mesh a is not closed: inside and outside of b's regions come from a fractional winding "
        "number");
}

TEST(MeshBoolean, TwentyDrilledHolesKeepAClosedManifoldPlateOfTheRightVolume) {
    const double w = 10.0, d = 4.0, h = 1.0;
    FacetMesh plate = box(Vec3::Zero(), Vec3(w, d, h));
    const int segments = 16;
    const double r = 0.3;
    const double prism = 0.5 * segments * r * r * std::sin(2.0 * M_PI / segments);
    double minAlpha = 1.0;
    int newFaces = 0, worseThanSource = 0;  // over the twenty Booleans
    for (int k = 0; k < 20; ++k) {
        SCOPED_TRACE(k);
        const Vec3 centre(0.5 + (k % 10), 1.0 + 2.0 * (k / 10) + 0.05 * (k % 3), -0.5);
        const FacetMesh drill = cylinder(centre, r, h + 1.0, segments, 0.1 * k);
        const BooleanResult res = booleanMeshes(plate, drill, BooleanOperation::Difference);
        expectClosedManifold(res);
        const double expected = w * d * h - (k + 1) * prism * h;
        EXPECT_NEAR(res.volume, expected, 1e-9 * expected);
        for (std::size_t t = 0; t < res.mesh.triangles.size(); ++t) {
            const double q = alpha(res.mesh, res.mesh.triangles[t]);
            const FacetMesh& in = res.source[t] == MeshSource::A ? plate : drill;
            const double before = alpha(in, in.triangles[std::size_t(res.sourceTriangle[t])]);
            minAlpha = std::min(minAlpha, q);
            newFaces += q != before;
            worseThanSource += q < std::min(0.05, before) - 1e-12;
        }
        // Issue 14's floor: no triangle below alpha 0.05 that was not in the input, unless its
        // patch boundary forces it (a corner too sharp, a boundary edge below rounding): none
        // is forced on this plate.
        EXPECT_EQ(res.quality.forcedBelowFloor, 0);
        EXPECT_EQ(res.quality.belowFloor, 0);
        EXPECT_EQ(res.quality.patchesKept, 0);
        EXPECT_GE(res.quality.minAlphaAfter, 0.05);
        std::printf("  drill %d: %zu triangles, %d patches (%d re-meshed, %d kept), %d steiner, min alpha %.3g -> %.3g, %d below 0.05 (%d forced), %.3f s of %.3f s\n",
                    k, res.mesh.triangles.size(), res.quality.patches, res.quality.patchesRemeshed,
                    res.quality.patchesKept, res.quality.steinerPoints, res.quality.minAlphaBefore,
                    res.quality.minAlphaAfter, res.quality.belowFloor, res.quality.forcedBelowFloor,
                    res.times.quality, res.times.total);
        std::fflush(stdout);
        plate = res.mesh;
    }
    int below005 = 0, below001 = 0;
    const std::array<int, 3>* worst = nullptr;
    for (const auto& t : plate.triangles) {
        const double q = alpha(plate, t);
        below005 += q < 0.05;
        below001 += q < 0.01;
        if (q == minAlpha) worst = &t;
    }
    std::printf(
        "twenty holes: %zu triangles, min alpha %.3g, %d below 0.05, %d below 0.01; over the 20 "
        "Booleans "
        "%d new faces, %d of them below both 0.05 and their input face's alpha\n",
        plate.triangles.size(), minAlpha, below005, below001, newFaces, worseThanSource);
    if (worst)
        for (int v : *worst)
            std::printf("  worst corner %s\n",
                        ::testing::PrintToString(plate.points[std::size_t(v)].transpose()).c_str());
    EXPECT_EQ(worseThanSource, 0);
    EXPECT_GE(minAlpha, 0.05);
    EXPECT_EQ(below005, 0);
}

TEST(MeshBoolean, DisjointMeshesUniteIntoTwoComponentsAndDoNotIntersect) {
    const FacetMesh a = unitCube(), b = icosphere(Vec3(3, 0, 0), 1.0, 2);
    const BooleanResult u = booleanMeshes(a, b, BooleanOperation::Union);
    EXPECT_EQ(u.components, 2);
    EXPECT_NEAR(u.volume, 1.0 + meshVolume(b), 1e-12);
    expectClosedManifold(u);
    const BooleanResult i = booleanMeshes(a, b, BooleanOperation::Intersection);
    EXPECT_TRUE(i.mesh.triangles.empty());
    ASSERT_EQ(i.warnings.size(), 1u);
    EXPECT_EQ(i.warnings[0], "the intersection of a and b is empty");
    const BooleanResult d = booleanMeshes(a, b, BooleanOperation::Difference);
    EXPECT_NEAR(d.volume, 1.0, 1e-15);
    // b inside a: the difference is a with a cavity (two components, one inside out).
    const BooleanResult cavity =
        booleanMeshes(box(Vec3(-2, -2, -2), Vec3(2, 2, 2)), icosphere(Vec3::Zero(), 1.0, 2),
                      BooleanOperation::Difference);
    EXPECT_EQ(cavity.components, 2);
    EXPECT_NEAR(cavity.volume, 64.0 - meshVolume(icosphere(Vec3::Zero(), 1.0, 2)), 1e-12);
}

TEST(MeshBoolean, ImprintGivesBothMeshesTheSameCurvePoints) {
    const FacetMesh a = icosphere(Vec3::Zero(), 1.0, 3);
    const FacetMesh b = transformed(torus(Vec3::Zero(), 0.9, 0.3, 40, 20),
                                    rotation(0.4, Vec3(1, 0, 0)), Vec3::Zero(), Vec3(0.1, 0, 0));
    const ImprintedPair p = imprintMeshes(a, b);
    EXPECT_EQ(p.curveCount, 2);  // the torus crosses the sphere in two loops
    ASSERT_EQ(p.a.points.size(), p.b.points.size());
    // Every curve edge is an edge of both imprinted meshes.
    auto edges = [](const FacetMesh& m) {
        std::set<std::pair<int, int>> e;
        for (const auto& t : m.triangles)
            for (int k = 0; k < 3; ++k)
                e.insert(std::minmax(t[std::size_t(k)], t[std::size_t((k + 1) % 3)]));
        return e;
    };
    const auto ea = edges(p.a), eb = edges(p.b);
    int missing = 0;
    for (const auto& c : p.curveEdges) missing += !ea.count({c[0], c[1]}) + !eb.count({c[0], c[1]});
    EXPECT_EQ(missing, 0);
    EXPECT_EQ(p.sourceA.size(), p.a.triangles.size());
    EXPECT_EQ(p.sourceB.size(), p.b.triangles.size());
    EXPECT_EQ(findRegions(p.a, p.curveEdges).regionCount, 3);  // two loops on a sphere
    EXPECT_EQ(findRegions(p.b, p.curveEdges).regionCount,
              2);  // the tube cut twice: an arc in, an arc out
}

// Region picking after an imprint: faces shared with the other mesh are classified by rule
// (exact coplanarity and the normals' directions), the rest by the winding number.
TEST(MeshBoolean, SharedFacesAreClassifiedOnTheOtherMeshByRule) {
    // b shares a's face x = 1 from outside (opposite normals) and a's cap z = 1 (same normals)
    // over half of it.
    const FacetMesh a = unitCube(), b = box(Vec3(1, 0, 0), Vec3(2, 1, 1));
    const FacetMesh c = box(Vec3(0.5, 0, 0.5), Vec3(1.5, 1, 1));
    for (const FacetMesh* other : {&b, &c}) {
        const ImprintedPair p = imprintMeshes(a, *other);
        const MeshRegions ra = findRegions(p.a, p.curveEdges);
        const auto sides = classifyRegions(p.a, ra, p.coincidentA, *other);
        double onSame = 0, onOpposite = 0, inside = 0, outside = 0;
        for (std::size_t t = 0; t < p.a.triangles.size(); ++t) {
            const double area = meshArea(FacetMesh{p.a.points, {p.a.triangles[t]}});
            switch (sides[std::size_t(ra.regionOfTriangle[t])]) {
                case RegionSide::OnSame:
                    onSame += area;
                    break;
                case RegionSide::OnOpposite:
                    onOpposite += area;
                    break;
                case RegionSide::Inside:
                    inside += area;
                    break;
                case RegionSide::Outside:
                    outside += area;
                    break;
            }
        }
        if (other == &b) {
            EXPECT_NEAR(onOpposite, 1.0, 1e-15);
            EXPECT_NEAR(onSame, 0.0, 1e-15);
            EXPECT_NEAR(outside, 5.0, 1e-15);
        } else {
            // c covers a's upper half on x > 0.5 and spans all of a's y: half the cap and a
            // quarter of each face y = 0, y = 1 are shared with the same normal; the upper
            // half of the face x = 1 is inside c.
            EXPECT_NEAR(onSame, 0.5 + 0.25 + 0.25, 1e-15);
            EXPECT_NEAR(onOpposite, 0.0, 1e-15);
            EXPECT_NEAR(inside, 0.5, 1e-15);
            EXPECT_NEAR(outside, 6.0 - 1.5, 1e-15);
        }
    }
}

TEST(MeshBoolean, InvalidInputThrowsAClearErrorAndLeavesTheInputAsItWas) {
    FacetMesh a = unitCube(), b = unitCube(Vec3(0.5, 0.5, 0.5));
    b.points[3].y() = std::nan("");
    const FacetMesh before = b;
    try {
        booleanMeshes(a, b, BooleanOperation::Union);
        ADD_FAILURE() << "no error";
    } catch (const BooleanError& e) {
        EXPECT_NE(std::string(e.what()).find("mesh b: point 3 has a non-finite coordinate"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_EQ(b.triangles, before.triangles);
    FacetMesh c = unitCube();
    c.triangles[5][1] = 8;
    try {
        booleanMeshes(c, a, BooleanOperation::Union);
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("mesh a: triangle 5 uses point 8, out of range"),
                  std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace shellforge

namespace shellforge {
namespace {

// A sphere against itself turned by 1e-2 down to 1e-12 rad (and shifted a little): the two
// surfaces cross everywhere at tiny angles, the hardest case for the rounded new points.
// SHELLFORGE_BOOLEAN_STRESS=N runs N placements instead of 12.
TEST(MeshBoolean, ASphereAgainstItselfTurnedByTinyAnglesKeepsTheIdentities) {
    const char* env = std::getenv("SHELLFORGE_BOOLEAN_STRESS");
    const int n = env ? std::atoi(env) : 12;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    const FacetMesh sphere = icosphere(Vec3::Zero(), 1.0, 3);
    for (int i = 0; i < n; ++i) {
        const double angle = std::pow(10.0, -2.0 - 10.0 * (0.5 + 0.5 * unit(rng)));
        const Vec3 axis(unit(rng), unit(rng), unit(rng));
        const double shift = i % 2 ? 0.0 : std::pow(10.0, -3.0 - 10.0 * (0.5 + 0.5 * unit(rng)));
        const FacetMesh b = transformed(sphere, rotation(angle, axis), Vec3::Zero(),
                                        shift * Vec3(unit(rng), unit(rng), unit(rng)));
        SCOPED_TRACE(::testing::Message() << i << " angle " << angle << " shift " << shift);
        expectIdentities(sphere, b, 1e-9);
    }
}

// Below about 1e-13 rad the rounded intersection points of two nearly coincident surfaces can
// swap places inside a triangle: then the Boolean throws a BooleanError naming the triangle
// (a known limit of constructing points in double), never returns a broken mesh.
TEST(MeshBoolean, NearlyCoincidentSurfacesGiveAValidResultOrABooleanError) {
    const FacetMesh sphere = icosphere(Vec3::Zero(), 1.0, 3);
    int thrown = 0;
    for (double angle : {1.92945e-14, 7.22034e-14, 3e-15}) {
        const FacetMesh b =
            transformed(sphere, rotation(angle, Vec3(0.3, -0.7, 0.2)), Vec3::Zero(), Vec3::Zero());
        for (BooleanOperation op : {BooleanOperation::Union, BooleanOperation::Intersection}) {
            try {
                const BooleanResult r = booleanMeshes(sphere, b, op);
                EXPECT_NEAR(r.volume, meshVolume(sphere), 1e-9);
                expectClosedManifold(r);
            } catch (const BooleanError& e) {
                ++thrown;
                std::printf("%s\n", e.what());
                EXPECT_NE(std::string(e.what()).find("could not be re-triangulated"),
                          std::string::npos)
                    << e.what();
            }
        }
    }
    std::printf("nearly coincident spheres: %d of 6 Booleans threw\n", thrown);
}

}  // namespace
}  // namespace shellforge
