// The view's panes and their renderers: one pane, or a split (the same scene in two to four
// settings side by side, or a figure's panels), each drawn by its backend into its own surface
// and copied to its columns of the view. It knows nothing of the window, the panels or the input:
// the App gives it the document, the view's size and whether the user is dragging.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <shadelab/backend.h>
#include <shadelab/gl_api.h>
#include <shadelab/scene_document.h>

namespace shadelab::view {

/// Pixels [x, x + w) × [y, y + h) of framebuffer `fbo` (0: the window's back buffer), y counted
/// from the bottom as GL counts, into `out` with row 0 at the top (as images are).
void readFramebuffer(GLuint fbo, int x, int y, int w, int h, Image& out);

struct LiveTrace;  // panes.cpp
struct CpuJob;     // panes.cpp

// One side of a split view: its settings over the document's, and what it drew.
struct Pane {
    std::string label, labelKo;  // a figure's panel: its label, and in Korean (empty: none given); a split: its word
    std::vector<SceneOverride> sets;
    std::string sweepKey, sweepValue;  // a split sweeping a parameter: its word and this pane's value (the label)
    std::string pinned;  // the last edit this pane does not show, its own value said instead ("materials.m.shininess = 5")
    std::optional<ShadingMode> shading;
    std::optional<ReflectionModel> reflection;
    std::string backend;  // empty: the view's backend
    const char* model = nullptr;  // `split local global`: the chapter's model the pane is (a msgid), drawn by `backend`
    // A gallery panel's own scene file (figure 10-46's corrugated surface beside the smooth
    // one): the pane shows it as the gallery renders it; edits go to the main document.
    std::shared_ptr<const SceneDocument> own;
    ShapeCache cache;
    Scene scene;
    std::string error;
    double ms = 0.0;
    double fullMs = 0.0;  // the last full-size frame's time (decides the preview's size)
    int divisor = 1;      // drawn at 1/divisor of the pane's size (a preview while dragging)
    int shown = 1;        // the divisor of the frame on screen (a cpu pane's thread may still be drawing the next)
    // What is on screen: drawn from this version of the document at this size with this backend.
    std::uint64_t version = 0, sceneVersion = 0;
    int w = 0, h = 0;
    std::string drawnBackend;
    // pathtrace: the image refined on a thread of its own, a sample per pixel a pass; on screen
    // the latest pass's (samples so far, and how fast they come).
    std::shared_ptr<LiveTrace> trace;
    int samples = 0;
    double samplesPerSecond = 0.0;
    // cpu, interactively: frames drawn on a thread of the pane's own, the last finished one on
    // screen until the next is ready (the panels never wait for a slow frame).
    std::shared_ptr<CpuJob> job;
    // Progressive refinement: a slow frame whose area lights can be drawn in parts
    // (partialLights), while the user drags and for a few frames after.
    struct Refinement {
        int chunks = 1;          // the parts of every area light's samples (refinementChunks)
        int done = 0;            // the image on screen sums parts [0, done); 0: it is the exact frame
        int dragParts = 0;       // the parts a drag frame draws (0: not chosen yet)
        std::vector<float> sum;  // each step's pixels, linear, times its parts, summed
    } refine;
};

/// One step of a refinement: parts [from, to) of `chunks`; chunks 1: the exact frame.
struct RefineStep {
    int from = 0, to = 1, chunks = 1;
    bool exact() const { return chunks <= 1; }
};

class Panes {
public:
    Panes() : panes_(1) {}
    ~Panes();  // the surfaces' GL objects: the context must still be current (or clear() first)

    /// The panes shown from now on, side by side in equal columns (none: one plain pane).
    void set(std::vector<Pane> panes);
    /// What a pane's own thread (a cpu frame, a path-traced pass) calls when it has something to
    /// show: the UI thread can sleep until then.
    void onReady(std::function<void()> wake) { wake_ = std::move(wake); }
    /// How many times set() has been called: what was probed in a pane is stale once it changes.
    std::uint64_t generation() const { return generation_; }
    std::size_t size() const { return panes_.size(); }
    Pane& operator[](std::size_t i) { return panes_.at(i); }
    const Pane& operator[](std::size_t i) const { return panes_.at(i); }
    auto begin() const { return panes_.begin(); }
    auto end() const { return panes_.end(); }

    /// The dividers between the panes, as fractions of the view's width (one fewer than panes).
    std::vector<float>& dividers() { return dividers_; }
    const std::vector<float>& dividers() const { return dividers_; }
    /// Columns [x0, x1) of a view W pixels wide that pane i fills.
    void columns(std::size_t i, int W, int& x0, int& x1) const;
    /// The pane whose columns hold view column x.
    std::size_t at(int x, int W) const;

