// lighting.glsl — light sources and how each reaches a surface point (chapter §10.1, eq. 10.6).
// Mirror of include/shadelab/light.h and src/core/light.cpp; keep in sync.
//
// Lights live in a buffer texture (ES: a 2-D texture), 6 RGBA32F texels each (area lights
// already expanded):
//   0: position.xyz, type (0 point, 1 directional, 2 spot)   3: id.rgb, exponent
//   1: direction.xyz, cosCutoff                              4: is.rgb, 0
//   2: ia.rgb, hasCone (0 or 1)                              5: attenuation a, b, c, 0
// (4.w: the first layer of the light's shadow map, or −1 when it has none.) The fields are read by
// SL_UNPACK_LIGHT, which src/gl/program.cpp defines from the same table packLight writes by.

const int kLightPoint = 0;
const int kLightDirectional = 1;
const int kLightSpot = 2;

struct PunctualLight {
    int type;
    vec3 position;
    vec3 direction;
    vec3 ia, id, is;
    vec3 attenuation;  // a, b, c
    float cosCutoff;
    bool hasCone;
    float exponent;
    int shadow;  // the first layer of its shadow map in uShadowMaps, or −1
};

#ifdef GL_ES
// OpenGL ES 3.0 (the browser build's WebGL 2) has no buffer textures: there the same texels are
// a 6 × N RGBA32F texture, one row a light.
uniform highp sampler2D uLights;
vec4 lightTexel(int i, int k) { return texelFetch(uLights, ivec2(k, i), 0); }
#else
uniform samplerBuffer uLights;
vec4 lightTexel(int i, int k) { return texelFetch(uLights, 6 * i + k); }
#endif
uniform int uLightCount;

#ifdef SL_LIGHT_BLOCK
// The specialized programs of the gl backend: the lights in a uniform block (the same 6 vec4s
// per light) and each light's type a constant, so the compiler keeps only its branch.
layout(std140) uniform LightBlock {
    vec4 uLightData[6 * SL_LIGHT_BLOCK];
};

PunctualLight blockLight(int i, int type) {
    vec4 t0 = uLightData[6 * i + 0];
    vec4 t1 = uLightData[6 * i + 1];
    vec4 t2 = uLightData[6 * i + 2];
    vec4 t3 = uLightData[6 * i + 3];
    vec4 t4 = uLightData[6 * i + 4];
    vec4 t5 = uLightData[6 * i + 5];
    PunctualLight l;
    SL_UNPACK_LIGHT(l, t0, t1, t2, t3, t4, t5)
    l.type = type;  // the program's constant, in place of the texel's
    return l;
}
#endif

PunctualLight fetchLight(int i) {
    vec4 t0 = lightTexel(i, 0);
    vec4 t1 = lightTexel(i, 1);
    vec4 t2 = lightTexel(i, 2);
    vec4 t3 = lightTexel(i, 3);
    vec4 t4 = lightTexel(i, 4);
    vec4 t5 = lightTexel(i, 5);
    PunctualLight l;
    SL_UNPACK_LIGHT(l, t0, t1, t2, t3, t4, t5)
    return l;
}

// Mirror of shadelab::attenuationFactor: 1 / (a + b·D + c·D²), eq. 10.6.
float attenuationFactor(vec3 att, float D) {
    float denom = att.x + D * (att.y + D * att.z);
    return 1.0 / max(denom, kFloatMin);
}

// Mirror of shadelab::spotFactor (GL 2.1 eq. 2.5).
float spotFactor(float cosAngle, bool hasCone, float cosCutoff, float exponent) {
    float p = powSafe(max(cosAngle, 0.0), exponent);  // selected, not branched on
    return !hasCone ? 1.0 : (cosAngle < cosCutoff ? 0.0 : p);
}

struct Incidence {
    vec3 L;
    float distance;
    float fAtt;
    float fSpot;
};

// Mirror of shadelab::incidence.
Incidence incidence(PunctualLight light, vec3 P) {
    Incidence r;
    r.L = vec3(0.0);
    r.distance = 0.0;
    r.fAtt = 1.0;
    r.fSpot = 1.0;
    if (light.type == kLightDirectional) {
        r.L = -light.direction;
        return r;
    }
    vec3 toLight = light.position - P;
    // One inverse square root for both the unit vector and the distance (0 and L = 0 when the
    // light is at P: 0·(1/√FLT_MIN) = 0).
    float dd = dot(toLight, toLight);
    float inv = inversesqrt(max(dd, kFloatMin));
    r.distance = dd * inv;
    r.L = toLight * inv;
    r.fAtt = attenuationFactor(light.attenuation, r.distance);
    if (light.type == kLightSpot)
        r.fSpot = spotFactor(dot(-r.L, light.direction), light.hasCone, light.cosCutoff, light.exponent);
    return r;
}

