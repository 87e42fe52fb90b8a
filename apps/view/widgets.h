// The panels' widgets: labels and tooltips in the UI's language (their msgids in po/ko.po),
// combo boxes of an enum's values as the menus name them.
#pragma once

#include <string>
#include <vector>

#include <imgui.h>

#include <shadelab/names.h>

#include "text.h"

namespace shadelab::view {

// A label with a stable id: the text changes with the language, the id ("###" and the msgid)
// does not, so a header stays open across a change of language.
inline std::string L(const char* msgid) { return std::string(tr(msgid)) + "###" + msgid; }

inline void tooltip(const char* msgid) {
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
inline std::string comboItems(const std::vector<std::string>& items) {
    std::string out;
    for (const std::string& i : items) {
        out += i;
        out += '\0';
    }
    return out;
}

}  // namespace shadelab::view
