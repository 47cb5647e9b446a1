// The creation tools on the real main window (xvfb + Mesa llvmpipe): a model built from
// File > New with the tools only (work plane, curves by typed and clicked points, a Coons patch
// picked in shuffled order, a cylinder from its dialog) replays headless to the same meshes;
// refused creations say what the CLI says and change nothing.
#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLineEdit>
#include <QProcess>
#include <QSpinBox>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QUndoStack>
#include <QtTest>
#include <cmath>

#include <QLabel>
#include <QPushButton>

#include "creation_panel.h"
#include "geometry/format.h"
#include "main_window.h"
#include "messages_panel.h"
#include "primitive_dialog.h"
#include "ui_test_support.h"
#include "viewport_widget.h"

using namespace shellforge;

class TestCreationTools : public QObject {
    Q_OBJECT

private slots:
    void initTestCase();
    void init();
    void cleanup();
    void modelBuiltFromNewWithTheToolsReplaysHeadless();
    void refusedCreationsShowTheClisMessageAndChangeNothing();
    void escapeCancelsAndArcsBeziersAndNurbsAreMadeFromTheirPoints();
    void workPlaneThroughThreePointsAndPrimitivesPlacedOnIt();

private:
    void showAndStartNew();
    // Types a point into the panel's point box and presses Enter.
    void typePoint(const QString& text);
    QPoint widgetPoint(const Vec3& world) const;
    void clickAt(const Vec3& world);
    QString lastMessage() const;
    int undoCount() const { return m_window->session()->undoStack()->count(); }

    MainWindow* m_window = nullptr;
    QTemporaryDir m_dir;
};

void TestCreationTools::initTestCase() {
    uitest::isolateSettings("ShellForgeCreationTest");
    QVERIFY(m_dir.isValid());
}

void TestCreationTools::init() {
    m_window = new MainWindow;
    m_window->setInteractive(false);
}

void TestCreationTools::cleanup() {
    delete m_window;
    m_window = nullptr;
    QFile::remove(MainWindow::autosavePath());
}

void TestCreationTools::showAndStartNew() {
    const QString gl = uitest::showAndWaitForGl(*m_window);
    QVERIFY2(gl.isEmpty(), qPrintable(gl));
    ViewportWidget* viewport = m_window->viewport();
    m_window->newFile();
    // A top view of the work area the tests draw in (the empty model frames nothing).
    viewport->camera().setStandardView(StandardView::Top);
    viewport->camera().fit({-2.0, -2.0, -1.0}, {10.0, 6.0, 1.0});
    viewport->update();
    QTest::qWait(30);
}

void TestCreationTools::typePoint(const QString& text) { QVERIFY(uitest::typePoint(*m_window, text)); }

QPoint TestCreationTools::widgetPoint(const Vec3& world) const {
    return uitest::widgetPoint(*m_window->viewport(), world);
}

void TestCreationTools::clickAt(const Vec3& world) {
    QTest::mouseClick(m_window->viewport(), Qt::LeftButton, Qt::NoModifier, widgetPoint(world));
}

QString TestCreationTools::lastMessage() const { return uitest::lastMessage(*m_window); }

