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
    // Optimisation options OpenCL defines as changing results only in documented ways; each
    // is measured (clshade bench rays --build-options) before anything turns it on.
    // -cl-denorms-are-zero: results that would be subnormal become 0.
    bool denormals_are_zero = false;
    // -cl-mad-enable: a * b + c may be computed with reduced accuracy (on PoCL: one fma).
    bool mad_enable = false;
    // -cl-no-signed-zeros: the sign of a zero result may be wrong.
    bool no_signed_zeros = false;
    // Compile-time constants, emitted as -DNAME=VALUE in this order.
    std::vector<std::pair<std::string, int64_t>> defines;

    auto operator<=>(const BuildConfig&) const = default;
};

std::string build_options(const BuildConfig& config);

}  // namespace clshade
