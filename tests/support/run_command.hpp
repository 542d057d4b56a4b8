// Runs the clshade executable as a user would, capturing what it prints.
#pragma once

#include <filesystem>
#include <string>

namespace clshade::test {

struct CommandResult {
    int status = -1;     // exit status
    std::string output;  // stdout and stderr together
};

// Runs `CLSHADE_BINARY arguments` through the shell (arguments are passed as written).
CommandResult run_clshade(const std::string& arguments);

// The same with `environment` ("NAME=value ...") set for that command only.
CommandResult run_clshade_with(const std::string& environment, const std::string& arguments);

// `p` in single quotes, for a shell command line.
std::string quoted(const std::filesystem::path& p);

// Any shell command line, stdout and stderr together.
CommandResult run_shell(const std::string& command);

// Starts `command` (a shell command line) in the background, its output logged in `folder`,
// waits until the log shows `ready` (60 s at most: a render's handlers are installed only
// once it reports progress, and before that a background job ignores SIGINT), sends `signal`
// ("INT", "TERM", ...) and waits for it to end; a watchdog KILLs it 30 s after the signal
// rather than hang. Returns the command's exit status (128 + a signal that ended it) and log.
CommandResult signal_when_ready(const std::filesystem::path& folder, const std::string& command,
                                const std::string& ready, const std::string& signal);

}  // namespace clshade::test
