#include "primitive_dialog.h"

#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLineEdit>
#include <QSpinBox>

#include "number_boxes.h"

namespace shellforge {

namespace {

QSpinBox* segmentsBox(QWidget* parent, const QString& name, int value) {
    auto* box = new QSpinBox(parent);
    box->setObjectName(name);
    box->setRange(1, 100000);
    box->setValue(value);
    return box;
}

QString kindName(SurfaceKind kind) {
    switch (kind) {
        case SurfaceKind::Plane:
            return QObject::tr("plane");
        case SurfaceKind::Cylinder:
            return QObject::tr("cylinder");
        case SurfaceKind::Cone:
            return QObject::tr("cone");
        case SurfaceKind::Sphere:
            return QObject::tr("sphere");
        case SurfaceKind::Torus:
            return QObject::tr("torus");
        default:
            return QObject::tr("surface");
    }
}

}  // namespace

PrimitiveDialog::PrimitiveDialog(SurfaceKind kind, const WorkPlane& plane, const Vec3& centre,
                                 double size, const std::string& name, QWidget* parent)
    : QDialog(parent), m_kind(kind), m_name(name) {
    setObjectName("primitiveDialog");
    setWindowTitle(tr("Add %1 %2").arg(kindName(kind), QString::fromStdString(name)));
    auto* form = new QFormLayout(this);
    m_nameEdit = new QLineEdit(QString::fromStdString(name), this);
    m_nameEdit->setObjectName("primitiveName");
    form->addRow(tr("Name"), m_nameEdit);
    if (kind == SurfaceKind::Plane) {
        form->addRow(tr("Origin"), vectorBoxes(this, m_centre, "primitiveCenter", centre));
        form->addRow(tr("Side u"), vectorBoxes(this, m_u, "primitiveU", size * plane.u()));
        form->addRow(tr("Side v"), vectorBoxes(this, m_v, "primitiveV", size * plane.v()));
        m_segmentsU = segmentsBox(this, "primitiveSegmentsU", 10);
        m_segmentsV = segmentsBox(this, "primitiveSegmentsV", 10);
    } else {
        form->addRow(tr("Centre"), vectorBoxes(this, m_centre, "primitiveCenter", centre));
        form->addRow(tr("Axis"), vectorBoxes(this, m_axis, "primitiveAxis", plane.normal()));
        const bool torus = kind == SurfaceKind::Torus;
        m_radius = numberBox(this, "primitiveRadius", size, 0.0);
        form->addRow(kind == SurfaceKind::Cone ? tr("Base radius")
                     : torus                   ? tr("Major radius")
                                               : tr("Radius"),
                     m_radius);
        if (kind == SurfaceKind::Cone || torus) {
            m_radius2 = numberBox(this, "primitiveRadius2", 0.5 * size, 0.0);
            form->addRow(torus ? tr("Minor radius") : tr("Top radius"), m_radius2);
        }
        if (kind == SurfaceKind::Cylinder || kind == SurfaceKind::Cone) {
            m_height = numberBox(this, "primitiveHeight", 2.0 * size, 0.0);
            form->addRow(tr("Height"), m_height);
        }
        m_segmentsU = segmentsBox(this, "primitiveSegmentsU", 32);
        m_segmentsV =
            segmentsBox(this, "primitiveSegmentsV", kind == SurfaceKind::Sphere || torus ? 16 : 10);
    }
    form->addRow(kind == SurfaceKind::Plane ? tr("Segments along u") : tr("Segments around"),
                 m_segmentsU);
    form->addRow(kind == SurfaceKind::Plane ? tr("Segments along v") : tr("Segments along"),
                 m_segmentsV);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
    connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    form->addRow(buttons);
}

PrimitiveDialog::PrimitiveDialog(const SurfaceSpec& placed, QWidget* parent)
    : PrimitiveDialog(placed.kind, WorkPlane{}, placed.center, 1.0, placed.name, parent) {
    setWindowTitle(tr("Place %1 %2: correct the values if needed")
                       .arg(kindName(placed.kind), QString::fromStdString(placed.name)));
    fill(placed);
}

void PrimitiveDialog::fill(const SurfaceSpec& s) {
    const auto set = [](std::array<QDoubleSpinBox*, 3>& boxes, const Vec3& v) {
        for (int i = 0; i < 3; ++i)
            if (boxes[std::size_t(i)]) boxes[std::size_t(i)]->setValue(v[i]);
    };
    if (m_kind == SurfaceKind::Plane) {
        set(m_centre, s.origin);
        set(m_u, s.u);
        set(m_v, s.v);
    } else {
        set(m_centre, s.center);
        set(m_axis, s.axis);
    }
    switch (m_kind) {
        case SurfaceKind::Cylinder:
        case SurfaceKind::Sphere:
            m_radius->setValue(s.radius);
            break;
        case SurfaceKind::Cone:
            m_radius->setValue(s.coneRadius[0]);
            m_radius2->setValue(s.coneRadius[1]);
            break;
        case SurfaceKind::Torus:
            m_radius->setValue(s.majorRadius);
            m_radius2->setValue(s.minorRadius);
            break;
        default:
            break;
    }
    if (m_height) m_height->setValue(s.height);
    if (s.segments[0] > 0) m_segmentsU->setValue(s.segments[0]);
    if (s.segments[1] > 0) m_segmentsV->setValue(s.segments[1]);
}

SurfaceSpec PrimitiveDialog::surface() const {
    SurfaceSpec s;
    const QString typed = m_nameEdit->text().trimmed();
    s.name = typed.isEmpty() ? m_name : typed.toStdString();
    s.kind = m_kind;
    s.segments = {m_segmentsU->value(), m_segmentsV->value()};
    if (m_kind == SurfaceKind::Plane) {
        s.origin = vectorOf(m_centre);
        s.u = vectorOf(m_u);
        s.v = vectorOf(m_v);
        return s;
    }
    s.center = vectorOf(m_centre);
    s.axis = vectorOf(m_axis);
    switch (m_kind) {
        case SurfaceKind::Cylinder:
            s.radius = m_radius->value();
            s.height = m_height->value();
            break;
        case SurfaceKind::Cone:
            s.coneRadius = {m_radius->value(), m_radius2->value()};
            s.height = m_height->value();
            break;
        case SurfaceKind::Sphere:
            s.radius = m_radius->value();
            break;
        case SurfaceKind::Torus:
            s.majorRadius = m_radius->value();
            s.minorRadius = m_radius2->value();
            break;
        default:
            break;
    }
    return s;
}

}  // namespace shellforge
