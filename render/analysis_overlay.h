#pragma once
// AnalysisOverlay: what the viewport draws of the analysis section, as plain arrays matched to
// a RenderScene: support symbols at the held nodes, the current load case's pressure per kept
// triangle, and the water planes. Built from core's AnalysisPicture (model/analysis.h); no GL.
#include <array>
#include <glm/glm.hpp>
#include <vector>

#include "render_scene.h"

namespace shellforge {

struct AnalysisPicture;

struct AnalysisOverlay {
    std::vector<glm::dvec3> supportPoints;  // every support's nodes, one symbol each
    // Per scene surface, per kept triangle (RenderSurface order): pressure / maxPressure in
    // [-1, 1], 0 where there is none; an empty vector for a surface without pressure.
    std::vector<std::vector<float>> pressures;
    double maxPressure = 0.0;  // the largest |pressure| of the case (0: none)
    // Per water plane its four corners: the scene's box in x and y (grown by a tenth) at z =
    // the water level.
    std::vector<std::array<glm::dvec3, 4>> waterPlanes;

    bool empty() const { return supportPoints.empty() && maxPressure == 0.0 && waterPlanes.empty(); }
    // Triangles of surface `surface` with a pressure (tests, Properties).
    std::size_t pressedTriangles(std::size_t surface) const;
};

// `picture`'s faces are matched to the scene's triangles by surface index and ShellMesh face
// index; faces the scene does not have (it is from another evaluation) are skipped.
AnalysisOverlay buildAnalysisOverlay(const AnalysisPicture& picture, const RenderScene& scene);

}  // namespace shellforge
