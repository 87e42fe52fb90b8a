// The gallery: every figure file is written at the size gallery.json gives, in English and in
// Korean, each language's page links its own, every word of an image is in its language and
// drawn in a font that has it, and each figure makes its point on its pixels.
#include <gtest/gtest.h>

#include <cstdlib>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <unistd.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include "hangul.h"
#include "test_util.h"

#include <shadelab/camera.h>
#include <shadelab/error.h>
#include <shadelab/gallery.h>
#include <shadelab/image.h>
#include <shadelab/scene_json.h>

#include "gallery/canvas.h"
#include <shadelab/gallery_manifest.h>

using namespace shadelab;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using shadelab::test::hasHangul;

using Loaded = shadelab::test::Png;
const auto load = shadelab::test::loadPng;

class Gallery : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        // Under CTest the fixture Gallery.Render has rendered the gallery once for every test
        // (SHADELAB_GALLERY_DIR); run by hand, the executable renders its own into a folder of
        // its process.
        if (const char* shared = std::getenv("SHADELAB_GALLERY_DIR"); shared && fs::exists(fs::path(shared) / "gallery.json")) {
            dir_ = shared;
            own_ = false;
        } else {
            dir_ = fs::temp_directory_path() / ("shadelab_gallery_test_" + std::to_string(::getpid()));
            fs::remove_all(dir_);
            GalleryOptions o;
            o.outDir = dir_.string();
            o.sceneDir = std::string(SHADELAB_SOURCE_DIR) + "/scenes/gallery";
            makeGallery(o);
            own_ = true;
        }
        std::ifstream in(dir_ / "gallery.json");
        manifest_ = json::parse(in);
    }

    static void TearDownTestSuite() {
        if (own_) fs::remove_all(dir_);
    }

    static const json& figure(const std::string& number) {
        for (const auto& f : manifest_["figures"])
            for (const auto& n : f["numbers"])
                if (n == number) return f;
        throw std::runtime_error("no figure " + number);
    }

    // Statistics over one panel of a figure image.
    struct Panel {
        Loaded img;
        int x, y, w, h;
        double mean() const {
            double s = 0;
            for (int j = 0; j < h; ++j)
                for (int i = 0; i < w; ++i) s += img.lum(x + i, y + j);
            return s / (w * h);
        }
        double max() const {
            double m = 0;
            for (int j = 0; j < h; ++j)
                for (int i = 0; i < w; ++i) m = std::max(m, img.lum(x + i, y + j));
            return m;
        }
        int count(double above) const {
            int c = 0;
            for (int j = 0; j < h; ++j)
                for (int i = 0; i < w; ++i) c += img.lum(x + i, y + j) > above;
            return c;
        }
        double lum(int i, int j) const { return img.lum(x + i, y + j); }
        const unsigned char* px(int i, int j) const { return img.px(x + i, y + j); }
    };

    static std::string read(const fs::path& file) {
        std::ifstream in(file);
        std::stringstream ss;
        ss << in.rdbuf();
        return ss.str();
    }

    // The page of a language, as gallery.json names it.
    static std::string page(const char* language) { return read(dir_ / manifest_["pages"][language].get<std::string>()); }

    static std::vector<Panel> panels(const std::string& number) {
        const json& f = figure(number);
        const Loaded img = load(dir_ / f["file"].get<std::string>());
        std::vector<Panel> out;
        for (const auto& p : f["data"]["panels"])
            out.push_back({img, p["rect"][0], p["rect"][1], p["rect"][2], p["rect"][3]});
        return out;
    }

    static fs::path dir_;
    static json manifest_;
    static bool own_;
};

fs::path Gallery::dir_;
json Gallery::manifest_;
bool Gallery::own_ = false;

}  // namespace

TEST_F(Gallery, EveryFigureIsWrittenAtItsSizeAndLinked) {
    // Both languages, each with its page: Korean (the chapter's) in index.html, English in
    // index.en.html; each language's page links its own images and none of the other's.
    ASSERT_EQ(manifest_["languages"], json::array({"ko", "en"}));
    EXPECT_EQ(manifest_["pages"]["ko"], "index.html");
    EXPECT_EQ(manifest_["pages"]["en"], "index.en.html");
    int images = 0;
    for (const char* language : {"ko", "en"}) {
        const char* other = std::string(language) == "ko" ? "en" : "ko";
        const std::string html = page(language), otherHtml = page(other);
        for (const auto& f : manifest_["figures"]) {
            const json& img = f["images"][language];
            std::vector<std::pair<std::string, std::pair<int, int>>> files{{img["file"], {img["width"], img["height"]}}};
            for (const auto& s : img["singles"]) files.push_back({s["file"], {s["width"], s["height"]}});
            for (const auto& [file, size] : files) {
                const Loaded l = load(dir_ / file);
                EXPECT_EQ(l.w, size.first) << file;
                EXPECT_EQ(l.h, size.second) << file;
                EXPECT_NE(html.find("\"" + file + "\""), std::string::npos) << file << " is not linked from the " << language << " page";
                EXPECT_EQ(otherHtml.find("\"" + file + "\""), std::string::npos) << file << " is linked from the " << other << " page";
                EXPECT_EQ(file.find(".ko.png") != std::string::npos, std::string(language) == "ko") << file;
                ++images;
            }
        }
    }
    // Every figure number of the chapter has its own file in each language: 10-1 … 10-51 but
    // for 10-36 and 10-43, which the chapter does not have.
    int numbers = 0;
    for (int k = 1; k <= 51; ++k) {
        if (k == 36 || k == 43) continue;
        for (const Language language : {Language::English, Language::Korean}) {
            const std::string file = figureFileName(fmt::format("10-{}", k), language);
            EXPECT_TRUE(fs::exists(dir_ / file)) << file;
            EXPECT_NE(page(i18n::languageCode(language)).find("\"" + file + "\""), std::string::npos) << file << " is not linked";
        }
        ++numbers;
    }
    EXPECT_EQ(numbers, 49);
    EXPECT_EQ(figureFileName("10-6", Language::Korean), "fig10-06.ko.png");
    for (const char* file : {"fig10-microfacet.png", "fig10-roughness.png", "fig10-microfacet.ko.png", "fig10-roughness.ko.png"})
        EXPECT_TRUE(fs::exists(dir_ / file)) << file;
    EXPECT_GT(images, 80);
}

TEST_F(Gallery, AFigureDrawnInMemoryIsItsFile) {
    // drawFigure (the viewer's way to show a drawing) gives the gallery's image of the number,
    // pixel for pixel, and writes nothing: a drawing (10-22), a composite's single (10-7, in
    // Korean where a font has Hangul) and a plot over renders (10-26).
    std::vector<std::pair<std::string, Language>> cases = {{"10-22", Language::English}, {"10-26", Language::English}};
    if (fs::exists(dir_ / figureFileName("10-7", Language::Korean))) cases.push_back({"10-7", Language::Korean});
    const fs::path nowhere = fs::temp_directory_path() / ("shadelab_draw_figure_" + std::to_string(::getpid()));
    for (const auto& [number, language] : cases) {
        GalleryOptions o;
        o.outDir = nowhere.string();
        o.sceneDir = std::string(SHADELAB_SOURCE_DIR) + "/scenes/gallery";
        const Image img = drawFigure(o, number, language);
        const Loaded file = load(dir_ / figureFileName(number, language));
        ASSERT_EQ(img.width, file.w) << number;
        ASSERT_EQ(img.height, file.h) << number;
        EXPECT_TRUE(std::equal(file.rgb.begin(), file.rgb.end(), img.rgb.begin())) << number << ": the pixels differ from the file's";
    }
    EXPECT_FALSE(fs::exists(nowhere)) << "drawFigure wrote " << nowhere;
    GalleryOptions o;
    o.sceneDir = std::string(SHADELAB_SOURCE_DIR) + "/scenes/gallery";
    EXPECT_THROW(drawFigure(o, "10-36", Language::English), InputError);  // the chapter has no figure 10-36
}

TEST_F(Gallery, AmbientPanelsBrightenLeftToRight) {  // 10-17 and 10-18
    for (const char* n : {"10-17", "10-18"}) {
        const auto p = panels(n);
        ASSERT_EQ(p.size(), 4u);
        for (std::size_t i = 1; i < p.size(); ++i) EXPECT_GT(p[i].mean(), p[i - 1].mean() + 1.0) << n << " panel " << i;
    }
    // 10-17's first disc (Ka·Ia = 0.2 → 51) stands off its grey background (0.3 → 77), and the
    // unlit side of 10-18's Ka = 0 sphere (black) does too.
    const auto a = panels("10-17");
    EXPECT_GT(std::abs(a[0].lum(a[0].w / 2, a[0].h / 2) - a[0].lum(2, 2)), 20.0);
    const auto b = panels("10-18");
    EXPECT_GT(b[0].lum(2, 2) - b[0].lum(b[0].w / 2 - b[0].h / 3, b[0].h / 2 + b[0].h / 6), 40.0);
}

