#include "viewer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <imgui_internal.h>  // ImTextCharFromUtf8

#include <glm/gtc/matrix_transform.hpp>

#include <fmt/format.h>

#include <shadelab/backend.h>
#include <shadelab/error.h>
#include <shadelab/material.h>
#include <shadelab/microfacet.h>
#include <shadelab/names.h>
#include <shadelab/png.h>
#include <shadelab/probe.h>
#include <shadelab/probe_json.h>
#include <shadelab/scene_document.h>

#include "text.h"

namespace shadelab::view {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using Json = SceneDocument::Json;


// The scene shown when none is given: the chapter's three shading methods on one sphere each.
constexpr const char* kDefaultScene = R"({
  "image": {"width": 1280, "height": 720, "background": [0.08, 0.08, 0.1]},
  "camera": {"eye": [0, 0.6, 7], "target": [0, 0, 0], "fov_y": 35},
  "render": {"shading": "phong", "reflection": "phong"},
  "ambient": [0.15, 0.15, 0.15],
  "materials": {
    "blue": {"ka": [0.1, 0.15, 0.35], "kd": [0.2, 0.35, 0.8], "ks": [0.8, 0.8, 0.8], "shininess": 40}
  },
  "lights": [{"type": "point", "position": [3, 4, 5], "id": [1, 1, 1], "is": [1, 1, 1]}],
  "objects": [
    {"shape": "sphere", "segments": 16, "rings": 8, "material": "blue", "transform": {"translate": [-2.3, 0, 0]}},
    {"shape": "sphere", "segments": 16, "rings": 8, "material": "blue"},
    {"shape": "sphere", "segments": 16, "rings": 8, "material": "blue", "transform": {"translate": [2.3, 0, 0]}}
  ]
}
)";

Json vec3Json(Vec3 v) { return Json::array({v.x, v.y, v.z}); }
Json rgbJson(Rgb v) { return Json::array({v.r, v.g, v.b}); }

// One side of a split view: its settings over the document's, and what it drew.
struct Pane {
    std::string label;
    std::vector<SceneOverride> sets;
    std::optional<ShadingMode> shading;
    std::optional<ReflectionModel> reflection;
    std::string backend;  // empty: the view's backend
    ShapeCache cache;
    Scene scene;
    std::string error;
    double ms = 0.0;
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
    int run();
    int settle_ = 4;  // frames still to draw after the last input before sleeping until the next

private:
    float panelWidth_ = 470.0f;  // the left panel, scaled with the font

    // Set-up
    bool openWindow(int width, int height);
    void loadFonts();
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
    void overlays();
    void modals();

    // Script and bench
    bool scriptStep();
    int bench();
    void fail(const std::string& message) { status_ = message; }

    Options opt_;
    GLFWwindow* window_ = nullptr;
    bool compatContext_ = false;
    SceneDocument doc_;
    std::string originalCamera_;
    std::vector<Pane> panes_ = std::vector<Pane>(1);
    std::vector<float> dividers_;
    std::string backend_ = "gl";
    std::map<std::pair<std::size_t, std::string>, std::unique_ptr<Surface>> surfaces_;
    Probe probe_;
    bool showMarkers_ = true, showHelp_ = false, showPlots_ = true;
    std::string status_;
    std::string pathField_;
    std::string splitName_ = "off";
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
    // Questions asked before discarding changes
    enum class Pending { None, Quit, Open } pending_ = Pending::None;
    std::string pendingPath_;
    // Presets
    struct Figure {
        std::string numbers, title, scene, captionEn, captionKo;
        std::vector<std::pair<std::string, std::vector<std::string>>> panels;
    };
    std::vector<Figure> figures_;
    std::optional<std::size_t> figure_;  // the figure open, if any (its caption is shown)
    std::vector<std::string> demoScenes_;
    std::string fontNote_;
};

// --- set-up ------------------------------------------------------------------------------------

bool App::openWindow(int width, int height) {
    glfwSetErrorCallback([](int, const char*) {});
    if (!glfwInit()) return false;
    // A compatibility context runs all three backends in the window; core 3.3 if none is offered.
    for (const bool compat : {true, false}) {
        glfwDefaultWindowHints();
        glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
        glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, compat ? 0 : 3);
        if (!compat) {
            glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
            glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
        }
        window_ = glfwCreateWindow(width, height, "shadelab-view", nullptr, nullptr);
        if (window_) {
            glfwMakeContextCurrent(window_);
            if (epoxy_gl_version() >= 33) {
                compatContext_ = compat;
                break;
            }
            glfwDestroyWindow(window_);
            window_ = nullptr;
        }
    }
    if (!window_) return false;
    glfwSwapInterval(0);
    glfwSetWindowUserPointer(window_, this);
    glfwSetDropCallback(window_, [](GLFWwindow* w, int count, const char** paths) {
        App* app = static_cast<App*>(glfwGetWindowUserPointer(w));
        app->settle_ = 4;
        if (count > 0) app->openScene(paths[0]);
    });
    // Any input marks the next frames as needed (ImGui's backend chains to these); idle, the
    // viewer sleeps until the next event.
    glfwSetCursorPosCallback(window_, [](GLFWwindow* w, double, double) { static_cast<App*>(glfwGetWindowUserPointer(w))->settle_ = 4; });
    glfwSetMouseButtonCallback(window_, [](GLFWwindow* w, int, int, int) { static_cast<App*>(glfwGetWindowUserPointer(w))->settle_ = 4; });
    glfwSetScrollCallback(window_, [](GLFWwindow* w, double, double) { static_cast<App*>(glfwGetWindowUserPointer(w))->settle_ = 4; });
    glfwSetKeyCallback(window_, [](GLFWwindow* w, int, int, int, int) { static_cast<App*>(glfwGetWindowUserPointer(w))->settle_ = 4; });
    glfwSetCharCallback(window_, [](GLFWwindow* w, unsigned int) { static_cast<App*>(glfwGetWindowUserPointer(w))->settle_ = 4; });
    glfwSetFramebufferSizeCallback(window_, [](GLFWwindow* w, int, int) { static_cast<App*>(glfwGetWindowUserPointer(w))->settle_ = 4; });
    glfwSetWindowFocusCallback(window_, [](GLFWwindow* w, int) { static_cast<App*>(glfwGetWindowUserPointer(w))->settle_ = 4; });
    return true;
}

void App::loadFonts() {
    ImGuiIO& io = ImGui::GetIO();
    const float size = static_cast<float>(opt_.fontSize);
    const char* latin = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
    const char* cjk = "/usr/share/fonts/opentype/noto/NotoSansCJK-Regular.ttc";
    // Latin, Greek (α σ θ), punctuation (— …), super- and subscripts (²), arrows and maths
    // (→ Σ ×), and of Korean only the glyphs the texts use (all 11,172 syllables would make a
    // large atlas).
    static ImVector<ImWchar> ranges;
    static const ImWchar symbols[] = {0x0370, 0x03FF, 0x2000, 0x206F, 0x2070, 0x209F, 0x2190, 0x21FF, 0x2200, 0x22FF, 0x25A0, 0x25FF, 0};
    ImFontGlyphRangesBuilder b;
    for (const char* t : koreanTexts()) b.AddText(t);
    b.AddRanges(io.Fonts->GetGlyphRangesDefault());
    b.AddRanges(symbols);
    b.BuildRanges(&ranges);
    if (fs::exists(latin)) io.Fonts->AddFontFromFileTTF(latin, size, nullptr, ranges.Data);
    else io.Fonts->AddFontDefault();
    if (fs::exists(cjk)) {
        ImFontConfig cfg;
        cfg.MergeMode = true;
        cfg.FontNo = 1;  // the .ttc's Korean face (Noto Sans CJK KR)
        io.Fonts->AddFontFromFileTTF(cjk, size * 1.08f, &cfg, ranges.Data);  // Noto CJK draws smaller than DejaVu at one size
    } else {
        fontNote_ = "no CJK font (fonts-noto-cjk): Korean labels fall back to ImGui's font";
        std::fprintf(stderr, "shadelab-view: %s\n", fontNote_.c_str());
    }
    io.Fonts->Build();
    // Every character of every Korean text must have a glyph: say so if one has none.
    const ImFont* font = io.Fonts->Fonts[0];
    int missingGlyphs = 0;
    for (const char* t : koreanTexts())
        for (const char* c = t; *c;) {
            unsigned int cp = 0;
            c += ImTextCharFromUtf8(&cp, c, nullptr);
            if (cp >= 0x80 && !font->FindGlyphNoFallback(static_cast<ImWchar>(cp))) ++missingGlyphs;
        }
    if (missingGlyphs > 0) {
        fontNote_ = fmt::format("{} Korean characters have no glyph in the fonts", missingGlyphs);
        std::fprintf(stderr, "shadelab-view: %s\n", fontNote_.c_str());
    }
}

void App::loadPresets() {
    if (!opt_.scenesDir.empty() && fs::is_directory(opt_.scenesDir))
        for (const auto& e : fs::directory_iterator(opt_.scenesDir))
            if (e.path().extension() == ".json") demoScenes_.push_back(e.path().string());
    std::sort(demoScenes_.begin(), demoScenes_.end());
    const std::string manifest = opt_.galleryDir + "/figures.json";
    std::ifstream in(manifest);
    if (!in) return;
    try {
        const Json m = Json::parse(in);
        for (const Json& f : m.at("figures")) {
            if (!f.contains("scene")) continue;
            Figure fig;
            for (const Json& n : f.at("numbers")) fig.numbers += (fig.numbers.empty() ? "" : ", ") + n.get<std::string>();
            fig.title = f.value("title", "");
            fig.captionEn = f.value("caption_en", "");
            fig.captionKo = f.value("caption_ko", "");
            fig.scene = opt_.galleryDir + "/" + f.at("scene").get<std::string>();
            if (f.contains("panels"))
                for (const Json& p : f["panels"]) {
                    std::vector<std::string> sets;
                    if (p.contains("set"))
                        for (const Json& s : p["set"]) sets.push_back(s.get<std::string>());
                    fig.panels.emplace_back(p.value("label", ""), sets);
                }
            figures_.push_back(std::move(fig));
        }
    } catch (const std::exception& e) {
        status_ = fmt::format("{}: {}", manifest, e.what());
    }
}

// --- scene -------------------------------------------------------------------------------------

void App::openScene(const std::string& path) {
    if (doc_.modified() && pending_ == Pending::None && script_.empty()) {
        pending_ = Pending::Open;
        pendingPath_ = path;
        return;
    }
    try {
        doc_.openFile(path);
        const Json* cam = doc_.at("camera");
        originalCamera_ = cam ? cam->dump() : "{}";
        pathField_ = path;
        figure_.reset();
        status_ = fmt::format(fmt::runtime(tr("opened {}")), path);
        probe_.open = false;
        selectedLight_ = selectedObject_ = 0;
    } catch (const std::exception& e) {
        status_ = e.what();  // the current scene stays
    }
}

void App::setValue(const std::string& path, const Json& value) {
    try {
        doc_.set(path, value);
    } catch (const std::exception& e) {
        status_ = e.what();
    }
}

void App::eraseValue(const std::string& path) {
    try {
        doc_.erase(path);
    } catch (const std::exception& e) {
        status_ = e.what();
    }
}

void App::appendValue(const std::string& path, const Json& value) {
    try {
        doc_.append(path, value);
    } catch (const std::exception& e) {
        status_ = e.what();
    }
}

