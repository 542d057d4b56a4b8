// Cameras: glTF perspective cameras placed by their node, and the framing camera used
// when a scene has none.
#include <algorithm>
#include <cmath>
#include <limits>
#include <glm/gtc/matrix_transform.hpp>
#include <numbers>
#include <string>

#include "scene/gltf_internal.hpp"

namespace clshade {

namespace {
// A framed sphere's smallest radius relative to its centre's distance from the origin: the
// eye sits ~3 radii from the centre, which float must tell apart (2^-23 = 1.2e-7 relative).
constexpr double kMinFrameRadius = 1e-4;
}  // namespace

bool frame_is_too_small(glm::vec3 bounds_min, glm::vec3 bounds_max) {
    const glm::dvec3 lo(bounds_min), hi(bounds_max), centre = 0.5 * (lo + hi);
    const double extent = std::max({std::fabs(centre.x), std::fabs(centre.y), std::fabs(centre.z)});
    const double radius = 0.5 * glm::length(hi - lo);
    return radius > 0.0 && radius < kMinFrameRadius * extent;
}

Camera frame_bounds(glm::vec3 bounds_min, glm::vec3 bounds_max, float aspect) {
    const glm::dvec3 lo(bounds_min), hi(bounds_max);
    const glm::dvec3 centre = 0.5 * (lo + hi);
    // The bounding sphere of the box, at any scale (a 1e-8 scene at the origin is framed as
    // closely as a 1e20 one). A point, or a box much smaller than its distance from the
    // origin, still needs a radius of 1e-4 of that distance so that the eye stays
    // distinguishable from the centre in float (frame_is_too_small says when that happens);
    // a single point at the origin gets radius 1.
    const double extent = std::max({std::fabs(centre.x), std::fabs(centre.y), std::fabs(centre.z)});
    double radius = std::max(0.5 * glm::length(hi - lo), kMinFrameRadius * extent);
    if (!(radius > 0.0)) radius = 1.0;

    Camera cam;
    cam.yfov = 0.8f;
    cam.aspect = aspect > 0.0f ? aspect : 0.0f;
    // aspect 0 ("take it from the image") frames for a square image: wider images then
    // only see more at the sides; taller ones would crop the top and bottom.
    const double framing_aspect = aspect > 0.0f ? static_cast<double>(aspect) : 1.0;
    const double half_v = 0.5 * static_cast<double>(cam.yfov);
    const double half_h = std::atan(std::tan(half_v) * framing_aspect);
    const double half = std::min(half_v, half_h);
    // The sphere is tangent to the view cone at distance r / sin(half fov); 10 % margin.
    const double distance = 1.1 * radius / std::sin(half);

    const glm::dvec3 dir = glm::normalize(glm::dvec3(0.0, 0.35, 1.0));
    const glm::dvec3 eye = centre + dir * distance;
    cam.position = glm::vec3(eye);
    cam.view = glm::mat4(glm::lookAt(eye, centre, glm::dvec3(0.0, 1.0, 0.0)));
    cam.znear = static_cast<float>(0.5 * std::max(distance - radius, distance * 1e-3));
    cam.zfar = 0.0f;
    return cam;
}

glm::vec3 to_viewer(const Camera& camera) {
    const glm::dmat4 to_world = glm::inverse(glm::dmat4(camera.view));
    return glm::vec3(glm::normalize(glm::dvec3(to_world[2])));
}

namespace gltf {

Camera convert_camera(const tinygltf::Camera& src, const glm::dmat4& world, const Context& ctx,
                      const std::string& what) {
    Camera cam;
    if (src.type == "orthographic") {
        const tinygltf::OrthographicCamera& o = src.orthographic;
        cam.orthographic = true;
        cam.xmag = to_finite_float(o.xmag, ctx, what + " xmag");
        cam.ymag = to_finite_float(o.ymag, ctx, what + " ymag");
        if (!(cam.xmag > 0.0f) || !(cam.ymag > 0.0f)) ctx.fail(what + " xmag and ymag must be greater than 0");
        cam.znear = to_finite_float(o.znear, ctx, what + " znear");
        if (!(cam.znear >= 0.0f)) ctx.fail(what + " znear must not be negative");
        cam.zfar = to_finite_float(o.zfar, ctx, what + " zfar");
        if (!(cam.zfar > cam.znear))
            ctx.fail(what + " zfar must be greater than znear (an orthographic camera needs one)");
    } else {
        const tinygltf::PerspectiveCamera& p = src.perspective;
        cam.yfov = to_finite_float(p.yfov, ctx, what + " yfov");
        if (!(cam.yfov > 0.0f && cam.yfov < std::numbers::pi_v<float>)) {
            ctx.fail(what + " yfov must be in (0, pi)");
        }
        cam.aspect = to_finite_float(p.aspectRatio, ctx, what + " aspectRatio");
        if (cam.aspect < 0.0f) ctx.fail(what + " aspectRatio must not be negative");
        cam.znear = to_finite_float(p.znear, ctx, what + " znear");
        if (!(cam.znear > 0.0f)) ctx.fail(what + " znear must be greater than 0");
        cam.zfar = to_finite_float(p.zfar, ctx, what + " zfar");
        if (cam.zfar != 0.0f && !(cam.zfar > cam.znear)) {
            ctx.fail(what + " zfar must be greater than znear");
        }
    }

    // The view matrix inverts the node's rigid part: scale (and shear) are removed by
    // orthonormalising the axes, keeping the node's -z as the viewing direction.
    const glm::dvec3 origin(world[3]);
    glm::dvec3 x(world[0]), y(world[1]), z(world[2]);
    const double lz = glm::length(z);
    if (!(lz > 1e-12) || !std::isfinite(lz))
        ctx.fail(what + ": its node's transform is degenerate");
    z /= lz;
    y -= glm::dot(y, z) * z;
    const double ly = glm::length(y);
    if (!(ly > 1e-12) || !std::isfinite(ly))
        ctx.fail(what + ": its node's transform is degenerate");
    y /= ly;
    x = glm::cross(y, z);
    glm::dmat4 rigid(1.0);
    rigid[0] = glm::dvec4(x, 0.0);
    rigid[1] = glm::dvec4(y, 0.0);
    rigid[2] = glm::dvec4(z, 0.0);
    rigid[3] = glm::dvec4(origin, 1.0);
    for (int i = 0; i < 3; ++i) {
        cam.position[i] = to_finite_float(origin[i], ctx, what + " position");
    }
    const glm::dmat4 view = glm::inverse(rigid);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!(std::fabs(view[c][r]) <= double(std::numeric_limits<float>::max())))
                ctx.fail(what + ": its view matrix overflows single precision (the camera at (" +
                         std::to_string(origin.x) + ", " + std::to_string(origin.y) + ", " + std::to_string(origin.z) +
                         ") is too far from the origin; move the scene closer to it)");
    cam.view = glm::mat4(view);
    return cam;
}

}  // namespace gltf
}  // namespace clshade
