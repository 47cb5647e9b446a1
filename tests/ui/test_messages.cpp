// Messages that frame their place, refusals a user can act on, and the small window items of
// issue 12 (Properties after Set attributes, a toolbar that fits, Fit all with curves only, a
// recovery file kept while its bar is unanswered). The real main window on xvfb.
#include <QApplication>
#include <QDir>
#include <QFile>
#include <QListWidget>
#include <QMenu>
#include <QProcess>
#include <QSettings>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QToolBar>
#include <QToolButton>
#include <QUndoStack>
#include <QtTest>
#include <cmath>

#include "main_window.h"
#include "ui_test_support.h"
#include "messages_panel.h"
#include "model/message_place.h"
#include "properties_panel.h"
#include "viewport_widget.h"

using namespace shellforge;

namespace {

// A pin through a plate of 2 triangles: the intersection warns that the plate is too coarse
// there, with the point of the sliver.
// A pin 1e-4 from the plate's edge: the band on the plate is a sliver however the edge is
// split (warned, with its place).
const char* kPinModel = R"({"shellforge": 1, "name": "pin", "surfaces": {
  "plate": {"type": "plane", "origin": [-2,-2,0], "u": [4,0,0], "v": [0,4,0], "segments": [1, 1]},
  "pin": {"type": "cylinder", "center": [1.7999,-1,-1], "axis": [0,0,1], "radius": 0.2, "height": 2,
          "segments": [32, 48]}},
  "operations": [{"op": "intersect", "surfaces": ["plate", "pin"]}]})";

QString examplePath(const char* name) {
    return QString(SHELLFORGE_SOURCE_DIR "/resources/examples/%1.json").arg(name);
}

Vec3 pivotOf(const ViewportWidget* viewport) {
    const glm::dvec3 p = viewport->camera().pivot();
    return Vec3(p.x, p.y, p.z);
}

// Clicks row `row` of the Messages panel as a user would.
void clickMessage(MessagesPanel* panel, int row) {
    QListWidget* list = panel->list();
    QListWidgetItem* item = list->item(row);
    list->scrollToItem(item);
    QTest::mouseClick(list->viewport(), Qt::LeftButton, Qt::NoModifier, list->visualItemRect(item).center());
}

}  // namespace

class TestMessages : public QObject {
    Q_OBJECT

private slots:
    void initTestCase();
    void init();
    void cleanup();
    void aWarningOfTheReportIsListedAndAClickFramesItsPoint();
    void anErrorNearAPointFramesThatPoint();
    void aRefusedIntersectLeavesTheModelAndSaysWhatToDo();
    void failedOperationsOfEveryKindAreNotLeftInTheModel();
    void propertiesShowTheRegionJustGivenAttributes();
    void theMainToolbarFitsAt1280PixelsWide();
    void fitAllFramesAModelOfCurvesOnly();
    void closingWithTheRecoveryBarUnansweredKeepsTheRecoveryFile();

private:
    void showAndWaitForGl();
    QString writeFile(const QString& name, const char* text);
    QPoint widgetPoint(const Vec3& world) const;

    MainWindow* m_window = nullptr;
    QTemporaryDir m_dir;
};

void TestMessages::initTestCase() {
    uitest::isolateSettings("ShellForgeMessagesTest");
    QVERIFY(m_dir.isValid());
}

void TestMessages::init() {
    m_window = new MainWindow;
    m_window->setInteractive(false);
}

void TestMessages::cleanup() {
    delete m_window;
    m_window = nullptr;
    QFile::remove(MainWindow::autosavePath());
}

void TestMessages::showAndWaitForGl() {
    const QString gl = uitest::showAndWaitForGl(*m_window);
    QVERIFY2(gl.isEmpty(), qPrintable(gl));
}

QString TestMessages::writeFile(const QString& name, const char* text) {
    const QString path = m_dir.filePath(name);
    QFile f(path);
    if (f.open(QIODevice::WriteOnly)) f.write(text);
    return path;
}

QPoint TestMessages::widgetPoint(const Vec3& world) const { return uitest::widgetPoint(*m_window->viewport(), world); }

