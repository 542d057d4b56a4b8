#include "common/progress.hpp"

#include <algorithm>
#include <cstdio>
#include <unistd.h>

namespace clshade {

Progress::Progress(std::string what, uint64_t total, bool enabled)
    : what_(std::move(what)), total_(std::max<uint64_t>(total, 1)), enabled_(enabled),
      terminal_(isatty(fileno(stdout)) != 0), start_(std::chrono::steady_clock::now()) {}

void Progress::update(uint64_t done, double time_fraction, const std::string& detail) {
    if (!enabled_) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double fraction = std::clamp(std::max(double(done) / double(total_), time_fraction), 0.0, 1.0);
    const double left = fraction > 0 ? elapsed * (1 - fraction) / fraction : 0;
    if (terminal_) {
        const int width = 30, filled = int(fraction * width);
        std::printf("\r%s [%s%s] %llu/%llu%s, %.0f s left   ", what_.c_str(), std::string(size_t(filled), '#').c_str(),
                    std::string(size_t(width - filled), '.').c_str(), (unsigned long long)done,
                    (unsigned long long)total_, detail.empty() ? "" : (", " + detail).c_str(), left);
        std::fflush(stdout);
        return;
    }
    const int decile = int(fraction * 10);
    if (decile == last_decile_) return;
    last_decile_ = decile;
    std::printf("%s: %llu/%llu (%d%%)%s, %.1f s elapsed, %.1f s left\n", what_.c_str(), (unsigned long long)done,
                (unsigned long long)total_, decile * 10, detail.empty() ? "" : (", " + detail).c_str(), elapsed, left);
    std::fflush(stdout);
}

void Progress::finish(const std::string& note) {
    if (!enabled_) return;
    if (terminal_) std::printf("\n");
    if (!note.empty()) std::printf("%s\n", note.c_str());
    std::fflush(stdout);
}

}  // namespace clshade
