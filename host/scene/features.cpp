// What a loaded scene needs from the kernels (see FeatureSet in scene.hpp).
#include "scene/scene.hpp"

namespace clshade {

FeatureSet features_of(const Scene& scene) {
    FeatureSet f;
    for (const Light& l : scene.lights) {
        switch (l.type) {
            case LightType::Directional:
                ++f.directional_lights;
                break;
            case LightType::Point:
                ++f.point_lights;
                break;
            case LightType::Spot:
                ++f.spot_lights;
                break;
        }
        if (l.type != LightType::Directional && l.range > 0.0f) ++f.ranged_lights;
    }
    f.ambient = scene.ambient != glm::vec3(0.0f);
    // Only materials some triangle uses count: an unused shiny material must not switch
    // the specular path on. (Every material is used when no triangle list is present.)
    std::vector<bool> used(scene.materials.size(), scene.triangle_material.empty());
    for (uint32_t m : scene.triangle_material) {
        if (m < used.size()) used[m] = true;
    }
    for (std::size_t i = 0; i < scene.materials.size(); ++i) {
        if (!used[i]) continue;
        const Material& m = scene.materials[i];
        f.specular = f.specular || m.ks != glm::vec3(0.0f);
        f.emission = f.emission || m.emission != glm::vec3(0.0f);
        f.textures = f.textures || m.textured();
        f.alpha_mask = f.alpha_mask || m.alpha_tested();
        f.double_sided = f.double_sided || m.double_sided;
    }
    return f;
}

}  // namespace clshade
