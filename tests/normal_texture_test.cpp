// Normal textures: generated tangents by hand (their direction and handedness, the angle
// weights, a file's tangent kept); the tilted normal lighting a flat quad by hand on every
// device (red and green tilts, the scale, a mirrored mapping, the back of a double-sided quad);
// the kernel against the double reference on the textured lighting scene with random normal
// maps for every model; and the reference's bound on the colour's change with the normal
// against brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "passes/direct_lighting.hpp"
#include "reference/direct_lighting_reference.hpp"
#include "reference/reference_shading.hpp"
#include "scene/procedural.hpp"
#include "scene/tangents.hpp"
#include "support/devices.hpp"
#include "support/lighting_check.hpp"
#include "support/test_scenes.hpp"

namespace clshade {
namespace {

// Generated tangents are sums of unit-size terms in double rounded to float: a few ulps.
constexpr float kTangentTolerance = 1e-6f;

// A unit quad in the plane z = 0 facing +z, mapped as images are: u along +x, v down the
// image (along -y); `mirrored` runs u along -x instead.
Scene quad_scene(bool mirrored, bool double_sided) {
    Scene s;
    s.materials = {phong_material({0.8f, 0.6f, 0.4f}, {0.0f, 0.0f, 0.0f}, 1.0f, double_sided)};
    append_grid(s, {-1, -1, 0}, {2, 0, 0}, {0, 2, 0}, 2, 0);
    for (const glm::vec3& p : s.positions)
        s.texcoords.push_back({mirrored ? (1.0f - p.x) / 2.0f : (p.x + 1.0f) / 2.0f, (1.0f - p.y) / 2.0f});
    return s;
}

// A 1 x 1 normal texture holding `rgb`, sampled nearest (every fragment sees that texel).
void add_constant_normal_texture(Scene& s, glm::vec3 rgb, float scale) {
    Texture t;
    t.width = t.height = 1;
    t.texels = {glm::vec4(rgb, 1.0f)};
    t.filter = t.min_filter = TextureFilter::Nearest;
    t.mip_filter = MipFilter::None;
    s.textures.push_back(t);
    s.materials[0].normal_texture.index = int(s.textures.size() - 1);
    s.materials[0].normal_scale = scale;
    generate_tangents(s);
}

TEST(Tangents, FollowTheTextureAndPointTheBitangentUpTheImage) {
    Scene s = quad_scene(false, false);
    add_constant_normal_texture(s, {0.5f, 0.5f, 1.0f}, 1.0f);
    ASSERT_EQ(s.tangents.size(), s.positions.size());
    for (const glm::vec4& t : s.tangents) {
        EXPECT_NEAR(t.x, 1.0f, kTangentTolerance);
        EXPECT_NEAR(t.y, 0.0f, kTangentTolerance);
        EXPECT_NEAR(t.z, 0.0f, kTangentTolerance);
        EXPECT_EQ(t.w, 1.0f);  // w cross(+z, +x) = +y: up the image
    }
    Scene m = quad_scene(true, false);
    add_constant_normal_texture(m, {0.5f, 0.5f, 1.0f}, 1.0f);
    for (const glm::vec4& t : m.tangents) {
        EXPECT_NEAR(t.x, -1.0f, kTangentTolerance);  // u runs along -x
        EXPECT_EQ(t.w, -1.0f);                       // -cross(+z, -x) = +y: still up the image
    }
}

// Generated tangents turn with the normal texture's KHR_texture_transform (as the glTF sample
// viewer derives them, from the coordinates the texture is sampled at). A quarter turn maps
// (u, v) to u' = v, v' = -u (scene.hpp, TextureTransform): on the quad (u along +x, v along -y)
// the texture's +u' runs along -y and +v' along -x, so T = -y, and w cross(+z, -y) = w (+x)
// must point along -v' = +x: w = +1. With the u scale -1 too, u' = v and v' = u: T = -y still,
// and -v' = -x gives w = -1 (a mirrored frame).
TEST(Tangents, TurnWithTheNormalTexturesTransform) {
    Scene s = quad_scene(false, false);
    add_constant_normal_texture(s, {0.5f, 0.5f, 1.0f}, 1.0f);
    const float quarter_turn = float(std::numbers::pi / 2);
    for (const float u_scale : {1.0f, -1.0f}) {
        s.materials[0].normal_texture.transform = {{0.3f, -0.2f}, quarter_turn, {u_scale, 1.0f}};
        s.tangents.clear();
        generate_tangents(s);
        for (const glm::vec4& t : s.tangents) {
            EXPECT_NEAR(t.x, 0.0f, kTangentTolerance);
            EXPECT_NEAR(t.y, -1.0f, kTangentTolerance);
            EXPECT_NEAR(t.z, 0.0f, kTangentTolerance);
            EXPECT_EQ(t.w, u_scale);
        }
    }
}

// Two triangles meet at vertex 0 with corner angles pi/2 and pi/4. By hand: triangle 0 (uv
// (0,0), (1,0), (0,1) at (0,0,0), (1,0,0), (0,1,0)) has dP/du = +x; triangle 1 (uv (0,0),
// (0,1), (-1,0) at (0,0,0), (0,1,0), (-1,1,0)): du = (e1 d2.v - e2 d1.v) / det with e1 =
// (0,1,0), e2 = (-1,1,0), d1 = (0,1), d2 = (-1,0), det = 1, so dP/du = (1,-1,0). The vertex's
// tangent is their angle-weighted sum made perpendicular to its (tilted) normal, unit.
TEST(Tangents, AreAngleWeightedAndPerpendicularToTheNormal) {
    Scene s;
    s.materials = {phong_material({0.5f, 0.5f, 0.5f}, {0, 0, 0}, 1.0f)};
    s.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 1, 0}};
    s.triangles = {{0, 1, 2}, {0, 2, 3}};
    s.triangle_material = {0, 0};
    s.texcoords = {{0, 0}, {1, 0}, {0, 1}, {-1, 0}};
    s.normals.assign(4, glm::vec3(0, 0, 1));
    s.normals[0] = glm::normalize(glm::vec3(0.3f, 0.0f, 1.0f));
    s.textures = {Texture{}};
    s.materials[0].normal_texture.index = 0;
    generate_tangents(s);
    const double pi = std::numbers::pi;
    const glm::dvec3 sum = pi / 2 * glm::dvec3(1, 0, 0) + pi / 4 * glm::dvec3(1, -1, 0);
    const glm::dvec3 n(s.normals[0]);
    const glm::dvec3 expected = glm::normalize(sum - n * glm::dot(n, sum));
    EXPECT_NEAR(s.tangents[0].x, expected.x, kTangentTolerance);
    EXPECT_NEAR(s.tangents[0].y, expected.y, kTangentTolerance);
    EXPECT_NEAR(s.tangents[0].z, expected.z, kTangentTolerance);
    EXPECT_NEAR(glm::dot(glm::vec3(s.tangents[0]), s.normals[0]), 0.0f, kTangentTolerance);
    // Vertex 1 is triangle 0's alone: +x, its normal +z.
    EXPECT_NEAR(s.tangents[1].x, 1.0f, kTangentTolerance);
}

