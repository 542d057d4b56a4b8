// Wall-clock timing for benchmarks: every repeat is kept, the median is what is reported
// (robust to the odd descheduled repeat on a small, shared machine).
#pragma once

#include <chrono>
#include <vector>

namespace clshade {

struct Timing {
    std::vector<double> samples_ms;
    double median_ms = 0;
};

double median(std::vector<double> values);

// Milliseconds `body` takes; `body` must wait for its own work (e.g. queue.finish()).
template <class Body>
double time_once(Body&& body) {
    const auto start = std::chrono::steady_clock::now();
    body();
    const std::chrono::duration<double, std::milli> ms = std::chrono::steady_clock::now() - start;
    return ms.count();
}

// Runs `body` `repeats` times (at least once); `body` must wait for its own work (e.g.
// queue.finish()) so that each sample is the whole of it.
template <class Body>
Timing time_repeats(unsigned repeats, Body&& body) {
    Timing t;
    for (unsigned r = 0; r < (repeats ? repeats : 1u); ++r) t.samples_ms.push_back(time_once(body));
    t.median_ms = median(t.samples_ms);
    return t;
}

}  // namespace clshade
