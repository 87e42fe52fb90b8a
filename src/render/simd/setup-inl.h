// The fast path, by stage: the vertex stage, and the triangles' triage and setup.
//
// A Highway "-inl.h": no include guard of its own but a per-target toggle, because
// src/render/kernels_simd.cpp (read its opening comment first) includes it once for each x86 target
// it compiles, after fastmath-inl.h, shade-inl.h, whose names it uses.
#if defined(SHADELAB_RENDER_SIMD_SETUP_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef SHADELAB_RENDER_SIMD_SETUP_INL_H_
#undef SHADELAB_RENDER_SIMD_SETUP_INL_H_
#else
#define SHADELAB_RENDER_SIMD_SETUP_INL_H_
#endif

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace shadelab::detail {
namespace HWY_NAMESPACE {
namespace {

// ---------------------------------------------------------------------------------------------
// The vertex stage (kernels_ref.cpp transformVertices, lane-wise; the window transform in double
// as raster::projectVertex does it).

// X or Y in 1/256 px from the NDC coordinate: (n + 1)·½·size or (1 − n)·½·size, snapped half
// away from zero.
HWY_INLINE VI SnapWindow(DF d, VF ndc, double size, bool flipY) {
#if HWY_TARGET == HWY_SCALAR
    (void)d;
    const double n = static_cast<double>(hn::GetLane(ndc));
    const double w = (flipY ? (1.0 - n) : (n + 1.0)) * 0.5 * size * static_cast<double>(raster::kSubpixelOne);
    return hn::Set(DI(), static_cast<std::int32_t>(w < 0.0 ? w - 0.5 : w + 0.5));
#else
    const hn::Half<DF> dh;
    const hn::Rebind<double, hn::Half<DF>> dd;
    const hn::Rebind<std::int32_t, hn::Rebind<double, hn::Half<DF>>> di32;
    auto half = [&](hn::Vec<hn::Half<DF>> v) {
        const auto n = hn::PromoteTo(dd, v);
        const auto one = hn::Set(dd, 1.0);
        const auto w = (flipY ? (one - n) : (n + one)) * hn::Set(dd, 0.5) * hn::Set(dd, size) *
                       hn::Set(dd, static_cast<double>(raster::kSubpixelOne));
        const auto r = hn::IfThenElse(w < hn::Zero(dd), w - hn::Set(dd, 0.5), w + hn::Set(dd, 0.5));
        return hn::DemoteTo(di32, r);  // truncation toward zero
    };
    return hn::Combine(DI(), half(hn::UpperHalf(dh, ndc)), half(hn::LowerHalf(dh, ndc)));
#endif
}

void TransformVertices(FrameData& f, const ObjectFrame& o, std::uint32_t b, std::uint32_t e) {
    const DF d;
    const DI di;
    const hn::Rebind<std::uint8_t, DI> d8;
    const Mesh& mesh = *o.mesh;
    const Vec3* positions = mesh.positions.data();
    const Vec3* normals = o.normals->data();
    const Mat4& M = o.model;
    const Mat3& nm = o.normalMatrix;
    const Mat4& VP = f.viewProj;
    auto S = [&](float v) { return hn::Set(d, v); };
    alignas(64) float in[6][kN];
    alignas(64) float outP[3][kN], outN[3][kN], outProj[4][kN];
    alignas(64) std::uint8_t outOc[kN > 16 ? kN : 16];
    const VF zero = hn::Zero(d), one = S(1.0f), guard = S(f.guard);
    for (std::uint32_t v = b; v < e; v += kN) {
        const std::size_t left = e - v;
        VF px, py, pz, nx, ny, nz;
        if (left >= kN) {
            hn::LoadInterleaved3(d, &positions[v].x, px, py, pz);
            hn::LoadInterleaved3(d, &normals[v].x, nx, ny, nz);
        } else {
            for (std::size_t k = 0; k < kN; ++k) {
                const std::size_t src = v + std::min(k, left - 1);
                for (int c = 0; c < 3; ++c) in[c][k] = positions[src][c], in[3 + c][k] = normals[src][c];
            }
            px = hn::Load(d, in[0]), py = hn::Load(d, in[1]), pz = hn::Load(d, in[2]);
            nx = hn::Load(d, in[3]), ny = hn::Load(d, in[4]), nz = hn::Load(d, in[5]);
        }
        // World position and unit normal.
        const VF Px = S(M[0][0]) * px + S(M[1][0]) * py + S(M[2][0]) * pz + S(M[3][0]);
        const VF Py = S(M[0][1]) * px + S(M[1][1]) * py + S(M[2][1]) * pz + S(M[3][1]);
        const VF Pz = S(M[0][2]) * px + S(M[1][2]) * py + S(M[2][2]) * pz + S(M[3][2]);
        const VF qx = S(nm[0][0]) * nx + S(nm[1][0]) * ny + S(nm[2][0]) * nz;
        const VF qy = S(nm[0][1]) * nx + S(nm[1][1]) * ny + S(nm[2][1]) * nz;
        const VF qz = S(nm[0][2]) * nx + S(nm[1][2]) * ny + S(nm[2][2]) * nz;
        const VF len = hn::Sqrt(qx * qx + qy * qy + qz * qz);
        const MF hasLength = len > zero;
        const VF inv = one / len;
        const VF Nx = hn::IfThenElseZero(hasLength, qx * inv), Ny = hn::IfThenElseZero(hasLength, qy * inv),
                 Nz = hn::IfThenElseZero(hasLength, qz * inv);
        // Clip position, outcode, window position.
        const VF cx = S(VP[0][0]) * Px + S(VP[1][0]) * Py + S(VP[2][0]) * Pz + S(VP[3][0]);
        const VF cy = S(VP[0][1]) * Px + S(VP[1][1]) * Py + S(VP[2][1]) * Pz + S(VP[3][1]);
        const VF cz = S(VP[0][2]) * Px + S(VP[1][2]) * Py + S(VP[2][2]) * Pz + S(VP[3][2]);
        const VF cw = S(VP[0][3]) * Px + S(VP[1][3]) * Py + S(VP[2][3]) * Pz + S(VP[3][3]);
        const MF finite = hn::And(hn::And(hn::IsFinite(cx), hn::IsFinite(cy)), hn::And(hn::IsFinite(cz), hn::IsFinite(cw)));
        const VF gw = guard * cw;
        auto bit = [&](MF m, int value) { return hn::IfThenElseZero(hn::RebindMask(di, m), hn::Set(di, value)); };
        VI oc = hn::Or(hn::Or(bit(cz + cw < zero, 1), bit(cw - cz < zero, 2)),
                       hn::Or(hn::Or(bit(gw - cx < zero, 4), bit(gw + cx < zero, 8)),
                              hn::Or(bit(gw - cy < zero, 16), bit(gw + cy < zero, 32))));
        oc = hn::IfThenElse(hn::RebindMask(di, finite), oc, hn::Set(di, kInvalidVertex));
        const VF invW = one / cw;
        const VF xn = cx * invW, yn = cy * invW, zn = cz * invW;
        const auto inside = hn::RebindMask(d, oc == hn::Zero(di));
        const VI X = hn::IfThenElse(hn::RebindMask(di, inside), SnapWindow(d, xn, static_cast<double>(f.width), false),
                                    hn::Set(di, kOutsideX));
        const VI Y = hn::IfThenElseZero(hn::RebindMask(di, inside), SnapWindow(d, yn, static_cast<double>(f.height), true));
        const VF z = hn::IfThenElseZero(inside, (zn + one) * S(0.5f));
        const VF invWOut = hn::IfThenElseZero(inside, invW);

        const std::uint32_t g = o.firstVertex + v;
        const std::size_t n = std::min<std::size_t>(kN, left);
        if (n == kN) {
            hn::StoreInterleaved3(Px, Py, Pz, d, &f.P[g].x);
            hn::StoreInterleaved3(Nx, Ny, Nz, d, &f.N[g].x);
            hn::StoreInterleaved4(hn::BitCast(d, X), hn::BitCast(d, Y), z, invWOut, d, reinterpret_cast<float*>(&f.proj[g]));
            hn::StoreU(hn::DemoteTo(d8, oc), d8, &f.outcode[g]);
        } else {
            hn::Store(Px, d, outP[0]), hn::Store(Py, d, outP[1]), hn::Store(Pz, d, outP[2]);
            hn::Store(Nx, d, outN[0]), hn::Store(Ny, d, outN[1]), hn::Store(Nz, d, outN[2]);
            hn::Store(hn::BitCast(d, X), d, outProj[0]), hn::Store(hn::BitCast(d, Y), d, outProj[1]);
            hn::Store(z, d, outProj[2]), hn::Store(invWOut, d, outProj[3]);
            hn::StoreU(hn::DemoteTo(d8, oc), d8, outOc);
            for (std::size_t k = 0; k < n; ++k) {
                f.P[g + k] = {outP[0][k], outP[1][k], outP[2][k]};
                f.N[g + k] = {outN[0][k], outN[1][k], outN[2][k]};
                raster::ProjectedVertex pv;
                std::memcpy(&pv.X, &outProj[0][k], 4);
                std::memcpy(&pv.Y, &outProj[1][k], 4);
                pv.z = outProj[2][k];
                pv.invW = outProj[3][k];
                f.proj[g + k] = pv;
                f.outcode[g + k] = outOc[k];
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Triage and setup (raster/setup_impl.h, lane-wise). The rejections in 32-bit integers where
// they are exact: for triangles whose coordinate differences are below 2^14 subpixels (64 px).
// Those that survive and have no vertex outside a clip plane are set up here too: the integer
// edges and bounds as the triage has them, the planes in double as the scalar setup computes
// them (the same operations in the same order, so the same bits).

// The planes of the triangles in lanes [h, h + Lanes(DD)) of the staged inputs.
struct SetupLanes {
    alignas(64) std::int32_t dx1[kN], dy1[kN], dx2[kN], dy2[kN], area[kN], ox[kN], oy[kN];
    alignas(64) float f[4][3][kN];           // z, 1/w, b1/w, b2/w at the ordered vertices
    alignas(64) float plane[4][3][kN];       // c, dx, dy of each plane
};

HWY_INLINE void SetupPlanes(SetupLanes& s, int count) {
    using DD = hn::ScalableTag<double>;
    const DD dd;
    const hn::Rebind<std::int32_t, DD> di32;
    const hn::Rebind<float, DD> df32;
    constexpr std::size_t kND = hn::MaxLanes(dd);
    for (std::size_t h = 0; h < kN; h += kND) {
        auto I = [&](const std::int32_t* p) { return hn::PromoteTo(dd, hn::Load(di32, p + h)); };
        auto F = [&](const float* p) { return hn::PromoteTo(dd, hn::Load(df32, p + h)); };
        const auto dx1 = I(s.dx1), dy1 = I(s.dy1), dx2 = I(s.dx2), dy2 = I(s.dy2);
        const auto inv = hn::Set(dd, 1.0) / I(s.area);
        const auto ox = I(s.ox), oy = I(s.oy);
        const auto sub = hn::Set(dd, static_cast<double>(raster::kSubpixelOne));
        for (int p = 0; p < count; ++p) {
            const auto f0 = F(s.f[p][0]);
            const auto df1 = F(s.f[p][1]) - f0, df2 = F(s.f[p][2]) - f0;
            const auto a = (df1 * dy2 - df2 * dy1) * inv, b = (df2 * dx1 - df1 * dx2) * inv;
            hn::Store(hn::DemoteTo(df32, f0 + a * ox + b * oy), df32, s.plane[p][0] + h);
            hn::Store(hn::DemoteTo(df32, a * sub), df32, s.plane[p][1] + h);
            hn::Store(hn::DemoteTo(df32, b * sub), df32, s.plane[p][2] + h);
        }
    }
}

std::size_t Triage(const FrameData& f, const std::uint32_t* v0, const std::uint32_t* v1, const std::uint32_t* v2,
                   std::size_t n, raster::Planes planes, std::uint32_t* keep, raster::ScreenTriangle* set) {
    const DI di;
    const DF df;
    const VI zero = hn::Zero(di), half = hn::Set(di, 128);
    const VI maxX = hn::Set(di, f.width - 1), maxY = hn::Set(di, f.height - 1);
    const VI limit = hn::Set(di, 1 << 14), outside = hn::Set(di, kOutsideX);
    const bool cullBack = f.cull == raster::Cull::Back;
    const int planeCount = planes == raster::Planes::Depth ? 1 : 4;
    alignas(64) std::uint32_t pad[3][kN];
    alignas(64) std::int32_t laneA[3][kN], laneB[3][kN], laneE[3][kN], box[4][kN];
    alignas(64) std::int32_t laneFront[kN];
    SetupLanes lanes;
    std::size_t kept = 0;
    // A vertex's (X, Y) and (z, 1/w) as two 64-bit values: 16 bytes per vertex.
    const std::uint64_t* words = reinterpret_cast<const std::uint64_t*>(f.proj.data());
    static_assert(sizeof(raster::ProjectedVertex) == 16);
    // The two 64-bit words of each vertex in idx[0..kN): lanes of `lo` and `hi` 32-bit halves.
    // (Recombined in registers: a vector stored as halves and loaded whole stalls.)
    auto gather = [&](const std::uint32_t* idx, std::size_t word, VI& lo, VI& hi) {
#if HWY_TARGET == HWY_SCALAR
        std::uint64_t w;
        std::memcpy(&w, reinterpret_cast<const char*>(&f.proj[idx[0]]) + 8 * word, 8);
        lo = hn::Set(di, static_cast<std::int32_t>(static_cast<std::uint32_t>(w)));
        hi = hn::Set(di, static_cast<std::int32_t>(static_cast<std::uint32_t>(w >> 32)));
        (void)words;
#else
        const DU du;
        const hn::Repartition<std::uint64_t, DI> d64;
        const hn::RebindToSigned<decltype(d64)> di64;
        const hn::Rebind<std::uint32_t, decltype(d64)> d32;
        constexpr std::size_t kN64 = hn::MaxLanes(d64);
        const auto add = hn::Set(di64, static_cast<std::int64_t>(word));
        const auto i0 = hn::BitCast(di64, hn::ShiftLeft<1>(hn::PromoteTo(d64, hn::LoadU(d32, idx)))) + add;
        const auto i1 = hn::BitCast(di64, hn::ShiftLeft<1>(hn::PromoteTo(d64, hn::LoadU(d32, idx + kN64)))) + add;
        const VU w0 = hn::BitCast(du, hn::GatherIndex(d64, words, i0));
        const VU w1 = hn::BitCast(du, hn::GatherIndex(d64, words, i1));
        lo = hn::BitCast(di, hn::ConcatEven(du, w1, w0));
        hi = hn::BitCast(di, hn::ConcatOdd(du, w1, w0));
#endif
    };
    for (std::size_t t = 0; t < n; t += kN) {
        const std::size_t left = n - t;
        const std::uint32_t *a0 = v0 + t, *a1 = v1 + t, *a2 = v2 + t;
        if (left < kN) {
            for (std::size_t k = 0; k < kN; ++k) {
                const std::size_t src = t + std::min(k, left - 1);
                pad[0][k] = v0[src], pad[1][k] = v1[src], pad[2][k] = v2[src];
            }
            a0 = pad[0], a1 = pad[1], a2 = pad[2];
        }
        VI X0, Y0, X1, Y1, X2, Y2;
        gather(a0, 0, X0, Y0);
        gather(a1, 0, X1, Y1);
        gather(a2, 0, X2, Y2);
        // A vertex outside a clip plane: the scalar path decides (it clips, or rejects).
        const auto clipped = hn::Or(hn::Or(X0 == outside, X1 == outside), X2 == outside);
        const VI dx1 = X1 - X0, dy1 = Y1 - Y0, dx2 = X2 - X0, dy2 = Y2 - Y0, dx3 = X2 - X1, dy3 = Y2 - Y1;
        const VI spread = hn::Max(hn::Max(hn::Max(hn::Abs(dx1), hn::Abs(dy1)), hn::Max(hn::Abs(dx2), hn::Abs(dy2))),
                                  hn::Max(hn::Abs(dx3), hn::Abs(dy3)));
        const auto small = spread < limit;  // every product below is then exact in 32 bits
        const VI area2 = dx1 * dy2 - dx2 * dy1;
        const auto front = area2 < zero;
        auto culled = area2 == zero;
        if (cullBack) culled = hn::Or(culled, hn::Not(front));
        // Pixel centres in the bounds: ⌈(min − 128)/256⌉ .. ⌊(max − 128)/256⌋, clamped.
        const VI bx0 = hn::Max(zero, hn::Neg(hn::ShiftRight<8>(half - hn::Min(hn::Min(X0, X1), X2))));
        const VI bx1 = hn::Min(maxX, hn::ShiftRight<8>(hn::Max(hn::Max(X0, X1), X2) - half));
        const VI by0 = hn::Max(zero, hn::Neg(hn::ShiftRight<8>(half - hn::Min(hn::Min(Y0, Y1), Y2))));
        const VI by1 = hn::Min(maxY, hn::ShiftRight<8>(hn::Max(hn::Max(Y0, Y1), Y2) - half));
        const auto empty = hn::Or(bx0 > bx1, by0 > by1);
        // At most 2 × 2 centres: are any covered? The vertices in positive-area order 0, a, b.
        const auto tiny = hn::And(bx1 - bx0 < hn::Set(di, 2), by1 - by0 < hn::Set(di, 2));
        const VI xa = hn::IfThenElse(front, X2, X1), ya = hn::IfThenElse(front, Y2, Y1);
        const VI xb = hn::IfThenElse(front, X1, X2), yb = hn::IfThenElse(front, Y1, Y2);
        const VI xv[3] = {X0, xa, xb}, yv[3] = {Y0, ya, yb};
        VI A[3], B[3], E[3];
        const VI cx = hn::ShiftLeft<8>(bx0) + half, cy = hn::ShiftLeft<8>(by0) + half;  // centre of (x0, y0)
        for (int k = 0; k < 3; ++k) {
            const int a = (k + 1) % 3, b = (k + 2) % 3;
            A[k] = yv[a] - yv[b];
            B[k] = xv[b] - xv[a];
            const VI ex = xv[b] - xv[a], ey = yv[b] - yv[a];
            const auto topLeft = hn::Or(hn::And(ey == zero, ex > zero), ey < zero);
            // E = A·(X − x_a) + B·(Y − y_a) + bias, the same integer as setup's A·X + B·Y + C.
            E[k] = A[k] * (cx - xv[a]) + B[k] * (cy - yv[a]) + hn::IfThenZeroElse(topLeft, hn::Set(di, -1));
        }
        auto covered = [&](int i, int j) {
            VI e = zero;
            for (int k = 0; k < 3; ++k) e = hn::Or(e, E[k] + hn::ShiftLeft<8>(A[k] * hn::Set(di, i) + B[k] * hn::Set(di, j)));
            return e > hn::Set(di, -1);
        };
        const auto wide = bx1 > bx0, tall = by1 > by0;
        const auto anyCovered = hn::Or(hn::Or(covered(0, 0), hn::And(wide, covered(1, 0))),
                                       hn::Or(hn::And(tall, covered(0, 1)), hn::And(hn::And(wide, tall), covered(1, 1))));
        const auto dropTiny = hn::And(hn::And(small, tiny), hn::Not(anyCovered));
        const auto drop = hn::AndNot(clipped, hn::Or(hn::Or(hn::And(small, culled), empty), dropTiny));
        auto keepMask = hn::Not(drop);
        if (left < kN) keepMask = hn::And(keepMask, hn::FirstN(di, left));
        // Set up here: kept, small and inside every clip plane (then not degenerate, not
        // culled, not empty, and covering a centre if tiny: the scalar setup would succeed).
        const auto fast = hn::AndNot(clipped, hn::And(small, keepMask));
        const VI index = hn::Or(hn::Iota(di, static_cast<std::int32_t>(t)),
                                hn::IfThenElseZero(fast, hn::Set(di, static_cast<std::int32_t>(kSetUp))));
        const std::size_t first = kept;
        kept += hn::CompressStore(index, keepMask, di, reinterpret_cast<std::int32_t*>(keep + kept));
        if (hn::AllFalse(di, fast)) continue;

        // The records: integer parts from the lanes above, planes in double.
        for (int k = 0; k < 3; ++k) {
            hn::Store(A[k], di, laneA[k]);
            hn::Store(B[k], di, laneB[k]);
            hn::Store(E[k], di, laneE[k]);
        }
        hn::Store(bx0, di, box[0]);
        hn::Store(by0, di, box[1]);
        hn::Store(bx1, di, box[2]);
        hn::Store(by1, di, box[3]);
        hn::Store(hn::VecFromMask(di, front), di, laneFront);
        hn::Store(xa - X0, di, lanes.dx1);
        hn::Store(ya - Y0, di, lanes.dy1);
        hn::Store(xb - X0, di, lanes.dx2);
        hn::Store(yb - Y0, di, lanes.dy2);
        hn::Store(hn::Abs(area2), di, lanes.area);
        hn::Store(cx - X0, di, lanes.ox);
        hn::Store(cy - Y0, di, lanes.oy);
        VI zw[3], qw[3];
        gather(a0, 1, zw[0], qw[0]);
        gather(a1, 1, zw[1], qw[1]);
        gather(a2, 1, zw[2], qw[2]);
        const auto frontF = hn::RebindMask(df, front);
        const VF z0 = hn::BitCast(df, zw[0]), z1 = hn::BitCast(df, zw[1]), z2 = hn::BitCast(df, zw[2]);
        hn::Store(z0, df, lanes.f[0][0]);
        hn::Store(hn::IfThenElse(frontF, z2, z1), df, lanes.f[0][1]);
        hn::Store(hn::IfThenElse(frontF, z1, z2), df, lanes.f[0][2]);
        if (planeCount == 4) {
            const VF q0 = hn::BitCast(df, qw[0]), q1 = hn::BitCast(df, qw[1]), q2 = hn::BitCast(df, qw[2]);
            const VF fz = hn::Zero(df);
            hn::Store(q0, df, lanes.f[1][0]);
            hn::Store(hn::IfThenElse(frontF, q2, q1), df, lanes.f[1][1]);
            hn::Store(hn::IfThenElse(frontF, q1, q2), df, lanes.f[1][2]);
            // b1/w and b2/w: the ordered vertices' weights on the original triangle are 0 at
            // vertex 0 and 1 at vertex 1 (b1) or 2 (b2), which is a or b by the orientation.
            hn::Store(fz, df, lanes.f[2][0]);
            hn::Store(hn::IfThenElse(frontF, fz, q1), df, lanes.f[2][1]);
            hn::Store(hn::IfThenElse(frontF, q1, fz), df, lanes.f[2][2]);
            hn::Store(fz, df, lanes.f[3][0]);
            hn::Store(hn::IfThenElse(frontF, q2, fz), df, lanes.f[3][1]);
            hn::Store(hn::IfThenElse(frontF, fz, q2), df, lanes.f[3][2]);
        }
        SetupPlanes(lanes, planeCount);

        alignas(8) std::uint8_t keepBits[8] = {}, fastBits[8] = {};
        hn::StoreMaskBits(di, keepMask, keepBits);
        hn::StoreMaskBits(di, fast, fastBits);
        std::uint64_t keepWord = 0, fastWord = 0;
        std::memcpy(&keepWord, keepBits, 8);
        std::memcpy(&fastWord, fastBits, 8);
        for (std::size_t j = first; keepWord; keepWord &= keepWord - 1, ++j) {
            const int l = __builtin_ctzll(keepWord);
            if (!((fastWord >> l) & 1)) continue;
            raster::ScreenTriangle& r = set[j];
            for (int k = 0; k < 3; ++k) {
                r.A[k] = laneA[k][l];
                r.B[k] = laneB[k][l];
                r.E0[k] = laneE[k][l];
            }
            r.minX = static_cast<std::int16_t>(box[0][l]);
            r.minY = static_cast<std::int16_t>(box[1][l]);
            r.maxX = static_cast<std::int16_t>(box[2][l]);
            r.maxY = static_cast<std::int16_t>(box[3][l]);
            raster::Plane* out[4] = {&r.z, &r.q, &r.u, &r.v};
            for (int p = 0; p < 4; ++p)
                *out[p] = p < planeCount ? raster::Plane{lanes.plane[p][0][l], lanes.plane[p][1][l], lanes.plane[p][2][l]}
                                         : raster::Plane{0.0f, 0.0f, 0.0f};
            r.flags = laneFront[l] ? raster::ScreenTriangle::kFront : 0;
        }
    }
    return kept;
}

}  // namespace
}  // namespace HWY_NAMESPACE
}  // namespace shadelab::detail
HWY_AFTER_NAMESPACE();

#endif  // per-target toggle