// Every warning the core gives for the evaluation is a row of the panel (the CLI's text after
// the file name); a click on one moves the camera's target onto the warning's point and zooms
// in to a few local edges.
void TestMessages::aWarningOfTheReportIsListedAndAClickFramesItsPoint() {
    showAndWaitForGl();
    const QString path = writeFile("pin.json", kPinModel);
    QVERIFY(m_window->openFile(path));
    QTest::qWait(50);
    const EditableDocument& doc = m_window->session()->document();
    const std::vector<LocatedWarning> warnings = locatedOperationWarnings(doc.model(), *doc.evaluation());
    QVERIFY(!warnings.empty());
    MessagesPanel* panel = m_window->messagesPanel();
    int row = -1;
    for (const LocatedWarning& w : warnings) {
        const QString text = "pin.json: " + QString::fromStdString(w.text);
        int found = -1;
        for (int i = 0; i < panel->count(); ++i)
            if (panel->text(i) == text) found = i;
        QVERIFY2(found >= 0, qPrintable("not in Messages: " + text));
        if (w.place.point && row < 0) row = found;
    }
    QVERIFY(row >= 0);
    const Vec3 point = *warnings[0].place.point;
    m_window->viewport()->fitAll();
    const double fitDistance = m_window->viewport()->camera().distance();
    QVERIFY((pivotOf(m_window->viewport()) - point).norm() > 0.1);
    clickMessage(panel, row);
    QTRY_VERIFY((pivotOf(m_window->viewport()) - point).norm() < 1e-6);
    QVERIFY2(m_window->viewport()->camera().distance() < fitDistance,
             qPrintable(QString("%1 >= %2").arg(m_window->viewport()->camera().distance()).arg(fitDistance)));
    // The point is in the middle of the view.
    const QPoint centre = widgetPoint(point);
    QVERIFY(std::abs(centre.x() - m_window->viewport()->width() / 2) <= 2);
    QVERIFY(std::abs(centre.y() - m_window->viewport()->height() / 2) <= 2);
}

// An error's "near (x, y, z)" frames too (errors are strings: the place is read from the text).
void TestMessages::anErrorNearAPointFramesThatPoint() {
    showAndWaitForGl();
    QVERIFY(m_window->openFile(writeFile("pin.json", kPinModel)));
    QTest::qWait(50);
    m_window->viewport()->fitAll();
    m_window->session()->report(MessageLevel::Error,
                                "pin.json: operations[0]: surface \"plate\" (intersected with \"pin\"): the re-meshed "
                                "band folds over near (1.5, 0.5, 0)");
    MessagesPanel* panel = m_window->messagesPanel();
    clickMessage(panel, panel->count() - 1);
    QTRY_VERIFY((pivotOf(m_window->viewport()) - Vec3(1.5, 0.5, 0)).norm() < 1e-9);
    // A message that names only a surface frames the surface.
    m_window->session()->report(MessageLevel::Warning, "surface \"pin\" is coarse");
    clickMessage(panel, panel->count() - 1);
    QTRY_VERIFY((pivotOf(m_window->viewport()) - Vec3(1.7999, -1, 0)).norm() < 1e-6);
}

// The column through the north deck of the deck plates (added with the Intersect tool, two
// clicks): the CLI refuses the same model; the GUI shows the CLI's message, which names the
// surface and says what to change, and leaves the model as it was. A click frames its point.
void TestMessages::aRefusedIntersectLeavesTheModelAndSaysWhatToDo() {
    showAndWaitForGl();
    QVERIFY(m_window->openFile(examplePath("deck_plates")));
    QTRY_COMPARE(m_window->viewport()->scene().surfaces.size(), std::size_t(7));
    m_window->viewport()->setStandardView(StandardView::Iso);
    QTest::qWait(50);
    DocumentSession* session = m_window->session();
    const Model before = session->document().model();
    m_window->setTool(Tool::Intersect);
    const Vec3 onColumn(30 + 7 * std::cos(-0.8), 30 + 7 * std::sin(-0.8), 0);
    QTest::mouseClick(m_window->viewport(), Qt::LeftButton, Qt::NoModifier, widgetPoint(onColumn));
    QTest::mouseClick(m_window->viewport(), Qt::LeftButton, Qt::NoModifier, widgetPoint(Vec3(8, 28, 12)));
    QVERIFY(session->document().model() == before);
    QCOMPARE(session->undoStack()->count(), 0);
    QVERIFY(!session->document().hasError());
    const QString error = m_window->messagesPanel()->lastError();

    // The same model with the operation, through the CLI.
    Model refused = before;
    refused.operations.push_back(IntersectSpec{{"column", "deck_north"}, std::nullopt, std::nullopt});
    refused.exports.clear();
    const QString path = m_dir.filePath("deck_plates_intersected.json");
    {
        QFile f(path);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write(QByteArray::fromStdString(writeModelJson(refused)));
    }
    QProcess cli;
    cli.start(SHELLFORGE_BIN_DIR "/shellforge-cli", {"run", path, "--out", m_dir.filePath("refused_out"), "--quiet"});
    QVERIFY(cli.waitForFinished(120000));
    QCOMPARE(cli.exitCode(), 1);
    const QString cliError = QString::fromUtf8(cli.readAllStandardError()).trimmed();
    const QString prefix = "error: " + path + ": ";
    QVERIFY2(cliError.startsWith(prefix), qPrintable(cliError));
    const QString reason = cliError.mid(prefix.size());  // "operations[7]: surface ..."
    QVERIFY2(error.contains(reason), qPrintable(error + "\n  vs CLI\n" + reason));
    // Actionable, in model terms: the surface, where, what to change; no internal ids.
    QVERIFY2(reason.contains("surface \"column\"") && reason.contains("near (") && reason.contains("use more segments on surface"),
             qPrintable(reason));
    for (const char* internal : {"constraint ", "boundary edge ", "point 1", "point 2", "point 3", "point 4"})
        QVERIFY2(!reason.contains(internal), qPrintable(reason));
    // Clicking the error frames its point.
    const MessagePlace place = placeOfMessage(error.toStdString(), before);
    QVERIFY(place.point.has_value());
    MessagesPanel* panel = m_window->messagesPanel();
    int row = -1;
    for (int i = 0; i < panel->count(); ++i)
        if (panel->text(i) == error) row = i;
    QVERIFY(row >= 0);
    clickMessage(panel, row);
    QTRY_VERIFY((pivotOf(m_window->viewport()) - *place.point).norm() < 1e-6);
}

