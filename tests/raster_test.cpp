// Tests of the rasterizer (host/raster): coverage, interpolation, clipping, culling,
// depth test, determinism and input checks, on scenes built by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include "common/error.hpp"
#include "raster/gbuffer.hpp"
#include "scene/procedural.hpp"

namespace clshade {
namespace {

// ---------------------------------------------------------------------------------------
// Tolerances

// World positions are compared relative to their distance from the eye. The G-buffer
// stores floats (relative rounding 6e-8) and the rasterizer interpolates in double, so
// 1e-5 leaves a factor of ~100 for the test's own ray (built through the inverse of the
// float projection matrix) and for grazing triangles, where an error along the ray is
// amplified by 1 / cos(angle of incidence) (below 10 in these scenes).
constexpr double kPositionRelTolerance = 1e-5;
// Barycentrics may overshoot [0, 1] a little: vertices are snapped to 1/256 pixel, so a
// covered pixel centre can lie up to 1/512 pixel outside the true triangle; for the
// triangles here (several pixels across) that is well under 1e-2 in barycentric terms.
constexpr double kBarycentricSlack = 1e-2;
// Unit vectors stored as floats and normalised in double before rounding.
constexpr double kNormalTolerance = 1e-5;
// Sub-pixel offsets at which a pixel's expected coverage is re-evaluated: where the
// answers differ the pixel centre is within reach of snapping (1/512 pixel) of an edge and
// either answer is right. 0.01 pixel is 5x that reach.
constexpr double kEdgeProbe = 0.01;

// ---------------------------------------------------------------------------------------
// Scene building

// Deterministic, portable pseudo-random numbers (the standard distributions are not
// specified bit for bit).
class Random {
public:
    explicit Random(uint64_t seed) : state_(seed * 2862933555777941757ull + 3037000493ull) {}
    double uniform(double lo, double hi) {
        state_ ^= state_ << 13;
        state_ ^= state_ >> 7;
        state_ ^= state_ << 17;
        return lo + (hi - lo) * double(state_ >> 11) * 0x1.0p-53;
    }
    bool coin() { return uniform(0.0, 1.0) < 0.5; }

private:
    uint64_t state_;
};

Camera look_at(glm::vec3 eye, glm::vec3 target, glm::vec3 up, float yfov = 0.9f,
               float znear = 0.05f, float zfar = 0.0f) {
    Camera camera;
    camera.view = glm::lookAt(eye, target, up);
    camera.position = eye;
    camera.yfov = yfov;
    camera.znear = znear;
    camera.zfar = zfar;
    return camera;
}

// Material 0 single-sided, material 1 double-sided.
Scene scene_with(std::vector<glm::vec3> positions, std::vector<glm::uvec3> triangles,
                 std::vector<uint32_t> materials = {}) {
    Scene scene;
    scene.positions = std::move(positions);
    scene.normals.assign(scene.positions.size(), glm::vec3(0, 0, 1));
    scene.triangles = std::move(triangles);
    scene.triangle_material = materials.empty() ? std::vector<uint32_t>(scene.triangles.size(), 0u)
                                                : std::move(materials);
    scene.materials.resize(2);
    scene.materials[1].double_sided = true;
    return scene;
}

// A columns x rows grid of vertices on [x0, x1] x [y0, y1] in the plane z = height(x, y),
// interior vertices jittered by up to 30% of a cell, each cell split along a random
// diagonal, counter-clockwise seen from +z.
Scene jittered_grid(int columns, int rows, double x0, double x1, double y0, double y1,
                    uint64_t seed, const std::function<double(double, double)>& height) {
    Random random(seed);
    std::vector<glm::vec3> positions;
    double cell_x = (x1 - x0) / (columns - 1), cell_y = (y1 - y0) / (rows - 1);
    for (int j = 0; j < rows; ++j) {
        for (int i = 0; i < columns; ++i) {
            double x = x0 + i * cell_x, y = y0 + j * cell_y;
            if (i > 0 && i < columns - 1) x += random.uniform(-0.3, 0.3) * cell_x;
            if (j > 0 && j < rows - 1) y += random.uniform(-0.3, 0.3) * cell_y;
            positions.emplace_back(float(x), float(y), float(height(x, y)));
        }
    }
    std::vector<glm::uvec3> triangles;
    for (int j = 0; j + 1 < rows; ++j) {
        for (int i = 0; i + 1 < columns; ++i) {
            uint32_t a = uint32_t(j * columns + i), b = a + 1;
            uint32_t c = a + uint32_t(columns), d = c + 1;
            if (random.coin()) {
                triangles.emplace_back(a, b, d);
                triangles.emplace_back(a, d, c);
            } else {
                triangles.emplace_back(a, b, c);
                triangles.emplace_back(b, d, c);
            }
        }
    }
    Scene scene = scene_with(std::move(positions), std::move(triangles));
    // Varied unit normals, so that interpolation has something to get wrong.
    Random tilt(seed + 1);
    for (glm::vec3& n : scene.normals)
        n = glm::normalize(
            glm::vec3(float(tilt.uniform(-0.6, 0.6)), float(tilt.uniform(-0.6, 0.6)), 1.0f));
    return scene;
}

double flat(double, double) {
    return 0.0;
}
double hills(double x, double y) {
    return 0.35 * std::sin(1.3 * x) * std::cos(0.9 * y);
}

// ---------------------------------------------------------------------------------------
// Reference geometry, in double

struct Ray {
    glm::dvec3 origin, direction;
};

// The camera ray through screen position (sx, sy) in pixels (pixel centres at +0.5).
Ray camera_ray(const Camera& camera, uint32_t w, uint32_t h, double sx, double sy) {
    glm::dmat4 inverse_vp =
        glm::inverse(glm::dmat4(projection_matrix(camera, w, h)) * glm::dmat4(camera.view));
    double u = 2.0 * sx / w - 1.0, v = 1.0 - 2.0 * sy / h;
    glm::dvec4 on_near = inverse_vp * glm::dvec4(u, v, -1.0, 1.0);
    glm::dvec3 eye = glm::dvec3(glm::inverse(glm::dmat4(camera.view))[3]);
    return {eye, glm::normalize(glm::dvec3(on_near) / on_near.w - eye)};
}

struct Hit {
    double t = 0;  // distance along the unit ray
    glm::dvec3 point{0.0};
    glm::dvec3 bary{0.0};  // of the triangle's vertices 0, 1, 2
    double depth = 0;      // view-space depth
};

// Intersection of the ray with the plane of triangle t (nullopt if parallel).
std::optional<Hit> ray_plane(const Scene& scene, const Camera& camera, uint32_t t, const Ray& ray) {
    const glm::uvec3& tri = scene.triangles[t];
    glm::dvec3 p0(scene.positions[tri.x]), p1(scene.positions[tri.y]), p2(scene.positions[tri.z]);
    glm::dvec3 n = glm::cross(p1 - p0, p2 - p0);
    double denom = glm::dot(ray.direction, n);
    if (denom == 0.0) return std::nullopt;
    Hit hit;
    hit.t = glm::dot(p0 - ray.origin, n) / denom;
    hit.point = ray.origin + hit.t * ray.direction;
    double area = glm::dot(n, n);
    hit.bary.y = glm::dot(glm::cross(hit.point - p0, p2 - p0), n) / area;
    hit.bary.z = glm::dot(glm::cross(p1 - p0, hit.point - p0), n) / area;
    hit.bary.x = 1.0 - hit.bary.y - hit.bary.z;
    hit.depth = -(glm::dmat4(camera.view) * glm::dvec4(hit.point, 1.0)).z;
    return hit;
}

// Whether the ray at screen position (sx, sy) should see triangle t: inside it, in front
// of the near plane (and of the far plane, if any).
bool sees(const Scene& scene, const Camera& camera, uint32_t w, uint32_t h, uint32_t t, double sx,
          double sy) {
    auto hit = ray_plane(scene, camera, t, camera_ray(camera, w, h, sx, sy));
    if (!hit || hit->t <= 0.0) return false;
    if (hit->bary.x < 0 || hit->bary.y < 0 || hit->bary.z < 0) return false;
    if (hit->depth < camera.znear) return false;
    return camera.zfar == 0.0f || hit->depth <= camera.zfar;
}

enum class Expect { No, Yes, Either };

// Expected coverage of pixel (x, y) where `visible(sx, sy)` says whether the ray at screen
// position (sx, sy) should see the geometry; "Either" within snapping reach of an edge.
Expect expected_by(const std::function<bool(double, double)>& visible, uint32_t x, uint32_t y) {
    double cx = x + 0.5, cy = y + 0.5;
    bool centre = visible(cx, cy);
    const double probes[4][2] = {
        {kEdgeProbe, 0}, {-kEdgeProbe, 0}, {0, kEdgeProbe}, {0, -kEdgeProbe}};
    for (const auto& d : probes)
        if (visible(cx + d[0], cy + d[1]) != centre) return Expect::Either;
    return centre ? Expect::Yes : Expect::No;
}

// Expected coverage of pixel (x, y) by triangle t.
Expect expected(const Scene& scene, const Camera& camera, uint32_t w, uint32_t h, uint32_t t,
                uint32_t x, uint32_t y) {
    return expected_by([&](double sx, double sy) { return sees(scene, camera, w, h, t, sx, sy); },
                       x, y);
}

// Per-pixel coverage counts of the scene, each triangle rasterized alone (so that the
// depth test cannot hide a pixel covered twice).
std::vector<int> coverage_counts(const Scene& scene, const Camera& camera, uint32_t w, uint32_t h) {
    std::vector<int> count(size_t(w) * h, 0);
    RasterOptions one_thread;
    one_thread.threads = 1;
    for (size_t t = 0; t < scene.triangles.size(); ++t) {
        Scene single = scene;
        single.triangles = {scene.triangles[t]};
        single.triangle_material = {scene.triangle_material[t]};
        GBuffer g = rasterize(single, camera, w, h, one_thread);
        for (uint32_t p : g.pixel) ++count[p];
    }
    return count;
}

// Checks every covered pixel of g against the geometry: position on the camera ray and on
// the triangle's plane, barycentrics, depth, normals. Returns the number checked.
size_t check_samples(const Scene& scene, const Camera& camera, const GBuffer& g) {
    size_t checked = 0;
    for (size_t i = 0; i < g.covered(); ++i) {
        uint32_t x = g.pixel[i] % g.width, y = g.pixel[i] / g.width;
        uint32_t t = g.triangle[i];
        SCOPED_TRACE("pixel (" + std::to_string(x) + ", " + std::to_string(y) + "), triangle " +
                     std::to_string(t));
        if (t >= scene.triangles.size()) {
            ADD_FAILURE() << "triangle id out of range";
            return checked;
        }
        EXPECT_EQ(g.material[i], scene.triangle_material[t]);
        Ray ray = camera_ray(camera, g.width, g.height, x + 0.5, y + 0.5);
        auto hit = ray_plane(scene, camera, t, ray);
        if (!hit) {
            ADD_FAILURE() << "ray parallel to the triangle it covers";
            return checked;
        }
        glm::dvec3 p(g.px[i], g.py[i], g.pz[i]);
        double tol = kPositionRelTolerance * hit->t;
        EXPECT_NEAR(p.x, hit->point.x, tol);
        EXPECT_NEAR(p.y, hit->point.y, tol);
        EXPECT_NEAR(p.z, hit->point.z, tol);
        EXPECT_NEAR(g.depth[i], hit->depth, kPositionRelTolerance * hit->depth);
        EXPECT_GT(g.depth[i], 0.0f);

        const glm::uvec3& tri = scene.triangles[t];
        glm::dvec3 p0(scene.positions[tri.x]), p1(scene.positions[tri.y]),
            p2(scene.positions[tri.z]);
        double b1 = g.b1[i], b2 = g.b2[i], b0 = 1.0 - b1 - b2;
        for (double b : {b0, b1, b2}) {
            EXPECT_GE(b, -kBarycentricSlack);
            EXPECT_LE(b, 1.0 + kBarycentricSlack);
        }
        EXPECT_NEAR(b1, hit->bary.y, 1e-5);
        EXPECT_NEAR(b2, hit->bary.z, 1e-5);
        // Barycentrics are stored as floats: rebuilding adds their rounding times the edges.
        glm::dvec3 rebuilt = p0 + b1 * (p1 - p0) + b2 * (p2 - p0);
        double bary_rounding = 0x1.0p-23 * (glm::length(p1 - p0) + glm::length(p2 - p0));
        EXPECT_LE(glm::length(rebuilt - hit->point), tol + bary_rounding);

        // Normals face the eye for a double-sided triangle seen from behind.
        glm::dvec3 face = glm::normalize(glm::cross(p1 - p0, p2 - p0));
        bool behind = glm::dot(face, ray.origin - hit->point) < 0.0;
        double flip = behind ? -1.0 : 1.0;
        glm::dvec3 geometric(g.gx[i], g.gy[i], g.gz[i]);
        EXPECT_LE(glm::length(geometric - flip * face), kNormalTolerance);
        glm::dvec3 n0(scene.normals[tri.x]), n1(scene.normals[tri.y]), n2(scene.normals[tri.z]);
        glm::dvec3 shading_expected = flip * glm::normalize(b0 * n0 + b1 * n1 + b2 * n2);
        glm::dvec3 shading(g.nx[i], g.ny[i], g.nz[i]);
        EXPECT_NEAR(glm::length(shading), 1.0, kNormalTolerance);
        EXPECT_NEAR(glm::length(geometric), 1.0, kNormalTolerance);
        EXPECT_LE(glm::length(shading - shading_expected), kNormalTolerance);
        ++checked;
        if (::testing::Test::HasFailure()) return checked;  // one pixel's story is enough
    }
    return checked;
}

void expect_identical(const GBuffer& a, const GBuffer& b) {
    ASSERT_EQ(a.covered(), b.covered());
    auto same = [](const auto& u, const auto& v) {
        return u.size() == v.size() &&
               (u.empty() || std::memcmp(u.data(), v.data(), u.size() * sizeof(u[0])) == 0);
    };
    EXPECT_TRUE(same(a.pixel, b.pixel));
    EXPECT_TRUE(same(a.px, b.px) && same(a.py, b.py) && same(a.pz, b.pz));
    EXPECT_TRUE(same(a.nx, b.nx) && same(a.ny, b.ny) && same(a.nz, b.nz));
    EXPECT_TRUE(same(a.gx, b.gx) && same(a.gy, b.gy) && same(a.gz, b.gz));
    EXPECT_TRUE(same(a.material, b.material) && same(a.triangle, b.triangle));
    EXPECT_TRUE(same(a.b1, b.b1) && same(a.b2, b.b2) && same(a.depth, b.depth));
}

bool ascending(const GBuffer& g) {
    return std::is_sorted(g.pixel.begin(), g.pixel.end()) &&
           std::adjacent_find(g.pixel.begin(), g.pixel.end()) == g.pixel.end();
}

// ---------------------------------------------------------------------------------------
// Tests

TEST(Projection, MatchesGlmPerspective) {
    Camera camera = look_at({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 0.7f, 0.1f, 50.0f);
    glm::mat4 expected = glm::perspective(0.7f, 640.0f / 480.0f, 0.1f, 50.0f);
    glm::mat4 got = projection_matrix(camera, 640, 480);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) EXPECT_FLOAT_EQ(got[c][r], expected[c][r]);

    // A file camera's aspectRatio never stretches the picture: the image's 4:3 decides.
    camera.zfar = 0.0f;
    camera.aspect = 2.0f;
    expected = glm::infinitePerspective(0.7f, 640.0f / 480.0f, 0.1f);
    got = projection_matrix(camera, 640, 480);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) EXPECT_FLOAT_EQ(got[c][r], expected[c][r]);
}

// A sphere in front of a camera whose file says aspectRatio 1, rendered 2:1: it stays round
// (as many pixels across as down), where applying the 1:1 to the 2:1 image stretched it 2x.
TEST(Projection, FileAspectRatioNeverStretchesThePicture) {
    Scene scene;
    scene.materials = {Material{}};
    append_uv_sphere(scene, glm::vec3(0), 1.0f, 64, 32, 0);
    Camera camera = look_at({0, 0, 6}, {0, 0, 0}, {0, 1, 0}, 0.6f, 0.1f, 50.0f);
    camera.aspect = 1.0f;
    const uint32_t width = 200, height = 100;
    GBuffer g = rasterize(scene, camera, width, height);
    uint32_t x0 = width, x1 = 0, y0 = height, y1 = 0;
    for (uint32_t p : g.pixel) {
        x0 = std::min(x0, p % width), x1 = std::max(x1, p % width);
        y0 = std::min(y0, p / width), y1 = std::max(y1, p / width);
    }
    ASSERT_GT(g.covered(), 100u);
    // The disc's extents in whole pixels: equal to within the one pixel edge coverage can add.
    EXPECT_NEAR(double(x1 - x0), double(y1 - y0), 1.0) << "across " << x1 - x0 << ", down " << y1 - y0;
}

// The automatic camera frames a scene of any size: a sphere of radius 1e-8 to 1e20, at the
// origin or off it by a few radii, fills a good part of the image (a 1e-8 one fell under a
// single pixel: 0 covered). Both ends are within float's range for positions and depths.
TEST(Projection, AutomaticCameraFramesScenesFrom1e8To1e20) {
    for (double radius : {1e-8, 1e-3, 1.0, 1e6, 1e20}) {
        for (double offset : {0.0, 3.0}) {
            SCOPED_TRACE("radius " + std::to_string(radius) + ", offset " + std::to_string(offset));
            Scene scene;
            scene.materials = {Material{}};
            const glm::vec3 centre(float(offset * radius), float(-offset * radius), float(0.5 * offset * radius));
            append_uv_sphere(scene, centre, float(radius), 32, 16, 0);
            scene.bounds_min = scene.bounds_max = scene.positions[0];
            for (const glm::vec3& p : scene.positions) {
                scene.bounds_min = glm::min(scene.bounds_min, p);
                scene.bounds_max = glm::max(scene.bounds_max, p);
            }
            ASSERT_FALSE(frame_is_too_small(scene.bounds_min, scene.bounds_max));
            const Camera camera = frame_bounds(scene.bounds_min, scene.bounds_max, 0.0f);
            GBuffer g = rasterize(scene, camera, 64, 48);
            // The sphere's disc covers a fair share of the frame (it is framed for a square
            // image with a 10 % margin: about pi/4 x 0.8 of the height squared).
            EXPECT_GT(g.covered(), size_t(64 * 48) / 8) << g.covered();
        }
    }
    // A box a billionth of its distance from the origin cannot be framed closely in float.
    EXPECT_TRUE(frame_is_too_small(glm::vec3(1e3f, 0, 0), glm::vec3(1e3f + 1e-6f, 1e-6f, 1e-6f)));
}

// The grid camera looks down at the plane z = 0 from above so that the grid (which
// extends past the screen on every side) fills the whole image.
constexpr uint32_t kGridW = 160, kGridH = 100;
Camera grid_camera() {
    return look_at({0.7f, -5.0f, 9.0f}, {0.0f, 1.5f, 0.0f}, {0, 0, 1});
}
Scene flat_grid() {
    return jittered_grid(37, 23, -18.0, 18.0, -6.0, 16.0, 7, flat);
}

TEST(Raster, GridCoversEveryPixelExactlyOnce) {
    Scene scene = flat_grid();
    Camera camera = grid_camera();
    // Precondition: every pixel's ray meets the grid well inside its border (else the
    // test would not be about full coverage).
    for (uint32_t y = 0; y < kGridH; y += 3) {
        for (uint32_t x = 0; x < kGridW; x += 3) {
            Ray ray = camera_ray(camera, kGridW, kGridH, x + 0.5, y + 0.5);
            ASSERT_LT(ray.direction.z, 0.0);
            glm::dvec3 p = ray.origin - ray.origin.z / ray.direction.z * ray.direction;
            ASSERT_TRUE(std::fabs(p.x) < 17.0 && p.y > -5.5 && p.y < 15.5)
                << "pixel " << x << "," << y << " sees " << p.x << "," << p.y;
        }
    }
    std::vector<int> count = coverage_counts(scene, camera, kGridW, kGridH);
    int missing = 0, doubled = 0;
    for (int c : count) missing += c == 0, doubled += c > 1;
    EXPECT_EQ(missing, 0);
    EXPECT_EQ(doubled, 0);

    // The whole mesh at once: every pixel, in order.
    GBuffer g = rasterize(scene, camera, kGridW, kGridH);
    ASSERT_EQ(g.covered(), size_t(kGridW) * kGridH);
    for (uint32_t i = 0; i < g.covered(); ++i) ASSERT_EQ(g.pixel[i], i);
}

// The point of the plane z = 0 seen at screen position (sx, sy).
glm::vec3 on_ground(const Camera& camera, uint32_t w, uint32_t h, double sx, double sy) {
    glm::dmat4 inverse_vp =
        glm::inverse(glm::dmat4(projection_matrix(camera, w, h)) * glm::dmat4(camera.view));
    double u = 2.0 * sx / w - 1.0, v = 1.0 - 2.0 * sy / h;
    glm::dvec4 a = inverse_vp * glm::dvec4(u, v, -1.0, 1.0);
    glm::dvec4 b = inverse_vp * glm::dvec4(u, v, 0.5, 1.0);
    glm::dvec3 p = glm::dvec3(a) / a.w, q = glm::dvec3(b) / b.w;
    return glm::vec3(p + (q - p) * (p.z / (p.z - q.z)));
}

TEST(Raster, TopLeftFillRule) {
    // A right triangle with its corners on pixel centres (10, 10), (20, 10), (10, 20): the
    // centres on its top and left edges are in, those on the hypotenuse (a bottom-right
    // edge) are out, so it covers x, y >= 10 with (x - 10) + (y - 10) < 10: 55 pixels.
    const uint32_t w = 32, h = 32;
    Camera camera = look_at({0.0f, 0.0f, 4.0f}, {0.0f, 0.0f, 0.0f}, {0, 1, 0});
    Scene scene =
        scene_with({on_ground(camera, w, h, 10.5, 10.5), on_ground(camera, w, h, 10.5, 20.5),
                    on_ground(camera, w, h, 20.5, 10.5)},
                   {{0, 1, 2}});
    GBuffer g = rasterize(scene, camera, w, h);
    std::vector<uint32_t> expected_pixels;
    for (uint32_t y = 10; y < 20; ++y)
        for (uint32_t x = 10; x < 30 - y; ++x) expected_pixels.push_back(y * w + x);
    ASSERT_EQ(expected_pixels.size(), 55u);
    EXPECT_EQ(std::vector<uint32_t>(g.pixel.begin(), g.pixel.end()), expected_pixels);
}

TEST(Raster, EdgesThroughPixelCentresCoverEachCentreOnce) {
    // The hard case for a fill rule: vertices exactly on pixel centres, so that horizontal,
    // vertical and diagonal edges run through rows of centres. The grid is built in screen
    // space (a vertex every 4 pixels, diagonals alternating) and unprojected onto the plane
    // z = 0; snapping to 1/256 pixel puts the vertices back exactly on the centres.
    const uint32_t w = 96, h = 64;
    Camera camera = look_at({0.3f, -0.2f, 5.0f}, {0.0f, 0.0f, 0.0f}, {0, 1, 0});
    auto on_plane = [&](double sx, double sy) { return on_ground(camera, w, h, sx, sy); };
    std::vector<glm::vec3> positions;
    const int columns = int(w) / 4 + 3, rows = int(h) / 4 + 3;
    for (int j = 0; j < rows; ++j)
        for (int i = 0; i < columns; ++i)
            positions.push_back(on_plane(4.0 * (i - 1) + 0.5, 4.0 * (j - 1) + 0.5));
    std::vector<glm::uvec3> triangles;
    for (int j = 0; j + 1 < rows; ++j) {
        for (int i = 0; i + 1 < columns; ++i) {
            uint32_t a = uint32_t(j * columns + i), b = a + 1;
            uint32_t c = a + uint32_t(columns), d = c + 1;
            // Screen y runs down the rows, so (a, c, b) is counter-clockwise in NDC.
            if ((i + j) % 2) {
                triangles.emplace_back(a, c, d);
                triangles.emplace_back(a, d, b);
            } else {
                triangles.emplace_back(a, c, b);
                triangles.emplace_back(b, c, d);
            }
        }
    }
    Scene scene = scene_with(positions, triangles);
    std::vector<int> count = coverage_counts(scene, camera, w, h);
    int missing = 0, doubled = 0;
    for (int c : count) missing += c == 0, doubled += c > 1;
    EXPECT_EQ(missing, 0);
    EXPECT_EQ(doubled, 0);
}

TEST(Raster, GridCutByNearPlaneStaysWatertight) {
    // Eye just above the plane, looking slightly down: the near plane slices the grid on
    // screen, and the grid also extends behind the eye. Every triangle crossing the near
    // plane is clipped; clipped neighbours must still neither overlap nor leave gaps.
    Scene scene = jittered_grid(37, 23, -6.0, 6.0, -3.0, 20.0, 11, flat);
    Camera camera = look_at({0.1f, -2.0f, 0.06f}, {0.0f, 3.0f, -1.5f}, {0, 0, 1}, 0.9f, 0.2f);
    std::vector<int> count = coverage_counts(scene, camera, kGridW, kGridH);

    // The grid is flat and its border straight, so what the whole of it should show is
    // the plane z = 0 inside the border, beyond the near plane.
    auto grid_visible = [&](double sx, double sy) {
        Ray ray = camera_ray(camera, kGridW, kGridH, sx, sy);
        if (!(ray.direction.z < 0.0)) return false;
        glm::dvec3 p = ray.origin - ray.origin.z / ray.direction.z * ray.direction;
        double depth = -(glm::dmat4(camera.view) * glm::dvec4(p, 1.0)).z;
        return std::fabs(p.x) <= 6.0 && p.y >= -3.0 && p.y <= 20.0 && depth >= camera.znear;
    };
    int checked_yes = 0, checked_no_near = 0;
    for (uint32_t y = 0; y < kGridH; ++y) {
        for (uint32_t x = 0; x < kGridW; ++x) {
            int c = count[size_t(y) * kGridW + x];
            ASSERT_LE(c, 1) << "pixel " << x << "," << y << " covered twice";
            Expect e = expected_by(grid_visible, x, y);
            if (e == Expect::Either) continue;
            EXPECT_EQ(c, e == Expect::Yes ? 1 : 0) << "pixel " << x << "," << y;
            if (e == Expect::Yes) ++checked_yes;
            Ray ray = camera_ray(camera, kGridW, kGridH, x + 0.5, y + 0.5);
            if (e == Expect::No && ray.direction.z < 0.0) {
                // Ray meets the plane, but in front of the near plane?
                glm::dvec3 p = ray.origin - ray.origin.z / ray.direction.z * ray.direction;
                double depth = -(glm::dmat4(camera.view) * glm::dvec4(p, 1.0)).z;
                if (depth < camera.znear) ++checked_no_near;
            }
        }
    }
    // The scene really shows both: visible grid, and grid removed by the near plane.
    EXPECT_GT(checked_yes, int(kGridW * kGridH / 4));
    EXPECT_GT(checked_no_near, int(kGridW * 3));
}

TEST(Raster, InterpolatesPositionsBarycentricsDepthAndNormals) {
    Scene scene = jittered_grid(37, 23, -18.0, 18.0, -6.0, 16.0, 3, hills);
    Camera camera = grid_camera();
    GBuffer g = rasterize(scene, camera, 200, 120);
    EXPECT_TRUE(ascending(g));
    EXPECT_GT(g.covered(), size_t(200 * 120 * 9 / 10));
    EXPECT_EQ(check_samples(scene, camera, g), g.covered());
}

// Camera at the origin looking down -z; a triangle in the plane x + z = -1 with vertex 0
// behind the eye crosses the near plane (z = -1) right through the middle of the screen.
struct NearScene {
    Scene scene;
    Camera camera;
};
NearScene near_crossing() {
    NearScene s;
    glm::vec3 a(-3.0f, -2.0f, 2.0f), b(3.0f, -2.0f, -4.0f), c(0.5f, 3.0f, -1.5f);
    // Wind it counter-clockwise as seen from the eye (front-facing).
    if (glm::dot(glm::cross(b - a, c - a), -a) < 0.0f) std::swap(b, c);
    s.scene = scene_with({a, b, c}, {{0, 1, 2}});
    s.scene.normals = {glm::normalize(glm::vec3(1, 0.2f, 1)),
                       glm::normalize(glm::vec3(1, -0.3f, 1)),
                       glm::normalize(glm::vec3(0.7f, 0, 1))};
    s.camera = look_at({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 1.0f, 1.0f);
    return s;
}

TEST(Raster, NearPlaneClipKeepsOriginalBarycentrics) {
    NearScene s = near_crossing();
    const uint32_t w = 120, h = 80;
    GBuffer g = rasterize(s.scene, s.camera, w, h);
    ASSERT_GT(g.covered(), 100u);
    EXPECT_TRUE(ascending(g));
    EXPECT_EQ(check_samples(s.scene, s.camera, g), g.covered());
    for (float d : g.depth) EXPECT_GE(d, s.camera.znear * (1.0f - 1e-5f));

    // The coverage is exactly the part of the triangle beyond the near plane.
    std::vector<char> covered(size_t(w) * h, 0);
    for (uint32_t p : g.pixel) covered[p] = 1;
    int inside_but_clipped = 0;
    for (uint32_t y = 0; y < h; ++y) {
        for (uint32_t x = 0; x < w; ++x) {
            Expect e = expected(s.scene, s.camera, w, h, 0, x, y);
            if (e == Expect::Either) continue;
            EXPECT_EQ(bool(covered[size_t(y) * w + x]), e == Expect::Yes)
                << "pixel " << x << "," << y;
            auto hit =
                ray_plane(s.scene, s.camera, 0, camera_ray(s.camera, w, h, x + 0.5, y + 0.5));
            if (hit && hit->t > 0 && hit->bary.x > 0 && hit->bary.y > 0 && hit->bary.z > 0 &&
                hit->depth < s.camera.znear)
                ++inside_but_clipped;
        }
    }
    EXPECT_GT(inside_but_clipped, 100);  // the near plane really removed part of it on screen

    // The weight of the vertex behind the eye is part of the interpolation.
    double max_b0 = 0;
    for (size_t i = 0; i < g.covered(); ++i)
        max_b0 = std::max(max_b0, 1.0 - double(g.b1[i]) - double(g.b2[i]));
    EXPECT_GT(max_b0, 0.2);
}

TEST(Raster, TriangleBehindTheEyeRendersNothing) {
    Scene scene = scene_with({{-1, -1, 2}, {1, -1, 2}, {0, 1, 2}}, {{0, 1, 2}}, {1});
    Camera camera = look_at({0, 0, 0}, {0, 0, -1}, {0, 1, 0});
    EXPECT_EQ(rasterize(scene, camera, 64, 64).covered(), 0u);
    // The same triangle in front is visible (double-sided, so winding does not matter).
    for (glm::vec3& p : scene.positions) p.z = -2.0f;
    EXPECT_GT(rasterize(scene, camera, 64, 64).covered(), 100u);
}

TEST(Raster, BeyondFarPlaneRendersNothing) {
    Scene scene = scene_with({{-1, -1, -20}, {1, -1, -20}, {0, 1, -20}}, {{0, 1, 2}}, {1});
    Camera camera = look_at({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 0.9f, 0.1f, 10.0f);
    EXPECT_EQ(rasterize(scene, camera, 64, 64).covered(), 0u);
    camera.zfar = 30.0f;
    EXPECT_GT(rasterize(scene, camera, 64, 64).covered(), 10u);
}

TEST(Raster, HugeGroundPlaneRendersBelowTheHorizon) {
    // Two triangles reaching 10^5 units away from an eye 1 unit above them: far outside
    // any fixed-point range until the guard band clips them.
    const float r = 1.0e5f;
    Scene scene =
        scene_with({{-r, -r, 0}, {r, -r, 0}, {r, r, 0}, {-r, r, 0}}, {{0, 1, 2}, {0, 2, 3}});
    Camera camera = look_at({0, 0, 1}, {0, 10, 0.6f}, {0, 0, 1}, 0.9f, 0.01f);
    const uint32_t w = 96, h = 64;
    GBuffer g = rasterize(scene, camera, w, h);
    std::vector<char> covered(size_t(w) * h, 0);
    for (uint32_t p : g.pixel) covered[p] = 1;
    int yes = 0, no = 0;
    for (uint32_t y = 0; y < h; ++y) {
        for (uint32_t x = 0; x < w; ++x) {
            Expect e0 = expected(scene, camera, w, h, 0, x, y);
            Expect e1 = expected(scene, camera, w, h, 1, x, y);
            if (e0 == Expect::Either || e1 == Expect::Either) continue;
            bool want = e0 == Expect::Yes || e1 == Expect::Yes;
            EXPECT_EQ(bool(covered[size_t(y) * w + x]), want) << "pixel " << x << "," << y;
            (want ? yes : no)++;
        }
    }
    EXPECT_GT(yes, int(w * h / 4));  // ground
    EXPECT_GT(no, int(w * h / 8));   // sky
    EXPECT_EQ(check_samples(scene, camera, g), g.covered());
}

TEST(Raster, BackFacesCulledUnlessDoubleSided) {
    // Clockwise as seen from the eye at +z: a back face.
    Scene scene = scene_with({{-1, -1, 0}, {0, 1, 0}, {1, -1, 0}}, {{0, 1, 2}});
    scene.normals = {glm::normalize(glm::vec3(0.3f, 0, -1)), glm::vec3(0, 0, -1),
                     glm::normalize(glm::vec3(0, 0.4f, -1))};
    Camera camera = look_at({0.2f, 0.1f, 3.0f}, {0, 0, 0}, {0, 1, 0});
    EXPECT_EQ(rasterize(scene, camera, 64, 64).covered(), 0u);

    scene.triangle_material = {1};  // double-sided
    GBuffer g = rasterize(scene, camera, 64, 64);
    ASSERT_GT(g.covered(), 100u);
    for (size_t i = 0; i < g.covered(); ++i) {
        glm::vec3 to_eye = camera.position - glm::vec3(g.px[i], g.py[i], g.pz[i]);
        EXPECT_GT(glm::dot(glm::vec3(g.gx[i], g.gy[i], g.gz[i]), to_eye), 0.0f);
        EXPECT_GT(glm::dot(glm::vec3(g.nx[i], g.ny[i], g.nz[i]), to_eye), 0.0f);
    }
    EXPECT_EQ(check_samples(scene, camera, g), g.covered());  // flipped, otherwise exact

    // Seen from the front, a double-sided triangle keeps its own normals.
    camera = look_at({0.2f, 0.1f, -3.0f}, {0, 0, 0}, {0, 1, 0});
    g = rasterize(scene, camera, 64, 64);
    ASSERT_GT(g.covered(), 100u);
    for (size_t i = 0; i < g.covered(); ++i) EXPECT_FLOAT_EQ(g.gz[i], -1.0f);
    EXPECT_EQ(check_samples(scene, camera, g), g.covered());
}

TEST(Raster, DepthTestKeepsTheNearerTriangle) {
    // Two overlapping front-facing triangles at z = -2 (near) and z = -4 (far), both
    // orders; the overlap must show the near one.
    for (bool near_first : {true, false}) {
        SCOPED_TRACE(near_first ? "near triangle first" : "far triangle first");
        std::vector<glm::vec3> near{{-1, -1, -2}, {1, -1, -2}, {0, 1, -2}};
        std::vector<glm::vec3> far{{-2, -1.5f, -4}, {2, -1.5f, -4}, {0, 2.5f, -4}};
        std::vector<glm::vec3> positions = near_first ? near : far;
        positions.insert(positions.end(), (near_first ? far : near).begin(),
                         (near_first ? far : near).end());
        Scene scene = scene_with(positions, {{0, 1, 2}, {3, 4, 5}});
        Camera camera = look_at({0, 0, 0}, {0, 0, -1}, {0, 1, 0});
        GBuffer g = rasterize(scene, camera, 80, 80);
        uint32_t near_id = near_first ? 0 : 1;
        size_t near_count = 0, far_count = 0;
        for (size_t i = 0; i < g.covered(); ++i) {
            uint32_t x = g.pixel[i] % 80, y = g.pixel[i] / 80;
            Expect e = expected(scene, camera, 80, 80, near_id, x, y);
            if (e == Expect::Yes) {
                EXPECT_EQ(g.triangle[i], near_id);
            } else if (e == Expect::No) {
                EXPECT_EQ(g.triangle[i], 1 - near_id);
            }
            (g.triangle[i] == near_id ? near_count : far_count)++;
        }
        EXPECT_GT(near_count, 200u);
        EXPECT_GT(far_count, 200u);
        EXPECT_EQ(check_samples(scene, camera, g), g.covered());
    }
}

// alphaMode MASK with a base colour texture: a quad at z = -1 (x, y in [-0.3, 0.3], u along
// x) in front of a wall at z = -2, its texture four texels wide with alphas 0, 1, 0.6 and 0.7
// (nearest), its baseColorFactor alpha 0.8 and cutoff 0.5: the fragments of quarters 0 and 2
// (0.8 x 0.6 = 0.48) are cut out and show the wall; quarters 1 and 3 (0.8, 0.56) stay. Each
// pixel's expected quarter comes from where its ray meets the quad's plane.
TEST(Raster, TextureAlphaCutsOutMaskFragments) {
    Scene s;
    s.materials = {phong_material({0.5f, 0.5f, 0.5f}, {0, 0, 0}, 1.0f),
                   phong_material({0.9f, 0.2f, 0.1f}, {0, 0, 0}, 1.0f)};
    append_grid(s, {-4, -4, -2}, {8, 0, 0}, {0, 8, 0}, 1, 0);
    append_grid(s, {-0.3f, -0.3f, -1}, {0.6f, 0, 0}, {0, 0.6f, 0}, 3, 1);
    for (const glm::vec3& p : s.positions) s.texcoords.push_back({(p.x + 0.3f) / 0.6f, 0.5f});
    Texture t;
    t.width = 4;
    t.height = 1;
    const float alphas[4] = {0.0f, 1.0f, 0.6f, 0.7f};
    for (float a : alphas) t.texels.push_back({1, 1, 1, a});
    t.filter = t.min_filter = TextureFilter::Nearest;
    t.mip_filter = MipFilter::None;
    s.textures = {t};
    s.materials[1].base_color_texture.index = 0;
    s.materials[1].alpha_cutoff = 0.5f;
    s.materials[1].base_alpha = 0.8f;
    const uint32_t size = 64;
    Camera camera = look_at({0, 0, 0}, {0, 0, -1}, {0, 1, 0});
    camera.yfov = 0.8f;
    const GBuffer g = rasterize(s, camera, size, size);
    ASSERT_EQ(g.covered(), size_t(size) * size);  // the wall behind covers every pixel
    const double half = std::tan(0.4);            // the view's half-extent at depth 1
    size_t kept = 0, cut = 0;
    for (size_t i = 0; i < g.covered(); ++i) {
        const uint32_t x = g.pixel[i] % size, y = g.pixel[i] / size;
        const double wx = ((x + 0.5) / (size / 2.0) - 1.0) * half,
                     wy = (1.0 - (y + 0.5) / (size / 2.0)) * half;
        if (std::fabs(wx) > 0.29 || std::fabs(wy) > 0.29) continue;  // near or outside the quad's edge
        const double u = (wx + 0.3) / 0.6, quarter = 4.0 * u;
        if (std::fabs(quarter - std::round(quarter)) < 0.05) continue;  // near a texel edge
        const bool keeps = 0.8 * alphas[int(quarter)] >= 0.5;
        EXPECT_EQ(s.triangle_material[g.triangle[i]], keeps ? 1u : 0u)
            << "pixel " << x << ", " << y << " u " << u;
        (keeps ? kept : cut)++;
    }
    EXPECT_GT(kept, 200u);
    EXPECT_GT(cut, 200u);
    // Without the test (OPAQUE) the whole quad is in front.
    s.materials[1].alpha_cutoff = -1.0f;
    const GBuffer opaque = rasterize(s, camera, size, size);
    size_t front = 0;
    for (size_t i = 0; i < opaque.covered(); ++i) front += s.triangle_material[opaque.triangle[i]] == 1;
    EXPECT_GT(front, kept + cut);
}

TEST(Raster, DepthTieGoesToTheSmallerTriangleId) {
    // The same triangle twice (different materials, to tell them apart).
    Scene scene =
        scene_with({{-1, -1, -2}, {1, -1, -2}, {0, 1, -2}}, {{0, 1, 2}, {0, 1, 2}}, {1, 0});
    Camera camera = look_at({0, 0, 0}, {0, 0, -1}, {0, 1, 0});
    for (unsigned threads : {1u, 3u}) {
        GBuffer g = rasterize(scene, camera, 64, 64, {threads});
        ASSERT_GT(g.covered(), 100u);
        for (size_t i = 0; i < g.covered(); ++i) {
            EXPECT_EQ(g.triangle[i], 0u);
            EXPECT_EQ(g.material[i], 1u);
        }
    }
}

TEST(Raster, SameOutputForAnyThreadCount) {
    // Enough triangles and pixels for many tiles and setup chunks.
    Scene scene = jittered_grid(181, 121, -18.0, 18.0, -6.0, 16.0, 5, hills);
    scene.triangle_material[17] = 1;
    Camera camera = grid_camera();
    GBuffer one = rasterize(scene, camera, 333, 257, {1});
    ASSERT_GT(one.covered(), size_t(333 * 257 / 2));
    for (unsigned threads : {2u, 3u, 4u, 0u}) {
        SCOPED_TRACE(threads);
        expect_identical(one, rasterize(scene, camera, 333, 257, {threads}));
    }
}

TEST(Raster, RejectsBadSizesAndCameras) {
    Scene scene = scene_with({{-1, -1, -2}, {1, -1, -2}, {0, 1, -2}}, {{0, 1, 2}});
    Camera camera = look_at({0, 0, 0}, {0, 0, -1}, {0, 1, 0});
    EXPECT_THROW(rasterize(scene, camera, 0, 10), InputError);
    EXPECT_THROW(rasterize(scene, camera, 10, 0), InputError);
    EXPECT_THROW(rasterize(scene, camera, 65537, 1), InputError);
    EXPECT_THROW(rasterize(scene, camera, 1, 65537), InputError);
    EXPECT_THROW(rasterize(scene, camera, 20000, 20000), InputError);  // > 2^28 pixels
    EXPECT_NO_THROW(rasterize(scene, camera, 65536, 1));
    EXPECT_THROW(projection_matrix(camera, 0, 10), InputError);

    for (float yfov : {0.0f, -0.5f, std::numbers::pi_v<float>, 4.0f, std::nanf("")}) {
        Camera bad = camera;
        bad.yfov = yfov;
        EXPECT_THROW(rasterize(scene, bad, 16, 16), InputError) << yfov;
    }
    for (float znear : {0.0f, -1.0f, std::nanf("")}) {
        Camera bad = camera;
        bad.znear = znear;
        EXPECT_THROW(rasterize(scene, bad, 16, 16), InputError) << znear;
    }
    Camera bad_far = camera;
    bad_far.zfar = camera.znear * 0.5f;
    EXPECT_THROW(rasterize(scene, bad_far, 16, 16), InputError);
}

TEST(Raster, RejectsMalformedScenes) {
    Camera camera = look_at({0, 0, 0}, {0, 0, -1}, {0, 1, 0});
    Scene scene = scene_with({{-1, -1, -2}, {1, -1, -2}, {0, 1, -2}}, {{0, 1, 3}});
    EXPECT_THROW(rasterize(scene, camera, 16, 16), InputError);  // vertex 3 does not exist
    scene.triangles = {{0, 1, 2}};
    scene.triangle_material = {2};
    EXPECT_THROW(rasterize(scene, camera, 16, 16), InputError);  // material 2 does not exist
    scene.triangle_material = {};
    EXPECT_THROW(rasterize(scene, camera, 16, 16), InputError);  // no material per triangle
    scene.triangle_material = {0};
    EXPECT_GT(rasterize(scene, camera, 16, 16).covered(), 0u);
}

TEST(RasterPerformance, MillionTrianglesFullHd) {
    // A displaced 708 x 708 grid: 999,698 triangles seen obliquely at 1920 x 1080.
    Scene scene = jittered_grid(708, 708, -18.0, 18.0, -6.0, 16.0, 9, hills);
    Camera camera = grid_camera();
    ASSERT_GE(scene.triangles.size(), 999'000u);
    for (unsigned threads : {0u, 1u}) {
        RasterOptions options;
        options.threads = threads;
        rasterize(scene, camera, 1920, 1080, options);  // warm-up (page faults, caches)
        const int runs = 3;
        double best = std::numeric_limits<double>::infinity();
        size_t covered = 0;
        for (int r = 0; r < runs; ++r) {
            auto start = std::chrono::steady_clock::now();
            GBuffer g = rasterize(scene, camera, 1920, 1080, options);
            double s =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            best = std::min(best, s);
            covered = g.covered();
        }
        EXPECT_EQ(covered, size_t(1920) * 1080);  // the grid fills the screen
        std::printf("rasterize: %zu triangles, 1920x1080, %u threads: best of %d %.1f ms\n",
                    scene.triangles.size(),
                    threads == 0 ? std::thread::hardware_concurrency() : threads, runs, best * 1e3);
        RecordProperty(threads == 0 ? "ms_all_threads" : "ms_one_thread", int(best * 1e3));
    }
}

}  // namespace
}  // namespace clshade
