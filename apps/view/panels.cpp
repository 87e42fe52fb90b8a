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
#include <shadelab/shapes.h>

#include "app.h"
#include "text.h"
#include "widgets.h"

namespace shadelab::view {

namespace fs = std::filesystem;

// --- panels ------------------------------------------------------------------------------------

void App::panelMain() {
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    // Folded (a narrow window): a button over the view's corner opens the panel over the view.
    if (panelFolded()) {
        ImGui::SetNextWindowPos(ImVec2(4, 4));
        ImGui::Begin("##panels", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoTitleBar |
                                              ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoBackground);
        if (ImGui::Button(panelShown_ ? L("Hide the panel").c_str() : L("≡ Panel").c_str())) panelShown_ = !panelShown_;
        noteItem("panel");
        ImGui::End();
        if (!panelShown_) return;
    }
    const float top = panelFolded() ? 40.0f : 0.0f;
    ImGui::SetNextWindowPos(ImVec2(0, top));
    ImGui::SetNextWindowSize(ImVec2(std::min(panelWidth_, static_cast<float>(fw)), static_cast<float>(fh) - top));
    ImGui::Begin("shadelab##main", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                                                  ImGuiWindowFlags_NoTitleBar);
    // Room for the labels beside the fields (a Korean menu's word and scene key take more).
    ImGui::PushItemWidth(std::round((korean() ? 265.0f : 245.0f) * static_cast<float>(opt_.fontSize) / 17.0f));
    ImGui::TextUnformatted(fmt::format("shadelab-view — {}{}", fs::path(doc_.name()).filename().string(), doc_.modified() ? " *" : "").c_str());
    // The tour (docs/tour.md): the chapter step by step, from the title's line (its right end, where
    // there is room) — not while its own panel is open.
    if ((!opt_.tourDefault.empty() || tour_) && !touring()) {
        const std::string label = L("Tour");
        const float w = ImGui::CalcTextSize(tr("Tour")).x + 2.0f * ImGui::GetStyle().FramePadding.x;
        const float right = ImGui::GetWindowContentRegionMax().x - w;
        if (ImGui::GetItemRectMax().x - ImGui::GetWindowPos().x + 8.0f < right) ImGui::SameLine(right);
        if (ImGui::SmallButton(label.c_str())) startTour();
        noteItem("tour");
        tooltip("The chapter step by step: each step a scene, a task and a question the probe answers");
    }
    if (!status_.empty()) {  // the last message (a scene that did not read, a save), where it is seen
        ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.78f, 0.45f, 1.0f));
        ImGui::TextWrapped("%s", status_.c_str());
        ImGui::PopStyleColor();
    }
    // On a tour its step comes first, and the rest is folded away under one header.
    const bool touring = this->touring();
    if (touring) panelTour();
    if (!touring || ImGui::CollapsingHeader(L("All controls").c_str())) {
        panelFigure();
        panelFile();
        // The panels over the scene: what they change is applied after all three are drawn.
        SceneEdits edits;
        renderPanel(doc_, edits);
        lightsPanel(doc_, selectedLight_, static_cast<float>(opt_.fontSize) / 17.0f, edits);
        objectsPanel(doc_, selectedObject_, edits, [&](const char* key) { noteItem(key); });
        apply(edits);
        panelPlots();
        panelCode();
    }
    ImGui::PopItemWidth();
    ImGui::End();
}

// The figure open (a scene's, or a drawing): its number, title and caption, and what to look for
// in it — the gallery's "눈여겨볼 점", what a student reads beside the figure.
void App::panelFigure() {
    // A drawing is shown over the scene's figure: it is the one looked at.
    const std::optional<std::size_t> open = drawing_ ? std::optional<std::size_t>(drawing_->figure) : figure_;
    if (!open) return;
    const Figure& f = presets_.figure(*open);
    const std::string head = fmt::format("{} — {}###figure", trf("Figure {}", f.number()), f.title());
    if (!ImGui::CollapsingHeader(head.c_str(), ImGuiTreeNodeFlags_DefaultOpen)) return;
    if (const std::string caption = f.captionBeyondTitle(); !caption.empty()) ImGui::TextWrapped("%s", caption.c_str());
    if (!f.explain().empty()) {
        ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.62f, 0.82f, 1.0f, 1.0f));
        ImGui::TextUnformatted(tr("What to look for"));
        ImGui::PopStyleColor();
        ImGui::TextWrapped("%s", f.explain().c_str());
    }
    // What each pane sets itself: the panels below show the scene's value, not the panes' (the
    // Render panel's shading, a light's samples), and an edit of these keys shows in no pane.
    if (!drawing_) {
        std::vector<std::string> paths;
        for (const Pane& p : panes_)
            for (const SceneOverride& o : p.sets)
                if (std::find(paths.begin(), paths.end(), o.path) == paths.end()) paths.push_back(o.path);
        std::string fixed;
        for (const std::string& path : paths) {
            std::string values;
            for (const Pane& p : panes_) {
                const auto o = std::find_if(p.sets.begin(), p.sets.end(), [&](const SceneOverride& x) { return x.path == path; });
                values += (values.empty() ? "" : " | ") + (o == p.sets.end() ? std::string("—") : o->value);
            }
            fixed += fmt::format("\n  {} = {}", path, values);
        }
        if (!fixed.empty()) {
            ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
            ImGui::TextWrapped("%s", (tr("Each pane sets these itself, left to right (the panels below show the scene's own value):") + fixed).c_str());
            ImGui::PopStyleColor();
        }
    }
    ImGui::Spacing();
}

