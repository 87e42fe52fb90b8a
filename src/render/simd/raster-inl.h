// The fast path, by stage: the raster pass: coverage and depth of a tile's triangles over its 4 × 4 blocks.
//
// A Highway "-inl.h": no include guard of its own but a per-target toggle, because
// src/render/kernels_simd.cpp (read its opening comment first) includes it once for each x86 target
// it compiles, after setup-inl.h, whose names it uses.
#if defined(SHADELAB_RENDER_SIMD_RASTER_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef SHADELAB_RENDER_SIMD_RASTER_INL_H_
#undef SHADELAB_RENDER_SIMD_RASTER_INL_H_
#else
#define SHADELAB_RENDER_SIMD_RASTER_INL_H_
#endif

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace shadelab::detail {
namespace HWY_NAMESPACE {
namespace {

// ---------------------------------------------------------------------------------------------
// The raster pass.

struct VF3 {
    VF x, y, z;
};
HWY_INLINE VF3 Broadcast(DF d, Vec3 v) { return {hn::Set(d, v.x), hn::Set(d, v.y), hn::Set(d, v.z)}; }

// What a triangle contributes to the tile buffers, per mode: its constants, broadcast once.
// The textured kinds (ConstantSplit, InterpolatedSplit, PhongTextured) also write (s, t, ρ);
// the split ones carry a colour without the diffuse terms and the diffuse terms (0–2, 3–5).
struct TriAttributes {
    enum Kind { Constant, Interpolated3, Phong, ConstantSplit, InterpolatedSplit, PhongTextured } kind = Constant;
    bool flip = false;
    // Only what `kind` uses is set (no zeroing: this is built once per triangle and tile).
    VF3 c;               // Constant: the value
    VF3 a0, a1, a2;      // Interpolated3 / Phong: the vertex values (Phong: positions)
    VF3 n0, n1, n2;      // Phong: the vertex normals; split: the diffuse terms (ConstantSplit: n0)
    VF qc, qx, qy, uc, ux, uy, vc, vx, vy;
    VF s0, s1, s2, t0, t1, t2;  // textured: (s, t) at the vertices,
    VF ds1, ds2, dt1, dt2, w, h;  // the differences from vertex 0 to 1 and 2, the texture's size
};

constexpr bool Textured(TriAttributes::Kind k) { return k >= TriAttributes::ConstantSplit; }

HWY_INLINE void PrepareAttributes(DF d, const FrameData& f, const raster::ScreenTriangle& t, TriAttributes& a) {
    const ObjectFrame& o = f.objects[t.object];
    const int side = (f.twoSided && !t.frontFacing()) ? 1 : 0;
    const bool normals = f.output == Output::Normals;
    auto planes = [&] {
        a.qc = hn::Set(d, t.q.c), a.qx = hn::Set(d, t.q.dx), a.qy = hn::Set(d, t.q.dy);
        a.uc = hn::Set(d, t.u.c), a.ux = hn::Set(d, t.u.dx), a.uy = hn::Set(d, t.u.dy);
        a.vc = hn::Set(d, t.v.c), a.vx = hn::Set(d, t.v.dx), a.vy = hn::Set(d, t.v.dy);
    };
    const bool textured = o.texture != nullptr;  // colour output only
    if (textured) {
        planes();
        const std::vector<Vec2>& uv = *o.uvs;
        const Vec2 p0 = uv[t.vertex[0] - o.firstVertex], p1 = uv[t.vertex[1] - o.firstVertex], p2 = uv[t.vertex[2] - o.firstVertex];
        a.s0 = hn::Set(d, p0.x), a.s1 = hn::Set(d, p1.x), a.s2 = hn::Set(d, p2.x);
        a.t0 = hn::Set(d, p0.y), a.t1 = hn::Set(d, p1.y), a.t2 = hn::Set(d, p2.y);
        a.ds1 = hn::Set(d, p1.x - p0.x), a.ds2 = hn::Set(d, p2.x - p0.x);
        a.dt1 = hn::Set(d, p1.y - p0.y), a.dt2 = hn::Set(d, p2.y - p0.y);
        a.w = hn::Set(d, static_cast<float>(o.texture->width()));
        a.h = hn::Set(d, static_cast<float>(o.texture->height()));
    }
    switch (o.shading) {
        case ShadingMode::Flat: {
            a.kind = textured ? TriAttributes::ConstantSplit : TriAttributes::Constant;
            Vec3 c = normals ? f.faceN[t.face] : f.faceColor[side][t.face];
            if (normals && side) c = -c;
            a.c = Broadcast(d, c);
            if (textured) a.n0 = Broadcast(d, f.faceDiffuse[side][t.face]);
            break;
        }
        case ShadingMode::Gouraud: {
            a.kind = textured ? TriAttributes::InterpolatedSplit : TriAttributes::Interpolated3;
            const PodBuffer<Vec3>& src = normals ? f.N : f.vertexColor[side];
            a.a0 = Broadcast(d, src[t.vertex[0]]);
            a.a1 = Broadcast(d, src[t.vertex[1]]);
            a.a2 = Broadcast(d, src[t.vertex[2]]);
            if (textured) {
                a.n0 = Broadcast(d, f.vertexDiffuse[side][t.vertex[0]]);
                a.n1 = Broadcast(d, f.vertexDiffuse[side][t.vertex[1]]);
                a.n2 = Broadcast(d, f.vertexDiffuse[side][t.vertex[2]]);
            }
            planes();
            break;
        }
        case ShadingMode::Phong:
            a.kind = textured ? TriAttributes::PhongTextured : TriAttributes::Phong;
            a.flip = side == 1;
            a.a0 = Broadcast(d, f.P[t.vertex[0]]);
            a.a1 = Broadcast(d, f.P[t.vertex[1]]);
            a.a2 = Broadcast(d, f.P[t.vertex[2]]);
            a.n0 = Broadcast(d, f.N[t.vertex[0]]);
            a.n1 = Broadcast(d, f.N[t.vertex[1]]);
            a.n2 = Broadcast(d, f.N[t.vertex[2]]);
            planes();
            break;
    }
}

HWY_INLINE VF3 Interp(VF w0, VF w1, VF w2, const VF3& a0, const VF3& a1, const VF3& a2) {
    return {w0 * a0.x + w1 * a1.x + w2 * a2.x, w0 * a0.y + w1 * a1.y + w2 * a2.y, w0 * a0.z + w1 * a1.z + w2 * a2.z};
}

// The attributes at lanes (fx, fy) relative to the triangle's (minX, minY) (kernels_ref.cpp
// interpolate, lane-wise).
template <TriAttributes::Kind kKind>
HWY_INLINE void Attributes(DF d, const TriAttributes& a, VF fx, VF fy, VF out[kAttributes]) {
    constexpr bool kConstant = kKind == TriAttributes::Constant || kKind == TriAttributes::ConstantSplit;
    if constexpr (kConstant) {
        out[0] = a.c.x, out[1] = a.c.y, out[2] = a.c.z;
        if constexpr (kKind == TriAttributes::ConstantSplit) out[3] = a.n0.x, out[4] = a.n0.y, out[5] = a.n0.z;
    }
    if constexpr (!kConstant || Textured(kKind)) {
        const VF q = a.qc + a.qx * fx + a.qy * fy;
        const VF u = a.uc + a.ux * fx + a.uy * fy;
        const VF v = a.vc + a.vx * fx + a.vy * fy;
        const VF r = hn::Set(d, 1.0f) / q;
        const VF b1 = u * r, b2 = v * r;
        const VF b0 = hn::Set(d, 1.0f) - b1 - b2;
        if constexpr (!kConstant) {
            const VF3 x = Interp(b0, b1, b2, a.a0, a.a1, a.a2);
            out[0] = x.x, out[1] = x.y, out[2] = x.z;
        }
        if constexpr (kKind == TriAttributes::Phong || kKind == TriAttributes::PhongTextured) {
            VF3 n = Interp(b0, b1, b2, a.n0, a.n1, a.n2);
            if (a.flip) n = {hn::Neg(n.x), hn::Neg(n.y), hn::Neg(n.z)};
            out[3] = n.x, out[4] = n.y, out[5] = n.z;
        } else if constexpr (kKind == TriAttributes::InterpolatedSplit) {
            const VF3 n = Interp(b0, b1, b2, a.n0, a.n1, a.n2);
            out[3] = n.x, out[4] = n.y, out[5] = n.z;
        }
        if constexpr (Textured(kKind)) {  // frame.h textureCoordinates, lane-wise
            out[6] = b0 * a.s0 + b1 * a.s1 + b2 * a.s2;
            out[7] = b0 * a.t0 + b1 * a.t1 + b2 * a.t2;
            const VF d1x = (a.ux - b1 * a.qx) * r, d2x = (a.vx - b2 * a.qx) * r;
            const VF d1y = (a.uy - b1 * a.qy) * r, d2y = (a.vy - b2 * a.qy) * r;
            const VF ux = a.w * (a.ds1 * d1x + a.ds2 * d2x), vx = a.h * (a.dt1 * d1x + a.dt2 * d2x);
            const VF uy = a.w * (a.ds1 * d1y + a.ds2 * d2y), vy = a.h * (a.dt1 * d1y + a.dt2 * d2y);
            out[8] = hn::Sqrt(hn::Max(ux * ux + vx * vx, uy * uy + vy * vy));
        }
    }
}

HWY_INLINE void Attributes(DF d, const TriAttributes& a, VF fx, VF fy, VF out[kAttributes]) {
    switch (a.kind) {
        case TriAttributes::Constant: return Attributes<TriAttributes::Constant>(d, a, fx, fy, out);
        case TriAttributes::Interpolated3: return Attributes<TriAttributes::Interpolated3>(d, a, fx, fy, out);
        case TriAttributes::Phong: return Attributes<TriAttributes::Phong>(d, a, fx, fy, out);
        case TriAttributes::ConstantSplit: return Attributes<TriAttributes::ConstantSplit>(d, a, fx, fy, out);
        case TriAttributes::InterpolatedSplit: return Attributes<TriAttributes::InterpolatedSplit>(d, a, fx, fy, out);
        case TriAttributes::PhongTextured: return Attributes<TriAttributes::PhongTextured>(d, a, fx, fy, out);
    }
}

HWY_INLINE void StoreMasked(MF m, VF v, float* p) { hn::BlendedStore(v, m, DF(), p); }

HWY_INLINE void StoreMasked(MF m, std::uint32_t value, std::uint32_t* p) {
    const DU du;
    hn::BlendedStore(hn::Set(du, value), hn::RebindMask(du, m), du, p);
}

// The 16-bit coverage mask of a block for a huge triangle, exactly, with 64-bit edge values.
std::uint32_t HugeBlockMask(const raster::ScreenTriangle& t, int xAbs, int yAbs) {
    std::uint32_t mask = 0xFFFF;
    for (int k = 0; k < 3 && mask; ++k) {
        const std::int64_t A = std::int64_t{t.A[k]} * raster::kSubpixelOne, B = std::int64_t{t.B[k]} * raster::kSubpixelOne;
        const std::int64_t e = raster::biasedEdge(t, k, xAbs, yAbs);
        const std::int64_t lo = e + std::min<std::int64_t>(0, 3 * A) + std::min<std::int64_t>(0, 3 * B);
        const std::int64_t hi = e + std::max<std::int64_t>(0, 3 * A) + std::max<std::int64_t>(0, 3 * B);
        if (hi < 0) return 0;
        if (lo >= 0) continue;
        std::uint32_t m = 0;
        for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 4; ++i)
                if (e + A * i + B * j >= 0) m |= 1u << (4 * j + i);
        mask &= m;
    }
    return mask;
}

template <TriAttributes::Kind kKind>
void RasterTriangleT(const FrameData& f, const TileTask& tile, TileScratch& s, const raster::ScreenTriangle& t,
                     const TriAttributes& attrs) {
    const DF d;
    const DI di;
    const int bx0 = (std::max<int>(t.minX, tile.x0) - tile.x0) >> 2, bx1 = (std::min<int>(t.maxX, tile.x1) - tile.x0) >> 2;
    const int by0 = (std::max<int>(t.minY, tile.y0) - tile.y0) >> 2, by1 = (std::min<int>(t.maxY, tile.y1) - tile.y0) >> 2;
    if (bx0 > bx1 || by0 > by1) return;
    const bool huge = t.flags & raster::ScreenTriangle::kHuge;
    constexpr int nAttr = kKind == TriAttributes::Constant || kKind == TriAttributes::Interpolated3 ? 3 : 6;
    const std::uint32_t objectWord = t.object | ((f.twoSided && !t.frontFacing()) ? kBackSide : 0u);
    const VF zc = hn::Set(d, t.z.c), zx = hn::Set(d, t.z.dx), zy = hn::Set(d, t.z.dy);
    const VF zero = hn::Zero(d);

    // Lane offsets of the edge functions within a block: 256·(A·i + B·j), |·| < 2^30.
    VI off[3][kSub];
    VF lx[kSub], ly[kSub];
    for (std::size_t sv = 0; sv < kSub; ++sv) {
        const VI ix = hn::Load(di, kLaneXi + sv * kN), iy = hn::Load(di, kLaneYi + sv * kN);
        for (int k = 0; k < 3 && !huge; ++k)  // |256·A| < 2^29 unless huge
            off[k][sv] = hn::Set(di, t.A[k] * 256) * ix + hn::Set(di, t.B[k] * 256) * iy;
        lx[sv] = hn::Load(d, kLaneXf + sv * kN);
        ly[sv] = hn::Load(d, kLaneYf + sv * kN);
    }
    constexpr std::int64_t kClamp = std::int64_t{1} << 30;
    const std::int64_t stepX[3] = {std::int64_t{t.A[0]} * 1024, std::int64_t{t.A[1]} * 1024, std::int64_t{t.A[2]} * 1024};
    // A huge triangle (a ground plane, a wall) covers most tiles it touches entirely: then no
    // block needs an edge test.
    bool hugeTileFull = false;
    if (huge) {
        hugeTileFull = true;
        for (int k = 0; k < 3; ++k) {
            const std::int64_t A = std::int64_t{t.A[k]} * raster::kSubpixelOne * (kTile - 1);
            const std::int64_t B = std::int64_t{t.B[k]} * raster::kSubpixelOne * (kTile - 1);
            const std::int64_t e = raster::biasedEdge(t, k, tile.x0, tile.y0);
            if (e + std::max<std::int64_t>(0, A) + std::max<std::int64_t>(0, B) < 0) return;  // the tile is outside
            if (e + std::min<std::int64_t>(0, A) + std::min<std::int64_t>(0, B) < 0) hugeTileFull = false;
        }
    }
    for (int by = by0; by <= by1; ++by) {
        const int yAbs = tile.y0 + 4 * by;
        const int xStart = tile.x0 + 4 * bx0;
        std::int64_t e[3];
        for (int k = 0; k < 3; ++k) e[k] = raster::biasedEdge(t, k, xStart, yAbs);
        const VF fy0 = hn::Set(d, static_cast<float>(yAbs - t.minY));
        for (int bx = bx0; bx <= bx1; ++bx, e[0] += stepX[0], e[1] += stepX[1], e[2] += stepX[2]) {
            const int xAbs = tile.x0 + 4 * bx;
            // Coverage of the block's 16 pixels, exactly (32-bit lanes; see kMaxBlockEdge).
            MF cov[kSub];
            bool anyCovered = false;
            if (hugeTileFull) {
                for (std::size_t sv = 0; sv < kSub; ++sv) cov[sv] = hn::FirstN(d, kN);
                anyCovered = true;
            } else if (huge) {
                const std::uint32_t bits16 = HugeBlockMask(t, xAbs, yAbs);
                if (!bits16) continue;
                for (std::size_t sv = 0; sv < kSub; ++sv) {
                    const std::uint32_t part = (bits16 >> (sv * kN)) & ((1u << kN) - 1u);
                    const std::uint8_t bits[8] = {static_cast<std::uint8_t>(part & 0xFF), static_cast<std::uint8_t>(part >> 8)};
                    cov[sv] = hn::LoadMaskBits(d, bits);
                }
                anyCovered = true;
            } else {
                const VI e0 = hn::Set(di, static_cast<std::int32_t>(std::clamp(e[0], -kClamp, kClamp)));
                const VI e1 = hn::Set(di, static_cast<std::int32_t>(std::clamp(e[1], -kClamp, kClamp)));
                const VI e2 = hn::Set(di, static_cast<std::int32_t>(std::clamp(e[2], -kClamp, kClamp)));
                for (std::size_t sv = 0; sv < kSub; ++sv) {
                    const VI ev = hn::Or(hn::Or(e0 + off[0][sv], e1 + off[1][sv]), e2 + off[2][sv]);
                    cov[sv] = hn::RebindMask(d, ev > hn::Set(di, -1));
                    anyCovered |= !hn::AllFalse(d, cov[sv]);
                }
            }
            // With native masked stores (AVX-512) a block's work costs less than a mispredicted
            // branch on whether any pixel is covered, so only the other targets test first.
            constexpr bool kBranchFree = HWY_TARGET == HWY_AVX3 && (kKind == TriAttributes::Constant || kKind == TriAttributes::Interpolated3);
            if (!kBranchFree && !anyCovered) continue;
            const int b = by * kTileBlocks + bx;
            TileBlock& blk = s.clearedBlock(b);
            const VF fx0 = hn::Set(d, static_cast<float>(xAbs - t.minX));
            bool any = false;
            for (std::size_t sv = 0; sv < kSub; ++sv) {
                if (!kBranchFree && hn::AllFalse(d, cov[sv])) continue;
                const std::size_t lane = sv * kN;
                const VF fx = fx0 + lx[sv], fy = fy0 + ly[sv];
                const VF z = zc + zx * fx + zy * fy;
                const VF cur = hn::Load(d, blk.depth + lane);
                const MF m = hn::And(cov[sv], hn::And(z < cur, z >= zero));
                if constexpr (kBranchFree) {
                    any |= !hn::AllFalse(d, m);
                } else {
                    if (hn::AllFalse(d, m)) continue;
                    any = true;
                }
                StoreMasked(m, z, blk.depth + lane);
                StoreMasked(m, objectWord, blk.object + lane);
                StoreMasked(m, t.face, blk.face + lane);
                VF a[kAttributes];
                Attributes<kKind>(d, attrs, fx, fy, a);
                for (int c = 0; c < nAttr; ++c) StoreMasked(m, a[c], blk.attr[c] + lane);
                if constexpr (Textured(kKind))
                    for (int c = 0; c < 3; ++c) StoreMasked(m, a[6 + c], s.tex[b].st[c] + lane);
            }
            s.touched[b >> 6] |= static_cast<std::uint64_t>(any) << (b & 63);
        }
    }
}

void RasterTriangle(const FrameData& f, const TileTask& tile, TileScratch& s, const raster::ScreenTriangle& t) {
    TriAttributes attrs;
    PrepareAttributes(DF(), f, t, attrs);
    switch (attrs.kind) {
        case TriAttributes::Constant: return RasterTriangleT<TriAttributes::Constant>(f, tile, s, t, attrs);
        case TriAttributes::Interpolated3: return RasterTriangleT<TriAttributes::Interpolated3>(f, tile, s, t, attrs);
        case TriAttributes::Phong: return RasterTriangleT<TriAttributes::Phong>(f, tile, s, t, attrs);
        case TriAttributes::ConstantSplit: return RasterTriangleT<TriAttributes::ConstantSplit>(f, tile, s, t, attrs);
        case TriAttributes::InterpolatedSplit: return RasterTriangleT<TriAttributes::InterpolatedSplit>(f, tile, s, t, attrs);
        case TriAttributes::PhongTextured: return RasterTriangleT<TriAttributes::PhongTextured>(f, tile, s, t, attrs);
    }
}

void RasterTile(const FrameData& f, const TileTask& tile, TileScratch& s) {
    s.reset();
    const std::size_t n = s.list.size();
    constexpr std::size_t kAhead = 8;  // records were written by setup long ago: fetch them early
    for (std::size_t i = 0; i < n; ++i) {
        if (i + kAhead < n) {
            const char* next = reinterpret_cast<const char*>(s.list[i + kAhead]);
            hwy::Prefetch(next);
            hwy::Prefetch(next + 64);
        }
        RasterTriangle(f, tile, s, *s.list[i]);
    }
}

}  // namespace
}  // namespace HWY_NAMESPACE
}  // namespace shadelab::detail
HWY_AFTER_NAMESPACE();

#endif  // per-target toggle
