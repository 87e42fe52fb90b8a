// libFuzzer target: the scene reader (JSON, its position scanner on every error, --set).
// An input whose first line starts with "--set " gives that override (KEY.PATH=JSON); the rest
// is the scene text. Bad input must end in InputError, never a crash or a hang.
#include <cstddef>
#include <cstdint>
#include <string>

#include <shadelab/error.h>
#include <shadelab/scene_json.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::string text(reinterpret_cast<const char*>(data), size);
    std::vector<shadelab::SceneOverride> overrides;
    try {
        if (text.rfind("--set ", 0) == 0) {
            const auto nl = text.find('\n');
            overrides.push_back(shadelab::parseOverride(text.substr(6, nl == std::string::npos ? std::string::npos : nl - 6)));
            text = nl == std::string::npos ? std::string() : text.substr(nl + 1);
        }
        // Mesh paths resolve under a folder that does not exist: no file is read by accident.
        (void)shadelab::parseScene(text, "fuzz.json", "/nonexistent-fuzz-dir", overrides);
    } catch (const shadelab::InputError&) {
    }
    return 0;
}
