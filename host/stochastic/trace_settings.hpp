// What the stochastic pass computes, shared by the kernel's pass (passes/path_tracing) and
// the double-precision reference (reference/path_trace_reference), which stay independent
// of each other.
#pragma once

#include <optional>
#include <string>

#include "bvh/bvh.hpp"
#include "bvh/wide_bvh.hpp"
#include "passes/lighting_settings.hpp"
#include "stochastic/emitters.hpp"
#include "stochastic/pixel_filter.hpp"
#include "stochastic/sampler.hpp"

namespace clshade {

// How the kernels schedule the stochastic pass; the same samples either way, bit for bit.
enum class PathKernel {
    Megakernel,  // one path per work-item, the whole bounce loop in one kernel (kernels/path_trace.cl)
    Wavefront,   // the bounce loop as kernels over queues of paths (kernels/path_wavefront.cl)
};
std::string to_string(PathKernel kernel);               // "megakernel", "wavefront"
PathKernel parse_path_kernel(const std::string& name);  // InputError naming the choices otherwise

struct PathTraceSettings {
    LightingModel model = LightingModel::BlinnPhong;  // BRDFs in the physical normalisation
    uint32_t seed = 1;
    // BSDF-sampled path segments: 0 shows emission only, 1 is direct light only (next-event
    // estimation and emitters hit by one BSDF sample), n gives paths of up to n segments.
    uint32_t bounces = 5;
    uint32_t russian_roulette_depth = 3;  // roulette from this bounce on
    glm::vec3 environment{0.0f};          // uniform environment radiance
    AccuracyMode accuracy = AccuracyMode::Exact;
    SamplerKind sampler = SamplerKind::Sobol;
    // Antialiasing: each sample's position in its pixel is drawn through this filter and its
    // first hit found by a camera ray through the BVH; every pixel of the frame is sampled
    // and alpha is the filtered coverage. Without a filter, every sample starts at the
    // G-buffer's pixel-centre first hit (covered pixels only).
    std::optional<PixelFilter> filter;
    // Which hierarchy the kernel walks (the same hits either way; the reference has its own).
    BvhLayout bvh = BvhLayout::Wide;
    PathKernel kernel = PathKernel::Megakernel;
    // Paths per wave of the wavefront schedule; 0: as many as the device holds, up to 2^20
    // (passes/path_wavefront.hpp).
    size_t wave_paths = 0;
    // Where the kernels read the textures from (the same samples either way; the reference
    // reads its own).
    TexelStorage texels = TexelStorage::Auto;
};

// What the path tracer needs of the scene, built once on the host.
struct TraceScene {
    Bvh bvh;
    WideBvh wide;  // collapsed from bvh, over its triangles
    EmitterTable emitters;
};

TraceScene prepare_trace_scene(const Scene& scene);

}  // namespace clshade
