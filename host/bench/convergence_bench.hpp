// `clshade bench convergence`: time against error for the stochastic pass. For each scene,
// a long render is the truth; then each mode (independent or Sobol'
// samples, uniform or adaptive sampling; antialiasing on in all) renders progressively and
// its RMSE against the truth is measured after every pass (off the clock), giving RMSE
// against wall-clock time and the time each mode needs to reach given RMSEs.
#pragma once

#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

namespace clshade {

struct ConvergenceBenchOptions {
    uint32_t width = 256, height = 256;
    uint32_t bounces = 5;
    uint32_t truth_spp = 4096;          // the truth: Sobol' samples in two halves, its own error subtracted
    double seconds_per_mode = 60;       // each mode renders this long at most
    double noise_threshold = 0.02;      // adaptive modes
    std::vector<double> targets{0.005, 0.002};  // RMSEs whose times are reported
    std::vector<std::string> scenes{"cornell", "glossy"};
    std::string device;
};

struct ConvergenceSample {
    double seconds, rmse;
    uint32_t samples;  // of the live pixels
    size_t live;
};

struct ConvergenceMode {
    std::string scene, sampler;
    bool adaptive = false;
    std::vector<ConvergenceSample> curve;
    std::vector<double> seconds_to_target;  // per target (extrapolated where not reached)
    std::vector<bool> extrapolated;         // per target: not reached in seconds_per_mode
    // Uniform modes: the exponent k of RMSE ~ spp^k, fitted (least squares in log-log) to the
    // points from 16 samples on whose RMSE is over twice the truth's own; -0.5 is plain Monte
    // Carlo. NaN for adaptive modes and for too few points.
    double rmse_spp_slope = 0;
};

struct ConvergenceBenchResult {
    std::string device;
    ConvergenceBenchOptions options;
    std::vector<ConvergenceMode> modes;
    std::vector<double> truth_noise;  // per scene: the truth's own RMSE, estimated
};

ConvergenceBenchResult run_convergence_benchmark(const ConvergenceBenchOptions& options, std::ostream& log);
void print_convergence_table(std::ostream& out, const ConvergenceBenchResult& result);
void write_convergence_json(const std::filesystem::path& path, const ConvergenceBenchResult& result,
                            const std::string& command);

}  // namespace clshade
