// Known answers for the direct-lighting kernel on an analytic G-buffer (ray-sphere
// intersection, no rasterizer): Lambert's cosine law at known pixels, and the Phong and
// Blinn-Phong highlights where V meets R and N meets H.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "passes/direct_lighting.hpp"
#include "support/devices.hpp"
#include "support/lighting_check.hpp"
#include "support/test_scenes.hpp"

namespace clshade {
namespace {

constexpr float yfov = 0.5f;
const glm::vec3 sphere_centre(0.0f, 0.0f, -5.0f);
constexpr float sphere_radius = 1.0f;

Scene sphere_scene(glm::vec3 kd, glm::vec3 ks, float ns, std::vector<Light> lights) {
    Scene s;
    Material m;
    m.kd = m.ka = kd;
    m.ks = ks;
    m.ns = ns;
    s.materials = {m};
    s.lights = std::move(lights);
    s.camera = test::origin_camera(yfov);
    return s;
}

Light directional(glm::vec3 towards_light, float intensity) {
    Light l;
    l.type = LightType::Directional;
    l.direction = -glm::normalize(towards_light);
    l.intensity = intensity;
    return l;
}

class LightingAnalytic : public test::OnEachDevice {
protected:
    Image render(const Scene& scene, const GBuffer& g, LightingSettings settings) {
        DeviceScene ds = upload_scene(compute(), scene, scene.camera);
        return render_direct_lighting(compute(), ds, upload_gbuffer(compute(), g), settings);
    }
};

TEST_P(LightingAnalytic, LambertSphereFollowsTheCosineLaw) {
    // Odd sizes: the centre pixel's ray is the optical axis, which meets the sphere at
    // (0, 0, -4) with normal (0, 0, 1).
    const uint32_t w = 101, h = 81;
    GBuffer g = test::analytic_sphere_gbuffer(w, h, yfov, sphere_centre, sphere_radius);
    const glm::dvec3 L = glm::normalize(glm::dvec3(std::sin(1.0), 0.0, std::cos(1.0)));  // 1 rad off the axis
    const float kd = 0.6f, intensity = 2.5f;
    Scene scene = sphere_scene(glm::vec3(kd), glm::vec3(0), 1, {directional(glm::vec3(L), intensity)});
    for (Normalization normalization : {Normalization::Classic, Normalization::Physical}) {
        LightingSettings settings;
        settings.model = LightingModel::Lambert;
        settings.normalization = normalization;
        Image image = render(scene, g, settings);
        const double brdf = normalization == Normalization::Physical ? kd / std::numbers::pi : kd;
        const float* centre = image.at(w / 2, h / 2);
        EXPECT_NEAR(centre[0], brdf * intensity * std::cos(1.0), test::lighting_direction_tolerance * brdf * intensity);
        // Every covered pixel: k_d I_l max(cos theta, 0) with the G-buffer's normal.
        for (size_t i = 0; i < g.covered(); ++i) {
            const double cos_theta = glm::dot(glm::dvec3(g.nx[i], g.ny[i], g.nz[i]), L);
            const double expected = brdf * intensity * std::max(cos_theta, 0.0);
            ASSERT_NEAR(image.rgba[size_t(g.pixel[i]) * 4], expected, 2 * test::lighting_direction_tolerance * brdf * intensity)
                << "pixel " << g.pixel[i];
        }
    }
}

// The pixel where `badness` (>= 0, 0 at the mirror condition) is smallest.
template <class Badness>
size_t best_sample(const GBuffer& g, Badness badness) {
    size_t best = 0;
    double lowest = INFINITY;
    for (size_t i = 0; i < g.covered(); ++i) {
        double b = badness(i);
        if (b < lowest) lowest = b, best = i;
    }
    return best;
}

TEST_P(LightingAnalytic, HighlightsSitWhereTheMirrorConditionHolds) {
    const uint32_t w = 160, h = 120;
    GBuffer g = test::analytic_sphere_gbuffer(w, h, yfov, sphere_centre, sphere_radius);
    const glm::dvec3 L = glm::normalize(glm::dvec3(0.6, 0.5, 1.0));
    Scene scene = sphere_scene(glm::vec3(0), glm::vec3(1), 400, {directional(glm::vec3(L), 1)});
    auto at = [&](size_t i) { return glm::dvec3(g.px[i], g.py[i], g.pz[i]); };
    auto normal = [&](size_t i) { return glm::dvec3(g.nx[i], g.ny[i], g.nz[i]); };
    // 1 - V.R for Phong, 1 - N.H for Blinn-Phong, in double from the G-buffer.
    auto phong_badness = [&](size_t i) {
        glm::dvec3 N = normal(i), V = glm::normalize(-at(i));
        return 1 - glm::dot(V, 2 * glm::dot(N, L) * N - L);
    };
    auto blinn_badness = [&](size_t i) {
        glm::dvec3 N = normal(i), V = glm::normalize(-at(i));
        return 1 - glm::dot(N, glm::normalize(L + V));
    };
    for (LightingModel model : {LightingModel::Phong, LightingModel::BlinnPhong}) {
        SCOPED_TRACE(to_string(model));
        LightingSettings settings;
        settings.model = model;
        Image image = render(scene, g, settings);
        size_t brightest = 0;
        for (size_t i = 0; i < g.covered(); ++i)
            if (image.rgba[size_t(g.pixel[i]) * 4] > image.rgba[size_t(g.pixel[brightest]) * 4]) brightest = i;
        const size_t expected = model == LightingModel::Phong ? best_sample(g, phong_badness) : best_sample(g, blinn_badness);
        // The same pixel, or a neighbour where the two conditions are within rounding.
        const int bx = int(g.pixel[brightest] % w), by = int(g.pixel[brightest] / w);
        const int ex = int(g.pixel[expected] % w), ey = int(g.pixel[expected] / w);
        EXPECT_LE(std::abs(bx - ex), 1);
        EXPECT_LE(std::abs(by - ey), 1);
        // And it is a real highlight: the lobe is 1 at the mirror point (ks = I = 1), and the
        // nearest pixel centre is at most 0.71 pixel (~0.015 rad of normal) away from it,
        // where the n = 400 lobe is still above exp(-400 * (1 - cos 0.03)) = 0.84.
        EXPECT_GT(image.rgba[size_t(g.pixel[brightest]) * 4], 0.8f);
    }
}

INSTANTIATE_TEST_SUITE_P(AllDevices, LightingAnalytic, testing::ValuesIn(test::test_devices()),
                         test::device_test_name);

}  // namespace
}  // namespace clshade
