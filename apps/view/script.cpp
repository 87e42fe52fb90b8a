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
#include <type_traits>
#include <variant>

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
#include <shadelab/material.h>
#include <shadelab/microfacet.h>
#include <shadelab/names.h>
#include <shadelab/png.h>
#include <shadelab/probe.h>
#include <shadelab/probe_json.h>
#include <shadelab/scene_document.h>

#include "app.h"
#include "script.h"

namespace shadelab::view {

namespace fs = std::filesystem;

// --- script ------------------------------------------------------------------------------------

bool Script::read(const std::string& path) {
    std::ifstream in(path);
    if (!in) return false;
    path_ = path;
    lines_.clear();
    for (std::string line; std::getline(in, line);) lines_.push_back(line);
    at_ = 0;
    return true;
}

std::optional<Script::Command> Script::next() {
    while (at_ < lines_.size()) {
        Command c;
        c.line = at_ + 1;
        std::string line = lines_[at_++];
        if (const auto hash = line.find('#'); hash != std::string::npos && line.rfind("set ", 0) != 0) line.resize(hash);
        std::istringstream in(line);
        if (!(in >> c.name)) continue;
        std::getline(in, c.rest);
        c.rest.erase(0, c.rest.find_first_not_of(' '));
        while (!c.rest.empty() && (c.rest.back() == ' ' || c.rest.back() == '\r')) c.rest.pop_back();
        return c;
    }
    return std::nullopt;
}

void Script::fail(const Command& c, const std::string& why) const {
    throw InputError(fmt::format("{}:{}: {}: {}", path_, c.line, c.name, why));
}

bool Script::until(const Command& c, bool ready, int seconds, const std::string& why) {
    if (ready) {
        waitingSince_ = {};
        return true;
    }
    const auto now = std::chrono::steady_clock::now();
    if (waitingSince_ == std::chrono::steady_clock::time_point{}) waitingSince_ = now;
    if (now - waitingSince_ > std::chrono::seconds(seconds)) fail(c, why);
    return false;
}

bool Script::fileAppeared(const Command& c, const std::string& path) {
    return until(c, fs::exists(path), 20, trf("{} did not appear within 20 s", path));
}

// Runs script commands until one needs a frame to pass. Returns false when the script ended.
bool App::scriptStep() {
    if (script_.waiting()) return true;
    while (const std::optional<Script::Command> c = script_.next()) {
        const std::string& cmd = c->name;
        const std::string& rest = c->rest;
        auto bad = [&](const std::string& why) { script_.fail(*c, why); };
        float vx, vy, vw, vh;
        viewRect(vx, vy, vw, vh);
        if (cmd == "set") {
            SceneOverride o;
            try {
                o = parseOverride(rest);
                doc_.set(o);
                notePinned(o.path);
            } catch (const std::exception& e) {
                bad(e.what());
            }
        } else if (cmd == "backend") {
            const BackendSpec* b = findBackend(rest);
            if (!b || !b->live) bad(trf("expected {}, got '{}'", backendList(true), rest));
            backend_ = rest;
        } else if (cmd == "split") {
            try {
                setSplit(splitWords(rest));
            } catch (const std::exception& e) {
                bad(e.what());
            }
        } else if (cmd == "figure") {
            const std::optional<std::size_t> it = presets_.find(rest);
            if (!it) bad(trf("no gallery figure is numbered {}", rest));
            openFigure(*it);
        } else if (cmd == "open") {  // as the UI opens: a scene that does not read leaves a message and the current scene
            openScene(rest);
        } else if (cmd == "status") {  // the panel's status line, to a file
            if (rest.empty()) bad(tr("expected a path"));
            std::ofstream(rest) << status_ << "\n";
        } else if (cmd == "labels") {  // each pane's label as drawn over its corner, a line each, to a file
            if (rest.empty()) bad(tr("expected a path"));
            std::ofstream f(rest);
            for (const Pane& p : panes_) f << overlayLabel(p) << '\n';
            if (!f) bad(trf("cannot write the file {}", rest));
        } else if (cmd == "figures") {  // the figure presets as the Open figure menu and the overlay name them, to a file
            if (rest.empty()) bad(tr("expected a path"));
            std::ofstream f(rest);
            for (const Figure& fig : presets_.figures()) {
                f << fig.number() << '\t' << fig.title() << '\t' << fig.captionBeyondTitle() << '\t';
                for (std::size_t i = 0; i < fig.n.panels.size(); ++i) f << (i ? " | " : "") << Figure::label(*fig.n.panels[i]);
                f << '\n';
            }
            if (!f) bad(trf("cannot write the file {}", rest));
        } else if (cmd == "wait-for") {  // frames pass until the file exists (20 s at most)
            if (rest.empty()) bad(tr("expected a path"));
            if (!script_.fileAppeared(*c, rest)) {
                script_.again();  // the same command next frame
                return true;
            }
        } else if (cmd == "samples") {  // path-traced panes stop at N samples per pixel; the script waits for them (5 min at most)
            char* end = nullptr;
            const long n = std::strtol(rest.c_str(), &end, 10);
            if (rest.empty() || *end || n < 1 || n > 65536) bad(trf("expected a number of samples per pixel (1 to 65536), got '{}'", rest));
            panes_.setSampleTarget(static_cast<int>(n));
            if (!script_.until(*c, panes_.samplesReached(doc_, backend_), 300, trf("the path-traced panes did not reach {} samples within 300 s", n))) {
                script_.again();  // the same command next frame
                return true;
            }
        } else if (cmd == "background") {  // cpu panes drawn off the UI thread, as they are interactively
            if (rest == "on") scriptBackground_ = true;
            else if (rest == "off") scriptBackground_ = false;
            else bad(trf("expected on or off, got '{}'", rest));
        } else if (cmd == "drag") {  // frames drawn as while the user drags (refining, or previews) until `drag off`
            if (rest == "on") dragging_ = true;
            else if (rest == "off") dragging_ = false;
            else bad(trf("expected on or off, got '{}'", rest));
        } else if (cmd == "shown") {  // frames pass until each cpu pane's thread has shown the frame it was given (300 s at most)
            if (!script_.until(*c, panes_.jobsShown(), 300, tr("the panes' threads did not show their frames within 300 s"))) {
                script_.again();
                return true;
            }
        } else if (cmd == "settle") {  // frames pass until no pane has a frame coming (300 s at most)
            if (!script_.until(*c, panes_.settled(doc_, backend_), 300, tr("the panes did not settle within 300 s"))) {
                script_.again();
                return true;
            }
        } else if (cmd == "language") {
            if (rest == "ko") i18n::setLanguage(Language::Korean);
            else if (rest == "en") i18n::setLanguage(Language::English);
            else bad(trf("expected ko or en, got '{}'", rest));
        } else if (cmd == "click") {
            std::istringstream w(rest);
            int x = -1, y = -1;
            std::string extra;
            if (!(w >> x >> y) || (w >> extra)) bad(trf("expected X Y (view pixels), got '{}'", rest));
            if (x < 0 || y < 0 || x >= static_cast<int>(vw) || y >= static_cast<int>(vh))
                bad(trf("({}, {}) is outside the {}×{} view", x, y, vw, vh));
            clickAt(x, y);
            return true;  // the panel appears in the next frame
        } else if (cmd == "wait") {
            char* end = nullptr;
            const long n = std::strtol(rest.c_str(), &end, 10);
            if (rest.empty() || *end || n < 0 || n > 100000) bad(trf("expected a number of frames, got '{}'", rest));
            script_.waitFrames(static_cast<int>(n));
            return true;
        } else if (cmd == "viewport" || cmd == "screenshot") {
            if (rest.empty()) bad(tr("expected a PNG path"));
            captures_.push_back({rest, cmd == "viewport"});
            return true;  // written by this frame
        } else if (cmd == "save-scene") {
            if (rest.empty()) bad(tr("expected a path"));
            try {
                doc_.save(rest, saveSize());
            } catch (const std::exception& e) {
                bad(e.what());
            }
        } else if (cmd == "probe-json") {
            if (rest.empty()) bad(tr("expected a path"));
            if (!probe_.open) bad(tr("no pixel has been clicked"));
            std::ofstream f(rest);
            f << probe_.json.dump(2) << "\n";
            if (!f) bad(trf("cannot write the file {}", rest));
        } else if (cmd == "panel") {
            if (rest == "help") showHelp_ = true;
            else if (rest == "plots") showPlots_ = true;
            else if (rest == "no-plots") showPlots_ = false;
            else bad(tr("expected help, plots or no-plots"));
        } else if (cmd == "tour") {  // step N of the tour (1 the first) or the step with that id; without a tour open, the chapter's
            if (!tour_) {
                if (opt_.tourDefault.empty()) bad(tr("no tour is open, and the chapter's is not installed"));
                try {
                    openTour(opt_.tourDefault, 0);
                } catch (const InputError& e) {
                    bad(e.what());
                }
            }
            tour_->open = true;
            std::optional<std::size_t> at;
            for (std::size_t i = 0; i < tour_->tour.steps.size(); ++i)
                if (tour_->tour.steps[i].id == rest || std::to_string(i + 1) == rest) at = i;
            if (!at) bad(trf("expected a step's number (1 to {}) or id, got '{}'", tour_->tour.steps.size(), rest));
            tourGo(*at);
        } else if (cmd == "next" || cmd == "back") {
            if (!tour_) bad(tr("no tour is open"));
            if (cmd == "next" && tour_->step + 1 < tour_->tour.steps.size()) tourGo(tour_->step + 1);
            if (cmd == "back" && tour_->step > 0) tourGo(tour_->step - 1);
        } else if (cmd == "show-me") {  // what the step's Show me does: its task's, or its question's
            if (!tour_) bad(tr("no tour is open"));
            const tour::Step& s = tour_->tour.steps[tour_->step];
            if (rest == "task" && s.task) tourShowMe(s.task->showMe);
            else if (rest == "question" && s.question) tourShowMe(s.question->showMe);
            else bad(trf("expected task or question (what the step {} has), got '{}'", s.id, rest));
            return true;  // a click's probe is there in the next frame
        } else if (cmd == "tour-state") {  // the step, its task's and question's conditions, to a file (JSON)
            if (rest.empty()) bad(tr("expected a path"));
            if (!tour_) bad(tr("no tour is open"));
            std::ofstream f(rest);
            f << tourStateJson().dump(2) << "\n";
            if (!f) bad(trf("cannot write the file {}", rest));
        } else if (cmd == "code") {  // the GL code window: code fixed|glsl (shown), code off, code save PATH (the whole program)
            if (rest == "fixed" || rest == "glsl") {
                code_.glsl = rest == "glsl";
                code_.open = true;
                codeUpdate(true);
            } else if (rest == "off") {
                code_.open = false;
            } else if (rest.rfind("save ", 0) == 0) {
                const std::string text = codeWhole();
                if (text.empty()) bad(code_.problem);
                writeFileAtomic(rest.substr(5), text);
            } else {
                bad(trf("expected fixed, glsl, off or save PATH, got '{}'", rest));
            }
        } else if (cmd == "quit") {
            script_.end();
            return false;
        } else {
            bad(tr("unknown command; expected set, backend, split, figure, figures, open, language, click, wait, wait-for, samples, "
                   "background, drag, shown, settle, labels, viewport, screenshot, save-scene, probe-json, status, panel, tour, next, back, "
                   "show-me, tour-state, code or quit"));
        }
    }
    return script_.framesLeft() || !captures_.empty();
}

// --- bench -------------------------------------------------------------------------------------

// --bench --edit: the change a timed frame makes before it is drawn — the first object's Kd (in
// the scene material it names, or over the preset it names), the first light moved 2 cm (a
// directional light turned), or the camera orbited a degree round its target.
void App::benchEdit(int frame) {
    const Scene& s = doc_.scene();
    const float t = static_cast<float>(frame % 2);
    if (opt_.benchEdit == "material" && !s.objects.empty()) {
        const Json kd = Json::array({0.5f + 0.1f * t, 0.4f, 0.3f});
        const std::size_t source = s.objects[0].source;
        const std::string object = fmt::format("objects.{}.material", source);
        const Json* m = doc_.at(object);
        if (m && m->is_string() && doc_.at("materials." + m->get<std::string>())) setValue("materials." + m->get<std::string>() + ".kd", kd);
        else if (m && m->is_string()) setValue(object, Json{{"base", m->get<std::string>()}, {"kd", kd}});
        else if (m && m->is_object()) setValue(object + ".kd", kd);
        else setValue(object, Json{{"kd", kd}});
    } else if (opt_.benchEdit == "light" && !s.lights.empty()) {
        std::visit(
            [&](const auto& l) {
                using T = std::decay_t<decltype(l)>;
                if constexpr (std::is_same_v<T, DirectionalLight>)
                    setValue("lights.0.direction", vec3Json(l.direction + Vec3(0.01f * (t - 0.5f), 0.0f, 0.0f)));
                else setValue("lights.0.position", vec3Json(l.position + Vec3(0.02f * (t - 0.5f), 0.0f, 0.0f)));
            },
            s.lights[0]);
    } else if (opt_.benchEdit == "camera") {
        const Camera& c = s.camera;
        const Vec3 offset = glm::rotate(Mat4(1.0f), glm::radians(1.0f), glm::normalize(c.up)) * Vec4(c.eye - c.target, 0.0f);
        Json cam = doc_.at("camera") ? *doc_.at("camera") : Json::object();
        cam["eye"] = vec3Json(c.target + offset);
        setValue("camera", cam);
    }
}

int App::bench() {
    float vx, vy, vw, vh;
    viewRect(vx, vy, vw, vh);
    fmt::print("{}\n", trnf("shadelab-view --bench {}{} at {}×{}, {} pane ({}):", "shadelab-view --bench {}{} at {}×{}, {} panes ({}):",
                             panes_.size(), opt_.bench == "-" ? doc_.name() : opt_.bench,
                             opt_.figure.empty() ? std::string() : trf(" (figure {})", opt_.figure), vw, vh, panes_.size(),
                             reinterpret_cast<const char*>(glGetString(GL_RENDERER))));
    if (!opt_.benchEdit.empty())
        fmt::print("{}\n", trf("  each frame: --edit {} (the scene changed, then drawn)", opt_.benchEdit));
    forceDraw_ = opt_.benchEdit.empty();  // without --edit the unchanged scene is drawn again every frame
    for (const std::string& b : backendNames(true)) {
        backend_ = b;
        for (int i = 0; i < 5; ++i) frame();  // warm up: programs, geometry, pools
        if (!panes_[0].error.empty()) {
            fmt::print("  {:<8} —  {}\n", b, panes_[0].error);
            continue;
        }
        if (b == "pathtrace") {  // refined off the UI thread: its passes (a sample per pixel each) a second, over 5 s
            const auto t0 = Clock::now();
            while (Clock::now() - t0 < std::chrono::seconds(5)) {
                glfwWaitEventsTimeout(0.25);  // as the viewer waits: woken by each pass
                frame();
            }
            int samples = 0;
            double perSecond = 0.0;
            for (const Pane& p : panes_) {
                samples += p.samples;
                perSecond += p.samplesPerSecond;
            }
            fmt::print("{}\n", trf("  {:<8} {:7.1f} passes/s (a sample per pixel each; {} samples in 5 s), the UI at {:.0f} frames/s", b,
                                    perSecond / static_cast<double>(panes_.size()), samples / static_cast<int>(panes_.size()),
                                    frameMs_ > 0.0 ? 1000.0 / frameMs_ : 0.0));
            continue;
        }
        // benchFrames frames drawn again: seconds, and the milliseconds that drew the panes.
        auto timed = [&](double& draw) {
            const auto t0 = Clock::now();
            for (int i = 0; i < opt_.benchFrames; ++i) {
                glfwPollEvents();
                if (!opt_.benchEdit.empty()) benchEdit(i);
                frame();
                for (const Pane& p : panes_) draw += p.ms;
            }
            return std::chrono::duration<double>(Clock::now() - t0).count();
        };
        double draw = 0.0;
        const double s = timed(draw);
        fmt::print("{}\n", trf("  {:<8} {:7.1f} frames/s  ({:.2f} ms a frame, {:.2f} ms of it drawing the scene; {} frames)", b,
                                opt_.benchFrames / s, 1000.0 * s / opt_.benchFrames, draw / opt_.benchFrames, opt_.benchFrames));
        // What a drag shows: panes slower than kPreviewMs refining (part of each area light's
        // samples at full size) or, without area lights, drawn smaller and scaled up (a material
        // slider's too); then the steps and the exact frame that settle it when the input stops.
        if (opt_.benchEdit == "material") {
            fmt::print("{}\n", trf("  {:<8} settles {:.0f} ms after the last edit (a full frame)", "", draw / opt_.benchFrames));
            continue;  // a slider held refines too, but the goal is at full size
        }
        dragging_ = true;
        if (!opt_.benchEdit.empty()) benchEdit(1);
        frame();
        const auto partial = [&] {
            return std::any_of(panes_.begin(), panes_.end(), [](const Pane& p) { return p.divisor > 1 || p.refine.done > 0; });
        };
        const bool dragShown = partial();
        const auto settleAll = [&] {  // frames until no pane shows a partial image (60 s at most)
            const auto t0 = Clock::now();
            int frames = 0;
            do {
                frame();
                ++frames;
            } while (partial() && Clock::now() - t0 < std::chrono::seconds(60));
            return frames;
        };
        if (dragShown) {  // warm up: a drag and its settling once (a GL program per light count is built the first time)
            dragging_ = false;
            settleAll();
            dragging_ = true;
            benchEdit(2);
            frame();
        }
        if (dragShown) {
            double dragDraw = 0.0;
            const double sp = timed(dragDraw);
            int divisor = 1, parts = 0, chunks = 1;
            for (const Pane& p : panes_) {
                divisor = std::max(divisor, p.divisor);
                if (p.refine.done > 0) parts = std::max(parts, p.refine.done), chunks = std::max(chunks, p.refine.chunks);
            }
            if (parts > 0)
                fmt::print("{}\n", trf("  {:<8} {:7.1f} frames/s  while dragging (refining, full size: {} of each area light's {} parts a frame)", "",
                                        opt_.benchFrames / sp, parts, chunks));
            else
                fmt::print("{}\n", trf("  {:<8} {:7.1f} frames/s  while dragging (previews at 1/{} of the size each way)", "",
                                        opt_.benchFrames / sp, divisor));
        }
        dragging_ = false;
        if (!opt_.benchEdit.empty() && dragShown) {  // the input stops: the steps, then the exact frame that settles the view
            const auto t0 = Clock::now();
            const int frames = settleAll();
            fmt::print("{}\n", trf("  {:<8} settles {:.0f} ms after the input stops ({} frames: the refining steps, then the exact one)", "",
                                    std::chrono::duration<double, std::milli>(Clock::now() - t0).count(), frames));
        } else if (!opt_.benchEdit.empty()) {
            fmt::print("{}\n", trf("  {:<8} settled: every frame of the drag is full size", ""));
        }
    }
    return 0;
}

}  // namespace shadelab::view
