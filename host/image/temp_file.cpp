#include "image/temp_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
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

// This host's name as a file-name piece: letters, digits and '-' only, at most 32 of them.
std::string host_tag() {
    char name[256] = {};
    if (::gethostname(name, sizeof name - 1) != 0 || !name[0]) return "host";
    std::string tag;
    for (const char* c = name; *c && tag.size() < 32; ++c)
        tag += (std::isalnum(static_cast<unsigned char>(*c)) || *c == '-') ? *c : '_';
    return tag;
}

// ".<stem>.tmp-": every temporary of the destination starts so.
std::string temporary_prefix(const std::filesystem::path& destination) {
    // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "." + string.
    std::string prefix(1, '.');
    prefix += destination.stem().string();
    prefix += ".tmp-";
    return prefix;
}

// The pid in "<host>-<pid>-<16 hex digits>" if the host is this one, else 0.
long pid_if_ours(const std::string& middle, const std::string& host) {
    if (middle.size() < host.size() + 1 + 1 + 1 + 16 || middle.compare(0, host.size(), host) != 0 ||
        middle[host.size()] != '-')
        return 0;
    const std::string rest = middle.substr(host.size() + 1);
    const size_t dash = rest.find('-');
    if (dash == std::string::npos || dash == 0 || dash > 10 || rest.size() != dash + 1 + 16) return 0;
    long pid = 0;
    for (size_t i = 0; i < dash; ++i) {
        if (!std::isdigit(static_cast<unsigned char>(rest[i]))) return 0;
        pid = pid * 10 + (rest[i] - '0');
    }
    for (size_t i = dash + 1; i < rest.size(); ++i)
        if (!std::isxdigit(static_cast<unsigned char>(rest[i]))) return 0;
    return pid;
}

}  // namespace

std::vector<StaleTemporary> remove_stale_temporaries(const std::filesystem::path& destination) {
    std::vector<StaleTemporary> removed;
    std::filesystem::path folder = destination.parent_path();
    if (folder.empty()) folder = ".";
    const std::string prefix = temporary_prefix(destination), extension = destination.extension().string();
    const std::string host = host_tag();
    std::error_code error;
    std::filesystem::directory_iterator entries(folder, error);
    if (error) return removed;  // an unreadable folder: the caller's own checks say why
    for (const auto& entry : entries) {
        const std::string name = entry.path().filename().string();
        if (name.size() <= prefix.size() + extension.size() || name.compare(0, prefix.size(), prefix) != 0 ||
            name.compare(name.size() - extension.size(), extension.size(), extension) != 0)
            continue;
        const long pid = pid_if_ours(name.substr(prefix.size(), name.size() - prefix.size() - extension.size()), host);
        if (pid <= 0 || pid == long(::getpid())) continue;
        struct stat info {};
        if (::lstat(entry.path().c_str(), &info) != 0 || !S_ISREG(info.st_mode) || info.st_uid != ::geteuid())
            continue;
        // Alive (or not ours to signal: EPERM) means in use; only ESRCH proves it gone.
        if (::kill(pid_t(pid), 0) == 0 || errno != ESRCH) continue;
        if (::unlink(entry.path().c_str()) == 0) removed.push_back({entry.path(), pid});
    }
    return removed;
}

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
    stale_ = remove_stale_temporaries(destination);
    const std::string owner = host_tag() + "-" + std::to_string(::getpid()) + "-";
    for (int attempt = 0; attempt < 16; ++attempt) {
        std::string name = temporary_prefix(destination);
        name += owner;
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

void write_file_atomically(const std::filesystem::path& destination, const std::string& contents) {
    TempFile temp(destination);
    {
        std::ofstream out(temp.path(), std::ios::binary | std::ios::trunc);
        out << contents;
        out.close();
        if (!out) throw RuntimeError("could not write " + destination.string() + " (writing " + temp.path().string() + ")");
    }
    temp.commit();
}

}  // namespace clshade
