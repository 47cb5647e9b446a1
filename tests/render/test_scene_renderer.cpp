// SceneRenderer on a real GL context (xvfb + Mesa llvmpipe under ctest): known scenes are drawn
// into a framebuffer and pixels are checked against the colours the CPU side predicts
// (backgroundAt, surfaceColor, qualityColor, tints). A failing test saves its image as
// <test name>.png in the working directory (the build's tests/render folder).
#include <gtest/gtest.h>

#include <QColor>
#include <QImage>
#include <QString>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "analysis_overlay.h"
#include "camera.h"
#include "colors.h"
#include "gl_program.h"
#include "gl_test_context.h"
#include "model/document.h"
#include "model/model.h"
#include "render_scene.h"
#include "renderer.h"
#include "scene_renderer.h"

using shellforge::Camera;
using shellforge::ColorMode;
using shellforge::DisplayOptions;
using shellforge::LineSet;
using shellforge::ProjectionMode;
using shellforge::RenderScene;
using shellforge::RenderSurface;
using shellforge::Rgb;
using shellforge::SceneRenderer;
using shellforge::StandardView;

namespace {

shellforge::test::GlTestContext* g_context = nullptr;

constexpr int kSize = 200;
// 8-bit quantization plus llvmpipe's rounding stay well inside this.
constexpr int kTolerance = 3;

int toByte(float c) { return int(std::lround(std::clamp(c, 0.0f, 1.0f) * 255.0f)); }

Rgb mix(const Rgb& a, const Rgb& b, float t) {
    return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t};
}

::testing::AssertionResult colorNear(const QColor& actual, const Rgb& expected,
                                     int tolerance = kTolerance) {
    const int dr = std::abs(actual.red() - toByte(expected.r));
    const int dg = std::abs(actual.green() - toByte(expected.g));
    const int db = std::abs(actual.blue() - toByte(expected.b));
    if (dr <= tolerance && dg <= tolerance && db <= tolerance) {
        return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure()
           << "got rgb(" << actual.red() << "," << actual.green() << "," << actual.blue()
           << "), expected rgb(" << toByte(expected.r) << "," << toByte(expected.g) << ","
           << toByte(expected.b) << ") +- " << tolerance;
}

Rgb backgroundAtRow(int row, int height) {
    return shellforge::backgroundAt(1.0f - (float(row) + 0.5f) / float(height));
}

float luminance(const QColor& c) { return 0.3f * c.red() + 0.59f * c.green() + 0.11f * c.blue(); }

// An n x n grid of quads (2 triangles each) on the square [x0, x0+size] x [y0, y0+size] at
// height z, counter-clockwise seen from +z. Face ids are offset by 1000 so a test can tell a
// face id from a triangle index. Faces with x < x0 + size/2 are region 0, the others region 1.
RenderSurface makeGrid(const std::string& name, double x0, double y0, double size, int n,
                       float alpha = 1.0f, double z = 0.0) {
    RenderSurface s;
    s.name = name;
    for (int j = 0; j <= n; ++j) {
        for (int i = 0; i <= n; ++i) {
            const double u = double(i) / n, v = double(j) / n;
            s.positions.insert(s.positions.end(),
                               {float(x0 + u * size), float(y0 + v * size), float(z)});
            s.normals.insert(s.normals.end(), {0.0f, 0.0f, 1.0f});
            s.uvs.insert(s.uvs.end(), {float(u), float(v)});
        }
    }
    auto vertex = [n](int i, int j) { return std::uint32_t(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            const std::uint32_t a = vertex(i, j), b = vertex(i + 1, j), c = vertex(i + 1, j + 1),
                                d = vertex(i, j + 1);
            for (const std::array<std::uint32_t, 3>& t :
                 {std::array<std::uint32_t, 3>{a, b, c}, std::array<std::uint32_t, 3>{a, c, d}}) {
                s.faceIds.push_back(std::uint32_t(1000 + s.triangleCount()));
                s.indices.insert(s.indices.end(), t.begin(), t.end());
                s.faceRegions.push_back(2 * i < n ? 0 : 1);
                s.faceAlphas.push_back(alpha);
            }
        }
    }
    s.regionCount = 2;
    s.uvPoints = s.uvs;
    s.uvIndices = s.indices;
    // The outer boundary as one closed loop.
    auto addPoint = [&s, n](int i, int j) {
        const std::size_t v = std::size_t(j * (n + 1) + i);
        s.boundary.positions.insert(
            s.boundary.positions.end(),
            {s.positions[3 * v], s.positions[3 * v + 1], s.positions[3 * v + 2]});
        s.boundary.uvs.insert(s.boundary.uvs.end(), {s.uvs[2 * v], s.uvs[2 * v + 1]});
        s.boundary.vertexIds.push_back(std::uint32_t(v));
    };
    for (int i = 0; i < n; ++i) addPoint(i, 0);
    for (int j = 0; j < n; ++j) addPoint(n, j);
    for (int i = n; i > 0; --i) addPoint(i, n);
    for (int j = n; j >= 0; --j) addPoint(0, j);
    s.boundary.starts = {0, std::uint32_t(s.boundary.vertexIds.size())};
    s.boxMin = {x0, y0, z};
    s.boxMax = {x0 + size, y0 + size, z};
    s.uvMin = {0.0, 0.0};
    s.uvMax = {1.0, 1.0};
    return s;
}

RenderScene sceneOf(std::vector<RenderSurface> surfaces) {
    RenderScene scene;
    scene.surfaces = std::move(surfaces);
    shellforge::updateSceneBounds(scene);
    return scene;
}

// Looking straight down at the z = 0 plane, orthographic, framing [lo, hi].
Camera topCamera(const glm::dvec3& lo, const glm::dvec3& hi, int width = kSize,
                 int height = kSize) {
    Camera camera;
    camera.setViewport(width, height);
    camera.setProjectionMode(ProjectionMode::Orthographic);
    camera.setStandardView(StandardView::Top);
    camera.fit(lo, hi);
    return camera;
}

// Flat colours, nothing drawn over the faces: each pixel is exactly its face's colour.
DisplayOptions flatOptions() {
    DisplayOptions options;
    options.lighting = false;
    options.meshEdges = false;
    options.showBoundaries = false;
    options.showTrimming = false;
    return options;
}

QPoint pixelOf(const Camera& camera, const glm::dvec3& world) {
    const glm::dvec2 p = camera.project(world).pixel;
    return {int(std::floor(p.x)), int(std::floor(p.y))};
}

class SceneRendererTest : public ::testing::Test {
protected:
    void SetUp() override {
        ASSERT_NE(g_context, nullptr);
        g_context->makeCurrent();
        std::string error;
        ASSERT_TRUE(m_renderer.initialize(&error)) << error;
    }

    void TearDown() override {
        if (HasFailure() && !m_image.isNull()) {
            const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
            const QString path = QString("%1.png").arg(info->name());
            m_image.save(path);
            std::printf("saved %s\n", qPrintable(path));
        }
        m_renderer.release();
    }

    QImage draw(const Camera& camera, const DisplayOptions& options) {
        g_context->bindFramebuffer(camera.width(), camera.height());
        m_renderer.render(camera, options);
        m_image = g_context->grab();
        return m_image;
    }

    SceneRenderer m_renderer;
    QImage m_image;
};

}  // namespace

