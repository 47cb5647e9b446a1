#include "analysis_text.h"

#include <QCoreApplication>
#include <QRegularExpression>
#include <QStringList>

namespace shellforge {

namespace {
QString tr(const char* text) { return QCoreApplication::translate("AnalysisText", text); }
QString qs(const std::string& s) { return QString::fromStdString(s); }
}  // namespace

QString vectorText(const Vec3& v) {
    return QString("(%1, %2, %3)").arg(v.x(), 0, 'g', 6).arg(v.y(), 0, 'g', 6).arg(v.z(), 0, 'g', 6);
}

QString supportKindText(const SupportSpec& support) {
    switch (support.kind) {
        case SupportKind::Fixed: return tr("fixed");
        case SupportKind::Pinned: return tr("pinned");
        case SupportKind::Symmetry: return tr("symmetry");
        case SupportKind::Dofs: break;
    }
    return tr("dofs %1").arg(dofsText(support.dofs));
}

QString dofsText(const std::array<bool, 6>& dofs) {
    QStringList list;
    for (int k = 0; k < 6; ++k)
        if (dofs[std::size_t(k)]) list << QString::number(k + 1);
    return list.join(' ');
}

std::optional<std::array<bool, 6>> dofsFromText(const QString& text, QString* bad) {
    std::array<bool, 6> dofs{};
    for (const QString& word : text.split(QRegularExpression("[\\s,]+"), Qt::SkipEmptyParts)) {
        bool ok = false;
        const int dof = word.toInt(&ok);
        if (!ok || dof < 1 || dof > 6) {
            if (bad) *bad = word;
            return std::nullopt;
        }
        dofs[std::size_t(dof - 1)] = true;
    }
    return dofs;
}

QString supportText(const SupportSpec& support) {
    if (support.onPlane || support.kind == SupportKind::Symmetry)
        return tr("%1, plane through %2 normal %3")
            .arg(supportKindText(support), vectorText(support.planePoint), vectorText(support.planeNormal));
    return tr("%1, %2 near %3").arg(supportKindText(support), qs(support.surface), vectorText(support.near));
}

QString loadKindText(const LoadSpec& load) {
    switch (load.kind) {
        case LoadKind::Pressure: return tr("pressure");
        case LoadKind::Hydrostatic: return tr("hydrostatic");
        case LoadKind::Gravity: return tr("gravity");
        case LoadKind::Force: return tr("force");
    }
    return {};
}

QString loadText(const LoadSpec& load) {
    switch (load.kind) {
        case LoadKind::Pressure:
            return load.near ? tr("%1 on %2 near %3").arg(load.value, 0, 'g', 6).arg(qs(load.surface), vectorText(*load.near))
                             : tr("%1 on all of %2").arg(load.value, 0, 'g', 6).arg(qs(load.surface));
        case LoadKind::Hydrostatic:
            return tr("water at z = %1, density %2, g %3").arg(load.waterLevel, 0, 'g', 6).arg(load.density, 0, 'g', 6).arg(load.g, 0, 'g', 6);
        case LoadKind::Gravity: return tr("acceleration %1").arg(vectorText(load.acceleration));
        case LoadKind::Force: return tr("%1 at %2").arg(vectorText(load.force), vectorText(load.point));
    }
    return {};
}

}  // namespace shellforge
