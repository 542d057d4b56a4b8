// Progress of long work: a bar with the count done and the time left when stdout is a
// terminal, plain lines (about every 10 %) otherwise, so logs stay readable.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace clshade {

class Progress {
public:
    Progress(std::string what, uint64_t total, bool enabled = true);
    // `done` out of total; `time_fraction` in [0, 1] is how much of a time limit is used
    // (the larger of the two fractions drives the estimate of the time left); `detail` is
    // shown after the count (e.g. how many pixels are still live).
    void update(uint64_t done, double time_fraction = 0.0, const std::string& detail = {});
    void finish(const std::string& note = {});

private:
    std::string what_;
    uint64_t total_;
    bool enabled_, terminal_;
    int last_decile_ = -1;
    std::chrono::steady_clock::time_point start_;
};

}  // namespace clshade
