// The gallery: every figure file is written at the size gallery.json gives, the page links
// them all, and each figure makes its point on its pixels.
#include <gtest/gtest.h>

#include <cstdlib>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <unistd.h>

#include <nlohmann/json.hpp>
#include "test_util.h"

#include <shadelab/gallery.h>
#include <shadelab/image.h>

using namespace shadelab;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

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
    std::ifstream in(dir_ / "index.html");
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string html = ss.str();
    int images = 0;
    for (const auto& f : manifest_["figures"]) {
        std::vector<std::pair<std::string, std::pair<int, int>>> files{
            {f["file"], {f["data"]["width"], f["data"]["height"]}}};
        for (const auto& s : f["singles"]) files.push_back({s["file"], {s["width"], s["height"]}});
        for (const auto& [file, size] : files) {
            const Loaded l = load(dir_ / file);
            EXPECT_EQ(l.w, size.first) << file;
            EXPECT_EQ(l.h, size.second) << file;
            EXPECT_NE(html.find("\"" + file + "\""), std::string::npos) << file << " is not linked from index.html";
            ++images;
        }
    }
    // Every figure number the issue lists has its own file.
    for (const char* n : {"05", "06", "07", "08", "09", "10", "11", "12", "13", "14", "17", "18", "19", "20", "21", "23", "24",
                          "26", "28", "29", "30", "31", "32", "33", "34", "35", "37", "38", "39", "40", "41", "44", "45",
                          "46", "47", "48", "49", "50", "51"})
        EXPECT_TRUE(fs::exists(dir_ / (std::string("fig10-") + n + ".png"))) << n;
    EXPECT_TRUE(fs::exists(dir_ / "fig10-microfacet.png"));
    EXPECT_TRUE(fs::exists(dir_ / "fig10-roughness.png"));
    EXPECT_GT(images, 40);
}

TEST_F(Gallery, AmbientPanelsBrightenLeftToRight) {  // 10-17 and 10-18
    for (const char* n : {"10-17", "10-18"}) {
        const auto p = panels(n);
        ASSERT_EQ(p.size(), 4u);
        for (std::size_t i = 1; i < p.size(); ++i) EXPECT_GT(p[i].mean(), p[i - 1].mean() + 1.0) << n << " panel " << i;
    }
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
    // Far from the light (a corner of the floor, D ≈ 2.4): 1/D (10-31) brightest, the mixed
    // setting (10-30) next, 1/D² (10-29) darkest; all equal (saturated) under the light.
    const auto p = panels("10-29");
    ASSERT_GE(p.size(), 3u);
    auto far = [&](const Panel& q) { return q.lum(30, 30); };
    EXPECT_GT(far(p[2]), far(p[1]) + 2.0);
    EXPECT_GT(far(p[1]), far(p[0]) + 2.0);
    for (int k = 0; k < 3; ++k) EXPECT_GT(p[k].lum(p[k].w / 2, p[k].h / 2), 250.0);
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
    // spread linearly over the faces about it (measured: 446 pixels above 200, 1,584 above 150
    // at 300 × 225), Phong a small round one (202 and 408).
    for (const char* number : {"10-50", "10-51"}) {
        const auto p = panels(number);
        ASSERT_GE(p.size(), 2u) << number;
        const Panel& gouraud = p[p.size() - 2];
        const Panel& phong = p[p.size() - 1];
        EXPECT_GT(gouraud.count(200), 150) << number << ": Gouraud's panel has no highlight";
        EXPECT_GT(phong.count(200), 60) << number;
        EXPECT_GT(gouraud.count(150), 2 * phong.count(150)) << number << ": Gouraud's highlight is not the larger";
    }
}

TEST_F(Gallery, CoefficientSweepsGoTheRightWay) {
    const auto kd = panels("10-32"), ks = panels("10-33"), n = panels("10-34"), n2 = panels("10-28");
    EXPECT_LT(kd[0].mean(), kd[1].mean());
    EXPECT_LT(kd[1].mean(), kd[2].mean());
    EXPECT_LT(ks[0].count(220), ks[1].count(220) + 1);
    EXPECT_EQ(ks[0].count(240), 0);     // Ks = 0: no highlight
    EXPECT_GT(ks[2].count(220), 10);    // Ks = 0.8: a highlight
    EXPECT_GT(n[0].count(180), n[1].count(180));  // the highlight shrinks as n grows
    EXPECT_GT(n[1].count(180), n[2].count(180));
    EXPECT_GT(n2[0].count(150), n2[3].count(150));
}

TEST_F(Gallery, ComponentsAddUp) {  // 10-35: the sum panel is the sum of the other three
    const auto p = panels("10-35");
    ASSERT_EQ(p.size(), 4u);
    int checked = 0, off = 0;
    for (int j = 0; j < p[0].h; j += 3)
        for (int i = 0; i < p[0].w; i += 3)
            for (int c = 0; c < 3; ++c) {
                const int sum = p[0].px(i, j)[c] + p[1].px(i, j)[c] + p[2].px(i, j)[c];
                if (sum >= 250) continue;  // clamped
                ++checked;
                off += std::abs(sum - p[3].px(i, j)[c]) > 2;  // each panel rounds once
            }
    EXPECT_GT(checked, 2000);
    EXPECT_EQ(off, 0);
}

TEST_F(Gallery, BlueLightLeavesOnlyTheBlueChannel) {  // 10-13
    const auto p = panels("10-13");
    ASSERT_GE(p.size(), 5u);  // white light, blue light, and the R, G, B channels of the latter
    double r = 0, g = 0, b = 0;
    for (int j = 0; j < p[1].h; ++j)
        for (int i = 0; i < p[1].w; ++i) {
            r += p[1].px(i, j)[0];
            g += p[1].px(i, j)[1];
            b += p[1].px(i, j)[2];
        }
    EXPECT_GT(b, 20.0 * (r + g + 1.0) / 2.0);
    EXPECT_GT(p[4].mean(), p[2].mean() + 5.0);  // the B channel panel has the picture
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
    ASSERT_EQ(p.size(), 3u);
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
