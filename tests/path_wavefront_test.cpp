// The stochastic pass's wavefront schedule (kernels/path_wavefront.cl) against its megakernel
// (kernels/path_trace.cl): the same samples, bit for bit. Both call the same step functions
// (kernels/path_common.h) in the same order per path, and the wavefront adds each pixel's
// samples of a pass in the same order into the same compensated sums, so every running sum
// must be identical to the last bit: no tolerance. The megakernel is in turn checked against
// the double-precision reference (path_trace_test.cpp, path_known_answers_test.cpp).
#include <gtest/gtest.h>

#include <cstring>
#include <numeric>
#include <span>

#include "passes/path_tracing.hpp"
#include "support/devices.hpp"
#include "support/test_scenes.hpp"

namespace clshade {
namespace {

struct WavefrontCase {
    std::string name;
    unsigned lights = 3;        // random punctual lights of every kind
    bool emitters = true;       // the scene's emissive panel (an area light)
    bool camera_rays = false;   // a pixel filter: first hits found by camera rays
    bool textured = false;  // test::add_random_(normal_)textures, vertex colours, both specular textures and
                            // unlit materials, the lamp's emission through a texture
    bool alpha_masked =
        false;  // test::add_random_textures, add_random_alpha_masks (the lamp's too) and vertex alpha
    bool orthographic = false;  // an orthographic camera in the scene's place
    LightingModel model = LightingModel::BlinnPhong;
    uint32_t bounces = 4;
    glm::vec3 environment{0.0f};
    size_t wave_paths = 0;   // 0: the default; else small, so a pass is many chunks
    bool half_live = false;  // adaptive sampling's smaller work list after the first pass
};

void PrintTo(const WavefrontCase& c, std::ostream* out) {
    *out << c.name;
}

std::vector<WavefrontCase> cases() {
    std::vector<WavefrontCase> all;
    all.push_back({.name = "pixel_centre"});
    all.push_back({.name = "camera_rays", .camera_rays = true});
    all.push_back({.name = "textured_pixel_centre", .textured = true});
    all.push_back({.name = "textured_camera_rays", .camera_rays = true, .textured = true});
    all.push_back({.name = "alpha_masked_camera_rays", .camera_rays = true, .alpha_masked = true});
    all.push_back({.name = "alpha_masked_small_waves", .alpha_masked = true, .wave_paths = 83});
    all.push_back({.name = "orthographic_camera_rays", .camera_rays = true, .orthographic = true});
    all.push_back({.name = "lambert", .model = LightingModel::Lambert});
    all.push_back({.name = "phong_camera_rays", .camera_rays = true, .model = LightingModel::Phong});
    // Waves of 97 paths: the covered pixels in many chunks, the last one short.
    all.push_back({.name = "small_waves", .wave_paths = 97, .half_live = true});
    all.push_back({.name = "small_waves_camera_rays", .camera_rays = true, .wave_paths = 61});
    // Punctual lights only: the megakernel traces their shadow rays in pairs, an odd one with the
    // path's next ray; the wavefront schedule traces each alone.
    all.push_back({.name = "punctual_only_odd", .lights = 3, .emitters = false});
    all.push_back(
        {.name = "punctual_only_even_camera_rays", .lights = 4, .emitters = false, .camera_rays = true});
    // No punctual light and no emitter: nothing to shadow, light from the environment only.
    all.push_back({.name = "environment_only",
                   .lights = 0,
                   .emitters = false,
                   .camera_rays = true,
                   .environment = {0.3f, 0.5f, 0.7f}});
    // Paths of one segment, and emission only.
    all.push_back({.name = "one_bounce", .bounces = 1});
    all.push_back({.name = "no_bounce", .camera_rays = true, .bounces = 0});
    return all;
}

using Param = std::tuple<test::TestDevice, WavefrontCase>;
class Wavefront : public testing::TestWithParam<Param> {};

// Bit-for-bit equality of two arrays of float quadruples (a -0 is not a +0 here).
size_t differing_values(std::span<const std::array<float, 4>> a, std::span<const std::array<float, 4>> b) {
    size_t differing = 0;
    for (size_t i = 0; i < a.size(); ++i)
        for (int c = 0; c < 4; ++c) differing += std::memcmp(&a[i][c], &b[i][c], sizeof(float)) != 0;
    return differing;
}

TEST_P(Wavefront, GivesTheMegakernelsSamplesBitForBit) {
    const auto& [device, c] = GetParam();
    ComputeContext compute(all_devices().at(device.index));
    Scene scene = test::stochastic_test_scene(c.lights);
    if (!c.emitters)
        for (Material& m : scene.materials) m.emission = glm::vec3(0.0f);  // the panel and the glowing sphere
    if (c.textured) {
        test::add_random_textures(scene, 23, 0.1f);
        test::add_random_normal_textures(scene, 31);
        test::add_random_vertex_colours(scene, 41);
        test::add_random_specular_glossiness(scene, 47);
        test::add_random_specular_textures(scene, 53);
        test::add_unlit_materials(scene);
        scene.materials.back().emissive_texture.index = 3;
    }
    if (c.alpha_masked) {
        test::add_random_textures(scene, 23, 0.1f);
        test::add_random_alpha_masks(scene, 37, int(scene.materials.size() - 1));
        // Vertex alpha: alone on material 1, times the texture's on the ground (5).
        test::add_random_vertex_colours(scene, 43);
        scene.materials[1].alpha_cutoff = 0.4f;
    }
    if (c.orthographic) {
        scene.camera.orthographic = true;
        scene.camera.ymag = 3.5f;
        scene.camera.znear = 0.0f;
        scene.camera.zfar = 40.0f;
    }
    GBuffer g = rasterize(scene, scene.camera, 40, 24);
    TraceScene trace = prepare_trace_scene(scene);
    ASSERT_EQ(trace.emitters.emitters.empty(), !c.emitters);
    DeviceGBuffer dg = upload_gbuffer(compute, g);
    PathTraceSettings settings;
    settings.model = c.model;
    settings.bounces = c.bounces;
    settings.seed = 11;
    settings.environment = c.environment;
    if (c.camera_rays) settings.filter = PixelFilter{PixelFilterKind::Gaussian, 3.0};

    std::vector<PixelStatistics> results;
    for (PathKernel kernel : {PathKernel::Megakernel, PathKernel::Wavefront}) {
        settings.kernel = kernel;
        settings.wave_paths = c.wave_paths;
        PathTracer tracer(compute, scene, trace, scene.camera, dg, settings);
        tracer.warm_up();
        tracer.add_samples(3);
        if (c.half_live) {
            std::vector<uint32_t> every_other;
            for (uint32_t slot = 1; slot < tracer.pixels().size(); slot += 2) every_other.push_back(slot);
            tracer.set_live(every_other);
        }
        tracer.add_samples(2);  // a second pass: its sample indices go on from the first's
        results.push_back(tracer.statistics());
    }
    const PixelStatistics& mega = results[0];
    const PixelStatistics& wave = results[1];
    ASSERT_EQ(mega.size(), wave.size());
    ASSERT_GT(mega.size(), 100u);
    EXPECT_EQ(mega.samples, wave.samples);
    EXPECT_EQ(differing_values(mega.sum, wave.sum), 0u);
    EXPECT_EQ(differing_values(mega.sum_compensation, wave.sum_compensation), 0u);
    EXPECT_EQ(differing_values(mega.squares, wave.squares), 0u);
    EXPECT_EQ(differing_values(mega.squares_compensation, wave.squares_compensation), 0u);
    // Not a comparison of two blank frames: most pixels carry light (with no bounce, only
    // those that see the lamp).
    size_t lit = 0;
    for (const auto& s : mega.sum) lit += s[0] + s[1] + s[2] > 0;
    EXPECT_GT(lit, c.bounces == 0 ? 10u : mega.size() / 2);
}

// The default wave: as many paths as the live pixels here, within the device's memory.
TEST(WavefrontWaves, DefaultWaveHoldsAFrameOrFitsTheDevice) {
    DeviceInfo big;
    big.global_memory = uint64_t(16) << 30;
    big.max_allocation = uint64_t(4) << 30;
    EXPECT_EQ(wavefront_wave_paths(big, 4, 1000), 1000u);
    EXPECT_EQ(wavefront_wave_paths(big, 4, 3840 * 2160), size_t(1) << 20);  // a 4K frame: 8 waves
    DeviceInfo small = big;
    small.global_memory = uint64_t(64) << 20;  // 64 MiB: half of it for the wave
    const size_t wave = wavefront_wave_paths(small, 4, 3840 * 2160);
    EXPECT_LT(wave, size_t(1) << 20);
    EXPECT_GT(wave, 10000u);
    DeviceInfo tiny_buffers = big;
    tiny_buffers.max_allocation = 1 << 20;  // 1 MiB buffers: 64 B of pass sums per path
    EXPECT_EQ(wavefront_wave_paths(tiny_buffers, 2, 3840 * 2160), (size_t(1) << 20) / 64);
    EXPECT_EQ(wavefront_wave_paths(big, 4, 0), 1u);
}

TEST(PathKernelNames, ParseAndPrint) {
    EXPECT_EQ(parse_path_kernel("wavefront"), PathKernel::Wavefront);
    EXPECT_EQ(parse_path_kernel(to_string(PathKernel::Megakernel)), PathKernel::Megakernel);
    EXPECT_THROW(parse_path_kernel("mega"), InputError);
}

std::string param_name(const testing::TestParamInfo<Param>& info) {
    return test::device_test_name({std::get<0>(info.param), info.index}) + "_" + std::get<1>(info.param).name;
}

INSTANTIATE_TEST_SUITE_P(AllDevices, Wavefront,
                         testing::Combine(testing::ValuesIn(test::test_devices()),
                                          testing::ValuesIn(cases())),
                         param_name);

}  // namespace
}  // namespace clshade