// An operation of each kind that cannot run, added as the GUI's tools add them (the session's
// editIfItEvaluates): refused, the model and the undo stack as they were.
void TestMessages::failedOperationsOfEveryKindAreNotLeftInTheModel() {
    showAndWaitForGl();
    QVERIFY(m_window->openFile(examplePath("deck_plates")));
    DocumentSession* session = m_window->session();
    const Model before = session->document().model();
    SetAttributesSpec attributes;
    attributes.surface = "deck_south";
    attributes.near = Vec3(10, 10, 12);
    attributes.attributes.material = "no_such_steel";
    ExtrudeSpec extrude;
    extrude.surface = "deck_south";
    extrude.base = {Vec3(10, 10, 40), Vec3(12, 10, 40), Vec3(11, 12, 40)};  // far above the deck
    extrude.profilePoints = {Vec3(10, 10, 40), Vec3(11, 11, 42), Vec3(12, 10, 40)};
    const std::vector<std::pair<QString, OperationSpec>> refused = {
        {"intersect", IntersectSpec{{"column", "deck_north"}, std::nullopt, std::nullopt}},
        {"remove_region", RemoveRegionSpec{"no_such_surface", Vec3(0, 0, 0)}},
        {"set_attributes", attributes},
        {"extrude", extrude},
    };
    for (const auto& [kind, op] : refused) {
        const int messages = m_window->messagesPanel()->count();
        QVERIFY2(!session->editIfItEvaluates(kind, [&](EditableDocument& d) { d.addOperation(op); }), qPrintable(kind));
        QVERIFY2(session->document().model() == before, qPrintable(kind));
        QCOMPARE(session->undoStack()->count(), 0);
        QVERIFY(!session->document().hasError());
        QVERIFY(m_window->messagesPanel()->count() > messages);
        QVERIFY2(m_window->messagesPanel()->lastError().startsWith(kind + ": "), qPrintable(m_window->messagesPanel()->lastError()));
    }
    // The set_attributes refusal says what to do.
    QVERIFY(!session->editIfItEvaluates("again", [&](EditableDocument& d) { d.addOperation(attributes); }));
    QVERIFY2(m_window->messagesPanel()->lastError().contains("define it"), qPrintable(m_window->messagesPanel()->lastError()));
}

void TestMessages::propertiesShowTheRegionJustGivenAttributes() {
    showAndWaitForGl();
    QVERIFY(m_window->openFile(examplePath("deck_plates")));
    QTRY_COMPARE(m_window->viewport()->scene().surfaces.size(), std::size_t(7));
    m_window->viewport()->setStandardView(StandardView::Top);
    QTest::qWait(50);
    // Another region selected before the tool is used.
    m_window->setSelection(Selection::regionOf("column", 0));
    m_window->setAttributesPrompt([](const QString&, const RegionAttributes&) {
        RegionAttributes a;
        a.thickness = 0.04;
        return std::optional<RegionAttributes>(a);
    });
    m_window->setTool(Tool::SetAttributes);
    QTest::mouseClick(m_window->viewport(), Qt::LeftButton, Qt::NoModifier, widgetPoint(Vec3(12, 8, 12)));
    QVERIFY(!m_window->session()->document().hasError());
    QVERIFY(m_window->selection() == Selection::regionOf("deck_south", 0));
    QVERIFY(m_window->propertiesPanel()->selection() == Selection::regionOf("deck_south", 0));
}

