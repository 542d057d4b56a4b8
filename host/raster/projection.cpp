#include <glm/ext/matrix_clip_space.hpp>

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
    // OpenGL conventions (right-handed view space looking down -z, clip z in [-w, w]):
    // the rasterizer clips against z >= -w and reads the view depth from clip w = -z_view.
    if (camera.zfar > 0.0f)
        return glm::perspectiveRH_NO(camera.yfov, aspect, camera.znear, camera.zfar);
    return glm::infinitePerspectiveRH(camera.yfov, aspect, camera.znear);
}

}  // namespace clshade
