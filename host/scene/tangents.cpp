// Tangents for normal textures where a primitive gives none (glTF's TANGENT is optional).
//
// glTF asks for MikkTSpace's tangents. This follows its per-vertex rules without its vertex
// splitting: each triangle's tangent dP/du and bitangent dP/dv from its positions and the
// normal texture's coordinates (the texture's +u and +v on the surface), summed at its
// corners weighted by the corner's angle (MikkTSpace's weight), then made perpendicular to
// the vertex normal (Gram-Schmidt) and unit. The sign w makes w cross(N, T) point along -v,
// up in the image (glTF's +Y of a tangent-space normal; texture coordinates run down the
// image): w = -1 where the summed bitangent lies on cross(N, T)'s side. MikkTSpace would
// split a vertex whose triangles disagree on that side (a mirrored UV seam); here such a
// vertex takes the side of the larger sum. The sums are in double. The coordinates are the
// ones the texture is sampled at, after its KHR_texture_transform (its rotation and scale turn
// and mirror the frame; the offset moves nothing), as the glTF sample viewer derives tangents
// it is not given; a file's TANGENT is kept as it is, as the viewer keeps it.
#include "scene/tangents.hpp"

#include <cmath>
#include <vector>

namespace clshade {

namespace {

// The angle at corner a of triangle (a, b, c), in [0, pi]; 0 for a degenerate corner.
double corner_angle(glm::dvec3 a, glm::dvec3 b, glm::dvec3 c) {
    const glm::dvec3 u = b - a, v = c - a;
    const double s = glm::length(glm::cross(u, v)), d = glm::dot(u, v);
    return s > 0.0 || d != 0.0 ? std::atan2(s, d) : 0.0;
}

// A unit vector perpendicular to unit n (for vertices with no usable texture direction).
glm::dvec3 any_perpendicular(glm::dvec3 n) {
    const glm::dvec3 axis = std::fabs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    return glm::normalize(glm::cross(axis, n));
}

// A step d in texture coordinates after transform t's linear part: the scale, then the
// rotation as texture_coordinate (host/scene/alpha_mask.cpp) applies it.
glm::dvec2 transformed_step(const TextureTransform& t, glm::dvec2 d) {
    if (t.rotation == 0.0f && t.scale == glm::vec2(1.0f)) return d;
    const double c = std::cos(double(t.rotation)), s = std::sin(double(t.rotation));
    const double su = double(t.scale.x) * d.x, sv = double(t.scale.y) * d.y;
    return {c * su + s * sv, c * sv - s * su};
}

}  // namespace

void generate_tangents(Scene& scene) {
    const size_t n = scene.positions.size();
    scene.tangents.resize(n, glm::vec4(0.0f));
    std::vector<glm::dvec3> tangent(n, glm::dvec3(0.0)), bitangent(n, glm::dvec3(0.0));
    for (size_t t = 0; t < scene.triangles.size(); ++t) {
        const Material& m = scene.materials[scene.triangle_material[t]];
        if (m.normal_texture.index < 0) continue;
        const std::vector<glm::vec2>& uv = scene.texcoord_set(m.normal_texture.texcoord);
        const glm::uvec3 v = scene.triangles[t];
        const glm::dvec3 p0(scene.positions[v.x]), p1(scene.positions[v.y]), p2(scene.positions[v.z]);
        const glm::dvec2 t0(uv[v.x]);
        const glm::dvec2 d1 = transformed_step(m.normal_texture.transform, glm::dvec2(uv[v.y]) - t0);
        const glm::dvec2 d2 = transformed_step(m.normal_texture.transform, glm::dvec2(uv[v.z]) - t0);
        const glm::dvec3 e1 = p1 - p0, e2 = p2 - p0;
        const double det = d1.x * d2.y - d2.x * d1.y;
        if (!(std::fabs(det) > 0.0)) continue;  // the texture is degenerate here: no direction
        const glm::dvec3 du = (e1 * d2.y - e2 * d1.y) / det, dv = (e2 * d1.x - e1 * d2.x) / det;
        const double angle[3] = {corner_angle(p0, p1, p2), corner_angle(p1, p2, p0),
                                 corner_angle(p2, p0, p1)};
        for (int k = 0; k < 3; ++k) {
            tangent[v[k]] += angle[k] * du;
            bitangent[v[k]] += angle[k] * dv;
        }
    }
    for (size_t i = 0; i < n; ++i) {
        if (scene.tangents[i].w != 0.0f) continue;  // given by the file
        const glm::dvec3 normal(scene.normals[i]);
        glm::dvec3 t = tangent[i] - normal * glm::dot(normal, tangent[i]);
        const double len = glm::length(t);
        t = len > 0.0 && std::isfinite(len) ? t / len : any_perpendicular(normal);
        const double w = glm::dot(glm::cross(normal, t), bitangent[i]) > 0.0 ? -1.0 : 1.0;
        scene.tangents[i] = glm::vec4(glm::vec3(t), float(w));
    }
}

}  // namespace clshade
