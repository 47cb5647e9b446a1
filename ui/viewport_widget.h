#pragma once
// The 3D viewport: a QOpenGLWidget that owns the camera and the scene renderer (render/) and
// turns mouse and keys into camera moves, picks and handle drags. The drawing itself, the
// picking buffers and the camera maths live in render/; the edits go to the DocumentSession.
//
// Mouse: left drag orbits, middle drag (or shift + left) pans, the wheel zooms towards the
// point under the cursor, a click picks. Pressing on a handle drags it in the plane facing
// the view through the handle, or along a world axis while X, Y or Z is held.
#include <QElapsedTimer>
#include <QImage>
#include <QOpenGLWidget>
#include <QPoint>
#include <QString>
#include <QSurfaceFormat>
#include <QTimer>
#include <optional>
#include <vector>

#include "analysis_overlay.h"
#include "camera.h"
#include "model/editable_document.h"
#include "render_scene.h"
#include "scene_renderer.h"

namespace shellforge {

class DocumentSession;

// What a click or hover found.
struct ViewportPick {
    int surface = -1;  // index into the evaluation's surfaces, -1 for none
    int region = -1;   // region id of the face under the cursor
    Vec3 world = Vec3::Zero();
    glm::dvec2 pixel{0.0};        // where, in device pixels (for picking curves near it)
    int handle = -1;              // index into handles() when a handle was under the cursor
    bool parameterSpace = false;  // picked in the (u,v) view: world is (u, v, 0)
};

enum class DisplayStyle { ShadedEdges, Shaded, Wireframe };

// A stroke drawn in sketch mode: its points in device pixels (top-left origin, as Camera
// takes them) and the camera it was drawn with.
struct SketchStroke {
    std::vector<glm::dvec2> pixels;
    Camera camera;
};

class ViewportWidget : public QOpenGLWidget {
    Q_OBJECT

public:
    explicit ViewportWidget(QWidget* parent = nullptr);
    ~ViewportWidget() override;

    // OpenGL 3.3 core, 24-bit depth. main() also installs it with
    // QSurfaceFormat::setDefaultFormat before QApplication exists, so every context Qt creates
    // (including the one the window composites with) agrees with the viewport's.
    static QSurfaceFormat requestedFormat();

    // The session whose display evaluation is shown; its evaluated() signal refreshes the
    // scene (only the surfaces whose versions changed are uploaded again).
    void setSession(DocumentSession* session);

    // True once initializeGL succeeded; glError() holds the reason when it did not.
    bool isGlInitialized() const { return m_glReady; }
    QString glError() const { return m_glError; }
    QString glVersion() const { return m_glVersion; }
    QString glRendererName() const { return m_glRenderer; }

    const Camera& camera() const { return m_camera; }
    Camera& camera() { return m_camera; }
    const RenderScene& scene() const { return m_scene; }
    const SceneRenderer& renderer() const { return m_renderer; }
    DisplayOptions& displayOptions() { return m_options; }

    // Frames the whole model (F): its surfaces and its curves (a model of curves only too).
    void fitAll();
    // Frames the sphere (centre, radius): a message's place (DocumentSession::frameOfMessage).
    // The view direction stays; the near and far planes still cover the whole model.
    void frameSphere(const Vec3& center, double radius);
    void setStandardView(StandardView view);  // and fits
    void toggleProjection();

    void setDisplayStyle(DisplayStyle style);
    DisplayStyle displayStyle() const { return m_style; }
    void setColorMode(ColorMode mode);
    ColorMode colorMode() const { return m_options.colorMode; }
    // The (u,v) mesh of surface `surface` instead of the 3D model; -1 returns to the model.
    void setParameterSpaceSurface(int surface);
    bool showsParameterSpace() const { return m_options.viewMode == ViewMode::ParameterSpace; }

    // Draggable points shown and pickable; handles are dragged only when dragging is allowed.
    void setHandles(std::vector<Handle> handles);
    const std::vector<Handle>& handles() const { return m_handles; }
    void setHandleDragEnabled(bool enabled) { m_handleDragEnabled = enabled; }

    void setSelection(int surface, int region);
    // Surfaces (scene indices) not drawn nor picked in the 3D view.
    void setHiddenSurfaces(std::vector<int> surfaces);
    const std::vector<int>& hiddenSurfaces() const { return m_options.hiddenSurfaces; }
    // The analysis overlay: supports, the pressure of load case `caseIndex` (past the last
    // case: none) and its water planes, from the session's analysisPicture, rebuilt when the
    // document's revision or the case changes (not per frame).
    void setLoadCase(std::size_t caseIndex);
    std::size_t loadCase() const { return m_loadCase; }
    void setAnalysisShown(bool shown);
    const AnalysisOverlay& analysisOverlay() const { return m_overlay; }
    // Sketching: while enabled a left drag draws a stroke (shown as it is drawn) instead of
    // orbiting, and the right button orbits; each finished stroke is emitted with its camera.
    void setSketchEnabled(bool enabled);
    bool sketchEnabled() const { return m_sketchEnabled; }
    // A 3D polyline kept on screen while sketching (the base ring drawn first); empty: none.
    void setSketchGuide(std::vector<Vec3> points, bool closed);
    const std::vector<Vec3>& sketchGuide() const { return m_sketchGuide; }
    int hoveredSurface() const { return m_options.hoveredSurface; }
    // Lines of no surface drawn over the model (the work plane's grid, free curves, a creation
    // tool's preview); uploaded on the next frame, and only when they changed.
    void setGuides(std::vector<GuideLines> guides);
    const std::vector<GuideLines>& guides() const { return m_guides; }

