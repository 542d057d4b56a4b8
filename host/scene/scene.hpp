// The scene as the rest of clshade sees it: world-space triangles, materials, lights
// and a camera. Loaded from glTF 2.0 by load_scene() (gltf_loader.cpp).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "scene/texture.hpp"

namespace clshade {

// KHR_texture_transform of a material's texture coordinates before sampling: u' = offset +
// R(rotation) (scale * uv), with R the rotation glTF viewers apply (glTF issue #1563: the
// extension's GLSL listing has its sign wrong), u' = cos su + sin sv, v' = cos sv - sin su.
struct TextureTransform {
    glm::vec2 offset{0.0f};
    float rotation = 0.0f;  // radians
    glm::vec2 scale{1.0f};
    bool identity() const {
        return offset == glm::vec2(0.0f) && rotation == 0.0f && scale == glm::vec2(1.0f);
    }
};

// How a material samples one of its textures: which, through which texture coordinate set,
// after which transform.
struct TextureRef {
    int index = -1;         // Scene::textures entry; -1: none
    uint32_t texcoord = 0;  // TEXCOORD_0 or TEXCOORD_1 (Scene::texcoord_set)
    TextureTransform transform;
};

// Phong-style coefficients derived from a glTF PBR material (mapping in
// docs/ARCHITECTURE.md, "Materials"); `extras` ka/kd/ks/ns override them.
struct Material {
    std::string name;
    glm::vec3 ka{0.0f};       // ambient reflectance (defaults to kd)
    glm::vec3 kd{0.8f};       // diffuse reflectance (baseColorFactor.rgb)
    glm::vec3 ks{0.0f};       // specular reflectance (KHR_materials_specular)
    float ns = 1.0f;          // specular exponent (from roughness)
    glm::vec3 emission{0.0f}; // emissiveFactor * KHR_materials_emissive_strength
    bool double_sided = false;
    // Scene::textures entry whose colour multiplies the base colour (-1: none): kd and ka by
    // it, and ks as ks + ks_base * (texture - 1), ks_base being the base colour's share of ks
    // (baseColorFactor * metallic), so that a texel of 1 gives the factors' coefficients.
    TextureRef base_color_texture;
    glm::vec3 ks_base{0.0f};
    // Scene::textures entry whose colour multiplies the emission (emissiveTexture; -1: none).
    TextureRef emissive_texture;
    // Scene::textures entry whose red channel ao scales the ambient reflectance (glTF's
    // occlusionTexture, linear): ka (1 + occlusion_strength (ao - 1)); -1: none.
    TextureRef occlusion_texture;
    float occlusion_strength = 1.0f;  // in [0, 1]
    // Scene::textures entry of the metallicRoughnessTexture (linear; -1: none). Its blue
    // channel scales `metallic` and its green `roughness`, and the point's kd, ka, ks and ns
    // are then made from these factors as the loader makes them from the material's
    // (docs/ARCHITECTURE.md, "Materials"), with base_color times the base colour texel.
    TextureRef metallic_roughness_texture;
    glm::vec3 base_color{0.8f};      // baseColorFactor.rgb
    float metallic = 0.0f;           // metallicFactor, in [0, 1]
    float roughness = 1.0f;          // roughnessFactor, in [0, 1]
    glm::vec3 f0_dielectric{0.04f};  // the dielectric F0 (KHR_materials_specular and _ior)
    // Scene::textures entry of KHR_materials_pbrSpecularGlossiness's specularGlossinessTexture
    // (rgb sRGB, alpha linear; -1: none). Its texel t makes the point's specular colour
    // f0_dielectric · t.rgb (f0_dielectric is then the specularFactor) and glossiness
    // (1 - roughness) · t.a, and from them, as the loader makes the factors' coefficients,
    // ks = the specular colour, ns from roughness 1 - glossiness, and kd = ka = base_color
    // (diffuseFactor) times the base colour texel times (1 - the specular colour's largest
    // channel). A material has this or metallic_roughness_texture, never both.
    TextureRef specular_glossiness_texture;
    // KHR_materials_specular's textures (-1: none): specularTexture's alpha scales
    // specular_factor and specularColorTexture's rgb (sRGB) the specular colour, so that at each
    // point f0_dielectric = min(f0_colour · t_colour.rgb, 1) · specular_factor · t_specular.a
    // (the factors' rule, per point), from which ks (and, with a metallic-roughness texture,
    // the point's mix) is made as from the factors' f0_dielectric.
    TextureRef specular_texture, specular_colour_texture;
    glm::vec3 f0_colour{0.04f};    // F0 of the ior times specularColorFactor, before the clamp
    float specular_factor = 1.0f;  // specularFactor
    bool specular_textured() const {
        return specular_texture.index >= 0 || specular_colour_texture.index >= 0;
    }
    // Scene::textures entry of the normalTexture (linear; -1: none): its texel t gives the
    // tangent-space normal ((2 t.r - 1) s, (2 t.g - 1) s, 2 t.b - 1), s = normal_scale, in the
    // frame of the vertex tangents (Scene::tangents), the shading normal and their bitangent
    // (docs/ARCHITECTURE.md, "Normal textures"). The direct pass's fragment shading uses it.
    TextureRef normal_texture;
    float normal_scale = 1.0f;  // normalTexture.scale
    // Vertex colours (glTF's COLOR_0, Scene::vertex_colours): true where a primitive with them
    // uses the material and its coefficients come from its base colour (not from extras, which
    // replace the base colour, texture and vertex colours and all). The interpolated colour c
    // multiplies the base colour as a base colour texel does, after it (base · t · c), alpha
    // included (glTF 2.0, 3.9.2); it is compiled and traced with the texture code.
    bool vertex_coloured = false;
    // KHR_materials_unlit (make_unlit): the surface shows its base colour, lit or not. It
    // reflects nothing (ka, kd, ks 0) and emits the base colour: `emission` holds the factor,
    // and at each point the base colour texture's texel and the vertex colour multiply it as
    // they multiply a lit material's base colour. Every pass draws it through its emission
    // rule: the direct pass shows the colour; the path tracer sees it on every ray and samples
    // it as an area light (it lights what faces it, docs/ARCHITECTURE.md, "Materials").
    bool unlit = false;
    bool coefficients_from_extras = false;  // extras ka, kd or ks gave the coefficients
    bool textured() const {
        return base_color_texture.index >= 0 || emissive_texture.index >= 0 || occlusion_texture.index >= 0 ||
               metallic_roughness_texture.index >= 0 || specular_glossiness_texture.index >= 0 ||
               specular_textured() || normal_texture.index >= 0 || vertex_coloured;
    }
    // alphaMode MASK (or BLEND, taken as MASK at 0.5) with a baseColorFactor alpha below the
    // cutoff: every fragment is cut out, so the loader leaves its triangles out.
    bool cut_out = false;
    // alphaMode MASK (or BLEND) with a base colour texture or vertex colours: a fragment is cut
    // out where base_alpha (baseColorFactor's alpha) times the texture's alpha there (its finest
    // level, magFilter) times the vertex colours' alpha is below alpha_cutoff
    // (host/scene/alpha_mask.hpp). Negative: not alphaMode MASK or BLEND.
    float alpha_cutoff = -1.0f;
    float base_alpha = 1.0f;
    bool alpha_tested() const {
        return alpha_cutoff >= 0.0f && (base_color_texture.index >= 0 || vertex_coloured);
    }
};

// A contiguous run of triangles that came from one glTF mesh primitive.
struct MeshRange {
    std::string name;
    uint32_t first_triangle = 0;
    uint32_t triangle_count = 0;
};

enum class LightType : uint32_t { Directional = 0, Point = 1, Spot = 2 };

// KHR_lights_punctual light in world space.
struct Light {
    std::string name;
    LightType type = LightType::Point;
    glm::vec3 color{1.0f};
    float intensity = 1.0f;         // candela (point/spot) or lux (directional)
    glm::vec3 position{0.0f};       // point, spot
    glm::vec3 direction{0, 0, -1};  // direction the light travels (unit), directional and spot
    float range = 0.0f;             // 0: infinite
    float inner_cone_angle = 0.0f;  // spot, radians
    float outer_cone_angle = 0.7853981633974483f;  // spot, radians (pi/4)
};

// Perspective or orthographic camera. The view matrix maps world to camera space (camera looks
// down -z).
struct Camera {
    glm::mat4 view{1.0f};
    glm::vec3 position{0.0f};  // world-space eye position
    float yfov = 0.8f;         // radians
    float aspect = 0.0f;       // the file's aspectRatio (0: none), kept for information: the image's
                               // --width/--height decide the projection, so nothing is stretched
    float znear = 0.01f;       // perspective: > 0; orthographic: >= 0
    float zfar = 0.0f;         // 0: infinite (perspective only; an orthographic camera has one)
    // Orthographic (glTF camera.type "orthographic"): parallel rays along the view axis, the
    // view volume ymag above and below it; like yfov, ymag is kept and the image's shape sets
    // the width (xmag, the file's half-width, is kept for information only).
    bool orthographic = false;
    float xmag = 1.0f, ymag = 1.0f;
};

struct Scene {
    std::filesystem::path source;  // file it was loaded from (empty for built-in scenes)

