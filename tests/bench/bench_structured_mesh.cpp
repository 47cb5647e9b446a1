// Benchmark: structured meshing + face R-tree of a large cylinder, flattening it for export, and
// writing it as Gmsh MSH 4.1. Prints figures only; it never asserts a time (timings on a shared
// machine are noise for a test). ctest runs it at a small size as a smoke test so it cannot rot.
//
//   bench_structured_mesh [segmentsU segmentsV]     (default 1000 500: 1,000,000 triangles)
//
// Targets (2-core machine): mesh + index < 0.5 s and < 300 MB peak; MSH write < 1 s.
//
// Each phase runs 3 times and the median is printed. Peak memory is the process's VmHWM after
// the first run of a phase (the later runs reuse freed memory, so the first is the honest one).
// Where the kernel allows it, the peak is reset (clear_refs = 5) before each phase, so each
// phase's peak is its own and not inherited from an earlier phase.
//
// meshStructured is one call, and it builds the half-edge mesh and the R-tree concurrently
// (two threads), so its parts are timed from outside, each alone:
//   points       = the same grid evaluation loop as meshStructured (surface.point per node);
//   connectivity = the same OpenMesh calls as meshStructured's main thread, replayed on the
//                  produced mesh's faces: add_vertex + uv, add_face, edge flags, findRegions;
//   R-tree       = ShellMesh::rebuildFaceIndex() on the produced mesh (face boxes + bulk load,
//                  the work of meshStructured's second thread).
// The total is less than the sum of the parts when the two threads overlap.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <malloc.h>
#include <functional>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

#include "geometry/heap_reuse.h"
#include "bench_util.h"
#include "geometry/surface.h"
#include "io/mesh_io.h"
#include "mesh/structured_mesh.h"
#include "model/document.h"

using namespace shellforge;

