// read_image: any file OpenImageIO reads, as linear float RGBA.
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "image/image.hpp"
#include "image/srgb.hpp"

namespace clshade {
namespace {

// Same bound as the rasterizer's targets: refuse to allocate for absurd headers.
constexpr uint64_t kMaxPixels = uint64_t(1) << 28;
// The largest file that can hold such an image: 2^28 RGBA pixels of 32-bit floats is 4 GiB
// uncompressed; twice that leaves room for any container overhead. Anything larger (a
// sparse file, a mistake) is refused before a byte is read.
constexpr uint64_t kMaxImageFileBytes = uint64_t(1) << 33;

std::string lower(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return text;
}

enum class Transfer { Linear, Srgb, Gamma };

// How the file's values relate to linear light. OpenImageIO reports it in
// "oiio:ColorSpace" ("sRGB" for PNG and JPEG, "GammaCorrected<g>" when a PNG carries a gAMA
// chunk, "Linear" for EXR); files that say nothing are sRGB if they hold integers.
Transfer transfer_of(const OIIO::ImageSpec& spec, float& gamma) {
    std::string space = lower(spec.get_string_attribute("oiio:ColorSpace"));
    gamma = spec.get_float_attribute("oiio:Gamma", 2.2f);
    if (space == "srgb" || space == "srgb_texture" || space == "srgb_rec709_scene")
        return Transfer::Srgb;
    if (space.rfind("gammacorrected", 0) == 0 || space.rfind("gamma", 0) == 0)
        return gamma > 0.0f ? Transfer::Gamma : Transfer::Srgb;
    if (!space.empty()) return Transfer::Linear;
    bool integer = spec.format.basetype != OIIO::TypeDesc::FLOAT &&
                   spec.format.basetype != OIIO::TypeDesc::HALF &&
                   spec.format.basetype != OIIO::TypeDesc::DOUBLE;
    return integer ? Transfer::Srgb : Transfer::Linear;
}

int find_channel(const OIIO::ImageSpec& spec, const char* name) {
    for (size_t c = 0; c < spec.channelnames.size(); ++c)
        if (spec.channelnames[c] == name) return int(c);
    return -1;
}

}  // namespace

Image read_image(const std::filesystem::path& path) {
    // Only regular files of a plausible size: /dev/zero, a FIFO or a terminal would never end.
    std::error_code ec;
    const std::filesystem::file_status status = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(status)) throw InputError("cannot read image " + path.string() + ": file not found");
    if (!std::filesystem::is_regular_file(status))
        throw InputError("cannot read image " + path.string() + ": not a regular file");
    const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
    if (ec) throw InputError("cannot read image " + path.string() + ": " + ec.message());
    if (bytes > kMaxImageFileBytes)
        throw InputError("cannot read image " + path.string() + ": file is too large (" + std::to_string(bytes) +
                         " bytes)");
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);  // colour exactly as stored
    auto in = OIIO::ImageInput::open(path.string(), &config);
    if (!in) throw InputError("cannot read image " + path.string() + ": " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 || spec.depth > 1 ||
        uint64_t(spec.width) * uint64_t(spec.height) > kMaxPixels)
        throw InputError("cannot read image " + path.string() + ": unsupported size " +
                         std::to_string(spec.width) + "x" + std::to_string(spec.height) + " with " +
                         std::to_string(spec.nchannels) + " channels");
    const size_t channels = size_t(spec.nchannels);
    const size_t pixels = size_t(spec.width) * size_t(spec.height);
    std::vector<float> data(pixels * channels);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, data.data())) {
        throw InputError("cannot read image " + path.string() + ": " + in->geterror());
    }

    // Map file channels onto RGBA: by name where the file names them R, G, B (A),
    // otherwise by position (1: grey, 2: grey + alpha, 3: RGB, 4+: RGBA).
    int source[4] = {-1, -1, -1, -1};
    int r = find_channel(spec, "R"), g = find_channel(spec, "G"), b = find_channel(spec, "B");
    if (r >= 0 && g >= 0 && b >= 0) {
        source[0] = r, source[1] = g, source[2] = b;
        source[3] = find_channel(spec, "A");
    } else if (channels <= 2) {
        source[0] = source[1] = source[2] = 0;
        if (channels == 2) source[3] = 1;
    } else {
        source[0] = 0, source[1] = 1, source[2] = 2;
        if (channels >= 4) source[3] = 3;
    }
    if (source[3] < 0 && spec.alpha_channel >= 0 && spec.alpha_channel < spec.nchannels &&
        spec.alpha_channel != source[0] && spec.alpha_channel != source[1] &&
        spec.alpha_channel != source[2])
        source[3] = spec.alpha_channel;

    float gamma = 2.2f;
    Transfer transfer = transfer_of(spec, gamma);
    auto linear = [&](float v) {
        switch (transfer) {
            case Transfer::Srgb:
                return srgb_decode(v);
            case Transfer::Gamma:
                return v > 0.0f ? std::pow(v, gamma) : v;
            default:
                return v;
        }
    };

    Image image(uint32_t(spec.width), uint32_t(spec.height));
    for (size_t p = 0; p < pixels; ++p) {
        const float* src = &data[p * channels];
        float* dst = &image.rgba[p * 4];
        for (int c = 0; c < 3; ++c) dst[c] = linear(src[source[c]]);
        dst[3] = source[3] >= 0 ? src[source[3]] : 1.0f;
    }
    return image;
}

}  // namespace clshade
