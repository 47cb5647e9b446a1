// The real main window on a real display (xvfb + Mesa llvmpipe under ctest): open an example,
// orbit, pick, drag a curve point and undo, save and reopen, broken files, autosave recovery,
// export, and the --screenshot mode of the shellforge executable.
#include <QScreen>

#include "../core/facet_files.h"
#include "../core/facet_shapes.h"
#include <QDockWidget>
#include <QStatusBar>
#include <QLineEdit>
#include <QListWidget>
#include <QRegularExpression>
#include <QLabel>
#include <QJsonObject>
#include <QJsonDocument>
#include <QJsonArray>
#include <QAction>
#include <QApplication>
#include <QColor>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFile>
#include <QImage>
#include <QKeySequence>
#include <QOpenGLContext>
#include <QProcess>
#include <QSettings>
#include <QSpinBox>
#include <QStandardPaths>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QTreeWidgetItem>
#include <QUndoStack>
#include <QtTest>
#include <cmath>
#include <random>
#include <set>
#include <string>

#include <QCheckBox>
#include <QComboBox>
#include <QPushButton>
#include <QTableWidget>

#include "analysis_panel.h"
#include "analysis_text.h"
#include "attributes_dialog.h"
#include "boolean_dialog.h"
#include "export_dialog.h"
#include "support_dialog.h"
#include "main_window.h"
#include "ui_test_support.h"
#include "materials_panel.h"
#include "mesh/quality.h"
#include "model/analysis.h"
#include "messages_panel.h"
#include "model_tree.h"
#include "properties_panel.h"
#include "quality_panel.h"
#include "viewport_widget.h"

using namespace shellforge;

namespace {

QString examplePath(const char* name) {
    return QString(SHELLFORGE_SOURCE_DIR "/resources/examples/%1.json").arg(name);
}

// Vertex positions of every surface of an evaluation, in order.
std::vector<std::vector<Vec3>> positions(const Evaluation& ev) {
    std::vector<std::vector<Vec3>> out;
    for (const auto& s : ev.surfaces) {
        out.emplace_back();
        for (auto v : s.mesh.mesh().vertices()) out.back().push_back(s.mesh.position(v));
    }
    return out;
}

QString lastMessage(MainWindow* window) { return uitest::lastMessage(*window); }

// The first number in a label such as "cylinder, 9204 faces".
long long firstNumber(const QString& text) {
    const QRegularExpressionMatch m = QRegularExpression("(\\d+) faces").match(text);
    return m.hasMatch() ? m.captured(1).toLongLong() : -1;
}

// Runs shellforge-cli run on a model into `out`; its report and its stderr.
std::pair<QJsonObject, QString> runCli(const QString& model, const QString& out) {
    QProcess process;
    process.start(SHELLFORGE_BIN_DIR "/shellforge-cli", {"run", model, "--out", out, "--quiet"});
    process.waitForFinished(120000);
    const QString err = QString::fromUtf8(process.readAllStandardError());
    QFile report(out + "/report.json");
    if (!report.open(QIODevice::ReadOnly)) return {QJsonObject(), err};
    return {QJsonDocument::fromJson(report.readAll()).object(), err};
}

// What is wrong with a Boolean dialog's candidates: one that failed, or a blank preview. With
// SHELLFORGE_DIALOG_PNG set, the dialog is also saved there as a picture (to look at it).
QStringList candidateProblems(BooleanDialog& dialog);

// The faces the CLI's report gives `surface` of the model at `path` (-1 if it failed).
long long cliFaces(const QString& path, const QString& surface) {
    const QString out = path + "_out";
    QDir().mkpath(out);
    const QJsonObject report = runCli(path, out).first;
    if (!report.value("ok").toBool()) return -1;
    return report.value("surfaces").toObject().value(surface).toObject().value("faces").toInteger(-1);
}

QStringList candidateProblems(BooleanDialog& dialog) {
    QStringList problems;
    for (int i = 0; i < BooleanDialog::kCandidates; ++i) {
        if (!dialog.candidate(i).result) problems << QString("candidate %1 failed: %2").arg(i).arg(dialog.candidate(i).error);
        // Something drawn over the background (the corner pixel).
        const QImage preview = dialog.preview(i);
        int drawn = 0;
        for (int y = 0; y < preview.height(); y += 4)
            for (int x = 0; x < preview.width(); x += 4) drawn += preview.pixel(x, y) != preview.pixel(0, 0);
        if (drawn < 20) problems << QString("candidate %1 has an empty preview").arg(i);
    }
    if (qEnvironmentVariableIsSet("SHELLFORGE_DIALOG_PNG")) {
        dialog.show();
        QTest::qWait(50);
        dialog.grab().save(qEnvironmentVariable("SHELLFORGE_DIALOG_PNG"));
    }
    return problems;
}

}  // namespace

class TestMainWindow : public QObject {
    Q_OBJECT

private slots:
    void initTestCase();
    void init();
    void cleanup();
    void startsEmptyWithQuitAction();
    void viewportInitializesCoreProfile();
    void opensExample();
    void orbitDragChangesCamera();
    void wheelZoomsAndFitRestores();
    void clickPicksSurfaceAndTreeFollows();
    void treeSelectionSelectsInViewport();
    void dragCurvePointChangesMeshAndUndoRestoresIt();
    void axisConstrainedDragMovesAlongTheAxisOnly();
    void failingDragKeepsLastGoodMeshAndReportsOnce();
    void propertiesPanelEditsAreUndoable();
    void saveAndReopenGiveTheSameModel();
    void brokenModelReportsErrorAndWindowStaysUsable();
    void failingEvaluationKeepsLastGoodMesh();
    void intersectToolRefusesAnOperationThatFails();
    void removeRegionToolAddsOperation();
    void keepRegionToolRemovesTheOtherRegions();
    void setAttributesToolUsesThePrompt();
    void qualityPanelFollowsSelection();
    void parameterSpaceViewShowsTheSurface();
    void exportWritesEveryFormat();
    void exportOfADeckAsksForTheElementShape();
    void autosaveIsOfferedAfterACrashAndRemovedOnCleanExit();
    void screenshotWritesANonUniformPng();
    void screenshotOfABrokenModelFails();
    void quitActionClosesWindow();
    void sketchToolExtrudesAndReplaysHeadless();
    void sketchToolRefusesBadStrokes();
    void sketchToolTakesHandDrawnStrokes();

    void countsAgreeWithTheCliReport_data();
    void countsAgreeWithTheCliReport();
    void warningsOfTheCliReachTheMessagesPanelOnce();
    void treeKeepsExpandedRowsAfterAnEdit();
    void redoHasCtrlYAndCtrlShiftZ();
    void windowOpensAtASizeForTheScreen();

    void materialsPanelAddsEditsAndRefusesAsTheReaderDoes();
    void supportPickedOnABoundaryHoldsTheNodesTheReportCounts();
    void pressurePickedOnARegionColoursItsFaces();
    void hydrostaticDrawsTheWaterPlaneAndRefusedLoadsChangeNothing();
    void attributesDialogOffersTheModelsMaterials();
    void gravityWithoutThicknessIsRefusedAsTheCliRefusesIt();
    void namedLoadCasesAreDrawnFromTheFirstAndSwitched();
    void forcesTypedOrPickedTotalWhatTheyAre();
    void symmetrySupportOnAPlaneHoldsTheNodesTheReportCounts();
    void pressureOnAWholeSurfaceCoversEveryKeptRegion();
    void supportsAndLoadsAreEditedInPlaceAsOneStep();

    void importedStlReportsItsRepairsInMessagesAndProperties();
    void booleanToolAddsTheChosenCandidateAsOneOperation();
    void booleanResultIsListedSelectableAndNotDeletedAlone();
    void draggingAnOperandReRunsTheBoolean();
    void draggingAFacetedOperandMovesTheShownUnion();

    void frontalPlaneIsEditedFromPropertiesAndUndone();
    void mesherComboSwitchesAStructuredPlaneToFrontalAndBack();
    void attractorHandleAndMetricLengthColouringOfAFrontalPlane();
private:
    // A frontal plane "deck" (size 0.1, one adaptive pass, a point attractor), a structured
    // plane "plate" (4 x 4) beside it and a frontal plane "holed" with a square hole (trimmed),
    // opened in the window.
    void openFrontalPlanes();
    QString propertyText(const char* objectName) const;
    // The two faceted surfaces of the deck module example, without its operations.
    QString writeModuleAndPipeModel();
    // Box (lo, hi) of an evaluated surface's vertices.
    std::pair<Vec3, Vec3> surfaceBox(const std::string& name) const;
    template <class T>
    T* analysisChild(const char* name) const;
    QPoint facingPoint(double radius, double z) const;
    void showAndWaitForGl();
    void checkCountsAgree(const QString& modelPath);
    void openPlatform();
    void openDeck();
    void drawStroke(const std::vector<Vec3>& points);
    void drawPixels(const std::vector<QPoint>& pixels);
    QPoint widgetPoint(const Vec3& world) const;

    MainWindow* m_window = nullptr;
    QTemporaryDir m_dir;
};

void TestMainWindow::initTestCase() {
    // Settings, recent files and the autosave go to a test location, not the user's.
    uitest::isolateSettings("ShellForgeTest");
    QVERIFY(m_dir.isValid());
}

void TestMainWindow::init() {
    m_window = new MainWindow;
    m_window->setInteractive(false);
}

void TestMainWindow::cleanup() {
    delete m_window;
    m_window = nullptr;
    QFile::remove(MainWindow::autosavePath());
}

void TestMainWindow::showAndWaitForGl() {
    const QString gl = uitest::showAndWaitForGl(*m_window);
    QVERIFY2(gl.isEmpty(), qPrintable(gl));
}

void TestMainWindow::openPlatform() {
    showAndWaitForGl();
    // The deck plates (seven untrimmed plates): the tests below pick them by position.
    QVERIFY(m_window->openFile(examplePath("deck_plates")));
    QTRY_COMPARE(m_window->viewport()->scene().surfaces.size(), std::size_t(7));
    // A top view framed on the model: every test below knows where things are.
    m_window->viewport()->setStandardView(StandardView::Top);
    QTest::qWait(50);
}

// Where a world point appears in the viewport, in widget (logical) coordinates.
QPoint TestMainWindow::widgetPoint(const Vec3& world) const { return uitest::widgetPoint(*m_window->viewport(), world); }

void TestMainWindow::startsEmptyWithQuitAction() {
    QVERIFY(m_window->windowTitle().contains("ShellForge"));
    QVERIFY(m_window->windowTitle().contains("untitled"));
    QVERIFY(m_window->viewport() != nullptr);
    QAction* quit = m_window->findChild<QAction*>("actionQuit");
    QVERIFY(quit != nullptr);
    QCOMPARE(quit, m_window->quitAction());
    QCOMPARE(quit->shortcut(), QKeySequence(Qt::CTRL | Qt::Key_Q));
    QVERIFY(!m_window->session()->isModified());
    QVERIFY(m_window->session()->document().model().surfaces.empty());
}

void TestMainWindow::viewportInitializesCoreProfile() {
    showAndWaitForGl();
    const QSurfaceFormat format = m_window->viewport()->context()->format();
    QCOMPARE(format.profile(), QSurfaceFormat::CoreProfile);
    QVERIFY(format.depthBufferSize() >= 24);
    QVERIFY(format.majorVersion() * 10 + format.minorVersion() >= 33);
    QVERIFY2(m_window->glStatusText().contains(m_window->viewport()->glVersion()),
             qPrintable(m_window->glStatusText()));
}

void TestMainWindow::opensExample() {
    openPlatform();
    QVERIFY(m_window->windowTitle().contains("deck_plates.json"));
    QVERIFY(!m_window->session()->isModified());
    const RenderScene& scene = m_window->viewport()->scene();
    QCOMPARE(scene.surfaces[0].name, std::string("column"));
    QCOMPARE(scene.triangleCount(), std::size_t(7408));
    // The tree lists the model: 7 curves, 7 surfaces (with a region each), 7 operations, and
    // an empty analysis section.
    ModelTree* tree = m_window->modelTree();
    QCOMPARE(tree->topLevelItemCount(), 4);
    QCOMPARE(tree->topLevelItem(3)->childCount(), 0);
    QCOMPARE(tree->topLevelItem(0)->childCount(), 7);
    QCOMPARE(tree->topLevelItem(1)->childCount(), 7);
    QCOMPARE(tree->topLevelItem(1)->child(5)->text(0), QString("deck_south"));
    QCOMPARE(tree->topLevelItem(1)->child(5)->childCount(), 1);
    QCOMPARE(tree->topLevelItem(2)->childCount(), 7);
    // The picture is not just the background: the centre shows the deck.
    const QImage image = m_window->viewport()->grabFramebuffer();
    const QColor centre = image.pixelColor(image.width() / 2, image.height() / 2);
    const QColor corner = image.pixelColor(2, image.height() - 3);
    QVERIFY(centre != corner);
}

void TestMainWindow::orbitDragChangesCamera() {
    openPlatform();
    ViewportWidget* viewport = m_window->viewport();
    const double yaw = viewport->camera().yaw();
    const double pitch = viewport->camera().pitch();
    const QPoint start = viewport->rect().center();
    QTest::mousePress(viewport, Qt::LeftButton, Qt::NoModifier, start);
    for (int i = 1; i <= 8; ++i) QTest::mouseMove(viewport, start + QPoint(10 * i, -4 * i));
    QTest::mouseRelease(viewport, Qt::LeftButton, Qt::NoModifier, start + QPoint(80, -32));
    QVERIFY2(std::abs(viewport->camera().yaw() - yaw) > 5.0,
             qPrintable(QString("yaw %1 -> %2").arg(yaw).arg(viewport->camera().yaw())));
    QVERIFY(std::abs(viewport->camera().pitch() - pitch) > 1.0);
    // An orbit is not a click: nothing got selected.
    QCOMPARE(m_window->selection().kind, Selection::Kind::None);

    // Shift + left drag pans: the pivot moves, the orientation stays.
    const glm::dvec3 pivot = viewport->camera().pivot();
    const double yawAfter = viewport->camera().yaw();
    QTest::mousePress(viewport, Qt::LeftButton, Qt::ShiftModifier, start);
    for (int i = 1; i <= 5; ++i) QTest::mouseMove(viewport, start + QPoint(8 * i, 0));
    QTest::mouseRelease(viewport, Qt::LeftButton, Qt::ShiftModifier, start + QPoint(40, 0));
    QVERIFY(glm::length(viewport->camera().pivot() - pivot) > 1e-6);
    QCOMPARE(viewport->camera().yaw(), yawAfter);
}

