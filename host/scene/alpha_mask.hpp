// Texture coordinates and vertex colours in double, and the alpha test of alphaMode MASK with a
// base colour texture or vertex colours (Material::alpha_cutoff): which fragments of a triangle
// are cut out.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>

#include "scene/scene.hpp"

namespace clshade {

// Texture use `ref`'s coordinates at barycentrics (b1, b2) of `triangle`, in double: its
// coordinate set interpolated, then its KHR_texture_transform (scene.hpp, TextureTransform).
glm::dvec2 texture_coordinate(const Scene& scene, const TextureRef& ref, uint32_t triangle, double b1,
                              double b2);

// The vertex colour (Scene::vertex_colours, which must not be empty) at barycentrics (b1, b2)
// of `triangle`, in double.
glm::dvec4 vertex_colour(const Scene& scene, uint32_t triangle, double b1, double b2);

// False where the alpha test of the triangle's material cuts the point out: base_alpha times
// the base colour texture's alpha there (finest level, its magFilter) times the vertex
// colours' alpha (where the material is vertex_coloured) below alpha_cutoff.
// True for materials without the test, and for a triangle without a material.
bool alpha_keeps(const Scene& scene, uint32_t triangle, double b1, double b2);

}  // namespace clshade
