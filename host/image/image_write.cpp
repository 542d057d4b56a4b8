// write_image: EXR (float RGBA + named AOV channels) and PNG (8-bit sRGB) through
// image_codecs.hpp, always through a temporary file that is renamed into place.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "image/image.hpp"
#include "image/image_codecs.hpp"
#include "image/image_format.hpp"
#include "image/srgb.hpp"
#include "image/temp_file.hpp"

namespace clshade {
namespace {

void check_image(const std::filesystem::path& path, const Image& image, const WriteOptions& options,
                 ImageFormat format) {
    size_t pixels = size_t(image.width) * image.height;
    if (image.width == 0 || image.height == 0 || image.rgba.size() != pixels * 4)
        throw InputError("cannot write " + path.string() + ": image of " +
                         std::to_string(image.width) + "x" + std::to_string(image.height) +
                         " pixels holds " + std::to_string(image.rgba.size()) + " floats");
    if (!std::isfinite(options.exposure))
        throw InputError("cannot write " + path.string() + ": exposure is not finite");
    if (format != ImageFormat::Exr) return;
    std::set<std::string> names{"R", "G", "B", "A"};
    for (const NamedChannel& channel : options.extra_channels) {
        if (channel.name.empty() || !names.insert(channel.name).second)
            throw InputError("cannot write " + path.string() + ": channel name '" + channel.name +
                             "' is empty or used twice");
        if (channel.values.size() != pixels)
            throw InputError("cannot write " + path.string() + ": channel " + channel.name +
                             " has " + std::to_string(channel.values.size()) + " values for " +
                             std::to_string(pixels) + " pixels");
    }
}

}  // namespace

void write_image_file(const std::filesystem::path& destination, const std::filesystem::path& file,
                      const Image& image, const WriteOptions& options) {
    ImageFormat format = image_format_for(destination);
    check_image(destination, image, options, format);
    if (format == ImageFormat::Exr)
        write_exr_file(destination, file, image, options);
    else
        write_png_file(destination, file, image, options);
}

void write_image(const std::filesystem::path& path, const Image& image,
                 const WriteOptions& options) {
    image_format_for(path);  // an unsupported extension fails before a file is created
    TempFile temp(path);
    write_image_file(path, temp.path(), image, options);
    temp.commit();
}

OutputFiles::OutputFiles(const std::vector<std::filesystem::path>& paths) : paths_(paths) {
    // One file named twice (a.png and ./a.png alike) would be written twice, the second write
    // over the first: a slip in the command line, said before any file is created.
    for (size_t i = 0; i < paths.size(); ++i)
        for (size_t j = 0; j < i; ++j) {
            std::error_code i_error, j_error;
            const auto a = std::filesystem::weakly_canonical(paths[i], i_error);
            const auto b = std::filesystem::weakly_canonical(paths[j], j_error);
            if (!i_error && !j_error && a == b)
                throw InputError("output " + paths[i].string() + " is named twice (as " + paths[j].string() +
                                 ")");
        }
    for (const auto& path : paths) {
        image_format_for(path);
        try {
            temporaries_.push_back(std::make_unique<TempFile>(path));
        } catch (const RuntimeError& e) {
            throw InputError(e.what());
        }
    }
}

OutputFiles::~OutputFiles() = default;

std::vector<StaleTemporary> OutputFiles::stale() const {
    std::vector<StaleTemporary> all;
    for (const auto& t : temporaries_) all.insert(all.end(), t->stale().begin(), t->stale().end());
    return all;
}

void OutputFiles::write(const Image& image, const WriteOptions& options) {
    for (size_t i = 0; i < paths_.size(); ++i) write_image_file(paths_[i], temporaries_[i]->path(), image, options);
    for (auto& temp : temporaries_) temp->commit();
}

}  // namespace clshade
