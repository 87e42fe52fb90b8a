// One frame of the CPU renderer, as data: what the vertex stage, the triangle stage and the
// tile stage produce and read. The renderer keeps one FrameData and reuses its buffers from
// frame to frame (frame memory is allocated once: see util/buffer.h); the probe builds one
// the same way, so it sees exactly the triangles, depths and colours the renderer saw.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string_view>
#include <vector>

#include <shadelab/image.h>
#include <shadelab/occlusion.h>
#include <shadelab/raster.h>
#include <shadelab/render.h>
#include <shadelab/scene.h>
#include <shadelab/shade.h>
#include <shadelab/texture.h>

#include "util/buffer.h"
#include "util/parallel.h"

namespace shadelab::detail {

inline constexpr int kTile = 64;                     ///< tiles are 64 × 64 pixels
inline constexpr int kBlock = 4;                     ///< of 4 × 4-pixel blocks
inline constexpr int kTileBlocks = kTile / kBlock;   ///< 16 blocks a side
inline constexpr int kTileBlockCount = kTileBlocks * kTileBlocks;

/// An object as the frame draws it.
struct ObjectFrame {
    ShadingMode shading = ShadingMode::Phong;
    Reflection reflection;
    Material material;
    lanes::ModelConstants modelConstants;  ///< what the reflection models read of the material (n, α, Oren–Nayar's A, B, F0)
    Rgb globalTerm{0.0f};          ///< Ke + Ka·A
    std::uint32_t firstVertex = 0, vertexCount = 0;
    std::uint32_t firstFace = 0, faceCount = 0;
    std::uint32_t firstLight = 0;  ///< into FrameData::lightParams
    const Mesh* mesh = nullptr;                 ///< positions, corners, faceStart (object space)
    const std::vector<Vec3>* normals = nullptr;  ///< object-space vertex normals (the mesh's, or eq. 10.9's)
    Mat4 model{1.0f};
    Mat3 normalMatrix{1.0f};
    /// The model matrix mirrors (det < 0): the object's triangles are set up with their last two
    /// corners swapped, so that its front faces stay the ones the mesh winds counter-clockwise
    /// seen from outside (GL: glFrontFace(GL_CW) for such an object).
    bool mirrored = false;
    /// The diffuse texture, when the object has one and texture coordinates for it, and the
    /// output is colour; then `uvs` are the mesh's (s, t) per vertex.
    const Texture* texture = nullptr;
    const std::vector<Vec2>* uvs = nullptr;
};

/// What the raster pass stores per pixel: up to 6 attributes (see TileBlock::attr), then for a
/// textured object (s, t, ρ) in TileScratch::tex.
inline constexpr int kAttributes = 9;

/// A fixed range of one object's faces, set up together; its triangles binned into tiles.
/// Chunks are written by different threads side by side: each on its own cache lines (the
/// buffers' sizes change per triangle).
struct alignas(128) TriangleChunk {
    std::uint32_t object = 0, faceBegin = 0, faceEnd = 0;  ///< object-local faces
    std::uint32_t triangleEstimate = 0;                    ///< Σ (corners − 2) over the range
    PodBuffer<raster::ScreenTriangle> tris;
    std::uint32_t tileLo = 1, tileHi = 0;  ///< the tiles (row-major) its triangles touch are in [tileLo, tileHi]; none if tileLo > tileHi
    PodBuffer<std::uint32_t> binStart;    ///< tiles + 1: tile t's entries are binEntries[binStart[t] .. binStart[t+1]), for t in [tileLo, tileHi]
    PodBuffer<std::uint32_t> binEntries;  ///< indices into tris, in submission order
    PodBuffer<std::uint32_t> binCursor;   ///< scratch of the binning
    PodBuffer<std::uint32_t> tileRange;   ///< per triangle: its tiles, x0 | x1 << 8 | y0 << 16 | y1 << 24
};

struct KernelTable;

// The answers of one tile's shadow queries, a log per light, each in the order the tile asked
// that light's (a tile's order is fixed: the same pixels, lanes and lights each frame). A light's
// log is recorded by one frame and replayed by the next while nothing its queries depend on has
// changed (FrameData::visibilityKey and the light's own key): a moved light asks its rays again,
// the others replay. The tile stage sets it for the thread drawing a tile; other stages leave it
// null and ask the BVH.
struct VisibilityLog {
    std::vector<std::uint8_t>* answers = nullptr;  // per light
    std::size_t* next = nullptr;                   // per light: the next answer to replay
    const std::uint8_t* replay = nullptr;          // per light: 1 replayed, 0 recorded
    std::size_t asked = 0;                         // queries answered by the BVH or a shape (not replayed)
};
inline thread_local VisibilityLog* tileVisibility = nullptr;

struct FrameData {
    // Scene-wide settings.
    int width = 0, height = 0;
    Rgb background{0.0f};
    bool srgb = false, twoSided = false;
    raster::Cull cull = raster::Cull::Back;
    FlatSource flatSource = FlatSource::Centroid;
    Viewer viewer = Viewer::Local;
    Vec3 eye{0.0f}, backward{0.0f, 0.0f, 1.0f};
    Rgb ambient{0.0f};
    Mat4 viewProj{1.0f};
    float guard = 1.0f;
    Output output = Output::Color;
    bool allPlanes = false;  ///< set up the weight planes of flat triangles too (the probe reports weights)
    int tilesX = 0, tilesY = 0;
    std::uint8_t backgroundBytes[3] = {0, 0, 0};
    std::vector<std::uint8_t> backgroundRow;  ///< a tile row (64 pixels) of the background