void TestMainWindow::wheelZoomsAndFitRestores() {
    openPlatform();
    ViewportWidget* viewport = m_window->viewport();
    const double distance = viewport->camera().distance();
    const QPoint centre = viewport->rect().center();
    QWheelEvent wheel(centre, viewport->mapToGlobal(centre), QPoint(), QPoint(0, 240), Qt::NoButton,
                      Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(viewport, &wheel);
    QVERIFY(viewport->camera().distance() < distance);
    viewport->fitAll();
    QVERIFY(std::abs(viewport->camera().distance() - distance) < 1e-6 * distance);
    // Projection toggle and standard views keep a valid camera.
    viewport->toggleProjection();
    QCOMPARE(viewport->camera().projectionMode(), ProjectionMode::Orthographic);
    viewport->setStandardView(StandardView::Iso);
    viewport->toggleProjection();
    QCOMPARE(viewport->camera().projectionMode(), ProjectionMode::Perspective);
}

void TestMainWindow::clickPicksSurfaceAndTreeFollows() {
    openPlatform();
    ViewportWidget* viewport = m_window->viewport();
    // Hovering highlights what is under the cursor.
    QTest::mouseMove(viewport, widgetPoint(Vec3(12, 8, 12)));
    QTRY_COMPARE(viewport->hoveredSurface(), 5);
    // The middle of the south deck, seen from the top, away from every curve.
    QTest::mouseClick(viewport, Qt::LeftButton, Qt::NoModifier, widgetPoint(Vec3(12, 8, 12)));
    QCOMPARE(m_window->selection().kind, Selection::Kind::Surface);
    QCOMPARE(m_window->selection().name, std::string("deck_south"));
    QTreeWidgetItem* item = m_window->modelTree()->currentItem();
    QVERIFY(item != nullptr);
    QCOMPARE(item->text(0), QString("deck_south"));
    QCOMPARE(viewport->displayOptions().selectedSurface, 6 - 1);

    // Next to the deck's south edge: the curve there.
    QTest::mouseClick(viewport, Qt::LeftButton, Qt::NoModifier, widgetPoint(Vec3(12, 0.05, 12)));
    QCOMPARE(m_window->selection().kind, Selection::Kind::Curve);
    QCOMPARE(m_window->selection().name, std::string("deck_south_edge"));
    QCOMPARE(m_window->modelTree()->currentItem()->text(0), QString("deck_south_edge"));

    // Off the model: nothing.
    QTest::mouseClick(viewport, Qt::LeftButton, Qt::NoModifier, QPoint(3, 3));
    QCOMPARE(m_window->selection().kind, Selection::Kind::None);
}

void TestMainWindow::treeSelectionSelectsInViewport() {
    openPlatform();
    ModelTree* tree = m_window->modelTree();
    tree->setCurrentItem(tree->topLevelItem(1)->child(0));  // column
    QCOMPARE(m_window->selection().name, std::string("column"));
    QCOMPARE(m_window->viewport()->displayOptions().selectedSurface, 0);
    // The column's handles (centre, axis end, radius) are shown for dragging.
    QCOMPARE(m_window->viewport()->handles().size(), std::size_t(3));
}

void TestMainWindow::dragCurvePointChangesMeshAndUndoRestoresIt() {
    openPlatform();
    m_window->setTool(Tool::Drag);
    ViewportWidget* viewport = m_window->viewport();
    DocumentSession* session = m_window->session();
    const Model original = session->document().model();
    const auto before = positions(*session->document().evaluation());

    // The west end of deck_middle, shared by both decks and two west edges.
    int handle = -1;
    for (std::size_t i = 0; i < viewport->handles().size(); ++i) {
        const Handle& h = viewport->handles()[i];
        if (h.name == "deck_middle" && h.key == "points" && h.index == 1) handle = int(i);
    }
    QVERIFY(handle >= 0);
    const Vec3 start = viewport->handles()[std::size_t(handle)].position;
    const QPoint from = widgetPoint(start);
    QTest::mousePress(viewport, Qt::LeftButton, Qt::NoModifier, from);
    QVERIFY(session->isDragging());
    for (int i = 1; i <= 6; ++i) QTest::mouseMove(viewport, from + QPoint(-5 * i, -4 * i));
    QTest::mouseRelease(viewport, Qt::LeftButton, Qt::NoModifier, from + QPoint(-30, -24));
    QVERIFY(!session->isDragging());

    // The point moved in the plane facing the (top) view: x and y changed, z did not.
    const CurveSpec* middle = session->document().model().findCurve("deck_middle");
    QVERIFY(middle->points[1].x() < start.x() - 0.5);
    QVERIFY(middle->points[1].y() > start.y() + 0.5);
    QVERIFY(std::abs(middle->points[1].z() - start.z()) < 1e-9);
    // The curves meeting it came along, the decks re-meshed and evaluation succeeded.
    QCOMPARE(session->document().model().findCurve("deck_west_south")->points[0],
             middle->points[1]);
    QVERIFY2(!session->document().hasError(), session->document().error().c_str());
    const auto after = positions(*session->document().evaluation());
    QCOMPARE(after[0], before[0]);  // the column did not change
    QVERIFY(after[5] != before[5]);
    QVERIFY(after[6] != before[6]);
    QCOMPARE(session->undoStack()->count(), 1);  // the whole drag is one step
    QVERIFY(session->isModified());

    session->undoStack()->undo();
    QVERIFY(session->document().model() == original);
    QVERIFY(positions(*session->document().evaluation()) == before);
    QVERIFY(!session->isModified());
    session->undoStack()->redo();
    QVERIFY(positions(*session->document().evaluation()) == after);
}

void TestMainWindow::axisConstrainedDragMovesAlongTheAxisOnly() {
    openPlatform();
    m_window->setTool(Tool::Drag);
    ViewportWidget* viewport = m_window->viewport();
    viewport->setStandardView(StandardView::Iso);
    QTest::qWait(20);
    int handle = -1;
    for (std::size_t i = 0; i < viewport->handles().size(); ++i) {
        const Handle& h = viewport->handles()[i];
        if (h.name == "column" && h.kind == HandleKind::AxisEnd) handle = int(i);
    }
    QVERIFY(handle >= 0);
    const QPoint from = widgetPoint(viewport->handles()[std::size_t(handle)].position);
    viewport->setFocus();
    QTest::mousePress(viewport, Qt::LeftButton, Qt::NoModifier, from);
    QTest::keyPress(viewport, Qt::Key_Z);
    for (int i = 1; i <= 4; ++i) QTest::mouseMove(viewport, from + QPoint(3 * i, -8 * i));
    QTest::mouseRelease(viewport, Qt::LeftButton, Qt::NoModifier, from + QPoint(12, -32));
    QTest::keyRelease(viewport, Qt::Key_Z);
    const SurfaceSpec* column = m_window->session()->document().model().findSurface("column");
    // Straight up: the axis stays vertical, the column grows.
    QVERIFY(std::abs(column->axis.x()) < 1e-9 && std::abs(column->axis.y()) < 1e-9);
    QVERIFY2(column->height > 33.0, qPrintable(QString::number(column->height)));
}

void TestMainWindow::failingDragKeepsLastGoodMeshAndReportsOnce() {
    showAndWaitForGl();
    QVERIFY(m_window->openFile(examplePath("torus")));
    ViewportWidget* viewport = m_window->viewport();
    viewport->setStandardView(StandardView::Top);
    m_window->setTool(Tool::Drag);
    QTest::qWait(20);
    DocumentSession* session = m_window->session();
    int handle = -1;
    for (std::size_t i = 0; i < viewport->handles().size(); ++i)
        if (viewport->handles()[i].kind == HandleKind::MinorRadiusPoint) handle = int(i);
    QVERIFY(handle >= 0);
    const Vec3 start = viewport->handles()[std::size_t(handle)].position;  // (3.5, 0, 0)
    QTest::mousePress(viewport, Qt::LeftButton, Qt::NoModifier, widgetPoint(start));
    // A little outwards: still a torus.
    QTest::mouseMove(viewport, widgetPoint(Vec3(3.7, 0, 0)));
    QVERIFY2(!session->document().hasError(), session->document().error().c_str());
    const auto good = positions(*session->document().evaluation());
    const int messagesBefore = m_window->messagesPanel()->count();
    // Beyond the major radius: every step fails, the picture stays the last good one.
    for (double x : {6.6, 6.8, 7.0, 7.2}) {
        QTest::mouseMove(viewport, widgetPoint(Vec3(x, 0, 0)));
        QVERIFY(session->document().hasError());
        QVERIFY(positions(*session->document().displayEvaluation()) == good);
    }
    QVERIFY2(m_window->messagesPanel()->lastError().contains("minor radius"),
             qPrintable(m_window->messagesPanel()->lastError()));
    // One message for the whole failing stretch, not one per mouse move.
    QCOMPARE(m_window->messagesPanel()->count(), messagesBefore + 1);
    QVERIFY(QApplication::activeModalWidget() == nullptr);
    // Back inside: it evaluates again.
    QTest::mouseMove(viewport, widgetPoint(Vec3(3.9, 0, 0)));
    QTest::mouseRelease(viewport, Qt::LeftButton, Qt::NoModifier, widgetPoint(Vec3(3.9, 0, 0)));
    QVERIFY(!session->document().hasError());
    QVERIFY(std::abs(session->document().model().findSurface("ring")->minorRadius - 0.9) < 0.05);
    QCOMPARE(session->undoStack()->count(), 1);
}

void TestMainWindow::propertiesPanelEditsAreUndoable() {
    openPlatform();
    m_window->setSelection(Selection::surface("column"));
    QTest::qWait(10);
    auto* radius = m_window->propertiesPanel()->findChild<QDoubleSpinBox*>("radius");
    QVERIFY(radius != nullptr);
    QCOMPARE(radius->value(), 7.0);
    radius->setValue(6.0);
    emit radius->editingFinished();
    DocumentSession* session = m_window->session();
    QCOMPARE(session->document().model().findSurface("column")->radius, 6.0);
    QCOMPARE(session->undoStack()->count(), 1);
    session->undoStack()->undo();
    QCOMPARE(session->document().model().findSurface("column")->radius, 7.0);
    // A value a model file could not hold is refused with a message (spin boxes allow 0 for
    // a cone's radii; here the segment count of a curve).
    m_window->setSelection(Selection::curve("deck_middle"));
    QTest::qWait(10);
    auto* segments = m_window->propertiesPanel()->findChild<QSpinBox*>("curveSegments");
    QVERIFY(segments != nullptr);
    segments->setValue(30);
    emit segments->editingFinished();
    // deck_middle's opposite sides have 24 segments: the edit stays, evaluation reports it.
    QCOMPARE(*session->document().model().findCurve("deck_middle")->segments, 30);
    QVERIFY(session->document().hasError());
    QVERIFY(m_window->messagesPanel()->lastError().contains("equal segment counts"));
    session->undoStack()->undo();
    QVERIFY(!session->document().hasError());
}

void TestMainWindow::saveAndReopenGiveTheSameModel() {
    openPlatform();
    DocumentSession* session = m_window->session();
    QVERIFY(session->edit("test edit", [](EditableDocument& d) {
        d.setSurfaceParameter("column", "radius", 6.5);
        d.setCurvePoint("deck_north_edge", "center", 0, Vec3(18.5, 18.0, 12));
    }));
    QVERIFY(session->isModified());
    const QString path = m_dir.filePath("saved.json");
    QVERIFY(m_window->saveFile(path));
    QVERIFY(!session->isModified());
    QVERIFY(m_window->windowTitle().contains("saved.json"));
    const Model saved = session->document().model();

    MainWindow other;
    other.setInteractive(false);
    QVERIFY(other.openFile(path));
    QVERIFY(other.session()->document().model() == saved);
    QVERIFY(readModelFile(path.toStdString()) == saved);
    // A save into a missing folder fails with a message and leaves everything as it was.
    QVERIFY(!m_window->saveFile(m_dir.filePath("missing/folder/x.json")));
    QVERIFY(m_window->messagesPanel()->lastError().contains("Cannot save"));
    QCOMPARE(session->filePath(), QFileInfo(path).absoluteFilePath());
}

void TestMainWindow::brokenModelReportsErrorAndWindowStaysUsable() {
    openPlatform();
    const QString broken = m_dir.filePath("broken.json");
    {
        QFile f(broken);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write(
            "{\"shellforge\": 1, \"surfaces\": {\"s\": {\"type\": \"sphere\", \"center\": [0, 0, "
            "0],"
            " \"radius\": -2, \"segments\": [8, 8]}}}");
    }
    QVERIFY(!m_window->openFile(broken));
    const QString error = m_window->messagesPanel()->lastError();
    QVERIFY2(error.contains("broken.json") && error.contains("radius"), qPrintable(error));
    // The deck plates are still open and usable: picking and editing still work.
    QCOMPARE(m_window->session()->document().model().name, std::string("deck_plates"));
    QTest::mouseClick(m_window->viewport(), Qt::LeftButton, Qt::NoModifier,
                      widgetPoint(Vec3(12, 8, 12)));
    QCOMPARE(m_window->selection().name, std::string("deck_south"));
    QVERIFY(m_window->session()->edit(
        "radius", [](EditableDocument& d) { d.setSurfaceParameter("column", "radius", 6); }));
    // A file that is not JSON at all, and one that does not exist: messages, no dialog.
    QFile f(m_dir.filePath("garbage.json"));
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("\x01\x02 not json");
    f.close();
    QVERIFY(!m_window->openFile(f.fileName()));
    QVERIFY(m_window->messagesPanel()->lastError().contains("not valid JSON"));
    QVERIFY(!m_window->openFile(m_dir.filePath("nothere.json")));
    QVERIFY(m_window->messagesPanel()->lastError().contains("cannot open"));
    QVERIFY(QApplication::activeModalWidget() == nullptr);
}

void TestMainWindow::failingEvaluationKeepsLastGoodMesh() {
    openPlatform();
    DocumentSession* session = m_window->session();
    const auto before = positions(*session->document().evaluation());
    const int messages = m_window->messagesPanel()->count();
    // The arc's end off its circle: evaluation fails, the model keeps the edit.
    QVERIFY(session->edit("break", [](EditableDocument& d) {
        d.setCurvePoint("deck_north_edge", "end", 0, Vec3(40, 40, 12));
    }));
    QVERIFY(session->document().hasError());
    QVERIFY(m_window->messagesPanel()->count() > messages);
    QVERIFY(m_window->messagesPanel()->lastError().contains("deck_north_edge"));
    QCOMPARE(m_window->viewport()->scene().surfaces.size(), std::size_t(7));
    QVERIFY(positions(*session->document().displayEvaluation()) == before);
    session->undoStack()->undo();
    QVERIFY(!session->document().hasError());
}

void TestMainWindow::intersectToolRefusesAnOperationThatFails() {
    openPlatform();
    m_window->viewport()->setStandardView(StandardView::Iso);
    QTest::qWait(20);
    m_window->setTool(Tool::Intersect);
    ViewportWidget* viewport = m_window->viewport();
    DocumentSession* session = m_window->session();
    const Model before = session->document().model();
    const auto meshes = positions(*session->document().evaluation());
    const Vec3 a(30 + 7 * std::cos(-0.8), 30 + 7 * std::sin(-0.8), 0);
    QTest::mouseClick(viewport, Qt::LeftButton, Qt::NoModifier, widgetPoint(a));
    QCOMPARE(m_window->selection().name, std::string("column"));
    // The same surface again: said at once, nothing added.
    QTest::mouseClick(viewport, Qt::LeftButton, Qt::NoModifier, widgetPoint(a));
    QVERIFY2(lastMessage(m_window).contains("already picked"), qPrintable(lastMessage(m_window)));
    QVERIFY(m_window->statusBar()->currentMessage().contains("different second surface"));
    QTest::mouseClick(viewport, Qt::LeftButton, Qt::NoModifier, widgetPoint(Vec3(8, 28, 12)));
    QVERIFY(session->document().model() == before);
    QCOMPARE(session->undoStack()->count(), 0);
    QVERIFY(!session->document().hasError());
    QVERIFY(positions(*session->document().evaluation()) == meshes);
    const QString error = m_window->messagesPanel()->lastError();
    QVERIFY2(error.startsWith("Intersect column and deck_north: ") && error.contains("operations[7]") &&
                 error.contains("nothing was changed"),
             qPrintable(error));
    QCOMPARE(m_window->viewport()->scene().surfaces.size(), std::size_t(7));
}

void TestMainWindow::removeRegionToolAddsOperation() {
    openPlatform();
    m_window->setTool(Tool::RemoveRegion);
    QTest::mouseClick(m_window->viewport(), Qt::LeftButton, Qt::NoModifier,
                      widgetPoint(Vec3(12, 8, 12)));
    const Model& model = m_window->session()->document().model();
    const auto* removal = std::get_if<RemoveRegionSpec>(&model.operations.back());
    QVERIFY(removal);
    QCOMPARE(removal->surface, std::string("deck_south"));
    QVERIFY(!m_window->session()->document().hasError());
    // The deck is gone from the picture.
    QCOMPARE(m_window->viewport()->scene().surfaces[5].triangleCount(), std::size_t(0));
}

// Keep region on a Boolean's result (the deck module minus the pipe): the outer skin picked on
// the top, the bore removed; one undo step.
void TestMainWindow::keepRegionToolRemovesTheOtherRegions() {
    showAndWaitForGl();
    QVERIFY(m_window->openFile(examplePath("deck_module_cutout")));
    m_window->viewport()->setStandardView(StandardView::Top);
    QTest::qWait(50);
    m_window->setTool(Tool::KeepRegion);
    QTest::mouseClick(m_window->viewport(), Qt::LeftButton, Qt::NoModifier, widgetPoint(Vec3(0.4, 1.0, 1.0)));
    const Model& model = m_window->session()->document().model();
    const auto* keep = std::get_if<KeepRegionSpec>(&model.operations.back());
    QVERIFY(keep);
    QCOMPARE(keep->surface, std::string("cut"));
    QVERIFY(!m_window->session()->document().hasError());
    const EvaluatedSurface* cut = m_window->session()->document().evaluation()->findSurface("cut");
    QVERIFY(cut);
    const auto& regions = cut->mesh.regions();
    QCOMPARE(regions.size(), std::size_t(2));
    const auto picked = std::size_t(cut->mesh.faceRegion(cut->mesh.nearestFace(Vec3(0.4, 1.0, 1.0))));
    for (const Region& r : regions) QCOMPARE(r.removed, std::size_t(r.id) != picked);
    m_window->session()->undoStack()->undo();
    QVERIFY(!std::holds_alternative<KeepRegionSpec>(m_window->session()->document().model().operations.back()));
}

void TestMainWindow::setAttributesToolUsesThePrompt() {
    openPlatform();
    QString asked;
    m_window->setAttributesPrompt([&](const QString& region, const RegionAttributes&) {
        asked = region;
        RegionAttributes a;
        a.material = "S275";
        a.thickness = 0.04;
        return std::optional<RegionAttributes>(a);
    });
    m_window->setTool(Tool::SetAttributes);
    QTest::mouseClick(m_window->viewport(), Qt::LeftButton, Qt::NoModifier,
                      widgetPoint(Vec3(12, 8, 12)));
    QCOMPARE(asked, QString("deck_south region 0"));
    const Evaluation* ev = m_window->session()->document().evaluation();
    const Region& region = ev->findSurface("deck_south")->mesh.regions()[0];
    QCOMPARE(region.attributes.material.value_or(""), std::string("S275"));
    QCOMPARE(region.attributes.thickness.value_or(0), 0.04);
}

void TestMainWindow::qualityPanelFollowsSelection() {
    openPlatform();
    QCOMPARE(m_window->qualityPanel()->stats().count, std::size_t(7408));
    m_window->setSelection(Selection::surface("deck_south"));
    QCOMPARE(m_window->qualityPanel()->stats().count, std::size_t(576));
    QCOMPARE(m_window->qualityPanel()->subject(), QString("deck_south"));
}

void TestMainWindow::parameterSpaceViewShowsTheSurface() {
    openPlatform();
    m_window->setSelection(Selection::surface("column"));
    QAction* action = nullptr;
    for (QAction* a : m_window->findChildren<QAction*>())
        if (a->text().startsWith("Parameter space")) action = a;
    QVERIFY(action != nullptr);
    action->setChecked(true);
    QVERIFY(m_window->viewport()->showsParameterSpace());
    QCOMPARE(m_window->viewport()->displayOptions().parameterSurface, 0);
    const QImage image = m_window->viewport()->grabFramebuffer();
    const QColor centre = image.pixelColor(image.width() / 2, image.height() / 2);
    QVERIFY(centre != image.pixelColor(2, image.height() - 3));
    action->setChecked(false);
    QVERIFY(!m_window->viewport()->showsParameterSpace());
}

void TestMainWindow::exportWritesEveryFormat() {
    openPlatform();
    for (const char* ext : {"obj", "stl", "vtk", "msh", "inp"}) {
        const QString path = m_dir.filePath(QString("platform.%1").arg(ext));
        QVERIFY2(m_window->exportMesh(path), ext);
        QVERIFY(QFileInfo(path).size() > 1000);
    }
    QVERIFY(!m_window->exportMesh(m_dir.filePath("platform.step")));
}

namespace {
// The element keywords of an INP file ("*ELEMENT, TYPE=S8R, ELSET=..."), each once.
QStringList inpElementTypes(const QString& path) {
    QFile file(path);
    if (!file.open(QIODevice::ReadOnly)) return {};
    QStringList types;
    const QRegularExpression type("^\\*ELEMENT,\\s*TYPE=(\\w+)", QRegularExpression::CaseInsensitiveOption);
    for (const QString& line : QString::fromUtf8(file.readAll()).split('\n'))
        if (const auto m = type.match(line); m.hasMatch() && !types.contains(m.captured(1))) types << m.captured(1);
    return types;
}
}  // namespace

// File > Export of a deck asks for the element shape (the dialog starts at tri3) and writes
// it; meshes do not ask. A cancelled dialog writes nothing.
void TestMainWindow::exportOfADeckAsksForTheElementShape() {
    showAndWaitForGl();
    QVERIFY(m_window->openFile(examplePath("cylinder")));
    int asked = 0;
    int choice = 3;  // quad8
    m_window->setDialogRunner([&](QDialog& dialog) {
        ++asked;
        auto* shape = dialog.findChild<QComboBox*>("elementShape");
        if (!shape) return int(QDialog::Rejected);
        if (shape->currentIndex() != 0) qWarning("the element shape did not start at tri3");
        if (choice < 0) return int(QDialog::Rejected);
        shape->setCurrentIndex(choice);
        return int(QDialog::Accepted);
    });
    const QString quad8 = m_dir.filePath("cylinder_quad8.inp");
    QVERIFY(m_window->exportMesh(quad8));
    QCOMPARE(asked, 1);
    QCOMPARE(inpElementTypes(quad8), QStringList{"S8R"});
    choice = 1;  // tri6
    const QString tri6 = m_dir.filePath("cylinder_tri6.inp");
    QVERIFY(m_window->exportMesh(tri6));
    QCOMPARE(asked, 2);
    QCOMPARE(inpElementTypes(tri6), QStringList{"S6"});
    QVERIFY(lastMessage(m_window).contains("tri6 elements"));
    // A mesh format takes triangles only: no question.
    QVERIFY(m_window->exportMesh(m_dir.filePath("cylinder.msh")));
    QCOMPARE(asked, 2);
    choice = -1;
    const QString cancelled = m_dir.filePath("cylinder_cancelled.bdf");
    QVERIFY(!m_window->exportMesh(cancelled));
    QCOMPARE(asked, 3);
    QVERIFY(!QFileInfo::exists(cancelled));

    ElementShapeDialog dialog("x.fem", ElementShape::Quad4, DeckLoads::Nodal);
    QCOMPARE(dialog.elements(), ElementShape::Quad4);
    QCOMPARE(dialog.loads(), DeckLoads::Nodal);

    // The loads as nodal forces: the pressure is written as *CLOAD lines, no *DLOAD P.
    QVERIFY(m_window->openFile(examplePath("pressurised_cylinder")));
    m_window->setDialogRunner([&](QDialog& d) {
        auto* loads = d.findChild<QComboBox*>("deckLoads");
        if (!loads) return int(QDialog::Rejected);
        if (loads->currentData().toInt() != int(DeckLoads::Element)) qWarning("the loads did not start at element");
        loads->setCurrentIndex(loads->findData(int(DeckLoads::Nodal)));
        return int(QDialog::Accepted);
    });
    const QString nodal = m_dir.filePath("cylinder_nodal.inp");
    QVERIFY(m_window->exportMesh(nodal));
    QFile file(nodal);
    QVERIFY(file.open(QIODevice::ReadOnly));
    const QString deck = QString::fromUtf8(file.readAll());
    QVERIFY(!deck.contains(", P, "));
    QVERIFY(deck.contains(QRegularExpression("\\*CLOAD, OP=NEW\n\\d+, [123], ")));
}

void TestMainWindow::autosaveIsOfferedAfterACrashAndRemovedOnCleanExit() {
    openPlatform();
    DocumentSession* session = m_window->session();
    QVERIFY(
        session->edit("edit", [](EditableDocument& d) { d.setSurfaceSegments("column", 40, 20); }));
    const Model edited = session->document().model();
    QFile::remove(MainWindow::autosavePath());
    m_window->setAutosaveInterval(50);
    QTRY_VERIFY_WITH_TIMEOUT(QFileInfo::exists(MainWindow::autosavePath()), 3000);

    // "Crash": the next window finds the file and restores it.
    MainWindow next;
    next.setInteractive(false);
    QVERIFY(next.offerRecovery());
    QVERIFY(next.findChild<QWidget*>("recoveryBar")->isVisibleTo(&next));
    QVERIFY(next.restoreRecovery());
    QVERIFY(next.session()->document().model() == edited);
    QVERIFY(next.session()->isModified());
    QCOMPARE(next.session()->filePath(), QFileInfo(examplePath("deck_plates")).absoluteFilePath());

    // A clean exit removes it.
    m_window->close();
    QVERIFY(!QFileInfo::exists(MainWindow::autosavePath()));
}

void TestMainWindow::screenshotWritesANonUniformPng() {
    const QString out = m_dir.filePath("shot.png");
    QProcess process;
    process.start(SHELLFORGE_BIN_DIR "/shellforge",
                  {examplePath("platform"), "--screenshot", out, "--view", "iso"});
    QVERIFY(process.waitForFinished(60000));
    QVERIFY2(process.exitStatus() == QProcess::NormalExit && process.exitCode() == 0,
             process.readAllStandardError().constData());
    QImage image(out);
    QVERIFY(!image.isNull());
    // The window's size for the 1280 x 1024 test screen: 85% of it, at least 1280 x 800.
    QCOMPARE(image.size(), QSize(1280, 870));
    // Not uniform: many distinct colours (background gradient, shaded faces, panels).
    QSet<QRgb> colours;
    for (int y = 0; y < image.height(); y += 7)
        for (int x = 0; x < image.width(); x += 7) colours.insert(image.pixel(x, y));
    QVERIFY2(colours.size() > 100, qPrintable(QString::number(colours.size())));
}

void TestMainWindow::screenshotOfABrokenModelFails() {
    QProcess process;
    process.start(SHELLFORGE_BIN_DIR "/shellforge",
                  {m_dir.filePath("nothere.json"), "--screenshot", m_dir.filePath("none.png")});
    QVERIFY(process.waitForFinished(60000));
    QCOMPARE(process.exitCode(), 1);
    QVERIFY(process.readAllStandardError().contains("nothere.json"));
    QVERIFY(!QFileInfo::exists(m_dir.filePath("none.png")));
}

void TestMainWindow::quitActionClosesWindow() {
    showAndWaitForGl();
    QVERIFY(m_window->isVisible());
    m_window->quitAction()->trigger();
    QVERIFY(!m_window->isVisible());
}

int main(int argc, char** argv) {
    // As in the application: the default format must be in place before QApplication.
    QSurfaceFormat::setDefaultFormat(ViewportWidget::requestedFormat());
    QApplication app(argc, argv);
    // Quit closes the window; the test, not Qt, decides when the application ends.
    QApplication::setQuitOnLastWindowClosed(false);
    TestMainWindow test;
    return QTest::qExec(&test, argc, argv);
}

// --- one truth: counts and warnings as the CLI gives them -----------------------------------

void TestMainWindow::countsAgreeWithTheCliReport_data() {
    QTest::addColumn<QString>("example");
    QTest::newRow("intersect and remove_region") << "tjoint_coarse";
    QTest::newRow("extrude") << "deck_boss";
}

// The tree's surface and region rows, Properties (surface and region), the Quality panel and
// the CLI's report.json give the same face counts: live faces, the surface's over kept regions.
void TestMainWindow::countsAgreeWithTheCliReport() {
    QFETCH(QString, example);
    showAndWaitForGl();
    checkCountsAgree(examplePath(example.toUtf8().constData()));
}

void TestMainWindow::checkCountsAgree(const QString& modelPath) {
    QVERIFY(m_window->openFile(modelPath));
    QVERIFY(!m_window->session()->document().hasError());
    QTest::qWait(20);  // the panels refresh after the evaluation
    const QString out = m_dir.filePath("counts_" + QFileInfo(modelPath).baseName());
    QDir().mkpath(out);
    const QJsonObject report = runCli(modelPath, out).first;
    QVERIFY(report.value("ok").toBool());
    const QJsonObject surfaces = report.value("surfaces").toObject();
    const Evaluation& ev = *m_window->session()->document().evaluation();
    QCOMPARE(qsizetype(surfaces.size()), qsizetype(ev.surfaces.size()));
    bool someRemovedOrDeleted = false;
    for (const EvaluatedSurface& s : ev.surfaces) {
        const QString name = QString::fromStdString(s.name);
        const QJsonObject r = surfaces.value(name).toObject();
        const long long faces = r.value("faces").toInteger();
        someRemovedOrDeleted |= std::size_t(faces) != s.mesh.mesh().n_faces();
        QTreeWidgetItem* row = m_window->modelTree()->itemFor(Selection::surface(s.name));
        QVERIFY(row);
        QCOMPARE(firstNumber(row->text(1)), faces);
        m_window->setSelection(Selection::surface(s.name));
        auto* mesh = m_window->propertiesPanel()->findChild<QLabel*>("meshCounts");
        QVERIFY(mesh);
        QVERIFY2(mesh->text().contains(QString("%1 faces").arg(faces)), qPrintable(mesh->text()));
        QVERIFY(mesh->text().contains(QString("%1 vertices").arg(r.value("vertices").toInteger())));
        QCOMPARE((long long)(m_window->qualityPanel()->stats().count), faces);
        const QJsonArray regions = r.value("regions").toArray();
        QCOMPARE(row->childCount(), int(regions.size()));
        for (int k = 0; k < int(regions.size()); ++k) {
            const long long regionFaces = regions[k].toObject().value("faces").toInteger();
            QCOMPARE(firstNumber(row->child(k)->text(1)), regionFaces);
            m_window->setSelection(Selection::regionOf(s.name, k));
            auto* label = m_window->propertiesPanel()->findChild<QLabel*>("regionFaces");
            QVERIFY(label);
            QCOMPARE(label->text().toLongLong(), regionFaces);
            QCOMPARE((long long)(m_window->qualityPanel()->stats().count), regionFaces);
        }
    }
    // The example exercises the difference: a mesh with removed regions or deleted faces.
    QVERIFY(someRemovedOrDeleted);
}

// A thin pin through a plate of 2 triangles, 1e-4 from its edge: the CLI warns that the plate
// is too coarse there (and that its edge was split). The Messages panel has the same texts,
// once for the evaluation that produced them, not again when the panels redraw.
void TestMainWindow::warningsOfTheCliReachTheMessagesPanelOnce() {
    showAndWaitForGl();
    const QString path = m_dir.filePath("pin.json");
    {
        QFile f(path);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write(R"({"shellforge": 1, "name": "pin", "surfaces": {
          "plate": {"type": "plane", "origin": [-2,-2,0], "u": [4,0,0], "v": [0,4,0], "segments": [1, 1]},
          "pin": {"type": "cylinder", "center": [1.7999,-1,-1], "axis": [0,0,1], "radius": 0.2, "height": 2,
                  "segments": [32, 48]}},
          "operations": [{"op": "intersect", "surfaces": ["plate", "pin"]}]})");
    }
    const QString out = m_dir.filePath("pin_out");
    QDir().mkpath(out);
    const auto [report, stderrText] = runCli(path, out);
    const QString prefix = "warning: " + path + ": ";
    QStringList cliWarnings;
    for (const QString& line : stderrText.split('\n'))
        if (line.startsWith(prefix)) cliWarnings << line.mid(prefix.size());
    QVERIFY(!cliWarnings.isEmpty());
    QVERIFY(cliWarnings[0].contains("too coarse"));
    const QJsonArray reported =
        report.value("operations").toArray()[0].toObject().value("warnings").toArray();
    QCOMPARE(qsizetype(reported.size()), qsizetype(cliWarnings.size()));
    for (qsizetype i = 0; i < cliWarnings.size(); ++i)
        QVERIFY(cliWarnings[i].endsWith(reported[int(i)].toString()));

    // Rows with this operation's warning (its numbers may change with the mesh), and whether
    // the panel counted one as repeated.
    auto countWarning = [&] {
        int n = 0;
        const MessagesPanel* panel = m_window->messagesPanel();
        const QString head = cliWarnings[0].left(cliWarnings[0].indexOf("too coarse"));
        for (int i = 0; i < panel->count(); ++i)
            if (panel->text(i).contains(": " + head)) {
                ++n;
                if (panel->list()->item(i)->text().contains("(x")) ++n;
            }
        return n;
    };
    QVERIFY(m_window->openFile(path));
    QCOMPARE(countWarning(), 1);
    QVERIFY(lastMessage(m_window) == "pin.json: " + cliWarnings.last());
    // Redraws, selections and the panels' refresh do not repeat it.
    m_window->setSelection(Selection::surface("plate"));
    m_window->setSelection(Selection::surface("pin"));
    m_window->viewport()->setStandardView(StandardView::Iso);
    QTest::qWait(50);
    QCOMPARE(countWarning(), 1);
    // An edit that re-runs the intersection is a new evaluation with the same warning.
    QVERIFY(m_window->session()->edit("pin segments", [](EditableDocument& d) {
        d.setSurfaceSegments("pin", 32, 44);
    }));
    QTest::qWait(20);
    QCOMPARE(countWarning(), 2);
}

