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

#include <unistd.h>

#include <shadelab/gl_api.h>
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
#include <shadelab/gallery.h>  // figureFileName
#include <shadelab/material.h>
#include <shadelab/microfacet.h>
#include <shadelab/names.h>
#include <shadelab/png.h>
#include <shadelab/probe.h>
#include <shadelab/probe_json.h>
#include <shadelab/scene_check.h>
#include <shadelab/scene_json.h>  // locateInSceneFile
#include <shadelab/scene_document.h>
#include <shadelab/texture.h>

#include "app.h"
#include <shadelab/detail/keep_loaded.h>

namespace shadelab::view {

namespace fs = std::filesystem;

// GL renderers that draw on the CPU (GL_RENDERER contains one of these).
constexpr const char* kSoftwareRenderers[] = {"llvmpipe", "softpipe", "SwiftShader", "swrast"};

// The scene shown when none is given: the chapter's three shading methods on one sphere each.
const char* const kDefaultScene = R"({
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


// --- set-up ------------------------------------------------------------------------------------

bool App::openWindow(int width, int height) {
    glfwSetErrorCallback([](int, const char*) {});
    if (!glfwInit()) return false;
#ifdef __EMSCRIPTEN__
    // The page's canvas, as a WebGL 2 context (OpenGL ES 3.0): the gl and cpu backends.
    glfwDefaultWindowHints();
    glfwWindowHint(GLFW_CLIENT_API, GLFW_OPENGL_ES_API);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 0);
    window_ = glfwCreateWindow(width, height, "shadelab", nullptr, nullptr);
    if (!window_) return false;
    glfwMakeContextCurrent(window_);
#else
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
            ::shadelab::detail::keepLoadedLibraries();  // sanitizer builds: the driver stays loaded (shadelab/detail/keep_loaded.h)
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
    panes_.onReady([] { glfwPostEmptyEvent(); });  // a pane's thread has a frame or a pass: draw it
#endif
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

// What an opened scene brings for the font atlas: its file's name, its materials' names; and the
// status line (a message may quote a path).
void App::wantSceneGlyphs() {
    if (glyphsVersion_ != doc_.version()) {
        glyphsVersion_ = doc_.version();
        fonts_.want(doc_.name());
        fonts_.want(pathField_);
        for (const Object& o : doc_.scene().objects) fonts_.want(o.materialName);
        if (const Json* mats = doc_.at("materials"); mats && mats->is_object())
            for (auto m = mats->begin(); m != mats->end(); ++m) fonts_.want(m.key());
    }
    if (glyphsStatus_ != status_) {
        glyphsStatus_ = status_;
        fonts_.want(status_);
    }
    for (const Pane& p : panes_) fonts_.want(p.error);
    fonts_.want(probe_.error);
}

void App::say(const std::string& message) {
    if (!message.empty()) status_ += status_.empty() ? message : "\n" + message;
}

// --- scene -------------------------------------------------------------------------------------

bool App::openScene(const std::string& path) {
    if (doc_.modified() && pending_ == Pending::None && !script_.given() && !discardChanges_) {
        pending_ = Pending::Open;
        pendingPath_ = path;
        return false;
    }
    try {
        doc_.openFile(path);
        tourDocument_ = false;  // (a tour's step says so after it opened its own)
        const Json* cam = doc_.at("camera");
        originalCamera_ = cam ? cam->dump() : "{}";
        pathField_ = path;
        figure_.reset();
        status_ = trf("opened {}", path);
        // The warnings `shadelab render` prints for this file (scene_check.h), each located.
        for (const SceneWarning& w : checkScene(doc_.scene())) {
            std::string key;
            const std::string where = locateInSceneFile(path, {}, w.paths, &key);
            const std::string said = key.empty() ? fmt::format("{}: {}", where, w.message) : fmt::format("{}: {}: {}", where, key, w.message);
            status_ += '\n';
            status_ += trf("warning: {}", said);
        }
        probe_.open = false;
        selectedLight_ = selectedObject_ = 0;
        return true;
    } catch (const std::exception& e) {
        status_ = e.what();  // the current scene stays
        return false;
    }
}

void App::setValue(const std::string& path, const Json& value) {
    try {
        doc_.set(path, value);
    } catch (const std::exception& e) {
        status_ = e.what();
        return;
    }
    notePinned(path);
}

// An edit a pane does not show, because the pane sets that key itself (a figure's panel, a
// split's setting or sweep): the pane's label says so, with its own value ("이 칸은 n = 5로 고정").
void App::notePinned(const std::string& path) {
    const auto covers = [&](const std::string& set) {
        return set == path || path.rfind(set + ".", 0) == 0 || set.rfind(path + ".", 0) == 0;
    };
    const auto lastKey = [](const std::string& p) { return p.substr(p.rfind('.') + 1); };
    const bool shading = lastKey(path) == "shading", reflection = lastKey(path) == "reflection";
    for (std::size_t i = 0; i < panes_.size(); ++i) {
        Pane& p = panes_[i];
        if (p.own) continue;  // its own file: no edit reaches it (it says so already)
        for (const SceneOverride& o : p.sets)
            if (covers(o.path)) p.pinned = fmt::format("{} = {}", o.path, o.value);
        if (shading && p.shading) p.pinned = fmt::format("shading = {}", nameOf(*p.shading));
        if (reflection && p.reflection) p.pinned = fmt::format("reflection = {}", nameOf(*p.reflection));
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

// A split that sweeps a parameter (`split shininess 2 20 200`): each pane the document with one
// value set where the word names — `shininess` every material's 광택계수 n, `attenuation` every
// positional light's 약화함수 [a, b, c] (a value "1,0.2,0" or [1,0.2,0]), or one key path
// (`materials.blue.shininess`). Empty when the first word is none of these.
std::vector<Pane> App::sweepPanes(const std::vector<std::string>& words) const {
    const std::vector<std::vector<SceneOverride>> sweep = sweepOverrides(doc_, words);
    const std::string& key = words.front();
    std::vector<Pane> panes;
    for (std::size_t v = 0; v < sweep.size(); ++v) {
        Pane p;
        p.sets = sweep[v];
        const std::string& value = p.sets.front().value;
        // The value as the scene will read it: a key path or a value that is not one says so now.
        try {
            Scene check;
            ShapeCache cache;
            doc_.readWith(p.sets, check, cache);
        } catch (const std::exception& e) {
            throw InputError(fmt::format("split {} {}: {}", key, words[v + 1], e.what()));
        }
        p.sweepKey = key;
        p.sweepValue = Json::parse(value).dump();
        panes.push_back(std::move(p));
    }
    return panes;
}

// A sweep of the shininess as the Split view box names it ("광택계수 n = 2 | 20 | 200"); empty for
// other words.
std::string App::sweepOfN(const std::vector<std::string>& words) {
    if (words.empty() || words.front() != "shininess") return {};
    return trf("shininess n = {}", fmt::format("{}", fmt::join(words.begin() + 1, words.end(), " | ")));
}

// `split flat gouraud phong`: shading modes; `split phong cook-torrance`: reflection models
// (a word that is both, "phong", is a shading mode only when every word is one); `split cpu gl`:
// backends; `split shininess 2 20 200` and the like: a parameter swept (sweepPanes); `split off`:
// one pane.
void App::setSplit(const std::vector<std::string>& words) {
    std::vector<Pane> panes;
    if (!words.empty() && words.front() != "off") panes = sweepPanes(words);
    if (!panes.empty()) {
        panes_.set(std::move(panes));
        splitWords_ = words;
        figure_.reset();
        return;
    }
    const bool allShading = std::all_of(words.begin(), words.end(), [](const std::string& w) { return fromName<ShadingMode>(w).has_value(); });
    for (const std::string& w : words) {
        if (w == "off") break;
        Pane p;
        p.label = w;
        if (allShading) p.shading = fromName<ShadingMode>(w);
        else if (const ModelWord* model = modelWord(w)) p.backend = model->backend, p.model = model->label;
        else if (auto r = fromName<ReflectionModel>(w)) p.reflection = r;
        else if (const BackendSpec* b = findBackend(w); b && b->live) p.backend = w;
        else throw InputError(trf("split: '{}' is not a shading method ({}), a reflection model ({}), a renderer ({}), local or global, or "
                                  "a parameter to sweep (shininess, attenuation or a key path, then its values)", w,
                                  nameList<ShadingMode>(), nameList<ReflectionModel>(), backendList(true)));
        panes.push_back(std::move(p));
    }
    panes_.set(std::move(panes));
    splitWords_.clear();
    for (const Pane& p : panes_)
        if (!p.label.empty()) splitWords_.push_back(p.label);
    figure_.reset();
}

// What the Split view box says: the split's words ("flat | gouraud | phong", in Korean the
// chapter's words), the figure open, or that there is none.
std::string App::splitLabel() const {
    if (figure_) return trf("figure {}", presets_.figure(*figure_).number());
    if (splitWords_.empty()) return tr("off");
    if (const std::string sweep = sweepOfN(splitWords_); !sweep.empty()) return sweep;
    std::string out;
    for (const Pane& p : panes_) out += (out.empty() ? "" : " | ") + paneLabel(p);
    return out;
}

// A pane's name: a figure's panel label in the UI's language, or a split's word (a shading
// method or reflection model as the menus name it, a renderer as it is).
std::string App::paneLabel(const Pane& p) const {
    if (p.sweepKey == "shininess") return trf("shininess n = {}", p.sweepValue);
    if (p.sweepKey == "attenuation") return trf("attenuation a, b, c = {}", p.sweepValue);
    if (!p.sweepKey.empty()) return p.sweepKey + " = " + p.sweepValue;
    if (p.shading) return korean() ? displayName(*p.shading) : p.label;
    if (p.reflection) return korean() ? displayName(*p.reflection) : p.label;
    if (p.model) return tr(p.model);
    return korean() && !p.labelKo.empty() ? p.labelKo : p.label;
}

bool App::openFigure(std::size_t index) {
    const Figure& f = presets_.figure(index);
    const std::string scene = f.scene();
    if (scene.empty()) {  // a drawing: shown over the current scene, which stays
        showDrawing(index);
        return true;
    }
    if (!openScene(scene)) return false;
    closeDrawing();
    std::vector<Pane> panes;
    for (const gallery::PanelSpec* fp : f.n.panels) {
        Pane p;
        p.label = fp->label;
        p.labelKo = fp->labelKo;
        if (fp->pathtrace) p.backend = "pathtrace";  // the global model's panel (10-5), traced live
        for (const std::string& s : fp->sets) p.sets.push_back(parseOverride(s));
        if (const std::string own = f.sceneOf(*fp); !own.empty()) {
            try {
                auto doc = std::make_shared<SceneDocument>();
                doc->openFile(own);
                p.own = std::move(doc);
            } catch (const std::exception& e) {
                p.error = e.what();
            }
        }
        panes.push_back(std::move(p));
        if (panes.size() == 4) break;  // at most four side by side
    }
    panes_.set(std::move(panes));
    splitWords_.clear();
    figure_ = index;
    return true;
}

// The gallery draws the figure (its diagrams and plots, with cairo and pango) in the UI's
// language, in memory (drawFigure); where it draws none in that language, the English. The page
// has no cairo: there the gallery drew these figures when the page was built, and they are read
// from its folder (fig10-01.ko.png, else fig10-01.png).
void App::showDrawing(std::size_t index) {
    const Figure& f = presets_.figure(index);
    closeDrawing();
#ifdef SHADELAB_FIGURE_PRESETS
    const Language lang = i18n::language();
    try {
        Drawing d;
        d.figure = index;
        d.language = lang;
#ifdef __EMSCRIPTEN__
        const fs::path dir = opt_.drawingsDir;
        auto drawn = [&](Language l) { return dir / figureFileName(f.number(), l); };
        const fs::path file = fs::exists(drawn(lang)) ? drawn(lang) : drawn(Language::English);
        // As a texture file without decoding (linear = byte / 255), row 0 at the bottom.
        const std::shared_ptr<Texture> t = loadTexture(file.string(), false);
        const TextureLevel& l = t->levels.at(0);
        d.image.width = l.width;
        d.image.height = l.height;
        d.image.rgb.resize(static_cast<std::size_t>(l.width) * l.height * 3);
        for (int y = 0; y < l.height; ++y)
            for (int x = 0; x < l.width; ++x)
                for (int c = 0; c < 3; ++c)
                    d.image.rgb[(static_cast<std::size_t>(y) * l.width + x) * 3 + c] =
                        static_cast<unsigned char>(std::lround(255.0f * l.rgb[(static_cast<std::size_t>(l.height - 1 - y) * l.width + x) * 3 + c]));
#else
        GalleryOptions go;
        go.sceneDir = opt_.galleryDir;
        d.image = drawFigure(go, f.number(), lang);
#endif
        drawing_ = std::move(d);
        status_ = trf("figure {}: a drawing of the chapter, nothing to light", f.number());
    } catch (const std::exception& e) {
        status_ = e.what();
    }
#else
    (void)f;
#endif
}

void App::closeDrawing() {
    if (drawing_ && drawing_->texture) glDeleteTextures(1, &drawing_->texture);
    drawing_.reset();
}

// --- drawing -----------------------------------------------------------------------------------

// The 3D view: the largest rectangle that fits right of the panel, centred, for its panes side
// by side each of the scene's aspect (image.width : image.height) — so a pane shows what
// `shadelab render` renders, and the scene it saves has a pane's size.
void App::viewRect(float& x, float& y, float& w, float& h) const {
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    const float aw = std::max(1.0f, static_cast<float>(fw) - panelSpace()), ah = std::max(1.0f, static_cast<float>(fh));
    const Scene& s = doc_.scene();
    const float aspect = static_cast<float>(panes_.size()) * static_cast<float>(s.image.width) / static_cast<float>(std::max(1, s.image.height));
    if (aw / ah > aspect) {
        h = ah;
        w = std::max(1.0f, std::round(ah * aspect));
    } else {
        w = aw;
        h = std::max(1.0f, std::round(aw / aspect));
    }
    x = panelSpace() + std::floor(0.5f * (aw - w));
    y = std::floor(0.5f * (ah - h));
}

// The page only: there the window is the browser's, a phone's or a tablet's (the desktop
// viewer's window is the view's --size and the panel beside it).
bool App::panelFolded() const {
#ifdef __EMSCRIPTEN__
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    return static_cast<float>(fw) < 2.0f * panelWidth_;
#else
    return false;
#endif
}

void App::resize(int width, int height) {
    glfwSetWindowSize(window_, std::max(64, width), std::max(64, height));
    settle_ = 4;
}

// While the user drags (a camera, a light, a slider) or turns the wheel, slow panes refine (or
// preview: Panes::kPreviewMs). Scripts see exact frames unless they say `drag on`.
bool App::interacting() const {
    if (dragging_) return true;
    if (script_.given() || !opt_.bench.empty()) return false;
    return input_.dragging() || ImGui::IsAnyItemActive() || input_.wheeling();
}

Image App::readPixels(int x, int y, int w, int h) {
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    Image img;
    readFramebuffer(0, x, fh - y - h, w, h, img);
    return img;
}

// The pane whose columns hold view column x.
std::size_t App::paneAt(int x) const {
    float vx, vy, vw, vh;
    viewRect(vx, vy, vw, vh);
    return panes_.at(x, static_cast<int>(vw));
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
    const Camera& c = paneScene(std::min(pane, panes_.size() - 1)).camera;
    const Vec4 clip = projectionMatrix(c, pw / vh) * viewMatrix(c) * Vec4(p, 1.0f);
    if (clip.w <= 1e-6f) return false;
    const float nx = clip.x / clip.w, ny = clip.y / clip.w;
    out = ImVec2(vx + static_cast<float>(x0) + (nx * 0.5f + 0.5f) * pw, vy + (1.0f - (ny * 0.5f + 0.5f)) * vh);
    return true;
}

const Scene& App::paneScene(std::size_t i) const { return panes_.scene(i, doc_); }

// A click at view pixel (x, y): the probe of the pane under it, at the pane's own pixel.
void App::clickAt(int x, int y) {
    float vx, vy, vw, vh;
    viewRect(vx, vy, vw, vh);
    const std::size_t pane = paneAt(x);
    int x0 = 0, x1 = 0;
    paneColumns(pane, static_cast<int>(vw), x0, x1);
    probe_.placed = false;
    probeAt(pane, x - x0, y);
    if (probe_.result.hit) {  // the object clicked is the one the panel opens
        const Scene& s = panes_[pane].scene;
        const std::size_t obj = static_cast<std::size_t>(probe_.result.object);
        if (obj < s.objects.size()) selectedObject_ = static_cast<int>(s.objects[obj].source);
    }
}

void App::probeAt(std::size_t pane, int x, int y) {
    float vx, vy, vw, vh;
    viewRect(vx, vy, vw, vh);
    int x0 = 0, x1 = 0;
    paneColumns(pane, static_cast<int>(vw), x0, x1);
    probe_.open = true;
    probe_.x = x;
    probe_.y = y;
    probe_.pane = static_cast<int>(pane);
    probe_.panes = panes_.generation();
    probe_.version = doc_.version();
    probe_.error.clear();
    try {
        Pane& p = panes_[pane];
        panes_.updateScene(p, doc_, std::max(1, x1 - x0), static_cast<int>(vh));
        probe_.result = probePixel(p.scene, probe_.x, probe_.y);
        probe_.gouraud = gouraudSpecular(p.scene, probe_.result);
        probe_.json = probeToJson(probe_.result);
        fonts_.want(probe_.result.material);  // a pane's own scene may name its materials in any script
        if (probe_.result.texture) fonts_.want(probe_.result.texture->name);
    } catch (const std::exception& e) {
        probe_.result = ProbeResult();
        probe_.gouraud.reset();
        probe_.error = e.what();
        probe_.json = Json();
    }
}

// The probe says what the pixel shows now: after a split or a figure changed the panes, the same
// pane's same pixel is probed again (closed where that pane or pixel is gone); after an edit,
// once the input that made it has stopped (a drag probes once, when it ends).
void App::refreshProbe() {
    if (!probe_.open) return;
    const bool panesChanged = probe_.panes != panes_.generation();
    if (!panesChanged && (probe_.version == doc_.version() || interacting())) return;
    float vx, vy, vw, vh;
    viewRect(vx, vy, vw, vh);
    const std::size_t pane = static_cast<std::size_t>(probe_.pane);
    int x0 = 0, x1 = 0;
    if (pane < panes_.size()) paneColumns(pane, static_cast<int>(vw), x0, x1);
    if (pane >= panes_.size() || probe_.x >= x1 - x0 || probe_.y >= static_cast<int>(vh)) {
        probe_.open = false;
        return;
    }
    probeAt(pane, probe_.x, probe_.y);
}

// --- input in the view -------------------------------------------------------------------------

// The mouse's edits go to the document as the panel's do; a grabbed light is selected in the
// panel; a click asks the probe.
void App::apply(const SceneEdits& edits) {
    for (const SceneEdit& e : edits.all()) switch (e.kind) {
            case SceneEdit::Kind::Set: setValue(e.path, e.value); break;
            case SceneEdit::Kind::Erase: eraseValue(e.path); break;
            case SceneEdit::Kind::Append: appendValue(e.path, e.value); break;
        }
}

void App::apply(const ViewGesture& g) {
    apply(g.edits);
    if (g.light) selectedLight_ = static_cast<int>(*g.light);
    if (g.click) clickAt(g.click->first, g.click->second);
}

// --- the frame ---------------------------------------------------------------------------------

void App::frame() {
    wantSceneGlyphs();
    say(fonts_.beginFrame(static_cast<float>(opt_.fontSize)));
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    itemRects_.clear();  // noted again by the widgets drawn this frame

    // A drawn figure open when the language changed is drawn again in the new one.
    if (drawing_ && drawing_->language != i18n::language()) showDrawing(drawing_->figure);
    tourBottom_ = 0.0f;  // (set again by the tour's panel if it is drawn)
    panelMain();
    panelProbe();
    panelHelp();
    panelDrawing();
    codeWindow();
    modals();
    {
        float vx, vy, vw, vh;
        viewRect(vx, vy, vw, vh);
        apply(input_.handle(doc_.scene(), doc_.at("camera"), {vx, vy, vw, vh}, panes_, showMarkers_,
                            [&](Vec3 p, ImVec2& at, std::size_t pane) { return project(p, at, pane); }));
    }

    // Keyboard shortcuts (F1 lists them).
    ImGuiIO& io = ImGui::GetIO();
    if (!io.WantTextInput) {
        if (ImGui::IsKeyPressed(GLFW_KEY_F1)) showHelp_ = !showHelp_;
        for (const BackendSpec& b : backendTable())  // 1 gl, 2 cpu, 3 gl-fixed
            if (b.viewerKey > 0 && ImGui::IsKeyPressed(GLFW_KEY_0 + b.viewerKey)) backend_ = b.name;
        if (ImGui::IsKeyPressed(GLFW_KEY_R) && !originalCamera_.empty()) setValue("camera", Json::parse(originalCamera_));
        if (ImGui::IsKeyPressed(GLFW_KEY_M)) showMarkers_ = !showMarkers_;
        if (ImGui::IsKeyPressed(GLFW_KEY_P)) showPlots_ = !showPlots_;
        if (ImGui::IsKeyPressed(GLFW_KEY_L)) i18n::setLanguage(korean() ? Language::English : Language::Korean);
        if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_S)) {
            try {
                doc_.save(doc_.name());
                status_ = trf("saved {}", doc_.name());
            } catch (const std::exception& e) {
                status_ = e.what();
            }
        }
#ifndef __EMSCRIPTEN__  // a page is closed by the browser, not by itself
        if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_Q)) glfwSetWindowShouldClose(window_, GLFW_TRUE);
#endif
    }

    refreshProbe();
    tourCheck();
    {  // the window resized (the page's, a phone turned): the probe's window placed again
        int fw = 0, fh = 0;
        glfwGetFramebufferSize(window_, &fw, &fh);
        if (fw != lastSize_[0] || fh != lastSize_[1]) probe_.placed = false;
        lastSize_[0] = fw, lastSize_[1] = fh;
    }
    // The panes: drawn again only when something changed.
    float vx, vy, vw, vh;
    viewRect(vx, vy, vw, vh);
    // Interactively the cpu backend draws off this thread; scripts and --bench see each frame drawn.