    std::vector<PunctualLight> lights;
    std::vector<ObjectFrame> objects;
    /// Per object and light: the constants of eq. 10.7 that do not depend on the point.
    std::vector<lanes::LightConstants> lightParams;  ///< objects × lights
    std::unique_ptr<OcclusionScene> occlusion;  ///< render.shadows: the scene's triangles in a BVH
    std::uint64_t occlusionKey = 0;             ///< the digest of the geometry it was built from
    /// render.shadows: a digest of all the tile stage's shadow queries depend on but the lights —
    /// the geometry, the camera and image size, each object's shading method, texture and
    /// transform; and per light, of its kind, place, direction and `shadows`. Not materials,
    /// colours, reflection models, attenuation, cones or the encoding. 0: none (no shadows).
    std::uint64_t visibilityKey = 0;
    std::vector<std::uint64_t> lightVisibilityKeys;
    /// The keys the logs below were recorded under (0: none whole), and the logs, per tile and
    /// light ([tile · lights + light]); which lights this frame replays.
    std::uint64_t visibilityRecorded = 0;
    std::vector<std::uint64_t> lightsRecorded;
    std::vector<std::vector<std::uint8_t>> visibility;
    std::vector<std::uint8_t> replayLight;

    /// Whether light li is blocked from the point `at`: render.shadows, the light casts shadows, and the
    /// segment to it (a directional light: the ray towards it) meets the scene.
    bool shadowed(std::size_t li, Vec3 at) const {
        const PunctualLight& l = lights[li];
        if (!occlusion || !l.castsShadow) return false;
        return logged(li, [&] {
            return l.type == PunctualLight::Type::Directional ? occlusion->occludedTowards(at, -l.direction)
                                                              : occlusion->occluded(at, l.position);
        });
    }
    /// A query's answer for light li: the next one of the tile's log for it when that replays,
    /// else asked (and, while it records, written to it).
    template <class Ask>
    static bool logged(std::size_t li, Ask&& ask) {
        VisibilityLog* log = tileVisibility;
        if (!log) return ask();
        std::vector<std::uint8_t>& answers = log->answers[li];
        std::size_t& next = log->next[li];
        if (log->replay[li] && next < answers.size()) return answers[next++] != 0;
        ++log->asked;
        const bool blocked = ask();
        if (log->replay[li]) return blocked;
        answers.push_back(blocked ? 1 : 0);
        ++next;
        return blocked;
    }
    /// No face: a point that is not on one face (a vertex), for the kernels' face arguments.
    static constexpr std::uint32_t kNoFace = 0xFFFFFFFFu;
    /// shadowed(li, at) for a point of face `face` (the global face index, as the id buffers
    /// number them) of object `object`: OcclusionScene::occludedFrom, which needs no ray where the
    /// object's own shape decides (what Phong pixels ask; the same answer on every path).
    bool shadowedFrom(std::size_t li, Vec3 at, std::uint32_t object, std::uint32_t face) const {
        const PunctualLight& l = lights[li];
        if (!occlusion || !l.castsShadow) return false;
        const std::uint32_t local = face - objects[object].firstFace;
        return logged(li, [&] {
            return l.type == PunctualLight::Type::Directional ? occlusion->occludedTowardsFrom(object, local, at, -l.direction)
                                                              : occlusion->occludedFrom(object, local, at, l.position);
        });
    }

