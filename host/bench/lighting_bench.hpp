// `clshade bench lighting`: throughput of the direct-lighting pass for every model, light
// count and shading, and time against error for the specular power's forms and fast math,
// beside two baselines measured in the same run on the same G-buffer: the copy kernel (the
// bandwidth floor) and the scalar double-precision reference.
#pragma once

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "bench/bench_timing.hpp"
#include "bench/frame_error.hpp"
#include "bench/gbuffer_layouts.hpp"
#include "cl/build_options.hpp"
#include "passes/lighting_settings.hpp"

namespace clshade {

struct LightingBenchOptions {
    uint32_t width = 1920, height = 1080;
    unsigned repeats = 5;            // kernel and copy timings: median of this many
    unsigned reference_repeats = 1;  // the reference takes seconds a frame
    std::string device;              // choose_device() selector
    std::string scene;               // glTF file; empty: bench_scene()
    bool culling_only = false;       // only the copy baseline and the light-culling rows
};

struct LightingCase {
    LightingModel model = LightingModel::BlinnPhong;
    Shading shading = Shading::Fragment;
    PowerForm power = PowerForm::Exp1p;
    AccuracyMode accuracy = AccuracyMode::Exact;
    bool specialized = true;         // built for the scene's FeatureSet (else every feature in)
    bool culled = true;              // light culling on (LightingSettings::cull_lights)
    unsigned lights = 0;
    Timing kernel;                   // enqueue_direct_lighting_into a kept image + finish
    Timing copy;                     // the copy as the pass, each sample just before a kernel one
    std::optional<Timing> reference; // reference_direct_lighting on all cores
    std::optional<FrameError> error; // kernel against that reference
    // Culling and lanes rows: whether this row's image equals its partner row's (culled / not;
    // 8 / 16 lanes) to the bit.
    std::optional<bool> same_as_partner;
    unsigned lanes = 0;  // the fragment kernel's (fragment_lanes()); 0 for vertex shading
};

struct LightingBenchResult {
    std::string device, scene;
    uint32_t width = 0, height = 0;
    size_t covered = 0, triangles = 0;
    unsigned repeats = 0, reference_repeats = 0;
    unsigned compute_units = 0;  // the device's
    Timing copy;            // the copy as the pass runs: kept image, fill if the pass fills (all samples)
    Timing copy_new_image;  // the copy into a new image each time, as a single render's pass
    std::vector<LightingCase> cases;        // every model x light count x shading, default power
    std::vector<LightingCase> power_forms;  // blinn-phong, 4 lights, fragment: each form, then fast math
    // blinn-phong, fragment, on the scene made matte (k_s = 0) under 4 point lights and no
    // ambient: built for that scene's FeatureSet, then with every feature built in.
    std::vector<LightingCase> skips;
    // blinn-phong, fragment, under bench_lamps(n) for n in 64, 256: culled, then every light
    // evaluated everywhere, for each n.
    std::vector<LightingCase> culling;
    // blinn-phong, fragment, with 1 and 16 lights and under bench_lamps(256): the fragment
    // kernel in 8 lanes, then in 16, for each.
    std::vector<LightingCase> lanes;
    // Candidate smaller G-buffers (gbuffer_layouts.hpp): their copies, and the error of the
    // blinn-phong fragment pass at 4 lights on what each decodes to.
    std::vector<GBufferLayoutCase> layouts;
};

// Measures everything; writes one progress line per step to `progress`.
LightingBenchResult run_lighting_bench(const LightingBenchOptions& options, std::ostream& progress);

// Megapixels per second over the covered pixels.
double mpixels_per_s(size_t covered, double ms);

// How many CPUs the run's timed copies and passes kept busy: each launch's processor time over
// its wall time (Timing::cpu_ms). On PoCL's CPU device Linux sometimes runs all the worker
// threads on one CPU for a while, and such launches read about 1 (docs/PERFORMANCE.md, "CPUs
// busy per launch, and PoCL's workers pinned").
struct BusyCpus {
    size_t launches = 0;    // with a processor time measured
    size_t below_half = 0;  // busy fewer than half of the device's compute units
    double median = 0, lowest = 0;
};
BusyCpus busy_cpus(const LightingBenchResult& r);

}  // namespace clshade
