// Progressive rendering: passes of k samples per pixel until the target is reached, the
// time limit passes, or a stop is requested (Ctrl-C); the pass size grows while passes are
// short, so the device stays busy and a stop is honoured within a fraction of a second.
#pragma once

#include <atomic>
#include <cstdint>

#include "passes/path_tracing.hpp"

namespace clshade {

struct ProgressiveOptions {
    uint32_t samples = 64;
    double time_limit = 0;  // seconds; 0: none
    bool show_progress = true;
};

struct ProgressiveResult {
    uint32_t samples = 0;
    bool stopped = false;        // by a stop request
    bool out_of_time = false;    // by the time limit
    double seconds = 0;
};

ProgressiveResult render_progressive(PathTracer& tracer, const ProgressiveOptions& options,
                                     const std::atomic<bool>& stop_requested);

}  // namespace clshade
