#include "viewport_widget.h"

#include <QElapsedTimer>
#include <QKeyEvent>
#include <QLinearGradient>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QPainter>
#include <QWheelEvent>
#include <QtDebug>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "colors.h"
#include "document_session.h"
#include "geometry/lines.h"
#include "model/message_place.h"

namespace shellforge {

namespace {

// A press that moves less than this (logical pixels) before release is a click.
constexpr double kClickSlop = 3.0;
// Handles are picked within this many logical pixels of the cursor.
constexpr double kHandlePickRadius = 9.0;
// During a drag, surfaces that only moved get their full upload (lines, face colours) at most
// this long after their vertices.
constexpr qint64 kFullUploadIntervalMs = 100;
// Hover highlighting picks at most this often (ms).
constexpr int kHoverDelayMs = 30;

glm::dvec3 toGlm(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
Vec3 toVec3(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

QColor toQColor(const Rgb& c) {
    auto byte = [](float x) { return std::clamp(int(std::lround(x * 255.0f)), 0, 255); };
    return QColor(byte(c.r), byte(c.g), byte(c.b));
}

}  // namespace

ViewportWidget::ViewportWidget(QWidget* parent) : QOpenGLWidget(parent) {
    setFormat(requestedFormat());
    setMinimumSize(64, 64);
    setMouseTracking(true);  // hover highlight
    setFocusPolicy(Qt::StrongFocus);
    m_camera.setStandardView(StandardView::Iso);
    m_hoverTimer.setSingleShot(true);
    m_hoverTimer.setInterval(kHoverDelayMs);
    connect(&m_hoverTimer, &QTimer::timeout, this, &ViewportWidget::updateHover);
}

ViewportWidget::~ViewportWidget() {
    releaseGl();
    // ~QOpenGLWidget destroys the context after this object's own part is gone; the
    // aboutToBeDestroyed connection must not call back into it then.
    if (QOpenGLContext* glContext = context()) {
        disconnect(glContext, nullptr, this, nullptr);
    }
}

QSurfaceFormat ViewportWidget::requestedFormat() {
    QSurfaceFormat format;
    format.setRenderableType(QSurfaceFormat::OpenGL);
    format.setVersion(3, 3);
    format.setProfile(QSurfaceFormat::CoreProfile);
    format.setDepthBufferSize(24);
    return format;
}

void ViewportWidget::setSession(DocumentSession* session) {
    if (m_session) disconnect(m_session, nullptr, this, nullptr);
    m_session = session;
    if (!session) return;
    connect(session, &DocumentSession::evaluated, this, &ViewportWidget::refreshScene);
    connect(session, &DocumentSession::documentReset, this, [this] {
        m_needsFit = true;
        m_options.selectedSurface = m_options.hoveredSurface = -1;
        m_options.selectedRegion = -1;
        setParameterSpaceSurface(-1);
    });
    refreshScene();
}

// --- scene ----------------------------------------------------------------------------------

void ViewportWidget::refreshScene() {
    if (!m_session) return;
    const EditableDocument& doc = m_session->document();
    const Evaluation* ev = doc.displayEvaluation();
    const bool versioned = ev && ev == doc.evaluation();
    if (!ev) {
        m_scene = RenderScene{};
        m_sceneVersions.clear();
        m_sceneDirty = true;
    } else {
        bool sameSurfaces = versioned && !m_sceneDirty &&
                            m_sceneVersions.size() == ev->surfaces.size() &&
                            m_scene.surfaces.size() == ev->surfaces.size();
        for (std::size_t i = 0; sameSurfaces && i < ev->surfaces.size(); ++i)
            sameSurfaces = m_scene.surfaces[i].name == ev->surfaces[i].name;
        if (sameSurfaces) {
            // Only what the edit recomputed is rebuilt and uploaded again.
            const auto& versions = doc.surfaceVersions();
            for (std::size_t i = 0; i < versions.size(); ++i) {
                if (versions[i] == m_sceneVersions[i]) continue;
                RenderSurface fresh = buildRenderSurface(ev->surfaces[i]);
                // A drag usually only moves vertices: then the positions go up at once and the
                // rest (lines, face colours) follows at most kFullUploadIntervalMs later, which
                // keeps llvmpipe's frame time down (re-uploading everything costs a third).
                const RenderSurface& old = m_scene.surfaces[i];
                const bool moveOnly = m_gesture == Gesture::DragHandle &&
                                      fresh.vertexCount() == old.vertexCount() &&
                                      fresh.indices == old.indices;
                m_scene.surfaces[i] = std::move(fresh);
                (moveOnly ? m_movedSurfaces : m_dirtySurfaces).push_back(int(i));
            }
            updateSceneBounds(m_scene);
            m_sceneVersions = versions;
        } else {
            m_scene = buildRenderScene(*ev);
            m_sceneVersions = versioned ? doc.surfaceVersions() : std::vector<std::uint64_t>{};
            m_sceneDirty = true;
            m_dirtySurfaces.clear();
            m_movedSurfaces.clear();
            m_staleSurfaces.clear();
        }
    }
    if (glm::dvec3 lo, hi; shownBounds(lo, hi)) m_camera.setSceneBounds(lo, hi);
    if (m_options.parameterSurface >= int(m_scene.surfaces.size())) setParameterSpaceSurface(-1);
    if (m_options.selectedSurface >= int(m_scene.surfaces.size())) setSelection(-1, -1);
    ++m_sceneStamp;  // an overlay matched to the scene before is stale now
    refreshOverlay();
    uploadScene();
    update();
}

void ViewportWidget::refreshOverlay() {
    if (!m_session) return;
    const std::uint64_t revision = m_session->document().revision();
    // A drag keeps the picture it began with (the session does not resolve the analysis per
    // step); faces it no longer matches are dropped by the renderer's size check.
    const bool current = revision == m_overlayRevision && m_loadCase == m_overlayCase && m_sceneStamp == m_overlayStamp;
    if (current || m_session->isDragging()) return;
    const AnalysisPicture* picture = m_session->analysisPicture(m_loadCase);
    m_overlay = picture ? buildAnalysisOverlay(*picture, m_scene) : AnalysisOverlay{};
    // Before the edit's evaluation there is nothing yet: asked again once it is evaluated.
    m_overlayRevision = m_session->document().isEvaluated() ? revision : 0;
    m_overlayCase = m_loadCase;
    m_overlayStamp = m_sceneStamp;
    m_overlayDirty = true;
}

void ViewportWidget::setLoadCase(std::size_t caseIndex) {
    if (caseIndex == m_loadCase) return;
    m_loadCase = caseIndex;
    refreshOverlay();
    uploadScene();
    update();
}

void ViewportWidget::setAnalysisShown(bool shown) {
    m_options.showAnalysis = shown;
    update();
}

void ViewportWidget::uploadScene() {
    if (!m_glReady) return;
    // Moved surfaces whose full upload is due (or the drag is over) join the full uploads.
    const bool fullDue = !m_fullUploadClock.isValid() ||
                         m_fullUploadClock.elapsed() >= kFullUploadIntervalMs ||
                         m_gesture != Gesture::DragHandle;
    if (fullDue && !m_staleSurfaces.empty()) {
        for (int i : m_staleSurfaces)
            if (std::find(m_dirtySurfaces.begin(), m_dirtySurfaces.end(), i) ==
                m_dirtySurfaces.end())
                m_dirtySurfaces.push_back(i);
        m_staleSurfaces.clear();
    }
    if (!m_sceneDirty && m_dirtySurfaces.empty() && m_movedSurfaces.empty() && !m_overlayDirty) return;
    // Pressures belong to the uploaded triangles: a re-uploaded surface needs them again.
    const bool overlayDue = m_overlayDirty || m_sceneDirty || !m_dirtySurfaces.empty();
    makeCurrent();
    const int count = int(m_scene.surfaces.size());
    if (m_sceneDirty) {
        m_renderer.setScene(m_scene);
        m_staleSurfaces.clear();
    } else {
        for (int i : m_movedSurfaces) {
            if (i >= count || std::find(m_dirtySurfaces.begin(), m_dirtySurfaces.end(), i) !=
                                  m_dirtySurfaces.end())
                continue;
            const RenderSurface& s = m_scene.surfaces[std::size_t(i)];
            if (m_renderer.updateSurfacePositions(i, s.positions, s.normals)) {
                if (std::find(m_staleSurfaces.begin(), m_staleSurfaces.end(), i) ==
                    m_staleSurfaces.end())
                    m_staleSurfaces.push_back(i);
            } else {
                m_renderer.updateSurface(i, s);
            }
        }
        for (int i : m_dirtySurfaces) {
            if (i >= count) continue;
            m_renderer.updateSurface(i, m_scene.surfaces[std::size_t(i)]);
            std::erase(m_staleSurfaces, i);
        }
    }
    if (overlayDue) m_renderer.setAnalysisOverlay(m_overlay);
    m_overlayDirty = false;
    doneCurrent();
    if (!m_dirtySurfaces.empty() || m_sceneDirty) m_fullUploadClock.restart();
    m_sceneDirty = false;
    m_dirtySurfaces.clear();
    m_movedSurfaces.clear();
}

bool ViewportWidget::shownBounds(glm::dvec3& min, glm::dvec3& max) const {
    bool any = !m_scene.empty();
    if (any) {
        min = m_scene.boxMin;
        max = m_scene.boxMax;
    }
    const Evaluation* ev = m_session ? m_session->document().displayEvaluation() : nullptr;
    Vec3 lo, hi;
    if (ev && curveBounds(*ev, lo, hi)) {
        const glm::dvec3 a(lo.x(), lo.y(), lo.z()), b(hi.x(), hi.y(), hi.z());
        min = any ? glm::min(min, a) : a;
        max = any ? glm::max(max, b) : b;
        any = true;
    }
    return any;
}

void ViewportWidget::fitAll() {
    glm::dvec3 lo, hi;
    if (showsParameterSpace()) {
        fitParameterSpace();
    } else if (!shownBounds(lo, hi)) {
        m_camera.fit(glm::dvec3(1.0), glm::dvec3(-1.0));
    } else {
        m_camera.fit(lo, hi);
    }
    m_needsFit = false;
    update();
    emit cameraChanged();
}

void ViewportWidget::frameSphere(const Vec3& center, double radius) {
    if (showsParameterSpace() || !(radius > 0.0) || !center.allFinite()) return;
    const glm::dvec3 c(center.x(), center.y(), center.z());
    m_camera.fit(c - glm::dvec3(radius), c + glm::dvec3(radius));
    // fit() set the near/far box to the sphere's: put the model's back, so nothing is clipped.
    glm::dvec3 lo, hi;
    if (shownBounds(lo, hi)) m_camera.setSceneBounds(glm::min(lo, c - radius), glm::max(hi, c + radius));
    m_needsFit = false;
    update();
    emit cameraChanged();
}

void ViewportWidget::setStandardView(StandardView view) {
    m_camera.setStandardView(view);
    fitAll();
}

void ViewportWidget::toggleProjection() {
    m_camera.toggleProjection();
    update();
    emit cameraChanged();
}

void ViewportWidget::setDisplayStyle(DisplayStyle style) {
    m_style = style;
    m_options.shaded = style != DisplayStyle::Wireframe;
    m_options.meshEdges = style == DisplayStyle::ShadedEdges;
    update();
}

void ViewportWidget::setColorMode(ColorMode mode) {
    m_options.colorMode = mode;
    update();
}

void ViewportWidget::setParameterSpaceSurface(int surface) {
    if (surface >= 0 && surface < int(m_scene.surfaces.size())) {
        m_options.viewMode = ViewMode::ParameterSpace;
        m_options.parameterSurface = surface;
        fitParameterSpace();
    } else {
        m_options.viewMode = ViewMode::Model;
        m_options.parameterSurface = -1;
    }
    update();
}

void ViewportWidget::fitParameterSpace() {
    const int i = m_options.parameterSurface;
    if (i < 0 || i >= int(m_scene.surfaces.size())) return;
    const RenderSurface& s = m_scene.surfaces[std::size_t(i)];
    m_uvCamera.setViewport(m_camera.width(), m_camera.height());
    if (s.uvMin.x <= s.uvMax.x)
        m_uvCamera.fit2D(s.uvMin, s.uvMax);
    else
        m_uvCamera.fit2D(glm::dvec2(0.0), glm::dvec2(1.0));
}

void ViewportWidget::setHandles(std::vector<Handle> handles) {
    m_handles = std::move(handles);
    m_options.handles.clear();
    for (const auto& h : m_handles) m_options.handles.push_back(toGlm(h.position));
    if (m_options.activeHandle >= int(m_handles.size())) m_options.activeHandle = -1;
    update();
}

void ViewportWidget::setSelection(int surface, int region) {
    m_options.selectedSurface = surface;
    m_options.selectedRegion = surface >= 0 ? region : -1;
    update();
}

void ViewportWidget::setHiddenSurfaces(std::vector<int> surfaces) {
    if (surfaces == m_options.hiddenSurfaces) return;
    m_options.hiddenSurfaces = std::move(surfaces);
    update();
}

Camera& ViewportWidget::activeCamera() { return showsParameterSpace() ? m_uvCamera : m_camera; }

glm::dvec2 ViewportWidget::devicePixel(const QPointF& position) const {
    const double ratio = devicePixelRatioF();
    return {position.x() * ratio, position.y() * ratio};
}

// --- picking --------------------------------------------------------------------------------

std::optional<int> ViewportWidget::handleAt(const glm::dvec2& pixel) const {
    if (showsParameterSpace() || m_options.handles.empty()) return std::nullopt;
    return nearestHandle(m_camera, pixel, m_options.handles,
                         kHandlePickRadius * devicePixelRatioF());
}

ViewportPick ViewportWidget::pickAt(const QPoint& position) {
    ViewportPick pick;
    pick.parameterSpace = showsParameterSpace();
    const glm::dvec2 pixel = devicePixel(position);
    pick.pixel = pixel;
    if (const auto h = handleAt(pixel)) {
        pick.handle = *h;
        pick.world = m_handles[std::size_t(*h)].position;
    }
    if (!m_glReady) return pick;
    makeCurrent();
    const auto hit = m_renderer.renderPick(activeCamera(), int(std::floor(pixel.x)),
                                           int(std::floor(pixel.y)), m_options);
    doneCurrent();
    if (hit) {
        pick.surface = hit->surface;
        pick.region = hit->region;
        if (pick.handle < 0) pick.world = toVec3(hit->world);
    }
    return pick;
}

// The handle's new position for the cursor at `pixel`: on the plane through the handle facing
// the view (as it was when the drag began), or on the held axis through the start position.
std::optional<Vec3> ViewportWidget::dragTarget(const glm::dvec2& pixel) const {
    const Ray ray = m_camera.rayThrough(pixel);
    const Vec3 o = toVec3(ray.origin), d = toVec3(ray.direction);
    if (m_axisKey != 0) {
        const Vec3 e = m_axisKey == Qt::Key_X   ? Vec3::UnitX()
                       : m_axisKey == Qt::Key_Y ? Vec3::UnitY()
                                                : Vec3::UnitZ();
        // Closest points of the axis line and the ray: the handle follows the cursor along
        // the axis as drawn on screen.
        const LineClosestPoints closest = closestPointsOfLines(m_dragStart, e, o, d);
        if (closest.parallel) return std::nullopt;  // the axis points at the eye
        return m_dragStart + closest.s * e;
    }
    const double along = m_dragNormal.dot(d);
    if (std::abs(along) < 1e-9) return std::nullopt;
    const double t = m_dragNormal.dot(m_dragStart - o) / along;
    if (!(t > 0.0)) return std::nullopt;
    return o + t * d + m_dragOffset;
}

// --- GL -------------------------------------------------------------------------------------

void ViewportWidget::initializeGL() {
    // Qt recreates the context when the widget moves to another top-level window; the old
    // context's objects must be freed before it goes, and initializeGL runs again after.
    connect(context(), &QOpenGLContext::aboutToBeDestroyed, this, &ViewportWidget::releaseGl,
            Qt::UniqueConnection);
    std::string error;
    if (!m_renderer.initialize(&error)) {
        m_glReady = false;
        m_glError = QString::fromStdString(error);
        qCritical().noquote() << "OpenGL initialization failed:" << m_glError;
        emit glInitializationFailed(m_glError);
        return;
    }
    m_glReady = true;
    m_glError.clear();
    m_glVersion = QString::fromStdString(m_renderer.glVersion());
    m_glRenderer = QString::fromStdString(m_renderer.glRenderer());
    m_sceneDirty = true;
    uploadScene();
    emit glInitialized(m_glVersion);
}

void ViewportWidget::resizeGL(int width, int height) {
    // Qt passes logical pixels; the framebuffer is larger on high-DPI screens.
    const qreal ratio = devicePixelRatioF();
    m_camera.setViewport(qRound(width * ratio), qRound(height * ratio));
    m_uvCamera.setViewport(qRound(width * ratio), qRound(height * ratio));
    if (showsParameterSpace()) fitParameterSpace();
}

void ViewportWidget::paintGL() {
    if (!m_glReady) return;  // the error was reported once, from initializeGL
    QElapsedTimer timer;
    timer.start();
    m_lastPaintStartNs = std::chrono::duration_cast<std::chrono::nanoseconds>(
                             std::chrono::steady_clock::now().time_since_epoch())
                             .count();
    const qreal ratio = devicePixelRatioF();
    m_camera.setViewport(qRound(width() * ratio), qRound(height() * ratio));
    m_uvCamera.setViewport(m_camera.width(), m_camera.height());
    glm::dvec3 shownMin, shownMax;
    if (m_needsFit && shownBounds(shownMin, shownMax)) fitAll();
    uploadScene();
    if (m_guidesDirty) {
        m_renderer.setGuides(m_guides);
        m_guidesDirty = false;
    }
    if (showsParameterSpace()) {
        // Handles are 3D points: in the (u,v) view they would land anywhere.
        DisplayOptions flat = m_options;
        flat.handles.clear();
        m_renderer.render(m_uvCamera, flat);
    } else {
        m_renderer.render(m_camera, m_options);
    }
    drawOverlay();
    ++m_frames;
    m_lastPaintMs = double(timer.nsecsElapsed()) * 1e-6;
    m_lastPaintEndNs = m_lastPaintStartNs + timer.nsecsElapsed();
}

void ViewportWidget::setGuides(std::vector<GuideLines> guides) {
    auto same = [](const GuideLines& a, const GuideLines& b) {
        return a.strips == b.strips && a.color.r == b.color.r && a.color.g == b.color.g && a.color.b == b.color.b &&
               a.widthPx == b.widthPx && a.depthTested == b.depthTested;
    };
    if (guides.size() == m_guides.size() && std::equal(guides.begin(), guides.end(), m_guides.begin(), same)) return;
    m_guides = std::move(guides);
    m_guidesDirty = true;
    update();
}

void ViewportWidget::setSketchEnabled(bool enabled) {
    m_sketchEnabled = enabled;
    if (!enabled && m_gesture == Gesture::Sketch) m_gesture = Gesture::None;
    if (!enabled) m_strokePixels.clear();
    setCursor(enabled ? Qt::CrossCursor : Qt::ArrowCursor);
    update();
}

void ViewportWidget::setSketchGuide(std::vector<Vec3> points, bool closed) {
    m_sketchGuide = std::move(points);
    m_sketchGuideClosed = closed;
    update();
}

// The stroke being drawn and the guide, as 2D lines over the picture (logical pixels).
void ViewportWidget::drawSketch(QPainter& painter) {
    const qreal ratio = devicePixelRatioF();
    painter.setRenderHint(QPainter::Antialiasing);
    if (!m_sketchGuide.empty() && !showsParameterSpace()) {
        QPolygonF guide;
        bool visible = true;
        for (const Vec3& p : m_sketchGuide) {
            const ScreenPoint sp = m_camera.project({p.x(), p.y(), p.z()});
            visible = visible && sp.inFront;
            guide << QPointF(sp.pixel.x / ratio, sp.pixel.y / ratio);
        }
        if (visible) {
            painter.setPen(QPen(QColor(255, 200, 40), 2.5));
            if (m_sketchGuideClosed)
                painter.drawPolygon(guide);
            else
                painter.drawPolyline(guide);
        }
    }
    if (!m_strokePixels.empty()) {
        QPolygonF stroke;
        for (const glm::dvec2& p : m_strokePixels) stroke << QPointF(p.x / ratio, p.y / ratio);
        painter.setPen(QPen(QColor(255, 120, 20), 2.5));
        painter.drawPolyline(stroke);
    }
}

void ViewportWidget::releaseGl() {
    if (!m_glReady) return;
    makeCurrent();
    m_renderer.release();
    doneCurrent();
    m_glReady = false;
    m_sceneDirty = true;
    m_guidesDirty = true;  // the new context has none
}

namespace {

// Text is drawn into images with the raster engine and only the images go through the GL
// paint engine: a GL glyph cache would be tied to fonts that Qt Charts keeps in statics, which
// are destroyed after the GL context at exit (and crash there).
QImage makeOverlayImage(const QSize& size, qreal ratio) {
    QImage image((QSizeF(size) * ratio).toSize(), QImage::Format_ARGB32_Premultiplied);
    image.setDevicePixelRatio(ratio);
    image.fill(Qt::transparent);
    return image;
}

QFont overlayFont() {
    QFont font;
    font.setPointSizeF(9.0);
    return font;
}

QImage textBox(const QString& text, const QColor& background, qreal ratio) {
    const QFontMetrics metrics(overlayFont());
    const QSize size(metrics.horizontalAdvance(text) + 16, metrics.height() + 8);
    QImage image = makeOverlayImage(size, ratio);
    QPainter painter(&image);
    painter.setFont(overlayFont());
    painter.fillRect(QRect(QPoint(0, 0), size), background);
    painter.setPen(Qt::white);
    painter.drawText(QRect(QPoint(0, 0), size), Qt::AlignCenter, text);
    return image;
}

}  // namespace

// The legend of the colour mode, a caption in the parameter-space view and a banner while the
// model fails to evaluate. The images are rebuilt only when what they show changes, so a frame
// uploads no texture (the GL paint engine caches images by their cache key).
void ViewportWidget::drawOverlay() {
    const qreal ratio = devicePixelRatioF();
    const int pad = 8;
    QString caption, banner;
    if (showsParameterSpace() && m_options.parameterSurface < int(m_scene.surfaces.size()))
        caption = tr("Parameter space of %1 (u right, v up)")
                      .arg(QString::fromStdString(
                          m_scene.surfaces[std::size_t(m_options.parameterSurface)].name));
    if (m_session && m_session->document().hasError())
        banner = m_session->document().evaluation()
                     ? tr("Evaluation failed: showing the last good result (see Messages)")
                     : tr("Evaluation failed (see Messages)");
    if (caption != m_captionText || ratio != m_overlayRatio) {
        m_captionText = caption;
        m_caption = caption.isEmpty() ? QImage() : textBox(caption, QColor(0, 0, 0, 140), ratio);
    }
    if (banner != m_bannerText || ratio != m_overlayRatio) {
        m_bannerText = banner;
        m_banner = banner.isEmpty() ? QImage() : textBox(banner, QColor(150, 20, 30, 220), ratio);
    }

    QString legendKey = QString::number(int(m_options.colorMode)) + "|" + QString::number(ratio);
    if (m_options.colorMode == ColorMode::Surface) {
        for (const auto& s : m_scene.surfaces) legendKey += "|" + QString::fromStdString(s.name);
        for (int hidden : m_options.hiddenSurfaces) legendKey += "|h" + QString::number(hidden);
    }
    if (m_options.colorMode == ColorMode::Region) {
        int regions = 0;
        for (const auto& s : m_scene.surfaces) regions = std::max(regions, s.regionCount);
        legendKey += "|" + QString::number(regions);
    }
    if (m_scene.surfaces.empty() || showsParameterSpace()) legendKey = "none";
    if (legendKey != m_legendKey) {
        m_legendKey = legendKey;
        m_legend = legendKey == "none" ? QImage() : buildLegend(ratio);
    }
    const bool pressure = m_options.showAnalysis && m_overlay.maxPressure > 0.0 && !showsParameterSpace();
    const QString pressureKey = pressure ? QString::number(m_overlay.maxPressure, 'g', 6) + "|" + QString::number(ratio) : QString();
    if (pressureKey != m_pressureLegendKey) {
        m_pressureLegendKey = pressureKey;
        m_pressureLegend = pressure ? buildPressureLegend(ratio) : QImage();
    }
    m_overlayRatio = ratio;

    const bool sketch = !m_strokePixels.empty() || !m_sketchGuide.empty();
    if (m_caption.isNull() && m_banner.isNull() && m_legend.isNull() && m_pressureLegend.isNull() && !sketch) return;
    QPainter painter(this);
    if (sketch) drawSketch(painter);
    if (!m_caption.isNull()) painter.drawImage(QPoint(pad, pad), m_caption);
    if (!m_banner.isNull())
        painter.drawImage(QPoint(pad, height() - pad - int(m_banner.height() / ratio)), m_banner);
    if (!m_legend.isNull())
        painter.drawImage(QPoint(width() - pad - int(m_legend.width() / ratio), pad), m_legend);
    if (!m_pressureLegend.isNull()) {
        const int top = pad + (m_legend.isNull() ? 0 : int(m_legend.height() / ratio) + pad);
        painter.drawImage(QPoint(width() - pad - int(m_pressureLegend.width() / ratio), top), m_pressureLegend);
    }
}

// The diverging pressure map from -max to +max of the load case shown.
QImage ViewportWidget::buildPressureLegend(qreal ratio) const {
    const QFont font = overlayFont();
    const QFontMetrics metrics(font);
    const double max = m_overlay.maxPressure;
    const QStringList labels = {"+" + QString::number(max, 'g', 3), "0", QString::number(-max, 'g', 3)};
    int labelWidth = metrics.horizontalAdvance(tr("pressure"));
    for (const QString& l : labels) labelWidth = std::max(labelWidth, metrics.horizontalAdvance(l) + 26);
    const int barWidth = 16, barHeight = 120, lineHeight = metrics.height();
    const QSize size(labelWidth + 14, barHeight + lineHeight + 16);
    QImage image = makeOverlayImage(size, ratio);
    QPainter painter(&image);
    painter.setFont(font);
    painter.fillRect(QRect(QPoint(0, 0), size), QColor(0, 0, 0, 120));
    painter.setPen(Qt::white);
    painter.drawText(6, 4 + metrics.ascent(), tr("pressure"));
    const int x = 6, y = lineHeight + 8;
    QLinearGradient gradient(0, y + barHeight, 0, y);  // -max at the bottom
    gradient.setColorAt(0.0, toQColor(kPressureNegative));
    gradient.setColorAt(0.5, toQColor(kPressureZero));
    gradient.setColorAt(1.0, toQColor(kPressurePositive));
    painter.fillRect(QRect(x, y, barWidth, barHeight), gradient);
    for (int i = 0; i < 3; ++i) {
        const int ty = y + i * barHeight / 2;
        painter.drawLine(x + barWidth, ty, x + barWidth + 3, ty);
        painter.drawText(x + barWidth + 8, ty + metrics.ascent() / 2 - 1, labels[i]);
    }
    return image;
}

QImage ViewportWidget::buildLegend(qreal ratio) const {
    const QFont font = overlayFont();
    const QFontMetrics metrics(font);
    const int lineHeight = metrics.height();
    if (m_options.colorMode == ColorMode::MetricLength) {
        // d = worst |log2 l| of a face's edges; the labels say how far off that is: 2^d.
        const int barWidth = 16, barHeight = 200;
        const QString title = tr("edge length / size");
        const int labelWidth = metrics.horizontalAdvance(QString::fromUtf8("\u00d7 2.00 or \u00f7 2.00")) + 8;
        const QSize size(std::max(barWidth + labelWidth + 16, metrics.horizontalAdvance(title) + 12),
                         barHeight + 2 * lineHeight + 28);
        QImage image = makeOverlayImage(size, ratio);
        QPainter painter(&image);
        painter.setFont(font);
        painter.fillRect(QRect(QPoint(0, 0), size), QColor(0, 0, 0, 120));
        painter.setPen(Qt::white);
        painter.drawText(6, 4 + metrics.ascent(), title);
        // The top tick's label is centred on the bar's top: clear of the title.
        const int x = 6, y = lineHeight + 8 + lineHeight / 2;
        QLinearGradient gradient(0, y, 0, y + barHeight);  // d = 0 at the top
        for (const auto& tick : metricDeviationLegend()) gradient.setColorAt(tick.value, toQColor(tick.color));
        painter.fillRect(QRect(x, y, barWidth, barHeight), gradient);
        for (const auto& tick : metricDeviationLegend()) {
            const int ty = y + int(std::lround(tick.value * barHeight));
            const QString factor = QString::number(std::exp2(double(tick.value)), 'f', 2);
            const QString text = tick.value == 0.0f ? tr("1 (as wanted)")
                                                    : QString::fromUtf8("\u00d7 %1 or \u00f7 %1").arg(factor);
            painter.drawLine(x + barWidth, ty, x + barWidth + 3, ty);
            painter.drawText(x + barWidth + 5, ty + metrics.ascent() / 2 - 1, text);
        }
        painter.fillRect(QRect(x, y + barHeight + 6, barWidth, lineHeight - 4), toQColor(kNoSizeFieldColor));
        painter.drawText(x + barWidth + 5, y + barHeight + 6 + metrics.ascent() - 2, tr("no size field"));
        return image;
    }
    if (m_options.colorMode == ColorMode::Quality) {
        const int barWidth = 16, barHeight = 200;
        const int labelWidth = metrics.horizontalAdvance("0.00") + 8;
        const QSize size(barWidth + labelWidth + 16, barHeight + lineHeight + 16);
        QImage image = makeOverlayImage(size, ratio);
        QPainter painter(&image);
        painter.setFont(font);
        painter.fillRect(QRect(QPoint(0, 0), size), QColor(0, 0, 0, 120));
        painter.setPen(Qt::white);
        painter.drawText(6, 4 + metrics.ascent(), tr("alpha"));
        const int x = 6, y = lineHeight + 8;
        QLinearGradient gradient(0, y + barHeight, 0, y);  // alpha 0 at the bottom
        for (const auto& tick : qualityLegend())
            gradient.setColorAt(tick.value, toQColor(tick.color));
        painter.fillRect(QRect(x, y, barWidth, barHeight), gradient);
        for (const auto& tick : qualityLegend()) {
            const int ty = y + int(std::lround((1.0 - tick.value) * barHeight));
            painter.drawLine(x + barWidth, ty, x + barWidth + 3, ty);
            painter.drawText(x + barWidth + 5, ty + metrics.ascent() / 2 - 1,
                             QString::number(tick.value, 'f', 2));
        }
        return image;
    }
    QStringList labels;
    std::vector<QColor> colors;
    if (m_options.colorMode == ColorMode::Surface) {
        for (std::size_t i = 0; i < m_scene.surfaces.size() && i < 16; ++i) {
            const bool hidden = std::find(m_options.hiddenSurfaces.begin(), m_options.hiddenSurfaces.end(), int(i)) !=
                                m_options.hiddenSurfaces.end();
            labels << QString::fromStdString(m_scene.surfaces[i].name) + (hidden ? tr(" (hidden)") : QString());
            colors.push_back(toQColor(surfaceColor(int(i))));
        }
    } else {
        int regions = 0;
        for (const auto& s : m_scene.surfaces) regions = std::max(regions, s.regionCount);
        for (int r = 0; r < std::min(regions, 16); ++r) {
            labels << tr("region %1").arg(r);
            colors.push_back(toQColor(regionColor(r)));
        }
    }
    int textWidth = 0;
    for (const auto& l : labels) textWidth = std::max(textWidth, metrics.horizontalAdvance(l));
    const int swatch = lineHeight - 4;
    const QSize size(textWidth + swatch + 18, int(labels.size()) * lineHeight + 8);
    QImage image = makeOverlayImage(size, ratio);
    QPainter painter(&image);
    painter.setFont(font);
    painter.fillRect(QRect(QPoint(0, 0), size), QColor(0, 0, 0, 120));
    for (int i = 0; i < int(labels.size()); ++i) {
        const int y = 4 + i * lineHeight;
        painter.fillRect(QRect(6, y + 2, swatch, swatch), colors[std::size_t(i)]);
        painter.setPen(Qt::white);
        painter.drawText(12 + swatch, y + metrics.ascent(), labels[i]);
    }
    return image;
}

// --- input ----------------------------------------------------------------------------------

void ViewportWidget::mousePressEvent(QMouseEvent* event) {
    m_pressPos = m_lastPos = event->position();
    m_pressButton = event->button();
    const bool shift = event->modifiers() & Qt::ShiftModifier;
    const glm::dvec2 pixel = devicePixel(event->position());
    if (event->button() == Qt::LeftButton && !shift && m_handleDragEnabled && m_session) {
        if (const auto h = handleAt(pixel)) {
            m_gesture = Gesture::DragHandle;
            m_dragHandle = *h;
            m_dragStart = m_handles[std::size_t(*h)].position;
            m_dragNormal = toVec3(m_camera.forward());
            m_dragOffset = Vec3::Zero();
            m_dragOffset = m_dragStart - dragTarget(pixel).value_or(m_dragStart);
            m_options.activeHandle = *h;
            m_session->beginDrag(m_handles[std::size_t(*h)]);
            update();
            return;
        }
    }
    if (event->button() == Qt::LeftButton && !shift && m_sketchEnabled && !showsParameterSpace()) {
        m_gesture = Gesture::Sketch;
        m_strokePixels.assign(1, pixel);
        update();
        emit strokeExtended(pixel, true);
        return;
    }
    m_gesture = Gesture::Pending;
    m_panRequested =
        event->button() == Qt::MiddleButton || (event->button() == Qt::LeftButton && shift);
}

void ViewportWidget::mouseMoveEvent(QMouseEvent* event) {
    const QPointF position = event->position();
    const double ratio = devicePixelRatioF();
    const QPointF delta = position - m_lastPos;
    m_lastPos = position;
    if (m_gesture == Gesture::DragHandle) {
        if (const auto target = dragTarget(devicePixel(position))) m_session->dragTo(*target);
        return;
    }
    if (m_gesture == Gesture::Sketch) {
        // Points closer than 2 device pixels add nothing but noise to a stroke.
        const glm::dvec2 pixel = devicePixel(position);
        if (glm::length(pixel - m_strokePixels.back()) >= 2.0) {
            m_strokePixels.push_back(pixel);
            update();
            emit strokeExtended(pixel, false);
        }
        return;
    }
    if (m_gesture == Gesture::Pending && event->buttons() != Qt::NoButton) {
        const QPointF moved = position - m_pressPos;
        if (std::abs(moved.x()) + std::abs(moved.y()) < kClickSlop) return;
        // In the (u,v) view there is nothing to orbit: every drag pans.
        if (m_pressButton == Qt::LeftButton || m_pressButton == Qt::MiddleButton ||
            (m_sketchEnabled && m_pressButton == Qt::RightButton))
            m_gesture = m_panRequested || showsParameterSpace() ? Gesture::Pan : Gesture::Orbit;
        else
            m_gesture = Gesture::None;
        // The motion so far counts too, so the view does not lag behind the cursor.
        const QPointF all = position - m_pressPos;
        if (m_gesture == Gesture::Orbit) m_camera.orbit(all.x() * ratio, all.y() * ratio);
        if (m_gesture == Gesture::Pan) activeCamera().pan(all.x() * ratio, all.y() * ratio);
        update();
        emit cameraChanged();
        return;
    }
    if (m_gesture == Gesture::Orbit) {
        m_camera.orbit(delta.x() * ratio, delta.y() * ratio);
        update();
        emit cameraChanged();
        return;
    }
    if (m_gesture == Gesture::Pan) {
        activeCamera().pan(delta.x() * ratio, delta.y() * ratio);
        update();
        emit cameraChanged();
        return;
    }
    if (event->buttons() == Qt::NoButton) emit pointerMoved(devicePixel(position));
    if (event->buttons() == Qt::NoButton && m_glReady) {
        // A pick renders the scene once more: on a large model doing it for every move event
        // would make the cursor lag, so it runs when the cursor has paused for a moment.
        m_hoverPosition = position.toPoint();
        if (!m_hoverTimer.isActive()) m_hoverTimer.start();
    }
}

void ViewportWidget::updateHover() {
    if (!m_glReady || m_gesture != Gesture::None || !rect().contains(m_hoverPosition)) return;
    const ViewportPick pick = pickAt(m_hoverPosition);
    const int hovered = pick.handle >= 0 ? -1 : pick.surface;
    const int activeHandle = pick.handle;
    if (hovered != m_options.hoveredSurface || activeHandle != m_options.activeHandle) {
        m_options.hoveredSurface = hovered;
        m_options.activeHandle = activeHandle;
        update();
    }
}

void ViewportWidget::mouseReleaseEvent(QMouseEvent* event) {
    const Gesture gesture = m_gesture;
    m_gesture = Gesture::None;
    if (gesture == Gesture::DragHandle) {
        m_session->endDrag();
        m_options.activeHandle = -1;
        m_dragHandle = -1;
        refreshOverlay();  // the analysis where the drag ended
        uploadScene();  // what only moved during the drag gets its lines and colours now
        update();
        return;
    }
    if (gesture == Gesture::Sketch) {
        SketchStroke stroke{std::move(m_strokePixels), m_camera};
        const glm::dvec2 last = devicePixel(event->position());
        if (glm::length(last - stroke.pixels.back()) > 0.0) {
            stroke.pixels.push_back(last);
            emit strokeExtended(last, false);
        }
        m_strokePixels.clear();
        update();
        emit strokeFinished(stroke);
        return;
    }
    if (gesture == Gesture::Pending && event->button() == m_pressButton) {
        emit clicked(pickAt(event->position().toPoint()));
    }
}

void ViewportWidget::wheelEvent(QWheelEvent* event) {
    const double steps = event->angleDelta().y() / 120.0;
    if (steps == 0.0) return;
    const glm::dvec2 pixel = devicePixel(event->position());
    std::optional<glm::dvec3> anchor;
    if (!showsParameterSpace() && m_glReady) {
        makeCurrent();
        const auto hit = m_renderer.renderPick(m_camera, int(pixel.x), int(pixel.y), m_options);
        doneCurrent();
        if (hit) anchor = hit->world;
    }
    activeCamera().zoomAt(pixel, steps, anchor);
    update();
    emit cameraChanged();
    event->accept();
}

void ViewportWidget::mouseDoubleClickEvent(QMouseEvent* event) {
    if (event->button() != Qt::LeftButton || m_sketchEnabled) {
        QOpenGLWidget::mouseDoubleClickEvent(event);  // a press, as before
        return;
    }
    // The release that follows is no click: the double-click replaces the second one.
    m_gesture = Gesture::None;
    emit doubleClicked(pickAt(event->position().toPoint()));
}

void ViewportWidget::keyPressEvent(QKeyEvent* event) {
    const int key = event->key();
    if (key == Qt::Key_X || key == Qt::Key_Y || key == Qt::Key_Z) {
        if (!event->isAutoRepeat()) m_axisKey = key;
        return;
    }
    if (key == Qt::Key_Escape && m_sketchEnabled) {
        if (m_gesture == Gesture::Sketch) m_gesture = Gesture::None;
        m_strokePixels.clear();
        update();
        emit sketchCancelled();
        return;
    }
    if (key == Qt::Key_Escape && m_gesture == Gesture::DragHandle) {
        m_gesture = Gesture::None;
        m_options.activeHandle = -1;
        m_session->cancelDrag();
        return;
    }
    if (key == Qt::Key_F) {
        fitAll();
        return;
    }
    if (key == Qt::Key_Escape) {
        emit escapePressed();
        return;
    }
    if (key == Qt::Key_Return || key == Qt::Key_Enter) {
        emit returnPressed();
        return;
    }
    QOpenGLWidget::keyPressEvent(event);
}

void ViewportWidget::keyReleaseEvent(QKeyEvent* event) {
    if (!event->isAutoRepeat() && event->key() == m_axisKey) {
        m_axisKey = 0;
        return;
    }
    QOpenGLWidget::keyReleaseEvent(event);
}

void ViewportWidget::leaveEvent(QEvent* event) {
    if (m_options.hoveredSurface >= 0 && m_gesture == Gesture::None) {
        m_options.hoveredSurface = -1;
        update();
    }
    QOpenGLWidget::leaveEvent(event);
}

}  // namespace shellforge
