#include "pattern_dialog.h"

#include <QCheckBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QRegularExpression>
#include <QSpinBox>
#include <QVBoxLayout>

#include "document_session.h"
#include "number_boxes.h"

namespace shellforge {

namespace {

QString joined(const std::vector<std::string>& names) {
    QStringList list;
    for (const auto& n : names) list << QString::fromStdString(n);
    return list.join(", ");
}

std::vector<std::string> namesIn(const QLineEdit* box) {
    std::vector<std::string> out;
    for (const QString& n : box->text().split(QRegularExpression("[,\\s]+"), Qt::SkipEmptyParts)) {
        const std::string name = n.toStdString();
        if (std::find(out.begin(), out.end(), name) == out.end()) out.push_back(name);
    }
    return out;
}

QString kindTitle(PatternKind kind) {
    switch (kind) {
        case PatternKind::CopyMove:
            return QObject::tr("Copy/Move");
        case PatternKind::Mirror:
            return QObject::tr("Mirror");
        case PatternKind::LinearArray:
            return QObject::tr("Linear array");
        case PatternKind::PolarArray:
            return QObject::tr("Polar array");
    }
    return {};
}

}  // namespace

QString entitiesText(const EntitySet& entities) {
    QStringList parts;
    for (const auto& s : entities.surfaces) parts << QString::fromStdString(s);
    for (const auto& c : entities.curves)
        parts << QObject::tr("curve %1").arg(QString::fromStdString(c));
    return parts.join(", ");
}

PatternDialog::PatternDialog(PatternKind kind, const EntitySet& entities, const WorkPlane& plane,
                             double size, QWidget* parent)
    : QDialog(parent), m_kind(kind) {
    setObjectName("patternDialog");
    setWindowTitle(kindTitle(kind));
    auto* form = new QFormLayout(this);
    m_surfaces = new QLineEdit(joined(entities.surfaces), this);
    m_surfaces->setObjectName("patternSurfaces");
    m_curves = new QLineEdit(joined(entities.curves), this);
    m_curves->setObjectName("patternCurves");
    form->addRow(tr("Surfaces"), m_surfaces);
    form->addRow(tr("Curves"), m_curves);
    switch (kind) {
        case PatternKind::CopyMove:
            form->addRow(tr("Translation"),
                         vectorBoxes(this, m_vector, "patternVector", size * plane.u()));
            form->addRow(tr("Then rotate about point"),
                         vectorBoxes(this, m_point, "patternPoint", plane.origin()));
            form->addRow(tr("Axis"), vectorBoxes(this, m_axis, "patternAxis", plane.normal()));
            m_angle = numberBox(this, "patternAngle", 0.0);
            form->addRow(tr("Angle (deg)"), m_angle);
            m_move = new QCheckBox(tr("Move (no copy)"), this);
            m_move->setObjectName("patternMove");
            form->addRow(m_move);
            break;
        case PatternKind::Mirror:
            form->addRow(tr("Plane point"),
                         vectorBoxes(this, m_point, "patternPoint", plane.origin()));
            form->addRow(tr("Plane normal"),
                         vectorBoxes(this, m_axis, "patternAxis", plane.normal()));
            break;
        case PatternKind::LinearArray:
            m_count = new QSpinBox(this);
            m_count->setObjectName("patternCount");
            m_count->setRange(2, 10000);
            m_count->setValue(2);
            form->addRow(tr("Count (with the original)"), m_count);
            form->addRow(tr("Step"),
                         vectorBoxes(this, m_vector, "patternVector", size * plane.u()));
            break;
        case PatternKind::PolarArray:
            m_count = new QSpinBox(this);
            m_count->setObjectName("patternCount");
            m_count->setRange(2, 10000);
            m_count->setValue(4);
            form->addRow(tr("Count (with the original)"), m_count);
            form->addRow(tr("Axis point"),
                         vectorBoxes(this, m_point, "patternPoint", plane.origin()));
            form->addRow(tr("Axis direction"),
                         vectorBoxes(this, m_axis, "patternAxis", plane.normal()));
            m_angle = numberBox(this, "patternAngle", 360.0);
            form->addRow(tr("Total angle (deg)"), m_angle);
            break;
    }
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
    connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    form->addRow(buttons);
}

EntitySet PatternDialog::entities() const { return {namesIn(m_curves), namesIn(m_surfaces)}; }

bool PatternDialog::moves() const { return m_move && m_move->isChecked(); }

std::vector<Placement> PatternDialog::placements() const {
    switch (m_kind) {
        case PatternKind::CopyMove:
            if (m_angle->value() == 0.0) return {Placement::translation(vectorOf(m_vector))};
            // Translate first, then rotate about the (fixed) point: what the form reads.
            return {Placement::translation(vectorOf(m_vector))
                        .then(Placement::rotation(vectorOf(m_point), vectorOf(m_axis),
                                                  m_angle->value()))};
        case PatternKind::Mirror:
            return {Placement::mirror(vectorOf(m_point), vectorOf(m_axis))};
        case PatternKind::LinearArray:
            return linearArray(m_count->value(), vectorOf(m_vector));
        case PatternKind::PolarArray:
            return polarArray(m_count->value(), vectorOf(m_point), vectorOf(m_axis),
                              m_angle->value());
    }
    return {};
}

QString PatternDialog::description() const {
    const QString what = entitiesText(entities());
    switch (m_kind) {
        case PatternKind::CopyMove:
            return (moves() ? tr("Move %1") : tr("Copy %1")).arg(what);
        case PatternKind::Mirror:
            return tr("Mirror %1").arg(what);
        case PatternKind::LinearArray:
            return tr("Linear array (%1) of %2").arg(m_count->value()).arg(what);
        case PatternKind::PolarArray:
            return tr("Polar array (%1) of %2").arg(m_count->value()).arg(what);
    }
    return {};
}

DeleteDialog::DeleteDialog(const EntitySet& entities, const std::vector<Dependent>& dependents,
                           QWidget* parent)
    : QDialog(parent) {
    setObjectName("deleteDialog");
    setWindowTitle(tr("Delete"));
    QStringList labels;
    for (const auto& d : dependents) labels << QString::fromStdString(d.label);
    const QString what = entitiesText(entities);
    m_text = dependents.empty() ? tr("Deleting %1 deletes nothing else.").arg(what)
                                : tr("Deleting %1 also deletes: %2").arg(what, labels.join(", "));
    auto* layout = new QVBoxLayout(this);
    auto* label =
        new QLabel(dependents.empty() ? m_text : tr("Deleting %1 also deletes:").arg(what), this);
    label->setObjectName("deleteText");
    label->setWordWrap(true);
    layout->addWidget(label);
    if (!dependents.empty()) {
        auto* list = new QListWidget(this);
        list->setObjectName("deleteDependents");
        list->addItems(labels);
        layout->addWidget(list);
    }
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
    connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    layout->addWidget(buttons);
}

bool runPatternCommand(PatternKind kind, DocumentSession& session, const EntitySet& selected,
                       const WorkPlane& plane, const DialogRunner& run, QWidget* parent) {
    const QString title = kindTitle(kind);
    PatternDialog dialog(kind, selected, plane, 4.0 * plane.spacing, parent);
    if (run(dialog) != QDialog::Accepted) return false;
    const EntitySet entities = dialog.entities();
    if (entities.empty()) {
        session.report(
            MessageLevel::Warning,
            QObject::tr("%1: select or type the curves and surfaces to place").arg(title));
        return false;
    }
    std::vector<Placement> placements;
    try {
        placements = dialog.placements();
    } catch (const GeometryError& e) {
        session.report(MessageLevel::Error,
                       QObject::tr("%1: %2 (nothing was changed)").arg(title, e.what()));
        return false;
    }
    const QString text = dialog.description();
    const bool moves = dialog.moves();
    const bool changed = session.editIfItEvaluates(text, [&](EditableDocument& doc) {
        if (moves) {
            doc.moveEntities(entities, placements.at(0));
            return;
        }
        const NewEntities copies = placedCopies(doc.model(), entities, placements);
        doc.addEntities(copies.curves, copies.surfaces);
    });
    if (changed) session.report(MessageLevel::Info, text);
    return changed;
}

bool runDeleteCommand(DocumentSession& session, const EntitySet& entities, const DialogRunner& run,
                      QWidget* parent) {
    std::vector<Dependent> list;
    try {
        list = dependents(session.document().model(), entities);
    } catch (const ModelError& e) {
        session.report(MessageLevel::Error, QObject::tr("Delete: %1").arg(e.what()));
        return false;
    }
    DeleteDialog dialog(entities, list, parent);
    if (run(dialog) != QDialog::Accepted) return false;
    const bool changed = session.edit(QObject::tr("Delete %1").arg(entitiesText(entities)),
                                      [&](EditableDocument& doc) { doc.removeEntities(entities); });
    if (changed) session.report(MessageLevel::Info, dialog.text());
    return changed;
}

}  // namespace shellforge
