// Texture sampling's definition (host/scene/texture.hpp), against values worked out by hand:
// the wrap of each mode, the bilinear weights, nearest texels, large coordinates.
#include "scene/texture.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace clshade
