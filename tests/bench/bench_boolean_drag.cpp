// bench_boolean_drag: a drag of a Boolean operand through the EditableDocument, as the GUI runs
// it (issue 14 item 6). A model of two faceted icospheres in OFF files (radius 1 and 0.8, the
// second placed by a transform) and their union; b's placement handle is dragged in `steps`
// steps, and each step's evaluate() is timed, once without the evaluation cache (every step
// reads and repairs b's file and runs booleanMeshes from scratch: what evaluation did before
// model/evaluation_cache.h) and once with it (the repair kept, the Boolean through a
// LiveBoolean built at the first step). Prints the median, mean and first step of each, the
// ratio of medians, and whether the two agree at every step (triangles and volume).
//
//   bench_boolean_drag [--sizes 10000,100000] [--steps 10]
//
// Sizes are total input faces, rounded to the icospheres' 20 * 4^k (about 10k: 5120 + 5120;
// about 100k: 20480 + 81920).
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "geometry/heap_reuse.h"
#include "../core/facet_files.h"
#include "../core/facet_shapes.h"
#include "bench_util.h"
#include "geometry/stopwatch.h"
#include "model/editable_document.h"

using namespace shellforge;
using bench::median;
using bench::parseSizeList;
namespace fs = std::filesystem;

namespace {

enum class Mode { NoCache, Cache, Preview };

struct DragRun {
    std::vector<double> seconds;  // per drag step (evaluate() only)
    std::vector<double> cpu;      // the same in CPU seconds of the process
    double finalSeconds = 0.0, finalCpu = 0.0;  // Preview: endDrag() and the evaluate() after it
    std::vector<int> triangles;   // per step: the union's triangles
    std::vector<double> volumes;  // per step: its volume
    EvaluationCache::Stats cache;
};

// On a machine shared with other work a step's wall time includes the time others had the
// cores; its CPU time does not.
double processCpuSeconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// Subdivisions of the two icospheres for about `faces` faces in all.
std::pair<int, int> subdivisionsFor(long faces) {
    if (faces <= 20000) return {4, 4};   // 5120 + 5120
    if (faces <= 200000) return {5, 6};  // 20480 + 81920
    return {6, 7};                       // 81920 + 327680
}

fs::path writeModel(long faces) {
    const fs::path dir =
        fs::temp_directory_path() / ("shellforge_bench_boolean_drag_" + std::to_string(faces));
    fs::create_directories(dir);
    const auto [ka, kb] = subdivisionsFor(faces);
    testing::writeOff((dir / "a.off").string(), testing::icosphere(Vec3(0, 0, 0), 1.0, ka));
    testing::writeOff((dir / "b.off").string(), testing::icosphere(Vec3(0, 0, 0), 0.8, kb));
    const fs::path file = dir / "m.json";
    std::ofstream(file) << R"({"shellforge": 1, "surfaces": {
        "a": {"type": "mesh", "file": "a.off"},
        "b": {"type": "mesh", "file": "b.off", "transform": {"translate": [0.9, 0.13, 0.07],
              "rotate": {"axis": [1, 2, 3], "angle_deg": 29}}}},
      "operations": [{"op": "boolean", "operation": "union", "surfaces": ["a", "b"], "result": "c"}]})";
    return file;
}

DragRun drag(const fs::path& model, int steps, Mode mode) {
    EditableDocument doc;
    doc.setCaching(mode != Mode::NoCache);
    doc.open(model.string());
    DragRun run;
    if (!doc.evaluate()) {
        std::fprintf(stderr, "evaluation failed: %s\n", doc.error().c_str());
        std::exit(1);
    }
    Vec3 start = Vec3::Zero();
    for (const Handle& h : doc.handles())
        if (h.name == "b" && h.kind == HandleKind::Placement) start = h.position;
    if (mode == Mode::Preview) doc.beginDrag();
    for (int step = 1; step <= steps; ++step) {
        for (const Handle& h : doc.handles())
            if (h.name == "b" && h.kind == HandleKind::Placement)
                h.apply(start + step * Vec3(0.011, -0.007, 0.005));
        const auto t0 = SteadyClock::now();
        const double c0 = processCpuSeconds();
        const bool ok = doc.evaluate();
        run.seconds.push_back(secondsSince(t0));
        run.cpu.push_back(processCpuSeconds() - c0);
        if (!ok) {
            std::fprintf(stderr, "step %d failed: %s\n", step, doc.error().c_str());
            std::exit(1);
        }
        run.triangles.push_back(doc.evaluation()->operations[0].boolean->triangles);
        run.volumes.push_back(doc.evaluation()->operations[0].boolean->volume);
    }
    if (mode == Mode::Preview) {
        const auto t0 = SteadyClock::now();
        const double c0 = processCpuSeconds();
        doc.endDrag();
        const bool ok = doc.evaluate();
        run.finalSeconds = secondsSince(t0);
        run.finalCpu = processCpuSeconds() - c0;
        if (!ok) {
            std::fprintf(stderr, "the end of the drag failed: %s\n", doc.error().c_str());
            std::exit(1);
        }
        run.triangles.push_back(doc.evaluation()->operations[0].boolean->triangles);
        run.volumes.push_back(doc.evaluation()->operations[0].boolean->volume);
    }
    run.cache = doc.cache().stats();
    return run;
}


}  // namespace

