#pragma once

#include <filesystem>

namespace clshade {

// Where scenes/default.gltf is, wherever clshade runs from: $CLSHADE_SCENE_DIR, then
// ../scenes beside the executable (a build folder inside the checkout), then the source
// folder it was built from. Throws InputError when none has it.
std::filesystem::path default_scene_path();

}  // namespace clshade
