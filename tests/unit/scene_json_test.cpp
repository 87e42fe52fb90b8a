// Scene files: defaults, every key, and errors that name file, line:column, key path.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <gmock/gmock.h>

#include <fstream>
#include <sstream>

#include <shadelab/error.h>
#include <shadelab/scene_json.h>
#include <shadelab/shapes.h>

using namespace shadelab;
using ::testing::HasSubstr;

namespace {

Scene parse(const std::string& text, std::vector<SceneOverride> sets = {}) {
    return parseScene(text, "t.json", ".", sets);
}

// The message of the InputError parsing `text` throws ("" if none).
std::string errorOf(const std::string& text, std::vector<SceneOverride> sets = {}) {
    try {
        parse(text, sets);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(SceneJson, Defaults) {
    const Scene s = parse("{}");
    EXPECT_EQ(s.image.width, 640);
    EXPECT_EQ(s.image.height, 480);
    EXPECT_EQ(s.camera.eye, Vec3(0, 0, 5));
    EXPECT_EQ(s.camera.fovY, 45.0f);
    EXPECT_EQ(s.render.shading, ShadingMode::Phong);
    EXPECT_EQ(s.render.reflection, ReflectionModel::Phong);
    EXPECT_EQ(s.render.viewer, Viewer::Local);
    EXPECT_EQ(s.render.normalWeighting, NormalWeighting::Area);
    EXPECT_TRUE(s.render.cullBackfaces);
    EXPECT_FALSE(s.render.twoSided);
    EXPECT_EQ(s.ambient, Rgb(0.2f));
}

TEST(SceneJson, LightsAndColourDefaults) {
    const Scene s = parse(R"({"lights": [
        {"type": "point", "position": [1, 2, 3]},
        {"type": "point", "id": [0.5, 0.5, 0.5]},
        {"type": "spot", "direction": [0, -2, 0], "cutoff": 180, "exponent": 4},
        {"type": "area", "samples": [3, 2], "attenuation": [0, 0, 1]},
        {"type": "directional", "direction": [-1, -1, -1]}]})");
    ASSERT_EQ(s.lights.size(), 5u);
    const auto& p0 = std::get<PointLight>(s.lights[0]);
    EXPECT_EQ(p0.position, Vec3(1, 2, 3));
    EXPECT_EQ(p0.color.id, Rgb(1.0f));  // none of ia/id/is given: id = is = 1
    EXPECT_EQ(p0.color.is, Rgb(1.0f));
    EXPECT_EQ(p0.color.ia, Rgb(0.0f));
    const auto& p1 = std::get<PointLight>(s.lights[1]);
    EXPECT_EQ(p1.color.is, Rgb(0.0f));  // one given: the others default to 0
    EXPECT_EQ(std::get<SpotLight>(s.lights[2]).cutoff, 180.0f);
    const auto& a = std::get<AreaLight>(s.lights[3]);
    EXPECT_EQ(a.samplesU, 3);
    EXPECT_EQ(a.samplesV, 2);
    EXPECT_EQ(a.attenuation.c, 1.0f);
}

TEST(SceneJson, MaterialsPresetsAndOverrides) {
    const Scene s = parse(R"({
        "render": {"shading": "gouraud", "reflection": "blinn-phong"},
        "materials": {"mine": {"kd": [0.1, 0.2, 0.3], "shininess": 7}},
        "objects": [{"shape": "cube", "material": "mine", "shading": "flat"},
                    {"shape": "sphere", "material": "gold", "reflection": "lambert"},
                    {"shape": "plane", "material": {"ks": [1, 1, 1]}}]})");
    ASSERT_EQ(s.objects.size(), 3u);
    EXPECT_EQ(s.objects[0].material.kd, Rgb(0.1f, 0.2f, 0.3f));
    EXPECT_EQ(s.objects[0].material.ka, Rgb(0.2f));  // GL default where not given
    EXPECT_EQ(s.objects[0].shading, ShadingMode::Flat);
    EXPECT_FALSE(s.objects[0].reflection.has_value());
    // gold: shine 0.4 × 128 = 51.2
    EXPECT_FLOAT_EQ(s.objects[1].material.shininess, 51.2f);
    EXPECT_EQ(s.objects[1].reflection, ReflectionModel::Lambert);
    EXPECT_EQ(s.objects[2].material.ks, Rgb(1.0f));
}

