// Adaptive sampling and the error estimate (host/stochastic/adaptive_sampling.hpp): the
// stopping rule on made-up statistics; on every device, the statistics it reads after each
// batch, the estimated image error against the true error, a small bright feature that must
// not stop early, and the converged images of every sampling mode against independent uniform
// sampling (no bias).
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstring>
#include <string>

#include "bench/convergence_scenes.hpp"
#include "passes/path_tracing.hpp"
#include "passes/progressive.hpp"
#include "raster/gbuffer.hpp"
#include "scene/procedural.hpp"
#include "support/devices.hpp"

namespace clshade {
namespace {

// ---- the stopping rule, on statistics made up to test it ----------------------------------

// A width x height frame of n samples each: every pixel the same value v (zero variance)
// except those given a per-sample luminance spread.
PixelStatistics flat_statistics(uint32_t width, uint32_t height, uint32_t n, float v) {
    PixelStatistics s;
    s.width = width, s.height = height;
    for (uint32_t p = 0; p < width * height; ++p) {
        s.pixel.push_back(p);
        s.samples.push_back(n);
        s.sum.push_back({v * float(n), v * float(n), v * float(n), float(n)});
        const float y = float(luminance(v, v, v));
        s.squares.push_back({v * v * float(n), v * v * float(n), v * v * float(n), y * y * float(n)});
    }
    return s;
}

void make_noisy(PixelStatistics& s, uint32_t pixel, double luminance_sd) {
    const double n = s.samples[pixel], m = s.mean_luminance(pixel);
    s.squares[pixel][3] = float((m * m + luminance_sd * luminance_sd * (n - 1) / n) * n);
}

std::vector<uint32_t> every_slot(const PixelStatistics& s) {
    std::vector<uint32_t> all(s.size());
    for (uint32_t i = 0; i < all.size(); ++i) all[i] = i;
    return all;
}

TEST(AdaptiveRule, ANoisyPixelKeepsItsNeighbourhoodSampling) {
    PixelStatistics s = flat_statistics(7, 5, 64, 0.5f);
    make_noisy(s, 2 * 7 + 3, 2.0);  // relative standard error ~ 2/8/0.5 = 0.5
    AdaptiveSettings settings;
    settings.noise_threshold = 0.05;
    settings.confirmations = 1;
    std::vector<uint32_t> passes;
    const ConvergenceReport report = assess_convergence(s, settings, every_slot(s), passes);
    std::vector<uint32_t> expected;
    for (uint32_t y = 1; y <= 3; ++y)
        for (uint32_t x = 2; x <= 4; ++x) expected.push_back(y * 7 + x);
    EXPECT_EQ(report.live, expected);
}

TEST(AdaptiveRule, NothingStopsBeforeTheMinimumAndStoppedPixelsStayStopped) {
    PixelStatistics s = flat_statistics(4, 4, 8, 0.5f);
    AdaptiveSettings settings;
    settings.noise_threshold = 0.05;
    settings.min_samples = 16;
    settings.confirmations = 1;
    std::vector<uint32_t> passes;
    EXPECT_EQ(assess_convergence(s, settings, every_slot(s), passes).live.size(), 16u);  // 8 < 16 samples
    s = flat_statistics(4, 4, 32, 0.5f);
    make_noisy(s, 5, 2.0);
    // 5 is noisy and keeps its live neighbours 0 and 1 going; 2 (stopped earlier, so
    // converged) stays stopped although 5 is its neighbour too.
    const std::vector<uint32_t> live = {0, 1, 5};
    passes.clear();
    EXPECT_EQ(assess_convergence(s, settings, live, passes).live, live);
    passes.clear();
    EXPECT_TRUE(assess_convergence(s, settings, {15}, passes).live.empty());
}

TEST(AdaptiveRule, APixelStopsOnlyAfterPassingConsecutiveTests) {
    PixelStatistics s = flat_statistics(3, 3, 64, 0.5f);
    AdaptiveSettings settings;
    settings.noise_threshold = 0.05;
    settings.confirmations = 2;
    std::vector<uint32_t> passes;
    EXPECT_EQ(assess_convergence(s, settings, every_slot(s), passes).live.size(), 9u);  // one pass each
    make_noisy(s, 0, 2.0);  // pixel 0 fails its second test: its count starts again
    const auto second = assess_convergence(s, settings, every_slot(s), passes);
    EXPECT_EQ(second.live, (std::vector<uint32_t>{0, 1, 3, 4}));  // 0 and its neighbours
    EXPECT_EQ(passes[0], 0u);
    EXPECT_EQ(passes[8], 2u);
}

TEST(AdaptiveRule, DarkPixelsAreJudgedAgainstTheFloor) {
    // A pixel at 1 % of the image's brightness with an absolute error of 1e-3 x the image
    // mean: relative to itself 10 %, relative to the floor (the image mean) 0.1 %.
    PixelStatistics s = flat_statistics(3, 3, 100, 1.0f);
    s.sum[4] = {1.0f, 1.0f, 1.0f, 100.0f};  // mean 0.01
    s.squares[4] = {0.01f, 0.01f, 0.01f, 0.0f};
    make_noisy(s, 4, 0.01);  // standard error 1e-3
    AdaptiveSettings settings;
    settings.noise_threshold = 0.05;
    settings.noise_floor = 1.0;
    settings.confirmations = 1;
    std::vector<uint32_t> passes;
    EXPECT_TRUE(assess_convergence(s, settings, every_slot(s), passes).live.empty());
    settings.noise_floor = 0.0;  // judged relative to itself: it goes on, and so do its neighbours
    passes.clear();
    EXPECT_EQ(assess_convergence(s, settings, every_slot(s), passes).live.size(), 9u);
}

// ---- on every device ------------------------------------------------------------------------

class Adaptive : public test::OnEachDevice {
protected:
    PathTraceSettings settings(SamplerKind sampler, uint32_t seed, uint32_t bounces = 5) {
        PathTraceSettings s;
        s.model = LightingModel::Lambert;
        s.sampler = sampler;
        s.seed = seed;
        s.bounces = bounces;
        s.filter = PixelFilter{};
        return s;
    }
    // A mean image per channel, by slot, from `samples` uniform samples.
    std::vector<double> render(const Scene& scene, const TraceScene& trace, const DeviceGBuffer& dg,
                               const PathTraceSettings& s, uint32_t samples, PixelStatistics* stats = nullptr) {
        PathTracer tracer(compute(), scene, trace, scene.camera, dg, s);
        for (uint32_t done = 0; done < samples; done += 256) tracer.add_samples(std::min(256u, samples - done));
        const PixelStatistics& st = tracer.statistics();
        std::vector<double> mean(st.size() * 3);
        for (size_t i = 0; i < st.size(); ++i)
            for (int c = 0; c < 3; ++c) mean[i * 3 + size_t(c)] = st.mean(i, c);
        if (stats) *stats = st;
        return mean;
    }
};

// statistics() reads the sums back once per batch of samples (mean, sample_variance and partial
// frames share the read), and again after every add_samples: never a stale copy.
TEST_P(Adaptive, StatisticsFollowEveryBatchOfSamples) {
    const Scene scene = convergence_scene("cornell");
    GBuffer g = rasterize(scene, scene.camera, 12, 12);
    DeviceGBuffer dg = upload_gbuffer(compute(), g);
    TraceScene trace = prepare_trace_scene(scene);
    PathTracer tracer(compute(), scene, trace, scene.camera, dg, settings(SamplerKind::Sobol, 77));
    tracer.add_samples(4);
    const PixelStatistics first = tracer.statistics();
    const PixelStatistics& again = tracer.statistics();
    ASSERT_EQ(again.sum.size(), first.sum.size());
    EXPECT_EQ(std::memcmp(again.sum.data(), first.sum.data(), first.sum.size() * sizeof(first.sum[0])), 0);
    tracer.add_samples(4);
    const PixelStatistics& second = tracer.statistics();
    size_t grown = 0;
    for (size_t i = 0; i < second.size(); ++i) {
        EXPECT_EQ(second.samples[i], 8u);
        grown += second.sum[i][3] > first.sum[i][3];  // coverage: every sample adds to it
    }
    EXPECT_EQ(grown, second.size());
    const float background[4] = {-1.0f, -1.0f, -1.0f, -1.0f};
    const Image mean = tracer.mean(background);
    for (size_t i = 0; i < second.size(); ++i)
        for (int c = 0; c < 4; ++c)
            EXPECT_EQ(mean.rgba[size_t(second.pixel[i]) * 4 + size_t(c)], float(second.mean(i, c))) << i;
}

// The estimate of the image's relative RMSE against the truth's, for the error after 64
// samples on the Cornell box. The truth is two Sobol' renders of 2048 samples with seeds of
// their own; their difference estimates (and the test subtracts) its own error.
TEST_P(Adaptive, EstimatedErrorTracksTheTrueError) {
    const Scene scene = convergence_scene("cornell");
    GBuffer g = rasterize(scene, scene.camera, 24, 24);
    DeviceGBuffer dg = upload_gbuffer(compute(), g);
    TraceScene trace = prepare_trace_scene(scene);
    const auto a = render(scene, trace, dg, settings(SamplerKind::Sobol, 501), 2048);
    const auto b = render(scene, trace, dg, settings(SamplerKind::Sobol, 502), 2048);
    std::vector<double> truth(a.size());
    double truth_mse = 0, truth_mean = 0;
    for (size_t k = 0; k < a.size(); ++k) {
        truth[k] = 0.5 * (a[k] + b[k]);
        truth_mse += (a[k] - b[k]) * (a[k] - b[k]) / 4;
        truth_mean += truth[k];
    }
    truth_mse /= double(a.size());
    truth_mean /= double(a.size());
    for (SamplerKind kind : {SamplerKind::Independent, SamplerKind::Sobol}) {
        SCOPED_TRACE(to_string(kind));
        PixelStatistics stats;
        const auto x = render(scene, trace, dg, settings(kind, 7), 64, &stats);
        double mse = 0;
        for (size_t k = 0; k < x.size(); ++k) mse += (x[k] - truth[k]) * (x[k] - truth[k]);
        const double actual = std::sqrt(std::max(0.0, mse / double(x.size()) - truth_mse)) / truth_mean;
        const double estimated = estimated_relative_rmse(stats);
        std::printf("    %s: estimated relative RMSE %.4f, actual %.4f (truth's own %.5f)\n", to_string(kind).c_str(),
                    estimated, actual, std::sqrt(truth_mse) / truth_mean);
        if (kind == SamplerKind::Independent) {
            // Independent samples: the estimate is unbiased; over 1728 terms whose spread is
            // heavy-tailed (the light's edges), 35 % holds it well beyond its noise.
            constexpr double honest_factor = 1.35;
            EXPECT_LT(estimated, actual * honest_factor);
            EXPECT_GT(estimated, actual / honest_factor);
        } else {
            // Stratified samples: the estimate must not promise less error than there is.
            constexpr double safe_side_margin = 1.1;  // the truth's noise and estimate spread
            EXPECT_GT(estimated * safe_side_margin, actual);
        }
    }
}

// A dim plane (a directional light, direct light only) with one small, bright emitter in
// front of it, less than two pixels across: the pixels it touches see it in a fraction of
// their samples, by far the noisiest in the frame (~1000x the glow it casts on the plane).
// They must go on sampling until their error is honestly small.
TEST_P(Adaptive, ASmallBrightFeatureIsNotStoppedEarly) {
    Scene scene;
    Material plane, lamp;
    plane.kd = plane.ka = glm::vec3(0.5f);
    lamp.kd = lamp.ka = glm::vec3(0.0f);
    lamp.emission = glm::vec3(40.0f);
    lamp.double_sided = true;
    scene.materials = {plane, lamp};
    append_grid(scene, {-2, -2, 0}, {4, 0, 0}, {0, 4, 0}, 1, 0);  // facing +z, the camera
    const glm::vec3 c{0.13f, 0.07f, 0.5f};
    append_grid(scene, c, {0.09f, 0.02f, 0}, {-0.02f, 0.08f, 0}, 1, 1);
    Light sun;
    sun.type = LightType::Directional;
    sun.direction = glm::normalize(glm::vec3(0.2f, -0.3f, -1.0f));
    sun.intensity = 0.5f;
    scene.lights = {sun};
    finish_scene(scene, {0, 0, 4}, {0, 0, 0}, 0.45f);
    GBuffer g = rasterize(scene, scene.camera, 24, 24);
    DeviceGBuffer dg = upload_gbuffer(compute(), g);
    TraceScene trace = prepare_trace_scene(scene);
    const auto truth = render(scene, trace, dg, settings(SamplerKind::Sobol, 900, 1), 16384);
    const double background = luminance(truth[0], truth[1], truth[2]);  // a corner of the plane

    constexpr double threshold = 0.03;
    for (SamplerKind kind : {SamplerKind::Independent, SamplerKind::Sobol}) {
        SCOPED_TRACE(to_string(kind));
        PathTracer tracer(compute(), scene, trace, scene.camera, dg, settings(kind, 3, 1));
        ProgressiveOptions options;
        options.samples = 1u << 16;
        options.show_progress = false;
        options.adaptive.noise_threshold = threshold;
        options.adaptive.min_samples = 16;
        std::atomic<bool> never{false};
        const ProgressiveResult result = render_progressive(tracer, options, never);
        EXPECT_TRUE(result.converged);
        const PixelStatistics& s = tracer.statistics();
        size_t feature = 0;
        for (size_t i = 0; i < s.size(); ++i) {
            const double t = luminance(truth[i * 3], truth[i * 3 + 1], truth[i * 3 + 2]);
            // The emitter seen directly (its glow on the plane, at most ~3x the background,
            // is smooth and may stop early: that is what adaptive sampling is for).
            if (!(t > 10 * background)) continue;
            ++feature;
            // Its true error: within a few of the threshold's standard errors (4 sigma of the
            // estimate the rule trusted, relative to the pixel).
            constexpr double sigmas = 4.0;
            EXPECT_LT(std::fabs(s.mean_luminance(i) - t) / t, sigmas * threshold)
                << "pixel " << s.pixel[i] << " stopped after " << s.samples[i] << " samples";
            EXPECT_GT(s.samples[i], 16u * 8) << "pixel " << s.pixel[i];
        }
        EXPECT_GE(feature, 1u);
        EXPECT_LE(feature, 6u);  // the feature is small: a few pixels
        // Far from it, the plane stopped as soon as it could: at its second passed test, one
        // pass (of as many samples again) after the first.
        EXPECT_EQ(s.samples[0], 2 * options.adaptive.min_samples);
        std::printf("    %s: %zu feature pixels, most samples %u, plane %u\n", to_string(kind).c_str(), feature,
                    result.samples, s.samples[0]);
    }
}

// Each mode's converged image against independent uniform sampling, from independent
// replicates (runs with seeds of their own), at two scales:
// - per pixel, z-scores of the difference of the replicates' pooled means, with the standard
//   errors of both from the runs' own sample variances (a stratified mode's sample variance
//   overstates its error, so its z-scores come out smaller: on the safe side);
// - the whole image, where a small bias in every pixel adds up: Welch's t on the replicates'
//   whole-image means, with their spread measured across replicates. The runs' own variances
//   cannot be trusted here: on this scene (light sampled next to the emitter, a heavy tail)
//   the whole-image mean of independent uniform runs spreads 1.5x wider than their summed
//   per-pixel standard errors say (measured over 24 seeds; docs/PATH_TRACING.md).
TEST_P(Adaptive, EveryModeConvergesToTheSameImage) {
    const Scene scene = convergence_scene("cornell");
    GBuffer g = rasterize(scene, scene.camera, 16, 16);
    DeviceGBuffer dg = upload_gbuffer(compute(), g);
    TraceScene trace = prepare_trace_scene(scene);
    constexpr uint32_t replicates = 8;
    struct Mode {
        SamplerKind sampler;
        bool adaptive;
        uint32_t samples;  // uniform: every pixel; adaptive: at most
    };
    // Pooled per-pixel means and standard errors, and each replicate's whole-image mean.
    struct Result {
        std::vector<double> mean, variance_of_mean;  // by slot x 3 channels
        std::vector<std::array<double, 3>> image_means;
        uint32_t mean_samples = 0;
    };
    auto run = [&](const Mode& mode, uint32_t first_seed) {
        Result result;
        const size_t terms = size_t(g.width) * g.height * 3;
        result.mean.assign(terms, 0.0);
        result.variance_of_mean.assign(terms, 0.0);
        double samples = 0;
        for (uint32_t r = 0; r < replicates; ++r) {
            PathTracer tracer(compute(), scene, trace, scene.camera, dg, settings(mode.sampler, first_seed + r));
            ProgressiveOptions options;
            options.samples = mode.samples;
            options.show_progress = false;
            if (mode.adaptive) options.adaptive.noise_threshold = 0.04;
            std::atomic<bool> never{false};
            render_progressive(tracer, options, never);
            const PixelStatistics& s = tracer.statistics();
            std::array<double, 3> image{};
            for (size_t i = 0; i < s.size(); ++i) {
                samples += s.samples[i];
                for (int c = 0; c < 3; ++c) {
                    const size_t k = s.pixel[i] * 3 + size_t(c);
                    result.mean[k] += s.mean(i, c) / replicates;
                    result.variance_of_mean[k] += s.variance(i, c) / s.samples[i] / (replicates * replicates);
                    image[size_t(c)] += s.mean(i, c) / double(s.size());
                }
            }
            result.image_means.push_back(image);
        }
        result.mean_samples = uint32_t(samples / double(terms / 3) / replicates);
        return result;
    };
    const Result base = run({SamplerKind::Independent, false, 1024}, 1000);
    for (Mode mode : {Mode{SamplerKind::Sobol, false, 512}, Mode{SamplerKind::Independent, true, 1024},
                      Mode{SamplerKind::Sobol, true, 1024}}) {
        const std::string name = to_string(mode.sampler) + (mode.adaptive ? " adaptive" : " uniform");
        SCOPED_TRACE(name);
        const Result x = run(mode, 2000 + 100 * uint32_t(mode.sampler) + 10 * uint32_t(mode.adaptive));
        double z_squares = 0;
        size_t outside = 0, terms = 0;
        for (size_t k = 0; k < x.mean.size(); ++k) {
            const double v = base.variance_of_mean[k] + x.variance_of_mean[k];
            if (!(v > 0)) continue;
            const double z_square = (x.mean[k] - base.mean[k]) * (x.mean[k] - base.mean[k]) / v;
            z_squares += z_square;
            outside += z_square > 25;  // 5 sigma
            ++terms;
        }
        EXPECT_EQ(outside, 0u);
        // Unit for independent samples, below for stratified ones; 0.3 is ~6 standard errors
        // of the mean of ~700 squared z-scores.
        constexpr double mean_square_z_limit = 1.3;
        EXPECT_LT(z_squares / double(terms), mean_square_z_limit);

        // Welch's t of the whole-image means, per channel, with at least replicates - 1 = 7
        // degrees of freedom: |t| > 5 has probability < 2e-3 for unbiased modes. The eight
        // replicates' mean spreads by 0.36-0.44 % (relative), so a whole-image bias of ~2.5 %
        // fails; docs/PATH_TRACING.md gives a tighter bound measured over 24 seeds.
        constexpr double whole_image_t_limit = 5.0;
        auto moments = [](const std::vector<std::array<double, 3>>& v, size_t c) {
            double m = 0, q = 0;
            for (const auto& e : v) m += e[c] / double(v.size());
            for (const auto& e : v) q += (e[c] - m) * (e[c] - m) / double(v.size() - 1);
            return std::pair{m, q / double(v.size())};  // mean and its variance
        };
        std::printf("    %s (%u samples per pixel per run): mean z^2 %.3f over %zu; whole-image t", name.c_str(),
                    x.mean_samples, z_squares / double(terms), terms);
        for (size_t c = 0; c < 3; ++c) {
            const auto [mx, vx] = moments(x.image_means, c);
            const auto [mb, vb] = moments(base.image_means, c);
            const double t = (mx - mb) / std::sqrt(vx + vb);
            std::printf(" %.2f", t);
            EXPECT_LT(std::fabs(t), whole_image_t_limit) << "channel " << c;
        }
        std::printf("\n");
    }
}

INSTANTIATE_TEST_SUITE_P(AllDevices, Adaptive, testing::ValuesIn(test::test_devices()), test::device_test_name);

}  // namespace
}  // namespace clshade
