#pragma once
// File > Export of a solver deck (.inp .bdf .fem): the element shape of the deck and how it
// carries pressures and gravity, which the export entry of a model file gives as "elements"
// (tri3, tri6, quad4, quad8) and "loads" (element, nodal).
#include <QDialog>

#include "io/fe_model.h"

class QComboBox;

namespace shellforge {

class ElementShapeDialog : public QDialog {
    Q_OBJECT

public:
    ElementShapeDialog(const QString& fileName, ElementShape initial, DeckLoads initialLoads,
                       QWidget* parent = nullptr);
    ElementShape elements() const;
    DeckLoads loads() const;

private:
    QComboBox* m_shape = nullptr;
    QComboBox* m_loads = nullptr;
};

}  // namespace shellforge
