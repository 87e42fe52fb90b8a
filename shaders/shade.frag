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

#ifdef SL_TEXTURE
in vec2 vUv;
uniform sampler2D uTexture;  // linear RGB float levels, the CPU's own mip chain
#if SL_SHADING == 1
in vec3 vFrontD;
#if SL_TWO_SIDED
in vec3 vBackD;
#endif
#elif SL_SHADING == 0
flat in vec3 vFlatFrontD;
#if SL_TWO_SIDED
flat in vec3 vFlatBackD;
#endif
#endif

// GL's filtered lookup with its level from ρ = max(|∂(s·w, t·h)/∂x|, |∂(s·w, t·h)/∂y|) (GL 2.1
// eq. 3.20), λ = log2 ρ: textureLod makes the formula the CPU's (texture.h); the derivatives are
// the quad's differences where the CPU has the exact ones.
vec3 slTexel() {
    vec2 size = vec2(textureSize(uTexture, 0));
    vec2 dx = dFdx(vUv) * size, dy = dFdy(vUv) * size;
    float rho = sqrt(max(dot(dx, dx), dot(dy, dy)));
    return textureLod(uTexture, vUv, log2(rho)).rgb;
}
#endif

uniform vec3 uEye;
uniform vec3 uBackward;

out vec4 fragColor;

void main() {
#ifdef SL_TEXTURE
    vec3 texel = slTexel();  // derivatives in uniform control flow, before any branch
#endif
#if SL_TWO_SIDED
    bool back = !gl_FrontFacing;  // GL two-sided: the back colour on back faces
#else
    bool back = false;
#endif
#if SL_SHADING == 0
#if SL_TWO_SIDED
    vec3 c = back ? vFlatBack : vFlatFront;
#ifdef SL_TEXTURE
    c += texel * (back ? vFlatBackD : vFlatFrontD);
#endif
#else
    vec3 c = vFlatFront;
#ifdef SL_TEXTURE
    c += texel * vFlatFrontD;
#endif
#endif
#elif SL_SHADING == 1
#if SL_TWO_SIDED
    vec3 c = back ? vBack : vFront;
#ifdef SL_TEXTURE
    c += texel * (back ? vBackD : vFrontD);
#endif
#else
    vec3 c = vFront;
#ifdef SL_TEXTURE
    c += texel * vFrontD;
#endif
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
#ifdef SL_TEXTURE
    Material m = uMaterial;
    m.kd = m.kd * texel;  // Kd × texel (the CPU's material copy)
    vec3 c = shadeWith(vP, N, V, m);
#else
    vec3 c = shadeAll(vP, N, V);
#endif
#endif
#if SL_SRGB
    c = saturate(c);
    c = vec3(encodeSrgb(c.r), encodeSrgb(c.g), encodeSrgb(c.b));
#endif
    // Linear output goes to a fixed-point (RGBA8) buffer: the conversion to normalized fixed
    // point clamps to [0, 1] first, which is the CPU's saturate.
    fragColor = vec4(c, 1.0);
}
