// Model files: PLY (ASCII and binary), STL (ASCII and binary), glTF 2.0 (.gltf + .bin, .glb);
// a model file as a scene; matrix and quaternion transforms; the camera that frames the objects.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <glm/gtc/matrix_transform.hpp>

#include <shadelab/error.h>
#include <shadelab/model.h>
#include <shadelab/scene_json.h>
#include <shadelab/shapes.h>

using namespace shadelab;
using ::testing::HasSubstr;

namespace {

// A folder for each test (CTest runs them side by side, and several write a file of one name).
std::filesystem::path dir() {
    const auto d = std::filesystem::temp_directory_path() /
                   (std::string("shadelab_model_test_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(d);
    return d;
}

std::string writeTemp(const std::string& name, const std::string& bytes) {
    const auto p = dir() / name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p.string();
}

template <class T>
void put(std::string& b, T v, bool bigEndian = false) {
    char raw[sizeof(T)];
    std::memcpy(raw, &v, sizeof(T));
    if (bigEndian) std::reverse(raw, raw + sizeof(T));
    b.append(raw, sizeof(T));
}

std::string messageOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "(no error)";
}

// A unit square in z = 0 as a quad and, beside it, a triangle: 5 vertices, 2 faces.
constexpr const char* kPlyAscii =
    "ply\nformat ascii 1.0\ncomment a quad and a triangle\nelement vertex 5\nproperty float x\nproperty float y\n"
    "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 0\n4 0 1 2 3\n3 1 4 2\n";

}  // namespace

TEST(Ply, AsciiQuadStaysOneFace) {
    const Model m = parsePly(kPlyAscii, "q.ply");
    ASSERT_EQ(m.parts.size(), 1u);
    const Mesh& mesh = m.parts[0].mesh;
    EXPECT_EQ(mesh.positions.size(), 5u);
    EXPECT_EQ(mesh.faceCount(), 2u);
    EXPECT_EQ(mesh.triangleCount(), 3u);  // 4 − 2 + 3 − 2
    EXPECT_EQ(mesh.positions[4], Vec3(2, 0, 0));
    EXPECT_TRUE(mesh.normals.empty());  // none in the file: eq. 10.9
}

// What a PLY brings that is not read is said: vertex colours, other elements, a face of two
// corners (a warning: it is left out), a normal of length 0 (eq. 10.9 gives them instead).
TEST(Ply, WhatIsLeftOutIsSaid) {
    const Model m = parsePly("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                             "property float nx\nproperty float ny\nproperty float nz\nproperty uchar red\n"
                             "element face 2\nproperty list uchar int vertex_indices\nelement edge 1\nproperty int vertex1\n"
                             "end_header\n0 0 0 0 0 1 9\n1 0 0 0 0 0 9\n0 1 0 0 0 1 9\n3 0 1 2\n2 0 1\n0\n",
                             "left.ply");
    ASSERT_EQ(m.parts.size(), 1u);
    EXPECT_TRUE(m.parts[0].mesh.normals.empty());
    ASSERT_EQ(m.warnings.size(), 1u);
    EXPECT_EQ(m.warnings[0], "1 face of fewer than 3 vertices has no surface and is left out");
    std::string said;
    for (const auto& n : m.notes) said += n + "\n";
    for (const char* expected : {"vertex properties not read: red", "element edge (1 entry) is not read",
                                 "1 vertex normal (nx, ny, nz) of length 0: eq. 10.9 gives the normals in place of the file's"})
        EXPECT_NE(said.find(expected), std::string::npos) << expected << " in:\n" << said;
}

TEST(Ply, BinaryBothEndiansEqualAscii) {
    for (const bool big : {false, true}) {
        std::string b = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                        " 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
                        "property float nx\nproperty float ny\nproperty float nz\n"
                        "element face 2\nproperty list uchar uint vertex_indices\nproperty uchar flags\nend_header\n";
        const float xyz[5][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {2, 0, 0}};
        for (const auto& v : xyz) {
            for (const float c : v) put(b, c, big);
            for (const float n : {0.0f, 0.0f, 2.0f}) put(b, n, big);  // normalized on reading
        }
        put<std::uint8_t>(b, 4);
        for (const std::uint32_t i : {0u, 1u, 2u, 3u}) put(b, i, big);
        put<std::uint8_t>(b, 7);  // a property that is skipped
        put<std::uint8_t>(b, 3);
        for (const std::uint32_t i : {1u, 4u, 2u}) put(b, i, big);
        put<std::uint8_t>(b, 7);
        const Model m = parsePly(b, "b.ply");
        const Model a = parsePly(kPlyAscii, "a.ply");
        EXPECT_EQ(m.parts[0].mesh.positions, a.parts[0].mesh.positions) << (big ? "big" : "little");
        EXPECT_EQ(m.parts[0].mesh.corners, a.parts[0].mesh.corners);
        ASSERT_EQ(m.parts[0].mesh.normals.size(), 5u);
        EXPECT_EQ(m.parts[0].mesh.normals[3], Vec3(0, 0, 1));
        // Cut short: the file ends inside a value.
        EXPECT_THAT(messageOf([&] { parsePly(b.substr(0, b.size() - 3), "cut.ply"); }), HasSubstr("ends inside"));
    }
}

TEST(Ply, HostileInputIsRefusedWithThePlace) {
    const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                             "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    EXPECT_THAT(messageOf([&] { parsePly(head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "i.ply"); }),
                HasSubstr("line 13: face 0 refers to vertex 7, but the file has 3 vertices"));
    EXPECT_THAT(messageOf([&] { parsePly(head + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n", "n.ply"); }),
                HasSubstr("line 11: a vertex property: expected a finite number, got 'nan'"));
    EXPECT_THAT(messageOf([&] { parsePly(head + "0 0 0\n1 1e10 0\n0 1 0\n3 0 1 2\n", "big.ply"); }),
                HasSubstr("within ±1e9"));
    EXPECT_THAT(messageOf([&] { parsePly(head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 -1\n", "neg.ply"); }),
                HasSubstr("refers to vertex -1"));
    // A count the file cannot hold is refused before anything is allocated.
    EXPECT_THAT(messageOf([] {
                    parsePly("ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
                             "property float y\nproperty float z\nend_header\n",
                             "huge.ply");
                }),
                HasSubstr("declares 4000000000 entries, more than the rest of the file (0 bytes) can hold"));
    EXPECT_THAT(messageOf([] { parsePly("ply\nformat ascii 1.0\nelement vertex 1\n", "h.ply"); }), HasSubstr("no 'end_header'"));
    EXPECT_THAT(messageOf([] { parsePly("PK\x03\x04", "zip.ply"); }), HasSubstr("expected a PLY file"));
    EXPECT_THAT(messageOf([] {
                    parsePly("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                             "end_header\n0 0 0\n",
                             "cloud.ply");
                }),
                HasSubstr("has no faces (a point cloud?"));
}

namespace {

// Two triangles sharing the edge (1,0,0)–(0,1,0): 4 distinct corners.
std::string binaryStl(bool truncate = false) {
    std::string b(80, ' ');
    put<std::uint32_t>(b, 2);
    const float tris[2][3][3] = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{1, 0, 0}, {1, 1, 0}, {0, 1, 0}}};
    for (const auto& t : tris) {
        for (int i = 0; i < 3; ++i) put(b, 0.0f);  // facet normal: not used
        for (const auto& v : t)
            for (const float c : v) put(b, c);
        put<std::uint16_t>(b, 0);
    }
    return truncate ? b.substr(0, b.size() - 1) : b;
}

}  // namespace

TEST(Stl, BinaryAndAsciiWeldSharedCorners) {
    const Model bin = parseStl(binaryStl(), "b.stl");
    const Model asc = parseStl(
        "solid two\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n  endloop\n endfacet\n"
        " facet normal 0 0 0\n  outer loop\n   vertex 1 0 0\n   vertex 1 1 0\n   vertex 0 1 0\n  endloop\n endfacet\nendsolid two\n",
        "a.stl");
    for (const Model* m : {&bin, &asc}) {
        const Mesh& mesh = m->parts[0].mesh;
        EXPECT_EQ(mesh.faceCount(), 2u);
        EXPECT_EQ(mesh.positions.size(), 4u);  // 6 corners, 2 shared
        EXPECT_EQ(mesh.corners, (std::vector<std::uint32_t>{0, 1, 2, 1, 3, 2}));
    }
    // A binary file whose header starts with "solid" is still binary (its size says so).
    std::string solidHeader = binaryStl();
    solidHeader.replace(0, 5, "solid");
    EXPECT_EQ(parseStl(solidHeader, "s.stl").parts[0].mesh.faceCount(), 2u);
}

TEST(Stl, HostileInputIsRefusedWithThePlace) {
    EXPECT_THAT(messageOf([] { parseStl(binaryStl(true), "cut.stl"); }), HasSubstr("not an STL file"));
    EXPECT_THAT(messageOf([] { parseStl("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 inf\n", "inf.stl"); }),
                HasSubstr("line 4: vertex: expected a finite number within ±1e9, got 'inf'"));
    EXPECT_THAT(messageOf([] { parseStl("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\n", "two.stl"); }),
                HasSubstr("a facet of 2 vertices"));
    EXPECT_THAT(messageOf([] { parseStl("solid x\nfacet normal 0 0 1\n", "end.stl"); }), HasSubstr("expected 'outer loop'"));
    std::string nanStl = binaryStl();
    const float nan = std::nanf("");
    std::memcpy(nanStl.data() + 84 + 12, &nan, 4);
    EXPECT_THAT(messageOf([&] { parseStl(nanStl, "nan.stl"); }), HasSubstr("triangle 0"));
}

namespace {

// A glTF of one triangle (0,0,0) (1,0,0) (0,1,0) under two nodes: the parent scales by 2, the
// child translates by (0, 0, −1) — so the world positions are (0,0,−2) (2,0,−2) (0,2,−2). A
// spot light on a node at (0, 0, 3) looking down −z, a camera at (0, 0, 5), a PBR material.
std::string triangleBuffer() {
    std::string b;
    for (const float c : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put(b, c);
    for (const std::uint16_t i : {0, 1, 2}) put(b, i);
    b.append(2, '\0');  // padding to 4 bytes
    return b;
}

std::string gltfJson(const std::string& bufferUri, const std::string& indicesAccessor = R"("count": 3, "byteOffset": 0)",
                     const std::string& children = "[1]") {
    return R"({
  "asset": {"version": "2.0"},
  "extensionsUsed": ["KHR_lights_punctual"],
  "extensions": {"KHR_lights_punctual": {"lights": [
    {"type": "spot", "color": [1, 0.5, 0.25], "intensity": 2, "spot": {"innerConeAngle": 0, "outerConeAngle": 0.7853981634}}]}},
  "scene": 0,
  "scenes": [{"nodes": [0, 2, 3]}],
  "nodes": [
    {"scale": [2, 2, 2], "children": )" + children + R"(},
    {"translation": [0, 0, -0.5], "mesh": 0},
    {"translation": [0, 0, 3], "extensions": {"KHR_lights_punctual": {"light": 0}}},
    {"translation": [0, 0, 5], "camera": 0}],
  "cameras": [{"type": "perspective", "perspective": {"yfov": 0.5, "znear": 0.5, "zfar": 50, "aspectRatio": 2}}],
  "materials": [{"name": "half metal", "pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.25, 1, 1], "metallicFactor": 0.5,
                 "roughnessFactor": 0.3}, "emissiveFactor": [0.1, 0, 0]}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]}],
  "buffers": [{"byteLength": 44)" + (bufferUri.empty() ? std::string() : R"(, "uri": ")" + bufferUri + "\"") + R"(}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 8}],
  "accessors": [
    {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
    {"bufferView": 1, "componentType": 5123, "type": "SCALAR", )" + indicesAccessor + R"(}]
})";
}

std::string glb(const std::string& json, const std::string& bin) {
    std::string j = json;
    while (j.size() % 4) j += ' ';
    std::string out = "glTF";
    put<std::uint32_t>(out, 2);
    put<std::uint32_t>(out, static_cast<std::uint32_t>(12 + 8 + j.size() + 8 + bin.size()));
    put<std::uint32_t>(out, static_cast<std::uint32_t>(j.size()));
    out += "JSON";
    out += j;
    put<std::uint32_t>(out, static_cast<std::uint32_t>(bin.size()));
    out.append("BIN\0", 4);
    out += bin;
    return out;
}

void expectTriangleModel(const Model& m) {
    ASSERT_EQ(m.parts.size(), 1u);
    const Mesh& mesh = m.parts[0].mesh;
    ASSERT_EQ(mesh.positions.size(), 3u);
    // world = S(2) · T(0, 0, −0.5): (x, y, z) → (2x, 2y, 2(z − 0.5))
    EXPECT_EQ(mesh.positions[0], Vec3(0, 0, -1));
    EXPECT_EQ(mesh.positions[1], Vec3(2, 0, -1));
    EXPECT_EQ(mesh.positions[2], Vec3(0, 2, -1));
    ASSERT_TRUE(m.parts[0].material);
    const Material& mat = *m.parts[0].material;
    // Kd = base·(1 − metallic) = (0.25, 0.125, 0.5); F0 = 0.04·0.5 + base·0.5 = (0.27, 0.145, 0.52)
    EXPECT_FLOAT_EQ(mat.kd.r, 0.25f);
    EXPECT_FLOAT_EQ(mat.kd.b, 0.5f);
    EXPECT_FLOAT_EQ(mat.ks.r, 0.27f);
    EXPECT_FLOAT_EQ(mat.ks.g, 0.145f);
    EXPECT_FLOAT_EQ(mat.ke.r, 0.1f);
    EXPECT_FLOAT_EQ(mat.roughness, 0.3f);
    EXPECT_EQ(m.parts[0].reflection, ReflectionModel::CookTorrance);
    ASSERT_EQ(m.lights.size(), 1u);
    const auto* spot = std::get_if<SpotLight>(&m.lights[0]);
    ASSERT_NE(spot, nullptr);
    EXPECT_EQ(spot->position, Vec3(0, 0, 3));
    EXPECT_EQ(spot->direction, Vec3(0, 0, -1));
    EXPECT_NEAR(spot->cutoff, 45.0f, 1e-4f);
    // (cos α)^e = ½ at cos α = (cos 0 + cos 45°)/2 = 0.853553: e = ln ½ / ln 0.853553 = 4.37733
    EXPECT_NEAR(spot->exponent, 4.37733f, 1e-4f);
    EXPECT_EQ(spot->color.id, Rgb(2, 1, 0.5f));  // colour × intensity
    EXPECT_EQ(spot->attenuation.c, 1.0f);        // 1/d², as glTF's punctual lights
    ASSERT_EQ(m.cameras.size(), 1u);
    EXPECT_EQ(m.cameras[0].camera.eye, Vec3(0, 0, 5));
    EXPECT_EQ(m.cameras[0].camera.target, Vec3(0, 0, 4));
    EXPECT_NEAR(m.cameras[0].camera.fovY, 28.64789f, 1e-4f);  // 0.5 rad
    EXPECT_EQ(m.cameras[0].aspect, 2.0f);
}

}  // namespace

TEST(Gltf, ExternalBufferAndGlbGiveTheSameModel) {
    writeTemp("tri.bin", triangleBuffer());
    expectTriangleModel(loadGltf(writeTemp("tri.gltf", gltfJson("tri.bin"))));
    expectTriangleModel(loadGltf(writeTemp("tri.glb", glb(gltfJson(""), triangleBuffer()))));
}

TEST(Gltf, ADoubleSidedMaterialIsNoted) {
    writeTemp("tri.bin", triangleBuffer());
    EXPECT_TRUE(loadGltf(writeTemp("one.gltf", gltfJson("tri.bin"))).notes.empty());
    std::string json = gltfJson("tri.bin");
    const std::string name = "\"name\": \"half metal\"";
    json.replace(json.find(name), name.size(), name + ", \"doubleSided\": true");
    const Model m = loadGltf(writeTemp("two.gltf", json));
    ASSERT_EQ(m.notes.size(), 1u);
    EXPECT_THAT(m.notes[0], HasSubstr("materials/0 is double-sided"));
    EXPECT_THAT(m.notes[0], HasSubstr("render.two_sided"));
}

TEST(Gltf, HostileInputIsRefused) {
    writeTemp("tri.bin", triangleBuffer());
    // An index past the vertices, an accessor past its view, a node that is its own ancestor,
    // a buffer that is a device.
    EXPECT_THAT(messageOf([] {
                    writeTemp("big.bin", [] {
                        std::string b = triangleBuffer();
                        const std::uint16_t nine = 9;
                        std::memcpy(b.data() + 40, &nine, 2);
                        return b;
                    }());
                    loadGltf(writeTemp("idx.gltf", gltfJson("big.bin")));
                }),
                HasSubstr("indices: element 2 is 9, but there are 3 vertices"));
    EXPECT_THAT(messageOf([] { loadGltf(writeTemp("acc.gltf", gltfJson("tri.bin", R"("count": 30, "byteOffset": 0)"))); }),
                HasSubstr("accessors/1: 30 elements of 2 bytes, 2 apart from byte 0, end at byte 60: past the 8 bytes of bufferViews/1"));
    EXPECT_THAT(messageOf([] { loadGltf(writeTemp("cyc.gltf", gltfJson("tri.bin", R"("count": 3, "byteOffset": 0)", "[0]"))); }),
                HasSubstr("appears twice"));
    std::filesystem::remove(dir() / "zero.bin");
    std::filesystem::create_symlink("/dev/zero", dir() / "zero.bin");
    EXPECT_THAT(messageOf([] { loadGltf(writeTemp("dev.gltf", gltfJson("zero.bin"))); }), HasSubstr("not a regular file"));
    EXPECT_THAT(messageOf([] { loadGltf(writeTemp("junk.gltf", "{\"asset\": ")); }), HasSubstr("junk.gltf:1:11: invalid JSON"));
}

// glTF's rules, one class at a time (docs/models.md's table), each on the test triangle with
// one thing changed: a breach of the structure is refused with its JSON pointer (and its line
// and column in a .gltf), a value that can be repaired is a warning that says what is used, and
// valid content shadelab does not draw is a note.
TEST(GltfValidation, EachClassIsRefusedWarnedOrNotedByItsPointer) {
    writeTemp("tri.bin", triangleBuffer());
    enum class Is { Refused, Warned, Noted };
    struct Case {
        const char* what;  // the text of gltfJson to change
        const char* into;
        Is is;
        const char* message;
    };
    const Case cases[] = {
        // The wrong JSON type.
        {R"("metallicFactor": 0.5)", R"("metallicFactor": "0.5")", Is::Refused,
         R"(materials/0/pbrMetallicRoughness/metallicFactor: expected a number, got the string "0.5")"},
        {R"("pbrMetallicRoughness": {)", R"("normalTexture": {"index": 0, "scale": "x"}, "pbrMetallicRoughness": {)", Is::Refused,
         R"(materials/0/normalTexture/scale: expected a number, got the string "x")"},
        {R"("primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}])",
         R"("primitives": {"attributes": {"POSITION": 0}, "indices": 1, "material": 0})", Is::Refused,
         "meshes/0/primitives: expected an array, got an object"},
        {R"("name": "half metal")", R"("name": 7)", Is::Refused, "materials/0/name: expected a string, got 7"},
        {R"("extensions": {"KHR_lights_punctual": {"light": 0}})", R"("extensions": {"KHR_lights_punctual": 0})", Is::Refused,
         "nodes/2/extensions/KHR_lights_punctual: expected an object, got 0"},
        // A required property missing.
        {R"({"bufferView": 0, "componentType": 5126,)", R"({"bufferView": 0,)", Is::Refused,
         "accessors/0: the required property 'componentType' is missing"},
        {R"("asset": {"version": "2.0"},)", "", Is::Refused, "the required property 'asset' is missing"},
        // An index out of range, a negative one, an enum not in the list.
        {R"("indices": 1, "material": 0)", R"("indices": 1, "material": 3)", Is::Refused,
         "meshes/0/primitives/0/material: expected an index of materials (0 to 0), got 3"},
        {R"("children": [1])", R"("children": [-1])", Is::Refused, "nodes/0/children/0: expected an index of nodes (0 to 3), got -1"},
        {R"("indices": 1, "material": 0)", R"("indices": 1, "material": 0, "mode": 9)", Is::Refused,
         "meshes/0/primitives/0/mode: expected one of 0, 1, 2, 3, 4, 5, 6, got 9"},
        {R"({"type": "spot",)", R"({"type": "area",)", Is::Refused,
         R"(extensions/KHR_lights_punctual/lights/0/type: expected one of directional, point, spot, got the string "area")"},
        // Bytes outside their container: an accessor past its view (refused), a view past its
        // buffer (a warning, then refused by the primitive that reads it).
        {R"("count": 3, "type": "VEC3")", R"("count": 4, "type": "VEC3")", Is::Refused,
         "accessors/0: 4 elements of 12 bytes, 12 apart from byte 0, end at byte 48: past the 36 bytes of bufferViews/0"},
        {R"("byteOffset": 36, "byteLength": 8})", R"("byteOffset": 36, "byteLength": 12})", Is::Refused,
         "bufferView 1 reaches past the end of its buffer"},
        {R"("componentType": 5126, "count": 3)", R"("componentType": 5126, "normalized": true, "count": 3)", Is::Refused,
         "accessors/0/normalized: componentType 5126 cannot be normalized"},
        // Counts that do not fit the mode: the vertices left over are left out (the padding
        // after the 3 indices is a fourth, 0).
        {R"("count": 3, "byteOffset": 0)", R"("count": 4, "byteOffset": 0)", Is::Warned,
         "meshes/0/primitives/0: 4 vertices for mode 4 (TRIANGLES), not a multiple of 3: the last 1 is left out"},
        // Values outside their range, a rotation that is no unit quaternion, matrix and TRS.
        {R"("metallicFactor": 0.5)", R"("metallicFactor": 1.5)", Is::Warned,
         "materials/0/pbrMetallicRoughness/metallicFactor: 1.5 is outside [0, 1]: 1 is used"},
        {R"("emissiveFactor": [0.1, 0, 0])", R"("emissiveFactor": [2, 0, 0])", Is::Warned, "materials/0/emissiveFactor/0: 2 is outside [0, 1]: 1 is used"},
        {R"({"translation": [0, 0, -0.5], "mesh": 0})", R"({"translation": [0, 0, -0.5], "rotation": [0, 0, 0, 2], "mesh": 0})", Is::Warned,
         "nodes/1/rotation: not a unit quaternion (its length is 2): it is normalised"},
        {R"({"translation": [0, 0, -0.5], "mesh": 0})",
         R"({"translation": [0, 0, -0.5], "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, -0.5, 1], "mesh": 0})", Is::Warned,
         "nodes/1/translation: the node has a matrix too, which is used"},
        {R"("yfov": 0.5)", R"("yfov": -0.5)", Is::Warned, "cameras/0/perspective/yfov: -0.5 is not an angle in (0, π): 45° is used"},
        // Valid glTF that is not drawn.
        {R"("pbrMetallicRoughness": {)", R"("normalTexture": {"index": 0}, "pbrMetallicRoughness": {)", Is::Refused,
         "materials/0/normalTexture/index: expected an index of textures (the file has none), got 0"},
        {R"("scene": 0,)", R"("scene": 0, "animations": [{"channels": [], "samplers": []}],)", Is::Noted,
         "animations: not played: the model is drawn as its nodes stand"},
        {R"("scene": 0,)", R"("scene": 0, "colour": 1,)", Is::Noted, "colour: not a property of glTF 2.0; not read"},
        {R"("name": "half metal")", R"("name": "half metal", "alphaMode": "BLEND")", Is::Noted,
         "materials/0/alphaMode: alpha is not drawn: the surface is opaque"},
    };
    for (const Case& c : cases) {
        std::string json = gltfJson("tri.bin");
        const std::size_t at = json.find(c.what);
        ASSERT_NE(at, std::string::npos) << c.what;
        json.replace(at, std::strlen(c.what), c.into);
        const std::string file = writeTemp("case.gltf", json);
        if (c.is == Is::Refused) {
            EXPECT_THAT(messageOf([&] { loadGltf(file); }), HasSubstr(c.message)) << c.into;
            continue;
        }
        const Model m = loadGltf(file);
        const std::vector<std::string>& said = c.is == Is::Warned ? m.warnings : m.notes;
        std::string all;
        for (const std::string& s : said) all += s + "\n";
        EXPECT_THAT(all, HasSubstr(c.message)) << c.into;
        if (c.is == Is::Noted) {
            EXPECT_TRUE(m.warnings.empty()) << c.into;
        }
    }

    // Where: the line and column of the value in a .gltf; the pointer alone in a .glb.
    std::string json = gltfJson("tri.bin");
    json.replace(json.find(R"("metallicFactor": 0.5)"), 21, R"("metallicFactor": "0.5")");
    EXPECT_THAT(messageOf([&] { loadGltf(writeTemp("line.gltf", json)); }), HasSubstr("line.gltf:14:121: materials/0/"));
    std::string glbJson = gltfJson("");
    glbJson.replace(glbJson.find(R"("metallicFactor": 0.5)"), 21, R"("metallicFactor": "0.5")");
    EXPECT_THAT(messageOf([&] { loadGltf(writeTemp("bad.glb", glb(glbJson, triangleBuffer()))); }),
                HasSubstr("bad.glb: materials/0/pbrMetallicRoughness/metallicFactor: expected a number"));

    // A repaired value is what the warning says: metallic 1.5 is used as 1, so Ks is the base colour.
    std::string metal = gltfJson("tri.bin");
    metal.replace(metal.find(R"("metallicFactor": 0.5)"), 21, R"("metallicFactor": 1.5)");
    const Model m = loadGltf(writeTemp("metal.gltf", metal));
    ASSERT_EQ(m.parts.size(), 1u);
    EXPECT_EQ(m.parts[0].material->ks, Rgb(0.5f, 0.25f, 1.0f));
    EXPECT_EQ(m.parts[0].material->kd, Rgb(0.0f));
}