    // World-space geometry shared by all meshes. Triangle t uses vertices
    // triangles[t].x/y/z and material triangle_material[t]; the triangle id in the
    // G-buffer is t.
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;    // unit, one per position
    // Texture coordinate sets TEXCOORD_0 and TEXCOORD_1: each empty (no primitive has it), or
    // one per position (0, 0 for vertices of primitives without it).
    std::vector<glm::vec2> texcoords, texcoords1;
    const std::vector<glm::vec2>& texcoord_set(uint32_t n) const { return n == 0 ? texcoords : texcoords1; }
    // Tangents for normal textures: empty when no material has one, else one per position,
    // xyz a unit vector along the normal texture's +u (perpendicular to the vertex normal) and
    // w = +-1, the bitangent being w cross(normal, xyz) (glTF's TANGENT, transformed to world
    // space, or generated where a primitive has none: host/scene/tangents.cpp).
    std::vector<glm::vec4> tangents;
    // Vertex colours (COLOR_0, linear RGBA): empty when no material is vertex_coloured, else one
    // per position, (1, 1, 1, 1) for vertices of primitives without them.
    std::vector<glm::vec4> vertex_colours;
    std::vector<glm::uvec3> triangles;
    std::vector<uint32_t> triangle_material;

    std::vector<MeshRange> meshes;
    std::vector<Material> materials;   // never empty once loaded
    std::vector<Texture> textures;     // the materials' textures, decoded
    std::vector<Light> lights;
    glm::vec3 ambient{0.0f};           // ambient light intensity I_a (extras or --ambient)

