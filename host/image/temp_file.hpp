// A temporary file next to its destination, moved into place by commit() and removed if
// the write is abandoned, so that readers only ever see a complete file.
#pragma once

#include <filesystem>

namespace clshade {

class TempFile {
public:
    // Picks an unused name ".<stem>.tmp-<random><extension>" in destination's folder; the
    // extension is kept because OpenImageIO chooses the format by it.
    explicit TempFile(const std::filesystem::path& destination);
    ~TempFile();
    TempFile(const TempFile&) = delete;
    TempFile& operator=(const TempFile&) = delete;

    const std::filesystem::path& path() const { return path_; }

    // Renames the temporary file onto the destination (atomic on POSIX file systems).
    // Throws RuntimeError if that fails; the temporary file is then removed.
    void commit();

private:
    std::filesystem::path destination_, path_;
    bool committed_ = false;
};

}  // namespace clshade
