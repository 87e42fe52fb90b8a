// shadelab/detail/local_model-inl.h — the templates of local_model.h (read that first).
//
// No include guard and no namespace of its own, on purpose: local_model.h includes it in
// shadelab::lanes for the scalar lane, and src/render/kernels_simd.cpp includes it once more in
// each Highway target's namespace, so that every function here is compiled for that target.
// The names it uses from shadelab (Vec3, Rgb, PunctualLight, Microfacet, ReflectionModel, kPi)
// are found from either place; lanes::LightConstants and lanes::ModelConstants are named in full.
// Every function is forced inline (SHADELAB_LANES_INLINE): called through a function, a pack of
// lanes would go through memory, and a scene of 64 lights takes 40 % longer.

// The constant x in every lane of T (a lane type, or one of its 3-vectors).
template <class T, class X>
SHADELAB_LANES_INLINE T lane(const X& x) {
    return laneOf(static_cast<const T*>(nullptr), x);
}

// ---- The microfacet terms (microfacet.h states each formula and its source).

// Normalized Beckmann: exp(−tan²θh/α²) / (π·α²·cos⁴θh); 0 for N·H ≤ 0, and past e = 80, where
// exp(−e) < 2·10⁻³⁵ outruns 1/cos⁴ for every α ≥ kMinAlpha (D is 0 to float precision, and this
// avoids 0·∞ when cos θh underflows).
template <class T>
SHADELAB_LANES_INLINE T dBeckmann(const T& NoH, float alpha) {
    const T one = lane<T>(1.0f), zero = lane<T>(0.0f);
    const T c2 = NoH * NoH;
    const T a2 = lane<T>(alpha * alpha);
    const T e = Max(one - c2, zero) / (c2 * a2);  // tan²θh/α², tan² = sin²/cos²
    return SelectZero(And(NoH > zero, e < lane<T>(80.0f)), Exp(-e) / (lane<T>(kPi) * a2 * c2 * c2));
}

// GGX / Trowbridge–Reitz: α² / (π·((N·H)²(α² − 1) + 1)²); 0 for N·H ≤ 0.
template <class T>
SHADELAB_LANES_INLINE T dGgx(const T& NoH, float alpha) {
    const T one = lane<T>(1.0f), zero = lane<T>(0.0f);
    const T a2 = lane<T>(alpha * alpha);
    const T d = NoH * NoH * (a2 - one) + one;  // ≥ α² > 0 for N·H in (0, 1]
    return SelectZero(NoH > zero, a2 / (lane<T>(kPi) * d * d));
}

// Cook–Torrance's V-cavities: min(1, 2(N·H)(N·V)/(V·H), 2(N·H)(N·L)/(V·H)); 0 unless N·L, N·V
// and V·H are all positive.
template <class T>
SHADELAB_LANES_INLINE T gCookTorrance(const T& NoL, const T& NoV, const T& NoH, const T& VoH) {
    const T one = lane<T>(1.0f), zero = lane<T>(0.0f);
    const T k = lane<T>(2.0f) * NoH / VoH;
    return SelectZero(And(And(NoL > zero, NoV > zero), VoH > zero), Min(one, Min(k * NoV, k * NoL)));
}

// Smith's Λ for one direction: exact for GGX, (−1 + √(1 + α² tan²θ)) / 2; Walter et al.'s
// rational approximation for Beckmann, a = 1/(α tanθ), (1 − 1.259a + 0.396a²)/(3.535a + 2.181a²)
// for a < 1.6, else 0. 0 where N·X ≤ 0 (the BRDF is 0 there).
template <class T>
SHADELAB_LANES_INLINE T lambdaSmithOf(const T& NoX, float alpha, Distribution d) {
    const T one = lane<T>(1.0f), zero = lane<T>(0.0f);
    const T c2 = Min(NoX * NoX, one);
    const T tan2 = (one - c2) / c2;
    T r;
    if (d == Distribution::GGX) {
        r = lane<T>(0.5f) * (Sqrt(one + lane<T>(alpha * alpha) * tan2) - one);
    } else {
        const T a = one / (lane<T>(alpha) * Sqrt(tan2));
        const T num = one - lane<T>(1.259f) * a + lane<T>(0.396f) * a * a;
        const T den = lane<T>(3.535f) * a + lane<T>(2.181f) * a * a;
        r = ZeroIf(Or(tan2 == zero, a >= lane<T>(1.6f)), num / den);
    }
    return ZeroIf(NoX <= zero, r);
}

