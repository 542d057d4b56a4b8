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
    d.pixel = compute.upload_padded(g.pixel, CLS_MAX_LANES);
    d.px = compute.upload_padded(g.px, CLS_MAX_LANES);
    d.py = compute.upload_padded(g.py, CLS_MAX_LANES);
    d.pz = compute.upload_padded(g.pz, CLS_MAX_LANES);
    d.nx = compute.upload_padded(g.nx, CLS_MAX_LANES);
    d.ny = compute.upload_padded(g.ny, CLS_MAX_LANES);
    d.nz = compute.upload_padded(g.nz, CLS_MAX_LANES);
    d.gx = compute.upload_padded(g.gx, CLS_MAX_LANES);
    d.gy = compute.upload_padded(g.gy, CLS_MAX_LANES);
    d.gz = compute.upload_padded(g.gz, CLS_MAX_LANES);
    d.material = compute.upload_padded(g.material, CLS_MAX_LANES);
    d.triangle = compute.upload_padded(g.triangle, CLS_MAX_LANES);
    d.b1 = compute.upload_padded(g.b1, CLS_MAX_LANES);
    d.b2 = compute.upload_padded(g.b2, CLS_MAX_LANES);
    d.depth = compute.upload_padded(g.depth, CLS_MAX_LANES);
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
