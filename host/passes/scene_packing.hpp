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

// The materials and what their textures need on the device: every texture's texels in one
// buffer; one ClsTexture per texture a material uses (its texels, sampler, coordinate set and
// transform), which the ClsMaterial texture fields index; the texture coordinates, TEXCOORD_0
// for every vertex and then TEXCOORD_1 if the scene has it; the vertex tangents; the vertex
// colours. None is empty (placeholders where the scene has no textures, no normal textures or no
// vertex colours).
struct PackedMaterials {
    std::vector<ClsMaterial> materials;
    std::vector<ClsTexture> textures;
    std::vector<cl_float4> texels;
    std::vector<float> texcoords;
    std::vector<cl_float4> tangents;  // Scene::tangents, for normal textures
    std::vector<cl_float4> vertex_colours;  // Scene::vertex_colours, for vertex_coloured materials
};
PackedMaterials pack_materials(const Scene& scene);

// The material of each vertex (that of a triangle using it; 0 for unused vertices). Each
// glTF primitive has its own vertices and one material, so this is well defined.
std::vector<uint32_t> vertex_materials(const Scene& scene);

}  // namespace clshade
