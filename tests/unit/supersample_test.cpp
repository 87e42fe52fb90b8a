// render.supersample's box filter, by hand (shadelab/supersample.h).
#include <gtest/gtest.h>

#include <shadelab/error.h>
#include <shadelab/supersample.h>

#include <array>
#include <cstdint>
#include <tuple>

using namespace shadelab;

TEST(Supersample, LinearIsTheMeanOfTheBytesRoundedHalfUp) {
    auto mean = [](std::initializer_list<std::uint8_t> v) { return boxFilterValue(v.begin(), static_cast<int>(v.size()), Encoding::Linear); };
    // (0 + 255 + 255 + 255 + ⌊4/2⌋) / 4 = 767 / 4 = 191 (191.25 → 191).
    EXPECT_EQ(mean({0, 255, 255, 255}), 191);
    // (0 + 0 + 1 + 1 + 2) / 4 = 1: a mean of 0.5 rounds up.
    EXPECT_EQ(mean({0, 0, 1, 1}), 1);
    // (0 + 0 + 0 + 1 + 2) / 4 = 0: 0.25 rounds down.
    EXPECT_EQ(mean({0, 0, 0, 1}), 0);
    // k = 3: (9·100 + 1 + ⌊9/2⌋) / 9 = 905 / 9 = 100 (100.11).
    EXPECT_EQ(mean({100, 100, 100, 100, 101, 100, 100, 100, 100}), 100);
    // (128 + 0 + 1) / 2 = 64.
    EXPECT_EQ(mean({128, 0}), 64);
}

TEST(Supersample, SrgbDecodesAveragesAndEncodes) {
    auto mean = [](std::initializer_list<std::uint8_t> v) { return boxFilterValue(v.begin(), static_cast<int>(v.size()), Encoding::Srgb); };
    // 0 and 255 are 0 and 1 linear; their mean 0.5 encodes as 1.055·0.5^(1/2.4) − 0.055 = 0.73536,
    // ·255 = 187.52 → 188 (the linear mean of the bytes would be 128).
    EXPECT_EQ(mean({0, 255}), 188);
    EXPECT_EQ(mean({0, 0, 255, 255}), 188);
    // 128 decodes to ((128/255 + 0.055)/1.055)^2.4 = 0.52792^2.4 = 0.21586; the mean with 0 is
    // 0.10793, which encodes as 1.055·0.10793^(1/2.4) − 0.055 = 0.36226, ·255 = 92.38 → 92.
    EXPECT_EQ(mean({128, 0}), 92);
    // 1/4 white: 0.25 → 1.055·0.25^(1/2.4) − 0.055 = 0.53709, ·255 = 136.96 → 137.
    EXPECT_EQ(mean({255, 0, 0, 0}), 137);
    // Equal samples give their own value back, for every byte and every k.
    for (int v = 0; v < 256; ++v)
        for (int n : {4, 9, 64}) {
            std::array<std::uint8_t, 64> same{};
            same.fill(static_cast<std::uint8_t>(v));
            EXPECT_EQ(boxFilterValue(same.data(), n, Encoding::Srgb), v) << v << " × " << n;
            EXPECT_EQ(boxFilterValue(same.data(), n, Encoding::Linear), v) << v << " × " << n;
        }
}

TEST(Supersample, TheSrgbTables) {
    // L[b] = round(2²⁴·dec(b/255)): L[0] = 0, L[255] = 2²⁴; dec(1/255) = 1/255/12.92 = 3.0353e-4 → 5092.32 → 5092.
    EXPECT_EQ(srgbSampleLinear(0), 0u);
    EXPECT_EQ(srgbSampleLinear(255), 16777216u);
    EXPECT_EQ(srgbSampleLinear(1), 5092u);
    // T[1] = round(2²⁴·0.5/255/12.92) = round(2546.16) = 2546.
    EXPECT_EQ(srgbThreshold(0), 0u);
    EXPECT_EQ(srgbThreshold(1), 2546u);
    for (int b = 1; b < 256; ++b) {
        EXPECT_LT(srgbThreshold(static_cast<std::uint8_t>(b)), srgbSampleLinear(static_cast<std::uint8_t>(b)));
        EXPECT_GT(srgbThreshold(static_cast<std::uint8_t>(b)), srgbSampleLinear(static_cast<std::uint8_t>(b - 1)));
    }
}

TEST(Supersample, BoxFilterAveragesEachBlock) {
    // A 4×2 samples image, k = 2: two pixels, each of one 2×2 block, channel by channel.
    Image s(4, 2);
    const std::uint8_t v[2][4] = {{0, 255, 10, 20}, {255, 255, 30, 40}};
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 4; ++x) {
            s.pixel(x, y)[0] = v[y][x];
            s.pixel(x, y)[1] = static_cast<std::uint8_t>(255 - v[y][x]);
            s.pixel(x, y)[2] = 7;
        }
    Image out;
    boxFilter(s, 2, Encoding::Linear, out);
    ASSERT_EQ(out.width, 2);
    ASSERT_EQ(out.height, 1);
    EXPECT_EQ(out.pixel(0, 0)[0], 191);  // (0 + 255 + 255 + 255 + 2) / 4
    EXPECT_EQ(out.pixel(0, 0)[1], 64);   // (255 + 0 + 0 + 0 + 2) / 4 = 257 / 4
    EXPECT_EQ(out.pixel(0, 0)[2], 7);
    EXPECT_EQ(out.pixel(1, 0)[0], 25);   // (10 + 20 + 30 + 40 + 2) / 4 = 102 / 4
}

TEST(Supersample, IdsAreTheCentreSamples) {
    // A 2×1 image at k = 3 (6×3 samples), sample (x, y) numbered 10·y + x: the centre samples are
    // (1, 1) and (4, 1), numbers 11 and 14. At k = 2 (4×2 samples): (1, 1) and (3, 1), 11 and 13.
    for (const auto& [k, want0, want1] : {std::tuple{3, 11u, 14u}, std::tuple{2, 11u, 13u}}) {
        IdBuffers ids;
        for (int y = 0; y < k; ++y)
            for (int x = 0; x < 2 * k; ++x) {
                ids.object.push_back(static_cast<std::uint32_t>(10 * y + x));
                ids.face.push_back(static_cast<std::uint32_t>(100 + 10 * y + x));
            }
        centreSampleIds(ids, 2, 1, k);
        ASSERT_EQ(ids.object.size(), 2u);
        EXPECT_EQ(ids.object[0], want0) << k;
        EXPECT_EQ(ids.object[1], want1) << k;
        EXPECT_EQ(ids.face[1], 100 + want1) << k;
    }
}

TEST(Supersample, TheSamplesSceneAndItsLimits) {
    Scene s;
    s.image.width = 40;
    s.image.height = 30;
    s.render.supersample = 3;
    const Scene big = samplesScene(s);
    EXPECT_EQ(big.image.width, 120);
    EXPECT_EQ(big.image.height, 90);
    EXPECT_EQ(big.render.supersample, 1);
    s.image.width = 3000;  // 3000·6 = 18000 > 16384 a side
    s.render.supersample = 6;
    EXPECT_THROW(samplesScene(s), InputError);
    s.image.width = 40;
    s.render.supersample = 9;
    EXPECT_THROW(checkSupersample(s), InputError);
    s.render.supersample = 0;
    EXPECT_THROW(checkSupersample(s), InputError);
}
