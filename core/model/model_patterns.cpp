// Copies, mirrors, arrays and deletion with dependents (model_patterns.h).
#include "model/model_patterns.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <set>

#include "geometry/format.h"
#include "geometry/surface.h"

namespace shellforge {

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

void checkFinite(const Vec3& v, const std::string& what) {
    if (!v.allFinite()) throw GeometryError(what + " must be finite, got " + formatPoint(v, 6));
}

// Direction vectors carry no length scale: only an exact zero is refused (as the surfaces do).
Vec3 unitDirection(const Vec3& v, const std::string& what) {
    checkFinite(v, what);
    if (!(v.norm() > 0.0)) throw GeometryError(what + " must not be the zero vector");
    return v.normalized();
}

// Cylinder angle range [lo, lo + sweep] whose difference, as the reader computes it, does not
// exceed the sweep (a full turn must stay <= 360 exactly).
std::array<double, 2> angleRange(double lo, double sweep) {
    double hi = lo + sweep;
    while (hi - lo > sweep) hi = std::nextafter(hi, -std::numeric_limits<double>::infinity());
    return {lo, hi};
}

// Where the placed cylinder's angle range starts and how it runs: the reference meridian of
// the original, mapped, lies at angle phi in the placed surface's frame; a reflection also
// reverses the sense of the angle (R radial(t) = radial'(phi - t)).
void placeCylinderAngles(SurfaceSpec& s, const Vec3& oldAxis, const Placement& p) {
    const Vec3 e1 = referenceDirection(oldAxis);
    const Vec3 a = s.axis.normalized();
    const Vec3 f1 = referenceDirection(a);
    const Vec3 f2 = a.cross(f1);
    const Vec3 mapped = p.vector(e1);
    const double phiDeg = std::atan2(mapped.dot(f2), mapped.dot(f1)) / kDegree;
    const std::array<double, 2> old = s.anglesDeg.value_or(std::array<double, 2>{0.0, 360.0});
    const double sweep = old[1] - old[0];
    if (!p.reflects()) {
        if (phiDeg == 0.0) return;  // the seam stays: keep the spec as it was
        s.anglesDeg = angleRange(old[0] + phiDeg, sweep);
    } else {
        s.anglesDeg = angleRange(phiDeg - old[1], sweep);
    }
}

MeshTransform placedMeshTransform(const SurfaceSpec& s, const Placement& p) {
    if (p.reflects())
        throw ModelError(
            "surfaces." + s.name +
            ": a faceted surface cannot be mirrored: its \"transform\" holds a scale, a "
            "rotation and a translation, no reflection (mirror the file " +
            s.file + " itself and import it again)");
    const MeshTransform old = s.transform.value_or(MeshTransform{});
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    if (old.rotateDeg != 0.0)
        rotation = Eigen::AngleAxisd(old.rotateDeg * kDegree, old.rotateAxis.normalized())
                       .toRotationMatrix();
    // p(T(x)) = L R s x + L (c - R c + t) + o: the same scale, rotation L R about the origin.
    const Eigen::Matrix3d composed = p.linear * rotation;
    const Eigen::AngleAxisd angleAxis(composed);
    MeshTransform t;
    t.scale = old.scale;
    t.translate =
        p.linear * (old.rotateCenter - rotation * old.rotateCenter + old.translate) + p.offset;
    t.rotateCenter = Vec3::Zero();
    t.rotateDeg = angleAxis.angle() / kDegree;
    t.rotateAxis = t.rotateDeg == 0.0 ? Vec3(0, 0, 1) : Vec3(angleAxis.axis());
    return t;
}

Box3 placedBox(const Box3& box, const Placement& p) {
    Box3 out{Vec3::Constant(std::numeric_limits<double>::infinity()),
             Vec3::Constant(-std::numeric_limits<double>::infinity())};
    for (int corner = 0; corner < 8; ++corner) {
        const Vec3 c((corner & 1) ? box.max.x() : box.min.x(),
                     (corner & 2) ? box.max.y() : box.min.y(),
                     (corner & 4) ? box.max.z() : box.min.z());
        const Vec3 q = p.point(c);
        out.min = out.min.cwiseMin(q);
        out.max = out.max.cwiseMax(q);
    }
    return out;
}

void placeSizeField(SizeFieldSpec& size, const Placement& p) {
    for (auto& a : size.points) a.point = p.point(a.point);
    for (auto& z : size.anisotropic) {
        z.direction = p.vector(z.direction);
        if (z.region) z.region = placedBox(*z.region, p);
    }
}

// The base of a copy's name: "column_3" -> "column".
std::string copyBase(const std::string& name) {
    const auto underscore = name.find_last_of('_');
    if (underscore == std::string::npos || underscore == 0 || underscore + 1 == name.size())
        return name;
    if (!std::all_of(name.begin() + std::ptrdiff_t(underscore) + 1, name.end(),
                     [](char c) { return c >= '0' && c <= '9'; }))
        return name;
    return name.substr(0, underscore);
}

void renameCurves(SurfaceSpec& s, const std::map<std::string, std::string>& names) {
    auto rename = [&](std::string& n) {
        if (auto it = names.find(n); it != names.end()) n = it->second;
    };
    if (s.kind == SurfaceKind::Coons)
        for (auto& b : s.boundary) rename(b);
    if (s.trim) {
        for (auto& c : s.trim->outer) rename(c);
        for (auto& hole : s.trim->holes)
            for (auto& c : hole) rename(c);
        for (auto& c : s.trim->cracks) rename(c);
    }
    for (auto& a : s.mesh.size.curves) rename(a.curve);
}

// The picked curves plus the curves the picked surfaces use, each once, in model order.
std::vector<const CurveSpec*> curvesToPlace(const Model& model, const EntitySet& set,
                                            std::vector<const SurfaceSpec*>& surfaces) {
    std::set<std::string> curveNames;
    for (const auto& name : set.curves) {
        if (!model.findCurve(name)) throw ModelError("curves." + name + ": no such curve");
        curveNames.insert(name);
    }
    std::set<std::string> surfaceNames;
    for (const auto& name : set.surfaces) {
        const SurfaceSpec* s = model.findSurface(name);
        if (!s) {
            if (const auto op = booleanProducing(model, name))
                throw ModelError("surfaces." + name + ": is the result of operations[" +
                                 std::to_string(*op) +
                                 "] (a Boolean) and has no definition to copy: copy the Boolean's "
                                 "surfaces instead");
            throw ModelError("surfaces." + name + ": no such surface");
        }
        surfaceNames.insert(name);
        for (const auto& c : curvesUsedBy(*s)) curveNames.insert(c);
    }
    std::vector<const CurveSpec*> curves;
    for (const auto& c : model.curves)
        if (curveNames.count(c.name)) curves.push_back(&c);
    for (const auto& s : model.surfaces)
        if (surfaceNames.count(s.name)) surfaces.push_back(&s);
    return curves;
}

std::string operationLabel(const OperationSpec& op, std::size_t index) {
    std::string label =
        "operations[" + std::to_string(index) + "] " + std::string(operationName(op));
    std::vector<std::string> names = involvedSurfaces(op);
    if (const auto* b = std::get_if<BooleanSpec>(&op)) names = {b->surfaces[0], b->surfaces[1]};
    std::string joined;
    for (const auto& n : names) (joined += joined.empty() ? "" : "/") += n;
    label += " " + joined;
    if (const auto* b = std::get_if<BooleanSpec>(&op)) label += " -> " + b->result;
    return label;
}

void checkRoots(const Model& model, const EntitySet& roots) {
    for (const auto& c : roots.curves)
        if (!model.findCurve(c)) throw ModelError("curves." + c + ": no such curve");
    for (const auto& s : roots.surfaces)
        if (!modelHasSurface(model, s)) throw ModelError("surfaces." + s + ": no such surface");
}

// The closure of dependents(): names of removed curves and surfaces and indices of removed
// operations.
struct Removal {
    std::set<std::string> curves, surfaces;
    std::set<std::size_t> operations;
};

Removal closure(const Model& model, const EntitySet& roots) {
    checkRoots(model, roots);
    Removal r;
    r.curves.insert(roots.curves.begin(), roots.curves.end());
    r.surfaces.insert(roots.surfaces.begin(), roots.surfaces.end());
    bool changed = true;
    while (changed) {
        changed = false;
        for (const auto& s : model.surfaces) {
            if (r.surfaces.count(s.name)) continue;
            const auto used = curvesUsedBy(s);
            if (std::any_of(used.begin(), used.end(),
                            [&](const std::string& c) { return r.curves.count(c) > 0; })) {
                r.surfaces.insert(s.name);
                changed = true;
            }
        }
        for (std::size_t i = 0; i < model.operations.size(); ++i) {
            if (r.operations.count(i)) continue;
            const auto names = involvedSurfaces(model.operations[i]);
            if (std::any_of(names.begin(), names.end(),
                            [&](const std::string& n) { return r.surfaces.count(n) > 0; })) {
                r.operations.insert(i);
                // A Boolean's result goes with it, and so does everything naming that result.
                if (const auto* b = std::get_if<BooleanSpec>(&model.operations[i]))
                    r.surfaces.insert(b->result);
                changed = true;
            }
        }
    }
    return r;
}

bool exportGoes(const ExportSpec& e, const std::set<std::string>& removed) {
    return std::all_of(e.surfaces.begin(), e.surfaces.end(),
                       [&](const std::string& n) { return removed.count(n) > 0; });
}

}  // namespace

