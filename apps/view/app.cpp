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
#if defined(SHADELAB_WITH_GALLERY) || defined(__EMSCRIPTEN__)
#define SHADELAB_FIGURE_PRESETS 1  // the gallery's manifest reader is built in
#include <shadelab/gallery_manifest.h>
#endif
#include <shadelab/detail/keep_loaded.h>

namespace shadelab::view {

namespace fs = std::filesystem;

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

namespace {

std::vector<unsigned char> readFile(const char* path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return {};
    return std::vector<unsigned char>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string utf8(std::uint32_t cp) {
    std::string s;
    if (cp < 0x80) {
        s += static_cast<char>(cp);
    } else if (cp < 0x800) {
        s += static_cast<char>(0xC0 | (cp >> 6));
        s += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
        s += static_cast<char>(0xE0 | (cp >> 12));
        s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
        s += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
        s += static_cast<char>(0xF0 | (cp >> 18));
        s += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
        s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
        s += static_cast<char>(0x80 | (cp & 0x3F));
    }
    return s;
}

}  // namespace

// The fonts: DejaVu Sans for Latin, Greek and symbols, Noto Sans CJK KR merged in for Korean,
// each file read once; the atlas (buildFonts) holds the characters of every text the viewer can
// show, not all 11,172 Hangul syllables (a large atlas).
void App::loadFonts() {
#ifdef __EMSCRIPTEN__
    // The page's own: subsets of the same two fonts made at build time (cmake/WebPage.cmake), the
    // Korean one a plain OpenType file.
    latinFont_ = readFile("/share/shadelab/fonts/latin.ttf");
    cjkFont_ = readFile("/share/shadelab/fonts/korean.otf");
#else
    latinFont_ = readFile("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf");
    cjkFont_ = readFile("/usr/share/fonts/opentype/noto/NotoSansCJK-Regular.ttc");
#endif
    if (cjkFont_.empty()) {
        fontNote_ = tr("no CJK font (fonts-noto-cjk): Korean labels fall back to ImGui's font");
        std::fprintf(stderr, "shadelab-view: %s\n", fontNote_.c_str());
    }
    // All of the catalogue's Korean (the language changes at any time, and a message may come
    // from any part of the library), and the menu's name of the language.
    for (const std::string_view t : i18n::translations(Language::Korean)) glyphs_.add(t);
    glyphs_.add("한국어");
    fontsStale_ = true;  // built before the first frame
}

void App::wantGlyphs(std::string_view text) {
    if (glyphs_.add(text)) fontsStale_ = true;
}

// What an opened scene brings: its file's name, its materials' names; and the status line (a
// message may quote a path).
void App::wantSceneGlyphs() {
    if (glyphsVersion_ != doc_.version()) {
        glyphsVersion_ = doc_.version();
        wantGlyphs(doc_.name());
        wantGlyphs(pathField_);
        for (const Object& o : doc_.scene().objects) wantGlyphs(o.materialName);
        if (const Json* mats = doc_.at("materials"); mats && mats->is_object())
            for (auto m = mats->begin(); m != mats->end(); ++m) wantGlyphs(m.key());
    }
    if (glyphsStatus_ != status_) {
        glyphsStatus_ = status_;
        wantGlyphs(status_);
    }
    for (const Pane& p : panes_) wantGlyphs(p.error);
    wantGlyphs(probe_.error);
}

// A character drawn that the atlas has no glyph for is drawn as ImGui's fallback glyph (U+FFFD):
// looked for in what the frame drew (a glyph is a quad, its first two corners at the glyph's
// top-left and top-right in the atlas), and said once, on stderr and in the status line.
void App::checkDrawnGlyphs() {
    if (fallbackSaid_) return;
    const ImFontGlyph* g = ImGui::GetIO().Fonts->Fonts[0]->FallbackGlyph;
    const ImDrawData* dd = ImGui::GetDrawData();
    if (!g || !g->Visible || !dd) return;
    for (int n = 0; n < dd->CmdListsCount; ++n) {
        const ImVector<ImDrawVert>& v = dd->CmdLists[n]->VtxBuffer;
        for (int i = 0; i + 1 < v.Size; ++i)
            if (v[i].uv.x == g->U0 && v[i].uv.y == g->V0 && v[i + 1].uv.x == g->U1 && v[i + 1].uv.y == g->V0) {
                fallbackSaid_ = true;
                const std::string said = tr("a character with no glyph in the fonts was drawn as a replacement mark");
                std::fprintf(stderr, "shadelab-view: %s\n", said.c_str());
                status_ += status_.empty() ? said : "\n" + said;
                return;
            }
    }
}

// The atlas, from the characters wanted (ImGui 1.86: cleared, the fonts added, built, and the GL
// font texture made again); a character no font has is said once, on stderr and in the status line.
void App::buildFonts() {
    fontsStale_ = false;
    ImGuiIO& io = ImGui::GetIO();
    const float size = static_cast<float>(opt_.fontSize);
    // Latin-1, Greek (α σ θ), punctuation (— …), super- and subscripts (ⁿ), arrows and maths
    // (→ Σ ×), shapes; then every character wanted.
    static const ImWchar symbols[] = {0x0370, 0x03FF, 0x2000, 0x206F, 0x2070, 0x209F, 0x2190, 0x21FF, 0x2200, 0x22FF, 0x25A0, 0x25FF, 0};
    ImFontGlyphRangesBuilder b;
    b.AddRanges(io.Fonts->GetGlyphRangesDefault());
    b.AddRanges(symbols);
    for (const std::uint32_t cp : glyphs_.all())
        if (cp <= IM_UNICODE_CODEPOINT_MAX) b.AddChar(static_cast<ImWchar>(cp));
    b.AddChar(static_cast<ImWchar>(IM_UNICODE_CODEPOINT_INVALID));  // U+FFFD: ImGui's fallback glyph, which checkDrawnGlyphs looks for
    fontRanges_.clear();
    b.BuildRanges(&fontRanges_);
    io.Fonts->Clear();
    if (!latinFont_.empty()) {
        ImFontConfig cfg;
        cfg.FontDataOwnedByAtlas = false;  // read once, kept by the App
        io.Fonts->AddFontFromMemoryTTF(latinFont_.data(), static_cast<int>(latinFont_.size()), size, &cfg, fontRanges_.Data);
    } else {
        io.Fonts->AddFontDefault();
    }
    if (!cjkFont_.empty()) {
        ImFontConfig cfg;
        cfg.MergeMode = true;
        cfg.FontDataOwnedByAtlas = false;
#ifndef __EMSCRIPTEN__
        cfg.FontNo = 1;  // the .ttc's Korean face (Noto Sans CJK KR)
#endif
        // Noto CJK draws smaller than DejaVu at one size.
        io.Fonts->AddFontFromMemoryTTF(cjkFont_.data(), static_cast<int>(cjkFont_.size()), size * 1.08f, &cfg, fontRanges_.Data);
    }
    io.Fonts->Build();
    if (fontTexture_) {  // after the first frame: the texture the GL backend made is made again
        ImGui_ImplOpenGL3_DestroyFontsTexture();
        ImGui_ImplOpenGL3_CreateFontsTexture();
        fontNearest_ = false;
    }
    // Every character wanted must have a glyph: say which have none, once.
    const ImFont* font = io.Fonts->Fonts[0];
    std::string chars;
    int count = 0;
    for (const std::uint32_t cp : glyphs_.all()) {
        if (missingGlyphs_.count(cp)) continue;
        if (cp <= IM_UNICODE_CODEPOINT_MAX && font->FindGlyphNoFallback(static_cast<ImWchar>(cp))) continue;
        missingGlyphs_.insert(cp);
        if (++count <= 40) chars += fmt::format("{}{} (U+{:04X})", chars.empty() ? "" : ", ", utf8(cp), cp);
    }
    if (count == 0) return;
    if (count > 40) chars += trf(" and {} more", count - 40);
    const std::string said = trf("characters with no glyph in the fonts: {}", chars);
    std::fprintf(stderr, "shadelab-view: %s\n", said.c_str());
    status_ += status_.empty() ? said : "\n" + said;
}

void App::loadPresets() {
    if (!opt_.scenesDir.empty() && fs::is_directory(opt_.scenesDir))
        for (const auto& e : fs::directory_iterator(opt_.scenesDir))
            if (e.path().extension() == ".json") demoScenes_.push_back(e.path().string());
    std::sort(demoScenes_.begin(), demoScenes_.end());
#ifdef SHADELAB_FIGURE_PRESETS
    const std::string manifest = opt_.galleryDir + "/figures.json";
    if (opt_.galleryDir.empty() || !fs::exists(manifest)) return;
    try {
        // The gallery's own reader: the same figures, checked the same way (located errors).
        const gallery::Manifest m = gallery::readManifest(manifest);
        for (const gallery::FigureSpec& spec : m.figures)
            for (std::size_t n = 0; n < spec.numbers.size(); ++n) {
                Figure fig;
                fig.number = spec.numbers[n];
                for (const std::string& num : spec.numbers) fig.numbers += (fig.numbers.empty() ? "" : ", ") + num;
                // A number of a group has its own title (titles_en, titles_ko), and its own
                // panels' captions, else the figure's.
                const bool grouped = spec.numbers.size() > 1;
                fig.title = gallery::numberTitle(spec, fig.number, Language::English);
                fig.titleKo = gallery::numberTitle(spec, fig.number, Language::Korean);
                std::string ownEn, ownKo;
                if (grouped)
                    for (const gallery::PanelSpec& p : spec.panels)
                        if (p.figure == fig.number) {
                            if (!p.captionEn.empty()) ownEn += (ownEn.empty() ? "" : " ") + p.captionEn;
                            if (!p.captionKo.empty()) ownKo += (ownKo.empty() ? "" : " ") + p.captionKo;
                        }
                fig.captionEn = !ownEn.empty() ? ownEn : spec.captionEn;
                fig.captionKo = !ownKo.empty() ? ownKo : spec.captionKo;
                fig.explainEn = spec.explain;
                fig.explainKo = spec.explainKo;
                if (!spec.scene.empty()) fig.scene = opt_.galleryDir + "/" + spec.scene;
                // The panels tagged with this number; a number drawn by plots alone (or a figure
                // whose panels are not tagged) gets all of them.
                for (int pass = 0; pass < 2 && fig.panels.empty(); ++pass)
                    for (const gallery::PanelSpec& p : spec.panels)
                        if (pass == 1 || p.figure == fig.number)
                            fig.panels.push_back({p.label, p.labelKo, p.scene.empty() ? "" : opt_.galleryDir + "/" + p.scene, p.sets});
                // Their characters, for the font.
                for (const std::string* t : {&fig.title, &fig.titleKo, &fig.captionEn, &fig.captionKo, &fig.explainEn, &fig.explainKo})
                    wantGlyphs(*t);
                for (const Figure::Panel& p : fig.panels) {
                    wantGlyphs(p.label);
                    wantGlyphs(p.labelKo);
                }
                figures_.push_back(std::move(fig));
            }
    } catch (const std::exception& e) {
        status_ = e.what();
    }
#endif  // without the gallery library: no figure presets
}

std::optional<std::size_t> App::findFigure(const std::string& number) const {
    for (std::size_t i = 0; i < figures_.size(); ++i)
        if (figures_[i].number == number) return i;
    return std::nullopt;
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
        else if (const BackendSpec* b = findBackend(w); b && b->live) p.backend = w;
        else throw InputError(trf("split: '{}' is not a shading method ({}), a reflection model ({}) or a renderer ({})", w,
                                  nameList<ShadingMode>(), nameList<ReflectionModel>(), backendList(true)));
        panes.push_back(std::move(p));
    }
    if (panes.empty()) panes.resize(1);
    panes_ = std::move(panes);
    dividers_.clear();
    for (std::size_t i = 1; i < panes_.size(); ++i) dividers_.push_back(static_cast<float>(i) / static_cast<float>(panes_.size()));
    splitWords_.clear();
    for (const Pane& p : panes_)
        if (!p.label.empty()) splitWords_.push_back(p.label);
    figure_.reset();
}

// What the Split view box says: the split's words ("flat | gouraud | phong", in Korean the
// chapter's words), the figure open, or that there is none.
std::string App::splitLabel() const {
    if (figure_) return trf("figure {}", figures_[*figure_].number);
    if (splitWords_.empty()) return tr("off");
    std::string out;
    for (const Pane& p : panes_) out += (out.empty() ? "" : " | ") + paneLabel(p);
    return out;
}

// A pane's name: a figure's panel label in the UI's language, or a split's word (a shading
// method or reflection model as the menus name it, a renderer as it is).
std::string App::paneLabel(const Pane& p) const {
    if (p.shading) return korean() ? displayName(*p.shading) : p.label;
    if (p.reflection) return korean() ? displayName(*p.reflection) : p.label;
    return korean() && !p.labelKo.empty() ? p.labelKo : p.label;
}

void App::openFigure(std::size_t index) {
    const Figure& f = figures_.at(index);
    if (f.scene.empty()) {  // a drawing: shown over the current scene, which stays
        showDrawing(index);
        return;
    }
    openScene(f.scene);
    if (pending_ != Pending::None) return;
    closeDrawing();
    std::vector<Pane> panes;
    for (const Figure::Panel& fp : f.panels) {
        Pane p;
        p.label = fp.label;
        p.labelKo = fp.labelKo;
        for (const std::string& s : fp.sets) p.sets.push_back(parseOverride(s));
        if (!fp.scene.empty()) {
            try {
                auto own = std::make_shared<SceneDocument>();
                own->openFile(fp.scene);
                p.own = std::move(own);
            } catch (const std::exception& e) {
                p.error = e.what();
            }
        }
        panes.push_back(std::move(p));
        if (panes.size() == 4) break;  // at most four side by side
    }
    if (panes.empty()) panes.resize(1);
    panes_ = std::move(panes);
    dividers_.clear();
    for (std::size_t i = 1; i < panes_.size(); ++i) dividers_.push_back(static_cast<float>(i) / static_cast<float>(panes_.size()));
    splitWords_.clear();
    figure_ = index;
}

// The gallery draws the figure (its diagrams and plots, with cairo and pango) in the UI's
// language, in memory (drawFigure); where it draws none in that language, the English. The page
// has no cairo: there the gallery drew these figures when the page was built, and they are read
// from its folder (fig10-01.ko.png, else fig10-01.png).
void App::showDrawing(std::size_t index) {
    const Figure& f = figures_.at(index);
    closeDrawing();
#ifdef SHADELAB_FIGURE_PRESETS
    const Language lang = i18n::language();
    try {
        Drawing d;
        d.figure = index;
        d.language = lang;
#ifdef __EMSCRIPTEN__
        const fs::path dir = opt_.drawingsDir;
        auto drawn = [&](Language l) { return dir / figureFileName(f.number, l); };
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
        d.image = drawFigure(go, f.number, lang);
#endif
        drawing_ = std::move(d);
        status_ = trf("figure {}: a drawing of the chapter, nothing to light", f.number);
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
    if (p.own) {
        if (p.sceneVersion == 0) {  // read once: the main document's edits do not reach it
            p.own->readWith(p.sets, p.scene, p.cache);
            p.sceneVersion = 1;
        }
    } else if (p.sceneVersion != doc_.version()) {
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
        if (backend == "gl-fixed" && !compatContext_) throw IoError(tr("gl-fixed needs a compatibility GL context, which this display does not offer"));
        s->renderer = makeRenderer(backend, ro);
    }
    return *s;
}

// While the user drags (the camera, a light, a slider) or turns the wheel, a pane whose last
// full-size frame took longer than kPreviewMs is drawn at 1/d of its size in each direction,
// d = ⌈√(ms / kPreviewMs)⌉ ≤ 4, and scaled up; the full-size frame follows when the input
// stops. Scripts and captures always see full-size frames.
constexpr double kPreviewMs = 33.0;

bool App::interacting() const {
    if (benchPreview_) return true;
    if (!script_.empty() || !opt_.bench.empty()) return false;
    return drag_ != Drag::None || ImGui::IsAnyItemActive() || Clock::now() - lastWheel_ < std::chrono::milliseconds(300);
}

bool App::previewShown() const {
    return std::any_of(panes_.begin(), panes_.end(), [](const Pane& p) { return p.divisor > 1; });
}

void App::drawPanes(bool force) {
    float vx, vy, vw, vh;
    viewRect(vx, vy, vw, vh);
    const int W = static_cast<int>(vw), H = static_cast<int>(vh);
    const bool live = interacting();
    for (std::size_t i = 0; i < panes_.size(); ++i) {
        Pane& p = panes_[i];
        const std::string backend = p.backend.empty() ? backend_ : p.backend;
        int x0 = 0, x1 = W;
        paneColumns(i, W, x0, x1);
        const int PW = std::max(1, x1 - x0);
        const bool stale = p.version != doc_.version() || p.w != PW || p.h != H || p.drawnBackend != backend;
        if (!force && !stale && !(p.divisor > 1 && !live)) continue;
        const int divisor =
            live && p.fullMs > kPreviewMs ? std::min(4, static_cast<int>(std::ceil(std::sqrt(p.fullMs / kPreviewMs)))) : 1;
        const int DW = std::max(1, PW / divisor), DH = std::max(1, H / divisor);
        const auto t0 = Clock::now();
        p.error.clear();
        try {
            updateScene(p, PW, H);
            Surface& s = surface(i, backend);
            checkDrawable(backend, p.scene);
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
            if (backend == "cpu") {
                s.renderer->render(p.scene, s.image);
                if (!s.texture || s.w != DW || s.h != DH) {
                    if (!s.texture) glGenTextures(1, &s.texture);
                    glBindTexture(GL_TEXTURE_2D, s.texture);
                    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, DW, DH, 0, GL_RGB, GL_UNSIGNED_BYTE, nullptr);
                    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
                    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
                    if (!s.fbo) glGenFramebuffers(1, &s.fbo);
                    glBindFramebuffer(GL_FRAMEBUFFER, s.fbo);
                    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, s.texture, 0);
                    s.w = DW;
                    s.h = DH;
                }
                glBindTexture(GL_TEXTURE_2D, s.texture);
                glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
                glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, DW, DH, GL_RGB, GL_UNSIGNED_BYTE, s.image.rgb.data());
            } else {
                s.renderer->draw(p.scene);
                s.w = DW;
                s.h = DH;
            }
        } catch (const std::exception& e) {
            p.error = e.what();
        }
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        p.ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        if (divisor == 1) p.fullMs = p.ms;
        p.divisor = divisor;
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
    // The CPU image's row 0 is its top: its texture is read upside down. A preview is scaled up.
    const GLenum filter = p.divisor > 1 ? GL_LINEAR : GL_NEAREST;
    if (cpu) glBlitFramebuffer(0, s.h, s.w, 0, vx + x0, dy0, vx + x1, dy0 + p.h, GL_COLOR_BUFFER_BIT, filter);
    else glBlitFramebuffer(0, 0, s.w, s.h, vx + x0, dy0, vx + x1, dy0 + p.h, GL_COLOR_BUFFER_BIT, filter);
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
    const Camera& c = paneScene(std::min(pane, panes_.size() - 1)).camera;
    const Vec4 clip = projectionMatrix(c, pw / vh) * viewMatrix(c) * Vec4(p, 1.0f);
    if (clip.w <= 1e-6f) return false;
    const float nx = clip.x / clip.w, ny = clip.y / clip.w;
    out = ImVec2(vx + static_cast<float>(x0) + (nx * 0.5f + 0.5f) * pw, vy + (1.0f - (ny * 0.5f + 0.5f)) * vh);
    return true;
}

