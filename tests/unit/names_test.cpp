// One name table per enum (names.h): the parser, the CLI, the probe's JSON and its schema
// read it. These tests pin the spellings and check the schema against the tables.
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <shadelab/error.h>
#include <shadelab/names.h>
#include <shadelab/scene_json.h>

using namespace shadelab;

namespace {

// The enum's values, in order, are exactly 0 … N−1 with the names given.
template <class E>
void expectTable(const std::vector<std::string>& spelled) {
    const auto entries = names<E>();
    ASSERT_EQ(entries.size(), spelled.size());
    for (std::size_t i = 0; i < entries.size(); ++i) {
        EXPECT_EQ(static_cast<std::size_t>(entries[i].first), i);
        EXPECT_EQ(entries[i].second, spelled[i]);
        EXPECT_EQ(nameOf(entries[i].first), spelled[i]);
        EXPECT_EQ(fromName<E>(spelled[i]), entries[i].first);
    }
    EXPECT_FALSE(fromName<E>("no-such-name").has_value());
}

nlohmann::json schema() {
    std::ifstream in(std::string(SHADELAB_SOURCE_DIR) + "/docs/probe.schema.json");
    std::stringstream ss;
    ss << in.rdbuf();
    return nlohmann::json::parse(ss.str());
}

}  // namespace

TEST(Names, EveryEnumIsSpelledAsTheSceneFileSpellsIt) {
    expectTable<ShadingMode>({"flat", "gouraud", "phong"});
    expectTable<ReflectionModel>({"lambert", "phong", "blinn-phong", "cook-torrance", "oren-nayar"});
    expectTable<Distribution>({"beckmann", "ggx"});
    expectTable<Geometry>({"cook-torrance", "smith"});
    expectTable<Encoding>({"linear", "srgb"});
    expectTable<Viewer>({"local", "infinite"});
    expectTable<FlatSource>({"centroid", "provoking"});
    expectTable<NormalWeighting>({"area", "uniform", "angle"});
    expectTable<LightKind>({"point", "directional", "spot", "area"});
    expectTable<PunctualLight::Type>({"point", "directional", "spot"});
}

TEST(Names, ListsJoinTheTable) {
    EXPECT_EQ(nameList<ShadingMode>(), "flat, gouraud, phong");
    EXPECT_EQ(nameList<ShadingMode>(", ", " or "), "flat, gouraud or phong");
    EXPECT_EQ(nameStrings<Viewer>(), (std::vector<std::string>{"local", "infinite"}));
}

TEST(Names, LightKindFollowsTheVariantsOrder) {
    EXPECT_EQ(kindOf(Light{PointLight{}}), LightKind::Point);
    EXPECT_EQ(kindOf(Light{DirectionalLight{}}), LightKind::Directional);
    EXPECT_EQ(kindOf(Light{SpotLight{}}), LightKind::Spot);
    EXPECT_EQ(kindOf(Light{AreaLight{}}), LightKind::Area);
}

TEST(Names, TheProbeSchemaUsesTheTables) {
    const nlohmann::json s = schema();
    const auto enumOf = [&](const nlohmann::json& node) { return node.at("enum").get<std::vector<std::string>>(); };
    const auto& p = s.at("properties");
    EXPECT_EQ(enumOf(p.at("encoding")), nameStrings<Encoding>());
    EXPECT_EQ(enumOf(p.at("shading")), nameStrings<ShadingMode>());
    EXPECT_EQ(enumOf(p.at("reflection")), nameStrings<ReflectionModel>());
    EXPECT_EQ(enumOf(p.at("microfacet").at("properties").at("distribution")), nameStrings<Distribution>());
    EXPECT_EQ(enumOf(p.at("microfacet").at("properties").at("geometry")), nameStrings<Geometry>());
    EXPECT_EQ(enumOf(p.at("flat_source")), nameStrings<FlatSource>());
}

TEST(Names, TheParserListsTheTableInItsMessages) {
    try {
        parseScene(R"({"render": {"viewer": "near"}})", "s.json", ".");
        FAIL() << "accepted an unknown viewer";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(R"(expected one of "local", "infinite")"), std::string::npos) << e.what();
    }
    try {
        parseScene(R"({"lights": [{"type": "laser"}]})", "s.json", ".");
        FAIL() << "accepted an unknown light type";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(R"("point", "directional", "spot", "area", got "laser")"), std::string::npos)
            << e.what();
    }
}
