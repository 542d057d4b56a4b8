#include "cl/cl_error.hpp"

namespace clshade {

std::string cl_error_name(cl_int code) {
    switch (code) {
#define CLSHADE_CASE(name) \
    case name:             \
        return #name;
        CLSHADE_CASE(CL_SUCCESS)
        CLSHADE_CASE(CL_DEVICE_NOT_FOUND)
        CLSHADE_CASE(CL_DEVICE_NOT_AVAILABLE)
        CLSHADE_CASE(CL_COMPILER_NOT_AVAILABLE)
        CLSHADE_CASE(CL_MEM_OBJECT_ALLOCATION_FAILURE)
        CLSHADE_CASE(CL_OUT_OF_RESOURCES)
        CLSHADE_CASE(CL_OUT_OF_HOST_MEMORY)
        CLSHADE_CASE(CL_PROFILING_INFO_NOT_AVAILABLE)
        CLSHADE_CASE(CL_MEM_COPY_OVERLAP)
        CLSHADE_CASE(CL_IMAGE_FORMAT_MISMATCH)
        CLSHADE_CASE(CL_IMAGE_FORMAT_NOT_SUPPORTED)
        CLSHADE_CASE(CL_BUILD_PROGRAM_FAILURE)
        CLSHADE_CASE(CL_MAP_FAILURE)
        CLSHADE_CASE(CL_MISALIGNED_SUB_BUFFER_OFFSET)
        CLSHADE_CASE(CL_EXEC_STATUS_ERROR_FOR_EVENTS_IN_WAIT_LIST)
        CLSHADE_CASE(CL_COMPILE_PROGRAM_FAILURE)
        CLSHADE_CASE(CL_LINKER_NOT_AVAILABLE)
        CLSHADE_CASE(CL_LINK_PROGRAM_FAILURE)
        CLSHADE_CASE(CL_DEVICE_PARTITION_FAILED)
        CLSHADE_CASE(CL_KERNEL_ARG_INFO_NOT_AVAILABLE)
        CLSHADE_CASE(CL_INVALID_VALUE)
        CLSHADE_CASE(CL_INVALID_DEVICE_TYPE)
        CLSHADE_CASE(CL_INVALID_PLATFORM)
        CLSHADE_CASE(CL_INVALID_DEVICE)
        CLSHADE_CASE(CL_INVALID_CONTEXT)
        CLSHADE_CASE(CL_INVALID_QUEUE_PROPERTIES)
        CLSHADE_CASE(CL_INVALID_COMMAND_QUEUE)
        CLSHADE_CASE(CL_INVALID_HOST_PTR)
        CLSHADE_CASE(CL_INVALID_MEM_OBJECT)
        CLSHADE_CASE(CL_INVALID_IMAGE_FORMAT_DESCRIPTOR)
        CLSHADE_CASE(CL_INVALID_IMAGE_SIZE)
        CLSHADE_CASE(CL_INVALID_SAMPLER)
        CLSHADE_CASE(CL_INVALID_BINARY)
        CLSHADE_CASE(CL_INVALID_BUILD_OPTIONS)
        CLSHADE_CASE(CL_INVALID_PROGRAM)
        CLSHADE_CASE(CL_INVALID_PROGRAM_EXECUTABLE)
        CLSHADE_CASE(CL_INVALID_KERNEL_NAME)
        CLSHADE_CASE(CL_INVALID_KERNEL_DEFINITION)
        CLSHADE_CASE(CL_INVALID_KERNEL)
        CLSHADE_CASE(CL_INVALID_ARG_INDEX)
        CLSHADE_CASE(CL_INVALID_ARG_VALUE)
        CLSHADE_CASE(CL_INVALID_ARG_SIZE)
        CLSHADE_CASE(CL_INVALID_KERNEL_ARGS)
        CLSHADE_CASE(CL_INVALID_WORK_DIMENSION)
        CLSHADE_CASE(CL_INVALID_WORK_GROUP_SIZE)
        CLSHADE_CASE(CL_INVALID_WORK_ITEM_SIZE)
        CLSHADE_CASE(CL_INVALID_GLOBAL_OFFSET)
        CLSHADE_CASE(CL_INVALID_EVENT_WAIT_LIST)
        CLSHADE_CASE(CL_INVALID_EVENT)
        CLSHADE_CASE(CL_INVALID_OPERATION)
        CLSHADE_CASE(CL_INVALID_GL_OBJECT)
        CLSHADE_CASE(CL_INVALID_BUFFER_SIZE)
        CLSHADE_CASE(CL_INVALID_MIP_LEVEL)
        CLSHADE_CASE(CL_INVALID_GLOBAL_WORK_SIZE)
        CLSHADE_CASE(CL_INVALID_PROPERTY)
        CLSHADE_CASE(CL_INVALID_IMAGE_DESCRIPTOR)
        CLSHADE_CASE(CL_INVALID_COMPILER_OPTIONS)
        CLSHADE_CASE(CL_INVALID_LINKER_OPTIONS)
        CLSHADE_CASE(CL_INVALID_DEVICE_PARTITION_COUNT)
#undef CLSHADE_CASE
        case -1001:
            return "CL_PLATFORM_NOT_FOUND_KHR";
        default:
            return "CL_UNKNOWN_ERROR(" + std::to_string(code) + ")";
    }
}

namespace {

std::string describe(const std::string& call, cl_int code) {
    std::string text = "OpenCL call " + call + " failed with " + cl_error_name(code);
    if (code == CL_MEM_OBJECT_ALLOCATION_FAILURE || code == CL_OUT_OF_HOST_MEMORY ||
        code == CL_OUT_OF_RESOURCES) {
        text += " (the device ran out of memory or resources: try a smaller image)";
    }
    return text;
}

}  // namespace

ClError::ClError(std::string call, cl_int code)
    : RuntimeError(describe(call, code)), call_(std::move(call)), code_(code) {}

KernelBuildError::KernelBuildError(const std::string& source_name, const std::string& device,
                                   const std::string& options, const std::string& log)
    : RuntimeError("OpenCL program " + source_name + " failed to build for " + device +
                   " with options '" + options + "'; build log:\n" + log),
      log_(log) {}

}  // namespace clshade
