#version 330 core
// Colour of a surface fragment: the colour mode's base colour, highlight tints, the back-face
// tint, a headlight, and the mesh-edge overlay. The colour tables come from colors.cpp as
// uniforms, so the CPU side predicts exactly what is drawn (see qualityColor()).
//
// The colour mode and the pressure overlay are compile-time choices (the renderer links one
// program per combination, defining COLOR_MODE and PRESSURE after the #version line): Mesa's
// llvmpipe runs both sides of a branch on a uniform, so a mode left as a uniform branch costs
// every fragment the work of all modes.
#ifndef COLOR_MODE
#define COLOR_MODE 0  // 0 surface, 1 region, 2 quality, 3 metric edge length
#endif
#ifndef PRESSURE
#define PRESSURE 0
#endif
const int kPaletteSize = 12;
const int kQualityStops = 5;

uniform vec3 uSurfaceColor;
uniform bool uHasFaceData;
// Per triangle (gl_PrimitiveID): region id, alpha, metric deviation in [0,1] (-1: none).
uniform samplerBuffer uFaceData;
uniform vec3 uNoSizeFieldColor;
uniform vec3 uRegionPalette[kPaletteSize];
uniform vec3 uQualityColors[kQualityStops];
uniform float uQualityValues[kQualityStops];
// The analysis overlay: per triangle the pressure / max |pressure| (0: none), drawn over the
// colour mode with the diverging map of colors.h (negative, zero, positive).
uniform samplerBuffer uPressure;
uniform vec3 uPressureColors[3];

uniform bool uHovered;
uniform bool uSelected;
uniform int uSelectedRegion;  // -1: the whole surface
uniform vec3 uHoverTint;
uniform float uHoverAmount;
uniform vec3 uSelectTint;
uniform float uSelectAmount;
uniform vec3 uBackTint;
uniform float uBackAmount;

uniform bool uLighting;
uniform bool uPerspective;
uniform bool uShaded;  // false: wireframe only
uniform bool uEdges;
uniform float uEdgeHalfWidth;  // pixels
uniform vec3 uEdgeColor;

in vec3 gViewPosition;
in vec3 gViewNormal;
noperspective in vec3 gEdgeDistance;
flat in float gEdgeVisibility;

out vec4 fragColor;

vec3 qualityColor(float alpha) {
    float a = clamp(alpha, 0.0, 1.0);
    for (int i = 1; i < kQualityStops; ++i) {
        if (a <= uQualityValues[i]) {
            float t = (a - uQualityValues[i - 1]) / (uQualityValues[i] - uQualityValues[i - 1]);
            return mix(uQualityColors[i - 1], uQualityColors[i], t);
        }
    }
    return uQualityColors[kQualityStops - 1];
}

void main() {
    int region = -1;
    float alpha = 1.0;
    float deviation = -1.0;
    if (uHasFaceData) {
        vec3 face = texelFetch(uFaceData, gl_PrimitiveID).xyz;
        region = int(face.x + 0.5 * sign(face.x));
        alpha = face.y;
        deviation = face.z;
    }

    vec3 base = uSurfaceColor;
#if COLOR_MODE == 1
    if (uHasFaceData) {
        int index = region % kPaletteSize;
        base = uRegionPalette[index < 0 ? index + kPaletteSize : index];
    }
#elif COLOR_MODE == 2
    if (uHasFaceData) {
        base = qualityColor(alpha);
    }
#elif COLOR_MODE == 3
    if (uHasFaceData) {
        base = deviation < 0.0 ? uNoSizeFieldColor : qualityColor(1.0 - deviation);
    }
#endif
#if PRESSURE
    float p = clamp(texelFetch(uPressure, gl_PrimitiveID).x, -1.0, 1.0);
    if (p != 0.0) {
        base = mix(uPressureColors[1], p < 0.0 ? uPressureColors[0] : uPressureColors[2], abs(p));
    }
#endif
    if (uSelected && (uSelectedRegion < 0 || uSelectedRegion == region)) {
        base = mix(base, uSelectTint, uSelectAmount);
    }
    if (uHovered) {
        base = mix(base, uHoverTint, uHoverAmount);
    }
    if (!gl_FrontFacing) {
        base = mix(base, uBackTint, uBackAmount);
    }

    vec3 color = base;
    if (uLighting) {
        vec3 n = normalize(gViewNormal);
        n = gl_FrontFacing ? n : -n;
        vec3 v = uPerspective ? normalize(-gViewPosition) : vec3(0.0, 0.0, 1.0);
        // A headlight slightly above and left of the eye: faces square to the view are bright,
        // and curvature still reads because the highlight is off-centre.
        vec3 l = normalize(v + vec3(-0.25, 0.35, 0.0));
        float diffuse = max(dot(n, l), 0.0);
        vec3 h = normalize(l + v);
        float specular = pow(max(dot(n, h), 0.0), 60.0) * (gl_FrontFacing ? 0.28 : 0.08);
        // Ambient from a dim sky: faces turned up (in view space) get a little more.
        float ambient = 0.2 + 0.06 * n.y;
        color = base * (ambient + 0.8 * diffuse) + vec3(specular);
    }

    float d = min(gEdgeDistance.x, min(gEdgeDistance.y, gEdgeDistance.z));
    float edge = 1.0 - smoothstep(uEdgeHalfWidth - 0.5, uEdgeHalfWidth + 0.5, d);
    if (!uShaded) {
        // Wireframe: only the edges, in the base colour, blended for a smooth line.
        if (edge < 0.02) {
            discard;
        }
        fragColor = vec4(color, edge);
        return;
    }
    if (uEdges) {
        // Not opaque: the edges should read as a texture on the face, not hide its colour.
        color = mix(color, uEdgeColor, edge * gEdgeVisibility * 0.6);
    }
    fragColor = vec4(color, 1.0);
}
