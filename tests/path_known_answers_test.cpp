// Known answers of the rendering equation, each checked against a confidence interval from
// the estimator's own per-pixel variance (not a loose constant):
//   a convex object of albedo a under a uniform environment L gives a L;
//   a closed sphere of k_d = 0.5 with a point light of intensity pi at its centre gives 1;
//   a closed furnace of albedo a and emission E gives E / (1 - a);
//   a square emitter above a Lambertian plane gives Lambert's closed-form polygon irradiance.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "passes/path_tracing.hpp"
#include "support/devices.hpp"
#include "support/test_scenes.hpp"

namespace clshade {
namespace {

constexpr double pi = std::numbers::pi;
// Confidence interval half-width in standard errors: a correct estimator is outside it
// about once in 16 000 runs (two-sided normal tail at 4 sigma).
constexpr double z_limit = 4.0;

Material lambert(float albedo, glm::vec3 emission = glm::vec3(0)) {
    Material m;
    m.kd = m.ka = glm::vec3(albedo);
    m.ks = glm::vec3(0);
    m.emission = emission;
    return m;
}

// A sphere whose front faces point inwards, for a camera inside it.
void append_inward_sphere(Scene& s, float radius, uint32_t segments, uint32_t material) {
    const size_t first_vertex = s.positions.size(), first_triangle = s.triangles.size();
    test::append_uv_sphere(s, glm::vec3(0), radius, segments, segments / 2, material);
    for (size_t v = first_vertex; v < s.normals.size(); ++v) s.normals[v] = -s.normals[v];
    for (size_t t = first_triangle; t < s.triangles.size(); ++t) std::swap(s.triangles[t].y, s.triangles[t].z);
}

// Gives every triangle its own vertices with the face normal: a flat-shaded mesh, whose
// shading normals equal its geometric ones (smooth normals on a coarse mesh would send some
// sampled directions below the facet, ending those paths and losing energy).
void flatten_normals(Scene& s) {
    Scene flat = s;
    flat.positions.clear();
    flat.normals.clear();
    for (auto& t : flat.triangles) {
        const glm::vec3 a = s.positions[t.x], b = s.positions[t.y], c = s.positions[t.z];
        const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
        const auto first = static_cast<uint32_t>(flat.positions.size());
        flat.positions.insert(flat.positions.end(), {a, b, c});
        flat.normals.insert(flat.normals.end(), {n, n, n});
        t = {first, first + 1, first + 2};
    }
    s = std::move(flat);
}

struct Estimate {
    double mean = 0, standard_error = 0;
    size_t pixels = 0;
};

// The mean over all covered pixels, and its standard error from the per-pixel variances.
Estimate frame_estimate(PathTracer& tracer, const GBuffer& g, int channel) {
    const float background[4] = {0, 0, 0, 0};
    Image mean = tracer.mean(background), variance = tracer.sample_variance();
    Estimate e;
    double variance_sum = 0;
    for (uint32_t p : g.pixel) {
        e.mean += mean.rgba[p * 4 + channel];
        variance_sum += variance.rgba[p * 4 + channel];
    }
    e.pixels = g.covered();
    e.mean /= double(e.pixels);
    e.standard_error = std::sqrt(variance_sum / tracer.samples_done()) / double(e.pixels);
    return e;
}

class PathKnownAnswers : public test::OnEachDevice {};

// A convex object of albedo a under a uniform environment L: an analytic sphere (exact
// normals) and no triangles, so every BSDF-sampled ray escapes, and f cos / pdf = k_d exactly
// for cosine sampling: each sample is a L to float rounding.
constexpr double convex_albedo = 0.6, convex_environment = 1.7;
constexpr double convex_rounding_tolerance = 1e-6;  // k_d/pi cos / (cos/pi) and one product: a few ulp
// Every sample is the same value up to those ulps, so the sample variance is their square at most.
constexpr double convex_variance_limit = convex_rounding_tolerance * convex_rounding_tolerance * 100;

struct ConvexUnderEnvironment {
    Scene scene;
    GBuffer g;
    TraceScene trace;
    DeviceGBuffer dg;
    PathTracer tracer;

