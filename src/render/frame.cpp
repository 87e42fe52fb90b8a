// The geometry of a frame: the vertex stage (world and window positions, Gouraud colours) and
// the triangle stage (flat colours, clipping, setup, binning). Both run on the worker pool in
// fixed-size chunks whose outputs do not overlap, so the frame is the same for any thread count.
#include "render/frame.h"

#include "raster/setup_impl.h"
#include "util/i18n_text.h"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <cmath>

#include <glm/gtc/matrix_inverse.hpp>

#include <shadelab/error.h>

namespace shadelab::detail {

namespace {

constexpr std::uint32_t kVertexChunk = 4096;  // vertices per work item of the vertex stage
constexpr std::uint32_t kFaceChunk = 2048;    // faces per triangle chunk


// The face normal in world space: the object-space Newell normal by the normal matrix, as vertex
// normals are transformed (so a mirroring transform does not turn it inside out).
Vec3 faceNormalOf(const ObjectFrame& o, std::uint32_t localFace) {
    const Vec3 n = newellNormal(*o.mesh, localFace);
    const Mat3& nm = o.normalMatrix;
    return unitOrZero({nm[0][0] * n.x + nm[1][0] * n.y + nm[2][0] * n.z, nm[0][1] * n.x + nm[1][1] * n.y + nm[2][1] * n.z,
                       nm[0][2] * n.x + nm[1][2] * n.y + nm[2][2] * n.z});
}

}  // namespace

Vec3 FrameData::viewVector(Vec3 p) const {
    if (viewer == Viewer::Infinite) return backward;
    const Vec3 d = eye - p;
    const float inv = 1.0f / std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
    return {d.x * inv, d.y * inv, d.z * inv};
}

void textureCoordinates(const FrameData&, const ObjectFrame& o, const raster::ScreenTriangle& t, int x, int y, float out[3]) {
    const float fx = static_cast<float>(x - t.minX), fy = static_cast<float>(y - t.minY);
    const float q = (t.q.c + t.q.dx * fx) + t.q.dy * fy;
    const float u = (t.u.c + t.u.dx * fx) + t.u.dy * fy;
    const float v = (t.v.c + t.v.dx * fx) + t.v.dy * fy;
    const float r = 1.0f / q;
    const float b1 = u * r, b2 = v * r;
    const float b0 = (1.0f - b1) - b2;
    const std::vector<Vec2>& uv = *o.uvs;
    const Vec2 a0 = uv[t.vertex[0] - o.firstVertex], a1 = uv[t.vertex[1] - o.firstVertex], a2 = uv[t.vertex[2] - o.firstVertex];
    const float s = (b0 * a0.x + b1 * a1.x) + b2 * a2.x;
    const float tc = (b0 * a0.y + b1 * a1.y) + b2 * a2.y;
    const float d1x = (t.u.dx - b1 * t.q.dx) * r, d2x = (t.v.dx - b2 * t.q.dx) * r;
    const float d1y = (t.u.dy - b1 * t.q.dy) * r, d2y = (t.v.dy - b2 * t.q.dy) * r;
    const float ds1 = a1.x - a0.x, ds2 = a2.x - a0.x, dt1 = a1.y - a0.y, dt2 = a2.y - a0.y;
    out[0] = s;
    out[1] = tc;
    out[2] = textureScale(*o.texture, ds1 * d1x + ds2 * d2x, dt1 * d1x + dt2 * d2x, ds1 * d1y + ds2 * d2y, dt1 * d1y + dt2 * d2y);
}

Vec3 faceNormalWorld(const FrameData& f, std::uint32_t face) {
    std::size_t oi = 0;
    while (oi + 1 < f.objects.size() && f.objects[oi + 1].firstFace <= face) ++oi;
    const ObjectFrame& o = f.objects[oi];
    return faceNormalOf(o, face - o.firstFace);
}

namespace {

// A 64-bit digest of what the shadow BVH is built from: every object's positions, corners, faces
// and transform (words mixed as in a multiplicative hash; a change anywhere changes it).
template <class T>
void mix(std::uint64_t& h, const T* data, std::size_t count) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(data);
    const std::size_t n = count * sizeof(T);
    std::size_t i = 0;
    for (; i + 8 <= n; i += 8) {
        std::uint64_t w;
        std::memcpy(&w, bytes + i, 8);
        h = (h ^ w) * 0x9E3779B97F4A7C15ull;
        h ^= h >> 29;
    }
    for (; i < n; ++i) h = (h ^ bytes[i]) * 0x100000001B3ull;
    h = (h ^ n) * 0x9E3779B97F4A7C15ull;
}

std::uint64_t geometryKey(const Scene& scene) {
    std::uint64_t h = 0xCBF29CE484222325ull;
    for (const Object& o : scene.objects) {
        mix(h, o.mesh.positions.data(), o.mesh.positions.size());
        mix(h, o.mesh.corners.data(), o.mesh.corners.size());
        mix(h, o.mesh.faceStart.data(), o.mesh.faceStart.size());
        const Mat4 m = modelMatrix(o.transform);
        mix(h, &m[0][0], 16);
    }
    return h;
}

}  // namespace

