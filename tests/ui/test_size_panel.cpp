// The frontal size field in the Properties panel on the real main window (xvfb + Mesa llvmpipe):
// a point attractor's size and radius set through its boxes (the model JSON and the mesh follow:
// more elements near a smaller, wider attractor), attractors and an anisotropic zone added and
// removed, an invalid value refused with the reader's message and the model left as it was, and
// undo giving the previous field back; zone box corners and a remesh operation's attractor dragged
// as handles; a new attractor of a holed plate placed on its mesh. SHELLFORGE_SIZE_PANEL_PNG=<file>
// saves the window with two attractors shown.
#include <QCheckBox>
#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QPushButton>
#include <QScrollArea>
#include <QTemporaryDir>
#include <QUndoStack>
#include <QtTest>

#include "main_window.h"
#include "mesh/mesh_centre.h"
#include "messages_panel.h"
#include "properties_panel.h"
#include "ui_test_support.h"

using namespace shellforge;

class TestSizePanel : public QObject {
    Q_OBJECT

private slots:
    void initTestCase();
    void init();
    void cleanup();
    void attractorSizeAndRadiusRefineTheMeshNearIt();
    void attractorsAndZonesAreAddedAndRemoved();
    void invalidValuesAreRefusedWithTheReadersMessage();
    void remeshOperationSizeIsEditedAsASurfaces();
    void zoneCornerAndRemeshAttractorAreDraggedAndUndone();
    void aNewAttractorOfAPlateWithAHoleIsOnItsMesh();

private:
    // A frontal plane "deck" (1 x 1, size 0.1, a point attractor at its middle: size 0.05,
    // radius 0.05) and a line "keel" across it, "deck" selected.
    void openDeck();
    template <class T>
    T* field(const QString& name) const {
        return m_window->propertiesPanel()->findChild<T*>(name);
    }
    // Types `value` into the size-field box `name` and finishes the edit, as Enter does.
    void setBox(const QString& name, double value);
    const SizeFieldSpec& size() const {
        return m_window->session()->document().model().findSurface("deck")->mesh.size;
    }
    // The deck's "size" as the saved file has it.
    QJsonObject sizeJson() const {
        const auto j = QJsonDocument::fromJson(
            QByteArray::fromStdString(writeModelJson(m_window->session()->document().model())));
        return j["surfaces"]["deck"]["mesh"]["size"].toObject();
    }
    std::size_t elements() const {
        return m_window->session()->document().evaluation()->findSurface("deck")->frontal->elements;
    }
    // Writes `json` as <name>.json, opens it and checks it evaluates.
    void openModel(const QString& name, const char* json);
    // Presses the mouse on the viewport handle `h` (its index in viewport()->handles()), moves
    // in steps to where `to` is drawn and releases there: a drag in the plane facing the view.
    void dragHandle(int h, const Vec3& to);
    // The index in viewport()->handles() of the first handle matching, or -1.
    int shownHandle(HandleEntity entity, HandleKind kind, int index) const;
    // Faces of the deck whose centroid is within `r` of `p`.
    std::size_t facesNear(const Vec3& p, double r) const;
    int undoCount() const { return m_window->session()->undoStack()->count(); }

    MainWindow* m_window = nullptr;
    QTemporaryDir m_dir;
};

void TestSizePanel::initTestCase() {
    uitest::isolateSettings("ShellForgeSizePanelTest");
    QVERIFY(m_dir.isValid());
}

void TestSizePanel::init() {
    m_window = new MainWindow;
    m_window->setInteractive(false);
}

void TestSizePanel::cleanup() {
    delete m_window;
    m_window = nullptr;
    QFile::remove(MainWindow::autosavePath());
}

