// Texels in a buffer or in a 1D image over it (passes/texel_storage.hpp, kernels/texel_source.h):
// every pass gives the same colours to the bit either way, on every device that can hold the
// texels in an image, since the kernels filter the same float4s with the same arithmetic and
// only the reads move. The scenes carry every texture kind, mip levels, normal textures and
// alpha masks (with shadows and an alpha-masked lamp), so that each place the kernels read
// texels is reached. The buffer-storage passes are checked against the double-precision
// reference elsewhere (texture_shading_test, normal_texture_test, alpha_mask_test,
// path_trace_test).
#include "passes/texel_storage.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <span>

#include "bvh/bvh.hpp"
#include "common/error.hpp"
#include "passes/direct_lighting.hpp"
#include "passes/path_tracing.hpp"
#include "support/devices.hpp"
#include "support/test_scenes.hpp"

namespace clshade {
namespace {

// Every texture kind, normal textures and alpha masks on scene s (and on material `lamp`, an
// emitter, if >= 0).
void texture_everything(Scene& s, int lamp = -1) {
    test::add_random_textures(s, 41, 0.1f);
    test::add_random_normal_textures(s, 43);
    test::add_random_alpha_masks(s, 47, lamp);
}

// The direct pass's scene: the lighting test scene, textured, under random lights of every kind.
Scene direct_scene() {
    Scene s = test::lighting_test_scene();
    texture_everything(s);
    std::mt19937 rng(49);
    s.lights = test::random_lights(rng, 5, test::AllKinds);
    return s;
}

// The path tracer's: the stochastic test scene, textured, its lamp (the last material)
// alpha-masked and emitting through a texture, so that light sampling reads texels too.
Scene path_scene() {
    Scene s = test::stochastic_test_scene(4);
    texture_everything(s, int(s.materials.size() - 1));
    s.materials.back().emissive_texture.index = 3;
    return s;
}

// Values that differ in their bits (a -0 is not a +0 here).
size_t differing_bits(const float* a, const float* b, size_t count) {
    size_t differing = 0;
    for (size_t i = 0; i < count; ++i) differing += std::memcmp(a + i, b + i, sizeof(float)) != 0;
    return differing;
}

size_t differing_bits(std::span<const std::array<float, 4>> a, std::span<const std::array<float, 4>> b) {
    return a.size() != b.size() ? std::max(a.size(), b.size()) * 4
                                : differing_bits(a.data()->data(), b.data()->data(), 4 * a.size());
}

class TexelStorageOnEachDevice : public test::OnEachDevice {
protected:
    void SetUp() override {
        const std::string why_not = image_texels_unsupported(compute(), 1024);
        if (!why_not.empty()) GTEST_SKIP() << "this device holds no texels in images: " << why_not;
    }
};

TEST_P(TexelStorageOnEachDevice, AutoKeepsCpusOnTheBufferAndImageIsAnImage) {
    const Scene s = direct_scene();
    const bool cpu = (compute().device().getInfo<CL_DEVICE_TYPE>() & CL_DEVICE_TYPE_CPU) != 0;
    EXPECT_FALSE(upload_scene(compute(), s, s.camera, nullptr, TexelStorage::Buffer).texels.in_image);
    EXPECT_TRUE(upload_scene(compute(), s, s.camera, nullptr, TexelStorage::Image).texels.in_image);
    EXPECT_EQ(upload_scene(compute(), s, s.camera, nullptr, TexelStorage::Auto).texels.in_image, !cpu);
    // A scene without textures reads its placeholder texel from the buffer: its kernels have
    // no texture code to read an image.
    const Scene plain = test::lighting_test_scene();
    EXPECT_FALSE(upload_scene(compute(), plain, plain.camera, nullptr, TexelStorage::Image).texels.in_image);
}

TEST_P(TexelStorageOnEachDevice, MoreTexelsThanTheDevicesImagesHoldAreRefused) {
    const size_t most = compute().device().getInfo<CL_DEVICE_IMAGE_MAX_BUFFER_SIZE>();
    EXPECT_EQ(image_texels_unsupported(compute(), most), "");
    const std::string why_not = image_texels_unsupported(compute(), most + 1);
    EXPECT_NE(why_not.find("CL_DEVICE_IMAGE_MAX_BUFFER_SIZE"), std::string::npos) << why_not;
}

TEST_P(TexelStorageOnEachDevice, TheDirectPassGivesTheSameColours) {
    const Scene s = direct_scene();
    const Bvh bvh = build_bvh(s);
    // 161 x 91: groups of 8 or 16 pixels for the lanes kernel and a remainder for the scalar one.
    const GBuffer g = rasterize(s, s.camera, 161, 91);
    const DeviceGBuffer dg = upload_gbuffer(compute(), g);
    const DeviceScene in_buffer = upload_scene(compute(), s, s.camera, &bvh, TexelStorage::Buffer);
    const DeviceScene in_image = upload_scene(compute(), s, s.camera, &bvh, TexelStorage::Image);
    ASSERT_TRUE(in_image.texels.in_image);
    for (Shading shading : {Shading::Fragment, Shading::Vertex})
        for (bool shadows : {false, true}) {
            LightingSettings settings;
            settings.shading = shading;
            settings.shadows = shadows;  // through alpha-masked occluders
            const Image a = render_direct_lighting(compute(), in_buffer, dg, settings);
            const Image b = render_direct_lighting(compute(), in_image, dg, settings);
            ASSERT_EQ(a.rgba.size(), b.rgba.size());
            EXPECT_EQ(differing_bits(a.rgba.data(), b.rgba.data(), a.rgba.size()), 0u)
                << to_string(shading) << (shadows ? " with shadows" : "");
            // Not two blank frames: most covered pixels are lit.
            size_t lit = 0;
            for (size_t i = 0; i < g.covered(); ++i) lit += a.rgba[size_t(g.pixel[i]) * 4] > 0.0f;
            EXPECT_GT(lit, g.covered() / 2);
        }
}

TEST_P(TexelStorageOnEachDevice, ThePathTracerGivesTheSameSamples) {
    const Scene s = path_scene();
    const GBuffer g = rasterize(s, s.camera, 40, 24);
    const TraceScene trace = prepare_trace_scene(s);
    const DeviceGBuffer dg = upload_gbuffer(compute(), g);
    for (PathKernel kernel : {PathKernel::Megakernel, PathKernel::Wavefront})
        for (bool camera_rays : {false, true}) {
            std::vector<PixelStatistics> results;
            for (TexelStorage storage : {TexelStorage::Buffer, TexelStorage::Image}) {
                PathTraceSettings settings;
                settings.kernel = kernel;
                settings.seed = 5;
                settings.bounces = 4;
                settings.texels = storage;
                if (camera_rays) settings.filter = PixelFilter{PixelFilterKind::Gaussian, 3.0};
                PathTracer tracer(compute(), s, trace, s.camera, dg, settings);
                EXPECT_EQ(tracer.texels_in_image(), storage == TexelStorage::Image);
                tracer.add_samples(3);
                results.push_back(tracer.statistics());
            }
            const std::string what = to_string(kernel) + (camera_rays ? ", camera rays" : ", pixel centres");
            ASSERT_GT(results[0].sum.size(), 100u) << what;
            EXPECT_EQ(differing_bits(results[0].sum, results[1].sum), 0u) << what;
            EXPECT_EQ(differing_bits(results[0].squares, results[1].squares), 0u) << what;
            size_t lit = 0;
            for (const auto& v : results[0].sum) lit += v[0] + v[1] + v[2] > 0;
            EXPECT_GT(lit, results[0].sum.size() / 2) << what;
        }
}

INSTANTIATE_TEST_SUITE_P(AllDevices, TexelStorageOnEachDevice, testing::ValuesIn(test::test_devices()),
                         test::device_test_name);

TEST(TexelStorageNames, ParseWhatTheyPrint) {
    for (TexelStorage s : {TexelStorage::Auto, TexelStorage::Buffer, TexelStorage::Image})
        EXPECT_EQ(parse_texel_storage(to_string(s)), s);
    EXPECT_THROW(parse_texel_storage("texture"), InputError);
}

}  // namespace
}  // namespace clshade
