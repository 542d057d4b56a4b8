#include "cl/build_options.hpp"

namespace clshade {

std::string build_options(const BuildConfig& config) {
    // OpenCL C 1.2 is what clshade's kernels are written against; asking for it explicitly
    // keeps an OpenCL 3.0 compiler from accepting features a 1.2 device lacks.
    std::string options = "-cl-std=CL1.2";
    if (config.accuracy == AccuracyMode::FastMath) options += " -cl-fast-relaxed-math";
    if (config.denormals_are_zero) options += " -cl-denorms-are-zero";
    if (config.mad_enable) options += " -cl-mad-enable";
    if (config.no_signed_zeros) options += " -cl-no-signed-zeros";
    for (const auto& [name, value] : config.defines)
        options += " -D" + name + "=" + std::to_string(value);
    return options;
}

}  // namespace clshade
