// A temporary file next to its destination, moved into place by commit() and removed if
// the write is abandoned, so that readers only ever see a complete file.
#pragma once

#include <array>
#include <atomic>
#include <filesystem>
#include <string>
#include <vector>

namespace clshade {

// The temporary files that exist right now, so that a signal handler can remove them before
// the process dies (cli/interrupt.cpp): fixed slots, no allocation, lock-free.
class TemporaryRegistry {
public:
    void add(const std::filesystem::path& path);
    void remove(const std::filesystem::path& path);
    void remove_all_from_signal_handler();  // only async-signal-safe calls (unlink)

private:
    struct Slot {
        std::atomic<int> state{0};  // 0 free, 1 being filled, 2 holds a path
        char path[4096];
    };
    std::array<Slot, 32> slots_;
};
TemporaryRegistry& live_temporaries();

// A temporary that a killed process left behind for `destination` (SIGKILL, a crash, a
// power cut: nothing could remove it then).
struct StaleTemporary {
    std::filesystem::path path;
    long pid = 0;  // the process that created it, no longer running
};

// Removes the stale temporaries of `destination` this user owns: files named as TempFile
// names them, created on this host by a process that no longer exists, owned by this user.
// Another running process's temporaries, other users' files and anything else are left alone.
// Returns what was removed.
std::vector<StaleTemporary> remove_stale_temporaries(const std::filesystem::path& destination);

class TempFile {
public:
    // Creates an empty file with an unused name ".<stem>.tmp-<host>-<pid>-<random><extension>"
    // in destination's folder (the extension is kept so that the format the name promises
    // by it; host and pid let a later run tell a stale one). Throws RuntimeError when the
    // folder is missing or unwritable or the destination is a directory, so that callers can
    // find this out before doing the work. First removes the destination's stale temporaries
    // (remove_stale_temporaries), which stale() then lists.
    explicit TempFile(const std::filesystem::path& destination);
    ~TempFile();
    TempFile(const TempFile&) = delete;
    TempFile& operator=(const TempFile&) = delete;

    const std::filesystem::path& path() const { return path_; }
    const std::vector<StaleTemporary>& stale() const { return stale_; }

    // Renames the temporary file onto the destination (atomic on POSIX file systems).
    // Throws RuntimeError if that fails; the temporary file is then removed.
    void commit();

private:
    std::filesystem::path destination_, path_;
    std::vector<StaleTemporary> stale_;
    bool committed_ = false;
};

// Writes `contents` to `destination` through a TempFile: the destination is replaced only by
// a complete file, and left as it was (an older file kept) when anything fails. Throws
// RuntimeError naming the file.
void write_file_atomically(const std::filesystem::path& destination, const std::string& contents);

}  // namespace clshade
