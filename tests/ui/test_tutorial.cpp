// README's "Tutorial: a column on a pontoon", step by step on the real main window (xvfb + Mesa
// llvmpipe), with the values the README gives: each step is asserted (surfaces, regions,
// removed faces), the saved file is run by `shellforge-cli run` (exit 0, the GUI's vertex
// counts). With SHELLFORGE_TUTORIAL_SHOTS=<folder> the window is saved after each step as the
// README's pictures (tutorial_<n>_<step>.png).
#include <QApplication>
#include <QComboBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLineEdit>
#include <QPainter>
#include <QProcess>
#include <QPushButton>
#include <QSpinBox>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QUndoStack>
#include <QtTest>
#include <cmath>
#include <map>
#include <vector>

#include "creation_panel.h"
#include "main_window.h"
#include "ui_test_support.h"
#include "materials_panel.h"
#include "messages_panel.h"
#include "viewport_widget.h"

using namespace shellforge;

class TestTutorial : public QObject {
    Q_OBJECT

private slots:
    void initTestCase();
    void cleanupTestCase();
    void columnOnPontoonAsTheReadmeTellsIt();

private:
    void typePoint(const QString& text);
    QPoint widgetPoint(const Vec3& world) const;
    void clickAt(const Vec3& world);
    // A point of the vertical column (radius r about the z axis) at height z, on the side
    // facing the eye (sign +1) or away from it (-1).
    Vec3 columnPoint(double r, double z, double side) const;
    void settle();
    // The window as shown now, saved as tutorial_<n>_<name>.png when shots are asked for.
    void shot(const QString& name);
    const EvaluatedSurface* surface(const std::string& name) const;
    std::size_t removedFaces(const std::string& name) const;
    // Per region id of the surface, its live faces' centroids.
    static std::map<int, std::vector<Vec3>> regionFaces(const EvaluatedSurface& s);

    MainWindow* m_window = nullptr;
    QTemporaryDir m_dir;
    QString m_shots;
    int m_shotNumber = 0;
};

void TestTutorial::initTestCase() {
    uitest::isolateSettings("ShellForgeTutorialTest");
    QVERIFY(m_dir.isValid());
    m_shots = qEnvironmentVariable("SHELLFORGE_TUTORIAL_SHOTS");
    if (!m_shots.isEmpty()) QVERIFY(QDir().mkpath(m_shots));
    m_window = new MainWindow;
    m_window->setInteractive(false);
}

void TestTutorial::cleanupTestCase() {
    delete m_window;
    QFile::remove(MainWindow::autosavePath());
}

void TestTutorial::typePoint(const QString& text) { QVERIFY(uitest::typePoint(*m_window, text)); }

QPoint TestTutorial::widgetPoint(const Vec3& world) const { return uitest::widgetPoint(*m_window->viewport(), world); }

void TestTutorial::clickAt(const Vec3& world) {
    QTest::mouseClick(m_window->viewport(), Qt::LeftButton, Qt::NoModifier, widgetPoint(world));
}

Vec3 TestTutorial::columnPoint(double r, double z, double side) const {
    const glm::dvec3 f = m_window->viewport()->camera().forward();
    const glm::dvec2 towardsEye = glm::normalize(glm::dvec2(-f.x, -f.y));
    return {side * r * towardsEye.x, side * r * towardsEye.y, z};
}

void TestTutorial::settle() {
    m_window->viewport()->update();
    for (int i = 0; i < 5; ++i) QApplication::processEvents(QEventLoop::AllEvents, 20);
    QTest::qWait(30);
}

void TestTutorial::shot(const QString& name) {
    ++m_shotNumber;
    if (m_shots.isEmpty()) return;
    settle();
    // The window's grab() has the viewport's scene but not what paintGL paints over it with
    // QPainter; the viewport's framebuffer has both (as MainWindow::renderScreenshot does).
    QImage image = m_window->grab().toImage();
    const QImage viewport = m_window->viewport()->grabFramebuffer();
    QPainter painter(&image);
    painter.drawImage(QRectF(QPointF(m_window->viewport()->mapTo(m_window, QPoint(0, 0))),
                             QSizeF(m_window->viewport()->size())),
                      viewport, QRectF(QPointF(0, 0), QSizeF(viewport.size())));
    painter.end();
    const QString path = QDir(m_shots).filePath(QString("tutorial_%1_%2.png").arg(m_shotNumber).arg(name));
    QVERIFY2(image.save(path, "PNG", 0), qPrintable(path));  // 0: the smallest file
}

const EvaluatedSurface* TestTutorial::surface(const std::string& name) const {
    const Evaluation* ev = m_window->session()->document().evaluation();
    return ev ? ev->findSurface(name) : nullptr;
}

