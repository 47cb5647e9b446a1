#version 330 core
// Each point becomes a triangle of uSize pixels standing on it (apex at the node), the usual
// drawing of a support.
layout(points) in;
layout(triangle_strip, max_vertices = 3) out;

uniform vec2 uViewport;
uniform float uSize;  // pixels

out vec3 gBarycentric;  // for the dark outline

void main() {
    vec4 clip = gl_in[0].gl_Position;
    if (clip.w <= 0.0) {
        return;
    }
    vec2 toClip = 2.0 / uViewport * clip.w;
    vec2 corners[3] = vec2[3](vec2(0.0, 0.0), vec2(-0.6, -1.0), vec2(0.6, -1.0));
    for (int i = 0; i < 3; ++i) {
        gl_Position = clip + vec4(corners[i] * uSize * toClip, 0.0, 0.0);
        gBarycentric = vec3(0.0);
        gBarycentric[i] = 1.0;
        EmitVertex();
    }
    EndPrimitive();
}
