// The device buffers of the stochastic pass, shared by its two schedules: the megakernel
// (passes/path_tracing, kernels/path_trace.cl) and the wavefront (passes/path_wavefront,
// kernels/path_wavefront.cl). Filled by PathTracer.
#pragma once

#include "cl/opencl.hpp"
#include "passes/texel_storage.hpp"

namespace clshade {

struct PathBuffers {
    cl::Buffer pixel, live, filter;  // pixel list, work list (slots of `pixel`), filter inverse CDF
    cl::Buffer materials, lights, emitters, triangle_emitter;
    cl::Buffer nodes, triangles_bvh;  // the BVH the kernels walk (wide or binary)
    cl::Buffer normals, triangles, triangle_material, texcoords, textures;
    DeviceTexels texels;  // in a buffer or an image (PathTraceSettings::texels)
    cl::Buffer positions,
        tangents;  // 3 floats and a float4 per vertex, for normal textures (placeholders without)
    cl::Buffer vertex_colours;  // a float4 per vertex, for vertex_coloured materials (a placeholder without)
    // The per-pixel running sums (compensated): radiance and coverage, squares.
    cl::Buffer sum, sum_compensation, squares, squares_compensation;
};

}  // namespace clshade
