// write_image: EXR (float RGBA + named AOV channels) and PNG (8-bit sRGB) via OpenImageIO,
// always through a temporary file that is renamed into place.
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "image/image.hpp"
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

// Writes interleaved pixels of `type` with `spec` to `file`; RuntimeError with
// OpenImageIO's message on failure.
void write_pixels(const std::filesystem::path& destination, const std::filesystem::path& file,
                  const OIIO::ImageSpec& spec, OIIO::TypeDesc type, const void* pixels) {
    auto out = OIIO::ImageOutput::create(file.string());
    if (!out) throw RuntimeError("cannot write " + destination.string() + ": " + OIIO::geterror());
    bool ok = out->open(file.string(), spec) && out->write_image(type, pixels);
    ok = out->close() && ok;
    if (!ok) {
        std::string message = out->geterror();
        if (message.empty()) message = OIIO::geterror();
        throw RuntimeError("cannot write " + destination.string() + ": " + message);
    }
}

void write_exr(const std::filesystem::path& destination, const std::filesystem::path& file,
               const Image& image, const WriteOptions& options) {
    const size_t pixels = size_t(image.width) * image.height;
    const size_t channels = 4 + options.extra_channels.size();
    OIIO::ImageSpec spec(int(image.width), int(image.height), int(channels), OIIO::TypeDesc::FLOAT);
    spec.channelnames = {"R", "G", "B", "A"};
    for (const NamedChannel& channel : options.extra_channels)
        spec.channelnames.push_back(channel.name);
    spec.alpha_channel = 3;
    spec.attribute("compression", "zip");  // lossless
    for (const auto& [name, value] : options.metadata) spec.attribute(name, value);

    std::vector<float> interleaved(pixels * channels);
    for (size_t p = 0; p < pixels; ++p) {
        float* dst = &interleaved[p * channels];
        std::copy_n(&image.rgba[p * 4], 4, dst);
        for (size_t c = 0; c < options.extra_channels.size(); ++c)
            dst[4 + c] = options.extra_channels[c].values[p];
    }
    write_pixels(destination, file, spec, OIIO::TypeDesc::FLOAT, interleaved.data());
}

uint8_t to_byte(float encoded) {
    if (!(encoded > 0.0f)) return 0;  // also NaN: nothing sensible to show, so black
    if (encoded >= 1.0f) return 255;
    return uint8_t(std::lround(encoded * 255.0f));
}

void write_png(const std::filesystem::path& destination, const std::filesystem::path& file,
               const Image& image, const WriteOptions& options) {
    const size_t pixels = size_t(image.width) * image.height;
    const float scale = std::exp2(options.exposure);
    std::vector<uint8_t> bytes(pixels * 4);
    for (size_t p = 0; p < pixels; ++p) {
        for (int c = 0; c < 3; ++c) {
            float v = image.rgba[p * 4 + size_t(c)] * scale;
            v = v > 0.0f ? std::min(v, 1.0f) : 0.0f;  // NaN too goes to 0
            bytes[p * 4 + size_t(c)] = to_byte(srgb_encode(v));
        }
        bytes[p * 4 + 3] = to_byte(image.rgba[p * 4 + 3]);  // alpha is linear coverage
    }
    OIIO::ImageSpec spec(int(image.width), int(image.height), 4, OIIO::TypeDesc::UINT8);
    spec.alpha_channel = 3;
    spec.attribute("oiio:ColorSpace", "sRGB");
    // The bytes are final: OpenImageIO must not un-premultiply colour by alpha on the way
    // out (read_image asks it not to premultiply on the way in, either).
    spec.attribute("oiio:UnassociatedAlpha", 1);
    for (const auto& [name, value] : options.metadata) spec.attribute(name, value);
    write_pixels(destination, file, spec, OIIO::TypeDesc::UINT8, bytes.data());
}

}  // namespace

void write_image_file(const std::filesystem::path& destination, const std::filesystem::path& file,
                      const Image& image, const WriteOptions& options) {
    ImageFormat format = image_format_for(destination);
    check_image(destination, image, options, format);
    if (format == ImageFormat::Exr)
        write_exr(destination, file, image, options);
    else
        write_png(destination, file, image, options);
}

void write_image(const std::filesystem::path& path, const Image& image,
                 const WriteOptions& options) {
    image_format_for(path);  // an unsupported extension fails before a file is created
    TempFile temp(path);
    write_image_file(path, temp.path(), image, options);
    temp.commit();
}

OutputFiles::OutputFiles(const std::vector<std::filesystem::path>& paths) : paths_(paths) {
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
