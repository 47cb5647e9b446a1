// Benchmark: sketch-and-extrude on a large deck. A 64-point base ring swept into about 50 rings
// (a boss of height 40 edges with a flat top) on a plane deck of about 100k faces, optimization
// included. Prints figures only; it never asserts a time. ctest runs it small as a smoke test.
//
//   bench_extrude [--faces N] [--runs K]      (default 100000 faces, 5 runs)
//
// Target (2-core machine): extrusion plus optimization under 100 ms at 100k faces.
//
// Each run extrudes a fresh copy of the deck; the median of each stage over the runs is
// printed. "total" is extrude()'s own total: the stages plus what lies between them (finding
// the regions, counting), with the mesh edited in place behind a MeshCheckpoint. Next to it,
// timed on the same deck in every run, the full copy extrude() made before it worked in place
// (so that a failure left its input untouched): copying the mesh, and releasing the one it
// replaced. The fresh copy each run starts from is that same copy, made outside the timing.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "geometry/heap_reuse.h"
#include "bench_util.h"
#include "geometry/stopwatch.h"
#include "geometry/surface.h"
#include "mesh/structured_mesh.h"
#include "ops/extrude.h"

using namespace shellforge;

int main(int argc, char** argv) {
    shellforge::keepFreedMemoryForReuse();  // as the programs run (geometry/heap_reuse.h)
    double faces = 100000;
    int runs = 5;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--faces" && i + 1 < argc)
            faces = std::atof(argv[++i]);
        else if (a == "--runs" && i + 1 < argc)
            runs = std::max(1, std::atoi(argv[++i]));
        else {
            std::fprintf(stderr, "usage: bench_extrude [--faces N] [--runs K]\n");
            return 2;
        }
    }
    const int n = std::max(8, int(std::lround(std::sqrt(faces / 2.0))));
    const double size = 4.0, tol = 1e-9;
    auto surface =
        makePlane(Vec3(-size / 2, -size / 2, 0), Vec3(size, 0, 0), Vec3(0, size, 0), tol);
    const ShellMesh deck = meshStructured(*surface, SideParameters::uniform(n, n), tol);

    // Ring points about one target length apart: 64 of them, 40 wall rings and ~10 top rings.
    const double h = size / n;
    const double target = h * (2.0 + std::numbers::sqrt2) / 3.0;  // mean edge of the deck
    const double r = 64.0 * target / (2.0 * std::numbers::pi);
    const double height = 40.0 * target;
    std::vector<Vec3> base;
    for (int i = 0; i < 64; ++i) {
        const double a = 2.0 * std::numbers::pi * i / 64;
        base.emplace_back(r * std::cos(a) + 0.37 * h, r * std::sin(a) + 0.21 * h,
                          0.0);  // off the grid
    }
    ExtrudeProfile profile;
    const Vec3 c(0.37 * h, 0.21 * h, 0.0);
    profile.points = {c + Vec3(-r, 0, 0), c + Vec3(-r, 0, height), c + Vec3(r, 0, height),
                      c + Vec3(r, 0, 0)};
    ExtrudeOptions options;
    options.targetLength = target;

    std::printf(
        "bench_extrude: deck %d x %d quads, %zu faces; base ring 64 points, radius %.4g; boss "
        "height %.4g; "
        "edge %.4g\n",
        n, n, deck.faceCount(), r, height, target);
    std::vector<double> imprint, sweep, optimize, total, copy, release;
    ExtrudeResult last;
    for (int k = 0; k < runs; ++k) {
        const auto copyStart = SteadyClock::now();
        auto mesh = std::make_unique<ShellMesh>(deck);
        copy.push_back(secondsSince(copyStart));
        last = extrude(*mesh, surface.get(), base, profile, ExtrudeDirection::Out, options);
        imprint.push_back(last.imprintSeconds);
        sweep.push_back(last.sweepSeconds);
        optimize.push_back(last.optimizeSeconds);
        total.push_back(last.totalSeconds);
        const auto releaseStart = SteadyClock::now();
        mesh.reset();
        release.push_back(secondsSince(releaseStart));
    }
    std::printf(
        "  median of %d runs: imprint %.2f ms, sweep %.2f ms, optimize %.2f ms, total %.2f ms in "
        "place "
        "(target < 100 ms)\n",
        runs, 1e3 * bench::median(imprint), 1e3 * bench::median(sweep),
        1e3 * bench::median(optimize), 1e3 * bench::median(total));
    std::printf("  the full copy it no longer makes: %.2f ms (copy %.2f ms + release %.2f ms)\n",
                1e3 * (bench::median(copy) + bench::median(release)), 1e3 * bench::median(copy),
                1e3 * bench::median(release));
    std::printf("  rings %d, faces added %d, removed %d\n", last.rings, last.facesAdded,
                last.facesRemoved);
    const QualityStats& q = last.quality;
    std::printf(
        "  quality of the optimized zone (%zu faces): mean %.4f min %.4f max %.4f stddev %.4f\n  "
        "histogram:",
        q.count, q.mean, q.min, q.max, q.stddev);
    for (auto b : q.histogram) std::printf(" %zu", b);
    std::printf("\n");
    return 0;
}
