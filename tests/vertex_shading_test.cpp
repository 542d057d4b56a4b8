// Vertex (Gouraud) shading converges to fragment shading as the tessellation is refined:
// the source text's low-polygon horse, as a sphere at five levels of detail.
#include <cmath>

#include <gtest/gtest.h>

#include "passes/direct_lighting.hpp"
#include "support/devices.hpp"
#include "support/test_scenes.hpp"

namespace clshade {
namespace {

Scene sphere_at_detail(uint32_t segments) {
    Scene s;
    Material m;
    m.kd = m.ka = {0.6f, 0.4f, 0.3f};
    m.ks = glm::vec3(0.5f);
    m.ns = 30;
    s.materials = {m};
    test::append_uv_sphere(s, glm::vec3(0), 1.0f, segments, segments / 2, 0);
    Light sun;
    sun.type = LightType::Directional;
    sun.direction = glm::normalize(glm::vec3(-0.4f, -0.6f, -1.0f));
    sun.intensity = 0.8f;
    Light lamp;
    lamp.type = LightType::Point;
    lamp.position = {1.5f, 1.0f, 2.0f};
    lamp.intensity = 6;
    s.lights = {sun, lamp};
    test::finish_scene(s, {0.3f, 0.4f, 3.2f}, glm::vec3(0), 0.9f);
    return s;
}

class VertexShading : public test::OnEachDevice {};

TEST_P(VertexShading, ConvergesToFragmentShadingAsTessellationGrows) {
    std::vector<double> rmse;
    for (uint32_t segments : {8u, 16u, 32u, 64u, 128u}) {
        Scene scene = sphere_at_detail(segments);
        GBuffer g = rasterize(scene, scene.camera, 128, 128);
        DeviceGBuffer dg = upload_gbuffer(compute(), g);
        DeviceScene ds = upload_scene(compute(), scene, scene.camera);
        LightingSettings settings;
        settings.model = LightingModel::Phong;
        Image fragment = render_direct_lighting(compute(), ds, dg, settings);
        settings.shading = Shading::Vertex;
        Image vertex = render_direct_lighting(compute(), ds, dg, settings);
        double sum = 0;
        for (uint32_t p : g.pixel)
            for (int c = 0; c < 3; ++c) {
                double d = vertex.rgba[size_t(p) * 4 + c] - fragment.rgba[size_t(p) * 4 + c];
                sum += d * d;
            }
        rmse.push_back(std::sqrt(sum / double(3 * g.covered())));
        std::printf("    %3u segments: RMSE(vertex - fragment) = %.5f over %zu pixels\n", segments, rmse.back(),
                    g.covered());
    }
    for (size_t i = 1; i < rmse.size(); ++i) EXPECT_LT(rmse[i], rmse[i - 1]) << "level " << i;
    // Gouraud's error falls as the square of the edge length: 16x finer edges, far below 1/10.
    EXPECT_LT(rmse.back(), rmse.front() / 10);
}

// A program with every feature built in shades the back side of every vertex too: the pass
// must give it room for them even where the scene has no double-sided material (it once sized
// the vertex colours by the scene's features alone, and the kernel wrote past them), and the
// image is the specialised one's.
TEST_P(VertexShading, UnspecialisedProgramGivesTheSameImage) {
    Scene scene = sphere_at_detail(32);
    ASSERT_FALSE(features_of(scene).double_sided);
    const GBuffer g = rasterize(scene, scene.camera, 96, 96);
    const DeviceGBuffer dg = upload_gbuffer(compute(), g);
    const DeviceScene ds = upload_scene(compute(), scene, scene.camera);
    LightingSettings specialised, everything;
    specialised.shading = everything.shading = Shading::Vertex;
    everything.specialize = false;
    const Image a = render_direct_lighting(compute(), ds, dg, specialised);
    const Image b = render_direct_lighting(compute(), ds, dg, everything);
    EXPECT_EQ(a.rgba, b.rgba);
    size_t lit = 0;
    for (uint32_t p : g.pixel) lit += a.rgba[size_t(p) * 4] > 0.0f;
    EXPECT_GT(lit, g.covered() / 2);
}

INSTANTIATE_TEST_SUITE_P(AllDevices, VertexShading, testing::ValuesIn(test::test_devices()),
                         test::device_test_name);

}  // namespace
}  // namespace clshade
