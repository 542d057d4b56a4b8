// What a scene gets when nothing in it gives light (no punctual light, no emissive material,
// no ambient term): glTF sample models mostly carry none, and rendered as they are they came
// out as black silhouettes with no word of why. Sample viewers light such scenes by default;
// clshade does too, and says so.
#pragma once

#include <string>

#include "scene/scene.hpp"

namespace clshade {

// none: render unlit (black); headlight: a white directional light of intensity 1 along the
// camera's viewing direction (every surface facing the camera is lit, as in viewers'
// "headlight" mode); environment: uniform light from everywhere, as the direct pass's
// ambient term (ambient 1) or the path tracer's environment (radiance 1).
enum class DefaultLight { None, Headlight, Environment };

DefaultLight parse_default_light(const std::string& name);  // InputError for other names
std::string to_string(DefaultLight light);

// True when the scene has a punctual light or an emissive material, or, for the direct pass,
// an ambient term (the path tracer has none). An unlit material (KHR_materials_unlit) counts for
// the path tracer alone: it emits its colour there and lights what faces it, while the direct
// pass only shows it, so a scene whose other surfaces have no light still gets a default light.
bool has_light_sources(const Scene& scene, bool for_direct_pass = true);

// False when every triangle's material is unlit: the scene looks the same with light or without,
// so it needs no default light and no warning.
bool needs_light(const Scene& scene);

// True when emissive materials are the scene's only light (no punctual light, no ambient
// term): the direct pass then shows the emitters and lights nothing else.
bool lit_only_by_emission(const Scene& scene);

// The headlight for `camera`: directional, white, intensity 1, travelling along the view.
Light headlight(const Camera& camera);

}  // namespace clshade
