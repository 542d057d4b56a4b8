// Primitive assembly: glTF triangle lists, strips and fans become triangle lists, and
// primitives without normals get smooth ones.
#include <cmath>
#include <string>
#include <vector>

#include "scene/gltf_internal.hpp"

namespace clshade::gltf {

std::vector<glm::uvec3> triangulate(int mode, const std::vector<std::uint32_t>& v,
                                    const Context& ctx, const std::string& what) {
    std::vector<glm::uvec3> out;
    const std::size_t n = v.size();
    if (mode == TINYGLTF_MODE_TRIANGLES) {
        if (n % 3 != 0) {
            ctx.fail(what + ": " + std::to_string(n) +
                     " vertices/indices is not a multiple of 3 for a triangle list");
        }
        out.reserve(n / 3);
        for (std::size_t i = 0; i + 2 < n; i += 3) out.emplace_back(v[i], v[i + 1], v[i + 2]);
    } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        // glTF 2.0 §3.7.2.1: triangle i is (v_i, v_{i+1+i%2}, v_{i+2-i%2}); odd triangles
        // swap their last two vertices so that every triangle keeps the strip's winding.
        if (n >= 3) out.reserve(n - 2);
        for (std::size_t i = 0; i + 2 < n; ++i) {
            const std::size_t odd = i % 2;
            out.emplace_back(v[i], v[i + 1 + odd], v[i + 2 - odd]);
        }
    } else if (mode == TINYGLTF_MODE_TRIANGLE_FAN) {
        // glTF 2.0: triangle i is (v_{i+1}, v_{i+2}, v_0).
        if (n >= 3) out.reserve(n - 2);
        for (std::size_t i = 0; i + 2 < n; ++i) out.emplace_back(v[i + 1], v[i + 2], v[0]);
    } else {
        ctx.fail(what + ": unsupported primitive mode " + std::to_string(mode));
    }
    return out;
}

std::vector<glm::vec3> generate_normals(const std::vector<glm::vec3>& positions,
                                        const std::vector<glm::uvec3>& triangles) {
    // The unnormalised cross product has length 2·area, so summing it weights each face
    // by its area. Sums are in double: large meshes of small faces lose little precision.
    std::vector<glm::dvec3> sum(positions.size(), glm::dvec3(0.0));
    std::vector<glm::dvec3> first_face(positions.size(), glm::dvec3(0.0));
    for (const glm::uvec3& t : triangles) {
        const glm::dvec3 a(positions[t.x]), b(positions[t.y]), c(positions[t.z]);
        const glm::dvec3 face = glm::cross(b - a, c - a);
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t i = t[k];
            sum[i] += face;
            if (first_face[i] == glm::dvec3(0.0)) first_face[i] = face;
        }
    }
    std::vector<glm::vec3> normals(positions.size());
    for (std::size_t i = 0; i < positions.size(); ++i) {
        // Opposite faces can cancel: fall back to one face's normal, then to +z (a vertex
        // only degenerate faces touch has no meaningful normal; any unit vector will do).
        glm::dvec3 n = sum[i];
        if (!(glm::dot(n, n) > 0.0)) n = first_face[i];
        const double len = std::sqrt(glm::dot(n, n));
        normals[i] = (len > 0.0 && std::isfinite(len)) ? glm::vec3(n / len) : glm::vec3(0, 0, 1);
    }
    return normals;
}

}  // namespace clshade::gltf
