// read_image: EXR and PNG files (image_codecs.hpp), told apart by their first bytes, as
// linear float RGBA.
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/error.hpp"
#include "image/image.hpp"
#include "image/image_codecs.hpp"

namespace clshade {
namespace {

// The largest file that can hold the largest image read: 2^28 RGBA pixels of 32-bit floats
// is 4 GiB uncompressed; twice that leaves room for any container overhead. Anything larger
// (a sparse file, a mistake) is refused before a byte is read.
constexpr uint64_t kMaxImageFileBytes = uint64_t(1) << 33;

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
    unsigned char magic[8] = {};
    std::ifstream in(path, std::ios::binary);
    in.read(reinterpret_cast<char*>(magic), sizeof magic);
    static const unsigned char png_magic[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    static const unsigned char exr_magic[4] = {0x76, 0x2f, 0x31, 0x01};
    if (in.gcount() == 8 && std::memcmp(magic, png_magic, 8) == 0) return read_png_file(path);
    if (in.gcount() >= 4 && std::memcmp(magic, exr_magic, 4) == 0) return read_exr_file(path);
    throw InputError("cannot read image " + path.string() + ": not an EXR or PNG file (clshade reads those two)");
}

}  // namespace clshade
