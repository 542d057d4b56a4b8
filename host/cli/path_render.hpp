// The stochastic pass as `clshade render --method path` runs it: on one device,
// progressively (adaptive sampling, time limit, target error, Ctrl-C), or with its samples
// spread over several devices (--device all or a list); and what makes its parts one frame.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "cl/compute_context.hpp"
#include "cli/job_progress.hpp"
#include "cli/render_options.hpp"
#include "common/stage_timer.hpp"
#include "image/image.hpp"
#include "passes/device_gbuffer.hpp"
#include "raster/gbuffer.hpp"
#include "scene/scene.hpp"
#include "stochastic/partial_frame.hpp"
#include "stochastic/pixel_filter.hpp"
#include "stochastic/trace_settings.hpp"

namespace clshade {

// The pixel filter of --filter and --filter-width (box for --filter none: --aa needs one).
PixelFilter filter_of(const RenderOptions& options);

// The path tracer's settings from the options.
PathTraceSettings path_trace_settings_of(const RenderOptions& options);

// What must be equal for partial frames to belong together (clshade merge checks it).
std::vector<std::pair<std::string, std::string>> frame_settings(const RenderOptions& options,
                                                                const Scene& scene,
                                                                const PathTraceSettings& settings);

// Samples `range` on one device, progressively until done, --time-limit, --target-error, every
// pixel converged or Ctrl-C; fills the variance and sample-count AOVs, adds the
// samples-per-pixel (and interrupted) metadata and, if `partial` is given, the partial frame of
// the samples reached; under mpirun each pass is reported to `job_progress`. Returns the mean
// image.
Image render_path_traced(const RenderOptions& options, const Scene& scene, ComputeContext& compute,
                         const DeviceGBuffer& gbuffer, StageTimer& timer, Image& variance, Image& samples,
                         std::vector<std::pair<std::string, std::string>>& metadata, SampleRange range,
                         PartialFrame* partial, bool show_progress, JobProgress* job_progress = nullptr);

// The same for a fixed number of samples spread over `devices` (passes/multi_device_path).
Image render_path_traced_on_devices(const RenderOptions& options, const Scene& scene, const GBuffer& gbuffer,
                                    const std::vector<cl::Device>& devices, StageTimer& timer,
                                    Image& variance, Image& samples,
                                    std::vector<std::pair<std::string, std::string>>& metadata,
                                    SampleRange range, PartialFrame* partial);

// Variance of one sample and sample counts from a merged frame's sums (as PathTracer does),
// each only where `options` asks for it as an AOV.
void merged_aovs(const PartialFrame& frame, const RenderOptions& options, Image& variance, Image& samples);

}  // namespace clshade