// A model file's warnings reach the scene: checkScene names them at the object that reads the
// file, and again when the scene is read a second time from the same cache.
TEST(GltfValidation, AModelsWarningsAreTheScenes) {
    writeTemp("tri.bin", triangleBuffer());
    std::string json = gltfJson("tri.bin");
    json.replace(json.find(R"("metallicFactor": 0.5)"), 21, R"("metallicFactor": 1.5)");
    writeTemp("warn.gltf", json);
    const std::string scene = writeTemp("uses.json", R"({"objects": [{"shape": "sphere"}, {"shape": "mesh", "file": "warn.gltf"}]})");
    const Scene s = loadSceneFile(scene);
    ASSERT_EQ(s.modelWarnings.size(), 1u);
    EXPECT_EQ(s.modelWarnings[0].path, "objects.1.file");
    EXPECT_THAT(s.modelWarnings[0].message, HasSubstr("metallicFactor: 1.5 is outside [0, 1]"));
    ShapeCache cache;
    for (int read = 0; read < 2; ++read) {
        std::ifstream in(scene);
        const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        const Scene t = parseScene(text, scene, dir().string(), {}, &cache);
        EXPECT_EQ(t.modelWarnings.size(), 1u) << "read " << read;  // the second from the cache
    }
    EXPECT_GT(cache.hits, 0u);
}

