#include "facet_preview.h"

#include <QPainter>
#include <QPolygonF>
#include <algorithm>
#include <cmath>
#include <vector>

#include "colors.h"

namespace shellforge {

namespace {

QColor mixed(const QColor& base, const Rgb& tint, float amount) {
    auto mix = [amount](double a, float b) { return a * (1.0 - amount) + double(b) * amount; };
    return QColor::fromRgbF(float(mix(base.redF(), tint.r)), float(mix(base.greenF(), tint.g)),
                            float(mix(base.blueF(), tint.b)));
}

}  // namespace

QImage renderFacetPreview(const FacetMesh& mesh, Camera camera, QSize size, QColor color, bool closed) {
    QImage image(size, QImage::Format_RGB32);
    image.fill(QColor(236, 239, 243));
    camera.setViewport(size.width(), size.height());
    struct Projected {
        QPolygonF polygon;
        double depth = 0.0;
        QColor color;
    };
    std::vector<Projected> faces;
    faces.reserve(mesh.triangles.size());
    const glm::dvec3 eye = camera.eye();
    // A light over the viewer's left shoulder, so that faces of different directions differ.
    const glm::dvec3 light = glm::normalize(0.5 * camera.up() - 0.35 * camera.right() - 0.8 * camera.forward());
    for (const auto& t : mesh.triangles) {
        std::array<glm::dvec3, 3> p;
        for (int k = 0; k < 3; ++k) {
            const Vec3& q = mesh.points[std::size_t(t[std::size_t(k)])];
            p[std::size_t(k)] = {q.x(), q.y(), q.z()};
        }
        const glm::dvec3 n = glm::cross(p[1] - p[0], p[2] - p[0]);
        const double length = glm::length(n);
        if (!(length > 0.0)) continue;
        Projected face;
        bool visible = true;
        for (const glm::dvec3& corner : p) {
            const ScreenPoint s = camera.project(corner);
            visible = visible && s.inFront;
            face.polygon << QPointF(s.pixel.x, s.pixel.y);
            face.depth += s.depth;
        }
        if (!visible) continue;
        const glm::dvec3 toEye = glm::normalize(eye - (p[0] + p[1] + p[2]) / 3.0);
        const double facing = glm::dot(n / length, toEye);
        // A closed shell's back faces are hidden anyway; dropping them spares the depth sort
        // (by centroid, approximate for large faces) the chance to paint one over a front face.
        if (closed && facing < 0.0) continue;
        const double shade = 0.3 + 0.7 * std::abs(glm::dot(n / length, light));
        const QColor lit = QColor::fromRgbF(float(color.redF() * shade), float(color.greenF() * shade),
                                            float(color.blueF() * shade));
        face.color = facing < 0.0 ? mixed(lit, kBackFaceTint, kBackFaceAmount) : lit;
        faces.push_back(std::move(face));
    }
    // Far to near: the nearer faces paint over the farther ones.
    std::sort(faces.begin(), faces.end(), [](const Projected& a, const Projected& b) { return a.depth > b.depth; });
    QPainter painter(&image);
    painter.setRenderHint(QPainter::Antialiasing, false);
    for (const Projected& face : faces) {
        // The outline in the face's colour closes the hairline cracks between neighbours.
        painter.setPen(QPen(face.color, 1.0));
        painter.setBrush(face.color);
        painter.drawPolygon(face.polygon);
    }
    return image;
}

}  // namespace shellforge
