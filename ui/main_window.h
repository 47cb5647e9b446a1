#pragma once
// The top-level window: the viewport in the centre; docks for the model tree, the properties
// of the selection, the quality histogram and the messages; File, Edit, View and Tools menus
// and a toolbar. It wires these to one DocumentSession and keeps the selection in step
// between the viewport, the tree and the panels.
#include <QMainWindow>
#include <QString>
#include <QTimer>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>

#include "camera.h"
#include "dialog_runner.h"
#include "document_session.h"
#include "selection.h"

class QAction;
class QActionGroup;
class QLabel;
class QMenu;
class QDockWidget;

namespace shellforge {

class ViewportWidget;
class ModelTree;
class PropertiesPanel;
class QualityPanel;
class MessagesPanel;
class MaterialsPanel;
class AnalysisPanel;
class CreationPanel;
struct ViewportPick;
struct SketchStroke;

// The last three place analysis entries by a click: a support on the boundary or trimming
// curve nearest the click, a pressure on the region clicked, a force at the point clicked.
// Boolean: pick A, then B; the dialog shows the four results to choose from. (Last in the enum
// so the tools' object names, "tool<n>", stay as they were; it sits next to Intersect.)
// The creation tools (Line ... Coons) come last for the same reason; the Create panel holds
// their state (CreationPanel).
enum class Tool { Select, Drag, Intersect, RemoveRegion, SetAttributes, Sketch, AddSupport, AddPressure, AddForce, Boolean,
                  KeepRegion, Line, Arc, ArcThreePoints, Polyline, Spline, Coons, Bezier, Nurbs };

class MainWindow : public QMainWindow {
    Q_OBJECT

public:
    explicit MainWindow(QWidget* parent = nullptr);
    ~MainWindow() override;

    DocumentSession* session() const { return m_session; }
    ViewportWidget* viewport() const { return m_viewport; }
    ModelTree* modelTree() const { return m_tree; }
    PropertiesPanel* propertiesPanel() const { return m_properties; }
    QualityPanel* qualityPanel() const { return m_quality; }
    MessagesPanel* messagesPanel() const { return m_messages; }
    MaterialsPanel* materialsPanel() const { return m_materials; }
    AnalysisPanel* analysisPanel() const { return m_analysis; }
    CreationPanel* creationPanel() const { return m_creation; }
    QAction* quitAction() const { return m_quitAction; }
    // Permanent status bar text: the GL version once initialized, or the failure.
    QString glStatusText() const;

    // File operations without dialogs (the menu actions ask for the path, then call these).
    // Failures are reported in the messages panel; the window stays as it was.
    bool openFile(const QString& path);
    bool saveFile(const QString& path);
    // Format from the extension: obj, stl, vtk, msh, or a solver deck (inp, bdf, fem), whose
    // element shape is `elements`, or, when not given, asked for (askElementShape) with how the
    // deck carries its loads; given, the loads are those of the model's export of that extension.
    bool exportMesh(const QString& path, std::optional<ElementShape> elements = std::nullopt);
    // Adds the faceted file at `path` (STL, OBJ, OFF, PLY, VRML, DXF) as a surface of kind mesh,
    // named after the file, its path relative to the model file's folder when the model has
    // one. Refused (messages panel, nothing changed) when the file cannot be read.
    bool importFacetedFile(const QString& path);
    void newFile();
    // The Boolean dialog for surfaces a and b (either changeable there, both names of the
    // evaluation shown): the chosen candidate becomes one undoable `boolean` operation, kept
    // only if the model evaluates with it. Returns whether it was added.
    bool runBooleanDialog(const std::string& a, const std::string& b);
    // The primitive dialog (plane, cylinder, cone, sphere, torus) prefilled from the work plane
    // and the last point clicked or typed, run by runDialog(); the surface becomes one undoable
    // step, kept only if the model evaluates with it (else the message, nothing changed).
    // Returns whether it was added.
    bool addPrimitive(SurfaceKind kind);
    // A primitive placed by clicks (the Create panel's Plane... to Torus... buttons): its values
    // in the primitive dialog for correction (run by runDialog()), then one undoable step kept
    // only if the model evaluates with it; the new surface is then selected with its handles
    // shown (Select tool). Returns whether it was added.
    bool addPlacedPrimitive(const SurfaceSpec& placed);

    void setTool(Tool tool);
    Tool tool() const { return m_tool; }
    const Selection& selection() const { return m_selection; }
    void setSelection(const Selection& selection);

    // Not interactive (tests, --screenshot): closing with unsaved changes discards them
    // instead of asking, and the set-attributes tool asks attributesPrompt() instead of a
    // dialog.
    void setInteractive(bool interactive) { m_interactive = interactive; }
    using AttributesPrompt = std::function<std::optional<RegionAttributes>(
        const QString& region, const RegionAttributes& current)>;
    void setAttributesPrompt(AttributesPrompt prompt) { m_attributesPrompt = std::move(prompt); }
    // How the small dialogs (element shape, support) are run: exec() when interactive; when
    // not, `runner` (tests fill the dialog), or accepted as prefilled if there is none.
    void setDialogRunner(DialogRunner runner) { m_dialogRunner = std::move(runner); }
    int runDialog(QDialog& dialog);