TEST(ModelScene, AModelFileRendersAsAScene) {
    writeTemp("tri.bin", triangleBuffer());
    const std::string gltf = writeTemp("tri.gltf", gltfJson("tri.bin"));
    const Scene s = loadSceneFile(gltf);
    ASSERT_EQ(s.objects.size(), 1u);
    EXPECT_EQ(s.objects[0].reflection, ReflectionModel::CookTorrance);
    EXPECT_EQ(s.camera.eye, Vec3(0, 0, 5));  // the file's camera
    EXPECT_EQ(s.image.width, 960);           // 480 × its aspect 2
    ASSERT_EQ(s.lights.size(), 1u);
    EXPECT_TRUE(std::holds_alternative<SpotLight>(s.lights[0]));

    // No camera and no lights: a framing camera and a key light, both said.
    const std::string stl = writeTemp("two.stl", binaryStl());
    const Scene t = loadSceneFile(stl, std::vector<SceneOverride>{{"image.width", "300"}});
    EXPECT_EQ(t.image.width, 300);  // --set works on a model too
    EXPECT_TRUE(t.cameraFit);
    ASSERT_EQ(t.lights.size(), 1u);
    EXPECT_TRUE(std::holds_alternative<DirectionalLight>(t.lights[0]));
    ASSERT_GE(t.notes.size(), 2u);
    EXPECT_THAT(t.notes[0] + t.notes[1], HasSubstr("no camera in the file"));

    // As an object of a scene file, with a transform.
    const std::string scene = writeTemp("s.json", R"({"objects": [{"shape": "mesh", "file": "two.stl",
        "transform": {"quaternion": [0, 0, 0, 1], "translate": [0, 0, 1]}}, {"shape": "mesh", "file": "tri.gltf"}]})");
    const Scene u = loadSceneFile(scene);
    ASSERT_EQ(u.objects.size(), 2u);
    EXPECT_FALSE(u.objects[0].reflection);  // an STL brings no material: the scene's model
    EXPECT_EQ(u.objects[1].reflection, ReflectionModel::CookTorrance);
    EXPECT_THAT(messageOf([] { loadSceneFile(writeTemp("bad.json", R"({"objects": [{"shape": "mesh", "file": "none.ply"}]})")); }),
                HasSubstr("objects.0.file: cannot open mesh file"));
}

