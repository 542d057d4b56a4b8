// Linear float RGBA images, their files (EXR, PNG) and error metrics between them.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/default_init_allocator.hpp"
#include "image/temp_file.hpp"

namespace clshade {

struct Image {
    uint32_t width = 0, height = 0;
    // 4 floats per pixel, row-major, top row first, linear
    UninitialisedVector<float> rgba;

    // Not written: for a caller that writes every value itself (read_back_image, whose copy's
    // threads then touch the pages first).
    struct Uninitialised {};

    Image() = default;
    Image(uint32_t w, uint32_t h) : width(w), height(h), rgba(size_t(w) * h * 4, 0.0f) {}
    Image(uint32_t w, uint32_t h, Uninitialised) : width(w), height(h), rgba(size_t(w) * h * 4) {}
    float* at(uint32_t x, uint32_t y) { return &rgba[(size_t(y) * width + x) * 4]; }
    const float* at(uint32_t x, uint32_t y) const { return &rgba[(size_t(y) * width + x) * 4]; }
};

// Whether a and b have the same size and every value the same bits (NaNs and the signs of
// zeros included): what a test or benchmark means by "the same frame".
inline bool same_bits(const Image& a, const Image& b) {
    return a.width == b.width && a.height == b.height && a.rgba.size() == b.rgba.size() &&
           std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)) == 0;
}

// An extra named channel of an EXR file (an AOV such as "N.X" or "Z"), one float per pixel.
struct NamedChannel {
    std::string name;
    std::vector<float> values;
};

struct WriteOptions {
    float exposure = 0.0f;  // PNG only: scale by 2^exposure before sRGB encoding
    std::vector<NamedChannel> extra_channels;  // EXR only; ignored for PNG
    // Text metadata (EXR header attributes, PNG text chunks), e.g. "clshade:interrupted".
    std::vector<std::pair<std::string, std::string>> metadata;
    // PNG only: composite the (premultiplied) pixels over this straight RGBA background and
    // store straight alpha, as PNG means it; e.g. {0, 0, 0, 1} for an opaque PNG. Absent:
    // colour and alpha are stored as they are.
    std::optional<std::array<float, 4>> png_background;
    // PNG only: threads that convert the pixels and compress them (0: one per hardware thread).
    // The file is the same for any count that gives the image the same parts (png_image_data).
    unsigned threads = 0;
};

// Composites premultiplied `image` over the straight RGBA `background`:
// rgb += (1 - a) A_bg rgb_bg, a += (1 - a) A_bg.
void composite_over(Image& image, const std::array<float, 4>& background);

// Writes .exr (float RGBA + extra channels) or .png (8-bit sRGB, clamped), chosen by the
// extension. The file is written to a temporary file in the same folder and renamed into
// place, so a failure never leaves a half-written file nor clobbers an older one.
// Throws InputError for an unsupported extension, RuntimeError if the write fails.
void write_image(const std::filesystem::path& path, const Image& image,
                 const WriteOptions& options = {});

// Several outputs of one image, all or nothing. The constructor checks each path (format,
// folder, not a directory, not named twice) and creates its temporary file, so an unwritable
// output fails (InputError) before any work is done; write() fills every temporary and only
// then renames them all into place. Destroyed without write(), it removes the temporaries.
class OutputFiles {
public:
    explicit OutputFiles(const std::vector<std::filesystem::path>& paths);
    ~OutputFiles();
    OutputFiles(const OutputFiles&) = delete;
    OutputFiles& operator=(const OutputFiles&) = delete;
    void write(const Image& image, const WriteOptions& options = {});
    // The stale temporaries of these outputs that reserving them removed (TempFile::stale).
    std::vector<StaleTemporary> stale() const;

private:
    std::vector<std::filesystem::path> paths_;
    std::vector<std::unique_ptr<TempFile>> temporaries_;
};

// Reads an EXR or PNG file (told apart by content, not name) as linear float RGBA: EXR's
// R, G, B, A (or grey from Y or its first channel; A is 1 where absent), PNG of any kind
// converted to 8-bit sRGB RGBA by libpng and decoded. Throws InputError naming the file if
// it cannot be read.
Image read_image(const std::filesystem::path& path);

// Every channel of an EXR file by name, and its string attributes (partial frames).
struct ExrContents {
    uint32_t width = 0, height = 0;
    std::vector<std::pair<std::string, std::vector<float>>> channels;
    std::vector<std::pair<std::string, std::string>> metadata;
};
ExrContents read_exr_contents(const std::filesystem::path& path);  // InputError naming the file

struct ChannelError {
    double max_abs = 0;   // max |a - b|
    double rmse = 0;      // sqrt(mean (a - b)^2)
    double rel_rmse = 0;  // sqrt(mean ((a - b) / (|b| + eps))^2), eps in image.cpp
    double psnr = 0;      // 20 log10(peak / rmse), peak = max |b| (1 when b is all 0); inf when equal
};

struct ImageComparison {
    ChannelError channel[4];  // R, G, B, A
    uint32_t worst_x = 0, worst_y = 0;  // pixel of the largest |a - b| over RGB
};

// Compares a against the reference b. Throws InputError if their sizes differ.
ImageComparison compare_images(const Image& a, const Image& b);

// A false-colour image of the per-pixel max |a - b| over RGB, scaled so that the largest
// difference is white-hot.
Image error_heatmap(const Image& a, const Image& b);

}  // namespace clshade
