// Scalar, double-precision reference for the direct-lighting pass. It has its own loop and
// its own math (nothing shared with kernels/lighting.h but the guards' definitions in
// docs/LIGHTING.md), so a bug in the kernel cannot hide in code both use.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "bvh/bvh.hpp"
#include "image/image.hpp"
#include "passes/lighting_settings.hpp"
#include "raster/gbuffer.hpp"
#include "scene/scene.hpp"

namespace clshade {

struct ShadedPoint {
    glm::dvec3 colour{0.0};
    // How large a float kernel's rounding error can be, apart from a relative error of the
    // colour itself: each term's magnitude before the cosine and lobe that float computes
    // from unit vectors (an absolute error of ~1e-7 each), with the specular terms weighted
    // by how much the lobe amplifies a direction error: about 0.61 sqrt(n) (the largest
    // n sqrt(2d) exp(-n d) over the deviation d), and 2/|L + V| for the half vector.
    glm::dvec3 error_scale{0.0};
    // The most the colour may change, each channel, for a unit shading normal anywhere within
    // reference_shade_point's normal_error (a chord) of N: a normal texture's uncertainty.
    glm::dvec3 normal_change{0.0};
};

// Where the viewer is: at `eye`, or, for an orthographic camera, in the direction
// `to_viewer` (unit) from every point.
struct Viewer {
    glm::dvec3 eye{0.0};
    bool orthographic = false;
    glm::dvec3 to_viewer{0.0, 0.0, 1.0};
};
// The camera's viewer, in double from its view matrix.
Viewer viewer_of(const Camera& camera);

// Outgoing light at one point: P position, N shading normal, G fallback normal, `viewer` who
// sees it, `material` its coefficients (textured already, where it has a texture). With
// settings.shadows, `bvh` gives the occluders (reference_any_hit: the reference's own traversal).
// normal_error > 0 also bounds the colour's change for normals that far from N (normal_change).
ShadedPoint reference_shade_point(const Scene& scene, const LightingSettings& settings, glm::dvec3 P,
                                  glm::dvec3 N, glm::dvec3 G, const Viewer& viewer, const Material& material,
                                  const Bvh* bvh = nullptr, double normal_error = 0.0);

// What a material's textures hold at one point (sampled in double), 1 for each texture it
// lacks: the base colour and emissive texels' colours, the occlusion texel's red channel, the
// metallic-roughness texel's blue (metallic) and green (roughness) channels; and the normal
// texel (applied apart from the material: reference_normal_mapped).
struct MaterialTexels {
    glm::dvec3 base{1.0}, emissive{1.0};
    glm::dvec3 normal{0.5, 0.5, 1.0};  // the normal texture's rgb (this default: the untilted normal)
    double occlusion = 1.0;
    double metallic = 1.0, roughness = 1.0;
    glm::dvec3 vertex_colour{1.0};  // COLOR_0's rgb, interpolated (a vertex_coloured material's)
    glm::dvec3 specular{1.0};       // the specular-glossiness texture's rgb
    double glossiness = 1.0;        // and its alpha
    double specular_strength = 1.0;   // KHR_materials_specular's specularTexture's alpha
    glm::dvec3 specular_colour{1.0};  // and its specularColorTexture's rgb
};

// The texels of m's textures at barycentrics (b1, b2) of `triangle`, each texture through its
// own coordinate set and transform: over `footprint` (texture_footprint.hpp), or without one at
// their finest levels (as the path tracer samples them).
struct TextureFootprint;
MaterialTexels material_texels(const Scene& scene, const Material& m, uint32_t triangle, double b1, double b2,
                               const TextureFootprint* footprint = nullptr);

// `m` with the texels of its textures applied (Material's rules for base_color_texture,
// vertex_coloured, metallic_roughness_texture, specular_glossiness_texture, specular_texture
// and specular_colour_texture, emissive_texture and
// occlusion_texture, in double, the coefficients rounded to float as every coefficient is); the texels of
// textures m does not have are ignored.
Material textured_material(const Scene& scene, const Material& m, const MaterialTexels& texels);

// A fragment's texture coordinates for texture use `ref` in double, from its G-buffer triangle
// and barycentrics: ref's coordinate set interpolated, then its KHR_texture_transform.
glm::dvec2 reference_texcoord(const Scene& scene, const TextureRef& ref, uint32_t triangle, double b1,
                              double b2);

// scene.materials[material] as the surface at barycentrics (b1, b2) of `triangle` sees it:
// textured there, if it has a texture (what the path reference uses at every vertex).
Material material_at(const Scene& scene, uint32_t material, uint32_t triangle, double b1, double b2);

struct ReferenceFrame {
    Image image;                     // what the kernel should produce
    std::vector<float> error_scale;  // per pixel, the largest ShadedPoint::error_scale channel
    // Per pixel, how far a float kernel's texture coordinates (rounded in its interpolation
    // and scaling) may move the colour: the colour at the texel moved by its largest change
    // over that coordinate error, less the colour (0 for untextured pixels).
    std::vector<float> texture_error;
    // Per pixel, the bound on how far a float kernel's normal-mapped shading normal may be from
    // the reference's (a chord between unit vectors; 2, anywhere, where float may decide a sign
    // or a degenerate frame differently; MappedNormal::error). 0 without a normal texture and
    // in vertex shading (which does not sample textures).
    std::vector<float> normal_error;
};

// The whole frame, as the kernel computes it (fragment or vertex shading), on `threads`
// threads (0: all cores).
ReferenceFrame reference_direct_lighting(const Scene& scene, const Camera& camera, const GBuffer& gbuffer,
                                         const LightingSettings& settings, unsigned threads = 0,
                                         const Bvh* bvh = nullptr);

}  // namespace clshade
