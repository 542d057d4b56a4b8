// A ray query as the host states it, and the answer to a closest-hit query.
#pragma once

#include <cstdint>
#include <limits>

#include <glm/glm.hpp>

namespace clshade {

// Hits are points origin + t direction with 0 < t < tmax. The direction need not be unit.
struct Ray {
    glm::vec3 origin{0.0f};
    glm::vec3 direction{0.0f, 0.0f, -1.0f};
    float tmax = std::numeric_limits<float>::infinity();
};

constexpr uint32_t kNoHit = 0xffffffffu;  // RayHit::triangle of a miss (CLS_NO_HIT in trace_rays.cl)

struct RayHit {
    float t = 0.0f;
    uint32_t triangle = kNoHit;  // index into Scene::triangles
    float b1 = 0.0f, b2 = 0.0f;  // barycentric weights of the triangle's vertices 1 and 2
    bool hit() const { return triangle != kNoHit; }
};

}  // namespace clshade