// Height-correlated Smith: 1 / (1 + Λ(v) + Λ(l)); 0 unless N·L and N·V are positive.
template <class T>
SHADELAB_LANES_INLINE T gSmith(const T& NoL, const T& NoV, float alpha, Distribution d) {
    const T one = lane<T>(1.0f), zero = lane<T>(0.0f);
    return SelectZero(And(NoL > zero, NoV > zero), one / (one + lambdaSmithOf(NoV, alpha, d) + lambdaSmithOf(NoL, alpha, d)));
}

// Schlick's Fresnel with f90 = 1, per channel: F0 + (1 − F0)(1 − V·H)⁵.
template <class T, class V>
SHADELAB_LANES_INLINE V fSchlick(const Rgb& f0, const T& VoH) {
    const T m = Min(Max(lane<T>(1.0f) - VoH, lane<T>(0.0f)), lane<T>(1.0f));  // glm::clamp(1 − V·H, 0, 1)
    const T m5 = (m * m) * (m * m) * m;
    return V{lane<T>(f0.r) + lane<T>(1.0f - f0.r) * m5, lane<T>(f0.g) + lane<T>(1.0f - f0.g) * m5,
             lane<T>(f0.b) + lane<T>(1.0f - f0.b) * m5};
}

// The terms Cook–Torrance's S is made of, and S / Is = π·D·G·F / (4·max(N·V, 1e-6)); all 0
// unless N·L and N·V are positive.
template <class T, class V>
struct CookTorranceOf {
    T D, G;
    V F;
    V S;
};

// GGX with the height-correlated Smith G, in two divisions where the separate D, G and S take
// five (they agree to rounding). With c_X = min(N·X, 1) and s_X = √(α² + (1 − α²)c_X²),
// 1 + 2Λ(X) = s_X / c_X, so G = 1/(1 + Λ(V) + Λ(L)) = 2q with q = c_V c_L / (s_V c_L + s_L c_V), and
// π D G / (4 N·V) = α² q / (2 dd² max(N·V, 1e-6)), dd = (N·H)²(α² − 1) + 1. q ≤ ½ first, then S:
// one quotient of the whole would underflow its denominator (to 0/0) where N·L and N·V are ~1e-30.
template <class T, class V>
SHADELAB_LANES_INLINE CookTorranceOf<T, V> ggxSmith(const T& NoL, const T& NoV, const T& NoH, const T& VoH, float alpha, const Rgb& f0) {
    const T one = lane<T>(1.0f), zero = lane<T>(0.0f);
    const auto valid = And(NoL > zero, NoV > zero);
    const T a2 = lane<T>(alpha * alpha);
    const T cv = Min(NoV, one), cl = Min(NoL, one);
    const T b = one - a2;
    const T sv = Sqrt(a2 + b * (cv * cv)), sl = Sqrt(a2 + b * (cl * cl));
    const T q = cv * cl / (sv * cl + sl * cv);
    const T dd = NoH * NoH * (a2 - one) + one;
    const auto live = And(valid, NoH > zero);
    CookTorranceOf<T, V> t;
    t.D = SelectZero(live, a2 / (lane<T>(kPi) * dd * dd));
    t.G = SelectZero(valid, lane<T>(2.0f) * q);
    t.F = SelectZero(valid, fSchlick<T, V>(f0, VoH));
    t.S = t.F * SelectZero(live, a2 * q / (lane<T>(2.0f) * (dd * dd) * Max(NoV, lane<T>(kMinCos))));
    return t;
}

