#include <shadelab/render.h>

#include <limits>

#include "render/pipeline.h"
#include "render/prepared.h"
#include "util/parallel.h"

namespace shadelab {

int resolveThreads(int threads) {
    if (threads > 0) return threads;
    const unsigned hw = std::thread::hardware_concurrency();
    return hw > 0 ? static_cast<int>(hw) : 1;
}

using detail::PreparedScene;
using raster::ScreenTriangle;

namespace detail {

std::vector<ScreenTriangle> setupTriangles(const PreparedScene& s, int threads) {
    const std::size_t nt = s.triFace.size();
    std::vector<Vec4> clip(s.P.size());
    detail::parallelFor(s.P.size(), threads, 4096, [&](std::size_t b, std::size_t e) {
        for (std::size_t v = b; v < e; ++v) clip[v] = s.viewProj * Vec4(s.P[v], 1.0f);
    });
    const std::size_t grain = 2048;
    const std::size_t chunks = (nt + grain - 1) / grain;
    std::vector<std::vector<ScreenTriangle>> perChunk(chunks);
    const float guard = raster::guardBand(s.width, s.height);
    detail::parallelFor(chunks, threads, 1, [&](std::size_t cb, std::size_t ce) {
        for (std::size_t c = cb; c < ce; ++c) {
            auto& out = perChunk[c];
            for (std::size_t t = c * grain; t < std::min(nt, (c + 1) * grain); ++t) {
                const std::array<Vec4, 3> v{clip[s.triVertex[3 * t]], clip[s.triVertex[3 * t + 1]],
                                            clip[s.triVertex[3 * t + 2]]};
                std::array<raster::ClipVertex, raster::kMaxClipVertices> poly;
                const int n = raster::clipTriangle(v, guard, poly);
                for (int k = 1; k + 1 < n; ++k) {  // fan over the clipped polygon
                    ScreenTriangle st;
                    if (raster::setupTriangle({poly[0], poly[k], poly[k + 1]}, s.width, s.height, s.cull,
                                              static_cast<std::uint32_t>(t), st))
                        out.push_back(st);
                }
            }
        }
    });
    std::vector<ScreenTriangle> all;
    for (auto& c : perChunk) all.insert(all.end(), c.begin(), c.end());
    return all;
}

Vec3 pixelWeights(const ScreenTriangle& t, int x, int y) {
    const std::int64_t px = x * raster::kSubpixelOne + raster::kSubpixelOne / 2;
    const std::int64_t py = y * raster::kSubpixelOne + raster::kSubpixelOne / 2;
    const Vec3 l = raster::screenWeights(t, t.A[0] * px + t.B[0] * py + t.C[0], t.A[1] * px + t.B[1] * py + t.C[1],
                                         t.A[2] * px + t.B[2] * py + t.C[2]);
    return raster::perspectiveWeights(t, l);
}

std::optional<PixelHit> visibleAt(const std::vector<ScreenTriangle>& tris, int x, int y) {
    float depth = 1.0f;
    std::optional<PixelHit> hit;
    for (std::uint32_t i = 0; i < tris.size(); ++i) {
        const ScreenTriangle& t = tris[i];
        raster::forEachCoveredPixel(t, x, y, x, y, [&](int, int, auto e0, auto e1, auto e2) {
            const float z = raster::interpolateDepth(t, raster::screenWeights(t, e0, e1, e2));
            if (depthPasses(z, depth)) {
                depth = z;
                hit = PixelHit{i, Vec3(0.0f)};
            }
        });
    }
    if (hit) hit->weights = pixelWeights(tris[hit->index], x, y);
    return hit;
}

SurfacePoint phongSurface(const PreparedScene& s, const ScreenTriangle& t, Vec3 b) {
    const std::uint32_t* v = &s.triVertex[3 * t.id];
    const Vec3 P = b.x * s.P[v[0]] + b.y * s.P[v[1]] + b.z * s.P[v[2]];
    Vec3 N = b.x * s.N[v[0]] + b.y * s.N[v[1]] + b.z * s.N[v[2]];
    const float len = glm::length(N);
    N = len > 0.0f ? N / len : s.faceNormal[s.triFace[t.id]];  // renormalized per pixel
    if (sideOf(s, t) == 1) N = -N;
    return {P, N, s.viewVector(P)};
}

}  // namespace detail

namespace {

constexpr int kTile = 64;
constexpr std::uint32_t kNoTriangle = std::numeric_limits<std::uint32_t>::max();

// The colour of one visible pixel, by the object's shading mode.
Rgb shadePixel(const PreparedScene& s, const ScreenTriangle& t, Vec3 b) {
    const std::uint32_t face = s.triFace[t.id];
    const detail::PreparedObject& o = s.objects[s.faceObject[face]];
    const int side = detail::sideOf(s, t);
    const std::uint32_t* v = &s.triVertex[3 * t.id];
    switch (o.shading) {
        case ShadingMode::Flat:
            return s.faceColor[side][face];
        case ShadingMode::Gouraud:
            return b.x * s.vertexColor[side][v[0]] + b.y * s.vertexColor[side][v[1]] +
                   b.z * s.vertexColor[side][v[2]];
        case ShadingMode::Phong:
            return shadePoint(detail::phongSurface(s, t, b), o.material, o.reflection, s.lights, s.ambient);
    }
    return Rgb(0.0f);
}

// The normal a shading mode uses, as a colour 0.5 + 0.5·N (Fig 10-47/48).
Rgb normalColor(const PreparedScene& s, const ScreenTriangle& t, Vec3 b) {
    const std::uint32_t face = s.triFace[t.id];
    const std::uint32_t* v = &s.triVertex[3 * t.id];
    Vec3 N(0.0f);
    switch (s.objects[s.faceObject[face]].shading) {
        case ShadingMode::Flat: N = detail::flatSurface(s, face, detail::sideOf(s, t)).N; break;
        case ShadingMode::Gouraud: N = b.x * s.N[v[0]] + b.y * s.N[v[1]] + b.z * s.N[v[2]]; break;
        case ShadingMode::Phong: N = detail::phongSurface(s, t, b).N; break;
    }
    return 0.5f * N + Rgb(0.5f);
}

}  // namespace

Image renderCpu(const Scene& scene, const RenderOptions& options, RenderStats* stats) {
    const int threads = resolveThreads(options.threads);
    const PreparedScene s = detail::prepareScene(scene, threads);
    const std::vector<ScreenTriangle> tris = detail::setupTriangles(s, threads);

    // Binning, in triangle order, so each tile sees its triangles in submission order.
    const int tilesX = (s.width + kTile - 1) / kTile, tilesY = (s.height + kTile - 1) / kTile;
    std::vector<std::vector<std::uint32_t>> bins(static_cast<std::size_t>(tilesX) * tilesY);
    for (std::uint32_t i = 0; i < tris.size(); ++i) {
        const ScreenTriangle& t = tris[i];
        for (int ty = t.minY / kTile; ty <= t.maxY / kTile; ++ty)
            for (int tx = t.minX / kTile; tx <= t.maxX / kTile; ++tx)
                bins[static_cast<std::size_t>(ty) * tilesX + tx].push_back(i);
    }

    Image img(s.width, s.height);
    if (options.ids) {
        options.ids->object.assign(static_cast<std::size_t>(s.width) * s.height, IdBuffers::kNone);
        options.ids->face.assign(static_cast<std::size_t>(s.width) * s.height, IdBuffers::kNone);
    }
    std::uint8_t bg[3];
    for (int c = 0; c < 3; ++c) bg[c] = toByte(s.background[c], s.srgb);

    detail::parallelFor(bins.size(), threads, 1, [&](std::size_t tb, std::size_t te) {
        std::vector<float> depth(kTile * kTile);
        std::vector<std::uint32_t> visible(kTile * kTile);
        for (std::size_t tile = tb; tile < te; ++tile) {
            const int x0 = static_cast<int>(tile % tilesX) * kTile, y0 = static_cast<int>(tile / tilesX) * kTile;
            const int x1 = std::min(x0 + kTile, s.width) - 1, y1 = std::min(y0 + kTile, s.height) - 1;
            std::fill(depth.begin(), depth.end(), 1.0f);
            std::fill(visible.begin(), visible.end(), kNoTriangle);
            // Depth pass: the nearest triangle per pixel (test "less": the first of equals wins).
            for (std::uint32_t i : bins[tile]) {
                const ScreenTriangle& t = tris[i];
                raster::forEachCoveredPixel(t, x0, y0, x1, y1, [&](int x, int y, auto e0, auto e1, auto e2) {
                    const float z = raster::interpolateDepth(t, raster::screenWeights(t, e0, e1, e2));
                    const int k = (y - y0) * kTile + (x - x0);
                    if (detail::depthPasses(z, depth[k])) {
                        depth[k] = z;
                        visible[k] = i;
                    }
                });
            }
            // Shading pass: each visible pixel once.
            for (int y = y0; y <= y1; ++y)
                for (int x = x0; x <= x1; ++x) {
                    const std::uint32_t i = visible[(y - y0) * kTile + (x - x0)];
                    std::uint8_t* out = img.pixel(x, y);
                    if (i == kNoTriangle) {
                        out[0] = bg[0], out[1] = bg[1], out[2] = bg[2];
                        continue;
                    }
                    const ScreenTriangle& t = tris[i];
                    if (options.ids) {
                        const std::size_t k = static_cast<std::size_t>(y) * s.width + x;
                        options.ids->face[k] = s.triFace[t.id];
                        options.ids->object[k] = s.faceObject[s.triFace[t.id]];
                    }
                    const Vec3 b = detail::pixelWeights(t, x, y);
                    const Rgb c = options.output == Output::Color ? shadePixel(s, t, b) : normalColor(s, t, b);
                    for (int ch = 0; ch < 3; ++ch) out[ch] = toByte(c[ch], s.srgb);
                }
        }
    });
    if (stats) {
        stats->triangles = s.triFace.size();
        stats->rasterized = tris.size();
    }
    return img;
}

}  // namespace shadelab
