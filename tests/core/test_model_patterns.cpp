// Copies, mirrors, arrays and deletion with dependents (model/model_patterns.h).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <numbers>

#include "model/editable_document.h"
#include "model/model_patterns.h"

using namespace shellforge;
namespace fs = std::filesystem;

namespace {

const std::string kExamples = (fs::path(SHELLFORGE_SOURCE_DIR) / "resources/examples").string();

CurveSpec line(const std::string& name, const Vec3& a, const Vec3& b, int segments) {
    CurveSpec c;
    c.name = name;
    c.kind = CurveKind::Line;
    c.points = {a, b};
    c.segments = segments;
    return c;
}

CurveSpec arc(const std::string& name, const Vec3& center, const Vec3& start, const Vec3& end,
              int segments, std::optional<Vec3> normal = std::nullopt) {
    CurveSpec c;
    c.name = name;
    c.kind = CurveKind::Arc;
    c.center = center;
    c.start = start;
    c.end = end;
    c.normal = normal;
    c.segments = segments;
    return c;
}

// One model holding every surface kind the reader has, each small, apart from each other.
Model everyKind() {
    Model m;
    m.name = "kinds";
    // A Coons patch from a line, an arc, a spline and a bezier curve, and one from a nurbs curve
    // and a polyline with an arc given its normal.
    m.curves.push_back(line("c_bottom", {0, 0, 0}, {2, 0, 0}, 6));
    m.curves.push_back(arc("c_right", {2, 1, 0}, {2, 0, 0}, {2, 2, 0}, 5, Vec3(1, 0, 0)));
    CurveSpec spline;
    spline.name = "c_top";
    spline.kind = CurveKind::Spline;
    spline.points = {{2, 2, 0}, {1, 2.3, 0.4}, {0, 2, 0}};
    spline.segments = 6;
    m.curves.push_back(spline);
    CurveSpec bezier;
    bezier.name = "c_left";
    bezier.kind = CurveKind::Bezier;
    bezier.control = {{0, 2, 0}, {-0.3, 1, 0.3}, {0, 0, 0}};
    bezier.segments = 5;
    bezier.grading = 2.0;
    m.curves.push_back(bezier);
    CurveSpec nurbs;
    nurbs.name = "d_bottom";
    nurbs.kind = CurveKind::Nurbs;
    nurbs.degree = 2;
    nurbs.control = {{4, 0, 0}, {5, -0.5, 0}, {6, 0, 0}};
    nurbs.weights = {1, 0.8, 1};
    nurbs.knots = {0, 0, 0, 1, 1, 1};
    nurbs.segments = 4;
    m.curves.push_back(nurbs);
    m.curves.push_back(line("d_right", {6, 0, 0}, {6, 2, 0}, 3));
    CurveSpec poly;
    poly.name = "d_top";
    poly.kind = CurveKind::Polyline;
    poly.points = {{6, 2, 0}, {5, 2.2, 0.2}, {4, 2, 0}};
    poly.segments = 4;
    m.curves.push_back(poly);
    m.curves.push_back(line("d_left", {4, 2, 0}, {4, 0, 0}, 3));

    SurfaceSpec coons;
    coons.name = "patch";
    coons.kind = SurfaceKind::Coons;
    coons.boundary = {"c_bottom", "c_right", "c_top", "c_left"};
    m.surfaces.push_back(coons);
    coons.name = "patch_d";
    coons.boundary = {"d_bottom", "d_right", "d_top", "d_left"};
    m.surfaces.push_back(coons);

    SurfaceSpec plane;
    plane.name = "deck";
    plane.kind = SurfaceKind::Plane;
    plane.origin = {0, 4, 0};
    plane.u = {3, 0, 0};
    plane.v = {0.5, 2, 0.2};
    plane.segments = {6, 4};
    m.surfaces.push_back(plane);

    SurfaceSpec cylinder;
    cylinder.name = "column";
    cylinder.kind = SurfaceKind::Cylinder;
    cylinder.center = {10, 0, 0};
    cylinder.axis = {0, 0, 1};
    cylinder.radius = 1.0;
    cylinder.height = 3.0;
    cylinder.segments = {16, 4};
    m.surfaces.push_back(cylinder);
    cylinder.name = "shell";
    cylinder.center = {10, 5, 0};
    cylinder.axis = {0.2, 1, 0.3};
    cylinder.anglesDeg = std::array<double, 2>{20.0, 130.0};
    cylinder.segments = {7, 3};
    m.surfaces.push_back(cylinder);

    SurfaceSpec cone;
    cone.name = "hopper";
    cone.kind = SurfaceKind::Cone;
    cone.center = {14, 0, 0};
    cone.axis = {0, 0, 1};
    cone.coneRadius = {1.0, 0.4};
    cone.height = 1.5;
    cone.segments = {12, 3};
    m.surfaces.push_back(cone);

    SurfaceSpec sphere;
    sphere.name = "buoy";
    sphere.kind = SurfaceKind::Sphere;
    sphere.center = {14, 5, 0};
    sphere.radius = 1.2;
    sphere.segments = {12, 6};
    m.surfaces.push_back(sphere);

    SurfaceSpec torus;
    torus.name = "ring";
    torus.kind = SurfaceKind::Torus;
    torus.center = {18, 0, 0};
    torus.axis = {0, 0, 1};
    torus.majorRadius = 1.5;
    torus.minorRadius = 0.3;
    torus.segments = {16, 12};
    m.surfaces.push_back(torus);

    SurfaceSpec skin;
    skin.name = "skin";
    skin.kind = SurfaceKind::Nurbs;
    skin.degree = {2, 1};
    skin.control = {{{20, 0, 0}, {20, 0, 1}}, {{20, 1, 0}, {20, 1, 1}}, {{19, 1, 0}, {19, 1, 1}}};
    skin.weights = {{1, 1}, {0.7071067811865476, 0.7071067811865476}, {1, 1}};
    skin.knotsU = {0, 0, 0, 1, 1, 1};
    skin.knotsV = {0, 0, 1, 1};
    skin.segments = {6, 2};
    m.surfaces.push_back(skin);

    SurfaceSpec pipe;
    pipe.name = "pipe";
    pipe.kind = SurfaceKind::Mesh;
    pipe.file = "meshes/pipe.stl";
    MeshTransform t;
    t.translate = {0, 10, 0};
    t.rotateAxis = {1, 1, 0};
    t.rotateDeg = 30;
    t.rotateCenter = {1, 0, 0};
    t.scale = 0.5;
    pipe.transform = t;
    m.surfaces.push_back(pipe);
    return m;
}

// The frontal surfaces: a plane with a point attractor, an anisotropic zone in a box and a
// trimmed hole with a curve attractor along it.
Model frontalModel() {
    Model m;
    m.name = "frontal";
    m.curves.push_back(arc("hole_a", {1, 1, 0}, {1.3, 1, 0}, {0.7, 1, 0}, 8, Vec3(0, 0, 1)));
    m.curves.push_back(arc("hole_b", {1, 1, 0}, {0.7, 1, 0}, {1.3, 1, 0}, 8, Vec3(0, 0, 1)));
    SurfaceSpec plate;
    plate.name = "plate";
    plate.kind = SurfaceKind::Plane;
    plate.origin = {0, 0, 0};
    plate.u = {3, 0, 0};
    plate.v = {0, 2, 0};
    plate.mesh.type = MesherKind::Frontal;
    plate.mesh.size.defaultSize = 0.25;
    plate.mesh.size.points.push_back({Vec3(2.5, 0.5, 0), 0.08, 0.2});
    plate.mesh.size.curves.push_back({"hole_a", 0.08, 0.1, std::nullopt});
    AnisotropicZone zone;
    zone.direction = {1, 0, 0};
    zone.size = 0.3;
    zone.across = 0.15;
    zone.region = Box3{Vec3(2, 1.2, -0.1), Vec3(3, 2, 0.1)};
    plate.mesh.size.anisotropic.push_back(zone);
    plate.trim = TrimSpec{{}, {{"hole_a", "hole_b"}}, {}};
    m.surfaces.push_back(plate);
    return m;
}

double modelSize(const Model& m) { return modelTolerance(m) / 1e-9; }

Evaluation evaluate(const Model& m) {
    EvaluateOptions options;
    options.fileName = m.name + ".json";
    options.modelFolder = kExamples;
    return evaluateModel(m, options);
}

std::vector<Vec3> vertices(const EvaluatedSurface& s) {
    std::vector<Vec3> out;
    for (auto v : s.mesh.mesh().vertices())
        if (!s.mesh.mesh().status(v).deleted()) out.push_back(s.mesh.position(v));
    return out;
}

struct Face {
    Vec3 centroid, normal;
};

std::vector<Face> faces(const EvaluatedSurface& s) {
    std::vector<Face> out;
    const TriMesh& mesh = s.mesh.mesh();
    for (auto f : mesh.faces()) {
        if (mesh.status(f).deleted()) continue;
        std::array<Vec3, 3> p;
        int k = 0;
        for (auto v : mesh.fv_range(f)) p[std::size_t(k++)] = s.mesh.position(v);
        out.push_back({(p[0] + p[1] + p[2]) / 3.0, (p[1] - p[0]).cross(p[2] - p[0]).normalized()});
    }
    return out;
}

// Every vertex of `copy` is a vertex of `original` mapped by p, one to one (within tol).
void expectMappedVertices(const EvaluatedSurface& original, const EvaluatedSurface& copy,
                          const Placement& p, double tol) {
    const auto a = vertices(original);
    const auto b = vertices(copy);
    ASSERT_EQ(a.size(), b.size());
    std::vector<bool> used(b.size(), false);
    for (const Vec3& q : a) {
        const Vec3 mapped = p.point(q);
        std::size_t best = 0;
        double bestDistance = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < b.size(); ++i)
            if (const double d = (b[i] - mapped).norm(); d < bestDistance && !used[i]) {
                bestDistance = d;
                best = i;
            }
        ASSERT_LE(bestDistance, tol) << "vertex " << mapped.transpose() << " of " << copy.name;
        used[best] = true;
    }
}

