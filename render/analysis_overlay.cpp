#include "analysis_overlay.h"

#include <algorithm>
#include <cmath>

#include "model/analysis.h"

namespace shellforge {

std::size_t AnalysisOverlay::pressedTriangles(std::size_t surface) const {
    if (surface >= pressures.size()) return 0;
    return std::size_t(std::count_if(pressures[surface].begin(), pressures[surface].end(),
                                     [](float p) { return p != 0.0f; }));
}

AnalysisOverlay buildAnalysisOverlay(const AnalysisPicture& picture, const RenderScene& scene) {
    AnalysisOverlay out;
    for (const auto& points : picture.supportPoints)
        for (const Vec3& p : points) out.supportPoints.emplace_back(p.x(), p.y(), p.z());

    for (const auto& p : picture.pressures) out.maxPressure = std::max(out.maxPressure, std::abs(p.value));
    out.pressures.resize(scene.surfaces.size());
    if (out.maxPressure > 0.0) {
        // Face index -> kept triangle, per surface that has a pressure at all.
        std::vector<std::vector<int>> triangleOf(scene.surfaces.size());
        for (const auto& p : picture.pressures) {
            if (p.surface < 0 || std::size_t(p.surface) >= scene.surfaces.size()) continue;
            const RenderSurface& surface = scene.surfaces[std::size_t(p.surface)];
            auto& map = triangleOf[std::size_t(p.surface)];
            if (map.empty()) {
                std::uint32_t faces = 0;
                for (std::uint32_t f : surface.faceIds) faces = std::max(faces, f + 1);
                map.assign(faces, -1);
                for (std::size_t t = 0; t < surface.faceIds.size(); ++t) map[surface.faceIds[t]] = int(t);
                out.pressures[std::size_t(p.surface)].assign(surface.triangleCount(), 0.0f);
            }
            if (p.face < 0 || std::size_t(p.face) >= map.size() || map[std::size_t(p.face)] < 0) continue;
            out.pressures[std::size_t(p.surface)][std::size_t(map[std::size_t(p.face)])] =
                float(p.value / out.maxPressure);
        }
    }

    if (!scene.empty()) {
        const glm::dvec3 margin = 0.1 * (scene.boxMax - scene.boxMin) + glm::dvec3(1e-3 * glm::length(scene.boxMax - scene.boxMin));
        const glm::dvec3 lo = scene.boxMin - margin, hi = scene.boxMax + margin;
        for (double z : picture.waterLevels)
            out.waterPlanes.push_back({glm::dvec3(lo.x, lo.y, z), glm::dvec3(hi.x, lo.y, z), glm::dvec3(hi.x, hi.y, z),
                                       glm::dvec3(lo.x, hi.y, z)});
    }
    return out;
}

}  // namespace shellforge
