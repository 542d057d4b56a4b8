#include "cli/render_options.hpp"

#include "cli/default_scene.hpp"

namespace clshade {

// A colour given as one value (grey) or three (R,G,B).
glm::vec3 colour_of(const std::vector<float>& values) {
    return values.size() == 3 ? glm::vec3(values[0], values[1], values[2]) : glm::vec3(values.at(0));
}

std::filesystem::path scene_path_of(const RenderOptions& options) {
    return options.scene.empty() ? default_scene_path() : std::filesystem::path(options.scene);
}

}  // namespace clshade
