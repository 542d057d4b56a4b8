// The stochastic pass (kernels/path_trace.cl): progressive path tracing, accumulated on the
// device in passes, over a work list of live pixels that adaptive sampling can shrink. Its
// reference is reference_path_trace().
#pragma once

#include <memory>
#include <vector>

#include "cl/compute_context.hpp"
#include "image/image.hpp"
#include "passes/device_gbuffer.hpp"
#include "passes/path_buffers.hpp"
#include "passes/path_wavefront.hpp"
#include "scene/scene.hpp"
#include "stochastic/pixel_statistics.hpp"
#include "stochastic/trace_settings.hpp"

namespace clshade {

class PathTracer {
public:
    PathTracer(ComputeContext& compute, const Scene& scene, const TraceScene& trace, const Camera& camera,
               const DeviceGBuffer& gbuffer, const PathTraceSettings& settings);

    // Builds the program now (so callers can time it), or does nothing if built.
    void build();
    // Builds the program and launches its kernel once over no pixel (every work-item returns at
    // once), so that a driver which compiles a kernel's work-groups at its first launch, as
    // PoCL does, does it now, to be timed apart from the samples. Adds nothing.
    void warm_up();
    // Adds `samples` samples to every live pixel (enqueued; call finish() or read to wait).
    void add_samples(uint32_t samples);
    void finish();
    // Samples of the live pixels: the most any pixel has.
    uint32_t samples_done() const { return samples_done_; }
    // Sample indices start here instead of 0 (a part of a frame: --sample-range); only
    // before the first add_samples.
    void start_at_sample(uint32_t first);
    // The next add_samples draws samples first, first + 1, ... instead of going on from the
    // last: one of several devices (passes/multi_device_path) takes whichever chunk of the
    // frame's samples is next. The sums go on accumulating; keeping the chunks disjoint is
    // the caller's part.
    void continue_at_sample(uint32_t first) { next_sample_ = first; }

    // The pixels sampled (image index y * width + x per slot): the whole frame with a pixel
    // filter, the G-buffer's covered pixels without.
    const std::vector<uint32_t>& pixels() const { return statistics_.pixel; }
    // Only these slots (indices into pixels()) get further samples; all do at first.
    void set_live(const std::vector<uint32_t>& slots);
    size_t live_count() const { return live_count_; }
    const std::vector<uint32_t>& live() const { return live_slots_; }
    // Whether the kernels read the texels from an image (PathTraceSettings::texels).
    bool texels_in_image() const { return buffers_.texels.in_image; }

    // The device's running sums with each pixel's sample count (reads them back, once after
    // each add_samples: mean, sample_variance and partial frames share one read).
    const PixelStatistics& statistics();

    // Per-pixel mean radiance (alpha: the filtered coverage, 1 for G-buffer first hits;
    // `background` where nothing was sampled), the variance of one sample (RGB, alpha 0),
    // and each pixel's sample count (in every channel).
    Image mean(const float background[4]);
    Image sample_variance();
    Image sample_counts();

private:
    ComputeContext& compute_;
    const DeviceGBuffer& gbuffer_;
    PathTraceSettings settings_;
    FeatureSet features_;
    bool orthographic_ = false;  // the camera's: built with CLS_ORTHOGRAPHIC
    ClsTraceParams params_{};
    PathBuffers buffers_;
    cl::Kernel kernel_;                          // the megakernel (PathKernel::Megakernel)
    std::unique_ptr<WavefrontPaths> wavefront_;  // the wavefront schedule (PathKernel::Wavefront)
    PixelStatistics statistics_;       // pixel list and counts always current; sums when read
    bool sums_current_ = false;        // statistics_' sums were read after the last add_samples
    std::vector<uint32_t> live_slots_;  // host copy of the work list
    size_t live_count_ = 0;
    uint32_t samples_done_ = 0;
    uint32_t next_sample_ = 0;  // the sample index the next add_samples starts at
};

}  // namespace clshade
