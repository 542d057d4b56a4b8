#include "stochastic/adaptive_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace clshade {

namespace {

constexpr uint32_t no_slot = std::numeric_limits<uint32_t>::max();

}  // namespace

double estimated_relative_rmse(const PixelStatistics& s) {
    double error = 0, value = 0;
    size_t terms = 0;
    for (size_t i = 0; i < s.size(); ++i) {
        if (s.samples[i] == 0) continue;
        for (int c = 0; c < 3; ++c) {
            error += s.variance(i, c) / s.samples[i];
            value += s.mean(i, c);
        }
        terms += 3;
    }
    if (terms == 0) return std::numeric_limits<double>::infinity();
    if (!(value > 0)) return error > 0 ? std::numeric_limits<double>::infinity() : 0.0;
    return std::sqrt(error / double(terms)) / (value / double(terms));
}

ConvergenceReport assess_convergence(const PixelStatistics& s, const AdaptiveSettings& settings,
                                     const std::vector<uint32_t>& live, std::vector<uint32_t>& passes) {
    ConvergenceReport report;
    report.relative_rmse = estimated_relative_rmse(s);
    double image_luminance = 0;
    for (size_t i = 0; i < s.size(); ++i) image_luminance += s.mean_luminance(i);
    image_luminance /= double(std::max<size_t>(s.size(), 1));
    const double floor = std::max(settings.noise_floor * image_luminance, std::numeric_limits<double>::min());

    // Slots by image position, to find neighbours.
    std::vector<uint32_t> slot_at(size_t(s.width) * s.height, no_slot);
    for (size_t i = 0; i < s.size(); ++i) slot_at[s.pixel[i]] = uint32_t(i);
    passes.resize(s.size(), 0);
    // Stopped pixels count as converged; live ones are tested.
    std::vector<uint8_t> noisy(s.size(), 0);
    for (uint32_t i : live) {
        if (s.samples[i] < std::max<uint32_t>(settings.min_samples, 2)) {
            noisy[i] = 1;
            continue;
        }
        const double standard_error = std::sqrt(s.variance(i, 3) / s.samples[i]);
        const bool passed = standard_error / std::max(s.mean_luminance(i), floor) < settings.noise_threshold;
        passes[i] = passed ? passes[i] + 1 : 0;
        noisy[i] = passes[i] < std::max<uint32_t>(settings.confirmations, 1);
    }
    for (uint32_t i : live) {
        const int x = int(s.pixel[i] % s.width), y = int(s.pixel[i] / s.width);
        bool keep = false;
        for (int dy = -1; dy <= 1 && !keep; ++dy)
            for (int dx = -1; dx <= 1 && !keep; ++dx) {
                const int nx = x + dx, ny = y + dy;
                if (nx < 0 || ny < 0 || nx >= int(s.width) || ny >= int(s.height)) continue;
                const uint32_t j = slot_at[size_t(ny) * s.width + size_t(nx)];
                keep = j != no_slot && noisy[j];
            }
        if (keep) report.live.push_back(i);
    }
    return report;
}

}  // namespace clshade
