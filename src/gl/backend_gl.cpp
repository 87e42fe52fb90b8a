// --backend gl: OpenGL 3.3 core with the GLSL twins of the CPU shading functions.
//
// Geometry is drawn as plain triangles in world space (the CPU renderer's prepared arrays),
// one draw per object with its material and models as uniforms; lights are a buffer texture,
// so there is no limit on their number.
#include <cstddef>
#include <memory>

#include <fmt/format.h>

#include <shadelab/backend.h>

#include "gl/context.h"
#include "gl/program.h"
#include "render/prepared.h"

namespace shadelab {

namespace {

struct Vertex {
    Vec3 position, normal, flatP, flatN;
};

enum Attribute : GLuint { kPosition = 0, kNormal = 1, kFlatP = 2, kFlatN = 3 };

class GlslRenderer final : public Renderer {
public:
    explicit GlslRenderer(const RenderOptions& o) : context_(gl::Profile::Core33), options_(o) {
        program_ = gl::buildProgram(gl::kGlsl_shade_vert, gl::kGlsl_shade_frag,
                                    {{kPosition, "aPosition"}, {kNormal, "aNormal"}, {kFlatP, "aFlatP"}, {kFlatN, "aFlatN"}});
        glGenVertexArrays(1, &vao_);
        glGenBuffers(1, &vbo_);
        glGenBuffers(1, &lightBuffer_);
        glGenTextures(1, &lightTexture_);
    }

    ~GlslRenderer() override {
        fb_.reset();
        glDeleteTextures(1, &lightTexture_);
        glDeleteBuffers(1, &lightBuffer_);
        glDeleteBuffers(1, &vbo_);
        glDeleteVertexArrays(1, &vao_);
        glDeleteProgram(program_);
    }

    std::string_view name() const override { return "gl"; }

    void draw(const Scene& scene, RenderStats* stats) override {
        const detail::PreparedScene s = detail::prepareScene(scene, resolveThreads(options_.threads));
        // Plain triangles, with each face's flat-lighting point on all its vertices.
        std::vector<Vertex> vertices;
        vertices.reserve(s.triVertex.size());
        std::vector<std::pair<std::size_t, std::size_t>> ranges(s.objects.size(), {0, 0});  // first, count
        for (std::size_t t = 0; t < s.triFace.size(); ++t) {
            const std::uint32_t f = s.triFace[t];
            const bool provoking = s.flatSource == FlatSource::Provoking;
            const Vec3 fp = provoking ? s.P[s.faceLast[f]] : s.faceCentroid[f];
            const Vec3 fn = provoking ? s.N[s.faceLast[f]] : s.faceNormal[f];
            auto& r = ranges[s.faceObject[f]];
            if (r.second == 0) r.first = vertices.size();
            r.second += 3;
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t v = s.triVertex[3 * t + k];
                vertices.push_back({s.P[v], s.N[v], fp, fn});
            }
        }
        std::vector<float> lights;
        for (const auto& l : s.lights) gl::packLight(l, lights);
        if (lights.empty()) lights.assign(24, 0.0f);  // a buffer texture may not be empty

        if (!fb_ || fbW_ != s.width || fbH_ != s.height) {  // kept between frames of the same size
            fb_.reset();
            fb_ = std::make_unique<gl::Framebuffer>(s.width, s.height);
            fbW_ = s.width;
            fbH_ = s.height;
        }
        unsigned char bg[3];
        for (int c = 0; c < 3; ++c) bg[c] = toByte(s.background[c], s.srgb);
        gl::clearTo(bg);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glFrontFace(GL_CCW);
        if (s.cull == raster::Cull::Back) {
            glEnable(GL_CULL_FACE);
            glCullFace(GL_BACK);
        } else {
            glDisable(GL_CULL_FACE);
        }

