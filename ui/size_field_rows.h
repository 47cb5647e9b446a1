#pragma once
// The rows of the Properties panel that edit a frontal size field beyond its default, growth and
// passes: the min and max clamps and the curvature chord (each with an on/off box), the
// attractors (point or curve: size, radius, along) and the anisotropic zones (direction, size,
// across, box). The rows only collect values: every change is handed to SizeFieldRows::edit as a
// change of the size field, which the caller applies as one undoable document edit, so the model
// reader's checks (and messages) are the only validation; the boxes accept any number.
#include <QString>
#include <functional>
#include <string>
#include <vector>

#include "geometry/types.h"
#include "mesh/size_field.h"

class QFormLayout;
class QWidget;

namespace shellforge {

struct SizeFieldRows {
    SizeFieldSpec size;               // as the model holds it now
    Vec3 centre = Vec3::Zero();       // where a new point attractor or zone box goes
    std::vector<std::string> curves;  // the model's curves, for curve attractors
    // Applies `change` to the size field the model holds when called, as one edit named `text`.
    // The rows are rebuilt by the caller afterwards (they hold indices into the lists).
    std::function<void(const QString& text, const std::function<void(SizeFieldSpec&)>& change)>
        edit;
};

// Adds the rows to `form`, their widgets children of `parent` (which also owns the
// connections). Object names, for the tests: frontalMin/frontalMinOn, frontalMax/frontalMaxOn,
// frontalChord/frontalChordOn; per attractor i (points first, then curves, the model file's
// order): attractorKind<i> (a combo: "point" or a curve), attractorPoint<i>X/Y/Z, attractorSize<i>,
// attractorRadius<i>, attractorAlongOn<i>/attractorAlong<i>, removeAttractor<i>; addPointAttractor,
// attractorCurveChoice + addCurveAttractor; per zone i: zoneDirection<i>X/Y/Z, zoneSize<i>,
// zoneAcross<i>, zoneBoxOn<i>, zoneBoxMin<i>X/Y/Z, zoneBoxMax<i>X/Y/Z, removeZone<i>; addZone.
// Never throws; O(attractors + zones) widgets.
void addSizeFieldRows(QFormLayout* form, QWidget* parent, const SizeFieldRows& rows);

}  // namespace shellforge
