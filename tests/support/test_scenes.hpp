// Procedural scenes and G-buffers for kernel tests: built in code, so every test states
// exactly what it renders.
#pragma once

#include <random>

#include "raster/gbuffer.hpp"
#include "scene/procedural.hpp"
#include "scene/scene.hpp"

namespace clshade::test {

// The procedural builders of host/scene/procedural.hpp, as the tests call them.
using clshade::append_grid;
using clshade::append_uv_sphere;
using clshade::finish_scene;

// Appends one triangle of material 0 with its own three vertices.
void add_triangle(Scene& s, glm::vec3 a, glm::vec3 b, glm::vec3 c);

// A scene for lighting tests: five spheres with specular exponents 0, 1, 20, 1000 and
// 1e6, glossy and matte materials, a ground plane, and a double-sided panel seen from behind.
Scene lighting_test_scene();

enum LightKinds : unsigned { Directional = 1, Point = 2, Spot = 4, AllKinds = 7 };

// `count` random lights of the given kinds around lighting_test_scene(): colours and
// intensities varied, some below the ground and inside spheres (lighting surfaces from behind),
// some with a range window, spot cones of varied width.
std::vector<Light> random_lights(std::mt19937& rng, unsigned count, unsigned kinds);

// Textures on lighting_test_scene() (or a scene built on it): texture coordinates from each
// vertex's position (about -9 to 12 at uv_scale 1, so every wrap mode wraps many times; -0.9
// to 1.2 at 0.1, across the edges still, with texels several pixels wide), and four random
// high-contrast textures of awkward sizes with their mip levels, one per wrap mode, filter and
// minification rule (trilinear, nearest-nearest, nearest magnified and linear minified,
// bilinear on the nearest level): base colour on
// materials 0, 2 (half of its ks metal, so ks follows the texture too), 3, 5 (the ground) and
// 6; emissive on 3 (the one that glows); occlusion on 5 (strength 0.75) and 1 (strength 1);
// metallic-roughness on 2 (a glossy half-metal) and 4 (a near-mirror metal: its exponents
// reach the 1e6 clamp where the roughness texel is small). A second coordinate set (another
// projection) for 5's occlusion and 3's emission; KHR_texture_transforms on 0, 2, 3 and 6.
void add_random_textures(Scene& s, uint32_t seed, float uv_scale = 1.0f);

// Normal textures on a scene add_random_textures made: two random normal maps (blue in
// [0.5, 1], red and green anywhere: tilts up to about 63 degrees, some below the horizon of
// the light or the viewer; one texel each of (0.5, 0.5, 0.5), the degenerate zero normal), with
// their mip levels, on materials 1 (scale 1), 2 (0.6, through the second set), 3 (its
// 1000 exponent; scale 0.3), 5 (the ground; scale 1.5, past unit tilts) and 6 (the
// double-sided panel seen from behind; scale 0.8, rotated by a transform); tangents generated,
// but for every seventh vertex, whose tangent is given: a random direction (not perpendicular
// to the normal, so the kernel's Gram-Schmidt matters) of random handedness.
void add_random_normal_textures(Scene& s, uint32_t seed);

// alphaMode MASK on a scene add_random_textures made: every texel of its four textures given
// a random alpha in [0, 1] (the colours stay), and the texture alpha test on materials 0
// (cutoff 0.5), 3 (the glowing sphere: cutoff 0.3 with a base alpha of 0.8), 5 (the ground:
// cutoff 0.25, holes through which rays leave the scene) and 6 (the double-sided panel: 0.6);
// and with `lamp` >= 0, on that material (an emitter: base colour texture 3, cutoff 0.5), so
// that light sampling meets cut-out points.
void add_random_alpha_masks(Scene& s, uint32_t seed, int lamp = -1);

// Vertex colours (COLOR_0) on lighting_test_scene() (or a scene built on it): every vertex a
// random colour, each channel in [0, 1] with one vertex in eight black, and alpha 1 but at one
// vertex in four, a random alpha in [0, 1] there (patches cut out, not a sieve); materials 1 (untextured), 2
// (a base colour texture times the colour, half of ks metal), 4 (the near-mirror metal, whose specular colour
// the vertex colour tints) and 5 (the ground, textured) made vertex_coloured. Only alpha-tested materials see
// the alpha.
void add_random_vertex_colours(Scene& s, uint32_t seed);

// KHR_materials_pbrSpecularGlossiness on a scene add_random_textures made: materials 1 (through
// the second coordinate set; its occlusion texture stays) and 6 (the double-sided panel, with
// its base colour texture as the diffuse texture; through a rotating transform) made
// specular-glossiness materials, as the loader makes them from their factors, with a random
// specular-glossiness texture: rgb in [0, 1] with one texel in eight black, alpha (the
// glossiness) in [0, 1] with one in eight 0 (roughness 1) and one in eight 1.
void add_random_specular_glossiness(Scene& s, uint32_t seed);

// KHR_materials_specular's textures on a scene add_random_textures made: one random texture
// (rgb and alpha in [0, 1], one texel in eight black, alpha 0) as the specular strength (its
// alpha) and, through the second coordinate set, the specular colour of material 0 (its colour
// factor past 1 in red, so the clamp bites), and as the specular colour of material 2 (the
// textured half-metal: the point's F0 enters its metallic mix).
void add_random_specular_textures(Scene& s, uint32_t seed);

// KHR_materials_unlit (make_unlit) on a scene add_random_textures and add_random_vertex_colours
// made: material 3 (the glowing sphere: its base colour texture times vertex colours; its
// emissive texture dropped) and material 4 (the near-mirror metal: its vertex colours alone; its
// metallic-roughness texture dropped), each with a base colour of its own, so that they emit it,
// textured and coloured at each point, and reflect nothing.
void add_unlit_materials(Scene& s);

// lighting_test_scene() with `lights` random lights of every kind and an emissive panel
// above the spheres, facing down (an area light): the path tracer's test scene.
Scene stochastic_test_scene(unsigned lights);

// A G-buffer computed analytically by ray-sphere intersection (no rasterizer involved),
// for a camera at the origin looking down -z: exact positions and normals. Material 0.
GBuffer analytic_sphere_gbuffer(uint32_t width, uint32_t height, float yfov, glm::vec3 centre, float radius);

// The camera analytic_sphere_gbuffer() assumes.
Camera origin_camera(float yfov);

}  // namespace clshade::test
