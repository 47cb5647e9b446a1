#include "export_dialog.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QFormLayout>
#include <QLabel>
#include <QVBoxLayout>

#include "model/kinds.h"

namespace shellforge {

namespace {

struct ShapeItem {
    ElementShape shape;
    const char* text;
};
// In the file's words first: the README and the model file name them so.
constexpr ShapeItem kShapes[] = {
    {ElementShape::Tri3, QT_TRANSLATE_NOOP("ElementShapeDialog", "3-node triangles (S3, CTRIA3)")},
    {ElementShape::Tri6, QT_TRANSLATE_NOOP("ElementShapeDialog", "6-node triangles (S6, CTRIA6)")},
    {ElementShape::Quad4, QT_TRANSLATE_NOOP("ElementShapeDialog", "4-node quads where the grid is structured (S4, CQUAD4)")},
    {ElementShape::Quad8, QT_TRANSLATE_NOOP("ElementShapeDialog", "8-node quads where the grid is structured (S8R, CQUAD8)")},
};

}  // namespace

ElementShapeDialog::ElementShapeDialog(const QString& fileName, ElementShape initial, DeckLoads initialLoads,
                                       QWidget* parent)
    : QDialog(parent) {
    setObjectName("elementShapeDialog");
    setWindowTitle(tr("Export %1").arg(fileName));
    m_shape = new QComboBox(this);
    m_shape->setObjectName("elementShape");
    for (const ShapeItem& item : kShapes) {
        const std::string_view name = kindName(item.shape);
        m_shape->addItem(QString("%1: %2").arg(QString::fromUtf8(name.data(), qsizetype(name.size())), tr(item.text)),
                         int(item.shape));
    }
    m_shape->setCurrentIndex(m_shape->findData(int(initial)));
    m_loads = new QComboBox(this);
    m_loads->setObjectName("deckLoads");
    m_loads->addItem(tr("element: pressures and gravity as element loads (*DLOAD, PLOAD4, GRAV)"), int(DeckLoads::Element));
    m_loads->addItem(tr("nodal: their equivalent nodal forces (*CLOAD, FORCE), exactly the report's totals"),
                     int(DeckLoads::Nodal));
    m_loads->setCurrentIndex(m_loads->findData(int(initialLoads)));
    auto* note = new QLabel(tr("Quads replace the triangle pairs of the structured grid; triangles stay "
                               "where operations re-meshed. Second-order elements have their mid-side "
                               "nodes on the exact surface."),
                            this);
    note->setWordWrap(true);
    auto* form = new QFormLayout;
    form->addRow(tr("Elements"), m_shape);
    form->addRow(tr("Loads"), m_loads);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
    connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    auto* layout = new QVBoxLayout(this);
    layout->addLayout(form);
    layout->addWidget(note);
    layout->addWidget(buttons);
}

ElementShape ElementShapeDialog::elements() const { return ElementShape(m_shape->currentData().toInt()); }
DeckLoads ElementShapeDialog::loads() const { return DeckLoads(m_loads->currentData().toInt()); }

}  // namespace shellforge
