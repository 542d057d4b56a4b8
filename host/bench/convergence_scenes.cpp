#include "bench/convergence_scenes.hpp"

#include "cli/default_scene.hpp"
#include "common/error.hpp"
#include "scene/procedural.hpp"

namespace clshade {

namespace {

Scene glossy_scene() {
    Scene s;
    s.materials.push_back(phong_material(glm::vec3(0.6f), glm::vec3(0.0f), 1.0f));  // floor and wall
    const float exponents[3] = {20.0f, 200.0f, 2000.0f};
    const glm::vec3 colours[3] = {{0.5f, 0.15f, 0.1f}, {0.1f, 0.4f, 0.15f}, {0.1f, 0.15f, 0.5f}};
    for (int k = 0; k < 3; ++k) s.materials.push_back(phong_material(colours[k], glm::vec3(0.4f), exponents[k]));
    Material panel = phong_material(glm::vec3(0.0f), glm::vec3(0.0f), 1.0f);
    panel.emission = glm::vec3(8.0f, 7.5f, 7.0f);
    s.materials.push_back(panel);
    append_grid(s, {-4, 0, 3}, {8, 0, 0}, {0, 0, -7}, 4, 0);    // floor, facing up
    append_grid(s, {-4, 0, -4}, {8, 0, 0}, {0, 5, 0}, 4, 0);    // back wall, facing the camera
    for (int k = 0; k < 3; ++k) append_uv_sphere(s, {-2.2f + 2.2f * float(k), 0.9f, -1.0f}, 0.9f, 64, 32, uint32_t(k + 1));
    append_grid(s, {-1, 4, -2}, {0, 0, 1.5f}, {2, 0, 0}, 1, 4);  // panel above, facing down
    Light lamp;
    lamp.type = LightType::Point;
    lamp.position = {3.0f, 3.0f, 2.0f};
    lamp.intensity = 15.0f;
    s.lights = {lamp};
    finish_scene(s, {0.0f, 2.2f, 6.0f}, {0.0f, 1.0f, -1.0f}, 0.75f);
    return s;
}

}  // namespace

Scene convergence_scene(const std::string& name) {
    if (name == "cornell") return load_scene(default_scene_path().parent_path() / "cornell.gltf");
    if (name == "glossy") return glossy_scene();
    throw InputError("unknown convergence scene '" + name + "' (use cornell or glossy)");
}

}  // namespace clshade
