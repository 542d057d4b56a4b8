// What the direct-lighting pass computes: the model, the normalisation, where it is
// evaluated, and which form of the power the kernel uses.
#pragma once

#include <string>

#include "cl/build_options.hpp"
#include "scene/scene.hpp"

namespace clshade {

enum class LightingModel { Lambert, Phong, BlinnPhong };
enum class Normalization { Classic, Physical };
enum class Shading { Fragment, Vertex };
// The kernel's x^n (docs/PERFORMANCE.md compares them on time and error). Exp1p computes
// exp(n log1p(-d)) from the lobe's deviation d = 1 - x; the others take x = 1 - d.
enum class PowerForm { Exp1p, Powr, Pow, Exp2Log2, Polynomial };
// How point and spot lights fall off with distance d: 1/d² (KHR_lights_punctual, the default)
// or not at all (the source text's point light, "I_l" whatever the distance).
enum class Falloff { InverseSquare, None };

// Where the kernels read texels from (passes/texel_storage.hpp uploads them; the same colours
// either way).
enum class TexelStorage {
    Auto,    // an image on a device that reports image support and is not a CPU, else the buffer
    Buffer,  // the buffer on every device
    Image,   // an image, or InputError where the device cannot hold the texels in one
};

struct LightingSettings {
    LightingModel model = LightingModel::BlinnPhong;
    Normalization normalization = Normalization::Classic;
    Shading shading = Shading::Fragment;
    PowerForm power = PowerForm::Exp1p;
    Falloff falloff = Falloff::InverseSquare;
    AccuracyMode accuracy = AccuracyMode::Exact;
    // Shadow rays through the scene's BVH (upload_scene must have been given one).
    bool shadows = false;
    // Compile out what the scene lacks (light kinds, specular, ambient, emission, double-sided
    // materials). Off builds every feature in, to measure what the skips save.
    bool specialize = true;
    // Skip, per group of pixels in lanes, the ranged lights that cannot reach it (fragment
    // shading; the same image to the bit). Off evaluates every light everywhere, to measure the
    // gain.
    bool cull_lights = true;
    // Covered pixels the fragment kernel shades together in vector lanes, a group: 8 or 16, or
    // 0 for the device's choice (fragment_lanes() in passes/direct_lighting.hpp). The same image
    // at either width, bit for bit.
    unsigned fragment_lanes = 0;
    // A work-item shades two groups side by side (each light's contributions to both computed
    // together; docs/LIGHTING.md). Off shades one group a work-item: the same frame to the bit,
    // which tests/direct_lighting_test.cpp checks.
    bool pair_groups = true;
    float background[4] = {0, 0, 0, 0};  // uncovered pixels
    // What callers of upload_scene ask it for (the scene on the device holds the choice).
    TexelStorage texels = TexelStorage::Auto;
};

// "lambert", "phong", "blinn-phong" and so on, for the CLI and messages; parse_* throw
// InputError for other names.
LightingModel parse_model(const std::string& name);
Normalization parse_normalization(const std::string& name);
Shading parse_shading(const std::string& name);
PowerForm parse_power(const std::string& name);
TexelStorage parse_texel_storage(const std::string& name);
std::string to_string(LightingModel model);
std::string to_string(Normalization normalization);
std::string to_string(Shading shading);
std::string to_string(PowerForm power);
std::string to_string(TexelStorage storage);

// The build options that specialise kernels/direct_lighting.cl for this scene and setting:
// light kinds, specular, ambient, emission and double-sided materials the scene lacks
// compile out.
BuildConfig lighting_build_config(const FeatureSet& features, const LightingSettings& settings);

// Whether that build has double-sided materials' back sides (CLS_HAS_DOUBLE_SIDED: vertex
// shading shades both sides of every vertex) and the texture code (CLS_HAS_TEXTURES).
bool builds_double_sided(const FeatureSet& features, const LightingSettings& settings);
bool builds_textures(const FeatureSet& features, const LightingSettings& settings);

}  // namespace clshade
