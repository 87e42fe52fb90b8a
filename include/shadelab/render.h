// shadelab/render.h — the CPU renderer.
//
// Pipeline (shaped like a GPU's, so binning, threads and SIMD slot in without a rewrite):
//   prepare   world-space vertices, punctual lights, per-vertex (Gouraud) and per-face (flat)
//             colours;
//   geometry  clip-space transform, clipping (near, far, guard band), triangle setup in
//             fixed point (8 sub-pixel bits), back-face culling, binning into 64×64 tiles;
//   tiles     per tile, in parallel: a depth pass keeps the nearest triangle per pixel
//             (test "less", top-left fill rule, pixel centres), then each visible pixel is
//             shaded once (perspective-correct attributes).
// Output is byte-identical for any thread count: every pixel's arithmetic is independent of
// the tiling and of which thread ran it.
#pragma once

#include <cstdint>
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

struct RenderOptions {
    int threads = 0;            ///< 0: one per hardware thread
    IdBuffers* ids = nullptr;   ///< if set, filled with what each pixel shows
    Output output = Output::Color;
};

struct RenderStats {
    std::size_t triangles = 0;      ///< triangles submitted
    std::size_t rasterized = 0;     ///< after clipping and culling
};

/// Renders the scene on the CPU.
Image renderCpu(const Scene& scene, const RenderOptions& options, RenderStats* stats = nullptr);

/// Number of threads `threads` means (0: hardware concurrency, at least 1).
int resolveThreads(int threads);

}  // namespace shadelab
