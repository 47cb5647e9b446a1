#include "main_window.h"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QDir>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QInputDialog>
#include <QKeySequence>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QPainter>
#include <QPushButton>
#include <QScreen>
#include <QSettings>
#include <QStatusBar>
#include <QToolBar>
#include <QToolButton>
#include <map>
#include <QUndoStack>
#include <QVBoxLayout>
#include <cmath>
#include <tuple>

#include "analysis_panel.h"
#include "attributes_dialog.h"
#include "boolean_dialog.h"
#include "creation_panel.h"
#include "export_dialog.h"
#include "geometry/stroke.h"
#include "io/fe_writers.h"
#include "io/mesh_io.h"
#include "model/analysis.h"
#include "model/ray_cast.h"
#include "materials_panel.h"
#include "messages_panel.h"
#include "model_tree.h"
#include "pattern_dialog.h"
#include "primitive_dialog.h"
#include "properties_panel.h"
#include "quality_panel.h"
#include "viewport_widget.h"

namespace shellforge {

namespace {

constexpr int kMaxRecentFiles = 8;
constexpr int kDefaultAutosaveMs = 30000;
// Panels (tree, properties, histogram) follow a drag at this pace; the viewport every frame.
constexpr int kPanelRefreshDuringDragMs = 150;

QString qs(const std::string& s) { return QString::fromStdString(s); }

// The selected curve or surface as the pattern and delete commands take it.
EntitySet entitiesOf(const Selection& s) {
    if (s.isCurveLike()) return {{s.name}, {}};
    if (s.isSurfaceLike()) return {{}, {s.name}};
    return {};
}

}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
    m_session = new DocumentSession(this);

    // The viewport and, above it, the recovery bar (hidden unless an autosave is found).
    auto* centre = new QWidget(this);
    auto* centreLayout = new QVBoxLayout(centre);
    centreLayout->setContentsMargins(0, 0, 0, 0);
    centreLayout->setSpacing(0);
    m_recoveryBar = new QWidget(centre);
    m_recoveryBar->setObjectName("recoveryBar");
    m_recoveryBar->setStyleSheet("#recoveryBar { background: #fff3c4; }");
    auto* barLayout = new QHBoxLayout(m_recoveryBar);
    m_recoveryText = new QLabel(m_recoveryBar);
    auto* restore = new QPushButton(tr("Restore"), m_recoveryBar);
    restore->setObjectName("restoreRecovery");
    auto* discard = new QPushButton(tr("Discard"), m_recoveryBar);
    discard->setObjectName("discardRecovery");
    barLayout->addWidget(m_recoveryText, 1);
    barLayout->addWidget(restore);
    barLayout->addWidget(discard);
    connect(restore, &QPushButton::clicked, this, &MainWindow::restoreRecovery);
    connect(discard, &QPushButton::clicked, this, &MainWindow::discardRecovery);
    m_recoveryBar->hide();
    m_viewport = new ViewportWidget(centre);
    centreLayout->addWidget(m_recoveryBar);
    centreLayout->addWidget(m_viewport, 1);
    setCentralWidget(centre);

    m_glStatus = new QLabel(tr("OpenGL: starting…"), this);
    m_glStatus->setObjectName("glStatus");
    statusBar()->addPermanentWidget(m_glStatus);

    createDocks();
    createActions();
    createMenus();
    fitToScreen();

    m_viewport->setSession(m_session);
    m_viewport->setLoadCase(m_analysis->caseIndex());
    connect(m_analysis, &AnalysisPanel::caseChanged, m_viewport, &ViewportWidget::setLoadCase);
    connect(m_analysis, &AnalysisPanel::analysisShownChanged, m_viewport, &ViewportWidget::setAnalysisShown);
    connect(m_viewport, &ViewportWidget::glInitialized, this, &MainWindow::showGlReady);
    // Queued: a dialog must not open from inside initializeGL, with the GL context current.
    connect(m_viewport, &ViewportWidget::glInitializationFailed, this, &MainWindow::showGlFailure,
            Qt::QueuedConnection);
    connect(m_viewport, &ViewportWidget::clicked, this, &MainWindow::onViewportClicked);
    connect(m_viewport, &ViewportWidget::doubleClicked, this, [this](const ViewportPick& pick) {
        if (m_creation->kind() != CreationKind::None) m_creation->doubleClick(pick);
        else onViewportClicked(pick);
    });
    connect(m_viewport, &ViewportWidget::returnPressed, this, [this] { m_creation->finish(); });
    connect(m_viewport, &ViewportWidget::escapePressed, this, [this] { m_creation->cancel(); });
    connect(m_creation, &CreationPanel::primitiveRequested, this, &MainWindow::addPrimitive);
    connect(m_creation, &CreationPanel::primitivePlaced, this, &MainWindow::addPlacedPrimitive);
    connect(m_creation, &CreationPanel::promptChanged, this, [this](const QString& prompt) {
        if (m_creation->kind() != CreationKind::None) statusBar()->showMessage(prompt);
    });
    connect(m_viewport, &ViewportWidget::strokeFinished, this, &MainWindow::onSketchStroke);
    connect(m_viewport, &ViewportWidget::strokeExtended, this, &MainWindow::onStrokeExtended);
    connect(m_viewport, &ViewportWidget::sketchCancelled, this, [this] {
        resetSketch();
        if (m_tool == Tool::Sketch) setTool(Tool::Sketch);  // back to the first prompt
    });
    // A new document or an undo makes a half-drawn sketch meaningless.
    connect(m_session, &DocumentSession::documentReset, this, [this] { resetSketch(); });

    connect(m_session, &DocumentSession::message, this, &MainWindow::showMessage);
    connect(m_session, &DocumentSession::lastMessageChanged, this,
            [this](MessageLevel level, const QString& text) {
                m_messages->updateLastMessage(level, text);
                if (level == MessageLevel::Error) statusBar()->showMessage(text, 8000);
            });
    connect(m_session, &DocumentSession::evaluated, this, &MainWindow::onEvaluated);
    connect(m_session, &DocumentSession::documentReset, this, [this] {
        m_selection = Selection::none();
        m_intersectFirst.clear();
        m_booleanFirst.clear();
    });
    connect(m_session, &DocumentSession::filePathChanged, this, &MainWindow::updateTitle);
    connect(m_session, &DocumentSession::modifiedChanged, this, [this](bool modified) {
        updateTitle();
        // Saved or back to the saved state: an old recovery file would only mislead.
        if (!modified) removeAutosave();
    });

    m_panelTimer.setSingleShot(true);
    connect(&m_panelTimer, &QTimer::timeout, this, &MainWindow::refreshPanels);
    m_autosaveTimer.setInterval(kDefaultAutosaveMs);
    connect(&m_autosaveTimer, &QTimer::timeout, this, &MainWindow::writeAutosave);
    m_autosaveTimer.start();

    updateTitle();
    updateRecentMenu();
    refreshPanels();
    refreshHandles();
}

MainWindow::~MainWindow() = default;

QString MainWindow::glStatusText() const { return m_glStatus->text(); }

// --- construction ---------------------------------------------------------------------------