template <class T, class V>
SHADELAB_LANES_INLINE CookTorranceOf<T, V> cookTorrance(const T& NoL, const T& NoV, const T& NoH, const T& VoH, float alpha, const Rgb& f0,
                                         const Microfacet& mf) {
    if (mf.distribution == Distribution::GGX && mf.geometry == Geometry::Smith) return ggxSmith<T, V>(NoL, NoV, NoH, VoH, alpha, f0);
    const T zero = lane<T>(0.0f);
    const auto valid = And(NoL > zero, NoV > zero);
    const T D = mf.distribution == Distribution::GGX ? dGgx(NoH, alpha) : dBeckmann(NoH, alpha);
    const T G = mf.geometry == Geometry::Smith ? gSmith(NoL, NoV, alpha, mf.distribution) : gCookTorrance(NoL, NoV, NoH, VoH);
    CookTorranceOf<T, V> t;
    t.D = SelectZero(valid, D);
    t.G = SelectZero(valid, G);
    t.F = SelectZero(valid, fSchlick<T, V>(f0, VoH));
    t.S = t.F * (lane<T>(kPi) * t.D * t.G / (lane<T>(4.0f) * Max(NoV, lane<T>(kMinCos))));
    return t;
}

// Oren–Nayar's factor on Lambert's term, A + B·max(0, cos(φi − φr))·sin a·tan b, for σ > 0.
// cos(φi − φr) is the angle between L and V projected onto the tangent plane (0 if either is
// along N, where φ is undefined and the term vanishes with sin a or tan b); a = max(θi, θr) has
// the smaller cosine, b = min(θi, θr) the larger one.
template <class T, class V>
SHADELAB_LANES_INLINE T orenNayar(const V& N, const V& L, const V& Vw, float A, float B) {
    const T one = lane<T>(1.0f), zero = lane<T>(0.0f), minusOne = lane<T>(-1.0f);
    const T NoL = Min(Max(Dot(N, L), minusOne), one);
    const T NoV = Min(Max(Dot(N, Vw), minusOne), one);
    const V Lp = L - N * NoL, Vp = Vw - N * NoV;
    const T lp = Sqrt(Dot(Lp, Lp)), vp = Sqrt(Dot(Vp, Vp));
    const T cosPhi = SelectZero(And(lp > zero, vp > zero), Max(Dot(Lp, Vp) / (lp * vp), zero));
    const T cosA = Min(NoL, NoV), cosB = Max(NoL, NoV);
    const T sinA = Sqrt(Max(one - cosA * cosA, zero));
    const T sinB = Sqrt(Max(one - cosB * cosB, zero));
    const T tanB = sinB / Max(cosB, lane<T>(kMinCos));  // b < 90° wherever the diffuse term is lit
    return lane<T>(A) + lane<T>(B) * cosPhi * sinA * tanB;
}

// ---- One light's terms of eq. 10.7.

/// Everything one light gives a point (the probe reads it all; the renderers the last three).
template <class T, class V>
struct LightTermsOf {
    V L, R, H, F;                    ///< F: Cook–Torrance's Fresnel
    T distance, fAtt, fSpot;         ///< the incidence: D (0 for a directional light), eq. 10.6, the spot factor
    T NoL, RoV, NoH, NoV, VoH;       ///< what each model reads: Phong R·V; Blinn, Cook–Torrance, Oren–Nayar N·H; Cook–Torrance N·V, V·H
    T specFactor;                    ///< Phong, Blinn-Phong, Oren–Nayar: what Ks·Is is multiplied by
    T D, G;                          ///< Cook–Torrance
    T orenNayar;                     ///< Oren–Nayar's factor on Lambert's term (1 otherwise)
    V ambient, diffuse, specular;    ///< f_att·f_spot·Ka·Ia, f_att·f_spot·Kd·Id·max(N·L, 0)·(Oren–Nayar), f_att·f_spot·S
};

