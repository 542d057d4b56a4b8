// Scenes built in code (tests, benchmarks): spheres and grids appended to a Scene's shared
// geometry with exact normals, and a camera with bounds to finish it.
#pragma once

#include "scene/scene.hpp"

namespace clshade {

// A UV sphere (segments around, rings from pole to pole), counter-clockwise seen from outside,
// with exact vertex normals.
void append_uv_sphere(Scene& scene, glm::vec3 centre, float radius, uint32_t segments, uint32_t rings,
                      uint32_t material);

// A quad from `origin` along edges `u` and `v`, split into cells x cells pairs of triangles,
// counter-clockwise seen from the side u x v points to.
void append_grid(Scene& scene, glm::vec3 origin, glm::vec3 u, glm::vec3 v, uint32_t cells, uint32_t material);

// A Phong material with k_a = k_d.
Material phong_material(glm::vec3 kd, glm::vec3 ks, float ns, bool double_sided = false);

// Sets the bounds and a perspective camera at `eye` looking at `target` (y up).
void finish_scene(Scene& scene, glm::vec3 eye, glm::vec3 target, float yfov = 0.8f);

}  // namespace clshade
