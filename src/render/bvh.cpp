#include "bvh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

namespace shadelab::detail {

namespace {

constexpr int kLeaf = 4;        // triangles a leaf holds at most (unless they cannot be split)
constexpr int kBins = 12;       // SAH bins per split
constexpr int kSahDepth = 48;   // below this depth, median splits: the tree stays under 128 levels
constexpr int kStack = 128;

struct Box {
    Vec3 lo{std::numeric_limits<float>::max()}, hi{-std::numeric_limits<float>::max()};
    void grow(Vec3 p) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    void grow(const Box& b) {
        lo = glm::min(lo, b.lo);
        hi = glm::max(hi, b.hi);
    }
    float area() const {
        if (lo.x > hi.x) return 0.0f;
        const Vec3 e = hi - lo;
        return 2.0f * (e.x * e.y + e.y * e.z + e.z * e.x);
    }
};

// The ray's part of the watertight test: the axis it runs most along (kz) and the shear that
// makes it run along z.
struct WatertightRay {
    int kx = 0, ky = 1, kz = 2;
    float Sx = 0.0f, Sy = 0.0f, Sz = 0.0f;
    explicit WatertightRay(Vec3 d) {
        const Vec3 a = glm::abs(d);
        kz = a.x > a.y ? (a.x > a.z ? 0 : 2) : (a.y > a.z ? 1 : 2);
        kx = (kz + 1) % 3;
        ky = (kx + 1) % 3;
        if (d[kz] < 0.0f) std::swap(kx, ky);  // the winding kept
        Sx = d[kx] / d[kz];
        Sy = d[ky] / d[kz];
        Sz = 1.0f / d[kz];
    }
};

// Woop, Benthin and Wald's test: the triangle's corners relative to the origin, sheared; the
// signs of the three edge functions decide (in double where one is 0, so an edge shared by two
// triangles is inside exactly one of them).
bool hitTriangle(const WatertightRay& r, Vec3 o, const Bvh::Triangle& tri, float tnear, float tfar, float& t, float& u,
                 float& v) {
    const Vec3 A = tri.p0 - o, B = tri.p1 - o, C = tri.p2 - o;
    const float Ax = A[r.kx] - r.Sx * A[r.kz], Ay = A[r.ky] - r.Sy * A[r.kz];
    const float Bx = B[r.kx] - r.Sx * B[r.kz], By = B[r.ky] - r.Sy * B[r.kz];
    const float Cx = C[r.kx] - r.Sx * C[r.kz], Cy = C[r.ky] - r.Sy * C[r.kz];
    float U = Cx * By - Cy * Bx, V = Ax * Cy - Ay * Cx, W = Bx * Ay - By * Ax;
    if (U == 0.0f || V == 0.0f || W == 0.0f) {
        U = static_cast<float>(static_cast<double>(Cx) * By - static_cast<double>(Cy) * Bx);
        V = static_cast<float>(static_cast<double>(Ax) * Cy - static_cast<double>(Ay) * Cx);
        W = static_cast<float>(static_cast<double>(Bx) * Ay - static_cast<double>(By) * Ax);
    }
    if ((U < 0.0f || V < 0.0f || W < 0.0f) && (U > 0.0f || V > 0.0f || W > 0.0f)) return false;
    const float det = U + V + W;
    if (det == 0.0f) return false;
    const float T = U * (r.Sz * A[r.kz]) + V * (r.Sz * B[r.kz]) + W * (r.Sz * C[r.kz]);
    const float inv = 1.0f / det;
    t = T * inv;
    if (!(t >= tnear && t <= tfar)) return false;
    u = V * inv;  // p1's weight
    v = W * inv;  // p2's weight
    return true;
}

// The slab test, its far distance widened by 1 + 2γ₃ (γₙ = nε / (1 − nε)): a box is never
// missed by rounding where it holds a triangle the ray meets.
bool hitBox(Vec3 lo, Vec3 hi, Vec3 o, Vec3 inv, float tnear, float tfar, float& entry) {
    constexpr float eps = 0x1p-24f, gamma3 = 3.0f * eps / (1.0f - 3.0f * eps), widen = 1.0f + 2.0f * gamma3;
    // The far end widened too: a triangle on a box's face (an axis-aligned wall) at the nearest
    // distance so far must not lose its box to the entry's rounding (ties are then decided by
    // the triangles, as testing every one decides them).
    float t0 = tnear, t1 = tfar * widen;
    for (int a = 0; a < 3; ++a) {
        if (std::isinf(inv[a])) {  // along the slab's planes: inside it or never
            if (o[a] < lo[a] || o[a] > hi[a]) return false;
            continue;
        }
        float n = (lo[a] - o[a]) * inv[a], f = (hi[a] - o[a]) * inv[a];
        if (n > f) std::swap(n, f);
        t0 = std::max(t0, n);
        t1 = std::min(t1, f * widen);  // (t1 starts at tfar widened: see below)
        if (t0 > t1) return false;
    }
    entry = t0;
    return true;
}

Vec3 centroid(const Bvh::Triangle& t) { return (t.p0 + t.p1 + t.p2) * (1.0f / 3.0f); }

// Triangle tri met at (t, u, v), no farther than `best`: kept as the nearest so far unless it
// ties the one kept and that one is lower in (geom, prim) — the same hit whatever the order the
// triangles are met in.
void keepNearest(const Bvh::Triangle& tri, float t, float u, float v, bool& found, float& best, Bvh::Hit& hit) {
    if (found && t == best && std::pair(tri.geom, tri.prim) > std::pair(hit.geom, hit.prim)) return;
    found = true;
    best = t;
    hit = {tri.geom, tri.prim, t, u, v};
}

}  // namespace

Bvh::Bvh(std::vector<Triangle> triangles) : tris_(std::move(triangles)) {
    if (tris_.empty()) return;
    nodes_.reserve(2 * tris_.size() / kLeaf + 1);
    struct Task {
        std::uint32_t node, begin, end;
        int depth;
    };
    std::vector<Task> todo;
    nodes_.push_back({});
    todo.push_back({0, 0, static_cast<std::uint32_t>(tris_.size()), 0});
    while (!todo.empty()) {
        const Task task = todo.back();
        todo.pop_back();
        Box bounds, cbounds;
        for (std::uint32_t i = task.begin; i < task.end; ++i) {
            bounds.grow(tris_[i].p0);
            bounds.grow(tris_[i].p1);
            bounds.grow(tris_[i].p2);
            cbounds.grow(centroid(tris_[i]));
        }
        Node& node = nodes_[task.node];
        node.lo = bounds.lo;
        node.hi = bounds.hi;
        const std::uint32_t n = task.end - task.begin;
        const Vec3 extent = cbounds.hi - cbounds.lo;
        const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
        if (n <= kLeaf || !(extent[axis] > 0.0f)) {  // small, or every centroid at one point
            node.first = task.begin;
            node.count = n;
            continue;
        }
        std::uint32_t mid = 0;
        if (task.depth < kSahDepth) {
            // The surface area heuristic over kBins bins of the centroids along the widest axis.
            std::array<Box, kBins> bin;
            std::array<std::uint32_t, kBins> count{};
            const float scale = kBins / extent[axis];
            auto binOf = [&](const Triangle& t) {  // clamped before the cast (NaN, ∞ from a denormal extent: bin 0 or the last)
                const float at = (centroid(t)[axis] - cbounds.lo[axis]) * scale;
                return at >= static_cast<float>(kBins - 1) ? kBins - 1 : (at > 0.0f ? static_cast<int>(at) : 0);
            };
            for (std::uint32_t i = task.begin; i < task.end; ++i) {
                const int b = binOf(tris_[i]);
                ++count[b];
                bin[b].grow(tris_[i].p0);
                bin[b].grow(tris_[i].p1);
                bin[b].grow(tris_[i].p2);
            }
            std::array<float, kBins - 1> leftCost{};
            Box acc;
            std::uint32_t accCount = 0;
            for (int b = 0; b < kBins - 1; ++b) {
                acc.grow(bin[b]);
                accCount += count[b];
                leftCost[b] = acc.area() * static_cast<float>(accCount);
            }
            acc = Box{};
            accCount = 0;
            float best = std::numeric_limits<float>::max();
            int split = -1;
            for (int b = kBins - 1; b > 0; --b) {
                acc.grow(bin[b]);
                accCount += count[b];
                const float cost = leftCost[b - 1] + acc.area() * static_cast<float>(accCount);
                if (accCount < n && accCount > 0 && cost < best) {
                    best = cost;
                    split = b;
                }
            }
            if (split > 0) {
                Triangle* m = std::partition(tris_.data() + task.begin, tris_.data() + task.end,
                                             [&](const Triangle& t) { return binOf(t) < split; });
                mid = static_cast<std::uint32_t>(m - tris_.data());
            }
        }
        if (mid <= task.begin || mid >= task.end) {  // deep, or no split found: the median
            mid = task.begin + n / 2;
            std::nth_element(tris_.begin() + task.begin, tris_.begin() + mid, tris_.begin() + task.end,
                             [&](const Triangle& a, const Triangle& b) {
                                 const float ca = centroid(a)[axis], cb = centroid(b)[axis];
                                 return ca < cb || (ca == cb && (a.geom < b.geom || (a.geom == b.geom && a.prim < b.prim)));
                             });
        }
        const auto left = static_cast<std::uint32_t>(nodes_.size());
        nodes_.push_back({});
        const auto right = static_cast<std::uint32_t>(nodes_.size());
        nodes_.push_back({});
        // Children: the first right after its parent is not kept; each inner node names both.
        nodes_[task.node].first = left;
        nodes_[task.node].count = 0;
        todo.push_back({right, mid, task.end, task.depth + 1});
        todo.push_back({left, task.begin, mid, task.depth + 1});
    }
}

template <bool AnyHit> bool Bvh::traverse(Vec3 o, Vec3 d, float tnear, float tfar, Hit* hit) const {
    if (nodes_.empty()) return false;
    const WatertightRay wr(d);
    const Vec3 inv(1.0f / d.x, 1.0f / d.y, 1.0f / d.z);
    std::array<std::uint32_t, kStack> stack;
    int top = 0;
    stack[top++] = 0;
    bool found = false;
    float best = tfar;
    while (top > 0) {
        const Node& node = nodes_[stack[--top]];
        float entry = 0.0f;
        if (!hitBox(node.lo, node.hi, o, inv, tnear, best, entry)) continue;
        if (node.count > 0) {
            for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
                float t = 0.0f, u = 0.0f, v = 0.0f;
                if (!hitTriangle(wr, o, tris_[i], tnear, best, t, u, v)) continue;
                if constexpr (AnyHit) return true;
                keepNearest(tris_[i], t, u, v, found, best, *hit);
            }
            continue;
        }
        // Both children; the nearer is taken first (pushed last).
        const std::uint32_t a = node.first, b = node.first + 1;
        float ea = 0.0f, eb = 0.0f;
        const bool ha = hitBox(nodes_[a].lo, nodes_[a].hi, o, inv, tnear, best, ea);
        const bool hb = hitBox(nodes_[b].lo, nodes_[b].hi, o, inv, tnear, best, eb);
        if (ha && hb) {
            stack[top++] = ea <= eb ? b : a;
            stack[top++] = ea <= eb ? a : b;
        } else if (ha) {
            stack[top++] = a;
        } else if (hb) {
            stack[top++] = b;
        }
    }
    return found;
}

bool Bvh::intersect(Vec3 o, Vec3 d, float tnear, float tfar, Hit& hit) const { return traverse<false>(o, d, tnear, tfar, &hit); }

bool Bvh::occluded(Vec3 o, Vec3 d, float tnear, float tfar) const { return traverse<true>(o, d, tnear, tfar, nullptr); }

bool Bvh::intersectAll(Vec3 o, Vec3 d, float tnear, float tfar, Hit& hit) const {
    const WatertightRay wr(d);
    bool found = false;
    float best = tfar;
    for (const Triangle& tri : tris_) {
        float t = 0.0f, u = 0.0f, v = 0.0f;
        if (hitTriangle(wr, o, tri, tnear, best, t, u, v)) keepNearest(tri, t, u, v, found, best, hit);
    }
    return found;
}

}  // namespace shadelab::detail