    ConvexUnderEnvironment(ComputeContext& compute, uint32_t width, uint32_t height)
        : scene(make_scene()), g(test::analytic_sphere_gbuffer(width, height, 0.6f, {0, 0, -5}, 1.5f)),
          trace(prepare_trace_scene(scene)), dg(upload_gbuffer(compute, g)),
          tracer(compute, scene, trace, scene.camera, dg, settings()) {}

    static Scene make_scene() {
        Scene s;
        s.materials = {lambert(float(convex_albedo))};
        s.camera = test::origin_camera(0.6f);
        return s;
    }
    static PathTraceSettings settings() {
        PathTraceSettings s;
        s.model = LightingModel::Lambert;
        s.environment = glm::vec3(float(convex_environment));
        return s;
    }
};

TEST_P(PathKnownAnswers, ConvexObjectUnderUniformEnvironmentReflectsAlbedoTimesRadiance) {
    ConvexUnderEnvironment setup(compute(), 40, 30);
    setup.tracer.add_samples(16);
    const float background[4] = {0, 0, 0, 0};
    Image mean = setup.tracer.mean(background), variance = setup.tracer.sample_variance();
    for (uint32_t p : setup.g.pixel) {
        ASSERT_NEAR(mean.rgba[p * 4], convex_albedo * convex_environment, convex_rounding_tolerance) << "pixel " << p;
        ASSERT_LT(variance.rgba[p * 4], convex_variance_limit) << "pixel " << p;
    }
}

TEST_P(PathKnownAnswers, AccumulationLosesNothingAtOneHundredThousandSamples) {
    // Every sample is the same float a L; after 1e5 samples in 100 passes, a plain float sum
    // would have drifted (its rounding grows with the sum: 7e-6 was measured); the compensated
    // sums keep the mean to float rounding.
    ConvexUnderEnvironment setup(compute(), 8, 6);
    for (int pass = 0; pass < 100; ++pass) setup.tracer.add_samples(1000);
    ASSERT_EQ(setup.tracer.samples_done(), 100000u);
    const float background[4] = {0, 0, 0, 0};
    Image mean = setup.tracer.mean(background);
    for (uint32_t p : setup.g.pixel)
        ASSERT_NEAR(mean.rgba[p * 4], convex_albedo * convex_environment, convex_rounding_tolerance) << "pixel " << p;
}

TEST_P(PathKnownAnswers, ClosedFurnaceGivesEmissionOverOneMinusAlbedo) {
    // Inside any closed enclosure of uniform albedo a and emission E, radiance is E/(1 - a)
    // everywhere: the tessellation does not matter (flat-shaded, so nothing is lost below facets).
    constexpr double albedo = 0.5, emission = 1.0;
    Scene scene;
    scene.materials = {lambert(float(albedo), glm::vec3(float(emission)))};
    append_inward_sphere(scene, 2.0f, 24, 0);
    flatten_normals(scene);
    test::finish_scene(scene, glm::vec3(0), {0, 0, -1}, 1.2f);
    GBuffer g = rasterize(scene, scene.camera, 24, 24);
    ASSERT_EQ(g.covered(), 24u * 24u);
    DeviceGBuffer dg = upload_gbuffer(compute(), g);
    TraceScene trace = prepare_trace_scene(scene);
    PathTraceSettings settings;
    settings.model = LightingModel::Lambert;
    settings.bounces = 60;  // the truncated series misses a^61 E/(1-a) ~ 1e-18
    PathTracer tracer(compute(), scene, trace, scene.camera, dg, settings);
    tracer.add_samples(64);
    const double expected = emission / (1 - albedo);
    for (int c = 0; c < 3; ++c) {
        Estimate e = frame_estimate(tracer, g, c);
        EXPECT_GT(e.standard_error, 0.0);
        std::printf("    channel %d: %.5f +- %.5f (expected %.5f)\n", c, e.mean, e.standard_error, expected);
        EXPECT_LT(std::fabs(e.mean - expected), z_limit * e.standard_error)
            << "mean " << e.mean << " +- " << e.standard_error << ", expected " << expected;
    }
}

TEST_P(PathKnownAnswers, PointLightInsideClosedSphereGivesRadianceOne) {
    // k_d = 0.5, intensity pi at the centre of a unit sphere: direct radiance k_d/pi * pi / r^2
    // = 0.5, and the interreflections double it: L = 0.5 + 0.5 L, L = 1.
    Scene scene;
    scene.materials = {lambert(0.5f)};
    constexpr uint32_t segments = 96;
    append_inward_sphere(scene, 1.0f, segments, 0);
    Light light;
    light.type = LightType::Point;
    light.position = glm::vec3(0);
    light.intensity = float(pi);
    scene.lights = {light};
    test::finish_scene(scene, glm::vec3(0), {0.3f, 0.2f, -1}, 1.2f);
    // The facets are nearer the centre than the sphere (and tilted off the radius), which
    // brightens the direct term by up to 1/cos^2 of half a facet's angle; bound that bias.
    const double half_facet = pi / segments;
    const double tessellation_bias = 1.0 / (std::cos(half_facet) * std::cos(half_facet)) - 1.0;
    GBuffer g = rasterize(scene, scene.camera, 24, 24);
    DeviceGBuffer dg = upload_gbuffer(compute(), g);
    TraceScene trace = prepare_trace_scene(scene);
    PathTraceSettings settings;
    settings.model = LightingModel::Lambert;
    settings.bounces = 60;
    PathTracer tracer(compute(), scene, trace, scene.camera, dg, settings);
    tracer.add_samples(64);
    Estimate e = frame_estimate(tracer, g, 0);
    std::printf("    %.5f +- %.5f (expected 1, tessellation bias up to %.5f)\n", e.mean, e.standard_error, tessellation_bias);
    EXPECT_LT(std::fabs(e.mean - 1.0), z_limit * e.standard_error + tessellation_bias)
        << "mean " << e.mean << " +- " << e.standard_error << ", bias bound " << tessellation_bias;
}

// Irradiance at x (normal n) from a polygon of uniform radiance le (Lambert 1760): E = le/2
// sum_i beta_i (n . unit(a_i x b_i)), a_i, b_i the unit vectors to consecutive corners.
double polygon_irradiance(glm::dvec3 x, glm::dvec3 n, const std::vector<glm::dvec3>& corners, double le) {
    double sum = 0;
    for (size_t i = 0; i < corners.size(); ++i) {
        glm::dvec3 a = glm::normalize(corners[i] - x), b = glm::normalize(corners[(i + 1) % corners.size()] - x);
        sum += std::acos(std::clamp(glm::dot(a, b), -1.0, 1.0)) * glm::dot(n, glm::normalize(glm::cross(a, b)));
    }
    return le / 2 * std::fabs(sum);
}

// A plane under a 1 x 1 emitter, direct light only: the irradiance has a closed form.
struct SquareEmitterAbovePlane {
    static constexpr double albedo = 0.8, radiance = 3.0;
    // The emitter, 1 x 1 at height 1, facing down (its back faces the camera above and is
    // culled, so the camera sees the plane through it).
    const std::vector<glm::dvec3> corners = {{-0.5, 1, -0.5}, {0.5, 1, -0.5}, {0.5, 1, 0.5}, {-0.5, 1, 0.5}};
    Scene scene;
    GBuffer g;
    TraceScene trace;

