#include "bench/frame_error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace clshade {

FrameError frame_error(const Image& kernel, const Image& reference, std::span<const uint32_t> pixels) {
    double frame_max = 0;
    for (uint32_t p : pixels)
        for (int c = 0; c < 3; ++c) frame_max = std::max(frame_max, double(reference.rgba[size_t(p) * 4 + c]));
    const double floor = relative_floor * frame_max;

    FrameError e;
    double sum_squared = 0;
    for (uint32_t p : pixels)
        for (int c = 0; c < 3; ++c) {
            const double k = kernel.rgba[size_t(p) * 4 + c], r = reference.rgba[size_t(p) * 4 + c];
            const double error = std::isfinite(k) ? std::abs(k - r) : std::numeric_limits<double>::infinity();
            sum_squared += error * error;
            if (r >= floor && r > 0) e.max_relative = std::max(e.max_relative, error / r);
            if (error > e.max_absolute) e.max_absolute = error, e.worst_pixel = p;
        }
    e.rmse = pixels.empty() ? 0 : std::sqrt(sum_squared / double(pixels.size() * 3));
    return e;
}

}  // namespace clshade
