// libFuzzer target: a parsed scene rendered by the cpu backend at a small size (at most 32×24,
// one thread). Scenes too large to render quickly (over 20,000 triangles or 64 point lights)
// are only parsed. The image must come out whatever the scene: no NaN-driven overflow, no
// out-of-range pixel.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <variant>

#include <shadelab/error.h>
#include <shadelab/render.h>
#include <shadelab/scene_json.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    shadelab::Scene scene;
    try {
        scene = shadelab::parseScene(text, "fuzz.json", "/nonexistent-fuzz-dir");
    } catch (const shadelab::InputError&) {
        return 0;
    }
    std::size_t triangles = 0, points = 0;
    for (const auto& o : scene.objects) triangles += o.mesh.triangleCount();
    for (const auto& l : scene.lights) {
        const auto* a = std::get_if<shadelab::AreaLight>(&l);
        points += a ? static_cast<std::size_t>(a->samplesU) * static_cast<std::size_t>(a->samplesV) : 1;
    }
    if (triangles > 20000 || points > 64) return 0;
    scene.image.width = std::min(scene.image.width, 32);
    scene.image.height = std::min(scene.image.height, 24);
    shadelab::RenderOptions options;
    options.threads = 1;
#if !SHADELAB_WITH_EMBREE
    scene.render.shadows = false;  // a build without Embree has no shadow rays
#endif
    const shadelab::Image img = shadelab::renderCpu(scene, options);
    if (img.rgb.size() != static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height) * 3) __builtin_trap();
    return 0;
}