// For every face of `copy`, the face of `original` nearest to its centroid mapped back has the
// normal that, mapped by p, is the copy's (the mirror kept the reflected orientation). Returns
// the smallest cosine found.
double smallestNormalAgreement(const EvaluatedSurface& original, const EvaluatedSurface& copy,
                               const Placement& p) {
    const auto a = faces(original);
    const auto b = faces(copy);
    const Eigen::Matrix3d inverse = p.linear.transpose();
    double worst = 1.0;
    for (const Face& f : b) {
        const Vec3 back = inverse * (f.centroid - p.offset);
        const Face* nearest = nullptr;
        double bestDistance = std::numeric_limits<double>::infinity();
        for (const Face& g : a)
            if (const double d = (g.centroid - back).squaredNorm(); d < bestDistance) {
                bestDistance = d;
                nearest = &g;
            }
        worst = std::min(worst, p.vector(nearest->normal).dot(f.normal));
    }
    return worst;
}

// The surfaces whose seam is fixed by the file format (model_patterns.h): only
// seam-preserving placements give the mapped vertices.
bool seamFixed(SurfaceKind kind) {
    return kind == SurfaceKind::Cone || kind == SurfaceKind::Sphere || kind == SurfaceKind::Torus;
}

// The original model plus one copy of everything by `p`, added through EditableDocument as the
// GUI adds them (checked as the reader checks a file).
Model withCopies(const Model& m, const Placement& p) {
    EntitySet all;
    for (const auto& s : m.surfaces) all.surfaces.push_back(s.name);
    const NewEntities copies = placedCopies(m, all, {p});
    EditableDocument doc(m);
    doc.addEntities(copies.curves, copies.surfaces);
    return doc.model();
}

}  // namespace

