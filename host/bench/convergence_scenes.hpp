// The scenes of `clshade bench convergence` (and of the adaptive-sampling tests' figures):
//   cornell  scenes/cornell.gltf: diffuse walls, boxes, one area light
//   glossy   three Blinn-Phong spheres (n = 20, 200, 2000) on a diffuse floor before a wall,
//            lit by an emissive panel (area light) and a point light
#pragma once

#include <string>

#include "scene/scene.hpp"

namespace clshade {

// Throws InputError for any other name.
Scene convergence_scene(const std::string& name);

}  // namespace clshade
