#include "scene_renderer.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/gtc/type_ptr.hpp>
#include <limits>
#include <unordered_map>
#include <utility>

#include "analysis_overlay.h"
#include "gl_program.h"
#include "renderer.h"
#include "shader_sources.h"

namespace shellforge {

namespace {

void setError(std::string* error, std::string message) {
    if (error) {
        *error = std::move(message);
    }
}

// A linked program and the locations of its uniforms, looked up once by name.
struct Program {
    GLuint id = 0;
    std::unordered_map<std::string, GLint> locations;

    GLint location(const char* name) {
        auto it = locations.find(name);
        if (it == locations.end()) {
            it = locations.emplace(name, glGetUniformLocation(id, name)).first;
        }
        return it->second;
    }
    void set(const char* name, int value) { glUniform1i(location(name), value); }
    void set(const char* name, bool value) { glUniform1i(location(name), value ? 1 : 0); }
    void set(const char* name, float value) { glUniform1f(location(name), value); }
    void set(const char* name, const Rgb& c) { glUniform3f(location(name), c.r, c.g, c.b); }
    void set(const char* name, const glm::vec2& v) { glUniform2f(location(name), v.x, v.y); }
    void set(const char* name, const glm::mat4& m) {
        glUniformMatrix4fv(location(name), 1, GL_FALSE, glm::value_ptr(m));
    }
    void release() {
        if (id != 0) {
            glDeleteProgram(id);
        }
        id = 0;
        locations.clear();
    }
};

struct GpuLines {
    GLuint vao = 0, uvVao = 0;
    GLuint positions = 0, uvs = 0;
    std::size_t positionBytes = 0, uvBytes = 0;
    std::vector<GLint> firsts;
    std::vector<GLsizei> counts;
};

struct GpuSurface {
    GLuint vao = 0, uvVao = 0;
    GLuint positions = 0, normals = 0, indices = 0, uvPoints = 0, uvIndices = 0;
    GLuint faceData = 0, faceTexture = 0;
    std::size_t positionBytes = 0, normalBytes = 0, indexBytes = 0, uvPointBytes = 0,
                uvIndexBytes = 0, faceBytes = 0;
    GLsizei indexCount = 0, uvIndexCount = 0;
    std::size_t vertexCount = 0;
    std::uint32_t maxIndex = 0;
    bool hasFaceData = false;
    // Bounds of the vertices, for skipping surfaces the pick ray misses.
    glm::dvec3 boxMin{1.0}, boxMax{-1.0};
    GpuLines boundary, trimming, sharp;
    // The analysis overlay's pressure per triangle (a buffer texture), made on first use.
    GLuint pressureData = 0, pressureTexture = 0;
    std::size_t pressureBytes = 0;
    bool hasPressure = false;
    // For picking: triangle -> ShellMesh face and region.
    std::vector<std::uint32_t> faceIds;
    std::vector<std::int32_t> faceRegions;
};

// Colour blends "over"; alpha accumulates to 1 instead of being multiplied down, so that a
// toolkit compositing the framebuffer (QOpenGLWidget) never sees translucent fringe pixels.
void blendKeepingOpaque() {
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
}

}  // namespace

struct SceneRenderer::Impl {
    Renderer background;
    // The surface program per colour mode and pressure overlay (mesh.frag says why): index
    // meshIndex(mode, pressure).
    static constexpr int kColorModes = 4;
    static_assert(int(ColorMode::MetricLength) + 1 == kColorModes, "a program per colour mode");
    std::array<Program, 2 * kColorModes> meshes;
    Program line, handle, pick, marker, flat;
    std::vector<GpuSurface> surfaces;
    RendererStats stats;
    GLint maxTextureBufferSize = 0;

    GLuint handleVao = 0, handleBuffer = 0;
    // Guides: one buffer of every strip's points; per set its strips' ranges.
    GLuint guideVao = 0, guideBuffer = 0;
    struct GuideSet {
        std::vector<GLint> firsts;
        std::vector<GLsizei> counts;
        Rgb color;
        float widthPx = 1.0f;
        bool depthTested = true;
    };
    std::vector<GuideSet> guideSets;
    std::vector<glm::dvec3> uploadedHandles;

    // The analysis overlay's support symbols (points) and water planes (two triangles each).
    GLuint markerVao = 0, markerBuffer = 0, waterVao = 0, waterBuffer = 0;
    GLsizei markerCount = 0, waterVertexCount = 0;

    GLuint pickFbo = 0, pickColor = 0, pickDepth = 0;
    int pickWidth = 0, pickHeight = 0;

    // Allocates (glBufferData) when the size changes, else updates in place (glBufferSubData).
    // GL_COPY_WRITE_BUFFER is used as the binding point because it belongs to no VAO: binding
    // an index buffer to GL_ELEMENT_ARRAY_BUFFER here would rewire whatever VAO is bound.
    void upload(GLuint buffer, std::size_t& currentBytes, const void* data, std::size_t bytes,
                GLenum usage) {
        glBindBuffer(GL_COPY_WRITE_BUFFER, buffer);
        if (bytes == currentBytes && bytes > 0) {
            glBufferSubData(GL_COPY_WRITE_BUFFER, 0, GLsizeiptr(bytes), data);
            ++stats.bufferSubUploads;
        } else if (bytes != currentBytes) {
            glBufferData(GL_COPY_WRITE_BUFFER, GLsizeiptr(bytes), bytes ? data : nullptr, usage);
            ++stats.bufferUploads;
        }
        currentBytes = bytes;
        glBindBuffer(GL_COPY_WRITE_BUFFER, 0);
    }

