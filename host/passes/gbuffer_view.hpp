// The G-buffer visualisation pass (kernels/gbuffer_view.cl): shading normals or depth as
// colour. Its scalar reference is reference_gbuffer_view() (host/reference).
#pragma once

#include "cl/compute_context.hpp"
#include "image/image.hpp"
#include "passes/device_gbuffer.hpp"
#include "raster/gbuffer.hpp"

namespace clshade {

enum class GBufferView { Normal, Depth };

struct DepthRange {
    float near_depth = 0, far_depth = 1;  // far > near always
};

// The range of depths in the G-buffer, widened when it is empty or a single value.
DepthRange depth_range(const GBuffer& gbuffer);

struct ViewSettings {
    GBufferView view = GBufferView::Normal;
    DepthRange depth;
    float background[4] = {0, 0, 0, 0};  // uncovered pixels
};

// Enqueues the pass and returns the device image (width x height float4) it writes; read
// it back with read_back_image().
cl::Buffer enqueue_gbuffer_view(ComputeContext& compute, const DeviceGBuffer& gbuffer,
                                const ViewSettings& settings);

// enqueue_gbuffer_view() and read_back_image() in one call.
Image render_gbuffer_view(ComputeContext& compute, const DeviceGBuffer& gbuffer,
                          const ViewSettings& settings);

}  // namespace clshade
