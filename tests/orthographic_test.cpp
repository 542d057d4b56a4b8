// Orthographic cameras (glTF camera.type "orthographic"): the rasterizer's parallel projection
// and depth test, and the direct pass's viewer direction, the same from every point. The path
// tracer's orthographic camera rays are checked sample for sample in path_trace_test.cpp.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "passes/direct_lighting.hpp"
#include "reference/direct_lighting_reference.hpp"
#include "support/devices.hpp"
#include "support/lighting_check.hpp"
#include "support/test_scenes.hpp"

namespace clshade {
namespace {

// At the origin looking down -z; ymag 1 on a square image: x and y in [-1, 1] fill the frame.
Camera orthographic_camera() {
    Camera c;
    c.orthographic = true;
    c.ymag = c.xmag = 1.0f;
    c.znear = 0.5f;
    c.zfar = 10.0f;
    return c;
}

// A quad facing +z (the camera) at depth `depth`, x and y in [-half, half], material 0.
void add_facing_quad(Scene& s, float half, float depth) {
    test::append_grid(s, {-half, -half, -depth}, {2 * half, 0, 0}, {0, 2 * half, 0}, 1, 0);
}

TEST(Orthographic, RasterizesParallelAndTheNearestSurfaceWins) {
    Scene s;
    s.materials = {phong_material(glm::vec3(0.5f), glm::vec3(0.0f), 1.0f)};
    add_facing_quad(s, 0.75f, 5.0f);  // triangles 0, 1: far and large
    add_facing_quad(s, 0.5f, 3.0f);   // triangles 2, 3: near and small, the higher ids (which lose ties)
    const Camera camera = orthographic_camera();
    s.camera = camera;
    const GBuffer g = rasterize(s, camera, 64, 64);
    // Pixel centres x + 1/2 map to 2 (x + 1/2) / 64 - 1: the far quad covers x = 8 .. 55, the
    // near one 16 .. 47, whatever their depth (a perspective camera would shrink the far one).
    ASSERT_EQ(g.covered(), 48u * 48u);
    size_t near = 0;
    for (size_t i = 0; i < g.pixel.size(); ++i) {
        const uint32_t x = g.pixel[i] % 64, y = g.pixel[i] / 64;
        const bool inner = x >= 16 && x <= 47 && y >= 16 && y <= 47;
        ASSERT_EQ(g.triangle[i] >= 2, inner) << "pixel " << x << ", " << y;
        near += inner;
        const float depth = inner ? 3.0f : 5.0f;
        EXPECT_NEAR(g.depth[i], depth, 1e-5f) << "pixel " << x << ", " << y;
        EXPECT_NEAR(g.px[i], (2.0f * (float(x) + 0.5f)) / 64.0f - 1.0f, 1e-6f);
        EXPECT_NEAR(g.py[i], 1.0f - (2.0f * (float(y) + 0.5f)) / 64.0f, 1e-6f);
        EXPECT_NEAR(g.pz[i], -depth, 1e-5f);
        EXPECT_NEAR(g.b1[i] + g.b2[i], std::clamp(g.b1[i] + g.b2[i], 0.0f, 1.0f), 1e-6f);  // inside its triangle
    }
    EXPECT_EQ(near, 32u * 32u);
    // The image's shape sets the width: at 128 x 64 the far quad spans x = 8 .. 55 of 64 again,
    // offset by 32: ymag is kept, as yfov is for a perspective camera.
    const GBuffer wide = rasterize(s, camera, 128, 64);
    EXPECT_EQ(wide.covered(), 24u * 48u * 2u);
}

class OrthographicShading : public test::OnEachDevice {};

TEST_P(OrthographicShading, AFlatPlaneUnderADirectionalLightIsUniform) {
    // Every pixel has the same N, L and (orthographic) V: one colour, which is the model's
    // formula by hand. (Seen through a perspective camera, V and so the highlight would vary.)
    Scene s;
    s.materials = {phong_material(glm::vec3(0.6f), glm::vec3(0.4f), 50.0f)};
    add_facing_quad(s, 2.0f, 3.0f);
    Light sun;
    sun.type = LightType::Directional;
    sun.direction = glm::normalize(glm::vec3(0.0f, -1.0f, -2.0f));
    sun.intensity = 1.5f;
    s.lights = {sun};
    s.camera = orthographic_camera();
    const GBuffer g = rasterize(s, s.camera, 32, 32);
    ASSERT_EQ(g.covered(), 32u * 32u);
    const glm::dvec3 N(0, 0, 1), V(0, 0, 1), L = -glm::dvec3(sun.direction), H = glm::normalize(L + V);
    // Classic Blinn-Phong (docs/LIGHTING.md): (k_d N.L + k_s (N.H)^n) I.
    const double want = (0.6 * glm::dot(N, L) + 0.4 * std::pow(glm::dot(N, H), 50.0)) * 1.5;
    constexpr double formula_tolerance = 1e-6;  // float unit vectors and one power: a few ulp, amplified ~n
    for (Shading shading : {Shading::Fragment, Shading::Vertex}) {
        SCOPED_TRACE(to_string(shading));
        LightingSettings settings;
        settings.shading = shading;
        const Image image = render_direct_lighting(compute(), upload_scene(compute(), s, s.camera),
                                                   upload_gbuffer(compute(), g), settings);
        for (uint32_t p = 0; p < 32u * 32u; ++p) {
            ASSERT_NEAR(image.rgba[p * 4], want, formula_tolerance * want) << "pixel " << p;
            if (shading == Shading::Fragment) {
                ASSERT_EQ(image.rgba[p * 4], image.rgba[0]) << "pixel " << p;
            }
        }
    }
}

TEST_P(OrthographicShading, MatchesTheReferenceOnTheLightingScene) {
    Scene s = test::lighting_test_scene();
    std::mt19937 rng(5);
    s.lights = test::random_lights(rng, 6, test::AllKinds);
    s.camera.orthographic = true;
    s.camera.ymag = 3.0f;
    s.camera.znear = 0.0f;
    s.camera.zfar = 60.0f;
    const GBuffer g = rasterize(s, s.camera, 96, 54);
    ASSERT_GT(g.covered(), 96u * 54u / 2);
    const DeviceScene ds = upload_scene(compute(), s, s.camera);
    const DeviceGBuffer dg = upload_gbuffer(compute(), g);
    for (LightingModel model : {LightingModel::Lambert, LightingModel::Phong, LightingModel::BlinnPhong})
        for (Shading shading : {Shading::Fragment, Shading::Vertex}) {
            SCOPED_TRACE(to_string(model) + ", " + to_string(shading));
            LightingSettings settings;
            settings.model = model;
            settings.shading = shading;
            settings.background[0] = -7.0f;  // unwritten pixels show
            test::expect_direct_pass_matches_reference(compute(), s, ds, dg, g, settings);
        }
}

INSTANTIATE_TEST_SUITE_P(AllDevices, OrthographicShading, testing::ValuesIn(test::test_devices()),
                         test::device_test_name);

}  // namespace
}  // namespace clshade
