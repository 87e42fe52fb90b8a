#include "panes.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

#include <shadelab/error.h>
#include <shadelab/i18n_format.h>
#include <shadelab/light.h>
#include <shadelab/pathtrace.h>
#include <shadelab/supersample.h>

namespace shadelab::view {

using Clock = std::chrono::steady_clock;

// A path-traced pane's image, refined on a thread of its own: a PathTracer of the pane's scene
// at one sub-pixel (the live view draws one sample a pixel, as the other panes do), a sample per
// pixel a pass, each pass's mean encoded and handed over. An edit makes a new one; the old one
// is cancelled mid-pass and joined. Where there are no threads (the page), the UI thread traces
// it in steps instead (step(), a few milliseconds a frame: PathTracer::advance).
struct LiveTrace {
    // Edits in quick succession (a slider dragged) each make a new trace: one waits this long
    // before it starts, so that a trace an edit would cancel at once takes no time from the
    // panes being drawn for the edits.
    static constexpr auto kQuiet = std::chrono::milliseconds(120);
#ifdef __EMSCRIPTEN__
    static constexpr bool kThreaded = false;
#else
    static constexpr bool kThreaded = true;
#endif
    static constexpr double kStepMs = 30.0;  // the UI thread's share of a frame when it traces
    std::atomic<bool> cancel{false};
    std::atomic<int> target;
    std::function<void()> ready;  // called (on the trace's thread) when a pass is there to show
    std::mutex mutex;  // guards what follows
    Image image;
    int samples = 0;
    double perSecond = 0.0;
    std::string error;
    bool fresh = false, finished = false;
    std::thread worker;
    // Traced in steps: the scene until the first, then the tracer, and the time spent tracing.
    std::optional<Scene> scene;
    std::unique_ptr<PathTracer> stepped;
    double steppedSeconds = 0.0;
    const Clock::time_point made = Clock::now();

    LiveTrace(Scene s, int stopAt, std::function<void()> onReady) : target(stopAt), ready(std::move(onReady)) {
        s.render.supersample = 1;
        if (kThreaded) worker = std::thread([this, s = std::move(s)]() mutable { run(std::move(s)); });
        else scene = std::move(s);
    }
    ~LiveTrace() {
        cancel = true;
        if (worker.joinable()) worker.join();
    }
    void run(Scene s) {
        try {
            for (const auto until = Clock::now() + kQuiet; Clock::now() < until;) {
                if (cancel) return finish();
                std::this_thread::sleep_for(std::chrono::milliseconds(10));
            }
            PathTracer tracer(std::move(s), PathTraceSettings{});  // the CLI's defaults: seed 1, 8 bounces
            const auto t0 = Clock::now();
            while (!cancel && tracer.samples() < target.load()) {
                if (!tracer.addSamples(1, &cancel)) break;
                publish(tracer, std::chrono::duration<double>(Clock::now() - t0).count());
            }
        } catch (const std::exception& e) {
            std::lock_guard<std::mutex> lock(mutex);
            error = e.what();
        }
        finish();
    }
    // Without threads: the next few milliseconds of the trace, on the calling (UI) thread.
    void step() {
        if (kThreaded || finished || Clock::now() - made < kQuiet) return;
        try {
            const auto t0 = Clock::now();
            if (!stepped) {
                stepped = std::make_unique<PathTracer>(std::move(*scene), PathTraceSettings{});
                scene.reset();
            }
            const bool pass = stepped->samples() < target.load() && stepped->advance(kStepMs);
            steppedSeconds += std::chrono::duration<double>(Clock::now() - t0).count();
            if (pass) publish(*stepped, steppedSeconds);
            if (stepped->samples() >= target.load()) finished = true;
        } catch (const std::exception& e) {
            error = e.what();
            finished = true;
        }
    }
    void publish(const PathTracer& tracer, double seconds) {
        Image img = tracer.encoded();
        std::lock_guard<std::mutex> lock(mutex);
        image = std::move(img);
        samples = tracer.samples();
        perSecond = seconds > 0.0 ? samples / seconds : 0.0;
        fresh = true;
        if (ready) ready();
    }
    void finish() {
        {
            std::lock_guard<std::mutex> lock(mutex);
            finished = true;
        }
        if (ready) ready();
    }
    bool done() {
        std::lock_guard<std::mutex> lock(mutex);
        return (finished || !error.empty() || samples >= target.load()) && !fresh;  // its last pass shown too
    }
};

// A cpu pane's frames, drawn on a thread of its own with a renderer of its own: submit() hands it
// the latest scene (one waiting is replaced: only the newest is drawn); the last one finished is
// taken by showFinished. A drag's frame (a refinement's first parts, or a preview) cancels the
// frame being drawn unless that is a drag's frame too (RenderOptions::cancel: it stops between
// tiles), so a drag resumed while the exact frame is drawn is answered at once; drag frames are
// short and are not cut short, so one always reaches the screen.
struct CpuJob {
    std::atomic<bool> cancel{false};
    std::mutex mutex;  // guards what follows
    std::condition_variable wake;
    std::optional<Scene> pending;
    Image finished;
    int pendingDivisor = 1, finishedDivisor = 1;  // the preview divisor of the frame waiting, and of the one finished
    RefineStep pendingStep, finishedStep;         // the refinement step of each (its lights already the step's)
    double ms = 0.0;
    std::string error;
    bool fresh = false, busy = false, quit = false;
    bool drawingDrag = false;  // the frame being drawn is a drag's
    std::unique_ptr<Renderer> renderer;
    std::thread worker;

