#pragma once
// The dialog of Properties' Edit load...: the values of one load of the analysis section, of
// its kind (pressure: surface, the region near a point or the whole surface, value;
// hydrostatic: water level, density, g; gravity: acceleration; force: point, vector). It
// checks nothing itself: the model reader does, when the edit is made.
#include <QDialog>
#include <array>
#include <string>
#include <vector>

#include "model/model.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QFormLayout;

namespace shellforge {

class LoadDialog : public QDialog {
    Q_OBJECT

public:
    // `surfaces`: the names a pressure may be put on.
    LoadDialog(const QString& title, const LoadSpec& initial, const std::vector<std::string>& surfaces,
               QWidget* parent = nullptr);
    LoadSpec load() const;

private:
    QDoubleSpinBox* numberRow(QFormLayout* form, const QString& label, const QString& name, double value, double minimum);
    void vectorRow(QFormLayout* form, const QString& label, std::array<QDoubleSpinBox*, 3>& boxes, const QString& name,
                   const Vec3& value);

    LoadKind m_kind;
    QComboBox* m_surface = nullptr;
    QCheckBox* m_whole = nullptr;
    std::array<QDoubleSpinBox*, 3> m_near{};
    QDoubleSpinBox* m_value = nullptr;
    QDoubleSpinBox* m_waterLevel = nullptr;
    QDoubleSpinBox* m_density = nullptr;
    QDoubleSpinBox* m_g = nullptr;
    std::array<QDoubleSpinBox*, 3> m_acceleration{};
    std::array<QDoubleSpinBox*, 3> m_point{};
    std::array<QDoubleSpinBox*, 3> m_force{};
};

}  // namespace shellforge
