#include "reference/reference_shading.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <numbers>

namespace clshade::ref {

using glm::dvec3;


namespace {

constexpr double float_max = FLT_MAX;
constexpr double min_light_distance = 1e-10;  // CLS_MIN_LIGHT_DISTANCE

}  // namespace

dvec3 clamp_finite(dvec3 v) { return {std::fmin(v.x, float_max), std::fmin(v.y, float_max), std::fmin(v.z, float_max)}; }

// Normalises by the largest component first (the kernel's rule); false for zero/inf/NaN.
bool normalize(dvec3 v, dvec3& unit, double& length) {
    double m = std::fmax(std::fmax(std::fabs(v.x), std::fabs(v.y)), std::fabs(v.z));
    if (!(m > 0.0) || !std::isfinite(m)) return false;
    dvec3 s = v / m;
    double l = std::sqrt(glm::dot(s, s));
    unit = s / l;
    length = m * l;
    return true;
}

double pow01(double x, double n) {
    if (n == 0.0) return 1.0;  // 0^0 := 1, a constant lobe
    if (x <= 0.0) return 0.0;
    return std::pow(x, n);
}

bool light_at(const Light& light, dvec3 P, Incident& in, bool inverse_square) {
    dvec3 colour = dvec3(light.color) * double(light.intensity);
    if (light.type == LightType::Directional) {
        in.L = -dvec3(light.direction);
        in.E = colour;
        return true;
    }
    double d;
    if (!normalize(dvec3(light.position) - P, in.L, d)) return false;
    d = std::max(d, min_light_distance);
    double attenuation = inverse_square ? 1.0 / (d * d) : 1.0;
    if (light.range > 0) attenuation *= std::clamp(1.0 - std::pow(d / light.range, 4.0), 0.0, 1.0);
    if (light.type == LightType::Spot) {
        // KHR_lights_punctual: smooth step between the outer and inner cone, squared.
        double cos_outer = std::cos(double(light.outer_cone_angle));
        double scale = 1.0 / std::max(std::cos(double(light.inner_cone_angle)) - cos_outer, 1e-3);
        double a = std::clamp(-glm::dot(dvec3(light.direction), in.L) * scale - cos_outer * scale, 0.0, 1.0);
        attenuation *= a * a;
    }
    if (!(attenuation > 0)) return false;
    in.E = clamp_finite(colour * attenuation);
    return true;
}

ShadedPoint reflect_light(const LightingSettings& s, const Material& m, dvec3 N, dvec3 V, bool has_view,
                          const Incident& in) {
    const bool physical = s.normalization == Normalization::Physical;
    const double pi = std::numbers::pi;
    const dvec3 diffuse_scale = dvec3(m.kd) * (physical ? 1.0 / pi : 1.0) * in.E;
    ShadedPoint out;
    // Even an unlit side can be lit by the float kernel's cosine being a hair above 0.
    out.error_scale = diffuse_scale;
    double cos_theta = glm::dot(N, in.L);
    if (!(cos_theta > 0)) return out;
    cos_theta = std::min(cos_theta, 1.0);
    out.colour = clamp_finite(diffuse_scale * cos_theta);
    const dvec3 ks(m.ks);
    // No highlight for a viewer behind the shading surface (this also keeps L + V from 0).
    if (s.model == LightingModel::Lambert || !has_view || !(glm::dot(N, V) > 0) || ks == dvec3(0.0)) return out;

    const double n = m.ns;
    double x, norm, conditioning = 1.0;
    if (s.model == LightingModel::Phong) {
        dvec3 R = 2.0 * cos_theta * N - in.L;
        x = std::clamp(glm::dot(V, R), 0.0, 1.0);
        norm = (n + 2.0) / (2.0 * pi);
    } else {
        dvec3 H;
        double length = 0;
        x = normalize(in.L + V, H, length) ? std::clamp(glm::dot(N, H), 0.0, 1.0) : 0.0;
        conditioning = 2.0 / std::max(length, 1e-300);
        norm = (n + 8.0) / (8.0 * pi);
    }
    const dvec3 specular_scale = physical ? ks * norm * in.E : ks * in.E;  // before cosine and lobe
    const double specular_cos = physical ? cos_theta : 1.0;  // classic Phong has no cosine
    out.colour = clamp_finite(out.colour + clamp_finite(specular_scale * (pow01(x, n) * specular_cos)));
    out.error_scale += specular_scale * ((1.0 + 0.61 * std::sqrt(n)) * conditioning);
    return out;
}

dvec3 normal_change_bound(const LightingSettings& s, const Material& m, dvec3 N, dvec3 V, bool has_view,
                          const Incident& in, double delta) {
    const bool physical = s.normalization == Normalization::Physical;
    const double pi = std::numbers::pi;
    // The cosine moves by at most delta, and the diffuse term is monotone in it (clamped to
    // [0, 1]): unlit on both sides of delta, it does not move at all.
    const double c = glm::dot(N, in.L), cv = glm::dot(N, V);
    const double cos_theta = std::clamp(c, 0.0, 1.0), cos_high = std::clamp(c + delta, 0.0, 1.0),
                 cos_low = std::clamp(c - delta, 0.0, 1.0);
    dvec3 change = dvec3(m.kd) * (physical ? 1.0 / pi : 1.0) * in.E *
                   std::max(cos_high - cos_theta, cos_theta - cos_low);
    const dvec3 ks(m.ks);
    if (s.model == LightingModel::Lambert || !has_view || ks == dvec3(0.0)) return change;
    if (!(c + delta > 0) || !(cv + delta > 0)) return change;  // no highlight for any such normal
    const bool surely_lit = c - delta > 0 && cv - delta > 0, lit = c > 0 && cv > 0;
    const double n = m.ns;
    double x, spread, norm;
    if (s.model == LightingModel::Phong) {
        x = std::clamp(glm::dot(V, 2.0 * cos_theta * N - in.L), 0.0, 1.0);
        spread = 4.0 * delta;  // R' - R = 2 ((c' - c) N' + c (N' - N))
        norm = (n + 2.0) / (2.0 * pi);
    } else {
        dvec3 H;
        double length = 0;
        x = normalize(in.L + V, H, length) ? std::clamp(glm::dot(N, H), 0.0, 1.0) : 0.0;
        spread = delta;
        norm = (n + 8.0) / (8.0 * pi);
    }
    const dvec3 specular_scale = physical ? ks * norm * in.E : ks * in.E;
    auto term = [&](double xx, double cc) { return pow01(xx, n) * (physical ? cc : 1.0); };
    const double nominal = lit ? term(x, cos_theta) : 0.0;
    const double highest = term(std::min(x + spread, 1.0), cos_high);
    const double lowest = surely_lit ? term(std::max(x - spread, 0.0), cos_low) : 0.0;
    return clamp_finite(change + specular_scale * std::max(highest - nominal, nominal - lowest));
}

}  // namespace clshade::ref
