// The fast path, by stage: the resolve pass: the tile's pixels lit (Phong), or interpolated (Gouraud, flat), and written.
//
// A Highway "-inl.h": no include guard of its own but a per-target toggle, because
// src/render/kernels_simd.cpp (read its opening comment first) includes it once for each x86 target
// it compiles, after raster-inl.h, whose names it uses.
#if defined(SHADELAB_RENDER_SIMD_RESOLVE_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef SHADELAB_RENDER_SIMD_RESOLVE_INL_H_
#undef SHADELAB_RENDER_SIMD_RESOLVE_INL_H_
#else
#define SHADELAB_RENDER_SIMD_RESOLVE_INL_H_
#endif

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace shadelab::detail {
namespace HWY_NAMESPACE {
namespace {

// ---------------------------------------------------------------------------------------------
// The resolve pass: (1) the pixels that are lit here (Phong) or turned into normal colours are
// grouped by object into units of one vector and done K units at a time, their colour written
// over attr 0–2; (2) every block's colours become bytes.

// The unit normal of Phong pixels from the stored normal n (kernels_ref.cpp phongNormal); lanes
// whose n is 0 take the face's normal (flipped on back faces), looked up one by one.
template <int K>
V3<K> PhongNormal(const FrameData& f, const V3<K>& n, const Mk<K>& lanes, const std::uint32_t* const (&face)[K],
                  const std::uint32_t* const (&object)[K]) {
    const DF d;
    const Pk<K> len = Sqrt(Dot(n, n));
    V3<K> N = Scale(n, C<K>(1.0f) / len);
    for (int k = 0; k < K; ++k) {
        const MF ok = len.v[k] > hn::Zero(d);
        if (hn::AllTrue(d, hn::Or(ok, hn::Not(lanes.m[k])))) continue;
        alignas(64) float x[kN], y[kN], z[kN], okf[kN];
        hn::Store(N.x.v[k], d, x);
        hn::Store(N.y.v[k], d, y);
        hn::Store(N.z.v[k], d, z);
        hn::Store(hn::IfThenElseZero(ok, hn::Set(d, 1.0f)), d, okf);
        for (std::size_t i = 0; i < kN; ++i) {
            if (okf[i] != 0.0f) continue;
            Vec3 fn = faceNormalWorld(f, face[k][i]);
            if (object[k][i] & kBackSide) fn = -fn;
            x[i] = fn.x, y[i] = fn.y, z[i] = fn.z;
        }
        N.x.v[k] = hn::Load(d, x), N.y.v[k] = hn::Load(d, y), N.z.v[k] = hn::Load(d, z);
    }
    return N;
}

#ifndef SHADELAB_RESOLVE_PACK
#define SHADELAB_RESOLVE_PACK 2
#endif
constexpr int kResolvePack = SHADELAB_RESOLVE_PACK;  // units shaded together

// One pack of units of object o: their colours (or normal colours) over attr 0–2.
void ShadeUnits(const FrameData& f, const ObjectFrame& o, TileScratch& s, const std::uint32_t* units, int count) {
    constexpr int K = kResolvePack;
    const DF d;
    const DU du;
    TileBlock* blk[K];
    std::size_t lane[K];
    Mk<K> mine;
    V3<K> a, n;
    const std::uint32_t* faces[K];
    const std::uint32_t* objects[K];
    const std::uint32_t oi = static_cast<std::uint32_t>(&o - f.objects.data());
    for (int k = 0; k < K; ++k) {
        const std::uint32_t u = units[std::min(k, count - 1)];
        blk[k] = &s.blocks[u / kSub];
        lane[k] = (u % kSub) * kN;
        const MF covered = hn::Load(d, blk[k]->depth + lane[k]) < hn::Set(d, 1.0f);
        const VU words = hn::And(hn::Load(du, blk[k]->object + lane[k]), hn::Set(du, ~kBackSide));
        mine.m[k] = k < count ? hn::And(covered, hn::RebindMask(d, words == hn::Set(du, oi))) : hn::FirstN(d, 0);
        a.x.v[k] = hn::Load(d, blk[k]->attr[0] + lane[k]);
        a.y.v[k] = hn::Load(d, blk[k]->attr[1] + lane[k]);
        a.z.v[k] = hn::Load(d, blk[k]->attr[2] + lane[k]);
        faces[k] = blk[k]->face + lane[k];
        objects[k] = blk[k]->object + lane[k];
    }
    V3<K> c;
    const Pk<K> half = C<K>(0.5f);
    // Phong's interpolated normal, or a textured flat or Gouraud pixel's diffuse terms.
    for (int k = 0; k < K; ++k) {
        n.x.v[k] = hn::Load(d, blk[k]->attr[3] + lane[k]);
        n.y.v[k] = hn::Load(d, blk[k]->attr[4] + lane[k]);
        n.z.v[k] = hn::Load(d, blk[k]->attr[5] + lane[k]);
    }
    // A textured object's texels, one lane at a time (sampleTexture: the same lookup on every path).
    V3<K> texel;
    if (o.texture) {
        alignas(64) float tx[K * kN], ty[K * kN], tz[K * kN], ok[K * kN];
        for (int k = 0; k < K; ++k) hn::Store(hn::IfThenElseZero(mine.m[k], hn::Set(d, 1.0f)), d, ok + k * kN);
        for (int k = 0; k < K; ++k) {
            const TexBlock& tb = s.tex[(k < count ? units[k] : units[count - 1]) / kSub];
            for (std::size_t i = 0; i < kN; ++i) {
                const std::size_t j = k * kN + i;
                Rgb v(0.0f);
                if (ok[j] != 0.0f) v = sampleTexture(*o.texture, tb.st[0][lane[k] + i], tb.st[1][lane[k] + i], tb.st[2][lane[k] + i]);
                tx[j] = v.x, ty[j] = v.y, tz[j] = v.z;
            }
        }
        for (int k = 0; k < K; ++k) {
            texel.x.v[k] = hn::Load(d, tx + k * kN);
            texel.y.v[k] = hn::Load(d, ty + k * kN);
            texel.z.v[k] = hn::Load(d, tz + k * kN);
        }
    }
    if (o.shading == ShadingMode::Phong) {
        // Lanes not this object's keep another tile's attributes: their N zeroed, they are lit
        // by no light and ask no shadow ray (a tile's queries must be the same frame after frame
        // for its visibility log, FrameData::visibility, whichever tile this scratch drew last).
        V3<K> N = PhongNormal(f, n, mine, faces, objects);
        for (int k = 0; k < K; ++k) {
            N.x.v[k] = hn::IfThenElseZero(mine.m[k], N.x.v[k]);
            N.y.v[k] = hn::IfThenElseZero(mine.m[k], N.y.v[k]);
            N.z.v[k] = hn::IfThenElseZero(mine.m[k], N.z.v[k]);
        }
        NoSink sink;
        c = f.output == Output::Color ? Shade(f, o, a, N, sink, faces, Terms::All, o.texture ? &texel : nullptr)
                                      : Add(Scale(N, half), Splat<K>(Vec3(0.5f)));
    } else if (o.texture) {  // textured flat and Gouraud: the rest plus texel × the diffuse terms
        c = {a.x + texel.x * n.x, a.y + texel.y * n.y, a.z + texel.z * n.z};
    } else {  // normals output of flat and Gouraud pixels
        c = Add(Scale(a, half), Splat<K>(Vec3(0.5f)));
    }
    for (int k = 0; k < count; ++k) {
        StoreMasked(mine.m[k], c.x.v[k], blk[k]->attr[0] + lane[k]);
        StoreMasked(mine.m[k], c.y.v[k], blk[k]->attr[1] + lane[k]);
        StoreMasked(mine.m[k], c.z.v[k], blk[k]->attr[2] + lane[k]);
    }
}

// Copies one image row segment; whole cache lines of an aligned destination are streamed.
void WriteRow(std::uint8_t* dst, const std::uint8_t* src, std::size_t bytes) {
    const hn::ScalableTag<std::uint8_t> d8;
    const std::size_t n = hn::Lanes(d8);
    if ((reinterpret_cast<std::uintptr_t>(dst) & 63) != 0 || bytes % 64 != 0 || n > 64) {
        std::memcpy(dst, src, bytes);
        return;
    }
    for (std::size_t i = 0; i < bytes; i += n) hn::Stream(hn::LoadU(d8, src + i), d8, dst + i);
}

void WriteNoIds(IdBuffers* ids, int width, int x0, int y0, int cols, int rows) {
    for (int j = 0; j < rows; ++j) {
        const std::size_t p = static_cast<std::size_t>(y0 + j) * width + x0;
        std::fill_n(ids->object.begin() + static_cast<std::ptrdiff_t>(p), cols, IdBuffers::kNone);
        std::fill_n(ids->face.begin() + static_cast<std::ptrdiff_t>(p), cols, IdBuffers::kNone);
    }
}

// The bytes of one vector of a block (values 0–255, as ToByte gives them) into the block's
// rows, row j of the block at kRowPitch·j. With 128-bit parts each part is one block row of
// 4 pixels: their bytes packed as r | g << 8 | b << 16 and the row's 12 RGB bytes gathered to
// the front of the part (16 bytes a row); one lane at a time (scalar) they are interleaved.
#if HWY_TARGET == HWY_SCALAR
constexpr std::size_t kRowPitch = 12;
HWY_INLINE void StoreBlockRows(DF, VI r, VI g, VI b, std::uint8_t* out) {
    const D8 d8;
    hn::StoreInterleaved3(hn::DemoteTo(d8, r), hn::DemoteTo(d8, g), hn::DemoteTo(d8, b), d8, out);
}
#else
constexpr std::size_t kRowPitch = 16;
HWY_INLINE void StoreBlockRows(DF, VI r, VI g, VI b, std::uint8_t* out) {
    const hn::Repartition<std::uint8_t, DF> d8;
    alignas(64) static constexpr std::uint8_t kGather[64] = {
        0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, 0x80, 0x80, 0x80, 0x80, 0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, 0x80, 0x80, 0x80, 0x80,
        0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, 0x80, 0x80, 0x80, 0x80, 0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, 0x80, 0x80, 0x80, 0x80};
    const VI rgb = hn::Or(hn::Or(r, hn::ShiftLeft<8>(g)), hn::ShiftLeft<16>(b));
    hn::StoreU(hn::TableLookupBytes(hn::BitCast(d8, rgb), hn::Load(d8, kGather)), d8, out);
}
#endif

void ResolveTile(const FrameData& f, const TileTask& tile, TileScratch& s, Image& img, IdBuffers* ids) {
    const DF d;
    const DU du;
    const int blocksX = (tile.x1 - tile.x0) / 4 + 1, blocksY = (tile.y1 - tile.y0) / 4 + 1;

    // (1) Units: (block, vector) × object, for the objects lit here. A tile of one object (its
    // list says so) needs no grouping: a unit per vector with a covered pixel.
    s.units.clear();
    bool mixed = false;
    auto litHere = [&](std::uint32_t oi) {
        const ObjectFrame& o = f.objects[oi];
        return o.shading == ShadingMode::Phong || o.texture || f.output != Output::Color;
    };
    const std::uint32_t sole = s.soleObject;
    const bool grouped = sole == TileScratch::kMixed;
    if (grouped || litHere(sole))
        for (int by = 0; by < blocksY; ++by)
            for (int bx = 0; bx < blocksX; ++bx) {
                const int b = by * kTileBlocks + bx;
                if (!TileScratch::test(s.touched, b)) continue;
                const TileBlock& blk = s.blocks[b];
                for (std::size_t sv = 0; sv < kSub; ++sv) {
                    const std::size_t k0 = sv * kN;
                    const std::uint64_t unit = static_cast<std::uint64_t>(b) * kSub + sv;
                    MF remaining = hn::Load(d, blk.depth + k0) < hn::Set(d, 1.0f);
                    if (!grouped) {
                        if (!hn::AllFalse(d, remaining)) s.units.push_back((std::uint64_t{sole} << 32) | unit);
                        continue;
                    }
                    const VU words = hn::And(hn::Load(du, blk.object + k0), hn::Set(du, ~kBackSide));
                    while (!hn::AllFalse(d, remaining)) {
                        const std::uint32_t oi = blk.object[k0 + static_cast<std::size_t>(hn::FindFirstTrue(d, remaining))] & ~kBackSide;
                        remaining = hn::AndNot(hn::RebindMask(d, words == hn::Set(du, oi)), remaining);
                        if (!litHere(oi)) continue;
                        if (!s.units.empty() && (s.units.back() >> 32) != oi) mixed = true;
                        s.units.push_back((std::uint64_t{oi} << 32) | unit);
                    }
                }
            }
    if (mixed) std::stable_sort(s.units.begin(), s.units.end(), [](std::uint64_t a, std::uint64_t b) { return (a >> 32) < (b >> 32); });
    for (std::size_t i = 0; i < s.units.size();) {
        const std::uint32_t oi = static_cast<std::uint32_t>(s.units[i] >> 32);
        std::uint32_t pack[kResolvePack];
        int count = 0;
        while (count < kResolvePack && i < s.units.size() && (s.units[i] >> 32) == oi)
            pack[count++] = static_cast<std::uint32_t>(s.units[i++]);
        ShadeUnits(f, f.objects[oi], s, pack, count);
    }

    // (2) Bytes, four image rows at a time: staged, then written whole (streaming stores when
    // the rows are cache-line aligned, as for a 1920-wide image), so that writing the image
    // does not stall on reading it first.
    const int tileWidth = tile.x1 - tile.x0 + 1;
    const std::size_t rowBytes = static_cast<std::size_t>(3 * tileWidth);
    const VF bg[3] = {hn::Set(d, f.background.r), hn::Set(d, f.background.g), hn::Set(d, f.background.b)};
    alignas(64) std::uint8_t blocks[kTileBlocks][64];  // a row of blocks, each as 4 rows of 4 RGB pixels kRowPitch apart
    alignas(64) std::uint8_t stage[4][3 * kTile + 64];  // the same as 4 image rows (and room for a row's last 16-byte copy)
    for (int by = 0; by < blocksY; ++by) {
        const int yAbs = tile.y0 + 4 * by;
        const int rows = std::min(4, tile.y1 - yAbs + 1);
        const std::uint64_t rowBits = (s.touched[by >> 2] >> (16 * (by & 3))) & 0xFFFF;
        if (!rowBits) {  // four rows of background
            for (int j = 0; j < rows; ++j) WriteRow(img.pixel(tile.x0, yAbs + j), f.backgroundRow.data(), rowBytes);
            if (ids) WriteNoIds(ids, img.width, tile.x0, yAbs, tileWidth, rows);
            continue;
        }
        for (int bx = 0; bx < blocksX; ++bx) {
            if (!((rowBits >> bx) & 1)) continue;
            const TileBlock& blk = s.blocks[by * kTileBlocks + bx];
            for (std::size_t sv = 0; sv < kSub; ++sv) {
                const std::size_t k0 = sv * kN;
                const MF covered = hn::Load(d, blk.depth + k0) < hn::Set(d, 1.0f);
                const VI r = ToByte(d, hn::IfThenElse(covered, hn::Load(d, blk.attr[0] + k0), bg[0]), f.srgb);
                const VI g = ToByte(d, hn::IfThenElse(covered, hn::Load(d, blk.attr[1] + k0), bg[1]), f.srgb);
                const VI b = ToByte(d, hn::IfThenElse(covered, hn::Load(d, blk.attr[2] + k0), bg[2]), f.srgb);
                StoreBlockRows(d, r, g, b, blocks[bx] + kRowPitch * kN / 4 * sv);
            }
        }
        // Rows from the blocks (read well after they were written: no store-forwarding stall),
        // 16 bytes a copy, each overwriting the last one's 4 bytes past its pixels.
        static_assert(kRowPitch == 12 || kRowPitch >= 16);
        constexpr std::size_t kCopy = kRowPitch >= 16 ? 16 : 12;
        for (int bx = 0; bx < blocksX; ++bx) {
            const bool lit = (rowBits >> bx) & 1;
            for (int j = 0; j < 4; ++j)
                std::memcpy(stage[j] + 12 * bx, lit ? blocks[bx] + kRowPitch * j : f.backgroundRow.data(), kCopy);
        }
        for (int j = 0; j < rows; ++j) WriteRow(img.pixel(tile.x0, yAbs + j), stage[j], rowBytes);
        if (ids) {
            for (int bx = 0; bx < blocksX; ++bx) {
                const int xAbs = tile.x0 + 4 * bx;
                const int cols = std::min(4, tile.x1 - xAbs + 1);
                const int b = by * kTileBlocks + bx;
                if (!((rowBits >> bx) & 1)) {
                    WriteNoIds(ids, img.width, xAbs, yAbs, cols, rows);
                    continue;
                }
                const TileBlock& blk = s.blocks[b];
                for (int j = 0; j < rows; ++j)
                    for (int i = 0; i < cols; ++i) {
                        const int k = 4 * j + i;
                        const std::size_t p = static_cast<std::size_t>(yAbs + j) * img.width + xAbs + i;
                        const bool hit = blk.depth[k] < 1.0f;
                        ids->object[p] = hit ? (blk.object[k] & ~kBackSide) : IdBuffers::kNone;
                        ids->face[p] = hit ? blk.face[k] : IdBuffers::kNone;
                    }
            }
        }
    }
    // The streaming stores are ordered (hwy::FlushStream) once per worker, after its last tile
    // (CpuRenderer's tile stage): a fence after every tile waited for each tile's rows to drain.
}

}  // namespace
}  // namespace HWY_NAMESPACE
}  // namespace shadelab::detail
HWY_AFTER_NAMESPACE();

#endif  // per-target toggle
