#include "stochastic/pixel_statistics.hpp"

#include <algorithm>

namespace clshade {

double PixelStatistics::mean(size_t slot, int channel) const {
    return samples[slot] ? double(sum[slot][channel]) / samples[slot] : 0.0;
}

double PixelStatistics::mean_luminance(size_t slot) const {
    return luminance(mean(slot, 0), mean(slot, 1), mean(slot, 2));
}

double PixelStatistics::variance(size_t slot, int channel) const {
    const double n = samples[slot];
    if (n < 2) return 0;
    const double m = channel == 3 ? mean_luminance(slot) : mean(slot, channel);
    return std::max(0.0, (double(squares[slot][channel]) / n - m * m) * n / (n - 1));
}

}  // namespace clshade
