#pragma once
// The support dialog: what a support holds (fixed, pinned, a list of degrees of freedom,
// symmetry) and where: on the boundary or trimming curve of a surface nearest a point, or on
// a plane {point, normal} (the normal x, y, z or typed). The Add support tool's plane mode
// opens it prefilled with the clicked point; Properties' Edit opens it with a support's
// values. It checks nothing itself: the model reader does, when the edit is made.
#include <QDialog>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "model/model.h"

class QComboBox;
class QDoubleSpinBox;
class QGroupBox;
class QLineEdit;

namespace shellforge {

class SupportDialog : public QDialog {
    Q_OBJECT

public:
    // `surfaces`: the names offered for a support on a curve.
    SupportDialog(const QString& title, const SupportSpec& initial, const std::vector<std::string>& surfaces,
                  QWidget* parent = nullptr);
    // The support as given; nothing (and the reason in *error) when the degrees of freedom
    // are not a list of numbers 1-6.
    std::optional<SupportSpec> support(QString* error = nullptr) const;

private:
    void addWhere(const SupportSpec& initial, const std::vector<std::string>& surfaces);
    void updateEnabled();
    void setNormalFromAxis();

    QComboBox* m_kind = nullptr;
    QLineEdit* m_dofs = nullptr;
    QComboBox* m_place = nullptr;
    QGroupBox* m_curve = nullptr;
    QComboBox* m_surface = nullptr;
    std::array<QDoubleSpinBox*, 3> m_near{};
    QGroupBox* m_plane = nullptr;
    std::array<QDoubleSpinBox*, 3> m_point{};
    QComboBox* m_axis = nullptr;
    std::array<QDoubleSpinBox*, 3> m_normal{};
};

}  // namespace shellforge
