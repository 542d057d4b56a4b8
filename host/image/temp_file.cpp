#include "image/temp_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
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

// At namespace scope, constructed before main: a signal handler may be the first to touch
// it, and a function-local static's first-use initialisation is not async-signal-safe.
static TemporaryRegistry live_temporary_files;

TemporaryRegistry& live_temporaries() { return live_temporary_files; }

void TemporaryRegistry::add(const std::filesystem::path& path) {
    const std::string text = path.string();
    if (text.size() >= sizeof(Slot::path)) return;  // too long to clean from a signal: left to the destructor
    for (Slot& slot : slots_) {
        int expected = 0;
        if (!slot.state.compare_exchange_strong(expected, 1)) continue;  // taken
        std::memcpy(slot.path, text.c_str(), text.size() + 1);
        slot.state.store(2);  // readable by remove_all_from_signal_handler
        return;
    }
}

void TemporaryRegistry::remove(const std::filesystem::path& path) {
    const std::string text = path.string();
    for (Slot& slot : slots_)
        if (slot.state.load() == 2 && text == slot.path) {
            slot.state.store(0);
            return;
        }
}

void TemporaryRegistry::remove_all_from_signal_handler() {
    for (Slot& slot : slots_)
        if (slot.state.load() == 2) ::unlink(slot.path);  // async-signal-safe
}

TempFile::TempFile(const std::filesystem::path& destination) : destination_(destination) {
    std::filesystem::path folder = destination.parent_path();
    if (folder.empty()) folder = ".";
    std::error_code error;
    if (!std::filesystem::is_directory(folder, error))
        throw RuntimeError("cannot write " + destination.string() + ": folder " + folder.string() +
                           " does not exist");
    if (std::filesystem::is_directory(destination, error))
        throw RuntimeError("cannot write " + destination.string() + ": it is a directory");
    for (int attempt = 0; attempt < 16; ++attempt) {
        // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "." + string.
        std::string name(1, '.');
        name += destination.stem().string();
        name += ".tmp-";
        name += random_tag();
        name += destination.extension().string();
        path_ = folder / name;
        // Created now, exclusively: proves the folder writable before any work is done, and
        // no other process can take the name.
        const int fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
        if (fd >= 0) {
            ::close(fd);
            live_temporaries().add(path_);
            return;
        }
        if (errno != EEXIST)
            throw RuntimeError("cannot write " + destination.string() + ": cannot create a file in " + folder.string() +
                               ": " + std::strerror(errno));
    }
    throw RuntimeError("cannot write " + destination.string() +
                       ": no free temporary file name in " + folder.string());
}

TempFile::~TempFile() {
    live_temporaries().remove(path_);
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
