// compare_images: per-channel error metrics of an image against a reference.
#include <cmath>
#include <limits>
#include <string>

#include "common/error.hpp"
#include "image/image.hpp"
#include "image/pixel_difference.hpp"

namespace clshade {
namespace {

// Added to |reference| in the relative error so that near-black reference pixels, where
// any difference is a huge ratio, cannot dominate the mean. 0.01 is the usual choice for
// relative MSE in rendering (e.g. Rousselle et al. 2011, Bako et al. 2017) and matches a
// barely visible level on a display whose white is 1.
constexpr double kRelativeErrorEpsilon = 0.01;

}  // namespace

ImageComparison compare_images(const Image& a, const Image& b) {
    check_same_size(a, b);
    const size_t pixels = size_t(a.width) * a.height;
    ImageComparison result;
    double sum_sq[4] = {0, 0, 0, 0}, sum_rel_sq[4] = {0, 0, 0, 0}, peak[4] = {0, 0, 0, 0};
    double worst = -1.0;
    size_t worst_pixel = 0;
    for (size_t p = 0; p < pixels; ++p) {
        double pixel_max = 0.0;
        for (int c = 0; c < 4; ++c) {
            double va = a.rgba[p * 4 + size_t(c)], vb = b.rgba[p * 4 + size_t(c)];
            double d = sample_difference(va, vb);
            ChannelError& e = result.channel[c];
            if (d > e.max_abs) e.max_abs = d;
            sum_sq[c] += d * d;
            double rel = std::isinf(d) ? d : d / (std::fabs(vb) + kRelativeErrorEpsilon);
            sum_rel_sq[c] += rel * rel;
            if (std::isfinite(vb) && std::fabs(vb) > peak[c]) peak[c] = std::fabs(vb);
            if (c < 3 && d > pixel_max) pixel_max = d;
        }
        if (pixel_max > worst) {  // strict: the first of equally bad pixels
            worst = pixel_max;
            worst_pixel = p;
        }
    }
    for (int c = 0; c < 4; ++c) {
        ChannelError& e = result.channel[c];
        double n = double(pixels);
        e.rmse = std::sqrt(sum_sq[c] / n);
        e.rel_rmse = std::sqrt(sum_rel_sq[c] / n);
        double top = peak[c] > 0.0 ? peak[c] : 1.0;
        e.psnr = e.rmse == 0.0 ? std::numeric_limits<double>::infinity()
                               : 20.0 * std::log10(top / e.rmse);
    }
    result.worst_x = uint32_t(worst_pixel % a.width);
    result.worst_y = uint32_t(worst_pixel / a.width);
    return result;
}

}  // namespace clshade
