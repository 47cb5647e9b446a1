// Faceted x exact intersection (ops/intersect_mixed.h): the curve on the exact surface and on the
// facets to rounding, imprinted on both meshes as closed loops of shared edges, regions found
// and classified; the same through the model file in either order, with region removal and
// attributes after it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

#include "facet_shapes.h"
#include "geometry/stopwatch.h"
#include "mesh/facet_shell.h"
#include "mesh/mesh_checkpoint.h"
#include "mesh/structured_mesh.h"
#include "mesh_invariants.h"
#include "model/document.h"
#include "model/model.h"
#include "model/report.h"
#include "ops/intersect_mixed.h"
#include "ops/intersection_curves.h"

using namespace shellforge;
namespace fs = std::filesystem;

namespace {

constexpr double kTolerance = 1e-9;

ShellMesh facetedShell(const FacetMesh& facets) { return buildFacetShell(facets).mesh; }

// Closed loops of trimming edges: every vertex on them has exactly two; the loop count.
int trimmingLoops(const ShellMesh& shell) {
    const TriMesh& m = shell.mesh();
    std::map<int, std::vector<int>> next;
    for (const auto e : m.edges()) {
        if (!(shell.edgeFlags(e) & EdgeOnTrimming)) continue;
        const auto h = m.halfedge_handle(e, 0);
        const int a = m.from_vertex_handle(h).idx(), b = m.to_vertex_handle(h).idx();
        next[a].push_back(b);
        next[b].push_back(a);
    }
    for (const auto& [v, n] : next)
        if (n.size() != 2) return -1;  // not closed loops
    std::map<int, bool> seen;
    int loops = 0;
    for (const auto& [v, n] : next) {
        if (seen[v]) continue;
        ++loops;
        int previous = -1, at = v;
        while (!seen[at]) {
            seen[at] = true;
            const int following = next[at][0] == previous ? next[at][1] : next[at][0];
            previous = at;
            at = following;
        }
    }
    return loops;
}

void expectManifold(const ShellMesh& shell) {
    const TriMesh& m = shell.mesh();
    int bad = 0;
    for (const auto v : m.vertices())
        if (!m.is_isolated(v) && !m.is_manifold(v)) ++bad;
    EXPECT_EQ(bad, 0);
}

// The mesh left when one region is removed: rebuilt from its kept faces, still manifold.
void expectManifoldWithoutRegion(ShellMesh shell, int region) {
    shell.regions()[std::size_t(region)].removed = true;
    const FacetShell rest = buildFacetShell(keptFacets(shell));
    EXPECT_EQ(rest.verticesDuplicated, 0u);
    expectManifold(rest.mesh);
    EXPECT_LT(rest.mesh.faceCount(), shell.faceCount());
}

double distanceToFacets(const Vec3& p, const FacetMesh& facets) {
    double best = 1e300;
    for (const auto& t : facets.triangles)
        best = std::min(best, pointTriangleDistance(p, facets.points[std::size_t(t[0])], facets.points[std::size_t(t[1])],
                                                    facets.points[std::size_t(t[2])]));
    return best;
}

// Every curve node on S (by its (u,v)) and on the input facets, both within 1e-12 x size.
void expectNodesOnBoth(const MixedIntersectOutcome& out, const Surface& s, const FacetMesh& facets, double size) {
    int nodes = 0;
    for (const auto& c : out.intersect.curves) {
        ASSERT_EQ(c.points.size(), c.uvB.size());
        for (std::size_t i = 0; i < c.points.size(); ++i, ++nodes) {
            EXPECT_LE((s.point(c.uvB[i].x(), c.uvB[i].y()) - c.points[i]).norm(), 1e-12 * size) << c.points[i].transpose();
            EXPECT_LE(distanceToFacets(c.points[i], facets), 1e-12 * size) << c.points[i].transpose();
        }
    }
    EXPECT_GT(nodes, 0);
    EXPECT_LE(out.maxDistanceToSurface, 1e-12 * size);
    EXPECT_LE(out.maxDistanceToFacetPlane, 1e-12 * size);
}

// A faceted mesh unchanged: same vertices (positions), faces, edge flags and regions. (Its (u,v)
// are NaN, which expectIdenticalMesh cannot compare.)
void expectSameFaceted(const ShellMesh& a, const ShellMesh& b) {
    const TriMesh &x = a.mesh(), &y = b.mesh();
    ASSERT_EQ(x.n_vertices(), y.n_vertices());
    ASSERT_EQ(x.n_edges(), y.n_edges());
    ASSERT_EQ(x.n_faces(), y.n_faces());
    int differences = 0;
    for (const auto v : x.vertices()) differences += a.position(v) != b.position(v);
    for (const auto e : x.edges()) differences += a.edgeFlags(e) != b.edgeFlags(y.edge_handle(e.idx()));
    for (const auto f : x.faces()) {
        const auto g = y.face_handle(f.idx());
        differences += a.faceRegion(f) != b.faceRegion(g);
        auto i = x.cfv_iter(f);
        auto j = y.cfv_iter(g);
        for (int k = 0; k < 3; ++k, ++i, ++j) differences += i->idx() != j->idx();
    }
    EXPECT_EQ(differences, 0);
    EXPECT_EQ(a.regions().size(), b.regions().size());
}

struct Cylinder {
    std::unique_ptr<Surface> surface;
    ShellMesh mesh;
};

Cylinder cylinder(const Vec3& base, double radius, double height, int around, int along,
                  std::optional<std::array<double, 2>> angles = std::nullopt) {
    Cylinder c;
    c.surface = makeCylinder(base, Vec3(0, 0, 1), radius, height, angles, kTolerance);
    c.mesh = meshStructured(*c.surface, SideParameters::uniform(around, along), kTolerance);
    return c;
}

int insideCount(const std::vector<RegionSide>& sides) {
    int n = 0;
    for (RegionSide s : sides) n += s == RegionSide::Inside ? 1 : 0;
    return n;
}

}  // namespace

