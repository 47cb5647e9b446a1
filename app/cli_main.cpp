// shellforge-cli: evaluate model files headless, validate them, measure mesh quality.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "geometry/heap_reuse.h"
#include "geometry/stopwatch.h"
#include "io/mesh_io.h"
#include "mesh/quality.h"
#include "model/document.h"
#include "model/model.h"
#include "model/report.h"

namespace fs = std::filesystem;
using namespace shellforge;

namespace {

constexpr const char* kVersion = "shellforge-cli 0.1.0";

constexpr const char* kUsage = R"(usage:
  shellforge-cli run MODEL.json [--out DIR] [--report FILE] [--max-faces N] [--quiet]
      Evaluate the model, write its exports (relative paths resolve against DIR, default the
      current folder) and the report (default DIR/report.json); print a short summary.
  shellforge-cli check MODEL.json [--max-faces N]
      Validate the model: read it, build and mesh its geometry, run its operations; write nothing.
  shellforge-cli quality MESH.{obj,stl,msh}
      Print the Lau-Lo alpha statistics of a triangle mesh.
  shellforge-cli --help | --version
exit status: 0 success, 1 bad input (message on stderr), 2 usage error)";

struct UsageError {
    std::string message;
};

struct Options {
    std::string command, input, outDir = ".", report;
    double maxFaces = 50e6;
    bool quiet = false;
};

Options parseArguments(int argc, char** argv) {
    Options o;
    std::vector<std::string> args(argv + 1, argv + argc);
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= args.size()) throw UsageError{a + " needs a value"};
            return args[++i];
        };
        if (a == "--out") o.outDir = value();
        else if (a == "--report") o.report = value();
        else if (a == "--quiet") o.quiet = true;
        else if (a == "--max-faces") {
            const std::string v = value();
            char* end = nullptr;
            o.maxFaces = std::strtod(v.c_str(), &end);
            if (end == v.c_str() || *end != '\0' || !(o.maxFaces >= 1)) throw UsageError{"--max-faces expects a positive number, got \"" + v + "\""};
        } else if (!a.empty() && a[0] == '-') throw UsageError{"unknown option " + a};
        else if (o.command.empty()) o.command = a;
        else if (o.input.empty()) o.input = a;
        else throw UsageError{"unexpected argument \"" + a + "\""};
    }
    if (o.command.empty()) throw UsageError{"no command given"};
    if (o.command != "run" && o.command != "check" && o.command != "quality")
        throw UsageError{"unknown command \"" + o.command + "\""};
    if (o.input.empty()) throw UsageError{o.command + " needs a file"};
    return o;
}

void printQuality(const QualityStats& q, std::ostream& out) {
    out.precision(4);
    out << "alpha mean " << q.mean << ", min " << q.min << ", max " << q.max << ", stddev " << q.stddev << "\n";
    out << "histogram [0,1] in 10 bins:";
    for (auto n : q.histogram) out << " " << n;
    out << "\n";
}

int runQuality(const Options& o) {
    const IndexedMesh mesh = readMesh(o.input);
    std::vector<double> alphas;
    alphas.reserve(mesh.triangles.size());
    for (const auto& t : mesh.triangles)
        alphas.push_back(triangleAlpha(mesh.nodes[std::size_t(t[0])], mesh.nodes[std::size_t(t[1])], mesh.nodes[std::size_t(t[2])]));
    std::cout << o.input << ": " << mesh.nodes.size() << " nodes, " << mesh.triangles.size() << " triangles, "
              << mesh.groups.size() << (mesh.groups.size() == 1 ? " group\n" : " groups\n");
    printQuality(qualityStats(alphas), std::cout);
    return 0;
}

