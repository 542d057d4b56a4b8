// Kernel output against the double-precision reference, pixel by pixel, with a per-pixel
// error bound derived from float rounding (the constants below say why they are that size).
#pragma once

#include <cfloat>
#include <functional>
#include <string>

#include "image/image.hpp"
#include "passes/direct_lighting.hpp"
#include "reference/direct_lighting_reference.hpp"

namespace clshade::test {

// Relative error a float kernel may make in a pixel's value: up to ~40 roundings of 2^-24
// (6e-8) each — products, sums over up to 32 lights, and exp/log1p at <= 3 ulp whose error
// the lobe passes on at most |y| e^-|y| <= 1/e times — is 2.4e-6; 4x margin.
constexpr double lighting_relative_tolerance = 1e-5;
// Absolute error per unit of ShadedPoint::error_scale: a float-normalised vector is off by a
// few ulp of 1 in direction, and so is a dot product of two of them (~8 roundings of 6e-8,
// 5e-7); 2x margin. The reference folds the lobe's amplification into error_scale.
constexpr double lighting_direction_tolerance = 1e-6;
// Devices without denormals flush values below FLT_MIN to zero (OpenCL allows it).
constexpr double lighting_subnormal_floor = FLT_MIN;

struct LightingComparison {
    size_t values = 0;           // channel values compared
    size_t over_tolerance = 0;   // values outside the bound
    size_t non_finite = 0;       // NaN or inf in the kernel's image
    double worst_ratio = 0;      // max |kernel - reference| / bound
    double max_relative = 0;     // max |kernel - reference| / |reference| where reference >= 1e-3 x frame max
    size_t worst_index = 0;      // float index of the worst value
    std::string describe() const;
};

LightingComparison compare_lighting(const Image& kernel, const ReferenceFrame& reference);

// The direct pass with `settings` on `compute` against its double-precision reference on the
// same G-buffer `g` (uploaded as `dg`, the scene as `ds`): expects every value within the
// bound and none NaN or infinite (reported with the caller's SCOPED_TRACE). Returns the
// reference and the comparison, for checks of the caller's own.
struct DirectPassCheck {
    ReferenceFrame reference;
    LightingComparison comparison;
};
DirectPassCheck expect_direct_pass_matches_reference(ComputeContext& compute, const Scene& s,
                                                     const DeviceScene& ds, const DeviceGBuffer& dg,
                                                     const GBuffer& g, const LightingSettings& settings);

// Calls `check` with `base` set to each lighting model and normalisation in turn, every pair
// once, each under a SCOPED_TRACE that names it.
void for_every_model_and_normalization(const LightingSettings& base,
                                       const std::function<void(LightingSettings)>& check);

}  // namespace clshade::test