TEST(Tangents, AGivenTangentIsKept) {
    Scene s = quad_scene(false, false);
    s.tangents.assign(s.positions.size(), glm::vec4(0.0f));
    s.tangents[4] = {0.0f, 1.0f, 0.0f, -1.0f};
    add_constant_normal_texture(s, {0.5f, 0.5f, 1.0f}, 1.0f);
    EXPECT_EQ(s.tangents[4], glm::vec4(0.0f, 1.0f, 0.0f, -1.0f));
    EXPECT_NEAR(s.tangents[3].x, 1.0f, kTangentTolerance);  // its neighbours generated
}

class NormalTextureShading : public test::OnEachDevice {};

// The bounds must stay informative (a bound of "anything" would pass any kernel). A pixel's
// colour bound counts as loose beyond 1 % of its colour (plus 1e-4 for dark pixels, whose
// values are about 0.01 to 1 here).
constexpr double kLooseBound = 0.01;
constexpr double kLooseFloor = 1e-4;
// Loose colour bounds, measured: per model 0.3-1.0 % of the normal-mapped pixels with GCC 12,
// up to 2.6 % with clang 14 (the sanitizer build; its bounds differ in the last digits, the
// cause not traced). Nearly all are on the double-sided panel (n_s 50), whose 0.9 rad
// coordinate rotation and large coordinates carry the largest coordinate error: there the
// normal's bound (about 2e-4) times a sharp lobe's sensitivity passes 1 % of the colour in
// the highlights, a true bound. 5 % leaves room for both compilers.
constexpr double kLoosePixelFraction = 0.05;
// The normal's own bound (MappedNormal::error) is the sturdier measure: past 0.01 (the chord of
// 0.6 degrees; anywhere is 2) it means a decision float could take either way (a degenerate
// frame or handedness where the scene's random file tangents, every seventh vertex, meet
// generated ones). Measured: 1 of 5734 normal-mapped pixels with GCC and with clang; 0.2 % is
// ten times that.
constexpr double kUndecidedNormalBound = 0.01;
constexpr double kUndecidedPixelFraction = 0.002;

// Float's rounding of the tilted normal and the cosine against the closed forms below:
// about 20 roundings of 2^-24 in the frame, the normalisations and the product; 10x margin.
constexpr double kHandTolerance = 1e-5;