TEST_F(Gallery, GlobalIlluminationLightsWhatTheLightDoesNot) {  // 10-5
    // The ceiling faces away from the area light just below it: in the local model only the
    // ambient term lights it, in the global one the light the floor reflects; and shadows take
    // light away.
    const auto p = panels("10-5");
    ASSERT_EQ(p.size(), 3u);
    auto ceiling = [](const Panel& q) {
        double s = 0;
        for (int j = 0; j < 4; ++j)
            for (int i = -10; i < 10; ++i) s += q.lum(q.w / 2 + i, 2 + j);  // the top rows: the ceiling
        return s / 80.0;
    };
    EXPECT_GT(ceiling(p[2]), ceiling(p[1]) + 40.0);
    EXPECT_LT(p[1].mean(), p[0].mean() - 1.0);
}

TEST_F(Gallery, AttenuationFalloffOrder) {  // 10-29/30/31
    // Four cards face the light at the origin, their lit faces at D = 1, 2, 3, 4 (a card 0.7 ×
    // 0.04 thick, centred 0.014 further out); at a face's centre N·L = 1, so the pixel is
    // 255·Kd·f(D), Kd = 0.9:
    //   c = 1:            f = 1, 1/4, 1/9, 1/16          → 229.5, 57.4, 25.5, 14.3
    //   a = b = .25, c=.5: f = 1/(.25 + .25·D + .5·D²)  → 229.5, 83.5, 41.7, 24.8
    //   b = 1:            f = 1/D                        → 229.5, 114.8, 76.5, 57.4
    const auto p = panels("10-29");
    ASSERT_GE(p.size(), 3u);
    const Scene s = loadSceneFile(std::string(SHADELAB_SOURCE_DIR) + "/scenes/gallery/attenuation-cards.json");
    const float aspect = float(p[0].w) / float(p[0].h);
    const Mat4 pv = projectionMatrix(s.camera, aspect) * viewMatrix(s.camera);
    const double want[3][4] = {{229.5, 57.4, 25.5, 14.3}, {229.5, 83.5, 41.7, 24.8}, {229.5, 114.8, 76.5, 57.4}};
    for (int row = 0; row < 3; ++row)
        for (int d = 1; d <= 4; ++d) {
            const Vec4 c = pv * Vec4(float(d), 0.0f, 0.0f, 1.0f);
            const int x = int((c.x / c.w * 0.5f + 0.5f) * float(p[row].w)), y = int((0.5f - c.y / c.w * 0.5f) * float(p[row].h));
            EXPECT_NEAR(p[row].lum(x, y), want[row][d - 1], 1.5) << "row " << row << ", D = " << d << " at " << x << "," << y;
        }
}

TEST_F(Gallery, MachBandProfileIsAStaircase) {  // 10-39/40/41
    const auto& values = figure("10-39")["data"]["profile"]["values"];
    // Runs of constant intensity: several of them, each several pixels wide, and the steps
    // between runs all go the same way (the facets turn steadily away from the light).
    std::vector<std::pair<double, int>> runs;
    for (const auto& v : values) {
        const double x = v.get<double>();
        if (!runs.empty() && std::abs(runs.back().first - x) < 0.5) {
            ++runs.back().second;
        } else {
            runs.push_back({x, 1});
        }
    }
    std::vector<std::pair<double, int>> wide;
    for (const auto& r : runs)
        if (r.second >= 8) wide.push_back(r);
    ASSERT_GE(wide.size(), 6u);
    int down = 0;
    for (std::size_t i = 1; i + 1 < wide.size(); ++i) down += wide[i].first < wide[i - 1].first;
    EXPECT_GE(down, static_cast<int>(wide.size()) - 3);  // monotone but for the background at the ends
    // Even steps: the facets' N·L fall by 0.1 each, Kd = 0.9, so each step is 0.09 → 23 grey
    // levels (rounding moves a step by at most one level).
    for (std::size_t i = 1; i < wide.size(); ++i) EXPECT_NEAR(wide[i - 1].first - wide[i].first, 22.95, 1.5) << "step " << i;
    // No overshoot: no pixel is brighter than the brightest run or darker than the darkest.
    double lo = 255, hi = 0;
    for (const auto& r : wide) lo = std::min(lo, r.first), hi = std::max(hi, r.first);
    for (const auto& v : values) {
        EXPECT_LE(v.get<double>(), hi + 0.5);
        EXPECT_GE(v.get<double>(), lo - 0.5);
    }
}

TEST_F(Gallery, GouraudMissesTheHighlightPhongShows) {  // 10-46
    const auto p = panels("10-46");
    ASSERT_EQ(p.size(), 4u);
    EXPECT_GT(p[1].max(), p[0].max() + 60.0);  // Phong's highlight, absent from Gouraud
    EXPECT_GT(p[1].count(200), 20);
    EXPECT_EQ(p[0].count(200), 0);
    // The corrugation: flat shading alternates bright and dark strips along a row; Gouraud's
    // averaged normals make the inside of the sheet one even tone.
    auto spread = [](const Panel& q) {
        double lo = 255, hi = 0;
        for (int i = q.w * 2 / 5; i < q.w * 3 / 5; ++i) {
            const double v = q.lum(i, q.h / 2);
            lo = std::min(lo, v);
            hi = std::max(hi, v);
        }
        return hi - lo;
    };
    EXPECT_GT(spread(p[2]), 60.0);
    EXPECT_LT(spread(p[3]), 6.0);
}

TEST_F(Gallery, GouraudSmearsTheHighlightOverTheFaces) {  // 10-50, 10-51 (and 10-45: the same scene)
    // The light's mirror direction meets the eye at a vertex: Gouraud has a highlight there,
    // spread linearly over the faces about it, Phong a small round one. Both peak at about 190
    // (Ka·0.2 + Kd·(N·L) + Ks = 0.02 + 0.2 + 0.45 in red, 0.04 + 0.52 + 0.45 in blue); measured
    // above 150: Gouraud 463 and 525 pixels, Phong 144 and 83, at 300 × 225 and 300 × 240.
    for (const char* number : {"10-50", "10-51"}) {
        const auto p = panels(number);
        ASSERT_GE(p.size(), 2u) << number;
        const Panel& gouraud = p[p.size() - 2];
        const Panel& phong = p[p.size() - 1];
        EXPECT_GT(gouraud.count(150), 300) << number << ": Gouraud's panel has no highlight";
        EXPECT_GT(phong.count(150), 50) << number;
        EXPECT_GT(gouraud.count(150), 3 * phong.count(150) / 2) << number << ": Gouraud's highlight is not the larger";
    }
}

TEST_F(Gallery, CoefficientSweepsGoTheRightWay) {
    const auto kd = panels("10-32"), ks = panels("10-33"), n = panels("10-34"), n2 = panels("10-28");
    EXPECT_LT(kd[0].mean(), kd[1].mean());
    EXPECT_LT(kd[1].mean(), kd[2].mean());
    // Ks = 0, 0.4, 0.8 under Is = 0.65: the highlight's peak rises by Ks·Is ≈ 0.26 → 66 grey
    // levels in each channel a step (measured maxima 64, 124, 190).
    EXPECT_EQ(ks[0].count(100), 0);  // Ks = 0: no highlight
    EXPECT_GT(ks[1].max(), ks[0].max() + 40.0);
    EXPECT_GT(ks[2].max(), ks[1].max() + 40.0);
    EXPECT_GT(ks[2].count(150), 60);  // Ks = 0.8: a highlight (measured 170 pixels)
    // The highlight shrinks as n grows; its peak stays (measured: 1753, 253, 103 pixels within
    // 50 of the peak for n = 5, 40, 100).
    auto near = [](const Panel& q) { return q.count(q.max() - 50.0); };
    EXPECT_GT(near(n[0]), near(n[1]));
    EXPECT_GT(near(n[1]), near(n[2]));
    EXPECT_GT(near(n2[0]), near(n2[3]));
    EXPECT_NEAR(n[0].max(), n[2].max(), 3.0);
}

TEST_F(Gallery, ComponentsAddUp) {  // 10-35: on the sphere, the sum panel is the sum of the other three
    const auto p = panels("10-35");
    ASSERT_EQ(p.size(), 5u);  // the three terms, their sum, and the components' distribution
    // The panels stand on a grey ground, where a projector shows the dark ambient sphere and the
    // unlit limbs: the ground is in each panel once, so it is the sphere's pixels that add up,
    // those with no ground within 2 pixels in any panel (the outline's pixels mix the two).
    const Scene s = loadSceneFile(std::string(SHADELAB_SOURCE_DIR) + "/scenes/gallery/components.json");
    const float groundRgb[3] = {s.image.background.r, s.image.background.g, s.image.background.b};
    int bg[3];
    for (int c = 0; c < 3; ++c) bg[c] = int(std::lround(255 * std::clamp(groundRgb[c], 0.0f, 1.0f)));
    ASSERT_GT(bg[0] + bg[1] + bg[2], 3 * 40);  // a ground a projector shows apart from black
    auto ground = [&](int k, int i, int j) {
        const unsigned char* q = p[k].px(std::clamp(i, 0, p[k].w - 1), std::clamp(j, 0, p[k].h - 1));
        return q[0] == bg[0] && q[1] == bg[1] && q[2] == bg[2];
    };
    int checked = 0, off = 0, grounds = 0, split = 0;
    for (int j = 0; j < p[0].h; j += 3)
        for (int i = 0; i < p[0].w; i += 3) {
            // The ground is the same in all four: the sphere covers the same pixels in each.
            const int here = ground(0, i, j) + ground(1, i, j) + ground(2, i, j) + ground(3, i, j);
            grounds += here == 4;
            split += here != 0 && here != 4;
            bool nearGround = false;
            for (int dj = -2; dj <= 2 && !nearGround; ++dj)
                for (int di = -2; di <= 2 && !nearGround; ++di)
                    for (int k = 0; k < 4 && !nearGround; ++k) nearGround = ground(k, i + di, j + dj);
            if (nearGround) continue;
            for (int c = 0; c < 3; ++c) {
                const int sum = p[0].px(i, j)[c] + p[1].px(i, j)[c] + p[2].px(i, j)[c];
                if (sum >= 250) continue;  // clamped
                ++checked;
                off += std::abs(sum - p[3].px(i, j)[c]) > 2;  // each panel rounds once
            }
        }
    EXPECT_GT(checked, 2000);
    EXPECT_EQ(off, 0);
    EXPECT_GT(grounds, 1000);
    EXPECT_EQ(split, 0);
}

