// Which file formats write_image supports, chosen by the file's extension.
#pragma once

#include <filesystem>

namespace clshade {

enum class ImageFormat { Exr, Png };

// The format for `path` by its extension, case-insensitive; InputError naming the supported
// extensions otherwise.
ImageFormat image_format_for(const std::filesystem::path& path);

}  // namespace clshade
