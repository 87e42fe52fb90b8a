// Textures: decoding, the mip chain, GL's filtered lookup, and the loaders' texture
// coordinates — each against values worked out by hand here.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <shadelab/error.h>
#include <shadelab/image.h>
#include <shadelab/model.h>
#include <shadelab/png.h>
#include <shadelab/scene_json.h>
#include <shadelab/texture.h>

using namespace shadelab;
using ::testing::HasSubstr;

namespace {

// A texture from linear bytes (no sRGB decoding): value = byte / 255.
std::shared_ptr<Texture> linear(int w, int h, std::vector<std::uint8_t> grey) {
    return makeTexture("t", w, h, 1, grey.data(), false);
}

std::filesystem::path tempDir(const char* name) {
    const auto dir = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

void writeText(const std::filesystem::path& p, const std::string& text) {
    std::ofstream(p) << text;
}

// A 2 × 2 PNG: top row red, green; bottom row blue, white.
void writeTestPng(const std::filesystem::path& p) {
    Image img;
    img.width = img.height = 2;
    img.rgb = {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255};
    writePngAtomic(p.string(), img);
}

}  // namespace

TEST(Texture, SrgbBytesAreDecodedExactly) {
    const std::uint8_t px[3] = {0, 128, 255};
    const auto t = makeTexture("t", 1, 1, 3, px, true);
    EXPECT_FLOAT_EQ(t->levels[0].rgb[0], 0.0f);
    // 128/255 = 0.501961 > 0.04045: ((0.501961 + 0.055)/1.055)^2.4 = 0.5283990^2.4 = 0.2158605
    EXPECT_NEAR(t->levels[0].rgb[1], 0.2158605f, 1e-6f);
    EXPECT_FLOAT_EQ(t->levels[0].rgb[2], 1.0f);
    // Linear bytes: 128/255.
    const auto l = makeTexture("t", 1, 1, 3, px, false);
    EXPECT_FLOAT_EQ(l->levels[0].rgb[1], 128.0f / 255.0f);
}

TEST(Texture, RowZeroIsTheImagesBottomRow) {
    // Image rows top to bottom: 10, 20. Stored: row 0 = 20 (t = 0 at the bottom), row 1 = 10.
    const auto t = linear(1, 2, {10, 20});
    EXPECT_FLOAT_EQ(t->levels[0].texel(0, 0).r, 20.0f / 255.0f);
    EXPECT_FLOAT_EQ(t->levels[0].texel(0, 1).r, 10.0f / 255.0f);
}

TEST(Texture, MipChainAveragesTwoByTwo) {
    // 4 × 2, rows top to bottom: 0 40 80 120 / 160 200 240 255.
    const auto t = linear(4, 2, {0, 40, 80, 120, 160, 200, 240, 255});
    ASSERT_EQ(t->levels.size(), 3u);  // 4×2, 2×1, 1×1
    EXPECT_EQ(t->levels[1].width, 2);
    EXPECT_EQ(t->levels[1].height, 1);
    // Level 1 texel 0: (0 + 40 + 160 + 200)/4 = 100; texel 1: (80 + 120 + 240 + 255)/4 = 173.75.
    EXPECT_NEAR(t->levels[1].texel(0, 0).r, 100.0f / 255.0f, 1e-6f);
    EXPECT_NEAR(t->levels[1].texel(1, 0).r, 173.75f / 255.0f, 1e-6f);
    // Level 2: (100 + 173.75)/2 = 136.875 (the odd height repeats the row).
    EXPECT_NEAR(t->levels[2].texel(0, 0).r, 136.875f / 255.0f, 1e-6f);
}

TEST(Texture, BilinearAndWrapModesAsGl) {
    // 2 × 1: texel 0 = 0, texel 1 = 1 (bytes 0, 255).
    auto t = linear(2, 1, {0, 255});
    // s = 0.25: x = 0.25·2 − ½ = 0 → texel 0 exactly; s = 0.5: x = ½ → (0 + 1)/2.
    EXPECT_FLOAT_EQ(sampleTexture(*t, 0.25f, 0.5f, 0.0f).r, 0.0f);
    EXPECT_FLOAT_EQ(sampleTexture(*t, 0.5f, 0.5f, 0.0f).r, 0.5f);
    // s = 0.625: x = 0.75 → 0.25·0 + 0.75·1.
    EXPECT_FLOAT_EQ(sampleTexture(*t, 0.625f, 0.5f, 0.0f).r, 0.75f);
    // s = 0 with REPEAT: x = −½ → texels −1 (= 1) and 0, half each.
    EXPECT_FLOAT_EQ(sampleTexture(*t, 0.0f, 0.5f, 0.0f).r, 0.5f);
    // The same s one period on: 1.0 and 3.0.
    EXPECT_FLOAT_EQ(sampleTexture(*t, 1.0f, 0.5f, 0.0f).r, 0.5f);
    EXPECT_FLOAT_EQ(sampleTexture(*t, 3.0f, 0.5f, 0.0f).r, 0.5f);
    // CLAMP_TO_EDGE: x = −½ reads texel 0 twice.
    t->wrapS = Wrap::ClampToEdge;
    EXPECT_FLOAT_EQ(sampleTexture(*t, 0.0f, 0.5f, 0.0f).r, 0.0f);
    EXPECT_FLOAT_EQ(sampleTexture(*t, 7.0f, 0.5f, 0.0f).r, 1.0f);
    // MIRRORED_REPEAT: s = 1.25 is s = 0.75 (x = 1: texel 1); s = −0.25 is 0.25 (texel 0).
    t->wrapS = Wrap::MirroredRepeat;
    EXPECT_FLOAT_EQ(sampleTexture(*t, 1.25f, 0.5f, 0.0f).r, 1.0f);
    EXPECT_FLOAT_EQ(sampleTexture(*t, -0.25f, 0.5f, 0.0f).r, 0.0f);
}

TEST(Texture, LevelFromTheScaleFactor) {
    // 4 × 4, every texel 0 except the top-right one (255): level 0 mean 255/16, level 1 has one
    // texel of 255/4, level 2 the mean 255/16.
    std::vector<std::uint8_t> g(16, 0);
    g[3] = 255;
    const auto t = linear(4, 4, g);
    ASSERT_EQ(t->levels.size(), 3u);
    TextureSample s;
    // ρ = 1 → λ = 0: magnification, level 0. At the centre (s, t) = (0.5, 0.5): the four middle
    // texels, all 0.
    EXPECT_FLOAT_EQ(sampleTexture(*t, 0.5f, 0.5f, 1.0f, &s).r, 0.0f);
    EXPECT_EQ(s.level, 0);
    // ρ = 2 → λ = 1: level 1 alone (mix 0); its centre is the mean of its 2 × 2 texels:
    // (0 + 0 + 0 + 63.75)/4 = 15.9375.
    EXPECT_NEAR(sampleTexture(*t, 0.5f, 0.5f, 2.0f, &s).r, 15.9375f / 255.0f, 1e-6f);
    EXPECT_EQ(s.level, 1);
    EXPECT_EQ(s.level2, 2);
    EXPECT_FLOAT_EQ(s.mix, 0.0f);
    // ρ = 2^1.5 → λ = 1.5: half level 1 (15.9375) and half level 2 (15.9375): the same value,
    // read from two levels.
    sampleTexture(*t, 0.5f, 0.5f, std::exp2(1.5f), &s);
    EXPECT_EQ(s.level, 1);
    EXPECT_NEAR(s.mix, 0.5f, 1e-6f);
    // ρ far past the chain: the last level alone.
    sampleTexture(*t, 0.5f, 0.5f, 1e6f, &s);
    EXPECT_EQ(s.level, 2);
    EXPECT_EQ(s.level2, 2);
    // The scale factor: ∂(s·w)/∂x = 4·0.5 = 2, ∂(t·h)/∂x = 0; ∂/∂y: (4·0.3, 4·0.4) = (1.2, 1.6),
    // length 2: ρ = max(2, 2) = 2. With ∂t/∂y = 1: (1.2, 4), length 4.176: ρ = 4.176.
    EXPECT_FLOAT_EQ(textureScale(*t, 0.5f, 0.0f, 0.3f, 0.4f), 2.0f);
    EXPECT_NEAR(textureScale(*t, 0.5f, 0.0f, 0.3f, 1.0f), std::sqrt(1.44f + 16.0f), 1e-5f);
}

TEST(Texture, DecodingRefusesBadImagesWithTheName) {
    try {
        decodeTexture("not an image", "x.png");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_THAT(e.what(), HasSubstr("x.png"));
    }
    // Neither PNG nor JPEG (a BMP's first bytes).
    try {
        decodeTexture("BM\x46\0\0\0\0\0\0\0\x36\0\0\0", "x.bmp");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_THAT(e.what(), HasSubstr("not a PNG or JPEG"));
    }
    // A PNG header (with its correct CRC, 0x27309c9f) claiming 100000 × 100000 pixels is refused
    // from the header, before any pixel is decoded (there are none: an empty IDAT follows).
    std::string png = "\x89PNG\r\n\x1a\n";
    png += std::string("\0\0\0\x0dIHDR", 8);
    png += std::string("\x00\x01\x86\xa0\x00\x01\x86\xa0\x08\x02\x00\x00\x00", 13);
    png += std::string("\x27\x30\x9c\x9f", 4);
    png += std::string("\0\0\0\0IDAT\x35\xaf\x06\x1e", 12);  // an empty IDAT: where the header ends
    try {
        decodeTexture(png, "huge.png");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_THAT(e.what(), HasSubstr("huge.png"));
        EXPECT_THAT(e.what(), HasSubstr("100000×100000 is outside the limits"));
    }
}

TEST(Texture, JpegDecodes) {
    // fuzz/seeds/texture/rgb.jpg: 16 × 8, written by libjpeg at quality 80 from rows whose byte x
    // is 5x + 30y: the top-left pixel (5·0, 5·1, 5·2) = (0, 5, 10) comes back within JPEG's error
    // (quality 80, chroma halved: neighbours 15 apart bleed into it; measured 11, 5, 9).
    const auto t = loadTexture(std::string(SHADELAB_SOURCE_DIR) + "/fuzz/seeds/texture/rgb.jpg", false);
    ASSERT_EQ(t->width(), 16);
    ASSERT_EQ(t->height(), 8);
    const Rgb topLeft = t->levels[0].texel(0, 7);  // row 7 is the image's top row
    EXPECT_NEAR(topLeft.r * 255.0f, 0.0f, 16.0f);
    EXPECT_NEAR(topLeft.g * 255.0f, 5.0f, 16.0f);
    EXPECT_NEAR(topLeft.b * 255.0f, 10.0f, 16.0f);
    // The progressive and the greyscale ones read too.
    EXPECT_EQ(loadTexture(std::string(SHADELAB_SOURCE_DIR) + "/fuzz/seeds/texture/progressive.jpg")->width(), 16);
    EXPECT_EQ(loadTexture(std::string(SHADELAB_SOURCE_DIR) + "/fuzz/seeds/texture/grey.jpg")->height(), 8);
    // The input that overflowed stb_image's Huffman table is an error here, or an image; never a crash.
    try {
        (void)loadTexture(std::string(SHADELAB_SOURCE_DIR) + "/fuzz/regressions/texture/stb-jpeg-huffman-overflow.jpg");
    } catch (const InputError&) {
    }
}

TEST(Texture, ObjTextureCoordinatesAndMapKd) {
    const auto dir = tempDir("shadelab_texture_obj");
    writeTestPng(dir / "t.png");
    writeText(dir / "m.mtl", "newmtl tex\nKd 1 1 1\nmap_Kd t.png\n");
    // A quad with a seam: corner 3 is position 1 with another vt, so it is its own vertex.
    writeText(dir / "q.obj",
              "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0.5 0.5\nusemtl tex\n"
              "f 1/1 2/2 3/3\nf 1/1 3/3 2/4\n");
    const Model m = loadModel((dir / "q.obj").string());
    ASSERT_EQ(m.parts.size(), 1u);
    const Mesh& mesh = m.parts[0].mesh;
    ASSERT_EQ(mesh.positions.size(), 4u);  // (1,1) (2,2) (3,3) (2,4)
    ASSERT_EQ(mesh.uvs.size(), 4u);
    EXPECT_EQ(mesh.uvs[1], Vec2(1, 0));
    EXPECT_EQ(mesh.uvs[3], Vec2(0.5f, 0.5f));
    EXPECT_EQ(mesh.positions[3], mesh.positions[1]);
    ASSERT_TRUE(m.parts[0].texture);
    EXPECT_EQ(m.parts[0].texture->width(), 2);
    // Level 0 row 0 is the image's bottom row: blue, white.
    EXPECT_FLOAT_EQ(m.parts[0].texture->levels[0].texel(0, 0).b, 1.0f);
    EXPECT_FLOAT_EQ(m.parts[0].texture->levels[0].texel(0, 0).r, 0.0f);
    // An index past the vt lines is an error naming it.
    writeText(dir / "bad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nf 1/1 2/2 3/1\n");
    try {
        loadModel((dir / "bad.obj").string());
        FAIL();
    } catch (const InputError& e) {
        EXPECT_THAT(e.what(), HasSubstr("texture coordinates 2"));
    }
    // A missing map_Kd is a note, and the mesh renders with its Kd.
    writeText(dir / "m2.mtl", "newmtl tex\nKd 1 1 1\nmap_Kd nowhere.png\n");
    writeText(dir / "q2.obj", "mtllib m2.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nusemtl tex\nf 1/1 2/1 3/1\n");
    const Model m2 = loadModel((dir / "q2.obj").string());
    EXPECT_FALSE(m2.parts[0].texture);
    ASSERT_FALSE(m2.notes.empty());
    EXPECT_THAT(m2.notes[0], HasSubstr("nowhere.png"));
}

TEST(Texture, PlyTextureCoordinatesAndTextureFile) {
    const auto dir = tempDir("shadelab_texture_ply");
    writeTestPng(dir / "t.png");
    writeText(dir / "q.ply",
              "ply\nformat ascii 1.0\ncomment TextureFile t.png\nelement vertex 3\nproperty float x\nproperty float y\n"
              "property float z\nproperty float s\nproperty float t\nelement face 1\nproperty list uchar int vertex_indices\n"
              "end_header\n0 0 0 0 0\n1 0 0 1 0\n0 1 0 0 1\n3 0 1 2\n");
    const Model m = loadModel((dir / "q.ply").string());
    ASSERT_EQ(m.parts[0].mesh.uvs.size(), 3u);
    EXPECT_EQ(m.parts[0].mesh.uvs[2], Vec2(0, 1));
    ASSERT_TRUE(m.parts[0].texture);
}

TEST(Texture, SceneTextureKeyAndItsErrors) {
    const auto dir = tempDir("shadelab_texture_scene");
    writeTestPng(dir / "t.png");
    auto parse = [&](const std::string& objects) {
        return parseScene(R"({"objects": [)" + objects + "]}", "s.json", dir.string());
    };
    const Scene s = parse(R"({"shape": "sphere", "texture": "t.png", "texture_repeat": [2, 3]})");
    ASSERT_TRUE(s.objects[0].texture);
    // The sphere's vertex (r = 0, s = 1) has (s, t) = (1/64, 1) before the repeat.
    EXPECT_FLOAT_EQ(s.objects[0].mesh.uvs[1].x, 2.0f / 64.0f);
    EXPECT_FLOAT_EQ(s.objects[0].mesh.uvs[1].y, 3.0f);
    auto errorOf = [&](const std::string& objects) -> std::string {
        try {
            parse(objects);
        } catch (const InputError& e) {
            return e.what();
        }
        return "";
    };
    EXPECT_THAT(errorOf(R"({"shape": "torus", "texture": "t.png"})"), HasSubstr("objects.0.texture"));
    EXPECT_THAT(errorOf(R"({"shape": "torus", "texture": "t.png"})"), HasSubstr("no texture coordinates"));
    EXPECT_THAT(errorOf(R"({"shape": "cube", "texture": "missing.png"})"), HasSubstr("missing.png"));
    EXPECT_THAT(errorOf(R"({"shape": "cube", "texture": 3})"), HasSubstr("expected an image file name"));
    EXPECT_THAT(errorOf(R"({"shape": "cube", "texture": "t.png", "texture_repeat": 0})"), HasSubstr("texture_repeat"));
    EXPECT_FALSE(parse(R"({"shape": "cube", "texture": null})").objects[0].texture);
}