// A split's word as the menu names it: a shading method or a reflection model by the chapter's
// word, local and global by the model's name ("지역 조명모델 (local)"), a renderer as it is.
static std::string splitWordLabel(const std::string& w, bool allShading) {
    if (const auto s = fromName<ShadingMode>(w); s && allShading) return enumLabel(*s);
    if (const auto r = fromName<ReflectionModel>(w); r && !allShading) return enumLabel(*r);
    if (const ModelWord* m = modelWord(w)) return wordAndName(tr(m->label), w);
    return w;
}

void App::panelFile() {
    if (!ImGui::CollapsingHeader(L("Scene and view").c_str(), ImGuiTreeNodeFlags_DefaultOpen)) return;
    // Language
    int lang = korean() ? 1 : 0;
    if (ImGui::Combo(L("Language").c_str(), &lang, "English\0한국어\0")) i18n::setLanguage(lang ? Language::Korean : Language::English);
    tooltip("The language of every label (L)");
    // Backend
    // The viewer's renderers in its order (1, 2, 3, 4), those WebGL has in the browser (there the
    // path tracer's rays go through the page's own BVH, on the UI thread in steps).
    std::vector<std::string> backends, items;
    for (const std::string& name : backendNames(true)) {
        const BackendSpec& spec = *findBackend(name);
#ifdef SHADELAB_GLES
        if (spec.fixedFunction) continue;
#endif
        backends.push_back(name);
        items.push_back(fmt::format("{} ({})", name, tr(spec.label)));
    }
    int b = static_cast<int>(std::find(backends.begin(), backends.end(), backend_) - backends.begin());
    if (ImGui::Combo(L("Renderer").c_str(), &b, comboItems(items).c_str())) backend_ = backends[static_cast<std::size_t>(b)];
#ifdef SHADELAB_GLES
    tooltip("gl: WebGL 2 shaders (GLSL ES 3.00); cpu: the reference renderer, shown as a texture; pathtrace: the global model, refined a sample per pixel at a time (1, 2, 4)");
#else
    tooltip("gl: OpenGL 3.3 shaders; cpu: the reference renderer, shown as a texture; gl-fixed: the legacy fixed-function pipeline; pathtrace: the global model, refined a sample per pixel at a time (1, 2, 3, 4)");
#endif
    // Split: each choice shown as the panes will be named (the chapter's words in Korean).
    const std::vector<std::vector<std::string>> splits = {
        {}, {"flat", "gouraud", "phong"}, {"gouraud", "phong"}, {"phong", "blinn-phong"}, {"phong", "cook-torrance"}, {"lambert", "oren-nayar"}, {"cpu", "gl"},
        {"local", "global"}, {"shininess", "2", "20", "200"},
    };
    if (ImGui::BeginCombo(L("Split view").c_str(), splitLabel().c_str())) {
        for (const auto& words : splits) {
            std::string name;
            const bool allShading = std::all_of(words.begin(), words.end(), [](const std::string& w) { return fromName<ShadingMode>(w).has_value(); });
            for (const std::string& w : words) name += (name.empty() ? "" : " | ") + splitWordLabel(w, allShading);
            if (words.empty()) name = tr("off");
            if (const std::string sweep = sweepOfN(words); !sweep.empty()) name = sweep;
            if (ImGui::Selectable(name.c_str(), !figure_ && splitWords_ == words)) {
                try {
                    setSplit(words);
                } catch (const std::exception& e) {
                    status_ = e.what();  // (a scene with no material of its own to sweep)
                }
            }
        }
        ImGui::EndCombo();
    }
    tooltip("The same scene in two or three settings side by side, or with a parameter swept (a script's split shininess 2 20 200, split attenuation 1,0,0 1,0.2,0); drag the divider");
    // Figures, each number by its own title
    if (!presets_.figures().empty() && ImGui::BeginCombo(L("Open figure").c_str(), "")) {
        for (std::size_t i = 0; i < presets_.figures().size(); ++i) {
            const Figure& f = presets_.figure(i);
            const std::string item = fmt::format("{} — {}{}###fig{}", f.number(), f.title(), f.scene().empty() ? fmt::format(" ({})", tr("a drawing")) : "", i);
            if (ImGui::Selectable(item.c_str())) openFigure(i);
        }
        ImGui::EndCombo();
    }
    tooltip("The chapter's figures from the gallery, their panels side by side (a drawing is shown as the gallery draws it)");
    if (!presets_.scenes().empty() && ImGui::BeginCombo(L("Open demo scene").c_str(), "")) {
        for (const std::string& s : presets_.scenes())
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
            status_ = trf("saved {}", doc_.name());
        } catch (const std::exception& e) {
            status_ = e.what();
        }
    }
    tooltip("Writes the scene (with the view's size) to the path above");
    ImGui::SameLine();
    if (ImGui::Button(L("Screenshot").c_str())) {
        const std::string path = fs::path(doc_.name()).stem().string() + "-view.png";
        captures_.push_back({path, true});  // the 3D view, as `viewport` writes it
        status_ = trf("screenshot {}", path);
    }
    tooltip("Writes the 3D view as a PNG (<scene>-view.png) in the current folder");
    // Camera
    if (ImGui::Button(L("Reset camera").c_str()) && !originalCamera_.empty()) setValue("camera", Json::parse(originalCamera_));
    tooltip("The camera of the file as it was opened (R)");
    ImGui::SameLine();
    if (ImGui::Button(L("Fit to scene").c_str())) {
        // The bounding sphere of every object's world-space vertices.
        const Bounds bounds = worldBounds(doc_.scene().objects);
        const Vec3 lo = bounds.lo, hi = bounds.hi;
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

void App::panelProbe() {
    if (!probe_.open) return;
    float vx, vy, vw, vh;
    viewRect(vx, vy, vw, vh);
    // Placed after each click (it can be moved): in the largest free band around a letterboxed
    // view if there is room, else beside the click on the other half of the view, window-tall.
    int fw0 = 0, fh0 = 0;
    glfwGetFramebufferSize(window_, &fw0, &fh0);
    const bool underTour = touring() && tourBottom_ > 0.0f && (!panelFolded() || panelShown_) && static_cast<float>(fh0) - tourBottom_ >= 300.0f;
    if (!probe_.placed || underTour) {  // on a tour, under its panel as it grows (a task done, an answer shown)
        int fw = 0, fh = 0;
        glfwGetFramebufferSize(window_, &fw, &fh);
        const float W = static_cast<float>(fw), H = static_cast<float>(fh), panel = panelSpace(), areaW = W - panel;
        struct Band {
            float x, y, w, h;
        };
        const Band bands[] = {{panel, 0, areaW, vy}, {panel, vy + vh, areaW, H - vy - vh},
                              {panel, 0, vx - panel, H}, {vx + vw, 0, W - vx - vw, H}};
        const Band* best = nullptr;
        for (const Band& b : bands)
            if (b.w >= 380 && b.h >= 150 && (!best || b.w * b.h > best->w * best->h)) best = &b;
        ImVec2 pos, size;
        if (underTour) {  // under the tour's panel, the view left free
            size = ImVec2(std::min(panelWidth_, W), H - tourBottom_ - 8.0f);  // the panel's width: the table scrolls sideways
            pos = ImVec2(0.0f, tourBottom_ + 4.0f);
        } else if (best) {
            size = ImVec2(std::min(800.0f, best->w - 20), best->h - 20);  // room for the "why" column
            pos = ImVec2(best->x + 0.5f * (best->w - size.x), best->y + 10);
        } else {
            int x0 = 0, x1 = 0;
            paneColumns(static_cast<std::size_t>(probe_.pane), static_cast<int>(vw), x0, x1);
            const float clickX = vx + static_cast<float>(x0 + probe_.x);
            const bool right = clickX < panel + 0.5f * areaW;
            size = ImVec2(std::max(std::min(720.0f, areaW * 0.5f - 10.0f), std::min(360.0f, W - 20.0f)), H - 20.0f);
            pos = ImVec2(right ? W - size.x - 10.0f : panel + 10.0f, 10.0f);
        }
        ImGui::SetNextWindowPos(pos, ImGuiCond_Always);
        ImGui::SetNextWindowSize(size, ImGuiCond_Always);
        // On a tour with no room under its panel: folded to its title over the view (the tour's
        // panel says what the question needs; a click on the title opens it).
        if (!probe_.placed && touring()) {
            ImGui::SetNextWindowCollapsed(!underTour, ImGuiCond_Always);
            if (!underTour) ImGui::SetNextWindowPos(ImVec2(W - size.x - 10.0f, 10.0f), ImGuiCond_Always);  // folded: the view's top right, clear of a pane's label
        }
        probe_.placed = true;
    }
    ImGui::SetNextWindowBgAlpha(1.0f);  // opaque: the panels' text under it does not show through its own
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
    const std::string pane = panes_.size() > 1 ? fmt::format(" — {}", paneLabel(panes_[static_cast<std::size_t>(probe_.pane)])) : std::string();
    ImGui::Text("%s (%d, %d)%s", tr("pixel"), r.x, r.y, pane.c_str());
    if (!r.hit) {
        ImGui::TextUnformatted(tr("no surface: the background"));
    } else {
        ImGui::TextWrapped("%s %d: %s, %s %s, %s %u", tr("object"), r.object, shapeLabel(r.shape).c_str(), tr("material"),
                           r.material.empty() ? tr("GL default material") : materialLabel(r.material).c_str(), tr("face"), r.face);
        ImGui::TextWrapped("%s %s, %s %s", tr("shading"), enumLabel(r.shading).c_str(), tr("reflection"), enumLabel(r.reflection.model).c_str());
        ImGui::TextWrapped("%s", tr(r.shading == ShadingMode::Phong     ? N_("Phong: the normal interpolated and renormalized, lit at this pixel")
                                    : r.shading == ShadingMode::Gouraud ? N_("Gouraud: lit at the three vertices, the colours interpolated")
                                                                        : N_("flat: one colour for the face")));
        ImGui::TextUnformatted("I = Ke + Ka·A + Σ f_att·f_spot·(Ka·Ia + Kd·Id·max(N·L,0) + S)   (10.7)");
        if (r.texture) {  // the lookup that gave Kd here (docs/textures.md)
            const ProbeTexture& t = *r.texture;
            const TextureSample& s = t.sample;
            ImGui::Text("%s %s (%d×%d, %d %s)", tr("texture"), t.name.c_str(), t.width, t.height, t.levels, tr("levels"));
            ImGui::Text("(s, t) (%.4f %.4f)  ρ %.3f  λ %.3f  %s %d, %d (%.3f)", s.st.x, s.st.y, s.rho, s.lambda, tr("levels read"), s.level,
                        s.level2, s.mix);
            ImGui::Text("%s (%.4f %.4f %.4f)   Kd × %s (%.4f %.4f %.4f)", tr("texel"), s.value.r, s.value.g, s.value.b, tr("texel"), t.kd.r,
                        t.kd.g, t.kd.b);
            if (r.shading != ShadingMode::Phong)
                ImGui::TextWrapped("%s: (%.4f %.4f %.4f) + %s × (%.4f %.4f %.4f)",
                                   tr("textured: the diffuse terms lit apart, colour = rest + texel × diffuse"), t.rest.r, t.rest.g, t.rest.b,
                                   tr("texel"), t.diffuse.r, t.diffuse.g, t.diffuse.b);
        }
        bool anyArea = false;  // an area light's samples counted: each may be a row
        for (std::size_t e = 0; e < r.evaluations.size(); ++e) {
            const Evaluation& ev = r.evaluations[e];
            if (r.evaluations.size() > 1) ImGui::Text("%s %zu (%s %.3f)", tr("vertex"), e, tr("weight"), r.weights[static_cast<int>(e)]);
            ImGui::Text("P (%.3f %.3f %.3f)  N (%.3f %.3f %.3f)", ev.at.P.x, ev.at.P.y, ev.at.P.z, ev.at.N.x, ev.at.N.y, ev.at.N.z);
            ImGui::Text("Ke (%.4f %.4f %.4f)   Ka·A (%.4f %.4f %.4f)", ev.emission.r, ev.emission.g, ev.emission.b, ev.globalAmbient.r,
                        ev.globalAmbient.g, ev.globalAmbient.b);
            // The columns eq. 10.7 needs: the distance, N·L, the specular lobe's cosine and its
            // factor, f_att and f_spot, and the two terms. An area light is one row, its samples
            // summed (each sample a row when asked).
            const ReflectionModel model = r.reflection.model;
            const bool ct = model == ReflectionModel::CookTorrance, lobe = model != ReflectionModel::Lambert && model != ReflectionModel::OrenNayar;
            const char* cosine = model == ReflectionModel::Phong ? "R·V" : "N·H";
            const char* factor = model == ReflectionModel::Phong ? "(R·V)^n" : ct ? tr("microfacet D") : "(N·H)^n";
            const std::vector<AreaSamples> areas = areaSamples(r, ev);
            // A column only where it says something: D beside a light with a position, f_att where
            // some light is attenuated, f_spot where one has a cone.
            bool anyD = false, anyAtt = false, anySpot = false;
            for (const LightTerms& t : ev.lights) {
                const PunctualLight& l = r.lights[static_cast<std::size_t>(t.index)];
                anyD |= l.type != PunctualLight::Type::Directional;
                anyAtt |= t.inc.fAtt != 1.0f;
                anySpot |= l.hasCone;
            }
            const int columns = 4 + anyD + 2 * lobe + anyAtt + anySpot;
            int rows = static_cast<int>(ev.lights.size());
            for (const AreaSamples& a : areas) rows += showSamples_ ? 1 : 1 - a.samples;
            // Scrolled sideways in a narrow window: as tall as its rows, and the scroll bar.
            const float height = static_cast<float>(rows + 1) * (ImGui::GetTextLineHeight() + 2.0f * ImGui::GetStyle().CellPadding.y + 1.0f) +
                                 ImGui::GetStyle().ScrollbarSize + 4.0f;
            if (ImGui::BeginTable(fmt::format("terms{}", e).c_str(), columns,
                                  ImGuiTableFlags_Borders | ImGuiTableFlags_SizingFixedFit | ImGuiTableFlags_ScrollX, ImVec2(0.0f, height))) {
                ImGui::TableSetupColumn(tr("light"));
                if (anyD) ImGui::TableSetupColumn("D");
                ImGui::TableSetupColumn("N·L");
                if (lobe) ImGui::TableSetupColumn(cosine), ImGui::TableSetupColumn(factor);
                if (anyAtt) ImGui::TableSetupColumn("f_att");
                if (anySpot) ImGui::TableSetupColumn("f_spot");
                for (const char* h : {tr("diffuse"), tr("specular")}) ImGui::TableSetupColumn(h);
                ImGui::TableHeadersRow();
                auto row = [&](const std::string& name, const LightTerms* t, Rgb diffuse, Rgb specular) {
                    ImGui::TableNextRow();
                    ImGui::TableNextColumn();
                    ImGui::TextUnformatted(name.c_str());
                    auto num = [&](float v) {
                        ImGui::TableNextColumn();
                        if (t) ImGui::Text("%.4g", v);
                    };
                    if (anyD) num(t ? t->inc.distance : 0.0f);
                    num(t ? t->NoL : 0.0f);
                    if (lobe) {
                        num(t ? (model == ReflectionModel::Phong ? t->RoV : t->NoH) : 0.0f);
                        num(t ? (ct ? t->D : t->specFactor) : 0.0f);
                    }
                    if (anyAtt) num(t ? t->inc.fAtt : 0.0f);
                    if (anySpot) num(t ? t->inc.fSpot : 0.0f);
                    // A grey term as one number (white light on a grey surface), a colour as three.
                    for (const Rgb& c : {diffuse, specular}) {
                        ImGui::TableNextColumn();
                        if (c.r == c.g && c.g == c.b) ImGui::Text("%.3f", c.r);
                        else ImGui::Text("%.3f %.3f %.3f", c.r, c.g, c.b);
                    }
                };
                for (std::size_t i = 0; i < ev.lights.size(); ++i) {
                    const LightTerms& t = ev.lights[i];
                    const auto area = std::find_if(areas.begin(), areas.end(), [&](const AreaSamples& a) { return a.first == t.index; });
                    if (area != areas.end()) {  // the area light's samples summed, in one row
                        Rgb d(0.0f), sp(0.0f);
                        for (int k = 0; k < area->samples && i + static_cast<std::size_t>(k) < ev.lights.size(); ++k)
                            d += ev.lights[i + static_cast<std::size_t>(k)].diffuse, sp += ev.lights[i + static_cast<std::size_t>(k)].specular;
                        row(trf("{} (area, {} samples)", area->sceneLight, area->samples), nullptr, d, sp);
                        if (!showSamples_) {
                            i += static_cast<std::size_t>(area->samples) - 1;
                            continue;
                        }
                    }
                    std::string name;
                    if (t.shadowed && t.occluder >= 0) name = trf("{} (in the shadow of object {})", t.index, t.occluder);
                    else name = fmt::format("{}{}", t.index, t.shadowed ? tr(" (in shadow)") : t.NoL <= 0.0f ? tr(" (faces away)") : "");
                    row(name, &t, t.diffuse, t.specular);
                }
                ImGui::EndTable();
            }
            if (!areas.empty()) {
                for (const AreaSamples& a : areas) ImGui::TextWrapped("%s", describe(a).c_str());
                anyArea = true;
            }
            // What kind each light is (its L, D and f_att here), and why a light's terms are zero
            // where they are, a spot's angle beside its cutoff: a line each, as `shadelab probe` says it.
            for (const LightTerms& t : ev.lights) {
                const PunctualLight& l = r.lights[static_cast<std::size_t>(t.index)];
                if (l.sample > 0) continue;  // an area light's first sample speaks for it
                const std::string said = describe(explainLight(l, t));
                const std::string kind = l.sample == 0 || e > 0 ? std::string() : describeKind(l, t);  // (Gouraud: the first vertex's)
                if (!kind.empty()) ImGui::TextWrapped("%s", trf("light {}: {}", t.index, kind).c_str());
                if (!said.empty() && l.sample < 0) ImGui::TextWrapped("%s", trf("light {}: {}", t.index, said).c_str());
            }
            ImGui::Text("%s (%.4f %.4f %.4f)", tr("sum"), ev.sum.r, ev.sum.g, ev.sum.b);
        }
        if (anyArea) ImGui::Checkbox(L("Each sample a row").c_str(), &showSamples_);
        if (probe_.gouraud) {
            ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.86f, 0.45f, 1.0f));
            ImGui::TextWrapped("%s", describe(*probe_.gouraud).c_str());
            ImGui::PopStyleColor();
        }
        ImGui::Text("%s (%.4f %.4f %.4f) → %s (%.4f %.4f %.4f)", tr("colour"), r.color.r, r.color.g, r.color.b, tr("clamped"), r.clamped.r,
                    r.clamped.g, r.clamped.b);
        ImGui::TextWrapped("%s", trf("why: {}", describe(dominantTerm(r))).c_str());
    }
    ImGui::Text("%s (%u, %u, %u)", tr("8-bit"), r.rgb8[0], r.rgb8[1], r.rgb8[2]);
    // A dark pixel written linearly (as GL writes, the chapter's images too) looks darker than the
    // light it stands for: what sRGB encoding would write, for comparison.
    if (!r.srgb && std::max({r.rgb8[0], r.rgb8[1], r.rgb8[2]}) < 64) {
        auto srgb = [](float c) {
            c = std::clamp(c, 0.0f, 1.0f);
            return static_cast<int>(std::lround(255.0f * (c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f)));
        };
        const Rgb& c = r.hit ? r.clamped : r.background;
        ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
        ImGui::TextWrapped("%s", trf("linear encoding (render.encoding): a dark value on screen is darker than the light it stands for; "
                                     "encoded as sRGB it would be ({}, {}, {})",
                                     srgb(c.r), srgb(c.g), srgb(c.b)).c_str());
        ImGui::PopStyleColor();
    }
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

