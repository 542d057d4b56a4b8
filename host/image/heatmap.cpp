// error_heatmap and the size check it shares with compare_images.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "image/image.hpp"
#include "image/pixel_difference.hpp"

namespace clshade {
namespace {

// Black -> red -> yellow -> white as t goes 0 -> 1/3 -> 2/3 -> 1 ("black body" style: the
// eye reads brightness as magnitude even without a legend).
void heat_colour(double t, float* rgb) {
    t = std::clamp(t, 0.0, 1.0);
    rgb[0] = float(std::clamp(3.0 * t, 0.0, 1.0));
    rgb[1] = float(std::clamp(3.0 * t - 1.0, 0.0, 1.0));
    rgb[2] = float(std::clamp(3.0 * t - 2.0, 0.0, 1.0));
}

}  // namespace

void check_same_size(const Image& a, const Image& b) {
    auto size = [](const Image& i) {
        return std::to_string(i.width) + "x" + std::to_string(i.height);
    };
    if (a.width != b.width || a.height != b.height)
        throw InputError("cannot compare images of different sizes: " + size(a) + " and " +
                         size(b));
    size_t floats = size_t(a.width) * a.height * 4;
    if (a.rgba.size() != floats || b.rgba.size() != floats)
        throw InputError("cannot compare images: pixel data does not match size " + size(a));
}

Image error_heatmap(const Image& a, const Image& b) {
    check_same_size(a, b);
    const size_t pixels = size_t(a.width) * a.height;
    std::vector<double> diff(pixels, 0.0);
    double largest = 0.0;
    for (size_t p = 0; p < pixels; ++p) {
        double d = 0.0;
        for (size_t c = 0; c < 3; ++c)
            d = std::max(d, sample_difference(a.rgba[p * 4 + c], b.rgba[p * 4 + c]));
        diff[p] = d;
        largest = std::max(largest, d);
    }
    Image heat(a.width, a.height);
    for (size_t p = 0; p < pixels; ++p) {
        double t = 0.0;  // all equal: everything stays black
        if (std::isinf(largest))
            t = std::isinf(diff[p]) ? 1.0 : 0.0;  // only the infinite errors light up
        else if (largest > 0.0)
            t = diff[p] / largest;
        heat_colour(t, heat.at(uint32_t(p % a.width), uint32_t(p / a.width)));
        heat.rgba[p * 4 + 3] = 1.0f;
    }
    return heat;
}

}  // namespace clshade
