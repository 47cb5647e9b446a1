#pragma once
// SceneRenderer: draws a RenderScene with OpenGL 3.3 core (functions through libepoxy). The
// caller owns the context and makes it current around every call (initialize, setScene,
// update*, render, renderPick, release). No GL header here, so Qt code can include it.
//
// Typical use from a QOpenGLWidget:
//   initializeGL: renderer.initialize(&error)           (report error, draw nothing if false)
//   model evaluated: renderer.setScene(buildRenderScene(evaluation)); camera.fit(...)
//   drag edit: renderer.updateSurface(i, buildRenderSurface(evaluation.surfaces[i]))
//   paintGL:      camera.setViewport(w, h); renderer.render(camera, options)
//   mouse move:   hit = renderer.renderPick(camera, x, y, options)  (makeCurrent first)
//   context gone: renderer.release()
#include <cstdint>
#include <glm/glm.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "camera.h"
#include "colors.h"
#include "render_scene.h"

namespace shellforge {
struct AnalysisOverlay;
}

namespace shellforge {

enum class ColorMode {
    Surface,  // surfaceColor(surface index)
    Region,   // regionColor(region id)
    Quality,  // qualityColor(alpha of the face)
    MetricLength,  // metricDeviationColor(the face's worst metric edge-length deviation) on
                   // frontal surfaces, kNoSizeFieldColor elsewhere
};

enum class ViewMode {
    Model,           // the 3D model
    ParameterSpace,  // the (u,v) mesh of DisplayOptions::parameterSurface, flat in the z = 0
                     // plane; use a camera set with Camera::fit2D(uvMin, uvMax)
};

struct DisplayOptions {
    ViewMode viewMode = ViewMode::Model;
    int parameterSurface = -1;  // for ParameterSpace; nothing but the background if invalid

    bool shaded = true;     // false: wireframe only (edges in the surface colour, see-through)
    bool meshEdges = true;  // the mesh-edge overlay on shaded faces
    bool lighting = true;   // false: flat colours (exactly the colour-mode colour, for tests
                            // and legends); the back-face tint still applies
    ColorMode colorMode = ColorMode::Surface;

    bool showBoundaries = true;
    bool showTrimming = true;
    float curveWidthPx = 3.0f;  // boundary and trimming curves, device pixels
    float edgeWidthPx = 1.0f;   // mesh edges, device pixels
    float sharpEdgeWidthPx = 2.0f;  // a faceted surface's sharp edges (with the boundaries)

    // Surfaces neither drawn nor picked in the model view (e.g. a Boolean's operands, which
    // its result would otherwise be buried in).
    std::vector<int> hiddenSurfaces;
    int hoveredSurface = -1;   // tinted with kHoverTint
    int selectedSurface = -1;  // tinted with kSelectTint ...
    int selectedRegion = -1;   // ... only this region of it, or the whole surface when -1

    // Draggable points drawn on top of everything as screen-space squares.
    std::vector<glm::dvec3> handles;
    float handleSizePx = 9.0f;
    int activeHandle = -1;  // drawn in kHandleActiveColor

    // The analysis overlay (setAnalysisOverlay): support symbols, pressure colours, water.
    bool showAnalysis = true;
    float supportSizePx = 11.0f;

    bool background = true;  // the gradient; false: clear to transparent black
};

// Lines over the scene that belong to no surface: the work plane's grid, the model's curves, a
// creation tool's preview. Each set is line strips of one colour and width (device pixels);
// a set not depth-tested is drawn over everything (a preview must stay visible).
struct GuideLines {
    std::vector<std::vector<glm::dvec3>> strips;  // each >= 2 points to be drawn
    Rgb color{0.3f, 0.3f, 0.35f};
    float widthPx = 1.0f;
    bool depthTested = true;
};

struct PickHit {
    int surface = -1;       // index into RenderScene::surfaces
    int face = -1;          // face index in that surface's ShellMesh numbering
    int triangle = -1;      // index into RenderSurface's kept triangles
    int region = -1;        // region id of the face
    double depth = 0.0;     // window depth of the hit
    glm::dvec3 world{0.0};  // the hit point (in ParameterSpace: (u, v, 0))
};

// Counters for tests and benchmarks: prove that a frame uploads nothing.
struct RendererStats {
    std::uint64_t bufferUploads = 0;     // glBufferData calls with scene data (allocations)
    std::uint64_t bufferSubUploads = 0;  // glBufferSubData calls with scene data (in place)
    std::uint64_t frames = 0;
    std::uint64_t picks = 0;
    std::uint64_t trianglesLastFrame = 0;
};

class SceneRenderer {
public:
    SceneRenderer();
    // Does not touch GL: the context may already be gone. Call release() while it is current.
    ~SceneRenderer();
    SceneRenderer(const SceneRenderer&) = delete;
    SceneRenderer& operator=(const SceneRenderer&) = delete;

