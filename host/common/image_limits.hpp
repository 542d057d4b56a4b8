// The largest image clshade makes or reads, one bound for the rasterizer's targets and the image
// readers' headers.
#pragma once

#include <cstdint>

namespace clshade {

// 2^28 pixels in all: the G-buffer of such an image already takes about 14 GiB. The rasterizer
// refuses larger targets, the readers larger headers (no allocation for an absurd size), and
// png_image_data's parts stay below 4 GiB, which its zlib calls rely on.
constexpr uint64_t kMaxImagePixels = uint64_t(1) << 28;

}  // namespace clshade