// Rows the user expanded stay expanded, and the selection stays, after an edit rebuilds the tree.
void TestMainWindow::treeKeepsExpandedRowsAfterAnEdit() {
    openPlatform();
    ModelTree* tree = m_window->modelTree();
    QTreeWidgetItem* south = tree->itemFor(Selection::surface("deck_south"));
    QVERIFY(south);
    south->setExpanded(true);
    m_window->setSelection(Selection::surface("column"));
    m_window->setTool(Tool::RemoveRegion);
    QTest::mouseClick(m_window->viewport(), Qt::LeftButton, Qt::NoModifier,
                      widgetPoint(Vec3(12, 8, 12)));
    QCOMPARE(m_window->session()->undoStack()->count(), 1);
    QTest::qWait(20);
    south = tree->itemFor(Selection::surface("deck_south"));
    QVERIFY(south && south->isExpanded());
    QVERIFY(!tree->itemFor(Selection::surface("column"))->isExpanded());
    QCOMPARE(tree->currentSelection(), Selection::surface("column"));
    QVERIFY(south->child(0)->text(1).contains("removed"));
}

void TestMainWindow::redoHasCtrlYAndCtrlShiftZ() {
    openPlatform();
    auto* redo = m_window->findChild<QAction*>("actionRedo");
    QVERIFY(redo);
    QVERIFY(redo->shortcuts().contains(QKeySequence(Qt::CTRL | Qt::Key_Y)));
    QVERIFY(redo->shortcuts().contains(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z)));
    DocumentSession* session = m_window->session();
    QVERIFY(session->edit("radius", [](EditableDocument& d) { d.setSurfaceParameter("column", "radius", 6.0); }));
    // The keys themselves, where the test display gives the window the focus.
    m_window->activateWindow();
    if (!QTest::qWaitForWindowActive(m_window, 2000))
        QSKIP("the display gives the window no focus: the shortcuts are checked, not the keys");
    m_window->viewport()->setFocus();
    QTest::keyClick(m_window->viewport(), Qt::Key_Z, Qt::ControlModifier);
    QCOMPARE(session->document().model().findSurface("column")->radius, 7.0);
    QTest::keyClick(m_window->viewport(), Qt::Key_Y, Qt::ControlModifier);
    QCOMPARE(session->document().model().findSurface("column")->radius, 6.0);
    session->undoStack()->undo();
    QTest::keyClick(m_window->viewport(), Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
    QCOMPARE(session->document().model().findSurface("column")->radius, 6.0);
}

