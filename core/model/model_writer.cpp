// Writing a model back as schema-version-1 JSON; parseModel(writeModelJson(m)) == m.
// Operations are written by the operation registry (operations.cpp).
#include "model/internal/model_json.h"
#include "model/model.h"

namespace shellforge {

namespace model_json {

Json pointJson(const Vec3& p) { return Json::array({p.x(), p.y(), p.z()}); }

Json pointsJson(const std::vector<Vec3>& ps) {
    Json a = Json::array();
    for (const auto& p : ps) a.push_back(pointJson(p));
    return a;
}

Json curveJson(const CurveSpec& c) {
    Json j;
    j["type"] = kindName(c.kind);
    switch (c.kind) {
        case CurveKind::Line:
        case CurveKind::Polyline:
        case CurveKind::Spline:
            j["points"] = pointsJson(c.points);
            break;
        case CurveKind::Arc:
            j["center"] = pointJson(c.center);
            j["start"] = pointJson(c.start);
            j["end"] = pointJson(c.end);
            if (c.normal) j["normal"] = pointJson(*c.normal);
            if (c.sweepDeg) j["sweep_deg"] = *c.sweepDeg;
            break;
        case CurveKind::Bezier:
            j["control"] = pointsJson(c.control);
            break;
        case CurveKind::Nurbs:
            j["degree"] = c.degree;
            j["control"] = pointsJson(c.control);
            if (!c.weights.empty()) j["weights"] = c.weights;
            j["knots"] = c.knots;
            break;
    }
    if (c.segments) j["segments"] = *c.segments;
    if (c.grading) j["grading"] = *c.grading;
    return j;
}

Json surfaceJson(const SurfaceSpec& s) {
    Json j;
    j["type"] = kindName(s.kind);
    switch (s.kind) {
        case SurfaceKind::Coons:
            j["boundary"] = Json::array({s.boundary[0], s.boundary[1], s.boundary[2], s.boundary[3]});
            writeSurfaceMeshing(s, j);
            return j;  // its segments are its curves'
        case SurfaceKind::Mesh:
            j["file"] = s.file;
            if (s.weldTolerance) j["weld_tolerance"] = *s.weldTolerance;
            if (s.transform) {
                const MeshTransform& t = *s.transform;
                Json tj = Json::object();
                if (!t.translate.isZero(0.0)) tj["translate"] = pointJson(t.translate);
                if (t.rotateDeg != 0.0 || t.rotateAxis != Vec3(0, 0, 1) || !t.rotateCenter.isZero(0.0)) {
                    Json rj;
                    rj["axis"] = pointJson(t.rotateAxis);
                    rj["angle_deg"] = t.rotateDeg;
                    if (!t.rotateCenter.isZero(0.0)) rj["center"] = pointJson(t.rotateCenter);
                    tj["rotate"] = rj;
                }
                if (t.scale != 1.0) tj["scale"] = t.scale;
                j["transform"] = tj;
            }
            return j;  // its faces are the file's
        case SurfaceKind::Plane:
            j["origin"] = pointJson(s.origin);
            j["u"] = pointJson(s.u);
            j["v"] = pointJson(s.v);
            break;
        case SurfaceKind::Cylinder:
            j["center"] = pointJson(s.center);
            j["axis"] = pointJson(s.axis);
            j["radius"] = s.radius;
            j["height"] = s.height;
            if (s.anglesDeg) j["angles_deg"] = Json::array({(*s.anglesDeg)[0], (*s.anglesDeg)[1]});
            break;
        case SurfaceKind::Cone:
            j["center"] = pointJson(s.center);
            j["axis"] = pointJson(s.axis);
            j["radius"] = Json::array({s.coneRadius[0], s.coneRadius[1]});
            j["height"] = s.height;
            break;
        case SurfaceKind::Sphere:
            j["center"] = pointJson(s.center);
            j["axis"] = pointJson(s.axis);
            j["radius"] = s.radius;
            break;
        case SurfaceKind::Torus:
            j["center"] = pointJson(s.center);
            j["axis"] = pointJson(s.axis);
            j["major_radius"] = s.majorRadius;
            j["minor_radius"] = s.minorRadius;
            break;
        case SurfaceKind::Nurbs: {
            j["degree"] = Json::array({s.degree[0], s.degree[1]});
            Json control = Json::array();
            for (const auto& row : s.control) control.push_back(pointsJson(row));
            j["control"] = control;
            if (!s.weights.empty()) j["weights"] = s.weights;
            j["knots_u"] = s.knotsU;
            j["knots_v"] = s.knotsV;
            break;
        }
    }
    if (s.mesh.type == MesherKind::Structured) j["segments"] = Json::array({s.segments[0], s.segments[1]});
    writeSurfaceMeshing(s, j);
    return j;
}

}  // namespace model_json

std::string writeModelJson(const Model& model) {
    using namespace model_json;
    Json root;
    root["shellforge"] = model.schema;
    root["name"] = model.name;
    root["units"] = model.units;
    if (model.tolerance) root["tolerance"] = *model.tolerance;
    Json curves = Json::object();
    for (const auto& c : model.curves) curves[c.name] = curveJson(c);
    root["curves"] = curves;
    Json surfaces = Json::object();
    for (const auto& s : model.surfaces) surfaces[s.name] = surfaceJson(s);
    root["surfaces"] = surfaces;
    if (!model.materials.empty()) root["materials"] = materialsJson(model.materials);
    Json operations = Json::array();
    for (const auto& o : model.operations) operations.push_back(operationJson(o));
    root["operations"] = operations;
    if (model.analysis) root["analysis"] = analysisJson(*model.analysis);
    Json exports = Json::array();
    for (const auto& e : model.exports) {
        Json j;
        j["path"] = e.path;
        if (!e.surfaces.empty()) j["surfaces"] = e.surfaces;
        if (e.ascii) j["ascii"] = true;
        if (e.elements != ElementShape::Tri3) j["elements"] = kindName(e.elements);
        if (e.loads != DeckLoads::Element) j["loads"] = kindName(e.loads);
        exports.push_back(j);
    }
    root["export"] = exports;
    return root.dump(2) + "\n";
}

}  // namespace shellforge
