#include "support/devices.hpp"

#include <cctype>

#include "cl/device.hpp"

namespace clshade::test {

std::vector<TestDevice> test_devices() {
    std::vector<TestDevice> devices;
    try {
        auto found = all_devices();
        for (size_t i = 0; i < found.size(); ++i) {
            DeviceInfo info = describe(found[i]);
            devices.push_back({i, info.platform + ": " + info.name});
        }
    } catch (const std::exception&) {
        // No usable platform: the list stays empty and DevicesPresent.AtLeastOne fails.
    }
    return devices;
}

std::string device_test_name(const testing::TestParamInfo<TestDevice>& info) {
    std::string name = std::to_string(info.param.index) + "_";
    for (char c : info.param.name.substr(info.param.name.find(": ") + 2))
        name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
    return name;
}

std::string device_layout_test_name(const testing::TestParamInfo<DeviceAndLayout>& info) {
    const testing::TestParamInfo<TestDevice> device(std::get<0>(info.param), info.index);
    return device_test_name(device) + "_" + to_string(std::get<1>(info.param));
}

ComputeContext& OnEachDeviceAndLayout::compute() {
    if (!compute_) compute_ = std::make_unique<ComputeContext>(all_devices().at(std::get<0>(GetParam()).index));
    return *compute_;
}

ComputeContext& OnEachDevice::compute() {
    if (!compute_) compute_ = std::make_unique<ComputeContext>(all_devices().at(GetParam().index));
    return *compute_;
}

}  // namespace clshade::test
