// Sketch-and-extrude: bosses and cavities of known profiles on a plane deck, from 3D profiles
// and from screen strokes with a known camera; quality and invariants after optimization; bad
// input refused at every stage with the mesh left exactly as it was (to the last bit and
// handle), and a checkpoint that undoes a whole extrusion.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <set>
#include <vector>

#include "geometry/surface.h"
#include "mesh/mesh_checkpoint.h"
#include "mesh/structured_mesh.h"
#include "mesh_invariants.h"
#include "screen_cameras.h"
#include "model/document.h"
#include "model/editable_document.h"
#include "ops/extrude.h"
#include "ops/imprint.h"

using namespace shellforge;
using shellforge::testing::boundaryLoops;
using shellforge::testing::expectIdenticalMesh;
using shellforge::testing::expectValidMesh;
using shellforge::testing::kAnyTopology;

namespace {

constexpr double kTol = 1e-9;
constexpr double kPi = std::numbers::pi;

struct Deck {
    std::unique_ptr<Surface> surface;
    ShellMesh mesh;
};

// A 4 x 4 plane deck centred on the origin, normal +z, n x n quads.
Deck planeDeck(int n) {
    Deck d;
    d.surface = makePlane(Vec3(-2, -2, 0), Vec3(4, 0, 0), Vec3(0, 4, 0), kTol);
    d.mesh = meshStructured(*d.surface, SideParameters::uniform(n, n), kTol);
    return d;
}

std::vector<Vec3> circle(double r, int n, double z = 0.0) {
    std::vector<Vec3> p;
    for (int i = 0; i < n; ++i) {
        const double a = 2.0 * kPi * i / n;
        p.emplace_back(r * std::cos(a), r * std::sin(a), z);
    }
    return p;
}

using test::lookAt;
using test::perspective;
using test::toPixel;

ScreenCamera isoCamera() { return test::cameraAt(Vec3(4, -9, 5), Vec3(0, 0, 0.4)); }

ExtrudeProfile pointsProfile(std::vector<Vec3> points) {
    ExtrudeProfile p;
    p.points = std::move(points);
    return p;
}

ExtrudeProfile strokeProfile(const std::vector<Vec3>& points, const ScreenCamera& camera) {
    ExtrudeProfile p;
    for (const Vec3& q : points) p.stroke.push_back(toPixel(camera, q));
    p.camera = camera;
    return p;
}

// Points along a polyline, about `spacing` apart (corners kept).
std::vector<Vec3> densify(const std::vector<Vec3>& corners, double spacing) {
    std::vector<Vec3> out{corners.front()};
    for (std::size_t i = 0; i + 1 < corners.size(); ++i) {
        const int n = std::max(1, int(std::ceil((corners[i + 1] - corners[i]).norm() / spacing)));
        for (int k = 1; k <= n; ++k)
            out.push_back(corners[i] + (corners[i + 1] - corners[i]) * double(k) / n);
    }
    return out;
}

double radial(const Vec3& p) { return std::hypot(p.x(), p.y()); }

bool hasOffSurfaceVertex(const ShellMesh& m, TriMesh::FaceHandle f) {
    for (auto v : m.mesh().fv_range(f))
        if (!std::isfinite(m.uv(v).x())) return true;
    return false;
}

// Signed volume enclosed by the faces off the deck plane (and the deck's z = 0, which adds
// nothing): > 0 when their normals point out of the boss, < 0 for a cavity (normals into it).
double offDeckVolume(const ShellMesh& m) {
    double volume = 0.0;
    for (auto f : m.mesh().faces()) {
        auto fv = m.mesh().cfv_iter(f);
        const Vec3 a = m.position(*fv), b = m.position(*++fv), c = m.position(*++fv);
        volume += a.dot(b.cross(c)) / 6.0;
    }
    return volume;
}

struct EdgeRange {
    double min = 1e300, max = 0.0;
};

// Edge lengths of the faces within `reach` of the ring circle or off the surface.
EdgeRange zoneEdges(const ShellMesh& m, double r, double reach) {
    EdgeRange range;
    for (auto f : m.mesh().faces()) {
        bool near = hasOffSurfaceVertex(m, f);
        for (auto v : m.mesh().fv_range(f))
            near = near || std::abs(radial(m.position(v)) - r) < reach;
        if (!near) continue;
        for (auto h : m.mesh().fh_range(f)) {
            const double l = (m.position(m.mesh().to_vertex_handle(h)) -
                              m.position(m.mesh().from_vertex_handle(h)))
                                 .norm();
            range.min = std::min(range.min, l);
            range.max = std::max(range.max, l);
        }
    }
    return range;
}

// Segment pq against triangle abc (proper crossing of the interior).
bool segmentHitsTriangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b,
                         const Vec3& c) {
    const Vec3 n = (b - a).cross(c - a);
    const double dp = n.dot(p - a), dq = n.dot(q - a);
    const double eps = 1e-12 * n.norm();
    if (dp * dq >= 0.0 || std::abs(dp) < eps || std::abs(dq) < eps) return false;
    const Vec3 x = p + (q - p) * (dp / (dp - dq));
    const double s1 = n.dot((b - a).cross(x - a)), s2 = n.dot((c - b).cross(x - b)),
                 s3 = n.dot((a - c).cross(x - c));
    return s1 > 0 && s2 > 0 && s3 > 0;
}

