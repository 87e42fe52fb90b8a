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
    // A folder for each test: CTest runs them side by side.
    const auto dir = std::filesystem::temp_directory_path() /
                     (std::string("shadelab_obj_test_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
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

// Hostile files: an index past the vertices or normals, relative indices reaching before the
// first vertex, a face with no vertices at all, non-finite numbers — each refused with the file,
// the face or vertex, and what it has (InputError: exit 2), never read out of bounds.
TEST(Obj, OutOfRangeIndicesAndNonFiniteValuesAreRefused) {
    auto message = [](const std::string& name, const std::string& text) {
        try {
            loadObj(writeTemp(name, text));
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    const std::string noVertices = message("nov.obj", "f 1 2 3\n");
    EXPECT_NE(noVertices.find("face 1 refers to vertex 1, but the file has 0 vertices"), std::string::npos) << noVertices;
    const std::string far = message("far.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 2000000000\n");
    EXPECT_NE(far.find("face 2 refers to vertex 2000000000, but the file has 3 vertices"), std::string::npos) << far;
    const std::string justPast = message("past.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
    EXPECT_NE(justPast.find("refers to vertex 4, but the file has 3"), std::string::npos) << justPast;
    const std::string before = message("neg.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -5 1 1\n");
    EXPECT_NE(before.find("face 1 refers to vertex"), std::string::npos) << before;
    const std::string normal = message("vn.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//2\n");
    EXPECT_NE(normal.find("face 1 refers to normal 2, but the file has 1 normals"), std::string::npos) << normal;
    const std::string nan = message("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
    EXPECT_NE(nan.find("nan.obj' line 2: 'v' line: expected finite numbers within ±1e9, got 'nan'"), std::string::npos) << nan;
    const std::string inf = message("inf.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 inf\nf 1//1 2//1 3//1\n");
    EXPECT_NE(inf.find("line 4: 'vn' line: expected finite numbers within ±1e9, got 'inf'"), std::string::npos) << inf;
    const std::string huge = message("huge.obj", "v 0 0 0\nv 1e39 0 0\nv 0 1 0\nf 1 2 3\n");
    EXPECT_NE(huge.find("line 2: 'v' line: expected finite numbers within ±1e9, got '1e39'"), std::string::npos) << huge;
}

// Skin weights (`vw`) are not read: a joint too large for an int (1e13, which tinyobjloader would
// cast unchecked) does not reach it, and the lines after keep their numbers in messages.
TEST(Obj, SkinWeightsAreNotRead) {
    const std::string obj = writeTemp("w.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n  vw 0 1e13 1.0\nvw\nf 1 2 3\n");
    const auto parts = loadObj(obj);
    ASSERT_EQ(parts.size(), 1u);
    EXPECT_EQ(parts[0].mesh.triangleCount(), 1u);
    const std::string bad = writeTemp("b.obj", "v 0 0 0\nvw 0 1e13 1.0\nv 1 nan 0\n");
    try {
        loadObj(bad);
        FAIL() << "a vertex of nan was read";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();  // its own line still
    }
    // A "\r" alone ends a line for tinyobjloader (classic Mac OS), so it does here: the `vw` after
    // one is left out, and said, and the face of two corners is found on its line, the 6th.
    std::vector<std::string> notes, warnings;
    const auto mac = parseObj("v 0 0 0\rv 1 0 0\r\nv 0 1 0\r  vw 0 1e13 1.0\rf 1 2 3\rf 1 2\r", "mac.obj", ".", &notes, &warnings);
    ASSERT_EQ(mac.size(), 1u);
    EXPECT_EQ(mac[0].mesh.triangleCount(), 1u);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_EQ(warnings[0], "line 6: a face of fewer than 3 vertices has no surface and is left out (1 such face)");
    ASSERT_EQ(notes.size(), 1u);
    EXPECT_EQ(notes[0], "1 'vw' line (skin weights) is not read");
}

// Nothing left out without a word: a face of two corners is a warning; lines, a statement
// tinyobjloader passes over, a material file it cannot find, skin weights, normals on some
// corners only and a normal of length 0 are notes, each saying what is used instead.
TEST(Obj, WhatIsLeftOutIsSaid) {
    const std::string obj = writeTemp("left.obj",
                                      "mtllib none.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 0 0 1\nvn 0 0 0\nvw 0 1 1\n"
                                      "curv 0 1 1 2\nl 1 2\nf 1 2\nf 1//1 2//1 3//2\nf 2 4 3\n");
    std::vector<std::string> notes, warnings;
    const auto parts = parseObj([&] {
        std::ifstream in(obj);
        return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    }(), obj, std::filesystem::path(obj).parent_path().string(), &notes, &warnings);
    ASSERT_EQ(parts.size(), 1u);
    EXPECT_EQ(parts[0].mesh.triangleCount(), 2u);
    std::string said;
    for (const auto& n : notes) said += n + "\n";
    ASSERT_EQ(warnings.size(), 1u) << said;
    EXPECT_EQ(warnings[0], "line 11: a face of fewer than 3 vertices has no surface and is left out (1 such face)");
    for (const char* expected : {"line 9: 'curv' is not read", "1 'vw' line (skin weights) is not read",
                                 "1 'l' or 'p' element (lines, points) has no surface; left out",
                                 "3 of 6 corners have a normal ('vn'): with not every one, the file's normals are not used", "none.mtl"})
        EXPECT_NE(said.find(expected), std::string::npos) << expected << " in:\n" << said;
    // Every corner with a normal, one of them of length 0: eq. 10.9 gives them all.
    const std::string zero = writeTemp("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn 0 0 0\nf 1//1 2//1 3//2\n");
    std::vector<std::string> zeroNotes;
    const auto z = loadObj(zero, &zeroNotes);
    ASSERT_EQ(z.size(), 1u);
    EXPECT_TRUE(z[0].mesh.normals.empty());
    ASSERT_EQ(zeroNotes.size(), 1u);
    EXPECT_EQ(zeroNotes[0], "1 vertex normal ('vn') of length 0: eq. 10.9 gives the normals in place of the file's");
}