// `split flat gouraud phong`: shading modes; `split phong cook-torrance`: reflection models
// (a word that is both, "phong", is a shading mode only when every word is one); `split cpu gl`:
// backends; `split off`: one pane.
void App::setSplit(const std::vector<std::string>& words) {
    std::vector<Pane> panes;
    const bool allShading = std::all_of(words.begin(), words.end(), [](const std::string& w) { return fromName<ShadingMode>(w).has_value(); });
    for (const std::string& w : words) {
        if (w == "off") break;
        Pane p;
        p.label = w;
        if (allShading) p.shading = fromName<ShadingMode>(w);
        else if (auto r = fromName<ReflectionModel>(w)) p.reflection = r;
        else if (w == "cpu" || w == "gl" || w == "gl-fixed") p.backend = w;
        else throw InputError(fmt::format("split: '{}' is not a shading mode ({}), a reflection model ({}) or a backend (cpu, gl, gl-fixed)",
                                          w, nameList<ShadingMode>(), nameList<ReflectionModel>()));
        panes.push_back(std::move(p));
    }
    if (panes.empty()) panes.resize(1);
    panes_ = std::move(panes);
    dividers_.clear();
    for (std::size_t i = 1; i < panes_.size(); ++i) dividers_.push_back(static_cast<float>(i) / static_cast<float>(panes_.size()));
    splitName_ = words.empty() ? "off" : fmt::format("{}", fmt::join(words, " | "));
    figure_.reset();
}

void App::openFigure(std::size_t index) {
    const Figure& f = figures_.at(index);
    openScene(f.scene);
    if (pending_ != Pending::None) return;
    std::vector<Pane> panes;
    for (const auto& [label, sets] : f.panels) {
        Pane p;
        p.label = label;
        for (const std::string& s : sets) p.sets.push_back(parseOverride(s));
        panes.push_back(std::move(p));
        if (panes.size() == 4) break;  // at most four side by side
    }
    if (panes.empty()) panes.resize(1);
    panes_ = std::move(panes);
    dividers_.clear();
    for (std::size_t i = 1; i < panes_.size(); ++i) dividers_.push_back(static_cast<float>(i) / static_cast<float>(panes_.size()));
    splitName_ = fmt::format("figure {}", f.numbers);
    figure_ = index;
}

// --- drawing -----------------------------------------------------------------------------------

// The 3D view: the largest rectangle that fits right of the panel, centred, for its panes side
// by side each of the scene's aspect (image.width : image.height) — so a pane shows what
// `shadelab render` renders, and the scene it saves has a pane's size.
void App::viewRect(float& x, float& y, float& w, float& h) const {
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    const float aw = std::max(1.0f, static_cast<float>(fw) - panelWidth_), ah = std::max(1.0f, static_cast<float>(fh));
    const Scene& s = doc_.scene();
    const float aspect = static_cast<float>(panes_.size()) * static_cast<float>(s.image.width) / static_cast<float>(std::max(1, s.image.height));
    if (aw / ah > aspect) {
        h = ah;
        w = std::max(1.0f, std::round(ah * aspect));
    } else {
        w = aw;
        h = std::max(1.0f, std::round(aw / aspect));
    }
    x = panelWidth_ + std::floor(0.5f * (aw - w));
    y = std::floor(0.5f * (ah - h));
}

// Columns [x0, x1) of the view that pane i fills (its own image, (x1 − x0) × the view's height).
void App::paneColumns(std::size_t i, int W, int& x0, int& x1) const {
    x0 = i == 0 ? 0 : static_cast<int>(std::lround(dividers_[i - 1] * static_cast<float>(W)));
    x1 = i + 1 == panes_.size() ? W : static_cast<int>(std::lround(dividers_[i] * static_cast<float>(W)));
}

// The pane's scene: the document read with the pane's settings, at the view's size.
void App::updateScene(Pane& p, int W, int H) {
    if (p.sceneVersion != doc_.version()) {
        doc_.readWith(p.sets, p.scene, p.cache);
        if (p.shading) {
            p.scene.render.shading = *p.shading;
            for (auto& o : p.scene.objects) o.shading.reset();
        }
        if (p.reflection) {
            p.scene.render.reflection = *p.reflection;
            for (auto& o : p.scene.objects) o.reflection.reset();
        }
        p.sceneVersion = doc_.version();
    }
    p.scene.image.width = W;
    p.scene.image.height = H;
}

Surface& App::surface(std::size_t pane, const std::string& backend) {
    auto& s = surfaces_[{pane, backend}];
    if (!s) {
        s = std::make_unique<Surface>();
        RenderOptions ro;
        ro.glCurrentContext = true;
        if (backend == "gl-fixed" && !compatContext_) throw IoError("gl-fixed needs a compatibility GL context, which this display does not offer");
        s->renderer = makeRenderer(backend, ro);
    }
    return *s;
}

void App::drawPanes(bool force) {
    float vx, vy, vw, vh;
    viewRect(vx, vy, vw, vh);
    const int W = static_cast<int>(vw), H = static_cast<int>(vh);
    for (std::size_t i = 0; i < panes_.size(); ++i) {
        Pane& p = panes_[i];
        const std::string backend = p.backend.empty() ? backend_ : p.backend;
        int x0 = 0, x1 = W;
        paneColumns(i, W, x0, x1);
        const int PW = std::max(1, x1 - x0);
        if (!force && p.version == doc_.version() && p.w == PW && p.h == H && p.drawnBackend == backend) continue;
        const auto t0 = Clock::now();
        p.error.clear();
        try {
            updateScene(p, PW, H);
            Surface& s = surface(i, backend);
            if (backend == "gl-fixed") checkFixedFunction(p.scene);
            if (backend == "cpu") {
                s.renderer->render(p.scene, s.image);
                if (!s.texture || s.w != PW || s.h != H) {
                    if (!s.texture) glGenTextures(1, &s.texture);
                    glBindTexture(GL_TEXTURE_2D, s.texture);
                    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, PW, H, 0, GL_RGB, GL_UNSIGNED_BYTE, nullptr);
                    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
                    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
                    if (!s.fbo) glGenFramebuffers(1, &s.fbo);
                    glBindFramebuffer(GL_FRAMEBUFFER, s.fbo);
                    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, s.texture, 0);
                    s.w = PW;
                    s.h = H;
                }
                glBindTexture(GL_TEXTURE_2D, s.texture);
                glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
                glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, PW, H, GL_RGB, GL_UNSIGNED_BYTE, s.image.rgb.data());
            } else {
                s.renderer->draw(p.scene);
            }
        } catch (const std::exception& e) {
            p.error = e.what();
        }
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        p.ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        p.version = doc_.version();
        p.w = PW;
        p.h = H;
        p.drawnBackend = backend;
    }
}