// The incidence (light.h): L, D, f_att = 1/max(a + D(b + D·c), FLT_MIN) (Horner, as Mesa), and
// the spot factor (GL 2.1 eq. 2.5: 0 outside the cone, max(cos, 0)^exponent inside). A light
// exactly at the point has no direction: L = 0, so N·L = 0 and only its ambient term remains.
template <class T, class V>
SHADELAB_LANES_INLINE void incidenceOf(LightTermsOf<T, V>& t, const ::shadelab::lanes::LightConstants& l, const V& P) {
    const T one = lane<T>(1.0f), zero = lane<T>(0.0f);
    switch (l.type) {
        case PunctualLight::Type::Directional:  // not attenuated
            t.L = -lane<V>(l.direction);
            t.distance = zero;
            t.fAtt = one;
            t.fSpot = one;
            return;
        case PunctualLight::Type::Point:
        case PunctualLight::Type::Spot:
            break;
    }
    const V toLight = lane<V>(l.position) - P;
    t.distance = Sqrt(Dot(toLight, toLight));
    t.L = SelectZero(t.distance > zero, toLight * (one / t.distance));
    const T denom = lane<T>(l.att[0]) + t.distance * (lane<T>(l.att[1]) + t.distance * lane<T>(l.att[2]));
    t.fAtt = one / Max(denom, lane<T>(std::numeric_limits<float>::min()));
    t.fSpot = one;
    if (l.type == PunctualLight::Type::Spot && l.hasCone) {  // a cutoff of 180° is no cone: spot = 1
        const T cosAngle = Dot(-t.L, lane<V>(l.direction));
        t.fSpot = ZeroIf(cosAngle < lane<T>(l.cosCutoff), Pow(Max(cosAngle, zero), l.exponent));
    }
}

// H = normalize(L + V) and N·H. L = −V has no half vector; N·H is then taken as 0 (no highlight).
template <class T, class V>
SHADELAB_LANES_INLINE void halfVectorOf(LightTermsOf<T, V>& t, const V& N, const V& Vw) {
    const V LV = t.L + Vw;
    const T len = Sqrt(Dot(LV, LV));
    t.H = SelectZero(len > lane<T>(0.0f), LV * (lane<T>(1.0f) / len));
    t.NoH = Dot(N, t.H);
}

