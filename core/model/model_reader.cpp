// Reading and validating model files (schema version 1): the top level, curves, surfaces and
// exports. Operations are read by the operation registry (operations.cpp).
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "io/fe_writers.h"
#include "io/mesh_io.h"
#include "model/internal/model_json.h"
#include "model/model.h"

namespace shellforge {

namespace model_json {

namespace {

// The curve's kind-specific keys; the common ones (segments, grading) are read by readCurve.
void readCurveShape(const Reader& r, const Json& j, const std::string& path, CurveSpec& c) {
    auto child = [&](const std::string& key) { return Reader::child(path, key); };
    const std::vector<std::string> common = {"type", "segments", "grading"};
    auto keys = [&](std::vector<std::string> extra) {
        extra.insert(extra.begin(), common.begin(), common.end());
        r.onlyKeys(j, path, extra);
    };
    switch (c.kind) {
        case CurveKind::Line:
            keys({"points"});
            c.points = r.points(r.required(j, path, "points"), child("points"), 2);
            if (c.points.size() != 2) r.fail(child("points"), "a line takes exactly 2 points, got " + std::to_string(c.points.size()));
            break;
        case CurveKind::Arc:
            keys({"center", "start", "end", "normal", "sweep_deg"});
            c.center = r.vec3(j, path, "center");
            c.start = r.vec3(j, path, "start");
            c.end = r.vec3(j, path, "end");
            if (j.contains("normal")) c.normal = r.vec3(j, path, "normal");
            c.sweepDeg = r.optionalNumber(j, path, "sweep_deg");
            if (c.sweepDeg && !(*c.sweepDeg > 0.0 && *c.sweepDeg <= 360.0))
                r.fail(child("sweep_deg"), "must be in (0, 360], got " + formatNumber(*c.sweepDeg, 12));
            break;
        case CurveKind::Polyline:
        case CurveKind::Spline:
            keys({"points"});
            c.points = r.points(r.required(j, path, "points"), child("points"), 2);
            break;
        case CurveKind::Bezier:
            keys({"control"});
            c.control = r.points(r.required(j, path, "control"), child("control"), 2);
            break;
        case CurveKind::Nurbs:
            keys({"degree", "control", "weights", "knots"});
            c.degree = r.integer(r.required(j, path, "degree"), child("degree"), 1);
            c.control = r.points(r.required(j, path, "control"), child("control"), 2);
            if (j.contains("weights")) {
                c.weights = r.numbers(j["weights"], child("weights"));
                if (c.weights.size() != c.control.size())
                    r.fail(child("weights"), "expected " + std::to_string(c.control.size()) + " weights (one per control point), got " + std::to_string(c.weights.size()));
            }
            c.knots = r.numbers(r.required(j, path, "knots"), child("knots"));
            break;
    }
}

void readCoonsBoundary(const Reader& r, const Json& j, const std::string& path, const Model& model,
                       SurfaceSpec& s) {
    r.onlyKeys(j, path, {"type", "boundary"});
    const Json& b = r.required(j, path, "boundary");
    const std::string bp = Reader::child(path, "boundary");
    r.expectArray(b, bp);
    if (b.size() != 4) r.fail(bp, "a Coons patch takes 4 curves in loop order, got " + std::to_string(b.size()));
    for (std::size_t i = 0; i < 4; ++i) {
        const std::string p = Reader::item(bp, i);
        s.boundary[i] = r.string(b[i], p);
        if (!model.findCurve(s.boundary[i])) r.fail(p, "curve \"" + s.boundary[i] + "\" is not defined");
    }
}

void readCone(const Reader& r, const Json& j, const std::string& path, SurfaceSpec& s) {
    r.onlyKeys(j, path, {"type", "center", "axis", "radius", "height", "segments"});
    s.center = r.vec3(j, path, "center");
    s.axis = r.vec3(j, path, "axis");
    const Json& rad = r.required(j, path, "radius");
    const std::string rp = Reader::child(path, "radius");
    if (!rad.is_array() || rad.size() != 2) r.fail(rp, "expected [base radius, top radius]");
    for (std::size_t i = 0; i < 2; ++i) {
        s.coneRadius[i] = r.number(rad[i], Reader::item(rp, i));
        if (s.coneRadius[i] < 0.0) r.fail(Reader::item(rp, i), "must be >= 0, got " + formatNumber(s.coneRadius[i], 12));
    }
    if (!(std::max(s.coneRadius[0], s.coneRadius[1]) > 0.0)) r.fail(rp, "at least one radius must be > 0");
    s.height = r.positive(j, path, "height");
}

void readNurbsSurface(const Reader& r, const Json& j, const std::string& path, SurfaceSpec& s) {
    auto child = [&](const std::string& key) { return Reader::child(path, key); };
    r.onlyKeys(j, path, {"type", "degree", "control", "weights", "knots_u", "knots_v", "segments"});
    const Json& d = r.required(j, path, "degree");
    if (!d.is_array() || d.size() != 2) r.fail(child("degree"), "expected [degree u, degree v]");
    s.degree = {r.integer(d[0], Reader::item(child("degree"), 0), 1), r.integer(d[1], Reader::item(child("degree"), 1), 1)};
    const Json& ctrl = r.required(j, path, "control");
    r.expectArray(ctrl, child("control"));
    if (ctrl.size() < 2) r.fail(child("control"), "expected at least 2 rows of control points");
    for (std::size_t i = 0; i < ctrl.size(); ++i) {
        s.control.push_back(r.points(ctrl[i], Reader::item(child("control"), i), 2));
        if (s.control.back().size() != s.control.front().size())
            r.fail(Reader::item(child("control"), i), "every row needs " + std::to_string(s.control.front().size()) + " control points, got " + std::to_string(s.control.back().size()));
    }
    if (j.contains("weights")) {
        const Json& w = j["weights"];
        r.expectArray(w, child("weights"));
        if (w.size() != s.control.size()) r.fail(child("weights"), "expected " + std::to_string(s.control.size()) + " rows, like control");
        for (std::size_t i = 0; i < w.size(); ++i) {
            s.weights.push_back(r.numbers(w[i], Reader::item(child("weights"), i)));
            if (s.weights.back().size() != s.control[i].size())
                r.fail(Reader::item(child("weights"), i), "expected " + std::to_string(s.control[i].size()) + " weights, like control");
        }
    }
    s.knotsU = r.numbers(r.required(j, path, "knots_u"), child("knots_u"));
    s.knotsV = r.numbers(r.required(j, path, "knots_v"), child("knots_v"));
}

// "transform": {"translate": [x, y, z], "rotate": {"axis": [..], "angle_deg": a, "center": [..]},
// "scale": s}, every key optional.
MeshTransform readMeshTransform(const Reader& r, const Json& j, const std::string& path) {
    r.expectObject(j, path);
    r.onlyKeys(j, path, {"translate", "rotate", "scale"});
    MeshTransform t;
    if (j.contains("translate")) t.translate = r.vec3(j, path, "translate");
    if (j.contains("scale")) t.scale = r.positive(j, path, "scale");
    if (j.contains("rotate")) {
        const std::string rp = Reader::child(path, "rotate");
        const Json& rot = j["rotate"];
        r.expectObject(rot, rp);
        r.onlyKeys(rot, rp, {"axis", "angle_deg", "center"});
        t.rotateAxis = r.vec3(rot, rp, "axis");
        if (!(t.rotateAxis.norm() > 0.0)) r.fail(Reader::child(rp, "axis"), "must not be the zero vector");
        t.rotateDeg = r.number(r.required(rot, rp, "angle_deg"), Reader::child(rp, "angle_deg"));
        if (rot.contains("center")) t.rotateCenter = r.vec3(rot, rp, "center");
    }
    return t;
}

void readMeshSurface(const Reader& r, const Json& j, const std::string& path, SurfaceSpec& s) {
    r.onlyKeys(j, path, {"type", "file", "weld_tolerance", "transform"});
    s.file = r.string(r.required(j, path, "file"), Reader::child(path, "file"));
    if (s.file.empty()) r.fail(Reader::child(path, "file"), "must not be empty");
    if (j.contains("weld_tolerance")) {
        s.weldTolerance = r.number(j["weld_tolerance"], Reader::child(path, "weld_tolerance"));
        if (*s.weldTolerance < 0.0)
            r.fail(Reader::child(path, "weld_tolerance"), "must be >= 0, got " + formatNumber(*s.weldTolerance, 12));
    }
    if (j.contains("transform")) s.transform = readMeshTransform(r, j["transform"], Reader::child(path, "transform"));
}

// The keys of a primitive (every kind but coons and mesh), "segments" aside.
void readPrimitive(const Reader& r, const Json& j, const std::string& path, SurfaceSpec& s) {
    auto child = [&](const std::string& key) { return Reader::child(path, key); };
    switch (s.kind) {
        case SurfaceKind::Coons:  // readCoonsBoundary
        case SurfaceKind::Mesh: break;  // readMeshSurface
        case SurfaceKind::Plane:
            r.onlyKeys(j, path, {"type", "origin", "u", "v", "segments"});
            s.origin = r.vec3(j, path, "origin");
            s.u = r.vec3(j, path, "u");
            s.v = r.vec3(j, path, "v");
            break;
        case SurfaceKind::Cylinder:
            r.onlyKeys(j, path, {"type", "center", "axis", "radius", "height", "angles_deg", "segments"});
            s.center = r.vec3(j, path, "center");
            s.axis = r.vec3(j, path, "axis");
            s.radius = r.positive(j, path, "radius");
            s.height = r.positive(j, path, "height");
            if (j.contains("angles_deg")) {
                const auto a = r.numbers(j["angles_deg"], child("angles_deg"));
                if (a.size() != 2) r.fail(child("angles_deg"), "expected [from, to] in degrees");
                if (!(a[1] > a[0] && a[1] - a[0] <= 360.0))
                    r.fail(child("angles_deg"), "expected from < to <= from + 360, got [" + formatNumber(a[0], 12) + ", " + formatNumber(a[1], 12) + "]");
                s.anglesDeg = std::array<double, 2>{a[0], a[1]};
            }
            break;
        case SurfaceKind::Cone: readCone(r, j, path, s); break;
        case SurfaceKind::Sphere:
            r.onlyKeys(j, path, {"type", "center", "axis", "radius", "segments"});
            s.center = r.vec3(j, path, "center");
            if (j.contains("axis")) s.axis = r.vec3(j, path, "axis");
            s.radius = r.positive(j, path, "radius");
            break;
        case SurfaceKind::Torus:
            r.onlyKeys(j, path, {"type", "center", "axis", "major_radius", "minor_radius", "segments"});
            s.center = r.vec3(j, path, "center");
            s.axis = r.vec3(j, path, "axis");
            s.majorRadius = r.positive(j, path, "major_radius");
            s.minorRadius = r.positive(j, path, "minor_radius");
            if (!(s.minorRadius < s.majorRadius)) r.fail(child("minor_radius"), "must be smaller than major_radius (" + formatNumber(s.majorRadius, 12) + ")");
            break;
        case SurfaceKind::Nurbs: readNurbsSurface(r, j, path, s); break;
    }
}

}  // namespace

CurveSpec readCurve(const Reader& r, const Json& j, const std::string& path, const std::string& name) {
    r.expectObject(j, path);
    CurveSpec c;
    c.name = name;
    const std::string type = r.string(r.required(j, path, "type"), Reader::child(path, "type"));
    const auto kind = kindFromName<CurveKind>(type);
    if (!kind) r.fail(Reader::child(path, "type"), "unknown curve type \"" + type + "\" (expected one of: " + kindNameList<CurveKind>() + ")");
    c.kind = *kind;
    readCurveShape(r, j, path, c);
    if (j.contains("segments")) c.segments = r.integer(j["segments"], Reader::child(path, "segments"), 1);
    else if (c.kind != CurveKind::Polyline) r.fail(path, "missing required key \"segments\"");
    if (j.contains("grading")) {
        c.grading = r.number(j["grading"], Reader::child(path, "grading"));
        if (!(*c.grading > 0.0)) r.fail(Reader::child(path, "grading"), "must be > 0, got " + formatNumber(*c.grading, 12));
    }
    return c;
}

SurfaceSpec readSurface(const Reader& r, const Json& j, const std::string& path, const std::string& name,
                        const Model& model) {
    r.expectObject(j, path);
    SurfaceSpec s;
    s.name = name;
    const std::string type = r.string(r.required(j, path, "type"), Reader::child(path, "type"));
    const auto kind = kindFromName<SurfaceKind>(type);
    if (!kind) r.fail(Reader::child(path, "type"), "unknown surface type \"" + type + "\" (expected one of: " + kindNameList<SurfaceKind>() + ")");
    s.kind = *kind;
    readSurfaceMeshing(r, j, path, model, s);
    // The shape's readers see the shape's keys only.
    Json shape = j;
    shape.erase("mesh");
    shape.erase("trim");
    if (s.kind == SurfaceKind::Coons) {
        readCoonsBoundary(r, shape, path, model, s);
        return s;
    }
    if (s.kind == SurfaceKind::Mesh) {
        readMeshSurface(r, shape, path, s);
        return s;
    }
    readPrimitive(r, shape, path, s);
    if (s.mesh.type == MesherKind::Structured) s.segments = r.segmentPair(shape, path);
    else if (shape.contains("segments"))
        r.fail(Reader::child(path, "segments"), "a frontal mesh takes its element sizes from mesh.size, not segments");
    return s;
}

std::string readSurfaceName(const Reader& r, const Json& j, const std::string& path, const Model& model) {
    const std::string name = r.string(j, path);
    if (!modelHasSurface(model, name)) r.fail(path, "surface \"" + name + "\" is not defined");
    return name;
}

}  // namespace model_json

using namespace model_json;

namespace {

ExportSpec readExport(const Reader& r, const Json& j, const std::string& path, const Model& model) {
    r.expectObject(j, path);
    r.onlyKeys(j, path, {"path", "surfaces", "ascii", "elements", "loads"});
    ExportSpec e;
    e.path = r.string(r.required(j, path, "path"), Reader::child(path, "path"));
    if (e.path.empty()) r.fail(Reader::child(path, "path"), "must not be empty");
    const auto format = formatFromPath(e.path);
    const auto deck = deckFormatFromPath(e.path);
    if (!format && !deck) {
        const auto dot = e.path.find_last_of('.');
        const std::string ext = dot == std::string::npos ? std::string("(none)") : "\"" + e.path.substr(dot) + "\"";
        r.fail(Reader::child(path, "path"), "unknown extension " + ext + " (expected .obj, .stl, .vtk, .msh, .inp, .bdf or .fem)");
    }
    if (j.contains("surfaces")) {
        const Json& s = j["surfaces"];
        r.expectArray(s, Reader::child(path, "surfaces"));
        for (std::size_t i = 0; i < s.size(); ++i)
            e.surfaces.push_back(readSurfaceName(r, s[i], Reader::item(Reader::child(path, "surfaces"), i), model));
    }
    if (j.contains("ascii")) {
        e.ascii = r.boolean(j["ascii"], Reader::child(path, "ascii"));
        if (format != MeshFormat::Stl) r.fail(Reader::child(path, "ascii"), "applies to .stl exports only");
    }
    if (j.contains("elements")) {
        const std::string ep = Reader::child(path, "elements");
        const auto shape = kindFromName<ElementShape>(r.string(j["elements"], ep));
        if (!shape) r.fail(ep, "expected one of " + kindNameList<ElementShape>() + ", got " + j["elements"].dump());
        if (!deck && *shape != ElementShape::Tri3)
            r.fail(ep, "applies to solver decks (.inp, .bdf, .fem) only; other formats hold 3-node triangles");
        e.elements = *shape;
    }
    if (j.contains("loads")) {
        const std::string lp = Reader::child(path, "loads");
        const auto loads = kindFromName<DeckLoads>(r.string(j["loads"], lp));
        if (!loads) r.fail(lp, "expected one of " + kindNameList<DeckLoads>() + ", got " + j["loads"].dump());
        if (!deck) r.fail(lp, "applies to solver decks (.inp, .bdf, .fem) only; other formats hold no loads");
        e.loads = *loads;
    }
    return e;
}

}  // namespace

Model parseModel(const std::string& text, const std::string& fileName) {
    Json root;
    try {
        root = Json::parse(text);
    } catch (const Json::parse_error& e) {
        std::string what = e.what();
        // Drop nlohmann's "[json.exception.parse_error.101] " prefix; keep "parse error at line L, column C: ...".
        if (auto pos = what.find("] "); pos != std::string::npos) what = what.substr(pos + 2);
        throw ModelError(fileName + ": not valid JSON: " + what);
    } catch (const Json::out_of_range& e) {
        // A number too large for a double (1e400): nlohmann names the literal but not where it is.
        std::string what = e.what();
        const auto quote = what.find('\'');
        const std::string literal = quote == std::string::npos ? "" : what.substr(quote + 1, what.rfind('\'') - quote - 1);
        std::string where;
        if (const auto at = literal.empty() ? std::string::npos : text.find(literal); at != std::string::npos) {
            const std::size_t line = 1 + std::size_t(std::count(text.begin(), text.begin() + long(at), '\n'));
            const auto lineStart = text.rfind('\n', at);
            const std::size_t column = at - (lineStart == std::string::npos ? 0 : lineStart + 1) + 1;
            where = " at line " + std::to_string(line) + ", column " + std::to_string(column);
        }
        throw ModelError(fileName + ": not valid JSON: number " + literal + where +
                         " is out of range (numbers must be finite)");
    }
    const Reader r(fileName);
    r.expectObject(root, "(top level)");
    r.onlyKeys(root, "", {"shellforge", "name", "units", "tolerance", "curves", "surfaces", "materials", "operations",
                         "analysis", "export"});
    Model m;
    const Json& version = r.required(root, "", "shellforge");
    m.schema = r.integer(version, "shellforge", 1);
    if (m.schema != kModelSchemaVersion)
        r.fail("shellforge", "schema version " + std::to_string(m.schema) + " is not supported (this build reads version " + std::to_string(kModelSchemaVersion) + ")");
    if (root.contains("name")) m.name = r.string(root["name"], "name");
    if (root.contains("units")) m.units = r.string(root["units"], "units");
    if (root.contains("tolerance")) m.tolerance = r.positive(root, "", "tolerance");
    if (root.contains("curves")) {
        r.expectObject(root["curves"], "curves");
        for (auto it = root["curves"].begin(); it != root["curves"].end(); ++it)
            m.curves.push_back(readCurve(r, it.value(), "curves." + it.key(), it.key()));
    }
    if (root.contains("surfaces")) {
        r.expectObject(root["surfaces"], "surfaces");
        for (auto it = root["surfaces"].begin(); it != root["surfaces"].end(); ++it)
            m.surfaces.push_back(readSurface(r, it.value(), "surfaces." + it.key(), it.key(), m));
    }
    // Before the operations: set_attributes names materials.
    if (root.contains("materials")) m.materials = readMaterials(r, root["materials"]);
    if (root.contains("operations")) {
        r.expectArray(root["operations"], "operations");
        for (std::size_t i = 0; i < root["operations"].size(); ++i)
            m.operations.push_back(readOperation(r, root["operations"][i], Reader::item("operations", i), m));
    }
    if (root.contains("analysis")) m.analysis = readAnalysis(r, root["analysis"], m);
    if (root.contains("export")) {
        r.expectArray(root["export"], "export");
        for (std::size_t i = 0; i < root["export"].size(); ++i)
            m.exports.push_back(readExport(r, root["export"][i], Reader::item("export", i), m));
    }
    return m;
}

Model readModelFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ModelError(path + ": cannot open model file: " + std::strerror(errno));
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw ModelError(path + ": cannot read model file");
    Model m = parseModel(text.str(), path);
    if (m.name.empty()) {
        // Default name: the file's stem.
        auto slash = path.find_last_of('/');
        std::string stem = slash == std::string::npos ? path : path.substr(slash + 1);
        if (auto dot = stem.find_last_of('.'); dot != std::string::npos && dot > 0) stem = stem.substr(0, dot);
        m.name = stem;
    }
    return m;
}

CurveSpec checkedCurve(const CurveSpec& curve, const std::string& fileName) {
    return readCurve(Reader(fileName), curveJson(curve), "curves." + curve.name, curve.name);
}

SurfaceSpec checkedSurface(const SurfaceSpec& surface, const Model& model, const std::string& fileName) {
    return readSurface(Reader(fileName), surfaceJson(surface), "surfaces." + surface.name, surface.name, model);
}

MaterialSpec checkedMaterial(const MaterialSpec& material, const std::string& fileName) {
    return readMaterials(Reader(fileName), materialsJson({material})).at(0);
}

AnalysisSpec checkedAnalysis(const AnalysisSpec& analysis, const Model& model, const std::string& fileName) {
    return readAnalysis(Reader(fileName), analysisJson(analysis), model);
}

}  // namespace shellforge
