#include "number_boxes.h"

#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QWidget>

namespace shellforge {

QDoubleSpinBox* numberBox(QWidget* parent, const QString& name, double value, double minimum, int minimumWidth) {
    auto* box = new QDoubleSpinBox(parent);
    box->setObjectName(name);
    box->setDecimals(6);
    box->setRange(minimum, kNumberBoxRange);
    box->setValue(value);
    box->setMinimumWidth(minimumWidth);
    return box;
}

QWidget* vectorBoxes(QWidget* parent, std::array<QDoubleSpinBox*, 3>& boxes, const QString& name, const Vec3& value,
                     int minimumWidth) {
    auto* row = new QWidget(parent);
    auto* h = new QHBoxLayout(row);
    h->setContentsMargins(0, 0, 0, 0);
    const char* axes[] = {"X", "Y", "Z"};
    for (int k = 0; k < 3; ++k) {
        boxes[std::size_t(k)] = numberBox(row, name + axes[k], value[k], -kNumberBoxRange, minimumWidth);
        h->addWidget(boxes[std::size_t(k)]);
    }
    return row;
}

Vec3 vectorOf(const std::array<QDoubleSpinBox*, 3>& boxes) {
    return Vec3(boxes[0]->value(), boxes[1]->value(), boxes[2]->value());
}

}  // namespace shellforge
