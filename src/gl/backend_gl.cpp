// --backend gl: OpenGL 3.3 core with the GLSL twins of the CPU shading functions.
//
// Geometry lives on the GPU between frames: each object's vertices in object space (position,
// normal; indexed), uploaded when the object's mesh first appears or changes, and drawn with
// its model and normal matrices as uniforms. A frame uploads only what changed: the light
// block when the lights change, and per object a few uniforms. Programs are specialized per
// shading mode, reflection model, two-sidedness, viewer, encoding and light list (each light's
// type a constant, the lights in a uniform block), compiled once and kept: a generic shader
// would run every branch on Mesa's llvmpipe, which executes branches under masks.
#include <algorithm>
#include <cctype>
#include <cstddef>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include <glm/gtc/matrix_inverse.hpp>

#include <shadelab/backend.h>
#include <shadelab/i18n.h>
#include <shadelab/names.h>

#include "gl/context.h"
#include "gl/program.h"
#include "gl/shadow_maps.h"

namespace shadelab {

namespace {

enum Attribute : GLuint { kPosition = 0, kNormal = 1, kFlatP = 2, kFlatN = 3, kUv = 4 };

using gl::Layout;
using gl::layoutFor;
using gl::textured;

struct GpuObject {
    // What it was built from (compared each frame; rebuilt on any change).
    std::vector<Vec3> positions, normals;
    std::vector<Vec2> uvs;  // empty: none uploaded
    std::vector<std::uint32_t> corners, faceStart;
    Layout layout = Layout::Indexed;
    GLuint vao = 0, vbo = 0, ebo = 0;
    GLsizei count = 0;  // indices, or vertices when expanded
    std::size_t triangles = 0;
    Vec3 lo{0.0f}, hi{0.0f};  // object-space bounding box (the shadow maps' extent)

    void release() {
        if (ebo) glDeleteBuffers(1, &ebo);
        if (vbo) glDeleteBuffers(1, &vbo);
        if (vao) glDeleteVertexArrays(1, &vao);
        vao = vbo = ebo = 0;
    }
};

struct Program {
    GLuint id = 0;
    GLint viewProj, model, normalMatrix, eye, backward, ambient, lights, lightCount;
    GLint ka, kd, ks, ke, shininess, roughness, lightProducts, base;
    GLint shadowMaps, shadowScene, shadowParams;
    GLint texture;
};

// A texture on the GPU: the CPU's levels as they are (linear RGB floats), so that both filter
// the same texels.
struct GpuTexture {
    std::shared_ptr<const Texture> source;  // kept alive while uploaded
    GLuint id = 0;
};

class GlslRenderer final : public Renderer {
public:
    explicit GlslRenderer(const RenderOptions& o) : options_(o) {
        if (!o.glCurrentContext) context_.emplace(gl::Profile::Core33);
        glGenBuffers(1, &lightBuffer_);
        glGenTextures(1, &lightTexture_);
        glGenBuffers(1, &lightBlock_);
    }

    ~GlslRenderer() override {
        fb_.reset();
        shadowMaps_.reset();
        for (auto& o : objects_) o.release();
        for (auto& [key, t] : textures_) glDeleteTextures(1, &t.id);
        for (auto& [key, p] : programs_) glDeleteProgram(p.id);
        glDeleteBuffers(1, &lightBlock_);
        glDeleteTextures(1, &lightTexture_);
        glDeleteBuffers(1, &lightBuffer_);
    }

    unsigned glFramebuffer() const override { return fb_ ? fb_->id() : 0; }
    std::string_view name() const override { return "gl"; }

    void prepare(const Scene& scene, Image& target) override {
        // Upload the geometry and compile the programs now: the first frame is then like the next.
        draw(scene, nullptr);
        target.width = scene.image.width;
        target.height = scene.image.height;
        target.rgb.resize(static_cast<std::size_t>(target.width) * target.height * 3);
    }