    template <class T>
    void upload(GLuint buffer, std::size_t& currentBytes, const std::vector<T>& data,
                GLenum usage) {
        upload(buffer, currentBytes, data.data(), data.size() * sizeof(T), usage);
    }

    static void attribute(GLuint index, GLuint buffer, int components) {
        glBindBuffer(GL_ARRAY_BUFFER, buffer);
        glEnableVertexAttribArray(index);
        glVertexAttribPointer(index, components, GL_FLOAT, GL_FALSE, 0, nullptr);
    }

    void createLines(GpuLines& lines) {
        glGenVertexArrays(1, &lines.vao);
        glGenVertexArrays(1, &lines.uvVao);
        glGenBuffers(1, &lines.positions);
        glGenBuffers(1, &lines.uvs);
        glBindVertexArray(lines.vao);
        attribute(0, lines.positions, 3);
        glBindVertexArray(lines.uvVao);
        attribute(0, lines.uvs, 2);
        glBindVertexArray(0);
        glBindBuffer(GL_ARRAY_BUFFER, 0);
    }

    void uploadLines(GpuLines& gpu, const LineSet& lines) {
        upload(gpu.positions, gpu.positionBytes, lines.positions, GL_DYNAMIC_DRAW);
        upload(gpu.uvs, gpu.uvBytes, lines.uvs, GL_DYNAMIC_DRAW);
        gpu.firsts.clear();
        gpu.counts.clear();
        for (std::size_t k = 0; k < lines.polylineCount(); ++k) {
            const GLsizei count = GLsizei(lines.starts[k + 1] - lines.starts[k]);
            if (count >= 2) {
                gpu.firsts.push_back(GLint(lines.starts[k]));
                gpu.counts.push_back(count);
            }
        }
    }

