// Texture sampling's definition (host/scene/texture.hpp), against values worked out by hand:
// the wrap of each mode, the bilinear weights, nearest texels, large coordinates.
#include "scene/texture.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace clshade {
namespace {

// A 4 x 2 texture whose texel (x, y) holds (x, y, 10 x + y, 1): every texel is told apart and
// a blend's weights can be read back from its first two channels.
Texture ramp(TextureWrap s = TextureWrap::Repeat, TextureWrap t = TextureWrap::Repeat,
             TextureFilter filter = TextureFilter::Linear) {
    Texture tex;
    tex.width = 4;
    tex.height = 2;
    for (uint32_t y = 0; y < tex.height; ++y)
        for (uint32_t x = 0; x < tex.width; ++x)
            tex.texels.push_back({float(x), float(y), float(10 * x + y), 1.0f});
    tex.wrap_s = s;
    tex.wrap_t = t;
    tex.filter = filter;
    return tex;
}

// Sums of at most four products of small integers and dyadic weights: exact in double.
constexpr double kExact = 0.0;

TEST(TextureWrap, EachModeByHand) {
    // Width 4: index -5 ... 8.
    const uint32_t repeat[] = {3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0};
    const uint32_t clamp[] = {0, 0, 0, 0, 0, 0, 1, 2, 3, 3, 3, 3, 3, 3};
    // Mirrored: 0 1 2 3 | 3 2 1 0 | 0 1 2 3 ..., and to the left -1 -> 0, -2 -> 1, ...
    const uint32_t mirror[] = {3, 3, 2, 1, 0, 0, 1, 2, 3, 3, 2, 1, 0, 0};
    for (int i = -5; i <= 8; ++i) {
        SCOPED_TRACE(i);
        EXPECT_EQ(wrap_texel_index(i, 4, TextureWrap::Repeat), repeat[i + 5]);
        EXPECT_EQ(wrap_texel_index(i, 4, TextureWrap::ClampToEdge), clamp[i + 5]);
        EXPECT_EQ(wrap_texel_index(i, 4, TextureWrap::MirroredRepeat), mirror[i + 5]);
    }
    EXPECT_EQ(wrap_texel_index(-1, 1, TextureWrap::MirroredRepeat), 0u);
}

TEST(TextureSample, TexelCentresGiveTheTexel) {
    const Texture t = ramp();
    for (uint32_t y = 0; y < 2; ++y)
        for (uint32_t x = 0; x < 4; ++x) {
            const glm::dvec4 s = sample_texture(t, {(x + 0.5) / 4.0, (y + 0.5) / 2.0});
            EXPECT_EQ(s, glm::dvec4(t.texel(x, y)));
        }
}

TEST(TextureSample, BilinearWeightsByHand) {
    const Texture t = ramp(TextureWrap::ClampToEdge, TextureWrap::ClampToEdge);
    // u = 0.375: x = 1.5 - 0.5 = 1, exactly texel column 1; v = 0.5: y = 0.5, halfway down.
    glm::dvec4 s = sample_texture(t, {0.375, 0.5});
    EXPECT_NEAR(s.x, 1.0, kExact);
    EXPECT_NEAR(s.y, 0.5, kExact);
    // u = 0.3125: x = 0.75, a quarter of column 0 and three of column 1; v = 0.375:
    // y = 0.25, three quarters of row 0 and one of row 1.
    s = sample_texture(t, {0.3125, 0.375});
    EXPECT_NEAR(s.x, 0.75, kExact);
    EXPECT_NEAR(s.y, 0.25, kExact);
    EXPECT_NEAR(s.z, 10 * 0.75 + 0.25, kExact);
    EXPECT_NEAR(s.w, 1.0, kExact);
}

TEST(TextureSample, RepeatBlendsAcrossTheSeam) {
    const Texture t = ramp();
    // u = 0: x = -0.5, half of column 3 (wrapped from -1) and half of column 0.
    const glm::dvec4 s = sample_texture(t, {0.0, 0.25});
    EXPECT_NEAR(s.x, 1.5, kExact);
    EXPECT_NEAR(s.y, 0.0, kExact);  // v = 0.25: y = 0, row 0 exactly
    // Whole periods change nothing, however large.
    EXPECT_EQ(sample_texture(t, {1e6 + 0.3125, -3.0 + 0.25}), sample_texture(t, {0.3125, 0.25}));
}

TEST(TextureSample, MirroredRepeatReflectsEachOtherPeriod) {
    const Texture t = ramp(TextureWrap::MirroredRepeat, TextureWrap::MirroredRepeat);
    // u = 1.125 mirrors onto u = 0.875 (texel column 3's centre).
    EXPECT_EQ(sample_texture(t, {1.125, 0.25}), sample_texture(t, {0.875, 0.25}));
    EXPECT_NEAR(sample_texture(t, {1.125, 0.25}).x, 3.0, kExact);
    // At u = 0 the blend is of column 0 with its mirror image, column 0: no seam.
    EXPECT_NEAR(sample_texture(t, {0.0, 0.25}).x, 0.0, kExact);
    EXPECT_EQ(sample_texture(t, {-0.3125, 0.25}), sample_texture(t, {0.3125, 0.25}));
    EXPECT_EQ(sample_texture(t, {4e6 + 0.3125, 0.25}), sample_texture(t, {0.3125, 0.25}));
}

TEST(TextureSample, ClampHoldsTheEdgeTexels) {
    const Texture t = ramp(TextureWrap::ClampToEdge, TextureWrap::ClampToEdge);
    EXPECT_EQ(sample_texture(t, {-7.0, -7.0}), glm::dvec4(t.texel(0, 0)));
    EXPECT_EQ(sample_texture(t, {1e30, 1e30}), glm::dvec4(t.texel(3, 1)));
    EXPECT_EQ(sample_texture(t, {0.0, 0.0}), glm::dvec4(t.texel(0, 0)));  // the blend of texel 0 with itself
}

TEST(TextureSample, NearestTakesTheTexelUnderTheCoordinate) {
    const Texture t = ramp(TextureWrap::Repeat, TextureWrap::ClampToEdge, TextureFilter::Nearest);
    EXPECT_EQ(sample_texture(t, {0.26, 0.9}), glm::dvec4(t.texel(1, 1)));
    EXPECT_EQ(sample_texture(t, {0.24, 0.1}), glm::dvec4(t.texel(0, 0)));
    EXPECT_EQ(sample_texture(t, {-0.01, 0.1}), glm::dvec4(t.texel(3, 0)));  // wrapped
    EXPECT_EQ(sample_texture(t, {0.5, 5.0}), glm::dvec4(t.texel(2, 1)));    // clamped
}

// Mip levels: sizes halve rounding down to 1 (OpenGL's), and each texel is the box filter of
// the texels its footprint covers, here by hand on the ramp (texel (x, y) = (x, y, 10x + y)).
TEST(MipLevels, SizesAndBoxFilterByHand) {
    EXPECT_EQ(next_level_size(8), 4u);
    EXPECT_EQ(next_level_size(5), 2u);
    EXPECT_EQ(next_level_size(1), 1u);
    Texture t = ramp();
    build_mip_levels(t);
    ASSERT_EQ(t.levels(), 3u);  // 4 x 2, 2 x 1, 1 x 1
    const TextureLevelView one = t.level(1), two = t.level(2);
    ASSERT_EQ(one.width, 2u);
    ASSERT_EQ(one.height, 1u);
    ASSERT_EQ(two.width, 1u);
    ASSERT_EQ(two.height, 1u);
    // Level 1 texel 0: the mean of (0,0), (1,0), (0,1), (1,1); texel 1 of x = 2, 3.
    EXPECT_EQ(one.texel(0, 0), glm::vec4(0.5f, 0.5f, 5.5f, 1.0f));
    EXPECT_EQ(one.texel(1, 0), glm::vec4(2.5f, 0.5f, 25.5f, 1.0f));
    EXPECT_EQ(two.texel(0, 0), glm::vec4(1.5f, 0.5f, 15.5f, 1.0f));
}

TEST(MipLevels, OddSizesWeighTheTexelsEachFootprintCovers) {
    // 5 x 1 to 2 x 1: texel 0 covers [0, 2.5) of the five, so 0.4 t0 + 0.4 t1 + 0.2 t2;
    // texel 1 covers [2.5, 5): 0.2 t2 + 0.4 t3 + 0.4 t4. Then 2 x 1 to 1 x 1: the mean.
    Texture t;
    t.width = 5, t.height = 1;
    for (int x = 0; x < 5; ++x) t.texels.push_back({float(x * x), 1.0f, 0.0f, 1.0f});  // 0 1 4 9 16
    build_mip_levels(t);
    ASSERT_EQ(t.levels(), 3u);
    EXPECT_FLOAT_EQ(t.level(1).texel(0, 0).x, 0.4f * 0 + 0.4f * 1 + 0.2f * 4);   // 1.2
    EXPECT_FLOAT_EQ(t.level(1).texel(1, 0).x, 0.2f * 4 + 0.4f * 9 + 0.4f * 16);  // 10.8
    EXPECT_FLOAT_EQ(t.level(2).texel(0, 0).x, 6.0f);                             // the mean of all 5
    EXPECT_EQ(t.level(1).texel(1, 0).y, 1.0f);                                   // weights sum to 1
    // 3 x 3 to 1 x 1: the mean of the nine.
    Texture square;
    square.width = square.height = 3;
    for (int k = 0; k < 9; ++k) square.texels.push_back({float(k), 0.0f, 0.0f, 1.0f});
    build_mip_levels(square);
    ASSERT_EQ(square.levels(), 2u);
    EXPECT_FLOAT_EQ(square.level(1).texel(0, 0).x, 4.0f);
}

// The level of detail: log2 of the longer footprint axis in level-0 texels.
TEST(MipLevels, LevelOfDetailByHand) {
    Texture t = ramp();  // 4 x 2
    // du = 1/2 across (2 texels of 4), dv = 1/2 down (1 texel of 2): the longer is 2, lambda 1.
    EXPECT_DOUBLE_EQ(texture_lod(t, {0.5, 0.0}, {0.0, 0.5}), 1.0);
    // A diagonal step (3/4, 1/2) is (3, 1) texels: lambda = log2(sqrt(10)).
    EXPECT_DOUBLE_EQ(texture_lod(t, {0.75, 0.5}, {0.0, 0.0}), 0.5 * std::log2(10.0));
    EXPECT_EQ(texture_lod(t, {0.0, 0.0}, {0.0, 0.0}), -INFINITY);  // no footprint
}

// Which level each rule samples at which lambda (OpenGL 4.6, 8.14.3), on a texture whose
// levels hold 0, 1, 2, ... in every texel, so the sample is the level (or the blend) itself.
TEST(MipLevels, LevelSelectionByHand) {
    Texture t;
    t.width = 8, t.height = 8;  // levels 8, 4, 2, 1: four
    t.texels.assign(64, glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
    build_mip_levels(t);
    ASSERT_EQ(t.levels(), 4u);
    for (uint32_t k = 1; k < t.levels(); ++k)
        for (glm::vec4& texel : t.mips[k - 1].texels) texel = glm::vec4(float(k), 0.0f, 0.0f, 1.0f);
    const glm::dvec2 uv(0.3, 0.7);
    t.mip_filter = MipFilter::Nearest;
    const double nearest[][2] = {{-1, 0},   {0, 0},    {0.5, 0}, {0.51, 1},
                                 {1.49, 1}, {1.51, 2}, {2.6, 3}, {40, 3}};
    for (const auto& [lambda, level] : nearest) {
        SCOPED_TRACE(lambda);
        EXPECT_EQ(sample_texture_lod(t, uv, lambda).x, level);
    }
    t.mip_filter = MipFilter::Linear;
    const double linear[][2] = {{-1, 0},    {0.25, 0.25}, {1.0, 1.0}, {1.75, 1.75},
                                {2.5, 2.5}, {3.0, 3.0},   {9, 3}};
    for (const auto& [lambda, level] : linear) {
        SCOPED_TRACE(lambda);
        EXPECT_EQ(sample_texture_lod(t, uv, lambda).x, level);
    }
    t.mip_filter = MipFilter::None;
    EXPECT_EQ(sample_texture_lod(t, uv, 2.5).x, 0.0);
    EXPECT_EQ(sample_texture_lod(t, uv, INFINITY).x, 0.0);
}

// Magnification and minification filter apart: at lambda <= 0 (and without a footprint) the
// magnification filter on level 0, above 0 the minification filter.
TEST(MipLevels, MagnificationAndMinificationFilters) {
    Texture t = ramp(TextureWrap::Repeat, TextureWrap::Repeat, TextureFilter::Nearest);
    t.min_filter = TextureFilter::Linear;
    t.mip_filter = MipFilter::None;
    const glm::dvec2 uv(0.375, 0.5);  // x = 1.5 - 0.5 = 1: texel 1 exactly either way in x; y blends
    EXPECT_EQ(sample_texture_lod(t, uv, 0.0), sample_texture(t, uv));
    EXPECT_EQ(sample_texture_lod(t, uv, 0.0).y, 1.0);            // nearest: row 1 (y = 1.0 lands on it)
    EXPECT_NEAR(sample_texture_lod(t, uv, 0.5).y, 0.5, kExact);  // linear: rows 0 and 1 half each
    EXPECT_EQ(sample_texture_lod(t, uv, NAN), sample_texture(t, uv));
}
}  // namespace
}  // namespace clshade
