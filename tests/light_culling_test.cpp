// Light culling in the direct pass (kernels/light_culling.h): skipping the ranged lights that
// cannot reach a tile or a group of pixels in lanes must change no bit of the image, must skip only
// lights that are out of range of every pixel they are skipped for, and must skip many of
// them when ranges are short. On every device, on a scene placed at the origin and far from
// it (where coordinates round to ~0.004 and ranges are 0.2 to 3: the rounding the margin
// argument is about), with lights whose range ends exactly on a visible surface point.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "passes/direct_lighting.hpp"
#include "raster/gbuffer.hpp"
#include "reference/direct_lighting_reference.hpp"
#include "support/devices.hpp"
#include "support/lighting_check.hpp"
#include "support/test_scenes.hpp"

namespace clshade {
namespace {

// The scene of the lighting tests moved by `offset` (camera too).
Scene placed_scene(glm::vec3 offset) {
    Scene s = test::lighting_test_scene();
    for (glm::vec3& p : s.positions) p += offset;
    test::finish_scene(s, glm::vec3(0.5f, 4.0f, 9.0f) + offset, glm::vec3(0.0f, 0.8f, 0.0f) + offset);
    return s;
}

// 96 lights for G-buffer g: 72 ranged point and spot lights just off visible surface points
// (range 0.2 to 3; every fourth one's range ends exactly at another visible point, every
// fifth sits below the surface, lighting it from behind; of every six, the fourth is a spot
// turned away from its surface with a range of 6 and the sixth a narrow spot 3 above its point
// pointing at it), 16 unranged point lights far away, 8 directional. Kinds interleaved in the list;
// pack_lights sorts them.
std::vector<Light> culling_lights(const GBuffer& g, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::uniform_int_distribution<size_t> pick(0, g.covered() - 1);
    std::vector<Light> lights;
    for (int i = 0; i < 96; ++i) {
        Light l;
        l.color = {0.3f + unit(rng), 0.3f + unit(rng), 0.3f + unit(rng)};
        l.intensity = 0.5f + 4.0f * unit(rng);
        const size_t a = pick(rng);
        const glm::vec3 p(g.px[a], g.py[a], g.pz[a]), n(g.gx[a], g.gy[a], g.gz[a]);
        if (i < 72) {
            l.type = i % 2 ? LightType::Spot : LightType::Point;
            l.position = p + n * ((i % 5 == 0 ? -0.1f : 0.1f) + 0.4f * unit(rng));
            l.range = 0.2f + 2.8f * unit(rng);
            if (i % 4 == 0) {
                const size_t b = pick(rng);
                l.range = glm::length(glm::vec3(g.px[b], g.py[b], g.pz[b]) - l.position);
            }
            l.direction = -n;
            l.outer_cone_angle = 0.3f + 1.0f * unit(rng);
            l.inner_cone_angle = 0.5f * l.outer_cone_angle;
            if (i % 6 == 3) {
                // A spot turned away from its surface, with a long range: only its cone can
                // cull it.
                l.direction = n;
                l.range = 6.0f;
                l.outer_cone_angle = 0.2f + 0.5f * unit(rng);
                l.inner_cone_angle = 0.5f * l.outer_cone_angle;
            } else if (i % 6 == 5) {
                // A narrow spot 3 above its surface point, pointing at it: a lit disc whose rim
                // crosses many tiles, so that the cone test decides at the rim.
                l.position = p + 3.0f * n;
                l.range = 10.0f;
                l.outer_cone_angle = 0.15f + 0.25f * unit(rng);
                l.inner_cone_angle = 0.5f * l.outer_cone_angle;
            }
        } else if (i < 88) {
            l.type = LightType::Point;
            l.position = p + n * 20.0f;
        } else {
            l.type = LightType::Directional;
            l.direction = glm::normalize(glm::vec3(unit(rng) - 0.5f, -1.0f, unit(rng) - 0.5f));
            l.intensity = 0.05f;
        }
        lights.push_back(l);
    }
    return lights;
}

struct Placement {
    const char* name;
    glm::vec3 offset;
};
const Placement placements[] = {{"at the origin", {0, 0, 0}}, {"3e4 from the origin", {3e4f, -2e4f, 1e4f}}};

class LightCulling : public test::OnEachDevice {};

TEST_P(LightCulling, ChangesNoBitOfTheImageAndStaysWithinTheReferenceBound) {
    for (const Placement& placement : placements) {
        SCOPED_TRACE(placement.name);
        Scene scene = placed_scene(placement.offset);
        const GBuffer g = rasterize(scene, scene.camera, 173, 97);
        ASSERT_GT(g.covered(), 173u * 97u / 2);
        const DeviceGBuffer device_g = upload_gbuffer(compute(), g);
        scene.lights = culling_lights(g, 5);
        const DeviceScene device_scene = upload_scene(compute(), scene, scene.camera);
        ASSERT_GT(device_scene.features.ranged_lights, 60u);
        LightingSettings base;
        base.background[0] = -1.0f, base.background[3] = 0.5f;  // unwritten pixels show
        test::for_every_model_and_normalization(base, [&](LightingSettings settings) {
            ASSERT_TRUE(culls_lights(device_scene, settings));
            const Image culled = render_direct_lighting(compute(), device_scene, device_g, settings);
            settings.cull_lights = false;
            ASSERT_FALSE(culls_lights(device_scene, settings));
            const Image every_light = render_direct_lighting(compute(), device_scene, device_g, settings);
            ASSERT_EQ(culled.rgba.size(), every_light.rgba.size());
            size_t differing = 0;
            for (size_t i = 0; i < culled.rgba.size(); ++i)
                differing += std::memcmp(&culled.rgba[i], &every_light.rgba[i], sizeof(float)) != 0;
            EXPECT_EQ(differing, 0u);
            const test::LightingComparison c =
                test::compare_lighting(culled, reference_direct_lighting(scene, scene.camera, g, settings));
            EXPECT_EQ(c.non_finite, 0u) << c.describe();
            EXPECT_EQ(c.over_tolerance, 0u) << c.describe();
        });
    }
}

TEST_P(LightCulling, TileMasksDropOnlyLightsOutOfRangeAndMostOfThoseWithShortRanges) {
    for (const Placement& placement : placements) {
        SCOPED_TRACE(placement.name);
        Scene scene = placed_scene(placement.offset);
        const GBuffer g = rasterize(scene, scene.camera, 173, 97);
        const DeviceGBuffer device_g = upload_gbuffer(compute(), g);
        scene.lights = culling_lights(g, 6);
        const DeviceScene device_scene = upload_scene(compute(), scene, scene.camera);
        const LightingSettings settings;
        const cl::Program program = build_direct_lighting(compute(), device_scene, settings);
        const LightMasks masks = enqueue_light_culling(compute(), program, device_scene, device_g);
        ASSERT_EQ(masks.words, 3u);  // 96 lights
        ASSERT_EQ(masks.tiles, (g.covered() + CLS_CULL_TILE - 1) / CLS_CULL_TILE);
        std::vector<cl_uint> bits(size_t(masks.tiles) * masks.words);
        with_cl_errors([&] {
            compute().queue().enqueueReadBuffer(masks.masks, CL_TRUE, 0, bits.size() * sizeof(cl_uint),
                                                bits.data());
        });
        // The lights in the kernel's (packed) order: directional, point, spot.
        std::vector<Light> packed;
        for (LightType type : {LightType::Directional, LightType::Point, LightType::Spot})
            for (const Light& l : scene.lights)
                if (l.type == type) packed.push_back(l);
        size_t ranged_pairs = 0, culled_pairs = 0, cone_culled_pairs = 0;  // (the first two: range <= 3)
        for (uint32_t t = 0; t < masks.tiles; ++t) {
            const size_t first = size_t(t) * CLS_CULL_TILE,
                         end = std::min(g.covered(), first + CLS_CULL_TILE);
            for (size_t k = 0; k < packed.size(); ++k) {
                const bool kept = (bits[t * masks.words + k / 32] >> (k % 32)) & 1u;
                const Light& l = packed[k];
                if (l.type == LightType::Directional || l.range == 0.0f) {
                    EXPECT_TRUE(kept) << "tile " << t << ", light " << k << " has no range";
                    continue;
                }
                const bool short_range = l.range <= 3.0f;
                ranged_pairs += short_range;
                if (kept) continue;
                culled_pairs += short_range;
                // Dropped: at every pixel of the tile the light adds 0, in double: out of range,
                // or (a spot) outside its outer cone.
                bool out_of_range = true;
                for (size_t i = first; i < end; ++i) {
                    const glm::dvec3 to_pixel =
                        glm::dvec3(g.px[i], g.py[i], g.pz[i]) - glm::dvec3(l.position);
                    const bool beyond = glm::length(to_pixel) >= double(l.range);
                    out_of_range = out_of_range && beyond;
                    const bool outside_cone = l.type == LightType::Spot &&
                                              glm::dot(glm::normalize(to_pixel), glm::dvec3(l.direction)) <=
                                                  std::cos(double(l.outer_cone_angle));
                    EXPECT_TRUE(beyond || outside_cone) << "tile " << t << ", light " << k << ", pixel " << i;
                }
                cone_culled_pairs += !out_of_range;
            }
        }
        // Ranges of 0.2 to 3 in a scene ~16 across (the pairs counted here), but a tile here is
        // 1.5 rows of the image, whose box spans the depth of the scene: 53 % of the pairs are
        // culled at this size
        // (a mask that kept every light would cull none). A third is the floor asked for;
        // the groups of lanes then cull far more within each tile.
        EXPECT_GT(culled_pairs, ranged_pairs / 3) << culled_pairs << " of " << ranged_pairs;
        // Some of the spots turned away are culled by their cones (~60 pairs here: a tile's
        // strip-shaped box has a large bounding sphere, which the cone test uses).
        EXPECT_GT(cone_culled_pairs, 0u);
        std::printf(
            "    %s: %zu of %zu short-range light-tile pairs culled; %zu pairs culled by a spot's cone\n",
            placement.name, culled_pairs, ranged_pairs, cone_culled_pairs);
    }
}

INSTANTIATE_TEST_SUITE_P(AllDevices, LightCulling, testing::ValuesIn(test::test_devices()),
                         test::device_test_name);

}  // namespace
}  // namespace clshade