TEST_F(Gallery, BlueLightLeavesOnlyTheBlueChannel) {  // 10-13
    const auto p = panels("10-13");
    ASSERT_GE(p.size(), 5u);  // white light, blue light, and the R, G, B channels of the latter
    double r = 0, g = 0, b = 0;
    int outline = 0;  // the grey outlines drawn round the balls it shows black (a mark, not the render)
    for (int j = 0; j < p[1].h; ++j)
        for (int i = 0; i < p[1].w; ++i) {
            const unsigned char* c = p[1].px(i, j);
            if (c[0] == c[1] && c[1] == c[2] && c[0] > 0) {
                ++outline;
                continue;
            }
            r += p[1].px(i, j)[0];
            g += p[1].px(i, j)[1];
            b += p[1].px(i, j)[2];
        }
    EXPECT_GT(b, 20.0 * (r + g + 1.0) / 2.0);
    EXPECT_GT(outline, 200) << "the red and the green ball, black under blue light, are not outlined";
    double blue = 0;  // the B channel panel has the picture, in blue
    for (int j = 0; j < p[4].h; ++j)
        for (int i = 0; i < p[4].w; ++i) blue += p[4].px(i, j)[2];
    EXPECT_GT(blue / (p[4].w * p[4].h), 8.0);
}

TEST_F(Gallery, LightPositionMovesTheBrightSide) {  // 10-23
    const auto p = panels("10-23");
    ASSERT_EQ(p.size(), 3u);
    auto brightest = [](const Panel& q) {
        int bx = 0, by = 0;
        double best = -1;
        for (int j = 0; j < q.h; ++j)
            for (int i = 0; i < q.w; ++i)
                if (q.lum(i, j) > best) best = q.lum(i, j), bx = i, by = j;
        return std::pair{bx, by};
    };
    const auto ur = brightest(p[0]), r = brightest(p[1]), c = brightest(p[2]);
    EXPECT_GT(ur.first, p[0].w / 2);   // upper right: right of centre…
    EXPECT_LT(ur.second, p[0].h / 2);  // …and above it
    EXPECT_GT(r.first, ur.first);      // right: further right
    EXPECT_NEAR(c.first, p[2].w / 2, p[2].w / 8);  // centre
}

TEST_F(Gallery, NormalsAsColours) {  // 10-47/48: one colour per face, then smooth variation
    const auto p = panels("10-47");
    ASSERT_GE(p.size(), 3u);
    auto distinct = [](const Panel& q) {
        std::map<int, int> colours;
        for (int j = 0; j < q.h; ++j)
            for (int i = 0; i < q.w; ++i) {
                const unsigned char* c = q.px(i, j);
                ++colours[(c[0] << 16) | (c[1] << 8) | c[2]];
            }
        return colours.size();
    };
    EXPECT_LT(distinct(p[0]), 200u);   // flat: about one colour per visible face
    EXPECT_GT(distinct(p[1]), 2000u);  // interpolated: smooth
}

TEST_F(Gallery, EveryNumberOfAGroupHasCellsOfItsOwn) {
    // Where figures share an image, each number's own file is made of the cells tagged with it
    // (plus the untagged ones), never a copy of the group's image.
    for (const auto& f : manifest_["figures"]) {
        for (const auto& s : f["singles"]) {
            const std::string n = s["number"];
            EXPECT_FALSE(s.value("shared", false)) << n << " has no cells of its own";
            int own = 0;
            for (const auto& p : s["panels"]) own += p["figure"] == n;
            EXPECT_GT(own, 0) << n;
            EXPECT_FALSE(s["width"] == f["data"]["width"] && s["height"] == f["data"]["height"] &&
                         s["panels"].size() == f["data"]["panels"].size())
                << n << " is the group's image again";
        }
    }
}

namespace {


// The Latin words of a text, and whether each is one of the chapter's symbols, a GL name, a key
// or a unit, which a Korean text keeps as they are.
std::vector<std::string> latinWords(const std::string& s) {
    std::vector<std::string> words;
    std::string w;
    for (char c : s + " ") {
        if (std::isalnum(static_cast<unsigned char>(c)) || c == '_') {
            w += c;
        } else {
            if (std::any_of(w.begin(), w.end(), [](char ch) { return std::isalpha(static_cast<unsigned char>(ch)); })) words.push_back(w);
            w.clear();
        }
    }
    return words;
}

bool symbolOrKey(const std::string& w) {
    static const std::set<std::string> symbols = {
        // the chapter's symbols (N, L, V, R, H, the coefficients, the intensities, f_att, D, the
        // scanline's) and the channels
        "N", "L", "V", "R", "H", "P", "n", "D", "A", "a", "b", "c", "d", "w", "x", "ys", "xp", "cos", "f_att", "Ka", "Kd", "Ks", "Ia",
        "Id", "Is", "Ip", "Np", "G", "B", "RGB", "f",
        // the chapter's numbering of a pair of figures: 빛의 진행 I, II
        "I", "II",
        // the program's name and the code the chapter's GL calls are (10-37)
        "OpenGL", "GL_FRONT", "GLfloat"};
    if (symbols.count(w)) return true;
    if (w.rfind("GL_", 0) == 0 || (w.size() > 2 && w.rfind("gl", 0) == 0 && std::isupper(static_cast<unsigned char>(w[2]))))
        return true;  // GL_AMBIENT, glLightfv
    // Indexed symbols: I1, N2, n4, y1, 2D, 4A, 2w.
    const bool digits = std::any_of(w.begin(), w.end(), [](char ch) { return std::isdigit(static_cast<unsigned char>(ch)); });
    return digits && w.size() <= 3;
}

}  // namespace

TEST_F(Gallery, EveryFigureSpeaksBothLanguages) {
    for (const auto& f : manifest_["figures"]) {
        const std::string n = f["numbers"][0];
        for (const char* key : {"section", "title", "title_ko", "caption_ko", "explain", "explain_ko"})
            EXPECT_FALSE(f[key].get<std::string>().empty()) << n << " has no " << key;
        EXPECT_TRUE(hasHangul(f["explain_ko"])) << n;
        for (const char* language : {"ko", "en"})
            for (const auto& p : f["images"][language]["panels"])
                if (p["kind"] == "plot" || p["kind"] == "diagram") {
                    EXPECT_FALSE(p["alt"].get<std::string>().empty()) << n;
                    EXPECT_EQ(hasHangul(p["alt"]), std::string(language) == "ko") << n << " " << language << ": " << p["alt"];
                }
    }
}

TEST_F(Gallery, EachPageIsInItsLanguage) {
    // index.html in Korean, index.en.html in English, each linking the other at the top.
    const std::string ko = page("ko"), en = page("en");
    EXPECT_NE(ko.find("<html lang=\"ko\">"), std::string::npos);
    EXPECT_NE(en.find("<html lang=\"en\">"), std::string::npos);
    EXPECT_NE(ko.find("<a href=\"index.en.html\" hreflang=\"en\" lang=\"en\">English</a>"), std::string::npos);
    EXPECT_NE(en.find("<a href=\"index.html\" hreflang=\"ko\" lang=\"ko\">한국어</a>"), std::string::npos);
    EXPECT_LT(ko.find("index.en.html"), ko.find("<h1>"));
    EXPECT_LT(en.find("index.html"), en.find("<h1>"));
    for (const std::string* html : {&ko, &en}) {
        EXPECT_NE(html->find("id=\"sec-10.1\""), std::string::npos);
        EXPECT_NE(html->find("id=\"sec-10.3\""), std::string::npos);
        EXPECT_NE(html->find("<details>"), std::string::npos);
    }
    // The Korean page's own words are Korean: its table of contents, what to look for, the
    // reproduce-it commands, the singles line, the panel table, the footer.
    for (const char* word : {"aria-label=\"차례\"", "<h4>눈여겨볼 점</h4>", "<summary>다시 만들기</summary>", "그림 하나씩 보기",
                             "<th>패널</th><th>따로 렌더링하기</th>", "장면 파일은 ", "<span class=\"num\">그림 10-29, 10-30, 10-31</span>",
                             "10.2 지역 조명모델"})
        EXPECT_NE(ko.find(word), std::string::npos) << word;
    for (const char* word : {"볼 것", "What to look for", "Reproduce it", "Contents", "Figure 10-", "render it alone", "each figure alone",
                             "Each figure alone", "Scene files", "Regenerate", "The local illumination model", "lang=\"en\">What"})
        EXPECT_EQ(ko.find(word), std::string::npos) << word;
    for (const char* word : {"aria-label=\"Contents\"", "<h4>What to look for</h4>", "<summary>Reproduce it</summary>", "Each figure alone:",
                             "<span class=\"num\">Figure 10-29, 10-30, 10-31</span>", "10.2 The local illumination model"})
        EXPECT_NE(en.find(word), std::string::npos) << word;
    // No Korean on the English page but the name of the Korean page's language.
    std::string enText = en;
    enText.erase(enText.find("한국어"), std::string("한국어").size());
    EXPECT_FALSE(hasHangul(enText)) << "Korean on the English page";
    // The pages' alt texts describe the cells in the page's language; a caption that says more
    // than the title is shown under it (GalleryLanguages.ACaptionThatRepeatsTheTitleIsShownOnce
    // has one that does not).
    EXPECT_NE(ko.find("alt=\"그림 10-14 "), std::string::npos);
    EXPECT_NE(en.find("alt=\"Figure 10-14 "), std::string::npos);
    const std::string article = ko.substr(ko.find("<article id=\"fig10-02\">"));
    EXPECT_NE(article.substr(0, article.find("</article>")).find("class=\"caption\""), std::string::npos);
}

