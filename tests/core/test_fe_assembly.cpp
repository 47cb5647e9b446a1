#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <filesystem>
#include <map>
#include <set>

#include "model/document.h"
#include "model/fe_assembly.h"
#include "model/model.h"

using namespace shellforge;
namespace fs = std::filesystem;

namespace {

Model example(const std::string& name) {
    return readModelFile((fs::path(SHELLFORGE_SOURCE_DIR) / "resources/examples" / (name + ".json")).string());
}

// An untrimmed cylinder of radius 1 about z, 16 x 8.
const char* kCylinder = R"({"shellforge": 1,
  "surfaces": {"shell": {"type": "cylinder", "center": [0,0,0], "axis": [0,0,1], "radius": 1,
                         "height": 2, "segments": [16, 8]}}})";

// The cylinder with two materials.
Model cylinderModel() {
    Model model = parseModel(kCylinder, "m.json");
    model.materials.push_back({"S355", 2.1e11, 0.3, 7850.0, std::nullopt});
    model.materials.push_back({"AL", 7e10, 0.33, std::nullopt, std::nullopt});
    return model;
}

double fromZ(const Vec3& p) { return std::hypot(p.x(), p.y()); }
double fromX(const Vec3& p) { return std::hypot(p.y(), p.z()); }

// Corner node pair of an element's side k, lower first.
std::pair<int, int> side(const FeElement& e, int k) {
    const int n = cornerCount(e.shape);
    const int a = e.nodes[std::size_t(k)], b = e.nodes[std::size_t((k + 1) % n)];
    return {std::min(a, b), std::max(a, b)};
}

bool hasMidSides(ElementShape s) { return nodeCount(s) > cornerCount(s); }

// Conformity by corner node pairs: a side is used by at most `maxUses` elements (two, three
// where a plate meets a plate that goes on beyond the junction) and, with mid-side nodes, all
// give it the same one. Returns side -> number of elements using it.
std::map<std::pair<int, int>, int> expectConforming(const FeModel& fe, int maxUses = 2) {
    std::map<std::pair<int, int>, int> uses;
    std::map<std::pair<int, int>, int> midOf;
    for (const FeElement& e : fe.elements) {
        const int n = cornerCount(e.shape);
        for (int k = 0; k < n; ++k) {
            const auto s = side(e, k);
            EXPECT_LE(++uses[s], maxUses) << "side " << s.first << "-" << s.second;
            if (!hasMidSides(e.shape)) continue;
            const int mid = e.nodes[std::size_t(n + k)];
            auto [it, added] = midOf.emplace(s, mid);
            EXPECT_EQ(it->second, mid) << "two mid-side nodes on side " << s.first << "-" << s.second;
        }
    }
    return uses;
}

// Elements of one group are contiguous and the groups come in order.
void expectGrouped(const FeModel& fe) {
    for (std::size_t i = 1; i < fe.elements.size(); ++i) EXPECT_LE(fe.elements[i - 1].group, fe.elements[i].group);
}

Vec3 polygonNormal(const FeModel& fe, const FeElement& e) {
    Vec3 n = Vec3::Zero();
    const int c = cornerCount(e.shape);
    for (int k = 0; k < c; ++k)
        n += fe.nodes[std::size_t(e.nodes[std::size_t(k)])].cross(fe.nodes[std::size_t(e.nodes[std::size_t((k + 1) % c)])]);
    return n;
}

}  // namespace