    /// When the tile replays light li and its log holds n more answers: `answers` at them (a
    /// byte each, 1 blocked, in the order they were asked), taken, and true; else false and none
    /// taken. Where every one of n lanes asks, the lanes read them in order (the kernels' masks).
    bool replayNext(std::size_t li, std::size_t n, const std::uint8_t*& answers) const {
        VisibilityLog* log = tileVisibility;
        if (!log || !log->replay[li] || !occlusion || !lights[li].castsShadow) return false;
        const std::vector<std::uint8_t>& all = log->answers[li];
        const std::size_t next = log->next[li];
        if (next + n > all.size()) return false;
        log->next[li] = next + n;
        answers = all.data() + next;
        return true;
    }
    /// When the tile replays light li and its log holds an answer for every lane asked
    /// (ask[i] > 0): blocked[i] = 1 or 0 from it, in lane order (0 where not asked), and true;
    /// else false and nothing read (shadowedMany asks).
    bool replaysAll(std::size_t li, const float* ask, std::size_t n, float* blocked) const {
        std::size_t count = 0;
        for (std::size_t i = 0; i < n; ++i) count += ask[i] > 0.0f;
        const std::uint8_t* answer = nullptr;
        if (!replayNext(li, count, answer)) return false;
        for (std::size_t i = 0; i < n; ++i) blocked[i] = ask[i] > 0.0f && *answer++ != 0 ? 1.0f : 0.0f;
        return true;
    }
    /// The most points shadowedMany takes at once.
    static constexpr std::size_t kManyMax = 64;
    /// shadowedFrom (with `faces`: each point's global face on object `object`) or shadowed (no
    /// faces) for the n ≤ kManyMax points at[i] where ask[i], at once: the same answers, logged
    /// and replayed in the same order (i), the rays traced as packets (occludedMany).
    void shadowedMany(std::size_t li, const Vec3* at, const bool* ask, std::size_t n, std::uint32_t object,
                      const std::uint32_t* faces, bool* blocked) const {
        const PunctualLight& l = lights[li];
        for (std::size_t i = 0; i < n; ++i) blocked[i] = false;
        if (!occlusion || !l.castsShadow) return;
        VisibilityLog* log = tileVisibility;
        const bool replay = log && log->replay[li];
        bool toAsk[kManyMax], answer[kManyMax];
        std::uint32_t local[kManyMax];
        for (std::size_t i = 0; i < n; ++i) {
            toAsk[i] = ask[i];
            if (faces) local[i] = faces[i] - objects[object].firstFace;
            if (toAsk[i] && replay && log->next[li] < log->answers[li].size()) {  // replayed: no ray
                blocked[i] = log->answers[li][log->next[li]++] != 0;
                toAsk[i] = false;
            }
        }
        const bool directional = l.type == PunctualLight::Type::Directional;
        occlusion->occludedMany(object, faces ? local : nullptr, at, toAsk, n, directional ? -l.direction : l.position, directional, answer);
        for (std::size_t i = 0; i < n; ++i) {
            if (!toAsk[i]) continue;
            blocked[i] = answer[i];
            if (log) ++log->asked;
            if (log && !replay) log->answers[li].push_back(answer[i] ? 1 : 0), ++log->next[li];
        }
    }

    // Per vertex, all objects' vertices in one range (object o from objects[o].firstVertex).
    PodBuffer<Vec3> P, N;                      ///< world position, unit normal
    PodBuffer<raster::ProjectedVertex> proj;   ///< window position; X = kOutsideX where the outcode is not 0
    PodBuffer<std::uint8_t> outcode;           ///< raster::outcode, or kInvalidVertex
    PodBuffer<Rgb> vertexColor[2];             ///< Gouraud: clamped lit colour, [0] front, [1] back (textured: Terms::NoDiffuse)
    PodBuffer<Rgb> vertexDiffuse[2];           ///< textured Gouraud: the clamped diffuse terms (Terms::Diffuse)
    PodBuffer<std::uint8_t> vertexUsed;        ///< Gouraud: 1 where a triangle left after setup uses the vertex (lightUsedVertices)
    bool gouraudAfterSetup = false;            ///< this frame lights Gouraud vertices after setup, only those used (lightUsedVertices)
    // Per face (flat objects only).
    PodBuffer<Vec3> faceP, faceN;              ///< the point and unit normal a face is lit at
    PodBuffer<Rgb> faceColor[2];               ///< flat: clamped lit colour, [0] front, [1] back (textured: Terms::NoDiffuse)
    PodBuffer<Rgb> faceDiffuse[2];             ///< textured flat: the clamped diffuse terms

