// OBJ meshes through tinyobjloader: polygons kept, normals from vn or eq. 10.9, MTL materials.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <shadelab/error.h>
#include <shadelab/obj.h>
#include <shadelab/scene_json.h>

using namespace shadelab;

namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
    const auto dir = std::filesystem::temp_directory_path() / "shadelab_obj_test";
    std::filesystem::create_directories(dir);
    const auto p = dir / name;
    std::ofstream(p) << text;
    return p.string();
}

}  // namespace

TEST(Obj, QuadWithNormalsAndMaterial) {
    writeTemp("q.mtl", "newmtl shiny\nKa 0.1 0.2 0.3\nKd 0.4 0.5 0.6\nKs 0.7 0.8 0.9\nNs 40\nKe 0.01 0.02 0.03\n");
    const std::string obj = writeTemp("q.obj",
        "mtllib q.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 2\nusemtl shiny\nf 1//1 2//1 3//1 4//1\n");
    const auto parts = loadObj(obj);
    ASSERT_EQ(parts.size(), 1u);
    const Mesh& m = parts[0].mesh;
    EXPECT_EQ(m.faceCount(), 1u);       // the quad stays one face
    EXPECT_EQ(m.triangleCount(), 2u);
    ASSERT_EQ(m.normals.size(), 4u);
    EXPECT_EQ(m.normals[0], Vec3(0, 0, 1));  // vn normalized
    ASSERT_TRUE(parts[0].material.has_value());
    EXPECT_EQ(parts[0].material->kd, Rgb(0.4f, 0.5f, 0.6f));
    EXPECT_EQ(parts[0].material->ke, Rgb(0.01f, 0.02f, 0.03f));
    EXPECT_EQ(parts[0].material->shininess, 40.0f);
}

TEST(Obj, NoNormalsAndSeveralMaterials) {
    writeTemp("two.mtl", "newmtl a\nKd 1 0 0\nnewmtl b\nKd 0 1 0\n");
    const std::string obj = writeTemp("two.obj",
        "mtllib two.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\n"
        "usemtl a\nf 1 2 3 4\nusemtl b\nf 2 5 3\n");
    const auto parts = loadObj(obj);
    ASSERT_EQ(parts.size(), 2u);
    EXPECT_TRUE(parts[0].mesh.normals.empty());  // left to eq. 10.9
    EXPECT_EQ(parts[1].material->kd, Rgb(0, 1, 0));
    // Through a scene: two objects, MTL materials used since the object names none.
    const std::string scene = writeTemp("s.json", R"({"objects": [{"shape": "mesh", "file": "two.obj"}]})");
    const Scene s = loadSceneFile(scene);
    ASSERT_EQ(s.objects.size(), 2u);
    EXPECT_EQ(s.objects[0].material.kd, Rgb(1, 0, 0));
    EXPECT_EQ(s.objects[0].materialName, "a");
}

TEST(Obj, Errors) {
    EXPECT_THROW(loadObj("/nonexistent/x.obj"), InputError);
    const std::string empty = writeTemp("empty.obj", "# nothing\nv 0 0 0\n");
    EXPECT_THROW(loadObj(empty), InputError);
}
