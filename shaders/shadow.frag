// shadow.frag — what a shadow map stores: the distance from a point or spot light, or the depth
// along a directional light's direction from the scene's centre (lighting.glsl reads it back).

in vec3 vWorld;

uniform vec3 uShadowOrigin;  // the light's position, or the scene's centre
uniform vec3 uShadowAxis;    // directional: the light's direction; zero for a point or spot light
uniform int uShadowDirectional;

out vec4 fragColor;

void main() {
    vec3 d = vWorld - uShadowOrigin;
    fragColor = vec4(uShadowDirectional != 0 ? dot(uShadowAxis, d) : length(d), 0.0, 0.0, 1.0);
}