// A curve with numbered axes: n values at even steps of x over [x0, x1], y from 0 to the largest;
// a numbered tick every `step` of x; the probed x marked (NaN: none); the x and y under the
// mouse in a tooltip.
// The y axis reaches the largest value from index `from` on (an attenuation that is huge near
// D = 0 leaves the rest of its curve visible: the line leaves the top there).
static void curve(const char* id, const float* v, int n, float x0, float x1, float step, const char* unit, float mark, int from = 0) {
    const float W = ImGui::GetContentRegionAvail().x, H = 84.0f, line = ImGui::GetTextLineHeight();
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    float top = 0.0f;
    for (int i = from; i < n; ++i) top = std::max(top, v[i]);
    if (!(top > 0.0f)) top = 1.0f;
    const std::string topText = fmt::format("{:.3g}", top);
    const float left = ImGui::CalcTextSize(topText.c_str()).x + 6.0f;
    const ImVec2 a(p0.x + left, p0.y + 4.0f), b(p0.x + W - 8.0f, p0.y + H);
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddRectFilled(a, b, IM_COL32(30, 36, 52, 255));
    const ImU32 text = ImGui::GetColorU32(ImGuiCol_TextDisabled);
    auto X = [&](float x) { return a.x + (x - x0) / (x1 - x0) * (b.x - a.x); };
    auto Y = [&](float y) { return b.y - std::min(y, 1.05f * top) / top * (b.y - a.y); };
    for (float x = x0; x <= x1 + 1e-3f; x += step) {  // the ticks and their numbers
        dl->AddLine(ImVec2(X(x), b.y), ImVec2(X(x), b.y + 4.0f), text);
        const std::string t = fmt::format("{:g}{}", x, unit);
        const float tw = ImGui::CalcTextSize(t.c_str()).x;
        dl->AddText(ImVec2(std::clamp(X(x) - 0.5f * tw, a.x, b.x - tw), b.y + 5.0f), text, t.c_str());
    }
    dl->AddText(ImVec2(p0.x, a.y - 2.0f), text, topText.c_str());
    dl->AddText(ImVec2(p0.x + left - 6.0f - ImGui::CalcTextSize("0").x, b.y - line), text, "0");
    for (int i = 1; i < n; ++i)
        dl->AddLine(ImVec2(X(x0 + (x1 - x0) * static_cast<float>(i - 1) / static_cast<float>(n - 1)), Y(v[i - 1])),
                    ImVec2(X(x0 + (x1 - x0) * static_cast<float>(i) / static_cast<float>(n - 1)), Y(v[i])), IM_COL32(220, 220, 230, 255), 1.5f);
    if (mark >= x0 && mark <= x1) {  // the probed pixel's value
        const int k = static_cast<int>(std::lround((mark - x0) / (x1 - x0) * static_cast<float>(n - 1)));
        dl->AddLine(ImVec2(X(mark), a.y), ImVec2(X(mark), b.y), IM_COL32(255, 200, 90, 200));
        dl->AddCircleFilled(ImVec2(X(mark), Y(v[std::clamp(k, 0, n - 1)])), 4.0f, IM_COL32(255, 200, 90, 255));
    }
    ImGui::InvisibleButton(id, ImVec2(W, H + line + 8.0f));
    if (ImGui::IsItemHovered()) {
        const float x = std::clamp(x0 + (ImGui::GetIO().MousePos.x - a.x) / (b.x - a.x) * (x1 - x0), x0, x1);
        const int k = std::clamp(static_cast<int>(std::lround((x - x0) / (x1 - x0) * static_cast<float>(n - 1))), 0, n - 1);
        ImGui::SetTooltip("%s", fmt::format("{:.3g}{} → {:.4g}", x0 + (x1 - x0) * static_cast<float>(k) / static_cast<float>(n - 1), unit, v[k]).c_str());
    }
}

