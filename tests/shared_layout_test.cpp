// Every OpenCL device lays out the shared structs of kernels/clshade_shared.h exactly as
// the host does (the host side is also checked at compile time in cl/shared_layout.hpp).
#include <cstddef>

#include <gtest/gtest.h>

#include "cl/shared_layout.hpp"
#include "support/devices.hpp"

namespace clshade {
namespace {

struct Expected {
    std::string what;
    cl_uint value;
};

std::vector<Expected> host_layout() {
    std::vector<Expected> layout;
#define CLSHADE_HOST_SIZE(type, fields) layout.push_back({"sizeof " #type, cl_uint(sizeof(type))});
    CLS_SHARED_STRUCTS(CLSHADE_HOST_SIZE)
#undef CLSHADE_HOST_SIZE
#define CLSHADE_HOST_OFFSET(type, field, index) \
    layout.push_back({"offsetof " #type "." #field, cl_uint(offsetof(type, field))});
    CLS_SHARED_FIELDS(CLSHADE_HOST_OFFSET)
#undef CLSHADE_HOST_OFFSET
    return layout;
}

class SharedLayout : public test::OnEachDevice {};

TEST_P(SharedLayout, DeviceMatchesHost) {
    const auto expected = host_layout();
    cl::Buffer out = compute().allocate(expected.size() * sizeof(cl_uint));
    // A sentinel that no size or offset can have, so an entry the probe skipped shows.
    const cl_uint sentinel = 0xDEADBEEFu;
    std::vector<cl_uint> device(expected.size(), sentinel);
    with_cl_errors([&] {
        compute().queue().enqueueWriteBuffer(out, CL_TRUE, 0, device.size() * sizeof(cl_uint), device.data());
        cl::Kernel kernel(compute().program("kernels/layout_probe.cl"), "layout_probe");
        kernel.setArg(0, out);
        compute().launch_1d(kernel, 1);
        compute().queue().enqueueReadBuffer(out, CL_TRUE, 0, device.size() * sizeof(cl_uint), device.data());
    });
    for (size_t i = 0; i < expected.size(); ++i)
        EXPECT_EQ(device[i], expected[i].value) << expected[i].what;
}

INSTANTIATE_TEST_SUITE_P(AllDevices, SharedLayout, testing::ValuesIn(test::test_devices()),
                         test::device_test_name);

}  // namespace
}  // namespace clshade