    /// Pane p's scene: the document read with its settings (or its own file), at W × H.
    void updateScene(Pane& p, const SceneDocument& doc, int W, int H) const;
    /// The scene pane i shows, once it has drawn; the document's before.
    const Scene& scene(std::size_t i, const SceneDocument& doc) const;

    /// Draws the panes a view of W × H needs drawn again: stale ones (the document, the size or
    /// the backend changed), all with `force`. While `live` (the user drags), a pane slower than
    /// kPreviewMs / (the number of panes) whose area lights can be taken in parts draws part of
    /// their samples at full size within that budget (refinement); when it ends, the rest are added over the next frames, then the exact
    /// frame is drawn. A slow pane without such lights is drawn smaller and scaled up instead.
    /// `compatContext`: the window's context offers the fixed-function pipeline.
    /// `background`: the cpu backend draws off this thread (the UI's), its frames shown as they
    /// finish; else (scripts, --bench) each frame is drawn before draw returns.
    void draw(const SceneDocument& doc, const std::string& viewBackend, int W, int H, bool live, bool force, bool compatContext,
              bool background = false);
    /// Copies each pane's frame to its columns of a W × H view whose bottom-left corner is at
    /// window pixel (vx, y0); a pane that could not draw (its message is shown over it) is cleared.
    void blit(int vx, int y0, int W, int H) const;
    /// A pane shows a preview or a partial (refining) image: the exact frame is still to come.
    bool previewShown() const;
    /// The milliseconds the panes' last frames took, together.
    double lastMs() const;
    /// A path-traced pane is still adding samples, or a cpu pane's frame is being drawn: a frame
    /// to show is coming.
    bool refining() const;
    /// Path-traced panes stop at this many samples per pixel (a script's `samples N`); the
    /// default 4096. samplesReached: every pane that `viewBackend` or its own makes path-traced
    /// shows that many, traced from this version of the document (or failed).
    void setSampleTarget(int samples);
    /// Whether every cpu pane drawn on its own thread has shown the last frame it was given (a
    /// drag's frame included): what a script waits for before it looks at a drag.
    bool jobsShown() const;
    bool samplesReached(const SceneDocument& doc, const std::string& viewBackend) const;
    /// Every pane shows this version of the document with its backend, fully drawn: no frame
    /// or pass coming, no preview (a script's `settle`).
    bool settled(const SceneDocument& doc, const std::string& viewBackend) const;
    /// The GL objects go (while the context is current).
    /// The panes' own threads stopped (each trace and cpu job cancelled and joined: none calls
    /// onReady's wake after this) and the surfaces' GL objects gone.
    void clear() {
        for (Pane& p : panes_) {
            p.trace.reset();
            p.job.reset();
        }
        surfaces_.clear();
    }

    /// While the user drags, a pane whose last full-size frame took longer than this is drawn
    /// at 1/d of its size in each direction, d = ⌈√(ms / kPreviewMs)⌉ ≤ 4.
    static constexpr double kPreviewMs = 33.0;

private:
    // Where a backend's frames end up for blitting: its own framebuffer (GL), or a texture the
    // CPU image is uploaded to.
    struct Surface {
        std::unique_ptr<Renderer> renderer;
        Image image;
        GLuint texture = 0, fbo = 0;
        int w = 0, h = 0;        // the frame blit copies (the texture's or the renderer's framebuffer's)
        int texW = 0, texH = 0;  // the texture's own size
        bool textureShown = false;  // the texture is what blit copies (a GL backend's refining image too), not the renderer's framebuffer
        ~Surface();
    };
    Surface& surface(std::size_t pane, const std::string& backend, bool compatContext);
    static Renderer& rendererOf(Surface& s, const std::string& backend);
    static void upload(Surface& s, const Image& image);  // an image drawn on the CPU, to the surface's texture
    // A refinement step's image summed into the pane's refinement; the mean so far, encoded.
    static const Image& refined(Pane& p, const Image& image, const RefineStep& step);
    // The step a frame of pane p draws now: the drag's first parts, the next parts, or exact
    // (a drag frame's budget: kPreviewMs shared by the panes). `gl`: a GL backend's pane.
    RefineStep nextStep(Pane& p, bool live, bool gl) const;
    // Pane p's frame is on screen (or failed): its time, its size and the refinement's state.
    void frameShown(Pane& p, double ms, int divisor, const RefineStep& step) const;
    void drawTraced(std::size_t i, const SceneDocument& doc, int W, int H, bool stale, bool compatContext);
    void showFinished(std::size_t i);  // a cpu pane's finished background frame, uploaded
    int sampleTarget_ = 4096;
    std::function<void()> wake_;  // wakes the UI thread: a pane's thread has a frame or a pass to show

    std::vector<Pane> panes_;
    std::uint64_t generation_ = 0;
    std::vector<float> dividers_;
    std::map<std::pair<std::size_t, std::string>, std::unique_ptr<Surface>> surfaces_;
};

}  // namespace shadelab::view
