// KHR_lights_punctual lights, validated and placed in world space.
#include <cmath>
#include <numbers>
#include <string>

#include "scene/gltf_internal.hpp"

namespace clshade::gltf {
namespace {

// The raw JSON of light `index`, to tell an absent `range` (infinite) from range 0
// (invalid); tinygltf stores both as 0.
const nlohmann::json* raw_light(const nlohmann::json& root, int index) {
    auto ext = root.find("extensions");
    if (ext == root.end() || !ext->is_object()) return nullptr;
    auto khr = ext->find("KHR_lights_punctual");
    if (khr == ext->end() || !khr->is_object()) return nullptr;
    auto lights = khr->find("lights");
    if (lights == khr->end() || !lights->is_array()) return nullptr;
    const auto i = static_cast<std::size_t>(index);
    return i < lights->size() ? &(*lights)[i] : nullptr;
}

}  // namespace

int node_light_index(const tinygltf::Node& node) {
    auto ext = node.extensions.find("KHR_lights_punctual");
    if (ext == node.extensions.end() || !ext->second.IsObject()) return -1;
    const tinygltf::Value& v = ext->second.Get("light");
    return v.IsInt() ? v.GetNumberAsInt() : -1;
}

Light convert_light(const LoadedFile& file, int index, const glm::dmat4& world,
                    const std::string& node_name, const Context& ctx) {
    const tinygltf::Light& src = file.model.lights[static_cast<std::size_t>(index)];
    const std::string what =
        "light " + std::to_string(index) + (src.name.empty() ? "" : " '" + src.name + "'");
    Light l;
    l.name = !src.name.empty()    ? src.name
             : !node_name.empty() ? node_name
                                  : "light" + std::to_string(index);
    if (src.type == "directional") {
        l.type = LightType::Directional;
    } else if (src.type == "point") {
        l.type = LightType::Point;
    } else if (src.type == "spot") {
        l.type = LightType::Spot;
    } else {
        ctx.fail(what + ": unknown type '" + src.type + "'");
    }
    if (!src.color.empty()) {
        if (src.color.size() != 3) ctx.fail(what + " color must have 3 numbers");
        for (int i = 0; i < 3; ++i) {
            l.color[i] =
                to_finite_float(src.color[static_cast<std::size_t>(i)], ctx, what + " color");
            if (l.color[i] < 0.0f) ctx.fail(what + " color must not be negative");
        }
    }
    l.intensity = to_finite_float(src.intensity, ctx, what + " intensity");
    if (l.intensity < 0.0f) ctx.fail(what + " intensity must not be negative");

    const nlohmann::json* raw = raw_light(file.json, index);
    const bool has_range = raw && raw->is_object() && raw->contains("range");
    if (has_range) {
        l.range = to_finite_float(src.range, ctx, what + " range");
        if (!(l.range > 0.0f)) ctx.fail(what + " range must be greater than 0");
    } else {
        l.range = 0.0f;  // infinite
    }
    if (l.type == LightType::Spot) {
        l.inner_cone_angle =
            to_finite_float(src.spot.innerConeAngle, ctx, what + " innerConeAngle");
        l.outer_cone_angle =
            to_finite_float(src.spot.outerConeAngle, ctx, what + " outerConeAngle");
        const float half_pi = std::numbers::pi_v<float> / 2.0f;
        if (!(l.inner_cone_angle >= 0.0f && l.inner_cone_angle < l.outer_cone_angle &&
              l.outer_cone_angle <= half_pi)) {
            ctx.fail(what +
                     ": cone angles must satisfy 0 <= innerConeAngle < outerConeAngle "
                     "<= pi/2");
        }
    }

    // Lights sit at the node's origin and shine down its local -z axis.
    const glm::dvec3 position(world[3]);
    const glm::dvec3 direction = glm::dmat3(world) * glm::dvec3(0.0, 0.0, -1.0);
    const double length = glm::length(direction);
    for (int i = 0; i < 3; ++i) {
        l.position[i] = to_finite_float(position[i], ctx, what + " position");
    }
    if (l.type != LightType::Point) {
        if (!(length > 1e-12) || !std::isfinite(length)) {
            ctx.fail(what + ": its node's transform collapses the light direction");
        }
        l.direction = glm::vec3(direction / length);
    }
    return l;
}

}  // namespace clshade::gltf