// Copies a pane's frame to its columns [x0, x1) of the view; a pane that could not draw (its
// message is shown over it) is cleared.
void App::blit(std::size_t pane, int x0, int x1) {
    Pane& p = panes_[pane];
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    float fx, fy, fw2, fh2;
    viewRect(fx, fy, fw2, fh2);
    const int vx = static_cast<int>(fx), H = static_cast<int>(fh2), dy0 = fh - static_cast<int>(fy) - H;
    const auto it = surfaces_.find({pane, p.drawnBackend});
    if (!p.error.empty() || it == surfaces_.end() || p.w != x1 - x0 || p.h != H) {
        glEnable(GL_SCISSOR_TEST);
        glScissor(vx + x0, dy0, x1 - x0, H);
        glClearColor(0.11f, 0.11f, 0.13f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT);
        glDisable(GL_SCISSOR_TEST);
        return;
    }
    Surface& s = *it->second;
    const bool cpu = p.drawnBackend == "cpu";
    glBindFramebuffer(GL_READ_FRAMEBUFFER, cpu ? s.fbo : s.renderer->glFramebuffer());
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    glDisable(GL_SCISSOR_TEST);
    // The CPU image's row 0 is its top: its texture is read upside down.
    if (cpu) glBlitFramebuffer(0, p.h, p.w, 0, vx + x0, dy0, vx + x1, dy0 + p.h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    else glBlitFramebuffer(0, 0, p.w, p.h, vx + x0, dy0, vx + x1, dy0 + p.h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

Image App::readPixels(int x, int y, int w, int h) {
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    glReadBuffer(GL_BACK);
    std::vector<unsigned char> rgba(static_cast<std::size_t>(w) * h * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(x, fh - y - h, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    Image img;
    img.width = w;
    img.height = h;
    img.rgb.resize(static_cast<std::size_t>(w) * h * 3);
    for (int r = 0; r < h; ++r)
        for (int c = 0; c < w; ++c)
            for (int k = 0; k < 3; ++k)
                img.rgb[(static_cast<std::size_t>(r) * w + c) * 3 + k] = rgba[(static_cast<std::size_t>(h - 1 - r) * w + c) * 4 + k];
    return img;
}

// The pane whose columns hold view column x.
std::size_t App::paneAt(int x) const {
    float vx, vy, vw, vh;
    viewRect(vx, vy, vw, vh);
    for (std::size_t i = 0; i + 1 < panes_.size(); ++i) {
        int x0 = 0, x1 = 0;
        paneColumns(i, static_cast<int>(vw), x0, x1);
        if (x < x1) return i;
    }
    return panes_.size() - 1;
}

// The size a saved scene gets: the view's, or with a split view the first pane's.
std::pair<int, int> App::saveSize() const {
    float vx, vy, vw, vh;
    viewRect(vx, vy, vw, vh);
    int x0 = 0, x1 = 0;
    paneColumns(0, static_cast<int>(vw), x0, x1);
    return {std::max(1, x1 - x0), static_cast<int>(vh)};
}

// Window position of a world point as pane `pane` shows it (its own rectangle and aspect).
bool App::project(Vec3 p, ImVec2& out, std::size_t pane) const {
    float vx, vy, vw, vh;
    viewRect(vx, vy, vw, vh);
    int x0 = 0, x1 = 0;
    paneColumns(std::min(pane, panes_.size() - 1), static_cast<int>(vw), x0, x1);
    const float pw = static_cast<float>(std::max(1, x1 - x0));
    const Camera& c = doc_.scene().camera;
    const Vec4 clip = projectionMatrix(c, pw / vh) * viewMatrix(c) * Vec4(p, 1.0f);
    if (clip.w <= 1e-6f) return false;
    const float nx = clip.x / clip.w, ny = clip.y / clip.w;
    out = ImVec2(vx + static_cast<float>(x0) + (nx * 0.5f + 0.5f) * pw, vy + (1.0f - (ny * 0.5f + 0.5f)) * vh);
    return true;
}

// A click at view pixel (x, y): the probe of the pane under it, at the pane's own pixel.
void App::clickAt(int x, int y) {
    float vx, vy, vw, vh;
    viewRect(vx, vy, vw, vh);
    const std::size_t pane = paneAt(x);
    int x0 = 0, x1 = 0;
    paneColumns(pane, static_cast<int>(vw), x0, x1);
    probe_.open = true;
    probe_.placed = false;
    probe_.x = x - x0;
    probe_.y = y;
    probe_.pane = static_cast<int>(pane);
    probe_.error.clear();
    try {
        Pane& p = panes_[pane];
        updateScene(p, std::max(1, x1 - x0), static_cast<int>(vh));
        const Scene& s = p.scene;
        probe_.result = probePixel(s, probe_.x, probe_.y);
        probe_.json = probeToJson(probe_.result);
        if (probe_.result.hit) {
            const std::size_t obj = static_cast<std::size_t>(probe_.result.object);
            if (obj < s.objects.size()) selectedObject_ = static_cast<int>(s.objects[obj].source);
        }
    } catch (const std::exception& e) {
        probe_.error = e.what();
        probe_.json = Json();
    }
}

// --- input in the view -------------------------------------------------------------------------

void App::handleViewInput() {
    ImGuiIO& io = ImGui::GetIO();
    float vx, vy, vw, vh;
    viewRect(vx, vy, vw, vh);
    const ImVec2 m = io.MousePos;
    const bool inView = m.x >= vx && m.x < vx + vw && m.y >= vy && m.y < vy + vh;
    const Scene& scene = doc_.scene();
    const Camera& cam = scene.camera;
    const Vec3 forward = glm::normalize(cam.target - cam.eye);
    const Vec3 right = glm::normalize(glm::cross(forward, cam.up));
    const Vec3 up = glm::cross(right, forward);
    const float dist = glm::length(cam.target - cam.eye);
    const float pixelSize = 2.0f * std::tan(glm::radians(cam.fovY) * 0.5f) / vh;  // at distance 1

    auto setCamera = [&](Vec3 eye, Vec3 target) {
        Json c = doc_.at("camera") ? *doc_.at("camera") : Json::object();
        c["eye"] = vec3Json(eye);
        c["target"] = vec3Json(target);
        setValue("camera", c);
    };

    if (drag_ == Drag::None && inView && !io.WantCaptureMouse) {
        if (io.MouseWheel != 0.0f) {
            const float k = std::pow(0.88f, io.MouseWheel);
            setCamera(cam.target - forward * (dist * k), cam.target);
        }
        for (int button = 0; button < 3; ++button) {
            if (!ImGui::IsMouseClicked(button)) continue;
            pressAt_ = m;
            pressMoved_ = false;
            drag_ = button == 0 ? Drag::Orbit : Drag::Pan;
            if (button == 0) {
                // A divider, or a light marker, under the mouse takes the drag.
                for (std::size_t d = 0; d < dividers_.size(); ++d)
                    if (std::abs(m.x - (vx + dividers_[d] * vw)) < 5.0f) {
                        drag_ = Drag::Divider;
                        dragIndex_ = static_cast<int>(d);
                    }
                if (showMarkers_ && drag_ == Drag::Orbit)
                    for (std::size_t i = 0; i < scene.lights.size(); ++i) {
                        Vec3 at;
                        std::visit([&](const auto& l) {
                            using T = std::decay_t<decltype(l)>;
                            if constexpr (std::is_same_v<T, DirectionalLight>) at = cam.target - glm::normalize(l.direction) * (0.5f * dist);
                            else at = l.position;
                        }, scene.lights[i]);
                        ImVec2 s;
                        if (project(at, s, paneAt(static_cast<int>(m.x - vx))) && std::hypot(s.x - m.x, s.y - m.y) < 9.0f) {
                            drag_ = Drag::Light;
                            dragIndex_ = static_cast<int>(i);
                            selectedLight_ = static_cast<int>(i);
                        }
                    }
            }
        }
    }
    if (drag_ == Drag::None) return;
    const bool down = ImGui::IsMouseDown(0) || ImGui::IsMouseDown(1) || ImGui::IsMouseDown(2);
    const ImVec2 d = io.MouseDelta;
    if (std::hypot(m.x - pressAt_.x, m.y - pressAt_.y) > 3.0f) pressMoved_ = true;
    if (pressMoved_ && (d.x != 0.0f || d.y != 0.0f)) {
        switch (drag_) {
            case Drag::Orbit: {
                const Vec3 worldUp = glm::normalize(cam.up);
                Vec3 offset = cam.eye - cam.target;
                offset = glm::rotate(Mat4(1.0f), -d.x * 0.008f, worldUp) * Vec4(offset, 0.0f);
                const Vec3 r = glm::normalize(glm::cross(worldUp, offset));
                const Vec3 pitched = glm::rotate(Mat4(1.0f), -d.y * 0.008f, r) * Vec4(offset, 0.0f);
                if (glm::length(glm::cross(glm::normalize(pitched), worldUp)) > 0.02f) offset = pitched;  // not over the pole
                setCamera(cam.target + offset, cam.target);
                break;
            }
            case Drag::Pan: {
                const Vec3 move = (-d.x * right + d.y * up) * (pixelSize * dist);
                setCamera(cam.eye + move, cam.target + move);
                break;
            }
            case Drag::Divider: {
                const std::size_t k = static_cast<std::size_t>(dragIndex_);
                const float lo = k > 0 ? dividers_[k - 1] + 0.02f : 0.02f, hi = k + 1 < dividers_.size() ? dividers_[k + 1] - 0.02f : 0.98f;
                dividers_[k] = std::clamp((m.x - vx) / vw, lo, hi);
                break;
            }
            case Drag::Light: {
                const std::size_t i = static_cast<std::size_t>(dragIndex_);
                if (i >= scene.lights.size()) break;
                const std::string base = fmt::format("lights.{}", i);
                std::visit([&](const auto& l) {
                    using T = std::decay_t<decltype(l)>;
                    if constexpr (std::is_same_v<T, DirectionalLight>) {
                        const Vec3 at = cam.target - glm::normalize(l.direction) * (0.5f * dist);
                        const Vec3 moved = at + (d.x * right - d.y * up) * (pixelSize * glm::dot(at - cam.eye, forward));
                        setValue(base + ".direction", vec3Json(glm::normalize(cam.target - moved)));
                    } else {
                        const float depth = std::max(glm::dot(l.position - cam.eye, forward), 0.01f);
                        setValue(base + ".position", vec3Json(l.position + (d.x * right - d.y * up) * (pixelSize * depth)));
                    }
                }, scene.lights[i]);
                break;
            }
            case Drag::None: break;
        }
    }
    if (!down) {
        if (!pressMoved_ && drag_ == Drag::Orbit && inView) clickAt(static_cast<int>(m.x - vx), static_cast<int>(m.y - vy));
        drag_ = Drag::None;
    }
}

// --- the frame ---------------------------------------------------------------------------------

void App::frame() {
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();

    panelMain();
    panelProbe();
    panelHelp();
    modals();
    handleViewInput();

    // Keyboard shortcuts (F1 lists them).
    ImGuiIO& io = ImGui::GetIO();
    if (!io.WantTextInput) {
        if (ImGui::IsKeyPressed(GLFW_KEY_F1)) showHelp_ = !showHelp_;
        if (ImGui::IsKeyPressed(GLFW_KEY_1)) backend_ = "gl";
        if (ImGui::IsKeyPressed(GLFW_KEY_2)) backend_ = "cpu";
        if (ImGui::IsKeyPressed(GLFW_KEY_3)) backend_ = "gl-fixed";
        if (ImGui::IsKeyPressed(GLFW_KEY_R) && !originalCamera_.empty()) setValue("camera", Json::parse(originalCamera_));
        if (ImGui::IsKeyPressed(GLFW_KEY_M)) showMarkers_ = !showMarkers_;
        if (ImGui::IsKeyPressed(GLFW_KEY_P)) showPlots_ = !showPlots_;
        if (ImGui::IsKeyPressed(GLFW_KEY_L)) setLanguage(language() == Language::English ? Language::Korean : Language::English);
        if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_S)) {
            try {
                doc_.save(doc_.name());
                status_ = fmt::format(fmt::runtime(tr("saved {}")), doc_.name());
            } catch (const std::exception& e) {
                status_ = e.what();
            }
        }
        if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_Q)) glfwSetWindowShouldClose(window_, GLFW_TRUE);
    }

    // The panes: drawn again only when something changed.
    const auto t0 = Clock::now();
    drawPanes(forceDraw_);
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, fw, fh);
    glDisable(GL_SCISSOR_TEST);
    // No clear of the view: the panes cover it and the panel the left (on llvmpipe a clear of
    // the window costs as much as drawing a simple scene); only the bars beside or above and
    // below a view of another aspect.
    {
        float bx, by, bw, bh;
        viewRect(bx, by, bw, bh);
        glEnable(GL_SCISSOR_TEST);
        glClearColor(0.11f, 0.11f, 0.13f, 1.0f);
        const int X = static_cast<int>(bx), Y = static_cast<int>(by), Wv = static_cast<int>(bw), Hv = static_cast<int>(bh);
        const int panel = static_cast<int>(panelWidth_);
        const int bars[4][4] = {{panel, 0, X - panel, fh}, {X + Wv, 0, fw - X - Wv, fh}, {X, 0, Wv, fh - Y - Hv}, {X, fh - Y, Wv, Y}};
        for (const auto& b : bars)
            if (b[2] > 0 && b[3] > 0) {
                glScissor(b[0], b[1], b[2], b[3]);
                glClear(GL_COLOR_BUFFER_BIT);
            }
        glDisable(GL_SCISSOR_TEST);
    }
    float vx, vy, vw, vh;
    viewRect(vx, vy, vw, vh);
    for (std::size_t i = 0; i < panes_.size(); ++i) {
        int x0 = 0, x1 = 0;
        paneColumns(i, static_cast<int>(vw), x0, x1);
        blit(i, x0, x1);
    }
    (void)t0;
    for (auto it = captures_.begin(); it != captures_.end();)
        if (it->viewportOnly) {  // the 3D view alone, before any overlay
            writePngAtomic(it->path, readPixels(static_cast<int>(vx), static_cast<int>(vy), static_cast<int>(vw), static_cast<int>(vh)));
            it = captures_.erase(it);
        } else {
            ++it;
        }

    overlays();
    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    for (const Capture& c : captures_) writePngAtomic(c.path, readPixels(0, 0, fw, fh));  // the whole window
    captures_.clear();
    glfwSwapBuffers(window_);
    const auto now = Clock::now();
    frameMs_ = std::chrono::duration<double, std::milli>(now - lastFrame_).count();
    lastFrame_ = now;
}

// --- panels ------------------------------------------------------------------------------------

// A label with a stable id: the text changes with the language, the id does not.
std::string L(const char* english) { return std::string(tr(english)) + "##" + english; }

// A scene-file name (phong, local, spot…) as the menus show it: the name itself, which is what
// the file says, and in Korean its Korean after it.
std::string enumLabel(std::string_view name) {
    const std::string n(name);
    if (language() == Language::English) return n;
    const char* ko = tr(n.c_str());
    return ko == n || std::strcmp(ko, n.c_str()) == 0 ? n : n + " (" + ko + ")";
}

void tooltip(const char* english) {
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", tr(english));
}

template <class E>
bool comboEnum(const char* label, E& value, const char* help) {
    bool changed = false;
    if (ImGui::BeginCombo(L(label).c_str(), enumLabel(nameOf(value)).c_str())) {
        for (const auto& [v, n] : names<E>())
            if (ImGui::Selectable(enumLabel(n).c_str(), v == value)) {
                value = v;
                changed = true;
            }
        ImGui::EndCombo();
    }
    tooltip(help);
    return changed;
}

