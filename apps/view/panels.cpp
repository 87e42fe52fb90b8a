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

namespace shadelab::view {

namespace fs = std::filesystem;

// --- panels ------------------------------------------------------------------------------------

// A label with a stable id: the text changes with the language, the id ("###" and the msgid)
// does not, so a header stays open across a change of language.
static std::string L(const char* msgid) { return std::string(tr(msgid)) + "###" + msgid; }

static void tooltip(const char* msgid) {
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", tr(msgid));
}

// A combo box of an enum's values, each as the menus name it ("구로 셰이딩 (gouraud)").
template <class E>
bool comboEnum(const char* label, E& value, const char* help) {
    bool changed = false;
    if (ImGui::BeginCombo(L(label).c_str(), enumLabel(value).c_str())) {
        for (const auto& [v, n] : names<E>())
            if (ImGui::Selectable(enumLabel(v).c_str(), v == value)) {
                value = v;
                changed = true;
            }
        ImGui::EndCombo();
    }
    tooltip(help);
    return changed;
}

// ImGui::Combo's items: the texts, each ended by a NUL.
static std::string comboItems(const std::vector<std::string>& items) {
    std::string out;
    for (const std::string& i : items) {
        out += i;
        out += '\0';
    }
    return out;
}

void App::panelMain() {
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(ImVec2(panelWidth_, static_cast<float>(fh)));
    ImGui::Begin("shadelab##main", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                                                  ImGuiWindowFlags_NoTitleBar);
    // Room for the labels beside the fields (a Korean menu's word and scene key take more).
    ImGui::PushItemWidth(std::round((korean() ? 265.0f : 245.0f) * static_cast<float>(opt_.fontSize) / 17.0f));
    ImGui::TextUnformatted(fmt::format("shadelab-view — {}{}", fs::path(doc_.name()).filename().string(), doc_.modified() ? " *" : "").c_str());
    if (!status_.empty()) {  // the last message (a scene that did not read, a save), where it is seen
        ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.78f, 0.45f, 1.0f));
        ImGui::TextWrapped("%s", status_.c_str());
        ImGui::PopStyleColor();
    }
    panelFigure();
    panelFile();
    panelRender();
    panelLights();
    panelObjects();
    panelPlots();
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
    ImGui::Spacing();
}

void App::panelFile() {
    if (!ImGui::CollapsingHeader(L("Scene and view").c_str(), ImGuiTreeNodeFlags_DefaultOpen)) return;
    // Language
    int lang = korean() ? 1 : 0;
    if (ImGui::Combo(L("Language").c_str(), &lang, "English\0한국어\0")) i18n::setLanguage(lang ? Language::Korean : Language::English);
    tooltip("The language of every label (L)");
    // Backend
    // The viewer's renderers in its order (1, 2, 3), those WebGL has in the browser.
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
    tooltip("gl: WebGL 2 shaders (GLSL ES 3.00); cpu: the reference renderer, shown as a texture (1, 2)");
#else
    tooltip("gl: OpenGL 3.3 shaders; cpu: the reference renderer, shown as a texture; gl-fixed: the legacy fixed-function pipeline (1, 2, 3)");
#endif
    // Split: each choice shown as the panes will be named (the chapter's words in Korean).
    const std::vector<std::vector<std::string>> splits = {
        {}, {"flat", "gouraud", "phong"}, {"gouraud", "phong"}, {"phong", "blinn-phong"}, {"phong", "cook-torrance"}, {"lambert", "oren-nayar"}, {"cpu", "gl"},
    };
    if (ImGui::BeginCombo(L("Split view").c_str(), splitLabel().c_str())) {
        for (const auto& words : splits) {
            std::string name;
            const bool allShading = std::all_of(words.begin(), words.end(), [](const std::string& w) { return fromName<ShadingMode>(w).has_value(); });
            for (const std::string& w : words) {
                const auto s = allShading ? fromName<ShadingMode>(w) : std::nullopt;
                const auto r = allShading ? std::nullopt : fromName<ReflectionModel>(w);
                name += (name.empty() ? "" : " | ") + (s ? enumLabel(*s) : r ? enumLabel(*r) : w);
            }
            if (words.empty()) name = tr("off");
            if (ImGui::Selectable(name.c_str(), !figure_ && splitWords_ == words)) setSplit(words);
        }
        ImGui::EndCombo();
    }
    tooltip("The same scene in two or three settings side by side; drag the divider");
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
    if (comboEnum(N_("Shading"), r.shading, N_("flat: one colour per face; gouraud: colours at the vertices, interpolated; phong: normals interpolated, lit per pixel")))
        setValue("render.shading", std::string(nameOf(r.shading)));
    if (comboEnum(N_("Reflection"), r.reflection, N_("The specular model of eq. 10.7 (and Oren-Nayar's diffuse)")))
        setValue("render.reflection", std::string(nameOf(r.reflection)));
    if (r.reflection == ReflectionModel::CookTorrance) {
        if (comboEnum(N_("Microfacet D"), r.microfacet.distribution, N_("The distribution of microfacet normals")))
            setValue("render.microfacet.distribution", std::string(nameOf(r.microfacet.distribution)));
        if (comboEnum(N_("Microfacet G"), r.microfacet.geometry, N_("Shadowing and masking")))
            setValue("render.microfacet.geometry", std::string(nameOf(r.microfacet.geometry)));
    }
    if (comboEnum(N_("Viewer"), r.viewer, N_("local: V towards the eye at every point; infinite: one V for the whole image")))
        setValue("render.viewer", std::string(nameOf(r.viewer)));
    if (comboEnum(N_("Flat source"), r.flatSource, N_("centroid: the face lit at its centre (the chapter); provoking: GL's last vertex")))
        setValue("render.flat_source", std::string(nameOf(r.flatSource)));
    if (comboEnum(N_("Encoding"), r.encoding, N_("linear: GL's default; srgb: brighter on a projector")))
        setValue("render.encoding", std::string(nameOf(r.encoding)));
    if (ImGui::Checkbox(L("Two-sided").c_str(), &r.twoSided)) setValue("render.two_sided", r.twoSided);
    tooltip("Light back faces with the flipped normal");
    ImGui::SameLine();
    if (ImGui::Checkbox(L("Cull back faces").c_str(), &r.cullBackfaces)) setValue("render.cull_backfaces", r.cullBackfaces);
    ImGui::SameLine();
    if (ImGui::Checkbox(L("Shadows").c_str(), &r.shadows)) setValue("render.shadows", r.shadows);
    tooltip("The local model with shadows: a light adds its diffuse and specular terms only where nothing blocks it (cpu: exact shadow rays; gl: shadow maps; not gl-fixed)");
    Rgb a = doc_.scene().ambient;
    if (ImGui::ColorEdit3(L("Global ambient A").c_str(), &a[0], ImGuiColorEditFlags_Float | ImGuiColorEditFlags_HDR)) setValue("ambient", rgbJson(a));
    tooltip("GL's LIGHT_MODEL_AMBIENT: Ka·A is added at every point");
}