    std::vector<TriangleChunk> chunks;         ///< in submission order

    /// Per worker slot: a chunk's triangles as vertex triples before setup, the triage's
    /// output for one batch of them (kTriageBatch), and the lighting of its flat faces.
    struct alignas(128) Candidates {
        PodBuffer<std::uint32_t> v0, v1, v2, face, keep;
        PodBuffer<raster::ScreenTriangle> set;  ///< the triage's finished records (see kSetUp)
        PodBuffer<std::uint32_t> litFace;        ///< flat shading: the faces a chunk lights (litCount); Gouraud: its vertices,
        PodBuffer<Vec3> litP, litN;              ///< the points and normals they are lit at,
        PodBuffer<Rgb> litColor;                 ///< and their colours, before they are put in place
        std::size_t litCount = 0;
    };
    std::vector<Candidates> candidates;
    struct VertexRange {
        std::uint32_t object, begin, end;
    };
    std::vector<VertexRange> vertexRanges;  ///< the vertex stage's work items

    /// V at a world point: towards the eye (local viewer) or the camera's backward axis.
    Vec3 viewVector(Vec3 p) const;
};

/// Candidates per triage call (its set-up records, 16 KiB, stay in L1 until copied).
inline constexpr std::size_t kTriageBatch = 128;
/// In the triage's `keep` list: the candidate's record is already set up.
inline constexpr std::uint32_t kSetUp = 0x80000000u;

/// A vertex with a non-finite clip position: every triangle using it is dropped.
inline constexpr std::uint8_t kInvalidVertex = 0x80;
/// The window X of a vertex that is outside a clip plane (no snapped X is this small).
inline constexpr std::int32_t kOutsideX = std::numeric_limits<std::int32_t>::min();

/// The vertex stage's products, explicit and unfused (the SIMD kernels do the same operations).
inline Vec3 transformPoint(const Mat4& m, Vec3 p) {
    return {m[0][0] * p.x + m[1][0] * p.y + m[2][0] * p.z + m[3][0],
            m[0][1] * p.x + m[1][1] * p.y + m[2][1] * p.z + m[3][1],
            m[0][2] * p.x + m[1][2] * p.y + m[2][2] * p.z + m[3][2]};
}
inline Vec4 clipOf(const Mat4& m, Vec3 p) {
    return {m[0][0] * p.x + m[1][0] * p.y + m[2][0] * p.z + m[3][0],
            m[0][1] * p.x + m[1][1] * p.y + m[2][1] * p.z + m[3][1],
            m[0][2] * p.x + m[1][2] * p.y + m[2][2] * p.z + m[3][2],
            m[0][3] * p.x + m[1][3] * p.y + m[2][3] * p.z + m[3][3]};
}
/// v/|v| as v·(1/|v|), or 0 when |v| is not positive.
inline Vec3 unitOrZero(Vec3 v) {
    const float len = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
    if (!(len > 0.0f)) return Vec3(0.0f);
    const float inv = 1.0f / len;
    return {v.x * inv, v.y * inv, v.z * inv};
}

/// A textured triangle's texture coordinates and scale factor at pixel (x, y), from its weight
/// planes: with r = 1/q, b1 = u·r, b2 = v·r, b0 = (1 − b1) − b2 (raster::pixelWeights),
///   s = (b0·s0 + b1·s1) + b2·s2 (t alike),
///   ∂b1/∂x = (u.dx − b1·q.dx)·r, ∂b2/∂x = (v.dx − b2·q.dx)·r (y alike; the exact derivatives of
///   the perspective-correct weights), ∂s/∂x = (s1 − s0)·∂b1/∂x + (s2 − s0)·∂b2/∂x,
///   ρ = textureScale(…) (GL 2.1 eq. 3.20).
/// The SIMD raster pass computes the same operations lane-wise.
void textureCoordinates(const FrameData& f, const ObjectFrame& o, const raster::ScreenTriangle& t, int x, int y, float out[3]);

/// Unit world-space face normal: the object-space Newell normal (the cross product for a
/// triangle) by the normal matrix; 0 for a degenerate face. Global face index.
Vec3 faceNormalWorld(const FrameData& f, std::uint32_t face);

/// The working set of one 4 × 4 block of a tile, lane k being pixel (k & 3, k >> 2) of the
/// block: nine cache lines side by side. Coverage is depth < 1.
struct TileBlock {
    float depth[16];
    std::uint32_t object[16];  ///< object index | kBackSide when lit as a back face
    std::uint32_t face[16];    ///< global face index
    /// What the resolve pass needs: flat and Gouraud the colour (or the normal) in 0–2; Phong
    /// the interpolated position in 0–2 and the interpolated (flipped, not renormalized) normal
    /// in 3–5.
    float attr[6][16];
};

/// A textured pixel's (s, t, ρ), beside its block (only textured objects write it).
struct TexBlock {
    float st[3][16];
};

/// The per-pixel working set of one tile: its 16 × 16 blocks, row by row.
struct TileScratch {
    alignas(64) TileBlock blocks[kTileBlockCount];
    alignas(64) TexBlock tex[kTileBlockCount];
    std::uint64_t cleared[4] = {0, 0, 0, 0};  ///< blocks whose depth has been set to 1 this tile
    std::uint64_t touched[4] = {0, 0, 0, 0};  ///< blocks with at least one covered pixel
    std::vector<const raster::ScreenTriangle*> list;  ///< this tile's triangles, in submission order
    std::vector<std::uint64_t> units;  ///< the resolve pass's work list: object << 32 | block·vectors + vector
    /// The one object all of this tile's triangles belong to, or kMixed (set with `list`): the
    /// resolve pass then needs no per-vector grouping by object.
    std::uint32_t soleObject = kMixed;
    static constexpr std::uint32_t kMixed = 0xFFFFFFFFu;

