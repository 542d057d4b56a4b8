// Scalar, double-precision reference for the stochastic pass: the estimator of
// kernels/path_trace.cl (docs/PATH_TRACING.md) with its own sampling, shading and
// intersection code (reference_closest_hit / reference_any_hit), drawing the same Philox
// numbers, so kernel and reference can be compared sample for sample.
#pragma once

#include <vector>

#include "image/image.hpp"
#include "stochastic/trace_settings.hpp"
#include "raster/gbuffer.hpp"
#include "scene/scene.hpp"

namespace clshade {

struct ReferencePathFrame {
    Image mean;                    // per-pixel mean over the samples, alpha the coverage (0 where unsampled)
    Image variance;                // per-pixel variance of one sample
};

// Samples [first_sample, first_sample + samples) of every covered pixel (with a pixel
// filter in the settings: of every pixel of the G-buffer's frame, by camera rays), on
// `threads` threads (0: all cores).
ReferencePathFrame reference_path_trace(const Scene& scene, const TraceScene& trace, const Camera& camera,
                                        const GBuffer& gbuffer, const PathTraceSettings& settings,
                                        uint32_t first_sample, uint32_t samples, unsigned threads = 0);

// One sample's radiance at covered pixel i of the G-buffer (its pixel-centre first hit).
glm::dvec3 reference_path_sample(const Scene& scene, const TraceScene& trace, const Camera& camera,
                                 const GBuffer& gbuffer, const PathTraceSettings& settings, size_t i,
                                 uint32_t sample);

}  // namespace clshade
