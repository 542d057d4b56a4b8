// The direct-lighting kernels against the double-precision reference over whole frames of
// a non-trivial scene: every model x normalisation x shading, each light kind alone, mixed,
// and 0 to 32 lights, on every OpenCL device.
#include "passes/direct_lighting.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>

#include "bvh/bvh.hpp"
#include "common/error.hpp"
#include "raster/gbuffer.hpp"
#include "reference/direct_lighting_reference.hpp"
#include "support/devices.hpp"
#include "support/lighting_check.hpp"
#include "support/test_scenes.hpp"

namespace clshade {
namespace {

using Param = std::tuple<test::TestDevice, LightingModel, Normalization, Shading>;

struct LightSetup {
    const char* name;
    unsigned count, kinds;
};

const LightSetup light_setups[] = {
    {"no lights (ambient only)", 0, test::AllKinds},
    {"one directional", 1, test::Directional},
    {"one point", 1, test::Point},
    {"one spot", 1, test::Spot},
    {"two directional", 2, test::Directional},
    {"three mixed (a pair and one)", 3, test::AllKinds},
    {"four mixed", 4, test::AllKinds},
    {"32 mixed", 32, test::AllKinds},
};

class DirectLighting : public testing::TestWithParam<Param> {};

// Shadow rays from the same float origin, traced in float by the kernel and in double by the
// reference, can disagree where they graze an occluder's silhouette: each such pixel is off by a
// whole light. Shadowed frames allow them up to this fraction of the values.
constexpr double shadow_edge_fraction = 0.005;

TEST_P(DirectLighting, WholeFrameMatchesReference) {
    const auto& [device, model, normalization, shading] = GetParam();
    ComputeContext compute(all_devices().at(device.index));
    Scene scene = test::lighting_test_scene();
    // 173 x 97: no multiple of a work-group size; enough pixels for every sphere's highlight.
    GBuffer g = rasterize(scene, scene.camera, 173, 97);
    ASSERT_GT(g.covered(), 173u * 97u / 2);
    DeviceGBuffer device_g = upload_gbuffer(compute, g);

    LightingSettings settings;
    settings.model = model;
    settings.normalization = normalization;
    settings.shading = shading;
    // A background no lit pixel has (negative, alpha 0.5), so unwritten pixels show.
    settings.background[0] = -1.0f, settings.background[1] = 2.0f;
    settings.background[2] = -3.0f, settings.background[3] = 0.5f;

    std::mt19937 rng(1234);
    for (const auto& setup : light_setups) {
        SCOPED_TRACE(setup.name);
        scene.lights = test::random_lights(rng, setup.count, setup.kinds);
        DeviceScene device_scene = upload_scene(compute, scene, scene.camera);
        Image kernel = render_direct_lighting(compute, device_scene, device_g, settings);
        ReferenceFrame reference = reference_direct_lighting(scene, scene.camera, g, settings);
        test::LightingComparison c = test::compare_lighting(kernel, reference);
        EXPECT_EQ(c.non_finite, 0u) << c.describe();
        EXPECT_EQ(c.over_tolerance, 0u) << c.describe();
        std::printf("    %-26s %s\n", setup.name, c.describe().c_str());
    }
}

TEST_P(DirectLighting, WithShadowsMatchesReference) {
    const auto& [device, model, normalization, shading] = GetParam();
    ComputeContext compute(all_devices().at(device.index));
    Scene scene = test::lighting_test_scene();
    std::mt19937 rng(4321);
    scene.lights = test::random_lights(rng, 6, test::AllKinds);
    GBuffer g = rasterize(scene, scene.camera, 173, 97);
    Bvh bvh = build_bvh(scene);
    LightingSettings settings;
    settings.model = model;
    settings.normalization = normalization;
    settings.shading = shading;
    settings.shadows = true;
    Image kernel = render_direct_lighting(compute, upload_scene(compute, scene, scene.camera, &bvh),
                                          upload_gbuffer(compute, g), settings);
    ReferenceFrame reference = reference_direct_lighting(scene, scene.camera, g, settings, 0, &bvh);
    test::LightingComparison c = test::compare_lighting(kernel, reference);
    settings.shadows = false;
    ReferenceFrame unshadowed = reference_direct_lighting(scene, scene.camera, g, settings);
    size_t darker = 0;
    for (size_t i = 0; i < reference.image.rgba.size(); ++i)
        darker += reference.image.rgba[i] < unshadowed.image.rgba[i];
    std::printf("    %s; %zu values darkened by shadows\n", c.describe().c_str(), darker);
    EXPECT_EQ(c.non_finite, 0u);
    EXPECT_LE(double(c.over_tolerance), shadow_edge_fraction * double(c.values)) << c.describe();
    EXPECT_GT(darker, c.values / 50) << "the scene should have shadows";
}

std::string param_name(const testing::TestParamInfo<Param>& info) {
    const auto& [device, model, normalization, shading] = info.param;
    std::string name = test::device_test_name({device, info.index}) + "_" + to_string(model) + "_" +
                       to_string(normalization) + "_" + to_string(shading);
    for (auto& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return name;
}

// --falloff none, the source text's point light: kernel against reference on the whole
// frame (point and spot lights, both normalisations and shadings), and the known answer
// that a light along the normal gives k_d I_l (classic Lambert) at any distance.
class DirectLightingNoFalloff : public test::OnEachDevice {};

TEST_P(DirectLightingNoFalloff, MatchesReferenceAndIgnoresDistance) {
    Scene scene = test::lighting_test_scene();
    GBuffer g = rasterize(scene, scene.camera, 97, 61);
    DeviceGBuffer device_g = upload_gbuffer(compute(), g);
    std::mt19937 rng(77);
    scene.lights = test::random_lights(rng, 6, test::Point | test::Spot);
    DeviceScene device_scene = upload_scene(compute(), scene, scene.camera);
    for (Normalization normalization : {Normalization::Classic, Normalization::Physical})
        for (Shading shading : {Shading::Fragment, Shading::Vertex}) {
            LightingSettings settings;
            settings.falloff = Falloff::None;
            settings.normalization = normalization;
            settings.shading = shading;
            Image kernel = render_direct_lighting(compute(), device_scene, device_g, settings);
            ReferenceFrame reference = reference_direct_lighting(scene, scene.camera, g, settings);
            test::LightingComparison c = test::compare_lighting(kernel, reference);
            EXPECT_EQ(c.non_finite, 0u) << c.describe();
            EXPECT_EQ(c.over_tolerance, 0u) << to_string(normalization) << " " << to_string(shading) << ": "
                                            << c.describe();
        }

    // The centre pixel of an analytic sphere sees (0, 0, -4) with normal +z; a point light
    // straight above it at distance d lights it with k_d I_l, whatever d.
    const GBuffer sphere = test::analytic_sphere_gbuffer(9, 9, 0.5f, {0, 0, -5}, 1.0f);
    const size_t centre_slot = [&] {
        for (size_t i = 0; i < sphere.pixel.size(); ++i)
            if (sphere.pixel[i] == 4 * 9 + 4) return i;
        return sphere.pixel.size();
    }();
    ASSERT_LT(centre_slot, sphere.pixel.size());
    Scene lit;
    Material m;
    m.kd = m.ka = {0.5f, 0.25f, 0.125f};
    lit.materials = {m};
    lit.ambient = glm::vec3(0.0f);
    DeviceGBuffer device_sphere = upload_gbuffer(compute(), sphere);
    // Float rounding of N, L and their dot product: a few ulp of the value.
    constexpr float known_answer_tolerance = 1e-6f;
    for (float distance : {0.5f, 3.0f}) {
        Light lamp;
        lamp.type = LightType::Point;
        lamp.position = {0.0f, 0.0f, -4.0f + distance};
        lamp.intensity = 2.0f;
        lit.lights = {lamp};
        DeviceScene device_lit = upload_scene(compute(), lit, test::origin_camera(0.5f));
        LightingSettings settings;
        settings.model = LightingModel::Lambert;
        settings.falloff = Falloff::None;
        const Image image = render_direct_lighting(compute(), device_lit, device_sphere, settings);
        const float* pixel = &image.rgba[size_t(4 * 9 + 4) * 4];
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(pixel[c], m.kd[c] * 2.0f, known_answer_tolerance * m.kd[c] * 2.0f) << "distance " << distance;
    }
}

// The fragment kernel in 8 lanes (the width other devices than CPUs take) and in 16 (CPUs'):
// each lane computes the same either way, so the frames are the same to the bit, with and
// without shadows, culled ranged lights and textures, and the 8-lane frame matches the
// reference (every other test here checks the device's own width against it).
class FragmentLanes : public test::OnEachDevice {};

TEST_P(FragmentLanes, EightAndSixteenGiveTheSameFrame) {
    // What differs between the widths is how lanes are filled (one material splatted or each
    // lane's gathered, textured materials copied lane by lane), culled and shadowed, so each of
    // those paths is taken; the models' arithmetic is the same per lane at either width. (Each
    // case builds its own program: a few cases keep the suite's cold builds short.)
    struct Case {
        LightingModel model;
        Normalization normalization;
        bool shadows, textured;
    };
    const Case cases[] = {{LightingModel::BlinnPhong, Normalization::Physical, false, false},
                          {LightingModel::Phong, Normalization::Classic, false, true},
                          {LightingModel::Lambert, Normalization::Classic, true, false},
                          {LightingModel::BlinnPhong, Normalization::Classic, true, true}};
    for (const Case& k : cases) {
        SCOPED_TRACE(to_string(k.model) + ", " + to_string(k.normalization) + (k.shadows ? ", shadows" : "") +
                     (k.textured ? ", textured" : ""));
        Scene scene = test::lighting_test_scene();
        if (k.textured) test::add_random_textures(scene, 29);
        std::mt19937 rng(2468);
        scene.lights = test::random_lights(rng, 12, test::AllKinds);  // a third of the lamps ranged
        // 173 x 97: a last group short of 8 and of 16 lanes (it reads the G-buffer's padding).
        const GBuffer g = rasterize(scene, scene.camera, 173, 97);
        ASSERT_NE(g.covered() % 16, 0u);
        ASSERT_NE(g.covered() % 8, 0u);
        const Bvh bvh = build_bvh(scene);
        const DeviceScene device_scene = upload_scene(compute(), scene, scene.camera, &bvh);
        const DeviceGBuffer device_g = upload_gbuffer(compute(), g);
        LightingSettings settings;
        settings.model = k.model;
        settings.normalization = k.normalization;
        settings.shadows = k.shadows;
        settings.background[0] = -1.0f, settings.background[3] = 0.5f;  // unwritten pixels show
        settings.fragment_lanes = 8;
        const Image eight = render_direct_lighting(compute(), device_scene, device_g, settings);
        settings.fragment_lanes = 16;
        const Image sixteen = render_direct_lighting(compute(), device_scene, device_g, settings);
        EXPECT_TRUE(same_bits(eight, sixteen));
        if (k.shadows) continue;  // WithShadowsMatchesReference holds shadowed frames to their bound
        const ReferenceFrame reference = reference_direct_lighting(scene, scene.camera, g, settings);
        const test::LightingComparison c = test::compare_lighting(eight, reference);
        EXPECT_EQ(c.non_finite, 0u) << c.describe();
        EXPECT_EQ(c.over_tolerance, 0u) << c.describe();
    }
}

TEST_P(FragmentLanes, GroupsInPairsAndOneAtATimeGiveTheSameFrame) {
    // A work-item shades two groups of lanes side by side (each light's contributions to both
    // computed together): the frame must be the one that shading one group a work-item gives, to
    // the bit. Seven lights over an ambient term, so that a wrong order of the additions would
    // show ((c + a) + b is not (c + b) + a); culled lights that reach one group of a pair and not
    // the other, shadowed lights, textures, and both widths.
    struct Case {
        LightingModel model;
        bool cull, shadows, textured;
        unsigned lanes;
    };
    const Case cases[] = {{LightingModel::BlinnPhong, true, false, false, 0},
                          {LightingModel::Phong, false, true, false, 8},
                          {LightingModel::BlinnPhong, true, true, true, 0}};
    for (const Case& k : cases) {
        SCOPED_TRACE(to_string(k.model) + (k.cull ? ", culled" : ", not culled") +
                     (k.shadows ? ", shadows" : "") + (k.textured ? ", textured" : "") + ", lanes " +
                     (k.lanes ? std::to_string(k.lanes) : "of the device"));
        Scene scene = test::lighting_test_scene();
        if (k.textured) test::add_random_textures(scene, 31);
        std::mt19937 rng(1357);
        scene.lights = test::random_lights(rng, 7, test::AllKinds);  // a third of the lamps ranged
        scene.ambient = {0.05f, 0.04f, 0.03f};
        const GBuffer g = rasterize(scene, scene.camera, 131, 77);
        const Bvh bvh = build_bvh(scene);
        const DeviceScene device_scene = upload_scene(compute(), scene, scene.camera, &bvh);
        const DeviceGBuffer device_g = upload_gbuffer(compute(), g);
        LightingSettings settings;
        settings.model = k.model;
        settings.cull_lights = k.cull;
        settings.shadows = k.shadows;
        settings.fragment_lanes = k.lanes;
        settings.background[0] = -1.0f, settings.background[3] = 0.5f;  // unwritten pixels show
        ASSERT_EQ(culls_lights(device_scene, settings), k.cull);
        const Image pairs = render_direct_lighting(compute(), device_scene, device_g, settings);
        settings.pair_groups = false;
        const Image one_at_a_time = render_direct_lighting(compute(), device_scene, device_g, settings);
        EXPECT_TRUE(same_bits(pairs, one_at_a_time));
        // Not two equally wrong frames: every covered pixel shaded (alpha 1 over the
        // background's 0.5), and without shadows the frame the reference gives, within its bound
        // (WithShadowsMatchesReference holds shadowed frames to theirs).
        size_t shaded = 0;
        for (size_t p = 3; p < pairs.rgba.size(); p += 4) shaded += pairs.rgba[p] == 1.0f;
        EXPECT_EQ(shaded, g.covered());
        if (k.shadows) continue;
        const ReferenceFrame reference = reference_direct_lighting(scene, scene.camera, g, settings);
        const test::LightingComparison c = test::compare_lighting(pairs, reference);
        EXPECT_EQ(c.non_finite, 0u) << c.describe();
        EXPECT_EQ(c.over_tolerance, 0u) << c.describe();
    }
}

// The G-buffer's slots in another order: slot i's colour still lands on pixel[i]. The lanes
// store a group's colours as whole vectors where its pixels run on by one (most groups of a
// frame) and pixel by pixel elsewhere (kernels/lane_store.h); shuffled slots send every group
// the second way, so the two frames compare the two ways of storing, to the bit, at both widths.
// Every slot moves, the last group's too: a short last group shades whatever pixel ends the
// G-buffer, and its padding repeats that one.
GBuffer with_slots_shuffled(const GBuffer& g, unsigned seed) {
    std::vector<size_t> order(g.covered());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::mt19937 rng(seed);
    std::shuffle(order.begin(), order.end(), rng);
    GBuffer s = g;
    auto permute = [&](auto& to, const auto& from) {
        for (size_t i = 0; i < order.size(); ++i) to[i] = from[order[i]];
    };
    permute(s.pixel, g.pixel);
    permute(s.px, g.px), permute(s.py, g.py), permute(s.pz, g.pz);
    permute(s.nx, g.nx), permute(s.ny, g.ny), permute(s.nz, g.nz);
    permute(s.gx, g.gx), permute(s.gy, g.gy), permute(s.gz, g.gz);
    permute(s.material, g.material), permute(s.triangle, g.triangle);
    permute(s.b1, g.b1), permute(s.b2, g.b2), permute(s.depth, g.depth);
    return s;
}

TEST_P(FragmentLanes, SlotsInAnyOrderGiveTheSameFrame) {
    Scene scene = test::lighting_test_scene();
    test::add_random_textures(scene, 37);  // so texture footprints, too, must not depend on a slot's place
    std::mt19937 rng(8642);
    scene.lights = test::random_lights(rng, 5, test::AllKinds);  // ranged ones culled per tile
    const GBuffer g = rasterize(scene, scene.camera, 157, 89);
    ASSERT_NE(g.covered() % 16, 0u);
    const GBuffer shuffled = with_slots_shuffled(g, 4321);
    ASSERT_NE(g.pixel, shuffled.pixel);
    const DeviceScene device_scene = upload_scene(compute(), scene, scene.camera);
    const DeviceGBuffer device_g = upload_gbuffer(compute(), g);
    const DeviceGBuffer device_shuffled = upload_gbuffer(compute(), shuffled);
    for (unsigned lanes : {8u, 16u}) {
        SCOPED_TRACE(std::to_string(lanes) + " lanes");
        LightingSettings settings;
        settings.fragment_lanes = lanes;
        settings.background[0] = -1.0f, settings.background[3] = 0.5f;  // unwritten pixels show
        const Image in_order = render_direct_lighting(compute(), device_scene, device_g, settings);
        const Image out_of_order = render_direct_lighting(compute(), device_scene, device_shuffled, settings);
        EXPECT_TRUE(same_bits(in_order, out_of_order));
        size_t shaded = 0;
        for (size_t p = 3; p < in_order.rgba.size(); p += 4) shaded += in_order.rgba[p] == 1.0f;
        EXPECT_EQ(shaded, g.covered());
    }
}

// Samples first .. first + count - 1 of g alone.
GBuffer sample_range(const GBuffer& g, size_t first, size_t count) {
    GBuffer s = g;
    auto keep = [&](auto& channel) {
        channel.erase(channel.begin(), channel.begin() + std::ptrdiff_t(first));
        channel.resize(count);
    };
    keep(s.pixel), keep(s.material), keep(s.triangle);
    keep(s.px), keep(s.py), keep(s.pz), keep(s.nx), keep(s.ny), keep(s.nz), keep(s.gx), keep(s.gy),
        keep(s.gz);
    keep(s.b1), keep(s.b2), keep(s.depth);
    return s;
}

TEST_P(FragmentLanes, APixelsColourDoesNotDependOnHowManyFollowIt) {
    // Whatever the number of covered pixels, the last work-item's groups of lanes read the
    // G-buffer's padding (copies of the last pixel) and store that pixel again: each pixel gets
    // the colour it gets in the whole frame, to the bit, and no pixel past the last is written.
    // Counts around one, two and three groups of 16 (a work-item shades two), shadowed and
    // textured.
    Scene scene = test::lighting_test_scene();
    test::add_random_textures(scene, 41);
    std::mt19937 rng(9753);
    scene.lights = test::random_lights(rng, 5, test::AllKinds);
    const GBuffer g = rasterize(scene, scene.camera, 97, 61);
    const Bvh bvh = build_bvh(scene);
    const DeviceScene device_scene = upload_scene(compute(), scene, scene.camera, &bvh);
    // From the middle of the frame on, where the first samples are lit surfaces.
    const GBuffer middle = sample_range(g, g.covered() / 2, g.covered() - g.covered() / 2);
    for (bool shadows : {false, true}) {
        LightingSettings settings;
        settings.shadows = shadows;
        settings.background[0] = -1.0f, settings.background[3] = 0.5f;  // unwritten pixels show
        const Image whole =
            render_direct_lighting(compute(), device_scene, upload_gbuffer(compute(), middle), settings);
        for (size_t count : {1u, 2u, 7u, 8u, 9u, 15u, 16u, 17u, 31u, 32u, 33u, 47u, 49u}) {
            SCOPED_TRACE(std::to_string(count) + " pixels" + (shadows ? ", shadows" : ""));
            const GBuffer few = sample_range(middle, 0, count);
            const Image image =
                render_direct_lighting(compute(), device_scene, upload_gbuffer(compute(), few), settings);
            std::vector<bool> covered(size_t(g.width) * g.height, false);
            for (size_t i = 0; i < count; ++i) covered[few.pixel[i]] = true;
            size_t wrong = 0;
            for (size_t p = 0; p < covered.size(); ++p)
                for (int c = 0; c < 4; ++c) {
                    const float expected =
                        covered[p] ? whole.rgba[4 * p + size_t(c)] : settings.background[c];
                    wrong += std::memcmp(&image.rgba[4 * p + size_t(c)], &expected, sizeof(float)) != 0;
                }
            EXPECT_EQ(wrong, 0u);
        }
    }
}

TEST_P(FragmentLanes, OtherWidthsAreRefused) {
    Scene scene = test::lighting_test_scene();
    const GBuffer g = rasterize(scene, scene.camera, 17, 9);
    const DeviceScene device_scene = upload_scene(compute(), scene, scene.camera);
    const DeviceGBuffer device_g = upload_gbuffer(compute(), g);
    for (unsigned lanes : {1u, 4u, 12u, 32u}) {
        LightingSettings settings;
        settings.fragment_lanes = lanes;
        EXPECT_THROW(render_direct_lighting(compute(), device_scene, device_g, settings), InputError)
            << lanes;
    }
    LightingSettings settings;
    const unsigned chosen = fragment_lanes(compute(), settings);
    EXPECT_TRUE(chosen == 8 || chosen == 16) << chosen;
}

// A light that a surface faces away from (N.L <= 0) gives it nothing, so the kernels leave it
// out before its shadow ray and its lobe (a group of lanes that all face away costs neither): the
// frame must be the one without that light, to the bit. A ground and a panel above it, both
// facing up, with lights above them and lights below (or grazing, N.L = 0), interleaved so that
// pairs of lights mix the two, one of each kind ranged and culled.
class LightsFacedAway : public test::OnEachDevice {};

TEST_P(LightsFacedAway, ChangeNoBitOfTheFrame) {
    Scene scene;
    scene.materials = {phong_material({0.7f, 0.6f, 0.5f}, {0.5f, 0.5f, 0.5f}, 30.0f),
                       phong_material({0.2f, 0.5f, 0.8f}, {0.9f, 0.9f, 0.9f}, 300.0f)};
    scene.materials[1].emission = {0.01f, 0.02f, 0.03f};
    append_grid(scene, {-6, 0, 6}, {12, 0, 0}, {0, 0, -12}, 6, 0);
    append_grid(scene, {-1, 1, 1}, {2, 0, 0}, {0, 0, -2}, 2, 1);  // casts a shadow on the ground
    scene.ambient = {0.02f, 0.03f, 0.04f};
    finish_scene(scene, {0.5f, 6.0f, 7.0f}, {0.0f, 0.0f, 0.0f});
    auto light = [](LightType type, glm::vec3 position, glm::vec3 direction, float range) {
        Light l;
        l.type = type, l.position = position, l.direction = glm::normalize(direction), l.range = range;
        l.intensity = type == LightType::Directional ? 1.5f : 6.0f;
        return l;
    };
    using T = LightType;
    const std::vector<Light> above = {
        light(T::Point, {1, 3, 1}, {0, -1, 0}, 0), light(T::Spot, {-2, 4, 0}, {0.2f, -1, 0.1f}, 0),
        light(T::Directional, {}, {0.3f, -1, 0.2f}, 0), light(T::Point, {2, 2, -2}, {0, -1, 0}, 4)};
    const std::vector<Light> away = {light(T::Directional, {}, {0, 1, 0}, 0),  // up from below
                                     light(T::Point, {0, -2, 0}, {0, -1, 0}, 0),
                                     light(T::Directional, {}, {1, 0, 0}, 0),  // grazing: N.L = 0
                                     light(T::Spot, {1, -3, 1}, {0, 1, 0}, 0),
                                     light(T::Point, {0, -0.5f, 0}, {0, -1, 0}, 3)};
    const std::vector<Light> mixed = {above[0], away[0], away[1],  above[1], away[2],
                                      above[2], away[3], above[3], away[4]};
    const GBuffer g = rasterize(scene, scene.camera, 149, 83);
    ASSERT_GT(g.covered(), 149u * 83u / 2);
    ASSERT_NE(g.covered() % 16, 0u);  // a short last group of lanes
    const DeviceGBuffer device_g = upload_gbuffer(compute(), g);
    const Bvh bvh = build_bvh(scene);
    auto render = [&](const std::vector<Light>& lights, const LightingSettings& settings) {
        Scene lit = scene;
        lit.lights = lights;
        return render_direct_lighting(compute(), upload_scene(compute(), lit, lit.camera, &bvh), device_g,
                                      settings);
    };
    for (Shading shading : {Shading::Fragment, Shading::Vertex})
        for (bool shadows : {false, true}) {
            SCOPED_TRACE(to_string(shading) + (shadows ? ", shadows" : ""));
            LightingSettings settings;
            settings.shading = shading;
            settings.shadows = shadows;
            settings.background[0] = -1.0f, settings.background[3] = 0.5f;  // unwritten pixels show
            const Image all = render(mixed, settings);
            EXPECT_TRUE(same_bits(all, render(above, settings)));
            // Not vacuous: the lights above light the frame, and the ones below alone leave
            // it as unlit as no light at all.
            const Image unlit = render({}, settings);
            EXPECT_TRUE(same_bits(render(away, settings), unlit));
            size_t shaded = 0, brighter = 0;
            for (size_t p = 0; p < all.rgba.size(); p += 4) {
                shaded += all.rgba[p + 3] == 1.0f;
                brighter += all.rgba[p] > unlit.rgba[p];
            }
            EXPECT_EQ(shaded, g.covered());
            EXPECT_GT(brighter, g.covered() / 2);
            Scene lit = scene;
            lit.lights = mixed;
            const ReferenceFrame reference = reference_direct_lighting(lit, lit.camera, g, settings, 0, &bvh);
            const test::LightingComparison c = test::compare_lighting(all, reference);
            EXPECT_EQ(c.non_finite, 0u) << c.describe();
            EXPECT_LE(double(c.over_tolerance), (shadows ? shadow_edge_fraction : 0.0) * double(c.values))
                << c.describe();
        }
}

INSTANTIATE_TEST_SUITE_P(AllDevices, LightsFacedAway, testing::ValuesIn(test::test_devices()),
                         test::device_test_name);

INSTANTIATE_TEST_SUITE_P(AllDevices, FragmentLanes, testing::ValuesIn(test::test_devices()),
                         test::device_test_name);

INSTANTIATE_TEST_SUITE_P(AllDevices, DirectLightingNoFalloff, testing::ValuesIn(test::test_devices()),
                         test::device_test_name);

INSTANTIATE_TEST_SUITE_P(AllDevices, DirectLighting,
                         testing::Combine(testing::ValuesIn(test::test_devices()),
                                          testing::Values(LightingModel::Lambert, LightingModel::Phong,
                                                          LightingModel::BlinnPhong),
                                          testing::Values(Normalization::Classic, Normalization::Physical),
                                          testing::Values(Shading::Fragment, Shading::Vertex)),
                         param_name);

}  // namespace
}  // namespace clshade