void TestSizePanel::openDeck() {
    const QString gl = uitest::showAndWaitForGl(*m_window);
    QVERIFY2(gl.isEmpty(), qPrintable(gl));
    const QString path = m_dir.filePath("deck.json");
    QFile file(path);
    QVERIFY(file.open(QIODevice::WriteOnly));
    file.write(R"({"shellforge": 1, "name": "deck",
      "curves": {"keel": {"type": "line", "points": [[0.1, 0.2, 0], [0.9, 0.2, 0]], "segments": 8}},
      "surfaces": {
        "deck": {"type": "plane", "origin": [0, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0],
                 "mesh": {"type": "frontal", "passes": 0,
                          "size": {"default": 0.1, "attractors": [{"point": [0.5, 0.5, 0], "size": 0.05, "radius": 0.05}]}}}}})");
    file.close();
    QVERIFY2(m_window->openFile(path), qPrintable(uitest::lastMessage(*m_window)));
    QVERIFY2(!m_window->session()->document().hasError(),
             m_window->session()->document().error().c_str());
    m_window->setSelection(Selection::surface("deck"));
    QTest::qWait(10);
    QVERIFY(field<QDoubleSpinBox>("attractorSize0"));
}

void TestSizePanel::setBox(const QString& name, double value) {
    auto* box = field<QDoubleSpinBox>(name);
    QVERIFY2(box, qPrintable("no box " + name));
    box->setValue(value);
    emit box->editingFinished();
    QTest::qWait(10);  // the panel is rebuilt later (deleteLater of the old rows)
}

std::size_t TestSizePanel::facesNear(const Vec3& p, double r) const {
    const ShellMesh& mesh = m_window->session()->document().evaluation()->findSurface("deck")->mesh;
    const TriMesh& m = mesh.mesh();
    std::size_t n = 0;
    for (auto f : m.faces()) {
        if (m.status(f).deleted()) continue;
        Vec3 c = Vec3::Zero();
        for (auto v : m.fv_range(f)) {
            const auto& q = m.point(v);
            c += Vec3(q[0], q[1], q[2]) / 3.0;
        }
        n += (c - p).norm() < r;
    }
    return n;
}

void TestSizePanel::attractorSizeAndRadiusRefineTheMeshNearIt() {
    openDeck();
    if (QTest::currentTestFailed()) return;
    QCOMPARE(field<QDoubleSpinBox>("attractorSize0")->value(), 0.05);
    QCOMPARE(field<QDoubleSpinBox>("attractorRadius0")->value(), 0.05);
    QCOMPARE(field<QComboBox>("attractorKind0")->currentText(), QString("point"));
    const Vec3 centre(0.5, 0.5, 0), far(0.15, 0.85, 0);  // `far`: 0.49 from the attractor
    const std::size_t before = elements(), nearBefore = facesNear(centre, 0.12);

    setBox("attractorSize0", 0.02);
    QCOMPARE(undoCount(), 1);
    QCOMPARE(sizeJson()["attractors"][0]["size"].toDouble(), 0.02);
    QCOMPARE(sizeJson()["attractors"][0]["radius"].toDouble(), 0.05);
    const std::size_t smaller = elements(), nearSmaller = facesNear(centre, 0.12);
    // Elements of size 0.02 instead of 0.05 within the radius: about (0.05 / 0.02)^2 times as
    // many there; the far corner is at the default size still.
    QVERIFY2(smaller > before && nearSmaller > 2 * nearBefore,
             qPrintable(QString("%1 -> %2 faces, near the attractor %3 -> %4")
                            .arg(before)
                            .arg(smaller)
                            .arg(nearBefore)
                            .arg(nearSmaller)));
    QVERIFY(facesNear(centre, 0.12) > 4 * facesNear(far, 0.12));

    setBox("attractorRadius0", 0.2);
    QCOMPARE(undoCount(), 2);
    QCOMPARE(sizeJson()["attractors"][0]["radius"].toDouble(), 0.2);
    const std::size_t wider = elements();
    QVERIFY2(wider > smaller,
             qPrintable(QString("radius 0.05: %1 faces, 0.2: %2").arg(smaller).arg(wider)));
    QVERIFY(facesNear(centre, 0.12) > nearSmaller / 2);  // still as fine at the middle
    QCOMPARE(field<QDoubleSpinBox>("attractorRadius0")->value(), 0.2);  // the rebuilt rows
    qInfo(
        "deck faces: %zu (attractor 0.05, r 0.05), %zu (0.02, r 0.05), %zu (0.02, r 0.2); within "
        "0.12: %zu, %zu, %zu",
        before, smaller, wider, nearBefore, nearSmaller, facesNear(centre, 0.12));
    const std::string faces = std::to_string(wider);
    QVERIFY(m_window->propertiesPanel()->findChild<QLabel*>("frontalElements")->text() ==
            QString::fromStdString(faces));

    // Undo gives the previous field back, in the model, the mesh and the panel.
    m_window->session()->undoStack()->undo();
    QTest::qWait(10);
    QCOMPARE(size().points.at(0).radius, 0.05);
    QCOMPARE(elements(), smaller);
    QCOMPARE(field<QDoubleSpinBox>("attractorRadius0")->value(), 0.05);
    m_window->session()->undoStack()->undo();
    QTest::qWait(10);
    QCOMPARE(size().points.at(0).size, 0.05);
    QCOMPARE(elements(), before);
    QCOMPARE(field<QDoubleSpinBox>("attractorSize0")->value(), 0.05);
}

