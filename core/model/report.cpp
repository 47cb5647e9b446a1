#include "model/report.h"

#include <nlohmann/json.hpp>

namespace shellforge {

namespace {
using Json = nlohmann::ordered_json;

Json qualityJson(const QualityStats& q) {
    Json j;
    j["mean"] = q.mean;
    j["min"] = q.min;
    j["max"] = q.max;
    j["stddev"] = q.stddev;
    j["histogram"] = q.histogram;
    return j;
}

// The report entry of an intersection: its curves, timings, changed faces and band quality.
void addIntersect(const IntersectSpec& spec, const IntersectOutcome& x, double seconds, Json& j) {
    j["surfaces"] = Json::array({spec.surfaces[0], spec.surfaces[1]});
    j["time_s"] = Json{{"points", x.pointsSeconds}, {"curves", x.curvesSeconds}, {"remesh", x.remeshSeconds},
                       {"smooth", x.smoothSeconds}, {"total", seconds}};
    Json curves = Json::array();
    for (const auto& c : x.curves) {
        Json cj;
        cj["closed"] = c.closed;
        cj["length"] = c.length;
        cj["max_gap"] = c.maxGap;
        Json points = Json::array(), uvA = Json::array(), uvB = Json::array();
        for (const auto& p : c.points) points.push_back(Json::array({p.x(), p.y(), p.z()}));
        for (const auto& p : c.uvA) uvA.push_back(Json::array({p.x(), p.y()}));
        for (const auto& p : c.uvB) uvB.push_back(Json::array({p.x(), p.y()}));
        cj["points"] = points;
        cj["uv"] = Json{{spec.surfaces[0], uvA}, {spec.surfaces[1], uvB}};
        curves.push_back(cj);
    }
    j["curves"] = curves;
    j["faces_changed"] = Json{{spec.surfaces[0], x.facesChangedA}, {spec.surfaces[1], x.facesChangedB}};
    j["band_quality_before_smoothing"] = qualityJson(x.bandBefore);
    j["band_quality_after_smoothing"] = qualityJson(x.bandAfter);
    j["regions"] = Json{{spec.surfaces[0], x.regionsA}, {spec.surfaces[1], x.regionsB}};
    j["warnings"] = x.warnings;
}

// The report entry of an extrusion: faces, rings, timings and the optimized zone's quality.
void addExtrude(const ExtrudeSpec& spec, const ExtrudeResult& x, double seconds, Json& j) {
    j["surface"] = spec.surface;
    j["direction"] = std::string(kindName(spec.direction));
    j["time_s"] = Json{{"imprint", x.imprintSeconds}, {"sweep", x.sweepSeconds},
                       {"optimize", x.optimizeSeconds}, {"total", seconds}};
    j["faces_added"] = x.facesAdded;
    j["faces_removed"] = x.facesRemoved;
    j["rings"] = x.rings;
    j["edge_length"] = x.targetLength;
    j["quality"] = qualityJson(x.quality);
}

// {"op": ..., then what the operation reports}: operations without results give their time.
Json operationJson(const OperationSpec& spec, const OperationResult& result) {
    Json j;
    j["op"] = std::string(operationName(spec));
    const auto* intersect = std::get_if<IntersectSpec>(&spec);
    const auto* extrude = std::get_if<ExtrudeSpec>(&spec);
    if (intersect && result.intersect) addIntersect(*intersect, *result.intersect, result.seconds, j);
    else if (extrude && result.extrude) addExtrude(*extrude, *result.extrude, result.seconds, j);
    else j["time_s"] = result.seconds;
    return j;
}

Json surfaceJson(const EvaluatedSurface& s) {
    const ShellMesh& mesh = s.mesh;
    const FaceCounts counts = faceCounts(mesh);
    Json regions = Json::array();
    for (const auto& r : mesh.regions()) {
        const auto i = std::size_t(r.id);
        Json j;
        j["id"] = r.id;
        j["faces"] = counts.regionFaces[i];
        j["area"] = counts.regionArea[i];
        j["removed"] = r.removed;
        Json attributes = Json::object();
        if (r.attributes.material) attributes["material"] = *r.attributes.material;
        if (r.attributes.thickness) attributes["thickness"] = *r.attributes.thickness;
        if (r.attributes.offset) attributes["offset"] = *r.attributes.offset;
        if (r.attributes.wetted) attributes["wetted"] = kindName(*r.attributes.wetted);
        j["attributes"] = attributes;
        regions.push_back(j);
    }
    Json j;
    j["vertices"] = mesh.vertexCount();
    j["faces"] = counts.kept;
    j["area"] = counts.keptArea;
    j["regions"] = regions;
    j["quality"] = qualityJson(surfaceQuality(mesh));
    return j;
}



Json vecJson(const Vec3& v) { return Json::array({v.x(), v.y(), v.z()}); }

// Per support the nodes it holds, per load case each load's resultant and the case's: what the
// analyst checks equilibrium against before running the solver.
Json analysisJson(const AnalysisSpec& spec, const AnalysisSummary& summary) {
    Json supports = Json::array();
    for (const auto& s : summary.supports) supports.push_back(Json{{"name", s.name}, {"nodes", s.nodes}});
    Json cases = Json::array();
    for (std::size_t c = 0; c < summary.cases.size(); ++c) {
        Json loads = Json::array();
        for (std::size_t l = 0; l < summary.cases[c].loadTotals.size(); ++l)
            loads.push_back(Json{{"load", kindName(spec.cases.at(c).loads.at(l).kind)},
                                 {"total_force", vecJson(summary.cases[c].loadTotals[l])}});
        cases.push_back(Json{{"name", summary.cases[c].name}, {"loads", loads},
                             {"total_force", vecJson(summary.cases[c].total)}});
    }
    return Json{{"supports", supports}, {"cases", cases}};
}

}  // namespace

std::string reportJson(const Model& model, const Evaluation& ev, const std::vector<std::string>& exports,
                       double totalSeconds, const AnalysisSummary& analysis) {
    Json root;
    root["shellforge"] = kModelSchemaVersion;
    root["model"] = model.name;
    root["ok"] = true;
    root["time_s"] = totalSeconds;
    Json surfaces = Json::object();
    for (const auto& s : ev.surfaces) surfaces[s.name] = surfaceJson(s);
    root["surfaces"] = surfaces;
    Json operations = Json::array();
    for (std::size_t i = 0; i < ev.operations.size(); ++i)
        operations.push_back(operationJson(model.operations.at(i), ev.operations[i]));
    root["operations"] = operations;
    if (model.analysis) root["analysis"] = analysisJson(*model.analysis, analysis);
    root["exports"] = exports;
    return root.dump(2) + "\n";
}

std::string failureReportJson(const std::string& modelName, const std::string& message) {
    Json root;
    root["shellforge"] = kModelSchemaVersion;
    root["model"] = modelName;
    root["ok"] = false;
    root["error"] = message;
    return root.dump(2) + "\n";
}

}  // namespace shellforge
