// "GL code": the program behind the scene on screen, as `shadelab export` writes it
// (shadelab/export.h), made again as the scene changes; copied or saved whole.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>

#include <shadelab/gl_api.h>
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <fmt/format.h>
#ifdef __EMSCRIPTEN__
#include <emscripten.h>
#endif

#include <shadelab/error.h>
#include <shadelab/export.h>
#include <shadelab/png.h>

#include "app.h"
#include "text.h"
#include "widgets.h"

namespace shadelab::view {

namespace fs = std::filesystem;

// The pane whose scene is exported: the probed one, else the first.
std::size_t App::codePane() const {
    const std::size_t pane = static_cast<std::size_t>(std::max(probe_.pane, 0));
    return probe_.open && pane < panes_.size() ? pane : 0;
}

std::string App::codeFileName() const {
    const std::string stem = fs::path(doc_.name()).stem().string();
    std::string name = stem.empty() ? std::string("scene") : stem;
    name += code_.glsl ? "-glsl.c" : ".c";
    return name;
}

// What the program is made from: the pane's scene as the window's kind and language see it.
ExportOptions App::codeOptions(bool meshes) const {
    const Pane& p = panes_[codePane()];
    ExportOptions o;
    o.kind = code_.glsl ? ExportKind::Glsl : ExportKind::Fixed;
    o.fileName = codeFileName();
    o.source = trf("the view of {} in shadelab-view, {}×{}", fs::path(doc_.name()).filename().string(), p.scene.image.width,
                   p.scene.image.height);
    o.meshes = meshes;
    return o;
}

// The window's text made again when what it is made from changed: the pane's scene (its version
// and size), the kind, the language of its comments; at most four times a second while it
// changes. Without the meshes' numbers (a million triangles are a hundred megabytes of text):
// Copy and Save make the whole program (codeWhole).
void App::codeUpdate(bool now) {
    if (panes_.size() == 0) return;
    const Pane& p = panes_[codePane()];
    const std::string key = fmt::format("{}|{}|{}|{}|{}|{}", codePane(), p.version, p.scene.image.width, p.scene.image.height,
                                        code_.glsl, static_cast<int>(i18n::language()));
    if (key == code_.key) return;
    const auto t = std::chrono::steady_clock::now();
    if (!now && t - code_.made < std::chrono::milliseconds(250)) return;
    code_.made = t;
    code_.key = key;
    code_.shown.clear();
    code_.problem = exportProblem(p.scene, code_.glsl ? ExportKind::Glsl : ExportKind::Fixed);
    if (!code_.problem.empty()) return;
    try {
        code_.shown = exportProgram(p.scene, codeOptions(false));
    } catch (const std::exception& e) {
        code_.problem = e.what();
    }
}

// The whole program, meshes included, for the view as it is now (empty where it cannot be made:
// code_.problem says why).
std::string App::codeWhole() {
    codeUpdate(true);
    if (!code_.problem.empty() || panes_.size() == 0) return {};
    try {
        return exportProgram(panes_[codePane()].scene, codeOptions(true));
    } catch (const std::exception& e) {
        code_.problem = e.what();
        return {};
    }
}

void App::codeCopy() {
    const std::string text = codeWhole();
    if (text.empty()) {
        status_ = code_.problem;
        return;
    }
    ImGui::SetClipboardText(text.c_str());
    status_ = trf("copied the program ({} KB)", (text.size() + 512) / 1024);
}

void App::panelCode() {
    if (!ImGui::CollapsingHeader(L("GL code").c_str())) return;
    ImGui::TextWrapped("%s", tr("The OpenGL program that draws this view, in C: the chapter's glLight, glMaterial and glShadeModel "
                                "calls (fixed-function) or the shaders (GLSL), with the scene's numbers"));
    int kind = code_.glsl ? 1 : 0;
    if (ImGui::RadioButton(L("fixed-function").c_str(), &kind, 0)) code_.glsl = false;
    ImGui::SameLine();
    if (ImGui::RadioButton(L("GLSL").c_str(), &kind, 1)) code_.glsl = true;
    noteItem("code-kind");
    if (ImGui::Button(code_.open ? L("Hide the code").c_str() : L("Show the code").c_str())) code_.open = !code_.open;
    noteItem("code-show");
    codeUpdate(false);
    ImGui::SameLine();
    if (ImGui::Button(L("Copy").c_str())) codeCopy();
    tooltip("The whole program, meshes included, to the clipboard");
    ImGui::SameLine();
    if (ImGui::Button(L("Save").c_str())) codeSave();
    noteItem("code-save");
    tooltip("Writes the program as <scene>.c (<scene>-glsl.c) in the current folder; its first lines say how to build it");
    if (!code_.problem.empty()) {
        ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.78f, 0.45f, 1.0f));
        ImGui::TextWrapped("%s", code_.problem.c_str());
        ImGui::PopStyleColor();
    }
}

void App::codeSave() {
    const std::string text = codeWhole();
    if (text.empty()) {
        status_ = code_.problem;
        return;
    }
    const std::string name = codeFileName();
#ifdef __EMSCRIPTEN__
    // The page: the browser downloads it.
    const std::string script = "(function(t,n){var a=document.createElement('a');a.href=URL.createObjectURL(new Blob([t],"
                               "{type:'text/x-csrc'}));a.download=n;document.body.appendChild(a);a.click();a.remove();})(" +
                               Json(text).dump() + "," + Json(name).dump() + ")";
    emscripten_run_script(script.c_str());
    status_ = trf("saved {}", name);
#else
    try {
        writeFileAtomic(name, text);
        status_ = trf("saved {}", name);
    } catch (const std::exception& e) {
        status_ = e.what();
    }
#endif
}

// The program in a window of its own beside the panel, as tall as the view.
void App::codeWindow() {
    if (!code_.open) return;
    codeUpdate(false);
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    const float x = panelFolded() ? 0.0f : std::min(panelWidth_, static_cast<float>(fw) * 0.5f);
    ImGui::SetNextWindowPos(ImVec2(x + 8.0f, 8.0f), ImGuiCond_Appearing);
    ImGui::SetNextWindowSize(ImVec2(std::max(320.0f, (static_cast<float>(fw) - x) * 0.62f), static_cast<float>(fh) - 16.0f),
                             ImGuiCond_Appearing);
    const std::string title = fmt::format("{} — {}###code", tr("GL code"), codeFileName());
    if (!ImGui::Begin(title.c_str(), &code_.open)) {
        ImGui::End();
        return;
    }
    if (ImGui::SmallButton(L("Copy").c_str())) codeCopy();
    ImGui::SameLine();
    if (ImGui::SmallButton(L("Save").c_str())) codeSave();
    if (!code_.problem.empty()) {  // what this kind cannot draw, in gl-fixed's words, wrapped to the window
        ImGui::TextWrapped("%s", code_.problem.c_str());
        ImGui::End();
        return;
    }
    ImGui::BeginChild("##program", ImVec2(0, 0), false, ImGuiWindowFlags_HorizontalScrollbar);
    ImGui::TextUnformatted(code_.shown.data(), code_.shown.data() + code_.shown.size());
    ImGui::EndChild();
    ImGui::End();
}

}  // namespace shadelab::view