TEST(Placement, RotationMirrorAndComposition) {
    const Placement r = Placement::rotation(Vec3(1, 0, 0), Vec3(0, 0, 2), 90.0);
    EXPECT_LT((r.point(Vec3(2, 0, 5)) - Vec3(1, 1, 5)).norm(), 1e-15);
    EXPECT_FALSE(r.reflects());
    const Placement m = Placement::mirror(Vec3(0, 0, 3), Vec3(0, 0, -5));
    EXPECT_TRUE(m.reflects());
    EXPECT_LT((m.point(Vec3(1, 2, 1)) - Vec3(1, 2, 5)).norm(), 1e-15);
    EXPECT_LT((m.then(m).point(Vec3(1, 2, 1)) - Vec3(1, 2, 1)).norm(), 1e-14);
    EXPECT_THROW(Placement::mirror(Vec3::Zero(), Vec3::Zero()), GeometryError);
    EXPECT_THROW(Placement::rotation(Vec3::Zero(), Vec3(0, 0, 1), std::nan("")), GeometryError);
    EXPECT_THROW(linearArray(1, Vec3(1, 0, 0)), GeometryError);
    EXPECT_THROW(polarArray(3, Vec3::Zero(), Vec3(0, 0, 1), 0.0), GeometryError);
    EXPECT_EQ(linearArray(4, Vec3(1, 0, 0)).size(), 3u);
    // Not a full turn: the last member lands on the total angle.
    const auto partial = polarArray(3, Vec3::Zero(), Vec3(0, 0, 1), 90.0);
    ASSERT_EQ(partial.size(), 2u);
    EXPECT_LT((partial[1].point(Vec3(1, 0, 0)) - Vec3(0, 1, 0)).norm(), 1e-15);
}

