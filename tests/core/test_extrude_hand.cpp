// Sketch-and-extrude with strokes as a hand draws them (issue 12 item 4): generated variants of
// a boss's base ring and silhouette with jitter of a few pixels, uneven mouse speed (uneven
// spacing), an overshoot of the closing point by 1-5 mouse steps, a small loop at the close and
// uneven silhouette corners. Every variant must extrude with the scripted examples' floors:
// min alpha >= 0.3 on the ring's neighbourhood, no face below 0.2, three regions (deck, wall,
// flat top) and the mesh invariants.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "geometry/stroke.h"
#include "geometry/surface.h"
#include "mesh/structured_mesh.h"
#include "mesh_invariants.h"
#include "screen_cameras.h"
#include "ops/extrude.h"

using namespace shellforge;
using shellforge::testing::boundaryLoops;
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

using test::toPixel;

// Seen from the side and a little above, as a user orbits to draw the silhouette.
ScreenCamera sideCamera() { return test::cameraAt(Vec3(0.3, -6, 2.5), Vec3(0, 0, 0.4)); }

// About one screen pixel on the deck at the base ring, seen from above (a 800 x 600 view of the
// 4 x 4 deck): jitter and mouse steps are given in these.
constexpr double kPixel = 0.008;

// How a hand draws one variant.
struct HandStyle {
    double jitterPx = 0.0;                     // noise of each point (uniform, +-)
    double minStepPx = 6.0, maxStepPx = 6.0;   // mouse step between events (uneven speed)
    int overshootSteps = 0;                    // past the start
    double closingLoopPx = 0.0;                // radius of a small loop at the close
    double tiltDeg = 0.0;                      // the silhouette's top, against the base
    double leanDeg = 0.0;                      // its sides, against the normal
    double cornerJitterPx = 0.0;               // the corners placed unevenly
};

struct Variant {
    std::string name;
    unsigned seed = 0;
    HandStyle style;
};

// The base ring: a circle of radius r about `centre`, drawn with the style's steps, jitter,
// overshoot and closing loop, starting at angle `start`.
std::vector<Vec3> handRing(const Vec3& centre, double r, double start, const HandStyle& style,
                           std::mt19937& rng) {
    std::uniform_real_distribution<double> step(style.minStepPx, style.maxStepPx);
    std::uniform_real_distribution<double> jitter(-style.jitterPx, style.jitterPx);
    auto noisy = [&](const Vec3& p) -> Vec3 { return p + kPixel * Vec3(jitter(rng), jitter(rng), 0.0); };
    std::vector<Vec3> points;
    double angle = 0.0;
    const double full = 2.0 * kPi;
    while (angle < full) {
        points.push_back(noisy(centre + r * Vec3(std::cos(start + angle), std::sin(start + angle), 0)));
        angle += step(rng) * kPixel / r;
    }
    // Back at the start: overshoot by some mouse steps, or a small loop there.
    for (int k = 0; k < style.overshootSteps; ++k) {
        points.push_back(noisy(centre + r * Vec3(std::cos(start + angle), std::sin(start + angle), 0)));
        angle += step(rng) * kPixel / r;
    }
    if (style.closingLoopPx > 0.0) {
        const Vec3 at = centre + r * Vec3(std::cos(start + angle), std::sin(start + angle), 0);
        const Vec3 outward = (at - centre).normalized();
        const Vec3 loopCentre = at + style.closingLoopPx * kPixel * outward;
        for (int k = 0; k <= 10; ++k) {
            const double a = kPi + 2.0 * kPi * k / 10.0 + std::atan2(outward.y(), outward.x());
            points.push_back(noisy(loopCentre + style.closingLoopPx * kPixel * Vec3(std::cos(a), std::sin(a), 0)));
        }
    }
    return points;
}

