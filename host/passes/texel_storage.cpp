#include "passes/texel_storage.hpp"

#include <cstdio>

#include "common/error.hpp"

namespace clshade {

namespace {

// "OpenCL C 1.2 pocl" -> 1.2 as 102: the version a "<prefix> <major>.<minor> ..." string names.
int version_number(const std::string& text, const std::string& prefix) {
    int major = 0, minor = 0;
    if (text.rfind(prefix, 0) != 0 || std::sscanf(text.c_str() + prefix.size(), "%d.%d", &major, &minor) != 2)
        return 0;
    return 100 * major + minor;
}

}  // namespace

std::string image_texels_unsupported(ComputeContext& compute, size_t texel_count) {
    const cl::Device& device = compute.device();
    const DeviceInfo& info = compute.info();
    if (version_number(info.version, "OpenCL ") < 102 ||
        version_number(info.opencl_c_version, "OpenCL C ") < 102)
        return "1D images over buffers need OpenCL 1.2; the device reports " + info.version + " (" +
               info.opencl_c_version + ")";
    if (!device.getInfo<CL_DEVICE_IMAGE_SUPPORT>()) return "the device reports no image support";
    const size_t most = device.getInfo<CL_DEVICE_IMAGE_MAX_BUFFER_SIZE>();
    if (texel_count > most)
        return "the scene has " + std::to_string(texel_count) +
               " texels and the device's 1D images over buffers hold " + std::to_string(most) +
               " (CL_DEVICE_IMAGE_MAX_BUFFER_SIZE)";
    std::vector<cl::ImageFormat> formats;
    compute.context().getSupportedImageFormats(CL_MEM_READ_ONLY, CL_MEM_OBJECT_IMAGE1D_BUFFER, &formats);
    for (const cl::ImageFormat& f : formats)
        if (f.image_channel_order == CL_RGBA && f.image_channel_data_type == CL_FLOAT) return {};
    return "the device offers no CL_RGBA/CL_FLOAT format for 1D images over buffers";
}

DeviceTexels upload_texels(ComputeContext& compute, const std::vector<cl_float4>& texels, bool textured,
                           TexelStorage storage) {
    DeviceTexels out;
    out.buffer = compute.upload(texels);
    out.source = out.buffer;
    if (!textured || storage == TexelStorage::Buffer) return out;
    // Auto keeps CPUs on the buffer: they have no texture cache, and PoCL's image reads are
    // software (docs/PERFORMANCE.md, "Texels in images").
    if (storage == TexelStorage::Auto && compute.device().getInfo<CL_DEVICE_TYPE>() & CL_DEVICE_TYPE_CPU)
        return out;
    const std::string why_not =
        with_cl_errors([&] { return image_texels_unsupported(compute, texels.size()); });
    if (!why_not.empty()) {
        if (storage == TexelStorage::Image)
            throw InputError("texels in an image were asked for, but " + why_not);
        return out;
    }
    with_cl_errors([&] {
        out.source = cl::Image1DBuffer(compute.context(), CL_MEM_READ_ONLY,
                                       cl::ImageFormat(CL_RGBA, CL_FLOAT), texels.size(), out.buffer);
    });
    out.in_image = true;
    return out;
}

}  // namespace clshade