// Every surface kind copied by a translation and by a general rotation: the copy's mesh is the
// original's with every vertex mapped (cone, sphere, torus: for placements that keep their
// seam; under the general rotation, their vertices lie on the mapped surface).
TEST(ModelPatterns, CopiesOfEveryKindAreTheMappedMeshes) {
    const Model m = everyKind();
    const double tol = 1e-9 * modelSize(m) * 100;
    const std::vector<Placement> placements = {
        Placement::translation(Vec3(1.5, -30, 2)),
        Placement::rotation(Vec3(3, 1, -2), Vec3(1, 2, 3), 37.0, Vec3(0, 0, 25)),
    };
    for (std::size_t k = 0; k < placements.size(); ++k) {
        SCOPED_TRACE("placement " + std::to_string(k));
        const Placement& p = placements[k];
        const Model with = withCopies(m, p);
        ASSERT_EQ(with.surfaces.size(), 2 * m.surfaces.size());
        // The Coons patches' curves were copied with them, and the copies refer to the copies.
        ASSERT_EQ(with.curves.size(), 2 * m.curves.size());
        EXPECT_EQ(with.findSurface("patch_2")->boundary[0], "c_bottom_2");
        const Evaluation ev = evaluate(with);
        for (const auto& s : m.surfaces) {
            SCOPED_TRACE(s.name);
            const EvaluatedSurface* original = ev.findSurface(s.name);
            const EvaluatedSurface* copy = ev.findSurface(s.name + "_2");
            ASSERT_TRUE(original && copy);
            EXPECT_GT(original->mesh.faceCount(), 0u);
            EXPECT_EQ(original->mesh.faceCount(), copy->mesh.faceCount());
            if (!seamFixed(s.kind) || k == 0) {
                expectMappedVertices(*original, *copy, p, tol);
            } else {
                // On the mapped surface: the distance of each copy vertex, mapped back, to the
                // original's nearest vertex is within the original's edge size.
                for (const Vec3& q : vertices(*copy)) {
                    const Vec3 back = p.linear.transpose() * (q - p.offset);
                    double nearest = std::numeric_limits<double>::infinity();
                    for (const Vec3& o : vertices(*original))
                        nearest = std::min(nearest, (o - back).norm());
                    EXPECT_LT(nearest, 1.0);
                    const Vec3 c = s.center;
                    if (s.kind == SurfaceKind::Sphere) {
                        EXPECT_NEAR((back - c).norm(), s.radius, tol);
                    }
                    if (s.kind == SurfaceKind::Torus) {
                        const Vec3 d = back - c;
                        const double rho = std::hypot(d.x(), d.y());
                        EXPECT_NEAR(std::hypot(rho - s.majorRadius, d.z()), s.minorRadius, tol);
                    }
                    if (s.kind == SurfaceKind::Cone) {
                        const Vec3 d = back - c;
                        const double r = s.coneRadius[0] +
                                         d.z() / s.height * (s.coneRadius[1] - s.coneRadius[0]);
                        EXPECT_NEAR(std::hypot(d.x(), d.y()), r, tol);
                    }
                }
            }
            // Orientation kept: a rigid motion maps normals to normals.
            EXPECT_GT(smallestNormalAgreement(*original, *copy, p), 0.9);
        }
    }
}

