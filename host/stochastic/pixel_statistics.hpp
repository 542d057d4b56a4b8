// Per-pixel running sums of the stochastic pass, with the estimates made from them: the
// mean, the variance of one sample, and the standard error of the mean. The kernel's pass
// and the reference both produce them; adaptive sampling reads them.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "common/default_init_allocator.hpp"

namespace clshade {

struct PixelStatistics {
    uint32_t width = 0, height = 0;
    std::vector<uint32_t> pixel;    // image index per slot
    std::vector<uint32_t> samples;  // samples taken per slot
    // Per slot: sum of radiance (RGB) and of coverage (A); sum of squared radiance (RGB) and
    // of squared luminance (A). Sized without being written (a frame's four are 59 MB at
    // 1280x720): whoever sizes them writes every slot, as the path tracer's read-back does.
    UninitialisedVector<std::array<float, 4>> sum, squares;
    // Their Kahan compensations (the sum is sum - compensation), where read back (else empty).
    UninitialisedVector<std::array<float, 4>> sum_compensation, squares_compensation;
    // The sums hold values times this (the kernel's CLS_SUM_SCALE, so that they cannot
    // overflow); the estimates below divide it out.
    double sum_scale = 1.0;

    size_t size() const { return pixel.size(); }
    // Estimates are finite whatever the sums hold: at most FLT_MAX, so that they fit a float.
    double mean(size_t slot, int channel) const;
    // Unbiased variance of one sample, channel 0-2 (RGB) or 3 (luminance); 0 below 2 samples.
    double variance(size_t slot, int channel) const;
    double mean_luminance(size_t slot) const;
};

// Rec. 709 luminance, as the kernel computes it.
inline double luminance(double r, double g, double b) { return 0.2126 * r + 0.7152 * g + 0.0722 * b; }

}  // namespace clshade