    SquareEmitterAbovePlane() {
        scene.materials = {lambert(float(albedo)), lambert(0.0f, glm::vec3(float(radiance)))};
        test::append_grid(scene, {-3, 0, 3}, {6, 0, 0}, {0, 0, -6}, 6, 0);  // the plane, facing up
        test::append_grid(scene, glm::vec3(corners[0]), {1, 0, 0}, {0, 0, 1}, 1, 1);
        test::finish_scene(scene, {0.0f, 4.0f, 0.01f}, glm::vec3(0), 1.0f);
        g = rasterize(scene, scene.camera, 32, 32);
        trace = prepare_trace_scene(scene);
    }
    PathTraceSettings settings(SamplerKind sampler, uint32_t seed) const {
        PathTraceSettings s;
        s.model = LightingModel::Lambert;
        s.bounces = 1;  // direct light only: what the formula gives
        s.sampler = sampler;
        s.seed = seed;
        return s;
    }
    double expected(size_t i) const {
        const glm::dvec3 x(g.px[i], g.py[i], g.pz[i]);
        return albedo / pi * polygon_irradiance(x, {0, 1, 0}, corners, radiance);
    }
};

// Per-pixel z = (estimate - expected) / standard error over the plane's pixels: none beyond
// 5 sigma (~6e-7 each, so none expected), and their mean square near its expectation.
void expect_z_scores(const SquareEmitterAbovePlane& s, const std::vector<double>& estimate,
                     const std::vector<double>& standard_error, double expected_mean_square) {
    size_t outside = 0, tested = 0;
    double z_sum_squares = 0;
    for (size_t i = 0; i < s.g.covered(); ++i) {
        if (s.g.material[i] != 0 || !(standard_error[i] > 0)) continue;
        const double z = (estimate[i] - s.expected(i)) / standard_error[i];
        outside += std::fabs(z) > 5.0;
        z_sum_squares += z * z;
        ++tested;
    }
    std::printf("    %zu pixels, mean z^2 %.3f (expected %.3f)\n", tested, z_sum_squares / double(tested),
                expected_mean_square);
    ASSERT_GT(tested, s.g.covered() / 2);
    EXPECT_EQ(outside, 0u);
    // The mean square of the z values of a correct estimator is expected_mean_square with a
    // standard error of about sqrt(2/tested) (~0.07 here), and the per-pixel variance
    // estimates add their own spread; 0.5 is about 7 standard errors, far outside for an
    // estimator biased by more than its noise.
    constexpr double mean_square_z_tolerance = 0.5;
    EXPECT_NEAR(z_sum_squares / double(tested), expected_mean_square, mean_square_z_tolerance);
}

TEST_P(PathKnownAnswers, SquareEmitterAbovePlaneMatchesLambertsPolygonFormula) {
    // Independent samples: the standard error of each pixel's mean from its sample variance.
    SquareEmitterAbovePlane s;
    DeviceGBuffer dg = upload_gbuffer(compute(), s.g);
    PathTracer tracer(compute(), s.scene, s.trace, s.scene.camera, dg, s.settings(SamplerKind::Independent, 1));
    constexpr uint32_t samples = 256;
    tracer.add_samples(samples);
    const float background[4] = {0, 0, 0, 0};
    Image mean = tracer.mean(background), variance = tracer.sample_variance();
    std::vector<double> estimate(s.g.covered()), standard_error(s.g.covered());
    for (size_t i = 0; i < s.g.covered(); ++i) {
        estimate[i] = mean.rgba[s.g.pixel[i] * 4];
        standard_error[i] = std::sqrt(variance.rgba[s.g.pixel[i] * 4] / samples);
    }
    expect_z_scores(s, estimate, standard_error, 1.0);
}

TEST_P(PathKnownAnswers, SquareEmitterAbovePlaneMatchesLambertsPolygonFormulaWithSobolSamples) {
    // Stratified samples are not independent, so a pixel's sample variance overstates the
    // error of its mean (here ~3x). Owen scrambling with another seed gives an independent,
    // unbiased replicate: the spread of R replicates' means is an honest standard error, and
    // z then follows Student's t with R - 1 degrees of freedom, whose mean square is
    // (R - 1) / (R - 3).
    SquareEmitterAbovePlane s;
    DeviceGBuffer dg = upload_gbuffer(compute(), s.g);
    constexpr uint32_t replicates = 16, samples = 16;
    std::vector<double> sum(s.g.covered()), squares(s.g.covered());
    for (uint32_t r = 0; r < replicates; ++r) {
        PathTracer tracer(compute(), s.scene, s.trace, s.scene.camera, dg, s.settings(SamplerKind::Sobol, 100 + r));
        tracer.add_samples(samples);
        const float background[4] = {0, 0, 0, 0};
        Image mean = tracer.mean(background);
        for (size_t i = 0; i < s.g.covered(); ++i) {
            const double m = mean.rgba[s.g.pixel[i] * 4];
            sum[i] += m;
            squares[i] += m * m;
        }
    }
    std::vector<double> estimate(s.g.covered()), standard_error(s.g.covered());
    for (size_t i = 0; i < s.g.covered(); ++i) {
        estimate[i] = sum[i] / replicates;
        const double spread = (squares[i] - sum[i] * estimate[i]) / (replicates - 1);
        standard_error[i] = std::sqrt(std::max(0.0, spread) / replicates);
    }
    expect_z_scores(s, estimate, standard_error, double(replicates - 1) / double(replicates - 3));
}

INSTANTIATE_TEST_SUITE_P(AllDevices, PathKnownAnswers, testing::ValuesIn(test::test_devices()),
                         test::device_test_name);

}  // namespace
}  // namespace clshade