// The specular lobe of the selected object's material and the attenuation of the selected light,
// each with its parameter in the legend and the probed pixel's angle or distance marked.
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
        // Each model's factor of the cosine, and what the plot shows (a switch: a new model is a
        // -Wswitch warning here).
        const float alpha = alphaFromRoughness(m.roughness);
        const auto lobe = [&](float c) -> std::pair<float, const char*> {
            switch (model) {
                case ReflectionModel::Phong: return {specularPhong(1.0f, c, m.shininess), N_("(R·V)^n against the angle between R and V")};
                case ReflectionModel::BlinnPhong: return {specularBlinnPhong(1.0f, c, m.shininess), N_("(N·H)^n against the angle between N and H")};
                case ReflectionModel::CookTorrance: return {microfacetD(c, alpha, mf.distribution), N_("D against the angle between N and H")};
                case ReflectionModel::Lambert:
                case ReflectionModel::OrenNayar: return {c, N_("cos θ: no specular lobe")};
            }
            return {c, ""};
        };
        float values[91];
        for (int a = 0; a <= 90; ++a) values[a] = lobe(std::cos(glm::radians(static_cast<float>(a)))).first;
        const char* what = lobe(1.0f).second;
        const std::string parameter = model == ReflectionModel::CookTorrance ? trf("roughness m = {:.3g}", m.roughness)
                                      : model == ReflectionModel::Phong || model == ReflectionModel::BlinnPhong ? trf("shininess n = {}", fmt::format("{:.3g}", m.shininess))
                                                                                                                : std::string();
        ImGui::TextWrapped("%s", trf("object {}: {}", selectedObject_, tr(what)).c_str());
        if (!parameter.empty()) ImGui::TextUnformatted(parameter.c_str());
        // The probed pixel's angle, where it shows this object: from its first light's cosine.
        float mark = std::nanf("");
        const ProbeResult& pr = probe_.result;
        if (probe_.open && pr.hit && !pr.evaluations.empty() && !pr.evaluations.front().lights.empty() &&
            probe_.panes == panes_.generation() && static_cast<std::size_t>(probe_.pane) < panes_.size() &&
            static_cast<std::size_t>(pr.object) < paneScene(static_cast<std::size_t>(probe_.pane)).objects.size() &&
            paneScene(static_cast<std::size_t>(probe_.pane)).objects[static_cast<std::size_t>(pr.object)].source == it->source) {
            const LightTerms& t = pr.evaluations.front().lights.front();
            const float c = model == ReflectionModel::Phong ? t.RoV : t.NoH;
            if (c > 0.0f) mark = glm::degrees(std::acos(std::min(c, 1.0f)));
        }
        curve("##lobe", values, 91, 0.0f, 90.0f, 15.0f, "°", mark);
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
            ImGui::TextWrapped("%s", trf("light {}: f_att = 1/({} + {}·D + {}·D²), D 0 … 10", selectedLight_, att.a, att.b, att.c).c_str());
            // The probed pixel's distance to this light (its first sample, for an area light).
            float mark = std::nanf("");
            const ProbeResult& pr = probe_.result;
            if (probe_.open && pr.hit && !pr.evaluations.empty())
                for (const LightTerms& t : pr.evaluations.front().lights)
                    if (static_cast<std::size_t>(t.index) < pr.lights.size() && pr.lights[static_cast<std::size_t>(t.index)].source == selectedLight_) {
                        mark = t.inc.distance;
                        break;
                    }
            curve("##att", values, 101, 0.0f, 10.0f, 1.0f, "", mark, 5);  // from D = 0.5: 1/D² is infinite at 0
        } else {
            ImGui::TextUnformatted(tr("a directional light is not attenuated"));
        }
    }
}

