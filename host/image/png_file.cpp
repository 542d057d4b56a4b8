// PNG files through libpng: 8-bit sRGB RGBA with an sRGB chunk and text metadata; read
// through libpng's simplified API, which converts any PNG (grey, palette, 16-bit, gAMA) to
// 8-bit sRGB RGBA, then decoded here to linear.
#include <png.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "common/parallel.hpp"
#include "image/image_codecs.hpp"
#include "image/png_image_data.hpp"
#include "image/srgb.hpp"
#include "image/srgb_byte.hpp"

namespace clshade {
namespace {

uint8_t to_byte(float encoded) {
    if (!(encoded > 0.0f)) return 0;  // also NaN: nothing sensible to show, so black
    if (encoded >= 1.0f) return 255;
    // lround of the float product, without the call: x + 0.5 is exact in double and x > 0, so
    // the truncation is floor(x + 0.5), which is lround(x) (half away from zero).
    const float x = encoded * 255.0f;
    return uint8_t(double(x) + 0.5);
}

// Pixels [first, end) of `image` as 8-bit RGBA into `bytes` (4 a pixel, from pixel 0):
// composited over options.png_background if set, colour exposed by `scale` and sRGB-encoded,
// alpha as linear coverage.
void convert_pixels(const Image& image, size_t first, size_t end, float scale, const WriteOptions& options,
                    uint8_t* bytes) {
    const size_t count = end - first;
    const float* in = &image.rgba[first * 4];
    std::vector<float> composited;
    if (options.png_background) {
        const auto& bg = *options.png_background;
        composited.resize(count * 4);
        for (size_t p = 0; p < count; ++p) {
            const float* rgba = in + p * 4;
            float* out = &composited[p * 4];
            const float a = std::clamp(rgba[3], 0.0f, 1.0f), out_a = a + (1.0f - a) * bg[3];
            for (int c = 0; c < 3; ++c) {
                const float premultiplied = rgba[c] + (1.0f - a) * bg[3] * bg[size_t(c)];
                out[c] = out_a > 0.0f ? premultiplied / out_a : 0.0f;  // PNG stores straight colour
            }
            out[3] = out_a;
        }
        in = composited.data();
    }
    uint8_t* out = bytes + first * 4;
    for (int c = 0; c < 3; ++c) srgb_bytes(in + c, 4, count, scale, out + c, 4);  // NaN goes to 0
    for (size_t p = 0; p < count; ++p) out[p * 4 + 3] = to_byte(in[p * 4 + 3]);   // alpha is linear coverage
}

// libpng reports errors by longjmp: the message is kept here, then the jump lands in
// write_file, where no object with a destructor is alive.
struct PngError {
    char message[256] = "unknown libpng error";
};

[[noreturn]] void on_png_error(png_structp png, png_const_charp message) {
    auto* error = static_cast<PngError*>(png_get_error_ptr(png));
    std::snprintf(error->message, sizeof error->message, "%s", message);
    png_longjmp(png, 1);
}

void on_png_warning(png_structp, png_const_charp) {}

// Image data larger than this goes into several IDAT chunks (any size up to 2^31 - 1 is valid;
// this keeps a reader's chunk buffer modest).
constexpr size_t kIdatChunkBytes = size_t(1) << 20;

// Writes a PNG of 8-bit RGBA rows whose image data (png_image_data) is `image_data`; returns
// false with `error` set on failure. libpng writes the header and text chunks and frames every
// chunk; the IDAT and IEND chunks go through png_write_chunk, since libpng compresses rows on
// one thread only.
bool write_file(const char* file, uint32_t width, uint32_t height, const std::vector<uint8_t>& image_data,
                png_text* texts, int text_count, PngError& error) {
    std::FILE* out = std::fopen(file, "wb");
    if (!out) {
        std::snprintf(error.message, sizeof error.message, "%s", std::strerror(errno));
        return false;
    }
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, on_png_error, on_png_warning);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        std::fclose(out);
        return false;
    }
    png_init_io(png, out);
    png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
    if (text_count > 0) png_set_text(png, info, texts, text_count);
    png_write_info(png, info);
    for (size_t at = 0; at < image_data.size(); at += kIdatChunkBytes)
        png_write_chunk(png, reinterpret_cast<png_const_bytep>("IDAT"), image_data.data() + at,
                        std::min(kIdatChunkBytes, image_data.size() - at));
    png_write_chunk(png, reinterpret_cast<png_const_bytep>("IEND"), nullptr, 0);
    png_destroy_write_struct(&png, &info);
    if (std::fclose(out) != 0) {
        std::snprintf(error.message, sizeof error.message, "%s", std::strerror(errno));
        return false;
    }
    return true;
}

}  // namespace