    void draw(const Scene& scene, RenderStats* stats) override {
        const int W = scene.image.width, H = scene.image.height;
        const std::vector<PunctualLight> lights = expandLights(scene.lights);
        const bool shadows = scene.render.shadows;
        std::vector<int> shadowLayers(lights.size(), -1);
        int layers = 0, shadowSize = 0;
        if (shadows) shadowLayers = gl::ShadowMaps::assignLayers(lights, layers, shadowSize);
        const bool withShadows = shadows && layers > 0;
        if (!fb_ || fbW_ != W || fbH_ != H) {  // kept between frames of the same size
            fb_.reset();
            fb_ = std::make_unique<gl::Framebuffer>(W, H);
            fbW_ = W;
            fbH_ = H;
        }
        fb_->bind();
        const bool srgb = scene.render.encoding == Encoding::Srgb;
        unsigned char bg[3];
        for (int c = 0; c < 3; ++c) bg[c] = toByte(scene.image.background[c], srgb);
        gl::beginFrameState();  // a caller's context may have left blending or the scissor on
        gl::clearTo(bg);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glFrontFace(GL_CCW);
        if (scene.render.cullBackfaces) {
            glEnable(GL_CULL_FACE);
            glCullFace(GL_BACK);
        } else {
            glDisable(GL_CULL_FACE);
        }

        const bool block = lights.size() <= gl::kMaxBlockLights;
        uploadLights(lights, block, shadowLayers);
        // Each light's type, lower case when it has no ambient intensity (the program then
        // leaves out its ambient term), and whether its diffuse and specular intensities are
        // one colour ('=': the program then reads one).
        std::string lightTypes, lightColors;
        gl::lightLetters(lights, lightTypes, lightColors);

        const Mat4 viewProj = projectionMatrix(scene.camera, static_cast<float>(W) / static_cast<float>(H)) * viewMatrix(scene.camera);
        const Vec3 backward = backwardAxis(scene.camera);
        if (objects_.size() < scene.objects.size()) objects_.resize(scene.objects.size());
        std::size_t triangles = 0, uploads = 0;
        for (std::size_t i = 0; i < scene.objects.size(); ++i) {
            const Object& obj = scene.objects[i];
            const std::vector<Vec3>& normals = obj.mesh.normals.size() == obj.mesh.positions.size()
                                                   ? obj.mesh.normals
                                                   : normalCache_.normalsFor(i, obj.mesh, scene.render.normalWeighting);
            const std::vector<Vec2>& uvs = textured(obj) ? obj.mesh.uvs : noUvs_;
            if (ensureGeometry(objects_[i], obj.mesh, normals, uvs, layoutFor(scene, obj))) ++uploads;
            triangles += objects_[i].triangles;
        }
        const std::uint64_t shadowRendersBefore = shadowMapRenders();
        const std::uint64_t shadowLayersBefore = shadowMaps_ ? shadowMaps_->layerRenders() : 0;
        if (withShadows) {
            updateShadowMaps(scene, lights, shadowLayers, layers, shadowSize);
            fb_->bind();
            if (scene.render.cullBackfaces) glEnable(GL_CULL_FACE);
            else glDisable(GL_CULL_FACE);
        }
        for (std::size_t i = 0; i < scene.objects.size(); ++i) {
            const Object& obj = scene.objects[i];
            const ShadingMode shading = obj.shading.value_or(scene.render.shading);
            const Reflection reflection{obj.reflection.value_or(scene.render.reflection),
                                        obj.microfacet.value_or(scene.render.microfacet)};
            const Layout layout = layoutFor(scene, obj);
            GpuObject& g = objects_[i];
            if (g.count == 0) continue;

            const bool positiveShininess = obj.material.shininess > 0.0f;
            const bool tex = textured(obj);
            const std::string key = fmt::format("{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}", tex, withShadows, static_cast<int>(shading), positiveShininess,
                                                static_cast<int>(reflection.model),
                                                static_cast<int>(reflection.microfacet.distribution),
                                                static_cast<int>(reflection.microfacet.geometry), scene.render.twoSided,
                                                scene.render.viewer == Viewer::Local, srgb, layout == Layout::Expanded,
                                                block ? lightTypes + lightColors : fmt::format("loop{}", lights.size()));
            const Program& p = program(key, shading, reflection, scene.render, srgb, layout == Layout::Expanded, lightTypes,
                                       lightColors, block, positiveShininess, withShadows, tex);
            glUseProgram(p.id);
            if (tex) {
                glActiveTexture(GL_TEXTURE2);
                glBindTexture(GL_TEXTURE_2D, textureFor(obj.texture));
                glActiveTexture(GL_TEXTURE0);
                glUniform1i(p.texture, 2);
            }
            if (withShadows) {
                glActiveTexture(GL_TEXTURE1);
                glBindTexture(GL_TEXTURE_2D_ARRAY, shadowMaps_->texture());
                glActiveTexture(GL_TEXTURE0);
                glUniform1i(p.shadowMaps, 1);
                const Vec3 c = shadowMaps_->centre();
                glUniform4f(p.shadowScene, c.x, c.y, c.z, shadowMaps_->radius());
                glUniform2f(p.shadowParams, static_cast<float>(shadowMaps_->size()), shadowMaps_->bias());
            }
            glUniformMatrix4fv(p.viewProj, 1, GL_FALSE, &viewProj[0][0]);
            const Mat4 model = modelMatrix(obj.transform);
            const Mat3 normalMatrix = glm::inverseTranspose(Mat3(model));
            glUniformMatrix4fv(p.model, 1, GL_FALSE, &model[0][0]);
            glUniformMatrix3fv(p.normalMatrix, 1, GL_FALSE, &normalMatrix[0][0]);
            glUniform3fv(p.eye, 1, &scene.camera.eye[0]);
            glUniform3fv(p.backward, 1, &backward[0]);
            glUniform3fv(p.ambient, 1, &scene.ambient[0]);
            const Material& m = obj.material;
            glUniform3fv(p.ka, 1, &m.ka[0]);
            glUniform3fv(p.kd, 1, &m.kd[0]);
            glUniform3fv(p.ks, 1, &m.ks[0]);
            glUniform3fv(p.ke, 1, &m.ke[0]);
            glUniform1f(p.shininess, m.shininess);
            glUniform1f(p.roughness, m.roughness);
            if (block && p.lightProducts >= 0) {
                // Ka·Ia, Kd·Id, Ks·Is of each light for this material (lightTermsProducts).
                products_.clear();
                for (const PunctualLight& l : lights)
                    for (const Rgb v : {m.ka * l.color.ia, m.kd * l.color.id, m.ks * l.color.is}) products_.insert(products_.end(), {v.r, v.g, v.b, 0.0f});
                glUniform4fv(p.lightProducts, static_cast<GLsizei>(products_.size() / 4), products_.data());
            }
            if (block && p.base >= 0) {
                const Rgb base = m.ke + m.ka * scene.ambient;
                glUniform3fv(p.base, 1, &base[0]);
            }
            if (!block) {
                glActiveTexture(GL_TEXTURE0);
#ifdef SHADELAB_GLES
                glBindTexture(GL_TEXTURE_2D, lightTexture_);
#else
                glBindTexture(GL_TEXTURE_BUFFER, lightTexture_);
#endif
                glUniform1i(p.lights, 0);
                glUniform1i(p.lightCount, static_cast<GLint>(lights.size()));
            }
            // A mirroring matrix turns the winding round on screen: front faces (culling,
            // gl_FrontFacing) are then the clockwise ones, as the cpu renderer's setup has it.
            glFrontFace(mirrors(model) ? GL_CW : GL_CCW);
            glBindVertexArray(g.vao);
            if (g.layout == Layout::Expanded) glDrawArrays(GL_TRIANGLES, 0, g.count);
            else glDrawElements(GL_TRIANGLES, g.count, GL_UNSIGNED_INT, nullptr);
        }
        glFrontFace(GL_CCW);
        glBindVertexArray(0);
        releaseUnusedTextures(scene);
        gl::checkGl(N_("drawing"));
        glFinish();
        if (stats) {
            stats->triangles = stats->rasterized = triangles;
            stats->uploads = uploads;
            stats->shadowMapUpdates = static_cast<std::size_t>(shadowMapRenders() - shadowRendersBefore);
            stats->shadowLayersDrawn = static_cast<std::size_t>((shadowMaps_ ? shadowMaps_->layerRenders() : 0) - shadowLayersBefore);
        }
    }

protected:
    void renderSamples(const Scene& scene, Image& target, RenderStats* stats) override {
        draw(scene, stats);
        fb_->bind();
        gl::readImage(fbW_, fbH_, target);
    }

public:

