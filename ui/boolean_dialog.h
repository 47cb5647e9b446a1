#pragma once
// The Boolean tool's dialog: two surfaces A and B (prefilled from the viewport picks, either
// changeable), the four candidate results A u B, A n B, A - B and B - A side by side, each a
// preview with its volume, face count and closed flag, and the new surface's name. The
// candidates are core's booleanMeshes on the kept faces of the evaluated meshes, exactly what
// the `boolean` operation will compute; the dialog only shows them and builds the spec.
#include <QDialog>
#include <QString>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "model/document.h"

class QButtonGroup;
class QComboBox;
class QDialogButtonBox;
class QLabel;
class QLineEdit;
class QToolButton;

namespace shellforge {

struct BooleanCandidate {
    BooleanOperation operation = BooleanOperation::Union;
    bool swapped = false;  // B - A: a difference with the surfaces swapped
    QString title;         // "A ∪ B" with the surfaces' names
    std::optional<BooleanResult> result;  // its mesh kept for the preview
    QString error;                        // why booleanMeshes refused, if it did
};

class BooleanDialog : public QDialog {
    Q_OBJECT

public:
    // `evaluation` and `model` must outlive the dialog (it is modal: nothing edits them).
    BooleanDialog(const Evaluation& evaluation, const Model& model, const std::string& a, const std::string& b,
                  QWidget* parent = nullptr);

    static constexpr int kCandidates = 4;  // union, intersection, A - B, B - A
    // Recomputes the candidates for surfaces a and b (names of the evaluation's surfaces).
    void setSurfaces(const std::string& a, const std::string& b);
    const BooleanCandidate& candidate(int index) const { return m_candidates[std::size_t(index)]; }
    QImage preview(int index) const;
    // Selects candidate `index` (its button) and proposes a result name for it unless the user
    // typed one.
    void choose(int index);
    int chosen() const { return m_chosen; }
    void setResultName(const QString& name);
    QString resultName() const;
    // The operation the choice stands for (B - A: difference of [b, a]); nothing until a
    // candidate that computed is chosen and the name is usable.
    std::optional<BooleanSpec> spec() const;

private:
    void computeCandidates();
    void showCandidate(int index);
    void updateAcceptance();
    std::string proposedName(int index) const;

    const Evaluation& m_evaluation;
    const Model& m_model;
    std::string m_a, m_b;
    std::array<BooleanCandidate, kCandidates> m_candidates;
    std::array<QToolButton*, kCandidates> m_buttons{};
    std::array<QLabel*, kCandidates> m_captions{};
    std::array<QImage, kCandidates> m_previews;
    QComboBox* m_surfaceA = nullptr;
    QComboBox* m_surfaceB = nullptr;
    QButtonGroup* m_group = nullptr;
    QLineEdit* m_name = nullptr;
    QLabel* m_problem = nullptr;
    QDialogButtonBox* m_box = nullptr;
    int m_chosen = -1;
    bool m_nameEdited = false;
};

}  // namespace shellforge
