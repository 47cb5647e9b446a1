// libFuzzer target: a model file's text through the reader, the evaluation (with a small face
// cap, so an input cannot ask for a mesh that takes seconds) and the report, as the CLI's
// `run` does short of writing files. A shellforge::Error is the clean outcome the CLI turns
// into exit 1; any other exception, a crash or a sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "geometry/error.h"
#include "model/analysis.h"
#include "model/document.h"
#include "model/model.h"
#include "model/report.h"

namespace {

// Faces the structured and frontal meshes of one input may have: large enough for every
// operation to run on real meshes, small enough for hundreds of runs a second.
constexpr double kFuzzMaxFaces = 2000;

// A faceted surface reads the file it names. The fuzzer must not read the machine's files
// (/dev/zero would never end), so such inputs are left out; the mesh readers have their own
// targets.
bool readsFiles(const shellforge::Model& model) {
    for (const auto& s : model.surfaces) {
        if (s.kind == shellforge::SurfaceKind::Mesh) return true;
    }
    return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        const shellforge::Model model = shellforge::parseModel(text, "fuzz.json");
        if (readsFiles(model)) return 0;
        shellforge::EvaluateOptions options;
        options.fileName = "fuzz.json";
        options.modelFolder = "/nonexistent";
        options.maxFaces = kFuzzMaxFaces;
        const shellforge::Evaluation evaluation = shellforge::evaluateModel(model, options);
        const auto analysis = shellforge::summarizeAnalysis(model, evaluation, "fuzz.json");
        (void)shellforge::reportJson(model, evaluation, {}, 0.0, analysis);
    } catch (const shellforge::Error&) {
        // A bad model, refused with a message: the expected outcome for most inputs.
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fuzz_model: exception of no project class: %s\n", e.what());
        std::abort();
    }
    return 0;
}