Placement Placement::translation(const Vec3& step) {
    checkFinite(step, "translation");
    return {Eigen::Matrix3d::Identity(), step};
}

Placement Placement::rotation(const Vec3& point, const Vec3& axis, double angleDeg,
                              const Vec3& then) {
    checkFinite(point, "rotation centre");
    checkFinite(then, "translation");
    const Vec3 a = unitDirection(axis, "rotation axis");
    if (!std::isfinite(angleDeg))
        throw GeometryError("rotation angle must be finite, got " + formatNumber(angleDeg, 6));
    Placement p;
    p.linear = Eigen::AngleAxisd(angleDeg * kDegree, a).toRotationMatrix();
    p.offset = point - p.linear * point + then;
    return p;
}

Placement Placement::mirror(const Vec3& point, const Vec3& normal) {
    checkFinite(point, "mirror plane point");
    const Vec3 n = unitDirection(normal, "mirror plane normal");
    Placement p;
    p.linear = Eigen::Matrix3d::Identity() - 2.0 * n * n.transpose();
    p.offset = 2.0 * n.dot(point) * n;
    return p;
}

CurveSpec placedCurve(const CurveSpec& curve, const Placement& p) {
    CurveSpec c = curve;
    for (auto& q : c.points) q = p.point(q);
    for (auto& q : c.control) q = p.point(q);
    c.center = p.point(c.center);
    c.start = p.point(c.start);
    c.end = p.point(c.end);
    // The arc turns about its normal from start to end: under a reflection that sense flips,
    // so the normal flips too (it is a pseudo-vector).
    if (c.normal) c.normal = p.reflects() ? Vec3(-p.vector(*c.normal)) : p.vector(*c.normal);
    return c;
}

