#version 330 core
// Support symbols at held nodes. The nodes lie on the surfaces, so they are pulled a little
// towards the eye (as the curves are) to win the depth test against the faces around them,
// while the far side of the model still hides them.
layout(location = 0) in vec3 aPosition;

uniform mat4 uView;
uniform mat4 uProjection;
uniform bool uPerspective;
uniform float uDepthPull;  // perspective: fraction of the depth; orthographic: view units

void main() {
    vec4 viewPosition = uView * vec4(aPosition, 1.0);
    if (uPerspective) {
        viewPosition.xyz *= 1.0 - uDepthPull;
    } else {
        viewPosition.z += uDepthPull;
    }
    gl_Position = uProjection * viewPosition;
}