// At 1280 px every action of the main toolbar is on it: no extension (>>) button. The grab is
// saved to SHELLFORGE_TOOLBAR_PNG when set, to look at.
void TestMessages::theMainToolbarFitsAt1280PixelsWide() {
    m_window->resize(1280, 1024);
    showAndWaitForGl();
    m_window->resize(1280, 1024);
    QTest::qWait(100);
    QVERIFY(m_window->width() <= 1280);
    if (qEnvironmentVariableIsSet("SHELLFORGE_TOOLBAR_PNG")) m_window->grab().save(qEnvironmentVariable("SHELLFORGE_TOOLBAR_PNG"));
    const QList<QToolBar*> bars = m_window->findChildren<QToolBar*>();
    QVERIFY(!bars.isEmpty());
    for (QToolBar* bar : bars) {
        if (!bar->isVisible()) continue;
        const auto* extension = bar->findChild<QToolButton*>("qt_toolbar_ext_button");
        QVERIFY2(!extension || !extension->isVisible(), qPrintable(bar->objectName() + " overflows"));
        for (QAction* action : bar->actions()) {
            if (action->isSeparator() || !action->isVisible()) continue;
            QWidget* button = bar->widgetForAction(action);
            QVERIFY2(button && button->isVisible(), qPrintable(action->text() + " is not shown"));
        }
    }
    // Every tool is reachable from the main toolbar: a button, or a drop-down button's menu.
    QToolBar* main = m_window->findChild<QToolBar*>("mainToolBar");
    QVERIFY(main);
    QSet<QAction*> reachable;
    for (QAction* action : main->actions()) reachable.insert(action);
    for (QToolButton* button : main->findChildren<QToolButton*>())
        if (button->menu())
            for (QAction* action : button->menu()->actions()) reachable.insert(action);
    int tools = 0;
    for (QAction* action : m_window->findChildren<QAction*>())
        if (action->objectName().startsWith("tool")) {
            ++tools;
            QVERIFY2(reachable.contains(action), qPrintable(action->text() + " is not on the toolbar"));
        }
    QVERIFY(tools >= 11);
}

void TestMessages::fitAllFramesAModelOfCurvesOnly() {
    showAndWaitForGl();
    m_window->newFile();
    CurveSpec line;
    line.name = "rail";
    line.kind = CurveKind::Line;
    line.points = {Vec3(100, 40, 0), Vec3(120, 40, 10)};
    line.segments = 8;
    QVERIFY(m_window->session()->edit("Add rail", [&](EditableDocument& d) { d.addCurve(line); }));
    QVERIFY(m_window->viewport()->scene().empty());
    m_window->viewport()->fitAll();
    QVERIFY((pivotOf(m_window->viewport()) - Vec3(110, 40, 5)).norm() < 1e-6);
    // Both ends in view.
    for (const Vec3& end : line.points) {
        const QPoint p = widgetPoint(end);
        QVERIFY(m_window->viewport()->rect().contains(p));
    }
}

void TestMessages::closingWithTheRecoveryBarUnansweredKeepsTheRecoveryFile() {
    const QString recovery = MainWindow::autosavePath();
    QDir().mkpath(QFileInfo(recovery).absolutePath());
    {
        QFile f(recovery);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write(kPinModel);
    }
    QVERIFY(m_window->offerRecovery());
    m_window->setAutosaveInterval(20);
    showAndWaitForGl();
    QTest::qWait(100);  // autosave timer ticks: the file stays
    QVERIFY(QFile::exists(recovery));
    QVERIFY(m_window->close());
    QVERIFY(QFile::exists(recovery));
    // Answered (Discard), the file goes.
    delete m_window;
    m_window = new MainWindow;
    m_window->setInteractive(false);
    QVERIFY(m_window->offerRecovery());
    m_window->discardRecovery();
    QVERIFY(!QFile::exists(recovery));
}

QTEST_MAIN(TestMessages)
#include "test_messages.moc"
