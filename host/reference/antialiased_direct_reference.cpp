#include "reference/antialiased_direct_reference.hpp"

#include <algorithm>
#include <utility>

#include "common/error.hpp"
#include "raster/gbuffer.hpp"
#include "stochastic/sampler.hpp"

namespace clshade {

std::vector<glm::vec2> reference_antialiasing_offsets(uint32_t samples, const PixelFilter& filter) {
    if (samples == 0) throw InputError("antialiasing needs at least one sample per pixel");
    if (samples == 1) return {glm::vec2(0.0f)};
    const std::vector<float> table = filter_inverse_cdf(filter);
    std::vector<glm::vec2> offsets;
    for (uint32_t k = 0; k < samples; ++k) {
        const auto u = sample4(SamplerKind::Sobol, antialiasing_pattern_seed, 0, k, 0, block_camera);
        offsets.emplace_back(float(filter_table_offset(table, u[0])), float(filter_table_offset(table, u[1])));
    }
    return offsets;
}

ReferenceFrame reference_direct_antialiased(const Scene& scene, const Camera& camera, uint32_t width,
                                            uint32_t height, const LightingSettings& settings,
                                            const Bvh* occluders, uint32_t samples, const PixelFilter& filter,
                                            unsigned threads) {
    const std::vector<glm::vec2> offsets = reference_antialiasing_offsets(samples, filter);
    const size_t pixels = size_t(width) * height;
    std::vector<double> colour(pixels * 4, 0.0), error(pixels, 0.0), texture_error(pixels, 0.0);
    std::vector<float> normal_error(pixels, 0.0f);  // the largest of the samples'
    for (const glm::vec2& offset : offsets) {
        RasterOptions options;
        options.threads = threads;
        options.subpixel_offset = offset;
        options.footprint_scale = antialiasing_footprint_scale(uint32_t(offsets.size()));
        const GBuffer g = rasterize(scene, camera, width, height, options);
        const ReferenceFrame frame =
            reference_direct_lighting(scene, camera, g, settings, threads, occluders);
        for (size_t i = 0; i < colour.size(); ++i) colour[i] += frame.image.rgba[i];
        for (size_t p = 0; p < pixels; ++p) error[p] += frame.error_scale[p];
        for (size_t p = 0; p < pixels; ++p) texture_error[p] += frame.texture_error[p];
        for (size_t p = 0; p < pixels; ++p)
            normal_error[p] = std::max(normal_error[p], frame.normal_error[p]);
    }
    ReferenceFrame mean{Image(width, height), std::vector<float>(pixels), std::vector<float>(pixels),
                        std::move(normal_error)};
    const double n = double(offsets.size());
    for (size_t i = 0; i < colour.size(); ++i) mean.image.rgba[i] = float(colour[i] / n);
    for (size_t p = 0; p < pixels; ++p) mean.error_scale[p] = float(error[p] / n);
    for (size_t p = 0; p < pixels; ++p) mean.texture_error[p] = float(texture_error[p] / n);
    return mean;
}

}  // namespace clshade