void TestSizePanel::attractorsAndZonesAreAddedAndRemoved() {
    openDeck();
    if (QTest::currentTestFailed()) return;
    DocumentSession* session = m_window->session();
    auto attractorHandles = [&] {
        int n = 0;
        for (const auto& h : session->document().handles())
            n += h.kind == HandleKind::AttractorPoint && h.name == "deck";
        return n;
    };
    QCOMPARE(attractorHandles(), 1);

    // A point attractor at the mesh vertex nearest the middle of the plane, then a curve
    // attractor on the keel.
    const auto onMesh =
        vertexNearestAreaCentroid(session->document().evaluation()->findSurface("deck")->mesh);
    QVERIFY(onMesh);
    QVERIFY((*onMesh - Vec3(0.5, 0.5, 0)).norm() < 0.05);  // within an attractor size
    field<QPushButton>("addPointAttractor")->click();
    QTest::qWait(10);
    QCOMPARE(size().points.size(), std::size_t(2));
    QCOMPARE(size().points[1].point, *onMesh);
    QCOMPARE(attractorHandles(), 2);  // a new handle to drag
    setBox("attractorPoint1X", 0.8);
    const Vec3 moved(0.8, onMesh->y(), 0);
    QCOMPARE(size().points[1].point, moved);
    auto* choice = field<QComboBox>("attractorCurveChoice");
    QVERIFY(choice);
    choice->setCurrentIndex(choice->findText("keel"));
    field<QPushButton>("addCurveAttractor")->click();
    QTest::qWait(10);
    QCOMPARE(size().curves.size(), std::size_t(1));
    QCOMPARE(size().curves[0].curve, std::string("keel"));
    QCOMPARE(attractorHandles(), 2);  // a curve attractor has no handle
    QCOMPARE(field<QComboBox>("attractorKind2")->currentText(), QString("curve keel"));
    QVERIFY(!field<QCheckBox>("attractorAlongOn2")->isChecked());
    field<QCheckBox>("attractorAlongOn2")->setChecked(true);
    QTest::qWait(10);
    QVERIFY(size().curves[0].along.has_value());
    setBox("attractorAlong2", 0.3);
    QCOMPARE(sizeJson()["attractors"][2]["curve"].toString(), QString("keel"));
    QCOMPARE(sizeJson()["attractors"][2]["along"].toDouble(), 0.3);
    QVERIFY(!session->document().hasError());
    const int afterAttractors = undoCount();
    QCOMPARE(afterAttractors, 5);

    // With SHELLFORGE_SIZE_PANEL_PNG set, the window with two point and one curve attractor.
    if (const QString png = qEnvironmentVariable("SHELLFORGE_SIZE_PANEL_PNG"); !png.isEmpty()) {
        // The Properties dock the whole height (the tabbed Quality, Materials and Analysis docks
        // closed), and its rows in full as a second picture.
        for (const char* dock : {"qualityDock", "materialsDock", "analysisDock"})
            m_window->findChild<QDockWidget*>(dock)->close();
        m_window->resize(1280, 1000);
        QTest::qWait(300);
        m_window->grab().save(png);
        auto* scroll = m_window->propertiesPanel()->findChild<QScrollArea*>();
        scroll->widget()->grab().save(QString(png).replace(".png", "_panel.png"));
    }

    // An anisotropic zone, everywhere, then in a box, then removed; undo brings it back.
    field<QPushButton>("addZone")->click();
    QTest::qWait(10);
    QCOMPARE(size().anisotropic.size(), std::size_t(1));
    QVERIFY(!size().anisotropic[0].region.has_value());
    QCOMPARE(sizeJson()["anisotropic"][0]["direction"].toArray(), (QJsonArray{1.0, 0.0, 0.0}));
    QVERIFY(!session->document().hasError());
    setBox("zoneAcross0", 0.04);
    QCOMPARE(size().anisotropic[0].across, 0.04);
    field<QCheckBox>("zoneBoxOn0")->setChecked(true);
    QTest::qWait(10);
    QVERIFY(size().anisotropic[0].region.has_value());
    setBox("zoneBoxMax0Z", 1.0);
    QCOMPARE(size().anisotropic[0].region->max.z(), 1.0);
    QCOMPARE(sizeJson()["anisotropic"][0]["region"]["box"][1][2].toDouble(), 1.0);
    QVERIFY(!session->document().hasError());
    const AnisotropicZone zone = size().anisotropic[0];
    field<QPushButton>("removeZone0")->click();
    QTest::qWait(10);
    QVERIFY(size().anisotropic.empty());
    QVERIFY(!sizeJson().contains("anisotropic"));
    QVERIFY(!field<QDoubleSpinBox>("zoneSize0"));
    session->undoStack()->undo();
    QTest::qWait(10);
    QCOMPARE(size().anisotropic.size(), std::size_t(1));
    QVERIFY(size().anisotropic[0] == zone);
    QCOMPARE(field<QDoubleSpinBox>("zoneAcross0")->value(), 0.04);

    // Removing attractors: the first point (its handle goes), then the curve.
    field<QPushButton>("removeAttractor0")->click();
    QTest::qWait(10);
    QCOMPARE(size().points.size(), std::size_t(1));
    QCOMPARE(size().points[0].point, moved);
    QCOMPARE(attractorHandles(), 1);
    field<QPushButton>("removeAttractor1")->click();
    QTest::qWait(10);
    QVERIFY(size().curves.empty());
    // A point attractor turned into a curve one, through its kind box.
    auto* kind = field<QComboBox>("attractorKind0");
    kind->setCurrentIndex(kind->findText("curve keel"));
    emit kind->activated(kind->currentIndex());
    QTest::qWait(10);
    QVERIFY(size().points.empty());
    QCOMPARE(size().curves.size(), std::size_t(1));
    QCOMPARE(attractorHandles(), 0);
    QVERIFY(!session->document().hasError());
}

