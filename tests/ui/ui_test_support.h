#pragma once
// What the GUI test programs share: settings of their own, the main window shown with its GL
// context, model points turned into the viewport's widget coordinates, the creation panel's
// point box, and the Messages panel's last row.
#include <QApplication>
#include <QFile>
#include <QLineEdit>
#include <QStandardPaths>
#include <QString>
#include <QtTest>
#include <cmath>

#include "creation_panel.h"
#include "main_window.h"
#include "messages_panel.h"
#include "viewport_widget.h"

namespace shellforge::uitest {

// Test-mode settings under the program's own application name (so test programs running side by
// side keep apart), with no autosave left over from an earlier run.
inline void isolateSettings(const char* applicationName) {
    QStandardPaths::setTestModeEnabled(true);
    QApplication::setOrganizationName("ShellForgeTest");
    QApplication::setApplicationName(applicationName);
    QFile::remove(MainWindow::autosavePath());
}

// Shows the window and waits up to 10 s for the viewport's GL context. Empty when it is there,
// else what went wrong (for QVERIFY2).
inline QString showAndWaitForGl(MainWindow& window) {
    window.show();
    if (!QTest::qWaitForWindowExposed(&window)) return "the main window was not exposed";
    const ViewportWidget* viewport = window.viewport();
    const bool settled =
        QTest::qWaitFor([&] { return viewport->isGlInitialized() || !viewport->glError().isEmpty(); }, 10000);
    if (!viewport->glError().isEmpty()) return viewport->glError();
    return settled ? QString() : QString("no OpenGL context after 10 s");
}

// Where a model point is drawn, in the viewport's widget (logical) coordinates.
inline QPoint widgetPoint(const ViewportWidget& viewport, const Vec3& world) {
    const ScreenPoint p = viewport.camera().project({world.x(), world.y(), world.z()});
    const double ratio = viewport.devicePixelRatioF();
    return QPoint(int(std::lround(p.pixel.x / ratio)), int(std::lround(p.pixel.y / ratio)));
}

// Types "x, y, z" into the creation panel's point box and presses Enter; false when the panel
// has no point box.
inline bool typePoint(MainWindow& window, const QString& text) {
    auto* edit = window.creationPanel()->findChild<QLineEdit*>("creationPoint");
    if (!edit) return false;
    edit->setText(text);
    QTest::keyClick(edit, Qt::Key_Return);
    return true;
}

inline QString lastMessage(const MainWindow& window) {
    const MessagesPanel* panel = window.messagesPanel();
    return panel->count() > 0 ? panel->text(panel->count() - 1) : QString();
}

}  // namespace shellforge::uitest
