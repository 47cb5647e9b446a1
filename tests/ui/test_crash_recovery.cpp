// The GUI loses nothing when killed (issue 10 item 9). This program runs twice:
//   test_crash_recovery            the test: starts itself as a second process (--edit), waits
//                                  for its autosave, kills it with SIGKILL, then opens a new main
//                                  window on the same settings folder and checks that the
//                                  recovery bar is offered and that Restore brings the edit back.
//   test_crash_recovery --edit M   the application's start-up (app/gui_main.cpp: the same
//                                  organisation and application names, so the same settings
//                                  folder; show, offer recovery, open M), then one edit through
//                                  the session as the property panel makes it; runs until killed.
// The settings folder is a fresh XDG_CONFIG_HOME made here, never the user's. Exit 0 on
// success; 1 with a message naming the step that failed.
#include <signal.h>

#include <QAbstractButton>
#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QProcess>
#include <QTemporaryDir>
#include <QTest>
#include <cstdio>
#include <cstdlib>

#include "main_window.h"
#include "model/model.h"

namespace {

using shellforge::EditableDocument;
using shellforge::MainWindow;

const char* const kModel = SHELLFORGE_SOURCE_DIR "/resources/examples/deck_plates.json";

// The edit: one that changes the model file (segment counts of the column).
void theEdit(EditableDocument& d) { d.setSurfaceSegments("column", 40, 20); }

int fail(const char* what) {
    std::fprintf(stderr, "test_crash_recovery: FAILED: %s\n", what);
    return 1;
}

// As app/gui_main.cpp names the application: these decide the settings folder.
void nameLikeTheApplication() {
    QApplication::setOrganizationName("ShellForge");
    QApplication::setApplicationName("ShellForge");
}

// The process that gets killed.
int editAndWait(const QString& modelPath) {
    nameLikeTheApplication();
    MainWindow window;
    window.show();
    window.offerRecovery();
    if (!window.openFile(modelPath)) return fail("the edit process cannot open the model");
    window.setAutosaveInterval(100);
    if (!window.session()->edit("edit", theEdit)) return fail("the edit changed nothing");
    std::printf("edited\n");
    std::fflush(stdout);
    return QApplication::exec();  // until SIGKILL
}

int crashAndRecover(const QString& self) {
    nameLikeTheApplication();
    const QString recovery = MainWindow::autosavePath();
    if (!recovery.startsWith(qEnvironmentVariable("XDG_CONFIG_HOME")))
        return fail("the autosave file is not in the test's settings folder");
    // Another test's file left in the shared settings folder would be offered to the editor,
    // which then keeps it unanswered instead of writing its own.
    QFile::remove(recovery);

    QProcess editor;
    editor.setProcessChannelMode(QProcess::ForwardedErrorChannel);
    editor.start(self, {"--edit", QString(kModel)});
    if (!editor.waitForStarted(10000)) return fail("cannot start the edit process");
    QElapsedTimer timer;
    timer.start();
    while (!QFileInfo::exists(recovery) && timer.elapsed() < 60000 &&
           editor.state() == QProcess::Running)
        QTest::qWait(50);
    if (!QFileInfo::exists(recovery)) {
        editor.kill();
        editor.waitForFinished(5000);
        return fail("the edited application wrote no autosave within 60 s");
    }
    // The crash: no close event, no chance to clean up.
    ::kill(static_cast<pid_t>(editor.processId()), SIGKILL);
    editor.waitForFinished(10000);
    if (editor.exitStatus() != QProcess::CrashExit) return fail("the edit process was not killed");
    if (!editor.readAllStandardOutput().contains("edited")) return fail("the edit process made no edit");

    // What the killed process had: the model with the edit.
    EditableDocument expected(shellforge::readModelFile(kModel));
    theEdit(expected);

    MainWindow next;
    next.show();
    if (!next.offerRecovery()) return fail("the restarted window offers no recovery");
    auto* bar = next.findChild<QWidget*>("recoveryBar");
    if (!bar || !bar->isVisibleTo(&next)) return fail("the recovery bar is not shown");
    auto* restore = next.findChild<QAbstractButton*>("restoreRecovery");
    if (!restore) return fail("the recovery bar has no Restore button");
    QTest::mouseClick(restore, Qt::LeftButton);
    if (bar->isVisibleTo(&next)) return fail("the recovery bar stays after Restore");
    if (!(next.session()->document().model() == expected.model()))
        return fail("the restored model is not the edited one");
    if (!next.session()->isModified()) return fail("the restored model is not marked modified");
    if (next.session()->filePath() != QFileInfo(kModel).absoluteFilePath())
        return fail("the restored model does not keep the file it came from");
    std::printf("test_crash_recovery: killed after the autosave; the recovery bar restored the edit\n");
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    QTemporaryDir settings;
    const bool edit = argc == 3 && QString(argv[1]) == "--edit";
    // The parent makes the settings folder; the child inherits it through the environment.
    if (!edit) {
        if (!settings.isValid()) return fail("cannot make a settings folder");
        qputenv("XDG_CONFIG_HOME", settings.path().toLocal8Bit());
    }
    QApplication app(argc, argv);
    if (edit) return editAndWait(QString::fromLocal8Bit(argv[2]));
    return crashAndRecover(QApplication::applicationFilePath());
}