TEST_F(SceneRendererTest, PatchAtTheCentreBackgroundAtTheCorners) {
    m_renderer.setScene(sceneOf({makeGrid("a", -1.0, -1.0, 2.0, 4)}));
    const Camera camera = topCamera({-2.0, -2.0, 0.0}, {2.0, 2.0, 0.0});
    const QImage image = draw(camera, DisplayOptions{});
    for (const QPoint corner :
         {QPoint(0, 0), QPoint(kSize - 1, 0), QPoint(0, kSize - 1), QPoint(kSize - 1, kSize - 1)}) {
        EXPECT_TRUE(colorNear(image.pixelColor(corner), backgroundAtRow(corner.y(), kSize)))
            << "corner " << corner.x() << "," << corner.y();
    }
    // Lit, so not exactly surfaceColor(0), but clearly that blue and far from the background.
    const QColor centre = image.pixelColor(kSize / 2 + 7, kSize / 2 + 3);
    EXPECT_FALSE(colorNear(centre, backgroundAtRow(kSize / 2, kSize), 30));
    EXPECT_GT(centre.blue(), centre.red() + 30);
    EXPECT_GT(luminance(centre), 80.0f);
}

TEST_F(SceneRendererTest, QualityColoursMatchTheColormap) {
    m_renderer.setScene(sceneOf(
        {makeGrid("poor", -2.0, -1.0, 2.0, 3, 0.2f), makeGrid("good", 0.0, -1.0, 2.0, 3, 0.9f)}));
    const Camera camera = topCamera({-2.2, -1.2, 0.0}, {2.2, 1.2, 0.0});
    DisplayOptions options = flatOptions();
    options.colorMode = ColorMode::Quality;
    const QImage image = draw(camera, options);
    EXPECT_TRUE(colorNear(image.pixelColor(pixelOf(camera, {-1.1, 0.1, 0.0})),
                          shellforge::qualityColor(0.2f)));
    EXPECT_TRUE(colorNear(image.pixelColor(pixelOf(camera, {1.1, 0.1, 0.0})),
                          shellforge::qualityColor(0.9f)));
    // And the colormap runs red -> yellow -> green/blue.
    const Rgb red = shellforge::qualityColor(0.0f), top = shellforge::qualityColor(1.0f);
    EXPECT_GT(red.r, 0.7f);
    EXPECT_LT(red.g, 0.2f);
    EXPECT_GT(top.b, top.r);
    const std::vector<shellforge::LegendTick> legend = shellforge::qualityLegend();
    ASSERT_GE(legend.size(), 2u);
    EXPECT_EQ(legend.front().value, 0.0f);
    EXPECT_EQ(legend.back().value, 1.0f);
}