void MainWindow::createDocks() {
    m_tree = new ModelTree(this);
    auto* treeDock = new QDockWidget(tr("Model"), this);
    treeDock->setObjectName("modelDock");
    treeDock->setWidget(m_tree);
    addDockWidget(Qt::LeftDockWidgetArea, treeDock);
    connect(m_tree, &ModelTree::selectionChangedByUser, this, &MainWindow::setSelection);

    m_properties = new PropertiesPanel(m_session, this);
    auto* propertiesDock = new QDockWidget(tr("Properties"), this);
    propertiesDock->setObjectName("propertiesDock");
    propertiesDock->setWidget(m_properties);
    addDockWidget(Qt::RightDockWidgetArea, propertiesDock);
    connect(m_properties, &PropertiesPanel::setAttributesRequested, this,
            [this](const std::string& s, int r) {
                runRegionTool(Tool::SetAttributes, s, r, Vec3::Constant(std::nan("")));
            });
    connect(m_properties, &PropertiesPanel::removeRegionRequested, this,
            [this](const std::string& s, int r) {
                runRegionTool(Tool::RemoveRegion, s, r, Vec3::Constant(std::nan("")));
            });
    connect(m_properties, &PropertiesPanel::parameterSpaceRequested, this,
            [this](const std::string& name) {
                setSelection(Selection::surface(name));
                m_parameterSpaceAction->setChecked(true);
            });

    m_quality = new QualityPanel(this);
    auto* qualityDock = new QDockWidget(tr("Quality"), this);
    qualityDock->setObjectName("qualityDock");
    qualityDock->setWidget(m_quality);
    addDockWidget(Qt::RightDockWidgetArea, qualityDock);
    connect(m_quality, &QualityPanel::scopeChanged, this, &MainWindow::refreshQuality);

    m_materials = new MaterialsPanel(m_session, this);
    auto* materialsDock = new QDockWidget(tr("Materials"), this);
    materialsDock->setObjectName("materialsDock");
    materialsDock->setWidget(m_materials);
    addDockWidget(Qt::RightDockWidgetArea, materialsDock);
    tabifyDockWidget(qualityDock, materialsDock);

    m_analysis = new AnalysisPanel(m_session, this);
    auto* analysisDock = new QDockWidget(tr("Analysis"), this);
    analysisDock->setObjectName("analysisDock");
    analysisDock->setWidget(m_analysis);
    addDockWidget(Qt::RightDockWidgetArea, analysisDock);
    tabifyDockWidget(materialsDock, analysisDock);
    qualityDock->raise();
    m_analysis->setDialogRunner([this](QDialog& dialog) { return runDialog(dialog); });
    connect(m_analysis, &AnalysisPanel::supportPlaceChanged, this, [this] {
        if (m_tool == Tool::AddSupport) setTool(Tool::AddSupport);  // its prompt
    });
    connect(m_analysis, &AnalysisPanel::supportAdded, this, [this](int index) { setSelection(Selection::support(index)); });
    connect(m_properties, &PropertiesPanel::editSupportRequested, this,
            [this](int index) { m_analysis->editSupport(std::size_t(index)); });
    connect(m_properties, &PropertiesPanel::editLoadRequested, this, [this](int loadCase, int index) {
        m_analysis->editLoad(std::size_t(loadCase), std::size_t(index));
    });
    connect(m_analysis, &AnalysisPanel::pickRequested, this, [this](AnalysisPanel::Pick pick) {
        setTool(pick == AnalysisPanel::Pick::Support    ? Tool::AddSupport
                : pick == AnalysisPanel::Pick::Pressure ? Tool::AddPressure
                                                        : Tool::AddForce);
    });

    m_messages = new MessagesPanel(this);
    m_messagesDock = new QDockWidget(tr("Messages"), this);
    m_messagesDock->setObjectName("messagesDock");
    m_messagesDock->setWidget(m_messages);
    addDockWidget(Qt::BottomDockWidgetArea, m_messagesDock);
    // A message that names a place (a warning's point, an error's "near (...)", a surface)
    // frames it in the viewport.
    connect(m_messages, &MessagesPanel::messageActivated, this, [this](const QString& text) {
        if (const auto frame = m_session->frameOfMessage(text)) m_viewport->frameSphere(frame->center, frame->radius);
    });

    m_creation = new CreationPanel(m_session, m_viewport, this);
    auto* creationDock = new QDockWidget(tr("Create"), this);
    creationDock->setObjectName("createDock");
    creationDock->setWidget(m_creation);
    addDockWidget(Qt::LeftDockWidgetArea, creationDock);
}

// 85% of the screen's available area, at least 1280 x 800 where the screen has room for it;
// the docks wide enough for their content (Properties: a row of three coordinates with six
// decimals), the viewport the rest.
void MainWindow::fitToScreen() {
    const QScreen* screen = this->screen() ? this->screen() : QGuiApplication::primaryScreen();
    const QSize available = screen ? screen->availableGeometry().size() : QSize(1280, 800);
    const QSize size = QSize(int(available.width() * 0.85), int(available.height() * 0.85))
                           .expandedTo(QSize(1280, 800))
                           .boundedTo(available);
    resize(size);
    const int tree = std::max(260, size.width() / 6), properties = std::max(400, size.width() / 4);
    auto* treeDock = findChild<QDockWidget*>("modelDock");
    auto* propertiesDock = findChild<QDockWidget*>("propertiesDock");
    resizeDocks({treeDock, propertiesDock}, {tree, properties}, Qt::Horizontal);
    resizeDocks({m_messagesDock}, {std::max(120, size.height() / 7)}, Qt::Vertical);
}

void MainWindow::createActions() {
    m_newAction = new QAction(tr("&New"), this);
    m_newAction->setShortcut(QKeySequence::New);
    connect(m_newAction, &QAction::triggered, this, [this] {
        if (maybeSave()) newFile();
    });
    m_openAction = new QAction(tr("&Open…"), this);
    m_openAction->setShortcut(QKeySequence::Open);
    connect(m_openAction, &QAction::triggered, this, [this] {
        if (!maybeSave()) return;
        const QString path = QFileDialog::getOpenFileName(
            this, tr("Open model"), QString(), tr("ShellForge models (*.json);;All files (*)"));
        if (!path.isEmpty()) openFile(path);
    });
    m_saveAsAction = new QAction(tr("Save &As…"), this);
    m_saveAsAction->setShortcut(QKeySequence::SaveAs);
    connect(m_saveAsAction, &QAction::triggered, this, [this] {
        QString path = QFileDialog::getSaveFileName(
            this, tr("Save model as"), m_session->filePath(), tr("ShellForge models (*.json)"));
        if (path.isEmpty()) return;
        if (QFileInfo(path).suffix().isEmpty()) path += ".json";
        saveFile(path);
    });
    m_saveAction = new QAction(tr("&Save"), this);
    m_saveAction->setShortcut(QKeySequence::Save);
    connect(m_saveAction, &QAction::triggered, this, [this] {
        if (m_session->filePath().isEmpty())
            m_saveAsAction->trigger();
        else
            saveFile(m_session->filePath());
    });
    m_exportAction = new QAction(tr("&Export mesh…"), this);
    m_exportAction->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_E));
    connect(m_exportAction, &QAction::triggered, this, [this] {
        const QString base = QFileInfo(m_session->filePath()).completeBaseName();
        const QString path = QFileDialog::getSaveFileName(
            this, tr("Export mesh"), base.isEmpty() ? QString("model.msh") : base + ".msh",
            tr("Gmsh MSH 4.1 (*.msh);;Abaqus/CalculiX INP (*.inp);;Nastran BDF (*.bdf);;Sesam FEM "
               "(*.fem);;VTK legacy (*.vtk);;Wavefront OBJ (*.obj);;STL (*.stl)"));
        if (!path.isEmpty()) exportMesh(path);
    });
    m_importAction = new QAction(tr("&Import faceted file…"), this);
    m_importAction->setObjectName("actionImport");
    m_importAction->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_I));
    m_importAction->setStatusTip(tr("Add an STL, OBJ, OFF, PLY, VRML or DXF file as a faceted surface"));
    connect(m_importAction, &QAction::triggered, this, [this] {
        const QString path = QFileDialog::getOpenFileName(
            this, tr("Import faceted file"), QFileInfo(m_session->filePath()).absolutePath(),
            tr("Faceted files (*.stl *.obj *.off *.ply *.wrl *.dxf);;All files (*)"));
        if (!path.isEmpty()) importFacetedFile(path);
    });
    m_quitAction = new QAction(tr("&Quit"), this);
    m_quitAction->setObjectName("actionQuit");
    // Spelled out: QKeySequence::Quit has no binding on Windows.
    m_quitAction->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_Q));
    m_quitAction->setMenuRole(QAction::QuitRole);
    m_quitAction->setStatusTip(tr("Close the window and quit ShellForge"));
    // close() rather than quit(), so closeEvent stays the one place that asks about unsaved
    // changes; the application quits when its last window closes.
    connect(m_quitAction, &QAction::triggered, this, &QWidget::close);

    m_undoAction = m_session->undoStack()->createUndoAction(this, tr("&Undo"));
    m_undoAction->setShortcut(QKeySequence::Undo);
    m_undoAction->setObjectName("actionUndo");
    m_redoAction = m_session->undoStack()->createRedoAction(this, tr("&Redo"));
    // QKeySequence::Redo is only Ctrl+Shift+Z on some platforms: both, everywhere.
    m_redoAction->setShortcuts({QKeySequence(Qt::CTRL | Qt::Key_Y),
                                QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z)});
    m_redoAction->setObjectName("actionRedo");
    m_deleteAction = new QAction(tr("&Delete"), this);
    m_deleteAction->setObjectName("actionDelete");
    m_deleteAction->setShortcut(QKeySequence::Delete);
    m_deleteAction->setStatusTip(tr("Delete the selected curve, surface (with what depends on it), support, load or operation"));
    connect(m_deleteAction, &QAction::triggered, this, &MainWindow::deleteSelected);

    m_toolGroup = new QActionGroup(this);
    m_toolGroup->setExclusive(true);
    const std::pair<Tool, QString> tools[] = {
        {Tool::Select, tr("Select")},
        {Tool::Drag, tr("Drag handles")},
        {Tool::Intersect, tr("Intersect two surfaces")},
        {Tool::Boolean, tr("Boolean of two surfaces")},
        {Tool::RemoveRegion, tr("Remove region")},
        {Tool::KeepRegion, tr("Keep region")},
        {Tool::SetAttributes, tr("Set attributes")},
        {Tool::Sketch, tr("Sketch and extrude")},
        {Tool::AddSupport, tr("Add support")},
        {Tool::AddPressure, tr("Add pressure")},
        {Tool::AddForce, tr("Add force")},
        {Tool::Line, tr("Line (2 points)")},
        {Tool::Arc, tr("Arc (centre, start, end)")},
        {Tool::ArcThreePoints, tr("Arc through 3 points")},
        {Tool::Polyline, tr("Polyline")},
        {Tool::Spline, tr("Spline")},
        {Tool::Bezier, tr("Bezier (control points)")},
        {Tool::Nurbs, tr("NURBS (control points)")},
        {Tool::Coons, tr("Coons patch (pick 4 curves)")},
    };
    for (const auto& [tool, text] : tools) {
        QAction* a = m_toolGroup->addAction(text);
        a->setCheckable(true);
        a->setData(int(tool));
        a->setObjectName(QString("tool%1").arg(int(tool)));
        a->setChecked(tool == Tool::Select);
        connect(a, &QAction::triggered, this, [this, tool = tool] { setTool(tool); });
    }
    m_booleanDialogAction = new QAction(tr("Boolean of two surfaces..."), this);
    m_booleanDialogAction->setObjectName("actionBooleanDialog");
    m_booleanDialogAction->setStatusTip(tr("Choose two surfaces and one of their union, intersection and differences"));
    connect(m_booleanDialogAction, &QAction::triggered, this, [this] {
        // A: the selected surface, else the first; B: the next one.
        const Evaluation* ev = m_session->document().displayEvaluation();
        if (!ev || ev->surfaces.empty()) {
            showMessage(MessageLevel::Warning, tr("Boolean: the model has no evaluated surface"));
            return;
        }
        std::size_t a = 0;
        for (std::size_t i = 0; i < ev->surfaces.size(); ++i)
            if (m_selection.isSurfaceLike() && ev->surfaces[i].name == m_selection.name) a = i;
        runBooleanDialog(ev->surfaces[a].name, ev->surfaces[(a + 1) % ev->surfaces.size()].name);
    });
    m_digAction = new QAction(tr("Dig"), this);
    m_digAction->setObjectName("actionDig");
    m_digAction->setCheckable(true);
    m_digAction->setToolTip(tr("Sketch: dig a cavity instead of growing a boss"));
}

