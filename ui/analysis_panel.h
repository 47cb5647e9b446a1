#pragma once
// The analysis panel: the load case new loads go to (and the viewport draws), chosen or typed
// as a new name; what a support holds; the values of pressure, hydrostatic, gravity and force
// loads. Supports, pressures and picked forces are placed by a click in the viewport (the
// window's analysis tools call add*At; a support on a plane goes through the support dialog,
// its point from the click or typed); the others are added from here. Properties' Edit
// buttons come here too (edit*: the entry's values in a dialog, replaced in place). Every addition is one
// undoable edit writing "analysis" entries, checked by the model reader and resolved as the
// CLI resolves them (DocumentSession::editAnalysis), so a refused one changes nothing.
#include <QWidget>
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "dialog_runner.h"
#include "model/model.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLineEdit;
class QPushButton;
class QVBoxLayout;

namespace shellforge {

class DocumentSession;

class AnalysisPanel : public QWidget {
    Q_OBJECT

public:
    enum class Pick { Support, Pressure, Force };

    explicit AnalysisPanel(DocumentSession* session, QWidget* parent = nullptr);

    // The case loads are added to: the combo's text (LOAD1 when empty).
    std::string caseName() const;
    // Its index in the model's cases; past the last when it has no load yet.
    std::size_t caseIndex() const;
    void setCaseName(const QString& name);
    bool analysisShown() const;

    // What the tools add where the user clicked: a support of the chosen kind on the boundary
    // or trimming curve of `surface` nearest `near`; a pressure on the region of `surface`
    // holding the face nearest `near`; a force at the node nearest `point`.
    bool addSupportAt(const std::string& surface, const Vec3& near);
    // Whether the Add support tool places supports on a plane (the panel's "Where", or a
    // symmetry support) rather than on the curve clicked.
    bool supportsOnPlane() const;
    // A support on a plane: the support dialog, prefilled with what the panel holds, the
    // plane through `picked` (else the last plane's point) with the last plane's normal.
    bool addSupportOnPlane(const std::optional<Vec3>& picked);
    // The support dialog with support `index`'s values; accepted, it replaces it (one step).
    bool editSupport(std::size_t index);
    // The load dialog with load `loadIndex` of case `caseIndex`; accepted, it replaces it.
    bool editLoad(std::size_t caseIndex, std::size_t loadIndex);
    // With "whole surface" checked, all kept regions of `surface` (no `near` in the file).
    bool addPressureAt(const std::string& surface, const Vec3& near);
    bool addForceAt(const Vec3& point);
    bool addHydrostatic();
    bool addGravity();

    // Refills the case list from the model (keeping the chosen name).
    void rebuild();
    // How the support dialog is run (exec() when not set).
    void setDialogRunner(DialogRunner runner) { m_dialogRunner = std::move(runner); }

signals:
    // A "pick" button: the window switches to that tool.
    void pickRequested(Pick pick);
    void caseChanged(std::size_t caseIndex);
    void analysisShownChanged(bool shown);
    // A support was added (by a click or the dialog): its index; the window selects it.
    void supportAdded(int index);
    // The support's "On" changed (curve or plane): the tool's prompt changes with it.
    void supportPlaceChanged(bool onPlane);

private:
    void addPickedGroups(QWidget* content, QVBoxLayout* layout);
    void addTypedGroups(QWidget* content, QVBoxLayout* layout);
    std::optional<SupportSpec> supportKind();
    bool addSupport(const SupportSpec& support, const QString& where);
    int runDialog(QDialog& dialog);
    std::vector<std::string> supportSurfaceNames() const;
    bool addLoad(const QString& text, const LoadSpec& load);

    DocumentSession* m_session;
    QComboBox* m_case = nullptr;
    QComboBox* m_supportKind = nullptr;
    QLineEdit* m_dofs = nullptr;
    QComboBox* m_supportPlace = nullptr;
    QPushButton* m_pickSupport = nullptr;
    // The plane of the last plane support, to start the next one from.
    Vec3 m_planePoint = Vec3::Zero();
    Vec3 m_planeNormal = Vec3(0, 0, 1);
    QDoubleSpinBox* m_pressure = nullptr;
    QCheckBox* m_pressureWhole = nullptr;
    QDoubleSpinBox* m_waterLevel = nullptr;
    QDoubleSpinBox* m_waterDensity = nullptr;
    QDoubleSpinBox* m_waterG = nullptr;
    std::array<QDoubleSpinBox*, 3> m_gravity{};
    std::array<QDoubleSpinBox*, 3> m_forcePoint{};
    std::array<QDoubleSpinBox*, 3> m_force{};
    QCheckBox* m_show = nullptr;
    DialogRunner m_dialogRunner;
};

}  // namespace shellforge