void App::panelHelp() {
    if (!showHelp_) return;
    ImGui::SetNextWindowPos(ImVec2(panelSpace() + 40, 40), ImGuiCond_FirstUseEver);
    if (!ImGui::Begin(L("Keys and mouse (F1)").c_str(), &showHelp_, ImGuiWindowFlags_AlwaysAutoResize)) {
        ImGui::End();
        return;
    }
    // The mouse's actions in words, the keys as they are.
    struct Row {
        const char* what;
        bool words;
        const char* does;
    };
    const Row rows[] = {{N_("left drag"), true, N_("orbit the camera round its target")},
                        {N_("right or middle drag"), true, N_("pan")},
                        {N_("wheel"), true, N_("zoom")},
                        {N_("click"), true, N_("probe the pixel: the equation, term by term")},
                        {N_("drag a light marker"), true, N_("move the light")},
                        {N_("drag a divider"), true, N_("move the split")},
                        {"1 2 3 4", false, N_("renderer gl, cpu, gl-fixed, pathtrace")},
                        {"R", false, N_("reset the camera")},
                        {"M", false, N_("light markers on or off")},
                        {"P", false, N_("the lobe and attenuation plots")},
                        {"L", false, N_("English or Korean")},
                        {"Ctrl+S", false, N_("save the scene")},
                        {"Ctrl+Q", false, N_("quit")},
                        {"F1", false, N_("this list")}};
    if (ImGui::BeginTable("keys", 2, ImGuiTableFlags_SizingFixedFit)) {
        for (const Row& r : rows) {
            ImGui::TableNextRow();
            ImGui::TableNextColumn();
            ImGui::TextUnformatted(r.words ? tr(r.what) : r.what);
            ImGui::TableNextColumn();
            ImGui::TextUnformatted(tr(r.does));
        }
        ImGui::EndTable();
    }
    ImGui::End();
}

