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
    // Only where a mesh was refined for the curve: reports of meshes fine enough stay as they were.
    if (x.refinedA > 0 || x.refinedB > 0)
        j["refined"] = Json{{spec.surfaces[0], x.refinedA}, {spec.surfaces[1], x.refinedB}};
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

const char* sideName(RegionSide side) {
    switch (side) {
        case RegionSide::Outside: return "outside";
        case RegionSide::Inside: return "inside";
        case RegionSide::OnSame: return "on, same normal";
        case RegionSide::OnOpposite: return "on, opposite normal";
    }
    return "outside";
}

// Per region of one surface, where it lies with respect to the other: {"id", "inside": {other: bool}, "side"}.
Json regionSidesJson(const std::vector<RegionSide>& sides, const std::string& other) {
    Json regions = Json::array();
    for (std::size_t r = 0; r < sides.size(); ++r)
        regions.push_back(Json{{"id", r}, {"inside", Json{{other, sides[r] == RegionSide::Inside}}},
                               {"side", sideName(sides[r])}});
    return regions;
}

// The report entry of an intersection of two faceted surfaces: curves, split faces, timings and
// each region's side of the other surface.
void addFacetIntersect(const IntersectSpec& spec, const FacetIntersectOutcome& x, double seconds, Json& j) {
    j["surfaces"] = Json::array({spec.surfaces[0], spec.surfaces[1]});
    j["faceted"] = true;
    j["time_s"] = Json{{"index", x.times.index}, {"intersect", x.times.intersect},
                       {"retriangulate", x.times.retriangulate}, {"total", seconds}};
    j["curves"] = x.curves;
    j["faces_split"] = Json{{spec.surfaces[0], x.splitTrianglesA}, {spec.surfaces[1], x.splitTrianglesB}};
    j["regions"] = Json{{spec.surfaces[0], regionSidesJson(x.sideA, spec.surfaces[1])},
                        {spec.surfaces[1], regionSidesJson(x.sideB, spec.surfaces[0])}};
    j["warnings"] = x.warnings;
}

// The report entry of a Boolean: the result's faces, whether it is closed, volume and area,
// curves, regions kept from each operand, time per stage.
void addBoolean(const BooleanSpec& spec, const BooleanResult& x, double seconds, Json& j) {
    j["operation"] = std::string(kindName(spec.operation));
    j["surfaces"] = Json::array({spec.surfaces[0], spec.surfaces[1]});
    j["result"] = spec.result;
    j["faces"] = x.triangles;
    j["closed"] = x.closed;
    j["components"] = x.components;
    if (x.closed) j["volume"] = x.volume;
    j["area"] = x.area;
    j["curves"] = x.curves;
    j["regions_kept"] = Json{{spec.surfaces[0], x.keptRegionsA}, {spec.surfaces[1], x.keptRegionsB}};
    j["regions_found"] = Json{{spec.surfaces[0], x.regionsA}, {spec.surfaces[1], x.regionsB}};
    j["time_s"] = Json{{"index", x.times.index}, {"intersect", x.times.intersect},
                       {"retriangulate", x.times.retriangulate}, {"regions", x.times.regions},
                       {"classify", x.times.classify}, {"select", x.times.select}, {"total", seconds}};
    j["warnings"] = x.warnings;
}

Json frontalQualityJson(const FrontalQuality& q);

// The report entry of a remesh: faces removed and added, time per pass, the new faces' quality.
void addRemesh(const RemeshSpec& spec, const RegionRemeshResult& x, double seconds, Json& j) {
    j["surface"] = spec.surface;
    Json passes = Json::array();
    for (const auto& p : x.passes) passes.push_back(Json{{"front", p.front}, {"enhancement", p.enhancement}});
    j["time_s"] = Json{{"passes", passes}, {"total", seconds}};
    j["faces_removed"] = x.facesRemoved;
    j["faces_added"] = x.facesAdded;
    j["passes"] = x.passes.size();
    j["quality"] = frontalQualityJson(x.quality);
    j["warnings"] = x.warnings;
}