TEST_F(Gallery, EachImageSpeaksOneLanguage) {
    // Every text drawn on a Korean image is Korean, but for the chapter's symbols, GL names,
    // keys and units; no text on an English image has Korean in it. gallery.json records what
    // each image drew.
    int korean = 0, checked = 0;
    for (const auto& f : manifest_["figures"]) {
        for (const char* language : {"ko", "en"}) {
            const json& img = f["images"][language];
            std::vector<std::pair<std::string, const json*>> all{{img["file"], &img["texts"]}};
            for (const auto& s : img["singles"]) all.push_back({s["file"], &s["texts"]});
            for (const auto& [file, texts] : all) {
                ASSERT_FALSE(texts->empty()) << file;
                for (const auto& t : *texts) {
                    const std::string text = t;
                    ++checked;
                    if (std::string(language) == "en") {
                        EXPECT_FALSE(hasHangul(text)) << file << ": \"" << text << "\"";
                        continue;
                    }
                    korean += hasHangul(text);
                    for (const std::string& w : latinWords(text))
                        EXPECT_TRUE(symbolOrKey(w)) << file << ": \"" << w << "\" in \"" << text << "\"";
                }
            }
        }
    }
    EXPECT_GT(checked, 1000);
    EXPECT_GT(korean, 250);
    // The Korean headings in the chapter's style: "그림 10-29   약화함수 a = b = 0, c = 1".
    const json& single = figure("10-29")["images"]["ko"]["singles"][0];
    EXPECT_EQ(single["texts"][0], "그림 10-29   약화함수 a = b = 0, c = 1");
    EXPECT_EQ(figure("10-29")["images"]["en"]["singles"][0]["texts"][0], "Figure 10-29   Attenuation a = b = 0, c = 1");
}

TEST_F(Gallery, TheManifestHasKoreanForEveryLabel) {
    // Every panel's label and every labelled plot's have their Korean (label_ko), every number
    // of a group its own Korean title (titles_ko), the falloff plot its legend (labels_ko).
    std::ifstream in(std::string(SHADELAB_SOURCE_DIR) + "/scenes/gallery/figures.json");
    const json m = json::parse(in);
    int labels = 0;
    for (const auto& f : m["figures"]) {
        const std::string n = f["numbers"][0];
        if (f["numbers"].size() > 1) {
            ASSERT_TRUE(f.contains("titles_ko")) << n;
            std::set<std::string> distinct;
            for (const auto& t : f["titles_ko"]) {
                EXPECT_TRUE(hasHangul(t)) << n << ": " << t;
                distinct.insert(t.get<std::string>());
            }
            EXPECT_EQ(distinct.size(), f["numbers"].size()) << n << ": two numbers share a Korean title";
        }
        for (const char* key : {"panels", "plots"})
            if (f.contains(key))
                for (const auto& p : f[key]) {
                    if (!p.contains("label")) continue;
                    ASSERT_TRUE(p.contains("label_ko")) << n << ": " << p["label"];
                    // Korean, unless the label is symbols and numbers alone ("Ka = 0.2").
                    const std::vector<std::string> latin = latinWords(p["label"]);
                    const bool words = std::any_of(latin.begin(), latin.end(), [](const std::string& w) { return !symbolOrKey(w); });
                    EXPECT_EQ(hasHangul(p["label_ko"]), words) << n << ": " << p["label_ko"];
                    ++labels;
                }
        if (f.contains("plots"))
            for (const auto& p : f["plots"])
                if (p["kind"] == "falloff") {
                    EXPECT_EQ(p["labels_ko"].size(), p["labels"].size()) << n;
                }
    }
    EXPECT_EQ(labels, 91);
}

TEST_F(Gallery, KoreanIsDrawnInItsGlyphs) {
    // A character no font has is the error the canvas throws, and on the pixels a box: the
    // check is real where the character really is missing.
    const std::string missing = "\U0010FFFD";
    ASSERT_EQ(gallery::unknownGlyphs(missing), 1) << "U+10FFFD is in an installed font: choose another missing character";
    EXPECT_EQ(gallery::unknownGlyphs("광원 · 법선벡터 θ φ ⁿ Ka·Ia"), 0);
    {
        gallery::Canvas c(100, 20, Rgb(1.0f));
        EXPECT_THROW(c.text("a" + missing, 0, 0, 100, 12, Rgb(0.0f)), gallery::MissingGlyphs);
    }
    // Every Korean label on the Korean images is drawn in the glyphs of its text where
    // gallery.json says it is: the pixels are the label's own rendering, and differ from the
    // boxes the same label would show with its Hangul missing.
    int checked = 0;
    for (const auto& f : manifest_["figures"]) {
        const json& img = f["images"]["ko"];
        const Loaded png = load(dir_ / img["file"].get<std::string>());
        for (const auto& p : img["panels"]) {
            const std::string label = p["label"];
            if (!hasHangul(label)) continue;
            const int x = p["label_at"][0], w = p["label_at"][2];
            const double y = p["label_at"][1].get<double>(), size = p["label_at"][3].get<double>();
            const int y0 = static_cast<int>(std::floor(y)), h = static_cast<int>(std::ceil(size * 1.35));
            const Image drawn = gallery::textImage(gallery::escapeMarkup(label), w, h, y - y0, size, gallery::Align::Center, false);
            std::string boxed;  // each Hangul syllable (3 bytes in UTF-8) replaced by the missing character
            for (std::size_t i = 0; i < label.size();) {
                const unsigned char c = label[i];
                const std::size_t n = c < 0x80 ? 1 : c < 0xE0 ? 2 : c < 0xF0 ? 3 : 4;
                boxed += hasHangul(label.substr(i, n)) ? missing : label.substr(i, n);
                i += n;
            }
            const Image tofu = gallery::textImage(gallery::escapeMarkup(boxed), w, h, y - y0, size, gallery::Align::Center, true);
            int ink = 0, unlike = 0, unlikeTofu = 0;
            for (int j = 0; j < h; ++j)
                for (int i = 0; i < w; ++i) {
                    const unsigned char* q = png.px(x + i, y0 + j);
                    const double v = (q[0] + q[1] + q[2]) / 3.0;
                    const std::uint8_t* d = drawn.pixel(i, j);
                    const std::uint8_t* t = tofu.pixel(i, j);
                    ink += v < 128;
                    unlike += std::abs(v - (d[0] + d[1] + d[2]) / 3.0) > 48;
                    unlikeTofu += std::abs(v - (t[0] + t[1] + t[2]) / 3.0) > 48;
                }
            EXPECT_GT(ink, 20) << img["file"] << ": no ink for “" << label << "”";
            EXPECT_LE(unlike, 2) << img["file"] << ": “" << label << "” is not drawn where gallery.json says";
            EXPECT_GT(unlikeTofu, ink / 4) << img["file"] << ": “" << label << "” looks like missing glyphs";
            ++checked;
        }
    }
    EXPECT_GT(checked, 60);
    // And in a font that has them: besides DejaVu Sans, a Korean image's texts used a font
    // fontconfig found for the Hangul (Noto Sans CJK KR where fonts-noto-cjk is installed).
    for (const auto& f : manifest_["figures"]) {
        const json& fonts = f["images"]["ko"]["fonts"];
        EXPECT_TRUE(std::any_of(fonts.begin(), fonts.end(), [](const json& family) {
            return family.get<std::string>().find("DejaVu") == std::string::npos;
        })) << f["images"]["ko"]["file"] << ": " << fonts;
    }
}

