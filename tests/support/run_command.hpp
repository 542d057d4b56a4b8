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

}  // namespace clshade::test