// Pairs of faces that share no vertex and intersect, among faces off the surface and their
// neighbours (boxes from the R-tree, so this also checks the index is current).
int selfIntersections(const ShellMesh& m) {
    const TriMesh& mesh = m.mesh();
    int count = 0;
    for (auto f : mesh.faces()) {
        if (!hasOffSurfaceVertex(m, f)) continue;
        std::array<TriMesh::VertexHandle, 3> fv;
        int k = 0;
        for (auto v : mesh.fv_range(f)) fv[std::size_t(k++)] = v;
        Box3 box = m.faceBox(f);
        for (int g : m.faceIndex().query(box)) {
            const TriMesh::FaceHandle h{g};
            if (h == f || mesh.status(h).deleted()) continue;
            std::array<TriMesh::VertexHandle, 3> gv;
            k = 0;
            bool shares = false;
            for (auto v : mesh.fv_range(h)) {
                gv[std::size_t(k++)] = v;
                shares = shares || std::find(fv.begin(), fv.end(), v) != fv.end();
            }
            if (shares) continue;
            std::array<Vec3, 3> A, B;
            for (int i = 0; i < 3; ++i)
                A[std::size_t(i)] = m.position(fv[std::size_t(i)]),
                B[std::size_t(i)] = m.position(gv[std::size_t(i)]);
            bool hit = false;
            for (int i = 0; i < 3 && !hit; ++i) {
                hit = segmentHitsTriangle(A[std::size_t(i)], A[std::size_t((i + 1) % 3)], B[0],
                                          B[1], B[2]) ||
                      segmentHitsTriangle(B[std::size_t(i)], B[std::size_t((i + 1) % 3)], A[0],
                                          A[1], A[2]);
            }
            if (hit) ++count;
        }
    }
    return count;
}

// Every live face's normal agrees with the surface where the face is on it (deck faces).
int misorientedDeckFaces(const ShellMesh& m, const Surface& s) {
    int bad = 0;
    for (auto f : m.mesh().faces()) {
        if (hasOffSurfaceVertex(m, f)) continue;
        auto fv = m.mesh().cfv_iter(f);
        const Vec3 a = m.position(*fv), b = m.position(*++fv), c = m.position(*++fv);
        if ((b - a).cross(c - a).dot(s.normal(0.5, 0.5)) <= 0.0) ++bad;
    }
    return bad;
}

// The invariants every extrusion keeps, and the quality after optimization.
void expectGoodExtrusion(const Deck& deck, const ExtrudeResult& result, int loopsBefore, double r) {
    expectValidMesh(deck.mesh, nullptr, kAnyTopology, loopsBefore);
    EXPECT_EQ(boundaryLoops(deck.mesh.mesh()), loopsBefore);
    EXPECT_EQ(misorientedDeckFaces(deck.mesh, *deck.surface), 0);
    EXPECT_EQ(selfIntersections(deck.mesh), 0);
    EXPECT_GT(result.rings, 0);
    EXPECT_GT(result.facesAdded, 0);
    EXPECT_GT(result.facesRemoved, 0);
    EXPECT_GE(result.quality.mean, 0.85);
    EXPECT_GE(result.quality.min, 0.3);
    const EdgeRange edges = zoneEdges(deck.mesh, r, 1.5 * result.targetLength);
    EXPECT_GE(edges.min, 0.5 * result.targetLength);
    EXPECT_LE(edges.max, 2.0 * result.targetLength);
    // New vertices are off the surface; deck vertices stay on it.
    for (auto v : deck.mesh.mesh().vertices()) {
        const Vec3 p = deck.mesh.position(v);
        if (std::isfinite(deck.mesh.uv(v).x())) {
            EXPECT_NEAR(p.z(), 0.0, 1e-12);
        }
    }
}

struct Extent {
    double maxZ = -1e300, minZ = 1e300, maxRadius = 0.0;
};