    static bool dragFrame(int divisor, const RefineStep& step) { return divisor > 1 || (!step.exact() && step.from == 0); }

    std::function<void()> ready;  // called (on the job's thread) when a frame is there to show

    explicit CpuJob(std::function<void()> onReady) : ready(std::move(onReady)) {
        RenderOptions ro;
        ro.cancel = &cancel;
        renderer = makeRenderer("cpu", ro);
        worker = std::thread([this] { run(); });
    }
    ~CpuJob() {
        {
            std::lock_guard<std::mutex> lock(mutex);
            quit = true;
            cancel = true;  // a frame being drawn is given up: the UI does not wait for it
        }
        wake.notify_all();
        worker.join();
    }
    void submit(Scene scene, int divisor, RefineStep step) {
        {
            std::lock_guard<std::mutex> lock(mutex);
            pending = std::move(scene);
            pendingDivisor = divisor;
            pendingStep = step;
            if (busy && !drawingDrag && dragFrame(divisor, step)) cancel = true;
        }
        wake.notify_all();
    }
    bool working() {
        std::lock_guard<std::mutex> lock(mutex);
        return busy || pending.has_value() || fresh;
    }
    void run() {
        Image image;
        for (;;) {
            Scene scene;
            int divisor = 1;
            RefineStep step;
            {
                std::unique_lock<std::mutex> lock(mutex);
                wake.wait(lock, [&] { return quit || pending.has_value(); });
                if (quit) return;
                scene = std::move(*pending);
                pending.reset();
                divisor = pendingDivisor;
                step = pendingStep;
                busy = true;
                drawingDrag = dragFrame(divisor, step);
                cancel = false;
            }
            const auto t0 = Clock::now();
            std::string failed;
            try {
                renderer->render(scene, image);
            } catch (const Cancelled&) {
                std::lock_guard<std::mutex> lock(mutex);
                busy = false;
                continue;  // the newer scene waiting is drawn next
            } catch (const std::exception& e) {
                failed = e.what();
            }
            std::lock_guard<std::mutex> lock(mutex);
            busy = false;
            ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
            error = failed;
            if (failed.empty()) std::swap(finished, image);
            finishedDivisor = divisor;
            finishedStep = step;
            fresh = true;
            if (ready) ready();
        }
    }
};

namespace {

// A refinement's pixels: bytes decoded to linear values (the scene's encoding undone), and
// linear values in [0, 1] in 65536 steps encoded as encodeImage does.
struct Codec {
    float decode[256];
    std::vector<std::uint8_t> encode;
    explicit Codec(Encoding e) {
        for (int b = 0; b < 256; ++b)  // the box filter's decoding (supersample.h), 24-bit fixed point
            decode[b] = e == Encoding::Srgb ? static_cast<float>(srgbSampleLinear(static_cast<std::uint8_t>(b))) * 0x1p-24f
                                            : static_cast<float>(b) / 255.0f;
        LinearImage ramp(65536, 1);
        for (int k = 0; k < 65536; ++k) ramp.rgb[static_cast<std::size_t>(k) * 3] = static_cast<float>(k) / 65535.0f;
        const Image bytes = encodeImage(ramp, e);
        encode.resize(65536);
        for (std::size_t k = 0; k < 65536; ++k) encode[k] = bytes.rgb[k * 3];
    }
};

const Codec& codec(Encoding e) {
    static const Codec linear(Encoding::Linear), srgb(Encoding::Srgb);
    return e == Encoding::Srgb ? srgb : linear;
}

}  // namespace

void readFramebuffer(GLuint fbo, int x, int y, int w, int h, Image& out) {
    static std::vector<unsigned char> rgba;  // (the UI thread's)
    rgba.resize(static_cast<std::size_t>(w) * h * 4);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
    if (fbo == 0) glReadBuffer(GL_BACK);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(x, y, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    out.width = w;
    out.height = h;
    out.rgb.resize(static_cast<std::size_t>(w) * h * 3);
    for (int r = 0; r < h; ++r)
        for (int c = 0; c < w; ++c)
            for (int k = 0; k < 3; ++k)
                out.rgb[(static_cast<std::size_t>(r) * w + c) * 3 + k] = rgba[(static_cast<std::size_t>(h - 1 - r) * w + c) * 4 + k];
}

// Each step's image estimates the whole (partialLights): the steps so far, weighted by their
// parts, average to the mean over parts [0, done), shown encoded again.
const Image& Panes::refined(Pane& p, const Image& image, const RefineStep& step) {
    Pane::Refinement& r = p.refine;
    const Codec& c = codec(p.scene.render.encoding);
    const std::size_t n = image.rgb.size();
    if (step.from == 0 || r.sum.size() != n) r.sum.assign(n, 0.0f);
    const float w = static_cast<float>(step.to - step.from);
    for (std::size_t i = 0; i < n; ++i) r.sum[i] += w * c.decode[image.rgb[i]];
    r.done = step.to;
    const float scale = 65535.0f / static_cast<float>(step.to);
    static Image shown;  // (the UI thread's)
    shown.width = image.width;
    shown.height = image.height;
    shown.rgb.resize(n);
    for (std::size_t i = 0; i < n; ++i)
        shown.rgb[i] = c.encode[static_cast<std::size_t>(std::clamp(r.sum[i] * scale + 0.5f, 0.0f, 65535.0f))];
    return shown;
}

// While the user drags, the first parts: as many as fit the pane's budget (kPreviewMs shared by
// the panes) by the last exact frame's time, then halved or doubled by each drag frame's own.
// When the input stops, the parts summed so far doubled while under a quarter of them (so at
// most a quarter of the light samples are drawn twice), then the exact frame; on gl the exact
// frame at once (a gl step draws its lights' shadow maps, six 1024² layers each, and costs more
// than it shows). A fast pane, or one without area lights, draws exact.
RefineStep Panes::nextStep(Pane& p, bool live, bool gl) const {
    const double budget = kPreviewMs / static_cast<double>(panes_.size());
    Pane::Refinement& r = p.refine;
    const int chunks = refinementChunks(p.scene.lights);
    if (chunks != r.chunks) r.dragParts = 0;  // chosen again for these lights
    r.chunks = chunks;
    if (r.chunks <= 1 || p.fullMs <= budget) return {};
    if (live) {
        if (r.dragParts == 0) {
            r.dragParts = 1;
            while (r.dragParts * 2 <= r.chunks && p.fullMs * (r.dragParts * 2) / r.chunks <= budget) r.dragParts *= 2;
        }
        r.dragParts = std::min(r.dragParts, r.chunks);
        if (r.dragParts >= r.chunks) return {};
        return {0, r.dragParts, r.chunks};
    }
    if (gl || r.done == 0 || r.done * 4 >= r.chunks) return {};
    return {r.done, std::min(r.chunks, 2 * r.done), r.chunks};
}

// A frame of pane p now on screen (or failed: p.error), drawn in `ms` at 1/divisor size: an exact
// full-size frame's time decides the next drag's parts; a drag frame's own halves them above
// 1.5 × the budget and doubles them below 0.4 ×; an exact or failed frame ends the refinement.
void Panes::frameShown(Pane& p, double ms, int divisor, const RefineStep& step) const {
    p.ms = ms;
    p.shown = divisor;
    if (divisor == 1 && step.exact()) p.fullMs = ms;
    Pane::Refinement& r = p.refine;
    if (step.exact() || !p.error.empty()) {
        r.done = 0;
        return;
    }
    const double budget = kPreviewMs / static_cast<double>(panes_.size());
    if (step.from != 0) return;
    if (ms > 1.5 * budget && r.dragParts > 1) r.dragParts /= 2;
    else if (ms < 0.4 * budget && r.dragParts * 2 < r.chunks) r.dragParts *= 2;
}

Panes::Surface::~Surface() {
    if (fbo) glDeleteFramebuffers(1, &fbo);
    if (texture) glDeleteTextures(1, &texture);
}

Panes::~Panes() = default;

void Panes::set(std::vector<Pane> panes) {
    if (panes.empty()) panes.resize(1);
    panes_ = std::move(panes);
    ++generation_;
    dividers_.clear();
    for (std::size_t i = 1; i < panes_.size(); ++i) dividers_.push_back(static_cast<float>(i) / static_cast<float>(panes_.size()));
}

void Panes::columns(std::size_t i, int W, int& x0, int& x1) const {
    x0 = i == 0 ? 0 : static_cast<int>(std::lround(dividers_[i - 1] * static_cast<float>(W)));
    x1 = i + 1 == panes_.size() ? W : static_cast<int>(std::lround(dividers_[i] * static_cast<float>(W)));
}

std::size_t Panes::at(int x, int W) const {
    for (std::size_t i = 0; i + 1 < panes_.size(); ++i) {
        int x0 = 0, x1 = 0;
        columns(i, W, x0, x1);
        if (x < x1) return i;
    }
    return panes_.size() - 1;
}

void Panes::updateScene(Pane& p, const SceneDocument& doc, int W, int H) const {
    if (p.own) {
        if (p.sceneVersion == 0) {  // read once: the main document's edits do not reach it
            p.own->readWith(p.sets, p.scene, p.cache);
            p.sceneVersion = 1;
        }
    } else if (p.sceneVersion != doc.version()) {
        doc.readWith(p.sets, p.scene, p.cache);
        if (p.shading) {
            p.scene.render.shading = *p.shading;
            for (auto& o : p.scene.objects) o.shading.reset();
        }
        if (p.reflection) {
            p.scene.render.reflection = *p.reflection;
            for (auto& o : p.scene.objects) o.reflection.reset();
        }
        p.sceneVersion = doc.version();
    }
    p.scene.image.width = W;
    p.scene.image.height = H;
}

const Scene& Panes::scene(std::size_t i, const SceneDocument& doc) const {
    const Pane& p = panes_.at(i);
    return p.w > 0 && (p.own || p.sceneVersion == doc.version()) ? p.scene : doc.scene();
}

// A backend that needs the fixed-function pipeline (the table's fixedFunction) says so where
// the window's context is a core profile.
Panes::Surface& Panes::surface(std::size_t pane, const std::string& backend, bool compatContext) {
    auto& s = surfaces_[{pane, backend}];
    if (!s) {
        if (const BackendSpec* b = findBackend(backend); b && b->fixedFunction && !compatContext)
            throw IoError(trf("{} needs a compatibility GL context, which this display does not offer", backend));
        s = std::make_unique<Surface>();
    }
    return *s;
}

// A surface's renderer, made when a frame is first drawn here (a cpu pane drawing on its own
// thread, or a path-traced one, has its own and needs none).
Renderer& Panes::rendererOf(Surface& s, const std::string& backend) {
    if (!s.renderer) {
        RenderOptions ro;
        ro.glCurrentContext = true;
        s.renderer = makeRenderer(backend, ro);
    }
    return *s.renderer;
}

bool Panes::previewShown() const {
    return std::any_of(panes_.begin(), panes_.end(), [](const Pane& p) { return p.divisor > 1 || p.refine.done > 0; });
}

bool Panes::jobsShown() const {
    return std::none_of(panes_.begin(), panes_.end(), [](const Pane& p) { return p.job && p.job->working(); });
}

bool Panes::refining() const {
    return std::any_of(panes_.begin(), panes_.end(), [](const Pane& p) { return (p.trace && !p.trace->done()) || (p.job && p.job->working()); });
}

void Panes::showFinished(std::size_t i) {
    Pane& p = panes_[i];
    if (!p.job) return;
    Image image;
    RefineStep step;
    {
        std::lock_guard<std::mutex> lock(p.job->mutex);
        if (!p.job->fresh) return;
        p.job->fresh = false;
        p.error = p.job->error;
        step = p.job->finishedStep;
        frameShown(p, p.job->ms, p.job->finishedDivisor, step);
        if (!p.error.empty()) return;
        image = std::move(p.job->finished);
    }
    if (const auto it = surfaces_.find({i, std::string("cpu")}); it != surfaces_.end())
        upload(*it->second, step.exact() ? image : refined(p, image, step));
}

void Panes::setSampleTarget(int samples) {
    sampleTarget_ = samples;
    for (Pane& p : panes_) {
        if (!p.trace) continue;
        p.trace->target = samples;
        // A trace past the new count, or one that stopped short of it, starts again (traced
        // anew at the next frame): the pane then shows exactly that many samples.
        std::lock_guard<std::mutex> lock(p.trace->mutex);
        if (p.trace->samples > samples || (p.trace->finished && p.trace->samples < samples && p.trace->error.empty()))
            p.drawnBackend.clear();
    }
}

bool Panes::settled(const SceneDocument& doc, const std::string& viewBackend) const {
    if (refining() || previewShown()) return false;
    return std::all_of(panes_.begin(), panes_.end(), [&](const Pane& p) {
        return !p.error.empty() || (p.version == doc.version() && p.drawnBackend == (p.backend.empty() ? viewBackend : p.backend));
    });
}

bool Panes::samplesReached(const SceneDocument& doc, const std::string& viewBackend) const {
    return std::all_of(panes_.begin(), panes_.end(), [&](const Pane& p) {
        if ((p.backend.empty() ? viewBackend : p.backend) != "pathtrace") return true;
        if (p.version != doc.version() || p.drawnBackend != "pathtrace") return false;  // its trace is not of this document yet
        if (!p.error.empty() || !p.trace) return true;  // it failed: nothing to wait for
        std::lock_guard<std::mutex> lock(p.trace->mutex);
        return !p.trace->error.empty() || (p.samples >= sampleTarget_ && !p.trace->fresh);  // the last pass is on screen
    });
}

void Panes::upload(Surface& s, const Image& image) {
    const int DW = image.width, DH = image.height;
    if (!s.texture || s.texW != DW || s.texH != DH) {
        if (!s.texture) glGenTextures(1, &s.texture);
        glBindTexture(GL_TEXTURE_2D, s.texture);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, DW, DH, 0, GL_RGB, GL_UNSIGNED_BYTE, nullptr);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        if (!s.fbo) glGenFramebuffers(1, &s.fbo);
        glBindFramebuffer(GL_FRAMEBUFFER, s.fbo);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, s.texture, 0);
        s.texW = DW;
        s.texH = DH;
    }
    s.w = DW;
    s.h = DH;
    glBindTexture(GL_TEXTURE_2D, s.texture);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, DW, DH, GL_RGB, GL_UNSIGNED_BYTE, image.rgb.data());
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    s.textureShown = true;
}

