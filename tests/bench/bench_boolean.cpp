// bench_boolean: the union of two overlapping UV spheres (radius 1; the second rotated by 0.5
// rad about (1, 2, 3) and shifted by 0.3 along (1, 1, 1)/sqrt 3) at about 10k, 100k and 1M
// faces in total.
//
//   bench_boolean [--sizes 10000,100000,1000000] [--runs N] [--no-cgal]
//
// Prints per-stage times of booleanMeshes (index, intersect, re-triangulate, regions, classify,
// select, quality: the planar re-mesh of the split triangles), end to end, faces per second (input faces over end to end), and memory: the growth
// of the process peak (VmHWM, reset before the call) during the call, per input face. With CGAL
// found at configure time (find_package(CGAL QUIET); never a dependency of the product) it
// also runs PMP::corefine_and_compute_union on the same meshes (Surface_mesh, Epick; conversion
// outside the clock) and prints the ratio and both volumes side by side. Times are medians of
// the runs (3 unless --runs). The first run of each, with the memory measure, starts from a
// trimmed heap, every page fresh (a page fault costs ~9 us on this project's virtual machines):
// its times are printed too. Targets from the issue: at 1M faces a quarter of CGAL's time end
// to end, under 400 B per face.
// Also the interactive case: b dragged in small steps, the union recomputed each step, from
// scratch and by LiveBoolean (ops/live_boolean.h: indexes and adjacency kept live), wall and
// CPU time per step side by side, and whether the two agree (target from the issue: under
// 50 ms per edit at 100k faces with the indexes live).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <sys/resource.h>
#include <string>
#include <vector>

#include "geometry/heap_reuse.h"
#include "../core/facet_shapes.h"
#include "bench_util.h"
#include "geometry/stopwatch.h"
#include "ops/live_boolean.h"
#include "ops/mesh_boolean.h"

#ifdef SHELLFORGE_BENCH_WITH_CGAL
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Surface_mesh.h>
#endif

