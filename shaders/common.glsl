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
    if (n == 0.0) return 1.0;
    if (x <= 0.0) return 0.0;
    return pow(x, n);
}

// Mirror of shadelab::encodeSrgb (IEC 61966-2-1).
float encodeSrgb(float c) {
    return c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}
