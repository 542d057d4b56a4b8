// Base colour textures in the direct pass: the kernels' float sampling (kernels/texture.h)
// against the double reference on every device, for each wrap mode and filter, on
// coordinates far outside [0, 1] and on high-contrast texels; and the texture's colour
// multiplying the material as Material::base_color_texture says.
#include <gtest/gtest.h>

#include <random>

#include "passes/direct_lighting.hpp"
#include "reference/direct_lighting_reference.hpp"
#include "support/devices.hpp"
#include "support/lighting_check.hpp"
#include "support/test_scenes.hpp"

namespace clshade {
namespace {

// The lighting scene, textured (test::add_random_textures), under six lights of every kind.
Scene textured_scene() {
    Scene s = test::lighting_test_scene();
    test::add_random_textures(s, 17);
    std::mt19937 light_rng(3);
    s.lights = test::random_lights(light_rng, 6, test::AllKinds);
    return s;
}

class TextureShading : public test::OnEachDevice {};

TEST_P(TextureShading, MatchesTheReferenceForEveryModel) {
    const Scene s = textured_scene();
    ASSERT_TRUE(features_of(s).textures);
    const GBuffer g = rasterize(s, s.camera, 128, 72);
    ASSERT_GT(g.covered(), 128u * 72u / 2);
    const DeviceScene ds = upload_scene(compute(), s, s.camera);
    const DeviceGBuffer dg = upload_gbuffer(compute(), g);
    for (LightingModel model : {LightingModel::Lambert, LightingModel::Phong, LightingModel::BlinnPhong})
        for (Normalization normalization : {Normalization::Classic, Normalization::Physical}) {
            SCOPED_TRACE(to_string(model) + ", " + to_string(normalization));
            LightingSettings settings;
            settings.model = model;
            settings.normalization = normalization;
            settings.background[0] = -7.0f;  // unwritten pixels show
            const Image kernel = render_direct_lighting(compute(), ds, dg, settings);
            const ReferenceFrame reference = reference_direct_lighting(s, s.camera, g, settings);
            const test::LightingComparison c = test::compare_lighting(kernel, reference);
            EXPECT_EQ(c.over_tolerance, 0u) << c.describe();
            EXPECT_EQ(c.non_finite, 0u) << c.describe();
            // The texture made a difference the check could see: the untextured frame is far
            // outside the bound almost everywhere the ground is.
            Scene plain = s;
            for (Material& m : plain.materials) m.base_color_texture = -1;
            const test::LightingComparison untextured = test::compare_lighting(
                reference_direct_lighting(plain, s.camera, g, settings).image, reference);
            EXPECT_GT(untextured.over_tolerance, c.values / 8) << untextured.describe();
        }
}

// With every feature compiled in (no specialisation), the same texels: the texture code is
// the same code whether or not the scene's features turned it on.
TEST_P(TextureShading, UnspecialisedProgramGivesTheSameImage) {
    const Scene s = textured_scene();
    const GBuffer g = rasterize(s, s.camera, 64, 36);
    const DeviceScene ds = upload_scene(compute(), s, s.camera);
    const DeviceGBuffer dg = upload_gbuffer(compute(), g);
    LightingSettings specialised, everything;
    everything.specialize = false;
    const Image a = render_direct_lighting(compute(), ds, dg, specialised);
    const Image b = render_direct_lighting(compute(), ds, dg, everything);
    EXPECT_EQ(a.rgba, b.rgba);
}

// A white texel leaves every coefficient as the factors made it; a texel t scales kd and ka
// by t and moves ks by ks_base (t - 1): the rule, by hand.
TEST(TextureMaterial, TheTexelMultipliesTheBaseColour) {
    Scene s;
    s.textures = {Texture{}};
    Material m = phong_material({0.5f, 0.25f, 1.0f}, {0.5f, 0.5f, 0.5f}, 10.0f);
    m.base_color_texture = 0;
    m.ks_base = {0.25f, 0.25f, 0.25f};
    const Material white = textured_material(s, m, glm::dvec3(1.0));
    EXPECT_EQ(white.kd, m.kd);
    EXPECT_EQ(white.ka, m.ka);
    EXPECT_EQ(white.ks, m.ks);
    const Material half = textured_material(s, m, glm::dvec3(0.5, 0.0, 1.0));
    EXPECT_EQ(half.kd, glm::vec3(0.25f, 0.0f, 1.0f));
    EXPECT_EQ(half.ks, glm::vec3(0.375f, 0.25f, 0.5f));  // 0.5 + 0.25 (t - 1)
    m.base_color_texture = -1;
    EXPECT_EQ(textured_material(s, m, glm::dvec3(0.5)).kd, m.kd);  // untextured: unchanged
}

INSTANTIATE_TEST_SUITE_P(AllDevices, TextureShading, testing::ValuesIn(test::test_devices()),
                         test::device_test_name);

}  // namespace
}  // namespace clshade