void MainWindow::createMenus() {
    QMenu* file = menuBar()->addMenu(tr("&File"));
    file->addAction(m_newAction);
    file->addAction(m_openAction);
    m_recentMenu = file->addMenu(tr("Open &Recent"));
    file->addAction(m_saveAction);
    file->addAction(m_saveAsAction);
    file->addSeparator();
    file->addAction(m_importAction);
    file->addAction(m_exportAction);
    file->addSeparator();
    file->addAction(m_quitAction);

    QMenu* edit = menuBar()->addMenu(tr("&Edit"));
    edit->addAction(m_undoAction);
    edit->addAction(m_redoAction);
    edit->addSeparator();
    edit->addAction(m_deleteAction);
    // Copies, mirror and arrays of the selected curve or surface (pattern_dialog.h); also the
    // model tree's context menu, with Delete.
    edit->addSeparator();
    m_tree->addAction(m_deleteAction);
    for (const auto& [kind, text, name] : {std::tuple{PatternKind::CopyMove, tr("Copy/&Move..."), "actionCopyMove"},
                                           std::tuple{PatternKind::Mirror, tr("M&irror..."), "actionMirror"},
                                           std::tuple{PatternKind::LinearArray, tr("&Linear array..."), "actionLinearArray"},
                                           std::tuple{PatternKind::PolarArray, tr("&Polar array..."), "actionPolarArray"}}) {
        QAction* a = edit->addAction(text);
        a->setObjectName(name);
        connect(a, &QAction::triggered, this, [this, kind = kind] {
            runPatternCommand(kind, *m_session, entitiesOf(m_selection), m_creation->workPlane(),
                              [this](QDialog& d) { return runDialog(d); }, this);
        });
        m_tree->addAction(a);
    }
    m_tree->setContextMenuPolicy(Qt::ActionsContextMenu);

    QMenu* view = menuBar()->addMenu(tr("&View"));
    auto addViewAction = [&](const QString& text, const QKeySequence& key, auto slot) {
        QAction* a = view->addAction(text);
        a->setShortcut(key);
        connect(a, &QAction::triggered, this, slot);
        return a;
    };
    addViewAction(tr("&Fit all"), QKeySequence(Qt::Key_F), [this] { m_viewport->fitAll(); });
    addViewAction(tr("F&ront"), QKeySequence(Qt::Key_1),
                  [this] { m_viewport->setStandardView(StandardView::Front); });
    addViewAction(tr("&Top"), QKeySequence(Qt::Key_2),
                  [this] { m_viewport->setStandardView(StandardView::Top); });
    addViewAction(tr("&Side"), QKeySequence(Qt::Key_3),
                  [this] { m_viewport->setStandardView(StandardView::Right); });
    addViewAction(tr("&Iso"), QKeySequence(Qt::Key_4),
                  [this] { m_viewport->setStandardView(StandardView::Iso); });
    addViewAction(tr("&Perspective / orthographic"), QKeySequence(Qt::Key_P),
                  [this] { m_viewport->toggleProjection(); });
    view->addSeparator();
    auto* styles = new QActionGroup(this);
    const std::pair<DisplayStyle, QString> styleItems[] = {
        {DisplayStyle::ShadedEdges, tr("Shaded with edges")},
        {DisplayStyle::Shaded, tr("Shaded")},
        {DisplayStyle::Wireframe, tr("Wireframe")}};
    for (const auto& [style, text] : styleItems) {
        QAction* a = view->addAction(text);
        a->setCheckable(true);
        a->setChecked(style == DisplayStyle::ShadedEdges);
        styles->addAction(a);
        connect(a, &QAction::triggered, this,
                [this, style = style] { m_viewport->setDisplayStyle(style); });
    }
    view->addSeparator();
    auto* colors = new QActionGroup(this);
    const std::pair<ColorMode, QString> colorItems[] = {
        {ColorMode::Surface, tr("Colour by surface")},
        {ColorMode::Region, tr("Colour by region")},
        {ColorMode::Quality, tr("Colour by quality")},
        {ColorMode::MetricLength, tr("Colour by metric edge length (frontal surfaces)")}};
    for (const auto& [mode, text] : colorItems) {
        QAction* a = view->addAction(text);
        a->setCheckable(true);
        a->setChecked(mode == ColorMode::Surface);
        a->setObjectName(QString("colorMode%1").arg(int(mode)));
        colors->addAction(a);
        connect(a, &QAction::triggered, this,
                [this, mode = mode] { m_viewport->setColorMode(mode); });
    }
    view->addSeparator();
    m_showOperandsAction = view->addAction(tr("Show the operands of Booleans"));
    m_showOperandsAction->setObjectName("actionShowOperands");
    m_showOperandsAction->setCheckable(true);
    m_showOperandsAction->setStatusTip(tr("Draw the surfaces a Boolean combined (hidden by default, except when selected)"));
    connect(m_showOperandsAction, &QAction::toggled, this, [this] { syncSelectionToViews(); });
    m_parameterSpaceAction = view->addAction(tr("Parameter space of the selected surface"));
    m_parameterSpaceAction->setCheckable(true);
    m_parameterSpaceAction->setShortcut(QKeySequence(Qt::Key_U));
    connect(m_parameterSpaceAction, &QAction::toggled, this, [this](bool on) {
        syncSelectionToViews();
        if (on && !m_viewport->showsParameterSpace()) {
            showMessage(MessageLevel::Warning, tr("Select a surface with a (u, v) parametrization to see its "
                                                  "parameter space (faceted surfaces have none)"));
            m_parameterSpaceAction->setChecked(false);
        }
    });

    QMenu* tools = menuBar()->addMenu(tr("&Tools"));
    tools->addActions(m_toolGroup->actions());
    tools->addAction(m_booleanDialogAction);
    tools->addAction(m_digAction);

    QToolBar* bar = addToolBar(tr("Main"));
    bar->setObjectName("mainToolBar");
    bar->addAction(m_newAction);
    bar->addAction(m_openAction);
    bar->addAction(m_saveAction);
    bar->addSeparator();
    bar->addAction(m_undoAction);
    bar->addAction(m_redoAction);
    bar->addSeparator();
    // Nineteen tools do not fit a 1280 px row as text: the frequent ones are buttons, each
    // family a drop-down button that shows (and re-runs on a click) the family's last tool.
    std::map<Tool, QAction*> toolAction;
    for (QAction* a : m_toolGroup->actions()) toolAction[Tool(a->data().toInt())] = a;
    const auto addTools = [&](std::initializer_list<Tool> family) {
        for (Tool t : family)
            if (const auto it = toolAction.find(t); it != toolAction.end()) bar->addAction(it->second);
    };
    const auto addFamily = [&](const QString& name, std::initializer_list<Tool> family) {
        auto* menu = new QMenu(name, bar);
        for (Tool t : family)
            if (const auto it = toolAction.find(t); it != toolAction.end()) menu->addAction(it->second);
        if (menu->actions().isEmpty()) return;
        auto* button = new QToolButton(bar);
        button->setObjectName("toolFamily" + name);
        button->setPopupMode(QToolButton::MenuButtonPopup);
        button->setMenu(menu);
        button->setDefaultAction(menu->actions().front());
        connect(menu, &QMenu::triggered, button, &QToolButton::setDefaultAction);
        bar->addWidget(button);
    };
    toolAction[Tool::Intersect]->setIconText(tr("Intersect"));
    toolAction[Tool::Boolean]->setIconText(tr("Boolean"));
    toolAction[Tool::Sketch]->setIconText(tr("Sketch"));
    addTools({Tool::Select, Tool::Drag, Tool::Intersect, Tool::Boolean});
    addFamily(tr("Regions"), {Tool::RemoveRegion, Tool::KeepRegion, Tool::SetAttributes});
    addTools({Tool::Sketch});
    bar->addAction(m_digAction);
    bar->addSeparator();
    addFamily(tr("Curves"), {Tool::Line, Tool::Arc, Tool::ArcThreePoints, Tool::Polyline, Tool::Spline,
                             Tool::Bezier, Tool::Nurbs, Tool::Coons});
    addFamily(tr("Analysis"), {Tool::AddSupport, Tool::AddPressure, Tool::AddForce});
}

