// The direct-lighting pass (kernels/direct_lighting.cl) over a G-buffer: fragment shading,
// or vertex shading interpolated per pixel. Its reference is reference_direct_lighting().
#pragma once

#include "bvh/bvh.hpp"
#include "bvh/wide_bvh.hpp"
#include "cl/compute_context.hpp"
#include "image/image.hpp"
#include "passes/device_gbuffer.hpp"
#include "passes/lighting_settings.hpp"
#include "passes/texel_storage.hpp"
#include "scene/scene.hpp"

namespace clshade {

// What the kernels need of the scene, on the device.
struct DeviceScene {
    FeatureSet features;
    uint32_t vertex_count = 0;
    uint32_t directional = 0, point = 0, spot = 0;  // lights of each kind, in that order
    glm::vec3 eye{0.0f}, ambient{0.0f};
    bool orthographic = false;      // the camera's: the program is built with CLS_ORTHOGRAPHIC
    glm::vec3 to_viewer{0, 0, 1};   // orthographic: -(the view axis)
    cl::Buffer materials, lights, positions, normals, triangles, vertex_material;
    // Per triangle, for the alpha test of shadow rays (CLS_HAS_ALPHA_MASK); uploaded with the BVH
    // only (else a placeholder).
    cl::Buffer triangle_material;
    // The materials' textures (kernels/texture.h): coordinates of both sets, one ClsTexture per use, texels
    // (in a buffer or an image: texel_storage.hpp), the vertex tangents (float4, Scene::tangents) for normal
    // textures, the vertex colours (float4, Scene::vertex_colours); placeholders when the scene has none.
    cl::Buffer texcoords, textures, tangents, vertex_colours;
    DeviceTexels texels;
    bool has_bvh = false;
    cl::Buffer bvh_nodes, bvh_triangles;  // the occluders' 8-wide BVH, when given (else placeholders)
};

// `bvh`, if given, is uploaded for shadow rays (LightingSettings::shadows); `texels` says where
// the kernels read the textures from.
DeviceScene upload_scene(ComputeContext& compute, const Scene& scene, const Camera& camera,
                         const Bvh* bvh = nullptr, TexelStorage texels = TexelStorage::Auto);

// The lanes of the fragment kernel (CLS_LANES) on this device: LightingSettings::fragment_lanes
// when set (InputError unless 8 or 16), else 16 on a CPU, whose work on a group is a chain of
// dependent square roots, divisions, log1p and exp longer than its out-of-order window: 16 floats
// are two 8-wide chains to overlap with AVX2, one register with AVX-512 (docs/PERFORMANCE.md,
// "Sixteen lanes"); 8 elsewhere, unmeasured there.
unsigned fragment_lanes(const ComputeContext& compute, const LightingSettings& settings);

// Builds the specialised program now (so callers can time the build apart from the run).
cl::Program build_direct_lighting(ComputeContext& compute, const DeviceScene& scene,
                                  const LightingSettings& settings);

// Light culling (kernels/light_culling.h): per tile of CLS_CULL_TILE consecutive covered
// pixels, a mask of the lights that may reach the tile (bit k % 32 of word k / 32 for packed
// light k), which the fragment kernel narrows per group of pixels in lanes.
struct LightMasks {
    cl::Buffer masks;       // tiles x words
    uint32_t words = 0;     // per tile: ceil(lights / 32)
    uint32_t tiles = 0;
};

// Whether the fragment pass culls lights for this scene and setting (the program was built
// with CLS_CULL_LIGHTS): LightingSettings::cull_lights and a ranged light, or every feature in.
bool culls_lights(const DeviceScene& scene, const LightingSettings& settings);

// Enqueues `program`'s cull_lights over the G-buffer's covered pixels.
LightMasks enqueue_light_culling(ComputeContext& compute, const cl::Program& program, const DeviceScene& scene,
                                 const DeviceGBuffer& gbuffer);

// Runs the fragment pass's kernels once over the G-buffer's first few pixels into an image of
// their own, so that a driver which compiles a kernel's work-groups at its first launch, as
// PoCL does, does it now, to be timed apart from the frame. (Vertex shading has no such step:
// its kernels would shade every vertex.)
void warm_up_direct_lighting(ComputeContext& compute, const DeviceScene& scene, const DeviceGBuffer& gbuffer,
                             const LightingSettings& settings);

// Enqueues the pass; returns the width x height float4 image it writes.
cl::Buffer enqueue_direct_lighting(ComputeContext& compute, const DeviceScene& scene,
                                   const DeviceGBuffer& gbuffer, const LightingSettings& settings);

// Enqueues the pass into `image`, a buffer of at least width x height float4s kept from an
// earlier pass (reuse_pass_image): for passes repeated at one frame size, which then skip the
// new image's page faults. The same pixels as enqueue_direct_lighting's image.
void enqueue_direct_lighting_into(ComputeContext& compute, const DeviceScene& scene,
                                  const DeviceGBuffer& gbuffer, const LightingSettings& settings,
                                  const cl::Buffer& image);

Image render_direct_lighting(ComputeContext& compute, const DeviceScene& scene,
                             const DeviceGBuffer& gbuffer, const LightingSettings& settings);

}  // namespace clshade
