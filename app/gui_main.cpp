// shellforge: the desktop GUI. Arguments are parsed before QApplication exists, so --help,
// --version and usage errors work without a display.
#include <QApplication>
#include <QFileInfo>
#include <QImage>
#include <QOpenGLContext>
#include <QSurfaceFormat>
#include <QTimer>
#include <charconv>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>

#include "geometry/heap_reuse.h"
#include "document_session.h"
#include "main_window.h"
#include "messages_panel.h"
#include "viewport_widget.h"

namespace {

constexpr int kExitNoOpenGl = 1;
constexpr int kExitUsage = 2;

struct Options {
    bool help = false;
    bool version = false;
    std::optional<int> quitAfterMs;
    std::string modelPath;
    std::string screenshotPath;  // --screenshot: render, save, exit
    std::string selectName;      // --select: selected for --screenshot (its handles shown)
    shellforge::StandardView view = shellforge::StandardView::Iso;
};

void printUsage(std::FILE* out) {
    std::fputs(
        "Usage: shellforge [OPTIONS] [MODEL.json]\n"
        "\n"
        "Opens the ShellForge main window, with MODEL.json if given. A model that cannot be\n"
        "read is reported in the Messages panel and the window opens empty.\n"
        "\n"
        "Options:\n"
        "  -h, --help           show this help and exit\n"
        "      --version        print the version and exit\n"
        "      --screenshot PNG render the main window with MODEL.json into PNG and exit\n"
        "                       (exit 1 with a message if the model cannot be read)\n"
        "      --view VIEW      view for --screenshot: iso (default), front, top or side\n"
        "      --select NAME    for --screenshot: select surface or curve NAME, or operation\n"
        "                       N (1-based) as 'operation:N', so that its handles are shown\n"
        "      --quit-after MS  quit after MS milliseconds (for smoke tests)\n"
        "  --                   end of options; the next argument is the model path\n"
        "\n"
        "Qt settings come from the environment, e.g. QT_QPA_PLATFORM=xcb.\n",
        out);
}

std::optional<int> parseMilliseconds(std::string_view text) {
    int value = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || end != text.data() + text.size() || value < 0) {
        return std::nullopt;
    }
    return value;
}

std::optional<shellforge::StandardView> parseView(std::string_view name) {
    using shellforge::StandardView;
    if (name == "iso") return StandardView::Iso;
    if (name == "front") return StandardView::Front;
    if (name == "top") return StandardView::Top;
    if (name == "side") return StandardView::Right;
    return std::nullopt;
}

// Returns the options, or nothing after printing the problem to stderr.
std::optional<Options> parseArguments(int argc, char** argv) {
    Options options;
    bool positionalOnly = false;
    for (int i = 1; i < argc; ++i) {
        const std::string_view arg = argv[i];
        if (positionalOnly || arg.empty() || arg == "-" || arg.front() != '-') {
            if (!options.modelPath.empty()) {
                std::fprintf(stderr,
                             "shellforge: only one model can be given (got '%s' and '%s')\n",
                             options.modelPath.c_str(), argv[i]);
                return std::nullopt;
            }
            options.modelPath = arg;
        } else if (arg == "--") {
            positionalOnly = true;
        } else if (arg == "-h" || arg == "--help") {
            options.help = true;
        } else if (arg == "--version") {
            options.version = true;
        } else if (arg == "--screenshot" || arg == "--view" || arg == "--select") {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "shellforge: %s needs a value\n", argv[i]);
                return std::nullopt;
            }
            const std::string_view value = argv[++i];
            if (arg == "--screenshot") {
                options.screenshotPath = value;
            } else if (arg == "--select") {
                options.selectName = value;
            } else if (auto view = parseView(value)) {
                options.view = *view;
            } else {
                std::fprintf(stderr,
                             "shellforge: --view expects iso, front, top or side, got '%.*s'\n",
                             static_cast<int>(value.size()), value.data());
                return std::nullopt;
            }
        } else if (arg == "--quit-after" || arg.starts_with("--quit-after=")) {
            std::string_view value;
            if (arg == "--quit-after") {
                if (i + 1 >= argc) {
                    std::fputs("shellforge: --quit-after needs a value in milliseconds\n", stderr);
                    return std::nullopt;
                }
                value = argv[++i];
            } else {
                value = arg.substr(std::string_view("--quit-after=").size());
            }
            options.quitAfterMs = parseMilliseconds(value);
            if (!options.quitAfterMs) {
                std::fprintf(stderr,
                             "shellforge: --quit-after needs a non-negative integer, got '%.*s'\n",
                             static_cast<int>(value.size()), value.data());
                return std::nullopt;
            }
        } else {
            std::fprintf(stderr, "shellforge: unknown option '%s'\n", argv[i]);
            return std::nullopt;
        }
    }
    if (!options.selectName.empty() && options.screenshotPath.empty()) {
        std::fputs("shellforge: --select is for --screenshot\n", stderr);
        return std::nullopt;
    }
    if (!options.screenshotPath.empty() && options.modelPath.empty()) {
        std::fputs("shellforge: --screenshot needs a model file\n", stderr);
        return std::nullopt;
    }
    return options;
}