void TestMainWindow::windowOpensAtASizeForTheScreen() {
    showAndWaitForGl();
    const QSize available = m_window->screen()->availableGeometry().size();
    const QSize expected = QSize(int(available.width() * 0.85), int(available.height() * 0.85))
                               .expandedTo(QSize(1280, 800))
                               .boundedTo(available);
    QCOMPARE(m_window->size(), expected);
    QVERIFY(QFileInfo::exists(examplePath("platform")));
    QVERIFY(m_window->openFile(examplePath("platform")));
    auto* dock = m_window->findChild<QDockWidget*>("propertiesDock");
    QVERIFY(dock);
    QVERIFY2(dock->width() >= 380, qPrintable(QString::number(dock->width())));
    // A curve's point row: every coordinate box shows its whole value.
    const Model& model = m_window->session()->document().model();
    QVERIFY(!model.curves.empty());
    m_window->setSelection(Selection::curve(model.curves.front().name));
    QTest::qWait(50);
    const auto boxes = m_window->propertiesPanel()->findChildren<QDoubleSpinBox*>();
    QVERIFY(!boxes.isEmpty());
    for (QDoubleSpinBox* box : boxes) {
        // The text field inside the box (without its arrows) holds the whole value.
        auto* field = box->findChild<QLineEdit*>();
        QVERIFY(field);
        const int needed = field->fontMetrics().horizontalAdvance(field->text()) + 4;
        QVERIFY2(field->width() >= needed,
                 qPrintable(QString("%1: %2 < %3").arg(field->text()).arg(field->width()).arg(needed)));
    }
}

#include "test_main_window.moc"

// --- sketch and extrude ------------------------------------------------------------------------

// A flat 20 x 20 deck, seen from the top.
void TestMainWindow::openDeck() {
    showAndWaitForGl();
    const QString path = m_dir.filePath("deck.json");
    {
        QFile f(path);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write(R"({"shellforge": 1, "name": "deck", "surfaces": {"deck": {"type": "plane",
                   "origin": [0, 0, 0], "u": [20, 0, 0], "v": [0, 20, 0], "segments": [40, 40]}}})");
    }
    QVERIFY(m_window->openFile(path));
    QTRY_COMPARE(m_window->viewport()->scene().surfaces.size(), std::size_t(1));
    m_window->viewport()->setStandardView(StandardView::Top);
    QTest::qWait(50);
}

// Presses at the first point, moves through the others, releases at the last: one stroke.
void TestMainWindow::drawStroke(const std::vector<Vec3>& points) {
    ViewportWidget* viewport = m_window->viewport();
    QTest::mousePress(viewport, Qt::LeftButton, Qt::NoModifier, widgetPoint(points.front()));
    for (std::size_t i = 1; i < points.size(); ++i) QTest::mouseMove(viewport, widgetPoint(points[i]));
    QTest::mouseRelease(viewport, Qt::LeftButton, Qt::NoModifier, widgetPoint(points.back()));
}

namespace {
std::vector<Vec3> circlePoints(const Vec3& centre, double radius, int count) {
    std::vector<Vec3> points;
    for (int i = 0; i <= count; ++i) {
        const double a = 2.0 * M_PI * double(i) / double(count);
        points.push_back(centre + radius * Vec3(std::cos(a), std::sin(a), 0.0));
    }
    return points;
}
double maxZ(const ShellMesh& mesh) {
    double z = -1e300;
    for (auto v : mesh.mesh().vertices()) z = std::max(z, mesh.position(v).z());
    return z;
}
}  // namespace

void TestMainWindow::sketchToolExtrudesAndReplaysHeadless() {
    openDeck();
    DocumentSession* session = m_window->session();
    const std::size_t facesBefore = session->document().evaluation()->surfaces[0].mesh.faceCount();
    m_window->setTool(Tool::Sketch);
    QVERIFY(m_window->viewport()->sketchEnabled());
    // The base ring: a circle of radius 3 round the deck's centre, drawn from the top.
    drawStroke(circlePoints(Vec3(10, 10, 0), 3.0, 48));
    QCOMPARE(session->document().model().operations.size(), std::size_t(0));
    // It was cast onto the deck point by point: the ring shown lies on it, round the centre.
    const std::vector<Vec3>& ring = m_window->viewport()->sketchGuide();
    QVERIFY(ring.size() >= 40);
    for (const Vec3& p : ring) {
        QVERIFY(std::abs(p.z()) < 1e-9);
        QVERIFY(std::abs((p - Vec3(10, 10, 0)).norm() - 3.0) < 0.1);
    }
    // The user turns to the front and draws the silhouette: up from the ring's left end,
    // across at height 2, down to its right end.
    m_window->viewport()->setStandardView(StandardView::Front);
    QTest::qWait(20);
    std::vector<Vec3> profile;
    for (int i = 0; i <= 8; ++i) profile.push_back(Vec3(7, 10, 2.0 * i / 8));
    for (int i = 1; i <= 24; ++i) profile.push_back(Vec3(7 + 6.0 * i / 24, 10, 2));
    for (int i = 1; i <= 8; ++i) profile.push_back(Vec3(13, 10, 2 - 2.0 * i / 8));
    drawStroke(profile);
    const Model& model = session->document().model();
    QVERIFY2(!session->document().hasError(), session->document().error().c_str());
    QCOMPARE(model.operations.size(), std::size_t(1));
    QVERIFY(std::holds_alternative<ExtrudeSpec>(model.operations.back()));
    const ExtrudeSpec& op = std::get<ExtrudeSpec>(model.operations.back());
    QCOMPARE(op.surface, std::string("deck"));
    QVERIFY(op.base.size() >= 20);
    QVERIFY(op.profileStroke.size() >= 20);
    QVERIFY(op.profileCamera.has_value());
    QVERIFY(op.direction == ExtrudeDirection::Out);
    const ShellMesh& grown = session->document().evaluation()->surfaces[0].mesh;
    QVERIFY(grown.faceCount() > facesBefore);
    // The boss reaches the height drawn (within a few pixels' worth of the stroke).
    QVERIFY2(std::abs(maxZ(grown) - 2.0) < 0.15, qPrintable(QString::number(maxZ(grown))));

    // Saved and replayed headless: the same mesh.
    const QString path = m_dir.filePath("sketched.json");
    QVERIFY(m_window->saveFile(path));
    const Evaluation replay = evaluateModel(readModelFile(path.toStdString()));
    const ShellMesh& again = replay.surfaces[0].mesh;
    QCOMPARE(again.faceCount(), grown.faceCount());
    QCOMPARE(again.vertexCount(), grown.vertexCount());
    std::vector<std::array<double, 3>> a, b;
    for (auto v : grown.mesh().vertices()) a.push_back({grown.position(v).x(), grown.position(v).y(), grown.position(v).z()});
    for (auto v : again.mesh().vertices()) b.push_back({again.position(v).x(), again.position(v).y(), again.position(v).z()});
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    QVERIFY(a == b);

    // One undo step takes it all back.
    session->undoStack()->undo();
    QCOMPARE(session->document().model().operations.size(), std::size_t(0));
    QCOMPARE(session->document().evaluation()->surfaces[0].mesh.faceCount(), facesBefore);
}

void TestMainWindow::sketchToolRefusesBadStrokes() {
    openDeck();
    DocumentSession* session = m_window->session();
    m_window->setTool(Tool::Sketch);
    // An open base stroke (half a circle): a message, nothing else.
    std::vector<Vec3> half = circlePoints(Vec3(10, 10, 0), 3.0, 48);
    half.resize(25);
    drawStroke(half);
    QVERIFY(lastMessage(m_window).contains("closed"));
    // A base stroke partly off the deck.
    drawStroke(circlePoints(Vec3(19, 10, 0), 3.0, 48));
    QVERIFY(lastMessage(m_window).contains("one surface"));
    QCOMPARE(session->document().model().operations.size(), std::size_t(0));
    // Escape drops a drawn ring: the next stroke is a base ring again (an open one here).
    drawStroke(circlePoints(Vec3(10, 10, 0), 3.0, 48));
    QTest::keyClick(m_window->viewport(), Qt::Key_Escape);
    drawStroke(half);
    QVERIFY(lastMessage(m_window).contains("closed"));
    // A good ring, then a silhouette that folds back on itself: the operation is refused,
    // the message says why, and the model is as before (no operation, no undo step).
    drawStroke(circlePoints(Vec3(10, 10, 0), 3.0, 48));
    m_window->viewport()->setStandardView(StandardView::Front);
    QTest::qWait(20);
    const int undoSteps = session->undoStack()->count();
    std::vector<Vec3> folding;
    for (int i = 0; i <= 10; ++i) folding.push_back(Vec3(7 + 0.9 * i, 10, 1.0 + 0.1 * i));
    for (int i = 1; i <= 10; ++i) folding.push_back(Vec3(16 - 0.1 * i, 10, 2.0 - 0.1 * i));
    for (int i = 1; i <= 10; ++i) folding.push_back(Vec3(15 - 1.0 * i * 0.2, 10, 1.0 - 0.1 * i));
    drawStroke(folding);
    QCOMPARE(session->document().model().operations.size(), std::size_t(0));
    QCOMPARE(session->undoStack()->count(), undoSteps);
    QVERIFY(m_window->messagesPanel()->lastError().contains("nothing was changed"));
    QVERIFY(!session->document().hasError());
    // The base ring is kept (shown, and said so): only the silhouette is drawn again, from the
    // view the user has turned to, and this one extrudes on the ring drawn before.
    QVERIFY(lastMessage(m_window).contains("base ring on deck is kept"));
    QVERIFY(m_window->viewport()->sketchGuide().size() >= 40);
    std::vector<Vec3> profile;
    for (int i = 0; i <= 8; ++i) profile.push_back(Vec3(7, 10, 2.0 * i / 8));
    for (int i = 1; i <= 24; ++i) profile.push_back(Vec3(7 + 6.0 * i / 24, 10, 2));
    for (int i = 1; i <= 8; ++i) profile.push_back(Vec3(13, 10, 2 - 2.0 * i / 8));
    drawStroke(profile);
    QVERIFY2(!session->document().hasError(), session->document().error().c_str());
    QCOMPARE(session->document().model().operations.size(), std::size_t(1));
    QCOMPARE(session->undoStack()->count(), undoSteps + 1);
    QVERIFY(m_window->viewport()->sketchGuide().empty());
}

// Presses at the first pixel, moves through the others, releases at the last: one stroke as
// the mouse gives it (no rounding to world points).
void TestMainWindow::drawPixels(const std::vector<QPoint>& pixels) {
    ViewportWidget* viewport = m_window->viewport();
    QTest::mousePress(viewport, Qt::LeftButton, Qt::NoModifier, pixels.front());
    for (std::size_t i = 1; i < pixels.size(); ++i) QTest::mouseMove(viewport, pixels[i]);
    QTest::mouseRelease(viewport, Qt::LeftButton, Qt::NoModifier, pixels.back());
}

namespace {
// A hand's stroke through world points: mouse events every `minStep` to `maxStep` pixels
// along the polyline (uneven speed), each off by up to `jitter` pixels; corners are cut where
// no event falls on them, as a quick hand cuts them.
std::vector<QPoint> handPixels(const std::vector<QPointF>& path, double minStep, double maxStep,
                               double jitter, std::mt19937& rng) {
    std::uniform_real_distribution<double> step(minStep, maxStep), noise(-jitter, jitter);
    std::vector<QPoint> out;
    auto add = [&](const QPointF& p) {
        out.emplace_back(int(std::lround(p.x() + noise(rng))), int(std::lround(p.y() + noise(rng))));
    };
    add(path.front());
    for (std::size_t k = 0; k + 1 < path.size(); ++k) {
        const QPointF a = path[k], b = path[k + 1];
        const double length = std::hypot(b.x() - a.x(), b.y() - a.y());
        for (double t = step(rng); t < length; t += step(rng)) add(a + (b - a) * (t / length));
    }
    add(path.back());
    return out;
}

// The height range of the top region (the region of the face whose centroid is highest).
double topHeightRange(const ShellMesh& m) {
    TriMesh::FaceHandle highest;
    double highestZ = -1e300;
    for (auto f : m.mesh().faces()) {
        double z = 0.0;
        for (auto v : m.mesh().fv_range(f)) z += m.position(v).z() / 3.0;
        if (z > highestZ) highestZ = z, highest = f;
    }
    double lo = 1e300, hi = -1e300;
    for (auto f : m.mesh().faces()) {
        if (m.faceRegion(f) != m.faceRegion(highest)) continue;
        for (auto v : m.mesh().fv_range(f)) {
            lo = std::min(lo, m.position(v).z());
            hi = std::max(hi, m.position(v).z());
        }
    }
    return hi - lo;
}
}  // namespace