// --- files ----------------------------------------------------------------------------------

void MainWindow::newFile() {
    m_session->newModel();
    discardRecovery();
}

bool MainWindow::openFile(const QString& path) {
    if (!m_session->open(path)) {
        // Non-modal: the message is in the panel; make sure it is seen.
        m_messagesDock->show();
        m_messagesDock->raise();
        return false;
    }
    addRecentFile(QFileInfo(path).absoluteFilePath());
    return true;
}

bool MainWindow::importFacetedFile(const QString& path) {
    const QFileInfo info(path);
    const Model& model = m_session->document().model();
    // A name of the file's stem that no surface has yet: hull, hull_2, ...
    std::string stem = info.completeBaseName().toStdString();
    if (stem.empty()) stem = "mesh";
    std::string name = stem;
    for (int k = 2; modelHasSurface(model, name); ++k) name = stem + "_" + std::to_string(k);
    SurfaceSpec surface;
    surface.name = name;
    surface.kind = SurfaceKind::Mesh;
    // Relative to the folder the document finds its files from (the folder it was opened from),
    // so that the saved model finds it from wherever it is saved.
    const QString folder = QString::fromStdString(m_session->document().modelFolder());
    surface.file = (folder.isEmpty() ? info.absoluteFilePath() : QDir(folder).relativeFilePath(info.absoluteFilePath()))
                       .toStdString();
    const bool ok = m_session->editIfItEvaluates(tr("Import %1").arg(info.fileName()),
                                                 [&](EditableDocument& d) { d.addSurface(surface); });
    if (!ok) {
        m_messagesDock->show();
        m_messagesDock->raise();
    }
    return ok;
}

bool MainWindow::saveFile(const QString& path) {
    if (!m_session->save(path)) return false;
    addRecentFile(QFileInfo(path).absoluteFilePath());
    removeAutosave();
    return true;
}

bool MainWindow::addPrimitive(SurfaceKind kind) {
    const WorkPlane plane = m_creation->workPlane();
    const Vec3 centre = m_creation->lastPoint().value_or(plane.origin());
    const std::string prefix = kind == SurfaceKind::Plane      ? "plane"
                               : kind == SurfaceKind::Cylinder ? "cylinder"
                               : kind == SurfaceKind::Cone     ? "cone"
                               : kind == SurfaceKind::Sphere   ? "sphere"
                                                               : "torus";
    const std::string name = m_creation->newName(prefix);
    // Prefilled to a size the grid shows well: a few grid cells.
    PrimitiveDialog dialog(kind, plane, centre, 4.0 * plane.spacing, name, this);
    if (runDialog(dialog) != QDialog::Accepted) return false;
    const SurfaceSpec surface = dialog.surface();
    const bool added = m_session->editIfItEvaluates(tr("Add %1 %2").arg(qs(prefix), qs(surface.name)),
                                                    [&](EditableDocument& doc) { doc.addSurface(surface); });
    if (added) showMessage(MessageLevel::Info, tr("Added %1 %2").arg(qs(prefix), qs(surface.name)));
    return added;
}

bool MainWindow::addPlacedPrimitive(const SurfaceSpec& placed) {
    PrimitiveDialog dialog(placed, this);
    if (runDialog(dialog) != QDialog::Accepted) return false;
    const SurfaceSpec surface = dialog.surface();
    const bool added = m_session->editIfItEvaluates(
        tr("Place %1").arg(qs(surface.name)), [&](EditableDocument& doc) { doc.addSurface(surface); });
    if (!added) return false;
    showMessage(MessageLevel::Info, tr("Added %1").arg(qs(surface.name)));
    setTool(Tool::Select);
    setSelection(Selection::surface(surface.name));
    return true;
}

int MainWindow::runDialog(QDialog& dialog) {
    if (m_dialogRunner) return m_dialogRunner(dialog);
    return m_interactive ? dialog.exec() : int(QDialog::Accepted);
}

// The model's own export of that extension, if it has one: what the dialog starts from and
// what an export with a given shape keeps of it (its loads).
ExportSpec MainWindow::modelDeckExport(const QString& path) const {
    const QString suffix = QFileInfo(path).suffix().toLower();
    for (const ExportSpec& e : m_session->document().model().exports)
        if (QFileInfo(qs(e.path)).suffix().toLower() == suffix) return e;
    return {};
}

std::optional<ElementShape> MainWindow::askElementShape(const QString& path) {
    const ExportSpec initial = modelDeckExport(path);
    ElementShapeDialog dialog(QFileInfo(path).fileName(), initial.elements, initial.loads, this);
    if (runDialog(dialog) != QDialog::Accepted) return std::nullopt;
    m_deckLoads = dialog.loads();
    return dialog.elements();
}

bool MainWindow::exportMesh(const QString& path, std::optional<ElementShape> elements) {
    const Evaluation* ev = m_session->document().evaluation();
    if (!ev) {
        showMessage(MessageLevel::Error,
                    tr("Nothing to export: the model has not evaluated successfully"));
        return false;
    }
    if (!formatFromPath(path.toStdString()) && !deckFormatFromPath(path.toStdString())) {
        showMessage(MessageLevel::Error,
                    tr("Cannot export %1: unknown extension (expected .obj, .stl, .vtk, .msh, "
                       ".inp, .bdf or .fem)")
                        .arg(path));
        return false;
    }
    // Only decks have element shapes; the other writers take triangles only.
    const bool deck = deckFormatFromPath(path.toStdString()).has_value();
    m_deckLoads = modelDeckExport(path).loads;
    if (deck && !elements) {
        elements = askElementShape(path);
        if (!elements) return false;  // cancelled
    }
    if (m_session->document().hasError())
        showMessage(MessageLevel::Warning,
                    tr("The model fails to evaluate: exporting the last good result"));
    try {
        // The CLI's export path: solver decks with the model's analysis, meshes as they are.
        ExportSpec spec;
        spec.path = path.toStdString();
        if (deck) spec.elements = *elements;
        spec.loads = m_deckLoads;
        const Model& model = m_session->document().model();
        writeExport(model, *ev, spec, spec.path, m_session->filePath().toStdString());
    } catch (const std::exception& e) {
        showMessage(MessageLevel::Error, tr("Cannot export %1: %2").arg(path, qs(e.what())));
        return false;
    }
    if (deck) {
        const std::string_view shape = kindName(*elements);
        showMessage(MessageLevel::Info, tr("Exported %1 (%2 elements)").arg(path, QString::fromUtf8(shape.data(), qsizetype(shape.size()))));
    } else {
        showMessage(MessageLevel::Info, tr("Exported %1").arg(path));
    }
    return true;
}

void MainWindow::addRecentFile(const QString& path) {
    QSettings settings;
    QStringList recent = settings.value("recentFiles").toStringList();
    recent.removeAll(path);
    recent.prepend(path);
    while (recent.size() > kMaxRecentFiles) recent.removeLast();
    settings.setValue("recentFiles", recent);
    updateRecentMenu();
}