TEST(FeAssembly, CylinderQuadsAreTheGridCellsCounterClockwise) {
    const Model model = cylinderModel();
    const Evaluation ev = evaluateModel(model);
    const ShellMesh& mesh = ev.surfaces[0].mesh;
    FeMeshMap map;
    const FeModel fe = assembleFeMesh(model, ev, {}, ElementShape::Quad4, "m.json", &map);
    ASSERT_EQ(mesh.faceCount(), 2u * 16u * 8u);
    ASSERT_EQ(fe.elements.size(), mesh.faceCount() / 2);
    EXPECT_EQ(fe.nodes.size(), mesh.vertexCount());
    for (std::size_t i = 0; i < fe.elements.size(); ++i) {
        const FeElement& e = fe.elements[i];
        ASSERT_EQ(e.shape, ElementShape::Quad4);
        // Outward (su x sv) and convex: every corner turns the same way.
        Vec3 centre = Vec3::Zero();
        for (int k = 0; k < 4; ++k) centre += 0.25 * fe.nodes[std::size_t(e.nodes[std::size_t(k)])];
        const Vec3 outward(centre.x(), centre.y(), 0.0);
        for (int k = 0; k < 4; ++k) {
            const Vec3& a = fe.nodes[std::size_t(e.nodes[std::size_t((k + 3) % 4)])];
            const Vec3& b = fe.nodes[std::size_t(e.nodes[std::size_t(k)])];
            const Vec3& c = fe.nodes[std::size_t(e.nodes[std::size_t((k + 1) % 4)])];
            EXPECT_GT((b - a).cross(c - b).dot(outward), 0.0) << "element " << i << " corner " << k;
        }
        // The same way round as the mesh's two faces, whose corners are its corners.
        const FeMeshMap::ElementSource& source = map.elements[i];
        ASSERT_GE(source.faces[1], 0);
        std::set<int> corners(e.nodes.begin(), e.nodes.begin() + 4), ofFaces;
        for (int f : source.faces) {
            const auto fh = mesh.mesh().face_handle(f);
            std::vector<Vec3> p;
            for (auto v : mesh.mesh().fv_range(fh)) {
                p.push_back(mesh.position(v));
                ofFaces.insert(map.vertexNode[0][std::size_t(v.idx())]);
            }
            EXPECT_GT((p[1] - p[0]).cross(p[2] - p[0]).dot(polygonNormal(fe, e)), 0.0);
        }
        EXPECT_EQ(corners, ofFaces);
    }
    expectConforming(fe);
}

// A chord's middle is R(1 - cos(pi/16)) = 0.019 inside the cylinder; the mid-side nodes are on it,
// halfway between their corners (also across the seam), and the cell diagonals have none.
TEST(FeAssembly, CylinderMidSideNodesAreOnTheSurface) {
    const Model model = cylinderModel();
    const Evaluation ev = evaluateModel(model);
    const ShellMesh& mesh = ev.surfaces[0].mesh;
    for (ElementShape shape : {ElementShape::Tri6, ElementShape::Quad8}) {
        SCOPED_TRACE(nodeCount(shape));
        FeMeshMap map;
        const FeModel fe = assembleFeMesh(model, ev, {}, shape, "m.json", &map);
        const std::size_t diagonals = shape == ElementShape::Quad8 ? 16u * 8u : 0u;
        EXPECT_EQ(fe.nodes.size(), mesh.vertexCount() + mesh.edgeCount() - diagonals);
        double worst = 0.0;
        for (const FeElement& e : fe.elements) {
            ASSERT_EQ(e.shape, shape);
            const int n = cornerCount(shape);
            for (int k = 0; k < n; ++k) {
                const Vec3& m = fe.nodes[std::size_t(e.nodes[std::size_t(n + k)])];
                const Vec3& a = fe.nodes[std::size_t(e.nodes[std::size_t(k)])];
                const Vec3& b = fe.nodes[std::size_t(e.nodes[std::size_t((k + 1) % n)])];
                worst = std::max(worst, std::abs(fromZ(m) - 1.0));
                EXPECT_NEAR((m - a).norm(), (m - b).norm(), 1e-12);
                EXPECT_LT((m - a).norm(), (b - a).norm());
                EXPECT_NEAR(m.z(), 0.5 * (a.z() + b.z()), 1e-12);
            }
        }
        std::cout << "cylinder " << nodeCount(shape) << "-node: mid-side nodes within " << worst << " of R\n";
        EXPECT_LT(worst, 1e-12);
        int withNode = 0;
        for (auto ed : mesh.mesh().edges()) withNode += map.edgeNode[0][std::size_t(ed.idx())] >= 0;
        EXPECT_EQ(std::size_t(withNode), mesh.edgeCount() - diagonals);
        expectConforming(fe);
    }
}

