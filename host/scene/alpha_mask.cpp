#include "scene/alpha_mask.hpp"

#include <cmath>

namespace clshade {

glm::dvec2 texture_coordinate(const Scene& scene, const TextureRef& ref, uint32_t triangle, double b1,
                              double b2) {
    const std::vector<glm::vec2>& set = scene.texcoord_set(ref.texcoord);
    const glm::uvec3 v = scene.triangles[triangle];
    const glm::dvec2 uv =
        glm::dvec2(set[v.x]) * (1.0 - b1 - b2) + glm::dvec2(set[v.y]) * b1 + glm::dvec2(set[v.z]) * b2;
    const TextureTransform& t = ref.transform;
    if (t.identity()) return uv;
    // u' = offset + R (scale uv), R the rotation glTF viewers apply (scene.hpp, TextureTransform).
    const double c = std::cos(double(t.rotation)), s = std::sin(double(t.rotation));
    const double su = double(t.scale.x) * uv.x, sv = double(t.scale.y) * uv.y;
    return {double(t.offset.x) + c * su + s * sv, double(t.offset.y) + c * sv - s * su};
}

glm::dvec4 vertex_colour(const Scene& scene, uint32_t triangle, double b1, double b2) {
    const glm::uvec3 v = scene.triangles[triangle];
    const std::vector<glm::vec4>& c = scene.vertex_colours;
    return glm::dvec4(c[v.x]) * (1.0 - b1 - b2) + glm::dvec4(c[v.y]) * b1 + glm::dvec4(c[v.z]) * b2;
}

bool alpha_keeps(const Scene& scene, uint32_t triangle, double b1, double b2) {
    // Geometry without materials (the ray tests' bare meshes) has nothing to test.
    if (triangle >= scene.triangle_material.size() ||
        scene.triangle_material[triangle] >= scene.materials.size())
        return true;
    const Material& m = scene.materials[scene.triangle_material[triangle]];
    if (!m.alpha_tested()) return true;
    double alpha = double(m.base_alpha);
    if (m.base_color_texture.index >= 0) {
        const Texture& t = scene.textures[size_t(m.base_color_texture.index)];
        alpha *= sample_texture(t, texture_coordinate(scene, m.base_color_texture, triangle, b1, b2)).w;
    }
    if (m.vertex_coloured) alpha *= vertex_colour(scene, triangle, b1, b2).a;
    return alpha >= double(m.alpha_cutoff);
}

}  // namespace clshade
