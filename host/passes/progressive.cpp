#include "passes/progressive.hpp"

#include <algorithm>
#include <chrono>

#include "common/progress.hpp"

namespace clshade {

namespace {

// A pass should take about this long: short enough for a prompt stop and a live progress
// bar, long enough that launch overhead (~0.1 ms) is noise.
constexpr double target_pass_seconds = 0.25;
constexpr uint32_t max_pass_samples = 256;

}  // namespace

ProgressiveResult render_progressive(PathTracer& tracer, const ProgressiveOptions& options,
                                     const std::atomic<bool>& stop_requested) {
    using clock = std::chrono::steady_clock;
    const auto start = clock::now();
    auto seconds_since = [](clock::time_point t) { return std::chrono::duration<double>(clock::now() - t).count(); };
    Progress progress("samples", options.samples, options.show_progress);
    ProgressiveResult result;
    uint32_t pass = 1;
    while (tracer.samples_done() < options.samples) {
        if (stop_requested.load()) {
            result.stopped = true;
            break;
        }
        const double elapsed = seconds_since(start);
        if (options.time_limit > 0 && elapsed >= options.time_limit) {
            result.out_of_time = true;
            break;
        }
        const auto pass_start = clock::now();
        tracer.add_samples(std::min(pass, options.samples - tracer.samples_done()));
        tracer.finish();
        const double pass_seconds = seconds_since(pass_start);
        if (pass_seconds < target_pass_seconds / 2) pass = std::min(pass * 2, max_pass_samples);
        if (pass_seconds > target_pass_seconds * 2 && pass > 1) pass /= 2;
        progress.update(tracer.samples_done(), options.time_limit > 0 ? seconds_since(start) / options.time_limit : 0);
    }
    result.samples = tracer.samples_done();
    result.seconds = seconds_since(start);
    progress.finish();
    return result;
}

}  // namespace clshade
