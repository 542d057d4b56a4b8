#include "passes/device_gbuffer.hpp"

#include "cl/shared_layout.hpp"
#include "image/image.hpp"

namespace clshade {

DeviceGBuffer upload_gbuffer(ComputeContext& compute, const GBuffer& g) {
    DeviceGBuffer d;
    d.width = g.width;
    d.height = g.height;
    d.count = static_cast<uint32_t>(g.covered());
    d.rays = g.rays;
    d.pixel = compute.upload_padded(g.pixel, CLS_GBUFFER_PADDING);
    d.px = compute.upload_padded(g.px, CLS_GBUFFER_PADDING);
    d.py = compute.upload_padded(g.py, CLS_GBUFFER_PADDING);
    d.pz = compute.upload_padded(g.pz, CLS_GBUFFER_PADDING);
    d.nx = compute.upload_padded(g.nx, CLS_GBUFFER_PADDING);
    d.ny = compute.upload_padded(g.ny, CLS_GBUFFER_PADDING);
    d.nz = compute.upload_padded(g.nz, CLS_GBUFFER_PADDING);
    d.gx = compute.upload_padded(g.gx, CLS_GBUFFER_PADDING);
    d.gy = compute.upload_padded(g.gy, CLS_GBUFFER_PADDING);
    d.gz = compute.upload_padded(g.gz, CLS_GBUFFER_PADDING);
    d.material = compute.upload_padded(g.material, CLS_GBUFFER_PADDING);
    d.triangle = compute.upload_padded(g.triangle, CLS_GBUFFER_PADDING);
    d.b1 = compute.upload_padded(g.b1, CLS_GBUFFER_PADDING);
    d.b2 = compute.upload_padded(g.b2, CLS_GBUFFER_PADDING);
    d.depth = compute.upload_padded(g.depth, CLS_GBUFFER_PADDING);
    return d;
}

cl::Buffer allocate_image(ComputeContext& compute, uint32_t width, uint32_t height,
                          const float background[4], bool every_pixel_covered) {
    const size_t pixels = size_t(width) * height;
    cl::Buffer image = compute.allocate(pixels * sizeof(cl_float4), CL_MEM_READ_WRITE);
    if (every_pixel_covered) return image;
    with_cl_errors([&] {
        cl_float4 fill = {{background[0], background[1], background[2], background[3]}};
        compute.queue().enqueueFillBuffer(image, fill, 0, pixels * sizeof(cl_float4));
    });
    return image;
}

cl::Buffer allocate_pass_image(ComputeContext& compute, const DeviceGBuffer& g, const float background[4]) {
    return allocate_image(compute, g.width, g.height, background,
                          size_t(g.count) == size_t(g.width) * g.height);
}

Image read_back_image(ComputeContext& compute, const cl::Buffer& buffer, uint32_t width,
                      uint32_t height) {
    Image image(width, height);
    with_cl_errors([&] {
        compute.queue().enqueueReadBuffer(buffer, CL_TRUE, 0, image.rgba.size() * sizeof(float),
                                          image.rgba.data());
    });
    return image;
}

}  // namespace clshade
