#include "cli/default_scene.hpp"

#include <cstdlib>
#include <system_error>
#include <vector>

#include "common/error.hpp"

namespace clshade {

std::filesystem::path default_scene_path() {
    namespace fs = std::filesystem;
    std::vector<fs::path> candidates;
    if (const char* dir = std::getenv("CLSHADE_SCENE_DIR")) candidates.emplace_back(fs::path(dir) / "default.gltf");
    std::error_code ec;
    fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) candidates.push_back(exe.parent_path().parent_path() / "scenes" / "default.gltf");
    candidates.push_back(fs::path(CLSHADE_SOURCE_DIR) / "scenes" / "default.gltf");
    for (const auto& candidate : candidates)
        if (fs::is_regular_file(candidate, ec)) return candidate;
    std::string tried;
    for (const auto& candidate : candidates) tried += "\n  " + candidate.string();
    throw InputError("no scene given and the default scene was not found; looked in:" + tried);
}

}  // namespace clshade