// Two hand-drawn bosses replayed through the real viewport (mouse events): a ring with jitter,
// uneven speed and an overshoot past its start (or a small loop at the close), a silhouette
// with jitter and a top a few degrees off level. Both extrude (no refusal) with the floors of
// the scripted examples, three regions and a level top, and replay headless to the same mesh.
void TestMainWindow::sketchToolTakesHandDrawnStrokes() {
    for (const bool loopAtTheClose : {false, true}) {
        openDeck();
        DocumentSession* session = m_window->session();
        m_window->setTool(Tool::Sketch);
        std::mt19937 rng(loopAtTheClose ? 12u : 11u);
        // The ring: radius 3 round (10, 10), on screen, one turn and then past the start.
        std::vector<QPointF> ringPath;
        const double overshoot = loopAtTheClose ? 0.0 : 0.25;  // radians past the start
        for (int i = 0; i <= 96; ++i) {
            const double a = (2.0 * M_PI + overshoot) * i / 96;
            const QPoint p = widgetPoint(Vec3(10 + 3 * std::cos(a), 10 + 3 * std::sin(a), 0));
            ringPath.emplace_back(p);
        }
        if (loopAtTheClose) {  // a curl of radius 0.3 just outside the start
            for (int i = 1; i <= 16; ++i) {
                const double a = M_PI + 2.3 * M_PI * i / 16;
                ringPath.emplace_back(widgetPoint(Vec3(13.3 + 0.3 * std::cos(a), 0.3 * std::sin(a) + 10, 0)));
            }
        }
        drawPixels(handPixels(ringPath, 2.0, 10.0, 2.0, rng));
        QVERIFY2(m_window->viewport()->sketchGuide().size() >= 20, qPrintable(lastMessage(m_window)));
        // The silhouette from the front: up, across at height 2 rising 2 degrees, down.
        m_window->viewport()->setStandardView(StandardView::Front);
        QTest::qWait(20);
        const double rise = std::tan(2.0 * M_PI / 180.0) * 6.0;
        const std::vector<QPointF> silhouette{
            widgetPoint(Vec3(7, 10, 0)), widgetPoint(Vec3(7.05, 10, 2 - rise / 2)),
            widgetPoint(Vec3(12.95, 10, 2 + rise / 2)), widgetPoint(Vec3(13, 10, 0))};
        drawPixels(handPixels(silhouette, 2.0, 12.0, 2.0, rng));
        QVERIFY2(!session->document().hasError(), session->document().error().c_str());
        QCOMPARE(session->document().model().operations.size(), std::size_t(1));
        const QString path = m_dir.filePath(loopAtTheClose ? "hand_loop.json" : "hand_overshoot.json");
        QVERIFY(m_window->saveFile(path));
        const Evaluation& ev = *session->document().evaluation();
        const ExtrudeResult& result = *ev.operations.back().extrude;
        QVERIFY2(result.quality.min >= 0.3, qPrintable(QString::number(result.quality.min)));
        const ShellMesh& mesh = ev.surfaces[0].mesh;
        int below = 0;
        std::set<int> regions;
        for (auto f : mesh.mesh().faces()) {
            below += mesh.faceAlpha(f) < 0.2;
            regions.insert(mesh.faceRegion(f));
        }
        QCOMPARE(below, 0);
        QCOMPARE(regions.size(), std::size_t(3));
        QVERIFY2(topHeightRange(mesh) < 1e-9, qPrintable(QString::number(topHeightRange(mesh))));
        qInfo("hand-drawn boss (%s): ring of %zu points, silhouette of %zu, min alpha %.3f",
              loopAtTheClose ? "loop at the close" : "overshoot", std::get<ExtrudeSpec>(session->document().model().operations.back()).base.size(),
              std::get<ExtrudeSpec>(session->document().model().operations.back()).profileStroke.size(),
              result.quality.min);
        // The stored strokes are the raw ones; the CLI conditions them the same way.
        const Evaluation replay = evaluateModel(readModelFile(path.toStdString()));
        QCOMPARE(replay.surfaces[0].mesh.faceCount(), mesh.faceCount());
        QCOMPARE(replay.surfaces[0].mesh.vertexCount(), mesh.vertexCount());
    }
}

// --- analysis hand-off (issue 13): materials, supports, loads -----------------------------

template <class T>
T* TestMainWindow::analysisChild(const char* name) const {
    T* child = m_window->analysisPanel()->findChild<T*>(name);
    if (!child) qWarning("no analysis panel child %s", name);
    return child;
}

// The point of a z-axis cylinder of this radius at height z that faces the camera, on screen.
QPoint TestMainWindow::facingPoint(double radius, double z) const {
    const glm::dvec3 f = m_window->viewport()->camera().forward();
    const glm::dvec2 towardsEye = glm::normalize(glm::dvec2(-f.x, -f.y));
    return widgetPoint(Vec3(radius * towardsEye.x, radius * towardsEye.y, z));
}

void TestMainWindow::materialsPanelAddsEditsAndRefusesAsTheReaderDoes() {
    showAndWaitForGl();
    QVERIFY(m_window->openFile(examplePath("cylinder")));
    MaterialsPanel* panel = m_window->materialsPanel();
    QTableWidget* table = panel->table();
    QTRY_COMPARE(table->rowCount(), 1);
    auto* name = panel->findChild<QLineEdit*>("newMaterialName");
    QVERIFY(name);
    name->setText("AL6082");
    QTest::mouseClick(panel->findChild<QPushButton*>("addMaterial"), Qt::LeftButton);
    const Model& model = m_window->session()->document().model();
    QCOMPARE(model.materials.size(), std::size_t(2));
    QVERIFY(model.findMaterial("AL6082"));
    QTRY_COMPARE(table->rowCount(), 2);
    QCOMPARE(table->item(1, 0)->text(), QString("AL6082"));

    // A cell edit is an undoable edit of that material.
    table->item(1, 2)->setText("0.33");
    QCOMPARE(model.findMaterial("AL6082")->poissonRatio, 0.33);
    // nu = 0.7: the reader's message (file, JSON path, what was expected), nothing changed.
    const Model before = model;
    const int undoSteps = m_window->session()->undoStack()->count();
    QTRY_COMPARE(table->item(1, 2)->text(), QString("0.33"));
    table->item(1, 2)->setText("0.7");
    QVERIFY2(lastMessage(m_window).contains("cylinder.json: materials.AL6082.nu: must be in (-1, 0.5), got 0.7"),
             qPrintable(lastMessage(m_window)));
    QCOMPARE(m_window->session()->document().model(), before);
    QCOMPARE(m_window->session()->undoStack()->count(), undoSteps);
    QTRY_COMPARE(table->item(1, 2)->text(), QString("0.33"));  // the table shows the model again
    // A material a region uses cannot go: the file would not read.
    table->selectRow(0);
    QTest::mouseClick(panel->findChild<QPushButton*>("removeMaterial"), Qt::LeftButton);
    QVERIFY(model.findMaterial("S355"));
    QVERIFY2(lastMessage(m_window).contains("is used by operations[0]"), qPrintable(lastMessage(m_window)));

    m_window->session()->undoStack()->undo();
    QCOMPARE(model.findMaterial("AL6082")->poissonRatio, 0.3);
    m_window->session()->undoStack()->undo();
    QVERIFY(!model.findMaterial("AL6082"));
    QTRY_COMPARE(table->rowCount(), 1);
}

// A click on the cylinder's top edge adds a support there; Properties states the nodes it
// holds, the number summarizeAnalysis and the CLI's report.json give; undo takes it away.
void TestMainWindow::supportPickedOnABoundaryHoldsTheNodesTheReportCounts() {
    showAndWaitForGl();
    QVERIFY(m_window->openFile(examplePath("cylinder")));  // no analysis section
    QTRY_VERIFY(!m_window->viewport()->scene().empty());
    m_window->viewport()->setStandardView(StandardView::Iso);
    QVERIFY(m_window->viewport()->analysisOverlay().supportPoints.empty());
    analysisChild<QComboBox>("supportKind")->setCurrentIndex(1);  // pinned
    QTest::mouseClick(analysisChild<QPushButton>("pickSupport"), Qt::LeftButton);
    QCOMPARE(m_window->tool(), Tool::AddSupport);
    QTest::mouseClick(m_window->viewport(), Qt::LeftButton, Qt::NoModifier, facingPoint(1.0, 2.0));

    const EditableDocument& doc = m_window->session()->document();
    QVERIFY(doc.model().analysis);
    QCOMPARE(doc.model().analysis->supports.size(), std::size_t(1));
    const SupportSpec& support = doc.model().analysis->supports[0];
    QCOMPARE(support.kind, SupportKind::Pinned);
    QCOMPARE(support.surface, std::string("main"));
    QVERIFY2(std::abs(support.near.z() - 2.0) < 1e-3, qPrintable(vectorText(support.near)));

    const AnalysisSummary summary = summarizeAnalysis(doc.model(), *doc.evaluation(), "cylinder.json");
    QCOMPARE(summary.supports.at(0).nodes, std::size_t(48));  // the top circle's nodes
    QCOMPARE(m_window->selection(), Selection::support(0));
    auto* nodes = m_window->propertiesPanel()->findChild<QLabel*>("supportNodes");
    QVERIFY(nodes);
    // Read now: the panel rebuilds its labels after the next evaluation.
    const QString nodeCount = nodes->text();
    QCOMPARE(nodeCount, QString::number(summary.supports[0].nodes));
    QCOMPARE(m_window->viewport()->analysisOverlay().supportPoints.size(), summary.supports[0].nodes);
    QTRY_VERIFY(m_window->modelTree()->itemFor(Selection::support(0)));

    // Saved, the model replays headless to the same count.
    const QString saved = m_dir.filePath("supported.json");
    QVERIFY(m_window->saveFile(saved));
    const QString out = m_dir.filePath("supported_out");
    QDir().mkpath(out);
    const auto [report, err] = runCli(saved, out);
    QVERIFY2(report.value("ok").toBool(), qPrintable(err));
    const QJsonArray supports = report.value("analysis").toObject().value("supports").toArray();
    QCOMPARE(supports.size(), qsizetype(1));
    QCOMPARE(supports[0].toObject().value("nodes").toInteger(), nodeCount.toLongLong());

    m_window->session()->undoStack()->undo();
    QVERIFY(!doc.model().analysis);
    QVERIFY(m_window->viewport()->analysisOverlay().supportPoints.empty());
    QTRY_COMPARE(m_window->selection(), Selection::none());
    // Redo brings it back; selected in the tree, Edit > Delete removes it as one more step.
    m_window->session()->undoStack()->redo();
    QCOMPARE(doc.model().analysis->supports.size(), std::size_t(1));
    QTRY_VERIFY(m_window->modelTree()->itemFor(Selection::support(0)));
    m_window->modelTree()->setCurrentItem(m_window->modelTree()->itemFor(Selection::support(0)));
    QCOMPARE(m_window->selection(), Selection::support(0));
    m_window->findChild<QAction*>("actionDelete")->trigger();
    QVERIFY(!doc.model().analysis);
    QVERIFY(m_window->session()->undoStack()->canUndo());
}

// A pressure picked on the cylinder colours every kept triangle in the render data (the
// overlay and the renderer's per-face buffer); Properties states its total force as the
// summary does; undo removes it and the colours.
void TestMainWindow::pressurePickedOnARegionColoursItsFaces() {
    showAndWaitForGl();
    QVERIFY(m_window->openFile(examplePath("cylinder")));
    QTRY_VERIFY(!m_window->viewport()->scene().empty());
    m_window->viewport()->setStandardView(StandardView::Iso);
    ViewportWidget* viewport = m_window->viewport();
    QVERIFY(!viewport->renderer().hasPressure(0));
    analysisChild<QDoubleSpinBox>("pressureValue")->setValue(2.5e4);
    m_window->analysisPanel()->setCaseName("SEA");
    QTest::mouseClick(analysisChild<QPushButton>("pickPressure"), Qt::LeftButton);
    QCOMPARE(m_window->tool(), Tool::AddPressure);
    QTest::mouseClick(viewport, Qt::LeftButton, Qt::NoModifier, facingPoint(1.0, 0.0));

    const EditableDocument& doc = m_window->session()->document();
    QVERIFY(doc.model().analysis);
    QCOMPARE(doc.model().analysis->cases.size(), std::size_t(1));
    QCOMPARE(doc.model().analysis->cases[0].name, std::string("SEA"));
    const LoadSpec& load = doc.model().analysis->cases[0].loads.at(0);
    QCOMPARE(load.kind, LoadKind::Pressure);
    QCOMPARE(load.value, 2.5e4);
    QVERIFY(load.near);
    // One region: every kept triangle carries the pressure, at full scale.
    const AnalysisOverlay& overlay = viewport->analysisOverlay();
    QCOMPARE(overlay.maxPressure, 2.5e4);
    QCOMPARE(overlay.pressedTriangles(0), viewport->scene().surfaces[0].triangleCount());
    QCOMPARE(std::abs(overlay.pressures[0][0]), 1.0f);
    QVERIFY(viewport->renderer().hasPressure(0));

    const AnalysisSummary summary = summarizeAnalysis(doc.model(), *doc.evaluation(), "cylinder.json");
    QCOMPARE(m_window->selection(), Selection::load(0, 0));
    auto* total = m_window->propertiesPanel()->findChild<QLabel*>("loadTotal");
    QVERIFY(total);
    QCOMPARE(total->text(), vectorText(summary.cases.at(0).loadTotals.at(0)));

    // The analysis as a whole: each case's total force.
    m_window->setSelection(Selection::analysis());
    auto* caseTotal = m_window->propertiesPanel()->findChild<QLabel*>("caseTotal0");
    QVERIFY(caseTotal);
    QCOMPARE(caseTotal->text(), vectorText(summary.cases[0].total));

    m_window->session()->undoStack()->undo();
    QVERIFY(!doc.model().analysis);
    QCOMPARE(viewport->analysisOverlay().maxPressure, 0.0);
    QCOMPARE(viewport->analysisOverlay().pressedTriangles(0), std::size_t(0));
    QVERIFY(!viewport->renderer().hasPressure(0));
}

void TestMainWindow::hydrostaticDrawsTheWaterPlaneAndRefusedLoadsChangeNothing() {
    showAndWaitForGl();
    QVERIFY(m_window->openFile(examplePath("pressurised_cylinder")));
    QTRY_VERIFY(!m_window->viewport()->scene().empty());
    analysisChild<QDoubleSpinBox>("waterLevel")->setValue(2.5);
    QTest::mouseClick(analysisChild<QPushButton>("addHydrostatic"), Qt::LeftButton);
    const EditableDocument& doc = m_window->session()->document();
    QCOMPARE(doc.model().analysis->cases.at(0).loads.size(), std::size_t(2));
    const AnalysisOverlay& overlay = m_window->viewport()->analysisOverlay();
    QCOMPARE(overlay.waterPlanes.size(), std::size_t(1));
    for (const glm::dvec3& corner : overlay.waterPlanes[0]) QCOMPARE(corner.z, 2.5);
    // The plane spans the model's box (the cylinder of radius 1 round the z axis).
    QVERIFY(overlay.waterPlanes[0][0].x < -1.0 && overlay.waterPlanes[0][2].x > 1.0);

    // A force with a non-finite component cannot be written to a file: refused by the reader.
    const Model before = doc.model();
    const int steps = m_window->session()->undoStack()->count();
    LoadSpec force;
    force.kind = LoadKind::Force;
    force.force = Vec3(std::nan(""), 0, 0);
    QVERIFY(!m_window->session()->editAnalysis("Add force", [&](EditableDocument& d) { d.addLoad("LOAD1", force); }));
    QVERIFY2(lastMessage(m_window).contains("analysis.loads[2].value[0]: expected a finite number"),
             qPrintable(lastMessage(m_window)));
    QCOMPARE(doc.model(), before);
    QCOMPARE(m_window->session()->undoStack()->count(), steps);

    m_window->session()->undoStack()->undo();
    QVERIFY(m_window->viewport()->analysisOverlay().waterPlanes.empty());
}

void TestMainWindow::attributesDialogOffersTheModelsMaterials() {
    const std::vector<MaterialSpec> materials = {{"S355", 2.1e11, 0.3, 7850.0, 3.55e8}, {"AL6082", 7e10, 0.33, {}, {}}};
    int defined = 0;
    AttributesDialog dialog("deck region 0", RegionAttributes{}, materials, [&]() -> std::optional<QString> {
        ++defined;
        return QString("S460");
    });
    auto* material = dialog.findChild<QComboBox*>("material");
    QVERIFY(material);
    QCOMPARE(material->count(), 2);
    material->setCurrentIndex(1);
    dialog.findChild<QDoubleSpinBox*>("offset")->setValue(0.005);
    for (QCheckBox* box : dialog.findChildren<QCheckBox*>())
        if (box->text() == "Offset") box->setChecked(true);
    dialog.findChild<QComboBox*>("wetted")->setCurrentIndex(2);
    RegionAttributes a = dialog.attributes();
    QCOMPARE(a.material.value_or(""), std::string("AL6082"));
    QCOMPARE(a.offset.value_or(0.0), 0.005);
    QVERIFY(a.wetted == WettedSide::Opposite);
    QVERIFY(a.thickness.has_value());
    // New...: the defined material is added to the list and chosen.
    QTest::mouseClick(dialog.findChild<QPushButton*>("newMaterial"), Qt::LeftButton);
    QCOMPARE(defined, 1);
    QCOMPARE(material->count(), 3);
    QCOMPARE(dialog.attributes().material.value_or(""), std::string("S460"));
}

// The torus has no set_attributes: gravity cannot be resolved (no thickness, no material), so
// the CLI would fail the run; the GUI refuses the load with the resolver's message.
void TestMainWindow::gravityWithoutThicknessIsRefusedAsTheCliRefusesIt() {
    showAndWaitForGl();
    QVERIFY(m_window->openFile(examplePath("torus")));
    const Model before = m_window->session()->document().model();
    QTest::mouseClick(analysisChild<QPushButton>("addGravity"), Qt::LeftButton);
    QVERIFY2(lastMessage(m_window).contains("analysis.loads[0]: gravity needs a material and a thickness on every region"),
             qPrintable(lastMessage(m_window)));
    QVERIFY(lastMessage(m_window).endsWith("(nothing was changed)"));
    QCOMPARE(m_window->session()->document().model(), before);
    QVERIFY(!m_window->session()->undoStack()->canUndo());
}

