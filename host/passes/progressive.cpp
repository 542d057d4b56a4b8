#include "passes/progressive.hpp"

#include <algorithm>
#include <chrono>

#include "common/progress.hpp"

namespace clshade {

namespace {

constexpr double target_pass_seconds = kTargetPassSeconds;
constexpr uint32_t max_pass_samples = kMaxPassSamples;

}  // namespace

uint32_t samples_within(uint32_t samples, double seconds_per_sample, double seconds_left) {
    if (!(seconds_left > 0) || seconds_per_sample > seconds_left) return 0;
    while (samples > 1 && seconds_per_sample * samples > seconds_left) samples /= 2;
    return samples;
}

ProgressiveResult render_progressive(PathTracer& tracer, const ProgressiveOptions& options,
                                     const std::atomic<bool>& stop_requested) {
    using clock = std::chrono::steady_clock;
    const auto start = clock::now();
    double excluded = 0;  // seconds spent in after_pass
    auto elapsed = [&] { return std::chrono::duration<double>(clock::now() - start).count() - excluded; };
    Progress progress("samples", options.samples, options.show_progress);
    const bool adaptive = options.adaptive.noise_threshold > 0;
    const bool judge = adaptive || options.target_error > 0;
    ProgressiveResult result;
    std::vector<uint32_t> passes;  // per slot: consecutive convergence tests passed
    uint32_t pass = 1;
    double seconds_per_sample = 0;  // of the last pass; 0 before the first
    while (tracer.samples_done() < options.samples) {
        if (stop_requested.load()) {
            result.stopped = true;
            break;
        }
        const double pass_start = elapsed();
        // Each pass a power of two that divides the samples done, so every count reached is a
        // whole number of aligned power-of-two blocks (1, 2, 4, 8, ... then multiples of the
        // pass): Sobol' nets stay whole whenever the image is looked at.
        uint32_t samples = pass;
        while (samples > 1 && tracer.samples_done() % samples != 0) samples /= 2;
        samples = std::min(samples, options.samples - tracer.samples_done());
        // Land on the first test exactly: a power-of-two count keeps Sobol' nets whole.
        if (judge && tracer.samples_done() < options.adaptive.min_samples)
            samples = std::min(samples, options.adaptive.min_samples - tracer.samples_done());
        // The first sample is always taken, however short the limit: an image of none would
        // be black. After it, a pass is cut to what the time left holds, or not started.
        if (options.time_limit > 0 && tracer.samples_done() > 0) {
            samples = samples_within(samples, seconds_per_sample, options.time_limit - pass_start);
            if (samples == 0) {
                result.out_of_time = true;
                break;
            }
        }
        tracer.add_samples(samples);
        tracer.finish();
        const double pass_seconds = elapsed() - pass_start;
        seconds_per_sample = pass_seconds / samples;
        if (pass_seconds < target_pass_seconds / 2) pass = std::min(pass * 2, max_pass_samples);
        if (pass_seconds > target_pass_seconds * 2 && pass > 1) pass /= 2;

        std::string detail;
        if (judge && tracer.samples_done() >= options.adaptive.min_samples) {
            const PixelStatistics& statistics = tracer.statistics();
            if (adaptive) {
                ConvergenceReport report = assess_convergence(statistics, options.adaptive, tracer.live(), passes);
                tracer.set_live(report.live);
                result.estimated_error = report.relative_rmse;
            } else {
                result.estimated_error = estimated_relative_rmse(statistics);
            }
            detail = std::to_string(tracer.live_count()) + " pixels live, error " +
                     std::to_string(result.estimated_error);
        }
        if (options.after_pass) {
            const auto observer_start = clock::now();
            options.after_pass(tracer, elapsed());
            excluded += std::chrono::duration<double>(clock::now() - observer_start).count();
        }
        progress.update(tracer.samples_done(), options.time_limit > 0 ? elapsed() / options.time_limit : 0, detail);
        if (options.target_error > 0 && result.estimated_error >= 0 && result.estimated_error < options.target_error) {
            result.reached_target = true;
            break;
        }
        if (adaptive && tracer.live_count() == 0) {
            result.converged = true;
            break;
        }
    }
    result.samples = tracer.samples_done();
    result.live_pixels = tracer.live_count();
    result.seconds = elapsed();
    progress.finish();
    return result;
}

}  // namespace clshade
