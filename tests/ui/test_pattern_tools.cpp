// Edit > Polar array... and Delete with dependents on the real main window (xvfb + Mesa
// llvmpipe): a cylinder arrayed four times about the work plane's normal through its dialog,
// undone and redone as one step; deleting the original lists what depends on it (the intersect,
// the support) and takes them with it; the saved file replays with shellforge-cli to the same
// surfaces.
#include <QAction>
#include <QApplication>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QProcess>
#include <QSpinBox>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QUndoStack>
#include <QtTest>
#include <cmath>

#include "main_window.h"
#include "ui_test_support.h"
#include "messages_panel.h"
#include "model_tree.h"
#include "viewport_widget.h"

using namespace shellforge;

class TestPatternTools : public QObject {
    Q_OBJECT

private slots:
    void initTestCase();
    void init();
    void cleanup();
    void polarArrayUndoDeleteWithDependentsAndReplay();
    void mirrorOfACoonsPatchCopiesItsCurves();

private:
    void showAndStartNew();
    int undoCount() const { return m_window->session()->undoStack()->count(); }
    QString lastMessage() const {
        const MessagesPanel* panel = m_window->messagesPanel();
        return panel->count() > 0 ? panel->text(panel->count() - 1) : QString();
    }

    MainWindow* m_window = nullptr;
    QTemporaryDir m_dir;
};

void TestPatternTools::initTestCase() {
    uitest::isolateSettings("ShellForgePatternTest");
    QVERIFY(m_dir.isValid());
}

void TestPatternTools::init() {
    m_window = new MainWindow;
    m_window->setInteractive(false);
}

void TestPatternTools::cleanup() {
    delete m_window;
    m_window = nullptr;
    QFile::remove(MainWindow::autosavePath());
}

void TestPatternTools::showAndStartNew() {
    const QString gl = uitest::showAndWaitForGl(*m_window);
    QVERIFY2(gl.isEmpty(), qPrintable(gl));
    m_window->newFile();
}

