// Benchmark: repairFacets on a latitude-longitude sphere given as an STL file would give it
// (every triangle with its own three points), at 100k and 1M triangles by default. Prints the
// steps' times (median of the runs) and the peak memory; never asserts a time. ctest smoke-runs
// it at 10k triangles.
//
//   bench_facet_repair [--sizes 100000,1000000] [--runs 3] [--tolerance 0]
//
// Target: about a second for 1M triangles on one core.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <sstream>
#include <string>
#include <vector>

#include "geometry/heap_reuse.h"
#include "bench_util.h"
#include "mesh/facet_repair.h"

using namespace shellforge;

namespace {

// About `triangles` triangles: rings x segments with segments = 2 rings, 3 points each.
PolygonSoup stlSphere(long triangles) {
    const int rings = std::max(2, int(std::lround(std::sqrt(triangles / 4.0))));
    const int segments = 2 * rings;
    const double pi = std::acos(-1.0);
    std::vector<Vec3> grid;
    for (int i = 0; i <= rings; ++i)
        for (int j = 0; j < segments; ++j) {
            const double t = pi * i / rings, p = 2 * pi * j / segments;
            grid.emplace_back(std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t));
        }
    auto at = [&](int i, int j) {
        if (i == 0) return grid[0];
        if (i == rings) return grid[std::size_t(rings) * segments];
        return grid[std::size_t(i) * segments + std::size_t(j % segments)];
    };
    PolygonSoup soup;
    soup.format = "STL binary";
    soup.placesAreBytes = true;
    auto add = [&](const Vec3& a, const Vec3& b, const Vec3& c) {
        for (const Vec3* p : {&a, &b, &c}) {
            soup.corners.push_back(int(soup.points.size()));
            soup.points.push_back(*p);
        }
        soup.offsets.push_back(int(soup.corners.size()));
        soup.polygonPlace.push_back(84 + 50 * long(soup.polygonPlace.size()));
    };
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < segments; ++j) {
            if (i > 0) add(at(i, j), at(i + 1, j), at(i, j + 1));
            if (i + 1 < rings) add(at(i, j + 1), at(i + 1, j), at(i + 1, j + 1));
        }
    return soup;
}

// Processor time of this process: on a shared machine it varies less than the wall clock.
double cpuSeconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

}  // namespace

int main(int argc, char** argv) {
    shellforge::keepFreedMemoryForReuse();  // as the programs run (geometry/heap_reuse.h)
    std::vector<long> sizes{100000, 1000000};
    int runs = 3;
    double tolerance = 0.0;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!std::strcmp(argv[i], "--sizes")) {
            const auto parsed = bench::parseSizeList(argv[i + 1]);
            if (!parsed) {
                std::fprintf(stderr, "bench_facet_repair: bad size in \"%s\" (at least 100; k, M allowed)\n", argv[i + 1]);
                return 2;
            }
            sizes = *parsed;
        } else if (!std::strcmp(argv[i], "--runs"))
            runs = std::max(1, std::atoi(argv[i + 1]));
        else if (!std::strcmp(argv[i], "--tolerance"))
            tolerance = std::atof(argv[i + 1]);
    }
    std::printf("%10s %8s %8s %8s %8s %8s %8s %8s %8s %8s %9s %6s\n", "triangles", "check", "weld",
                "split", "clean", "topology", "selfint", "total", "cpu", "vertices", "peak MB",
                "ok");
    for (long size : sizes) {
        const PolygonSoup soup = stlSphere(size);
        std::vector<FacetRepairTimings> t(static_cast<std::size_t>(runs));
        bench::trimHeap();
        bench::resetPeak();
        const double before = bench::statusBytes("VmHWM");
        RepairedFacets r;
        std::vector<double> cpu;
        for (int k = 0; k < runs; ++k) {
            const double c0 = cpuSeconds();
            r = repairFacets(soup, tolerance, &t[std::size_t(k)]);
            cpu.push_back(cpuSeconds() - c0);
        }
        const double peak = bench::statusBytes("VmHWM");
        auto med = [&](double FacetRepairTimings::*field) {
            std::vector<double> v;
            for (const auto& x : t) v.push_back(x.*field);
            return bench::median(v) * 1e3;
        };
        const bool ok =
            r.report.closed && r.report.selfIntersections == 0 && r.report.components == 1;
        std::printf(
            "%10zu %6.0fms %6.0fms %6.0fms %6.0fms %6.0fms %6.0fms %6.0fms %6.0fms %8zu %9.0f "
            "%6s\n",
            soup.polygonCount(), med(&FacetRepairTimings::check), med(&FacetRepairTimings::weld),
            med(&FacetRepairTimings::split), med(&FacetRepairTimings::clean),
            med(&FacetRepairTimings::topology), med(&FacetRepairTimings::selfIntersections),
            med(&FacetRepairTimings::total), bench::median(cpu) * 1e3, r.mesh.points.size(),
            before < 0 ? -1.0 : peak / 1048576.0, ok ? "yes" : "NO");
        if (!ok) return 1;
    }
    return 0;
}