void App::panelMain() {
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(ImVec2(panelWidth_, static_cast<float>(fh)));
    ImGui::Begin("shadelab##main", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                                                  ImGuiWindowFlags_NoTitleBar);
    ImGui::PushItemWidth(std::round(245.0f * static_cast<float>(opt_.fontSize) / 17.0f));  // room for the labels beside the fields
    ImGui::TextUnformatted(fmt::format("shadelab-view — {}{}", fs::path(doc_.name()).filename().string(), doc_.modified() ? " *" : "").c_str());
    if (!status_.empty()) {  // the last message (a scene that did not read, a save), where it is seen
        ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.78f, 0.45f, 1.0f));
        ImGui::TextWrapped("%s", status_.c_str());
        ImGui::PopStyleColor();
    }
    panelFile();
    panelRender();
    panelLights();
    panelObjects();
    panelPlots();
    ImGui::PopItemWidth();
    ImGui::End();
}

void App::panelFile() {
    if (!ImGui::CollapsingHeader(L("Scene and view").c_str(), ImGuiTreeNodeFlags_DefaultOpen)) return;
    // Language
    int lang = language() == Language::Korean ? 1 : 0;
    if (ImGui::Combo(L("Language").c_str(), &lang, "English\0한국어\0")) setLanguage(lang ? Language::Korean : Language::English);
    tooltip("The language of every label (L)");
    // Backend
    const char* backends[] = {"gl", "cpu", "gl-fixed"};
    int b = static_cast<int>(std::find(std::begin(backends), std::end(backends), backend_) - std::begin(backends));
    if (ImGui::Combo(L("Renderer").c_str(), &b, "gl (GLSL)\0cpu (the reference)\0gl-fixed (fixed-function)\0")) backend_ = backends[b];
    tooltip("gl: OpenGL 3.3 shaders; cpu: the reference renderer, shown as a texture; gl-fixed: the legacy fixed-function pipeline (1, 2, 3)");
    // Split
    const std::vector<std::pair<const char*, std::vector<std::string>>> splits = {
        {"off", {"off"}},
        {"flat | gouraud | phong", {"flat", "gouraud", "phong"}},
        {"gouraud | phong", {"gouraud", "phong"}},
        {"phong | blinn-phong", {"phong", "blinn-phong"}},
        {"phong | cook-torrance", {"phong", "cook-torrance"}},
        {"lambert | oren-nayar", {"lambert", "oren-nayar"}},
        {"cpu | gl", {"cpu", "gl"}},
    };
    if (ImGui::BeginCombo(L("Split view").c_str(), splitName_.c_str())) {
        for (const auto& [name, words] : splits)
            if (ImGui::Selectable(name, splitName_ == name)) setSplit(words);
        ImGui::EndCombo();
    }
    tooltip("The same scene in two or three settings side by side; drag the divider");
    // Figures
    if (!figures_.empty() && ImGui::BeginCombo(L("Open figure").c_str(), "")) {
        for (std::size_t i = 0; i < figures_.size(); ++i)
            if (ImGui::Selectable(fmt::format("{} — {}", figures_[i].numbers, figures_[i].title).c_str())) openFigure(i);
        ImGui::EndCombo();
    }
    tooltip("The chapter's figures from the gallery, their panels side by side");
    if (!demoScenes_.empty() && ImGui::BeginCombo(L("Open demo scene").c_str(), "")) {
        for (const std::string& s : demoScenes_)
            if (ImGui::Selectable(fs::path(s).filename().string().c_str())) openScene(s);
        ImGui::EndCombo();
    }
    // Path field
    char buf[1024];
    std::snprintf(buf, sizeof buf, "%s", pathField_.c_str());
    if (ImGui::InputText(L("File").c_str(), buf, sizeof buf)) pathField_ = buf;
    tooltip("A scene file's path; a file dropped on the window opens too");
    if (ImGui::Button(L("Open").c_str())) openScene(pathField_);
    ImGui::SameLine();
    if (ImGui::Button(L("Save").c_str())) {
        try {
            float vx, vy, vw, vh;
            viewRect(vx, vy, vw, vh);
            doc_.save(pathField_.empty() ? doc_.name() : pathField_, saveSize());
            status_ = fmt::format(fmt::runtime(tr("saved {}")), doc_.name());
        } catch (const std::exception& e) {
            status_ = e.what();
        }
    }
    tooltip("Writes the scene (with the view's size) to the path above");
    ImGui::SameLine();
    if (ImGui::Button(L("Screenshot").c_str())) {
        const std::string path = fs::path(doc_.name()).stem().string() + "-view.png";
        captures_.push_back({path, true});  // the 3D view, as `viewport` writes it
        status_ = fmt::format(fmt::runtime(tr("screenshot {}")), path);
    }
    tooltip("Writes the 3D view as a PNG (<scene>-view.png) in the current folder");
    // Camera
    if (ImGui::Button(L("Reset camera").c_str()) && !originalCamera_.empty()) setValue("camera", Json::parse(originalCamera_));
    tooltip("The camera of the file as it was opened (R)");
    ImGui::SameLine();
    if (ImGui::Button(L("Fit to scene").c_str())) {
        // The bounding sphere of every object's world-space vertices.
        Vec3 lo(1e30f), hi(-1e30f);
        for (const Object& o : doc_.scene().objects) {
            const Mat4 M = modelMatrix(o.transform);
            for (const Vec3& p : o.mesh.positions) {
                const Vec3 w = Vec3(M * Vec4(p, 1.0f));
                lo = glm::min(lo, w);
                hi = glm::max(hi, w);
            }
        }
        if (lo.x <= hi.x) {
            const Camera& c = doc_.scene().camera;
            const Vec3 centre = 0.5f * (lo + hi);
            const float radius = 0.5f * glm::length(hi - lo);
            const float distance = radius / std::sin(glm::radians(c.fovY) * 0.5f) * 1.05f;
            Json cam = doc_.at("camera") ? *doc_.at("camera") : Json::object();
            cam["target"] = vec3Json(centre);
            cam["eye"] = vec3Json(centre - glm::normalize(c.target - c.eye) * distance);
            setValue("camera", cam);
        }
    }
    ImGui::SameLine();
    ImGui::Checkbox(L("Light markers").c_str(), &showMarkers_);
    tooltip("Draw the lights in the view; drag one to move it (M)");
}

void App::panelRender() {
    if (!ImGui::CollapsingHeader(L("Render").c_str(), ImGuiTreeNodeFlags_DefaultOpen)) return;
    RenderSettings r = doc_.scene().render;
    if (comboEnum("Shading", r.shading, "flat: one colour per face; gouraud: colours at the vertices, interpolated; phong: normals interpolated, lit per pixel"))
        setValue("render.shading", std::string(nameOf(r.shading)));
    if (comboEnum("Reflection", r.reflection, "The specular model of eq. 10.7 (and Oren-Nayar's diffuse)"))
        setValue("render.reflection", std::string(nameOf(r.reflection)));
    if (r.reflection == ReflectionModel::CookTorrance) {
        if (comboEnum("Microfacet D", r.microfacet.distribution, "The distribution of microfacet normals"))
            setValue("render.microfacet.distribution", std::string(nameOf(r.microfacet.distribution)));
        if (comboEnum("Microfacet G", r.microfacet.geometry, "Shadowing and masking"))
            setValue("render.microfacet.geometry", std::string(nameOf(r.microfacet.geometry)));
    }
    if (comboEnum("Viewer", r.viewer, "local: V towards the eye at every point; infinite: one V for the whole image"))
        setValue("render.viewer", std::string(nameOf(r.viewer)));
    if (comboEnum("Flat source", r.flatSource, "centroid: the face lit at its centre (the chapter); provoking: GL's last vertex"))
        setValue("render.flat_source", std::string(nameOf(r.flatSource)));
    if (comboEnum("Encoding", r.encoding, "linear: GL's default; srgb: brighter on a projector"))
        setValue("render.encoding", std::string(nameOf(r.encoding)));
    if (ImGui::Checkbox(L("Two-sided").c_str(), &r.twoSided)) setValue("render.two_sided", r.twoSided);
    tooltip("Light back faces with the flipped normal");
    ImGui::SameLine();
    if (ImGui::Checkbox(L("Cull back faces").c_str(), &r.cullBackfaces)) setValue("render.cull_backfaces", r.cullBackfaces);
    Rgb a = doc_.scene().ambient;
    if (ImGui::ColorEdit3(L("Global ambient A").c_str(), &a[0], ImGuiColorEditFlags_Float | ImGuiColorEditFlags_HDR)) setValue("ambient", rgbJson(a));
    tooltip("GL's LIGHT_MODEL_AMBIENT: Ka·A is added at every point");
}

