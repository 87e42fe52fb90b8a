#include <shadelab/render.h>

#include <chrono>
#include <cstring>
#include <thread>

#if SHADELAB_WITH_HIGHWAY
#include <hwy/cache_control.h>
#endif


#include <shadelab/error.h>
#include <shadelab/supersample.h>

#include "render/frame.h"
#include "util/i18n_text.h"

namespace shadelab {

int resolveThreads(int threads) {
    if (threads > 0) return threads;
    const unsigned hw = std::thread::hardware_concurrency();
    return hw > 0 ? static_cast<int>(hw) : 1;
}

std::vector<std::string> simdTargets() {
    std::vector<std::string> names;
    for (const detail::KernelTable* k : detail::simdKernels()) names.emplace_back(k->name);
    return names;
}

namespace detail {

#if !SHADELAB_WITH_HIGHWAY
// A build without Highway (SHADELAB_WITH_HIGHWAY=OFF) has the scalar reference alone.
const std::vector<const KernelTable*>& simdKernels() {
    static const std::vector<const KernelTable*> none;
    return none;
}
#endif

const KernelTable& kernelsFor(std::string_view simd) {
    if (simd == "off") return referenceKernels();
    const auto& tables = simdKernels();
    if (simd == "auto" || simd.empty()) return tables.empty() ? referenceKernels() : *tables.front();
    for (const KernelTable* k : tables)
        if (simd == k->name) return *k;
    std::string choices = "auto, off";
    for (const KernelTable* k : tables) choices += std::string(", ") + k->name;
    throw InputError(fillFields(i18n::tr("--simd {}: not a SIMD target of this build and CPU; expected one of {}"), {simd, choices}));
}

}  // namespace detail

std::string resolveSimd(std::string_view simd) { return detail::kernelsFor(simd).name; }

struct CpuRenderer::Impl {
    explicit Impl(const RenderOptions& o)
        : options(o), kernels(&detail::kernelsFor(o.simd)), pool(resolveThreads(o.threads)) {
        for (int i = 0; i < pool.threads(); ++i) scratch.push_back(std::make_unique<detail::TileScratch>());
    }

    RenderOptions options;
    const detail::KernelTable* kernels;
    detail::WorkerPool pool;
    NormalCache normals;
    detail::FrameData frame;
    std::vector<std::unique_ptr<detail::TileScratch>> scratch;  // one per worker slot
    std::uint64_t shadowQueries = 0;  // the last frame's tile stage's (RenderStats::shadowQueries)

    void sizeTarget(Image& target) const {
        const auto n = static_cast<std::size_t>(frame.width) * frame.height * 3;
        target.width = frame.width;
        target.height = frame.height;
        if (target.rgb.size() != n) target.rgb.resize(n);
    }