void MainWindow::updateRecentMenu() {
    m_recentMenu->clear();
    const QStringList recent = QSettings().value("recentFiles").toStringList();
    for (const QString& path : recent) {
        QAction* a = m_recentMenu->addAction(QFileInfo(path).fileName());
        a->setToolTip(path);
        a->setStatusTip(path);
        connect(a, &QAction::triggered, this, [this, path] {
            if (maybeSave()) openFile(path);
        });
    }
    m_recentMenu->setEnabled(!recent.isEmpty());
}

bool MainWindow::maybeSave() {
    if (!m_session->isModified() || !m_interactive) return true;
    const auto answer = QMessageBox::question(
        this, tr("ShellForge"), tr("The model has unsaved changes. Save them?"),
        QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
    if (answer == QMessageBox::Cancel) return false;
    if (answer == QMessageBox::Discard) return true;
    if (m_session->filePath().isEmpty()) {
        m_saveAsAction->trigger();
        return !m_session->isModified();
    }
    return saveFile(m_session->filePath());
}

void MainWindow::closeEvent(QCloseEvent* event) {
    if (!maybeSave()) {
        event->ignore();
        return;
    }
    // A clean exit: there is nothing to recover next time (unless the recovery bar was never
    // answered: then the recovered changes are still offered on the next start).
    m_autosaveTimer.stop();
    removeAutosave();
    event->accept();
}

// --- autosave -------------------------------------------------------------------------------

QString MainWindow::autosavePath() {
    // Next to the settings file, which is per user and per application.
    const QString folder = QFileInfo(QSettings().fileName()).absolutePath();
    return QDir(folder).filePath("recovery.json");
}

void MainWindow::setAutosaveInterval(int milliseconds) {
    m_autosaveTimer.setInterval(milliseconds);
}

void MainWindow::removeAutosave() {
    if (m_recoveryBar->isHidden()) QFile::remove(autosavePath());
}

void MainWindow::writeAutosave() {
    const QString path = autosavePath();
    // While the recovery bar is unanswered the file is the crashed session's changes: neither
    // removed nor overwritten by this session's model.
    if (!m_recoveryBar->isHidden()) return;
    if (!m_session->isModified()) {
        QFile::remove(path);
        return;
    }
    QDir().mkpath(QFileInfo(path).absolutePath());
    try {
        // The file it belongs to is on disk first: a crash right after the autosave appears must
        // not leave it paired with an earlier session's path.
        QSettings settings;
        settings.setValue("recovery/originalPath", m_session->filePath());
        settings.sync();
        writeFileAtomically(path.toStdString(), writeModelJson(m_session->document().model()));
    } catch (const std::exception& e) {
        // Reported once per failure kind by the panel's repeat counting.
        showMessage(MessageLevel::Warning, tr("Autosave failed: %1").arg(qs(e.what())));
    }
}

bool MainWindow::offerRecovery() {
    if (!QFileInfo::exists(autosavePath())) return false;
    const QString original = QSettings().value("recovery/originalPath").toString();
    m_recoveryText->setText(tr("ShellForge did not close cleanly. Unsaved changes of %1 were kept.")
                                .arg(original.isEmpty() ? tr("an untitled model") : original));
    m_recoveryBar->show();
    showMessage(MessageLevel::Warning,
                tr("Recovered unsaved changes are available (%1)").arg(autosavePath()));
    return true;
}

bool MainWindow::restoreRecovery() {
    m_recoveryBar->hide();
    Model model;
    try {
        model = readModelFile(autosavePath().toStdString());
    } catch (const std::exception& e) {
        showMessage(MessageLevel::Error, tr("Cannot restore the autosave: %1").arg(qs(e.what())));
        return false;
    }
    m_session->restore(model, QSettings().value("recovery/originalPath").toString());
    return true;
}

void MainWindow::discardRecovery() {
    m_recoveryBar->hide();
    QFile::remove(autosavePath());
}

// --- screenshot -----------------------------------------------------------------------------

QImage MainWindow::renderScreenshot(StandardView view, int timeoutMs) {
    if (!isVisible()) show();
    QElapsedTimer timer;
    timer.start();
    while (!m_viewport->isGlInitialized() && m_viewport->glError().isEmpty() &&
           timer.elapsed() < timeoutMs)
        QApplication::processEvents(QEventLoop::AllEvents, 50);
    refreshPanels();
    m_viewport->setStandardView(view);
    // Let layouts settle and the viewport draw at its final size.
    for (int i = 0; i < 5; ++i) QApplication::processEvents(QEventLoop::AllEvents, 20);
    m_viewport->fitAll();
    QApplication::processEvents();
    // The window's own grab() gets the viewport's scene but not what paintGL paints over it
    // with QPainter (legend, banners); the viewport's framebuffer has both, so it goes on top.
    QImage image = grab().toImage();
    const QImage viewport = m_viewport->grabFramebuffer();
    QPainter painter(&image);
    painter.drawImage(
        QRectF(QPointF(m_viewport->mapTo(this, QPoint(0, 0))), QSizeF(m_viewport->size())),
        viewport, QRectF(QPointF(0, 0), QSizeF(viewport.size())));
    painter.end();
    return image;
}

// --- selection and tools --------------------------------------------------------------------

void MainWindow::setTool(Tool tool) {
    m_tool = tool;
    m_intersectFirst.clear();
    m_booleanFirst.clear();
    resetSketch();
    m_viewport->setSketchEnabled(tool == Tool::Sketch);
    for (QAction* a : m_toolGroup->actions())
        if (a->data().toInt() == int(tool)) a->setChecked(true);
    m_viewport->setHandleDragEnabled(tool == Tool::Select || tool == Tool::Drag);
    refreshHandles();
    const CreationKind creation = tool == Tool::Line             ? CreationKind::Line
                                  : tool == Tool::Arc            ? CreationKind::ArcCentre
                                  : tool == Tool::ArcThreePoints ? CreationKind::ArcThreePoints
                                  : tool == Tool::Polyline       ? CreationKind::Polyline
                                  : tool == Tool::Spline         ? CreationKind::Spline
                                  : tool == Tool::Bezier         ? CreationKind::Bezier
                                  : tool == Tool::Nurbs          ? CreationKind::Nurbs
                                  : tool == Tool::Coons          ? CreationKind::Coons
                                                                 : CreationKind::None;
    m_creation->start(creation);
    switch (tool) {
        case Tool::Line:
        case Tool::Arc:
        case Tool::ArcThreePoints:
        case Tool::Polyline:
        case Tool::Spline:
        case Tool::Bezier:
        case Tool::Nurbs:
        case Tool::Coons:
            statusBar()->showMessage(m_creation->prompt());
            break;
        case Tool::Intersect:
            statusBar()->showMessage(tr("Intersect: pick the first surface"));
            break;
        case Tool::Boolean:
            statusBar()->showMessage(tr("Boolean: pick surface A"));
            break;
        case Tool::RemoveRegion:
            statusBar()->showMessage(tr("Remove region: pick a region"));
            break;
        case Tool::KeepRegion:
            statusBar()->showMessage(tr("Keep region: pick the region to keep (the surface's others are removed)"));
            break;
        case Tool::SetAttributes:
            statusBar()->showMessage(tr("Set attributes: pick a region"));
            break;
        case Tool::Drag:
            statusBar()->showMessage(tr("Drag a handle; hold X, Y or Z to move along an axis"));
            break;
        case Tool::Sketch:
            statusBar()->showMessage(
                tr("Sketch: draw a closed stroke on a surface (right drag orbits)"));
            break;
        case Tool::AddSupport:
            statusBar()->showMessage(m_analysis->supportsOnPlane()
                                         ? tr("Add support: click a point of the plane (the dialog then asks for its normal)")
                                         : tr("Add support: click on a boundary or trimming curve (Analysis panel: what it holds)"));
            break;
        case Tool::AddPressure:
            statusBar()->showMessage(tr("Add pressure: pick a region, or a surface with \"Whole surface\" (Analysis panel: value, load case)"));
            break;
        case Tool::AddForce:
            statusBar()->showMessage(tr("Add force: pick a point on the model (Analysis panel: force, load case)"));
            break;
        case Tool::Select:
            statusBar()->clearMessage();
            break;
    }
}

namespace {
// The surface and point under a pixel: the camera's ray through it, cast onto the model.
std::optional<std::pair<std::string, Vec3>> castOntoModel(const Evaluation& ev, const Camera& camera,
                                                          const glm::dvec2& pixel, const std::vector<int>& hidden) {
    const Ray ray = camera.rayThrough(pixel);
    const Vec3 origin(ray.origin.x, ray.origin.y, ray.origin.z);
    const Vec3 direction(ray.direction.x, ray.direction.y, ray.direction.z);
    // Far beyond anything in view: the model lies within a few camera distances.
    const double reach = 1e3 * (camera.distance() + 1.0);
    const auto hit = castRay(ev, origin, direction, reach, hidden);  // what the user sees
    if (!hit) return std::nullopt;
    return std::make_pair(ev.surfaces[hit->surface].name, hit->hit.point);
}
}  // namespace

// While the base stroke is drawn each point lands on the mesh at once, so the stroke shows on
// the surface as the mouse moves (and the release has nothing left to cast).
void MainWindow::onStrokeExtended(const glm::dvec2& pixel, bool first) {
    if (m_tool != Tool::Sketch || !m_sketchBase.empty()) return;
    const Evaluation* ev = m_session->document().displayEvaluation();
    if (first) m_strokeHits.clear();
    if (!ev) return;
    m_strokeHits.push_back(castOntoModel(*ev, m_viewport->camera(), pixel, m_viewport->hiddenSurfaces()));
    std::vector<Vec3> onSurface;
    for (const auto& h : m_strokeHits)
        if (h) onSurface.push_back(h->second);
    m_viewport->setSketchGuide(std::move(onSurface), false);
}

void MainWindow::resetSketch() {
    m_strokeHits.clear();
    m_sketchBase.clear();
    m_sketchSurface.clear();
    if (m_viewport) m_viewport->setSketchGuide({}, false);
}

// The sketch tool: the first stroke is the base ring, ray-cast onto the surface under it; the
// second is the silhouette, kept as drawn (screen points and camera) so the operation replays
// headless exactly. One undo step; a stroke the operation refuses changes nothing.
void MainWindow::onSketchStroke(const SketchStroke& stroke) {
    if (m_tool != Tool::Sketch) return;
    const Evaluation* ev = m_session->document().displayEvaluation();
    if (!ev) return;
    if (stroke.pixels.size() < 3) {
        if (m_sketchBase.empty()) {
            m_strokeHits.clear();
            m_viewport->setSketchGuide({}, false);
        }
        showMessage(MessageLevel::Warning, tr("Sketch: the stroke is too short; draw it with the left button held"));
        return;
    }
    if (m_sketchBase.empty()) {
        // The points as they were cast while drawing (again here if the stroke came otherwise).
        if (m_strokeHits.size() != stroke.pixels.size()) {
            m_strokeHits.clear();
            for (const glm::dvec2& pixel : stroke.pixels)
                m_strokeHits.push_back(castOntoModel(*ev, stroke.camera, pixel, m_viewport->hiddenSurfaces()));
        }
        std::vector<Vec3> points;
        std::map<std::string, int> votes;
        std::size_t misses = 0;
        for (const auto& hit : m_strokeHits) {
            if (!hit) {
                ++misses;
                continue;
            }
            ++votes[hit->first];
            points.push_back(hit->second);
        }
        m_strokeHits.clear();
        m_viewport->setSketchGuide({}, false);
        if (points.empty()) {
            showMessage(MessageLevel::Warning, tr("Sketch: the base stroke must be drawn on a surface"));
            return;
        }
        const auto surface = std::max_element(votes.begin(), votes.end(), [](const auto& a, const auto& b) {
                                 return a.second < b.second;
                             })->first;
        if (misses > 0 || votes.size() > 1) {
            showMessage(MessageLevel::Warning,
                        tr("Sketch: the base stroke must lie on one surface; %1 of its %2 points "
                           "are off %3")
                            .arg(int(stroke.pixels.size() - std::size_t(votes[surface])))
                            .arg(int(stroke.pixels.size()))
                            .arg(qs(surface)));
            return;
        }
        // Closed: it ends near where it began, compared with its length on screen.
        std::vector<Vec2> screen;
        screen.reserve(stroke.pixels.size());
        for (const glm::dvec2& pixel : stroke.pixels) screen.emplace_back(pixel.x, pixel.y);
        const StrokeClosure closure = strokeClosure(screen);
        if (!closure.closed) {
            showMessage(MessageLevel::Warning,
                        tr("Sketch: the base stroke must be closed: end it where it began "
                           "(it ends %1 pixels from its start)")
                            .arg(int(std::lround(closure.gap))));
            return;
        }
        dropClosingPoints(points);  // the closing segment is implied
        m_sketchBase = std::move(points);
        m_sketchSurface = surface;
        m_viewport->setSketchGuide(m_sketchBase, true);
        statusBar()->showMessage(
            tr("Sketch: base ring on %1; orbit (right drag) and draw the silhouette from one side "
               "of the ring to the other")
                .arg(qs(surface)));
        return;
    }
    ExtrudeSpec op;
    op.surface = m_sketchSurface;
    op.base = m_sketchBase;
    for (const glm::dvec2& p : stroke.pixels) op.profileStroke.emplace_back(p.x, p.y);
    ScreenCamera camera;
    const glm::dmat4 view = stroke.camera.viewD(), projection = stroke.camera.projectionD();
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) {
            camera.view[std::size_t(4 * c + r)] = view[c][r];
            camera.projection[std::size_t(4 * c + r)] = projection[c][r];
        }
    camera.viewport = {double(stroke.camera.width()), double(stroke.camera.height())};
    op.profileCamera = camera;
    op.direction = m_digAction->isChecked() ? ExtrudeDirection::In : ExtrudeDirection::Out;
    const QString text =
        (op.direction == ExtrudeDirection::In ? tr("Dig into %1") : tr("Extrude %1")).arg(qs(op.surface));
    m_viewport->setSketchGuide({}, false);
    if (m_session->editIfItEvaluates(text, [&](EditableDocument& d) { d.addOperation(op); })) {
        resetSketch();
        statusBar()->showMessage(tr("Sketch: %1 done; draw the next base stroke").arg(text));
        return;
    }
    // Refused (the session said why and changed nothing): the base ring stays, so only the
    // silhouette is drawn again, from the view the user has orbited to.
    m_viewport->setSketchGuide(m_sketchBase, true);
    showMessage(MessageLevel::Warning,
                tr("Sketch: the silhouette was refused; the base ring on %1 is kept: draw the "
                   "silhouette again (Escape starts over with a new base ring)")
                    .arg(qs(m_sketchSurface)));
}

