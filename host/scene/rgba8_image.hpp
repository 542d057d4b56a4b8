// A decoded texture image before colour conversion: 8-bit RGBA as the file encodes it
// (png_decode.hpp and jpeg_decode.hpp make one).
#pragma once

#include <cstdint>
#include <vector>

namespace clshade {

struct Rgba8Image {
    uint32_t width = 0, height = 0;
    std::vector<uint8_t> rgba;  // width * height * 4, top row first
};

}  // namespace clshade
