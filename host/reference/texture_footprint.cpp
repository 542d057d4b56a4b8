#include "reference/texture_footprint.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>

namespace clshade {

namespace {

using glm::dvec2;
using glm::dvec3;

constexpr double u = 0x1p-24;  // float's unit roundoff
constexpr double infinity = std::numeric_limits<double>::infinity();
// Every bound below counts each float rounding once, to first order, with at most these many
// roundings per step as written; the result is doubled for margin (as the texture coordinate
// error is, direct_lighting_reference.cpp).
constexpr double kMargin = 2.0;
// Magnitudes beyond which a float intermediate may overflow (or, for the triangle's |m|^2,
// underflow) in the kernel: there the kernel's footprint is not bounded by this model.
constexpr double kFloatLarge = FLT_MAX / 64.0, kFloatSmall = FLT_MIN * 64.0;

// The kernel's cls_pixel_step_on_plane in double, with a bound on the float step's error.
// Returns false where a next ray runs parallel to the plane or away from it; `trusted` is
// false where the float kernel may decide that differently (the decision's denominator
// within its error of 0) or overflow.
bool step_on_plane(dvec3 n, dvec3 s, dvec3 r, double depth, dvec3 f, bool orthographic, dvec3& step,
                   double& error, bool& trusted) {
    const double ls = glm::length(s), lr = glm::length(r);
    if (orthographic) {
        const double k = glm::dot(n, f);
        const dvec3 num = glm::cross(n, glm::cross(s, f));
        // n, f unit: k (3 products, 2 sums) within 4u, n . s within 4u |s|; the kernel's
        // s (n . f) - f (n . s) from those and its three roundings, within 12u |s|.
        const double dk = 4 * u, dnum = 12 * u * ls;
        trusted = std::fabs(k) > dk;
        if (k == 0) return false;
        step = num / k;
        error = dnum / std::fabs(k) + glm::length(num) * dk / (k * k) + u * glm::length(step);
        return true;
    }
    const double nr = glm::dot(n, r), ns = glm::dot(n, s), k = nr + depth * ns;
    // r = P - eye within u |r|; depth and n . r within 5u |r|; n . s within 4u |s|; k's sum
    // and product two more roundings: within 16u |r| (1 + |s|) all told (|depth| <= |r|).
    const double dk = 16 * u * lr * (1 + ls), ddepth = 5 * u * lr;
    trusted = std::fabs(k) > dk && std::fabs(nr) > 5 * u * lr && lr * ls * std::max(lr, 1.0) < kFloatLarge;
    if (!(k / nr > 0)) return false;
    const dvec3 num = glm::cross(n, glm::cross(s, r));
    const double q = depth / k;
    step = q * num;
    // The kernel's s (n . r) - r (n . s) (n x (s x r) expanded) from n . r and n . s and r's
    // errors and its three roundings: within 14u |s| |r|, 16u for margin; q = depth / k from
    // the errors of both and its division.
    const double dnum = 16 * u * ls * lr;
    const double dq = ddepth / std::fabs(k) + std::fabs(depth) * dk / (k * k) + u * std::fabs(q);
    error = std::fabs(q) * dnum + glm::length(num) * dq + u * glm::length(step);
    return true;
}

}  // namespace

TextureFootprint reference_footprint(const Scene& scene, const PixelRays& rays, dvec3 eye, uint32_t triangle,
                                     dvec3 P, dvec3 G) {
    TextureFootprint fp;
    // The steps as the kernel gets them: rounded to float.
    const dvec3 sx(glm::vec3(rays.step_x)), sy(glm::vec3(rays.step_y)), f(glm::vec3(rays.forward));
    if (sx == dvec3(0.0) && sy == dvec3(0.0)) return fp;
    const glm::uvec3 v = scene.triangles[triangle];
    const dvec3 p0(scene.positions[v.x]);
    const dvec3 e1 = dvec3(scene.positions[v.y]) - p0, e2 = dvec3(scene.positions[v.z]) - p0;
    const dvec3 m = glm::cross(e1, e2);
    const double mm = glm::dot(m, m);
    if (!(mm > 0)) return fp;
    fp.none = false;
    const dvec3 r = P - eye;
    const double depth = glm::dot(r, f);
    dvec3 dx, dy;
    double ex = 0, ey = 0;
    bool trusted_x = true, trusted_y = true;
    const bool bounded = step_on_plane(G, sx, r, depth, f, rays.orthographic, dx, ex, trusted_x) &&
                         step_on_plane(G, sy, r, depth, f, rays.orthographic, dy, ey, trusted_y);
    const double le1 = glm::length(e1), le2 = glm::length(e2), lm = std::sqrt(mm);
    const bool trusted = trusted_x && trusted_y && mm > kFloatSmall && mm < kFloatLarge &&
                         le1 * le2 * std::max(le1, le2) < kFloatLarge;
    if (!bounded) {
        fp.unbounded = true;
        if (!trusted) fp.db_error = glm::dvec4(infinity);
        return fp;
    }
    fp.db = glm::dvec4(glm::dot(glm::cross(dx, e2), m), glm::dot(glm::cross(e1, dx), m),
                       glm::dot(glm::cross(dy, e2), m), glm::dot(glm::cross(e1, dy), m)) /
            mm;
    if (!trusted) {
        fp.db_error = glm::dvec4(infinity);
        return fp;
    }
    // db1 = d . (e2 x m) / m . m (the kernel's form) with the edges within u |e|, m within
    // 4u |e1| |e2|, e2 x m within |e2| |m| (4u c + 2u): within (|e2| / |m|) err(d) + B1 (10u +
    // 12u c), B1 = |d| |e2| / |m| >= |db1|, c = |e1| |e2| / |m| (the triangle's condition);
    // likewise db2 with e1.
    const double c = le1 * le2 / lm;
    auto db_error = [&](dvec3 d, double err, double edge) {
        return edge / lm * err + glm::length(d) * edge / lm * (10 * u + 12 * u * c);
    };
    fp.db_error = kMargin * glm::dvec4(db_error(dx, ex, le2), db_error(dx, ex, le1), db_error(dy, ey, le2),
                                       db_error(dy, ey, le1));
    return fp;
}

TextureLod reference_texture_lod(const Scene& scene, const TextureRef& ref, uint32_t triangle,
                                 const TextureFootprint& fp) {
    if (fp.none) return {-infinity, 0};
    if (fp.unbounded) return {infinity, fp.db_error.x};
    const Texture& t = scene.textures[size_t(ref.index)];
    const std::vector<glm::vec2>& set = scene.texcoord_set(ref.texcoord);
    const glm::uvec3 v = scene.triangles[triangle];
    // The coordinate differences as the kernel forms them (in float: one rounding each).
    const dvec2 t0(set[v.x]);
    const dvec2 d1 = dvec2(set[v.y]) - t0, d2 = dvec2(set[v.z]) - t0;
    dvec2 dx = d1 * fp.db.x + d2 * fp.db.y, dy = d1 * fp.db.z + d2 * fp.db.w;
    // Each within |d1| err(db1) + |d2| err(db2) + 4u (|d1 db1| + |d2 db2|) (the differences'
    // and the products' and sum's roundings).
    const double l1 = glm::length(d1), l2 = glm::length(d2);
    double ex =
        l1 * fp.db_error.x + l2 * fp.db_error.y + 4 * u * (l1 * std::fabs(fp.db.x) + l2 * std::fabs(fp.db.y));
    double ey =
        l1 * fp.db_error.z + l2 * fp.db_error.w + 4 * u * (l1 * std::fabs(fp.db.z) + l2 * std::fabs(fp.db.w));
    const TextureTransform& tr = ref.transform;
    if (!tr.identity()) {
        // The linear part, with cos and sin rounded to float as the kernel has them.
        const double c = double(float(std::cos(double(tr.rotation)))),
                     s = double(float(std::sin(double(tr.rotation))));
        const double su = tr.scale.x, sv = tr.scale.y;
        auto apply = [&](dvec2 d) {
            const dvec2 k(su * d.x, sv * d.y);
            return dvec2(c * k.x + s * k.y, c * k.y - s * k.x);
        };
        dx = apply(dx), dy = apply(dy);
        // |R S| <= max(|su|, |sv|) (|c| + |s|); its four roundings (scale, two products, sum).
        const double norm = std::max(std::fabs(su), std::fabs(sv)) * (std::fabs(c) + std::fabs(s));
        ex = norm * (ex + 4 * u * glm::length(dx / std::max(norm, DBL_MIN))) + 4 * u * glm::length(dx);
        ey = norm * (ey + 4 * u * glm::length(dy / std::max(norm, DBL_MIN))) + 4 * u * glm::length(dy);
    }
    const dvec2 size(t.width, t.height);
    const double largest = std::max(size.x, size.y);
    const double lx = glm::length(dx * size), ly = glm::length(dy * size);
    const double lambda = std::log2(std::max(lx, ly));
    // rho = max(|dx|, |dy|) in texels moves by at most the larger error (max is 1-Lipschitz),
    // plus the size product's and the squared length's roundings (3u relative).
    const double rho = std::max(lx, ly);
    const double drho = largest * std::max(ex, ey) + 4 * u * rho;
    if (!(rho > 0) || !(drho < 0.5 * rho) || rho > std::sqrt(kFloatLarge)) {
        // rho = 0 is no minification either way unless its error allows one.
        if (rho == 0 && drho == 0) return {-infinity, 0};
        return {lambda, infinity};
    }
    // |log2 rho' - log2 rho| <= -log2(1 - drho / rho); log2 within 3 ulp in OpenCL (|lambda| + 1
    // bounds the float result's size), then halved; the product by 0.5 is exact.
    const double error =
        kMargin * (-std::log2(1.0 - drho / rho) + 3.0 * 0x1p-23 * (std::fabs(2 * lambda) + 1));
    return {lambda, error};
}

}  // namespace clshade