// The frame memory a render of the scene will take, estimated from the sizes of its buffers (a
// vertex: P, N, window position, outcode, up to four colours; a flat face: its point, normal and
// four colours; a triangle: its set-up record, binning and candidates; the shadow BVH about 128
// bytes a triangle; a pixel: its bytes and ids), refused before any of it is allocated.
void checkFrameMemory(const Scene& scene) {
    std::uint64_t vertices = 0, faces = 0, triangles = 0;
    for (const Object& o : scene.objects) {
        vertices += o.mesh.positions.size();
        if (o.shading.value_or(scene.render.shading) == ShadingMode::Flat) faces += o.mesh.faceCount();
        triangles += o.mesh.triangleCount();
    }
    const std::uint64_t pixels = static_cast<std::uint64_t>(scene.image.width) * static_cast<std::uint64_t>(scene.image.height);
    const bool shadows = scene.render.shadows;
    const std::uint64_t bytes = vertices * 90ull + faces * 72ull + triangles * (176ull + (shadows ? 128ull : 0)) + pixels * 11ull;
    if (bytes > kMaxRenderBytes)
    {
        char gib[32];
        std::snprintf(gib, sizeof gib, "%.1f", static_cast<double>(bytes) / (1ull << 30));
        throw InputError(fillFields(shadows ? i18n::tr("the render would need about {} GiB of frame memory ({} triangles, {} vertices, "
                                                       "{}×{} pixels, shadows); the limit is {} GiB")
                                            : i18n::tr("the render would need about {} GiB of frame memory ({} triangles, {} vertices, "
                                                       "{}×{} pixels); the limit is {} GiB"),
                                    {gib, std::to_string(triangles), std::to_string(vertices), std::to_string(scene.image.width),
                                     std::to_string(scene.image.height), std::to_string(kMaxRenderBytes >> 30)}));
    }
}

