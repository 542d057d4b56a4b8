// The G-buffer: what the rasterizer hands to the kernels. Structure of arrays over the
// covered pixels only, in ascending pixel order, so kernels run over exactly the pixels
// that need shading and can load consecutive pixels as vectors.
#pragma once

#include <cstdint>
#include <vector>

#include "common/default_init_allocator.hpp"
#include "scene/scene.hpp"

namespace clshade {

// The rays of projection_matrix's pixels at image point (sx, sy) (pixel x spans [x, x + 1),
// y = 0 is the top row), with v = corner + sx step_x + sy step_y:
//   perspective: from the eye along v, a vector of unit depth along the viewing axis (so a
//                point at view depth z is eye + z v);
//   orthographic: from eye + v (v in the image plane through the eye) along `forward`.
struct PixelRays {
    glm::dvec3 corner{0.0}, step_x{0.0}, step_y{0.0};
    bool orthographic = false;
    glm::dvec3 forward{0, 0, -1};  // the viewing axis, unit
};

struct GBuffer {
    uint32_t width = 0, height = 0;
    // The camera's pixel rays for this image (pixel_rays), their steps scaled by
    // RasterOptions::footprint_scale: where texture footprints come from (kernels/texture.h).
    // A G-buffer made without a camera keeps the zero steps, which give no footprint (every
    // texture sampled at its finest level).
    PixelRays rays;

    // Sample i belongs to pixel pixel[i] = y * width + x (y = 0 is the top row).
    UninitialisedVector<uint32_t> pixel;

    UninitialisedVector<float> px, py, pz;  // world position
    UninitialisedVector<float> nx, ny, nz;  // interpolated shading normal, unit length
    UninitialisedVector<float> gx, gy, gz;  // geometric (face) normal, unit length
    // Both normals face the camera side of a double-sided triangle seen from behind.

    UninitialisedVector<uint32_t> material;  // index into Scene::materials
    UninitialisedVector<uint32_t> triangle;  // index into Scene::triangles
    // Perspective-correct barycentrics of vertices 1 and 2 of the triangle; the weight
    // of vertex 0 is 1 - b1 - b2.
    UninitialisedVector<float> b1, b2;
    UninitialisedVector<float> depth;  // view-space distance along the camera axis (> 0)

    size_t covered() const { return pixel.size(); }
};

struct RasterOptions {
    unsigned threads = 0;  // 0: std::thread::hardware_concurrency()
    // Where in its pixel each pixel is sampled, in pixels from the centre: pixel (x, y) sees
    // the screen point (x + 0.5 + offset.x, y + 0.5 + offset.y), y down, as if every vertex
    // moved by -offset. Coverage, depth and interpolation all move with it (a jittered
    // projection, as multi-sampling and temporal antialiasing use). Finite, each component
    // at most raster::kMaxSubpixelOffset pixels; {0, 0} gives bit for bit the unjittered image.
    glm::vec2 subpixel_offset{0.0f, 0.0f};
    // Texture footprints (GBuffer::rays' steps) in pixels: 1 for one sample per pixel; less
    // where several samples share the pixel (antialiasing_footprint_scale).
    float footprint_scale = 1.0f;
};

// The footprint of each of `samples` samples spread over a pixel: 1 / sqrt(samples), at least
// 1/8 (pbrt-v4's rule for its ray differentials), so that N samples, each filtered over its share
// of the pixel, do not blur the texture N times over; 1 for one sample.
float antialiasing_footprint_scale(uint32_t samples);

// Rasterizes every triangle of the scene seen through `camera` into a width x height
// G-buffer. Watertight (top-left fill rule on fixed-point coordinates), z-buffered,
// clipped against the near plane; back faces are culled unless the material is
// double-sided.
GBuffer rasterize(const Scene& scene, const Camera& camera, uint32_t width, uint32_t height,
                  const RasterOptions& options = {});

// The camera's projection for an image of this size (aspect 0 taken from the image).
glm::mat4 projection_matrix(const Camera& camera, uint32_t width, uint32_t height);

PixelRays pixel_rays(const Camera& camera, uint32_t width, uint32_t height);

}  // namespace clshade
