#include "support/temp_dir.hpp"

#include <cstdlib>
#include <fstream>
#include <functional>
#include <random>
#include <stdexcept>
#include <system_error>

namespace clshade::test {

TempDir::TempDir() {
    std::random_device rd;
    for (int attempt = 0; attempt < 100; ++attempt) {
        auto candidate = std::filesystem::temp_directory_path() /
                         ("clshade-test-" + std::to_string(rd()) + std::to_string(rd()));
        if (std::filesystem::create_directory(candidate)) {
            path_ = candidate;
            return;
        }
    }
    throw std::runtime_error("could not create a temporary directory");
}

TempDir::~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
}

namespace {

// With CLSHADE_SAVE_SCENES_TO=DIR set, every .gltf and .glb a test writes (up to 1 MiB) is
// copied there too, named by its content's hash: scripts/fuzz.sh seeds the fuzzer's corpus
// with the loader tests' malformed files this way.
void save_scene_copy(const std::filesystem::path& file, const std::string& text) {
    const char* folder = std::getenv("CLSHADE_SAVE_SCENES_TO");
    const std::string ext = file.extension().string();
    if (!folder || !*folder || (ext != ".gltf" && ext != ".glb") || text.size() > (1u << 20)) return;
    const std::filesystem::path copy =
        std::filesystem::path(folder) / (std::to_string(std::hash<std::string>{}(text)) + ext);
    std::ofstream out(copy, std::ios::binary);
    out << text;
}

}  // namespace

std::filesystem::path TempDir::write(const std::string& name, const std::string& text) const {
    auto file = path_ / name;
    std::filesystem::create_directories(file.parent_path());
    std::ofstream out(file, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error("could not write " + file.string());
    save_scene_copy(file, text);
    return file;
}

}  // namespace clshade::test