// The analysis overlay: pressure colours from the diverging map over the colour mode, support
// symbols at their nodes, a water plane blended over what lies below it.
TEST_F(SceneRendererTest, AnalysisOverlayPressureSupportsAndWater) {
    const RenderScene scene = sceneOf({makeGrid("a", -3.0, -1.0, 2.0, 3), makeGrid("b", -1.0, -1.0, 2.0, 3),
                                       makeGrid("c", 1.0, -1.0, 2.0, 3)});
    m_renderer.setScene(scene);
    shellforge::AnalysisOverlay overlay;
    overlay.maxPressure = 2.0;
    overlay.pressures = {std::vector<float>(18, 1.0f), std::vector<float>(18, -0.5f), {}};
    overlay.supportPoints = {{-2.0, 0.5, 0.0}};
    overlay.waterPlanes = {{glm::dvec3(1.2, -0.8, 0.5), glm::dvec3(2.8, -0.8, 0.5), glm::dvec3(2.8, 0.8, 0.5),
                            glm::dvec3(1.2, 0.8, 0.5)}};
    m_renderer.setAnalysisOverlay(overlay);
    EXPECT_TRUE(m_renderer.hasPressure(0));
    EXPECT_FALSE(m_renderer.hasPressure(2));
    const Camera camera = topCamera({-3.2, -1.2, 0.0}, {3.2, 1.2, 0.0});
    DisplayOptions options = flatOptions();
    QImage image = draw(camera, options);
    EXPECT_TRUE(colorNear(image.pixelColor(pixelOf(camera, {-2.0, -0.4, 0.0})), shellforge::pressureColor(1.0f)));
    EXPECT_TRUE(colorNear(image.pixelColor(pixelOf(camera, {0.1, 0.1, 0.0})), shellforge::pressureColor(-0.5f)));
    EXPECT_TRUE(colorNear(image.pixelColor(pixelOf(camera, {2.0, 0.1, 0.0})),
                          mix(shellforge::surfaceColor(2), shellforge::kWaterColor, shellforge::kWaterOpacity)));
    // The symbol stands on its node: its body lies below it on screen.
    const QPoint node = pixelOf(camera, {-2.0, 0.5, 0.0});
    EXPECT_TRUE(colorNear(image.pixelColor(node + QPoint(0, 7)), shellforge::kSupportColor));
    // Hidden with the overlay: the colour mode's colours again.
    options.showAnalysis = false;
    image = draw(camera, options);
    EXPECT_TRUE(colorNear(image.pixelColor(pixelOf(camera, {-2.0, -0.4, 0.0})), shellforge::surfaceColor(0)));
    EXPECT_TRUE(colorNear(image.pixelColor(pixelOf(camera, {2.0, 0.1, 0.0})), shellforge::surfaceColor(2)));
    EXPECT_TRUE(colorNear(image.pixelColor(node + QPoint(0, 7)), shellforge::surfaceColor(0)));
}

TEST_F(SceneRendererTest, ColourByRegion) {
    m_renderer.setScene(sceneOf({makeGrid("a", -1.0, -1.0, 2.0, 4)}));
    const Camera camera = topCamera({-1.2, -1.2, 0.0}, {1.2, 1.2, 0.0});
    DisplayOptions options = flatOptions();
    options.colorMode = ColorMode::Region;
    const QImage image = draw(camera, options);
    EXPECT_TRUE(
        colorNear(image.pixelColor(pixelOf(camera, {-0.6, 0.1, 0.0})), shellforge::regionColor(0)));
    EXPECT_TRUE(
        colorNear(image.pixelColor(pixelOf(camera, {0.6, 0.1, 0.0})), shellforge::regionColor(1)));
}

// Each colour mode is its own program (mesh.frag); one frame mixes a frontal surface (metric
// deviations) with a structured one (none), and the pressure overlay over another mode.
TEST_F(SceneRendererTest, MetricLengthColoursAndPressureOverRegionColours) {
    RenderSurface frontal = makeGrid("a", -2.0, -1.0, 2.0, 3);
    frontal.faceMetricDeviations.assign(frontal.triangleCount(), 0.5f);
    m_renderer.setScene(sceneOf({frontal, makeGrid("b", 0.0, -1.0, 2.0, 3)}));
    const Camera camera = topCamera({-2.2, -1.2, 0.0}, {2.2, 1.2, 0.0});
    DisplayOptions options = flatOptions();
    const QPoint inA = pixelOf(camera, {-1.1, 0.1, 0.0}), inB = pixelOf(camera, {1.1, 0.1, 0.0});
    options.colorMode = ColorMode::MetricLength;
    QImage image = draw(camera, options);
    EXPECT_TRUE(colorNear(image.pixelColor(inA), shellforge::metricDeviationColor(0.5f)));
    EXPECT_TRUE(colorNear(image.pixelColor(inB), shellforge::kNoSizeFieldColor));

    shellforge::AnalysisOverlay overlay;
    overlay.maxPressure = 1.0;
    overlay.pressures = {{}, std::vector<float>(18, 1.0f)};
    m_renderer.setAnalysisOverlay(overlay);
    options.colorMode = ColorMode::Region;
    image = draw(camera, options);
    EXPECT_TRUE(colorNear(image.pixelColor(inA), shellforge::regionColor(0)));
    EXPECT_TRUE(colorNear(image.pixelColor(inB), shellforge::pressureColor(1.0f)));
}

