// Bytes of files the loader tests write: base64 for data: URIs, PNG and JPEG images.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace clshade::test {

std::string base64(const std::string& bytes);

// An 8-bit RGBA PNG of `rgba` (width x height x 4 bytes, top row first), by libpng's
// simplified writer.
std::string png_bytes(uint32_t width, uint32_t height, const std::vector<uint8_t>& rgba);

// The colour spaces jpeg_bytes writes: 1 (greyscale), 3 (RGB, stored as YCbCr) or 4 (CMYK)
// bytes per pixel.
enum class JpegColours { Grey = 1, Rgb = 3, Cmyk = 4 };

// A baseline JPEG of `pixels` (width x height x the colours' bytes, top row first) at
// quality 100 with no chroma subsampling, by libjpeg: as near the pixels as JPEG gets.
std::string jpeg_bytes(uint32_t width, uint32_t height, JpegColours colours,
                       const std::vector<uint8_t>& pixels);

}  // namespace clshade::test