TEST(FeAssembly, Tri3IsTheFlattenedMesh) {
    for (const char* name : {"tjoint_coarse", "deck_boss"}) {
        SCOPED_TRACE(name);
        const Evaluation ev = evaluateModel(example(name));
        const Model model = example(name);
        const IndexedMesh flat = flattenSurfaces(ev, {}, std::max(ev.tolerance, 1e-12));
        FeMeshMap map;
        const FeModel fe = assembleFeMesh(model, ev, {}, ElementShape::Tri3, name, &map);
        EXPECT_EQ(fe.nodes, flat.nodes);
        ASSERT_EQ(fe.groups.size(), flat.groups.size());
        for (std::size_t g = 0; g < fe.groups.size(); ++g) EXPECT_EQ(fe.groups[g].name, flat.groups[g].name);
        ASSERT_EQ(fe.elements.size(), flat.triangles.size());
        expectGrouped(fe);
        // Group by group, the flattened triangles in their order.
        std::vector<std::vector<std::array<int, 3>>> expected(flat.groups.size()), got(flat.groups.size());
        for (std::size_t t = 0; t < flat.triangles.size(); ++t)
            expected[std::size_t(flat.triangleGroup[t])].push_back(flat.triangles[t]);
        for (const FeElement& e : fe.elements) {
            ASSERT_EQ(e.shape, ElementShape::Tri3);
            got[std::size_t(e.group)].push_back({e.nodes[0], e.nodes[1], e.nodes[2]});
        }
        EXPECT_EQ(got, expected);
        ASSERT_EQ(map.elements.size(), fe.elements.size());
        EXPECT_EQ(map.elements[0].faces[1], -1);
    }
}

// The T joint: mid-side nodes on the intersection curve are on both cylinders, the deck is
// conforming across the two surfaces (the curve's sides are shared, no hanging nodes).
TEST(FeAssembly, TJointTri6IsConformingWithMidSidesOnBothCylinders) {
    const Model model = example("tjoint_coarse");
    const Evaluation ev = evaluateModel(model);
    FeMeshMap map;
    const FeModel fe = assembleFeMesh(model, ev, {}, ElementShape::Tri6, "tjoint_coarse.json", &map);
    int onCurve = 0;
    double worst = 0.0;
    for (std::size_t s = 0; s < ev.surfaces.size(); ++s) {
        const ShellMesh& mesh = ev.surfaces[s].mesh;
        for (auto e : mesh.mesh().edges()) {
            const int node = map.edgeNode[s][std::size_t(e.idx())];
            if (node < 0 || !(mesh.edgeFlags(e) & EdgeOnTrimming)) continue;
            const Vec3& p = fe.nodes[std::size_t(node)];
            worst = std::max({worst, std::abs(fromZ(p) - 1.0), std::abs(fromX(p) - 0.5)});
            ++onCurve;
        }
    }
    std::cout << "tjoint_coarse Tri6: " << onCurve << " trimming edges, mid-side nodes within " << worst
              << " of both cylinders\n";
    EXPECT_GT(onCurve, 20);
    EXPECT_LT(worst, 1e-9);
    // Every side on the curve is used by two elements, one of each cylinder.
    const auto uses = expectConforming(fe);
    int curveSides = 0;
    for (const FeElement& e : fe.elements)
        for (int k = 0; k < 3; ++k) {
            const Vec3& m = fe.nodes[std::size_t(e.nodes[std::size_t(3 + k)])];
            if (std::abs(fromZ(m) - 1.0) < 1e-9 && std::abs(fromX(m) - 0.5) < 1e-9) {
                ++curveSides;
                EXPECT_EQ(uses.at(side(e, k)), 2);
            }
        }
    // Each curve side is an edge of both meshes and a side of two elements.
    EXPECT_EQ(curveSides, onCurve);
    // No hanging node: a node of one element only (on the free boundary) lies on no other
    // element's side (the polygon corner - middle - corner).
    std::vector<int> elementsOf(fe.nodes.size(), 0);
    for (const FeElement& e : fe.elements)
        for (int k = 0; k < 6; ++k) ++elementsOf[std::size_t(e.nodes[std::size_t(k)])];
    const auto distanceToSegment = [](const Vec3& p, const Vec3& a, const Vec3& b) {
        const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
        return (a + t * (b - a) - p).norm();
    };
    int lonely = 0;
    for (std::size_t n = 0; n < fe.nodes.size(); ++n) {
        if (elementsOf[n] != 1) continue;
        ++lonely;
        for (const FeElement& e : fe.elements)
            for (int k = 0; k < 3; ++k) {
                const int a = e.nodes[std::size_t(k)], m = e.nodes[std::size_t(3 + k)], b = e.nodes[std::size_t((k + 1) % 3)];
                if (int(n) == a || int(n) == m || int(n) == b) continue;
                const double length = (fe.nodes[std::size_t(b)] - fe.nodes[std::size_t(a)]).norm();
                EXPECT_GT(std::min(distanceToSegment(fe.nodes[n], fe.nodes[std::size_t(a)], fe.nodes[std::size_t(m)]),
                                   distanceToSegment(fe.nodes[n], fe.nodes[std::size_t(m)], fe.nodes[std::size_t(b)])),
                          1e-6 * length);
            }
    }
    EXPECT_GT(lonely, 0);  // the free ends' mid-side nodes
}