    // Autosave: every `interval` ms while there are unsaved changes the model is written to
    // autosavePath() (atomically); the file is removed when the changes are saved or
    // discarded and on a clean exit, so finding it at start-up means the last run crashed.
    static QString autosavePath();
    void setAutosaveInterval(int milliseconds);
    void writeAutosave();
    // At start-up: if an autosave file is there, offers (non-modally, in a bar above the
    // viewport) to restore it. Returns whether one was found.
    bool offerRecovery();
    // Restores the autosave file now (what the bar's Restore button does).
    bool restoreRecovery();
    void discardRecovery();

    // The main window as a picture, after the viewport has drawn the current document from
    // `view` (fitted). Waits (processing events) up to `timeoutMs` for the GL context.
    QImage renderScreenshot(StandardView view, int timeoutMs = 10000);

protected:
    void closeEvent(QCloseEvent* event) override;

private:
    void onSketchStroke(const SketchStroke& stroke);
    void onStrokeExtended(const glm::dvec2& pixel, bool first);
    void resetSketch();
    void createActions();
    void createMenus();
    void createDocks();
    void fitToScreen();
    // Removes the autosave file, unless the recovery bar still offers it (unanswered).
    void removeAutosave();
    void updateTitle();
    void updateRecentMenu();
    void addRecentFile(const QString& path);
    bool maybeSave();
    void schedulePanelRefresh();
    void refreshPanels();
    void refreshHandles();
    void refreshQuality();
    void syncSelectionToViews();
    void onViewportClicked(const ViewportPick& pick);
    void onEvaluated();
    // `surface` by value: a caller's name may live in the evaluation the edit replaces.
    void runRegionTool(Tool tool, std::string surface, int region, const Vec3& near);
    void onBooleanPick(const std::string& surface);
    void runAnalysisTool(const ViewportPick& pick);
    // Delete (the key, Edit > Delete): the selected support, load or operation.
    void deleteSelected();
    std::optional<QString> defineMaterial();
    // The element shape of a solver deck written to `path` (and its loads, into m_deckLoads): the
    // dialog, prefilled with the model's own export entry of that extension if it has one, else
    // tri3 and element loads; nothing: cancelled.
    std::optional<ElementShape> askElementShape(const QString& path);
    ExportSpec modelDeckExport(const QString& path) const;
    void showGlReady(const QString& version);
    void showGlFailure(const QString& error);
    void showMessage(MessageLevel level, const QString& text);

    DocumentSession* m_session = nullptr;
    ViewportWidget* m_viewport = nullptr;
    ModelTree* m_tree = nullptr;
    PropertiesPanel* m_properties = nullptr;
    QualityPanel* m_quality = nullptr;
    MessagesPanel* m_messages = nullptr;
    MaterialsPanel* m_materials = nullptr;
    AnalysisPanel* m_analysis = nullptr;
    CreationPanel* m_creation = nullptr;
    QDockWidget* m_messagesDock = nullptr;
    QWidget* m_recoveryBar = nullptr;
    QLabel* m_recoveryText = nullptr;
    QLabel* m_glStatus = nullptr;
    QMenu* m_recentMenu = nullptr;

    QAction* m_quitAction = nullptr;
    QAction* m_newAction = nullptr;
    QAction* m_openAction = nullptr;
    QAction* m_saveAction = nullptr;
    QAction* m_saveAsAction = nullptr;
    QAction* m_exportAction = nullptr;
    QAction* m_importAction = nullptr;
    QAction* m_undoAction = nullptr;
    QAction* m_redoAction = nullptr;
    QAction* m_deleteAction = nullptr;
    QAction* m_parameterSpaceAction = nullptr;
    QAction* m_showOperandsAction = nullptr;  // View: draw the operands of Booleans
    QAction* m_booleanDialogAction = nullptr;  // Tools > Boolean of two surfaces...
    QActionGroup* m_toolGroup = nullptr;

    Selection m_selection;
    Tool m_tool = Tool::Select;
    std::string m_intersectFirst;  // the intersect tool's first surface
    std::string m_booleanFirst;    // the Boolean tool's surface A
    // The sketch tool's base ring (first stroke), on surface m_sketchSurface; empty: none yet.
    std::vector<Vec3> m_sketchBase;
    std::string m_sketchSurface;
    // The base stroke being drawn, ray-cast point by point: (surface, point) or nothing where
    // the ray missed every mesh.
    std::vector<std::optional<std::pair<std::string, Vec3>>> m_strokeHits;
    QAction* m_digAction = nullptr;  // sketch: dig a cavity instead of growing a boss
    bool m_interactive = true;
    DeckLoads m_deckLoads = DeckLoads::Element;  // of the deck exportMesh is writing
    AttributesPrompt m_attributesPrompt;
    DialogRunner m_dialogRunner;
    std::map<std::string, std::pair<std::uint64_t, QualityStats>> m_qualityCache;
    QTimer m_panelTimer;
    QTimer m_autosaveTimer;
};

}  // namespace shellforge
