// lighting.glsl — light sources and how each reaches a surface point (chapter §10.1, eq. 10.6).
// Mirror of include/shadelab/light.h and src/core/light.cpp; keep in sync.
//
// Lights live in a buffer texture, 6 RGBA32F texels each (area lights already expanded):
//   0: position.xyz, type (0 point, 1 directional, 2 spot)   3: id.rgb, exponent
//   1: direction.xyz, cosCutoff                              4: is.rgb, 0
//   2: ia.rgb, hasCone (0 or 1)                              5: attenuation a, b, c, 0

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
};

uniform samplerBuffer uLights;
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
    l.type = type;
    l.position = t0.xyz;
    l.direction = t1.xyz;
    l.cosCutoff = t1.w;
    l.ia = t2.rgb;
    l.hasCone = t2.w > 0.5;
    l.id = t3.rgb;
    l.exponent = t3.w;
    l.is = t4.rgb;
    l.attenuation = t5.xyz;
    return l;
}
#endif

PunctualLight fetchLight(int i) {
    vec4 t0 = texelFetch(uLights, 6 * i + 0);
    vec4 t1 = texelFetch(uLights, 6 * i + 1);
    vec4 t2 = texelFetch(uLights, 6 * i + 2);
    vec4 t3 = texelFetch(uLights, 6 * i + 3);
    vec4 t4 = texelFetch(uLights, 6 * i + 4);
    vec4 t5 = texelFetch(uLights, 6 * i + 5);
    PunctualLight l;
    l.type = int(t0.w + 0.5);
    l.position = t0.xyz;
    l.direction = t1.xyz;
    l.cosCutoff = t1.w;
    l.ia = t2.rgb;
    l.hasCone = t2.w > 0.5;
    l.id = t3.rgb;
    l.exponent = t3.w;
    l.is = t4.rgb;
    l.attenuation = t5.xyz;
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
