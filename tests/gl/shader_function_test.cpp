// Each GLSL lighting function against its C++ twin: a strip of test vectors goes into a
// buffer texture, one fragment per vector evaluates the GLSL function into an RGBA32F target,
// and the results are compared to 1e-5 relative. A parity break shows up here as one function.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include <shadelab/microfacet.h>
#include <shadelab/names.h>
#include <shadelab/shade.h>

#include "gl/context.h"
#include "gl/program.h"
#include "gl_test_env.h"

using namespace shadelab;

namespace {

// Inputs: 4 vec4 per case (a, b, c, d). The GLSL side of each function is one line.
const char* kVertex = R"(
void main() {  // a full-screen triangle
    vec2 p = vec2((gl_VertexID & 1) * 4 - 1, (gl_VertexID & 2) * 2 - 1);
    gl_Position = vec4(p, 0.0, 1.0);
}
)";

const char* kFragment = R"(
uniform samplerBuffer uInputs;
uniform int uFunction;
uniform Material uMaterial;
out vec4 fragColor;
void main() {
    int i = int(gl_FragCoord.x);
    vec4 a = texelFetch(uInputs, 4 * i + 0), b = texelFetch(uInputs, 4 * i + 1);
    vec4 c = texelFetch(uInputs, 4 * i + 2), d = texelFetch(uInputs, 4 * i + 3);
    vec4 r = vec4(0.0);
    switch (uFunction) {
        case 0: r.x = powSafe(a.x, a.y); break;
        case 1: r.x = attenuationFactor(a.xyz, a.w); break;
        case 2: r.x = spotFactor(a.x, a.y > 0.5, a.z, a.w); break;
        case 3: r.x = specularPhong(a.x, a.y, a.z); break;
        case 4: r.x = specularBlinnPhong(a.x, a.y, a.z); break;
        case 5: r.x = D_Beckmann(a.x, a.y); break;
        case 6: r.x = D_GGX(a.x, a.y); break;
        case 7: r.x = G_CookTorrance(a.x, a.y, a.z, a.w); break;
        case 8: r.x = G_SmithCorrelated(a.x, a.y, a.z, int(a.w)); break;
        case 9: r.xyz = F_Schlick(a.xyz, a.w); break;
        case 10: r.xyz = specularCookTorrance(a.x, a.y, a.z, a.w, b.x, c.xyz, int(b.y), int(b.z)); break;
        case 11: r.x = orenNayarFactor(a.xyz, b.xyz, c.xyz, a.w); break;
        case 12: r.x = encodeSrgb(a.x); break;
        case 13: r.xyz = shadePoint(a.xyz, b.xyz, c.xyz, uMaterial, int(d.x), int(d.y), int(d.z), vec3(0.2)); break;
    }
    fragColor = r;
}
)";

struct Vec4x4 {
    Vec4 a{0.0f}, b{0.0f}, c{0.0f}, d{0.0f};
};

class ShaderFunctions : public ::testing::Test {
protected:
    void SetUp() override {
        try {
            context_ = std::make_unique<gl::Context>(gl::Profile::Core33);
        } catch (const IoError& e) {
            if (test::requireGl()) FAIL() << "SHADELAB_REQUIRE_GL is set: " << e.what();
            GTEST_SKIP() << e.what();
        }
        program_ = gl::buildProgram(kVertex, kFragment, {});
        glGenVertexArrays(1, &vao_);
        glGenBuffers(1, &inputs_);
        glGenTextures(1, &inputTex_);
        glGenBuffers(1, &lights_);
        glGenTextures(1, &lightTex_);
    }
    void TearDown() override {
        if (!context_) return;
        glDeleteTextures(1, &inputTex_);
        glDeleteTextures(1, &lightTex_);
        glDeleteBuffers(1, &inputs_);
        glDeleteBuffers(1, &lights_);
        glDeleteVertexArrays(1, &vao_);
        glDeleteProgram(program_);
    }

