// libFuzzer target: scenes built from the scene format's grammar, the inputs a byte-mutating
// fuzzer of JSON text seldom reaches. The bytes choose, key by key, what a scene file may say —
// every light type and its keys, shadows, area lights, every shape, transforms (rotate,
// quaternion, matrix), materials inline or preset, textures and model files from the
// repository's scenes/, every render key — and the numbers from a table of extremes (denormals,
// 1e-30, 1e-12, ±1e9, 1e38) or from the bytes themselves. A scene the reader accepts is then
// rendered at most 12 × 9 on every CPU path and checked against the project's guarantees:
//   - the fast path (--simd auto) and the scalar reference (--simd off) within 1/255;
//   - the probe's rgb8 equal to the rendered pixel;
//   - the path tracer (1 sample, depth 2) finite and non-negative;
//   - the warnings pass runs.
// A broken guarantee is a crash (__builtin_trap), as a sanitizer's finding is.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <variant>

#include <nlohmann/json.hpp>

#include <shadelab/error.h>
#include <shadelab/pathtrace.h>
#include <shadelab/probe.h>
#include <shadelab/render.h>
#include <shadelab/scene_check.h>
#include <shadelab/scene_json.h>

#ifndef SHADELAB_SOURCE_DIR
#define SHADELAB_SOURCE_DIR "."
#endif

