#include "model/model.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace shellforge {

const CurveSpec* Model::findCurve(const std::string& name) const {
    for (const auto& c : curves)
        if (c.name == name) return &c;
    return nullptr;
}

const SurfaceSpec* Model::findSurface(const std::string& name) const {
    for (const auto& s : surfaces)
        if (s.name == name) return &s;
    return nullptr;
}

std::optional<std::size_t> booleanProducing(const Model& model, const std::string& name) {
    for (std::size_t i = 0; i < model.operations.size(); ++i)
        if (const auto* b = std::get_if<BooleanSpec>(&model.operations[i]); b && b->result == name) return i;
    return std::nullopt;
}

std::vector<std::string> allSurfaceNames(const Model& model) {
    std::vector<std::string> names;
    for (const auto& s : model.surfaces) names.push_back(s.name);
    for (const auto& op : model.operations)
        if (const auto* b = std::get_if<BooleanSpec>(&op)) names.push_back(b->result);
    return names;
}

bool modelHasSurface(const Model& model, const std::string& name) {
    return model.findSurface(name) || booleanProducing(model, name);
}

const MaterialSpec* Model::findMaterial(const std::string& name) const {
    for (const auto& m : materials)
        if (m.name == name) return &m;
    return nullptr;
}

Vec3 MeshTransform::apply(const Vec3& p) const {
    Vec3 q = scale * p;
    if (rotateDeg != 0.0) {
        const Eigen::AngleAxisd rotation(rotateDeg * M_PI / 180.0, rotateAxis.normalized());
        q = rotateCenter + rotation * (q - rotateCenter);
    }
    return q + translate;
}

double modelTolerance(const Model& model) {
    if (model.tolerance) return *model.tolerance;
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    auto add = [&](const Vec3& p) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    };
    auto addBall = [&](const Vec3& c, double r) {
        add(c - Vec3::Constant(r));
        add(c + Vec3::Constant(r));
    };
    for (const auto& c : model.curves) {
        for (const auto& p : c.points) add(p);
        for (const auto& p : c.control) add(p);
        if (c.kind == CurveKind::Arc) addBall(c.center, (c.start - c.center).norm());
    }
    for (const auto& s : model.surfaces) {
        const Vec3 axis = s.axis.norm() > 0 ? Vec3(s.axis.normalized()) : Vec3(0, 0, 1);
        switch (s.kind) {
            case SurfaceKind::Coons: break;  // its curves are counted above
            case SurfaceKind::Plane:
                add(s.origin), add(s.origin + s.u), add(s.origin + s.v), add(s.origin + s.u + s.v);
                break;
            case SurfaceKind::Cylinder:
            case SurfaceKind::Cone: {
                const double r = s.kind == SurfaceKind::Cylinder ? s.radius : std::max(s.coneRadius[0], s.coneRadius[1]);
                addBall(s.center, r);
                addBall(s.center + s.height * axis, r);
                break;
            }
            case SurfaceKind::Sphere: addBall(s.center, s.radius); break;
            case SurfaceKind::Torus: addBall(s.center, s.majorRadius + s.minorRadius); break;
            case SurfaceKind::Mesh: break;  // its points are in its file, read only by evaluation
            case SurfaceKind::Nurbs:
                for (const auto& row : s.control)
                    for (const auto& p : row) add(p);
                break;
        }
    }
    const double diagonal = lo.allFinite() && hi.allFinite() ? (hi - lo).norm() : 0.0;
    return 1e-9 * (diagonal > 0.0 ? diagonal : 1.0);
}

std::vector<std::string> boundingCurves(const SurfaceSpec& s) {
    std::vector<std::string> names;
    if (s.kind == SurfaceKind::Coons) names.assign(s.boundary.begin(), s.boundary.end());
    if (s.trim) {
        names.insert(names.end(), s.trim->outer.begin(), s.trim->outer.end());
        for (const auto& hole : s.trim->holes) names.insert(names.end(), hole.begin(), hole.end());
        names.insert(names.end(), s.trim->cracks.begin(), s.trim->cracks.end());
    }
    std::vector<std::string> unique;
    for (const auto& n : names)
        if (std::find(unique.begin(), unique.end(), n) == unique.end()) unique.push_back(n);
    return unique;
}

std::vector<std::string> curvesUsedBy(const SurfaceSpec& s) {
    std::vector<std::string> names = boundingCurves(s);
    if (s.mesh.type == MesherKind::Frontal)
        for (const auto& a : s.mesh.size.curves)
            if (std::find(names.begin(), names.end(), a.curve) == names.end()) names.push_back(a.curve);
    return names;
}

int curveSegmentCount(const CurveSpec& curve) {
    if (curve.segments) return *curve.segments;
    return int(std::max<std::size_t>(curve.points.size(), 2) - 1);
}

double estimatedFaceCount(const Model& model) {
    double faces = 0.0;
    auto curveSegments = [&](const std::string& name) -> double {
        const CurveSpec* c = model.findCurve(name);
        return c ? double(curveSegmentCount(*c)) : 0.0;
    };
    for (const auto& s : model.surfaces) {
        // The larger of each opposite pair: a mismatch is refused later, but only after this.
        if (s.kind == SurfaceKind::Mesh) continue;  // as many as its file has: known once read
        if (s.kind == SurfaceKind::Coons)
            faces += 2.0 * std::max(curveSegments(s.boundary[0]), curveSegments(s.boundary[2])) *
                     std::max(curveSegments(s.boundary[1]), curveSegments(s.boundary[3]));
        else faces += 2.0 * double(s.segments[0]) * double(s.segments[1]);
    }
    return faces;
}

}  // namespace shellforge