    /// How many times the shadow maps were rendered (tests: none when nothing moved).
    std::uint64_t shadowMapRenders() const { return shadowMaps_ ? shadowMaps_->renders() : 0; }

private:

    // Textures that no object of this frame's scene draws with: deleted, and the renderer's hold
    // on them let go (a viewer opens scene after scene; each would otherwise stay on the GPU).
    void releaseUnusedTextures(const Scene& scene) {
        for (auto it = textures_.begin(); it != textures_.end();) {
            const bool used = std::any_of(scene.objects.begin(), scene.objects.end(),
                                          [&](const Object& o) { return textured(o) && o.texture.get() == it->first; });
            if (used) {
                ++it;
                continue;
            }
            glDeleteTextures(1, &it->second.id);
            it = textures_.erase(it);
        }
    }

    // The texture's GL name, uploaded the first time it is drawn (every level, GL_RGB32F).
    GLuint textureFor(const std::shared_ptr<const Texture>& t) {
        auto [it, fresh] = textures_.try_emplace(t.get());
        if (!fresh && it->second.source == t) return it->second.id;
        if (!fresh) glDeleteTextures(1, &it->second.id);  // a texture freed and another made at its address
        GpuTexture& g = it->second;
        g.source = t;
        glGenTextures(1, &g.id);
        glBindTexture(GL_TEXTURE_2D, g.id);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
        for (std::size_t l = 0; l < t->levels.size(); ++l) {
            const TextureLevel& lv = t->levels[l];
            glTexImage2D(GL_TEXTURE_2D, static_cast<GLint>(l), GL_RGB32F, lv.width, lv.height, 0, GL_RGB, GL_FLOAT, lv.rgb.data());
        }
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, 0);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, static_cast<GLint>(t->levels.size()) - 1);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        auto wrap = [](Wrap w) {
            return w == Wrap::ClampToEdge ? GL_CLAMP_TO_EDGE : w == Wrap::MirroredRepeat ? GL_MIRRORED_REPEAT : GL_REPEAT;
        };
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap(t->wrapS));
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap(t->wrapT));
        gl::checkGl(N_("uploading a texture"));
        return g.id;
    }


    // The shadow maps of the lights that cast shadows, over every object (their bounding sphere
    // from the objects' boxes in world space).
    void updateShadowMaps(const Scene& scene, const std::vector<PunctualLight>& lights, const std::vector<int>& firstLayer,
                          int layers, int size) {
        if (!shadowMaps_) shadowMaps_ = std::make_unique<gl::ShadowMaps>();
        std::vector<gl::ShadowCaster> casters;
        Vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
        for (std::size_t i = 0; i < scene.objects.size(); ++i) {
            const GpuObject& g = objects_[i];
            if (g.count == 0) continue;
            const Mat4 model = modelMatrix(scene.objects[i].transform);
            casters.push_back({g.vao, g.count, g.layout == Layout::Expanded, model});
            for (int k = 0; k < 8; ++k) {
                const Vec3 corner((k & 1) ? g.hi.x : g.lo.x, (k & 2) ? g.hi.y : g.lo.y, (k & 4) ? g.hi.z : g.lo.z);
                const Vec3 w = Vec3(model * Vec4(corner, 1.0f));
                lo = glm::min(lo, w);
                hi = glm::max(hi, w);
            }
        }
        if (casters.empty()) lo = hi = Vec3(0.0f);
        shadowMaps_->update(lights, firstLayer, layers, size, casters, 0.5f * (lo + hi), 0.5f * glm::length(hi - lo));
    }

    // Rebuilds the object's buffers when its mesh (or the layout it needs) changed; says whether it did.
    bool ensureGeometry(GpuObject& g, const Mesh& mesh, const std::vector<Vec3>& normals, const std::vector<Vec2>& uvs,
                        Layout layout) {
        if (g.vao && g.layout == layout && g.positions == mesh.positions && g.normals == normals && g.uvs == uvs &&
            g.corners == mesh.corners && g.faceStart == mesh.faceStart)
            return false;
        g.release();
        g.positions = mesh.positions;
        g.normals = normals;
        g.uvs = uvs;
        auto uvOf = [&](std::uint32_t v) { return uvs.empty() ? Vec2(0.0f) : uvs[v]; };
        g.corners = mesh.corners;
        g.faceStart = mesh.faceStart;
        g.layout = layout;
        g.triangles = mesh.triangleCount();
        g.lo = g.hi = mesh.positions.empty() ? Vec3(0.0f) : mesh.positions[0];
        for (const Vec3& p : mesh.positions) {
            g.lo = glm::min(g.lo, p);
            g.hi = glm::max(g.hi, p);
        }
        glGenVertexArrays(1, &g.vao);
        glGenBuffers(1, &g.vbo);
        glBindVertexArray(g.vao);
        glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
        if (layout == Layout::Expanded) {
            struct Vertex {
                Vec3 p, n, flatP, flatN;
                Vec2 uv;
            };
            std::vector<Vertex> v;
            v.reserve(3 * g.triangles);
            for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
                const Vec3 c = faceCentroid(mesh, f), fn = newellNormal(mesh, f);
                const std::uint32_t b = mesh.faceStart[f], e = mesh.faceStart[f + 1];
                for (std::uint32_t k = b + 1; k + 1 < e; ++k)
                    for (std::uint32_t corner : {mesh.corners[b], mesh.corners[k], mesh.corners[k + 1]})
                        v.push_back({mesh.positions[corner], normals[corner], c, fn, uvOf(corner)});
            }
            glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(Vertex)), v.data(), GL_STATIC_DRAW);
            const std::pair<GLuint, std::size_t> attrs[] = {{kPosition, offsetof(Vertex, p)},
                                                            {kNormal, offsetof(Vertex, n)},
                                                            {kFlatP, offsetof(Vertex, flatP)},
                                                            {kFlatN, offsetof(Vertex, flatN)}};
            for (const auto& [index, offset] : attrs) {
                glEnableVertexAttribArray(index);
                glVertexAttribPointer(index, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<const void*>(offset));
            }
            glEnableVertexAttribArray(kUv);
            glVertexAttribPointer(kUv, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<const void*>(offsetof(Vertex, uv)));
            g.count = static_cast<GLsizei>(v.size());
        } else {
            std::vector<float> v;
            const bool withUv = !uvs.empty();
            const GLsizei stride = withUv ? 32 : 24;
            v.reserve((withUv ? 8 : 6) * mesh.positions.size());
            for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
                v.insert(v.end(), {mesh.positions[i].x, mesh.positions[i].y, mesh.positions[i].z, normals[i].x, normals[i].y,
                                   normals[i].z});
                if (withUv) v.insert(v.end(), {uvs[i].x, uvs[i].y});
            }
            glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(float)), v.data(), GL_STATIC_DRAW);
            glEnableVertexAttribArray(kPosition);
            glVertexAttribPointer(kPosition, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
            glEnableVertexAttribArray(kNormal);
            glVertexAttribPointer(kNormal, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(12));
            if (withUv) {
                glEnableVertexAttribArray(kUv);
                glVertexAttribPointer(kUv, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(24));
            }
            // a fan from the first corner, as the CPU renderer, or round the last for GL's flat rule
            const std::vector<std::uint32_t> idx = gl::triangleIndices(mesh, layout == Layout::ProvokingFan);
            glGenBuffers(1, &g.ebo);
            glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ebo);
            glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(idx.size() * sizeof(std::uint32_t)), idx.data(),
                         GL_STATIC_DRAW);
            g.count = static_cast<GLsizei>(idx.size());
        }
        glBindVertexArray(0);
        gl::checkGl(N_("uploading geometry"));
        return true;
    }

    // The light data, uploaded when it changed: a uniform block, or a buffer texture.
    void uploadLights(const std::vector<PunctualLight>& lights, bool block, const std::vector<int>& shadowLayers) {
        std::vector<float> data;
        for (std::size_t i = 0; i < lights.size(); ++i) gl::packLight(lights[i], data, shadowLayers[i]);
        if (data.empty()) data.assign(24, 0.0f);  // neither may be empty
        // Bound every frame: another renderer in the same context (the viewer's split panes) may
        // have bound its own block since.
        if (block) glBindBufferBase(GL_UNIFORM_BUFFER, 0, lightBlock_);
        if (data == lightData_ && block == lightBlockUsed_) return;
        lightData_ = data;
        lightBlockUsed_ = block;
        if (block) {
            glBindBuffer(GL_UNIFORM_BUFFER, lightBlock_);
            glBufferData(GL_UNIFORM_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(), GL_DYNAMIC_DRAW);
            glBindBufferBase(GL_UNIFORM_BUFFER, 0, lightBlock_);
        } else {
#ifdef SHADELAB_GLES  // no buffer textures: a 6 × N texture, one row a light (lighting.glsl)
            glBindTexture(GL_TEXTURE_2D, lightTexture_);
            glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, 6, static_cast<GLsizei>(data.size() / 24), 0, GL_RGBA, GL_FLOAT, data.data());
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);  // complete without mipmaps
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
#else
            glBindBuffer(GL_TEXTURE_BUFFER, lightBuffer_);
            glBufferData(GL_TEXTURE_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(), GL_DYNAMIC_DRAW);
            glBindTexture(GL_TEXTURE_BUFFER, lightTexture_);
            glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, lightBuffer_);