Extent extentOffDeck(const ShellMesh& m) {
    Extent e;
    for (auto v : m.mesh().vertices()) {
        if (std::isfinite(m.uv(v).x())) continue;
        const Vec3 p = m.position(v);
        e.maxZ = std::max(e.maxZ, p.z());
        e.minZ = std::min(e.minZ, p.z());
        e.maxRadius = std::max(e.maxRadius, radial(p));
    }
    return e;
}

const double kR = 0.8, kH = 0.6;
const int kRingPoints = 64;

std::vector<Vec3> rectangleProfile(double r, double h) {
    return {Vec3(-r, 0, 0), Vec3(-r, 0, h), Vec3(r, 0, h), Vec3(r, 0, 0)};
}

}  // namespace

TEST(Extrude, RectangleProfileMakesACylinderBossWithAFlatTop) {
    Deck deck = planeDeck(40);  // edges 0.1
    const int loops = boundaryLoops(deck.mesh.mesh());
    const ExtrudeResult result =
        extrude(deck.mesh, deck.surface.get(), circle(kR, kRingPoints),
                pointsProfile(rectangleProfile(kR, kH)), ExtrudeDirection::Out, {});
    const double t = result.targetLength;
    EXPECT_NEAR(t, 0.1 * (2.0 + std::sqrt(2.0)) / 3.0, 0.02);
    expectGoodExtrusion(deck, result, loops, kR);
    const Extent e = extentOffDeck(deck.mesh);
    EXPECT_NEAR(e.maxZ, kH, 0.02 * t);
    EXPECT_NEAR(e.maxRadius, kR, 0.02 * t);
    EXPECT_GT(e.minZ, 0.0);
    // Flat top: every new vertex well inside the wall is at the top's height; the wall is
    // vertical: every vertex below the top is on the cylinder, up to the sagitta of a chord
    // (a point the optimizer puts on a wall edge between two ring vertices).
    const double sagitta = (1.5 * t) * (1.5 * t) / (8.0 * kR);
    for (auto v : deck.mesh.mesh().vertices()) {
        if (std::isfinite(deck.mesh.uv(v).x())) continue;
        const Vec3 p = deck.mesh.position(v);
        if (radial(p) < kR - 0.5 * t) {
            EXPECT_NEAR(p.z(), kH, 0.02 * t) << p.transpose();
        }
        if (p.z() < kH - 0.5 * t) {
            EXPECT_NEAR(radial(p), kR, 0.02 * t + sagitta) << p.transpose();
        }
    }
    EXPECT_NEAR(offDeckVolume(deck.mesh), kPi * kR * kR * kH, 0.02 * kPi * kR * kR * kH);
    // The profile as used: from P1' to P2' on the ring, in the plane y = 0.
    ASSERT_GE(result.profile.size(), 4u);
    EXPECT_LT((result.profile.front() - Vec3(-kR, 0, 0)).norm(), 1e-9);
    EXPECT_LT((result.profile.back() - Vec3(kR, 0, 0)).norm(), 1e-9);
    for (const Vec3& p : result.profile) EXPECT_NEAR(p.y(), 0.0, 1e-9);
}

TEST(Extrude, TriangleProfileMakesACone) {
    Deck deck = planeDeck(40);
    const int loops = boundaryLoops(deck.mesh.mesh());
    const ExtrudeResult result =
        extrude(deck.mesh, deck.surface.get(), circle(kR, kRingPoints),
                pointsProfile({Vec3(-kR, 0, 0), Vec3(0, 0, kH), Vec3(kR, 0, 0)}),
                ExtrudeDirection::Out, {});
    const double t = result.targetLength;
    expectGoodExtrusion(deck, result, loops, kR);
    const Extent e = extentOffDeck(deck.mesh);
    EXPECT_NEAR(e.maxZ, kH, 0.02 * t);
    EXPECT_LE(e.maxRadius, kR + 0.02 * t);
    // On the cone: radius = R (1 - z / H).
    for (auto v : deck.mesh.mesh().vertices()) {
        if (std::isfinite(deck.mesh.uv(v).x())) continue;
        const Vec3 p = deck.mesh.position(v);
        EXPECT_NEAR(radial(p), kR * (1.0 - p.z() / kH), 0.05 * t) << p.transpose();
    }
    EXPECT_NEAR(offDeckVolume(deck.mesh), kPi * kR * kR * kH / 3.0,
                0.03 * kPi * kR * kR * kH / 3.0);
}