    // VAOs reference buffer objects, not their storage, so they are wired once here and stay
    // valid when uploads reallocate the storage.
    GpuSurface createSurface() {
        GpuSurface gpu;
        glGenVertexArrays(1, &gpu.vao);
        glGenVertexArrays(1, &gpu.uvVao);
        GLuint buffers[7];
        glGenBuffers(7, buffers);
        gpu.positions = buffers[0];
        gpu.normals = buffers[1];
        gpu.indices = buffers[2];
        gpu.uvPoints = buffers[3];
        gpu.uvIndices = buffers[4];
        gpu.faceData = buffers[5];
        glDeleteBuffers(1, &buffers[6]);
        glBindVertexArray(gpu.vao);
        attribute(0, gpu.positions, 3);
        attribute(1, gpu.normals, 3);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gpu.indices);
        glBindVertexArray(gpu.uvVao);
        attribute(0, gpu.uvPoints, 2);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gpu.uvIndices);
        glBindVertexArray(0);
        glBindBuffer(GL_ARRAY_BUFFER, 0);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
        glGenTextures(1, &gpu.faceTexture);  // attached to faceData in uploadSurface
        createLines(gpu.boundary);
        createLines(gpu.trimming);
        createLines(gpu.sharp);
        return gpu;
    }

    void uploadSurface(GpuSurface& gpu, const RenderSurface& surface) {
        upload(gpu.positions, gpu.positionBytes, surface.positions, GL_DYNAMIC_DRAW);
        upload(gpu.normals, gpu.normalBytes, surface.normals, GL_DYNAMIC_DRAW);
        upload(gpu.indices, gpu.indexBytes, surface.indices, GL_STATIC_DRAW);
        upload(gpu.uvPoints, gpu.uvPointBytes, surface.uvPoints, GL_STATIC_DRAW);
        upload(gpu.uvIndices, gpu.uvIndexBytes, surface.uvIndices, GL_STATIC_DRAW);
        const std::size_t triangles = surface.triangleCount();
        // Per triangle: region id, alpha, metric deviation (-1: no size field), unused.
        std::vector<float> faceData(triangles * 4);
        for (std::size_t t = 0; t < triangles; ++t) {
            faceData[4 * t] = t < surface.faceRegions.size() ? float(surface.faceRegions[t]) : 0.0f;
            faceData[4 * t + 1] = t < surface.faceAlphas.size() ? surface.faceAlphas[t] : 1.0f;
            const float d = t < surface.faceMetricDeviations.size() ? surface.faceMetricDeviations[t] : -1.0f;
            // The shader gets the colormap's argument, as metricDeviationColor computes it.
            faceData[4 * t + 2] = d < 0.0f ? -1.0f : std::isfinite(d) ? std::min(d, 1.0f) : 1.0f;
        }
        upload(gpu.faceData, gpu.faceBytes, faceData, GL_STATIC_DRAW);
        // Re-attached after every upload: Mesa sizes a buffer texture when it is attached, so
        // one attached while its buffer was empty (or smaller) reads zeros beyond that size.
        glBindTexture(GL_TEXTURE_BUFFER, gpu.faceTexture);
        glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, gpu.faceData);
        glBindTexture(GL_TEXTURE_BUFFER, 0);
        gpu.hasFaceData = triangles > 0 && triangles <= std::size_t(maxTextureBufferSize);
        gpu.indexCount = GLsizei(surface.indices.size());
        gpu.hasPressure = false;  // of the old triangles: the overlay is set again after this
        gpu.uvIndexCount = GLsizei(std::min(surface.uvIndices.size(), surface.indices.size()));
        gpu.vertexCount = surface.vertexCount();
        gpu.maxIndex = 0;
        for (std::uint32_t index : surface.indices) gpu.maxIndex = std::max(gpu.maxIndex, index);
        setBox(gpu, surface.positions);
        gpu.faceIds = surface.faceIds;
        gpu.faceRegions = surface.faceRegions;
        uploadLines(gpu.boundary, surface.boundary);
        uploadLines(gpu.trimming, surface.trimming);
        uploadLines(gpu.sharp, surface.sharp);
    }

    static void setBox(GpuSurface& gpu, const std::vector<float>& positions) {
        gpu.boxMin = glm::dvec3(1.0);
        gpu.boxMax = glm::dvec3(-1.0);
        if (positions.size() < 3) return;
        glm::vec3 lo(positions[0], positions[1], positions[2]), hi = lo;
        for (std::size_t i = 3; i + 2 < positions.size(); i += 3) {
            const glm::vec3 p(positions[i], positions[i + 1], positions[i + 2]);
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
        gpu.boxMin = lo;
        gpu.boxMax = hi;
    }

    // Whether the ray may hit the box (slab test, the box grown by a relative margin so that
    // float rounding of the vertices never loses a hit).
    static bool rayMayHit(const Ray& ray, const glm::dvec3& boxMin, const glm::dvec3& boxMax) {
        if (!(boxMin.x <= boxMax.x)) return false;
        const double margin = 1e-4 * glm::length(boxMax - boxMin) + 1e-9;
        double t0 = -std::numeric_limits<double>::infinity();
        double t1 = std::numeric_limits<double>::infinity();
        for (int k = 0; k < 3; ++k) {
            const double lo = boxMin[k] - margin, hi = boxMax[k] + margin;
            if (std::abs(ray.direction[k]) < 1e-300) {
                if (ray.origin[k] < lo || ray.origin[k] > hi) return false;
                continue;
            }
            double a = (lo - ray.origin[k]) / ray.direction[k];
            double b = (hi - ray.origin[k]) / ray.direction[k];
            if (a > b) std::swap(a, b);
            t0 = std::max(t0, a);
            t1 = std::min(t1, b);
        }
        return t0 <= t1;
    }

    static void releaseLines(GpuLines& lines) {
        const GLuint vaos[] = {lines.vao, lines.uvVao};
        const GLuint buffers[] = {lines.positions, lines.uvs};
        glDeleteVertexArrays(2, vaos);
        glDeleteBuffers(2, buffers);
        lines = GpuLines{};
    }

    static void releaseSurface(GpuSurface& gpu) {
        const GLuint vaos[] = {gpu.vao, gpu.uvVao};
        const GLuint buffers[] = {gpu.positions, gpu.normals,   gpu.indices,
                                  gpu.uvPoints,  gpu.uvIndices, gpu.faceData};
        glDeleteVertexArrays(2, vaos);
        glDeleteBuffers(6, buffers);
        glDeleteTextures(1, &gpu.faceTexture);
        if (gpu.pressureData != 0) {
            glDeleteBuffers(1, &gpu.pressureData);
            glDeleteTextures(1, &gpu.pressureTexture);
        }
        releaseLines(gpu.boundary);
        releaseLines(gpu.trimming);
        releaseLines(gpu.sharp);
        gpu = GpuSurface{};
    }

    void releasePickTarget() {
        if (pickFbo != 0) glDeleteFramebuffers(1, &pickFbo);
        if (pickColor != 0) glDeleteRenderbuffers(1, &pickColor);
        if (pickDepth != 0) glDeleteRenderbuffers(1, &pickDepth);
        pickFbo = pickColor = pickDepth = 0;
        pickWidth = pickHeight = 0;
    }

    // An integer colour target for (surface + 1, triangle) and a depth buffer, at the size of
    // the viewport; reallocated only when the viewport size changes.
    bool ensurePickTarget(int width, int height) {
        if (pickFbo != 0 && width == pickWidth && height == pickHeight) {
            return true;
        }
        releasePickTarget();
        glGenFramebuffers(1, &pickFbo);
        glGenRenderbuffers(1, &pickColor);
        glGenRenderbuffers(1, &pickDepth);
        glBindRenderbuffer(GL_RENDERBUFFER, pickColor);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_RG32UI, width, height);
        glBindRenderbuffer(GL_RENDERBUFFER, pickDepth);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
        glBindRenderbuffer(GL_RENDERBUFFER, 0);
        glBindFramebuffer(GL_FRAMEBUFFER, pickFbo);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, pickColor);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, pickDepth);
        const bool complete = glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
        if (!complete) {
            releasePickTarget();
            return false;
        }
        pickWidth = width;
        pickHeight = height;
        return true;
    }

    void setCameraUniforms(Program& program, const Camera& camera) {
        program.set("uView", camera.view());
        program.set("uProjection", camera.projection());
    }

    // The surfaces a frame shows (and picking sees): all of them but the hidden ones, or the
    // parameter-space one.
    std::vector<int> visibleSurfaces(const DisplayOptions& options) const {
        std::vector<int> result;
        if (options.viewMode == ViewMode::ParameterSpace) {
            if (options.parameterSurface >= 0 && options.parameterSurface < int(surfaces.size())) {
                result.push_back(options.parameterSurface);
            }
            return result;
        }
        for (int i = 0; i < int(surfaces.size()); ++i)
            if (std::find(options.hiddenSurfaces.begin(), options.hiddenSurfaces.end(), i) == options.hiddenSurfaces.end())
                result.push_back(i);
        return result;
    }

    // Links the surface program of every colour mode and pressure overlay from mesh.frag with
    // COLOR_MODE and PRESSURE defined, and sets each one's constant uniforms.
    bool linkMeshPrograms(std::string* error) {
        const std::string_view vertex = shaderSource("mesh.vert"), geometry = shaderSource("mesh.geom"),
                               fragment = shaderSource("mesh.frag");
        const std::size_t versionEnd = fragment.find('\n');
        if (vertex.empty() || geometry.empty() || versionEnd == std::string_view::npos) {
            setError(error, "shader sources of program mesh are missing from the build");
            return false;
        }
        for (int mode = 0; mode < kColorModes; ++mode) {
            for (const bool pressure : {false, true}) {
                const std::string code = std::string(fragment.substr(0, versionEnd + 1)) + "#define COLOR_MODE " +
                                         std::to_string(mode) + "\n#define PRESSURE " + (pressure ? "1" : "0") +
                                         "\n" + std::string(fragment.substr(versionEnd + 1));
                Program& mesh = meshes[std::size_t(meshIndex(ColorMode(mode), pressure))];
                mesh.id = gl::linkProgram("mesh", {"mesh.vert", vertex}, {"mesh.geom", geometry},
                                          {"mesh.frag", code}, error);
                if (mesh.id == 0) return false;
                setMeshConstants(mesh);
            }
        }
        glUseProgram(0);
        return true;
    }

    static void setMeshConstants(Program& mesh) {
        glUseProgram(mesh.id);
        mesh.set("uFaceData", 0);
        mesh.set("uPressure", 1);
        const Rgb pressureStops[3] = {kPressureNegative, kPressureZero, kPressurePositive};
        glUniform3fv(mesh.location("uPressureColors"), 3, &pressureStops[0].r);
        std::array<float, 3 * 12> palette{};
        for (int i = 0; i < 12; ++i) {
            const Rgb c = regionColor(i);
            palette[std::size_t(3 * i)] = c.r;
            palette[std::size_t(3 * i + 1)] = c.g;
            palette[std::size_t(3 * i + 2)] = c.b;
        }
        static_assert(sizeof(palette) == 12 * 3 * sizeof(float));
        glUniform3fv(mesh.location("uRegionPalette"), 12, palette.data());
        const std::vector<LegendTick> legend = qualityLegend();
        std::array<float, 15> stopColors{};
        std::array<float, 5> stopValues{};
        for (std::size_t i = 0; i < std::min<std::size_t>(legend.size(), 5); ++i) {
            stopValues[i] = legend[i].value;
            stopColors[3 * i] = legend[i].color.r;
            stopColors[3 * i + 1] = legend[i].color.g;
            stopColors[3 * i + 2] = legend[i].color.b;
        }
        glUniform3fv(mesh.location("uQualityColors"), 5, stopColors.data());
        glUniform1fv(mesh.location("uQualityValues"), 5, stopValues.data());
        mesh.set("uNoSizeFieldColor", kNoSizeFieldColor);
        mesh.set("uHoverTint", kHoverTint);
        mesh.set("uHoverAmount", kHoverAmount);
        mesh.set("uSelectTint", kSelectTint);
        mesh.set("uSelectAmount", kSelectAmount);
        mesh.set("uBackTint", kBackFaceTint);
        mesh.set("uBackAmount", kBackFaceAmount);
        mesh.set("uEdgeColor", kMeshEdgeColor);
    }

    static int meshIndex(ColorMode mode, bool pressure) { return 2 * int(mode) + (pressure ? 1 : 0); }

    // The frame's uniforms, set on a surface program the first time a frame uses it.
    void prepareMeshProgram(Program& mesh, const Camera& camera, const DisplayOptions& options) {
        const bool uvView = options.viewMode == ViewMode::ParameterSpace;
        glUseProgram(mesh.id);
        setCameraUniforms(mesh, camera);
        mesh.set("uViewport", glm::vec2(camera.width(), camera.height()));
        mesh.set("uPerspective", camera.projectionMode() == ProjectionMode::Perspective);
        // The parameter-space view is a flat diagram, as in the paper's figures.
        mesh.set("uLighting", options.lighting && !uvView);
        mesh.set("uShaded", options.shaded);
        mesh.set("uEdges", options.meshEdges);
        mesh.set("uEdgeHalfWidth", 0.5f * std::max(options.edgeWidthPx, 0.0f));
    }

    void drawSurfaces(const Camera& camera, const DisplayOptions& options) {
        const bool uvView = options.viewMode == ViewMode::ParameterSpace;
        if (!options.shaded) {
            glEnable(GL_BLEND);
            blendKeepingOpaque();
        }
        // The parameter-space VAO has no normal array: the current generic value is used.
        glVertexAttrib3f(1, 0.0f, 0.0f, 1.0f);
        glActiveTexture(GL_TEXTURE0);
        std::uint64_t triangles = 0;
        std::array<bool, 2> prepared{false, false};  // without, with pressure
        int current = -1;
        for (int s : visibleSurfaces(options)) {
            GpuSurface& gpu = surfaces[std::size_t(s)];
            const GLsizei count = uvView ? gpu.uvIndexCount : gpu.indexCount;
            if (count == 0) continue;
            const bool pressure = options.showAnalysis && gpu.hasPressure;
            const int index = meshIndex(options.colorMode, pressure);
            Program& mesh = meshes[std::size_t(index)];
            if (!prepared[pressure ? 1 : 0]) {
                prepareMeshProgram(mesh, camera, options);
                prepared[pressure ? 1 : 0] = true;
            } else if (index != current) {
                glUseProgram(mesh.id);
            }
            current = index;
            mesh.set("uSurfaceColor", surfaceColor(s));
            mesh.set("uHovered", s == options.hoveredSurface);
            mesh.set("uSelected", s == options.selectedSurface);
            mesh.set("uSelectedRegion", options.selectedRegion);
            mesh.set("uHasFaceData", gpu.hasFaceData);
            if (pressure) {
                glActiveTexture(GL_TEXTURE1);
                glBindTexture(GL_TEXTURE_BUFFER, gpu.pressureTexture);
                glActiveTexture(GL_TEXTURE0);
            }
            glBindTexture(GL_TEXTURE_BUFFER, gpu.faceTexture);
            glBindVertexArray(uvView ? gpu.uvVao : gpu.vao);
            glDrawElements(GL_TRIANGLES, count, GL_UNSIGNED_INT, nullptr);
            triangles += std::uint64_t(count / 3);
        }
        glBindTexture(GL_TEXTURE_BUFFER, 0);
        glActiveTexture(GL_TEXTURE1);
        glBindTexture(GL_TEXTURE_BUFFER, 0);
        glActiveTexture(GL_TEXTURE0);
        glDisable(GL_BLEND);
        stats.trianglesLastFrame = triangles;
    }

    void drawLines(const Camera& camera, const DisplayOptions& options) {
        if (!options.showBoundaries && !options.showTrimming) return;
        const bool uvView = options.viewMode == ViewMode::ParameterSpace;
        const bool perspective = camera.projectionMode() == ProjectionMode::Perspective;
        glUseProgram(line.id);
        setCameraUniforms(line, camera);
        line.set("uViewport", glm::vec2(camera.width(), camera.height()));
        line.set("uHalfWidth", 0.5f * std::max(options.curveWidthPx, 0.0f));
        line.set("uPerspective", perspective);
        // 0.2 % of the depth in perspective; in orthographic views the same fraction of the
        // pivot distance, comparable to the depth of the model.
        line.set("uDepthPull", perspective ? 0.002f : float(0.002 * camera.distance()));
        glEnable(GL_BLEND);
        blendKeepingOpaque();
        // The fringe is translucent: it must not hide curves drawn after it.
        glDepthMask(GL_FALSE);
        for (int s : visibleSurfaces(options)) {
            GpuSurface& gpu = surfaces[std::size_t(s)];
            // A faceted surface's sharp edges read as its outline, as boundaries do; the
            // parameter view has no place for them (no (u, v)).
            const std::pair<GpuLines*, bool> sets[] = {{&gpu.boundary, options.showBoundaries},
                                                       {&gpu.trimming, options.showTrimming},
                                                       {&gpu.sharp, options.showBoundaries && !uvView}};
            for (const auto& [lines, shown] : sets) {
                if (!shown || lines->counts.empty()) continue;
                line.set("uColor", lines == &gpu.trimming ? kTrimmingColor : kBoundaryColor);
                line.set("uHalfWidth", 0.5f * std::max(lines == &gpu.sharp ? options.sharpEdgeWidthPx
                                                                           : options.curveWidthPx,
                                                       0.0f));
                glBindVertexArray(uvView ? lines->uvVao : lines->vao);
                glMultiDrawArrays(GL_LINE_STRIP, lines->firsts.data(), lines->counts.data(),
                                  GLsizei(lines->counts.size()));
            }
        }
        glDepthMask(GL_TRUE);
        glDisable(GL_BLEND);
    }

    // A vertex array of one 3-float attribute over its own buffer, made on first use.
    void ensurePointArray(GLuint& vao, GLuint& buffer) {
        if (vao != 0) return;
        glGenVertexArrays(1, &vao);
        glGenBuffers(1, &buffer);
        glBindVertexArray(vao);
        attribute(0, buffer, 3);
        glBindVertexArray(0);
        glBindBuffer(GL_ARRAY_BUFFER, 0);
    }

    void uploadPoints(GLuint buffer, const std::vector<glm::dvec3>& points) {
        std::vector<float> data;
        data.reserve(points.size() * 3);
        for (const glm::dvec3& p : points) data.insert(data.end(), {float(p.x), float(p.y), float(p.z)});
        glBindBuffer(GL_ARRAY_BUFFER, buffer);
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.size() * sizeof(float)), data.data(), GL_STATIC_DRAW);
        glBindBuffer(GL_ARRAY_BUFFER, 0);
        ++stats.bufferUploads;
    }

    void uploadPressure(GpuSurface& gpu, const std::vector<float>& pressure) {
        gpu.hasPressure = !pressure.empty() && pressure.size() == faceCountOf(gpu) &&
                          pressure.size() <= std::size_t(maxTextureBufferSize);
        if (!gpu.hasPressure) return;
        if (gpu.pressureData == 0) {
            glGenBuffers(1, &gpu.pressureData);
            glGenTextures(1, &gpu.pressureTexture);
        }
        upload(gpu.pressureData, gpu.pressureBytes, pressure, GL_STATIC_DRAW);
        // Attached after the upload, as the face data is (Mesa sizes the texture then).
        glBindTexture(GL_TEXTURE_BUFFER, gpu.pressureTexture);
        glTexBuffer(GL_TEXTURE_BUFFER, GL_R32F, gpu.pressureData);
        glBindTexture(GL_TEXTURE_BUFFER, 0);
    }

    static std::size_t faceCountOf(const GpuSurface& gpu) { return std::size_t(gpu.indexCount) / 3; }

    // Support symbols (depth-tested: the far side of the model hides them) and water planes
    // (translucent, not writing depth, so the model shows through from both sides).
    void drawAnalysis(const Camera& camera, const DisplayOptions& options) {
        if (!options.showAnalysis || options.viewMode == ViewMode::ParameterSpace) return;
        const bool perspective = camera.projectionMode() == ProjectionMode::Perspective;
        if (markerCount > 0) {
            glUseProgram(marker.id);
            setCameraUniforms(marker, camera);
            marker.set("uViewport", glm::vec2(camera.width(), camera.height()));
            marker.set("uSize", std::max(options.supportSizePx, 1.0f));
            marker.set("uPerspective", perspective);
            marker.set("uDepthPull", perspective ? 0.004f : float(0.004 * camera.distance()));
            marker.set("uColor", kSupportColor);
            glBindVertexArray(markerVao);
            glDrawArrays(GL_POINTS, 0, markerCount);
        }
        if (waterVertexCount > 0) {
            glUseProgram(flat.id);
            setCameraUniforms(flat, camera);
            flat.set("uColor", kWaterColor);
            flat.set("uOpacity", kWaterOpacity);
            glEnable(GL_BLEND);
            blendKeepingOpaque();
            glDepthMask(GL_FALSE);
            glBindVertexArray(waterVao);
            glDrawArrays(GL_TRIANGLES, 0, waterVertexCount);
            glDepthMask(GL_TRUE);
            glDisable(GL_BLEND);
        }
    }

    void drawGuides(const Camera& camera, const DisplayOptions& options) {
        if (guideSets.empty() || options.viewMode == ViewMode::ParameterSpace) return;
        const bool perspective = camera.projectionMode() == ProjectionMode::Perspective;
        glUseProgram(line.id);
        setCameraUniforms(line, camera);
        line.set("uViewport", glm::vec2(camera.width(), camera.height()));
        line.set("uPerspective", perspective);
        line.set("uDepthPull", perspective ? 0.002f : float(0.002 * camera.distance()));
        glEnable(GL_BLEND);
        blendKeepingOpaque();
        glDepthMask(GL_FALSE);
        glBindVertexArray(guideVao);
        for (const GuideSet& set : guideSets) {
            if (set.counts.empty()) continue;
            if (set.depthTested) glEnable(GL_DEPTH_TEST);
            else glDisable(GL_DEPTH_TEST);
            line.set("uColor", set.color);
            line.set("uHalfWidth", 0.5f * std::max(set.widthPx, 0.0f));
            glMultiDrawArrays(GL_LINE_STRIP, set.firsts.data(), set.counts.data(), GLsizei(set.counts.size()));
        }
        glEnable(GL_DEPTH_TEST);
        glDepthMask(GL_TRUE);
        glDisable(GL_BLEND);
    }

    void drawHandles(const Camera& camera, const DisplayOptions& options) {
        if (options.handles.empty()) return;
        if (handleVao == 0) {
            glGenVertexArrays(1, &handleVao);
            glGenBuffers(1, &handleBuffer);
            glBindVertexArray(handleVao);
            attribute(0, handleBuffer, 3);
            glBindVertexArray(0);
            glBindBuffer(GL_ARRAY_BUFFER, 0);
        }
        // A few dozen points; uploaded only when they moved.
        if (options.handles != uploadedHandles) {
            std::vector<float> points;
            points.reserve(options.handles.size() * 3);
            for (const glm::dvec3& p : options.handles) {
                points.insert(points.end(), {float(p.x), float(p.y), float(p.z)});
            }
            glBindBuffer(GL_ARRAY_BUFFER, handleBuffer);
            glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(points.size() * sizeof(float)), points.data(),
                         GL_DYNAMIC_DRAW);
            glBindBuffer(GL_ARRAY_BUFFER, 0);
            uploadedHandles = options.handles;
        }
        glDisable(GL_DEPTH_TEST);
        glUseProgram(handle.id);
        setCameraUniforms(handle, camera);
        handle.set("uViewport", glm::vec2(camera.width(), camera.height()));
        handle.set("uSize", std::max(options.handleSizePx, 1.0f));
        handle.set("uActive", options.activeHandle);
        glBindVertexArray(handleVao);
        glDrawArrays(GL_POINTS, 0, GLsizei(options.handles.size()));
    }
};