// Quad-dominant: the grid cells the intersection left alone are quads, the re-meshed band along
// the curve is triangles.
TEST(FeAssembly, TJointQuad4IsQuadDominant) {
    const Model model = example("tjoint_coarse");
    const Evaluation ev = evaluateModel(model);
    const FeModel fe = assembleFeMesh(model, ev, {}, ElementShape::Quad4, "tjoint_coarse.json");
    std::size_t quads = 0, triangles = 0;
    double farthest = 0.0;  // of a triangle's centroid from the curve's nodes
    std::vector<Vec3> curve;
    for (const Vec3& p : fe.nodes)
        if (std::abs(fromZ(p) - 1.0) < 1e-9 && std::abs(fromX(p) - 0.5) < 1e-9) curve.push_back(p);
    ASSERT_FALSE(curve.empty());
    for (const FeElement& e : fe.elements) {
        if (e.shape == ElementShape::Quad4) {
            ++quads;
            continue;
        }
        ASSERT_EQ(e.shape, ElementShape::Tri3);
        ++triangles;
        const Vec3 c = (fe.nodes[std::size_t(e.nodes[0])] + fe.nodes[std::size_t(e.nodes[1])] + fe.nodes[std::size_t(e.nodes[2])]) / 3.0;
        double nearest = 1e300;
        for (const Vec3& p : curve) nearest = std::min(nearest, (p - c).norm());
        farthest = std::max(farthest, nearest);
    }
    std::cout << "tjoint_coarse Quad4: " << quads << " quads, " << triangles << " triangles, farthest triangle "
              << farthest << " from the curve\n";
    EXPECT_GT(quads, 2 * triangles);
    EXPECT_GT(triangles, 0u);
    // Within a few grid rows of the curve (the main cylinder's cells are 0.13 x 0.17).
    EXPECT_LT(farthest, 0.6);
    expectConforming(fe);
}

// The extruded part is off the surface: its mid-side nodes are straight middles (and finite,
// though its vertices have no (u,v)).
TEST(FeAssembly, ExtrudedPartHasStraightMiddles) {
    const Evaluation ev = evaluateModel(example("deck_boss"));
    const Model model = example("deck_boss");
    ASSERT_TRUE(ev.surfaces[0].extrudedBy);
    FeModel fe;
    ASSERT_NO_THROW(fe = assembleFeMesh(model, ev, {}, ElementShape::Tri6, "deck_boss.json"));
    int offDeck = 0;
    for (const FeElement& e : fe.elements)
        for (int k = 0; k < 3; ++k) {
            const Vec3& a = fe.nodes[std::size_t(e.nodes[std::size_t(k)])];
            const Vec3& b = fe.nodes[std::size_t(e.nodes[std::size_t((k + 1) % 3)])];
            const Vec3& m = fe.nodes[std::size_t(e.nodes[std::size_t(3 + k)])];
            ASSERT_TRUE(m.allFinite());
            EXPECT_LT((m - 0.5 * (a + b)).norm(), 1e-12);
            offDeck += std::abs(m.z()) > 1e-9;
        }
    EXPECT_GT(offDeck, 0);
    expectConforming(fe);
}