TEST(Extrude, ScreenStrokeGivesTheSameBossAsTheProfileIn3D) {
    const ScreenCamera camera = isoCamera();
    for (const bool dense : {false, true}) {
        SCOPED_TRACE(dense ? "dense stroke" : "corner points only");
        Deck deck = planeDeck(40);
        const int loops = boundaryLoops(deck.mesh.mesh());
        std::vector<Vec3> profile = rectangleProfile(kR, kH);
        if (dense) profile = densify(profile, 0.03);
        const ExtrudeResult result =
            extrude(deck.mesh, deck.surface.get(), circle(kR, kRingPoints),
                    strokeProfile(profile, camera), ExtrudeDirection::Out, {});
        const double t = result.targetLength;
        expectGoodExtrusion(deck, result, loops, kR);
        const Extent e = extentOffDeck(deck.mesh);
        EXPECT_NEAR(e.maxZ, kH, 0.02 * t);
        EXPECT_NEAR(e.maxRadius, kR, 0.02 * t);
        // The stroke was unprojected onto the plane y = 0 (through P1', P2', parallel to n).
        for (const Vec3& p : result.profile) EXPECT_NEAR(p.y(), 0.0, 1e-6);
        EXPECT_NEAR(offDeckVolume(deck.mesh), kPi * kR * kR * kH, 0.02 * kPi * kR * kR * kH);
    }
}

TEST(Extrude, CavitiesGoTheOtherWay) {
    // The profile drawn above the deck (as a user sees it) is mirrored below it.
    for (const bool fromStroke : {false, true}) {
        SCOPED_TRACE(fromStroke ? "screen stroke" : "3D profile");
        Deck deck = planeDeck(40);
        const int loops = boundaryLoops(deck.mesh.mesh());
        const ExtrudeProfile profile = fromStroke
                                           ? strokeProfile(rectangleProfile(kR, kH), isoCamera())
                                           : pointsProfile(rectangleProfile(kR, kH));
        const ExtrudeResult result = extrude(deck.mesh, deck.surface.get(), circle(kR, kRingPoints),
                                             profile, ExtrudeDirection::In, {});
        const double t = result.targetLength;
        expectGoodExtrusion(deck, result, loops, kR);
        const Extent e = extentOffDeck(deck.mesh);
        EXPECT_NEAR(e.minZ, -kH, 0.02 * t);
        EXPECT_LT(e.maxZ, 0.0);
        EXPECT_NEAR(e.maxRadius, kR, 0.02 * t);
        EXPECT_NEAR(offDeckVolume(deck.mesh), -kPi * kR * kR * kH, 0.02 * kPi * kR * kR * kH);
    }
    // A cavity profile given below the deck is used as it is.
    Deck deck = planeDeck(40);
    extrude(deck.mesh, deck.surface.get(), circle(kR, kRingPoints),
            pointsProfile(rectangleProfile(kR, -kH)), ExtrudeDirection::In, {});
    EXPECT_NEAR(extentOffDeck(deck.mesh).minZ, -kH, 0.01);
}

TEST(Extrude, ExplicitTargetLengthSetsTheRingSpacing) {
    Deck deck = planeDeck(40);
    ExtrudeOptions options;
    options.targetLength = 0.15;
    const ExtrudeResult result =
        extrude(deck.mesh, deck.surface.get(), circle(kR, kRingPoints),
                pointsProfile(rectangleProfile(kR, kH)), ExtrudeDirection::Out, options);
    EXPECT_EQ(result.targetLength, 0.15);
    // Walls of height 0.6 at about 0.15: 4 steps; the top radius 0.8 at 0.15: about 5.
    EXPECT_GE(result.rings, 7);
    EXPECT_LE(result.rings, 11);
    EXPECT_NEAR(extentOffDeck(deck.mesh).maxZ, kH, 0.003);
}

TEST(Extrude, OffCentreBossOnACoarserDeck) {
    Deck deck = planeDeck(24);
    const int loops = boundaryLoops(deck.mesh.mesh());
    std::vector<Vec3> base = circle(0.5, 48);
    for (Vec3& p : base) p += Vec3(0.6, -0.3, 0);
    const std::vector<Vec3> profile = {Vec3(0.1, -0.3, 0), Vec3(0.2, -0.3, 0.5),
                                       Vec3(0.9, -0.3, 0.7), Vec3(1.1, -0.3, 0)};
    const ExtrudeResult result = extrude(deck.mesh, deck.surface.get(), base,
                                         pointsProfile(profile), ExtrudeDirection::Out, {});
    expectValidMesh(deck.mesh, nullptr, kAnyTopology, loops);
    EXPECT_EQ(selfIntersections(deck.mesh), 0);
    EXPECT_GE(result.quality.mean, 0.85);
    EXPECT_GE(result.quality.min, 0.3);
    EXPECT_GT(offDeckVolume(deck.mesh), 0.0);
}

