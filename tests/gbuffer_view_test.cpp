// The G-buffer visualisation kernel against its double-precision host reference, on a
// synthetic G-buffer with gaps (uncovered pixels keep the background), awkward normals
// (non-unit, negative, exactly ±1) and depths outside the displayed range.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "passes/gbuffer_view.hpp"
#include "reference/gbuffer_view_reference.hpp"
#include "support/devices.hpp"

namespace clshade {
namespace {

// 0.5 n + 0.5 and 1 - clamp((d - near)/(far - near)) are a few float operations each:
// a few ulp of a value in [0, 1], well under 1e-6 (an ulp of 1 is 1.2e-7).
constexpr float view_tolerance = 1e-6f;

GBuffer synthetic_gbuffer(uint32_t width, uint32_t height, uint32_t seed) {
    GBuffer g;
    g.width = width;
    g.height = height;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f), depth(0.5f, 40.0f);
    std::bernoulli_distribution covered(0.7);
    for (uint32_t p = 0; p < width * height; ++p) {
        if (!covered(rng)) continue;
        g.pixel.push_back(p);
        float n[3] = {unit(rng), unit(rng), unit(rng)};
        if (p % 17 == 0) n[0] = 1.0f, n[1] = n[2] = 0.0f;
        if (p % 19 == 0) n[2] = -1.0f, n[0] = n[1] = 0.0f;
        g.nx.push_back(n[0]);
        g.ny.push_back(n[1]);
        g.nz.push_back(n[2]);
        g.depth.push_back(depth(rng));
        for (auto* channel : {&g.px, &g.py, &g.pz, &g.gx, &g.gy, &g.gz, &g.b1, &g.b2}) channel->push_back(unit(rng));
        g.material.push_back(p % 3);
        g.triangle.push_back(p);
    }
    return g;
}

class GBufferViewKernel : public test::OnEachDevice {};

TEST_P(GBufferViewKernel, MatchesReferenceForNormalsAndDepth) {
    // 61 x 37: not a multiple of any work-group size, so the last group is partial.
    GBuffer g = synthetic_gbuffer(61, 37, 7);
    DeviceGBuffer device = upload_gbuffer(compute(), g);
    for (GBufferView view : {GBufferView::Normal, GBufferView::Depth}) {
        ViewSettings settings;
        settings.view = view;
        settings.depth = {5.0f, 30.0f};  // some depths below, some above: clamping is exercised
        // A background no kernel output can have, so an unwritten or stray pixel shows.
        settings.background[0] = -3.0f, settings.background[1] = 7.0f;
        settings.background[2] = -5.0f, settings.background[3] = 0.25f;
        Image kernel = render_gbuffer_view(compute(), device, settings);
        Image reference = reference_gbuffer_view(g, settings);
        ASSERT_EQ(kernel.rgba.size(), reference.rgba.size());
        size_t background = 0;
        for (size_t i = 0; i < kernel.rgba.size(); ++i) {
            ASSERT_TRUE(std::isfinite(kernel.rgba[i])) << i;
            ASSERT_NEAR(kernel.rgba[i], reference.rgba[i], view_tolerance) << "float " << i;
            background += kernel.rgba[i] == settings.background[i % 4];
        }
        EXPECT_EQ(background, (size_t(61) * 37 - g.covered()) * 4);
    }
}

TEST(DepthRange, CoversTheDepthsAndIsNeverEmpty) {
    GBuffer g = synthetic_gbuffer(20, 10, 3);
    DepthRange range = depth_range(g);
    for (float d : g.depth) {
        EXPECT_LE(range.near_depth, d);
        EXPECT_GE(range.far_depth, d);
    }
    g.depth.assign(g.depth.size(), 2.5f);
    range = depth_range(g);
    EXPECT_GT(range.far_depth, range.near_depth);
}

INSTANTIATE_TEST_SUITE_P(AllDevices, GBufferViewKernel, testing::ValuesIn(test::test_devices()),
                         test::device_test_name);

}  // namespace
}  // namespace clshade
