// `clshade bench paths`: the stochastic pass's throughput (camera paths/s) on the Cornell box
// and a ~1M-triangle scene beside the scalar double-precision reference in the same run, and
// its error against a high-sample render as samples grow (it should fall as 1/sqrt(N)).
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace clshade {

struct PathBenchOptions {
    uint32_t width = 128, height = 128;
    uint32_t samples = 16;            // per pixel, for the throughput runs
    uint32_t bounces = 5;
    uint32_t spheres_per_side = 10;   // the large scene: this^2 spheres of 9800 triangles
    uint32_t reference_pixels = 256;  // the reference traces this many pixels' paths (it is slow)
    uint32_t convergence_reference_spp = 4096;  // the "truth" of the convergence curve
    std::string device;
};

struct PathThroughput {
    std::string scene, bvh;  // the kernel's BVH layout
    std::string kernel;      // its schedule: megakernel or wavefront (PathKernel)
    uint64_t triangles = 0;
    double kernel_paths_per_second = 0, reference_paths_per_second = 0;
};

// How evenly a frame's work divides among `parts` workers (MPI ranks, devices) when split by
// pixels (bands of the covered pixels, top to bottom) or by samples (contiguous sample
// ranges over every pixel): each part timed alone; efficiency = mean / slowest, the share of
// the workers' time not spent waiting for the slowest part (1 is perfect balance).
struct SplitBalance {
    std::string scene;
    uint32_t parts = 0;
    std::vector<double> pixel_seconds, sample_seconds;
    double pixel_efficiency = 0, sample_efficiency = 0;
};

struct ConvergencePoint {
    uint32_t samples;
    double rmse;
};

struct PathBenchResult {
    std::string device;
    std::vector<PathThroughput> throughput;
    std::vector<SplitBalance> balance;           // each scene split 8 ways, wide BVH
    std::vector<ConvergencePoint> convergence;  // Cornell box, seed 2 against seed 1 at high spp
};

PathBenchResult run_path_benchmark(const PathBenchOptions& options, std::ostream& log);
void print_path_table(std::ostream& out, const PathBenchResult& result);

}  // namespace clshade