// The platform's cases are named: the first is drawn as soon as the model opens (its water
// plane and the pontoons' pressure), and choosing the other case in the panel draws that one.
void TestMainWindow::namedLoadCasesAreDrawnFromTheFirstAndSwitched() {
    showAndWaitForGl();
    QVERIFY(m_window->openFile(examplePath("platform")));
    QCOMPARE(m_window->analysisPanel()->caseName(), std::string("operating"));
    ViewportWidget* viewport = m_window->viewport();
    const AnalysisOverlay& overlay = viewport->analysisOverlay();
    QCOMPARE(overlay.waterPlanes.size(), std::size_t(1));
    QCOMPARE(overlay.waterPlanes[0][0].z, 20.0);
    const Evaluation& ev = *m_window->session()->document().evaluation();
    int pontoon = -1;
    for (std::size_t i = 0; i < ev.surfaces.size(); ++i)
        if (ev.surfaces[i].name == "pontoon_port") pontoon = int(i);
    QVERIFY(pontoon >= 0);
    // Under water all but the faces the columns cut away: every kept triangle bar a few.
    const std::size_t pressed = overlay.pressedTriangles(std::size_t(pontoon));
    QVERIFY2(pressed > viewport->scene().surfaces[std::size_t(pontoon)].triangleCount() / 2, qPrintable(QString::number(pressed)));
    QVERIFY(viewport->renderer().hasPressure(pontoon));
    QVERIFY(overlay.pressedTriangles(0) == 0);  // the deck is above the water
    analysisChild<QComboBox>("loadCase")->setCurrentText("transit");
    QCOMPARE(viewport->loadCase(), std::size_t(1));
    QCOMPARE(viewport->analysisOverlay().waterPlanes.at(0)[0].z, 6.5);
}

// A force typed into the panel and one placed by a click: each load's total is its vector,
// as the report gives it, and the picked point is where the click landed on the plate.
void TestMainWindow::forcesTypedOrPickedTotalWhatTheyAre() {
    showAndWaitForGl();
    QVERIFY(m_window->openFile(examplePath("cantilever_plate")));
    m_window->viewport()->setStandardView(StandardView::Top);
    const std::array<const char*, 3> force = {"forceX", "forceY", "forceZ"};
    const double typed[3] = {10.0, 0.0, -500.0};
    for (int k = 0; k < 3; ++k) analysisChild<QDoubleSpinBox>(force[std::size_t(k)])->setValue(typed[k]);
    analysisChild<QDoubleSpinBox>("forcePointX")->setValue(0.5);
    QTest::mouseClick(analysisChild<QPushButton>("addForce"), Qt::LeftButton);
    const EditableDocument& doc = m_window->session()->document();
    QCOMPARE(doc.model().analysis->cases.at(0).loads.size(), std::size_t(2));
    QCOMPARE(doc.model().analysis->cases[0].loads[1].point, Vec3(0.5, 0, 0));
    AnalysisSummary summary = summarizeAnalysis(doc.model(), *doc.evaluation(), "cantilever_plate.json");
    QCOMPARE(summary.cases.at(0).loadTotals.at(1), Vec3(10.0, 0.0, -500.0));
    QCOMPARE(m_window->selection(), Selection::none());  // typed: the selection stays

    QTest::mouseClick(analysisChild<QPushButton>("pickForce"), Qt::LeftButton);
    QCOMPARE(m_window->tool(), Tool::AddForce);
    QTest::mouseClick(m_window->viewport(), Qt::LeftButton, Qt::NoModifier, widgetPoint(Vec3(0.25, 0.02, 0)));
    QCOMPARE(doc.model().analysis->cases[0].loads.size(), std::size_t(3));
    const Vec3 picked = doc.model().analysis->cases[0].loads[2].point;
    QVERIFY2((picked - Vec3(0.25, 0.02, 0)).norm() < 0.01, qPrintable(vectorText(picked)));
    summary = summarizeAnalysis(doc.model(), *doc.evaluation(), "cantilever_plate.json");
    QCOMPARE(m_window->selection(), Selection::load(0, 2));
    auto* total = m_window->propertiesPanel()->findChild<QLabel*>("loadTotal");
    QVERIFY(total);
    QCOMPARE(total->text(), vectorText(summary.cases[0].loadTotals[2]));
    QCOMPARE(summary.cases[0].loadTotals[2], Vec3(10.0, 0.0, -500.0));
}

namespace {
// The support dialog's plane as the test types it: the point's y, and the normal as an axis
// item ("x", "y", "z") or, with "typed", `normal`. Returns the point the dialog was prefilled with.
struct PlaneInput {
    std::optional<double> pointY, pointZ;
    QString axis = "y";
    Vec3 normal = Vec3::Zero();
};
Vec3 fillPlane(QDialog& dialog, const PlaneInput& input) {
    auto box = [&](const char* name) { return dialog.findChild<QDoubleSpinBox*>(name); };
    const Vec3 prefilled(box("planePointX")->value(), box("planePointY")->value(), box("planePointZ")->value());
    if (input.pointY) box("planePointY")->setValue(*input.pointY);
    if (input.pointZ) box("planePointZ")->setValue(*input.pointZ);
    auto* axis = dialog.findChild<QComboBox*>("planeNormalAxis");
    axis->setCurrentIndex(axis->findText(input.axis));
    if (input.axis == "typed") {
        box("planeNormalX")->setValue(input.normal.x());
        box("planeNormalY")->setValue(input.normal.y());
        box("planeNormalZ")->setValue(input.normal.z());
    }
    return prefilled;
}
}  // namespace

// The Add support tool's plane mode: a click on the cylinder gives the dialog its point; the
// plane typed onto y = 0 with normal y makes a symmetry support whose nodes Properties states
// as summarizeAnalysis and the CLI's report count them. A normal off the axes is refused with
// the reader's message, nothing changed; "On a plane..." starts from the last plane.
void TestMainWindow::symmetrySupportOnAPlaneHoldsTheNodesTheReportCounts() {
    showAndWaitForGl();
    QVERIFY(m_window->openFile(examplePath("cylinder")));
    QTRY_VERIFY(!m_window->viewport()->scene().empty());
    m_window->viewport()->setStandardView(StandardView::Iso);
    analysisChild<QComboBox>("supportKind")->setCurrentIndex(3);  // symmetry
    QCOMPARE(analysisChild<QComboBox>("supportPlace")->currentIndex(), 1);  // a plane, then
    QVERIFY(m_window->analysisPanel()->supportsOnPlane());
    PlaneInput input{0.0, std::nullopt, "typed", Vec3(1, 1, 0)};
    Vec3 prefilled = Vec3::Zero();
    int asked = 0;
    m_window->setDialogRunner([&](QDialog& dialog) {
        ++asked;
        if (auto* kind = dialog.findChild<QComboBox*>("supportKind"); !kind || kind->currentIndex() != 3) return int(QDialog::Rejected);
        prefilled = fillPlane(dialog, input);
        return int(QDialog::Accepted);
    });
    QTest::mouseClick(analysisChild<QPushButton>("pickSupport"), Qt::LeftButton);
    QCOMPARE(m_window->tool(), Tool::AddSupport);
    const EditableDocument& doc = m_window->session()->document();
    const int steps = m_window->session()->undoStack()->count();
    QTest::mouseClick(m_window->viewport(), Qt::LeftButton, Qt::NoModifier, facingPoint(1.0, 0.5));
    QCOMPARE(asked, 1);
    // Prefilled with the point clicked, on the cylinder of radius 1 at z = 0.5.
    QVERIFY2(std::abs(prefilled.z() - 0.5) < 0.01 && std::abs(std::hypot(prefilled.x(), prefilled.y()) - 1.0) < 0.01,
             qPrintable(vectorText(prefilled)));
    QVERIFY2(lastMessage(m_window).contains("analysis.supports[0].plane.normal: a symmetry plane's normal must be along x, y or z"),
             qPrintable(lastMessage(m_window)));
    QVERIFY(!doc.model().analysis);
    QCOMPARE(m_window->session()->undoStack()->count(), steps);

    input.axis = "y";
    QTest::mouseClick(m_window->viewport(), Qt::LeftButton, Qt::NoModifier, facingPoint(1.0, 0.5));
    QCOMPARE(asked, 2);
    QVERIFY(doc.model().analysis);
    const SupportSpec& support = doc.model().analysis->supports.at(0);
    QCOMPARE(support.kind, SupportKind::Symmetry);
    QVERIFY(support.onPlane);
    QCOMPARE(support.planeNormal, Vec3(0, 1, 0));
    QCOMPARE(support.planePoint.y(), 0.0);
    const AnalysisSummary summary = summarizeAnalysis(doc.model(), *doc.evaluation(), "cylinder.json");
    QCOMPARE(summary.supports.at(0).nodes, std::size_t(50));  // two lines of 25 nodes, at x = +-1
    QCOMPARE(m_window->selection(), Selection::support(0));
    auto* nodes = m_window->propertiesPanel()->findChild<QLabel*>("supportNodes");
    QVERIFY(nodes);
    const QString nodeCount = nodes->text();
    QCOMPARE(nodeCount, QString::number(summary.supports[0].nodes));
    QCOMPARE(m_window->viewport()->analysisOverlay().supportPoints.size(), summary.supports[0].nodes);

    const QString saved = m_dir.filePath("symmetry.json");
    QVERIFY(m_window->saveFile(saved));
    const QString out = m_dir.filePath("symmetry_out");
    QDir().mkpath(out);
    const auto [report, err] = runCli(saved, out);
    QVERIFY2(report.value("ok").toBool(), qPrintable(err));
    const QJsonArray supports = report.value("analysis").toObject().value("supports").toArray();
    QCOMPARE(supports.size(), qsizetype(1));
    QCOMPARE(supports[0].toObject().value("nodes").toInteger(), nodeCount.toLongLong());

    // Typed, no click: pinned on a plane, starting from the last plane's point and normal.
    // Above the cylinder (z = 5) no node is on it: the resolver's message, nothing changed.
    analysisChild<QComboBox>("supportKind")->setCurrentIndex(1);
    QString expectedAxis = "y";
    input = PlaneInput{std::nullopt, 5.0, "z", Vec3::Zero()};
    m_window->setDialogRunner([&](QDialog& dialog) {
        ++asked;
        if (dialog.findChild<QComboBox*>("planeNormalAxis")->currentText() != expectedAxis) return int(QDialog::Rejected);
        prefilled = fillPlane(dialog, input);
        return int(QDialog::Accepted);
    });
    const Model symmetric = doc.model();
    QTest::mouseClick(analysisChild<QPushButton>("planeSupport"), Qt::LeftButton);
    QCOMPARE(asked, 3);
    QCOMPARE(prefilled.y(), 0.0);
    QVERIFY2(lastMessage(m_window).contains("analysis.supports[1].plane: no node of this export lies on the plane"),
             qPrintable(lastMessage(m_window)));
    QCOMPARE(doc.model(), symmetric);
    // The refused plane is offered again, to be corrected: z = 2, the top circle.
    expectedAxis = "z";
    input.pointZ = 2.0;
    QTest::mouseClick(analysisChild<QPushButton>("planeSupport"), Qt::LeftButton);
    QCOMPARE(asked, 4);
    QCOMPARE(prefilled.z(), 5.0);
    QCOMPARE(doc.model().analysis->supports.size(), std::size_t(2));
    const SupportSpec& top = doc.model().analysis->supports[1];
    QCOMPARE(top.kind, SupportKind::Pinned);
    QVERIFY(top.onPlane);
    QCOMPARE(top.planeNormal, Vec3(0, 0, 1));
    QVERIFY(supportText(top).startsWith("pinned, plane through"));
    QCOMPARE(summarizeAnalysis(doc.model(), *doc.evaluation(), "cylinder.json").supports.at(1).nodes, std::size_t(48));
    QCOMPARE(m_window->selection(), Selection::support(1));

    m_window->session()->undoStack()->undo();
    QCOMPARE(doc.model().analysis->supports.size(), std::size_t(1));
    m_window->session()->undoStack()->undo();
    QVERIFY(!doc.model().analysis);
}

// "Whole surface": the pressure goes on every kept region of the surface clicked (no `near`
// in the file); without it only the region clicked. The vessel has two kept regions (the
// nozzle's reinforcement and the rest) and the nozzle's opening removed.
void TestMainWindow::pressureOnAWholeSurfaceCoversEveryKeptRegion() {
    showAndWaitForGl();
    QVERIFY(m_window->openFile(examplePath("vessel_nozzle")));
    QTRY_VERIFY(!m_window->viewport()->scene().empty());
    m_window->viewport()->setStandardView(StandardView::Iso);
    const EditableDocument& doc = m_window->session()->document();
    const EvaluatedSurface* vessel = doc.evaluation()->findSurface("vessel");
    QVERIFY(vessel);
    const std::size_t index = std::size_t(vessel - doc.evaluation()->surfaces.data());
    const FaceCounts counts = faceCounts(vessel->mesh);
    QCOMPARE(counts.regionFaces.size(), std::size_t(3));
    ViewportWidget* viewport = m_window->viewport();

    analysisChild<QDoubleSpinBox>("pressureValue")->setValue(3e4);
    QTest::mouseClick(analysisChild<QPushButton>("pickPressure"), Qt::LeftButton);
    QCOMPARE(m_window->tool(), Tool::AddPressure);
    QTest::mouseClick(viewport, Qt::LeftButton, Qt::NoModifier, facingPoint(2.0, 0.5));
    QVERIFY(doc.model().analysis);
    QVERIFY(doc.model().analysis->cases.at(0).loads.at(0).near);
    // The region clicked only: the big one, not the reinforcement.
    const std::size_t regionOnly = viewport->analysisOverlay().pressedTriangles(index);
    QCOMPARE(regionOnly, counts.regionFaces[0]);
    m_window->session()->undoStack()->undo();
    QVERIFY(!doc.model().analysis);

    analysisChild<QCheckBox>("pressureWhole")->setChecked(true);
    QTest::mouseClick(viewport, Qt::LeftButton, Qt::NoModifier, facingPoint(2.0, 0.5));
    QVERIFY(doc.model().analysis);
    const LoadSpec& load = doc.model().analysis->cases.at(0).loads.at(0);
    QCOMPARE(load.surface, std::string("vessel"));
    QCOMPARE(load.value, 3e4);
    QVERIFY(!load.near);
    QCOMPARE(viewport->analysisOverlay().pressedTriangles(index), counts.kept);
    QVERIFY(counts.kept > regionOnly);
    QCOMPARE(m_window->selection(), Selection::load(0, 0));
    QTRY_VERIFY(m_window->modelTree()->itemFor(Selection::load(0, 0)));  // the tree rebuilds after the edit
    // Written without `near`, read back as the whole surface.
    const Model reread = parseModel(writeModelJson(doc.model()), "vessel_nozzle.json");
    QVERIFY(!reread.analysis->cases.at(0).loads.at(0).near);
    QCOMPARE(reread.analysis, doc.model().analysis);
    m_window->session()->undoStack()->undo();
    QVERIFY(!doc.model().analysis);
    QCOMPARE(viewport->analysisOverlay().pressedTriangles(index), std::size_t(0));
}