// A figure that is a drawing (or plots alone): the gallery's image of it over the view, fitted,
// with its caption, until it is closed.
void App::panelDrawing() {
    if (!drawing_) return;
    Drawing& d = *drawing_;
    if (!d.texture) {
        glGenTextures(1, &d.texture);
        glBindTexture(GL_TEXTURE_2D, d.texture);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, d.image.width, d.image.height, 0, GL_RGB, GL_UNSIGNED_BYTE, d.image.rgb.data());
    }
    const Figure& f = presets_.figure(d.figure);
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    const float aw = static_cast<float>(fw) - panelSpace(), ah = static_cast<float>(fh);
    ImGui::SetNextWindowPos(ImVec2(panelSpace() + 10.0f, 10.0f), ImGuiCond_Always);
    ImGui::SetNextWindowSize(ImVec2(aw - 20.0f, ah - 20.0f), ImGuiCond_Always);
    bool open = true;
    const std::string title = fmt::format("{} — {}###drawing", trf("Figure {}", f.number()), f.title());
    if (ImGui::Begin(title.c_str(), &open, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse)) {
        if (const std::string caption = f.captionBeyondTitle(); !caption.empty()) ImGui::TextWrapped("%s", caption.c_str());
        const ImVec2 room = ImGui::GetContentRegionAvail();
        const float scale = std::min(room.x / static_cast<float>(d.image.width), room.y / static_cast<float>(d.image.height));
        const ImVec2 size(static_cast<float>(d.image.width) * scale, static_cast<float>(d.image.height) * scale);
        ImGui::SetCursorPosX(ImGui::GetCursorPosX() + 0.5f * (room.x - size.x));
        ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(d.texture)), size);
    }
    ImGui::End();
    if (!open) closeDrawing();
}

