// The tour in the viewer (docs/tour.md): a step opened (its scene or figure, its overrides and
// split), its panel (the text, the step's own controls, the task and the question, next and
// back, the progress over the sections), its conditions checked against the document and the
// probe, and where the student was kept for the next time.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <shadelab/gl_api.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <fmt/format.h>

#include <shadelab/error.h>
#include <shadelab/names.h>
#include <shadelab/probe.h>
#include <shadelab/probe_json.h>
#include <shadelab/scene_json.h>

#include "app.h"
#include "widgets.h"

#ifdef __EMSCRIPTEN__
#include <emscripten.h>
#endif

namespace shadelab::view {

namespace fs = std::filesystem;

namespace {

const ImVec4 kTaskColour(1.0f, 0.86f, 0.45f, 1.0f), kDoneColour(0.55f, 0.9f, 0.55f, 1.0f), kHeadColour(0.62f, 0.82f, 1.0f, 1.0f);

#ifndef __EMSCRIPTEN__
// Where the viewer keeps the step a tour was left at: $XDG_CONFIG_HOME/shadelab, else
// ~/.config/shadelab (tour-NAME.json).
fs::path stateFile(const std::string& name) {
    fs::path dir;
    if (const char* x = std::getenv("XDG_CONFIG_HOME"); x && *x) dir = x;
    else if (const char* h = std::getenv("HOME"); h && *h) dir = fs::path(h) / ".config";
    else return {};
    return dir / "shadelab" / ("tour-" + name + ".json");
}
#endif

// A control's name where the tour gives none: the panels' own for its key ("광택계수 n" for
// materials.m.shininess, "Kd (확산광)" for …kd); empty for a key they do not name.
std::string defaultLabel(const std::string& key) {
    const std::string last = key.substr(key.rfind('.') + 1);
    if (last.size() == 2 && (last[0] == 'k' || last[0] == 'i') && std::string("ades").find(last[1]) != std::string::npos)
        return fmt::format("{}{} ({})", static_cast<char>(std::toupper(last[0])), last[1],
                           tr(last[1] == 'a' ? N_("ambient") : last[1] == 'd' ? N_("diffuse") : last[1] == 's' ? N_("specular") : N_("emission")));
    // An element of a vector: attenuation's a, b, c; samples' across and down.
    const std::size_t dot = key.rfind('.');
    const std::string parent = dot == std::string::npos ? "" : key.substr(0, dot);
    const std::string owner = parent.substr(parent.rfind('.') + 1);
    if (owner == "attenuation" && last.size() == 1) {
        static const char* const kAbc[] = {N_("a (constant term)"), N_("b (linear term)"), N_("c (quadratic term)")};
        if (last[0] >= '0' && last[0] <= '2') return tr(kAbc[last[0] - '0']);
    }
    if (owner == "samples" && (last == "0" || last == "1")) {
        const bool across = last == "0";
        return tr(across ? N_("samples across") : N_("samples down"));
    }
    static const std::pair<const char*, const char*> kNames[] = {
        {"segments", N_("segments (around)")}, {"rings", N_("rings (pole to pole)")}, {"subdivisions", N_("subdivisions")},
        {"shininess", N_("Shininess n")},     {"cutoff", N_("Cutoff (degrees)")}, {"exponent", N_("Spot exponent")},
        {"position", N_("Position")},         {"direction", N_("Direction")},     {"roughness", N_("Roughness")},
        {"samples", N_("Samples")},           {"shadows", N_("Shadows")},         {"ambient", N_("Global ambient A")},
        {"shading", N_("Shading")},           {"attenuation", N_("Attenuation a, b, c")},
    };
    for (const auto& [k, msgid] : kNames)
        if (last == k) return tr(msgid);
    return {};
}

// Whether a key holds a count, which the scene reads as a whole number (a slider of integers):
// a sphere's segments and rings, a mesh's subdivisions, an area light's samples.
bool countKey(const std::string& key) {
    const std::string last = key.substr(key.rfind('.') + 1);
    if (last == "segments" || last == "rings" || last == "subdivisions" || last == "samples" || last == "supersample") return true;
    const std::size_t dot = key.rfind('.');
    return dot != std::string::npos && key.substr(0, dot).size() >= 7 && key.compare(dot - 7, 7, "samples") == 0;
}

// Whether a key holds a colour (a light's intensities, a material's coefficients, the ambient A).
bool colourKey(const std::string& key) {
    const std::string last = key.substr(key.rfind('.') + 1);
    return last == "ka" || last == "kd" || last == "ks" || last == "ke" || last == "ia" || last == "id" || last == "is" || last == "ambient";
}

// A choice as the menus name it: a shading method or reflection model by the chapter's word.
std::string choiceLabel(const std::string& v) {
    if (const auto s = fromName<ShadingMode>(v)) return displayName(*s);
    if (const auto r = fromName<ReflectionModel>(v)) return displayName(*r);
    return v;
}

}  // namespace

// --- the state kept between sessions -----------------------------------------------------------

std::string App::tourSaved() const {
#ifdef __EMSCRIPTEN__
    // The page: the browser's local storage, under "shadelab.tour.NAME" (a name of [a-z0-9_-]).
    const std::string script = "(function(){try{return window.localStorage.getItem('shadelab.tour." + tour_->tour.name +
                               "')||''}catch(e){return ''}})()";
    return emscripten_run_script_string(script.c_str());
#else
    const fs::path f = stateFile(tour_->tour.name);
    std::ifstream in(f);
    if (f.empty() || !in) return {};
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
#endif
}

void App::tourSave() const {
    Json done = Json::array();
    for (const std::string& id : tour_->done) done.push_back(id);
    const std::string text = Json{{"step", tour_->tour.steps[tour_->step].id}, {"done", done}}.dump();
#ifdef __EMSCRIPTEN__
    const std::string script = "try{window.localStorage.setItem('shadelab.tour." + tour_->tour.name + "', " + Json(text).dump() + ")}catch(e){}";
    emscripten_run_script(script.c_str());
#else
    const fs::path f = stateFile(tour_->tour.name);
    if (f.empty()) return;
    std::error_code ec;
    fs::create_directories(f.parent_path(), ec);
    const fs::path tmp = f.string() + ".tmp";
    std::ofstream out(tmp);
    out << text << "\n";
    out.close();
    if (!out) {  // nowhere to keep it: the tour starts at its beginning next time
        fs::remove(tmp, ec);
        return;
    }
    fs::rename(tmp, f, ec);
#endif
}

// --- opening the tour and its steps ------------------------------------------------------------

void App::openTour(const std::string& path, std::optional<std::size_t> at) {
    TourRun run;
#ifdef __EMSCRIPTEN__
    run.tour = tour::readTour(path, false);  // the page's files are its own
#else
    run.tour = tour::readTour(path);
#endif
    for (const tour::Step& s : run.tour.steps)
        if (!s.figure.empty() && !presets_.find(s.figure))
            throw InputError(trf("{}: step {}: no gallery figure is numbered {}", s.where, s.id, s.figure));
    if (at && *at >= run.tour.steps.size())
        throw InputError(trf("step {}: the tour {} has {} steps", *at + 1, run.tour.name, run.tour.steps.size()));
    tour_ = std::move(run);
    // Every text it can show, for the font atlas.
    auto want = [&](const tour::Text& t) {
        fonts_.want(t.en);
        fonts_.want(t.ko);
    };
    want(tour_->tour.title);
    for (const tour::Section& s : tour_->tour.sections) want(s.title);
    for (const tour::Step& s : tour_->tour.steps) {
        want(s.title);
        want(s.text);
        for (const tour::Control& c : s.controls) want(c.label);
        if (s.task) want(s.task->text), want(s.task->hint), want(s.task->done);
        if (s.question) want(s.question->text), want(s.question->answer);
    }
    // What was kept: the steps done (always), and where it was left (unless a step is asked for).
    std::size_t start = at.value_or(0);
    try {
        const std::string kept = tourSaved();
        if (!kept.empty()) {
            const Json saved = Json::parse(kept);
            for (const Json& id : saved.value("done", Json::array()))
                if (id.is_string()) tour_->done.insert(id.get<std::string>());
            const std::string id = saved.value("step", "");
            for (std::size_t i = 0; i < tour_->tour.steps.size() && !at; ++i)
                if (tour_->tour.steps[i].id == id) start = i;
        }
    } catch (const std::exception&) {
        // not readable: from the beginning, nothing done
    }
    tourGo(start);
}

// The Tour button: the tour shown again where it was, or opened — after asking, where the scene
// has changes of the user's own (not a step's trying) that are not saved.
void App::startTour() {
    if (tour_) {
        tour_->open = true;
        return;
    }
    if (doc_.modified() && !tourDocument_ && !script_.given() && pending_ == Pending::None) {
        pending_ = Pending::Tour;
        return;
    }
    try {
        openTour(opt_.tourDefault);
    } catch (const std::exception& e) {
        status_ = e.what();
    }
}

void App::tourGo(std::size_t index) {
    // The user's own unsaved changes (a scene they opened on the way) are asked about first; a
    // step's own edits were the student's trying, and go.
    if (doc_.modified() && !tourDocument_ && !script_.given() && pending_ == Pending::None) {
        pending_ = Pending::TourStep;
        pendingStep_ = index;
        return;
    }
    TourRun& t = *tour_;
    t.step = std::min(index, t.tour.steps.size() - 1);
    t.since = Clock::now();
    t.taskDone = t.answered = t.hintShown = false;
    t.why.clear();
    t.fixed.clear();
    const tour::Step& s = t.tour.steps[t.step];
    // What goes wrong opening it is said with the step's place in the tour (and tour-state says it).
    tourErrors_.clear();
    auto error = [&](const std::string& what) {
        if (!tourErrors_.empty()) tourErrors_ += '\n';
        tourErrors_ += trf("{}: step {}: {}", s.where, s.id, what);
    };
    closeDrawing();
    bool opened = false;  // the step's own document is open (a drawn figure leaves the one there)
    discardChanges_ = true;
    try {
        if (!s.figure.empty()) {
            if (const std::optional<std::size_t> f = presets_.find(s.figure)) opened = openFigure(*f) && figure_.has_value();
        } else {
            opened = openScene(s.scene);
            if (opened) setSplit({});
        }
    } catch (const std::exception& e) {
        status_ = e.what();
    }
    discardChanges_ = false;
    if (!s.figure.empty() ? !opened && !drawing_ : !opened) error(status_);
    if (opened) {
        for (const std::string& o : s.set) {
            try {
                doc_.set(parseOverride(o));
            } catch (const std::exception& e) {
                error(e.what());
            }
        }
        if (!s.split.empty()) {
            try {
                setSplit(splitWords(s.split));
            } catch (const std::exception& e) {
                error(e.what());
            }
        }
        doc_.markSaved();  // the step as it opens is nothing to save
        tourDocument_ = true;
    }
    status_ = tourErrors_;
    tourSave();
    settle_ = 4;
}

// --- its conditions ----------------------------------------------------------------------------

// The probe's JSON of pane `pane`'s pixel at fractions `at` of its size, as the document is now
// (kept until the document or the panes change).
const Json& App::tourProbe(std::size_t pane, const std::array<float, 2>& at) {
    TourRun& t = *tour_;
    const std::uint64_t key[2] = {doc_.version(), panes_.generation()};
    if (t.fixedVersion[0] != key[0] || t.fixedVersion[1] != key[1]) {
        t.fixed.clear();
        t.fixedVersion[0] = key[0], t.fixedVersion[1] = key[1];
    }
    const std::string id = fmt::format("{}:{}:{}", pane, at[0], at[1]);
    if (const auto it = t.fixed.find(id); it != t.fixed.end()) return it->second;
    Json& out = t.fixed[id];
    if (pane >= panes_.size()) return out;
    float vx, vy, vw, vh;
    viewRect(vx, vy, vw, vh);
    int x0 = 0, x1 = 0;
    paneColumns(pane, static_cast<int>(vw), x0, x1);
    const int W = std::max(1, x1 - x0), H = static_cast<int>(vh);
    try {
        Pane& p = panes_[pane];
        panes_.updateScene(p, doc_, W, H);
        out = probeToJson(probePixel(p.scene, std::min(W - 1, static_cast<int>(at[0] * static_cast<float>(W))),
                                     std::min(H - 1, static_cast<int>(at[1] * static_cast<float>(H)))));
    } catch (const std::exception&) {
        out = Json();
    }
    return out;
}

bool App::tourHolds(const tour::Condition& c) {
    if (c.source == tour::Condition::Source::Scene) return tour::holds(c, doc_.json());
    if (c.at) return tour::holds(c, tourProbe(static_cast<std::size_t>(c.pane), *c.at));
    // The clicked pixel, as the document is now.
    if (!probe_.open || probe_.version != doc_.version() || probe_.panes != panes_.generation() || !probe_.error.empty()) return false;
    return tour::holds(c, probe_.json);
}

bool App::tourHolds(const std::vector<tour::Condition>& all) {
    return std::all_of(all.begin(), all.end(), [&](const tour::Condition& c) { return tourHolds(c); });
}

// Checked each frame, while no input is in progress: a task once done stays done for the step.
void App::tourCheck() {
    if (!tour_ || interacting()) return;
    TourRun& t = *tour_;
    const tour::Step& s = t.tour.steps[t.step];
    if (s.task && !t.taskDone && tourHolds(s.task->when)) {
        t.taskDone = true;
        t.done.insert(s.id);
        tourSave();
    }
    if (s.question && !t.answered && tourHolds(s.question->when)) {
        t.answered = true;
        const bool fresh = probe_.open && probe_.version == doc_.version() && probe_.panes == panes_.generation();
        t.why = fresh ? describe(dominantTerm(probe_.result)) : std::string();
        // An area light's samples counted (the penumbra's question): the probe's own line.
        if (fresh && !probe_.result.evaluations.empty())
            for (const AreaSamples& a : areaSamples(probe_.result, probe_.result.evaluations.front())) t.why += "\n" + describe(a);
        if (fresh && probe_.gouraud) t.why += "\n" + describe(*probe_.gouraud);  // a Gouraud pixel: its vertices against Phong here
        fonts_.want(t.why);
    }
    if (s.task && !t.taskDone && !t.hintShown && std::chrono::duration<double>(Clock::now() - t.since).count() >= s.task->hintAfter)
        t.hintShown = true;
}

void App::tourShowMe(const tour::ShowMe& m) {
    for (const std::string& o : m.set) {
        try {
            const SceneOverride ov = parseOverride(o);
            doc_.set(ov);
        } catch (const std::exception& e) {
            status_ = e.what();
        }
    }
    if (m.click) {
        float vx, vy, vw, vh;
        viewRect(vx, vy, vw, vh);
        int x0 = 0, x1 = 0;
        paneColumns(std::min<std::size_t>(static_cast<std::size_t>(m.pane), panes_.size() - 1), static_cast<int>(vw), x0, x1);
        const int x = x0 + std::min(x1 - x0 - 1, static_cast<int>((*m.click)[0] * static_cast<float>(x1 - x0)));
        const int y = std::min(static_cast<int>(vh) - 1, static_cast<int>((*m.click)[1] * vh));
        clickAt(x, y);
    }
    settle_ = 4;
}

Json App::tourStateJson() {
    const TourRun& t = *tour_;
    const tour::Step& s = t.tour.steps[t.step];
    Json out = {{"tour", t.tour.name}, {"step", t.step + 1}, {"steps", t.tour.steps.size()}, {"id", s.id}, {"section", s.section}};
    auto each = [&](const std::vector<tour::Condition>& all) {
        Json a = Json::array();
        for (const tour::Condition& c : all) a.push_back({{"condition", tour::describe(c)}, {"holds", tourHolds(c)}});
        return a;
    };
    if (s.task) out["task"] = {{"done", t.taskDone}, {"hint_shown", t.hintShown}, {"conditions", each(s.task->when)}};
    if (s.question) out["question"] = {{"answered", t.answered}, {"why", t.why}, {"conditions", each(s.question->when)}};
    out["panes"] = panes_.size();
    out["figure"] = figure_ ? presets_.figure(*figure_).number() : "";
    out["drawing"] = drawing_.has_value();
    out["errors"] = Json::array();
    if (!tourErrors_.empty()) out["errors"].push_back(tourErrors_);  // the step's scene, an override, its split
    for (const Pane& p : panes_)
        if (!p.error.empty()) out["errors"].push_back(p.error);
    return out;
}

// --- its panel ---------------------------------------------------------------------------------

// The progress over the sections: a bar in one part a section, each as long as its steps, filled
// up to this step; the section's name and the step's number under it.
void App::tourProgress() {
    const TourRun& t = *tour_;
    const std::size_t n = t.tour.steps.size();
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    const float W = ImGui::GetContentRegionAvail().x, H = std::round(8.0f * static_cast<float>(opt_.fontSize) / 17.0f), gap = 4.0f;
    const std::size_t sections = t.tour.sections.size();
    float x = p0.x;
    const float unit = (W - gap * static_cast<float>(sections - 1)) / static_cast<float>(n);
    for (std::size_t k = 0; k < sections; ++k) {
        std::size_t first = n, count = 0;
        for (std::size_t i = 0; i < n; ++i)
            if (t.tour.sectionOf(t.tour.steps[i]) == k) first = std::min(first, i), ++count;
        const float w = unit * static_cast<float>(count);
        dl->AddRectFilled(ImVec2(x, p0.y), ImVec2(x + w, p0.y + H), IM_COL32(70, 74, 86, 255), 2.0f);
        if (t.step >= first) {
            const float filled = unit * static_cast<float>(std::min(count, t.step - first + 1));
            dl->AddRectFilled(ImVec2(x, p0.y), ImVec2(x + filled, p0.y + H), IM_COL32(120, 180, 250, 255), 2.0f);
        }
        // each done step's mark
        for (std::size_t i = first; i < first + count; ++i)
            if (t.done.count(t.tour.steps[i].id))
                dl->AddRectFilled(ImVec2(x + unit * static_cast<float>(i - first) + unit * 0.3f, p0.y + H + 2.0f),
                                  ImVec2(x + unit * static_cast<float>(i - first + 1) - unit * 0.3f, p0.y + H + 4.0f), IM_COL32(140, 230, 140, 255));
        x += w + gap;
    }
    ImGui::Dummy(ImVec2(W, H + 6.0f));
    const tour::Step& s = t.tour.steps[t.step];
    const tour::Section& sec = t.tour.sections[t.tour.sectionOf(s)];
    ImGui::TextUnformatted(trf("{} {} — step {} of {}", sec.id, sec.title.in(i18n::language()), t.step + 1, n).c_str());
}

// A step's own control: the scene key it names, edited as its kind asks.
void App::tourControl(const tour::Control& c) {
    const Language lang = i18n::language();
    // The control's name and its scene key on a line, the widget the panel's width under it.
    const Json* v = doc_.at(c.key);
    if (!v) {
        ImGui::TextDisabled("%s", trf("{}: not in this scene", c.key).c_str());
        return;
    }
    if (const std::string name = c.label.empty() ? defaultLabel(c.key) : c.label.in(lang); !name.empty()) {
        ImGui::TextUnformatted(name.c_str());
        ImGui::SameLine();
    }
    ImGui::TextDisabled("%s", c.key.c_str());
    ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x);
    const std::string label = "###tour." + c.key;
    const auto numbers = [&](std::size_t n) {
        return v->is_array() && v->size() == n && std::all_of(v->begin(), v->end(), [](const Json& e) { return e.is_number(); });
    };
    if (!c.choices.empty() && v->is_string()) {
        const std::string now = v->get<std::string>();
        if (ImGui::BeginCombo(label.c_str(), choiceLabel(now).c_str())) {
            for (const std::string& ch : c.choices)
                if (ImGui::Selectable(choiceLabel(ch).c_str(), ch == now)) setValue(c.key, ch);
            ImGui::EndCombo();
        }
    } else if (v->is_boolean()) {
        bool b = v->get<bool>();
        if (ImGui::Checkbox(label.c_str(), &b)) setValue(c.key, b);
    } else if (v->is_number() && countKey(c.key)) {  // a count: whole numbers, as the scene reads them
        int x = static_cast<int>(std::lround(v->get<double>()));
        if (ImGui::SliderInt(label.c_str(), &x, static_cast<int>(c.min), static_cast<int>(c.max), "%d",
                             c.log ? ImGuiSliderFlags_Logarithmic : ImGuiSliderFlags_None))
            setValue(c.key, x);
    } else if (v->is_number()) {
        float x = v->get<float>();
        const ImGuiSliderFlags flags = c.log ? ImGuiSliderFlags_Logarithmic : ImGuiSliderFlags_None;
        if (ImGui::SliderFloat(label.c_str(), &x, static_cast<float>(c.min), static_cast<float>(c.max), "%.3g", flags)) setValue(c.key, x);
    } else if (countKey(c.key) && (numbers(2) || numbers(3))) {  // [nu, nv] samples
        int x[3] = {};
        const int n = static_cast<int>(v->size());
        for (int k = 0; k < n; ++k) x[k] = static_cast<int>(std::lround((*v)[static_cast<std::size_t>(k)].get<double>()));
        const int lo = c.ranged ? static_cast<int>(c.min) : 1, hi = c.ranged ? static_cast<int>(c.max) : 16;
        if (ImGui::SliderScalarN(label.c_str(), ImGuiDataType_S32, x, n, &lo, &hi)) {
            Json out = Json::array();
            for (int k = 0; k < n; ++k) out.push_back(x[k]);
            setValue(c.key, out);
        }
    } else if (numbers(3)) {
        float x[3] = {(*v)[0].get<float>(), (*v)[1].get<float>(), (*v)[2].get<float>()};
        bool changed = false;
        if (c.color || colourKey(c.key)) {
            changed = ImGui::ColorEdit3(label.c_str(), x, ImGuiColorEditFlags_Float | ImGuiColorEditFlags_HDR);  // (an intensity may exceed 1)
        } else {  // a position or a direction: x, y and z each named, dragged without bounds unless the tour gives them
            const float lo = c.ranged ? static_cast<float>(c.min) : 0.0f, hi = c.ranged ? static_cast<float>(c.max) : 0.0f;
            const float w = (ImGui::GetContentRegionAvail().x - 2.0f * ImGui::GetStyle().ItemInnerSpacing.x) / 3.0f;
            static const char* const kAxes[] = {"x %.2f", "y %.2f", "z %.2f"};
            ImGui::PushID(c.key.c_str());
            for (int k = 0; k < 3; ++k) {
                if (k > 0) ImGui::SameLine(0.0f, ImGui::GetStyle().ItemInnerSpacing.x);
                ImGui::SetNextItemWidth(w);
                changed |= ImGui::DragFloat(fmt::format("##{}", k).c_str(), &x[k], 0.02f, lo, hi, kAxes[k]);
            }
            ImGui::PopID();
        }
        if (changed) setValue(c.key, Json::array({x[0], x[1], x[2]}));
    } else {
        ImGui::TextDisabled("%s = %s", c.key.c_str(), v->dump().c_str());
    }
}