const Scene& App::paneScene(std::size_t i) const {
    const Pane& p = panes_.at(i);
    return p.w > 0 && (p.own || p.sceneVersion == doc_.version()) ? p.scene : doc_.scene();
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
        wantGlyphs(probe_.result.material);  // a pane's own scene may name its materials in any script
        if (probe_.result.texture) wantGlyphs(probe_.result.texture->name);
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
            lastWheel_ = Clock::now();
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
    wantSceneGlyphs();
    if (fontsStale_) buildFonts();  // between frames: a new scene or figure brought characters the atlas lacks
    ImGui_ImplOpenGL3_NewFrame();
    fontTexture_ = true;
    if (!fontNearest_ && ImGui::GetIO().Fonts->TexID) {
        // Text is drawn at the atlas's own size on whole pixels: nearest sampling gives the same
        // pixels as bilinear, and on llvmpipe costs less for every fragment of the panels.
        glBindTexture(GL_TEXTURE_2D, static_cast<GLuint>(reinterpret_cast<std::intptr_t>(ImGui::GetIO().Fonts->TexID)));
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        fontNearest_ = true;
    }
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    itemRects_.clear();  // noted again by the widgets drawn this frame

    // A drawn figure open when the language changed is drawn again in the new one.
    if (drawing_ && drawing_->language != i18n::language()) showDrawing(drawing_->figure);
    panelMain();
    panelProbe();
    panelHelp();
    panelDrawing();
    modals();
    handleViewInput();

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
    checkDrawnGlyphs();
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

double App::lastPaneMs() const {
    double ms = 0.0;
    for (const Pane& p : panes_) ms += p.ms;
    return ms;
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
    backend_ = opt_.backend;
    panelWidth_ = std::round(470.0f * static_cast<float>(opt_.fontSize) / 17.0f);
    if (!opt_.script.empty()) {
        std::ifstream in(opt_.script);
        if (!in) {
            std::fprintf(stderr, "shadelab-view: %s\n", trf("{}: cannot read the script", opt_.script).c_str());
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
        const std::string why = display && *display ? trf("DISPLAY={} cannot be opened or offers no OpenGL 3.3", display) : tr("DISPLAY is not set");
        std::fprintf(stderr, "shadelab-view: %s\n",
                     trf("no display to open a window on ({}); the CLI renders without one: shadelab render SCENE", why).c_str());
        glfwTerminate();
        return 1;
    }
    windowOpen_ = true;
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
#ifdef SHADELAB_GLES
    // Emscripten 3.1.6's GLFW passes the browser's wheel deltas as they are (pixels, positive
    // down); GLFW's are steps, positive up (100 pixels a step, as emscripten's own GLFW 2 path).
    glfwSetScrollCallback(window_, [](GLFWwindow* w, double x, double y) { ImGui_ImplGlfw_ScrollCallback(w, -x / 100.0, -y / 100.0); });
    ImGui_ImplOpenGL3_Init("#version 300 es");
#else
    ImGui_ImplOpenGL3_Init(compatContext_ ? "#version 130" : "#version 330");
#endif
    loadPresets();
    if (!opt_.figure.empty()) {
        const std::optional<std::size_t> it = findFigure(opt_.figure);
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
    if (!opt_.bench.empty()) return exitCodeOf([&] { return bench(); });
    return -1;
}

bool App::step() {
    if (exitCode_ >= 0) return false;
    const bool scripted = !script_.empty();
    const bool busy = scripted || settle_ > 0 || drag_ != Drag::None || pending_ != Pending::None || previewShown();
#ifdef __EMSCRIPTEN__
    // The page calls this once per animation frame; the browser delivers the events between.
    // Idle, nothing is drawn: the canvas keeps the last frame.
    if (!busy) return true;
    if (settle_ > 0) --settle_;
#else
    if (busy) {
        glfwPollEvents();
        if (settle_ > 0) --settle_;
    } else {
        glfwWaitEventsTimeout(1.0);  // idle: nothing to draw until an event (or a second)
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
    surfaces_.clear();  // GL objects go while the context is current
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
