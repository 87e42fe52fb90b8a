// The browser build's shadelab-view: the same App on the page's canvas (WebGL 2), one step per
// animation frame, single-threaded (docs/web.md). The page passes its settings in the address
// (?lang=ko&figure=10-12&scene=lights.json&backend=cpu&size=960x540&tour=chapter10&step=3) and reads the viewer's state
// through the functions below (web/index.html; tests/web drives them in Chromium). The page's own
// words come from the same catalogue as the viewer's (shadelab_tr), in the viewer's language.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>

#include <emscripten.h>

#include <shadelab/backend.h>
#include <shadelab/i18n.h>

#include "app.h"
#include <shadelab/i18n_format.h>

namespace {

using shadelab::view::App;
using shadelab::tr;
using shadelab::trf;
namespace i18n = shadelab::i18n;

// The page's own text (web/index.html's data-msgid elements and its title): marked here for the
// catalogue, translated by shadelab_tr() when the page fills them in.
[[maybe_unused]] const char* const kPageTexts[] = {
    N_("shadelab — lighting and shading, live"),
    N_("The chapter's lighting and shading, live: drag to orbit, click a pixel to ask why it has its colour, drop a scene or model file "
       "on the picture (up to 100 MB)."),
};

std::unique_ptr<App> app;
std::string reply;  // what the last call below returned: valid until the next call

// A parameter of the page's address, or "".
std::string query(const char* name) {
    const std::string script = std::string("(new URLSearchParams(location.search)).get('") + name + "') || ''";
    return emscripten_run_script_string(script.c_str());
}

// The page's words follow the viewer's language (the Language box, the L key).
void pageLanguage() {
    static int shown = -1;
    const int now = static_cast<int>(i18n::language());
    if (now == shown) return;
    shown = now;
    emscripten_run_script("if (window.shadelabPageText) window.shadelabPageText();");
}

void step() {
    try {
        const bool more = app->step();
        pageLanguage();
        if (more) return;
        std::printf("shadelab: %s\n", trf("the viewer ended ({})", app->finish(app->exitCode())).c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "shadelab: %s\n", e.what());
    }
    emscripten_cancel_main_loop();
}

}  // namespace

