#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <vector>

#include "geometry/predicates.h"
#include "mesh/facet_repair.h"
#include "mesh/internal/point_weld.h"
#include "mesh/internal/self_intersections.h"

namespace shellforge {
namespace {

using Polygon = std::vector<Vec3>;

// A soup as an STL file would give it: every polygon with its own copies of its points, the
// polygon k on line 10 k + 1.
PolygonSoup unweldedSoup(const std::vector<Polygon>& polygons, const char* format = "STL ASCII") {
    PolygonSoup soup;
    soup.format = format;
    for (const Polygon& polygon : polygons) {
        for (const Vec3& p : polygon) {
            soup.corners.push_back(int(soup.points.size()));
            soup.points.push_back(p);
        }
        soup.offsets.push_back(int(soup.corners.size()));
        soup.polygonPlace.push_back(long(soup.polygonPlace.size()) * 10 + 1);
    }
    return soup;
}

// The six faces of an axis-aligned cube, counter-clockwise seen from outside.
std::vector<Polygon> cubeQuads(const Vec3& o, double s = 1.0) {
    auto P = [&](double x, double y, double z) { return Vec3(o + s * Vec3(x, y, z)); };
    return {{P(0, 0, 0), P(0, 1, 0), P(1, 1, 0), P(1, 0, 0)},
            {P(0, 0, 1), P(1, 0, 1), P(1, 1, 1), P(0, 1, 1)},
            {P(0, 0, 0), P(1, 0, 0), P(1, 0, 1), P(0, 0, 1)},
            {P(0, 1, 0), P(0, 1, 1), P(1, 1, 1), P(1, 1, 0)},
            {P(0, 0, 0), P(0, 0, 1), P(0, 1, 1), P(0, 1, 0)},
            {P(1, 0, 0), P(1, 1, 0), P(1, 1, 1), P(1, 0, 1)}};
}

std::vector<Polygon> trianglesOf(const std::vector<Polygon>& quads) {
    std::vector<Polygon> out;
    for (const Polygon& q : quads) {
        out.push_back({q[0], q[1], q[2]});
        out.push_back({q[0], q[2], q[3]});
    }
    return out;
}

std::vector<Polygon> cubeTriangles(const Vec3& o, double s = 1.0) {
    return trianglesOf(cubeQuads(o, s));
}

std::vector<Polygon> join(std::vector<Polygon> a, const std::vector<Polygon>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

Polygon reversed(Polygon p) {
    std::reverse(p.begin(), p.end());
    return p;
}

// Every manifold edge is used once in each direction.
void expectConsistentOrientation(const FacetMesh& mesh) {
    std::map<std::pair<int, int>, int> directed;
    for (const auto& t : mesh.triangles)
        for (int i = 0; i < 3; ++i) ++directed[{t[i], t[(i + 1) % 3]}];
    for (const auto& [edge, n] : directed) {
        EXPECT_EQ(n, 1) << "edge " << edge.first << " " << edge.second << " used " << n
                        << " times one way";
    }
}

// The mesh invariants after any repair: indices in range, no repeated vertex, no zero-area
// face (exactly), no two faces on the same three vertices, a source polygon per face.
void expectCleanMesh(const RepairedFacets& r, const PolygonSoup& soup) {
    const FacetMesh& m = r.mesh;
    ASSERT_EQ(r.triangleSource.size(), m.triangles.size());
    std::set<std::array<int, 3>> seen;
    for (std::size_t f = 0; f < m.triangles.size(); ++f) {
        auto t = m.triangles[f];
        for (int v : t) ASSERT_TRUE(v >= 0 && std::size_t(v) < m.points.size());
        ASSERT_TRUE(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
        const Vec3 &a = m.points[t[0]], &b = m.points[t[1]], &c = m.points[t[2]];
        bool collinear = true;
        for (int k = 0; k < 3; ++k) {
            const int i = (k + 1) % 3, j = (k + 2) % 3;
            collinear = collinear && orientation({a[i], a[j]}, {b[i], b[j]}, {c[i], c[j]}) == 0;
        }
        ASSERT_FALSE(collinear) << "face " << f;
        std::sort(t.begin(), t.end());
        ASSERT_TRUE(seen.insert(t).second) << "duplicate face " << f;
        ASSERT_TRUE(r.triangleSource[f] >= 0 &&
                    std::size_t(r.triangleSource[f]) < soup.polygonCount());
    }
}

// Where no component is non-orientable, the two faces of every two-face edge run it in
// opposite directions.
void expectConsistentWhereOrientable(const RepairedFacets& r) {
    if (r.report.nonOrientableComponents > 0) return;
    std::map<std::pair<int, int>, std::vector<int>> faces;  // undirected edge -> +1/-1 per face
    for (const auto& t : r.mesh.triangles)
        for (int i = 0; i < 3; ++i) {
            const int a = t[i], b = t[(i + 1) % 3];
            faces[{std::min(a, b), std::max(a, b)}].push_back(a < b ? 1 : -1);
        }
    for (const auto& [edge, dirs] : faces)
        if (dirs.size() == 2) {
            ASSERT_EQ(dirs[0] + dirs[1], 0) << edge.first << " " << edge.second;
        }
}

// Every pair of faces tested: {crossing, touching only}.
std::pair<int, int> allPairContacts(const FacetMesh& m) {
    int crossing = 0, touching = 0;
    for (std::size_t f = 0; f < m.triangles.size(); ++f)
        for (std::size_t g = f + 1; g < m.triangles.size(); ++g) {
            if (!internal::facesIntersect(m.points, m.triangles[f], m.triangles[g])) continue;
            ++(internal::facesCross(m.points, m.triangles[f], m.triangles[g]) ? crossing
                                                                              : touching);
        }
    return {crossing, touching};
}

TEST(FacetRepair, StlCubeWeldsToEightVerticesAndUnitVolume) {
    const PolygonSoup soup = unweldedSoup(cubeTriangles(Vec3::Zero()));
    ASSERT_EQ(soup.points.size(), 36u);
    const RepairedFacets r = repairFacets(soup, 0.0);
    EXPECT_EQ(r.mesh.points.size(), 8u);
    EXPECT_EQ(r.mesh.triangles.size(), 12u);
    EXPECT_EQ(r.report.verticesWelded, 28);
    EXPECT_EQ(r.report.pointsRead, 36);
    EXPECT_EQ(r.report.polygonsRead, 12);
    EXPECT_TRUE(r.report.closed);
    ASSERT_TRUE(r.report.volume.has_value());
    EXPECT_NEAR(*r.report.volume, 1.0, 1e-14);
    EXPECT_NEAR(r.report.area, 6.0, 1e-14);
    EXPECT_EQ(r.report.components, 1);
    EXPECT_EQ(r.report.facesFlipped, 0);
    EXPECT_EQ(r.report.boundaryLoops, 0);
    EXPECT_EQ(r.report.selfIntersections, 0);
    EXPECT_EQ(r.report.nonManifoldEdges + r.report.nonManifoldVertices, 0);
    EXPECT_TRUE(r.report.warnings.empty())
        << r.report.warnings.front();  // exact welds are no defect
    for (int f = 0; f < 12; ++f) EXPECT_EQ(r.triangleSource[f], f);
    expectConsistentOrientation(r.mesh);
}

TEST(FacetRepair, OneFlippedFaceIsTurnedBack) {
    for (int flipped : {0, 5, 11}) {  // the first face (the walk's root) too
        auto triangles = cubeTriangles(Vec3::Zero());
        triangles[flipped] = reversed(triangles[flipped]);
        const RepairedFacets r = repairFacets(unweldedSoup(triangles), 0.0);
        EXPECT_EQ(r.report.facesFlipped, 1) << flipped;
        ASSERT_TRUE(r.report.volume.has_value());
        EXPECT_NEAR(*r.report.volume, 1.0, 1e-14);
        EXPECT_TRUE(r.report.closed);
        expectConsistentOrientation(r.mesh);
        ASSERT_EQ(r.report.warnings.size(), 1u);
        EXPECT_NE(r.report.warnings[0].find("1 face was turned over"), std::string::npos);
    }
}

TEST(FacetRepair, InsideOutCubeIsTurnedOutward) {
    for (const auto& [origin, size] :
         {std::pair{Vec3(0, 0, 0), 1.0}, std::pair{Vec3(3, -2, 7), 2.0}}) {
        auto triangles = cubeTriangles(origin, size);
        for (auto& t : triangles) t = reversed(t);
        const RepairedFacets r = repairFacets(unweldedSoup(triangles), 0.0);
        EXPECT_EQ(r.report.facesFlipped, 12);
        ASSERT_TRUE(r.report.volume.has_value());
        EXPECT_NEAR(*r.report.volume, size * size * size, 1e-12);
        EXPECT_TRUE(r.report.closed);
        expectConsistentOrientation(r.mesh);
        // Every face was turned: its normal now points away from the centre.
        const Vec3 centre = origin + Vec3::Constant(0.5 * size);
        for (const auto& t : r.mesh.triangles) {
            const Vec3 &a = r.mesh.points[t[0]], &b = r.mesh.points[t[1]], &c = r.mesh.points[t[2]];
            EXPECT_GT((b - a).cross(c - a).dot((a + b + c) / 3.0 - centre), 0.0);
        }
    }
}

double meshArea(const FacetMesh& m) {
    double area = 0;
    for (const auto& t : m.triangles)
        area +=
            0.5 * (m.points[t[1]] - m.points[t[0]]).cross(m.points[t[2]] - m.points[t[0]]).norm();
    return area;
}

Vec3 meshNormalSum(const FacetMesh& m) {
    Vec3 n = Vec3::Zero();
    for (const auto& t : m.triangles)
        n += (m.points[t[1]] - m.points[t[0]]).cross(m.points[t[2]] - m.points[t[0]]);
    return n;
}

TEST(FacetRepair, QuadCubeIsTriangulated) {
    const PolygonSoup soup = unweldedSoup(cubeQuads(Vec3::Zero()), "OBJ");
    const RepairedFacets r = repairFacets(soup, 0.0);
    EXPECT_EQ(r.report.polygonsTriangulated, 6);
    EXPECT_EQ(r.mesh.triangles.size(), 12u);
    EXPECT_EQ(r.report.facesFlipped, 0);
    ASSERT_TRUE(r.report.volume.has_value());
    EXPECT_NEAR(*r.report.volume, 1.0, 1e-14);
    for (int k = 0; k < 6; ++k)
        EXPECT_EQ(std::count(r.triangleSource.begin(), r.triangleSource.end(), k), 2);
}

// An L of area 3 (non-convex, one collinear corner) in a tilted plane, both ways round: it is
// covered exactly and keeps its orientation.
TEST(FacetRepair, NonConvexPolygonKeepsAreaAndOrientation) {
    const Polygon flat{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
    const Eigen::Matrix3d turn =
        (Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()) * Eigen::AngleAxisd(1.9, Vec3::UnitX()))
            .toRotationMatrix();
    for (bool flip : {false, true}) {
        Polygon l;
        for (const Vec3& p : flat) l.push_back(turn * p + Vec3(5, -3, 2));
        if (flip) l = reversed(l);
        const RepairedFacets r = repairFacets(unweldedSoup({l}, "OFF"), 0.0);
        EXPECT_EQ(r.report.polygonsTriangulated, 1);
        EXPECT_EQ(r.report.degenerateFacesDropped, 0);
        EXPECT_EQ(r.mesh.triangles.size(), 5u);  // 7 corners
        EXPECT_NEAR(meshArea(r.mesh), 3.0, 1e-12);
        EXPECT_NEAR(r.report.area, 3.0, 1e-12);
        const Vec3 expectedNormal = (flip ? -1.0 : 1.0) * (turn * Vec3::UnitZ());
        EXPECT_NEAR(meshNormalSum(r.mesh).normalized().dot(expectedNormal), 1.0, 1e-12);
        EXPECT_EQ(r.report.boundaryLoops, 1);
        EXPECT_EQ(r.report.boundaryEdges, 7);
    }
}

TEST(FacetRepair, DegenerateAndDuplicateFacesAreDroppedAndCounted) {
    PolygonSoup soup = unweldedSoup(cubeTriangles(Vec3::Zero()));
    auto addIndexed = [&](std::vector<int> corners, long line) {
        soup.corners.insert(soup.corners.end(), corners.begin(), corners.end());
        soup.offsets.push_back(int(soup.corners.size()));
        soup.polygonPlace.push_back(line);
    };
    const int base = int(soup.points.size());
    for (const Vec3& p : {Vec3(5, 5, 5), Vec3(6, 6, 6), Vec3(7, 7, 7), Vec3(5, 5, 9), Vec3(7, 6, 9),
                          Vec3(7, 5, 9), Vec3(5, 6, 9)})
        soup.points.push_back(p);
    addIndexed({base, base + 1, base}, 500);                    // a repeated corner
    addIndexed({base, base + 1, base + 2}, 510);                // exactly collinear
    addIndexed({base + 3, base + 4, base + 5, base + 6}, 520);  // a bow tie crossing itself
    addIndexed({0, 2, 1}, 530);                                 // face 0 the other way round
    addIndexed({4, 5, 3}, 540);                                 // face 1, corners rotated
    const RepairedFacets r = repairFacets(soup, 0.0);
    EXPECT_EQ(r.report.degenerateFacesDropped, 3);
    ASSERT_EQ(r.report.degenerateFacePlaces.size(), 3u);
    EXPECT_EQ(r.report.degenerateFacePlaces[0].filePlace, 500);
    EXPECT_EQ(r.report.degenerateFacePlaces[1].filePlace, 510);
    EXPECT_EQ(r.report.degenerateFacePlaces[2].filePlace, 520);
    EXPECT_NEAR((r.report.degenerateFacePlaces[1].point - Vec3(6, 6, 6)).norm(), 0.0, 1e-12);
    EXPECT_EQ(r.report.duplicateFacesDropped, 2);
    ASSERT_EQ(r.report.duplicateFacePlaces.size(), 2u);
    EXPECT_EQ(r.report.duplicateFacePlaces[0].filePlace, 530);
    EXPECT_EQ(r.mesh.triangles.size(), 12u);
    EXPECT_EQ(r.report.pointsUnreferenced, 0);
    EXPECT_TRUE(r.report.closed);  // the dropped faces leave the cube as it was
    EXPECT_NEAR(r.report.volume.value_or(0), 1.0, 1e-14);
    EXPECT_EQ(r.mesh.points.size(), 8u);  // the points only dropped faces used are gone
    expectCleanMesh(r, soup);
}

// A quad whose two corners weld into one is a triangle, not a degenerate face; points no
// polygon uses are counted and left out; places of a binary file are bytes.
TEST(FacetRepair, CollapsedQuadUnusedPointsAndBytePlaces) {
    PolygonSoup soup = unweldedSoup(
        {{{0, 0, 0}, {1, 0, 0}, {1, 1e-9, 0}, {0, 1, 0}}, {{5, 5, 5}, {5, 5, 5}, {6, 6, 6}}},
        "STL binary");
    soup.placesAreBytes = true;
    soup.polygonPlace = {84, 134};
    soup.points.push_back(Vec3(9, 9, 9));  // used by no polygon
    const RepairedFacets r = repairFacets(soup, 1e-6);
    EXPECT_EQ(r.mesh.triangles.size(), 1u);
    EXPECT_EQ(r.report.polygonsTriangulated, 0);
    EXPECT_EQ(r.report.degenerateFacesDropped, 1);
    ASSERT_EQ(r.report.degenerateFacePlaces.size(), 1u);
    EXPECT_EQ(r.report.degenerateFacePlaces[0].filePlace, 134);
    EXPECT_EQ(r.report.pointsUnreferenced, 1);
    EXPECT_EQ(r.mesh.points.size(), 3u);
    EXPECT_NEAR(r.report.area, 0.5, 1e-12);
    bool bytes = false, unused = false;
    for (const auto& w : r.report.warnings) {
        bytes |= w.find("(byte 134)") != std::string::npos;
        unused |= w.find("1 point is used by no polygon") != std::string::npos;
    }
    EXPECT_TRUE(bytes);
    EXPECT_TRUE(unused);
}

TEST(FacetRepair, OpenBoxHasOneBoundaryLoopAndNoVolume) {
    auto quads = cubeQuads(Vec3::Zero());
    quads.erase(quads.begin() + 1);  // the top
    const RepairedFacets r = repairFacets(unweldedSoup(trianglesOf(quads)), 0.0);
    EXPECT_EQ(r.report.boundaryLoops, 1);
    EXPECT_EQ(r.report.boundaryEdges, 4);
    EXPECT_FALSE(r.report.closed);
    EXPECT_FALSE(r.report.volume.has_value());
    EXPECT_NEAR(r.report.area, 5.0, 1e-14);
    EXPECT_EQ(r.report.facesFlipped, 0);
    ASSERT_EQ(r.report.warnings.size(), 1u);
    EXPECT_NE(r.report.warnings[0].find("1 boundary loop"), std::string::npos);
}

TEST(FacetRepair, CubesSharingAnEdgeGiveANonManifoldEdge) {
    const auto soup = unweldedSoup(join(cubeTriangles(Vec3::Zero()), cubeTriangles(Vec3(1, 1, 0))));
    const RepairedFacets r = repairFacets(soup, 0.0);
    EXPECT_EQ(r.report.nonManifoldEdges, 1);
    ASSERT_EQ(r.report.nonManifoldEdgePlaces.size(), 1u);
    EXPECT_NEAR((r.report.nonManifoldEdgePlaces[0].point - Vec3(1, 1, 0.5)).norm(), 0.0, 1e-14);
    EXPECT_GE(r.report.nonManifoldEdgePlaces[0].filePlace, 1);
    EXPECT_EQ(r.report.nonManifoldVertices, 0);  // the edge's ends are the same defect
    EXPECT_EQ(r.report.components, 2);
    EXPECT_FALSE(r.report.closed);
    EXPECT_NEAR(r.report.volume.value_or(0), 2.0, 1e-14);  // each cube is closed in itself
    EXPECT_EQ(r.report.selfIntersections, 0);
    EXPECT_EQ(r.mesh.points.size(), 14u);
}

TEST(FacetRepair, CubesTouchingAtACornerGiveANonManifoldVertex) {
    const auto soup = unweldedSoup(join(cubeTriangles(Vec3::Zero()), cubeTriangles(Vec3(1, 1, 1))));
    const RepairedFacets r = repairFacets(soup, 0.0);
    EXPECT_EQ(r.report.nonManifoldVertices, 1);
    ASSERT_EQ(r.report.nonManifoldVertexPlaces.size(), 1u);
    EXPECT_EQ(r.report.nonManifoldVertexPlaces[0].point, Vec3(1, 1, 1));
    EXPECT_EQ(r.report.nonManifoldEdges, 0);
    EXPECT_EQ(r.report.components, 2);
    EXPECT_EQ(r.report.selfIntersections, 0);
    EXPECT_NEAR(r.report.volume.value_or(0), 2.0, 1e-14);
}

TEST(FacetRepair, InterpenetratingCubesIntersectInsideTheOverlap) {
    const auto soup =
        unweldedSoup(join(cubeTriangles(Vec3::Zero()), cubeTriangles(Vec3(0.5, 0.5, 0.5))));
    const RepairedFacets r = repairFacets(soup, 0.0);
    EXPECT_GT(r.report.selfIntersections, 0);
    ASSERT_FALSE(r.report.selfIntersectionPlaces.empty());
    EXPECT_LE(r.report.selfIntersectionPlaces.size(), FacetImportReport::kMaxPlaces);
    for (const FacetDefect& d : r.report.selfIntersectionPlaces) {
        for (int k = 0; k < 3; ++k) {
            EXPECT_GE(d.point[k], 0.5 - 1e-12);
            EXPECT_LE(d.point[k], 1.0 + 1e-12);
        }
    }
    bool warned = false;
    for (const auto& w : r.report.warnings)
        warned |= w.find("of faces intersect") != std::string::npos;
    EXPECT_TRUE(warned);
}

TEST(FacetRepair, CubesSharingAFaceDoNotIntersect) {
    // The shared square split along the same diagonal: its triangles are duplicates.
    const auto soup = unweldedSoup(join(cubeTriangles(Vec3::Zero()), cubeTriangles(Vec3(1, 0, 0))));
    const RepairedFacets r = repairFacets(soup, 0.0);
    EXPECT_EQ(r.report.selfIntersections, 0);
    EXPECT_EQ(r.report.duplicateFacesDropped, 2);
    EXPECT_EQ(r.report.nonManifoldEdges, 4);  // the square's sides: three faces each
    // Split along the other diagonal, the two squares' triangles overlap in their plane.
    auto other = cubeQuads(Vec3(1, 0, 0));
    std::rotate(other[4].begin(), other[4].begin() + 1, other[4].end());
    const RepairedFacets crossed =
        repairFacets(unweldedSoup(join(cubeTriangles(Vec3::Zero()), trianglesOf(other))), 0.0);
    EXPECT_EQ(crossed.report.duplicateFacesDropped, 0);
    EXPECT_GT(crossed.report.selfIntersections, 0);
    for (const FacetDefect& d : crossed.report.selfIntersectionPlaces)
        EXPECT_NEAR(d.point.x(), 1.0, 1e-12);
}

// A latitude-longitude sphere, as indexed triangles.
std::vector<Polygon> sphereTriangles(int rings, int segments, double radius) {
    const double pi = std::acos(-1.0);
    auto at = [&](int ring, int seg) {
        if (ring == 0) return Vec3(0, 0, radius);
        if (ring == rings) return Vec3(0, 0, -radius);
        const double t = pi * ring / rings, p = 2 * pi * (seg % segments) / segments;
        return Vec3(radius * std::sin(t) * std::cos(p), radius * std::sin(t) * std::sin(p),
                    radius * std::cos(t));
    };
    std::vector<Polygon> out;
    for (int i = 0; i < rings; ++i) {
        for (int j = 0; j < segments; ++j) {
            if (i > 0) out.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
            if (i + 1 < rings) out.push_back({at(i, j + 1), at(i + 1, j), at(i + 1, j + 1)});
        }
    }
    return out;
}

TEST(FacetRepair, CleanSphereIsClosedWithoutIntersections) {
    const auto soup = unweldedSoup(sphereTriangles(24, 48, 2.0));
    const RepairedFacets r = repairFacets(soup, 0.0);
    EXPECT_EQ(r.report.selfIntersections, 0);
    EXPECT_TRUE(r.report.closed);
    EXPECT_EQ(r.report.components, 1);
    EXPECT_EQ(r.report.facesFlipped, 0);
    EXPECT_EQ(r.report.nonManifoldVertices, 0);
    EXPECT_EQ(r.mesh.points.size(), std::size_t(23 * 48 + 2));
    const double ball = 4.0 / 3.0 * std::acos(-1.0) * 8.0;
    ASSERT_TRUE(r.report.volume.has_value());
    EXPECT_LT(*r.report.volume, ball);
    EXPECT_GT(*r.report.volume, 0.98 * ball);
    expectConsistentOrientation(r.mesh);
}

// A triangle far larger than the others (left out of the grid, found through the R-tree)
// slicing a fine sphere: it crosses exactly the faces a test of every pair finds.
TEST(FacetRepair, LargeFaceThroughAFineSphere) {
    auto polygons = sphereTriangles(20, 40, 1.0);
    polygons.push_back({{-5, -5, 0.1}, {5, -5, 0.13}, {0, 5, 0.07}});
    const RepairedFacets r = repairFacets(unweldedSoup(polygons), 0.0);
    const auto [crossing, touching] = allPairContacts(r.mesh);
    EXPECT_GT(crossing, 40);  // at least once round the sphere
    EXPECT_EQ(r.report.selfIntersections, crossing);
    EXPECT_EQ(r.report.touchingFaces, touching);
    for (const FacetDefect& d : r.report.selfIntersectionPlaces) {
        EXPECT_NEAR(d.point.norm(), 1.0, 0.01);
        EXPECT_GE(d.filePlace, 1);
    }
    EXPECT_EQ(r.report.components, 2);
}

// Slanted triangles each spanning 2 x 2 x 2 grid cells, in a loose lattice with some crossing
// their neighbours: more cells than the grid's first table holds (two per face), so it is
// rebuilt; the result is still every crossing pair.
TEST(FacetRepair, GridWithManyCellsPerFace) {
    std::vector<Polygon> polygons;
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> jitter(0.0, 1.5);
    for (int i = 0; i < 12; ++i)
        for (int j = 0; j < 12; ++j)
            for (int k = 0; k < 4; ++k) {
                const Vec3 o(1.6 * i + jitter(rng), 1.6 * j + jitter(rng), 1.6 * k + jitter(rng));
                const int turn = int(rng() % 3);  // not all parallel, so that some cross
                auto axes = [&](const Vec3& d) {
                    return Vec3(d[turn], d[(turn + 1) % 3], d[(turn + 2) % 3]);
                };
                polygons.push_back({o, o + axes(Vec3(1, 1, 0)), o + axes(Vec3(0, 1, 1))});
            }
    const RepairedFacets r = repairFacets(unweldedSoup(polygons), 0.0);
    const auto [crossing, touching] = allPairContacts(r.mesh);
    EXPECT_GT(crossing, 5);
    EXPECT_EQ(r.report.selfIntersections, crossing);
    EXPECT_EQ(r.report.touchingFaces, touching);
}

TEST(FacetRepair, WeldToleranceMergesCloseButNotFarPoints) {
    const Polygon a{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    auto shifted = [](double d) {
        return Polygon{Vec3(1 + d, 0, 0), Vec3(1, 1 + d, 0), Vec3(0, 1, d)};
    };
    const RepairedFacets near = repairFacets(unweldedSoup({a, shifted(1e-7)}), 1e-6);
    EXPECT_EQ(near.mesh.points.size(), 4u);
    EXPECT_EQ(near.report.verticesWelded, 2);
    EXPECT_EQ(near.report.boundaryLoops, 1);
    ASSERT_FALSE(near.report.warnings.empty());
    EXPECT_NE(near.report.warnings[0].find("2 points were merged"), std::string::npos);
    const RepairedFacets far = repairFacets(unweldedSoup({a, shifted(1e-5)}), 1e-6);
    EXPECT_EQ(far.mesh.points.size(), 6u);
    EXPECT_EQ(far.report.verticesWelded, 0);
    EXPECT_EQ(repairFacets(unweldedSoup({a, shifted(1e-7)}), 0.0).mesh.points.size(), 6u);
}

// Points 0.6 tolerance apart in a row: each joins the first point within the tolerance, so the
// row does not chain-weld into one point 1.8 tolerances long.
TEST(FacetRepair, WeldDoesNotChain) {
    std::vector<Vec3> row;
    for (int i = 0; i < 4; ++i) row.emplace_back(0.6e-6 * i, 0, 0);
    row.emplace_back(0.6e-6, 0, 0);  // an exact duplicate follows its first copy
    const std::vector<int> rep = internal::weldPoints(row, 1e-6);
    EXPECT_EQ(rep, (std::vector<int>{0, 0, 2, 2, 0}));
}

// A twisted strip closed on itself: it has one border, and cannot be oriented.
TEST(FacetRepair, MoebiusStripIsWarnedAbout) {
    const int n = 16;
    const double pi = std::acos(-1.0);
    PolygonSoup soup;
    soup.format = "OBJ";
    for (int i = 0; i < n; ++i) {
        const double t = 2 * pi * i / n;
        const Vec3 centre(3 * std::cos(t), 3 * std::sin(t), 0);
        const Vec3 d =
            std::cos(t / 2) * Vec3(std::cos(t), std::sin(t), 0) + std::sin(t / 2) * Vec3::UnitZ();
        soup.points.push_back(centre + 0.5 * d);
        soup.points.push_back(centre - 0.5 * d);
    }
    for (int i = 0; i < n; ++i) {
        const int a = 2 * i, b = 2 * i + 1;
        const int c = i + 1 < n ? 2 * i + 2 : 1, d = i + 1 < n ? 2 * i + 3 : 0;  // the twist
        for (int v : {a, b, d, c}) soup.corners.push_back(v);
        soup.offsets.push_back(int(soup.corners.size()));
        soup.polygonPlace.push_back(i + 1);
    }
    const RepairedFacets r = repairFacets(soup, 0.0);
    EXPECT_EQ(r.report.nonOrientableComponents, 1);
    EXPECT_EQ(r.report.components, 1);
    EXPECT_EQ(r.report.boundaryLoops, 1);
    EXPECT_EQ(r.report.boundaryEdges, 2 * n);
    EXPECT_FALSE(r.report.closed);
    EXPECT_FALSE(r.report.volume.has_value());
    bool warned = false;
    for (const auto& w : r.report.warnings) warned |= w.find("Moebius") != std::string::npos;
    EXPECT_TRUE(warned);
}

TEST(FacetRepair, NearlyCoplanarCrossingIsFoundTouchingIsNot) {
    const Polygon base{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    const Polygon crossing{{0.2, 0.2, 1e-12}, {0.7, 0.1, -1e-12}, {0.1, 0.7, 1e-12}};
    EXPECT_EQ(repairFacets(unweldedSoup({base, crossing}), 0.0).report.selfIntersections, 1);
    // A corner exactly on the base, the rest above it: touching, not crossing.
    const Polygon corner{{0.2, 0.2, 1e-12}, {0.7, 0.1, 0.0}, {0.1, 0.7, 1e-12}};
    const RepairedFacets touching = repairFacets(unweldedSoup({base, corner}), 0.0);
    EXPECT_EQ(touching.report.selfIntersections, 0);
    EXPECT_EQ(touching.report.touchingFaces, 1);
    ASSERT_EQ(touching.report.touchingFacePlaces.size(), 1u);
    EXPECT_NEAR((touching.report.touchingFacePlaces[0].point - Vec3(0.7, 0.1, 0)).norm(), 0, 1e-12);
    // A T-junction: a face along part of the base's edge, at an angle.
    const Polygon tee{{0.2, 0, 0}, {0.6, 0, 0}, {0.4, -0.3, 0.5}};
    const RepairedFacets t = repairFacets(unweldedSoup({base, tee}), 0.0);
    EXPECT_EQ(t.report.selfIntersections, 0);
    EXPECT_EQ(t.report.touchingFaces, 1);
    // Sharing a corner and dipping through by 1e-12, or only touching at the corner.
    const Polygon dip{{0, 0, 0}, {0.3, 0.2, -1e-12}, {0.2, 0.3, 1e-12}};
    const Polygon touch{{0, 0, 0}, {0.3, 0.2, 1e-12}, {0.2, 0.3, 1e-12}};
    EXPECT_EQ(repairFacets(unweldedSoup({base, dip}), 0.0).report.selfIntersections, 1);
    EXPECT_EQ(repairFacets(unweldedSoup({base, touch}), 0.0).report.selfIntersections, 0);
    // Sharing an edge: folded by 1e-12 they only touch along it; folded flat they overlap.
    const Polygon folded{{1, 0, 0}, {0, 0, 0}, {0.4, 0.4, 1e-12}};
    const Polygon flat{{1, 0, 0}, {0, 0, 0}, {0.4, 0.4, 0}};
    EXPECT_EQ(repairFacets(unweldedSoup({base, folded}), 0.0).report.selfIntersections, 0);
    EXPECT_EQ(repairFacets(unweldedSoup({base, flat}), 0.0).report.selfIntersections, 1);
}

TEST(FacetRepair, BadSoupThrowsWithPlace) {
    PolygonSoup soup = unweldedSoup(cubeTriangles(Vec3::Zero()));
    PolygonSoup nan = soup;
    nan.points[7].y() = std::nan("");
    try {
        repairFacets(nan, 0.0);
        ADD_FAILURE() << "no throw";
    } catch (const FacetRepairError& e) {
        EXPECT_NE(std::string(e.what()).find("point 7"), std::string::npos) << e.what();
    }
    PolygonSoup range = soup;
    range.corners[10] = 36;
    try {
        repairFacets(range, 0.0);
        ADD_FAILURE() << "no throw";
    } catch (const FacetRepairError& e) {
        EXPECT_NE(std::string(e.what()).find("polygon 3 (line 31) refers to point 36"),
                  std::string::npos)
            << e.what();
    }
    PolygonSoup offsets = soup;
    offsets.offsets.back() = 35;
    EXPECT_THROW(repairFacets(offsets, 0.0), FacetRepairError);
    EXPECT_THROW(repairFacets(soup, -1.0), FacetRepairError);
    EXPECT_THROW(repairFacets(soup, std::nan("")), FacetRepairError);
    EXPECT_NO_THROW(repairFacets(soup, 0.0));  // the soup itself was only read
}

TEST(FacetRepair, NothingLeftIsAnEmptyMeshAndAWarning) {
    const RepairedFacets r = repairFacets(
        unweldedSoup({{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}}, {{0, 0, 0}, {0, 0, 0}, {1, 0, 0}}}), 0.0);
    EXPECT_TRUE(r.mesh.triangles.empty());
    EXPECT_TRUE(r.mesh.points.empty());
    EXPECT_EQ(r.report.degenerateFacesDropped, 2);
    EXPECT_FALSE(r.report.closed);
    EXPECT_FALSE(r.report.volume.has_value());
    ASSERT_FALSE(r.report.warnings.empty());
    EXPECT_EQ(r.report.warnings.back(), "No face left after removing 2 degenerate faces.");
    const RepairedFacets none = repairFacets(PolygonSoup{}, 0.0);
    EXPECT_TRUE(none.mesh.triangles.empty());
    EXPECT_EQ(none.report.warnings.back(), "The file has no faces.");
}

// Random soups with many coincident, collinear and coplanar points and repeated indices: never
// an exception, always a clean mesh, the same result twice.
TEST(FacetRepair, RandomSoupsGiveCleanMeshes) {
    std::mt19937 rng(2024);
    for (int trial = 0; trial < 200; ++trial) {
        PolygonSoup soup;
        soup.format = "random";
        const int points = 5 + int(rng() % 60);
        std::uniform_int_distribution<int> grid(0, 3);
        std::uniform_real_distribution<double> real(0.0, 3.0);
        for (int i = 0; i < points; ++i) {
            if (rng() % 2)
                soup.points.emplace_back(grid(rng), grid(rng), grid(rng));
            else
                soup.points.emplace_back(real(rng), real(rng), (rng() % 3) ? real(rng) : 1.0);
        }
        const int polygons = 1 + int(rng() % 80);
        for (int k = 0; k < polygons; ++k) {
            const int corners = 3 + int(rng() % 4);
            for (int c = 0; c < corners; ++c) soup.corners.push_back(int(rng() % unsigned(points)));
            soup.offsets.push_back(int(soup.corners.size()));
            soup.polygonPlace.push_back(k + 1);
        }
        const double tolerance = std::array<double, 3>{0.0, 1e-3, 0.4}[trial % 3];
        const RepairedFacets r = repairFacets(soup, tolerance);
        expectCleanMesh(r, soup);
        expectConsistentWhereOrientable(r);
        // The grid finds exactly the pairs a test of every pair finds.
        const auto [crossing, touching] = allPairContacts(r.mesh);
        ASSERT_EQ(r.report.selfIntersections, crossing) << trial;
        ASSERT_EQ(r.report.touchingFaces, touching) << trial;
        const RepairedFacets again = repairFacets(soup, tolerance);
        ASSERT_EQ(again.mesh.triangles, r.mesh.triangles);
        ASSERT_EQ(again.report.selfIntersections, r.report.selfIntersections);
        ASSERT_EQ(again.report.warnings, r.report.warnings);
        ASSERT_LE(r.report.nonManifoldEdgePlaces.size(), FacetImportReport::kMaxPlaces);
        ASSERT_EQ(r.report.verticesWelded + int(r.mesh.points.size()) <= points, true);
    }
}

}  // namespace
}  // namespace shellforge