TEST_F(Gallery, PerceivedBrightnessOvershootsAtEveryStep) {  // 10-40, 10-41
    // The model's profile of the measured staircase has a bright band on the bright side and a
    // dark band on the dark side of every step, and equals the plateau away from the steps.
    const auto& pd = figure("10-40")["data"]["perceived"];
    std::vector<double> m, p;
    for (const auto& v : pd["measured"]) m.push_back(v.get<double>());
    for (const auto& v : pd["values"]) p.push_back(v.get<double>());
    ASSERT_EQ(m.size(), p.size());
    int steps = 0;
    for (std::size_t i = 12; i + 12 < m.size(); ++i) {
        const double step = m[i + 1] - m[i];
        if (std::abs(step) < 6.0) continue;
        // A step between two plateaus of at least 8 pixels each.
        bool plateau = true;
        for (std::size_t k = 1; k < 8; ++k) plateau &= std::abs(m[i - k] - m[i]) < 0.5 && std::abs(m[i + 1 + k] - m[i + 1]) < 0.5;
        if (!plateau) continue;
        ++steps;
        const double lo = std::min(m[i], m[i + 1]), hi = std::max(m[i], m[i + 1]);
        double pmax = 0, pmin = 255;
        for (std::size_t k = i - 6; k <= i + 7; ++k) pmax = std::max(pmax, p[k]), pmin = std::min(pmin, p[k]);
        EXPECT_GT(pmax, hi + 0.1 * std::abs(step)) << "no bright band at x = " << i;
        EXPECT_LT(pmin, lo - 0.1 * std::abs(step)) << "no dark band at x = " << i;
    }
    EXPECT_GE(steps, 5);
    // 10-41 shows it: the lower half of its cell differs from the upper (the pixels) at the
    // steps, not on the plateaus.
    const json& f = figure("10-41");
    const Loaded img = load(dir_ / f["file"].get<std::string>());
    int banded = 0, same = 0, cells = 0;
    for (const auto& r : f["data"]["panels"]) {
        if (r["figure"] != "10-41") continue;
        ++cells;
        const Panel q{img, r["rect"][0], r["rect"][1], r["rect"][2], r["rect"][3]};
        for (int i = 0; i < q.w; ++i) {
            const double d = std::abs(q.lum(i, q.h / 4) - q.lum(i, 3 * q.h / 4));
            banded += d > 3.0;
            same += d < 1.0;
        }
    }
    EXPECT_EQ(cells, 1);
    EXPECT_GT(banded, 2 * steps);
    EXPECT_GT(same, 3 * steps);  // and plateau columns in every strip where the two agree
}

TEST_F(Gallery, TheLightingVectorsAreDrawnInTheirPlane) {  // 10-14
    const auto& v = figure("10-14")["data"]["vectors"];
    EXPECT_LT(std::abs(v["v_out_of_plane"].get<double>()), 0.02);  // V in the plane of N and L
    // θ and φ as drawn are as printed: φ between R and V, and V between N and R.
    EXPECT_GT(v["phi_deg"].get<double>(), 5.0);
    EXPECT_LT(v["phi_deg"].get<double>(), v["theta_deg"].get<double>());
}

TEST_F(Gallery, ChannelsThatAreZeroSaySo) {  // 10-13: R and G of the blue-lit image
    const auto p = panels("10-13");
    ASSERT_EQ(p.size(), 5u);
    for (int k : {2, 3}) {
        EXPECT_GT(p[k].count(60), 200) << "channel panel " << k << " is plain black";
        int red = 0;  // nothing of the zero channel's colour: the marks are grey
        for (int j = 0; j < p[k].h; ++j)
            for (int i = 0; i < p[k].w; ++i) red += p[k].px(i, j)[k - 2] > p[k].px(i, j)[2] + 30;
        EXPECT_EQ(red, 0);
    }
}

TEST_F(Gallery, DiagramsAreDrawn) {
    // Each drawn figure has ink on its paper and more than one colour (the chapter's vectors
    // each have theirs).
    for (const char* n : {"10-1", "10-3", "10-4", "10-15", "10-16", "10-22", "10-25", "10-27", "10-42"}) {
        const auto p = panels(n);
        ASSERT_FALSE(p.empty()) << n;
        EXPECT_GT(p[0].count(-1) - p[0].count(200), p[0].w * p[0].h / 100) << n << " is blank";
    }
}

TEST_F(Gallery, NoPanelClipsItsObjects) {
    // The exposure rule: in every rendered panel at most 0.5 % of the objects' pixels have a
    // channel at 255 (a highlight's core may; a clipped body may not). The objects' pixels are
    // those that differ from the background, the colour of most of the panel's border when it
    // has one.
    int checked = 0;
    for (const auto& f : manifest_["figures"]) {
        const Loaded img = load(dir_ / f["file"].get<std::string>());
        for (const auto& r : f["data"]["panels"]) {
            if (r["kind"] != "render") continue;  // not normals, plots or drawings
            if (r.contains("clips")) {            // the manifest says why this one may
                EXPECT_GT(r["clips"].get<std::string>().size(), 20u);
                continue;
            }
            const Panel q{img, r["rect"][0], r["rect"][1], r["rect"][2], r["rect"][3]};
            std::map<int, int> border;
            auto key = [&](int i, int j) {
                const unsigned char* c = q.px(i, j);
                return (c[0] << 16) | (c[1] << 8) | c[2];
            };
            for (int i = 0; i < q.w; ++i) ++border[key(i, 0)], ++border[key(i, q.h - 1)];
            for (int j = 0; j < q.h; ++j) ++border[key(0, j)], ++border[key(q.w - 1, j)];
            const auto bg = std::max_element(border.begin(), border.end(), [](auto& a, auto& b) { return a.second < b.second; });
            const bool hasBackground = bg->second > (q.w + q.h) * 2 * 3 / 10;
            int objects = 0, clipped = 0;
            for (int j = 0; j < q.h; ++j)
                for (int i = 0; i < q.w; ++i) {
                    const unsigned char* c = q.px(i, j);
                    const int b = bg->first;
                    if (hasBackground && std::abs(c[0] - (b >> 16)) <= 3 && std::abs(c[1] - ((b >> 8) & 255)) <= 3 &&
                        std::abs(c[2] - (b & 255)) <= 3)
                        continue;
                    ++objects;
                    clipped += c[0] == 255 || c[1] == 255 || c[2] == 255;
                }
            ++checked;
            EXPECT_LE(clipped, objects / 200) << f["numbers"][0].get<std::string>() << " “" << r["label"].get<std::string>() << "”: "
                                              << clipped << " of " << objects << " object pixels clip";
        }
    }
    EXPECT_GT(checked, 60);
}

TEST(GalleryManifest, ErrorsNameFileLineAndColumn) {
    // A bad manifest is an InputError (exit 2) that points at the place, like a scene file's.
    const fs::path dir = fs::temp_directory_path() / ("shadelab_manifest_test_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    struct Case {
        const char* text;
        const char* where;  // the location the message must start with
        const char* what;   // and a word of what it says
    };
    const Case cases[] = {
        // line 3, column 5: the unknown key itself
        {"{\"figures\": [\n  {\"numbers\": [\"10-1\"], \"title\": \"t\",\n    \"captoin_ko\": \"x\", \"plots\": [{\"kind\": \"diagram\", \"name\": \"pipeline\"}]}\n]}",
         ":3:5:", "unknown key"},
        // line 2, column 16: the number where a string was expected
        {"{\"figures\": [\n  {\"numbers\": [7], \"title\": \"t\"}\n]}", ":2:16:", "expected a string"},
        // line 2, column 58: the unknown plot kind's value
        {"{\"figures\": [\n  {\"numbers\": [\"10-1\"], \"title\": \"t\", \"plots\": [{\"kind\": \"pie\"}]}\n]}", ":2:58:",
         "unknown plot kind"},
        // line 2, column 3: the figure with nothing to show (a title is optional)
        {"{\"figures\": [\n  {\"numbers\": [\"10-1\"]}\n]}", ":2:3:", "needs \"panels\" or \"plots\""},
        // invalid JSON: line 2, column 14
        {"{\"figures\": [\n  {\"numbers\" [\"10-1\"]}\n]}", ":2:14:", "invalid JSON"},
        // a panel's "figure" that is not one of the figure's numbers: line 3, column 40
        {"{\"figures\": [\n  {\"numbers\": [\"10-1\"], \"title\": \"t\", \"scene\": \"s.json\",\n   \"panels\": [{\"label\": \"a\", \"figure\": \"10-2\"}]}\n]}",
         ":3:40:", "not one of this figure's numbers"},
        // a scene file that is not there, found before anything renders: line 3, column 39
        {"{\"figures\": [\n  {\"numbers\": [\"10-1\"], \"scene\": \"s.json\",\n   \"panels\": [{\"label\": \"a\", \"scene\": \"shadng.json\"}]}\n]}",
         ":3:39:", "no scene file \"shadng.json\""},
        // a --set of a panel that the scene refuses: located at the panel, then in the scene
        {"{\"figures\": [\n  {\"numbers\": [\"10-1\"], \"scene\": \"s.json\",\n   \"panels\": [{\"label\": \"a\", \"set\": [\"lights.0.cutof=3\"]}]}\n]}",
         ":3:15: figures.0.panels.0: ", "lights.0.cutof"},
    };
    {
        std::ofstream s(dir / "s.json");
        s << R"({"lights": [{"type": "spot", "position": [0, 4, 0], "direction": [0, -1, 0]}], "objects": [{"shape": "sphere"}]})";
    }
    for (const Case& c : cases) {
        {
            std::ofstream out(dir / "figures.json");
            out << c.text;
        }
        GalleryOptions o;
        o.outDir = (dir / "out").string();
        o.sceneDir = dir.string();
        try {
            makeGallery(o);
            ADD_FAILURE() << "accepted: " << c.text;
        } catch (const InputError& e) {
            const std::string m = e.what();
            EXPECT_NE(m.find("figures.json" + std::string(c.where)), std::string::npos) << m;
            EXPECT_NE(m.find(c.what), std::string::npos) << m;
        }
        EXPECT_FALSE(fs::exists(dir / "out" / "index.html")) << "something was written for a bad manifest";
    }
    fs::remove_all(dir);
}