// The selection --select names in `model`, or nothing when the model has no such entity.
std::optional<shellforge::Selection> namedSelection(const shellforge::Model& model, const std::string& name) {
    using shellforge::Selection;
    if (model.findSurface(name)) return Selection::surface(name);
    if (model.findCurve(name)) return Selection::curve(name);
    constexpr std::string_view kOperation = "operation:";
    if (name.starts_with(kOperation)) {
        const std::string_view digits = std::string_view(name).substr(kOperation.size());
        int n = 0;
        const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
        if (ec == std::errc() && end == digits.data() + digits.size() && n >= 1 &&
            std::size_t(n) <= model.operations.size())
            return Selection::operation(n - 1);
    }
    return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
    shellforge::keepFreedMemoryForReuse();  // large meshes: see geometry/heap_reuse.h
    const std::optional<Options> options = parseArguments(argc, argv);
    if (!options) {
        std::fputs("Try 'shellforge --help' for more information.\n", stderr);
        return kExitUsage;
    }
    if (options->help) {
        printUsage(stdout);
        return 0;
    }
    if (options->version) {
        std::printf("shellforge %s\n", SHELLFORGE_VERSION);
        return 0;
    }

    // Before QApplication, so Qt's internal share context gets the same format as the viewport.
    QSurfaceFormat::setDefaultFormat(shellforge::ViewportWidget::requestedFormat());

    // Qt sees only the program name: every argument has been handled above, and a model path
    // such as "-reverse" must not be taken for a Qt option.
    int qtArgc = 1;
    char* qtArgv[] = {argv[0], nullptr};
    QApplication app(qtArgc, qtArgv);
    QApplication::setOrganizationName("ShellForge");
    QApplication::setApplicationName("ShellForge");
    QApplication::setApplicationVersion(SHELLFORGE_VERSION);

    // Qt 6.4 does not report a display without any OpenGL (e.g. QT_XCB_GL_INTEGRATION=none, or
    // an X server lacking GLX): showing a window with a QOpenGLWidget then crashes inside Qt's
    // backing store. A throwaway context tells us beforehand, so the user gets a message.
    if (QOpenGLContext probe; !probe.create()) {
        std::fprintf(stderr,
                     "shellforge: cannot create an OpenGL context on the '%s' platform; "
                     "ShellForge needs OpenGL 3.3 core\n",
                     qPrintable(QApplication::platformName()));
        return kExitNoOpenGl;
    }

    shellforge::MainWindow window;
    const QString model = QString::fromLocal8Bit(options->modelPath.c_str());
    if (!options->screenshotPath.empty()) {
        // A picture of the window, for the README and tests: no recovery offer, no prompts.
        window.setInteractive(false);
        window.setAutosaveInterval(24 * 3600 * 1000);
        window.show();
        if (!window.openFile(model)) {
            std::fprintf(stderr, "shellforge: %s\n",
                         qPrintable(window.messagesPanel()->lastError()));
            return 1;
        }
        if (!options->selectName.empty()) {
            const auto selection = namedSelection(window.session()->document().model(), options->selectName);
            if (!selection) {
                std::fprintf(stderr, "shellforge: --select: the model has no surface, curve or operation '%s'\n",
                             options->selectName.c_str());
                return 1;
            }
            window.setSelection(*selection);
        }
        const QImage image = window.renderScreenshot(options->view);
        if (!window.viewport()->glError().isEmpty()) {
            std::fprintf(stderr, "shellforge: %s\n", qPrintable(window.viewport()->glError()));
            return 1;
        }
        if (image.isNull() ||
            !image.save(QString::fromLocal8Bit(options->screenshotPath.c_str()))) {
            std::fprintf(stderr, "shellforge: cannot write %s\n", options->screenshotPath.c_str());
            return 1;
        }
        return 0;
    }
    window.show();
    // A crash last time left an autosave: offered in a bar, not a dialog.
    window.offerRecovery();
    if (!model.isEmpty()) window.openFile(model);

    if (options->quitAfterMs) {
        // Through the window, like File > Quit, so the smoke test covers the normal close path.
        QTimer::singleShot(*options->quitAfterMs, &window, &QWidget::close);
    }
    return QApplication::exec();
}