SceneRenderer::SceneRenderer() : m_impl(std::make_unique<Impl>()) {}

SceneRenderer::~SceneRenderer() = default;

bool SceneRenderer::isInitialized() const { return m_impl->meshes[0].id != 0; }

bool SceneRenderer::initialize(std::string* error) {
    release();
    Impl& impl = *m_impl;
    // Checks the context (desktop GL >= 3.3 core) and sets up the background gradient.
    if (!impl.background.initialize(error)) {
        return false;
    }
    struct ProgramSpec {
        Program* program;
        const char* name;
        const char* vertex;
        const char* geometry;  // may be null
        const char* fragment;
    };
    const ProgramSpec specs[] = {
        {&impl.line, "line", "line.vert", "line.geom", "line.frag"},
        {&impl.handle, "handle", "handle.vert", "handle.geom", "handle.frag"},
        {&impl.pick, "pick", "pick.vert", nullptr, "pick.frag"},
        {&impl.marker, "marker", "marker.vert", "marker.geom", "marker.frag"},
        {&impl.flat, "flat", "flat.vert", nullptr, "flat.frag"},
    };
    for (const ProgramSpec& spec : specs) {
        auto source = [](const char* name) {
            return gl::ShaderSource{name ? name : "", name ? shaderSource(name) : ""};
        };
        const gl::ShaderSource vertex = source(spec.vertex);
        const gl::ShaderSource geometry = source(spec.geometry);
        const gl::ShaderSource fragment = source(spec.fragment);
        if (vertex.code.empty() || fragment.code.empty() ||
            (spec.geometry && geometry.code.empty())) {
            setError(error, std::string("shader sources of program ") + spec.name +
                                " are missing from the build");
            release();
            return false;
        }
        spec.program->id = gl::linkProgram(spec.name, vertex, geometry, fragment, error);
        if (spec.program->id == 0) {
            release();
            return false;
        }
    }

    if (!impl.linkMeshPrograms(error)) {
        release();
        return false;
    }
    // Uniforms that never change are program state: set once here.
    glUseProgram(impl.handle.id);
    impl.handle.set("uColor", kHandleColor);
    impl.handle.set("uActiveColor", kHandleActiveColor);
    glUseProgram(0);
    glGetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &impl.maxTextureBufferSize);

    if (const std::string codes = gl::pendingErrors(); !codes.empty()) {
        setError(error, "OpenGL error(s) " + codes + " while setting up the scene renderer");
        release();
        return false;
    }
    return true;
}

