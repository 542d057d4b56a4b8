// Bytes of files the loader tests write: base64 for data: URIs, PNG images.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace clshade::test {

std::string base64(const std::string& bytes);

// An 8-bit RGBA PNG of `rgba` (width x height x 4 bytes, top row first), by libpng's
// simplified writer.
std::string png_bytes(uint32_t width, uint32_t height, const std::vector<uint8_t>& rgba);

}  // namespace clshade::test
