// The `clshade` command line: subcommands render, devices and compare.
#pragma once

namespace clshade {

// Parses and runs a command line. Returns the exit status: 0 success, 1 runtime failure
// (OpenCL, I/O), 2 bad input (arguments, scene). Never throws.
int run_cli(int argc, char** argv);

}  // namespace clshade
