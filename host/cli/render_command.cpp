#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <future>
#include <iostream>
#include <optional>
#include <span>

#include "bench/frame_error.hpp"
#include "bvh/bvh.hpp"
#include "cl/compute_context.hpp"
#include "cli/commands.hpp"
#include "cli/default_scene.hpp"
#include "cli/distributed.hpp"
#include "cli/interrupt.hpp"
#include "cli/job_progress.hpp"
#include "cli/number_checks.hpp"
#include "cli/path_render.hpp"
#include "cli/render_options.hpp"
#include "common/error.hpp"
#include "common/stage_timer.hpp"
#include "image/image.hpp"
#include "passes/antialiased_direct.hpp"
#include "passes/aov_channels.hpp"
#include "passes/device_gbuffer.hpp"
#include "passes/direct_lighting.hpp"
#include "passes/gbuffer_view.hpp"
#include "passes/progressive.hpp"
#include "raster/gbuffer.hpp"
#include "reference/direct_lighting_reference.hpp"
#include "scene/default_light.hpp"
#include "scene/scene.hpp"
#include "stochastic/partial_frame.hpp"

namespace clshade {

namespace {

// Device memory per pixel: the float4 image plus the G-buffer's 15 four-byte channels; the
// path tracer adds four float4 sums and its pixel and work lists.
constexpr uint64_t device_bytes_per_pixel = 16 + 15 * 4;
constexpr uint64_t path_bytes_per_pixel = 4 * 16 + 2 * 4;

std::string lower_extension(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

LightingSettings lighting_settings_of(const RenderOptions& options) {
    LightingSettings lighting;
    lighting.model = parse_model(options.model);
    lighting.shading = parse_shading(options.shading);
    lighting.normalization = parse_normalization(options.normalization);
    lighting.power = parse_power(options.power);
    lighting.accuracy = options.fast_math ? AccuracyMode::FastMath : AccuracyMode::Exact;
    lighting.shadows = options.shadows;
    lighting.texels = parse_texel_storage(options.texels);
    lighting.falloff = options.falloff == "none" ? Falloff::None : Falloff::InverseSquare;
    return lighting;
}

// The outputs' formats and folders, checked before any work (OutputFiles then creates each
// temporary file, so a directory or an unwritable place fails at once too, exit 2).
void check_outputs(const std::vector<std::string>& outputs) {
    for (const auto& output : outputs) {
        std::filesystem::path path(output);
        std::string ext = lower_extension(path);
        if (ext != ".png" && ext != ".exr")
            throw InputError("output " + output + ": unsupported format '" + ext + "' (use .png or .exr)");
        auto folder = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
        if (!std::filesystem::is_directory(folder))
            throw InputError("output " + output + ": folder " + folder.string() + " does not exist");
    }
}

// Says which stale temporaries (left by a killed run) reserving the outputs removed.
void report_stale_temporaries(const OutputFiles& files) {
    for (const StaleTemporary& t : files.stale())
        std::cerr << "clshade: removed " << t.path.string() << ", a temporary left by process " << t.pid
                  << ", which no longer runs\n";
}

std::string describe_pass(const RenderOptions& o) {
    if (o.view != "lit") return o.view + " view";
    if (o.method == "path") {
        std::string d = "path tracing, " + o.model + ", up to " + std::to_string(o.spp) + " spp, " +
                        std::to_string(o.bounces) + " bounces, " + o.sampler + " sampler, seed " + std::to_string(o.seed);
        d += o.filter == "none" ? ", pixel centres" : ", " + o.filter + " filter";
        if (o.noise_threshold > 0) d += ", adaptive (noise threshold " + std::to_string(o.noise_threshold) + ")";
        if (o.target_error > 0) d += ", target error " + std::to_string(o.target_error);
        return d;
    }
    return o.model + ", " + o.shading + " shading, " + o.normalization + (o.shadows ? ", shadows" : "") +
           (o.falloff == "none" ? ", no light falloff" : "") +
           (o.fast_math ? ", fast math" : "") +
           (o.aa > 1 ? ", " + std::to_string(o.aa) + " sub-pixel positions, " + o.filter + " filter" : "");
}

// Error of the kernel's frame against the double-precision reference, over the covered pixels,
// in the benchmark's figures (bench/frame_error.hpp): the relative error only where the
// reference is at least relative_floor of the frame's brightest channel, since over a
// near-black pixel it measures the pixel, not the kernel (textured scenes have many).
void print_reference_error(const Image& kernel, const Image& reference, std::span<const uint32_t> covered) {
    const FrameError e = frame_error(kernel, reference, covered);
    std::cout << "error against the double-precision reference: max relative " << e.max_relative
              << " (channels at least " << relative_floor << " of the brightest), RMSE " << e.rmse
              << ", worst pixel (" << e.worst_pixel % reference.width << ", "
              << e.worst_pixel / reference.width << ") off by " << e.max_absolute << '\n';
}

// The direct-lighting pass, or a G-buffer view.
Image render_direct_or_view(const RenderOptions& options, const Scene& scene, const GBuffer& gbuffer,
                            ComputeContext& compute, const DeviceGBuffer& device_gbuffer,
                            const LightingSettings& lighting, const Bvh* occluders, StageTimer& timer) {
    const bool lit = options.view == "lit";
    if (lit && options.aa > 1)
        return timer.time("kernel", [&] {
            return render_direct_antialiased(compute, scene, scene.camera, options.width, options.height, lighting,
                                             occluders, options.aa, filter_of(options), options.threads);
        });
    DeviceScene device_scene;
    if (lit)
        device_scene = timer.time("upload scene", [&] {
            return upload_scene(compute, scene, scene.camera, occluders, lighting.texels);
        });
    timer.time("build", [&] {
        if (lit) build_direct_lighting(compute, device_scene, lighting);
        else compute.program("kernels/gbuffer_view.cl");
    });
    if (lit && lighting.shading == Shading::Fragment && device_gbuffer.count > 0)
        timer.time("first launch", [&] { warm_up_direct_lighting(compute, device_scene, device_gbuffer, lighting); });
    cl::Buffer device_image = timer.time("kernel", [&] {
        cl::Buffer result;
        if (lit) {
            result = enqueue_direct_lighting(compute, device_scene, device_gbuffer, lighting);
        } else {
            ViewSettings settings;
            settings.view = options.view == "depth" ? GBufferView::Depth : GBufferView::Normal;
            settings.depth = depth_range(gbuffer);
            result = enqueue_gbuffer_view(compute, device_gbuffer, settings);
        }
        with_cl_errors([&] { compute.queue().finish(); });
        return result;
    });
    return timer.time("readback", [&] { return read_back_image(compute, device_image, options.width, options.height); });
}

// The EXR channels --aov asks for: G-buffer channels, then the path tracer's variance and
// sample counts.
std::vector<NamedChannel> extra_channels(const GBuffer& gbuffer, const RenderOptions& options,
                                         const Image& variance, const Image& samples) {
    std::vector<std::string> gbuffer_aovs;
    for (const auto& aov : options.aovs)
        if (aov != "variance" && aov != "samples") gbuffer_aovs.push_back(aov);
    std::vector<NamedChannel> channels = aov_channels(gbuffer, gbuffer_aovs);
    auto add = [&](const char* name, const Image& image, int c) {
        NamedChannel channel{name, std::vector<float>(image.rgba.size() / 4)};
        for (size_t p = 0; p < channel.values.size(); ++p) channel.values[p] = image.rgba[p * 4 + size_t(c)];
        channels.push_back(std::move(channel));
    };
    // The variance of one sample; that of the pixel's mean is this over the sample count.
    if (options.asks_for_aov("variance")) {
        const char* names[3] = {"variance.R", "variance.G", "variance.B"};
        for (int c = 0; c < 3; ++c) add(names[c], variance, c);
    }
    if (options.asks_for_aov("samples")) add("samples", samples, 0);
    return channels;
}

std::string scene_name(const RenderOptions& options) {
    return options.scene.empty() ? std::string("the default scene") : options.scene;
}

// The file's camera --camera N names; InputError listing the cameras otherwise.
Camera chosen_camera(const Scene& scene, const RenderOptions& options) {
    if (size_t(options.camera) < scene.cameras.size()) return scene.cameras[size_t(options.camera)].camera;
    std::string list;
    for (size_t i = 0; i < scene.cameras.size(); ++i)
        list += "\n  " + std::to_string(i) + ": " + scene.cameras[i].name +
                (scene.cameras[i].camera.orthographic ? ", orthographic" : ", perspective");
    throw InputError("--camera " + std::to_string(options.camera) + ": " + scene_name(options) + " has " +
                     std::to_string(scene.cameras.size()) + " camera" +
                     (scene.cameras.size() == 1 ? "" : "s") + (list.empty() ? "" : ":" + list));
}

bool has_ambient(const Scene& scene) { return scene.ambient.r > 0 || scene.ambient.g > 0 || scene.ambient.b > 0; }

// Where ranks other than rank 0 say what rank 0 already says.
std::ostream& null_stream() {
    static std::ostream none(nullptr);
    return none;
}

// A scene with nothing that gives light would render black: light it as --default-light
// says and say so on stderr (the path tracer's --environment counts as light).
void light_if_unlit(Scene& scene, RenderOptions& options, bool say_so) {
    const bool path = options.view == "lit" && options.method == "path";
    const bool environment = path && !options.environment.empty() &&
                             *std::max_element(options.environment.begin(), options.environment.end()) > 0;
    if (say_so && options.view == "lit" && !path && lit_only_by_emission(scene))
        std::cerr << "clshade: warning: " << scene_name(options)
                  << ": its only light is emissive materials, which in the direct pass light nothing but "
                     "themselves (--method path lights the scene with them; --ambient adds ambient light)\n";
    // The path tracer has no ambient term: ambient light alone leaves its image black.
    if (options.view != "lit" || has_light_sources(scene, !path) || environment || !needs_light(scene))
        return;
    const DefaultLight light = parse_default_light(options.default_light);
    const std::string name = scene_name(options);
    std::ostream& out = say_so ? std::cerr : null_stream();
    out << "clshade: warning: " << name << " has no lights, no emissive materials and no ambient light; ";
    switch (light) {
    case DefaultLight::None:
        out << "rendering it unlit, as --default-light none asks\n";
        return;
    case DefaultLight::Headlight:
        out << "adding a headlight (white, intensity 1, along the view; --default-light none|headlight|environment)\n";
        scene.lights.push_back(headlight(scene.camera));
        return;
    case DefaultLight::Environment:
        out << "lighting it by a uniform environment of 1 (" << (path ? "--environment 1" : "ambient 1")
                  << "; --default-light none|headlight|environment)\n";
        if (path) options.environment = {1.0f};
        else scene.ambient = glm::vec3(1.0f);
        return;
    }
}

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// What every output says about how it was made (EXR header attributes, PNG text chunks;
// `oiiotool --info -v` shows them).
void add_render_metadata(std::vector<std::pair<std::string, std::string>>& metadata, const RenderOptions& o,
                         const std::string& device, double seconds) {
    const bool path = o.view == "lit" && o.method == "path";
    auto add = [&](const std::string& name, const std::string& value) { metadata.emplace_back("clshade:" + name, value); };
    add("version", CLSHADE_VERSION);
    add("scene", o.scene.empty() ? default_scene_path().string() : o.scene);
    add("pass", describe_pass(o));
    if (o.view == "lit") {
        add("model", o.model);
        add("normalization", path ? "physical" : o.normalization);
        if (!path) add("shading", o.shading);
    }
    if (path) {
        add("seed", std::to_string(o.seed));
        add("bounces", std::to_string(o.bounces));
        add("sampler", o.sampler);
        add("filter", o.filter);
        add("path_kernel", o.path_kernel);
    }
    add("device", device);
    add("render_seconds", std::to_string(seconds));
    const bool interrupted = std::any_of(metadata.begin(), metadata.end(),
                                         [](const auto& entry) { return entry.first == "clshade:interrupted"; });
    if (!interrupted) add("interrupted", "no");
}

void run_render(const RenderOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    const Distributed single_process;
    const Distributed& job = current_job() ? *current_job() : single_process;
    const bool path = options.view == "lit" && options.method == "path";
    const bool distributed = job.several() && path;
    if (job.several() && !path && job.rank() != 0) return;  // only path tracing is shared; rank 0 does the rest
    if (distributed && (options.noise_threshold > 0 || options.target_error > 0))
        throw InputError("under mpirun every rank renders its share of the samples: leave out "
                         "--noise-threshold and --target-error (--time-limit applies to each rank)");
    const bool leader = job.rank() == 0;
    const bool several_devices = names_several_devices(options.device);
    if (several_devices && !path)
        throw InputError("--device " + options.device + ": several devices share the path tracer's samples "
                         "(--method path); the direct pass and the G-buffer views run on one device");
    if (several_devices && job.several())
        throw InputError("--device " + options.device + " under mpirun: give each rank one device");
    if (several_devices && (options.noise_threshold > 0 || options.target_error > 0))
        throw InputError("--device " + options.device + " spreads the samples over the devices in chunks: "
                         "leave out --noise-threshold and --target-error (--time-limit works)");

    std::optional<OutputFiles> outputs;
    StageTimer timer;
    Scene scene;
    RenderOptions lit_options = options;
    std::optional<ComputeContext> compute;  // one device's (several devices: none here)
    std::string device_names;               // the device, or the devices joined by " + "
    GBuffer gbuffer;
    Image image, variance, samples;
    WriteOptions write_options;
    PartialFrame partial;
    const bool part = path && !options.sample_range.empty();
    // The samples this process renders: all, --sample-range, or this rank's share of either.
    SampleRange range = part ? parse_sample_range(options.sample_range) : SampleRange{0, options.spp};
    // Under mpirun rank 0 shows the job's progress, every rank's passes together.
    std::optional<JobProgress> job_progress;
    if (distributed) job_progress.emplace(job, range.end - range.first, std::cerr);
    if (distributed) {
        const SampleRange share = job.share(range.end - range.first);
        range = {range.first + share.first, range.first + share.end};
    }
    std::exception_ptr failure;
    try {
        if (leader) {
            check_outputs(options.outputs);
            outputs.emplace(std::vector<std::filesystem::path>(options.outputs.begin(), options.outputs.end()));
            report_stale_temporaries(*outputs);
        }
        // Finding the devices needs only the options, so the scene loads beside it, as one stage:
        // it loads the OpenCL driver (PoCL: about 30 ms here, most of it its LLVM libraries), as
        // long as loading a scene of some hundred thousand triangles. The device memory check is
        // in it, so a frame too large for the device still fails before the rasterizer allocates
        // its G-buffer. The driver loads on this thread, as before: LLVM gives the thread that
        // loads it a signal stack of its own, which AddressSanitizer cannot free when a helper
        // thread exits.
        std::vector<cl::Device> devices;
        const auto find_devices = [&] {
            devices = several_devices ? choose_devices(options.device)
                                      : std::vector<cl::Device>{choose_device(options.device)};
            const uint64_t needed = uint64_t(options.width) * options.height *
                                    (device_bytes_per_pixel + (path ? path_bytes_per_pixel : 0));
            for (const cl::Device& device : devices) {
                const DeviceInfo info = describe(device);
                if (needed > info.global_memory)
                    throw InputError(std::to_string(options.width) + "x" + std::to_string(options.height) +
                                     " needs " + std::to_string(needed >> 20) + " MiB of device memory but " +
                                     info.name + " has " + std::to_string(info.global_memory >> 20) + " MiB");
                device_names += (device_names.empty() ? "" : " + ") + info.name;
            }
            if (!several_devices)
                compute.emplace(devices.front());  // (several: each gets its own, on its thread)
        };
        timer.time("load + device", [&] {
            std::future<Scene> loading = std::async(std::launch::async, [&] {
                return load_scene(
                    options.scene.empty() ? default_scene_path() : std::filesystem::path(options.scene),
                    LoadOptions{options.variant});
            });
            try {
                find_devices();
            } catch (...) {
                scene = loading.get();  // a scene that fails to load is reported whatever the devices did
                throw;
            }
            scene = loading.get();  // rethrows the load's error
        });
        if (leader)
            for (const std::string& warning : scene.warnings)
                std::cerr << "clshade: warning: " << scene_name(options) << ": " << warning << '\n';
        if (options.camera >= 0) scene.camera = chosen_camera(scene, options);
        if (!options.ambient.empty()) scene.ambient = colour_of(options.ambient);
        if (path && leader && has_ambient(scene))
            std::cerr << "clshade: warning: " << scene_name(options)
                      << ": the path tracer has no ambient term; the scene's ambient light is ignored "
                         "(uniform light from everywhere is --environment)\n";
        light_if_unlit(scene, lit_options, leader);
        if (leader && options.view == "lit" && !path && options.shading == "vertex" &&
            std::any_of(scene.materials.begin(), scene.materials.end(), [](const Material& m) {
                return m.normal_texture.index >= 0 || m.metallic_roughness_texture.index >= 0 ||
                       m.specular_glossiness_texture.index >= 0;
            }))
            std::cerr
                << "clshade: warning: " << scene_name(options)
                << ": per-vertex shading lights the vertices with each material's factors: its textures "
                   "colour every pixel, but roughness (or glossiness) textures do not shape the highlight "
                   "and normal "
                   "textures do not tilt the normal (--shading fragment applies both)\n";

        gbuffer = timer.time("raster", [&] {
            return rasterize(scene, scene.camera, options.width, options.height, {options.threads});
        });
        DeviceGBuffer device_gbuffer;
        if (compute)
            device_gbuffer = timer.time("upload", [&] {
                auto uploaded = upload_gbuffer(*compute, gbuffer, options.threads);
                compute->queue().finish();
                return uploaded;
            });
        const LightingSettings lighting = lighting_settings_of(options);
        Bvh bvh;
        if (options.shadows && options.method == "direct") bvh = timer.time("bvh", [&] { return build_bvh(scene); });
        const Bvh* occluders = options.shadows ? &bvh : nullptr;
        if (several_devices)
            image = render_path_traced_on_devices(lit_options, scene, gbuffer, devices, timer, variance, samples,
                                                  write_options.metadata, range, part ? &partial : nullptr);
        else if (path)
            image = render_path_traced(lit_options, scene, *compute, device_gbuffer, timer, variance, samples,
                                       write_options.metadata, range, part || distributed ? &partial : nullptr,
                                       leader && !distributed, job_progress ? &*job_progress : nullptr);
        else
            image = render_direct_or_view(options, scene, gbuffer, *compute, device_gbuffer, lighting, occluders, timer);
        if (options.reference) {
            ReferenceFrame reference = timer.time("reference", [&] {
                return reference_direct_lighting(scene, scene.camera, gbuffer, lighting, 0, occluders);
            });
            print_reference_error(image, reference.image, gbuffer.pixel);
        }
    } catch (...) {
        if (!distributed) throw;
        failure = std::current_exception();
        std::cerr << "clshade: rank " << job.rank() << " of " << job.size() << " failed:\n";
    }
    if (distributed) {
        job_progress->finish();  // success or not: rank 0 waits for every rank's last message
        // Every rank learns whether all succeeded, so none waits for a failed one.
        if (!job.all_succeeded(!failure)) {
            if (failure) std::rethrow_exception(failure);
            throw RuntimeError("rank " + std::to_string(job.rank()) + ": another rank failed (its message is above)");
        }
        partial = timer.time("gather", [&] { return job.gather(partial); });
        if (!leader) return;
        const float transparent[4] = {0, 0, 0, 0};
        image = partial.mean(transparent);
        merged_aovs(partial, options, variance, samples);
        uint64_t reached = 0;
        for (const SampleRange& r : partial.ranges) reached += r.end - r.first;
        for (auto& [name, value] : write_options.metadata)
            if (name == "clshade:samples_per_pixel")
                value = std::to_string(reached) + " of " + std::to_string(options.spp) + " asked for, by " +
                        std::to_string(job.size()) + " ranks";
        std::cout << "merged the samples of " << job.size() << " ranks: " << to_string(partial.ranges) << "\n";
    }

    write_options.exposure = options.exposure;
    write_options.threads = options.threads;
    write_options.extra_channels = extra_channels(gbuffer, options, variance, samples);
    if (!options.background.empty()) {
        std::array<float, 4> background{options.background[0], options.background[1], options.background[2], 1.0f};
        if (options.background.size() == 4) background[3] = options.background[3];
        composite_over(image, background);
        // Already composited: the PNG writer only turns the colour straight, as PNG stores it.
        write_options.png_background = std::array<float, 4>{0.0f, 0.0f, 0.0f, 0.0f};
    } else {
        write_options.png_background = std::array<float, 4>{0.0f, 0.0f, 0.0f, 1.0f};  // PNG opaque over black
    }
    add_render_metadata(write_options.metadata, lit_options, device_names, seconds_since(start));
    if (part) {
        WriteOptions partial_options = partial_write_options(partial);
        for (auto& channel : partial_options.extra_channels) write_options.extra_channels.push_back(std::move(channel));
        for (auto& entry : partial_options.metadata) write_options.metadata.push_back(std::move(entry));
        std::cout << "partial frame: samples " << to_string(partial.ranges) << " (merge the parts with clshade merge)\n";
    }
    reassert_signal_actions();  // a signal while writing removes the temporaries
    timer.time("write", [&] { outputs->write(image, write_options); });

    std::cout << "rendered " << scene.source.filename().string() << " (" << describe_pass(options) << ") at " << options.width << "x"
              << options.height << " on " << device_names << ": " << gbuffer.covered()
              << " covered pixels, " << scene.triangles.size() << " triangles\n";
    if (!scene.variant.empty()) {
        std::cout << "material variant: " << scene.variant << '\n';
    } else if (!scene.variants.empty()) {
        std::cout << "material variants (--variant NAME draws one; the default materials drawn):";
        for (const std::string& v : scene.variants) std::cout << " '" << v << "'";
        std::cout << '\n';
    }
    for (const auto& output : options.outputs) std::cout << "wrote " << output << '\n';
    std::cout << "stages: ";
    timer.print(std::cout);
}

}  // namespace

Command add_render_command(CLI::App& app) {
    auto options = std::make_shared<RenderOptions>();
    CLI::App* render = app.add_subcommand("render", "Render a glTF scene (the default scene when none is given)");
    render->add_option("scene", options->scene, "A .gltf or .glb file")->check(CLI::ExistingFile);
    render->add_option("-o,--output", options->outputs, "Output image, .png or .exr (repeatable)")
        ->required()
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    render->add_option("--width", options->width, "Image width in pixels")->check(CLI::Range(1u, 65536u))->capture_default_str();
    render->add_option("--height", options->height, "Image height in pixels")->check(CLI::Range(1u, 65536u))->capture_default_str();
    render->add_option("--device", options->device,
                       "OpenCL device: index or name substring (default: $CLSHADE_DEVICE, else a GPU, else the "
                       "CPU device with most compute units); with --method path, all or a list (0,1) shares "
                       "the samples among devices");
    render->add_option("--view", options->view, "What to show: lit (the lighting pass) or a G-buffer view")
        ->check(CLI::IsMember({"lit", "normal", "depth"}))
        ->capture_default_str();
    render->add_option("--model", options->model, "Lighting model")
        ->check(CLI::IsMember({"lambert", "phong", "blinn-phong"}))
        ->capture_default_str();
    render->add_option("--shading", options->shading, "Evaluate the model per fragment or per vertex (Gouraud)")
        ->check(CLI::IsMember({"fragment", "vertex"}))
        ->capture_default_str();
    render->add_option("--normalization", options->normalization,
                       "classic: the textbook formulas; physical: normalised BRDFs in glTF light units")
        ->check(CLI::IsMember({"classic", "physical"}))
        ->capture_default_str();
    render->add_option("--power", options->power, "Form of the specular power in the kernel (see docs/PERFORMANCE.md)")
        ->check(CLI::IsMember({"exp-log1p", "powr", "pow", "exp2-log2", "polynomial"}))
        ->capture_default_str();
    render->add_option("--method", options->method,
                       "direct: the direct-lighting pass; path: Monte Carlo path tracing (physical BRDFs)")
        ->check(CLI::IsMember({"direct", "path"}))
        ->capture_default_str();
    render->add_option("--spp", options->spp, "Path tracing: samples per pixel")
        ->check(CLI::Range(1u, 1u << 24))
        ->capture_default_str();
    render->add_option("--seed", options->seed, "Path tracing: random seed")->capture_default_str();
    render->add_option("--bounces", options->bounces,
                       "Path tracing: path segments (0 emission only, 1 direct light only)")
        ->check(CLI::Range(0u, 1024u))
        ->capture_default_str();
    render
        ->add_option("--time-limit", options->time_limit,
                     "Path tracing: seconds of sampling; no pass starts that would end past them, but the "
                     "first sample is always taken (0: none)")
        ->check(finite_non_negative());
    render->add_option("--environment", options->environment,
                       "Path tracing: uniform environment radiance, one value or R,G,B")
        ->delimiter(',')
        ->expected(1, 3)
        ->check(finite_non_negative());
    render->add_option("--sampler", options->sampler,
                       "Path tracing: sobol (Owen-scrambled, stratified) or independent (Philox) sample values")
        ->check(CLI::IsMember({"sobol", "independent"}))
        ->capture_default_str();
    render->add_option("--default-light", options->default_light,
                       "Light for a scene with no lights, emission or ambient light (a warning says when it is used): "
                       "headlight (a directional light along the view), environment (uniform: ambient 1, or the path "
                       "tracer's --environment 1) or none")
        ->check(CLI::IsMember({"none", "headlight", "environment"}))
        ->capture_default_str();
    render->add_option("--falloff", options->falloff,
                       "Direct lighting: point and spot lights fall off as 1/d^2 (KHR_lights_punctual) or not at all "
                       "(none: the source text's point light)")
        ->check(CLI::IsMember({"inverse-square", "none"}))
        ->capture_default_str();
    render->add_option("--camera", options->camera,
                       "Which of the file's cameras (perspective or orthographic) to look through, by its place in a depth-first walk "
                       "of the scene (default: the first; the error lists them)")
        ->check(CLI::Range(0, 1 << 20));
    render->add_option(
        "--variant", options->variant,
        "KHR_materials_variants: draw the materials of the file's variant NAME (default: the default "
        "materials; the render's summary lists the variants, and an unknown name is an error that lists "
        "them)");
    render->add_option("--sample-range", options->sample_range,
                       "Path tracing: render only samples A to B-1 of every pixel (A:B) and write them as a partial "
                       "frame (.exr) for clshade merge; parts of one frame can render anywhere (docs/SCALING.md)");
    render->add_option("--bvh", options->bvh,
                       "Path tracing: the hierarchy rays walk, wide (8 boxes per vector test) or binary (the first "
                       "kernels, for comparison); the same image either way")
        ->check(CLI::IsMember({"wide", "binary"}))
        ->capture_default_str();
    render->add_option("--path-kernel", options->path_kernel,
                       "Path tracing: how the kernels schedule the paths, megakernel (one path per work-item) or "
                       "wavefront (the bounce loop as kernels over queues); the same image either way, bit for bit")
        ->check(CLI::IsMember({"megakernel", "wavefront"}))
        ->capture_default_str();
    render
        ->add_option(
            "--texels", options->texels,
            "Where the kernels read textures from: buffer, image (a 1D image over the same buffer, through "
            "the device's texture cache; an error where the device cannot) or auto (image on devices other "
            "than CPUs that support it); the same image either way, bit for bit")
        ->check(CLI::IsMember({"auto", "buffer", "image"}))
        ->capture_default_str();
    render->add_option("--filter", options->filter,
                       "Path tracing: pixel filter for antialiasing (sub-pixel positions, camera rays), or none for "
                       "the G-buffer's pixel centres")
        ->check(CLI::IsMember({"none", "box", "gaussian", "blackman-harris"}))
        ->capture_default_str();
    render->add_option("--filter-width", options->filter_width,
                       "Pixel filter support in pixels (default: box 1, gaussian 3, blackman-harris 1.5)")
        ->check(finite_in(0.0, 16.0));
    render->add_option("--noise-threshold", options->noise_threshold,
                       "Path tracing, adaptive sampling: a pixel stops once the relative standard error of its "
                       "luminance is below this (0: off; 0.01-0.05 are typical)")
        ->check(finite_in(0.0, 1.0));
    render->add_option("--noise-floor", options->noise_floor,
                       "Adaptive sampling: pixels darker than this fraction of the image's mean luminance are judged "
                       "by absolute error")
        ->check(finite_in(0.0, 1e6))
        ->capture_default_str();
    render->add_option("--min-spp", options->min_spp, "Adaptive sampling: samples before a pixel's first test")
        ->check(CLI::Range(2u, 1u << 24))
        ->capture_default_str();
    render->add_option("--target-error", options->target_error,
                       "Path tracing: stop once the image's estimated RMSE relative to its mean is below this (0: off)")
        ->check(finite_in(0.0, 1.0));
    render->add_option("--aa", options->aa,
                       "Direct lighting: average this many stratified sub-pixel positions through --filter "
                       "(1: pixel centres; each position costs one rasterisation and one pass)")
        ->check(CLI::Range(1u, max_antialiasing_samples))
        ->capture_default_str();
    render->add_flag("--shadows", options->shadows, "Direct lighting: shadow rays through a BVH of the scene");
    render->add_flag("--fast-math", options->fast_math, "Build kernels with -cl-fast-relaxed-math (less accurate)");
    render->add_flag("--reference", options->reference,
                     "Also render with the scalar double-precision reference and print the error");
    render->add_option("--aov", options->aovs,
                       "Channels added to EXR outputs: G-buffer normal, depth, position; with --method path, "
                       "the per-pixel variance of one sample and the per-pixel sample count")
        ->delimiter(',')
        ->check(CLI::IsMember({"normal", "depth", "position", "variance", "samples"}));
    render->add_option("--exposure", options->exposure, "PNG exposure in stops (scale by 2^E)")
        ->check(finite_in(-64.0, 64.0))->capture_default_str();
    render->add_option("--ambient", options->ambient, "Ambient light intensity: one value or R,G,B (overrides the scene)")
        ->delimiter(',')
        ->expected(1, 3)
        ->check(finite_non_negative());
    render->add_option("--background", options->background,
                       "Composite every output over this colour, R,G,B (opaque) or R,G,B,A (default: EXR keeps "
                       "alpha = coverage over nothing; PNG is opaque over black)")
        ->delimiter(',')
        ->expected(3, 4)
        ->check(finite_in(0.0, 1e6));
    render
        ->add_option("--threads", options->threads,
                     "Host threads of the rasterizer, the G-buffer upload and the PNG writer (0: all cores)")
        ->check(CLI::Range(0u, 1024u));
    return {render, [options] {
        if (options->ambient.size() == 2) throw InputError("--ambient takes one value or three (R,G,B)");
        if (options->environment.size() == 2) throw InputError("--environment takes one value or three (R,G,B)");
        if (options->view == "lit" && options->method == "path" && options->falloff == "none")
            throw InputError("--falloff none is the direct pass's textbook light; the path tracer's lights fall off "
                             "as 1/d^2 as physics and glTF say");
        if (options->view == "lit" && options->method == "path" && !options->ambient.empty())
            throw InputError("--ambient sets the direct pass's ambient term, which the path tracer does not have; "
                             "uniform light from everywhere is --environment");
        if (options->background.size() == 4 && options->background[3] > 1.0f)
            throw InputError("--background alpha must be in [0, 1]");
        const bool path = options->view == "lit" && options->method == "path";
        if ((options->asks_for_aov("variance") || options->asks_for_aov("samples")) && !path)
            throw InputError("--aov variance and --aov samples need --method path");
        const bool adaptive = options->noise_threshold > 0 || options->target_error > 0;
        if (!path && adaptive) throw InputError("--noise-threshold and --target-error need --method path");
        if (!path && options->filter_width > 0 && options->aa < 2)
            throw InputError("--filter-width needs --method path or --aa N (N > 1)");
        if (options->aa > 1 && (path || options->view != "lit"))
            throw InputError("--aa antialiases the direct-lighting pass; path tracing takes --filter instead");
        if (options->aa > 1 && options->reference)
            throw InputError("--reference compares the plain direct pass; leave out --aa");
        if (options->filter_width > 0 && options->filter == "none")
            throw InputError("--filter-width needs a pixel filter (--filter box, gaussian or blackman-harris)");
        if (!options->sample_range.empty()) {
            parse_sample_range(options->sample_range);
            if (!path) throw InputError("--sample-range renders a part of a path-traced frame: it needs --method path");
            if (adaptive || options->time_limit > 0)
                throw InputError("--sample-range is a fixed amount of work: leave out --noise-threshold, "
                                 "--target-error and --time-limit");
            for (const auto& output : options->outputs)
                if (lower_extension(output) != ".exr")
                    throw InputError("output " + output + ": a partial frame (--sample-range) is written as .exr "
                                     "(combine parts with clshade merge)");
        }
        if (options->reference && (options->view != "lit" || options->method != "direct"))
            throw InputError("--reference compares the direct-lighting pass; use it with --view lit --method direct");
        run_render(*options);
    }};
}

}  // namespace clshade