TEST(FeAssembly, GroupsCarryTheRegionsAttributes) {
    const Model model = cylinderModel();
    Evaluation ev = evaluateModel(model);
    RegionAttributes& a = ev.surfaces[0].mesh.regions()[0].attributes;
    a.material = "AL";
    a.thickness = 0.02;
    a.offset = 0.01;
    const FeModel fe = assembleFeMesh(model, ev, {"shell"}, ElementShape::Quad8, "m.json");
    ASSERT_EQ(fe.materials.size(), 2u);
    EXPECT_EQ(fe.materials[0].name, "S355");
    EXPECT_EQ(fe.materials[0].youngsModulus, 2.1e11);
    EXPECT_EQ(fe.materials[0].density, 7850.0);
    EXPECT_EQ(fe.materials[1].name, "AL");
    EXPECT_EQ(fe.materials[1].poissonRatio, 0.33);
    EXPECT_FALSE(fe.materials[1].density);
    ASSERT_EQ(fe.groups.size(), 1u);
    EXPECT_EQ(fe.groups[0].name, "shell_r0");
    EXPECT_EQ(fe.groups[0].material, 1);
    EXPECT_EQ(fe.groups[0].thickness, 0.02);
    EXPECT_EQ(fe.groups[0].offset, 0.01);

    // Unset attributes: no material, no thickness, offset 0; the other surfaces left out.
    const Model tjoint = example("tjoint_coarse");
    const Evaluation tev = evaluateModel(tjoint);
    FeMeshMap map;
    const FeModel branch = assembleFeMesh(tjoint, tev, {"branch"}, ElementShape::Tri3, "t.json", &map);
    ASSERT_EQ(branch.groups.size(), 1u);
    EXPECT_EQ(branch.groups[0].name.rfind("branch_r", 0), 0u);
    EXPECT_FALSE(branch.groups[0].material);
    EXPECT_FALSE(branch.groups[0].thickness);
    EXPECT_EQ(branch.groups[0].offset, 0.0);
    for (const auto& source : map.elements) EXPECT_EQ(tev.surfaces[std::size_t(source.surface)].name, "branch");
    for (int n : map.vertexNode[0]) EXPECT_EQ(n, -1);  // main is left out
}

TEST(FeAssembly, UndefinedMaterialIsAModelError) {
    const Model model = cylinderModel();
    Evaluation ev = evaluateModel(model);
    ev.surfaces[0].mesh.regions()[0].attributes.material = "steel";
    try {
        assembleFeMesh(model, ev, {}, ElementShape::Tri3, "m.json");
        FAIL() << "no error";
    } catch (const ModelError& e) {
        EXPECT_STREQ(e.what(), "m.json: surfaces.shell region 0: material \"steel\" is not defined in \"materials\"");
    }
}