double Panes::lastMs() const {
    double ms = 0.0;
    for (const Pane& p : panes_) ms += p.ms;
    return ms;
}

void Panes::draw(const SceneDocument& doc, const std::string& viewBackend, int W, int H, bool live, bool force, bool compatContext,
                 bool background) {
    for (std::size_t i = 0; i < panes_.size(); ++i) {
        Pane& p = panes_[i];
        const std::string backend = p.backend.empty() ? viewBackend : p.backend;
        int x0 = 0, x1 = W;
        columns(i, W, x0, x1);
        const int PW = std::max(1, x1 - x0);
        const bool async = background && backend == "cpu";
        if (!async && p.job) {  // drawn here from now on; a frame the job had not shown is drawn again
            if (p.job->working()) p.drawnBackend.clear();
            p.job.reset();
        }
        const bool stale = p.version != doc.version() || p.w != PW || p.h != H || p.drawnBackend != backend;
        if (backend == "pathtrace") {  // refined off this thread: a new trace when stale, else its latest pass shown
            p.refine.done = 0;
            drawTraced(i, doc, PW, H, stale, compatContext);
            continue;
        }
        p.trace.reset();
        if (async) showFinished(i);  // the last frame the pane's thread finished, if new
        // A refinement's next step, once the input stops (the pane's thread idle: its step shown).
        const bool refineOn = !live && !stale && p.refine.done > 0 && !(async && p.job && p.job->working());
        if (!force && !stale && !(p.divisor > 1 && !live) && !refineOn) continue;
        if (stale && !live) p.refine.done = 0;  // an edit not dragged (or another size): drawn exact
        int divisor = 1;
        RefineStep step;
        const auto t0 = Clock::now();
        p.error.clear();
        try {
            updateScene(p, doc, PW, H);
            Surface& s = surface(i, backend, compatContext);
            checkDrawable(backend, p.scene);
            step = nextStep(p, live, findBackend(backend)->needsGl);
            if (step.exact() && p.refine.chunks <= 1 && live && p.fullMs > kPreviewMs)  // nothing to take in parts: a preview
                divisor = std::min(4, static_cast<int>(std::ceil(std::sqrt(p.fullMs / kPreviewMs))));
            const int DW = std::max(1, PW / divisor), DH = std::max(1, H / divisor);
            // The scene keeps the pane's size (the probe reads it); the preview is drawn smaller.
            p.scene.image.width = DW;
            p.scene.image.height = DH;
            struct Restore {
                Scene& scene;
                int w, h;
                ~Restore() {
                    scene.image.width = w;
                    scene.image.height = h;
                }
            } restore{p.scene, PW, H};
            // A refinement step draws the scene with its part of the area lights' samples.
            std::vector<Light> lights;
            if (!step.exact()) {
                lights = std::move(p.scene.lights);
                p.scene.lights = partialLights(lights, step.from, step.to, step.chunks);
            }
            struct RestoreLights {
                Scene& scene;
                std::vector<Light>& lights;
                bool partial;
                ~RestoreLights() {
                    if (partial) scene.lights = std::move(lights);
                }
            } restoreLights{p.scene, lights, !step.exact()};
            if (async) {  // drawn on the pane's thread; shown by a later frame, when it is finished
                if (!p.job) p.job = std::make_shared<CpuJob>(wake_);
                p.job->submit(p.scene, divisor, step);
            } else if (!findBackend(backend)->needsGl) {  // a CPU image: uploaded to the surface's texture
                rendererOf(s, backend).render(p.scene, s.image);
                upload(s, step.exact() ? s.image : refined(p, s.image, step));
            } else if (!step.exact()) {  // read back, summed, shown from the surface's texture
                Renderer& r = rendererOf(s, backend);
                r.draw(p.scene);
                readFramebuffer(r.glFramebuffer(), 0, 0, DW, DH, s.image);
                upload(s, refined(p, s.image, step));
            } else {
                rendererOf(s, backend).draw(p.scene);
                s.w = DW;
                s.h = DH;
                s.textureShown = false;
            }
        } catch (const std::exception& e) {
            p.error = e.what();
            p.refine.done = 0;
            p.job.reset();  // a frame still being drawn is of a scene that no longer draws: not shown
        }
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        if (!async)  // (a background frame's time, its divisor and its step come with it: showFinished)
            frameShown(p, std::chrono::duration<double, std::milli>(Clock::now() - t0).count(), divisor, step);
        p.divisor = divisor;
        p.version = doc.version();
        p.w = PW;
        p.h = H;
        p.drawnBackend = backend;
    }
}

