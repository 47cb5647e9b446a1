#include "creation_panel.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>
#include <cmath>

#include "document_session.h"
#include "geometry/format.h"
#include "model/coons_loop.h"
#include "viewport_widget.h"

namespace shellforge {

namespace {

QString qs(const std::string& s) { return QString::fromStdString(s); }

constexpr Rgb kGridColor{0.62f, 0.64f, 0.70f};
constexpr Rgb kFreeCurveColor{0.10f, 0.35f, 0.85f};
constexpr Rgb kPreviewColor{1.00f, 0.55f, 0.10f};
constexpr Rgb kPickedColor{0.95f, 0.20f, 0.55f};

glm::dvec3 g(const Vec3& p) { return {p.x(), p.y(), p.z()}; }

// Curve samples for drawing and picking: fine enough that a polyline of them is within a pixel
// of the curve at any sensible zoom.
constexpr int kCurveSamples = 64;

}  // namespace

CreationPanel::CreationPanel(DocumentSession* session, ViewportWidget* viewport, QWidget* parent)
    : QWidget(parent), m_session(session), m_viewport(viewport) {
    auto* layout = new QVBoxLayout(this);

    auto* planeBox = new QGroupBox(tr("Work plane"), this);
    auto* planeForm = new QFormLayout(planeBox);
    m_orientation = new QComboBox(planeBox);
    m_orientation->setObjectName("workPlaneOrientation");
    m_orientation->addItems({"XY", "YZ", "ZX"});
    m_offset = new QDoubleSpinBox(planeBox);
    m_offset->setObjectName("workPlaneOffset");
    m_offset->setRange(-1e9, 1e9);
    m_offset->setDecimals(4);
    m_spacing = new QDoubleSpinBox(planeBox);
    m_spacing->setObjectName("gridSpacing");
    m_spacing->setRange(1e-6, 1e9);
    m_spacing->setDecimals(4);
    m_spacing->setValue(1.0);
    planeForm->addRow(tr("Plane"), m_orientation);
    planeForm->addRow(tr("Offset"), m_offset);
    planeForm->addRow(tr("Grid"), m_spacing);
    auto* threePoints = new QPushButton(tr("Through 3 points"), planeBox);
    threePoints->setObjectName("workPlaneThreePoints");
    threePoints->setToolTip(tr("Origin at the first point, u axis toward the second, the third "
                               "on the plane"));
    m_frameLabel = new QLabel(planeBox);
    m_frameLabel->setObjectName("workPlaneFrame");
    m_frameLabel->setWordWrap(true);
    planeForm->addRow(threePoints);
    planeForm->addRow(m_frameLabel);
    layout->addWidget(planeBox);
    connect(threePoints, &QPushButton::clicked, this,
            [this] { start(CreationKind::WorkPlanePoints); });
    for (auto* box : {m_offset, m_spacing})
        connect(box, &QDoubleSpinBox::valueChanged, this, &CreationPanel::refreshGuides);
    connect(m_orientation, &QComboBox::currentIndexChanged, this, &CreationPanel::refreshGuides);
    // Choosing a coordinate plane or an offset leaves the three-point plane.
    connect(m_offset, &QDoubleSpinBox::valueChanged, this, [this] {
        m_frame.reset();
        m_frameLabel->clear();
    });
    connect(m_orientation, &QComboBox::activated, this, [this] {
        m_frame.reset();
        m_frameLabel->clear();
        refreshGuides();
    });

    auto* curveBox = new QGroupBox(tr("Curve"), this);
    auto* curveForm = new QFormLayout(curveBox);
    m_segments = new QSpinBox(curveBox);
    m_segments->setObjectName("creationSegments");
    m_segments->setRange(1, 100000);
    m_segments->setValue(8);
    m_grading = new QDoubleSpinBox(curveBox);
    m_grading->setObjectName("creationGrading");
    m_grading->setRange(1e-3, 1e3);
    m_grading->setDecimals(3);
    m_grading->setValue(1.0);
    m_grading->setToolTip(tr("Last segment length / first segment length"));
    m_degree = new QSpinBox(curveBox);
    m_degree->setObjectName("creationDegree");
    m_degree->setRange(1, 9);
    m_degree->setValue(3);
    m_degree->setToolTip(tr("Degree of a NURBS curve (clamped uniform knots)"));
    m_pointEdit = new QLineEdit(curveBox);
    m_pointEdit->setObjectName("creationPoint");
    m_pointEdit->setPlaceholderText(tr("x, y, z  (Enter adds; empty Enter finishes)"));
    curveForm->addRow(tr("Segments"), m_segments);
    curveForm->addRow(tr("Grading"), m_grading);
    curveForm->addRow(tr("NURBS degree"), m_degree);
    curveForm->addRow(tr("Point"), m_pointEdit);
    auto* buttons = new QHBoxLayout;
    auto* finishButton = new QPushButton(tr("Finish"), curveBox);
    finishButton->setObjectName("creationFinish");
    auto* cancelButton = new QPushButton(tr("Cancel"), curveBox);
    cancelButton->setObjectName("creationCancel");
    buttons->addWidget(finishButton);
    buttons->addWidget(cancelButton);
    curveForm->addRow(buttons);
    layout->addWidget(curveBox);
    connect(m_pointEdit, &QLineEdit::returnPressed, this, &CreationPanel::onPointTyped);
    connect(finishButton, &QPushButton::clicked, this, [this] { finish(); });
    connect(cancelButton, &QPushButton::clicked, this, &CreationPanel::cancel);

    auto* surfaceBox = new QGroupBox(tr("Surfaces"), this);
    auto* surfaceGrid = new QGridLayout(surfaceBox);
    const std::pair<SurfaceKind, QString> primitives[] = {
        {SurfaceKind::Plane, tr("Plane...")},
        {SurfaceKind::Cylinder, tr("Cylinder...")},
        {SurfaceKind::Cone, tr("Cone...")},
        {SurfaceKind::Sphere, tr("Sphere...")},
        {SurfaceKind::Torus, tr("Torus...")}};
    int cell = 0;
    for (const auto& [kind, text] : primitives) {
        auto* b = new QPushButton(text, surfaceBox);
        b->setObjectName(QString("createPrimitive%1").arg(int(kind)));
        connect(b, &QPushButton::clicked, this, [this, kind = kind] { startPlacement(kind); });
        surfaceGrid->addWidget(b, cell / 2, cell % 2);
        ++cell;
    }
    layout->addWidget(surfaceBox);

    m_prompt = new QLabel(this);
    m_prompt->setObjectName("creationPrompt");
    m_prompt->setWordWrap(true);
    layout->addWidget(m_prompt);
    layout->addStretch(1);

    connect(m_session, &DocumentSession::evaluated, this, [this] {
        sampleCurves();
        refreshGuides();
    });
    connect(m_session, &DocumentSession::documentReset, this, [this] {
        m_points.clear();
        m_curves.clear();
        m_lastPoint.reset();
        updatePrompt();
    });
    connect(m_viewport, &ViewportWidget::cameraChanged, this, &CreationPanel::refreshGuides);
    connect(m_viewport, &ViewportWidget::pointerMoved, this, &CreationPanel::hover);
    updatePrompt();
}

WorkPlane CreationPanel::workPlane() const {
    WorkPlane plane;
    plane.orientation = WorkPlaneOrientation(m_orientation->currentIndex());
    plane.offset = m_offset->value();
    plane.spacing = m_spacing->value();
    plane.frame = m_frame;
    return plane;
}

void CreationPanel::setWorkPlane(const WorkPlane& plane) {
    m_orientation->setCurrentIndex(int(plane.orientation));
    m_offset->setValue(plane.offset);
    m_spacing->setValue(plane.spacing);
    m_frame = plane.frame;
    m_frameLabel->setText(m_frame ? tr("Through 3 points: origin %1, u %2, normal %3")
                                        .arg(qs(formatPoint(m_frame->origin, 6)),
                                             qs(formatPoint(m_frame->u, 6)),
                                             qs(formatPoint(m_frame->normal, 6)))
                                  : QString());
    refreshGuides();
}

void CreationPanel::start(CreationKind kind) {
    m_kind = kind;
    m_points.clear();
    m_curves.clear();
    m_placed.clear();
    m_hoverPoint.reset();
    updatePrompt();
    refreshGuides();
}

QString CreationPanel::prompt() const {
    const int n = int(m_points.size());
    switch (m_kind) {
        case CreationKind::None:
            return tr(
                "Pick a creation tool (Line, Arc, Polyline, Spline, Coons patch) or a surface");
        case CreationKind::Line:
            return n == 0 ? tr("Line: click or type the first point")
                          : tr("Line: the second point");
        case CreationKind::ArcCentre:
            return n == 0   ? tr("Arc: the centre")
                   : n == 1 ? tr("Arc: the start point")
                            : tr("Arc: the end point (counter-clockwise about the work plane's "
                                 "normal; the start again: a full circle)");
        case CreationKind::ArcThreePoints:
            return n == 0   ? tr("Arc through three points: the start")
                   : n == 1 ? tr("Arc: a point on the arc")
                            : tr("Arc: the end");
        case CreationKind::Polyline:
        case CreationKind::Spline:
            return tr("%1: %2 point(s); click or type more, Enter or double-click finishes, Escape "
                      "cancels")
                .arg(m_kind == CreationKind::Polyline ? tr("Polyline") : tr("Spline"))
                .arg(n);
        case CreationKind::Bezier:
        case CreationKind::Nurbs:
            return tr("%1: %2 control point(s); click or type more, Enter or double-click "
                      "finishes, Escape cancels")
                .arg(m_kind == CreationKind::Bezier ? tr("Bezier") : tr("NURBS"))
                .arg(n);
        case CreationKind::Coons:
            return tr("Coons patch: pick curve %1 of 4 (any order and direction), or type its name")
                .arg(m_curves.size() + 1);
        case CreationKind::Primitive:
        case CreationKind::WorkPlanePoints:
            return placementPrompt();
    }
    return {};
}

void CreationPanel::updatePrompt() {
    m_prompt->setText(prompt());
    emit promptChanged(prompt());
}

std::string CreationPanel::newName(const std::string& prefix) const {
    const Model& m = m_session->document().model();
    for (int i = 1;; ++i) {
        const std::string name = prefix + std::to_string(i);
        if (!m.findCurve(name) && !modelHasSurface(m, name)) return name;
    }
}

void CreationPanel::click(const ViewportPick& pick) {
    if (m_kind == CreationKind::None) return;
    if (m_kind == CreationKind::Primitive || m_kind == CreationKind::WorkPlanePoints) {
        placementClick(pick);
        return;
    }
    if (m_kind == CreationKind::Coons) {
        if (auto curve = curveAt(pick.pixel)) {
            addCurve(*curve);
        } else {
            m_session->report(MessageLevel::Warning,
                              tr("Coons patch: no curve there; click on a curve"));
        }
        return;
    }
    if (const auto p = pointAt(pick)) {
        addPoint(*p);
    } else {
        m_session->report(MessageLevel::Warning, tr("The click misses the work plane (it is seen "
                                                    "edge-on): turn the view or type the point"));
    }
}

void CreationPanel::doubleClick(const ViewportPick& pick) {
    // The double-click's first click has added its point already (on most platforms a press
    // and a release come before the double-click event): not again.
    bool repeated = false;
    const std::vector<Vec3>& given = m_points.empty() ? m_placed : m_points;
    if (!given.empty()) {
        const ScreenPoint last = m_viewport->camera().project(g(given.back()));
        repeated = last.inFront && glm::length(last.pixel - pick.pixel) <=
                                       kSnapPixels * m_viewport->devicePixelRatioF();
    }
    if (!repeated || m_kind == CreationKind::Coons) click(pick);
    if (gathersPoints()) finish();
}

std::optional<Vec3> CreationPanel::pointAt(const ViewportPick& pick) const {
    const Camera& camera = m_viewport->camera();
    // Snap targets: curve points and ends, the vertices of the face clicked.
    std::vector<Vec3> targets = curveSnapPoints(m_session->document().model());
    const Evaluation* ev = m_session->document().displayEvaluation();
    if (ev) {
        for (const auto& [name, curve] : ev->curves)
            targets.insert(targets.end(), {curve->point(0.0), curve->point(1.0)});
        if (pick.surface >= 0 && std::size_t(pick.surface) < ev->surfaces.size()) {
            const ShellMesh& mesh = ev->surfaces[std::size_t(pick.surface)].mesh;
            const auto f = mesh.nearestFace(pick.world);
            if (f.is_valid())
                for (auto v : mesh.mesh().fv_range(f)) targets.push_back(mesh.position(v));
        }
    }
    std::optional<Vec3> best;
    double bestDistance = kSnapPixels * m_viewport->devicePixelRatioF();
    for (const Vec3& t : targets) {
        const ScreenPoint sp = camera.project(g(t));
        if (!sp.inFront) continue;
        const double d = glm::length(sp.pixel - pick.pixel);
        if (d <= bestDistance) {
            bestDistance = d;
            best = t;
        }
    }
    if (best) return best;
    const Ray ray = camera.rayThrough(pick.pixel);
    const auto onPlane = workPlane().intersect({ray.origin.x, ray.origin.y, ray.origin.z},
                                               {ray.direction.x, ray.direction.y, ray.direction.z});
    if (!onPlane) return std::nullopt;
    return workPlane().snapToGrid(*onPlane);
}

std::optional<std::string> CreationPanel::curveAt(const glm::dvec2& pixel) const {
    const Camera& camera = m_viewport->camera();
    std::optional<std::string> best;
    double bestDistance = kSnapPixels * m_viewport->devicePixelRatioF();
    for (const auto& [name, samples] : m_curveSamples) {
        for (std::size_t i = 0; i + 1 < samples.size(); ++i) {
            const ScreenPoint a = camera.project(g(samples[i])),
                              b = camera.project(g(samples[i + 1]));
            if (!a.inFront || !b.inFront) continue;
            const glm::dvec2 ab = b.pixel - a.pixel;
            const double len2 = glm::dot(ab, ab);
            const double t =
                len2 > 0.0 ? std::clamp(glm::dot(pixel - a.pixel, ab) / len2, 0.0, 1.0) : 0.0;
            const double d = glm::length(pixel - (a.pixel + t * ab));
            if (d < bestDistance) {
                bestDistance = d;
                best = name;
            }
        }
    }
    return best;
}

bool CreationPanel::addPoint(const Vec3& p) {
    if (m_kind == CreationKind::None || m_kind == CreationKind::Coons) return false;
    if (m_kind == CreationKind::Primitive || m_kind == CreationKind::WorkPlanePoints)
        return addPlacementPoint(p);
    m_points.push_back(p);
    m_lastPoint = p;
    bool ok = true;
    const int n = int(m_points.size());
    if (m_kind == CreationKind::Line && n == 2) {
        CurveSpec c;
        c.kind = CurveKind::Line;
        c.points = m_points;
        ok = makeCurve(c, tr("line"));
    } else if (m_kind == CreationKind::ArcCentre && n == 3) {
        CurveSpec c;
        c.kind = CurveKind::Arc;
        c.center = m_points[0];
        c.start = m_points[1];
        c.normal = workPlane().normal();
        // The end point gives the direction only: a snapped or typed point is rarely on the
        // circle, so the end is put on it (in the arc's plane).
        const Vec3 towards =
            m_points[2] - c.center - (m_points[2] - c.center).dot(*c.normal) * *c.normal;
        c.end = towards.norm() > 0.0
                    ? Vec3(c.center + (c.start - c.center).norm() * towards.normalized())
                    : m_points[2];
        // The sweep written out, counter-clockwise about the normal: makeArc needs it for a
        // half circle and a full one (the start again), and it says in the file what was meant.
        const Vec3 ra = c.start - c.center, rb = c.end - c.center;
        double sweep = std::atan2(ra.cross(rb).dot(*c.normal), ra.dot(rb)) * 180.0 / M_PI;
        if (!(sweep > 0.0)) sweep += 360.0;
        if ((c.end - c.start).norm() <= modelTolerance(m_session->document().model()))
            sweep = 360.0;
        c.sweepDeg = sweep;
        ok = makeCurve(c, tr("arc"));
    } else if (m_kind == CreationKind::ArcThreePoints && n == 3) {
        CurveSpec c;
        try {
            Model with = m_session->document().model();
            CurveSpec probe;
            probe.name = "probe";
            probe.kind = CurveKind::Polyline;
            probe.points = m_points;
            with.curves.push_back(probe);
            c = arcThroughThreePoints(m_points[0], m_points[1], m_points[2], modelTolerance(with));
        } catch (const Error& e) {
            m_session->report(MessageLevel::Error,
                              qs(m_session->document().options().fileName + ": curves." +
                                 newName("arc") + ": " + e.what()));
            m_points.clear();
            updatePrompt();
            refreshGuides();
            return false;
        }
        ok = makeCurve(c, tr("arc"));
    }
    updatePrompt();
    refreshGuides();
    return ok;
}

bool CreationPanel::gathersPoints() const {
    return m_kind == CreationKind::Polyline || m_kind == CreationKind::Spline ||
           m_kind == CreationKind::Bezier || m_kind == CreationKind::Nurbs;
}

CurveSpec CreationPanel::pendingCurve() const {
    CurveSpec c;
    switch (m_kind) {
        case CreationKind::Polyline:
            c.kind = CurveKind::Polyline;
            break;
        case CreationKind::Spline:
            c.kind = CurveKind::Spline;
            break;
        case CreationKind::Bezier:
            c.kind = CurveKind::Bezier;
            break;
        case CreationKind::Nurbs:
            c.kind = CurveKind::Nurbs;
            break;
        default:
            return c;
    }
    if (c.kind == CurveKind::Polyline || c.kind == CurveKind::Spline) {
        c.points = m_points;
    } else {
        c.control = m_points;
    }
    if (c.kind == CurveKind::Nurbs) {
        // The degree the points allow, up to the panel's: a NURBS curve of degree p needs p + 1.
        c.degree = std::min(m_degree->value(), int(m_points.size()) - 1);
        if (c.degree >= 1) c.knots = clampedUniformKnots(int(m_points.size()), c.degree);
    }
    return c;
}

bool CreationPanel::finish() {
    if (m_kind == CreationKind::Primitive) return finishPlacement();
    if (!gathersPoints()) return false;
    if (m_points.size() < 2) {
        m_session->report(MessageLevel::Warning, tr("A curve needs at least 2 points"));
        return false;
    }
    if (m_kind == CreationKind::Nurbs && int(m_points.size()) <= m_degree->value())
        m_session->report(
            MessageLevel::Warning,
            tr("NURBS: %1 control points allow degree %2 at most; made with that degree")
                .arg(m_points.size())
                .arg(m_points.size() - 1));
    static const char* const names[] = {
        "", "", "", "", "polyline", "spline", "Bezier curve", "NURBS curve", ""};
    const bool ok = makeCurve(pendingCurve(), tr(names[int(m_kind)]));
    updatePrompt();
    refreshGuides();
    return ok;
}

bool CreationPanel::makeCurve(CurveSpec spec, const QString& what) {
    const std::string prefix = spec.kind == CurveKind::Line       ? "line"
                               : spec.kind == CurveKind::Arc      ? "arc"
                               : spec.kind == CurveKind::Polyline ? "polyline"
                               : spec.kind == CurveKind::Spline   ? "spline"
                               : spec.kind == CurveKind::Bezier   ? "bezier"
                                                                  : "nurbs";
    spec.name = newName(prefix);
    spec.segments = m_segments->value();
    if (std::abs(m_grading->value() - 1.0) > 0.0) spec.grading = m_grading->value();
    m_points.clear();
    const bool ok =
        m_session->editIfItEvaluates(tr("Add %1 %2").arg(what, qs(spec.name)),
                                     [&](EditableDocument& doc) { doc.addCurve(spec); });
    if (ok) m_session->report(MessageLevel::Info, tr("Added %1 %2").arg(what, qs(spec.name)));
    return ok;
}

bool CreationPanel::addCurve(const std::string& name) {
    if (m_kind != CreationKind::Coons) return false;
    if (!m_session->document().model().findCurve(name)) {
        m_session->report(MessageLevel::Warning,
                          tr("Coons patch: there is no curve named %1").arg(qs(name)));
        return false;
    }
    m_curves.push_back(name);
    bool ok = true;
    if (m_curves.size() == 4) {
        const std::array<std::string, 4> names{m_curves[0], m_curves[1], m_curves[2], m_curves[3]};
        m_curves.clear();
        SurfaceSpec s;
        s.name = newName("patch");
        s.kind = SurfaceKind::Coons;
        const EditableDocument& doc = m_session->document();
        try {
            s.boundary = orderCoonsLoop(doc.model(), names, doc.options().fileName, s.name).curves;
        } catch (const ModelError& e) {
            m_session->report(MessageLevel::Error, qs(e.what()));
            updatePrompt();
            refreshGuides();
            return false;
        }
        ok = m_session->editIfItEvaluates(tr("Add Coons patch %1").arg(qs(s.name)),
                                          [&](EditableDocument& d) { d.addSurface(s); });
        if (ok) m_session->report(MessageLevel::Info, tr("Added Coons patch %1").arg(qs(s.name)));
    }
    updatePrompt();
    refreshGuides();
    return ok;
}

void CreationPanel::cancel() {
    m_points.clear();
    m_curves.clear();
    m_placed.clear();
    m_hoverPoint.reset();
    updatePrompt();
    refreshGuides();
}

void CreationPanel::onPointTyped() {
    const QString text = m_pointEdit->text().trimmed();
    if (text.isEmpty()) {
        finish();
        return;
    }
    if (m_kind == CreationKind::Coons) {
        if (addCurve(text.toStdString())) m_pointEdit->clear();
        return;
    }
    if (m_kind == CreationKind::None) {
        m_session->report(MessageLevel::Warning, tr("Pick a curve tool first"));
        return;
    }
    const auto p = parsePoint(text.toStdString());
    if (!p) {
        m_session->report(MessageLevel::Warning,
                          tr("Type a point as x, y, z (three numbers), got \"%1\"").arg(text));
        return;
    }
    m_pointEdit->clear();
    addPoint(*p);
}

void CreationPanel::sampleCurves() {
    m_curveSamples.clear();
    m_freeCurves.clear();
    const Evaluation* ev = m_session->document().displayEvaluation();
    if (!ev) return;
    const Model& model = m_session->document().model();
    for (const auto& [name, curve] : ev->curves) {
        if (!model.findCurve(name)) continue;
        std::vector<Vec3> samples;
        for (int i = 0; i <= kCurveSamples; ++i)
            samples.push_back(curve->point(double(i) / kCurveSamples));
        m_curveSamples.emplace_back(name, std::move(samples));
        bool bounds = false;
        for (const auto& s : model.surfaces)
            for (const auto& used : boundingCurves(s)) bounds = bounds || used == name;
        if (!bounds) m_freeCurves.push_back(name);
    }
}

void CreationPanel::refreshGuides() {
    std::vector<GuideLines> guides;
    const bool active = m_kind != CreationKind::None;
    if (active) {
        GuideLines grid;
        grid.color = kGridColor;
        grid.widthPx = 1.0f;
        const WorkPlane plane = workPlane();
        const glm::dvec3 pivot = m_viewport->camera().pivot();
        for (const auto& [a, b] : plane.gridLines({pivot.x, pivot.y, pivot.z}, 20))
            grid.strips.push_back({g(a), g(b)});
        guides.push_back(std::move(grid));
    }
    GuideLines curves;
    curves.color = kFreeCurveColor;
    curves.widthPx = 2.5f;
    GuideLines picked;
    picked.color = kPickedColor;
    picked.widthPx = 4.0f;
    picked.depthTested = false;
    for (const auto& [name, samples] : m_curveSamples) {
        std::vector<glm::dvec3> strip;
        for (const Vec3& p : samples) strip.push_back(g(p));
        const bool isPicked = std::find(m_curves.begin(), m_curves.end(), name) != m_curves.end();
        const bool isFree =
            std::find(m_freeCurves.begin(), m_freeCurves.end(), name) != m_freeCurves.end();
        if (isPicked)
            picked.strips.push_back(strip);
        else if (isFree || m_kind == CreationKind::Coons)
            curves.strips.push_back(std::move(strip));
    }
    guides.push_back(std::move(curves));
    guides.push_back(std::move(picked));
    if (!m_points.empty()) {
        GuideLines preview;
        preview.color = kPreviewColor;
        preview.widthPx = 2.5f;
        preview.depthTested = false;
        std::vector<glm::dvec3> strip;
        for (const Vec3& p : m_points) strip.push_back(g(p));
        if (strip.size() == 1) strip.push_back(strip.front());  // a dot until the next point
        if (gathersPoints() && m_kind != CreationKind::Polyline && m_points.size() >= 2) {
            // The curve itself as it would be built; the control polygon stays for Bezier and
            // NURBS (thinner), and nothing replaces the points where it does not build yet.
            try {
                Model sub;
                sub.tolerance = modelTolerance(m_session->document().model());
                CurveSpec c = pendingCurve();
                c.name = "preview";
                c.segments = 1;
                sub.curves.push_back(c);
                const Evaluation built = evaluateModel(sub);
                std::vector<glm::dvec3> curve;
                for (int i = 0; i <= kCurveSamples; ++i)
                    curve.push_back(g(built.curves[0].second->point(double(i) / kCurveSamples)));
                if (m_kind != CreationKind::Spline) {
                    GuideLines polygon;
                    polygon.color = kPreviewColor;
                    polygon.widthPx = 1.0f;
                    polygon.depthTested = false;
                    polygon.strips.push_back(strip);
                    guides.push_back(std::move(polygon));
                }
                strip = std::move(curve);
            } catch (const Error&) {
            }
        }
        preview.strips.push_back(std::move(strip));
        // A cross at each point, a few pixels wide.
        const double size = 4.0 * m_viewport->camera().worldPerPixelAt(g(m_points.back()));
        const WorkPlane plane = workPlane();
        for (const Vec3& p : m_points) {
            preview.strips.push_back({g(p - size * plane.u()), g(p + size * plane.u())});
            preview.strips.push_back({g(p - size * plane.v()), g(p + size * plane.v())});
        }
        guides.push_back(std::move(preview));
    }
    appendPlacementGuides(guides);
    m_viewport->setGuides(std::move(guides));
}

}  // namespace shellforge
