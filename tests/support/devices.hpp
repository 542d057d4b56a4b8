// Kernel tests run once per OpenCL device present: parameterise a suite with
//   INSTANTIATE_TEST_SUITE_P(AllDevices, Suite, testing::ValuesIn(test_devices()), device_test_name);
// A machine with no device fails DevicesPresent.AtLeastOne (tests/cl_runtime_test.cpp)
// rather than passing vacuously.
#pragma once

#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "cl/compute_context.hpp"
#include "support/print_settings.hpp"

namespace clshade::test {

struct TestDevice {
    size_t index;      // into all_devices()
    std::string name;  // "platform: device"
};

std::vector<TestDevice> test_devices();

// How GoogleTest prints a device parameter in failure messages.
inline void PrintTo(const TestDevice& device, std::ostream* out) { *out << device.index << ": " << device.name; }

// A valid GoogleTest name for the device: "basic_skylake_avx512_..." style.
std::string device_test_name(const testing::TestParamInfo<TestDevice>& info);

// Base fixture: a fresh ComputeContext on the parameter's device.
class OnEachDevice : public testing::TestWithParam<TestDevice> {
protected:
    ComputeContext& compute();

private:
    std::unique_ptr<ComputeContext> compute_;
};

// Ray-query tests run once per device and BVH layout:
//   INSTANTIATE_TEST_SUITE_P(AllDevices, Suite, test::devices_and_layouts(), test::device_layout_test_name);
using DeviceAndLayout = std::tuple<TestDevice, BvhLayout>;

class OnEachDeviceAndLayout : public testing::TestWithParam<DeviceAndLayout> {
protected:
    ComputeContext& compute();
    BvhLayout layout() const { return std::get<1>(GetParam()); }

private:
    std::unique_ptr<ComputeContext> compute_;
};

inline auto devices_and_layouts() {
    return testing::Combine(testing::ValuesIn(test_devices()), testing::Values(BvhLayout::Wide, BvhLayout::Binary));
}
std::string device_layout_test_name(const testing::TestParamInfo<DeviceAndLayout>& info);

}  // namespace clshade::test