TEST(IntersectMixed, ExactCylinderThroughFacetedSphereGivesNodesOnBothAndTwoLoopsOnEach) {
    const FacetMesh sphere = shellforge::testing::icosphere(Vec3::Zero(), 1.0, 4);  // 5120 facets
    ShellMesh faceted = facetedShell(sphere);
    Cylinder cyl = cylinder(Vec3(0.05, 0.02, -2.0), 0.5, 4.0, 64, 32);
    const double size = std::sqrt(2.0 * 2.0 * 2 + 4.0 * 4.0);
    const MixedIntersectOutcome out =
        intersectFacetedWithExact("ball", faceted, "column", *cyl.surface, cyl.mesh, IntersectParameters{});
    ASSERT_EQ(out.intersect.curves.size(), 2u);  // where the column enters and leaves the ball
    for (const auto& c : out.intersect.curves) EXPECT_TRUE(c.closed);
    expectNodesOnBoth(out, *cyl.surface, sphere, size);
    for (const auto& c : out.intersect.curves)
        for (const Vec3& p : c.points) EXPECT_NEAR(std::hypot(p.x() - 0.05, p.y() - 0.02), 0.5, 1e-12 * size);
    EXPECT_EQ(trimmingLoops(faceted), 2);
    EXPECT_EQ(trimmingLoops(cyl.mesh), 2);
    expectManifold(faceted);
    expectManifold(cyl.mesh);
    shellforge::testing::expectValidMesh(cyl.mesh, cyl.surface.get(), shellforge::testing::kAnyTopology, 2, 0.0);
    EXPECT_EQ(faceted.regions().size(), 3u);  // two caps and the belt
    EXPECT_EQ(cyl.mesh.regions().size(), 3u);  // below, inside and above the ball
    EXPECT_EQ(insideCount(out.sideExact), 1);
    // The faceted regions against an open cylinder: the caps are inside its (generalized) winding.
    EXPECT_EQ(out.sideFaceted.size(), 3u);
    EXPECT_GT(out.splitFacets, 0);
    // The band on the cylinder: every element far from a sliver after smoothing.
    EXPECT_GT(out.intersect.bandAfter.count, 0u);
    // Where the curve passes close to a facet corner its two crossings are close together, and
    // the band's triangles at that short segment are as thin as it is short (said in a warning).
    EXPECT_GT(out.intersect.bandAfter.min, 0.01);
    EXPECT_GT(out.intersect.bandAfter.mean, 0.7);
    // The facets' pieces are not smoothed (the facets stay as they are): thin where the curve
    // passes a corner, and said so.
    EXPECT_GT(out.facetQuality.count, std::size_t(out.splitFacets));
    EXPECT_GT(out.facetQuality.mean, 0.5);
    bool facetWarning = false;
    for (const auto& w : out.intersect.warnings) facetWarning |= w.find("surface \"ball\": facets split") != std::string::npos;
    EXPECT_EQ(facetWarning, out.facetQuality.min < 0.05);
    std::cout << "band alpha min " << out.intersect.bandAfter.min << " mean " << out.intersect.bandAfter.mean
              << "; max node distance to S " << out.maxDistanceToSurface << ", to facet plane "
              << out.maxDistanceToFacetPlane << "; nodes " << out.intersect.curves[0].points.size() << "+"
              << out.intersect.curves[1].points.size() << "; " << out.intersect.totalSeconds << " s\n";
    for (int r = 0; r < 3; ++r) expectManifoldWithoutRegion(faceted, r);
    for (int r = 0; r < 3; ++r) expectManifoldWithoutRegion(cyl.mesh, r);
}