// --- bad input: ExtrudeError, and the mesh exactly as before ---------------------------------

namespace {

// The message of the refused extrusion (which must leave the mesh exactly as it was).
std::string refusal(Deck& deck, const std::vector<Vec3>& base, const ExtrudeProfile& profile,
                    ExtrudeDirection direction = ExtrudeDirection::Out) {
    const ShellMesh before = deck.mesh;
    std::string message = "(no error)";
    try {
        extrude(deck.mesh, deck.surface.get(), base, profile, direction, {});
    } catch (const ExtrudeError& e) {
        message = e.what();
    }
    expectIdenticalMesh(deck.mesh, before);
    return message;
}

}  // namespace

TEST(ExtrudeErrors, OpenBaseRing) {
    Deck deck = planeDeck(20);
    std::vector<Vec3> arc;
    for (int i = 0; i <= 24; ++i)
        arc.emplace_back(kR * std::cos(kPi * i / 24), kR * std::sin(kPi * i / 24), 0);
    EXPECT_NE(refusal(deck, arc, pointsProfile(rectangleProfile(kR, kH))).find("base ring is open"),
              std::string::npos);
}

TEST(ExtrudeErrors, BaseStrokeOffTheSurface) {
    Deck deck = planeDeck(20);
    EXPECT_NE(refusal(deck, circle(kR, 32, 0.5), pointsProfile(rectangleProfile(kR, kH)))
                  .find("off the surface"),
              std::string::npos);
    std::vector<Vec3> outside = circle(kR, 32);
    outside[5] = Vec3(3.5, 0.2, 0);  // beyond the deck's edge
    EXPECT_NE(
        refusal(deck, outside, pointsProfile(rectangleProfile(kR, kH))).find("off the surface"),
        std::string::npos);
}

TEST(ExtrudeErrors, ProfilesThatFoldBack) {
    Deck deck = planeDeck(20);
    // Crosses itself.
    const std::vector<Vec3> crossing = {Vec3(-kR, 0, 0), Vec3(0.5, 0, 0.6), Vec3(-0.5, 0, 0.6),
                                        Vec3(kR, 0, 0)};
    EXPECT_NE(refusal(deck, circle(kR, 32), pointsProfile(crossing)).find("folds back"),
              std::string::npos);
    // Dips through the surface.
    const std::vector<Vec3> dipping = {Vec3(-kR, 0, 0), Vec3(-0.4, 0, 0.5), Vec3(0, 0, -0.3),
                                       Vec3(0.4, 0, 0.5), Vec3(kR, 0, 0)};
    EXPECT_NE(refusal(deck, circle(kR, 32), pointsProfile(dipping)).find("folds back"),
              std::string::npos);
    // The same fold drawn on the screen.
    EXPECT_NE(
        refusal(deck, circle(kR, 32), strokeProfile(crossing, isoCamera())).find("folds back"),
        std::string::npos);
}

TEST(ExtrudeErrors, ProfileEndsFarFromTheRing) {
    Deck deck = planeDeck(20);
    const std::vector<Vec3> profile = {Vec3(-kR, 0, 0.7), Vec3(-kR, 0, 1.0), Vec3(kR, 0, 1.0),
                                       Vec3(kR, 0, 0)};
    EXPECT_NE(refusal(deck, circle(kR, 32), pointsProfile(profile)).find("from the base ring"),
              std::string::npos);
    // Both ends at the same side of the ring.
    const std::vector<Vec3> oneSide = {Vec3(-kR, 0, 0), Vec3(-kR, 0, 0.5), Vec3(-kR + 0.05, 0, 0)};
    EXPECT_NE(
        refusal(deck, circle(kR, 32), pointsProfile(oneSide)).find("opposite sides of the ring"),
        std::string::npos);
}

TEST(ExtrudeErrors, SingularCamera) {
    Deck deck = planeDeck(20);
    ExtrudeProfile profile = strokeProfile(rectangleProfile(kR, kH), isoCamera());
    profile.camera->projection = {};
    EXPECT_NE(
        refusal(deck, circle(kR, 32), profile).find("camera: the projection matrix is singular"),
        std::string::npos);
    profile = strokeProfile(rectangleProfile(kR, kH), isoCamera());
    profile.camera->view.fill(1.0);
    EXPECT_NE(refusal(deck, circle(kR, 32), profile).find("camera: the view matrix is singular"),
              std::string::npos);
    profile = strokeProfile(rectangleProfile(kR, kH), isoCamera());
    profile.camera->viewport = {0.0, 600.0};
    EXPECT_NE(refusal(deck, circle(kR, 32), profile).find("viewport"), std::string::npos);
    // A stroke without a camera.
    profile.camera.reset();
    EXPECT_NE(refusal(deck, circle(kR, 32), profile).find("camera"), std::string::npos);
}

