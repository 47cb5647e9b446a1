#include "colors.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace shellforge {

namespace {

// Hues spread around the wheel at similar lightness, kept away from the tints (orange
// selection, light blue hover) as far as twelve colours allow, and not too saturated so that
// shading still reads on them.
constexpr std::array<Rgb, 12> kPalette{{
    {0.36f, 0.57f, 0.80f},  // steel blue
    {0.87f, 0.52f, 0.30f},  // terracotta
    {0.44f, 0.71f, 0.44f},  // green
    {0.78f, 0.38f, 0.42f},  // brick red
    {0.60f, 0.50f, 0.78f},  // lavender
    {0.78f, 0.72f, 0.40f},  // ochre
    {0.38f, 0.72f, 0.74f},  // teal
    {0.84f, 0.56f, 0.72f},  // pink
    {0.58f, 0.62f, 0.66f},  // slate
    {0.62f, 0.48f, 0.36f},  // brown
    {0.62f, 0.76f, 0.38f},  // lime
    {0.46f, 0.46f, 0.74f},  // indigo
}};

// Regions start three entries further so that a one-region surface shown by region does not
// take surface 0's colour.
constexpr int kRegionPaletteOffset = 3;

constexpr std::array<LegendTick, 5> kQualityStops{{
    {0.00f, {0.80f, 0.08f, 0.08f}},  // red: degenerate
    {0.25f, {0.95f, 0.48f, 0.10f}},  // orange
    {0.50f, {0.97f, 0.86f, 0.16f}},  // yellow
    {0.75f, {0.30f, 0.74f, 0.30f}},  // green
    {1.00f, {0.16f, 0.45f, 0.86f}},  // blue: equilateral
}};

int wrap(int index, int size) {
    const int r = index % size;
    return r < 0 ? r + size : r;
}

}  // namespace

int paletteSize() { return int(kPalette.size()); }

Rgb surfaceColor(int index) { return kPalette[std::size_t(wrap(index, paletteSize()))]; }

Rgb regionColor(int region) {
    return kPalette[std::size_t(wrap(region + kRegionPaletteOffset, paletteSize()))];
}

Rgb qualityColor(float alpha) {
    // NaN (an alpha never computed) shows as the worst colour rather than as garbage.
    const float a = std::isnan(alpha) ? 0.0f : std::clamp(alpha, 0.0f, 1.0f);
    for (std::size_t i = 1; i < kQualityStops.size(); ++i) {
        const LegendTick& lo = kQualityStops[i - 1];
        const LegendTick& hi = kQualityStops[i];
        if (a <= hi.value) {
            const float t = (a - lo.value) / (hi.value - lo.value);
            return {lo.color.r + (hi.color.r - lo.color.r) * t,
                    lo.color.g + (hi.color.g - lo.color.g) * t,
                    lo.color.b + (hi.color.b - lo.color.b) * t};
        }
    }
    return kQualityStops.back().color;
}

Rgb pressureColor(float t) {
    const float a = std::isnan(t) ? 0.0f : std::clamp(t, -1.0f, 1.0f);
    const Rgb& end = a < 0.0f ? kPressureNegative : kPressurePositive;
    const float w = std::abs(a);
    return {kPressureZero.r + (end.r - kPressureZero.r) * w, kPressureZero.g + (end.g - kPressureZero.g) * w,
            kPressureZero.b + (end.b - kPressureZero.b) * w};
}

std::vector<LegendTick> qualityLegend() {
    return std::vector<LegendTick>(kQualityStops.begin(), kQualityStops.end());
}

Rgb metricDeviationColor(float deviation) {
    // NaN or infinite (a degenerate edge): the worst colour.
    const float d = std::isfinite(deviation) ? std::clamp(deviation, 0.0f, 1.0f) : 1.0f;
    return qualityColor(1.0f - d);
}

std::vector<LegendTick> metricDeviationLegend() {
    std::vector<LegendTick> ticks;
    for (auto it = kQualityStops.rbegin(); it != kQualityStops.rend(); ++it)
        ticks.push_back({1.0f - it->value, it->color});
    return ticks;
}

}  // namespace shellforge