    void tiles(Image& img) {
        using namespace detail;
        FrameData& f = frame;
        const std::size_t tileCount = static_cast<std::size_t>(f.tilesX) * f.tilesY;
        IdBuffers* ids = options.ids;
        if (ids) {
            const std::size_t n = static_cast<std::size_t>(f.width) * f.height;
            ids->object.assign(n, IdBuffers::kNone);
            ids->face.assign(n, IdBuffers::kNone);
        }
        // Shadows: each tile's queries recorded, or replayed light by light from the last frame
        // where nothing they depend on has changed (a material or colour edit re-shades without a
        // ray; a moved light asks its own again).
        const std::size_t nl = f.lights.size();
        const bool logs = f.visibilityKey != 0;
        const bool whole = logs && f.visibilityRecorded == f.visibilityKey && f.visibility.size() == tileCount * nl &&
                           f.lightsRecorded.size() == nl;
        f.replayLight.assign(nl, 0);
        if (logs) {
            if (!whole) {
                f.visibility.resize(tileCount * nl);
                f.lightsRecorded.assign(nl, 0);
            }
            for (std::size_t li = 0; li < nl; ++li) f.replayLight[li] = whole && f.lightsRecorded[li] == f.lightVisibilityKeys[li];
            for (std::size_t t = 0; t < tileCount; ++t)
                for (std::size_t li = 0; li < nl; ++li)
                    if (!f.replayLight[li]) f.visibility[t * nl + li].clear();
        }
        f.visibilityRecorded = 0;  // until this frame's logs are whole
        const std::atomic<bool>* cancel = options.cancel;
        std::atomic<bool> skipped{false};
        std::atomic<std::uint64_t> asked{0};
        pool.forEach(tileCount, [&](std::size_t tile, int slot) {
            if (cancel && cancel->load(std::memory_order_relaxed)) {
                skipped.store(true, std::memory_order_relaxed);
                return;
            }
            thread_local std::vector<std::size_t> next;
            next.assign(nl, 0);
            VisibilityLog log{logs ? f.visibility.data() + tile * nl : nullptr, next.data(), f.replayLight.data()};
            tileVisibility = logs ? &log : nullptr;
            struct Done {
                VisibilityLog& log;
                std::atomic<std::uint64_t>& asked;
                ~Done() {
                    tileVisibility = nullptr;
                    if (log.asked) asked.fetch_add(log.asked, std::memory_order_relaxed);  // (a locked add per tile costs)
                }
            } done{log, asked};
            TileScratch& s = *scratch[static_cast<std::size_t>(slot)];
            const int tx = static_cast<int>(tile % f.tilesX), ty = static_cast<int>(tile / f.tilesX);
            const TileTask task{tx * kTile, ty * kTile, std::min(tx * kTile + kTile, f.width) - 1,
                                std::min(ty * kTile + kTile, f.height) - 1};
            s.list.clear();
            s.soleObject = TileScratch::kMixed;  // stays kMixed once a second object is seen
            for (const TriangleChunk& ch : f.chunks) {
                if (tile < ch.tileLo || tile > ch.tileHi) continue;
                const std::uint32_t b = ch.binStart[tile], e = ch.binStart[tile + 1];
                if (b == e) continue;
                if (s.list.empty()) s.soleObject = ch.object;
                else if (ch.object != s.soleObject) s.soleObject = TileScratch::kMixed;
                for (std::uint32_t i = b; i < e; ++i) s.list.push_back(&ch.tris[ch.binEntries[i]]);
            }
            if (s.list.empty()) s.reset();  // background only
            else kernels->rasterTile(f, task, s);
            kernels->resolveTile(f, task, s, img, ids);
        }, [](int) {
#if SHADELAB_WITH_HIGHWAY
            hwy::FlushStream();  // the fast path's streaming stores (resolveTile), ordered before the frame is done
#endif
        });
        if (skipped.load()) {
            if (logs) {  // replayed logs are untouched; recorded ones are not whole
                for (std::size_t li = 0; li < nl; ++li)
                    if (!f.replayLight[li]) f.lightsRecorded[li] = 0;
                f.visibilityRecorded = f.visibilityKey;
            }
            throw Cancelled("the frame was cancelled");
        }
        if (logs) {
            f.visibilityRecorded = f.visibilityKey;
            f.lightsRecorded = f.lightVisibilityKeys;
        }
        shadowQueries = asked.load();
    }
};

CpuRenderer::CpuRenderer(const RenderOptions& options) : impl_(std::make_unique<Impl>(options)) {}
CpuRenderer::~CpuRenderer() = default;

std::string_view CpuRenderer::simd() const { return impl_->kernels->name; }
int CpuRenderer::threads() const { return impl_->pool.threads(); }
void CpuRenderer::setIdBuffers(IdBuffers* ids) { impl_->options.ids = ids; }


void CpuRenderer::prepare(const Scene& scene, Image& target) {
    Impl& m = *impl_;
    detail::beginFrame(scene, m.options, *m.kernels, m.normals, m.frame);
    detail::reserveFrame(m.frame, m.pool.threads(), detail::Reserve::Everything);
    m.sizeTarget(target);
    for (auto& s : m.scratch) {
        s->list.reserve(4096);
        s->units.reserve(static_cast<std::size_t>(detail::kTileBlockCount) * 16);
    }
    // Wake the pool's workers and wait for them (up to 20 ms), so the first frame does not run
    // short of threads while they start.
    m.pool.wake();
}

void CpuRenderer::render(const Scene& scene, Image& target, RenderStats* stats) {
    using Clock = std::chrono::steady_clock;
    Impl& m = *impl_;
    const auto t0 = Clock::now();
    detail::beginFrame(scene, m.options, *m.kernels, m.normals, m.frame);
    m.sizeTarget(target);
    const auto t1 = Clock::now();
    detail::runGeometry(m.frame, *m.kernels, m.pool, stats);
    const auto t2 = Clock::now();
    m.tiles(target);
    if (stats) {
        stats->setupMs = std::chrono::duration<double, std::milli>(t1 - t0).count();
        stats->tilesMs = std::chrono::duration<double, std::milli>(Clock::now() - t2).count();
        stats->shadowQueries = m.shadowQueries;
        stats->triangles = 0;
        for (const Object& o : scene.objects) stats->triangles += o.mesh.triangleCount();
        stats->rasterized = 0;
        for (const detail::TriangleChunk& ch : m.frame.chunks) stats->rasterized += ch.tris.size();
    }
}

Image renderCpu(const Scene& scene, const RenderOptions& options, RenderStats* stats) {
    CpuRenderer r(options);
    Image img, samples;
    renderSupersampled(scene, img, samples, options.ids, [&](const Scene& s, Image& out) { r.render(s, out, stats); });
    return img;
}

}  // namespace shadelab
