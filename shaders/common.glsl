// common.glsl — the vector vocabulary shared by every shader.
// Mirror of include/shadelab/math.h; keep in sync.

const float kPi = 3.14159265358979323846;
const float kFloatMin = 1.175494351e-38;  // std::numeric_limits<float>::min()

// Mirror of shadelab::saturate.
float saturate(float x) { return clamp(x, 0.0, 1.0); }
vec3 saturate(vec3 c) { return clamp(c, vec3(0.0), vec3(1.0)); }

// Mirror of shadelab::powSafe: x^0 = 1 (also for x = 0), x ≤ 0 → 0, which GLSL's pow leaves
// undefined.
float powSafe(float x, float n) {
    float p = pow(max(x, kFloatMin), n);  // defined for every x; selected below (no branches)
    return n == 0.0 ? 1.0 : (x <= 0.0 ? 0.0 : p);
}

// The specular exponent (shininess). The gl backend's programs know whether it is positive:
// then for x ≥ 0, x^n is GLSL's pow itself (defined, and 0 at x = 0), without powSafe's tests.
#ifdef SL_POSITIVE_SHININESS
float powShininess(float x, float n) { return pow(x, n); }
#else
float powShininess(float x, float n) { return powSafe(x, n); }
#endif

// Mirror of shadelab::encodeSrgb (IEC 61966-2-1).
float encodeSrgb(float c) {
    return c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}
