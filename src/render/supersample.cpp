// render.supersample: the samples' scene, the exact box filter, the centre samples' ids
// (shadelab/supersample.h).
#include <shadelab/supersample.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include <shadelab/error.h>

#include "util/i18n_text.h"

namespace shadelab {

namespace {

double decodeSrgb(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

constexpr double kFixed = 16777216.0;  // 2^24

struct SrgbTables {
    std::array<std::uint32_t, 256> linear{}, threshold{};
    SrgbTables() {
        for (int b = 0; b < 256; ++b) {
            linear[static_cast<std::size_t>(b)] = static_cast<std::uint32_t>(std::lround(kFixed * decodeSrgb(b / 255.0)));
            threshold[static_cast<std::size_t>(b)] =
                b == 0 ? 0u : static_cast<std::uint32_t>(std::lround(kFixed * decodeSrgb((b - 0.5) / 255.0)));
        }
    }
};

const SrgbTables& srgbTables() {
    static const SrgbTables tables;
    return tables;
}

}  // namespace

std::uint32_t srgbSampleLinear(std::uint8_t b) { return srgbTables().linear[b]; }
std::uint32_t srgbThreshold(std::uint8_t b) { return srgbTables().threshold[b]; }

std::string supersampleProblem(const Scene& scene) {
    const int k = scene.render.supersample;
    if (k < 1 || k > kMaxSupersample)
        return fillFields(i18n::tr("expected an integer from 1 to {}, got {}"), {std::to_string(kMaxSupersample), std::to_string(k)});
    const long long w = static_cast<long long>(scene.image.width) * k, h = static_cast<long long>(scene.image.height) * k;
    if (w > kMaxImageSide || h > kMaxImageSide || w * h > kMaxImagePixels)
        return fillFields(i18n::tr("{} × {} samples a pixel of a {}×{} image are {}×{} samples, more than a render may have ({} a "
                                   "side, {} in all)"),
                          {std::to_string(k), std::to_string(k), std::to_string(scene.image.width), std::to_string(scene.image.height),
                           std::to_string(w), std::to_string(h), std::to_string(kMaxImageSide), std::to_string(kMaxImagePixels)});
    return {};
}

void checkSupersample(const Scene& scene) {
    if (const std::string problem = supersampleProblem(scene); !problem.empty())
        throw InputError("render.supersample: " + problem);
}

Scene samplesScene(const Scene& scene) {
    checkSupersample(scene);
    Scene s = scene;
    s.image.width *= scene.render.supersample;
    s.image.height *= scene.render.supersample;
    s.render.supersample = 1;
    return s;
}

std::uint8_t boxFilterValue(const std::uint8_t* samples, int count, Encoding encoding) {
    const auto n = static_cast<std::uint64_t>(count);
    std::uint64_t sum = 0;
    if (encoding == Encoding::Linear) {
        for (int i = 0; i < count; ++i) sum += samples[i];
        return static_cast<std::uint8_t>((sum + n / 2) / n);
    }
    const SrgbTables& t = srgbTables();
    for (int i = 0; i < count; ++i) sum += t.linear[samples[i]];
    // The largest b with n·T[b] ≤ Σ: as T[b] is an integer, T[b] ≤ ⌊Σ / n⌋.
    const std::uint64_t q = sum / n;
    const auto it = std::upper_bound(t.threshold.begin(), t.threshold.end(), q,
                                     [](std::uint64_t v, std::uint32_t th) { return v < th; });
    return static_cast<std::uint8_t>((it - t.threshold.begin()) - 1);
}

void boxFilter(const Image& samples, int k, Encoding encoding, Image& out) {
    const int W = samples.width / k, H = samples.height / k;
    out.width = W;
    out.height = H;
    out.rgb.resize(static_cast<std::size_t>(W) * H * 3);
    std::array<std::uint8_t, kMaxSupersample * kMaxSupersample> block{};
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            for (int c = 0; c < 3; ++c) {
                int n = 0;
                for (int j = 0; j < k; ++j)
                    for (int i = 0; i < k; ++i) block[static_cast<std::size_t>(n++)] = samples.pixel(k * x + i, k * y + j)[c];
                out.pixel(x, y)[c] = boxFilterValue(block.data(), n, encoding);
            }
}

void centreSampleIds(IdBuffers& ids, int width, int height, int k) {
    const int c = centreSample(k);
    const std::size_t W = static_cast<std::size_t>(width) * k;
    IdBuffers out;
    out.object.resize(static_cast<std::size_t>(width) * height);
    out.face.resize(out.object.size());
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const std::size_t from = static_cast<std::size_t>(k * y + c) * W + static_cast<std::size_t>(k * x + c);
            const std::size_t to = static_cast<std::size_t>(y) * width + x;
            out.object[to] = ids.object[from];
            out.face[to] = ids.face[from];
        }
    ids = std::move(out);
}

void renderSupersampled(const Scene& scene, Image& target, Image& samples, IdBuffers* ids,
                        const std::function<void(const Scene&, Image&)>& renderSamples) {
    const int k = scene.render.supersample;
    if (k == 1) {
        renderSamples(scene, target);
        return;
    }
    renderSamples(samplesScene(scene), samples);
    boxFilter(samples, k, scene.render.encoding, target);
    if (ids && ids->object.size() == static_cast<std::size_t>(samples.width) * samples.height)
        centreSampleIds(*ids, scene.image.width, scene.image.height, k);
}

}  // namespace shadelab