void TestCreationTools::modelBuiltFromNewWithTheToolsReplaysHeadless() {
    showAndStartNew();
    CreationPanel* panel = m_window->creationPanel();
    DocumentSession* session = m_window->session();
    // The work plane: XY at z = 0, a 0.5 grid.
    panel->findChild<QComboBox*>("workPlaneOrientation")
        ->setCurrentIndex(int(WorkPlaneOrientation::XY));
    panel->findChild<QDoubleSpinBox*>("workPlaneOffset")->setValue(0.0);
    panel->findChild<QDoubleSpinBox*>("gridSpacing")->setValue(0.5);
    auto* segments = panel->findChild<QSpinBox*>("creationSegments");
    auto* grading = panel->findChild<QDoubleSpinBox*>("creationGrading");

    // bottom: a line by typed points, 8 segments graded 2.
    m_window->setTool(Tool::Line);
    segments->setValue(8);
    grading->setValue(2.0);
    typePoint("0, 0, 0");
    QCOMPARE(panel->points().size(), std::size_t(1));
    typePoint("4 0 0");
    QCOMPARE(session->document().model().curves.size(), std::size_t(1));
    grading->setValue(1.0);
    // right: a line by clicks; the first snaps to the end of line1, the second to the grid
    // (clicked a little off the node (4, 3)).
    segments->setValue(6);
    clickAt({4.02, 0.03, 0.0});
    clickAt({4.1, 2.9, 0.0});
    QCOMPARE(session->document().model().curves.size(), std::size_t(2));
    const CurveSpec& right = session->document().model().curves[1];
    QVERIFY2(right.points[0].isApprox(Vec3(4, 0, 0)) && right.points[1].isApprox(Vec3(4, 3, 0)),
             qPrintable(QString("right runs (%1, %2) -> (%3, %4)")
                            .arg(right.points[0].x())
                            .arg(right.points[0].y())
                            .arg(right.points[1].x())
                            .arg(right.points[1].y())));
    // top: a polyline of three typed points, 8 segments, finished with an empty Enter.
    m_window->setTool(Tool::Polyline);
    segments->setValue(8);
    typePoint("4, 3, 0");
    typePoint("2, 3.5, 0");
    typePoint("0, 3, 0");
    typePoint("");
    // left: a spline, 6 segments, from (0,0,0) up to (0,3,0) (the same direction as top's
    // end: the patch must find the orientation itself), the last point by a double-click
    // snapping to the polyline's end.
    m_window->setTool(Tool::Spline);
    segments->setValue(6);
    typePoint("0, 0, 0");
    typePoint("-0.5, 1.5, 0");
    QTest::mouseDClick(m_window->viewport(), Qt::LeftButton, Qt::NoModifier,
                       widgetPoint({0.01, 3.02, 0.0}));
    const Model& model = session->document().model();
    QCOMPARE(model.curves.size(), std::size_t(4));
    QCOMPARE(model.curves[3].kind, CurveKind::Spline);
    QCOMPARE(model.curves[3].points.size(), std::size_t(3));
    QVERIFY(model.curves[3].points[2].isApprox(Vec3(0, 3, 0)));
    QCOMPARE(undoCount(), 4);
    QVERIFY2(!session->document().hasError(), session->document().error().c_str());

    // The Coons patch: the four curves picked at their middles in shuffled order.
    m_window->setTool(Tool::Coons);
    const Evaluation* ev = session->document().evaluation();
    QVERIFY(ev);
    auto middle = [&](const std::string& name) {
        for (const auto& [n, c] : ev->curves)
            if (n == name) return c->point(0.5);
        return Vec3(Vec3::Zero());
    };
    const std::vector<std::string> shuffled = {model.curves[2].name, model.curves[0].name,
                                               model.curves[3].name, model.curves[1].name};
    std::vector<Vec3> middles;
    for (const auto& name : shuffled) middles.push_back(middle(name));
    for (std::size_t i = 0; i < 3; ++i) {
        clickAt(middles[i]);
        QCOMPARE(panel->pickedCurves().size(), i + 1);
        QCOMPARE(panel->pickedCurves().back(), shuffled[i]);
    }
    clickAt(middles[3]);
    QCOMPARE(session->document().model().surfaces.size(), std::size_t(1));
    const SurfaceSpec& patch = session->document().model().surfaces[0];
    QCOMPARE(patch.kind, SurfaceKind::Coons);
    QCOMPARE(patch.boundary[0], shuffled[0]);
    QCOMPARE(undoCount(), 5);

    // A cylinder from its dialog: prefilled from the work plane (axis +z) and the last point
    // (the double-clicked (0, 3, 0)); the test types the centre and sizes.
    m_window->setDialogRunner([](QDialog& dialog) {
        auto box = [&](const char* name) { return dialog.findChild<QDoubleSpinBox*>(name); };
        if (!box("primitiveAxisZ") || box("primitiveAxisZ")->value() != 1.0)
            return int(QDialog::Rejected);
        if (box("primitiveCenterY")->value() != 3.0) return int(QDialog::Rejected);
        box("primitiveCenterX")->setValue(8.0);
        box("primitiveCenterY")->setValue(1.5);
        box("primitiveCenterZ")->setValue(-1.0);
        box("primitiveRadius")->setValue(1.0);
        box("primitiveHeight")->setValue(2.0);
        dialog.findChild<QSpinBox*>("primitiveSegmentsU")->setValue(24);
        dialog.findChild<QSpinBox*>("primitiveSegmentsV")->setValue(6);
        return int(QDialog::Accepted);
    });
    m_window->setTool(Tool::Select);
    QVERIFY(m_window->addPrimitive(SurfaceKind::Cylinder));
    QCOMPARE(session->document().model().surfaces.size(), std::size_t(2));
    QCOMPARE(undoCount(), 6);
    QVERIFY2(!session->document().hasError(), session->document().error().c_str());

    // What the GUI shows: per surface its vertices.
    ev = session->document().evaluation();
    QVERIFY(ev);
    QCOMPARE(ev->surfaces.size(), std::size_t(2));
    QCOMPARE(ev->surfaces[0].mesh.mesh().n_vertices(), std::size_t(9 * 7));   // (8 + 1) x (6 + 1)
    QCOMPARE(ev->surfaces[1].mesh.mesh().n_vertices(), std::size_t(24 * 7));  // periodic around
    QTRY_COMPARE(m_window->viewport()->scene().surfaces.size(), std::size_t(2));

    // Saved and replayed by the CLI: exit 0 and the same vertices per surface.
    const QString path = m_dir.filePath("created.json");
    QVERIFY(m_window->saveFile(path));
    const QString out = m_dir.filePath("created_out");
    QDir().mkpath(out);
    QProcess cli;
    cli.start(SHELLFORGE_BIN_DIR "/shellforge-cli", {"run", path, "--out", out, "--quiet"});
    QVERIFY(cli.waitForFinished(120000));
    QVERIFY2(cli.exitCode() == 0, cli.readAllStandardError().constData());
    QFile reportFile(out + "/report.json");
    QVERIFY(reportFile.open(QIODevice::ReadOnly));
    const QJsonObject surfaces =
        QJsonDocument::fromJson(reportFile.readAll()).object().value("surfaces").toObject();
    QCOMPARE(surfaces.size(), 2);
    for (const auto& s : ev->surfaces) {
        const QJsonObject r = surfaces.value(QString::fromStdString(s.name)).toObject();
        QCOMPARE(r.value("vertices").toInteger(-1), qint64(s.mesh.mesh().n_vertices()));
    }
    // And the file is the model: read back, it equals the document's.
    QCOMPARE(readModelFile(path.toStdString()).curves, session->document().model().curves);
    // With SHELLFORGE_CREATION_PNG set: the window with the line tool's grid, as a picture
    // (README's screenshot).
    if (qEnvironmentVariableIsSet("SHELLFORGE_CREATION_PNG")) {
        m_window->setTool(Tool::Line);
        QVERIFY(m_window->renderScreenshot(StandardView::Iso)
                    .save(qEnvironmentVariable("SHELLFORGE_CREATION_PNG")));
    }
}

