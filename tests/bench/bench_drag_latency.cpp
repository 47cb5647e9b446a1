// bench_drag_latency: how long after a mouse move during a handle drag the new frame is on
// screen, through the real main window. A model of ~20,000 faces is generated (a Coons deck
// with a spline edge, a column through it, a pontoon plate; plus an intersection of the column
// and the deck when core evaluates intersections); the drag moves the spline's middle point
// round a circle in the top view. Each step: QTest::mouseMove on the viewport (the handler
// applies the handle, re-evaluates the document and uploads the re-meshed surfaces), then the
// event loop runs until the viewport's frameSwapped. Prints the median and 95th percentile of
// that time, and of its parts. Needs a display: run under xvfb-run with QT_QPA_PLATFORM=xcb.
//
//   bench_drag_latency [--steps N] [--keep MODEL.json] [--no-edges] [--no-intersection]
// --no-edges draws shaded faces without the mesh-edge overlay (to see what the edges cost);
// --no-intersection leaves the intersect operation out (to see what re-intersecting costs).
#include <QApplication>
#include <QElapsedTimer>
#include <QFile>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QtTest>
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "geometry/heap_reuse.h"
#include "main_window.h"
#include "viewport_widget.h"

using namespace shellforge;

namespace {

std::string benchModel(bool withIntersection) {
    std::string ops = R"({"op": "set_attributes", "surface": "deck", "near": [10, 10, 10],
                          "attributes": {"material": "S355", "thickness": 0.02}})";
    if (withIntersection) ops = R"({"op": "intersect", "surfaces": ["column", "deck"]}, )" + ops;
    return R"({
  "shellforge": 1, "name": "drag_bench",
  "curves": {
    "deck_s": {"type": "spline", "points": [[0, 0, 10], [20, -3, 10], [40, 0, 10]], "segments": 80},
    "deck_e": {"type": "line", "points": [[40, 0, 10], [40, 30, 10]], "segments": 50},
    "deck_n": {"type": "line", "points": [[40, 30, 10], [0, 30, 10]], "segments": 80},
    "deck_w": {"type": "line", "points": [[0, 30, 10], [0, 0, 10]], "segments": 50}
  },
  "surfaces": {
    "deck": {"type": "coons", "boundary": ["deck_s", "deck_e", "deck_n", "deck_w"]},
    "column": {"type": "cylinder", "center": [20, 15, -10], "axis": [0, 0, 1], "radius": 5,
               "height": 30, "segments": [96, 40]},
    "pontoon": {"type": "plane", "origin": [0, 10, -10], "u": [40, 0, 0], "v": [0, 10, 0],
                "segments": [60, 36]}
  },
  "materials": {"S355": {"E": 2.1e11, "nu": 0.3, "rho": 7850}},
  "operations": [)" +
           ops + R"(],
  "export": []
})";
}

// CPU seconds of every thread of this process so far.
double processCpuSeconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

double percentile(std::vector<double> v, double p) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const double rank = p * double(v.size() - 1);
    const std::size_t lo = std::size_t(std::floor(rank));
    const std::size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (rank - double(lo)) * (v[hi] - v[lo]);
}

}  // namespace

