// shadelab/pathtrace.h — a Monte Carlo path tracer over the same scene files: the global
// illumination reference the local model is compared with (`--backend pathtrace`).
//
// What it computes (docs/pathtrace.md has the equations and the conversion from the local
// model's units):
//   - surfaces scatter with the energy-conserving BRDFs of bsdf.h, from the material and the
//     reflection model the local model would use; both sides of a face reflect; Ke is emitted
//     radiance, from both sides;
//   - point, spot and directional lights are delta lights of radiant intensity π·Id (so a point
//     light's direct lighting of a Lambert surface, Kd/π·π·Id·f_att·f_spot·cos θ, is the local
//     model's diffuse term), with the local model's f_att and f_spot; an area light is a real
//     emitting parallelogram (the side edge_u × edge_v faces) of radiance π·Id/area, the
//     inverse-square law of its points replacing `attenuation`;
//   - no ambient terms (Ka·Ia, Ka·A): the light reflected between surfaces is what they stood in
//     for; Ia and Is are not used (a light has one colour, Id);
//   - camera rays that miss show image.background; rays that leave the scene later carry nothing.
// Lights are sampled at every vertex (next-event estimation), area lights combined with BRDF
// sampling by multiple importance sampling (power heuristic); Russian roulette after a few
// bounces. Every pixel's samples use random numbers drawn from (seed, pixel, sample) alone and
// are summed in sample order, so the image is the same for any thread count.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <functional>

#include <shadelab/image.h>
#include <shadelab/scene.h>

namespace shadelab {

struct PathTraceSettings {
    int samples = 64;        ///< paths per pixel
    int maxDepth = 8;        ///< bounces: 1 is direct lighting only (plus what the camera sees emitting)
    int rouletteDepth = 3;   ///< Russian roulette from this bounce on
    std::uint64_t seed = 1;  ///< the same seed gives the same image
    int threads = 0;         ///< 0: one per hardware thread
    bool jitter = true;      ///< each sample at a random point of its pixel (false: the pixel centre)
    /// Rays traced 16 at a time (Embree's packets, where this build has them: a batch's camera
    /// rays, then its bounce rays round by round, and its shadow rays) or one at a time: the same
    /// answers, so the same image either way.
    bool packets = true;
    /// Called on the calling thread after each pass over the image with the samples per pixel
    /// done so far, the total, and the seconds spent.
    std::function<void(int done, int total, double seconds)> progress;
};

struct PathTraceStats {
    std::uint64_t cameraRays = 0, bounceRays = 0, shadowRays = 0;
    double buildMs = 0.0;  ///< the BVH and the per-object tables
    double traceMs = 0.0;  ///< the samples
    std::uint64_t rays() const { return cameraRays + bounceRays + shadowRays; }
    double mraysPerSecond() const { return traceMs > 0.0 ? static_cast<double>(rays()) / (traceMs * 1e3) : 0.0; }
};

/// Renders the scene: each pixel the mean of `samples` path estimates of the radiance reaching
/// the camera through it; with render.supersample k, of k × k sub-pixels' `samples` each (each
/// traced as the pixel of a k× larger image: k² times the paths). Throws InputError for settings
/// out of range.
LinearImage pathTrace(const Scene& scene, const PathTraceSettings& settings, PathTraceStats* stats = nullptr);

/// A path-traced image refined pass by pass (the viewer's live pane): after n samples per pixel
/// in all, image() is pathTrace's with settings.samples = n, bit for bit, however the n were
/// split into passes (each pixel's estimates are summed in sample order). It holds its own copy
/// of the scene; settings.samples and progress are not used.
class PathTracer {
public:
    /// Builds the tracer's BVH and tables. Throws InputError for settings out of range.
    PathTracer(Scene scene, const PathTraceSettings& settings);
    ~PathTracer();
    PathTracer(const PathTracer&) = delete;
    PathTracer& operator=(const PathTracer&) = delete;

    /// Traces n more samples of every pixel, on the settings' threads. With `cancel` set (by
    /// another thread) the pass stops early and returns false: its sums are then a mixture, and
    /// the tracer adds nothing more (a new one is made for the next image).
    bool addSamples(int n, const std::atomic<bool>* cancel = nullptr);
    /// Traces the next sample of every pixel tile by tile for about `budgetMs` milliseconds
    /// (at least one tile a worker), then returns: true when that finished the pass (samples()
    /// one more), false while tiles remain (the next call goes on from there) — a pass in
    /// steps, for a caller with no thread to spare (the page). Take image() or encoded() when it
    /// returns true (while a pass is part done its tiles are in the sums, not yet in the count);
    /// addSamples finishes a pass begun here first.
    bool advance(double budgetMs);
    /// The samples per pixel so far.
    int samples() const;
    /// The mean of the samples so far (black before the first).
    LinearImage image() const;
    /// image() encoded as the scene's render.encoding says (encodeImage), on the tracer's threads
    /// (so from the thread that adds the samples, not while a pass runs).
    Image encoded() const;
    PathTraceStats stats() const;
    const Scene& scene() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// The radiance of an area light's parallelogram: π·Id / |edge_u × edge_v|.
Rgb areaLightRadiance(const AreaLight& light);

/// Encodes radiance as the local model's pixels are: clamp to [0, 1], sRGB or linear, 8 bits.
Image encodeImage(const LinearImage& image, Encoding encoding);

}  // namespace shadelab
