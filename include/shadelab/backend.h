// shadelab/backend.h — the renderers behind `--backend`: cpu (the reference), gl (OpenGL 3.3
// core, GLSL), gl-fixed (the legacy fixed-function pipeline) and pathtrace (global
// illumination, pathtrace.h). All take the same Scene and the same conventions; the GL backends
// are parity-tested against cpu.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <shadelab/image.h>
#include <shadelab/render.h>
#include <shadelab/scene.h>

namespace shadelab {

class Renderer {
public:
    virtual ~Renderer() = default;
    /// Allocates what frames of `scene` need and sizes `target`, so that the first frame runs as
    /// fast as the next ones (frame memory is allocated once and reused). Optional.
    virtual void prepare(const Scene& scene, Image& target) {
        (void)scene;
        (void)target;
    }
    /// Renders the scene into `target` (resized if needed; its storage is reused). Throws
    /// InputError for what this backend cannot express (exit 2). Honours render.supersample on
    /// every backend (supersample.h: the samples rendered by renderSamples, box-filtered here;
    /// the path tracer traces them itself).
    void render(const Scene& scene, Image& target, RenderStats* stats = nullptr);
    /// Renders a frame and keeps it: cpu in its own image, GL in its framebuffer, finished
    /// (glFinish) but not read back. What `shadelab bench` times and the viewer shows: one
    /// sample per pixel (render.supersample is render()'s).
    virtual void draw(const Scene& scene, RenderStats* stats = nullptr) = 0;
    /// Renders into a new image.
    Image render(const Scene& scene, RenderStats* stats = nullptr) {
        Image img;
        render(scene, img, stats);
        return img;
    }
    virtual std::string_view name() const = 0;
    /// GL backends: the framebuffer object that holds the last frame drawn (colour attachment
    /// 0, row 0 at the bottom, the scene's image size), to blit or read in the caller's context.
    /// 0 for cpu.
    virtual unsigned glFramebuffer() const { return 0; }

protected:
    /// One sample per pixel of the scene's image into `target`: what render() filters.
    virtual void renderSamples(const Scene& scene, Image& target, RenderStats* stats) = 0;
    /// Whether renderSamples honours render.supersample itself (the path tracer: k² times the paths).
    virtual bool supersamplesItself() const { return false; }
    /// The id buffers renderSamples fills (cpu's RenderOptions::ids), cut to the centre samples.
    virtual IdBuffers* idBuffers() const { return nullptr; }

private:
    Image samples_;  ///< a supersampled frame's samples, kept for the next
};

/// A backend as its callers see it before they make one: the one list of backends, read by
/// makeRenderer, the command line's --backend, the viewer's menu, keys, split panes and script,
/// and `shadelab info`. Each says what it cannot draw: callers ask it (check) rather than know.
struct BackendSpec {
    const char* name;    ///< as --backend spells it
    const char* label;   ///< what it is, in a word or two: "cpu (the reference)" (marked for the catalogue)
    bool live;           ///< the viewer draws it (pathtrace: refined pass by pass, off the UI thread)
    int viewerKey;       ///< the viewer's shortcut digit (0: none), and its place in the viewer's menu
    bool needsGl;        ///< needs a GL context (and a build with libepoxy)
    /// Needs desktop GL's fixed-function pipeline: a compatibility-profile context, which WebGL and
    /// a core-profile window do not offer (the viewer and the page ask this before drawing it).
    bool fixedFunction;
    bool normals;        ///< draws --output normals (the normals view is the CPU renderer's)
    /// Throws InputError naming the first thing of `scene` it cannot draw; null: every scene.
    void (*check)(const Scene& scene);
};

/// Every backend, the default (cpu) first.
std::span<const BackendSpec> backendTable();
/// The backend of that name, or nullptr.
const BackendSpec* findBackend(std::string_view name);
/// Their names, for a command line's choices (a build without GL refuses gl by name, exit 1):
/// all in the table's order, or the viewer's (live) alone in the viewer's order.
std::vector<std::string> backendNames(bool liveOnly = false);
/// "cpu, gl, gl-fixed or pathtrace" (the names above, joined for a message).
std::string backendList(bool liveOnly = false);

/// One of backendTable()'s names (pathtrace.h: RenderOptions' samples, maxDepth, seed). A GL
/// backend creates its context here: GlUnavailable (an IoError, exit 1) if there is none,
/// saying what was tried. InputError (exit 2) for an unknown name or an output it cannot draw.
/// A GL renderer that makes its own context makes it current once, when it is made: keep one
/// alive at a time (or pass RenderOptions::glCurrentContext and draw in your own).
std::unique_ptr<Renderer> makeRenderer(std::string_view backend, const RenderOptions& options);
/// Throws InputError where `backend` cannot draw `output` (the table's `normals`; makeRenderer
/// checks it, the CLI's own path-traced render too).
void checkOutput(std::string_view backend, Output output);
/// Throws InputError naming what of `scene` `backend` cannot draw (the table's `check`).
void checkDrawable(std::string_view backend, const Scene& scene);

/// Whether this build has the GL backends at all.
bool glBackendsBuilt();

/// What `shadelab info` prints about GL: vendor, renderer and version, or why there is none.
struct GlInfo {
    bool available = false;
    std::string vendor, renderer, version;
    std::string error;
};
GlInfo probeGl();

/// Throws InputError naming the first feature of the scene that fixed-function GL lacks:
/// Phong shading, reflection models other than blinn-phong and lambert, centroid flat shading,
/// more than 8 lights (area lights count as their samples), shininess or spot exponent above 128,
/// sRGB encoding.
void checkFixedFunction(const Scene& scene);

}  // namespace shadelab
