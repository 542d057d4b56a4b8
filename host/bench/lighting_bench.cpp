#include "bench/lighting_bench.hpp"

#include <algorithm>
#include <array>
#include <filesystem>

#include "bench/bench_scene.hpp"
#include "bench/copy_pass.hpp"
#include "cl/compute_context.hpp"
#include "common/error.hpp"
#include "passes/device_gbuffer.hpp"
#include "passes/direct_lighting.hpp"
#include "raster/gbuffer.hpp"
#include "reference/direct_lighting_reference.hpp"

namespace clshade {

namespace {

constexpr unsigned light_counts[] = {1, 4, 16};
constexpr LightingModel models[] = {LightingModel::Lambert, LightingModel::Phong, LightingModel::BlinnPhong};
constexpr Shading shadings[] = {Shading::Fragment, Shading::Vertex};
constexpr PowerForm power_forms[] = {PowerForm::Exp1p, PowerForm::Polynomial, PowerForm::Powr, PowerForm::Pow,
                                     PowerForm::Exp2Log2};
constexpr unsigned power_form_lights = 4;
constexpr unsigned lamp_counts[] = {64, 256};

// What every measurement of one light count shares.
struct Frame {
    ComputeContext& compute;
    const Scene& scene;
    const GBuffer& gbuffer;
    const DeviceGBuffer& device_gbuffer;
    const DeviceScene& device_scene;
    unsigned repeats;
    const cl::Buffer& copy_image;  // the copy baseline's kept image
};

void finish(ComputeContext& compute) {
    with_cl_errors([&] { compute.queue().finish(); });
}

std::string describe(const LightingSettings& s, unsigned lights) {
    std::string text = to_string(s.model) + ", " + std::to_string(lights) + (lights == 1 ? " light, " : " lights, ") +
                       to_string(s.shading);
    if (s.power != PowerForm::Exp1p) text += ", " + to_string(s.power);
    if (s.accuracy == AccuracyMode::FastMath) text += ", fast math";
    return text;
}

constexpr float bench_background[4] = {0, 0, 0, 0};

// An image of the frame's size with every page already written, as a kept image is after its
// first pass.
cl::Buffer allocate_kept_image(ComputeContext& compute, const DeviceGBuffer& g) {
    return allocate_image(compute, g.width, g.height, bench_background);
}

// The copy as the timed passes run (enqueue_direct_lighting_into): into a kept image, filled
// with the background only where some pixel is not covered (the pass skips the fill of a fully
// covered frame, as the benchmark scene's is), then the kernel.
void copy_as_the_pass(ComputeContext& compute, const DeviceGBuffer& g, const cl::Buffer& image) {
    reuse_pass_image(compute, image, g, bench_background);
    enqueue_copy_gbuffer(compute, g, image);
    finish(compute);
}

// The copy into a new image each time, as a single render's pass (enqueue_direct_lighting)
// writes one: with the floor, it tells what the new image's pages cost.
void measure_copy_new_image(ComputeContext& compute, const DeviceGBuffer& g, const cl::Buffer& kept,
                            unsigned repeats, LightingBenchResult& r) {
    enqueue_copy_gbuffer(compute, g, kept);  // builds the program and compiles the work-group
    finish(compute);
    r.copy_new_image = time_repeats(repeats, [&] {
        cl::Buffer image = allocate_pass_image(compute, g, bench_background);
        enqueue_copy_gbuffer(compute, g, image);
        finish(compute);
    });
}

// Work-items of the warm-up launch: PoCL compiles a kernel's work-group function on its first
// launch with a given local size, whatever the global size, so a few work-groups trigger it
// as well as a whole frame (which would take seconds at 16 lights).
constexpr uint32_t warm_up_items = 1024;

// One case being measured: its settings, its samples so far, the image of its last launch.
struct Trial {
    LightingSettings settings;
    LightingCase result;
    cl::Buffer image;
};

// Prepares a case as a caller runs the pass: the program is built and one (small) launch
// done first, so neither the build nor PoCL's work-group compile is timed; the case's kept
// image is allocated and written.
Trial prepare(const Frame& f, const LightingSettings& settings, unsigned lights) {
    Trial t;
    t.settings = settings;
    t.result.model = settings.model;
    t.result.shading = settings.shading;
    t.result.power = settings.power;
    t.result.accuracy = settings.accuracy;
    t.result.specialized = settings.specialize;
    t.result.culled = settings.cull_lights;
    t.result.lights = lights;
    if (settings.shading == Shading::Fragment) t.result.lanes = fragment_lanes(f.compute, settings);
    build_direct_lighting(f.compute, f.device_scene, settings);
    DeviceGBuffer warm_up = f.device_gbuffer;
    warm_up.count = std::min(warm_up.count, warm_up_items);
    t.image = allocate_kept_image(f.compute, f.device_gbuffer);
    enqueue_direct_lighting_into(f.compute, f.device_scene, warm_up, settings, t.image);
    finish(f.compute);
    return t;
}

// One repeat: the copy baseline, then the pass, back to back, so that both see the same
// load on a shared machine and their ratio means something even when absolute times drift.
// Both write kept images: with a new one each time, glibc hands some passes recycled pages
// and others fresh ones, 6-7 ms dearer at 1080p, at random (docs/PERFORMANCE.md, "Kept images").
void sample(const Frame& f, Trial& t) {
    add_sample(t.result.copy, [&] { copy_as_the_pass(f.compute, f.device_gbuffer, f.copy_image); });
    add_sample(t.result.kernel, [&] {
        enqueue_direct_lighting_into(f.compute, f.device_scene, f.device_gbuffer, t.settings, t.image);
        finish(f.compute);
    });
}

// Medians, and the last frame read back for the error.
Image conclude(const Frame& f, Trial& t) {
    t.result.copy.median_ms = median(t.result.copy.samples_ms);
    t.result.kernel.median_ms = median(t.result.kernel.samples_ms);
    return read_back_image(f.compute, t.image, f.gbuffer.width, f.gbuffer.height);
}

Image time_reference(const Frame& f, const LightingSettings& settings, unsigned repeats, LightingCase& c) {
    Image image;
    c.reference = time_repeats(repeats, [&] {
        image = reference_direct_lighting(f.scene, f.scene.camera, f.gbuffer, settings).image;
    });
    return image;
}

// Every model and shading at this light count; with power_form_lights also the power forms
// and fast math, against the blinn-phong fragment reference computed here anyway.
void measure_light_count(const Frame& f, unsigned lights, unsigned reference_repeats, std::ostream& progress,
                         LightingBenchResult& r) {
    Image blinn_phong_reference;
    for (LightingModel model : models)
        for (Shading shading : shadings) {
            LightingSettings settings;
            settings.model = model;
            settings.shading = shading;
            progress << "bench: " << describe(settings, lights) << " ..." << std::endl;
            Trial trial = prepare(f, settings, lights);
            for (unsigned k = 0; k < f.repeats; ++k) sample(f, trial);
            const Image kernel_image = conclude(f, trial);
            LightingCase& c = trial.result;
            progress << "bench: " << describe(settings, lights) << ", reference ..." << std::endl;
            Image reference = time_reference(f, settings, reference_repeats, c);
            c.error = frame_error(kernel_image, reference, f.gbuffer.pixel);
            r.cases.push_back(c);
            if (model == LightingModel::BlinnPhong && shading == Shading::Fragment)
                blinn_phong_reference = std::move(reference);
        }
    if (lights != power_form_lights) return;

    std::vector<LightingSettings> variants;
    for (PowerForm power : power_forms) {
        LightingSettings s;
        s.power = power;
        variants.push_back(s);
    }
    LightingSettings fast;  // the default power form, built with -cl-fast-relaxed-math
    fast.accuracy = AccuracyMode::FastMath;
    variants.push_back(fast);
    // Round robin over the variants, repeat by repeat: they are compared with each other, so
    // each should see the same drift in the machine's load.
    progress << "bench: blinn-phong, " << lights << " lights: power forms and fast math ..." << std::endl;
    std::vector<Trial> trials;
    for (const auto& settings : variants) trials.push_back(prepare(f, settings, lights));
    for (unsigned k = 0; k < f.repeats; ++k)
        for (auto& trial : trials) sample(f, trial);
    for (auto& trial : trials) {
        const Image kernel_image = conclude(f, trial);
        trial.result.error = frame_error(kernel_image, blinn_phong_reference, f.gbuffer.pixel);
        r.power_forms.push_back(trial.result);
    }
    r.layouts = measure_gbuffer_layouts(f.compute, f.scene, f.device_scene, f.gbuffer, f.device_gbuffer,
                                        blinn_phong_reference, LightingSettings{}, f.repeats, progress);
}

// What compiling out absent features saves: the scene made matte under point lights only,
// Blinn-Phong fragment shading built for that, and built with everything in, round robin.
void measure_skips(const Frame& f, std::ostream& progress, LightingBenchResult& r) {
    progress << "bench: skips: matte scene, 4 point lights, specialised and generic ..." << std::endl;
    std::vector<Trial> trials;
    for (bool specialize : {true, false}) {
        LightingSettings s;
        s.specialize = specialize;
        trials.push_back(prepare(f, s, unsigned(f.scene.lights.size())));
    }
    for (unsigned k = 0; k < f.repeats; ++k)
        for (auto& trial : trials) sample(f, trial);
    const Image reference = reference_direct_lighting(f.scene, f.scene.camera, f.gbuffer, trials[0].settings).image;
    for (auto& trial : trials) {
        const Image kernel_image = conclude(f, trial);
        trial.result.error = frame_error(kernel_image, reference, f.gbuffer.pixel);
        r.skips.push_back(trial.result);
    }
}

// Every group of cases a run measures, so that what runs over all of them misses none.
std::array<const std::vector<LightingCase>*, 5> case_groups(const LightingBenchResult& r) {
    return {&r.cases, &r.power_forms, &r.skips, &r.culling, &r.lanes};
}

// The copy baseline over every case's samples.
void finish_copy_timing(LightingBenchResult& r) {
    for (const auto* cases : case_groups(r))
        for (const auto& c : *cases) {
            r.copy.samples_ms.insert(r.copy.samples_ms.end(), c.copy.samples_ms.begin(), c.copy.samples_ms.end());
            r.copy.cpu_ms.insert(r.copy.cpu_ms.end(), c.copy.cpu_ms.begin(), c.copy.cpu_ms.end());
        }
    r.copy.median_ms = median(r.copy.samples_ms);
}

// Samples the trials round robin, repeat by repeat, so that each sees the same drift in the
// machine's load, and returns each one's last frame.
std::vector<Image> sample_round_robin(const Frame& f, std::vector<Trial>& trials) {
    for (unsigned k = 0; k < f.repeats; ++k)
        for (auto& trial : trials) sample(f, trial);
    std::vector<Image> images;
    for (auto& trial : trials) images.push_back(conclude(f, trial));
    return images;
}

// What light culling saves under many ranged lamps: Blinn-Phong fragment shading culled and
// not, round robin; both against the reference, and against each other bit for bit.
void measure_culling(const Frame& f, std::ostream& progress, LightingBenchResult& r) {
    const auto lamps = unsigned(f.scene.lights.size());
    progress << "bench: culling: " << lamps << " ranged lamps, culled and not ..." << std::endl;
    std::vector<Trial> trials;
    for (bool cull : {true, false}) {
        LightingSettings s;
        s.cull_lights = cull;
        trials.push_back(prepare(f, s, lamps));
    }
    const std::vector<Image> images = sample_round_robin(f, trials);
    progress << "bench: culling: " << lamps << " lamps, reference ..." << std::endl;
    const Image reference = reference_direct_lighting(f.scene, f.scene.camera, f.gbuffer, trials[0].settings).image;
    const bool same = same_bits(images[0], images[1]);
    for (size_t i = 0; i < trials.size(); ++i) {
        trials[i].result.error = frame_error(images[i], reference, f.gbuffer.pixel);
        trials[i].result.same_as_partner = same;
        r.culling.push_back(trials[i].result);
    }
}

// The fragment kernel in 8 lanes and in 16 (LightingSettings::fragment_lanes), round robin, and
// whether the two images are the same to the bit (each lane computes the same either way). Their
// error against the reference is the main table's, at the device's width.
void measure_lanes(const Frame& f, std::ostream& progress, LightingBenchResult& r) {
    const auto lights = unsigned(f.scene.lights.size());
    progress << "bench: lanes: blinn-phong, " << lights << " lights, 8 and 16 lanes ..." << std::endl;
    std::vector<Trial> trials;
    for (unsigned lanes : {8u, 16u}) {
        LightingSettings s;
        s.fragment_lanes = lanes;
        trials.push_back(prepare(f, s, lights));
    }
    const std::vector<Image> images = sample_round_robin(f, trials);
    const bool same = same_bits(images[0], images[1]);
    for (auto& trial : trials) {
        trial.result.same_as_partner = same;
        r.lanes.push_back(trial.result);
    }
}

}  // namespace

double mpixels_per_s(size_t covered, double ms) { return ms > 0 ? double(covered) / (ms * 1e3) : 0; }

BusyCpus busy_cpus(const LightingBenchResult& r) {
    std::vector<double> busy;
    auto add = [&busy](const Timing& t) {
        for (size_t i = 0; i < std::min(t.cpu_ms.size(), t.samples_ms.size()); ++i)
            if (t.samples_ms[i] > 0) busy.push_back(t.cpu_ms[i] / t.samples_ms[i]);
    };
    for (const auto* cases : case_groups(r))
        for (const auto& c : *cases) {
            add(c.copy);
            add(c.kernel);
        }
    BusyCpus b;
    b.launches = busy.size();
    if (busy.empty()) return b;
    const double half = 0.5 * r.compute_units;
    b.below_half = size_t(std::count_if(busy.begin(), busy.end(), [half](double x) { return x < half; }));
    b.lowest = *std::min_element(busy.begin(), busy.end());
    b.median = median(std::move(busy));
    return b;
}

LightingBenchResult run_lighting_bench(const LightingBenchOptions& o, std::ostream& progress) {
    if (o.repeats == 0 || o.reference_repeats == 0) throw InputError("bench: repeats must be at least 1");
    LightingBenchResult r;
    r.width = o.width, r.height = o.height;
    r.repeats = o.repeats, r.reference_repeats = o.reference_repeats;

    BenchScene bench;
    if (o.scene.empty()) {
        bench = bench_scene();
        r.scene = "procedural: ground plane and 9 x 6 UV spheres";
    } else {
        bench.scene = load_scene(std::filesystem::path(o.scene));
        bench.focus_min = bench.scene.bounds_min;
        bench.focus_max = bench.scene.bounds_max;
        r.scene = o.scene;
    }
    Scene& scene = bench.scene;
    r.triangles = scene.triangles.size();

    ComputeContext compute(choose_device(o.device));
    r.device = compute.info().platform + ": " + compute.info().name;
    r.compute_units = compute.info().compute_units;
    progress << "bench: rasterizing " << r.triangles << " triangles at " << o.width << "x" << o.height << " ..."
             << std::endl;
    const GBuffer gbuffer = rasterize(scene, scene.camera, o.width, o.height);
    r.covered = gbuffer.covered();
    if (r.covered == 0) throw InputError("the scene covers no pixel of the frame: nothing to benchmark");
    const DeviceGBuffer device_gbuffer = upload_gbuffer(compute, gbuffer);
    finish(compute);

    progress << "bench: copy kernel (bandwidth floor) ..." << std::endl;
    const cl::Buffer copy_image = allocate_kept_image(compute, device_gbuffer);
    measure_copy_new_image(compute, device_gbuffer, copy_image, o.repeats, r);

    for (unsigned lamps : lamp_counts) {
        Scene lit = scene;
        lit.lights = bench_lamps(lamps, scene.bounds_min, scene.bounds_max);
        const DeviceScene device_scene = upload_scene(compute, lit, lit.camera);
        measure_culling({compute, lit, gbuffer, device_gbuffer, device_scene, o.repeats, copy_image},
                        progress, r);
        if (lamps == lamp_counts[std::size(lamp_counts) - 1])
            measure_lanes({compute, lit, gbuffer, device_gbuffer, device_scene, o.repeats, copy_image},
                          progress, r);
    }
    if (o.culling_only) {
        finish_copy_timing(r);
        return r;
    }
    for (unsigned lights : light_counts) {
        scene.lights = bench_lights(lights, bench.focus_min, bench.focus_max);
        const DeviceScene device_scene = upload_scene(compute, scene, scene.camera);
        const Frame frame{compute, scene, gbuffer, device_gbuffer, device_scene, o.repeats, copy_image};
        measure_light_count(frame, lights, o.reference_repeats, progress, r);
        if (lights == 1 || lights == 16) measure_lanes(frame, progress, r);
    }
    {
        Scene matte = scene;
        for (auto& m : matte.materials) m.ks = glm::vec3(0.0f);
        matte.ambient = glm::vec3(0.0f);
        matte.lights = bench_lights(4, bench.focus_min, bench.focus_max);
        for (auto& light : matte.lights) light.type = LightType::Point;
        const DeviceScene device_scene = upload_scene(compute, matte, matte.camera);
        measure_skips({compute, matte, gbuffer, device_gbuffer, device_scene, o.repeats, copy_image},
                      progress, r);
    }
    finish_copy_timing(r);
    return r;
}

}  // namespace clshade
