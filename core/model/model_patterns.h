#pragma once
// Copies, mirrors and arrays of model curves and surfaces, and deletion with what depends on
// an entity: the model edits behind the GUI's Copy/Move, Mirror, Linear array, Polar array and
// Delete. Everything here works on the plain Model (model.h) and writes ordinary entries, so a
// saved file replays headless to the same meshes.
//
// Exactness of a placed surface (the mesh of the placed spec against the original's mesh with
// every vertex mapped by the placement), kind by kind:
//   - line, arc, polyline, spline, bezier, nurbs curves; plane, nurbs and Coons surfaces;
//     cylinders; faceted surfaces (rigid placements only): the same vertices, mapped;
//   - cone, sphere and torus: the file format has no angle key for them, so their seam (u = 0)
//     is always at referenceDirection(axis) (geometry/surface.h). The placed surface is exactly
//     the mapped one; its mesh vertices are the mapped ones when the placement keeps the seam
//     (translations, rotations about the surface's axis by a multiple of 360 / segments[0],
//     anything that maps the reference meridian onto the new one), otherwise the same surface
//     meshed with the seam turned about its axis;
//   - frontal surfaces: the size field moves with the surface (point attractors move,
//     anisotropic directions turn, curve attractors name the placed curves), but an anisotropic
//     zone's box stays axis-aligned: it becomes the box around the mapped corners, exact when
//     the placement maps coordinate axes onto coordinate axes. The frontal mesher's front is not
//     placement-invariant, so the placed mesh is a mesh of the placed surface, not the mapped
//     mesh (translations excepted).
// Mirror: a reflection reverses S_u x S_v. Each kind is re-parameterised so that the mirrored
// surface's normal is the reflection of the original's: plane and nurbs swap u and v, a Coons
// patch reverses its loop, an arc's normal flips; cylinders, cones, spheres and tori keep their
// outward normal by construction (the cylinder's angle range is reflected). A faceted surface
// cannot be mirrored (its "transform" holds no reflection): refused.
#include <cstddef>
#include <string>
#include <vector>

#include "geometry/types.h"
#include "model/model.h"

namespace shellforge {

// x -> linear x + offset with `linear` orthogonal (det +1: a rigid motion, -1: a reflection).
struct Placement {
    Eigen::Matrix3d linear = Eigen::Matrix3d::Identity();
    Vec3 offset = Vec3::Zero();

    static Placement translation(const Vec3& step);
    // Rotation by angleDeg (right-handed) about the line through `point` along `axis`, then the
    // translation `then`. Throws GeometryError for a zero or non-finite axis or a non-finite
    // angle or point.
    static Placement rotation(const Vec3& point, const Vec3& axis, double angleDeg,
                              const Vec3& then = Vec3::Zero());
    // Reflection in the plane through `point` with normal `normal`. Throws GeometryError for a
    // zero or non-finite normal or a non-finite point.
    static Placement mirror(const Vec3& point, const Vec3& normal);