TEST_F(Gallery, TheDirectionalDiffuserIsBrighterInItsDirection) {  // 10-19, 10-20
    // The same tile, light at 45° from the left, seen at 50° from N on the light's side (V1),
    // from above (V2) and at 50° on the far side (V3), where R points. Red channel at the tile's
    // centre. The light: Id = Is = 1.35. Perfect diffuser: Kd·Id·cos 45° = 0.6 · 1.35 · 0.7071
    // = 0.5728 → 146.1, from everywhere. Directional diffuser, Id·(Kd·(N·L) + Ks·(R·V)²), Kd = 0.3,
    // Ks = 0.4243:
    //   V1: R·V = cos 95° < 0           → 1.35 · 0.3 · 0.7071                 = 0.2864 → 73.0
    //   V2: R·V = cos 45°, squared 0.5  → 1.35 · (0.2121 + 0.4243 · 0.5)      = 0.5728 → 146.1
    //   V3: R·V = cos 5°, squared 0.9924 → 1.35 · (0.2121 + 0.4243 · 0.9924)  = 0.8548 → 218.0
    const auto p = panels("10-19");
    ASSERT_GE(p.size(), 6u);
    auto centre = [](const Panel& q) {
        double s = 0;
        for (int j = -8; j < 8; ++j)
            for (int i = -8; i < 8; ++i) s += q.px(q.w / 2 + i, q.h / 2 + j)[0];
        return s / 256.0;
    };
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(centre(p[k]), 146.1, 3.0) << "perfect diffuser, view " << k;
    EXPECT_NEAR(centre(p[3]), 73.0, 4.0);   // V1: dimmer, the lobe points away
    EXPECT_NEAR(centre(p[4]), 146.1, 3.0);  // V2: chosen equal seen from above
    EXPECT_NEAR(centre(p[5]), 218.0, 5.0);  // V3: brighter in the direction it scatters into
}

TEST_F(Gallery, TheSpotlightSweepsShowCutoffAndExponentApart) {  // 10-11, 10-12
    const auto p = panels("10-11");
    ASSERT_EQ(p.size(), 8u);  // positional, directional, cutoff 15°/30°/45°, exponent 2/10/40
    // Cutoff 15°, 30°, 45° over a floor 2.2 below: the lit disc's radius 2.2·tan(cutoff) = 0.59,
    // 1.27, 2.2, so its area grows about 4.6× and then 3×.
    EXPECT_GT(p[3].count(60), 3 * p[2].count(60));
    EXPECT_GT(p[4].count(60), 2 * p[3].count(60));
    // The exponent concentrates the light: fewer pixels within half the peak as n grows.
    auto half = [](const Panel& q) { return q.count(q.max() / 2); };
    EXPECT_GT(half(p[5]), 2 * half(p[6]));
    EXPECT_GT(half(p[6]), 2 * half(p[7]));
}

TEST_F(Gallery, MetalsStandOutFromTheirBackground) {  // 10-microfacet, 10-roughness
    // The metal's body is seen: its pixels are on average well apart from the background (the
    // panel's corner) in brightness, darker or lighter, and away from its highlights it keeps
    // the metal's hue (red above blue for copper and gold).
    for (const char* n : {"10-microfacet", "10-roughness"}) {
        for (const Panel& q : panels(n)) {
            double r = 0, b = 0, apart = 0;
            int count = 0;
            const unsigned char* bg = q.px(1, 1);
            const int bgR = bg[0], bgG = bg[1], bgB = bg[2];
            for (int j = 0; j < q.h; ++j)
                for (int i = 0; i < q.w; ++i) {
                    const unsigned char* c = q.px(i, j);
                    if (std::abs(c[0] - bgR) + std::abs(c[1] - bgG) + std::abs(c[2] - bgB) <= 6) continue;  // background
                    if (c[0] > 230 && c[1] > 230) continue;                                               // a highlight's core
                    r += c[0], b += c[2], apart += std::abs(c[0] + c[1] + c[2] - bgR - bgG - bgB) / 3.0, ++count;
                }
            ASSERT_GT(count, q.w * q.h / 5) << n;
            EXPECT_GT(apart / count, 15.0) << n << ": the body is lost in the background";  // 6 % of the range
            EXPECT_GT(r, 1.5 * b) << n << ": the metal's colour is lost";
        }
    }
}

namespace {

std::string readFile(const fs::path& file) {
    std::ifstream in(file);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

fs::path freshDir(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    return dir;
}

}  // namespace

TEST(GalleryLanguages, OneLanguageAlone) {
    // --language ko (GalleryOptions::languages): the Korean images alone and a Korean
    // index.html, linking no other page; --language en: the English alone, index.html English.
    for (const Language language : {Language::Korean, Language::English}) {
        const fs::path dir = freshDir("shadelab_gallery_one_language");
        GalleryOptions o;
        o.outDir = dir.string();
        o.sceneDir = std::string(SHADELAB_SOURCE_DIR) + "/scenes/gallery";
        o.only = {"10-42"};
        o.languages = {language};
        const GalleryResult r = makeGallery(o);
        const bool ko = language == Language::Korean;
        EXPECT_EQ(r.files, (std::vector<std::string>{ko ? "fig10-42.ko.png" : "fig10-42.png", "gallery.json", "index.html"}));
        const std::string html = readFile(dir / "index.html");
        EXPECT_NE(html.find(ko ? "<html lang=\"ko\">" : "<html lang=\"en\">"), std::string::npos);
        EXPECT_EQ(html.find("index.en.html"), std::string::npos);
        EXPECT_EQ(html.find("class=\"languages\""), std::string::npos);
        const json g = json::parse(readFile(dir / "gallery.json"));
        EXPECT_EQ(g["languages"], json::array({i18n::languageCode(language)}));
        EXPECT_EQ(g["figures"][0]["file"], ko ? "fig10-42.ko.png" : "fig10-42.png");
        fs::remove_all(dir);
    }
}

TEST(GalleryLanguages, TheViewersDrawingOfOneFigure) {
    // The viewer draws a figure of a group by makeGallery of its number and reads
    // figureFileName(number, language): both are there, each in its language.
    const fs::path dir = freshDir("shadelab_gallery_viewer");
    GalleryOptions o;
    o.outDir = dir.string();
    o.sceneDir = std::string(SHADELAB_SOURCE_DIR) + "/scenes/gallery";
    o.only = {"10-48"};
    makeGallery(o);
    const json g = json::parse(readFile(dir / "gallery.json"));
    for (const Language language : {Language::English, Language::Korean}) {
        const std::string file = figureFileName("10-48", language);
        ASSERT_TRUE(fs::exists(dir / file)) << file;
        for (const auto& s : g["figures"][0]["images"][i18n::languageCode(language)]["singles"])
            if (s["number"] == "10-48") {
                EXPECT_EQ(s["file"], file);
                EXPECT_EQ(s["texts"][0], language == Language::Korean ? "그림 10-48   경계선 법선벡터" : "Figure 10-48   The normals on the edges");
            }
    }
    fs::remove_all(dir);
}

TEST(GalleryLanguages, AManifestWithoutKoreanIsEnglish) {
    // No Korean in the manifest: English images and an English index.html, as ever.
    const fs::path dir = freshDir("shadelab_gallery_english");
    fs::create_directories(dir);
    {
        std::ofstream out(dir / "figures.json");
        out << R"({"title": "Lecture 7", "figures": [{"numbers": ["7-1"], "title": "The mirror", "plots": [{"kind": "diagram", "name": "mirror"}]}]})";
    }
    GalleryOptions o;
    o.outDir = (dir / "out").string();
    o.sceneDir = dir.string();
    const GalleryResult r = makeGallery(o);
    EXPECT_EQ(r.files, (std::vector<std::string>{"fig7-01.png", "gallery.json", "index.html"}));
    const std::string html = readFile(dir / "out" / "index.html");
    EXPECT_NE(html.find("<html lang=\"en\">"), std::string::npos);
    EXPECT_NE(html.find("<h1>Lecture 7</h1>"), std::string::npos);
    EXPECT_EQ(html.find("한국어"), std::string::npos);
    const json g = json::parse(readFile(dir / "out" / "gallery.json"));
    EXPECT_EQ(g["languages"], json::array({"en"}));
    EXPECT_EQ(g["figures"][0]["images"]["en"]["texts"][0], "Figure 7-1   The mirror");
    fs::remove_all(dir);
}

TEST(GalleryLanguages, ACaptionThatRepeatsTheTitleIsShownOnce) {
    // The Korean caption is the title again, the English one a sentence of its own: the Korean
    // page shows the title alone, the English page the title and the caption.
    const fs::path dir = freshDir("shadelab_gallery_caption");
    fs::create_directories(dir);
    {
        std::ofstream out(dir / "figures.json");
        out << R"({"figures": [{"numbers": ["7-1"], "title": "The mirror", "title_ko": "거울",
                   "caption_en": "The angle of incidence equals the angle of reflection.", "caption_ko": "거울",
                   "plots": [{"kind": "diagram", "name": "mirror"}]}]})";
    }
    GalleryOptions o;
    o.outDir = (dir / "out").string();
    o.sceneDir = dir.string();
    makeGallery(o);
    auto captions = [](const std::string& html) {
        int n = 0;
        for (std::size_t at = 0; (at = html.find("class=\"caption\"", at)) != std::string::npos; ++at) ++n;
        return n;
    };
    EXPECT_EQ(captions(readFile(dir / "out" / "index.html")), 0);
    const std::string en = readFile(dir / "out" / "index.en.html");
    EXPECT_EQ(captions(en), 1);
    EXPECT_NE(en.find("The angle of incidence equals the angle of reflection."), std::string::npos);
    fs::remove_all(dir);
}