TEST(SceneJson, SetOverrides) {
    const std::string text = R"({"lights": [{"type": "point"}], "materials": {"m": {}}})";
    const Scene s = parse(text, {{"lights.0.attenuation", "[0,0,1]"},
                                 {"materials.m.shininess", "100"},
                                 {"render.shading", "flat"},  // not JSON: taken as a string
                                 {"image.width", "100"}});
    EXPECT_EQ(std::get<PointLight>(s.lights[0]).attenuation.c, 1.0f);
    EXPECT_EQ(s.render.shading, ShadingMode::Flat);
    EXPECT_EQ(s.image.width, 100);
    // Array elements are not created.
    EXPECT_THAT(errorOf(text, {{"lights.1.id", "[1,1,1]"}}), HasSubstr("no element lights.1"));
    // The result is validated like the file, and the message says where the value came from.
    const std::string e = errorOf(text, {{"lights.0.cutoff", "30"}});
    EXPECT_THAT(e, HasSubstr("--set lights.0.cutoff"));
    EXPECT_THAT(e, HasSubstr("unknown key \"cutoff\""));
}

struct BadCase {
    const char* name;
    const char* text;
    const char* where;   // expected "file:line:col"
    const char* what;    // expected part of the message
};

std::ostream& operator<<(std::ostream& os, const BadCase& c) { return os << c.name; }

class SceneJsonErrors : public ::testing::TestWithParam<BadCase> {};

TEST_P(SceneJsonErrors, NamesPlaceAndExpectation) {
    const BadCase& c = GetParam();
    const std::string e = errorOf(c.text);
    ASSERT_FALSE(e.empty()) << "no error for " << c.name;
    EXPECT_THAT(e, HasSubstr(c.where)) << e;
    EXPECT_THAT(e, HasSubstr(c.what)) << e;
}

INSTANTIATE_TEST_SUITE_P(
    All, SceneJsonErrors,
    ::testing::Values(
        BadCase{"malformed", "{\n  \"image\": {\"width\": 3,}\n}", "t.json:2:", "invalid JSON"},
        BadCase{"unknown_key", "{\n  \"camera\": {\"eyes\": [0, 0, 1]}\n}", "t.json:2:14", "camera.eyes: unknown key \"eyes\""},
        BadCase{"wrong_type", "{\"image\": {\"width\": \"wide\"}}", "t.json:1:21", "image.width: expected an integer"},
        BadCase{"negative_shininess", "{\"materials\": {\"m\": {\"shininess\": -1}}}", "t.json:1:35",
                "materials.m.shininess: expected a number ≥ 0, got -1"},
        BadCase{"negative_size", "{\"objects\": [{\"shape\": \"cube\", \"size\": -2}]}", "t.json:1:40",
                "objects.0.size: expected a number > 0"},
        BadCase{"zero_direction", "{\"lights\": [{\"type\": \"directional\", \"direction\": [0, 0, 0]}]}", "t.json:1:50",
                "lights.0.direction: expected a non-zero vector"},
        BadCase{"cutoff_range", "{\"lights\": [{\"type\": \"spot\", \"cutoff\": 91}]}", "t.json:1:40",
                "lights.0.cutoff: expected a number in [0, 90] or 180, got 91"},
        BadCase{"infinity", "{\"ambient\": [1e999, 0, 0]}", "t.json:1:14", "expected a finite number, got 1e999"},
        BadCase{"samples", "{\"lights\": [{\"type\": \"area\", \"samples\": [0, 4]}]}", "t.json:1:42",
                "lights.0.samples.0: expected an integer in [1, 64], got 0"},
        BadCase{"unknown_material", "{\"objects\": [{\"shape\": \"cube\", \"material\": \"unobtainium\"}]}", "t.json:1:44",
                "unknown material \"unobtainium\""},
        BadCase{"unknown_shape", "{\"objects\": [{\"shape\": \"dodecahedron\"}]}", "t.json:1:24",
                "unknown shape \"dodecahedron\""},
        BadCase{"missing_mesh", "{\"objects\": [{\"shape\": \"mesh\", \"file\": \"nope.obj\"}]}", "t.json:1:40",
                "cannot open mesh file"},
        BadCase{"too_large", "{\"image\": {\"width\": 20000}}", "t.json:1:21", "image.width: expected an integer in [1, 16384]"},
        BadCase{"too_many_pixels", "{\"image\": {\"width\": 16384, \"height\": 16384}}", "t.json:1:11",
                "more than the limit"},
        BadCase{"light_type", "{\"lights\": [{\"type\": \"laser\"}]}", "t.json:1:22", "lights.0.type: expected one of"},
        BadCase{"attenuation_zero", "{\"lights\": [{\"type\": \"point\", \"attenuation\": [0, 0, 0]}]}", "t.json:1:46",
                "at least one positive"},
        BadCase{"nan_as_string", "{\"camera\": {\"fov_y\": \"NaN\"}}", "t.json:1:22", "camera.fov_y: expected a number"},
        BadCase{"unknown_top", "{\"lightz\": []}", "t.json:1:2", "unknown key \"lightz\""}),
    [](const auto& p) { return std::string(p.param.name); });