void TestSizePanel::invalidValuesAreRefusedWithTheReadersMessage() {
    openDeck();
    if (QTest::currentTestFailed()) return;
    DocumentSession* session = m_window->session();
    const Model before = session->document().model();
    const std::size_t faces = elements();

    setBox("attractorRadius0", -1.0);
    QVERIFY(session->document().model() == before);
    QCOMPARE(undoCount(), 0);
    QVERIFY2(m_window->messagesPanel()->lastError().contains(
                 "surfaces.deck.mesh.size.attractors[0].radius: must be >= 0, got -1"),
             qPrintable(m_window->messagesPanel()->lastError()));
    QCOMPARE(elements(), faces);
    QTest::qWait(20);                                                    // the queued rebuild
    QCOMPARE(field<QDoubleSpinBox>("attractorRadius0")->value(), 0.05);  // the model's value again

    // min above max: the reader's message for that, too.
    field<QCheckBox>("frontalMaxOn")->setChecked(true);
    QTest::qWait(10);
    QCOMPARE(undoCount(), 1);
    QCOMPARE(*size().max, 0.2);
    field<QCheckBox>("frontalMinOn")->setChecked(true);
    QTest::qWait(10);
    QCOMPARE(undoCount(), 2);
    const Model clamped = session->document().model();
    setBox("frontalMin", 0.5);
    QVERIFY(session->document().model() == clamped);
    QVERIFY2(m_window->messagesPanel()->lastError().contains(
                 "surfaces.deck.mesh.size.min: must be <= max (0.2), got 0.5"),
             qPrintable(m_window->messagesPanel()->lastError()));
    setBox("attractorSize0", 0.0);
    QVERIFY(session->document().model() == clamped);
    QVERIFY2(m_window->messagesPanel()->lastError().contains(
                 "surfaces.deck.mesh.size.attractors[0].size: must be > 0"),
             qPrintable(m_window->messagesPanel()->lastError()));

    // The curvature chord on, then off again: both one undoable step; undo twice, the model as
    // opened.
    field<QCheckBox>("frontalChordOn")->setChecked(true);
    QTest::qWait(10);
    QCOMPARE(*size().chord, 0.01);
    field<QCheckBox>("frontalChordOn")->setChecked(false);
    QTest::qWait(10);
    QVERIFY(!size().chord);
    QCOMPARE(undoCount(), 4);
    for (int k = 0; k < 4; ++k) session->undoStack()->undo();
    QTest::qWait(10);
    QVERIFY(session->document().model() == before);
    QVERIFY(!field<QCheckBox>("frontalMinOn")->isChecked());
    QVERIFY(!field<QDoubleSpinBox>("frontalMin")->isEnabled());
}

