// The antialiased direct pass (--aa N): its sub-pixel pattern, the rasteriser's sub-pixel
// offset (sign and size), the kernel against the double-precision reference, --aa 1 against
// the plain pass, and the coverage an edge gets, on every OpenCL device.
#include "passes/antialiased_direct.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "bvh/bvh.hpp"
#include "common/error.hpp"
#include "passes/direct_lighting.hpp"
#include "raster/gbuffer.hpp"
#include "raster/validate.hpp"
#include "reference/antialiased_direct_reference.hpp"
#include "support/devices.hpp"
#include "support/lighting_check.hpp"
#include "support/test_scenes.hpp"

namespace clshade {
namespace {

// A sample point this close to an edge (pixels) may land on either side: vertices snap to
// 1/256 pixel, which moves an edge by up to 1/512; 0.01 is 5x that.
constexpr double edge_probe = 0.01;
// How far a 16-sample box-filtered pixel's alpha may be from the area the edge covers. The
// pattern's worst case over every straight edge through a pixel (3600 directions x 2001
// positions, measured with antialiasing_offsets(16, box)) is 0.154, well inside the
// 1/sqrt(16) = 0.25 one expects of a stratified 16-point set; snapping moves the edge by
// 1/512 pixel (at most 0.003 of area) and the sweep's spacing hides at most 0.002 more.
constexpr double edge_coverage_tolerance = 0.17;
// The same error averaged along an edge: 0.025 over the sweep above; 2x margin. A pattern
// shifted within the pixel (half a pixel: 0.5 of area at a steep edge) makes it far larger;
// a mirrored one is caught sample by sample instead.
constexpr double edge_coverage_mean_tolerance = 0.05;
// World positions on a plane facing the eye, relative to its distance: the G-buffer stores
// floats (6e-8) and the test's unprojection goes through the float projection matrix.
constexpr double position_tolerance = 1e-5;
// As in direct_lighting_test.cpp: float and double shadow rays may disagree where they graze
// a silhouette, each such value off by a whole light (over N samples: a share of one).
constexpr double shadow_edge_fraction = 0.005;

// ---------------------------------------------------------------------------------------
// A convex polygon given in screen coordinates (pixels, y down), placed at view depth
// `depth` in front of origin_camera(): its vertices project back to exactly those points.

struct ScreenPoint {
    double x, y;
};

Scene screen_polygon_scene(const std::vector<ScreenPoint>& corners, uint32_t width, uint32_t height,
                           double depth, glm::vec3 emission) {
    Scene scene;
    scene.camera = test::origin_camera(0.9f);
    const glm::dmat4 projection(projection_matrix(scene.camera, width, height));
    for (const ScreenPoint& p : corners) {
        const double ndc_x = 2 * p.x / width - 1, ndc_y = 1 - 2 * p.y / height;
        scene.positions.emplace_back(float(ndc_x * depth / projection[0][0]),
                                     float(ndc_y * depth / projection[1][1]), float(-depth));
        scene.normals.emplace_back(0.0f, 0.0f, 1.0f);
    }
    // Corners listed clockwise on screen (y down) are counter-clockwise in NDC: front faces.
    for (uint32_t k = 1; k + 1 < corners.size(); ++k) {
        scene.triangles.emplace_back(0u, k, k + 1);
        scene.triangle_material.push_back(0);
    }
    Material m = phong_material(glm::vec3(0.0f), glm::vec3(0.0f), 1.0f);
    m.emission = emission;  // no lights, no ambient: every covered sample is exactly this
    scene.materials = {m};
    return scene;
}

// Area of the unit pixel [x, x+1] x [y, y+1] on the side a.p < c of a line.
double covered_area(double x, double y, double ax, double ay, double c) {
    const ScreenPoint square[4] = {{x, y}, {x + 1, y}, {x + 1, y + 1}, {x, y + 1}};
    std::vector<ScreenPoint> kept;
    for (int i = 0; i < 4; ++i) {
        const ScreenPoint p = square[i], q = square[(i + 1) % 4];
        const double dp = ax * p.x + ay * p.y - c, dq = ax * q.x + ay * q.y - c;
        if (dp < 0) kept.push_back(p);
        if ((dp < 0) != (dq < 0)) {
            const double t = dp / (dp - dq);
            kept.push_back({p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)});
        }
    }
    double twice = 0;
    for (size_t i = 0; i < kept.size(); ++i) {
        const ScreenPoint p = kept[i], q = kept[(i + 1) % kept.size()];
        twice += p.x * q.y - q.x * p.y;
    }
    return std::fabs(twice) / 2;
}

// ---------------------------------------------------------------------------------------
// Host only: the pattern and the rasteriser's offset.

TEST(AntialiasingPattern, MatchesTheReferenceAndStaysInTheFilter) {
    for (PixelFilterKind kind :
         {PixelFilterKind::Box, PixelFilterKind::Gaussian, PixelFilterKind::BlackmanHarris})
        for (uint32_t samples : {1u, 2u, 5u, 16u, 64u}) {
            const PixelFilter filter{kind, default_filter_width(kind)};
            SCOPED_TRACE(to_string(kind) + " " + std::to_string(samples));
            const auto offsets = antialiasing_offsets(samples, filter);
            ASSERT_EQ(offsets, reference_antialiasing_offsets(samples, filter));
            for (const glm::vec2& o : offsets) {
                EXPECT_LE(std::fabs(o.x), filter.width / 2);
                EXPECT_LE(std::fabs(o.y), filter.width / 2);
            }
        }
    // One sample is the pixel centre, whatever the filter: --aa 1 is the plain pass.
    EXPECT_EQ(antialiasing_offsets(1, {PixelFilterKind::Gaussian, 3.0}),
              std::vector<glm::vec2>{glm::vec2(0.0f)});
}

TEST(AntialiasingPattern, SixteenBoxSamplesAreA02Net) {
    // Through a box filter of width 1 the offset is u - 1/2: each of the 5 ways of cutting
    // the pixel into 16 equal elementary rectangles (1 x 16, 2 x 8, ..., 16 x 1) must hold
    // one sample per rectangle.
    const auto offsets = antialiasing_offsets(16, PixelFilter{});
    for (int a = 0; a <= 4; ++a) {
        const int columns = 1 << a, rows = 16 >> a;
        std::vector<int> count(16, 0);
        for (const glm::vec2& o : offsets) {
            const int i = std::min(columns - 1, int(std::floor((double(o.x) + 0.5) * columns)));
            const int j = std::min(rows - 1, int(std::floor((double(o.y) + 0.5) * rows)));
            ++count[size_t(j * columns + i)];
        }
        EXPECT_EQ(count, std::vector<int>(16, 1)) << columns << " x " << rows << " rectangles";
    }
}

TEST(AntialiasingPattern, RejectsBadSampleCounts) {
    EXPECT_THROW(validate_antialiasing(0, PixelFilter{}), InputError);
    EXPECT_THROW(validate_antialiasing(max_antialiasing_samples + 1, PixelFilter{}), InputError);
    EXPECT_THROW(validate_antialiasing(4, {PixelFilterKind::Box, 0.0}), InputError);
    EXPECT_NO_THROW(validate_antialiasing(max_antialiasing_samples, PixelFilter{}));
}

// A rectangle covering screen x < 10.25 and y < 6.25. Pixel (x, y) sees the screen point
// (x + 1/2 + offset.x, y + 1/2 + offset.y), so it is covered exactly when
// x < 9.75 - offset.x and y < 5.75 - offset.y; and the surface point it records is the one at
// that screen point, not at its centre.
TEST(SubpixelOffset, MovesTheSamplePointByTheOffset) {
    constexpr uint32_t width = 32, height = 24;
    constexpr double edge_x = 10.25, edge_y = 6.25, depth = 3.0;
    const Scene scene = screen_polygon_scene({{-50, -50}, {-50, edge_y}, {edge_x, edge_y}, {edge_x, -50}},
                                             width, height, depth, {});
    const glm::dmat4 projection(projection_matrix(scene.camera, width, height));
    // Offsets whose sample points stay >= 0.05 pixel (25x the snapping reach) from the edges.
    const glm::vec2 offsets[] = {{0.0f, 0.0f},  {0.3f, 0.0f},   {-0.3f, 0.0f}, {0.6f, -0.6f}, {-0.6f, 1.6f},
                                 {1.6f, -1.6f}, {-1.6f, -0.3f}, {8.0f, 0.3f},  {-8.0f, -8.0f}};
    for (const glm::vec2& o : offsets) {
        SCOPED_TRACE("offset (" + std::to_string(o.x) + ", " + std::to_string(o.y) + ")");
        RasterOptions options;
        options.subpixel_offset = o;
        const GBuffer g = rasterize(scene, scene.camera, width, height, options);
        const int last_x = int(std::ceil(edge_x - 0.5 - o.x)) - 1,
                  last_y = int(std::ceil(edge_y - 0.5 - o.y)) - 1;
        ASSERT_EQ(g.covered(), size_t(last_x + 1) * size_t(last_y + 1));
        for (size_t i = 0; i < g.covered(); ++i) {
            const uint32_t x = g.pixel[i] % width, y = g.pixel[i] / width;
            ASSERT_LE(int(x), last_x);
            ASSERT_LE(int(y), last_y);
            const double sx = x + 0.5 + o.x, sy = y + 0.5 + o.y;
            const double wx = (2 * sx / width - 1) * depth / projection[0][0];
            const double wy = (1 - 2 * sy / height) * depth / projection[1][1];
            ASSERT_NEAR(g.px[i], wx, position_tolerance * depth) << "pixel " << x << ", " << y;
            ASSERT_NEAR(g.py[i], wy, position_tolerance * depth) << "pixel " << x << ", " << y;
            ASSERT_NEAR(g.depth[i], depth, position_tolerance * depth);
        }
    }
}

TEST(SubpixelOffset, RejectsNonFiniteAndFarOffsets) {
    const Scene scene = screen_polygon_scene({{0, 0}, {0, 8}, {8, 8}, {8, 0}}, 8, 8, 2.0, {});
    const float bad[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                         -std::numeric_limits<float>::infinity(), raster::kMaxSubpixelOffset * 1.001f};
    for (float v : bad) {
        RasterOptions x_bad, y_bad;
        x_bad.subpixel_offset = {v, 0.0f};
        y_bad.subpixel_offset = {0.0f, -v};
        EXPECT_THROW(rasterize(scene, scene.camera, 8, 8, x_bad), InputError) << v;
        EXPECT_THROW(rasterize(scene, scene.camera, 8, 8, y_bad), InputError) << v;
    }
}

// Each of N samples filters textures over its share of the pixel: footprint steps scaled by
// 1 / sqrt(N), at least 1/8; bad scales are refused.
TEST(SubpixelOffset, TextureFootprintShrinksWithTheSampleCount) {
    EXPECT_EQ(antialiasing_footprint_scale(1), 1.0f);
    EXPECT_EQ(antialiasing_footprint_scale(4), 0.5f);
    EXPECT_EQ(antialiasing_footprint_scale(16), 0.25f);
    EXPECT_EQ(antialiasing_footprint_scale(1024), 0.125f);
    const Scene scene = screen_polygon_scene({{0, 0}, {0, 8}, {8, 8}, {8, 0}}, 8, 8, 2.0, {});
    RasterOptions quarter;
    quarter.footprint_scale = 0.25f;
    const GBuffer one = rasterize(scene, scene.camera, 8, 8),
                  shrunk = rasterize(scene, scene.camera, 8, 8, quarter);
    EXPECT_EQ(shrunk.rays.step_x, 0.25 * one.rays.step_x);
    EXPECT_EQ(shrunk.rays.step_y, 0.25 * one.rays.step_y);
    EXPECT_EQ(shrunk.rays.corner, one.rays.corner);  // the pixels' rays themselves unchanged
    for (float v : {-0.5f, 1.5f, std::numeric_limits<float>::quiet_NaN()}) {
        RasterOptions bad;
        bad.footprint_scale = v;
        EXPECT_THROW(rasterize(scene, scene.camera, 8, 8, bad), InputError) << v;
    }
}

// ---------------------------------------------------------------------------------------
// On every device.

class AntialiasedDirect : public test::OnEachDevice {};

// --aa 1 is the plain pass, bit for bit (even through a filter wider than the pixel, with a
// background and with shadows).
TEST_P(AntialiasedDirect, OneSampleIsThePlainPass) {
    Scene scene = test::lighting_test_scene();
    std::mt19937 rng(99);
    scene.lights = test::random_lights(rng, 5, test::AllKinds);
    const Bvh bvh = build_bvh(scene);
    LightingSettings settings;
    settings.shadows = true;
    settings.background[0] = 0.1f, settings.background[1] = 0.2f;
    settings.background[2] = 0.3f, settings.background[3] = 0.5f;
    const GBuffer g = rasterize(scene, scene.camera, 173, 97);
    const Image plain = render_direct_lighting(compute(), upload_scene(compute(), scene, scene.camera, &bvh),
                                               upload_gbuffer(compute(), g), settings);
    const Image one = render_direct_antialiased(compute(), scene, scene.camera, 173, 97, settings, &bvh, 1,
                                                {PixelFilterKind::Gaussian, 3.0});
    EXPECT_EQ(one.rgba, plain.rgba);
}

// A large emissive quad whose slanted right edge crosses the frame: every pixel's alpha is
// its share of the 16 sample points inside the edge, close to the area inside; colour is
// premultiplied; pixels wholly inside are 1, wholly outside 0.
TEST_P(AntialiasedDirect, EdgeGetsFractionalCoverage) {
    constexpr uint32_t width = 61, height = 47, samples = 16;
    // The edge: screen x = x0 + slope * y (through x0 at the top row, x1 at the bottom).
    constexpr double x0 = 20.3, x1 = 34.7, slope = (x1 - x0) / height, margin = 50;
    const glm::vec3 emission(0.25f, 0.5f, 1.0f);
    const Scene scene = screen_polygon_scene({{-margin, -margin},
                                              {-margin, height + margin},
                                              {x1 + slope * margin, height + margin},
                                              {x0 - slope * margin, -margin}},
                                             width, height, 2.0, emission);
    const PixelFilter box{PixelFilterKind::Box, 1.0};
    const Image image =
        render_direct_antialiased(compute(), scene, scene.camera, width, height, {}, nullptr, samples, box);
    const auto offsets = antialiasing_offsets(samples, box);

    // Inside is x - slope y < x0; distance from the edge is that difference over its norm.
    const double norm = std::sqrt(1 + slope * slope);
    auto inside_by = [&](double x, double y) { return (x0 - (x - slope * y)) / norm; };
    size_t interior = 0, outside = 0, edge = 0, fractional = 0;
    double error_sum = 0, error_max = 0;
    for (uint32_t y = 0; y < height; ++y)
        for (uint32_t x = 0; x < width; ++x) {
            SCOPED_TRACE("pixel " + std::to_string(x) + ", " + std::to_string(y));
            const float* p = image.at(x, y);
            const double alpha = p[3];
            for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(p[c], float(alpha) * emission[c]);
            // The samples surely in, and those near enough to the edge to go either way.
            int sure = 0, unsure = 0;
            for (const glm::vec2& o : offsets) {
                const double d = inside_by(x + 0.5 + o.x, y + 0.5 + o.y);
                sure += d > edge_probe;
                unsure += std::fabs(d) <= edge_probe;
            }
            EXPECT_GE(alpha * samples, sure);
            EXPECT_LE(alpha * samples, sure + unsure);
            const double nearest = std::min({inside_by(x, y), inside_by(x + 1, y), inside_by(x, y + 1),
                                             inside_by(x + 1, y + 1)}),
                         farthest = std::max({inside_by(x, y), inside_by(x + 1, y), inside_by(x, y + 1),
                                              inside_by(x + 1, y + 1)});
            if (nearest > edge_probe) {
                EXPECT_EQ(alpha, 1.0);
                ++interior;
            } else if (farthest < -edge_probe) {
                EXPECT_EQ(alpha, 0.0);
                ++outside;
            } else {
                const double area = covered_area(x, y, 1.0, -slope, x0);
                EXPECT_NEAR(alpha, area, edge_coverage_tolerance);
                if (area > edge_coverage_tolerance && area < 1 - edge_coverage_tolerance) {
                    EXPECT_GT(alpha, 0.0);
                    EXPECT_LT(alpha, 1.0);
                }
                fractional += alpha > 0 && alpha < 1;
                error_sum += std::fabs(alpha - area);
                error_max = std::max(error_max, std::fabs(alpha - area));
                ++edge;
            }
        }
    std::printf(
        "    %zu interior, %zu outside, %zu edge pixels (%zu fractional), |alpha - area| mean %.4f, max "
        "%.4f\n",
        interior, outside, edge, fractional, error_sum / double(edge), error_max);
    EXPECT_GT(interior, size_t(width) * height / 4);
    EXPECT_GT(outside, size_t(width) * height / 4);
    EXPECT_GE(fractional, size_t(height));  // the edge crosses every row
    EXPECT_LE(error_sum / double(edge), edge_coverage_mean_tolerance);
}

INSTANTIATE_TEST_SUITE_P(AllDevices, AntialiasedDirect, testing::ValuesIn(test::test_devices()),
                         test::device_test_name);

// Kernel against the reference: the lighting test scene (spheres with exponents up to 1e6,
// a double-sided panel seen from behind, mixed lights) at 173 x 97 (no multiple of a
// work-group size), with filters wider than the pixel, a sample count that is no power of
// two, vertex shading and shadows.
struct ReferenceCase {
    const char* name;
    PixelFilterKind filter;
    uint32_t samples;
    Shading shading;
    bool shadows;
    bool textured = false;  // test::add_random_textures: mip-mapped, footprints shrunk per sample
};

const ReferenceCase reference_cases[] = {
    {"box_16_fragment", PixelFilterKind::Box, 16, Shading::Fragment, false},
    {"gaussian_4_vertex", PixelFilterKind::Gaussian, 4, Shading::Vertex, false},
    {"blackman_harris_5_fragment_shadows", PixelFilterKind::BlackmanHarris, 5, Shading::Fragment, true},
    {"box_4_fragment_textured", PixelFilterKind::Box, 4, Shading::Fragment, false, true},
};

void PrintTo(const ReferenceCase& c, std::ostream* out) {
    *out << c.name;
}

using ReferenceParam = std::tuple<test::TestDevice, ReferenceCase>;

class AntialiasedDirectReference : public testing::TestWithParam<ReferenceParam> {};

TEST_P(AntialiasedDirectReference, MatchesReference) {
    const auto& [device, c] = GetParam();
    ComputeContext compute(all_devices().at(device.index));
    Scene scene = test::lighting_test_scene();
    std::mt19937 rng(2024);
    scene.lights = test::random_lights(rng, 6, test::AllKinds);
    if (c.textured) test::add_random_textures(scene, 17);
    const Bvh bvh = build_bvh(scene);
    LightingSettings settings;
    settings.shading = c.shading;
    settings.shadows = c.shadows;
    // Non-negative, so that the mean never cancels the lit colour against the background
    // (the bound is relative to the result).
    settings.background[0] = 0.05f, settings.background[1] = 0.1f;
    settings.background[2] = 0.2f, settings.background[3] = 0.0f;
    const PixelFilter filter{c.filter, default_filter_width(c.filter)};
    const Image kernel =
        render_direct_antialiased(compute, scene, scene.camera, 173, 97, settings, &bvh, c.samples, filter);
    const ReferenceFrame reference =
        reference_direct_antialiased(scene, scene.camera, 173, 97, settings, &bvh, c.samples, filter);
    const test::LightingComparison result = test::compare_lighting(kernel, reference);
    std::printf("    %s\n", result.describe().c_str());
    EXPECT_EQ(result.non_finite, 0u);
    const double allowed = c.shadows ? shadow_edge_fraction * double(result.values) : 0.0;
    EXPECT_LE(double(result.over_tolerance), allowed) << result.describe();
    // Edges really are antialiased: some pixels are partly covered.
    size_t partial = 0;
    for (size_t p = 0; p < reference.image.rgba.size(); p += 4)
        partial += reference.image.rgba[p + 3] > 0 && reference.image.rgba[p + 3] < 1;
    EXPECT_GT(partial, 100u);
}

std::string reference_name(const testing::TestParamInfo<ReferenceParam>& info) {
    const auto& [device, c] = info.param;
    return test::device_test_name({device, info.index}) + "_" + c.name;
}

INSTANTIATE_TEST_SUITE_P(AllDevices, AntialiasedDirectReference,
                         testing::Combine(testing::ValuesIn(test::test_devices()),
                                          testing::ValuesIn(reference_cases)),
                         reference_name);

}  // namespace
}  // namespace clshade