void App::panelLights() {
    if (!ImGui::CollapsingHeader(L("Lights").c_str(), ImGuiTreeNodeFlags_DefaultOpen)) return;
    const Scene& scene = doc_.scene();
    static int addKind = 0;
    ImGui::SetNextItemWidth(120);
    ImGui::Combo("##addkind", &addKind, "point\0directional\0spot\0area\0");
    ImGui::SameLine();
    if (ImGui::Button(L("Add light").c_str())) {
        const char* kinds[] = {"point", "directional", "spot", "area"};
        Json l = {{"type", kinds[addKind]}};
        if (addKind != 1) l["position"] = Json::array({2.0, 3.0, 4.0});
        if (addKind == 1 || addKind == 2) l["direction"] = Json::array({-0.4, -0.6, -0.7});
        if (addKind == 2) l["cutoff"] = 30;
        appendValue("lights", l);
        selectedLight_ = static_cast<int>(scene.lights.size());
    }
    for (std::size_t i = 0; i < doc_.scene().lights.size(); ++i) {
        const Light& light = doc_.scene().lights[i];
        const std::string base = fmt::format("lights.{}", i);
        ImGui::PushID(static_cast<int>(i));
        const bool open = ImGui::TreeNodeEx("light", selectedLight_ == static_cast<int>(i) ? ImGuiTreeNodeFlags_DefaultOpen : 0, "%s %zu: %s",
                                            tr("Light"), i, enumLabel(nameOf(kindOf(light))).c_str());
        if (ImGui::IsItemClicked()) selectedLight_ = static_cast<int>(i);
        if (open) {
            LightKind kind = kindOf(light);
            if (comboEnum("Type", kind, "point, directional, spot or area (distributed point lights)")) {
                Json l = *doc_.at(base);
                l["type"] = std::string(nameOf(kind));
                for (const char* k : {"position", "direction", "cutoff", "exponent", "edge_u", "edge_v", "samples", "attenuation"}) l.erase(k);
                if (kind != LightKind::Directional) l["position"] = Json::array({2.0, 3.0, 4.0});
                if (kind == LightKind::Directional || kind == LightKind::Spot) l["direction"] = Json::array({-0.4, -0.6, -0.7});
                if (kind == LightKind::Spot) l["cutoff"] = 30;
                setValue(base, l);
            }
            std::visit([&](const auto& l) {
                using T = std::decay_t<decltype(l)>;
                Vec3 v;
                if constexpr (!std::is_same_v<T, DirectionalLight>) {
                    v = l.position;
                    if (ImGui::DragFloat3(L("Position").c_str(), &v[0], 0.05f)) setValue(base + ".position", vec3Json(v));
                }
                if constexpr (std::is_same_v<T, DirectionalLight> || std::is_same_v<T, SpotLight>) {
                    v = l.direction;
                    if (ImGui::DragFloat3(L("Direction").c_str(), &v[0], 0.02f) && glm::length(v) > 0.0f) setValue(base + ".direction", vec3Json(v));
                    tooltip("The way the light travels");
                }
                if constexpr (std::is_same_v<T, SpotLight>) {
                    float cutoff = l.cutoff == 180.0f ? 90.0f : l.cutoff, exponent = l.exponent;
                    bool cone = l.cutoff != 180.0f;
                    if (ImGui::Checkbox(L("Cone").c_str(), &cone)) setValue(base + ".cutoff", cone ? 45.0f : 180.0f);
                    tooltip("Without a cone (cutoff 180) a spot light shines everywhere, f_spot = 1");
                    if (cone && ImGui::SliderFloat(L("Cutoff (degrees)").c_str(), &cutoff, 0.0f, 90.0f)) setValue(base + ".cutoff", cutoff);
                    if (ImGui::SliderFloat(L("Spot exponent").c_str(), &exponent, 0.0f, 128.0f)) setValue(base + ".exponent", exponent);
                    tooltip("f_spot = max(-L·S, 0)^exponent inside the cone");
                }
                if constexpr (std::is_same_v<T, AreaLight>) {
                    v = l.edgeU;
                    if (ImGui::DragFloat3(L("Edge u").c_str(), &v[0], 0.05f) && glm::length(v) > 0.0f) setValue(base + ".edge_u", vec3Json(v));
                    v = l.edgeV;
                    if (ImGui::DragFloat3(L("Edge v").c_str(), &v[0], 0.05f) && glm::length(v) > 0.0f) setValue(base + ".edge_v", vec3Json(v));
                    int s[2] = {l.samplesU, l.samplesV};
                    if (ImGui::SliderInt2(L("Samples").c_str(), s, 1, 16)) setValue(base + ".samples", Json::array({s[0], s[1]}));
                    tooltip("nu × nv point lights at the cells' centres, each with 1/(nu·nv) of the intensity");
                }
                // Intensities: a colour and a strength each.
                const std::pair<const char*, Rgb> colours[] = {{"ia", l.color.ia}, {"id", l.color.id}, {"is", l.color.is}};
                for (const auto& [key, value] : colours) {
                    const float k = std::max({value.r, value.g, value.b});
                    Rgb c = k > 0.0f ? value / k : Rgb(0.0f);
                    float strength = k;
                    ImGui::PushID(key);
                    const std::string label = fmt::format("I{} ({})", key + 1, tr(key[1] == 'a' ? "ambient" : key[1] == 'd' ? "diffuse" : "specular"));
                    bool changed = ImGui::ColorEdit3(label.c_str(), &c[0], ImGuiColorEditFlags_NoInputs);
                    ImGui::SameLine();
                    ImGui::SetNextItemWidth(110);
                    changed |= ImGui::DragFloat(L("intensity").c_str(), &strength, 0.01f, 0.0f, 100.0f);
                    if (changed) {
                        if (strength > 0.0f && c == Rgb(0.0f)) c = Rgb(1.0f);
                        setValue(base + "." + key, rgbJson(c * strength));
                    }
                    ImGui::PopID();
                }
                if constexpr (!std::is_same_v<T, DirectionalLight>) {
                    float att[3] = {l.attenuation.a, l.attenuation.b, l.attenuation.c};
                    if (ImGui::DragFloat3(L("Attenuation a, b, c").c_str(), att, 0.005f, 0.0f, 100.0f) && (att[0] > 0 || att[1] > 0 || att[2] > 0))
                        setValue(base + ".attenuation", Json::array({att[0], att[1], att[2]}));
                    tooltip("f_att = 1 / (a + b·D + c·D²) (eq. 10.6)");
                    const std::pair<const char*, std::array<float, 3>> presets[] = {
                        {"constant", {1, 0, 0}}, {"linear in D", {0, 1, 0}}, {"quadratic in D", {0, 0, 1}}, {"all three", {1, 0.1f, 0.01f}}};
                    for (const auto& [name, p] : presets) {
                        if (ImGui::SmallButton(tr(name))) setValue(base + ".attenuation", Json::array({p[0], p[1], p[2]}));
                        ImGui::SameLine();
                    }
                    ImGui::NewLine();
                }
            }, light);
            if (ImGui::Button(L("Remove light").c_str())) {
                eraseValue(base);
                ImGui::TreePop();
                ImGui::PopID();
                break;
            }
            ImGui::TreePop();
        }
        ImGui::PopID();
    }
}

// Each shape's keys with their defaults and ranges (docs/scene-format.md).
struct ShapeKey {
    const char* key;
    float def, lo, hi;
    bool integer;
};
std::vector<ShapeKey> shapeKeys(const std::string& shape) {
    if (shape == "sphere") return {{"radius", 1, 0.01f, 100, false}, {"segments", 64, 3, 512, true}, {"rings", 32, 2, 512, true}};
    if (shape == "icosphere") return {{"radius", 1, 0.01f, 100, false}, {"subdivisions", 3, 0, 6, true}};
    if (shape == "cube") return {{"size", 1, 0.01f, 100, false}};
    if (shape == "plane") return {{"size", 1, 0.01f, 100, false}, {"subdivisions", 1, 1, 256, true}};
    if (shape == "cylinder" || shape == "cone") return {{"radius", 0.5f, 0.01f, 100, false}, {"height", 1, 0.01f, 100, false}, {"segments", 64, 3, 512, true}};
    if (shape == "torus")
        return {{"major_radius", 1, 0.01f, 100, false}, {"minor_radius", 0.25f, 0.01f, 100, false}, {"segments", 64, 3, 512, true}, {"rings", 32, 3, 512, true}};
    if (shape == "teapot") return {{"size", 1, 0.01f, 100, false}, {"subdivisions", 8, 1, 64, true}};
    return {};
}

void App::panelObjects() {
    if (!ImGui::CollapsingHeader(L("Objects and materials").c_str(), ImGuiTreeNodeFlags_DefaultOpen)) return;
    const Json* objects = doc_.at("objects");
    if (!objects || !objects->is_array()) return;
    const Scene& scene = doc_.scene();
    for (std::size_t i = 0; i < objects->size(); ++i) {
        const Json& oj = (*objects)[i];
        const auto it = std::find_if(scene.objects.begin(), scene.objects.end(), [&](const Object& o) { return o.source == i; });
        if (it == scene.objects.end()) continue;
        const Object& o = *it;
        const std::string base = fmt::format("objects.{}", i);
        ImGui::PushID(static_cast<int>(i));
        if (selectedObject_ == static_cast<int>(i)) ImGui::SetNextItemOpen(true, ImGuiCond_Appearing);
        const bool open = ImGui::TreeNodeEx("object", 0, "%s %zu: %s (%s)", tr("Object"), i, o.shape.c_str(),
                                            o.materialName.empty() ? tr("GL default material") : o.materialName.c_str());
        if (ImGui::IsItemClicked()) selectedObject_ = static_cast<int>(i);
        if (open) {
            // The shape and its parameters: a change tessellates this object alone.
            if (o.shape != "mesh" && ImGui::BeginCombo(L("Shape").c_str(), o.shape.c_str())) {
                for (const char* name : {"sphere", "icosphere", "cube", "plane", "cylinder", "cone", "torus", "teapot"})
                    if (ImGui::Selectable(name, o.shape == name) && o.shape != name) {
                        Json changed = oj;
                        for (const ShapeKey& k : shapeKeys(o.shape)) changed.erase(k.key);
                        changed["shape"] = name;
                        setValue(base, changed);
                    }
                ImGui::EndCombo();
            }
            for (const ShapeKey& k : shapeKeys(o.shape)) {
                const float cur = oj.contains(k.key) && oj[k.key].is_number() ? oj[k.key].get<float>() : k.def;
                if (k.integer) {
                    int v = static_cast<int>(cur);
                    if (ImGui::SliderInt(L(k.key).c_str(), &v, static_cast<int>(k.lo), static_cast<int>(k.hi))) setValue(base + "." + k.key, v);
                } else {
                    float v = cur;
                    if (ImGui::DragFloat(L(k.key).c_str(), &v, 0.01f, k.lo, k.hi)) setValue(base + "." + k.key, v);
                }
            }
            Transform t = o.transform;
            if (ImGui::DragFloat3(L("Translate").c_str(), &t.translate[0], 0.02f)) setValue(base + ".transform.translate", vec3Json(t.translate));
            if (ImGui::DragFloat3(L("Rotate (degrees)").c_str(), &t.rotate[0], 0.5f)) setValue(base + ".transform.rotate", vec3Json(t.rotate));
            if (ImGui::DragFloat3(L("Scale").c_str(), &t.scale[0], 0.01f) && t.scale.x != 0 && t.scale.y != 0 && t.scale.z != 0)
                setValue(base + ".transform.scale", vec3Json(t.scale));
            // Per-object overrides of the render settings.
            const char* def = tr("(scene's)");
            if (ImGui::BeginCombo(L("Object shading").c_str(), o.shading ? enumLabel(nameOf(*o.shading)).c_str() : def)) {
                if (ImGui::Selectable(def, !o.shading) && oj.contains("shading")) eraseValue(base + ".shading");
                for (const auto& [v, n] : names<ShadingMode>())
                    if (ImGui::Selectable(enumLabel(n).c_str(), o.shading == v)) setValue(base + ".shading", std::string(n));
                ImGui::EndCombo();
            }
            if (ImGui::BeginCombo(L("Object reflection").c_str(), o.reflection ? enumLabel(nameOf(*o.reflection)).c_str() : def)) {
                if (ImGui::Selectable(def, !o.reflection) && oj.contains("reflection")) eraseValue(base + ".reflection");
                for (const auto& [v, n] : names<ReflectionModel>())
                    if (ImGui::Selectable(enumLabel(n).c_str(), o.reflection == v)) setValue(base + ".reflection", std::string(n));
                ImGui::EndCombo();
            }
            // The material: a preset, or coefficients. A scene material is edited where it is
            // defined (every object that names it changes); a preset becomes {"base": preset, …}.
            if (ImGui::BeginCombo(L("Material preset").c_str(), o.materialName.c_str())) {
                for (const auto& p : materialPresets())
                    if (ImGui::Selectable(std::string(p.name).c_str(), o.materialName == p.name)) setValue(base + ".material", std::string(p.name));
                if (const Json* mats = doc_.at("materials"); mats && mats->is_object())
                    for (auto m = mats->begin(); m != mats->end(); ++m)
                        if (ImGui::Selectable(m.key().c_str(), o.materialName == m.key())) setValue(base + ".material", m.key());
                ImGui::EndCombo();
            }
            tooltip("The 24 classic OpenGL materials, the 6 metals and the scene's own");
            std::string where;  // the key path the coefficients are written to
            const Json* mj = oj.contains("material") ? &oj["material"] : nullptr;
            if (mj && mj->is_string() && doc_.at("materials." + mj->get<std::string>())) where = "materials." + mj->get<std::string>();
            else where = base + ".material";
            auto setCoefficient = [&](const char* key, const Json& value) {
                if (mj && mj->is_string() && where == base + ".material") {  // a preset: start from it
                    setValue(where, Json{{"base", mj->get<std::string>()}, {key, value}});
                } else if (!mj && where == base + ".material") {
                    setValue(where, Json{{key, value}});
                } else {
                    setValue(where + "." + key, value);
                }
            };
            Material m = o.material;
            const std::pair<const char*, Rgb*> coefficients[] = {{"ka", &m.ka}, {"kd", &m.kd}, {"ks", &m.ks}, {"ke", &m.ke}};
            for (const auto& [key, value] : coefficients) {
                const std::string label = fmt::format("K{}##{}", key + 1, key);
                if (ImGui::ColorEdit3(label.c_str(), &(*value)[0], ImGuiColorEditFlags_Float)) setCoefficient(key, rgbJson(*value));
                ImGui::SameLine();
                ImGui::TextDisabled("%s", tr(key[1] == 'a' ? "ambient" : key[1] == 'd' ? "diffuse" : key[1] == 's' ? "specular" : "emission"));
            }
            if (ImGui::SliderFloat(L("Shininess n").c_str(), &m.shininess, 0.0f, 256.0f, "%.1f", ImGuiSliderFlags_Logarithmic))
                setCoefficient("shininess", m.shininess);
            tooltip("The exponent of (R·V)^n or (N·H)^n");
            if (ImGui::SliderFloat(L("Roughness").c_str(), &m.roughness, 0.0f, 1.0f)) setCoefficient("roughness", m.roughness);
            tooltip("Cook-Torrance: α = roughness²; Oren-Nayar: σ in radians");
            ImGui::TreePop();
        }
        ImGui::PopID();
    }
}