    // What is under a widget position (logical pixels); makes the context current.
    ViewportPick pickAt(const QPoint& position);

    // Frames completed, and the time the last paintGL took (for the latency benchmark).
    quint64 frameCount() const { return m_frames; }
    double lastPaintMilliseconds() const { return m_lastPaintMs; }
    // When the last paintGL began and ended (QElapsedTimer::msecsSinceReference clock, ns).
    qint64 lastPaintStartNs() const { return m_lastPaintStartNs; }
    qint64 lastPaintEndNs() const { return m_lastPaintEndNs; }

signals:
    // Exactly one of these per context initialization, emitted from initializeGL().
    void glInitialized(const QString& version);
    void glInitializationFailed(const QString& error);
    // A click (press and release without moving) at a pick.
    void clicked(const ViewportPick& pick);
    void cameraChanged();
    void strokeFinished(const SketchStroke& stroke);
    // Each point of a stroke as it is drawn (first: the press), in device pixels.
    void strokeExtended(const glm::dvec2& pixel, bool first);
    // Escape in sketch mode: the stroke being drawn is dropped; listeners drop the sketch.
    void sketchCancelled();
    // The creation tools' keys and double-click: Escape (when no sketch or drag took it),
    // Return/Enter, and a double-click of the left button (instead of its second click).
    void escapePressed();
    void returnPressed();
    void doubleClicked(const ViewportPick& pick);
    // The cursor moved with no button held (device pixels): the creation tools' live preview.
    void pointerMoved(const glm::dvec2& pixel);

protected:
    void initializeGL() override;
    void resizeGL(int width, int height) override;
    void paintGL() override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void mouseDoubleClickEvent(QMouseEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;
    void keyReleaseEvent(QKeyEvent* event) override;
    void leaveEvent(QEvent* event) override;

private:
    enum class Gesture { None, Pending, Orbit, Pan, DragHandle, Sketch };

    void releaseGl();
    void refreshScene();
    void refreshOverlay();
    void uploadScene();
    glm::dvec2 devicePixel(const QPointF& position) const;
    Camera& activeCamera();
    std::optional<int> handleAt(const glm::dvec2& pixel) const;
    std::optional<Vec3> dragTarget(const glm::dvec2& pixel) const;
    void drawOverlay();
    void drawSketch(QPainter& painter);
    void updateHover();
    QImage buildLegend(qreal ratio) const;
    QImage buildPressureLegend(qreal ratio) const;
    void fitParameterSpace();
    // The box of what the 3D view shows: the scene's surfaces and the display evaluation's
    // curves. False when there is nothing.
    bool shownBounds(glm::dvec3& min, glm::dvec3& max) const;

    DocumentSession* m_session = nullptr;
    Camera m_camera;
    Camera m_uvCamera;
    SceneRenderer m_renderer;
    RenderScene m_scene;
    std::vector<std::uint64_t> m_sceneVersions;  // of m_scene's surfaces, empty: not versioned
    bool m_sceneDirty = true;                    // m_scene must be uploaded as a whole
    std::vector<int> m_dirtySurfaces;            // surfaces to upload in place
    std::vector<int> m_movedSurfaces;            // ... of which only the vertices moved
    std::vector<int> m_staleSurfaces;            // uploaded positions only, rest due
    QElapsedTimer m_fullUploadClock;
    QTimer m_hoverTimer;
    QPoint m_hoverPosition;
    DisplayOptions m_options;
    AnalysisOverlay m_overlay;
    std::size_t m_loadCase = 0;
    std::uint64_t m_overlayRevision = 0;  // the document revision m_overlay is of (0: none)
    std::size_t m_overlayCase = 0;
    // m_scene's version and the one m_overlay's triangles were matched to: a case chosen
    // between an evaluation and the scene's refresh must not keep an overlay of the old scene.
    std::uint64_t m_sceneStamp = 0, m_overlayStamp = 0;
    bool m_overlayDirty = false;          // m_overlay must go to the renderer
    DisplayStyle m_style = DisplayStyle::ShadedEdges;
    std::vector<Handle> m_handles;
    bool m_handleDragEnabled = true;
    bool m_needsFit = true;

    Gesture m_gesture = Gesture::None;
    Qt::MouseButton m_pressButton = Qt::NoButton;
    QPointF m_pressPos;
    QPointF m_lastPos;
    bool m_panRequested = false;
    int m_dragHandle = -1;
    Vec3 m_dragStart = Vec3::Zero();   // the handle's position when the drag began
    Vec3 m_dragOffset = Vec3::Zero();  // handle minus the cursor's point on the drag plane
    Vec3 m_dragNormal = Vec3::UnitZ();
    int m_axisKey = 0;
    bool m_sketchEnabled = false;
    std::vector<glm::dvec2> m_strokePixels;  // the stroke being drawn
    std::vector<Vec3> m_sketchGuide;
    std::vector<GuideLines> m_guides;
    bool m_guidesDirty = false;
    bool m_sketchGuideClosed = false;  // 0, Qt::Key_X, Qt::Key_Y or Qt::Key_Z

    // Overlay images, rebuilt only when their content changes (see drawOverlay).
    QImage m_legend, m_caption, m_banner;
    QString m_legendKey, m_captionText, m_bannerText;
    QImage m_pressureLegend;
    QString m_pressureLegendKey;
    qreal m_overlayRatio = 0.0;

    bool m_glReady = false;
    QString m_glError;
    QString m_glVersion;
    QString m_glRenderer;
    quint64 m_frames = 0;
    double m_lastPaintMs = 0.0;
    qint64 m_lastPaintStartNs = 0;
    qint64 m_lastPaintEndNs = 0;
};

}  // namespace shellforge