void MainWindow::setSelection(const Selection& selection) {
    if (selection == m_selection) return;
    m_selection = selection;
    syncSelectionToViews();
    m_properties->showSelection(m_selection);
    refreshQuality();
    refreshHandles();
}

void MainWindow::syncSelectionToViews() {
    m_tree->showSelection(m_selection);
    // The viewport numbers surfaces as the evaluation shown does: the model's, then the
    // Booleans' results.
    int surface = -1;
    bool hasParameters = false;
    const Evaluation* ev = m_session->document().displayEvaluation();
    for (std::size_t i = 0; ev && m_selection.isSurfaceLike() && i < ev->surfaces.size(); ++i)
        if (ev->surfaces[i].name == m_selection.name) {
            surface = int(i);
            hasParameters = ev->surfaces[i].surface != nullptr;
        }
    m_viewport->setSelection(surface,
                             m_selection.kind == Selection::Kind::Region ? m_selection.region : -1);
    // A Boolean's operands would bury its result: hidden unless asked for or selected.
    std::vector<int> hidden;
    const bool showOperands = m_showOperandsAction && m_showOperandsAction->isChecked();
    for (const auto& op : m_session->document().model().operations) {
        const auto* b = std::get_if<BooleanSpec>(&op);
        if (!b || !ev || showOperands) continue;
        for (std::size_t i = 0; i < ev->surfaces.size(); ++i)
            if ((ev->surfaces[i].name == b->surfaces[0] || ev->surfaces[i].name == b->surfaces[1]) && int(i) != surface)
                hidden.push_back(int(i));
    }
    m_viewport->setHiddenSurfaces(std::move(hidden));
    // A faceted surface has no (u, v) to show.
    const bool parameterSpace = m_parameterSpaceAction && m_parameterSpaceAction->isChecked();
    m_viewport->setParameterSpaceSurface(parameterSpace && hasParameters ? surface : -1);
}