TEST(Transform, QuaternionAndMatrixAgreeWithEulerAngles) {
    Transform euler;
    euler.rotate = {0, 90, 0};
    euler.translate = {1, 2, 3};
    Transform quat = euler;
    quat.quaternion = Vec4(0, std::sin(glm::radians(45.0f)), 0, std::cos(glm::radians(45.0f)));  // 90° about y
    quat.rotate = {};
    const Mat4 a = modelMatrix(euler), b = modelMatrix(quat);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) EXPECT_NEAR(a[c][r], b[c][r], 1e-6f) << c << "," << r;
    Transform m;
    m.matrix = a;
    EXPECT_EQ(modelMatrix(m), a);

    // In a scene file: 16 numbers column after column; the last row must be 0 0 0 1.
    const std::string ok = writeTemp("m.json", R"({"objects": [{"shape": "cube", "transform": {"matrix":
        [1, 0, 0, 0,  0, 1, 0, 0,  0, 0, 1, 0,  5, 6, 7, 1]}}]})");
    EXPECT_EQ(Vec3(modelMatrix(loadSceneFile(ok).objects[0].transform)[3]), Vec3(5, 6, 7));
    EXPECT_THAT(messageOf([] {
                    loadSceneFile(writeTemp("p.json", R"({"objects": [{"shape": "cube", "transform": {"matrix":
        [1, 0, 0, 1,  0, 1, 0, 0,  0, 0, 1, 0,  5, 6, 7, 1]}}]})"));
                }),
                HasSubstr("objects.0.transform.matrix: expected an affine matrix"));
    EXPECT_THAT(messageOf([] {
                    loadSceneFile(writeTemp("q.json", R"({"objects": [{"shape": "cube", "transform": {"rotate": [0, 1, 0],
        "quaternion": [0, 0, 0, 1]}}]})"));
                }),
                HasSubstr("\"quaternion\" replaces \"rotate\""));
}