// Lambert, one directional light towards `to_light`, on the quad seen from `eye`: every
// covered pixel is kd E max(0, n . L) with n the tilted normal.
void expect_lit_by_the_tilt(ComputeContext& compute, Scene s, glm::vec3 eye, glm::vec3 to_light,
                            double expected_cosine) {
    Light sun;
    sun.type = LightType::Directional;
    sun.direction = -to_light;
    sun.intensity = 2.0f;
    s.lights = {sun};
    finish_scene(s, eye, {0, 0, 0});
    const GBuffer g = rasterize(s, s.camera, 32, 32);
    ASSERT_GT(g.covered(), 100u);
    const DeviceScene ds = upload_scene(compute, s, s.camera);
    const DeviceGBuffer dg = upload_gbuffer(compute, g);
    LightingSettings settings;
    settings.model = LightingModel::Lambert;
    settings.background[0] = -7.0f;
    const Image image = render_direct_lighting(compute, ds, dg, settings);
    for (size_t i = 0; i < g.covered(); ++i)
        for (int c = 0; c < 3; ++c) {
            const double expected = double(s.materials[0].kd[c]) * 2.0 * expected_cosine;
            ASSERT_NEAR(image.rgba[size_t(g.pixel[i]) * 4 + c], expected, kHandTolerance * expected)
                << "pixel " << g.pixel[i] << " channel " << c;
        }
}

TEST_P(NormalTextureShading, TheTiltLightsAQuadAsTheFrameSays) {
    const double tilt = 0.5 / std::sqrt(1.25);  // n = (0.5, 0, 1) / |.|, L along the tilt
    struct Case {
        const char* what;
        bool mirrored, double_sided;
        glm::vec3 texel;
        float scale;
        glm::vec3 eye, to_light;  // where the camera is; the light's direction, along the tilt
        double cosine;            // of the light with the tilted normal
    };
    const Case cases[] = {
        {"red: towards +u (+x); the untilted quad would be unlit",
         false,
         false,
         {0.75f, 0.5f, 1.0f},
         1.0f,
         {0, 0, 5},
         {1, 0, 0},
         tilt},
        {"green: up the image (+y)", false, false, {0.5f, 0.75f, 1.0f}, 1.0f, {0, 0, 5}, {0, 1, 0}, tilt},
        {"the scale multiplies red and green: 2 (0.625 - 0.5) 2 = 0.5",
         false,
         false,
         {0.625f, 0.5f, 1.0f},
         2.0f,
         {0, 0, 5},
         {1, 0, 0},
         tilt},
        {"a mirrored mapping: +u is -x", true, false, {0.75f, 0.5f, 1.0f}, 1.0f, {0, 0, 5}, {-1, 0, 0}, tilt},
        {"a mirrored mapping: green still points up the image",
         true,
         false,
         {0.5f, 0.75f, 1.0f},
         1.0f,
         {0, 0, 5},
         {0, 1, 0},
         tilt},
        {"the back of a double-sided quad: the whole tilted normal reversed",
         false,
         true,
         {0.75f, 0.5f, 1.0f},
         1.0f,
         {0, 0, -5},
         {-1, 0, 0},
         tilt},
        {"a zero tilted normal (texel 0.5 everywhere): the interpolated normal",
         false,
         false,
         {0.5f, 0.5f, 0.5f},
         1.0f,
         {0, 0, 5},
         glm::normalize(glm::vec3(1, 0, 1)),
         std::sqrt(0.5)},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.what);
        Scene s = quad_scene(c.mirrored, c.double_sided);
        add_constant_normal_texture(s, c.texel, c.scale);
        expect_lit_by_the_tilt(compute(), s, c.eye, c.to_light, c.cosine);
    }
}

