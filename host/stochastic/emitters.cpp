#include "stochastic/emitters.hpp"

#include <numbers>

namespace clshade {

EmitterTable build_emitters(const Scene& scene) {
    EmitterTable table;
    table.triangle_emitter.assign(scene.triangles.size(), CLS_NO_EMITTER);
    std::vector<double> power;
    for (size_t t = 0; t < scene.triangles.size(); ++t) {
        const Material& m = scene.materials[scene.triangle_material[t]];
        if (m.emission == glm::vec3(0.0f)) continue;
        const glm::dvec3 v0(scene.positions[scene.triangles[t].x]);
        const glm::dvec3 e1 = glm::dvec3(scene.positions[scene.triangles[t].y]) - v0;
        const glm::dvec3 e2 = glm::dvec3(scene.positions[scene.triangles[t].z]) - v0;
        const double area = 0.5 * glm::length(glm::cross(e1, e2));
        if (!(area > 0)) continue;
        const double luminance = 0.2126 * m.emission.r + 0.7152 * m.emission.g + 0.0722 * m.emission.b;
        ClsEmitter e{};
        e.v0_x = float(v0.x), e.v0_y = float(v0.y), e.v0_z = float(v0.z);
        e.e1_x = float(e1.x), e.e1_y = float(e1.y), e.e1_z = float(e1.z);
        e.e2_x = float(e2.x), e.e2_y = float(e2.y), e.e2_z = float(e2.z);
        e.le_r = m.emission.r, e.le_g = m.emission.g, e.le_b = m.emission.b;
        e.area = float(area);
        e.two_sided = m.double_sided ? 1u : 0u;
        e.triangle = static_cast<uint32_t>(t);
        e.material = scene.triangle_material[t];
        table.triangle_emitter[t] = static_cast<uint32_t>(table.emitters.size());
        table.emitters.push_back(e);
        // A pure-blue emitter still has some luminance; fall back to area so none gets 0.
        // An emissive texture (texels at most 1) only lowers the power: picking by the factor
        // stays unbiased, each emitter's share merely less well matched.
        power.push_back((luminance > 0 ? luminance : 1e-6) * area * std::numbers::pi * (m.double_sided ? 2 : 1));
    }
    double total = 0;
    for (double p : power) total += p;
    double running = 0;
    for (size_t i = 0; i < table.emitters.size(); ++i) {
        table.emitters[i].pick = float(power[i] / total);
        running += power[i] / total;
        table.emitters[i].cdf = float(running);
    }
    if (!table.emitters.empty()) table.emitters.back().cdf = 1.0f;
    return table;
}

}  // namespace clshade