namespace {

using Clock = std::chrono::steady_clock;

double seconds(const std::function<void()>& work) {
    const auto t0 = Clock::now();
    work();
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

using bench::median;
using bench::resetPeak;
using bench::trimHeap;
// In MiB; -1 if unavailable.
double statusMb(const char* field) {
    const double bytes = bench::statusBytes(field);
    return bytes < 0 ? -1.0 : bytes / (1024.0 * 1024.0);
}
double rssMb() { return statusMb("VmRSS"); }
double peakMb() { return statusMb("VmHWM"); }

struct PhaseMemory {
    double before = 0, peak = 0, after = 0;
    bool isolated = false;  // the peak was reset before the phase
};

// Runs `work` 3 times; the memory figures come from the first run.
std::vector<double> runPhase(const std::function<void()>& work, PhaseMemory& memory) {
    std::vector<double> times;
    for (int run = 0; run < 3; ++run) {
        if (run == 0) {
            trimHeap();
            memory.isolated = resetPeak();
            memory.before = rssMb();
        }
        times.push_back(seconds(work));
        if (run == 0) {
            memory.peak = peakMb();
            memory.after = rssMb();
        }
    }
    return times;
}

void printTime(const char* name, double t, double target) {
    if (target > 0)
        std::printf("  %-28s %8.3f s   (%.2f x target %.2f s)\n", name, t, t / target, target);
    else
        std::printf("  %-28s %8.3f s\n", name, t);
}
void printMemory(const char* name, const PhaseMemory& m, double target) {
    std::printf("  %-28s peak %7.1f MB%s, RSS %7.1f -> %7.1f MB (delta %+7.1f MB)", name, m.peak,
                m.isolated ? " (phase only)" : " (since start)", m.before, m.after, m.after - m.before);
    if (target > 0) std::printf("   (%.2f x target %.0f MB)", m.peak / target, target);
    std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
    shellforge::keepFreedMemoryForReuse();  // as the programs run (geometry/heap_reuse.h)
    int nu = 1000, nv = 500;
    if (argc == 3) {
        nu = std::atoi(argv[1]);
        nv = std::atoi(argv[2]);
    } else if (argc != 1) {
        std::fprintf(stderr, "usage: %s [segmentsU segmentsV]\n", argv[0]);
        return 2;
    }
    if (nu < 3 || nv < 1) {
        std::fprintf(stderr, "segments must be at least 3 (around) and 1 (along)\n");
        return 2;
    }
    constexpr double kMeshTarget = 0.5, kMeshMemoryTarget = 300.0, kWriteTarget = 1.0;
    const double startRss = rssMb();
    std::printf("bench_structured_mesh: cylinder %d x %d segments, %u hardware threads\n", nu, nv,
                std::thread::hardware_concurrency());
    std::printf("  each time is the median of 3 runs; memory is from the first run\n");

    const double tolerance = 1e-6;
    std::shared_ptr<const Surface> cylinder =
        makeCylinder(Vec3(0, 0, 0), Vec3(0, 0, 1), 1.0, 2.0, std::nullopt, tolerance);
    const SideParameters sides = SideParameters::uniform(nu, nv);

    // --- mesh + R-tree --------------------------------------------------------------------
    ShellMesh mesh;
    PhaseMemory meshMemory;
    const auto meshTimes = runPhase(
        [&] {
            mesh = ShellMesh();  // free the previous run's mesh first: measure one mesh, not two
            mesh = meshStructured(*cylinder, sides, tolerance);
        },
        meshMemory);
    // The split (see the header comment).
    std::vector<Vec3> points((std::size_t(nu) + 1) * (std::size_t(nv) + 1));
    std::vector<double> pointTimes, connectivityTimes, rtreeTimes;
    for (int run = 0; run < 3; ++run) {
        pointTimes.push_back(seconds([&] {
            for (int j = 0; j <= nv; ++j)
                for (int i = 0; i <= nu; ++i)
                    points[std::size_t(j) * std::size_t(nu + 1) + std::size_t(i)] =
                        cylinder->point(sides.bottom[std::size_t(i)], sides.left[std::size_t(j)]);
        }));
        connectivityTimes.push_back(seconds([&] {
            const TriMesh& from = mesh.mesh();
            ShellMesh replay;
            TriMesh& to = replay.mesh();
            to.reserve(from.n_vertices(), from.n_edges(), from.n_faces());
            for (auto v : from.vertices()) replay.setUv(to.add_vertex(from.point(v)), mesh.uv(v));
            for (auto f : from.faces()) {
                auto fv = from.cfv_iter(f);
                const auto a = *fv, b = *++fv, c = *++fv;
                to.add_face(a, b, c);
            }
            for (auto e : to.edges())
                replay.setEdgeFlags(e, to.is_boundary(e) ? std::uint8_t(EdgeOnBoundary) : std::uint8_t(0));
            replay.findRegions();
        }));
        rtreeTimes.push_back(seconds([&] { mesh.rebuildFaceIndex(); }));
    }
    points = {};
    const double meshTime = median(meshTimes), pointTime = median(pointTimes),
                 connectivityTime = median(connectivityTimes), rtreeTime = median(rtreeTimes);

    // --- flatten --------------------------------------------------------------------------
    Evaluation evaluation;
    evaluation.tolerance = tolerance;
    EvaluatedSurface evaluated;
    evaluated.name = "cylinder";
    evaluated.surface = cylinder;
    evaluated.mesh = std::move(mesh);
    evaluation.surfaces.push_back(std::move(evaluated));
    IndexedMesh flat;
    PhaseMemory flattenMemory;
    const auto flattenTimes = runPhase(
        [&] {
            flat = IndexedMesh();
            flat = flattenSurfaces(evaluation, {}, tolerance);
        },
        flattenMemory);

    // --- MSH write ------------------------------------------------------------------------
    const std::string path = (std::filesystem::temp_directory_path() /
                              ("bench_structured_mesh_" + std::to_string(::getpid()) + ".msh"))
                                 .string();
    PhaseMemory writeMemory;
    const auto writeTimes = runPhase([&] { writeMesh(path, flat); }, writeMemory);
    std::error_code ec;
    const auto fileSize = std::filesystem::file_size(path, ec);
    std::filesystem::remove(path, ec);

    const auto& triMesh = evaluation.surfaces[0].mesh.mesh();
    std::printf("  triangles %zu, vertices %zu (flattened: %zu triangles, %zu nodes)\n", triMesh.n_faces(),
                triMesh.n_vertices(), flat.triangles.size(), flat.nodes.size());
    std::printf("times:\n");
    printTime("mesh + R-tree (total)", meshTime, kMeshTarget);
    printTime("  points (alone)", pointTime, 0);
    printTime("  connectivity (alone)", connectivityTime, 0);
    printTime("  R-tree (alone)", rtreeTime, 0);
    printTime("  sum of the parts", pointTime + connectivityTime + rtreeTime, 0);
    printTime("flatten", median(flattenTimes), 0);
    printTime("MSH 4.1 write", median(writeTimes), kWriteTarget);
    std::printf("  MSH file size                %8.1f MB (%llu bytes)\n", double(fileSize) / 1e6,
                (unsigned long long)fileSize);
    std::printf("memory (RSS at start %.1f MB):\n", startRss);
    printMemory("mesh + R-tree", meshMemory, kMeshMemoryTarget);
    printMemory("flatten", flattenMemory, 0);
    printMemory("MSH write", writeMemory, 0);
    std::printf("  process peak (VmHWM) now     %7.1f MB, RSS delta since start %+7.1f MB\n", peakMb(),
                rssMb() - startRss);
    return 0;
}
