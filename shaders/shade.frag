// shade.frag — the colour of one pixel by the object's shading mode (specialized like
// shade.vert). Mirror of the CPU's tile stage: flat takes the face colour, Gouraud the
// interpolated vertex colours, Phong renormalizes the interpolated normal and lights the pixel.

#if SL_SHADING == 2
in vec3 vP;
in vec3 vN;
#elif SL_SHADING == 1
in vec3 vFront;
#if SL_TWO_SIDED
in vec3 vBack;
#endif
#else
flat in vec3 vFlatFront;
#if SL_TWO_SIDED
flat in vec3 vFlatBack;
#endif
#endif

uniform vec3 uEye;
uniform vec3 uBackward;

out vec4 fragColor;

void main() {
#if SL_TWO_SIDED
    bool back = !gl_FrontFacing;  // GL two-sided: the back colour on back faces
#else
    bool back = false;
#endif
#if SL_SHADING == 0
#if SL_TWO_SIDED
    vec3 c = back ? vFlatBack : vFlatFront;
#else
    vec3 c = vFlatFront;
#endif
#elif SL_SHADING == 1
#if SL_TWO_SIDED
    vec3 c = back ? vBack : vFront;
#else
    vec3 c = vFront;
#endif
#else
#ifdef SL_SHADOWS
    vec3 face = cross(dFdx(vP), dFdy(vP));
    float faceLen2 = dot(face, face);
    slFaceNormal = faceLen2 > 0.0 ? face * inversesqrt(faceLen2) : vec3(0.0);
#endif
    // v/|v|, and 0 for a zero normal (0·(1/√FLT_MIN) = 0) without a select.
    vec3 N = vN * inversesqrt(max(dot(vN, vN), kFloatMin));
    if (back) N = -N;
#if SL_LOCAL_VIEWER
    vec3 V = normalize(uEye - vP);
#else
    vec3 V = uBackward;
#endif
    vec3 c = shadeAll(vP, N, V);
#endif
#if SL_SRGB
    c = saturate(c);
    c = vec3(encodeSrgb(c.r), encodeSrgb(c.g), encodeSrgb(c.b));
#endif
    // Linear output goes to a fixed-point (RGBA8) buffer: the conversion to normalized fixed
    // point clamps to [0, 1] first, which is the CPU's saturate.
    fragColor = vec4(c, 1.0);
}