namespace {

// The rows of a box of an image that have ink (a pixel darker than `below`): the first and the
// last, or {-1, -1} where none has.
std::pair<int, int> inkRows(const Loaded& png, int x, int y, int w, int h, double below = 160) {
    int first = -1, last = -1;
    for (int j = std::max(0, y); j < std::min(png.h, y + h); ++j)
        for (int i = std::max(0, x); i < std::min(png.w, x + w); ++i)
            if (png.lum(i, j) < below) {
                if (first < 0) first = j;
                last = j;
                break;
            }
    return {first, last};
}

// Every image of the gallery, each language's figures and their singles.
std::vector<std::string> everyImage(const json& manifest) {
    std::vector<std::string> files;
    for (const auto& f : manifest["figures"])
        for (const char* language : {"ko", "en"}) {
            files.push_back(f["images"][language]["file"]);
            for (const auto& s : f["images"][language]["singles"]) files.push_back(s["file"]);
        }
    return files;
}

}  // namespace

TEST_F(Gallery, LabelsReadOnAProjector) {
    // The labels under the cells are 20 px by default and the figure numbers under them 10/12 of
    // that: measured on the pixels, the ink of a label's first line (a Hangul syllable is
    // 0.85–0.9 of the size, a capital or a digit of DejaVu Sans 0.73, "(" and "g" more) is at
    // least 14 px tall, of a label of small letters alone ("sum": DejaVu's x-height, 0.55) at
    // least 10 px, of a number ("그림 10-5", "Figure 10-5": its digits' 0.73) at least 11 px. At
    // the old 12 px labels and 10 px numbers they measured 11 (about 7 for "sum") and about 8.
    int labels = 0, numbers = 0;
    for (const auto& f : manifest_["figures"])
        for (const char* language : {"ko", "en"}) {
            const json& img = f["images"][language];
            const Loaded png = load(dir_ / img["file"].get<std::string>());
            for (const auto& p : img["panels"]) {
                const double size = p["label_at"][3];
                EXPECT_GE(size, 20.0) << img["file"];
                const int x = p["label_at"][0], w = p["label_at"][2];
                const int y = static_cast<int>(std::floor(p["label_at"][1].get<double>()));
                const auto [top, bottom] = inkRows(png, x, y, w, static_cast<int>(size * 1.2));
                ASSERT_GE(top, 0) << img["file"] << ": no ink for the label “" << p["label"] << "”";
                const std::string label = p["label"];
                const bool tall = std::any_of(label.begin(), label.end(), [](char ch) {
                    return (ch & 0x80) || std::isupper(static_cast<unsigned char>(ch)) || std::isdigit(static_cast<unsigned char>(ch)) ||
                           std::string("bdfhiklt()").find(ch) != std::string::npos;
                });
                EXPECT_GE(bottom - top + 1, tall ? 14 : 10) << img["file"] << ": the label “" << label << "”";
                ++labels;
                if (!p.contains("number_at")) continue;
                const double nsize = p["number_at"][3];
                EXPECT_GE(nsize, 16.0) << img["file"];
                const int ny = static_cast<int>(std::floor(p["number_at"][1].get<double>()));
                const auto [ntop, nbottom] = inkRows(png, x, ny, w, static_cast<int>(nsize * 1.2), 200);  // the number is grey
                ASSERT_GE(ntop, 0) << img["file"] << ": no ink for the number under “" << p["label"] << "”";
                EXPECT_GE(nbottom - ntop + 1, 11) << img["file"] << ": the number under “" << p["label"] << "”";
                ++numbers;
            }
        }
    EXPECT_GT(labels, 200);
    EXPECT_GT(numbers, 60);  // under the cells of the images of several numbers
}

TEST_F(Gallery, NoTextTouchesTheImageEdge) {
    // Nothing is cut at an edge: every image's outer 4 px are paper on all four sides (a label
    // that wrapped past the bottom, a heading past the right, would put ink there).
    int checked = 0;
    for (const std::string& file : everyImage(manifest_)) {
        const Loaded png = load(dir_ / file);
        int ink = 0;
        for (int j = 0; j < png.h; ++j)
            for (int i = 0; i < png.w; ++i)
                if ((i < 4 || j < 4 || i >= png.w - 4 || j >= png.h - 4) && png.lum(i, j) < 250) ++ink;
        EXPECT_EQ(ink, 0) << file << ": ink at the edge";
        ++checked;
    }
    EXPECT_GT(checked, 100);
}

TEST(GalleryCanvas, AWordTooWideIsSetSmallerNotCut) {
    // A word wider than its box is not broken into pieces or left sticking out: the text is
    // set smaller until it fits. At 24 px "Supercalifragilistic" is some 280 px wide; in a box
    // of 120 px on a canvas of 200 no ink lies right of 120, and it stays on one line.
    gallery::Canvas c(200, 60, Rgb(1.0f));
    const double h = c.text("Supercalifragilistic", 0, 0, 120, 24, Rgb(0.0f));
    EXPECT_LT(h, 24 * 1.5) << "one line";
    EXPECT_LT(c.fittedSize("Supercalifragilistic", 120, 24), 14.0);
    EXPECT_GT(c.fittedSize("Supercalifragilistic", 120, 24), 8.0);
    EXPECT_EQ(c.fittedSize("Super", 120, 24), 24.0);
    const Image img = c.toImage();
    int right = 0, left = 0;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            if (img.pixel(x, y)[0] < 128) ++(x > 120 ? right : left);
    EXPECT_EQ(right, 0);
    EXPECT_GT(left, 50);
}

TEST(GalleryCanvas, AZoomedCanvasDrawsItsWordsLarger) {
    // The plots and diagrams are drawn in the manifest's units on a canvas zoomed to the
    // cell: a capital H of 10 units is 0.73 · 10 ≈ 7 px tall at zoom 1, ≈ 10 px at zoom 1.4.
    auto capHeight = [](double zoom) {
        gallery::Canvas c(100, 60, Rgb(1.0f), zoom);
        c.text("H", 5, 5, 60, 10, Rgb(0.0f));
        const Image img = c.toImage();
        int first = -1, last = -1;
        for (int y = 0; y < img.height; ++y)
            for (int x = 0; x < img.width; ++x)
                if (img.pixel(x, y)[0] < 128) {
                    if (first < 0) first = y;
                    last = y;
                }
        return last - first + 1;
    };
    EXPECT_NEAR(capHeight(1.0), 7, 1);
    EXPECT_NEAR(capHeight(1.4), 10, 1);
}

TEST(GalleryLanguages, NoTitleLeavesTheHeadingOut) {
    // --no-title (GalleryOptions::title = false): the same cells, without the heading's rows
    // above them: the image is shorter by them, its first ink is the first cell's frame at the
    // top margin, and the heading is not among the texts drawn (the labels and numbers are).
    const fs::path dir = freshDir("shadelab_gallery_no_title");
    GalleryOptions o;
    o.sceneDir = std::string(SHADELAB_SOURCE_DIR) + "/scenes/gallery";
    o.only = {"10-39"};  // a group: its cells have their numbers under them either way
    o.outDir = (dir / "with").string();
    makeGallery(o);
    o.title = false;
    o.outDir = (dir / "without").string();
    makeGallery(o);
    for (const char* language : {"en", "ko"}) {
        const json with = json::parse(readFile(dir / "with" / "gallery.json"))["figures"][0]["images"][language];
        const json without = json::parse(readFile(dir / "without" / "gallery.json"))["figures"][0]["images"][language];
        const int cellTop = without["panels"][0]["rect"][1], headed = with["panels"][0]["rect"][1];
        EXPECT_GT(headed - cellTop, 30) << "the heading's rows";
        EXPECT_EQ(with["height"].get<int>() - without["height"].get<int>(), headed - cellTop);
        const Loaded png = load(dir / "without" / without["file"].get<std::string>());
        EXPECT_EQ(inkRows(png, 0, 0, png.w, png.h, 250).first, cellTop - 1) << language;
        const std::string heading = with["texts"][0];
        EXPECT_NE(heading.find("10-39"), std::string::npos);
        for (const auto& t : without["texts"]) EXPECT_NE(t.get<std::string>(), heading);
        EXPECT_EQ(without["texts"][0], without["panels"][0]["label"]);
        // One number's image says its number in its heading alone; without the heading, under
        // each cell.
        const json single = json::parse(readFile(dir / "with" / "gallery.json"))["figures"][0]["images"][language]["singles"][0];
        const json bare = json::parse(readFile(dir / "without" / "gallery.json"))["figures"][0]["images"][language]["singles"][0];
        EXPECT_FALSE(single["panels"][0].contains("number_at"));
        EXPECT_TRUE(bare["panels"][0].contains("number_at"));
    }
    fs::remove_all(dir);
}

