// The host's copy of kernels/ray_offset.h (Wächter and Binder, Ray Tracing Gems ch. 6): where
// a ray leaving a surface should start so that it cannot hit that surface again. Written
// separately in C++; tests/ray_robustness_test.cpp checks both give the same bits.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

#include <glm/glm.hpp>

namespace clshade {

constexpr float kOffsetOrigin = 1.0f / 32.0f;        // below this |coordinate|, offset in distance
constexpr float kOffsetFloatScale = 1.0f / 65536.0f;  // that distance, per unit of normal
constexpr float kOffsetIntScale = 256.0f;             // ulps per unit of normal elsewhere

// p: a point on the surface; n: the unit geometric normal on the side the new ray leaves to.
inline glm::vec3 offset_ray_origin(glm::vec3 p, glm::vec3 n) {
    glm::vec3 out;
    for (int k = 0; k < 3; ++k) {
        if (std::fabs(p[k]) < kOffsetOrigin) {
            out[k] = p[k] + kOffsetFloatScale * n[k];
            continue;
        }
        // Truncation toward zero, as OpenCL's convert_int does.
        const auto ulps = static_cast<int32_t>(kOffsetIntScale * n[k]);
        const auto bits = std::bit_cast<int32_t>(p[k]);
        out[k] = std::bit_cast<float>(bits + (p[k] < 0.0f ? -ulps : ulps));
    }
    return out;
}

}  // namespace clshade
