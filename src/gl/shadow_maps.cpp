#include "gl/shadow_maps.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include <shadelab/bsdf.h>
#include <shadelab/error.h>
#include <shadelab/occlusion.h>

#include "gl/program.h"
#include <shadelab/i18n_format.h>

namespace shadelab::gl {

namespace {

// Each cube face's axis A and in-face axes U, V (mirror of lighting.glsl's cubeFace): a
// direction d lies in face f when A is its major axis; the face's texel for d is
// (U·d, V·d)/(A·d) mapped from [−1, 1] to [0, 1].
struct CubeFace {
    Vec3 A, U, V;
};
constexpr CubeFace kCubeFaces[6] = {
    {{1, 0, 0}, {0, 0, 1}, {0, 1, 0}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}}, {{0, 1, 0}, {1, 0, 0}, {0, 0, 1}},
    {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}}, {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}}, {{0, 0, -1}, {1, 0, 0}, {0, 1, 0}},
};

// The matrix whose rows are r0 … r3 (each acting on (x, y, z, 1)).
Mat4 fromRows(Vec4 r0, Vec4 r1, Vec4 r2, Vec4 r3) { return glm::transpose(Mat4(r0, r1, r2, r3)); }

// World → clip for a cube face about L: x = U·d, y = V·d, w = A·d (d = P − L), and z GL's
// perspective depth of A·d between near and far.
Mat4 faceClip(const CubeFace& f, Vec3 L, float n, float far) {
    const Vec4 rx(f.U, -glm::dot(f.U, L)), ry(f.V, -glm::dot(f.V, L)), rw(f.A, -glm::dot(f.A, L));
    const float a = (far + n) / (far - n), b = -2.0f * far * n / (far - n);
    return fromRows(rx, ry, a * rw + Vec4(0, 0, 0, b), rw);
}

// World → clip for a directional light's view of the sphere (c, r): orthographic along A.
Mat4 directionalClip(Vec3 A, Vec3 c, float r) {
    Vec3 U, V;
    orthonormalBasis(A, U, V);  // lighting.glsl's shadowBasis
    return fromRows(Vec4(U / r, -glm::dot(U, c) / r), Vec4(V / r, -glm::dot(V, c) / r), Vec4(A / r, -glm::dot(A, c) / r),
                    Vec4(0, 0, 0, 1));
}

}  // namespace

std::vector<ShadowLayerView> shadowLayerViews(const PunctualLight& l, int first, Vec3 centre, float radius) {
    std::vector<ShadowLayerView> v;
    if (l.type == PunctualLight::Type::Directional) {
        v.push_back({first, directionalClip(l.direction, centre, radius), centre, l.direction, true});
        return v;
    }
    const float near = 1e-3f * radius;
    const float farPlane = glm::length(l.position - centre) + 1.01f * radius;
    for (int f = 0; f < 6; ++f) v.push_back({first + f, faceClip(kCubeFaces[f], l.position, near, farPlane), l.position, Vec3(0.0f), false});
    return v;
}

float shadowBias(float radius) { return kShadowBias * 2.0f * radius; }

ShadowMaps::ShadowMaps() {
    program_ = buildProgram(kGlsl_shadow_vert, kGlsl_shadow_frag, {{0, "aPosition"}});
    uModel_ = glGetUniformLocation(program_, "uModelMatrix");
    uClip_ = glGetUniformLocation(program_, "uShadowClip");
    uOrigin_ = glGetUniformLocation(program_, "uShadowOrigin");
    uAxis_ = glGetUniformLocation(program_, "uShadowAxis");
    uDirectional_ = glGetUniformLocation(program_, "uShadowDirectional");
    glGenFramebuffers(1, &fbo_);
    checkGl(N_("creating the shadow maps"));
}

ShadowMaps::~ShadowMaps() {
    if (texture_) glDeleteTextures(1, &texture_);
    if (depth_) glDeleteRenderbuffers(1, &depth_);
    glDeleteFramebuffers(1, &fbo_);
    glDeleteProgram(program_);
}

std::vector<int> ShadowMaps::assignLayers(std::span<const PunctualLight> lights, int& layers, int& size) {
    std::vector<int> first(lights.size(), -1);
    layers = 0;
    for (std::size_t i = 0; i < lights.size(); ++i) {
        if (!lights[i].castsShadow) continue;
        first[i] = layers;
        layers += lights[i].type == PunctualLight::Type::Directional ? 1 : 6;
    }
    constexpr long long kTexels = 24LL * 1024 * 1024;  // 96 MiB of R32F
    size = 1024;
    while (size > 128 && static_cast<long long>(size) * size * layers > kTexels) size /= 2;
    return first;
}