TEST(SceneJson, MaterialBaseAndMicrofacet) {
    const Scene s = parse(R"({
        "render": {"reflection": "cook-torrance", "microfacet": {"distribution": "ggx", "geometry": "smith"}},
        "materials": {"a_rough": {"base": "z_metal", "roughness": 0.9},
                      "z_metal": {"base": "metal_gold", "roughness": 0.2}},
        "objects": [{"shape": "cube", "material": "a_rough"},
                    {"shape": "cube", "material": {"base": "jade", "ks": [1, 1, 1]},
                     "reflection": "oren-nayar", "microfacet": {"distribution": "beckmann"}}]})");
    EXPECT_EQ(s.render.reflection, ReflectionModel::CookTorrance);
    EXPECT_EQ(s.render.microfacet.distribution, Distribution::GGX);
    EXPECT_EQ(s.render.microfacet.geometry, Geometry::Smith);
    // a_rough ← z_metal ← metal_gold, whatever the key order: gold's F0, roughness 0.9.
    EXPECT_EQ(s.objects[0].material.ks, findMaterialPreset("metal_gold")->ks);
    EXPECT_EQ(s.objects[0].material.roughness, 0.9f);
    EXPECT_EQ(s.objects[1].material.kd, findMaterialPreset("jade")->kd);
    EXPECT_EQ(s.objects[1].material.ks, Rgb(1.0f));
    EXPECT_EQ(s.objects[1].reflection, ReflectionModel::OrenNayar);
    ASSERT_TRUE(s.objects[1].microfacet.has_value());
    EXPECT_EQ(s.objects[1].microfacet->distribution, Distribution::Beckmann);
    EXPECT_EQ(s.objects[1].microfacet->geometry, Geometry::Smith);  // the scene's, where the object gives none
    EXPECT_THAT(errorOf(R"({"materials": {"a": {"base": "b"}, "b": {"base": "a"}}})"), HasSubstr("cycle"));
    EXPECT_THAT(errorOf(R"({"materials": {"a": {"base": "nothing"}}})"), HasSubstr("materials.a.base: unknown material"));
    EXPECT_THAT(errorOf(R"({"render": {"microfacet": {"distribution": "phong"}}})"),
                HasSubstr("render.microfacet.distribution: expected one of \"beckmann\", \"ggx\""));
}

