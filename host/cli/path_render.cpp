#include "cli/path_render.hpp"

#include <algorithm>
#include <cfloat>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "cl/program_cache.hpp"
#include "cli/interrupt.hpp"
#include "passes/multi_device_path.hpp"
#include "passes/path_tracing.hpp"
#include "passes/progressive.hpp"

namespace clshade {

namespace {

// "1 sample per pixel", "64 samples per pixel".
std::string per_pixel(uint64_t samples) {
    return std::to_string(samples) + (samples == 1 ? " sample per pixel" : " samples per pixel");
}

std::string signal_name(int signal) {
    switch (signal) {
        case SIGINT:
            return "SIGINT";
        case SIGTERM:
            return "SIGTERM";
        case SIGHUP:
            return "SIGHUP";
        default:
            return "signal " + std::to_string(signal);
    }
}

// A stop before the first sample: nothing to write (cli/interrupt.hpp).
[[noreturn]] void nothing_to_write() {
    throw StoppedBeforeAnySample("interrupted by " + signal_name(InterruptGuard::signal_number()) +
                                 " before the first sample: nothing written, the outputs are as they were");
}

}  // namespace

// The pixel filter of --filter and --filter-width (box for --filter none: --aa needs one).
PixelFilter filter_of(const RenderOptions& o) {
    PixelFilter filter;
    filter.kind = parse_filter(o.filter == "none" ? "box" : o.filter);
    filter.width = o.filter_width > 0 ? o.filter_width : default_filter_width(filter.kind);
    validate_filter(filter);
    return filter;
}

// What must be equal for partial frames to belong together (clshade merge checks it).
std::vector<std::pair<std::string, std::string>> frame_settings(const RenderOptions& o, const Scene& scene,
                                                                const PathTraceSettings& settings) {
    const std::filesystem::path file = scene_path_of(o);
    std::ifstream in(file, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    char hash[17];
    std::snprintf(hash, sizeof hash, "%016llx",
                  static_cast<unsigned long long>(fnv1a64(bytes.data(), bytes.size())));
    auto triple = [](glm::vec3 v) {
        return std::to_string(v.r) + "," + std::to_string(v.g) + "," + std::to_string(v.b);
    };
    std::vector<std::pair<std::string, std::string>> s = {
        {"scene",
         file.filename().string() + " (" + std::to_string(bytes.size()) + " bytes, FNV-1a " + hash + ")"},
        {"size", std::to_string(o.width) + "x" + std::to_string(o.height)},
        {"seed", std::to_string(o.seed)},
        {"model", o.model},
        {"bounces", std::to_string(o.bounces)},
        {"sampler", o.sampler},
        {"filter", settings.filter ? o.filter + " " + std::to_string(settings.filter->width) : "none"},
        {"environment", triple(settings.environment)},
        {"ambient", triple(scene.ambient)},
        {"lights", std::to_string(scene.lights.size())},
        {"camera", o.camera < 0 ? std::string("the file's first") : std::to_string(o.camera)},
        {"fast math", o.fast_math ? "on" : "off"},
    };
    return s;
}

PathTraceSettings path_trace_settings_of(const RenderOptions& options) {
    PathTraceSettings settings;
    settings.model = parse_model(options.model);
    settings.seed = options.seed;
    settings.bounces = options.bounces;
    settings.accuracy = options.fast_math ? AccuracyMode::FastMath : AccuracyMode::Exact;
    if (!options.environment.empty()) settings.environment = colour_of(options.environment);
    settings.sampler = parse_sampler(options.sampler);
    settings.bvh = parse_bvh_layout(options.bvh);
    settings.kernel = parse_path_kernel(options.path_kernel);
    settings.texels = parse_texel_storage(options.texels);
    if (options.filter != "none") settings.filter = filter_of(options);
    return settings;
}

Image render_path_traced(const RenderOptions& options, const Scene& scene, ComputeContext& compute,
                         const DeviceGBuffer& gbuffer, StageTimer& timer, Image& variance, Image& samples,
                         std::vector<std::pair<std::string, std::string>>& metadata, SampleRange range,
                         PartialFrame* partial, bool show_progress, JobProgress* job_progress) {
    const PathTraceSettings settings = path_trace_settings_of(options);
    TraceScene trace = timer.time("bvh", [&] { return prepare_trace_scene(scene); });
    PathTracer tracer = timer.time(
        "upload scene", [&] { return PathTracer(compute, scene, trace, scene.camera, gbuffer, settings); });
    timer.time("build", [&] { tracer.build(); });
    timer.time("first launch", [&] { tracer.warm_up(); });
    ProgressiveOptions progressive;
    tracer.start_at_sample(range.first);
    progressive.samples = range.end - range.first;
    progressive.show_progress = show_progress;
    progressive.time_limit = options.time_limit;
    progressive.target_error = options.target_error;
    progressive.adaptive.noise_threshold = options.noise_threshold;
    progressive.adaptive.noise_floor = options.noise_floor;
    progressive.adaptive.min_samples = options.min_spp;
    // The first pass compiles the work-group function, which loads LLVM and its signal
    // handlers: take the signals back after every pass (cli/interrupt.hpp).
    progressive.after_pass = [job_progress](PathTracer& t, double) {
        reassert_signal_actions();
        if (job_progress) job_progress->update(t.samples_done());
    };
    ProgressiveResult result = timer.time("kernel", [&] {
        InterruptGuard interrupt;
        if (progressive.samples == 0)
            return ProgressiveResult{};  // more ranks than samples: nothing to do here
        return render_progressive(tracer, progressive, InterruptGuard::requested());
    });
    metadata.emplace_back(
        "clshade:samples_per_pixel",
        std::to_string(result.samples) + " of " + std::to_string(progressive.samples) + " asked for");
    // Under mpirun rank 0 merges every rank's samples: one rank's none is not the job's.
    if (result.stopped && result.samples == 0 && !job_progress) nothing_to_write();
    if (result.stopped) {
        const std::string by = signal_name(InterruptGuard::signal_number());
        std::cout << "interrupted by " << by << ": writing the " << per_pixel(result.samples)
                  << " accumulated so far\n";
        metadata.emplace_back("clshade:interrupted", by + " after " + std::to_string(result.samples) +
                                                         " of " + std::to_string(options.spp) +
                                                         " samples per pixel");
    } else if (result.out_of_time)
        std::cout << "time limit reached: writing " << per_pixel(result.samples) << "\n";
    else if (result.reached_target)
        std::cout << "target error reached after " << per_pixel(result.samples) << "\n";
    else if (result.converged)
        std::cout << "every pixel converged after at most " << per_pixel(result.samples) << "\n";
    if (result.estimated_error >= 0)
        std::cout << "estimated relative RMSE " << result.estimated_error << ", " << result.live_pixels
                  << " of " << tracer.pixels().size() << " pixels still live\n";
    const float background[4] = {0, 0, 0, 0};
    return timer.time("readback", [&] {
        // Only the AOVs asked for: each is a frame-sized image of its own.
        if (options.asks_for_aov("variance")) variance = tracer.sample_variance();
        if (options.asks_for_aov("samples")) samples = tracer.sample_counts();
        if (partial) {
            // An interrupted part holds the samples it reached: its range says so.
            const SampleRange done{range.first, range.first + result.samples};
            *partial = partial_frame_of(tracer.statistics(), done, frame_settings(options, scene, settings));
        }
        return tracer.mean(background);
    });
}

Image render_path_traced_on_devices(const RenderOptions& options, const Scene& scene, const GBuffer& gbuffer,
                                    const std::vector<cl::Device>& devices, StageTimer& timer,
                                    Image& variance, Image& samples,
                                    std::vector<std::pair<std::string, std::string>>& metadata,
                                    SampleRange range, PartialFrame* partial) {
    const PathTraceSettings settings = path_trace_settings_of(options);
    TraceScene trace = timer.time("bvh", [&] { return prepare_trace_scene(scene); });
    MultiDeviceOptions multi;
    multi.range = range;
    multi.settings = frame_settings(options, scene, settings);
    multi.progress = &std::cerr;
    multi.time_limit = options.time_limit;
    MultiDeviceFrame result = timer.time("kernel", [&] {
        InterruptGuard interrupt;
        return render_on_devices(devices, scene, trace, gbuffer, settings, multi,
                                 InterruptGuard::requested());
    });
    reassert_signal_actions();  // the devices' first launches loaded LLVM and its handlers
    uint32_t reached = 0;
    for (const DeviceShare& share : result.shares) {
        reached += share.samples;
        char seconds[32];
        std::snprintf(seconds, sizeof seconds, "%.2f s", share.seconds);
        std::cout << "device " << share.device << ": " << per_pixel(share.samples) << " in " << seconds
                  << " (" << share.chunks.size() << (share.chunks.size() == 1 ? " chunk)\n" : " chunks)\n");
    }
    if (result.stopped && reached == 0) nothing_to_write();
    metadata.emplace_back("clshade:samples_per_pixel",
                          std::to_string(reached) + " of " + std::to_string(range.end - range.first) +
                              " asked for, on " + std::to_string(devices.size()) + " devices");
    if (result.stopped) {
        const std::string by = signal_name(InterruptGuard::signal_number());
        std::cout << "interrupted by " << by
                  << ": writing the samples the devices finished: " << to_string(result.frame.ranges) << "\n";
        metadata.emplace_back("clshade:interrupted", by + " after " + std::to_string(reached) + " of " +
                                                         std::to_string(options.spp) + " samples per pixel");
    } else if (result.out_of_time) {
        std::cout << "time limit reached: writing the samples the devices finished: "
                  << to_string(result.frame.ranges) << "\n";
    }
    merged_aovs(result.frame, options, variance, samples);
    if (partial) *partial = result.frame;
    const float background[4] = {0, 0, 0, 0};
    return result.frame.mean(background);
}

// Variance of one sample and sample counts from a merged frame's sums (as PathTracer does).
void merged_aovs(const PartialFrame& frame, const RenderOptions& options, Image& variance, Image& samples) {
    const bool want_variance = options.asks_for_aov("variance"),
               want_samples = options.asks_for_aov("samples");
    if (!want_variance && !want_samples) return;
    // Only the images asked for: each is frame-sized.
    if (want_variance) variance = Image(frame.width, frame.height);
    if (want_samples) samples = Image(frame.width, frame.height);
    for (size_t p = 0; p < frame.samples.size(); ++p) {
        const double n = frame.samples[p];
        if (want_samples)
            for (size_t c = 0; c < 4; ++c) samples.rgba[p * 4 + c] = float(n);
        if (!want_variance || n < 2) continue;
        for (size_t c = 0; c < 3; ++c) {
            const double mean = frame.sum[p][c] / n;
            const double v = std::max(0.0, (frame.squares[p][c] / n - mean * mean) * n / (n - 1));
            variance.rgba[p * 4 + c] = float(std::min(v, double(FLT_MAX)));
        }
    }
}

}  // namespace clshade
