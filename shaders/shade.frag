// shade.frag — the colour of one pixel by the object's shading mode. Mirror of shadePixel in
// src/render/render.cpp: flat takes the face colour, Gouraud the interpolated vertex colours,
// Phong renormalizes the interpolated normal and evaluates shadePoint.

in vec3 vP;
in vec3 vN;
in vec3 vFront;
in vec3 vBack;
flat in vec3 vFlatFront;
flat in vec3 vFlatBack;

uniform vec3 uEye;
uniform vec3 uBackward;
uniform bool uLocalViewer;
uniform vec3 uAmbient;
uniform Material uMaterial;
uniform int uModel;
uniform int uDistribution;
uniform int uGeometry;
uniform int uShading;
uniform bool uTwoSided;
uniform bool uSrgb;

out vec4 fragColor;

void main() {
    bool back = uTwoSided && !gl_FrontFacing;  // GL two-sided: back colour on back faces
    vec3 c;
    if (uShading == 0) {
        c = back ? vFlatBack : vFlatFront;
    } else if (uShading == 1) {
        c = back ? vBack : vFront;
    } else {
        float len = length(vN);
        vec3 N = len > 0.0 ? vN / len : vec3(0.0);
        if (back) N = -N;
        vec3 V = uLocalViewer ? normalize(uEye - vP) : uBackward;
        c = shadePoint(vP, N, V, uMaterial, uModel, uDistribution, uGeometry, uAmbient);
    }
    c = saturate(c);
    if (uSrgb) c = vec3(encodeSrgb(c.r), encodeSrgb(c.g), encodeSrgb(c.b));
    fragColor = vec4(c, 1.0);
}
