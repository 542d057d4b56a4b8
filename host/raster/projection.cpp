#include <algorithm>
#include <cmath>
#include <glm/ext/matrix_clip_space.hpp>
#include <glm/matrix.hpp>

#include "raster/gbuffer.hpp"
#include "raster/validate.hpp"

namespace clshade {

glm::mat4 projection_matrix(const Camera& camera, uint32_t width, uint32_t height) {
    raster::validate_target(width, height);
    raster::validate_camera(camera);
    // The image's shape decides, never the camera's aspectRatio: a file camera keeps its
    // vertical field of view and a wider image shows more at the sides, as glTF viewers fit
    // the viewport. (Applying a 1:1 aspectRatio to a 16:9 image stretched the picture.)
    const float aspect = float(width) / float(height);
    // Orthographic: ymag is kept as yfov is, the half-width follows from the image's shape.
    if (camera.orthographic)
        return glm::orthoRH_NO(-camera.ymag * aspect, camera.ymag * aspect, -camera.ymag, camera.ymag, camera.znear,
                               camera.zfar);
    // OpenGL conventions (right-handed view space looking down -z, clip z in [-w, w]):
    // the rasterizer clips against z >= -w and reads the view depth from clip w = -z_view.
    if (camera.zfar > 0.0f)
        return glm::perspectiveRH_NO(camera.yfov, aspect, camera.znear, camera.zfar);
    return glm::infinitePerspectiveRH(camera.yfov, aspect, camera.znear);
}

PixelRays pixel_rays(const Camera& camera, uint32_t width, uint32_t height) {
    const glm::dmat4 to_world = glm::inverse(glm::dmat4(camera.view));
    const glm::dvec3 right(to_world[0]), up(to_world[1]), forward = -glm::dvec3(to_world[2]);
    const double aspect = double(width) / double(height);  // as projection_matrix: the image's shape
    if (camera.orthographic) {
        const double half_height = double(camera.ymag), half_width = half_height * aspect;
        return {-half_width * right + half_height * up, (2 * half_width / width) * right,
                (-2 * half_height / height) * up, true, forward};
    }
    const double half_height = std::tan(0.5 * double(camera.yfov)), half_width = half_height * aspect;
    return {forward - half_width * right + half_height * up, (2 * half_width / width) * right,
            (-2 * half_height / height) * up, false, forward};
}

float antialiasing_footprint_scale(uint32_t samples) {
    return samples <= 1 ? 1.0f : std::max(0.125f, float(1.0 / std::sqrt(double(samples))));
}

}  // namespace clshade