int runModel(const Options& o) {
    const auto t0 = SteadyClock::now();
    Model model;
    try {
        model = readModelFile(o.input);
    } catch (const ModelError& e) {
        // A model that does not read still gets an "ok": false report, so a report left by an
        // earlier run is never mistaken for this one's.
        if (o.command == "run") {
            std::error_code ec;
            fs::create_directories(o.outDir, ec);
            const fs::path reportPath = o.report.empty() ? fs::path(o.outDir) / "report.json" : fs::path(o.report);
            try {
                writeFileAtomically(reportPath.string(), failureReportJson(fs::path(o.input).stem().string(), e.what()));
            } catch (const std::exception&) {
                // The model's error is the one to report.
            }
        }
        throw;
    }
    EvaluateOptions eo;
    eo.fileName = o.input;
    eo.maxFaces = o.maxFaces;
    if (o.command == "check") {
        // Everything but writing: geometry is built and meshed so that Coons gaps, bad arcs and
        // operations that cannot run are found here too, not only by run.
        const Evaluation ev = evaluateModel(model, eo);
        std::cout << o.input << ": ok (" << model.curves.size() << " curves, " << model.surfaces.size() << " surfaces, "
                  << model.operations.size() << " operations, " << model.exports.size() << " exports)\n";
        return 0;
    }

    const fs::path outDir(o.outDir);
    std::error_code ec;
    fs::create_directories(outDir, ec);
    if (ec) throw ModelError("--out " + o.outDir + ": cannot create folder: " + ec.message());
    const fs::path reportPath = o.report.empty() ? outDir / "report.json" : fs::path(o.report);

    Evaluation ev;
    AnalysisSummary analysis;
    std::vector<std::string> written;
    double exportSeconds = 0.0;
    try {
        ev = evaluateModel(model, eo);
        // Check every export's folder before writing any file, so a bad path writes nothing.
        for (std::size_t i = 0; i < model.exports.size(); ++i) {
            const fs::path target = outDir / model.exports[i].path;
            const fs::path folder = target.parent_path().empty() ? fs::path(".") : target.parent_path();
            if (!fs::is_directory(folder))
                throw ModelError(o.input + ": export[" + std::to_string(i) + "].path: folder " + folder.string() + " does not exist");
        }
        // Supports and loads are resolved before any file is written: one that cannot be
        // resolved fails the run with nothing written.
        analysis = summarizeAnalysis(model, ev, o.input);
        const auto tExport = SteadyClock::now();
        for (std::size_t i = 0; i < model.exports.size(); ++i) {
            const auto& e = model.exports[i];
            try {
                writeExport(model, ev, e, (outDir / e.path).string(), o.input);
            } catch (const MeshIoError& err) {
                throw ModelError(o.input + ": export[" + std::to_string(i) + "].path: " + err.what());
            }
            written.push_back(e.path);
        }
        exportSeconds = secondsSince(tExport);
    } catch (const std::exception& e) {
        writeFileAtomically(reportPath.string(), failureReportJson(model.name, e.what()));
        throw;
    }
    const double total = secondsSince(t0);
    writeFileAtomically(reportPath.string(), reportJson(model, ev, written, total, analysis));
    // Warnings go to stderr even with --quiet: a regression run must not miss them.
    for (const auto& w : importWarnings(ev)) std::cerr << "warning: " << o.input << ": " << w << "\n";
    for (const auto& w : operationWarnings(ev)) std::cerr << "warning: " << o.input << ": " << w << "\n";

    if (!o.quiet) {
        std::size_t faces = 0, vertices = 0;
        std::vector<double> alphas;
        for (const auto& s : ev.surfaces) {
            vertices += s.mesh.vertexCount();
            for (auto f : s.mesh.mesh().faces())
                if (!s.mesh.regions()[std::size_t(s.mesh.faceRegion(f))].removed) alphas.push_back(s.mesh.faceAlpha(f));
        }
        faces = alphas.size();
        std::cout << "model " << model.name << ": " << ev.surfaces.size() << " surfaces, " << faces << " faces, "
                  << vertices << " vertices\n";
        for (const auto& s : ev.surfaces) {
            const auto q = surfaceQuality(s.mesh);
            std::cout.precision(4);
            std::cout << "  " << s.name << ": " << q.count << " faces, " << s.mesh.regions().size()
                      << " region(s), alpha mean " << q.mean << " min " << q.min << "\n";
        }
        printQuality(qualityStats(alphas), std::cout);
        std::cout.precision(3);
        std::cout << "time: mesh " << ev.meshSeconds << " s, export " << exportSeconds << " s, total " << total << " s\n";
        for (const auto& w : written) std::cout << "wrote " << (outDir / w).string() << "\n";
        std::cout << "wrote " << reportPath.string() << "\n";
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    shellforge::keepFreedMemoryForReuse();  // large meshes: see geometry/heap_reuse.h
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--help" || a == "-h") {
            std::cout << kUsage << "\n";
            return 0;
        }
        if (a == "--version") {
            std::cout << kVersion << "\n";
            return 0;
        }
    }
    try {
        const Options o = parseArguments(argc, argv);
        return o.command == "quality" ? runQuality(o) : runModel(o);
    } catch (const UsageError& e) {
        std::cerr << "shellforge-cli: " << e.message << "\n" << kUsage << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << "\n";
        return 1;
    }
}
