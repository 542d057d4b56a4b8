// The ray benchmark: rays/s of the BVH kernels (kernels/trace_rays.cl) for camera rays and
// diffuse bounce rays on a Cornell-box-sized scene and a ~1M-triangle scene, beside Embree
// (when its library is present) and the double-precision reference, over the same rays in
// the same run; and the BVH build time of the large scene. Results in docs/PERFORMANCE.md.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace clshade {

struct RayBenchOptions {
    uint32_t width = 512, height = 512;  // camera rays per scene: width x height
    unsigned repeats = 5;                // kernel and Embree timings: median of this many
    std::string device;                  // choose_device() selector
    uint32_t spheres_per_side = 10;      // large scene: this^2 spheres of ~9800 triangles each
    bool reference = true;               // also time the double-precision reference (slow)
    bool build_option_variants = false;  // also time the wide kernel under each optional build flag
};

struct RayBenchCase {
    std::string scene;      // "cornell" or "spheres"
    std::string rays;       // "camera" or "diffuse bounce"
    std::string query;      // "closest" or "any"
    std::string tracer;     // "kernel (<device>)", "embree rtcIntersect1, 1 thread", ...
    size_t ray_count = 0;
    unsigned threads = 0;   // host threads (0: the OpenCL device's own)
    double median_ms = 0;
    size_t hits = 0;        // how many rays hit: a cross-check between tracers
    double mrays_per_s() const { return median_ms > 0 ? double(ray_count) / (median_ms * 1e3) : 0.0; }
};

struct RayBenchResult {
    std::string device;
    std::string embree;             // "Embree 3.x (libembree3.so.3)" or why it was skipped
    size_t large_triangles = 0;
    double build_ms_parallel = 0;   // build_bvh of the large scene, 2 threads at the top
    double build_ms_serial = 0;
    double collapse_ms = 0;         // collapse_bvh of the large scene's BVH to 8 wide
    size_t large_wide_nodes = 0;
    size_t large_wide_children = 0;  // the wide nodes' used slots (leaves and inner children)
    uint32_t large_wide_depth = 0;
    size_t large_nodes = 0;
    uint32_t large_depth = 0;
    double large_sah_cost = 0;
    std::vector<RayBenchCase> cases;
};

// Runs everything, logging progress to `log`. Throws RuntimeError when no OpenCL device
// matches; a missing Embree is reported in `embree`, not thrown.
RayBenchResult run_ray_benchmark(const RayBenchOptions& options, std::ostream& log);

void print_ray_table(std::ostream& out, const RayBenchResult& result);

}  // namespace clshade
