// The scene in the layouts of kernels/clshade_shared.h.
#pragma once

#include <vector>

#include "cl/opencl.hpp"
#include "cl/shared_layout.hpp"
#include "scene/scene.hpp"

namespace clshade {

struct PackedLights {
    std::vector<ClsLight> lights;  // directional, then point, then spot lights
    uint32_t directional = 0, point = 0, spot = 0;
};

PackedLights pack_lights(const std::vector<Light>& lights);
std::vector<ClsMaterial> pack_materials(const std::vector<Material>& materials);

// Every texture's texels in one buffer, each ClsTexture pointing at its own (both never
// empty: a placeholder when there are no textures).
struct PackedTextures {
    std::vector<ClsTexture> textures;
    std::vector<cl_float4> texels;
};
PackedTextures pack_textures(const std::vector<Texture>& textures);

// The material of each vertex (that of a triangle using it; 0 for unused vertices). Each
// glTF primitive has its own vertices and one material, so this is well defined.
std::vector<uint32_t> vertex_materials(const Scene& scene);

}  // namespace clshade