    Camera camera;
    bool has_camera = false;           // false: `camera` was framed from the bounds
    // Every camera of the file, placed by its node, in depth-first order; `camera`
    // is the first (the CLI's --camera N picks another).
    struct NamedCamera {
        std::string name;  // "camera 2 'wide' (on node 5 'rig')"
        Camera camera;
    };
    std::vector<NamedCamera> cameras;

    // KHR_materials_variants: the file's variant names in its order, and the one drawn (empty:
    // the default materials; LoadOptions::variant).
    std::vector<std::string> variants;
    std::string variant;

    glm::vec3 bounds_min{0.0f}, bounds_max{0.0f};

    // What the loader accepted but cannot honour (an optional extension it does not
    // implement, ...): one sentence each, for the CLI to print as warnings.
    std::vector<std::string> warnings;
};

// What a scene needs from the kernels; kernel build options are derived from it so that
// absent features compile out.
struct FeatureSet {
    uint32_t directional_lights = 0;
    uint32_t point_lights = 0;
    uint32_t spot_lights = 0;
    uint32_t ranged_lights = 0;  // point and spot lights with a finite range (cullable)
    bool ambient = false;        // any non-zero ambient term
    bool specular = false;       // any material with ks != 0
    bool emission = false;       // any material with emission != 0
    bool textures = false;       // any material with a texture
    bool alpha_mask = false;     // any material whose texture's alpha cuts out (Material::alpha_tested)
    bool double_sided = false;   // any double-sided material

    uint32_t light_count() const { return directional_lights + point_lights + spot_lights; }
    bool operator==(const FeatureSet&) const = default;
};

// What the loader is asked to draw beyond the file's defaults.
struct LoadOptions {
    // KHR_materials_variants: the variant (by name) whose materials the primitives take; empty:
    // each primitive's default material. A name the file lacks is an InputError listing its own.
    std::string variant;
};

// Loads a .gltf or .glb file. Throws InputError naming the file and the problem for
// anything malformed; never crashes or hangs on bad input.
Scene load_scene(const std::filesystem::path& path, const LoadOptions& options = {});

// The same for a file's bytes in memory (the fuzz target, fuzz/): JSON text or a GLB
// container; external files are looked up in `folder`; `name` stands for the file in
// messages. Scene::source stays empty.
enum class SceneEncoding { Text, Binary };
Scene load_scene_from_memory(const std::vector<unsigned char>& bytes, SceneEncoding encoding,
                             const std::filesystem::path& folder, const std::string& name);

FeatureSet features_of(const Scene& scene);

// m made a KHR_materials_unlit material (Material::unlit): its emission the base colour factor
// (base_color), no reflection, and of its textures the base colour texture alone (its texel
// and alpha still apply); the alpha mode, double-sidedness and vertex colours stay.
Material make_unlit(Material m);

// A camera that looks at the bounds from the front (+z side, slightly above) and
// frames them whole at the given aspect ratio.
Camera frame_bounds(glm::vec3 bounds_min, glm::vec3 bounds_max, float aspect);

// The camera's backward axis in world space (unit): the direction from every point towards
// an orthographic camera's viewer (the opposite of its viewing direction).
glm::vec3 to_viewer(const Camera& camera);
// True when the bounds are too small for their distance from the origin to be framed
// closely in float (frame_bounds then frames a larger sphere and the scene looks small).
bool frame_is_too_small(glm::vec3 bounds_min, glm::vec3 bounds_max);

}  // namespace clshade
