// Wall-clock timing for benchmarks: every repeat is kept, the median is what is reported
// (robust to the odd descheduled repeat on a small, shared machine).
#pragma once

#include <chrono>
#include <vector>

namespace clshade {

struct Timing {
    std::vector<double> samples_ms;
    // Where measured (add_sample), the processor time the whole process used during each sample,
    // on all its threads: over samples_ms, how many CPUs were busy (docs/PERFORMANCE.md,
    // "CPUs busy per launch, and PoCL's workers pinned").
    std::vector<double> cpu_ms;
    double median_ms = 0;
};

double median(std::vector<double> values);

// Processor time this process has used so far, on all its threads, in milliseconds.
double process_cpu_ms();

// Milliseconds `body` takes; `body` must wait for its own work (e.g. queue.finish()).
template <class Body>
double time_once(Body&& body) {
    const auto start = std::chrono::steady_clock::now();
    body();
    const std::chrono::duration<double, std::milli> ms = std::chrono::steady_clock::now() - start;
    return ms.count();
}

// Appends one sample of `body` to `t`: its wall time and the process's processor time during it.
template <class Body>
void add_sample(Timing& t, Body&& body) {
    const double cpu_before = process_cpu_ms();
    t.samples_ms.push_back(time_once(body));
    t.cpu_ms.push_back(process_cpu_ms() - cpu_before);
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
