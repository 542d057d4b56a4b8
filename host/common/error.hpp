// Error types shared by every module. Library code never exits: it throws one of
// these, and only the CLI's main() maps them to an exit status.
#pragma once

#include <stdexcept>
#include <string>

namespace clshade {

// Bad user input (malformed scene, bad argument, unreadable file). The CLI exits 2.
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// The environment failed us (no OpenCL device, a failed kernel build, out of device
// memory, a write that could not complete). The CLI exits 1.
class RuntimeError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace clshade
