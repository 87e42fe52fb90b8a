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
    float len = length(vN);
    vec3 N = len > 0.0 ? vN * (1.0 / len) : vec3(0.0);
    if (back) N = -N;
#if SL_LOCAL_VIEWER
    vec3 V = normalize(uEye - vP);
#else
    vec3 V = uBackward;
#endif
    vec3 c = shadeAll(vP, N, V);
#endif
    c = saturate(c);
#if SL_SRGB
    c = vec3(encodeSrgb(c.r), encodeSrgb(c.g), encodeSrgb(c.b));
#endif
    fragColor = vec4(c, 1.0);
}