#ifdef __EMSCRIPTEN__
    const bool background = false;  // the page has one thread
#else
    const bool background = (!script_.given() || scriptBackground_) && opt_.bench.empty();
#endif
    panes_.draw(doc_, backend_, static_cast<int>(vw), static_cast<int>(vh), interacting(), forceDraw_, compatContext_, background);
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, fw, fh);
    glDisable(GL_SCISSOR_TEST);
    // No clear of the view: the panes cover it and the panel the left (on llvmpipe a clear of
    // the window costs as much as drawing a simple scene); only the bars beside or above and
    // below a view of another aspect.
#ifdef SHADELAB_GLES
    // WebGL clears the canvas lazily after each frame is shown, at the first clear or draw after
    // (Chromium: not at a blit, which the clear would then wipe): clear it first.
    glClearColor(0.11f, 0.11f, 0.13f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
#endif
    {
        float bx, by, bw, bh;
        viewRect(bx, by, bw, bh);
        glEnable(GL_SCISSOR_TEST);
        glClearColor(0.11f, 0.11f, 0.13f, 1.0f);
        const int X = static_cast<int>(bx), Y = static_cast<int>(by), Wv = static_cast<int>(bw), Hv = static_cast<int>(bh);
        const int panel = static_cast<int>(panelSpace());
        const int bars[4][4] = {{panel, 0, X - panel, fh}, {X + Wv, 0, fw - X - Wv, fh}, {X, 0, Wv, fh - Y - Hv}, {X, fh - Y, Wv, Y}};
        for (const auto& b : bars)
            if (b[2] > 0 && b[3] > 0) {
                glScissor(b[0], b[1], b[2], b[3]);
                glClear(GL_COLOR_BUFFER_BIT);
            }
        glDisable(GL_SCISSOR_TEST);
    }
    panes_.blit(static_cast<int>(vx), fh - static_cast<int>(vy) - static_cast<int>(vh), static_cast<int>(vw), static_cast<int>(vh));
    for (auto it = captures_.begin(); it != captures_.end();)
        if (it->viewportOnly) {  // the 3D view alone, before any overlay
            writePngAtomic(it->path, readPixels(static_cast<int>(vx), static_cast<int>(vy), static_cast<int>(vw), static_cast<int>(vh)));
            it = captures_.erase(it);
        } else {
            ++it;
        }

    overlays();
    ImGui::Render();
    say(fonts_.checkDrawn());
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    for (const Capture& c : captures_) writePngAtomic(c.path, readPixels(0, 0, fw, fh));  // the whole window
    captures_.clear();
    glfwSwapBuffers(window_);
    ++framesDrawn_;
    const auto now = Clock::now();
    frameMs_ = std::chrono::duration<double, std::milli>(now - lastFrame_).count();
    lastFrame_ = now;
}

