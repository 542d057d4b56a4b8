#include "scene/png_decode.hpp"

#include <png.h>

#include <cstring>

namespace clshade {

bool is_png(const std::vector<unsigned char>& bytes) {
    static const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    return bytes.size() >= 8 && std::memcmp(bytes.data(), signature, 8) == 0;
}

bool decode_png(const std::vector<unsigned char>& bytes, uint64_t max_pixels, Rgba8Image& out,
                std::string& error) {
    png_image image;
    std::memset(&image, 0, sizeof image);
    image.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size())) {
        error = image.message;
        return false;
    }
    const uint64_t pixels = uint64_t(image.width) * image.height;
    if (image.width == 0 || image.height == 0 || pixels > max_pixels) {
        error = std::to_string(image.width) + " x " + std::to_string(image.height) + " pixels is more than " +
                std::to_string(max_pixels);
        png_image_free(&image);
        return false;
    }
    image.format = PNG_FORMAT_RGBA;
    out.width = image.width;
    out.height = image.height;
    out.rgba.assign(PNG_IMAGE_SIZE(image), 0);
    if (!png_image_finish_read(&image, nullptr, out.rgba.data(), 0, nullptr)) {
        error = image.message;
        png_image_free(&image);
        out = {};
        return false;
    }
    return true;
}

}  // namespace clshade
