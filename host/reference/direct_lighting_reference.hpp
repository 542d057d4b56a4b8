// Scalar, double-precision reference for the direct-lighting pass. It has its own loop and
// its own math (nothing shared with kernels/lighting.h but the guards' definitions in
// docs/LIGHTING.md), so a bug in the kernel cannot hide in code both use.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "bvh/bvh.hpp"
#include "image/image.hpp"
#include "passes/lighting_settings.hpp"
#include "raster/gbuffer.hpp"
#include "scene/scene.hpp"

namespace clshade {

struct ShadedPoint {
    glm::dvec3 colour{0.0};
    // How large a float kernel's rounding error can be, apart from a relative error of the
    // colour itself: each term's magnitude before the cosine and lobe that float computes
    // from unit vectors (an absolute error of ~1e-7 each), with the specular terms weighted
    // by how much the lobe amplifies a direction error: about 0.61 sqrt(n) (the largest
    // n sqrt(2d) exp(-n d) over the deviation d), and 2/|L + V| for the half vector.
    glm::dvec3 error_scale{0.0};
};

// Where the viewer is: at `eye`, or, for an orthographic camera, in the direction
// `to_viewer` (unit) from every point.
struct Viewer {
    glm::dvec3 eye{0.0};
    bool orthographic = false;
    glm::dvec3 to_viewer{0.0, 0.0, 1.0};
};
// The camera's viewer, in double from its view matrix.
Viewer viewer_of(const Camera& camera);

// Outgoing light at one point: P position, N shading normal, G fallback normal, `viewer` who
// sees it, `material` index into scene.materials. With settings.shadows, `bvh` gives the
// occluders (reference_any_hit: the reference's own traversal).
ShadedPoint reference_shade_point(const Scene& scene, const LightingSettings& settings, glm::dvec3 P,
                                  glm::dvec3 N, glm::dvec3 G, const Viewer& viewer, uint32_t material,
                                  const Bvh* bvh = nullptr);

struct ReferenceFrame {
    Image image;                     // what the kernel should produce
    std::vector<float> error_scale;  // per pixel, the largest ShadedPoint::error_scale channel
};

// The whole frame, as the kernel computes it (fragment or vertex shading), on `threads`
// threads (0: all cores).
ReferenceFrame reference_direct_lighting(const Scene& scene, const Camera& camera, const GBuffer& gbuffer,
                                         const LightingSettings& settings, unsigned threads = 0,
                                         const Bvh* bvh = nullptr);

}  // namespace clshade
