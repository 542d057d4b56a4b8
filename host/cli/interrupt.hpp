// Signals. clshade handles SIGINT, SIGTERM and SIGHUP alike (docs/RELIABILITY.md):
//  - at any time, one of them removes the temporary output files that exist
//    (image/temp_file.hpp) and then ends the process as the signal would;
//  - during a progressive render (an InterruptGuard alive), the first one instead asks the
//    render to stop after the current pass; the outputs are written with what was
//    accumulated, marked as interrupted, and the process exits with 128 + the signal's number;
//    a second one ends the process at once (temporaries removed).
// Every other signal keeps its default action: PoCL's LLVM installs handlers of its own when
// it compiles (they swallow SIGQUIT, SIGUSR1, an external SIGSEGV or SIGABRT and let the
// render go on), so reassert_signal_actions() is called again after kernels are compiled.
#pragma once

#include <atomic>
#include <stdexcept>

namespace clshade {

// Installs the cleanup handlers and default actions; idempotent, cheap (a few sigaction calls).
void reassert_signal_actions();

class InterruptGuard {
public:
    InterruptGuard();   // the first SIGINT/SIGTERM/SIGHUP now asks for a stop
    ~InterruptGuard();  // back to cleanup-and-die
    InterruptGuard(const InterruptGuard&) = delete;
    InterruptGuard& operator=(const InterruptGuard&) = delete;

    static const std::atomic<bool>& requested();
    static int signal_number();  // the signal that asked for the stop, 0 if none
};

// A stop that came before any sample was accumulated (during the devices' builds, or before
// the first pass): an image of no samples would be black, so nothing is written, the outputs'
// earlier contents stay, and the status is still 128 + the signal (cli.cpp).
class StoppedBeforeAnySample : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace clshade