void MainWindow::onViewportClicked(const ViewportPick& pick) {
    const Evaluation* ev = m_session->document().displayEvaluation();
    const EvaluatedSurface* surface =
        ev && pick.surface >= 0 && std::size_t(pick.surface) < ev->surfaces.size()
            ? &ev->surfaces[std::size_t(pick.surface)]
            : nullptr;
    if (m_creation->kind() != CreationKind::None) {
        if (pick.parameterSpace) {
            showMessage(MessageLevel::Warning, tr("Pick in the 3D view for this tool"));
            return;
        }
        m_creation->click(pick);
        return;
    }
    if (m_tool == Tool::Select || m_tool == Tool::Drag) {
        if (pick.handle >= 0 && pick.handle < int(m_viewport->handles().size())) {
            const Handle& h = m_viewport->handles()[std::size_t(pick.handle)];
            setSelection(h.entity == HandleEntity::Curve       ? Selection::curvePoint(h.name, h.key, h.index)
                         : h.entity == HandleEntity::Operation ? Selection::operation(h.operation)
                                                               : Selection::surface(h.name));
            return;
        }
        if (!pick.parameterSpace && surface) {
            // Near a curve drawn on the surface's border: the curve.
            const double perPixel = m_viewport->camera().worldPerPixelAt(
                {pick.world.x(), pick.world.y(), pick.world.z()});
            if (auto curve = m_session->document().nearestCurve(pick.world, 4.0 * perPixel)) {
                setSelection(Selection::curve(*curve));
                return;
            }
        }
        if (!surface) {
            setSelection(Selection::none());
        } else if (surface->mesh.regions().size() > 1) {
            setSelection(Selection::regionOf(surface->name, pick.region));
        } else {
            setSelection(Selection::surface(surface->name));
        }
        return;
    }
    if (pick.parameterSpace) {
        showMessage(MessageLevel::Warning, tr("Pick in the 3D view for this tool"));
        return;
    }
    if (m_tool == Tool::AddSupport || m_tool == Tool::AddPressure || m_tool == Tool::AddForce) {
        runAnalysisTool(pick);
        return;
    }
    if (!surface) return;
    if (m_tool == Tool::Intersect) {
        if (m_intersectFirst == surface->name) {
            // Said, not waited on silently: the operation needs two different surfaces.
            showMessage(MessageLevel::Warning,
                        tr("Intersect: %1 is already picked (a surface cannot be intersected with "
                           "itself); pick a different second surface")
                            .arg(qs(surface->name)));
            statusBar()->showMessage(
                tr("Intersect %1 with: pick a different second surface").arg(qs(surface->name)));
            return;
        }
        if (m_intersectFirst.empty()) {
            m_intersectFirst = surface->name;
            setSelection(Selection::surface(surface->name));
            statusBar()->showMessage(
                tr("Intersect %1 with: pick the second surface").arg(qs(surface->name)));
            return;
        }
        IntersectSpec op;
        op.surfaces = {m_intersectFirst, surface->name};
        const std::string first = m_intersectFirst;
        m_intersectFirst.clear();
        m_session->editIfItEvaluates(tr("Intersect %1 and %2").arg(qs(first), qs(surface->name)),
                                     [&](EditableDocument& d) { d.addOperation(op); });
        statusBar()->showMessage(tr("Intersect: pick the first surface"));
        return;
    }
    if (m_tool == Tool::Boolean) {
        onBooleanPick(surface->name);
        return;
    }
    runRegionTool(m_tool, surface->name, pick.region, pick.world);
}

void MainWindow::onBooleanPick(const std::string& surface) {
    if (m_booleanFirst.empty()) {
        m_booleanFirst = surface;
        setSelection(Selection::surface(surface));
        statusBar()->showMessage(tr("Boolean of %1 and: pick surface B").arg(qs(surface)));
        return;
    }
    if (m_booleanFirst == surface) {
        showMessage(MessageLevel::Warning,
                    tr("Boolean: %1 is already picked as A; pick a different surface B").arg(qs(surface)));
        return;
    }
    const std::string first = m_booleanFirst;
    m_booleanFirst.clear();
    runBooleanDialog(first, surface);
    statusBar()->showMessage(tr("Boolean: pick surface A"));
}

bool MainWindow::runBooleanDialog(const std::string& a, const std::string& b) {
    const Evaluation* ev = m_session->document().displayEvaluation();
    if (!ev || !ev->findSurface(a) || !ev->findSurface(b)) {
        showMessage(MessageLevel::Warning, tr("Boolean: %1 and %2 must be evaluated surfaces").arg(qs(a), qs(b)));
        return false;
    }
    BooleanDialog dialog(*ev, m_session->document().model(), a, b, this);
    if (runDialog(dialog) != QDialog::Accepted) return false;
    const std::optional<BooleanSpec> spec = dialog.spec();
    if (!spec) {
        showMessage(MessageLevel::Warning, tr("Boolean: no result was chosen and named; nothing changed"));
        return false;
    }
    const char* signs[] = {" ∪ ", " ∩ ", " − "};
    const QString text = tr("Boolean %1 = %2%3%4")
                             .arg(qs(spec->result), qs(spec->surfaces[0]), signs[int(spec->operation)],
                                  qs(spec->surfaces[1]));
    if (!m_session->editIfItEvaluates(text, [&](EditableDocument& d) { d.addOperation(*spec); })) {
        m_messagesDock->show();
        m_messagesDock->raise();
        return false;
    }
    setSelection(Selection::surface(spec->result));
    return true;
}

// Adds a remove_region, keep_region or set_attributes operation for a region; `near` is the picked point,
// or NaN to use a point of the region (from the panel's buttons).
void MainWindow::runRegionTool(Tool tool, std::string surfaceName, int region,
                               const Vec3& nearPoint) {
    const Evaluation* ev = m_session->document().displayEvaluation();
    const EvaluatedSurface* surface = ev ? ev->findSurface(surfaceName) : nullptr;
    if (!surface || region < 0 || std::size_t(region) >= surface->mesh.regions().size()) return;
    Vec3 near = nearPoint;
    if (!near.allFinite()) {
        // A point the operation's nearest-face rule resolves to this region.
        const std::optional<Vec3> inRegion = surface->mesh.pointSelectingRegion(region);
        if (!inRegion) return;
        near = *inRegion;
    }
    const QString regionName = tr("%1 region %2").arg(qs(surfaceName)).arg(region);
    if (tool == Tool::RemoveRegion) {
        const RemoveRegionSpec op{surfaceName, near};
        m_session->editIfItEvaluates(tr("Remove %1").arg(regionName),
                                     [&](EditableDocument& d) { d.addOperation(op); });
        return;
    }
    if (tool == Tool::KeepRegion) {
        const KeepRegionSpec op{surfaceName, near};
        m_session->editIfItEvaluates(tr("Keep %1").arg(regionName),
                                     [&](EditableDocument& d) { d.addOperation(op); });
        return;
    }
    const RegionAttributes current = surface->mesh.regions()[std::size_t(region)].attributes;
    std::optional<RegionAttributes> chosen;
    if (m_attributesPrompt) {
        chosen = m_attributesPrompt(regionName, current);
    } else {
        AttributesDialog dialog(regionName, current, m_session->document().model().materials,
                                [this] { return defineMaterial(); }, this);
        if (dialog.exec() == QDialog::Accepted) chosen = dialog.attributes();
    }
    if (!chosen || *chosen == RegionAttributes{}) return;
    const SetAttributesSpec op{surfaceName, near, *chosen};
    // Properties then shows the region just edited, with its new attributes.
    if (m_session->editIfItEvaluates(tr("Set attributes of %1").arg(regionName),
                                     [&](EditableDocument& d) { d.addOperation(op); }))
        setSelection(Selection::regionOf(surfaceName, region));
}

// A material for the attributes dialog's New button: named by the user, with steel's values
// (editable in the Materials panel afterwards), one undoable edit.
std::optional<QString> MainWindow::defineMaterial() {
    bool ok = false;
    const QString name = QInputDialog::getText(this, tr("New material"), tr("Name:"), QLineEdit::Normal, "S355", &ok).trimmed();
    if (!ok || name.isEmpty()) return std::nullopt;
    if (m_session->document().model().findMaterial(name.toStdString())) return name;
    if (!m_materials->addMaterial(name)) return std::nullopt;
    return name;
}

// The analysis tools: the click becomes the entry's point ("near" or the force's point), so
// the saved model replays headless to the same supports and loads.
void MainWindow::runAnalysisTool(const ViewportPick& pick) {
    const Evaluation* ev = m_session->document().displayEvaluation();
    if (!ev) return;
    const Model& model = m_session->document().model();
    if (m_tool == Tool::AddSupport && m_analysis->supportsOnPlane()) {
        // The click gives the plane's point only; the dialog gives the rest.
        if (pick.surface < 0 || std::size_t(pick.surface) >= ev->surfaces.size()) {
            showMessage(MessageLevel::Warning, tr("Add support: click on the model for the plane's point, or use "
                                                  "On a plane... in the Analysis panel to type it"));
            return;
        }
        m_analysis->addSupportOnPlane(pick.world);
        return;
    }
    if (m_tool == Tool::AddSupport) {
        // Within a few pixels of a drawn boundary or trimming curve (also beside the surface).
        const double radius = 8.0 * m_viewport->devicePixelRatioF();
        const auto line = nearestLine(m_viewport->camera(), pick.pixel, m_viewport->scene(), radius,
                                      m_viewport->hiddenSurfaces());
        if (!line || line->surface < 0 || std::size_t(line->surface) >= ev->surfaces.size()) {
            showMessage(MessageLevel::Warning, tr("Add support: click on a boundary or trimming curve"));
            return;
        }
        const Vec3 near(line->world.x, line->world.y, line->world.z);
        m_analysis->addSupportAt(ev->surfaces[std::size_t(line->surface)].name, near);  // selected by supportAdded
        return;
    }
    if (pick.surface < 0 || std::size_t(pick.surface) >= ev->surfaces.size()) {
        showMessage(MessageLevel::Warning, m_tool == Tool::AddPressure ? tr("Add pressure: pick a region of a surface")
                                                                       : tr("Add force: pick a point on a surface"));
        return;
    }
    const bool added = m_tool == Tool::AddPressure
                           ? m_analysis->addPressureAt(ev->surfaces[std::size_t(pick.surface)].name, pick.world)
                           : m_analysis->addForceAt(pick.world);
    if (!added) return;
    const std::size_t c = m_analysis->caseIndex();
    if (model.analysis && c < model.analysis->cases.size())
        setSelection(Selection::load(int(c), int(model.analysis->cases[c].loads.size()) - 1));
}