// A remesh operation's size field has the same rows; its edits change the operation (one undo
// step each, the reader's messages naming operations[0]).
void TestSizePanel::remeshOperationSizeIsEditedAsASurfaces() {
    const QString gl = uitest::showAndWaitForGl(*m_window);
    QVERIFY2(gl.isEmpty(), qPrintable(gl));
    const QString path = m_dir.filePath("remesh.json");
    QFile file(path);
    QVERIFY(file.open(QIODevice::WriteOnly));
    file.write(R"({"shellforge": 1, "name": "remesh",
      "surfaces": {"plate": {"type": "plane", "origin": [0, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0], "segments": [10, 10]}},
      "operations": [{"op": "remesh", "surface": "plate", "near": [0.5, 0.5, 0], "passes": 0,
                      "size": {"default": 0.1, "attractors": [{"point": [0.5, 0.5, 0], "size": 0.05, "radius": 0.05}]}}]})");
    file.close();
    QVERIFY2(m_window->openFile(path), qPrintable(uitest::lastMessage(*m_window)));
    DocumentSession* session = m_window->session();
    QVERIFY2(!session->document().hasError(), session->document().error().c_str());
    m_window->setSelection(Selection::operation(0));
    QTest::qWait(10);
    auto op = [&] { return std::get<RemeshSpec>(session->document().model().operations.at(0)); };
    auto added = [&] {
        return session->document().evaluation()->operations.at(0).remesh->facesAdded;
    };
    QVERIFY(field<QDoubleSpinBox>("frontalSize"));
    QCOMPARE(field<QDoubleSpinBox>("frontalSize")->value(), 0.1);
    QCOMPARE(field<QSpinBox>("frontalPasses")->value(), 0);
    QVERIFY(field<QDoubleSpinBox>("attractorSize0"));
    const std::size_t before = added();

    setBox("attractorSize0", 0.02);
    QCOMPARE(undoCount(), 1);
    QCOMPARE(op().size.points.at(0).size, 0.02);
    QVERIFY2(!session->document().hasError(), session->document().error().c_str());
    QVERIFY2(added() > before, qPrintable(QString("%1 -> %2 faces").arg(before).arg(added())));
    field<QPushButton>("addZone")->click();
    QTest::qWait(10);
    QCOMPARE(op().size.anisotropic.size(), std::size_t(1));
    QCOMPARE(undoCount(), 2);

    const RemeshSpec kept = op();
    setBox("attractorRadius0", -1.0);
    QVERIFY(op() == kept);
    QCOMPARE(undoCount(), 2);
    QVERIFY2(m_window->messagesPanel()->lastError().contains(
                 "operations[0].size.attractors[0].radius: must be >= 0, got -1"),
             qPrintable(m_window->messagesPanel()->lastError()));
    QTest::qWait(20);
    QCOMPARE(field<QDoubleSpinBox>("attractorRadius0")->value(), 0.05);

    session->undoStack()->undo();
    session->undoStack()->undo();
    QTest::qWait(10);
    QCOMPARE(op().size.points.at(0).size, 0.05);
    QVERIFY(op().size.anisotropic.empty());
    QCOMPARE(added(), before);
    QCOMPARE(field<QDoubleSpinBox>("attractorSize0")->value(), 0.05);
}

