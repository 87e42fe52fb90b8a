#include <shadelab/backend.h>
#include <shadelab/export.h>

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include <shadelab/error.h>
#include <shadelab/pathtrace.h>
#include <shadelab/supersample.h>

#include <shadelab/i18n_format.h>

namespace shadelab {

namespace {

class CpuBackend final : public Renderer {
public:
    explicit CpuBackend(const RenderOptions& o) : renderer_(o), ids_(o.ids) {}
    void prepare(const Scene& scene, Image& target) override {
        renderer_.prepare(scene, target);
        renderer_.prepare(scene, own_);
    }
    void draw(const Scene& scene, RenderStats* stats) override { renderer_.render(scene, own_, stats); }
    std::string_view name() const override { return "cpu"; }

protected:
    void renderSamples(const Scene& scene, Image& target, RenderStats* stats) override { renderer_.render(scene, target, stats); }
    IdBuffers* idBuffers() const override { return ids_; }

private:
    CpuRenderer renderer_;
    IdBuffers* ids_;
    Image own_;
};

// The path tracer behind the Renderer interface: each frame traced afresh (its BVH included).
class PathTraceBackend final : public Renderer {
public:
    explicit PathTraceBackend(const RenderOptions& o) {
        settings_.samples = o.samples;
        settings_.maxDepth = o.maxDepth;
        settings_.seed = o.seed;
        settings_.threads = o.threads;
    }
    void draw(const Scene& scene, RenderStats* stats) override { own_ = trace(scene, stats); }
    std::string_view name() const override { return "pathtrace"; }
    const PathTraceStats& lastStats() const { return last_; }

protected:
    void renderSamples(const Scene& scene, Image& target, RenderStats* stats) override {
        target = encodeImage(trace(scene, stats), scene.render.encoding);
    }
    bool supersamplesItself() const override { return true; }

private:
    LinearImage trace(const Scene& scene, RenderStats* stats) {
        LinearImage img = pathTrace(scene, settings_, &last_);
        if (stats) {
            *stats = {};
            for (const Object& o : scene.objects) stats->triangles += o.mesh.triangleCount();
            stats->setupMs = last_.buildMs;
            stats->tilesMs = last_.traceMs;
            stats->rays = last_.rays();
        }
        return img;
    }
    PathTraceSettings settings_;
    PathTraceStats last_;
    LinearImage own_;
};

}  // namespace

void Renderer::render(const Scene& scene, Image& target, RenderStats* stats) {
    if (supersamplesItself()) {
        checkSupersample(scene);
        renderSamples(scene, target, stats);
        return;
    }
    renderSupersampled(scene, target, samples_, idBuffers(),
                       [&](const Scene& s, Image& img) { renderSamples(s, img, stats); });
}

#ifdef SHADELAB_WITH_GL
std::unique_ptr<Renderer> makeGlslRenderer(const RenderOptions& options);
std::unique_ptr<Renderer> makeFixedRenderer(const RenderOptions& options);
bool glBackendsBuilt() { return true; }
#else
bool glBackendsBuilt() { return false; }
GlInfo probeGl() { return {false, "", "", "", "this build has no OpenGL backends (built without libepoxy)"}; }
std::string exportProblem(const Scene&, ExportKind) { return tr("this build has no OpenGL backends (built without libepoxy)"); }
std::string exportProgram(const Scene&, const ExportOptions&) {
    throw IoError(tr("export: this build has no OpenGL backends (built without libepoxy), and so no shaders to export"));
}
#endif

std::span<const BackendSpec> backendTable() {
    static const BackendSpec table[] = {
        {"cpu", N_("the reference"), true, 2, false, false, true, nullptr},
        {"gl", N_("GLSL"), true, 1, true, false, false, nullptr},
        {"gl-fixed", N_("fixed-function"), true, 3, true, true, false, checkFixedFunction},
        {"pathtrace", N_("path traced"), true, 4, false, false, false, nullptr},
    };
    return table;
}

const BackendSpec* findBackend(std::string_view name) {
    for (const BackendSpec& b : backendTable())
        if (name == b.name) return &b;
    return nullptr;
}

std::vector<std::string> backendNames(bool liveOnly) {
    std::vector<const BackendSpec*> chosen;
    for (const BackendSpec& b : backendTable())
        if (!liveOnly || b.live) chosen.push_back(&b);
    if (liveOnly) std::stable_sort(chosen.begin(), chosen.end(), [](auto* a, auto* b) { return a->viewerKey < b->viewerKey; });
    std::vector<std::string> out;
    for (const BackendSpec* b : chosen) out.push_back(b->name);
    return out;
}

std::string backendList(bool liveOnly) {
    const std::vector<std::string> n = backendNames(liveOnly);
    std::string out;
    for (std::size_t i = 0; i < n.size(); ++i) out += (i == 0 ? "" : i + 1 == n.size() ? tr(" or ") : ", ") + n[i];
    return out;
}

void checkOutput(std::string_view backend, Output output) {
    const BackendSpec* b = findBackend(backend);
    if (output == Output::Normals && b && !b->normals)
        throw InputError(trf("--output normals: backend '{}' draws the lit colour only; the normals view is the CPU renderer's "
                             "(use --backend cpu)", backend));
}

void checkDrawable(std::string_view backend, const Scene& scene) {
    if (const BackendSpec* b = findBackend(backend); b && b->check) b->check(scene);
}

std::unique_ptr<Renderer> makeRenderer(std::string_view backend, const RenderOptions& options) {
    const BackendSpec* spec = findBackend(backend);
    if (!spec) throw InputError(trf("unknown backend '{}'; expected {}", backend, backendList()));
    checkOutput(backend, options.output);
    if (backend == "cpu") return std::make_unique<CpuBackend>(options);
    if (backend == "pathtrace") return std::make_unique<PathTraceBackend>(options);
#ifdef SHADELAB_WITH_GL
    if (backend == "gl") return makeGlslRenderer(options);
#ifdef __EMSCRIPTEN__
    if (backend == "gl-fixed") throw IoError(tr("backend 'gl-fixed' needs desktop OpenGL's fixed-function pipeline, which WebGL does not have"));
#else
    if (backend == "gl-fixed") return makeFixedRenderer(options);
#endif
#else
    if (spec->needsGl) throw IoError(trf("backend '{}' is not in this build (built without libepoxy); use --backend cpu", backend));
#endif
    throw std::logic_error(fmt::format("makeRenderer: backend '{}' is in the table but not made here", backend));
}

void checkFixedFunction(const Scene& scene) {
    auto lacks = [](const std::string& what) {
        throw InputError(trf("--backend gl-fixed: fixed-function GL has no {}", what));
    };
    if (scene.render.encoding == Encoding::Srgb) lacks(tr("sRGB output encoding (use render.encoding \"linear\")"));
    if (scene.render.shadows) lacks(tr("shadows (render.shadows: use --backend cpu)"));
    std::size_t lights = 0;
    for (const Light& l : scene.lights) {
        if (const auto* a = std::get_if<AreaLight>(&l)) lights += static_cast<std::size_t>(a->samplesU * a->samplesV);
        else ++lights;
        if (const auto* s = std::get_if<SpotLight>(&l); s && s->exponent > 128.0f)
            lacks(trf("spot exponent above 128 (GL_SPOT_EXPONENT is in [0, 128]; the scene has {})", s->exponent));
    }
    if (lights > 8)
        lacks(trf("more than 8 lights (GL_MAX_LIGHTS is 8; the scene has {}, area lights counting as their samples)",
                          lights));
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const Object& o = scene.objects[i];
        const ShadingMode shading = o.shading.value_or(scene.render.shading);
        const ReflectionModel model = o.reflection.value_or(scene.render.reflection);
        const std::string who = fmt::format(" (objects.{})", i);
        if (o.texture && o.mesh.uvs.size() == o.mesh.positions.size())
            lacks(tr("per-pixel Kd from a texture: GL_MODULATE would scale the whole lit colour, ambient and emission too"
                     " (use --backend gl or cpu)") + who);
        if (shading == ShadingMode::Phong)
            lacks(tr("Phong shading: it lights vertices only (use --shading gouraud or flat)") + who);
        if (shading == ShadingMode::Flat && scene.render.flatSource == FlatSource::Centroid)
            lacks(tr("centroid flat shading: glShadeModel(GL_FLAT) takes the provoking vertex's colour "
                     "(set render.flat_source to \"provoking\")") + who);
        if (model != ReflectionModel::BlinnPhong && model != ReflectionModel::Lambert)
            lacks(trf("'{}' reflection: its specular term is Blinn's (use blinn-phong or lambert){}",
                              toString(model), who));
        if (model == ReflectionModel::BlinnPhong && o.material.shininess > 128.0f)
            lacks(trf("shininess above 128 (GL_SHININESS is in [0, 128]; objects.{} has {})", i, o.material.shininess));
    }
}

}  // namespace shadelab