void MainWindow::deleteSelected() {
    const Selection s = m_selection;
    if (s.kind == Selection::Kind::Support) {
        m_session->editAnalysis(tr("Delete support %1").arg(s.index + 1),
                                [&](EditableDocument& d) { d.removeSupport(std::size_t(s.index)); });
    } else if (s.kind == Selection::Kind::Load) {
        m_session->editAnalysis(tr("Delete load %1").arg(s.index + 1), [&](EditableDocument& d) {
            d.removeLoad(std::size_t(s.loadCase), std::size_t(s.index));
        });
    } else if (s.kind == Selection::Kind::Operation) {
        m_session->edit(tr("Delete operation %1").arg(s.index + 1),
                        [&](EditableDocument& d) { d.removeOperation(std::size_t(s.index)); });
    } else if (s.isSurfaceLike()) {
        // Surfaces are not deleted here; a Boolean's result goes with its operation, which
        // later operations may still name, so the user deletes it knowingly.
        const Model& model = m_session->document().model();
        if (const auto op = booleanProducing(model, s.name)) {
            showMessage(MessageLevel::Warning,
                        tr("Delete: %1 is the result of operation %2 (boolean); select and delete "
                           "that operation to remove it")
                            .arg(qs(s.name))
                            .arg(*op + 1));
        } else {
            runDeleteCommand(*m_session, entitiesOf(s), [this](QDialog& d) { return runDialog(d); }, this);
        }
    } else if (s.isCurveLike()) {
        runDeleteCommand(*m_session, entitiesOf(s), [this](QDialog& d) { return runDialog(d); }, this);
    }
}

// --- refresh --------------------------------------------------------------------------------

void MainWindow::onEvaluated() {
    refreshHandles();
    schedulePanelRefresh();
    updateTitle();
}

void MainWindow::schedulePanelRefresh() {
    if (m_session->isDragging()) {
        if (!m_panelTimer.isActive()) m_panelTimer.start(kPanelRefreshDuringDragMs);
    } else {
        m_panelTimer.start(0);
    }
}

void MainWindow::refreshPanels() {
    const Model& model = m_session->document().model();
    // A selection whose entity is gone (undo of an add, open) falls back to nothing.
    bool exists = true;
    switch (m_selection.kind) {
        case Selection::Kind::Curve:
        case Selection::Kind::CurvePoint:
            exists = model.findCurve(m_selection.name) != nullptr;
            break;
        case Selection::Kind::Surface:
        case Selection::Kind::Region:
            exists = modelHasSurface(model, m_selection.name);  // a Boolean's result too
            break;
        case Selection::Kind::Operation:
            exists = std::size_t(m_selection.index) < model.operations.size();
            break;
        case Selection::Kind::Support:
            exists = model.analysis && std::size_t(m_selection.index) < model.analysis->supports.size();
            break;
        case Selection::Kind::Load:
            exists = model.analysis && std::size_t(m_selection.loadCase) < model.analysis->cases.size() &&
                     std::size_t(m_selection.index) < model.analysis->cases[std::size_t(m_selection.loadCase)].loads.size();
            break;
        case Selection::Kind::Analysis:
        case Selection::Kind::None:
            break;
    }
    if (!exists) m_selection = Selection::none();
    m_tree->rebuild(model, m_session->document().displayEvaluation(), m_selection);
    m_properties->showSelection(m_selection);
    refreshQuality();
    syncSelectionToViews();
}

void MainWindow::refreshHandles() {
    std::vector<Handle> shown;
    if (m_tool == Tool::Select || m_tool == Tool::Drag) {
        const EditableDocument& doc = m_session->document();
        std::vector<std::string> curves;  // curves whose handles the selection shows
        std::string surface;
        if (m_selection.isCurveLike()) curves.push_back(m_selection.name);
        if (m_selection.isSurfaceLike()) {
            surface = m_selection.name;
            if (const SurfaceSpec* s = doc.model().findSurface(surface); s && s->kind == SurfaceKind::Coons)
                curves.assign(s->boundary.begin(), s->boundary.end());
        }
        for (auto& h : doc.handles()) {
            bool selected = false;
            switch (h.entity) {
                case HandleEntity::Curve:
                    selected = std::find(curves.begin(), curves.end(), h.name) != curves.end();
                    break;
                case HandleEntity::Surface: selected = h.name == surface; break;
                case HandleEntity::Operation:
                    selected = m_selection.kind == Selection::Kind::Operation && m_selection.index == h.operation;
                    break;
            }
            if (m_tool == Tool::Drag || selected) shown.push_back(std::move(h));
        }
    }
    m_viewport->setHandles(std::move(shown));
}

void MainWindow::refreshQuality() {
    const Evaluation* ev = m_session->document().displayEvaluation();
    if (!ev) {
        m_quality->setStats(tr("nothing (no evaluation)"), QualityStats{});
        return;
    }
    const bool whole =
        m_quality->scope() == QualityPanel::Scope::WholeModel || !m_selection.isSurfaceLike();
    const EvaluatedSurface* surface = whole ? nullptr : ev->findSurface(m_selection.name);
    if (!surface) {
        // Per surface, cached by the document's surface versions: on a large model a drag
        // next to a big surface must not recompute that surface's alphas at every refresh.
        const EditableDocument& doc = m_session->document();
        const bool versioned =
            ev == doc.evaluation() && doc.surfaceVersions().size() == ev->surfaces.size();
        std::vector<QualityStats> parts;
        for (std::size_t i = 0; i < ev->surfaces.size(); ++i) {
            const EvaluatedSurface& s = ev->surfaces[i];
            if (!versioned) {
                parts.push_back(surfaceQuality(s.mesh));
                continue;
            }
            auto& cached = m_qualityCache[s.name];
            if (cached.first != doc.surfaceVersions()[i]) {
                cached = {doc.surfaceVersions()[i], surfaceQuality(s.mesh)};
            }
            parts.push_back(cached.second);
        }
        m_quality->setStats(tr("the whole model"), combineQuality(parts));
        return;
    }
    if (m_selection.kind == Selection::Kind::Region) {
        std::vector<double> alphas;
        for (auto f : surface->mesh.mesh().faces())
            if (surface->mesh.faceRegion(f) == m_selection.region)
                alphas.push_back(surface->mesh.faceAlpha(f));
        m_quality->setStats(tr("%1 region %2").arg(qs(surface->name)).arg(m_selection.region),
                            qualityStats(alphas));
        return;
    }
    m_quality->setStats(qs(surface->name), surfaceQuality(surface->mesh));
}

void MainWindow::updateTitle() {
    const QString path = m_session->filePath();
    const QString name =
        path.isEmpty() ? qs(m_session->document().model().name) : QFileInfo(path).fileName();
    setWindowTitle(tr("%1[*] — ShellForge").arg(name.isEmpty() ? tr("untitled") : name));
    setWindowModified(m_session->isModified());
}

void MainWindow::showMessage(MessageLevel level, const QString& text) {
    m_messages->addMessage(level, text);
    if (level == MessageLevel::Error) statusBar()->showMessage(text, 8000);
}

void MainWindow::showGlReady(const QString& version) {
    m_glStatus->setText(tr("OpenGL %1").arg(version));
    m_glStatus->setToolTip(m_viewport->glRendererName());
}

void MainWindow::showGlFailure(const QString& error) {
    m_glStatus->setText(tr("OpenGL unavailable"));
    m_glStatus->setToolTip(error);
    showMessage(MessageLevel::Error, tr("The 3D viewport could not start: %1").arg(error));
    // Non-modal: a blocking dialog would stall scripted runs and tests.
    auto* box = new QMessageBox(QMessageBox::Critical, tr("ShellForge"),
                                tr("The 3D viewport could not start."), QMessageBox::Ok, this);
    box->setInformativeText(tr("ShellForge needs OpenGL 3.3 core profile."));
    box->setDetailedText(error);
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->open();
}

}  // namespace shellforge
