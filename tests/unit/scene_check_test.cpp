// The warnings pass (shadelab/scene_check.h): each warning fires on the mistake it is for and
// stays silent on the same scene made right. The scenes are small: a floor (the xz-plane,
// facing +y, 8 × 8) or a sphere, and one or two lights.
#include <gtest/gtest.h>

#include <regex>
#include <set>
#include <string>

#include <shadelab/i18n.h>
#include <shadelab/scene_check.h>
#include <shadelab/scene_json.h>

#include "hangul.h"

using namespace shadelab;

namespace {

using shadelab::test::hasHangul;

std::vector<SceneWarning> check(const std::string& json) { return checkScene(parseScene(json, "t.json", ".")); }

// The warnings whose first path is `path`.
int count(const std::vector<SceneWarning>& ws, const std::string& path, const std::string& word = "") {
    int n = 0;
    for (const SceneWarning& w : ws) n += w.paths.front() == path && w.message.find(word) != std::string::npos;
    return n;
}

std::string all(const std::vector<SceneWarning>& ws) {
    std::string s;
    for (const SceneWarning& w : ws) s += w.paths.front() + ": " + w.message + "\n";
    return s;
}

// A floor of 32 × 32 cells under one light (given as JSON), seen from above, Phong-shaded.
std::string floorUnder(const std::string& light, const std::string& extra = "") {
    return R"({"camera": {"eye": [0, 5, 6], "target": [0, 0, 0]}, "lights": [)" + light +
           R"(], "objects": [{"shape": "plane", "size": 8, "subdivisions": 32, "material": "white_plastic", "shading": "phong")" +
           extra + "}]}";
}


}  // namespace

TEST(SceneCheck, TheDemoScenesAreSilent) {
    const std::string spot = R"({"type": "spot", "position": [0, 4, 0], "direction": [0, -1, 0], "cutoff": 30})";
    EXPECT_TRUE(check(floorUnder(spot)).empty()) << all(check(floorUnder(spot)));
    for (const char* f : {"shading.json", "materials.json", "lights.json", "attenuation.json", "teapot.json", "shapes.json"}) {
        const auto ws = checkScene(loadSceneFile(std::string(SHADELAB_SOURCE_DIR) + "/scenes/" + f));
        EXPECT_TRUE(ws.empty()) << f << ":\n" << all(ws);
    }
}

TEST(SceneCheck, ACutoffInRadiansIsNamed) {
    // 0.5 rad = 0.5 × 180/π = 28.6479°.
    const auto ws = check(floorUnder(R"({"type": "spot", "position": [0, 4, 0], "direction": [0, -1, 0], "cutoff": 0.5})"));
    ASSERT_EQ(count(ws, "lights.0.cutoff", "did you mean 28.6°"), 1) << all(ws);
    // 2° and more is a narrow cone someone may mean.
    EXPECT_EQ(count(check(floorUnder(R"({"type": "spot", "position": [0, 4, 0], "direction": [0, -1, 0], "cutoff": 2})")),
                    "lights.0.cutoff"),
              0);
    EXPECT_EQ(count(check(floorUnder(R"({"type": "spot", "position": [0, 4, 0], "direction": [0, -1, 0], "cutoff": 0})")),
                    "lights.0.cutoff", "lights nothing"),
              1);
}

TEST(SceneCheck, ASpotPointingAwayReachesNothing) {
    const auto up = check(floorUnder(R"({"type": "spot", "position": [0, 4, 0], "direction": [0, 1, 0], "cutoff": 30})"));
    EXPECT_EQ(count(up, "lights.0.direction", "contains no point of any object"), 1) << all(up);
    // 4 units above a floor that reaches 4 units out: a 30° cone (radius 4·tan 30° = 2.3) lands on it.
    EXPECT_TRUE(check(floorUnder(R"({"type": "spot", "position": [0, 4, 0], "direction": [0, -1, 0], "cutoff": 30})")).empty());
    // Aimed off the floor's edge: at (10, 0, 0) from (10, 4, 0), a 20° cone reaches x ≥ 10 − 1.46: none of it.
    const auto off = check(floorUnder(R"({"type": "spot", "position": [10, 4, 0], "direction": [0, -1, 0], "cutoff": 20})"));
    EXPECT_EQ(count(off, "lights.0.direction", "no point of any object"), 1) << all(off);
}

