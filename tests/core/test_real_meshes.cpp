// Meshes nobody here made: data files of Debian's libcgal-demo (scripts/setup installs it; the
// build extracts a few of them, see tests/core/CMakeLists.txt) read, repaired and combined as a
// user's file would be: their topology as known, the volume identities of Booleans over random
// rigid placements, and an open shell with holes partitioned by a closed solid.
#include <gtest/gtest.h>

#include <filesystem>
#include <iomanip>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>

#include "facet_shapes.h"
#include "io/facet_readers.h"
#include "mesh/facet_repair.h"
#include "model/document.h"
#include "model/model.h"
#include "ops/mesh_boolean.h"

namespace shellforge {
namespace {

std::string realMesh(const std::string& name) {
    return std::string(SHELLFORGE_REAL_MESHES_DIR) + "/data/meshes/" + name;
}

// Read and repaired exactly as a "type": "mesh" surface is (weld tolerance 0: the files are
// indexed meshes).
RepairedFacets load(const std::string& name) {
    const std::string path = realMesh(name);
    if (!std::filesystem::exists(path))
        throw std::runtime_error(path + " is missing: scripts/setup installs libcgal-demo, whose data the "
                                        "build extracts when it configures (re-run cmake after setup)");
    return repairFacets(readPolygonSoup(path), 0.0);
}

int eulerCharacteristic(const FacetMesh& m) {
    std::set<std::pair<int, int>> edges;
    for (const auto& t : m.triangles)
        for (int k = 0; k < 3; ++k) {
            const int a = t[std::size_t(k)], b = t[std::size_t((k + 1) % 3)];
            edges.emplace(std::min(a, b), std::max(a, b));
        }
    return int(m.points.size()) - int(edges.size()) + int(m.triangles.size());
}

// Each directed edge once and its reverse once: closed, manifold, consistently oriented.
int badEdges(const FacetMesh& m) {
    std::map<std::pair<int, int>, int> directed;
    for (const auto& t : m.triangles)
        for (int k = 0; k < 3; ++k) ++directed[{t[std::size_t(k)], t[std::size_t((k + 1) % 3)]}];
    int bad = 0;
    for (const auto& [e, n] : directed) {
        const auto reverse = directed.find({e.second, e.first});
        if (n != 1 || reverse == directed.end() || reverse->second != 1) ++bad;
    }
    return bad;
}

// The result's faces as a soup, through the same repair a file gets: it must find nothing.
FacetImportReport reportOf(const FacetMesh& m) {
    PolygonSoup soup;
    soup.points = m.points;
    for (const auto& t : m.triangles) {
        soup.corners.insert(soup.corners.end(), t.begin(), t.end());
        soup.offsets.push_back(int(soup.corners.size()));
        soup.polygonPlace.push_back(-1);
    }
    return repairFacets(soup, 0.0).report;
}

Eigen::Matrix3d rotation(double angle, const Vec3& axis) {
    return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

Vec3 centreOf(const FacetMesh& m) {
    Vec3 lo = m.points.front(), hi = lo;
    for (const Vec3& p : m.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    return 0.5 * (lo + hi);
}

double diagonalOf(const FacetMesh& m) {
    Vec3 lo = m.points.front(), hi = lo;
    for (const Vec3& p : m.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    return (hi - lo).norm();
}

TEST(RealMeshes, ImportWithTheirKnownTopology) {
    // eight.off: a closed surface of genus 2 (Euler characteristic -2).
    const RepairedFacets eight = load("eight.off");
    EXPECT_TRUE(eight.report.closed);
    EXPECT_EQ(eight.report.components, 1);
    EXPECT_EQ(eight.report.boundaryLoops, 0);
    EXPECT_EQ(eight.report.selfIntersections, 0);
    EXPECT_EQ(eulerCharacteristic(eight.mesh), -2);
    ASSERT_TRUE(eight.report.volume.has_value());
    EXPECT_GT(*eight.report.volume, 0.0);
    // blobby.off: closed, a sphere's topology.
    const RepairedFacets blobby = load("blobby.off");
    EXPECT_TRUE(blobby.report.closed);
    EXPECT_EQ(eulerCharacteristic(blobby.mesh), 2);
    // blobby_3cc.off: three separate pieces.
    EXPECT_EQ(load("blobby_3cc.off").report.components, 3);
    // cube-ouvert.off: a cube with one side open: one boundary loop, no volume.
    const RepairedFacets open = load("cube-ouvert.off");
    EXPECT_FALSE(open.report.closed);
    EXPECT_EQ(open.report.boundaryLoops, 1);
    EXPECT_FALSE(open.report.volume.has_value());
    // elephant-with-holes.off: open where the holes are, 1353 boundary edges; 65 of its points
    // repeat another's coordinates exactly (both counted with a script reading the file), and
    // welding them joins fans of faces at those points: non-manifold vertices, reported.
    const RepairedFacets elephant = load("elephant-with-holes.off");
    EXPECT_FALSE(elephant.report.closed);
    EXPECT_GE(elephant.report.boundaryLoops, 2);
    EXPECT_EQ(elephant.report.boundaryEdges, 1353);
    EXPECT_EQ(elephant.report.verticesWelded, 65);
    EXPECT_GT(elephant.report.nonManifoldVertices, 0);
    EXPECT_EQ(elephant.report.components, 1);
}

// V(A u B) + V(A n B) = V(A) + V(B) and V(A - B) = V(A) - V(A n B), every result closed,
// manifold and free of self-intersections, for a genus-2 surface against itself and against a
// blob scaled to its size, at random rigid placements.
TEST(RealMeshes, BooleansOfRealSolidsKeepTheVolumeIdentities) {
    const FacetMesh eight = load("eight.off").mesh;
    const FacetMesh blobby = load("blobby.off").mesh;
    const Vec3 centre = centreOf(eight);
    const double size = diagonalOf(eight);
    const FacetMesh blob = testing::transformed(blobby, (size / diagonalOf(blobby)) * Eigen::Matrix3d::Identity(),
                                                centreOf(blobby), centre - centreOf(blobby));
    std::mt19937 rng(17122026);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int placement = 0; placement < 6; ++placement) {
        SCOPED_TRACE(placement);
        const Vec3 axis(unit(rng), unit(rng), unit(rng));
        const FacetMesh b = testing::transformed(placement % 2 == 0 ? eight : blob, rotation(3.0 * unit(rng), axis),
                                                 centre, 0.25 * size * Vec3(unit(rng), unit(rng), unit(rng)));
        const double va = meshVolume(eight), vb = meshVolume(b);
        const BooleanResult u = booleanMeshes(eight, b, BooleanOperation::Union);
        const BooleanResult i = booleanMeshes(eight, b, BooleanOperation::Intersection);
        const BooleanResult d = booleanMeshes(eight, b, BooleanOperation::Difference);
        const double scale = std::max(va, vb);
        EXPECT_NEAR(u.volume + i.volume, va + vb, 1e-9 * scale);
        EXPECT_NEAR(d.volume, va - i.volume, 1e-9 * scale);
        EXPECT_GT(i.volume, 0.0);  // the placements overlap
        for (const BooleanResult* r : {&u, &i, &d}) {
            ASSERT_FALSE(r->mesh.triangles.empty());
            EXPECT_TRUE(r->closed);
            EXPECT_EQ(badEdges(r->mesh), 0);
            const FacetImportReport report = reportOf(r->mesh);
            EXPECT_EQ(report.selfIntersections, 0);
            EXPECT_EQ(report.nonManifoldEdges, 0);
            EXPECT_TRUE(report.closed);
        }
    }
}

// An open shell with holes against a closed box: the part inside and the part outside
// partition the shell, so their areas add up to the shell's.
TEST(RealMeshes, AnOpenShellWithHolesIsPartitionedByAClosedSolid) {
    const FacetMesh elephant = load("elephant-with-holes.off").mesh;
    const Vec3 centre = centreOf(elephant);
    const double size = diagonalOf(elephant);
    const Vec3 half = Vec3::Constant(0.3 * size);
    const FacetMesh box = testing::transformed(testing::box(centre - half, centre + half),
                                               rotation(0.4, Vec3(1, 2, 3)), centre, Vec3(0.05 * size, 0.0, 0.0));
    const BooleanResult inside = booleanMeshes(elephant, box, BooleanOperation::Intersection);
    const BooleanResult outside = booleanMeshes(elephant, box, BooleanOperation::Difference);
    ASSERT_FALSE(inside.mesh.triangles.empty());
    ASSERT_FALSE(outside.mesh.triangles.empty());
    // The open operand's pieces are classified by a fractional winding number: said, not silent.
    ASSERT_FALSE(inside.warnings.empty());
    EXPECT_NE(inside.warnings[0].find("not closed"), std::string::npos) << inside.warnings[0];
    // Intersection keeps a's part inside b and b's part inside a (the box walls inside the
    // elephant's fractional winding): count only a's faces.
    auto areaFromA = [](const BooleanResult& r) {
        double area = 0.0;
        for (std::size_t t = 0; t < r.mesh.triangles.size(); ++t)
            if (r.source[t] == MeshSource::A) area += meshArea(FacetMesh{r.mesh.points, {r.mesh.triangles[t]}});
        return area;
    };
    const double whole = meshArea(elephant), in = areaFromA(inside), out = areaFromA(outside);
    EXPECT_GT(in, 0.05 * whole);
    EXPECT_GT(out, 0.05 * whole);
    EXPECT_NEAR(in + out, whole, 1e-9 * whole);
}

// An exact cylinder through the real blob, as a user's model has it (a "mesh" surface reading
// the file): the curves lie on the cylinder, and the pieces alternate outside and inside.
TEST(RealMeshes, AnExactColumnThroughARealBlob) {
    const FacetMesh blobby = load("blobby.off").mesh;
    const Vec3 c = centreOf(blobby);
    const double size = diagonalOf(blobby), radius = 0.08 * size;
    auto number = [](double x) {
        std::ostringstream out;
        out << std::setprecision(17) << x;
        return out.str();
    };
    const std::string json = R"({"shellforge": 1, "surfaces": {
        "blob": {"type": "mesh", "file": ")" + realMesh("blobby.off") + R"("},
        "column": {"type": "cylinder", "center": [)" + number(c.x() + 0.013 * size) + ", " +
                             number(c.y() - 0.007 * size) + ", " + number(c.z() - size) + R"(], "axis": [0, 0, 1],
                   "radius": )" + number(radius) + R"(, "height": )" + number(2.0 * size) + R"(,
                   "segments": [48, 60]}},
        "operations": [{"op": "intersect", "surfaces": ["blob", "column"]}]})";
    const Evaluation ev = evaluateModel(parseModel(json, "blob_column.json"));
    ASSERT_TRUE(ev.operations[0].intersect && ev.operations[0].facetIntersect);
    const IntersectOutcome& x = *ev.operations[0].intersect;
    const int curves = int(x.curves.size());
    ASSERT_GE(curves, 2);
    EXPECT_EQ(curves % 2, 0);  // in and out again along a line through a closed blob
    const Vec3 axisPoint(c.x() + 0.013 * size, c.y() - 0.007 * size, 0.0);
    for (const auto& curve : x.curves) {
        EXPECT_TRUE(curve.closed);
        for (const Vec3& p : curve.points)
            EXPECT_NEAR(std::hypot(p.x() - axisPoint.x(), p.y() - axisPoint.y()), radius, 1e-9 * size);
    }
    // k loops round the column cut it into k + 1 pieces and the blob (a sphere's topology) too.
    EXPECT_EQ(int(ev.findSurface("column")->mesh.regions().size()), curves + 1);
    EXPECT_EQ(int(ev.findSurface("blob")->mesh.regions().size()), curves + 1);
    int inside = 0;
    for (RegionSide side : ev.operations[0].facetIntersect->sideB) inside += side == RegionSide::Inside ? 1 : 0;
    EXPECT_EQ(inside, curves / 2);
}

}  // namespace
}  // namespace shellforge