TEST_F(Gallery, EveryNumberHasItsAnchorAndTheAbsentOnesAreSaid) {
    // Both pages: an anchor for each number of the chapter, "#fig10-07" too where 10-7 is drawn
    // in fig10-06-08 (which keeps its own); where 10-36 and 10-43 would be, a line in the page's
    // language that the chapter has none, between the figures before and after.
    for (const char* language : {"ko", "en"}) {
        const std::string html = page(language);
        for (int k = 1; k <= 50; ++k) {
            const std::string id = fmt::format("id=\"fig10-{:02}\"", k);
            const std::size_t at = html.find(id);
            ASSERT_NE(at, std::string::npos) << language << ": no anchor for 10-" << k;
            EXPECT_EQ(html.find(id, at + 1), std::string::npos) << language << ": two anchors for 10-" << k;
            const bool absent = k == 36 || k == 43;
            if (absent) EXPECT_EQ(html.compare(html.rfind('<', at), 17, "<p class=\"absent\""), 0) << language << " 10-" << k;
            else EXPECT_NE(html.compare(html.rfind('<', at), 17, "<p class=\"absent\""), 0) << language << " 10-" << k;
        }
        EXPECT_NE(html.find("id=\"fig10-06-08\""), std::string::npos);
        for (const auto& [n, prev, next] : {std::tuple{"10-36", "10-35", "10-37"}, std::tuple{"10-43", "10-42", "10-44"}}) {
            const std::string line = std::string(language) == "ko" ? fmt::format("이 장에는 그림 {}이 없다. 그림 번호가 {}에서 {}로 건너뛴다.", n, prev, next)
                                                                  : fmt::format("The chapter has no Figure {}: its numbering goes from {} to {}.", n, prev, next);
            const std::size_t at = html.find(line);
            ASSERT_NE(at, std::string::npos) << language << ": " << line;
            EXPECT_LT(html.find(fmt::format("id=\"fig{}\"", gallery::padded(prev))), at);
            EXPECT_GT(html.find(fmt::format("id=\"fig{}\"", gallery::padded(next))), at);
        }
    }
}

TEST_F(Gallery, TheInsetMagnifiesTheHighlightPixelForPixel) {  // 10-6 … 10-8
    // gallery.json says which square of each panel the inset shows, where, and how many times
    // larger; inside its frame (and above its "× 5") every pixel is the square's pixel under it,
    // nearest, as the renderer made it: the square's inside is not drawn over.
    const json& inset = figure("10-8")["data"]["inset"];
    const int sx = inset["square"][0], sy = inset["square"][1], side = inset["square"][2];
    const int ix = inset["at"][0], iy = inset["at"][1], big = inset["at"][2];
    ASSERT_EQ(inset["zoom"].get<int>(), 5);
    ASSERT_GT(big, side);
    const auto p = panels("10-8");
    ASSERT_EQ(p.size(), 4u);
    for (const Panel& q : p) {
        int differ = 0, checked = 0;
        for (int y = 3; y < big * 2 / 3; ++y)
            for (int x = 3; x < big - 3; ++x) {
                const int u = sx + x * side / big, v = sy + y * side / big;
                if (u < sx + 2 || v < sy + 2 || u >= sx + side - 2 || v >= sy + side - 2) continue;  // the square's frame
                const unsigned char *a = q.px(ix + x, iy + y), *b = q.px(u, v);
                differ += a[0] != b[0] || a[1] != b[1] || a[2] != b[2];
                ++checked;
            }
        EXPECT_GT(checked, big * big / 3);
        EXPECT_EQ(differ, 0);
    }
}

// `shadelab gallery --tour`: a page a language with each step's text, task and question, and a
// picture a step — a split's panes side by side, each its own setting.
TEST(GalleryTour, ATourPrintsAPageALanguageAndAPictureAStep) {
    const fs::path dir = fs::temp_directory_path() / ("shadelab_tour_print_" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string src = SHADELAB_SOURCE_DIR;
    // A two-step tour: the three-step example's shininess step, and a split of the shading methods.
    std::ofstream(dir / "t.json") << R"({"tour": "t", "title": {"en": "Two steps", "ko": "두 단계"},
      "sections": [{"id": "10.3", "en": "Shading", "ko": "음영"}],
      "steps": [
        {"id": "one", "section": "10.3", "title": {"en": "One sphere", "ko": "구 하나"}, "text": {"en": "n = 20", "ko": "광택계수 n = 20"},
         "scene": ")" << src << R"(/scenes/gallery/coefficients.json", "set": ["materials.m.shininess=20"],
         "task": {"text": {"en": "Make n 80.", "ko": "n을 80으로."}, "hint": {"en": "Four times.", "ko": "네 배."},
                  "done": {"en": "Half as wide.", "ko": "폭이 절반."}, "when": [{"scene": "materials.m.shininess", ">=": 80}],
                  "show_me": {"set": ["materials.m.shininess=80"]}}},
        {"id": "three", "section": "10.3", "title": {"en": "Three shadings", "ko": "음영방법 셋"}, "text": {"en": "Flat, Gouraud, Phong.", "ko": "플랫, 구로, 퐁."},
         "scene": ")" << src << R"(/scenes/shading.json", "split": "flat gouraud phong",
         "question": {"text": {"en": "Which?", "ko": "어느 것?"}, "answer": {"en": "Phong.", "ko": "퐁."},
                      "when": [{"probe": "hit", "==": true}], "show_me": {"click": [0.5, 0.5]}}}]})";
    TourPrintOptions o;
    o.tour = (dir / "t.json").string();
    o.outDir = (dir / "out").string();
    o.galleryDir = src + "/scenes/gallery";
    o.width = 960;
    const GalleryResult r = printTour(o);
    EXPECT_EQ(r.files.size(), 4u);  // two pictures, two pages
    const auto slurp = [](const fs::path& p) {
        std::ifstream in(p);
        return std::string((std::istreambuf_iterator<char>(in)), {});
    };
    const std::string ko = slurp(dir / "out/index.html"), en = slurp(dir / "out/index.en.html");
    for (const char* s : {"구 하나", "음영방법 셋", "n을 80으로.", "materials.m.shininess=80", "어느 것?", "<details>"}) EXPECT_NE(ko.find(s), std::string::npos) << s;
    for (const char* s : {"One sphere", "Three shadings", "Make n 80.", "Which?"}) EXPECT_NE(en.find(s), std::string::npos) << s;
    // One pane: 640 wide (no wider than a page's column) at the scene's 4:3.
    const shadelab::test::Png one = shadelab::test::loadPng(dir / "out/step01-one.png");
    EXPECT_EQ(one.w, 640);
    EXPECT_EQ(one.h, 480);
    // Three panes of (960 − 2·6)/3 = 316 pixels, 6-pixel white gaps between them; the flat pane's
    // sphere is another image than the Phong pane's.
    const shadelab::test::Png three = shadelab::test::loadPng(dir / "out/step02-three.png");
    ASSERT_EQ(three.w, 3 * 316 + 2 * 6);
    for (int y = 0; y < three.h; y += 17)
        for (int k = 0; k < 3; ++k) EXPECT_EQ(three.px(316 + 2, y)[k], 255);
    long long differ = 0;
    for (int y = 0; y < three.h; ++y)
        for (int x = 0; x < 316; ++x) differ += std::abs(int(three.px(x, y)[0]) - int(three.px(x + 2 * (316 + 6), y)[0]));
    EXPECT_GT(differ, 1000);
    fs::remove_all(dir);
}

// Each figure's GL program (code/<stem>.c, linked from the page) is what the command written at its
// top writes, byte for byte; a figure that opens on its dark panel links the first lit one's.
TEST_F(Gallery, EachFiguresProgramIsWhatItsCommandWrites) {
    if (!SHADELAB_TESTS_WITH_GL) GTEST_SKIP() << "built without the GL backends: no programs";
    const fs::path tmp = fs::temp_directory_path() / ("shadelab_gallery_code_" + std::to_string(::getpid()));
    fs::create_directories(tmp);
    for (const char* number : {"10-2", "10-34", "10-37"}) {
        SCOPED_TRACE(number);
        const json& program = figure(number)["images"]["en"]["program"];
        ASSERT_TRUE(program.is_object());
        const fs::path file = dir_ / program["file"].get<std::string>();
        std::ifstream in(file);
        std::stringstream ss;
        ss << in.rdbuf();
        const std::string text = ss.str();
        const std::string tag = " * Made by: shadelab ";
        const std::size_t at = text.find(tag);
        ASSERT_NE(at, std::string::npos) << file;
        std::string args = text.substr(at + tag.size(), text.find('\n', at) - at - tag.size());
        args = args.substr(0, args.rfind(" -o "));
        const fs::path again = tmp / file.filename();
        const auto r = shadelab::test::runCommand(std::string("cd ") + SHADELAB_SOURCE_DIR + " && " + SHADELAB_BINARY + " " + args +
                                                  " --no-warnings -o " + again.string());
        ASSERT_EQ(r.code, 0) << args << ": " << r.out;
        std::ifstream in2(again);
        std::stringstream ss2;
        ss2 << in2.rdbuf();
        EXPECT_TRUE(ss2.str() == text) << args << " writes another program than " << file;
    }
    EXPECT_EQ(figure("10-2")["images"]["en"]["program"]["label"], "(b) light: the light on");
    fs::remove_all(tmp);
}