    Vec3 point(const Vec3& p) const { return linear * p + offset; }
    Vec3 vector(const Vec3& v) const { return linear * v; }
    // True for a reflection (det < 0): it reverses orientation. O(1).
    bool reflects() const { return linear.determinant() < 0.0; }
    // This placement followed by `next`.
    Placement then(const Placement& next) const {
        return {next.linear * linear, next.linear * offset + next.offset};
    }
    bool isIdentity() const { return linear == Eigen::Matrix3d::Identity() && offset.isZero(0.0); }
};

// The curve moved by `placement`, same name and segments. Points move; an arc's normal turns
// (and flips under a reflection, so the arc still runs from start to end the same way). O(points).
CurveSpec placedCurve(const CurveSpec& curve, const Placement& placement);
// The surface moved by `placement`, same name and curve references (see the file comment for
// what is exact, and for the re-parameterisation of a mirror). Throws ModelError
// (`surfaces.<name>: ...`) for a faceted surface under a reflection. O(control points).
SurfaceSpec placedSurface(const SurfaceSpec& surface, const Placement& placement);

// Curves and surfaces picked for a pattern or a deletion, by name.
struct EntitySet {
    std::vector<std::string> curves;
    std::vector<std::string> surfaces;
    bool empty() const { return curves.empty() && surfaces.empty(); }
};

// New model entries: curves before the surfaces that use them.
struct NewEntities {
    std::vector<CurveSpec> curves;
    std::vector<SurfaceSpec> surfaces;
};

// The first free name for a copy of `name`: a trailing "_<number>" is dropped, then base_2,
// base_3, ... skipping every name in `taken` (column -> column_2; column_2 -> column_3). O(k
// log n) for the k names tried.
std::string freshCopyName(const std::string& name, const std::vector<std::string>& taken);

// One copy of `set` per placement, as new entries with fresh names (freshCopyName against the
// model's curves, respectively the model's surfaces and Boolean results, and the copies made
// before). A surface's curves (curvesUsedBy: Coons sides, trims, curve attractors) are copied
// with it, once per placement even when shared or also picked, and the copy refers to the
// copied curves. Throws ModelError for a name that is no curve / no surface of the model, for
// a Boolean's result (it has no spec: copy the Boolean's inputs), and for what placedSurface
// refuses. O(entities x placements).
NewEntities placedCopies(const Model& model, const EntitySet& set,
                         const std::vector<Placement>& placements);

// The model with the entities of `set` (and the curves the picked surfaces use) replaced by
// their placed versions, names kept: Move. A curve a picked surface shares with another
// surface moves too, so that surface follows it. Operations, supports and loads keep their points
// (a remove_region near a point that moved away picks the region nearest to it then).
// Throws as placedCopies.
Model movedEntities(const Model& model, const EntitySet& set, const Placement& placement);

// The placements of the patterns, one per NEW copy (the original is member 0):
//   linear: count members along `step`: count - 1 placements k step, k = 1..count-1;
//   polar: count members about the axis through `point` along `axis`, spread evenly over
//     totalDeg: step totalDeg / count for a full turn (|totalDeg| = 360), else
//     totalDeg / (count - 1) so that the last member lands at totalDeg.
// Throw GeometryError for count < 2 (nothing to make), a zero step, axis, or angle, or
// non-finite input. O(count).
std::vector<Placement> linearArray(int count, const Vec3& step);
std::vector<Placement> polarArray(int count, const Vec3& point, const Vec3& axis,
                                  double totalDeg = 360.0);

// Something that names a removed curve or surface and goes with it.
struct Dependent {
    enum class Kind { Surface, Operation, Support, Load, Export };
    Kind kind = Kind::Surface;
    std::string name;           // Surface: its name
    std::size_t index = 0;      // Operation, Support, Export: index; Load: index in its case
    std::size_t caseIndex = 0;  // Load: the index of its case
    // As the model file names it: "surfaces.deck", "operations[2] intersect column/pontoon",
    // "analysis.supports[0]", "analysis.cases[0].loads[1] (LOAD1, pressure)", "export[0] hull.stl".
    std::string label;
    bool operator==(const Dependent&) const = default;
};

// What goes when the entities of `roots` are deleted, transitively and each once: surfaces
// using a removed curve (Coons sides, trims, curve attractors), operations naming a removed
// surface (a removed Boolean's result counts as removed), supports and loads on one, exports
// listing one (the export stays with the other surfaces it lists; it goes when it lists no
// other). Deleting a Boolean's result removes the Boolean. In model order: surfaces, then
// operations, supports, loads, exports. The roots themselves are not listed. Throws ModelError
// for a root that is no curve / no surface of the model. O(passes x model size); passes are
// at most the number of Booleans + 2.
std::vector<Dependent> dependents(const Model& model, const EntitySet& roots);
// The model without `roots` and dependents(model, roots): a load case left without loads
// goes, an empty analysis section goes. The result reads back with the model reader (the
// tests check it). Throws as dependents.
Model withoutEntities(const Model& model, const EntitySet& roots);

}  // namespace shellforge
