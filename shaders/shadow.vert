// shadow.vert — a shadow map's pass (src/gl/shadow_maps.cpp): object-space positions to the
// light's view of one cube face (or the directional light's orthographic view).

in vec3 aPosition;

uniform mat4 uModelMatrix;
uniform mat4 uShadowClip;  // world → the face's clip space

out vec3 vWorld;

void main() {
    vec4 w = uModelMatrix * vec4(aPosition, 1.0);
    vWorld = w.xyz;
    gl_Position = uShadowClip * w;
}
