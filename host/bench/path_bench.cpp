#include "bench/path_bench.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "bench/ray_bench_scenes.hpp"
#include "cli/default_scene.hpp"
#include "scene/procedural.hpp"
#include "cl/compute_context.hpp"
#include "passes/path_tracing.hpp"
#include "raster/gbuffer.hpp"
#include "reference/path_trace_reference.hpp"

namespace clshade {

namespace {

using clock_type = std::chrono::steady_clock;

double seconds_since(clock_type::time_point t) {
    return std::chrono::duration<double>(clock_type::now() - t).count();
}

PathTraceSettings settings_for(const PathBenchOptions& o, uint32_t seed) {
    PathTraceSettings s;
    s.model = LightingModel::Lambert;
    s.bounces = o.bounces;
    s.seed = seed;
    return s;
}

// The kernel on each BVH layout, and the reference once (its rate is given on every row).
std::vector<PathThroughput> measure(ComputeContext& compute, const std::string& name, const Scene& scene,
                                    const PathBenchOptions& o, std::ostream& log) {
    log << "bench: " << name << ", " << scene.triangles.size() << " triangles: raster, BVH\n";
    GBuffer g = rasterize(scene, scene.camera, o.width, o.height);
    TraceScene trace = prepare_trace_scene(scene);
    DeviceGBuffer dg = upload_gbuffer(compute, g);
    PathTraceSettings settings = settings_for(o, 1);
    std::vector<PathThroughput> rows;
    // The megakernel on both layouts, and the wavefront schedule on the wide one.
    const std::pair<BvhLayout, PathKernel> kernels[] = {{BvhLayout::Wide, PathKernel::Megakernel},
                                                        {BvhLayout::Binary, PathKernel::Megakernel},
                                                        {BvhLayout::Wide, PathKernel::Wavefront}};
    for (const auto& [layout, kernel] : kernels) {
        settings.bvh = layout;
        settings.kernel = kernel;
        PathTracer tracer(compute, scene, trace, scene.camera, dg, settings);
        tracer.add_samples(1);  // builds the program and compiles the work-group function: untimed
        tracer.finish();
        log << "bench: " << name << ": " << to_string(kernel) << " (" << to_string(layout) << " BVH), "
            << o.samples << " spp\n";
        const auto start = clock_type::now();
        tracer.add_samples(o.samples);
        tracer.finish();
        rows.push_back({name, to_string(layout), to_string(kernel), scene.triangles.size(),
                        double(g.covered()) * o.samples / seconds_since(start), 0});
    }

    // The reference over an evenly spread subset of the covered pixels (one sample each).
    GBuffer subset = g;
    const size_t step = std::max<size_t>(1, g.covered() / o.reference_pixels);
    auto pick = [&](auto& channel) {
        using V = std::decay_t<decltype(channel)>;
        V picked;
        for (size_t i = 0; i < g.covered(); i += step) picked.push_back(channel[i]);
        channel = std::move(picked);
    };
    for (auto* c : {&subset.px, &subset.py, &subset.pz, &subset.nx, &subset.ny, &subset.nz, &subset.gx, &subset.gy,
                    &subset.gz, &subset.b1, &subset.b2, &subset.depth})
        pick(*c);
    pick(subset.pixel), pick(subset.material), pick(subset.triangle);
    log << "bench: " << name << ": reference, " << subset.covered() << " paths\n";
    const auto start = clock_type::now();
    reference_path_trace(scene, trace, scene.camera, subset, settings, 0, 1);
    const double reference_rate = double(subset.covered()) / seconds_since(start);
    for (PathThroughput& t : rows) t.reference_paths_per_second = reference_rate;
    return rows;
}

double efficiency(const std::vector<double>& seconds) {
    double sum = 0, slowest = 0;
    for (double s : seconds) sum += s, slowest = std::max(slowest, s);
    return slowest > 0 ? sum / double(seconds.size()) / slowest : 0;
}

// The frame's samples split `parts` ways by pixel bands and by sample ranges, each part timed
// alone on the device (SplitBalance).
SplitBalance measure_split(ComputeContext& compute, const std::string& name, const Scene& scene,
                           const TraceScene& trace, const DeviceGBuffer& dg, const PathBenchOptions& o,
                           uint32_t parts, std::ostream& log) {
    log << "bench: " << name << ": the frame split " << parts << " ways by pixels and by samples\n";
    PathTraceSettings settings = settings_for(o, 1);
    PathTracer tracer(compute, scene, trace, scene.camera, dg, settings);
    tracer.add_samples(1);  // builds and compiles: untimed
    tracer.finish();
    SplitBalance b;
    b.scene = name;
    b.parts = parts;
    const uint32_t slots = uint32_t(tracer.pixels().size());
    for (uint32_t k = 0; k < parts; ++k) {
        std::vector<uint32_t> band;
        for (uint32_t s = uint32_t(uint64_t(slots) * k / parts); s < uint64_t(slots) * (k + 1) / parts; ++s)
            band.push_back(s);
        tracer.set_live(band);
        const auto start = clock_type::now();
        tracer.add_samples(o.samples);
        tracer.finish();
        b.pixel_seconds.push_back(seconds_since(start));
    }
    std::vector<uint32_t> every(slots);
    for (uint32_t s = 0; s < slots; ++s) every[s] = s;
    tracer.set_live(every);
    // Sample ranges of samples / parts over every pixel: per part the same work as a band
    // (pixels / parts at every sample), so the two splits time the same frame.
    const uint32_t per_part = std::max(1u, o.samples / parts);
    for (uint32_t k = 0; k < parts; ++k) {
        tracer.continue_at_sample(1 + k * per_part);
        const auto start = clock_type::now();
        tracer.add_samples(per_part);
        tracer.finish();
        b.sample_seconds.push_back(seconds_since(start));
    }
    b.pixel_efficiency = efficiency(b.pixel_seconds);
    b.sample_efficiency = efficiency(b.sample_seconds);
    return b;
}

// The benchmark's large scene: the ray benchmark's sphere grid, lit by a point light and an
// emissive panel above it, so paths meet both kinds of light.
Scene lit_sphere_grid(uint32_t side) {
    Scene s = sphere_grid_scene(side);
    Light lamp;
    lamp.type = LightType::Point;
    lamp.position = s.bounds_max + glm::vec3(-2.0f, 4.0f, 4.0f);
    lamp.intensity = 200.0f;
    s.lights = {lamp};
    Material panel;
    panel.kd = panel.ka = glm::vec3(0.5f);
    panel.emission = glm::vec3(4.0f);
    s.materials.push_back(panel);
    const glm::vec3 centre = 0.5f * (s.bounds_min + s.bounds_max);
    append_grid(s, {centre.x - 3.0f, s.bounds_max.y + 3.0f, centre.z - 3.0f}, {6.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 6.0f}, 1,
                uint32_t(s.materials.size() - 1));  // facing down
    return s;
}

Scene cornell_scene() { return load_scene(default_scene_path().parent_path() / "cornell.gltf"); }

}  // namespace

PathBenchResult run_path_benchmark(const PathBenchOptions& o, std::ostream& log) {
    ComputeContext compute(choose_device(o.device));
    PathBenchResult result;
    result.device = compute.info().name;
    const Scene scenes[] = {cornell_scene(), lit_sphere_grid(o.spheres_per_side)};
    const char* names[] = {"cornell", "spheres"};
    for (int k = 0; k < 2; ++k) {
        for (PathThroughput& t : measure(compute, names[k], scenes[k], o, log)) result.throughput.push_back(t);
        const GBuffer g = rasterize(scenes[k], scenes[k].camera, o.width, o.height);
        const TraceScene trace = prepare_trace_scene(scenes[k]);
        const DeviceGBuffer dg = upload_gbuffer(compute, g);
        result.balance.push_back(measure_split(compute, names[k], scenes[k], trace, dg, o, 8, log));
    }

    // Convergence on the Cornell box: independent seeds, so the error is the estimator's.
    Scene cornell = cornell_scene();
    GBuffer g = rasterize(cornell, cornell.camera, o.width / 2, o.height / 2);
    TraceScene trace = prepare_trace_scene(cornell);
    DeviceGBuffer dg = upload_gbuffer(compute, g);
    const float background[4] = {0, 0, 0, 0};
    log << "bench: convergence: the " << o.convergence_reference_spp << " spp image\n";
    PathTracer truth(compute, cornell, trace, cornell.camera, dg, settings_for(o, 1));
    for (uint32_t done = 0; done < o.convergence_reference_spp; done += 256)
        truth.add_samples(std::min(256u, o.convergence_reference_spp - done));
    Image reference = truth.mean(background);
    PathTracer tracer(compute, cornell, trace, cornell.camera, dg, settings_for(o, 2));
    for (uint32_t spp = 1; spp <= o.convergence_reference_spp / 16; spp *= 4) {
        tracer.add_samples(spp - tracer.samples_done());
        Image image = tracer.mean(background);
        double sum = 0;
        for (uint32_t p : g.pixel)
            for (int c = 0; c < 3; ++c) {
                const double d = double(image.rgba[p * 4 + c]) - reference.rgba[p * 4 + c];
                sum += d * d;
            }
        result.convergence.push_back({spp, std::sqrt(sum / (3.0 * double(g.covered())))});
        log << "bench: convergence: " << spp << " spp\n";
    }
    return result;
}

void print_path_table(std::ostream& out, const PathBenchResult& r) {
    char line[256];
    out << "Path tracing (Lambert, " << "bounces as given) on " << r.device << "\n";
    std::snprintf(line, sizeof line, "%-10s %-7s %-11s %10s %16s %16s %8s\n", "scene", "BVH", "kernel",
                  "triangles", "kernel paths/s", "reference p/s", "ratio");
    out << line;
    for (const auto& t : r.throughput) {
        std::snprintf(line, sizeof line, "%-10s %-7s %-11s %10llu %16.3g %16.3g %8.1f\n", t.scene.c_str(),
                      t.bvh.c_str(), t.kernel.c_str(), (unsigned long long)t.triangles,
                      t.kernel_paths_per_second, t.reference_paths_per_second,
                      t.kernel_paths_per_second / t.reference_paths_per_second);
        out << line;
    }
    out << "\nSplitting a frame's work (wide BVH), each part timed alone; efficiency = mean / slowest part:\n";
    for (const auto& b : r.balance) {
        auto times = [&](const std::vector<double>& seconds) {
            for (double t : seconds) out << ' ' << int(t * 1e3 + 0.5);
        };
        std::snprintf(line, sizeof line, "%s, %u ways: by pixel bands %.2f (ms:", b.scene.c_str(), b.parts,
                      b.pixel_efficiency);
        out << line;
        times(b.pixel_seconds);
        std::snprintf(line, sizeof line, "), by sample ranges %.2f (ms:", b.sample_efficiency);
        out << line;
        times(b.sample_seconds);
        out << ")\n";
    }
    out << "\nRMSE against the high-sample image (Cornell box), and RMSE x sqrt(N), constant for 1/sqrt(N):\n";
    for (const auto& c : r.convergence) {
        std::snprintf(line, sizeof line, "%8u spp  RMSE %.5f  x sqrt(N) %.4f\n", c.samples, c.rmse,
                      c.rmse * std::sqrt(double(c.samples)));
        out << line;
    }
}

}  // namespace clshade
