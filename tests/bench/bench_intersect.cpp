// Benchmark: the intersect operation (intersectSurfaces: curves, then both meshes trimmed and
// re-meshed) on the T joint of two cylinders, at about 10k, 100k, 1M and 4M faces in total.
// Prints figures only; it never asserts a time (timings on a shared machine are noise for a
// test). ctest runs it at 10k faces as a smoke test so it cannot rot.
//
//   bench_intersect [--sizes 10000,100000,1000000,4000000] [--runs N] [--no-cgal]
//
// Sizes accept k/M suffixes (10k, 1M). Each size runs 3 times and medians are printed; sizes
// above 2M faces run once unless --runs is given.
//
// The model: main cylinder center (0,0,-2), axis z, radius 1, height 4; branch cylinder center
// (0,0,0), axis x, radius 0.5, height 2: one closed curve around the branch where it leaves
// the main. The segment counts give both meshes square quads (each split into two triangles)
// of the same edge length h, h chosen so that the total face count is the size asked for:
// 2 (2 pi / h)(4 / h) + 2 (pi / h)(2 / h) = 20 pi / h^2.
//
// Per size and run (meshes copied from the pristine meshes outside any clock):
//   end to end   = rebuildFaceIndex(main) + rebuildFaceIndex(branch) + intersectSurfaces, on
//                  copies whose indexes were cleared first (the R-tree builds meshStructured
//                  does, here timed on their own: "R-tree A", "R-tree B");
//   intersect    = intersectSurfaces alone on copies that carry their indexes (the interactive
//                  case); its stages are IntersectOutcome's points, curves, remesh, smooth and
//                  total; remesh, smooth and regions are sums over both meshes, whose edits
//                  run side by side ("trim" is their wall time), and "rest" = total - points -
//                  curves - trim (checkpoints, assembling the outcome);
//   copy A+B     = copying both ShellMeshes (with their R-trees), as a document keeping the
//                  meshes before an operation does (intersectSurfaces itself copies nothing);
//   regions A+B  = ShellMesh::findRegions on both trimmed meshes, one after the other.
// Memory, from the first intersect-only run: the heap is trimmed and VmHWM reset (clear_refs
// = 5) just before intersectSurfaces; "VmHWM" is the process peak during the call (pristine
// meshes and the working copies included), "growth" the peak minus the RSS before the call,
// per face of the total; "mesh" is the RSS growth of copying both ShellMeshes (with their
// R-trees), per face: what one copy of the model's meshes costs.
//
// Targets (issue 3, 2-core machine, 1M faces in total), printed beside the 1M row as ratios:
// end to end < 0.5 s, intersect with indexes present < 50 ms, < 1 KB of memory per face.
//
// With CGAL found at configure time (find_package(CGAL QUIET); never a dependency of the
// product), both tessellations are converted to CGAL::Surface_mesh (Epick) and
// Polygon_mesh_processing::corefine is timed on them (conversion outside the clock), with its
// intersection points' max distance to the true cylinders beside ShellForge's curve nodes'.
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <numbers>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "geometry/heap_reuse.h"
#include "bench_util.h"
#include "geometry/surface.h"
#include "mesh/structured_mesh.h"
#include "ops/intersect.h"

#ifdef SHELLFORGE_BENCH_WITH_CGAL
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Surface_mesh.h>
#endif

using namespace shellforge;

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kPi = std::numbers::pi;
constexpr double kTolerance = 1e-9;

double since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

using bench::median;
using bench::resetPeak;
using bench::statusBytes;
using bench::trimHeap;
double rssBytes() { return statusBytes("VmRSS"); }
double peakBytes() { return statusBytes("VmHWM"); }

// Memory of one call: peak during it and growth over the RSS before it.
struct CallMemory {
    double peak = 0, growth = 0;
    bool isolated = false;  // VmHWM was reset before the call (else it is the process peak)
};
template <class Work>
CallMemory measureMemory(Work&& work) {
    CallMemory m;
    trimHeap();
    m.isolated = resetPeak();
    const double before = rssBytes();
    work();
    m.peak = peakBytes();
    m.growth = std::max(0.0, m.peak - before);
    return m;
}

