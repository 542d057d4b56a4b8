// Finding and describing OpenCL devices, and choosing one by index or name.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "cl/opencl.hpp"

namespace clshade {

// What the kernels rely on, as the device reports it.
struct DeviceInfo {
    std::string name;
    std::string platform;
    std::string version;           // CL_DEVICE_VERSION
    std::string opencl_c_version;  // CL_DEVICE_OPENCL_C_VERSION
    std::string type;              // "CPU", "GPU", "accelerator", ...
    uint32_t compute_units = 0;
    size_t max_work_group_size = 0;
    uint64_t local_memory = 0;
    uint64_t global_memory = 0;
    uint64_t max_allocation = 0;
    bool fp64 = false;
    bool denormals = false;        // single precision denormals supported (CL_FP_DENORM)
};

// Every device of every platform, in platform order. Empty when there is no OpenCL
// platform at all (no ICD installed) — callers decide whether that is an error.
std::vector<cl::Device> all_devices();

DeviceInfo describe(const cl::Device& device);

// Chooses a device: `selector` is an index into all_devices() or a case-insensitive
// substring of "platform: name"; an empty selector falls back to $CLSHADE_DEVICE, then to
// the first GPU, else the device with the most compute units. Throws RuntimeError when there is no device at all, InputError when
// the selector matches nothing (the message lists the devices).
cl::Device choose_device(std::string_view selector = {});

// Several devices: "all" (every device, RuntimeError when there is none) or a comma-separated
// list of choose_device selectors ("0,1", "pthread,basic"; InputError for an empty item);
// a single selector gives one device. The same device may be named twice.
std::vector<cl::Device> choose_devices(std::string_view selector);

// Whether `selector` names several devices ("all" or a list).
bool names_several_devices(std::string_view selector);

}  // namespace clshade