namespace shellforge {
namespace {

using bench::median;

struct Memory {
    double growth = 0.0;  // peak during the call minus the resident size before it, bytes
    bool isolated = false;
};

template <class Work>
Memory measureMemory(Work&& work) {
    Memory m;
    bench::trimHeap();
    m.isolated = bench::resetPeak();
    const double before = bench::statusBytes("VmRSS");
    work();
    m.growth = std::max(0.0, bench::statusBytes("VmHWM") - before);
    return m;
}

// CPU seconds of this thread: on a machine shared with other work the wall clock of a step
// includes the time others had the core, its CPU time does not.
double threadCpuSeconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

struct EditTimes {
    double rebuilt = -1.0;  // median seconds per step, booleanMeshes from scratch; -1: a step failed
    double live = -1.0;     // the same with LiveBoolean::apply (indexes kept live)
    double rebuiltCpu = -1.0, liveCpu = -1.0;  // the same in CPU time of the thread
    // LiveBoolean::apply with Pass::Preview (no quality pass, as in a drag), wall and CPU.
    double preview = -1.0, previewCpu = -1.0;
    bool previewSame = true;  // every preview step: closed, volume within 1e-9 of the rebuilt
    double setup = 0.0;     // LiveBoolean construction, once, s
    bool same = true;       // every step: live and rebuilt results have equal counts and volume
    BooleanTimes liveStages;  // of the last live step (stages; the moved copy is outside them)
    double liveRemesh = 0.0;  // of the last live step: the planar re-mesh within the quality stage
};

struct Row {
    std::size_t faces = 0;
    BooleanTimes times;  // medians per stage
    double faceRate = 0.0;
    EditTimes edit;  // per drag step of b (dragEditTimes)
    Memory memory;
    double volume = 0.0;
    int triangles = 0, curves = 0;
    bool closed = false;
    PlanarRemeshStats quality;  // of the first run
    bool cgal = false;
    double cgalTime = 0.0, cgalVolume = 0.0;
    double firstTotal = 0.0, cgalFirst = 0.0;  // the first run's (from a trimmed heap), s
    long firstFaults = 0;  // minor page faults (fresh pages) of the first run
    Memory cgalMemory;
    std::string cgalError;
};

#ifdef SHELLFORGE_BENCH_WITH_CGAL
using CgalKernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalMesh = CGAL::Surface_mesh<CgalKernel::Point_3>;

CgalMesh toCgal(const FacetMesh& m) {
    CgalMesh out;
    out.reserve(CgalMesh::size_type(m.points.size()),
                CgalMesh::size_type(3 * m.triangles.size() / 2),
                CgalMesh::size_type(m.triangles.size()));
    std::vector<CgalMesh::Vertex_index> vertex;
    vertex.reserve(m.points.size());
    for (const Vec3& p : m.points)
        vertex.push_back(out.add_vertex(CgalKernel::Point_3(p.x(), p.y(), p.z())));
    for (const auto& t : m.triangles)
        out.add_face(vertex[std::size_t(t[0])], vertex[std::size_t(t[1])],
                     vertex[std::size_t(t[2])]);
    return out;
}

void runCgal(const FacetMesh& a, const FacetMesh& b, int runs, Row& row) {
    namespace PMP = CGAL::Polygon_mesh_processing;
    std::vector<double> times;
    for (int run = 0; run < runs; ++run) {
        CgalMesh ca = toCgal(a), cb = toCgal(b), out;
        bool ok = false;
        auto work = [&] {
            const auto t0 = SteadyClock::now();
            ok = PMP::corefine_and_compute_union(ca, cb, out);
            times.push_back(secondsSince(t0));
        };
        if (run == 0)
            row.cgalMemory = measureMemory(work);
        else
            work();
        if (!ok) {
            row.cgalError = "corefine_and_compute_union returned false";
            return;
        }
        if (run == 0) row.cgalVolume = CGAL::to_double(PMP::volume(out));
    }
    row.cgal = true;
    row.cgalTime = median(times);
    row.cgalFirst = times.front();
}
#endif

// The interactive case: operand b dragged in 5 steps of 1e-3 along x (`drags` times over),
// the union recomputed at each step, first from scratch as booleanMeshes does (indexes built
// every time), then by a LiveBoolean made before the drag (the moved mesh is made inside its
// clock, outside the rebuilt one's); median seconds per step. The two runs are separate
// loops, so that each sees its own steady state (allocations, caches) as a drag would.
EditTimes dragEditTimes(const FacetMesh& a, const FacetMesh& b, int drags) {
    const int kSteps = 5 * drags;
    auto motion = [](int k) {
        RigidMotion m;
        m.translation = Vec3(1e-3 * ((k - 1) % 5 + 1), 0, 0);
        return m;
    };
    EditTimes out;
    std::vector<double> rebuilt, liveSteps, rebuiltCpu, liveCpu;
    std::vector<BooleanResult> fresh;
    for (int k = 1; k <= kSteps; ++k) {
        const FacetMesh moved = movedMesh(b, motion(k));
        const auto start = SteadyClock::now();
        const double cpu = threadCpuSeconds();
        fresh.push_back(booleanMeshes(a, moved, BooleanOperation::Union));
        rebuilt.push_back(secondsSince(start));
        rebuiltCpu.push_back(threadCpuSeconds() - cpu);
        fresh.back().mesh = FacetMesh{};  // only the figures are compared
    }
    auto start = SteadyClock::now();
    LiveBoolean live(a, b);
    out.setup = secondsSince(start);
    bool closed = true;
    for (int k = 1; k <= kSteps; ++k) {
        start = SteadyClock::now();
        const double cpu = threadCpuSeconds();
        const BooleanResult l = live.apply(BooleanOperation::Union, motion(k));
        liveSteps.push_back(secondsSince(start));
        liveCpu.push_back(threadCpuSeconds() - cpu);
        out.liveStages = l.times;
        out.liveRemesh = l.quality.seconds;
        const BooleanResult& r = fresh[std::size_t(k - 1)];
        closed = closed && r.closed && l.closed;
        out.same = out.same && r.triangles == l.triangles && l.closed == r.closed &&
                   l.components == r.components &&
                   std::abs(l.volume - r.volume) <= 1e-12 * std::abs(r.volume);
    }
    std::vector<double> previewSteps, previewCpu;
    for (int k = 1; k <= kSteps; ++k) {
        start = SteadyClock::now();
        const double cpu = threadCpuSeconds();
        const BooleanResult l = live.apply(BooleanOperation::Union, motion(k), LiveBoolean::Pass::Preview);
        previewSteps.push_back(secondsSince(start));
        previewCpu.push_back(threadCpuSeconds() - cpu);
        const BooleanResult& r = fresh[std::size_t(k - 1)];
        out.previewSame = out.previewSame && l.closed == r.closed && l.components == r.components &&
                          std::abs(l.volume - r.volume) <= 1e-9 * std::abs(r.volume);
    }
    if (closed) {
        out.rebuilt = median(rebuilt), out.live = median(liveSteps);
        out.rebuiltCpu = median(rebuiltCpu), out.liveCpu = median(liveCpu);
        out.preview = median(previewSteps), out.previewCpu = median(previewCpu);
    }
    return out;
}

Row runSize(long requested, int runs, bool withCgal) {
    // 2 s (r - 1) triangles per sphere with s = 2 r: about requested / 2 each.
    const int rings = std::max(4, int(std::lround(std::sqrt(double(requested) / 8.0))));
    const FacetMesh a = testing::uvSphere(Vec3::Zero(), 1.0, 2 * rings, rings);
    const Eigen::Matrix3d rot =
        Eigen::AngleAxisd(0.5, Vec3(1, 2, 3).normalized()).toRotationMatrix();
    const FacetMesh b =
        testing::transformed(a, rot, Vec3::Zero(), 0.3 * Vec3(1, 1, 1).normalized());
    Row row;
    row.faces = a.triangles.size() + b.triangles.size();
    std::vector<BooleanTimes> all;
    for (int run = 0; run < runs; ++run) {
        BooleanResult r;
        auto work = [&] {
            rusage u0{}, u1{};
            getrusage(RUSAGE_SELF, &u0);
            r = booleanMeshes(a, b, BooleanOperation::Union);
            getrusage(RUSAGE_SELF, &u1);
            if (run == 0) row.firstFaults = u1.ru_minflt - u0.ru_minflt;
        };
        if (run == 0)
            row.memory = measureMemory(work);
        else
            work();
        all.push_back(r.times);
        if (run == 0) {
            row.volume = r.volume;
            row.triangles = r.triangles;
            row.curves = r.curves;
            row.closed = r.closed;
            row.quality = r.quality;
        }
    }
    auto med = [&](double BooleanTimes::*field) {
        std::vector<double> v;
        for (const auto& t : all) v.push_back(t.*field);
        return median(v);
    };
    row.times.index = med(&BooleanTimes::index);
    row.times.intersect = med(&BooleanTimes::intersect);
    row.times.retriangulate = med(&BooleanTimes::retriangulate);
    row.times.regions = med(&BooleanTimes::regions);
    row.times.classify = med(&BooleanTimes::classify);
    row.times.select = med(&BooleanTimes::select);
    row.times.quality = med(&BooleanTimes::quality);
    row.times.total = med(&BooleanTimes::total);
    row.firstTotal = all.front().total;
    row.faceRate = double(row.faces) / row.times.total;
    // Three drags (15 steps) below 500k faces: on a shared machine 5 steps give a noisy median.
    row.edit = dragEditTimes(a, b, row.faces > 500000 ? 1 : 3);
#ifdef SHELLFORGE_BENCH_WITH_CGAL
    if (withCgal) runCgal(a, b, runs, row);
#else
    (void)withCgal;
#endif
    return row;
}

double ms(double s) { return 1e3 * s; }

void printRows(const std::vector<Row>& rows) {
    std::printf("\nShellForge booleanMeshes (union; ms, median)\n");
    std::printf("%9s | %7s %7s %7s %7s %7s %7s %7s | %8s | %9s | %7s | %6s %5s %6s\n", "faces", "index",
                "isect", "retri", "regions", "classify", "select", "quality", "e2e", "faces/s", "B/face",
                "curves", "closed", "tris");
    for (const Row& r : rows)
        std::printf(
            "%9zu | %7.1f %7.1f %7.1f %7.1f %7.1f %7.1f %7.1f | %8.1f | %9.3g | %7.0f | %6d %5s %6d\n",
            r.faces, ms(r.times.index), ms(r.times.intersect), ms(r.times.retriangulate),
            ms(r.times.regions), ms(r.times.classify), ms(r.times.select), ms(r.times.quality),
            ms(r.times.total), r.faceRate, r.memory.growth / double(r.faces), r.curves,
            r.closed ? "yes" : "NO", r.triangles);
    std::printf("  the first run, from a trimmed heap (every page fresh):\n");
    for (const Row& r : rows)
        std::printf("%9zu | e2e %.1f ms, %ld minor page faults\n", r.faces, ms(r.firstTotal), r.firstFaults);
    std::printf("\nquality pass (planar re-mesh of the split triangles)\n");
    std::printf("%9s | %7s %8s %5s %6s %6s %7s %7s | %9s %9s | %6s %6s\n", "faces", "patches", "remeshed",
                "good", "budget", "kept", "widened", "1 facet", "min alpha", "after", "<0.05", "forced");
    for (const Row& r : rows)
        std::printf("%9zu | %7d %8d %5d %6d %6d %7d %7d | %9.3g %9.3g | %6d %6d\n", r.faces, r.quality.patches,
                    r.quality.patchesRemeshed, r.quality.patchesGood, r.quality.patchesOverBudget,
                    r.quality.patchesKept, r.quality.patchesWidened, r.quality.patchesSingleFacet,
                    r.quality.minAlphaBefore, r.quality.minAlphaAfter, r.quality.belowFloor,
                    r.quality.forcedBelowFloor);
    std::printf("\ninteractive edit: b moved by 1e-3 per step, the union recomputed (ms per edit, median of 15 steps, 5 at 1M)\n");
    std::printf("%9s | %9s %9s | %9s %9s | %9s %9s | %10s | %4s | %s\n", "faces", "rebuilt", "(cpu)",
                "live", "(cpu)", "preview", "(cpu)", "live setup", "same", "target 50 ms (live)");
    for (const Row& r : rows)
        std::printf("%9zu | %9.1f %9.1f | %9.1f %9.1f | %9.1f %9.1f | %10.1f | %4s | %s\n", r.faces,
                    ms(r.edit.rebuilt), ms(r.edit.rebuiltCpu), ms(r.edit.live), ms(r.edit.liveCpu),
                    ms(r.edit.preview), ms(r.edit.previewCpu), ms(r.edit.setup),
                    r.edit.same && r.edit.previewSame ? "yes" : "NO",
                    r.edit.live < 0       ? "a step gave an open result"
                    : r.edit.live <= 0.05 ? "met"
                    : r.edit.liveCpu <= 0.05 ? "met in CPU time, not on the wall clock (shared machine?)"
                                             : "not met");
    std::printf("live stages of the last step (ms): %9s | %7s %7s %7s %7s %8s %7s %7s %7s\n", "faces",
                "index", "isect", "retri", "regions", "classify", "select", "quality", "remesh");
    for (const Row& r : rows) {
        const BooleanTimes& t = r.edit.liveStages;
        std::printf("%34s %9zu | %7.1f %7.1f %7.1f %7.1f %8.1f %7.1f %7.1f %7.1f\n", "", r.faces, ms(t.index),
                    ms(t.intersect), ms(t.retriangulate), ms(t.regions), ms(t.classify),
                    ms(t.select), ms(t.quality), ms(r.edit.liveRemesh));
    }
    std::printf("  rebuilt: booleanMeshes from scratch; live: LiveBoolean::apply (indexes and adjacency kept);\n"
                "  preview: the same without the quality pass (Pass::Preview, a drag's steps);\n"
                "  (cpu): CPU time of the thread; same: equal triangle counts, components, closedness and\n"
                "  volumes within 1e-12 relative at every step (previews: closedness, components, volume\n"
                "  within 1e-9)\n");
#ifdef SHELLFORGE_BENCH_WITH_CGAL
    std::printf(
        "\nCGAL %s PMP::corefine_and_compute_union on the same meshes (Surface_mesh, Epick; ms)\n",
        CGAL_VERSION_STR);
    std::printf("%9s | %9s %9s | %9s | %23s | %7s | %17s %17s %9s\n", "faces", "SF e2e", "CGAL", "SF/CGAL",
                "first run: SF CGAL ratio", "B/face", "SF volume", "CGAL volume", "rel diff");
    for (const Row& r : rows) {
        if (!r.cgal) {
            std::printf("%9zu | CGAL not run%s%s\n", r.faces, r.cgalError.empty() ? "" : ": ",
                        r.cgalError.c_str());
            continue;
        }
        std::printf("%9zu | %9.1f %9.1f | %9.3f | %7.1f %7.1f %7.3f | %7.0f | %17.12f %17.12f %9.2e\n", r.faces,
                    ms(r.times.total), ms(r.cgalTime), r.times.total / r.cgalTime, ms(r.firstTotal),
                    ms(r.cgalFirst), r.firstTotal / r.cgalFirst,
                    r.cgalMemory.growth / double(r.faces), r.volume, r.cgalVolume,
                    std::abs(r.volume - r.cgalVolume) / std::abs(r.cgalVolume));
    }
    std::printf("  targets at 1M faces: SF/CGAL <= 0.25, ShellForge under 400 B/face\n");
#else
    std::printf("\n(CGAL not found at configure time: no comparison)\n");
#endif
    std::printf(
        "  B/face = growth of the peak resident size (VmHWM reset before the call) over the input "
        "faces%s\n",
        rows.empty() || rows[0].memory.isolated ? "" : " (VmHWM could not be reset: upper bound)");
}

}  // namespace
}  // namespace shellforge

