#pragma once
// The materials panel: the model's "materials" as a table (name, E, nu, rho, yield), each
// cell editable; Add and Remove. Every change is one undoable edit through the
// DocumentSession, checked by the model reader, so a refused value gets the file's message in
// Messages and changes nothing. The table is rebuilt from the model after each evaluation.
#include <QWidget>

class QLineEdit;
class QPushButton;
class QTableWidget;

namespace shellforge {

class DocumentSession;

class MaterialsPanel : public QWidget {
    Q_OBJECT

public:
    explicit MaterialsPanel(DocumentSession* session, QWidget* parent = nullptr);

    QTableWidget* table() const { return m_table; }
    // Adds a material named `name` with steel's values (S355), to be edited in the table.
    bool addMaterial(const QString& name);
    void rebuild();

private:
    void cellEdited(int row, int column);
    void removeSelected();

    DocumentSession* m_session;
    QTableWidget* m_table = nullptr;
    QLineEdit* m_newName = nullptr;
    QPushButton* m_remove = nullptr;
    bool m_updating = false;
};

}  // namespace shellforge