TEST_F(SceneRendererTest, SelectedAndHoveredSurfacesAreTinted) {
    m_renderer.setScene(
        sceneOf({makeGrid("a", -2.0, -1.0, 2.0, 3), makeGrid("b", 0.0, -1.0, 2.0, 3)}));
    const Camera camera = topCamera({-2.2, -1.2, 0.0}, {2.2, 1.2, 0.0});
    DisplayOptions options = flatOptions();
    const QPoint inA = pixelOf(camera, {-1.1, 0.1, 0.0}), inB = pixelOf(camera, {1.1, 0.1, 0.0});
    QImage image = draw(camera, options);
    EXPECT_TRUE(colorNear(image.pixelColor(inA), shellforge::surfaceColor(0)));
    EXPECT_TRUE(colorNear(image.pixelColor(inB), shellforge::surfaceColor(1)));

    options.selectedSurface = 1;
    image = draw(camera, options);
    EXPECT_TRUE(colorNear(image.pixelColor(inA), shellforge::surfaceColor(0)));
    EXPECT_TRUE(colorNear(
        image.pixelColor(inB),
        mix(shellforge::surfaceColor(1), shellforge::kSelectTint, shellforge::kSelectAmount)));

    options.selectedSurface = -1;
    options.hoveredSurface = 0;
    image = draw(camera, options);
    EXPECT_TRUE(colorNear(
        image.pixelColor(inA),
        mix(shellforge::surfaceColor(0), shellforge::kHoverTint, shellforge::kHoverAmount)));
    EXPECT_TRUE(colorNear(image.pixelColor(inB), shellforge::surfaceColor(1)));

    // A selected region: only its faces are tinted.
    options.hoveredSurface = -1;
    options.selectedSurface = 0;
    options.selectedRegion = 1;
    image = draw(camera, options);
    EXPECT_TRUE(colorNear(image.pixelColor(pixelOf(camera, {-1.6, 0.1, 0.0})),
                          shellforge::surfaceColor(0)));
    EXPECT_TRUE(colorNear(
        image.pixelColor(pixelOf(camera, {-0.4, 0.1, 0.0})),
        mix(shellforge::surfaceColor(0), shellforge::kSelectTint, shellforge::kSelectAmount)));
}

TEST_F(SceneRendererTest, PickedSurfaceIsHighlighted) {
    // The ui's loop: pick under the cursor, then draw with that surface selected.
    m_renderer.setScene(
        sceneOf({makeGrid("a", -2.0, -1.0, 2.0, 3), makeGrid("b", 0.0, -1.0, 2.0, 3)}));
    const Camera camera = topCamera({-2.2, -1.2, 0.0}, {2.2, 1.2, 0.0});
    DisplayOptions options = flatOptions();
    const QPoint cursor = pixelOf(camera, {1.3, -0.2, 0.0});
    const QColor before = draw(camera, options).pixelColor(cursor);
    const auto hit = m_renderer.renderPick(camera, cursor.x(), cursor.y(), options);
    ASSERT_TRUE(hit.has_value());
    options.selectedSurface = hit->surface;
    const QColor after = draw(camera, options).pixelColor(cursor);
    EXPECT_TRUE(colorNear(before, shellforge::surfaceColor(1)));
    EXPECT_TRUE(colorNear(after, mix(shellforge::surfaceColor(1), shellforge::kSelectTint,
                                     shellforge::kSelectAmount)));
    EXPECT_GT(std::abs(after.red() - before.red()) + std::abs(after.blue() - before.blue()), 40);
}

