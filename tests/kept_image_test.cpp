// Passes written into a kept image (enqueue_direct_lighting_into, reuse_pass_image): the frame
// a new image gets, to the bit, whatever an earlier frame left in the kept one, on every device.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "bench/bench_scene.hpp"
#include "common/error.hpp"
#include "passes/device_gbuffer.hpp"
#include "passes/direct_lighting.hpp"
#include "raster/gbuffer.hpp"
#include "support/devices.hpp"
#include "support/test_scenes.hpp"

namespace clshade {
namespace {

class KeptImage : public test::OnEachDevice {};

// A kept image holding what no pass writes: a NaN in red, values no lit pixel has elsewhere.
cl::Buffer image_of_an_earlier_frame(ComputeContext& compute, uint32_t width, uint32_t height) {
    const float earlier[4] = {std::nanf(""), -7.0f, 1e30f, -0.25f};
    return allocate_image(compute, width, height, earlier);
}

struct Case {
    Shading shading;
    bool textured;
};
const Case cases[] = {
    {Shading::Fragment, false}, {Shading::Fragment, true}, {Shading::Vertex, false}, {Shading::Vertex, true}};

std::string describe(const Case& k) {
    return to_string(k.shading) + (k.textured ? ", textured" : "");
}

TEST_P(KeptImage, APartlyCoveredFrameIsTheOneANewImageGets) {
    // Pixels no triangle covers must get the background again, not the earlier frame's values;
    // each shading's kernels (vertex shading's colour and light interpolations) write the image.
    for (const Case& k : cases) {
        SCOPED_TRACE(describe(k));
        Scene scene = test::lighting_test_scene();
        if (k.textured) test::add_random_textures(scene, 31);
        std::mt19937 rng(97531);
        scene.lights = test::random_lights(rng, 5, test::AllKinds);
        const GBuffer g = rasterize(scene, scene.camera, 173, 97);
        ASSERT_GT(g.covered(), 0u);
        ASSERT_LT(g.covered(), size_t(173) * 97);
        const DeviceScene device_scene = upload_scene(compute(), scene, scene.camera);
        const DeviceGBuffer device_g = upload_gbuffer(compute(), g);
        LightingSettings settings;
        settings.shading = k.shading;
        settings.background[0] = -1.0f, settings.background[1] = 2.0f;  // unwritten pixels show
        settings.background[2] = -3.0f, settings.background[3] = 0.5f;
        const Image fresh = render_direct_lighting(compute(), device_scene, device_g, settings);

        const cl::Buffer kept = image_of_an_earlier_frame(compute(), g.width, g.height);
        enqueue_direct_lighting_into(compute(), device_scene, device_g, settings, kept);
        EXPECT_TRUE(same_bits(read_back_image(compute(), kept, g.width, g.height), fresh));
        // and again over the frame it now holds
        enqueue_direct_lighting_into(compute(), device_scene, device_g, settings, kept);
        EXPECT_TRUE(same_bits(read_back_image(compute(), kept, g.width, g.height), fresh));
    }
}

TEST_P(KeptImage, AFullyCoveredFrameOverwritesEveryPixel) {
    // Every pixel covered: the pass fills nothing first, so each pixel must be the pass's own.
    Scene scene = bench_scene().scene;
    scene.lights = bench_lights(3, scene.bounds_min, scene.bounds_max);
    const GBuffer g = rasterize(scene, scene.camera, 96, 54);
    ASSERT_EQ(g.covered(), size_t(96) * 54);
    const DeviceScene device_scene = upload_scene(compute(), scene, scene.camera);
    const DeviceGBuffer device_g = upload_gbuffer(compute(), g);
    for (Shading shading : {Shading::Fragment, Shading::Vertex}) {
        SCOPED_TRACE(to_string(shading));
        LightingSettings settings;
        settings.shading = shading;
        const Image fresh = render_direct_lighting(compute(), device_scene, device_g, settings);
        const cl::Buffer kept = image_of_an_earlier_frame(compute(), g.width, g.height);
        enqueue_direct_lighting_into(compute(), device_scene, device_g, settings, kept);
        const Image reused = read_back_image(compute(), kept, g.width, g.height);
        EXPECT_TRUE(same_bits(reused, fresh));
        size_t earlier = 0;
        for (size_t i = 0; i < reused.rgba.size(); i += 4) earlier += reused.rgba[i + 1] == -7.0f;
        EXPECT_EQ(earlier, 0u);
    }
}

TEST_P(KeptImage, AnImageTooSmallForTheFrameIsRefused) {
    Scene scene = test::lighting_test_scene();
    const GBuffer g = rasterize(scene, scene.camera, 40, 30);
    const DeviceScene device_scene = upload_scene(compute(), scene, scene.camera);
    const DeviceGBuffer device_g = upload_gbuffer(compute(), g);
    const cl::Buffer small = image_of_an_earlier_frame(compute(), 40, 29);
    try {
        enqueue_direct_lighting_into(compute(), device_scene, device_g, LightingSettings{}, small);
        FAIL() << "a 40x29 image was accepted for a 40x30 frame";
    } catch (const RuntimeError& e) {
        EXPECT_NE(std::string(e.what()).find("40x30"), std::string::npos) << e.what();
    }
    EXPECT_THROW(reuse_pass_image(compute(), small, device_g, LightingSettings{}.background), RuntimeError);
}

INSTANTIATE_TEST_SUITE_P(AllDevices, KeptImage, testing::ValuesIn(test::test_devices()),
                         test::device_test_name);

}  // namespace
}  // namespace clshade