TEST(SceneCheck, ALightBehindEverySurfaceIsNamed) {
    // Below the floor, which faces up.
    const auto below = check(floorUnder(R"({"type": "point", "position": [0, -3, 0]})"));
    EXPECT_EQ(count(below, "lights.0.position", "faces away"), 1) << all(below);
    EXPECT_TRUE(check(floorUnder(R"({"type": "point", "position": [0, 3, 0]})")).empty());
    // A directional light travelling up (from below) says which way "direction" goes.
    const auto dir = check(floorUnder(R"({"type": "directional", "direction": [0, 1, 0]})"));
    EXPECT_EQ(count(dir, "lights.0.direction", "the way the light travels"), 1) << all(dir);
    EXPECT_TRUE(check(floorUnder(R"({"type": "directional", "direction": [0, -1, 0]})")).empty());
    // Two-sided lighting lights the back: then the light below does reach it.
    EXPECT_TRUE(check(R"({"render": {"two_sided": true}, "lights": [{"type": "point", "position": [0, -3, 0]}],
                          "objects": [{"shape": "plane", "size": 8, "material": "white_plastic"}]})")
                    .empty());
}

TEST(SceneCheck, ALightAttenuatedToNothingIsNamed) {
    // 3 above the floor: f_att ≤ 1/(1 + 100·9) = 0.0011, × Kd 0.55 < 1/255 everywhere.
    const auto dim = check(floorUnder(R"({"type": "point", "position": [0, 3, 0], "attenuation": [1, 0, 100]})"));
    EXPECT_EQ(count(dim, "lights.0.attenuation", "below 1/255"), 1) << all(dim);
    // c = 1: f_att = 1/9 at the centre, × 0.55 = 0.061: seen.
    EXPECT_TRUE(check(floorUnder(R"({"type": "point", "position": [0, 3, 0], "attenuation": [1, 0, 1]})")).empty());
}

TEST(SceneCheck, AnObjectNoLightReachesIsNamed) {
    // A spot on the floor (cone radius 4·tan 20° = 1.46) and a sphere 3 units to the side.
    const std::string scene = R"({"camera": {"eye": [0, 5, 6], "target": [0, 0, 0]},
        "lights": [{"type": "spot", "position": [0, 4, 0], "direction": [0, -1, 0], "cutoff": 20}],
        "objects": [{"shape": "plane", "size": 8, "subdivisions": 32, "material": "white_plastic"},
                    {"shape": "sphere", "radius": 0.5, "material": "red_plastic", "transform": {"translate": [3, 0.5, 0]}}]})";
    const auto ws = check(scene);
    EXPECT_EQ(count(ws, "objects.1", "no light reaches this sphere"), 1) << all(ws);
    EXPECT_EQ(count(ws, "objects.0"), 0) << all(ws);
    // Widen the cone to 45° (radius 4): the sphere is inside it.
    std::string wide = scene;
    wide.replace(wide.find("\"cutoff\": 20"), 12, "\"cutoff\": 45");
    EXPECT_TRUE(check(wide).empty()) << all(check(wide));
}

TEST(SceneCheck, AGouraudFloorTooCoarseForItsSpotIsNamed) {
    // The plane of 1 cell has its 4 vertices at (±4, 0, ±4): outside a 20° cone from 4 above
    // (radius 1.46), which falls on its one face. Gouraud lights the corners only: the spot vanishes.
    const std::string spot = R"({"type": "spot", "position": [0, 4, 0], "direction": [0, -1, 0], "cutoff": 20})";
    const std::string coarse = R"({"lights": [)" + spot +
                               R"(], "objects": [{"shape": "plane", "size": 8, "material": "white_plastic", "shading": "gouraud"}]})";
    const auto ws = check(coarse);
    EXPECT_EQ(count(ws, "objects.0.shading", "none of its 4 vertices"), 1) << all(ws);
    // Phong lights every pixel; 32 × 32 cells put vertices under the cone: both are right.
    std::string phong = coarse;
    phong.replace(phong.find("gouraud"), 7, "phong");
    EXPECT_TRUE(check(phong).empty()) << all(check(phong));
    std::string fine = coarse;
    fine.replace(fine.find("\"size\": 8"), 9, "\"size\": 8, \"subdivisions\": 32");
    EXPECT_TRUE(check(fine).empty()) << all(check(fine));
}

