#pragma once
// Handles: the draggable points of a model (curve points and ends, arc centres, the
// primitives' centres, axis ends and radius points, control points, the size fields' point
// attractors and zone box corners), each able to move its entity so that it sits at a new
// position. Plain model editing, no evaluation:
// EditableDocument hands them out with an apply() that edits the document.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "model/model.h"

namespace shellforge {

// What a handle edits: a curve, a surface (its spec, its mesh.size field included) or an
// operation (a remesh operation's size field).
enum class HandleEntity { Curve, Surface, Operation };

enum class HandleKind {
    LineEnd,           // line: points[0], points[1]
    ArcStart,          // arc: start (the centre follows so the arc stays circular)
    ArcEnd,            // arc: end
    ArcCenter,         // arc: center (kept equidistant from start and end)
    PolylinePoint,     // polyline: points[i]
    SplinePoint,       // spline: points[i]
    BezierControl,     // bezier: control[i]
    NurbsControl,      // nurbs curve: control[i]
    Origin,            // plane: origin (moves the plane)
    UEnd,              // plane: origin + u
    VEnd,              // plane: origin + v
    Center,            // cylinder, cone, sphere, torus: center (moves the surface)
    AxisEnd,           // cylinder, cone: center + height * axis; sphere, torus: axis direction
    RadiusPoint,       // cylinder, sphere: radius; cone: base radius; torus: major radius
    TopRadiusPoint,    // cone: top radius
    MinorRadiusPoint,  // torus: minor radius
    SurfaceControl,    // nurbs surface: control[i][j], index i * columns + j
    Placement,         // mesh: transform.translate (moves the faceted surface)
    AttractorPoint,    // size field (a frontal surface's mesh.size, a remesh operation's
                       // size): point attractor i's point (index i among the point
                       // attractors, which the file lists before the curve ones)
    ZoneBoxMin,        // size field: anisotropic zone i's region.box[0] (index i among all the
                       // zones, those without a box included; only zones with a box have handles)
    ZoneBoxMax,        // size field: anisotropic zone i's region.box[1]
};

// A short name for messages and the GUI ("line end", "arc centre", "radius", ...).
const char* handleKindName(HandleKind kind);

// A draggable point of the model. apply(p) edits the document so that the handle sits at p
// (or as near as its constraint allows: an arc centre stays equidistant from the arc's ends, a
// radius is the distance from the axis). It always starts from the entity as it was when the
// handle was made, so a drag applies positions one after another, and apply(position) restores
// the entity exactly. A zone box corner stays on its side of the other corner: the reader wants
// box[0] <= box[1] in x, y and z, so each coordinate of a dragged box[0] is clamped to at most
// box[1]'s (and of a dragged box[1] to at least box[0]'s); a corner dragged past the other
// flattens the box on that axis rather than swapping the corners (the handle keeps meaning the
// same corner during a drag). A handle at the end of a curve also moves the ends of the other curves
// that met it there (within the model tolerance), so Coons loops stay closed during a drag.
// The handle is valid until the document is edited other than through it.
struct Handle {
    HandleEntity entity = HandleEntity::Curve;
    std::string name;  // curve or surface name; for an operation, the surface it remeshes
    HandleKind kind = HandleKind::LineEnd;
    // field: points, start, end, center, control, origin, u, v, axis, radius..., attractors,
    // anisotropic
    std::string key;
    int index = 0;       // point index within the field (0 when the field is a single point)
    int operation = -1;  // HandleEntity::Operation: the operation's index in model.operations
    Vec3 position = Vec3::Zero();
    std::function<void(const Vec3&)> apply;
};

// Every handle of `model`, curves first (model order), then surfaces, then operations (the
// remesh operations' size fields, only when `replaceRemeshSize` is given). Each handle's
// apply() computes the new spec(s) from the ones the model had when this was called and passes
// each to `replaceCurve` / `replaceSurface` (the curves meeting a moved curve end too, with ends
// closer than `tolerance` taken as meeting) / `replaceRemeshSize` (the operation's index and
// its whole new size field). Never throws but through std::bad_alloc. Linear in the model's
// points, plus the curve ends compared with each other (quadratic in the number of curves).
using ReplaceRemeshSize = std::function<void(std::size_t, const SizeFieldSpec&)>;
std::vector<Handle> modelHandles(const Model& model, double tolerance,
                                 const std::function<void(const CurveSpec&)>& replaceCurve,
                                 const std::function<void(const SurfaceSpec&)>& replaceSurface,
                                 const ReplaceRemeshSize& replaceRemeshSize = {});

// Whether a curve of that kind has the point field `key` ("points", "control", "start", "end",
// "center", "normal"); setCurvePointField sets point `index` of it (at() bounds: throws
// std::out_of_range past the end).
bool hasCurvePointField(CurveKind kind, const std::string& key);
void setCurvePointField(CurveSpec& curve, const std::string& key, int index, const Vec3& p);

}  // namespace shellforge
