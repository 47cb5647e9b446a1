#pragma once
// The small dialog of the set-attributes tool: material (one of the model's "materials", or a
// new one defined from here), thickness, offset and wetted side of a region.
#include <QDialog>
#include <functional>
#include <optional>
#include <vector>

#include "mesh/region_attributes.h"
#include "model/model.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;

namespace shellforge {

class AttributesDialog : public QDialog {
    Q_OBJECT

public:
    // `defineMaterial` adds a material to the model (asking for its name) and returns that
    // name, or nothing when the user cancelled or the edit was refused.
    using DefineMaterial = std::function<std::optional<QString>()>;
    AttributesDialog(const QString& regionName, const RegionAttributes& current,
                     const std::vector<MaterialSpec>& materials, DefineMaterial defineMaterial,
                     QWidget* parent = nullptr);
    // The attributes to set; at least one of them is present when the dialog is accepted.
    RegionAttributes attributes() const;

private:
    void updateOk();

    QCheckBox* m_setMaterial = nullptr;
    QComboBox* m_material = nullptr;
    QCheckBox* m_setThickness = nullptr;
    QDoubleSpinBox* m_thickness = nullptr;
    QCheckBox* m_setOffset = nullptr;
    QDoubleSpinBox* m_offset = nullptr;
    QComboBox* m_wetted = nullptr;
    class QPushButton* m_ok = nullptr;
};

}  // namespace shellforge