TEST(SceneCheck, AMaterialThatSaturatesIsNamed) {
    // Ka·A = 0.5 and Kd·Id·(N·L) up to 2: the sum passes 1 over most of the lit half and more.
    const std::string hot = R"({"camera": {"eye": [0, 0, 5], "target": [0, 0, 0]}, "ambient": [0.5, 0.5, 0.5],
        "materials": {"hot": {"ka": [1, 1, 1], "kd": [1, 1, 1], "ks": [0, 0, 0]}},
        "lights": [{"type": "point", "position": [0, 0, 5], "id": [2, 2, 2]}],
        "objects": [{"shape": "sphere", "material": "hot"}]})";
    const auto ws = check(hot);
    EXPECT_EQ(count(ws, "materials.hot.kd", "exceed 1 over"), 1) << all(ws);
    // Id = 0.4 and A = 0.1: at most 0.1 + 0.4 = 0.5.
    std::string mild = hot;
    mild.replace(mild.find("\"id\": [2, 2, 2]"), 15, "\"id\": [0.4, 0.4, 0.4]");
    mild.replace(mild.find("\"ambient\": [0.5, 0.5, 0.5]"), 26, "\"ambient\": [0.1, 0.1, 0.1]");
    EXPECT_TRUE(check(mild).empty()) << all(check(mild));
    // Mirrored (scale −1 along x), the sphere's outside still faces the camera: the same warning.
    std::string mirrored = hot;
    mirrored.replace(mirrored.find("\"material\": \"hot\"}"), 18, "\"material\": \"hot\", \"transform\": {\"scale\": [-1, 1, 1]}}");
    const auto wm = check(mirrored);
    EXPECT_EQ(count(wm, "materials.hot.kd", "exceed 1 over"), 1) << all(wm);
}

TEST(SceneCheck, ShininessZeroWithSpecularIsNamed) {
    const std::string flat = R"({"materials": {"m": {"kd": [0.5, 0.5, 0.5], "ks": [0.5, 0.5, 0.5], "shininess": 0}},
        "lights": [{"type": "point", "position": [2, 2, 5]}], "objects": [{"shape": "sphere", "material": "m"}]})";
    const auto ws = check(flat);
    EXPECT_EQ(count(ws, "materials.m.shininess", "(R·V)^0 = 1"), 1) << all(ws);
    // An inline material is named at the object.
    const auto inl = check(R"({"lights": [{"type": "point", "position": [2, 2, 5]}],
        "objects": [{"shape": "sphere", "material": {"kd": [0.5, 0.5, 0.5], "ks": [0.5, 0.5, 0.5], "shininess": 0}}]})");
    EXPECT_EQ(count(inl, "objects.0.material.shininess"), 1) << all(inl);
    // Shininess 30, or Ks 0, or a model without an exponent (Lambert): silent.
    std::string ok = flat;
    ok.replace(ok.find("\"shininess\": 0"), 14, "\"shininess\": 30");
    EXPECT_TRUE(check(ok).empty()) << all(check(ok));
    std::string lambert = flat;
    lambert.replace(lambert.find("\"objects\""), 9, "\"render\": {\"reflection\": \"lambert\"}, \"objects\"");
    EXPECT_TRUE(check(lambert).empty()) << all(check(lambert));
}

// A plane 10⁸ across seen from 2 above it: its triangles cross the near plane (0.1) and reach
// √((5·10⁷)² + 2² + (5·10⁷ + 3)²) ≈ 7.07·10⁷ from the eye (0, 2, 3), 7.07·10⁸ times the near
// distance — past 10⁶, where GL's float clipping and the interpolated positions were measured
// to go wrong (docs/warnings.md).
std::string planeOfSize(const std::string& size, const std::string& near = "0.1", const std::string& extra = "",
                        const std::string& view = R"("eye": [0, 2, 3], "target": [0, 0, 0])") {
    return R"({"camera": {)" + view + R"(, "near": )" + near +
           R"(, "far": 1000000000}, "lights": [{"type": "directional", "direction": [0, -1, -0.2]}],
        "objects": [{"shape": "plane", "size": )" + size + R"(, "material": "white_plastic"}, {"shape": "sphere", "radius": 0.5,
        "transform": {"translate": [0, 0.5, 0]}})" + extra + "]}";
}

