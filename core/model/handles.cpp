#include "model/handles.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>
#include <variant>

#include "geometry/surface.h"

namespace shellforge {

const char* handleKindName(HandleKind kind) {
    switch (kind) {
        case HandleKind::LineEnd: return "line end";
        case HandleKind::ArcStart: return "arc start";
        case HandleKind::ArcEnd: return "arc end";
        case HandleKind::ArcCenter: return "arc centre";
        case HandleKind::PolylinePoint: return "polyline point";
        case HandleKind::SplinePoint: return "spline point";
        case HandleKind::BezierControl: return "Bezier control point";
        case HandleKind::NurbsControl: return "NURBS control point";
        case HandleKind::Origin: return "origin";
        case HandleKind::UEnd: return "u edge end";
        case HandleKind::VEnd: return "v edge end";
        case HandleKind::Center: return "centre";
        case HandleKind::AxisEnd: return "axis end";
        case HandleKind::RadiusPoint: return "radius";
        case HandleKind::TopRadiusPoint: return "top radius";
        case HandleKind::MinorRadiusPoint: return "minor radius";
        case HandleKind::SurfaceControl: return "control point";
        case HandleKind::Placement: return "placement";
        case HandleKind::AttractorPoint: return "attractor";
        case HandleKind::ZoneBoxMin: return "zone box corner 1";
        case HandleKind::ZoneBoxMax: return "zone box corner 2";
    }
    return "handle";
}

bool hasCurvePointField(CurveKind kind, const std::string& key) {
    switch (kind) {
        case CurveKind::Line:
        case CurveKind::Polyline:
        case CurveKind::Spline: return key == "points";
        case CurveKind::Bezier:
        case CurveKind::Nurbs: return key == "control";
        case CurveKind::Arc: return key == "start" || key == "end" || key == "center" || key == "normal";
    }
    return false;
}

void setCurvePointField(CurveSpec& c, const std::string& key, int index, const Vec3& p) {
    if (key == "points")
        c.points.at(std::size_t(index)) = p;
    else if (key == "control")
        c.control.at(std::size_t(index)) = p;
    else if (key == "start")
        c.start = p;
    else if (key == "end")
        c.end = p;
    else if (key == "center")
        c.center = p;
    else if (key == "normal")
        c.normal = p;
}

namespace {

Vec3 unitOr(const Vec3& v, const Vec3& fallback) {
    const double n = v.norm();
    return n > 0.0 && std::isfinite(n) ? Vec3(v / n) : fallback;
}

// --- curve ends and arc constraints -------------------------------------------------------

// A NURBS curve passes through its first and last control points when its end knots have
// multiplicity degree + 1.
bool nurbsClamped(const CurveSpec& c) {
    const std::size_t p = std::size_t(std::max(c.degree, 0));
    if (c.knots.size() < 2 * (p + 1)) return false;
    for (std::size_t i = 1; i <= p; ++i)
        if (c.knots[i] != c.knots[0] || c.knots[c.knots.size() - 1 - i] != c.knots.back())
            return false;
    return true;
}

// The field holding end `end` (0 = t 0, 1 = t 1) of a curve as a point of the model: (key,
// index), or key "" when no field holds it (an unclamped NURBS curve).
std::pair<std::string, int> endField(const CurveSpec& c, int end) {
    switch (c.kind) {
        case CurveKind::Line:
        case CurveKind::Polyline:
        case CurveKind::Spline: return {"points", end == 0 ? 0 : int(c.points.size()) - 1};
        case CurveKind::Arc: return {end == 0 ? "start" : "end", 0};
        case CurveKind::Nurbs:
            if (!nurbsClamped(c)) return {"", 0};
            [[fallthrough]];
        case CurveKind::Bezier: return {"control", end == 0 ? 0 : int(c.control.size()) - 1};
    }
    return {"", 0};
}

std::optional<Vec3> curveEnd(const CurveSpec& c, int end) {
    const auto [key, index] = endField(c, end);
    if (key == "points" && index >= 0) return c.points[std::size_t(index)];
    if (key == "control" && index >= 0) return c.control[std::size_t(index)];
    if (key == "start") return c.start;
    if (key == "end") return c.end;
    return std::nullopt;
}

// Which end (0 or 1) the field (key, index) is, or -1.
int endAt(const CurveSpec& c, const std::string& key, int index) {
    for (int end = 0; end < 2; ++end) {
        const auto field = endField(c, end);
        if (field.first == key && field.second == index) return end;
    }
    return -1;
}

// The arc centre nearest to p that keeps it a valid arc: in the plane of the arc when a normal
// is given, and equidistant from start and end unless they coincide (a full circle).
Vec3 constrainArcCenter(const CurveSpec& c, Vec3 p, double tolerance) {
    if (c.normal) {
        const Vec3 n = unitOr(*c.normal, Vec3(0, 0, 1));
        p -= n * n.dot(p - c.start);
    }
    const Vec3 d = c.end - c.start;
    if (d.norm() > tolerance) {
        const Vec3 dn = d.normalized();
        p -= dn * dn.dot(p - 0.5 * (c.start + c.end));
    }
    return p;
}

// Moves an arc's start (end 0) or end (end 1) to p (into the arc's plane when it has a
// normal); the other end stays and the centre moves onto the two ends' bisector, so the arc
// stays circular. A full circle (start = end) moves both ends.
void moveArcEnd(CurveSpec& c, int end, Vec3 p, double tolerance) {
    if (c.normal) {
        const Vec3 n = unitOr(*c.normal, Vec3(0, 0, 1));
        p -= n * n.dot(p - c.center);
    }
    if ((c.start - c.end).norm() <= tolerance) {
        c.start = c.end = p;
        return;
    }
    (end == 0 ? c.start : c.end) = p;
    c.center = constrainArcCenter(c, c.center, tolerance);
}

void moveCurveEnd(CurveSpec& c, int end, const Vec3& p, double tolerance) {
    if (c.kind == CurveKind::Arc) {
        moveArcEnd(c, end, p, tolerance);
        return;
    }
    const auto [key, index] = endField(c, end);
    if (!key.empty()) setCurvePointField(c, key, index, p);
}

// --- curve handles ------------------------------------------------------------------------

// The ends of curves (the handle's own other end included) that meet a curve end at
// `position`, with their specs as they are now: they move with it by the same displacement.
struct JoinedEnds {
    CurveSpec original;
    std::vector<std::pair<int, Vec3>> ends;  // end, its position now
};

std::vector<JoinedEnds> endsMeeting(const Model& model, const CurveSpec& curve, int ownEnd,
                                    const Vec3& position, double tolerance) {
    std::vector<JoinedEnds> joined;
    for (const auto& other : model.curves) {
        JoinedEnds j{other, {}};
        for (int end = 0; end < 2; ++end) {
            if (other.name == curve.name && end == ownEnd) continue;
            const auto p = curveEnd(other, end);
            if (p && (*p - position).norm() <= tolerance) j.ends.emplace_back(end, *p);
        }
        if (!j.ends.empty()) joined.push_back(std::move(j));
    }
    return joined;
}

// `original` with its point (key, index) at p, kept a valid arc for an arc.
CurveSpec withPointAt(const CurveSpec& original, const std::string& key, int index, const Vec3& p,
                      double tolerance) {
    CurveSpec c = original;
    if (c.kind == CurveKind::Arc && key == "center")
        c.center = constrainArcCenter(c, p, tolerance);
    else if (c.kind == CurveKind::Arc)
        moveArcEnd(c, key == "start" ? 0 : 1, p, tolerance);
    else
        setCurvePointField(c, key, index, p);
    return c;
}

using ReplaceCurve = std::function<void(const CurveSpec&)>;

Handle curveHandle(const Model& model, const CurveSpec& curve, HandleKind kind, const std::string& key,
                   int index, const Vec3& position, double tol, const ReplaceCurve& replace) {
    Handle h{HandleEntity::Curve, curve.name, kind, key, index, -1, position, {}};
    const int ownEnd = endAt(curve, key, index);
    std::vector<JoinedEnds> joined;
    if (ownEnd >= 0) joined = endsMeeting(model, curve, ownEnd, position, tol);
    h.apply = [replace, original = curve, key, index, position, joined, tol](const Vec3& p) {
        if (p == position) {
            // Exactly back: the specs as they were, not a recomputation of them.
            replace(original);
            for (const auto& j : joined) replace(j.original);
            return;
        }
        const Vec3 delta = p - position;
        CurveSpec c = withPointAt(original, key, index, p, tol);
        for (const auto& j : joined) {
            if (j.original.name != c.name) continue;
            for (const auto& [end, at] : j.ends) moveCurveEnd(c, end, at + delta, tol);
        }
        replace(c);
        for (const auto& j : joined) {
            if (j.original.name == c.name) continue;
            CurveSpec other = j.original;
            for (const auto& [end, at] : j.ends) moveCurveEnd(other, end, at + delta, tol);
            replace(other);
        }
    };
    return h;
}

void appendCurveHandles(const Model& model, const CurveSpec& curve, double tol, const ReplaceCurve& replace,
                        std::vector<Handle>& out) {
    auto add = [&](HandleKind kind, const std::string& key, int index, const Vec3& position) {
        out.push_back(curveHandle(model, curve, kind, key, index, position, tol, replace));
    };
    auto addAll = [&](HandleKind kind, const std::string& key, const std::vector<Vec3>& points) {
        for (int i = 0; i < int(points.size()); ++i) add(kind, key, i, points[std::size_t(i)]);
    };
    switch (curve.kind) {
        case CurveKind::Line: addAll(HandleKind::LineEnd, "points", curve.points); break;
        case CurveKind::Arc:
            add(HandleKind::ArcStart, "start", 0, curve.start);
            add(HandleKind::ArcEnd, "end", 0, curve.end);
            add(HandleKind::ArcCenter, "center", 0, curve.center);
            break;
        case CurveKind::Polyline: addAll(HandleKind::PolylinePoint, "points", curve.points); break;
        case CurveKind::Spline: addAll(HandleKind::SplinePoint, "points", curve.points); break;
        case CurveKind::Bezier: addAll(HandleKind::BezierControl, "control", curve.control); break;
        case CurveKind::Nurbs: addAll(HandleKind::NurbsControl, "control", curve.control); break;
    }
}

// --- size field handles -------------------------------------------------------------------

// edit(size, p) turns the original size field into the one with the handle at p.
using SizeEdit = std::function<void(SizeFieldSpec&, const Vec3&)>;
using AddSizeHandle = std::function<void(HandleKind, const std::string&, int, const Vec3&, SizeEdit)>;

// The point attractors and the corners of the zones' boxes. A corner is clamped to its side of
// the other one (see Handle): the reader's box[0] <= box[1], whatever the drag.
void addSizeFieldHandles(const SizeFieldSpec& size, const AddSizeHandle& add) {
    for (std::size_t i = 0; i < size.points.size(); ++i)
        add(HandleKind::AttractorPoint, "attractors", int(i), size.points[i].point,
            [i](SizeFieldSpec& f, const Vec3& p) { f.points[i].point = p; });
    for (std::size_t i = 0; i < size.anisotropic.size(); ++i) {
        const auto& region = size.anisotropic[i].region;
        if (!region) continue;
        add(HandleKind::ZoneBoxMin, "anisotropic", int(i), region->min, [i](SizeFieldSpec& f, const Vec3& p) {
            Box3& box = *f.anisotropic[i].region;
            box.min = p.cwiseMin(box.max);
        });
        add(HandleKind::ZoneBoxMax, "anisotropic", int(i), region->max, [i](SizeFieldSpec& f, const Vec3& p) {
            Box3& box = *f.anisotropic[i].region;
            box.max = p.cwiseMax(box.min);
        });
    }
}

// --- surface handles ----------------------------------------------------------------------

// Where a revolved surface has u = 0 (its first angle for a partial cylinder), as a unit vector.
Vec3 startDirection(const SurfaceSpec& s) {
    const Vec3 axis = unitOr(s.axis, Vec3(0, 0, 1));
    Vec3 ref = referenceDirection(axis);
    if (s.kind == SurfaceKind::Cylinder && s.anglesDeg) {
        const double a = (*s.anglesDeg)[0] * 3.14159265358979323846 / 180.0;
        ref = ref * std::cos(a) + axis.cross(ref) * std::sin(a);
    }
    return ref;
}

double distanceFromAxis(const SurfaceSpec& s, const Vec3& p) {
    const Vec3 axis = unitOr(s.axis, Vec3(0, 0, 1));
    const Vec3 d = p - s.center;
    return (d - axis * axis.dot(d)).norm();
}

// Radii stay > 0 so the model can always be saved and read back; a radius below the tolerance
// is refused by evaluation with a message instead.
constexpr double kMinRadius = 1e-12;

// edit(spec, p) turns the original spec into the one with the handle at p.
using SurfaceEdit = std::function<void(SurfaceSpec&, const Vec3&)>;
using AddSurfaceHandle = std::function<void(HandleKind, const std::string&, int, const Vec3&, SurfaceEdit)>;

void addPlaneHandles(const SurfaceSpec& surface, const AddSurfaceHandle& add) {
    add(HandleKind::Origin, "origin", 0, surface.origin, [](SurfaceSpec& s, const Vec3& p) { s.origin = p; });
    add(HandleKind::UEnd, "u", 0, surface.origin + surface.u, [](SurfaceSpec& s, const Vec3& p) { s.u = p - s.origin; });
    add(HandleKind::VEnd, "v", 0, surface.origin + surface.v, [](SurfaceSpec& s, const Vec3& p) { s.v = p - s.origin; });
}

void addNurbsHandles(const SurfaceSpec& surface, const AddSurfaceHandle& add) {
    for (std::size_t i = 0; i < surface.control.size(); ++i) {
        const auto& row = surface.control[i];
        for (std::size_t j = 0; j < row.size(); ++j)
            add(HandleKind::SurfaceControl, "control", int(i * row.size() + j), row[j],
                [i, j](SurfaceSpec& s, const Vec3& p) { s.control[i][j] = p; });
    }
}

// The radius points of a revolved surface, on its u = 0 line.
void addRadiusHandles(const SurfaceSpec& surface, const AddSurfaceHandle& add) {
    const Vec3 axis = unitOr(surface.axis, Vec3(0, 0, 1));
    const Vec3 ref = startDirection(surface);
    switch (surface.kind) {
        case SurfaceKind::Cylinder:
            add(HandleKind::RadiusPoint, "radius", 0, surface.center + surface.radius * ref,
                [](SurfaceSpec& s, const Vec3& p) { s.radius = std::max(distanceFromAxis(s, p), kMinRadius); });
            break;
        case SurfaceKind::Sphere:
            add(HandleKind::RadiusPoint, "radius", 0, surface.center + surface.radius * ref,
                [](SurfaceSpec& s, const Vec3& p) { s.radius = std::max((p - s.center).norm(), kMinRadius); });
            break;
        case SurfaceKind::Cone:
            // One of the two radii may be 0 (an apex), not both.
            add(HandleKind::RadiusPoint, "radius", 0, surface.center + surface.coneRadius[0] * ref,
                [](SurfaceSpec& s, const Vec3& p) {
                    const double r = distanceFromAxis(s, p);
                    s.coneRadius[0] = s.coneRadius[1] > 0.0 ? r : std::max(r, kMinRadius);
                });
            add(HandleKind::TopRadiusPoint, "radius", 1,
                surface.center + surface.height * axis + surface.coneRadius[1] * ref,
                [](SurfaceSpec& s, const Vec3& p) {
                    const double r = distanceFromAxis(s, p);
                    s.coneRadius[1] = s.coneRadius[0] > 0.0 ? r : std::max(r, kMinRadius);
                });
            break;
        case SurfaceKind::Torus:
            add(HandleKind::RadiusPoint, "major_radius", 0, surface.center + surface.majorRadius * ref,
                [](SurfaceSpec& s, const Vec3& p) { s.majorRadius = std::max(distanceFromAxis(s, p), kMinRadius); });
            add(HandleKind::MinorRadiusPoint, "minor_radius", 0,
                surface.center + (surface.majorRadius + surface.minorRadius) * ref,
                [](SurfaceSpec& s, const Vec3& p) {
                    // Distance to the tube's centre circle, on the side facing p.
                    const Vec3 a = unitOr(s.axis, Vec3(0, 0, 1));
                    const Vec3 d = p - s.center;
                    const Vec3 radial = unitOr(d - a * a.dot(d), startDirection(s));
                    const Vec3 ring = s.center + s.majorRadius * radial;
                    s.minorRadius = std::max((p - ring).norm(), kMinRadius);
                });
            break;
        case SurfaceKind::Coons:
        case SurfaceKind::Plane:
        case SurfaceKind::Nurbs:
        case SurfaceKind::Mesh: break;
    }
}

// Centre, axis end and radius points of a cylinder, cone, sphere or torus.
void addRevolvedHandles(const SurfaceSpec& surface, const AddSurfaceHandle& add) {
    add(HandleKind::Center, "center", 0, surface.center, [](SurfaceSpec& s, const Vec3& p) { s.center = p; });
    const bool hasHeight = surface.kind == SurfaceKind::Cylinder || surface.kind == SurfaceKind::Cone;
    // The axis end of a sphere or torus sits at one radius: it sets the direction only.
    const double axisLength = hasHeight                                ? surface.height
                              : surface.kind == SurfaceKind::Sphere ? surface.radius
                                                                       : surface.majorRadius;
    add(HandleKind::AxisEnd, "axis", 0, surface.center + axisLength * unitOr(surface.axis, Vec3(0, 0, 1)),
        [hasHeight](SurfaceSpec& s, const Vec3& p) {
            const Vec3 d = p - s.center;
            const double length = d.norm();
            if (!(length > 0.0) || !std::isfinite(length)) return;
            s.axis = d / length;
            if (hasHeight) s.height = length;
        });
    addRadiusHandles(surface, add);
}

void appendSurfaceHandles(const SurfaceSpec& surface, const std::function<void(const SurfaceSpec&)>& replace,
                          std::vector<Handle>& out) {
    const AddSurfaceHandle add = [&](HandleKind kind, const std::string& key, int index, const Vec3& position,
                                     SurfaceEdit edit) {
        Handle h{HandleEntity::Surface, surface.name, kind, key, index, -1, position, {}};
        h.apply = [replace, original = surface, position, edit = std::move(edit)](const Vec3& p) {
            SurfaceSpec s = original;
            if (p != position) edit(s, p);
            replace(s);
        };
        out.push_back(std::move(h));
    };
    switch (surface.kind) {
        case SurfaceKind::Coons: break;  // its curves' handles move it
        case SurfaceKind::Plane: addPlaneHandles(surface, add); break;
        case SurfaceKind::Nurbs: addNurbsHandles(surface, add); break;
        case SurfaceKind::Mesh:
            // The file's origin, where the translation puts it: dragging it moves the facets.
            add(HandleKind::Placement, "transform", 0, surface.transform ? surface.transform->translate : Vec3::Zero(),
                [](SurfaceSpec& s, const Vec3& p) { s.meshTransform().translate = p; });
            break;
        case SurfaceKind::Cylinder:
        case SurfaceKind::Cone:
        case SurfaceKind::Sphere:
        case SurfaceKind::Torus: addRevolvedHandles(surface, add); break;
    }
    // The size field's handles: dragging one moves where the mesh is fine or stretched.
    if (surface.mesh.type == MesherKind::Frontal)
        addSizeFieldHandles(surface.mesh.size, [&](HandleKind kind, const std::string& key, int index,
                                                   const Vec3& position, SizeEdit edit) {
            add(kind, key, index, position,
                [edit = std::move(edit)](SurfaceSpec& s, const Vec3& p) { edit(s.mesh.size, p); });
        });
}

// --- operation handles --------------------------------------------------------------------

// The size fields of the remesh operations.
void appendOperationHandles(const Model& model, const ReplaceRemeshSize& replace, std::vector<Handle>& out) {
    for (std::size_t k = 0; k < model.operations.size(); ++k) {
        const auto* remesh = std::get_if<RemeshSpec>(&model.operations[k]);
        if (!remesh) continue;
        addSizeFieldHandles(remesh->size, [&](HandleKind kind, const std::string& key, int index,
                                              const Vec3& position, SizeEdit edit) {
            Handle h{HandleEntity::Operation, remesh->surface, kind, key, index, int(k), position, {}};
            h.apply = [replace, k, original = remesh->size, position, edit = std::move(edit)](const Vec3& p) {
                SizeFieldSpec size = original;
                if (p != position) edit(size, p);
                replace(k, size);
            };
            out.push_back(std::move(h));
        });
    }
}

}  // namespace

std::vector<Handle> modelHandles(const Model& model, double tolerance,
                                 const std::function<void(const CurveSpec&)>& replaceCurve,
                                 const std::function<void(const SurfaceSpec&)>& replaceSurface,
                                 const ReplaceRemeshSize& replaceRemeshSize) {
    std::vector<Handle> out;
    for (const auto& curve : model.curves) appendCurveHandles(model, curve, tolerance, replaceCurve, out);
    for (const auto& surface : model.surfaces) appendSurfaceHandles(surface, replaceSurface, out);
    if (replaceRemeshSize) appendOperationHandles(model, replaceRemeshSize, out);
    return out;
}

}  // namespace shellforge