void beginFrame(const Scene& scene, const RenderOptions& options, const KernelTable& k, NormalCache& normals,
                FrameData& f) {
    checkFrameMemory(scene);
    f.width = scene.image.width;
    f.height = scene.image.height;
    f.background = scene.image.background;
    f.srgb = scene.render.encoding == Encoding::Srgb;
    f.twoSided = scene.render.twoSided;
    f.cull = scene.render.cullBackfaces ? raster::Cull::Back : raster::Cull::None;
    f.flatSource = scene.render.flatSource;
    f.viewer = scene.render.viewer;
    f.eye = scene.camera.eye;
    f.backward = backwardAxis(scene.camera);
    f.ambient = scene.ambient;
    f.viewProj = projectionMatrix(scene.camera, static_cast<float>(f.width) / static_cast<float>(f.height)) *
                 viewMatrix(scene.camera);
    f.guard = raster::guardBand(f.width, f.height);
    f.output = options.output;
    f.tilesX = (f.width + kTile - 1) / kTile;
    f.tilesY = (f.height + kTile - 1) / kTile;
    k.toBytes(&f.background[0], 1, f.srgb, f.backgroundBytes);
    f.backgroundRow.resize(3 * kTile);
    for (int i = 0; i < kTile; ++i) std::copy(f.backgroundBytes, f.backgroundBytes + 3, f.backgroundRow.begin() + 3 * i);
    f.lights = expandLights(scene.lights);
    // Shadows: the BVH of the scene's geometry (occlusion.h), built again only when a mesh or a
    // transform changed (a material, light or camera edit keeps it).
    if (scene.render.shadows) {
        const std::uint64_t key = geometryKey(scene);
        if (!f.occlusion || f.occlusionKey != key) {
            f.occlusion = std::make_unique<OcclusionScene>(scene);
            f.occlusionKey = key;
        }
    } else {
        f.occlusion.reset();
    }
    f.visibilityKey = 0;
    if (f.occlusion) {  // what the tile stage's shadow queries depend on (FrameData::visibilityKey)
        std::uint64_t h = f.occlusionKey ^ 0x5851F42D4C957F2Dull;
        const Camera& c = scene.camera;
        const float camera[] = {c.eye.x, c.eye.y, c.eye.z, c.target.x, c.target.y, c.target.z, c.up.x, c.up.y, c.up.z, c.fovY, c.nearPlane, c.farPlane};
        mix(h, camera, std::size(camera));
        const int sizes[] = {f.width, f.height, scene.render.twoSided ? 1 : 0, scene.render.cullBackfaces ? 1 : 0,
                             static_cast<int>(scene.render.flatSource), static_cast<int>(scene.render.normalWeighting),
                             static_cast<int>(scene.render.shading)};
        mix(h, sizes, std::size(sizes));
        for (const Object& o : scene.objects) {
            const int own[] = {o.shading ? static_cast<int>(*o.shading) + 1 : 0, o.texture ? 1 : 0};
            mix(h, own, std::size(own));
            // N·L decides which points ask: the normals given and the groups they are averaged in.
            mix(h, o.mesh.normals.data(), o.mesh.normals.size());
            mix(h, o.mesh.smoothGroup.data(), o.mesh.smoothGroup.size());
        }
        f.visibilityKey = h | 1;  // never 0
        f.lightVisibilityKeys.resize(f.lights.size());
        for (std::size_t li = 0; li < f.lights.size(); ++li) {
            const PunctualLight& l = f.lights[li];
            std::uint64_t key = 0x9E3779B97F4A7C15ull;
            const float where[] = {static_cast<float>(l.type), l.position.x, l.position.y, l.position.z,
                                   l.direction.x, l.direction.y, l.direction.z, l.castsShadow ? 1.0f : 0.0f};
            mix(key, where, std::size(where));
            f.lightVisibilityKeys[li] = key | 1;
        }
    }

    const std::size_t nl = f.lights.size();
    f.objects.clear();
    f.lightParams.clear();
    std::uint32_t vBase = 0, fBase = 0;
    std::size_t chunkCount = 0;
    for (std::size_t oi = 0; oi < scene.objects.size(); ++oi) {
        const Object& obj = scene.objects[oi];
        ObjectFrame o;
        o.shading = obj.shading.value_or(scene.render.shading);
        o.reflection = {obj.reflection.value_or(scene.render.reflection), obj.microfacet.value_or(scene.render.microfacet)};
        o.material = obj.material;
        o.modelConstants = lanes::modelConstants(o.material, o.reflection.microfacet);
        o.globalTerm = o.material.ke + o.material.ka * f.ambient;
        o.firstVertex = vBase;
        o.vertexCount = static_cast<std::uint32_t>(obj.mesh.positions.size());
        o.firstFace = fBase;
        o.faceCount = static_cast<std::uint32_t>(obj.mesh.faceCount());
        o.firstLight = static_cast<std::uint32_t>(f.lightParams.size());
        o.mesh = &obj.mesh;
        o.normals = obj.mesh.normals.size() == obj.mesh.positions.size()
                        ? &obj.mesh.normals
                        : &normals.normalsFor(oi, obj.mesh, scene.render.normalWeighting);
        o.model = modelMatrix(obj.transform);
        o.normalMatrix = glm::inverseTranspose(Mat3(o.model));  // normals transform by M^-T
        o.mirrored = mirrors(o.model);
        if (obj.texture && !obj.texture->levels.empty() && obj.mesh.uvs.size() == obj.mesh.positions.size() &&
            f.output == Output::Color) {
            o.texture = obj.texture.get();
            o.uvs = &obj.mesh.uvs;
        }
        for (std::size_t li = 0; li < nl; ++li) {
            const PunctualLight& l = f.lights[li];
            f.lightParams.push_back(lanes::lightConstants(l, o.material, f.occlusion && l.castsShadow));
        }
        f.objects.push_back(o);
        vBase += o.vertexCount;
        fBase += o.faceCount;
        chunkCount += (o.faceCount + kFaceChunk - 1) / kFaceChunk;
    }

    // Triangle chunks: fixed ranges of each object's faces, in submission order. Existing
    // chunks keep their buffers.
    f.chunks.resize(chunkCount);
    std::size_t c = 0;
    for (std::size_t oi = 0; oi < f.objects.size(); ++oi) {
        const Mesh& m = *f.objects[oi].mesh;
        for (std::uint32_t b = 0; b < f.objects[oi].faceCount; b += kFaceChunk, ++c) {
            TriangleChunk& ch = f.chunks[c];
            ch.object = static_cast<std::uint32_t>(oi);
            ch.faceBegin = b;
            ch.faceEnd = std::min(f.objects[oi].faceCount, b + kFaceChunk);
            ch.triangleEstimate = m.faceStart[ch.faceEnd] - m.faceStart[ch.faceBegin] - 2 * (ch.faceEnd - ch.faceBegin);
        }
    }
}