// Chains of "base": as long as kMaxBaseChain (64) and no longer, read without recursion; many
// materials are read in linear time (30,000 deep overflowed the stack; 10,000 took seconds).
TEST(SceneJson, MaterialBaseChainsAreBounded) {
    auto chain = [](int n) {  // m0 ← m1 ← … ← m(n−1), each based on the previous, m0 on jade
        std::string t = R"({"materials": {"m0": {"base": "jade"})";
        for (int i = 1; i < n; ++i) t += fmt::format(R"(, "m{}": {{"base": "m{}", "shininess": {}}})", i, i - 1, i);
        return t + "}}";
    };
    const Scene ok = parseScene(chain(64) + "", "s.json", ".");
    (void)ok;
    EXPECT_THAT(errorOf(chain(65)), HasSubstr("a chain of more than 64 materials through \"base\""));
    EXPECT_THAT(errorOf(chain(30000)), HasSubstr("a chain of more than 64"));
    std::string many = R"({"materials": {)";
    for (int i = 0; i < 20000; ++i) many += fmt::format(R"({}"p{}": {{"base": "jade", "shininess": {}}})", i ? ", " : "", i, i % 100);
    many += R"(}, "objects": [{"shape": "cube", "material": "p19999"}]})";
    const Scene s = parseScene(many, "s.json", ".");
    EXPECT_EQ(s.objects[0].material.shininess, 99.0f);
    EXPECT_EQ(s.objects[0].material.kd, findMaterialPreset("jade")->kd);
}

// The viewer reads its document again after every edit: a shape whose keys did not change is
// taken from the cache, the same triangles, and only a changed shape is tessellated again.
TEST(SceneJson, ShapeCacheTessellatesOnlyChangedShapes) {
    ShapeCache cache;
    const std::string a = R"({"objects": [{"shape": "sphere", "segments": 12, "material": "gold"},
                                          {"shape": "cube", "transform": {"translate": [1, 0, 0]}}]})";
    const Scene first = parseScene(a, "a.json", ".", {}, &cache);
    EXPECT_EQ(cache.misses, 2u);  // both tessellated
    EXPECT_EQ(cache.hits, 0u);
    // A new material and a moved cube: no shape key changed.
    const std::string b = R"({"objects": [{"shape": "sphere", "segments": 12, "material": "ruby"},
                                          {"shape": "cube", "transform": {"translate": [2, 0, 0]}}]})";
    const Scene second = parseScene(b, "b.json", ".", {}, &cache);
    EXPECT_EQ(cache.hits, 2u);
    EXPECT_EQ(second.objects[0].mesh.positions, first.objects[0].mesh.positions);
    EXPECT_EQ(second.objects[0].mesh.corners, first.objects[0].mesh.corners);
    EXPECT_NE(second.objects[0].material.kd, first.objects[0].material.kd);
    // More segments: that sphere alone is tessellated again; the unused entry is dropped.
    const std::string c = R"({"objects": [{"shape": "sphere", "segments": 16, "material": "ruby"},
                                          {"shape": "cube"}]})";
    const Scene third = parseScene(c, "c.json", ".", {}, &cache);
    EXPECT_EQ(cache.misses, 3u);
    EXPECT_EQ(cache.hits, 3u);
    EXPECT_EQ(third.objects[0].mesh.faceCount(), 16u * 32u);  // 16 segments × the default 32 rings
    parseScene(c, "c.json", ".", {}, &cache);
    EXPECT_EQ(cache.size(), 2u);
}

TEST(SceneJson, ObjectsKnowTheirSourceEntry) {
    const Scene s = parseScene(R"({"objects": [{"shape": "cube"}, {"shape": "plane"}]})", "s.json", ".");
    ASSERT_EQ(s.objects.size(), 2u);
    EXPECT_EQ(s.objects[0].source, 0u);
    EXPECT_EQ(s.objects[1].source, 1u);
}

