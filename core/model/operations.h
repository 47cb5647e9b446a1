#pragma once
// The operations a model runs after meshing: one spec type per operation, held in the
// OperationSpec variant, and the registry that names, reads, writes and checks them. The
// reader and the writer of model files, EditableDocument and the GUI all go through it, so an
// operation is parsed and validated in one place (operations.cpp) with one set of messages.
//
// Adding an operation, shown with the existing ones:
//   1. A spec here: a struct with `static constexpr std::string_view kName` (the "op" word of
//      the file), its fields, `involvedSurfaces()` (the surfaces it reads or changes: an edit
//      of one of them re-runs the operation, and EditableDocument caches these meshes after
//      it) and a defaulted operator==; then append it to OperationSpec.
//        IntersectSpec "intersect"        {surfaces, spacing, smooth}      -> both surfaces
//        RemoveRegionSpec "remove_region" {surface, near}                  -> surface
//        KeepRegionSpec "keep_region"     {surface, near}                  -> surface
//        SetAttributesSpec "set_attributes" {surface, near, attributes}    -> surface
//        ExtrudeSpec "extrude"            {surface, base, profile..., direction, edgeLength}
//        BooleanSpec "boolean"            {operation, surfaces, result}    -> all three
//        RemeshSpec "remesh"              {surface, near, size, passes}    -> surface
//   2. Its reader/writer entry in operations.cpp: `readSpec(std::type_identity<Spec>, ...)`,
//      which checks every key and value with the message a model file gets, and
//      `writeSpec(const Spec&, Json&)`, which writes what readSpec reads back to the same spec.
//   3. Its apply function in document.cpp: `apply(const Spec&, OperationRun&)`, which runs
//      it on the evaluation's meshes and throws on failure leaving them as they were.
//   4. If it has results to report: a field of OperationResult (document.h) and its entry in
//      report.cpp; otherwise the report lists it with its time only.
// Missing any of 2-3 is a compile error: the visits over OperationSpec (operations.cpp,
// document.cpp, the GUI's panels) call each alternative's own entry, with no fallback. The
// README ("Extending") says the same.
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "geometry/screen_camera.h"
#include "geometry/types.h"
#include "mesh/region_attributes.h"
#include "mesh/size_field.h"
#include "model/kinds.h"

namespace shellforge {

struct Model;

// Trims both surfaces along all their intersection curves.
struct IntersectSpec {
    static constexpr std::string_view kName = "intersect";
    std::array<std::string, 2> surfaces;  // two different surfaces
    std::optional<double> spacing;        // > 0, curve node spacing / local edge (default 1)
    std::optional<bool> smooth;           // default true

    std::vector<std::string> involvedSurfaces() const { return {surfaces[0], surfaces[1]}; }
    bool operator==(const IntersectSpec&) const = default;
};

// Removes the region holding the face nearest to `near` from exports and kept faces.
struct RemoveRegionSpec {
    static constexpr std::string_view kName = "remove_region";
    std::string surface;
    Vec3 near = Vec3::Zero();

    std::vector<std::string> involvedSurfaces() const { return {surface}; }
    bool operator==(const RemoveRegionSpec&) const = default;
};

// Keeps only the region holding the face nearest to `near`: every other region of the surface
// is removed (the complement of remove_region, for picking one piece after a cut).
struct KeepRegionSpec {
    static constexpr std::string_view kName = "keep_region";
    std::string surface;
    Vec3 near = Vec3::Zero();

    std::vector<std::string> involvedSurfaces() const { return {surface}; }
    bool operator==(const KeepRegionSpec&) const = default;
};

// Sets material and/or thickness on the region holding the face nearest to `near`.
struct SetAttributesSpec {
    static constexpr std::string_view kName = "set_attributes";
    std::string surface;
    Vec3 near = Vec3::Zero();
    RegionAttributes attributes;  // at least one of material, thickness (> 0)

    std::vector<std::string> involvedSurfaces() const { return {surface}; }
    bool operator==(const SetAttributesSpec&) const = default;
};

// Grows a boss (Out) or digs a cavity (In) inside a closed base loop drawn on `surface`,
// shaped by a profile: a screen stroke with its camera, or points already in 3D (one of the
// two, never both).
struct ExtrudeSpec {
    static constexpr std::string_view kName = "extrude";
    std::string surface;
    std::vector<Vec3> base;               // >= 3 points, a closed loop on the surface
    std::vector<Vec2> profileStroke;      // >= 2 window pixels, with profileCamera
    std::optional<ScreenCamera> profileCamera;
    std::vector<Vec3> profilePoints;      // or >= 2 points in 3D
    ExtrudeDirection direction = ExtrudeDirection::Out;
    std::optional<double> edgeLength;     // > 0; default: the mean edge length under the base

    std::vector<std::string> involvedSurfaces() const { return {surface}; }
    bool operator==(const ExtrudeSpec&) const = default;
};

// A new faceted surface `result` from the kept faces of two surfaces (faceted or meshed
// patches), which stay in the model: union, intersection or difference (surfaces[0] minus
// surfaces[1]). Later operations and exports may name `result` like any surface.
struct BooleanSpec {
    static constexpr std::string_view kName = "boolean";
    BooleanOperation operation = BooleanOperation::Union;
    std::array<std::string, 2> surfaces;  // may name one surface twice (A u A = A)
    std::string result;                   // a name no surface and no earlier result has

    std::vector<std::string> involvedSurfaces() const { return {surfaces[0], surfaces[1], result}; }
    bool operator==(const BooleanSpec&) const = default;
};

// Meshes the region holding the face nearest to `near` again with the frontal mesher and the
// size field `size`, keeping every node on its boundary (the neighbours stay conforming), its id
// and its attributes: graded elements around a hole an intersection cut.
struct RemeshSpec {
    static constexpr std::string_view kName = "remesh";
    std::string surface;
    Vec3 near = Vec3::Zero();
    SizeFieldSpec size;
    int passes = 2;  // adaptive passes after the first, 0..10

    std::vector<std::string> involvedSurfaces() const { return {surface}; }
    bool operator==(const RemeshSpec&) const = default;
};

// One operation of a model. The order of the alternatives is the order messages list them in.
using OperationSpec = std::variant<IntersectSpec, RemoveRegionSpec, KeepRegionSpec, SetAttributesSpec,
                                   ExtrudeSpec, BooleanSpec, RemeshSpec>;

// Visitor built from lambdas: std::visit(Overloaded{[](const IntersectSpec&) {...}, ...}, op).
template <class... F>
struct Overloaded : F... {
    using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

// The "op" word of a model file ("intersect", ...).
std::string_view operationName(const OperationSpec& op);
// "intersect, remove_region, set_attributes, extrude".
std::string operationNameList();
// The surfaces the operation reads or changes (Spec::involvedSurfaces()).
std::vector<std::string> involvedSurfaces(const OperationSpec& op);
bool involves(const OperationSpec& op, const std::string& surface);

// Checks an operation built in code exactly as readModelFile checks one in a file, as
// operation `index` of `model` (whose surfaces it may name): returns it as a model file would
// give it back. Throws ModelError with the reader's message, e.g.
// `deck.json: operations[3].spacing: must be > 0, got 0`, naming `fileName`.
OperationSpec checkedOperation(const OperationSpec& op, const Model& model, std::size_t index,
                               const std::string& fileName);

}  // namespace shellforge