// --- what the page reads ----------------------------------------------------------------------

void App::noteItem(const std::string& key) {
    const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    itemRects_[key] = {a.x, a.y, b.x - a.x, b.y - a.y};
}

Json App::itemRectJson(const std::string& key) const {
    const auto it = itemRects_.find(key);
    if (it == itemRects_.end()) return nullptr;
    return {{"x", it->second[0]}, {"y", it->second[1]}, {"w", it->second[2]}, {"h", it->second[3]}};
}

Json App::viewRectJson() const {
    float x, y, w, h;
    viewRect(x, y, w, h);
    return {{"x", x}, {"y", y}, {"w", w}, {"h", h}};
}

std::string App::sceneJson() const { return doc_.text(saveSize()); }

double App::lastPaneMs() const { return panes_.lastMs(); }

Json App::panelRectJson() const {
    if (panelFolded() && !panelShown_) return nullptr;
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    const float top = panelFolded() ? 40.0f : 0.0f;
    return {{"x", 0}, {"y", top}, {"w", std::min(panelWidth_, static_cast<float>(fw))}, {"h", static_cast<float>(fh) - top}};
}

int App::tracedSamples() const {
    int fewest = -1;
    for (const Pane& p : panes_)
        if (p.trace) fewest = fewest < 0 ? p.samples : std::min(fewest, p.samples);
    return std::max(fewest, 0);
}