void App::panelProbe() {
    if (!probe_.open) return;
    float vx, vy, vw, vh;
    viewRect(vx, vy, vw, vh);
    // Placed after each click (it can be moved): in the largest free band around a letterboxed
    // view if there is room, else beside the click on the other half of the view, window-tall.
    if (!probe_.placed) {
        int fw = 0, fh = 0;
        glfwGetFramebufferSize(window_, &fw, &fh);
        const float W = static_cast<float>(fw), H = static_cast<float>(fh), areaW = W - panelWidth_;
        struct Band {
            float x, y, w, h;
        };
        const Band bands[] = {{panelWidth_, 0, areaW, vy}, {panelWidth_, vy + vh, areaW, H - vy - vh},
                              {panelWidth_, 0, vx - panelWidth_, H}, {vx + vw, 0, W - vx - vw, H}};
        const Band* best = nullptr;
        for (const Band& b : bands)
            if (b.w >= 380 && b.h >= 150 && (!best || b.w * b.h > best->w * best->h)) best = &b;
        ImVec2 pos, size;
        if (best) {
            size = ImVec2(std::min(620.0f, best->w - 20), best->h - 20);
            pos = ImVec2(best->x + 0.5f * (best->w - size.x), best->y + 10);
        } else {
            int x0 = 0, x1 = 0;
            paneColumns(static_cast<std::size_t>(probe_.pane), static_cast<int>(vw), x0, x1);
            const float clickX = vx + static_cast<float>(x0 + probe_.x);
            const bool right = clickX < panelWidth_ + 0.5f * areaW;
            size = ImVec2(std::min(560.0f, areaW * 0.5f - 10.0f), H - 20.0f);
            pos = ImVec2(right ? W - size.x - 10.0f : panelWidth_ + 10.0f, 10.0f);
        }
        ImGui::SetNextWindowPos(pos, ImGuiCond_Always);
        ImGui::SetNextWindowSize(size, ImGuiCond_Always);
        probe_.placed = true;
    }
    ImGui::SetNextWindowBgAlpha(0.85f);
    if (!ImGui::Begin(L("Probe: the equation at this pixel").c_str(), &probe_.open)) {
        ImGui::End();
        return;
    }
    const ProbeResult& r = probe_.result;
    if (!probe_.error.empty()) {
        ImGui::TextWrapped("%s", probe_.error.c_str());
        ImGui::End();
        return;
    }
    ImGui::Text("%s (%d, %d)%s", tr("pixel"), r.x, r.y, panes_.size() > 1 ? fmt::format(" — {}", panes_[static_cast<std::size_t>(probe_.pane)].label).c_str() : "");
    if (!r.hit) {
        ImGui::TextUnformatted(tr("no surface: the background"));
    } else {
        ImGui::Text("%s %d: %s, %s %s, %s %u", tr("object"), r.object, r.shape.c_str(), tr("material"),
                    r.material.empty() ? tr("GL default material") : r.material.c_str(), tr("face"), r.face);
        ImGui::Text("%s %s, %s %s", tr("shading"), enumLabel(nameOf(r.shading)).c_str(), tr("reflection"),
                    enumLabel(nameOf(r.reflection.model)).c_str());
        ImGui::TextWrapped("%s", tr(r.shading == ShadingMode::Phong ? "Phong: the normal interpolated and renormalized, lit at this pixel"
                                    : r.shading == ShadingMode::Gouraud ? "Gouraud: lit at the three vertices, the colours interpolated"
                                                                        : "flat: one colour for the face"));
        ImGui::TextUnformatted("I = Ke + Ka·A + Σ f_att·f_spot·(Ka·Ia + Kd·Id·max(N·L,0) + S)   (10.7)");
        for (std::size_t e = 0; e < r.evaluations.size(); ++e) {
            const Evaluation& ev = r.evaluations[e];
            if (r.evaluations.size() > 1) ImGui::Text("%s %zu (%s %.3f)", tr("vertex"), e, tr("weight"), r.weights[static_cast<int>(e)]);
            ImGui::Text("P (%.3f %.3f %.3f)  N (%.3f %.3f %.3f)", ev.at.P.x, ev.at.P.y, ev.at.P.z, ev.at.N.x, ev.at.N.y, ev.at.N.z);
            ImGui::Text("Ke (%.4f %.4f %.4f)   Ka·A (%.4f %.4f %.4f)", ev.emission.r, ev.emission.g, ev.emission.b, ev.globalAmbient.r,
                        ev.globalAmbient.g, ev.globalAmbient.b);
            if (ImGui::BeginTable(fmt::format("terms{}", e).c_str(), 6, ImGuiTableFlags_Borders | ImGuiTableFlags_SizingFixedFit)) {
                for (const char* h : {"light", "N·L", "f_att", "f_spot", "diffuse", "specular"}) ImGui::TableSetupColumn(tr(h));
                ImGui::TableHeadersRow();
                for (const LightTerms& t : ev.lights) {
                    ImGui::TableNextRow();
                    ImGui::TableNextColumn();
                    ImGui::Text("%d%s", t.index, t.NoL <= 0.0f ? tr(" (faces away)") : "");
                    ImGui::TableNextColumn();
                    ImGui::Text("%.4f", t.NoL);
                    ImGui::TableNextColumn();
                    ImGui::Text("%.4f", t.inc.fAtt);
                    ImGui::TableNextColumn();
                    ImGui::Text("%.4f", t.inc.fSpot);
                    ImGui::TableNextColumn();
                    ImGui::Text("%.3f %.3f %.3f", t.diffuse.r, t.diffuse.g, t.diffuse.b);
                    ImGui::TableNextColumn();
                    ImGui::Text("%.3f %.3f %.3f", t.specular.r, t.specular.g, t.specular.b);
                }
                ImGui::EndTable();
            }
            ImGui::Text("%s (%.4f %.4f %.4f)", tr("sum"), ev.sum.r, ev.sum.g, ev.sum.b);
        }
        ImGui::Text("%s (%.4f %.4f %.4f) → %s (%.4f %.4f %.4f)", tr("colour"), r.color.r, r.color.g, r.color.b, tr("clamped"), r.clamped.r,
                    r.clamped.g, r.clamped.b);
    }
    ImGui::Text("%s (%u, %u, %u)", tr("8-bit"), r.rgb8[0], r.rgb8[1], r.rgb8[2]);
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
    ImGui::TextWrapped("%s", tr("as the cpu reference computes it; arrows in the view: N white, L yellow, V cyan, R magenta, H green"));
    ImGui::PopStyleColor();
    if (ImGui::CollapsingHeader(L("Specular lobe and attenuation").c_str(), ImGuiTreeNodeFlags_DefaultOpen)) plots();
    ImGui::End();
}

void App::panelPlots() {
    // A section of the left panel (P opens and closes it), and of the probe's window.
    ImGui::SetNextItemOpen(showPlots_);
    showPlots_ = ImGui::CollapsingHeader(L("Specular lobe and attenuation").c_str());
    if (showPlots_) plots();
}

// The specular lobe of the selected object's material and the attenuation of the selected light.
void App::plots() {
    const Scene& scene = doc_.scene();
    const auto it = std::find_if(scene.objects.begin(), scene.objects.end(),
                                 [&](const Object& o) { return o.source == static_cast<std::size_t>(std::max(selectedObject_, 0)); });
    if (it != scene.objects.end()) {
        const Material& m = it->material;
        const ReflectionModel model = it->reflection.value_or(scene.render.reflection);
        const Microfacet mf = it->microfacet.value_or(scene.render.microfacet);
        // The specular factor against the angle from the mirror direction (phong: R·V) or
        // from the normal (blinn-phong: N·H; cook-torrance: D), 0 … 90 degrees.
        float values[91];
        for (int a = 0; a <= 90; ++a) {
            const float c = std::cos(glm::radians(static_cast<float>(a)));
            switch (model) {
                case ReflectionModel::Phong: values[a] = specularPhong(1.0f, c, m.shininess); break;
                case ReflectionModel::BlinnPhong: values[a] = specularBlinnPhong(1.0f, c, m.shininess); break;
                case ReflectionModel::CookTorrance: values[a] = microfacetD(c, alphaFromRoughness(m.roughness), mf.distribution); break;
                case ReflectionModel::Lambert:
                case ReflectionModel::OrenNayar: values[a] = c; break;
            }
        }
        const char* what = model == ReflectionModel::Phong ? "(R·V)^n against the angle between R and V"
                           : model == ReflectionModel::BlinnPhong ? "(N·H)^n against the angle between N and H"
                           : model == ReflectionModel::CookTorrance ? "D against the angle between N and H"
                                                                    : "cos θ: no specular lobe";
        ImGui::TextWrapped("%s", fmt::format("{} {}: {}", tr("object"), selectedObject_, tr(what)).c_str());
        ImGui::PlotLines("##lobe", values, 91, 0, "0° … 90°", 0.0f, FLT_MAX, ImVec2(ImGui::GetContentRegionAvail().x, 70));
    }
    if (selectedLight_ >= 0 && static_cast<std::size_t>(selectedLight_) < scene.lights.size()) {
        const Light& l = scene.lights[static_cast<std::size_t>(selectedLight_)];
        Attenuation att;
        bool attenuated = true;
        std::visit([&](const auto& x) {
            if constexpr (std::is_same_v<std::decay_t<decltype(x)>, DirectionalLight>) attenuated = false;
            else att = x.attenuation;
        }, l);
        if (attenuated) {
            float values[101];
            for (int i = 0; i <= 100; ++i) values[i] = attenuationFactor(att, 0.1f * static_cast<float>(i));
            ImGui::TextWrapped("%s", fmt::format("{} {}: f_att = 1/({} + {}·D + {}·D²), D 0 … 10", tr("light"), selectedLight_, att.a, att.b, att.c).c_str());
            ImGui::PlotLines("##att", values, 101, 0, nullptr, 0.0f, FLT_MAX, ImVec2(ImGui::GetContentRegionAvail().x, 70));
        } else {
            ImGui::TextUnformatted(tr("a directional light is not attenuated"));
        }
    }
}