TEST(ExtrudeErrors, ViewAlongTheProfilePlane) {
    // Seen from straight above with an orthographic camera, the profile plane (vertical, through
    // the stroke's ends) is edge-on: no stroke point can be put on it.
    Deck deck = planeDeck(20);
    ScreenCamera camera;
    camera.view = lookAt(Vec3(0, 0, 9), Vec3(0, 0, 0), Vec3(0, 1, 0));
    Eigen::Matrix4d ortho = Eigen::Matrix4d::Identity();
    ortho(0, 0) = 1.0 / 2.0;
    ortho(1, 1) = 1.0 / 1.5;
    ortho(2, 2) = -2.0 / 99.9;
    ortho(2, 3) = -100.1 / 99.9;
    Eigen::Map<Eigen::Matrix4d>(camera.projection.data()) = ortho;
    camera.viewport = {800.0, 600.0};
    ExtrudeProfile profile;
    profile.camera = camera;
    const Vec2 a = toPixel(camera, Vec3(-kR, 0, 0)), b = toPixel(camera, Vec3(kR, 0, 0));
    profile.stroke = {a, a + Vec2(0, -80), b + Vec2(0, -80), b};
    EXPECT_NE(refusal(deck, circle(kR, 32), profile).find("edge-on"), std::string::npos);
}

TEST(ExtrudeErrors, BadBaseAndProfileSizes) {
    Deck deck = planeDeck(20);
    EXPECT_NE(
        refusal(deck, {Vec3(0, 0, 0), Vec3(0.5, 0, 0)}, pointsProfile(rectangleProfile(kR, kH)))
            .find("at least 3"),
        std::string::npos);
    EXPECT_NE(refusal(deck, circle(kR, 32), pointsProfile({Vec3(-kR, 0, 0)})).find("at least 2"),
              std::string::npos);
    EXPECT_NE(refusal(deck, circle(kR, 32), pointsProfile({Vec3(-kR, 0, 0), Vec3(kR, 0, 0)}))
                  .find("off the base ring"),
              std::string::npos);
}

// Failures after the imprint has edited the mesh: the ring (it crosses itself; it runs along
// the boundary) and the sweep (rings that would go backwards).
TEST(ExtrudeErrors, FailuresAfterTheImprintLeaveTheMeshAsItWas) {
    Deck deck = planeDeck(20);
    std::vector<Vec3> eight;
    for (int i = 0; i < 48; ++i) {
        const double t = 2.0 * kPi * i / 48;
        eight.emplace_back(kR * std::cos(t), 0.6 * std::sin(t) * std::cos(t), 0.0);
    }
    EXPECT_NE(refusal(deck, eight, pointsProfile(rectangleProfile(kR, kH)))
                  .find("base ring crosses itself"),
              std::string::npos);
    const std::vector<Vec3> boundary = {Vec3(-2, -2, 0), Vec3(2, -2, 0), Vec3(2, 2, 0),
                                        Vec3(-2, 2, 0)};
    EXPECT_NE(refusal(deck, boundary, pointsProfile(rectangleProfile(kR, kH)))
                  .find("lies on the boundary"),
              std::string::npos);
    // A simple polygon, but a zigzag: the chords swept up it would turn back on themselves.
    const std::vector<Vec3> zigzag = {Vec3(-kR, 0, 0), Vec3(0.5, 0, 0.2), Vec3(-0.5, 0, 0.4),
                                      Vec3(0.5, 0, 0.6), Vec3(kR, 0, 0)};
    const std::string zigzagRefusal = refusal(deck, circle(kR, 32), pointsProfile(zigzag));
    EXPECT_NE(zigzagRefusal.find("profile folds back: "), std::string::npos)
        << zigzagRefusal;
}