TEST(IntersectMixed, TiltedCylindersThroughAFacetedUvSphereGiveNodesOnBothAndClosedLoops) {
    const FacetMesh sphere = shellforge::testing::uvSphere(Vec3(0.01, -0.02, 0.03), 1.0, 48, 24);
    for (const double tilt : {0.0, 0.1, 0.35, 0.6}) {
        SCOPED_TRACE(tilt);
        ShellMesh faceted = facetedShell(sphere);
        Cylinder cyl;
        const Vec3 axis(std::sin(tilt), 0.3 * std::sin(tilt), std::cos(tilt));
        cyl.surface = makeCylinder(Vec3(0.1, 0.05, 0.0) - 2.0 * axis.normalized(), axis, 0.45, 4.0, std::nullopt, kTolerance);
        cyl.mesh = meshStructured(*cyl.surface, SideParameters::uniform(48, 40), kTolerance);
        const MixedIntersectOutcome out =
            intersectFacetedWithExact("ball", faceted, "column", *cyl.surface, cyl.mesh, IntersectParameters{});
        ASSERT_EQ(out.intersect.curves.size(), 2u);
        expectNodesOnBoth(out, *cyl.surface, sphere, 5.0);
        EXPECT_EQ(trimmingLoops(faceted), 2);
        EXPECT_EQ(trimmingLoops(cyl.mesh), 2);
        expectManifold(faceted);
        expectManifold(cyl.mesh);
        EXPECT_EQ(faceted.regions().size(), 3u);
        EXPECT_EQ(cyl.mesh.regions().size(), 3u);
        EXPECT_EQ(insideCount(out.sideExact), 1);
        EXPECT_GT(out.intersect.bandAfter.min, 0.0);
    }
}

TEST(IntersectMixed, PlaneThroughFacetedBoxCutsOneLoopOnEach) {
    const FacetMesh box = shellforge::testing::box(Vec3(0, 0, 0), Vec3(1, 1, 1));
    ShellMesh faceted = facetedShell(box);
    const auto plane = makePlane(Vec3(-0.5, -0.5, 0.3), Vec3(2, 0, 0), Vec3(0, 2, 0), kTolerance);
    ShellMesh planeMesh = meshStructured(*plane, SideParameters::uniform(16, 16), kTolerance);
    const MixedIntersectOutcome out =
        intersectFacetedWithExact("box", faceted, "deck", *plane, planeMesh, IntersectParameters{});
    ASSERT_EQ(out.intersect.curves.size(), 1u);
    expectNodesOnBoth(out, *plane, box, std::sqrt(3.0) * 2);
    for (const Vec3& p : out.intersect.curves[0].points) EXPECT_NEAR(p.z(), 0.3, 1e-14);
    EXPECT_EQ(trimmingLoops(faceted), 1);
    EXPECT_EQ(trimmingLoops(planeMesh), 1);
    expectManifold(faceted);
    expectManifold(planeMesh);
    EXPECT_EQ(faceted.regions().size(), 2u);
    EXPECT_EQ(planeMesh.regions().size(), 2u);
    EXPECT_EQ(insideCount(out.sideExact), 1);  // the square inside the box
    EXPECT_EQ(out.splitFacets, 8);             // the two triangles of each side face
    EXPECT_GT(out.intersect.bandAfter.min, 0.2);
    expectManifoldWithoutRegion(faceted, 0);
    expectManifoldWithoutRegion(planeMesh, 0);
}

