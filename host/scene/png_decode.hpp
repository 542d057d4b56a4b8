// PNG bytes in memory to 8-bit RGBA, for textures (libpng's simplified API: every PNG colour
// type and bit depth, converted to sRGB-encoded 8-bit RGBA as the PNG says its colours are).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "scene/rgba8_image.hpp"

namespace clshade {

// True when `bytes` start with the PNG signature.
bool is_png(const std::vector<unsigned char>& bytes);

// Decodes `bytes`; on failure returns false with `error` saying why. An image of more than
// `max_pixels` pixels is refused before anything is allocated for it.
bool decode_png(const std::vector<unsigned char>& bytes, uint64_t max_pixels, Rgba8Image& out,
                std::string& error);

}  // namespace clshade