// Properties' Edit support... / Edit load...: the dialog opens with the entry's values; what is
// changed there replaces the entry in place, one undo step; a bad degree of freedom or a
// cancel changes nothing.
void TestMainWindow::supportsAndLoadsAreEditedInPlaceAsOneStep() {
    showAndWaitForGl();
    QVERIFY(m_window->openFile(examplePath("pressurised_cylinder")));
    const EditableDocument& doc = m_window->session()->document();
    const Model original = doc.model();
    QString dofs = "3";
    std::vector<QString> seen;
    m_window->setDialogRunner([&](QDialog& dialog) {
        auto* kind = dialog.findChild<QComboBox*>("supportKind");
        auto* surface = dialog.findChild<QComboBox*>("supportSurface");
        auto* nearX = dialog.findChild<QDoubleSpinBox*>("supportNearX");
        if (!kind || !surface || !nearX) return int(QDialog::Rejected);
        seen.push_back(QString("%1 %2 %3").arg(kind->currentText(), surface->currentText()).arg(nearX->value()));
        if (dofs.isEmpty()) return int(QDialog::Rejected);
        kind->setCurrentIndex(2);
        dialog.findChild<QLineEdit*>("supportDofs")->setText(dofs);
        return int(QDialog::Accepted);
    });
    m_window->setSelection(Selection::support(0));
    auto* edit = m_window->propertiesPanel()->findChild<QPushButton*>("editSupport");
    QVERIFY(edit);
    QTest::mouseClick(edit, Qt::LeftButton);
    QCOMPARE(seen, std::vector<QString>{"fixed shell 1"});  // prefilled with the support's values
    const SupportSpec& support = doc.model().analysis->supports.at(0);
    QCOMPARE(support.kind, SupportKind::Dofs);
    QCOMPARE(support.dofs, (std::array<bool, 6>{false, false, true, false, false, false}));
    QCOMPARE(support.surface, std::string("shell"));
    QCOMPARE(support.near, Vec3(1, 0, 0));
    QCOMPARE(doc.model().analysis->supports.size(), std::size_t(1));
    QCOMPARE(summarizeAnalysis(doc.model(), *doc.evaluation(), "pressurised_cylinder.json").supports.at(0).nodes,
             std::size_t(64));
    QCOMPARE(m_window->session()->undoStack()->count(), 1);
    const Model edited = doc.model();

    // Refused before the model is touched: the panel's message, nothing recorded.
    dofs = "3 7";
    m_window->setSelection(Selection::none());
    m_window->setSelection(Selection::support(0));
    QTest::mouseClick(m_window->propertiesPanel()->findChild<QPushButton*>("editSupport"), Qt::LeftButton);
    QVERIFY2(lastMessage(m_window).contains("\"7\" is not a degree of freedom 1-6"), qPrintable(lastMessage(m_window)));
    QCOMPARE(doc.model(), edited);
    dofs.clear();  // cancelled
    QTest::mouseClick(m_window->propertiesPanel()->findChild<QPushButton*>("editSupport"), Qt::LeftButton);
    QCOMPARE(doc.model(), edited);
    QCOMPARE(m_window->session()->undoStack()->count(), 1);

    // The pressure: its value doubled, still on the whole shell.
    bool wasWhole = false;
    double wasValue = 0.0;
    m_window->setDialogRunner([&](QDialog& dialog) {
        auto* value = dialog.findChild<QDoubleSpinBox*>("loadValue");
        auto* whole = dialog.findChild<QCheckBox*>("loadWhole");
        if (!value || !whole) return int(QDialog::Rejected);
        wasValue = value->value();
        wasWhole = whole->isChecked();
        value->setValue(2e5);
        return int(QDialog::Accepted);
    });
    m_window->setSelection(Selection::load(0, 0));
    auto* editLoad = m_window->propertiesPanel()->findChild<QPushButton*>("editLoad");
    QVERIFY(editLoad);
    QTest::mouseClick(editLoad, Qt::LeftButton);
    QCOMPARE(wasValue, 1e5);
    QVERIFY(wasWhole);
    const LoadSpec& load = doc.model().analysis->cases.at(0).loads.at(0);
    QCOMPARE(load.value, 2e5);
    QVERIFY(!load.near);
    QCOMPARE(load.surface, std::string("shell"));
    QCOMPARE(m_window->viewport()->analysisOverlay().maxPressure, 2e5);
    QCOMPARE(m_window->session()->undoStack()->count(), 2);

    m_window->session()->undoStack()->undo();
    QCOMPARE(doc.model(), edited);
    m_window->session()->undoStack()->undo();
    QCOMPARE(doc.model(), original);
}

// --- faceted surfaces and Booleans ------------------------------------------------------------

QString TestMainWindow::writeModuleAndPipeModel() {
    const QString meshes = QString(SHELLFORGE_SOURCE_DIR "/resources/examples/meshes/");
    const QString path = m_dir.filePath("module_and_pipe.json");
    QFile file(path);
    if (!file.open(QIODevice::WriteOnly)) return {};
    file.write(QString(R"({"shellforge": 1, "name": "module_and_pipe", "surfaces": {
        "module": {"type": "mesh", "file": "%1deck_module.obj"},
        "pipe": {"type": "mesh", "file": "%1pipe.stl"}}})")
                   .arg(meshes)
                   .toUtf8());
    return path;
}

std::pair<Vec3, Vec3> TestMainWindow::surfaceBox(const std::string& name) const {
    const EvaluatedSurface* s = m_window->session()->document().displayEvaluation()->findSurface(name);
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    for (auto v : s->mesh.mesh().vertices()) {
        lo = lo.cwiseMin(s->mesh.position(v));
        hi = hi.cwiseMax(s->mesh.position(v));
    }
    return {lo, hi};
}

// A unit cube written as ASCII STL with one triangle inside out: the import turns it over,
// says so in the Messages panel, and Properties shows the report the CLI writes.
void TestMainWindow::importedStlReportsItsRepairsInMessagesAndProperties() {
    showAndWaitForGl();
    const int corners[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 5, 7}};  // last: inside out
    QString stl = "solid cube\n";
    for (const auto& t : corners) {
        stl += " facet normal 0 0 0\n  outer loop\n";
        for (int c : t) stl += QString("   vertex %1 %2 %3\n").arg(c & 1).arg((c >> 1) & 1).arg((c >> 2) & 1);
        stl += "  endloop\n endfacet\n";
    }
    stl += "endsolid cube\n";
    const QString path = m_dir.filePath("cube.stl");
    QFile file(path);
    QVERIFY(file.open(QIODevice::WriteOnly));
    file.write(stl.toUtf8());
    file.close();

    DocumentSession* session = m_window->session();
    QVERIFY(m_window->importFacetedFile(path));
    const SurfaceSpec* cube = session->document().model().findSurface("cube");
    QVERIFY(cube);
    QCOMPARE(cube->kind, SurfaceKind::Mesh);
    QCOMPARE(session->undoStack()->count(), 1);
    bool flipReported = false;
    for (int i = 0; i < m_window->messagesPanel()->count(); ++i)
        flipReported |= m_window->messagesPanel()->text(i).contains("surfaces.cube: 1 face was turned over");
    QVERIFY(flipReported);

    QTest::qWait(20);
    m_window->setSelection(Selection::surface("cube"));
    auto label = [&](const char* name) {
        auto* l = m_window->propertiesPanel()->findChild<QLabel*>(name);
        return l ? l->text() : QString("(no %1)").arg(name);
    };
    QVERIFY2(label("import_format").contains("stl", Qt::CaseInsensitive), qPrintable(label("import_format")));
    QCOMPARE(label("import_faces_flipped"), QString("1"));
    QVERIFY(label("import_points_read").startsWith("36 (12 polygons)"));
    QCOMPARE(label("import_vertices_welded"), QString("28"));
    QCOMPARE(label("import_closed"), QString("yes"));
    QCOMPARE(label("import_volume").toDouble(), 1.0);
    QCOMPARE(label("import_boundary_loops"), QString("0"));
    QVERIFY(label("meshCounts").contains("8 vertices, 12 faces"));
    // No (u, v): no parameter-space button, and the view refuses with a reason.
    for (auto* button : m_window->propertiesPanel()->findChildren<QPushButton*>())
        QVERIFY(!button->text().contains("parameter space"));
    // Drawn flat with its 12 sharp edges.
    QTRY_COMPARE(m_window->viewport()->scene().surfaces.size(), std::size_t(1));
    QCOMPARE(m_window->viewport()->scene().surfaces[0].sharp.polylineCount(), std::size_t(12));
}

// Pick A (module) and B (pipe) in the viewport; the dialog offers the four results; the chosen
// one (A - B) becomes one boolean operation; undo removes it; the saved file replays headless to
// the same face count.
void TestMainWindow::booleanToolAddsTheChosenCandidateAsOneOperation() {
    showAndWaitForGl();
    QVERIFY(m_window->openFile(writeModuleAndPipeModel()));
    QVERIFY(!m_window->session()->document().hasError());
    m_window->viewport()->setStandardView(StandardView::Top);
    QTest::qWait(50);
    DocumentSession* session = m_window->session();
    const auto [moduleLo, moduleHi] = surfaceBox("module");
    const auto [pipeLo, pipeHi] = surfaceBox("pipe");
    const Vec3 onModule(moduleLo.x() + 0.1 * (moduleHi.x() - moduleLo.x()), 0.5 * (moduleLo.y() + moduleHi.y()), moduleHi.z());
    const Vec3 onPipe = 0.5 * (pipeLo + pipeHi) + Vec3(0, 0, 0.5 * (pipeHi.z() - pipeLo.z()));

    int asked = 0;
    QStringList problems;
    long long chosenFaces = -1;
    double chosenVolume = 0.0;
    m_window->setDialogRunner([&](QDialog& dialog) {
        ++asked;
        auto* boolean = qobject_cast<BooleanDialog*>(&dialog);
        if (!boolean) return int(QDialog::Rejected);
        problems = candidateProblems(*boolean);
        // B - A is a difference with the surfaces swapped.
        boolean->choose(3);
        const auto swapped = boolean->spec();
        if (!swapped || swapped->operation != BooleanOperation::Difference ||
            swapped->surfaces != std::array<std::string, 2>{"pipe", "module"})
            return int(QDialog::Rejected);
        boolean->choose(2);
        boolean->setResultName("module");  // taken: refused in the dialog
        if (boolean->spec()) return int(QDialog::Rejected);
        boolean->setResultName("cutout");
        chosenFaces = boolean->candidate(2).result->triangles;
        chosenVolume = boolean->candidate(2).result->volume;
        return int(QDialog::Accepted);
    });
    m_window->setTool(Tool::Boolean);
    QTest::mouseClick(m_window->viewport(), Qt::LeftButton, Qt::NoModifier, widgetPoint(onModule));
    QCOMPARE(m_window->selection().name, std::string("module"));
    QTest::mouseClick(m_window->viewport(), Qt::LeftButton, Qt::NoModifier, widgetPoint(onPipe));
    QCOMPARE(asked, 1);
    QVERIFY2(problems.isEmpty(), qPrintable(problems.join("; ")));
    const Model& model = session->document().model();
    QCOMPARE(model.operations.size(), std::size_t(1));
    const auto* op = std::get_if<BooleanSpec>(&model.operations[0]);
    QVERIFY(op);
    QCOMPARE(op->operation, BooleanOperation::Difference);
    QVERIFY((op->surfaces == std::array<std::string, 2>{"module", "pipe"}));
    QCOMPARE(op->result, std::string("cutout"));
    QCOMPARE(session->undoStack()->count(), 1);
    QVERIFY2(!session->document().hasError(), session->document().error().c_str());
    const EvaluatedSurface* cutout = session->document().evaluation()->findSurface("cutout");
    QVERIFY(cutout);
    QCOMPARE((long long)faceCounts(cutout->mesh).kept, chosenFaces);
    QVERIFY(chosenVolume > 0.0 && chosenVolume < 8.0);  // the box less the pipe's part in it
    QCOMPARE(m_window->selection(), Selection::surface("cutout"));
    // The operands are hidden under the result, unless selected.
    QTRY_COMPARE(m_window->viewport()->hiddenSurfaces(), (std::vector<int>{0, 1}));

    // Saved and replayed headless: the same faces.
    const QString saved = m_dir.filePath("module_minus_pipe.json");
    QVERIFY(m_window->saveFile(saved));
    QCOMPARE(cliFaces(saved, "cutout"), chosenFaces);

    session->undoStack()->undo();
    QVERIFY(session->document().model().operations.empty());
    QVERIFY(!session->document().evaluation()->findSurface("cutout"));
    QTest::qWait(20);
    QCOMPARE(m_window->selection(), Selection::none());
    QVERIFY(!m_window->modelTree()->itemFor(Selection::surface("cutout")));

    // Cancelled: nothing changes.
    m_window->setDialogRunner([](QDialog&) { return int(QDialog::Rejected); });
    QVERIFY(!m_window->runBooleanDialog("module", "pipe"));
    QVERIFY(session->document().model().operations.empty());
}

// The example's result "cut" is in the tree under Surfaces; selecting it there shows its
// Properties (the Boolean's counts and the operation that made it); Delete refuses, naming it.
void TestMainWindow::booleanResultIsListedSelectableAndNotDeletedAlone() {
    showAndWaitForGl();
    QVERIFY(m_window->openFile(examplePath("deck_module_cutout")));
    QVERIFY(!m_window->session()->document().hasError());
    QTest::qWait(20);
    QTreeWidgetItem* row = m_window->modelTree()->itemFor(Selection::surface("cut"));
    QVERIFY(row);
    QVERIFY2(row->text(1).contains("(boolean result)"), qPrintable(row->text(1)));
    const Evaluation& ev = *m_window->session()->document().evaluation();
    const BooleanResult& result = *ev.operations[0].boolean;
    QCOMPARE(firstNumber(row->text(1)), (long long)result.triangles);
    QCOMPARE(row->childCount(), int(ev.findSurface("cut")->mesh.regions().size()));
    m_window->modelTree()->setCurrentItem(row);
    QCOMPARE(m_window->selection(), Selection::surface("cut"));
    auto text = [&](const char* name) {
        auto* l = m_window->propertiesPanel()->findChild<QLabel*>(name);
        return l ? l->text() : QString();
    };
    QVERIFY2(text("resultOperation").contains("operation 1: boolean difference of module and pipe"),
             qPrintable(text("resultOperation")));
    QCOMPARE(text("booleanClosed"), QString(result.closed ? "yes" : "no"));
    if (result.closed) QCOMPARE(text("booleanVolume").toDouble(), QString::number(result.volume, 'g', 8).toDouble());
    QVERIFY(text("meshCounts").contains(QString("%1 faces").arg(result.triangles)));
    // A region of it, picked from the tree.
    m_window->modelTree()->setCurrentItem(row->child(0));
    QCOMPARE(m_window->selection(), Selection::regionOf("cut", 0));
    QVERIFY(!text("regionFaces").isEmpty());

    // Picked in the viewport (the operands are hidden, so the click lands on the result).
    m_window->setSelection(Selection::none());
    m_window->viewport()->setStandardView(StandardView::Top);
    QTest::qWait(50);
    QTest::mouseClick(m_window->viewport(), Qt::LeftButton, Qt::NoModifier, widgetPoint(Vec3(0.4, 1.0, 1.0)));
    QCOMPARE(m_window->selection().name, std::string("cut"));
    QVERIFY(!text("regionFaces").isEmpty());

    m_window->setSelection(Selection::surface("cut"));
    const Model before = m_window->session()->document().model();
    m_window->findChild<QAction*>("actionDelete")->trigger();
    QVERIFY2(lastMessage(m_window).contains("result of operation 1"), qPrintable(lastMessage(m_window)));
    QVERIFY(m_window->session()->document().model() == before);
    QCOMPARE(m_window->session()->undoStack()->count(), 0);
}

// The pipe's placement handle dragged: the Boolean re-runs on the moved pipe, without error.
void TestMainWindow::draggingAnOperandReRunsTheBoolean() {
    showAndWaitForGl();
    QVERIFY(m_window->openFile(examplePath("deck_module_cutout")));
    DocumentSession* session = m_window->session();
    const BooleanResult before = *session->document().evaluation()->operations[0].boolean;
    m_window->setSelection(Selection::surface("pipe"));
    const Handle* placement = nullptr;
    for (const Handle& h : m_window->viewport()->handles())
        if (h.name == "pipe" && h.kind == HandleKind::Placement) placement = &h;
    QVERIFY(placement);
    const Handle handle = *placement;
    // Across the box's side: part of the pipe leaves the box, so the cut changes.
    session->beginDrag(handle);
    for (int i = 1; i <= 4; ++i) session->dragTo(handle.position + Vec3(0.2 * i, 0.225 * i, 0));
    session->endDrag();
    QVERIFY2(!session->document().hasError(), session->document().error().c_str());
    QCOMPARE(session->undoStack()->count(), 1);
    const BooleanResult& after = *session->document().evaluation()->operations[0].boolean;
    QVERIFY(after.triangles != before.triangles || std::abs(after.volume - before.volume) > 1e-9);
    QCOMPARE(session->document().model().findSurface("pipe")->transform->translate, Vec3(0.8, 0.9, 0));
    QVERIFY(m_window->messagesPanel()->lastError().isEmpty());
}

