// shadelab/supersample.h — `render.supersample: k`: k × k samples per pixel, box-filtered.
//
// A supersampled render draws the scene at k·width × k·height with the same camera (the aspect,
// k·w / k·h, is w / h exactly, so the projection is the same), then gives each pixel (x, y) the
// mean of its k × k samples (k·x + i, k·y + j), 0 ≤ i, j < k. The filter works on the samples'
// 8-bit values and is exact (integer arithmetic, docs/rasterizer.md "Supersampling"):
//   linear  out = ⌊(Σ s + ⌊k²/2⌋) / k²⌋: the mean of the k² bytes, rounded half up;
//   srgb    each byte decoded to linear in 24-bit fixed point, L[b] = round(2²⁴·dec(b/255)),
//           and the pixel the largest b with k²·T[b] ≤ Σ L[s], where T[b] = round(2²⁴·dec((b − ½)/255))
//           (T[0] = 0): enc(mean) rounded to the nearest byte, half up, as toByte rounds.
// (dec is the sRGB decoding, c ≤ 0.04045 ? c/12.92 : ((c + 0.055)/1.055)^2.4.) The same for
// Output::Normals: the colours the normals are drawn as are averaged. The id buffers of a
// supersampled render are those of the sample nearest the pixel centre, (k·x + ⌊k/2⌋,
// k·y + ⌊k/2⌋): for odd k the one at the centre, for even k the lower right of the four around it.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include <shadelab/image.h>
#include <shadelab/render.h>
#include <shadelab/scene.h>

namespace shadelab {

inline constexpr int kMaxSupersample = 8;

/// The sample of a pixel's k × k block whose id buffers and probe stand for it: ⌊k/2⌋ along each
/// axis (the centre for odd k; for even k the lower right of the four samples around it).
inline constexpr int centreSample(int k) { return k / 2; }

/// The scene the samples are rendered from: image k·width × k·height, render.supersample 1.
/// Throws InputError when that image is larger than a render may be (kMaxImageSide a side,
/// kMaxImagePixels in all), or k is outside 1..kMaxSupersample.
Scene samplesScene(const Scene& scene);

/// What is wrong with the scene's render.supersample, in words (empty: nothing): k outside
/// 1..kMaxSupersample, or a samples' image larger than a render may be.
std::string supersampleProblem(const Scene& scene);
/// Throws InputError "render.supersample: <the problem>" where there is one.
void checkSupersample(const Scene& scene);

/// The box filter: `out` (samples.width / k × samples.height / k) from `samples`, as above.
void boxFilter(const Image& samples, int k, Encoding encoding, Image& out);
/// One pixel of it: the filtered value of one channel of k² samples (their bytes, any order).
std::uint8_t boxFilterValue(const std::uint8_t* samples, int count, Encoding encoding);

/// The sRGB filter's tables: L[b] = round(2²⁴·dec(b/255)), and T[b] = round(2²⁴·dec((b − ½)/255)) (T[0] = 0).
std::uint32_t srgbSampleLinear(std::uint8_t b);
std::uint32_t srgbThreshold(std::uint8_t b);

/// Keeps, of id buffers filled for the samples' image (k·width × k·height), the centre sample of each pixel.
void centreSampleIds(IdBuffers& ids, int width, int height, int k);

/// Renders `scene` as render.supersample asks: with k = 1 `renderSamples(scene, target)`; else
/// `renderSamples(samplesScene(scene), samples)`, box-filtered into `target`, and `ids` (if set,
/// and filled by renderSamples for the samples) cut down to the centre samples. `samples` is the
/// caller's, so its storage is reused between frames.
void renderSupersampled(const Scene& scene, Image& target, Image& samples, IdBuffers* ids,
                        const std::function<void(const Scene&, Image&)>& renderSamples);

}  // namespace shadelab