// A one-line scene is read in linear time (the positions of its values are offsets, turned into
// line:column only for a message), and nesting deeper than 64 levels is refused, not recursed into.
TEST(SceneJson, OneLineScenesAndDeepNesting) {
    std::string lights = R"({"lights": [)";
    for (int i = 0; i < 16000; ++i) lights += std::string(i ? "," : "") + R"({"type": "point", "position": [1, 2, 3]})";
    lights += R"(], "objects": [{"shape": "cube", "size": -1}]})";
    EXPECT_THAT(errorOf(lights), HasSubstr("objects.0.size"));  // the message still points into the line
    EXPECT_THAT(errorOf(lights), HasSubstr(fmt::format("t.json:1:{}:", lights.find("-1") + 1)));
    const std::string deep = R"({"about": )" + std::string(100000, '[') + std::string(100000, ']') + "}";
    EXPECT_THAT(errorOf(deep), HasSubstr("nested deeper than 64 levels"));
}

// Numbers a float cannot carry through the pipeline, and work without bound, are refused before
// anything is drawn, naming the limit.
TEST(SceneJson, LimitsAreEnforced) {
    EXPECT_THAT(errorOf(R"({"objects": [{"shape": "sphere", "radius": 3.4e38}]})"),
                HasSubstr("objects.0.radius: expected a number within ±1e+09"));
    EXPECT_THAT(errorOf(R"({"objects": [{"shape": "sphere", "transform": {"translate": [1e39, 0, 0]}}]})"),
                HasSubstr("objects.0.transform.translate.0: expected a number within ±1e+09"));
    EXPECT_THAT(errorOf(R"({"camera": {"near": 1e-300}})"), HasSubstr("camera.near: expected a number ≥ 1e-09"));
    EXPECT_THAT(errorOf(R"({"camera": {"fov_y": 1e-300}})"), HasSubstr("camera.fov_y"));
    // What is computed from the numbers stays inside the limits too (fuzz/regressions/grammar/):
    // a direction floats can normalise (1e-30² is 0 in float), edges that span an area, a scale
    // whose inverse is finite, f_att within float, objects and a framing camera within ±1e9.
    EXPECT_THAT(errorOf(R"({"lights": [{"type": "directional", "direction": [1e-30, 0, 0]}]})"),
                HasSubstr("lights.0.direction: expected a vector at least 1e-12 long (a direction), got [1e-30,0,0]"));
    EXPECT_THAT(errorOf(R"({"camera": {"eye": [1e-30, 0, 0], "target": [0, 0, 0]}})"),
                HasSubstr("camera.target: expected a target at least 1e-12 from eye"));
    EXPECT_THAT(errorOf(R"({"lights": [{"type": "area", "edge_u": [1, 0, 0], "edge_v": [2, 0, 0]}]})"),
                HasSubstr("lights.0.edge_v: expected an edge not parallel to edge_u"));
    EXPECT_THAT(errorOf(R"({"objects": [{"shape": "cube", "transform": {"scale": [1, 1e-45, 1]}}]})"),
                HasSubstr("objects.0.transform.scale.1: expected a scale factor of at least 1e-09 in size"));
    EXPECT_THAT(errorOf(R"({"objects": [{"shape": "cube", "transform": {"matrix": [1e-10, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]}}]})"),
                HasSubstr("objects.0.transform.matrix: expected a matrix whose inverse stays within ±1e+09"));
    EXPECT_THAT(errorOf(R"({"lights": [{"type": "point", "attenuation": [1e-45, 0, 1]}]})"),
                HasSubstr("lights.0.attenuation.0: expected 0 or a coefficient of at least 1e-09, got 1e-45"));
    EXPECT_THAT(errorOf(R"({"objects": [{"shape": "sphere", "radius": 1e9, "transform": {"scale": [2, 2, 2]}}]})"),
                HasSubstr("objects.0: this object reaches 2e+09 from the origin"));
    EXPECT_THAT(errorOf(R"({"camera": {"fov_y": 0.001, "fit": true}, "image": {"width": 1, "height": 16000},
                            "objects": [{"shape": "sphere", "radius": 1e8}]})"),
                HasSubstr("camera.fit: to frame the objects in a 1×16000 image at fov_y 0.001°"));
    EXPECT_THAT(errorOf(R"({"camera": {"fit": true}, "objects": [{"shape": "sphere", "radius": 0.5, "transform": {"translate": [3.5e8, 0, 0]}}]})"),
                HasSubstr("camera.fit: the objects are 3.5e+08 from the origin, and too small for floats to frame there"));
    std::string many = R"({"lights": [)";
    for (int i = 0; i < 250; ++i) many += std::string(i ? "," : "") + R"({"type": "area", "samples": [64, 64]})";
    many += "]}";
    // 4 × 4096 = 16384 is the limit: the fifth area light passes it.
    EXPECT_THAT(errorOf(many), HasSubstr("lights.4: the lights so far are 20480 point lights"));
}