    // Evaluates GLSL function `fn` on every case; returns one vec4 per case.
    std::vector<Vec4> run(int fn, const std::vector<Vec4x4>& cases, const Material& m = {},
                          const std::vector<float>& lights = std::vector<float>(24, 0.0f), int lightCount = 0) {
        const int n = static_cast<int>(cases.size());
        gl::Framebuffer fb(n, 1, GL_RGBA32F);
        glBindBuffer(GL_TEXTURE_BUFFER, inputs_);
        glBufferData(GL_TEXTURE_BUFFER, static_cast<GLsizeiptr>(cases.size() * sizeof(Vec4x4)), cases.data(), GL_STATIC_DRAW);
        glActiveTexture(GL_TEXTURE1);
        glBindTexture(GL_TEXTURE_BUFFER, inputTex_);
        glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, inputs_);
        glBindBuffer(GL_TEXTURE_BUFFER, lights_);
        glBufferData(GL_TEXTURE_BUFFER, static_cast<GLsizeiptr>(lights.size() * sizeof(float)), lights.data(), GL_STATIC_DRAW);
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_BUFFER, lightTex_);
        glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, lights_);
        glUseProgram(program_);
        glUniform1i(glGetUniformLocation(program_, "uInputs"), 1);
        glUniform1i(glGetUniformLocation(program_, "uLights"), 0);
        glUniform1i(glGetUniformLocation(program_, "uLightCount"), lightCount);
        glUniform1i(glGetUniformLocation(program_, "uFunction"), fn);
        glUniform3fv(glGetUniformLocation(program_, "uMaterial.ka"), 1, &m.ka[0]);
        glUniform3fv(glGetUniformLocation(program_, "uMaterial.kd"), 1, &m.kd[0]);
        glUniform3fv(glGetUniformLocation(program_, "uMaterial.ks"), 1, &m.ks[0]);
        glUniform3fv(glGetUniformLocation(program_, "uMaterial.ke"), 1, &m.ke[0]);
        glUniform1f(glGetUniformLocation(program_, "uMaterial.shininess"), m.shininess);
        glUniform1f(glGetUniformLocation(program_, "uMaterial.roughness"), m.roughness);
        glBindVertexArray(vao_);
        glDrawArrays(GL_TRIANGLES, 0, 3);
        std::vector<Vec4> out(cases.size());
        glReadPixels(0, 0, n, 1, GL_RGBA, GL_FLOAT, out.data());
        gl::checkGl("shader function test");
        return out;
    }

    // Compares GLSL results with the C++ twin to 1e-5 relative (1e-6 absolute near 0).
    void expectTwins(const char* what, int fn, const std::vector<Vec4x4>& cases, const std::function<Vec4(const Vec4x4&)>& cpp,
                     const Material& m = {}, const std::vector<float>& lights = std::vector<float>(24, 0.0f), int lightCount = 0) {
        const std::vector<Vec4> g = run(fn, cases, m, lights, lightCount);
        double worst = 0.0;
        for (std::size_t i = 0; i < cases.size(); ++i) {
            const Vec4 c = cpp(cases[i]);
            for (int k = 0; k < 4; ++k) {
                const double err = std::abs(double(g[i][k]) - double(c[k]));
                const double tol = 1e-5 * std::abs(double(c[k])) + 1e-6;
                worst = std::max(worst, err / (std::abs(double(c[k])) + 1e-1));
                EXPECT_LE(err, tol) << what << " case " << i << " component " << k << ": glsl " << g[i][k] << " c++ " << c[k];
            }
        }
        std::printf("[glsl twin] %-22s %3zu cases, worst |glsl − c++| / (|c++| + 0.1) = %.2e\n", what, cases.size(), worst);
    }

    std::unique_ptr<gl::Context> context_;
    GLuint program_ = 0, vao_ = 0, inputs_ = 0, inputTex_ = 0, lights_ = 0, lightTex_ = 0;
};

float unitAt(int i, int n) { return (static_cast<float>(i) + 0.5f) / static_cast<float>(n); }

Vec3 direction(int i, int n, float minZ = 0.02f) {
    const float z = minZ + (1.0f - minZ) * unitAt(i, n);
    const float phi = 2.399963f * static_cast<float>(i);
    const float r = std::sqrt(1.0f - z * z);
    return {r * std::cos(phi), r * std::sin(phi), z};
}

}  // namespace

