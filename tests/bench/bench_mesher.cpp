// bench_mesher: the frontal mesher end to end (evaluateModel on a model built in code: boundary,
// front, enhancement, adaptive passes, ShellMesh) on
//   plate  -- the unit square with four holes of radius 0.1 (the Gmsh case), and
//   nurbs  -- a rational quadratic NURBS quarter cylinder (radius 1, height 1) trimmed by two
//             rectangular holes (arcs around the axis and lines along it: curves on the surface)
//             and a crack,
// at about 10k, 100k and 1M elements (the uniform size h that gives them: area / (h^2 sqrt3/4)).
//
//   bench_mesher [--sizes 10000,100000,1000000] [--passes N] [--repeat N] [--cases plate,nurbs] [--no-gmsh]
//
// Prints elements, time, elements per second, the element count against the uniform-field
// estimate, Lau-Lo alpha (mean, min), the share of edges with metric length in [0.7, 1.3] and
// the time per stage, the CPU time of the calling thread and of the process (which a loaded
// machine does not inflate as it does wall time). Below 1M elements each case runs --repeat
// times (default 3), and so does Gmsh: the times are the medians, the first (cold: the process's first pages and caches) is
// printed beside ShellForge's.
// With gmsh on PATH (Debian's gmsh; never a dependency of the product) it also meshes the plate
// with `gmsh -2` (Frontal-Delaunay, Mesh.Algorithm 6, the same size) in the same run, reads the
// triangles back and prints its elements, its own 2D meshing time (from its log), the process
// time, its alpha and the ratio. Targets from the issue: >= 200k elements/s on one thread, 8x
// Gmsh; mean alpha >= 0.98, min >= 0.7.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <time.h>
#include <unistd.h>

#include "geometry/heap_reuse.h"
#include "bench_util.h"
#include "geometry/stopwatch.h"
#include "mesh/quality.h"
#include "model/document.h"
#include "model/model.h"

