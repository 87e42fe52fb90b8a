#include "scene_panels.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>
#include <utility>
#include <variant>

#include <imgui.h>

#include <fmt/format.h>

#include <shadelab/material.h>
#include <shadelab/names.h>

#include "text.h"
#include "widgets.h"

namespace shadelab::view {

using Json = SceneDocument::Json;

void renderPanel(const SceneDocument& doc, SceneEdits& out) {
    if (!ImGui::CollapsingHeader(L("Render").c_str(), ImGuiTreeNodeFlags_DefaultOpen)) return;
    RenderSettings r = doc.scene().render;
    if (comboEnum(N_("Shading"), r.shading, N_("flat: one colour per face; gouraud: colours at the vertices, interpolated; phong: normals interpolated, lit per pixel")))
        out.set("render.shading", std::string(nameOf(r.shading)));
    if (comboEnum(N_("Reflection"), r.reflection, N_("The specular model of eq. 10.7 (and Oren-Nayar's diffuse)")))
        out.set("render.reflection", std::string(nameOf(r.reflection)));
    if (r.reflection == ReflectionModel::CookTorrance) {
        if (comboEnum(N_("Microfacet D"), r.microfacet.distribution, N_("The distribution of microfacet normals")))
            out.set("render.microfacet.distribution", std::string(nameOf(r.microfacet.distribution)));
        if (comboEnum(N_("Microfacet G"), r.microfacet.geometry, N_("Shadowing and masking")))
            out.set("render.microfacet.geometry", std::string(nameOf(r.microfacet.geometry)));
    }
    if (comboEnum(N_("Viewer"), r.viewer, N_("local: V towards the eye at every point; infinite: one V for the whole image")))
        out.set("render.viewer", std::string(nameOf(r.viewer)));
    if (comboEnum(N_("Flat source"), r.flatSource, N_("centroid: the face lit at its centre (the chapter); provoking: GL's last vertex")))
        out.set("render.flat_source", std::string(nameOf(r.flatSource)));
    if (comboEnum(N_("Encoding"), r.encoding, N_("linear: GL's default; srgb: brighter on a projector")))
        out.set("render.encoding", std::string(nameOf(r.encoding)));
    if (ImGui::Checkbox(L("Two-sided").c_str(), &r.twoSided)) out.set("render.two_sided", r.twoSided);
    tooltip("Light back faces with the flipped normal");
    ImGui::SameLine();
    if (ImGui::Checkbox(L("Cull back faces").c_str(), &r.cullBackfaces)) out.set("render.cull_backfaces", r.cullBackfaces);
    ImGui::SameLine();
    if (ImGui::Checkbox(L("Shadows").c_str(), &r.shadows)) out.set("render.shadows", r.shadows);
    tooltip("The local model with shadows: a light adds its diffuse and specular terms only where nothing blocks it (cpu: exact shadow rays; gl: shadow maps; not gl-fixed)");
    Rgb a = doc.scene().ambient;
    if (ImGui::ColorEdit3(L("Global ambient A").c_str(), &a[0], ImGuiColorEditFlags_Float | ImGuiColorEditFlags_HDR)) out.set("ambient", rgbJson(a));
    tooltip("GL's LIGHT_MODEL_AMBIENT: Ka·A is added at every point");
}

void lightsPanel(const SceneDocument& doc, int& selectedLight, float fontScale, SceneEdits& out) {
    if (!ImGui::CollapsingHeader(L("Lights").c_str(), ImGuiTreeNodeFlags_DefaultOpen)) return;
    const Scene& scene = doc.scene();
    static int addKind = 0;
    ImGui::SetNextItemWidth(std::round((korean() ? 140.0f : 120.0f) * fontScale));
    ImGui::Combo("##addkind", &addKind, comboItems({displayName(LightKind::Point), displayName(LightKind::Directional), displayName(LightKind::Spot),
                                                    displayName(LightKind::Area)}).c_str());
    ImGui::SameLine();
    if (ImGui::Button(L("Add light").c_str())) {
        const char* kinds[] = {"point", "directional", "spot", "area"};
        Json l = {{"type", kinds[addKind]}};
        if (addKind != 1) l["position"] = Json::array({2.0, 3.0, 4.0});
        if (addKind == 1 || addKind == 2) l["direction"] = Json::array({-0.4, -0.6, -0.7});
        if (addKind == 2) l["cutoff"] = 30;
        out.append("lights", l);
        selectedLight = static_cast<int>(scene.lights.size());
    }
    for (std::size_t i = 0; i < doc.scene().lights.size(); ++i) {
        const Light& light = doc.scene().lights[i];
        const std::string base = fmt::format("lights.{}", i);
        ImGui::PushID(static_cast<int>(i));
        const bool open = ImGui::TreeNodeEx("light", selectedLight == static_cast<int>(i) ? ImGuiTreeNodeFlags_DefaultOpen : 0, "%s %zu: %s",
                                            tr("Light"), i, enumLabel(kindOf(light)).c_str());
        if (ImGui::IsItemClicked()) selectedLight = static_cast<int>(i);
        if (open) {
            LightKind kind = kindOf(light);
            if (comboEnum(N_("Type"), kind, N_("point, directional, spot or area (distributed point lights)"))) {
                Json l = *doc.at(base);
                l["type"] = std::string(nameOf(kind));
                for (const char* k : {"position", "direction", "cutoff", "exponent", "edge_u", "edge_v", "samples", "attenuation"}) l.erase(k);
                if (kind != LightKind::Directional) l["position"] = Json::array({2.0, 3.0, 4.0});
                if (kind == LightKind::Directional || kind == LightKind::Spot) l["direction"] = Json::array({-0.4, -0.6, -0.7});
                if (kind == LightKind::Spot) l["cutoff"] = 30;
                out.set(base, l);
            }
            std::visit([&](const auto& l) {
                using T = std::decay_t<decltype(l)>;
                Vec3 v;
                if constexpr (!std::is_same_v<T, DirectionalLight>) {
                    v = l.position;
                    if (ImGui::DragFloat3(L("Position").c_str(), &v[0], 0.05f)) out.set(base + ".position", vec3Json(v));
                }
                if constexpr (std::is_same_v<T, DirectionalLight> || std::is_same_v<T, SpotLight>) {
                    v = l.direction;
                    if (ImGui::DragFloat3(L("Direction").c_str(), &v[0], 0.02f) && glm::length(v) > 0.0f) out.set(base + ".direction", vec3Json(v));
                    tooltip("The way the light travels");
                }
                if constexpr (std::is_same_v<T, SpotLight>) {
                    float cutoff = l.cutoff == 180.0f ? 90.0f : l.cutoff, exponent = l.exponent;
                    bool cone = l.cutoff != 180.0f;
                    if (ImGui::Checkbox(L("Cone").c_str(), &cone)) out.set(base + ".cutoff", cone ? 45.0f : 180.0f);
                    tooltip("Without a cone (cutoff 180) a spot light shines everywhere, f_spot = 1");
                    if (cone && ImGui::SliderFloat(L("Cutoff (degrees)").c_str(), &cutoff, 0.0f, 90.0f)) out.set(base + ".cutoff", cutoff);
                    if (ImGui::SliderFloat(L("Spot exponent").c_str(), &exponent, 0.0f, 128.0f)) out.set(base + ".exponent", exponent);
                    tooltip("f_spot = max(-L·S, 0)^exponent inside the cone");
                }
                if constexpr (std::is_same_v<T, AreaLight>) {
                    v = l.edgeU;
                    if (ImGui::DragFloat3(L("Edge u").c_str(), &v[0], 0.05f) && glm::length(v) > 0.0f) out.set(base + ".edge_u", vec3Json(v));
                    v = l.edgeV;
                    if (ImGui::DragFloat3(L("Edge v").c_str(), &v[0], 0.05f) && glm::length(v) > 0.0f) out.set(base + ".edge_v", vec3Json(v));
                    int s[2] = {l.samplesU, l.samplesV};
                    if (ImGui::SliderInt2(L("Samples").c_str(), s, 1, 16)) out.set(base + ".samples", Json::array({s[0], s[1]}));
                    tooltip("nu × nv point lights at the cells' centres, each with 1/(nu·nv) of the intensity");
                }
                bool casts = l.shadows;
                if (ImGui::Checkbox(L("Casts shadows").c_str(), &casts)) out.set(base + ".shadows", casts);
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
                        out.set(base + "." + key, rgbJson(c * strength));
                    }
                    ImGui::PopID();
                }
                if constexpr (!std::is_same_v<T, DirectionalLight>) {
                    float att[3] = {l.attenuation.a, l.attenuation.b, l.attenuation.c};
                    if (ImGui::DragFloat3(L("Attenuation a, b, c").c_str(), att, 0.005f, 0.0f, 100.0f) && (att[0] > 0 || att[1] > 0 || att[2] > 0))
                        out.set(base + ".attenuation", Json::array({att[0], att[1], att[2]}));
                    tooltip("f_att = 1 / (a + b·D + c·D²) (eq. 10.6)");
                    const std::pair<const char*, std::array<float, 3>> presets[] = {
                        {N_("constant"), {1, 0, 0}}, {N_("linear in D"), {0, 1, 0}}, {N_("quadratic in D"), {0, 0, 1}}, {N_("all three"), {1, 0.1f, 0.01f}}};
                    for (const auto& [name, p] : presets) {
                        if (ImGui::SmallButton(fmt::format("{}###{}", tr(name), name).c_str())) out.set(base + ".attenuation", Json::array({p[0], p[1], p[2]}));
                        ImGui::SameLine();
                    }
                    ImGui::NewLine();
                }
            }, light);
            if (ImGui::Button(L("Remove light").c_str())) {
                out.erase(base);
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
const std::vector<ShapeParam>& shapeKeys(const std::string& shape) {
    static const std::vector<ShapeParam> none;
    const ShapeSpec* spec = findShape(shape);
    return spec ? spec->params : none;
}

void objectsPanel(const SceneDocument& doc, int& selectedObject, SceneEdits& out, const std::function<void(const char*)>& noteItem) {
    if (!ImGui::CollapsingHeader(L("Objects and materials").c_str(), ImGuiTreeNodeFlags_DefaultOpen)) return;
    const Json* objects = doc.at("objects");
    if (!objects || !objects->is_array()) return;
    const Scene& scene = doc.scene();
    for (std::size_t i = 0; i < objects->size(); ++i) {
        const Json& oj = (*objects)[i];
        const auto it = std::find_if(scene.objects.begin(), scene.objects.end(), [&](const Object& o) { return o.source == i; });
        if (it == scene.objects.end()) continue;
        const Object& o = *it;
        const std::string base = fmt::format("objects.{}", i);
        ImGui::PushID(static_cast<int>(i));
        if (selectedObject == static_cast<int>(i)) ImGui::SetNextItemOpen(true, ImGuiCond_Appearing);
        const bool open = ImGui::TreeNodeEx("object", 0, "%s %zu: %s (%s)", tr("Object"), i, shapeLabel(o.shape).c_str(),
                                            o.materialName.empty() ? tr("GL default material") : materialLabel(o.materialName).c_str());
        if (ImGui::IsItemClicked()) selectedObject = static_cast<int>(i);
        if (open) {
            // The shape and its parameters: a change tessellates this object alone.
            if (o.shape != "mesh" && ImGui::BeginCombo(L("Shape").c_str(), shapeLabel(o.shape).c_str())) {
                for (const ShapeSpec& spec : shapeTable())
                    if (const std::string name = spec.name; ImGui::Selectable(shapeLabel(name).c_str(), o.shape == name) && o.shape != name) {
                        Json changed = oj;
                        for (const ShapeParam& k : shapeKeys(o.shape)) changed.erase(k.key);
                        changed["shape"] = name;
                        out.set(base, changed);
                    }
                ImGui::EndCombo();
            }
            for (const ShapeParam& k : shapeKeys(o.shape)) {
                const float cur = oj.contains(k.key) && oj[k.key].is_number() ? oj[k.key].get<float>() : static_cast<float>(k.def);
                if (k.integer) {
                    int v = static_cast<int>(cur);
                    if (ImGui::SliderInt(L(k.key).c_str(), &v, static_cast<int>(k.sliderMin), static_cast<int>(k.sliderMax)))
                        out.set(base + "." + k.key, v);
                } else {
                    float v = cur;
                    if (ImGui::DragFloat(L(k.key).c_str(), &v, 0.01f, static_cast<float>(k.sliderMin), static_cast<float>(k.sliderMax)))
                        out.set(base + "." + k.key, v);
                }
            }
            Transform t = o.transform;
            if (ImGui::DragFloat3(L("Translate").c_str(), &t.translate[0], 0.02f)) out.set(base + ".transform.translate", vec3Json(t.translate));
            if (ImGui::DragFloat3(L("Rotate (degrees)").c_str(), &t.rotate[0], 0.5f)) out.set(base + ".transform.rotate", vec3Json(t.rotate));
            if (ImGui::DragFloat3(L("Scale").c_str(), &t.scale[0], 0.01f) && t.scale.x != 0 && t.scale.y != 0 && t.scale.z != 0)
                out.set(base + ".transform.scale", vec3Json(t.scale));
            // Per-object overrides of the render settings.
            const char* def = tr("(scene's)");
            if (ImGui::BeginCombo(L("Object shading").c_str(), o.shading ? enumLabel(*o.shading).c_str() : def)) {
                if (ImGui::Selectable(def, !o.shading) && oj.contains("shading")) out.erase(base + ".shading");
                for (const auto& [v, n] : names<ShadingMode>())
                    if (ImGui::Selectable(enumLabel(v).c_str(), o.shading == v)) out.set(base + ".shading", std::string(n));
                ImGui::EndCombo();
            }
            if (ImGui::BeginCombo(L("Object reflection").c_str(), o.reflection ? enumLabel(*o.reflection).c_str() : def)) {
                if (ImGui::Selectable(def, !o.reflection) && oj.contains("reflection")) out.erase(base + ".reflection");
                for (const auto& [v, n] : names<ReflectionModel>())
                    if (ImGui::Selectable(enumLabel(v).c_str(), o.reflection == v)) out.set(base + ".reflection", std::string(n));
                ImGui::EndCombo();
            }
            // The material: a preset, or coefficients. A scene material is edited where it is
            // defined (every object that names it changes); a preset becomes {"base": preset, …}.
            if (ImGui::BeginCombo(L("Material preset").c_str(), materialLabel(o.materialName).c_str())) {
                for (const auto& p : materialPresets())
                    if (ImGui::Selectable(materialLabel(p.name).c_str(), o.materialName == p.name)) out.set(base + ".material", std::string(p.name));
                if (const Json* mats = doc.at("materials"); mats && mats->is_object())
                    for (auto m = mats->begin(); m != mats->end(); ++m)
                        if (ImGui::Selectable(m.key().c_str(), o.materialName == m.key())) out.set(base + ".material", m.key());
                ImGui::EndCombo();
            }
            tooltip("The 24 classic OpenGL materials, the 6 metals and the scene's own");
            std::string where;  // the key path the coefficients are written to
            const Json* mj = oj.contains("material") ? &oj["material"] : nullptr;
            if (mj && mj->is_string() && doc.at("materials." + mj->get<std::string>())) where = "materials." + mj->get<std::string>();
            else where = base + ".material";
            auto setCoefficient = [&](const char* key, const Json& value) {
                if (mj && mj->is_string() && where == base + ".material") {  // a preset: start from it
                    out.set(where, Json{{"base", mj->get<std::string>()}, {key, value}});
                } else if (!mj && where == base + ".material") {
                    out.set(where, Json{{key, value}});
                } else {
                    out.set(where + "." + key, value);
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
            if (noteItem) noteItem("shininess");
            tooltip("The exponent of (R·V)^n or (N·H)^n");
            if (ImGui::SliderFloat(L("Roughness").c_str(), &m.roughness, 0.0f, 1.0f)) setCoefficient("roughness", m.roughness);
            tooltip("Cook-Torrance: α = roughness²; Oren-Nayar: σ in radians");
            ImGui::TreePop();
        }
        ImGui::PopID();
    }
}

}  // namespace shadelab::view