void TestCreationTools::refusedCreationsShowTheClisMessageAndChangeNothing() {
    showAndStartNew();
    DocumentSession* session = m_window->session();
    // A line of two equal points: evaluation's message for such a curve in a file.
    m_window->setTool(Tool::Line);
    typePoint("1, 1, 1");
    typePoint("1, 1, 1");
    QVERIFY2(lastMessage().contains(": curves.line1: "), qPrintable(lastMessage()));
    Model bad;
    CurveSpec line;
    line.name = "line1";
    line.points = {Vec3(1, 1, 1), Vec3(1, 1, 1)};
    line.segments = 8;
    bad.curves.push_back(line);
    EvaluateOptions options;
    options.fileName = session->document().options().fileName;
    QString cliMessage;
    try {
        evaluateModel(bad, options);
    } catch (const ModelError& e) {
        cliMessage = e.what();
    }
    QVERIFY(!cliMessage.isEmpty());
    QVERIFY2(lastMessage().contains(cliMessage), qPrintable(lastMessage() + " / " + cliMessage));
    QCOMPARE(session->document().model().curves.size(), std::size_t(0));
    QCOMPARE(undoCount(), 0);
    QVERIFY(m_window->creationPanel()->points().empty());

    // Four lines that do not close (the last stops short): the Coons patch is refused.
    for (const auto& [a, b] : std::vector<std::pair<QString, QString>>{
             {"0,0,0", "4,0,0"}, {"4,0,0", "4,3,0"}, {"4,3,0", "0,3,0"}, {"0,3,0", "0,0.5,0"}}) {
        typePoint(a);
        typePoint(b);
    }
    QCOMPARE(session->document().model().curves.size(), std::size_t(4));
    QCOMPARE(undoCount(), 4);
    const Model before = session->document().model();
    m_window->setTool(Tool::Coons);
    for (const char* name : {"line3", "line1", "line4", "line2"}) typePoint(name);
    QVERIFY2(lastMessage().contains("surfaces.patch1.boundary: the curves do not close a loop"),
             qPrintable(lastMessage()));
    QVERIFY2(lastMessage().contains("0.5"), qPrintable(lastMessage()));
    QCOMPARE(session->document().model(), before);
    QCOMPARE(undoCount(), 4);

    // Opposite sides of different segment counts: both curves and counts named.
    m_window->setTool(Tool::Line);
    m_window->creationPanel()->findChild<QSpinBox*>("creationSegments")->setValue(5);
    typePoint("0,3,0");
    typePoint("0,0,0");  // line5, 5 segments, opposite line2 (8)
    QCOMPARE(undoCount(), 5);
    const Model closed = session->document().model();
    m_window->setTool(Tool::Coons);
    for (const char* name : {"line1", "line2", "line3", "line5"}) typePoint(name);
    QVERIFY2(lastMessage().contains("\"line2\" (8 segments)") &&
                 lastMessage().contains("\"line5\" (5 segments)"),
             qPrintable(lastMessage()));
    QCOMPARE(session->document().model(), closed);
    QCOMPARE(undoCount(), 5);

    // A primitive the reader refuses (radius 0): its message, nothing added.
    m_window->setDialogRunner([](QDialog& dialog) {
        dialog.findChild<QDoubleSpinBox*>("primitiveRadius")->setValue(0.0);
        return int(QDialog::Accepted);
    });
    QVERIFY(!m_window->addPrimitive(SurfaceKind::Sphere));
    QVERIFY2(lastMessage().contains("surfaces.sphere1.radius: must be > 0"),
             qPrintable(lastMessage()));
    QCOMPARE(session->document().model(), closed);
    QCOMPARE(undoCount(), 5);
}

