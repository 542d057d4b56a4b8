#include "passes/device_gbuffer.hpp"

#include "image/image.hpp"

namespace clshade {

DeviceGBuffer upload_gbuffer(ComputeContext& compute, const GBuffer& g) {
    DeviceGBuffer d;
    d.width = g.width;
    d.height = g.height;
    d.count = static_cast<uint32_t>(g.covered());
    d.rays = g.rays;
    d.pixel = compute.upload(g.pixel);
    d.px = compute.upload(g.px);
    d.py = compute.upload(g.py);
    d.pz = compute.upload(g.pz);
    d.nx = compute.upload(g.nx);
    d.ny = compute.upload(g.ny);
    d.nz = compute.upload(g.nz);
    d.gx = compute.upload(g.gx);
    d.gy = compute.upload(g.gy);
    d.gz = compute.upload(g.gz);
    d.material = compute.upload(g.material);
    d.triangle = compute.upload(g.triangle);
    d.b1 = compute.upload(g.b1);
    d.b2 = compute.upload(g.b2);
    d.depth = compute.upload(g.depth);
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
