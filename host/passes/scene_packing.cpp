#include "passes/scene_packing.hpp"

#include <algorithm>
#include <cmath>

namespace clshade {

namespace {

ClsLight pack(const Light& light) {
    ClsLight out{};
    glm::vec3 colour = light.color * light.intensity;
    out.r = colour.r, out.g = colour.g, out.b = colour.b;
    out.px = light.position.x, out.py = light.position.y, out.pz = light.position.z;
    out.dx = light.direction.x, out.dy = light.direction.y, out.dz = light.direction.z;
    out.range = light.range;
    // KHR_lights_punctual's recommended smooth spot falloff, precomputed.
    const float cos_outer = std::cos(light.outer_cone_angle);
    out.spot_scale = 1.0f / std::max(std::cos(light.inner_cone_angle) - cos_outer, 1e-3f);
    out.spot_offset = -cos_outer * out.spot_scale;
    out.type = light.type == LightType::Directional ? CLS_LIGHT_DIRECTIONAL
               : light.type == LightType::Point     ? CLS_LIGHT_POINT
                                                    : CLS_LIGHT_SPOT;
    return out;
}

}  // namespace

PackedLights pack_lights(const std::vector<Light>& lights) {
    PackedLights packed;
    for (LightType type : {LightType::Directional, LightType::Point, LightType::Spot}) {
        for (const auto& light : lights) {
            if (light.type != type) continue;
            packed.lights.push_back(pack(light));
            (type == LightType::Directional ? packed.directional : type == LightType::Point ? packed.point : packed.spot)++;
        }
    }
    return packed;
}

PackedMaterials pack_materials(const Scene& scene) {
    PackedMaterials packed;
    // Every texture's texels once, level after level.
    std::vector<uint32_t> first_texel;
    for (const Texture& t : scene.textures) {
        first_texel.push_back(uint32_t(packed.texels.size()));
        for (uint32_t k = 0; k < t.levels(); ++k) {
            const TextureLevelView level = t.level(k);
            for (size_t i = 0; i < size_t(level.width) * level.height; ++i) {
                const glm::vec4& c = level.texels[i];
                packed.texels.push_back({{c.r, c.g, c.b, c.a}});
            }
        }
    }
    const auto vertices = uint32_t(scene.positions.size());
    const bool second_set = !scene.texcoords1.empty();
    // One ClsTexture per texture a material uses, with its coordinate set and transform.
    auto use = [&](const TextureRef& ref) -> uint32_t {
        if (ref.index < 0 || size_t(ref.index) >= scene.textures.size()) return CLS_NO_TEXTURE;
        const Texture& t = scene.textures[size_t(ref.index)];
        ClsTexture out{};
        out.width = t.width, out.height = t.height;
        out.wrap_s = uint32_t(t.wrap_s), out.wrap_t = uint32_t(t.wrap_t), out.filter = uint32_t(t.filter);
        out.first = first_texel[size_t(ref.index)];
        out.texcoord_first = ref.texcoord == 1 && second_set ? vertices : 0;
        out.transformed = ref.transform.identity() ? 0u : 1u;
        out.offset_u = ref.transform.offset.x, out.offset_v = ref.transform.offset.y;
        out.cos_rotation = float(std::cos(double(ref.transform.rotation)));
        out.sin_rotation = float(std::sin(double(ref.transform.rotation)));
        out.scale_u = ref.transform.scale.x, out.scale_v = ref.transform.scale.y;
        out.min_filter = uint32_t(t.min_filter), out.mip_filter = uint32_t(t.mip_filter),
        out.levels = t.levels();
        packed.textures.push_back(out);
        return uint32_t(packed.textures.size() - 1);
    };
    for (const auto& m : scene.materials) {
        ClsMaterial out{};
        out.ka_r = m.ka.r, out.ka_g = m.ka.g, out.ka_b = m.ka.b;
        out.kd_r = m.kd.r, out.kd_g = m.kd.g, out.kd_b = m.kd.b;
        out.ks_r = m.ks.r, out.ks_g = m.ks.g, out.ks_b = m.ks.b;
        out.ns = m.ns;
        out.e_r = m.emission.r, out.e_g = m.emission.g, out.e_b = m.emission.b;
        out.base_texture = use(m.base_color_texture);
        out.ksb_r = m.ks_base.r, out.ksb_g = m.ks_base.g, out.ksb_b = m.ks_base.b;
        out.emissive_texture = use(m.emissive_texture);
        out.occlusion_texture = use(m.occlusion_texture);
        out.occlusion_strength = m.occlusion_strength;
        out.metallic_roughness_texture = use(m.metallic_roughness_texture);
        out.specular_glossiness_texture = use(m.specular_glossiness_texture);
        out.specular_texture = use(m.specular_texture);
        out.specular_colour_texture = use(m.specular_colour_texture);
        out.f0c_r = m.f0_colour.r, out.f0c_g = m.f0_colour.g, out.f0c_b = m.f0_colour.b;
        out.specular_factor = m.specular_factor;
        out.base_r = m.base_color.r, out.base_g = m.base_color.g, out.base_b = m.base_color.b;
        out.metallic = m.metallic, out.roughness = m.roughness;
        out.f0_r = m.f0_dielectric.r, out.f0_g = m.f0_dielectric.g, out.f0_b = m.f0_dielectric.b;
        out.normal_texture = use(m.normal_texture);
        out.normal_scale = m.normal_scale;
        out.alpha_cutoff = m.alpha_tested() ? m.alpha_cutoff : -1.0f;
        out.base_alpha = m.base_alpha;
        out.vertex_coloured = m.vertex_coloured ? 1u : 0u;
        out.unlit = m.unlit ? 1u : 0u;
        packed.materials.push_back(out);
    }
    for (const auto* set : {&scene.texcoords, &scene.texcoords1})
        for (const glm::vec2& t : *set) packed.texcoords.insert(packed.texcoords.end(), {t.x, t.y});
    // Never empty, so that all can always be uploaded (a scene without textures binds them unused).
    if (packed.textures.empty()) {
        ClsTexture none{};
        none.width = none.height = none.levels = 1;
        none.cos_rotation = none.scale_u = none.scale_v = 1.0f;
        packed.textures.push_back(none);
    }
    if (packed.texels.empty()) packed.texels.push_back({{1.0f, 1.0f, 1.0f, 1.0f}});
    if (packed.texcoords.empty()) packed.texcoords = {0.0f, 0.0f};
    for (const glm::vec4& t : scene.tangents) packed.tangents.push_back({{t.x, t.y, t.z, t.w}});
    if (packed.tangents.empty()) packed.tangents.push_back({{1.0f, 0.0f, 0.0f, 1.0f}});
    for (const glm::vec4& c : scene.vertex_colours) packed.vertex_colours.push_back({{c.r, c.g, c.b, c.a}});
    if (packed.vertex_colours.empty()) packed.vertex_colours.push_back({{1.0f, 1.0f, 1.0f, 1.0f}});
    return packed;
}

std::vector<uint32_t> vertex_materials(const Scene& scene) {
    std::vector<uint32_t> result(scene.positions.size(), 0);
    for (size_t t = 0; t < scene.triangles.size(); ++t)
        for (int k = 0; k < 3; ++k) result[scene.triangles[t][k]] = scene.triangle_material[t];
    return result;
}

}  // namespace clshade