// Every shape of the table, read as the table says: its keys' defaults are the table's function
// of the defaults (the same triangles), a count past its limit is refused naming the key and the
// range, a size must be > 0, and the viewer's sliders stay within what the reader accepts.
TEST(SceneJson, EveryShapeReadsAsItsTableSays) {
    for (const ShapeSpec& spec : shapeTable()) {
        SCOPED_TRACE(spec.name);
        const Scene s = parse(fmt::format(R"({{"objects": [{{"shape": "{}"}}]}})", spec.name));
        std::vector<double> defaults;
        for (const ShapeParam& p : spec.params) defaults.push_back(p.def);
        const Mesh direct = spec.make(defaults);
        ASSERT_GT(direct.faceCount(), 0u);
        EXPECT_EQ(s.objects.at(0).mesh.positions, direct.positions);
        EXPECT_EQ(s.objects.at(0).mesh.corners, direct.corners);
        for (const ShapeParam& p : spec.params) {
            SCOPED_TRACE(p.key);
            if (p.integer) {
                EXPECT_THAT(errorOf(fmt::format(R"({{"objects": [{{"shape": "{}", "{}": {}}}]}})", spec.name, p.key, p.max + 1)),
                            HasSubstr(fmt::format("objects.0.{}", p.key)));
                EXPECT_THAT(errorOf(fmt::format(R"({{"objects": [{{"shape": "{}", "{}": {}}}]}})", spec.name, p.key, p.min - 1)),
                            HasSubstr(fmt::format("{}", p.min)));
                EXPECT_LE(p.min, p.sliderMin);
                EXPECT_LE(p.sliderMax, p.max);
            } else {
                EXPECT_THAT(errorOf(fmt::format(R"({{"objects": [{{"shape": "{}", "{}": 0}}]}})", spec.name, p.key)),
                            HasSubstr(fmt::format("objects.0.{}", p.key)));
                EXPECT_GT(p.sliderMin, 0.0);
            }
            EXPECT_GE(p.def, p.integer ? p.min : p.sliderMin);
        }
    }
    EXPECT_THAT(errorOf(R"({"objects": [{"shape": "dodecahedron"}]})"),
                HasSubstr("expected one of sphere, icosphere, cube, plane, cylinder, cone, torus, teapot, mesh"));
}

// docs/scene-format.md's table of shapes says what the shape table holds: a row for each
// shape, with each key and its default.
TEST(SceneJson, TheShapeDocsAreTheTable) {
    std::ifstream in(std::string(SHADELAB_SOURCE_DIR) + "/docs/scene-format.md");
    std::stringstream ss;
    ss << in.rdbuf();
    std::vector<std::string> rows;
    for (std::string line; std::getline(ss, line);)
        if (line.rfind("| `", 0) == 0) rows.push_back(line);
    for (const ShapeSpec& spec : shapeTable()) {
        const std::string name = fmt::format("`{}`", spec.name);
        const auto row = std::find_if(rows.begin(), rows.end(), [&](const std::string& r) {
            return r.substr(0, r.find(" | ", 2)).find(name) != std::string::npos;
        });
        ASSERT_NE(row, rows.end()) << spec.name << " has no row in docs/scene-format.md";
        for (const ShapeParam& p : spec.params)
            EXPECT_THAT(*row, HasSubstr(fmt::format("`{}` {:g}", p.key, p.def))) << spec.name;
    }
}