SurfaceSpec placedSurface(const SurfaceSpec& surface, const Placement& p) {
    SurfaceSpec s = surface;
    const bool mirror = p.reflects();
    switch (s.kind) {
        case SurfaceKind::Coons:
            // The curves are placed as curves; a reversed loop re-orients the patch.
            if (mirror) std::swap(s.boundary[1], s.boundary[3]);
            break;
        case SurfaceKind::Plane:
            s.origin = p.point(s.origin);
            s.u = p.vector(s.u);
            s.v = p.vector(s.v);
            if (mirror) {
                std::swap(s.u, s.v);
                std::swap(s.segments[0], s.segments[1]);
            }
            break;
        case SurfaceKind::Cylinder: {
            const Vec3 oldAxis = s.axis;
            s.center = p.point(s.center);
            s.axis = p.vector(s.axis);
            placeCylinderAngles(s, oldAxis, p);
            break;
        }
        case SurfaceKind::Cone:
        case SurfaceKind::Sphere:
        case SurfaceKind::Torus:
            s.center = p.point(s.center);
            s.axis = p.vector(s.axis);
            break;
        case SurfaceKind::Nurbs:
            for (auto& row : s.control)
                for (auto& q : row) q = p.point(q);
            if (mirror) {
                // Swapping u and v turns S_u x S_v back to the reflected normal.
                const auto transpose = [](const auto& grid) {
                    std::remove_cvref_t<decltype(grid)> t;
                    if (grid.empty()) return t;
                    t.assign(grid.front().size(), {});
                    for (auto& row : t) row.resize(grid.size());
                    for (std::size_t i = 0; i < grid.size(); ++i)
                        for (std::size_t j = 0; j < grid[i].size(); ++j) t[j][i] = grid[i][j];
                    return t;
                };
                s.control = transpose(s.control);
                s.weights = transpose(s.weights);
                std::swap(s.degree[0], s.degree[1]);
                std::swap(s.knotsU, s.knotsV);
                std::swap(s.segments[0], s.segments[1]);
            }
            break;
        case SurfaceKind::Mesh:
            s.transform = placedMeshTransform(s, p);
            break;
    }
    if (s.mesh.type == MesherKind::Frontal) placeSizeField(s.mesh.size, p);
    return s;
}

