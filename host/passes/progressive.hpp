// Progressive rendering: passes of k samples per pixel until the sample count is reached,
// the time limit would be passed, the image's estimated error falls below a target, every
// pixel has converged (adaptive sampling), or a stop is requested (Ctrl-C). The pass size
// grows while passes are short, so the device stays busy and a stop is honoured within a
// fraction of a second; under a time limit it shrinks so that the last pass ends within it.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>

#include "passes/path_tracing.hpp"
#include "stochastic/adaptive_sampling.hpp"

namespace clshade {

// A pass should take about this long: short enough for a prompt stop and a live progress
// bar, long enough that launch overhead (~0.1 ms) and the convergence test (a read of the
// sums and one look at each pixel) are noise. Pass sizes double or halve towards it, up to
// kMaxPassSamples (passes/multi_device_path sizes its chunks the same way).
constexpr double kTargetPassSeconds = 0.25;
constexpr uint32_t kMaxPassSamples = 256;

struct ProgressiveOptions {
    uint32_t samples = 64;       // per pixel, at most
    // Seconds of sampling (build and first launch not counted); 0: none. The first sample is
    // always taken; after it, no pass starts that the last pass's seconds per sample say would
    // end past the limit, and passes shrink (by halves) to end within it.
    double time_limit = 0;
    double target_error = 0;     // stop once the estimated relative RMSE is below this; 0: none
    AdaptiveSettings adaptive;   // noise_threshold 0: no adaptive sampling
    bool show_progress = true;
    // Called after every pass with the seconds of rendering so far; its own time is not
    // counted (benchmarks measure the image there).
    std::function<void(PathTracer&, double seconds)> after_pass;
};

struct ProgressiveResult {
    uint32_t samples = 0;            // of the pixels sampled longest
    bool stopped = false;            // by a stop request
    bool out_of_time = false;        // by the time limit
    bool reached_target = false;     // by target_error
    bool converged = false;          // adaptive sampling stopped every pixel
    double estimated_error = -1;     // relative RMSE, when adaptive sampling or a target asked for it
    size_t live_pixels = 0;          // pixels still sampling at the end
    double seconds = 0;
};

// The samples of the next pass or chunk under a time limit, from `samples` (a power of two
// dividing the samples done): halved while a pass at `seconds_per_sample` (the last pass's) is
// predicted to end after `seconds_left`, so the count stays a power of two dividing the samples
// done; 0 where even one sample would end after it (the render stops within its limit).
uint32_t samples_within(uint32_t samples, double seconds_per_sample, double seconds_left);

ProgressiveResult render_progressive(PathTracer& tracer, const ProgressiveOptions& options,
                                     const std::atomic<bool>& stop_requested);

}  // namespace clshade