// Two faceted spheres and their union: b's placement dragged 0.3 along x in three steps. The
// union drawn in the viewport reaches 0.3 further (b sticks out of a on that side), its volume
// grows, and the steps after the first ran through the LiveBoolean of the evaluation cache
// with b's file read once.
void TestMainWindow::draggingAFacetedOperandMovesTheShownUnion() {
    showAndWaitForGl();
    const QDir dir(m_dir.path());
    testing::writeOff(dir.filePath("a.off").toStdString(), testing::icosphere(Vec3(0, 0, 0), 1.0, 3));
    testing::writeOff(dir.filePath("b.off").toStdString(), testing::icosphere(Vec3(0, 0, 0), 0.6, 3));
    const QString path = dir.filePath("spheres.json");
    QFile file(path);
    QVERIFY(file.open(QIODevice::WriteOnly));
    file.write(R"({"shellforge": 1, "surfaces": {
        "a": {"type": "mesh", "file": "a.off"},
        "b": {"type": "mesh", "file": "b.off", "transform": {"translate": [0.9, 0.05, 0.02]}}},
      "operations": [{"op": "boolean", "operation": "union", "surfaces": ["a", "b"], "result": "c"}]})");
    file.close();
    QVERIFY(m_window->openFile(path));
    DocumentSession* session = m_window->session();
    QVERIFY2(!session->document().hasError(), session->document().error().c_str());
    const auto shownUnion = [&]() -> const RenderSurface* {
        for (const RenderSurface& s : m_window->viewport()->scene().surfaces)
            if (s.name == "c") return &s;
        return nullptr;
    };
    QTRY_VERIFY(shownUnion());
    const double reachBefore = shownUnion()->boxMax.x;
    const double volumeBefore = session->document().evaluation()->operations[0].boolean->volume;

    m_window->setSelection(Selection::surface("b"));
    QTest::qWait(50);
    const QImage imageBefore = m_window->viewport()->grabFramebuffer();
    const Handle* placement = nullptr;
    for (const Handle& h : m_window->viewport()->handles())
        if (h.name == "b" && h.kind == HandleKind::Placement) placement = &h;
    QVERIFY(placement);
    const Handle handle = *placement;
    session->beginDrag(handle);
    for (int i = 1; i <= 3; ++i) session->dragTo(handle.position + Vec3(0.1 * i, 0, 0));
    session->endDrag();
    QVERIFY2(!session->document().hasError(), session->document().error().c_str());
    QTRY_VERIFY(std::abs(shownUnion()->boxMax.x - (reachBefore + 0.3)) < 1e-5);
    // And it is drawn so: the same camera sees other pixels.
    const QImage imageAfter = m_window->viewport()->grabFramebuffer();
    if (const QString png = qEnvironmentVariable("SHELLFORGE_DRAG_PNG"); !png.isEmpty()) {
        imageBefore.save(png + "_before.png");
        imageAfter.save(png + "_after.png");
    }
    QCOMPARE(imageAfter.size(), imageBefore.size());
    QVERIFY(imageAfter != imageBefore);
    QVERIFY(session->document().evaluation()->operations[0].boolean->volume > volumeBefore);
    const EvaluationCache::Stats& stats = session->document().cache().stats();
    QCOMPARE(stats.fileRepairs, 2);
    // Three previews (no quality pass) and, at the release, the final result once.
    QCOMPARE(stats.previews, 3);
    QCOMPARE(stats.liveSteps, 4);
    QVERIFY(!session->document().isDragging());
    QVERIFY(session->document().isEvaluated());
    // What is shown after the release is the final result: a fresh evaluation's.
    EvaluateOptions options;
    options.fileName = session->document().options().fileName;
    options.modelFolder = session->document().modelFolder();
    const Evaluation fresh = evaluateModel(session->document().model(), options);
    const BooleanResult& shown = *session->document().evaluation()->operations[0].boolean;
    const BooleanResult& final = *fresh.operations[0].boolean;
    QCOMPARE(shown.triangles, final.triangles);
    QCOMPARE(shown.quality.patches, final.quality.patches);
    QVERIFY(final.quality.patches > 0);
    QTRY_COMPARE(shownUnion()->indices.size(), 3 * std::size_t(final.triangles));
    QVERIFY(m_window->messagesPanel()->lastError().isEmpty());
}

// --- frontal meshes in the Properties panel -------------------------------------------------

void TestMainWindow::openFrontalPlanes() {
    showAndWaitForGl();
    const QString path = m_dir.filePath("frontal_planes.json");
    QFile file(path);
    QVERIFY(file.open(QIODevice::WriteOnly));
    file.write(R"({"shellforge": 1, "name": "frontal_planes",
      "curves": {"hole": {"type": "polyline", "points": [[0.4, 2.4, 0], [0.6, 2.4, 0], [0.6, 2.6, 0], [0.4, 2.6, 0], [0.4, 2.4, 0]]}},
      "surfaces": {
        "holed": {"type": "plane", "origin": [0, 2, 0], "u": [1, 0, 0], "v": [0, 1, 0],
                  "mesh": {"type": "frontal", "size": 0.1}, "trim": {"holes": [["hole"]]}},
        "deck": {"type": "plane", "origin": [0, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0],
                 "mesh": {"type": "frontal", "passes": 1,
                          "size": {"default": 0.1, "attractors": [{"point": [0.5, 0.5, 0], "size": 0.04, "radius": 0.1}]}}},
        "plate": {"type": "plane", "origin": [2, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0], "segments": [4, 4]}}})");
    file.close();
    QVERIFY(m_window->openFile(path));
    QVERIFY2(!m_window->session()->document().hasError(), m_window->session()->document().error().c_str());
    QTRY_COMPARE(m_window->viewport()->scene().surfaces.size(), std::size_t(3));
}

QString TestMainWindow::propertyText(const char* objectName) const {
    auto* label = m_window->propertiesPanel()->findChild<QLabel*>(objectName);
    return label ? label->text() : QString("(no %1)").arg(objectName);
}

// The Properties rows of a frontal plane show what the document has; a finer size re-meshes it
// finer, and undo gives the previous mesh back.
void TestMainWindow::frontalPlaneIsEditedFromPropertiesAndUndone() {
    openFrontalPlanes();
    DocumentSession* session = m_window->session();
    m_window->setSelection(Selection::surface("deck"));
    QTest::qWait(10);
    PropertiesPanel* panel = m_window->propertiesPanel();
    auto* mesher = panel->findChild<QComboBox*>("mesherKind");
    QVERIFY(mesher);
    QCOMPARE(mesher->currentText(), QString("frontal"));
    QVERIFY(!panel->findChild<QSpinBox*>("segmentsU"));  // a frontal mesh has no segments
    auto* size = panel->findChild<QDoubleSpinBox*>("frontalSize");
    auto* growth = panel->findChild<QDoubleSpinBox*>("frontalGrowth");
    auto* passes = panel->findChild<QSpinBox*>("frontalPasses");
    QVERIFY(size && growth && passes);
    QCOMPARE(size->value(), 0.1);
    QCOMPARE(growth->value(), 1.2);
    QCOMPARE(passes->value(), 1);

    const auto elements = [&] { return session->document().evaluation()->findSurface("deck")->frontal->elements; };
    QVERIFY(session->document().evaluation()->findSurface("deck")->frontal.has_value());
    const std::size_t faces = elements();
    QVERIFY(faces > 0);
    QCOMPARE(propertyText("frontalElements"), QString::number(faces));
    QVERIFY(propertyText("meshCounts").contains(QString("%1 faces").arg(faces)));
    const FrontalQuality& q = session->document().evaluation()->findSurface("deck")->frontal->quality;
    QCOMPARE(propertyText("frontalAlpha"),
             QString::number(q.alpha.mean, 'f', 3) + " / " + QString::number(q.alpha.min, 'f', 3));
    QCOMPARE(propertyText("frontalMetricAlpha"),
             QString::number(q.metricAlphaMean, 'f', 3) + " / " + QString::number(q.metricAlphaMin, 'f', 3));
    QVERIFY2(propertyText("frontalEdgesNearUnit").endsWith(QString("of %1").arg(q.edges)),
             qPrintable(propertyText("frontalEdgesNearUnit")));

    size->setValue(0.05);
    emit size->editingFinished();
    QTest::qWait(10);
    QCOMPARE(session->undoStack()->count(), 1);
    QCOMPARE(session->document().model().findSurface("deck")->mesh.size.defaultSize, 0.05);
    // The attractor stays: only the default size changed.
    QCOMPARE(session->document().model().findSurface("deck")->mesh.size.points.size(), std::size_t(1));
    const std::size_t finer = elements();
    QVERIFY2(finer > faces, qPrintable(QString("%1 faces at 0.05, %2 at 0.1").arg(finer).arg(faces)));
    QCOMPARE(propertyText("frontalElements"), QString::number(finer));

    session->undoStack()->undo();
    QTest::qWait(10);
    QCOMPARE(session->document().model().findSurface("deck")->mesh.size.defaultSize, 0.1);
    QCOMPARE(elements(), faces);
    QCOMPARE(propertyText("frontalElements"), QString::number(faces));

    // Passes and growth go through the reader's checks: 11 passes is refused with its message.
    passes = panel->findChild<QSpinBox*>("frontalPasses");
    QVERIFY(passes);
    passes->setValue(11);
    emit passes->editingFinished();
    QTest::qWait(10);
    QCOMPARE(session->document().model().findSurface("deck")->mesh.passes, 1);
    QVERIFY2(m_window->messagesPanel()->lastError().contains("surfaces.deck.mesh.passes: at most 10 adaptive passes, got 11"),
             qPrintable(m_window->messagesPanel()->lastError()));
    passes = panel->findChild<QSpinBox*>("frontalPasses");
    passes->setValue(0);
    emit passes->editingFinished();
    QTest::qWait(10);
    QCOMPARE(session->document().model().findSurface("deck")->mesh.passes, 0);
    QCOMPARE(session->undoStack()->count(), 1);
}

void TestMainWindow::mesherComboSwitchesAStructuredPlaneToFrontalAndBack() {
    openFrontalPlanes();
    DocumentSession* session = m_window->session();
    m_window->setSelection(Selection::surface("plate"));
    QTest::qWait(10);
    PropertiesPanel* panel = m_window->propertiesPanel();
    auto* mesher = panel->findChild<QComboBox*>("mesherKind");
    QVERIFY(mesher);
    QCOMPARE(mesher->currentText(), QString("structured"));
    QVERIFY(panel->findChild<QSpinBox*>("segmentsU"));
    QVERIFY(!panel->findChild<QDoubleSpinBox*>("frontalSize"));

    mesher->setCurrentIndex(mesher->findText("frontal"));
    QTest::qWait(10);
    const SurfaceSpec* plate = session->document().model().findSurface("plate");
    QCOMPARE(plate->mesh.type, MesherKind::Frontal);
    // The mean edge length of the 4 x 4 grid: 40 edges of 0.25, 16 diagonals of 0.25 sqrt(2).
    const double mean = (40 * 0.25 + 16 * 0.25 * std::sqrt(2.0)) / 56.0;
    QVERIFY(std::abs(plate->mesh.size.defaultSize - mean) < 1e-12);
    QCOMPARE(session->undoStack()->count(), 1);
    const EvaluatedSurface* meshed = session->document().evaluation()->findSurface("plate");
    QVERIFY(meshed->frontal.has_value());
    QVERIFY(!panel->findChild<QSpinBox*>("segmentsU"));
    auto* size = panel->findChild<QDoubleSpinBox*>("frontalSize");
    QVERIFY(size);
    QVERIFY(std::abs(size->value() - mean) < 1e-6);
    QCOMPARE(propertyText("frontalElements"), QString::number(meshed->frontal->elements));

    // Back: 1 / 0.2796 = 3.58 segments each way.
    mesher = panel->findChild<QComboBox*>("mesherKind");
    mesher->setCurrentIndex(mesher->findText("structured"));
    QTest::qWait(10);
    plate = session->document().model().findSurface("plate");
    QCOMPARE(plate->mesh.type, MesherKind::Structured);
    QCOMPARE(plate->segments, (std::array<int, 2>{4, 4}));
    QCOMPARE(session->undoStack()->count(), 2);
    QVERIFY(!session->document().evaluation()->findSurface("plate")->frontal.has_value());
    QVERIFY(panel->findChild<QSpinBox*>("segmentsU"));

    // Undo twice: frontal, then the model as opened.
    session->undoStack()->undo();
    QTest::qWait(10);
    QCOMPARE(session->document().model().findSurface("plate")->mesh.type, MesherKind::Frontal);
    QCOMPARE(panel->findChild<QComboBox*>("mesherKind")->currentText(), QString("frontal"));
    session->undoStack()->undo();
    QTest::qWait(10);
    QCOMPARE(session->document().model().findSurface("plate")->segments, (std::array<int, 2>{4, 4}));
    QCOMPARE(faceCounts(session->document().evaluation()->findSurface("plate")->mesh).kept, std::size_t(32));

    // A trimmed surface cannot be structured: refused with the reader's message, the model
    // and the combo box as they were.
    m_window->setSelection(Selection::surface("holed"));
    QTest::qWait(10);
    const Model before = session->document().model();
    mesher = panel->findChild<QComboBox*>("mesherKind");
    QCOMPARE(mesher->currentText(), QString("frontal"));
    mesher->setCurrentIndex(mesher->findText("structured"));
    QTest::qWait(20);
    QVERIFY(session->document().model() == before);
    QCOMPARE(session->undoStack()->index(), 0);
    QVERIFY2(m_window->messagesPanel()->lastError().contains(
                 "surfaces.holed.trim: a trimmed surface is meshed by the frontal mesher"),
             qPrintable(m_window->messagesPanel()->lastError()));
    QCOMPARE(panel->findChild<QComboBox*>("mesherKind")->currentText(), QString("frontal"));
}

// The deck's point attractor is a handle: dragging it moves the attractor (one undo step) and
// re-meshes the deck. The metric edge-length colouring gives the frontal surfaces per-face values
// and the structured plate none.
void TestMainWindow::attractorHandleAndMetricLengthColouringOfAFrontalPlane() {
    openFrontalPlanes();
    DocumentSession* session = m_window->session();
    const auto handles = session->document().handles();
    const Handle* attractor = nullptr;
    for (const auto& h : handles)
        if (h.kind == HandleKind::AttractorPoint && h.name == "deck") attractor = &h;
    QVERIFY(attractor);
    QCOMPARE(attractor->position, Vec3(0.5, 0.5, 0));
    session->beginDrag(*attractor);
    session->dragTo(Vec3(0.3, 0.6, 0));
    session->dragTo(Vec3(0.25, 0.7, 0));
    session->endDrag();
    QCOMPARE(session->undoStack()->count(), 1);
    QCOMPARE(session->document().model().findSurface("deck")->mesh.size.points[0].point, Vec3(0.25, 0.7, 0));
    QVERIFY(!session->document().hasError());
    session->undoStack()->undo();
    QCOMPARE(session->document().model().findSurface("deck")->mesh.size.points[0].point, Vec3(0.5, 0.5, 0));

    auto* action = m_window->findChild<QAction*>(QString("colorMode%1").arg(int(ColorMode::MetricLength)));
    QVERIFY(action);
    action->trigger();
    QCOMPARE(m_window->viewport()->colorMode(), ColorMode::MetricLength);
    QTest::qWait(20);
    const RenderScene& scene = m_window->viewport()->scene();
    for (const auto& s : scene.surfaces) {
        if (s.name != "plate") {  // the frontal deck and holed plate
            QCOMPARE(s.faceMetricDeviations.size(), s.triangleCount());
            for (float d : s.faceMetricDeviations) QVERIFY(d >= 0.0f && std::isfinite(d));
        } else {
            QVERIFY(s.faceMetricDeviations.empty());
        }
    }
    const QImage frame = m_window->viewport()->grabFramebuffer();
    QVERIFY(!frame.isNull());
    // With SHELLFORGE_METRIC_PNG set, the frame is saved there (to look at it).
    if (const QString png = qEnvironmentVariable("SHELLFORGE_METRIC_PNG"); !png.isEmpty()) frame.save(png);
    // The plate is grey (no size field), the deck in the map's colours (never grey). A few
    // pixels round each centre, as mesh edges darken some.
    const double ratio = m_window->viewport()->devicePixelRatioF();
    const auto greyPixels = [&](const Vec3& centre) {
        int grey = 0;
        for (int k = 0; k < 9; ++k) {
            const QPoint p = widgetPoint(centre + Vec3(0.05 * (k % 3 - 1), 0.05 * (k / 3 - 1), 0)) * ratio;
            const QColor c = frame.pixelColor(p);
            grey += std::abs(c.red() - c.green()) < 10 && std::abs(c.green() - c.blue()) < 10;
        }
        return grey;
    };
    QCOMPARE(greyPixels(Vec3(2.5, 0.5, 0)), 9);
    QCOMPARE(greyPixels(Vec3(0.5, 0.5, 0)), 0);
}