void App::panelHelp() {
    if (!showHelp_) return;
    ImGui::SetNextWindowPos(ImVec2(panelWidth_ + 40, 40), ImGuiCond_FirstUseEver);
    if (!ImGui::Begin(L("Keys and mouse (F1)").c_str(), &showHelp_, ImGuiWindowFlags_AlwaysAutoResize)) {
        ImGui::End();
        return;
    }
    const char* rows[][2] = {{"left drag", "orbit the camera round its target"},
                             {"right or middle drag", "pan"},
                             {"wheel", "zoom"},
                             {"click", "probe the pixel: the equation, term by term"},
                             {"drag a light marker", "move the light"},
                             {"drag a divider", "move the split"},
                             {"1 2 3", "renderer gl, cpu, gl-fixed"},
                             {"R", "reset the camera"},
                             {"M", "light markers on or off"},
                             {"P", "the lobe and attenuation plots"},
                             {"L", "English or Korean"},
                             {"Ctrl+S", "save the scene"},
                             {"Ctrl+Q", "quit"},
                             {"F1", "this list"}};
    if (ImGui::BeginTable("keys", 2, ImGuiTableFlags_SizingFixedFit)) {
        for (const auto& r : rows) {
            ImGui::TableNextRow();
            ImGui::TableNextColumn();
            ImGui::TextUnformatted(tr(r[0]));
            ImGui::TableNextColumn();
            ImGui::TextUnformatted(tr(r[1]));
        }
        ImGui::EndTable();
    }
    ImGui::End();
}

void App::overlays() {
    ImDrawList* dl = ImGui::GetBackgroundDrawList();
    float vx, vy, vw, vh;
    viewRect(vx, vy, vw, vh);
    const Scene& scene = doc_.scene();
    const Camera& cam = scene.camera;
    const float dist = glm::length(cam.target - cam.eye);
    // Dividers and pane labels
    for (std::size_t i = 0; i < panes_.size(); ++i) {
        const float x0 = vx + (i == 0 ? 0.0f : dividers_[i - 1] * vw);
        if (i > 0) dl->AddLine(ImVec2(x0, vy), ImVec2(x0, vy + vh), IM_COL32(255, 255, 255, 200), 2.0f);
        const Pane& p = panes_[i];
        const bool named = fromName<ShadingMode>(p.label) || fromName<ReflectionModel>(p.label);  // a split's word, not a figure's label
        std::string label = panes_.size() > 1 ? (named ? enumLabel(p.label) : p.label) + "  · " : "";
        label += p.drawnBackend;
        dl->AddRectFilled(ImVec2(x0 + 6, vy + 6), ImVec2(x0 + 14 + ImGui::CalcTextSize(label.c_str()).x, vy + 28), IM_COL32(0, 0, 0, 150));
        dl->AddText(ImVec2(x0 + 10, vy + 8), IM_COL32(255, 255, 255, 255), label.c_str());
        if (!p.error.empty()) {
            const ImVec2 at(x0 + 10, vy + 40);
            dl->AddText(nullptr, 0.0f, at, IM_COL32(255, 120, 100, 255), p.error.c_str(), nullptr, std::max(100.0f, vw / static_cast<float>(panes_.size()) - 20));
        }
    }
    double drawn = 0.0;
    for (const Pane& p : panes_) drawn += p.ms;
    const std::string fps = fmt::format("{:.0f} {}  ·  {} {:.1f} ms", frameMs_ > 0 ? 1000.0 / frameMs_ : 0.0, tr("frames/s"),
                                        tr("last drawn in"), drawn);
    // The figure open: its number, title and caption along the bottom of the view.
    if (figure_) {
        const Figure& f = figures_[*figure_];
        const std::string caption = fmt::format("{} {} — {}{}{}", tr("Figure"), f.numbers, f.title,
                                                (language() == Language::Korean ? f.captionKo : f.captionEn).empty() ? "" : ": ",
                                                language() == Language::Korean ? f.captionKo : f.captionEn);
        const float wrap = vw - 20.0f;
        const ImVec2 size = ImGui::CalcTextSize(caption.c_str(), nullptr, false, wrap);
        dl->AddRectFilled(ImVec2(vx, vy + vh - size.y - 40), ImVec2(vx + vw, vy + vh - 30), IM_COL32(0, 0, 0, 170));
        dl->AddText(nullptr, 0.0f, ImVec2(vx + 10, vy + vh - size.y - 35), IM_COL32(255, 255, 255, 255), caption.c_str(), nullptr, wrap);
    }
    dl->AddText(ImVec2(vx + vw - ImGui::CalcTextSize(fps.c_str()).x - 10, vy + vh - 24), IM_COL32(230, 230, 230, 255), fps.c_str());
    // Lights, in each pane, clipped to it.
    std::size_t pp = 0;  // the pane being drawn over
    const auto proj = [&](Vec3 v, ImVec2& o) { return project(v, o, pp); };
    const auto clipTo = [&](std::size_t pane) {
        int x0 = 0, x1 = 0;
        paneColumns(pane, static_cast<int>(vw), x0, x1);
        dl->PushClipRect(ImVec2(vx + static_cast<float>(x0), vy), ImVec2(vx + static_cast<float>(x1), vy + vh), true);
    };
    for (pp = 0; showMarkers_ && pp < panes_.size(); ++pp) {
        clipTo(pp);
        for (std::size_t i = 0; i < scene.lights.size(); ++i) {
            const ImU32 col = static_cast<int>(i) == selectedLight_ ? IM_COL32(255, 230, 80, 255) : IM_COL32(255, 200, 60, 220);
            std::visit([&](const auto& l) {
                using T = std::decay_t<decltype(l)>;
                ImVec2 s, e;
                if constexpr (std::is_same_v<T, DirectionalLight>) {
                    const Vec3 at = cam.target - glm::normalize(l.direction) * (0.5f * dist);
                    if (proj(at, s) && proj(at + glm::normalize(l.direction) * (0.15f * dist), e)) {
                        dl->AddLine(s, e, col, 2.0f);
                        dl->AddCircle(s, 7.0f, col, 12, 2.0f);
                    }
                } else {
                    if (!proj(l.position, s)) return;
                    dl->AddCircleFilled(s, 6.0f, col);
                    dl->AddCircle(s, 9.0f, IM_COL32(0, 0, 0, 200), 16, 1.5f);
                    if constexpr (std::is_same_v<T, SpotLight>) {
                        // The cone: its axis and a circle at the cutoff, a quarter of the view's depth out.
                        const Vec3 S = glm::normalize(l.direction);
                        const float len = 0.3f * dist;
                        if (proj(l.position + S * len, e)) dl->AddLine(s, e, col, 1.5f);
                        if (l.cutoff < 90.0f) {
                            const Vec3 a = glm::normalize(glm::cross(S, std::abs(S.y) < 0.9f ? Vec3(0, 1, 0) : Vec3(1, 0, 0)));
                            const Vec3 b = glm::cross(S, a);
                            const float r = len * std::tan(glm::radians(l.cutoff));
                            ImVec2 prev;
                            bool havePrev = false;
                            for (int k = 0; k <= 32; ++k) {
                                const float t = 6.2831853f * static_cast<float>(k) / 32.0f;
                                const Vec3 p = l.position + S * len + (a * std::cos(t) + b * std::sin(t)) * r;
                                ImVec2 q;
                                if (!proj(p, q)) {
                                    havePrev = false;
                                    continue;
                                }
                                if (havePrev) dl->AddLine(prev, q, col, 1.0f);
                                if (k % 8 == 0) dl->AddLine(s, q, col, 1.0f);
                                prev = q;
                                havePrev = true;
                            }
                        }
                    }
                    if constexpr (std::is_same_v<T, AreaLight>) {
                        const Vec3 c[4] = {l.position - 0.5f * l.edgeU - 0.5f * l.edgeV, l.position + 0.5f * l.edgeU - 0.5f * l.edgeV,
                                           l.position + 0.5f * l.edgeU + 0.5f * l.edgeV, l.position - 0.5f * l.edgeU + 0.5f * l.edgeV};
                        for (int k = 0; k < 4; ++k) {
                            ImVec2 p, q;
                            if (proj(c[k], p) && proj(c[(k + 1) % 4], q)) dl->AddLine(p, q, col, 1.5f);
                        }
                        for (int j = 0; j < l.samplesV; ++j)
                            for (int i2 = 0; i2 < l.samplesU; ++i2) {
                                ImVec2 p;
                                if (proj(areaSamplePosition(l, i2, j), p)) dl->AddCircleFilled(p, 2.5f, col);
                            }
                    }
                }
            }, scene.lights[i]);
        }
        dl->PopClipRect();
    }
    // The probe's vectors at the point(s) the equation was evaluated at: N and V, L towards each
    // scene light (an area light: its centre), R and H for the selected light.
    if (probe_.open && probe_.result.hit) {
        pp = static_cast<std::size_t>(probe_.pane);
        clipTo(pp);
        const float len = 0.12f * dist;
        for (const Evaluation& ev : probe_.result.evaluations) {
            ImVec2 s;
            if (!proj(ev.at.P, s)) continue;
            auto arrow = [&](Vec3 v, ImU32 col, const char* name) {
                ImVec2 e;
                if (!proj(ev.at.P + glm::normalize(v) * len, e)) return;
                dl->AddLine(s, e, col, 2.0f);
                dl->AddCircleFilled(e, 3.0f, col);
                dl->AddText(ImVec2(e.x + 4, e.y - 8), col, name);
            };
            arrow(ev.at.N, IM_COL32(255, 255, 255, 255), "N");
            arrow(ev.at.V, IM_COL32(80, 220, 255, 255), "V");
            const auto& lights = probe_.result.lights;
            for (std::size_t li = 0; li < ev.lights.size() && li < lights.size(); ++li) {
                const LightTerms& t = ev.lights[li];
                const PunctualLight& pl = lights[li];
                if (pl.sample > 0) continue;  // an area light: one L, for its first sample's row…
                Vec3 L = t.inc.L;
                if (pl.sample == 0 && static_cast<std::size_t>(pl.source) < scene.lights.size())
                    if (const auto* a = std::get_if<AreaLight>(&scene.lights[static_cast<std::size_t>(pl.source)]))
                        L = a->position - ev.at.P;  // …towards its centre
                if (glm::length(L) == 0.0f) continue;
                const std::string name = scene.lights.size() > 1 ? fmt::format("L{}", pl.source) : "L";
                arrow(L, IM_COL32(255, 220, 60, 255), name.c_str());
                if (pl.source != selectedLight_ || pl.sample >= 0) continue;
                if (glm::length(t.R) > 0.0f) arrow(t.R, IM_COL32(255, 90, 220, 255), "R");
                if (glm::length(t.H) > 0.0f) arrow(t.H, IM_COL32(90, 255, 120, 255), "H");
            }
            dl->AddCircleFilled(s, 3.5f, IM_COL32(255, 60, 60, 255));
        }
        dl->PopClipRect();
    }
    if (!fontNote_.empty()) dl->AddText(ImVec2(vx + 10, vy + vh - 44), IM_COL32(255, 160, 120, 255), fontNote_.c_str());
}