void reserveFrame(FrameData& f, int slots, Reserve triangles) {
    if (f.candidates.size() < static_cast<std::size_t>(slots)) f.candidates.resize(static_cast<std::size_t>(slots));
    std::size_t nv = 0, nf = 0;
    bool gouraud = false, flat = false, gouraudTextured = false, flatTextured = false;
    for (const ObjectFrame& o : f.objects) {
        nv += o.vertexCount;
        nf += o.faceCount;
        gouraud |= o.shading == ShadingMode::Gouraud;
        flat |= o.shading == ShadingMode::Flat;
        gouraudTextured |= o.shading == ShadingMode::Gouraud && o.texture;
        flatTextured |= o.shading == ShadingMode::Flat && o.texture;
    }
    f.P.resize(nv);
    f.N.resize(nv);
    f.proj.resize(nv);
    f.outcode.reserve(nv + 16);  // the triage reads outcodes 4 bytes at a time
    f.outcode.resize(nv);
    for (int side = 0; side < 2; ++side) {
        f.vertexColor[side].resize(gouraud ? nv : 0);
        f.faceColor[side].resize(flat ? nf : 0);
        f.vertexDiffuse[side].resize(gouraudTextured ? nv : 0);
        f.faceDiffuse[side].resize(flatTextured ? nf : 0);
    }
    f.vertexUsed.resize(gouraud ? nv : 0);  // zero when new; lightUsedVertices leaves it zero
    f.faceP.resize(flat ? nf : 0);
    f.faceN.resize(flat ? nf : 0);
    const std::size_t tiles = static_cast<std::size_t>(f.tilesX) * f.tilesY;
    std::size_t largest = 0;
    std::size_t largestFaces = 0;
    for (const TriangleChunk& ch : f.chunks) {
        largest = std::max<std::size_t>(largest, ch.triangleEstimate);
        largestFaces = std::max<std::size_t>(largestFaces, ch.faceEnd - ch.faceBegin);
    }
    for (FrameData::Candidates& c : f.candidates) {
        for (PodBuffer<std::uint32_t>* b : {&c.v0, &c.v1, &c.v2, &c.face}) b->reserve(largest + 64);
        c.keep.resize(kTriageBatch);
        c.set.resize(kTriageBatch);
        if (flat || gouraud) {  // a chunk's faces (lightFaces) or vertices (lightVertices)
            const std::size_t lit = std::max<std::size_t>(largestFaces, gouraud ? kVertexChunk : 0);
            c.litFace.resize(lit);
            c.litP.resize(lit);
            c.litN.resize(lit);
            c.litColor.resize(lit);
        }
    }
    for (TriangleChunk& ch : f.chunks) {
        // Everything: every triangle may survive (no culling, nothing clipped); clipping adds a
        // few more, which grow the buffer if it ever happens. A quarter: setupChunk grows them.
        const std::size_t kept = triangles == Reserve::Everything ? ch.triangleEstimate : ch.triangleEstimate / 4;
        ch.tris.reserve(kept + 16);
        ch.binStart.resize(tiles + 1);
        ch.binCursor.resize(tiles);
        ch.binEntries.reserve(kept + kept / 4 + 64);
        ch.tileRange.reserve(kept + 16);
    }
}