void TestPatternTools::polarArrayUndoDeleteWithDependentsAndReplay() {
    showAndStartNew();
    DocumentSession* session = m_window->session();
    // A column standing through a pontoon deck, intersected, with a support at its foot.
    SurfaceSpec column;
    column.name = "column";
    column.kind = SurfaceKind::Cylinder;
    column.center = {10, 0, -1};
    column.axis = {0, 0, 1};
    column.radius = 1.0;
    column.height = 4.0;
    column.segments = {24, 6};
    SurfaceSpec pontoon;
    pontoon.name = "pontoon";
    pontoon.kind = SurfaceKind::Plane;
    pontoon.origin = {-15, -15, 1};
    pontoon.u = {30, 0, 0};
    pontoon.v = {0, 30, 0};
    pontoon.segments = {30, 30};
    QVERIFY(session->edit("column", [&](EditableDocument& d) {
        d.addSurface(column);
        d.addSurface(pontoon);
        d.addOperation(IntersectSpec{{"column", "pontoon"}, std::nullopt, std::nullopt});
    }));
    SupportSpec support;
    support.surface = "column";
    support.near = {11, 0, -1};
    support.dofs = {true, true, true, true, true, true};
    QVERIFY(session->editAnalysis("support", [&](EditableDocument& d) { d.addSupport(support); }));
    QVERIFY2(!session->document().hasError(), session->document().error().c_str());
    const int stepsBefore = undoCount();

    // Edit > Polar array... on the selected column: the dialog comes prefilled from the work
    // plane (XY at 0: axis +z through the origin), 4 members over 360 degrees.
    m_window->setSelection(Selection::surface("column"));
    bool prefilled = false;
    m_window->setDialogRunner([&](QDialog& dialog) {
        auto box = [&](const char* name) { return dialog.findChild<QDoubleSpinBox*>(name); };
        prefilled = dialog.objectName() == "patternDialog" && box("patternAxisZ")->value() == 1.0 &&
                    box("patternPointX")->value() == 0.0 && box("patternAngle")->value() == 360.0 &&
                    dialog.findChild<QSpinBox*>("patternCount")->value() == 4 &&
                    dialog.findChild<QLineEdit*>("patternSurfaces")->text() == "column";
        return int(QDialog::Accepted);
    });
    m_window->findChild<QAction*>("actionPolarArray")->trigger();
    QVERIFY(prefilled);
    const Model& model = session->document().model();
    QCOMPARE(model.surfaces.size(), std::size_t(5));
    QCOMPARE(undoCount(), stepsBefore + 1);
    for (int k = 1; k < 4; ++k) {
        const SurfaceSpec* s = model.findSurface("column_" + std::to_string(k + 1));
        QVERIFY(s);
        const double angle = k * M_PI / 2;
        QVERIFY((s->center - Vec3(10 * std::cos(angle), 10 * std::sin(angle), -1)).norm() < 1e-9);
    }
    const Evaluation* ev = session->document().evaluation();
    QVERIFY(ev && !session->document().hasError());
    QCOMPARE(ev->surfaces.size(), std::size_t(5));
    QCOMPARE(ev->findSurface("column_3")->mesh.faceCount(), std::size_t(2 * 24 * 6));
    QTRY_COMPARE(m_window->viewport()->scene().surfaces.size(), std::size_t(5));

    // One undo step: undo takes the three copies away, redo brings them back.
    session->undoStack()->undo();
    QCOMPARE(session->document().model().surfaces.size(), std::size_t(2));
    session->undoStack()->redo();
    QCOMPARE(session->document().model().surfaces.size(), std::size_t(5));

    // Delete (the Del key's action) on the column: the dialog lists what goes with it.
    m_window->setSelection(Selection::surface("column"));
    QString listed;
    QStringList items;
    m_window->setDialogRunner([&](QDialog& dialog) {
        if (dialog.objectName() != "deleteDialog") return int(QDialog::Rejected);
        listed = dialog.findChild<QLabel*>("deleteText")->text();
        const auto* list = dialog.findChild<QListWidget*>("deleteDependents");
        for (int i = 0; list && i < list->count(); ++i) items << list->item(i)->text();
        return int(QDialog::Accepted);
    });
    QCOMPARE(m_window->findChild<QAction*>("actionDelete")->shortcut(),
             QKeySequence(QKeySequence::Delete));
    m_window->findChild<QAction*>("actionDelete")->trigger();
    QVERIFY2(listed.contains("Deleting column also deletes"), qPrintable(listed));
    QCOMPARE(items,
             (QStringList{"operations[0] intersect column/pontoon", "analysis.supports[0]"}));
    QVERIFY2(lastMessage().contains("Deleting column also deletes: operations[0] intersect "
                                    "column/pontoon, analysis.supports[0]"),
             qPrintable(lastMessage()));
    QCOMPARE(undoCount(), stepsBefore + 2);
    QVERIFY(!session->document().model().findSurface("column"));
    QVERIFY(session->document().model().operations.empty());
    QVERIFY(!session->document().model().analysis);
    QCOMPARE(session->document().model().surfaces.size(), std::size_t(4));
    // Cancel changes nothing.
    m_window->setSelection(Selection::surface("column_2"));
    m_window->setDialogRunner([](QDialog&) { return int(QDialog::Rejected); });
    m_window->findChild<QAction*>("actionDelete")->trigger();
    QCOMPARE(undoCount(), stepsBefore + 2);
    // Undo brings the column, its intersect and its support back at once.
    session->undoStack()->undo();
    QVERIFY(session->document().model().findSurface("column"));
    QCOMPARE(session->document().model().operations.size(), std::size_t(1));
    QVERIFY(session->document().model().analysis);
    session->undoStack()->redo();
    QVERIFY(!session->document().hasError());
    ev = session->document().evaluation();
    QVERIFY(ev);
    QCOMPARE(ev->surfaces.size(), std::size_t(4));

    // Saved and replayed by the CLI: exit 0, the same surfaces with the same vertex counts.
    const QString path = m_dir.filePath("columns.json");
    QVERIFY(m_window->saveFile(path));
    const QString out = m_dir.filePath("columns_out");
    QDir().mkpath(out);
    QProcess cli;
    cli.start(SHELLFORGE_BIN_DIR "/shellforge-cli", {"run", path, "--out", out, "--quiet"});
    QVERIFY(cli.waitForFinished(120000));
    QVERIFY2(cli.exitCode() == 0, cli.readAllStandardError().constData());
    QFile reportFile(out + "/report.json");
    QVERIFY(reportFile.open(QIODevice::ReadOnly));
    const QJsonObject surfaces =
        QJsonDocument::fromJson(reportFile.readAll()).object().value("surfaces").toObject();
    QCOMPARE(surfaces.size(), int(ev->surfaces.size()));
    for (const auto& s : ev->surfaces) {
        const QJsonObject r = surfaces.value(QString::fromStdString(s.name)).toObject();
        QCOMPARE(r.value("vertices").toInteger(-1), qint64(s.mesh.mesh().n_vertices()));
    }
    QCOMPARE(readModelFile(path.toStdString()), session->document().model());
}