void TestCreationTools::escapeCancelsAndArcsBeziersAndNurbsAreMadeFromTheirPoints() {
    showAndStartNew();
    DocumentSession* session = m_window->session();
    m_window->setTool(Tool::Polyline);
    typePoint("0,0,0");
    typePoint("1,0,0");
    QCOMPARE(m_window->creationPanel()->points().size(), std::size_t(2));
    QVERIFY(!m_window->viewport()->guides().empty());
    m_window->viewport()->setFocus();
    QTest::keyClick(m_window->viewport(), Qt::Key_Escape);
    QVERIFY(m_window->creationPanel()->points().empty());
    QCOMPARE(undoCount(), 0);
    // Arc by centre, start and end (the end only gives the direction): a quarter circle.
    m_window->setTool(Tool::Arc);
    typePoint("0,0,0");
    typePoint("2,0,0");
    typePoint("0,5,0");
    QCOMPARE(session->document().model().curves.size(), std::size_t(1));
    const CurveSpec& arc = session->document().model().curves[0];
    QVERIFY(arc.end.isApprox(Vec3(0, 2, 0)));
    QCOMPARE(*arc.sweepDeg, 90.0);
    // Through three points: a half circle from (2,0,0) through (0,2,0) to (-2,0,0).
    m_window->setTool(Tool::ArcThreePoints);
    typePoint("2,0,0");
    typePoint("0,2,0");
    typePoint("-2,0,0");
    QCOMPARE(session->document().model().curves.size(), std::size_t(2));
    QVERIFY(std::abs(*session->document().model().curves[1].sweepDeg - 180.0) < 1e-9);
    // Three points on a line: refused, nothing added.
    typePoint("0,0,0");
    typePoint("1,1,0");
    typePoint("2,2,0");
    QVERIFY2(lastMessage().contains("lie on one line"), qPrintable(lastMessage()));
    QCOMPARE(session->document().model().curves.size(), std::size_t(2));
    QCOMPARE(undoCount(), 2);
    // Bezier and NURBS by control points (the NURBS of degree 3, clamped uniform knots): the
    // curves start and end at their end control points.
    m_window->setTool(Tool::Bezier);
    for (const char* p : {"0,0,1", "1,2,1", "3,2,1", "4,0,1"}) typePoint(p);
    QVERIFY(!m_window->viewport()->guides().empty());
    typePoint("");
    m_window->setTool(Tool::Nurbs);
    m_window->creationPanel()->findChild<QSpinBox*>("creationDegree")->setValue(3);
    for (const char* p : {"0,0,2", "1,1,2", "2,-1,2", "3,1,2", "4,0,2"}) typePoint(p);
    m_window->creationPanel()->finish();
    const Model& model = session->document().model();
    QCOMPARE(model.curves.size(), std::size_t(4));
    QCOMPARE(model.curves[2].kind, CurveKind::Bezier);
    QCOMPARE(model.curves[2].control.size(), std::size_t(4));
    QCOMPARE(model.curves[3].kind, CurveKind::Nurbs);
    QCOMPARE(model.curves[3].degree, 3);
    QCOMPARE(model.curves[3].knots.size(), std::size_t(5 + 3 + 1));
    const Evaluation* ev = session->document().evaluation();
    QVERIFY(ev && ev->curves.size() == 4);
    QVERIFY(ev->curves[3].second->point(1.0).isApprox(Vec3(4, 0, 2)));
    QCOMPARE(undoCount(), 4);
    // Undo takes the last curve away as one step.
    session->undoStack()->undo();
    QCOMPARE(session->document().model().curves.size(), std::size_t(3));
}