void write_png_file(const std::filesystem::path& destination, const std::filesystem::path& file,
                    const Image& image, const WriteOptions& options) {
    const size_t pixels = size_t(image.width) * image.height;
    const float scale = std::exp2(options.exposure);
    std::vector<uint8_t> bytes(pixels * 4);
    // Pixels converted in blocks on every hardware thread: each is converted alone, so the
    // bytes are the same on any number of threads.
    constexpr size_t kBlockPixels = size_t(1) << 16;
    parallel_for((pixels + kBlockPixels - 1) / kBlockPixels, thread_count(options.threads),
                 [&](size_t block) {
                     convert_pixels(image, block * kBlockPixels, std::min(pixels, (block + 1) * kBlockPixels),
                                    scale, options, bytes.data());
                 });
    // Text chunks: keywords of 1-79 characters (PNG's rule; longer ones are cut).
    std::vector<std::string> keys, values;
    for (const auto& [name, value] : options.metadata) {
        keys.push_back(name.substr(0, 79));
        values.push_back(value);
    }
    std::vector<png_text> texts(keys.size());
    for (size_t i = 0; i < keys.size(); ++i) {
        texts[i].compression = PNG_TEXT_COMPRESSION_NONE;
        texts[i].key = keys[i].data();
        texts[i].text = values[i].data();
        texts[i].text_length = values[i].size();
    }
    // (An image without pixels has no image data; libpng refuses its header.)
    const std::vector<uint8_t> image_data =
        pixels == 0 ? std::vector<uint8_t>()
                    : png_image_data(bytes.data(), image.width, image.height,
                                     png_image_data_parts(image.height, options.threads));
    PngError error;
    if (!write_file(file.c_str(), image.width, image.height, image_data, texts.data(), int(texts.size()),
                    error))
        throw RuntimeError("cannot write " + destination.string() + ": " + error.message);
}

Image read_png_file(const std::filesystem::path& path) {
    png_image png;
    std::memset(&png, 0, sizeof png);
    png.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&png, path.c_str()))
        throw InputError("cannot read image " + path.string() + ": " + png.message);
    if (png.width == 0 || png.height == 0 || uint64_t(png.width) * png.height > kMaxImagePixels) {
        png_image_free(&png);
        throw InputError("cannot read image " + path.string() + ": unsupported size " + std::to_string(png.width) +
                         "x" + std::to_string(png.height));
    }
    png.format = PNG_FORMAT_RGBA;  // 8-bit sRGB, alpha not premultiplied
    std::vector<uint8_t> bytes(PNG_IMAGE_SIZE(png));
    if (!png_image_finish_read(&png, nullptr, bytes.data(), 0, nullptr))
        throw InputError("cannot read image " + path.string() + ": " + png.message);
    Image image(png.width, png.height);
    for (size_t i = 0; i < bytes.size(); ++i) {
        const float v = float(bytes[i]) / 255.0f;
        image.rgba[i] = i % 4 == 3 ? v : srgb_decode(v);
    }
    return image;
}

}  // namespace clshade
