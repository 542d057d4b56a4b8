// The one place that includes the Khronos C++ bindings. The target/minimum versions and
// exceptions are set for the whole build in CMakeLists.txt (OpenCL 1.2: the lowest
// version clshade supports, so kernels run on any OpenCL 1.2+ device).
#pragma once

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wignored-attributes"
#endif
#include <CL/opencl.hpp>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