void SceneRenderer::release() {
    Impl& impl = *m_impl;
    clearScene();
    if (impl.handleVao != 0) {
        glDeleteVertexArrays(1, &impl.handleVao);
        glDeleteBuffers(1, &impl.handleBuffer);
        impl.handleVao = impl.handleBuffer = 0;
    }
    impl.uploadedHandles.clear();
    if (impl.guideVao != 0) {
        glDeleteVertexArrays(1, &impl.guideVao);
        glDeleteBuffers(1, &impl.guideBuffer);
        impl.guideVao = impl.guideBuffer = 0;
    }
    impl.guideSets.clear();
    for (GLuint* vao : {&impl.markerVao, &impl.waterVao})
        if (*vao != 0) glDeleteVertexArrays(1, vao);
    for (GLuint* buffer : {&impl.markerBuffer, &impl.waterBuffer})
        if (*buffer != 0) glDeleteBuffers(1, buffer);
    impl.markerVao = impl.waterVao = impl.markerBuffer = impl.waterBuffer = 0;
    impl.markerCount = impl.waterVertexCount = 0;
    impl.releasePickTarget();
    for (Program& mesh : impl.meshes) mesh.release();
    impl.line.release();
    impl.handle.release();
    impl.pick.release();
    impl.marker.release();
    impl.flat.release();
    impl.background.release();
}