// The work plane through three points (refused on one line, the plane as it was), then
// primitives placed on it by typed points and clicks: the dialog shows the placed values, one
// undo step each, Escape drops a placement, a radius 0 is refused with the reader's message.
void TestCreationTools::workPlaneThroughThreePointsAndPrimitivesPlacedOnIt() {
    showAndStartNew();
    DocumentSession* session = m_window->session();
    CreationPanel* panel = m_window->creationPanel();
    const Model& model = session->document().model();
    QTest::mouseClick(panel->findChild<QPushButton*>("workPlaneThreePoints"), Qt::LeftButton);
    QCOMPARE(panel->kind(), CreationKind::WorkPlanePoints);
    typePoint("0, 0, 0");
    typePoint("1, 0, 0");
    typePoint("3, 0, 0");
    QVERIFY2(lastMessage().contains("lie on one line") && lastMessage().contains("(3, 0, 0)") &&
                 lastMessage().contains("the work plane is as it was"),
             qPrintable(lastMessage()));
    QVERIFY(!panel->workPlane().frame);
    // A plane tilted 45 degrees about x through (0, 0, 1): u = +x, normal (0, -1, 1)/sqrt 2.
    typePoint("0, 0, 1");
    typePoint("2, 0, 1");
    typePoint("0, 1, 2");
    const WorkPlane plane = panel->workPlane();
    QVERIFY(plane.frame);
    QVERIFY(plane.origin().isApprox(Vec3(0, 0, 1)));
    QVERIFY(plane.u().isApprox(Vec3::UnitX()));
    QVERIFY(plane.normal().isApprox(Vec3(0, -1, 1).normalized()));
    QVERIFY(panel->findChild<QLabel*>("workPlaneFrame")->text().contains("Through 3 points"));
    QCOMPARE(undoCount(), 0);  // the work plane is no model entry

    // A sphere on it: centre and a point typed; the dialog holds the values; one undo step.
    QString seen;
    m_window->setDialogRunner([&](QDialog& dialog) {
        auto box = [&](const char* name) { return dialog.findChild<QDoubleSpinBox*>(name); };
        seen = QString("%1 %2").arg(box("primitiveRadius")->value()).arg(box("primitiveAxisZ")->value(), 0, 'f', 4);
        return int(QDialog::Accepted);
    });
    panel->startPlacement(SurfaceKind::Sphere);
    typePoint("1, 0, 1");
    QVERIFY(panel->placementPreview());
    QVERIFY(!m_window->viewport()->guides().empty());
    typePoint("1, 0, 3");
    QCOMPARE(seen, QString("2 0.7071"));
    QCOMPARE(model.surfaces.size(), std::size_t(1));
    QCOMPARE(model.surfaces[0].kind, SurfaceKind::Sphere);
    QCOMPARE(undoCount(), 1);
    QCOMPARE(m_window->selection().name, model.surfaces[0].name);
    QVERIFY(!m_window->viewport()->handles().empty());

    // Escape drops a placement: nothing added.
    panel->setWorkPlane(WorkPlane{});
    panel->startPlacement(SurfaceKind::Plane);
    clickAt({7.0, 4.0, 0.0});
    QCOMPARE(panel->placedPoints().size(), std::size_t(1));
    m_window->viewport()->setFocus();
    QTest::keyClick(m_window->viewport(), Qt::Key_Escape);
    QVERIFY(panel->placedPoints().empty());
    QCOMPARE(model.surfaces.size(), std::size_t(1));
    // A plane by two clicked corners on the XY grid (away from the sphere, whose mesh vertices a
    // click would snap to), (9, 5) then (6, 3): origin at the lower one.
    m_window->setDialogRunner(nullptr);
    panel->startPlacement(SurfaceKind::Plane);
    clickAt({9.02, 4.97, 0.0});
    clickAt({5.98, 3.03, 0.0});
    QCOMPARE(model.surfaces.size(), std::size_t(2));
    QVERIFY2(model.surfaces[1].origin.isApprox(Vec3(6, 3, 0)), formatPoint(model.surfaces[1].origin).c_str());
    QVERIFY(model.surfaces[1].u.isApprox(Vec3(3, 0, 0)));
    QVERIFY(model.surfaces[1].v.isApprox(Vec3(0, 2, 0)));
    QCOMPARE(undoCount(), 2);
    // A cylinder whose rim is its centre: radius 0, the reader's message, nothing added.
    panel->startPlacement(SurfaceKind::Cylinder);
    typePoint("5, 5, 0");
    typePoint("5, 5, 0");
    typePoint("5, 5, 2");
    QVERIFY2(lastMessage().contains("surfaces.cylinder1.radius: must be > 0"),
             qPrintable(lastMessage()));
    QCOMPARE(model.surfaces.size(), std::size_t(2));
    QCOMPARE(undoCount(), 2);
    // A torus finished by Enter after its centre and major radius: minor radius a quarter.
    panel->startPlacement(SurfaceKind::Torus);
    typePoint("0, 0, 0");
    typePoint("4, 0, 0");
    typePoint("");
    QCOMPARE(model.surfaces.size(), std::size_t(3));
    QCOMPARE(model.surfaces[2].majorRadius, 4.0);
    QCOMPARE(model.surfaces[2].minorRadius, 1.0);
    QCOMPARE(undoCount(), 3);
}

QTEST_MAIN(TestCreationTools)
#include "test_creation_tools.moc"