void App::panelLights() {
    if (!ImGui::CollapsingHeader(L("Lights").c_str(), ImGuiTreeNodeFlags_DefaultOpen)) return;
    const Scene& scene = doc_.scene();
    static int addKind = 0;
    ImGui::SetNextItemWidth(std::round((korean() ? 140.0f : 120.0f) * static_cast<float>(opt_.fontSize) / 17.0f));
    ImGui::Combo("##addkind", &addKind, comboItems({displayName(LightKind::Point), displayName(LightKind::Directional), displayName(LightKind::Spot),
                                                    displayName(LightKind::Area)}).c_str());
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
                                            tr("Light"), i, enumLabel(kindOf(light)).c_str());
        if (ImGui::IsItemClicked()) selectedLight_ = static_cast<int>(i);
        if (open) {
            LightKind kind = kindOf(light);
            if (comboEnum(N_("Type"), kind, N_("point, directional, spot or area (distributed point lights)"))) {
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
                bool casts = l.shadows;
                if (ImGui::Checkbox(L("Casts shadows").c_str(), &casts)) setValue(base + ".shadows", casts);
                tooltip("With shadows on: whether this light is blocked by objects");
                // Intensities: a colour and a strength each.
                const std::pair<const char*, Rgb> colours[] = {{"ia", l.color.ia}, {"id", l.color.id}, {"is", l.color.is}};
                for (const auto& [key, value] : colours) {
                    const float k = std::max({value.r, value.g, value.b});
                    Rgb c = k > 0.0f ? value / k : Rgb(0.0f);
                    float strength = k;
                    ImGui::PushID(key);
                    const std::string label = fmt::format("I{} ({})", key + 1, tr(key[1] == 'a' ? N_("ambient") : key[1] == 'd' ? N_("diffuse") : N_("specular")));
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
                        {N_("constant"), {1, 0, 0}}, {N_("linear in D"), {0, 1, 0}}, {N_("quadratic in D"), {0, 0, 1}}, {N_("all three"), {1, 0.1f, 0.01f}}};
                    for (const auto& [name, p] : presets) {
                        if (ImGui::SmallButton(fmt::format("{}###{}", tr(name), name).c_str())) setValue(base + ".attenuation", Json::array({p[0], p[1], p[2]}));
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

// A shape's keys (the library's shape table), each its slider, labelled with the key.
static const std::vector<ShapeParam>& shapeKeys(const std::string& shape) {
    static const std::vector<ShapeParam> none;
    const ShapeSpec* spec = findShape(shape);
    return spec ? spec->params : none;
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
        const bool open = ImGui::TreeNodeEx("object", 0, "%s %zu: %s (%s)", tr("Object"), i, shapeLabel(o.shape).c_str(),
                                            o.materialName.empty() ? tr("GL default material") : materialLabel(o.materialName).c_str());
        if (ImGui::IsItemClicked()) selectedObject_ = static_cast<int>(i);
        if (open) {
            // The shape and its parameters: a change tessellates this object alone.
            if (o.shape != "mesh" && ImGui::BeginCombo(L("Shape").c_str(), shapeLabel(o.shape).c_str())) {
                for (const ShapeSpec& spec : shapeTable())
                    if (const std::string name = spec.name; ImGui::Selectable(shapeLabel(name).c_str(), o.shape == name) && o.shape != name) {
                        Json changed = oj;
                        for (const ShapeParam& k : shapeKeys(o.shape)) changed.erase(k.key);
                        changed["shape"] = name;
                        setValue(base, changed);
                    }
                ImGui::EndCombo();
            }
            for (const ShapeParam& k : shapeKeys(o.shape)) {
                const float cur = oj.contains(k.key) && oj[k.key].is_number() ? oj[k.key].get<float>() : static_cast<float>(k.def);
                if (k.integer) {
                    int v = static_cast<int>(cur);
                    if (ImGui::SliderInt(L(k.key).c_str(), &v, static_cast<int>(k.sliderMin), static_cast<int>(k.sliderMax)))
                        setValue(base + "." + k.key, v);
                } else {
                    float v = cur;
                    if (ImGui::DragFloat(L(k.key).c_str(), &v, 0.01f, static_cast<float>(k.sliderMin), static_cast<float>(k.sliderMax)))
                        setValue(base + "." + k.key, v);
                }
            }
            Transform t = o.transform;
            if (ImGui::DragFloat3(L("Translate").c_str(), &t.translate[0], 0.02f)) setValue(base + ".transform.translate", vec3Json(t.translate));
            if (ImGui::DragFloat3(L("Rotate (degrees)").c_str(), &t.rotate[0], 0.5f)) setValue(base + ".transform.rotate", vec3Json(t.rotate));
            if (ImGui::DragFloat3(L("Scale").c_str(), &t.scale[0], 0.01f) && t.scale.x != 0 && t.scale.y != 0 && t.scale.z != 0)
                setValue(base + ".transform.scale", vec3Json(t.scale));
            // Per-object overrides of the render settings.
            const char* def = tr("(scene's)");
            if (ImGui::BeginCombo(L("Object shading").c_str(), o.shading ? enumLabel(*o.shading).c_str() : def)) {
                if (ImGui::Selectable(def, !o.shading) && oj.contains("shading")) eraseValue(base + ".shading");
                for (const auto& [v, n] : names<ShadingMode>())
                    if (ImGui::Selectable(enumLabel(v).c_str(), o.shading == v)) setValue(base + ".shading", std::string(n));
                ImGui::EndCombo();
            }
            if (ImGui::BeginCombo(L("Object reflection").c_str(), o.reflection ? enumLabel(*o.reflection).c_str() : def)) {
                if (ImGui::Selectable(def, !o.reflection) && oj.contains("reflection")) eraseValue(base + ".reflection");
                for (const auto& [v, n] : names<ReflectionModel>())
                    if (ImGui::Selectable(enumLabel(v).c_str(), o.reflection == v)) setValue(base + ".reflection", std::string(n));
                ImGui::EndCombo();
            }
            // The material: a preset, or coefficients. A scene material is edited where it is
            // defined (every object that names it changes); a preset becomes {"base": preset, …}.
            if (ImGui::BeginCombo(L("Material preset").c_str(), materialLabel(o.materialName).c_str())) {
                for (const auto& p : materialPresets())
                    if (ImGui::Selectable(materialLabel(p.name).c_str(), o.materialName == p.name)) setValue(base + ".material", std::string(p.name));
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
                ImGui::TextDisabled("%s", tr(key[1] == 'a' ? N_("ambient") : key[1] == 'd' ? N_("diffuse") : key[1] == 's' ? N_("specular") : N_("emission")));
            }
            if (ImGui::SliderFloat(L("Shininess n").c_str(), &m.shininess, 0.0f, 256.0f, "%.1f", ImGuiSliderFlags_Logarithmic))
                setCoefficient("shininess", m.shininess);
            noteItem("shininess");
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
            size = ImVec2(std::min(800.0f, best->w - 20), best->h - 20);  // room for the "why" column
            pos = ImVec2(best->x + 0.5f * (best->w - size.x), best->y + 10);
        } else {
            int x0 = 0, x1 = 0;
            paneColumns(static_cast<std::size_t>(probe_.pane), static_cast<int>(vw), x0, x1);
            const float clickX = vx + static_cast<float>(x0 + probe_.x);
            const bool right = clickX < panelWidth_ + 0.5f * areaW;
            size = ImVec2(std::min(720.0f, areaW * 0.5f - 10.0f), H - 20.0f);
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
        for (std::size_t e = 0; e < r.evaluations.size(); ++e) {
            const Evaluation& ev = r.evaluations[e];
            if (r.evaluations.size() > 1) ImGui::Text("%s %zu (%s %.3f)", tr("vertex"), e, tr("weight"), r.weights[static_cast<int>(e)]);
            ImGui::Text("P (%.3f %.3f %.3f)  N (%.3f %.3f %.3f)", ev.at.P.x, ev.at.P.y, ev.at.P.z, ev.at.N.x, ev.at.N.y, ev.at.N.z);
            ImGui::Text("Ke (%.4f %.4f %.4f)   Ka·A (%.4f %.4f %.4f)", ev.emission.r, ev.emission.g, ev.emission.b, ev.globalAmbient.r,
                        ev.globalAmbient.g, ev.globalAmbient.b);
            if (ImGui::BeginTable(fmt::format("terms{}", e).c_str(), 6, ImGuiTableFlags_Borders | ImGuiTableFlags_SizingFixedFit)) {
                for (const char* h : {tr("light"), "N·L", "f_att", "f_spot", tr("diffuse"), tr("specular")}) ImGui::TableSetupColumn(h);
                ImGui::TableHeadersRow();
                for (const LightTerms& t : ev.lights) {
                    ImGui::TableNextRow();
                    ImGui::TableNextColumn();
                    if (t.shadowed && t.occluder >= 0)
                        ImGui::TextUnformatted(trf("{} (in the shadow of object {})", t.index, t.occluder).c_str());
                    else
                        ImGui::Text("%d%s", t.index, t.shadowed ? tr(" (in shadow)") : t.NoL <= 0.0f ? tr(" (faces away)") : "");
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
            // Why a light's terms are zero where they are, and a spot's angle beside its cutoff:
            // a line for each light that has something to say, as `shadelab probe` says it.
            for (const LightTerms& t : ev.lights) {
                const std::string said = describe(explainLight(r.lights[static_cast<std::size_t>(t.index)], t));
                if (!said.empty()) ImGui::TextWrapped("%s", trf("light {}: {}", t.index, said).c_str());
            }
            ImGui::Text("%s (%.4f %.4f %.4f)", tr("sum"), ev.sum.r, ev.sum.g, ev.sum.b);
        }
        ImGui::Text("%s (%.4f %.4f %.4f) → %s (%.4f %.4f %.4f)", tr("colour"), r.color.r, r.color.g, r.color.b, tr("clamped"), r.clamped.r,
                    r.clamped.g, r.clamped.b);
        ImGui::TextWrapped("%s", trf("why: {}", describe(dominantTerm(r))).c_str());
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
        const char* what = model == ReflectionModel::Phong          ? N_("(R·V)^n against the angle between R and V")
                           : model == ReflectionModel::BlinnPhong   ? N_("(N·H)^n against the angle between N and H")
                           : model == ReflectionModel::CookTorrance ? N_("D against the angle between N and H")
                                                                    : N_("cos θ: no specular lobe");
        ImGui::TextWrapped("%s", trf("object {}: {}", selectedObject_, tr(what)).c_str());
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
            ImGui::TextWrapped("%s", trf("light {}: f_att = 1/({} + {}·D + {}·D²), D 0 … 10", selectedLight_, att.a, att.b, att.c).c_str());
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
                        {"1 2 3", false, N_("renderer gl, cpu, gl-fixed")},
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
    const float aw = static_cast<float>(fw) - panelWidth_, ah = static_cast<float>(fh);
    ImGui::SetNextWindowPos(ImVec2(panelWidth_ + 10.0f, 10.0f), ImGuiCond_Always);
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
        // A split's word as the menus name it, or a figure's panel label in the UI's language.
        const std::string name = p.shading ? enumLabel(*p.shading) : p.reflection ? enumLabel(*p.reflection) : paneLabel(p);
        std::string label = panes_.size() > 1 ? name + "  · " : "";
        label += p.drawnBackend;
        if (p.divisor > 1) label += "  · " + trf("preview at 1/{} size", p.divisor);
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
    if (figure_) {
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
                        // The cone: its axis and a circle at the cutoff, a quarter of the view's depth out.
                        const Vec3 S = glm::normalize(l.direction);
                        const float len = 0.3f * pd;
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