void TestSizePanel::openModel(const QString& name, const char* json) {
    const QString gl = uitest::showAndWaitForGl(*m_window);
    QVERIFY2(gl.isEmpty(), qPrintable(gl));
    const QString path = m_dir.filePath(name + ".json");
    QFile file(path);
    QVERIFY(file.open(QIODevice::WriteOnly));
    file.write(json);
    file.close();
    QVERIFY2(m_window->openFile(path), qPrintable(uitest::lastMessage(*m_window)));
    QVERIFY2(!m_window->session()->document().hasError(), m_window->session()->document().error().c_str());
}

void TestSizePanel::dragHandle(int h, const Vec3& to) {
    ViewportWidget* viewport = m_window->viewport();
    const QPoint from = uitest::widgetPoint(*viewport, viewport->handles().at(std::size_t(h)).position);
    const QPoint end = uitest::widgetPoint(*viewport, to);
    QTest::mousePress(viewport, Qt::LeftButton, Qt::NoModifier, from);
    QVERIFY(m_window->session()->isDragging());
    for (int i = 1; i <= 4; ++i) QTest::mouseMove(viewport, from + (end - from) * i / 4);
    QTest::mouseRelease(viewport, Qt::LeftButton, Qt::NoModifier, end);
    QVERIFY(!m_window->session()->isDragging());
}

int TestSizePanel::shownHandle(HandleEntity entity, HandleKind kind, int index) const {
    const auto& handles = m_window->viewport()->handles();
    for (std::size_t i = 0; i < handles.size(); ++i)
        if (handles[i].entity == entity && handles[i].kind == kind && handles[i].index == index) return int(i);
    return -1;
}