TEST_F(ShaderFunctions, ScalarTerms) {
    std::vector<Vec4x4> v;
    for (int i = 0; i < 64; ++i) v.push_back({{unitAt(i, 64), 0.5f + i, 0, 0}});
    v.push_back({{0.0f, 0.0f, 0, 0}});
    v.push_back({{0.0f, 3.0f, 0, 0}});
    expectTwins("powSafe", 0, v, [](const Vec4x4& c) { return Vec4(powSafe(c.a.x, c.a.y), 0, 0, 0); });

    v.clear();
    for (int i = 0; i < 64; ++i) v.push_back({{unitAt(i, 8) * 2.0f, unitAt(i % 8, 8) * 0.5f, unitAt(i % 5, 5) * 0.2f, 0.1f * i}});
    expectTwins("attenuationFactor", 1, v, [](const Vec4x4& c) {
        return Vec4(attenuationFactor({c.a.x, c.a.y, c.a.z}, c.a.w), 0, 0, 0);
    });

    v.clear();
    for (int i = 0; i < 64; ++i) v.push_back({{unitAt(i, 64), float(i % 2), std::cos(0.6f), float(i % 7)}});
    expectTwins("spotFactor", 2, v, [](const Vec4x4& c) { return Vec4(spotFactor(c.a.x, c.a.y > 0.5f, c.a.z, c.a.w), 0, 0, 0); });

    v.clear();
    for (int i = 0; i < 64; ++i) v.push_back({{unitAt(i, 64) * 2.0f - 0.5f, unitAt((i * 7) % 64, 64), 1.0f + i, 0}});
    expectTwins("specularPhong", 3, v, [](const Vec4x4& c) { return Vec4(specularPhong(c.a.x, c.a.y, c.a.z), 0, 0, 0); });
    expectTwins("specularBlinnPhong", 4, v, [](const Vec4x4& c) {
        return Vec4(specularBlinnPhong(c.a.x, c.a.y, c.a.z), 0, 0, 0);
    });
    v.clear();
    for (int i = 0; i < 100; ++i) v.push_back({{unitAt(i, 100), 0.7f, 0, 0}});
    expectTwins("encodeSrgb", 12, v, [](const Vec4x4& c) { return Vec4(encodeSrgb(c.a.x), 0, 0, 0); });
}

TEST_F(ShaderFunctions, MicrofacetTerms) {
    std::vector<Vec4x4> v;
    for (int i = 0; i < 10; ++i)
        for (int j = 0; j < 10; ++j) v.push_back({{0.2f + 0.8f * unitAt(i, 10), alphaFromRoughness(0.15f + 0.85f * unitAt(j, 10)), 0, 0}});
    expectTwins("D_Beckmann", 5, v, [](const Vec4x4& c) { return Vec4(D_Beckmann(c.a.x, c.a.y), 0, 0, 0); });
    expectTwins("D_GGX", 6, v, [](const Vec4x4& c) { return Vec4(D_GGX(c.a.x, c.a.y), 0, 0, 0); });

    v.clear();
    for (int i = 0; i < 100; ++i) {
        const Vec3 L = direction(i, 100), V = direction(99 - i, 100), H = glm::normalize(L + V);
        v.push_back({{L.z, V.z, H.z, glm::dot(V, H)}});
    }
    expectTwins("G_CookTorrance", 7, v, [](const Vec4x4& c) { return Vec4(G_CookTorrance(c.a.x, c.a.y, c.a.z, c.a.w), 0, 0, 0); });
    for (auto& c : v) c.a.z = alphaFromRoughness(c.a.z * 0.9f), c.a.w = float(&c - v.data()) < 50 ? 0.0f : 1.0f;
    expectTwins("G_SmithCorrelated", 8, v, [](const Vec4x4& c) {
        return Vec4(G_SmithCorrelated(c.a.x, c.a.y, c.a.z, c.a.w < 0.5f ? Distribution::Beckmann : Distribution::GGX), 0, 0, 0);
    });

    v.clear();
    for (int i = 0; i < 64; ++i) v.push_back({{0.04f, 0.5f, 0.95f, unitAt(i, 64)}});
    expectTwins("F_Schlick", 9, v, [](const Vec4x4& c) { return Vec4(F_Schlick({c.a.x, c.a.y, c.a.z}, c.a.w), 0); });

    v.clear();
    for (int i = 0; i < 128; ++i) {
        const Vec3 L = direction(i, 128), V = direction(127 - i, 128), H = glm::normalize(L + V);
        const int dist = i % 2, geom = (i / 2) % 2;
        v.push_back({{L.z, V.z, H.z, glm::dot(V, H)}, {alphaFromRoughness(0.2f + 0.6f * unitAt(i % 16, 16)), float(dist), float(geom), 0},
                     {0.95f, 0.64f, 0.54f, 0}});
    }
    expectTwins("specularCookTorrance", 10, v, [](const Vec4x4& c) {
        const Microfacet mf{c.b.y < 0.5f ? Distribution::Beckmann : Distribution::GGX,
                            c.b.z < 0.5f ? Geometry::CookTorrance : Geometry::Smith};
        return Vec4(specularCookTorrance(c.a.x, c.a.y, c.a.z, c.a.w, c.b.x, {c.c.x, c.c.y, c.c.z}, mf).S, 0);
    });

    v.clear();
    for (int i = 0; i < 100; ++i) v.push_back({{0, 0, 1, 0.05f * (i % 20)}, {direction(i, 100), 0}, {direction((i * 37) % 100, 100), 0}});
    expectTwins("orenNayarFactor", 11, v, [](const Vec4x4& c) {
        return Vec4(orenNayarFactor({c.a.x, c.a.y, c.a.z}, {c.b.x, c.b.y, c.b.z}, {c.c.x, c.c.y, c.c.z}, c.a.w), 0, 0, 0);
    });
}