TEST(SceneCheck, GeometryTooLargeForFloatIsNamed) {
    const auto ws = check(planeOfSize("1e8"));
    ASSERT_EQ(count(ws, "objects.0", "10⁶"), 1) << all(ws);
    EXPECT_EQ(ws.size(), 1u) << all(ws);
    EXPECT_EQ(ws[0].kind, SceneWarning::Kind::BeyondFloat);
    EXPECT_EQ(ws[0].paths, (std::vector<std::string>{"objects.0", "camera.near"}));
    EXPECT_NE(ws[0].message.find("crosses the near plane and reaches 7.1·10⁷ from the eye, 7.1·10⁸ times the near distance 0.1"),
              std::string::npos)
        << ws[0].message;
    // The bound: 3·10⁵ across reaches √((1.5·10⁵)² + 2² + (1.5·10⁵ + 3)²) ≈ 2.12·10⁵, 2.1·10⁶
    // times near (warned: llvmpipe still drew this one right, docs/warnings.md); 10⁵ across:
    // 7.07·10⁴ away, 7.07·10⁵ times near: silent. 10⁸ with near 100: 7.07·10⁵ times, silent.
    EXPECT_EQ(count(check(planeOfSize("3e5")), "objects.0", "2.1·10⁶ times the near distance 0.1"), 1)
        << all(check(planeOfSize("3e5")));
    EXPECT_TRUE(check(planeOfSize("1e5")).empty()) << all(check(planeOfSize("1e5")));
    EXPECT_TRUE(check(planeOfSize("1e8", "100")).empty()) << all(check(planeOfSize("1e8", "100")));
    // Far and large but wholly beyond the near plane (a sphere of radius 10³, 10⁴ away, near
    // 0.001: 1.1·10⁷ times near): no triangle of it is clipped there, so silent; the plane, 10³
    // across, reaches √(500² + 2² + 503²) ≈ 709, 7.09·10⁵ times near.
    const std::string backdrop =
        R"(, {"shape": "sphere", "radius": 1000, "material": "white_plastic", "transform": {"translate": [0, 0, -10000]}})";
    EXPECT_TRUE(check(planeOfSize("1e3", "0.001", backdrop)).empty()) << all(check(planeOfSize("1e3", "0.001", backdrop)));
    // Seen from straight above, 2 away, the plane crosses no near plane, but every point of it
    // in view is found from corners √2·5·10⁷ ≈ 7.07·10⁷ away: 3.5·10⁷ times the depth 2.
    const std::string above = R"("eye": [0, 2, 0], "target": [0, 0, 0], "up": [0, 0, -1])";
    const auto wa = check(planeOfSize("1e8", "0.1", "", above));
    ASSERT_EQ(wa.size(), 1u) << all(wa);
    EXPECT_EQ(wa[0].paths, (std::vector<std::string>{"objects.0", "camera.eye"}));
    EXPECT_NE(wa[0].message.find("reaches 7.1·10⁷ from the eye, 3.5·10⁷ times the depth 2 of its nearest corner"), std::string::npos)
        << wa[0].message;
    EXPECT_TRUE(check(planeOfSize("1e5", "0.1", "", above)).empty()) << all(check(planeOfSize("1e5", "0.1", "", above)));
}

TEST(SceneCheck, WarningsAreLocatedInTheFile) {
    // locateInSceneFile points at the value the warning names, or at an override.
    const std::string file = std::string(SHADELAB_SOURCE_DIR) + "/examples/slides/spot.json";
    std::string chosen;
    const std::string at = locateInSceneFile(file, {}, {"lights.0.cutoff"}, &chosen);
    EXPECT_EQ(chosen, "lights.0.cutoff");
    EXPECT_NE(at.find("spot.json:9:"), std::string::npos) << at;
    const SceneOverride set{"lights.0.cutoff", "0.5"};
    EXPECT_NE(locateInSceneFile(file, {&set, 1}, {"lights.0.cutoff"}).find("(--set lights.0.cutoff)"), std::string::npos);
    // A path the file does not give falls back to the next one, then to the enclosing value.
    locateInSceneFile(file, {}, {"materials.white_plastic.kd", "objects.0.material"}, &chosen);
    EXPECT_EQ(chosen, "objects.0.material");
}

