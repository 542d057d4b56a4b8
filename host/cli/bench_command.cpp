#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "bench/bench_report.hpp"
#include "bench/convergence_bench.hpp"
#include "bench/lighting_bench.hpp"
#include "bench/path_bench.hpp"
#include "bench/ray_bench.hpp"
#include "cli/commands.hpp"
#include "cli/number_checks.hpp"
#include "common/error.hpp"

namespace clshade {

namespace {

struct BenchCommandOptions {
    LightingBenchOptions lighting;
    RayBenchOptions rays;
    PathBenchOptions paths;
    ConvergenceBenchOptions convergence;
    std::string json, convergence_json;
};

// The command line as the JSON records it (options in canonical form, defaults included),
// so a result file says how to reproduce it.
std::string command_line(const BenchCommandOptions& o) {
    const auto& l = o.lighting;
    std::string text = "clshade bench lighting --width " + std::to_string(l.width) + " --height " +
                       std::to_string(l.height) + " --repeats " + std::to_string(l.repeats);
    if (!l.device.empty()) text += " --device '" + l.device + "'";
    if (!l.scene.empty()) text += " --scene '" + l.scene + "'";
    if (l.culling_only) text += " --culling-only";
    if (!o.json.empty()) text += " --json '" + o.json + "'";
    return text;
}

// Fails before minutes of measuring when the JSON could not be written afterwards.
void check_json_path(const std::string& json) {
    if (json.empty()) return;
    const std::filesystem::path path(json);
    const auto folder = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
    if (!std::filesystem::is_directory(folder))
        throw InputError("--json " + json + ": folder " + folder.string() + " does not exist");
}

void run_lighting(const BenchCommandOptions& o) {
    check_json_path(o.json);
    LightingBenchResult result = run_lighting_bench(o.lighting, std::cerr);
    print_lighting_table(std::cout, result);
    if (!o.json.empty()) {
        write_lighting_json(o.json, result, command_line(o));
        std::cout << "wrote " << o.json << '\n';
    }
}

std::string convergence_command_line(const ConvergenceBenchOptions& c, const std::string& json) {
    std::string text = "clshade bench convergence --width " + std::to_string(c.width) + " --height " +
                       std::to_string(c.height) + " --bounces " + std::to_string(c.bounces) + " --truth-spp " +
                       std::to_string(c.truth_spp) + " --seconds " + std::to_string(c.seconds_per_mode) +
                       " --noise-threshold " + std::to_string(c.noise_threshold);
    for (const auto& s : c.scenes) text += " --scene " + s;
    if (!json.empty()) text += " --json '" + json + "'";
    return text;
}

void run_convergence(const BenchCommandOptions& o) {
    check_json_path(o.convergence_json);
    ConvergenceBenchResult result = run_convergence_benchmark(o.convergence, std::cerr);
    print_convergence_table(std::cout, result);
    if (!o.convergence_json.empty()) {
        write_convergence_json(o.convergence_json, result, convergence_command_line(o.convergence, o.convergence_json));
        std::cout << "wrote " << o.convergence_json << '\n';
    }
}

}  // namespace

Command add_bench_command(CLI::App& app) {
    auto options = std::make_shared<BenchCommandOptions>();
    CLI::App* bench = app.add_subcommand("bench", "Measure kernels against baselines measured in the same run");
    bench->require_subcommand(1);
    CLI::App* lighting = bench->add_subcommand(
        "lighting", "Direct lighting: Mpixel/s per model, light count and shading beside a copy kernel and the "
                    "reference; time and error of each power form and of fast math");
    auto& l = options->lighting;
    lighting->add_option("--width", l.width, "Image width in pixels")->check(CLI::Range(1u, 65536u))->capture_default_str();
    lighting->add_option("--height", l.height, "Image height in pixels")->check(CLI::Range(1u, 65536u))->capture_default_str();
    lighting->add_option("--repeats", l.repeats, "Timed launches per case (the median is reported)")
        ->check(CLI::Range(1u, 1000u))
        ->capture_default_str();
    lighting->add_option("--device", l.device, "OpenCL device: index or name substring (default: $CLSHADE_DEVICE, else the widest)");
    lighting->add_option("--scene", l.scene, "A .gltf or .glb file instead of the built-in scene (its lights are replaced)")
        ->check(CLI::ExistingFile);
    lighting->add_flag("--culling-only", l.culling_only,
                       "Only the copy baseline and the light-culling rows (64 and 256 ranged lamps)");
    lighting->add_option("--json", options->json, "Also write the results as JSON (for scripts/plot_bench.py)");
    CLI::App* rays = bench->add_subcommand(
        "rays", "Rays/s of the BVH kernels (camera and diffuse bounce rays, closest and any hit) on a Cornell box "
                "and a ~1M-triangle scene beside Embree and the double reference; BVH build time");
    auto& r = options->rays;
    rays->add_option("--width", r.width, "Camera rays across")->check(CLI::Range(1u, 16384u))->capture_default_str();
    rays->add_option("--height", r.height, "Camera rays down")->check(CLI::Range(1u, 16384u))->capture_default_str();
    rays->add_option("--repeats", r.repeats, "Timed runs per case (the median is reported)")
        ->check(CLI::Range(1u, 1000u))
        ->capture_default_str();
    rays->add_option("--spheres", r.spheres_per_side, "Large scene: this many spheres a side (9800 triangles each)")
        ->check(CLI::Range(1u, 40u))
        ->capture_default_str();
    rays->add_option("--device", r.device, "OpenCL device: index or name substring (default: $CLSHADE_DEVICE, else the widest)");
    rays->add_flag("!--no-reference", r.reference, "Skip the double-precision reference");
    rays->add_flag("--build-options", r.build_option_variants,
                   "Also time the wide kernel built with -cl-denorms-are-zero, -cl-mad-enable, -cl-no-signed-zeros");
    CLI::App* paths = bench->add_subcommand(
        "paths", "Path tracing: camera paths/s (Cornell box, ~1M triangles) beside the reference; RMSE as samples grow");
    auto& p = options->paths;
    paths->add_option("--width", p.width, "Image width")->check(CLI::Range(2u, 4096u))->capture_default_str();
    paths->add_option("--height", p.height, "Image height")->check(CLI::Range(2u, 4096u))->capture_default_str();
    paths->add_option("--spp", p.samples, "Samples per pixel timed")->check(CLI::Range(1u, 65536u))->capture_default_str();
    paths->add_option("--bounces", p.bounces, "Path segments")->check(CLI::Range(1u, 64u))->capture_default_str();
    paths->add_option("--spheres", p.spheres_per_side, "Large scene: this many spheres a side")
        ->check(CLI::Range(1u, 64u))
        ->capture_default_str();
    paths->add_option("--truth-spp", p.convergence_reference_spp, "Samples of the convergence curve's reference image")
        ->check(CLI::Range(16u, 1u << 20))
        ->capture_default_str();
    paths->add_option("--device", p.device, "OpenCL device: index or name substring");
    CLI::App* convergence = bench->add_subcommand(
        "convergence", "Path tracing: RMSE against a long render versus wall-clock time, independent vs Sobol' "
                       "samples, uniform vs adaptive sampling; time to reach each target RMSE");
    auto& c = options->convergence;
    convergence->add_option("--width", c.width, "Image width")->check(CLI::Range(2u, 4096u))->capture_default_str();
    convergence->add_option("--height", c.height, "Image height")->check(CLI::Range(2u, 4096u))->capture_default_str();
    convergence->add_option("--bounces", c.bounces, "Path segments")->check(CLI::Range(1u, 64u))->capture_default_str();
    convergence->add_option("--truth-spp", c.truth_spp, "Independent samples of the truth image")
        ->check(CLI::Range(16u, 1u << 20))
        ->capture_default_str();
    convergence->add_option("--seconds", c.seconds_per_mode, "Longest render of each mode")
        ->check(finite_in(0.1, 3600.0))
        ->capture_default_str();
    convergence->add_option("--noise-threshold", c.noise_threshold, "Adaptive modes' per-pixel threshold")
        ->check(finite_in(1e-4, 1.0))
        ->capture_default_str();
    convergence->add_option("--target", c.targets, "RMSEs whose times are reported (repeatable)")
        ->check(finite_in(1e-6, 1.0));
    convergence->add_option("--scene", c.scenes, "cornell and/or glossy (repeatable)")
        ->check(CLI::IsMember({"cornell", "glossy"}));
    convergence->add_option("--device", c.device, "OpenCL device: index or name substring");
    convergence->add_option("--json", options->convergence_json, "Also write the curves as JSON (scripts/plot_bench.py)");
    return {bench, [options, lighting, rays, paths, convergence] {
        if (convergence->parsed()) run_convergence(*options);
        if (lighting->parsed()) run_lighting(*options);
        if (rays->parsed()) print_ray_table(std::cout, run_ray_benchmark(options->rays, std::cerr));
        if (paths->parsed()) print_path_table(std::cout, run_path_benchmark(options->paths, std::cerr));
    }};
}

}  // namespace clshade
