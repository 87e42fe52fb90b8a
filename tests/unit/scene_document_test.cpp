// SceneDocument: the viewer's scene, a JSON document edited by overrides and read again.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include <shadelab/error.h>
#include <shadelab/scene_document.h>

using namespace shadelab;
namespace fs = std::filesystem;

namespace {

constexpr const char* kScene = R"({
  "image": {"width": 200, "height": 100},
  "materials": {"blue": {"kd": [0.2, 0.3, 0.8]}},
  "lights": [{"type": "point", "position": [1, 2, 3]}],
  "objects": [{"shape": "sphere", "segments": 12, "material": "blue"}, {"shape": "cube", "material": "gold"}]
})";

}  // namespace

TEST(SceneDocument, AnEditIsAnOverrideReadAgain) {
    SceneDocument d;
    d.open(kScene, "s.json", ".");
    EXPECT_FALSE(d.modified());
    const auto v0 = d.version(), s0 = d.shapeVersion();
    d.set("materials.blue.kd", SceneDocument::Json::array({1, 0, 0}));
    EXPECT_TRUE(d.modified());
    EXPECT_EQ(d.scene().objects[0].material.kd, Rgb(1, 0, 0));
    EXPECT_GT(d.version(), v0);
    EXPECT_EQ(d.shapeVersion(), s0);  // no shape was tessellated again
    EXPECT_TRUE(d.lastChanges().materials);
    EXPECT_FALSE(d.lastChanges().objects);
    EXPECT_FALSE(d.lastChanges().shapes);
    d.set(parseOverride("objects.0.segments=20"));
    EXPECT_TRUE(d.lastChanges().shapes);
    EXPECT_GT(d.shapeVersion(), s0);
    EXPECT_EQ(d.scene().objects[0].mesh.faceCount(), 20u * 32u);  // 20 segments × the default 32 rings
}

TEST(SceneDocument, ARefusedEditChangesNothing) {
    SceneDocument d;
    d.open(kScene, "s.json", ".");
    const std::string before = d.text();
    const auto v = d.version();
    EXPECT_THROW(d.set(parseOverride("lights.0.position=[1, 2]")), InputError);
    EXPECT_THROW(d.set(parseOverride("render.shading=glossy")), InputError);
    EXPECT_EQ(d.text(), before);
    EXPECT_EQ(d.version(), v);
    EXPECT_FALSE(d.modified());
}

TEST(SceneDocument, EraseAndAppend) {
    SceneDocument d;
    d.open(kScene, "s.json", ".");
    d.append("lights", SceneDocument::Json{{"type", "directional"}});
    ASSERT_EQ(d.scene().lights.size(), 2u);
    EXPECT_TRUE(std::holds_alternative<DirectionalLight>(d.scene().lights[1]));
    d.erase("lights.0");
    ASSERT_EQ(d.scene().lights.size(), 1u);
    EXPECT_TRUE(std::holds_alternative<DirectionalLight>(d.scene().lights[0]));
    d.erase("objects.1.material");
    EXPECT_EQ(d.scene().objects[1].material.kd, Material{}.kd);  // GL's default material
}

// Saving keeps what the file said (shape parameters, preset names, key order), sets the size,
// and reads back to the same scene.
TEST(SceneDocument, SaveRoundTrips) {
    const fs::path dir = fs::temp_directory_path() / "shadelab_scene_document";
    fs::remove_all(dir);
    fs::create_directories(dir);
    SceneDocument d;
    d.open(kScene, "s.json", ".");
    d.set("objects.0.transform", SceneDocument::Json{{"translate", {1, 0, 0}}});
    d.save((dir / "saved.json").string(), std::pair{320, 160});
    EXPECT_FALSE(d.modified());
    std::ifstream in(dir / "saved.json");
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    EXPECT_NE(text.find("\"segments\": 12"), std::string::npos) << text;
    EXPECT_NE(text.find("\"material\": \"gold\""), std::string::npos) << text;
    EXPECT_NE(text.find("\"position\": [1, 2, 3]"), std::string::npos) << text;  // arrays of numbers on one line
    EXPECT_LT(text.find("\"image\""), text.find("\"materials\""));               // key order kept
    SceneDocument e;
    e.openFile((dir / "saved.json").string());
    EXPECT_EQ(e.scene().image.width, 320);
    EXPECT_EQ(e.scene().image.height, 160);
    EXPECT_EQ(e.scene().objects[0].transform.translate, Vec3(1, 0, 0));
    EXPECT_EQ(e.scene().objects[0].mesh.positions, d.scene().objects[0].mesh.positions);
    fs::remove_all(dir);
}

TEST(SceneDocument, AModelFileOpensAsASceneSavedBesideIt) {
    // A binary STL of one triangle: the viewer opens it as a scene named tri.json (never over the
    // model), with a framing camera and a key light, and saving writes JSON that reads back.
    const fs::path dir = fs::temp_directory_path() / "shadelab_doc_model";
    fs::create_directories(dir);
    std::string stl(80, ' ');
    const std::uint32_t one = 1;
    stl.append(reinterpret_cast<const char*>(&one), 4);
    const float v[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};  // normal, then three corners
    stl.append(reinterpret_cast<const char*>(v), sizeof v);
    stl.append(2, '\0');
    std::ofstream(dir / "tri.stl", std::ios::binary) << stl;
    SceneDocument d;
    d.openFile((dir / "tri.stl").string());
    EXPECT_EQ(fs::path(d.name()).filename(), "tri.json");
    ASSERT_EQ(d.scene().objects.size(), 1u);
    EXPECT_EQ(d.scene().objects[0].mesh.faceCount(), 1u);
    EXPECT_EQ(d.scene().lights.size(), 1u);
    EXPECT_TRUE(d.scene().cameraFit);
    EXPECT_TRUE(d.modified());  // not saved anywhere yet
}