void ShadowMaps::update(std::span<const PunctualLight> lights, std::span<const int> firstLayer, int layers, int size,
                        std::span<const ShadowCaster> casters, Vec3 centre, float radius) {
    if (!(radius > 0.0f) || !std::isfinite(radius)) radius = 1.0f;
    std::vector<float> key{static_cast<float>(size), static_cast<float>(layers), centre.x, centre.y, centre.z, radius};
    for (const ShadowCaster& c : casters) {
        key.insert(key.end(), {static_cast<float>(c.vao), static_cast<float>(c.count), c.arrays ? 1.0f : 0.0f});
        key.insert(key.end(), &c.model[0][0], &c.model[0][0] + 16);
    }
    std::vector<std::vector<float>> lightKeys(lights.size());
    for (std::size_t i = 0; i < lights.size(); ++i) {
        if (firstLayer[i] < 0) continue;
        const PunctualLight& l = lights[i];
        lightKeys[i] = {static_cast<float>(firstLayer[i]), static_cast<float>(l.type), l.position.x, l.position.y, l.position.z,
                        l.direction.x, l.direction.y, l.direction.z};
    }
    // Everything drawn again when what every map shows changed; else the lights that moved.
    const bool all = key != key_ || !texture_ || lightKeys.size() != lightKeys_.size();
    std::vector<bool> redraw(lights.size(), all);
    bool any = all;
    for (std::size_t i = 0; i < lights.size() && !all; ++i) {
        redraw[i] = firstLayer[i] >= 0 && lightKeys[i] != lightKeys_[i];
        any = any || redraw[i];
    }
    if (!any) return;
    key_ = std::move(key);
    lightKeys_ = std::move(lightKeys);
    centre_ = centre;
    radius_ = radius;
    bias_ = shadowBias(radius);

    if (size != size_ || layers != layers_ || !texture_) {
        if (texture_) glDeleteTextures(1, &texture_);
        if (depth_) glDeleteRenderbuffers(1, &depth_);
        size_ = size;
        layers_ = layers;
        glGenTextures(1, &texture_);
        glBindTexture(GL_TEXTURE_2D_ARRAY, texture_);
        glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_R32F, size, size, std::max(layers, 1), 0, GL_RED, GL_FLOAT, nullptr);
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        glGenRenderbuffers(1, &depth_);
        glBindRenderbuffer(GL_RENDERBUFFER, depth_);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, size, size);
        glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
        checkGl(N_("allocating the shadow maps"));
    }

    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glViewport(0, 0, size, size);
    glUseProgram(program_);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);  // both sides of a face block light, as for the CPU's shadow rays
    auto drawLayer = [&](int layer, const Mat4& clip) {
        glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, texture_, 0, layer);
        if (layer == 0 && glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
            throw IoError(trf("GL: the {0}×{0} shadow map framebuffer is not complete", size));
        const float clear[4] = {kShadowClearDistance, 0.0f, 0.0f, 1.0f};
        glClearBufferfv(GL_COLOR, 0, clear);
        glClear(GL_DEPTH_BUFFER_BIT);
        glUniformMatrix4fv(uClip_, 1, GL_FALSE, &clip[0][0]);
        for (const ShadowCaster& c : casters) {
            if (c.count == 0) continue;
            glUniformMatrix4fv(uModel_, 1, GL_FALSE, &c.model[0][0]);
            glBindVertexArray(c.vao);
            if (c.arrays) glDrawArrays(GL_TRIANGLES, 0, c.count);
            else glDrawElements(GL_TRIANGLES, c.count, GL_UNSIGNED_INT, nullptr);
        }
    };
    for (std::size_t i = 0; i < lights.size(); ++i) {
        if (firstLayer[i] < 0 || !redraw[i]) continue;
        for (const ShadowLayerView& v : shadowLayerViews(lights[i], firstLayer[i], centre, radius)) {
            ++layerRenders_;
            glUniform3fv(uOrigin_, 1, &v.origin[0]);
            glUniform3fv(uAxis_, 1, &v.axis[0]);
            glUniform1i(uDirectional_, v.directional ? 1 : 0);
            drawLayer(v.layer, v.clip);
        }
    }
    glBindVertexArray(0);
    checkGl(N_("rendering the shadow maps"));
    ++renders_;
}

}  // namespace shadelab::gl
