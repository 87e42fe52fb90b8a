// shadelab/render.h — the CPU renderer.
//
// Pipeline (shaped like a GPU's; docs/rasterizer.md has the design and the measurements):
//   vertex    world-space positions and normals, clip and window positions, Gouraud colours,
//             in parallel over fixed chunks of vertices;
//   triangle  flat colours, clipping (near, far, guard band), setup in fixed point (8 sub-pixel
//             bits), back-face culling, binning into 64×64 tiles, in parallel over fixed chunks
//             of faces (each chunk's bins in submission order);
//   tiles     per tile, in parallel: a raster pass keeps the nearest triangle per pixel (test
//             "less", top-left fill rule, pixel centres) with its perspective-correct attributes,
//             then a resolve pass colours each pixel once (Phong: lit there).
// The tile stage runs SIMD kernels over 4×4 pixel blocks (Highway: AVX-512, AVX2, SSE4 or
// scalar, chosen at run time) or, with simd = "off", the scalar reference. Output is
// byte-identical for any thread count: every pixel's arithmetic is independent of the tiling and
// of which thread ran it. It is also the same on every SIMD target, and within 1/255 of the
// reference, which differs only in using libm's pow and exp.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <shadelab/image.h>
#include <shadelab/scene.h>

namespace shadelab {

/// Per-pixel identification of what was drawn (for tests and tools): the object index and the
/// global face index (faces numbered across objects in order), kNone for the background.
struct IdBuffers {
    static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
    std::vector<std::uint32_t> object, face;  ///< width·height each, row 0 at the top
};

/// What the renderer writes: the lit colour, or (to show the normals each shading mode
/// uses, Fig 10-47/48) the normal as a colour, 0.5 + 0.5·N: flat the face normal, Gouraud the
/// vertex normals interpolated (not renormalized), Phong the interpolated normal renormalized.
enum class Output { Color, Normals };

/// How a renderer runs. Each field says which backends honour it; the others ignore it.
struct RenderOptions {
    int threads = 0;            ///< cpu: worker threads; 0: one per hardware thread
    IdBuffers* ids = nullptr;   ///< cpu: if set, filled with what each pixel shows
    Output output = Output::Color;  ///< cpu (the GL backends draw colour only)
    /// cpu: the tile stage's arithmetic: "auto" (the best SIMD target of this CPU), a target of
    /// simdTargets(), or "off" (the scalar reference). Checked for every backend (an unknown
    /// target is bad input), used by cpu alone.
    std::string simd = "auto";
    /// gl, gl-fixed: draw in the GL context current on the calling thread (a window's: the
    /// viewer's) instead of creating a headless EGL one. The caller keeps that context current
    /// whenever the renderer is used or destroyed; gl-fixed needs a compatibility profile.
    bool glCurrentContext = false;
    /// cpu: read before each tile; once true, the tiles left are not drawn and render() throws
    /// Cancelled (the image is then incomplete; the renderer's next frame is whole). The flag
    /// must outlive the renderer.
    const std::atomic<bool>* cancel = nullptr;
    /// pathtrace: paths per pixel, bounces, the seed (pathtrace.h).
    int samples = 64;
    int maxDepth = 8;
    std::uint64_t seed = 1;
};

struct RenderStats {
    std::size_t triangles = 0;      ///< triangles submitted
    std::size_t rasterized = 0;     ///< after clipping and culling
    /// Where the CPU renderer's frame went, in milliseconds: scene-wide set-up, the vertex stage,
    /// the triangle stage (flat colours, setup, binning), the tiles (raster and resolve).
    double setupMs = 0.0, vertexMs = 0.0, triangleMs = 0.0, tilesMs = 0.0;
    /// gl: objects whose vertex buffers were uploaded in this frame (0 when no mesh changed).
    std::size_t uploads = 0;
    /// pathtrace: rays traced (camera, bounce and shadow rays); its BVH build is setupMs, its
    /// samples tilesMs.
    std::uint64_t rays = 0;
    /// gl: 1 when the shadow maps were rendered again in this frame (a shadow-casting light or an
    /// object moved), else 0.
    std::size_t shadowMapUpdates = 0;
    /// gl: the shadow-map layers drawn in this frame (a point or spot light's six, a directional
    /// light's one): a moved light's alone while nothing else the maps show changed.
    std::size_t shadowLayersDrawn = 0;
    /// cpu, render.shadows: the shadow queries the tile stage answered by a ray or by a shape in
    /// this frame; those a kept renderer replays from its last frame are not counted.
    std::uint64_t shadowQueries = 0;
};

/// The SIMD targets this build has and this CPU runs, best first ("avx512", "avx2", "sse4",
/// "scalar").
std::vector<std::string> simdTargets();

/// What a --simd value selects: a target name, or "off". Throws InputError for an unknown or
/// unsupported value, listing the choices.
std::string resolveSimd(std::string_view simd);

/// A CPU renderer that keeps its worker threads and its frame memory between frames: render
/// the same scene (or a changed one) again and nothing is allocated.
class CpuRenderer {
public:
    explicit CpuRenderer(const RenderOptions& options = {});
    ~CpuRenderer();
    CpuRenderer(const CpuRenderer&) = delete;
    CpuRenderer& operator=(const CpuRenderer&) = delete;

    /// Allocates and touches everything frames of `scene` need (and sizes `target`), so the
    /// first frame runs at the speed of the next ones. Optional: render() does it when needed.
    void prepare(const Scene& scene, Image& target);
    /// Renders into `target` (resized to the scene's image size if needed), one sample at each
    /// pixel centre: render.supersample is renderCpu's and Renderer::render's (supersample.h).
    void render(const Scene& scene, Image& target, RenderStats* stats = nullptr);
    /// The id buffers of the next render (nullptr: none).
    void setIdBuffers(IdBuffers* ids);

    std::string_view simd() const;  ///< the target that runs, or "off"
    int threads() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// Renders the scene on the CPU (a one-off CpuRenderer), render.supersample honoured.
Image renderCpu(const Scene& scene, const RenderOptions& options, RenderStats* stats = nullptr);

/// Number of threads `threads` means (0: hardware concurrency, at least 1).
int resolveThreads(int threads);

}  // namespace shadelab