TEST_F(SceneRendererTest, PickingReturnsSurfaceFaceAndPosition) {
    const RenderScene scene =
        sceneOf({makeGrid("a", -2.0, -1.0, 2.0, 3), makeGrid("b", 0.0, -1.0, 2.0, 3)});
    m_renderer.setScene(scene);
    for (ProjectionMode mode : {ProjectionMode::Orthographic, ProjectionMode::Perspective}) {
        Camera camera = topCamera({-2.2, -1.2, 0.0}, {2.2, 1.2, 0.0});
        camera.setProjectionMode(mode);
        camera.fit({-2.2, -1.2, 0.0}, {2.2, 1.2, 0.0});
        const DisplayOptions options;
        // Grid "b": 3 x 3 quads of size 2/3 from (0, -1). The point (1.5, -0.1) is in quad
        // (2, 1) at (0.25, 0.35) of its size: above the diagonal, in its second triangle
        // (a, c, d), so triangle 2 * (1 * 3 + 2) + 1 = 11.
        const glm::dvec3 target(1.5, -0.1, 0.0);
        const QPoint pixel = pixelOf(camera, target);
        const auto hit = m_renderer.renderPick(camera, pixel.x(), pixel.y(), options);
        ASSERT_TRUE(hit.has_value());
        EXPECT_EQ(hit->surface, 1);
        EXPECT_EQ(hit->triangle, 11);
        EXPECT_EQ(hit->face, 1011);
        EXPECT_EQ(hit->region, 1);
        EXPECT_NEAR(hit->world.z, 0.0, 1e-3);
        EXPECT_NEAR(hit->world.x, target.x, 0.03);
        EXPECT_NEAR(hit->world.y, target.y, 0.03);

        const QPoint left = pixelOf(camera, {-1.5, 0.7, 0.0});
        const auto hitA = m_renderer.renderPick(camera, left.x(), left.y(), options);
        ASSERT_TRUE(hitA.has_value());
        EXPECT_EQ(hitA->surface, 0);
        EXPECT_EQ(hitA->region, 0);

        EXPECT_FALSE(m_renderer.renderPick(camera, 1, 1, options).has_value());
        EXPECT_FALSE(m_renderer.renderPick(camera, -1, 5, options).has_value());
        EXPECT_FALSE(m_renderer.renderPick(camera, kSize, 5, options).has_value());
    }
}

TEST_F(SceneRendererTest, PickingFindsTheFrontSurface) {
    m_renderer.setScene(sceneOf({makeGrid("low", -1.0, -1.0, 2.0, 2, 1.0f, 0.0),
                                 makeGrid("high", -0.5, -0.5, 1.0, 2, 1.0f, 1.0)}));
    Camera camera = topCamera({-1.2, -1.2, 0.0}, {1.2, 1.2, 1.0});
    const auto hit = m_renderer.renderPick(camera, kSize / 2 + 3, kSize / 2 + 5, DisplayOptions{});
    ASSERT_TRUE(hit.has_value());
    EXPECT_EQ(hit->surface, 1);
    EXPECT_NEAR(hit->world.z, 1.0, 1e-3);
    // The frame on screen is unaffected by a pick in between.
    const QImage image = draw(camera, flatOptions());
    EXPECT_TRUE(
        colorNear(image.pixelColor(kSize / 2 + 3, kSize / 2 + 5), shellforge::surfaceColor(1)));
}

TEST_F(SceneRendererTest, ThickBoundaryAndTrimmingLines) {
    RenderSurface grid = makeGrid("a", -1.0, -1.0, 2.0, 4);
    // A trimming curve across the middle, y = 0.
    grid.trimming.positions = {-1.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 1.0f, 0.0f, 0.0f};
    grid.trimming.uvs = {0.0f, 0.5f, 0.5f, 0.5f, 1.0f, 0.5f};
    grid.trimming.vertexIds = {10, 12, 14};
    grid.trimming.starts = {0, 3};
    m_renderer.setScene(sceneOf({grid}));
    const Camera camera = topCamera({-1.5, -1.5, 0.0}, {1.5, 1.5, 0.0});
    DisplayOptions options = flatOptions();
    options.showBoundaries = true;
    options.showTrimming = true;
    options.curveWidthPx = 6.0f;
    const QImage image = draw(camera, options);
    // The left boundary x = -1 at y = 0.5, and 2 px either side of it: a 6 px line.
    const QPoint onBoundary = pixelOf(camera, {-1.0, 0.5, 0.0});
    for (int dx : {-2, 0, 2}) {
        EXPECT_TRUE(
            colorNear(image.pixelColor(onBoundary + QPoint(dx, 0)), shellforge::kBoundaryColor, 6))
            << "dx " << dx;
    }
    // Well inside the patch and well outside: the surface and the background.
    EXPECT_TRUE(
        colorNear(image.pixelColor(onBoundary + QPoint(10, 0)), shellforge::surfaceColor(0)));
    EXPECT_TRUE(colorNear(image.pixelColor(onBoundary + QPoint(-10, 0)),
                          backgroundAtRow(onBoundary.y(), kSize)));
    const QPoint onTrimming = pixelOf(camera, {0.3, 0.0, 0.0});
    EXPECT_TRUE(colorNear(image.pixelColor(onTrimming), shellforge::kTrimmingColor, 6));
    EXPECT_TRUE(
        colorNear(image.pixelColor(onTrimming + QPoint(0, 1)), shellforge::kTrimmingColor, 6));

    // Blended fringes leave the framebuffer opaque (a compositing toolkit would otherwise
    // show the window behind through them).
    const QImage withAlpha = g_context->grabWithAlpha();
    int translucent = 0;
    for (int y = 0; y < withAlpha.height(); ++y) {
        for (int x = 0; x < withAlpha.width(); ++x) {
            if (qAlpha(withAlpha.pixel(x, y)) != 255) ++translucent;
        }
    }
    EXPECT_EQ(translucent, 0);

    options.showTrimming = false;
    EXPECT_TRUE(
        colorNear(draw(camera, options).pixelColor(onTrimming), shellforge::surfaceColor(0)));
}

