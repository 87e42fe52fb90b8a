// The reference path (`--simd off`): the tile stage and the lighting of points in plain scalar
// C++, one pixel at a time, with shadePoint and libm's pow and exp. The SIMD kernels
// (kernels_simd.cpp) mirror it lane for lane; tests compare the two on every test scene.
#include <cmath>

#include <shadelab/probe.h>
#include <shadelab/shade.h>

#include "render/frame.h"

namespace shadelab::detail {

namespace {

void transformVertices(FrameData& f, const ObjectFrame& o, std::uint32_t b, std::uint32_t e) {
    const Mesh& mesh = *o.mesh;
    const std::vector<Vec3>& normals = *o.normals;
    const Mat3& nm = o.normalMatrix;
    for (std::uint32_t v = b; v < e; ++v) {
        const std::uint32_t g = o.firstVertex + v;
        const Vec3 P = transformPoint(o.model, mesh.positions[v]);
        const Vec3 n = normals[v];
        f.P[g] = P;
        f.N[g] = unitOrZero({nm[0][0] * n.x + nm[1][0] * n.y + nm[2][0] * n.z, nm[0][1] * n.x + nm[1][1] * n.y + nm[2][1] * n.z,
                             nm[0][2] * n.x + nm[1][2] * n.y + nm[2][2] * n.z});
        const Vec4 c = clipOf(f.viewProj, P);
        const bool finite = std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z) && std::isfinite(c.w);
        const unsigned oc = finite ? raster::outcode(c, f.guard) : kInvalidVertex;
        f.outcode[g] = static_cast<std::uint8_t>(oc);
        if (oc == 0) {
            f.proj[g] = raster::projectVertex(c, f.width, f.height);
        } else {
            f.proj[g] = {};
            f.proj[g].X = kOutsideX;
        }
    }
}

std::size_t triage(const FrameData&, const std::uint32_t*, const std::uint32_t*, const std::uint32_t*, std::size_t n,
                   raster::Planes, std::uint32_t* keep, raster::ScreenTriangle*) {
    for (std::size_t i = 0; i < n; ++i) keep[i] = static_cast<std::uint32_t>(i);
    return n;
}

// Light li blocked from P (render.shadows), for shadePoint.
// A point on a face of object o (Phong pixels) asks FrameData::shadowedFrom, others shadowed.
struct FrameShadows {
    const FrameData& f;
    std::uint32_t object = FrameData::kNoFace, face = FrameData::kNoFace;
    bool operator()(std::size_t li, Vec3 P) const {
        return face == FrameData::kNoFace ? f.shadowed(li, P) : f.shadowedFrom(li, P, object, face);
    }
};

FrameShadows shadowsOf(const FrameData& f, const ObjectFrame& o, std::uint32_t face) {
    return {f, static_cast<std::uint32_t>(&o - f.objects.data()), face};
}

// The material a point is lit with: a textured Phong pixel's Kd is Kd × its texel.
Material materialAt(const ObjectFrame& o, const Rgb* texel) {
    Material m = o.material;
    if (texel) m.kd = m.kd * *texel;
    return m;
}

Rgb shadeAt(const FrameData& f, const ObjectFrame& o, Vec3 P, Vec3 N, std::uint32_t face = FrameData::kNoFace,
            Terms terms = Terms::All, const Rgb* texel = nullptr) {
    NullSink sink;
    return shadePoint({P, N, f.viewVector(P)}, materialAt(o, texel), o.reflection, f.lights, f.ambient, sink,
                      shadowsOf(f, o, face), terms);
}

void shadePoints(const FrameData& f, const ObjectFrame& o, const Vec3* P, const Vec3* N, bool flip, std::size_t n,
                 Terms terms, Rgb* out) {
    for (std::size_t i = 0; i < n; ++i) out[i] = saturate(shadeAt(f, o, P[i], flip ? -N[i] : N[i], FrameData::kNoFace, terms));
}

Vec3 interp(Vec3 w, Vec3 a0, Vec3 a1, Vec3 a2) {
    return {w.x * a0.x + w.y * a1.x + w.z * a2.x, w.x * a0.y + w.y * a1.y + w.z * a2.y,
            w.x * a0.z + w.y * a1.z + w.z * a2.z};
}

// What the raster pass stores for triangle t at pixel (x, y) (see TileScratch::attr).
void interpolate(const FrameData& f, const raster::ScreenTriangle& t, int x, int y, float a[kAttributes]) {
    const ObjectFrame& o = f.objects[t.object];
    const int side = (f.twoSided && !t.frontFacing()) ? 1 : 0;
    const bool normals = f.output == Output::Normals;
    const std::uint32_t* v = t.vertex;
    Vec3 first(0.0f), second(0.0f);
    // A textured flat or Gouraud surface: the colour without the diffuse terms in 0–2, the
    // diffuse terms in 3–5.
    const bool split = o.texture != nullptr;
    switch (o.shading) {
        case ShadingMode::Flat:
            first = normals ? (side ? -f.faceN[t.face] : f.faceN[t.face]) : f.faceColor[side][t.face];
            if (split) second = f.faceDiffuse[side][t.face];
            break;
        case ShadingMode::Gouraud: {
            const PodBuffer<Vec3>& src = normals ? f.N : f.vertexColor[side];
            const Vec3 w = raster::pixelWeights(t, x, y);
            first = interp(w, src[v[0]], src[v[1]], src[v[2]]);
            if (split) second = interp(w, f.vertexDiffuse[side][v[0]], f.vertexDiffuse[side][v[1]], f.vertexDiffuse[side][v[2]]);
            break;
        }
        case ShadingMode::Phong: {
            const Vec3 w = raster::pixelWeights(t, x, y);
            first = interp(w, f.P[v[0]], f.P[v[1]], f.P[v[2]]);
            second = interp(w, f.N[v[0]], f.N[v[1]], f.N[v[2]]);
            if (side) second = -second;
            break;
        }
    }
    for (int c = 0; c < 3; ++c) {
        a[c] = first[c];
        a[3 + c] = second[c];
    }
    a[6] = a[7] = a[8] = 0.0f;
    if (o.texture) textureCoordinates(f, o, t, x, y, a + 6);
}

void rasterTile(const FrameData& f, const TileTask& tile, TileScratch& s) {
    s.reset();
    for (const raster::ScreenTriangle* tp : s.list) {
        const raster::ScreenTriangle& t = *tp;
        const std::uint32_t word = t.object | ((f.twoSided && !t.frontFacing()) ? kBackSide : 0u);
        raster::forEachCoveredPixel(t, tile.x0, tile.y0, tile.x1, tile.y1, [&](int x, int y) {
            const int lx = x - tile.x0, ly = y - tile.y0;
            const int b = (ly >> 2) * kTileBlocks + (lx >> 2), k = 4 * (ly & 3) + (lx & 3);
            TileBlock& blk = s.clearedBlock(b);
            const float z = raster::depthAt(t, x, y);
            if (!raster::depthPasses(z, blk.depth[k])) return;
            blk.depth[k] = z;
            blk.object[k] = word;
            blk.face[k] = t.face;
            float a[kAttributes];
            interpolate(f, t, x, y, a);
            for (int c = 0; c < 6; ++c) blk.attr[c][k] = a[c];
            for (int c = 0; c < 3; ++c) s.tex[b].st[c][k] = a[6 + c];
            TileScratch::set(s.touched, b);
        });
    }
}

Vec3 phongNormal(const FrameData& f, Vec3 n, std::uint32_t face, bool back) {
    const float len = glm::length(n);
    if (len > 0.0f) return n * (1.0f / len);
    const Vec3 fn = faceNormalWorld(f, face);
    return back ? -fn : fn;
}

void resolveTile(const FrameData& f, const TileTask& tile, TileScratch& s, Image& img, IdBuffers* ids) {
    for (int y = tile.y0; y <= tile.y1; ++y)
        for (int x = tile.x0; x <= tile.x1; ++x) {
            const int lx = x - tile.x0, ly = y - tile.y0;
            const int b = (ly >> 2) * kTileBlocks + (lx >> 2), k = 4 * (ly & 3) + (lx & 3);
            const TileBlock& blk = s.blocks[b];
            std::uint8_t* out = img.pixel(x, y);
            const std::size_t p = static_cast<std::size_t>(y) * img.width + x;
            if (!TileScratch::test(s.touched, b) || !(blk.depth[k] < 1.0f)) {
                out[0] = f.backgroundBytes[0], out[1] = f.backgroundBytes[1], out[2] = f.backgroundBytes[2];
                if (ids) ids->object[p] = ids->face[p] = IdBuffers::kNone;
                continue;
            }
            const std::uint32_t oi = blk.object[k] & ~kBackSide;
            const bool back = blk.object[k] & kBackSide;
            if (ids) {
                ids->object[p] = oi;
                ids->face[p] = blk.face[k];
            }
            const ObjectFrame& o = f.objects[oi];
            const Vec3 a(blk.attr[0][k], blk.attr[1][k], blk.attr[2][k]);
            Rgb c;
            Rgb texel(1.0f);
            if (o.texture) {
                const float* st = &s.tex[b].st[0][0];
                texel = sampleTexture(*o.texture, st[k], st[16 + k], st[32 + k]);
            }
            if (o.shading != ShadingMode::Phong) {
                const Vec3 d(blk.attr[3][k], blk.attr[4][k], blk.attr[5][k]);
                c = f.output == Output::Color ? (o.texture ? a + texel * d : a) : 0.5f * a + Rgb(0.5f);
            } else {
                const Vec3 N = phongNormal(f, Vec3(blk.attr[3][k], blk.attr[4][k], blk.attr[5][k]), blk.face[k], back);
                c = f.output == Output::Color ? shadeAt(f, o, a, N, blk.face[k], Terms::All, o.texture ? &texel : nullptr)
                                              : 0.5f * N + Rgb(0.5f);
            }
            for (int ch = 0; ch < 3; ++ch) out[ch] = toByte(c[ch], f.srgb);
        }
}

Rgb evaluate(const FrameData& f, const ObjectFrame& o, Vec3 P, Vec3 N, std::uint32_t face, const Rgb* texel, SurfacePoint& at,
             std::vector<LightTerms>& terms) {
    at = {P, N, f.viewVector(P)};
    RecordingSink sink;
    const Rgb sum = shadePoint(at, materialAt(o, texel), o.reflection, f.lights, f.ambient, sink, shadowsOf(f, o, face));
    terms = std::move(sink.lights);
    return sum;
}

void toBytes(const float* rgb, std::size_t n, bool srgb, std::uint8_t* out) {
    for (std::size_t i = 0; i < 3 * n; ++i) out[i] = toByte(rgb[i], srgb);
}

void powN(const float* x, float n, std::size_t count, float* out) {
    for (std::size_t i = 0; i < count; ++i) out[i] = powSafe(x[i], n);
}

void expN(const float* x, std::size_t count, float* out) {
    for (std::size_t i = 0; i < count; ++i) out[i] = std::exp(x[i]);
}

}  // namespace

const KernelTable& referenceKernels() {
    static const KernelTable table{"off", transformVertices, triage, shadePoints, rasterTile, resolveTile, interpolate, evaluate,
                                   phongNormal, toBytes, powN, expN};
    return table;
}

}  // namespace shadelab::detail
