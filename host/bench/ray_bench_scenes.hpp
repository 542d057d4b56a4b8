// Scenes and rays for the ray benchmark, built in code so the numbers can be reproduced.
#pragma once

#include <cstdint>
#include <vector>

#include "bvh/ray.hpp"
#include "scene/scene.hpp"

namespace clshade {

// The Cornell box's walls, two blocks and a light panel: 32 triangles in a 1 m box.
Scene cornell_box_scene();

// side x side UV spheres (100 x 50 segments, 9800 triangles each) on a tessellated floor.
Scene sphere_grid_scene(uint32_t side);

// One ray per pixel through pixel centres of the scene's camera.
std::vector<Ray> camera_rays(const Scene& scene, uint32_t width, uint32_t height);

// From each hit of `hits` (camera rays), a cosine-distributed direction about the geometric
// normal on the side the ray came from, starting at offset_ray_origin() of the hit point.
std::vector<Ray> diffuse_bounce_rays(const Scene& scene, const std::vector<Ray>& rays, const std::vector<RayHit>& hits,
                                     uint32_t seed);

}  // namespace clshade
