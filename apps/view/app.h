// shadelab-view's application: the window, the document and the frame, over parts with one job
// each — the panes and their renderers (panes.h), the mouse as scene edits (input.h), the panels
// that edit the scene (scene_panels.h), the font atlas (fonts.h), the figure and scene presets
// (presets.h), a script's lines (script.h). app.cpp: set-up, the document, the frame; panels.cpp:
// the view's panels and overlays; script.cpp: what script commands do, and the bench mode.
// docs/viewer.md ("Its parts") has the design.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <shadelab/gl_api.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <shadelab/backend.h>
#include <shadelab/export.h>
#include <shadelab/probe.h>
#include <shadelab/scene_document.h>
#include <shadelab/tour.h>

#include "fonts.h"
#include "input.h"
#include "panes.h"
#include "presets.h"
#include "scene_panels.h"
#include "script.h"
#include "text.h"
#include "viewer.h"

namespace shadelab::view {

/// The scene shown when none is given.
extern const char* const kDefaultScene;

using Clock = std::chrono::steady_clock;
using Json = SceneDocument::Json;


struct Probe {
    bool open = false;
    bool placed = false;  // the window was put beside the click (again after each click)
    int x = 0, y = 0, pane = 0;  // the pane's own pixel
    std::uint64_t panes = 0, version = 0;  // what it probed: the panes' generation, the document's version
    ProbeResult result;
    std::optional<GouraudSpecular> gouraud;  // a Gouraud pixel: its vertices' specular factors beside Phong's here
    Json json;
    std::string error;
};

struct Capture {
    std::string path;
    bool viewportOnly = true;
};

class App {
public:
    explicit App(const Options& o) : opt_(o) {}
    int run();  ///< start(), step() until the end, finish()
    /// Opens the scene and the window; an exit code (≥ 0: bad input, no display, a bench run
    /// done), or −1 to go on with step().
    int start();
    /// One turn of the event loop: events, a frame if one is needed. False once it should end
    /// (exitCode_ says how). The browser calls it once per animation frame.
    bool step();
    int finish(int code);  ///< closes the window; returns code
    int exitCode() const { return exitCode_; }

    // What the browser page and its test read (apps/view/main_web.cpp).
    std::string probeJson() const { return probe_.open ? probe_.json.dump() : std::string(); }
    std::string sceneJson() const;  ///< the document as saved, with the view's size as the image size
    Json viewRectJson() const;
    Json itemRectJson(const std::string& key) const;
    std::string status() const { return status_; }
    std::uint64_t framesDrawn() const { return framesDrawn_; }
    double lastPaneMs() const;
    /// The path-traced panes' samples per pixel: where they stop (as a script's `samples N`), and
    /// the fewest any has so far (0 without one).
    void setSampleTarget(int samples) {
        panes_.setSampleTarget(samples);
        settle_ = 4;  // a finished trace restarts at the next frame: draw it
    }
    int tracedSamples() const;
    void openFromPage(const std::string& path) {
        settle_ = 4;
        openScene(path);
    }
    /// A file dropped on the page and refused by its size (`bytes` over `limit`) before it was
    /// read: the status line says so; the scene shown stays.
    void refuseFromPage(const std::string& name, double bytes, double limit) {
        settle_ = 4;
        status_ = trf("{}: {:.0f} MB is more than the {:.0f} MB a file dropped on the page may be (it runs in at most 2 GB of "
                      "WebAssembly memory): open it with shadelab-view or shadelab instead",
                      name, bytes / 1048576.0, limit / 1048576.0);
    }
    int settle_ = 4;  // frames still to draw after the last input before sleeping until the next
    /// Opens a tour (docs/tour.md) at step `at` (0-based), or where the student left it.
    /// Throws InputError for a tour that does not read.
    void openTour(const std::string& path, std::optional<std::size_t> at = std::nullopt);
    /// The tour's state, as a script's `tour-state` writes it (the page's test reads it too).
    Json tourStateJson();
    bool touring() const { return tour_ && tour_->open; }
    /// The panel's rectangle on the window (the page's touch: two fingers over it scroll it), or
    /// null while it is folded away.
    Json panelRectJson() const;

