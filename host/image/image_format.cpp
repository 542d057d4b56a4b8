#include "image/image_format.hpp"

#include <algorithm>
#include <cctype>
#include <string>

#include "common/error.hpp"

namespace clshade {

ImageFormat image_format_for(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    if (ext == ".exr") return ImageFormat::Exr;
    if (ext == ".png") return ImageFormat::Png;
    throw InputError("cannot write " + path.string() + ": unsupported extension '" +
                     path.extension().string() + "' (supported: .exr, .png)");
}

}  // namespace clshade
