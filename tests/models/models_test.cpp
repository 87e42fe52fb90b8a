// Third-party models from Debian packages (scripts/fetch-test-models.sh; the folder is
// $SHADELAB_MODELS, and the tests skip when it is absent): each renders as a scene of its own
// and fills a fair part of the frame; the broken files among them are refused with a message.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include <shadelab/error.h>
#include <shadelab/png.h>
#include <shadelab/render.h>
#include <shadelab/model.h>
#include <shadelab/scene_check.h>
#include <shadelab/scene_json.h>

using namespace shadelab;
namespace fs = std::filesystem;

namespace {

fs::path cache() {
    const char* e = std::getenv("SHADELAB_MODELS");
    return e ? fs::path(e) : fs::path();
}

// Whether the cache is there; with SHADELAB_REQUIRE_MODELS set (CI), its absence is a failure.
bool haveCache() {
    if (!cache().empty() && fs::exists(cache())) return true;
    if (std::getenv("SHADELAB_REQUIRE_MODELS")) ADD_FAILURE() << "no model cache at '" << cache().string() << "' (SHADELAB_REQUIRE_MODELS)";
    return false;
}

struct Case {
    const char* path;  ///< under the cache, or absolute
    double minCover;   ///< the fraction of pixels the model covers, at least
};

// The fraction of pixels that differ from the background (the framing camera keeps the model
// inside the frame, so a blank or tiny image means the model or the camera is wrong).
double coverage(const Image& img, Rgb background) {
    const auto bg = [&](int c) { return static_cast<int>(std::lround(background[c] * 255.0f)); };
    std::size_t n = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const std::uint8_t* p = img.pixel(x, y);
            if (std::abs(p[0] - bg(0)) + std::abs(p[1] - bg(1)) + std::abs(p[2] - bg(2)) > 3) ++n;
        }
    return static_cast<double>(n) / (static_cast<double>(img.width) * img.height);
}

class Models : public ::testing::TestWithParam<Case> {};

}  // namespace

TEST_P(Models, RendersAsASceneAndFillsTheFrame) {
    if (!haveCache()) GTEST_SKIP() << "no model cache: run scripts/fetch-test-models.sh";
    const fs::path p = GetParam().path[0] == '/' ? fs::path(GetParam().path) : cache() / GetParam().path;
    if (!fs::exists(p)) GTEST_SKIP() << p << " not present";
    Scene scene = loadSceneFile(p.string());
    scene.image.width = 160 * scene.image.width / scene.image.height;
    scene.image.height = 160;
    if (scene.cameraFit) frameObjects(scene);
    RenderOptions o;
    const Image img = renderCpu(scene, o);
    const double c = coverage(img, scene.image.background);
    EXPECT_GE(c, GetParam().minCover) << p;
    EXPECT_LE(c, 1.0) << p;
    if (const char* out = std::getenv("SHADELAB_MODELS_OUT")) {  // to look at them
        fs::create_directories(out);
        writePngAtomic((fs::path(out) / (p.stem().string() + p.extension().string().substr(1) + ".png")).string(), img);
    }
}

INSTANTIATE_TEST_SUITE_P(
    Debian, Models,
    ::testing::Values(Case{"/usr/share/glmark2/models/bunny.obj", 0.10},
                      Case{"usr/share/kivy-examples/3Drendering/monkey.obj", 0.10},
                      Case{"usr/share/doc/castle-game-engine-doc/examples/viewport_and_scenes/shader_override/data/monkey.gltf", 0.10},
                      Case{"usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb", 0.30},
                      Case{"usr/share/assimp/models/glTF2/BoxTextured-glTF/BoxTextured.gltf", 0.10},
                      Case{"usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb", 0.10},
                      Case{"usr/share/assimp/models/glTF2/BoxTextured-glTF-Embedded/BoxTextured.gltf", 0.10},
                      Case{"usr/share/assimp/models/glTF2/ClearCoat-glTF/ClearCoatTest.gltf", 0.10},
                      Case{"usr/share/assimp/models/glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_05.gltf", 0.10},
                      Case{"usr/share/assimp/models/glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_06.gltf", 0.10},
                      Case{"usr/share/assimp/models/PLY/Wuson.ply", 0.05},
                      Case{"usr/share/assimp/models/PLY/cube_binary.ply", 0.10},
                      Case{"usr/share/assimp/models/STL/Wuson.stl", 0.05},
                      Case{"usr/share/assimp/models/STL/Spider_binary.stl", 0.05},
                      Case{"usr/share/assimp/models/STL/Spider_ascii.stl", 0.05},
                      Case{"usr/share/assimp/models/STL/sphereWithHole.stl", 0.10},
                      Case{"usr/share/assimp/models/OBJ/spider.obj", 0.05},
                      Case{"usr/share/assimp/models/OBJ/WusonOBJ.obj", 0.05}));

