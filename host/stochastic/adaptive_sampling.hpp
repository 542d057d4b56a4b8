// Adaptive sampling: which pixels still need samples, judged from their running sums, and
// how large the whole image's error is estimated to be.
//
// A pixel's error is the standard error of its mean luminance relative to that luminance,
//   e = sqrt(Var[Y] / n) / max(mean Y, floor x mean Y of the image),
// where the floor keeps dark pixels from demanding samples for an error nobody can see
// (with floor 1 a pixel darker than the image's mean is judged by absolute error). A pixel
// stops when e < threshold for it and for every pixel of its 3 x 3 neighbourhood (a bright
// feature that one pixel saw by luck keeps its neighbours sampling: Cycles does the same),
// and only after min_samples.
//
// The image's error is its estimated RMSE relative to its mean value,
//   sqrt(mean over pixels and channels of Var / n) / mean over pixels and channels,
// from the per-sample variances. For independent samples this is unbiased; for stratified
// (Sobol') samples the sample variance overstates the error, so the estimate is on the
// safe side (tests/adaptive_sampling_test.cpp measures both against the true error).
#pragma once

#include <cstdint>
#include <vector>

#include "stochastic/pixel_statistics.hpp"

namespace clshade {

struct AdaptiveSettings {
    double noise_threshold = 0;  // per-pixel relative error; 0: every pixel gets every sample
    double noise_floor = 1.0;    // fraction of the image's mean luminance below which error is absolute
    uint32_t min_samples = 16;   // before the first test
    // Consecutive tests a pixel must pass before it stops: a pixel whose rare bright samples
    // have not come yet looks both darker and less noisy than it is, and the next test sees
    // mostly new samples (passes double). docs/PATH_TRACING.md gives the bias measured.
    uint32_t confirmations = 2;
};

struct ConvergenceReport {
    std::vector<uint32_t> live;      // slots still to sample
    double relative_rmse = 0;        // the image's estimated error (see above)
};

// Which of the `live` slots of `s` go on (a stopped pixel never resumes, so every live
// pixel has had the same samples, with consecutive sample indices). `passes` counts each
// slot's consecutive passed tests (kept by the caller between calls; sized here).
ConvergenceReport assess_convergence(const PixelStatistics& s, const AdaptiveSettings& settings,
                                     const std::vector<uint32_t>& live, std::vector<uint32_t>& passes);

// The image's estimated relative RMSE alone.
double estimated_relative_rmse(const PixelStatistics& s);

}  // namespace clshade
