// The difference of two samples as the error metrics and the heatmap see it.
#pragma once

#include <cmath>
#include <limits>

#include "image/image.hpp"

namespace clshade {

// |a - b|, with NaN treated as a value: NaN against NaN is no error, NaN against a number
// an infinite one (a NaN in a kernel's output must never look like a match), and equal
// infinities match.
inline double sample_difference(double a, double b) {
    if (a == b) return 0.0;
    bool nan_a = std::isnan(a), nan_b = std::isnan(b);
    if (nan_a || nan_b) return nan_a && nan_b ? 0.0 : std::numeric_limits<double>::infinity();
    return std::fabs(a - b);
}

// InputError unless both images have the same size (and consistent pixel storage).
void check_same_size(const Image& a, const Image& b);

}  // namespace clshade
