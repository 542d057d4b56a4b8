#include "cl/device.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdlib>

#include "cl/cl_error.hpp"
#include "common/error.hpp"

namespace clshade {

namespace {

std::string lower(std::string_view s) {
    std::string out(s);
    std::transform(out.begin(), out.end(), out.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return out;
}

// The bindings return strings with the terminating NUL included on some platforms.
std::string trimmed(std::string s) {
    while (!s.empty() && (s.back() == '\0' || std::isspace(static_cast<unsigned char>(s.back()))))
        s.pop_back();
    return s;
}

std::string type_name(cl_device_type type) {
    if (type & CL_DEVICE_TYPE_GPU) return "GPU";
    if (type & CL_DEVICE_TYPE_CPU) return "CPU";
    if (type & CL_DEVICE_TYPE_ACCELERATOR) return "accelerator";
    return "other";
}

std::string list_of(const std::vector<cl::Device>& devices) {
    std::string text;
    for (size_t i = 0; i < devices.size(); ++i) {
        auto info = describe(devices[i]);
        text += "\n  " + std::to_string(i) + ": " + info.platform + ": " + info.name;
    }
    return text;
}

}  // namespace

std::vector<cl::Device> all_devices() {
    std::vector<cl::Platform> platforms;
    // clGetPlatformIDs reports CL_PLATFORM_NOT_FOUND_KHR (-1001) when no ICD is installed:
    // that means "no devices", not a failure.
    try {
        cl_int status = cl::Platform::get(&platforms);
        if (status != CL_SUCCESS && status != -1001) throw ClError("clGetPlatformIDs", status);
    } catch (const cl::Error& e) {
        if (e.err() != -1001) throw ClError(e.what(), e.err());
        platforms.clear();
    }
    std::vector<cl::Device> devices;
    for (const auto& platform : platforms) {
        std::vector<cl::Device> found;
        try {
            platform.getDevices(CL_DEVICE_TYPE_ALL, &found);
        } catch (const cl::Error& e) {
            if (e.err() == CL_DEVICE_NOT_FOUND) continue;  // a platform with no devices
            throw ClError(e.what(), e.err());
        }
        devices.insert(devices.end(), found.begin(), found.end());
    }
    return devices;
}

DeviceInfo describe(const cl::Device& device) {
    return with_cl_errors([&] {
        DeviceInfo info;
        info.name = trimmed(device.getInfo<CL_DEVICE_NAME>());
        info.platform = trimmed(cl::Platform(device.getInfo<CL_DEVICE_PLATFORM>()).getInfo<CL_PLATFORM_NAME>());
        info.version = trimmed(device.getInfo<CL_DEVICE_VERSION>());
        info.opencl_c_version = trimmed(device.getInfo<CL_DEVICE_OPENCL_C_VERSION>());
        info.type = type_name(device.getInfo<CL_DEVICE_TYPE>());
        info.compute_units = device.getInfo<CL_DEVICE_MAX_COMPUTE_UNITS>();
        info.max_work_group_size = device.getInfo<CL_DEVICE_MAX_WORK_GROUP_SIZE>();
        info.local_memory = device.getInfo<CL_DEVICE_LOCAL_MEM_SIZE>();
        info.global_memory = device.getInfo<CL_DEVICE_GLOBAL_MEM_SIZE>();
        info.max_allocation = device.getInfo<CL_DEVICE_MAX_MEM_ALLOC_SIZE>();
        info.fp64 = device.getInfo<CL_DEVICE_DOUBLE_FP_CONFIG>() != 0;
        info.denormals = (device.getInfo<CL_DEVICE_SINGLE_FP_CONFIG>() & CL_FP_DENORM) != 0;
        return info;
    });
}

cl::Device choose_device(std::string_view selector) {
    auto devices = all_devices();
    if (devices.empty()) {
        throw RuntimeError(
            "no OpenCL device found: install an OpenCL driver (on Debian: apt-get install "
            "pocl-opencl-icd) or check that /etc/OpenCL/vendors lists one");
    }
    std::string chosen(selector);
    if (chosen.empty()) {
        if (const char* env = std::getenv("CLSHADE_DEVICE")) chosen = env;
    }
    if (chosen.empty()) {
        // The likely fastest: a GPU if there is one, else the device with most compute units
        // (PoCL's pthread driver rather than its one-core basic driver); ties keep the order.
        size_t best = 0;
        auto rank = [](const DeviceInfo& d) { return std::make_pair(d.type == "GPU", d.compute_units); };
        for (size_t i = 1; i < devices.size(); ++i)
            if (rank(describe(devices[i])) > rank(describe(devices[best]))) best = i;
        return devices[best];
    }

    size_t index = 0;
    auto [end, ec] = std::from_chars(chosen.data(), chosen.data() + chosen.size(), index);
    if (ec == std::errc() && end == chosen.data() + chosen.size()) {
        if (index < devices.size()) return devices[index];
        throw InputError("device index " + chosen + " is out of range; devices:" + list_of(devices));
    }
    for (const auto& device : devices) {
        auto info = describe(device);
        if (lower(info.platform + ": " + info.name).find(lower(chosen)) != std::string::npos)
            return device;
    }
    throw InputError("no OpenCL device matches '" + chosen + "'; devices:" + list_of(devices));
}

bool names_several_devices(std::string_view selector) {
    return lower(std::string(selector)) == "all" || selector.find(',') != std::string_view::npos;
}

std::vector<cl::Device> choose_devices(std::string_view selector) {
    if (lower(std::string(selector)) == "all") {
        std::vector<cl::Device> devices = all_devices();
        if (devices.empty()) choose_device("");  // throws the no-device message
        return devices;
    }
    std::vector<cl::Device> chosen;
    size_t begin = 0;
    for (;;) {
        const size_t comma = selector.find(',', begin);
        const std::string_view item = selector.substr(begin, comma == std::string_view::npos ? comma : comma - begin);
        if (item.empty()) throw InputError("--device '" + std::string(selector) + "': an empty device in the list");
        chosen.push_back(choose_device(item));
        if (comma == std::string_view::npos) return chosen;
        begin = comma + 1;
    }
}

}  // namespace clshade