#ifdef SL_SHADOWS
// Shadow maps (render.shadows; src/gl/shadow_maps.cpp renders them). One R32F texture array
// holds every shadow-casting light's map from its first layer light.shadow on:
//   point and spot lights: 6 layers, the faces of a cube about the light (cubeFace's table),
//     each texel the distance from the light to the nearest surface in its direction;
//   directional lights: 1 layer, an orthographic view of the scene's bounding sphere along
//     the light, each texel the nearest surface's depth along the light's direction.
// A point is lit by the light in proportion to the 3 × 3 texels about its own (percentage-closer
// filtering) whose stored value is not nearer the light than the point, less a bias.
uniform sampler2DArray uShadowMaps;
uniform vec4 uShadowScene;   // xyz: the scene's bounding sphere's centre, w: its radius
uniform vec2 uShadowParams;  // x: texels a side, y: the constant bias (scene units)

// The cube face that direction d falls in: its axis A and in-face axes U, V
// (mirror of shadow_maps.cpp's kCubeFaces).
int cubeFace(vec3 d, out vec3 A, out vec3 U, out vec3 V) {
    vec3 ad = abs(d);
    if (ad.x >= ad.y && ad.x >= ad.z) {
        A = vec3(d.x > 0.0 ? 1.0 : -1.0, 0.0, 0.0);
        U = vec3(0.0, 0.0, 1.0);
        V = vec3(0.0, 1.0, 0.0);
        return d.x > 0.0 ? 0 : 1;
    }
    if (ad.y >= ad.z) {
        A = vec3(0.0, d.y > 0.0 ? 1.0 : -1.0, 0.0);
        U = vec3(1.0, 0.0, 0.0);
        V = vec3(0.0, 0.0, 1.0);
        return d.y > 0.0 ? 2 : 3;
    }
    A = vec3(0.0, 0.0, d.z > 0.0 ? 1.0 : -1.0);
    U = vec3(1.0, 0.0, 0.0);
    V = vec3(0.0, 1.0, 0.0);
    return d.z > 0.0 ? 4 : 5;
}

// Mirror of shadelab::orthonormalBasis (Duff et al. 2017): the directional map's axes.
void shadowBasis(vec3 n, out vec3 t, out vec3 b) {
    float s = n.z >= 0.0 ? 1.0 : -1.0;
    float a = -1.0 / (s + n.z);
    float c = n.x * n.y * a;
    t = vec3(1.0 + s * n.x * n.x * a, s * c, -s * n.x);
    b = vec3(c, s + n.y * n.y * a, -n.y);
}

// The fragment stage's face normal (shade.frag sets it from the derivatives of P; zero in the
// vertex stage): the bias follows the face's slope to the light, which near the terminator of
// a coarse mesh is steeper than the interpolated normal's.
vec3 slFaceNormal = vec3(0.0);

// The fraction of the light that reaches P (1 lit, 0 in shadow), NoL = N·L > 0.
float shadowVisibility(PunctualLight light, vec3 P, vec3 L, float NoL) {
    float texel = 1.0 / uShadowParams.x;
    vec2 uv;
    float depth, layer, worldTexel;
    if (light.type == kLightDirectional) {
        vec3 U, V;
        shadowBasis(light.direction, U, V);
        vec3 d = P - uShadowScene.xyz;
        uv = vec2(dot(U, d), dot(V, d)) / uShadowScene.w * 0.5 + 0.5;
        depth = dot(light.direction, d);
        worldTexel = 2.0 * uShadowScene.w * texel;
        layer = float(light.shadow);
    } else {
        vec3 d = P - light.position, A, U, V;
        int face = cubeFace(d, A, U, V);
        float a = dot(A, d);
        uv = vec2(dot(U, d), dot(V, d)) / a * 0.5 + 0.5;
        depth = length(d);
        worldTexel = 2.0 * depth * texel;
        layer = float(light.shadow + face);
    }
    // A texel spans worldTexel across; on a surface at angle θ to the light its depth changes by
    // worldTexel·tan θ over it, and the filter reaches a texel further: the bias covers both.
    float c = dot(slFaceNormal, slFaceNormal) > 0.0 ? min(NoL, abs(dot(slFaceNormal, L))) : NoL;
    float tanTheta = sqrt(max(1.0 - c * c, 0.0)) / max(c, 0.05);
    float bias = uShadowParams.y + worldTexel * (1.0 + 2.0 * min(tanTheta, 20.0));
    float lit = 0.0;
    for (int y = -1; y <= 1; ++y)
        for (int x = -1; x <= 1; ++x) {
            float stored = texture(uShadowMaps, vec3(uv + vec2(x, y) * texel, layer)).r;
            lit += depth - bias <= stored ? 1.0 : 0.0;
        }
    return lit * (1.0 / 9.0);
}
#endif
