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
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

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

struct DragRun {
    std::vector<double> seconds;  // per drag step (evaluate() only)
    std::vector<int> triangles;   // per step: the union's triangles
    std::vector<double> volumes;  // per step: its volume
    EvaluationCache::Stats cache;
};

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

DragRun drag(const fs::path& model, int steps, bool caching) {
    EditableDocument doc;
    doc.setCaching(caching);
    doc.open(model.string());
    DragRun run;
    if (!doc.evaluate()) {
        std::fprintf(stderr, "evaluation failed: %s\n", doc.error().c_str());
        std::exit(1);
    }
    Vec3 start = Vec3::Zero();
    for (const Handle& h : doc.handles())
        if (h.name == "b" && h.kind == HandleKind::Placement) start = h.position;
    for (int step = 1; step <= steps; ++step) {
        for (const Handle& h : doc.handles())
            if (h.name == "b" && h.kind == HandleKind::Placement)
                h.apply(start + step * Vec3(0.011, -0.007, 0.005));
        const auto t0 = SteadyClock::now();
        const bool ok = doc.evaluate();
        run.seconds.push_back(secondsSince(t0));
        if (!ok) {
            std::fprintf(stderr, "step %d failed: %s\n", step, doc.error().c_str());
            std::exit(1);
        }
        run.triangles.push_back(doc.evaluation()->operations[0].boolean->triangles);
        run.volumes.push_back(doc.evaluation()->operations[0].boolean->volume);
    }
    run.cache = doc.cache().stats();
    return run;
}

double mean(const std::vector<double>& v) {
    double sum = 0;
    for (double x : v) sum += x;
    return v.empty() ? 0.0 : sum / double(v.size());
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<long> sizes{10000, 100000};
    int steps = 10;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--sizes") && i + 1 < argc) {
            auto parsed = parseSizeList(argv[++i]);
            if (!parsed) return std::fprintf(stderr, "bad --sizes\n"), 2;
            sizes = *parsed;
        } else if (!std::strcmp(argv[i], "--steps") && i + 1 < argc) {
            steps = std::max(1, std::atoi(argv[++i]));
        } else {
            return std::fprintf(stderr,
                                "usage: bench_boolean_drag [--sizes 10000,100000] [--steps 10]\n"),
                   2;
        }
    }
    std::printf("%9s %8s | %-27s | %-27s | %6s %5s\n", "faces", "steps",
                "no cache: median mean first", "cache: median mean first", "ratio", "same");
    for (long faces : sizes) {
        const auto [ka, kb] = subdivisionsFor(faces);
        const long total = 20L * (1L << (2 * ka)) + 20L * (1L << (2 * kb));
        const fs::path model = writeModel(faces);
        const DragRun before = drag(model, steps, false);
        const DragRun after = drag(model, steps, true);
        bool same = true;
        for (int s = 0; s < steps; ++s)
            same = same && before.triangles[std::size_t(s)] == after.triangles[std::size_t(s)] &&
                   std::abs(before.volumes[std::size_t(s)] - after.volumes[std::size_t(s)]) <=
                       1e-12 * std::abs(before.volumes[std::size_t(s)]);
        std::printf("%9ld %8d | %8.1f %8.1f %8.1f ms | %8.1f %8.1f %8.1f ms | %6.2f %5s\n", total,
                    steps, 1e3 * median(before.seconds), 1e3 * mean(before.seconds),
                    1e3 * before.seconds[0], 1e3 * median(after.seconds), 1e3 * mean(after.seconds),
                    1e3 * after.seconds[0], median(before.seconds) / median(after.seconds),
                    same ? "yes" : "NO");
        std::printf(
            "%9s cache: %d file repairs, %d hits, %d live builds, %d live steps, %d from scratch\n",
            "", after.cache.fileRepairs, after.cache.fileHits, after.cache.liveBuilds,
            after.cache.liveSteps, after.cache.freshBooleans);
    }
    return 0;
}
