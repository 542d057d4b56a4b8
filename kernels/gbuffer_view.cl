/* G-buffer visualisation: shading normals or depth as colour, one work-item per covered
 * pixel. The host reference is host/reference/gbuffer_view_reference.cpp. */
#include "clshade_shared.h"

kernel void gbuffer_view(const ClsViewParams params,
                         global const uint* restrict pixel,
                         global const float* restrict nx,
                         global const float* restrict ny,
                         global const float* restrict nz,
                         global const float* restrict depth,
                         global float4* restrict image)
{
    const uint i = get_global_id(0);
    if (i >= params.count) return;

    float4 colour;
    if (params.mode == CLS_VIEW_NORMAL) {
        colour = (float4)(0.5f * nx[i] + 0.5f, 0.5f * ny[i] + 0.5f, 0.5f * nz[i] + 0.5f, 1.0f);
    } else {
        /* depth_far > depth_near is guaranteed by the host (it widens an empty range). */
        const float t = (depth[i] - params.depth_near) / (params.depth_far - params.depth_near);
        const float grey = 1.0f - clamp(t, 0.0f, 1.0f);
        colour = (float4)(grey, grey, grey, 1.0f);
    }
    image[pixel[i]] = colour;
}
