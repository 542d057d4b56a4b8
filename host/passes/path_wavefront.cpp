#include "passes/path_wavefront.hpp"

#include <algorithm>

#include "common/error.hpp"

namespace clshade {

namespace {

// Bytes of state per path (kernels/path_wavefront.cl): eleven float4 / uint4 arrays (vertex,
// direction to the eye, throughput, radiance, emission seen, ids, ray, hit), the pass's four
// compensated sums, its slots in the two shading queues and the trace queue, and per shadow
// ray its ray and what it carries (a scale and a value, multiplied when it is added).
constexpr size_t kPathStateBytes = 11 * 16 + 4 * 16 + 3 * 4;
constexpr size_t kShadowRayBytes = 3 * 16;
constexpr size_t kMaxWavePaths = size_t(1) << 20;

}  // namespace

size_t wavefront_wave_paths(const DeviceInfo& device, uint32_t shadow_rays, size_t live_pixels) {
    size_t wave = kMaxWavePaths;
    // The largest single buffer: the pass sums (64 B a path) or the shadow rays.
    const size_t largest_per_path = std::max<size_t>(4 * 16, size_t(shadow_rays) * 16);
    if (device.max_allocation) wave = std::min<size_t>(wave, device.max_allocation / largest_per_path);
    // All of it in at most half the device's memory: the scene and the sums need the rest.
    const size_t per_path = kPathStateBytes + size_t(shadow_rays) * kShadowRayBytes;
    if (device.global_memory) wave = std::min<size_t>(wave, device.global_memory / 2 / per_path);
    return std::max<size_t>(1, std::min(wave, std::max<size_t>(live_pixels, 1)));
}

WavefrontPaths::WavefrontPaths(ComputeContext& compute, const cl::Program& program, const PathBuffers& b,
                               const DeviceGBuffer& g, bool camera_rays, uint32_t shadow_rays,
                               size_t live_capacity, size_t wave_paths)
    : compute_(compute), camera_rays_(camera_rays), shadow_rays_(shadow_rays) {
    wave_ = wave_paths ? std::min(wave_paths, std::max<size_t>(live_capacity, 1))
                       : wavefront_wave_paths(compute.info(), shadow_rays, live_capacity);
    const size_t v4 = wave_ * 16;
    for (cl::Buffer* buffer : {&path_P_, &path_N_, &path_Ng_, &path_V_, &path_beta_, &path_L_, &path_Le_,
                               &path_ids_, &ray_origin_, &ray_dir_, &ray_hit_})
        *buffer = compute.allocate(v4);
    pass_sums_ = compute.allocate(4 * v4);
    shadow_ray_ = compute.allocate(std::max<size_t>(shadow_rays, 1) * v4);
    shadow_scale_ = compute.allocate(std::max<size_t>(shadow_rays, 1) * v4);
    shadow_value_ = compute.allocate(std::max<size_t>(shadow_rays, 1) * v4);
    for (cl::Buffer* buffer : {&queue_[0], &queue_[1], &trace_queue_}) *buffer = compute.allocate(wave_ * 4);
    counters_ = compute.allocate(2 * 4);

    with_cl_errors([&] {
        start_ = cl::Kernel(program, "wavefront_start");
        trace_ = cl::Kernel(program, "wavefront_trace");
        shade_ = cl::Kernel(program, "wavefront_shade");
        finish_ = cl::Kernel(program, "wavefront_finish");
    });
    // The arguments that stay: everything after the per-launch scalars (and the queues,
    // which alternate, set per launch).
    // clang-format off
    set_buffer_args(start_, 5, {&b.live, &b.pixel,
                                &g.px, &g.py, &g.pz, &g.nx, &g.ny, &g.nz, &g.gx, &g.gy, &g.gz,
                                &g.material, &g.triangle, &g.b1, &g.b2, &b.filter,
                                &b.materials, &b.triangles, &b.texcoords, &b.textures, &b.texels.source,
                                &b.positions, &b.tangents, &b.vertex_colours,
                                &path_P_, &path_N_, &path_Ng_, &path_V_, &path_beta_, &path_L_, &path_Le_, &path_ids_,
                                &ray_origin_, &ray_dir_, &pass_sums_, &queue_[0], &counters_});
    shade_next_queue_arg_ =
        set_buffer_args(shade_, 5, {&b.live, &b.pixel, &b.materials, &b.lights, &b.emitters, &b.triangle_emitter,
                                    &b.triangles_bvh, &b.normals, &b.triangles, &b.triangle_material,
                                    &b.texcoords, &b.textures, &b.texels.source, &b.positions, &b.tangents,
                                    &b.vertex_colours, &path_P_, &path_N_, &path_Ng_, &path_V_, &path_beta_, &path_L_, &path_Le_,
                                    &path_ids_, &ray_origin_, &ray_dir_, &ray_hit_, &shadow_ray_, &shadow_scale_,
                                    &shadow_value_});
    // The next queue (shade_next_queue_arg_) alternates; the trace queue and counters follow it.
    set_buffer_args(shade_, shade_next_queue_arg_ + 1, {&trace_queue_, &counters_});
    set_buffer_args(trace_, 3, {&b.nodes, &b.triangles_bvh, &b.materials, &b.triangle_material, &b.triangles,
                                &b.texcoords, &b.textures, &b.texels.source, &b.vertex_colours, &path_ids_, &ray_origin_, &ray_dir_,
                                &ray_hit_, &shadow_ray_, &shadow_scale_, &shadow_value_, &path_L_});
    // clang-format on
    set_buffer_args(finish_, 3,
                    {&b.live, &path_L_, &path_Le_, &path_ids_, &pass_sums_, &b.sum, &b.sum_compensation,
                     &b.squares, &b.squares_compensation});
    with_cl_errors([&] {
        trace_.setArg(1, shadow_rays_);
    });
}

void WavefrontPaths::warm_up(const ClsTraceParams& params) {
    // Every kernel once over one work-item with nothing to do (a wave of 0 paths, empty
    // queues): PoCL compiles each kernel's work-group at its first launch.
    with_cl_errors([&] {
        for (cl::Kernel* k : {&start_, &shade_}) k->setArg(0, params);
        start_.setArg(1, 0u), start_.setArg(2, 0u), start_.setArg(3, 0u), start_.setArg(4, 0u);
        trace_.setArg(0, 0u), trace_.setArg(2, queue_[0]);
        shade_.setArg(1, 0u), shade_.setArg(2, 0u), shade_.setArg(3, 0u);
        shade_.setArg(4, queue_[0]), shade_.setArg(shade_next_queue_arg_, queue_[1]);
        finish_.setArg(0, 0u), finish_.setArg(1, 0u), finish_.setArg(2, 0u);
    });
    for (cl::Kernel* k : {&start_, &trace_, &shade_, &finish_}) compute_.launch_1d(*k, 1);
}

WavefrontPaths::Counts WavefrontPaths::read_counts() {
    Counts counts;
    with_cl_errors(
        [&] { compute_.queue().enqueueReadBuffer(counters_, CL_TRUE, 0, sizeof counts, &counts); });
    return counts;
}

void WavefrontPaths::trace(const cl::Buffer& queue, uint32_t count) {
    with_cl_errors([&] {
        trace_.setArg(0, count);
        trace_.setArg(2, queue);
    });
    compute_.launch_1d(trace_, count);
}

void WavefrontPaths::run_wave(const ClsTraceParams& params, uint32_t first, uint32_t count, uint32_t sample,
                              bool first_sample, bool last_sample) {
    cl::CommandQueue& queue = compute_.queue();
    static constexpr Counts zeros{};
    with_cl_errors([&] {
        queue.enqueueWriteBuffer(counters_, CL_FALSE, 0, sizeof zeros, &zeros);
        start_.setArg(0, params);
        start_.setArg(1, first);
        start_.setArg(2, count);
        start_.setArg(3, sample);
        start_.setArg(4, cl_uint(first_sample));
        shade_.setArg(0, params);
        shade_.setArg(1, first);
        shade_.setArg(2, sample);
    });
    compute_.launch_1d(start_, count);
    int current = 0;  // the queue start filled: camera rays to trace, or G-buffer vertices to shade
    uint32_t queued = read_counts().queued;
    if (camera_rays_) trace(queue_[current], queued);
    while (queued > 0) {
        with_cl_errors([&] {
            queue.enqueueWriteBuffer(counters_, CL_FALSE, 0, sizeof zeros, &zeros);
            shade_.setArg(3, queued);
            shade_.setArg(4, queue_[current]);
            shade_.setArg(shade_next_queue_arg_, queue_[1 - current]);
        });
        compute_.launch_1d(shade_, queued);
        const Counts counts = read_counts();
        trace(trace_queue_, counts.to_trace);
        current = 1 - current;
        queued = counts.queued;
    }
    with_cl_errors([&] {
        finish_.setArg(0, first);
        finish_.setArg(1, count);
        finish_.setArg(2, cl_uint(last_sample));
    });
    compute_.launch_1d(finish_, count);
}

void WavefrontPaths::add_samples(const ClsTraceParams& params) {
    for (uint32_t first = 0; first < params.count; first += uint32_t(wave_)) {
        const uint32_t count = std::min<uint32_t>(uint32_t(wave_), params.count - first);
        for (uint32_t k = 0; k < params.sample_count; ++k)
            run_wave(params, first, count, params.sample_begin + k, k == 0, k + 1 == params.sample_count);
    }
}

}  // namespace clshade