struct Grid {
    int nuMain = 0, nvMain = 0, nuBranch = 0, nvBranch = 0;
};
Grid gridFor(double faces) {
    const double h = std::sqrt(20.0 * kPi / faces);
    Grid g;
    g.nuMain = std::max(8, int(std::lround(2.0 * kPi * 1.0 / h)));
    g.nvMain = std::max(2, int(std::lround(4.0 / h)));
    g.nuBranch = std::max(8, int(std::lround(2.0 * kPi * 0.5 / h)));
    g.nvBranch = std::max(2, int(std::lround(2.0 / h)));
    return g;
}

// Distances of p from the two true (infinite) cylinders.
double mainDistance(const Vec3& p) { return std::abs(std::hypot(p.x(), p.y()) - 1.0); }
double branchDistance(const Vec3& p) { return std::abs(std::hypot(p.y(), p.z()) - 0.5); }

struct Row {
    long requested = 0;
    Grid grid;
    std::size_t facesA = 0, facesB = 0;
    int runs = 0;
    double meshSeconds = 0;  // meshStructured of both (with their R-trees), first run only
    // IntersectOutcome (intersect-only runs, medians)
    double points = 0, curves = 0, remesh = 0, smooth = 0, regionsInside = 0, trim = 0, total = 0,
           rest = 0;
    // separately timed (medians)
    double rtreeA = 0, rtreeB = 0, endToEnd = 0, e2eIntersect = 0, copy = 0, regions = 0;
    int curveCount = 0, curveNodes = 0, facesChanged = 0, regionsA = 0, regionsB = 0;
    QualityStats before, after;
    double originalMeanAlpha = 0;
    double curveMaxDistance = 0, curveMaxGap = 0;
    CallMemory memory, copyMemory;  // intersectSurfaces; copying both meshes
    std::vector<std::string> warnings;
    // CGAL
    bool cgal = false;
    double cgalConvert = 0, cgalCorefine = 0, cgalMaxDistance = 0;
    std::size_t cgalPoints = 0;
    CallMemory cgalMemory;
    std::string cgalError;

    std::size_t faces() const { return facesA + facesB; }
};

#ifdef SHELLFORGE_BENCH_WITH_CGAL
using CgalKernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalMesh = CGAL::Surface_mesh<CgalKernel::Point_3>;

CgalMesh toCgal(const ShellMesh& shell) {
    const TriMesh& m = shell.mesh();
    CgalMesh out;
    out.reserve(CgalMesh::size_type(m.n_vertices()), CgalMesh::size_type(m.n_edges()),
                CgalMesh::size_type(m.n_faces()));
    std::vector<CgalMesh::Vertex_index> vertex(m.n_vertices());
    for (auto v : m.vertices()) {
        const auto& p = m.point(v);
        vertex[std::size_t(v.idx())] = out.add_vertex(CgalKernel::Point_3(p[0], p[1], p[2]));
    }
    for (auto f : m.faces()) {
        auto fv = m.cfv_iter(f);
        const auto a = *fv, b = *++fv, c = *++fv;
        out.add_face(vertex[std::size_t(a.idx())], vertex[std::size_t(b.idx())],
                     vertex[std::size_t(c.idx())]);
    }
    return out;
}

// corefine on copies of the two converted meshes; runs times, medians; accuracy from run 0.
void runCgal(const ShellMesh& main, const ShellMesh& branch, int runs, Row& row) {
    namespace PMP = CGAL::Polygon_mesh_processing;
    std::vector<double> convert, corefine;
    for (int run = 0; run < runs; ++run) {
        auto t0 = Clock::now();
        CgalMesh a = toCgal(main), b = toCgal(branch);
        convert.push_back(since(t0));
        // Edges on the intersection polylines are marked: their vertices are CGAL's points.
        auto ecmA = a.add_property_map<CgalMesh::Edge_index, bool>("e:constrained", false).first;
        auto ecmB = b.add_property_map<CgalMesh::Edge_index, bool>("e:constrained", false).first;
        auto work = [&] {
            t0 = Clock::now();
            PMP::corefine(a, b, CGAL::parameters::edge_is_constrained_map(ecmA),
                          CGAL::parameters::edge_is_constrained_map(ecmB));
            corefine.push_back(since(t0));
        };
        if (run == 0)
            row.cgalMemory = measureMemory(work);
        else
            work();
        if (run == 0) {
            std::vector<bool> seen(a.number_of_vertices() + a.number_of_removed_vertices(), false);
            for (auto e : a.edges()) {
                if (!ecmA[e]) continue;
                for (int k = 0; k < 2; ++k) {
                    const auto v = a.vertex(e, k);
                    if (seen[std::size_t(v)]) continue;
                    seen[std::size_t(v)] = true;
                    const auto& p = a.point(v);
                    const Vec3 q(p.x(), p.y(), p.z());
                    row.cgalMaxDistance =
                        std::max({row.cgalMaxDistance, mainDistance(q), branchDistance(q)});
                    ++row.cgalPoints;
                }
            }
        }
    }
    row.cgal = true;
    row.cgalConvert = median(convert);
    row.cgalCorefine = median(corefine);
}
#endif

