// The emissive triangles of a scene as area lights, chosen in proportion to their power.
#pragma once

#include <vector>

#include "cl/shared_layout.hpp"
#include "scene/scene.hpp"

namespace clshade {

struct EmitterTable {
    std::vector<ClsEmitter> emitters;         // non-empty only if the scene has emission
    std::vector<uint32_t> triangle_emitter;   // per scene triangle: index into emitters, or CLS_NO_EMITTER
};

// Power of a triangle: luminance(L_e) x area x pi (x 2 when two-sided). Triangles with zero
// area or no emission are not emitters.
EmitterTable build_emitters(const Scene& scene);

}  // namespace clshade
