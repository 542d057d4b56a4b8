// Where the kernels read a scene's texels from (kernels/texel_source.h): the texel buffer, or
// a 1D image over the same buffer, read texel by texel without a sampler (so through the
// device's texture cache, where it has one). The filtering stays in the kernel either way,
// so both give the same colours to the bit; the choice only moves the reads.
#pragma once

#include <string>
#include <vector>

#include "cl/compute_context.hpp"
#include "passes/lighting_settings.hpp"  // TexelStorage

namespace clshade {

// Why the context's device cannot read `texel_count` float4 texels as a 1D image over a buffer (no image
// support, CL_RGBA/CL_FLOAT not among its formats for CL_MEM_OBJECT_IMAGE1D_BUFFER, more
// texels than CL_DEVICE_IMAGE_MAX_BUFFER_SIZE, OpenCL before 1.2); empty when it can.
std::string image_texels_unsupported(ComputeContext& compute, size_t texel_count);

// The scene's texels on the device: the buffer, and what the kernels bind (the buffer or an
// image over it).
struct DeviceTexels {
    cl::Buffer buffer;
    cl::Memory source;      // bind this (set_buffer_args takes either)
    bool in_image = false;  // the kernels are built with CLS_TEXELS_IN_IMAGE
};

// Uploads `texels` and chooses where the kernels read them from. A scene without textures
// (`textured` false) reads its placeholder texel from the buffer whatever `storage` says:
// its kernels compile the texture code out.
DeviceTexels upload_texels(ComputeContext& compute, const std::vector<cl_float4>& texels, bool textured,
                           TexelStorage storage);

}  // namespace clshade
