// Pixel filters for antialiasing, sampled by filter importance sampling (Ernst et al. 2006):
// each sample's position in the pixel is drawn with density proportional to the filter, so
// every sample weighs the same and the pixel's value is the plain mean of its samples. The
// filters are separable: x and y offsets come from one 1D table each, fed by the two
// numbers of a 2D sample, so stratification of the sampler carries over to the positions.
#pragma once

#include <string>
#include <vector>

namespace clshade {

enum class PixelFilterKind { Box, Gaussian, BlackmanHarris };

struct PixelFilter {
    PixelFilterKind kind = PixelFilterKind::Box;
    double width = 1.0;  // full support in pixels: offsets lie in [-width/2, width/2]
};

PixelFilterKind parse_filter(const std::string& name);  // "box", "gaussian", "blackman-harris"
std::string to_string(PixelFilterKind kind);
// The width used when none is given: box 1 px; Gaussian 3 px (pbrt-v4's radius 1.5, sigma
// 0.5); Blackman-Harris 1.5 px (Cycles' default).
double default_filter_width(PixelFilterKind kind);

// The 1D filter at offset x (pixels) from the centre, unnormalised, 0 outside the support:
//   box              1
//   Gaussian         max(0, g(x) - g(r)), g(x) = exp(-x^2 / (2 sigma^2)), sigma = 0.5 px,
//                    r = width/2 (pbrt-v4's GaussianFilter)
//   Blackman-Harris  0.35875 - 0.48829 cos(t) + 0.14128 cos(2t) - 0.01168 cos(3t),
//                    t = 2 pi (x / width + 1/2) (Cycles' filter_func_blackman_harris)
double filter_value(const PixelFilter& filter, double x);

// The filter's inverse CDF at `knots` equally spaced probabilities 0, 1/(knots-1), ..., 1,
// computed in double from the exact filter. The kernel and the reference interpolate it
// linearly: offset(u) = lerp between knots. The density so sampled is the filter made
// piecewise constant between knots, each step holding 1/(knots-1) of the weight
// (tests/pixel_filter_test.cpp bounds its distance from the exact filter).
constexpr size_t filter_table_knots = 513;
std::vector<float> filter_inverse_cdf(const PixelFilter& filter, size_t knots = filter_table_knots);

// The offset the table gives sample value u in [0, 1): linear between its knots, in double
// (the host's passes and references; kernels/path_trace.cl's cls_filter_offset is its float twin).
double filter_table_offset(const std::vector<float>& table, double u);

// The fixed seed of the direct pass's --aa sub-pixel pattern (the same in every pixel and
// frame, so renders are deterministic); its reference draws the same pattern.
constexpr uint32_t antialiasing_pattern_seed = 0x41413031u;

// Throws InputError for a width that is not finite and positive, or above 16 pixels.
void validate_filter(const PixelFilter& filter);

}  // namespace clshade