// --- run ---------------------------------------------------------------------------------------

namespace {

// Runs f, which returns an exit code; an error out of it is said on stderr and becomes one (2
// for bad input, 1 for anything else).
template <class F>
int exitCodeOf(F&& f) {
    try {
        return f();
    } catch (const InputError& e) {
        std::fprintf(stderr, "shadelab-view: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "shadelab-view: %s\n", e.what());
        return 1;
    }
}

}  // namespace

// Without --backend: gl, or cpu where the window's OpenGL is drawn in software (Mesa's llvmpipe
// and softpipe, SwiftShader): there the CPU renderer draws the same image several times as fast
// (lights.json at 1280 × 720: 75.7 frames/s on cpu, 23.4 on gl). Said in the status line. The
// page keeps gl: its cpu is WebAssembly on one thread.
std::string App::startBackend() {
#ifdef __EMSCRIPTEN__
    return "gl";
#else
    const auto* name = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const std::string renderer = name ? name : "";
    const bool software = std::any_of(std::begin(kSoftwareRenderers), std::end(kSoftwareRenderers),
                                      [&](const char* r) { return renderer.find(r) != std::string::npos; });
    if (!software) return "gl";
    status_ = trf("{} draws OpenGL in software here: the view starts on cpu, the faster renderer of the same image (key 1: gl)", renderer);
    return "cpu";
#endif
}

int App::run() {
    int code = start();
    if (code < 0)
        code = exitCodeOf([&] {
            while (step()) {
            }
            return exitCode_;
        });
    return finish(code);
}

int App::start() {
    // --language (the page: ?lang=), else the environment as gettext reads it (LANGUAGE, LC_ALL,
    // LC_MESSAGES, LANG; in the browser, its language).
    const std::optional<Language> asked = opt_.language.empty() ? std::nullopt : i18n::parseLanguage(opt_.language);
    i18n::setLanguage(asked.value_or(i18n::languageFromEnvironment()));
    panelWidth_ = std::round(470.0f * static_cast<float>(opt_.fontSize) / 17.0f);
    if (!opt_.script.empty() && !script_.read(opt_.script)) {
        std::fprintf(stderr, "shadelab-view: %s\n", trf("{}: cannot read the script", opt_.script).c_str());
        return 2;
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
        const std::string why = display && *display ? trf("DISPLAY={} cannot be opened or offers no OpenGL 3.3", display) : tr("DISPLAY is not set");
        std::fprintf(stderr, "shadelab-view: %s\n",
                     trf("no display to open a window on ({}); the CLI renders without one: shadelab render SCENE", why).c_str());
        glfwTerminate();
        return 1;
    }
    windowOpen_ = true;
    backend_ = opt_.backend.empty() ? startBackend() : opt_.backend;
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini next to the user's files
    ImGui::StyleColorsDark();
    ImGui::GetStyle().WindowRounding = 4.0f;
    // Plain (not anti-aliased) lines and fills: a third fewer triangles to blend on llvmpipe.
    ImGui::GetStyle().AntiAliasedLines = false;
    ImGui::GetStyle().AntiAliasedFill = false;
    fontNote_ = fonts_.load();
    ImGui_ImplGlfw_InitForOpenGL(window_, true);
#ifdef SHADELAB_GLES
    // Emscripten 3.1.6's GLFW passes the browser's wheel deltas as they are (pixels, positive
    // down); GLFW's are steps, positive up (100 pixels a step, as emscripten's own GLFW 2 path).
    glfwSetScrollCallback(window_, [](GLFWwindow* w, double x, double y) { ImGui_ImplGlfw_ScrollCallback(w, -x / 100.0, -y / 100.0); });
    ImGui_ImplOpenGL3_Init("#version 300 es");
#else
    ImGui_ImplOpenGL3_Init(compatContext_ ? "#version 130" : "#version 330");
#endif
    if (std::string why = presets_.load(opt_.scenesDir, opt_.galleryDir); !why.empty()) status_ = std::move(why);
    for (const std::string& t : presets_.texts()) fonts_.want(t);
    if (!opt_.figure.empty()) {
        const std::optional<std::size_t> it = presets_.find(opt_.figure);
        if (!it) {
#ifdef __EMSCRIPTEN__
            // The page (?figure=): it opens with its default scene and says why in the status line.
            std::printf("shadelab: %s\n", trf("figure={}: no gallery figure has that number", opt_.figure).c_str());
            status_ = trf("no gallery figure is numbered {}", opt_.figure);
#else
            std::fprintf(stderr, "shadelab-view: %s\n", trf("--figure {}: no gallery figure has that number", opt_.figure).c_str());
            return 2;
#endif
        } else {
            openFigure(*it);
        }
    }
    if (!opt_.tour.empty()) {
        try {
            openTour(opt_.tour, opt_.tourStep > 0 ? std::optional<std::size_t>(opt_.tourStep - 1) : std::nullopt);
        } catch (const InputError& e) {
#ifdef __EMSCRIPTEN__
            std::printf("shadelab: %s\n", e.what());
            status_ = e.what();
#else
            std::fprintf(stderr, "shadelab-view: %s\n", e.what());
            return 2;
#endif
        }
    }
    if (!opt_.bench.empty()) return exitCodeOf([&] { return bench(); });
    return -1;
}

bool App::step() {
    if (exitCode_ >= 0) return false;
    const bool scripted = script_.given();
    const bool busy = scripted || settle_ > 0 || input_.dragging() || pending_ != Pending::None || panes_.previewShown();
    const bool refining = panes_.refining();  // a path-traced pane's next pass is coming
#ifdef __EMSCRIPTEN__
    // The page calls this once per animation frame; the browser delivers the events between.
    // Idle, nothing is drawn: the canvas keeps the last frame.
    if (!busy && !refining) return true;
    if (settle_ > 0) --settle_;
#else
    if (busy) {
        glfwPollEvents();
        if (settle_ > 0) --settle_;
    } else {
        // Idle: nothing to draw until an event (or a second). A pane's thread finishing a frame
        // or a path-traced pass posts one, so each is shown as it comes and nothing in between
        // takes the tracer's cores (a quarter of a second at most, should a wake be missed).
        glfwWaitEventsTimeout(refining ? 0.25 : 1.0);
    }
#endif
    if (glfwWindowShouldClose(window_)) {
        glfwSetWindowShouldClose(window_, GLFW_FALSE);
        if (doc_.modified() && !scripted) pending_ = Pending::Quit;
        else exitCode_ = 0;
    }
    if (scripted && !scriptStep() && captures_.empty()) {
        frame();  // the last command's frame
        exitCode_ = 0;
        return false;
    }
    frame();
#ifndef __EMSCRIPTEN__
    // The window's title says whether there is something to save, as an editor's does.
    if (doc_.modified() != titleModified_) {
        titleModified_ = doc_.modified();
        glfwSetWindowTitle(window_, titleModified_ ? "shadelab-view *" : "shadelab-view");
    }
#endif
    return exitCode_ < 0;
}

int App::finish(int code) {
    // A msgid shown in Korean that the catalogue lacks (a string that went through tr() without
    // being marked): the tests fail on any.
    if (const std::vector<std::string> missing = i18n::untranslated(); !missing.empty()) {
        std::string all;
        for (const auto& s : missing) all += "\n  " + s;
        std::fprintf(stderr, "shadelab-view: %s%s\n", tr("untranslated into Korean:"), all.c_str());
    }
    if (!windowOpen_) return code;
    panes_.clear();  // the panes' threads joined (no wake after GLFW is gone), GL objects while the context is current
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    glfwDestroyWindow(window_);
    glfwTerminate();
    windowOpen_ = false;
    return code;
}

int run(const Options& options) {
    App app(options);
    return app.run();
}

}  // namespace shadelab::view