int main(int argc, char** argv) {
    shellforge::keepFreedMemoryForReuse();  // as the programs run (geometry/heap_reuse.h)
    using namespace shellforge;
    std::vector<long> sizes{10000, 100000, 1000000};
    int runsOverride = 0;
    bool withCgal = true;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--sizes" && i + 1 < argc) {
            const std::string list = argv[++i];
            const auto parsed = bench::parseSizeList(list);
            if (!parsed) {
                std::fprintf(stderr, "%s: bad size in \"%s\" (at least 100; k, M allowed)\n", "bench_boolean", list.c_str());
                return 2;
            }
            sizes = *parsed;
        } else if (arg == "--runs" && i + 1 < argc) {
            runsOverride = std::atoi(argv[++i]);
            if (runsOverride < 1) {
                std::fprintf(stderr, "bench_boolean: --runs needs a positive count\n");
                return 2;
            }
        } else if (arg == "--no-cgal") {
            withCgal = false;
        } else {
            std::fprintf(stderr, "usage: %s [--sizes 10000,100000,1M] [--runs N] [--no-cgal]\n",
                         argv[0]);
            return 2;
        }
    }
    std::sort(sizes.begin(), sizes.end());
    std::printf(
        "bench_boolean: union of two UV spheres (r 1, the second rotated 0.5 rad and shifted "
        "0.3)\n");
    std::vector<Row> rows;
    for (long size : sizes) {
        const int runs = runsOverride ? runsOverride : 3;
        rows.push_back(runSize(size, runs, withCgal));
        std::printf("  %zu faces done\n", rows.back().faces);
        std::fflush(stdout);
    }
    printRows(rows);
    for (const Row& r : rows)
        if (!r.closed || r.curves != 1 || !r.edit.same) {
            std::printf("bench_boolean: unexpected result at %zu faces: %d curves, %s%s\n", r.faces,
                        r.curves, r.closed ? "closed" : "not closed",
                        r.edit.same ? "" : ", live edit differs from the rebuilt one");
            return 1;
        }
    return 0;
}
