#version 330 core
uniform vec3 uColor;

in vec3 gBarycentric;

out vec4 fragColor;

void main() {
    // A thin dark rim keeps the symbol readable on any surface colour.
    float rim = min(gBarycentric.x, min(gBarycentric.y, gBarycentric.z));
    fragColor = vec4(rim < 0.12 ? vec3(0.03) : uColor, 1.0);
}
