#include "passes/device_gbuffer.hpp"

#include <string>

#include "cl/cl_error.hpp"
#include "cl/shared_layout.hpp"
#include "common/error.hpp"
#include "image/image.hpp"

namespace clshade {

DeviceGBuffer upload_gbuffer(ComputeContext& compute, const GBuffer& g, unsigned threads) {
    DeviceGBuffer d;
    d.width = g.width;
    d.height = g.height;
    d.count = static_cast<uint32_t>(g.covered());
    d.rays = g.rays;
    cl::Buffer* const device[] = {&d.pixel, &d.px, &d.py,       &d.pz,       &d.nx, &d.ny, &d.nz,   &d.gx,
                                  &d.gy,    &d.gz, &d.material, &d.triangle, &d.b1, &d.b2, &d.depth};
    const auto array = [](const auto& channel) {
        return ComputeContext::HostArray{channel.data(), channel.size(), sizeof(channel[0])};
    };
    const std::vector<ComputeContext::HostArray> host = {
        array(g.pixel),    array(g.px),       array(g.py), array(g.pz), array(g.nx),
        array(g.ny),       array(g.nz),       array(g.gx), array(g.gy), array(g.gz),
        array(g.material), array(g.triangle), array(g.b1), array(g.b2), array(g.depth)};
    std::vector<cl::Buffer> buffers = compute.upload_padded_all(host, CLS_GBUFFER_PADDING, threads);
    for (size_t i = 0; i < buffers.size(); ++i) *device[i] = std::move(buffers[i]);
    return d;
}

namespace {

void fill_image(ComputeContext& compute, const cl::Buffer& image, size_t pixels, const float background[4]) {
    compute.fill(image, cl_float4{{background[0], background[1], background[2], background[3]}}, pixels);
}

bool covers_every_pixel(const DeviceGBuffer& g) {
    return size_t(g.count) == size_t(g.width) * g.height;
}

}  // namespace

cl::Buffer allocate_image(ComputeContext& compute, uint32_t width, uint32_t height, const float background[4],
                          bool every_pixel_covered) {
    const size_t pixels = size_t(width) * height;
    cl::Buffer image = compute.allocate(pixels * sizeof(cl_float4), CL_MEM_READ_WRITE);
    if (!every_pixel_covered) fill_image(compute, image, pixels, background);
    return image;
}

cl::Buffer allocate_pass_image(ComputeContext& compute, const DeviceGBuffer& g, const float background[4]) {
    return allocate_image(compute, g.width, g.height, background, covers_every_pixel(g));
}

void reuse_pass_image(ComputeContext& compute, const cl::Buffer& image, const DeviceGBuffer& g,
                      const float background[4]) {
    const size_t pixels = size_t(g.width) * g.height;
    const size_t bytes = with_cl_errors([&] { return image.getInfo<CL_MEM_SIZE>(); });
    if (bytes < pixels * sizeof(cl_float4))
        throw RuntimeError("an image of " + std::to_string(bytes) + " bytes cannot hold a " +
                           std::to_string(g.width) + "x" + std::to_string(g.height) + " frame");
    if (!covers_every_pixel(g)) fill_image(compute, image, pixels, background);
}

Image read_back_image(ComputeContext& compute, const cl::Buffer& buffer, uint32_t width,
                      uint32_t height) {
    Image image(width, height, Image::Uninitialised{});  // every value is copied from the buffer
    compute.download(buffer, image.rgba.data(), image.rgba.size() * sizeof(float));
    return image;
}

}  // namespace clshade
