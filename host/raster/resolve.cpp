#include "raster/resolve.hpp"

#include <algorithm>
#include <cmath>

#include "common/parallel.hpp"

namespace clshade::raster {
namespace {

constexpr uint32_t kRowsPerBlock = 16;
// Direct-mapped cache of per-triangle values: neighbouring pixels mostly share a triangle.
constexpr uint32_t kCacheSlots = 64;

// Per-triangle values shared by all its pixels.
struct TriangleCache {
    uint32_t id = kNoTriangle;
    glm::dvec3 p[3] = {glm::dvec3(0.0), glm::dvec3(0.0), glm::dvec3(0.0)};
    glm::dvec3 n[3] = {glm::dvec3(0.0), glm::dvec3(0.0), glm::dvec3(0.0)};
    glm::vec3 geometric{0.0f};  // unit face normal (counter-clockwise side)
    bool geometric_ok = false;
};

void load(TriangleCache& c, uint32_t t, const Scene& scene, bool has_normals) {
    const glm::uvec3& tri = scene.triangles[t];
    uint32_t idx[3] = {tri.x, tri.y, tri.z};
    c.id = t;
    for (int i = 0; i < 3; ++i) {
        c.p[i] = glm::dvec3(scene.positions[idx[i]]);
        c.n[i] = has_normals ? glm::dvec3(scene.normals[idx[i]]) : glm::dvec3(0.0);
    }
    glm::dvec3 g = glm::cross(c.p[1] - c.p[0], c.p[2] - c.p[0]);
    double len = glm::length(g);
    c.geometric_ok = len > 0.0 && std::isfinite(len);
    c.geometric = c.geometric_ok ? glm::vec3(g * (1.0 / len)) : glm::vec3(0.0f);
}

}  // namespace

void resolve(const Scene& scene, const glm::mat4& view, const Frame& frame,
             const VisibilityBuffer& visible, unsigned threads, GBuffer& out) {
    const uint32_t width = frame.width, height = frame.height;
    const size_t blocks = (height + kRowsPerBlock - 1) / kRowsPerBlock;

    // Count, then place: each block knows where its samples start, so blocks fill in
    // parallel and the order is the pixel order whatever the thread count.
    std::vector<size_t> start(blocks + 1, 0);
    parallel_for(blocks, threads, [&](size_t b) {
        size_t begin = b * kRowsPerBlock * width;
        size_t end = std::min<size_t>((b + 1) * kRowsPerBlock, height) * width;
        size_t n = 0;
        for (size_t p = begin; p < end; ++p) n += visible.winner[p] != kNoTriangle;
        start[b + 1] = n;
    });
    for (size_t b = 0; b < blocks; ++b) start[b + 1] += start[b];
    const size_t covered = start[blocks];

    out.width = width;
    out.height = height;
    // Sized without being written (UninitialisedVector): the blocks below write every element,
    // so each column's pages are first touched by the threads that fill them.
    for (auto* column : {&out.pixel, &out.material, &out.triangle}) column->resize(covered);
    for (auto* column : {&out.px, &out.py, &out.pz, &out.nx, &out.ny, &out.nz, &out.gx, &out.gy, &out.gz,
                         &out.b1, &out.b2, &out.depth})
        column->resize(covered);

    const bool has_normals = scene.normals.size() == scene.positions.size();
    // Fallback normal for a triangle too thin to have a face normal in double precision:
    // towards the eye, which is what shading a sliver needs most.
    const glm::dvec3 eye = glm::dvec3(glm::inverse(glm::dmat4(view))[3]);

    parallel_for(blocks, threads, [&](size_t b) {
        size_t i = start[b];
        std::vector<TriangleCache> cache(kCacheSlots);
        size_t begin = b * kRowsPerBlock * width;
        size_t end = std::min<size_t>((b + 1) * kRowsPerBlock, height) * width;
        for (size_t p = begin; p < end; ++p) {
            const uint32_t winner = visible.winner[p];
            if (winner == kNoTriangle) continue;
            const SetupTriangle& s = *visible.triangles[winner];
            const int32_t x = int32_t(p % width), y = int32_t(p / width);
            // The key is 1 / depth in perspective, 2 zfar - depth orthographic (SetupTriangle).
            const double key = depth_key(s, x, y);
            const uint32_t t = s.triangle;
            TriangleCache& c = cache[t % kCacheSlots];
            if (t != c.id) load(c, t, scene, has_normals);
            // Perspective-correct barycentrics of the original triangle's vertices 1 and 2, in
            // double so that positions on huge triangles stay accurate.
            double b1 = barycentric(s.e1, x, y, key, frame), b2 = barycentric(s.e2, x, y, key, frame);
            double b0 = 1.0 - b1 - b2;
            glm::dvec3 pos = b0 * c.p[0] + b1 * c.p[1] + b2 * c.p[2];
            float flip = s.back ? -1.0f : 1.0f;

            glm::vec3 geometric = c.geometric * flip;
            if (!c.geometric_ok) geometric = glm::vec3(glm::normalize(eye - pos));
            glm::vec3 shading = geometric;
            if (has_normals) {
                glm::dvec3 n = b0 * c.n[0] + b1 * c.n[1] + b2 * c.n[2];
                double len = glm::length(n);
                // Opposite vertex normals can cancel; the face normal is the honest fallback.
                if (len > 1e-12 && std::isfinite(len)) shading = glm::vec3(n * (1.0 / len)) * flip;
            }
            out.pixel[i] = uint32_t(p);
            out.px[i] = float(pos.x), out.py[i] = float(pos.y), out.pz[i] = float(pos.z);
            out.nx[i] = shading.x, out.ny[i] = shading.y, out.nz[i] = shading.z;
            out.gx[i] = geometric.x, out.gy[i] = geometric.y, out.gz[i] = geometric.z;
            out.material[i] = scene.triangle_material[t];
            out.triangle[i] = t;
            out.b1[i] = float(b1);
            out.b2[i] = float(b2);
            out.depth[i] = float(frame.orthographic ? 2 * frame.zfar - key : 1.0 / key);
            ++i;
        }
    });
}

}  // namespace clshade::raster
