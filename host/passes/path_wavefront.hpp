// The stochastic pass's wavefront schedule (kernels/path_wavefront.cl, issue 8): the bounce
// loop as kernels over queues of live paths, the path state in structure-of-arrays device
// buffers sized for one wave. A pass of n samples over the live pixels runs, for each chunk
// of at most wavefront_wave_paths() pixels, n waves (one per sample): start, then shade / trace until
// no path is left queued, then finish. The same samples as the megakernel,
// bit for bit (tests/path_wavefront_test.cpp). PathTracer owns it.
#pragma once

#include <cstddef>
#include <cstdint>

#include "cl/compute_context.hpp"
#include "cl/shared_layout.hpp"
#include "passes/device_gbuffer.hpp"
#include "passes/path_buffers.hpp"

namespace clshade {

class WavefrontPaths {
public:
    // `program`: kernels/path_wavefront.cl built with the megakernel's configuration.
    // `shadow_rays`: shadow rays per path vertex (punctual lights, plus one when there are
    // emitters). `wave_paths`: paths per wave, 0 for the default (wavefront_wave_paths).
    WavefrontPaths(ComputeContext& compute, const cl::Program& program, const PathBuffers& buffers,
                   const DeviceGBuffer& gbuffer, bool camera_rays, uint32_t shadow_rays, size_t live_capacity,
                   size_t wave_paths);

    // Launches every kernel once over nothing (see PathTracer::warm_up).
    void warm_up(const ClsTraceParams& params);

    // Adds params.sample_count samples, from params.sample_begin on, to the first
    // params.count slots of the work list (enqueued; reads back only the queue counts).
    void add_samples(const ClsTraceParams& params);

private:
    void run_wave(const ClsTraceParams& params, uint32_t first, uint32_t count, uint32_t sample,
                  bool first_sample, bool last_sample);
    // The device's queue counters (kernels/path_wavefront.cl's `counters`).
    struct Counts {
        cl_uint queued = 0, to_trace = 0;
    };
    Counts read_counts();
    // Launches wavefront_trace over the first `count` paths of `queue`.
    void trace(const cl::Buffer& queue, uint32_t count);

    ComputeContext& compute_;
    bool camera_rays_;  // CLS_CAMERA_RAYS: a wave starts with camera rays to trace
    uint32_t shadow_rays_;
    size_t wave_;
    cl::Kernel start_, shade_, trace_, finish_;
    int shade_next_queue_arg_ = 0;  // wavefront_shade's argument for the queue it fills (alternates)
    // Path state (one entry per path of a wave; the layout is kernels/path_wavefront.cl's).
    cl::Buffer path_P_, path_N_, path_Ng_, path_V_, path_beta_, path_L_, path_Le_, path_ids_;
    cl::Buffer ray_origin_, ray_dir_, ray_hit_, shadow_ray_, shadow_scale_, shadow_value_, pass_sums_;
    cl::Buffer queue_[2], trace_queue_, counters_;
};

// Paths per wave by default: at most 2^20 (a 4K frame's 8.3M pixels in 8 waves), fewer where
// the device's memory or its largest buffer would not hold a wave's state with `shadow_rays`
// shadow rays per path; never more than the live pixels.
size_t wavefront_wave_paths(const DeviceInfo& device, uint32_t shadow_rays, size_t live_pixels);

}  // namespace clshade
