#pragma once
// Colours the viewport uses, on the CPU side too: the shaders get the very same tables as
// uniforms, so a test (or the ui's legend and model tree) can predict what reaches the screen.
#include <vector>

namespace shellforge {

// Linear RGB in [0,1].
struct Rgb {
    float r = 0.0f;
    float g = 0.0f;
    float b = 0.0f;
};

// Colour of surface number `index` (model order) in "colour by surface": a fixed palette of
// well separated, mid-saturated hues, repeating after paletteSize() entries.
Rgb surfaceColor(int index);
// Colour of region id `region` in "colour by region" (same palette, shifted so region 0 of a
// surface does not look like surface 0).
Rgb regionColor(int region);
int paletteSize();

// The quality colormap for the Lau-Lo alpha in [0,1] (clamped): red at 0 (degenerate),
// through orange and yellow, to green and blue at 1 (equilateral). Piecewise linear between the
// stops of qualityLegend(); the fragment shader interpolates the same stops.
Rgb qualityColor(float alpha);

struct LegendTick {
    float value = 0.0f;  // alpha at this tick
    Rgb color;           // qualityColor(value)
};
// The colormap's stops, lowest first, first at 0 and last at 1: draw a legend as a gradient
// through them (linear interpolation between consecutive ticks is exact) and label each.
std::vector<LegendTick> qualityLegend();

// The metric edge-length map of frontal surfaces, for d = the worst |log2 l| of a face's edges
// (l the metric length, 1 wanted; mesh/metric_edge_deviation.h): qualityColor(1 - d) with d
// clamped to [0, 1], so blue where the edges have the size the field asks for and red where
// they are a factor 2 (or more) too long or too short. Faces without a size field (structured
// or faceted surfaces) get kNoSizeFieldColor.
Rgb metricDeviationColor(float deviation);
inline constexpr Rgb kNoSizeFieldColor{0.62f, 0.62f, 0.62f};
// The map's stops as deviations d, lowest first (0 at the top of a legend, 1 at the bottom):
// value is d and color metricDeviationColor(d).
std::vector<LegendTick> metricDeviationLegend();

// The diverging map of the pressure overlay for t = pressure / max |pressure| in [-1, 1]
// (clamped): kPressureNegative at -1, kPressureZero at 0, kPressurePositive at 1, linear in
// between; the fragment shader mixes the same three colours. Positive pushes along S_u x S_v.
inline constexpr Rgb kPressureNegative{0.17f, 0.35f, 0.80f};
inline constexpr Rgb kPressureZero{0.93f, 0.93f, 0.90f};
inline constexpr Rgb kPressurePositive{0.80f, 0.14f, 0.12f};
Rgb pressureColor(float t);

// Tints mixed over the base colour (mix(base, tint, amount)): hovered and selected surfaces or
// regions, and the back side of faces so inside and outside of a shell differ at a glance.
inline constexpr Rgb kHoverTint{0.55f, 0.85f, 1.00f};
inline constexpr float kHoverAmount = 0.35f;
inline constexpr Rgb kSelectTint{1.00f, 0.62f, 0.10f};
inline constexpr float kSelectAmount = 0.55f;
inline constexpr Rgb kBackFaceTint{0.62f, 0.42f, 0.36f};
inline constexpr float kBackFaceAmount = 0.55f;

// Overlay colours.
inline constexpr Rgb kMeshEdgeColor{0.06f, 0.07f, 0.09f};
inline constexpr Rgb kBoundaryColor{0.05f, 0.05f, 0.06f};
inline constexpr Rgb kTrimmingColor{0.95f, 0.20f, 0.55f};
inline constexpr Rgb kHandleColor{1.00f, 1.00f, 1.00f};
inline constexpr Rgb kHandleActiveColor{1.00f, 0.80f, 0.10f};
inline constexpr Rgb kSupportColor{0.10f, 0.75f, 0.20f};  // support symbols at held nodes
inline constexpr Rgb kWaterColor{0.20f, 0.50f, 0.85f};
inline constexpr float kWaterOpacity = 0.30f;

}  // namespace shellforge
