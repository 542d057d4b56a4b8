#include <iostream>

#include "cl/device.hpp"
#include "cli/commands.hpp"
#include "common/error.hpp"

namespace clshade {

namespace {

std::string mib(uint64_t bytes) { return std::to_string(bytes >> 20) + " MiB"; }

}  // namespace

Command add_devices_command(CLI::App& app) {
    CLI::App* command = app.add_subcommand("devices", "List OpenCL devices and what the kernels rely on");
    return {command, [] {
        auto devices = all_devices();
        if (devices.empty())
            throw RuntimeError("no OpenCL device found (on Debian: apt-get install pocl-opencl-icd)");
        for (size_t i = 0; i < devices.size(); ++i) {
            DeviceInfo d = describe(devices[i]);
            std::cout << i << ": " << d.platform << ": " << d.name << " (" << d.type << ")\n"
                      << "   " << d.version << ", " << d.opencl_c_version << "\n"
                      << "   compute units " << d.compute_units << ", max work-group size "
                      << d.max_work_group_size << "\n"
                      << "   local memory " << (d.local_memory >> 10) << " KiB, global memory "
                      << mib(d.global_memory) << ", max allocation " << mib(d.max_allocation) << "\n"
                      << "   fp64 " << (d.fp64 ? "yes" : "no") << ", fp32 denormals "
                      << (d.denormals ? "yes" : "no") << "\n";
        }
    }};
}

}  // namespace clshade
