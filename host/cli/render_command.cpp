#include <filesystem>
#include <iostream>
#include <memory>

#include "cl/compute_context.hpp"
#include "cli/commands.hpp"
#include "cli/default_scene.hpp"
#include "common/error.hpp"
#include "common/stage_timer.hpp"
#include "image/image.hpp"
#include "passes/aov_channels.hpp"
#include "passes/device_gbuffer.hpp"
#include "passes/gbuffer_view.hpp"
#include "raster/gbuffer.hpp"
#include "scene/scene.hpp"

namespace clshade {

namespace {

// Device memory per pixel: the float4 image plus the G-buffer's 15 four-byte channels.
constexpr uint64_t device_bytes_per_pixel = 16 + 15 * 4;

struct RenderOptions {
    std::string scene;
    std::vector<std::string> outputs;
    uint32_t width = 1280, height = 720;
    std::string device;
    std::string view = "normal";
    std::vector<std::string> aovs;
    float exposure = 0;
    std::vector<float> ambient;
    unsigned threads = 0;
};

std::string lower_extension(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

// Fails before any work is done when an output could not be written.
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

void run_render(const RenderOptions& options) {
    check_outputs(options.outputs);
    StageTimer timer;

    Scene scene = timer.time("load", [&] {
        return load_scene(options.scene.empty() ? default_scene_path() : std::filesystem::path(options.scene));
    });
    if (options.ambient.size() == 1) scene.ambient = glm::vec3(options.ambient[0]);
    if (options.ambient.size() == 3) scene.ambient = {options.ambient[0], options.ambient[1], options.ambient[2]};

    ComputeContext compute(choose_device(options.device));
    const uint64_t needed = uint64_t(options.width) * options.height * device_bytes_per_pixel;
    if (needed > compute.info().global_memory) {
        throw InputError(std::to_string(options.width) + "x" + std::to_string(options.height) + " needs " +
                         std::to_string(needed >> 20) + " MiB of device memory but " + compute.info().name +
                         " has " + std::to_string(compute.info().global_memory >> 20) + " MiB");
    }

    GBuffer gbuffer = timer.time("raster", [&] {
        return rasterize(scene, scene.camera, options.width, options.height, {options.threads});
    });
    DeviceGBuffer device_gbuffer = timer.time("upload", [&] {
        auto uploaded = upload_gbuffer(compute, gbuffer);
        compute.queue().finish();
        return uploaded;
    });
    timer.time("build", [&] { compute.program("kernels/gbuffer_view.cl"); });

    ViewSettings settings;
    settings.view = options.view == "depth" ? GBufferView::Depth : GBufferView::Normal;
    settings.depth = depth_range(gbuffer);
    cl::Buffer device_image = timer.time("kernel", [&] {
        auto image = enqueue_gbuffer_view(compute, device_gbuffer, settings);
        with_cl_errors([&] { compute.queue().finish(); });
        return image;
    });
    Image image = timer.time("readback", [&] {
        return read_back_image(compute, device_image, options.width, options.height);
    });

    WriteOptions write_options;
    write_options.exposure = options.exposure;
    write_options.extra_channels = aov_channels(gbuffer, options.aovs);
    timer.time("write", [&] {
        for (const auto& output : options.outputs) write_image(output, image, write_options);
    });

    std::cout << "rendered " << scene.source.filename().string() << " at " << options.width << "x"
              << options.height << " on " << compute.info().name << ": " << gbuffer.covered()
              << " covered pixels, " << scene.triangles.size() << " triangles\n";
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
        ->expected(1);
    render->add_option("--width", options->width, "Image width in pixels")->check(CLI::Range(1u, 65536u))->capture_default_str();
    render->add_option("--height", options->height, "Image height in pixels")->check(CLI::Range(1u, 65536u))->capture_default_str();
    render->add_option("--device", options->device, "OpenCL device: index or name substring (default: $CLSHADE_DEVICE, else the first)");
    render->add_option("--view", options->view, "What to show")->check(CLI::IsMember({"normal", "depth"}))->capture_default_str();
    render->add_option("--aov", options->aovs, "G-buffer channels added to EXR outputs")
        ->delimiter(',')
        ->check(CLI::IsMember({"normal", "depth", "position"}));
    render->add_option("--exposure", options->exposure, "PNG exposure in stops (scale by 2^E)")
        ->check(CLI::Range(-64.0f, 64.0f))->capture_default_str();
    render->add_option("--ambient", options->ambient, "Ambient light intensity: one value or R,G,B (overrides the scene)")
        ->delimiter(',')
        ->expected(1, 3)
        ->check(CLI::NonNegativeNumber);
    render->add_option("--threads", options->threads, "Rasterizer threads (0: all cores)")->check(CLI::Range(0u, 1024u));
    return {render, [options] {
        if (options->ambient.size() == 2) throw InputError("--ambient takes one value or three (R,G,B)");
        run_render(*options);
    }};
}

}  // namespace clshade