    /// The page: the window (the canvas) follows the browser's to this size in pixels.
    void resize(int width, int height);

private:
    float panelWidth_ = 470.0f;  // the left panel, scaled with the font
    // A window too narrow for the panel beside the view (a phone): the panel folds away to a
    // button over the view, and opens over it when asked.
    bool panelFolded() const;
    float panelSpace() const { return panelFolded() ? 0.0f : panelWidth_; }  // what the panel takes from the view's width
    bool panelShown_ = false;  // folded, and opened over the view
    int lastSize_[2] = {0, 0};  // the framebuffer's size at the last frame

    // Set-up
    bool openWindow(int width, int height);
    std::string startBackend();  // without --backend: gl, or cpu where GL is drawn in software
    void wantSceneGlyphs();          // the open scene's names and the status line
    void say(const std::string& message);  // added to the status line (nothing if empty)

    // Scene
    bool openScene(const std::string& path);  // false: it did not open (the reason in the status line), or a question is pending
    void setValue(const std::string& path, const Json& value);
    void notePinned(const std::string& path);  // a pane that sets `path` itself says it keeps its own value
    void eraseValue(const std::string& path);
    void appendValue(const std::string& path, const Json& value);
    void apply(const SceneEdits& edits);  // the panels' and the mouse's edits, in order
    void apply(const ViewGesture& g);     // the mouse's edits, a grabbed light, a click's probe
    void setSplit(const std::vector<std::string>& words);
    std::vector<Pane> sweepPanes(const std::vector<std::string>& words) const;
    static std::string sweepOfN(const std::vector<std::string>& words);
    bool openFigure(std::size_t index);  // false as openScene

    // Frame
    void frame();
    void viewRect(float& x, float& y, float& w, float& h) const;
    bool interacting() const;   // a drag, a slider held, or the wheel just now
    void paneColumns(std::size_t i, int W, int& x0, int& x1) const { panes_.columns(i, W, x0, x1); }
    Image readPixels(int x, int y, int w, int h);
    void clickAt(int x, int y);
    void probeAt(std::size_t pane, int x, int y);  // the probe of pane's pixel (x, y)
    void refreshProbe();  // a probe of panes or a document since changed: probed again, or closed
    std::size_t paneAt(int x) const;
    std::pair<int, int> saveSize() const;
    bool project(Vec3 p, ImVec2& out, std::size_t pane) const;
    /// The scene pane i shows (its settings or its own file applied), once it has drawn; the
    /// document's before.
    const Scene& paneScene(std::size_t i) const;

    // Panels
    void panelMain();
    void panelFile();
    void panelProbe();
    void panelPlots();
    void plots();
    void panelHelp();
    void panelFigure();
    void overlays();
    float paneFloor(std::size_t pane);  // the lowest point of its objects (a spotlight's cone ends there)
    std::map<std::size_t, std::pair<std::pair<std::uint64_t, std::uint64_t>, float>> floors_;  // by pane: (generation, scene version), y
    void modals();

    // The tour (tour.cpp)
    struct TourRun {
        tour::Tour tour;
        std::size_t step = 0;
        bool open = true;
        Clock::time_point since;
        bool taskDone = false, answered = false, hintShown = false;
        std::string why;            // the probe's why line once the question was answered
        std::set<std::string> done; // the steps whose task is done (kept with the step)
        std::map<std::string, Json> fixed;  // the probes of the conditions' fixed pixels
        std::uint64_t fixedVersion[2] = {0, 0};  // of this document version and panes' generation
    };
    std::optional<TourRun> tour_;
    bool discardChanges_ = false;  // openScene does not ask first (a tour's step)
    bool tourDocument_ = false;    // the document is a tour step's own, as it opened it (its edits the student's trying)
    float tourBottom_ = 0.0f;      // where the tour's panel ends: a probe opened on a tour goes under it
    void tourGo(std::size_t step);
    void startTour();  // the Tour button: the tour opened (or shown again), after asking about unsaved changes
    std::string tourErrors_;  // what went wrong opening the step (its scene, an override, its split), with the step's place
    void tourCheck();
    bool tourHolds(const tour::Condition& c);
    bool tourHolds(const std::vector<tour::Condition>& all);
    const Json& tourProbe(std::size_t pane, const std::array<float, 2>& at);
    void tourShowMe(const tour::ShowMe& m);
    std::string tourSaved() const;
    void tourSave() const;
    void panelTour();
    void tourProgress();
    void tourControl(const tour::Control& c);