// A frontal deck's zone box corner and a remesh operation's attractor, dragged with the mouse in
// the top view: the model JSON follows (a corner dragged past the other one stops at it), each
// drag is one undo step, and undo gives the file's field back exactly.
void TestSizePanel::zoneCornerAndRemeshAttractorAreDraggedAndUndone() {
    openModel("zones", R"({"shellforge": 1, "name": "zones",
      "surfaces": {
        "deck": {"type": "plane", "origin": [0, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0],
                 "mesh": {"type": "frontal", "passes": 0, "size": {"default": 0.1, "anisotropic": [
                   {"direction": [1, 0, 0], "size": 0.1, "across": 0.03, "region": {"box": [[0.25, 0.25, -0.5], [0.6, 0.45, 0.5]]}}]}}},
        "plate": {"type": "plane", "origin": [1.5, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0], "segments": [10, 10]}},
      "operations": [{"op": "remesh", "surface": "plate", "near": [2, 0.5, 0], "passes": 0,
                      "size": {"default": 0.1, "attractors": [{"point": [2, 0.5, 0], "size": 0.03, "radius": 0.1}]}}]})");
    if (QTest::currentTestFailed()) return;
    DocumentSession* session = m_window->session();
    const Model original = session->document().model();
    m_window->viewport()->setStandardView(StandardView::Top);
    m_window->setSelection(Selection::surface("deck"));
    QTest::qWait(20);
    const double perPixel = m_window->viewport()->camera().worldPerPixelAt({0.5, 0.5, 0.0});

    // The zone's first corner, dragged outwards: in the plane through it facing the view.
    int corner = shownHandle(HandleEntity::Surface, HandleKind::ZoneBoxMin, 0);
    QVERIFY(corner >= 0);
    QVERIFY(shownHandle(HandleEntity::Surface, HandleKind::ZoneBoxMax, 0) >= 0);
    QVERIFY(shownHandle(HandleEntity::Operation, HandleKind::AttractorPoint, 0) < 0);  // not selected
    dragHandle(corner, Vec3(0.1, 0.15, -0.5));
    QCOMPARE(undoCount(), 1);
    QVERIFY2(!session->document().hasError(), session->document().error().c_str());
    const QJsonArray box = sizeJson()["anisotropic"][0]["region"]["box"].toArray();
    const double pixels = 3.0 * perPixel;  // the mouse lands on whole pixels
    QVERIFY2(std::abs(box[0][0].toDouble() - 0.1) < pixels && std::abs(box[0][1].toDouble() - 0.15) < pixels,
             qPrintable(QJsonDocument(box).toJson(QJsonDocument::Compact)));
    QCOMPARE(box[0][2].toDouble(), -0.5);
    QCOMPARE(box[1].toArray(), (QJsonArray{0.6, 0.45, 0.5}));  // the other corner stays

    // Past the other corner in x: it stops there (the reader's box[0] <= box[1]).
    corner = shownHandle(HandleEntity::Surface, HandleKind::ZoneBoxMin, 0);
    dragHandle(corner, Vec3(0.8, 0.3, -0.5));
    QCOMPARE(undoCount(), 2);
    QCOMPARE(size().anisotropic[0].region->min.x(), 0.6);
    QVERIFY(std::abs(size().anisotropic[0].region->min.y() - 0.3) < pixels);
    QVERIFY2(!session->document().hasError(), session->document().error().c_str());
    session->undoStack()->undo();
    session->undoStack()->undo();
    QTest::qWait(10);
    QVERIFY(session->document().model() == original);

    // The remesh operation selected: its attractor is shown and dragged.
    m_window->setSelection(Selection::operation(0));
    QTest::qWait(20);
    QVERIFY(shownHandle(HandleEntity::Surface, HandleKind::ZoneBoxMin, 0) < 0);
    const int attractor = shownHandle(HandleEntity::Operation, HandleKind::AttractorPoint, 0);
    QVERIFY(attractor >= 0);
    QCOMPARE(m_window->viewport()->handles()[std::size_t(attractor)].operation, 0);
    QCOMPARE(m_window->viewport()->handles()[std::size_t(attractor)].position, Vec3(2, 0.5, 0));
    const auto added = [&] { return session->document().evaluation()->operations.at(0).remesh->facesAdded; };
    const std::size_t addedBefore = added();
    dragHandle(attractor, Vec3(1.8, 0.75, 0));
    QCOMPARE(undoCount(), 1);
    QCOMPARE(session->undoStack()->text(0), QString("Move attractor of operation 1 (remesh plate)"));
    QVERIFY2(!session->document().hasError(), session->document().error().c_str());
    const auto json = QJsonDocument::fromJson(QByteArray::fromStdString(writeModelJson(session->document().model())));
    const QJsonArray point = json["operations"][0]["size"]["attractors"][0]["point"].toArray();
    QVERIFY2(std::abs(point[0].toDouble() - 1.8) < pixels && std::abs(point[1].toDouble() - 0.75) < pixels &&
                 point[2].toDouble() == 0.0,
             qPrintable(QJsonDocument(point).toJson(QJsonDocument::Compact)));
    QVERIFY(session->document().model().surfaces == original.surfaces);  // the deck's zone as it was
    // The plate re-meshed round the new place: the faces near it are the fine ones now.
    QVERIFY(m_window->selection() == Selection::operation(0));
    const ShellMesh& plate = session->document().evaluation()->findSurface("plate")->mesh;
    const auto facesWithin = [&](const Vec3& p) {
        std::size_t n = 0;
        for (auto f : plate.mesh().faces()) {
            if (plate.mesh().status(f).deleted()) continue;
            Vec3 c = Vec3::Zero();
            for (auto v : plate.mesh().fv_range(f)) c += plate.position(v) / 3.0;
            n += (c - p).norm() < 0.08;
        }
        return n;
    };
    QVERIFY2(facesWithin(Vec3(point[0].toDouble(), point[1].toDouble(), 0)) > 2 * facesWithin(Vec3(2, 0.5, 0)),
             qPrintable(QString("%1 faces near the new place, %2 near the old")
                            .arg(facesWithin(Vec3(point[0].toDouble(), point[1].toDouble(), 0)))
                            .arg(facesWithin(Vec3(2, 0.5, 0)))));
    qInfo("remesh attractor dropped at (%g, %g): %zu faces within 0.08 there, %zu at the old place; "
          "faces added %zu -> %zu",
          point[0].toDouble(), point[1].toDouble(), facesWithin(Vec3(point[0].toDouble(), point[1].toDouble(), 0)),
          facesWithin(Vec3(2, 0.5, 0)), addedBefore, added());
    session->undoStack()->undo();
    QTest::qWait(10);
    QVERIFY(session->document().model() == original);
    QCOMPARE(added(), addedBefore);

    // The Drag tool shows every handle: the deck's zone corners and the operation's attractor.
    m_window->setSelection(Selection::none());
    m_window->setTool(Tool::Drag);
    QTest::qWait(10);
    QVERIFY(shownHandle(HandleEntity::Surface, HandleKind::ZoneBoxMin, 0) >= 0);
    QVERIFY(shownHandle(HandleEntity::Surface, HandleKind::ZoneBoxMax, 0) >= 0);
    QVERIFY(shownHandle(HandleEntity::Operation, HandleKind::AttractorPoint, 0) >= 0);
}