std::string freshCopyName(const std::string& name, const std::vector<std::string>& taken) {
    const std::set<std::string> used(taken.begin(), taken.end());
    const std::string base = copyBase(name);
    for (long k = 2;; ++k) {
        std::string candidate = base + "_" + std::to_string(k);
        if (!used.count(candidate)) return candidate;
    }
}

NewEntities placedCopies(const Model& model, const EntitySet& set,
                         const std::vector<Placement>& placements) {
    std::vector<const SurfaceSpec*> surfaces;
    const std::vector<const CurveSpec*> curves = curvesToPlace(model, set, surfaces);
    std::vector<std::string> curveNames, surfaceNames = allSurfaceNames(model);
    for (const auto& c : model.curves) curveNames.push_back(c.name);
    NewEntities out;
    for (const Placement& p : placements) {
        std::map<std::string, std::string> renamed;
        for (const CurveSpec* c : curves) {
            CurveSpec copy = placedCurve(*c, p);
            copy.name = freshCopyName(c->name, curveNames);
            curveNames.push_back(copy.name);
            renamed[c->name] = copy.name;
            out.curves.push_back(std::move(copy));
        }
        for (const SurfaceSpec* s : surfaces) {
            SurfaceSpec copy = placedSurface(*s, p);
            renameCurves(copy, renamed);
            copy.name = freshCopyName(s->name, surfaceNames);
            surfaceNames.push_back(copy.name);
            out.surfaces.push_back(std::move(copy));
        }
    }
    return out;
}

Model movedEntities(const Model& model, const EntitySet& set, const Placement& placement) {
    std::vector<const SurfaceSpec*> surfaces;
    const std::vector<const CurveSpec*> curves = curvesToPlace(model, set, surfaces);
    Model moved = model;
    for (const CurveSpec* c : curves)
        for (auto& m : moved.curves)
            if (m.name == c->name) m = placedCurve(*c, placement);
    for (const SurfaceSpec* s : surfaces)
        for (auto& m : moved.surfaces)
            if (m.name == s->name) m = placedSurface(*s, placement);
    return moved;
}

std::vector<Placement> linearArray(int count, const Vec3& step) {
    if (count < 2)
        throw GeometryError("linear array: count must be >= 2, got " + std::to_string(count));
    checkFinite(step, "linear array step");
    if (!(step.norm() > 0.0))
        throw GeometryError("linear array: the step must not be the zero vector");
    std::vector<Placement> out;
    for (int k = 1; k < count; ++k) out.push_back(Placement::translation(double(k) * step));
    return out;
}

std::vector<Placement> polarArray(int count, const Vec3& point, const Vec3& axis, double totalDeg) {
    if (count < 2)
        throw GeometryError("polar array: count must be >= 2, got " + std::to_string(count));
    if (!std::isfinite(totalDeg) || totalDeg == 0.0)
        throw GeometryError("polar array: the total angle must be finite and non-zero, got " +
                            formatNumber(totalDeg, 6));
    unitDirection(axis, "polar array axis");
    const bool fullTurn =
        std::abs(std::abs(totalDeg) - 360.0) <= 360.0 * std::numeric_limits<double>::epsilon() * 4;
    const double stepDeg = fullTurn ? totalDeg / count : totalDeg / (count - 1);
    std::vector<Placement> out;
    for (int k = 1; k < count; ++k) out.push_back(Placement::rotation(point, axis, k * stepDeg));
    return out;
}