// No input makes the optimization fail, so this is its test: a checkpoint handed to extrude()
// and restored after a whole extrusion (optimization and regions included) gives back the mesh
// to the last bit and handle. Every change is handed over before it is made, so the same holds
// for a failure at any point.
TEST(ExtrudeCheckpoint, RestoringAfterASuccessUndoesTheWholeExtrusion) {
    struct Run {
        const char* name;
        int segments;
        std::vector<Vec3> base;
        ExtrudeProfile profile;
        ExtrudeDirection direction;
    };
    std::vector<Vec3> offCentre = circle(0.5, 48);
    for (Vec3& p : offCentre) p += Vec3(0.6, -0.3, 0);
    const std::vector<Run> runs = {
        {"boss", 40, circle(kR, kRingPoints), pointsProfile(rectangleProfile(kR, kH)),
         ExtrudeDirection::Out},
        {"cone", 20, circle(kR, 32),
         pointsProfile({Vec3(-kR, 0, 0), Vec3(0, 0, kH), Vec3(kR, 0, 0)}), ExtrudeDirection::Out},
        {"cavity from a stroke", 40, circle(kR, kRingPoints),
         strokeProfile(rectangleProfile(kR, kH), isoCamera()), ExtrudeDirection::In},
        {"off centre, coarse", 24, offCentre,
         pointsProfile(
             {Vec3(0.1, -0.3, 0), Vec3(0.2, -0.3, 0.5), Vec3(0.9, -0.3, 0.7), Vec3(1.1, -0.3, 0)}),
         ExtrudeDirection::Out},
    };
    for (const Run& run : runs) {
        SCOPED_TRACE(run.name);
        Deck deck = planeDeck(run.segments);
        deck.mesh.regions()[0].attributes.thickness = 0.02;
        const ShellMesh original = deck.mesh;
        MeshCheckpoint checkpoint(deck.mesh);
        const ExtrudeResult r = extrude(deck.mesh, deck.surface.get(), run.base, run.profile,
                                        run.direction, {}, &checkpoint);
        ASSERT_GT(r.facesAdded, 0);
        ASSERT_GT(deck.mesh.regions().size(), 1u);
        checkpoint.restore();
        expectIdenticalMesh(deck.mesh, original);
    }
    // A deck with two discs cut out (regions 1 and 2); the boss swallows disc 1, so finding the
    // regions again renumbers disc 2's faces, far from any edit: they go to the checkpoint too.
    SCOPED_TRACE("a region swallowed");
    Deck deck = planeDeck(40);
    for (const Vec3& centre : {Vec3(-0.8, -0.8, 0), Vec3(0.8, 0.8, 0)}) {
        std::vector<Vec3> disc = circle(0.3, 24);
        for (Vec3& p : disc) p += centre;
        imprintStroke(deck.mesh, deck.surface.get(), disc, true, ImprintOptions{});
    }
    deck.mesh.findRegions();
    ASSERT_EQ(deck.mesh.regions().size(), 3u);
    const int discTwo = deck.mesh.faceRegion(deck.mesh.nearestFace(Vec3(0.8, 0.8, 0)));
    std::vector<Vec3> base = circle(0.6, 48);
    for (Vec3& p : base) p += Vec3(-0.8, -0.8, 0);
    const ExtrudeProfile profile = pointsProfile(
        {Vec3(-1.4, -0.8, 0), Vec3(-1.4, -0.8, 0.4), Vec3(-0.2, -0.8, 0.4), Vec3(-0.2, -0.8, 0)});
    const ShellMesh original = deck.mesh;
    MeshCheckpoint checkpoint(deck.mesh);
    extrude(deck.mesh, deck.surface.get(), base, profile, ExtrudeDirection::Out, {}, &checkpoint);
    EXPECT_NE(deck.mesh.faceRegion(deck.mesh.nearestFace(Vec3(0.8, 0.8, 0))), discTwo);
    checkpoint.restore();
    expectIdenticalMesh(deck.mesh, original);
}

// --- the model operation ----------------------------------------------------------------------

namespace {

const char* kExtrudeModel = R"({"shellforge": 1, "name": "m",
  "surfaces": {"deck": {"type": "plane", "origin": [-2, -2, 0], "u": [4, 0, 0], "v": [0, 4, 0], "segments": [20, 20]}},
  "operations": [{"op": "extrude", "surface": "deck", "base": BASE,
                  "profile": {"points": [[-0.8, 0, 0], [-0.8, 0, 0.5], [0.8, 0, 0.5], [0.8, 0, 0]]}, "direction": "out"}]})";

std::string pointsJson(const std::vector<Vec3>& points) {
    std::string s = "[";
    for (const Vec3& p : points)
        s += (s.size() > 1 ? ", [" : "[") + std::to_string(p.x()) + ", " + std::to_string(p.y()) +
             ", " + std::to_string(p.z()) + "]";
    return s + "]";
}

std::string modelWithBase(const std::vector<Vec3>& base) {
    std::string text = kExtrudeModel;
    text.replace(text.find("BASE"), 4, pointsJson(base));
    return text;
}

}  // namespace