// The silhouette of a flat-topped boss of height h over the ring's diameter along x, drawn on
// the screen of `camera`: up one side, across the top, down the other, with the style's tilt,
// lean, uneven corners, steps and jitter (in screen pixels).
std::vector<Vec2> handSilhouette(const Vec3& centre, double r, double h, const HandStyle& style,
                                 const ScreenCamera& camera, std::mt19937& rng) {
    std::uniform_real_distribution<double> step(style.minStepPx, style.maxStepPx);
    std::uniform_real_distribution<double> jitter(-style.jitterPx, style.jitterPx);
    std::uniform_real_distribution<double> cornerShift(-style.cornerJitterPx, style.cornerJitterPx);
    const double lean = std::tan(style.leanDeg * kPi / 180.0) * h;
    const double rise = std::tan(style.tiltDeg * kPi / 180.0) * 2.0 * r;
    std::vector<Vec2> corners{
        toPixel(camera, centre + Vec3(-r, 0, 0)),
        toPixel(camera, centre + Vec3(-r + lean, 0, h - 0.5 * rise)),
        toPixel(camera, centre + Vec3(r - lean, 0, h + 0.5 * rise)),
        toPixel(camera, centre + Vec3(r, 0, 0))};
    for (std::size_t k = 1; k + 1 < corners.size(); ++k)
        corners[k] += Vec2(cornerShift(rng), cornerShift(rng));
    std::vector<Vec2> stroke{corners.front()};
    for (std::size_t k = 0; k + 1 < corners.size(); ++k) {
        const Vec2 a = corners[k], b = corners[k + 1];
        const double length = (b - a).norm();
        for (double s = step(rng); s < length; s += step(rng))
            stroke.push_back(a + (b - a) * (s / length) + Vec2(jitter(rng), jitter(rng)));
        stroke.push_back(b + (k + 2 < corners.size() ? Vec2(jitter(rng), jitter(rng)) : Vec2(0, 0)));
    }
    return stroke;
}

std::vector<Variant> handVariants() {
    std::vector<Variant> v;
    auto add = [&](std::string name, unsigned seed, HandStyle s) { v.push_back({std::move(name), seed, s}); };
    HandStyle clean;
    add("even steps, no jitter", 1, clean);
    for (unsigned seed = 2; seed <= 4; ++seed) {
        HandStyle s;
        s.jitterPx = 1.5 + seed * 0.5;
        add("jitter " + std::to_string(s.jitterPx).substr(0, 3) + " px", seed, s);
    }
    for (unsigned seed = 5; seed <= 7; ++seed) {
        HandStyle s;
        s.minStepPx = 1.0;
        s.maxStepPx = 6.0 + 3.0 * (seed - 5);
        s.jitterPx = 1.0;
        add("uneven steps 1-" + std::to_string(int(s.maxStepPx)) + " px", seed, s);
    }
    for (int k = 1; k <= 5; ++k) {
        HandStyle s;
        s.overshootSteps = k;
        s.jitterPx = 1.5;
        s.minStepPx = 3.0, s.maxStepPx = 9.0;
        add("overshoot " + std::to_string(k) + " steps", 10u + unsigned(k), s);
    }
    for (unsigned seed = 20; seed <= 22; ++seed) {
        HandStyle s;
        s.closingLoopPx = 3.0 + 2.0 * (seed - 20);
        s.jitterPx = 1.0;
        s.minStepPx = 3.0, s.maxStepPx = 8.0;
        add("loop " + std::to_string(int(s.closingLoopPx)) + " px at the close", seed, s);
    }
    for (unsigned seed = 30; seed <= 33; ++seed) {
        HandStyle s;
        s.tiltDeg = (seed % 2 ? -1.0 : 1.0) * (1.5 + 0.8 * (int(seed) - 30));
        s.leanDeg = 3.0 * (int(seed) - 31);
        s.cornerJitterPx = 4.0;
        s.jitterPx = 1.5;
        s.minStepPx = 2.0, s.maxStepPx = 10.0;
        add("tilted top " + std::to_string(s.tiltDeg).substr(0, 4) + " deg", seed, s);
    }
    for (unsigned seed = 40; seed <= 42; ++seed) {
        HandStyle s;  // everything at once
        s.jitterPx = 2.5;
        s.minStepPx = 1.0, s.maxStepPx = 12.0;
        s.overshootSteps = int(seed - 39);
        s.tiltDeg = 2.5;
        s.cornerJitterPx = 5.0;
        add("all at once " + std::to_string(seed - 39), seed, s);
    }
    return v;
}

// Faces below `alpha` in the whole mesh.
int facesBelow(const ShellMesh& m, double alpha) {
    int count = 0;
    for (auto f : m.mesh().faces()) count += m.faceAlpha(f) < alpha;
    return count;
}

