// The double-precision shading the references share: scale-safe normalisation, punctual
// lights, and the BRDF terms of the three models with the guards of docs/LIGHTING.md.
// Written apart from kernels/lighting.h, so a bug in either cannot hide in shared code.
#pragma once

#include <glm/glm.hpp>

#include "passes/lighting_settings.hpp"
#include "reference/direct_lighting_reference.hpp"
#include "scene/scene.hpp"

namespace clshade::ref {

// Normalises by the largest component first (the kernel's rule); false for zero/inf/NaN.
bool normalize(glm::dvec3 v, glm::dvec3& unit, double& length);

// Each channel at most FLT_MAX: the kernel's saturation.
glm::dvec3 clamp_finite(glm::dvec3 v);

// x^n with 0^0 := 1.
double pow01(double x, double n);

struct Incident {
    glm::dvec3 L, E;  // unit direction to the light; colour x intensity x attenuation
};

// False when the light cannot reach P (zero distance, outside cone or range).
// `inverse_square` false: no falloff with distance (--falloff none).
bool light_at(const Light& light, glm::dvec3 P, Incident& incident, bool inverse_square = true);

// Reflected light (diffuse + specular, times the cosine in the physical normalisation) and
// its error scale.
ShadedPoint reflect_light(const LightingSettings& settings, const Material& material, glm::dvec3 N, glm::dvec3 V,
                          bool has_view, const Incident& incident);

// The most reflect_light's colour can change, each channel, for any unit normal within
// `delta` (a chord) of N: the diffuse term by at most delta per unit of its scale (not at all
// where it stays unlit); the
// specular term, monotone in its lobe's argument x and (physical) its cosine, over the ranges
// those take (x by at most 4 delta for Phong's reflected vector, delta for Blinn-Phong's
// N.H), its guards (N.L > 0, N.V > 0) either way where delta can cross them.
glm::dvec3 normal_change_bound(const LightingSettings& settings, const Material& material, glm::dvec3 N,
                               glm::dvec3 V, bool has_view, const Incident& incident, double delta);

}  // namespace clshade::ref