int main(int argc, char** argv) {
    shellforge::keepFreedMemoryForReuse();  // as the programs run (geometry/heap_reuse.h)
    int steps = 200;
    QString keep;
    bool noEdges = false;
    bool noIntersection = false;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--steps" && i + 1 < argc)
            steps = std::max(2, std::atoi(argv[++i]));
        else if (arg == "--keep" && i + 1 < argc)
            keep = argv[++i];
        else if (arg == "--no-edges")
            noEdges = true;
        else if (arg == "--no-intersection")
            noIntersection = true;
        else {
            std::fprintf(stderr,
                         "usage: bench_drag_latency [--steps N] [--keep MODEL.json] [--no-edges] "
                         "[--no-intersection]\n");
            return 2;
        }
    }
    QSurfaceFormat::setDefaultFormat(ViewportWidget::requestedFormat());
    int qtArgc = 1;
    char* qtArgv[] = {argv[0], nullptr};
    QApplication app(qtArgc, qtArgv);
    QApplication::setOrganizationName("ShellForgeBench");
    QApplication::setApplicationName("ShellForgeBench");

    // With the intersection if core evaluates it, else without (and say so).
    bool withIntersection = !noIntersection;
    if (withIntersection) {
        EditableDocument probe(parseModel(benchModel(true), "drag_bench.json"));
        if (!probe.evaluate()) {
            std::printf("note: intersection not evaluated (%s); benchmarking without it\n",
                        probe.error().c_str());
            withIntersection = false;
        }
    }
    QTemporaryDir dir;
    const QString path = keep.isEmpty() ? dir.filePath("drag_bench.json") : keep;
    {
        QFile f(path);
        if (!f.open(QIODevice::WriteOnly)) return 1;
        f.write(benchModel(withIntersection).c_str());
    }

    MainWindow window;
    window.setInteractive(false);
    window.show();
    if (!QTest::qWaitForWindowExposed(&window) || !window.openFile(path)) {
        std::fprintf(stderr, "bench_drag_latency: cannot show the window or open the model\n");
        return 1;
    }
    ViewportWidget* viewport = window.viewport();
    QElapsedTimer waitGl;
    waitGl.start();
    while (!viewport->isGlInitialized() && waitGl.elapsed() < 10000) QApplication::processEvents();
    if (!viewport->isGlInitialized()) {
        std::fprintf(stderr, "bench_drag_latency: no OpenGL: %s\n",
                     qPrintable(viewport->glError()));
        return 1;
    }
    // The same window and viewport whatever size the window opens at and the docks take:
    // llvmpipe composes per pixel, so runs of different layouts compare.
    window.resize(1200, 800);
    viewport->setFixedSize(640, 600);
    for (int k = 0; k < 20; ++k) QApplication::processEvents();
    window.setTool(Tool::Drag);
    if (noEdges) viewport->setDisplayStyle(DisplayStyle::Shaded);
    viewport->setStandardView(StandardView::Top);
    QTest::qWait(200);

    std::size_t faces = 0;
    for (const auto& s : window.session()->document().evaluation()->surfaces)
        faces += s.mesh.mesh().n_faces();
    int handle = -1;
    for (std::size_t i = 0; i < viewport->handles().size(); ++i) {
        const Handle& h = viewport->handles()[i];
        if (h.name == "deck_s" && h.key == "points" && h.index == 1) handle = int(i);
    }
    if (handle < 0) return 1;
    const Vec3 start = viewport->handles()[std::size_t(handle)].position;
    const ScreenPoint sp = viewport->camera().project({start.x(), start.y(), start.z()});
    const double ratio = viewport->devicePixelRatioF();
    const QPoint from(int(std::lround(sp.pixel.x / ratio)), int(std::lround(sp.pixel.y / ratio)));

    // The viewport stamps its paintGL with the steady clock; so does this.
    struct SteadyClock {
        qint64 nsecsElapsed() const {
            return std::chrono::duration_cast<std::chrono::nanoseconds>(
                       std::chrono::steady_clock::now().time_since_epoch())
                .count();
        }
    } clock;
    qint64 swapped = 0;
    quint64 swaps = 0;
    QObject::connect(viewport, &QOpenGLWidget::frameSwapped, [&] {
        swapped = clock.nsecsElapsed();
        ++swaps;
    });
    auto waitForFrame = [&](quint64 before) {
        QElapsedTimer guard;
        guard.start();
        while (swaps == before && guard.elapsed() < 5000) QApplication::processEvents();
        return swaps != before;
    };

    QTest::mousePress(viewport, Qt::LeftButton, Qt::NoModifier, from);
    waitForFrame(swaps);
    const quint64 paintsBeforeDrag = viewport->frameCount(), swapsBeforeDrag = swaps;
    const double dragCpu0 = processCpuSeconds();
    std::vector<double> latency, handler, evaluation, paint, waitPaint, compose;
    std::vector<int> meshed;
    int failures = 0;
    std::string firstError;
    const int warmup = std::min(5, steps / 4);
    for (int step = 0; step < steps + warmup; ++step) {
        // A circle of 60 logical pixels round the start, one turn over the run.
        const double a = 2.0 * 3.14159265358979 * double(step + 1) / double(steps + warmup);
        const QPoint to = from + QPoint(int(std::lround(60.0 * std::sin(a))),
                                        int(std::lround(60.0 * (1.0 - std::cos(a)))));
        const quint64 before = swaps;
        const qint64 t0 = clock.nsecsElapsed();
        QTest::mouseMove(viewport, to);
        const qint64 t1 = clock.nsecsElapsed();
        if (!waitForFrame(before)) {
            std::fprintf(stderr, "bench_drag_latency: no frame after step %d\n", step);
            return 1;
        }
        if (step < warmup) continue;
        latency.push_back(double(swapped - t0) * 1e-6);
        handler.push_back(double(t1 - t0) * 1e-6);
        paint.push_back(viewport->lastPaintMilliseconds());
        waitPaint.push_back(double(viewport->lastPaintStartNs() - t1) * 1e-6);
        compose.push_back(double(swapped - viewport->lastPaintEndNs()) * 1e-6);
        const auto& stats = window.session()->document().lastStats();
        evaluation.push_back(stats.seconds * 1e3);
        meshed.push_back(stats.surfacesMeshed);
        if (window.session()->document().hasError()) {
            ++failures;
            if (firstError.empty()) firstError = window.session()->document().error();
        }
    }
    QTest::mouseRelease(viewport, Qt::LeftButton, Qt::NoModifier, from);
    const quint64 dragPaints = viewport->frameCount() - paintsBeforeDrag, dragSwaps = swaps - swapsBeforeDrag;
    const double dragCpu = (processCpuSeconds() - dragCpu0) / double(steps + warmup);

    // For comparison: an orbit drag, which only redraws (no edit, no upload).
    std::vector<double> orbit;
    const QPoint centre = viewport->rect().center();
    QTest::mousePress(viewport, Qt::LeftButton, Qt::NoModifier, centre + QPoint(0, 200));
    const double orbitCpu0 = processCpuSeconds();
    for (int step = 0; step < std::max(steps / 2, 2); ++step) {
        const quint64 before = swaps;
        const qint64 t0 = clock.nsecsElapsed();
        QTest::mouseMove(viewport, centre + QPoint(2 * (step + 1), 200));
        if (!waitForFrame(before)) break;
        orbit.push_back(double(swapped - t0) * 1e-6);
    }
    const double orbitCpu = orbit.empty() ? 0.0 : (processCpuSeconds() - orbitCpu0) / double(orbit.size());
    QTest::mouseRelease(viewport, Qt::LeftButton, Qt::NoModifier, centre + QPoint(2 * steps, 200));

    std::printf(
        "model: %zu faces in %zu surfaces, %s intersection; viewport %dx%d device pixels (%s)\n",
        faces, window.session()->document().model().surfaces.size(),
        withIntersection ? "with" : "without", viewport->camera().width(),
        viewport->camera().height(), qPrintable(viewport->glRendererName()));
    std::printf(
        "drag of deck_s points[1]: %zu moves, %d surface(s) re-meshed per move, %d failed "
        "evaluations\n",
        latency.size(), meshed.empty() ? 0 : meshed[meshed.size() / 2], failures);
    if (!firstError.empty()) std::printf("  first failure: %s\n", firstError.c_str());
    std::printf("mouse move -> new frame:   median %6.1f ms   p95 %6.1f ms   max %6.1f ms\n",
                percentile(latency, 0.5), percentile(latency, 0.95), percentile(latency, 1.0));
    std::printf(
        "  of which event handler:  median %6.1f ms   p95 %6.1f ms (edit + evaluation + upload)\n",
        percentile(handler, 0.5), percentile(handler, 0.95));
    std::printf("  of which evaluation:     median %6.1f ms   p95 %6.1f ms\n",
                percentile(evaluation, 0.5), percentile(evaluation, 0.95));
    std::printf(
        "  then waiting for paint:  median %6.1f ms   p95 %6.1f ms (Qt's update scheduling)\n",
        percentile(waitPaint, 0.5), percentile(waitPaint, 0.95));
    std::printf(
        "  then paintGL:            median %6.1f ms   p95 %6.1f ms (commands; llvmpipe draws at "
        "the swap)\n",
        percentile(paint, 0.5), percentile(paint, 0.95));
    std::printf("  then compose + swap:     median %6.1f ms   p95 %6.1f ms\n",
                percentile(compose, 0.5), percentile(compose, 0.95));
    std::printf("orbit (redraw only):       median %6.1f ms   p95 %6.1f ms\n",
                percentile(orbit, 0.5), percentile(orbit, 0.95));
    std::printf("frames during the drag:    %llu painted, %llu swapped for %d moves\n",
                static_cast<unsigned long long>(dragPaints), static_cast<unsigned long long>(dragSwaps),
                steps + warmup);
    // CPU time of every thread (llvmpipe's too): steadier than latency on a loaded machine.
    std::printf("CPU per drag move:         %6.1f ms;  per orbit frame %6.1f ms (all threads)\n",
                dragCpu * 1e3, orbitCpu * 1e3);
    std::printf("target: median < 30 ms, p95 < 50 ms (reported, not asserted)\n");
    window.close();
    return 0;
}