// The height range of the top region: 0 when the top is flat and parallel to the deck, as drawn.
double topRegionHeightRange(const ShellMesh& m) {
    const TriMesh& mesh = m.mesh();
    // The face whose centroid is highest lies in the top (a wall face reaches down).
    TriMesh::FaceHandle highest;
    double highestZ = -1e300;
    for (auto f : mesh.faces()) {
        double z = 0.0;
        for (auto v : mesh.fv_range(f)) z += m.position(v).z() / 3.0;
        if (z > highestZ) highestZ = z, highest = f;
    }
    const int top = m.faceRegion(highest);
    double lo = 1e300, hi = -1e300;
    for (auto f : mesh.faces()) {
        if (m.faceRegion(f) != top) continue;
        for (auto v : mesh.fv_range(f)) {
            lo = std::min(lo, m.position(v).z());
            hi = std::max(hi, m.position(v).z());
        }
    }
    return hi - lo;
}

int regionCount(const ShellMesh& m) {
    std::set<int> regions;
    for (auto f : m.mesh().faces()) regions.insert(m.faceRegion(f));
    return int(regions.size());
}

// The minimum alpha of the faces within `reach` of the ring circle (the deck around it) or off
// the surface (the wall and the top).
double minAlphaNearRing(const ShellMesh& m, const Vec3& centre, double r, double reach) {
    double lo = 1.0;
    for (auto f : m.mesh().faces()) {
        bool near = false;
        for (auto v : m.mesh().fv_range(f)) {
            const Vec3 p = m.position(v);
            near = near || !std::isfinite(m.uv(v).x()) ||
                   std::abs(std::hypot(p.x() - centre.x(), p.y() - centre.y()) - r) < reach;
        }
        if (near) lo = std::min(lo, m.faceAlpha(f));
    }
    return lo;
}

}  // namespace

TEST(ExtrudeByHand, TwentyHandDrawnBossesKeepTheScriptedFloors) {
    const ScreenCamera camera = sideCamera();
    const std::vector<Variant> variants = handVariants();
    ASSERT_GE(variants.size(), 20u);
    std::printf("%-28s %6s %6s %8s %8s %6s %7s %8s\n", "variant", "base", "prof", "ringMin",
                "zoneMin", "<0.2", "regions", "top dz");
    for (const Variant& variant : variants) {
        SCOPED_TRACE(variant.name);
        std::mt19937 rng(variant.seed);
        // The ring lands anywhere on the grid, which is of one of three sizes.
        std::uniform_real_distribution<double> offset(-0.1, 0.1);
        const Vec3 centre(0.1 + offset(rng), -0.05 + offset(rng), 0.0);
        const double r = 0.7, h = 0.5;
        const double start = std::uniform_real_distribution<double>(0.0, 2.0 * kPi)(rng);
        const int deckQuads = std::array<int, 3>{40, 34, 28}[variant.seed % 3];
        const std::vector<Vec3> base = handRing(centre, r, start, variant.style, rng);
        ExtrudeProfile profile;
        profile.stroke = handSilhouette(centre, r, h, variant.style, camera, rng);
        profile.camera = camera;
        Deck deck = planeDeck(deckQuads);  // edges 0.1 to 0.14
        const int loops = boundaryLoops(deck.mesh.mesh());
        ExtrudeResult result;
        try {
            result = extrude(deck.mesh, deck.surface.get(), base, profile, ExtrudeDirection::Out, {});
        } catch (const ExtrudeError& e) {
            std::printf("%-28s %6zu %6zu refused: %s\n", variant.name.c_str(), base.size(),
                        profile.stroke.size(), e.what());
            ADD_FAILURE() << "refused: " << e.what();
            continue;
        }
        const double ringMin = minAlphaNearRing(deck.mesh, centre, r, 2.0 * result.targetLength);
        const int below = facesBelow(deck.mesh, 0.2);
        const int regions = regionCount(deck.mesh);
        const double topRange = topRegionHeightRange(deck.mesh);
        std::printf("%-28s %6zu %6zu %8.3f %8.3f %6d %7d %8.1e\n", variant.name.c_str(),
                    base.size(), profile.stroke.size(), ringMin, result.quality.min, below, regions,
                    topRange);
        EXPECT_GE(ringMin, 0.3);
        EXPECT_GE(result.quality.min, 0.3);
        EXPECT_EQ(below, 0);
        EXPECT_EQ(regions, 3);
        EXPECT_LT(topRange, 1e-9);  // the flat top is one level region, not tilted
        expectValidMesh(deck.mesh, nullptr, kAnyTopology, loops, 0.2);
    }
}

