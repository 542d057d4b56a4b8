#include "scene/procedural.hpp"

#include <cmath>
#include <numbers>

#include <glm/gtc/matrix_transform.hpp>

namespace clshade {

namespace {

constexpr float pi = std::numbers::pi_v<float>;

void add_triangle(Scene& s, uint32_t a, uint32_t b, uint32_t c, uint32_t material) {
    s.triangles.emplace_back(a, b, c);
    s.triangle_material.push_back(material);
}

}  // namespace

Material phong_material(glm::vec3 kd, glm::vec3 ks, float ns, bool double_sided) {
    Material m;
    m.kd = kd;
    m.ka = kd;
    m.ks = ks;
    m.ns = ns;
    m.double_sided = double_sided;
    return m;
}

void append_uv_sphere(Scene& s, glm::vec3 centre, float radius, uint32_t segments, uint32_t rings, uint32_t mat) {
    const auto first = static_cast<uint32_t>(s.positions.size());
    const auto first_triangle = static_cast<uint32_t>(s.triangles.size());
    for (uint32_t r = 0; r <= rings; ++r) {
        const float theta = pi * float(r) / float(rings);
        for (uint32_t k = 0; k <= segments; ++k) {
            const float phi = 2 * pi * float(k) / float(segments);
            glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi));
            s.positions.push_back(centre + radius * n);
            s.normals.push_back(n);
        }
    }
    const uint32_t row = segments + 1;
    for (uint32_t r = 0; r < rings; ++r) {
        for (uint32_t k = 0; k < segments; ++k) {
            uint32_t a = first + r * row + k, b = a + 1, c = a + row, d = c + 1;
            if (r != 0) add_triangle(s, a, c, b, mat);
            if (r != rings - 1) add_triangle(s, b, c, d, mat);
        }
    }
    s.meshes.push_back({"sphere", first_triangle, static_cast<uint32_t>(s.triangles.size()) - first_triangle});
}

void append_grid(Scene& s, glm::vec3 origin, glm::vec3 u, glm::vec3 v, uint32_t cells, uint32_t mat) {
    const auto first = static_cast<uint32_t>(s.positions.size());
    const auto first_triangle = static_cast<uint32_t>(s.triangles.size());
    const glm::vec3 n = glm::normalize(glm::cross(u, v));
    for (uint32_t j = 0; j <= cells; ++j)
        for (uint32_t i = 0; i <= cells; ++i) {
            s.positions.push_back(origin + u * (float(i) / float(cells)) + v * (float(j) / float(cells)));
            s.normals.push_back(n);
        }
    for (uint32_t j = 0; j < cells; ++j)
        for (uint32_t i = 0; i < cells; ++i) {
            uint32_t a = first + j * (cells + 1) + i, b = a + 1, c = a + cells + 1, d = c + 1;
            add_triangle(s, a, b, d, mat);
            add_triangle(s, a, d, c, mat);
        }
    s.meshes.push_back({"grid", first_triangle, static_cast<uint32_t>(s.triangles.size()) - first_triangle});
}

void finish_scene(Scene& s, glm::vec3 eye, glm::vec3 target, float yfov) {
    s.bounds_min = s.bounds_max = s.positions.empty() ? glm::vec3(0) : s.positions[0];
    for (const auto& p : s.positions) {
        s.bounds_min = glm::min(s.bounds_min, p);
        s.bounds_max = glm::max(s.bounds_max, p);
    }
    s.camera.position = eye;
    s.camera.view = glm::lookAt(eye, target, glm::vec3(0, 1, 0));
    s.camera.yfov = yfov;
    s.camera.znear = 0.05f;
    s.camera.zfar = 0.0f;
    s.has_camera = true;
}

}  // namespace clshade
