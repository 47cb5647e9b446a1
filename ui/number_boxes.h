#pragma once
// The spin boxes the analysis panel and its dialogs type numbers and vectors into.
#include <QString>
#include <array>

#include "geometry/types.h"

class QDoubleSpinBox;
class QWidget;

namespace shellforge {

inline constexpr double kNumberBoxRange = 1e15;

// A box for one value (6 decimals, in [minimum, kNumberBoxRange]) named `name` for the tests.
QDoubleSpinBox* numberBox(QWidget* parent, const QString& name, double value, double minimum = -kNumberBoxRange,
                          int minimumWidth = 90);

// Three boxes in a row, named name + "X", "Y", "Z", stored in `boxes`; returns the row.
QWidget* vectorBoxes(QWidget* parent, std::array<QDoubleSpinBox*, 3>& boxes, const QString& name, const Vec3& value,
                     int minimumWidth = 90);

Vec3 vectorOf(const std::array<QDoubleSpinBox*, 3>& boxes);

}  // namespace shellforge
