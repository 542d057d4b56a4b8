// Every pass keeps its promise on inputs near the top of float's range (docs/RELIABILITY.md):
// no NaN, no infinity, no negative value in any output, and radiance that overflows
// saturates at FLT_MAX rather than turning black. Reflectances, emission, light intensities,
// ambient and environment light of 3e38, a camera with a near plane of 1e-30, and Gouraud
// interpolation between a lit vertex and two dark ones.
#include <cfloat>
#include <cmath>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "passes/antialiased_direct.hpp"
#include "passes/direct_lighting.hpp"
#include "passes/gbuffer_view.hpp"
#include "passes/path_tracing.hpp"
#include "support/devices.hpp"
#include "support/test_scenes.hpp"

namespace clshade {
namespace {

constexpr float huge = 3e38f;  // within float, and any product of two overflows it
// The brightest pixel of a saturating frame: at least half of its samples saturated.
constexpr float saturated_pixel = FLT_MAX / 2;

// A scene where every quantity that enters the light transport is huge: reflectances,
// emission (a panel above), three kinds of light with coloured intensities, ambient.
Scene saturating_scene() {
    Scene s;
    Material glossy = phong_material(glm::vec3(huge, huge / 3, huge), glm::vec3(huge), 1e6f);
    glossy.ka = glm::vec3(huge);
    Material matte = phong_material(glm::vec3(0.5f, 0.4f, 0.3f), glm::vec3(0.0f), 1.0f);
    Material lamp = phong_material(glm::vec3(huge), glm::vec3(0.0f), 1.0f);
    lamp.emission = glm::vec3(huge, huge / 2, huge);
    s.materials = {glossy, matte, lamp};
    test::append_uv_sphere(s, glm::vec3(0, 0.5f, 0), 0.5f, 24, 12, 0);
    test::append_grid(s, {-2, 0, 2}, {4, 0, 0}, {0, 0, -4}, 4, 1);
    test::append_grid(s, {-1, 2, -1}, {2, 0, 0}, {0, 0, 2}, 2, 2);  // faces down
    Light point, sun, spot;
    point.type = LightType::Point;
    point.position = {0.6f, 1.2f, 0.8f};
    point.intensity = huge;
    point.color = {1.0f, 0.5f, 0.9f};
    sun.type = LightType::Directional;
    sun.direction = glm::normalize(glm::vec3(-0.3f, -1.0f, -0.4f));
    sun.intensity = huge;
    spot.type = LightType::Spot;
    spot.position = {-0.8f, 1.5f, 1.0f};
    spot.direction = glm::normalize(glm::vec3(0.5f, -1.0f, -0.6f));
    spot.intensity = huge;
    spot.inner_cone_angle = 0.2f;
    spot.outer_cone_angle = 0.7f;
    s.lights = {point, sun, spot};
    s.ambient = glm::vec3(huge);
    test::finish_scene(s, {0.4f, 1.6f, 3.0f}, {0.0f, 0.6f, 0.0f});
    return s;
}

// Counts what breaks the promise in an image's colour channels (and alpha), and finds the
// brightest value, to show saturation rather than a black frame.
struct Census {
    size_t not_finite = 0, negative = 0;
    float brightest = 0;
};

Census census(const Image& image) {
    Census c;
    for (float v : image.rgba) {
        if (!std::isfinite(v)) ++c.not_finite;
        else if (v < 0) ++c.negative;
        else c.brightest = std::max(c.brightest, v);
    }
    return c;
}

void expect_kept(const Image& image, const std::string& pass, bool saturates = true) {
    const Census c = census(image);
    EXPECT_EQ(c.not_finite, 0u) << pass << ": NaN or infinite values";
    EXPECT_EQ(c.negative, 0u) << pass << ": negative values";
    // Light of 3e38 on a reflectance of 3e38 saturates: the brightest pixel is near FLT_MAX,
    // not 0 (a path-traced pixel averages samples of which some saturate and some do not).
    if (saturates) {
        EXPECT_GE(c.brightest, saturated_pixel) << pass << ": nothing saturated";
    }
}

class Saturation : public test::OnEachDevice {
protected:
    static constexpr uint32_t width = 48, height = 36;
};

TEST_P(Saturation, DirectPassesKeepEveryValueFiniteAndNonNegative) {
    Scene scene = saturating_scene();
    GBuffer g = rasterize(scene, scene.camera, width, height);
    ASSERT_GT(g.covered(), g.width * g.height / 2);
    Bvh bvh = build_bvh(scene);
    DeviceGBuffer dg = upload_gbuffer(compute(), g);
    DeviceScene ds = upload_scene(compute(), scene, scene.camera, &bvh);
    for (LightingModel model : {LightingModel::Lambert, LightingModel::Phong, LightingModel::BlinnPhong})
        for (Normalization normalization : {Normalization::Classic, Normalization::Physical})
            for (Shading shading : {Shading::Fragment, Shading::Vertex})
                for (bool shadows : {false, true}) {
                    LightingSettings settings;
                    settings.model = model;
                    settings.normalization = normalization;
                    settings.shading = shading;
                    settings.shadows = shadows;
                    expect_kept(render_direct_lighting(compute(), ds, dg, settings),
                                to_string(model) + " " + to_string(normalization) + " " + to_string(shading) +
                                    (shadows ? " with shadows" : ""));
                }
    LightingSettings settings;
    expect_kept(render_direct_antialiased(compute(), scene, scene.camera, width, height, settings, nullptr, 4,
                                          PixelFilter{PixelFilterKind::Gaussian, 3.0}),
                "antialiased (4 samples)");
}

TEST_P(Saturation, PathTracerKeepsEveryValueFiniteAndNonNegative) {
    Scene scene = saturating_scene();
    GBuffer g = rasterize(scene, scene.camera, width, height);
    TraceScene trace = prepare_trace_scene(scene);
    ASSERT_FALSE(trace.emitters.emitters.empty());
    DeviceGBuffer dg = upload_gbuffer(compute(), g);
    for (LightingModel model : {LightingModel::Lambert, LightingModel::BlinnPhong})
        for (bool camera_rays : {false, true}) {
            PathTraceSettings settings;
            settings.model = model;
            settings.bounces = 4;
            settings.environment = glm::vec3(huge);
            if (camera_rays) settings.filter = PixelFilter{PixelFilterKind::Gaussian, 3.0};
            PathTracer tracer(compute(), scene, trace, scene.camera, dg, settings);
            tracer.add_samples(3);
            tracer.add_samples(5);  // two passes: the device sums are added to as well
            const float background[4] = {0, 0, 0, 0};
            const std::string pass = "path tracer, " + to_string(model) + (camera_rays ? ", camera rays" : "");
            expect_kept(tracer.mean(background), pass);
            expect_kept(tracer.sample_variance(), pass + ", variance", false);
        }
}

TEST_P(Saturation, TinyNearPlaneGivesNoNegativeOrNonFiniteValue) {
    Scene scene = test::lighting_test_scene();
    scene.camera.znear = 1e-30f;
    GBuffer g = rasterize(scene, scene.camera, width, height);
    ASSERT_GT(g.covered(), 0u);
    DeviceGBuffer dg = upload_gbuffer(compute(), g);
    DeviceScene ds = upload_scene(compute(), scene, scene.camera);
    for (Shading shading : {Shading::Fragment, Shading::Vertex}) {
        LightingSettings settings;
        settings.shading = shading;
        expect_kept(render_direct_lighting(compute(), ds, dg, settings), "direct " + to_string(shading), false);
    }
    for (GBufferView view : {GBufferView::Normal, GBufferView::Depth}) {
        ViewSettings v;
        v.view = view;
        v.depth = depth_range(g);
        expect_kept(render_gbuffer_view(compute(), dg, v), "G-buffer view", false);
    }
    TraceScene trace = prepare_trace_scene(scene);
    PathTraceSettings settings;
    settings.filter = PixelFilter{PixelFilterKind::Box, 1.0};
    PathTracer tracer(compute(), scene, trace, scene.camera, dg, settings);
    tracer.add_samples(4);
    const float background[4] = {0, 0, 0, 0};
    expect_kept(tracer.mean(background), "path tracer", false);
}

// Gouraud shading where each triangle's first vertex is lit and the other two are dark: on
// the edge between the dark vertices w0 = 1 - b1 - b2 is a rounding from 0, and a negative w0
// times the lit vertex's colour made a negative pixel. Quads split along a diagonal, the two
// lit corners opposite it, seen from straight above so that the diagonals cross many pixel
// centres; vertices are not shared, so each triangle has its own lit first vertex.
TEST_P(Saturation, GouraudEdgeBetweenDarkVerticesIsNeverNegative) {
    Scene scene;
    scene.materials = {phong_material(glm::vec3(1e30f), glm::vec3(0.0f), 1.0f)};
    const uint32_t cells = 24;
    auto vertex = [&](float x, float z, bool lit) {
        scene.positions.push_back({x, 0, z});
        scene.normals.push_back({0, lit ? 1.0f : -1.0f, 0});
        return uint32_t(scene.positions.size() - 1);
    };
    for (uint32_t i = 0; i < cells; ++i)
        for (uint32_t j = 0; j < cells; ++j) {
            const float x0 = float(i) - cells / 2.0f, z0 = float(j) - cells / 2.0f, x1 = x0 + 1, z1 = z0 + 1;
            // Diagonal (x1, z0) - (x0, z1); lit corners (x0, z0) and (x1, z1); both triangles
            // counter-clockwise seen from above.
            scene.triangles.push_back({vertex(x0, z0, true), vertex(x0, z1, false), vertex(x1, z0, false)});
            scene.triangles.push_back({vertex(x1, z1, true), vertex(x1, z0, false), vertex(x0, z1, false)});
            scene.triangle_material.insert(scene.triangle_material.end(), {0, 0});
        }
    Light sun;
    sun.type = LightType::Directional;
    sun.direction = {0, -1, 0};
    sun.intensity = 1e7f;
    scene.lights = {sun};
    test::finish_scene(scene, {0.0f, 20.0f, 1e-3f}, {0, 0, 0});
    GBuffer g = rasterize(scene, scene.camera, 240, 240);
    ASSERT_GT(g.covered(), 240u * 200u);
    DeviceGBuffer dg = upload_gbuffer(compute(), g);
    DeviceScene ds = upload_scene(compute(), scene, scene.camera);
    LightingSettings settings;
    settings.shading = Shading::Vertex;
    expect_kept(render_direct_lighting(compute(), ds, dg, settings), "vertex shading", false);
}

TEST_P(Saturation, MoreSamplesThanTheSumsHoldAreRefused) {
    Scene scene = test::lighting_test_scene();
    GBuffer g = rasterize(scene, scene.camera, 4, 4);
    TraceScene trace = prepare_trace_scene(scene);
    DeviceGBuffer dg = upload_gbuffer(compute(), g);
    PathTracer tracer(compute(), scene, trace, scene.camera, dg, PathTraceSettings{});
    EXPECT_THROW(tracer.add_samples(CLS_MAX_SAMPLES + 1u), InputError);
}

INSTANTIATE_TEST_SUITE_P(AllDevices, Saturation, testing::ValuesIn(test::test_devices()), test::device_test_name);

}  // namespace
}  // namespace clshade
