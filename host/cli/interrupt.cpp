#include "cli/interrupt.hpp"

#include <csignal>

#include "image/temp_file.hpp"

namespace clshade {

namespace {

constexpr int handled_signals[] = {SIGINT, SIGTERM, SIGHUP};
// Signals LLVM (loaded by PoCL) takes over that clshade wants to act as usual. SIGFPE and
// SIGUSR2 stay PoCL's: it uses them for integer division faults in kernels and debugging.
constexpr int default_signals[] = {SIGQUIT, SIGUSR1, SIGABRT, SIGSEGV, SIGBUS, SIGILL, SIGTRAP, SIGSYS, SIGXCPU, SIGXFSZ};

std::atomic<bool> stop_requested{false};
std::atomic<int> stop_signal{0};
std::atomic<bool> guard_active{false};

// Removes the temporaries and ends the process by the signal's default action.
extern "C" void clean_up_and_die(int signal) {
    live_temporaries().remove_all_from_signal_handler();
    std::signal(signal, SIG_DFL);
    std::raise(signal);
}

extern "C" void on_signal(int signal) {
    if (!guard_active.load() || stop_requested.load()) clean_up_and_die(signal);
    stop_signal.store(signal);
    stop_requested.store(true);
}

void set_action(int signal, void (*handler)(int)) {
    struct sigaction action {};
    action.sa_handler = handler;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;
    sigaction(signal, &action, nullptr);
}

}  // namespace

void reassert_signal_actions() {
    for (int s : handled_signals) {
        struct sigaction current {};
        sigaction(s, nullptr, &current);
        if (s == SIGHUP && current.sa_handler == SIG_IGN) continue;  // under nohup: keep ignoring it
        set_action(s, on_signal);
    }
    for (int s : default_signals) set_action(s, SIG_DFL);
}

InterruptGuard::InterruptGuard() {
    stop_requested.store(false);
    stop_signal.store(0);
    guard_active.store(true);
    reassert_signal_actions();
}

InterruptGuard::~InterruptGuard() { guard_active.store(false); }

const std::atomic<bool>& InterruptGuard::requested() { return stop_requested; }

int InterruptGuard::signal_number() { return stop_signal.load(); }

}  // namespace clshade
