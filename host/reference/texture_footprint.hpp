// Texture footprints in double (docs/ARCHITECTURE.md, "Textures"): where the rays of the next
// pixels right and down meet a fragment's surface, as barycentric changes, and from those each
// texture's level of detail, with a bound on how far a float kernel's level of detail
// (kernels/texture.h, cls_barycentric_footprint and cls_texture_lod) may be from it.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>

#include "raster/gbuffer.hpp"
#include "scene/scene.hpp"

namespace clshade {

struct TextureFootprint {
    bool none = true;        // no pixel rays (or no plane to map): every texture at its finest level
    bool unbounded = false;  // a next pixel's ray runs parallel to the plane or away from it
    glm::dvec4 db{0.0};      // db1/dx, db2/dx, db1/dy, db2/dy
    // How far the float kernel's db may be from db, each component (infinite where its float
    // arithmetic may overflow, underflow or decide `unbounded` otherwise).
    glm::dvec4 db_error{0.0};
};

// The footprint of a fragment at P (geometric normal G) on `triangle`, from `rays` as the
// kernel gets them (each vector rounded to float) and the eye at `eye`.
TextureFootprint reference_footprint(const Scene& scene, const PixelRays& rays, glm::dvec3 eye,
                                     uint32_t triangle, glm::dvec3 P, glm::dvec3 G);

// A texture use's level of detail over a footprint (texture_lod of its coordinates' change,
// transformed by the texture transform's linear part), and how far the float kernel's may be
// from it: `error` bounds |lambda_kernel - lambda| (infinite where the float computation
// cannot be trusted to any level, e.g. where a next ray nearly runs along the plane).
struct TextureLod {
    double lambda = 0;
    double error = 0;
};
TextureLod reference_texture_lod(const Scene& scene, const TextureRef& ref, uint32_t triangle,
                                 const TextureFootprint& footprint);

}  // namespace clshade