// Cone, sphere and torus are exact under rotations that keep their seam: about their own axis
// by a multiple of 360 / segments, through their centre.
TEST(ModelPatterns, RevolvedSurfacesAreExactWhenTheSeamMapsToTheSeam) {
    const Model m = everyKind();
    const double tol = 1e-9 * modelSize(m) * 100;
    for (const std::string name : {"hopper", "buoy", "ring"}) {
        SCOPED_TRACE(name);
        const SurfaceSpec& s = *m.findSurface(name);
        const Placement p =
            Placement::rotation(s.center, s.axis, 3 * 360.0 / s.segments[0], Vec3(0, 0, 7));
        Model one;
        one.surfaces = {s};
        const NewEntities copies = placedCopies(one, {{}, {name}}, {p});
        one.surfaces.push_back(copies.surfaces.at(0));
        const Evaluation ev = evaluate(one);
        expectMappedVertices(*ev.findSurface(name), *ev.findSurface(name + "_2"), p, tol);
    }
}

// A mirror about a general plane: the mirrored surface's face normals are the reflections of
// the original's, for every kind a mirror takes (a faceted one is refused).
TEST(ModelPatterns, MirrorKeepsTheReflectedNormals) {
    Model m = everyKind();
    const Placement p = Placement::mirror(Vec3(0, 0, -3), Vec3(0.3, -0.2, 1));
    EntitySet pipe{{}, {"pipe"}};
    try {
        placedCopies(m, pipe, {p});
        FAIL() << "a faceted surface was mirrored";
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find("surfaces.pipe: a faceted surface cannot be mirrored"),
                  std::string::npos)
            << e.what();
    }
    std::erase_if(m.surfaces, [](const SurfaceSpec& s) { return s.kind == SurfaceKind::Mesh; });
    const double tol = 1e-9 * modelSize(m) * 100;
    const Model with = withCopies(m, p);
    const Evaluation ev = evaluate(with);
    for (const auto& s : m.surfaces) {
        SCOPED_TRACE(s.name);
        const EvaluatedSurface& original = *ev.findSurface(s.name);
        const EvaluatedSurface& copy = *ev.findSurface(s.name + "_2");
        EXPECT_EQ(original.mesh.faceCount(), copy.mesh.faceCount());
        if (!seamFixed(s.kind)) {
            expectMappedVertices(original, copy, p, tol);
            // The same faces, mapped: the normals agree exactly.
            EXPECT_GT(smallestNormalAgreement(original, copy, p), 1.0 - 1e-9);
        } else {
            // Seam turned: nearest faces, a cell apart at most.
            EXPECT_GT(smallestNormalAgreement(original, copy, p), 0.8);
        }
        // The exact surfaces' normals too, at the copy's vertices: S_u x S_v reflected.
        if (original.surface && copy.surface) {
            for (double u : {0.1, 0.45, 0.8}) {
                for (double v : {0.2, 0.6}) {
                    const Vec3 q = copy.surface->point(u, v);
                    const Vec3 n = copy.surface->normal(u, v);
                    // The original's normal where the original passes through q mapped back:
                    // compare with the mesh face nearest to it (coarse but orientation-telling).
                    const Vec3 back = p.linear.transpose() * (q - p.offset);
                    double best = std::numeric_limits<double>::infinity();
                    Vec3 nb = Vec3::Zero();
                    for (const Face& f : faces(original))
                        if (const double d = (f.centroid - back).norm(); d < best) {
                            best = d;
                            nb = f.normal;
                        }
                    EXPECT_GT(p.vector(nb).dot(n), 0.8) << "u " << u << " v " << v;
                }
            }
        }
    }
}

