#include "attributes_dialog.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>

namespace shellforge {

AttributesDialog::AttributesDialog(const QString& regionName, const RegionAttributes& current,
                                   const std::vector<MaterialSpec>& materials, DefineMaterial defineMaterial,
                                   QWidget* parent)
    : QDialog(parent) {
    setWindowTitle(tr("Set attributes"));
    setObjectName("attributesDialog");
    m_setMaterial = new QCheckBox(tr("Material"), this);
    m_material = new QComboBox(this);
    m_material->setObjectName("material");
    for (const auto& m : materials) m_material->addItem(QString::fromStdString(m.name));
    if (current.material) m_material->setCurrentText(QString::fromStdString(*current.material));
    m_setMaterial->setChecked(!materials.empty());
    m_material->setEnabled(!materials.empty());
    auto* define = new QPushButton(tr("New..."), this);
    define->setObjectName("newMaterial");
    define->setToolTip(tr("Define a material (edit its values in the Materials panel)"));
    define->setEnabled(bool(defineMaterial));
    auto* materialRow = new QHBoxLayout;
    materialRow->addWidget(m_material, 1);
    materialRow->addWidget(define);

    m_setThickness = new QCheckBox(tr("Thickness"), this);
    m_thickness = new QDoubleSpinBox(this);
    m_thickness->setObjectName("thickness");
    m_thickness->setDecimals(4);
    m_thickness->setRange(0.0001, 10.0);
    m_thickness->setSingleStep(0.001);
    m_thickness->setValue(current.thickness.value_or(0.02));
    m_setThickness->setChecked(true);
    m_setOffset = new QCheckBox(tr("Offset"), this);
    m_offset = new QDoubleSpinBox(this);
    m_offset->setObjectName("offset");
    m_offset->setDecimals(4);
    m_offset->setRange(-10.0, 10.0);
    m_offset->setSingleStep(0.001);
    m_offset->setValue(current.offset.value_or(0.0));
    m_offset->setToolTip(tr("Distance of the reference surface from the mid-surface"));
    m_setOffset->setChecked(current.offset.has_value());
    m_offset->setEnabled(m_setOffset->isChecked());
    m_wetted = new QComboBox(this);
    m_wetted->setObjectName("wetted");
    m_wetted->addItems({tr("default (away from the interior)"), tr("normal side (S_u x S_v)"), tr("opposite side")});
    m_wetted->setCurrentIndex(!current.wetted ? 0 : *current.wetted == WettedSide::Normal ? 1 : 2);

    connect(m_setMaterial, &QCheckBox::toggled, m_material, &QWidget::setEnabled);
    connect(m_setThickness, &QCheckBox::toggled, m_thickness, &QWidget::setEnabled);
    connect(m_setOffset, &QCheckBox::toggled, m_offset, &QWidget::setEnabled);
    connect(define, &QPushButton::clicked, this, [this, defineMaterial] {
        const std::optional<QString> name = defineMaterial();
        if (!name) return;
        if (m_material->findText(*name) < 0) m_material->addItem(*name);
        m_material->setCurrentText(*name);
        m_material->setEnabled(true);
        m_setMaterial->setChecked(true);
    });

    auto* form = new QFormLayout;
    form->addRow(m_setMaterial, materialRow);
    form->addRow(m_setThickness, m_thickness);
    form->addRow(m_setOffset, m_offset);
    form->addRow(tr("Wetted side"), m_wetted);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
    m_ok = buttons->button(QDialogButtonBox::Ok);
    connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    for (QCheckBox* box : {m_setMaterial, m_setThickness, m_setOffset})
        connect(box, &QCheckBox::toggled, this, &AttributesDialog::updateOk);
    connect(m_material, &QComboBox::currentTextChanged, this, &AttributesDialog::updateOk);
    connect(m_wetted, &QComboBox::currentIndexChanged, this, &AttributesDialog::updateOk);
    auto* layout = new QVBoxLayout(this);
    layout->addWidget(new QLabel(tr("Region %1").arg(regionName), this));
    layout->addLayout(form);
    layout->addWidget(buttons);
    updateOk();
}

void AttributesDialog::updateOk() {
    const RegionAttributes a = attributes();
    m_ok->setEnabled(a.material || a.thickness || a.offset || a.wetted);
}

RegionAttributes AttributesDialog::attributes() const {
    RegionAttributes a;
    if (m_setMaterial->isChecked() && !m_material->currentText().isEmpty())
        a.material = m_material->currentText().toStdString();
    if (m_setThickness->isChecked()) a.thickness = m_thickness->value();
    if (m_setOffset->isChecked()) a.offset = m_offset->value();
    if (m_wetted->currentIndex() == 1) a.wetted = WettedSide::Normal;
    if (m_wetted->currentIndex() == 2) a.wetted = WettedSide::Opposite;
    return a;
}

}  // namespace shellforge