TEST_F(ShaderFunctions, ShadePointWithEveryModelAndLightType) {
    // The whole equation, lights from the buffer texture exactly as the gl backend packs them.
    std::vector<Light> scene;
    PointLight p;
    p.position = {1.5f, 2.0f, 2.5f};
    p.color = {Rgb(0.1f), Rgb(0.9f, 0.8f, 0.7f), Rgb(1.0f)};
    p.attenuation = {1.0f, 0.1f, 0.05f};
    SpotLight s;
    s.position = {-1.0f, 2.0f, 1.0f};
    s.direction = {0.4f, -1.0f, -0.3f};
    s.cutoff = 50.0f;
    s.exponent = 3.0f;
    s.color = {Rgb(0.05f), Rgb(0.7f), Rgb(0.6f)};
    DirectionalLight d;
    d.direction = {-0.3f, -0.8f, -0.5f};
    d.color = {Rgb(0.0f), Rgb(0.4f), Rgb(0.5f)};
    scene = {p, s, d};
    const auto lights = expandLights(scene);
    std::vector<float> packed;
    for (const auto& l : lights) gl::packLight(l, packed);
    Material m = *findMaterialPreset("copper");
    m.ke = Rgb(0.01f, 0.02f, 0.03f);
    m.roughness = 0.45f;
    std::vector<Vec4x4> v;
    for (int model = 0; model < static_cast<int>(names<ReflectionModel>().size()); ++model)
        for (int i = 0; i < 40; ++i) {
            const Vec3 P(0.1f * (i % 7) - 0.3f, 0.05f * (i % 5), 0.08f * (i % 3));
            v.push_back({{P, 0}, {direction(i, 40, 0.1f), 0}, {direction(39 - i, 40, 0.1f), 0},
                         {float(model), float(i % 2), float((i / 2) % 2), 0}});
        }
    expectTwins("shadePoint", 13, v, [&](const Vec4x4& c) {
        const Reflection r{static_cast<ReflectionModel>(int(c.d.x)),
                           {c.d.y < 0.5f ? Distribution::Beckmann : Distribution::GGX,
                            c.d.z < 0.5f ? Geometry::CookTorrance : Geometry::Smith}};
        const SurfacePoint sp{{c.a.x, c.a.y, c.a.z}, {c.b.x, c.b.y, c.b.z}, {c.c.x, c.c.y, c.c.z}};
        return Vec4(shadePoint(sp, m, r, lights, Rgb(0.2f)), 0);
    }, m, packed, static_cast<int>(lights.size()));
}