void SceneRenderer::setScene(const RenderScene& scene) {
    if (!isInitialized()) return;
    clearScene();
    Impl& impl = *m_impl;
    impl.surfaces.reserve(scene.surfaces.size());
    for (const RenderSurface& surface : scene.surfaces) {
        impl.surfaces.push_back(impl.createSurface());
        impl.uploadSurface(impl.surfaces.back(), surface);
    }
}

void SceneRenderer::setAnalysisOverlay(const AnalysisOverlay& overlay) {
    if (!isInitialized()) return;
    Impl& impl = *m_impl;
    for (std::size_t s = 0; s < impl.surfaces.size(); ++s)
        impl.uploadPressure(impl.surfaces[s], s < overlay.pressures.size() ? overlay.pressures[s] : std::vector<float>{});
    impl.ensurePointArray(impl.markerVao, impl.markerBuffer);
    impl.uploadPoints(impl.markerBuffer, overlay.supportPoints);
    impl.markerCount = GLsizei(overlay.supportPoints.size());
    std::vector<glm::dvec3> water;
    for (const auto& q : overlay.waterPlanes) water.insert(water.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
    impl.ensurePointArray(impl.waterVao, impl.waterBuffer);
    impl.uploadPoints(impl.waterBuffer, water);
    impl.waterVertexCount = GLsizei(water.size());
}

bool SceneRenderer::hasPressure(int surface) const {
    return surface >= 0 && surface < surfaceCount() && m_impl->surfaces[std::size_t(surface)].hasPressure;
}

void SceneRenderer::clearScene() {
    for (GpuSurface& gpu : m_impl->surfaces) {
        Impl::releaseSurface(gpu);
    }
    m_impl->surfaces.clear();
}

void SceneRenderer::setGuides(const std::vector<GuideLines>& guides) {
    if (!isInitialized()) return;
    Impl& impl = *m_impl;
    impl.ensurePointArray(impl.guideVao, impl.guideBuffer);
    std::vector<glm::dvec3> points;
    impl.guideSets.clear();
    for (const GuideLines& g : guides) {
        Impl::GuideSet set;
        set.color = g.color;
        set.widthPx = g.widthPx;
        set.depthTested = g.depthTested;
        for (const auto& strip : g.strips) {
            if (strip.size() < 2) continue;
            set.firsts.push_back(GLint(points.size()));
            set.counts.push_back(GLsizei(strip.size()));
            points.insert(points.end(), strip.begin(), strip.end());
        }
        impl.guideSets.push_back(std::move(set));
    }
    // Not counted in stats(): guides are not scene data (a drag's upload counts stay the same).
    std::vector<float> data;
    data.reserve(points.size() * 3);
    for (const glm::dvec3& p : points) data.insert(data.end(), {float(p.x), float(p.y), float(p.z)});
    glBindBuffer(GL_ARRAY_BUFFER, impl.guideBuffer);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.size() * sizeof(float)), data.data(), GL_DYNAMIC_DRAW);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
}