namespace {

// Lights n points of object o gathered at P and N (lit: n colours of scratch) and puts each
// colour at at[i] of colour[side] — and, textured, the diffuse terms apart at at[i] of
// diffuse[side] — front, and back when two-sided.
void lightGathered(FrameData& f, const ObjectFrame& o, const Vec3* P, const Vec3* N, const std::uint32_t* at, std::size_t n,
                   Rgb* lit, PodBuffer<Rgb> (&colour)[2], PodBuffer<Rgb> (&diffuse)[2], const KernelTable& k) {
    const Terms terms = o.texture ? Terms::NoDiffuse : Terms::All;
    for (int side = 0; side < (f.twoSided ? 2 : 1); ++side) {
        k.shadePoints(f, o, P, N, side == 1, n, terms, lit);
        for (std::size_t i = 0; i < n; ++i) colour[side][at[i]] = lit[i];
        if (o.texture) {
            k.shadePoints(f, o, P, N, side == 1, n, Terms::Diffuse, lit);
            for (std::size_t i = 0; i < n; ++i) diffuse[side][at[i]] = lit[i];
        }
    }
}

// Gouraud shading: the colours of the vertices [b, e) of object o.
void lightVertices(FrameData& f, const ObjectFrame& o, std::uint32_t b, std::uint32_t e, const KernelTable& k) {
    const std::uint32_t g0 = o.firstVertex + b, n = e - b;
    // A textured surface: the diffuse terms apart, for the texel to scale per pixel.
    const Terms terms = o.texture ? Terms::NoDiffuse : Terms::All;
    for (int side = 0; side < (f.twoSided ? 2 : 1); ++side) {
        k.shadePoints(f, o, &f.P[g0], &f.N[g0], side == 1, n, terms, &f.vertexColor[side][g0]);
        if (o.texture) k.shadePoints(f, o, &f.P[g0], &f.N[g0], side == 1, n, Terms::Diffuse, &f.vertexDiffuse[side][g0]);
    }
}

// The same for only those a triangle left after setup uses (FrameData::vertexUsed, set by
// setupChunk; cleared here for the next frame). The others are never read: on the 1M sphere
// seven vertices in ten are on back faces or on triangles that cover no pixel centre. A vertex's
// colour depends on its own point and normal alone, so which vertices are lit changes no pixel.
void lightUsedVertices(FrameData& f, const ObjectFrame& o, std::uint32_t b, std::uint32_t e, FrameData::Candidates& scratch,
                       const KernelTable& k) {
    const std::uint32_t g0 = o.firstVertex + b, count = e - b;
    std::uint8_t* used = f.vertexUsed.data() + g0;
    std::uint32_t* list = scratch.litFace.data();
    std::size_t n = 0;
    std::uint32_t at = 0;
    for (; at + 8 <= count; at += 8) {  // eight flags at a time: most words are all 0 or all 1
        std::uint64_t word;
        std::memcpy(&word, used + at, 8);
        if (word == 0) continue;
        for (std::uint32_t j = at; j < at + 8; ++j) {
            list[n] = g0 + j;
            n += used[j];
        }
        std::memset(used + at, 0, 8);
    }
    for (; at < count; ++at) {
        list[n] = g0 + at;
        n += used[at];
        used[at] = 0;
    }
    if (n == 0) return;
    if (n == count) return lightVertices(f, o, b, e, k);  // all of them: in place
    Vec3* P = scratch.litP.data();
    Vec3* N = scratch.litN.data();
    for (std::size_t i = 0; i < n; ++i) {
        P[i] = f.P[list[i]];
        N[i] = f.N[list[i]];
    }
    lightGathered(f, o, P, N, list, n, scratch.litColor.data(), f.vertexColor, f.vertexDiffuse, k);
}

// Flat shading: the point and normal each face of the chunk is lit at, and its colours — only
// for the faces with a triangle left after setup (the others are never read: on the 1M sphere
// four faces in five are culled or cover no pixel centre). A face's colour depends on its own
// point and normal alone, so which faces are lit changes no pixel.
void lightFaces(FrameData& f, const ObjectFrame& o, FrameData::Candidates& scratch,
                const KernelTable& k) {
    const Mesh& m = *o.mesh;
    const std::uint32_t* faces = scratch.litFace.data();  // listed by setupChunk
    const std::size_t n = scratch.litCount;
    Vec3* P = scratch.litP.data();
    Vec3* N = scratch.litN.data();
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t g = faces[i], lf = g - o.firstFace;
        const std::uint32_t b = m.faceStart[lf], e = m.faceStart[lf + 1];
        if (f.flatSource == FlatSource::Provoking) {  // GL's rule: the face's last vertex
            const std::uint32_t last = o.firstVertex + m.corners[e - 1];
            P[i] = f.P[last];
            N[i] = f.N[last];
        } else {  // the chapter's: the centroid and the face normal
            Vec3 s(0.0f);
            for (std::uint32_t c = b; c < e; ++c) s += f.P[o.firstVertex + m.corners[c]];
            P[i] = s / static_cast<float>(e - b);
            N[i] = faceNormalOf(o, lf);
        }
        f.faceP[g] = P[i];
        f.faceN[g] = N[i];
    }
    if (f.output != Output::Color || n == 0) return;
    lightGathered(f, o, P, N, faces, n, scratch.litColor.data(), f.faceColor, f.faceDiffuse, k);
}

// Triangle records ahead of the one being written that the setup asks for, for writing (on the
// 80k sphere 4 gained less than 16; 16 and 64 gained the same).
constexpr std::size_t kWriteAhead = 16;

// Brings record i of `records` into this core's cache, owned, without waiting for it. x86-64:
// PREFETCHW (a no-op on the few CPUs without it); elsewhere the compiler's write prefetch. A
// prefetch never faults, so i may lie past the buffer's end.
static_assert(sizeof(raster::ScreenTriangle) == 128, "a record is two cache lines");
inline void prefetchForWriting(const raster::ScreenTriangle* records, std::size_t i) {
    const void* q = reinterpret_cast<const void*>(reinterpret_cast<std::uintptr_t>(records) + i * sizeof *records);
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
    asm volatile("prefetchw (%0)\n\tprefetchw 64(%0)" : : "r"(q));
#else
    __builtin_prefetch(q, 1, 3);
    __builtin_prefetch(static_cast<const char*>(q) + 64, 1, 3);
#endif
}

