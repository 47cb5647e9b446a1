#include "model_tree.h"

#include <QHeaderView>
#include <QScrollBar>
#include <QSet>
#include <QSignalBlocker>

#include "model/document.h"
#include "analysis_text.h"
#include "model/model.h"

namespace shellforge {

namespace {

enum Role { KindRole = Qt::UserRole, NameRole, NumberRole, CaseRole };

QString point(const Vec3& p) {
    return QString("(%1, %2, %3)")
        .arg(p.x(), 0, 'g', 6)
        .arg(p.y(), 0, 'g', 6)
        .arg(p.z(), 0, 'g', 6);
}

QString qs(std::string_view s) { return QString::fromUtf8(s.data(), qsizetype(s.size())); }

// "a x b" for an intersection, "surface near (x, y, z)" for a region operation, "surface, out"
// for an extrusion.
QString operationDetail(const OperationSpec& spec) {
    return std::visit(
        Overloaded{
            [](const IntersectSpec& op) { return QString::fromStdString(op.surfaces[0] + " x " + op.surfaces[1]); },
            [](const RemoveRegionSpec& op) {
                return QString::fromStdString(op.surface) + ModelTree::tr(" near ") + point(op.near);
            },
            [](const KeepRegionSpec& op) {
                return QString::fromStdString(op.surface) + ModelTree::tr(" near ") + point(op.near);
            },
            [](const BooleanSpec& op) {
                const char* sign = op.operation == BooleanOperation::Union          ? " u "
                                   : op.operation == BooleanOperation::Intersection ? " n "
                                                                               : " - ";
                return QString::fromStdString(op.result + " = " + op.surfaces[0] + sign + op.surfaces[1]);
            },
            [](const SetAttributesSpec& op) {
                return QString::fromStdString(op.surface) + ModelTree::tr(" near ") + point(op.near);
            },
            [](const ExtrudeSpec& op) { return QString::fromStdString(op.surface) + ", " + qs(kindName(op.direction)); },
            [](const RemeshSpec& op) {
                return QString::fromStdString(op.surface) + ModelTree::tr(" near ") + point(op.near) +
                       ModelTree::tr(", size %1").arg(op.size.defaultSize);
            },
        },
        spec);
}

QTreeWidgetItem* makeItem(QTreeWidgetItem* parent, const QString& text, const QString& detail,
                          Selection::Kind kind, const std::string& name, int number) {
    auto* item = new QTreeWidgetItem(parent, QStringList{text, detail});
    item->setData(0, KindRole, int(kind));
    item->setData(0, NameRole, QString::fromStdString(name));
    item->setData(0, NumberRole, number);
    return item;
}

}  // namespace

ModelTree::ModelTree(QWidget* parent) : QTreeWidget(parent) {
    setObjectName("modelTree");
    setColumnCount(2);
    setHeaderLabels({tr("Entity"), tr("Details")});
    header()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
    setSelectionMode(QAbstractItemView::SingleSelection);
    setUniformRowHeights(true);
    m_curves = new QTreeWidgetItem(this, QStringList{tr("Curves")});
    m_surfaces = new QTreeWidgetItem(this, QStringList{tr("Surfaces")});
    m_operations = new QTreeWidgetItem(this, QStringList{tr("Operations")});
    m_analysis = new QTreeWidgetItem(this, QStringList{tr("Analysis")});
    for (auto* group : {m_curves, m_surfaces, m_operations, m_analysis}) {
        group->setData(0, KindRole, int(Selection::Kind::None));
        group->setExpanded(true);
    }
    // Selecting the group shows the analysis totals in Properties.
    m_analysis->setData(0, KindRole, int(Selection::Kind::Analysis));
    // No current item is never the user's choice: it is what deleting rows leaves.
    connect(this, &QTreeWidget::currentItemChanged, this, [this](QTreeWidgetItem* item) {
        if (!m_updating && item) emit selectionChangedByUser(selectionOf(item));
    });
}

void ModelTree::rebuild(const Model& model, const Evaluation* evaluation,
                        const Selection& selection) {
    m_updating = true;
    // An edit rebuilds the rows: the user's expanded rows and scroll position survive it.
    QSet<QString> expanded;
    for (auto* group : {m_curves, m_surfaces, m_operations, m_analysis})
        for (int i = 0; i < group->childCount(); ++i)
            if (group->child(i)->isExpanded()) expanded.insert(rowKey(group->child(i)));
    const int scroll = verticalScrollBar()->value();
    for (auto* group : {m_curves, m_surfaces, m_operations, m_analysis}) qDeleteAll(group->takeChildren());

    for (const auto& c : model.curves) {
        makeItem(
            m_curves, QString::fromStdString(c.name),
            tr("%1, %2 segments").arg(qs(kindName(c.kind))).arg(curveSegmentCount(c)),
            Selection::Kind::Curve, c.name, -1);
    }
    // Surfaces of the model, then the Booleans' results (which only the evaluation holds).
    int surfaceRows = 0;
    for (const std::string& name : allSurfaceNames(model)) {
        const SurfaceSpec* spec = model.findSurface(name);
        QString detail = spec ? qs(kindName(spec->kind)) : tr("mesh (boolean result)");
        addSurfaceRow(name, detail, evaluation ? evaluation->findSurface(name) : nullptr);
        ++surfaceRows;
    }
    for (std::size_t i = 0; i < model.operations.size(); ++i) {
        const OperationSpec& op = model.operations[i];
        makeItem(m_operations, tr("%1. %2").arg(i + 1).arg(qs(operationName(op))), operationDetail(op),
                 Selection::Kind::Operation, {}, int(i));
    }
    addAnalysisRows(model);
    m_curves->setText(1, tr("%1").arg(model.curves.size()));
    m_surfaces->setText(1, tr("%1").arg(surfaceRows));
    m_operations->setText(1, tr("%1").arg(model.operations.size()));
    for (auto* group : {m_curves, m_surfaces, m_operations, m_analysis})
        for (int i = 0; i < group->childCount(); ++i)
            if (expanded.contains(rowKey(group->child(i))) || group == m_analysis) group->child(i)->setExpanded(true);
    m_updating = false;
    showSelection(selection, /*scroll=*/false);
    verticalScrollBar()->setValue(scroll);
}

void ModelTree::addSurfaceRow(const std::string& name, QString detail, const EvaluatedSurface* es) {
    // The counts the report gives: live faces, the surface's over its kept regions.
    const FaceCounts counts = es ? faceCounts(es->mesh) : FaceCounts{};
    if (es) detail += tr(", %1 faces").arg(counts.kept);
    auto* item = makeItem(m_surfaces, QString::fromStdString(name), detail, Selection::Kind::Surface, name, -1);
    if (!es) return;
    for (std::size_t r = 0; r < es->mesh.regions().size(); ++r) {
        const Region& region = es->mesh.regions()[r];
        QString info = tr("%1 faces").arg(counts.regionFaces[r]);
        if (region.attributes.material) info += ", " + QString::fromStdString(*region.attributes.material);
        if (region.attributes.thickness) info += tr(", t = %1").arg(*region.attributes.thickness);
        if (region.removed) info += tr(", removed");
        makeItem(item, tr("region %1").arg(region.id), info, Selection::Kind::Region, name, region.id);
    }
}

void ModelTree::addAnalysisRows(const Model& model) {
    const AnalysisSpec a = model.analysis.value_or(AnalysisSpec{});
    for (std::size_t i = 0; i < a.supports.size(); ++i)
        makeItem(m_analysis, tr("support %1").arg(i + 1), supportText(a.supports[i]), Selection::Kind::Support, {},
                 int(i));
    for (std::size_t c = 0; c < a.cases.size(); ++c) {
        const LoadCaseSpec& loadCase = a.cases[c];
        auto* caseItem = makeItem(m_analysis, tr("case %1").arg(QString::fromStdString(loadCase.name)),
                                  tr("%1 loads").arg(loadCase.loads.size()), Selection::Kind::Analysis, loadCase.name,
                                  int(c));
        for (std::size_t l = 0; l < loadCase.loads.size(); ++l) {
            const LoadSpec& load = loadCase.loads[l];
            auto* item = makeItem(caseItem, tr("%1. %2").arg(l + 1).arg(loadKindText(load)), loadText(load),
                                  Selection::Kind::Load, loadCase.name, int(l));
            item->setData(0, CaseRole, int(c));
        }
    }
    m_analysis->setText(1, tr("%1 supports, %2 cases").arg(a.supports.size()).arg(a.cases.size()));
}

QString ModelTree::rowKey(const QTreeWidgetItem* item) {
    return QString("%1/%2/%3")
        .arg(item->data(0, KindRole).toInt())
        .arg(item->data(0, NameRole).toString())
        .arg(item->data(0, NumberRole).toInt());
}

QTreeWidgetItem* ModelTree::itemFor(const Selection& selection) const {
    Selection s = selection;
    if (s.kind == Selection::Kind::CurvePoint) s = Selection::curve(s.name);
    QTreeWidgetItem* group = s.isCurveLike()                        ? m_curves
                             : s.kind == Selection::Kind::Operation ? m_operations
                             : s.isAnalysisLike()                   ? m_analysis
                                                                    : m_surfaces;
    if (s.kind == Selection::Kind::None) return nullptr;
    if (s.kind == Selection::Kind::Analysis) return m_analysis;
    if (s.kind == Selection::Kind::Load) {
        for (int i = 0; i < group->childCount(); ++i) {
            QTreeWidgetItem* caseItem = group->child(i);
            if (caseItem->data(0, KindRole).toInt() != int(Selection::Kind::Analysis) ||
                caseItem->data(0, NumberRole).toInt() != s.loadCase)
                continue;
            for (int j = 0; j < caseItem->childCount(); ++j)
                if (caseItem->child(j)->data(0, NumberRole).toInt() == s.index) return caseItem->child(j);
        }
        return nullptr;
    }
    for (int i = 0; i < group->childCount(); ++i) {
        QTreeWidgetItem* item = group->child(i);
        if (s.kind == Selection::Kind::Operation || s.kind == Selection::Kind::Support) {
            if (item->data(0, KindRole).toInt() == int(s.kind) && item->data(0, NumberRole).toInt() == s.index)
                return item;
            continue;
        }
        if (item->data(0, NameRole).toString().toStdString() != s.name) continue;
        if (s.kind != Selection::Kind::Region) return item;
        for (int j = 0; j < item->childCount(); ++j)
            if (item->child(j)->data(0, NumberRole).toInt() == s.region) return item->child(j);
        return item;
    }
    return nullptr;
}

void ModelTree::showSelection(const Selection& selection, bool scroll) {
    m_updating = true;
    QTreeWidgetItem* item = itemFor(selection);
    if (item) {
        setCurrentItem(item);
        if (scroll) scrollToItem(item);
    } else {
        setCurrentItem(nullptr);
        clearSelection();
    }
    m_updating = false;
}

Selection ModelTree::currentSelection() const { return selectionOf(currentItem()); }

Selection ModelTree::selectionOf(const QTreeWidgetItem* item) {
    if (!item) return Selection::none();
    Selection s;
    s.kind = Selection::Kind(item->data(0, KindRole).toInt());
    s.name = item->data(0, NameRole).toString().toStdString();
    const int number = item->data(0, NumberRole).toInt();
    if (s.kind == Selection::Kind::Region) s.region = number;
    if (s.kind == Selection::Kind::Operation || s.kind == Selection::Kind::Support) s.index = number;
    if (s.kind == Selection::Kind::Load) return Selection::load(item->data(0, CaseRole).toInt(), number);
    // A case row or the group: the analysis as a whole.
    if (s.kind == Selection::Kind::Analysis) return Selection::analysis();
    return s;
}

}  // namespace shellforge