// Every sentence of the warnings pass in Korean (docs/i18n.md): each scene above that warns, read
// again with the thread speaking Korean, gives the same warnings at the same places, each one
// from the catalogue (no msgid asked for that po/ko.po lacks) and Korean throughout: its only
// Latin letters are the chapter's symbols and the scene's keys and values, which stay as the file
// spells them ("direction", "phong").
TEST(SceneCheck, EveryWarningInKorean) {
    const std::string spot = R"({"type": "spot", "position": [0, 4, 0], "direction": [0, -1, 0], "cutoff": 20})";
    const std::vector<std::string> scenes{
        floorUnder(R"({"type": "spot", "position": [0, 4, 0], "direction": [0, -1, 0], "cutoff": 0.5})"),
        floorUnder(R"({"type": "spot", "position": [0, 4, 0], "direction": [0, -1, 0], "cutoff": 0})"),
        floorUnder(R"({"type": "spot", "position": [0, 4, 0], "direction": [0, 1, 0], "cutoff": 30})"),
        floorUnder(R"({"type": "area", "position": [-1, 3, -1], "edge_u": [0, 0, 2], "edge_v": [2, 0, 0], "cosine": true})"),
        floorUnder(R"({"type": "point", "position": [0, -3, 0]})"),
        floorUnder(R"({"type": "directional", "direction": [0, 1, 0]})"),
        floorUnder(R"({"type": "point", "position": [0, 3, 0], "attenuation": [1, 0, 100]})"),
        R"({"camera": {"eye": [0, 5, 6], "target": [0, 0, 0]}, "lights": [)" + spot +
            R"(], "objects": [{"shape": "plane", "size": 8, "subdivisions": 32, "material": "white_plastic"},
            {"shape": "sphere", "radius": 0.5, "material": "red_plastic", "transform": {"translate": [3, 0.5, 0]}}]})",
        R"({"lights": [)" + spot + R"(], "objects": [{"shape": "plane", "size": 8, "material": "white_plastic", "shading": "gouraud"}]})",
        R"({"camera": {"eye": [0, 0, 5], "target": [0, 0, 0]}, "ambient": [0.5, 0.5, 0.5],
            "materials": {"hot": {"ka": [1, 1, 1], "kd": [1, 1, 1], "ks": [0, 0, 0]}},
            "lights": [{"type": "point", "position": [0, 0, 5], "id": [2, 2, 2]}], "objects": [{"shape": "sphere", "material": "hot"}]})",
        R"({"camera": {"eye": [0, 0, 5], "target": [0, 0, 0]}, "ambient": [1, 1, 1],
            "materials": {"hot": {"ka": [1, 1, 1], "kd": [1, 1, 1], "ks": [0, 0, 0]}},
            "lights": [{"type": "point", "position": [0, 0, 5]}], "objects": [{"shape": "sphere", "material": "hot"}]})",
        R"({"materials": {"m": {"kd": [0.5, 0.5, 0.5], "ks": [0.5, 0.5, 0.5], "shininess": 0}},
            "lights": [{"type": "point", "position": [2, 2, 5]}], "objects": [{"shape": "sphere", "material": "m"}]})",
        planeOfSize("1e8"),
        planeOfSize("1e8", "0.1", "", R"("eye": [0, 2, 0], "target": [0, 0, 0], "up": [0, 0, -1])"),
    };
    // The chapter's symbols: Ka·A, Ks·Is, N·L, (R·V)^0, f_att, f_spot.
    const std::set<std::string> symbols{"Ke", "Ka", "Kd", "Ks", "Ia", "Id", "Is", "A", "N", "L", "V", "R", "H", "D", "n", "f_att", "f_spot"};
    const std::size_t missingBefore = i18n::untranslated().size();
    std::set<std::string> sentences;
    for (const std::string& json : scenes) {
        const Scene scene = parseScene(json, "t.json", ".");
        const std::vector<SceneWarning> en = checkScene(scene);
        std::vector<SceneWarning> ko;
        {
            const i18n::LanguageScope korean(Language::Korean);
            ko = checkScene(scene);
        }
        ASSERT_FALSE(en.empty()) << json;
        ASSERT_EQ(ko.size(), en.size()) << json;
        for (std::size_t i = 0; i < ko.size(); ++i) {
            EXPECT_EQ(ko[i].kind, en[i].kind);
            EXPECT_EQ(ko[i].paths, en[i].paths);
            const std::string& m = ko[i].message;
            EXPECT_NE(m, en[i].message);
            sentences.insert(std::regex_replace(en[i].message, std::regex("[-0-9.e+]+"), "#"));
            // Quoted keys and values aside ("direction", "subdivisions"), every word of Latin
            // letters is a symbol of the chapter's.
            const std::string unquoted = std::regex_replace(m, std::regex("\"[^\"]*\""), "\"\"");
            const std::regex word("[A-Za-z_]+");
            for (std::sregex_iterator w(unquoted.begin(), unquoted.end(), word), end; w != end; ++w)
                EXPECT_TRUE(symbols.count(w->str())) << "\"" << w->str() << "\" in a Korean warning: " << m;
            EXPECT_TRUE(hasHangul(m)) << m;
        }
    }
    std::string said;
    for (const auto& x : sentences) said += x + "\n";
    EXPECT_EQ(sentences.size(), 14u) << "a scene above stopped warning as it did:\n" << said;
    const std::vector<std::string> missing = i18n::untranslated();
    EXPECT_EQ(missing.size(), missingBefore) << "a warning asked for a msgid po/ko.po lacks: " << missing.back();
}
