// Texture footprints in double (host/reference/texture_footprint.hpp): the level of detail of a
// plane facing the camera worked out by hand, and on tilted triangles seen off-centre the
// closed form against the next pixel's ray intersected with the plane directly.
#include "reference/texture_footprint.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "raster/gbuffer.hpp"

namespace clshade {
namespace {

// The pixel steps reach the kernel rounded to float: a relative 2^-24 on a footprint's length,
// under 1e-7 on its log2; 1e-6 leaves room for the double arithmetic's own roundings.
constexpr double kLodTolerance = 1e-6;
// The closed form against a direct intersection: the same geometry by two routes in double,
// from float-rounded steps in the closed form: relative 1e-6 of the barycentric changes.
constexpr double kRelativeTolerance = 1e-6;
// The most the reference's bound on the kernel's level-of-detail error may be for a
// well-conditioned footprint (a plane facing the camera): its counted roundings come to about
// 5e-6 there; a bound 20x larger would mean it had grown with an ill-conditioning the case does
// not have (and would no longer tell a level from its neighbour's blend weight to 1e-4).
constexpr double kWellConditionedLodError = 1e-4;

// One triangle p0 p1 p2 with texture coordinates t0 t1 t2 and a 256 x 128 texture.
Scene one_triangle(glm::vec3 p0, glm::vec3 p1, glm::vec3 p2, glm::vec2 t0, glm::vec2 t1, glm::vec2 t2) {
    Scene s;
    s.positions = {p0, p1, p2};
    s.normals.assign(3, glm::normalize(glm::cross(p1 - p0, p2 - p0)));
    s.texcoords = {t0, t1, t2};
    s.triangles = {{0, 1, 2}};
    s.triangle_material = {0};
    s.materials.resize(1);
    Texture t;
    t.width = 256, t.height = 128;
    t.texels.assign(size_t(t.width) * t.height, glm::vec4(1.0f));
    s.textures = {t};
    s.materials[0].base_color_texture.index = 0;
    return s;
}

// A camera at the origin looking down -z with tan(yfov / 2) = 1/2: on a 100 x 100 image one
// pixel step is 1/100 at unit depth.
Camera straight_camera(bool orthographic = false) {
    Camera c;
    c.view = glm::mat4(1.0f);
    c.position = glm::vec3(0.0f);
    c.yfov = 2.0f * std::atan(0.5f);
    c.orthographic = orthographic;
    c.ymag = 2.0f;
    return c;
}

TEST(TextureFootprint, PlaneFacingTheCameraByHand) {
    // The plane z = -4, u = (x + 2) / 4, v = (y + 2) / 4: a pixel step at depth 4 is 4 / 100
    // world units, 1/100 in u, 2.56 of the 256 texels across (1.28 of the 128 down): lambda =
    // log2(2.56).
    const Scene s = one_triangle({-2, -2, -4}, {2, -2, -4}, {-2, 2, -4}, {0, 0}, {1, 0}, {0, 1});
    const Camera camera = straight_camera();
    const PixelRays rays = pixel_rays(camera, 100, 100);
    const glm::dvec3 P(0.1, -0.3, -4.0), G(0, 0, 1);
    const TextureFootprint fp = reference_footprint(s, rays, glm::dvec3(0.0), 0, P, G);
    ASSERT_FALSE(fp.none);
    ASSERT_FALSE(fp.unbounded);
    const TextureLod lod = reference_texture_lod(s, s.materials[0].base_color_texture, 0, fp);
    EXPECT_NEAR(lod.lambda, std::log2(2.56), kLodTolerance);
    EXPECT_GT(lod.error, 0.0);
    EXPECT_LT(lod.error, kWellConditionedLodError);  // a well-conditioned footprint: the kernel's level is near
    // Orthographic, ymag 2: a pixel step is 4 / 100 world units at any depth, the same lambda.
    const TextureFootprint ortho =
        reference_footprint(s, pixel_rays(straight_camera(true), 100, 100), glm::dvec3(0.0), 0, P, G);
    EXPECT_NEAR(reference_texture_lod(s, s.materials[0].base_color_texture, 0, ortho).lambda, std::log2(2.56),
                kLodTolerance);
    // Without pixel rays, no footprint: the finest level.
    const TextureFootprint none = reference_footprint(s, PixelRays{}, glm::dvec3(0.0), 0, P, G);
    EXPECT_TRUE(none.none);
    EXPECT_EQ(reference_texture_lod(s, s.materials[0].base_color_texture, 0, none).lambda, -INFINITY);
}

// Barycentrics (b1, b2) of X in the triangle's plane, by least squares on the edges.
glm::dvec2 barycentrics_of(const Scene& s, glm::dvec3 X) {
    const glm::dvec3 p0(s.positions[0]), e1 = glm::dvec3(s.positions[1]) - p0,
                                         e2 = glm::dvec3(s.positions[2]) - p0;
    const glm::dvec3 d = X - p0;
    const double a = glm::dot(e1, e1), b = glm::dot(e1, e2), c = glm::dot(e2, e2);
    const double r1 = glm::dot(d, e1), r2 = glm::dot(d, e2), det = a * c - b * b;
    return {(c * r1 - b * r2) / det, (a * r2 - b * r1) / det};
}

TEST(TextureFootprint, ClosedFormIsTheNextPixelsRayMeetingThePlane) {
    const Scene s = one_triangle({-3, -1, -2}, {2, -1.5f, -7}, {0.5f, 3, -5}, {0, 0}, {1, 0}, {0, 1});
    for (bool orthographic : {false, true}) {
        SCOPED_TRACE(orthographic ? "orthographic" : "perspective");
        const PixelRays rays = pixel_rays(straight_camera(orthographic), 100, 100);
        // The rays with the float-rounded steps the footprint uses.
        const glm::dvec3 corner(rays.corner), sx(glm::vec3(rays.step_x)), sy(glm::vec3(rays.step_y)),
            f(glm::vec3(rays.forward));
        const glm::dvec3 p0(s.positions[0]);
        const glm::dvec3 n =
            glm::normalize(glm::cross(glm::dvec3(s.positions[1]) - p0, glm::dvec3(s.positions[2]) - p0));
        for (const glm::dvec2 pixel :
             {glm::dvec2(50.5, 50.5), glm::dvec2(13.25, 71.5), glm::dvec2(88.5, 20.75)}) {
            // Where the ray of image point `pixel` meets the plane.
            auto hit = [&](glm::dvec2 at) {
                const glm::dvec3 v = corner + at.x * sx + at.y * sy;
                const glm::dvec3 origin = orthographic ? v : glm::dvec3(0.0), dir = orthographic ? f : v;
                return origin + (glm::dot(n, p0 - origin) / glm::dot(n, dir)) * dir;
            };
            const glm::dvec3 P = hit(pixel);
            const glm::dvec2 b = barycentrics_of(s, P);
            const glm::dvec2 bx = barycentrics_of(s, hit(pixel + glm::dvec2(1, 0))) - b;
            const glm::dvec2 by = barycentrics_of(s, hit(pixel + glm::dvec2(0, 1))) - b;
            PixelRays rounded = rays;
            rounded.step_x = sx, rounded.step_y = sy, rounded.forward = f;
            const TextureFootprint fp = reference_footprint(s, rounded, glm::dvec3(0.0), 0, P, n);
            ASSERT_FALSE(fp.none);
            ASSERT_FALSE(fp.unbounded);
            const glm::dvec4 expected(bx.x, bx.y, by.x, by.y);
            for (int k = 0; k < 4; ++k)
                EXPECT_NEAR(fp.db[k], expected[k], kRelativeTolerance * glm::length(expected)) << k;
        }
    }
}

TEST(TextureFootprint, NextRayAlongOrAwayFromThePlaneIsUnbounded) {
    // The plane y = 1 (a ceiling) seen from the origin looking down -z; the horizon is image
    // row 50. Image point row 49.9 looks just above it and meets the ceiling far away; the
    // next row down looks below the horizon and runs away from it: no bounded footprint.
    const Scene s = one_triangle({-50, 1, -1}, {50, 1, -1}, {0, 1, -1000}, {0, 0}, {1, 0}, {0, 1});
    const PixelRays rays = pixel_rays(straight_camera(), 100, 100);
    const glm::dvec3 d =
        glm::dvec3(rays.corner) + 50.0 * glm::dvec3(rays.step_x) + 49.9 * glm::dvec3(rays.step_y);
    const glm::dvec3 P = d * (1.0 / d.y);
    const TextureFootprint fp = reference_footprint(s, rays, glm::dvec3(0.0), 0, P, glm::dvec3(0, -1, 0));
    EXPECT_TRUE(fp.unbounded);
    const TextureLod lod = reference_texture_lod(s, s.materials[0].base_color_texture, 0, fp);
    EXPECT_EQ(lod.lambda, INFINITY);  // the coarsest level
}

}  // namespace
}  // namespace clshade