#endif
        }
    }

    // The program for one combination, compiled the first time it is needed.
    const Program& program(const std::string& key, ShadingMode shading, const Reflection& r, const RenderSettings& rs, bool srgb,
                           bool centroid, const std::string& lightTypes, const std::string& lightColors, bool block,
                           bool positiveShininess, bool shadows, bool textured) {
        auto it = programs_.find(key);
        if (it != programs_.end()) return it->second;
        const gl::ProgramText text =
            gl::programText({shading, r, rs.twoSided, rs.viewer == Viewer::Local, srgb, centroid, lightTypes, lightColors, block,
                             positiveShininess, shadows, textured});
        const std::string& defines = text.defines;
        const std::string& shade = text.afterLibrary;
        Program p;
        p.id = gl::buildProgram(gl::kGlsl_shade_vert, gl::kGlsl_shade_frag,
                                {{kPosition, "aPosition"}, {kNormal, "aNormal"}, {kFlatP, "aFlatP"}, {kFlatN, "aFlatN"}, {kUv, "aUv"}},
                                defines, shade);
        auto loc = [&](const char* name) { return glGetUniformLocation(p.id, name); };
        p.viewProj = loc("uViewProj");
        p.model = loc("uModelMatrix");
        p.normalMatrix = loc("uNormalMatrix");
        p.eye = loc("uEye");
        p.backward = loc("uBackward");
        p.ambient = loc("uAmbient");
        p.lights = loc("uLights");
        p.lightCount = loc("uLightCount");
        p.ka = loc("uMaterial.ka");
        p.kd = loc("uMaterial.kd");
        p.ks = loc("uMaterial.ks");
        p.ke = loc("uMaterial.ke");
        p.shininess = loc("uMaterial.shininess");
        p.roughness = loc("uMaterial.roughness");
        p.lightProducts = loc("uLightProducts");
        p.base = loc("uBase");
        p.shadowMaps = loc("uShadowMaps");
        p.shadowScene = loc("uShadowScene");
        p.shadowParams = loc("uShadowParams");
        p.texture = loc("uTexture");
        if (block) {
            const GLuint index = glGetUniformBlockIndex(p.id, "LightBlock");
            if (index != GL_INVALID_INDEX) glUniformBlockBinding(p.id, index, 0);
        }
        gl::checkGl(N_("building a program"));
        return programs_.emplace(key, p).first->second;
    }

    std::optional<gl::Context> context_;  // none when drawing in the caller's context
    RenderOptions options_;
    std::vector<float> products_;
    GLuint lightBuffer_ = 0, lightTexture_ = 0, lightBlock_ = 0;
    std::vector<float> lightData_;
    bool lightBlockUsed_ = false;
    std::vector<GpuObject> objects_;
    std::map<const Texture*, GpuTexture> textures_;
    const std::vector<Vec2> noUvs_;
    std::map<std::string, Program> programs_;
    NormalCache normalCache_;
    std::unique_ptr<gl::Framebuffer> fb_;
    int fbW_ = 0, fbH_ = 0;
    std::unique_ptr<gl::ShadowMaps> shadowMaps_;
};

