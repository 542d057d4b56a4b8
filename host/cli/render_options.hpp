// What `clshade render` is asked to do: its command-line options (cli/render_command.cpp
// declares and checks them) and the conversions its passes share.
#pragma once

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace clshade {

struct RenderOptions {
    std::string scene;
    std::vector<std::string> outputs;
    uint32_t width = 1280, height = 720;
    std::string device;  // a choose_device selector; "all" or a list: path tracing on several
    std::string view = "lit";
    std::string model = "blinn-phong", shading = "fragment", normalization = "classic", power = "exp-log1p";
    bool fast_math = false;
    bool reference = false;
    bool shadows = false;
    std::string method = "direct";
    uint32_t spp = 64, seed = 1, bounces = 5;
    double time_limit = 0;
    std::string sampler = "sobol", filter = "box", bvh = "wide", path_kernel = "megakernel", texels = "auto";
    double filter_width = 0;  // 0: the filter's default
    double noise_threshold = 0, noise_floor = 1.0, target_error = 0;
    uint32_t min_spp = 16;
    uint32_t aa = 1;  // direct pass: sub-pixel positions averaged
    std::vector<float> environment;
    std::string default_light = "headlight";
    std::string sample_range;  // "A:B": only samples A .. B-1, written as a partial frame
    int camera = -1;           // index into the file's cameras; -1: the first
    std::string variant;       // KHR_materials_variants: the variant drawn; empty: the default materials
    std::string falloff = "inverse-square";
    std::vector<float> background;  // R,G,B[,A]: composite every output over it
    std::vector<std::string> aovs;
    // Whether --aov asks for this channel ("normal", "variance", ...).
    bool asks_for_aov(const std::string& aov) const {
        return std::find(aovs.begin(), aovs.end(), aov) != aovs.end();
    }
    float exposure = 0;
    std::vector<float> ambient;
    unsigned threads = 0;
};

// A colour given as one value (grey) or three (R,G,B).
glm::vec3 colour_of(const std::vector<float>& values);

// The scene file rendered: --scene, else the default scene.
std::filesystem::path scene_path_of(const RenderOptions& options);

}  // namespace clshade