TEST_F(SceneRendererTest, MeshEdgesOverlayWithoutCoveringTheFaces) {
    m_renderer.setScene(sceneOf({makeGrid("a", -1.0, -1.0, 2.0, 8)}));
    const Camera camera = topCamera({-1.0, -1.0, 0.0}, {1.0, 1.0, 0.0});
    DisplayOptions options = flatOptions();
    options.meshEdges = true;
    const QImage image = draw(camera, options);
    const QPoint lo = pixelOf(camera, {-0.95, 0.95, 0.0}), hi = pixelOf(camera, {0.95, -0.95, 0.0});
    const float faceLuminance =
        luminance(QColor::fromRgbF(shellforge::surfaceColor(0).r, shellforge::surfaceColor(0).g,
                                   shellforge::surfaceColor(0).b));
    int dark = 0, total = 0;
    for (int y = lo.y(); y <= hi.y(); ++y) {
        for (int x = lo.x(); x <= hi.x(); ++x) {
            ++total;
            if (luminance(image.pixelColor(x, y)) < 0.75f * faceLuminance) ++dark;
        }
    }
    const double fraction = double(dark) / total;
    EXPECT_GT(fraction, 0.04) << dark << " of " << total;
    EXPECT_LT(fraction, 0.4) << dark << " of " << total;
    // On a vertical grid line (x = 0.25) dark, at the centroid of a triangle the face colour.
    EXPECT_LT(luminance(image.pixelColor(pixelOf(camera, {0.25, 0.4, 0.0}))),
              0.75f * faceLuminance);
    // Quad (4, 4) has its corner at the origin; its first triangle is (0,0), (q,0), (q,q).
    const double q = 0.25;
    const glm::dvec3 centroid(2.0 * q / 3.0, q / 3.0, 0.0);
    EXPECT_TRUE(
        colorNear(image.pixelColor(pixelOf(camera, centroid)), shellforge::surfaceColor(0)));

    // A mesh too dense for the pixels: the edges fade instead of turning the patch dark.
    m_renderer.setScene(sceneOf({makeGrid("dense", -1.0, -1.0, 2.0, 300)}));
    const QImage dense = draw(camera, options);
    dark = 0;
    for (int y = lo.y(); y <= hi.y(); ++y) {
        for (int x = lo.x(); x <= hi.x(); ++x) {
            if (luminance(dense.pixelColor(x, y)) < 0.75f * faceLuminance) ++dark;
        }
    }
    EXPECT_LT(double(dark) / total, 0.02);
}

TEST_F(SceneRendererTest, WireframeOnlyShowsEdgesAndTheBackground) {
    m_renderer.setScene(sceneOf({makeGrid("a", -1.0, -1.0, 2.0, 4)}));
    const Camera camera = topCamera({-1.2, -1.2, 0.0}, {1.2, 1.2, 0.0});
    DisplayOptions options = flatOptions();
    options.shaded = false;
    options.edgeWidthPx = 2.0f;
    const QImage image = draw(camera, options);
    // Centroid of the first triangle of quad (1, 1): see-through.
    const double q = 0.5;
    const glm::dvec3 centroid(-1.0 + q + 2.0 * q / 3.0, -1.0 + q + q / 3.0, 0.0);
    const QPoint inside = pixelOf(camera, centroid);
    EXPECT_TRUE(colorNear(image.pixelColor(inside), backgroundAtRow(inside.y(), kSize)));
    // On the grid line x = 0: the surface colour.
    EXPECT_TRUE(colorNear(image.pixelColor(pixelOf(camera, {0.0, 0.3, 0.0}) + QPoint(0, 0)),
                          shellforge::surfaceColor(0), 40));
}

TEST_F(SceneRendererTest, BackFacesHaveTheirOwnTint) {
    m_renderer.setScene(sceneOf({makeGrid("a", -1.0, -1.0, 2.0, 2)}));
    Camera camera = topCamera({-1.2, -1.2, 0.0}, {1.2, 1.2, 0.0});
    camera.setStandardView(StandardView::Bottom);
    const QImage image = draw(camera, flatOptions());
    EXPECT_TRUE(colorNear(
        image.pixelColor(kSize / 2 + 5, kSize / 2 + 9),
        mix(shellforge::surfaceColor(0), shellforge::kBackFaceTint, shellforge::kBackFaceAmount)));
}