    // Needs a current context. Checks for desktop OpenGL >= 3.3 core, compiles and links every
    // program and checks each compile and link. On failure returns false with the stage, the
    // program's name and the driver's log in *error (error may be null), and holds no GL
    // objects. May be called again after release() (the toolkit recreated the context); the
    // scene must then be set again.
    bool initialize(std::string* error);
    // Frees every GL object; needs the context initialize() ran with. The scene is dropped.
    void release();
    bool isInitialized() const;

    // Uploads every surface's buffers once (replacing the previous scene). Keeps, on the CPU,
    // only what picking needs (face ids and regions). A no-op before initialize().
    void setScene(const RenderScene& scene);
    void clearScene();
    int surfaceCount() const;
    // The analysis overlay (analysis_overlay.h) of the current scene, uploaded once and drawn
    // while DisplayOptions::showAnalysis. The pressures belong to the surfaces: setScene and
    // updateSurface drop or mismatch them, so set the overlay again after those.
    void setAnalysisOverlay(const AnalysisOverlay& overlay);
    // The guide lines drawn in the model view (not in the parameter view, nor picked), uploaded
    // here once (one buffer for all sets) and kept until set again; an empty list removes them.
    // A no-op before initialize(). O(points).
    void setGuides(const std::vector<GuideLines>& guides);
    // Whether surface `surface` has pressure colours uploaded (a test's check).
    bool hasPressure(int surface) const;
    // Replaces surface `index` (0 <= index < surfaceCount()) after an edit: each buffer whose
    // size is unchanged is updated in place (glBufferSubData), the others are reallocated;
    // other surfaces are not touched. Returns false (nothing changed) for a bad index.
    bool updateSurface(int index, const RenderSurface& surface);
    // Moves the vertices of surface `index` (same topology, e.g. during a drag that only
    // deforms the mesh): 3 floats per vertex in both arrays. In place when the vertex count is
    // unchanged, else those two buffers are reallocated. Returns false and changes nothing if
    // the index is bad, the arrays differ in size, or the surface's triangles would reference a
    // vertex beyond the new count (use updateSurface for a new topology).
    bool updateSurfacePositions(int index, const std::vector<float>& positions,
                                const std::vector<float>& normals);

    // Draws the frame into the bound framebuffer, viewport (0, 0, camera.width(),
    // camera.height()). Sets all the GL state it needs and restores the defaults it changed
    // (depth test off, program 0, VAO 0), so a QPainter overlay can follow.
    void render(const Camera& camera, const DisplayOptions& options);

    // What is under pixel (x, y) (integer pixel index, top-left origin): renders surface and
    // triangle ids into an integer framebuffer, scissored to that pixel, and reads it back
    // together with its depth. Same view mode, parameter surface and visibility as render()
    // with these options. Restores the framebuffer binding it found. Needs the same camera
    // and viewport as the frame on screen. std::nullopt for background or outside the
    // viewport, or before initialize().
    std::optional<PickHit> renderPick(const Camera& camera, int x, int y,
                                      const DisplayOptions& options);

    const RendererStats& stats() const;

    // As reported by the driver, filled by initialize(); empty before.
    std::string glVersion() const;
    std::string glRenderer() const;
    int glMajorVersion() const;
    int glMinorVersion() const;
    // GL_MAX_TEXTURE_BUFFER_SIZE: the largest surface (in triangles) whose per-face colours
    // (region, quality) can be shown; larger surfaces fall back to the surface colour.
    int maxFacesPerSurface() const;

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

}  // namespace shellforge
