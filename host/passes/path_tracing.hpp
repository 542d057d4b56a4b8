// The stochastic pass (kernels/path_trace.cl): progressive path tracing from the G-buffer's
// first hits, accumulated on the device in passes. Its reference is reference_path_trace().
#pragma once

#include <vector>

#include "bvh/bvh.hpp"
#include "cl/compute_context.hpp"
#include "image/image.hpp"
#include "passes/device_gbuffer.hpp"
#include "passes/lighting_settings.hpp"
#include "scene/scene.hpp"
#include "stochastic/emitters.hpp"

namespace clshade {

struct PathTraceSettings {
    LightingModel model = LightingModel::BlinnPhong;  // BRDFs in the physical normalisation
    uint32_t seed = 1;
    // BSDF-sampled path segments: 0 shows emission only, 1 is direct light only (next-event
    // estimation and emitters hit by one BSDF sample), n gives paths of up to n segments.
    uint32_t bounces = 5;
    uint32_t russian_roulette_depth = 3;  // roulette from this bounce on
    glm::vec3 environment{0.0f};          // uniform environment radiance
    AccuracyMode accuracy = AccuracyMode::Exact;
};

// What the path tracer needs of the scene, built once on the host.
struct TraceScene {
    Bvh bvh;
    EmitterTable emitters;
};

TraceScene prepare_trace_scene(const Scene& scene);

class PathTracer {
public:
    PathTracer(ComputeContext& compute, const Scene& scene, const TraceScene& trace, const Camera& camera,
               const DeviceGBuffer& gbuffer, const PathTraceSettings& settings);

    // Builds the program now (so callers can time it), or does nothing if built.
    void build();
    // Adds `samples` samples per pixel (enqueued; call finish() or read to wait).
    void add_samples(uint32_t samples);
    void finish();
    uint32_t samples_done() const { return samples_done_; }

    // Per-pixel mean radiance (alpha 1 where covered, `background` elsewhere) and the
    // variance of one sample (RGB in the image, alpha 0), from the device's running sums.
    Image mean(const float background[4]) const;
    Image sample_variance() const;

private:
    void read_sums(std::vector<cl_float4>& sum, std::vector<cl_float4>& squares) const;
    std::vector<uint32_t> read_pixels() const;

    ComputeContext& compute_;
    const DeviceGBuffer& gbuffer_;
    PathTraceSettings settings_;
    FeatureSet features_;
    ClsTraceParams params_{};
    cl::Buffer materials_, lights_, emitters_, triangle_emitter_, nodes_, triangles_bvh_, normals_, triangles_,
        triangle_material_;
    cl::Buffer sum_, sum_compensation_, squares_, squares_compensation_;
    cl::Kernel kernel_;
    uint32_t samples_done_ = 0;
};

}  // namespace clshade