int SceneRenderer::surfaceCount() const { return int(m_impl->surfaces.size()); }

bool SceneRenderer::updateSurface(int index, const RenderSurface& surface) {
    if (!isInitialized() || index < 0 || index >= surfaceCount()) return false;
    m_impl->uploadSurface(m_impl->surfaces[std::size_t(index)], surface);
    return true;
}

bool SceneRenderer::updateSurfacePositions(int index, const std::vector<float>& positions,
                                           const std::vector<float>& normals) {
    if (!isInitialized() || index < 0 || index >= surfaceCount()) return false;
    if (positions.size() != normals.size() || positions.size() % 3 != 0) return false;
    GpuSurface& gpu = m_impl->surfaces[std::size_t(index)];
    const std::size_t vertexCount = positions.size() / 3;
    if (gpu.indexCount > 0 && gpu.maxIndex >= vertexCount) return false;
    m_impl->upload(gpu.positions, gpu.positionBytes, positions, GL_DYNAMIC_DRAW);
    m_impl->upload(gpu.normals, gpu.normalBytes, normals, GL_DYNAMIC_DRAW);
    gpu.vertexCount = vertexCount;
    Impl::setBox(gpu, positions);
    return true;
}

void SceneRenderer::render(const Camera& camera, const DisplayOptions& options) {
    if (!isInitialized()) return;
    Impl& impl = *m_impl;
    impl.background.resize(camera.width(), camera.height());
    if (options.background) {
        impl.background.render();  // sets the viewport, clears colour and depth
    } else {
        glViewport(0, 0, camera.width(), camera.height());
        glDisable(GL_SCISSOR_TEST);
        glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
        glDepthMask(GL_TRUE);
        glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
        glClearDepth(1.0);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    }
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    impl.drawSurfaces(camera, options);
    impl.drawLines(camera, options);
    impl.drawAnalysis(camera, options);
    impl.drawGuides(camera, options);
    impl.drawHandles(camera, options);
    glBindVertexArray(0);
    glUseProgram(0);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glDepthMask(GL_TRUE);
    ++impl.stats.frames;
}