        glBindVertexArray(vao_);
        glBindBuffer(GL_ARRAY_BUFFER, vbo_);
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(Vertex)), vertices.data(),
                     GL_STREAM_DRAW);
        const std::pair<GLuint, std::size_t> attrs[] = {{kPosition, offsetof(Vertex, position)},
                                                        {kNormal, offsetof(Vertex, normal)},
                                                        {kFlatP, offsetof(Vertex, flatP)},
                                                        {kFlatN, offsetof(Vertex, flatN)}};
        for (const auto& [index, offset] : attrs) {
            glEnableVertexAttribArray(index);
            glVertexAttribPointer(index, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<const void*>(offset));
        }
        glBindBuffer(GL_TEXTURE_BUFFER, lightBuffer_);
        glBufferData(GL_TEXTURE_BUFFER, static_cast<GLsizeiptr>(lights.size() * sizeof(float)), lights.data(), GL_STREAM_DRAW);
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_BUFFER, lightTexture_);
        glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, lightBuffer_);

        glUseProgram(program_);
        glUniformMatrix4fv(loc("uViewProj"), 1, GL_FALSE, &s.viewProj[0][0]);
        glUniform3fv(loc("uEye"), 1, &s.eye[0]);
        glUniform3fv(loc("uBackward"), 1, &s.backward[0]);
        glUniform1i(loc("uLocalViewer"), s.viewer == Viewer::Local);
        glUniform3fv(loc("uAmbient"), 1, &s.ambient[0]);
        glUniform1i(loc("uLights"), 0);
        glUniform1i(loc("uLightCount"), static_cast<GLint>(s.lights.size()));
        glUniform1i(loc("uTwoSided"), s.twoSided);
        glUniform1i(loc("uSrgb"), s.srgb);
        for (std::size_t i = 0; i < s.objects.size(); ++i) {
            const auto& o = s.objects[i];
            if (ranges[i].second == 0) continue;
            const Material& m = o.material;
            glUniform3fv(loc("uMaterial.ka"), 1, &m.ka[0]);
            glUniform3fv(loc("uMaterial.kd"), 1, &m.kd[0]);
            glUniform3fv(loc("uMaterial.ks"), 1, &m.ks[0]);
            glUniform3fv(loc("uMaterial.ke"), 1, &m.ke[0]);
            glUniform1f(loc("uMaterial.shininess"), m.shininess);
            glUniform1f(loc("uMaterial.roughness"), m.roughness);
            glUniform1i(loc("uModel"), static_cast<GLint>(o.reflection.model));  // same order as reflection.glsl
            glUniform1i(loc("uDistribution"), o.reflection.microfacet.distribution == Distribution::GGX ? 1 : 0);
            glUniform1i(loc("uGeometry"), o.reflection.microfacet.geometry == Geometry::Smith ? 1 : 0);
            glUniform1i(loc("uShading"), static_cast<GLint>(o.shading));  // flat 0, gouraud 1, phong 2
            glDrawArrays(GL_TRIANGLES, static_cast<GLint>(ranges[i].first), static_cast<GLsizei>(ranges[i].second));
        }
        gl::checkGl("drawing");
        glFinish();
        fbW_ = s.width;
        fbH_ = s.height;
        if (stats) {
            stats->triangles = s.triFace.size();
            stats->rasterized = s.triFace.size();
        }
    }

    void render(const Scene& scene, Image& target, RenderStats* stats) override {
        draw(scene, stats);
        gl::readImage(fbW_, fbH_, target);
    }

private:
    GLint loc(const char* name) const { return glGetUniformLocation(program_, name); }

    gl::Context context_;
    RenderOptions options_;
    GLuint program_ = 0, vao_ = 0, vbo_ = 0, lightBuffer_ = 0, lightTexture_ = 0;
    std::unique_ptr<gl::Framebuffer> fb_;
    int fbW_ = 0, fbH_ = 0;
};

static_assert(static_cast<int>(ReflectionModel::Lambert) == 0 && static_cast<int>(ReflectionModel::Phong) == 1 &&
                  static_cast<int>(ReflectionModel::BlinnPhong) == 2 && static_cast<int>(ReflectionModel::CookTorrance) == 3 &&
                  static_cast<int>(ReflectionModel::OrenNayar) == 4,
              "reflection.glsl's kModel* constants follow ReflectionModel's order");
static_assert(static_cast<int>(ShadingMode::Flat) == 0 && static_cast<int>(ShadingMode::Gouraud) == 1 &&
                  static_cast<int>(ShadingMode::Phong) == 2,
              "shade.vert's uShading follows ShadingMode's order");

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
