#pragma once
// Where a message of an evaluation is, so a viewer can frame it: warnings keep the point their
// operation wrote beside the text (WarningPlace, geometry/warning_place.h); errors are thrown
// strings, so their place is read from the text the core wrote ("near (x, y, z)", surface
// names). No Qt here: the GUI only moves its camera to the ViewFrame these give.
#include <optional>
#include <string>
#include <vector>

#include "geometry/types.h"
#include "model/document.h"
#include "model/model.h"

namespace shellforge {

struct MessagePlace {
    std::optional<Vec3> point;
    std::vector<std::string> surfaces;  // the surfaces it is about; may be empty
    bool empty() const { return !point && surfaces.empty(); }
};

struct LocatedWarning {
    std::string text;  // exactly as operationWarnings() / importWarnings() give it
    MessagePlace place;
};

// operationWarnings(evaluation, first) with their places: the point the operation kept for the
// warning (if any) and the surfaces it names (the one the point is on, else every surface the
// operation involves). Same texts in the same order. `model` is the evaluated one (its
// operations give the surfaces). Never throws. O(warnings).
std::vector<LocatedWarning> locatedOperationWarnings(const Model& model, const Evaluation& evaluation,
                                                     std::size_t first = 0);
// importWarnings(evaluation) with their places (the faceted surface each is about, and the first
// place of its kind of defect when the repair kept places). Never throws.
std::vector<LocatedWarning> locatedImportWarnings(const Evaluation& evaluation);

// The place an error message (a ModelError's text) speaks of: the last "near (x, y, z)" or
// "at (x, y, z)" point in it, and the model's surfaces it names in quotes ("surface \"a\"")
// or as a path ("surfaces.a"); an "operations[i]" path adds operation i's surfaces. Text the
// core did not write gives an empty place. Never throws. O(text length x surfaces).
MessagePlace placeOfMessage(const std::string& text, const Model& model);

// A sphere for the camera to frame.
struct ViewFrame {
    Vec3 center = Vec3::Zero();
    double radius = 0.0;  // > 0
};

// The sphere that shows a place: with a point, centred on it with a radius of a few local
// edge lengths (kFrameEdgeLengths x the median length of the edges at the mesh vertex nearest
// the point, among the place's surfaces, or all surfaces when it names none that is meshed),
// at least kFrameNearestVertex x the distance to that vertex (a point inside a large face);
// without one, the bounding sphere of the named surfaces' meshes (a named curve's samples when
// the surface has no mesh). Nullopt when there is nothing to frame. Never throws.
// O(vertices of the surfaces looked at).
constexpr double kFrameEdgeLengths = 4.0;
constexpr double kFrameNearestVertex = 1.5;
std::optional<ViewFrame> frameOfPlace(const MessagePlace& place, const Evaluation& evaluation);

// The box of everything an evaluation shows: the live vertices of every surface's mesh and the
// curves (sampled at 64 pieces each, so a model of curves only has a box too). False when
// there is nothing (min and max are then untouched). O(vertices + curves).
bool evaluationBounds(const Evaluation& evaluation, Vec3& min, Vec3& max);
// The curves' part of evaluationBounds alone (a viewer that has the surfaces' box already).
// O(curves).
bool curveBounds(const Evaluation& evaluation, Vec3& min, Vec3& max);

}  // namespace shellforge