std::vector<Dependent> dependents(const Model& model, const EntitySet& roots) {
    const Removal r = closure(model, roots);
    const std::set<std::string> rootSurfaces(roots.surfaces.begin(), roots.surfaces.end());
    std::vector<Dependent> out;
    for (const auto& s : model.surfaces)
        if (r.surfaces.count(s.name) && !rootSurfaces.count(s.name))
            out.push_back({Dependent::Kind::Surface, s.name, 0, 0, "surfaces." + s.name});
    for (std::size_t i : r.operations)
        out.push_back(
            {Dependent::Kind::Operation, {}, i, 0, operationLabel(model.operations[i], i)});
    if (model.analysis) {
        const AnalysisSpec& a = *model.analysis;
        for (std::size_t i = 0; i < a.supports.size(); ++i)
            if (!a.supports[i].onPlane && r.surfaces.count(a.supports[i].surface))
                out.push_back({Dependent::Kind::Support,
                               {},
                               i,
                               0,
                               "analysis.supports[" + std::to_string(i) + "]"});
        for (std::size_t c = 0; c < a.cases.size(); ++c)
            for (std::size_t i = 0; i < a.cases[c].loads.size(); ++i) {
                const LoadSpec& l = a.cases[c].loads[i];
                if (l.kind == LoadKind::Pressure && r.surfaces.count(l.surface))
                    out.push_back({Dependent::Kind::Load,
                                   {},
                                   i,
                                   c,
                                   "analysis.cases[" + std::to_string(c) + "].loads[" +
                                       std::to_string(i) + "] (" + a.cases[c].name +
                                       ", pressure on " + l.surface + ")"});
            }
    }
    for (std::size_t i = 0; i < model.exports.size(); ++i) {
        const ExportSpec& e = model.exports[i];
        if (std::none_of(e.surfaces.begin(), e.surfaces.end(),
                         [&](const std::string& n) { return r.surfaces.count(n) > 0; }))
            continue;
        const std::string label = "export[" + std::to_string(i) + "] " + e.path;
        out.push_back({Dependent::Kind::Export,
                       {},
                       i,
                       0,
                       exportGoes(e, r.surfaces)
                           ? label
                           : label + " (loses those surfaces, keeps the others)"});
    }
    return out;
}

Model withoutEntities(const Model& model, const EntitySet& roots) {
    const Removal r = closure(model, roots);
    Model m = model;
    std::erase_if(m.curves, [&](const CurveSpec& c) { return r.curves.count(c.name) > 0; });
    std::erase_if(m.surfaces, [&](const SurfaceSpec& s) { return r.surfaces.count(s.name) > 0; });
    m.operations.clear();
    for (std::size_t i = 0; i < model.operations.size(); ++i)
        if (!r.operations.count(i)) m.operations.push_back(model.operations[i]);
    if (m.analysis) {
        AnalysisSpec& a = *m.analysis;
        std::erase_if(a.supports, [&](const SupportSpec& s) {
            return !s.onPlane && r.surfaces.count(s.surface) > 0;
        });
        for (auto& c : a.cases)
            std::erase_if(c.loads, [&](const LoadSpec& l) {
                return l.kind == LoadKind::Pressure && r.surfaces.count(l.surface) > 0;
            });
        std::erase_if(a.cases, [](const LoadCaseSpec& c) { return c.loads.empty(); });
        if (a.empty()) m.analysis.reset();
    }
    std::vector<ExportSpec> exports;
    for (ExportSpec e : m.exports) {
        if (!e.surfaces.empty() && exportGoes(e, r.surfaces)) continue;
        std::erase_if(e.surfaces, [&](const std::string& n) { return r.surfaces.count(n) > 0; });
        exports.push_back(std::move(e));
    }
    m.exports = std::move(exports);
    return m;
}

}  // namespace shellforge