int main(int argc, char** argv) {
    shellforge::keepFreedMemoryForReuse();  // as the programs run (geometry/heap_reuse.h)
    std::vector<long> sizes{10000, 100000};
    int steps = 10;
    bool previewOnly = false;  // for profiling: only the drag in preview mode
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--sizes") && i + 1 < argc) {
            auto parsed = parseSizeList(argv[++i]);
            if (!parsed) return std::fprintf(stderr, "bad --sizes\n"), 2;
            sizes = *parsed;
        } else if (!std::strcmp(argv[i], "--steps") && i + 1 < argc) {
            steps = std::max(1, std::atoi(argv[++i]));
        } else if (!std::strcmp(argv[i], "--preview-only")) {
            previewOnly = true;
        } else {
            return std::fprintf(stderr,
                                "usage: bench_boolean_drag [--sizes 10000,100000] [--steps 10] "
                                "[--preview-only]\n"),
                   2;
        }
    }
    std::printf("%9s %5s | %-9s | %-29s | %-19s | %s\n", "faces", "steps", "mode",
                "step: median (cpu) first, ms", "end of drag (cpu) ms", "same as no cache");
    for (long faces : sizes) {
        const auto [ka, kb] = subdivisionsFor(faces);
        const long total = 20L * (1L << (2 * ka)) + 20L * (1L << (2 * kb));
        const fs::path model = writeModel(faces);
        if (previewOnly) {
            const DragRun run = drag(model, steps, Mode::Preview);
            std::printf("%9ld preview step median %.1f ms (cpu %.1f), end %.1f ms\n", total,
                        1e3 * median(run.seconds), 1e3 * median(run.cpu), 1e3 * run.finalSeconds);
            continue;
        }
        const DragRun before = drag(model, steps, Mode::NoCache);
        const DragRun cached = drag(model, steps, Mode::Cache);
        const DragRun preview = drag(model, steps, Mode::Preview);
        // Cached steps: the same triangles and volume as from scratch; preview steps: the same
        // volume (the pass moves no surface) and, after endDrag, the last step's exact result.
        auto agrees = [&](const DragRun& run, bool triangles) {
            bool same = true;
            for (int s = 0; s < steps; ++s)
                same = same &&
                       (!triangles || before.triangles[std::size_t(s)] == run.triangles[std::size_t(s)]) &&
                       std::abs(before.volumes[std::size_t(s)] - run.volumes[std::size_t(s)]) <=
                           1e-9 * std::abs(before.volumes[std::size_t(s)]);
            return same;
        };
        const std::size_t last = std::size_t(steps - 1);
        const bool finalSame = preview.triangles.back() == before.triangles[last] &&
                               std::abs(preview.volumes.back() - before.volumes[last]) <=
                                   1e-12 * std::abs(before.volumes[last]);
        const auto row = [&](const char* mode, const DragRun& run, const char* same) {
            std::printf("%9ld %5d | %-9s | %8.1f (%7.1f) %8.1f | ", total, steps, mode,
                        1e3 * median(run.seconds), 1e3 * median(run.cpu), 1e3 * run.seconds[0]);
            if (run.finalSeconds > 0.0)
                std::printf("%8.1f (%7.1f)  | %s\n", 1e3 * run.finalSeconds, 1e3 * run.finalCpu, same);
            else
                std::printf("%19s | %s\n", "", same);
        };
        row("no cache", before, "-");
        row("cache", cached, agrees(cached, true) ? "yes" : "NO");
        std::string previewSame = std::string("volumes ") + (agrees(preview, false) ? "yes" : "NO") +
                                  ", end " + (finalSame ? "yes" : "NO");
        row("preview", preview, previewSame.c_str());
        std::printf("%9s cache: %d file repairs, %d hits, %d live builds, %d live steps, %d from "
                    "scratch, %d previews\n",
                    "", preview.cache.fileRepairs, preview.cache.fileHits, preview.cache.liveBuilds,
                    preview.cache.liveSteps, preview.cache.freshBooleans, preview.cache.previews);
    }
    return 0;
}
