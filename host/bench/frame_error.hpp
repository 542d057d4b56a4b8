// How far a kernel's frame is from the double-precision reference, in the two figures the
// benchmark reports for every accuracy choice (power forms, fast math).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "image/image.hpp"

namespace clshade {

struct FrameError {
    // Largest |kernel - reference| / reference over the colour channels of covered pixels
    // whose reference value is at least relative_floor x the frame's largest channel value:
    // below that a relative error says more about a near-black pixel than about the kernel.
    double max_relative = 0;
    double rmse = 0;  // over all colour channels of covered pixels, in the image's units
    // The largest |kernel - reference| of any channel, and its pixel (an index into the image;
    // the first such pixel, 0 when `pixels` is empty). Infinite for a non-finite kernel value.
    double max_absolute = 0;
    uint32_t worst_pixel = 0;
};

inline constexpr double relative_floor = 1e-3;

// `pixels`: the covered pixels (GBuffer::pixel). A non-finite kernel value counts as an
// infinite error.
FrameError frame_error(const Image& kernel, const Image& reference, std::span<const uint32_t> pixels);

}  // namespace clshade
