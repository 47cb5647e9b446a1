#pragma once
// Edit > Copy/Move..., Mirror..., Linear array..., Polar array... and Delete of curves and
// surfaces: the small dialogs and the commands that run them. The dialogs read typed values
// only (prefilled from the work plane: mirror plane = work plane, polar axis = its normal
// through its origin); the placements, names and dependents come from core
// (model/model_patterns.h), and each command is one undo step through DocumentSession.
#include <QDialog>
#include <QString>
#include <array>
#include <vector>

#include "dialog_runner.h"
#include "model/model_patterns.h"
#include "model/work_plane.h"

class QCheckBox;
class QDoubleSpinBox;
class QLineEdit;
class QListWidget;
class QSpinBox;

namespace shellforge {

class DocumentSession;

enum class PatternKind { CopyMove, Mirror, LinearArray, PolarArray };

class PatternDialog : public QDialog {
    Q_OBJECT

public:
    // `entities`: prefilled into the "Curves" and "Surfaces" boxes (names separated by commas
    // or blanks; the user may add more). `size`: the prefilled step of copies and linear arrays,
    // along the work plane's u axis.
    PatternDialog(PatternKind kind, const EntitySet& entities, const WorkPlane& plane, double size,
                  QWidget* parent = nullptr);

    PatternKind kind() const { return m_kind; }
    // The names typed, in order, each once.
    EntitySet entities() const;
    // Copy/Move: whether the entities move instead of being copied.
    bool moves() const;
    // The placements of the new copies (one for Copy, Mirror and Move; count - 1 for arrays).
    // Throws GeometryError with the typed value at fault (a zero axis, count < 2, ...).
    std::vector<Placement> placements() const;
    // "Polar array (4) of column", for the undo stack and the messages.
    QString description() const;

private:
    PatternKind m_kind;
    QLineEdit* m_curves = nullptr;
    QLineEdit* m_surfaces = nullptr;
    std::array<QDoubleSpinBox*, 3> m_vector{}, m_point{}, m_axis{};
    QDoubleSpinBox* m_angle = nullptr;
    QSpinBox* m_count = nullptr;
    QCheckBox* m_move = nullptr;
};

// The confirmation of a deletion: what goes with the entities, one line per dependent.
class DeleteDialog : public QDialog {
    Q_OBJECT

public:
    DeleteDialog(const EntitySet& entities, const std::vector<Dependent>& dependents,
                 QWidget* parent = nullptr);
    // "Deleting column also deletes: operations[2] intersect column/pontoon, analysis.supports[0]"
    // (or "Deleting column deletes nothing else.").
    QString text() const { return m_text; }

private:
    QString m_text;
};

// "column, curve c_left": the entities for messages.
QString entitiesText(const EntitySet& entities);

// Runs the pattern dialog (through `run`) and applies it as one undo step, kept only if the
// model evaluates with it; a refused input is reported through the session's messages and
// changes nothing. Returns whether the model changed.
bool runPatternCommand(PatternKind kind, DocumentSession& session, const EntitySet& selected,
                       const WorkPlane& plane, const DialogRunner& run, QWidget* parent);
// Lists the dependents in a DeleteDialog (through `run`); on OK deletes the entities and them as
// one undo step. Returns whether the model changed.
bool runDeleteCommand(DocumentSession& session, const EntitySet& entities, const DialogRunner& run,
                      QWidget* parent);

}  // namespace shellforge
