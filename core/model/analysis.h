#pragma once
// The "analysis" section resolved on an assembled FE mesh (model/fe_assembly.h): each support
// to the nodes it holds, each load to element pressures, nodal forces or a gravity field, with
// its resultant for the report's equilibrium check; and the one call an export goes through.
#include <string>
#include <vector>

#include "io/fe_model.h"
#include "model/document.h"
#include "model/fe_assembly.h"
#include "model/model.h"

namespace shellforge {

// Fills fe.supports and fe.cases from model.analysis (nothing when it has none). Throws
// ModelError naming `fileName` and the JSON path of the support or load that cannot be resolved
// (a surface left out of this export, no boundary curve near, no node on a symmetry plane, a
// region without material or thickness under gravity, a material without density).
void resolveAnalysis(const Model& model, const Evaluation& evaluation, const FeMeshMap& map,
                     FeModel& fe, const std::string& fileName);

// What the report states of the analysis: per support the nodes it holds, per load case the
// resultant of each load and in total (on the Tri3 assembly of all surfaces).
struct AnalysisSummary {
    struct Support {
        std::string name;
        std::size_t nodes = 0;
    };
    struct Case {
        std::string name;
        std::vector<Vec3> loadTotals;  // one per load, in order
        Vec3 total = Vec3::Zero();
    };
    std::vector<Support> supports;
    std::vector<Case> cases;
};
AnalysisSummary summarizeAnalysis(const Model& model, const Evaluation& evaluation,
                                  const std::string& fileName);

// The analysis resolved once on the Tri3 assembly of all surfaces, for the summary and the
// picture both (the GUI asks for both after every edit). Empty without an analysis section;
// throws ModelError as resolveAnalysis does.
struct ResolvedAnalysis {
    FeModel fe;
    FeMeshMap map;
};
ResolvedAnalysis resolveModelAnalysis(const Model& model, const Evaluation& evaluation, const std::string& fileName);
AnalysisSummary summarizeAnalysis(const ResolvedAnalysis& resolved);

// What the viewport draws of the analysis: the nodes each support holds, the pressure of one
// load case on every kept face (its pressure and hydrostatic loads summed; positive along the
// surface's S_u x S_v, the side it pushes towards), and the water planes of its hydrostatic loads.
struct AnalysisPicture {
    std::vector<std::vector<Vec3>> supportPoints;  // per support, its nodes' positions
    struct FacePressure {
        int surface = 0;  // index into Evaluation::surfaces
        int face = 0;     // face index of its ShellMesh
        double value = 0.0;
    };
    std::vector<FacePressure> pressures;  // faces with a non-zero pressure
    std::vector<double> waterLevels;      // z of each hydrostatic load's water plane
    Vec3 total = Vec3::Zero();            // the case's resultant force
};
// Throws ModelError as resolveAnalysis does; an empty picture when the model has no analysis.
// `caseIndex` past the last case gives the supports only.
AnalysisPicture analysisPicture(const Model& model, const Evaluation& evaluation, std::size_t caseIndex,
                                const std::string& fileName);
// The same from a resolution of `model` on `evaluation`; never throws.
AnalysisPicture analysisPicture(const Model& model, const Evaluation& evaluation, const ResolvedAnalysis& resolved,
                                std::size_t caseIndex);

// Writes export `spec` of `model` to `path`: solver decks (.inp .bdf .fem) through
// assembleFeMesh + resolveAnalysis + writeFeModel, the other formats through flattenSurfaces +
// writeMesh. The CLI and the GUI both export through here. Throws ModelError (model problems)
// or MeshIoError (the file).
void writeExport(const Model& model, const Evaluation& evaluation, const ExportSpec& spec,
                 const std::string& path, const std::string& fileName);

}  // namespace shellforge
