// The file formats behind read_image and write_image (host/image only): EXR through
// OpenEXR, PNG through libpng. Not OpenImageIO: loading Debian's OpenImageIO and the ~260
// libraries it pulls in cost 0.2 s before main() on every run (docs/PERFORMANCE.md, "Start-up").
#pragma once

#include <filesystem>

#include "common/image_limits.hpp"
#include "image/image.hpp"

namespace clshade {

// Write `image` to `file` (a temporary); messages name `destination`. RuntimeError on failure.
void write_exr_file(const std::filesystem::path& destination, const std::filesystem::path& file,
                    const Image& image, const WriteOptions& options);
void write_png_file(const std::filesystem::path& destination, const std::filesystem::path& file,
                    const Image& image, const WriteOptions& options);

// Read as linear float RGBA; InputError naming the file on failure or an absurd size.
Image read_exr_file(const std::filesystem::path& path);
Image read_png_file(const std::filesystem::path& path);

}  // namespace clshade
