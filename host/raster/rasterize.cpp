// The rasterizer's driver: transform, set up and bin triangles, scan tiles, resolve.
//
// Determinism: every pass splits its work into items whose results do not depend on
// which thread runs them, and each tile scans its triangles in ascending triangle order
// with a strict depth test, so a depth tie always goes to the smaller triangle id. The
// output is therefore bit-identical for any thread count.
#include <algorithm>
#include <limits>
#include <string>

#include "common/error.hpp"
#include "common/parallel.hpp"
#include "raster/clip.hpp"
#include "raster/gbuffer.hpp"
#include "raster/raster_types.hpp"
#include "raster/resolve.hpp"
#include "raster/setup.hpp"
#include "raster/tile_raster.hpp"
#include "raster/validate.hpp"
#include "scene/alpha_mask.hpp"

namespace clshade {
namespace {

using namespace raster;

constexpr size_t kVerticesPerItem = 16384;
// Triangles are set up in chunks; at most kMaxChunks so that the per-chunk tile counters
// (chunks x tiles) stay small even for huge images.
constexpr size_t kMinTrianglesPerChunk = 4096;
constexpr size_t kMaxChunks = 64;

struct Chunk {
    std::vector<SetupTriangle> triangles;
};

struct TileGrid {
    uint32_t columns = 0, rows = 0;
    size_t count() const { return size_t(columns) * rows; }
};

// Tiles overlapped by a screen triangle's pixel bounds.
void tile_span(const SetupTriangle& s, uint32_t& tx0, uint32_t& tx1, uint32_t& ty0, uint32_t& ty1) {
    tx0 = uint32_t(s.min_x) / kTileSize;
    tx1 = uint32_t(s.max_x) / kTileSize;
    ty0 = uint32_t(s.min_y) / kTileSize;
    ty1 = uint32_t(s.max_y) / kTileSize;
}

}  // namespace

GBuffer rasterize(const Scene& scene, const Camera& camera, uint32_t width, uint32_t height,
                  const RasterOptions& options) {
    validate_target(width, height);
    validate_camera(camera);
    validate_subpixel_offset(options.subpixel_offset);
    validate_footprint_scale(options.footprint_scale);
    validate_scene(scene);
    const unsigned threads = thread_count(options.threads);

    Frame frame;
    frame.width = width;
    frame.height = height;
    frame.guard_x = 2.0 * kGuardBandPixels / double(width);
    frame.guard_y = 2.0 * kGuardBandPixels / double(height);
    frame.has_far = camera.zfar > 0.0f;
    frame.orthographic = camera.orthographic;
    frame.znear = camera.znear, frame.zfar = camera.zfar;
    glm::dmat4 view_projection =
        glm::dmat4(projection_matrix(camera, width, height)) * glm::dmat4(camera.view);
    // Sub-pixel offset: translate NDC after the projection so that screen positions move by
    // -offset (sx = (ndc_x / 2 + 1/2) W, sy = (1/2 - ndc_y / 2) H), i.e. pixel centre x + 1/2
    // sees the point x + 1/2 + offset.x. Done in clip space, before snapping and before the
    // interpolation planes, so coverage, depth and barycentrics stay consistent with each
    // other. Skipped at zero so that the unjittered image stays bit for bit what it was.
    if (options.subpixel_offset != glm::vec2(0.0f)) {
        glm::dmat4 jitter(1.0);
        jitter[3][0] = -2.0 * double(options.subpixel_offset.x) / double(width);  // x += t w
        jitter[3][1] = 2.0 * double(options.subpixel_offset.y) / double(height);
        view_projection = jitter * view_projection;
    }

    // 1. Vertices to clip space, with their outcodes.
    const size_t vertex_count = scene.positions.size();
    std::vector<glm::dvec4> clip(vertex_count);
    std::vector<uint8_t> outcodes(vertex_count);
    std::vector<Fixed2> screen(vertex_count);
    parallel_for(
        (vertex_count + kVerticesPerItem - 1) / kVerticesPerItem, threads, [&](size_t item) {
            size_t end = std::min(vertex_count, (item + 1) * kVerticesPerItem);
            for (size_t v = item * kVerticesPerItem; v < end; ++v) {
                clip[v] = view_projection * glm::dvec4(glm::dvec3(scene.positions[v]), 1.0);
                outcodes[v] = outcode(clip[v], frame);
                if (outcodes[v] == 0) screen[v] = snap(clip[v], frame);
            }
        });

    std::vector<uint8_t> double_sided(scene.materials.size()), alpha_tested(scene.materials.size());
    for (size_t m = 0; m < scene.materials.size(); ++m) {
        double_sided[m] = scene.materials[m].double_sided;
        alpha_tested[m] = scene.materials[m].alpha_tested();
    }

    // 2. Triangle setup in chunks; each chunk counts its screen triangles per tile.
    const TileGrid grid{(width + kTileSize - 1) / kTileSize, (height + kTileSize - 1) / kTileSize};
    const size_t tiles = grid.count();
    const size_t triangle_count = scene.triangles.size();
    const size_t per_chunk =
        std::max(kMinTrianglesPerChunk, (triangle_count + kMaxChunks - 1) / kMaxChunks);
    const size_t chunks = (triangle_count + per_chunk - 1) / per_chunk;
    std::vector<Chunk> chunk(chunks);
    // counts[tile * chunks + c]: screen triangles of chunk c in that tile; turned into
    // write cursors below. Tile-major so that a tile's list is its chunks in order.
    std::vector<size_t> cursor(tiles * chunks, 0);
    parallel_for(chunks, threads, [&](size_t c) {
        size_t begin = c * per_chunk, end = std::min(triangle_count, begin + per_chunk);
        auto& out = chunk[c].triangles;
        out.reserve(end - begin);
        ClipTriangle input;
        for (size_t t = begin; t < end; ++t) {
            const glm::uvec3& tri = scene.triangles[t];
            uint32_t idx[3] = {tri.x, tri.y, tri.z};
            for (int i = 0; i < 3; ++i) {
                input.clip[i] = clip[idx[i]];
                input.outcode[i] = outcodes[idx[i]];
                input.screen[i] = screen[idx[i]];
            }
            input.id = uint32_t(t);
            input.double_sided = double_sided[scene.triangle_material[t]] != 0;
            setup_triangle(input, frame, out);
        }
        for (const SetupTriangle& s : out) {
            uint32_t tx0, tx1, ty0, ty1;
            tile_span(s, tx0, tx1, ty0, ty1);
            for (uint32_t ty = ty0; ty <= ty1; ++ty)
                for (uint32_t tx = tx0; tx <= tx1; ++tx)
                    ++cursor[(size_t(ty) * grid.columns + tx) * chunks + c];
        }
    });

    // 3. Bin: one list per tile, triangles in ascending id (chunks are in order, and so is
    // each chunk's output).
    std::vector<size_t> tile_start(tiles + 1, 0);
    size_t total = 0;
    for (size_t tile = 0; tile < tiles; ++tile) {
        tile_start[tile] = total;
        for (size_t c = 0; c < chunks; ++c) {
            size_t n = cursor[tile * chunks + c];
            cursor[tile * chunks + c] = total;
            total += n;
        }
    }
    tile_start[tiles] = total;
    // Every screen triangle gets an index, chunk by chunk, which is what the bins and the
    // visibility buffer hold.
    VisibilityBuffer visible;
    std::vector<uint32_t> chunk_first(chunks + 1, 0);
    for (size_t c = 0; c < chunks; ++c) {
        const size_t next = size_t(chunk_first[c]) + chunk[c].triangles.size();
        if (next >= kNoTriangle)
            throw RuntimeError("the frame has more than " + std::to_string(kNoTriangle - 1) +
                               " screen triangles; render fewer triangles");
        chunk_first[c + 1] = uint32_t(next);
    }
    visible.triangles.resize(chunk_first[chunks]);
    std::vector<uint32_t> bins(total);
    parallel_for(chunks, threads, [&](size_t c) {
        uint32_t index = chunk_first[c];
        for (const SetupTriangle& s : chunk[c].triangles) {
            visible.triangles[index] = &s;
            uint32_t tx0, tx1, ty0, ty1;
            tile_span(s, tx0, tx1, ty0, ty1);
            for (uint32_t ty = ty0; ty <= ty1; ++ty)
                for (uint32_t tx = tx0; tx <= tx1; ++tx)
                    bins[cursor[(size_t(ty) * grid.columns + tx) * chunks + c]++] = index;
            ++index;
        }
    });

    // 4. Scan each tile with its own depth buffer; tiles never share a pixel.
    visible.winner.resize(size_t(width) * height);
    parallel_for(tiles, threads, [&](size_t tile) {
        PixelRect rect;
        rect.x0 = int32_t((tile % grid.columns) * kTileSize);
        rect.y0 = int32_t((tile / grid.columns) * kTileSize);
        rect.x1 = std::min<int32_t>(rect.x0 + int32_t(kTileSize), int32_t(width)) - 1;
        rect.y1 = std::min<int32_t>(rect.y0 + int32_t(kTileSize), int32_t(height)) - 1;
        // The depth test runs on the key (SetupTriangle: 1 / depth or 2 zfar - depth, larger is
        // nearer), which is what interpolates linearly; only the winners pay for the division.
        double inv_depth[kTileSize * kTileSize];
        uint32_t winner[kTileSize * kTileSize];
        std::fill(std::begin(inv_depth), std::end(inv_depth), 0.0);
        std::fill(std::begin(winner), std::end(winner), kNoTriangle);
        for (size_t k = tile_start[tile]; k < tile_start[tile + 1]; ++k) {
            const uint32_t index = bins[k];
            const SetupTriangle& s = *visible.triangles[index];
            const bool tested = alpha_tested[scene.triangle_material[s.triangle]];
            scan_triangle(s, rect, [&](int32_t x, int32_t y) {
                const double inv = depth_key(s, x, y);
                size_t local = size_t(y - rect.y0) * kTileSize + size_t(x - rect.x0);
                // Strict: on a tie the earlier (smaller) id stays. Also rejects inv <= 0
                // (rounding at a near-plane edge) and NaN. A fragment its material's alpha
                // test cuts out (MASK with a base colour texture) is not there at all.
                if (inv > inv_depth[local] && inv < std::numeric_limits<double>::infinity() &&
                    (!tested || alpha_keeps(scene, s.triangle, barycentric(s.e1, x, y, inv, frame),
                                            barycentric(s.e2, x, y, inv, frame)))) {
                    inv_depth[local] = inv;
                    winner[local] = index;
                }
            });
        }
        for (int32_t y = rect.y0; y <= rect.y1; ++y)
            std::copy_n(&winner[size_t(y - rect.y0) * kTileSize], rect.x1 - rect.x0 + 1,
                        &visible.winner[size_t(y) * width + size_t(rect.x0)]);
    });

    // 5. Attributes of the visible pixels.
    GBuffer out;
    resolve(scene, camera.view, frame, visible, threads, out);
    out.rays = pixel_rays(camera, width, height);
    out.rays.step_x *= double(options.footprint_scale);
    out.rays.step_y *= double(options.footprint_scale);
    return out;
}

}  // namespace clshade