// The frontal plane: its size field and trim move with it (the attractor point, the zone's
// direction and box, the trim and attractor curves renamed to the copies), and it meshes.
TEST(ModelPatterns, FrontalSurfaceCarriesItsSizeFieldAndTrim) {
    const Model m = frontalModel();
    const double tol = 1e-9 * modelSize(m) * 100;
    const Placement p = Placement::rotation(Vec3(0, 0, 0), Vec3(0, 0, 1), 90.0, Vec3(10, 0, 0));
    const NewEntities copies = placedCopies(m, {{}, {"plate"}}, {p});
    ASSERT_EQ(copies.curves.size(), 2u);
    ASSERT_EQ(copies.surfaces.size(), 1u);
    const SurfaceSpec& s = copies.surfaces[0];
    EXPECT_EQ(s.name, "plate_2");
    EXPECT_EQ(s.trim->holes.at(0), (std::vector<std::string>{"hole_a_2", "hole_b_2"}));
    EXPECT_EQ(s.mesh.size.curves.at(0).curve, "hole_a_2");
    EXPECT_LT((s.mesh.size.points[0].point - Vec3(9.5, 2.5, 0)).norm(), tol);
    EXPECT_LT((s.mesh.size.anisotropic[0].direction - Vec3(0, 1, 0)).norm(), tol);
    EXPECT_LT((s.mesh.size.anisotropic[0].region->min - Vec3(8, 2, -0.1)).norm(), tol);
    EXPECT_LT((s.mesh.size.anisotropic[0].region->max - Vec3(8.8, 3, 0.1)).norm(), tol);
    EditableDocument doc(m);
    doc.addEntities(copies.curves, copies.surfaces);
    const Evaluation ev = evaluate(doc.model());
    const auto a = ev.findSurface("plate")->mesh.faceCount();
    const auto b = ev.findSurface("plate_2")->mesh.faceCount();
    EXPECT_NEAR(double(b), double(a), 0.05 * double(a));
    // Every copy vertex lies in the mapped plate (z = 0, inside the rotated rectangle, outside
    // the hole).
    for (const Vec3& q : vertices(*ev.findSurface("plate_2"))) {
        const Vec3 back = p.linear.transpose() * (q - p.offset);
        EXPECT_NEAR(back.z(), 0.0, tol);
        EXPECT_GE((back - Vec3(1, 1, 0)).norm(), 0.3 - tol);
    }
}

TEST(ModelPatterns, PolarArrayOfFourCylinders) {
    Model m;
    m.name = "columns";
    SurfaceSpec column;
    column.name = "column";
    column.kind = SurfaceKind::Cylinder;
    column.center = {10, 0, -5};
    column.axis = {0, 0, 1};
    column.radius = 1.5;
    column.height = 20;
    column.segments = {20, 6};
    m.surfaces.push_back(column);
    const auto placements = polarArray(4, Vec3::Zero(), Vec3(0, 0, 1));
    ASSERT_EQ(placements.size(), 3u);
    const NewEntities copies = placedCopies(m, {{}, {"column"}}, placements);
    ASSERT_EQ(copies.surfaces.size(), 3u);
    EditableDocument doc(m);
    doc.addEntities({}, copies.surfaces);
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    const Evaluation& ev = *doc.evaluation();
    ASSERT_EQ(ev.surfaces.size(), 4u);
    const double tol = 1e-9 * modelSize(doc.model()) * 100;
    for (int k = 1; k < 4; ++k) {
        const std::string name = "column_" + std::to_string(k + 1);
        SCOPED_TRACE(name);
        const SurfaceSpec& s = *doc.model().findSurface(name);
        const double angle = k * std::numbers::pi / 2;
        EXPECT_LT((s.center - Vec3(10 * std::cos(angle), 10 * std::sin(angle), -5)).norm(), tol);
        EXPECT_EQ(s.radius, 1.5);
        expectMappedVertices(*ev.findSurface("column"), *ev.findSurface(name),
                             placements[std::size_t(k - 1)], tol);
    }
}