TEST(CameraFit, TheBoundingSphereFillsTheNarrowerFieldOfView) {
    // A cube of size 2 at (5, 0, 0): its bounding sphere has centre (5, 0, 0) and radius √3.
    // fov_y 90° on a square image: distance = 1.05·√3 / sin 45° = 2.571964; the view direction
    // (−z) is kept.
    const std::string path = writeTemp("fit.json", R"({"image": {"width": 100, "height": 100},
        "camera": {"fit": true, "fov_y": 90}, "objects": [{"shape": "cube", "size": 2, "transform": {"translate": [5, 0, 0]}}]})");
    const Scene s = loadSceneFile(path);
    EXPECT_NEAR(s.camera.target.x, 5.0f, 1e-6f);
    EXPECT_NEAR(s.camera.eye.x, 5.0f, 1e-6f);
    EXPECT_NEAR(s.camera.eye.z, 2.571964f, 1e-5f);
    EXPECT_NEAR(s.camera.nearPlane, 2.571964f - 1.05f * std::sqrt(3.0f), 1e-5f);
    EXPECT_NEAR(s.camera.farPlane, 2.571964f + 1.05f * std::sqrt(3.0f), 1e-5f);
}

TEST(ModelFiles, MissingFoldersDevicesAndSymlinkLoopsAreClearErrors) {
    const auto loop = dir() / "loop.ply";
    std::filesystem::remove(loop);
    std::filesystem::create_symlink(loop.filename(), loop);  // a link to itself
    EXPECT_THAT(messageOf([&] { loadModel(loop.string()); }), HasSubstr("symbolic links"));
    EXPECT_THAT(messageOf([] { loadModel("/dev/zero.stl"); }), HasSubstr("no such file"));
    EXPECT_THAT(messageOf([] { loadModel(dir().string() + "/"); }), HasSubstr("unknown model format"));
    std::filesystem::create_directories(dir() / "folder.obj");
    EXPECT_THAT(messageOf([] { loadModel((dir() / "folder.obj").string()); }), HasSubstr("is a directory"));
    const auto dev = dir() / "zero.stl";
    std::filesystem::remove(dev);
    std::filesystem::create_symlink("/dev/zero", dev);
    EXPECT_THAT(messageOf([&] { loadModel(dev.string()); }), HasSubstr("not a regular file"));
    // In a scene: relative to the scene file's folder, `..` allowed.
    std::filesystem::create_directories(dir() / "sub");
    writeTemp("up.stl", binaryStl());
    const std::string scene = writeTemp("sub/s.json", R"({"objects": [{"shape": "mesh", "file": "../up.stl"}]})");
    EXPECT_EQ(loadSceneFile(scene).objects.size(), 1u);
}