// assimp's own hostile glTF files: each refused with a message, none read out of bounds.
TEST(BrokenModels, AreRefusedWithAMessage) {
    if (!haveCache()) GTEST_SKIP() << "no model cache: run scripts/fetch-test-models.sh";
    const fs::path g = cache() / "usr/share/assimp/models/glTF2";
    const std::pair<const char*, const char*> cases[] = {
        {"IndexOutOfRange/IndexOutOfRange.gltf", "but there are"},
        {"IndexOutOfRange/AllIndicesOutOfRange.gltf", "but there are"},
        {"RecursiveNodes/RecursiveNodes.gltf", "appears twice"},
        {"BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", "not a finite number"},
        {"MissingBin/BoxTextured.gltf", "not found"},
        {"TestNoRootNode/NoScene.gltf", "scene: expected an index of scenes (the file has none), got 0"},
        {"TestNoRootNode/SceneWithoutNodes.gltf", "scenes/0 lists no nodes"},
        {"draco/2CylinderEngine.gltf", "extensionsRequired/0: the file requires extension KHR_draco_mesh_compression"},
        {"glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_00.gltf", "only points or lines"},
    };
    for (const auto& [file, expected] : cases) {
        if (!fs::exists(g / file)) continue;
        try {
            loadSceneFile((g / file).string());
            ADD_FAILURE() << file << ": read without an error";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << file << ": " << e.what();
        }
    }
}

// Textured models: their base-colour and map_Kd textures are read (no "not used" note), the
// parts carry texture coordinates, and the render shows the texture: BoxTextured's Cesium logo
// is sky blue above green hills on a light grey box, so both blue- and green-dominated pixels
// are there in numbers.
TEST(TexturedModels, TexturesAreReadAndShow) {
    if (!haveCache()) GTEST_SKIP() << "no model cache: run scripts/fetch-test-models.sh";
    const fs::path m = cache() / "usr/share/assimp/models";
    for (const char* file : {"glTF2/BoxTextured-glTF/BoxTextured.gltf", "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb",
                             "glTF2/BoxTextured-glTF-Embedded/BoxTextured.gltf"}) {
        if (!fs::exists(m / file)) continue;
        Scene scene = loadSceneFile((m / file).string());
        for (const std::string& n : scene.notes) EXPECT_EQ(n.find("not used"), std::string::npos) << file << ": " << n;
        ASSERT_EQ(scene.objects.size(), 1u) << file;
        ASSERT_TRUE(scene.objects[0].texture) << file;
        EXPECT_EQ(scene.objects[0].texture->width(), 211) << file;  // CesiumLogoFlat.png is 211 × 211
        EXPECT_EQ(scene.objects[0].mesh.uvs.size(), scene.objects[0].mesh.positions.size()) << file;
        scene.image.width = 200;
        scene.image.height = 150;
        if (scene.cameraFit) frameObjects(scene);
        const Image img = renderCpu(scene, RenderOptions{});
        int blue = 0, green = 0;
        for (int y = 0; y < img.height; ++y)
            for (int x = 0; x < img.width; ++x) {
                const std::uint8_t* p = img.pixel(x, y);
                blue += p[2] > p[0] + 40 && p[2] > p[1] + 20;
                green += p[1] * 25 > p[0] * 27 && p[1] * 25 > p[2] * 27;  // the hills, (143, 161, 130): G over 1.08 × R and B
            }
        EXPECT_GT(blue, 1500) << file;
        EXPECT_GT(green, 1500) << file;
    }
    const fs::path spider = m / "OBJ/spider.obj";
    if (fs::exists(spider)) {
        const Scene s = loadSceneFile(spider.string());
        int textured = 0;
        for (const Object& o : s.objects) textured += o.texture != nullptr;
        EXPECT_EQ(textured, static_cast<int>(s.objects.size()));  // every material has its map_Kd (written with '\')
        for (const std::string& n : s.notes) EXPECT_EQ(n.find("not used"), std::string::npos) << n;
    }
}