TEST(ExtrudeModel, RoundTripsAndEvaluates) {
    const Model model = parseModel(modelWithBase(circle(kR, 32)), "m.json");
    ASSERT_EQ(model.operations.size(), 1u);
    const auto& spec = std::get<ExtrudeSpec>(model.operations[0]);
    EXPECT_EQ(spec.base.size(), 32u);
    EXPECT_EQ(spec.profilePoints.size(), 4u);
    EXPECT_EQ(spec.direction, ExtrudeDirection::Out);
    const Model again = parseModel(writeModelJson(model), "written.json");
    EXPECT_TRUE(again == model);
    const Evaluation ev = evaluateModel(model, {"m.json"});
    ASSERT_EQ(ev.operations.size(), 1u);
    ASSERT_TRUE(ev.operations[0].extrude.has_value());
    EXPECT_GT(ev.operations[0].extrude->facesAdded, 0);
    EXPECT_NEAR(extentOffDeck(ev.surfaces[0].mesh).maxZ, 0.5, 0.01);
    EXPECT_EQ(ev.surfaces[0].extrudedBy, std::optional<std::size_t>(0));
}

TEST(ExtrudeModel, ScreenStrokeRoundTripsExactly) {
    const ScreenCamera camera = isoCamera();
    ExtrudeSpec op;
    op.surface = "deck";
    op.base = circle(kR, 32);
    for (const Vec3& p : rectangleProfile(kR, kH)) op.profileStroke.push_back(toPixel(camera, p));
    op.profileCamera = ScreenCamera{camera.view, camera.projection, camera.viewport};
    op.direction = ExtrudeDirection::In;
    op.edgeLength = 0.12;
    Model model = parseModel(modelWithBase(circle(kR, 32)), "m.json");
    model.operations = {op};
    const Model again = parseModel(writeModelJson(model), "written.json");
    EXPECT_TRUE(again == model);
    const Evaluation ev = evaluateModel(again, {"m.json"});
    EXPECT_NEAR(extentOffDeck(ev.surfaces[0].mesh).minZ, -kH, 0.01);
}

TEST(ExtrudeModel, FailureNamesTheOperationAndLeavesTheEvaluationUnchanged) {
    std::vector<Vec3> arc;
    for (int i = 0; i <= 12; ++i)
        arc.emplace_back(kR * std::cos(kPi * i / 12), kR * std::sin(kPi * i / 12), 0);
    const Model bad = parseModel(modelWithBase(arc), "m.json");
    Model meshOnly = bad;
    meshOnly.operations.clear();
    Evaluation ev = evaluateModel(meshOnly, {"m.json"});
    const ShellMesh before = ev.surfaces[0].mesh;
    try {
        applyOperation(bad, 0, ev, "m.json");
        FAIL() << "no error";
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find(
                      "m.json: operations[0]: extrude on surface \"deck\": base ring is open"),
                  std::string::npos)
            << e.what();
    }
    expectIdenticalMesh(ev.surfaces[0].mesh, before);
    EXPECT_TRUE(ev.operations.empty());
    EXPECT_FALSE(ev.surfaces[0].extrudedBy.has_value());
}

TEST(ExtrudeModel, ReaderErrorsNameThePath) {
    auto errorOf = [](const std::string& text) {
        try {
            parseModel(text, "m.json");
        } catch (const ModelError& e) {
            return std::string(e.what());
        }
        return std::string("(no error)");
    };
    std::string text = modelWithBase(circle(kR, 8));
    std::string wrong = text;
    wrong.replace(wrong.find("\"direction\": \"out\""), 18, "\"direction\": \"up\"");
    EXPECT_NE(errorOf(wrong).find("m.json: operations[0].direction: expected \"out\" (a boss) or "
                                  "\"in\" (a cavity), got \"up\""),
              std::string::npos);
    wrong = text;
    wrong.replace(wrong.find("\"profile\": {"), 12, "\"profile\": {\"stroke\": [[1, 2]], ");
    EXPECT_NE(errorOf(wrong).find("m.json: operations[0].profile: expected either \"stroke\""),
              std::string::npos);
    wrong = text;
    wrong.replace(wrong.find("\"surface\": \"deck\""), 17, "\"surface\": \"dek\"");
    EXPECT_NE(errorOf(wrong).find("m.json: operations[0].surface: surface \"dek\" is not defined"),
              std::string::npos);
    wrong = text;
    wrong.replace(wrong.find("\"direction\""), 0, "\"colour\": 1, ");
    EXPECT_NE(errorOf(wrong).find("m.json: operations[0].colour: unknown key"), std::string::npos);
}
