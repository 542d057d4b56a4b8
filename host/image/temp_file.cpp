#include "image/temp_file.hpp"

#include <cstdio>
#include <random>
#include <string>
#include <system_error>

#include "common/error.hpp"

namespace clshade {
namespace {

std::string random_tag() {
    static thread_local std::mt19937_64 generator{std::random_device{}()};
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(generator()));
    return text;
}

}  // namespace

TempFile::TempFile(const std::filesystem::path& destination) : destination_(destination) {
    std::filesystem::path folder = destination.parent_path();
    if (folder.empty()) folder = ".";
    std::error_code error;
    if (!std::filesystem::is_directory(folder, error))
        throw RuntimeError("cannot write " + destination.string() + ": folder " + folder.string() +
                           " does not exist");
    for (int attempt = 0; attempt < 16; ++attempt) {
        // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "." + string.
        std::string name(1, '.');
        name += destination.stem().string();
        name += ".tmp-";
        name += random_tag();
        name += destination.extension().string();
        path_ = folder / name;
        if (!std::filesystem::exists(path_, error)) return;
    }
    throw RuntimeError("cannot write " + destination.string() +
                       ": no free temporary file name in " + folder.string());
}

TempFile::~TempFile() {
    if (committed_) return;
    std::error_code ignored;  // nothing to do about a failed cleanup while unwinding
    std::filesystem::remove(path_, ignored);
}

void TempFile::commit() {
    std::error_code error;
    std::filesystem::rename(path_, destination_, error);
    if (error)
        throw RuntimeError("cannot write " + destination_.string() + ": renaming " +
                           path_.string() + " into place failed: " + error.message());
    committed_ = true;
}

}  // namespace clshade
