#include "passes/antialiased_direct.hpp"

#include <algorithm>
#include <string>

#include "common/error.hpp"
#include "passes/device_gbuffer.hpp"
#include "passes/direct_lighting.hpp"
#include "raster/gbuffer.hpp"
#include "stochastic/sampler.hpp"

namespace clshade {

void validate_antialiasing(uint32_t samples, const PixelFilter& filter) {
    if (samples < 1 || samples > max_antialiasing_samples)
        throw InputError("--aa must be 1 to " + std::to_string(max_antialiasing_samples) +
                         " samples per pixel, not " + std::to_string(samples));
    validate_filter(filter);
}

std::vector<glm::vec2> antialiasing_offsets(uint32_t samples, const PixelFilter& filter) {
    validate_antialiasing(samples, filter);
    if (samples == 1) return {glm::vec2(0.0f)};
    const std::vector<float> table = filter_inverse_cdf(filter);
    const uint32_t key = sobol::decision_key(antialiasing_pattern_seed, 0, 0, uint32_t(sobol::Decision::Camera));
    std::vector<glm::vec2> offsets(samples);
    for (uint32_t k = 0; k < samples; ++k) {
        const auto w = sobol::word_2d(key, k);
        offsets[k] =
            glm::vec2(float(filter_table_offset(table, u01(w[0]))), float(filter_table_offset(table, u01(w[1]))));
    }
    return offsets;
}

Image render_direct_antialiased(ComputeContext& compute, const Scene& scene, const Camera& camera,
                                uint32_t width, uint32_t height, const LightingSettings& settings,
                                const Bvh* occluders, uint32_t samples, const PixelFilter& filter,
                                unsigned raster_threads) {
    const std::vector<glm::vec2> offsets = antialiasing_offsets(samples, filter);
    // Before the first rasterisation rather than in the first sample's enqueue.
    if (settings.shadows && !occluders)
        throw RuntimeError("antialiased shadows need the scene's BVH (occluders)");
    const DeviceScene device_scene = upload_scene(compute, scene, camera, occluders, settings.texels);
    // Every sample's enqueue finds this program in the context's cache.
    build_direct_lighting(compute, device_scene, settings);

    auto rasterize_sample = [&](glm::vec2 offset) {
        RasterOptions options;
        options.threads = raster_threads;
        options.subpixel_offset = offset;
        options.footprint_scale = antialiasing_footprint_scale(uint32_t(offsets.size()));
        return upload_gbuffer(compute, rasterize(scene, camera, width, height, options));
    };
    if (samples == 1)  // nothing to average: the plain pass itself
        return render_direct_lighting(compute, device_scene, rasterize_sample(offsets[0]), settings);

    // Every sample's pass writes one kept image (not a new one each, whose pages would be
    // mapped and zeroed again); each pass fills what its G-buffer does not cover.
    const cl::Buffer image =
        allocate_image(compute, width, height, settings.background, /*every_pixel_covered=*/true);
    auto shade = [&](glm::vec2 offset) {
        const DeviceGBuffer g = rasterize_sample(offset);
        enqueue_direct_lighting_into(compute, device_scene, g, settings, image);
        return read_back_image(compute, image, width, height);  // blocking: g outlives the pass
    };

    // Sums in double, so that the mean's only noticeable rounding is the final one to float.
    std::vector<double> sum(size_t(width) * height * 4, 0.0);
    for (const glm::vec2& offset : offsets) {
        const Image sample = shade(offset);
        for (size_t i = 0; i < sum.size(); ++i) sum[i] += double(sample.rgba[i]);
    }
    Image mean(width, height);
    for (size_t i = 0; i < sum.size(); ++i) mean.rgba[i] = float(sum[i] / double(samples));
    return mean;
}

}  // namespace clshade