// assimp's malformed glTF set: each breach is refused with its JSON pointer, or the file is
// drawn with a warning that names the pointer and what was left out.
TEST(MalformedGltf, EachIsRefusedOrWarnedWithItsPointer) {
    if (!haveCache()) GTEST_SKIP() << "no model cache: run scripts/fetch-test-models.sh";
    const fs::path g = cache() / "usr/share/assimp/models/glTF2";
    const std::pair<const char*, const char*> refused[] = {
        {"wrongTypes/badArray.gltf", "badArray.gltf:44:27: meshes/0/primitives: expected an array, got an object"},
        {"wrongTypes/badExtension.gltf",
         "materials/0/pbrMetallicRoughness/baseColorTexture/extensions/KHR_texture_transform: expected an object, got the string"},
        {"wrongTypes/badNumber.gltf", R"(materials/0/normalTexture/scale: expected a number, got the string "not a number")"},
        {"wrongTypes/badObject.gltf", "materials/0/pbrMetallicRoughness: expected an object, got an array of 1"},
        {"wrongTypes/badString.gltf", "scenes/0/name: expected a string, got 42"},
        {"wrongTypes/badUint.gltf", "materials/0/pbrMetallicRoughness/baseColorTexture/index: expected an index of textures (0 to 0), got -1"},
        {"SchemaFailures/sceneWrongType.gltf", R"(scene: expected an index of scenes (0 to 0), got the string "hello")"},
    };
    for (const auto& [file, expected] : refused) {
        if (!fs::exists(g / file)) {
            ADD_FAILURE() << file << " is not in the model cache";
            continue;
        }
        try {
            loadSceneFile((g / file).string());
            ADD_FAILURE() << file << ": read without an error";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << file << ": " << e.what();
        }
    }
    // Two primitives of 35 vertices as triangles, and views past the buffer no drawn primitive reads.
    const Scene s = loadSceneFile((g / "IncorrectVertexArrays/Cube.gltf").string());
    std::string said;
    for (const SceneWarning& w : checkScene(s))
        if (w.kind == SceneWarning::Kind::ModelFile) said += w.message + "\n";
    EXPECT_NE(said.find("meshes/1/primitives/0: 35 vertices for mode 4 (TRIANGLES), not a multiple of 3: the last 2 are left out"),
              std::string::npos) << said;
    EXPECT_NE(said.find("meshes/5/primitives/0: 35 vertices"), std::string::npos) << said;
    EXPECT_NE(said.find("bufferViews/2: bytes 504 to 936 are past the 514 bytes of buffers/0"), std::string::npos) << said;
}

// Every model file of the cache and of the project opened as a scene of its own: the light it
// is given (when it brings none) leaves the warnings pass nothing to say about the light —
// no material clips over most of its surface, the light reaches the model. What the warnings
// pass may still say is about the file itself: its breaches (ModelFile) and an MTL's Ns 0 with
// Ks (regr01.obj), which draws as the file says.
TEST(ModelScenes, TheirDefaultLightTripsNoWarning) {
    if (!haveCache()) GTEST_SKIP() << "no model cache: run scripts/fetch-test-models.sh";
    std::vector<fs::path> files;
    for (const fs::path& root : {cache(), fs::path(SHADELAB_SOURCE_DIR) / "scenes/models"})
        for (const auto& e : fs::recursive_directory_iterator(root))
            if (e.is_regular_file() && isModelFile(e.path().string())) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    int read = 0;
    for (const fs::path& f : files) {
        Scene s;
        try {
            s = loadSceneFile(f.string());
        } catch (const InputError&) {
            continue;  // the broken files: refused (above)
        }
        ++read;
        for (const SceneWarning& w : checkScene(s))
            EXPECT_TRUE(w.kind == SceneWarning::Kind::ModelFile || w.kind == SceneWarning::Kind::ShininessZero)
                << f.lexically_relative(cache()).string() << ": " << w.message;
    }
    EXPECT_GE(read, 50);  // 56 read when this was written
}
