#include "support/run_command.hpp"

#include <fstream>

#include <array>
#include <cstdio>
#include <sys/wait.h>

namespace clshade::test {

std::string quoted(const std::filesystem::path& p) {
    // Appended piece by piece: GCC 12 warns falsely (-Wrestrict, PR 105329) on "'" + string.
    std::string text = "'";
    text += p.string();
    text += '\'';
    return text;
}

CommandResult run_clshade(const std::string& arguments) { return run_clshade_with("", arguments); }

CommandResult run_clshade_with(const std::string& environment, const std::string& arguments) {
    std::string command = environment.empty() ? std::string() : "env " + environment + " ";
    command += "'";
    command += CLSHADE_BINARY;
    command += "' " + arguments;
    return run_shell(command);
}

CommandResult run_shell(const std::string& shell_command) {
    CommandResult result;
    const std::string command = shell_command + " 2>&1";
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) return result;
    std::array<char, 4096> buffer;
    size_t n;
    while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) result.output.append(buffer.data(), n);
    int status = pclose(pipe);
    result.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return result;
}

CommandResult signal_when_ready(const std::filesystem::path& folder, const std::string& command,
                                const std::string& ready, const std::string& signal) {
    const std::filesystem::path log = folder / "signalled.log", script = folder / "signal.sh";
    std::ofstream(script) << command << " > " << quoted(log) << " 2>&1 &\n"
                          << "pid=$!\n"
                          << "i=0\n"
                          << "while ! grep -q '" << ready << "' " << quoted(log)
                          << " && [ $i -lt 300 ]; do sleep 0.2; i=$((i+1)); done\n"
                          << "kill -" << signal << " $pid\n"
                          << "(sleep 30 & s=$!; trap 'kill $s; exit 0' TERM; wait $s; kill -KILL $pid) >/dev/null 2>&1 &\n"
                          << "watchdog=$!\n"
                          << "wait $pid\n"
                          << "status=$?\n"
                          << "kill $watchdog 2>/dev/null\n"
                          << "cat " << quoted(log) << "\n"
                          << "exit $status\n";
    CommandResult result = run_shell("sh " + quoted(script));
    std::filesystem::remove(script);
    std::filesystem::remove(log);
    return result;
}

}  // namespace clshade::test