// Clipping, setup and binning of one chunk's triangles.
void setupChunk(FrameData& f, TriangleChunk& ch, FrameData::Candidates& cand, const KernelTable& k) {
    const ObjectFrame& o = f.objects[ch.object];
    const Mesh& m = *o.mesh;
    ch.tris.clear();
    // Flat shading needs no interpolated attributes, only depth (a texture needs the weights).
    const raster::Planes planes =
        o.shading == ShadingMode::Flat && !f.allPlanes && !o.texture ? raster::Planes::Depth : raster::Planes::DepthAndWeights;
    static constexpr Vec3 kCorner[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    static const Vec3 kIdentity[3] = {kCorner[0], kCorner[1], kCorner[2]};

    // The candidates: each face's fan from its first corner, in order. A mirroring model matrix
    // turns the fan's winding on screen round; its last two corners swapped turn it back.
    const std::size_t estimate = ch.triangleEstimate;
    for (PodBuffer<std::uint32_t>* b : {&cand.v0, &cand.v1, &cand.v2, &cand.face}) b->resize(estimate);
    const std::uint32_t second = o.mirrored ? 1 : 0, third = o.mirrored ? 0 : 1;
    std::size_t n = 0;
    const std::uint32_t* corners = m.corners.data();
    const std::uint32_t* faceStart = m.faceStart.data();
    const std::uint32_t firstCorner = faceStart[ch.faceBegin], faceCount = ch.faceEnd - ch.faceBegin;
    // Every face has at least three corners: a chunk with three per face on average has three
    // each. Quads (a sphere's, a grid's) are checked face by face, without a branch.
    const bool triangles = faceStart[ch.faceEnd] - firstCorner == 3 * faceCount;
    bool quads = !triangles && faceStart[ch.faceEnd] - firstCorner == 4 * faceCount;
    if (quads) {
        std::uint32_t other = 0;
        for (std::uint32_t lf = ch.faceBegin; lf < ch.faceEnd; ++lf) other |= (faceStart[lf + 1] - faceStart[lf]) ^ 4u;
        quads = other == 0;
    }
    std::uint32_t* v0 = cand.v0.data();
    std::uint32_t* v1 = cand.v1.data();
    std::uint32_t* v2 = cand.v2.data();
    std::uint32_t* face = cand.face.data();
    const std::uint32_t base = o.firstVertex, face0 = o.firstFace + ch.faceBegin;
    if (triangles) {  // one candidate a face, in a loop without branches
        const std::uint32_t* c = corners + firstCorner;
        for (std::uint32_t i = 0; i < faceCount; ++i) {
            v0[i] = base + c[3 * i];
            v1[i] = base + c[3 * i + 1 + second];
            v2[i] = base + c[3 * i + 1 + third];
            face[i] = face0 + i;
        }
        n = faceCount;
    } else if (quads) {  // two: corners 0, 1, 2 and 0, 2, 3 (the fan's)
        const std::uint32_t* c = corners + firstCorner;
        for (std::uint32_t i = 0; i < faceCount; ++i) {
            const std::uint32_t* q = c + 4 * i;
            v0[2 * i] = v0[2 * i + 1] = base + q[0];
            v1[2 * i] = base + q[1 + second];
            v2[2 * i] = base + q[1 + third];
            v1[2 * i + 1] = base + q[2 + second];
            v2[2 * i + 1] = base + q[2 + third];
            face[2 * i] = face[2 * i + 1] = face0 + i;
        }
        n = 2 * static_cast<std::size_t>(faceCount);
    } else {
        for (std::uint32_t lf = ch.faceBegin; lf < ch.faceEnd; ++lf) {
            const std::uint32_t b = faceStart[lf], e = faceStart[lf + 1];
            for (std::uint32_t c = b + 1; c + 1 < e; ++c, ++n) {
                v0[n] = base + corners[b];
                v1[n] = base + corners[c + second];
                v2[n] = base + corners[c + third];
                face[n] = o.firstFace + lf;
            }
        }
    }

    const std::size_t tiles = static_cast<std::size_t>(f.tilesX) * f.tilesY;
    const std::uint32_t tilesX = static_cast<std::uint32_t>(f.tilesX);
    std::uint32_t* start = ch.binStart.data();
    std::fill(start, start + tiles + 1, 0u);
    ch.tileRange.clear();
    std::uint32_t tileLo = static_cast<std::uint32_t>(tiles), tileHi = 0;  // the tiles its triangles touch, in row-major order
    std::uint32_t runTile = 0, runCount = 0;  // the last one-tile triangles' tile and their count, not yet in `start`

    // Flat shading: the faces with a triangle left, each once, in order, for lightFaces; Gouraud
    // (where lit after setup): the vertices they use, marked.
    const bool flat = o.shading == ShadingMode::Flat;
    const bool gouraud = o.shading == ShadingMode::Gouraud && f.gouraudAfterSetup;  // the vertices it uses, for lightUsedVertices
    std::uint32_t* litFace = cand.litFace.data();
    std::size_t litCount = 0;

    // In batches, so that the records the triage sets up are still in L1 when they are copied.
    for (std::size_t batch = 0; batch < n; batch += kTriageBatch) {
        const std::size_t kept = k.triage(f, cand.v0.data() + batch, cand.v1.data() + batch, cand.v2.data() + batch,
                                          std::min(kTriageBatch, n - batch), planes, cand.keep.data(), cand.set.data());
        for (std::size_t ki = 0; ki < kept; ++ki) {
            const std::uint32_t i = static_cast<std::uint32_t>(batch) + (cand.keep[ki] & ~kSetUp);
            const std::uint32_t v[3] = {cand.v0[i], cand.v1[i], cand.v2[i]};
            auto emit = [&](raster::ScreenTriangle& t) {
                t.vertex[0] = v[0];
                t.vertex[1] = v[1];
                t.vertex[2] = v[2];
                t.face = cand.face[i];
                t.object = ch.object;
                if (flat && (litCount == 0 || litFace[litCount - 1] != t.face)) litFace[litCount++] = t.face;
                if (gouraud)  // (another chunk may mark a shared vertex at the same time: an atomic store, relaxed)
                    for (const std::uint32_t vi : v) __atomic_store_n(&f.vertexUsed[vi], std::uint8_t{1}, __ATOMIC_RELAXED);
                // Its tiles, counted now while the record is in cache (bounds are ≥ 0: shifts divide).
                const std::uint32_t tx0 = static_cast<std::uint32_t>(t.minX) >> 6, tx1 = static_cast<std::uint32_t>(t.maxX) >> 6;
                const std::uint32_t ty0 = static_cast<std::uint32_t>(t.minY) >> 6, ty1 = static_cast<std::uint32_t>(t.maxY) >> 6;
                ch.tileRange.push_back(tx0 | tx1 << 8 | ty0 << 16 | ty1 << 24);
                if (tx0 == tx1 && ty0 == ty1 && ty0 * tilesX + tx0 == runTile) {
                    ++runCount;  // most triangles lie in one tile, the one before's: counted in a register
                } else {
                    start[runTile + 1] += runCount;
                    runCount = 0;
                    if (tx0 == tx1 && ty0 == ty1) {
                        runTile = ty0 * tilesX + tx0;
                        runCount = 1;
                    } else {
                        for (std::uint32_t ty = ty0; ty <= ty1; ++ty)
                            for (std::uint32_t tx = tx0; tx <= tx1; ++tx) ++start[ty * tilesX + tx + 1];
                    }
                }
                tileLo = std::min(tileLo, ty0 * tilesX + tx0);
                tileHi = std::max(tileHi, ty1 * tilesX + tx1);
                ch.tris.commit();
                // The line a record a few places on will take: asked for, for writing, now. The
                // tile pass of the last frame read these lines on whichever core drew each tile;
                // a store to one the other core holds waits for it to be given up, and without
                // this, two threads spent 1.8 × one thread's time here (docs/rasterizer.md).
                prefetchForWriting(ch.tris.data(), ch.tris.size() + kWriteAhead);
            };
            if (cand.keep[ki] & kSetUp) {
                raster::ScreenTriangle& t = ch.tris.next();
                std::memcpy(static_cast<void*>(&t), &cand.set[ki], sizeof t);
                emit(t);
                continue;
            }
            const unsigned o0 = f.outcode[v[0]], o1 = f.outcode[v[1]], o2 = f.outcode[v[2]];
            if ((o0 | o1 | o2) & kInvalidVertex) continue;
            if (o0 & o1 & o2) continue;  // all three outside one plane
            if ((o0 | o1 | o2) == 0) {
                const raster::ProjectedVertex pv[3] = {f.proj[v[0]], f.proj[v[1]], f.proj[v[2]]};
                raster::ScreenTriangle& t = ch.tris.next();
                if (raster::setupTriangleInline(pv, kIdentity, f.width, f.height, f.cull, t, planes)) emit(t);
                continue;
            }
            // Near, far or outside the guard band: clip in homogeneous space, fan the polygon.
            const std::array<Vec4, 3> clip{clipOf(f.viewProj, f.P[v[0]]), clipOf(f.viewProj, f.P[v[1]]),
                                           clipOf(f.viewProj, f.P[v[2]])};
            const glm::dmat4 viewProj(f.viewProj);
            const std::array<glm::dvec4, 3> exact{viewProj * glm::dvec4(glm::dvec3(f.P[v[0]]), 1.0),
                                                  viewProj * glm::dvec4(glm::dvec3(f.P[v[1]]), 1.0),
                                                  viewProj * glm::dvec4(glm::dvec3(f.P[v[2]]), 1.0)};
            std::array<raster::ClipVertex, raster::kMaxClipVertices> poly;
            const int np = raster::clipTriangle(clip, exact, f.guard, poly);
            for (int j = 1; j + 1 < np; ++j) {
                raster::ScreenTriangle& t = ch.tris.next();
                if (raster::setupTriangle({poly[0], poly[j], poly[j + 1]}, f.width, f.height, f.cull, t, planes)) emit(t);
            }
        }
    }

    cand.litCount = litCount;
    start[runTile + 1] += runCount;

    // Binning: a counting sort of (tile, triangle) pairs, stable, so each tile's list is in
    // submission order (the counts were taken as the triangles were set up). Only the range of
    // tiles the chunk touches is summed, and read by the tile stage (a 1M-triangle mesh has 490
    // chunks, each a band of a few tile rows).
    ch.tileLo = tileLo;
    ch.tileHi = tileHi;
    if (tileLo > tileHi) {
        ch.binEntries.clear();
        return;
    }
    for (std::size_t i = tileLo; i <= tileHi; ++i) start[i + 1] += start[i];
    ch.binEntries.resize(start[tileHi + 1]);
    std::uint32_t* cursor = ch.binCursor.data();
    std::copy(start + tileLo, start + tileHi + 1, cursor + tileLo);
    std::uint32_t* entries = ch.binEntries.data();
    const std::uint32_t* range = ch.tileRange.data();
    std::uint32_t curTile = tileLo, cur = cursor[tileLo];  // the cursor of the tile written last, in a register
    for (std::uint32_t i = 0; i < ch.tileRange.size(); ++i) {
        const std::uint32_t r = range[i];
        const std::uint32_t tx0 = r & 0xFF, tx1 = (r >> 8) & 0xFF, ty0 = (r >> 16) & 0xFF, ty1 = r >> 24;
        if (tx0 == tx1 && ty0 == ty1) {
            const std::uint32_t t = ty0 * tilesX + tx0;
            if (t != curTile) {
                cursor[curTile] = cur;
                curTile = t;
                cur = cursor[t];
            }
            entries[cur++] = i;
            continue;
        }
        cursor[curTile] = cur;
        for (std::uint32_t ty = ty0; ty <= ty1; ++ty)
            for (std::uint32_t tx = tx0; tx <= tx1; ++tx) entries[cursor[ty * tilesX + tx]++] = i;
        cur = cursor[curTile];
    }
}

}  // namespace