TEST(IntersectMixed, APlaneHalfwayIntoAFacetedBoxGivesAnOpenCurveAcrossThePlane) {
    const FacetMesh box = shellforge::testing::box(Vec3(0, 0, 0), Vec3(1, 1, 1));
    ShellMesh faceted = facetedShell(box);
    // x from -0.5 to 0.6: the plane's border x = 0.6 runs through the box.
    const auto plane = makePlane(Vec3(-0.5, -0.5, 0.3), Vec3(1.1, 0, 0), Vec3(0, 2, 0), kTolerance);
    ShellMesh planeMesh = meshStructured(*plane, SideParameters::uniform(11, 20), kTolerance);
    const MixedIntersectOutcome out =
        intersectFacetedWithExact("box", faceted, "deck", *plane, planeMesh, IntersectParameters{});
    ASSERT_EQ(out.intersect.curves.size(), 1u);
    const auto& c = out.intersect.curves[0];
    EXPECT_FALSE(c.closed);
    expectNodesOnBoth(out, *plane, box, 4.0);
    EXPECT_NEAR(c.points.front().x(), 0.6, 1e-14);
    EXPECT_NEAR(c.points.back().x(), 0.6, 1e-14);
    expectManifold(faceted);
    expectManifold(planeMesh);
    EXPECT_EQ(faceted.regions().size(), 1u);
    EXPECT_EQ(planeMesh.regions().size(), 2u);
    EXPECT_EQ(insideCount(out.sideExact), 1);
    EXPECT_GT(out.intersect.bandAfter.min, 0.1);
}

TEST(IntersectMixed, ACylinderMissingTheFacetsWarnsAndChangesNothing) {
    ShellMesh faceted = facetedShell(shellforge::testing::icosphere(Vec3::Zero(), 1.0, 2));
    Cylinder cyl = cylinder(Vec3(3, 0, -1), 0.5, 2.0, 16, 8);
    const ShellMesh facetedBefore = faceted, cylinderBefore = cyl.mesh;
    const MixedIntersectOutcome out =
        intersectFacetedWithExact("ball", faceted, "column", *cyl.surface, cyl.mesh, IntersectParameters{});
    EXPECT_TRUE(out.intersect.curves.empty());
    ASSERT_EQ(out.intersect.warnings.size(), 1u);
    EXPECT_NE(out.intersect.warnings[0].find("do not intersect"), std::string::npos);
    expectSameFaceted(faceted, facetedBefore);
    shellforge::testing::expectIdenticalMesh(cyl.mesh, cylinderBefore);
}

TEST(IntersectMixed, AHalfCylinderGivesOpenCurvesEndingOnItsStraightBorders) {
    const FacetMesh sphere = shellforge::testing::icosphere(Vec3::Zero(), 1.0, 3);
    ShellMesh faceted = facetedShell(sphere);
    // Half a cylinder: the curves run into its straight borders u = 0 and u = 1.
    Cylinder cyl = cylinder(Vec3(0.03, 0.01, -2), 0.5, 4.0, 24, 32, std::array<double, 2>{0.0, 180.0});
    const MixedIntersectOutcome out =
        intersectFacetedWithExact("ball", faceted, "column", *cyl.surface, cyl.mesh, IntersectParameters{});
    ASSERT_EQ(out.intersect.curves.size(), 2u);
    expectNodesOnBoth(out, *cyl.surface, sphere, 5.0);
    for (const auto& c : out.intersect.curves) {
        EXPECT_FALSE(c.closed);
        // One end on each straight border of the half cylinder.
        const double u0 = c.uvB.front().x(), u1 = c.uvB.back().x();
        EXPECT_NEAR(std::min(u0, u1), 0.0, 1e-14);
        EXPECT_NEAR(std::max(u0, u1), 1.0, 1e-14);
    }
    expectManifold(faceted);
    expectManifold(cyl.mesh);
    EXPECT_EQ(faceted.regions().size(), 1u);   // open arcs do not cut the sphere apart
    EXPECT_EQ(cyl.mesh.regions().size(), 3u);  // below, inside and above the ball
    EXPECT_EQ(insideCount(out.sideExact), 1);
    EXPECT_GT(out.intersect.bandAfter.min, 0.0);
}

