#include "cli/interrupt.hpp"

#include <csignal>

namespace clshade {

namespace {

std::atomic<bool> stop_requested{false};
void (*previous_handler)(int) = SIG_DFL;

extern "C" void on_interrupt(int) {
    stop_requested.store(true);
    std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C ends the program
}

}  // namespace

InterruptGuard::InterruptGuard() {
    stop_requested.store(false);
    previous_handler = std::signal(SIGINT, on_interrupt);
}

InterruptGuard::~InterruptGuard() { std::signal(SIGINT, previous_handler); }

const std::atomic<bool>& InterruptGuard::requested() { return stop_requested; }

}  // namespace clshade
