// Built program binaries kept on disk between runs, so that a warm start skips the OpenCL
// compiler (docs/ARCHITECTURE.md, "Program cache"). An entry is keyed by everything that
// decides the binary: the device, its driver and platform versions, the build options and
// the whole source text. The cache is an optimisation only: a missing, unreadable, corrupt
// or mismatched entry is a miss, a failed store is ignored, and nothing here throws.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace clshade {

class ProgramBinaryCache {
public:
    // The folder from $CLSHADE_CACHE_DIR, else $XDG_CACHE_HOME/clshade, else
    // $HOME/.cache/clshade; disabled when CLSHADE_CACHE_DIR is "off" or no folder is named.
    static ProgramBinaryCache from_environment();

    ProgramBinaryCache() = default;  // disabled
    // At most `max_bytes` of entries are kept: after a store, the least recently used ones
    // (by modification time, which a hit refreshes) go until the rest fit in 3/4 of it.
    explicit ProgramBinaryCache(std::filesystem::path folder, uint64_t max_bytes = kDefaultMaxBytes)
        : folder_(std::move(folder)), max_bytes_(max_bytes) {}
    // Every kernel or option change makes new entries (a development session made 150 MiB).
    static constexpr uint64_t kDefaultMaxBytes = uint64_t(512) << 20;

    bool enabled() const { return !folder_.empty(); }
    const std::filesystem::path& folder() const { return folder_; }

    // The binary stored under `key`, or nothing (miss, unreadable, corrupt, another key).
    std::optional<std::vector<unsigned char>> load(const std::string& key) const;
    // Stores `binary` under `key`: written to a temporary file and renamed into place, so
    // that concurrent runs only ever read whole entries. Best effort.
    void store(const std::string& key, const std::vector<unsigned char>& binary) const;
    // Where `key`'s entry lives (named by a hash of the key; the key itself is inside).
    std::filesystem::path entry_path(const std::string& key) const;

private:
    void evict_least_recently_used() const;

    std::filesystem::path folder_;
    uint64_t max_bytes_ = kDefaultMaxBytes;
};

// 64-bit FNV-1a, the entries' name and checksum (not a security measure: an entry is
// trusted only when its stored key equals the one asked for).
uint64_t fnv1a64(const void* data, size_t size, uint64_t hash = 0xcbf29ce484222325ull);

}  // namespace clshade