TEST(IntersectMixed, ALoopInsideOneFacetIsRefusedNamingTheSurfacesAndLeavesBothMeshesAsTheyWere) {
    ShellMesh faceted = facetedShell(shellforge::testing::box(Vec3(0, 0, 0), Vec3(1, 1, 1)));
    // A thin column along x through the middle of two big faces, crossing none of their edges.
    Cylinder cyl;
    cyl.surface = makeCylinder(Vec3(-1, 0.25, 0.7), Vec3(1, 0, 0), 0.1, 3.0, std::nullopt, kTolerance);
    cyl.mesh = meshStructured(*cyl.surface, SideParameters::uniform(16, 12), kTolerance);
    const ShellMesh facetedBefore = faceted, cylinderBefore = cyl.mesh;
    try {
        intersectFacetedWithExact("box", faceted, "column", *cyl.surface, cyl.mesh, IntersectParameters{});
        ADD_FAILURE() << "no error";
    } catch (const IntersectionError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("\"box\" (faceted) and \"column\""), std::string::npos) << what;
        EXPECT_NE(what.find("not supported yet"), std::string::npos) << what;
    }
    expectSameFaceted(faceted, facetedBefore);
    shellforge::testing::expectIdenticalMesh(cyl.mesh, cylinderBefore);
}

namespace {

// The sphere as an OBJ file, for the model-file tests.
void writeObj(const FacetMesh& m, const fs::path& file) {
    std::ofstream out(file);
    out.precision(17);
    for (const Vec3& p : m.points) out << "v " << p.x() << " " << p.y() << " " << p.z() << "\n";
    for (const auto& t : m.triangles) out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
}

Evaluation evaluateText(const std::string& text, const fs::path& file) {
    std::ofstream(file) << text;
    EvaluateOptions o;
    o.fileName = file.string();
    return evaluateModel(readModelFile(file.string()), o);
}

std::string mixedModel(const std::string& first, const std::string& second, const std::string& more) {
    return R"({"shellforge": 1,
      "materials": {"steel": {"E": 2.1e11, "nu": 0.3, "rho": 7850}},
      "surfaces": {
        "ball": {"type": "mesh", "file": "ball.obj"},
        "column": {"type": "cylinder", "center": [0.05, 0.02, -2], "axis": [0, 0, 1], "radius": 0.5, "height": 4,
                   "segments": [64, 32]}},
      "operations": [{"op": "intersect", "surfaces": [")" +
           first + R"(", ")" + second + R"("]})" + more + "]}";
}

}  // namespace

