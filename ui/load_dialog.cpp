#include "load_dialog.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QVBoxLayout>

#include "number_boxes.h"

namespace shellforge {

LoadDialog::LoadDialog(const QString& title, const LoadSpec& initial, const std::vector<std::string>& surfaces,
                       QWidget* parent)
    : QDialog(parent), m_kind(initial.kind) {
    setObjectName("loadDialog");
    setWindowTitle(title);
    auto* form = new QFormLayout;
    switch (initial.kind) {
        case LoadKind::Pressure: {
            m_surface = new QComboBox(this);
            m_surface->setObjectName("loadSurface");
            for (const std::string& name : surfaces) m_surface->addItem(QString::fromStdString(name));
            m_surface->setCurrentText(QString::fromStdString(initial.surface));
            form->addRow(tr("Surface"), m_surface);
            m_whole = new QCheckBox(tr("Whole surface (all its kept regions)"), this);
            m_whole->setObjectName("loadWhole");
            m_whole->setChecked(!initial.near);
            form->addRow(m_whole);
            vectorRow(form, tr("Region near"), m_near, "loadNear", initial.near.value_or(Vec3::Zero()));
            for (auto* box : m_near) {
                box->setEnabled(initial.near.has_value());
                connect(m_whole, &QCheckBox::toggled, box, [box](bool whole) { box->setEnabled(!whole); });
            }
            m_value = numberRow(form, tr("Value (along S_u x S_v)"), "loadValue", initial.value, -kNumberBoxRange);
            break;
        }
        case LoadKind::Hydrostatic:
            m_waterLevel = numberRow(form, tr("Water level z"), "waterLevel", initial.waterLevel, -kNumberBoxRange);
            m_density = numberRow(form, tr("Density"), "waterDensity", initial.density, 0.0);
            m_g = numberRow(form, tr("g"), "waterG", initial.g, 0.0);
            break;
        case LoadKind::Gravity:
            vectorRow(form, tr("Acceleration"), m_acceleration, "gravity", initial.acceleration);
            break;
        case LoadKind::Force:
            vectorRow(form, tr("Point"), m_point, "forcePoint", initial.point);
            vectorRow(form, tr("Force"), m_force, "force", initial.force);
            break;
    }
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
    connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    auto* layout = new QVBoxLayout(this);
    layout->addLayout(form);
    layout->addWidget(buttons);
}

QDoubleSpinBox* LoadDialog::numberRow(QFormLayout* form, const QString& label, const QString& name, double value,
                                      double minimum) {
    QDoubleSpinBox* box = numberBox(this, name, value, minimum);
    form->addRow(label, box);
    return box;
}

void LoadDialog::vectorRow(QFormLayout* form, const QString& label, std::array<QDoubleSpinBox*, 3>& boxes,
                           const QString& name, const Vec3& value) {
    form->addRow(label, vectorBoxes(this, boxes, name, value));
}

LoadSpec LoadDialog::load() const {
    LoadSpec l;
    l.kind = m_kind;
    switch (m_kind) {
        case LoadKind::Pressure:
            l.surface = m_surface->currentText().toStdString();
            if (!m_whole->isChecked()) l.near = vectorOf(m_near);
            l.value = m_value->value();
            break;
        case LoadKind::Hydrostatic:
            l.waterLevel = m_waterLevel->value();
            l.density = m_density->value();
            l.g = m_g->value();
            break;
        case LoadKind::Gravity: l.acceleration = vectorOf(m_acceleration); break;
        case LoadKind::Force:
            l.point = vectorOf(m_point);
            l.force = vectorOf(m_force);
            break;
    }
    return l;
}

}  // namespace shellforge
