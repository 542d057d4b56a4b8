// Each subcommand registers itself and its options on the app and returns what to run
// when it is chosen. Actions throw InputError / RuntimeError; run_cli maps them to exit
// codes.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace clshade {

struct Command {
    CLI::App* app;
    std::function<void()> run;
};

Command add_render_command(CLI::App& app);
Command add_devices_command(CLI::App& app);
Command add_compare_command(CLI::App& app);
Command add_bench_command(CLI::App& app);
Command add_merge_command(CLI::App& app);

}  // namespace clshade
