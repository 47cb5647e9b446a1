#pragma once
// The kinds of curves and surfaces a model names, and the extrusion direction, with the one
// mapping between them and the words a model file spells them with ("line", "coons", "out").
// Everything else compares the enums; the reader, the writer, the report and the GUI's labels
// go through kindName / kindFromName.
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "io/fe_model.h"
#include "mesh/region_attributes.h"
#include "ops/boolean_operation.h"
#include "ops/extrude_direction.h"

namespace shellforge {

enum class CurveKind { Line, Arc, Polyline, Spline, Bezier, Nurbs };

// Mesh: a faceted surface read from a file (STL, OBJ, OFF, PLY, VRML, DXF); it has no (u,v).
enum class SurfaceKind { Coons, Plane, Cylinder, Cone, Sphere, Torus, Nurbs, Mesh };

// The loads of a model's "analysis" section (model.h: LoadSpec).
// How a surface is meshed: transfinite from its sides, or by the metric frontal mesher.
enum class MesherKind { Structured, Frontal };
enum class LoadKind { Pressure, Hydrostatic, Gravity, Force };

// KindNames<Kind>::table: every enumerator with its file word, in the order messages list them.
template <class Kind>
struct KindNames;

template <>
struct KindNames<CurveKind> {
    static constexpr std::array<std::pair<CurveKind, std::string_view>, 6> table{{
        {CurveKind::Line, "line"},
        {CurveKind::Arc, "arc"},
        {CurveKind::Polyline, "polyline"},
        {CurveKind::Spline, "spline"},
        {CurveKind::Bezier, "bezier"},
        {CurveKind::Nurbs, "nurbs"},
    }};
};

template <>
struct KindNames<SurfaceKind> {
    static constexpr std::array<std::pair<SurfaceKind, std::string_view>, 8> table{{
        {SurfaceKind::Coons, "coons"},
        {SurfaceKind::Plane, "plane"},
        {SurfaceKind::Cylinder, "cylinder"},
        {SurfaceKind::Cone, "cone"},
        {SurfaceKind::Sphere, "sphere"},
        {SurfaceKind::Torus, "torus"},
        {SurfaceKind::Nurbs, "nurbs"},
        {SurfaceKind::Mesh, "mesh"},
    }};
};

template <>
struct KindNames<MesherKind> {
    static constexpr std::array<std::pair<MesherKind, std::string_view>, 2> table{{
        {MesherKind::Structured, "structured"},
        {MesherKind::Frontal, "frontal"},
    }};
};

template <>
struct KindNames<ExtrudeDirection> {
    static constexpr std::array<std::pair<ExtrudeDirection, std::string_view>, 2> table{{
        {ExtrudeDirection::Out, "out"},
        {ExtrudeDirection::In, "in"},
    }};
};

template <>
struct KindNames<ElementShape> {
    static constexpr std::array<std::pair<ElementShape, std::string_view>, 4> table{{
        {ElementShape::Tri3, "tri3"},
        {ElementShape::Tri6, "tri6"},
        {ElementShape::Quad4, "quad4"},
        {ElementShape::Quad8, "quad8"},
    }};
};

template <>
struct KindNames<DeckLoads> {
    static constexpr std::array<std::pair<DeckLoads, std::string_view>, 2> table{{
        {DeckLoads::Element, "element"},
        {DeckLoads::Nodal, "nodal"},
    }};
};

template <>
struct KindNames<BooleanOperation> {
    static constexpr std::array<std::pair<BooleanOperation, std::string_view>, 3> table{{
        {BooleanOperation::Union, "union"},
        {BooleanOperation::Intersection, "intersection"},
        {BooleanOperation::Difference, "difference"},
    }};
};

template <>
struct KindNames<LoadKind> {
    static constexpr std::array<std::pair<LoadKind, std::string_view>, 4> table{{
        {LoadKind::Pressure, "pressure"},
        {LoadKind::Hydrostatic, "hydrostatic"},
        {LoadKind::Gravity, "gravity"},
        {LoadKind::Force, "force"},
    }};
};

template <>
struct KindNames<WettedSide> {
    static constexpr std::array<std::pair<WettedSide, std::string_view>, 2> table{{
        {WettedSide::Normal, "normal"},
        {WettedSide::Opposite, "opposite"},
    }};
};

// The file word of `kind`. Every enumerator is in its table (the tables above are complete).
template <class Kind>
constexpr std::string_view kindName(Kind kind) {
    for (const auto& [k, name] : KindNames<Kind>::table)
        if (k == kind) return name;
    return "?";
}

// The kind a file word names, or nullopt for a word that names none.
template <class Kind>
constexpr std::optional<Kind> kindFromName(std::string_view name) {
    for (const auto& [k, word] : KindNames<Kind>::table)
        if (word == name) return k;
    return std::nullopt;
}

// "line, arc, polyline, ...": the words of Kind in table order, for "expected one of" messages.
template <class Kind>
std::string kindNameList() {
    std::string list;
    for (const auto& [k, word] : KindNames<Kind>::table) (list += list.empty() ? "" : ", ") += word;
    return list;
}

}  // namespace shellforge