TEST_F(SceneRendererTest, ParameterSpaceViewOfACylinder) {
    const shellforge::Evaluation evaluation =
        shellforge::evaluateModel(shellforge::parseModel(R"({
      "shellforge": 1,
      "surfaces": {
        "tube": {"type": "cylinder", "center": [0, 0, 0], "axis": [0, 0, 1], "radius": 1,
                 "height": 3, "segments": [16, 6]}
      }
    })",
                                                         "tube.json"));
    const RenderScene scene = shellforge::buildRenderScene(evaluation);
    m_renderer.setScene(scene);
    Camera camera;
    camera.setViewport(kSize, kSize);
    camera.fit2D(scene.surfaces[0].uvMin, scene.surfaces[0].uvMax);
    DisplayOptions options;
    options.viewMode = shellforge::ViewMode::ParameterSpace;
    options.parameterSurface = 0;
    const QImage image = draw(camera, options);
    EXPECT_TRUE(colorNear(image.pixelColor(0, 0), backgroundAtRow(0, kSize)));
    // Inside the unit square, off the grid lines (1/16 x 1/6 cells): the flat surface colour.
    const QPoint inside = pixelOf(camera, {0.5 + 1.0 / 32.0, 0.5 + 1.0 / 24.0, 0.0});
    EXPECT_TRUE(colorNear(image.pixelColor(inside), shellforge::surfaceColor(0), 6));
    // The u = 0 side is the seam (no boundary line), the v = 0 side is a boundary: dark.
    const QPoint bottom = pixelOf(camera, {0.5, 0.0, 0.0});
    EXPECT_LT(luminance(image.pixelColor(bottom)), 40.0f);
    // Picking in the parameter view gives (u, v, 0) and the face under it.
    const auto hit = m_renderer.renderPick(camera, inside.x(), inside.y(), options);
    ASSERT_TRUE(hit.has_value());
    EXPECT_EQ(hit->surface, 0);
    EXPECT_NEAR(hit->world.x, 0.5 + 1.0 / 32.0, 0.02);
    EXPECT_NEAR(hit->world.y, 0.5 + 1.0 / 24.0, 0.02);
    // An invalid parameter surface draws the background only.
    options.parameterSurface = 5;
    EXPECT_TRUE(
        colorNear(draw(camera, options).pixelColor(inside), backgroundAtRow(inside.y(), kSize)));
}

TEST_F(SceneRendererTest, FramesUploadNothingAndEditsUpdateInPlace) {
    RenderSurface grid = makeGrid("a", -1.0, -1.0, 2.0, 4);
    m_renderer.setScene(sceneOf({grid}));
    const Camera camera = topCamera({-2.0, -2.0, 0.0}, {2.0, 2.0, 0.0});
    const auto uploads = m_renderer.stats().bufferUploads;
    const auto subUploads = m_renderer.stats().bufferSubUploads;
    for (int i = 0; i < 3; ++i) draw(camera, DisplayOptions{});
    EXPECT_EQ(m_renderer.stats().bufferUploads, uploads);
    EXPECT_EQ(m_renderer.stats().bufferSubUploads, subUploads);
    EXPECT_EQ(m_renderer.stats().trianglesLastFrame, grid.triangleCount());

    // Move the patch right by 1.5: same counts, so in place.
    const QPoint probe = pixelOf(camera, {1.5, 0.3, 0.0});
    EXPECT_TRUE(colorNear(draw(camera, flatOptions()).pixelColor(probe),
                          backgroundAtRow(probe.y(), kSize)));
    std::vector<float> moved = grid.positions;
    for (std::size_t i = 0; i < moved.size(); i += 3) moved[i] += 1.5f;
    ASSERT_TRUE(m_renderer.updateSurfacePositions(0, moved, grid.normals));
    EXPECT_EQ(m_renderer.stats().bufferUploads, uploads);
    EXPECT_EQ(m_renderer.stats().bufferSubUploads, subUploads + 2);
    EXPECT_TRUE(
        colorNear(draw(camera, flatOptions()).pixelColor(probe), shellforge::surfaceColor(0)));

    // Too few vertices for the triangles: refused, nothing changed.
    EXPECT_FALSE(m_renderer.updateSurfacePositions(0, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 1.0f}));
    EXPECT_FALSE(m_renderer.updateSurfacePositions(3, moved, grid.normals));
    EXPECT_FALSE(m_renderer.updateSurfacePositions(0, moved, {}));

    // A new topology through updateSurface: only that surface's changed buffers reallocate.
    ASSERT_TRUE(m_renderer.updateSurface(0, makeGrid("a", -1.0, -1.0, 2.0, 6)));
    EXPECT_GT(m_renderer.stats().bufferUploads, uploads);
    draw(camera, DisplayOptions{});
    EXPECT_EQ(m_renderer.stats().trianglesLastFrame, 72u);
    EXPECT_FALSE(m_renderer.updateSurface(1, grid));
}

