#pragma once
// The Create panel: the work plane (XY/YZ/ZX at an offset, grid spacing), the curve tools'
// state (points clicked or typed so far, segments and grading), the Coons tool's picked curves,
// and the buttons of the primitive surfaces. Each finished creation is one undoable step
// through DocumentSession::editIfItEvaluates: the document checks it as the model reader and
// evaluation check a file (EditableDocument::addCurve/addSurface, orderCoonsLoop), so a refused
// creation reports the CLI's message and leaves the model and the undo stack as they were.
//
// Clicks give points: a curve point, curve end or mesh vertex within kSnapPixels of the click,
// else the click's ray on the work plane rounded to the grid. The panel draws through the
// viewport's guides: the grid while a tool runs, the curves that bound no surface (always, so
// free curves are seen and picked), and the preview of the curve being made.
#include <QWidget>
#include <optional>
#include <string>
#include <vector>

#include "model/curve_construction.h"
#include "model/work_plane.h"
#include "scene_renderer.h"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;

namespace shellforge {

class DocumentSession;
class ViewportWidget;
struct ViewportPick;

enum class CreationKind {
    None,
    Line,
    ArcCentre,
    ArcThreePoints,
    Polyline,
    Spline,
    Bezier,
    Nurbs,
    Coons,
    Primitive,          // a primitive placed by clicks (startPlacement; creation_placement.cpp)
    WorkPlanePoints     // the work plane through three points
};

class CreationPanel : public QWidget {
    Q_OBJECT

public:
    static constexpr double kSnapPixels = 8.0;

    CreationPanel(DocumentSession* session, ViewportWidget* viewport, QWidget* parent = nullptr);

    WorkPlane workPlane() const;
    void setWorkPlane(const WorkPlane& plane);

    // Starts a tool (dropping what another had gathered); None stops.
    void start(CreationKind kind);
    CreationKind kind() const { return m_kind; }
    // What the tool asks for next (also in the panel).
    QString prompt() const;

    // Viewport input while a tool runs. A double-click adds its point and finishes a polyline
    // or spline.
    void click(const ViewportPick& pick);
    void doubleClick(const ViewportPick& pick);
    // A point clicked or typed: adds it; the curve is made as soon as the tool has what it
    // needs (line: 2 points, arcs: 3). Returns false when a creation was refused.
    bool addPoint(const Vec3& p);
    // The Coons tool: adds a picked curve; the patch is made at the fourth.
    bool addCurve(const std::string& name);
    // Polyline, spline, Bezier, NURBS (clamped uniform knots, the degree from the panel): makes
    // the curve from the points so far (Enter, Finish).
    bool finish();
    // Escape: the points or curves gathered are dropped; the tool stays.
    void cancel();

    const std::vector<Vec3>& points() const { return m_points; }
    const std::vector<std::string>& pickedCurves() const { return m_curves; }
    // The last point clicked or typed (a primitive's centre is prefilled with it).
    std::optional<Vec3> lastPoint() const { return m_lastPoint; }

    // The point a click gives (see the top of this file); nothing when it misses the plane.
    std::optional<Vec3> pointAt(const ViewportPick& pick) const;
    // The curve drawn within kSnapPixels of a pixel (device pixels), nearest first.
    std::optional<std::string> curveAt(const glm::dvec2& pixel) const;

    // Placing a primitive by clicks (core/model/primitive_placement.h gives the clicks' meaning):
    // points clicked or typed on the work plane (a cylinder's or cone's height: along the normal
    // through the centre), a live preview following the cursor; at the last point, or at Finish
    // (Enter) with fewer, primitivePlaced() hands the surface to the window, which shows the
    // values in the primitive dialog for correction and adds it as one undo step. Finish with
    // no point: primitiveRequested() (the typed dialog). Implemented in creation_placement.cpp.
    void startPlacement(SurfaceKind kind);
    SurfaceKind placingKind() const { return m_placing; }
    const std::vector<Vec3>& placedPoints() const { return m_placed; }
    // The surface the points so far and the cursor would give (the preview); nothing before the
    // first point.
    std::optional<SurfaceSpec> placementPreview() const;
    // The cursor at `pixel` (device pixels): the preview follows it.
    void hover(const glm::dvec2& pixel);
    // The work plane through three points (WorkPlanePoints: three clicks or typed points, or
    // this call): refused with workPlaneThroughPoints' message in the Messages panel, the plane
    // as it was. Returns whether the plane was set.
    bool setWorkPlaneThroughPoints(const Vec3& a, const Vec3& b, const Vec3& c);

    // The guides again (after an evaluation, a camera change, a new work plane).
    void refreshGuides();

    // A new name for an entry: prefix + the first number not in use by a curve or surface.
    std::string newName(const std::string& prefix) const;

signals:
    // A primitive's button: the window runs its dialog (MainWindow::addPrimitive).
    void primitiveRequested(SurfaceKind kind);
    // A primitive placed by clicks: the window shows its values for correction and adds it.
    void primitivePlaced(const SurfaceSpec& surface);
    void promptChanged(const QString& prompt);

private:
    bool makeCurve(CurveSpec spec, const QString& what);
    // The curve the points so far would make (polyline, spline, Bezier, NURBS), unnamed.
    CurveSpec pendingCurve() const;
    bool gathersPoints() const;  // a tool finished by Enter
    void onPointTyped();
    void updatePrompt();
    // The model's curves sampled for drawing and picking, by name (rebuilt per evaluation).
    void sampleCurves();
    // creation_placement.cpp: the Primitive and WorkPlanePoints kinds.
    void placementClick(const ViewportPick& pick);
    bool addPlacementPoint(const Vec3& p);
    bool finishPlacement();
    QString placementPrompt() const;
    void appendPlacementGuides(std::vector<GuideLines>& guides) const;
    // The point a click or the cursor gives as the placement's next point.
    std::optional<Vec3> placementPointAt(const ViewportPick& pick) const;

    DocumentSession* m_session;
    ViewportWidget* m_viewport;
    CreationKind m_kind = CreationKind::None;
    std::vector<Vec3> m_points;
    std::vector<std::string> m_curves;
    std::optional<Vec3> m_lastPoint;
    std::vector<std::pair<std::string, std::vector<Vec3>>> m_curveSamples;
    std::vector<std::string> m_freeCurves;  // bounding no surface: always drawn
    SurfaceKind m_placing = SurfaceKind::Cylinder;  // the Primitive kind's surface
    std::vector<Vec3> m_placed;                     // its points (or the plane's three)
    std::optional<Vec3> m_hoverPoint;               // the next point under the cursor
    std::optional<WorkPlaneFrame> m_frame;          // the work plane through three points

    QComboBox* m_orientation = nullptr;
    QDoubleSpinBox* m_offset = nullptr;
    QDoubleSpinBox* m_spacing = nullptr;
    QSpinBox* m_segments = nullptr;
    QSpinBox* m_degree = nullptr;  // NURBS
    QDoubleSpinBox* m_grading = nullptr;
    QLineEdit* m_pointEdit = nullptr;
    QLabel* m_prompt = nullptr;
    QLabel* m_frameLabel = nullptr;  // the three-point plane, when there is one
};

}  // namespace shellforge