void runGeometry(FrameData& f, const KernelTable& k, WorkerPool& pool, RenderStats* stats) {
    using Clock = std::chrono::steady_clock;
    auto t0 = Clock::now();
    reserveFrame(f, pool.threads(), Reserve::Quarter);  // a no-op once the buffers are big enough
    // Vertex stage: fixed chunks of each object's vertices.
    std::vector<FrameData::VertexRange>& ranges = f.vertexRanges;
    ranges.clear();
    for (std::uint32_t oi = 0; oi < f.objects.size(); ++oi)
        for (std::uint32_t b = 0; b < f.objects[oi].vertexCount; b += kVertexChunk)
            ranges.push_back({oi, b, std::min(f.objects[oi].vertexCount, b + kVertexChunk)});
    // Gouraud colours: after setup, for the vertices its triangles use, where lighting a vertex
    // costs more than marking it — with more than one light or with shadows. (With one light and
    // no shadows, marking cost the 80k sphere 1 % more than it saved.)
    bool gouraud = false;
    for (const ObjectFrame& o : f.objects) gouraud |= o.shading == ShadingMode::Gouraud;
    f.gouraudAfterSetup = gouraud && f.output == Output::Color && (f.lights.size() > 1 || f.visibilityKey != 0);
    pool.forEach(ranges.size(), [&](std::size_t i) {
        const FrameData::VertexRange& r = ranges[i];
        const ObjectFrame& o = f.objects[r.object];
        k.transformVertices(f, o, r.begin, r.end);
        if (!f.gouraudAfterSetup && o.shading == ShadingMode::Gouraud && f.output == Output::Color) lightVertices(f, o, r.begin, r.end, k);
    });
    auto t1 = Clock::now();
    // Triangle stage: each chunk's flat colours, then its triangles.
    pool.forEach(f.chunks.size(), [&](std::size_t i, int slot) {
        TriangleChunk& ch = f.chunks[i];
        const ObjectFrame& o = f.objects[ch.object];
        FrameData::Candidates& scratch = f.candidates[static_cast<std::size_t>(slot)];
        setupChunk(f, ch, scratch, k);
        if (o.shading == ShadingMode::Flat) lightFaces(f, o, scratch, k);
    });
    auto t2 = Clock::now();
    if (f.gouraudAfterSetup)
        pool.forEach(ranges.size(), [&](std::size_t i, int slot) {
            const FrameData::VertexRange& r = ranges[i];
            const ObjectFrame& o = f.objects[r.object];
            if (o.shading == ShadingMode::Gouraud)
                lightUsedVertices(f, o, r.begin, r.end, f.candidates[static_cast<std::size_t>(slot)], k);
        });
    if (stats) {
        stats->vertexMs = std::chrono::duration<double, std::milli>((t1 - t0) + (Clock::now() - t2)).count();
        stats->triangleMs = std::chrono::duration<double, std::milli>(t2 - t1).count();
    }
}

}  // namespace shadelab::detail