// The platform (many surfaces, intersections) as Tri6: conforming, every element's nodes finite.
// Where a column meets the deck, and a brace a column, the plate goes on inside (its region
// there is kept): those sides have three elements.
TEST(FeAssembly, PlatformTri6IsConforming) {
    const Evaluation ev = evaluateModel(example("platform"));
    const Model model = example("platform");
    const auto start = std::chrono::steady_clock::now();
    const FeModel fe = assembleFeMesh(model, ev, {}, ElementShape::Tri6, "platform.json");
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::size_t faces = 0;
    for (const auto& s : ev.surfaces) faces += faceCounts(s.mesh).kept;
    std::cout << "platform Tri6: " << fe.elements.size() << " elements, " << fe.nodes.size() << " nodes in "
              << seconds << " s\n";  // printed, not asserted
    EXPECT_EQ(fe.elements.size(), faces);
    for (const Vec3& p : fe.nodes) ASSERT_TRUE(p.allFinite());
    const auto uses = expectConforming(fe, 3);
    const auto junction = std::count_if(uses.begin(), uses.end(), [](const auto& u) { return u.second == 3; });
    std::cout << "platform Tri6: " << junction << " sides at three-plate junctions\n";
    EXPECT_GT(junction, 0);

    const FeModel quads = assembleFeMesh(model, ev, {}, ElementShape::Quad8, "platform.json");
    const auto quadCount = std::count_if(quads.elements.begin(), quads.elements.end(),
                                         [](const FeElement& e) { return e.shape == ElementShape::Quad8; });
    std::cout << "platform Quad8: " << quadCount << " quads, " << quads.elements.size() - std::size_t(quadCount)
              << " triangles\n";
    EXPECT_EQ(std::size_t(quadCount) * 2 + (quads.elements.size() - std::size_t(quadCount)), faces);
    expectConforming(quads, 3);
    // Across the seam of a closed Coons tube (the pontoons) the unwrapped (u,v) middle lay
    // outside the domain and gave the seam's point: a mid-side node on a corner of its side,
    // half a chord off its middle, which CalculiX refuses ("size of estimated shell normal ...
    // is smaller than 1.e-10"). A quad whose corner smoothing moved across a crease of the
    // pontoon's section has its middle on the crease: 0.35 chord off, the most there is.
    double worst = 0.0, nearestCorner = 1.0;
    for (const FeElement& e : quads.elements) {
        if (e.shape != ElementShape::Quad8) continue;
        const int corners = cornerCount(e.shape);
        for (int k = 0; k < nodeCount(e.shape) - corners; ++k) {
            const Vec3& a = quads.nodes[std::size_t(e.nodes[std::size_t(k)])];
            const Vec3& b = quads.nodes[std::size_t(e.nodes[std::size_t((k + 1) % corners)])];
            const Vec3& mid = quads.nodes[std::size_t(e.nodes[std::size_t(corners + k)])];
            worst = std::max(worst, (mid - 0.5 * (a + b)).norm() / (b - a).norm());
            nearestCorner = std::min({nearestCorner, (mid - a).norm() / (b - a).norm(), (mid - b).norm() / (b - a).norm()});
        }
    }
    std::cout << "platform Quad8: mid-side nodes within " << worst << " chord of their chord's middle, "
              << nearestCorner << " chord from a corner at least\n";
    EXPECT_LT(worst, 0.45);
    EXPECT_GT(nearestCorner, 0.3);
}

// At a sphere's poles the (u,v) of the pole vertex is arbitrary in u: the pole's edges still get
// their meridian's middle. The pole rows are single triangles, the other cells quads.
TEST(FeAssembly, SpherePolesGetMeridianMiddles) {
    const Model model = parseModel(R"({"shellforge": 1, "surfaces": {"ball": {"type": "sphere",
        "center": [1, 2, 3], "axis": [0, 0, 1], "radius": 2, "segments": [12, 6]}}})", "m.json");
    const Evaluation ev = evaluateModel(model);
    const Vec3 centre(1, 2, 3);
    const FeModel quads = assembleFeMesh(model, ev, {}, ElementShape::Quad8, "m.json");
    std::size_t quadCount = 0, triangleCount = 0;
    double worst = 0.0;
    for (const FeElement& e : quads.elements) {
        (e.shape == ElementShape::Quad8 ? quadCount : triangleCount) += 1;
        const int n = cornerCount(e.shape);
        for (int k = 0; k < n; ++k) {
            const Vec3& m = quads.nodes[std::size_t(e.nodes[std::size_t(n + k)])];
            const Vec3& a = quads.nodes[std::size_t(e.nodes[std::size_t(k)])];
            const Vec3& b = quads.nodes[std::size_t(e.nodes[std::size_t((k + 1) % n)])];
            worst = std::max(worst, std::abs((m - centre).norm() - 2.0));
            EXPECT_NEAR((m - a).norm(), (m - b).norm(), 1e-12);
        }
    }
    EXPECT_EQ(quadCount, 12u * 4u);
    EXPECT_EQ(triangleCount, 2u * 12u);
    EXPECT_LT(worst, 1e-12);
    expectConforming(quads);
}