// A new point attractor of a plate with a hole at its middle goes on the mesh (the hole's rim),
// not to S(0.5, 0.5) in the hole.
void TestSizePanel::aNewAttractorOfAPlateWithAHoleIsOnItsMesh() {
    openModel("holed", R"({"shellforge": 1, "name": "holed",
      "curves": {"hole": {"type": "polyline", "points": [[0.4, 0.4, 0], [0.6, 0.4, 0], [0.6, 0.6, 0], [0.4, 0.6, 0], [0.4, 0.4, 0]]}},
      "surfaces": {"holed": {"type": "plane", "origin": [0, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0],
                             "mesh": {"type": "frontal", "passes": 0, "size": 0.1}, "trim": {"holes": [["hole"]]}}}})");
    if (QTest::currentTestFailed()) return;
    DocumentSession* session = m_window->session();
    m_window->setSelection(Selection::surface("holed"));
    QTest::qWait(10);
    QVERIFY(field<QPushButton>("addPointAttractor"));
    field<QPushButton>("addPointAttractor")->click();
    QTest::qWait(10);
    QVERIFY2(!session->document().hasError(), session->document().error().c_str());
    const auto& points = session->document().model().findSurface("holed")->mesh.size.points;
    QCOMPARE(points.size(), std::size_t(1));
    const Vec3 p = points[0].point;
    const ShellMesh& mesh = session->document().evaluation()->findSurface("holed")->mesh;
    double distance = 0.0;
    mesh.nearestFace(p, &distance);
    QVERIFY2(distance < 1e-12, qPrintable(QString("%1 off the mesh").arg(distance)));
    const Vec3 d = p - Vec3(0.5, 0.5, 0);
    QVERIFY2(std::max(std::abs(d.x()), std::abs(d.y())) >= 0.1 - 1e-12,
             qPrintable(QString("(%1, %2) is in the hole").arg(p.x()).arg(p.y())));
    QVERIFY(d.norm() <= 0.1 * std::sqrt(2.0) + 1e-12);  // on the rim: the nearest to the middle
    QCOMPARE(undoCount(), 1);
    session->undoStack()->undo();
    QTest::qWait(10);
    QVERIFY(session->document().model().findSurface("holed")->mesh.size.points.empty());
}

QTEST_MAIN(TestSizePanel)
#include "test_size_panel.moc"