    static bool test(const std::uint64_t (&bits)[4], int b) { return (bits[b >> 6] >> (b & 63)) & 1; }
    static void set(std::uint64_t (&bits)[4], int b) { bits[b >> 6] |= std::uint64_t{1} << (b & 63); }
    void reset() { cleared[0] = cleared[1] = cleared[2] = cleared[3] = touched[0] = touched[1] = touched[2] = touched[3] = 0; }
    /// Block b, its depth set to 1 (cleared) the first time it is asked for in this tile.
    TileBlock& clearedBlock(int b) {
        TileBlock& k = blocks[b];
        if (!test(cleared, b)) {
            for (float& z : k.depth) z = 1.0f;
            set(cleared, b);
        }
        return k;
    }
};

inline constexpr std::uint32_t kBackSide = 0x80000000u;

/// One tile: its pixel rectangle inside the image.
struct TileTask {
    int x0, y0, x1, y1;  ///< inclusive
};

/// The arithmetic of the tile stage and of the lighting before rasterization: the SIMD fast
/// path (one table per Highway target) or the scalar reference. The pipeline around it is the
/// same, so coverage, depth, attributes and the visible triangle do not depend on the table.
struct KernelTable {
    const char* name;  ///< "off" for the reference, else the target ("avx512", "avx2", "sse4", "scalar")
    /// The vertex stage for vertices [b, e) of object o: world P and N, outcode, window position
    /// (where the outcode is 0). Every table computes the same bits (the SIMD ones mirror the
    /// scalar one operation for operation), so the triangles are the same on every path.
    void (*transformVertices)(FrameData& f, const ObjectFrame& o, std::uint32_t b, std::uint32_t e);
    /// Triangle setup for many candidates at once. Of the n triangles with vertices (v0[i],
    /// v1[i], v2[i]), writes to `keep` (in order) the indices of those that may produce a
    /// rasterizable triangle, and returns their number. A triangle left out is one that setup
    /// rejects: degenerate, a culled back face, no pixel centre in its bounds, or (bounds of at
    /// most 2 × 2 centres) none covered. Where keep[j] has kSetUp set, set[j] is the triangle
    /// set up, exactly as raster::setupTriangle would (all but vertex, face and object); the
    /// others — a vertex outside a clip plane, or edges too long for 32-bit arithmetic — are
    /// left to the scalar setup. The reference keeps all and sets up none.
    std::size_t (*triage)(const FrameData& f, const std::uint32_t* v0, const std::uint32_t* v1, const std::uint32_t* v2,
                          std::size_t n, raster::Planes planes, std::uint32_t* keep, raster::ScreenTriangle* set);
    /// Lights n points (unit N, negated when `flip`) of object o; writes clamped colours of the
    /// chosen terms.
    void (*shadePoints)(const FrameData& f, const ObjectFrame& o, const Vec3* P, const Vec3* N, bool flip,
                        std::size_t n, Terms terms, Rgb* out);
    /// Raster pass: coverage, depth test and the attributes of the nearest triangle per pixel.
    void (*rasterTile)(const FrameData& f, const TileTask& t, TileScratch& s);
    /// Resolve pass: each pixel's colour into the image (and the id buffers). The image rows may be
    /// written with streaming stores: the caller orders them (hwy::FlushStream) before the frame is done.
    void (*resolveTile)(const FrameData& f, const TileTask& t, TileScratch& s, Image& img, IdBuffers* ids);
    /// The probe: what the raster pass stores for triangle t at pixel (x, y) (kAttributes).
    void (*interpolate)(const FrameData& f, const raster::ScreenTriangle& t, int x, int y, float attr[kAttributes]);
    /// The probe: eq. 10.7 at one point with every term recorded (V from P, as shadePoints and
    /// the resolve pass compute it), `face` the global face P lies on (a Phong pixel's) or kNoFace.
    /// `texel`: a textured Phong pixel's texel, which scales Kd. Returns the unclamped sum.
    Rgb (*evaluate)(const FrameData& f, const ObjectFrame& o, Vec3 P, Vec3 N, std::uint32_t face, const Rgb* texel,
                    SurfacePoint& at, std::vector<LightTerms>& terms);
    /// The probe: the unit normal the resolve pass lights a Phong pixel with, from the stored
    /// (flipped) interpolated normal; a zero normal falls back to the face's, flipped by `back`.
    Vec3 (*phongNormal)(const FrameData& f, Vec3 n, std::uint32_t face, bool back);
    /// Final pixel values of n colours: clamp, optional sRGB, round(255·c).
    void (*toBytes)(const float* rgb, std::size_t n, bool srgb, std::uint8_t* out);
    /// Tests: the power function of this path, x^n for n pixels (powSafe's conventions).
    void (*pow)(const float* x, float n, std::size_t count, float* out);
    /// Tests: the exponential of this path (Beckmann's D).
    void (*exp)(const float* x, std::size_t count, float* out);
};

/// The reference (scalar, libm) table.
const KernelTable& referenceKernels();
/// The SIMD tables this build has and this CPU can run, best first.
const std::vector<const KernelTable*>& simdKernels();
/// The table for a --simd value: "auto", "off", or a target name. Throws InputError.
const KernelTable& kernelsFor(std::string_view simd);

/// Fills the scene-wide part of a frame, the object list and the chunk list (no per-vertex
/// work yet).
void beginFrame(const Scene& scene, const RenderOptions& options, const KernelTable& k, NormalCache& normals,
                FrameData& f);

/// How much triangle storage reserveFrame makes room for.
enum class Reserve {
    /// Every candidate triangle kept (nothing culled or off screen): no frame allocates after
    /// it (CpuRenderer::prepare, for the frames that follow).
    Everything,
    /// A quarter of them, more as a frame needs it: a one-shot frame touches about the memory it
    /// uses (a 1M-triangle sphere keeps a fifth of its triangles; the rest, 100 MB, was faulted
    /// in for nothing).
    Quarter,
};

/// Sizes the frame's buffers for the scene (beginFrame must have run) and `slots` workers:
/// vertex, face and triangle storage, touched once now.
void reserveFrame(FrameData& f, int slots, Reserve triangles);

/// The vertex stage (world and window positions, Gouraud colours) and the triangle stage
/// (flat colours, clipping, setup, binning), on the pool.
void runGeometry(FrameData& f, const KernelTable& k, WorkerPool& pool, RenderStats* stats = nullptr);

}  // namespace shadelab::detail