void App::panelTour() {
    TourRun& t = *tour_;
    const Language lang = i18n::language();
    const tour::Step& s = t.tour.steps[t.step];
    ImGui::PushStyleColor(ImGuiCol_Text, kHeadColour);
    ImGui::TextWrapped("%s", t.tour.title.in(lang).c_str());
    ImGui::PopStyleColor();
    tourProgress();
    ImGui::Separator();
    ImGui::PushStyleColor(ImGuiCol_Text, kHeadColour);
    ImGui::TextWrapped("%s", s.title.in(lang).c_str());
    ImGui::PopStyleColor();
    ImGui::TextWrapped("%s", s.text.in(lang).c_str());
    if (!s.controls.empty()) {
        ImGui::Spacing();
        for (const tour::Control& c : s.controls) tourControl(c);
    }
    const auto coloured = [](const ImVec4& colour, const std::string& text) {
        ImGui::PushStyleColor(ImGuiCol_Text, colour);
        ImGui::TextWrapped("%s", text.c_str());
        ImGui::PopStyleColor();
    };
    if (s.task) {
        ImGui::Spacing();
        coloured(t.taskDone ? kDoneColour : kTaskColour, trf("Task: {}", s.task->text.in(lang)));
        if (t.taskDone) {
            coloured(kDoneColour, trf("Done. {}", s.task->done.in(lang)));
        } else {
            if (t.hintShown) ImGui::TextWrapped("%s", trf("Hint: {}", s.task->hint.in(lang)).c_str());
            else if (ImGui::SmallButton(L("Hint").c_str())) t.hintShown = true;
            if (!t.hintShown) ImGui::SameLine();
            if (ImGui::SmallButton(L("Show me").c_str())) tourShowMe(s.task->showMe);
            noteItem("tour.show-task");
            tooltip("Does it for you: the scene changed as the task asks");
        }
    }
    if (s.question) {
        ImGui::Spacing();
        coloured(t.answered ? kDoneColour : kTaskColour, trf("Question: {}", s.question->text.in(lang)));
        if (t.answered) {
            ImGui::TextWrapped("%s", trf("The probe: {}", t.why).c_str());
            coloured(kDoneColour, s.question->answer.in(lang));
        } else {
            coloured(ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled),
                     probe_.open && probe_.error.empty() ? tr("Not this pixel: the probe window says what it is. Try another.")
                                                         : tr("Click a pixel in the view: the probe answers."));
            ImGui::PushID("question");
            if (ImGui::SmallButton(L("Show me").c_str())) tourShowMe(s.question->showMe);
            noteItem("tour.show-question");
            ImGui::PopID();
            tooltip("Clicks a pixel that answers it");
        }
    }
    ImGui::Spacing();
    ImGui::BeginDisabled(t.step == 0);
    if (ImGui::Button(L("< Back").c_str())) tourGo(t.step - 1);
    noteItem("tour.back");
    ImGui::EndDisabled();
    ImGui::SameLine();
    ImGui::BeginDisabled(t.step + 1 >= t.tour.steps.size());
    if (ImGui::Button(L("Next >").c_str())) tourGo(t.step + 1);
    noteItem("tour.next");
    ImGui::EndDisabled();
    ImGui::SameLine();
    if (ImGui::Button(L("Close tour").c_str())) t.open = false;
    tooltip("The tour's panel folds away; the Tour button beside the title brings it back at the same step");
    ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x);
    if (ImGui::BeginCombo("###tour.steps", fmt::format("{}. {}", t.step + 1, s.title.in(lang)).c_str(), ImGuiComboFlags_HeightLarge)) {
        for (std::size_t i = 0; i < t.tour.steps.size(); ++i) {
            const tour::Step& e = t.tour.steps[i];
            const std::string item = fmt::format("{}{} {}. {}###step{}", t.done.count(e.id) ? "* " : "", e.section, i + 1, e.title.in(lang), i);
            if (ImGui::Selectable(item.c_str(), i == t.step)) tourGo(i);
        }
        ImGui::EndCombo();
    }
    ImGui::Separator();
    tourBottom_ = ImGui::GetCursorScreenPos().y;
}

}  // namespace shadelab::view
