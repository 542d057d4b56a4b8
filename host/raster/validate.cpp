#include "raster/validate.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "common/error.hpp"

namespace clshade::raster {

void validate_target(uint32_t width, uint32_t height) {
    if (width == 0 || height == 0 || width > kMaxImageSide || height > kMaxImageSide ||
        uint64_t(width) * height > kMaxImagePixels) {
        throw InputError("image size " + std::to_string(width) + "x" + std::to_string(height) +
                         " is not supported (each side 1 to " + std::to_string(kMaxImageSide) +
                         ", at most " + std::to_string(kMaxImagePixels) + " pixels)");
    }
}

void validate_camera(const Camera& camera) {
    // Written as !(ok) so that NaN fails too.
    if (camera.orthographic) {
        if (!(camera.ymag > 0.0f) || !std::isfinite(camera.ymag))
            throw InputError("orthographic camera ymag " + std::to_string(camera.ymag) + " must be > 0");
        if (!(camera.znear >= 0.0f) || !std::isfinite(camera.znear))
            throw InputError("orthographic camera znear " + std::to_string(camera.znear) + " must be >= 0");
        if (!(camera.zfar > camera.znear && std::isfinite(camera.zfar)))
            throw InputError("orthographic camera zfar " + std::to_string(camera.zfar) +
                             " must be finite and greater than znear");
    } else {
        if (!(camera.yfov > 0.0f && camera.yfov < std::numbers::pi_v<float>))
            throw InputError("camera yfov " + std::to_string(camera.yfov) +
                             " must lie strictly between 0 and pi radians");
        if (!(camera.znear > 0.0f) || !std::isfinite(camera.znear))
            throw InputError("camera znear " + std::to_string(camera.znear) + " must be > 0");
        if (!(camera.zfar == 0.0f || (camera.zfar > camera.znear && std::isfinite(camera.zfar))))
            throw InputError("camera zfar " + std::to_string(camera.zfar) +
                             " must be 0 (infinite) or greater than znear");
    }
    if (!(camera.aspect == 0.0f || (camera.aspect > 0.0f && std::isfinite(camera.aspect))))
        throw InputError("camera aspect " + std::to_string(camera.aspect) +
                         " must be 0 (from the image) or > 0");
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(camera.view[c][r]))
                throw InputError("camera view matrix is not finite: the camera or the scene lies beyond "
                                 "single precision's range (coordinates near 3.4e38)");
}

void validate_footprint_scale(float scale) {
    if (!(scale >= 0.0f && scale <= 1.0f))  // NaN fails too
        throw InputError("texture footprint scale " + std::to_string(scale) + " must be in [0, 1]");
}

void validate_subpixel_offset(glm::vec2 offset) {
    // Written as !(ok) so that NaN fails too; infinity fails the bound.
    for (int k = 0; k < 2; ++k)
        if (!(std::fabs(offset[k]) <= kMaxSubpixelOffset))
            throw InputError(std::string("sub-pixel offset ") + (k == 0 ? "x " : "y ") +
                             std::to_string(offset[k]) + " must be finite and at most " +
                             std::to_string(int(kMaxSubpixelOffset)) + " pixels from the pixel centre");
}

void validate_scene(const Scene& scene) {
    size_t vertices = scene.positions.size();
    if (scene.triangle_material.size() != scene.triangles.size())
        throw InputError("scene has " + std::to_string(scene.triangles.size()) + " triangles but " +
                         std::to_string(scene.triangle_material.size()) + " triangle materials");
    for (size_t t = 0; t < scene.triangles.size(); ++t) {
        const glm::uvec3& tri = scene.triangles[t];
        if (tri.x >= vertices || tri.y >= vertices || tri.z >= vertices)
            throw InputError("triangle " + std::to_string(t) + " uses a vertex index beyond the " +
                             std::to_string(vertices) + " vertices");
        if (scene.triangle_material[t] >= scene.materials.size())
            throw InputError("triangle " + std::to_string(t) + " uses material " +
                             std::to_string(scene.triangle_material[t]) + " of " +
                             std::to_string(scene.materials.size()));
    }
}

}  // namespace clshade::raster
