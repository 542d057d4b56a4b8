#include "cl/program_cache.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <system_error>

namespace clshade {
namespace {

// An entry: magic, key size and key, binary size and binary, then the FNV-1a checksum of
// everything before it. Sizes and the checksum are little-endian u64 (host order here:
// entries never leave the machine that wrote them).
constexpr char kMagic[8] = {'C', 'L', 'S', 'P', 'R', 'G', '0', '1'};
// An entry larger than this is not ours (PoCL's binaries of clshade's kernels are < 4 MiB).
constexpr uint64_t kMaxEntryBytes = uint64_t(256) << 20;

void append_u64(std::vector<unsigned char>& out, uint64_t v) {
    const auto* p = reinterpret_cast<const unsigned char*>(&v);
    out.insert(out.end(), p, p + sizeof v);
}

bool read_u64(const std::vector<unsigned char>& in, size_t& at, uint64_t& v) {
    if (in.size() - at < sizeof v) return false;
    std::memcpy(&v, in.data() + at, sizeof v);
    at += sizeof v;
    return true;
}

std::string hex64(uint64_t v) {
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(v));
    return text;
}

}  // namespace

uint64_t fnv1a64(const void* data, size_t size, uint64_t hash) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < size; ++i) hash = (hash ^ p[i]) * 0x100000001b3ull;
    return hash;
}

ProgramBinaryCache ProgramBinaryCache::from_environment() {
    if (const char* dir = std::getenv("CLSHADE_CACHE_DIR"); dir && *dir) {
        if (std::string(dir) == "off") return {};
        return ProgramBinaryCache(dir);
    }
    if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
        return ProgramBinaryCache(std::filesystem::path(xdg) / "clshade");
    if (const char* home = std::getenv("HOME"); home && *home)
        return ProgramBinaryCache(std::filesystem::path(home) / ".cache" / "clshade");
    return {};
}

std::filesystem::path ProgramBinaryCache::entry_path(const std::string& key) const {
    return folder_ / ("program-" + hex64(fnv1a64(key.data(), key.size())) + ".bin");
}

std::optional<std::vector<unsigned char>> ProgramBinaryCache::load(const std::string& key) const {
    if (!enabled()) return std::nullopt;
    const std::filesystem::path path = entry_path(key);
    std::error_code error;
    const auto size = std::filesystem::file_size(path, error);
    if (error || size > kMaxEntryBytes || !std::filesystem::is_regular_file(path, error)) return std::nullopt;
    std::vector<unsigned char> bytes(static_cast<size_t>(size));
    std::ifstream in(path, std::ios::binary);
    if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size())))
        return std::nullopt;
    // Checksum first: a truncated or damaged entry is a miss, whatever its sizes say.
    if (bytes.size() < sizeof kMagic + 3 * sizeof(uint64_t)) return std::nullopt;
    uint64_t checksum;
    std::memcpy(&checksum, bytes.data() + bytes.size() - sizeof checksum, sizeof checksum);
    bytes.resize(bytes.size() - sizeof checksum);
    if (fnv1a64(bytes.data(), bytes.size()) != checksum) return std::nullopt;
    if (std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) return std::nullopt;
    size_t at = sizeof kMagic;
    uint64_t key_size, binary_size;
    if (!read_u64(bytes, at, key_size) || key_size != key.size() || bytes.size() - at < key_size) return std::nullopt;
    if (std::memcmp(bytes.data() + at, key.data(), key.size()) != 0) return std::nullopt;
    at += key_size;
    if (!read_u64(bytes, at, binary_size) || bytes.size() - at != binary_size || binary_size == 0)
        return std::nullopt;
    // A hit counts as a use: eviction goes by modification time.
    std::filesystem::last_write_time(path, std::filesystem::file_time_type::clock::now(), error);
    return std::vector<unsigned char>(bytes.begin() + static_cast<std::ptrdiff_t>(at), bytes.end());
}

void ProgramBinaryCache::evict_least_recently_used() const {
    struct Entry {
        std::filesystem::path path;
        std::filesystem::file_time_type used;
        uint64_t bytes;
    };
    std::vector<Entry> entries;
    uint64_t total = 0;
    std::error_code error;
    for (const auto& e : std::filesystem::directory_iterator(folder_, error)) {
        const std::string name = e.path().filename().string();
        if (name.rfind("program-", 0) != 0 || e.path().extension() != ".bin") continue;  // only our entries
        std::error_code entry_error;
        const uint64_t bytes = e.file_size(entry_error);
        const auto used = e.last_write_time(entry_error);
        if (entry_error) continue;
        entries.push_back({e.path(), used, bytes});
        total += bytes;
    }
    if (total <= max_bytes_) return;
    std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.used < b.used; });
    for (const Entry& e : entries) {
        if (total <= max_bytes_ / 4 * 3) break;
        if (std::filesystem::remove(e.path, error)) total -= e.bytes;
    }
}

void ProgramBinaryCache::store(const std::string& key, const std::vector<unsigned char>& binary) const {
    if (!enabled() || binary.empty()) return;
    std::vector<unsigned char> entry(kMagic, kMagic + sizeof kMagic);
    append_u64(entry, key.size());
    entry.insert(entry.end(), key.begin(), key.end());
    append_u64(entry, binary.size());
    entry.insert(entry.end(), binary.begin(), binary.end());
    append_u64(entry, fnv1a64(entry.data(), entry.size()));
    if (entry.size() > kMaxEntryBytes) return;

    std::error_code error;
    std::filesystem::create_directories(folder_, error);
    const std::filesystem::path path = entry_path(key);
    static thread_local std::mt19937_64 generator{std::random_device{}()};
    std::string name(1, '.');  // piece by piece: GCC 12 warns falsely (-Wrestrict) on "." + string
    name += path.filename().string();
    name += ".tmp-" + std::to_string(::getpid()) + "-" + hex64(generator());
    const std::filesystem::path temporary = folder_ / name;
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0) return;
    size_t written = 0;
    while (written < entry.size()) {
        const ssize_t n = ::write(fd, entry.data() + written, entry.size() - written);
        if (n <= 0) break;
        written += static_cast<size_t>(n);
    }
    const bool whole = written == entry.size();
    const bool complete = ::close(fd) == 0 && whole;
    if (!complete || ::rename(temporary.c_str(), path.c_str()) != 0) {
        ::unlink(temporary.c_str());
        return;
    }
    evict_least_recently_used();
}

}  // namespace clshade