bool runSize(long requested, int runs, bool withCgal, Row& row) {
    row.requested = requested;
    row.runs = runs;
    row.grid = gridFor(double(requested));
    const Grid& g = row.grid;
    const auto mainSurface =
        makeCylinder(Vec3(0, 0, -2), Vec3(0, 0, 1), 1.0, 4.0, std::nullopt, kTolerance);
    const auto branchSurface =
        makeCylinder(Vec3(0, 0, 0), Vec3(1, 0, 0), 0.5, 2.0, std::nullopt, kTolerance);
    auto t0 = Clock::now();
    const ShellMesh mainMesh =
        meshStructured(*mainSurface, SideParameters::uniform(g.nuMain, g.nvMain), kTolerance);
    const ShellMesh branchMesh =
        meshStructured(*branchSurface, SideParameters::uniform(g.nuBranch, g.nvBranch), kTolerance);
    row.meshSeconds = since(t0);
    row.facesA = mainMesh.faceCount();
    row.facesB = branchMesh.faceCount();
    {
        double sum = 0;
        std::size_t n = 0;
        for (const ShellMesh* m : {&mainMesh, &branchMesh})
            for (auto f : m->mesh().faces()) sum += m->faceAlpha(f), ++n;
        row.originalMeanAlpha = n ? sum / double(n) : 0.0;
    }
    std::fprintf(
        stderr, "  size %ld: main %d x %d, branch %d x %d segments, %zu faces; meshed in %.3f s\n",
        requested, g.nuMain, g.nvMain, g.nuBranch, g.nvBranch, row.faces(), row.meshSeconds);

    const IntersectParameters parameters;  // tolerance 1e-9, spacing 1, smoothing on
    std::vector<double> points, curves, remesh, smooth, regionsInside, trim, total, rest, rtreeA,
        rtreeB, endToEnd, e2eIntersect, copy, regions;
    try {
        for (int run = 0; run < runs; ++run) {
            // End to end: both indexes built, then the intersection.
            {
                ShellMesh a, b;
                auto copyBoth = [&] {
                    t0 = Clock::now();
                    a = mainMesh;
                    b = branchMesh;
                    copy.push_back(since(t0));
                };
                if (run == 0)
                    row.copyMemory = measureMemory(copyBoth);
                else
                    copyBoth();
                a.faceIndex() = FaceIndex();
                b.faceIndex() = FaceIndex();
                t0 = Clock::now();
                a.rebuildFaceIndex();
                const double tA = since(t0);
                const auto t1 = Clock::now();
                b.rebuildFaceIndex();
                const double tB = since(t1);
                const auto t2 = Clock::now();
                intersectSurfaces("main", *mainSurface, a, "branch", *branchSurface, b, parameters);
                e2eIntersect.push_back(since(t2));
                endToEnd.push_back(since(t0));
                rtreeA.push_back(tA);
                rtreeB.push_back(tB);
                t0 = Clock::now();
                a.findRegions();
                b.findRegions();
                regions.push_back(since(t0));
            }
            // Indexes already there: intersectSurfaces alone.
            {
                ShellMesh a = mainMesh, b = branchMesh;
                IntersectOutcome out;
                auto work = [&] {
                    out = intersectSurfaces("main", *mainSurface, a, "branch", *branchSurface, b,
                                            parameters);
                };
                if (run == 0)
                    row.memory = measureMemory(work);
                else
                    work();
                points.push_back(out.pointsSeconds);
                curves.push_back(out.curvesSeconds);
                remesh.push_back(out.remeshSeconds);
                smooth.push_back(out.smoothSeconds);
                regionsInside.push_back(out.regionsSeconds);
                trim.push_back(out.trimSeconds);
                total.push_back(out.totalSeconds);
                rest.push_back(out.totalSeconds - out.pointsSeconds - out.curvesSeconds -
                               out.trimSeconds);
                if (run == 0) {
                    row.curveCount = int(out.curves.size());
                    row.facesChanged = out.facesChangedA + out.facesChangedB;
                    row.before = out.bandBefore;
                    row.after = out.bandAfter;
                    row.regionsA = out.regionsA;
                    row.regionsB = out.regionsB;
                    row.warnings = out.warnings;
                    for (const auto& c : out.curves) {
                        row.curveNodes += int(c.points.size());
                        row.curveMaxGap = std::max(row.curveMaxGap, c.maxGap);
                        for (const Vec3& p : c.points)
                            row.curveMaxDistance = std::max(
                                {row.curveMaxDistance, mainDistance(p), branchDistance(p)});
                    }
                }
            }
            std::fprintf(stderr, "    run %d: intersect %.1f ms, end to end %.1f ms\n", run + 1,
                         1e3 * total.back(), 1e3 * endToEnd.back());
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_intersect: size %ld: %s\n", requested, e.what());
        return false;
    }
    row.points = median(points);
    row.curves = median(curves);
    row.remesh = median(remesh);
    row.smooth = median(smooth);
    row.total = median(total);
    row.rest = median(rest);
    row.regionsInside = median(regionsInside);
    row.trim = median(trim);
    row.rtreeA = median(rtreeA);
    row.rtreeB = median(rtreeB);
    row.endToEnd = median(endToEnd);
    row.e2eIntersect = median(e2eIntersect);
    row.copy = median(copy);
    row.regions = median(regions);

#ifdef SHELLFORGE_BENCH_WITH_CGAL
    if (withCgal) {
        try {
            runCgal(mainMesh, branchMesh, runs, row);
        } catch (const std::exception& e) {
            row.cgalError = e.what();
        }
    }
#else
    (void)withCgal;
#endif
    return true;
}

double ms(double s) { return 1e3 * s; }

void printTables(const std::vector<Row>& rows) {
    constexpr double kEndToEndTarget = 0.5, kIntersectTarget = 0.05, kBytesPerFaceTarget = 1024.0;
    std::printf("\nstages of intersectSurfaces with indexes present (ms, median of the runs)\n");
    std::printf("%10s %8s %8s %4s %6s %7s | %8s %8s %8s %8s %8s %8s %8s | %8s\n", "faces", "main",
                "branch", "crv", "nodes", "changed", "points", "curves", "(remesh", "smooth",
                "regions)", "trim", "rest", "total");
    for (const Row& r : rows)
        std::printf(
            "%10zu %8zu %8zu %4d %6d %7d | %8.2f %8.2f %8.2f %8.2f %8.2f %8.2f %8.2f | %8.2f\n",
            r.faces(), r.facesA, r.facesB, r.curveCount, r.curveNodes, r.facesChanged,
            ms(r.points), ms(r.curves), ms(r.remesh), ms(r.smooth), ms(r.regionsInside), ms(r.trim),
            ms(r.rest), ms(r.total));
    std::printf(
        "  trim = wall time of both meshes' edits (run side by side on large meshes), each edit\n"
        "  being (remesh, smooth, regions) summed over the two; rest = total - points - curves -\n"
        "  trim: checkpoints, curve nodes and gaps for the outcome\n");

    std::printf("\nindexes, end to end, memory (ms, median; memory from the first run)\n");
    std::printf("%10s %4s | %9s %9s %9s %9s | %9s %9s %9s | %8s %8s %7s %7s\n", "faces", "runs",
                "R-tree A", "R-tree B", "end2end", "intersect", "(in e2e)", "copy A+B", "regions",
                "VmHWM MB", "growth", "B/face", "mesh");
    for (const Row& r : rows) {
        std::printf(
            "%10zu %4d | %9.2f %9.2f %9.2f %9.2f | %9.2f %9.2f %9.2f | %8.1f %8.1f %7.0f %7.0f%s",
            r.faces(), r.runs, ms(r.rtreeA), ms(r.rtreeB), ms(r.endToEnd), ms(r.total),
            ms(r.e2eIntersect), ms(r.copy), ms(r.regions), r.memory.peak / 1048576.0,
            r.memory.growth / 1048576.0, r.memory.growth / double(r.faces()),
            r.copyMemory.growth / double(r.faces()), r.memory.isolated ? "" : "*");
        if (r.requested == 1000000)
            std::printf(
                "   targets: end2end %.2f x (< %.1f s), intersect %.2f x (< %.0f ms), memory %.2f "
                "x (< 1 KB/face)",
                r.endToEnd / kEndToEndTarget, kEndToEndTarget, r.total / kIntersectTarget,
                ms(kIntersectTarget), r.memory.growth / double(r.faces()) / kBytesPerFaceTarget);
        std::printf("\n");
    }
    std::printf(
        "  end2end = R-tree A + R-tree B + intersectSurfaces, \"(in e2e)\" its intersect part; "
        "copy and\n"
        "  regions are timed apart (both are also inside intersect); growth = VmHWM - RSS before "
        "the call\n"
        "  (MB, and B/face of the total faces); mesh = B/face of RSS growth copying both "
        "ShellMeshes\n");
    if (std::any_of(rows.begin(), rows.end(), [](const Row& r) { return !r.memory.isolated; }))
        std::printf("  * VmHWM could not be reset: the peak is the process's since start\n");

    std::printf("\nband quality (alpha) and curve accuracy\n");
    std::printf("%10s | %7s %7s | %7s %7s | %7s %7s | %9s %9s | %s\n", "faces", "b.mean", "b.min",
                "a.mean", "a.min", "mesh", "regions", "max dist", "max gap", "warnings");
    for (const Row& r : rows) {
        std::printf("%10zu | %7.4f %7.4f | %7.4f %7.4f | %7.4f %3d+%-3d | %9.2e %9.2e | %zu\n",
                    r.faces(), r.before.mean, r.before.min, r.after.mean, r.after.min,
                    r.originalMeanAlpha, r.regionsA, r.regionsB, r.curveMaxDistance, r.curveMaxGap,
                    r.warnings.size());
        for (const auto& w : r.warnings) std::printf("             warning: %s\n", w.c_str());
    }
    std::printf(
        "  b. = re-triangulated band before smoothing, a. = faces created or moved after "
        "smoothing,\n"
        "  mesh = mean alpha of the original meshes; max dist = curve nodes' distance to the true "
        "cylinders\n");

    if (rows.size() > 1) {
        std::printf(
            "\ngrowth factors between sizes: (time ratio) / (ratio of total faces); 1 = linear,\n"
            "  ~0.3 at 10x faces = growing with the faces near the curve (sqrt); [changed] = time "
            "ratio /\n"
            "  ratio of faces changed\n");
        std::printf("%21s | %7s %7s %7s %7s %7s %7s | %7s %7s %7s | %7s %7s\n", "faces", "points",
                    "curves", "remesh", "smooth", "rest", "total", "R-trees", "end2end", "growth",
                    "[remsh]", "[smth]");
        for (std::size_t i = 1; i < rows.size(); ++i) {
            const Row &p = rows[i - 1], &r = rows[i];
            const double fr = double(r.faces()) / double(p.faces());
            const double cr = double(r.facesChanged) / std::max(1.0, double(p.facesChanged));
            auto g = [&](double a, double b) { return b > 0 ? a / b / fr : 0.0; };
            auto gc = [&](double a, double b) { return b > 0 ? a / b / cr : 0.0; };
            char label[64];
            std::snprintf(label, sizeof label, "%zu->%zu", p.faces(), r.faces());
            std::printf(
                "%21s | %7.2f %7.2f %7.2f %7.2f %7.2f %7.2f | %7.2f %7.2f %7.2f | %7.2f %7.2f\n",
                label, g(r.points, p.points), g(r.curves, p.curves), g(r.remesh, p.remesh),
                g(r.smooth, p.smooth), g(r.rest, p.rest), g(r.total, p.total),
                g(r.rtreeA + r.rtreeB, p.rtreeA + p.rtreeB), g(r.endToEnd, p.endToEnd),
                g(r.memory.growth, p.memory.growth), gc(r.remesh, p.remesh),
                gc(r.smooth, p.smooth));
        }
    }

#ifdef SHELLFORGE_BENCH_WITH_CGAL
    std::printf(
        "\nCGAL %s PMP::corefine on the same two tessellations (Surface_mesh, Epick; ms, median)\n",
        CGAL_VERSION_STR);
    std::printf("%10s | %9s %9s | %9s %9s | %7s %9s %9s | %7s\n", "faces", "convert", "corefine",
                "e2e/CGAL", "isect/CG", "points", "max dist", "SF dist", "B/face");
    for (const Row& r : rows) {
        if (!r.cgalError.empty()) {
            std::printf("%10zu | CGAL failed: %s\n", r.faces(), r.cgalError.c_str());
            continue;
        }
        if (!r.cgal) continue;
        std::printf("%10zu | %9.1f %9.1f | %9.3g %9.3g | %7zu %9.2e %9.2e | %7.0f%s\n", r.faces(),
                    ms(r.cgalConvert), ms(r.cgalCorefine),
                    r.cgalCorefine > 0 ? r.endToEnd / r.cgalCorefine : 0.0,
                    r.cgalCorefine > 0 ? r.total / r.cgalCorefine : 0.0, r.cgalPoints,
                    r.cgalMaxDistance, r.curveMaxDistance, r.cgalMemory.growth / double(r.faces()),
                    r.cgalMemory.isolated ? "" : "*");
    }
    std::printf(
        "  e2e/CGAL, isect/CG = ShellForge's end to end and intersect (indexes present) over "
        "CGAL's\n"
        "  corefine (below 1: ShellForge faster; corefine builds its own trees, so e2e is the fair "
        "one);\n"
        "  max dist = CGAL's intersection points' distance to the true cylinders, SF = "
        "ShellForge's nodes\n");
#else
    std::printf("\n(CGAL not found at configure time: no corefine comparison)\n");
#endif
}

}  // namespace