namespace shellforge {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Case {
    std::string name;
    double area = 0.0;
    std::string (*model)(double h, int passes);
};

std::string num(double x) {
    std::ostringstream s;
    s.precision(17);
    s << x;
    return s.str();
}

const double kHoles[4][2] = {{0.3, 0.3}, {0.7, 0.3}, {0.3, 0.7}, {0.7, 0.7}};

std::string plateModel(double h, int passes) {
    std::string curves, holes;
    for (int i = 0; i < 4; ++i) {
        const std::string c = "[" + num(kHoles[i][0]) + ", " + num(kHoles[i][1]) + ", 0]";
        const std::string start = "[" + num(kHoles[i][0] + 0.1) + ", " + num(kHoles[i][1]) + ", 0]";
        curves += std::string(i ? ", " : "") + "\"hole" + std::to_string(i) + "\": {\"type\": \"arc\", \"center\": " + c +
                  ", \"start\": " + start + ", \"end\": " + start + ", \"normal\": [0, 0, 1], \"sweep_deg\": 360, \"segments\": 8}";
        holes += std::string(i ? ", " : "") + "[\"hole" + std::to_string(i) + "\"]";
    }
    return "{\"shellforge\": 1, \"tolerance\": 1e-9, \"curves\": {" + curves +
           "}, \"surfaces\": {\"plate\": {\"type\": \"plane\", \"origin\": [0, 0, 0], \"u\": [1, 0, 0], \"v\": [0, 1, 0], "
           "\"mesh\": {\"type\": \"frontal\", \"size\": " + num(h) + ", \"passes\": " + std::to_string(passes) +
           "}, \"trim\": {\"holes\": [" + holes + "]}}}}";
}

// A quarter cylinder about z (radius 1, z in [0, 1]) as a rational quadratic NURBS, u around.
std::string nurbsModel(double h, int passes) {
    const double w = std::sqrt(0.5);
    const std::string control =
        "[[[1, 0, 0], [1, 0, 1]], [[1, 1, 0], [1, 1, 1]], [[0, 1, 0], [0, 1, 1]]]";
    const std::string weights = "[[1, 1], [" + num(w) + ", " + num(w) + "], [1, 1]]";
    // Hole k: angles a0..a1 around z, heights z0..z1: two arcs and two lines, on the cylinder.
    auto point = [](double angle, double z) {
        return "[" + num(std::cos(angle)) + ", " + num(std::sin(angle)) + ", " + num(z) + "]";
    };
    std::string curves;
    auto hole = [&](const std::string& name, double a0, double a1, double z0, double z1) {
        curves += "\"" + name + "_bottom\": {\"type\": \"arc\", \"center\": [0, 0, " + num(z0) + "], \"start\": " + point(a0, z0) +
                  ", \"end\": " + point(a1, z0) + ", \"segments\": 4}, ";
        curves += "\"" + name + "_right\": {\"type\": \"line\", \"points\": [" + point(a1, z0) + ", " + point(a1, z1) + "], \"segments\": 4}, ";
        curves += "\"" + name + "_top\": {\"type\": \"arc\", \"center\": [0, 0, " + num(z1) + "], \"start\": " + point(a1, z1) +
                  ", \"end\": " + point(a0, z1) + ", \"segments\": 4}, ";
        curves += "\"" + name + "_left\": {\"type\": \"line\", \"points\": [" + point(a0, z1) + ", " + point(a0, z0) + "], \"segments\": 4}, ";
    };
    hole("a", 0.2, 0.6, 0.2, 0.45);
    hole("b", 0.9, 1.3, 0.55, 0.8);
    curves += "\"crack\": {\"type\": \"line\", \"points\": [" + point(0.4, 0.6) + ", " + point(0.4, 0.85) + "], \"segments\": 4}";
    return "{\"shellforge\": 1, \"tolerance\": 1e-9, \"curves\": {" + curves +
           "}, \"surfaces\": {\"skin\": {\"type\": \"nurbs\", \"degree\": [2, 1], \"control\": " + control +
           ", \"weights\": " + weights + ", \"knots_u\": [0, 0, 0, 1, 1, 1], \"knots_v\": [0, 0, 1, 1], "
           "\"mesh\": {\"type\": \"frontal\", \"size\": " + num(h) + ", \"passes\": " + std::to_string(passes) +
           "}, \"trim\": {\"holes\": [[\"a_bottom\", \"a_right\", \"a_top\", \"a_left\"], "
           "[\"b_bottom\", \"b_right\", \"b_top\", \"b_left\"]], \"cracks\": [\"crack\"]}}}}";
}

struct Row {
    std::size_t elements = 0;
    double seconds = 0.0, coldSeconds = 0.0;
    // CPU seconds (medians): of the calling thread (the critical path when the second thread
    // keeps up) and of the whole process (all the work), which a loaded machine does not inflate.
    double threadCpuSeconds = 0.0, processCpuSeconds = 0.0;
    FrontalStageTimes stages;
    QualityStats alpha;
    double nearUnit = 0.0;
};

double cpuSeconds(clockid_t clock) {
    timespec t{};
    clock_gettime(clock, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

Row runShellForge(const Case& c, double h, int passes, int repeat) {
    const Model model = parseModel(c.model(h, passes), c.name + ".json");
    Row row;
    std::vector<double> seconds, threadCpu, processCpu;
    for (int k = 0; k < repeat; ++k) {
        const auto start = SteadyClock::now();
        const double thread0 = cpuSeconds(CLOCK_THREAD_CPUTIME_ID), process0 = cpuSeconds(CLOCK_PROCESS_CPUTIME_ID);
        const Evaluation ev = evaluateModel(model);
        seconds.push_back(secondsSince(start));
        threadCpu.push_back(cpuSeconds(CLOCK_THREAD_CPUTIME_ID) - thread0);
        processCpu.push_back(cpuSeconds(CLOCK_PROCESS_CPUTIME_ID) - process0);
        if (k > 0) continue;  // every run gives the same mesh (the mesher is deterministic)
        const EvaluatedSurface& s = ev.surfaces.at(0);
        row.elements = s.mesh.faceCount();
        row.alpha = surfaceQuality(s.mesh);
        if (s.frontal) {
            row.nearUnit = s.frontal->quality.edgesNearUnit;
            row.stages = s.frontal->times;
        }
    }
    row.coldSeconds = seconds.front();
    row.seconds = median(seconds);
    row.threadCpuSeconds = median(threadCpu);
    row.processCpuSeconds = median(processCpu);
    return row;
}

std::string stageText(const FrontalStageTimes& t) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "boundary %.3f", t.boundary);
    std::string text = buffer;
    for (std::size_t k = 0; k < t.passes.size(); ++k) {
        std::snprintf(buffer, sizeof buffer, "  pass %zu front %.3f enhance %.3f", k + 1, t.passes[k].front, t.passes[k].enhancement);
        text += buffer;
    }
    std::snprintf(buffer, sizeof buffer, "  weld %.3f s", t.weld);
    return text + buffer;
}

// Gmsh on the plate: OpenCASCADE square minus four disks, Frontal-Delaunay at size h.
struct GmshRow {
    bool ran = false;
    std::size_t elements = 0;
    double meshSeconds = 0.0, processSeconds = 0.0;
    QualityStats alpha;
};

GmshRow runGmshOnce(double h) {
    GmshRow row;
    const auto dir = std::filesystem::temp_directory_path() / ("bench_mesher_gmsh_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const auto geo = dir / "plate.geo", msh = dir / "plate.msh", log = dir / "gmsh.log";
    {
        std::ofstream g(geo);
        g << "SetFactory(\"OpenCASCADE\");\nRectangle(1) = {0, 0, 0, 1, 1};\n";
        for (int i = 0; i < 4; ++i) g << "Disk(" << i + 2 << ") = {" << kHoles[i][0] << ", " << kHoles[i][1] << ", 0, 0.1};\n";
        g << "BooleanDifference{ Surface{1}; Delete; }{ Surface{2, 3, 4, 5}; Delete; }\n";
        g << "Mesh.Algorithm = 6;\nMesh.MeshSizeMin = " << num(h) << ";\nMesh.MeshSizeMax = " << num(h) << ";\n"
          << "Mesh.MeshSizeFromCurvature = 0;\nMesh.MeshSizeExtendFromBoundary = 1;\nGeneral.NumThreads = 1;\n";
    }
    const std::string command = "gmsh -2 -format msh2 -o '" + msh.string() + "' '" + geo.string() + "' > '" + log.string() + "' 2>&1";
    const auto start = SteadyClock::now();
    const int status = std::system(command.c_str());
    row.processSeconds = secondsSince(start);
    if (status != 0) {
        std::printf("  gmsh failed (exit %d); see %s\n", status, log.string().c_str());
        return row;
    }
    {
        std::ifstream in(log);
        std::string line;
        while (std::getline(in, line))
            if (auto at = line.find("Done meshing 2D (Wall "); at != std::string::npos)
                row.meshSeconds = std::atof(line.c_str() + at + 22);
    }
    std::ifstream in(msh);
    std::string word;
    std::vector<Vec3> nodes;
    std::vector<double> alphas;
    while (in >> word) {
        if (word == "$Nodes") {
            std::size_t n = 0;
            in >> n;
            std::vector<std::pair<long, Vec3>> read(n);
            long maxId = 0;
            for (auto& [id, p] : read) {
                in >> id >> p.x() >> p.y() >> p.z();
                maxId = std::max(maxId, id);
            }
            nodes.assign(std::size_t(maxId) + 1, Vec3::Zero());
            for (const auto& [id, p] : read) nodes[std::size_t(id)] = p;
        } else if (word == "$Elements") {
            std::size_t n = 0;
            in >> n;
            for (std::size_t e = 0; e < n; ++e) {
                long id = 0, type = 0, tags = 0;
                in >> id >> type >> tags;
                for (long t = 0; t < tags; ++t) in >> id;
                const int count = type == 2 ? 3 : type == 1 ? 2 : type == 15 ? 1 : type == 3 ? 4 : 0;
                std::array<long, 4> v{};
                for (int k = 0; k < count; ++k) in >> v[std::size_t(k)];
                if (type == 2)
                    alphas.push_back(triangleAlpha(nodes[std::size_t(v[0])], nodes[std::size_t(v[1])], nodes[std::size_t(v[2])]));
            }
        }
    }
    row.elements = alphas.size();
    row.alpha = qualityStats(alphas);
    row.ran = row.elements > 0;
    std::filesystem::remove_all(dir);
    return row;
}

GmshRow runGmsh(double h, int repeat) {
    GmshRow row = runGmshOnce(h);
    if (!row.ran || repeat < 2) return row;
    std::vector<double> mesh{row.meshSeconds}, process{row.processSeconds};
    for (int k = 1; k < repeat; ++k) {
        const GmshRow again = runGmshOnce(h);
        if (!again.ran) return row;
        mesh.push_back(again.meshSeconds);
        process.push_back(again.processSeconds);
    }
    row.meshSeconds = median(mesh);
    row.processSeconds = median(process);
    return row;
}

int run(int argc, char** argv) {
    std::vector<long> sizes{10000, 100000, 1000000};
    int passes = 2, repeat = 3;
    std::string caseList = "plate,nurbs";
    bool gmsh = std::system("command -v gmsh > /dev/null 2>&1") == 0;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--sizes" && i + 1 < argc) {
            const auto list = bench::parseSizeList(argv[++i]);
            if (!list) {
                std::fprintf(stderr, "bench_mesher: --sizes: expected sizes like 10000,100k,1M, got \"%s\"\n", argv[i]);
                return 2;
            }
            sizes = *list;
        } else if (a == "--passes" && i + 1 < argc) {
            passes = std::atoi(argv[++i]);
        } else if (a == "--repeat" && i + 1 < argc) {
            repeat = std::max(1, std::atoi(argv[++i]));
        } else if (a == "--cases" && i + 1 < argc) {
            caseList = argv[++i];
        } else if (a == "--no-gmsh") {
            gmsh = false;
        } else {
            std::fprintf(stderr, "usage: bench_mesher [--sizes 10000,100000,1000000] [--passes N] [--repeat N] [--cases plate,nurbs] [--no-gmsh]\n");
            return 2;
        }
    }
    const double plateArea = 1.0 - 4.0 * kPi * 0.01;
    // The quarter cylinder's area minus the two holes (0.4 rad x 0.25 each).
    const double nurbsArea = 0.5 * kPi - 2.0 * 0.4 * 0.25;
    std::vector<Case> cases;
    for (const Case& c : {Case{"plate", plateArea, plateModel}, Case{"nurbs", nurbsArea, nurbsModel}})
        if (("," + caseList + ",").find("," + c.name + ",") != std::string::npos) cases.push_back(c);
    if (cases.empty()) {
        std::fprintf(stderr, "bench_mesher: --cases: expected plate and/or nurbs, got \"%s\"\n", caseList.c_str());
        return 2;
    }
    std::printf("bench_mesher: frontal mesher end to end (evaluateModel), %d adaptive passes, one thread meshing "
                "(the face R-tree on a second); median of %d runs below 1M elements\n", passes, repeat);
    if (!gmsh) std::printf("  (gmsh not on PATH: no comparison)\n");
    for (const auto& c : cases) {
        for (long target : sizes) {
            const double h = std::sqrt(c.area / (double(target) * std::sqrt(3.0) / 4.0));
            const double expected = c.area / (h * h * std::sqrt(3.0) / 4.0);
            const int runs = target < 1'000'000 ? repeat : 1;
            const Row r = runShellForge(c, h, passes, runs);
            std::printf("%-6s h %-10.4g elements %9zu (%+.1f%% of area/(h^2 sqrt3/4))  %8.4f s (first %.4f)  %9.0f elements/s  "
                        "alpha mean %.4f min %.4f  edges in [0.7,1.3] %.1f%%\n",
                        c.name.c_str(), h, r.elements, 100.0 * (double(r.elements) / expected - 1.0), r.seconds,
                        r.coldSeconds, double(r.elements) / r.seconds, r.alpha.mean, r.alpha.min, 100.0 * r.nearUnit);
            std::printf("%-6s cpu %.4f s this thread, %.4f s process (medians)\n", "", r.threadCpuSeconds, r.processCpuSeconds);
            std::printf("%-6s stages (first run): %s\n", "", stageText(r.stages).c_str());
            if (gmsh && c.name == "plate") {
                const GmshRow g = runGmsh(h, runs);
                if (g.ran)
                    std::printf("%-6s gmsh -2 Frontal-Delaunay: elements %9zu  %8.3f s meshing 2D (%.3f s process)  "
                                "%9.0f elements/s  alpha mean %.4f min %.4f  ShellForge / gmsh time %.3f (%.1fx faster)\n",
                                "", g.elements, g.meshSeconds, g.processSeconds, double(g.elements) / g.meshSeconds,
                                g.alpha.mean, g.alpha.min, r.seconds / g.meshSeconds, g.meshSeconds / r.seconds);
            }
        }
    }
    return 0;
}

}  // namespace
}  // namespace shellforge

int main(int argc, char** argv) {
    shellforge::keepFreedMemoryForReuse();  // as the programs run (geometry/heap_reuse.h)
    try {
        return shellforge::run(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_mesher: %s\n", e.what());
        return 1;
    }
}
