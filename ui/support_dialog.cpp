#include "support_dialog.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QVBoxLayout>
#include <cmath>

#include "analysis_text.h"
#include "number_boxes.h"

namespace shellforge {

namespace {

enum KindItem { kFixed, kPinned, kDofs, kSymmetry };
enum PlaceItem { kOnCurve, kOnPlane };
enum AxisItem { kX, kY, kZ, kTyped };

int kindItem(SupportKind kind) {
    switch (kind) {
        case SupportKind::Fixed: return kFixed;
        case SupportKind::Pinned: return kPinned;
        case SupportKind::Dofs: return kDofs;
        case SupportKind::Symmetry: return kSymmetry;
    }
    return kFixed;
}

// The axis item for a normal along +x, +y or +z; any other normal is typed.
int axisItem(const Vec3& normal) {
    const double length = normal.norm();
    for (int axis = 0; axis < 3; ++axis)
        if (length > 0.0 && std::abs(normal[axis] / length - 1.0) < 1e-12) return axis;
    return kTyped;
}

}  // namespace

SupportDialog::SupportDialog(const QString& title, const SupportSpec& initial,
                             const std::vector<std::string>& surfaces, QWidget* parent)
    : QDialog(parent) {
    setObjectName("supportDialog");
    setWindowTitle(title);
    auto* holds = new QFormLayout;
    m_kind = new QComboBox(this);
    m_kind->setObjectName("supportKind");
    m_kind->addItems({tr("fixed"), tr("pinned"), tr("degrees of freedom"), tr("symmetry (normal along x, y or z)")});
    m_kind->setCurrentIndex(kindItem(initial.kind));
    m_dofs = new QLineEdit(initial.kind == SupportKind::Dofs ? dofsText(initial.dofs) : QString("1 2 3"), this);
    m_dofs->setObjectName("supportDofs");
    m_dofs->setToolTip(tr("The degrees of freedom held, 1-6 (1-3 translations, 4-6 rotations)"));
    m_place = new QComboBox(this);
    m_place->setObjectName("supportPlace");
    m_place->addItems({tr("the boundary or trimming curve nearest a point"), tr("every node on a plane")});
    m_place->setCurrentIndex(initial.onPlane || initial.kind == SupportKind::Symmetry ? kOnPlane : kOnCurve);
    holds->addRow(tr("Holds"), m_kind);
    holds->addRow(tr("Degrees of freedom"), m_dofs);
    holds->addRow(tr("Where"), m_place);

    auto* layout = new QVBoxLayout(this);
    layout->addLayout(holds);
    addWhere(initial, surfaces);
    layout->addWidget(m_curve);
    layout->addWidget(m_plane);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
    connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    layout->addWidget(buttons);

    connect(m_kind, &QComboBox::currentIndexChanged, this, &SupportDialog::updateEnabled);
    connect(m_place, &QComboBox::currentIndexChanged, this, &SupportDialog::updateEnabled);
    connect(m_axis, &QComboBox::currentIndexChanged, this, [this] {
        setNormalFromAxis();
        updateEnabled();
    });
    updateEnabled();
}

void SupportDialog::addWhere(const SupportSpec& initial, const std::vector<std::string>& surfaces) {
    m_curve = new QGroupBox(tr("On a curve"), this);
    auto* curve = new QFormLayout(m_curve);
    m_surface = new QComboBox(m_curve);
    m_surface->setObjectName("supportSurface");
    for (const std::string& name : surfaces) m_surface->addItem(QString::fromStdString(name));
    m_surface->setCurrentText(QString::fromStdString(initial.surface));
    curve->addRow(tr("Surface"), m_surface);
    curve->addRow(tr("Near"), vectorBoxes(this, m_near, "supportNear", initial.near));

    m_plane = new QGroupBox(tr("On a plane"), this);
    auto* plane = new QFormLayout(m_plane);
    plane->addRow(tr("Point"), vectorBoxes(this, m_point, "planePoint", initial.planePoint));
    m_axis = new QComboBox(m_plane);
    m_axis->setObjectName("planeNormalAxis");
    m_axis->addItems({tr("x"), tr("y"), tr("z"), tr("typed")});
    m_axis->setCurrentIndex(axisItem(initial.planeNormal));
    plane->addRow(tr("Normal"), m_axis);
    plane->addRow(QString(), vectorBoxes(this, m_normal, "planeNormal", initial.planeNormal));
}

void SupportDialog::setNormalFromAxis() {
    const int axis = m_axis->currentIndex();
    if (axis == kTyped) return;  // the boxes keep what they show, to be edited
    for (int k = 0; k < 3; ++k) m_normal[std::size_t(k)]->setValue(k == axis ? 1.0 : 0.0);
}

void SupportDialog::updateEnabled() {
    const bool symmetry = m_kind->currentIndex() == kSymmetry;
    // The reader takes symmetry on a plane only.
    if (symmetry) m_place->setCurrentIndex(kOnPlane);
    m_place->setEnabled(!symmetry);
    m_dofs->setEnabled(m_kind->currentIndex() == kDofs);
    const bool onPlane = m_place->currentIndex() == kOnPlane;
    m_curve->setEnabled(!onPlane);
    m_plane->setEnabled(onPlane);
    for (auto* box : m_normal) box->setEnabled(m_axis->currentIndex() == kTyped);
}

std::optional<SupportSpec> SupportDialog::support(QString* error) const {
    SupportSpec s;
    switch (m_kind->currentIndex()) {
        case kFixed:
            s.kind = SupportKind::Fixed;
            s.dofs = {true, true, true, true, true, true};
            break;
        case kPinned:
            s.kind = SupportKind::Pinned;
            s.dofs = {true, true, true, false, false, false};
            break;
        case kSymmetry: s.kind = SupportKind::Symmetry; break;  // the reader derives its dofs
        default: {
            s.kind = SupportKind::Dofs;
            QString bad;
            const auto dofs = dofsFromText(m_dofs->text(), &bad);
            if (!dofs) {
                if (error) *error = tr("\"%1\" is not a degree of freedom 1-6").arg(bad);
                return std::nullopt;
            }
            s.dofs = *dofs;
        }
    }
    if (m_place->currentIndex() == kOnPlane) {
        s.onPlane = true;
        s.planePoint = vectorOf(m_point);
        s.planeNormal = vectorOf(m_normal);
    } else {
        s.surface = m_surface->currentText().toStdString();
        s.near = vectorOf(m_near);
    }
    return s;
}

}  // namespace shellforge