int main(int argc, char** argv) {
    shellforge::keepFreedMemoryForReuse();  // as the programs run (geometry/heap_reuse.h)
    std::vector<long> sizes{10000, 100000, 1000000, 4000000};
    int runsOverride = 0;
    bool withCgal = true;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--sizes" && i + 1 < argc) {
            const std::string list = argv[++i];
            const auto parsed = bench::parseSizeList(list);
            if (!parsed) {
                std::fprintf(stderr, "bench_intersect: bad size in \"%s\" (at least 100; k, M allowed)\n", list.c_str());
                return 2;
            }
            sizes = *parsed;
        } else if (arg == "--runs" && i + 1 < argc) {
            runsOverride = std::atoi(argv[++i]);
            if (runsOverride < 1) {
                std::fprintf(stderr, "bench_intersect: --runs needs a positive count\n");
                return 2;
            }
        } else if (arg == "--no-cgal") {
            withCgal = false;
        } else {
            std::fprintf(stderr, "usage: %s [--sizes 10000,100000,1M,4M] [--runs N] [--no-cgal]\n",
                         argv[0]);
            return 2;
        }
    }
    std::sort(sizes.begin(), sizes.end());
    std::printf(
        "bench_intersect: T joint of two cylinders (main r 1 h 4 along z, branch r 0.5 h 2 along "
        "x),\n"
        "  %u hardware threads; times are medians of 3 runs (1 above 2M faces)%s\n",
        std::thread::hardware_concurrency(), runsOverride ? " unless --runs" : "");
    std::fflush(stdout);

    std::vector<Row> rows;
    for (long size : sizes) {
        Row row;
        const int runs = runsOverride ? runsOverride : (size > 2000000 ? 1 : 3);
        if (!runSize(size, runs, withCgal, row)) return 1;
        rows.push_back(std::move(row));
    }
    printTables(rows);
    double peak = 0;  // VmHWM is reset before each measured call: the largest of those peaks
    for (const Row& r : rows) peak = std::max({peak, r.memory.peak, r.cgalMemory.peak});
    std::printf("\nlargest process peak (VmHWM) measured %.1f MB\n", peak / 1048576.0);
    for (const Row& r : rows)
        if (r.curveCount != 1 || r.regionsA != 2 || r.regionsB != 2) {
            std::printf(
                "bench_intersect: unexpected result at %zu faces: %d curves, regions %d + %d\n",
                r.faces(), r.curveCount, r.regionsA, r.regionsB);
            return 1;
        }
    return 0;
}