    // Script and bench
    bool scriptStep();
    int bench();
    void benchEdit(int frame);  // --edit: frame's change of the scene
    void fail(const std::string& message) { status_ = message; }

    Options opt_;
    GLFWwindow* window_ = nullptr;
    bool windowOpen_ = false;
    std::uint64_t framesDrawn_ = 0;
    // Widgets whose place the page's test reads (noteItem after the widget).
    std::map<std::string, std::array<float, 4>> itemRects_;
    void noteItem(const std::string& key);
    bool compatContext_ = false;
    SceneDocument doc_;
    bool titleModified_ = false;  ///< the window's title ends in " *" (unsaved changes)
    std::string originalCamera_;
    Panes panes_;
    std::string backend_ = "gl";
    Probe probe_;
    bool showMarkers_ = true, showHelp_ = false, showPlots_ = true;
    bool showSamples_ = false;  // the probe's table: an area light's samples a row each
    std::string status_;
    std::string pathField_;
    std::vector<std::string> splitWords_;  // the split view's words ("flat", "gouraud", …); empty: none, or a figure's panels
    std::string splitLabel() const;       // what the Split view box shows, in the UI's language
    std::string paneLabel(const Pane& p) const;
    std::string overlayLabel(const Pane& p) const;  // the label drawn over the pane's corner
    int selectedLight_ = 0, selectedObject_ = 0;
    double frameMs_ = 0.0;
    Clock::time_point lastFrame_ = Clock::now();
    ViewInput input_;  // the mouse in the view
    // Script
    Script script_;
    int exitCode_ = -1;
    std::vector<Capture> captures_;
    bool forceDraw_ = false;
    bool dragging_ = false;  // --bench, a script's `drag on`: frames drawn as while the user drags
    bool scriptBackground_ = false;  // a script's `background on`: cpu frames off the UI thread, as interactively
    // Questions asked before discarding changes
    enum class Pending { None, Quit, Open, Tour, TourStep } pending_ = Pending::None;
    std::size_t pendingStep_ = 0;  // Pending::TourStep: the step to open once asked
    std::string pendingPath_;
    Presets presets_;  // the demo scenes, and one figure per number of the gallery
    std::optional<std::size_t> figure_;  // the figure open, if any (its caption is shown)
    // A figure without a scene: its image from the gallery, shown over the view until closed.
    struct Drawing {
        std::size_t figure = 0;
        Language language = Language::English;  // drawn again when the UI's language changes
        Image image;
        GLuint texture = 0;
    };
    std::optional<Drawing> drawing_;
    void showDrawing(std::size_t figure);
    void closeDrawing();
    void panelDrawing();
    // "GL code" (code.cpp): the view's program as `shadelab export` writes it.
    struct CodeView {
        bool open = false, glsl = false;
        std::string key, shown, problem;  // what it was made from; the program without its meshes' numbers; why not
        Clock::time_point made{};
    } code_;
    void panelCode();
    void codeWindow();
    void codeUpdate(bool now);
    void codeSave();
    void codeCopy();
    std::string codeWhole();
    ExportOptions codeOptions(bool meshes) const;
    std::size_t codePane() const;

public:
    /// The GL code window's program for the view as it is (the page's test reads it): the whole
    /// C source, or what the kind cannot draw.
    std::string glCode(bool glsl) {
        code_.glsl = glsl;
        const std::string text = codeWhole();
        return text.empty() ? code_.problem : text;
    }

private:
    std::string codeFileName() const;
    // The font atlas, and a note over the view where Korean cannot be drawn.
    FontAtlas fonts_;
    std::string fontNote_;
    std::uint64_t glyphsVersion_ = ~std::uint64_t{0};
    std::string glyphsStatus_;
};

}  // namespace shadelab::view