void App::modals() {
    if (pending_ == Pending::None) return;
    ImGui::OpenPopup(L("Unsaved changes").c_str());
    if (ImGui::BeginPopupModal(L("Unsaved changes").c_str(), nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        ImGui::TextUnformatted(fmt::format(fmt::runtime(tr("{} has changes that are not saved.")), doc_.name()).c_str());
        auto proceed = [&] {
            const Pending p = pending_;
            pending_ = Pending::None;
            if (p == Pending::Quit) {
                exitCode_ = 0;
            } else {
                doc_.markSaved();
                openScene(pendingPath_);
            }
            ImGui::CloseCurrentPopup();
        };
        if (ImGui::Button(L("Save").c_str())) {
            try {
                doc_.save(doc_.name());
                proceed();
            } catch (const std::exception& e) {
                status_ = e.what();
                pending_ = Pending::None;
                ImGui::CloseCurrentPopup();
            }
        }
        ImGui::SameLine();
        if (ImGui::Button(L("Discard").c_str())) proceed();
        ImGui::SameLine();
        if (ImGui::Button(L("Cancel").c_str())) {
            pending_ = Pending::None;
            ImGui::CloseCurrentPopup();
        }
        ImGui::EndPopup();
    }
}

// --- script ------------------------------------------------------------------------------------

// Runs script commands until one needs a frame to pass. Returns false when the script ended.
bool App::scriptStep() {
    if (waitFrames_ > 0) {
        --waitFrames_;
        return true;
    }
    while (scriptLine_ < script_.size()) {
        const std::size_t lineNo = scriptLine_ + 1;
        std::string line = script_[scriptLine_++];
        if (const auto hash = line.find('#'); hash != std::string::npos && line.rfind("set ", 0) != 0) line.resize(hash);
        std::istringstream in(line);
        std::string cmd;
        if (!(in >> cmd)) continue;
        std::string rest;
        std::getline(in, rest);
        rest.erase(0, rest.find_first_not_of(' '));
        while (!rest.empty() && (rest.back() == ' ' || rest.back() == '\r')) rest.pop_back();
        auto bad = [&](const std::string& why) {
            throw InputError(fmt::format("{}:{}: {}: {}", opt_.script, lineNo, cmd, why));
        };
        float vx, vy, vw, vh;
        viewRect(vx, vy, vw, vh);
        if (cmd == "set") {
            SceneOverride o;
            try {
                o = parseOverride(rest);
                doc_.set(o);
            } catch (const std::exception& e) {
                bad(e.what());
            }
        } else if (cmd == "backend") {
            if (rest != "cpu" && rest != "gl" && rest != "gl-fixed") bad("expected cpu, gl or gl-fixed, got '" + rest + "'");
            backend_ = rest;
        } else if (cmd == "split") {
            std::istringstream w(rest);
            std::vector<std::string> words;
            for (std::string s; w >> s;) words.push_back(s);
            try {
                setSplit(words);
            } catch (const std::exception& e) {
                bad(e.what());
            }
        } else if (cmd == "figure") {
            const auto it = std::find_if(figures_.begin(), figures_.end(), [&](const Figure& f) {
                return (", " + f.numbers + ",").find(", " + rest + ",") != std::string::npos;
            });
            if (rest.empty() || it == figures_.end()) bad("no gallery figure numbered '" + rest + "'");
            openFigure(static_cast<std::size_t>(it - figures_.begin()));
        } else if (cmd == "open") {  // as the UI opens: a scene that does not read leaves a message and the current scene
            openScene(rest);
        } else if (cmd == "status") {  // the panel's status line, to a file
            if (rest.empty()) bad("expected a path");
            std::ofstream(rest) << status_ << "\n";
        } else if (cmd == "wait-for") {  // frames pass until the file exists (20 s at most)
            if (rest.empty()) bad("expected a path");
            if (!fs::exists(rest)) {
                if (waitForSince_ == Clock::time_point{}) waitForSince_ = Clock::now();
                if (Clock::now() - waitForSince_ > std::chrono::seconds(20)) bad(rest + " did not appear within 20 s");
                --scriptLine_;  // the same command again next frame
                return true;
            }
            waitForSince_ = Clock::time_point{};
        } else if (cmd == "language") {
            if (rest == "ko") setLanguage(Language::Korean);
            else if (rest == "en") setLanguage(Language::English);
            else bad("expected ko or en, got '" + rest + "'");
        } else if (cmd == "click") {
            std::istringstream w(rest);
            int x = -1, y = -1;
            std::string extra;
            if (!(w >> x >> y) || (w >> extra)) bad("expected X Y (viewport pixels), got '" + rest + "'");
            if (x < 0 || y < 0 || x >= static_cast<int>(vw) || y >= static_cast<int>(vh))
                bad(fmt::format("({}, {}) is outside the {}×{} view", x, y, vw, vh));
            clickAt(x, y);
            return true;  // the panel appears in the next frame
        } else if (cmd == "wait") {
            char* end = nullptr;
            const long n = std::strtol(rest.c_str(), &end, 10);
            if (rest.empty() || *end || n < 0 || n > 100000) bad("expected a number of frames, got '" + rest + "'");
            waitFrames_ = static_cast<int>(n);
            return true;
        } else if (cmd == "viewport" || cmd == "screenshot") {
            if (rest.empty()) bad("expected a PNG path");
            captures_.push_back({rest, cmd == "viewport"});
            return true;  // written by this frame
        } else if (cmd == "save-scene") {
            if (rest.empty()) bad("expected a path");
            try {
                doc_.save(rest, saveSize());
            } catch (const std::exception& e) {
                bad(e.what());
            }
        } else if (cmd == "probe-json") {
            if (rest.empty()) bad("expected a path");
            if (!probe_.open) bad("no pixel has been clicked");
            std::ofstream f(rest);
            f << probe_.json.dump(2) << "\n";
            if (!f) bad("cannot write " + rest);
        } else if (cmd == "panel") {
            if (rest == "help") showHelp_ = true;
            else if (rest == "plots") showPlots_ = true;
            else if (rest == "no-plots") showPlots_ = false;
            else bad("expected help, plots or no-plots");
        } else if (cmd == "quit") {
            scriptLine_ = script_.size();
            return false;
        } else {
            bad("unknown command; expected set, backend, split, figure, open, language, click, wait, wait-for, viewport, "
                "screenshot, save-scene, probe-json, status, panel or quit");
        }
    }
    return waitFrames_ > 0 || !captures_.empty();
}

// --- bench -------------------------------------------------------------------------------------

int App::bench() {
    float vx, vy, vw, vh;
    viewRect(vx, vy, vw, vh);
    fmt::print("shadelab-view --bench {}{} at {}×{}, {} pane(s) ({}):\n", opt_.bench == "-" ? doc_.name() : opt_.bench,
               opt_.figure.empty() ? "" : " (figure " + opt_.figure + ")", vw, vh, panes_.size(),
               reinterpret_cast<const char*>(glGetString(GL_RENDERER)));
    forceDraw_ = true;
    for (const std::string b : {"gl", "cpu", "gl-fixed"}) {
        backend_ = b;
        for (int i = 0; i < 5; ++i) frame();  // warm up: programs, geometry, pools
        if (!panes_[0].error.empty()) {
            fmt::print("  {:<8} —  {}\n", b, panes_[0].error);
            continue;
        }
        const auto t0 = Clock::now();
        double draw = 0.0;
        for (int i = 0; i < opt_.benchFrames; ++i) {
            glfwPollEvents();
            frame();
            for (const Pane& p : panes_) draw += p.ms;
        }
        const double s = std::chrono::duration<double>(Clock::now() - t0).count();
        fmt::print("  {:<8} {:7.1f} frames/s  ({:.2f} ms a frame, {:.2f} ms of it drawing the scene; {} frames)\n", b,
                   opt_.benchFrames / s, 1000.0 * s / opt_.benchFrames, draw / opt_.benchFrames, opt_.benchFrames);
    }
    return 0;
}

// --- run ---------------------------------------------------------------------------------------

int App::run() {
    if (opt_.language == "ko") setLanguage(Language::Korean);
    backend_ = opt_.backend;
    panelWidth_ = std::round(470.0f * static_cast<float>(opt_.fontSize) / 17.0f);
    if (!opt_.script.empty()) {
        std::ifstream in(opt_.script);
        if (!in) {
            std::fprintf(stderr, "shadelab-view: %s: cannot read the script\n", opt_.script.c_str());
            return 2;
        }
        for (std::string line; std::getline(in, line);) script_.push_back(line);
    }
    // The scene first: a bad file is bad input (exit 2) before any window opens.
    try {
        const std::string& path = !opt_.bench.empty() && opt_.bench != "-" ? opt_.bench : opt_.scene;
        if (path.empty()) doc_.open(kDefaultScene, "untitled.json", ".");
        else doc_.openFile(path);
        const Json* cam = doc_.at("camera");
        originalCamera_ = cam ? cam->dump() : "{}";
        pathField_ = doc_.name();
    } catch (const InputError& e) {
        std::fprintf(stderr, "shadelab-view: %s\n", e.what());
        return 2;
    }
    if (!openWindow(opt_.width + static_cast<int>(panelWidth_), opt_.height)) {
        const char* display = std::getenv("DISPLAY");
        std::fprintf(stderr, "shadelab-view: no display to open a window on (%s); the CLI renders without one: shadelab render SCENE\n",
                     display && *display ? fmt::format("DISPLAY={} cannot be opened or offers no OpenGL 3.3", display).c_str()
                                         : "DISPLAY is not set");
        glfwTerminate();
        return 1;
    }
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini next to the user's files
    ImGui::StyleColorsDark();
    ImGui::GetStyle().WindowRounding = 4.0f;
    // Plain (not anti-aliased) lines and fills: a third fewer triangles to blend on llvmpipe.
    ImGui::GetStyle().AntiAliasedLines = false;
    ImGui::GetStyle().AntiAliasedFill = false;
    loadFonts();
    ImGui_ImplGlfw_InitForOpenGL(window_, true);
    ImGui_ImplOpenGL3_Init(compatContext_ ? "#version 130" : "#version 330");
    int code = 0;
    loadPresets();
    if (!opt_.figure.empty()) {
        const auto it = std::find_if(figures_.begin(), figures_.end(), [&](const Figure& f) {
            return (", " + f.numbers + ",").find(", " + opt_.figure + ",") != std::string::npos;
        });
        if (it == figures_.end()) {
            std::fprintf(stderr, "shadelab-view: --figure %s: no gallery figure has that number\n", opt_.figure.c_str());
            code = 2;
        } else {
            openFigure(static_cast<std::size_t>(it - figures_.begin()));
        }
    }

    try {
        if (code != 0) {
        } else if (!opt_.bench.empty()) {
            code = bench();
        } else {
            while (exitCode_ < 0) {
                const bool scripted = !script_.empty();
                if (scripted || settle_ > 0 || drag_ != Drag::None || pending_ != Pending::None) {
                    glfwPollEvents();
                    if (settle_ > 0) --settle_;
                } else {
                    glfwWaitEventsTimeout(1.0);  // idle: nothing to draw until an event (or a second)
                }
                if (glfwWindowShouldClose(window_)) {
                    glfwSetWindowShouldClose(window_, GLFW_FALSE);
                    if (doc_.modified() && !scripted) pending_ = Pending::Quit;
                    else exitCode_ = 0;
                }
                if (scripted && !scriptStep() && captures_.empty()) {
                    frame();  // the last command's frame
                    exitCode_ = 0;
                    break;
                }
                frame();
            }
            code = exitCode_;
        }
    } catch (const InputError& e) {
        std::fprintf(stderr, "shadelab-view: %s\n", e.what());
        code = 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "shadelab-view: %s\n", e.what());
        code = 1;
    }
    if (!untranslated().empty()) {
        std::string all;
        for (const auto& s : untranslated()) all += "\n  " + s;
        std::fprintf(stderr, "shadelab-view: untranslated into Korean:%s\n", all.c_str());
    }
    surfaces_.clear();  // GL objects go while the context is current
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    glfwDestroyWindow(window_);
    glfwTerminate();
    return code;
}

}  // namespace

int run(const Options& options) {
    App app(options);
    return app.run();
}

}  // namespace shadelab::view
