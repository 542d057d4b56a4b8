// The stochastic pass: sample-exact agreement with the double-precision reference, and
// agreement with the direct pass where the two must be equal.
#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

#include "passes/direct_lighting.hpp"
#include "passes/path_tracing.hpp"
#include "reference/direct_lighting_reference.hpp"
#include "reference/path_trace_reference.hpp"
#include "support/devices.hpp"
#include "support/lighting_check.hpp"
#include "support/test_scenes.hpp"

namespace clshade {
namespace {

// A pixel agrees when kernel and reference means are this close, relative to the larger of
// the reference and 1e-3 of the frame's brightest pixel. Paths that take the same branches
// differ by float rounding along up to 4 segments (directions to ~1e-6, throughput products
// to ~1e-5); 1e-3 leaves room for the lobe's amplification of direction errors at n = 1000.
constexpr double sample_exact_tolerance = 1e-3;
// Pixels where float and double paths take different branches (a hit on one side of an edge
// or not, a roulette or lobe choice at its threshold) differ by a whole sample; with 4 spp
// over ~1300 pixels we allow this fraction of them.
constexpr double divergent_pixel_fraction = 0.02;
// Pixels darker than this fraction of the frame's brightest are compared absolutely, at the
// same tolerance: their relative error says nothing about the estimator.
constexpr double dark_pixel_fraction = 1e-3;

// How each sample finds its first hit: the G-buffer's pixel centre, or a camera ray through
// a Gaussian pixel filter (offsets up to 1.5 px, so neighbours' geometry is seen too).
enum class FirstHit { PixelCentre, FilteredCameraRay };
void PrintTo(FirstHit v, std::ostream* out) { *out << (v == FirstHit::PixelCentre ? "pixel centre" : "camera rays"); }

using Param = std::tuple<test::TestDevice, LightingModel>;
class PathTrace : public testing::TestWithParam<Param> {};
// The camera: the scene's perspective one, or an orthographic one in its place (parallel rays;
// the viewer in the same direction from every point).
enum class Projection { Perspective, Orthographic };
void PrintTo(Projection v, std::ostream* out) { *out << (v == Projection::Perspective ? "perspective" : "orthographic"); }
// The scene's materials as they are, or textured (test::add_random_textures,
// add_random_normal_textures, add_random_vertex_colours, add_random_specular_glossiness,
// add_random_specular_textures and add_unlit_materials (two unlit emitters, textured and coloured), and the
// lamp panel's emission through a texture, so that light sampling meets it), or textured with alpha masks
// (test::add_random_alpha_masks, the lamp panel's too, and vertex alpha: every kind of ray
// passes cut-out points, and light sampling meets them).
enum class Texturing { None, Textured, AlphaMasked };
const char* to_string(Texturing v) {
    return v == Texturing::None ? "untextured" : v == Texturing::Textured ? "textured" : "alpha_masked";
}
void PrintTo(Texturing v, std::ostream* out) {
    *out << to_string(v);
}
using ExactParam =
    std::tuple<test::TestDevice, LightingModel, SamplerKind, FirstHit, BvhLayout, Projection, Texturing>;
class PathTraceSampleExact : public testing::TestWithParam<ExactParam> {};

TEST_P(PathTraceSampleExact, MatchesReferenceSampleForSample) {
    const auto& [device, model, sampler, first_hit, layout, projection, texturing] = GetParam();
    ComputeContext compute(all_devices().at(device.index));
    Scene scene = test::stochastic_test_scene(3);
    // Texels a few pixels wide: where a texel is a fraction of a pixel (uv_scale 1 here), the
    // float camera ray's hit and the double one's, apart by rounding, land on different texels
    // often enough to be a whole sample apart in 2.5 % of pixels (aliasing, which the direct
    // pass's test bounds pixel by pixel instead: texture_shading_test.cpp).
    if (texturing == Texturing::Textured) {
        test::add_random_textures(scene, 23, 0.1f);
        test::add_random_normal_textures(scene, 31);
        test::add_random_vertex_colours(scene, 41);
        test::add_random_specular_glossiness(scene, 47);
        test::add_random_specular_textures(scene, 53);
        test::add_unlit_materials(scene);
        scene.materials.back().emissive_texture.index = 3;
    }
    if (texturing == Texturing::AlphaMasked) {
        test::add_random_textures(scene, 23, 0.1f);
        test::add_random_alpha_masks(scene, 37, int(scene.materials.size() - 1));
        // Vertex alpha: alone on material 1, times the texture's on the ground (5).
        test::add_random_vertex_colours(scene, 43);
        scene.materials[1].alpha_cutoff = 0.4f;
    }
    if (projection == Projection::Orthographic) {
        scene.camera.orthographic = true;
        scene.camera.ymag = 3.5f;  // about what the perspective camera sees at the spheres
        scene.camera.znear = 0.0f;
        scene.camera.zfar = 40.0f;
    }
    GBuffer g = rasterize(scene, scene.camera, 48, 27);
    TraceScene trace = prepare_trace_scene(scene);
    ASSERT_FALSE(trace.emitters.emitters.empty());
    DeviceGBuffer dg = upload_gbuffer(compute, g);
    PathTraceSettings settings;
    settings.model = model;
    settings.bounces = 4;
    settings.seed = 7;
    settings.sampler = sampler;
    settings.bvh = layout;
    if (first_hit == FirstHit::FilteredCameraRay) settings.filter = PixelFilter{PixelFilterKind::Gaussian, 3.0};
    PathTracer tracer(compute, scene, trace, scene.camera, dg, settings);
    tracer.add_samples(2);
    tracer.add_samples(2);  // two passes: the counter continues where the first stopped
    const float background[4] = {-1, -1, -1, 0};
    Image kernel = tracer.mean(background);
    ReferencePathFrame reference = reference_path_trace(scene, trace, scene.camera, g, settings, 0, 4);

    // The pixels sampled: the covered ones, or with a filter every pixel of the frame.
    std::vector<uint32_t> pixels(g.pixel.begin(), g.pixel.end());
    if (settings.filter) {
        pixels.resize(size_t(g.width) * g.height);
        std::iota(pixels.begin(), pixels.end(), 0u);
    }
    double frame_max = 0;
    for (uint32_t p : pixels)
        for (int c = 0; c < 3; ++c) frame_max = std::max<double>(frame_max, reference.mean.rgba[p * 4 + c]);
    ASSERT_GT(frame_max, 0.1);
    size_t divergent = 0, lit = 0, partial = 0;
    for (uint32_t p : pixels) {
        const float* k = &kernel.rgba[p * 4];
        const float* r = &reference.mean.rgba[p * 4];
        bool differs = false;
        for (int c = 0; c < 3; ++c) {
            ASSERT_TRUE(std::isfinite(k[c]));
            differs |= std::fabs(k[c] - r[c]) > sample_exact_tolerance * std::max<double>(r[c], dark_pixel_fraction * frame_max);
        }
        differs |= k[3] != r[3];  // coverage: a count of hits over the sample count
        divergent += differs;
        lit += r[0] + r[1] + r[2] > 0;
        partial += r[3] > 0 && r[3] < 1;
    }
    std::printf("    %zu of %zu pixels diverge (%zu lit, %zu partly covered)\n", divergent, pixels.size(), lit, partial);
    EXPECT_GT(lit, pixels.size() / 2);
    EXPECT_LE(double(divergent), divergent_pixel_fraction * double(pixels.size()));
    // Pixels where the reference of a changed scene (the same first hits) differs from this
    // one's as a divergent pixel does: in colour past the tolerance, or in coverage.
    auto pixels_moved_by = [&](const Scene& changed) {
        const ReferencePathFrame other =
            reference_path_trace(changed, trace, scene.camera, g, settings, 0, 4);
        size_t moved = 0;
        for (uint32_t p : pixels) {
            const float* r = &reference.mean.rgba[p * 4];
            const float* o = &other.mean.rgba[p * 4];
            bool differs = r[3] != o[3];
            for (int c = 0; c < 3; ++c)
                differs |= std::fabs(r[c] - o[c]) >
                           sample_exact_tolerance * std::max<double>(r[c], dark_pixel_fraction * frame_max);
            moved += differs;
        }
        return moved;
    };
    if (texturing == Texturing::Textured) {
        // The normal textures mattered: without them the reference moves many more pixels
        // past the tolerance than kernel and reference differ by.
        Scene untilted = scene;
        for (Material& m : untilted.materials) m.normal_texture.index = -1;
        EXPECT_GT(pixels_moved_by(untilted), 4 * divergent_pixel_fraction * double(pixels.size()));
        // So did the vertex colours, at the first hit and the traced ones.
        Scene uncoloured = scene;
        for (Material& m : uncoloured.materials) m.vertex_coloured = false;
        EXPECT_GT(pixels_moved_by(uncoloured), 4 * divergent_pixel_fraction * double(pixels.size()));
        // And the specular-glossiness texture.
        Scene factors_alone = scene;
        for (Material& m : factors_alone.materials) m.specular_glossiness_texture.index = -1;
        EXPECT_GT(pixels_moved_by(factors_alone), 4 * divergent_pixel_fraction * double(pixels.size()));
        // And the unlit emitters' texels and colours, seen directly and by the light they give.
        Scene unlit_factors = scene;
        for (Material& m : unlit_factors.materials)
            if (m.unlit) m.base_color_texture.index = -1, m.vertex_coloured = false;
        EXPECT_GT(pixels_moved_by(unlit_factors), 4 * divergent_pixel_fraction * double(pixels.size()));
    }
    if (texturing == Texturing::AlphaMasked) {
        // The masks mattered to the traced rays: with every triangle whole, the reference
        // moves many more pixels than kernel and reference differ by.
        Scene whole = scene;
        for (Material& m : whole.materials) m.alpha_cutoff = -1.0f;
        EXPECT_GT(pixels_moved_by(whole), 4 * divergent_pixel_fraction * double(pixels.size()));
    }
    if (settings.filter) {
        EXPECT_GT(partial, 0u);  // the frame has edges: some pixels must be partly covered
    } else {
        // Uncovered pixels keep the background.
        for (uint32_t p = 0; p < g.width * g.height; ++p)
            if (reference.mean.rgba[p * 4 + 3] == 0) {
                ASSERT_EQ(kernel.rgba[p * 4], -1.0f);
            }
    }
}

TEST_P(PathTrace, OneBounceWithPointLightsEqualsTheDirectPass) {
    const auto& [device, model] = GetParam();
    ComputeContext compute(all_devices().at(device.index));
    // An analytic sphere G-buffer (exact normals, no tessellation) and no triangles to cast
    // shadows: with point lights only, next-event estimation is deterministic and the
    // BSDF-sampled ray finds no emitter, so every sample must equal the direct pass with
    // physical normalisation.
    Scene scene;
    scene.materials = {test::lighting_test_scene().materials[2]};  // glossy, n = 20
    scene.camera = test::origin_camera(0.6f);
    std::mt19937 rng(5);
    scene.lights = test::random_lights(rng, 4, test::Point);
    for (auto& light : scene.lights) light.position += glm::vec3(0, 0, -5);  // around the sphere
    GBuffer g = test::analytic_sphere_gbuffer(64, 48, 0.6f, {0, 0, -5}, 1.5f);
    DeviceGBuffer dg = upload_gbuffer(compute, g);
    TraceScene trace = prepare_trace_scene(scene);
    PathTraceSettings settings;
    settings.model = model;
    settings.bounces = 1;
    PathTracer tracer(compute, scene, trace, scene.camera, dg, settings);
    tracer.add_samples(3);
    const float background[4] = {0, 0, 0, 0};
    Image stochastic = tracer.mean(background);
    LightingSettings direct;
    direct.model = model;
    direct.normalization = Normalization::Physical;
    Image deterministic = render_direct_lighting(compute, upload_scene(compute, scene, scene.camera), dg, direct);
    // Both are float computations of the same sum (the direct pass in vector lanes, the path
    // tracer one pixel at a time): each must lie within the float error bound of the
    // double-precision direct reference, and so they agree with each other to twice that.
    ReferenceFrame reference = reference_direct_lighting(scene, scene.camera, g, direct);
    test::LightingComparison stochastic_error = test::compare_lighting(stochastic, reference);
    test::LightingComparison direct_error = test::compare_lighting(deterministic, reference);
    EXPECT_EQ(stochastic_error.over_tolerance, 0u) << stochastic_error.describe();
    EXPECT_EQ(direct_error.over_tolerance, 0u) << direct_error.describe();
    size_t lit = 0;
    for (uint32_t p : g.pixel)
        for (int c = 0; c < 3; ++c) lit += reference.image.rgba[p * 4 + c] > 0;
    EXPECT_GT(lit, g.covered());
}

// The two BVH layouts find the same hits, so the same samples give the same image: bit for
// bit except where a ray meets two triangles at exactly the same distance (a shared edge),
// which each traversal may resolve to a different one of the two.
TEST_P(PathTrace, WideAndBinaryBvhGiveTheSameImage) {
    const auto& [device, model] = GetParam();
    ComputeContext compute(all_devices().at(device.index));
    Scene scene = test::stochastic_test_scene(3);
    GBuffer g = rasterize(scene, scene.camera, 64, 36);
    TraceScene trace = prepare_trace_scene(scene);
    DeviceGBuffer dg = upload_gbuffer(compute, g);
    PathTraceSettings settings;
    settings.model = model;
    settings.bounces = 4;
    settings.filter = PixelFilter{PixelFilterKind::Gaussian, 3.0};
    const float background[4] = {0, 0, 0, 0};
    std::vector<Image> images;
    for (BvhLayout layout : {BvhLayout::Wide, BvhLayout::Binary}) {
        settings.bvh = layout;
        PathTracer tracer(compute, scene, trace, scene.camera, dg, settings);
        tracer.add_samples(8);
        images.push_back(tracer.mean(background));
    }
    size_t differing = 0;
    for (size_t p = 0; p < images[0].rgba.size() / 4; ++p)
        for (int c = 0; c < 4; ++c) differing += images[0].rgba[p * 4 + size_t(c)] != images[1].rgba[p * 4 + size_t(c)];
    // A tie changes the normal and material at one path vertex of one sample: rare. 0 or a
    // handful of 9216 values; a traversal that lost or invented hits differs in hundreds.
    constexpr size_t tie_limit = 20;
    std::printf("    %zu of %zu values differ\n", differing, images[0].rgba.size());
    EXPECT_LE(differing, tie_limit);
}

std::string param_name(const testing::TestParamInfo<Param>& info) {
    std::string name = test::device_test_name({std::get<0>(info.param), info.index}) + "_" + to_string(std::get<1>(info.param));
    for (auto& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return name;
}

std::string exact_param_name(const testing::TestParamInfo<ExactParam>& info) {
    const auto& [device, model, sampler, first_hit, layout, projection, texturing] = info.param;
    std::string name = param_name({{device, model}, info.index}) + "_" + to_string(sampler) +
                       (first_hit == FirstHit::PixelCentre ? "_pixel_centre" : "_camera_rays") + "_" +
                       to_string(layout) + (projection == Projection::Orthographic ? "_orthographic" : "") +
                       (texturing == Texturing::None ? "" : std::string("_") + to_string(texturing));
    for (auto& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return name;
}

INSTANTIATE_TEST_SUITE_P(AllDevices, PathTraceSampleExact,
                         testing::Combine(testing::ValuesIn(test::test_devices()),
                                          testing::Values(LightingModel::Lambert, LightingModel::Phong,
                                                          LightingModel::BlinnPhong),
                                          testing::Values(SamplerKind::Independent, SamplerKind::Sobol),
                                          testing::Values(FirstHit::PixelCentre, FirstHit::FilteredCameraRay),
                                          testing::Values(BvhLayout::Wide), testing::Values(Projection::Perspective),
                                          testing::Values(Texturing::None)),
                         exact_param_name);
// An orthographic camera: its parallel camera rays, and its viewer direction at every vertex.
INSTANTIATE_TEST_SUITE_P(Orthographic, PathTraceSampleExact,
                         testing::Combine(testing::ValuesIn(test::test_devices()), testing::Values(LightingModel::BlinnPhong),
                                          testing::Values(SamplerKind::Sobol),
                                          testing::Values(FirstHit::PixelCentre, FirstHit::FilteredCameraRay),
                                          testing::Values(BvhLayout::Wide), testing::Values(Projection::Orthographic),
                                          testing::Values(Texturing::None)),
                         exact_param_name);
// The binary BVH, still selectable (--bvh binary), on the case that traces the most rays.
INSTANTIATE_TEST_SUITE_P(BinaryBvh, PathTraceSampleExact,
                         testing::Combine(testing::ValuesIn(test::test_devices()), testing::Values(LightingModel::BlinnPhong),
                                          testing::Values(SamplerKind::Sobol), testing::Values(FirstHit::FilteredCameraRay),
                                          testing::Values(BvhLayout::Binary), testing::Values(Projection::Perspective),
                                          testing::Values(Texturing::None)),
                         exact_param_name);
// Base colour textures at every vertex of a path: the G-buffer's first hit and the traced ones.
INSTANTIATE_TEST_SUITE_P(Textured, PathTraceSampleExact,
                         testing::Combine(testing::ValuesIn(test::test_devices()), testing::Values(LightingModel::BlinnPhong),
                                          testing::Values(SamplerKind::Sobol),
                                          testing::Values(FirstHit::PixelCentre, FirstHit::FilteredCameraRay),
                                          testing::Values(BvhLayout::Wide), testing::Values(Projection::Perspective),
                                          testing::Values(Texturing::Textured)),
                         exact_param_name);

// Alpha masks on camera, bounce, shadow and emitter rays, through both BVH layouts' traversals.
INSTANTIATE_TEST_SUITE_P(AlphaMasked, PathTraceSampleExact,
                         testing::Combine(testing::ValuesIn(test::test_devices()),
                                          testing::Values(LightingModel::BlinnPhong),
                                          testing::Values(SamplerKind::Sobol),
                                          testing::Values(FirstHit::PixelCentre, FirstHit::FilteredCameraRay),
                                          testing::Values(BvhLayout::Wide, BvhLayout::Binary),
                                          testing::Values(Projection::Perspective),
                                          testing::Values(Texturing::AlphaMasked)),
                         exact_param_name);

INSTANTIATE_TEST_SUITE_P(AllDevices, PathTrace,
                         testing::Combine(testing::ValuesIn(test::test_devices()),
                                          testing::Values(LightingModel::Lambert, LightingModel::Phong,
                                                          LightingModel::BlinnPhong)),
                         param_name);

}  // namespace
}  // namespace clshade
