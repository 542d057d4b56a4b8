// The numerical guards of the lighting kernel (docs/LIGHTING.md): zero, NaN, infinite and
// non-unit normals, N.L and V.R a hair outside [0, 1], n_s = 0 and n_s = 1e6, a point light
// at the shaded point, intensities that overflow float and results that are subnormal.
// The kernel must equal the reference within the derived bound, and never produce NaN or inf.
#include <cfloat>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "passes/direct_lighting.hpp"
#include "support/devices.hpp"
#include "support/lighting_check.hpp"

namespace clshade {
namespace {

constexpr float nan = std::numeric_limits<float>::quiet_NaN();
constexpr float inf = std::numeric_limits<float>::infinity();

struct Sample {
    glm::vec3 P, N, G;
};

const glm::vec3 eye(0.0f, 0.0f, 5.0f);
const glm::vec3 light_position(0.3f, 0.7f, 1.0f);

// Shaded points: awkward normals, and points at, or a hair from, the point light.
std::vector<Sample> awkward_samples() {
    const glm::vec3 P(0.1f, -0.2f, 0.0f), up(0, 0, 1);
    const glm::vec3 to_light = glm::normalize(light_position - P), to_eye = glm::normalize(eye - P);
    return {
        {P, up, up},
        {P, glm::vec3(0), up},                      // zero normal: the geometric one is used
        {P, glm::vec3(0), glm::vec3(0)},            // no usable normal at all: ambient only
        {P, glm::vec3(nan, 0, 1), up},              // NaN normal
        {P, glm::vec3(inf, 1, 1), up},              // infinite normal
        {P, glm::vec3(1e-30f, 2e-30f, 3e-30f), up}, // tiny non-unit normal
        {P, glm::vec3(1e30f, -1e30f, 3e30f), up},   // huge non-unit normal
        {P, glm::vec3(0.3f, 0.2f, 4.0f), up},       // non-unit normal
        {P, to_light, up},                          // N = L: N.L may round to a hair over 1
        {P, glm::normalize(to_light + to_eye), up}, // N = H: N.H and V.R a hair over 1
        {P, glm::vec3(1, 0, 0), up},                // grazing: N.L and N.V near 0
        {P, -up, up},                               // facing away from light and viewer
        {light_position, up, up},                   // the point light sits on the point
        {light_position + glm::vec3(1e-12f, 0, 0), up, up},
        {light_position + glm::vec3(0, 0, 1e-5f), up, up},
        {eye, up, up},                              // the eye sits on the point: no view direction
        {glm::vec3(1e5f, -3e4f, 2e4f), glm::normalize(glm::vec3(-1, 0.3f, 0.2f)), up},  // far away
    };
}

GBuffer gbuffer_of(const std::vector<Sample>& samples, uint32_t materials, bool gaps = true) {
    GBuffer g;
    // One row per material, one column per sample, with an uncovered column in between
    // (or none: then every pixel is covered, and the pass skips the background fill).
    const uint32_t stride = gaps ? 2 : 1;
    g.width = uint32_t(samples.size()) * stride;
    g.height = materials;
    for (uint32_t m = 0; m < materials; ++m)
        for (size_t s = 0; s < samples.size(); ++s) {
            const Sample& x = samples[s];
            g.pixel.push_back(m * g.width + uint32_t(stride * s));
            g.px.push_back(x.P.x), g.py.push_back(x.P.y), g.pz.push_back(x.P.z);
            g.nx.push_back(x.N.x), g.ny.push_back(x.N.y), g.nz.push_back(x.N.z);
            g.gx.push_back(x.G.x), g.gy.push_back(x.G.y), g.gz.push_back(x.G.z);
            g.material.push_back(m);
            g.triangle.push_back(0);
            g.b1.push_back(0), g.b2.push_back(0);
            g.depth.push_back(1);
        }
    return g;
}

std::vector<Material> exponent_materials(float kd, float ks) {
    std::vector<Material> materials;
    for (float ns : {0.0f, 1e-6f, 1.0f, 7.5f, 1e3f, 1e6f}) {
        Material m;
        m.kd = m.ka = glm::vec3(kd, 0.5f * kd, 0.25f * kd);
        m.ks = glm::vec3(ks);
        m.ns = ns;
        materials.push_back(m);
    }
    materials[3].emission = glm::vec3(0.1f, 0.0f, 0.2f);
    return materials;
}

std::vector<Light> lights_of_every_kind(float intensity) {
    Light sun, point, spot;
    sun.type = LightType::Directional;
    sun.direction = glm::normalize(glm::vec3(-0.3f, -0.4f, -1.0f));
    sun.intensity = intensity;
    point.type = LightType::Point;
    point.position = light_position;
    point.intensity = intensity;
    spot.type = LightType::Spot;
    spot.position = light_position + glm::vec3(0, 0, 2);
    spot.direction = glm::vec3(0, 0, -1);
    spot.intensity = intensity;
    spot.inner_cone_angle = 0.0f;
    spot.outer_cone_angle = 1.5f;
    // A light straight behind the viewer's mirror image: L = -V for the first sample.
    Light behind;
    behind.type = LightType::Directional;
    behind.direction = glm::normalize(glm::vec3(0.1f, -0.2f, 0.0f) - eye);
    behind.direction = -behind.direction;
    behind.intensity = intensity;
    return {sun, point, spot, behind};
}

struct Scenario {
    const char* name;
    float intensity, kd, ks;
};

const Scenario scenarios[] = {
    {"ordinary", 3.0f, 0.7f, 0.5f},
    {"overflowing intensities", 3e38f, 1.0f, 1.0f},
    {"subnormal results", 1e-36f, 1e-3f, 1e-3f},
};

class LightingStress : public test::OnEachDevice {};

TEST_P(LightingStress, GuardsMatchReferenceAndNothingIsNonFinite) {
    const auto samples = awkward_samples();
    for (const Scenario& scenario : scenarios) {
        Scene scene;
        scene.materials = exponent_materials(scenario.kd, scenario.ks);
        scene.lights = lights_of_every_kind(scenario.intensity);
        scene.ambient = glm::vec3(0.02f);
        scene.camera.position = eye;
        GBuffer g = gbuffer_of(samples, uint32_t(scene.materials.size()));
        DeviceGBuffer dg = upload_gbuffer(compute(), g);
        DeviceScene ds = upload_scene(compute(), scene, scene.camera);
        for (LightingModel model : {LightingModel::Lambert, LightingModel::Phong, LightingModel::BlinnPhong})
            for (Normalization normalization : {Normalization::Classic, Normalization::Physical})
                for (PowerForm power : {PowerForm::Exp1p, PowerForm::Polynomial}) {
                    if (model == LightingModel::Lambert && power != PowerForm::Exp1p) continue;  // no lobe
                    SCOPED_TRACE(std::string(scenario.name) + ", " + to_string(model) + ", " + to_string(normalization) +
                                 ", " + to_string(power));
                    LightingSettings settings;
                    settings.model = model;
                    settings.normalization = normalization;
                    settings.power = power;
                    settings.background[0] = -7.0f;  // unwritten pixels show
                    Image kernel = render_direct_lighting(compute(), ds, dg, settings);
                    ReferenceFrame reference = reference_direct_lighting(scene, scene.camera, g, settings);
                    test::LightingComparison c = test::compare_lighting(kernel, reference);
                    EXPECT_EQ(c.non_finite, 0u) << c.describe();
                    EXPECT_EQ(c.over_tolerance, 0u) << c.describe();
                    if (scenario.intensity > 1e38f && normalization == Normalization::Classic) {
                        // A lit, frontal sample saturates at the largest float instead of inf
                        // (physical mode divides by pi and stays just below).
                        EXPECT_EQ(kernel.at(0, 0)[0], FLT_MAX);
                        EXPECT_EQ(reference.image.at(0, 0)[0], FLT_MAX);
                    }
                }
    }
}

TEST_P(LightingStress, FullyCoveredFrameIsWrittenEverywhere) {
    // With every pixel covered the pass does not fill the background first, so every value
    // must come from the kernel: compare them all with the reference.
    Scene scene;
    scene.materials = exponent_materials(0.7f, 0.5f);
    scene.lights = lights_of_every_kind(3.0f);
    scene.camera.position = eye;
    GBuffer g = gbuffer_of(awkward_samples(), uint32_t(scene.materials.size()), false);
    ASSERT_EQ(g.covered(), size_t(g.width) * g.height);
    LightingSettings settings;
    Image kernel = render_direct_lighting(compute(), upload_scene(compute(), scene, scene.camera),
                                          upload_gbuffer(compute(), g), settings);
    test::LightingComparison c = test::compare_lighting(kernel, reference_direct_lighting(scene, scene.camera, g, settings));
    EXPECT_EQ(c.over_tolerance, 0u) << c.describe();
    EXPECT_EQ(c.non_finite, 0u) << c.describe();
}

// A purely specular material (k_s = 0.25, exponent ns) under one directional light of
// intensity 2 shining along `direction`, seen from `eye_at`: a highlight of k_s I_l = 0.5 where
// the lobe is 1.
Scene specular_under_one_light(float ns, glm::vec3 direction, glm::vec3 eye_at) {
    Scene scene;
    Material m;
    m.kd = m.ka = glm::vec3(0);
    m.ks = glm::vec3(0.25f);
    m.ns = ns;
    scene.materials = {m};
    Light l;
    l.type = LightType::Directional;
    l.direction = direction;
    l.intensity = 2;
    scene.lights = {l};
    scene.camera.position = eye_at;
    return scene;
}

TEST_P(LightingStress, ZeroExponentIsAConstantLobe) {
    // 0^0 is defined as 1: with n_s = 0 the classic specular term is k_s I_l wherever the
    // light and viewer are in front, even where V.R = 0 exactly. L = +z = N, and V
    // perpendicular to R = N: V.R = 0, so x^n = 0^0.
    const Scene scene = specular_under_one_light(0, glm::vec3(0, 0, -1), glm::vec3(5, 0, 1e-3f));
    GBuffer g = gbuffer_of({{glm::vec3(0), glm::vec3(0, 0, 1), glm::vec3(0, 0, 1)}}, 1);
    for (LightingModel model : {LightingModel::Phong, LightingModel::BlinnPhong}) {
        LightingSettings settings;
        settings.model = model;
        Image kernel = render_direct_lighting(compute(), upload_scene(compute(), scene, scene.camera),
                                              upload_gbuffer(compute(), g), settings);
        EXPECT_FLOAT_EQ(kernel.at(0, 0)[0], 0.25f * 2) << to_string(model);
    }
}

TEST_P(LightingStress, AHalfVectorTooShortToSquareStillGivesItsHighlight) {
    // The light almost straight behind the viewer's mirror image, both grazing the surface:
    // V = (0, 0, 1), L = (1e-25, 0, -1) and N = (0.8, 0.6, 1e-35), so N.L and N.V are positive
    // and L + V = (1e-25, 0, 0) exactly, whose square underflows float. H = (1, 0, 0), so the
    // Blinn-Phong lobe is (N.H)^10 = 0.8^10; Phong's R = 2 (N.L) N - L is V to within 1e-25,
    // a lobe of 1. The kernel must scale L + V before squaring it (cls_half_deviation): from
    // the unscaled one it would get 0 / 0, which the lobe's clamp would turn into 1.
    // L = -direction; V = (0, 0, 1) at the origin
    const Scene scene = specular_under_one_light(10, glm::vec3(-1e-25f, 0, 1), eye);
    const glm::vec3 N(0.8f, 0.6f, 1e-35f);
    GBuffer g = gbuffer_of({{glm::vec3(0), N, N}}, 1);
    // L, V and L + V are exact in float here, so only the kernel's own roundings separate it
    // from the reference: docs/LIGHTING.md's relative term (~40 roundings of 2^-24, 4x margin).
    // (The bound of compare_lighting also allows for L and V's direction errors, amplified by
    // 2 / |L + V|, which would be 2e25 here and pass anything finite.)
    constexpr double kRoundings = 1e-5;
    for (LightingModel model : {LightingModel::Phong, LightingModel::BlinnPhong}) {
        const double lobe =
            model == LightingModel::Phong ? 1.0 : std::pow(double(N.x) / glm::length(glm::dvec3(N)), 10.0);
        for (unsigned lanes : {8u, 16u}) {
            SCOPED_TRACE(to_string(model) + ", " + std::to_string(lanes) + " lanes");
            LightingSettings settings;
            settings.model = model;
            settings.fragment_lanes = lanes;
            Image kernel = render_direct_lighting(compute(), upload_scene(compute(), scene, scene.camera),
                                                  upload_gbuffer(compute(), g), settings);
            ReferenceFrame reference = reference_direct_lighting(scene, scene.camera, g, settings);
            const double want = 0.25 * 2 * lobe;
            EXPECT_NEAR(reference.image.at(0, 0)[0], want, kRoundings * want);
            EXPECT_NEAR(kernel.at(0, 0)[0], want, kRoundings * want);
        }
    }
}

INSTANTIATE_TEST_SUITE_P(AllDevices, LightingStress, testing::ValuesIn(test::test_devices()),
                         test::device_test_name);

}  // namespace
}  // namespace clshade
