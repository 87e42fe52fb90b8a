// shadelab-view's application: the window, its panes and panels (app.cpp: set-up, drawing,
// input, the frame; panels.cpp: the ImGui panels and overlays; script.cpp: scripted and bench
// modes). docs/viewer.md has the design.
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
#include <shadelab/probe.h>
#include <shadelab/scene_document.h>

#include "text.h"
#include "viewer.h"

namespace shadelab::view {

/// The scene shown when none is given.
extern const char* const kDefaultScene;

using Clock = std::chrono::steady_clock;
using Json = SceneDocument::Json;

inline Json vec3Json(Vec3 v) { return Json::array({v.x, v.y, v.z}); }
inline Json rgbJson(Rgb v) { return Json::array({v.r, v.g, v.b}); }

// One side of a split view: its settings over the document's, and what it drew.
struct Pane {
    std::string label, labelKo;  // a figure's panel: its label, and in Korean (empty: none given); a split: its word
    std::vector<SceneOverride> sets;
    std::optional<ShadingMode> shading;
    std::optional<ReflectionModel> reflection;
    std::string backend;  // empty: the view's backend
    // A gallery panel's own scene file (figure 10-46's corrugated surface beside the smooth
    // one): the pane shows it as the gallery renders it; edits go to the main document.
    std::shared_ptr<const SceneDocument> own;
    ShapeCache cache;
    Scene scene;
    std::string error;
    double ms = 0.0;
    double fullMs = 0.0;  // the last full-size frame's time (decides the preview's size)
    int divisor = 1;      // on screen: drawn at 1/divisor of the pane's size (a preview while dragging)
    // What is on screen: drawn from this version of the document at this size with this backend.
    std::uint64_t version = 0, sceneVersion = 0;
    int w = 0, h = 0;
    std::string drawnBackend;
};

// Where a backend's frames end up for blitting: its own framebuffer (GL), or a texture the CPU
// image is uploaded to.
struct Surface {
    std::unique_ptr<Renderer> renderer;
    Image image;
    GLuint texture = 0, fbo = 0;
    int w = 0, h = 0;
    ~Surface() {
        if (fbo) glDeleteFramebuffers(1, &fbo);
        if (texture) glDeleteTextures(1, &texture);
    }
};

struct Probe {
    bool open = false;
    bool placed = false;  // the window was put beside the click (again after each click)
    int x = 0, y = 0, pane = 0;
    ProbeResult result;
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
    void openFromPage(const std::string& path) {
        settle_ = 4;
        openScene(path);
    }
    int settle_ = 4;  // frames still to draw after the last input before sleeping until the next

private:
    float panelWidth_ = 470.0f;  // the left panel, scaled with the font

    // Set-up
    bool openWindow(int width, int height);
    void loadFonts();
    void buildFonts();               // the atlas from glyphs_, the GL font texture made again
    void wantGlyphs(std::string_view text);  // the atlas is built again before the next frame if text brings new characters
    void wantSceneGlyphs();          // the open scene's names and the status line
    void checkDrawnGlyphs();         // after a frame: a character drawn without a glyph
    void loadPresets();

    // Scene
    void openScene(const std::string& path);
    void setValue(const std::string& path, const Json& value);
    void eraseValue(const std::string& path);
    void appendValue(const std::string& path, const Json& value);
    void setSplit(const std::vector<std::string>& words);
    void openFigure(std::size_t index);

    // Frame
    void frame();
    void viewRect(float& x, float& y, float& w, float& h) const;
    void drawPanes(bool force);
    bool interacting() const;   // a drag, a slider held, or the wheel just now
    bool previewShown() const;  // a pane shows a preview: the full frame is still to come
    void updateScene(Pane& p, int W, int H);
    void paneColumns(std::size_t i, int W, int& x0, int& x1) const;
    Surface& surface(std::size_t pane, const std::string& backend);
    void blit(std::size_t pane, int x0, int x1);
    Image readPixels(int x, int y, int w, int h);
    void handleViewInput();
    void clickAt(int x, int y);
    std::size_t paneAt(int x) const;
    std::pair<int, int> saveSize() const;
    bool project(Vec3 p, ImVec2& out, std::size_t pane) const;
    /// The scene pane i shows (its settings or its own file applied), once it has drawn; the
    /// document's before.
    const Scene& paneScene(std::size_t i) const;

