#include "passes/gbuffer_view.hpp"

#include <algorithm>
#include <cmath>

#include "cl/shared_layout.hpp"

namespace clshade {

DepthRange depth_range(const GBuffer& gbuffer) {
    if (gbuffer.depth.empty()) return {};
    auto [lo, hi] = std::minmax_element(gbuffer.depth.begin(), gbuffer.depth.end());
    DepthRange range{*lo, *hi};
    // A flat range would divide by zero in the kernel; widen it by a relative hair.
    if (!(range.far_depth > range.near_depth))
        range.far_depth = range.near_depth + std::max(1e-6f, std::abs(range.near_depth) * 1e-6f);
    return range;
}

cl::Buffer enqueue_gbuffer_view(ComputeContext& compute, const DeviceGBuffer& gbuffer,
                                const ViewSettings& settings) {
    cl::Buffer image = allocate_image(compute, gbuffer.width, gbuffer.height, settings.background);
    with_cl_errors([&] {
        cl::Kernel kernel(compute.program("kernels/gbuffer_view.cl"), "gbuffer_view");
        ClsViewParams params{};
        params.count = gbuffer.count;
        params.mode = settings.view == GBufferView::Normal ? CLS_VIEW_NORMAL : CLS_VIEW_DEPTH;
        params.depth_near = settings.depth.near_depth;
        params.depth_far = settings.depth.far_depth;
        kernel.setArg(0, params);
        kernel.setArg(1, gbuffer.pixel);
        kernel.setArg(2, gbuffer.nx);
        kernel.setArg(3, gbuffer.ny);
        kernel.setArg(4, gbuffer.nz);
        kernel.setArg(5, gbuffer.depth);
        kernel.setArg(6, image);
        compute.launch_1d(kernel, gbuffer.count);
    });
    return image;
}

Image render_gbuffer_view(ComputeContext& compute, const DeviceGBuffer& gbuffer,
                          const ViewSettings& settings) {
    cl::Buffer image = enqueue_gbuffer_view(compute, gbuffer, settings);
    return read_back_image(compute, image, gbuffer.width, gbuffer.height);
}

}  // namespace clshade