void Panes::drawTraced(std::size_t i, const SceneDocument& doc, int PW, int H, bool stale, bool compatContext) {
    Pane& p = panes_[i];
    if (stale) {
        p.error.clear();
        p.trace.reset();  // cancelled and joined
        p.samples = 0;
        p.samplesPerSecond = 0.0;
        try {
            updateScene(p, doc, PW, H);
            checkDrawable("pathtrace", p.scene);
            surface(i, "pathtrace", compatContext);
            p.trace = std::make_shared<LiveTrace>(p.scene, sampleTarget_, wake_);
        } catch (const std::exception& e) {
            p.error = e.what();
        }
        p.version = doc.version();
        p.w = PW;
        p.h = H;
        p.divisor = p.shown = 1;
        p.drawnBackend = "pathtrace";
    }
    if (!p.trace) return;
    p.trace->step();  // without threads: traced here, a few milliseconds a frame
    Image image;
    {
        std::lock_guard<std::mutex> lock(p.trace->mutex);
        if (!p.trace->error.empty()) p.error = p.trace->error;
        if (!p.trace->fresh) return;
        p.trace->fresh = false;
        image = p.trace->image;
        p.samples = p.trace->samples;
        p.samplesPerSecond = p.trace->perSecond;
    }
    const auto t0 = Clock::now();
    upload(*surfaces_.at({i, std::string("pathtrace")}), image);
    p.ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

void Panes::blit(int vx, int y0, int W, int H) const {
    for (std::size_t i = 0; i < panes_.size(); ++i) {
        const Pane& p = panes_[i];
        int x0 = 0, x1 = 0;
        columns(i, W, x0, x1);
        const auto it = surfaces_.find({i, p.drawnBackend});
        const BackendSpec* spec = findBackend(p.drawnBackend);
        // Nothing to show: a failed pane, one not drawn yet at this size, or a CPU image not uploaded yet.
        if (!p.error.empty() || it == surfaces_.end() || p.w != x1 - x0 || p.h != H || !spec ||
            (it->second->textureShown ? it->second->fbo == 0 : !it->second->renderer)) {
            glEnable(GL_SCISSOR_TEST);
            glScissor(vx + x0, y0, x1 - x0, H);
            glClearColor(0.11f, 0.11f, 0.13f, 1.0f);
            glClear(GL_COLOR_BUFFER_BIT);
            glDisable(GL_SCISSOR_TEST);
            continue;
        }
        const Surface& s = *it->second;
        const bool cpu = s.textureShown;  // its texture (a GL backend draws into a framebuffer of its own)
        glBindFramebuffer(GL_READ_FRAMEBUFFER, cpu ? s.fbo : s.renderer->glFramebuffer());
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
        glDisable(GL_SCISSOR_TEST);
        // The CPU image's row 0 is its top: its texture is read upside down. A preview is scaled up.
        const GLenum filter = p.shown > 1 ? GL_LINEAR : GL_NEAREST;
        if (cpu) glBlitFramebuffer(0, s.h, s.w, 0, vx + x0, y0, vx + x1, y0 + p.h, GL_COLOR_BUFFER_BIT, filter);
        else glBlitFramebuffer(0, 0, s.w, s.h, vx + x0, y0, vx + x1, y0 + p.h, GL_COLOR_BUFFER_BIT, filter);
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
    }
}

}  // namespace shadelab::view
