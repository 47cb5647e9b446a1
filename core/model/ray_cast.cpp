#include "model/ray_cast.h"

#include <algorithm>

namespace shellforge {

std::optional<ModelRayHit> castRay(const Evaluation& evaluation, const Vec3& origin,
                                   const Vec3& direction, double maxT, const std::vector<int>& skipSurfaces) {
    std::optional<ModelRayHit> nearest;
    for (std::size_t i = 0; i < evaluation.surfaces.size(); ++i) {
        if (std::find(skipSurfaces.begin(), skipSurfaces.end(), int(i)) != skipSurfaces.end()) continue;
        const auto hit = evaluation.surfaces[i].mesh.rayCast(origin, direction, maxT, /*skipRemoved=*/true);
        if (hit && (!nearest || hit->t < nearest->hit.t)) nearest = ModelRayHit{i, *hit};
    }
    return nearest;
}

}  // namespace shellforge