// The lowest point of pane i's objects, world space (where a spotlight's cone meets the floor),
// kept until the pane's scene changes.
float App::paneFloor(std::size_t i) {
    const Pane& p = panes_[i];
    const std::pair<std::uint64_t, std::uint64_t> key{panes_.generation(), p.sceneVersion};
    auto& [seen, y] = floors_[i];
    if (seen != key) {
        seen = key;
        y = worldBounds(paneScene(i).objects).lo.y;
    }
    return y;
}

// A pane's label over its corner: its name (a split's word as the menus name it, or a figure's
// panel label in the UI's language), its renderer (not twice where the split names renderers),
// and what is still coming: a trace's samples, a preview, a refinement's parts.
std::string App::overlayLabel(const Pane& p) const {
    const std::string name = p.shading ? enumLabel(*p.shading) : p.reflection ? enumLabel(*p.reflection) : paneLabel(p);
    std::string label = panes_.size() > 1 && name != p.drawnBackend ? name + "  · " : "";
    label += p.drawnBackend;
    if (p.trace) label += "  · " + trf("{} samples, {:.1f}/s", p.samples, p.samplesPerSecond);
    if (p.shown > 1) label += "  · " + trf("preview at 1/{} size", p.shown);
    // Refining: the image sums k of the N parts of each area light's samples; the exact frame follows.
    if (p.refine.done > 0) label += "  · " + trf("refining {}/{}", p.refine.done, p.refine.chunks);
    if (!p.pinned.empty()) label += "\n" + trf("this pane keeps its own {}", p.pinned);
    return label;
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
        const float x0 = vx + (i == 0 ? 0.0f : panes_.dividers()[i - 1] * vw);
        if (i > 0) dl->AddLine(ImVec2(x0, vy), ImVec2(x0, vy + vh), IM_COL32(255, 255, 255, 200), 2.0f);
        const Pane& p = panes_[i];
        const std::string label = overlayLabel(p);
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
    // The figure open: its number and title along the bottom of the view, and under them its
    // caption where that says more than the title.
    if (figure_ && !touring()) {  // (on a tour, its panel says what the figure is: the panes stay clear)
        const Figure& f = presets_.figure(*figure_);
        std::string caption = fmt::format("{} — {}", trf("Figure {}", f.number()), f.title());
        if (const std::string more = f.captionBeyondTitle(); !more.empty()) caption += "\n" + more;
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
        const Scene& ps = paneScene(pp);  // its own lights: a pane's settings may change them
        const Camera& pc = ps.camera;
        const float pd = glm::length(pc.target - pc.eye);
        for (std::size_t i = 0; i < ps.lights.size(); ++i) {
            const ImU32 col = static_cast<int>(i) == selectedLight_ ? IM_COL32(255, 230, 80, 255) : IM_COL32(255, 200, 60, 220);
            std::visit([&](const auto& l) {
                using T = std::decay_t<decltype(l)>;
                ImVec2 s, e;
                if constexpr (std::is_same_v<T, DirectionalLight>) {
                    const Vec3 at = pc.target - glm::normalize(l.direction) * (0.5f * pd);
                    if (proj(at, s) && proj(at + glm::normalize(l.direction) * (0.15f * pd), e)) {
                        dl->AddLine(s, e, col, 2.0f);
                        dl->AddCircle(s, 7.0f, col, 12, 2.0f);
                    }
                } else {
                    if (!proj(l.position, s)) return;
                    dl->AddCircleFilled(s, 6.0f, col);
                    dl->AddCircle(s, 9.0f, IM_COL32(0, 0, 0, 200), 16, 1.5f);
                    if constexpr (std::is_same_v<T, SpotLight>) {
                        // The cone: its axis and its edge, drawn to where it meets the lowest surface
                        // (the floor: the lit disc's edge there), else a quarter of the view's depth out.
                        const Vec3 S = glm::normalize(l.direction);
                        const float len = 0.3f * pd, floorY = paneFloor(pp);
                        const auto toFloor = [&](Vec3 d, float fallback) {
                            const float t = d.y < -1e-3f && l.position.y > floorY ? (floorY - l.position.y) / d.y : -1.0f;
                            return l.position + d * (t > 0.0f && t < 4.0f * pd ? t : fallback);
                        };
                        if (proj(toFloor(S, len), e)) dl->AddLine(s, e, col, 1.5f);
                        if (l.cutoff < 90.0f) {
                            const Vec3 a = glm::normalize(glm::cross(S, std::abs(S.y) < 0.9f ? Vec3(0, 1, 0) : Vec3(1, 0, 0)));
                            const Vec3 b = glm::cross(S, a);
                            const float cc = std::cos(glm::radians(l.cutoff)), sc = std::sin(glm::radians(l.cutoff));
                            ImVec2 prev;
                            bool havePrev = false;
                            for (int k = 0; k <= 32; ++k) {
                                const float t = 6.2831853f * static_cast<float>(k) / 32.0f;
                                const Vec3 p = toFloor(glm::normalize(S * cc + (a * std::cos(t) + b * std::sin(t)) * sc), len / cc);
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
                    // An area light of one sample is a point light (figure 10-7): its marker alone.
                    if constexpr (std::is_same_v<T, AreaLight>) if (l.samplesU * l.samplesV > 1) {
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
            }, ps.lights[i]);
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
        ImGui::TextUnformatted(trf("{} has changes that are not saved.", doc_.name()).c_str());
        auto proceed = [&] {
            const Pending p = pending_;
            pending_ = Pending::None;
            if (p == Pending::Quit) {
                exitCode_ = 0;
            } else if (p == Pending::Tour || p == Pending::TourStep) {  // the tour's step replaces the scene
                doc_.markSaved();
                tourDocument_ = true;
                if (p == Pending::Tour) startTour();
                else tourGo(pendingStep_);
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
        noteItem("discard");
        ImGui::SameLine();
        if (ImGui::Button(L("Cancel").c_str())) {
            pending_ = Pending::None;
            ImGui::CloseCurrentPopup();
        }
        ImGui::EndPopup();
    }
}

}  // namespace shadelab::view
