#include "materials_panel.h"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QLineEdit>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include "document_session.h"

namespace shellforge {

namespace {

enum Column { NameColumn, EColumn, NuColumn, RhoColumn, YieldColumn, ColumnCount };

QString number(const std::optional<double>& x) { return x ? QString::number(*x, 'g', 10) : QString(); }

}  // namespace

MaterialsPanel::MaterialsPanel(DocumentSession* session, QWidget* parent)
    : QWidget(parent), m_session(session) {
    setObjectName("materialsPanel");
    m_table = new QTableWidget(0, ColumnCount, this);
    m_table->setObjectName("materialsTable");
    m_table->setHorizontalHeaderLabels({tr("Name"), tr("E"), tr("nu"), tr("rho"), tr("yield")});
    m_table->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    m_table->verticalHeader()->hide();
    m_table->setSelectionBehavior(QAbstractItemView::SelectRows);
    m_table->setSelectionMode(QAbstractItemView::SingleSelection);
    m_table->setToolTip(tr("E > 0, -1 < nu < 0.5; rho (needed by gravity) and yield may be left empty"));
    m_newName = new QLineEdit(this);
    m_newName->setObjectName("newMaterialName");
    m_newName->setPlaceholderText(tr("new material name"));
    auto* add = new QPushButton(tr("Add"), this);
    add->setObjectName("addMaterial");
    m_remove = new QPushButton(tr("Remove"), this);
    m_remove->setObjectName("removeMaterial");
    auto* row = new QHBoxLayout;
    row->addWidget(m_newName, 1);
    row->addWidget(add);
    row->addWidget(m_remove);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    layout->addWidget(m_table, 1);
    layout->addLayout(row);

    connect(add, &QPushButton::clicked, this, [this] {
        if (addMaterial(m_newName->text().trimmed())) m_newName->clear();
    });
    connect(m_newName, &QLineEdit::returnPressed, add, &QPushButton::click);
    connect(m_remove, &QPushButton::clicked, this, &MaterialsPanel::removeSelected);
    connect(m_table, &QTableWidget::cellChanged, this, &MaterialsPanel::cellEdited);
    // Queued: the edit may come from cellChanged, whose item a rebuild would delete under it.
    connect(session, &DocumentSession::evaluated, this, &MaterialsPanel::rebuild, Qt::QueuedConnection);
    rebuild();
}

void MaterialsPanel::rebuild() {
    m_updating = true;
    const auto& materials = m_session->document().model().materials;
    const int current = m_table->currentRow();
    m_table->setRowCount(int(materials.size()));
    for (int r = 0; r < int(materials.size()); ++r) {
        const MaterialSpec& m = materials[std::size_t(r)];
        const QString cells[ColumnCount] = {QString::fromStdString(m.name), number(m.youngsModulus),
                                            number(m.poissonRatio), number(m.density), number(m.yieldStress)};
        for (int c = 0; c < ColumnCount; ++c) {
            auto* item = new QTableWidgetItem(cells[c]);
            // Renaming would have to follow every set_attributes naming it: add a new one instead.
            if (c == NameColumn) item->setFlags(item->flags() & ~Qt::ItemIsEditable);
            m_table->setItem(r, c, item);
        }
    }
    if (current >= 0 && current < m_table->rowCount()) m_table->selectRow(current);
    m_remove->setEnabled(!materials.empty());
    m_updating = false;
}

bool MaterialsPanel::addMaterial(const QString& name) {
    // S355 structural steel: a starting point the analyst edits in the table.
    const MaterialSpec steel{name.toStdString(), 2.1e11, 0.3, 7850.0, 3.55e8};
    if (m_session->document().model().findMaterial(steel.name)) {
        m_session->report(MessageLevel::Warning, tr("Material %1 exists already: edit it in the table").arg(name));
        return false;
    }
    return m_session->editAnalysis(tr("Add material %1").arg(name),
                                   [&](EditableDocument& d) { d.setMaterial(steel); });
}

void MaterialsPanel::cellEdited(int row, int column) {
    if (m_updating) return;
    const auto& materials = m_session->document().model().materials;
    if (row < 0 || std::size_t(row) >= materials.size() || column == NameColumn) return;
    MaterialSpec m = materials[std::size_t(row)];
    const QString text = m_table->item(row, column)->text().trimmed();
    bool ok = true;
    const double value = text.toDouble(&ok);
    const bool optional = column == RhoColumn || column == YieldColumn;
    const QString name = QString::fromStdString(m.name);
    if (!ok && !(optional && text.isEmpty())) {
        m_session->report(MessageLevel::Error, tr("Set material %1: \"%2\" is not a number").arg(name, text));
        QMetaObject::invokeMethod(this, &MaterialsPanel::rebuild, Qt::QueuedConnection);
        return;
    }
    switch (column) {
        case EColumn: m.youngsModulus = value; break;
        case NuColumn: m.poissonRatio = value; break;
        case RhoColumn: m.density = text.isEmpty() ? std::nullopt : std::optional<double>(value); break;
        case YieldColumn: m.yieldStress = text.isEmpty() ? std::nullopt : std::optional<double>(value); break;
        default: return;
    }
    // A refused value leaves the model as it was: the table shows that again.
    if (!m_session->editAnalysis(tr("Set material %1").arg(name), [&](EditableDocument& d) { d.setMaterial(m); }))
        QMetaObject::invokeMethod(this, &MaterialsPanel::rebuild, Qt::QueuedConnection);
}

void MaterialsPanel::removeSelected() {
    const auto& materials = m_session->document().model().materials;
    const int row = m_table->currentRow();
    if (row < 0 || std::size_t(row) >= materials.size()) return;
    const std::string name = materials[std::size_t(row)].name;
    m_session->editAnalysis(tr("Remove material %1").arg(QString::fromStdString(name)),
                            [&](EditableDocument& d) { d.removeMaterial(name); });
}

}  // namespace shellforge