    // Panels
    void panelMain();
    void panelFile();
    void panelRender();
    void panelLights();
    void panelObjects();
    void panelProbe();
    void panelPlots();
    void plots();
    void panelHelp();
    void panelFigure();
    void overlays();
    void modals();

    // Script and bench
    bool scriptStep();
    int bench();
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
    std::vector<Pane> panes_ = std::vector<Pane>(1);
    std::vector<float> dividers_;
    std::string backend_ = "gl";
    std::map<std::pair<std::size_t, std::string>, std::unique_ptr<Surface>> surfaces_;
    Probe probe_;
    bool showMarkers_ = true, showHelp_ = false, showPlots_ = true;
    std::string status_;
    std::string pathField_;
    std::vector<std::string> splitWords_;  // the split view's words ("flat", "gouraud", …); empty: none, or a figure's panels
    std::string splitLabel() const;       // what the Split view box shows, in the UI's language
    std::string paneLabel(const Pane& p) const;
    int selectedLight_ = 0, selectedObject_ = 0;
    double frameMs_ = 0.0;
    Clock::time_point lastFrame_ = Clock::now();
    // Mouse interaction in the view.
    enum class Drag { None, Orbit, Pan, Light, Divider } drag_ = Drag::None;
    int dragIndex_ = -1;
    ImVec2 pressAt_{0, 0};
    bool pressMoved_ = false;
    // Script
    std::vector<std::string> script_;
    std::size_t scriptLine_ = 0;
    int waitFrames_ = 0;
    Clock::time_point waitForSince_{};
    int exitCode_ = -1;
    std::vector<Capture> captures_;
    bool forceDraw_ = false;
    bool fontNearest_ = false;
    bool benchPreview_ = false;  // --bench: time the previews a drag draws
    Clock::time_point lastWheel_{};
    // Questions asked before discarding changes
    enum class Pending { None, Quit, Open } pending_ = Pending::None;
    std::string pendingPath_;
    // Presets: one per figure number of the gallery's manifest (figures that share an image
    // are opened one number at a time, each with the panels tagged with its number).
    struct Figure {
        std::string number, numbers;
        // This number's title and caption (a grouped figure's own, else the group's), and what
        // to look for in it (the gallery's "눈여겨볼 점"), in English and Korean (empty: none given).
        std::string title, titleKo, captionEn, captionKo, explainEn, explainKo;
        std::string scene;  // empty: a drawing or plots only, shown as the gallery draws it
        struct Panel {
            std::string label, labelKo, scene;  // scene: the panel's own file, empty for the figure's
            std::vector<std::string> sets;
            const std::string& shownLabel() const { return korean() && !labelKo.empty() ? labelKo : label; }
        };
        std::vector<Panel> panels;
        // In the UI's language (English where the manifest has no Korean).
        const std::string& shownTitle() const { return korean() && !titleKo.empty() ? titleKo : title; }
        const std::string& shownCaption() const { return korean() && !captionKo.empty() ? captionKo : captionEn; }
        const std::string& shownExplain() const { return korean() && !explainKo.empty() ? explainKo : explainEn; }
        /// The caption as shown under the title: none where it only repeats the title.
        std::string captionBeyondTitle() const { return shownCaption() == shownTitle() ? std::string() : shownCaption(); }
    };
    std::vector<Figure> figures_;
    std::optional<std::size_t> figure_;  // the figure open, if any (its caption is shown)
    std::optional<std::size_t> findFigure(const std::string& number) const;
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
    std::vector<std::string> demoScenes_;
    std::string fontNote_;
    // The font atlas: the characters it must hold, built again when a scene or figure brings new
    // ones (before the frame); the fonts' files read once; the characters no font has, said once.
    Glyphs glyphs_;
    bool fontsStale_ = true;
    bool fontTexture_ = false;  // the GL backend has made its font texture (at the first frame)
    ImVector<ImWchar> fontRanges_;
    std::vector<unsigned char> latinFont_, cjkFont_;
    std::set<std::uint32_t> missingGlyphs_;
    bool fallbackSaid_ = false;
    std::uint64_t glyphsVersion_ = ~std::uint64_t{0};
    std::string glyphsStatus_;
};

}  // namespace shadelab::view
