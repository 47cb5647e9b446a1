#include "load_dialog.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QVBoxLayout>

namespace shellforge {

namespace {

constexpr double kRange = 1e15;

Vec3 vectorOf(const std::array<QDoubleSpinBox*, 3>& boxes) {
    return Vec3(boxes[0]->value(), boxes[1]->value(), boxes[2]->value());
}

}  // namespace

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
            m_value = numberRow(form, tr("Value (along S_u x S_v)"), "loadValue", initial.value, -kRange);
            break;
        }
        case LoadKind::Hydrostatic:
            m_waterLevel = numberRow(form, tr("Water level z"), "waterLevel", initial.waterLevel, -kRange);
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
    auto* box = new QDoubleSpinBox(this);
    box->setObjectName(name);
    box->setDecimals(6);
    box->setRange(minimum, kRange);
    box->setValue(value);
    box->setMinimumWidth(90);
    form->addRow(label, box);
    return box;
}

void LoadDialog::vectorRow(QFormLayout* form, const QString& label, std::array<QDoubleSpinBox*, 3>& boxes,
                           const QString& name, const Vec3& value) {
    auto* row = new QWidget(this);
    auto* h = new QHBoxLayout(row);
    h->setContentsMargins(0, 0, 0, 0);
    const char* axes[] = {"X", "Y", "Z"};
    for (int k = 0; k < 3; ++k) {
        auto* box = new QDoubleSpinBox(row);
        box->setObjectName(name + axes[k]);
        box->setDecimals(6);
        box->setRange(-kRange, kRange);
        box->setValue(value[k]);
        box->setMinimumWidth(90);
        boxes[std::size_t(k)] = box;
        h->addWidget(box);
    }
    form->addRow(label, row);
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
