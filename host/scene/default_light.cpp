#include "scene/default_light.hpp"

#include <glm/glm.hpp>

#include "common/error.hpp"

namespace clshade {

DefaultLight parse_default_light(const std::string& name) {
    if (name == "none") return DefaultLight::None;
    if (name == "headlight") return DefaultLight::Headlight;
    if (name == "environment") return DefaultLight::Environment;
    throw InputError("unknown default light '" + name + "' (none, headlight, environment)");
}

std::string to_string(DefaultLight light) {
    switch (light) {
    case DefaultLight::None: return "none";
    case DefaultLight::Headlight: return "headlight";
    case DefaultLight::Environment: return "environment";
    }
    return "?";
}

bool has_light_sources(const Scene& scene, bool for_direct_pass) {
    if (!scene.lights.empty()) return true;
    if (for_direct_pass && (scene.ambient.r > 0 || scene.ambient.g > 0 || scene.ambient.b > 0)) return true;
    for (const Material& m : scene.materials)
        if ((m.emission.r > 0 || m.emission.g > 0 || m.emission.b > 0) && !(m.unlit && for_direct_pass))
            return true;
    return false;
}

bool needs_light(const Scene& scene) {
    for (uint32_t material : scene.triangle_material)
        if (!scene.materials[material].unlit) return true;
    return false;
}

bool lit_only_by_emission(const Scene& scene) {
    Scene without_emission;
    without_emission.lights = scene.lights;
    without_emission.ambient = scene.ambient;
    return has_light_sources(scene) && !has_light_sources(without_emission);
}

Light headlight(const Camera& camera) {
    Light light;
    light.name = "headlight";
    light.type = LightType::Directional;
    // The view matrix maps world to camera space, where the camera looks down -z: the
    // viewing direction in world space is the inverse's -z axis.
    const glm::mat4 to_world = glm::inverse(camera.view);
    light.direction = glm::normalize(-glm::vec3(to_world[2]));
    light.position = camera.position;
    light.color = glm::vec3(1.0f);
    light.intensity = 1.0f;
    return light;
}

}  // namespace clshade
