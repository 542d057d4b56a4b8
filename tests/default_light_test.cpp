// The light a scene without light sources gets (host/scene/default_light.hpp): what counts
// as a light source, and the headlight's direction, from the camera into the view.
#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include "common/error.hpp"
#include "scene/default_light.hpp"
#include "support/test_scenes.hpp"

namespace clshade {
namespace {

TEST(DefaultLight, LightSourcesAreLightsEmissionOrAmbient) {
    Scene scene;
    scene.materials = {phong_material(glm::vec3(0.5f), glm::vec3(0.0f), 1.0f)};
    EXPECT_FALSE(has_light_sources(scene));
    Scene with_light = scene;
    with_light.lights.push_back(Light{});
    EXPECT_TRUE(has_light_sources(with_light));
    Scene with_ambient = scene;
    with_ambient.ambient = glm::vec3(0.0f, 0.0f, 0.1f);
    EXPECT_TRUE(has_light_sources(with_ambient));
    EXPECT_FALSE(has_light_sources(with_ambient, false));  // the path tracer has no ambient term
    Scene with_emission = scene;
    with_emission.materials[0].emission = glm::vec3(0.0f, 2.0f, 0.0f);
    EXPECT_TRUE(has_light_sources(with_emission));
    // Emission alone is what the direct pass warns about; with a light or ambient it is not.
    EXPECT_TRUE(lit_only_by_emission(with_emission));
    EXPECT_FALSE(lit_only_by_emission(scene));
    EXPECT_FALSE(lit_only_by_emission(with_light));
    Scene emission_and_ambient = with_emission;
    emission_and_ambient.ambient = glm::vec3(0.1f);
    EXPECT_FALSE(lit_only_by_emission(emission_and_ambient));
    // An unlit material emits for the path tracer only: the direct pass shows it and lights
    // nothing with it, so its other surfaces still need light (and get no emission warning).
    Scene with_unlit = scene;
    with_unlit.materials.push_back(make_unlit(with_unlit.materials[0]));
    EXPECT_FALSE(has_light_sources(with_unlit));
    EXPECT_TRUE(has_light_sources(with_unlit, false));
    EXPECT_FALSE(lit_only_by_emission(with_unlit));
}

// A scene whose every triangle is unlit looks the same lit or not: it needs no default light.
TEST(DefaultLight, OnlyScenesWithALitTriangleNeedLight) {
    Scene scene = test::lighting_test_scene();
    EXPECT_TRUE(needs_light(scene));
    for (size_t m = 0; m + 1 < scene.materials.size(); ++m)
        scene.materials[m] = make_unlit(scene.materials[m]);
    EXPECT_TRUE(needs_light(scene));  // the last material is still lit
    scene.materials.back() = make_unlit(scene.materials.back());
    EXPECT_FALSE(needs_light(scene));
}

TEST(DefaultLight, HeadlightTravelsAlongTheView) {
    Scene scene;
    test::append_uv_sphere(scene, glm::vec3(0), 1.0f, 8, 4, 0);
    scene.materials = {phong_material(glm::vec3(0.5f), glm::vec3(0.0f), 1.0f)};
    const glm::vec3 eye(3.0f, 2.0f, -4.0f), target(0.5f, -0.5f, 0.25f);
    test::finish_scene(scene, eye, target);
    const Light light = headlight(scene.camera);
    EXPECT_EQ(light.type, LightType::Directional);
    EXPECT_EQ(light.intensity, 1.0f);
    const glm::vec3 view = glm::normalize(target - eye);
    // A float view matrix and its inverse: the direction to a few ulp.
    constexpr float direction_tolerance = 1e-5f;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(light.direction[k], view[k], direction_tolerance) << k;
}

TEST(DefaultLight, NamesParseAndPrint) {
    for (DefaultLight d : {DefaultLight::None, DefaultLight::Headlight, DefaultLight::Environment})
        EXPECT_EQ(parse_default_light(to_string(d)), d);
    EXPECT_THROW(parse_default_light("sun"), InputError);
}

}  // namespace
}  // namespace clshade