TEST(IntersectMixed, TheModelFileIntersectsEitherOrderAndRegionsCanBeRemovedAndGivenAttributes) {
    const fs::path dir = fs::temp_directory_path() / "shellforge_intersect_mixed";
    fs::remove_all(dir);
    fs::create_directories(dir);
    writeObj(shellforge::testing::icosphere(Vec3::Zero(), 1.0, 3), dir / "ball.obj");
    const std::string after = R"(,
        {"op": "remove_region", "surface": "column", "near": [0.55, 0.02, 0]},
        {"op": "remove_region", "surface": "ball", "near": [0, 0, 1]},
        {"op": "set_attributes", "surface": "ball", "near": [1, 0, 0], "attributes": {"material": "steel", "thickness": 0.02}})";
    for (const bool facetedFirst : {true, false}) {
        const std::string text = facetedFirst ? mixedModel("ball", "column", after) : mixedModel("column", "ball", after);
        const Evaluation ev = evaluateText(text, dir / "m.json");
        const OperationResult& op = ev.operations[0];
        ASSERT_TRUE(op.intersect);
        ASSERT_TRUE(op.facetIntersect);
        ASSERT_EQ(op.intersect->curves.size(), 2u);
        // (u,v) given for the exact side only, in the operation's order.
        for (const auto& c : op.intersect->curves) {
            EXPECT_EQ(c.uvA.empty(), facetedFirst);
            EXPECT_EQ(c.uvB.empty(), !facetedFirst);
        }
        const ShellMesh& ball = ev.findSurface("ball")->mesh;
        const ShellMesh& column = ev.findSurface("column")->mesh;
        EXPECT_EQ(ball.regions().size(), 3u);
        EXPECT_EQ(column.regions().size(), 3u);
        int removedBall = 0, removedColumn = 0, steel = 0;
        for (const Region& r : ball.regions()) {
            removedBall += r.removed;
            steel += r.attributes.material && *r.attributes.material == "steel";
        }
        for (const Region& r : column.regions()) removedColumn += r.removed;
        EXPECT_EQ(removedBall, 1);
        EXPECT_EQ(removedColumn, 1);
        EXPECT_EQ(steel, 1);
        // The column's region inside the ball is the one removed, and it is classified inside.
        const auto& columnSides = facetedFirst ? op.facetIntersect->sideB : op.facetIntersect->sideA;
        for (const Region& r : column.regions())
            EXPECT_EQ(r.removed, columnSides[std::size_t(r.id)] == RegionSide::Inside) << r.id;
        expectManifold(buildFacetShell(keptFacets(ball)).mesh);
        expectManifold(buildFacetShell(keptFacets(column)).mesh);
        const std::string report = reportJson(readModelFile((dir / "m.json").string()), ev, {}, 0.0, {});
        EXPECT_NE(report.find("\"region_sides\""), std::string::npos);
        EXPECT_NE(report.find("\"band_quality_after_smoothing\""), std::string::npos);
    }
}

// Figures for the README: a 20k-facet sphere and a 64 x 32 cylinder (printed, not asserted).
TEST(IntersectMixed, FiguresForATwentyThousandFacetSphere) {
    const FacetMesh sphere = shellforge::testing::icosphere(Vec3::Zero(), 1.0, 5);  // 20480 facets
    ShellMesh faceted = facetedShell(sphere);
    Cylinder cyl = cylinder(Vec3(0.05, 0.02, -2.0), 0.5, 4.0, 64, 32);
    const auto start = SteadyClock::now();
    const MixedIntersectOutcome out =
        intersectFacetedWithExact("ball", faceted, "column", *cyl.surface, cyl.mesh, IntersectParameters{});
    const double seconds = secondsSince(start);
    ASSERT_EQ(out.intersect.curves.size(), 2u);
    expectManifold(faceted);
    expectManifold(cyl.mesh);
    EXPECT_EQ(trimmingLoops(faceted), 2);
    EXPECT_EQ(trimmingLoops(cyl.mesh), 2);
    EXPECT_LE(out.maxDistanceToSurface, 1e-12 * 5.0);
    EXPECT_LE(out.maxDistanceToFacetPlane, 1e-12 * 5.0);
    std::cout << "20480 facets x 64x32 cylinder: " << seconds << " s (imprint " << out.imprintSeconds << ", newton "
              << out.newtonSeconds << ", facets " << out.facetSeconds << ", band " << out.intersect.trimSeconds
              << "); nodes " << out.intersect.curves[0].points.size() + out.intersect.curves[1].points.size()
              << "; split facets " << out.splitFacets << "; band alpha min " << out.intersect.bandAfter.min << " mean "
              << out.intersect.bandAfter.mean << "; facet pieces alpha min " << out.facetQuality.min << " mean "
              << out.facetQuality.mean << "; max distance to S " << out.maxDistanceToSurface
              << ", to facet plane " << out.maxDistanceToFacetPlane << "\n";
}