std::optional<PickHit> SceneRenderer::renderPick(const Camera& camera, int x, int y,
                                                 const DisplayOptions& options) {
    if (!isInitialized()) return std::nullopt;
    const int width = camera.width(), height = camera.height();
    if (x < 0 || y < 0 || x >= width || y >= height) return std::nullopt;
    Impl& impl = *m_impl;

    GLint previousDraw = 0, previousRead = 0;
    GLint previousViewport[4] = {0, 0, 0, 0};
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &previousDraw);
    glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &previousRead);
    glGetIntegerv(GL_VIEWPORT, previousViewport);
    const GLboolean previousScissor = glIsEnabled(GL_SCISSOR_TEST);
    auto restore = [&] {
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, GLuint(previousDraw));
        glBindFramebuffer(GL_READ_FRAMEBUFFER, GLuint(previousRead));
        glViewport(previousViewport[0], previousViewport[1], previousViewport[2],
                   previousViewport[3]);
        if (previousScissor)
            glEnable(GL_SCISSOR_TEST);
        else
            glDisable(GL_SCISSOR_TEST);
    };
    if (!impl.ensurePickTarget(width, height)) {
        restore();
        return std::nullopt;
    }
    ++impl.stats.picks;
    glBindFramebuffer(GL_FRAMEBUFFER, impl.pickFbo);
    glViewport(0, 0, width, height);
    // The scissor limits clearing and rasterization to the one pixel read back, so a pick
    // costs the vertex work only.
    const int glY = height - 1 - y;
    glEnable(GL_SCISSOR_TEST);
    glScissor(x, glY, 1, 1);
    const GLuint zero[4] = {0, 0, 0, 0};
    const GLfloat farDepth = 1.0f;
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDepthMask(GL_TRUE);
    glClearBufferuiv(GL_COLOR, 0, zero);
    glClearBufferfv(GL_DEPTH, 0, &farDepth);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);

    const bool uvView = options.viewMode == ViewMode::ParameterSpace;
    glUseProgram(impl.pick.id);
    impl.setCameraUniforms(impl.pick, camera);
    const GLint surfaceId = impl.pick.location("uSurfaceId");
    // The ray can start inside a box (the near plane cuts the model): the slab test covers
    // the whole line, which only errs on the side of drawing a surface.
    const Ray ray = camera.rayThrough(glm::dvec2(x + 0.5, y + 0.5));
    for (int s : impl.visibleSurfaces(options)) {
        GpuSurface& gpu = impl.surfaces[std::size_t(s)];
        const GLsizei count = uvView ? gpu.uvIndexCount : gpu.indexCount;
        if (count == 0) continue;
        // In 3D, surfaces whose box the ray misses cannot be under the pixel: skipping them
        // saves their vertex work, which is all a scissored pick costs.
        if (!uvView && !Impl::rayMayHit(ray, gpu.boxMin, gpu.boxMax)) continue;
        glUniform1ui(surfaceId, GLuint(s + 1));
        glBindVertexArray(uvView ? gpu.uvVao : gpu.vao);
        glDrawElements(GL_TRIANGLES, count, GL_UNSIGNED_INT, nullptr);
    }
    glBindVertexArray(0);
    glUseProgram(0);

    GLuint ids[2] = {0, 0};
    GLfloat depth = 1.0f;
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(x, glY, 1, 1, GL_RG_INTEGER, GL_UNSIGNED_INT, ids);
    glReadPixels(x, glY, 1, 1, GL_DEPTH_COMPONENT, GL_FLOAT, &depth);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glDisable(GL_DEPTH_TEST);
    restore();

    if (ids[0] == 0 || ids[0] > impl.surfaces.size()) return std::nullopt;
    const GpuSurface& gpu = impl.surfaces[ids[0] - 1];
    if (ids[1] >= gpu.faceIds.size()) return std::nullopt;
    PickHit hit;
    hit.surface = int(ids[0] - 1);
    hit.triangle = int(ids[1]);
    hit.face = int(gpu.faceIds[ids[1]]);
    hit.region = ids[1] < gpu.faceRegions.size() ? gpu.faceRegions[ids[1]] : -1;
    hit.depth = depth;
    hit.world = camera.unproject(glm::dvec2(x + 0.5, y + 0.5), depth);
    return hit;
}

const RendererStats& SceneRenderer::stats() const { return m_impl->stats; }

std::string SceneRenderer::glVersion() const { return m_impl->background.glVersion(); }

std::string SceneRenderer::glRenderer() const { return m_impl->background.glRenderer(); }

int SceneRenderer::glMajorVersion() const { return m_impl->background.glMajorVersion(); }

int SceneRenderer::glMinorVersion() const { return m_impl->background.glMinorVersion(); }

int SceneRenderer::maxFacesPerSurface() const { return m_impl->maxTextureBufferSize; }

}  // namespace shellforge
