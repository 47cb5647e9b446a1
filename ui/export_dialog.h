#pragma once
// File > Export of a solver deck (.inp .bdf .fem): the element shape of the deck, which the
// export entry of a model file gives as "elements" (tri3, tri6, quad4, quad8).
#include <QDialog>

#include "io/fe_model.h"

class QComboBox;

namespace shellforge {

class ElementShapeDialog : public QDialog {
    Q_OBJECT

public:
    ElementShapeDialog(const QString& fileName, ElementShape initial, QWidget* parent = nullptr);
    ElementShape elements() const;

private:
    QComboBox* m_shape = nullptr;
};

}  // namespace shellforge