extern "C" {

/// The probe panel's data (`shadelab probe --json` for the pixel clicked), or "" before a click.
EMSCRIPTEN_KEEPALIVE const char* shadelab_probe() {
    reply = app ? app->probeJson() : "";
    return reply.c_str();
}

/// The scene as shown, as a scene file (image.width/height: the view's size), for the CLI.
EMSCRIPTEN_KEEPALIVE const char* shadelab_scene() {
    reply = app ? app->sceneJson() : "";
    return reply.c_str();
}

/// Frames drawn, the view's rectangle on the canvas, the panel's (null while folded), the places of the widgets the test moves,
/// the status line, the last frame's drawing time of the panes, and the path-traced panes'
/// samples per pixel.
EMSCRIPTEN_KEEPALIVE const char* shadelab_state() {
    if (!app) return "{}";
    const shadelab::view::Json s = {{"frames", app->framesDrawn()},
                                    {"view", app->viewRectJson()},
                                    {"items", {{"shininess", app->itemRectJson("shininess")}, {"discard", app->itemRectJson("discard")},
                                               {"panel", app->itemRectJson("panel")}, {"tour", app->itemRectJson("tour")},
                                               {"tour.next", app->itemRectJson("tour.next")}, {"tour.back", app->itemRectJson("tour.back")},
                                               {"tour.show-task", app->itemRectJson("tour.show-task")},
                                               {"tour.show-question", app->itemRectJson("tour.show-question")}}},
                                    {"panel", app->panelRectJson()},
                                    {"status", app->status()},
                                    {"pane_ms", app->lastPaneMs()},
                                    {"samples", app->tracedSamples()}};
    reply = s.dump();
    return reply.c_str();
}

/// The tour's state (as a script's tour-state writes it), or "{}" without one open.
EMSCRIPTEN_KEEPALIVE const char* shadelab_tour_state() {
    reply = app && app->touring() ? app->tourStateJson().dump() : "{}";
    return reply.c_str();
}

/// The GL code window's program for the view as shown (GLSL: 1, fixed-function: 0 — which WebGL
/// has not, but the program is C for desktop GL either way), or what it cannot draw.
EMSCRIPTEN_KEEPALIVE const char* shadelab_gl_code(int glsl) {
    reply = app ? app->glCode(glsl != 0) : "";
    return reply.c_str();
}

/// The canvas follows the browser's window: w × h pixels for the panel and the view together.
EMSCRIPTEN_KEEPALIVE void shadelab_resize(int w, int h) {
    if (app) app->resize(w, h);
}

/// Where the path-traced panes stop: n samples per pixel (as a script's `samples N`).
EMSCRIPTEN_KEEPALIVE void shadelab_samples(int n) {
    if (app && n >= 1) app->setSampleTarget(n);
}

/// msgid in the viewer's language, from the catalogue compiled into the page ("" for null).
EMSCRIPTEN_KEEPALIVE const char* shadelab_tr(const char* msgid) { return msgid ? tr(msgid) : ""; }

/// The viewer's language: "en" or "ko".
EMSCRIPTEN_KEEPALIVE const char* shadelab_language() { return i18n::languageCode(i18n::language()); }

/// Opens a scene file from the page's file system (for a page's own script: a file dropped on the
/// canvas arrives through GLFW's drop callback instead).
/// The largest file the page reads when it is dropped (the page's own text says 100 MB): the
/// WebAssembly memory is 2 GB at most (-sMAXIMUM_MEMORY), and a model takes several times its
/// file's size once read.
EMSCRIPTEN_KEEPALIVE double shadelab_file_limit() { return 100.0 * 1024 * 1024; }

/// A dropped file the page refused by its size, before reading it: the status line says why.
EMSCRIPTEN_KEEPALIVE void shadelab_refuse_file(const char* name, double bytes) {
    if (app) app->refuseFromPage(name ? name : "", bytes, shadelab_file_limit());
}

EMSCRIPTEN_KEEPALIVE void shadelab_open(const char* path) {
    if (app) app->openFromPage(path);
}

}  // extern "C"

int main() {
    shadelab::view::Options o;
    o.scenesDir = "/share/shadelab/scenes";
    o.galleryDir = o.scenesDir + "/gallery";
    o.drawingsDir = "/share/shadelab/drawings";
    o.width = 960;
    o.height = 540;
    // ?lang=, else the browser's language (emscripten's LANG is navigator.language's).
    if (const std::string l = query("lang"); l == "ko" || l == "en") o.language = l;
    i18n::setLanguage(o.language.empty() ? i18n::languageFromEnvironment() : *i18n::parseLanguage(o.language));  // (App::start sets it the same)
    if (const shadelab::BackendSpec* b = shadelab::findBackend(query("backend")); b && b->live && !b->fixedFunction) o.backend = b->name;
    o.figure = query("figure");
    // ?tour=chapter10 (a tour of the page's own, by name), ?step=N: docs/tour.md.
    o.tourDefault = "/share/shadelab/tours/chapter10.json";
    if (const std::string t = query("tour"); !t.empty()) {
        if (t.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-_") == std::string::npos) o.tour = "/share/shadelab/tours/" + t + ".json";
        else std::fprintf(stderr, "shadelab: %s\n", trf("tour={}: expected a tour's name, e.g. chapter10", t).c_str());
        if (const std::string n = query("step"); !n.empty()) o.tourStep = std::atoi(n.c_str());
    }
    if (const std::string s = query("scene"); !s.empty() && s.find('/') == std::string::npos) o.scene = o.scenesDir + "/" + s;
    if (const std::string size = query("size"); !size.empty() && !shadelab::view::parseSize(size, o.width, o.height))
        std::fprintf(stderr, "shadelab: %s\n",
                     trf("size={}: expected WxH with each side in [64, 8192]; the view is {}x{}", size, o.width, o.height).c_str());
    app = std::make_unique<App>(o);
    const int code = app->start();
    if (code >= 0) {
        std::fprintf(stderr, "shadelab: %s\n", trf("the viewer could not start ({})", code).c_str());
        return code;
    }
    std::printf("shadelab: ready\n");
    emscripten_set_main_loop(step, 0, false);
    return 0;
}
