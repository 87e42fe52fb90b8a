// shade.vert — object-space vertices in, clip space out. The program is specialized by the
// gl backend (src/gl/backend_gl.cpp) with #defines: SL_SHADING (0 flat, 1 gouraud, 2 phong),
// SL_TWO_SIDED, SL_LOCAL_VIEWER, SL_FLAT_CENTROID, and the generated shadeAll(P, N, V) (eq. 10.7
// for this object's material, model and lights). Gouraud and flat colours are lit here, per
// vertex (flat: at the face's lighting point), then clamped as GL clamps vertex colours
// (§2.14.6). Mirror of the CPU's vertex stage and lighting before rasterization.

in vec3 aPosition;  // object space
in vec3 aNormal;    // object space
#ifdef SL_TEXTURE
// A diffuse texture (SL_TEXTURE): the generated shadeRest (eq. 10.7 without the lights' diffuse
// terms) and shadeDiffuse (those terms) are interpolated apart, so that the fragment shader can
// scale the diffuse ones by the texel (the CPU's Terms::NoDiffuse and Terms::Diffuse).
in vec2 aUv;
out vec2 vUv;
#endif
#if SL_SHADING == 0 && SL_FLAT_CENTROID
in vec3 aFlatP;     // the face centroid, object space
in vec3 aFlatN;     // the face's Newell normal, object space
#endif

uniform mat4 uViewProj;
uniform mat4 uModelMatrix;
uniform mat3 uNormalMatrix;  // inverse transpose of the model matrix's 3×3 part
uniform vec3 uEye;
uniform vec3 uBackward;

#if SL_SHADING == 2
out vec3 vP;
out vec3 vN;
#elif SL_SHADING == 1
out vec3 vFront;
#if SL_TWO_SIDED
out vec3 vBack;
#endif
#ifdef SL_TEXTURE
out vec3 vFrontD;
#if SL_TWO_SIDED
out vec3 vBackD;
#endif
#endif
#else
flat out vec3 vFlatFront;
#if SL_TWO_SIDED
flat out vec3 vFlatBack;
#endif
#ifdef SL_TEXTURE
flat out vec3 vFlatFrontD;
#if SL_TWO_SIDED
flat out vec3 vFlatBackD;
#endif
#endif
#endif

// Mirror of the CPU's unitOrZero: v/|v|, or 0.
vec3 unitOrZero(vec3 v) {
    float len = length(v);
    return len > 0.0 ? v * (1.0 / len) : vec3(0.0);
}

vec3 viewVector(vec3 p) {
#if SL_LOCAL_VIEWER
    return normalize(uEye - p);
#else
    return uBackward;
#endif
}

void main() {
    vec3 P = (uModelMatrix * vec4(aPosition, 1.0)).xyz;
    vec3 N = unitOrZero(uNormalMatrix * aNormal);
    gl_Position = uViewProj * vec4(P, 1.0);
#ifdef SL_TEXTURE
    vUv = aUv;
#endif
#if SL_SHADING == 2
    vP = P;
    vN = N;
#elif SL_SHADING == 1
    vec3 V = viewVector(P);
#ifdef SL_TEXTURE
    vFront = saturate(shadeRest(P, N, V));
    vFrontD = saturate(shadeDiffuse(P, N, V));
#if SL_TWO_SIDED
    vBack = saturate(shadeRest(P, -N, V));
    vBackD = saturate(shadeDiffuse(P, -N, V));
#endif
#else
    vFront = saturate(shadeAll(P, N, V));
#if SL_TWO_SIDED
    vBack = saturate(shadeAll(P, -N, V));
#endif
#endif
#else
#if SL_FLAT_CENTROID
    vec3 fp = (uModelMatrix * vec4(aFlatP, 1.0)).xyz;
    vec3 fn = unitOrZero(uNormalMatrix * aFlatN);
#else
    vec3 fp = P;  // GL's provoking vertex: the face's last, which the index buffer puts last
    vec3 fn = N;
#endif
    vec3 V = viewVector(fp);
#ifdef SL_TEXTURE
    vFlatFront = saturate(shadeRest(fp, fn, V));
    vFlatFrontD = saturate(shadeDiffuse(fp, fn, V));
#if SL_TWO_SIDED
    vFlatBack = saturate(shadeRest(fp, -fn, V));
    vFlatBackD = saturate(shadeDiffuse(fp, -fn, V));
#endif
#else
    vFlatFront = saturate(shadeAll(fp, fn, V));
#if SL_TWO_SIDED
    vFlatBack = saturate(shadeAll(fp, -fn, V));
#endif
#endif
#endif
}