// The textured lighting scene with random normal maps (test::add_random_normal_textures),
// six lights of every kind: the kernel within the reference's bound for every model, the
// normal maps moving many values past it, and the bound informative where they apply.
TEST_P(NormalTextureShading, MatchesTheReferenceForEveryModel) {
    Scene s = test::lighting_test_scene();
    test::add_random_textures(s, 17);
    test::add_random_normal_textures(s, 29);
    std::mt19937 light_rng(3);
    s.lights = test::random_lights(light_rng, 6, test::AllKinds);
    const GBuffer g = rasterize(s, s.camera, 128, 72);
    const DeviceScene ds = upload_scene(compute(), s, s.camera);
    const DeviceGBuffer dg = upload_gbuffer(compute(), g);
    Scene flat = s;
    for (Material& m : flat.materials) m.normal_texture.index = -1;
    LightingSettings base;
    base.background[0] = -7.0f;
    test::for_every_model_and_normalization(base, [&](LightingSettings settings) {
        const test::DirectPassCheck check =
            test::expect_direct_pass_matches_reference(compute(), s, ds, dg, g, settings);
        const test::LightingComparison untilted = test::compare_lighting(
            reference_direct_lighting(flat, s.camera, g, settings).image, check.reference);
        EXPECT_GT(untilted.over_tolerance, check.comparison.values / 8) << untilted.describe();
        // Where a normal map applies, the bound stays well below the colour for nearly
        // every pixel (a bound of "anything" would pass any kernel).
        size_t mapped = 0, loose = 0, undecided = 0;
        for (size_t i = 0; i < g.covered(); ++i) {
            if (s.materials[g.material[i]].normal_texture.index < 0) continue;
            ++mapped;
            const float* c = &check.reference.image.rgba[size_t(g.pixel[i]) * 4];
            const double value = std::max({c[0], c[1], c[2]});
            if (check.reference.texture_error[g.pixel[i]] > kLooseBound * value + kLooseFloor) ++loose;
            undecided += check.reference.normal_error[g.pixel[i]] > kUndecidedNormalBound;
        }
        EXPECT_GT(mapped, g.covered() / 4);
        EXPECT_LT(double(loose), kLoosePixelFraction * double(mapped))
            << loose << " of " << mapped << " normal-mapped pixels";
        EXPECT_LT(double(undecided), kUndecidedPixelFraction * double(mapped))
            << undecided << " of " << mapped << " normal-mapped pixels with an undecided normal";
    });
}

// The bound on the colour's change with the normal holds: for random materials (exponents
// from 0.3 to 1e4), lights, viewers and deltas (1e-4 to 0.3), no normal within delta of N
// found by sampling (edges of the cap included) changes a channel by more than the bound,
// every model and normalisation, grazing lights and viewers among them.
TEST(NormalChangeBound, HoldsForEveryNormalWithinTheDelta) {
    std::mt19937 rng(41);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::normal_distribution<double> gauss;
    auto random_unit = [&] { return glm::normalize(glm::dvec3(gauss(rng), gauss(rng), gauss(rng))); };
    size_t checked = 0, changed = 0;
    for (int trial = 0; trial < 400; ++trial) {
        const Material m = phong_material(glm::vec3(unit(rng), unit(rng), unit(rng)),
                                          glm::vec3(unit(rng), unit(rng), unit(rng)),
                                          float(std::pow(10.0, -0.5 + 4.5 * unit(rng))));
        const glm::dvec3 N = random_unit();
        // Light and viewer near N's horizon in a third of the trials.
        auto near_horizon = [&] {
            glm::dvec3 d = random_unit();
            if (trial % 3 == 0) d = glm::normalize(d - N * glm::dot(N, d) + N * (0.02 * (unit(rng) - 0.5)));
            return d;
        };
        const ref::Incident in{near_horizon(), glm::dvec3(1.0 + unit(rng), unit(rng), 2.0 * unit(rng))};
        const glm::dvec3 V = near_horizon();
        const double delta = std::pow(10.0, -4.0 + 3.5 * unit(rng));
        for (LightingModel model : {LightingModel::Lambert, LightingModel::Phong, LightingModel::BlinnPhong})
            for (Normalization normalization : {Normalization::Classic, Normalization::Physical}) {
                LightingSettings settings;
                settings.model = model;
                settings.normalization = normalization;
                const glm::dvec3 bound = ref::normal_change_bound(settings, m, N, V, true, in, delta);
                const glm::dvec3 here = ref::reflect_light(settings, m, N, V, true, in).colour;
                for (int k = 0; k < 64; ++k) {
                    // A normal at chord distance up to delta (k % 4 == 0: exactly delta).
                    const glm::dvec3 away = glm::normalize(glm::cross(N, random_unit()));
                    const double chord = delta * (k % 4 == 0 ? 1.0 : unit(rng));
                    const double angle = 2.0 * std::asin(std::min(1.0, chord / 2.0));
                    const glm::dvec3 other = std::cos(angle) * N + std::sin(angle) * away;
                    const glm::dvec3 d =
                        glm::abs(ref::reflect_light(settings, m, other, V, true, in).colour - here);
                    for (int c = 0; c < 3; ++c) {
                        ++checked;
                        changed += d[c] > 0;
                        ASSERT_LE(d[c], bound[c] * (1.0 + 1e-12) + 1e-300)
                            << to_string(model) << " " << to_string(normalization) << " trial " << trial;
                    }
                }
            }
    }
    EXPECT_GT(changed, checked / 4);  // the normals moved the colour: the check was not vacuous
}

INSTANTIATE_TEST_SUITE_P(AllDevices, NormalTextureShading, testing::ValuesIn(test::test_devices()),
                         test::device_test_name);

}  // namespace
}  // namespace clshade
