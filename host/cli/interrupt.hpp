// Ctrl-C during a progressive render: the first SIGINT asks the render to stop after the
// current pass (and still write what it has); a second one ends the program as usual.
#pragma once

#include <atomic>

namespace clshade {

class InterruptGuard {
public:
    InterruptGuard();   // installs the handler
    ~InterruptGuard();  // restores the previous one
    InterruptGuard(const InterruptGuard&) = delete;
    InterruptGuard& operator=(const InterruptGuard&) = delete;

    static const std::atomic<bool>& requested();
};

}  // namespace clshade
