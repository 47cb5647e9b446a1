// The Create panel's placement tools: primitives placed by clicks on the work plane and the work
// plane through three points. Members of CreationPanel kept apart from creation_panel.cpp (the
// curve tools), so each reads alone; the geometry is core's (model/primitive_placement.h,
// model/work_plane.h).
#include <QDoubleSpinBox>
#include <QLabel>
#include <cmath>
#include <utility>

#include "creation_panel.h"
#include "document_session.h"
#include "geometry/format.h"
#include "model/primitive_placement.h"
#include "viewport_widget.h"

namespace shellforge {

namespace {

QString qs(const std::string& s) { return QString::fromStdString(s); }
glm::dvec3 g(const Vec3& p) { return {p.x(), p.y(), p.z()}; }

constexpr Rgb kPlacementColor{1.00f, 0.55f, 0.10f};

QString kindName(SurfaceKind kind) {
    switch (kind) {
        case SurfaceKind::Plane:
            return QObject::tr("Plane");
        case SurfaceKind::Cylinder:
            return QObject::tr("Cylinder");
        case SurfaceKind::Cone:
            return QObject::tr("Cone");
        case SurfaceKind::Sphere:
            return QObject::tr("Sphere");
        case SurfaceKind::Torus:
            return QObject::tr("Torus");
        default:
            return QObject::tr("Surface");
    }
}

std::string namePrefix(SurfaceKind kind) {
    switch (kind) {
        case SurfaceKind::Plane:
            return "plane";
        case SurfaceKind::Cylinder:
            return "cylinder";
        case SurfaceKind::Cone:
            return "cone";
        case SurfaceKind::Sphere:
            return "sphere";
        default:
            return "torus";
    }
}

}  // namespace

void CreationPanel::startPlacement(SurfaceKind kind) {
    start(CreationKind::None);  // drops what another tool gathered
    m_placing = kind;
    start(CreationKind::Primitive);
}

QString CreationPanel::placementPrompt() const {
    const int n = int(m_placed.size());
    if (m_kind == CreationKind::WorkPlanePoints)
        return n == 0   ? tr("Work plane through 3 points: the origin")
               : n == 1 ? tr("Work plane: a point on the u axis")
                        : tr("Work plane: a third point on the plane");
    const QString what = kindName(m_placing);
    const QString finish = tr(" (Enter: the dialog with these values)");
    switch (m_placing) {
        case SurfaceKind::Plane:
            return n == 0 ? tr("Plane: click or type the first corner (Enter alone: the dialog)")
                          : tr("Plane: the opposite corner") + finish;
        case SurfaceKind::Sphere:
            return n == 0 ? tr("Sphere: the centre (Enter alone: the dialog)")
                          : tr("Sphere: a point on the sphere (radius)") + finish;
        case SurfaceKind::Torus:
            return n == 0   ? tr("Torus: the centre (Enter alone: the dialog)")
                   : n == 1 ? tr("Torus: a point on the tube's centre circle (major radius)") + finish
                            : tr("Torus: a point on the tube (minor radius)") + finish;
        default:
            break;
    }
    return n == 0   ? tr("%1: the base centre (Enter alone: the dialog)").arg(what)
           : n == 1 ? tr("%1: a point on the base rim (radius)").arg(what) + finish
           : n == 2 ? tr("%1: the height, a click along the work plane's normal or a typed "
                         "point (its height above the plane)")
                              .arg(what) +
                          finish
                    : tr("Cone: a point giving the top radius") + finish;
}

std::optional<Vec3> CreationPanel::placementPointAt(const ViewportPick& pick) const {
    if (m_kind == CreationKind::Primitive && !m_placed.empty() &&
        placementPointIsHeight(m_placing, int(m_placed.size()))) {
        // The height: the point of the normal through the base centre nearest to the click's ray,
        // rounded to the grid step.
        const Ray ray = m_viewport->camera().rayThrough(pick.pixel);
        const WorkPlane plane = workPlane();
        const Vec3 base = m_placed[0];
        const Vec3 p = nearestOnLineToRay(base, plane.normal(), {ray.origin.x, ray.origin.y, ray.origin.z},
                                          {ray.direction.x, ray.direction.y, ray.direction.z});
        const double h = std::round((p - base).dot(plane.normal()) / plane.spacing) * plane.spacing;
        return base + h * plane.normal();
    }
    return pointAt(pick);
}

void CreationPanel::placementClick(const ViewportPick& pick) {
    if (const auto p = placementPointAt(pick)) {
        addPlacementPoint(*p);
    } else {
        m_session->report(MessageLevel::Warning, tr("The click misses the work plane (it is seen "
                                                    "edge-on): turn the view or type the point"));
    }
}

bool CreationPanel::addPlacementPoint(const Vec3& p) {
    m_lastPoint = p;
    m_hoverPoint.reset();
    if (m_kind == CreationKind::WorkPlanePoints) {
        m_placed.push_back(p);
        bool ok = true;
        if (m_placed.size() == 3) {
            const std::vector<Vec3> points = std::exchange(m_placed, {});
            ok = setWorkPlaneThroughPoints(points[0], points[1], points[2]);
        }
        updatePrompt();
        refreshGuides();
        return ok;
    }
    if (placementPointIsHeight(m_placing, int(m_placed.size())) && !m_placed.empty()) {
        // A typed point gives its height above the plane, along the normal through the centre.
        const Vec3 n = workPlane().normal();
        m_placed.push_back(m_placed[0] + (p - m_placed[0]).dot(n) * n);
    } else {
        m_placed.push_back(p);
    }
    if (int(m_placed.size()) == placementPointCount(m_placing)) return finishPlacement();
    updatePrompt();
    refreshGuides();
    return true;
}

std::optional<SurfaceSpec> CreationPanel::placementPreview() const {
    if (m_kind != CreationKind::Primitive || m_placed.empty()) return std::nullopt;
    std::vector<Vec3> points = m_placed;
    if (m_hoverPoint && int(points.size()) < placementPointCount(m_placing))
        points.push_back(*m_hoverPoint);
    return placedPrimitive(m_placing, workPlane(), points, newName(namePrefix(m_placing)));
}

bool CreationPanel::finishPlacement() {
    if (m_placed.empty()) {
        // Nothing clicked: the typed dialog, prefilled from the work plane.
        emit primitiveRequested(m_placing);
        return true;
    }
    const SurfaceSpec surface =
        placedPrimitive(m_placing, workPlane(), m_placed, newName(namePrefix(m_placing)));
    m_placed.clear();
    m_hoverPoint.reset();
    updatePrompt();
    refreshGuides();
    emit primitivePlaced(surface);
    return true;
}

void CreationPanel::hover(const glm::dvec2& pixel) {
    const bool placing = (m_kind == CreationKind::Primitive && !m_placed.empty()) ||
                         (m_kind == CreationKind::WorkPlanePoints && !m_placed.empty());
    if (!placing) return;
    ViewportPick pick;
    pick.pixel = pixel;
    m_hoverPoint = placementPointAt(pick);
    refreshGuides();
}

bool CreationPanel::setWorkPlaneThroughPoints(const Vec3& a, const Vec3& b, const Vec3& c) {
    WorkPlane plane;
    try {
        plane = workPlaneThroughPoints(a, b, c, m_spacing->value(),
                                       modelTolerance(m_session->document().model()));
    } catch (const GeometryError& e) {
        m_session->report(MessageLevel::Error, qs(e.what()) + tr("; the work plane is as it was"));
        return false;
    }
    setWorkPlane(plane);
    m_session->report(MessageLevel::Info, m_frameLabel->text());
    return true;
}

void CreationPanel::appendPlacementGuides(std::vector<GuideLines>& guides) const {
    if (m_placed.empty()) return;
    GuideLines lines;
    lines.color = kPlacementColor;
    lines.widthPx = 2.5f;
    lines.depthTested = false;
    if (m_kind == CreationKind::WorkPlanePoints) {
        std::vector<glm::dvec3> strip;
        for (const Vec3& p : m_placed) strip.push_back(g(p));
        if (m_hoverPoint) strip.push_back(g(*m_hoverPoint));
        if (strip.size() == 1) strip.push_back(strip.front());
        lines.strips.push_back(std::move(strip));
    } else if (const auto preview = placementPreview()) {
        for (const auto& outline : primitiveOutline(*preview)) {
            std::vector<glm::dvec3> strip;
            for (const Vec3& p : outline) strip.push_back(g(p));
            lines.strips.push_back(std::move(strip));
        }
    }
    // A cross at each point clicked, a few pixels wide.
    const WorkPlane plane = workPlane();
    const double size = 4.0 * m_viewport->camera().worldPerPixelAt(g(m_placed.back()));
    for (const Vec3& p : m_placed) {
        lines.strips.push_back({g(p - size * plane.u()), g(p + size * plane.u())});
        lines.strips.push_back({g(p - size * plane.v()), g(p + size * plane.v())});
    }
    guides.push_back(std::move(lines));
}

}  // namespace shellforge