std::size_t TestTutorial::removedFaces(const std::string& name) const {
    std::size_t n = 0;
    if (const EvaluatedSurface* s = surface(name))
        for (const auto& [region, faces] : regionFaces(*s))
            if (s->mesh.regions()[std::size_t(region)].removed) n += faces.size();
    return n;
}

std::map<int, std::vector<Vec3>> TestTutorial::regionFaces(const EvaluatedSurface& s) {
    std::map<int, std::vector<Vec3>> centroids;
    const TriMesh& mesh = s.mesh.mesh();
    for (auto f : mesh.faces()) {
        if (mesh.has_face_status() && mesh.status(f).deleted()) continue;
        Vec3 c = Vec3::Zero();
        for (auto v : mesh.fv_range(f)) c += s.mesh.position(v) / 3.0;
        centroids[s.mesh.faceRegion(f)].push_back(c);
    }
    return centroids;
}

void TestTutorial::columnOnPontoonAsTheReadmeTellsIt() {
    m_window->resize(1280, 960);
    const QString gl = uitest::showAndWaitForGl(*m_window);
    QVERIFY2(gl.isEmpty(), qPrintable(gl));
    ViewportWidget* viewport = m_window->viewport();
    DocumentSession* session = m_window->session();
    CreationPanel* panel = m_window->creationPanel();
    const Model& model = session->document().model();
    auto box = [&](QDialog& dialog, const char* name) { return dialog.findChild<QDoubleSpinBox*>(name); };
    auto count = [&](QDialog& dialog, const char* name) { return dialog.findChild<QSpinBox*>(name); };

    // Step 1. File > New. The work plane YZ at x = -10 (its normal, +x, is the pontoon's axis),
    // grid 0.5; the view Iso, turned so that the pontoon's place is in sight.
    m_window->newFile();
    QVERIFY(model.surfaces.empty());
    panel->findChild<QComboBox*>("workPlaneOrientation")->setCurrentIndex(int(WorkPlaneOrientation::YZ));
    panel->findChild<QDoubleSpinBox*>("workPlaneOffset")->setValue(-10.0);
    panel->findChild<QDoubleSpinBox*>("gridSpacing")->setValue(0.5);
    viewport->camera().setStandardView(StandardView::Iso);
    viewport->camera().fit({-10.0, -4.0, -4.0}, {10.0, 4.0, 12.0});
    settle();

    // Step 2. The pontoon: Cylinder..., click the base centre (-10, 0, 0) and a rim point
    // (-10, 0, 3): radius 3; the preview follows the cursor to the far end (10, 0, 0), clicked:
    // height 20. The dialog shows the values; segments 48 around, 40 along; named "pontoon".
    QTest::mouseClick(panel->findChild<QPushButton*>(QString("createPrimitive%1").arg(int(SurfaceKind::Cylinder))),
                      Qt::LeftButton);
    QCOMPARE(panel->kind(), CreationKind::Primitive);
    clickAt({-10.0, 0.0, 0.0});
    clickAt({-10.0, 0.0, 3.0});
    QCOMPARE(panel->placedPoints().size(), std::size_t(2));
    QVERIFY(panel->placedPoints()[0].isApprox(Vec3(-10, 0, 0)));
    QVERIFY(panel->placedPoints()[1].isApprox(Vec3(-10, 0, 3)));
    QTest::mouseMove(viewport, widgetPoint({10.0, 0.0, 0.0}));
    QTRY_VERIFY(panel->placementPreview().has_value());
    QCOMPARE(panel->placementPreview()->height, 20.0);  // the live preview at the cursor
    shot("pontoon_preview");
    QString asked;
    m_window->setDialogRunner([&](QDialog& dialog) {
        // The clicked values, for correction.
        if (!box(dialog, "primitiveRadius") || box(dialog, "primitiveRadius")->value() != 3.0 ||
            box(dialog, "primitiveHeight")->value() != 20.0 || box(dialog, "primitiveAxisX")->value() != 1.0 ||
            box(dialog, "primitiveCenterX")->value() != -10.0) {
            asked = "wrong values";
            return int(QDialog::Rejected);
        }
        dialog.findChild<QLineEdit*>("primitiveName")->setText("pontoon");
        count(dialog, "primitiveSegmentsU")->setValue(48);
        count(dialog, "primitiveSegmentsV")->setValue(40);
        if (!m_shots.isEmpty()) dialog.grab().save(QDir(m_shots).filePath("tutorial_dialog.png"));
        asked = "ok";
        return int(QDialog::Accepted);
    });
    clickAt({10.0, 0.0, 0.0});
    QCOMPARE(asked, QString("ok"));
    QCOMPARE(model.surfaces.size(), std::size_t(1));
    QCOMPARE(model.surfaces[0].name, std::string("pontoon"));
    QCOMPARE(model.surfaces[0].radius, 3.0);
    QCOMPARE(model.surfaces[0].height, 20.0);
    QCOMPARE(session->undoStack()->count(), 1);  // one undo step
    // Placed, it is selected with its handles shown (Select tool): they drag it.
    QCOMPARE(m_window->tool(), Tool::Select);
    QCOMPARE(m_window->selection().name, std::string("pontoon"));
    QVERIFY(!viewport->handles().empty());
    for (const Handle& h : viewport->handles()) QCOMPARE(h.name, std::string("pontoon"));
    QCOMPARE(surface("pontoon")->mesh.mesh().n_vertices(), std::size_t(48 * 41));

    // Step 3. The column: the work plane XY (offset 0), Cylinder..., its points typed (its base is
    // inside the pontoon, where a click would snap to the pontoon's mesh): centre 0, 0, 1.5; rim
    // 1.5, 0, 1.5 (radius 1.5); height to 0, 0, 12 (10.5). Named "column", 32 x 20 segments.
    panel->findChild<QComboBox*>("workPlaneOrientation")->setCurrentIndex(int(WorkPlaneOrientation::XY));
    panel->findChild<QDoubleSpinBox*>("workPlaneOffset")->setValue(0.0);
    QTest::mouseClick(panel->findChild<QPushButton*>(QString("createPrimitive%1").arg(int(SurfaceKind::Cylinder))),
                      Qt::LeftButton);
    m_window->setDialogRunner([&](QDialog& dialog) {
        if (box(dialog, "primitiveRadius")->value() != 1.5 || box(dialog, "primitiveHeight")->value() != 10.5 ||
            box(dialog, "primitiveAxisZ")->value() != 1.0) {
            asked = "wrong values";
            return int(QDialog::Rejected);
        }
        dialog.findChild<QLineEdit*>("primitiveName")->setText("column");
        count(dialog, "primitiveSegmentsU")->setValue(32);
        count(dialog, "primitiveSegmentsV")->setValue(20);
        asked = "ok";
        return int(QDialog::Accepted);
    });
    asked.clear();
    typePoint("0, 0, 1.5");
    typePoint("1.5, 0, 1.5");
    typePoint("0, 0, 12");
    QCOMPARE(asked, QString("ok"));
    QCOMPARE(model.surfaces.size(), std::size_t(2));
    QCOMPARE(model.surfaces[1].name, std::string("column"));
    QVERIFY(model.surfaces[1].center.isApprox(Vec3(0, 0, 1.5)));
    QCOMPARE(session->undoStack()->count(), 2);
    viewport->setStandardView(StandardView::Iso);
    shot("column");

    // Step 4. Intersect: click the column, then the pontoon.
    m_window->setTool(Tool::Intersect);
    clickAt(columnPoint(1.5, 8.0, 1.0));
    QCOMPARE(m_window->selection().name, std::string("column"));
    clickAt({-6.0, 0.0, 3.0});
    QVERIFY2(!session->document().hasError(), session->document().error().c_str());
    QCOMPARE(model.operations.size(), std::size_t(1));
    const auto* intersect = std::get_if<IntersectSpec>(&model.operations[0]);
    QVERIFY(intersect);
    QCOMPARE(intersect->surfaces[0], std::string("column"));
    QCOMPARE(surface("column")->mesh.regions().size(), std::size_t(2));
    QCOMPARE(surface("pontoon")->mesh.regions().size(), std::size_t(2));
    shot("intersected");

    // Step 5. Remove region, looking down into the column (orbited to 78 degrees): click the
    // pontoon's patch inside the column, then, through the hole, the column's part below.
    m_window->setTool(Tool::RemoveRegion);
    viewport->camera().setOrientation(-30.0, 78.0);
    viewport->fitAll();
    settle();
    {
        const Vec3 inside = columnPoint(1.0, 0.0, -1.0);
        clickAt({inside.x(), inside.y(), std::sqrt(9.0 - inside.y() * inside.y())});
    }
    QCOMPARE(model.operations.size(), std::size_t(2));
    QCOMPARE(std::get<RemoveRegionSpec>(model.operations[1]).surface, std::string("pontoon"));
    settle();
    clickAt(columnPoint(1.5, 2.0, -1.0));
    QCOMPARE(model.operations.size(), std::size_t(3));
    QCOMPARE(std::get<RemoveRegionSpec>(model.operations[2]).surface, std::string("column"));
    QVERIFY2(!session->document().hasError(), session->document().error().c_str());
    // The removed pontoon patch is the small one inside the column; the column's removed part
    // is below the pontoon's top (z < 3).
    const std::size_t pontoonRemoved = removedFaces("pontoon"), columnRemoved = removedFaces("column");
    QVERIFY(pontoonRemoved > 0 && pontoonRemoved < surface("pontoon")->mesh.mesh().n_faces() / 20);
    QVERIFY(columnRemoved > 0);
    QCOMPARE(pontoonRemoved, std::size_t(64));  // README's figure
    for (const auto& [region, centroids] : regionFaces(*surface("column"))) {
        double z = 0.0;
        for (const Vec3& c : centroids) z += c.z() / double(centroids.size());
        QCOMPARE(surface("column")->mesh.regions()[std::size_t(region)].removed, z < 3.0);
    }
    shot("removed");

    // Step 6. Attributes: material S355 (Materials panel), then Set attributes: the pontoon
    // 25 mm, the column 20 mm.
    auto* name = m_window->materialsPanel()->findChild<QLineEdit*>("newMaterialName");
    QVERIFY(name);
    name->setText("S355");
    QTest::mouseClick(m_window->materialsPanel()->findChild<QPushButton*>("addMaterial"), Qt::LeftButton);
    QVERIFY(model.findMaterial("S355"));
    QStringList regions;
    m_window->setAttributesPrompt([&](const QString& region, const RegionAttributes&) {
        regions << region;
        RegionAttributes a;
        a.material = "S355";
        a.thickness = region.startsWith("pontoon") ? 0.025 : 0.020;
        return std::optional<RegionAttributes>(a);
    });
    m_window->setTool(Tool::SetAttributes);
    viewport->setStandardView(StandardView::Iso);
    settle();
    clickAt({-6.0, 0.0, 3.0});
    clickAt(columnPoint(1.5, 8.0, 1.0));
    QCOMPARE(regions.size(), 2);
    QVERIFY2(regions[0].startsWith("pontoon region") && regions[1].startsWith("column region"),
             qPrintable(regions.join(", ")));
    QCOMPARE(model.operations.size(), std::size_t(5));
    for (const char* s : {"pontoon", "column"})
        for (const Region& r : surface(s)->mesh.regions())
            if (!r.removed) QCOMPARE(r.attributes.material.value_or(""), std::string("S355"));
    m_window->setTool(Tool::Select);
    m_window->setSelection(Selection::regionOf("pontoon", 0));
    shot("attributes");

    // Step 7. Save; `shellforge-cli run` replays it: exit 0, the same vertices per surface.
    const QString path = m_dir.filePath("column_on_pontoon.json");
    QVERIFY(m_window->saveFile(path));
    const QString out = m_dir.filePath("out");
    QDir().mkpath(out);
    QProcess cli;
    cli.start(SHELLFORGE_BIN_DIR "/shellforge-cli", {"run", path, "--out", out});
    QVERIFY(cli.waitForFinished(120000));
    const QByteArray printed = cli.readAllStandardOutput();
    QVERIFY2(cli.exitCode() == 0, cli.readAllStandardError().constData());
    if (!m_shots.isEmpty()) {
        QFile text(QDir(m_shots).filePath("tutorial_cli.txt"));
        QVERIFY(text.open(QIODevice::WriteOnly));
        text.write(printed);
        QFile::copy(path, QDir(m_shots).filePath("column_on_pontoon.json"));
    }
    QFile reportFile(out + "/report.json");
    QVERIFY(reportFile.open(QIODevice::ReadOnly));
    const QJsonObject surfaces =
        QJsonDocument::fromJson(reportFile.readAll()).object().value("surfaces").toObject();
    QCOMPARE(surfaces.size(), 2);
    for (const char* s : {"pontoon", "column"}) {
        const QJsonObject r = surfaces.value(s).toObject();
        // Live counts (a local re-mesh leaves deleted elements in the TriMesh until collected).
        QCOMPARE(r.value("vertices").toInteger(-1), qint64(surface(s)->mesh.vertexCount()));
        QCOMPARE(r.value("faces").toInteger(-1), qint64(surface(s)->mesh.faceCount() - removedFaces(s)));
        QCOMPARE(r.value("faces").toInteger(-1), std::string(s) == "pontoon" ? 3760 : 1108);  // README's
        int removed = 0;
        for (const auto& region : r.value("regions").toArray()) removed += region.toObject().value("removed").toBool();
        QCOMPARE(removed, 1);
    }
    qInfo().noquote() << "tutorial:" << printed.trimmed();
}

QTEST_MAIN(TestTutorial)
#include "test_tutorial.moc"
