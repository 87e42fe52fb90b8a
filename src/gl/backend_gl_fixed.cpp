// --backend gl-fixed: the chapter's "GL lighting parameters" as GL 1.x programs set them.
//
// This is the textbook way to light a scene in OpenGL: load the projection and the camera,
// give each light its colours and position (glLight*), set the lighting model (glLightModel*),
// then for each object its material (glMaterial*), its shading model (glShadeModel) and its
// transform, and draw. GL does the rest per vertex: eq. 10.7 with Blinn's specular, in eye
// space, clamped, then interpolated (GL_SMOOTH) or taken from the provoking vertex (GL_FLAT).
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <glm/gtc/type_ptr.hpp>

#include <shadelab/backend.h>
#include <shadelab/i18n.h>

#include "gl/context.h"
#include "gl/program.h"

namespace shadelab {

namespace {

void glColor4(GLenum light, GLenum pname, Rgb c) {
    const GLfloat v[4] = {c.r, c.g, c.b, 1.0f};
    glLightfv(light, pname, v);
}

void glMaterial4(GLenum pname, Rgb c) {
    const GLfloat v[4] = {c.r, c.g, c.b, 1.0f};
    glMaterialfv(GL_FRONT_AND_BACK, pname, v);
}

// One light as fixed-function GL describes it. Called with the camera's view matrix on the
// modelview stack: GL transforms GL_POSITION and GL_SPOT_DIRECTION by it at this moment, so
// world-space values become eye-space ones (GL 2.1 §2.14.2).
void setLight(GLenum id, const PunctualLight& l) {
    glEnable(id);
    glColor4(id, GL_AMBIENT, l.color.ia);
    glColor4(id, GL_DIFFUSE, l.color.id);
    glColor4(id, GL_SPECULAR, l.color.is);
    switch (l.type) {
        case PunctualLight::Type::Directional: {
            // w = 0: a direction towards the light (ours is the way the light travels).
            const GLfloat towards[4] = {-l.direction.x, -l.direction.y, -l.direction.z, 0.0f};
            glLightfv(id, GL_POSITION, towards);
            glLightf(id, GL_SPOT_CUTOFF, 180.0f);
            return;
        }
        case PunctualLight::Type::Point:
        case PunctualLight::Type::Spot:
            break;
    }
    const GLfloat position[4] = {l.position.x, l.position.y, l.position.z, 1.0f};
    glLightfv(id, GL_POSITION, position);
    glLightf(id, GL_CONSTANT_ATTENUATION, l.attenuation.a);
    glLightf(id, GL_LINEAR_ATTENUATION, l.attenuation.b);
    glLightf(id, GL_QUADRATIC_ATTENUATION, l.attenuation.c);
    if (l.type == PunctualLight::Type::Spot && l.hasCone) {
        glLightfv(id, GL_SPOT_DIRECTION, glm::value_ptr(l.direction));
        glLightf(id, GL_SPOT_CUTOFF, l.cutoff);
        glLightf(id, GL_SPOT_EXPONENT, l.exponent);
    } else {
        glLightf(id, GL_SPOT_CUTOFF, 180.0f);  // no cone (a point light, or a spot with a cutoff of 180°)
    }
}

class FixedRenderer final : public Renderer {
public:
    explicit FixedRenderer(const RenderOptions& o) : options_(o) {
        if (!o.glCurrentContext) context_.emplace(gl::Profile::Compatibility);
    }
    ~FixedRenderer() override {
        for (Geometry& g : objects_) {
            if (g.vbo) glDeleteBuffers(1, &g.vbo);
            if (g.ebo) glDeleteBuffers(1, &g.ebo);
        }
    }
    unsigned glFramebuffer() const override { return fb_ ? fb_->id() : 0; }
    std::string_view name() const override { return "gl-fixed"; }

    void draw(const Scene& scene, RenderStats* stats) override {
        checkFixedFunction(scene);
        const int W = scene.image.width, H = scene.image.height;
        if (!fb_ || fbW_ != W || fbH_ != H) {  // kept between frames of the same size
            fb_.reset();
            fb_ = std::make_unique<gl::Framebuffer>(W, H);
            fbW_ = W;
            fbH_ = H;
        }
        fb_->bind();
        unsigned char bg[3];
        for (int c = 0; c < 3; ++c) bg[c] = toByte(scene.image.background[c], false);
        gl::beginFrameState();  // a caller's context may have left blending or the scissor on
        gl::clearTo(bg);
        glDisable(GL_TEXTURE_2D);
        glUseProgram(0);
        glBindVertexArray(0);
        glBindBuffer(GL_ARRAY_BUFFER, 0);

        // The camera.
        glMatrixMode(GL_PROJECTION);
        glLoadMatrixf(glm::value_ptr(projectionMatrix(scene.camera, static_cast<float>(W) / static_cast<float>(H))));
        glMatrixMode(GL_MODELVIEW);
        glLoadMatrixf(glm::value_ptr(viewMatrix(scene.camera)));

        // The lights and the lighting model.
        glEnable(GL_LIGHTING);
        const std::vector<PunctualLight> lights = expandLights(scene.lights);
        for (std::size_t i = 0; i < lights.size(); ++i) setLight(GL_LIGHT0 + static_cast<GLenum>(i), lights[i]);
        for (std::size_t i = lights.size(); i < 8; ++i) glDisable(GL_LIGHT0 + static_cast<GLenum>(i));
        const GLfloat ambient[4] = {scene.ambient.r, scene.ambient.g, scene.ambient.b, 1.0f};
        glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
        glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, scene.render.viewer == Viewer::Local ? GL_TRUE : GL_FALSE);
        glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, scene.render.twoSided ? GL_TRUE : GL_FALSE);

