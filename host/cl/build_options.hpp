// Every OpenCL build option clshade uses comes from build_options() of a typed
// configuration, so the accuracy of a kernel is always visible in one place. Fast math is
// a named mode, never the default.
#pragma once

#include <compare>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace clshade {

enum class AccuracyMode {
    Exact,     // IEEE single precision as the device provides it (the default)
    FastMath,  // -cl-fast-relaxed-math: measured, never implied
};

struct BuildConfig {
    AccuracyMode accuracy = AccuracyMode::Exact;
    // -cl-denorms-are-zero: faster on PoCL; results that would be subnormal become 0.
    bool denormals_are_zero = false;
    // Compile-time constants, emitted as -DNAME=VALUE in this order.
    std::vector<std::pair<std::string, int64_t>> defines;

    auto operator<=>(const BuildConfig&) const = default;
};

std::string build_options(const BuildConfig& config);

}  // namespace clshade