TEST(ModelPatterns, LinearArrayAndFreshNames) {
    EXPECT_EQ(freshCopyName("column", {"column"}), "column_2");
    EXPECT_EQ(freshCopyName("column", {"column", "column_2", "column_4"}), "column_3");
    EXPECT_EQ(freshCopyName("column_2", {"column", "column_2"}), "column_3");
    EXPECT_EQ(freshCopyName("leg_a", {"leg_a"}), "leg_a_2");
    Model m = everyKind();
    // Two patches sharing no curve, and the picked curve of one: each curve copied once.
    const EntitySet set{{"c_bottom"}, {"patch", "deck"}};
    const NewEntities copies = placedCopies(m, set, linearArray(3, Vec3(0, 0, 5)));
    EXPECT_EQ(copies.curves.size(), 8u);
    EXPECT_EQ(copies.surfaces.size(), 4u);
    std::set<std::string> names;
    for (const auto& c : copies.curves) names.insert(c.name);
    EXPECT_EQ(names.size(), 8u);
    EXPECT_TRUE(names.count("c_bottom_3") && names.count("c_left_2"));
    EditableDocument doc(m);
    doc.addEntities(copies.curves, copies.surfaces);
    EXPECT_TRUE(doc.model().findSurface("deck_3"));
    // Adding them again: names taken, refused, nothing changed.
    const Model before = doc.model();
    EXPECT_THROW(doc.addEntities(copies.curves, copies.surfaces), ModelError);
    EXPECT_EQ(doc.model(), before);
    // A copy the reader refuses (a radius of 0) is refused with its message, nothing added.
    SurfaceSpec bad = *m.findSurface("column");
    bad.name = "column_9";
    bad.radius = 0.0;
    try {
        doc.addEntities({}, {bad});
        FAIL();
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find("surfaces.column_9.radius"), std::string::npos)
            << e.what();
    }
    EXPECT_EQ(doc.model(), before);
    EXPECT_THROW(placedCopies(m, {{}, {"nothing"}}, {Placement()}), ModelError);
}

namespace {

// A column through a pontoon deck, a Coons side plate, an analysis section and exports.
Model platform() {
    Model m = everyKind();
    m.name = "platform";
    SurfaceSpec pontoon;
    pontoon.name = "pontoon";
    pontoon.kind = SurfaceKind::Plane;
    pontoon.origin = {7, -3, 1};
    pontoon.u = {6, 0, 0};
    pontoon.v = {0, 6, 0};
    pontoon.segments = {12, 12};
    m.surfaces.push_back(pontoon);
    m.materials.push_back({"S355", 2.1e11, 0.3, 7850.0, std::nullopt});
    m.operations.push_back(IntersectSpec{{"column", "pontoon"}, std::nullopt, std::nullopt});
    SetAttributesSpec attributes;
    attributes.surface = "column";
    attributes.near = {11, 0, 2};
    attributes.attributes.thickness = 0.02;
    m.operations.push_back(attributes);
    m.operations.push_back(RemoveRegionSpec{"pontoon", Vec3(10, 0, 1)});
    m.operations.push_back(BooleanSpec{BooleanOperation::Union, {"patch", "deck"}, "joined"});
    m.operations.push_back(KeepRegionSpec{"joined", Vec3(1, 1, 0)});
    AnalysisSpec a;
    SupportSpec support;
    support.surface = "column";
    support.near = {11, 0, 0};
    support.dofs = {true, true, true, true, true, true};
    a.supports.push_back(support);
    SupportSpec symmetry;
    symmetry.kind = SupportKind::Symmetry;
    symmetry.onPlane = true;
    symmetry.planeNormal = {1, 0, 0};
    symmetry.dofs = {true, false, false, false, true, true};
    a.supports.push_back(symmetry);
    LoadSpec pressure;
    pressure.surface = "column";
    pressure.value = 1e4;
    LoadSpec gravity;
    gravity.kind = LoadKind::Gravity;
    a.cases.push_back({"LOAD1", {pressure, gravity}});
    LoadSpec onDeck = pressure;
    onDeck.surface = "deck";
    a.cases.push_back({"DECK", {onDeck}});
    a.namedCases = true;
    m.analysis = a;
    m.exports.push_back({"all.stl", {}, false, ElementShape::Tri3});
    m.exports.push_back({"column.stl", {"column"}, false, ElementShape::Tri3});
    m.exports.push_back({"both.stl", {"column", "pontoon"}, false, ElementShape::Tri3});
    return m;
}

std::vector<std::string> labels(const std::vector<Dependent>& list) {
    std::vector<std::string> out;
    for (const auto& d : list) out.push_back(d.label);
    return out;
}

}  // namespace