// {"op": ..., then what the operation reports}: operations without results give their time.
Json operationJson(const OperationSpec& spec, const OperationResult& result) {
    Json j;
    j["op"] = std::string(operationName(spec));
    const auto* intersect = std::get_if<IntersectSpec>(&spec);
    const auto* extrude = std::get_if<ExtrudeSpec>(&spec);
    const auto* boolean = std::get_if<BooleanSpec>(&spec);
    const auto* remesh = std::get_if<RemeshSpec>(&spec);
    if (intersect && result.intersect) {
        addIntersect(*intersect, *result.intersect, result.seconds, j);
        // Faceted x exact: also each region's side of the other surface.
        if (const auto& f = result.facetIntersect)
            j["region_sides"] = Json{{intersect->surfaces[0], regionSidesJson(f->sideA, intersect->surfaces[1])},
                                     {intersect->surfaces[1], regionSidesJson(f->sideB, intersect->surfaces[0])}};
    }
    else if (intersect && result.facetIntersect) addFacetIntersect(*intersect, *result.facetIntersect, result.seconds, j);
    else if (extrude && result.extrude) addExtrude(*extrude, *result.extrude, result.seconds, j);
    else if (boolean && result.boolean) addBoolean(*boolean, *result.boolean, result.seconds, j);
    else if (remesh && result.remesh) addRemesh(*remesh, *result.remesh, result.seconds, j);
    else j["time_s"] = result.seconds;
    return j;
}

Json defectsJson(const std::vector<FacetDefect>& places) {
    Json a = Json::array();
    for (const auto& d : places) {
        Json j{{"point", Json::array({d.point.x(), d.point.y(), d.point.z()})}};
        if (d.filePlace >= 0) j["file_place"] = d.filePlace;
        a.push_back(j);
    }
    return a;
}

// What was read from a faceted surface's file and what the repair did: every defect counted,
// with up to FacetImportReport::kMaxPlaces places each.
Json importJson(const FacetImportReport& r) {
    Json j;
    j["format"] = r.format;
    j["places_are"] = r.placesAreBytes ? "byte offsets" : "lines";
    j["points_read"] = r.pointsRead;
    j["polygons_read"] = r.polygonsRead;
    j["vertices_welded"] = r.verticesWelded;
    j["points_unused"] = r.pointsUnreferenced;
    j["polygons_triangulated"] = r.polygonsTriangulated;
    j["degenerate_faces_dropped"] = Json{{"count", r.degenerateFacesDropped}, {"places", defectsJson(r.degenerateFacePlaces)}};
    j["duplicate_faces_dropped"] = Json{{"count", r.duplicateFacesDropped}, {"places", defectsJson(r.duplicateFacePlaces)}};
    j["faces_flipped"] = r.facesFlipped;
    j["non_orientable_components"] = r.nonOrientableComponents;
    j["non_manifold_edges"] = Json{{"count", r.nonManifoldEdges}, {"places", defectsJson(r.nonManifoldEdgePlaces)}};
    j["non_manifold_vertices"] = Json{{"count", r.nonManifoldVertices}, {"places", defectsJson(r.nonManifoldVertexPlaces)}};
    j["boundary_loops"] = r.boundaryLoops;
    j["self_intersections"] = Json{{"count", r.selfIntersections}, {"places", defectsJson(r.selfIntersectionPlaces)}};
    j["touching_faces"] = Json{{"count", r.touchingFaces}, {"places", defectsJson(r.touchingFacePlaces)}};
    j["components"] = r.components;
    j["closed"] = r.closed;
    if (r.volume) j["volume"] = *r.volume;
    j["area"] = r.area;
    j["warnings"] = r.warnings;
    return j;
}

Json frontalQualityJson(const FrontalQuality& q) {
    Json j;
    j["alpha"] = qualityJson(q.alpha);
    j["metric_alpha"] = Json{{"mean", q.metricAlphaMean}, {"min", q.metricAlphaMin}};
    j["edges"] = q.edges;
    j["edges_length_0.7_1.3"] = q.edgesNearUnit;
    j["edges_length_sqrt2"] = q.edgesWithinSqrt2;
    return j;
}

// A frontal mesh: its elements, time per stage and quality in the size field's metric.
Json frontalJson(const FrontalSurfaceReport& r) {
    Json passes = Json::array();
    for (const auto& p : r.times.passes) passes.push_back(Json{{"front", p.front}, {"enhancement", p.enhancement}});
    Json j;
    j["type"] = "frontal";
    j["elements"] = r.elements;
    j["time_s"] = Json{{"boundary", r.times.boundary}, {"passes", passes}, {"weld", r.times.weld}};
    j["passes"] = r.times.passes.size();
    j["quality"] = frontalQualityJson(r.quality);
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
    if (s.import) j["import"] = importJson(*s.import);
    if (s.frontal) j["mesh"] = frontalJson(*s.frontal);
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