static_assert(static_cast<int>(ReflectionModel::Lambert) == 0 && static_cast<int>(ReflectionModel::Phong) == 1 &&
                  static_cast<int>(ReflectionModel::BlinnPhong) == 2 && static_cast<int>(ReflectionModel::CookTorrance) == 3 &&
                  static_cast<int>(ReflectionModel::OrenNayar) == 4,
              "reflection.glsl's kModel* constants follow ReflectionModel's order");
static_assert(NameTable<ReflectionModel>::entries.size() == 5,
              "a new reflection model: its kModel* constant in shaders/reflection.glsl, its branch of lightTermsProducts and, "
              "if it changes the diffuse term, of diffuseTermOnly (ifs: no warning, and no test checks the second); then the "
              "order above and this count (docs/architecture.md, \"A reflection model\")");
static_assert(static_cast<int>(ShadingMode::Flat) == 0 && static_cast<int>(ShadingMode::Gouraud) == 1 &&
                  static_cast<int>(ShadingMode::Phong) == 2,
              "shade.vert's SL_SHADING follows ShadingMode's order");

}  // namespace

std::unique_ptr<Renderer> makeGlslRenderer(const RenderOptions& options) { return std::make_unique<GlslRenderer>(options); }

GlInfo probeGl() {
    GlInfo info;
    try {
        gl::Context c(gl::Profile::Core33);
        info.available = true;
        info.vendor = c.vendor();
        info.renderer = c.renderer();
        info.version = c.version();
    } catch (const std::exception& e) {
        info.error = e.what();
    }
    return info;
}

}  // namespace shadelab
