// The scene in the layouts of kernels/clshade_shared.h.
#pragma once

#include <vector>

#include "cl/shared_layout.hpp"
#include "scene/scene.hpp"

namespace clshade {

struct PackedLights {
    std::vector<ClsLight> lights;  // directional, then point, then spot lights
    uint32_t directional = 0, point = 0, spot = 0;
};

PackedLights pack_lights(const std::vector<Light>& lights);
std::vector<ClsMaterial> pack_materials(const std::vector<Material>& materials);

// The material of each vertex (that of a triangle using it; 0 for unused vertices). Each
// glTF primitive has its own vertices and one material, so this is well defined.
std::vector<uint32_t> vertex_materials(const Scene& scene);

}  // namespace clshade