        glEnable(GL_NORMALIZE);  // scaled objects: renormalize transformed normals
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glFrontFace(GL_CCW);
        if (scene.render.cullBackfaces) {
            glEnable(GL_CULL_FACE);
            glCullFace(GL_BACK);
        } else {
            glDisable(GL_CULL_FACE);
        }

        std::size_t triangles = 0;
        for (const Object& o : scene.objects) {
            const Material& m = o.material;
            const bool lambert = o.reflection.value_or(scene.render.reflection) == ReflectionModel::Lambert;
            glMaterial4(GL_AMBIENT, m.ka);
            glMaterial4(GL_DIFFUSE, m.kd);
            glMaterial4(GL_SPECULAR, lambert ? Rgb(0.0f) : m.ks);  // Lambert: no specular term
            glMaterial4(GL_EMISSION, m.ke);
            glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, m.shininess);
            const bool flat = o.shading.value_or(scene.render.shading) == ShadingMode::Flat;
            glShadeModel(flat ? GL_FLAT : GL_SMOOTH);

            // Triangles in object space, each face as a fan, kept in buffers while the mesh is
            // unchanged. For GL_FLAT the fan turns round the face's last corner, so that corner
            // is every triangle's provoking (last) vertex.
            const std::size_t i = static_cast<std::size_t>(&o - scene.objects.data());
            if (objects_.size() <= i) objects_.resize(i + 1);
            Geometry& g = objects_[i];
            const std::vector<Vec3>& normals = o.mesh.normals.size() == o.mesh.positions.size()
                                                   ? o.mesh.normals
                                                   : normalCache_.normalsFor(i, o.mesh, scene.render.normalWeighting);
            ensureGeometry(g, o.mesh, normals, flat);
            triangles += g.vertices / 3;

            const Mat4 model = modelMatrix(o.transform);
            // A mirroring matrix turns the winding round on screen: front faces are then the
            // clockwise ones, and lighting's sides follow them (as the cpu renderer's setup).
            glFrontFace(mirrors(model) ? GL_CW : GL_CCW);
            glPushMatrix();
            glMultMatrixf(glm::value_ptr(model));
            glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
            glEnableClientState(GL_VERTEX_ARRAY);
            glEnableClientState(GL_NORMAL_ARRAY);
            glVertexPointer(3, GL_FLOAT, 6 * sizeof(float), nullptr);
            glNormalPointer(GL_FLOAT, 6 * sizeof(float), reinterpret_cast<const void*>(3 * sizeof(float)));
            glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ebo);
            glDrawElements(GL_TRIANGLES, g.vertices, GL_UNSIGNED_INT, nullptr);
            glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
            glDisableClientState(GL_NORMAL_ARRAY);
            glDisableClientState(GL_VERTEX_ARRAY);
            glBindBuffer(GL_ARRAY_BUFFER, 0);
            glPopMatrix();
        }
        glFrontFace(GL_CCW);
        gl::checkGl(N_("fixed-function drawing"));
        glFinish();
        if (stats) stats->triangles = stats->rasterized = triangles;
    }

protected:
    void renderSamples(const Scene& scene, Image& target, RenderStats* stats) override {
        draw(scene, stats);
        fb_->bind();
        gl::readImage(fbW_, fbH_, target);
    }

public:

private:
    // An object's triangles on the GPU (position, normal per vertex), and what they were built from.
    struct Geometry {
        std::vector<Vec3> positions, normals;
        std::vector<std::uint32_t> corners, faceStart;
        bool flat = false;
        GLuint vbo = 0, ebo = 0;
        GLsizei vertices = 0;  // indices: three a triangle
    };

    // Rebuilds the object's buffer when its mesh, normals or shading model changed.
    static void ensureGeometry(Geometry& g, const Mesh& mesh, const std::vector<Vec3>& normals, bool flat) {
        if (g.vbo && g.flat == flat && g.positions == mesh.positions && g.normals == normals && g.corners == mesh.corners &&
            g.faceStart == mesh.faceStart)
            return;
        g.positions = mesh.positions;
        g.normals = normals;
        g.corners = mesh.corners;
        g.faceStart = mesh.faceStart;
        g.flat = flat;
        // Shared vertices (position, normal) and each triangle's three indices: the arrays a GL 1.x
        // program draws with glDrawElements (and `shadelab export --gl-fixed` writes), so that both
        // reach GL's vertex stage in the same order.
        std::vector<float> v;
        v.reserve(6 * mesh.positions.size());
        for (std::size_t i = 0; i < mesh.positions.size(); ++i)
            v.insert(v.end(), {mesh.positions[i].x, mesh.positions[i].y, mesh.positions[i].z, normals[i].x, normals[i].y, normals[i].z});
        const std::vector<std::uint32_t> idx = gl::triangleIndices(mesh, flat);
        if (!g.vbo) glGenBuffers(1, &g.vbo);
        if (!g.ebo) glGenBuffers(1, &g.ebo);
        glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(float)), v.data(), GL_STATIC_DRAW);
        glBindBuffer(GL_ARRAY_BUFFER, 0);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ebo);
        glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(idx.size() * sizeof(std::uint32_t)), idx.data(), GL_STATIC_DRAW);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
        g.vertices = static_cast<GLsizei>(idx.size());
        gl::checkGl(N_("uploading geometry"));
    }

    std::optional<gl::Context> context_;
    std::vector<Geometry> objects_;
    NormalCache normalCache_;  // none when drawing in the caller's context
    RenderOptions options_;
    std::unique_ptr<gl::Framebuffer> fb_;
    int fbW_ = 0, fbH_ = 0;
};

}  // namespace

std::unique_ptr<Renderer> makeFixedRenderer(const RenderOptions& options) { return std::make_unique<FixedRenderer>(options); }

}  // namespace shadelab