TEST_F(SceneRendererTest, HandlesAreDrawnOnTop) {
    m_renderer.setScene(sceneOf({makeGrid("a", -1.0, -1.0, 2.0, 2, 1.0f, 0.5)}));
    const Camera camera = topCamera({-1.2, -1.2, 0.0}, {1.2, 1.2, 0.5});
    DisplayOptions options = flatOptions();
    // One handle under the patch (z = 0 < 0.5): still visible; one active.
    options.handles = {{0.0, 0.0, 0.0}, {0.6, 0.6, 0.5}};
    options.handleSizePx = 10.0f;
    options.activeHandle = 1;
    const QImage image = draw(camera, options);
    EXPECT_TRUE(
        colorNear(image.pixelColor(pixelOf(camera, {0.0, 0.0, 0.0})), shellforge::kHandleColor));
    EXPECT_TRUE(colorNear(image.pixelColor(pixelOf(camera, {0.6, 0.6, 0.5})),
                          shellforge::kHandleActiveColor));
    EXPECT_TRUE(colorNear(image.pixelColor(pixelOf(camera, {0.0, 0.0, 0.0}) + QPoint(12, 0)),
                          shellforge::surfaceColor(0)));
    const glm::dvec2 cursor = camera.project({0.6, 0.6, 0.5}).pixel + glm::dvec2(3.0, 3.0);
    EXPECT_EQ(shellforge::nearestHandle(camera, cursor, options.handles, 8.0), 1);
}

TEST_F(SceneRendererTest, ShaderErrorsCarryTheStageAndTheLog) {
    std::string error;
    const unsigned program = shellforge::gl::linkProgram(
        "broken", {"broken.vert", "#version 330 core\nvoid main() { gl_Position = vec4(0.0); }\n"},
        {"broken.geom", "#version 330 core\nlayout(points) in;\nvoid main() { nope(); }\n"},
        {"broken.frag", "#version 330 core\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n"},
        &error);
    EXPECT_EQ(program, 0u);
    EXPECT_NE(error.find("broken.geom failed to compile"), std::string::npos) << error;
    EXPECT_GT(error.size(), std::string("broken.geom failed to compile:\n").size() + 5) << error;
    // Both stages compile, but the fragment shader has no main(): a link error.
    error.clear();
    EXPECT_EQ(
        shellforge::gl::linkProgram(
            "unlinked", {"a.vert", "#version 330 core\nvoid main() { gl_Position = vec4(0.0); }\n"},
            {}, {"a.frag", "#version 330 core\nout vec4 c;\nvoid helper() { c = vec4(1.0); }\n"},
            &error),
        0u);
    EXPECT_NE(error.find("program unlinked failed to link"), std::string::npos) << error;
    // The renderer still works after a second initialize (the toolkit recreating the context).
    std::string initError;
    EXPECT_TRUE(m_renderer.initialize(&initError)) << initError;
    EXPECT_FALSE(m_renderer.glVersion().empty());
    EXPECT_GT(m_renderer.maxFacesPerSurface(), 65535);
}

TEST_F(SceneRendererTest, PlatformExampleInIsoView) {
    const shellforge::Evaluation evaluation = shellforge::evaluateModel(
        shellforge::readModelFile(SHELLFORGE_SOURCE_DIR "/resources/examples/platform.json"));
    const RenderScene scene = shellforge::buildRenderScene(evaluation);
    m_renderer.setScene(scene);
    Camera camera;
    camera.setViewport(1024, 768);
    camera.setStandardView(StandardView::Iso);
    camera.fit(scene.boxMin, scene.boxMax);
    DisplayOptions options;
    const QImage image = draw(camera, options);
    // Kept for the README and for looking at: the build's tests/render/platform_iso.png.
    image.save("platform_iso.png");
    int covered = 0;
    for (int y = 0; y < image.height(); y += 4) {
        for (int x = 0; x < image.width(); x += 4) {
            if (!colorNear(image.pixelColor(x, y), backgroundAtRow(y, image.height()), 8)) {
                ++covered;
            }
        }
    }
    const double fraction = double(covered) / ((image.width() / 4) * (image.height() / 4));
    EXPECT_GT(fraction, 0.15);
    EXPECT_LT(fraction, 0.9);
    // Picking the middle of the view hits a surface, and its face is one the mesh has.
    const auto hit = m_renderer.renderPick(camera, 512, 384, options);
    ASSERT_TRUE(hit.has_value());
    ASSERT_GE(hit->surface, 0);
    ASSERT_LT(hit->surface, int(evaluation.surfaces.size()));
    EXPECT_LT(std::size_t(hit->face),
              evaluation.surfaces[std::size_t(hit->surface)].mesh.mesh().n_faces());

    // From below and behind: undersides and the inside of the column show the back tint.
    Camera below = camera;
    below.orbit(300.0, -330.0);
    draw(below, options).save("platform_below.png");
    options.colorMode = ColorMode::Quality;
    draw(camera, options).save("platform_iso_quality.png");
    options.colorMode = ColorMode::Surface;
    options.shaded = false;
    draw(camera, options).save("platform_iso_wireframe.png");
}

int main(int argc, char** argv) {
    ::testing::InitGoogleTest(&argc, argv);
    shellforge::test::GlTestContext context;
    std::string error;
    if (!context.create(&error)) {
        std::fprintf(stderr, "no GL context: %s\n", error.c_str());
        return 1;
    }
    g_context = &context;
    return RUN_ALL_TESTS();
}
