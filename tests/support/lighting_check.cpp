#include "support/lighting_check.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace clshade::test {

LightingComparison compare_lighting(const Image& kernel, const ReferenceFrame& reference) {
    LightingComparison result;
    const auto& r = reference.image.rgba;
    float frame_max = 0;
    for (size_t i = 0; i < r.size(); ++i)
        if (i % 4 != 3) frame_max = std::max(frame_max, std::fabs(r[i]));
    for (size_t i = 0; i < r.size(); ++i) {
        const double k = kernel.rgba[i], ref = r[i];
        ++result.values;
        if (!std::isfinite(k)) {
            ++result.non_finite;
            continue;
        }
        const double bound = lighting_relative_tolerance * std::fabs(ref) +
                             lighting_direction_tolerance * reference.error_scale[i / 4] +
                             reference.texture_error[i / 4] + lighting_subnormal_floor;
        const double error = std::fabs(k - ref);
        if (error > bound) ++result.over_tolerance;
        if (error / bound > result.worst_ratio) {
            result.worst_ratio = error / bound;
            result.worst_index = i;
        }
        if (std::fabs(ref) >= 1e-3 * frame_max && ref != 0)
            result.max_relative = std::max(result.max_relative, error / std::fabs(ref));
    }
    return result;
}

std::string LightingComparison::describe() const {
    std::ostringstream out;
    out << over_tolerance << " of " << values << " values over the bound, " << non_finite
        << " non-finite; worst error/bound " << worst_ratio << " at pixel " << worst_index / 4 << " channel "
        << worst_index % 4 << "; max relative error " << max_relative;
    return out.str();
}

DirectPassCheck expect_direct_pass_matches_reference(ComputeContext& compute, const Scene& s,
                                                     const DeviceScene& ds, const DeviceGBuffer& dg,
                                                     const GBuffer& g, const LightingSettings& settings) {
    const Image kernel = render_direct_lighting(compute, ds, dg, settings);
    DirectPassCheck check{reference_direct_lighting(s, s.camera, g, settings), {}};
    check.comparison = compare_lighting(kernel, check.reference);
    EXPECT_EQ(check.comparison.over_tolerance, 0u) << check.comparison.describe();
    EXPECT_EQ(check.comparison.non_finite, 0u) << check.comparison.describe();
    return check;
}

void for_every_model_and_normalization(const LightingSettings& base,
                                       const std::function<void(LightingSettings)>& check) {
    for (LightingModel model : {LightingModel::Lambert, LightingModel::Phong, LightingModel::BlinnPhong})
        for (Normalization normalization : {Normalization::Classic, Normalization::Physical}) {
            SCOPED_TRACE(to_string(model) + ", " + to_string(normalization));
            LightingSettings settings = base;
            settings.model = model;
            settings.normalization = normalization;
            check(settings);
        }
}

}  // namespace clshade::test
