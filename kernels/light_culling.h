/* Light culling for the direct pass (docs/LIGHTING.md, "Light culling"): a point or spot light
 * with a finite range contributes exactly 0 at every point at least `range` away from it
 * (cls_light_at's window 1 - (d / range)^4 clamps to 0), so a group of pixels whose positions'
 * bounding box lies beyond the range of a light can skip it without changing a bit of the
 * result. Lights are evaluated in the same order, culled or not, and a skipped light would
 * have added exactly 0 to every lane. */
#ifndef CLSHADE_LIGHT_CULLING_H
#define CLSHADE_LIGHT_CULLING_H

#include "clshade_shared.h"

/* The test skips a light only where the box's squared distance from it exceeds range^2 by
 * this factor. Why it is safe: each axis term of the box distance, fl(lo - c) or fl(c - hi),
 * is no larger than the kernel's fl(c - p) for any point p in the box (rounding is
 * monotone), and the sums, squares and cls_normalize's length add a few ulps of relative
 * error (~1e-6); a margin of 2^-10 (~1e-3) on the square dwarfs them, so every skipped light
 * has computed d / range >= 1 at every point of the box, where the window is exactly 0. */
#define CLS_CULL_MARGIN 1.0009765625f /* 1 + 2^-10 */

typedef struct ClsBox {
    float3 lo, hi;
} ClsBox;

/* The box of points that have been added so far: empty (lo = +inf, hi = -inf) to start. A NaN
 * coordinate is left out (fmin and fmax return the other operand); such a point receives no
 * light anyway (cls_light_at fails for it). */
inline ClsBox cls_empty_box(void) { return (ClsBox){(float3)(INFINITY), (float3)(-INFINITY)}; }
inline ClsBox cls_box_add(ClsBox b, float3 p) { return (ClsBox){fmin(b.lo, p), fmax(b.hi, p)}; }

/* 0 only if `light` provably adds nothing anywhere in `box`: a point or spot light with a
 * range whose sphere misses the box (by CLS_CULL_MARGIN). Lights without a range, directional
 * lights, an empty box and anything NaN always count as reaching. */
inline int cls_light_may_reach_box(global const ClsLight* light, ClsBox box)
{
    if (light->type == CLS_LIGHT_DIRECTIONAL || !(light->range > 0.0f)) return 1;
    if (!(box.lo.x <= box.hi.x && box.lo.y <= box.hi.y && box.lo.z <= box.hi.z)) return 1;
    const float3 c = (float3)(light->px, light->py, light->pz);
    const float3 outside = fmax(fmax(box.lo - c, c - box.hi), (float3)(0.0f));
    const float distance2 = dot(outside, outside);
    return !(distance2 > light->range * light->range * CLS_CULL_MARGIN);
}

/* What cull_lights tests each light by, computed once per light (cls_write_light_bounds) and
 * read in lanes (clsl_lights_reaching_box, lighting_lanes.h): field f of light k is element
 * f * padded + k of the bounds buffer, padded a multiple of CLS_MAX_LANES (lights past the
 * last are padding, which nothing reaches). CLS_LIGHT_BOUND_FIELDS (clshade_shared.h) counts
 * the fields. */
#define CLS_BOUND_X 0u       /* the light's position */
#define CLS_BOUND_Y 1u
#define CLS_BOUND_Z 2u
#define CLS_BOUND_REACH2 3u  /* range^2 x CLS_CULL_MARGIN; +inf: no range (directional, 0, NaN); -1: padding */
#define CLS_BOUND_AXIS_X 4u  /* a spot's axis, where its cone is tested */
#define CLS_BOUND_AXIS_Y 5u
#define CLS_BOUND_AXIS_Z 6u
#define CLS_BOUND_COS 7u     /* cosine and sine of the widened cone's half angle */
#define CLS_BOUND_SIN 8u
#define CLS_BOUND_CONE 9u    /* 1: the cone is tested; 0: a point light, or a cone of 90 degrees or more with the margin, or NaN */

/* Spot cones: the culling cone is a spot's outer cone (where cos(angle) * scale + offset <= 0,
 * cls_light_at's clamp to 0, i.e. cos(angle) <= -offset / scale) widened by CLS_CONE_MARGIN
 * radians; clsl_lights_reaching_box drops a box whose bounding sphere lies wholly outside it
 * (Wronski 2016, "Cull that cone"). Why the margin is safe: a point outside the widened cone is
 * at least 1e-2 rad off the outer cone, so its cosine is below the outer one's by at least
 * ~m^2/2 = 5e-5 (narrow cones) to ~m (wide ones), far more than the kernel's ~1e-6 error in
 * computing that cosine, times at most scale = 1e3. */
#define CLS_CONE_MARGIN 0.01f

/* Writes light k's bounds (k < padded; k >= count: padding). */
inline void cls_write_light_bounds(global const ClsLight* lights, uint count, uint padded, uint k,
                                   global float* bounds)
{
    float f[CLS_LIGHT_BOUND_FIELDS];
    for (uint i = 0; i < CLS_LIGHT_BOUND_FIELDS; ++i) f[i] = 0.0f;
    f[CLS_BOUND_REACH2] = -1.0f;
    if (k < count) {
        global const ClsLight* light = &lights[k];
        f[CLS_BOUND_X] = light->px;
        f[CLS_BOUND_Y] = light->py;
        f[CLS_BOUND_Z] = light->pz;
        const int ranged = light->type != CLS_LIGHT_DIRECTIONAL && light->range > 0.0f;
        f[CLS_BOUND_REACH2] = ranged ? light->range * light->range * CLS_CULL_MARGIN : INFINITY;
        const float cos_outer = -light->spot_offset / light->spot_scale;
        const float angle = acos(cos_outer) + CLS_CONE_MARGIN;
        if (light->type == CLS_LIGHT_SPOT && cos_outer >= -1.0f && cos_outer <= 1.0f && angle < 1.5707963f) {
            f[CLS_BOUND_AXIS_X] = light->dx;
            f[CLS_BOUND_AXIS_Y] = light->dy;
            f[CLS_BOUND_AXIS_Z] = light->dz;
            f[CLS_BOUND_COS] = cos(angle);
            f[CLS_BOUND_SIN] = sin(angle);
            f[CLS_BOUND_CONE] = 1.0f;
        }
    }
    for (uint i = 0; i < CLS_LIGHT_BOUND_FIELDS; ++i) bounds[i * padded + k] = f[i];
}

/* Bit k % 32 of word k / 32 of a tile's mask: light k may reach some pixel of the tile. */
inline int cls_mask_has(global const uint* mask, uint k) { return (mask[k / 32u] >> (k % 32u)) & 1u; }

#endif /* CLSHADE_LIGHT_CULLING_H */