namespace {

using json = nlohmann::ordered_json;

// The bytes, consumed from the front; zeros once they run out (a short input is a small scene).
class Bytes {
public:
    Bytes(const std::uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}
    std::uint8_t byte() { return p_ < end_ ? *p_++ : 0; }
    bool flag() { return byte() & 1; }
    // An integer in [lo, hi].
    int pick(int lo, int hi) { return lo + static_cast<int>(byte() % static_cast<unsigned>(hi - lo + 1)); }
    template <std::size_t N>
    const char* of(const char* const (&names)[N]) { return names[byte() % N]; }
    // A number: one of the extremes a scene may hold (or may not: 1e38 is outside the limits),
    // a small integer, or four bytes as a float (finite ones only: JSON has no NaN).
    double number() {
        static const double extremes[] = {0.0,   1.0,   -1.0,  0.5,    2.0,   10.0,   -10.0, 1e-45, -1e-45, 1e-38,
                                          1e-30, 1e-12, 1e-6,  -1e-6,  1e3,   1e6,    -1e6,  1e9,   -1e9,   1e38,
                                          90.0,  180.0, 128.0, 1000.0, 0.001, 3.5e8,  -2.5,  45.0,  1e-7,   0.999999};
        const std::uint8_t k = byte();
        if (k < 160) return extremes[k % std::size(extremes)];
        if (k < 224) return static_cast<double>(static_cast<int>(byte()) - 128) / 8.0;
        float f;
        std::uint8_t b[4] = {byte(), byte(), byte(), byte()};
        std::memcpy(&f, b, 4);
        return std::isfinite(f) ? static_cast<double>(f) : 1.0;
    }
    json vec3() { return json::array({number(), number(), number()}); }
    json colour() {  // mostly in [0, 1], where colours live
        if (flag()) return json::array({number(), number(), number()});
        return json::array({byte() / 255.0, byte() / 255.0, byte() / 255.0});
    }

private:
    const std::uint8_t* p_;
    const std::uint8_t* end_;
};

json light(Bytes& b) {
    static const char* const types[] = {"point", "directional", "spot", "area"};
    const std::string type = b.of(types);
    json l = {{"type", type}};
    if (type != "directional") l["position"] = b.flag() ? b.vec3() : json::array({b.pick(-4, 4), b.pick(0, 6), b.pick(-4, 4)});
    if (type == "directional" || type == "spot") l["direction"] = b.flag() ? b.vec3() : json::array({b.pick(-2, 2), -1, b.pick(-2, 2)});
    if (type == "spot") {
        l["cutoff"] = b.flag() ? b.number() : static_cast<double>(b.pick(0, 90));
        if (b.flag()) l["exponent"] = b.number();
    }
    if (type == "area") {
        l["edge_u"] = b.flag() ? b.vec3() : json::array({1, 0, 0});
        l["edge_v"] = b.flag() ? b.vec3() : json::array({0, 0, 1});
        l["samples"] = json::array({b.pick(1, 3), b.pick(1, 3)});
        if (b.flag()) l["cosine"] = b.flag();
        if (b.flag()) l["visible"] = b.flag();
    }
    if (type != "directional" && b.flag()) l["attenuation"] = b.flag() ? b.vec3() : json::array({1, b.byte() / 64.0, b.byte() / 64.0});
    for (const char* k : {"ia", "id", "is"})
        if (b.flag()) l[k] = b.colour();
    if (b.flag()) l["shadows"] = b.flag();
    return l;
}

json material(Bytes& b) {
    static const char* const presets[] = {"brass", "gold", "chrome", "red_plastic", "white_rubber", "emerald", "metal_gold", "metal_iron"};
    if (b.flag()) return b.of(presets);
    json m = json::object();
    for (const char* k : {"ka", "kd", "ks", "ke"})
        if (b.flag()) m[k] = b.colour();
    if (b.flag()) m["shininess"] = b.flag() ? b.number() : static_cast<double>(b.pick(0, 128));
    if (b.flag()) m["roughness"] = b.flag() ? b.number() : b.byte() / 255.0;
    if (b.pick(0, 5) == 0) m["texture"] = "textures/uv-grid.png";
    return m;
}

json transform(Bytes& b) {
    json t = json::object();
    switch (b.pick(0, 4)) {
        case 0: break;
        case 1: t["matrix"] = json::array({b.number(), b.number(), b.number(), 0, b.number(), b.number(), b.number(), 0, b.number(),
                                            b.number(), b.number(), 0, b.number(), b.number(), b.number(), 1});
            return t;
        case 2: t["quaternion"] = json::array({b.number(), b.number(), b.number(), b.number()}); break;
        default: t["rotate"] = b.flag() ? b.vec3() : json::array({b.pick(-180, 180), b.pick(-180, 180), 0});
    }
    if (b.flag()) t["translate"] = b.flag() ? b.vec3() : json::array({b.pick(-3, 3), b.pick(-3, 3), b.pick(-3, 3)});
    if (b.flag()) t["scale"] = b.flag() ? b.vec3() : json::array({b.pick(1, 4), b.pick(1, 4), b.pick(1, 4)});
    return t;
}

json object(Bytes& b) {
    static const char* const shapes[] = {"sphere", "icosphere", "cube", "plane", "cylinder", "cone", "torus", "teapot", "mesh"};
    static const char* const files[] = {"models/pyramid.obj", "models/cornell-box.obj", "gallery/models/corrugated.obj",
                                        "gallery/models/mach-staircase.obj"};
    static const char* const shadings[] = {"flat", "gouraud", "phong"};
    static const char* const reflections[] = {"phong", "blinn-phong", "cook-torrance", "oren-nayar", "lambert"};
    const std::string shape = b.of(shapes);
    json o = {{"shape", shape}};
    if (shape == "mesh") o["file"] = b.of(files);
    // Sizes from the extremes; tessellations kept small, so that each input stays fast.
    if (b.flag()) o[shape == "sphere" || shape == "icosphere" || shape == "cylinder" || shape == "cone" ? "radius" : "size"] = b.number();
    if (shape == "sphere" || shape == "torus" || shape == "cylinder" || shape == "cone") o["segments"] = b.pick(3, 12);
    if (shape == "sphere" || shape == "torus") o["rings"] = b.pick(2, 8);
    if (shape == "plane") o["subdivisions"] = b.pick(1, 8);
    if (shape == "icosphere") o["subdivisions"] = b.pick(0, 2);
    if (shape == "teapot") o["subdivisions"] = b.pick(1, 3);
    if (b.flag()) o["material"] = material(b);
    if (b.flag()) o["shading"] = b.of(shadings);
    if (b.flag()) o["reflection"] = b.of(reflections);
    if (b.flag()) o["transform"] = transform(b);
    return o;
}

json scene(Bytes& b) {
    static const char* const shadings[] = {"flat", "gouraud", "phong"};
    static const char* const reflections[] = {"phong", "blinn-phong", "cook-torrance", "oren-nayar", "lambert"};
    static const char* const distributions[] = {"beckmann", "ggx"};
    static const char* const geometries[] = {"cook-torrance", "smith"};
    json s = json::object();
    s["image"] = {{"width", b.pick(1, 12)}, {"height", b.pick(1, 9)}};
    if (b.flag()) s["image"]["background"] = b.colour();
    json camera = json::object();
    camera["eye"] = b.flag() ? b.vec3() : json::array({b.pick(-6, 6), b.pick(-2, 6), b.pick(2, 8)});
    camera["target"] = b.flag() ? b.vec3() : json::array({0, 0, 0});
    if (b.flag()) camera["up"] = b.vec3();
    if (b.flag()) camera["fov_y"] = b.flag() ? b.number() : static_cast<double>(b.pick(5, 120));
    if (b.flag()) camera["near"] = b.number();
    if (b.flag()) camera["far"] = b.number();
    if (b.flag()) camera["fit"] = true;
    s["camera"] = camera;
    json render = json::object();
    if (b.flag()) render["shading"] = b.of(shadings);
    if (b.flag()) render["reflection"] = b.of(reflections);
    if (b.flag()) render["viewer"] = b.flag() ? "local" : "infinite";
    if (b.flag()) render["flat_source"] = b.flag() ? "centroid" : "provoking";
    if (b.flag()) render["two_sided"] = b.flag();
    if (b.flag()) render["cull_backfaces"] = b.flag();
    if (b.flag()) render["shadows"] = b.flag();
    if (b.flag()) render["supersample"] = b.pick(1, 2);
    if (b.flag()) render["encoding"] = b.flag() ? "srgb" : "linear";
    if (b.flag()) render["microfacet"] = {{"distribution", b.of(distributions)}, {"geometry", b.of(geometries)}};
    s["render"] = render;
    if (b.flag()) s["ambient"] = b.colour();
    json lights = json::array();
    for (int i = b.pick(0, 3); i > 0; --i) lights.push_back(light(b));
    s["lights"] = lights;
    json objects = json::array();
    for (int i = b.pick(1, 3); i > 0; --i) objects.push_back(object(b));
    s["objects"] = objects;
    return s;
}

// A broken guarantee: said on stderr (which one, where), then a crash for libFuzzer to keep.
[[noreturn]] void finding(const char* what, int x = -1, int y = -1, int c = -1, int a = -1, int b = -1) {
    std::fprintf(stderr, "fuzz_grammar: %s (pixel %d,%d channel %d: %d vs %d)\n", what, x, y, c, a, b);
    __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace shadelab;
    Bytes bytes(data, size);
    const std::string text = scene(bytes).dump();
    if (std::getenv("SHADELAB_FUZZ_PRINT")) std::fprintf(stderr, "%s\n", text.c_str());  // the scene an input makes
    Scene s;
    try {
        s = parseScene(text, "grammar.json", SHADELAB_SOURCE_DIR "/scenes");
    } catch (const InputError&) {
        return 0;  // refused, with a message: what a bad scene should get
    }
    (void)checkScene(s);
    RenderOptions fast, scalar;
    fast.threads = scalar.threads = 1;
    scalar.simd = "off";
    const Image a = renderCpu(s, fast), b = renderCpu(s, scalar);
    if (a.rgb.size() != b.rgb.size() || a.rgb.size() != static_cast<std::size_t>(s.image.width) * s.image.height * 3)
        finding("an image of the wrong size");
    for (std::size_t i = 0; i < a.rgb.size(); ++i)
        if (std::abs(int(a.rgb[i]) - int(b.rgb[i])) > 1)  // SIMD = scalar within 1/255
            finding("the fast path and --simd off differ by more than 1/255", int(i / 3) % s.image.width, int(i / 3) / s.image.width,
                    int(i % 3), a.rgb[i], b.rgb[i]);
    const int x = s.image.width / 2, y = s.image.height / 2;
    const ProbeResult p = probePixel(s, x, y);
    const std::uint8_t* px = a.pixel(x, y);
    for (int c = 0; c < 3; ++c)
        if (p.rgb8[static_cast<std::size_t>(c)] != px[c]) finding("the probe is not the pixel", x, y, c, p.rgb8[static_cast<std::size_t>(c)], px[c]);
    PathTraceSettings pt;
    pt.samples = 1;
    pt.maxDepth = 2;
    pt.threads = 1;
    const LinearImage l = pathTrace(s, pt);
    for (const float v : l.rgb)
        if (!(v >= 0.0f) || !std::isfinite(v)) finding("the path tracer's radiance is negative or not finite");
    return 0;
}
