// JPEG bytes in memory to 8-bit RGBA, for textures (libjpeg-turbo: baseline and progressive,
// greyscale, YCbCr and RGB; alpha is 255 since JPEG has none). CMYK/YCCK files are refused.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "scene/rgba8_image.hpp"

namespace clshade {

// True when `bytes` start with a JPEG's start-of-image marker (FF D8 FF).
bool is_jpeg(const std::vector<unsigned char>& bytes);

// Decodes `bytes`; on failure returns false with `error` saying why (libjpeg's message). An
// image of more than `max_pixels` pixels is refused before its pixels are decoded. A stream
// libjpeg can finish with warnings (e.g. data cut short, whose last rows it fills grey) is
// accepted, as image viewers show it.
bool decode_jpeg(const std::vector<unsigned char>& bytes, uint64_t max_pixels, Rgba8Image& out,
                 std::string& error);

}  // namespace clshade
