#include "cli/cli.hpp"

#include <iostream>
#include <new>
#include <optional>

#include "cli/commands.hpp"
#include "cli/distributed.hpp"
#include "cli/interrupt.hpp"
#include "common/error.hpp"

namespace clshade {

namespace {

constexpr int exit_runtime_failure = 1;
constexpr int exit_bad_input = 2;

}  // namespace

int run_cli(int argc, char** argv) {
    // Several ranks under mpirun share a path-traced frame (cli/distributed.hpp).
    std::optional<Distributed> job;
    try {
        job.emplace(argc, argv);
    } catch (const std::exception& e) {
        std::cerr << "clshade: error: " << e.what() << '\n';
        return exit_runtime_failure;
    }
    set_current_job(&*job);
    CLI::App app{"clshade: OpenCL shading kernels for glTF 2.0 scenes"};
    app.require_subcommand(1);
    const Command commands[] = {add_render_command(app), add_devices_command(app),
                                add_compare_command(app), add_bench_command(app), add_merge_command(app)};

    if (argc > 1 && argv[1][0] != '-') {
        std::string known;
        bool found = false;
        for (const auto& command : commands) {
            found = found || command.app->get_name() == argv[1];
            known += (known.empty() ? "" : ", ") + command.app->get_name();
        }
        if (!found) {
            std::cerr << "clshade: error: unknown command '" << argv[1] << "' (commands: " << known << ")\n";
            return exit_bad_input;
        }
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // --help and friends exit 0; every malformed command line exits 2.
        int status = app.exit(e);
        return status == 0 ? 0 : exit_bad_input;
    }

    try {
        reassert_signal_actions();
        for (const auto& command : commands)
            if (command.app->parsed()) command.run();
        // Stopped early by a signal, outputs written with what was done: say so in the status.
        if (const int signal = InterruptGuard::signal_number()) return 128 + signal;
        return 0;
    } catch (const StoppedBeforeAnySample& e) {
        std::cerr << "clshade: " << e.what() << '\n';
        return 128 + InterruptGuard::signal_number();
    } catch (const InputError& e) {
        std::cerr << "clshade: error: " << e.what() << '\n';
        return exit_bad_input;
    } catch (const std::bad_alloc&) {
        std::cerr << "clshade: error: out of host memory (try a smaller image or scene)\n";
        return exit_runtime_failure;
    } catch (const std::exception& e) {
        std::cerr << "clshade: error: " << e.what() << '\n';
        return exit_runtime_failure;
    }
}

}  // namespace clshade