TEST(ModelPatterns, DependentsOfACurveAndOfASurface) {
    const Model m = platform();
    // The model as built reads (the reader accepts it), so the checks below start from a valid
    // file.
    ASSERT_NO_THROW(parseModel(writeModelJson(m), "platform.json"));
    // A curve of a Coons patch: the patch, the Boolean using it, what names its result, and the
    // load on... nothing else.
    EXPECT_EQ(
        labels(dependents(m, {{"c_right"}, {}})),
        (std::vector<std::string>{"surfaces.patch", "operations[3] boolean patch/deck -> joined",
                                  "operations[4] keep_region joined"}));
    EXPECT_EQ(labels(dependents(m, {{}, {"column"}})),
              (std::vector<std::string>{
                  "operations[0] intersect column/pontoon", "operations[1] set_attributes column",
                  "analysis.supports[0]", "analysis.cases[0].loads[0] (LOAD1, pressure on column)",
                  "export[1] column.stl",
                  "export[2] both.stl (loses those surfaces, keeps the others)"}));
    EXPECT_EQ(labels(dependents(m, {{}, {"joined"}})),
              (std::vector<std::string>{"operations[3] boolean patch/deck -> joined",
                                        "operations[4] keep_region joined"}));
    EXPECT_THROW(dependents(m, {{"nothing"}, {}}), ModelError);
}

TEST(ModelPatterns, DeleteWithDependentsReadsBack) {
    const Model m = platform();
    for (const EntitySet& roots :
         {EntitySet{{"c_right"}, {}}, EntitySet{{}, {"column"}}, EntitySet{{}, {"deck", "pontoon"}},
          EntitySet{{"d_left"}, {"column", "joined"}}}) {
        const Model without = withoutEntities(m, roots);
        Model back;
        ASSERT_NO_THROW(back = parseModel(writeModelJson(without), "platform.json"));
        EXPECT_EQ(back.operations.size(), without.operations.size());
        for (const auto& s : roots.surfaces) EXPECT_FALSE(modelHasSurface(back, s)) << s;
        for (const auto& c : roots.curves) EXPECT_FALSE(back.findCurve(c)) << c;
    }
    const Model noColumn = withoutEntities(m, {{}, {"column"}});
    EXPECT_EQ(noColumn.surfaces.size(), m.surfaces.size() - 1);
    EXPECT_EQ(noColumn.operations.size(), 3u);  // remove_region pontoon, boolean, keep_region stay
    ASSERT_TRUE(noColumn.analysis);
    EXPECT_EQ(noColumn.analysis->supports.size(), 1u);        // the symmetry plane stays
    EXPECT_EQ(noColumn.analysis->cases[0].loads.size(), 1u);  // gravity stays
    ASSERT_EQ(noColumn.exports.size(), 2u);                   // column.stl goes
    EXPECT_EQ(noColumn.exports[1].surfaces, std::vector<std::string>{"pontoon"});
    // The deck's pressure case goes with its only load.
    const Model noDeck = withoutEntities(m, {{}, {"deck"}});
    ASSERT_EQ(noDeck.analysis->cases.size(), 1u);
    EXPECT_EQ(noDeck.analysis->cases[0].name, "LOAD1");

    // Through EditableDocument, which evaluates what remains (the patterns' one undo step).
    EditableDocument doc(m);
    doc.setModelFolder(kExamples);
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    doc.removeEntities({{}, {"column"}});
    EXPECT_EQ(doc.model(), noColumn);
    ASSERT_TRUE(doc.evaluate()) << doc.error();
    EXPECT_EQ(doc.evaluation()->surfaces.size(), m.surfaces.size());  // -column, +joined
    EXPECT_THROW(doc.removeEntities({{}, {"column"}}), ModelError);
}
