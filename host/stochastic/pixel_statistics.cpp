#include "stochastic/pixel_statistics.hpp"

#include <algorithm>
#include <cfloat>

namespace clshade {

namespace {
double at_most_float_max(double v) { return std::min(v, double(FLT_MAX)); }
}  // namespace

double PixelStatistics::mean(size_t slot, int channel) const {
    return samples[slot] ? at_most_float_max(double(sum[slot][channel]) / sum_scale / samples[slot]) : 0.0;
}

double PixelStatistics::mean_luminance(size_t slot) const {
    return luminance(mean(slot, 0), mean(slot, 1), mean(slot, 2));
}

double PixelStatistics::variance(size_t slot, int channel) const {
    const double n = samples[slot];
    if (n < 2) return 0;
    const double m = channel == 3 ? mean_luminance(slot) : mean(slot, channel);
    const double second_moment = double(squares[slot][channel]) / sum_scale / n;
    return at_most_float_max(std::max(0.0, (second_moment - m * m) * n / (n - 1)));
}

}  // namespace clshade
