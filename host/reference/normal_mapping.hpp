// Normal textures in double (docs/ARCHITECTURE.md, "Normal textures"): the shading normal a
// material's normal texture makes at a fragment, by the rules of kernels/texture.h's
// cls_normal_mapped, with a bound on how far a float kernel's may be from it.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>

#include "scene/scene.hpp"

namespace clshade {

struct MappedNormal {
    glm::dvec3 normal{0.0};  // unit, or the fragment's normal as given where the frame degenerates
    // A bound on |kernel's unit normal - normal| (the chord between them): from the texel's
    // change bound and the float kernel's rounding of the frame; 2 (any direction) where float
    // may decide a degenerate case or a sign differently.
    double error = 0;
};

// The normal m's normal texture makes of fragment normal N (the G-buffer's shading normal;
// G its geometric normal) at barycentrics (b1, b2) of `triangle`, with `texel` the normal
// texture's value there (rgb) and `texel_change` a bound on each channel's change in the float
// kernel (direct_lighting_reference.cpp's texture change bound).
MappedNormal reference_normal_mapped(const Scene& scene, const Material& m, uint32_t triangle, double b1,
                                     double b2, glm::dvec3 N, glm::dvec3 G, glm::dvec3 texel,
                                     glm::dvec3 texel_change);

}  // namespace clshade