// One light's terms at points P with unit normals N (already flipped for a lit back face) and
// unit vectors Vw towards the eye, for the model kModel. `kdid()` gives Kd·Id at the points (a
// texel scales Kd: (Kd·T)·Id). kRecords: also set what the model does not use (to 0; the
// Oren–Nayar factor to 1), as the probe reports every field. The order of every operation is
// the reference's: unit vectors are v·(1/|v|), products with the material are taken as
// k·(Ka·Ia), (k·max(N·L, 0))·(Kd·Id), (k·s)·(Ks·Is), and k·(Is·S) for Cook–Torrance.
template <ReflectionModel kModel, bool kRecords, class T, class V, class KdId>
SHADELAB_LANES_INLINE void lightTermsOf(LightTermsOf<T, V>& t, const V& P, const V& N, const V& Vw, const ::shadelab::lanes::LightConstants& l,
                         const ::shadelab::lanes::ModelConstants& mc, const KdId& kdid) {
    const T one = lane<T>(1.0f), zero = lane<T>(0.0f);
    incidenceOf(t, l, P);
    const T k = t.fAtt * t.fSpot;  // multiplies the whole bracket of eq. 10.7
    t.NoL = Dot(N, t.L);
    t.ambient = V{k * lane<T>(l.kaia.r), k * lane<T>(l.kaia.g), k * lane<T>(l.kaia.b)};
    T diffuse = Max(t.NoL, zero);  // Lambert's law, eq. 10.3
    const auto lit = t.NoL > zero;
    if constexpr (kRecords) {
        t.R = t.H = t.F = lane<V>(Vec3(0.0f));
        t.RoV = t.NoH = t.NoV = t.VoH = t.specFactor = t.D = t.G = zero;
    }
    t.orenNayar = one;
    V S{};  // Cook–Torrance's S / Is
    if constexpr (kModel == ReflectionModel::Phong) {  // eq. 10.5: R = 2(N·L)N − L, max(R·V, 0)ⁿ
        t.R = N * (lane<T>(2.0f) * t.NoL) - t.L;
        t.RoV = Dot(t.R, Vw);
        t.specFactor = SelectZero(lit, Pow(Max(t.RoV, zero), mc.shininess));
    } else if constexpr (kModel == ReflectionModel::BlinnPhong || kModel == ReflectionModel::OrenNayar) {
        if constexpr (kModel == ReflectionModel::OrenNayar) {  // the directional diffuser; specular as Blinn's
            if (mc.roughness > 0.0f) t.orenNayar = Select(lit, orenNayar<T>(N, t.L, Vw, mc.onA, mc.onB), one);
            diffuse = diffuse * t.orenNayar;
        }
        halfVectorOf(t, N, Vw);
        t.specFactor = SelectZero(lit, Pow(Max(t.NoH, zero), mc.shininess));  // GL 2.1 eq. 2.2: max(N·H, 0)ⁿ
    } else if constexpr (kModel == ReflectionModel::CookTorrance) {
        halfVectorOf(t, N, Vw);
        t.NoV = Dot(N, Vw);
        t.VoH = Dot(Vw, t.H);
        const CookTorranceOf<T, V> ct = cookTorrance<T, V>(t.NoL, t.NoV, t.NoH, t.VoH, mc.alpha, mc.f0, mc.microfacet);
        t.D = ct.D;
        t.G = ct.G;
        t.F = ct.F;
        S = ct.S;
    } else {
        static_assert(kModel == ReflectionModel::Lambert, "every reflection model has its branch here");
        t.specFactor = zero;
    }
    const T kd = k * diffuse;
    const V kdId = kdid();
    t.diffuse = V{kd * kdId.x, kd * kdId.y, kd * kdId.z};
    if constexpr (kModel == ReflectionModel::CookTorrance) {  // F carries Ks (F0 = Ks)
        t.specular = V{k * (lane<T>(l.is.r) * S.x), k * (lane<T>(l.is.g) * S.y), k * (lane<T>(l.is.b) * S.z)};
    } else {
        const T ks = k * t.specFactor;
        t.specular = V{ks * lane<T>(l.ksis.r), ks * lane<T>(l.ksis.g), ks * lane<T>(l.ksis.b)};
    }
}

// One light's terms as the probe records them, `pick` taking one value of a lane (lane 0 of a
// pack; the value itself for float): Out is shade.h's LightTerms (a template parameter, as this
// file is read before shade.h defines it).
template <class Out, class T, class V, class Pick>
SHADELAB_LANES_INLINE Out recordedTerms(const LightTermsOf<T, V>& g, int index, const Pick& pick) {
    Out t;
    t.index = index;
    t.inc.L = pick(g.L);
    t.inc.distance = pick(g.distance);
    t.inc.fAtt = pick(g.fAtt);
    t.inc.fSpot = pick(g.fSpot);
    t.R = pick(g.R);
    t.H = pick(g.H);
    t.NoL = pick(g.NoL);
    t.RoV = pick(g.RoV);
    t.NoH = pick(g.NoH);
    t.NoV = pick(g.NoV);
    t.VoH = pick(g.VoH);
    t.specFactor = pick(g.specFactor);
    t.D = pick(g.D);
    t.G = pick(g.G);
    t.F = pick(g.F);
    t.orenNayar = pick(g.orenNayar);
    t.ambient = pick(g.ambient);
    t.diffuse = pick(g.diffuse);
    t.specular = pick(g.specular);
    return t;
}