// Mirror of a Coons patch about the work plane moved to z = 2: its four curves are copied
// with it (the copy names the copies), a curve deleted takes the patch with it.
void TestPatternTools::mirrorOfACoonsPatchCopiesItsCurves() {
    showAndStartNew();
    DocumentSession* session = m_window->session();
    auto line = [](const std::string& name, const Vec3& a, const Vec3& b) {
        CurveSpec c;
        c.name = name;
        c.points = {a, b};
        c.segments = 4;
        return c;
    };
    QVERIFY(session->edit("patch", [&](EditableDocument& d) {
        d.addCurve(line("bottom", {0, 0, 0}, {2, 0, 1}));
        d.addCurve(line("right", {2, 0, 1}, {2, 2, 1}));
        d.addCurve(line("top", {2, 2, 1}, {0, 2, 0}));
        d.addCurve(line("left", {0, 2, 0}, {0, 0, 0}));
        SurfaceSpec s;
        s.name = "patch";
        s.kind = SurfaceKind::Coons;
        s.boundary = {"bottom", "right", "top", "left"};
        d.addSurface(s);
    }));
    m_window->setSelection(Selection::surface("patch"));
    m_window->setDialogRunner([](QDialog& dialog) {
        dialog.findChild<QDoubleSpinBox*>("patternPointZ")->setValue(2.0);
        return int(QDialog::Accepted);
    });
    m_window->findChild<QAction*>("actionMirror")->trigger();
    const Model& model = session->document().model();
    QCOMPARE(model.curves.size(), std::size_t(8));
    const SurfaceSpec* mirrored = model.findSurface("patch_2");
    QVERIFY(mirrored);
    QCOMPARE(mirrored->boundary,
             (std::array<std::string, 4>{"bottom_2", "left_2", "top_2", "right_2"}));
    QVERIFY(model.findCurve("right_2")->points[0].isApprox(Vec3(2, 0, 3)));
    QVERIFY(!session->document().hasError());

    // Deleting the curve "left_2" lists the mirrored patch.
    m_window->setSelection(Selection::curve("left_2"));
    QString listed;
    m_window->setDialogRunner([&](QDialog& dialog) {
        listed = dialog.findChild<QLabel*>("deleteText")->text();
        return int(QDialog::Accepted);
    });
    m_window->findChild<QAction*>("actionDelete")->trigger();
    QVERIFY2(listed.contains("curve left_2"), qPrintable(listed));
    QVERIFY(!session->document().model().findSurface("patch_2"));
    QCOMPARE(session->document().model().curves.size(), std::size_t(7));
}

QTEST_MAIN(TestPatternTools)
#include "test_pattern_tools.moc"
